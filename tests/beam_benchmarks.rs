//! Static benchmarks of the corotational beam against the exact solutions of the inextensible, shear-rigid
//! elastica — the limit a slender beam converges to (as 1/N² for this element) — and the paper's flex test.
//!
//! References:
//! - K. E. Bisshopp and D. C. Drucker (1945), "Large deflection of cantilever beams", Quarterly of Applied
//!   Mathematics 3(3), 272–275: the cantilever under a dead tip load in elliptic integrals.
//! - K. Mattiasson (1981), "Numerical results from large deflection beam and frame problems analysed by means
//!   of elliptic integrals", International Journal for Numerical Methods in Engineering 17(1), 145–153: the
//!   tabulated tip displacements u/L, v/L used below.
//! - S. P. Timoshenko and J. M. Gere (1961), "Theory of Elastic Stability", 2nd ed., McGraw-Hill, section 2.7
//!   (large deflections of buckled bars): the pinned–pinned elastica, P/P_cr = (2K(k)/π)² and
//!   Δ/L = 2(1 − E(k)/K(k)) with k = sin(a0/2), a0 the end slope.
//! - The end-moment roll-up has constant curvature M/EI: a circular arc, tip at (sin φ/φ, (1 − cos φ)/φ)·L with
//!   φ = ML/EI.
//! - M. Drücker, M. Schneider, S. Ghothra and S. Bargmann (2018), "Finite element simulation of pole vaulting",
//!   Sports Engineering 21, 85–93: the flex test (section 2.2) and the pole of Table 2.

#![allow(clippy::approx_constant)] // 0.6366198 = 2/π is the reference table value itself.

mod common;
use common::*;
use polevault::engine::{Constraint, Dof, NewtonSettings, Statics};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Cantilever under a dead tip load α = PL²/EI (Bisshopp & Drucker 1945; values of Mattiasson 1981).
#[test]
fn cantilever_dead_tip_load_mattiasson() {
    let sec = table2_section(37.5e9);
    let (l, n) = (4.2, 64);
    let ei = sec.ei();
    let expect = [
        (1.0, 0.0564332, 0.3017208),
        (2.0, 0.1606417, 0.4934575),
        (5.0, 0.3876284, 0.7137915),
        (10.0, 0.5549956, 0.8106090),
    ];
    for (alpha, u_l, v_l) in expect {
        let (mut m, nodes) = beam(l, n, &sec);
        m.clamp(nodes[0]);
        let tip = *nodes.last().unwrap();
        m.loads.push((m.dof_of(tip, Dof::Y), alpha * ei / (l * l)));
        let (q, _) = solve_incremental(&m, 1.0, 10 + 2 * alpha as usize, l);
        let u = (l - q[m.dof_of(tip, Dof::X)]) / l;
        let v = q[m.dof_of(tip, Dof::Y)] / l;
        println!("alpha {alpha}: u/L {u:.7} (exact {u_l}), v/L {v:.7} (exact {v_l})");
        assert!(
            rel(u, u_l) < 1e-3,
            "alpha {alpha}: u/L = {u}, expected {u_l}"
        );
        assert!(
            rel(v, v_l) < 1e-3,
            "alpha {alpha}: v/L = {v}, expected {v_l}"
        );
    }
}

/// Pinned–pinned column after buckling, by displacement control of the chord (the elastica of Timoshenko &
/// Gere 1961, section 2.7; end slopes a0 = 40°, 60°, 90°).
#[test]
fn pinned_column_post_buckling_elastica() {
    let sec = table2_section(37.5e9);
    let (l, n) = (4.2, 64);
    let p_cr = PI * PI * sec.ei() / (l * l);
    let (mut m, nodes) = beam(l, n, &sec);
    m.pin(nodes[0]);
    let tip = *nodes.last().unwrap();
    let cx = m.add_constraint(Constraint::fix(m.dof_of(tip, Dof::X), l));
    m.add_constraint(Constraint::fix(m.dof_of(tip, Dof::Y), 0.0));
    let settings = NewtonSettings {
        tol: 1e-10,
        max_iter: 40,
        max_cuts: 0,
        length_scale: l,
    };
    let mut st = Statics::new(&m, settings).unwrap();
    let mut q = m.reference_q();
    // Start on the buckled branch: a half sine of the elastica's amplitude at Δ/L = 0.01.
    let d0 = 0.01;
    let w0 = l * (2.0 / PI) * 2.0 * (d0 / 4.0f64).sqrt();
    for (i, &nd) in nodes.iter().enumerate() {
        let s = i as f64 / n as f64;
        q[m.dof_of(nd, Dof::X)] = s * l * (1.0 - d0);
        q[m.dof_of(nd, Dof::Y)] = w0 * (PI * s).sin();
        q[m.dof_of(nd, Dof::Theta)] = (w0 * PI / l * (PI * s).cos()).atan();
    }
    let mut lam = vec![0.0; m.n_lagrange()];
    let targets = [
        (0.118796, 1.063663),
        (0.258980, 1.151720),
        (0.543053, 1.393204),
    ];
    let mut d = d0;
    for (dl, p_ratio) in targets {
        while d < dl - 1e-12 {
            d = (d + 0.01).min(dl);
            m.set_fix_value(cx, l * (1.0 - d));
            st.solve(&m, &mut q, &mut lam, 0.0).unwrap();
        }
        let off = m.lagrange_offsets()[cx];
        // The multiplier is the force the support needs to hold the end: the compressive chord force P.
        let p = lam[off];
        println!("Δ/L {dl}: P/Pcr {:.6} (exact {p_ratio})", p / p_cr);
        assert!(
            rel(p / p_cr, p_ratio) < 2e-3,
            "Δ/L {dl}: P/Pcr {} expected {p_ratio}",
            p / p_cr
        );
    }
}

/// Cantilever rolled up by an end moment ML/EI = π/2 (a quarter circle): tip at x/L = y/L = 2/π.
#[test]
fn end_moment_roll_up_quarter_circle() {
    let sec = table2_section(37.5e9);
    let (l, n) = (4.2, 64);
    let (mut m, nodes) = beam(l, n, &sec);
    m.clamp(nodes[0]);
    let tip = *nodes.last().unwrap();
    m.loads
        .push((m.dof_of(tip, Dof::Theta), PI / 2.0 * sec.ei() / l));
    let (q, _) = solve_incremental(&m, 1.0, 8, l);
    let (x, y) = (q[m.dof_of(tip, Dof::X)] / l, q[m.dof_of(tip, Dof::Y)] / l);
    println!("roll-up: x/L {x:.7}, y/L {y:.7} (exact 0.6366198)");
    assert!(rel(x, 0.6366198) < 1e-3 && rel(y, 0.6366198) < 1e-3);
    assert!((q[m.dof_of(tip, Dof::Theta)] - PI / 2.0).abs() < 1e-6);
}

/// The paper's flex test (Drücker et al. 2018, section 2.2): Table 2 pole pin-supported at both ends (one end
/// free to slide), 22.7 kg at mid-span.
#[test]
fn paper_flex_test_gives_flex_number_15() {
    let sec = table2_section(37.5e9);
    let (l, n) = (4.2f64, 40);
    let f = 22.7 * 9.81;
    let linear = f * l.powi(3) / (48.0 * sec.ei()) * 100.0;
    assert!((linear - 15.09).abs() < 0.005, "linear theory {linear} cm");
    let (mut m, nodes) = beam(l, n, &sec);
    m.pin(nodes[0]);
    m.add_constraint(Constraint::fix(m.dof_of(nodes[n], Dof::Y), 0.0));
    m.loads.push((m.dof_of(nodes[n / 2], Dof::Y), -f));
    let (q, _) = solve_incremental(&m, 1.0, 4, l);
    let w = -q[m.dof_of(nodes[n / 2], Dof::Y)] * 100.0;
    println!("flex test: nonlinear deflection {w:.3} cm (linear {linear:.3} cm)");
    assert!((w - 15.0).abs() <= 0.5, "flex number {w}");
}

/// EI of the paper's stiffness sweep (section 3): E = 30 and 45 GPa give 1822.42 and 2733.63 N·m².
#[test]
fn bending_stiffness_of_the_sweep_ends() {
    assert!(
        (table2_section(30e9).ei() - 1822.42).abs() < 0.01,
        "{}",
        table2_section(30e9).ei()
    );
    assert!(
        (table2_section(45e9).ei() - 2733.63).abs() < 0.01,
        "{}",
        table2_section(45e9).ei()
    );
    let s = table2_section(37.5e9);
    assert!((s.area() - 3.1023e-4).abs() < 1e-8);
    assert!((s.inertia() - 6.0747e-8).abs() < 1e-12);
}
