//! PoleVault.fmu's model on the generic slave: [`PoleVault`] holds the parameters, the inputs, the vault and
//! what the resources gave (the keyframe sets, the profile table), and implements [`fmi2::CoSimModel`]. Its
//! jobs live in their own files: `access` (values, calculated parameters, outputs and their derivatives),
//! `step` (the communication step), `cosim` (the trait's implementation, which ties them to the description
//! and to `crate::state`, its bytes in FMU states).

mod access;
pub mod cosim;
mod step;

use std::path::PathBuf;
use std::sync::Arc;

use polevault::engine::solid::ProfileTable;
use polevault::vault::{
    InputSample, MotionSource, ProfileSource, ReferenceSet, ReferenceVault, ReferenceVaults, Vault,
    VaultError, VaultParams,
};

use crate::variables::{self, Calculated};

/// The file the reference vault is read from, inside the FMU's `resources/` folder.
pub const REFERENCE_FILE: &str = ReferenceSet::Drucker2018.file_name();
/// The file the profile table of `pole.profile` = table is read from, inside the FMU's `resources/` folder.
pub const PROFILE_FILE: &str = "pole_profile.csv";

/// The model of one PoleVault.fmu instance.
#[derive(Clone, Debug)]
pub struct PoleVault {
    /// The keyframe sets of `vaulter.reference` (read once at fmi2Instantiate; shared by the FMU states).
    pub(crate) reference: Arc<ReferenceVaults>,
    /// The profile table of `pole.profile` = table (`resources/pole_profile.csv`), or why there is none.
    pub(crate) profile: Arc<Result<ProfileTable, String>>,
    /// The parameters as the importer set them ([`PoleVault::effective`] adds the scenario's).
    pub(crate) params: VaultParams,
    /// `vaulter.applyScenario`.
    pub(crate) apply_scenario: bool,
    /// The parameters the importer set (bit k: `PARAMETERS[k]`), which a scenario does not override.
    pub(crate) host_set: u64,
    /// The driver's sample of input.xRel, input.yRel (with their derivatives) and input.release.
    pub(crate) inputs: InputSample,
    /// Answer of fmi2GetBooleanStatus(fmi2Terminated).
    pub(crate) terminate_requested: bool,
    /// The time and the Real outputs ([`variables::real_outputs`] order) at the start of the last successful
    /// fmi2DoStep (empty before the first): the backward difference of fmi2GetRealOutputDerivatives.
    pub(crate) step_start: (f64, Vec<f64>),
    /// Built by fmi2ExitInitializationMode.
    pub(crate) vault: Option<Vault>,
    /// Outputs during initialization mode: a vault built from the current parameters (dropped when one changes).
    pub(crate) preview: Option<Vault>,
    /// The calculated parameters of `params`.
    pub(crate) calc: Option<(VaultParams, Result<Calculated, String>)>,
}

/// Ok when the clock at `t` (an FMU time) resolves the solver time step of `params` (the same rule as the
/// vault's, see [`polevault::vault::TIME_RESOLUTION`]); the error names `what` and its value.
pub(crate) fn check_clock(what: &str, t: f64, params: &VaultParams) -> Result<(), String> {
    polevault::vault::check_time_resolution("t", t, params.solver_time_step).map_err(|e| match e {
        VaultError::InvalidInput { msg, .. } => format!("{what} = {t:e} s refused: {msg}"),
        e => e.to_string(),
    })
}

/// With `pole.profile` = table, an error saying why the FMU has no table (the parameters' own check would
/// only say that none is given).
pub(crate) fn check_profile(
    p: &VaultParams,
    profile: &Result<ProfileTable, String>,
) -> Result<(), String> {
    match (&p.pole_profile, profile) {
        (ProfileSource::Table, Err(why)) => Err(format!(
            "pole.profile = table needs resources/{PROFILE_FILE}: {why}"
        )),
        _ => Ok(()),
    }
}

/// A vault error, with a parameter named by its FMI variable.
pub(crate) fn describe(e: &VaultError) -> String {
    match e {
        VaultError::InvalidParameter { name, msg } => match variables::by_name(name) {
            Some(v) => format!("parameter {} (vr {}): {msg}", v.name, v.vr),
            None => e.to_string(),
        },
        _ => e.to_string(),
    }
}

impl PoleVault {
    /// The model of a fresh instance with these resources.
    fn fresh(reference: Arc<ReferenceVaults>, profile: Arc<Result<ProfileTable, String>>) -> Self {
        let mut params = VaultParams::default();
        params.pole_profile_table = profile.as_ref().as_ref().ok().copied();
        PoleVault {
            reference,
            profile,
            params,
            apply_scenario: false,
            host_set: 0,
            inputs: variables::initial_inputs(),
            terminate_requested: false,
            step_start: (0.0, Vec::new()),
            vault: None,
            preview: None,
            calc: None,
        }
    }

    /// A model without resources: the built-in keyframe sets, no profile table (for tests and tools).
    pub fn builtin() -> Self {
        Self::fresh(
            Arc::new(ReferenceVaults::builtin()),
            Arc::new(Err("no resources".into())),
        )
    }

    /// The parameters as set (without a scenario's; see [`PoleVault::effective`]).
    pub fn params(&self) -> &VaultParams {
        &self.params
    }

    /// The parameters the vault is built with: those set, and with `vaulter.applyScenario` the scenario's of
    /// the keyframe set for every parameter the importer did not set (the scenario read from the keyframe
    /// file in the resources, by the vault's one parser).
    pub fn effective(&self) -> Result<VaultParams, String> {
        let mut p = self.params.clone();
        if !self.apply_scenario {
            return Ok(p);
        }
        let set = self.params.vaulter_reference;
        for (name, value) in self.reference.get(set).scenario() {
            let k = polevault::vault::PARAMETERS
                .iter()
                .position(|i| i.name == name);
            if k.is_some_and(|k| self.host_set & (1 << k) != 0) {
                continue;
            }
            p.set_by_name(name, value).map_err(|e| {
                format!(
                    "the scenario of vaulter.reference = {} ({name}={value}): {e}",
                    set.item_name()
                )
            })?;
        }
        Ok(p)
    }

    /// The vault, from fmi2ExitInitializationMode on.
    pub fn vault(&self) -> Option<&Vault> {
        self.vault.as_ref()
    }

    /// The keyframe sets of `vaulter.reference` as read from the resources.
    pub fn references(&self) -> &ReferenceVaults {
        &self.reference
    }

    /// The profile table of `pole.profile` = table from `<resources>/pole_profile.csv`, or why there is none:
    /// no file to read, or a file that does not parse (an error only when the table is asked for, so that a
    /// broken table does not stop the standard profile).
    fn load_profile(resources: &Result<PathBuf, String>) -> Result<ProfileTable, String> {
        let dir = match resources {
            Ok(d) => d,
            Err(why) => return Err(format!("{why} at fmi2Instantiate")),
        };
        let path = dir.join(PROFILE_FILE);
        match std::fs::read_to_string(&path) {
            Ok(text) => ProfileTable::parse(&text).map_err(|e| format!("{}: {e}", path.display())),
            Err(e) => Err(format!("cannot read {}: {e}", path.display())),
        }
    }

    /// The keyframe sets of `vaulter.reference`, each from its file in the resources
    /// ([`ReferenceVaults::load`]), the built-in one with a warning when it cannot be read. A file that exists
    /// but does not parse is an error.
    fn load_references(
        resources: &Result<PathBuf, String>,
    ) -> Result<(ReferenceVaults, Vec<String>), String> {
        match resources {
            Ok(dir) => ReferenceVaults::load(dir).map_err(|e| e.to_string()),
            Err(why) => Ok((
                ReferenceVaults::builtin(),
                vec![format!(
                    "{why}; using the built-in reference vault {REFERENCE_FILE} (and the other built-in keyframe sets)"
                )],
            )),
        }
    }

    /// The vault at the start of the experiment: with the built-in reference motion it starts from the
    /// reference take-off posture; with an external driver from the relative position on the inputs.
    pub(crate) fn initial_vault(
        &self,
        params: &VaultParams,
        start_time: f64,
    ) -> Result<Vault, VaultError> {
        let reference: &ReferenceVault = self.reference.get(params.vaulter_reference);
        let rel0 = match params.vaulter_motion_source {
            MotionSource::Reference => reference.takeoff_com(),
            MotionSource::External => self.inputs.at(start_time),
        };
        Vault::new_at(params.clone(), reference.clone(), rel0, start_time)
    }
}
