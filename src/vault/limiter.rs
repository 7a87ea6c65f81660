//! The muscle limiter (`vaulter.maxForce`, `vaulter.maxPower`): the figures it keeps ([`Limiter`]) and the
//! search for a limited step's progress factor α ([`LimitSearch`]). The search decides which α to try next
//! from the outcome of the trials; it never steps the engine — the vault takes the trial steps and hands
//! their outcome back.

use super::params::VaultParams;
use crate::engine::StepStats;

/// Time constant (s) with which the prescribed relative motion catches up with the reference after the
/// muscle limit held it back (the lag decays as exp(−t / this) as long as no limit binds).
pub(crate) const CATCH_UP_TIME: f64 = 0.05;

/// The shortest time (s) in which the progress factor α rises from 0 to 1.
pub(crate) const ALPHA_RISE_TIME: f64 = 0.02;

/// A limited step meets its limit from below within this fraction of it.
const LIMIT_TOLERANCE: f64 = 0.005;

/// Most trial steps a limited step takes to find its progress factor.
const MAX_LIMIT_TRIALS: usize = 24;

/// The muscle limiter (`vaulter.maxForce`, `vaulter.maxPower`) and the figures it reports.
///
/// The connector prescribes r(t) in x2–y2. Unlimited, r = f (Eq. 4). With a limit, each step from t to t + h
/// prescribes r_{n+1} = r_n + α Δ, with Δ the unlimited increment (f(t + h) − r_n; while r lags f, the reference's
/// own increment plus the fraction min(1, h / [`CATCH_UP_TIME`]) of the lag f(t) − r_n) and α ∈ [0, 1] the largest
/// progress factor for which the step's end meets the limits: the power F·v_rel ≤ `vaulter.maxPower` and, while the
/// muscles do positive work (F·v_rel > 0), |F| ≤ `vaulter.maxForce` (F the connector force on the mass in x2–y2,
/// v_rel = (r_{n+1} − r_n)/h). α is solved for by trial steps from the last step's α: the connector force is nearly
/// linear in α over one step, so a secant model of F(α) gives the α at the limits (roots of quadratics), refined
/// until the trial's end lies within [`LIMIT_TOLERANCE`] below the limit (3 trials per step under a power limit, 5–13
/// under a force limit). The first trial after an unlimited step is α = 1, and it is kept when no limit binds: a
/// limit that never binds changes nothing, bit for bit. Because α is solved for at the end of each step (implicitly),
/// the limited motion is the one whose force or power is at the limit — a smooth motion (a sudden speed-up would need
/// inertial force along the motion, i.e. power, and is refused), where an explicit clamp of the target from the last
/// step's force closes an unstable loop through the mass's inertia. A force limit cannot lower a force that the pole
/// puts on the held body: when |F| is over the limit for every α with positive work, the muscles stop working
/// (F·v_rel = 0) and the hold force is whatever it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Limiter {
    /// Whether the prescribed motion lags the reference (since the first limited step).
    pub(crate) lagging: bool,
    /// The progress factor α of the last step (1: unlimited).
    pub(crate) alpha: f64,
    /// Time during which a limit bound (α < 1), s.
    pub(crate) active_time: f64,
    /// Largest |F| at the end of a step in which the muscles did positive work (N).
    pub(crate) max_force: f64,
    /// Largest power F·v_rel of a step (W).
    pub(crate) max_power: f64,
}

impl Limiter {
    /// At take-off: no lag, nothing measured.
    pub(crate) fn start() -> Self {
        Self {
            lagging: false,
            alpha: 1.0,
            active_time: 0.0,
            max_force: 0.0,
            max_power: 0.0,
        }
    }

    /// How far a step's end `(power, |F|)` is over the limits of `p`, relative to them (≤ 0: within; −1 at
    /// most below, as α = 0 is).
    pub(crate) fn excess(p: &VaultParams, power: f64, force: f64) -> f64 {
        let mut g = -1.0f64;
        if p.vaulter_max_power > 0.0 {
            g = g.max((power - p.vaulter_max_power) / p.vaulter_max_power);
        }
        if p.vaulter_max_force > 0.0 && power > 0.0 {
            g = g.max((force - p.vaulter_max_force) / p.vaulter_max_force);
        }
        g
    }
}

/// A trial step of the limiter: its factor α, the connector force at its end (x2–y2), power, |F|, how far over
/// the limits (see [`Limiter::excess`]) and the solver's counts.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Trial {
    pub(crate) a: f64,
    pub(crate) f: [f64; 2],
    pub(crate) power: f64,
    pub(crate) force: f64,
    pub(crate) g: f64,
    pub(crate) stats: StepStats,
}

/// Aim this fraction inside the limits (the model is linear, the step is not).
const LIMIT_AIM: f64 = 0.25 * LIMIT_TOLERANCE;

/// The linear model F(α) = f + (α − a) slope of the connector force at a step's end, from two trials.
struct AlphaModel<'p> {
    /// The limits.
    p: &'p VaultParams,
    /// The connector force at the step's start.
    f_start: [f64; 2],
    /// The force at the end of the last trial, of factor `a`…
    f: [f64; 2],
    a: f64,
    /// …and its change with α.
    slope: [f64; 2],
    /// The unlimited increment Δ of the step.
    demand: [f64; 2],
    /// The step's length.
    h: f64,
    /// The largest α allowed.
    a_cap: f64,
}

/// The largest α ∈ [0, `a_cap`] at which the model keeps the power ½(f_start + F)·(α Δ)/h and, while it is
/// positive, |F| within the limits of `p` (aimed [`LIMIT_AIM`] inside), and true; if none does, the α of
/// the least excess, and false.
fn model_alpha(m: &AlphaModel) -> (f64, bool) {
    let AlphaModel {
        p,
        f_start,
        f,
        a,
        slope,
        demand,
        h,
        a_cap,
    } = *m;
    let dot = |u: [f64; 2], v: [f64; 2]| u[0] * v[0] + u[1] * v[1];
    let fmax = p.vaulter_max_force * (1.0 - LIMIT_AIM);
    let pmax = p.vaulter_max_power * (1.0 - LIMIT_AIM);
    let force_at = |x: f64| [f[0] + (x - a) * slope[0], f[1] + (x - a) * slope[1]];
    // As Limiter::excess: the force limit holds while the muscles do positive work.
    let excess = |x: f64| {
        let fx = force_at(x);
        let power = 0.5 * (dot(f_start, demand) + dot(fx, demand)) * x / h;
        let mut e = f64::NEG_INFINITY;
        if pmax > 0.0 {
            e = e.max((power - pmax) / pmax);
        }
        if fmax > 0.0 && power > 0.0 {
            e = e.max((fx[0].hypot(fx[1]) - fmax) / fmax);
        }
        e
    };
    // Candidates: the ends, the roots of each limit (quadratics in α), where the muscles stop doing work
    // (F·Δ = 0: the relative motion coasts), the α of the least |F|.
    let mut cand = [f64::NAN; 8];
    cand[0] = a_cap;
    cand[1] = 0.0;
    let ss = dot(slope, slope);
    if fmax > 0.0 {
        // |f + s slope|² = fmax², s = α − a.
        let [r0, r1] = roots(ss, 2.0 * dot(f, slope), dot(f, f) - fmax * fmax);
        cand[2] = a + r0;
        cand[3] = a + r1;
    }
    let q = dot(slope, demand);
    // The mean force along Δ: (c + (α − a) q)/2 with c = (f_start + f)·Δ.
    let c = dot(f_start, demand) + dot(f, demand);
    if pmax > 0.0 {
        // (c + (α − a) q) α / (2h) = pmax.
        let [r0, r1] = roots(q, c - a * q, -2.0 * pmax * h);
        cand[4] = r0;
        cand[5] = r1;
    }
    if ss > 0.0 {
        cand[6] = a - dot(f, slope) / ss;
    }
    if q != 0.0 {
        // Just below it, on the side of no work.
        cand[7] = a - c / q - 1e-9 * q.signum();
    }
    let mut best_in = f64::NEG_INFINITY;
    let mut least = (f64::INFINITY, 1.0);
    for &x in cand.iter().filter(|x| (0.0..=a_cap).contains(*x)) {
        let e = excess(x);
        if e <= 1e-12 {
            best_in = best_in.max(x);
        } else if e < least.0 || e == least.0 && x > least.1 {
            least = (e, x);
        }
    }
    if best_in >= 0.0 {
        (best_in, true)
    } else {
        (least.1, false)
    }
}

/// The real roots of c2 x² + c1 x + c0 (NaN where there is none).
fn roots(c2: f64, c1: f64, c0: f64) -> [f64; 2] {
    if c2 == 0.0 {
        return if c1 == 0.0 {
            [f64::NAN; 2]
        } else {
            [-c0 / c1, f64::NAN]
        };
    }
    let disc = c1 * c1 - 4.0 * c2 * c0;
    if disc < 0.0 {
        return [f64::NAN; 2];
    }
    // The numerically stable pair.
    let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
    if q == 0.0 {
        return [0.0, 0.0];
    }
    [q / c2, c0 / q]
}

impl Limiter {
    /// Books a step of length `h` taken with progress factor `alpha`, its power and force.
    pub(crate) fn record(&mut self, alpha: f64, h: f64, power: f64, force: f64) {
        self.alpha = alpha;
        if alpha < 1.0 {
            self.lagging = true;
            self.active_time += h;
        }
        self.max_power = self.max_power.max(power);
        if power > 0.0 {
            self.max_force = self.max_force.max(force);
        }
    }
}
/// The search for the progress factor α of one limited step (see [`Limiter`]): the first α to try, then,
/// from each trial's outcome, the next one or the end.
pub(crate) struct LimitSearch<'p> {
    p: &'p VaultParams,
    f_start: [f64; 2],
    demand: [f64; 2],
    h: f64,
    a_cap: f64,
    trials: usize,
    next: f64,
    prev: Option<Trial>,
    /// The best trials so far: the largest α within the limits, and the least over them.
    best_in: Option<Trial>,
    least_over: Option<Trial>,
}

/// What the vault does after a trial.
pub(crate) enum Next {
    /// Take a trial step with this α.
    Try(f64),
    /// Keep this trial (the engine is at its end).
    Accept(Trial),
    /// Not converged: take the step with this α (the largest within the limits, else the least over them).
    Rerun(f64),
}

impl<'p> LimitSearch<'p> {
    /// The search for a step of length `h` with the limits of `p`, after the steps booked in `limiter`;
    /// `f_start` the connector force at the step's start, `demand` the unlimited increment Δ. Returns the
    /// search and the first α to try: the last step's (1 after an unlimited step: exactly the unlimited
    /// step; the limited motion is smooth, so its α changes little from step to step).
    pub(crate) fn start(
        p: &'p VaultParams,
        limiter: &Limiter,
        f_start: [f64; 2],
        demand: [f64; 2],
        h: f64,
    ) -> (Self, f64) {
        // α rises by at most h / ALPHA_RISE_TIME per step: the limited motion speeds up again gradually,
        // never in a burst (with a force limit, a burst followed by a stop would chatter).
        let a_cap = (limiter.alpha + h / ALPHA_RISE_TIME).min(1.0);
        let a1 = limiter.alpha;
        // The second trial, for the secant: 1 % below (or, near α = 0, 0.01 above).
        let next = if a1 >= 0.02 {
            0.99 * a1
        } else {
            (a1 + 0.01).min(a_cap)
        };
        let s = Self {
            p,
            f_start,
            demand,
            h,
            a_cap,
            trials: 1,
            next,
            prev: None,
            best_in: None,
            least_over: None,
        };
        (s, a1)
    }

    /// The trial `x` of the limits: its step's end within them (within [`LIMIT_TOLERANCE`] below, or at the
    /// cap of α).
    fn within(&self, x: &Trial) -> bool {
        (-LIMIT_TOLERANCE..=0.0).contains(&x.g) || x.a == self.a_cap && x.g <= 0.0
    }

    /// The outcome of the last trial (`None`: the solver could not take it) and what to do next.
    pub(crate) fn after(&mut self, last: Option<Trial>) -> Next {
        if self.trials >= MAX_LIMIT_TRIALS {
            return self.finish(last);
        }
        let Some(x) = last else {
            // The solver could not take this trial: halfway back to the last one it could.
            let back = self.prev.map_or(0.0, |p| p.a);
            self.next = 0.5 * (self.next + back);
            self.trials += 1;
            return Next::Try(self.next);
        };
        if self.within(&x) {
            return self.finish(Some(x));
        }
        if x.g <= 0.0 && self.best_in.is_none_or(|b| x.a > b.a) {
            self.best_in = Some(x);
        }
        if x.g > 0.0 && self.least_over.is_none_or(|b| x.g < b.g) {
            self.least_over = Some(x);
        }
        if let Some(p) = self.prev.filter(|p| p.a != x.a) {
            // The connector force is nearly linear in α over a step: the secant model of F(α) gives the α at
            // the limits.
            let slope = [
                (x.f[0] - p.f[0]) / (x.a - p.a),
                (x.f[1] - p.f[1]) / (x.a - p.a),
            ];
            let (a, feasible) = model_alpha(&AlphaModel {
                p: self.p,
                f_start: self.f_start,
                f: x.f,
                a: x.a,
                slope,
                demand: self.demand,
                h: self.h,
                a_cap: self.a_cap,
            });
            if !feasible && (a - x.a).abs() <= 1e-9 {
                // No α meets the limits and the model settled on the least excess.
                return self.finish(Some(x));
            }
            self.next = a;
        }
        if self.next == x.a {
            // No new point for the secant: move off it.
            self.next = if x.a >= 0.02 {
                0.99 * x.a
            } else {
                (x.a + 0.01).min(self.a_cap)
            };
        }
        self.prev = Some(x);
        self.trials += 1;
        Next::Try(self.next)
    }

    /// The end of the search with the last trial.
    fn finish(&self, last: Option<Trial>) -> Next {
        match last.filter(|x| self.within(x) || self.trials < MAX_LIMIT_TRIALS) {
            Some(x) => Next::Accept(x),
            None => Next::Rerun(self.best_in.or(self.least_over).map_or(self.a_cap, |b| b.a)),
        }
    }
}
