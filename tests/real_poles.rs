//! Real poles: a pole given by its flex number, tapered and pre-bent poles, a stiffer
//! middle. The numbers are checked against independent calculations made here.

use polevault::engine::{Element, TubeSection};
use polevault::vault::{ReferenceVault, StiffnessFrom, Vault, VaultParams, FLEX_TEST_GRAVITY};

fn by_flex(p: &VaultParams, target: f64) -> VaultParams {
    VaultParams {
        pole_stiffness_from: StiffnessFrom::FlexNumber,
        pole_flex_target: target,
        ..p.clone()
    }
}

/// A real-looking pole: tip radius 80 %, tip wall 90 %, a 30 % stiffer middle over half the length.
fn tapered() -> VaultParams {
    VaultParams {
        pole_radius_tip_ratio: 0.8,
        pole_thickness_tip_ratio: 0.9,
        pole_stiffness_bump: 0.3,
        pole_stiffness_bump_width: 0.5,
        ..VaultParams::default()
    }
}

#[test]
fn calibration_round_trip_e_to_flex_to_e() {
    for base in [
        VaultParams::default(),
        tapered(),
        VaultParams {
            flex_test_overhang: 0.3,
            ..tapered()
        },
    ] {
        for e in [30e9, 37.5e9, 45e9] {
            let p = VaultParams {
                pole_e: e,
                ..base.clone()
            };
            let f = p.flex_number().unwrap();
            // Start the search from another modulus: pole.E is only the first guess in this mode.
            let q = VaultParams {
                pole_e: 20e9,
                ..by_flex(&p, f)
            };
            let e_back = q.pole_modulus().unwrap();
            let f_back = q.flex_number().unwrap();
            println!("E {e:.4e} → flex {f:.6} cm → E {e_back:.10e} (flex {f_back:.9} cm)");
            assert!((e_back / e - 1.0).abs() < 1e-6, "{e} → {f} → {e_back}");
            assert!((f_back - f).abs() < 1e-4, "{f_back} vs {f}");
        }
    }
}

#[test]
fn flex_test_span_and_load_are_parameters() {
    let p = VaultParams::default();
    let f = p.flex_number().unwrap();
    // Half the load: nearly half the deflection (the test is nonlinear, a little less than linear).
    let half = VaultParams {
        flex_test_mass: 0.5 * p.flex_test_mass,
        ..p.clone()
    }
    .flex_number()
    .unwrap();
    assert!((half / f - 0.5).abs() < 2e-3, "{half} vs {f}");
    // A span shortened by 2 × 0.3 m: the deflection ∝ span³ (linear theory, ±0.5 %).
    let o = 0.3;
    let short = VaultParams {
        flex_test_overhang: o,
        ..p.clone()
    }
    .flex_number()
    .unwrap();
    let ratio = ((p.pole_length - 2.0 * o) / p.pole_length).powi(3);
    assert!(
        (short / f / ratio - 1.0).abs() < 5e-3,
        "{short} vs {f} × {ratio}"
    );
}

/// Mid-span deflection (cm) of the flex test of `p` with modulus `e` from the beam equation: w'' = −M/EI(x)
/// integrated twice by the trapezoidal rule on a fine grid, w(0) = w(L) = 0, plus the shear deflection
/// ∫ V v / κGA dx of the unit-load method (the beam code is a Timoshenko beam).
fn beam_equation_flex(p: &VaultParams, e: f64) -> f64 {
    let l = p.pole_length;
    let load = p.flex_test_mass * FLEX_TEST_GRAVITY;
    let n = 200_000;
    let h = l / n as f64;
    let sec = |x: f64| -> TubeSection { p.section_at(e, x / l) };
    let curv = |x: f64| {
        let m = if x <= 0.5 * l {
            0.5 * load * x
        } else {
            0.5 * load * (l - x)
        };
        m / sec(x).ei()
    };
    let (mut theta, mut w, mut w_mid) = (0.0, 0.0, 0.0);
    let mut k_prev = curv(0.0);
    let mut shear = 0.0;
    for i in 1..=n {
        let x = i as f64 * h;
        let k = curv(x);
        let theta_new = theta + 0.5 * h * (k_prev + k);
        w += 0.5 * h * (theta + theta_new);
        theta = theta_new;
        k_prev = k;
        if i == n / 2 {
            w_mid = w;
        }
        let xm = x - 0.5 * h;
        shear += h * 0.25 * load / sec(xm).gas();
    }
    // W(x) = ∫∫ κ with W(0) = W'(0) = 0; the supports take off the line W(L) x/L.
    (0.5 * w - w_mid + shear) * 100.0
}

/// The flex test of `p` at a tenth of the load (linear there) on 200 elements against the beam equation, to
/// 3e-4; prints the figures after `label`.
fn light_flex_against_the_beam_equation(p: &VaultParams, label: &str) {
    let light = VaultParams {
        flex_test_mass: 2.27,
        pole_n_elements: 200,
        ..p.clone()
    };
    let fe = light.flex_number().unwrap();
    let be = beam_equation_flex(&light, p.pole_e);
    println!(
        "{label}flex at 2.27 kg: FE {fe:.6} cm, beam equation {be:.6} cm ({:+.2e})",
        fe / be - 1.0
    );
    assert!(
        (fe / be - 1.0).abs() < 3e-4,
        "FE {fe} vs beam equation {be}"
    );
}

#[test]
fn a_tapered_pole_s_flex_number_against_the_beam_equation() {
    for p in [
        VaultParams::default(),
        tapered(),
        VaultParams {
            pole_stiffness_bump_center: 0.3,
            ..tapered()
        },
    ] {
        let e = p.pole_e;
        // The simulated test is nonlinear; at a tenth of the load it is linear to 1e-4 (found: 5e-5 to 1.0e-4).
        light_flex_against_the_beam_equation(&p, "");
        // The flex number itself (22.7 kg, the default 40 elements): the large deflection stiffens the test,
        // 0.5–1.0 % below the linear value (found: −0.53 %, −0.90 %, −1.01 %).
        let fe = p.flex_number().unwrap();
        let be = beam_equation_flex(&p, e);
        println!(
            "flex number: FE {fe:.4} cm, beam equation {be:.4} cm ({:+.2e})",
            fe / be - 1.0
        );
        assert!(fe < be && fe / be > 0.985, "FE {fe} vs beam equation {be}");
    }
    // The taper and the bump matter: the tapered pole is softer than the uniform one by more than 10 %.
    let (u, t) = (
        VaultParams::default().flex_number().unwrap(),
        tapered().flex_number().unwrap(),
    );
    assert!(t > 1.1 * u, "{t} vs {u}");
}

#[test]
fn a_pre_bent_pole_is_unloaded_in_its_initial_shape_with_the_sag_as_set() {
    let sag = 0.12;
    let p = VaultParams {
        pole_pre_bend: sag,
        pole_initial_velocity: polevault::vault::PoleVelocity::AtRest,
        ..VaultParams::default()
    };
    let v = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
    let (model, _) = v.engine();
    let n = p.pole_n_elements;
    let nodes = &model.nodes[..=n];
    let (base, tip) = (nodes[0], nodes[n]);
    let chord = (tip[0] - base[0]).hypot(tip[1] - base[1]);
    // The chord at the initial angle, the centre line still L long.
    let phi = (tip[1] - base[1]).atan2(base[0] - tip[0]);
    assert!((phi - p.pole_initial_angle).abs() < 1e-12, "{phi}");
    let arc: f64 = nodes
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum();
    assert!((arc - p.pole_length).abs() < 1e-9, "{arc}");
    // Distances from the chord: the half sine, its peak at mid-chord equal to the sag.
    let d = [(tip[0] - base[0]) / chord, (tip[1] - base[1]) / chord];
    let off = |x: [f64; 2]| d[0] * (x[1] - base[1]) - d[1] * (x[0] - base[0]);
    assert!(
        (off(nodes[n / 2]).abs() - sag).abs() < 1e-12,
        "{}",
        off(nodes[n / 2])
    );
    for (i, x) in nodes.iter().enumerate() {
        let along = d[0] * (x[0] - base[0]) + d[1] * (x[1] - base[1]);
        let expect = sag * (std::f64::consts::PI * along / chord).sin();
        assert!(
            (off(*x).abs() - expect).abs() < 1e-9,
            "node {i}: {} vs {expect}",
            off(*x)
        );
    }
    // No internal force in the initial configuration: every element at its reference, force and energy zero.
    let q = model.reference_q();
    for el in &model.elements {
        let mut qe = [0.0; 6];
        for (k, &nd) in el.nodes.iter().enumerate() {
            for j in 0..3 {
                qe[3 * k + j] = q[3 * nd + j];
            }
        }
        let mut ff = [0.0f64; 6];
        let ev = Element::calc_f_int(el, &qe, &mut ff);
        assert!(ff.iter().all(|f| f.abs() < 1e-6), "{ff:?}");
        assert!(ev.energy.abs() < 1e-12);
    }
    // The sag is on the side the reference vault bends the pole: compare with the straight pole's bend at its
    // largest chord shortening.
    let sign_of_bend = {
        let mut s = Vault::new(VaultParams::default(), ReferenceVault::builtin()).unwrap();
        let mut k = 0;
        let mut best = (0.0, 0.0);
        while !s.outputs().released && k < 300 {
            k += 1;
            s.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
            let o = s.outputs();
            if o.chord_shortening > best.0 {
                let (b, t, m) = (
                    [o.shape_x[0], o.shape_y[0]],
                    [o.tip_x, o.tip_y],
                    [o.shape_x[5], o.shape_y[5]],
                );
                best = (
                    o.chord_shortening,
                    (t[0] - b[0]) * (m[1] - b[1]) - (t[1] - b[1]) * (m[0] - b[0]),
                );
            }
        }
        best.1.signum()
    };
    assert_eq!(off(nodes[n / 2]).signum(), sign_of_bend);
}

#[test]
fn a_pole_given_by_its_flex_number_vaults_as_the_same_pole_given_by_e() {
    let p = VaultParams {
        pole_e: 40e9,
        ..VaultParams::default()
    };
    let f = p.flex_number().unwrap();
    let q = VaultParams {
        pole_e: 30e9,
        ..by_flex(&p, f)
    };
    let run = |p: VaultParams| {
        let mut v = Vault::new(p, ReferenceVault::builtin()).unwrap();
        v.advance(2.5, &mut |_, _| {}).unwrap();
        v.outputs().h_max
    };
    let (a, b) = (run(p), run(q));
    assert!((a - b).abs() < 1e-6, "{a} vs {b}");
}

#[test]
fn a_pre_bent_tapered_pole_vaults_and_closes_its_energy_balance() {
    let p = VaultParams {
        pole_pre_bend: 0.1,
        ..tapered()
    };
    let mut v = Vault::new(p, ReferenceVault::builtin()).unwrap();
    v.advance(2.5, &mut |_, _| {}).unwrap();
    let o = v.outputs();
    println!(
        "pre-bent tapered pole: h_max {:.3} m at x {:.3} m, residual {:.2} J",
        o.h_max, o.x_at_h_max, o.e_residual
    );
    assert!(o.released && o.h_max > 3.0, "{o:?}");
    assert!(
        o.e_residual.abs() < 0.005 * 0.5 * 80.0 * 64.0,
        "{}",
        o.e_residual
    );
}

// ---- losses ----

use polevault::engine::{Dissipation, Dynamics, GenAlpha, Model, NewtonSettings};

/// The bend (mid-span off the chord) of a pinned–free pole (no gravity) vibrating in its first flexible mode,
/// with stiffness-proportional damping β, sampled every step for `t_end` s.
fn pinned_free_tip(p: &VaultParams, beta: f64, t_end: f64, h: f64) -> Vec<f64> {
    let n = 20;
    let l = p.pole_length;
    let mut m = Model::new(0.0);
    let nodes = m.add_beam([0.0, 0.0], [l, 0.0], n, &p.section());
    m.pin(nodes[0]);
    // The first flexible mode of the pinned–free Euler beam: φ = sin(kx) + (sin kL / sinh kL) sinh(kx),
    // kL = 3.9266 (tan kL = tanh kL); 1 mm/s at the tip.
    let kl: f64 = 3.926602;
    let k = kl / l;
    let r = kl.sin() / kl.sinh();
    let phi = |x: f64| (k * x).sin() + r * (k * x).sinh();
    let dphi = |x: f64| k * ((k * x).cos() + r * (k * x).cosh());
    let scale = 1e-3 / phi(l);
    let mut v = vec![0.0; m.n_dof()];
    for (i, x) in m.nodes.iter().enumerate() {
        v[3 * i + 1] = scale * phi(x[0]);
        v[3 * i + 2] = scale * dphi(x[0]);
    }
    let settings = NewtonSettings {
        tol: 1e-9,
        max_iter: 25,
        max_cuts: 0,
        length_scale: l,
    };
    let d = Dissipation::new(&m, beta, None);
    let mut dy = Dynamics::config(GenAlpha::new(1.0), settings)
        .dissipation(Some(d))
        .start(&m, 0.0, m.reference_q(), v)
        .unwrap();
    let steps = (t_end / h).round() as usize;
    let mut y = Vec::with_capacity(steps);
    for _ in 0..steps {
        dy.try_step(&m, h).unwrap();
        // The bend: mid-span off the base–tip chord (free of the rigid rotation the pin allows).
        let q = &dy.state().q;
        y.push(q[3 * (n / 2) + 1] - 0.5 * q[3 * n + 1]);
    }
    y
}

/// Indices of the positive local maxima of `y`.
fn peaks(y: &[f64]) -> Vec<usize> {
    (1..y.len() - 1)
        .filter(|&i| y[i] > y[i - 1] && y[i] >= y[i + 1] && y[i] > 0.0)
        .collect()
}

#[test]
fn damping_decays_a_free_vibration_at_the_set_loss_factor() {
    let h = 2e-4;
    let p = VaultParams::default();
    // The frequency of the model's first flexible mode, from the undamped vibration.
    let y0 = pinned_free_tip(&p, 0.0, 0.6, h);
    let pk = peaks(&y0);
    let period = (pk[pk.len() - 1] - pk[0]) as f64 * h / (pk.len() - 1) as f64;
    let f1 = 1.0 / period;
    // Undamped: the amplitude stays (the integrator, ρ∞ = 1, adds no damping).
    let a = (y0[pk[0]], y0[pk[pk.len() - 1]]);
    assert!((a.1 / a.0 - 1.0).abs() < 0.01, "{a:?}");
    for eta in [0.02, 0.05, 0.1] {
        let q = VaultParams {
            pole_loss_factor: eta,
            pole_loss_frequency: f1,
            ..p.clone()
        };
        let y = pinned_free_tip(&q, q.damping_beta(), 0.6, h);
        let pk = peaks(&y);
        let cycles = (pk.len() - 1) as f64;
        let delta = (y[pk[0]] / y[pk[pk.len() - 1]]).ln() / cycles;
        let zeta = delta / (4.0 * std::f64::consts::PI.powi(2) + delta * delta).sqrt();
        let eta_measured = 2.0 * zeta;
        println!("f1 = {f1:.3} Hz, η set {eta}, measured {eta_measured:.5} over {cycles} cycles");
        assert!(
            (eta_measured / eta - 1.0).abs() < 0.05,
            "η set {eta}, measured {eta_measured}"
        );
    }
}

const TAKEOFF_KE: f64 = 0.5 * 80.0 * 64.0;

fn vault(p: VaultParams) -> polevault::vault::Outputs {
    let mut v = Vault::new(p, ReferenceVault::builtin()).unwrap();
    let mut worst = 0.0f64;
    let mut k = 0;
    while !v.finished() && k < 400 {
        k += 1;
        v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        worst = worst.max(v.outputs().e_residual.abs());
    }
    let o = v.outputs().clone();
    assert!(
        worst < 0.005 * TAKEOFF_KE,
        "energy balance open by {worst} J"
    );
    o
}

#[test]
fn each_loss_lowers_h_max_and_the_balance_books_it() {
    // A pole of the paper's sweep that clears validly (35 GPa; the Table 2 pole is a failed trial whose
    // h_max is reached in front of the box, where less energy can even mean a higher apex).
    let pole = VaultParams {
        pole_e: 35e9,
        ..VaultParams::default()
    };
    let base = vault(pole.clone());
    assert!(base.valid);
    assert_eq!(
        (base.e_damping, base.e_friction, base.e_plant_loss),
        (0.0, 0.0, 0.0)
    );
    let cases: [(&str, VaultParams); 3] = [
        (
            "damping",
            VaultParams {
                pole_loss_factor: 0.1,
                ..pole.clone()
            },
        ),
        (
            "plant",
            VaultParams {
                vaulter_plant_loss: 0.05,
                ..pole.clone()
            },
        ),
        (
            "friction",
            VaultParams {
                box_friction_moment: 60.0,
                ..pole.clone()
            },
        ),
    ];
    for (name, p) in cases {
        let o = vault(p.clone());
        let booked = match name {
            "damping" => o.e_damping,
            "plant" => o.e_plant_loss,
            _ => o.e_friction,
        };
        println!(
            "{name}: h_max {:.4} m (paper's {:.4} m), booked {booked:.1} J, residual {:.2} J, connector {:.0} J",
            o.h_max, base.h_max, o.e_residual, o.w_connector
        );
        assert!(
            o.h_max < base.h_max - 0.005,
            "{name}: {} vs {}",
            o.h_max,
            base.h_max
        );
        assert!(booked > 1.0, "{name}: {booked}");
        if name == "plant" {
            assert!((booked - 0.05 * TAKEOFF_KE).abs() < 1e-9);
        }
    }
}

#[test]
fn a_real_pole_with_losses_continues_bit_identically_from_its_serialized_state() {
    let p = VaultParams {
        pole_stiffness_from: StiffnessFrom::FlexNumber,
        pole_flex_target: 16.0,
        pole_radius_tip_ratio: 0.8,
        pole_pre_bend: 0.08,
        pole_loss_factor: 0.05,
        vaulter_plant_loss: 0.03,
        box_friction_moment: 20.0,
        ..VaultParams::default()
    };
    let mut a = Vault::new(p, ReferenceVault::builtin()).unwrap();
    for t in [0.2, 0.45] {
        a.advance(t, &mut |_, _| {}).unwrap();
        let mut buf = vec![];
        a.serialize(&mut buf);
        let mut b = Vault::deserialize(&buf, ReferenceVault::builtin()).unwrap();
        assert_eq!(a.outputs(), b.outputs());
        for k in 1..=25 {
            let te = t + k as f64 * 0.004;
            a.advance(te, &mut |_, _| {}).unwrap();
            b.advance(te, &mut |_, _| {}).unwrap();
            assert_eq!(
                a.outputs(),
                b.outputs(),
                "deserialized state diverged at {te}"
            );
        }
        assert!(a.outputs().e_damping > 0.0 && a.outputs().e_friction > 0.0);
    }
}

// ---- a profile table (pole.profile = table) ----

use polevault::engine::solid::ProfileTable;
use polevault::vault::{PoleModel, ProfileSource, VaultError};

/// The pole of `p` with the profile table `stations` (and the standard taper and bump neutral).
fn on_table(p: &VaultParams, stations: &[[f64; 4]]) -> VaultParams {
    VaultParams {
        pole_profile: ProfileSource::Table,
        pole_profile_table: Some(ProfileTable::new(stations).unwrap()),
        pole_radius_tip_ratio: 1.0,
        pole_thickness_tip_ratio: 1.0,
        pole_stiffness_bump: 0.0,
        ..p.clone()
    }
}

/// The table shipped in resources/pole_profile.csv (the FMU's default table).
fn shipped_table() -> ProfileTable {
    ProfileTable::parse(include_str!("../resources/pole_profile.csv")).unwrap()
}

#[test]
fn a_profile_table_gives_the_standard_profile_it_samples() {
    // Two stations are the linear taper exactly: the same sections, the same flex number and the same vault.
    let taper = VaultParams {
        pole_radius_tip_ratio: 0.8,
        pole_thickness_tip_ratio: 0.9,
        ..VaultParams::default()
    };
    let table = on_table(&taper, &[[0.0, 1.0, 1.0, 1.0], [1.0, 0.8, 0.9, 1.0]]);
    for u in [0.0, 0.1, 0.37, 0.5, 0.99, 1.0] {
        let (a, b) = (taper.section_at(1.0, u), table.section_at(1.0, u));
        assert!(
            (a.r_out - b.r_out).abs() <= 1e-17 && (a.wall - b.wall).abs() <= 1e-17,
            "u {u}"
        );
        assert_eq!(a.e, b.e);
    }
    let (fa, fb) = (taper.flex_number().unwrap(), table.flex_number().unwrap());
    println!("two-station table: flex {fb:.12} cm against the taper's {fa:.12} cm");
    assert!((fa / fb - 1.0).abs() < 1e-12, "{fa} vs {fb}");
    let (va, vb) = (vault(taper), vault(table));
    println!(
        "two-station table: h_max {:.9} m against the taper's {:.9} m",
        vb.h_max, va.h_max
    );
    assert!((va.h_max - vb.h_max).abs() < 1e-9);
    // 41 stations sampling the tapered pole with its raised-cosine bump: the flex number within 3e-4 (the
    // table is linear between stations, the bump a cosine; found +1.8e-4).
    let std = tapered();
    let stations: Vec<[f64; 4]> = (0..=40)
        .map(|k| {
            let u = k as f64 / 40.0;
            let s = std.section_at(1.0, u);
            [
                u,
                s.r_out / std.pole_radius,
                s.wall / std.pole_thickness,
                s.e,
            ]
        })
        .collect();
    let sampled = on_table(&std, &stations);
    let (fs, ft) = (std.flex_number().unwrap(), sampled.flex_number().unwrap());
    println!(
        "41-station table of the tapered, bumped pole: flex {ft:.6} cm against {fs:.6} cm ({:+.2e})",
        ft / fs - 1.0
    );
    assert!((ft / fs - 1.0).abs() < 3e-4, "{ft} vs {fs}");
}

#[test]
fn the_shipped_profile_table_s_flex_number_against_the_beam_equation() {
    let p = on_table(&VaultParams::default(), &shipped_table().stations());
    light_flex_against_the_beam_equation(&p, "shipped table, ");
    let (f, f0) = (
        p.flex_number().unwrap(),
        VaultParams::default().flex_number().unwrap(),
    );
    let ei = p.bending_stiffness_used().unwrap();
    println!("shipped table: flex number {f:.4} cm (uniform {f0:.4} cm), pole.EI {ei:.1} N m2");
    // The sail piece stiffens the middle more than the tip taper softens the top: stiffer than uniform.
    assert!(f < f0, "{f} vs {f0}");
    // EI at mid-length: 1.08 × (the wall 1.06 t) section of the middle.
    let mid = VaultParams {
        pole_thickness: 1.06 * p.pole_thickness,
        ..VaultParams::default()
    }
    .section()
    .ei()
        * 1.08;
    assert!((ei / mid - 1.0).abs() < 1e-12, "{ei} vs {mid}");
    // Calibrated to a flex number, the table is scaled as a whole.
    let q = by_flex(&p, 16.0);
    assert!((q.flex_number_for(q.pole_modulus().unwrap()).unwrap() - 16.0).abs() < 1e-8);
}

#[test]
fn a_profile_table_is_refused_with_a_taper_without_a_table_or_with_a_wall_beyond_the_radius() {
    let p = on_table(&VaultParams::default(), &shipped_table().stations());
    p.validate().unwrap();
    let name_of = |q: VaultParams| match q.validate() {
        Err(VaultError::InvalidParameter { name, msg }) => (name, msg),
        other => panic!("{other:?}"),
    };
    for (q, want) in [
        (
            VaultParams {
                pole_radius_tip_ratio: 0.9,
                ..p.clone()
            },
            "pole.radiusTipRatio",
        ),
        (
            VaultParams {
                pole_thickness_tip_ratio: 0.9,
                ..p.clone()
            },
            "pole.thicknessTipRatio",
        ),
        (
            VaultParams {
                pole_stiffness_bump: 0.2,
                ..p.clone()
            },
            "pole.stiffnessBump",
        ),
    ] {
        let (name, msg) = name_of(q);
        assert_eq!(name, want);
        assert!(
            msg.contains("replaces the standard taper and bump"),
            "{msg}"
        );
    }
    let (name, msg) = name_of(VaultParams {
        pole_profile_table: None,
        ..p.clone()
    });
    assert_eq!(name, "pole.profile");
    assert!(msg.contains("no profile table is given"), "{msg}");
    // A wall of 0.021 m × 0.3 over a radius of 0.021 m × 0.5 at the tip: thicker than the radius there.
    let thick = on_table(
        &VaultParams {
            pole_thickness: 0.0063,
            ..VaultParams::default()
        },
        &[[0.0, 1.0, 1.0, 1.0], [1.0, 0.25, 1.0, 1.0]],
    );
    let (name, msg) = name_of(thick);
    assert_eq!(name, "pole.profile");
    assert!(
        msg.contains("station u = 1") && msg.contains("thicker than"),
        "{msg}"
    );
    // The continuum needs it hollow: equal wall and radius are refused there, taken by the beam.
    let solid = on_table(
        &VaultParams {
            pole_thickness: 0.0105,
            ..VaultParams::default()
        },
        &[[0.0, 1.0, 1.0, 1.0], [1.0, 0.5, 1.0, 1.0]],
    );
    solid.validate().unwrap();
    let (name, msg) = name_of(VaultParams {
        pole_model: PoleModel::Continuum,
        ..solid
    });
    assert_eq!(name, "pole.profile");
    assert!(msg.contains("hollow section"), "{msg}");
    // With the standard profile a table given is ignored.
    let ignored = VaultParams {
        pole_profile: ProfileSource::Standard,
        ..p.clone()
    };
    assert_eq!(
        ignored.flex_number().unwrap(),
        VaultParams::default().flex_number().unwrap()
    );
}

#[test]
fn a_vault_on_the_shipped_profile_table_closes_its_energy_balance_and_continues_from_its_state() {
    let p = on_table(&VaultParams::default(), &shipped_table().stations());
    let o = vault(p.clone());
    println!(
        "shipped table: h_max {:.4} m at x {:.4} m (valid {}), release {:.4} s, residual {:.2} J",
        o.h_max, o.x_at_h_max, o.valid, o.release_time, o.e_residual
    );
    assert!(o.released && o.h_max > 3.0, "{o:?}");
    // The table travels in the vault's state: a vault deserialized from it (its parameters, the table among
    // them, come from the state) goes on exactly as the original.
    let mut a = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
    a.advance(0.3, &mut |_, _| {}).unwrap();
    let mut bytes = vec![];
    a.serialize(&mut bytes);
    let mut b = Vault::deserialize(&bytes, ReferenceVault::builtin()).unwrap();
    a.advance(0.6, &mut |_, _| {}).unwrap();
    b.advance(0.6, &mut |_, _| {}).unwrap();
    assert_eq!(a.outputs(), b.outputs());
    assert_eq!(b.params().pole_profile_table, p.pole_profile_table);
}
