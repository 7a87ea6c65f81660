//! Cost of one Newton iteration of the continuum pole (assembly + supernodal LLᵀ refactorisation + solve) at
//! three mesh sizes, with the growth exponent in the number of unknowns, single- and two-threaded assembly,
//! and a check that the single-threaded iteration does not allocate.
//!
//! Second part: the same pole inside the engine's `Model`/`System`/`Dynamics` (the vault's configuration:
//! pinned base node, 80 kg point mass on the connector at the tip), one Newton iteration of the dynamic step
//! (saddle-point assembly + supernodal LDLᵀ with AMD + solve) at three meshes with the growth exponent,
//! whole time steps, allocations per step, and the projected wall time of a 1 s vault at h = 1 ms.
//!
//! `cargo bench --bench solid`

// Numeric kernels index several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

mod common;
use common::allocations;

use std::time::Instant;

use polevault::engine::solid::{
    NeoHooke, RefFix, SolidModel, SolidStatics, TubeMesh, TubeMeshParams,
};
use polevault::engine::{
    rotated, Coefficients, ContinuumMaterial, Dynamics, GenAlpha, Model, NewtonSettings, Parts,
};
use std::hint::black_box;

struct Row {
    n_dof: usize,
    nnz_l: usize,
    asm1: f64,
    asm2: f64,
    fact: f64,
    solve: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(p: TubeMeshParams, reps: usize) -> Row {
    let mat = NeoHooke::from_e_nu(37.5e9, 0.285, 1887.5);
    let m = SolidModel::new(TubeMesh::new(p), mat, [RefFix::PIN, RefFix::ROLLER_Y]).unwrap();
    let mut st1 = SolidStatics::new(&m, 1).unwrap();
    let mut st2 = SolidStatics::new(&m, 2).unwrap();
    // a bent state: the flex-test load, one Newton step from the reference
    let mut f = vec![0.0; m.n_dof];
    let w = m.mesh.section_weights();
    for (k, a) in m.mesh.section_nodes(p.n_axial / 2).enumerate() {
        f[m.node_dof(a, 1).unwrap()] = -222.7 * w[k];
    }
    let mut u = vec![0.0; m.n_dof];
    st1.iteration(&m, &u, &f).unwrap();
    for (a, b) in u.iter_mut().zip(&st1.rr) {
        *a += b;
    }
    let cap = || Vec::with_capacity(reps);
    let (mut a1, mut a2, mut fa, mut so) = (cap(), cap(), cap(), cap());
    let mut ff = vec![0.0; m.n_dof];
    let mut vals = vec![0.0; m.nnz()];
    let mut rhs = vec![0.0; m.n_dof];
    let allocs0 = allocations();
    for _ in 0..reps {
        let t = Instant::now();
        m.assemble(&u, &mut ff, Some(&mut vals), &mut st1.bufs)
            .unwrap();
        a1.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        st1.llt.factorize(&vals).unwrap();
        fa.push(t.elapsed().as_secs_f64());
        rhs.copy_from_slice(&ff);
        let t = Instant::now();
        st1.llt.solve_in_place(&mut rhs);
        so.push(t.elapsed().as_secs_f64());
    }
    let allocs = allocations() - allocs0;
    assert_eq!(
        allocs, 0,
        "single-threaded iteration allocated {allocs} times"
    );
    for _ in 0..reps {
        let t = Instant::now();
        m.assemble(&u, &mut ff, Some(&mut vals), &mut st2.bufs)
            .unwrap();
        a2.push(t.elapsed().as_secs_f64());
    }
    Row {
        n_dof: m.n_dof,
        nnz_l: st1.llt.nnz_factor(),
        asm1: median(a1) * 1e3,
        asm2: median(a2) * 1e3,
        fact: median(fa) * 1e3,
        solve: median(so) * 1e3,
    }
}

/// The vault's configuration with the continuum pole of mesh `p`, advanced `steps` steps of 1 ms from
/// take-off (8 m/s at 18°, pole at 30°, connector held), so the pole is bent.
fn vault_rig(p: TubeMeshParams, steps: usize) -> (Model, Dynamics) {
    let phi = 30f64.to_radians();
    let psi0 = std::f64::consts::PI - phi;
    let mat = ContinuumMaterial {
        e: 37.5e9,
        nu: 0.285,
        rho: 1887.5,
    };
    let (mut m, pn) = Model::continuum_pole(9.81, p, mat, [0.0, 0.0], psi0).unwrap();
    m.pin(pn.base);
    let rel0 = [-1.041, 0.310];
    let r = rotated(psi0, rel0);
    let tp = m.nodes[pn.tip];
    let mass = m.add_mass(80.0, [tp[0] + r[0], tp[1] + r[1]]);
    m.add_connector(pn.tip, mass, psi0, rel0);
    let mut v0 = vec![0.0; m.n_dof()];
    let md = m.mass_dofs(mass);
    let a = 18f64.to_radians();
    v0[md[0]] = 8.0 * a.cos();
    v0[md[1]] = 8.0 * a.sin();
    let settings = NewtonSettings {
        tol: 1e-8,
        max_iter: 25,
        max_cuts: 6,
        length_scale: p.length,
    };
    let mut d = Dynamics::config(GenAlpha::new(0.8), settings)
        .start(&m, 0.0, m.reference_q(), v0)
        .unwrap();
    d.project_velocities(&m, &vec![0.0; m.n_lagrange()])
        .unwrap();
    for _ in 0..steps {
        d.advance(&mut m, 1e-3, &mut |_, _, _| {}).unwrap();
    }
    (m, d)
}

fn in_dynamics() {
    println!();
    println!(
        "continuum pole in Model/System/Dynamics (vault rig, state at t = 0.05 s), one Newton iteration (median, ms)"
    );
    println!(
        "{:>12} {:>7} {:>9} {:>9} {:>13} {:>10}",
        "mesh", "unknowns", "nnz(L)", "assembly", "factor+solve", "iteration"
    );
    let meshes = [(16usize, 30usize), (24, 60), (32, 120)];
    let mut rows = vec![];
    for &(nc, na) in &meshes {
        let p = TubeMeshParams {
            n_circ: nc,
            n_axial: na,
            ..TubeMeshParams::paper()
        };
        let (m, d) = vault_rig(p, 50);
        let mut sys = d.system().clone();
        let st = d.state().clone();
        let coef = Coefficients {
            load: 0.0,
            mass: 1.0,
            stiffness: 3e-7,
        };
        let mut rhs = vec![0.0; sys.n_dof() + sys.n_lagrange()];
        let reps = 21;
        let (mut ta, mut tf, mut ti) = (vec![], vec![], vec![]);
        for _ in 0..reps {
            let t = Instant::now();
            sys.assemble(&m, &st.q, &st.lam, &coef, Parts::ResidualAndMatrix)
                .unwrap();
            ta.push(t.elapsed().as_secs_f64() * 1e3);
            rhs.copy_from_slice(sys.residual());
            let t = Instant::now();
            sys.factorize().unwrap();
            sys.solve_in_place(black_box(&mut rhs));
            tf.push(t.elapsed().as_secs_f64() * 1e3);
        }
        for _ in 0..reps {
            let t = Instant::now();
            sys.assemble(&m, &st.q, &st.lam, &coef, Parts::ResidualAndMatrix)
                .unwrap();
            rhs.copy_from_slice(sys.residual());
            sys.factorize().unwrap();
            sys.solve_in_place(black_box(&mut rhs));
            ti.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let (a, f, it) = (median(ta), median(tf), median(ti));
        println!(
            "{:>12} {:7} {:9} {:9.2} {:13.2} {:10.2}",
            format!("{nc}x1x{na}"),
            m.n_dof() + m.n_lagrange(),
            sys.solver().nnz_factor(),
            a,
            f,
            it
        );
        rows.push(((m.n_dof() + m.n_lagrange()) as f64, it));
        if (nc, na) == (24, 60) {
            // Whole time steps from the bent state, allocations, and the projection to a 1 s vault.
            let steps = 40;
            let (mut mm, mut dd) = (m.clone(), d.clone());
            let a0 = allocations();
            let t = Instant::now();
            let mut iters = 0;
            for _ in 0..steps {
                iters += dd
                    .advance(&mut mm, 1e-3, &mut |_, _, _| {})
                    .unwrap()
                    .iterations;
            }
            let per_step = t.elapsed().as_secs_f64() / steps as f64;
            let allocs = allocations() - a0;
            println!(
                "  default mesh: {:.1} ms per time step ({:.2} Newton iterations per step), {} allocations in {steps} steps; \
                 a 1 s vault at h = 1 ms: ≈ {:.0} s wall",
                per_step * 1e3,
                iters as f64 / steps as f64,
                allocs,
                per_step * 1000.0
            );
        }
    }
    let (r0, r2) = (rows[0], rows[2]);
    println!(
        "growth exponent of the iteration in the number of unknowns (first → last mesh): {:.2}",
        (r2.1 / r0.1).ln() / (r2.0 / r0.0).ln()
    );
}

fn main() {
    if std::env::args().any(|a| a == "--dynamics-only") {
        in_dynamics();
        return;
    }
    let meshes = [(16usize, 30usize), (24, 60), (32, 120)];
    println!(
        "continuum pole, one Newton iteration (median, ms); half model, n_wall = 1, grading 0.8"
    );
    println!(
        "{:>12} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8} {:>10} {:>10}",
        "mesh",
        "dofs",
        "nnz(L)",
        "asm 1thr",
        "asm 2thr",
        "factor",
        "solve",
        "iter 1thr",
        "iter best"
    );
    let mut rows = Vec::new();
    for &(nc, na) in &meshes {
        let p = TubeMeshParams {
            n_circ: nc,
            n_axial: na,
            ..TubeMeshParams::paper()
        };
        let r = bench(p, 31);
        let it1 = r.asm1 + r.fact + r.solve;
        let itb = r.asm1.min(r.asm2) + r.fact + r.solve;
        println!(
            "{:>12} {:7} {:9} {:9.2} {:9.2} {:9.2} {:8.2} {:10.2} {:10.2}",
            format!("{nc}x1x{na}"),
            r.n_dof,
            r.nnz_l,
            r.asm1,
            r.asm2,
            r.fact,
            r.solve,
            it1,
            itb
        );
        rows.push((r.n_dof as f64, itb, r.asm1, r.fact));
    }
    let expo = |a: (f64, f64), b: (f64, f64)| (b.1 / a.1).ln() / (b.0 / a.0).ln();
    let (r0, r2) = (rows[0], rows[2]);
    println!(
        "growth exponent in the number of unknowns (first → last mesh): iteration {:.2}, assembly {:.2}, factorisation {:.2}",
        expo((r0.0, r0.1), (r2.0, r2.1)),
        expo((r0.0, r0.2), (r2.0, r2.2)),
        expo((r0.0, r0.3), (r2.0, r2.3))
    );
    in_dynamics();
}
