//! The continuum pole in the engine's `Dynamics`: the first two pinned–free bending frequencies of a free
//! vibration, measured from the time history (Hann-windowed DFT peak, refined by golden-section search),
//! against the 40-element beam in the same `Dynamics` with the same step and the same initial velocity
//! field. Euler–Bernoulli (tan βL = tanh βL, βL = 3.9266, 7.0686) gives 8.68 and 28.1 Hz for the Table 2
//! pole; the integrator's period elongation (ρ∞ = 1, (ωh)²/12 ≈ 0.26 % at 28 Hz and h = 1 ms) is the same
//! for both models.
//!
//! `cargo test --release --test solid_dynamics_modes -- --nocapture`

mod common;
use common::*;
use polevault::engine::{Dof, Dynamics, GenAlpha, Model, NewtonSettings};
use std::f64::consts::PI;

const L: f64 = 4.2;
const H: f64 = 1e-3;
const T_END: f64 = 1.0;
/// Transverse speed amplitude (m/s): deflections ~1 mm, the linear range.
const V_AMP: f64 = 0.05;

/// The initial transverse velocity profile: ξ² − ¾ξ (ξ = s/L) has no angular momentum about the pin for a
/// uniform pole, so the pole vibrates about its reference line instead of also turning; and its slope.
fn profile(xi: f64) -> (f64, f64) {
    (V_AMP * (xi * xi - 0.75 * xi), V_AMP * (2.0 * xi - 0.75) / L)
}

fn settings() -> NewtonSettings {
    NewtonSettings {
        tol: 1e-10,
        max_iter: 30,
        max_cuts: 4,
        length_scale: L,
    }
}

/// The bending signal: tip rotation minus the chord angle (zero for any rigid rotation about the pin).
fn signal(q: &[f64], base: [usize; 3], tip: [usize; 3]) -> f64 {
    let chord = (q[tip[1]] - q[base[1]]).atan2(q[tip[0]] - q[base[0]]);
    q[tip[2]] - chord
}

/// |DFT| of the Hann-windowed signal at frequency f.
fn spectrum(x: &[f64], h: f64, f: f64) -> f64 {
    let n = x.len();
    let (mut re, mut im) = (0.0, 0.0);
    for (k, &v) in x.iter().enumerate() {
        let w = 0.5 - 0.5 * (2.0 * PI * k as f64 / (n - 1) as f64).cos();
        let ph = 2.0 * PI * f * k as f64 * h;
        re += w * v * ph.cos();
        im -= w * v * ph.sin();
    }
    re.hypot(im)
}

/// The spectral peak in [lo, hi] Hz: coarse scan, then golden-section search.
fn peak(x: &[f64], h: f64, lo: f64, hi: f64) -> f64 {
    let df = 0.05;
    let mut best = (lo, 0.0);
    let mut f = lo;
    while f <= hi {
        let a = spectrum(x, h, f);
        if a > best.1 {
            best = (f, a);
        }
        f += df;
    }
    let (mut a, mut b) = (best.0 - df, best.0 + df);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if spectrum(x, h, c) > spectrum(x, h, d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// Runs the free vibration; returns the bending signal per step and the largest relative energy drift.
fn vibrate(m: &mut Model, mut d: Dynamics, base: [usize; 3], tip: [usize; 3]) -> (Vec<f64>, f64) {
    let e0 = d.energies().mechanical();
    let mut x = vec![];
    let mut drift = 0.0f64;
    let steps = (T_END / H).round() as usize;
    for _ in 0..steps {
        d.advance(m, H, &mut |_, _, _| {}).unwrap();
        x.push(signal(&d.state().q, base, tip));
        drift = drift.max((d.energies().mechanical() - e0).abs() / e0);
    }
    (x, drift)
}

fn xyt(m: &Model, n: usize) -> [usize; 3] {
    [Dof::X, Dof::Y, Dof::Theta].map(|k| m.dof_of(n, k))
}

#[test]
fn pinned_free_frequencies_match_the_beam() {
    let sec = table2_section(37.5e9);
    // The beam: 40 elements along +x, pinned at the base.
    let n_el = 40;
    let (mut mb, nodes) = beam(L, n_el, &sec);
    mb.pin(nodes[0]);
    let mut v0 = vec![0.0; mb.n_dof()];
    for (i, &nd) in nodes.iter().enumerate() {
        let (v, w) = profile(i as f64 / n_el as f64);
        v0[mb.dof_of(nd, Dof::Y)] = v;
        v0[mb.dof_of(nd, Dof::Theta)] = w;
    }
    let db = Dynamics::config(GenAlpha::new(1.0), settings())
        .start(&mb, 0.0, mb.reference_q(), v0)
        .unwrap();
    let (bb, bt) = (xyt(&mb, nodes[0]), xyt(&mb, nodes[n_el]));
    let t0 = std::time::Instant::now();
    let (xb, drift_b) = vibrate(&mut mb, db, bb, bt);
    let t_beam = t0.elapsed().as_secs_f64();

    // The continuum pole along +x, pinned at its base node.
    let (mut mc, pn, pole) = pinned_continuum_pole(&sec, L);
    let mut v0 = vec![0.0; mc.n_dof()];
    let sol = pole.solid();
    for a in 0..sol.mesh.nodes.len() {
        let x = sol.mesh.nodes[a];
        if let Some(j) = sol.node_dof(a, 1) {
            v0[pole.global_dofs()[j]] = profile(x[0] / L).0;
        }
    }
    v0[mc.dof_of(pn.base, Dof::Theta)] = profile(0.0).1;
    v0[mc.dof_of(pn.tip, Dof::Y)] = profile(1.0).0;
    v0[mc.dof_of(pn.tip, Dof::Theta)] = profile(1.0).1;
    let dc = Dynamics::config(GenAlpha::new(1.0), settings())
        .start(&mc, 0.0, mc.reference_q(), v0)
        .unwrap();
    let (cb, ct) = (xyt(&mc, pn.base), xyt(&mc, pn.tip));
    let t0 = std::time::Instant::now();
    let (xc, drift_c) = vibrate(&mut mc, dc, cb, ct);
    let t_cont = t0.elapsed().as_secs_f64();

    let fb = [peak(&xb, H, 4.0, 15.0), peak(&xb, H, 18.0, 40.0)];
    let fc = [peak(&xc, H, 4.0, 15.0), peak(&xc, H, 18.0, 40.0)];
    let eb = |bl: f64| bl * bl * (sec.ei() / (sec.rho_a() * L.powi(4))).sqrt() / (2.0 * PI);
    println!(
        "Euler-Bernoulli: {:.4} {:.4} Hz; beam ({n_el} el.): {:.4} {:.4} Hz ({t_beam:.2} s, drift {drift_b:.1e}); \
         continuum ({} unknowns): {:.4} {:.4} Hz ({t_cont:.1} s, drift {drift_c:.1e})",
        eb(3.926_602_312),
        eb(7.068_582_746),
        fb[0],
        fb[1],
        mc.n_dof(),
        fc[0],
        fc[1]
    );
    for k in 0..2 {
        let rel = fc[k] / fb[k] - 1.0;
        println!("mode {}: continuum/beam − 1 = {:+.3} %", k + 1, 100.0 * rel);
        assert!(rel.abs() < 0.01, "mode {}: {rel}", k + 1);
    }
    assert!(drift_c < 1e-4, "continuum energy drift {drift_c}");
}
