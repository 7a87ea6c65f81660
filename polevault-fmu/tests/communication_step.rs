//! The vault does not depend on how a master steps the FMU: fmi2DoStep at communication steps of 1, 2, 3, 4, 5
//! and 10 ms gives h_max, the release and the final mass position bit for bit, and 1.5 ms (off the solver's
//! grid) within 1e-9 m — for both `pole.initialVelocity` options, and for the continuum pole on a short run of
//! a coarse mesh. The same figures as the Rust API's `Vault::advance` in one call.

use fmi2::{Status, CO_SIMULATION};
use polevault::vault::{ReferenceVault, Vault, VaultParams};
use polevault_fmu::{by_name, Instance, GUID};

const FIGURES: [&str; 5] = [
    "vault.hMax",
    "vault.releaseTime",
    "mass.x",
    "mass.y",
    "mass.vy",
];

/// The figures after fmi2DoStep every `comm` to `t_end` (the last step shortened to end there).
fn run(params: &[(&str, f64)], ints: &[(&str, i32)], comm: f64, t_end: f64) -> [f64; 5] {
    let mut i = Instance::instantiate(
        fmi2::Instantiate {
            name: Some("c"),
            fmu_type: CO_SIMULATION,
            guid: Some(GUID),
            resource_location: None,
            logging_on: false,
        },
        None,
    )
    .unwrap();
    for (n, x) in params {
        assert_eq!(
            i.set_real(Ok(&[by_name(n).unwrap().vr]), Ok(&[*x])),
            Status::Ok,
            "{n}"
        );
    }
    for (n, x) in ints {
        assert_eq!(
            i.set_integer(Ok(&[by_name(n).unwrap().vr]), Ok(&[*x])),
            Status::Ok,
            "{n}"
        );
    }
    assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, t_end), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let (mut t, mut k) = (0.0, 0u64);
    while t < t_end - 1e-12 {
        k += 1;
        let next = (k as f64 * comm).min(t_end);
        assert_eq!(i.do_step(t, next - t, true), Status::Ok, "step at {t}");
        t = next;
    }
    let vrs: Vec<u32> = FIGURES.iter().map(|n| by_name(n).unwrap().vr).collect();
    let mut out = [0.0; 5];
    assert_eq!(i.get_real(Ok(&vrs), Ok(&mut out)), Status::Ok);
    out
}

fn check(params: &[(&str, f64)], ints: &[(&str, i32)], t_end: f64, what: &str) -> [f64; 5] {
    let base = run(params, ints, 0.01, t_end);
    for comm in [0.001, 0.002, 0.003, 0.004, 0.005] {
        assert_eq!(
            run(params, ints, comm, t_end),
            base,
            "{what}: communication step {comm}"
        );
    }
    let off = run(params, ints, 0.0015, t_end);
    for (a, b) in off.iter().zip(base) {
        assert!((a - b).abs() <= 1e-9, "{what} at 1.5 ms: {a} vs {b}");
    }
    base
}

#[test]
fn the_beam_vault_is_the_same_at_every_communication_step() {
    let t_end = 1.8;
    let pre = check(&[], &[], t_end, "pre-simulated start");
    // ... and the Rust API's in one call.
    let mut v = Vault::new(VaultParams::default(), ReferenceVault::builtin()).unwrap();
    v.advance(t_end, &mut |_, _| {}).unwrap();
    let o = v.outputs();
    assert_eq!(
        pre,
        [o.h_max, o.release_time, o.mass_x, o.mass_y, o.mass_vy]
    );
    assert_eq!(pre[0], 7.65843888265318640);
    let rest = check(&[], &[("pole.initialVelocity", 2)], t_end, "start at rest");
    assert_ne!(rest[0], pre[0]);
}

#[test]
fn the_continuum_pole_is_the_same_at_every_communication_step() {
    let ints = [
        ("pole.model", 2),
        ("pole.nCirc", 8),
        ("pole.nWall", 1),
        ("pole.nAxial", 12),
    ];
    let f = check(&[], &ints, 0.03, "continuum, 8 x 1 x 12");
    assert!(f[3] > 0.0 && f[3].is_finite(), "{f:?}");
}
