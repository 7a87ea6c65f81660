//! The vault of Drücker et al. (2018), section 2, on top of the pole engine: vaulter body model, reference
//! vault, motion control (Eq. 3–4), connector release, flight, initial conditions and outcome metrics.

mod body;
mod params;
mod reference;
pub mod serial;
mod sim;

pub use body::{com, segment_endpoints, segment_positions, total_mass, Posture, Segment, SEGMENTS};
pub use params::{MotionSource, PoleVelocity, VaultParams};
pub use reference::{Interpolation, Keyframe, ReferenceVault};
pub use sim::{
    LogKind, Outputs, Phase, PoleProfile, Vault, N_SHAPE_STATIONS, SENSOR_TIME_CONSTANT,
};

use std::fmt;

/// Everything that can go wrong in a vault; every variant names what was wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum VaultError {
    /// A parameter is out of range.
    InvalidParameter { name: &'static str, msg: String },
    /// An external input cannot be used.
    InvalidInput { name: &'static str, msg: String },
    /// The reference vault data could not be read.
    Reference(String),
    /// The engine did not converge even after cutting the step; the state is as before the call.
    Solver { time: f64, msg: String },
    /// A serialized state is malformed.
    State(String),
}

impl fmt::Display for VaultError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VaultError::InvalidParameter { name, msg } => {
                write!(f, "invalid parameter {name}: {msg}")
            }
            VaultError::InvalidInput { name, msg } => write!(f, "invalid input {name}: {msg}"),
            VaultError::Reference(m) => write!(f, "reference vault: {m}"),
            VaultError::Solver { time, msg } => write!(f, "solver failed at t = {time} s: {msg}"),
            VaultError::State(m) => write!(f, "serialized state: {m}"),
        }
    }
}

impl std::error::Error for VaultError {}
