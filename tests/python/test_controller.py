"""examples/controller.py: a Python master driving PoleVault.fmu in external mode."""

from __future__ import annotations

import importlib.util
import pathlib
import re
import subprocess
import sys

import pytest

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "controller.py"


def _load():
    spec = importlib.util.spec_from_file_location("polevault_controller_example", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _run(fmu_path, *args):
    p = subprocess.run([sys.executable, str(EXAMPLE), fmu_path, *args], capture_output=True, text=True, timeout=300)
    out = p.stdout
    values = {}
    for key, pattern in (("h", r"h_max = ([-\d.]+) m"), ("x", r"x at h_max = ([-\d.]+) m"),
                         ("t_rel", r"release time = ([-\d.]+) s")):
        m = re.search(pattern, out)
        values[key] = float(m.group(1)) if m else None
    values["valid"] = re.search(r"valid = (True|False)", out).group(1) == "True" if "valid =" in out else None
    return p, values


# Measured with the FMU of 2026-12-15 (before the inputs were predicted from their last samples): 1 ms: h_max 7.8717 m, x at
# h_max -0.296 m (invalid), release 0.711 s; 5 ms: 7.8252 m, -0.305 m; 10 ms: 7.159 m. The built-in reference
# vault with the same linear tables (control.interpolation = linear): 7.8620 m, -0.483 m; with its default
# monotone cubic tables 7.658 m. --swing-delay 10 at 1 ms: 7.8083 m, x at h_max -0.163 m.
@pytest.mark.parametrize("step", ["0.001", "0.005"])
def test_controller_runs_to_the_end_with_a_plausible_h_max(fmu_path, step):
    p, v = _run(fmu_path, "--step", step)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "ran to the stop time 2.5000 s" in p.stdout
    assert v["h"] is not None and 7.6 <= v["h"] <= 8.1, p.stdout
    assert v["x"] is not None and -1.0 <= v["x"] <= 1.0, p.stdout
    assert v["t_rel"] is not None and 0.6 <= v["t_rel"] <= 0.8, p.stdout
    assert v["valid"] is not None


def test_communication_step_changes_h_max_little(fmu_path):
    _, a = _run(fmu_path, "--step", "0.001")
    _, b = _run(fmu_path, "--step", "0.005")
    assert abs(a["h"] - b["h"]) < 0.06, (a, b)  # 3.5 cm measured (7.8733 m at 1 ms, 7.9080 m at 5 ms)


def test_swing_delay_changes_the_vault(fmu_path):
    _, a = _run(fmu_path, "--step", "0.001")
    p, b = _run(fmu_path, "--step", "0.001", "--swing-delay", "10")
    assert p.returncode == 0, p.stdout + p.stderr
    # swinging later moves the top of the flight forward (x at h_max -0.296 -> -0.163 m measured)
    assert b["x"] > a["x"] + 0.05, (a, b)


class _FakeFMU:
    """Discards the first fmi2DoStep; records the calls."""

    def __init__(self):
        self.calls = []
        self.discard_next = True
        self.component = None

    def getFMUstate(self):
        self.calls.append("get")
        return object()

    def fmi2GetFMUstate(self, component, ref):
        self.calls.append("get")

    def setFMUstate(self, state):
        self.calls.append("set")

    def setReal(self, vr, values):
        self.calls.append(("real", tuple(values)))

    def setRealInputDerivatives(self, vr, order, values):
        self.calls.append(("der", tuple(values)))

    def doStep(self, currentCommunicationPoint, communicationStepSize):
        self.calls.append(("step", currentCommunicationPoint, communicationStepSize))
        if self.discard_next:
            self.discard_next = False
            raise FMICallException("fmi2DoStep", fmi2Discard)


def test_master_restores_and_retries_a_discarded_step_with_smaller_steps():
    mod = _load()
    m = mod.Master.__new__(mod.Master)
    m.fmu, m.vr, m.state, m.discards, m.substeps = _FakeFMU(), {"input.xRel": 1, "input.yRel": 2}, None, 0, 0
    assert m.step(1.0, 0.004, (0.5, -0.1), (2.0, 1.0))
    steps = [c for c in m.fmu.calls if isinstance(c, tuple) and c[0] == "step"]
    assert steps == [("step", 1.0, 0.004), ("step", 1.0, 0.002), ("step", 1.002, 0.002)]
    assert m.fmu.calls.index("set") < m.fmu.calls.index(("step", 1.0, 0.002))  # restored before the retry
    # the second sub-step starts on the same input line: u + u' (t - t_c)
    assert ("real", pytest.approx((0.5 + 2.0 * 0.002, -0.1 + 1.0 * 0.002))) in m.fmu.calls
    assert m.discards == 1 and m.substeps == 2
