//! The Newton–Raphson driver shared by statics and dynamics: one loop, one convergence test.
//!
//! A [`NewtonProblem`] assembles its scaled right-hand side at the current iterate and reports the residual
//! measures ([`Residual`]); the driver decides, and if not converged asks the problem to solve for and apply a
//! correction, which reports its largest dof increment. Converged when, after at least one correction,
//!
//! ```text
//! increment ≤ tol · L,   |r|∞ / f_ref ≤ max(tol, floor),   |g|∞ ≤ tol · L,
//! floor = ROUND_OFF_FACTOR · ε · k_ref · L / f_ref
//! ```
//!
//! or, from the third correction on, with the increment test replaced by a stalled increment (at least half
//! the previous one) while |r|∞ / f_ref ≤ STALLED_RESIDUAL · tol: that increment is the solve's round-off.
//!
//! with L the length scale, f_ref the largest force magnitude in the balance and k_ref the stiffness through
//! which position round-off is seen (EA/l0, plus c_a·M in dynamics). A non-finite residual or increment is
//! divergence and ends the loop at once; so does the iteration limit. The problem's state is left at the last
//! iterate: restoring it is the caller's business.
//!
//! Work the test lets the problem skip: an iterate can only pass after a correction within the tolerance (or
//! a stalled one), so only then may its matrix go unused, and the driver asks for the residual alone
//! (`residual(false)`; a problem whose residual alone is the same as with the matrix — the beam models —
//! then skips the matrix, and assembles it if the test fails after all). And a problem that allows it
//! ([`NewtonProblem::can_reuse`], dynamics with `Dynamics::set_factorization_reuse`) solves the correction
//! after one below `REUSE_INCREMENT · L` with the factorisation of the one before (modified Newton; never
//! twice in a row).

use super::error::SolverError;

/// Slack on the round-off floor of the residual: positions carry about ε·L of round-off each, summed over a
/// handful of terms per row and seen through the largest stiffness; 16 ε leaves room for that sum without
/// accepting a residual that is still falling.
const ROUND_OFF_FACTOR: f64 = 16.0;

/// A residual this far below the tolerance (as a fraction of it) with increments that stopped falling is
/// converged: the increments are then the round-off of the solve.
const STALLED_RESIDUAL: f64 = 0.01;

/// An increment below this fraction of the length scale lets the next correction use the factorisation of
/// the one before (see [`solve_with`]).
const REUSE_INCREMENT: f64 = 1e-4;

/// Smallest force scale divided by: keeps the scaled residual finite when every force is zero (an unloaded
/// model in its reference state), where the absolute residual is then zero as well.
const TINY_FORCE: f64 = 1e-300;

/// Newton settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSettings {
    /// Relative tolerance on the residual (to the largest force) and the increment (to `length_scale`).
    pub tol: f64,
    /// Largest number of corrections per solve (per time step in dynamics).
    pub max_iter: usize,
    /// How many times a time step may be halved (dynamics only).
    pub max_cuts: usize,
    /// Length that scales the increment tolerance (e.g. the pole length).
    pub length_scale: f64,
}

impl Default for NewtonSettings {
    /// 1e-8: well below the discretisation error of any mesh and step the vault uses, well above the round-off
    /// floor. 25 iterations: a converging step takes 1–4, a step that needs more is better cut in half; 6 cuts
    /// take a step down to 1/64 of its size.
    fn default() -> Self {
        Self {
            tol: 1e-8,
            max_iter: 25,
            max_cuts: 6,
            length_scale: 1.0,
        }
    }
}

/// The residual measures of one iterate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Residual {
    /// |r|∞ of the dof rows (unscaled force).
    pub r_max: f64,
    /// The force scale f_ref.
    pub f_ref: f64,
    /// |g|∞ of the active constraint rows (length).
    pub g_max: f64,
    /// The stiffness k_ref through which position round-off enters the residual.
    pub k_ref: f64,
}

/// One nonlinear solve as the driver sees it.
pub(crate) trait NewtonProblem {
    /// Assembles the right-hand side at the current iterate, and the matrix if `matrix` (the driver passes
    /// false only where the iterate may pass the convergence test, so that the matrix may not be needed: a
    /// problem that skips it must assemble it in [`correct`](Self::correct), with the same right-hand side);
    /// returns its residual measures, or the element error that makes the iterate unusable (the step is then
    /// cut).
    fn residual(&mut self, matrix: bool) -> Result<Residual, super::error::ElementError>;
    /// Factorises, solves and applies the correction; returns the largest dof increment |Δq|∞.
    fn correct(&mut self) -> Result<f64, SolverError>;
    /// Whether the problem can solve with the factorisation of the previous correction (modified Newton,
    /// [`correct_reusing`](Self::correct_reusing)).
    fn can_reuse(&self) -> bool {
        false
    }
    /// [`correct`](Self::correct) with the factorisation of the previous correction of this solve; only called
    /// when [`can_reuse`](Self::can_reuse), after a `residual(false)`.
    fn correct_reusing(&mut self) -> Result<f64, SolverError> {
        self.correct()
    }
}

/// The convergence test the driver applies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Convergence {
    /// The engine's test of the module docs (statics and dynamics of a [`Model`](super::Model)).
    Scaled,
    /// The stand-alone continuum's test (`solid::SolidStatics`): `r_max / f_ref < tol` at any iterate (the
    /// problem reports Euclidean norms), or, from the second correction on, an increment below `increment`
    /// (where the residual stalls at round-off).
    Relative {
        /// The increment tolerance |Δu|∞ (m).
        increment: f64,
    },
}

/// Runs Newton on `p` until convergence; returns the number of corrections. `time` labels the errors.
pub(crate) fn solve(
    p: &mut impl NewtonProblem,
    s: &NewtonSettings,
    time: f64,
) -> Result<usize, SolverError> {
    solve_with(p, s, Convergence::Scaled, time)
}

/// [`solve`] with the convergence test `rule`.
pub(crate) fn solve_with(
    p: &mut impl NewtonProblem,
    s: &NewtonSettings,
    rule: Convergence,
    time: f64,
) -> Result<usize, SolverError> {
    let (tol, l) = (s.tol, s.length_scale);
    let mut increment = f64::INFINITY;
    let mut previous = f64::INFINITY;
    let mut reused = false;
    let reusable = p.can_reuse() && rule == Convergence::Scaled;
    for it in 0..=s.max_iter {
        // Modified Newton: once a correction was below REUSE_INCREMENT · L, the matrix of the iterate before it
        // still solves the next one (its error is of the order of that increment times the correction, far
        // below the tolerance), so the factorisation is used again — not twice in a row, so that a correction
        // that does not contract is followed by a fresh matrix.
        let reuse = reusable && it > 0 && !reused && increment <= REUSE_INCREMENT * l;
        // The iterate can only pass the test below after a correction within the tolerance or a stalled one
        // (Scaled), so only then may its matrix go unused: the problem may skip it (one assembly of the
        // matrix per converged solve saved; a test that then fails costs the problem a second assembly).
        let may_converge = match rule {
            Convergence::Scaled => {
                it > 0 && (increment <= tol * l || (it >= 3 && increment >= 0.5 * previous))
            }
            Convergence::Relative { .. } => true,
        };
        let r = p
            .residual(!may_converge && !reuse)
            .map_err(|error| SolverError::Element { time, error })?;
        let f_ref = r.f_ref.max(TINY_FORCE);
        let residual = r.r_max / f_ref;
        if !residual.is_finite() {
            return Err(SolverError::NotFinite { time });
        }
        let floor = ROUND_OFF_FACTOR * f64::EPSILON * r.k_ref * l / f_ref;
        // An increment that no longer falls while the residual sits far below the tolerance is round-off of
        // the linear solve, not a correction: the iterate is converged (a case seen in a vault: 25 iterations at
        // a scaled residual of 2.2e-11 with increments of 5e-7 were rejected).
        let stalled = it >= 3 && residual <= STALLED_RESIDUAL * tol && increment >= 0.5 * previous;
        let converged = match rule {
            Convergence::Scaled => {
                it > 0
                    && (increment <= tol * l || stalled)
                    && residual <= tol.max(floor)
                    && r.g_max <= tol * l
            }
            Convergence::Relative { increment: du_tol } => {
                residual < tol || (it >= 2 && increment < du_tol)
            }
        };
        if converged {
            return Ok(it);
        }
        if it == s.max_iter {
            return Err(SolverError::NotConverged {
                time,
                iterations: it,
                residual,
                increment,
            });
        }
        previous = increment;
        increment = if reuse {
            p.correct_reusing()?
        } else {
            p.correct()?
        };
        reused = reuse;
        if !increment.is_finite() {
            return Err(SolverError::NotFinite { time });
        }
    }
    unreachable!("the loop returns on its last iteration")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A problem whose residual and increments follow given sequences.
    struct Scripted {
        residual: f64,
        increments: Vec<f64>,
        k: usize,
    }

    impl NewtonProblem for Scripted {
        fn residual(&mut self, _: bool) -> Result<Residual, crate::engine::error::ElementError> {
            Ok(Residual {
                r_max: self.residual * 1e3,
                f_ref: 1e3,
                g_max: 0.0,
                k_ref: 1.0,
            })
        }
        fn correct(&mut self) -> Result<f64, SolverError> {
            self.k += 1;
            Ok(self.increments[(self.k - 1).min(self.increments.len() - 1)])
        }
    }

    fn run(residual: f64, increments: &[f64]) -> Result<usize, SolverError> {
        let s = NewtonSettings {
            length_scale: 4.2,
            ..NewtonSettings::default()
        };
        solve(
            &mut Scripted {
                residual,
                increments: increments.to_vec(),
                k: 0,
            },
            &s,
            0.0,
        )
    }

    #[test]
    fn a_stalled_increment_at_a_residual_far_below_the_tolerance_is_converged() {
        // The stalled case: scaled residual 2.2e-11, increments stuck at 5e-7 (tol·L = 4.2e-8).
        assert_eq!(run(2.2e-11, &[5.0e-7]).unwrap(), 3);
        // Falling increments are followed to the tolerance as before.
        assert_eq!(run(2.2e-11, &[1e-3, 1e-5, 1e-7, 1e-9]).unwrap(), 4);
        // A residual only just below the tolerance does not excuse large increments.
        assert!(matches!(
            run(5e-9, &[5.0e-7]),
            Err(SolverError::NotConverged { .. })
        ));
    }
}
