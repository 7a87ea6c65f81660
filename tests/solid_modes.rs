//! First two pinned–free in-plane bending frequencies of the continuum pole (lumped mass, linearised about
//! the reference configuration) against Euler–Bernoulli beam theory, tan βL = tanh βL:
//! βL = 3.9266, 7.0686, ω = (βL)² √(EI/(ρA L⁴)) (rotary inertia and shear change these by < 1e-4 here).
//!
//! `cargo test --release --test solid_modes -- --nocapture`

// Numeric kernels index several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

mod common;
use common::*;
use polevault::engine::solid::{NeoHooke, RefFix, SolidLlt, SolidModel, TubeMesh, TubeMeshParams};

#[test]
fn pinned_free_bending_frequencies() {
    let s = table2_section(37.5e9);
    let p = TubeMeshParams::paper();
    let mat = NeoHooke::from_e_nu(s.e, s.nu, s.rho);
    let m = SolidModel::new(TubeMesh::new(p), mat, [RefFix::PIN, RefFix::FREE]).unwrap();
    let l = p.length;
    let beam: Vec<f64> = [3.926_602_312_047_919f64, 7.068_582_745_628_732]
        .iter()
        .map(|bl| {
            bl * bl * (s.ei() / (s.rho_a() * l.powi(4))).sqrt() / (2.0 * std::f64::consts::PI)
        })
        .collect();
    // K at the reference state, shifted: K + σM is positive definite despite the rigid rotation about the pin
    let mm = m.lumped_mass();
    let n = m.n_dof;
    let mut bufs = vec![m.buffers()];
    let mut vals = vec![0.0; m.nnz()];
    let mut ff = vec![0.0; n];
    m.assemble(&vec![0.0; n], &mut ff, Some(&mut vals), &mut bufs)
        .unwrap();
    let sigma = (2.0 * std::f64::consts::PI * 0.5 * beam[0]).powi(2);
    for j in 0..n {
        vals[m.diag_slot(j)] += sigma * mm[j];
    }
    let mut llt = SolidLlt::new(n, &m.col_ptr, &m.row_idx).unwrap();
    llt.factorize(&vals).unwrap();
    // inverse iteration with M-orthogonal deflation: rigid mode, then two bending modes
    let mdot = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .zip(&mm)
            .map(|((x, y), w)| x * y * w)
            .sum::<f64>()
    };
    let mut modes: Vec<Vec<f64>> = Vec::new();
    let mut freqs = Vec::new();
    for k in 0..3 {
        let mut x: Vec<f64> = (0..n)
            .map(|i| ((i * 7919 + k * 104_729) % 1000) as f64 / 1000.0 - 0.5)
            .collect();
        let mut lam = 0.0;
        for _ in 0..60 {
            for v in &modes {
                let c = mdot(&x, v);
                for (xi, vi) in x.iter_mut().zip(v) {
                    *xi -= c * vi;
                }
            }
            let nrm = mdot(&x, &x).sqrt();
            x.iter_mut().for_each(|v| *v /= nrm);
            let mut y: Vec<f64> = x.iter().zip(&mm).map(|(a, b)| a * b).collect();
            llt.solve_in_place(&mut y);
            lam = 1.0 / mdot(&x, &y) - sigma;
            x = y;
        }
        for v in &modes {
            let c = mdot(&x, v);
            for (xi, vi) in x.iter_mut().zip(v) {
                *xi -= c * vi;
            }
        }
        let nrm = mdot(&x, &x).sqrt();
        x.iter_mut().for_each(|v| *v /= nrm);
        modes.push(x);
        freqs.push(lam.max(0.0).sqrt() / (2.0 * std::f64::consts::PI));
    }
    println!("rigid rotation about the pin: {:.3e} Hz", freqs[0]);
    for i in 0..2 {
        println!(
            "bending mode {}: continuum {:.4} Hz, Euler–Bernoulli {:.4} Hz ({:+.3} %)",
            i + 1,
            freqs[i + 1],
            beam[i],
            100.0 * (freqs[i + 1] / beam[i] - 1.0)
        );
    }
    assert!(freqs[0] < 0.01 * beam[0]);
    for i in 0..2 {
        assert!((freqs[i + 1] / beam[i] - 1.0).abs() < 0.01);
    }
}

/// Mass of the mesh = ρ A L (the exact-section radii give the exact area), gravity = −g ρ A L.
#[test]
fn mass_and_gravity() {
    let s = table2_section(37.5e9);
    let p = TubeMeshParams::paper();
    let m = SolidModel::new(
        TubeMesh::new(p),
        NeoHooke::from_e_nu(s.e, s.nu, s.rho),
        [RefFix::FREE, RefFix::FREE],
    )
    .unwrap();
    let exact = s.rho_a() * p.length;
    let fy: f64 = m.gravity_force(9.81).iter().sum();
    println!(
        "mass {:.6} kg vs ρAL {:.6} kg, gravity {:.5} N",
        m.mass(),
        exact,
        fy
    );
    assert!((m.mass() / exact - 1.0).abs() < 1e-12);
    assert!((fy / (-9.81 * exact) - 1.0).abs() < 1e-12);
}
