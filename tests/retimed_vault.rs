//! The re-timed reference vault (`vaulter.reference` = retimed, `resources/retimed_vault.csv`)
//! against the paper's set: what it reaches of the timing of real vaults, and that the paper's
//! stiffness trend survives with it. The bands it does not reach (pole straight 1.0–1.1 s, release 1.2–1.4 s,
//! see the file's header) are asserted as what they are today, so that a change shows.

mod common;
use common::timing::timed_run as run;
use polevault::vault::{ReferenceSet, ReferenceVault, Vault, VaultParams};

fn retimed(e: f64) -> VaultParams {
    VaultParams {
        vaulter_reference: ReferenceSet::Retimed,
        pole_e: e,
        ..VaultParams::default()
    }
}

#[test]
fn the_default_is_the_paper_s_set() {
    let p = VaultParams::default();
    assert_eq!(p.vaulter_reference, ReferenceSet::Drucker2018);
    assert_eq!(ReferenceVault::for_params(&p), ReferenceVault::builtin());
    let rt = ReferenceVault::builtin_set(ReferenceSet::Retimed);
    assert_ne!(rt, ReferenceVault::builtin());
    // Same take-off posture: the same initial state, the same pre-simulation.
    assert_eq!(rt.takeoff_com(), ReferenceVault::builtin().takeoff_com());
    assert_eq!(rt.switch_gap(), 0.0);
    let mut q = VaultParams::default();
    q.set_by_name("vaulter.reference", "retimed").unwrap();
    assert_eq!(q.vaulter_reference, ReferenceSet::Retimed);
    q.set_by_name("vaulter.reference", "1").unwrap();
    assert_eq!(q.vaulter_reference, ReferenceSet::Drucker2018);
    q.set_by_name("vaulter.reference", "realTime").unwrap();
    assert_eq!(q.vaulter_reference, ReferenceSet::RealTime);
    assert!(q.set_by_name("vaulter.reference", "4").is_err());
}

#[test]
fn the_default_vault_is_unchanged() {
    // As `cargo run --release --example vault -- --json`: communication steps of 10 ms to 2.5 s.
    let p = VaultParams::default();
    let mut v = Vault::new(p.clone(), ReferenceVault::for_params(&p)).unwrap();
    for k in 1..=250 {
        v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        if v.finished() {
            break;
        }
    }
    assert_eq!(
        v.outputs().h_max.to_bits(),
        7.65843888265318640f64.to_bits()
    );
}

#[test]
fn retimed_set_timing_speed_and_work() {
    let paper = run(VaultParams::default()).out;
    let r = run(retimed(VaultParams::default().pole_e));
    let o = &r.out;
    println!(
        "retimed: {}; paper's set: release {:.3} s, {:.2} m/s, {:.0} J",
        r.summary(),
        paper.release_time,
        paper.release_vy,
        paper.w_connector
    );
    assert!(o.released);
    // Met: maximum bend 0.4–0.5 s after take-off, a bend like a real vault's (27–33 % measured, here more).
    assert!((0.4..=0.5).contains(&o.time_max_chord_shortening));
    assert!((0.30..=0.40).contains(&o.max_chord_shortening));
    // The default pole gives a valid trial.
    assert!(o.valid);
    // Closer to a real vault than the paper's set, but not inside the bands (see the file's header): release
    // later, less vertical speed left and less connector work.
    assert!(o.release_time > paper.release_time + 0.05);
    assert!((0.75..0.85).contains(&o.release_time), "{}", o.release_time);
    assert!(o.release_vy < paper.release_vy - 1.0);
    assert!(o.w_connector < paper.w_connector - 500.0);
    // Not met: the pole is still bent at the release (real vaults: straight 1.0–1.1 s, release 1.2–1.4 s).
    assert_eq!(r.t_straight, None);
}

#[test]
fn retimed_set_keeps_the_stiffness_trend() {
    let rows: Vec<_> = (0..16)
        .map(|k| {
            let e = 30e9 + k as f64 * 1e9;
            let o = run(retimed(e)).out;
            println!(
                "retimed E {:.0} GPa: h_max {:.3} m at x {:.3} m, valid {}, release {:.3} s, max bend {:.3} s",
                e / 1e9,
                o.h_max,
                o.x_at_h_max,
                o.valid,
                o.release_time,
                o.time_max_chord_shortening
            );
            (o.h_max, o.x_at_h_max, o.valid)
        })
        .collect();
    assert!(
        rows.windows(2).all(|w| w[1].0 > w[0].0),
        "h_max rises with E"
    );
    let first = rows.iter().position(|r| r.2).expect("a valid trial");
    let last = rows.iter().rposition(|r| r.2).unwrap();
    assert!(rows[first..=last].iter().all(|r| r.2), "one valid range");
    assert!(last < 15, "the stiffest poles fail");
    assert!(
        rows[last + 1..].iter().all(|r| r.1 < 0.0),
        "too stiff: the vaulter is not carried over the box"
    );
}
