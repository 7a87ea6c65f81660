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


#: The keyframe file of each item of vaulter.reference, in the FMU's resources/ (ReferenceSet::file_name in Rust;
#: tests/python/test_simulate.py checks it against the FMU's enumeration and resources).
REFERENCE_FILES = {
    "drucker2018": "reference_vault.csv",
    "retimed": "retimed_vault.csv",
    "realTime": "realtime_vault.csv",
}
SCENARIO_DIRECTIVE = "scenario:"


def scenario(fmu_dir: str, reference: str) -> dict:
    """The parameters the keyframe set `reference` (an item of vaulter.reference) was made for: its file's
    `# scenario: name=value ...` lines, as start values typed by the model description (Real: float, Integer:
    int, Enumeration: the item's value, Boolean: bool), with vaulter.reference itself, so that the dict is the
    whole scenario."""
    import xml.etree.ElementTree as ET

    if reference not in REFERENCE_FILES:
        raise KeyError(f"{reference!r} is not an item of vaulter.reference ({', '.join(REFERENCE_FILES)})")
    md = ET.parse(os.path.join(fmu_dir, "modelDescription.xml")).getroot()
    enums = {t.get("name"): {i.get("name"): int(i.get("value")) for i in t.iter("Item")}
             for t in md.iter("SimpleType")}
    variables = {v.get("name"): v for v in md.iter("ScalarVariable")}

    def typed(name: str, text: str):
        v = variables.get(name)
        if v is None:
            raise ValueError(f"scenario of {reference}: {name} is not a variable of this FMU")
        t = next(iter(v))
        if t.tag == "Enumeration":
            items = enums[t.get("declaredType")]
            if text in items:
                return items[text]
            return int(text)
        if t.tag == "Integer":
            return int(text)
        if t.tag == "Boolean":
            return text.lower() in ("true", "1")
        return float(text)

    values = {"vaulter.reference": typed("vaulter.reference", reference)}
    path = os.path.join(fmu_dir, "resources", REFERENCE_FILES[reference])
    with open(path, encoding="utf-8") as f:
        for line in f:
            t = line.strip()
            if not t.startswith("#"):
                continue
            body = t[1:].strip()
            if body.startswith(SCENARIO_DIRECTIVE):
                for item in body[len(SCENARIO_DIRECTIVE):].split():
                    name, sep, value = item.partition("=")
                    if not sep:
                        raise ValueError(f"{path}: scenario item {item!r} is not name=value")
                    values[name] = typed(name, value)
    return values


def fmu_message(exc: BaseException) -> str:
    """What the FMU logged (errors and warnings) before `exc`, plus the exception itself."""
    log = getattr(exc, "fmu_log", None)
    parts = [str(r) for r in log.records if r.status >= 1] if log is not None else []
    parts.append(f"{type(exc).__name__}: {exc}")
    return " | ".join(parts)
