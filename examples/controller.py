#!/usr/bin/env python3
"""Driving the vaulter of PoleVault.fmu from your own controller: a template.

Copy this file and replace `Controller.posture` (and, if you like, `Controller.wants_release`) with your own
control law: a musculoskeletal model, a trained policy, a technique study. Everything else is the co-simulation
master that the FMI 2.0 standard describes, written out with fmpy's low-level FMU2Slave:

    instantiate, set parameters (vaulter.motionSource = 2: external), initialize
    loop over communication points t_c:
        read the outputs at t_c                      (pole.chordAngle, vaulter.hRel, vault.released, ...)
        compute the inputs at t_c                    (input.xRel, input.yRel: the vaulter's mass in the tip frame)
        fmi2SetReal + fmi2SetRealInputDerivatives    (a linear variation u(t) = u_c + u'(t - t_c) inside the step)
        fmi2SetBoolean input.release once the controller lets go
        save the state (fmi2GetFMUstate), fmi2DoStep(t_c, h)
        on fmi2Discard: restore the state (fmi2SetFMUstate), redo [t_c, t_c + h] in 2, 4, 8 ... sub-steps with
                        the same input line, and go on with the normal step afterwards

The control law here is the built-in reference technique re-implemented in Python from the COM (x2, y2) of the
keyframes in resources/reference_vault.csv (its header): first part of the vault (take-off to maximum bend) a
function of the chord angle phi, second part (maximum bend to release) a function of h_m,rel, linear in between,
released when h_m,rel passes --release-height (default 1.1, the FMU's control.releaseHeight). The technique
parameter --swing-delay DEG makes the vaulter swing later (> 0) or earlier (< 0): the first-part postures are
reached DEG degrees of chord angle later, and the switch to the second part happens DEG degrees later.

Input derivatives: the commanded position is continuous and piecewise linear in time. At each communication
point t_c the master sets input.xRel/yRel to where the previous line ended (so nothing jumps at t_c) and, with
fmi2SetRealInputDerivatives, the slope that reaches the law's target extrapolated to t_c + h (2 T(t_c) - T(t_c - h)),
at most --max-speed (10 m/s; the FMU refuses more than 25 m/s) relative to the hands. That is the standard's meaning of the
inputs and their derivatives (the value at t_c, a linear variation inside the step), and it also keeps the switch
from f(phi) to f(h_m,rel) smooth.

Run (after ./run.sh or `cargo run --release -p fmu-pack`, in the project's venv: source scripts/venv.sh):

    python examples/controller.py                         # target/fmu/PoleVault.fmu, 1 ms steps
    python examples/controller.py --step 0.005 --swing-delay 3
    python examples/controller.py path/to/PoleVault.fmu --set vaulter.takeoffSpeed=8.2 --set pole.E=35e9

It prints h_max, x at h_max, whether the trial is valid, the release time, and how many steps were discarded
and retried. Exit code 0 when it ran to the stop time, 1 when a step could not be done even at the smallest
sub-step.
"""

from __future__ import annotations

import argparse
import ctypes
import math
import os
import shutil
import sys
import tempfile

import fmpy
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Discard,
)

EXTERNAL = 2  # vaulter.motionSource: reference = 1, external = 2

# COM of the reference keyframes in the tip frame (x2, y2), m: resources/reference_vault.csv, its header.
# First part, by chord angle phi (deg): take-off, drive, swing, maximum bend.
PHI_TABLE = [(30.0, -1.041, 0.310), (40.0, -1.035, 0.288), (50.0, -0.995, 0.242), (60.0, -0.936, 0.194)]
# Second part, by h_m,rel: maximum bend, rock-back start, rock-back, extension, inversion, pull-turn, release.
HREL_TABLE = [
    (0.58, -0.936, 0.194),
    (0.66, -0.601, -0.009),
    (0.77, -0.293, -0.126),
    (0.92, -0.031, -0.328),
    (1.05, 0.279, -0.358),
    (1.15, 0.600, -0.313),
    (1.22, 0.912, -0.202),
]
SWITCH_DEG = 60.0  # the reference switch from f(phi) to f(h_m,rel), Eq. (4)


def _table(table, s):
    keys = [r[0] for r in table]
    return float(np.interp(s, keys, [r[1] for r in table])), float(np.interp(s, keys, [r[2] for r in table]))


class Controller:
    """The control law: the vaulter's relative position (x_rel, y_rel) from what the FMU measures. Replace
    `posture` with your own."""

    def __init__(self, swing_delay_deg: float = 0.0, release_height: float = 1.1, max_speed: float = 10.0):
        self.delay = swing_delay_deg
        self.release_height = release_height
        self.max_speed = max_speed
        self.second_part = False
        self.hrel_max = -math.inf

    def posture(self, phi_deg: float, hrel: float) -> tuple[float, float]:
        """The target relative position for chord angle phi (deg) and h_m,rel."""
        if not self.second_part and phi_deg >= SWITCH_DEG + self.delay:
            self.second_part = True
        if self.second_part:
            return _table(HREL_TABLE, hrel)
        return _table(PHI_TABLE, phi_deg - self.delay)

    def wants_release(self, hrel: float, hrel_rate: float = 0.0, h: float = 0.0) -> bool:
        """Let go at the communication point nearest to where h_m,rel passes the release height (predicted with
        its rate over the coming step of length h: release now if the crossing falls in its first half), or when
        h_m,rel falls back 5 % of L below its maximum in the second part (the vault has stalled)."""
        self.hrel_max = max(self.hrel_max, hrel)
        predicted = hrel + max(hrel_rate, 0.0) * 0.5 * h
        return predicted >= self.release_height or (self.second_part and hrel < self.hrel_max - 0.05)

    def limit_rate(self, velocity):
        """The commanded velocity relative to the hands, at most max_speed."""
        v = np.asarray(velocity, dtype=float)
        n = float(np.hypot(*v))
        return v * (self.max_speed / n) if n > self.max_speed else v


class Master:
    """The FMI co-simulation master for one PoleVault instance in external mode."""

    def __init__(self, fmu_path: str, start_values: dict | None = None, log=False):
        self.md = read_model_description(fmu_path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.tmp = tempfile.mkdtemp(prefix="polevault-controller-")
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=extract(fmu_path, self.tmp),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="controller",
        )
        # what the FMU says (a discard tells why and what to change) goes to self.messages, echoed with `log`
        self.messages: list[str] = []
        self.echo = log
        self._logger = fmi2CallbackLoggerTYPE(self._log)  # keep a reference: the FMU calls it
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        from fmpy.logging import addLoggerProxy  # formats the FMU's printf-style messages

        addLoggerProxy(ctypes.byref(self.callbacks))
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=False)
        de = self.md.defaultExperiment
        self.stop_time = float(de.stopTime)
        self.fmu.setupExperiment(startTime=0.0, stopTime=self.stop_time)
        for name, value in {"vaulter.motionSource": EXTERNAL, **(start_values or {})}.items():
            if name == "vaulter.motionSource":
                self.fmu.setInteger([self.vr[name]], [int(value)])
            else:
                self.fmu.setReal([self.vr[name]], [float(value)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.state = None
        self.discards = 0
        self.substeps = 0

    def _log(self, env, instance, status, category, message):
        text = f"[{['OK', 'WARNING', 'DISCARD', 'ERROR', 'FATAL', 'PENDING'][status]}] {message.decode()}"
        if status >= 1:
            self.messages.append(text)
        if self.echo:
            print(text, file=sys.stderr)

    def real(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def boolean(self, name):
        return bool(self.fmu.getBoolean([self.vr[name]])[0])

    def set_inputs(self, x, y, dx, dy):
        xr, yr = self.vr["input.xRel"], self.vr["input.yRel"]
        self.fmu.setReal([xr, yr], [x, y])
        self.fmu.setRealInputDerivatives([xr, yr], [1, 1], [dx, dy])

    def release(self):
        self.fmu.setBoolean([self.vr["input.release"]], [True])

    def save(self):
        if self.state is None:
            self.state = self.fmu.getFMUstate()
        else:  # fmi2GetFMUstate with a state already allocated updates it in place
            self.fmu.fmi2GetFMUstate(self.fmu.component, ctypes.byref(self.state))

    def _do_step(self, t, h) -> bool:
        try:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            return True
        except FMICallException as e:
            if getattr(e, "status", None) == fmi2Discard:
                return False
            raise

    def step(self, t, h, u, du, min_step=1e-5) -> bool:
        """fmi2DoStep(t, h) with the input line u + du (s - t); on fmi2Discard restore the state saved at t and
        redo the interval in 2, 4, 8 ... sub-steps with the same line. False when even min_step fails."""
        self.save()
        if self._do_step(t, h):
            return True
        self.discards += 1
        n = 2
        while h / n >= min_step:
            self.fmu.setFMUstate(self.state)
            ok = True
            for j in range(n):
                tj = t + j * h / n
                self.set_inputs(u[0] + du[0] * (tj - t), u[1] + du[1] * (tj - t), du[0], du[1])
                if not self._do_step(tj, h / n):
                    ok = False
                    break
                self.substeps += 1
            if ok:
                return True
            self.discards += 1
            n *= 2
        return False

    def close(self):
        try:
            if self.state is not None:
                self.fmu.freeFMUstate(self.state)
            self.fmu.terminate()
            self.fmu.freeInstance()
        finally:
            shutil.rmtree(self.tmp, ignore_errors=True)


def run(fmu_path, step=0.001, swing_delay=0.0, release_height=1.1, max_speed=10.0, start_values=None,
        stop_time=None, verbose=False) -> dict:
    """One vault driven by the controller; returns the headline results."""
    m = Master(fmu_path, start_values, log=verbose)
    ctl = Controller(swing_delay, release_height, max_speed)
    stop = stop_time if stop_time is not None else m.stop_time
    t = 0.0
    released = False
    ok = True
    try:
        # the commanded position at t_c: starts at the inputs' values after initialization (the reference take-off
        # posture) and then follows the line set in each step, so that it never jumps at a communication point
        cur = np.array(m.real("input.xRel", "input.yRel"))
        target_prev = None
        hrel_prev = None
        while t < stop - 1e-12:
            h = min(step, stop - t)
            phi, hrel = m.real("pole.chordAngle", "vaulter.hRel")
            hrel_rate = 0.0 if hrel_prev is None else (hrel - hrel_prev) / step
            hrel_prev = hrel
            if not released:
                target = np.array(ctl.posture(math.degrees(phi), hrel))
                # where the law will want the vaulter at t_c + h (linear extrapolation of the target), reached on a
                # line from the current position, at most max_speed relative to the hands
                predicted = target if target_prev is None else 2 * target - target_prev
                target_prev = target
                du = ctl.limit_rate((predicted - cur) / h)
                if ctl.wants_release(hrel, hrel_rate, h):
                    m.release()
                    released = True
                    du = np.zeros(2)
                    if verbose:
                        print(f"release requested at t = {t:.4f} s, h_m,rel = {hrel:.3f}")
            else:
                du = np.zeros(2)  # after the release the inputs are not used: hold them
            m.set_inputs(cur[0], cur[1], du[0], du[1])
            if not m.step(t, h, cur, du):
                ok = False
                break
            cur = cur + du * h
            t += h
        h_max, x_at, t_rel = m.real("vault.hMax", "vault.xAtHMax", "vault.releaseTime")
        return {
            "completed": ok,
            "time": t,
            "vault.hMax": h_max,
            "vault.xAtHMax": x_at,
            "vault.valid": m.boolean("vault.valid"),
            "vault.releaseTime": t_rel,
            "discards": m.discards,
            "substeps": m.substeps,
            "messages": list(m.messages),
        }
    finally:
        m.close()


def _default_fmu() -> str:
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    target = os.environ.get("CARGO_TARGET_DIR", "target")
    return os.path.join(root, target, "fmu", "PoleVault.fmu")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu", nargs="?", default=None, help="PoleVault.fmu (default: target/fmu/PoleVault.fmu)")
    ap.add_argument("--step", type=float, default=0.001, help="communication step, s (0.001)")
    ap.add_argument("--swing-delay", type=float, default=0.0, metavar="DEG",
                    help="swing later (> 0) or earlier (< 0), degrees of chord angle (0)")
    ap.add_argument("--release-height", type=float, default=1.1, help="release at this h_m,rel (1.1)")
    ap.add_argument("--max-speed", type=float, default=10.0, help="largest commanded speed rel. to the hands, m/s")
    ap.add_argument("--stop-time", type=float, help="s (default: the FMU's default experiment)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a Real parameter")
    ap.add_argument("-v", "--verbose", action="store_true", help="print the release and the FMU's messages")
    a = ap.parse_args(argv)
    fmu_path = a.fmu or _default_fmu()
    if not os.path.isfile(fmu_path):
        print(f"error: {fmu_path} does not exist (build it: cargo run --release -p fmu-pack)", file=sys.stderr)
        return 2
    sv = {}
    for s in a.set:
        name, _, value = s.partition("=")
        sv[name.strip()] = float(value)
    r = run(fmu_path, a.step, a.swing_delay, a.release_height, a.max_speed, sv, a.stop_time, a.verbose)
    print(f"communication step {a.step * 1e3:g} ms, swing delay {a.swing_delay:g} deg")
    print(f"h_max = {r['vault.hMax']:.4f} m")
    print(f"x at h_max = {r['vault.xAtHMax']:.4f} m")
    print(f"valid = {r['vault.valid']}")
    print(f"release time = {r['vault.releaseTime']:.4f} s")
    print(f"discarded steps = {r['discards']}, sub-steps after a discard = {r['substeps']}")
    if not r["completed"]:
        for msg in r["messages"][-3:]:
            print(msg, file=sys.stderr)
        print(f"stopped at t = {r['time']:.4f} s: a step failed even at the smallest sub-step", file=sys.stderr)
        return 1
    print(f"ran to the stop time {r['time']:.4f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
