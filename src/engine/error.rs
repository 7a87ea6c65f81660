//! Typed solver errors: the engine never panics on a failed solve, it reports why.

use super::linsolve::LinsolveError;
use std::fmt;

/// Why a static or dynamic solve failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverError {
    /// Newton did not meet the tolerances within the iteration limit (after all step cuts).
    NotConverged {
        /// Time of the step's end (0 in statics).
        time: f64,
        /// Newton iterations done.
        iterations: usize,
        /// Last scaled residual |r|∞ / f_ref.
        residual: f64,
        /// Last increment |Δq|∞ (m or rad).
        increment: f64,
    },
    /// The linear system could not be factorised.
    Linear(LinsolveError),
    /// A non-finite value appeared in the state.
    NotFinite {
        /// Time of the step's end (0 in statics).
        time: f64,
    },
    /// The model or the request is not usable.
    Setup(String),
    /// An element could not be evaluated at an iterate (a hexahedron turned inside out): the step is cut.
    Element {
        /// Time of the step's end (0 in statics).
        time: f64,
        /// What failed.
        error: ElementError,
    },
}

/// Why an element could not be evaluated at a configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementError {
    /// A hexahedron of the continuum pole is inverted: det F ≤ 0.
    Inverted,
}

impl fmt::Display for ElementError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ElementError::Inverted => write!(
                f,
                "an element of the continuum pole is inverted (det F <= 0)"
            ),
        }
    }
}

impl std::error::Error for ElementError {}

impl ElementError {
    /// The solver error of this element failure at time `time`.
    pub fn at(self, time: f64) -> SolverError {
        SolverError::Element { time, error: self }
    }
}

impl fmt::Display for SolverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolverError::NotConverged {
                time,
                iterations,
                residual,
                increment,
            } => write!(
                f,
                "Newton did not converge at t = {time:.6} s after {iterations} iterations \
                 (scaled residual {residual:.3e}, increment {increment:.3e})"
            ),
            // The cause is available as `source()`; it is also spelled out for callers that print one line.
            SolverError::Linear(e) => write!(f, "linear solve failed: {e}"),
            SolverError::NotFinite { time } => write!(f, "non-finite state at t = {time:.6} s"),
            SolverError::Setup(m) => write!(f, "{m}"),
            SolverError::Element { time, error } => write!(f, "at t = {time:.6} s: {error}"),
        }
    }
}

impl std::error::Error for SolverError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SolverError::Linear(e) => Some(e),
            SolverError::Element { error, .. } => Some(error),
            _ => None,
        }
    }
}

impl From<LinsolveError> for SolverError {
    fn from(e: LinsolveError) -> Self {
        SolverError::Linear(e)
    }
}
