//! A reference vault in the timing of real vaults for one whole scenario:
//! `vaulter.reference = realTime` (`resources/realtime_vault.csv`) with its `# scenario:` parameters: a 4.4 m
//! pole of 33 GPa, 18 % of the take-off energy lost at the plant, the muscles limited to 1.5 kW and the
//! release at h_m,rel = 1.17 (see the file's header). Asserts the timing bands of real vaults, the vertical
//! speed and connector work at the release, a valid trial, the energy balance and the stiffness trend, with
//! the values measured when the file was made (`cargo test --release --test realtime_vault -- --nocapture`).

mod common;
use common::timing::timed_run as run;
use polevault::vault::{ReferenceSet, ReferenceVault, VaultParams};

/// `vaulter.reference = realTime` with the parameters of its scenario, pole.E = `e`.
fn scenario(e: f64) -> VaultParams {
    let mut p = VaultParams {
        vaulter_reference: ReferenceSet::RealTime,
        ..VaultParams::default()
    };
    p.apply_scenario(&reference()).unwrap();
    p.pole_e = e;
    p
}

const E0: f64 = 33e9;

fn reference() -> ReferenceVault {
    ReferenceVault::builtin_set(ReferenceSet::RealTime)
}

/// The scenario line of the file is the scenario these figures were measured for, and the file read from
/// disk is the built-in set.
#[test]
fn the_scenario_is_read_from_the_file() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/realtime_vault.csv");
    let file = ReferenceVault::from_file(&path).expect("resources/realtime_vault.csv parses");
    assert_eq!(file, reference());
    let got: Vec<(&str, &str)> = file
        .scenario()
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    assert_eq!(
        got,
        [
            ("pole.length", "4.4"),
            ("pole.E", "33e9"),
            ("vaulter.plantLoss", "0.18"),
            ("vaulter.maxPower", "1500"),
            ("control.releaseHeight", "1.17"),
        ]
    );
    let p = scenario(E0);
    assert!(p.scenario_differences(&file).is_empty());
    let d = VaultParams::default().scenario_differences(&file);
    assert_eq!(d.len(), 5, "{d:?}");
    assert_eq!(d[0], "pole.length = 4.2 (the set was made for 4.4)");
    // With the stiffness from a flex number the calibrated modulus is compared, not pole.E (the first guess):
    // the scenario pole's own flex number gives no difference, 18 cm names the calibrated modulus.
    let flex = VaultParams {
        pole_stiffness_from: polevault::vault::StiffnessFrom::FlexNumber,
        pole_flex_target: p.flex_number().unwrap(),
        pole_e: 37.5e9,
        ..p.clone()
    };
    assert!(
        flex.scenario_differences(&file).is_empty(),
        "{:?}",
        flex.scenario_differences(&file)
    );
    let d = VaultParams {
        pole_flex_target: 18.0,
        ..flex
    }
    .scenario_differences(&file);
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(
        d[0].starts_with("pole.E = ")
            && d[0].contains("calibrated to pole.flexTarget = 18 cm (the set was made for 33e9)"),
        "{d:?}"
    );
    // The paper's set has no scenario.
    assert!(ReferenceVault::builtin().scenario().is_empty());
    // A scenario item that is not a parameter, or a value it does not take, is refused naming the line.
    let text = std::fs::read_to_string(&path).unwrap();
    for (bad, want) in [
        (
            "# scenario: pole.lenght=4.4",
            "line 1: scenario item 'pole.lenght=4.4'",
        ),
        ("# scenario: pole.length=-1", "line 1: scenario: "),
        (
            "# scenario: pole.length",
            "line 1: scenario item 'pole.length' is not name=value",
        ),
        (
            "# scenario: vaulter.reference=retimed",
            "cannot choose the keyframe set itself",
        ),
    ] {
        let e = ReferenceVault::parse(&format!("{bad}\n{text}"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(want), "{bad}: {e}");
    }
}

fn near(v: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (v - want).abs() <= tol,
        "{what}: {v} (measured {want} ± {tol})"
    );
}

#[test]
fn the_file_is_the_paper_s_postures_and_take_off() {
    let r = reference();
    let paper = ReferenceVault::builtin();
    // Same take-off posture as the paper's set: the same initial state and pre-simulation.
    assert_eq!(r.takeoff_com(), paper.takeoff_com());
    assert_ne!(r, paper);
    // The scenario is a real pole's length and a valid parameter set; its flex number is printed.
    let p = scenario(E0);
    p.validate().unwrap();
    let flex = p.flex_number().unwrap();
    println!("realtime scenario pole: L 4.4 m, E 33 GPa, flex number {flex:.2} cm");
    assert!((4.3..=5.2).contains(&p.pole_length));
}

#[test]
fn realtime_vault_timing_speed_work_and_balance() {
    let p = scenario(E0);
    let ke0 = 0.5 * p.vaulter_mass * p.vaulter_takeoff_speed.powi(2);
    let r = run(p);
    let o = &r.out;
    println!(
        "realtime: {}, plant loss {:.0} J, peak muscle power {:.0} W (limited for {:.3} s), residual {:.3} % of {:.0} J",
        r.summary(),
        o.e_plant_loss,
        o.vaulter_max_muscle_power,
        o.vaulter_limit_time,
        100.0 * r.residual / ke0,
        ke0
    );
    // The bands of real vaults, all three timings and the vertical speed at release.
    let t_straight = r.assert_real_vault_bands();
    // Connector work in the range a real vault reaches (an estimate).
    assert!(
        (300.0..=1500.0).contains(&o.w_connector),
        "{}",
        o.w_connector
    );
    // A valid trial, the muscles at their limit, the balance closed.
    assert!(o.valid && (0.0..=0.8).contains(&o.x_at_h_max));
    assert!(o.vaulter_max_muscle_power <= 1500.0 * 1.001);
    assert!(r.residual < 0.005 * ke0, "{}", r.residual);
    near(o.e_plant_loss, 0.18 * ke0, 1e-9, "plant loss");
    // What was measured when the file was made.
    near(o.time_max_chord_shortening, 0.486, 0.005, "max bend time");
    near(o.max_chord_shortening, 0.230, 0.005, "max chord shortening");
    near(t_straight, 1.097, 0.005, "pole straight");
    near(o.release_time, 1.269, 0.005, "release");
    near(o.release_vy, 3.10, 0.05, "vertical speed at release");
    near(o.w_connector, 1273.0, 10.0, "connector work");
    near(o.h_max, 5.638, 0.01, "h_max");
    near(o.x_at_h_max, 0.684, 0.03, "x at h_max");
}

#[test]
fn realtime_vault_keeps_the_stiffness_trend() {
    // pole.E from 80 to 120 % of the scenario's 33 GPa in 2.5 % steps
    let rows: Vec<_> = (0..17)
        .map(|k| {
            let e = E0 * (0.8 + 0.025 * k as f64);
            let o = run(scenario(e)).out;
            println!(
                "realtime E {:.2} GPa: h_max {:.4} m at x {:.3} m, valid {}, released {}, release {:.3} s, \
                 max bend {:.3} s",
                e / 1e9,
                o.h_max,
                o.x_at_h_max,
                o.valid,
                o.released,
                o.release_time,
                o.time_max_chord_shortening
            );
            (o.h_max, o.x_at_h_max, o.valid)
        })
        .collect();
    // h_max rises with E at every step from 80 % up to 107.5 % (35.5 GPa), past the valid range into the
    // first backward failures (as the paper's); measured 4.607 → 5.695 m.
    assert!(
        rows[..=11].windows(2).all(|w| w[1].0 > w[0].0),
        "h_max rises with E to 35.5 GPa"
    );
    near(rows[0].0, 4.607, 0.01, "h_max at 26.4 GPa");
    near(rows[11].0, 5.695, 0.01, "h_max at 35.5 GPa");
    // One valid range, 100–105 % (33.0–34.65 GPa); softer poles fail forwards, stiffer ones backwards.
    let first = rows.iter().position(|r| r.2).expect("a valid trial");
    let last = rows.iter().rposition(|r| r.2).unwrap();
    assert_eq!((first, last), (8, 10));
    assert!(
        rows[..first].iter().all(|r| r.1 > 0.8),
        "too soft: forwards"
    );
    assert!(
        rows[last + 1..].iter().all(|r| r.1 < 0.0),
        "too stiff: backwards"
    );
    // Unlike the paper's unlimited vaulter the trend has a maximum past the valid range: at 120 % the
    // power-limited vaulter leaves the straightened pole with less vertical speed (measured 5.278 m).
    assert!(rows[16].0 < rows[11].0 - 0.3);
}

/// A real pole given by its length and flex number, tapered and pre-bent, with every
/// loss on (pole damping and box friction on top of the scenario's plant loss and power limit), keeps the
/// real-time vault's timing inside the bands of real vaults, and its energy balance closed. The pre-bent,
/// tapered pole at the scenario's 19.56 cm carries the vaulter too far (x at h_max 1.06 m, pole straight only
/// at 1.167 s): a pole maker takes it a little stiffer, 18.5 cm (scanned 17–19 cm: valid from 18 cm on).
#[test]
fn a_real_pole_by_flex_number_tapered_pre_bent_with_losses_keeps_the_timing() {
    let mut p = scenario(E0);
    for (k, v) in [
        ("pole.stiffnessFrom", "flexNumber"),
        ("pole.flexTarget", "18.5"),
        ("pole.radiusTipRatio", "0.9"),
        ("pole.preBend", "0.05"),
        ("pole.lossFactor", "0.02"),
        ("box.frictionMoment", "10"),
    ] {
        p.set_by_name(k, v).unwrap();
    }
    let ke0 = 0.5 * p.vaulter_mass * p.vaulter_takeoff_speed.powi(2);
    let r = run(p);
    let o = &r.out;
    println!(
        "real pole (flex 18.5 cm, taper 0.9, pre-bend 5 cm, loss factor 0.02, box friction 10 N m): {}, damping \
         {:.0} J, friction {:.0} J, plant {:.0} J",
        r.summary(),
        o.e_damping,
        o.e_friction,
        o.e_plant_loss
    );
    r.assert_real_vault_bands();
    assert!(o.valid, "x at h_max {}", o.x_at_h_max);
    assert!(o.e_damping > 0.0 && o.e_friction > 0.0);
    assert!(r.residual < 0.005 * ke0, "{}", r.residual);
}
