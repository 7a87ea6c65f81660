//! fmu-pack: checks and packs the PoleVault libraries of every platform, the model description, resources and
//! documentation into `PoleVault.fmu` (FMI 2.0 Co-Simulation).
//!
//! - [`model`]: the one module that reads the models' API (PoleVault's constants, any model's typed variable table).
//! - [`binary`]: static checks of each platform's binary with the `object` crate.
//! - [`xml`]: validation of the model description with quick-xml.
//! - [`doc`]: `documentation/index.html`.
//! - [`pack`]: the checks together and the zip.
//! - [`build`]: the host build and the cross builds (`--all-platforms`).

pub mod binary;
pub mod build;
pub mod doc;
pub mod model;
pub mod pack;
pub mod xml;

#[cfg(test)]
pub(crate) mod testlib;

use std::fmt;

pub use model::MODEL_IDENTIFIER;

/// The 34 functions of the FMI 2.0 Co-Simulation ABI (25 common + 9 Co-Simulation); fmpy binds all of them.
pub const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// An fmu-pack failure; the message names what was wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error(String);

impl Error {
    pub fn new(msg: String) -> Self {
        Self(msg)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

#[cfg(test)]
mod tests {
    #[test]
    fn the_function_list_is_complete_and_unique() {
        let set: std::collections::HashSet<_> = super::FMI2_CS_FUNCTIONS.iter().collect();
        assert_eq!(set.len(), 34);
    }
}
