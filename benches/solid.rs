//! Cost of one Newton iteration of the continuum pole (assembly + supernodal LLᵀ refactorisation + solve) at
//! three mesh sizes, with the growth exponent in the number of unknowns, single- and two-threaded assembly,
//! and a check that the single-threaded iteration does not allocate.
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

fn main() {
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
}
