"""The .fmu as a file: what fmpy's validator and fmutool say, its contents, and fmu-pack's own checks."""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

import pytest
from fmpy.validation import validate_fmu

from conftest import ROOT

FMI2_CS_FUNCTIONS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset fmi2GetReal
fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate
fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep
fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus""".split()


def test_fmpy_validation_finds_no_problems(fmu_path):
    problems = validate_fmu(fmu_path)
    assert problems == [], "\n".join(problems)


def test_fmutool_check_passes(fmu_path):
    exe = shutil.which("fmutool") or os.path.join(os.path.dirname(sys.executable), "fmutool")
    r = subprocess.run([exe, "-input", fmu_path, "-check"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr


def test_fmu_contents(fmu_path, model):
    with zipfile.ZipFile(fmu_path) as z:
        names = set(z.namelist())
        for required in (
            "modelDescription.xml",
            "binaries/linux64/PoleVault.so",
            "resources/reference_vault.csv",
            "documentation/index.html",
        ):
            assert required in names, f"{required} missing from the FMU: {sorted(names)}"
        assert not any("\\" in n for n in names)
        committed = (ROOT / "modelDescription" / "modelDescription.xml").read_bytes()
        assert z.read("modelDescription.xml") == committed
        assert z.read("resources/reference_vault.csv") == (ROOT / "resources" / "reference_vault.csv").read_bytes()
        html = z.read("documentation/index.html").decode("utf-8")
    assert model.md.fmiVersion == "2.0"
    assert model.md.coSimulation.modelIdentifier == "PoleVault"
    assert model.md.modelExchange is None
    for v in model.md.modelVariables:
        assert f"<code>{v.name}</code>" in html.replace("&#39;", "'"), f"{v.name} not in documentation/index.html"
    assert "simulate_fmu" in html
    assert "canGetAndSetFMUstate" in html


def test_library_exports_all_34_functions(fmu_dir):
    import ctypes

    lib = ctypes.CDLL(os.path.join(fmu_dir, "binaries", "linux64", "PoleVault.so"))
    missing = [f for f in FMI2_CS_FUNCTIONS if not hasattr(lib, f)]
    assert missing == []
    assert len(FMI2_CS_FUNCTIONS) == 34


def test_guid_of_the_xml_is_in_the_library(fmu_dir, model):
    data = pathlib.Path(fmu_dir, "binaries", "linux64", "PoleVault.so").read_bytes()
    assert model.md.guid.encode() in data


def test_every_variable_has_a_description_and_real_ones_a_unit(model):
    for v in model.md.modelVariables:
        assert v.description, f"{v.name} has no description"
        if v.type == "Real" and v.name != "time":
            unit = v.unit or (v.declaredType.unit if v.declaredType is not None else None)
            assert unit, f"{v.name} has no unit"


def _fmu_pack(*args, cwd=ROOT):
    exe = ROOT / os.environ.get("CARGO_TARGET_DIR", "target") / "release" / "fmu-pack"
    if not exe.is_file():
        pytest.skip(f"{exe} not built (POLEVAULT_FMU given?)")
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True, timeout=600)


def test_fmu_pack_rejects_a_missing_library(tmp_path):
    r = _fmu_pack("--lib", str(tmp_path / "nope.so"), "--out", str(tmp_path / "x.fmu"))
    assert r.returncode != 0
    assert "nope.so" in r.stderr and "not found" in r.stderr, r.stderr
    assert not (tmp_path / "x.fmu").exists()


def test_fmu_pack_rejects_a_library_without_the_exports(tmp_path):
    fake = tmp_path / "libfake.so"
    fake.write_bytes(b"\x7fELF" + b"\0" * 200)
    r = _fmu_pack("--lib", str(fake), "--out", str(tmp_path / "x.fmu"))
    assert r.returncode != 0
    assert "libfake.so" in r.stderr, r.stderr


def test_fmu_pack_rejects_missing_resources(tmp_path, fmu_dir):
    lib = os.path.join(fmu_dir, "binaries", "linux64", "PoleVault.so")
    (tmp_path / "res").mkdir()
    r = _fmu_pack("--lib", lib, "--resources", str(tmp_path / "res"), "--out", str(tmp_path / "x.fmu"))
    assert r.returncode != 0
    assert "reference_vault.csv" in r.stderr, r.stderr
    assert not (tmp_path / "x.fmu").exists()


def test_fmu_pack_with_a_given_library_reproduces_the_fmu(tmp_path, fmu_path, fmu_dir):
    if os.environ.get("POLEVAULT_FMU"):
        pytest.skip("POLEVAULT_FMU given: the FMU was not built by this checkout's fmu-pack")
    lib = os.path.join(fmu_dir, "binaries", "linux64", "PoleVault.so")
    r = _fmu_pack("--lib", lib, "--out", str(tmp_path / "again.fmu"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "again.fmu").read_bytes() == pathlib.Path(fmu_path).read_bytes()
