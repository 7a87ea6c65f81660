//! The external inputs' stage (`vaulter.motionSource = external`): the samples a driver hands over
//! ([`InputSample`]: a value per input with, optionally, its first and second time derivatives — the
//! polynomial u(t) = u + u′ d + u″ d²/2 of FMI's input derivatives) and the predictor ([`External`]) that
//! turns the samples into the relative motion the connector enforces, continuous in position and rate.
//! Nothing here steps the engine: the vault asks the predictor for the position at a step's end.

use super::error::VaultError;
use super::serial::Fields;

/// Largest relative position (m) an external driver may ask of the connector: the chain of Table 1 is 2.53 m
/// long.
const MAX_REL_DISTANCE: f64 = 3.0;
/// Largest relative speed (m/s) of the enforced motion: a bound on what a body can do, with room above the
/// built-in reference vault, whose pull-turn moves the mass at up to 14.7 m/s relative to the hands just before
/// the release (20.04 m/s with the stiffest pole of the Fig. 8 sweep, E = 45 GPa), so that every vault of the
/// built-in vaulter can also be driven from outside.
const MAX_REL_SPEED: f64 = 25.0;

/// Longest transition (s) onto a new input line (see [`External`]): the transition lasts one sampling interval
/// of the driver (the time between its last two samples), at most this long. 10 ms: the mismatch of a smooth
/// driver sampled at up to 10 ms (a fraction of a millimetre with the quadratic prediction) is taken up at
/// accelerations well below the driver's own.
pub const INPUT_TRANSITION_TIME: f64 = 0.01;

/// Shortest transition (s): a driver that samples faster than this is joined within this time (0.1 ms, a
/// tenth of the default solver step; the connector is enforced at the ends of solver steps only).
const MIN_TRANSITION_TIME: f64 = 1e-4;

/// Two input lines (or positions) closer than this (m, and m/s) are the same line: a master that sets the
/// value the line already has (e.g. at the sub-steps of a retry) does not start a new transition.
const SAME_LINE: f64 = 1e-12;

/// The external relative motion (vaulter.motionSource = external) and how it is enforced.
///
/// The driver gives, at a communication point t_c, a position u_c per input and, optionally, its rate u′_c
/// (fmi2SetRealInputDerivatives, order 1). The FMU predicts the driver's motion from t_c on by the cubic
///
/// ```text
/// q(t) = u_c + u′_c σ + c₂ σ² + c₃ σ³ + q′(S)·(s − σ),   s = t − t_c,  σ = min(s, S)
/// ```
///
/// with S = t_c − t_b the driver's last sampling interval (t_b its previous sample) and, per input:
/// - rate given: the master's own polynomial u_c + u′_c s (+ u″_c s²/2 with a second derivative, which holds
///   until the next sample), the standard's meaning of the input derivatives;
/// - rate not given: the cubic through the last four samples (fewer at the start: the parabola through
///   three, the chord through two; with one the rate is zero), u′_c its slope at t_c.
///
/// The polynomial acts over one sampling interval and the prediction continues straight beyond it (no
/// extrapolation further than the samples support). The prediction is exact for a driver moving along a
/// cubic, so that a smooth driver is followed without a lag whatever the communication step: sampled every
/// h, the prediction errs by O(h⁴) in position and O(h³) in rate (a first-order extrapolation trails it by
/// u″h²/2, and with rates estimated from values by u″h²). The connector enforces
///
/// ```text
/// p(t) = q(t) + c(t − t_c),   c(s) = e·H00(s/T) + d·T·H10(s/T) for 0 ≤ s < T,  c(s) = 0 for s ≥ T
/// ```
///
/// with the transition time T = S clamped to [`MIN_TRANSITION_TIME`, `INPUT_TRANSITION_TIME`] (a driver
/// without an earlier sample: [`INPUT_TRANSITION_TIME`]), H00, H10 the cubic Hermite basis (c(0) = e,
/// c′(0) = d, c(T) = c′(T) = 0) and e, d the differences between the motion enforced until t_c (position and
/// rate) and q at t_c: p is continuous with a continuous rate (no impulse on the mass), joins the prediction
/// T after t_c — one communication interval, so that transitions do not pile up into a lag — and equals it
/// from the start when the prediction was right. T and S depend only on the samples, not on the step the
/// master takes next, so a step retried in smaller steps enforces the same motion. A sample on the driver's
/// own line (u_c = u_b + u′_b (t_c − t_b) and, where given, u′_c = u′_b, within [`SAME_LINE`]) carries no new
/// information and changes nothing, so splitting a step changes nothing either.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct External {
    /// The driver's line: position at `t0`…
    pub(crate) rel: [f64; 2],
    /// …and its rate (given or estimated)…
    pub(crate) rate: [f64; 2],
    /// …and whether the driver gave a second derivative (then `coef[0]` is half of it, acting from `t0` on).
    pub(crate) acc_given: [bool; 2],
    /// The prediction's coefficients of σ² and σ³ per input (over [t0, t0 + span]).
    pub(crate) coef: [[f64; 2]; 2],
    /// The line's origin, where its transition starts.
    pub(crate) t0: f64,
    /// The driver's sampling interval at `t0` (0: no earlier sample).
    pub(crate) span: f64,
    /// The transition at `t0`: enforced position minus the prediction's (e)…
    pub(crate) offset: [f64; 2],
    /// …and enforced rate minus the prediction's (d).
    pub(crate) offset_rate: [f64; 2],
    /// The last four position samples, oldest first…
    pub(crate) samples: [[f64; 2]; 4],
    /// …and their times (equal times: fewer samples).
    pub(crate) sample_times: [f64; 4],
    /// The driver asked for the release.
    pub(crate) release: bool,
}

impl External {
    /// At rest at `rel` at time `t0` (the start of a vault: the connector takes up the mass without a
    /// relative velocity).
    pub(crate) fn at_rest(rel: [f64; 2], t0: f64) -> Self {
        Self {
            rel,
            rate: [0.0; 2],
            acc_given: [false; 2],
            coef: [[0.0; 2]; 2],
            t0,
            span: 0.0,
            offset: [0.0; 2],
            offset_rate: [0.0; 2],
            samples: [rel; 4],
            sample_times: [t0; 4],
            release: false,
        }
    }

    /// The driver's own polynomial at time `t` (what a sample on it repeats): position, rate, second
    /// derivative.
    fn line(&self, t: f64) -> [[f64; 2]; 3] {
        let s = t - self.t0;
        let mut l = [self.rel, self.rate, [0.0; 2]];
        for i in 0..2 {
            let a = if self.acc_given[i] {
                2.0 * self.coef[0][i]
            } else {
                0.0
            };
            l[0][i] += (self.rate[i] + 0.5 * a * s) * s;
            l[1][i] += a * s;
            l[2][i] = a;
        }
        l
    }

    /// The prediction q and its rate at time `t`.
    fn predicted(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let s = (t - self.t0).max(0.0);
        let mut p = [0.0; 2];
        let mut v = [0.0; 2];
        for i in 0..2 {
            p[i] = self.rel[i] + self.rate[i] * s;
            v[i] = self.rate[i];
            // The driver's second derivative holds until the next sample; an estimated polynomial for one
            // sampling interval.
            let sg = if self.acc_given[i] {
                s
            } else {
                s.min(self.span)
            };
            let [c2, c3] = [self.coef[0][i], self.coef[1][i]];
            let dv = (2.0 * c2 + 3.0 * c3 * sg) * sg;
            p[i] += (c2 + c3 * sg) * sg * sg + dv * (s - sg);
            v[i] += dv;
        }
        (p, v)
    }

    /// The transition time of the current line.
    fn transition_time(&self) -> f64 {
        if self.span > 0.0 {
            self.span.clamp(MIN_TRANSITION_TIME, INPUT_TRANSITION_TIME)
        } else {
            INPUT_TRANSITION_TIME
        }
    }

    /// The enforced relative position and its rate at time `t`.
    pub(crate) fn enforced(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let (mut p, mut v) = self.predicted(t);
        let s = t - self.t0;
        let tt = self.transition_time();
        if s < tt {
            let x = (s / tt).max(0.0);
            let (h00, h10) = ((2.0 * x - 3.0) * x * x + 1.0, x * (x - 1.0) * (x - 1.0));
            let (dh00, dh10) = (6.0 * x * (x - 1.0) / tt, (3.0 * x - 1.0) * (x - 1.0));
            for i in 0..2 {
                p[i] += self.offset[i] * h00 + self.offset_rate[i] * tt * h10;
                v[i] += self.offset[i] * dh00 + self.offset_rate[i] * dh10;
            }
        }
        (p, v)
    }

    /// The enforced relative position at time `t`.
    pub(crate) fn at(&self, t: f64) -> [f64; 2] {
        self.enforced(t).0
    }

    /// A sample from the driver at time `t`: position `u` and, per input, its rate (`None`: estimated from
    /// the samples). The enforced motion stays continuous (see the type's documentation).
    pub(crate) fn set(
        &mut self,
        t: f64,
        u: [f64; 2],
        rate: [Option<f64>; 2],
        acc: [Option<f64>; 2],
        release: bool,
    ) {
        self.release = release;
        let replaces = t <= self.sample_times[3];
        if !replaces {
            // A sample on the driver's own line adds nothing (the sub-steps of a retry).
            let [here, here_rate, here_acc] = self.line(t);
            let close = |a: f64, b: f64| (a - b).abs() <= SAME_LINE * (1.0 + a.abs());
            let on_line = (0..2).all(|i| {
                close(u[i], here[i])
                    && rate[i].map_or(true, |r| close(r, here_rate[i]))
                    && acc[i].map_or(!self.acc_given[i], |a| close(a, here_acc[i]))
            });
            if on_line && t > self.t0 {
                return;
            }
            self.samples.copy_within(1.., 0);
            self.sample_times.copy_within(1.., 0);
        }
        self.samples[3] = u;
        self.sample_times[3] = t;
        let tt = self.sample_times;
        // The samples that count: strictly increasing times, newest last (1 to 4 of them).
        let n = 1 + (1..4).take_while(|&k| tt[4 - k - 1] < tt[4 - k]).count();
        let span = tt[3] - tt[2];
        let mut m = [0.0; 2];
        let mut coef = [[0.0; 2]; 2];
        for i in 0..2 {
            let x: [f64; 4] = std::array::from_fn(|k| self.samples[k][i]);
            let (mi, c2, c3) = match (rate[i], acc[i]) {
                // The driver's own polynomial (the standard's meaning of the input derivatives).
                (Some(r), a) => (r, 0.5 * a.unwrap_or(0.0), 0.0),
                (None, _) => newton_slope(&tt, &x, n),
            };
            m[i] = mi;
            coef[0][i] = c2;
            coef[1][i] = c3;
        }
        let (p, v) = self.enforced(t);
        *self = Self {
            rel: u,
            rate: m,
            acc_given: [
                rate[0].is_some() && acc[0].is_some(),
                rate[1].is_some() && acc[1].is_some(),
            ],
            coef,
            t0: t,
            span: if n >= 2 { span } else { 0.0 },
            offset: [p[0] - u[0], p[1] - u[1]],
            offset_rate: [v[0] - m[0], v[1] - m[1]],
            ..*self
        };
    }

    /// Every field, in THE order of the serialized state.
    pub(crate) fn fields(&mut self, f: &mut impl Fields) -> Result<(), String> {
        f.f64_array("external position", &mut self.rel)?;
        f.f64_array("external rate", &mut self.rate)?;
        for g in &mut self.acc_given {
            f.bool("external second derivative given", g)?;
        }
        for c in &mut self.coef {
            f.f64_array("external prediction coefficients", c)?;
        }
        f.f64("external time", &mut self.t0)?;
        f.f64("external sampling interval", &mut self.span)?;
        f.f64_array("external transition offset", &mut self.offset)?;
        f.f64_array("external transition rate", &mut self.offset_rate)?;
        for s in &mut self.samples {
            f.f64_array("external samples", s)?;
        }
        f.f64_array("external sample times", &mut self.sample_times)?;
        f.bool("external release", &mut self.release)
    }

    /// Every real of the record (for the validation of a state read back).
    pub(crate) fn reals(&self) -> impl Iterator<Item = &f64> {
        self.rel
            .iter()
            .chain(&self.rate)
            .chain(self.coef.iter().flatten())
            .chain([&self.t0, &self.span])
            .chain(&self.offset)
            .chain(&self.offset_rate)
            .chain(self.samples.iter().flatten())
            .chain(&self.sample_times)
    }

    /// Ok when the motion enforced at `t` is one the connector can follow; the error says what the driver
    /// should change.
    pub(crate) fn check(&self, t: f64) -> Result<(), VaultError> {
        let ([x, y], v) = self.enforced(t);
        let d = x.hypot(y);
        if !(d <= MAX_REL_DISTANCE) {
            return Err(VaultError::InvalidInput {
                name: "input.xRel",
                msg: format!(
                    "the enforced relative position ({x:.3}, {y:.3}) m at t = {t} s is {d:.3} m from the hands, more than the body allows ({MAX_REL_DISTANCE} m): keep input.xRel, input.yRel and the line they follow with der(input.xRel), der(input.yRel) within {MAX_REL_DISTANCE} m"
                ),
            });
        }
        let speed = v[0].hypot(v[1]);
        if !(speed <= MAX_REL_SPEED) {
            let line = self.rate[0].hypot(self.rate[1]);
            let what = if !(line <= MAX_REL_SPEED) {
                format!(
                    "the input line moves at ({:.3}, {:.3}) m/s ({line:.2} m/s; der(input.xRel), der(input.yRel) as given, or for an input without them the slope of the cubic through its last four values): lower the input derivatives or the change of the position inputs per communication step",
                    self.rate[0], self.rate[1]
                )
            } else {
                let e = self.offset[0].hypot(self.offset[1]);
                let de = self.offset_rate[0].hypot(self.offset_rate[1]);
                format!(
                    "the position inputs set at t = {} s lie {e:.4} m (and {de:.3} m/s) off the motion predicted until then, which the FMU takes up in {:.4} s (one sampling interval of the inputs, at most {INPUT_TRANSITION_TIME} s): change input.xRel, input.yRel and their derivatives less from one communication point to the next, or sample them more often (the transition from a rate mismatch Δu′ overshoots the new rate by up to Δu′/3)",
                    self.t0,
                    self.transition_time()
                )
            };
            return Err(VaultError::InvalidInput {
                name: "input.xRel",
                msg: format!(
                    "the enforced relative motion would reach {speed:.2} m/s at t = {t} s, faster than {MAX_REL_SPEED} m/s: the connector cannot follow; {what}"
                ),
            });
        }
        Ok(())
    }
}

/// The slope at the newest sample and the coefficients of s², s³ (s from the newest sample) of the polynomial
/// through the last `n` (1–4) samples (times `t`, values `x`, oldest first; Newton's divided differences).
fn newton_slope(t: &[f64; 4], x: &[f64; 4], n: usize) -> (f64, f64, f64) {
    let (tc, tb, ta, tz) = (t[3], t[2], t[1], t[0]);
    let (xc, xb, xa, xz) = (x[3], x[2], x[1], x[0]);
    if n < 2 {
        return (0.0, 0.0, 0.0);
    }
    let d1 = (xc - xb) / (tc - tb);
    if n < 3 {
        return (d1, 0.0, 0.0);
    }
    let ba = (xb - xa) / (tb - ta);
    let d2 = (d1 - ba) / (tc - ta);
    let (s1, s2) = (tc - tb, tc - ta);
    if n < 4 {
        return (d1 + d2 * s1, d2, 0.0);
    }
    let az = (xa - xz) / (ta - tz);
    let d3 = (d2 - (ba - az) / (tb - tz)) / (tc - tz);
    (d1 + d2 * s1 + d3 * s1 * s2, d2 + d3 * (s1 + s2), d3)
}

/// A relative position the body can take: finite and within reach of the hands.
pub(crate) fn check_relative_position([x, y]: [f64; 2]) -> Result<(), VaultError> {
    for (name, v) in [("input.xRel", x), ("input.yRel", y)] {
        if !v.is_finite() {
            return Err(VaultError::InvalidInput {
                name,
                msg: format!("not finite: {v}"),
            });
        }
    }
    let d = x.hypot(y);
    if d > MAX_REL_DISTANCE {
        return Err(VaultError::InvalidInput {
            name: "input.xRel",
            msg: format!(
                "relative position ({x}, {y}) is {d:.3} m from the hands, more than the body allows ({MAX_REL_DISTANCE} m)"
            ),
        });
    }
    Ok(())
}

/// A driver's sample of the relative-position inputs, as FMI hands them over: the value at `t_set` and,
/// per input, its first and second time derivatives where given (fmi2SetRealInputDerivatives, orders 1 and
/// 2). The position is the polynomial u(t) = u + u′ d + u″ d²/2 with d = t − t_set: a value or a derivative
/// set at a communication point holds from there, and derivatives set once keep the position moving over the
/// following steps. An input whose derivatives were never given has u′ = 0 here (it holds its value); the
/// vault then predicts its motion from its values at the last communication points (see [`External`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputSample {
    /// input.xRel, input.yRel at `t_set`.
    pub value: [f64; 2],
    /// Their first derivatives (0 where not given).
    pub rate: [f64; 2],
    /// Their second derivatives (0 where not given).
    pub acc: [f64; 2],
    /// Whether a first derivative was given, per input.
    pub rate_given: [bool; 2],
    /// Whether a second derivative was given, per input.
    pub acc_given: [bool; 2],
    /// The driver asks for the release.
    pub release: bool,
    /// The time at which `value` holds.
    pub t_set: f64,
}

impl InputSample {
    /// The value `value` at time `t_set`, no derivatives given.
    pub fn at_rest(value: [f64; 2], t_set: f64) -> Self {
        Self {
            value,
            rate: [0.0; 2],
            acc: [0.0; 2],
            rate_given: [false; 2],
            acc_given: [false; 2],
            release: false,
            t_set,
        }
    }

    /// The relative position at time `t`.
    pub fn at(&self, t: f64) -> [f64; 2] {
        let d = t - self.t_set;
        std::array::from_fn(|i| self.value[i] + (self.rate[i] + 0.5 * self.acc[i] * d) * d)
    }

    /// The rates the predictor is given: the first derivatives where one of the derivatives was given,
    /// `None` (estimated from the samples) elsewhere.
    pub fn rates(&self) -> [Option<f64>; 2] {
        std::array::from_fn(|i| (self.rate_given[i] || self.acc_given[i]).then_some(self.rate[i]))
    }

    /// The second derivatives the predictor is given, `None` where none was.
    pub fn accelerations(&self) -> [Option<f64>; 2] {
        std::array::from_fn(|i| self.acc_given[i].then_some(self.acc[i]))
    }

    /// Moves the polynomial's origin to `t` (before a value or a derivative changes there).
    pub fn advance_to(&mut self, t: f64) {
        let d = t - self.t_set;
        self.value = self.at(t);
        for i in 0..2 {
            self.rate[i] += self.acc[i] * d;
        }
        self.t_set = t;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_is_a_polynomial_in_time() {
        let mut i = InputSample {
            rate: [0.5, -1.0],
            rate_given: [true, false],
            ..InputSample::at_rest([1.0, 2.0], 1.0)
        };
        assert_eq!(i.rates(), [Some(0.5), None]);
        assert_eq!(i.at(3.0), [2.0, 0.0]);
        i.advance_to(3.0);
        assert_eq!((i.value, i.t_set), ([2.0, 0.0], 3.0));
        assert_eq!(i.at(4.0), [2.5, -1.0]);
        // With a second derivative: a parabola, re-based with its rate.
        i.acc = [2.0, 0.0];
        i.acc_given = [true, false];
        assert_eq!(i.accelerations(), [Some(2.0), None]);
        assert_eq!(i.at(4.0), [3.5, -1.0]);
        i.advance_to(4.0);
        assert_eq!((i.value[0], i.rate[0]), (3.5, 2.5));
        assert_eq!(i.at(5.0), [7.0, -2.0]);
    }

    #[test]
    fn external_line() {
        let mut e = External {
            rate: [0.5, -1.0],
            ..External::at_rest([1.0, 2.0], 2.0)
        };
        assert_eq!(e.at(2.0), [1.0, 2.0]);
        assert_eq!(e.at(4.0), [2.0, 0.0]);
        assert!(check_relative_position([3.5, 0.0]).is_err());
        assert!(check_relative_position([f64::NAN, 0.0]).is_err());
        // A sample on the driver's line changes nothing.
        let before = e;
        e.set(
            3.0,
            [1.5, 1.0],
            [Some(0.5), Some(-1.0)],
            [None, None],
            false,
        );
        assert_eq!(e, before);
        // A new line is joined continuously, position and rate, exactly one sampling interval (1 s here,
        // clamped to INPUT_TRANSITION_TIME) later; the first sample with a given rate is a straight line.
        e.set(
            3.0,
            [1.6, 1.0],
            [Some(0.0), Some(-1.0)],
            [None, None],
            false,
        );
        let (p, v) = e.enforced(3.0);
        assert!(
            (p[0] - 1.5).abs() < 1e-15 && (v[0] - 0.5).abs() < 1e-15,
            "{p:?} {v:?}"
        );
        let t1 = 3.0 + INPUT_TRANSITION_TIME;
        let (p1, v1) = e.enforced(t1);
        assert!(
            (p1[0] - 1.6).abs() < 1e-15 && v1[0].abs() < 1e-11 && v1[1] == -1.0,
            "{p1:?} {v1:?}"
        );
        assert!(
            (p1[1] - (1.0 - INPUT_TRANSITION_TIME)).abs() < 1e-15,
            "{p1:?}"
        );
        let (pm, _) = e.enforced(t1 - 1e-9);
        assert!((pm[0] - 1.6).abs() < 1e-12, "{pm:?}");
    }

    /// A driver on a cubic is predicted exactly from its values (after four samples) over one sampling
    /// interval, and straight on beyond it; a driver that gives its rate and second derivative is followed
    /// along its own parabola.
    #[test]
    fn a_driver_is_predicted_from_its_samples_or_followed_along_its_derivatives() {
        let u = |t: f64| 0.1 + 0.5 * t - 3.0 * t * t + 40.0 * t * t * t;
        let du = |t: f64| 0.5 - 6.0 * t + 120.0 * t * t;
        let mut e = External::at_rest([u(0.0), 0.0], 0.0);
        let h = 0.004;
        for k in 0..6 {
            let t = k as f64 * h;
            e.set(t, [u(t), 0.0], [None, Some(0.0)], [None, None], false);
        }
        let tc = 5.0 * h;
        for s in [0.25, 0.5, 1.0] {
            let (q, dq) = e.predicted(tc + s * h);
            assert!(
                (q[0] - u(tc + s * h)).abs() < 1e-13 && (dq[0] - du(tc + s * h)).abs() < 1e-11,
                "s {s}: {q:?} {dq:?}"
            );
        }
        let (q2, dq2) = e.predicted(tc + 2.0 * h);
        let (q1, dq1) = e.predicted(tc + h);
        assert!((dq2[0] - dq1[0]).abs() < 1e-12);
        assert!((q2[0] - (q1[0] + dq1[0] * h)).abs() < 1e-13);
        // The transition lasts one sampling interval.
        assert_eq!(e.transition_time(), h);
        // Rate and second derivative given: the driver's parabola, also beyond the sampling interval, and a
        // sample on it changes nothing.
        let mut g = External::at_rest([0.0, 0.0], 0.0);
        g.set(0.0, [0.0, 0.0], [Some(0.0); 2], [None; 2], false);
        g.set(
            0.01,
            [0.1, 0.0],
            [Some(2.0), Some(0.0)],
            [Some(-50.0), None],
            false,
        );
        let (q, dq) = g.predicted(0.04);
        assert!(
            (q[0] - (0.1 + 2.0 * 0.03 - 25.0 * 0.03 * 0.03)).abs() < 1e-14,
            "{q:?}"
        );
        assert!((dq[0] - (2.0 - 50.0 * 0.03)).abs() < 1e-13, "{dq:?}");
        let before = g;
        let r = 2.0 - 50.0 * 0.01;
        g.set(
            0.02,
            [0.1 + 0.02 - 25.0 * 1e-4, 0.0],
            [Some(r), Some(0.0)],
            [Some(-50.0), None],
            false,
        );
        assert_eq!(g, before);
    }

    #[test]
    fn without_a_rate_the_samples_give_it() {
        let mut e = External::at_rest([0.0, 0.0], 0.0);
        e.set(0.0, [0.0, 0.0], [None, None], [None, None], false);
        assert_eq!(e.rate, [0.0, 0.0]);
        e.set(0.01, [0.01, -0.02], [None, Some(3.0)], [None, None], false);
        assert!(
            (e.rate[0] - 1.0).abs() < 1e-12 && e.rate[1] == 3.0,
            "{:?}",
            e.rate
        );
        // A second value at the same time replaces the first sample.
        e.set(0.01, [0.02, -0.02], [None, None], [None, None], false);
        assert!(
            (e.rate[0] - 2.0).abs() < 1e-12 && (e.rate[1] + 2.0).abs() < 1e-12,
            "{:?}",
            e.rate
        );
        // A held value: the parabola through (0, 0), (0.01, 0.02), (0.02, 0.02), −100 t² + 3 t, has slope −1
        // at 0.02.
        e.set(0.02, [0.02, -0.02], [None, None], [None, None], false);
        assert!((e.rate[0] + 1.0).abs() < 1e-12, "{:?}", e.rate);
        assert!((e.coef[0][0] + 100.0).abs() < 1e-9, "{:?}", e.coef);
        // Held on: the cubic through four samples, then the held value is still.
        e.set(0.03, [0.02, -0.02], [None, None], [None, None], false);
        e.set(0.04, [0.02, -0.02], [None, None], [None, None], false);
        e.set(0.05, [0.02, -0.02], [None, None], [None, None], false);
        e.set(0.06, [0.02, -0.02], [None, None], [None, None], false);
        assert_eq!(e.rate, [0.0, 0.0]);
        assert_eq!(e.coef, [[0.0; 2]; 2]);
    }
}
