//! The continuum pole in the vault's configuration, in the engine's `Dynamics`: the Table 2 pole straight at
//! 30°, pinned at its base node, the 80 kg point mass held by the connector at the reference take-off posture
//! (COM at (−1.041, 0.310) m in the tip frame x2–y2) with the take-off velocity 8 m/s at 18° (projected onto
//! the connector, a plastic start as in the vault), gravity, ρ∞ = 0.8, h = 1 ms — and the connector driven
//! (its relative position moved on a smooth ramp, the vaulter's muscles doing work). Measured (default mesh
//! 24 × 1 × 60, 0.5 s): the energy balance (kinetic + strain + potential − initial − connector work) closes
//! within 0.42 % of the take-off energy (the beam: 0.43 %, the same generalized-α dissipation), the tip ends
//! 3 cm from the beam's, the strain energy peaks at 1.3 kJ.
//!
//! **Hourglass energy.** With one element through the wall it is 1.2–1.55 % of the strain energy in this run
//! (0.8 % in the small-deflection flex test): at large curvature the wall's own bending (ovalisation of the
//! section, the Brazier effect) is a strain gradient through the single element layer, which the one-point
//! element carries by its hourglass stiffness — physical energy booked as artificial. With two elements
//! through the wall it is 0.82–0.97 % (under the 1 % that ABAQUS users check; 0.25 s with the faster ramp
//! of that run, strain energy up to 1.47 kJ), at 2.6× the cost; both are tested. With ρ∞ = 1 and the connector held the balance of this strongly nonlinear run (an impulsive,
//! plastic start) closes to ~1e-3 for both models; free vibration conserves energy to 1.6e-5
//! (`solid_dynamics_modes.rs`).
//!
//! `cargo test --release --test solid_dynamics_vault -- --nocapture` runs each check on a coarse mesh
//! (12 × n_wall × 24) with the same kinds of bounds; the runs on the default mesh are heavy (≈ 30 s) and
//! `#[ignore]`d: `.ci/run` runs them (`-- --ignored`).

mod common;
use common::*;
use polevault::engine::solid::TubeMeshParams;
use polevault::engine::{
    rotated, ContinuumMaterial, Dof, Dynamics, GenAlpha, Model, NewtonSettings,
};

const L: f64 = 4.2;
const H: f64 = 1e-3;
const REL0: [f64; 2] = [-1.041, 0.310];
/// Travel of the driven connector's relative position over the run (m), on a smooth ramp that starts and
/// ends at rest: rel(t) = REL0 + DRIVE · (τ − sin(2πτ)/(2π)), τ = t/T.
const DRIVE: [f64; 2] = [0.15, -0.1];

struct Run {
    /// Largest |energy residual| / take-off energy.
    balance: f64,
    /// Hourglass / physical strain energy at the largest strain energy, and that strain energy.
    hourglass_share: f64,
    strain_max: f64,
    /// Connector work at the end.
    work: f64,
    /// Tip position at the end.
    tip: [f64; 2],
    steps: usize,
    iterations: usize,
    cuts: usize,
    seconds: f64,
}

/// A run of the rig: its length (s), the generalized-α ρ∞, whether the connector is driven.
#[derive(Clone, Copy)]
struct Swing {
    t_end: f64,
    rho_inf: f64,
    drive: bool,
}

/// The default mesh's n_circ and n_axial.
const DEFAULT_MESH: [usize; 2] = [24, 60];
/// The coarse mesh of the light checks.
const COARSE_MESH: [usize; 2] = [12, 24];

/// Builds the vault rig on `model` (pole already in it, tip node `tip`, base node `base`), runs `s`.
fn swing(mut m: Model, base: usize, tip: usize, s: Swing) -> Run {
    let Swing {
        t_end,
        rho_inf,
        drive,
    } = s;
    let phi = 30f64.to_radians();
    let psi0 = std::f64::consts::PI - phi;
    m.pin(base);
    let r = rotated(psi0, REL0);
    let tp = m.nodes[tip];
    let mass = m.add_mass(80.0, [tp[0] + r[0], tp[1] + r[1]]);
    let conn = m.add_connector(tip, mass, psi0, REL0);
    let mut v0 = vec![0.0; m.n_dof()];
    let md = m.mass_dofs(mass);
    let a = 18f64.to_radians();
    v0[md[0]] = 8.0 * a.cos();
    v0[md[1]] = 8.0 * a.sin();
    let settings = NewtonSettings {
        tol: 1e-8,
        max_iter: 25,
        max_cuts: 6,
        length_scale: L,
    };
    let mut d = Dynamics::config(GenAlpha::new(rho_inf), settings)
        .start(&m, 0.0, m.reference_q(), v0)
        .unwrap();
    d.project_velocities(&m, &vec![0.0; m.n_lagrange()])
        .unwrap();
    let e0 = d.energies().kinetic_masses + d.energies().kinetic_beams;
    let mut run = Run {
        balance: 0.0,
        hourglass_share: 0.0,
        strain_max: 0.0,
        work: 0.0,
        tip: [0.0; 2],
        steps: 0,
        iterations: 0,
        cuts: 0,
        seconds: 0.0,
    };
    let t0 = std::time::Instant::now();
    let steps = (t_end / H).round() as usize;
    for _ in 0..steps {
        let st = d
            .advance(&mut m, H, &mut |m, _, t| {
                if drive {
                    let tau = t / t_end;
                    let w = tau
                        - (2.0 * std::f64::consts::PI * tau).sin() / (2.0 * std::f64::consts::PI);
                    m.set_connector_target(conn, [REL0[0] + DRIVE[0] * w, REL0[1] + DRIVE[1] * w]);
                }
            })
            .unwrap();
        run.steps += st.steps;
        run.iterations += st.iterations;
        run.cuts += st.cuts;
        let e = d.energies();
        run.balance = run.balance.max(e.residual().abs() / e0);
        let physical = e.strain - d.artificial_energy();
        if run.steps.is_multiple_of(100) && d.artificial_energy() > 0.0 {
            println!(
                "  t = {:.2} s: strain {physical:.1} J, hourglass {:.3} % of it",
                d.state().t,
                100.0 * d.artificial_energy() / physical
            );
        }
        if physical > run.strain_max {
            run.strain_max = physical;
            run.hourglass_share = d.artificial_energy() / physical;
        }
    }
    run.seconds = t0.elapsed().as_secs_f64();
    run.work = d.energies().work_constraints;
    let q = &d.state().q;
    run.tip = [q[m.dof_of(tip, Dof::X)], q[m.dof_of(tip, Dof::Y)]];
    run
}

/// The continuum run on `[n_circ, n_axial]` with `n_wall`; the mesh's n_circ, n_axial, n_wall from the
/// environment (N_CIRC, N_AXIAL, N_WALL) for convergence studies.
fn continuum(s: Swing, mesh: [usize; 2], n_wall: usize) -> Run {
    let env = |k: &str, d: usize| std::env::var(k).map_or(d, |v| v.parse().unwrap());
    let (n_circ, n_axial, n_wall) = (
        env("N_CIRC", mesh[0]),
        env("N_AXIAL", mesh[1]),
        env("N_WALL", n_wall),
    );
    let sec = table2_section(37.5e9);
    let mesh = TubeMeshParams {
        length: L,
        n_circ,
        n_axial,
        n_wall,
        ..TubeMeshParams::paper()
    };
    let mat = ContinuumMaterial {
        e: sec.e,
        nu: sec.nu,
        rho: sec.rho,
    };
    let phi = 30f64.to_radians();
    let (m, pn) =
        Model::continuum_pole(9.81, mesh, mat, [0.0, 0.0], std::f64::consts::PI - phi).unwrap();
    swing(m, pn.base, pn.tip, s)
}

fn beam40(s: Swing) -> Run {
    let sec = table2_section(37.5e9);
    let phi = 30f64.to_radians();
    let mut m = Model::new(9.81);
    let nodes = m.add_beam([0.0, 0.0], [-L * phi.cos(), L * phi.sin()], 40, &sec);
    swing(m, nodes[0], nodes[40], s)
}

fn report(name: &str, r: &Run) {
    println!(
        "{name}: balance {:.2e} of E0, hourglass {:.3} % of strain (max strain {:.1} J), connector work {:.1} J, \
         tip ({:.4}, {:.4}) m, {} steps, {:.2} iter/step, {} cuts, {:.1} s",
        r.balance,
        100.0 * r.hourglass_share,
        r.strain_max,
        r.work,
        r.tip[0],
        r.tip[1],
        r.steps,
        r.iterations as f64 / r.steps as f64,
        r.cuts,
        r.seconds
    );
}

/// The driven swing of 0.5 s (ρ∞ = 0.8), continuum on `mesh` with one element through the wall, and the beam.
fn driven(mesh: [usize; 2]) -> (Run, Run) {
    let s = Swing {
        t_end: 0.5,
        rho_inf: 0.8,
        drive: true,
    };
    let c = continuum(s, mesh, 1);
    report("continuum", &c);
    let b = beam40(s);
    report("beam (40)", &b);
    (c, b)
}

/// The held swing of 0.2 s without numerical damping (ρ∞ = 1), continuum on `mesh`, and the beam.
fn held(mesh: [usize; 2]) -> (Run, Run) {
    let s = Swing {
        t_end: 0.2,
        rho_inf: 1.0,
        drive: false,
    };
    let c = continuum(s, mesh, 1);
    report("continuum, rho_inf = 1, held", &c);
    let b = beam40(s);
    report("beam (40), rho_inf = 1, held", &b);
    (c, b)
}

/// The driven swing to the strain energy's peak (≈ 0.25 s) with two elements through the wall.
fn two_wall(mesh: [usize; 2]) -> Run {
    let s = Swing {
        t_end: 0.25,
        rho_inf: 0.8,
        drive: true,
    };
    let c = continuum(s, mesh, 2);
    report("continuum, n_wall = 2", &c);
    c
}

#[test]
fn connector_driven_swing_closes_the_energy_balance_on_a_coarse_mesh() {
    let (c, b) = driven(COARSE_MESH);
    assert!(
        c.strain_max > 100.0,
        "the pole must bend: {} J",
        c.strain_max
    );
    assert!(c.balance < 5e-3, "energy balance {}", c.balance);
    assert!(
        c.hourglass_share < 0.05,
        "hourglass share {}",
        c.hourglass_share
    );
    let dtip = (c.tip[0] - b.tip[0]).hypot(c.tip[1] - b.tip[1]);
    println!("tip distance continuum (coarse)–beam after 0.5 s: {dtip:.4} m");
    assert!(dtip < 0.15, "{dtip}");
}

#[test]
fn held_connector_without_damping_conserves_energy_on_a_coarse_mesh() {
    let (c, b) = held(COARSE_MESH);
    assert!(
        c.work.abs() < 1e-3 * 2500.0,
        "a held connector does no work: {}",
        c.work
    );
    assert!(c.balance < 1.5e-3, "energy balance {}", c.balance);
    assert!(
        c.balance < 3.0 * b.balance,
        "{} vs the beam's {}",
        c.balance,
        b.balance
    );
}

#[test]
fn hourglass_energy_with_two_elements_through_the_wall_on_a_coarse_mesh() {
    let c = two_wall(COARSE_MESH);
    assert!(
        c.strain_max > 500.0,
        "the pole must bend: {} J",
        c.strain_max
    );
    // 12 around: the coarse section's hourglass share is ≈ 3.4 % whatever the wall (1 % needs 24 around).
    assert!(
        c.hourglass_share < 0.045,
        "hourglass share {}",
        c.hourglass_share
    );
    assert!(c.balance < 5e-3, "energy balance {}", c.balance);
}

#[test]
#[ignore = "heavy: runs in .ci/run"]
fn connector_driven_swing_closes_the_energy_balance() {
    let t_end = 0.5;
    let (c, b) = driven(DEFAULT_MESH);
    assert!(
        c.strain_max > 100.0,
        "the pole must bend: {} J",
        c.strain_max
    );
    assert!(c.balance < 5e-3, "energy balance {}", c.balance);
    // One element through the wall: the wall's bending is booked as hourglass energy (module docs).
    assert!(
        c.hourglass_share < 0.016,
        "hourglass share {}",
        c.hourglass_share
    );
    let dtip = (c.tip[0] - b.tip[0]).hypot(c.tip[1] - b.tip[1]);
    println!("tip distance continuum–beam after {t_end} s: {dtip:.4} m");
    assert!(dtip < 0.05, "{dtip}");
}

#[test]
#[ignore = "heavy: runs in .ci/run"]
fn held_connector_without_damping_conserves_energy() {
    let (c, b) = held(DEFAULT_MESH);
    assert!(
        c.work.abs() < 1e-3 * 2500.0,
        "a held connector does no work: {}",
        c.work
    );
    assert!(c.balance < 1.5e-3, "energy balance {}", c.balance);
    assert!(
        c.balance < 2.0 * b.balance,
        "{} vs the beam's {}",
        c.balance,
        b.balance
    );
}

#[test]
#[ignore = "heavy: runs in .ci/run"]
fn hourglass_energy_under_one_percent_with_two_elements_through_the_wall() {
    // To the strain energy's peak (≈ 0.25 s).
    let c = two_wall(DEFAULT_MESH);
    assert!(
        c.strain_max > 500.0,
        "the pole must bend: {} J",
        c.strain_max
    );
    assert!(
        c.hourglass_share < 0.01,
        "hourglass share {}",
        c.hourglass_share
    );
    assert!(c.balance < 5e-3, "energy balance {}", c.balance);
}
