//! [`PoleVault`] as an [`fmi2::CoSimModel`]: the trait's methods on the model's own jobs (`access`, `step`),
//! its description and GUID (`crate::description`) and its bytes in FMU states (`crate::state`); and
//! PoleVault.fmu's `modelDescription.xml`, written by fmi2's generic writer.

use std::path::PathBuf;
use std::sync::Arc;

use fmi2::{CoSimModel, Context, Description, ModelError, Start, StepError, StepLog, Variable};
use polevault::vault::MotionSource;

use super::{check_clock, check_profile, describe, PoleVault};
use crate::variables::{self, Binding, VARIABLES};

/// The model description of PoleVault.fmu with its compiled-in GUID.
pub fn model_description_xml() -> String {
    model_description_xml_with_guid(crate::description::GUID)
}

/// The model description with `guid` (to compute the GUID of a changed table).
pub fn model_description_xml_with_guid(guid: &str) -> String {
    fmi2::model_description_xml::<PoleVault>(guid)
}

/// PoleVault.fmu's instance: the generic slave of [`PoleVault`].
pub type Instance = fmi2::Slave<PoleVault>;

impl CoSimModel for PoleVault {
    type Binding = Binding;
    const MAGIC: u64 = 0x504f_4c45_5641_554c; // "POLEVAUL"
    const STATE_MAGIC: [u8; 8] = *b"PVFMUST\0";
    const STATE_VERSION: u32 = crate::state::FORMAT_VERSION;

    fn guid() -> &'static str {
        crate::description::GUID
    }
    fn description() -> &'static Description {
        &crate::description::DESCRIPTION
    }
    fn variables() -> &'static [Variable<Binding>] {
        VARIABLES
    }
    fn start(v: &Variable<Binding>) -> Option<Start> {
        variables::start(v)
    }
    fn model_structure() -> fmi2::ModelStructure {
        crate::description::model_structure()
    }

    fn instantiate(resources: Result<PathBuf, String>) -> Result<(Self, Vec<String>), ModelError> {
        let (reference, warnings) = Self::load_references(&resources)?;
        let profile = Self::load_profile(&resources);
        Ok((
            Self::fresh(Arc::new(reference), Arc::new(profile)),
            warnings,
        ))
    }

    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ModelError> {
        check_clock("startTime", start, &self.params)?;
        if let Some(stop) = stop {
            check_clock("stopTime", stop, &self.params)?;
        }
        // Inputs given before the experiment is set up hold at its start.
        self.inputs.t_set = start;
        Ok(())
    }

    fn get(&mut self, v: &Variable<Binding>, cx: &Context) -> Result<f64, ModelError> {
        self.read(v, cx).map_err(ModelError::Message)
    }

    fn set(
        &mut self,
        values: &[(&'static Variable<Binding>, f64)],
        cx: &Context,
    ) -> Result<(), ModelError> {
        self.write(values, cx)
    }

    fn set_input_derivatives(
        &mut self,
        values: &[(&'static Variable<Binding>, i32, f64)],
        cx: &Context,
    ) -> Result<(), ModelError> {
        self.write_derivatives(values, cx)
    }

    fn output_derivatives(
        &mut self,
        vars: &[(&'static Variable<Binding>, i32)],
        out: &mut [f64],
        cx: &Context,
    ) -> Result<(), ModelError> {
        self.derivatives(vars, out, cx).map_err(ModelError::Message)
    }

    fn initialize(&mut self, cx: &Context) -> Result<Vec<String>, ModelError> {
        let params = self.effective()?;
        check_profile(&params, &self.profile)?;
        // The time step may have changed since fmi2SetupExperiment.
        params.validate().map_err(|e| describe(&e))?;
        check_clock("startTime", cx.start_time, &params)?;
        let vault = match self.preview.take() {
            Some(v) => v,
            None => self
                .initial_vault(&params, cx.start_time)
                .map_err(|e| describe(&e))?,
        };
        self.vault = Some(vault);
        self.params = params;
        self.terminate_requested = false;
        // A keyframe set made for a scenario of parameters: say where this instance departs from it (an
        // external driver does not use the keyframes).
        let set = self.params.vaulter_reference;
        if self.params.vaulter_motion_source == MotionSource::External {
            return Ok(Vec::new());
        }
        let differ = self.params.scenario_differences(self.reference.get(set));
        Ok(set
            .scenario_warning("this instance", &differ)
            .into_iter()
            .collect())
    }

    fn do_step(
        &mut self,
        cx: &Context,
        t_end: f64,
        log: &mut dyn StepLog,
    ) -> Result<(), StepError> {
        self.step(cx, t_end, log)
    }

    fn terminated(&self) -> bool {
        self.terminate_requested
    }

    fn save(&self, out: &mut Vec<u8>) {
        crate::state::save(self, out)
    }

    fn load(fresh: &Self, bytes: &[u8], cx: &Context) -> Result<Self, ModelError> {
        crate::state::load(fresh, bytes, cx).map_err(ModelError::Message)
    }
}
