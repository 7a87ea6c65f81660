//! Field recovery and VTK export of the continuum pole, with numbers:
//! * the Cauchy stress of Eq. 2 equals J⁻¹ F S Fᵀ of the element's S;
//! * the corner (wall) strain recovery equals the exact normal strains of the trilinear field on a box
//!   element, and its energy equals the element's hourglass energy;
//! * a tube stretched statically has the analytic Neo-Hookean uniaxial stress at its stretch (1e-6) and
//!   von Mises = |σ_axial| (1e-9);
//! * pure bending by a tip moment: largest wall axial strain ≈ κR (2 %), in the interior;
//! * the `.vtu` / `.pvd` files parse back (quick-xml) with the right counts, ranges and values;
//! * [`SolidFields::evaluate`] does not allocate.
//!
//! `cargo test --release --test solid_fields -- --nocapture --test-threads 1`

// Numeric kernels index several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::collections::HashMap;
use std::time::Instant;

use polevault::engine::solid::fields::{element_field, von_mises, ElementAxes};
use polevault::engine::solid::hex8::{Hex8, Hex8Eval, XI};
use polevault::engine::solid::material::{det3, inv3};
use polevault::engine::solid::vtk::{write_vtu, VtuFrame, VtuLayout, VTK_HEXAHEDRON};
use polevault::engine::solid::{
    NeoHooke, RefFix, SolidFields, SolidModel, SolidStatics, TubeMesh, TubeMeshParams, VtkSeries,
};
use polevault::engine::TubeSection;

// ---------------------------------------------------------------- allocation counter (this thread only)

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: forwards every call to the system allocator unchanged; counting has no effect on the memory.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller upholds GlobalAlloc::alloc's contract for `l`.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: `p` was allocated by System (through this allocator) with layout `l`.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: `p` was allocated by System (through this allocator) with layout `l`.
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

// ---------------------------------------------------------------- set-up

const E: f64 = 37.5e9;
const NU: f64 = 0.285;
const RHO: f64 = 1887.5;

fn mat() -> NeoHooke {
    NeoHooke::from_e_nu(E, NU, RHO)
}

fn section() -> TubeSection {
    TubeSection {
        r_out: 0.021,
        wall: 0.0025,
        e: E,
        nu: NU,
        rho: RHO,
    }
}

/// Deterministic pseudo-random numbers in [−0.5, 0.5).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// Analytic uniaxial stress of Eq. 2 at axial stretch `lam`: the lateral stretch λ_t solves
/// σ_t = μ J^(-5/3) (λ_t² − (λ² + 2λ_t²)/3) + κ (J − 1) = 0 (J = λ λ_t², bisection to round-off, σ_t is
/// increasing in λ_t); then σ = σ_axial − σ_t = μ J^(-5/3) (λ² − λ_t²). Returns (σ, λ_t).
fn uniaxial(m: &NeoHooke, lam: f64) -> (f64, f64) {
    let lat = |lt: f64| {
        let j = lam * lt * lt;
        m.mu * j.powf(-5.0 / 3.0) * (lt * lt - (lam * lam + 2.0 * lt * lt) / 3.0)
            + m.kappa * (j - 1.0)
    };
    let (mut lo, mut hi) = (0.5, 1.5);
    assert!(lat(lo) < 0.0 && lat(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if lat(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let lt = 0.5 * (lo + hi);
    let j = lam * lt * lt;
    (m.mu * j.powf(-5.0 / 3.0) * (lam * lam - lt * lt), lt)
}

// ---------------------------------------------------------------- material and element level

/// σ of `NeoHooke::cauchy` = J⁻¹ F S Fᵀ with the S of `NeoHooke::response` (the element's stress).
#[test]
fn cauchy_equals_push_forward_of_s() {
    let m = mat();
    let mut r = Lcg(7);
    let mut worst: f64 = 0.0;
    for _ in 0..20 {
        let mut f = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                f[i][j] = if i == j { 1.0 } else { 0.0 } + 0.3 * r.next();
            }
        }
        if det3(&f) <= 0.1 {
            continue;
        }
        let mut c = [[0.0; 3]; 3];
        for k in 0..3 {
            for l in 0..3 {
                c[k][l] = (0..3).map(|i| f[i][k] * f[i][l]).sum();
            }
        }
        let s = m.response(&c).unwrap().ss;
        let sm = [[s[0], s[3], s[5]], [s[3], s[1], s[4]], [s[5], s[4], s[2]]];
        let j = det3(&f);
        let sig = m.cauchy(&f).unwrap();
        let full = [
            [sig[0], sig[3], sig[5]],
            [sig[3], sig[1], sig[4]],
            [sig[5], sig[4], sig[2]],
        ];
        let mut scale: f64 = 0.0;
        let mut err: f64 = 0.0;
        for i in 0..3 {
            for k in 0..3 {
                let mut v = 0.0;
                for a in 0..3 {
                    for b in 0..3 {
                        v += f[i][a] * sm[a][b] * f[k][b];
                    }
                }
                v /= j;
                scale = scale.max(v.abs());
                err = err.max((v - full[i][k]).abs());
            }
        }
        worst = worst.max(err / scale);
    }
    println!("σ vs J⁻¹FSFᵀ: max relative difference {worst:.2e}");
    assert!(worst < 1e-12);
}

/// Von Mises of the analytic uniaxial stress state equals |σ| to round-off.
#[test]
fn von_mises_of_uniaxial_stress_state() {
    let m = mat();
    for lam in [0.97, 1.01, 1.05] {
        let (s, lt) = uniaxial(&m, lam);
        let f = [[lam, 0.0, 0.0], [0.0, lt, 0.0], [0.0, 0.0, lt]];
        let sig = m.cauchy(&f).unwrap();
        let rel = von_mises(&sig) / s.abs() - 1.0;
        println!(
            "λ = {lam}: σ = {:.6e} Pa, σ_xx/σ − 1 = {:.1e}, σ_yy/σ = {:.1e}, σ_vM/|σ| − 1 = {rel:.1e}",
            s,
            sig[0] / s - 1.0,
            sig[1] / s
        );
        assert!((sig[0] / s - 1.0).abs() < 1e-12 && rel.abs() < 1e-9);
    }
}

/// A box element: for arbitrary small nodal displacements the recovered corner normal strains (uniform +
/// hourglass gradient) are the exact normal strains ∂u_i/∂X_i of the trilinear field at the corners, and
/// for modes without twist coupling ½∫(E δε² + G δγ²) dV is the element's hourglass energy.
#[test]
fn corner_strains_of_a_box_element() {
    let m = mat();
    let half = [0.0012, 0.003, 0.02];
    let mut xx = [[0.0; 3]; 8];
    for a in 0..8 {
        for i in 0..3 {
            xx[a][i] = 0.1 + half[i] * XI[a][i];
        }
    }
    let el = Hex8::new([0, 1, 2, 3, 4, 5, 6, 7], &xx, &m).unwrap();
    let ax = ElementAxes::new(&xx);
    assert!((0..3).all(|i| (ax.a[i] / half[i] - 1.0).abs() < 1e-14));
    let mut r = Lcg(11);
    // (1) arbitrary displacements, amplitude 1e-9 m (linear range)
    let mut u = [[0.0; 3]; 8];
    for a in 0..8 {
        for i in 0..3 {
            u[a][i] = 1e-9 * r.next();
        }
    }
    let mut f = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for a in 0..8 {
        for i in 0..3 {
            for k in 0..3 {
                f[i][k] += u[a][i] * el.gg[a][k];
            }
        }
    }
    let fi = inv3(&f, det3(&f));
    let qe = ax.mode_amplitudes(&el, &fi, &u);
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for c in 0..8 {
        let (dn, _) = ax.hourglass_strain(&qe, XI[c]);
        for i in 0..3 {
            // exact ∂u_i/∂X_i of Σ N_a u_a at corner c
            let mut ex = 0.0;
            for a in 0..8 {
                let mut d = 0.125 * XI[a][i];
                for j in 0..3 {
                    if j != i {
                        d *= 1.0 + XI[a][j] * XI[c][j];
                    }
                }
                ex += d / half[i] * u[a][i];
            }
            let rec = f[i][i] - 1.0 + dn[i];
            scale = scale.max(ex.abs());
            worst = worst.max((rec - ex).abs());
        }
    }
    println!(
        "box element, corner normal strains vs trilinear field: max |Δ| / max |ε| = {:.2e}",
        worst / scale
    );
    assert!(worst < 1e-6 * scale);

    // (2) hourglass modes with normal components and one twist: energy of the recovered field = W_hg
    let mut c = [[0.0; 3]; 4];
    for al in 0..4 {
        for i in 0..3 {
            c[al][i] = 1e-6 * r.next();
        }
    }
    c[1][1] = 0.0; // only the twist of mode 0 (ξ₂ξ₃, x-component)
    c[2][2] = 0.0;
    let mut u = [[0.0; 3]; 8];
    for a in 0..8 {
        let s = XI[a];
        let h = [s[1] * s[2], s[2] * s[0], s[0] * s[1], s[0] * s[1] * s[2]];
        for al in 0..4 {
            for i in 0..3 {
                u[a][i] += c[al][i] * h[al];
            }
        }
    }
    let mut ev = Hex8Eval::default();
    el.eval(&u, &m, false, &mut ev).unwrap();
    let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let qe = ax.mode_amplitudes(&el, &id, &u);
    let g = 1.0 / 3f64.sqrt();
    let w8 = el.vol / 8.0;
    let mut w = 0.0;
    for p in XI.iter() {
        let (dn, dg) = ax.hourglass_strain(&qe, [g * p[0], g * p[1], g * p[2]]);
        w += 0.5
            * w8
            * (m.e * (dn[0] * dn[0] + dn[1] * dn[1] + dn[2] * dn[2])
                + m.mu * (dg[0] * dg[0] + dg[1] * dg[1] + dg[2] * dg[2]));
    }
    println!(
        "box element, ½∫(Eδε² + Gδγ²) = {w:.9e} J vs W_hg = {:.9e} J ({:.1e}), uniform strain energy {:.1e} J",
        ev.w_hg,
        w / ev.w_hg - 1.0,
        ev.w_strain
    );
    assert!((w / ev.w_hg - 1.0).abs() < 1e-9);
}

// ---------------------------------------------------------------- tube statics

/// Pull a tube (base pinned, top on a roller in y) by an axial force ≈ 3 % × EA in 4 load steps.
fn stretched_tube(p: TubeMeshParams, pload: f64) -> (SolidModel, Vec<f64>) {
    let m = SolidModel::new(TubeMesh::new(p), mat(), [RefFix::PIN, RefFix::ROLLER_Y]).unwrap();
    let mut st = SolidStatics::new(&m, 1).unwrap();
    st.tol = 1e-13;
    st.du_tol = 1e-14;
    let mut u = vec![0.0; m.n_dof];
    let mut f = vec![0.0; m.n_dof];
    let steps = 4;
    for k in 1..=steps {
        f[m.ref_dof(1, 0).unwrap()] = pload * k as f64 / steps as f64;
        st.solve(&m, &mut u, &f).unwrap();
    }
    (m, u)
}

/// Largest deviations from the uniaxial state over the elements with centroid in (lo L, hi L): axial
/// stress vs analytic at the element's stretch, lateral stresses / σ, lateral stretch vs analytic,
/// σ_vM / |σ_axial| (centroid and wall), σ_axial × current area vs P; and the number of elements.
fn uniaxial_errors(
    m: &SolidModel,
    u: &[f64],
    pload: f64,
    lo: f64,
    hi: f64,
) -> ([f64; 6], usize, f64) {
    let mt = m.mat;
    let area = section().area();
    let l = m.mesh.params.length;
    let mut fields = SolidFields::new(m);
    fields.evaluate(m, u).unwrap();
    let mut e = [0.0f64; 6];
    let mut n = 0;
    let mut lam = 0.0;
    for c in fields.cells.iter().filter(|c| c.s > lo * l && c.s < hi * l) {
        let (s_an, lt) = uniaxial(&mt, c.axial_stretch);
        let lat = c.cauchy[1..].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let d = [
            c.axial_stress / s_an - 1.0,
            lat / s_an,
            c.f[1][1] / lt - 1.0,
            c.von_mises / c.axial_stress.abs() - 1.0,
            c.wall_von_mises / c.wall_axial_stress.abs() - 1.0,
            c.axial_stress * area * lt * lt / pload - 1.0,
        ];
        for k in 0..6 {
            e[k] = e[k].max(d[k].abs());
        }
        lam = c.axial_stretch;
        n += 1;
    }
    (e, n, lam)
}

/// The tube pulled by an axial force P: away from the rigid end faces (which block the Poisson
/// contraction) the state is uniaxial, so each element's axial Cauchy stress equals the analytic
/// Neo-Hookean uniaxial stress at the element's own axial stretch, the lateral stresses vanish,
/// σ_vM = |σ_axial|, and σ_axial × current area = P (the exact-section polygon has the tube's area).
///
/// At 120 elements along the axis the end disturbance has decayed to round-off in the middle half. At the
/// default 60 it has not: the one-point elements of the default mesh (up to 126 mm long, 6 R) carry a
/// slowly decaying, row-alternating disturbance of the end ties through the whole pole (an axial–radial
/// wall shear ≈ 5e-5 σ at mid-span); that is measured and pinned here too.
#[test]
fn uniaxial_stretch_gives_the_analytic_neo_hookean_stress() {
    let mt = mat();
    let pload = 0.03 * E * section().area(); // ≈ 3 % strain: well into the nonlinear range of Eq. 2
    let fine = TubeMeshParams {
        n_axial: 120,
        ..TubeMeshParams::paper()
    };
    let (m, u) = stretched_tube(fine, pload);
    let (e, n, lam) = uniaxial_errors(&m, &u, pload, 0.25, 0.75);
    let (s_an, lt) = uniaxial(&mt, lam);
    println!(
        "uniaxial stretch (24x1x120), {n} elements in the middle half: λ = {lam:.8}, λ_t = {lt:.8} \
         (linear theory {:.8}), σ_analytic = {s_an:.6e} Pa (Hooke E ln λ: {:.6e}); max |σ_axial/σ_analytic − 1| \
         = {:.2e}, |σ_lateral|/σ = {:.2e}, |F_yy/λ_t − 1| = {:.2e}, |σ_vM/|σ_axial| − 1| = {:.2e} (wall {:.2e}), \
         |σ A λ_t²/P − 1| = {:.2e}",
        1.0 - NU * (lam - 1.0),
        E * lam.ln(),
        e[0], e[1], e[2], e[3], e[4], e[5]
    );
    assert!(n > 300);
    assert!(e[0] < 1e-6, "axial stress vs analytic {:e}", e[0]);
    assert!(e[1] < 1e-6 && e[2] < 1e-6 && e[5] < 1e-6);
    assert!(
        e[3] < 1e-9 && e[4] < 1e-9,
        "von Mises vs |σ_axial| {:e} {:e}",
        e[3],
        e[4]
    );

    let (m, u) = stretched_tube(TubeMeshParams::paper(), pload);
    let (e, n, _) = uniaxial_errors(&m, &u, pload, 0.25, 0.75);
    println!(
        "uniaxial stretch (default 24x1x60), {n} elements in the middle half: max |σ_axial/σ_analytic − 1| = \
         {:.2e}, |σ_lateral|/σ = {:.2e}, |σ_vM/|σ_axial| − 1| = {:.2e} (wall {:.2e}), |σ A λ_t²/P − 1| = {:.2e}",
        e[0], e[1], e[3], e[4], e[5]
    );
    assert!(e[0] < 5e-6 && e[1] < 2e-4 && e[5] < 1e-6);
}

/// Tip moment on a cantilever (base clamped): uniform curvature κ = θ_tip / L; the largest wall axial
/// strain (outside the end zones of the ties, default 5 R) is the outer-fibre strain κR of beam theory, in
/// the interior. The corner recovery matters: the centroid values (mid-wall, mid-facet) fall 5 % short.
/// Also reported: the extremes with the end zones included (the tie boundary layer).
#[test]
fn pure_bending_max_axial_strain_is_kappa_r() {
    let s = section();
    let p = TubeMeshParams::paper();
    let m = SolidModel::new(TubeMesh::new(p), mat(), [RefFix::CLAMP, RefFix::FREE]).unwrap();
    let l = p.length;
    let moment = s.ei() * 0.2 / l; // θ ≈ 0.2 rad, κR ≈ 1e-3
    let mut st = SolidStatics::new(&m, 1).unwrap();
    let mut u = vec![0.0; m.n_dof];
    let mut f = vec![0.0; m.n_dof];
    for k in 1..=2 {
        f[m.ref_dof(1, 2).unwrap()] = moment * k as f64 / 2.0;
        st.solve(&m, &mut u, &f).unwrap();
    }
    let (_, th) = m.ref_state(&u, 1);
    let kappa = th / l;
    let kr = kappa * s.r_out;
    let mut fields = SolidFields::new(&m);
    let ex = fields.evaluate(&m, &u).unwrap();
    let zone = fields.end_zone;
    let inner = |c: &&polevault::engine::solid::ElementField| c.s > zone && c.s < l - zone;
    let centroid_max = fields
        .cells
        .iter()
        .filter(inner)
        .map(|c| c.axial_strain.abs())
        .fold(0.0, f64::max);
    let tension_max = fields
        .cells
        .iter()
        .filter(inner)
        .map(|c| c.wall_axial_strain)
        .fold(f64::MIN, f64::max);
    let mid_max = fields
        .cells
        .iter()
        .filter(|c| (c.s - 0.5 * l).abs() < 0.1 * l)
        .map(|c| c.wall_axial_strain.abs())
        .fold(0.0, f64::max);
    let pct = |v: f64, r: f64| 100.0 * (v.abs() / r - 1.0);
    println!(
        "pure bending: θ = {th:.6} rad, κ = {kappa:.6} 1/m, κR = {kr:.6e}, polygon vertex ρ_o/R = {:.5}\n  \
         end zones {zone:.3} m: max axial strain {:.6e} ({:+.3} % vs κR) at s = {:.3} m (element {}), tension \
         side {:.6e} ({:+.3} %), in |s − L/2| < 0.1 L {:.6e} ({:+.3} %), centroid values {:.6e} ({:+.2} %); \
         max axial stress {:.4e} Pa ({:+.2} % vs E κR) at s = {:.3} m, max von Mises {:.4e} Pa at s = {:.3} m",
        m.mesh.rho[0] / s.r_out,
        ex.max_axial_strain,
        pct(ex.max_axial_strain, kr),
        ex.s_axial_strain,
        ex.elem_axial_strain,
        tension_max,
        pct(tension_max, kr),
        mid_max,
        pct(mid_max, kr),
        centroid_max,
        pct(centroid_max, kr),
        ex.max_axial_stress,
        pct(ex.max_axial_stress, E * kr),
        ex.s_axial_stress,
        ex.max_von_mises,
        ex.s_von_mises
    );
    assert!(pct(ex.max_axial_strain, kr).abs() < 2.0);
    assert!(pct(tension_max, kr).abs() < 2.0);
    assert!(
        pct(centroid_max, kr) < -4.0,
        "the centroid alone misses the outer fibre"
    );
    let sc = fields.cells[ex.elem_axial_strain].s;
    assert!(sc > zone && sc < l - zone, "extreme in an end zone");
    assert!(zone < 0.03 * l);
    assert!(pct(ex.max_axial_stress, E * kr).abs() < 2.0);

    // the summary is the brute-force extreme of the per-element wall values outside the end zones
    let brute = fields
        .cells
        .iter()
        .filter(inner)
        .fold((0.0f64, 0.0f64, 0.0f64), |a, c| {
            (
                if c.wall_axial_strain.abs() > a.0.abs() {
                    c.wall_axial_strain
                } else {
                    a.0
                },
                if c.wall_axial_stress.abs() > a.1.abs() {
                    c.wall_axial_stress
                } else {
                    a.1
                },
                a.2.max(c.wall_von_mises),
            )
        });
    assert_eq!(
        brute,
        (ex.max_axial_strain, ex.max_axial_stress, ex.max_von_mises)
    );

    fields.end_zone = 0.0;
    let ex0 = fields.evaluate(&m, &u).unwrap();
    println!(
        "  no end zones: max axial strain {:.6e} ({:+.3} % vs κR) at s = {:.4} m ({:.1} mm from a tie face), \
         max axial stress {:.4e} Pa ({:+.2} %), max von Mises {:.4e} Pa at s = {:.4} m",
        ex0.max_axial_strain,
        pct(ex0.max_axial_strain, kr),
        ex0.s_axial_strain,
        1e3 * ex0.s_axial_strain.min(l - ex0.s_axial_strain),
        ex0.max_axial_stress,
        pct(ex0.max_axial_stress, E * kr),
        ex0.max_von_mises,
        ex0.s_von_mises
    );
    assert!(ex0.max_axial_strain.abs() >= ex.max_axial_strain.abs());
}

/// The field summary allocates nothing and its cost per call is reported.
#[test]
fn evaluate_does_not_allocate() {
    let m = SolidModel::new(
        TubeMesh::new(TubeMeshParams::paper()),
        mat(),
        [RefFix::PIN, RefFix::FREE],
    )
    .unwrap();
    let u: Vec<f64> = (0..m.n_dof)
        .map(|i| 1e-4 * (((i * 37) % 101) as f64 / 101.0 - 0.5))
        .collect();
    let mut fields = SolidFields::new(&m);
    fields.evaluate(&m, &u).unwrap();
    let a0 = allocations();
    let t0 = Instant::now();
    let reps = 50;
    let mut acc = 0.0;
    for _ in 0..reps {
        acc += fields.evaluate(&m, &u).unwrap().max_von_mises;
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / reps as f64;
    let allocs = allocations() - a0;
    println!(
        "SolidFields::evaluate: {} elements, {us:.0} µs per call, {allocs} allocations in {reps} calls ({acc:.3e})",
        m.elems.len()
    );
    assert_eq!(allocs, 0);
}

// ---------------------------------------------------------------- VTK round trip

/// One parsed `DataArray`.
#[derive(Debug)]
struct Array {
    section: String,
    ncomp: usize,
    ty: String,
    values: Vec<f64>,
}

/// Parsed `.vtu`: piece counts, the comments and the arrays by name.
struct Vtu {
    n_points: usize,
    n_cells: usize,
    comments: String,
    arrays: HashMap<String, Array>,
}

fn parse_vtu(xml: &str) -> Vtu {
    use quick_xml::events::Event;
    use quick_xml::Reader;
    let mut r = Reader::from_str(xml);
    let (mut np, mut nc) = (None, None);
    let mut comments = String::new();
    let mut arrays = HashMap::new();
    let mut stack: Vec<String> = Vec::new();
    let mut current: Option<(String, Array)> = None;
    let attr = |e: &quick_xml::events::BytesStart, k: &str| -> Option<String> {
        e.try_get_attribute(k)
            .unwrap()
            .map(|a| a.unescape_value().unwrap().into_owned())
    };
    let mut root = None;
    loop {
        match r.read_event().unwrap() {
            Event::Eof => break,
            Event::Comment(c) => comments.push_str(&String::from_utf8_lossy(&c)),
            Event::Start(e) => {
                let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                match name.as_str() {
                    "VTKFile" => root = attr(&e, "type"),
                    "Piece" => {
                        np = attr(&e, "NumberOfPoints").map(|v| v.parse::<usize>().unwrap());
                        nc = attr(&e, "NumberOfCells").map(|v| v.parse::<usize>().unwrap());
                    }
                    "DataArray" => {
                        current = Some((
                            attr(&e, "Name").expect("DataArray Name"),
                            Array {
                                section: stack.last().cloned().unwrap_or_default(),
                                ncomp: attr(&e, "NumberOfComponents")
                                    .map_or(1, |v| v.parse().unwrap()),
                                ty: attr(&e, "type").expect("type"),
                                values: Vec::new(),
                            },
                        ));
                        assert_eq!(attr(&e, "format").as_deref(), Some("ascii"));
                    }
                    _ => {}
                }
                stack.push(name);
            }
            Event::Text(t) => {
                if let Some((_, a)) = current.as_mut() {
                    let txt = t.unescape().unwrap();
                    a.values
                        .extend(txt.split_whitespace().map(|v| v.parse::<f64>().unwrap()));
                }
            }
            Event::End(e) => {
                let name = stack.pop().unwrap();
                assert_eq!(name.as_bytes(), e.name().as_ref(), "balanced tags");
                if name == "DataArray" {
                    let (n, a) = current.take().unwrap();
                    assert!(arrays.insert(n, a).is_none(), "duplicate array");
                }
            }
            _ => {}
        }
    }
    assert!(stack.is_empty());
    assert_eq!(root.as_deref(), Some("UnstructuredGrid"));
    Vtu {
        n_points: np.unwrap(),
        n_cells: nc.unwrap(),
        comments,
        arrays,
    }
}

fn parse_pvd(xml: &str) -> Vec<(f64, String)> {
    use quick_xml::events::Event;
    use quick_xml::Reader;
    let mut r = Reader::from_str(xml);
    let mut out = Vec::new();
    let mut collection = false;
    loop {
        match r.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) if e.name().as_ref() == b"VTKFile" => {
                let t = e.try_get_attribute("type").unwrap().unwrap();
                assert_eq!(t.unescape_value().unwrap(), "Collection");
            }
            Event::Start(e) if e.name().as_ref() == b"Collection" => collection = true,
            Event::Empty(e) if e.name().as_ref() == b"DataSet" => {
                assert!(collection);
                let g = |k: &str| {
                    e.try_get_attribute(k)
                        .unwrap()
                        .unwrap()
                        .unescape_value()
                        .unwrap()
                        .into_owned()
                };
                out.push((g("timestep").parse().unwrap(), g("file")));
            }
            _ => {}
        }
    }
    out
}

/// Volume sign of a hexahedron from its corner points: det ∂x/∂ξ at the centre.
fn centre_jacobian(x: &[[f64; 3]; 8]) -> f64 {
    let mut j = [[0.0; 3]; 3];
    for a in 0..8 {
        for i in 0..3 {
            for k in 0..3 {
                j[i][k] += 0.125 * XI[a][k] * x[a][i];
            }
        }
    }
    det3(&j)
}

/// Write a bent state and the undeformed one as a series, parse every file back and check the grid and
/// the data against the model: counts, connectivity range, offsets, types, positive cell volumes, the
/// mirror image, array lengths, values bit for bit; the `.pvd` lists both steps.
#[test]
fn vtk_files_round_trip() {
    let s = section();
    let p = TubeMeshParams::paper();
    let m = SolidModel::new(TubeMesh::new(p), mat(), [RefFix::CLAMP, RefFix::FREE]).unwrap();
    let mut st = SolidStatics::new(&m, 1).unwrap();
    let mut u = vec![0.0; m.n_dof];
    let mut f = vec![0.0; m.n_dof];
    f[m.ref_dof(1, 2).unwrap()] = s.ei() * 0.5 / p.length;
    f[m.ref_dof(1, 1).unwrap()] = -200.0;
    st.solve(&m, &mut u, &f).unwrap();

    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("solid_fields_vtk");
    let _ = std::fs::remove_dir_all(&dir);
    let mut series = VtkSeries::new(&dir, "pole", true).unwrap();
    let mut fields = SolidFields::new(&m);
    let zero = vec![0.0; m.n_dof];
    series.write_step(0.0, &m, &zero, &mut fields).unwrap();
    let path = series.write_step(0.125, &m, &u, &mut fields).unwrap();
    // `fields` now holds the bent state

    let lay = VtuLayout::new(&m, true);
    let nn = m.mesh.nodes.len();
    let ne = m.elems.len();
    assert_eq!(lay.n_points, nn + nn - m.mesh.sym_nodes.len());
    assert_eq!(lay.n_cells, 2 * ne);
    let xml = std::fs::read_to_string(&path).unwrap();
    let v = parse_vtu(&xml);
    assert_eq!((v.n_points, v.n_cells), (lay.n_points, lay.n_cells));
    assert!(v
        .comments
        .contains("MIRRORED across the symmetry plane z = 0"));
    let arr = |n: &str| v.arrays.get(n).unwrap_or_else(|| panic!("array {n}"));
    // points
    let pts = arr("Points");
    assert_eq!(
        (pts.section.as_str(), pts.ncomp, pts.values.len()),
        ("Points", 3, 3 * v.n_points)
    );
    for a in 0..nn {
        let x = m.position(&u, a);
        let d = m.displacement(&u, a);
        let x0 = m.mesh.nodes[a];
        for k in 0..3 {
            assert_eq!(pts.values[3 * a + k], x0[k] + d[k]);
            assert!((pts.values[3 * a + k] - x[k]).abs() < 1e-12);
        }
    }
    for (k, &a) in lay.mirror_src.iter().enumerate() {
        let q = nn + k;
        assert_eq!(pts.values[3 * q], pts.values[3 * a]);
        assert_eq!(pts.values[3 * q + 1], pts.values[3 * a + 1]);
        assert_eq!(pts.values[3 * q + 2], -pts.values[3 * a + 2]);
        assert!(pts.values[3 * a + 2] > 0.0);
    }
    // cells
    let conn = arr("connectivity");
    let offs = arr("offsets");
    let types = arr("types");
    assert_eq!(conn.section, "Cells");
    assert_eq!(
        (conn.ty.as_str(), offs.ty.as_str(), types.ty.as_str()),
        ("Int64", "Int64", "UInt8")
    );
    assert_eq!(conn.values.len(), 8 * v.n_cells);
    assert_eq!(offs.values.len(), v.n_cells);
    assert_eq!(types.values.len(), v.n_cells);
    assert!(conn
        .values
        .iter()
        .all(|&c| c >= 0.0 && c < v.n_points as f64 && c.fract() == 0.0));
    assert!(offs
        .values
        .iter()
        .enumerate()
        .all(|(c, &o)| o == (8 * (c + 1)) as f64));
    assert!(types.values.iter().all(|&t| t == VTK_HEXAHEDRON as f64));
    let mut used = vec![false; v.n_points];
    let (mut vmin, mut vsum) = (f64::INFINITY, 0.0);
    for c in 0..v.n_cells {
        let mut x = [[0.0; 3]; 8];
        for k in 0..8 {
            let pi = conn.values[8 * c + k] as usize;
            used[pi] = true;
            x[k] = [
                pts.values[3 * pi],
                pts.values[3 * pi + 1],
                pts.values[3 * pi + 2],
            ];
        }
        let jv = 8.0 * centre_jacobian(&x);
        vmin = vmin.min(jv);
        vsum += jv;
    }
    assert!(used.iter().all(|&b| b), "every point belongs to a cell");
    assert!(vmin > 0.0, "a cell with non-positive volume: {vmin:e}");
    let tube_vol = s.area() * p.length;
    println!(
        "vtu: {} points, {} cells, {} bytes, cell volumes (centre Jacobian) sum {:.6e} m³ vs A L = {:.6e} m³ \
         (deformed), min {vmin:.3e} m³",
        v.n_points,
        v.n_cells,
        xml.len(),
        vsum,
        tube_vol
    );
    assert!((vsum / tube_vol - 1.0).abs() < 0.01);
    // point data
    let disp = arr("displacement");
    assert_eq!(
        (disp.section.as_str(), disp.ncomp, disp.values.len()),
        ("PointData", 3, 3 * v.n_points)
    );
    for (k, &a) in lay.mirror_src.iter().enumerate() {
        let q = nn + k;
        assert_eq!(disp.values[3 * q + 2], -disp.values[3 * a + 2]);
    }
    // cell data
    let mut names = 0;
    for (name, nc) in polevault::engine::solid::vtk::cell_array_names() {
        let a = arr(name);
        assert_eq!(
            (a.section.as_str(), a.ncomp, a.values.len()),
            ("CellData", nc, nc * v.n_cells),
            "{name}"
        );
        names += 1;
    }
    assert!(names >= 12);
    let sig = arr("cauchy_stress");
    let gl = arr("green_lagrange_strain");
    let vm = arr("von_mises");
    let sw = arr("wall_axial_strain");
    for (e, c) in fields.cells.iter().enumerate() {
        let full = [
            c.cauchy[0],
            c.cauchy[3],
            c.cauchy[5],
            c.cauchy[3],
            c.cauchy[1],
            c.cauchy[4],
            c.cauchy[5],
            c.cauchy[4],
            c.cauchy[2],
        ];
        for k in 0..9 {
            assert_eq!(sig.values[9 * e + k], full[k]);
            let refl = if (k / 3 == 2) != (k % 3 == 2) {
                -1.0
            } else {
                1.0
            };
            assert_eq!(sig.values[9 * (ne + e) + k], refl * full[k]);
        }
        assert_eq!(gl.values[9 * e + 2], c.green_lagrange[5]);
        assert_eq!(vm.values[e], c.von_mises);
        assert_eq!(vm.values[ne + e], c.von_mises);
        assert_eq!(sw.values[e], c.wall_axial_strain);
    }
    let t = arr("TimeValue");
    assert_eq!(
        (t.section.as_str(), t.values.as_slice()),
        ("FieldData", &[0.125][..])
    );

    // the series
    let pvd = parse_pvd(&std::fs::read_to_string(series.pvd_path()).unwrap());
    assert_eq!(pvd.len(), 2);
    assert_eq!(pvd[0], (0.0, "pole_0000.vtu".to_string()));
    assert_eq!(pvd[1], (0.125, "pole_0001.vtu".to_string()));
    for (_, file) in &pvd {
        let v = parse_vtu(&std::fs::read_to_string(dir.join(file)).unwrap());
        assert_eq!((v.n_points, v.n_cells), (lay.n_points, lay.n_cells));
    }
    // undeformed step: zero displacement and stress
    let v0 = parse_vtu(&std::fs::read_to_string(dir.join(&pvd[0].1)).unwrap());
    assert!(v0.arrays["displacement"].values.iter().all(|&d| d == 0.0));
    assert!(v0.arrays["von_mises"]
        .values
        .iter()
        .all(|&d| d.abs() < 1e-3));

    // not mirrored: the half model alone
    let mut buf = Vec::new();
    let frame = VtuFrame {
        model: &m,
        u: &u,
        cells: &fields.cells,
        time: 0.125,
        mirror: false,
    };
    write_vtu(&mut buf, &frame).unwrap();
    let vh = parse_vtu(std::str::from_utf8(&buf).unwrap());
    assert_eq!((vh.n_points, vh.n_cells), (nn, ne));
    println!("pvd: {:?}; files in {}", pvd, dir.display());
}

/// The recovery on one element of the tube at a known uniform deformation: F, E, σ and the fibre values.
#[test]
fn element_field_of_a_homogeneous_deformation() {
    let p = TubeMeshParams::paper();
    let mt = mat();
    let m = SolidModel::new(TubeMesh::new(p), mt, [RefFix::PIN, RefFix::FREE]).unwrap();
    let ax = SolidFields::new(&m).axes;
    // rotation by 0.3 rad about z after a stretch 1.02 along x with lateral 0.995
    let (sn, cs) = 0.3f64.sin_cos();
    let rot = [[cs, -sn, 0.0], [sn, cs, 0.0], [0.0, 0.0, 1.0]];
    let st = [1.02, 0.995, 0.995];
    let mut f = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            f[i][j] = rot[i][j] * st[j];
        }
    }
    let e = 100;
    let el = &m.elems[e];
    let mut u = [[0.0; 3]; 8];
    for a in 0..8 {
        let x = m.mesh.nodes[el.nodes[a]];
        for i in 0..3 {
            u[a][i] = (0..3).map(|j| f[i][j] * x[j]).sum::<f64>() - x[i];
        }
    }
    let fe = element_field(el, &ax[e], &mt, &u).unwrap();
    let mut df: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            df = df.max((fe.f[i][j] - f[i][j]).abs());
        }
    }
    let exx = 0.5 * (1.02f64 * 1.02 - 1.0);
    let s_lab = mt.cauchy(&f).unwrap();
    // axial stress = the rotated-frame σ_xx of the stretch alone
    let sd = mt
        .cauchy(&[[1.02, 0.0, 0.0], [0.0, 0.995, 0.0], [0.0, 0.0, 0.995]])
        .unwrap();
    println!(
        "homogeneous: |ΔF| {df:.1e}, E11 {:.12e} vs {exx:.12e}, axial dir ({:.12}, {:.12}), ln λ {:.12e}, σ_a {:.9e} vs {:.9e}, \
         wall − centroid strain {:.1e}",
        fe.green_lagrange[0],
        fe.axial_dir[0],
        fe.axial_dir[1],
        fe.axial_strain,
        fe.axial_stress,
        sd[0],
        fe.wall_axial_strain - fe.axial_strain
    );
    assert!(df < 1e-12);
    assert!((fe.green_lagrange[0] - exx).abs() < 1e-12 && fe.green_lagrange[3].abs() < 1e-12);
    assert!((fe.axial_dir[0] - cs).abs() < 1e-12 && (fe.axial_dir[1] - sn).abs() < 1e-12);
    assert!((fe.axial_strain - 1.02f64.ln()).abs() < 1e-12);
    assert!((fe.axial_stress / sd[0] - 1.0).abs() < 1e-9);
    assert!((fe.von_mises / von_mises(&s_lab) - 1.0).abs() < 1e-12);
    assert!((fe.wall_axial_strain - fe.axial_strain).abs() < 1e-12);
    assert!((fe.wall_axial_stress / fe.axial_stress - 1.0).abs() < 1e-9);
}
