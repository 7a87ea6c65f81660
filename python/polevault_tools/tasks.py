"""What runs on a Dask worker (and, for a serial run, in the client's own process).

A study ships the FMU's bytes once per worker, as a worker plugin (`ShipFMU`) that the scheduler hands to every
worker, including workers that join later (a replacement for one that died). Each worker extracts the FMU into
its own temporary directory under a folder named by the FMU's SHA-256; a task carries only that hash and its
case's parameter values, so nothing is read from the client's file system and the task graph stays small.

The functions here live in an installed package (not in a script), so a scheduler and workers started on their own
from the same environment can unpickle the tasks.
"""

from __future__ import annotations

import os
import time

from distributed import WorkerPlugin

from . import fmu as pf

#: columns of a case's row after the case index and the parameters
EXTRA = ["pole.EI"]
RESULT_COLUMNS = ["status", *pf.HEADLINE, *EXTRA, "wall_time", "message"]

# SHA-256 -> (extracted folder, its model description), in this process
_FMUS: dict[str, tuple[str, pf.Model]] = {}


class ShipFMU(WorkerPlugin):
    """Carries the FMU's bytes to each worker once and extracts them into the worker's local (temporary)
    directory, keyed by their SHA-256."""

    def __init__(self, data: bytes):
        self.data = bytes(data)
        self.sha256 = pf.digest(self.data)
        self.name = f"polevault-fmu-{self.sha256[:16]}"

    def setup(self, worker):
        base = os.path.join(worker.local_directory, "polevault-fmu")
        folder = pf.extract(self.data, base=base, sha256=self.sha256)
        _FMUS[self.sha256] = (folder, pf.Model.read(folder))
        self.data = b""  # extracted: the worker need not keep the bytes


def register_local(fmu_dir: str, sha256: str) -> None:
    """Makes an FMU extracted in this process available to `run_case` (the serial executor)."""
    _FMUS[sha256] = (fmu_dir, pf.Model.read(fmu_dir))


def shipped(sha256: str) -> tuple[str, pf.Model]:
    try:
        return _FMUS[sha256]
    except KeyError:
        raise RuntimeError(
            f"the FMU {sha256[:16]} was not shipped to this worker (register the ShipFMU plugin first)"
        ) from None


def case_row(fmu_dir: str, model: pf.Model, case: dict, index: int = 0, stop_time: float | None = None) -> dict:
    """One case: the default experiment with the case's start values. Returns the row for the results table and
    never raises: a failure becomes status 'failed' with the FMU's logged message."""
    row = {"case": index, **case}
    t0 = time.perf_counter()
    try:
        run = pf.simulate(fmu_dir, model=model, start_values=case, output=[*pf.HEADLINE, *EXTRA], stop_time=stop_time)
        row.update(pf.headline(run))
        for name in EXTRA:
            row[name] = run.final(name)
        row["message"] = "; ".join(str(r) for r in run.log.records if r.status >= 1)
        # A step the FMU discarded ends the run early (fmpy stops cleanly, it does not raise): the case failed.
        stop = stop_time if stop_time is not None else float(model.md.defaultExperiment.stopTime)
        t_last = float(run.result["time"][-1])
        if t_last < stop - 1e-9 * max(1.0, abs(stop)):
            row["status"] = "failed"
            row["message"] = f"stopped at t = {t_last} s before the stop time {stop} s: " + row["message"]
        else:
            row["status"] = "ok"
    except Exception as e:  # the sweep goes on
        row["status"] = "failed"
        row["message"] = pf.fmu_message(e)
        for key in [*pf.HEADLINE, *EXTRA]:
            row.setdefault(key, float("nan"))
    row["wall_time"] = time.perf_counter() - t0
    return row


def run_case(sha256: str, case: dict, index: int = 0, stop_time: float | None = None) -> dict:
    """The Dask task: one case with the FMU shipped under `sha256`."""
    fmu_dir, model = shipped(sha256)
    return case_row(fmu_dir, model, case, index, stop_time)


def attempts(keys, dask_scheduler=None) -> dict:
    """Run on the scheduler: for each task key, how often it was rescheduled because its worker died
    (`suspicious`) and how many of its exception retries are left."""
    out = {}
    for k in keys:
        ts = dask_scheduler.tasks.get(k)
        out[k] = (int(getattr(ts, "suspicious", 0) or 0), int(getattr(ts, "retries", 0) or 0)) if ts else (0, 0)
    return out
