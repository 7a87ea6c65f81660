"""Fig. 9 of Drücker et al. (2018), beam vs continuum: the reference vault through PoleVault.fmu with
pole.model = beam and pole.model = continuum (3D Neo-Hookean solid tube, 24 x 2 x 60), v_x and v_y of the
mass over time for both in one figure, and the headline of both.

Writes to results/ (or --out):
  fig9_models.png   v_x, v_y of both models (solid: beam, dashed: continuum), release instants
  fig9_models.csv   h_max, x at h_max, release time, max chord shortening, energy residual, peak strain and
                    hourglass energy, wall time per model
  continuum/        with --vtk: pole_NNNN.vtu + pole.pvd of the continuum vault every --vtk-every seconds
                    (deformed tube, strain, stress, displacement; for ParaView), written by the Rust example
                    `cargo run --release --example vault -- pole.model=continuum --vtk DIR`
  fig9_fields.png   with --vtk: the wall unrolled (s along the pole × angle around it) at the maximum bend,
                    axial strain and von Mises stress of every element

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


def read_vtu(path: str) -> dict:
    """The arrays of one ASCII .vtu of the continuum pole (as written by the engine's vtk.rs): Points, the point
    array displacement, connectivity and offsets, and every cell array, as numpy arrays."""
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    arrays = {}
    for da in root.iter("DataArray"):
        n = int(da.get("NumberOfComponents", "1"))
        v = np.array(da.text.split(), dtype=float)
        arrays[da.get("Name")] = v.reshape(-1, n) if n > 1 else v
    return arrays


def draw_fields(vtu: str, path: str) -> None:
    """The wall of the continuum pole unrolled at one instant: axial (fibre) strain and von Mises stress of every
    element over its reference position — arc length s from the base, and the angle around the section
    (reference coordinates = deformed points minus displacement; the tube's axis is the mesh's x axis)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = read_vtu(vtu)
    ref = a["Points"] - a["displacement"]
    conn = a["connectivity"].astype(int).reshape(-1, 8)
    centre = ref[conn].mean(axis=1)
    angle = np.degrees(np.arctan2(centre[:, 2], centre[:, 1]))
    t = float(np.ravel(a["TimeValue"])[0])
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for ax, (name, scale, label, cmap) in zip(axes, [
        ("axial_strain", 100.0, "axial (fibre) strain, %", "coolwarm"),
        ("von_mises", 1e-6, "von Mises stress, MPa", "viridis"),
    ]):
        v = a[name] * scale
        lim = np.abs(v).max()
        sc = ax.scatter(a["s"], angle, c=v, s=6, marker="s", cmap=cmap,
                        vmin=-lim if cmap == "coolwarm" else 0.0, vmax=lim)
        fig.colorbar(sc, ax=ax, label=label)
        ax.set_ylabel("angle around the section (°)")
        ax.set_yticks([-180, -90, 0, 90, 180])
    axes[1].set_xlabel("arc length from the base s (m)")
    axes[0].set_title(f"continuum pole at t = {t:.2f} s, wall unrolled (0° and ±180°: in the vault plane)")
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
    if a.vtk:
        if write_vtk(a.out, a.vtk_every) != 0:
            return 1
        files = sorted(f for f in os.listdir(os.path.join(a.out, "continuum")) if f.endswith(".vtu"))
        # the instant nearest the maximum bend of the continuum vault (its largest chord shortening)
        r = runs["continuum"]
        t_bend = float(r.result["pole.timeMaxChordShortening"][-1])  # the FMU's own record of the maximum bend
        times = [float(read_vtu(os.path.join(a.out, "continuum", f))["TimeValue"].ravel()[0]) for f in files]
        best = files[int(np.argmin([abs(t - t_bend) for t in times]))]
        draw_fields(os.path.join(a.out, "continuum", best), os.path.join(a.out, "fig9_fields.png"))
        print(f"wrote {a.out}/fig9_fields.png (fields at the maximum bend, from continuum/{best})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
