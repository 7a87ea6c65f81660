//! THE time grid of a vault (see `Vault::advance`): the solver's steps do not depend on the times the vault
//! is advanced to. Every sequence of communication points on multiples of the solver step gives the same
//! vault bit for bit (h_max, the release, the final mass position), for both initial pole velocities and
//! both pole models; off-grid points (1.5 ms) and points closer than a solver step (0.5 ms) end in a partial
//! step that the next call drops, so they change nothing either. External inputs that do not change are
//! stepped on the same grid.
//!
//! `cargo test --release --test time_grid` (≈ 10 s: twenty-odd beam vaults, a few short continuum runs).

use polevault::vault::{
    MotionSource, Outputs, PoleModel, PoleVelocity, ReferenceVault, Vault, VaultParams,
};

/// The communication steps that are multiples of the default solver step (1 ms).
const ON_GRID: [f64; 6] = [0.001, 0.002, 0.003, 0.004, 0.005, 0.01];

/// Advances a fresh vault to `t_end` in calls every `comm` (the last one at `t_end`); the outputs at the end.
fn run(p: &VaultParams, comm: f64, t_end: f64) -> (Outputs, Vault) {
    let mut v = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
    let mut k = 0u64;
    while v.time() < t_end - 1e-12 {
        k += 1;
        v.advance((k as f64 * comm).min(t_end), &mut |_, _| {})
            .unwrap();
    }
    (v.outputs().clone(), v)
}

/// h_max, the release time and the final mass position.
fn figures(o: &Outputs) -> [f64; 5] {
    [o.h_max, o.release_time, o.mass_x, o.mass_y, o.mass_vy]
}

/// A whole vault past its apex (1.5 s), both initial pole velocities: bit for bit over the on-grid
/// communication steps, within 1e-9 m (here also bit for bit) at 1.5 ms.
#[test]
fn the_vault_does_not_depend_on_the_communication_step() {
    for vel in [PoleVelocity::Presimulated, PoleVelocity::AtRest] {
        let p = VaultParams {
            pole_initial_velocity: vel,
            ..VaultParams::default()
        };
        let t_end = 1.8;
        let (base, _) = run(&p, 0.01, t_end);
        assert!(
            base.released && (base.time - t_end).abs() < 1e-12,
            "{vel:?}"
        );
        for comm in ON_GRID {
            let (o, _) = run(&p, comm, t_end);
            assert_eq!(figures(&o), figures(&base), "{vel:?}, step {comm}");
        }
        let (o, _) = run(&p, 0.0015, t_end);
        for (a, b) in figures(&o).iter().zip(figures(&base)) {
            assert!((a - b).abs() <= 1e-9, "{vel:?} at 1.5 ms: {a} vs {b}");
        }
    }
    // The default vault keeps its figures (the ones `cargo run --release --example vault -- --json` prints).
    let (o, _) = run(&VaultParams::default(), 0.003, 1.8);
    assert_eq!(o.h_max, 7.65843888265318640);
    assert_eq!(o.release_time, 0.713225001679635429);
}

/// The continuum pole on a short run with a coarse mesh: the same grid.
#[test]
fn the_continuum_pole_is_stepped_on_the_same_grid() {
    let p = VaultParams {
        pole_model: PoleModel::Continuum,
        pole_n_circ: 8,
        pole_n_wall: 1,
        pole_n_axial: 12,
        pole_initial_velocity: PoleVelocity::AtRest,
        ..VaultParams::default()
    };
    let t_end = 0.03;
    let (base, _) = run(&p, 0.01, t_end);
    for comm in [0.001, 0.003, 0.005] {
        let (o, _) = run(&p, comm, t_end);
        assert_eq!(figures(&o), figures(&base), "step {comm}");
        assert_eq!(o.shape_y, base.shape_y, "step {comm}");
    }
    let (o, _) = run(&p, 0.0015, t_end);
    for (a, b) in figures(&o).iter().zip(figures(&base)) {
        assert!((a - b).abs() <= 1e-9, "at 1.5 ms: {a} vs {b}");
    }
}

/// A communication step shorter than the solver step does not run the solver at that step: each point
/// between two grid steps shows a partial step from the last grid step (its time is the point's), and the
/// grid steps are those of a 1 ms drive, bit for bit. The state at such a point, serialized and read back,
/// continues the same way.
#[test]
fn a_step_shorter_than_the_solver_step_shows_a_partial_step_from_the_grid() {
    let p = VaultParams::default();
    let mut fine = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
    let mut coarse = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
    let mut partial_steps = 0;
    for k in 1..=400u32 {
        let t = k as f64 * 0.0005;
        let before = fine.outputs().clone();
        let steps = fine.solver_stats().steps;
        fine.advance(t, &mut |_, _| {}).unwrap();
        assert!((fine.time() - t).abs() < 1e-12);
        if k % 2 == 0 {
            coarse.advance(t, &mut |_, _| {}).unwrap();
            assert_eq!(fine.outputs(), coarse.outputs(), "at the grid point {t}");
        } else {
            // Half a solver step on: one step of half the length from the grid point, between the two.
            partial_steps += fine.solver_stats().steps - steps;
            let (a, b) = (before.mass_y, fine.outputs().mass_y);
            assert!(b != a && (b - a).abs() < 0.01, "{t}: {a} → {b}");
            if k == 201 {
                let mut bytes = vec![];
                fine.serialize(&mut bytes);
                let mut back = Vault::deserialize(&bytes, ReferenceVault::builtin()).unwrap();
                back.advance(t + 0.0005, &mut |_, _| {}).unwrap();
                let mut again = fine.clone();
                again.advance(t + 0.0005, &mut |_, _| {}).unwrap();
                assert_eq!(back.outputs(), again.outputs());
            }
        }
    }
    assert!(partial_steps >= 200, "{partial_steps}");
}

/// An external driver whose inputs do not change (never set) is stepped on the same grid.
#[test]
fn external_inputs_that_do_not_change_are_stepped_on_the_grid() {
    let p = VaultParams {
        vaulter_motion_source: MotionSource::External,
        ..VaultParams::default()
    };
    let t_end = 0.06;
    let (base, _) = run(&p, 0.01, t_end);
    for comm in [0.001, 0.002, 0.003, 0.004, 0.005] {
        let (o, _) = run(&p, comm, t_end);
        assert_eq!(figures(&o), figures(&base), "step {comm}");
    }
    let (o, _) = run(&p, 0.0015, t_end);
    for (a, b) in figures(&o).iter().zip(figures(&base)) {
        assert!((a - b).abs() <= 1e-9, "at 1.5 ms: {a} vs {b}");
    }
}
