//! Dynamic checks of the engine: energy conservation without numerical damping, energy decay with it,
//! observed convergence orders in time and mesh size of a large-deflection response, and the drift of a pinned
//! support.

mod common;
use common::*;
use polevault::engine::{rotated, Dof, Dynamics, GenAlpha, Model, NewtonSettings, SolverError};

const L: f64 = 4.2;

/// A clamped Table 2 pole swinging from an initial velocity in (roughly) its first mode, tip speed `v_tip`.
fn swinging_cantilever(n: usize, rho_inf: f64, v_tip: f64) -> (Model, Dynamics, usize) {
    let sec = table2_section(37.5e9);
    let (mut m, nodes) = beam(L, n, &sec);
    m.clamp(nodes[0]);
    let q0 = m.reference_q();
    let mut v0 = vec![0.0; m.n_dof()];
    for (i, &nd) in nodes.iter().enumerate() {
        let s = i as f64 / n as f64;
        // Static deflection shape of a tip load, normalised to 1 at the tip, and its slope.
        v0[m.dof_of(nd, Dof::Y)] = v_tip * s * s * (3.0 - s) / 2.0;
        v0[m.dof_of(nd, Dof::Theta)] = v_tip * (6.0 * s - 3.0 * s * s) / 2.0 / L;
    }
    let settings = NewtonSettings {
        tol: 1e-10,
        max_iter: 30,
        max_cuts: 4,
        length_scale: L,
    };
    let d = Dynamics::config(GenAlpha::new(rho_inf), settings)
        .start(&m, 0.0, q0, v0)
        .unwrap();
    (m, d, *nodes.last().unwrap())
}

fn run(m: &mut Model, d: &mut Dynamics, h: f64, t_end: f64, mut each: impl FnMut(&Dynamics)) {
    let steps = (t_end / h).round() as usize;
    for _ in 0..steps {
        d.advance(m, h, &mut |_, _, _| {}).unwrap();
        each(d);
    }
}

#[test]
fn free_vibration_conserves_energy_without_numerical_damping() {
    let (mut m, mut d, tip) = swinging_cantilever(20, 1.0, 12.0);
    let e0 = d.energies().mechanical();
    let mut drift = 0.0f64;
    let mut ymax = 0.0f64;
    let tip_y = m.dof_of(tip, Dof::Y);
    run(&mut m, &mut d, 1e-3, 5.0, |d| {
        drift = drift.max((d.energies().mechanical() - e0).abs() / e0);
        ymax = ymax.max(d.state().q[tip_y].abs());
    });
    println!("rho_inf = 1: E0 = {e0:.3} J, max |ΔE|/E0 over 5 s = {drift:.3e}, max tip deflection {ymax:.3} m");
    assert!(ymax > 0.8, "the test must be a large-deflection one");
    assert!(drift < 1e-3);
}

#[test]
fn numerical_damping_never_adds_energy() {
    let (mut m, mut d, _) = swinging_cantilever(20, 0.8, 12.0);
    let e0 = d.energies().mechanical();
    let mut emax = e0;
    run(&mut m, &mut d, 1e-3, 2.0, |d| {
        emax = emax.max(d.energies().mechanical())
    });
    let e_end = d.energies().mechanical();
    println!("rho_inf = 0.8: E0 = {e0:.4} J, max E = {emax:.4} J, E(2 s) = {e_end:.4} J");
    assert!(emax <= e0 * (1.0 + 1e-9));
    assert!(e_end < e0);
}

/// Quintic smoothstep: 0 → 1 over `tr` with zero velocity and acceleration at both ends.
fn smoothstep(t: f64, tr: f64) -> f64 {
    let s = (t / tr).min(1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// A large-deflection dynamic response: a clamped Table 2 pole, at rest, whose base is moved sideways by 1.5 m
/// in 0.3 s (smoothly); the tip position at t = 0.4 s (the tip swings through ~30°).
fn base_excited_tip(n: usize, h: f64) -> [f64; 2] {
    let sec = table2_section(37.5e9);
    let (mut m, nodes) = beam(L, n, &sec);
    let cl = m.clamp(nodes[0]);
    let (q0, v0) = (m.reference_q(), vec![0.0; m.n_dof()]);
    let settings = NewtonSettings {
        tol: 1e-12,
        max_iter: 30,
        max_cuts: 4,
        length_scale: L,
    };
    let mut d = Dynamics::config(GenAlpha::new(0.9), settings)
        .start(&m, 0.0, q0, v0)
        .unwrap();
    let steps = (0.4 / h).round() as usize;
    for _ in 0..steps {
        d.advance(&mut m, h, &mut |m, _, t| {
            m.set_fix_value(cl[1], 1.5 * smoothstep(t, 0.3))
        })
        .unwrap();
    }
    let tip = *nodes.last().unwrap();
    [Dof::X, Dof::Y].map(|c| d.state().q[m.dof_of(tip, c)])
}

fn order(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let e1 = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let e2 = ((b[0] - c[0]).powi(2) + (b[1] - c[1]).powi(2)).sqrt();
    (e1 / e2).log2()
}

/// Generalized-α is second order. The order is observed on a 2-element mesh: with finer meshes the unresolved
/// bending modes (excited by the jump of the jerk at t = 0.3 s) dominate the differences at these step sizes
/// (4 elements: orders 0.6, 1.2, 2.4 over the same steps), so the asymptotic range lies below 1e-4 s there.
#[test]
fn observed_order_in_time_is_two() {
    let r: Vec<[f64; 2]> = [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&h| base_excited_tip(2, h))
        .collect();
    let p: Vec<f64> = (0..3).map(|k| order(r[k], r[k + 1], r[k + 2])).collect();
    println!("time convergence (2 elements, h = 4 ms … 0.25 ms): observed orders {p:.3?}");
    assert!(
        p.iter().all(|p| (1.8..2.2).contains(p)),
        "observed orders {p:?}"
    );
}

/// The linear corotational element converges as 1/N² (h = 0.25 ms keeps the time error below the mesh error).
#[test]
fn observed_order_in_mesh_size_is_two() {
    let r: Vec<[f64; 2]> = [4, 8, 16, 32, 64]
        .iter()
        .map(|&n| base_excited_tip(n, 2.5e-4))
        .collect();
    let p: Vec<f64> = (0..3).map(|k| order(r[k], r[k + 1], r[k + 2])).collect();
    println!("mesh convergence (4 … 64 elements): observed orders {p:.3?}");
    assert!(
        p.iter().all(|p| (1.7..2.5).contains(p)),
        "observed orders {p:?}"
    );
}

/// A pinned pole carrying a point mass through the rotating-frame connector, swinging under gravity: the pin
/// holds to round-off, and the energy balance closes (the connector is scleronomic, so it does no work).
#[test]
fn pinned_support_does_not_drift_and_connector_does_no_work() {
    let sec = table2_section(37.5e9);
    let mut m = Model::new(9.81);
    let a = 30f64.to_radians();
    let nodes = m.add_beam([0.0, 0.0], [-L * a.cos(), L * a.sin()], 20, &sec);
    let tip = *nodes.last().unwrap();
    let pins = m.pin(nodes[0]);
    let psi0 = std::f64::consts::PI - a;
    let rel = [-1.0, 0.2];
    let tip_pos = m.nodes[tip];
    let pm = rotated(psi0, rel);
    let mass = m.add_mass(80.0, [tip_pos[0] + pm[0], tip_pos[1] + pm[1]]);
    let mass_dofs = m.mass_dofs(mass);
    m.add_connector(tip, mass, psi0, rel);
    let q0 = m.reference_q();
    let v0 = vec![0.0; m.n_dof()];
    let settings = NewtonSettings {
        tol: 1e-10,
        max_iter: 30,
        max_cuts: 4,
        length_scale: L,
    };
    let mut d = Dynamics::config(GenAlpha::new(1.0), settings)
        .start(&m, 0.0, q0, v0)
        .unwrap();
    let mut drift = 0.0f64;
    let mut res = 0.0f64;
    let mut drop = 0.0f64;
    let y0 = d.state().q[mass_dofs[1]];
    let base = m.node_dofs(nodes[0]);
    run(&mut m, &mut d, 1e-3, 1.0, |d| {
        let q = &d.state().q;
        drift = drift.max(q[base.start].abs()).max(q[base.start + 1].abs());
        res = res.max(d.energies().residual().abs());
        drop = drop.max(y0 - q[mass_dofs[1]]);
    });
    let lam = d.constraint_multipliers(&m, pins[1])[0];
    let work = d.energies().work_constraints;
    println!(
        "pin drift {drift:.3e} m, max |energy residual| {res:.3e} J, connector work {work:.3e} J, mass fell {drop:.3} m, box force y {lam:.1} N"
    );
    assert!(drop > 1.0, "the pole must swing down");
    assert!(drift < 1e-9);
    assert!(res < 1e-3 * 80.0 * 9.81 * drop);
    assert!(work.abs() < 1e-3 * 80.0 * 9.81 * drop);
}

/// A step that cannot converge (one Newton iteration allowed, no cuts) returns a typed error and leaves the
/// state, the energies and the model exactly as they were.
#[test]
fn failed_step_restores_everything() {
    let (mut m, mut d, _) = swinging_cantilever(10, 0.9, 12.0);
    d.advance(&mut m, 1e-3, &mut |_, _, _| {}).unwrap();
    let (state, energy, stats) = (d.state().clone(), *d.energies(), d.stats());
    let (constraints, strain) = (m.constraints.clone(), d.bending_strain());
    d.settings_mut().max_iter = 1;
    d.settings_mut().max_cuts = 2;
    let err = d
        .advance(&mut m, 5e-2, &mut |m, _, t| m.set_fix_value(0, t))
        .unwrap_err();
    assert!(matches!(err, SolverError::NotConverged { .. }), "{err}");
    assert!(err.to_string().contains("did not converge"));
    assert_eq!(d.state(), &state);
    assert_eq!(d.energies(), &energy);
    assert_eq!(d.stats(), stats);
    assert_eq!(d.bending_strain(), strain);
    assert_eq!(m.constraints, constraints);
    // And it carries on from there once allowed to iterate.
    d.settings_mut().max_iter = 25;
    d.advance(&mut m, 1e-3, &mut |_, _, _| {}).unwrap();
}
