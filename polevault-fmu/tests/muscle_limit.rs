//! The limit on the force and power the vaulter's muscles give through the connector
//! (`vaulter.maxForce`, `vaulter.maxPower`): the prescribed relative motion slows down at the limit instead of
//! being forced through, lags the reference and catches up. Numbers measured on the reference vault (Table 2
//! pole, 10 ms communication steps as the FMU's default experiment).

use fmi2::{StateSlot, Status, CO_SIMULATION};
use polevault::vault::{Outputs, ReferenceVault, Vault, VaultError, VaultParams};
use polevault_fmu::{by_name, Instance, GUID};

/// The reference vault's h_max (`cargo run --release --example vault -- --json`: 7.65843888265318640e0).
const REFERENCE_H_MAX: f64 = 7.658438882653186;
/// ½ m v0² at take-off (80 kg, 8 m/s).
const TAKEOFF_KE: f64 = 0.5 * 80.0 * 64.0;

/// Runs a vault to its apex in 10 ms steps; the outputs there and the worst energy residual on the way.
fn run(p: VaultParams) -> (Outputs, f64) {
    let (o, worst, _) = run_booked(p);
    (o, worst)
}

/// [`run`], and the largest connector power over a 10 ms step as the energy balance books it (the rise of
/// `energy.connectorWork`): an independent measure of the muscles' power.
fn run_booked(p: VaultParams) -> (Outputs, f64, f64) {
    let mut v = Vault::new(p, ReferenceVault::builtin()).unwrap();
    let (mut worst, mut booked) = (0.0f64, f64::NEG_INFINITY);
    let mut k = 0;
    while !v.finished() && k < 400 {
        k += 1;
        let w = v.outputs().w_connector;
        v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        worst = worst.max(v.outputs().e_residual.abs());
        booked = booked.max((v.outputs().w_connector - w) / 0.01);
    }
    (v.outputs().clone(), worst, booked)
}

fn with(max_force: f64, max_power: f64) -> VaultParams {
    VaultParams {
        vaulter_max_force: max_force,
        vaulter_max_power: max_power,
        ..VaultParams::default()
    }
}

#[test]
fn without_limits_the_reference_vault_is_unchanged_and_its_muscle_figures_are_measured() {
    let (o, worst) = run(VaultParams::default());
    println!(
        "unlimited: h_max {:.17} m, peak muscle force {:.1} N, peak muscle power {:.1} W, connector work {:.1} J, residual {worst:.2} J",
        o.h_max, o.vaulter_max_muscle_force, o.vaulter_max_muscle_power, o.w_connector
    );
    assert_eq!(o.h_max, REFERENCE_H_MAX);
    assert_eq!(o.vaulter_limit_time, 0.0);
    // The reference vault asks of the muscles far more than a vaulter has (a few kW at the peak): 62.7 kW in
    // the pull-turn just before the release, and 5.3 kN.
    assert!(
        (o.vaulter_max_muscle_power - 62_671.0).abs() < 50.0,
        "{}",
        o.vaulter_max_muscle_power
    );
    assert!(
        (o.vaulter_max_muscle_force - 5_273.0).abs() < 5.0,
        "{}",
        o.vaulter_max_muscle_force
    );
}

#[test]
fn limits_above_the_peaks_change_nothing_bit_for_bit() {
    let (a, _) = run(VaultParams::default());
    let (b, _) = run(with(6_000.0, 70_000.0));
    assert_eq!(a, b);
    assert_eq!(b.h_max, REFERENCE_H_MAX);
}

/// A limited vault: the peak stays at the limit (within 2 %, from below), the limit was active, the vault
/// still releases and the energy balance still closes within 0.5 % of the take-off energy.
fn check_limited(name: &str, o: &Outputs, worst: f64, peak: f64, limit: f64) {
    println!(
        "{name}: h_max {:.4} m (unlimited {REFERENCE_H_MAX:.4}), peak {peak:.1} of {limit} limit, limited for {:.3} s, connector work {:.0} J, released at {:.3} s, worst residual {worst:.2} J",
        o.h_max, o.vaulter_limit_time, o.w_connector, o.release_time
    );
    assert!(
        peak <= 1.02 * limit && peak >= 0.98 * limit,
        "{name}: peak {peak} for limit {limit}"
    );
    assert!(o.vaulter_limit_time > 0.0, "{name}");
    assert!(o.released, "{name}: the vault still releases");
    assert!(
        worst < 0.005 * TAKEOFF_KE,
        "{name}: energy balance open by {worst} J"
    );
}

#[test]
fn a_power_limit_holds_the_peak_power_and_lowers_the_vault() {
    // 10 kW binds for 0.19 s only and the apex of this failed trial moves 1.5 mm up (7.6599 m); from 5 kW on
    // less power is a lower vault.
    let mut last = f64::INFINITY;
    for limit in [10_000.0, 5_000.0, 3_000.0] {
        let (o, worst, booked) = run_booked(with(0.0, limit));
        println!(
            "maxPower {limit} W: booked connector power at most {booked:.1} W over a 10 ms step"
        );
        assert!(
            booked <= 1.01 * limit,
            "booked {booked} W for a limit of {limit} W"
        );
        check_limited(
            &format!("maxPower {limit} W"),
            &o,
            worst,
            o.vaulter_max_muscle_power,
            limit,
        );
        if limit <= 5_000.0 {
            assert!(
                o.h_max < last.min(REFERENCE_H_MAX - 0.5),
                "less power, lower vault: {} after {last}",
                o.h_max
            );
        }
        last = o.h_max;
    }
    // 5 kW: measured 6.860 m; the muscles do 1.9 kJ instead of 3.1 kJ.
    let (o, _) = run(with(0.0, 5_000.0));
    assert!((o.h_max - 6.860).abs() < 0.005, "{}", o.h_max);
    assert!((o.w_connector - 1909.0).abs() < 10.0, "{}", o.w_connector);
}

#[test]
fn a_force_limit_holds_the_peak_force() {
    for limit in [3_500.0, 2_500.0, 1_500.0] {
        let (o, worst) = run(with(limit, 0.0));
        check_limited(
            &format!("maxForce {limit} N"),
            &o,
            worst,
            o.vaulter_max_muscle_force,
            limit,
        );
        // Measured: 7.675 / 7.682 / 5.723 m. Down to 2 kN the lagging motion, caught up later, meets the
        // pole's recoil better and this failed trial (apex in front of the box) goes slightly higher with less
        // connector work; at 1.5 kN it is much lower.
        if limit == 1_500.0 {
            assert!(o.h_max < REFERENCE_H_MAX - 1.0, "{}", o.h_max);
        }
    }
}

#[test]
fn both_limits_together_hold_both() {
    let (o, worst) = run(with(2_500.0, 5_000.0));
    check_limited(
        "2.5 kN and 5 kW",
        &o,
        worst,
        o.vaulter_max_muscle_power,
        5_000.0,
    );
    assert!(
        o.vaulter_max_muscle_force <= 2_500.0 * 1.02,
        "{}",
        o.vaulter_max_muscle_force
    );
}

#[test]
fn bad_limits_are_refused_by_name() {
    for (name, p) in [
        ("vaulter.maxForce", with(-1.0, 0.0)),
        ("vaulter.maxPower", with(0.0, f64::NAN)),
        ("vaulter.maxPower", with(0.0, f64::INFINITY)),
    ] {
        match Vault::new(p, ReferenceVault::builtin()) {
            Err(VaultError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {:?}", other.map(|_| ())),
        }
    }
}

#[test]
fn a_serialized_limited_vault_continues_bit_identically() {
    let p = with(3_000.0, 4_000.0);
    let mut a = Vault::new(p, ReferenceVault::builtin()).unwrap();
    // 0.45 s: inside the limited stretch, with the motion lagging the reference.
    a.advance(0.45, &mut |_, _| {}).unwrap();
    assert!(a.outputs().vaulter_limit_time > 0.0);
    let mut buf = vec![];
    a.serialize(&mut buf);
    let mut b = Vault::deserialize(&buf, ReferenceVault::builtin()).unwrap();
    assert_eq!(a.outputs(), b.outputs());
    let mut k = 45;
    while !a.finished() && k < 400 {
        k += 1;
        let te = k as f64 * 0.01;
        a.advance(te, &mut |_, _| {}).unwrap();
        b.advance(te, &mut |_, _| {}).unwrap();
        assert_eq!(
            a.outputs(),
            b.outputs(),
            "deserialized state diverged at {te}"
        );
    }
    assert!(b.finished());
}

fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn fmu(params: &[(&str, f64)]) -> Instance {
    let mut i = Instance::instantiate(
        fmi2::Instantiate {
            name: Some("limit"),
            fmu_type: CO_SIMULATION,
            guid: Some(GUID),
            resource_location: None,
            logging_on: false,
        },
        None,
    )
    .unwrap();
    for (n, x) in params {
        assert_eq!(i.set_real(Ok(&[vr(n)]), Ok(&[*x])), Status::Ok);
    }
    assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 2.5), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}

const WATCHED: [&str; 5] = [
    "vault.hMax",
    "vaulter.limitTime",
    "vaulter.maxMuscleForce",
    "vaulter.maxMusclePower",
    "energy.connectorWork",
];

fn watched(i: &mut Instance) -> Vec<u64> {
    let vrs: Vec<u32> = WATCHED.iter().map(|n| vr(n)).collect();
    let mut v = vec![0.0; vrs.len()];
    assert_eq!(i.get_real(Ok(&vrs), Ok(&mut v)), Status::Ok);
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn the_fmu_state_keeps_the_limiter_state() {
    let params = [("vaulter.maxPower", 4_000.0), ("vaulter.maxForce", 3_000.0)];
    let mut a = fmu(&params);
    let steps = 150;
    for k in 0..45 {
        assert_eq!(a.do_step(k as f64 * 0.01, 0.01, true), Status::Ok);
    }
    let mut s = None;
    assert_eq!(a.get_fmu_state(Ok(StateSlot::New(&mut s))), Status::Ok);
    let s = s.expect("a state");
    let mut n = 0;
    assert_eq!(a.serialized_fmu_state_size(Ok(&s), Ok(&mut n)), Status::Ok);
    let mut buf = vec![0u8; n];
    assert_eq!(
        a.serialize_fmu_state(Ok(&s), n, Ok(Some(&mut buf))),
        Status::Ok
    );
    let at_save = watched(&mut a);
    assert!(
        f64::from_bits(at_save[1]) > 0.0,
        "the limit is active before the save"
    );
    for k in 45..steps {
        assert_eq!(a.do_step(k as f64 * 0.01, 0.01, true), Status::Ok);
    }
    let end = watched(&mut a);
    // Back to the saved state in the same instance, and into a fresh instance from the bytes.
    assert_eq!(a.set_fmu_state(Ok(&s)), Status::Ok);
    assert_eq!(watched(&mut a), at_save);
    let mut b = fmu(&params);
    let mut sb = None;
    assert_eq!(b.deserialize_fmu_state(Ok(&buf), Ok(&mut sb)), Status::Ok);
    let sb = sb.expect("a state");
    assert_eq!(b.set_fmu_state(Ok(&sb)), Status::Ok);
    assert_eq!(watched(&mut b), at_save);
    for i in [&mut a, &mut b] {
        for k in 45..steps {
            assert_eq!(i.do_step(k as f64 * 0.01, 0.01, true), Status::Ok);
        }
        assert_eq!(watched(i), end);
    }
    assert_eq!(a.free_fmu_state(Ok(())), Status::Ok);
    assert_eq!(b.free_fmu_state(Ok(())), Status::Ok);
}
