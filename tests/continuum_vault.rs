//! The paper's reference vault with the continuum pole (`pole.model = continuum`, default mesh 24 × 2 × 60,
//! half model) through the Rust API, against the beam.
//!
//! Measured (this machine, h = 1 ms, ρ∞ = 0.8):
//!
//! | | beam (40 B21) | continuum (24 × 2 × 60) |
//! |---|---|---|
//! | h_max | 7.6584 m | 7.6278 m (−3.1 cm) |
//! | x at h_max | −0.350 m | −0.295 m |
//! | release | 0.7132 s | 0.7164 s |
//! | max chord shortening | 0.240 | 0.242 |
//! | max \|energy residual\| / take-off energy | 0.105 % | 0.111 % |
//!
//! **Hourglass energy.** With the default two elements through the wall the artificial (hourglass) energy is
//! 0.88 % of the physical strain energy at the peak bend (0.94 % at most), under the 1 % that ABAQUS users
//! check (pinned below). With one element (`pole.nWall = 1`) it is 1.2–1.7 %: the wall's own bending in the
//! ovalisation of the section (Brazier) is a strain gradient through the single element layer, which the
//! one-point element carries only by its hourglass stiffness. It is reported next to the strain energy
//! (`energy.artificial`).
//!
//! The whole vault on the default mesh is heavy (≈ 30 s): it is `#[ignore]`d and runs in `.ci/run`
//! (`cargo test --release --test continuum_vault -- --ignored --nocapture`); `cargo test` runs the same
//! comparison on a coarse mesh (12 × 1 × 24, ≈ 3 s) with the same kinds of bounds.

use polevault::vault::{PoleModel, ReferenceVault, Vault, VaultParams};

struct Outcome {
    h_max: f64,
    x_at_h_max: f64,
    release: f64,
    max_short: f64,
    /// Largest |energy residual| / take-off energy.
    balance: f64,
    /// Hourglass / physical strain energy at the largest strain energy, and the largest share while the
    /// physical strain energy is above a tenth of its peak.
    hourglass_at_peak: f64,
    hourglass_max: f64,
    strain_peak: f64,
    finished: bool,
    /// Largest axial strain, stress and von Mises seen, with the positions of the strain.
    axial: (f64, f64),
    stress: f64,
    von_mises: f64,
}

fn run(model: PoleModel) -> Outcome {
    run_with(VaultParams {
        pole_model: model,
        ..VaultParams::default()
    })
}

/// The whole vault with `p` (its pole model and mesh).
fn run_with(p: VaultParams) -> Outcome {
    let model = p.pole_model;
    let l = p.pole_length;
    let mut v = Vault::new(p, ReferenceVault::builtin()).unwrap();
    let o = v.outputs();
    let e0 = o.e_kin_mass + o.e_kin_pole;
    let mut rows = Vec::new();
    let mut k = 0;
    let (mut balance, mut axial, mut stress, mut von_mises) =
        (0.0f64, (0.0f64, 0.0), 0.0f64, 0.0f64);
    while !v.finished() && v.time() < 2.5 {
        k += 1;
        v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        let o = v.outputs();
        balance = balance.max(o.e_residual.abs() / e0);
        rows.push((o.e_strain - o.e_artificial, o.e_artificial));
        if o.max_axial_strain.abs() > axial.0.abs() {
            axial = (o.max_axial_strain, o.max_axial_strain_position);
        }
        stress = stress.max(o.max_axial_stress.abs());
        von_mises = von_mises.max(o.max_von_mises);
        if model == PoleModel::Continuum {
            for s in [
                o.max_axial_strain_position,
                o.max_axial_stress_position,
                o.max_von_mises_position,
            ] {
                assert!((0.0..=l).contains(&s), "position {s} along the pole");
            }
        }
    }
    let strain_peak = rows.iter().map(|r| r.0).fold(0.0, f64::max);
    let at_peak = rows.iter().find(|r| r.0 == strain_peak).unwrap();
    let hourglass_max = rows
        .iter()
        .filter(|r| r.0 > 0.1 * strain_peak)
        .map(|r| r.1 / r.0)
        .fold(0.0, f64::max);
    let o = v.outputs();
    Outcome {
        h_max: o.h_max,
        x_at_h_max: o.x_at_h_max,
        release: o.release_time,
        max_short: o.max_chord_shortening,
        balance,
        hourglass_at_peak: at_peak.1 / at_peak.0,
        hourglass_max,
        strain_peak,
        finished: v.finished(),
        axial,
        stress,
        von_mises,
    }
}

fn print_outcomes(beam: &Outcome, cont: &Outcome) {
    for (name, r) in [("beam", beam), ("continuum", cont)] {
        println!(
            "{name:9}: h_max {:.4} m at x {:.3} m, release {:.4} s, max chord shortening {:.4}, balance {:.3} %, \
             strain peak {:.0} J, hourglass {:.2} % at the peak (max {:.2} %), axial strain {:.4} at s = {:.2} m, \
             |axial stress| {:.0} MPa, von Mises {:.0} MPa",
            r.h_max,
            r.x_at_h_max,
            r.release,
            r.max_short,
            100.0 * r.balance,
            r.strain_peak,
            100.0 * r.hourglass_at_peak,
            100.0 * r.hourglass_max,
            r.axial.0,
            r.axial.1,
            r.stress * 1e-6,
            r.von_mises * 1e-6
        );
    }
}

/// The same comparison on a coarse mesh, 12 × 1 × 24 (one element through the wall: its hourglass share is
/// higher, see the module doc).
#[test]
fn the_continuum_reference_vault_against_the_beam_on_a_coarse_mesh() {
    let beam = run(PoleModel::Beam);
    let t0 = std::time::Instant::now();
    let cont = run_with(VaultParams {
        pole_model: PoleModel::Continuum,
        pole_n_circ: 12,
        pole_n_wall: 1,
        pole_n_axial: 24,
        ..VaultParams::default()
    });
    let wall = t0.elapsed().as_secs_f64();
    print_outcomes(&beam, &cont);
    println!("continuum (coarse) wall time {wall:.1} s");
    assert!(beam.finished && cont.finished);
    assert!(cont.balance < 5e-3, "continuum balance {}", cont.balance);
    assert!(beam.balance < 5e-3);
    assert!(beam.hourglass_max == 0.0);
    assert!(
        cont.hourglass_at_peak > 0.0 && cont.hourglass_max < 0.05,
        "hourglass share {} at the peak, max {}",
        cont.hourglass_at_peak,
        cont.hourglass_max
    );
    let dh = cont.h_max - beam.h_max;
    assert!(
        dh.abs() < 0.15,
        "continuum h_max {} vs beam {}",
        cont.h_max,
        beam.h_max
    );
    assert!((cont.release - beam.release).abs() < 0.02);
    assert!((cont.max_short - beam.max_short).abs() < 0.02);
    assert!(
        (cont.axial.0.abs() / beam.axial.0.abs() - 1.0).abs() < 0.25,
        "axial strain {} vs beam {}",
        cont.axial.0,
        beam.axial.0
    );
    assert!((0.5..3.7).contains(&cont.axial.1), "{:?}", cont.axial);
    assert!(cont.von_mises > 0.8 * cont.stress && cont.stress > 0.0);
}

/// The reference vault on the default mesh against the beam (heavy, ≈ 30 s).
#[test]
#[ignore = "heavy: runs in .ci/run"]
fn the_continuum_reference_vault_against_the_beam() {
    let beam = run(PoleModel::Beam);
    let t0 = std::time::Instant::now();
    let cont = run(PoleModel::Continuum);
    let wall = t0.elapsed().as_secs_f64();
    print_outcomes(&beam, &cont);
    println!("continuum wall time {wall:.1} s");
    // Both reach the apex and finish.
    assert!(beam.finished && cont.finished);
    // Energy balance within 0.5 % of the take-off energy.
    assert!(cont.balance < 5e-3, "continuum balance {}", cont.balance);
    assert!(beam.balance < 5e-3);
    // Hourglass energy: pinned as measured (1.2–1.7 %, one element through the wall; see the module doc).
    assert!(beam.hourglass_max == 0.0);
    assert!(
        (0.005..0.01).contains(&cont.hourglass_at_peak) && cont.hourglass_max < 0.01,
        "hourglass share {} at the peak, max {}",
        cont.hourglass_at_peak,
        cont.hourglass_max
    );
    // h_max within 5 cm of the beam's (measured −3.1 cm), the release within 10 ms, the shortening within 1 %.
    let dh = cont.h_max - beam.h_max;
    assert!(
        dh.abs() < 0.05,
        "continuum h_max {} vs beam {}",
        cont.h_max,
        beam.h_max
    );
    assert!(
        dh < 0.0 && dh > -0.045,
        "pinned: the continuum vaults 3.1 cm lower, got {dh}"
    );
    assert!((cont.release - beam.release).abs() < 0.01);
    assert!((cont.max_short - beam.max_short).abs() < 0.01);
    // The wall's fields: the largest axial strain is compressive-or-tensile bending of the order of the
    // beam's |κ| R, along the pole's middle; stress ≈ E ε.
    assert!(
        (cont.axial.0.abs() / beam.axial.0.abs() - 1.0).abs() < 0.1,
        "axial strain {} vs beam {}",
        cont.axial.0,
        beam.axial.0
    );
    assert!((0.5..3.7).contains(&cont.axial.1), "{:?}", cont.axial);
    assert!(cont.von_mises > 0.8 * cont.stress && cont.stress > 0.0);
}

#[test]
fn the_continuum_flex_number_and_ei_follow_the_chosen_model() {
    let beam = VaultParams::default();
    let cont = VaultParams {
        pole_model: PoleModel::Continuum,
        ..VaultParams::default()
    };
    let (fb, fc) = (beam.flex_number().unwrap(), cont.flex_number().unwrap());
    let (eb, ec) = (beam.bending_stiffness(), cont.bending_stiffness());
    println!("flex number: beam {fb:.4} cm, continuum {fc:.4} cm; EI beam {eb:.2}, continuum {ec:.2} N m2");
    assert!((fb - 15.02).abs() < 0.01, "beam flex number {fb}");
    assert!(
        (fc / fb - 1.0).abs() < 5e-3,
        "continuum flex number {fc} vs beam {fb}"
    );
    assert!((ec / eb - 1.0).abs() < 1e-9, "EI {ec} vs {eb}");
}

#[test]
fn a_continuum_vault_state_round_trips_and_continues_bit_identically() {
    let p = VaultParams {
        pole_model: PoleModel::Continuum,
        ..VaultParams::default()
    };
    let mut a = Vault::new(p, ReferenceVault::builtin()).unwrap();
    a.advance(0.03, &mut |_, _| {}).unwrap();
    let mut bytes = Vec::new();
    a.serialize(&mut bytes);
    let mut b = Vault::deserialize(&bytes, ReferenceVault::builtin()).unwrap();
    assert_eq!(a.outputs(), b.outputs());
    a.advance(0.05, &mut |_, _| {}).unwrap();
    b.advance(0.05, &mut |_, _| {}).unwrap();
    assert_eq!(a.outputs(), b.outputs());
    // The shape stations follow the tube's centreline: base at the box, last at the tip.
    let o = a.outputs();
    assert!(o.shape_x[0].abs() < 1e-3 && o.shape_y[0].abs() < 1e-3);
    assert!((o.shape_x[10] - o.tip_x).abs() < 1e-3 && (o.shape_y[10] - o.tip_y).abs() < 1e-3);
    assert!(o.e_artificial > 0.0 && o.e_artificial < o.e_strain);
}
