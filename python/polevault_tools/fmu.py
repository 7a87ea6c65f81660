"""The FMU from Python (fmpy): its variables by FMI name, a log that records what the FMU says, extraction keyed by
the FMU's hash, one simulation and its headline results.

Variables are always looked up by their FMI name in modelDescription.xml (dotted, lowerCamelCase parts:
``pole.E``, ``vault.hMax``), never by value reference.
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

#: headline quantities: printed by run_reference.py and written per case by the sweeps. Each is the variable's
#: value at the stop time, except energy.residual: the largest absolute value over the run.
HEADLINE = [
    "vault.hMax",
    "vault.xAtHMax",
    "vault.valid",
    "vault.releaseTime",
    "pole.maxChordShortening",
    "energy.residual",
]

STATUS_LABELS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


class Model:
    """The variables of an FMU's model description, by FMI name."""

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

    def names(self, names) -> list[str]:
        """The given names, each checked to be a variable of the FMU (KeyError otherwise)."""
        return [self.variable(n).name for n in names]

    def of_causality(self, *causalities) -> list:
        return [v for v in self.md.modelVariables if v.causality in causalities]

    def shape_names(self) -> list[tuple[str, str]]:
        """(x name, y name) of the pole's shape stations pole.shape.x[i], pole.shape.y[i], from the base to the
        tip."""
        pattern = re.compile(r"^pole\.shape\.([xy])\[(\d+)\]$")
        xs: dict[int, str] = {}
        ys: dict[int, str] = {}
        for v in self.md.modelVariables:
            m = pattern.match(v.name)
            if m:
                (xs if m.group(1) == "x" else ys)[int(m.group(2))] = v.name
        return [(xs[i], ys[i]) for i in sorted(set(xs) & set(ys))]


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


_extracted: dict[tuple[str, str], str] = {}


def digest(data: bytes) -> str:
    """The SHA-256 of an FMU's bytes, hex: the key under which it is extracted and shipped to workers."""
    return hashlib.sha256(data).hexdigest()


def extract(fmu: str | bytes, base: str | None = None, sha256: str | None = None) -> str:
    """Unzips an FMU (a path, or its bytes) once per process into `base` (default: a folder in the system's
    temporary directory) under a folder named by its SHA-256, and returns that folder. Safe against other
    processes extracting the same FMU at the same time."""
    data = fmu if isinstance(fmu, (bytes, bytearray)) else open(fmu, "rb").read()
    sha = sha256 or digest(data)
    if base is None:
        base = os.path.join(tempfile.gettempdir(), f"polevault-fmu-{os.getuid()}")
    cached = _extracted.get((base, sha))
    if cached is not None and os.path.isdir(cached):
        return cached
    os.makedirs(base, exist_ok=True)
    target = os.path.join(base, sha[:16])
    if not os.path.isfile(os.path.join(target, "modelDescription.xml")):
        tmp = tempfile.mkdtemp(dir=base)
        zpath = os.path.join(tmp, f"{MODEL_IDENTIFIER}.fmu")
        with open(zpath, "wb") as f:
            f.write(data)
        fmpy.extract(zpath, os.path.join(tmp, "unzipped"))
        try:
            os.replace(os.path.join(tmp, "unzipped"), target)
        except OSError:
            pass  # another process won the race
        shutil.rmtree(tmp, ignore_errors=True)
    _extracted[(base, sha)] = target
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


def headline(run: Run) -> dict:
    """The headline quantities by FMI name: final values, except energy.residual, the largest absolute value over
    the run."""
    out = {}
    for name in HEADLINE:
        if name == "energy.residual":
            out[name] = float(np.max(np.abs(run.result[name])))
        else:
            out[name] = run.final(name)
    return out


#: The keyframe set of the reference vault (an Enumeration of type ReferenceSet) and the switch with which the FMU
#: applies that set's scenario (the '# scenario:' line of its keyframe file in the FMU's resources/, read by the
#: FMU's own parser) to every parameter the importer does not set.
REFERENCE = "vaulter.reference"
APPLY_SCENARIO = "vaulter.applyScenario"
#: The valid-trial band of vault.valid: calculated parameters of the FMU (m behind the box).
VALID_X_NAMES = ("vault.validXMin", "vault.validXMax")


def reference_sets(model: Model) -> dict[str, int]:
    """The keyframe sets of vaulter.reference, item name -> value, in the order of the model description's
    enumeration (its declared type, ReferenceSet)."""
    t = model.variable(REFERENCE).declaredType
    return {i.name: int(i.value) for i in t.items}


def reference_files(model: Model) -> dict[str, str]:
    """The keyframe file of each item of vaulter.reference, as its description in the model description names it
    ("resources/<file>: ..."): item name -> file name in the FMU's resources/."""
    out = {}
    for i in model.variable(REFERENCE).declaredType.items:
        m = re.match(r"resources/([^\s:]+):", i.description or "")
        if m is None:
            raise ValueError(f"item {i.name} of {REFERENCE}: its description names no file in resources/ "
                             f"({i.description!r})")
        out[i.name] = m.group(1)
    return out


def reference_value(model: Model, reference: str) -> int:
    """The enumeration value of the keyframe set `reference` (KeyError naming the sets otherwise)."""
    sets = reference_sets(model)
    if reference not in sets:
        raise KeyError(f"{reference!r} is not an item of {REFERENCE} ({', '.join(sets)})")
    return sets[reference]


def scenario_start_values(model: Model, reference: str) -> dict:
    """The start values that run the keyframe set `reference` with its scenario: vaulter.reference = the set and
    vaulter.applyScenario = true (the FMU then gives every parameter of the set's scenario line that is not set
    otherwise the scenario's value)."""
    if APPLY_SCENARIO not in model:
        raise KeyError(f"the FMU has no parameter {APPLY_SCENARIO}: it predates the scenarios applied by the FMU; "
                       "rebuild it (cargo run --release -p fmu-pack)")
    return {REFERENCE: reference_value(model, reference), APPLY_SCENARIO: True}


# One log for every instance that only reads values back: fmpy's logger proxy is process-wide and calls the last
# callbacks registered, so those must outlive the instance (see cosim._FmpyLog).
_READ_LOG: LogCapture | None = None


def read_parameters(fmu_dir: str, model: Model | None = None, start_values: dict | None = None,
                    names: list[str] | None = None) -> dict:
    """The values the FMU gives back in initialization mode, after `start_values` were set, for the parameters and
    calculated parameters `names` (default: every parameter): Real as float, Integer and Enumeration as int,
    Boolean as bool. One instance through fmpy's FMU2Slave, freed before returning; raises RuntimeError with what
    the FMU logged when a call fails."""
    from fmpy.fmi2 import FMU2Slave
    from fmpy.simulation import apply_start_values

    global _READ_LOG
    model = model or Model.read(fmu_dir)
    if names is None:
        names = [v.name for v in model.of_causality("parameter")]
    variables = [model.variable(n) for n in names]
    if _READ_LOG is None:
        _READ_LOG = LogCapture()
    log = _READ_LOG
    log.clear()
    fmu = FMU2Slave(guid=model.md.guid, unzipDirectory=fmu_dir,
                    modelIdentifier=model.md.coSimulation.modelIdentifier, instanceName="read-back")
    out: dict = {}
    try:
        fmu.instantiate(callbacks=log.callbacks)
        try:
            fmu.setupExperiment(startTime=0.0)
            rest = apply_start_values(fmu, model.md, dict(start_values or {}))
            if rest:
                raise KeyError(f"not variables of the FMU: {sorted(rest)}")
            fmu.enterInitializationMode()
            by_type: dict[str, list] = {}
            for v in variables:
                by_type.setdefault(v.type, []).append(v)
            for t, vs in by_type.items():
                vrs = [v.valueReference for v in vs]
                if t == "Real":
                    values = [float(x) for x in fmu.getReal(vrs)]
                elif t in ("Integer", "Enumeration"):
                    values = [int(x) for x in fmu.getInteger(vrs)]
                elif t == "Boolean":
                    values = [bool(x) for x in fmu.getBoolean(vrs)]
                else:
                    raise TypeError(f"{vs[0].name}: {t} values are not read back")
                out.update(zip((v.name for v in vs), values))
        finally:
            fmu.freeInstance()
    except Exception as e:
        said = " | ".join(str(r) for r in log.records if r.status >= 1)
        raise RuntimeError(f"{type(e).__name__}: {e}" + (f" | {said}" if said else "")) from e
    return {n: out[n] for n in names}


def _same(a, b) -> bool:
    return a == b or (isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b))


_scenarios: dict[tuple[str, str], dict] = {}


def scenario(fmu_dir: str, reference: str, model: Model | None = None) -> dict:
    """The parameters the keyframe set `reference` (an item of vaulter.reference) was made for, as the FMU applies
    them: vaulter.reference (its enumeration value), then every parameter whose value read back from an instance
    with vaulter.reference = the set and vaulter.applyScenario = true differs from an instance with only
    vaulter.reference = the set, in model-description order (Real: float, Integer and Enumeration: int, Boolean:
    bool). The scenario comes from the FMU alone (its keyframe file in the resources, its parser); a scenario value
    equal to the parameter's default changes nothing and is not listed. Memoised per extracted FMU."""
    key = (os.path.realpath(fmu_dir), reference)
    if key not in _scenarios:
        model = model or Model.read(fmu_dir)
        on = scenario_start_values(model, reference)
        plain = read_parameters(fmu_dir, model, {REFERENCE: on[REFERENCE]})
        applied = read_parameters(fmu_dir, model, on)
        values = {REFERENCE: on[REFERENCE]}
        values.update({k: v for k, v in applied.items()
                       if k not in (REFERENCE, APPLY_SCENARIO) and not _same(v, plain[k])})
        _scenarios[key] = values
    return dict(_scenarios[key])


_bands: dict[str, tuple[float, float]] = {}


def valid_band(fmu_dir: str, model: Model | None = None) -> tuple[float, float]:
    """(vault.validXMin, vault.validXMax): the valid trial's band of x at h_max behind the box, m, read from the FMU
    (calculated parameters) once per extracted FMU."""
    key = os.path.realpath(fmu_dir)
    if key not in _bands:
        model = model or Model.read(fmu_dir)
        missing = [n for n in VALID_X_NAMES if n not in model]
        if missing:
            raise KeyError(f"the FMU has no {' or '.join(missing)}: it predates the valid band as calculated "
                           "parameters; rebuild it (cargo run --release -p fmu-pack)")
        values = read_parameters(fmu_dir, model, names=list(VALID_X_NAMES))
        _bands[key] = (values[VALID_X_NAMES[0]], values[VALID_X_NAMES[1]])
    return _bands[key]


def band_text(band: tuple[float, float]) -> str:
    """The band as the tools print it: "[0, 0.8] m"."""
    return f"[{band[0]:g}, {band[1]:g}] m"


def fmu_message(exc: BaseException) -> str:
    """What the FMU logged (errors and warnings) before `exc`, plus the exception itself."""
    log = getattr(exc, "fmu_log", None)
    parts = [str(r) for r in log.records if r.status >= 1] if log is not None else []
    parts.append(f"{type(exc).__name__}: {exc}")
    return " | ".join(parts)
