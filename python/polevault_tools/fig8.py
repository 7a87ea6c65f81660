"""Fig. 8 of Drücker et al. (2018): the pole's Young's modulus swept from 30 to 45 GPa (16 values) through
PoleVault.fmu on Dask; h_max and its x-position against the bending stiffness EI. Valid trials
(x at h_max within the FMU's valid band vault.validXMin..vault.validXMax, 0 to 0.8 m) are green squares, failed
ones red triangles.

Writes results/fig8.csv and results/fig8.png and prints the best valid trial.

Usage: polevault-fig8 target/fmu/PoleVault.fmu [--out results] [--points 16] [--scheduler ADDRESS]
(or python scripts/fig8.py ...)
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

from . import fmu as pf
from . import sweep

E = "pole.E"
EI = "pole.EI"
H_MAX = "vault.hMax"
X_AT_H_MAX = "vault.xAtHMax"
VALID = "vault.valid"


def stiffness_cases(e_min: float, e_max: float, points: int) -> list[dict]:
    return sweep.grid_cases([sweep.parse_grid(f"{E}={e_min!r}:{e_max!r}:{points}")])


def best_valid(rows: list[dict]) -> dict | None:
    valid = [r for r in rows if r.get("status") == "ok" and r.get(VALID) is True]
    return max(valid, key=lambda r: r[H_MAX]) if valid else None


def plot(rows: list[dict], path: str, band: tuple[float, float]) -> None:
    """The figure; `band` is the FMU's valid band (pf.valid_band)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r.get("status") == "ok"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for valid, marker, color, label in ((True, "s", "green", "valid trial"), (False, "^", "red", "failed trial")):
        sel = [r for r in ok if bool(r[VALID]) == valid]
        if not sel:
            continue
        ei = [r[EI] for r in sel]
        a1.plot(ei, [r[H_MAX] for r in sel], marker, color=color, ms=8, ls="none", label=label)
        a2.plot(ei, [r[X_AT_H_MAX] for r in sel], marker, color=color, ms=8, ls="none", label=label)
    errors = [r for r in rows if r.get("status") != "ok"]
    for r in errors:
        a1.axvline(r.get(EI) or float("nan"), color="grey", ls=":", lw=1)
    a2.axhspan(*band, color="green", alpha=0.08, label=f"valid: {band[0]:g} ≤ x ≤ {band[1]:g} m")
    a2.axhline(0.0, color="k", lw=0.8)
    a1.set_ylabel("h_max (m)")
    a2.set_ylabel("x at h_max (m)")
    a2.set_xlabel("bending stiffness EI (N·m²)")
    a1.set_title(f"Stiffness study: {E} from {ok[0][E] / 1e9 if ok else float('nan'):.1f} "
                 f"to {ok[-1][E] / 1e9 if ok else float('nan'):.1f} GPa (cf. Fig. 8)")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="polevault-fig8", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("fmu", help="path of PoleVault.fmu")
    ap.add_argument("--out", default="results", help="output folder (default results)")
    ap.add_argument("--points", type=int, default=16, help="number of E values (default 16)")
    ap.add_argument("--e-min", type=float, default=30e9, help="smallest E in Pa (default 30e9)")
    ap.add_argument("--e-max", type=float, default=45e9, help="largest E in Pa (default 45e9)")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)

    cases = stiffness_cases(a.e_min, a.e_max, a.points)
    os.makedirs(a.out, exist_ok=True)
    csv_path = os.path.join(a.out, "fig8.csv")
    png_path = os.path.join(a.out, "fig8.png")
    t0 = time.perf_counter()
    result = sweep.run_sweep(
        a.fmu,
        cases,
        scheduler=a.scheduler,
        n_workers=a.workers,
        progress=not a.no_progress,
        executor="serial" if a.serial else "dask",
        out=csv_path,
    )
    wall = time.perf_counter() - t0
    rows = result.rows
    plot(rows, png_path, pf.valid_band(pf.extract(a.fmu)))

    print(
        f"Stiffness study: {len(rows)} values of {E} in {wall:.2f} s wall: {result.startup:.2f} s cluster "
        f"start-up, {result.compute:.2f} s running the cases"
    )
    print(f"  {'E (GPa)':>8} {'EI (N m2)':>10} {'h_max (m)':>10} {'x (m)':>8}  trial")
    for r in rows:
        if r["status"] != "ok":
            print(f"  {r[E] / 1e9:8.2f} {'':>10} {'':>10} {'':>8}  simulation failed: {r['message']}")
            continue
        print(
            f"  {r[E] / 1e9:8.2f} {r[EI]:10.2f} {r[H_MAX]:10.4f} {r[X_AT_H_MAX]:8.4f}  "
            f"{'valid' if r[VALID] else 'failed'}"
        )
    best = best_valid(rows)
    if best is None:
        print("No valid trial.")
    else:
        ei = best[EI]
        print(
            f"Best valid trial: {E} = {best[E] / 1e9:.2f} GPa, EI = "
            f"{'n/a' if ei is None or math.isnan(ei) else f'{ei:.2f}'} N·m², "
            f"h_max = {best[H_MAX]:.4f} m at x = {best[X_AT_H_MAX]:.4f} m"
        )
    print(f"wrote {csv_path} and {png_path}")
    print(result.summary())
    return result.exit_code()


if __name__ == "__main__":
    sys.exit(main())
