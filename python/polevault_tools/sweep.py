"""Design studies with PoleVault.fmu on Dask.

Runs the FMU's default experiment once per case, each case a Dask task, and writes one CSV row per case with the
headline results as the results arrive. The FMU's bytes go to each worker once (a worker plugin); the tasks are
functions of this installed package, so any scheduler and workers started from the same environment run them.

A case that fails in the FMU is a row with status 'failed' and the FMU's logged message; a case whose task could
not be run (its workers kept dying) is a row with status 'error'. A worker that dies mid-sweep loses no case:
the scheduler reschedules its tasks on the other workers (counted as retried). --resume skips the cases already in
the table (matched by their parameter values; 'error' rows are run again).

Examples:
    polevault-sweep target/fmu/PoleVault.fmu --grid pole.E=30e9:45e9:16
    polevault-sweep target/fmu/PoleVault.fmu --grid pole.E=35e9,40e9 --grid vaulter.takeoffSpeed=7.5:8.5:3
    polevault-sweep target/fmu/PoleVault.fmu --grid pole.E=30e9:45e9:16 --scheduler tcp://127.0.0.1:8786
    polevault-sweep target/fmu/PoleVault.fmu --cases cases.csv --scheduler tcp://10.0.0.5:8786 --resume

Grid syntax: NAME=START:STOP:N (N values from START to STOP inclusive), NAME=V1,V2,... or NAME=V. Several
--grid options make the Cartesian product. A cases CSV has one column per parameter name and one row per case.

The last line counts the cases: "16 cases: 15 succeeded, 1 failed, 2 retried". Exit code: 0 when every case has
a row and at least one succeeded; 1 when no case succeeded; 2 for a bad parameter, table, scheduler or workers;
3 when some case could not be run (status 'error': rerun with --resume).
"""

from __future__ import annotations

import argparse
import csv
import itertools
import math
import os
import sys
import time
import uuid
from dataclasses import dataclass, field

from . import fmu as pf
from . import tasks
from .tasks import RESULT_COLUMNS

EXIT_ALL_FAILED = 1
EXIT_LOST = 3


def _number(text: str):
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    try:
        return int(t)
    except ValueError:
        return float(t)


def parse_grid(spec: str) -> tuple[str, list]:
    """'pole.E=30e9:45e9:16' -> ('pole.E', [30e9, 31e9, ..., 45e9]); 'x=1,2,3' -> ('x', [1, 2, 3])."""
    if "=" not in spec:
        raise ValueError(f"grid {spec!r}: expected NAME=START:STOP:N or NAME=V1,V2,...")
    name, values = spec.split("=", 1)
    name = name.strip()
    if not name:
        raise ValueError(f"grid {spec!r}: no parameter name")
    if ":" in values:
        parts = values.split(":")
        if len(parts) != 3:
            raise ValueError(f"grid {spec!r}: a range is START:STOP:N")
        start, stop, n = float(parts[0]), float(parts[1]), int(parts[2])
        if n < 1:
            raise ValueError(f"grid {spec!r}: N must be >= 1")
        if n == 1:
            return name, [start]
        return name, [start + (stop - start) * i / (n - 1) for i in range(n)]
    vals = [_number(v) for v in values.split(",") if v.strip()]
    if not vals:
        raise ValueError(f"grid {spec!r}: no values")
    return name, vals


def grid_cases(grids: list[tuple[str, list]], fixed: dict | None = None) -> list[dict]:
    names = [g[0] for g in grids]
    if len(set(names)) != len(names):
        raise ValueError(f"a parameter appears in two grids: {names}")
    cases = []
    for combo in itertools.product(*[g[1] for g in grids]):
        case = dict(fixed or {})
        case.update(zip(names, combo))
        cases.append(case)
    return cases


def read_cases(path: str, fixed: dict | None = None) -> list[dict]:
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f)]
    if not rows:
        raise ValueError(f"{path}: no cases")
    cases = []
    for r in rows:
        case = dict(fixed or {})
        case.update({k.strip(): _number(v) for k, v in r.items() if k and v is not None and v.strip() != ""})
        cases.append(case)
    return cases


def check_parameters(model: pf.Model, cases: list[dict]) -> None:
    """Every name of every case must be a parameter (or input) of the FMU, settable before initialization."""
    for name in sorted({k for c in cases for k in c}):
        v = model.variable(name)
        if v.causality not in ("parameter", "input"):
            raise ValueError(f"{name} is a {v.causality}, not a parameter: it cannot be swept")


def parameter_names(cases: list[dict]) -> list[str]:
    names: list[str] = []
    for c in cases:
        for k in c:
            if k not in names:
                names.append(k)
    return names


def _canonical(v):
    if isinstance(v, bool) or v is None:
        return v
    if isinstance(v, (int, float)):
        return float(v)
    return str(v)


def case_key(case: dict, params: list[str]) -> tuple:
    """A case's identity for --resume: its parameter values (numbers compared as floats)."""
    return tuple(_canonical(case.get(p)) for p in params)


# --- the results table -------------------------------------------------------------------------------------------
def _cell(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else repr(v)  # repr round-trips exactly
    if v is None:
        return ""
    return str(v)


def columns_of(params: list[str]) -> list[str]:
    return ["case", *params, *RESULT_COLUMNS]


def write_results(rows: list[dict], path: str, params: list[str] | None = None) -> list[str]:
    """Writes a whole results table (atomically); returns its columns: case, the parameters, then RESULT_COLUMNS."""
    if params is None:
        params = [k for k in parameter_names(rows) if k != "case" and k not in RESULT_COLUMNS]
    columns = columns_of(params)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([_cell(r.get(c)) for c in columns])
    os.replace(tmp, path)
    return columns


def read_results(path: str) -> list[dict]:
    """Reads a results CSV back, converting numbers and booleans."""
    out = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                if v is None:  # a line cut short
                    row[k] = None
                elif k in ("status", "message"):
                    row[k] = v
                elif v == "":
                    row[k] = None
                else:
                    try:
                        row[k] = _number(v)
                    except ValueError:
                        row[k] = v
            out.append(row)
    return out


class ResultsTable:
    """The results CSV, appended to (and flushed) row by row as the cases finish, rewritten ordered by case index
    when the sweep ends. With `resume`, the rows already there for cases of this sweep are kept (an 'error' row
    is a case to run again)."""

    def __init__(self, path: str, params: list[str], cases: list[dict], resume: bool = False):
        self.path, self.params, self.columns = path, params, columns_of(params)
        self.rows: dict[int, dict] = {}
        index_of = {case_key(c, params): i for i, c in enumerate(cases)}
        if resume and os.path.isfile(path) and os.path.getsize(path) > 0:
            with open(path, newline="") as f:
                header = next(csv.reader(f), [])
            if header != self.columns:
                raise ValueError(f"--resume: {path} has the columns {header}, this sweep writes {self.columns}")
            for row in read_results(path):
                if row.get("message") is None or row.get("status") not in ("ok", "failed", "error"):
                    continue  # a line cut short when the sweep was killed: run the case again
                key = case_key(row, params)
                if key not in index_of:
                    raise ValueError(
                        f"--resume: {path} holds a row that is no case of this sweep "
                        f"({dict(zip(params, key))}); write to another --out"
                    )
                if row.get("status") in ("ok", "failed"):
                    row["case"] = index_of[key]
                    self.rows[row["case"]] = row
            with open(path, "rb") as f:
                f.seek(-1, os.SEEK_END)
                cut = f.read(1) != b"\n"
            self._file = open(path, "a", newline="")
            if cut:
                self._file.write("\n")
        else:
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            self._file = open(path, "w", newline="")
            csv.writer(self._file).writerow(self.columns)
            self._file.flush()
        self._writer = csv.writer(self._file)

    def done(self, index: int) -> bool:
        return index in self.rows

    def add(self, row: dict) -> None:
        self.rows[row["case"]] = row
        self._writer.writerow([_cell(row.get(c)) for c in self.columns])
        self._file.flush()

    def close(self) -> list[dict]:
        if not self._file.closed:
            self._file.close()
            rows = [self.rows[i] for i in sorted(self.rows)]
            write_results(rows, self.path, self.params)
        return [self.rows[i] for i in sorted(self.rows)]


# --- running -----------------------------------------------------------------------------------------------------
@dataclass
class SweepResult:
    rows: list[dict]  # every case of the sweep that has a row, ordered by case index
    ran: int = 0  # cases run by this call (the others were in the table already)
    retried: int = 0  # cases rescheduled after their worker died, or retried after an exception
    startup: float = 0.0  # cluster start or connection, s
    compute: float = 0.0  # shipping the FMU, the tasks and their results, s
    ship: float = 0.0  # of which shipping the FMU to the workers, s
    workers: int = 0
    counts: dict = field(default_factory=dict)

    @property
    def succeeded(self) -> int:
        return sum(r["status"] == "ok" for r in self.rows)

    @property
    def failed(self) -> int:
        return sum(r["status"] != "ok" for r in self.rows)

    @property
    def lost(self) -> int:
        return sum(r["status"] == "error" for r in self.rows)

    def exit_code(self) -> int:
        if self.lost:
            return EXIT_LOST
        if self.rows and self.succeeded == 0:
            return EXIT_ALL_FAILED
        return 0

    def summary(self) -> str:
        return f"{len(self.rows)} cases: {self.succeeded} succeeded, {self.failed} failed, {self.retried} retried"


def _error_row(index: int, case: dict, message: str) -> dict:
    row = {"case": index, **case, "status": "error", "message": message}
    for key in [*pf.HEADLINE, *tasks.EXTRA]:
        row[key] = float("nan")
    return row


def _progress(total: int, enabled: bool):
    if not enabled:
        return None
    from tqdm import tqdm

    # disable=None: a bar on a terminal, nothing in a log file
    return tqdm(total=total, desc="cases", unit="case", file=sys.stderr, disable=None)


def _run_dask(client, data: bytes, todo, stop_time, add, bar, retries: int) -> tuple[int, float]:
    """Ships the FMU, submits the cases, hands each row to `add` as it arrives; returns how many cases were
    retried and the time the FMU took to reach (and be extracted by) every worker."""
    from dask.distributed import as_completed

    t0 = time.perf_counter()
    plugin = tasks.ShipFMU(data)
    try:
        client.register_plugin(plugin)  # returns once every current worker has extracted it
    except Exception as e:
        raise RuntimeError(
            f"the workers could not take the FMU ({type(e).__name__}: {e}); do they run in this project's "
            "environment, with polevault_tools installed (source scripts/venv.sh)?"
        ) from e
    ship = time.perf_counter() - t0
    token = uuid.uuid4().hex[:12]
    case_of = {}
    futures = []
    for i, c in todo:
        f = client.submit(
            tasks.run_case, plugin.sha256, c, i, stop_time, key=f"polevault-case-{i}-{token}", pure=False,
            retries=retries,
        )
        case_of[f.key] = (i, c)
        futures.append(f)
    retried = 0
    pending = as_completed(futures, with_results=False)
    del futures  # each future is released once its row is written: a dying worker then loses no finished case
    ask_scheduler = True
    for batch in pending.batches():
        counts = {}
        if ask_scheduler:
            try:
                counts = client.run_on_scheduler(tasks.attempts, keys=[f.key for f in batch])
            except Exception as e:  # a scheduler without this package: no retry counts, the sweep goes on
                print(f"warning: the scheduler cannot count retries ({type(e).__name__}: {e})", file=sys.stderr)
                ask_scheduler = False
        finished = [f for f in batch if f.status == "finished"]
        got = client.gather({f.key: f for f in finished}, errors="skip") if finished else {}
        for f in batch:
            i, c = case_of[f.key]
            suspicious, retries_left = counts.get(f.key, (0, retries))
            if suspicious > 0 or retries_left < retries:
                retried += 1
            if f.key in got:
                row = got[f.key]
            else:
                try:
                    exc = f.exception()
                    message = f"task failed: {type(exc).__name__}: {exc}"
                except Exception as e:  # cancelled, or the result was lost
                    message = f"task failed: {type(e).__name__}: {e}"
                row = _error_row(i, c, message)
            add(row)
            if bar is not None:
                bar.update(1)
            f.release()
    return retried, ship


def run_sweep(
    fmu_path: str,
    cases: list[dict],
    scheduler: str | None = None,
    n_workers: int = 2,
    progress: bool = True,
    stop_time: float | None = None,
    client=None,
    executor: str = "dask",
    out: str | None = None,
    resume: bool = False,
    retries: int = 2,
    wait_for_workers: float = 60.0,
) -> SweepResult:
    """Runs every case (or, with `resume`, those not yet in the table `out`) and returns the rows ordered by case
    index. executor='dask' (default) uses `client`, a Client of `scheduler`, or a LocalCluster of `n_workers`
    processes; executor='serial' runs in this process. With `out`, each row is written as it arrives."""
    t_start = time.perf_counter()
    with open(fmu_path, "rb") as f:
        data = f.read()
    check_parameters(pf.Model.read(fmu_path), cases)
    if executor not in ("dask", "serial"):
        raise ValueError(f"unknown executor {executor!r}")
    params = parameter_names(cases)
    if resume and out is None:
        raise ValueError("resume needs the results table (out)")
    table = ResultsTable(out, params, cases, resume=resume) if out else None
    collected: dict[int, dict] = dict(table.rows) if table else {}

    def add(row):
        collected[row["case"]] = row
        if table is not None:
            table.add(row)

    todo = [(i, c) for i, c in enumerate(cases) if i not in collected]
    result = SweepResult(rows=[], ran=len(todo))
    bar = _progress(len(todo), progress and bool(todo))
    own_client = own_cluster = None
    try:
        if executor == "serial" or not todo:
            result.startup = time.perf_counter() - t_start
            t0 = time.perf_counter()
            if todo:
                sha = pf.digest(data)
                fmu_dir = pf.extract(data, sha256=sha)
                tasks.register_local(fmu_dir, sha)
                for i, c in todo:
                    add(tasks.run_case(sha, c, i, stop_time))
                    if bar is not None:
                        bar.update(1)
            result.compute = time.perf_counter() - t0
        else:
            from dask.distributed import Client, LocalCluster

            if client is None:
                if scheduler:
                    client = own_client = Client(scheduler, timeout=30)
                    client.wait_for_workers(1, timeout=wait_for_workers)
                else:
                    own_cluster = LocalCluster(
                        n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None
                    )
                    client = own_client = Client(own_cluster)
            result.workers = len(client.scheduler_info().get("workers", {}))
            result.startup = time.perf_counter() - t_start
            t0 = time.perf_counter()
            result.retried, result.ship = _run_dask(client, data, todo, stop_time, add, bar, retries)
            result.compute = time.perf_counter() - t0
    finally:
        if bar is not None:
            bar.close()
        if table is not None:
            table.close()
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    result.rows = [collected[i] for i in sorted(collected)]
    return result


def parse_sets(specs: list[str]) -> dict:
    fixed = {}
    for s in specs:
        name, values = parse_grid(s)
        if len(values) != 1:
            raise ValueError(f"--set {s}: one value")
        fixed[name] = values[0]
    return fixed


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="polevault-sweep", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("fmu", help="path of PoleVault.fmu")
    ap.add_argument("--grid", action="append", default=[], metavar="NAME=START:STOP:N", help="a grid axis")
    ap.add_argument("--cases", metavar="CSV", help="a CSV of cases (one column per parameter)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a parameter for every case")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler, tcp://HOST:PORT (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    ap.add_argument("--stop-time", type=float, help="stop time (default: the FMU's default experiment)")
    ap.add_argument("--out", default="results/sweep.csv", help="results CSV (default results/sweep.csv)")
    ap.add_argument("--resume", action="store_true", help="skip the cases already in --out (by parameter values)")
    ap.add_argument("--retries", type=int, default=2, help="retries of a task that raised (default 2)")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)

    try:
        fixed = parse_sets(a.set)
        if a.cases and a.grid:
            ap.error("give --grid or --cases, not both")
        if a.cases:
            cases = read_cases(a.cases, fixed)
        elif a.grid:
            cases = grid_cases([parse_grid(g) for g in a.grid], fixed)
        else:
            ap.error("nothing to sweep: give --grid or --cases")
    except ValueError as e:
        ap.error(str(e))

    t0 = time.perf_counter()
    try:
        r = run_sweep(
            a.fmu,
            cases,
            scheduler=a.scheduler,
            n_workers=a.workers,
            progress=not a.no_progress,
            stop_time=a.stop_time,
            executor="serial" if a.serial else "dask",
            out=a.out,
            resume=a.resume,
            retries=a.retries,
        )
    except (KeyError, ValueError, OSError, TimeoutError, RuntimeError) as e:  # a bad name, table or scheduler
        print(f"error: {e}", file=sys.stderr)
        return 2
    wall = time.perf_counter() - t0
    where = "in this process" if a.serial else (f"on {a.scheduler}" if a.scheduler else "on a LocalCluster")
    print(
        f"ran {r.ran} cases {where} in {wall:.2f} s ({r.startup:.2f} s start-up, {r.compute:.2f} s running the "
        f"cases), {len(cases) - r.ran} already in the table; results in {a.out}"
    )
    for row in r.rows:
        if row["status"] != "ok":
            print(f"  case {row['case']} {row['status']}: {row['message']}")
    print(r.summary())
    return r.exit_code()
