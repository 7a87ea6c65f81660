"""The scripts of the main job: run_reference.py, sweep.py (on Dask) and fig8.py."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import pytest

from conftest import ROOT, SCRIPTS
from polevault_tools import fig8 as fig8_script
from polevault_tools import fmu as pf
from polevault_tools import sweep

MIN_PNG = 10_000  # bytes: a real plot, not an empty canvas


def _png_ok(path):
    assert os.path.isfile(path), f"{path} was not written"
    with open(path, "rb") as f:
        head = f.read(8)
    assert head == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert os.path.getsize(path) > MIN_PNG, f"{path} is only {os.path.getsize(path)} bytes"


def _run(script, *args, timeout=1200):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(SCRIPTS / script), *args], cwd=ROOT, capture_output=True, text=True,
                       timeout=timeout, env=env)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-5000:]
    return p.stdout


def test_grid_parsing():
    assert sweep.parse_grid("pole.E=30e9:45e9:16")[1][0] == 30e9
    name, vals = sweep.parse_grid("pole.E=30e9:45e9:16")
    assert name == "pole.E" and len(vals) == 16 and vals[-1] == 45e9
    assert vals[1] == pytest.approx(31e9)
    assert sweep.parse_grid("n=10,20") == ("n", [10, 20])
    assert sweep.parse_grid("x=1.5") == ("x", [1.5])
    cases = sweep.grid_cases([("a", [1, 2]), ("b", [3.0, 4.0, 5.0])], fixed={"c": 7})
    assert len(cases) == 6 and cases[0] == {"c": 7, "a": 1, "b": 3.0}
    for bad in ("pole.E", "=1", "x=1:2", "x=1:2:0", "x="):
        with pytest.raises(ValueError):
            sweep.parse_grid(bad)


def test_cases_csv(tmp_path):
    p = tmp_path / "cases.csv"
    p.write_text("pole.E,vaulter.m\n30e9,80\n35e9,75.5\n")
    assert sweep.read_cases(str(p)) == [{"pole.E": 30e9, "vaulter.m": 80}, {"pole.E": 35e9, "vaulter.m": 75.5}]


def test_run_reference_prints_the_headline_and_writes_results(fmu_path, tmp_path, model):
    out = tmp_path / "results"
    text = _run("run_reference.py", fmu_path, "--out", str(out))
    for label in ("h_max", "x at h_max", "valid", "release time", "max chord shortening", "energy residual",
                  "wall time"):
        assert label in text, text
    hist = out / "history.csv"
    assert hist.is_file()
    lines = hist.read_text().splitlines()
    header = lines[0].split(",")
    assert header[0] == "time"
    for v in model.of_causality("output"):
        assert v.name in header
    assert len(lines) > 50
    for png in ("fig7_vault.png", "fig9_velocity.png", "energy.png"):
        _png_ok(out / png)


def _with_scenario_line(fmu_path, out, old: str, new: str) -> str:
    """A copy of the FMU whose resources/realtime_vault.csv has `old` replaced by `new` on its '# scenario:' line."""
    import zipfile

    name = "resources/" + pf.reference_files(pf.Model.read(fmu_path))["realTime"]
    with zipfile.ZipFile(fmu_path) as z, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as w:
        for info in z.infolist():
            data = z.read(info)
            if info.filename == name:
                lines = data.decode("utf-8").splitlines(keepends=True)
                i = next(i for i, ln in enumerate(lines) if ln.lstrip("# ").startswith("scenario:"))
                assert old in lines[i], lines[i]
                lines[i] = lines[i].replace(old, new)
                data = "".join(lines).encode("utf-8")
            w.writestr(info, data)
    return str(out)


def _headline_number(text: str, label: str) -> float:
    return float(next(ln for ln in text.splitlines() if ln.strip().startswith(label)).split()[len(label.split())])


def test_run_reference_scenario_is_the_fmus_scenario_line(fmu_path, fmu_dir, model, tmp_path):
    """--scenario realTime applies the '# scenario:' line of the keyframe file in the FMU's resources (through
    vaulter.applyScenario, parsed by the FMU): with the line changed in a copy of the FMU (pole.length=4.4 -> 4.5)
    the tool prints the changed scenario and runs the vault of the changed one."""
    text = _run("run_reference.py", fmu_path, "--out", str(tmp_path / "a"), "--scenario", "realTime")
    line = next(ln for ln in text.splitlines() if ln.startswith("scenario realTime: "))
    assert line.split(": ", 1)[1].split() == ["vaulter.reference=3", "pole.length=4.4", "pole.E=33000000000.0",
                                             "control.releaseHeight=1.17", "vaulter.plantLoss=0.18",
                                             "vaulter.maxPower=1500.0"], line
    h = _headline_number(text, "h_max")
    assert h == pytest.approx(5.638, abs=0.01)  # tests/python/test_simulate.py, the Rust API's 5.638 m

    mine = _with_scenario_line(fmu_path, tmp_path / "PoleVault.fmu", "pole.length=4.4", "pole.length=4.5")
    text2 = _run("run_reference.py", mine, "--out", str(tmp_path / "b"), "--scenario", "realTime")
    line2 = next(ln for ln in text2.splitlines() if ln.startswith("scenario realTime: "))
    assert "pole.length=4.5" in line2.split() and "pole.length=4.4" not in line2, line2
    assert line2.replace("pole.length=4.5", "pole.length=4.4") == line
    h2 = _headline_number(text2, "h_max")
    # the vault of the changed line: the shipped FMU with its scenario and pole.length = 4.5 set by the importer
    want = pf.simulate(fmu_dir, model=model, output=["vault.hMax"],
                       start_values={**pf.scenario_start_values(model, "realTime"), "pole.length": 4.5})
    assert h2 == pytest.approx(want.final("vault.hMax"), abs=1e-4)
    print(f"h_max with the shipped line {h:.4f} m, with pole.length=4.5 {h2:.4f} m")
    assert abs(h2 - h) > 1e-3


E = "pole.E"
RESULTS = [*pf.HEADLINE, "pole.EI"]


@pytest.fixture(scope="module")
def small_sweep(fmu_path, model, tmp_path_factory):
    e0 = float(model.variable(E).start)
    cases = [{E: 0.9 * e0}, {E: e0}, {E: 1.1 * e0}]
    path = tmp_path_factory.mktemp("sweep") / "sweep.csv"
    rows = sweep.run_sweep(fmu_path, cases, n_workers=2, progress=False, out=str(path)).rows
    with open(path) as f:
        columns = f.readline().strip().split(",")
    return cases, rows, str(path), columns


def test_sweep_csv_has_the_stated_columns(small_sweep):
    cases, rows, path, columns = small_sweep
    assert columns == ["case", E, "status", *pf.HEADLINE, "pole.EI", "wall_time", "message"]
    back = sweep.read_results(path)
    assert [r["case"] for r in back] == [0, 1, 2]
    assert all(r["status"] == "ok" for r in back), [r["message"] for r in back]


def test_sweep_values_are_identical_to_single_runs(small_sweep, fmu_dir, model):
    from fmpy import simulate_fmu

    cases, rows, path, _ = small_sweep
    back = sweep.read_results(path)
    for case, row, csv_row in zip(cases, rows, back):
        single = simulate_fmu(fmu_dir, start_values=case, output=RESULTS)
        for name in ("vault.hMax", "vault.xAtHMax", "vault.releaseTime", "pole.maxChordShortening", "pole.EI"):
            expected = float(single[name][-1])
            assert row[name] == expected, name
            assert csv_row[name] == expected, name
        valid = bool(single["vault.valid"][-1])
        assert row["vault.valid"] is valid and csv_row["vault.valid"] is valid
        assert row["energy.residual"] == float(max(abs(single["energy.residual"])))


def test_a_failed_case_is_reported_and_does_not_stop_the_sweep(fmu_path, model):
    e0 = float(model.variable(E).start)
    r = sweep.run_sweep(fmu_path, [{E: e0}, {E: -1.0}, {E: 1.05 * e0}], n_workers=2, progress=False)
    rows = r.rows
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"]
    msg = rows[1]["message"]
    assert E in msg or "young" in msg.lower(), msg
    assert "[ERROR]" in msg, f"the FMU's own message should be reported: {msg}"
    assert math.isnan(rows[1]["vault.hMax"])
    assert (r.succeeded, r.failed, r.exit_code()) == (2, 1, 0)


def test_serial_executor_gives_the_same_rows(small_sweep, fmu_path):
    cases, rows, _, _ = small_sweep
    serial = sweep.run_sweep(fmu_path, cases, executor="serial", progress=False).rows
    strip = lambda r: {k: v for k, v in r.items() if k != "wall_time"}  # noqa: E731
    assert [strip(r) for r in serial] == [strip(r) for r in rows]


def test_sweep_command_line(fmu_path, tmp_path):
    out = tmp_path / "s.csv"
    text = _run("sweep.py", fmu_path, "--grid", f"{E}=34e9:36e9:2", "--out", str(out), "--no-progress")
    assert text.splitlines()[-1] == "2 cases: 2 succeeded, 0 failed, 0 retried", text
    rows = sweep.read_results(str(out))
    assert [r[E] for r in rows] == [34e9, 36e9]


def test_unknown_parameter_is_refused_before_running(fmu_path):
    with pytest.raises(KeyError):
        sweep.run_sweep(fmu_path, [{"no.such.parameter": 1.0}], executor="serial", progress=False)


@pytest.fixture(scope="module")
def fig8(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("fig8")
    text = _run("fig8.py", fmu_path, "--out", str(out), "--no-progress")
    return text, out


def test_fig8_writes_csv_and_png_and_prints_the_best_trial(fig8):
    text, out = fig8
    rows = sweep.read_results(str(out / "fig8.csv"))
    assert len(rows) == 16
    assert rows[0][E] == 30e9 and rows[-1][E] == 45e9
    assert all(r["status"] == "ok" for r in rows), [r["message"] for r in rows if r["status"] != "ok"]
    assert rows[0]["pole.EI"] == pytest.approx(1822.42, abs=0.01)
    assert rows[-1]["pole.EI"] == pytest.approx(2733.63, abs=0.01)
    _png_ok(out / "fig8.png")
    best = fig8_script.best_valid(rows)
    if best is None:
        assert "No valid trial" in text
    else:
        assert f"Best valid trial: {E} = {best[E] / 1e9:.2f} GPa" in text, text
        assert f"h_max = {best['vault.hMax']:.4f} m" in text, text
    assert text.splitlines()[-1] == "16 cases: 16 succeeded, 0 failed, 0 retried", text


def test_fig8_trend_h_max_rises_with_stiffness_and_a_too_stiff_pole_fails(fig8):
    """The paper's central result (Fig. 8): across the valid trials h_max rises with EI, and a pole that is too stiff fails
    (the mass reaches its maximum height before the box, x < 0)."""
    _, out = fig8
    rows = sweep.read_results(str(out / "fig8.csv"))
    rows = sorted((r for r in rows if r["status"] == "ok"), key=lambda r: r["pole.EI"])
    valid = [r for r in rows if r["vault.valid"]]
    assert len(valid) >= 2, "fewer than two valid trials"
    h = [r["vault.hMax"] for r in valid]
    assert h[-1] > h[0], h
    assert rows[-1]["vault.xAtHMax"] < 0.0 and not rows[-1]["vault.valid"], rows[-1]


def test_a_discarded_case_is_a_failed_case(fmu_path):
    """A case whose step the FMU discards (fmpy's simulate_fmu then raises: the FMU does not declare itself
    terminated) is reported as failed, with the FMU's message, and the sweep goes on."""
    v0 = "vaulter.takeoffSpeed"
    rows = sweep.run_sweep(fmu_path, [{v0: 20.0}, {v0: 8.0}], executor="serial", progress=False).rows
    assert [r["status"] for r in rows] == ["failed", "ok"], rows
    assert "[DISCARD]" in rows[0]["message"] and "Newton did not converge" in rows[0]["message"], rows[0]


def test_resume_reruns_a_row_cut_short(fmu_path, tmp_path):
    """A sweep killed while writing a row leaves a line cut short: --resume runs that case again, keeps the rest."""
    out = tmp_path / "cut.csv"
    cases = sweep.grid_cases([sweep.parse_grid(f"{E}=30e9:32e9:3")])
    first = sweep.run_sweep(fmu_path, cases, executor="serial", progress=False, out=str(out)).rows
    text = out.read_text()
    out.write_text(text[: len(text) - 40])  # the last row loses its end (wall time, message)
    again = sweep.run_sweep(fmu_path, cases, executor="serial", progress=False, out=str(out), resume=True)
    assert again.ran == 1
    back = sweep.read_results(str(out))
    assert [r["case"] for r in back] == [0, 1, 2]
    assert back[:2] == first[:2]
    assert {k: v for k, v in back[2].items() if k != "wall_time"} == {
        k: v for k, v in first[2].items() if k != "wall_time"
    }
