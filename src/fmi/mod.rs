//! The FMI 2.0 Co-Simulation boundary around a [`crate::vault::Vault`]: model identifier `PoleVault`.
//!
//! - [`variables`]: THE variable table (value references, types, causality, units, descriptions, access).
//! - [`model_description`]: `modelDescription.xml` generated from the table.
//! - `instance`: one FMU instance in safe Rust ([`Instance`]) — state machine, variable access, stepping, FMU
//!   states, logging.
//! - `state`: the FMU state and its versioned, self-contained serialized form ([`FORMAT_VERSION`]).
//! - [`ffi`]: the 34 FMI functions, generic over [`Fmi2Instance`] and exported per cdylib by
//!   [`fmi2_exports!`](crate::fmi2_exports) (PoleVault's with the default feature `fmi2-exports`), the C types,
//!   the panic boundary and all unsafe code.
//! - [`abi`]: [`Fmi2Instance`], what an instance offers the C boundary (implemented by [`Instance`] and by
//!   [`cosim::Slave`]).
//! - [`cosim`]: a generic Co-Simulation slave for a [`cosim::CoSimModel`] (the model-specific part: table, get/set,
//!   step, state as numbers) and its modelDescription generator — Vaulter.fmu (`vaulter/`) is one.

#![warn(missing_docs)]

// The C boundary documents each function by its FMI 2.0 name; its owner tracks missing_docs there.
#[forbid(unsafe_code)]
pub mod abi;
#[forbid(unsafe_code)]
pub mod cosim;
#[allow(missing_docs)]
pub mod ffi;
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
    DO_STEP_STATUS, LAST_SUCCESSFUL_TIME, MODEL_EXCHANGE, PENDING_STATUS, REFERENCE_FILE,
    TERMINATED,
};
pub use model_description::{
    guid, model_description_xml, DEFAULT_START_TIME, DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME, GUID,
};
pub use state::{MachineState, FORMAT_VERSION};
pub use variables::{by_name, by_vr, Variable, MODEL_IDENTIFIER, VARIABLES};
