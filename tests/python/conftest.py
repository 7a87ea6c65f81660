"""Builds PoleVault.fmu once per session (or takes POLEVAULT_FMU) and provides it to the tests."""

from __future__ import annotations

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
# Where cargo (and so fmu-pack) writes: CARGO_TARGET_DIR if set, relative to the repository like cargo's.
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
SCRIPTS = ROOT / "scripts"

from polevault_tools import fmu as pf  # noqa: E402  (installed into .venv by scripts/venv.sh)


def build_fmu() -> pathlib.Path:
    env = os.environ.get("POLEVAULT_FMU")
    if env:
        path = pathlib.Path(env)
        if not path.is_file():
            pytest.exit(f"POLEVAULT_FMU={env} does not exist", returncode=2)
        return path
    cmd = ["cargo", "run", "--release", "-p", "fmu-pack"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        pytest.exit(
            f"`{' '.join(cmd)}` failed (exit {r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-6000:]}", returncode=2
        )
    return TARGET / "fmu" / "PoleVault.fmu"


@pytest.fixture(scope="session")
def fmu_path() -> str:
    return str(build_fmu())


@pytest.fixture(scope="session")
def vaulter_fmu(fmu_path) -> str:
    """Vaulter.fmu: $VAULTER_FMU, or packed by `cargo run --release -p fmu-pack --bin pack-vaulter` (after
    PoleVault.fmu, so that every test module that couples the two finds it, whatever the order of the modules)."""
    env = os.environ.get("VAULTER_FMU")
    if env:
        if not pathlib.Path(env).is_file():
            pytest.exit(f"VAULTER_FMU={env} does not exist", returncode=2)
        return env
    cmd = ["cargo", "run", "--release", "-p", "fmu-pack", "--bin", "pack-vaulter"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        pytest.exit(
            f"`{' '.join(cmd)}` failed (exit {r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-6000:]}", returncode=2
        )
    return str(TARGET / "fmu" / "Vaulter.fmu")


@pytest.fixture(scope="session")
def fmu_dir(fmu_path) -> str:
    return pf.extract(fmu_path)


@pytest.fixture(scope="session")
def model(fmu_dir) -> pf.Model:
    return pf.Model.read(fmu_dir)


@pytest.fixture(scope="session")
def step_size(model) -> float:
    de = model.md.defaultExperiment
    return float(de.stepSize) if de is not None and de.stepSize is not None else 0.01


@pytest.fixture(scope="session")
def stop_time(model) -> float:
    return float(model.md.defaultExperiment.stopTime)


@pytest.fixture(scope="session")
def reference_run(fmu_dir, model) -> pf.Run:
    """The default experiment through fmpy.simulate_fmu, every output recorded."""
    return pf.simulate(fmu_dir, model=model)


@pytest.fixture
def slaves(fmu_dir, model):
    """A factory of low-level instances; all are freed after the test."""
    made = []

    def make(**kwargs):
        from helpers import Slave

        s = Slave(fmu_dir, model, **kwargs)
        made.append(s)
        return s

    yield make
    for s in made:
        try:
            s.free()
        except Exception:
            pass


# The heaviest Python tests (a real Dask cluster, sweeps and searches of many vaults): `./test.sh` leaves them to
# `.ci/run`, which runs them with `-m heavy` (`python -m pytest tests/python -m heavy`). Each is named here
# (file and test, without parameters) so that the test files stay as they are.
HEAVY = {
    "test_cluster.py": "*",
    "test_cosim.py": {"test_coupled_stiffness_sweep_trend"},
    "test_best_pole.py": {
        "test_command_line_searches_the_pole_for_the_real_time_scenario",
        "test_optimiser_finds_best_valid_e_of_the_sweep_on_dask",
        "test_command_line_searches_flex_number_and_taper",
        "test_command_line_serial",
        "test_script_wrapper_reports_when_no_speed_works",
        "test_speed_for_height_gives_h_max_within_1_cm",
        "test_the_pole_searched_by_its_flex_number_is_the_pole_searched_by_e",
    },
}


def pytest_configure(config):
    config.addinivalue_line("markers", "heavy: a slow test that .ci/run runs (./test.sh deselects it)")


def pytest_collection_modifyitems(config, items):
    for item in items:
        names = HEAVY.get(pathlib.Path(str(item.fspath)).name)
        if names == "*" or (names and item.originalname in names):
            item.add_marker(pytest.mark.heavy)
