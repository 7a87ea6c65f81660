"""Helpers shared by the PoleVault scripts and the Python tests.

Variables are always looked up by name in the FMU's modelDescription.xml, never by value reference.
`ROLES` maps the quantities the scripts need to the variable names of the FMU (the first candidate that exists
wins), so a renamed variable is fixed in one place.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import tempfile
import time
from ctypes import byref
from dataclasses import dataclass, field

import fmpy
import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import (
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

MODEL_IDENTIFIER = "PoleVault"

# role -> candidate variable names, in order of preference
ROLES: dict[str, list[str]] = {
    # parameters
    "E": ["pole.E"],
    "pole_length": ["pole.length"],
    "pole_radius": ["pole.radius"],
    "pole_thickness": ["pole.thickness"],
    "time_step": ["solver.timeStep"],
    "motion_source": ["vaulter.motionSource"],
    # calculated parameters
    "EI": ["pole.EI"],
    # inputs
    "x_rel_in": ["input.xRel"],
    "y_rel_in": ["input.yRel"],
    "release_in": ["input.release"],
    # outputs
    "mass_x": ["mass.x"],
    "mass_y": ["mass.y"],
    "mass_vx": ["mass.vx"],
    "mass_vy": ["mass.vy"],
    "tip_x": ["tip.x"],
    "tip_y": ["tip.y"],
    "x_rel": ["vaulter.xRel"],
    "y_rel": ["vaulter.yRel"],
    "h_max": ["vault.hMax", "h_max"],
    "x_at_h_max": ["vault.xAtHMax", "x_at_h_max"],
    "valid": ["vault.valid", "valid"],
    "released": ["vault.released", "released"],
    "release_time": ["vault.releaseTime", "release_time"],
    "phase": ["vault.phase", "phase"],
    "chord_shortening": ["pole.chordShortening"],
    "max_chord_shortening": ["pole.maxChordShortening"],
    "e_kin_mass": ["energy.kineticMass"],
    "e_kin_pole": ["energy.kineticPole"],
    "e_strain": ["energy.strain"],
    "e_pot": ["energy.potential"],
    "w_connector": ["energy.connectorWork"],
    "e_residual": ["energy.residual"],
}

#: headline quantities: printed by run_reference.py and written per case by sweep.py
HEADLINE = ["h_max", "x_at_h_max", "valid", "release_time", "max_chord_shortening", "e_residual"]

STATUS_LABELS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


class Model:
    """The variables of an FMU's model description, by name and by role."""

    def __init__(self, model_description):
        self.md = model_description
        self.by_name = {v.name: v for v in model_description.modelVariables}

    @classmethod
    def read(cls, fmu_path: str) -> "Model":
        return cls(read_model_description(fmu_path))

    def __contains__(self, name: str) -> bool:
        return name in self.by_name

    def variable(self, name: str):
        try:
            return self.by_name[name]
        except KeyError:
            raise KeyError(f"the FMU has no variable {name!r}") from None

    def vr(self, name: str) -> int:
        return self.variable(name).valueReference

    def name(self, role: str, required: bool = True) -> str | None:
        """The FMU's variable name for a role of ROLES (or the role itself if it is a variable name)."""
        if role in self.by_name:
            return role
        for candidate in ROLES.get(role, []):
            if candidate in self.by_name:
                return candidate
        if required:
            raise KeyError(
                f"the FMU has no variable for {role!r} (tried {ROLES.get(role, [role])})"
            )
        return None

    def names(self, roles) -> list[str]:
        return [n for n in (self.name(r, required=False) for r in roles) if n is not None]

    def of_causality(self, *causalities) -> list:
        return [v for v in self.md.modelVariables if v.causality in causalities]

    def shape_names(self) -> list[tuple[str, str]]:
        """(x name, y name) of the pole's shape stations, ordered from the base to the tip."""
        pattern = re.compile(r"^(.*shape.*?)[._]?([xy])\[(\d+)\]$|^(.*shape.*?)\[(\d+)\][._]?([xy])$")
        xs: dict[int, str] = {}
        ys: dict[int, str] = {}
        for v in self.md.modelVariables:
            m = pattern.match(v.name)
            if not m:
                continue
            if m.group(2):
                axis, index = m.group(2), int(m.group(3))
            else:
                axis, index = m.group(6), int(m.group(5))
            (xs if axis == "x" else ys)[index] = v.name
        stations = sorted(set(xs) & set(ys))
        return [(xs[i], ys[i]) for i in stations]


@dataclass
class LogRecord:
    instance: str
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        label = STATUS_LABELS[self.status] if 0 <= self.status < len(STATUS_LABELS) else str(self.status)
        return f"[{label}] [{self.category}] {self.message}"


@dataclass
class LogCapture:
    """fmi2CallbackFunctions whose logger records every message the FMU sends (formatted by fmpy's proxy)."""

    echo: bool = False
    records: list[LogRecord] = field(default_factory=list)

    def __post_init__(self):
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(self.callbacks))

    def _log(self, env, instance, status, category, message):
        rec = LogRecord(
            (instance or b"").decode("utf-8", "replace"),
            int(status),
            (category or b"").decode("utf-8", "replace"),
            (message or b"").decode("utf-8", "replace"),
        )
        self.records.append(rec)
        if self.echo:
            print(rec)

    # the signature simulate_fmu(logger=...) expects
    def __call__(self, env, instance, status, category, message):
        self._log(env, instance, status, category, message)

    def text(self) -> str:
        return "\n".join(str(r) for r in self.records)

    def errors(self) -> list[LogRecord]:
        return [r for r in self.records if r.status >= 2]

    def clear(self):
        self.records.clear()


_extracted: dict[str, str] = {}


def extract(fmu: str | bytes) -> str:
    """Unzips an FMU (a path, or its bytes) once per process into a cache folder keyed by its SHA-256."""
    data = fmu if isinstance(fmu, (bytes, bytearray)) else open(fmu, "rb").read()
    digest = hashlib.sha256(data).hexdigest()
    if digest in _extracted and os.path.isdir(_extracted[digest]):
        return _extracted[digest]
    base = os.path.join(tempfile.gettempdir(), f"polevault-fmu-{os.getuid()}")
    os.makedirs(base, exist_ok=True)
    target = os.path.join(base, digest[:16])
    if not os.path.isfile(os.path.join(target, "modelDescription.xml")):
        tmp = tempfile.mkdtemp(dir=base)
        zpath = os.path.join(tmp, "PoleVault.fmu")
        with open(zpath, "wb") as f:
            f.write(data)
        fmpy.extract(zpath, os.path.join(tmp, "unzipped"))
        try:
            os.replace(os.path.join(tmp, "unzipped"), target)
        except OSError:
            pass  # another process won the race
        shutil.rmtree(tmp, ignore_errors=True)
    _extracted[digest] = target
    return target


@dataclass
class Run:
    result: np.ndarray
    log: LogCapture
    wall_time: float
    stop_time: float

    def final(self, name: str):
        v = self.result[name][-1]
        return bool(v) if self.result.dtype[name] == np.bool_ else float(v)


def simulate(
    fmu_dir: str,
    model: Model | None = None,
    start_values: dict | None = None,
    output: list[str] | None = None,
    stop_time: float | None = None,
    output_interval: float | None = None,
    debug_logging: bool = False,
    echo_log: bool = False,
) -> Run:
    """Runs the default experiment (or the given stop time) with fmpy.simulate_fmu and records every output
    (plus the calculated parameters) unless `output` is given. Raises on failure; the FMU's log is attached to
    the exception as `.fmu_log`."""
    model = model or Model.read(fmu_dir)
    if output is None:
        output = [v.name for v in model.of_causality("output", "calculatedParameter")]
    log = LogCapture(echo=echo_log)
    t0 = time.perf_counter()
    try:
        result = fmpy.simulate_fmu(
            fmu_dir,
            model_description=model.md,
            start_values=dict(start_values or {}),
            output=output,
            stop_time=stop_time,
            output_interval=output_interval,
            debug_logging=debug_logging,
            logger=log,
        )
    except Exception as e:  # attach what the FMU said
        e.fmu_log = log
        raise
    wall = time.perf_counter() - t0
    stop = stop_time if stop_time is not None else float(result["time"][-1])
    return Run(result=result, log=log, wall_time=wall, stop_time=stop)


def headline(run: Run, model: Model) -> dict:
    """Final values of the headline quantities (NaN where the FMU lacks one); the energy residual is the largest
    absolute value over the run."""
    out = {}
    for role in HEADLINE:
        name = model.name(role, required=False)
        if name is None or name not in run.result.dtype.names:
            out[role] = float("nan")
        elif role == "e_residual":
            out[role] = float(np.max(np.abs(run.result[name])))
        else:
            out[role] = run.final(name)
    return out


def fmu_message(exc: BaseException) -> str:
    """What the FMU logged (errors and warnings) before `exc`, plus the exception itself."""
    log = getattr(exc, "fmu_log", None)
    parts = [str(r) for r in log.records if r.status >= 1] if log is not None else []
    parts.append(f"{type(exc).__name__}: {exc}")
    return " | ".join(parts)
