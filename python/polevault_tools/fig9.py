"""Fig. 9 of Drücker et al. (2018), beam vs continuum: the reference vault through PoleVault.fmu with
pole.model = beam and pole.model = continuum (3D Neo-Hookean solid tube, 24 x 1 x 60), v_x and v_y of the
mass over time for both in one figure, and the headline of both.

Writes to results/ (or --out):
  fig9_models.png   v_x, v_y of both models (solid: beam, dashed: continuum), release instants
  fig9_models.csv   h_max, x at h_max, release time, max chord shortening, energy residual, peak strain and
                    hourglass energy, wall time per model
  continuum/        with --vtk: pole_NNNN.vtu + pole.pvd of the continuum vault every --vtk-every seconds
                    (deformed tube, strain, stress, displacement; for ParaView), written by the Rust example
                    `cargo run --release --example vault -- pole.model=continuum --vtk DIR`

Usage: polevault-fig9 target/fmu/PoleVault.fmu [--out results] [--vtk] [--vtk-every 0.1]
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys

import numpy as np

from . import fmu as pf

MODELS = ("beam", "continuum")


def run_model(fmu_dir: str, model: pf.Model, pole_model: str) -> pf.Run:
    return pf.simulate(fmu_dir, model=model, start_values={"pole.model": {"beam": 1, "continuum": 2}[pole_model]})


def summary(run: pf.Run) -> dict:
    r = run.result
    h = pf.headline(run)
    strain = np.asarray(r["energy.strain"], dtype=float)
    art = np.asarray(r["energy.artificial"], dtype=float)
    phys = strain - art
    k = int(np.argmax(phys))
    return {
        "h_max": h["vault.hMax"],
        "x_at_h_max": h["vault.xAtHMax"],
        "release_time": h["vault.releaseTime"],
        "max_chord_shortening": h["pole.maxChordShortening"],
        "max_abs_energy_residual": h["energy.residual"],
        "peak_strain_energy": float(phys[k]),
        "hourglass_share_at_peak": float(art[k] / phys[k]) if phys[k] > 0 else 0.0,
        "max_axial_strain": float(np.max(np.abs(np.asarray(r["pole.maxAxialStrain"], dtype=float)))),
        "wall_time": run.wall_time,
    }


def plot(runs: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ad) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True, gridspec_kw={"height_ratios": [2.2, 1]})
    t_end = 0.0
    for name, ls in (("beam", "-"), ("continuum", "--")):
        r = runs[name].result
        t = np.asarray(r["time"], dtype=float)
        t_rel = float(r["vault.releaseTime"][-1])
        # Up to the apex (the fall after it is the same parabola for both).
        y = np.asarray(r["mass.y"], dtype=float)
        t_end = max(t_end, float(t[int(np.argmax(y))]) + 0.1)
        for var, label, color in (("mass.vx", "v_x", "C0"), ("mass.vy", "v_y", "C1")):
            ax.plot(t, np.asarray(r[var], dtype=float), ls=ls, color=color, label=f"{label}, {name}")
        ax.axvline(t_rel, color="k", ls=ls, lw=0.8, label=f"release, {name} ({t_rel:.4f} s)")
    rb, rc = runs["beam"].result, runs["continuum"].result
    n = min(len(rb), len(rc))
    t = np.asarray(rb["time"][:n], dtype=float)
    for var, label, color in (("mass.vx", "Δv_x", "C0"), ("mass.vy", "Δv_y", "C1")):
        d = np.asarray(rc[var][:n], dtype=float) - np.asarray(rb[var][:n], dtype=float)
        ad.plot(t, d, color=color, label=f"{label} = continuum − beam")
    ax.set_xlim(0.0, t_end)
    ax.set_ylabel("velocity of the mass (m/s)")
    ax.set_title("Fig. 9: beam vs continuum pole (reference vault)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    ad.set_xlabel("t (s)")
    ad.set_ylabel("difference (m/s)")
    ad.grid(True, alpha=0.3)
    ad.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_vtk(out: str, every: float) -> int:
    cmd = ["cargo", "run", "--release", "--example", "vault", "--", "pole.model=continuum",
           "--vtk", os.path.join(out, "continuum"), "--vtk-every", repr(every)]
    print("==>", " ".join(cmd))
    return subprocess.call(cmd)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="polevault-fig9", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu", help="path of PoleVault.fmu")
    ap.add_argument("--out", default="results", help="output folder (default results)")
    ap.add_argument("--vtk", action="store_true", help="also write the continuum vault as VTK (.vtu + .pvd) into OUT/continuum")
    ap.add_argument("--vtk-every", type=float, default=0.1, help="VTK output interval in s (default 0.1)")
    a = ap.parse_args(argv)
    fmu_dir = pf.extract(a.fmu)
    model = pf.Model.read(fmu_dir)
    runs, rows = {}, []
    for name in MODELS:
        try:
            runs[name] = run_model(fmu_dir, model, name)
        except Exception as e:
            print(f"the {name} vault failed: {pf.fmu_message(e)}", file=sys.stderr)
            return 1
        s = summary(runs[name])
        rows.append({"pole.model": name, **s})
        print(f"{name:9}: h_max {s['h_max']:.4f} m at x {s['x_at_h_max']:.3f} m, release {s['release_time']:.4f} s, "
              f"max chord shortening {100 * s['max_chord_shortening']:.2f} %, |residual| {s['max_abs_energy_residual']:.2f} J, "
              f"hourglass {100 * s['hourglass_share_at_peak']:.2f} % of {s['peak_strain_energy']:.0f} J, wall {s['wall_time']:.1f} s")
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "fig9_models.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    plot(runs, os.path.join(a.out, "fig9_models.png"))
    print(f"wrote {a.out}/fig9_models.png, fig9_models.csv")
    if a.vtk and write_vtk(a.out, a.vtk_every) != 0:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
