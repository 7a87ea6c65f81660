//! The connector's sensors (Eq. 3 of Drücker et al. 2018): the pole chord angle φ from the tip position, the
//! relative height h_m,rel = h_m / L from the mass, their rates, and the tracking filter through which φ is
//! read.
//!
//! The tip of the pole vibrates at high frequency, and feeding φ straight into the 80 kg relative motion closes
//! an unstable loop (the connector force then excites the pole harder). Like a real sensor, φ goes through a
//! critically damped second-order tracking filter (time constant [`SENSOR_TIME_CONSTANT`], solved exactly for
//! the readings joined linearly), whose ramp lag 2τ is compensated: estimate = value + rate·2τ. h_m,rel comes
//! from the heavy mass, whose motion is smooth: it is used as measured.

/// Time constant of the sensor tracking filters (s).
pub const SENSOR_TIME_CONSTANT: f64 = 0.01;

/// Sensor readings of Eq. (3) and their rates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sensor {
    /// Pole chord angle φ.
    pub(crate) phi: f64,
    /// dφ/dt.
    pub(crate) dphi: f64,
    /// h_m,rel.
    pub(crate) hrel: f64,
    /// dh_m,rel/dt.
    pub(crate) dhrel: f64,
}

/// Pole angle φ (Eq. 3) and its rate from the tip position and velocity.
pub(crate) fn pole_angle(x: f64, y: f64, vx: f64, vy: f64) -> (f64, f64) {
    let r2 = x * x + y * y;
    let r = r2.sqrt();
    let phi = (y / r).clamp(-1.0, 1.0).asin();
    // φ = atan2(y, |x|) ⇒ φ̇ = (|x| ẏ − y d|x|/dt) / r².
    let ax = x.abs();
    let dax = if x < 0.0 { -vx } else { vx };
    (phi, (ax * vy - y * dax) / r2)
}

/// The critically damped second-order tracking filter of φ: its estimate (value, rate) and the last reading
/// (time, value).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TrackingFilter {
    /// Filtered value and rate.
    pub(crate) estimate: [f64; 2],
    /// Time and value of the last reading.
    pub(crate) last: [f64; 2],
}

impl TrackingFilter {
    /// On the steady state of a ramp with the initial rate (estimate = reading) at time `t`.
    pub(crate) fn start(t: f64, value: f64, rate: f64) -> Self {
        let lag = 2.0 * SENSOR_TIME_CONSTANT;
        Self {
            estimate: [value - lag * rate, rate],
            last: [t, value],
        }
    }

    /// Takes the reading `z` at time `t` (no change when `t` is not after the last reading).
    pub(crate) fn update(&mut self, t: f64, z: f64) {
        let h = t - self.last[0];
        if h > 0.0 {
            // Exact response over the interval to the readings joined linearly (first-order hold): relative
            // to the ramp's steady state (lag 2s/ω, rate s) the deviation decays by exp(A h), with
            // exp(A h) = e^{−ωh} [[1 + ωh, h], [−ω²h, 1 − ωh]].
            let w = 1.0 / SENSOR_TIME_CONSTANT;
            let (z0, z1) = (self.last[1], z);
            let slope = (z1 - z0) / h;
            let e0 = self.estimate[0] - (z0 - 2.0 * slope / w);
            let d0 = self.estimate[1] - slope;
            let k = (-w * h).exp();
            let e1 = k * ((1.0 + w * h) * e0 + h * d0);
            let d1 = k * (-w * w * h * e0 + (1.0 - w * h) * d0);
            self.estimate[0] = z1 - 2.0 * slope / w + e1;
            self.estimate[1] = slope + d1;
            self.last = [t, z1];
        }
    }

    /// The lag-compensated estimate (value, rate).
    pub(crate) fn read(&self) -> (f64, f64) {
        let lag = 2.0 * SENSOR_TIME_CONSTANT;
        (self.estimate[0] + lag * self.estimate[1], self.estimate[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pole_angle_and_its_rate() {
        // The tip behind the box (x < 0) at 30°.
        let (x, y) = (-30f64.to_radians().cos(), 30f64.to_radians().sin());
        let (phi, _) = pole_angle(x, y, 0.0, 0.0);
        assert!((phi - 30f64.to_radians()).abs() < 1e-14);
        // The rate against a central difference.
        let (vx, vy) = (0.3, 0.7);
        let h = 1e-6;
        let f = |s: f64| pole_angle(x + vx * s, y + vy * s, 0.0, 0.0).0;
        let (_, dphi) = pole_angle(x, y, vx, vy);
        assert!((dphi - (f(h) - f(-h)) / (2.0 * h)).abs() < 1e-7, "{dphi}");
    }

    #[test]
    fn a_ramp_is_tracked_without_lag() {
        let rate = 2.0;
        let mut f = TrackingFilter::start(0.0, 1.0, rate);
        for k in 1..=100 {
            let t = k as f64 * 1e-3;
            f.update(t, 1.0 + rate * t);
            let (v, r) = f.read();
            assert!((v - (1.0 + rate * t)).abs() < 1e-12, "{v}");
            assert!((r - rate).abs() < 1e-9);
        }
    }

    #[test]
    fn a_step_settles_within_a_few_time_constants() {
        let mut f = TrackingFilter::start(0.0, 0.0, 0.0);
        f.update(1e-3, 1.0);
        for k in 2..=100 {
            f.update(k as f64 * 1e-3, 1.0);
        }
        // 10 time constants after the step: settled.
        let (v, r) = f.read();
        assert!((v - 1.0).abs() < 1e-2 && r.abs() < 1.0, "{v} {r}");
        let before = f;
        f.update(0.05, 3.0); // not after the last reading: ignored
        assert_eq!(f, before);
    }
}
