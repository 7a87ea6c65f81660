//! The continuum tube against beam theory: cantilever (Euler–Bernoulli + Timoshenko shear), mesh
//! convergence (the table that fixed the defaults of `TubeMeshParams::paper`), and the paper's flex test
//! against the beam model's flex number.
//!
//! `cargo test --release --test solid_tube -- --nocapture --test-threads 1`

// Numeric kernels index several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use polevault::engine::solid::{
    NeoHooke, RefFix, SolidModel, SolidStatics, TubeMesh, TubeMeshParams,
};
use polevault::engine::TubeSection;
use polevault::vault::VaultParams;

const E: f64 = 37.5e9;
const NU: f64 = 0.285;
const RHO: f64 = 1887.5;

fn section() -> TubeSection {
    TubeSection {
        r_out: 0.021,
        wall: 0.0025,
        e: E,
        nu: NU,
        rho: RHO,
    }
}

fn mesh(n_circ: usize, n_wall: usize, n_axial: usize, exact: bool) -> TubeMeshParams {
    TubeMeshParams {
        n_circ,
        n_wall,
        n_axial,
        exact_section: exact,
        ..TubeMeshParams::paper()
    }
}

struct Cantilever {
    tip: f64,
    rel_err: f64,
    hg_ratio: f64,
    n_dof: usize,
    ms_per_iter: f64,
}

/// Base reference node clamped, tip reference node loaded with P in −y; linear range (tip ≈ L/1000).
fn cantilever(p: TubeMeshParams) -> Cantilever {
    let s = section();
    let mat = NeoHooke::from_e_nu(E, NU, RHO);
    let m = SolidModel::new(TubeMesh::new(p), mat, [RefFix::CLAMP, RefFix::FREE]).unwrap();
    let l = p.length;
    let pload = 3.0 * s.ei() / l.powi(3) * (l / 1000.0);
    let mut f = vec![0.0; m.n_dof];
    f[m.ref_dof(1, 1).unwrap()] = -pload;
    let mut st = SolidStatics::new(&m, 1).unwrap();
    let mut u = vec![0.0; m.n_dof];
    let t0 = Instant::now();
    let stats = st.solve(&m, &mut u, &f).unwrap();
    let ms_per_iter = t0.elapsed().as_secs_f64() * 1e3 / (stats.iterations + 1) as f64;
    let tip = -u[m.ref_dof(1, 1).unwrap()];
    let exact = pload * l.powi(3) / (3.0 * s.ei()) + pload * l / s.gas();
    Cantilever {
        tip,
        rel_err: tip / exact - 1.0,
        hg_ratio: stats.energies.hourglass / stats.energies.strain,
        n_dof: m.n_dof,
        ms_per_iter,
    }
}

#[test]
fn cantilever_default_mesh_matches_beam_theory() {
    let c = cantilever(TubeMeshParams::paper());
    println!(
        "default mesh: tip {:.6} mm, error vs EB+Timoshenko {:+.3} %, W_hg/W_strain {:.3} %, {} dofs, {:.1} ms/iteration",
        c.tip * 1e3,
        100.0 * c.rel_err,
        100.0 * c.hg_ratio,
        c.n_dof,
        c.ms_per_iter
    );
    assert!(
        c.rel_err.abs() < 0.01,
        "cantilever error {:.3} %",
        100.0 * c.rel_err
    );
    assert!(
        c.hg_ratio < 0.01,
        "hourglass energy {:.3} % of strain energy",
        100.0 * c.hg_ratio
    );
}

#[test]
fn cantilever_mesh_convergence() {
    println!("n_circ n_wall n_axial exact grading  dofs   tip/mm      err/%    W_hg/W/%  ms/iter");
    let mut rows = Vec::new();
    for &(nc, nw, na, ex, gr) in &[
        (8, 1, 60, true, 0.8),
        (12, 1, 60, true, 0.8),
        (16, 1, 60, true, 0.8),
        (24, 1, 60, true, 0.8),
        (32, 1, 60, true, 0.8),
        (24, 1, 60, false, 0.8),
        (24, 1, 60, true, 0.0),
        (24, 2, 60, true, 0.8),
        (24, 1, 15, true, 0.8),
        (24, 1, 30, true, 0.8),
        (24, 1, 120, true, 0.8),
    ] {
        let c = cantilever(TubeMeshParams {
            grading: gr,
            ..mesh(nc, nw, na, ex)
        });
        println!(
            "{nc:6} {nw:6} {na:7} {ex:5} {gr:7} {:6} {:10.6} {:+9.4} {:9.4} {:8.1}",
            c.n_dof,
            c.tip * 1e3,
            100.0 * c.rel_err,
            100.0 * c.hg_ratio,
            c.ms_per_iter
        );
        rows.push(((nc, nw, na, ex, gr), c));
    }
    // axial refinement: the error falls (observed order printed)
    let e = |na: usize| {
        rows.iter()
            .find(|r| r.0 == (24, 1, na, true, 0.8))
            .unwrap()
            .1
            .rel_err
    };
    let (e15, e30, e60) = (e(15), e(30), e(60));
    let order = ((e15 - e30) / (e30 - e60)).abs().log2();
    println!("axial convergence order (15/30/60 elements, Richardson): {order:.2}");
    assert!(order > 1.0, "axial convergence order {order}");
}

/// The flex test of the beam code (`VaultParams::flex_number`) on the continuum: base pinned, top on a
/// roller, 22.7 kg × 9.81 at mid-span spread over the mid cross-section, nonlinear, 4 load steps.
#[test]
fn flex_test_matches_beam() {
    let beam = VaultParams::default().flex_number().unwrap();
    let p = TubeMeshParams::paper();
    let mat = NeoHooke::from_e_nu(E, NU, RHO);
    let mesh = TubeMesh::new(p);
    let w = mesh.section_weights();
    let mid = mesh.section_nodes(p.n_axial / 2);
    let m = SolidModel::new(mesh, mat, [RefFix::PIN, RefFix::ROLLER_Y]).unwrap();
    let load = 22.7 * 9.81;
    let mut f = vec![0.0; m.n_dof];
    for (k, a) in mid.clone().enumerate() {
        f[m.node_dof(a, 1).unwrap()] = -load * w[k];
    }
    let mut st = SolidStatics::new(&m, 1).unwrap();
    let mut u = vec![0.0; m.n_dof];
    let mut iters = 0;
    let mut en = Default::default();
    for step in 1..=4 {
        let fs: Vec<f64> = f.iter().map(|v| v * step as f64 / 4.0).collect();
        let s = st.solve(&m, &mut u, &fs).unwrap();
        iters += s.iterations;
        en = s.energies;
    }
    let defl: f64 = -mid
        .enumerate()
        .map(|(k, a)| w[k] * (m.position(&u, a)[1] - m.mesh.nodes[a][1]))
        .sum::<f64>();
    let flex = defl * 100.0;
    println!(
        "flex test: continuum {flex:.4} cm vs beam {beam:.4} cm ({:+.3} %), {iters} Newton iterations, \
         W_hg/W_strain = {:.3} %",
        100.0 * (flex / beam - 1.0),
        100.0 * en.hourglass / en.strain
    );
    assert!((flex / beam - 1.0).abs() < 0.005);
}

/// Large rotation through the ties: a tip moment M bends the cantilever into a circular arc of curvature
/// κ = M/EI (elastica); at κL = π/2 the tip sits at (sin κL, 1 − cos κL)/κ and is rotated by κL.
#[test]
fn tip_moment_bends_into_a_quarter_circle() {
    let s = section();
    let p = TubeMeshParams::paper();
    let mat = NeoHooke::from_e_nu(E, NU, RHO);
    let m = SolidModel::new(TubeMesh::new(p), mat, [RefFix::CLAMP, RefFix::FREE]).unwrap();
    let l = p.length;
    let kl = std::f64::consts::FRAC_PI_2;
    let moment = s.ei() * kl / l;
    let mut st = SolidStatics::new(&m, 1).unwrap();
    let mut u = vec![0.0; m.n_dof];
    let mut f = vec![0.0; m.n_dof];
    let steps = 8;
    let mut iters = 0;
    let mut en = Default::default();
    for k in 1..=steps {
        f[m.ref_dof(1, 2).unwrap()] = moment * k as f64 / steps as f64;
        let r = st.solve(&m, &mut u, &f).unwrap();
        iters += r.iterations;
        en = r.energies;
    }
    let (xr, th) = m.ref_state(&u, 1);
    let kappa = kl / l;
    let exact = [kl.sin() / kappa, (1.0 - kl.cos()) / kappa];
    let err = ((xr[0] - exact[0]).powi(2) + (xr[1] - exact[1]).powi(2)).sqrt() / l;
    let w_exact = 0.5 * moment * kl;
    println!(
        "tip moment, κL = π/2: tip ({:.5}, {:.5}) m vs elastica ({:.5}, {:.5}) m, |Δ|/L = {:.2e}, θ = {:.5} vs {:.5}, \
         W = {:.3} J vs M²L/(2EI) = {:.3} J, W_hg/W = {:.3} %, {iters} Newton iterations",
        xr[0], xr[1], exact[0], exact[1], err, th, kl, en.strain + en.hourglass, w_exact,
        100.0 * en.hourglass / en.strain
    );
    assert!(err < 0.005, "tip position error {err:e}");
    assert!((th / kl - 1.0).abs() < 0.005);
}

/// Two-thread assembly gives the single-thread force and tangent (up to summation order).
#[test]
fn two_thread_assembly_matches_one() {
    let p = TubeMeshParams::paper();
    let m = SolidModel::new(
        TubeMesh::new(p),
        NeoHooke::from_e_nu(E, NU, RHO),
        [RefFix::PIN, RefFix::FREE],
    )
    .unwrap();
    let u: Vec<f64> = (0..m.n_dof)
        .map(|i| 1e-4 * (((i * 37) % 101) as f64 / 101.0 - 0.5))
        .collect();
    let (mut f1, mut f2) = (vec![0.0; m.n_dof], vec![0.0; m.n_dof]);
    let (mut v1, mut v2) = (vec![0.0; m.nnz()], vec![0.0; m.nnz()]);
    let e1 = m
        .assemble(&u, &mut f1, Some(&mut v1), &mut [m.buffers()])
        .unwrap();
    let e2 = m
        .assemble(&u, &mut f2, Some(&mut v2), &mut [m.buffers(), m.buffers()])
        .unwrap();
    let fmax = f1.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let vmax = v1.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(f1
        .iter()
        .zip(&f2)
        .all(|(a, b)| (a - b).abs() <= 1e-12 * fmax));
    assert!(v1
        .iter()
        .zip(&v2)
        .all(|(a, b)| (a - b).abs() <= 1e-12 * vmax));
    assert!((e1.strain - e2.strain).abs() <= 1e-12 * e1.strain);
}

/// Linear pure bending: a small tip moment gives θ = ML/EI and δ = ML²/(2EI). The remaining difference is
/// the rigid clamp face blocking the Poisson contraction (a boundary layer ≈ R long).
#[test]
fn small_tip_moment_pure_bending() {
    let s = section();
    let p = TubeMeshParams::paper();
    let mat = NeoHooke::from_e_nu(E, NU, RHO);
    let m = SolidModel::new(TubeMesh::new(p), mat, [RefFix::CLAMP, RefFix::FREE]).unwrap();
    let l = p.length;
    let moment = s.ei() * 1e-3 / l;
    let mut f = vec![0.0; m.n_dof];
    f[m.ref_dof(1, 2).unwrap()] = moment;
    let mut st = SolidStatics::new(&m, 1).unwrap();
    let mut u = vec![0.0; m.n_dof];
    let r = st.solve(&m, &mut u, &f).unwrap();
    let (xr, th) = m.ref_state(&u, 1);
    let (th_b, d_b) = (moment * l / s.ei(), moment * l * l / (2.0 * s.ei()));
    println!(
        "pure bending: θ {:+.4} %, δ {:+.4} % vs beam, W_hg/W = {:.3} %",
        100.0 * (th / th_b - 1.0),
        100.0 * (xr[1] / d_b - 1.0),
        100.0 * r.energies.hourglass / r.energies.strain
    );
    assert!((th / th_b - 1.0).abs() < 0.005 && (xr[1] / d_b - 1.0).abs() < 0.005);
}
