//! The errors of a vault: [`VaultError`], every variant naming what was wrong.

use crate::engine::SolverError;
use std::fmt;

/// Everything that can go wrong in a vault; every variant names what was wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum VaultError {
    /// A parameter is out of range; `name` is its public (FMI) name.
    InvalidParameter {
        /// Public name of the parameter (`solver.timeStep`).
        name: &'static str,
        /// What is wrong with its value.
        msg: String,
    },
    /// No parameter has this public name.
    UnknownParameter(String),
    /// An external input or a requested time cannot be used.
    InvalidInput {
        /// The input (`input.xRel`, `t_end`, …).
        name: &'static str,
        /// What is wrong with it.
        msg: String,
    },
    /// The reference vault data could not be read.
    Reference(String),
    /// The engine did not converge even after cutting the step; the state is as before the call.
    Solver {
        /// Vault time at the start of the failed step.
        time: f64,
        /// What was being solved ("step", "pre-simulation", "flex test", …).
        context: &'static str,
        /// The engine's error.
        source: SolverError,
    },
    /// A serialized state is malformed or holds a value that would be refused.
    State(String),
}

impl fmt::Display for VaultError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VaultError::InvalidParameter { name, msg } => {
                write!(f, "invalid parameter {name}: {msg}")
            }
            VaultError::UnknownParameter(name) => write!(f, "no parameter is named {name:?}"),
            VaultError::InvalidInput { name, msg } => write!(f, "invalid input {name}: {msg}"),
            VaultError::Reference(m) => write!(f, "reference vault: {m}"),
            VaultError::Solver {
                time,
                context,
                source,
            } => write!(f, "solver failed at t = {time} s ({context}): {source}"),
            VaultError::State(m) => write!(f, "serialized state: {m}"),
        }
    }
}

/// The [`VaultError::Solver`] of a solver failure at `time` in `context` (for `map_err`).
pub(crate) fn solver_err(context: &'static str, time: f64) -> impl Fn(SolverError) -> VaultError {
    move |source| VaultError::Solver {
        time,
        context,
        source,
    }
}

impl std::error::Error for VaultError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            VaultError::Solver { source, .. } => Some(source),
            _ => None,
        }
    }
}
