//! The continuum pole in implicit dynamics (a stand-in for the engine's driver until `System` hosts the
//! solid): released from the flex-test deflection (pinned base, roller top, no gravity), trapezoidal
//! Newmark (β = 1/4, γ = 1/2, energy-conserving for a linear system) with the lumped mass and the
//! consistent tangent. Checks the energy balance (kinetic + strain + hourglass) and reports Newton
//! iterations and wall time per step.
//!
//! `cargo test --release --test solid_dynamics -- --nocapture`

// Numeric kernels index several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use polevault::engine::solid::{
    NeoHooke, RefFix, SolidLlt, SolidModel, SolidStatics, TubeMesh, TubeMeshParams,
};

#[test]
fn free_vibration_conserves_energy() {
    let p = TubeMeshParams::paper();
    let mesh = TubeMesh::new(p);
    let w = mesh.section_weights();
    let mid = mesh.section_nodes(p.n_axial / 2);
    let m = SolidModel::new(
        mesh,
        NeoHooke::from_e_nu(37.5e9, 0.285, 1887.5),
        [RefFix::PIN, RefFix::ROLLER_Y],
    )
    .unwrap();
    let n = m.n_dof;
    // initial state: the flex test
    let mut f = vec![0.0; n];
    for (k, a) in mid.clone().enumerate() {
        f[m.node_dof(a, 1).unwrap()] = -22.7 * 9.81 * w[k];
    }
    let mut st = SolidStatics::new(&m, 1).unwrap();
    let mut u = vec![0.0; n];
    for s in 1..=4 {
        let fs: Vec<f64> = f.iter().map(|v| v * s as f64 / 4.0).collect();
        st.solve(&m, &mut u, &fs).unwrap();
    }
    let mm = m.lumped_mass();
    let mut bufs = vec![m.buffers()];
    let mut ff = vec![0.0; n];
    let mut vals = vec![0.0; m.nnz()];
    let e0 = m.assemble(&u, &mut ff, None, &mut bufs).unwrap();
    let w0 = e0.strain + e0.hourglass;
    // released at rest: a_0 = −M⁻¹ f_int
    let mut v = vec![0.0; n];
    let mut a: Vec<f64> = ff.iter().zip(&mm).map(|(f, m)| -f / m).collect();
    let mut llt = SolidLlt::new(n, &m.col_ptr, &m.row_idx).unwrap();
    let (h, beta, gamma) = (1e-3, 0.25, 0.5);
    let c0 = 1.0 / (beta * h * h);
    let mut rr = vec![0.0; n];
    let (mut iters, steps) = (0usize, 200usize);
    let mut worst: f64 = 0.0;
    let mut wmin = w0;
    let t0 = Instant::now();
    let (un, vn) = (u.clone(), v.clone());
    let (mut un, mut vn, mut an) = (un, vn, a.clone());
    for _ in 0..steps {
        // predictor: u = u_n (a from Newmark)
        u.copy_from_slice(&un);
        let mut conv = false;
        for it in 0..20 {
            for i in 0..n {
                a[i] = c0 * (u[i] - un[i] - h * vn[i]) - (0.5 / beta - 1.0) * an[i];
            }
            m.assemble(&u, &mut ff, Some(&mut vals), &mut bufs).unwrap();
            let mut rn = 0.0;
            let mut fs = 0.0;
            for i in 0..n {
                rr[i] = -mm[i] * a[i] - ff[i];
                rn += rr[i] * rr[i];
                fs += ff[i] * ff[i];
                vals[m.diag_slot(i)] += c0 * mm[i];
            }
            llt.factorize(&vals).unwrap();
            llt.solve_in_place(&mut rr);
            let dmax = rr.iter().fold(0.0f64, |x, y| x.max(y.abs()));
            for i in 0..n {
                u[i] += rr[i];
            }
            iters += 1;
            if dmax < 1e-9 || rn.sqrt() < 1e-8 * fs.sqrt() {
                conv = it < 19;
                break;
            }
        }
        assert!(conv, "Newton did not converge");
        for i in 0..n {
            a[i] = c0 * (u[i] - un[i] - h * vn[i]) - (0.5 / beta - 1.0) * an[i];
            v[i] = vn[i] + h * ((1.0 - gamma) * an[i] + gamma * a[i]);
        }
        let e = m.assemble(&u, &mut ff, None, &mut bufs).unwrap();
        let kin: f64 = 0.5 * v.iter().zip(&mm).map(|(v, m)| m * v * v).sum::<f64>();
        let tot = kin + e.strain + e.hourglass;
        worst = worst.max((tot / w0 - 1.0).abs());
        wmin = wmin.min(e.strain + e.hourglass);
        un.copy_from_slice(&u);
        vn.copy_from_slice(&v);
        an.copy_from_slice(&a);
    }
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "free vibration, {steps} steps of {h} s: initial strain energy {w0:.4} J (min during the swing {wmin:.4} J), \
         max |E/E0 − 1| = {worst:.2e}, {:.2} Newton iterations/step, {:.1} ms/step, {:.1} ms/iteration",
        iters as f64 / steps as f64,
        wall * 1e3 / steps as f64,
        wall * 1e3 / iters as f64
    );
    assert!(worst < 0.005, "energy drift {worst:e}");
    assert!(wmin < 0.2 * w0, "the pole did not swing through");
}
