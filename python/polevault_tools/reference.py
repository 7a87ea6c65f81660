"""The reference vault through PoleVault.fmu with fmpy.

Prints the headline results (h_max, x at h_max, valid, release time, maximum chord shortening, energy residual,
wall time) and writes to results/ (or --out):
  history.csv        every output at every communication point
  fig7_vault.png     pole shapes and the mass at a sequence of instants, with the mass trajectory (paper Fig. 7)
  fig9_velocity.png  v_x and v_y of the mass over time (paper Fig. 9)
  energy.png         kinetic, strain and potential energy, connector work and the balance residual

Usage: polevault-reference target/fmu/PoleVault.fmu [--out results] [--scenario SET] [--set NAME=VALUE ...]
(or python scripts/run_reference.py ...)

--scenario SET runs the keyframe set SET of vaulter.reference (an item of its enumeration in the FMU's model
description) with the parameters it was made for: it sets vaulter.reference = SET and vaulter.applyScenario =
true, and the FMU applies the '# scenario:' line of the set's keyframe file in its resources/ (realTime: the vault
in the timing of real vaults); --set values override them. The scenario printed is what the FMU applies, read
back from it.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys

import numpy as np

from . import fmu as pf


def write_history(result: np.ndarray, path: str) -> None:
    names = result.dtype.names
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in result:
            w.writerow(
                [
                    ("true" if row[n] else "false")
                    if result.dtype[n] == np.bool_
                    else repr(float(row[n]))
                    if result.dtype[n].kind == "f"
                    else str(row[n])
                    for n in names
                ]
            )


def _col(result, model, name):
    if name not in result.dtype.names:
        return None
    return np.asarray(result[name], dtype=float)


def _release_index(result, model) -> int | None:
    rel = _col(result, model, "vault.released")
    if rel is None:
        return None
    idx = np.nonzero(rel > 0.5)[0]
    return int(idx[0]) if len(idx) else None


def plot_vault(result, model, path: str, n_instants: int = 9) -> None:
    """Fig. 7: pole shapes and the mass at a sequence of instants from take-off to release, and the trajectory;
    the valid band from the run's vault.validXMin/Max (calculated parameters of the FMU)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.asarray(result["time"], dtype=float)
    mx, my = _col(result, model, "mass.x"), _col(result, model, "mass.y")
    stations = [(xn, yn) for xn, yn in model.shape_names() if xn in result.dtype.names and yn in result.dtype.names]
    rel = _release_index(result, model)
    # the pole phase, from take-off to release (the whole run if there is no pole phase to show)
    last = rel if rel is not None and rel >= n_instants else len(t) - 1
    picks = np.unique(np.linspace(0, last, n_instants).round().astype(int))
    # the trajectory up to h_max and then while the mass is above the ground (the FMU has no landing mat)
    ymax_i = int(np.argmax(my))
    shown = (np.arange(len(t)) <= ymax_i) | (my >= 0.0)

    fig, ax = plt.subplots(figsize=(7, 7))
    cmap = plt.get_cmap("viridis")
    for k, i in enumerate(picks):
        c = cmap(k / max(1, len(picks) - 1))
        if stations:
            px = [result[xn][i] for xn, _ in stations]
            py = [result[yn][i] for _, yn in stations]
            ax.plot(px, py, "-", color=c, lw=2.5, solid_capstyle="round")
            ax.plot([px[-1], mx[i]], [py[-1], my[i]], ":", color=c, lw=1)
        ax.plot(mx[i], my[i], "o", color=c, ms=9, mec="k", label=f"t = {t[i]:.2f} s")
    ax.plot(mx[shown], my[shown], "k--", lw=1, label="mass trajectory")
    hmax = _col(result, model, "vault.hMax")
    xh = _col(result, model, "vault.xAtHMax")
    if hmax is not None and xh is not None:
        ax.plot(xh[-1], hmax[-1], "r*", ms=14, label=f"h_max = {hmax[-1]:.2f} m at x = {xh[-1]:.2f} m")
    lo, hi = (_col(result, model, n) for n in pf.VALID_X_NAMES)
    if lo is not None and hi is not None:
        ax.axvspan(lo[-1], hi[-1], color="g", alpha=0.08, label=f"valid: {lo[-1]:g} ≤ x ≤ {hi[-1]:g} m")
    ax.plot([0], [0], "ks", ms=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Reference vault: pole shapes and the vaulter's mass (cf. Fig. 7)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_velocity(result, model, path: str) -> None:
    """Fig. 9: v_x and v_y of the mass."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.asarray(result["time"], dtype=float)
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, label in (("mass.vx", "v_x"), ("mass.vy", "v_y")):
        v = _col(result, model, name)
        if v is not None:
            ax.plot(t, v, label=label)
    rel = _release_index(result, model)
    if rel is not None:
        ax.axvline(t[rel], color="k", ls=":", label=f"release t = {t[rel]:.2f} s")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("velocity of the mass (m/s)")
    ax.set_title("Velocity of the vaulter's mass (cf. Fig. 9)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_energy(result, model, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.asarray(result["time"], dtype=float)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, label in (
        ("energy.kineticMass", "kinetic (mass)"),
        ("energy.kineticPole", "kinetic (pole)"),
        ("energy.strain", "strain (pole)"),
        ("energy.potential", "potential"),
        ("energy.connectorWork", "connector work"),
        ("energy.residual", "balance residual"),
    ):
        v = _col(result, model, name)
        if v is not None:
            ax.plot(t, v, label=label, ls="--" if name == "energy.residual" else "-")
    rel = _release_index(result, model)
    if rel is not None:
        ax.axvline(t[rel], color="k", ls=":", lw=1)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("energy (J)")
    ax.set_title("Energies of the vault")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def summarize(run: pf.Run, model: pf.Model) -> dict:
    h = pf.headline(run)
    h["wall_time"] = run.wall_time
    h["pole.timeMaxChordShortening"] = (
        run.final("pole.timeMaxChordShortening") if "pole.timeMaxChordShortening" in run.result.dtype.names
        else float("nan")
    )
    return h


def print_headline(h: dict, stop_time: float) -> None:
    def f(v, fmt):
        return "n/a" if isinstance(v, float) and math.isnan(v) else format(v, fmt)

    print("PoleVault reference vault (fmpy, FMI 2.0 Co-Simulation)")
    print(f"  h_max                 {f(h['vault.hMax'], '.4f')} m")
    print(f"  x at h_max            {f(h['vault.xAtHMax'], '.4f')} m")
    print(f"  valid trial           {h['vault.valid']}")
    print(f"  release time          {f(h['vault.releaseTime'], '.4f')} s")
    print(f"  max chord shortening  {f(100 * h['pole.maxChordShortening'], '.2f')} % at {f(h['pole.timeMaxChordShortening'], '.3f')} s")
    print(f"  energy residual       {f(h['energy.residual'], '.4g')} J (largest |residual| over the run)")
    print(f"  simulated             0 .. {stop_time:g} s")
    print(f"  wall time             {h['wall_time'] * 1000:.1f} ms")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="polevault-reference", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu", help="path of PoleVault.fmu")
    ap.add_argument("--out", default="results", help="output folder (default results)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="a parameter value")
    ap.add_argument("--scenario", metavar="SET",
                    help="vaulter.reference = SET with the parameters of its scenario, applied by the FMU "
                         "(vaulter.applyScenario; SET an item of vaulter.reference: realTime)")
    ap.add_argument("--stop-time", type=float, help="stop time (default: the FMU's default experiment)")
    ap.add_argument("--output-interval", type=float, help="output interval (default: the FMU's default experiment)")
    a = ap.parse_args(argv)

    fmu_dir = pf.extract(a.fmu)
    model = pf.Model.read(fmu_dir)
    sets = {}
    for s in a.set:
        if "=" not in s:
            ap.error(f"--set {s}: expected NAME=VALUE")
        k, v = s.split("=", 1)
        sets[k.strip()] = v.strip()
    start_values = {}
    shown = {}
    if a.scenario:
        if a.scenario not in pf.reference_sets(model):
            ap.error(f"--scenario {a.scenario}: not a keyframe set of {pf.REFERENCE} "
                     f"({', '.join(pf.reference_sets(model))})")
        try:
            start_values = pf.scenario_start_values(model, a.scenario)
            shown = pf.scenario(fmu_dir, a.scenario, model)
        except (KeyError, RuntimeError) as e:
            print(f"error: --scenario {a.scenario}: {e}", file=sys.stderr)
            return 2
    start_values.update(sets)
    shown.update(sets)

    try:
        run = pf.simulate(
            fmu_dir,
            model=model,
            start_values=start_values,
            stop_time=a.stop_time,
            output_interval=a.output_interval,
        )
    except Exception as e:
        print(f"the reference vault failed: {pf.fmu_message(e)}", file=sys.stderr)
        return 1

    os.makedirs(a.out, exist_ok=True)
    h = summarize(run, model)
    if a.scenario:
        print(f"scenario {a.scenario}: " + " ".join(f"{k}={v}" for k, v in shown.items()))
    print_headline(h, run.stop_time)
    write_history(run.result, os.path.join(a.out, "history.csv"))
    plot_vault(run.result, model, os.path.join(a.out, "fig7_vault.png"))
    plot_velocity(run.result, model, os.path.join(a.out, "fig9_velocity.png"))
    plot_energy(run.result, model, os.path.join(a.out, "energy.png"))
    print(f"wrote {a.out}/history.csv, fig7_vault.png, fig9_velocity.png, energy.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
