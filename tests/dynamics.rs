//! Dynamic checks of the engine: energy conservation without numerical damping, energy decay with it,
//! observed convergence orders in time and mesh size of a large-deflection response, and the drift of a pinned
//! support.

mod common;
use common::*;
use polevault::engine::{Constraint, Dynamics, GenAlpha, Model, NewtonSettings};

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
        v0[Model::node_dof(nd, 1)] = v_tip * s * s * (3.0 - s) / 2.0;
        v0[Model::node_dof(nd, 2)] = v_tip * (6.0 * s - 3.0 * s * s) / 2.0 / L;
    }
    let settings = NewtonSettings { tol: 1e-10, max_iter: 30, max_cuts: 4, length_scale: L };
    let d = Dynamics::new(&m, 0.0, q0, v0, GenAlpha::new(rho_inf), settings).unwrap();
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
    let e0 = d.energy.mechanical();
    let mut drift = 0.0f64;
    let mut ymax = 0.0f64;
    run(&mut m, &mut d, 1e-3, 5.0, |d| {
        drift = drift.max((d.energy.mechanical() - e0).abs() / e0);
        ymax = ymax.max(d.state.q[Model::node_dof(tip, 1)].abs());
    });
    println!("rho_inf = 1: E0 = {e0:.3} J, max |ΔE|/E0 over 5 s = {drift:.3e}, max tip deflection {ymax:.3} m");
    assert!(ymax > 0.8, "the test must be a large-deflection one");
    assert!(drift < 1e-3);
}

#[test]
fn numerical_damping_never_adds_energy() {
    let (mut m, mut d, _) = swinging_cantilever(20, 0.8, 12.0);
    let e0 = d.energy.mechanical();
    let mut emax = e0;
    run(&mut m, &mut d, 1e-3, 2.0, |d| emax = emax.max(d.energy.mechanical()));
    let e_end = d.energy.mechanical();
    println!("rho_inf = 0.8: E0 = {e0:.4} J, max E = {emax:.4} J, E(2 s) = {e_end:.4} J");
    assert!(emax <= e0 * (1.0 + 1e-9));
    assert!(e_end < e0);
}

fn tip_at(n: usize, h: f64, t_end: f64) -> [f64; 2] {
    let (mut m, mut d, tip) = swinging_cantilever(n, 0.9, 12.0);
    run(&mut m, &mut d, h, t_end, |_| {});
    [d.state.q[Model::node_dof(tip, 0)], d.state.q[Model::node_dof(tip, 1)]]
}

fn order(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let e1 = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let e2 = ((b[0] - c[0]).powi(2) + (b[1] - c[1]).powi(2)).sqrt();
    (e1 / e2).log2()
}

#[test]
fn observed_order_in_time_is_two() {
    let t = 0.3;
    let r: Vec<[f64; 2]> = [4e-3, 2e-3, 1e-3, 5e-4].iter().map(|&h| tip_at(10, h, t)).collect();
    let p1 = order(r[0], r[1], r[2]);
    let p2 = order(r[1], r[2], r[3]);
    println!("time convergence (tip at t = {t} s, h = 4, 2, 1, 0.5 ms): observed orders {p1:.3}, {p2:.3}");
    assert!((1.8..2.3).contains(&p2), "observed order {p2}");
}

#[test]
fn observed_order_in_mesh_size_is_two() {
    let (t, h) = (0.3, 2.5e-4);
    let r: Vec<[f64; 2]> = [4, 8, 16, 32].iter().map(|&n| tip_at(n, h, t)).collect();
    let p1 = order(r[0], r[1], r[2]);
    let p2 = order(r[1], r[2], r[3]);
    println!("mesh convergence (tip at t = {t} s, 4, 8, 16, 32 elements): observed orders {p1:.3}, {p2:.3}");
    assert!((1.7..2.4).contains(&p2), "observed order {p2}");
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
    let pm = polevault::engine::constraint::rotated(psi0, rel);
    let mass = m.add_mass(80.0, [tip_pos[0] + pm[0], tip_pos[1] + pm[1]]);
    let node_dofs = [Model::node_dof(tip, 0), Model::node_dof(tip, 1), Model::node_dof(tip, 2)];
    let mass_dofs = [m.mass_dof(mass, 0), m.mass_dof(mass, 1)];
    m.add_constraint(Constraint::connector(node_dofs, mass_dofs, psi0, rel));
    let q0 = m.reference_q();
    let v0 = vec![0.0; m.n_dof()];
    let settings = NewtonSettings { tol: 1e-10, max_iter: 30, max_cuts: 4, length_scale: L };
    let mut d = Dynamics::new(&m, 0.0, q0, v0, GenAlpha::new(1.0), settings).unwrap();
    let mut drift = 0.0f64;
    let mut res = 0.0f64;
    let mut drop = 0.0f64;
    let y0 = d.state.q[mass_dofs[1]];
    run(&mut m, &mut d, 1e-3, 1.0, |d| {
        drift = drift.max(d.state.q[0].abs()).max(d.state.q[1].abs());
        res = res.max(d.energy.residual().abs());
        drop = drop.max(y0 - d.state.q[mass_dofs[1]]);
    });
    let lam = d.constraint_multipliers(&m, pins[1])[0];
    println!(
        "pin drift {drift:.3e} m, max |energy residual| {res:.3e} J, connector work {:.3e} J, mass fell {drop:.3} m, box force y {lam:.1} N",
        d.energy.work_constraints
    );
    assert!(drop > 1.0, "the pole must swing down");
    assert!(drift < 1e-9);
    assert!(res < 1e-3 * 80.0 * 9.81 * drop);
    assert!(d.energy.work_constraints.abs() < 1e-3 * 80.0 * 9.81 * drop);
}
