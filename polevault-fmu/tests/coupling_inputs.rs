//! The input semantics of external mode through the FMU instance, as a master drives it.

use fmi2::{Logger, StateSlot, Status, CO_SIMULATION};
use polevault_fmu::{by_name, Instance, PoleVault, GUID};

type StateHandle = Box<fmi2::Snapshot<PoleVault>>;
use std::sync::{Arc, Mutex};

#[derive(Clone, Default)]
struct Rec(Arc<Mutex<Vec<String>>>);
impl Logger for Rec {
    fn log(&self, _s: Status, _c: &str, m: &str) {
        self.0.lock().unwrap().push(m.to_owned());
    }
}

fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

struct Fmu {
    i: Instance,
    rec: Rec,
}

impl Fmu {
    fn new(external: bool, params: &[(&str, f64)], rel0: Option<[f64; 2]>) -> Fmu {
        let rec = Rec::default();
        let mut i = Instance::instantiate(
            fmi2::Instantiate {
                name: Some("coupling"),
                fmu_type: CO_SIMULATION,
                guid: Some(GUID),
                resource_location: None,
                logging_on: false,
            },
            Some(Box::new(rec.clone())),
        )
        .unwrap();
        if external {
            assert_eq!(
                i.set_integer(Ok(&[vr("vaulter.motionSource")]), Ok(&[2])),
                Status::Ok
            );
        }
        for (n, x) in params {
            assert_eq!(i.set_real(Ok(&[vr(n)]), Ok(&[*x])), Status::Ok);
        }
        assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 2.5), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        if let Some(r) = rel0 {
            assert_eq!(
                i.set_real(Ok(&[vr("input.xRel"), vr("input.yRel")]), Ok(&r)),
                Status::Ok
            );
        }
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        Fmu { i, rec }
    }
    fn last(&self) -> String {
        self.rec
            .0
            .lock()
            .unwrap()
            .last()
            .cloned()
            .unwrap_or_default()
    }
    fn reals(&mut self, names: &[&str]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
        let mut v = vec![0.0; vrs.len()];
        assert_eq!(self.i.get_real(Ok(&vrs), Ok(&mut v)), Status::Ok);
        v
    }
    fn released(&mut self) -> bool {
        let mut b = [0];
        assert_eq!(
            self.i.get_boolean(Ok(&[vr("vault.released")]), Ok(&mut b)),
            Status::Ok
        );
        b[0] != 0
    }
    fn set_pos(&mut self, u: [f64; 2]) {
        assert_eq!(
            self.i
                .set_real(Ok(&[vr("input.xRel"), vr("input.yRel")]), Ok(&u)),
            Status::Ok
        );
    }
    fn set_der(&mut self, du: [f64; 2]) {
        assert_eq!(
            self.i.set_real_input_derivatives(
                Ok(&[vr("input.xRel"), vr("input.yRel")]),
                Ok(&[1, 1]),
                Ok(&du)
            ),
            Status::Ok
        );
    }
    fn set_der2(&mut self, ddu: [f64; 2]) {
        assert_eq!(
            self.i.set_real_input_derivatives(
                Ok(&[vr("input.xRel"), vr("input.yRel")]),
                Ok(&[2, 2]),
                Ok(&ddu)
            ),
            Status::Ok
        );
    }
    fn release(&mut self) {
        assert_eq!(
            self.i.set_boolean(Ok(&[vr("input.release")]), Ok(&[1])),
            Status::Ok
        );
    }
    fn step(&mut self, t: f64, h: f64) -> Status {
        self.i.do_step(t, h, false)
    }
    fn save(&mut self) -> StateHandle {
        let mut s = None;
        assert_eq!(self.i.get_fmu_state(Ok(StateSlot::New(&mut s))), Status::Ok);
        s.expect("a state")
    }
}

/// The built-in vault's enforced relative position, recorded every 0.1 ms up to the release.
struct Signal {
    dt: f64,
    x: Vec<[f64; 2]>,
}

impl Signal {
    fn record() -> Signal {
        let dt = 1e-4;
        let mut f = Fmu::new(false, &[], None);
        let mut x = vec![];
        let mut k = 0;
        loop {
            if f.released() {
                break;
            }
            let o = f.reals(&["vaulter.xRel", "vaulter.yRel"]);
            x.push([o[0], o[1]]);
            assert_eq!(f.step(k as f64 * dt, dt), Status::Ok);
            k += 1;
        }
        Signal { dt, x }
    }
    /// The signal smoothed by a Gaussian of standard deviation `sigma` (s), the ends held.
    fn smoothed(&self, sigma: f64) -> Signal {
        let r = (4.0 * sigma / self.dt).ceil() as i64;
        let w: Vec<f64> = (-r..=r)
            .map(|j| (-0.5 * (j as f64 * self.dt / sigma).powi(2)).exp())
            .collect();
        let sum: f64 = w.iter().sum();
        let n = self.x.len() as i64;
        let x = (0..n)
            .map(|k| {
                let mut acc = [0.0; 2];
                for (j, wj) in (-r..=r).zip(&w) {
                    let s = self.x[(k + j).clamp(0, n - 1) as usize];
                    acc[0] += wj * s[0] / sum;
                    acc[1] += wj * s[1] / sum;
                }
                acc
            })
            .collect();
        Signal { dt: self.dt, x }
    }
    fn at(&self, t: f64) -> [f64; 2] {
        let s = (t / self.dt).clamp(0.0, (self.x.len() - 1) as f64);
        let k = (s.floor() as usize).min(self.x.len() - 2);
        let w = s - k as f64;
        let (a, b) = (self.x[k], self.x[k + 1]);
        [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1])]
    }
    fn der(&self, t: f64) -> [f64; 2] {
        let e = self.dt;
        let (a, b) = (self.at(t - e), self.at(t + e));
        [(b[0] - a[0]) / (2.0 * e), (b[1] - a[1]) / (2.0 * e)]
    }
    fn der2(&self, t: f64) -> [f64; 2] {
        let e = 10.0 * self.dt;
        let (a, b, c) = (self.at(t - e), self.at(t), self.at(t + e));
        [
            (a[0] - 2.0 * b[0] + c[0]) / (e * e),
            (a[1] - 2.0 * b[1] + c[1]) / (e * e),
        ]
    }
}

/// Replays the signal at communication step h (with or without input derivatives), releasing at t_rel.
/// Replays with input derivatives up to `order` (0: values only).
fn replay(sig: &Signal, h: f64, order: u8, t_rel: f64) -> (f64, f64, usize) {
    replay_with(sig, h, order, t_rel, &[])
}

fn replay_with(
    sig: &Signal,
    h: f64,
    order: u8,
    t_rel: f64,
    params: &[(&str, f64)],
) -> (f64, f64, usize) {
    let mut f = Fmu::new(true, params, Some(sig.at(0.0)));
    let n = (2.0 / h).round() as usize;
    let mut discards = 0;
    for k in 0..n {
        let t = k as f64 * h;
        if t < t_rel - 1e-9 {
            f.set_pos(sig.at(t));
            if order >= 1 {
                f.set_der(sig.der(t));
            }
            if order >= 2 {
                f.set_der2(sig.der2(t));
            }
        } else {
            f.release();
        }
        let st = f.step(t, h);
        if st != Status::Ok {
            discards += 1;
            println!("h {h}: step at {t} {st:?}: {}", f.last());
            return (f64::NAN, f64::NAN, discards);
        }
    }
    let o = f.reals(&["vault.hMax", "vault.xAtHMax"]);
    (o[0], o[1], discards)
}

fn restore(f: &mut Fmu, s: &StateHandle) {
    assert_eq!(f.i.set_fmu_state(Ok(s)), Status::Ok);
}

/// A smooth driver replayed at every communication step gives the same vault. The driver: the built-in vault's
/// enforced relative motion, smoothed by a Gaussian of 30 ms (its accelerations stay below 120 m/s², against
/// 650 m/s² in the raw signal's pull-turn 5 ms before the release), released at 0.69 s (a communication point
/// of every step size); given as values only, with first derivatives, or with first and second derivatives.
/// Measured (h_max in m, `cargo test --release --test coupling_inputs -- --nocapture`):
///
/// | step | 0.5 ms | 1 ms | 2 ms | 5 ms | 10 ms |
/// |---|---|---|---|---|---|
/// | smoothed, values only | 7.4274 | 7.4274 | 7.4274 | 7.4273 | 7.4300 |
/// | smoothed, derivatives of order 1 | 7.4274 | 7.4274 | 7.4276 | 7.4282 | 7.4388 |
/// | smoothed, derivatives of orders 1 and 2 | 7.4274 | 7.4274 | 7.4274 | 7.4275 | 7.4308 |
/// | raw, values only | 7.5137 | 7.5142 | 7.5058 | 7.4538 | 7.4129 |
/// | raw, derivatives of order 1 | 7.5134 | 7.5132 | 7.5132 | 7.4968 | 7.4944 |
///
/// With first derivatives only the FMU follows the master's line u_c + u′_c (t − t_c) (the standard's
/// meaning), which trails a curving driver by u″h²/2 per step: within 1 cm up to 5 ms. The raw signal's last
/// 10 ms before the release (the pull-turn: 8.3 → 12.9 m/s in 10 ms) cannot be followed from samples 5 or
/// 10 ms apart by any causal prediction; its 0.5 and 1 ms replays agree within 3 mm. Below solver.timeStep
/// (1 ms) the solver stays on its grid of 1 ms steps.
#[test]
fn a_replayed_smooth_driver_gives_the_same_vault_at_every_communication_step() {
    let raw = Signal::record();
    let smooth = raw.smoothed(0.03);
    let steps = [0.5e-3, 1e-3, 2e-3, 5e-3, 10e-3];
    // (signal, derivative order, how many of the steps are held to the tolerance, tolerance)
    let cases = [
        ("smoothed", &smooth, 0u8, 5, 0.01),
        ("smoothed", &smooth, 1, 4, 0.01),
        ("smoothed", &smooth, 2, 5, 0.01),
        ("raw", &raw, 0, 2, 0.005),
        ("raw", &raw, 1, 2, 0.005),
    ];
    for (name, sig, order, checked, tol) in cases {
        let runs: Vec<(f64, usize)> = steps
            .iter()
            .map(|&h| {
                let (hh, _, d) = replay(sig, h, order, 0.69);
                (hh, d)
            })
            .collect();
        let row: Vec<String> = runs.iter().map(|(hh, _)| format!("{hh:.4}")).collect();
        println!("{name}, derivative order {order}: {}", row.join(" | "));
        assert!(runs.iter().all(|&(_, d)| d == 0), "{runs:?}");
        let h05 = runs[0].0;
        for (h, (hh, _)) in steps.iter().zip(&runs).take(checked).skip(1) {
            assert!(
                (hh - h05).abs() < tol,
                "{name}, derivative order {order}, {h} s: h_max {hh} vs {h05} at 0.5 ms"
            );
        }
    }
    // Below the solver time step the integration is finer, and with it 0.5 and 1 ms agree.
    let p = [("solver.timeStep", 0.5e-3)];
    let (a, _, _) = replay_with(&smooth, 0.5e-3, 1, 0.69, &p);
    let (b, _, _) = replay_with(&smooth, 1e-3, 1, 0.69, &p);
    assert!((a - b).abs() < 0.002, "{a} vs {b}");
}

/// A master that restores the state and redoes a step in 2, 5 or 10 sub-steps with the same inputs gets the
/// same enforced motion (the line does not depend on how the step is split), and one that only repeats the
/// values succeeds too.
#[test]
fn a_step_redone_in_smaller_steps_with_the_same_inputs_succeeds() {
    let mut f = Fmu::new(true, &[], None);
    let u0 = f.reals(&["input.xRel", "input.yRel"]);
    for k in 0..10 {
        assert_eq!(f.step(k as f64 * 0.01, 0.01), Status::Ok, "{}", f.last());
    }
    let t = 0.1;
    // A new line: 2 cm off the held posture, moving at 1 m/s.
    let (u, du) = ([u0[0] + 0.02, u0[1]], [1.0, -0.5]);
    let s = f.save();
    f.set_pos(u);
    f.set_der(du);
    assert_eq!(f.step(t, 0.01), Status::Ok, "{}", f.last());
    let whole = f.reals(&["vaulter.xRel", "vaulter.yRel", "mass.x", "mass.y"]);
    for n in [2, 5, 10] {
        for repeat_values in [false, true] {
            restore(&mut f, &s);
            let h = 0.01 / n as f64;
            for j in 0..n {
                let tj = t + j as f64 * h;
                if j == 0 || repeat_values {
                    // The same line, given again at each sub-step (or only at its start).
                    f.set_pos([u[0] + du[0] * (tj - t), u[1] + du[1] * (tj - t)]);
                    f.set_der(du);
                }
                assert_eq!(f.step(tj, h), Status::Ok, "{n} sub-steps: {}", f.last());
            }
            let split = f.reals(&["vaulter.xRel", "vaulter.yRel", "mass.x", "mass.y"]);
            for k in 0..2 {
                assert!(
                    (split[k] - whole[k]).abs() < 1e-12,
                    "{n}: {split:?} vs {whole:?}"
                );
            }
            // The mechanics only differ by the finer integration.
            for k in 2..4 {
                assert!(
                    (split[k] - whole[k]).abs() < 1e-4,
                    "{n}: {split:?} vs {whole:?}"
                );
            }
        }
        // Values only (no derivative): the first sub-step extrapolates, the next hold; it succeeds.
        let mut g = Fmu::new(true, &[], None);
        for k in 0..10 {
            assert_eq!(g.step(k as f64 * 0.01, 0.01), Status::Ok);
        }
        let sg = g.save();
        for j in 0..n {
            g.set_pos(u);
            assert_eq!(
                g.step(t + j as f64 * 0.01 / n as f64, 0.01 / n as f64),
                Status::Ok,
                "{}",
                g.last()
            );
        }
        restore(&mut g, &sg);
    }
}

/// The limits apply to the motion the connector enforces, and the message says what to change; a discard
/// leaves the instance able to go on (fmi2Terminated false).
#[test]
fn limits_apply_to_the_enforced_motion_and_say_what_to_change() {
    let mut f = Fmu::new(true, &[], None);
    let u0 = f.reals(&["input.xRel", "input.yRel"]);
    assert_eq!(f.step(0.0, 0.01), Status::Ok);
    let s = f.save();
    let terminated = |f: &mut Fmu| {
        let mut b = 1;
        assert_eq!(
            f.i.get_boolean_status(fmi2::TERMINATED, Ok(&mut b)),
            Status::Ok
        );
        b != 0
    };
    // Too fast a line.
    f.set_der([30.0, 0.0]);
    assert_eq!(f.step(0.01, 0.01), Status::Discard);
    let m = f.last();
    assert!(
        m.contains("faster than 25 m/s") && m.contains("lower the input derivatives"),
        "{m}"
    );
    assert!(!terminated(&mut f));
    restore(&mut f, &s);
    // A line at 14 m/s is followed: from rest the transition overshoots to at most 14·4/3 = 18.7 m/s.
    f.set_der([14.0, 0.0]);
    assert_eq!(f.step(0.01, 0.01), Status::Ok, "{}", f.last());
    restore(&mut f, &s);
    // A jump of the value without derivatives: the rate estimated from the last two values is too fast.
    f.set_pos([u0[0] + 0.5, u0[1]]);
    assert_eq!(f.step(0.01, 0.01), Status::Discard);
    let m = f.last();
    assert!(
        m.contains("50.00 m/s")
            && m.contains("the change of the position inputs per communication step"),
        "{m}"
    );
    assert!(!terminated(&mut f));
    // With derivatives: the transition onto the new line would be too fast; the message says where to set it.
    restore(&mut f, &s);
    f.set_pos([u0[0] + 0.5, u0[1]]);
    f.set_der([0.0, 0.0]);
    assert_eq!(f.step(0.01, 0.01), Status::Discard);
    let m = f.last();
    assert!(
        m.contains("0.5000 m")
            && m.contains("off the motion predicted until then")
            && m.contains("change input.xRel, input.yRel and their derivatives less"),
        "{m}"
    );
    // The same jump, smaller steps: the enforced motion is the same, so is the refusal.
    restore(&mut f, &s);
    f.set_pos([u0[0] + 0.5, u0[1]]);
    f.set_der([0.0, 0.0]);
    assert_eq!(f.step(0.01, 0.001), Status::Discard);
    // A line that leaves the body's reach.
    restore(&mut f, &s);
    f.set_der([-10.0, 0.0]);
    let mut t = 0.01;
    let st = loop {
        let st = f.step(t, 0.01);
        if st != Status::Ok {
            break st;
        }
        t += 0.01;
    };
    assert_eq!(st, Status::Discard);
    assert!(
        f.last().contains("from the hands") && f.last().contains("within 3 m"),
        "{}",
        f.last()
    );
    assert!(t < 0.25, "{t}");
}

/// Derivatives of orders 1 and 2 given once hold over the following steps: the enforced motion is the master's
/// parabola, also after several steps without new inputs (the rate is taken along the parabola to each step's
/// start, so each step's sample lies on the master's own line and changes nothing).
#[test]
fn second_derivatives_given_once_hold_over_the_following_steps() {
    let mut f = Fmu::new(true, &[], None);
    for k in 0..10 {
        assert_eq!(f.step(k as f64 * 0.01, 0.01), Status::Ok, "{}", f.last());
    }
    let t = 0.1;
    let u = f.reals(&["input.xRel", "input.yRel"]);
    let (du, ddu) = ([0.5, -0.2], [20.0, -10.0]);
    f.set_der(du);
    f.set_der2(ddu);
    for k in 0..5 {
        assert_eq!(
            f.step(t + k as f64 * 0.01, 0.01),
            Status::Ok,
            "{}",
            f.last()
        );
    }
    let s = 0.05;
    let p = f.reals(&["vaulter.xRel", "vaulter.yRel"]);
    for i in 0..2 {
        let want = u[i] + du[i] * s + 0.5 * ddu[i] * s * s;
        assert!((p[i] - want).abs() < 1e-12, "{i}: {p:?} vs {want}");
    }
}

/// Communication points between the solver's grid points: a state taken there, serialized and restored in a
/// new instance continues bit for bit; irregular steps below solver.timeStep give the vault of 1 ms steps.
#[test]
fn steps_below_the_solver_step_keep_the_solver_grid_and_restore_exactly() {
    let drive = |f: &mut Fmu, t: f64| {
        let u = [-1.041 + 0.3 * t, 0.310 - 0.2 * t];
        f.set_pos(u);
        f.set_der([0.3, -0.2]);
    };
    let names: Vec<&str> = polevault_fmu::variables::real_outputs()
        .map(|(v, _)| v.name)
        .collect();
    let bits = |f: &mut Fmu| {
        f.reals(&names)
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    // 0.3 + 0.7 ms pairs vs 1 ms steps, to 0.2 s: on the grid points they agree.
    let mut a = Fmu::new(true, &[], Some([-1.041, 0.310]));
    let mut b = Fmu::new(true, &[], Some([-1.041, 0.310]));
    for k in 0..200 {
        let t = k as f64 * 1e-3;
        drive(&mut a, t);
        assert_eq!(a.step(t, 1e-3), Status::Ok);
        drive(&mut b, t);
        assert_eq!(b.step(t, 0.3e-3), Status::Ok, "{}", b.last());
        assert_eq!(b.step(t + 0.3e-3, 0.7e-3), Status::Ok, "{}", b.last());
    }
    let (ya, yb) = (
        a.reals(&["mass.x", "mass.y", "vault.hMax"]),
        b.reals(&["mass.x", "mass.y", "vault.hMax"]),
    );
    for k in 0..3 {
        assert!((ya[k] - yb[k]).abs() < 1e-9, "{ya:?} vs {yb:?}");
    }
    // A state between grid points, serialized into a new instance.
    drive(&mut b, 0.2);
    assert_eq!(b.step(0.2, 0.4e-3), Status::Ok);
    let s = b.save();
    let mut n = 0;
    assert_eq!(
        b.i.serialized_fmu_state_size(Ok(&s), Ok(&mut n)),
        Status::Ok
    );
    let mut buf = vec![0u8; n];
    assert_eq!(
        b.i.serialize_fmu_state(Ok(&s), n, Ok(Some(&mut buf))),
        Status::Ok
    );
    let mut c = Fmu::new(true, &[], Some([-1.041, 0.310]));
    let mut sc = None;
    assert_eq!(
        c.i.deserialize_fmu_state(Ok(&buf), Ok(&mut sc)),
        Status::Ok,
        "{}",
        c.last()
    );
    restore(&mut c, &sc.unwrap());
    assert_eq!(bits(&mut c), bits(&mut b));
    for f in [&mut b, &mut c] {
        let mut t = 0.2004;
        for _ in 0..20 {
            drive(f, t);
            assert_eq!(f.step(t, 0.6e-3), Status::Ok);
            t += 0.6e-3;
        }
    }
    assert_eq!(bits(&mut c), bits(&mut b));
}

/// After the release the position inputs are not used and not checked: a driver that keeps sending a posture
/// out of reach gets the vault of one that holds still, bit for bit.
#[test]
fn after_the_release_the_position_inputs_are_ignored() {
    let names: Vec<&str> = polevault_fmu::variables::real_outputs()
        .map(|(v, _)| v.name)
        .collect();
    let run = |wild: bool| {
        let mut f = Fmu::new(true, &[], None);
        for k in 0..10 {
            assert_eq!(f.step(k as f64 * 0.01, 0.01), Status::Ok);
        }
        f.release();
        assert_eq!(f.step(0.1, 0.01), Status::Ok);
        assert!(f.released());
        for k in 11..100 {
            if wild {
                f.set_pos([2.9 + k as f64 * 0.5, -3.0]);
                f.set_der([100.0, 0.0]);
            }
            assert_eq!(f.step(k as f64 * 0.01, 0.01), Status::Ok, "{}", f.last());
        }
        f.reals(&names)
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(true), run(false));
}

/// fmi2GetRealOutputDerivatives answers for every Real output: exact for the mass, 0 for the discrete ones,
/// the backward difference over the last step for the others (before the first step, forward over one
/// solver step).
#[test]
fn every_real_output_has_a_first_derivative() {
    use polevault_fmu::variables::{real_outputs, Variability};
    let vrs: Vec<u32> = real_outputs().map(|(v, _)| v.vr).collect();
    let names: Vec<&str> = real_outputs().map(|(v, _)| v.name).collect();
    let orders = vec![1; vrs.len()];
    for external in [false, true] {
        let mut f = Fmu::new(external, &[], None);
        let mut d0 = vec![0.0; vrs.len()];
        assert_eq!(
            f.i.get_real_output_derivatives(Ok(&vrs), Ok(&orders), Ok(&mut d0)),
            Status::Ok,
            "{}",
            f.last()
        );
        let y0 = f.reals(&names);
        assert_eq!(f.step(0.0, 0.001), Status::Ok);
        let y1 = f.reals(&names);
        let mut d1 = vec![0.0; vrs.len()];
        assert_eq!(
            f.i.get_real_output_derivatives(Ok(&vrs), Ok(&orders), Ok(&mut d1)),
            Status::Ok
        );
        // The exact ones: the rate is the output named beside it.
        let exact = [
            ("mass.x", "mass.vx"),
            ("mass.y", "mass.vy"),
            ("mass.vx", "mass.ax"),
            ("mass.vy", "mass.ay"),
            ("tip.x", "tip.vx"),
            ("tip.y", "tip.vy"),
            ("tip.vx", "tip.ax"),
            ("tip.vy", "tip.ay"),
            ("tip.angle", "tip.angularVelocity"),
            ("tip.angularVelocity", "tip.angularAcceleration"),
        ];
        for (k, (v, _)) in real_outputs().enumerate() {
            let fd = (y1[k] - y0[k]) / 0.001;
            if let Some((_, rate)) = exact.iter().find(|(n, _)| *n == v.name) {
                assert_eq!(d1[k].to_bits(), f.reals(&[rate])[0].to_bits(), "{}", v.name);
                continue;
            }
            match v.name {
                _ if v.variability != Variability::Continuous => {
                    assert_eq!((d0[k], d1[k]), (0.0, 0.0))
                }
                _ => {
                    // Backward difference after the step; before it the forward difference over the same step.
                    assert_eq!(d1[k], fd, "{}", v.name);
                    assert!(
                        (d0[k] - fd).abs() <= 1e-9 * (1.0 + fd.abs()),
                        "{}: {} vs {fd}",
                        v.name,
                        d0[k]
                    );
                }
            }
        }
        let mut d = [0.0];
        assert_eq!(
            f.i.get_real_output_derivatives(Ok(&[vr("mass.x")]), Ok(&[1]), Ok(&mut d)),
            Status::Ok
        );
        assert_eq!(d[0], f.reals(&["mass.vx"])[0]);
        // A restored state gives the same derivatives.
        let s = f.save();
        assert_eq!(f.step(0.001, 0.001), Status::Ok);
        restore(&mut f, &s);
        let mut d2 = vec![0.0; vrs.len()];
        assert_eq!(
            f.i.get_real_output_derivatives(Ok(&vrs), Ok(&orders), Ok(&mut d2)),
            Status::Ok
        );
        assert_eq!(d1, d2);
    }
}
