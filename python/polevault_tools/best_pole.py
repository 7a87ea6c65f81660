"""The best pole for a vaulter, and the take-off speed a vaulter needs for a pole.

Best pole: for a given vaulter (vaulter.mass, vaulter.takeoffSpeed, vaulter.takeoffAngle) search the pole that
maximises the VALID maximum height vault.hMax: its stiffness, given either as Young's modulus pole.E (--stiffness E,
the default, --e-range in GPa) or as the flex number a pole maker quotes (--stiffness flex, --flex-range in cm: the
FMU calibrates pole.E to pole.flexTarget with pole.stiffnessFrom = flexNumber), optionally its length pole.length
(--length-range) and its taper pole.radiusTipRatio (--taper-range: the outer radius at the tip over the radius at
the butt; the wall follows pole.thicknessTipRatio, fixed by --set). It reports the optimum's flex number and the
modulus the FMU used (pole.modulusUsed).

An invalid trial (vault.valid false: the maximum height not reached within the FMU's valid band, vault.validXMin
to vault.validXMax = 0 to 0.8 m behind the box) must not win, but a yes/no flag gives an optimiser nothing to
follow. The search maximises the penalised objective

    J = vault.hMax - K * d,    d = distance of vault.xAtHMax from the valid band [0, 0.8] m    (K = --penalty, 10)

which is continuous in the pole's parameters (a kink where a trial turns invalid), equals h_max on valid trials
and falls by K metres per metre outside. A failed simulation scores FAILED (-10 m). The answer is the best
evaluated trial that the FMU itself calls valid (vault.valid), never an invalid one.

Method: a coarse scan (--scan points of the stiffness, times --length-scan lengths, times --taper-scan tapers) run
in parallel as one batch on Dask (a LocalCluster of --workers processes, or --scheduler), then a refinement with
scipy.optimize: a bounded scalar search (Brent's method, minimize_scalar(method="bounded")) between the best scan
point's neighbours for the stiffness alone, Nelder-Mead with bounds (in unit coordinates over the ranges, started
from the best scan point with one scan step per variable) otherwise. A tqdm bar counts the evaluations; a PNG shows the search.

Speed for a pole (--speed-for H): for the given pole (--set pole.E=..., pole.length) and vaulter mass and angle,
the take-off speed v0 at which a VALID trial reaches h_max = H. A scan of v0 over --v-range finds the valid
stretches (their edges refined by brentq on the distance of x at h_max from the valid band), then
scipy.optimize.brentq solves h_max(v0) - H = 0 between neighbouring valid trials. It reports the lowest such speed,
or says why no speed in the range works.

Examples:
    polevault-best-pole target/fmu/PoleVault.fmu --mass 80 --speed 8 --angle 18
    polevault-best-pole target/fmu/PoleVault.fmu --e-range 30:45 --length-range 4.0:4.6 --scheduler tcp://127.0.0.1:8786
    polevault-best-pole target/fmu/PoleVault.fmu --stiffness flex --flex-range 12:20 --taper-range 0.8:1.0
    polevault-best-pole target/fmu/PoleVault.fmu --scenario realTime --stiffness flex --flex-range 15:24
    polevault-best-pole target/fmu/PoleVault.fmu --speed-for 7.3 --set pole.E=35e9

--scenario SET sets vaulter.reference = SET and vaulter.applyScenario = true: the FMU applies the set's scenario
to every parameter not set otherwise. The search's own values win over it; a scenario parameter the search takes
over without setting it (pole.E when the flex number is searched) is held at the FMU's start value. Which
parameters the scenario sets is read back from the FMU.

Exit code: 0 when a valid optimum (or speed) was found, 1 when none was, 2 for bad arguments or no cluster.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from . import fmu as pf
from . import sweep

PENALTY = 10.0  # m of objective per m of x at h_max outside the valid band
FAILED = -10.0  # objective of a failed simulation


def x_distance(x: float, band: tuple[float, float]) -> float:
    """Distance of x at h_max from the valid band (lo, hi) (0 inside, nan stays nan)."""
    lo, hi = band
    return max(lo - x, 0.0, x - hi)


def objective(row: dict, band: tuple[float, float], penalty: float = PENALTY) -> float:
    """The penalised objective J = h_max - K * distance(x at h_max, band); FAILED for a failed run. `band` is the
    FMU's (pf.valid_band)."""
    h, x = row.get("vault.hMax"), row.get("vault.xAtHMax")
    if row.get("status") != "ok" or h is None or x is None or not (math.isfinite(h) and math.isfinite(x)):
        return FAILED
    return float(h) - penalty * x_distance(float(x), band)


def is_valid(row: dict) -> bool:
    return row.get("status") == "ok" and bool(row.get("vault.valid"))


@dataclass
class Evaluation:
    case: dict
    row: dict
    objective: float
    phase: str  # "scan", "refine", "edge", "root"

    @property
    def valid(self) -> bool:
        return is_valid(self.row)

    @property
    def h(self) -> float:
        return float(self.row.get("vault.hMax", float("nan")))

    @property
    def x(self) -> float:
        return float(self.row.get("vault.xAtHMax", float("nan")))


@dataclass
class Evaluator:
    """Runs cases of the FMU (batches in parallel on a Dask client, or serially in this process) with the fixed
    parameters `fixed`, caches them by their values and keeps every evaluation in `history`. The valid band is
    the FMU's (vault.validXMin/Max, read once)."""

    fmu_path: str
    fixed: dict = field(default_factory=dict)
    client: object = None  # a dask.distributed.Client; None: serial in this process
    penalty: float = PENALTY
    bar: object = None
    history: list = field(default_factory=list)
    _cache: dict = field(default_factory=dict)
    band: tuple = None  # (vault.validXMin, vault.validXMax) of the FMU, m

    def __post_init__(self):
        if self.band is None:
            self.band = pf.valid_band(pf.extract(self.fmu_path))

    def _key(self, case: dict) -> tuple:
        return tuple(sorted((k, float(v)) for k, v in case.items()))

    def batch(self, cases: list[dict], phase: str) -> list[Evaluation]:
        full = [{**self.fixed, **c} for c in cases]
        todo = [c for c in full if self._key(c) not in self._cache]
        # the same case twice in one batch runs once
        unique = list({self._key(c): c for c in todo}.values())
        if unique:
            r = sweep.run_sweep(
                self.fmu_path, unique, client=self.client, executor="dask" if self.client else "serial",
                progress=False,
            )
            for c, row in zip(unique, r.rows):
                ev = Evaluation(case=c, row=row, objective=objective(row, self.band, self.penalty), phase=phase)
                self._cache[self._key(c)] = ev
                self.history.append(ev)
                if self.bar is not None:
                    self.bar.update(1)
                    best = self.best_valid()
                    if best is not None:
                        self.bar.set_postfix_str(f"best valid h_max {best.h:.3f} m")
        return [self._cache[self._key(c)] for c in full]

    def __call__(self, case: dict, phase: str) -> Evaluation:
        return self.batch([case], phase)[0]

    def best_valid(self) -> Evaluation | None:
        valid = [e for e in self.history if e.valid]
        return max(valid, key=lambda e: e.h) if valid else None


@dataclass(frozen=True)
class Var:
    """One searched parameter: its FMI name, its range in FMI units, the scan points over it, and how it is shown
    (value / scale in `unit`)."""

    name: str
    lo: float
    hi: float
    n_scan: int
    scale: float = 1.0
    unit: str = ""

    def label(self) -> str:
        return f"{self.name} ({self.unit})" if self.unit else self.name

    def shown(self, value: float) -> float:
        return value / self.scale


def e_var(e_range: tuple[float, float] = (30e9, 45e9), n_scan: int = 16) -> Var:
    """Young's modulus pole.E over e_range (Pa), shown in GPa."""
    return Var("pole.E", e_range[0], e_range[1], n_scan, 1e9, "GPa")


def flex_var(flex_range: tuple[float, float] = (12.0, 20.0), n_scan: int = 16) -> Var:
    """The flex number pole.flexTarget (cm) the FMU calibrates the pole to (needs pole.stiffnessFrom = flexNumber
    among the fixed parameters: FLEX_MODE)."""
    return Var("pole.flexTarget", flex_range[0], flex_range[1], n_scan, 1.0, "cm")


#: the fixed parameter that makes the FMU calibrate pole.E to pole.flexTarget (enumeration item flexNumber)
FLEX_MODE = {"pole.stiffnessFrom": 2}


@dataclass
class PoleResult:
    best: Evaluation | None  # the best valid trial evaluated
    history: list
    flex_number: float | None  # of the best pole, cm
    variables: list  # the searched FMI names
    bounds: list  # their (lo, hi)
    scipy_result: object = None
    wall_time: float = 0.0
    modulus: float | None = None  # pole.modulusUsed of the best pole, Pa
    searched: list = field(default_factory=list)  # the Var of each searched name
    band: tuple = (math.nan, math.nan)  # the FMU's valid band, m


def pole_figures(fmu_path: str, case: dict) -> tuple[float, float]:
    """(pole.flexNumber in cm, pole.modulusUsed in Pa), calculated parameters, for the pole of `case`."""
    fmu_dir = pf.extract(fmu_path)
    run = pf.simulate(fmu_dir, start_values=case, output=["pole.flexNumber", "pole.modulusUsed"], stop_time=0.01)
    return run.final("pole.flexNumber"), run.final("pole.modulusUsed")


def flex_number(fmu_path: str, case: dict) -> float:
    """pole.flexNumber (a calculated parameter, cm) for the pole of `case`."""
    return pole_figures(fmu_path, case)[0]


def search_pole(
    ev: Evaluator,
    e_range: tuple[float, float] = (30e9, 45e9),
    n_scan: int = 16,
    length_range: tuple[float, float] | None = None,
    n_length: int = 5,
    xatol: float = 1e-3,
    maxfev: int = 40,
    variables: list[Var] | None = None,
) -> PoleResult:
    """Coarse parallel scan, then scipy refinement of the penalised objective; see the module's docstring.
    `variables` (the first one the stiffness) replaces the E and length ranges when given."""
    from scipy import optimize

    t0 = time.perf_counter()
    if variables is None:
        variables = [e_var(e_range, n_scan)]
        if length_range is not None:
            variables.append(Var("pole.length", length_range[0], length_range[1], n_length, 1.0, "m"))
    if not variables:
        raise ValueError("search_pole: no variable to search")
    axes = [np.linspace(v.lo, v.hi, v.n_scan) for v in variables]
    grid = [{v.name: float(x) for v, x in zip(variables, point)} for point in itertools.product(*axes)]
    scan = ev.batch(grid, "scan")
    i = int(np.argmax([s.objective for s in scan]))
    if len(variables) == 1:
        v = variables[0]
        xs = axes[0]
        lo, hi = xs[max(i - 1, 0)], xs[min(i + 1, v.n_scan - 1)]
        res = optimize.minimize_scalar(
            lambda g: -ev({v.name: float(g * v.scale)}, "refine").objective,
            bounds=(lo / v.scale, hi / v.scale),
            method="bounded",
            options={"xatol": xatol, "maxiter": maxfev},
        )
    else:
        # unit coordinates: 0..1 over each range
        low = np.array([v.lo for v in variables])
        span = np.array([v.hi - v.lo for v in variables])

        def case_of(u):
            p = low + np.clip(u, 0, 1) * span
            return {v.name: float(x) for v, x in zip(variables, p)}

        u0 = (np.array([grid[i][v.name] for v in variables]) - low) / span
        n = len(variables)
        simplex = [u0]
        for k, v in enumerate(variables):
            step = np.zeros(n)
            step[k] = 1 / max(v.n_scan - 1, 1)
            vertex = np.clip(u0 + step, 0, 1)
            if np.allclose(vertex, u0):  # on the upper bound: step the other way
                vertex = np.clip(u0 - step, 0, 1)
            simplex.append(vertex)
        res = optimize.minimize(
            lambda u: -ev(case_of(u), "refine").objective,
            u0,
            method="Nelder-Mead",
            bounds=[(0, 1)] * n,
            options={"initial_simplex": np.array(simplex), "xatol": xatol, "fatol": 1e-4, "maxfev": maxfev},
        )
    best = ev.best_valid()
    fn = modulus = None
    if best is not None:
        fn, modulus = pole_figures(ev.fmu_path, best.case)
    return PoleResult(
        best, list(ev.history), fn, [v.name for v in variables], [(v.lo, v.hi) for v in variables], res,
        time.perf_counter() - t0, modulus, list(variables), ev.band,
    )


# --- the take-off speed for a pole -------------------------------------------------------------------------------
@dataclass
class SpeedResult:
    speed: float | None  # the lowest take-off speed with a valid h_max = H, m/s
    evaluation: Evaluation | None
    roots: list  # every valid root found, m/s
    message: str
    history: list
    height: float


def speed_for_height(
    ev: Evaluator,
    height: float,
    v_range: tuple[float, float] = (6.0, 10.0),
    n_scan: int = 41,
    xtol: float = 1e-5,
) -> SpeedResult:
    """The lowest take-off speed in v_range at which a valid trial reaches h_max = height (brentq on
    h_max(v0) - height between neighbouring valid trials)."""
    from scipy import optimize

    name = "vaulter.takeoffSpeed"
    vs = np.linspace(v_range[0], v_range[1], n_scan)
    scan = ev.batch([{name: float(v)} for v in vs], "scan")

    def dist(v):  # signed: > 0 invalid, < 0 valid (inside the band by that margin)
        e = ev({name: float(v)}, "edge")
        if e.row.get("status") != "ok":
            return 1.0
        lo, hi = ev.band
        return max(lo - e.x, e.x - hi)

    # refine the edges of the valid stretches: one point just inside each edge
    for a, b in zip(scan[:-1], scan[1:]):
        if a.valid != b.valid and a.row.get("status") == "ok" and b.row.get("status") == "ok":
            va, vb = a.case[name], b.case[name]
            try:
                v_edge = optimize.brentq(dist, va, vb, xtol=xtol)
            except ValueError:  # validity changed without x crossing the interval's ends cleanly
                continue
            inside = v_edge + (xtol if b.valid else -xtol) * 2
            ev({name: float(inside)}, "edge")
    valid = sorted([e for e in ev.history if e.valid and name in e.case], key=lambda e: e.case[name])
    roots = []
    f = lambda v: ev({name: float(v)}, "root").h - height  # noqa: E731
    for a, b in zip(valid[:-1], valid[1:]):
        fa, fb = a.h - height, b.h - height
        # neighbours in v0 that are both valid with nothing invalid between them
        between = [e for e in ev.history if name in e.case and a.case[name] < e.case[name] < b.case[name]]
        if any(not e.valid for e in between):
            continue
        if fa == 0:
            roots.append((a.case[name], a))
        elif fa * fb < 0:
            v = optimize.brentq(f, a.case[name], b.case[name], xtol=xtol)
            e = ev({name: float(v)}, "root")
            if e.valid:
                roots.append((v, e))
    if valid and valid[-1].h == height:
        roots.append((valid[-1].case[name], valid[-1]))
    if roots:
        roots.sort(key=lambda r: r[0])
        v, e = roots[0]
        msg = (
            f"take-off speed {v:.4f} m/s: a valid trial with h_max = {e.h:.4f} m (target {height} m), "
            f"x at h_max {e.x:.3f} m"
        )
        return SpeedResult(v, e, [r[0] for r in roots], msg, list(ev.history), height)
    lo, hi = v_range
    if not valid:
        msg = (
            f"no take-off speed in [{lo}, {hi}] m/s gives a valid trial with this pole (x at h_max is never "
            f"within {pf.band_text(ev.band)} behind the box); try another pole or a wider --v-range"
        )
    else:
        hs = [e.h for e in valid]
        msg = (
            f"no take-off speed in [{lo}, {hi}] m/s gives a valid clearance of {height} m with this pole: the valid "
            f"trials (v0 from {min(e.case[name] for e in valid):.3f} to {max(e.case[name] for e in valid):.3f} m/s) "
            f"reach h_max from {min(hs):.3f} to {max(hs):.3f} m"
        )
    return SpeedResult(None, None, [], msg, list(ev.history), height)


# --- figures -----------------------------------------------------------------------------------------------------
def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_pole(result: PoleResult, path: str, title: str = "") -> None:
    plt = _pyplot()
    hist = result.history
    searched = result.searched or [e_var()]
    if len(searched) == 1:
        var = searched[0]
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
        for phase, marker in (("scan", "o"), ("refine", "x")):
            pts = sorted([e for e in hist if e.phase == phase and var.name in e.case], key=lambda e: e.case[var.name])
            if not pts:
                continue
            e = np.array([var.shown(p.case[var.name]) for p in pts])
            ax.plot(e, [p.objective for p in pts], marker, ls="-" if phase == "scan" else "none",
                    color="C0" if phase == "scan" else "C3", label=f"objective J ({phase})", ms=5)
            v = np.array([p.valid for p in pts])
            h = np.array([p.h for p in pts])
            ax.plot(e[v], h[v], marker, color="C2", mfc="none", ms=9, label=f"h_max, valid ({phase})")
            ax.plot(e[~v], h[~v], marker, color="0.6", mfc="none", ms=9, label=f"h_max, invalid ({phase})")
            ax2.plot(e, [p.x for p in pts], marker, color="C0" if phase == "scan" else "C3", label=phase)
        b = result.best
        if b is not None:
            eb = var.shown(b.case[var.name])
            ax.plot([eb], [b.h], "*", color="gold", mec="k", ms=16,
                    label=f"optimum {eb:.3f} {var.unit}, {b.h:.3f} m")
            ax2.axvline(eb, color="gold", lw=1)
        ax2.axhspan(*result.band, color="C2", alpha=0.15, label=f"valid: x at h_max in {pf.band_text(result.band)}")
        hs = [e.h for e in hist if math.isfinite(e.h)]
        if hs:  # J falls steeply outside the valid stretch: show the heights, J where it matters
            ax.set_ylim(min(hs) - 1.0, max(hs) + 0.3)
        ax.set_ylabel("h_max and J (m)")
        ax.legend(fontsize=7, loc="lower right")
        ax2.set_xlabel(var.label())
        ax2.set_ylabel("vault.xAtHMax (m)")
        ax2.legend(fontsize=7)
        ax.set_title(title or f"best pole: penalised objective J = h_max - K dist(x, {pf.band_text(result.band)})",
                     fontsize=9)
    else:
        va, vb = searched[0], searched[1]
        others = searched[2:]
        fig, ax = plt.subplots(figsize=(7.5, 5.5))
        scan = [e for e in hist if e.phase == "scan"]
        # each (first, second) point of the scan: the best over the other searched variables
        cells: dict = {}
        for p in scan:
            key = (p.case[va.name], p.case[vb.name])
            if key not in cells or p.objective > cells[key].objective:
                cells[key] = p
        pts = list(cells.values())
        objs = [p.objective for p in pts]
        sc = ax.scatter([va.shown(p.case[va.name]) for p in pts], [vb.shown(p.case[vb.name]) for p in pts],
                        c=objs, cmap="viridis", s=60, vmin=np.percentile(objs, 20))
        over = f", best over {', '.join(o.name for o in others)}" if others else ""
        fig.colorbar(sc, label=f"objective J (m){over}")
        for p in pts:
            if p.valid:
                ax.plot(va.shown(p.case[va.name]), vb.shown(p.case[vb.name]), "o", mfc="none", mec="C2", ms=11)
        ref = [e for e in hist if e.phase == "refine"]
        ax.plot([va.shown(p.case[va.name]) for p in ref], [vb.shown(p.case[vb.name]) for p in ref], "x-",
                color="C3", lw=0.7, ms=5, label="Nelder-Mead evaluations")
        b = result.best
        if b is not None:
            extra = "".join(f", {o.name} {o.shown(b.case[o.name]):.3f}" for o in others)
            ax.plot(va.shown(b.case[va.name]), vb.shown(b.case[vb.name]), "*", color="gold", mec="k", ms=16,
                    label=f"optimum h_max {b.h:.3f} m{extra}")
        ax.set_xlabel(va.label())
        ax.set_ylabel(vb.label())
        ax.legend(fontsize=8)
        ax.set_title(title or "best pole (green rings: valid scan trials)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_speed(result: SpeedResult, path: str, title: str = "") -> None:
    plt = _pyplot()
    name = "vaulter.takeoffSpeed"
    pts = sorted([e for e in result.history if name in e.case], key=lambda e: e.case[name])
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    v = np.array([p.case[name] for p in pts])
    h = np.array([p.h for p in pts])
    ok = np.array([p.valid for p in pts])
    ax.plot(v, h, "-", color="0.7", lw=0.8)
    ax.plot(v[ok], h[ok], "o", color="C2", label="valid")
    ax.plot(v[~ok], h[~ok], "o", color="0.6", mfc="none", label="invalid")
    ax.axhline(result.height, color="C3", lw=1, label=f"target {result.height} m")
    if result.speed is not None:
        ax.plot([result.speed], [result.evaluation.h], "*", color="gold", mec="k", ms=16,
                label=f"v0 = {result.speed:.3f} m/s")
    ax.set_xlabel("vaulter.takeoffSpeed (m/s)")
    ax.set_ylabel("vault.hMax (m)")
    ax.legend(fontsize=8)
    ax.set_title(title or "take-off speed for a valid clearance", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# --- command line ------------------------------------------------------------------------------------------------
def _range(text: str) -> tuple[float, float]:
    parts = text.split(":")
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f"{text!r}: expected LO:HI")
    lo, hi = float(parts[0]), float(parts[1])
    if not hi > lo:
        raise argparse.ArgumentTypeError(f"{text!r}: HI must be greater than LO")
    return lo, hi


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="polevault-best-pole", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("fmu", help="path of PoleVault.fmu")
    ap.add_argument("--mass", type=float, help="vaulter.mass, kg (default: the FMU's)")
    ap.add_argument("--speed", type=float, help="vaulter.takeoffSpeed, m/s (default: the FMU's)")
    ap.add_argument("--angle", type=float, help="vaulter.takeoffAngle in DEGREES (default: the FMU's)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="any other fixed parameter")
    ap.add_argument("--scenario", metavar="SET",
                    help="vaulter.reference = SET with the parameters of its scenario, applied by the FMU (SET an item "
                         "of vaulter.reference; realTime: the vault in the timing of real vaults); the searched "
                         "parameters are left out of it, --set overrides it")
    ap.add_argument("--stiffness", choices=["E", "flex"], default="E",
                    help="search the stiffness as pole.E (E, the default) or as the flex number pole.flexTarget (flex)")
    ap.add_argument("--e-range", type=_range, default=(30.0, 45.0), metavar="LO:HI", help="E in GPa (30:45)")
    ap.add_argument("--flex-range", type=_range, default=(12.0, 20.0), metavar="LO:HI",
                    help="flex number in cm, with --stiffness flex (12:20)")
    ap.add_argument("--scan", type=int, default=16, help="scan points of the stiffness (16)")
    ap.add_argument("--length-range", type=_range, metavar="LO:HI", help="also search pole.length, m")
    ap.add_argument("--length-scan", type=int, default=5, help="scan points of the length (5)")
    ap.add_argument("--taper-range", type=_range, metavar="LO:HI",
                    help="also search the taper pole.radiusTipRatio (tip radius / butt radius, at most 1)")
    ap.add_argument("--taper-scan", type=int, default=3, help="scan points of the taper (3)")
    ap.add_argument("--penalty", type=float, default=PENALTY, help=f"K, m per m outside the valid band ({PENALTY})")
    ap.add_argument("--maxfev", type=int, default=40, help="refinement evaluations at most (40)")
    ap.add_argument("--speed-for", type=float, metavar="H", help="instead: the take-off speed for a valid h_max = H m")
    ap.add_argument("--v-range", type=_range, default=(6.0, 10.0), metavar="LO:HI", help="take-off speeds (6:10)")
    ap.add_argument("--v-scan", type=int, default=41, help="scan points of the take-off speed (41)")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (2)")
    ap.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    ap.add_argument("--png", help="the figure (default results/best_pole.png or results/speed_for_height.png)")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)

    try:
        fixed = sweep.parse_sets(a.set)
    except ValueError as e:
        ap.error(str(e))
    try:
        fmu_dir = pf.extract(a.fmu)
        model = pf.Model.read(fmu_dir)
    except (KeyError, ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    shown = dict(fixed)  # the fixed values the vaults are built with, for the report (with the scenario's)
    held = {}  # scenario parameters the search takes over without setting them: at the FMU's start value
    if a.scenario:
        if a.scenario not in pf.reference_sets(model):
            ap.error(f"--scenario {a.scenario}: not a keyframe set of {pf.REFERENCE} "
                     f"({', '.join(pf.reference_sets(model))})")
        try:
            on = pf.scenario_start_values(model, a.scenario)
            scen = pf.scenario(fmu_dir, a.scenario, model)
        except (KeyError, OSError, RuntimeError) as e:
            print(f"error: --scenario {a.scenario}: {e}", file=sys.stderr)
            return 2
        # the stiffness and whatever else is searched come from the search, not from the scenario (with
        # --speed-for nothing of the pole is searched: the scenario's pole is the pole)
        searched_names = set()
        if a.speed_for is None:
            searched_names |= {"pole.E", "pole.flexTarget"}
            if a.length_range:
                searched_names.add("pole.length")
            if a.taper_range:
                searched_names.add("pole.radiusTipRatio")
        held = {k: _start(model, k) for k in scen if k in searched_names}
        fixed = {**on, **fixed}
        shown = {**{k: v for k, v in scen.items() if k not in searched_names}, **fixed}
    if a.mass is not None:
        fixed["vaulter.mass"] = shown["vaulter.mass"] = a.mass
    if a.angle is not None:
        fixed["vaulter.takeoffAngle"] = shown["vaulter.takeoffAngle"] = math.radians(a.angle)
    if a.speed is not None:
        if a.speed_for is not None:
            ap.error("--speed and --speed-for: the speed is what --speed-for finds")
        fixed["vaulter.takeoffSpeed"] = shown["vaulter.takeoffSpeed"] = a.speed
    searched = None
    if a.speed_for is None:
        if a.stiffness == "flex":
            if a.flex_range[0] <= 0:
                ap.error(f"--flex-range {a.flex_range[0]}:{a.flex_range[1]}: a flex number is positive (cm)")
            if "pole.E" in fixed:
                ap.error("--stiffness flex with --set pole.E: the flex number sets the stiffness")
            fixed.update(FLEX_MODE)
            searched = [flex_var(a.flex_range, a.scan)]
        else:
            searched = [e_var((a.e_range[0] * 1e9, a.e_range[1] * 1e9), a.scan)]
        if a.length_range:
            searched.append(Var("pole.length", a.length_range[0], a.length_range[1], a.length_scan, 1.0, "m"))
        if a.taper_range:
            if not (0 < a.taper_range[0] and a.taper_range[1] <= 1):
                ap.error(f"--taper-range {a.taper_range[0]}:{a.taper_range[1]}: pole.radiusTipRatio lies in (0, 1]")
            searched.append(Var("pole.radiusTipRatio", a.taper_range[0], a.taper_range[1], a.taper_scan, 1.0, ""))
        for v in searched:
            if v.name in fixed:
                ap.error(f"{v.name} is searched, so it cannot also be fixed by --set")
            if v.n_scan < 2:
                ap.error(f"scan points of {v.name}: at least 2, not {v.n_scan}")
    # the search's own values win over the scenario's; what it takes over without setting it stays at the start
    for v in searched or []:
        held.pop(v.name, None)
    fixed.update({k: v for k, v in held.items() if k not in fixed})
    try:
        sweep.check_parameters(model, [fixed])
        band = pf.valid_band(fmu_dir, model)
    except (KeyError, ValueError, OSError, RuntimeError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2

    client = cluster = None
    from tqdm import tqdm

    bar = None
    try:
        if not a.serial:
            from dask.distributed import Client, LocalCluster

            try:
                if a.scheduler:
                    client = Client(a.scheduler, timeout=30)
                    client.wait_for_workers(1, timeout=60)
                else:
                    cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
                    client = Client(cluster)
            except (OSError, TimeoutError) as e:
                print(f"error: no Dask cluster: {e}", file=sys.stderr)
                return 2
        if a.speed_for is None:
            n = int(np.prod([v.n_scan for v in searched])) + a.maxfev
        else:
            n = a.v_scan + 40
        bar = tqdm(total=n, desc="vaults", unit="vault", file=sys.stderr, disable=True if a.no_progress else None)
        ev = Evaluator(a.fmu, fixed, client=client, penalty=a.penalty, bar=bar, band=band)
        where = "in this process" if a.serial else (f"on {a.scheduler}" if a.scheduler else "on a LocalCluster")
        if a.speed_for is None:
            r = search_pole(ev, maxfev=a.maxfev, variables=searched)
            bar.close()
            png = a.png or "results/best_pole.png"
            _mkdir_for(png)
            mass = shown.get("vaulter.mass", _start(model, "vaulter.mass"))
            speed = shown.get("vaulter.takeoffSpeed", _start(model, "vaulter.takeoffSpeed"))
            angle = math.degrees(shown.get("vaulter.takeoffAngle", _start(model, "vaulter.takeoffAngle")))
            scen = f" ({a.scenario} scenario)" if a.scenario else ""
            plot_pole(r, png, f"best pole for a {mass:g} kg vaulter taking off at {speed:g} m/s, {angle:.4g} deg"
                              f"{scen}: J = h_max - K dist(x, {pf.band_text(band)})")
            print(f"{len(r.history)} vaults {where} in {r.wall_time:.1f} s; objective J = h_max - {a.penalty} m/m x "
                  f"distance of x at h_max from {pf.band_text(band)}; figure {png}")
            if r.best is None:
                print("no valid trial: no pole in the range lets this vaulter clear validly")
                return 1
            b = r.best
            values = ", ".join(
                f"{v.name} = {v.shown(b.case[v.name]):.4f}{' ' + v.unit if v.unit else ''}" for v in searched
            )
            length = b.case.get("pole.length", shown.get("pole.length", _start(model, "pole.length")))
            taper = b.case.get("pole.radiusTipRatio", shown.get("pole.radiusTipRatio",
                                                                _start(model, "pole.radiusTipRatio")))
            print(f"best pole: {values}")
            print(f"  pole.E used {r.modulus / 1e9:.4f} GPa, length {length:.4f} m, radius tip ratio {taper:.4f}, "
                  f"flex number {r.flex_number:.3f} cm, pole.EI = {b.row.get('pole.EI'):.1f} N m^2")
            print(f"  h_max = {b.h:.4f} m (valid), x at h_max = {b.x:.4f} m")
            return 0
        r = speed_for_height(ev, a.speed_for, a.v_range, a.v_scan)
        bar.close()
        png = a.png or "results/speed_for_height.png"
        _mkdir_for(png)
        plot_speed(r, png)
        print(f"{len(r.history)} vaults {where}; figure {png}")
        print(r.message)
        return 0 if r.speed is not None else 1
    finally:
        if bar is not None:
            bar.close()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _start(model: pf.Model, name: str) -> float:
    return float(model.variable(name).start)


def _mkdir_for(path: str) -> None:
    import os

    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)


if __name__ == "__main__":
    sys.exit(main())
