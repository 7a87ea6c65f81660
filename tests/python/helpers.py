"""A thin wrapper around fmpy's low-level FMU2Slave for the tests: variables by name, a log that records what
the FMU says, and raw calls that return the fmi2Status instead of raising."""

from __future__ import annotations

import ctypes
import math
import struct

import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2Boolean,
    fmi2Discard,
    fmi2Error,
    fmi2LastSuccessfulTime,
    fmi2OK,
    fmi2Real,
    fmi2Terminated,
    fmi2ValueReference,
)

from polevault_tools import fmu as pf

__all__ = [
    "Slave",
    "FMICallException",
    "fmi2OK",
    "fmi2Discard",
    "fmi2Error",
    "bits",
]


def bits(values) -> bytes:
    """The exact bit pattern of a list of numbers, to compare runs bit for bit (NaN == NaN, -0.0 != 0.0)."""
    return np.asarray(values, dtype=np.float64).tobytes()


class Slave:
    """One instance of the FMU through fmpy.fmi2.FMU2Slave."""

    def __init__(
        self,
        fmu_dir: str,
        model: pf.Model,
        name: str = "instance",
        logging_on: bool = False,
        guid: str | None = None,
        instantiate: bool = True,
    ):
        self.model = model
        self.log = pf.LogCapture()
        self.fmu = FMU2Slave(
            guid=model.md.guid if guid is None else guid,
            unzipDirectory=fmu_dir,
            modelIdentifier=model.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.freed = False
        self.time = 0.0
        if instantiate:
            self.fmu.instantiate(callbacks=self.log.callbacks, loggingOn=logging_on)

    # --- lifecycle -------------------------------------------------------------------------------------------
    def init(self, start_values: dict | None = None, start_time: float = 0.0, stop_time: float | None = None):
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        for name, value in (start_values or {}).items():
            self.set(name, value)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start_time
        return self

    def free(self):
        if not self.freed:
            self.freed = True
            self.fmu.freeInstance()

    # --- values by name --------------------------------------------------------------------------------------
    def _type(self, name):
        return self.model.variable(name).type

    def get(self, name: str):
        vr = [self.model.vr(name)]
        t = self._type(name)
        if t == "Real":
            return self.fmu.getReal(vr)[0]
        if t in ("Integer", "Enumeration"):
            return self.fmu.getInteger(vr)[0]
        if t == "Boolean":
            return self.fmu.getBoolean(vr)[0]
        return self.fmu.getString(vr)[0]

    def set(self, name: str, value):
        vr = [self.model.vr(name)]
        t = self._type(name)
        if t == "Real":
            self.fmu.setReal(vr, [float(value)])
        elif t in ("Integer", "Enumeration"):
            self.fmu.setInteger(vr, [int(value)])
        elif t == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
        else:
            self.fmu.setString(vr, [str(value)])

    def outputs(self) -> list[float]:
        """Every output, as floats, in model-description order."""
        vals = []
        for v in self.model.of_causality("output"):
            x = self.get(v.name)
            vals.append(float(x))
        return vals

    # --- stepping --------------------------------------------------------------------------------------------
    def step(self, h: float):
        self.fmu.doStep(self.time, h)
        self.time += h

    def run(self, n: int, h: float) -> list[list[float]]:
        """n communication steps of h; the outputs after each."""
        out = []
        for _ in range(n):
            self.step(h)
            out.append(self.outputs())
        return out

    def raw(self, function: str, *args) -> int:
        """Calls an FMI function directly and returns its status (fmpy's wrapper would raise above Warning)."""
        return self.fmu._functions[function](*args)

    def do_step_status(self, t: float, h: float) -> int:
        return self.raw("fmi2DoStep", self.fmu.component, t, h, 1)

    def last_successful_time(self) -> float:
        value = fmi2Real(math.nan)
        status = self.raw("fmi2GetRealStatus", self.fmu.component, fmi2LastSuccessfulTime, ctypes.byref(value))
        assert status == fmi2OK, f"fmi2GetRealStatus(fmi2LastSuccessfulTime) returned {status}"
        return value.value

    def terminated(self) -> bool:
        value = fmi2Boolean(0)
        status = self.raw("fmi2GetBooleanStatus", self.fmu.component, fmi2Terminated, ctypes.byref(value))
        assert status == fmi2OK, f"fmi2GetBooleanStatus(fmi2Terminated) returned {status}"
        return bool(value.value)

    def raw_get_real(self, vrs) -> tuple[int, list[float]]:
        arr = (fmi2ValueReference * len(vrs))(*vrs)
        val = (fmi2Real * len(vrs))()
        status = self.raw("fmi2GetReal", self.fmu.component, arr, len(vrs), val)
        return status, list(val)

    # --- log -------------------------------------------------------------------------------------------------
    def logged(self, *needles: str, min_status: int = 0) -> list[pf.LogRecord]:
        return [
            r
            for r in self.log.records
            if r.status >= min_status and all(n.lower() in r.message.lower() for n in needles)
        ]

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.free()


def pack_doubles(values) -> str:
    return struct.pack(f"<{len(values)}d", *values).hex()
