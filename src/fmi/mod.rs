//! The FMI 2.0 Co-Simulation boundary around a [`crate::vault::Vault`]: model identifier `PoleVault`.
//!
//! - [`variables`]: THE variable table (value references, types, causality, units, descriptions, access).
//! - [`model_description`]: `modelDescription.xml` generated from the table.
//! - `instance`: one FMU instance in safe Rust ([`Instance`]) — state machine, variable access, stepping, FMU
//!   states, logging.
//! - `state`: the FMU state and its versioned, self-contained serialized form ([`FORMAT_VERSION`]).
//! - [`ffi`]: the 34 exported `extern "C"` functions, the C types, the panic boundary and all unsafe code.

#![warn(missing_docs)]

// The C boundary documents each function by its FMI 2.0 name; its owner tracks missing_docs there.
#[allow(missing_docs)]
pub mod ffi;
#[forbid(unsafe_code)]
pub mod abi;
#[forbid(unsafe_code)]
pub mod cosim;
#[forbid(unsafe_code)]
mod instance;
#[forbid(unsafe_code)]
pub mod model_description;
#[forbid(unsafe_code)]
mod state;
#[forbid(unsafe_code)]
pub mod variables;

pub use abi::Fmi2Instance;
pub use instance::{
    file_uri_to_path, masks, Arg, Instance, Logger, NullArg, StateHandle, Status, CO_SIMULATION,
    DO_STEP_STATUS, LAST_SUCCESSFUL_TIME, MODEL_EXCHANGE, PENDING_STATUS, REFERENCE_FILE, TERMINATED,
};
pub use model_description::{
    guid, model_description_xml, DEFAULT_START_TIME, DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME, GUID,
};
pub use state::{MachineState, FORMAT_VERSION};
pub use variables::{by_name, by_vr, Variable, MODEL_IDENTIFIER, VARIABLES};
