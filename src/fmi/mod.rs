//! The FMI 2.0 Co-Simulation boundary around a [`crate::vault::Vault`]: model identifier `PoleVault`.
//!
//! - [`variables`]: THE variable table (value references, types, causality, units, descriptions, access).
//! - [`model_description`]: `modelDescription.xml` generated from the table.
//! - [`instance`]: one FMU instance in safe Rust — state machine, variable access, stepping, FMU states, logging.
//! - [`state`]: the FMU state and its versioned, self-contained serialized form.
//! - [`ffi`]: the 34 exported `extern "C"` functions, the C types, the panic boundary and all unsafe code.

pub mod ffi;
pub mod instance;
pub mod model_description;
pub mod state;
pub mod variables;

pub use instance::{Instance, Logger, Status};
pub use model_description::{
    guid, model_description_xml, DEFAULT_START_TIME, DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME, GUID,
};
pub use state::MachineState;
pub use variables::{by_name, by_vr, Variable, MODEL_IDENTIFIER, VARIABLES};
