//! A generic FMI 2.0 Co-Simulation layer that knows no model. A model implements [`CoSimModel`] (its
//! variable table, values, step and state as bytes); [`Slave<M>`] is then a complete instance — the state
//! machine as masks of allowed states, type, causality and argument checks, all-or-nothing calls, FMU states
//! and their framing, logging — and `fmi2::fmi2_exports!(MyModel);` at the root of a cdylib makes it an FMU
//! with the C boundary of [`ffi`]: one panic boundary, a per-instance lock, generation-checked FMU-state
//! handles, outputs written with `ptr::write`, fallible allocation for every size the host controls.
//! [`model_description_xml`] writes the model's modelDescription.xml from its table, and
//! [`guid_const!`] gives its GUID from the committed text at compile time.
//!
//! - [`status`]: status codes, the state machine and its masks, failures, the logger.
//! - [`variable`]: the variable-table types.
//! - [`model`]: the [`CoSimModel`] trait, the description header, the seam's typed errors.
//! - [`slave`]: the generic instance.
//! - [`model_description`]: the one modelDescription.xml writer.
//! - [`ffi`]: the C ABI — all the unsafe code of the crate.

#![warn(missing_docs)]

#[allow(missing_docs)]
pub mod ffi;
#[forbid(unsafe_code)]
mod guid;
#[forbid(unsafe_code)]
pub mod model;
#[forbid(unsafe_code)]
pub mod model_description;
#[forbid(unsafe_code)]
pub mod slave;
#[forbid(unsafe_code)]
pub mod status;
#[forbid(unsafe_code)]
mod uri;
#[forbid(unsafe_code)]
pub mod variable;

pub use guid::{fnv1a64, guid_of, guid_of_text};
pub use model::{
    CoSimModel, Context, Description, ModelError, StepError, StepLog, LOG_ERROR, LOG_WARNING,
};
pub use model_description::model_description_xml;
pub use slave::{check_bounds, Instantiate, Slave, Snapshot, StateSlot};
pub use status::{
    masks, Arg, ArgError, Fail, Logger, MachineState, Res, Status, CO_SIMULATION, DO_STEP_STATUS,
    LAST_SUCCESSFUL_TIME, MODEL_EXCHANGE, PENDING_STATUS, TERMINATED,
};
pub use uri::file_uri_to_path;
pub use variable::{
    by_name, by_vr, default_structure, index_of, Causality, EnumItem, EnumType, Initial,
    ModelStructure, Start, UnitDef, VarType, Variability, Variable,
};
