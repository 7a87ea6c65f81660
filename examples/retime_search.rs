//! The search behind `resources/retimed_vault.csv`: the paper's keyframe postures, re-timed (and the extension
//! cut short) so that the vault runs in real time.
//!
//! `cargo run --release --example retime_search -- MODE [X...] [name=value...] [vary=name:lo:hi:step...]`,
//! MODE one of eval, trace, search, sweep, csv
//!
//! X is the parameter vector (default `40 50 6 1 1.1 1 0`, near the paper's timing;
//! `40 50 6 1.2 1.1 0.65 -30` gives the committed `resources/retimed_vault.csv`):
//! `phi_drive phi_swing s_end gamma release_height hold swing`
//! - `phi_drive`, `phi_swing` (deg): the φ keys of the drive and swing postures (take-off stays at 30°,
//!   maximum bend at the 60° switch);
//! - `s_end` (0–6): how far along the paper's second-part posture path (max_bend = 0, rockback_start = 1,
//!   rockback = 2, extension = 3, inversion = 4, pull_turn = 5, release = 6) the vaulter goes before the
//!   release; the last keyframe is the posture at `s_end`, the joint angles interpolated linearly between the
//!   two neighbouring paper keyframes and rounded to whole degrees;
//! - `gamma`: where on the way each posture is reached: the keyframe at path position s gets the h_m,rel
//!   fraction (s / s_end)^gamma of the second part (gamma > 1: the rock-back comes late);
//! - `release_height`: `control.releaseHeight` used for the run (the committed set is searched at the
//!   parameter's default, 1.1);
//! - `hold` (0–1): the fraction of the h_m,rel way at which the last posture is reached (then held to the
//!   release; 1: no hold);
//! - `swing` (deg): θ1 added at swing and max_bend (half of it at drive and rockback_start): the body swung
//!   back under the pole about the hands (< 0).
//!
//! `eval` prints the timing, the vertical speed at release, the connector work and h_max; `trace` also the
//! state every 50 ms; `search` runs a coordinate search from X; `sweep` runs the 16-point stiffness sweep
//! E = 30…45 GPa; `csv` prints the keyframe lines. The search's cost: squared distances outside the bands
//! max bend 0.4–0.5 s, pole straight (chord shortening < 1 %) 1.0–1.1 s, release 1.2–1.4 s, vertical speed at
//! release 1.5–3.5 m/s and connector work 0.3–1.5 kJ (the last two are this search's estimates, not published
//! ranges). `RETIME_FIX_RELEASE=1` keeps `release_height` at its start value; `RETIME_KIN_POLE=J` penalises
//! a pole kinetic energy above J while the pole is held (the straightened pole stopping the mass).
//!
//! The scenario. After X, `name=value` arguments set any vault parameter (as the vault example's keys:
//! `vaulter.plantLoss=0.18 vaulter.maxPower=1500 pole.length=4.4 pole.E=33e9`, angles in rad), and
//! `vary=name:lo:hi:step` adds the parameter to the searched vector (from its `name=value` or default, first
//! step `step`, kept in [lo, hi]); `control.releaseHeight` is the X entry unless a `control.releaseHeight=`
//! or `vary=control.releaseHeight:…` argument sets it. `RETIME_FIX_KEYS=1` keeps X
//! and searches the scenario only; `RETIME_ROUNDS=n` (default 6) the number of step-shrinking rounds;
//! `RETIME_COMM=s` the communication step (default 1 ms: the pole-straight time is sampled at it). Costs
//! added on request: `RETIME_VALID=1` a valid trial (x at h_max 0–0.8 m) and an energy balance within 1 % of
//! the take-off kinetic energy; `RETIME_BEND=1` a chord shortening of 0.27–0.33; `RETIME_TREND=1` h_max
//! rising by ≥ 1 cm from 95 to 100 and from 100 to 105 % of the pole's modulus, `RETIME_TREND=2` also from
//! 90 to 95 and 105 to 110 %. In a scenario `sweep` runs pole.E from 80 to 120 % of the scenario's modulus
//! in 2.5 % steps (pole.E given, whatever `pole.stiffnessFrom` said). `resources/realtime_vault.csv` (its
//! header has the command) is `csv 32.5 59 6 2.1 1.17 0.63 -40` for the scenario
//! `vaulter.plantLoss=0.18 vaulter.maxPower=1500 pole.E=33e9 pole.length=4.4`.

use polevault::vault::{Outputs, ReferenceVault, Vault, VaultParams};

/// The paper's keyframes (resources/reference_vault.csv), whole degrees.
const PAPER: [(&str, [f64; 6]); 10] = [
    ("takeoff", [163., 0., 1., 0., 9., -36.]),
    ("drive", [162., -2., 5., 0., 29., -51.]),
    ("swing", [160., -9., 21., 0., 55., -45.]),
    ("max_bend", [158., -11., 33., 0., 75., -44.]),
    ("rockback_start", [161., -12., 92., 6., 114., -55.]),
    ("rockback", [192., 0., 147., 7., 70., -57.]),
    ("extension", [240., -3., 146., 5., 36., -22.]),
    ("inversion", [284., -33., 148., 0., 18., -7.]),
    ("pull_turn", [313., -36., 117., 0., 20., -10.]),
    ("release", [333., -17., 56., 6., 29., -13.]),
];

const DEFAULT_X: [f64; 7] = [40.0, 50.0, 6.0, 1.0, 1.1, 1.0, 0.0];

fn posture_at(s: f64) -> [f64; 6] {
    let i = (s.floor() as usize).min(5);
    let f = s - i as f64;
    let a = PAPER[3 + i].1;
    let b = PAPER[3 + i + 1].1;
    let mut out = [0.0; 6];
    for k in 0..6 {
        out[k] = (a[k] + f * (b[k] - a[k])).round();
    }
    out
}

fn keyframes(x: &[f64]) -> String {
    let (phi_d, phi_s, s_end, gamma) = (x[0], x[1], x[2].clamp(1.0, 6.0), x[3]);
    let mut out = String::from(
        "name,phi_deg,hrel,theta1_deg,theta2_deg,theta3_deg,theta4_deg,theta5_deg,theta6_deg\n",
    );
    let line = |name: &str, phi: Option<f64>, hrel: Option<f64>, a: [f64; 6]| {
        let f = |v: Option<f64>, d: usize| v.map_or("-".to_string(), |v| format!("{v:.d$}"));
        format!(
            "{name},{},{},{},{},{},{},{},{}\n",
            f(phi, 1),
            f(hrel, 3),
            a[0],
            a[1],
            a[2],
            a[3],
            a[4],
            a[5]
        )
    };
    let (h0, h1) = (0.58, 1.22);
    let hold = x[5].clamp(0.05, 1.0);
    let hrel = |s: f64| h0 + (h1 - h0) * hold * (s / s_end).powf(gamma);
    // the body swung back under the pole (the forearm angle θ1 lowered) in the first part
    let swung = |k: usize, w: f64| {
        let mut a = PAPER[k].1;
        a[0] = (a[0] + w * x[6]).round();
        a
    };
    out += &line("takeoff", Some(30.0), None, PAPER[0].1);
    out += &line("drive", Some(phi_d), None, swung(1, 0.5));
    out += &line("swing", Some(phi_s), None, swung(2, 1.0));
    out += &line("max_bend", Some(60.0), Some(h0), swung(3, 1.0));
    let mut k = 1;
    while (k as f64) < s_end - 1e-9 {
        let a = if k == 1 {
            swung(4, 0.5)
        } else {
            PAPER[3 + k].1
        };
        out += &line(PAPER[3 + k].0, None, Some(hrel(k as f64)), a);
        k += 1;
    }
    if hold < 1.0 {
        out += &line("hold", None, Some(hrel(s_end)), posture_at(s_end));
    }
    out += &line("release", None, Some(h1), posture_at(s_end));
    out
}

#[derive(Debug, Clone, Copy)]
struct Metrics {
    t_bend: f64,
    t_straight: f64,
    t_release: f64,
    vz: f64,
    work: f64,
    h_max: f64,
    x_at: f64,
    valid: bool,
    shortening: f64,
    f_max: f64,
    kin_pole_max: f64,
    /// Largest |energy residual| over the run over the mass's take-off kinetic energy.
    residual: f64,
    /// The base modulus the pole was built with (pole.E, or calibrated to pole.flexTarget).
    modulus: f64,
    /// Largest muscle power (W).
    power: f64,
    /// Whether the pole was released (before: `t_release` −1, `vz` 0).
    released: bool,
}

static TRACE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// A scenario parameter (`name=value` on the command line, or searched with `vary=name:lo:hi:step`).
#[derive(Debug, Clone)]
struct Scenario {
    name: String,
    value: f64,
    /// Searched within [lo, hi] with the first step `step` (None: fixed).
    range: Option<(f64, f64, f64)>,
}

/// The parameter set of a run: the defaults, `control.releaseHeight` from the keyframe vector, then the
/// scenario parameters by name (pole.E from `e` when given: the stiffness sweep).
fn params(x: &[f64], sc: &[Scenario], e: Option<f64>) -> Option<VaultParams> {
    let mut p = VaultParams {
        control_release_height: x[4],
        ..VaultParams::default()
    };
    for s in sc {
        p.set_by_name(&s.name, &format!("{}", s.value)).ok()?;
    }
    if let Some(e) = e {
        p.set_by_name("pole.stiffnessFrom", "youngsModulus").ok()?;
        p.pole_e = e;
    }
    p.validate().ok()?;
    Some(p)
}

fn run(x: &[f64], sc: &[Scenario], e: Option<f64>) -> Option<Metrics> {
    let reference = ReferenceVault::parse(&keyframes(x)).ok()?;
    let p = params(x, sc, e)?;
    let modulus = p.pole_modulus().ok()?;
    let ke0 = 0.5 * p.vaulter_mass * p.vaulter_takeoff_speed.powi(2);
    let mut v = Vault::new(p, reference).ok()?;
    let mut hist = vec![];
    let mut f_max: f64 = 0.0;
    let mut kin_pole_max: f64 = 0.0;
    let mut residual: f64 = 0.0;
    let mut last: Outputs = v.outputs().clone();
    // RETIME_COMM: the communication step (s, default 1 ms; the vault example and the FMU use 10 ms)
    let comm: f64 = std::env::var("RETIME_COMM")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1e-3);
    for k in 1..=(3.0 / comm).round() as usize {
        v.advance(k as f64 * comm, &mut |_, _| {}).ok()?;
        let o = v.outputs();
        hist.push((o.time, o.chord_shortening, o.released));
        f_max = f_max.max(o.connector_fx.hypot(o.connector_fy));
        residual = residual.max(o.e_residual.abs());
        if !o.released && o.time > 0.1 {
            kin_pole_max = kin_pole_max.max(o.e_kin_pole);
        }
        if TRACE.load(std::sync::atomic::Ordering::Relaxed)
            && k % ((0.05 / comm).round() as usize).max(1) == 0
        {
            println!(
                "t {:.3} phase {} mass ({:.3}, {:.3}) v ({:.3}, {:.3}) cs {:.3} phi {:.1} hrel {:.3} rel ({:.3}, {:.3}) F ({:.0}, {:.0}) strain {:.0} kin_pole {:.0} work {:.0} P {:.0}",
                o.time, o.phase, o.mass_x, o.mass_y, o.mass_vx, o.mass_vy, o.chord_shortening,
                o.chord_angle.to_degrees(), o.h_rel, o.x_rel, o.y_rel, o.connector_fx, o.connector_fy, o.e_strain,
                o.e_kin_pole, o.w_connector, o.vaulter_max_muscle_power
            );
        }
        last = o.clone();
        if v.finished() {
            break;
        }
    }
    let o = last;
    // the pole is straight again: the chord shortening back under 1 % after the maximum bend
    let t_straight = hist
        .iter()
        .find(|h| h.0 > o.time_max_chord_shortening && !h.2 && h.1 < 0.01)
        .map_or(f64::NAN, |h| h.0);
    Some(Metrics {
        t_bend: o.time_max_chord_shortening,
        t_straight,
        t_release: o.release_time,
        vz: o.release_vy,
        released: o.released,
        work: o.w_connector,
        h_max: o.h_max,
        x_at: o.x_at_h_max,
        valid: o.valid,
        shortening: o.max_chord_shortening,
        f_max,
        kin_pole_max,
        residual: residual / ke0,
        modulus,
        power: o.vaulter_max_muscle_power,
    })
}

fn band(v: f64, lo: f64, hi: f64, scale: f64) -> f64 {
    if v.is_nan() {
        return 100.0;
    }
    let d = if v < lo {
        lo - v
    } else if v > hi {
        v - hi
    } else {
        0.0
    };
    // inside: a small pull to the middle
    let mid = 0.5 * (lo + hi);
    (d / scale).powi(2) * 100.0 + 0.01 * ((v - mid) / (hi - lo)).powi(2)
}

/// The bands: max bend 0.4–0.5 s, pole straight 1.0–1.1 s, release 1.2–1.4 s, vertical speed at release
/// 1.5–3.5 m/s, connector work 0.3–1.5 kJ; with `RETIME_VALID=1` also a valid trial (x at h_max 0–0.8 m) and
/// an energy balance within 1 % of the take-off kinetic energy.
/// Without a release the release time is −1 and the speed 0 (the committed retimed search's cost); with
/// `RETIME_VALID=1` both count as missing (100 each).
fn cost(m: &Metrics) -> f64 {
    let valid_mode = std::env::var_os("RETIME_VALID").is_some();
    let (t_release, vz) = if valid_mode && !m.released {
        (f64::NAN, f64::NAN)
    } else {
        (m.t_release, m.vz)
    };
    let mut c = band(m.t_bend, 0.4, 0.5, 0.05)
        + band(m.t_straight, 1.0, 1.1, 0.05)
        + band(t_release, 1.2, 1.4, 0.05)
        + band(vz, 1.5, 3.5, 0.5)
        + band(m.work, 300.0, 1500.0, 200.0)
        + band(m.kin_pole_max, 0.0, KIN_POLE_LIMIT.with(|k| *k), 100.0);
    if valid_mode {
        c += band(m.x_at, 0.0, 0.8, 0.2) + band(m.residual, 0.0, 0.01, 0.005);
    }
    c
}

/// `RETIME_BEND=1`: the largest chord shortening in the band of real vaults, 0.27–0.33. `RETIME_TREND=1`:
/// the paper's stiffness trend at the candidate, h_max rising by at least 1 cm from 95 % to 100 % and from
/// 100 % to 105 % of its modulus (two more vaults per candidate; `RETIME_TREND=2` also 90 → 95 % and
/// 105 → 110 %).
fn trend_cost(x: &[f64], sc: &[Scenario], m: &Metrics) -> f64 {
    let mut c = 0.0;
    if std::env::var_os("RETIME_BEND").is_some() {
        c += band(m.shortening, 0.27, 0.33, 0.03);
    }
    if std::env::var_os("RETIME_TREND").is_some() {
        let h = |f: f64| run(x, sc, Some(f * m.modulus)).map_or(f64::NAN, |m| m.h_max);
        let (h95, h105) = (h(0.95), h(1.05));
        c += band(m.h_max - h95, 0.01, 1e9, 0.02) + band(h105 - m.h_max, 0.01, 1e9, 0.02);
        // RETIME_TREND=2: also from 90 % to 95 % and from 105 % to 110 % (four more vaults)
        if std::env::var("RETIME_TREND").as_deref() == Ok("2") {
            c += band(h95 - h(0.90), 0.01, 1e9, 0.02) + band(h(1.10) - h105, 0.01, 1e9, 0.02);
        }
    }
    c
}

thread_local! {
    /// RETIME_KIN_POLE: the largest kinetic energy of the pole (J) while held, above which a candidate is
    /// penalised (the pole hitting the mass or the mass the straightened pole); default: no limit.
    static KIN_POLE_LIMIT: f64 = std::env::var("RETIME_KIN_POLE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1e9);
}

fn scenario_text(sc: &[Scenario]) -> String {
    sc.iter()
        .map(|s| format!("{}={}", s.name, s.value))
        .collect::<Vec<_>>()
        .join(" ")
}

fn show(x: &[f64], sc: &[Scenario], m: &Option<Metrics>) {
    match m {
        Some(m) => println!(
            "x {:?} {}: bend {:.3} s ({:.3}), straight {:.3} s, release {:.3} s, vz {:.2} m/s, work {:.0} J, \
             h_max {:.3} at x {:.3} ({}), F_max {:.0} N, P_max {:.0} W, pole KE max {:.0} J, |residual| {:.4} \
             of KE0, E {:.2} GPa, cost {:.4}",
            x, scenario_text(sc), m.t_bend, m.shortening, m.t_straight,
            if m.released { m.t_release } else { f64::NAN },
            if m.released { m.vz } else { f64::NAN },
            m.work, m.h_max,
            m.x_at, m.valid, m.f_max, m.power, m.kin_pole_max, m.residual, m.modulus / 1e9, cost(m)
        ),
        None => println!("x {x:?} {}: failed", scenario_text(sc)),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mode = args.first().map(String::as_str).unwrap_or("eval");
    let mut x: Vec<f64> = DEFAULT_X.to_vec();
    let mut sc: Vec<Scenario> = vec![];
    let mut i = 0;
    for a in args.iter().skip(1) {
        if let Some(v) = a.strip_prefix("vary=") {
            // vary=name:lo:hi:step, the start value from an earlier name=value or the parameter's default
            let f: Vec<&str> = v.split(':').collect();
            assert_eq!(f.len(), 4, "vary=name:lo:hi:step");
            let num = |s: &str| s.parse::<f64>().expect("number");
            let range = Some((num(f[1]), num(f[2]), num(f[3])));
            match sc.iter_mut().find(|s| s.name == f[0]) {
                Some(s) => s.range = range,
                None => {
                    let info = VaultParams::info(f[0]).expect("a parameter name");
                    sc.push(Scenario {
                        name: f[0].to_string(),
                        value: (info.get)(&VaultParams::default()),
                        range,
                    })
                }
            }
        } else if let Some((k, v)) = a.split_once('=') {
            let value = v.parse::<f64>().unwrap_or_else(|_| {
                // an enumeration item (pole.stiffnessFrom=flexNumber): its number
                let mut p = VaultParams::default();
                p.set_by_name(k, v).expect("a parameter and value");
                (VaultParams::info(k).unwrap().get)(&p)
            });
            match sc.iter_mut().find(|s| s.name == k) {
                Some(s) => s.value = value,
                None => sc.push(Scenario {
                    name: k.to_string(),
                    value,
                    range: None,
                }),
            }
        } else {
            x[i] = a.parse().expect("number");
            i += 1;
        }
    }
    match mode {
        "csv" => print!("{}", keyframes(&x)),
        "eval" => show(&x, &sc, &run(&x, &sc, None)),
        "trace" => {
            TRACE.store(true, std::sync::atomic::Ordering::Relaxed);
            show(&x, &sc, &run(&x, &sc, None))
        }
        "sweep" => {
            // E = 30…45 GPa on the default pole; on another scenario 80…120 % of its modulus in 2.5 % steps
            let e0 = run(&x, &sc, None).map(|m| m.modulus);
            let es: Vec<f64> = match (sc.is_empty(), e0) {
                (true, _) => (0..16).map(|k| 30e9 + k as f64 * 1e9).collect(),
                (false, Some(e0)) => (0..17).map(|k| e0 * (0.8 + 0.025 * k as f64)).collect(),
                (false, None) => vec![],
            };
            for e in es {
                let m = run(&x, &sc, Some(e));
                print!("E {:.2} GPa: ", e / 1e9);
                show(&x, &sc, &m);
            }
        }
        "search" => {
            let lo = [31.0, 35.0, 2.0, 0.3, 0.9, 0.3, -60.0];
            let hi = [58.0, 59.0, 6.0, 4.0, 1.5, 1.0, 20.0];
            let mut step = [6.0, 4.0, 1.0, 0.5, 0.05, 0.1, 10.0];
            // RETIME_FIX_RELEASE=1: keep control.releaseHeight at the start value
            let (mut lo, mut hi) = (lo, hi);
            if std::env::var_os("RETIME_FIX_RELEASE").is_some() {
                (lo[4], hi[4]) = (x[4], x[4]);
            }
            // RETIME_FIX_KEYS=1: keep every keyframe parameter, search only the scenario
            if std::env::var_os("RETIME_FIX_KEYS").is_some() {
                lo.copy_from_slice(&x);
                hi.copy_from_slice(&x);
            }
            let mut sstep: Vec<f64> = sc.iter().map(|s| s.range.map_or(0.0, |r| r.2)).collect();
            let rounds: usize = std::env::var("RETIME_ROUNDS")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(6);
            let c = |x: &[f64], sc: &[Scenario]| match run(x, sc, None) {
                None => 1e9,
                Some(m) => cost(&m) + trend_cost(x, sc, &m),
            };
            let mut best = c(&x, &sc);
            show(&x, &sc, &run(&x, &sc, None));
            for _round in 0..rounds {
                for i in 0..x.len() + sc.len() {
                    if i < x.len() && lo[i] == hi[i] {
                        continue;
                    }
                    if i >= x.len() && sc[i - x.len()].range.is_none() {
                        continue;
                    }
                    for dir in [1.0, -1.0] {
                        let (mut y, mut sy) = (x.clone(), sc.clone());
                        if i < x.len() {
                            y[i] = (y[i] + dir * step[i]).clamp(lo[i], hi[i]);
                        } else {
                            let s = &mut sy[i - x.len()];
                            let (l, h, _) = s.range.unwrap();
                            s.value = (s.value + dir * sstep[i - x.len()]).clamp(l, h);
                        }
                        if y[1] <= y[0] + 1.0 {
                            continue;
                        }
                        let cy = c(&y, &sy);
                        if cy < best {
                            best = cy;
                            (x, sc) = (y, sy);
                            show(&x, &sc, &run(&x, &sc, None));
                            break;
                        }
                    }
                }
                for s in step.iter_mut().chain(sstep.iter_mut()) {
                    *s *= 0.6;
                }
            }
            println!("best cost {best}");
            show(&x, &sc, &run(&x, &sc, None));
        }
        _ => eprintln!("modes: eval, trace, search, sweep, csv"),
    }
}
