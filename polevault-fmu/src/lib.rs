//! PoleVault.fmu: the vault of [`polevault`] as an FMI 2.0 Co-Simulation model on the generic layer
//! [`fmi2`], and its shared library (model identifier `PoleVault`). Only what is PoleVault's lives here:
//!
//! - [`variables`]: THE variable table (value references, types, causality, units, descriptions, bindings),
//!   the log categories and units; the parameters generated from the vault's one parameter list.
//! - [`description`]: the header of modelDescription.xml, the model structure and the GUID.
//! - [`model`]: [`PoleVault`], the [`fmi2::CoSimModel`] — values, outputs and their derivatives, the step.
//! - `state`: its bytes in serialized FMU states.
//!
//! The state machine, the checks every FMU makes, FMU states, logging and the C boundary are `fmi2`'s; this
//! crate exports them for [`PoleVault`] with `fmi2::fmi2_exports!` below.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod description;
pub mod model;
mod state;
pub mod variables;

pub use description::{guid, DEFAULT_START_TIME, DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME, GUID};
pub use model::cosim::{model_description_xml, model_description_xml_with_guid, Instance};
pub use model::{PoleVault, PROFILE_FILE, REFERENCE_FILE};
pub use state::FORMAT_VERSION;
pub use variables::{by_name, by_vr, Variable, MODEL_IDENTIFIER, VARIABLES};

fmi2::fmi2_exports!(PoleVault);
