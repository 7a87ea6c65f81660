"""Scale figures of the design studies: the 16-point stiffness study and a 256-point grid (pole.E x
vaulter.takeoffSpeed, 16 x 16), each run serially in this process and on a local cluster of separate scheduler and
worker processes (polevault_tools.cluster). Prints one line per run: wall time and the part of it before the first
task (reading the FMU, connecting to the scheduler), the time to ship the FMU to every worker, cases per second, the
mean time of one case inside its task, and the overhead per task, (workers x (wall - start-up - shipping) - sum of
the case times) / cases: the time a worker slot spends on anything but running a case (scheduling, results to the
client), per case.

Usage: polevault-scale target/fmu/PoleVault.fmu [--workers 2] [--out results/scale]
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from . import sweep
from .cluster import LocalProcessCluster

GRID_256 = ["pole.E=30e9:45e9:16", "vaulter.takeoffSpeed=7:9:16"]
# name -> (grid axes, stop time); the last is the 256-point grid stopped after one step (0.01 s), so that its
# wall time is mostly the cost of a task itself
STUDIES = {
    "16-point study": (["pole.E=30e9:45e9:16"], None),
    "256-point grid": (GRID_256, None),
    "256 one-step cases": (GRID_256, 0.01),
}


def measure(fmu: str, grids: list[str], out: str, scheduler: str | None, workers: int, stop_time=None) -> dict:
    cases = sweep.grid_cases([sweep.parse_grid(g) for g in grids])
    t0 = time.perf_counter()
    r = sweep.run_sweep(
        fmu, cases, scheduler=scheduler, executor="dask" if scheduler else "serial", progress=False, out=out,
        stop_time=stop_time,
    )
    wall = time.perf_counter() - t0
    busy = sum(row["wall_time"] for row in r.rows if row.get("wall_time") is not None)
    slots = workers if scheduler else 1
    n = len(r.rows)
    return {
        "cases": n,
        "ok": r.succeeded,
        "wall": wall,
        "startup": wall - r.compute,
        "ship": r.ship,
        "rate": n / wall,
        "case": busy / n,
        "overhead": (slots * (r.compute - r.ship) - busy) / n,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="polevault-scale", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu", help="path of PoleVault.fmu")
    ap.add_argument("--workers", type=int, default=2, help="worker processes of the local cluster (default 2)")
    ap.add_argument("--out", default="results/scale", help="folder of the results tables (default results/scale)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    print(f"{os.cpu_count()} cores, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print("| study | run | cases (ok) | wall (s) | start-up (s) | FMU shipped (s) | cases/s "
          "| case in its task (ms) | overhead per task (ms) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    with LocalProcessCluster(n_workers=a.workers) as cluster:
        for k, (name, (grids, stop_time)) in enumerate(STUDIES.items()):
            for label, scheduler in (("serial", None), (f"cluster, {a.workers} workers", cluster.address)):
                tag = f"{k}-{'serial' if scheduler is None else 'cluster'}"
                m = measure(a.fmu, grids, os.path.join(a.out, f"{tag}.csv"), scheduler, a.workers, stop_time)
                print(
                    f"| {name} | {label} | {m['cases']} ({m['ok']}) | {m['wall']:.2f} | {m['startup']:.2f} | "
                    f"{m['ship']:.2f} | {m['rate']:.1f} | {1000 * m['case']:.0f} | {1000 * m['overhead']:.1f} |",
                    flush=True,
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
