"""fmpy.simulate_fmu on the default experiment, and the same vault through the Rust API."""

from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

from polevault_tools import fmu as pf
from conftest import ROOT

TOL = 1e-9


def close(a: float, b: float, tol: float = TOL) -> bool:
    return abs(a - b) <= tol * max(1.0, abs(b))


def test_default_experiment_runs(reference_run, model, stop_time):
    r = reference_run.result
    assert r["time"][0] == 0.0
    assert math.isclose(r["time"][-1], stop_time, rel_tol=1e-9)
    for v in model.of_causality("output"):
        if v.type == "Real":
            assert np.all(np.isfinite(r[v.name])), f"{v.name} is not finite"
    assert not [str(x) for x in reference_run.log.records if x.status >= 2]


def test_default_experiment_covers_the_flight_to_h_max(reference_run, model):
    r = reference_run.result
    released = r["vault.released"]
    assert released[-1], "the vaulter has not released the pole by the stop time"
    vy = r["mass.vy"]
    assert vy[-1] < 0, "the mass is still rising at the stop time: h_max is not reached"
    h = r["vault.hMax"]
    assert np.all(np.diff(h) >= 0), "h_max is a running maximum"
    y = r["mass.y"]
    assert h[-1] == pytest.approx(np.max(y), abs=0.05)


def test_headline_matches_the_rust_api(reference_run, model):
    cmd = ["cargo", "run", "--release", "--quiet", "--example", "vault", "--", "--json"]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, p.stderr[-4000:]
    text = p.stdout.strip()
    start = text.find("{")
    assert start >= 0, f"no JSON object in the output of {' '.join(cmd)}: {text[:500]}"
    rust = json.loads(text[start:])
    fmu = pf.headline(reference_run)
    assert close(fmu["vault.hMax"], float(rust["h_max"])), (fmu["vault.hMax"], rust["h_max"])
    assert bool(fmu["vault.valid"]) == bool(rust["valid"])
    assert close(fmu["vault.releaseTime"], float(rust["release_time"])), (fmu["vault.releaseTime"], rust["release_time"])
    if "x_at_h_max" in rust:
        assert close(fmu["vault.xAtHMax"], float(rust["x_at_h_max"]))


def test_simulate_fmu_with_changed_parameter_changes_the_vault(fmu_dir, model, reference_run):
    e = "pole.E"
    e0 = float(model.variable(e).start)
    run = pf.simulate(fmu_dir, model=model, start_values={e: 0.9 * e0}, output=["vault.hMax", "pole.EI"])
    assert run.final("pole.EI") == pytest.approx(0.9 * reference_run.final("pole.EI"), rel=1e-12)
    assert run.final("vault.hMax") != reference_run.final("vault.hMax")


def test_simulate_is_deterministic(fmu_dir, model, reference_run):
    names = ["vault.hMax", "vault.xAtHMax", "vault.releaseTime"]
    again = pf.simulate(fmu_dir, model=model, output=names)
    for n in names:
        assert again.final(n) == reference_run.final(n)


def test_resources_are_found_from_a_uri_that_needs_escaping(fmu_dir, model, reference_run, tmp_path):
    import shutil

    odd = tmp_path / "a dir with spaces %20 and ü"
    shutil.copytree(fmu_dir, odd)
    names = ["vault.hMax", "vault.releaseTime"]
    run = pf.simulate(str(odd), model=model, output=names)
    for n in names:
        assert run.final(n) == reference_run.final(n)


def test_pole_profile_table_from_the_resources_is_the_rust_api_s(fmu_dir, model):
    # the shipped resources/pole_profile.csv: the FMU's vault is the example's with --profile on the same file
    names = ["vault.hMax", "vault.xAtHMax", "vault.releaseTime", "pole.flexNumber"]
    run = pf.simulate(fmu_dir, model=model, start_values={"pole.profile": 2}, output=names)
    cmd = ["cargo", "run", "--release", "--quiet", "--example", "vault", "--", "--json", "--profile",
           "resources/pole_profile.csv"]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, p.stderr[-4000:]
    text = p.stdout.strip()
    rust = json.loads(text[text.find("{"):])
    assert close(run.final("vault.hMax"), float(rust["h_max"])), (run.final("vault.hMax"), rust["h_max"])
    assert close(run.final("vault.releaseTime"), float(rust["release_time"]))
    assert run.final("pole.flexNumber") == pytest.approx(14.2490, abs=1e-4)


def test_a_profile_table_put_into_the_extracted_fmu_is_used(fmu_dir, model, tmp_path):
    # what a pole maker does: replace resources/pole_profile.csv by the pole's own stations. Two stations are the
    # linear taper exactly, so the flex number is the standard taper's to 1e-12.
    import shutil

    mine = tmp_path / "fmu"
    shutil.copytree(fmu_dir, mine)
    (mine / "resources" / "pole_profile.csv").write_text(
        "# my pole\nu,radius_ratio,wall_ratio,stiffness_ratio\n0,1,1,1\n1,0.8,0.9,1\n"
    )
    flex = ["pole.flexNumber"]
    table = pf.simulate(str(mine), model=model, start_values={"pole.profile": 2}, output=flex, stop_time=0.01)
    taper = pf.simulate(str(mine), model=model, output=flex, stop_time=0.01,
                        start_values={"pole.radiusTipRatio": 0.8, "pole.thicknessTipRatio": 0.9})
    assert table.final("pole.flexNumber") == pytest.approx(taper.final("pole.flexNumber"), rel=1e-12)
    assert table.final("pole.flexNumber") == pytest.approx(21.987187870642, rel=1e-9)
    # a broken table: the standard profile still runs; the table is refused naming the file and the line
    (mine / "resources" / "pole_profile.csv").write_text("u,radius_ratio,wall_ratio,stiffness_ratio\n0,1,1\n")
    ok = pf.simulate(str(mine), model=model, output=flex, stop_time=0.01)
    assert ok.final("pole.flexNumber") == pytest.approx(15.0187, abs=1e-4)
    with pytest.raises(Exception) as e:
        pf.simulate(str(mine), model=model, start_values={"pole.profile": 2}, output=flex, stop_time=0.01)
    msg = pf.fmu_message(e.value)
    assert "pole_profile.csv" in msg and "line 2: 4 fields expected" in msg, msg


def test_every_keyframe_set_has_its_file_in_the_resources(fmu_dir, model):
    import xml.etree.ElementTree as ET

    root = ET.parse(f"{fmu_dir}/modelDescription.xml").getroot()
    t = [s for s in root.iter("SimpleType") if s.get("name") == "ReferenceSet"][0]
    items = [i.get("name") for i in t.iter("Item")]
    assert list(pf.reference_sets(model)) == items == ["drucker2018", "retimed", "realTime"]
    files = pf.reference_files(model)  # from the items' descriptions
    assert list(files) == items
    for item, file in files.items():
        assert (ROOT / "resources" / file).is_file() and __import__("os").path.isfile(f"{fmu_dir}/resources/{file}")


def shipped_scenario_line(path) -> dict:
    """The test's oracle: the name=value items of the '# scenario:' line of a shipped keyframe file, as floats."""
    for line in open(path, encoding="utf-8"):
        body = line.strip().lstrip("#").strip()
        if body.startswith("scenario:"):
            return {k: float(v) for k, v in (item.split("=", 1) for item in body[len("scenario:"):].split())}
    return {}


def test_the_real_time_scenario_through_fmpy_runs_in_the_timing_of_real_vaults(fmu_dir, model):
    # the scenario as the FMU applies it (vaulter.applyScenario), read back from it: the shipped file's line
    sv = pf.scenario(fmu_dir, "realTime")
    assert sv == {"vaulter.reference": 3, "pole.length": 4.4, "pole.E": 33e9, "vaulter.plantLoss": 0.18,
                  "vaulter.maxPower": 1500.0, "control.releaseHeight": 1.17}
    line = shipped_scenario_line(f"{fmu_dir}/resources/{pf.reference_files(model)['realTime']}")
    assert {k: v for k, v in sv.items() if k != "vaulter.reference"} == line
    assert pf.scenario(fmu_dir, "drucker2018") == {"vaulter.reference": 1}
    assert pf.scenario(fmu_dir, "retimed") == {"vaulter.reference": 2}
    with pytest.raises(KeyError, match="drucker2018, retimed, realTime"):
        pf.scenario(fmu_dir, "nonsense")
    start = pf.scenario_start_values(model, "realTime")
    assert start == {"vaulter.reference": 3, "vaulter.applyScenario": True}
    # the importer's own settings win over the scenario's
    mine = pf.read_parameters(fmu_dir, model, {**start, "pole.length": 4.6}, names=["pole.length", "pole.E"])
    assert mine == {"pole.length": 4.6, "pole.E": 33e9}
    names = ["vault.releaseTime", "pole.timeMaxChordShortening", "vault.releaseVy", "energy.connectorWork",
             "vault.valid", "vault.hMax"]
    run = pf.simulate(fmu_dir, model=model, start_values=start, output=names)
    # measured through the Rust API (tests/realtime_vault.rs) at 1 ms: 1.269 s, 0.486 s, 3.10 m/s, 1273 J, 5.638 m;
    # the FMU's default experiment steps 10 ms on the same 1 ms solver grid
    assert 1.2 <= run.final("vault.releaseTime") <= 1.4
    assert 0.4 <= run.final("pole.timeMaxChordShortening") <= 0.5
    assert 1.5 <= run.final("vault.releaseVy") <= 3.5
    assert 300 <= run.final("energy.connectorWork") <= 1500
    assert run.final("vault.valid")
    assert run.final("vault.hMax") == pytest.approx(5.638, abs=0.01)
