"""polevault-best-pole: the optimiser against the 16-point stiffness sweep, and the take-off
speed for a given height."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from polevault_tools import best_pole, sweep
from polevault_tools import fmu as pf

GRID_E = [e * 1e9 for e in range(30, 46)]  # 30, 31, ..., 45 GPa: the 16-point sweep


@pytest.fixture(scope="module")
def grid_rows(fmu_path):
    r = sweep.run_sweep(fmu_path, [{"pole.E": e} for e in GRID_E], executor="serial", progress=False)
    assert r.succeeded == 16, r.summary()
    return r.rows


def test_penalised_objective_is_h_max_on_valid_trials_and_falls_outside():
    band = (0.0, 0.8)
    ok = {"status": "ok", "vault.hMax": 7.0, "vault.valid": True}
    assert best_pole.objective({**ok, "vault.xAtHMax": 0.4}, band) == 7.0
    assert best_pole.objective({**ok, "vault.xAtHMax": -0.1}, band) == pytest.approx(7.0 - 1.0)
    assert best_pole.objective({**ok, "vault.xAtHMax": 1.0}, band) == pytest.approx(7.0 - 2.0)
    assert best_pole.objective({"status": "failed", "vault.hMax": math.nan}, band) == best_pole.FAILED


def test_the_evaluator_takes_the_valid_band_from_the_fmu(fmu_path):
    # vault.validXMin/Max, calculated parameters of the FMU (section 3 of the paper: 0 to 0.8 m behind the box)
    assert pf.valid_band(pf.extract(fmu_path)) == (0.0, 0.8)
    assert best_pole.Evaluator(fmu_path).band == (0.0, 0.8)


def test_optimiser_finds_best_valid_e_of_the_sweep_on_dask(fmu_path, grid_rows):
    from dask.distributed import Client, LocalCluster

    valid = [r for r in grid_rows if r["vault.valid"]]
    assert valid, "no valid trial in the 16-point sweep"
    best_grid = max(valid, key=lambda r: r["vault.hMax"])
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        ev = best_pole.Evaluator(fmu_path, client=client)
        res = best_pole.search_pole(ev, (30e9, 45e9), n_scan=16)
    assert res.best is not None and res.best.valid
    e_opt = res.best.case["pole.E"]
    # the optimiser's E within one grid step (1 GPa) of the best valid grid point, and no lower h_max
    assert abs(e_opt - best_grid["pole.E"]) <= 1e9 + 1e-3, (e_opt, best_grid["pole.E"])
    assert res.best.h >= best_grid["vault.hMax"] - 1e-9
    lo, hi = pf.valid_band(pf.extract(fmu_path))
    assert lo <= res.best.x <= hi
    assert res.flex_number is not None and math.isfinite(res.flex_number) and res.flex_number > 0
    # every winner candidate the optimiser reports is valid; invalid trials were evaluated but did not win
    assert any(not e.valid for e in res.history)
    assert all(res.best.h >= e.h for e in res.history if e.valid)


def test_speed_for_height_gives_h_max_within_1_cm(fmu_path):
    # measured: with pole.E = 35 GPa the trials are valid for v0 of about 7.9 to 8.13 m/s, h_max 7.22 to 7.36 m
    target = 7.30
    ev = best_pole.Evaluator(fmu_path, fixed={"pole.E": 35e9})
    r = best_pole.speed_for_height(ev, target, (6.0, 10.0), 41)
    assert r.speed is not None, r.message
    assert r.evaluation.valid
    assert abs(r.evaluation.h - target) <= 0.01, (r.speed, r.evaluation.h)
    assert 7.8 < r.speed < 8.2


def test_speed_for_height_says_when_no_speed_works(fmu_path):
    ev = best_pole.Evaluator(fmu_path, fixed={"pole.E": 35e9})
    r = best_pole.speed_for_height(ev, 9.0, (7.5, 8.5), 11)
    assert r.speed is None
    assert "no take-off speed in [7.5, 8.5] m/s gives a valid clearance of 9.0 m" in r.message


def test_command_line_serial(fmu_path, tmp_path):
    png = tmp_path / "bp.png"
    p = subprocess.run(
        [sys.executable, "-m", "polevault_tools.best_pole", fmu_path, "--serial", "--no-progress", "--scan", "8",
         "--e-range", "33:40", "--png", str(png)],
        capture_output=True, text=True, timeout=300,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    assert "best pole: pole.E = " in p.stdout and "flex number" in p.stdout
    assert png.is_file() and png.stat().st_size > 10_000


def test_script_wrapper_reports_when_no_speed_works(fmu_path, tmp_path):
    root = __import__("pathlib").Path(__file__).resolve().parents[2]
    p = subprocess.run(
        [sys.executable, str(root / "scripts" / "best_pole.py"), fmu_path, "--serial", "--no-progress",
         "--speed-for", "9.0", "--set", "pole.E=35e9", "--v-range", "7.5:8.5", "--v-scan", "11",
         "--png", str(tmp_path / "speed.png")],
        capture_output=True, text=True, timeout=300,
    )
    assert p.returncode == 1, p.stdout + p.stderr
    assert "no take-off speed in [7.5, 8.5] m/s gives a valid clearance of 9.0 m" in p.stdout
    assert (tmp_path / "speed.png").is_file()


def test_console_script_is_installed():
    import shutil

    exe = shutil.which("polevault-best-pole")
    assert exe, "polevault-best-pole is not on PATH (source scripts/venv.sh)"
    p = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and "--speed-for" in p.stdout


def test_the_pole_searched_by_its_flex_number_is_the_pole_searched_by_e(fmu_path, grid_rows):
    # the same optimum by the other stiffness variable: the FMU calibrates pole.E to pole.flexTarget
    valid = [r for r in grid_rows if r["vault.valid"]]
    best_grid = max(valid, key=lambda r: r["vault.hMax"])
    flex_best_grid = best_pole.flex_number(fmu_path, {"pole.E": best_grid["pole.E"]})
    ev = best_pole.Evaluator(fmu_path, fixed=dict(best_pole.FLEX_MODE))
    res = best_pole.search_pole(ev, variables=[best_pole.flex_var((12.0, 20.0), 16)])
    assert res.variables == ["pole.flexTarget"]
    assert res.best is not None and res.best.valid
    flex_opt = res.best.case["pole.flexTarget"]
    # within one grid step of the flex scan (8/15 cm) of the E sweep's best valid pole, and no lower h_max
    assert abs(flex_opt - flex_best_grid) <= 8 / 15 + 1e-9, (flex_opt, flex_best_grid)
    assert res.best.h >= best_grid["vault.hMax"] - 1e-9
    # the calibrated pole is that pole: its flex number is the target, its modulus within 1 GPa of the grid's
    assert res.flex_number == pytest.approx(flex_opt, rel=1e-6)
    assert abs(res.modulus - best_grid["pole.E"]) <= 1e9


def test_command_line_searches_flex_number_and_taper(fmu_path, tmp_path):
    png = tmp_path / "taper.png"
    p = subprocess.run(
        [sys.executable, "-m", "polevault_tools.best_pole", fmu_path, "--serial", "--no-progress", "--stiffness",
         "flex", "--flex-range", "14:18", "--scan", "5", "--taper-range", "0.8:1.0", "--taper-scan", "3",
         "--maxfev", "20", "--png", str(png)],
        capture_output=True, text=True, timeout=300,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    line = next(ln for ln in p.stdout.splitlines() if ln.startswith("best pole: "))
    assert "pole.flexTarget = " in line and "pole.radiusTipRatio = " in line, line
    taper = float(line.split("pole.radiusTipRatio = ")[1].split()[0])
    assert 0.8 <= taper <= 1.0
    assert "(valid)" in p.stdout
    assert png.is_file() and png.stat().st_size > 10_000


def test_command_line_refuses_a_searched_parameter_that_is_also_fixed(fmu_path):
    p = subprocess.run(
        [sys.executable, "-m", "polevault_tools.best_pole", fmu_path, "--serial", "--no-progress", "--stiffness",
         "flex", "--set", "pole.E=35e9"],
        capture_output=True, text=True, timeout=120,
    )
    assert p.returncode == 2
    assert "--stiffness flex with --set pole.E" in p.stderr


def test_command_line_searches_the_pole_for_the_real_time_scenario(fmu_path, tmp_path):
    # the scenario's parameters except its pole.E (the search's): measured, 32 vaults, flex 18.333 cm, 5.700 m
    png = tmp_path / "rt.png"
    p = subprocess.run(
        [sys.executable, "-m", "polevault_tools.best_pole", fmu_path, "--serial", "--no-progress", "--scenario",
         "realTime", "--stiffness", "flex", "--flex-range", "15:24", "--scan", "16", "--png", str(png)],
        capture_output=True, text=True, timeout=600,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    line = next(ln for ln in p.stdout.splitlines() if ln.startswith("best pole: "))
    flex = float(line.split("pole.flexTarget = ")[1].split()[0])
    assert abs(flex - 18.333) < 0.6, line  # one scan step (0.6 cm)
    assert "length 4.4000 m" in p.stdout and "(valid)" in p.stdout, p.stdout
    h = float(p.stdout.split("h_max = ")[1].split()[0])
    assert h == pytest.approx(5.70, abs=0.02)
    assert png.is_file()
