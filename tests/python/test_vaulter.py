"""Vaulter.fmu: packed by `fmu-pack --bin pack-vaulter`, valid for fmpy and fmutool, and
PoleVault.fmu driven by it (vaulter.motionSource = external) reproduces the built-in vault."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess

import pytest
from fmpy.validation import validate_fmu

from conftest import ROOT




def test_vaulter_fmu_is_valid(vaulter_fmu):
    assert validate_fmu(vaulter_fmu) == []


@pytest.mark.skipif(shutil.which("fmutool") is None, reason="fmutool not installed")
def test_fmutool_check_is_clean(vaulter_fmu):
    r = subprocess.run(["fmutool", "-input", vaulter_fmu, "-check"], capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0 and "No semantic error" in out and "ERROR" not in out, out


def test_coupled_vault_reproduces_the_builtin_vault(fmu_path, vaulter_fmu):
    spec = importlib.util.spec_from_file_location("couple", ROOT / "vaulter" / "examples" / "couple_fmpy.py")
    couple = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(couple)
    href, release_time, hmax, released_at = couple.couple(fmu_path, vaulter_fmu, 1e-3)
    # Measured: 7.6583 m built in, 7.6581 m coupled; release at the communication point nearest 0.7132 s.
    assert abs(hmax - href) < 0.01, (hmax, href)
    assert abs(released_at - release_time) <= 0.5e-3 + 1e-9, (released_at, release_time)


def test_vaulter_fmu_ships_every_keyframe_set_and_instantiates_without_a_warning(vaulter_fmu, fmu_path):
    import zipfile

    from polevault_tools import fmu as pf
    from helpers import Slave

    names = zipfile.ZipFile(vaulter_fmu).namelist()
    files = pf.reference_files(pf.Model.read(vaulter_fmu))  # the items of its vaulter.reference
    assert list(files) == list(pf.reference_files(pf.Model.read(pf.extract(fmu_path)))), files
    for file in files.values():
        assert f"resources/{file}" in names, names
    fmu_dir = pf.extract(vaulter_fmu)
    model = pf.Model.read(fmu_dir)
    s = Slave(fmu_dir, model, name="vaulter")
    assert s.log.records == [], s.log.text()
    s.free()
