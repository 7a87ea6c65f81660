#!/usr/bin/env python3
"""Design studies with PoleVault.fmu on Dask.

Runs the FMU's default experiment once per case, each case in a Dask task that instantiates the FMU, and writes
one CSV row per case with the headline results. A case that fails is reported with the FMU's logged message and
does not stop the sweep.

Examples:
    python scripts/sweep.py target/fmu/PoleVault.fmu --grid pole.E=30e9:45e9:16
    python scripts/sweep.py target/fmu/PoleVault.fmu --grid pole.E=35e9,40e9 --grid vaulter.takeoffSpeed=7.5:8.5:3
    python scripts/sweep.py target/fmu/PoleVault.fmu --cases cases.csv --scheduler tcp://10.0.0.5:8786

Grid syntax: NAME=START:STOP:N (N values from START to STOP inclusive), NAME=V1,V2,... or NAME=V. Several
--grid options make the Cartesian product. A cases CSV has one column per parameter name and one row per case.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import polevault_fmu as pf  # noqa: E402

#: result columns after the case index and the parameters
RESULT_COLUMNS = ["status", *pf.HEADLINE, "EI", "wall_time", "message"]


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
    """Every name of every case must be a parameter of the FMU (settable before initialization)."""
    for name in sorted({k for c in cases for k in c}):
        v = model.variable(name)
        if v.causality not in ("parameter", "input"):
            raise ValueError(f"{name} is a {v.causality}, not a parameter: it cannot be swept")


def run_case(fmu, case: dict, index: int = 0, stop_time: float | None = None, extra: tuple = ("EI",)) -> dict:
    """One case: instantiates the FMU (a path or the .fmu's bytes), runs the default experiment with the case's
    start values and returns the row for the results table. Never raises: a failure becomes status 'failed'
    with the FMU's logged message."""
    row = {"case": index, **case}
    t0 = time.perf_counter()
    try:
        fmu_dir = pf.extract(fmu)
        model = pf.Model.read(fmu_dir)
        outputs = model.names(list(pf.HEADLINE) + list(extra))
        run = pf.simulate(fmu_dir, model=model, start_values=case, output=outputs, stop_time=stop_time)
        row.update(pf.headline(run, model))
        for role in extra:
            name = model.name(role, required=False)
            row[role] = run.final(name) if name is not None else float("nan")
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
        for key in [*pf.HEADLINE, *extra]:
            row.setdefault(key, float("nan"))
    row["wall_time"] = time.perf_counter() - t0
    return row


def _progress(iterable, total: int, enabled: bool):
    if not enabled:
        return iterable
    from tqdm import tqdm

    # disable=None: a bar on a terminal, nothing in a log file
    return tqdm(iterable, total=total, desc="cases", unit="case", file=sys.stderr, disable=None)


def run_sweep(
    fmu_path: str,
    cases: list[dict],
    scheduler: str | None = None,
    n_workers: int = 2,
    progress: bool = True,
    stop_time: float | None = None,
    client=None,
    executor: str = "dask",
    timing: dict | None = None,
) -> list[dict]:
    """Runs every case and returns the rows ordered by case index. executor='dask' (default) uses `client`, a
    Client of `scheduler`, or a LocalCluster of `n_workers` processes; executor='serial' runs in this process.
    `timing`, if given, receives 'startup' (cluster start, s) and 'compute' (scatter, tasks and gather, s)."""
    timing = timing if timing is not None else {}
    t_start = time.perf_counter()
    with open(fmu_path, "rb") as f:
        data = f.read()
    check_parameters(pf.Model.read(fmu_path), cases)
    if executor == "serial":
        timing["startup"] = 0.0
        t0 = time.perf_counter()
        rows = [run_case(data, c, i, stop_time) for i, c in _progress(list(enumerate(cases)), len(cases), progress)]
        timing["compute"] = time.perf_counter() - t0
        return rows
    if executor != "dask":
        raise ValueError(f"unknown executor {executor!r}")

    import cloudpickle
    from dask.distributed import Client, LocalCluster, as_completed

    # Ship this module and the helpers by value, so that workers need only fmpy and numpy, not these scripts.
    for mod in (sys.modules[__name__], pf):
        if mod.__name__ != "__main__":
            cloudpickle.register_pickle_by_value(mod)

    own_client = own_cluster = None
    if client is None:
        if scheduler:
            client = own_client = Client(scheduler)
        else:
            own_cluster = LocalCluster(
                n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None
            )
            client = own_client = Client(own_cluster)
    timing["startup"] = time.perf_counter() - t_start
    t0 = time.perf_counter()
    try:
        blob = client.scatter(data, broadcast=True)
        futures = [
            client.submit(run_case, blob, c, i, stop_time, pure=False, key=f"polevault-case-{i}-{time.time_ns()}")
            for i, c in enumerate(cases)
        ]
        index_of = {f.key: i for i, f in enumerate(futures)}
        rows = []
        for fut in _progress(as_completed(futures), len(futures), progress):
            try:
                rows.append(fut.result())
            except Exception as e:  # a worker died: report the case, keep going
                i = index_of[fut.key]
                rows.append(
                    {"case": i, **cases[i], "status": "failed", "message": f"task failed: {type(e).__name__}: {e}"}
                )
        rows.sort(key=lambda r: r["case"])
        timing["compute"] = time.perf_counter() - t0
        return rows
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()


def _cell(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else repr(v)  # repr round-trips exactly
    if v is None:
        return ""
    return str(v)


def write_results(rows: list[dict], path: str) -> list[str]:
    """Writes the results table; returns its columns: case, the parameters, then RESULT_COLUMNS."""
    params: list[str] = []
    for r in rows:
        for k in r:
            if k not in params and k != "case" and k not in RESULT_COLUMNS:
                params.append(k)
    columns = ["case", *params, *RESULT_COLUMNS]
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([_cell(r.get(c)) for c in columns])
    return columns


def read_results(path: str) -> list[dict]:
    """Reads a results CSV back, converting numbers and booleans."""
    out = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                if k in ("status", "message"):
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


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu", help="path of PoleVault.fmu")
    ap.add_argument("--grid", action="append", default=[], metavar="NAME=START:STOP:N", help="a grid axis")
    ap.add_argument("--cases", metavar="CSV", help="a CSV of cases (one column per parameter)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a parameter for every case")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    ap.add_argument("--stop-time", type=float, help="stop time (default: the FMU's default experiment)")
    ap.add_argument("--out", default="results/sweep.csv", help="results CSV (default results/sweep.csv)")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)

    fixed = {}
    for s in a.set:
        name, values = parse_grid(s)
        if len(values) != 1:
            ap.error(f"--set {s}: one value")
        fixed[name] = values[0]
    if a.cases and a.grid:
        ap.error("give --grid or --cases, not both")
    if a.cases:
        cases = read_cases(a.cases, fixed)
    elif a.grid:
        cases = grid_cases([parse_grid(g) for g in a.grid], fixed)
    else:
        ap.error("nothing to sweep: give --grid or --cases")

    t0 = time.perf_counter()
    timing: dict = {}
    rows = run_sweep(
        a.fmu,
        cases,
        scheduler=a.scheduler,
        n_workers=a.workers,
        progress=not a.no_progress,
        stop_time=a.stop_time,
        executor="serial" if a.serial else "dask",
        timing=timing,
    )
    wall = time.perf_counter() - t0
    write_results(rows, a.out)
    failed = [r for r in rows if r["status"] != "ok"]
    print(
        f"{len(rows)} cases in {wall:.2f} s ({timing['startup']:.2f} s cluster start-up, "
        f"{timing['compute']:.2f} s running the cases), {len(failed)} failed; results in {a.out}"
    )
    for r in failed:
        print(f"  case {r['case']} failed: {r['message']}")
    return 0


if __name__ == "__main__":
    # Run through the importable module `sweep`, not `__main__`, so that the tasks pickle cleanly for the workers.
    import sweep as _sweep

    sys.exit(_sweep.main())
