//! The vault of Drücker et al. (2018), section 2, on top of the pole engine: vaulter body model, reference
//! vault, motion control (Eq. 3–4), connector release, flight, initial conditions and outcome metrics.
//!
//! Where each job lives (each file imports only files below it in this list):
//! - `error`, `clock`, `serial`: [`VaultError`], the time resolution a clock must have, the little-endian
//!   writer and checked reader shared by vault and FMU states.
//! - [`params`](VaultParams): THE parameter list (one declaration per parameter) and its validation (a
//!   folder: `value`, `enums`, `list`, `checks`).
//! - `body`, `reference`: the 6-segment vaulter of Table 1 and the reference vault (keyframe tables).
//! - `profile`, `rig`, `losses`, `presim`: the pole as built, the engine model, the losses, the
//!   pre-simulation of section 2.4.
//! - `sensor`: the Eq. (3) readings φ, h_m,rel and the tracking filter of φ.
//! - `input`: the external inputs — the driver's samples ([`InputSample`]) and the predictor of the motion.
//! - `limiter`: the muscle limiter and the search for a limited step's progress factor.
//! - `control`: THE control law — phases, Eq. (4), the switch, the release rule and the prescription of a
//!   step; `events`: location of the switch and the release inside a step; `technique`: the law stand-alone.
//! - `outputs`: the [`Outputs`] a vault reports and the running metrics.
//! - `snapshot`: THE rollback (engine checkpoint and the vault's records).
//! - `state`: the serialized state (one field list for writing and reading) and its version, over the
//!   vault's parts (it knows no [`Vault`]).
//! - `sim`: the [`Vault`], all of its `impl` — construction, THE time grid, the stepping loop that drives the
//!   engine, and its serialized form (through `state`).

mod body;
mod clock;
mod control;
pub mod enumerations;
mod error;
mod events;
mod input;
mod limiter;
mod losses;
mod outputs;
mod params;
mod presim;
mod profile;
mod reference;
mod rig;
mod sensor;
pub mod serial;
mod sim;
mod snapshot;
mod state;
mod technique;

pub use crate::for_each_parameter;
pub use body::{com, segment_endpoints, segment_positions, total_mass, Posture, Segment, SEGMENTS};
pub use clock::check_time_resolution;
pub use clock::{time_resolution, TIME_RESOLUTION};
pub use control::Phase;
pub use error::VaultError;
pub use input::{InputSample, INPUT_TRANSITION_TIME};
pub use losses::BOX_FRICTION_RATE;
pub use outputs::{Outputs, N_SHAPE_STATIONS, VALID_X};
pub use params::{
    field_name_of, Interpolation, MotionSource, ParamInfo, ParamKind, ParamValue, PoleModel,
    PoleVelocity, ProfileSource, Range, ReferenceSet, StiffnessFrom, VaultParams, MAX_PRE_BEND,
    PARAMETERS,
};
pub use presim::PoleProfile;
pub use profile::{FLEX_TEST_GRAVITY, FLEX_TEST_MASS};
pub use reference::{Keyframe, ReferenceVault, ReferenceVaults};
pub use sensor::SENSOR_TIME_CONSTANT;
pub use sim::{LogKind, Vault, BLOCK_STEPS};
pub use state::STATE_VERSION;
pub use technique::{Events, Readings, Technique};
