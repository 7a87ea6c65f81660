//! The continuum pole in the engine's `Statics` (the same `Model`/`System` as in dynamics): the paper's flex
//! test (section 2.2) — the pole pin-supported at both reference nodes (the tip free to slide along the
//! axis), 22.7 kg at mid-span spread over the mid cross-section, no self-weight — against the 40-element
//! beam's flex number (15.02 cm for the Table 2 pole). The target is 0.5 %.
//!
//! `cargo test --release --test solid_dynamics_flex -- --nocapture`

mod common;
use common::*;
use polevault::engine::{Constraint, Dof, Model, NewtonSettings};

const L: f64 = 4.2;
const LOAD: f64 = 22.7 * 9.81;

/// Equilibrium under the full load, in four load steps.
fn solve(m: &Model) -> Vec<f64> {
    solve_incremental(m, 1.0, 4, L).0
}

#[test]
fn flex_number_matches_the_beam() {
    let sec = table2_section(37.5e9);
    let n = 40;
    let (mut mb, nodes) = beam(L, n, &sec);
    mb.pin(nodes[0]);
    mb.add_constraint(Constraint::fix(mb.dof_of(nodes[n], Dof::Y), 0.0));
    mb.loads.push((mb.dof_of(nodes[n / 2], Dof::Y), -LOAD));
    let qb = solve(&mb);
    let flex_beam = -qb[mb.dof_of(nodes[n / 2], Dof::Y)] * 100.0;

    let (mut mc, pn, pole) = pinned_continuum_pole(&sec, L);
    mc.add_constraint(Constraint::fix(mc.dof_of(pn.tip, Dof::Y), 0.0));
    mc.loads.extend(pole.section_loads(L / 2.0, [0.0, -LOAD]));
    let t0 = std::time::Instant::now();
    let qc = solve(&mc);
    let secs = t0.elapsed().as_secs_f64();
    let mid = pole.centreline(&qc, 3)[1];
    let flex_cont = -mid[1] * 100.0;
    let rel = flex_cont / flex_beam - 1.0;
    println!(
        "flex number: beam {flex_beam:.4} cm, continuum {flex_cont:.4} cm ({:+.3} %, {} unknowns, {secs:.1} s); EI {:.1} vs {:.1} N m²",
        100.0 * rel,
        mc.n_dof(),
        pole.ei(),
        sec.ei()
    );
    // The largest fibre strain: at mid-span, M R / EI at the outer fibre; the element centres sit at the
    // mid-wall radius, so expect (R − t/2)/R of it.
    let (eps, at) = pole.max_axial_strain(&qc);
    let eps_beam = LOAD * L / 4.0 * sec.r_out / sec.ei();
    let expect = eps_beam * (sec.r_out - sec.wall / 2.0) / sec.r_out;
    println!("max axial strain {eps:.4e} at {at:.3} m (beam outer fibre {eps_beam:.4e}, mid-wall {expect:.4e})");
    assert!((eps.abs() / expect - 1.0).abs() < 0.05, "{eps}");
    assert!((at - L / 2.0).abs() < 0.1, "{at}");
    assert!((flex_beam - 15.02).abs() < 0.01, "{flex_beam}");
    assert!(rel.abs() < 5e-3, "{rel}");
    assert!((pole.ei() / sec.ei() - 1.0).abs() < 1e-12);
}

/// The pole placed at the vault's angle (150°, base off the origin) is the same pole: the flex test in its
/// rotated frame gives the same deflection, and a rigid rotation about the base set with `set_velocity` has
/// the kinetic energy ½ ω² I_base of the lumped masses.
#[test]
fn a_rotated_pole_is_the_same_pole() {
    let sec = table2_section(37.5e9);
    let (mesh, mat) = (paper_mesh(L), continuum_material(&sec));
    let flex = |angle: f64, base: [f64; 2]| {
        let (mut m, pn) = Model::continuum_pole(0.0, mesh, mat, base, angle).unwrap();
        m.pin(pn.base);
        // the tip slides along the axis: fix its displacement normal to the axis
        let (c, s) = (angle.cos(), angle.sin());
        let tip = m.nodes[pn.tip];
        let dx = m.dof_of(pn.tip, Dof::X);
        let dy = m.dof_of(pn.tip, Dof::Y);
        // a fixed dof is axis-aligned, so use a pole along x or y only for the roller
        assert!(s.abs() < 1e-12 || c.abs() < 1e-12);
        if s.abs() < 1e-12 {
            m.add_constraint(Constraint::fix(dy, tip[1]));
        } else {
            m.add_constraint(Constraint::fix(dx, tip[0]));
        }
        let pole = m.continuum_poles()[pn.pole].clone();
        // the load normal to the axis, to the pole's right
        m.loads
            .extend(pole.section_loads(L / 2.0, [LOAD * s, -LOAD * c]));
        let q = solve(&m);
        let mid = pole.centreline(&q, 3)[1];
        let ref_mid = [base[0] + c * L / 2.0, base[1] + s * L / 2.0];
        (mid[0] - ref_mid[0]) * s - (mid[1] - ref_mid[1]) * c
    };
    let a = flex(0.0, [0.0, 0.0]);
    let b = flex(std::f64::consts::FRAC_PI_2, [1.5, -0.7]);
    println!("flex along x: {a:.6} m, along y off the origin: {b:.6} m");
    assert!((a / b - 1.0).abs() < 1e-6, "{a} vs {b}");

    // Rigid rotation about the base at the vault's angle.
    let angle = 150f64.to_radians();
    let (m, pn) = Model::continuum_pole(0.0, mesh, mat, [0.0, 0.0], angle).unwrap();
    let pole = m.continuum_poles()[pn.pole].clone();
    let w = 2.0;
    let mut v = vec![0.0; m.n_dof()];
    pole.set_velocity(&mut v, |s| ([-w * s * angle.sin(), w * s * angle.cos()], w));
    let ke: f64 = pole
        .global_dofs()
        .iter()
        .zip(pole.lumped_mass())
        .map(|(&d, &mm)| 0.5 * mm * v[d] * v[d])
        .sum();
    // ½ ω² Σ m |x − x_base|² over the lumped masses (the tied faces' rotary inertia included)
    let i_base = sec.rho_a() * L.powi(3) / 3.0;
    println!(
        "rigid rotation: E_kin {ke:.4} J, ½ω²ρA L³/3 = {:.4} J",
        0.5 * w * w * i_base
    );
    assert!((ke / (0.5 * w * w * i_base) - 1.0).abs() < 5e-3, "{ke}");
}

/// An inverted hexahedron (det F ≤ 0) is a typed error of the assembly, which `Dynamics` answers by cutting
/// the step and, when no cut helps, reports as `SolverError::Element` with the state left at the call's
/// start.
#[test]
fn an_inverted_element_is_a_typed_error_that_cuts_the_step() {
    use polevault::engine::{
        Coefficients, Dynamics, ElementError, GenAlpha, Parts, SolverError, System,
    };
    let sec = table2_section(37.5e9);
    let (mut m, _, pole) = pinned_continuum_pole(&sec, L);
    // One mid-span node pushed 1 m along the axis: far through its elements.
    let a = pole.solid().mesh.section_nodes(30).start;
    let d = pole.global_dofs()[pole.solid().node_dof(a, 0).unwrap()];
    let mut q = m.reference_q();
    q[d] = 1.0;
    let mut sys = System::new(&m).unwrap();
    let lam = vec![0.0; m.n_lagrange()];
    let r = sys.assemble(&m, &q, &lam, &Coefficients::UNIT_STIFFNESS, Parts::Residual);
    assert_eq!(r.unwrap_err(), ElementError::Inverted);
    // The same node given 2 km/s: every predictor of every cut step inverts it.
    let mut v0 = vec![0.0; m.n_dof()];
    v0[d] = 2000.0;
    let settings = NewtonSettings {
        tol: 1e-8,
        max_iter: 10,
        max_cuts: 2,
        length_scale: L,
    };
    let mut dy = Dynamics::config(GenAlpha::new(0.8), settings)
        .start(&m, 0.0, m.reference_q(), v0)
        .unwrap();
    let q0 = dy.state().q.clone();
    let err = dy.advance(&mut m, 1e-3, &mut |_, _, _| {}).unwrap_err();
    println!("{err}");
    assert!(
        matches!(
            err,
            SolverError::Element {
                error: ElementError::Inverted,
                ..
            }
        ),
        "{err:?}"
    );
    assert_eq!(dy.state().q, q0);
    assert_eq!(dy.state().t, 0.0);
}
