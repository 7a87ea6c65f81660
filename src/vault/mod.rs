//! The vault of Drücker et al. (2018), section 2, on top of the pole engine: vaulter body model, reference
//! vault, motion control (Eq. 3–4), connector release, flight, initial conditions and outcome metrics.
//!
//! Where each job lives:
//! - [`params`](VaultParams): THE parameter list (one declaration per parameter) and its validation.
//! - `body`, `reference`: the 6-segment vaulter of Table 1 and the reference vault (keyframe tables).
//! - `sim`: the [`Vault`] — construction of the initial state and the stepping loop.
//! - `rig`: the engine model (pole, pin, mass, connector) and where its parts sit.
//! - `profile`: the pole as built — taper, stiffness bump, pre-bend, the flex test and the calibration of E.
//! - `losses`: the losses the paper leaves out (pole damping, plant, box friction), off by default.
//! - `presim`: the pre-simulation of section 2.4 and the cubic fit of the initial pole velocity.
//! - `sensor`: the Eq. (3) readings φ, h_m,rel and the tracking filter of φ.
//! - `control`: THE control law — phases, Eq. (4) f(φ) / f(h_m,rel), the switch and the release rule.
//! - `events`: location of the switch and the release inside a step.
//! - `outputs`: the [`Outputs`] a vault reports and the running metrics.
//! - `history`: runs with recorded outputs.
//! - `state`: the serialized state (one field list for writing and reading) and its version.
//! - `serial`: the little-endian writer and checked reader shared by vault and FMU states.

mod body;
mod control;
mod events;
mod history;
mod losses;
mod outputs;
mod params;
mod presim;
mod profile;
mod reference;
mod rig;
mod sensor;
pub(crate) mod serial;
mod sim;
mod snapshot;
mod state;

pub use body::{com, segment_endpoints, segment_positions, total_mass, Posture, Segment, SEGMENTS};
pub use control::{Events, Phase, Readings, Technique};
pub use losses::BOX_FRICTION_RATE;
pub use outputs::{Outputs, N_SHAPE_STATIONS};
pub(crate) use params::for_each_parameter;
pub use params::{
    field_name_of, MotionSource, ParamInfo, ParamKind, ParamValue, PoleModel, PoleVelocity,
    ProfileSource, Range, ReferenceSet, StiffnessFrom, VaultParams, FLEX_TEST_GRAVITY,
    FLEX_TEST_MASS, PARAMETERS,
};
pub use presim::PoleProfile;
pub use profile::MAX_PRE_BEND;
pub use reference::{Interpolation, Keyframe, ReferenceVault, ReferenceVaults};
pub use sensor::SENSOR_TIME_CONSTANT;
pub(crate) use sim::check_time_resolution;
pub use sim::{time_resolution, LogKind, Vault, TIME_RESOLUTION};
pub(crate) use state::STATE_VERSION;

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

impl std::error::Error for VaultError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            VaultError::Solver { source, .. } => Some(source),
            _ => None,
        }
    }
}
