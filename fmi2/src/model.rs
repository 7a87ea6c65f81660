//! What a model gives the generic slave: the [`CoSimModel`] trait (its table, its values, its step, its state
//! as bytes), the header of its model description ([`Description`]) and the typed errors of the seam. The
//! slave does everything the standard asks of every FMU — the state machine, type, causality and bound checks,
//! all-or-nothing calls, FMU states and their framing, logging — and asks the model only what is its own.

use std::path::PathBuf;

use crate::status::MachineState;
use crate::variable::{EnumType, ModelStructure, Start, UnitDef, Variable};

/// What modelDescription.xml says besides the variables.
pub struct Description {
    /// modelName.
    pub model_name: &'static str,
    /// modelIdentifier (the name of the shared library).
    pub model_identifier: &'static str,
    /// description.
    pub description: &'static str,
    /// version.
    pub version: &'static str,
    /// license.
    pub license: &'static str,
    /// generationTool.
    pub generation_tool: &'static str,
    /// Units used by the variables.
    pub units: &'static [UnitDef],
    /// Enumeration types (TypeDefinitions) the variables declare.
    pub enumerations: &'static [EnumType],
    /// Every log category (name, description): `logStatusError` first, `logStatusWarning` second, then the
    /// model's own (which [`StepLog`] addresses by their index in this list).
    pub log_categories: &'static [(&'static str, &'static str)],
    /// DefaultExperiment: start, stop, step.
    pub default_experiment: [f64; 3],
    /// The highest order of fmi2SetRealInputDerivatives the model takes (0: none).
    pub max_input_derivative_order: i32,
    /// maxOutputDerivativeOrder.
    pub max_output_derivative_order: i32,
}

/// Index of `logStatusError` in [`Description::log_categories`].
pub const LOG_ERROR: usize = 0;
/// Index of `logStatusWarning` in [`Description::log_categories`].
pub const LOG_WARNING: usize = 1;

/// Why the model refused something: the message, or the message about one variable (which the slave names
/// by its FMI name and value reference).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ModelError {
    /// A message as it stands.
    Message(String),
    /// About the variable with this value reference.
    Variable {
        /// Its value reference.
        vr: u32,
        /// What is wrong with it.
        message: String,
    },
}

impl ModelError {
    /// A message as it stands.
    pub fn msg(m: impl Into<String>) -> Self {
        ModelError::Message(m.into())
    }
    /// About the variable `vr`.
    pub fn var(vr: u32, m: impl Into<String>) -> Self {
        ModelError::Variable {
            vr,
            message: m.into(),
        }
    }
}

impl From<String> for ModelError {
    fn from(m: String) -> Self {
        ModelError::Message(m)
    }
}

impl From<&str> for ModelError {
    fn from(m: &str) -> Self {
        ModelError::Message(m.to_owned())
    }
}

/// Why a step failed: discarded (the model is as before the step and may retry) or an error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StepError {
    /// fmi2Discard: the step could not be taken (the message says why; the slave adds where).
    Discard(String),
    /// fmi2Error: the step failed (the slave adds where).
    Error(String),
    /// fmi2Error: the step was not even tried, for a reason about the call itself (logged as it stands).
    Refused(String),
}

/// Where the slave is when it asks the model: the state machine and the experiment's times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Context {
    /// The state of the state machine.
    pub machine: MachineState,
    /// startTime of fmi2SetupExperiment.
    pub start_time: f64,
    /// stopTime, if defined.
    pub stop_time: Option<f64>,
    /// The FMU's time (the last communication point reached).
    pub time: f64,
}

/// The log of a step, by category index of [`Description::log_categories`].
pub trait StepLog {
    /// Whether a message of `category` reaches the logger (to skip formatting it otherwise).
    fn enabled(&self, category: usize) -> bool;
    /// Logs `message` in `category` (prefixed with the function's name by the slave).
    fn log(&mut self, category: usize, message: &str);
}

/// The model-specific part of a Co-Simulation FMU. Every method that changes the model either succeeds or
/// leaves it as it was.
pub trait CoSimModel: Clone + Send + 'static {
    /// How a variable of the table is read and written (the model's own; the slave never looks at it).
    type Binding: Copy + Send + Sync + 'static;
    /// Magic of the C component (8 ASCII bytes, distinct per model).
    const MAGIC: u64;
    /// Magic of its serialized FMU states.
    const STATE_MAGIC: [u8; 8];
    /// Version of the serialized model state.
    const STATE_VERSION: u32;

    /// The GUID (the hash of the committed model description, [`crate::guid_of_text`]).
    fn guid() -> &'static str;
    /// modelDescription.xml's header data.
    fn description() -> &'static Description;
    /// The variable table, sorted by value reference.
    fn variables() -> &'static [Variable<Self::Binding>];
    /// The start value of a parameter or input.
    fn start(v: &Variable<Self::Binding>) -> Option<Start>;
    /// The model structure; by default every output depends on no input directly and every initial unknown
    /// (outputs and calculated parameters) on every parameter and input.
    fn model_structure() -> ModelStructure {
        crate::variable::default_structure(Self::variables())
    }

    /// The model at fmi2Instantiate; `resources` is the instance's resource directory, or why there is none
    /// (fmuResourceLocation NULL or not a file URI). Each returned string is a warning to log.
    fn instantiate(resources: Result<PathBuf, String>) -> Result<(Self, Vec<String>), ModelError>;
    /// fmi2SetupExperiment (the times are checked by the slave).
    fn setup_experiment(&mut self, _start: f64, _stop: Option<f64>) -> Result<(), ModelError> {
        Ok(())
    }
    /// The value of `v` (every type as f64); from fmi2EnterInitializationMode on, outputs too.
    fn get(&mut self, v: &Variable<Self::Binding>, cx: &Context) -> Result<f64, ModelError>;
    /// Sets parameters and inputs together (their type, causality, state and bounds checked already): all of
    /// them or, on error, none.
    fn set(
        &mut self,
        values: &[(&'static Variable<Self::Binding>, f64)],
        cx: &Context,
    ) -> Result<(), ModelError>;
    /// fmi2SetRealInputDerivatives for Real inputs (orders within
    /// [`Description::max_input_derivative_order`], values finite): all or none.
    fn set_input_derivatives(
        &mut self,
        values: &[(&'static Variable<Self::Binding>, i32, f64)],
        cx: &Context,
    ) -> Result<(), ModelError>;
    /// The derivatives of Real outputs (orders within [`Description::max_output_derivative_order`]), into `out`.
    fn output_derivatives(
        &mut self,
        vars: &[(&'static Variable<Self::Binding>, i32)],
        out: &mut [f64],
        cx: &Context,
    ) -> Result<(), ModelError>;
    /// fmi2ExitInitializationMode at `start_time`: checks the parameters and starts the model. Each string is
    /// a warning: logged, and fmi2ExitInitializationMode answers fmi2Warning (the model is started all the same).
    fn initialize(&mut self, cx: &Context) -> Result<Vec<String>, ModelError>;
    /// One communication step from `cx.time` to `t_end`. On error the model is as before the call.
    fn do_step(&mut self, cx: &Context, t_end: f64, log: &mut dyn StepLog)
        -> Result<(), StepError>;
    /// fmi2GetBooleanStatus(fmi2Terminated).
    fn terminated(&self) -> bool {
        false
    }
    /// The model's state as bytes (for FMU states; the slave frames them).
    fn save(&self, out: &mut Vec<u8>);
    /// The model of `save`'s bytes, validated like the values it replaces; `fresh` is a newly instantiated
    /// model (its resources), `cx` the machine state and times of the FMU state (checked for order already).
    fn load(fresh: &Self, bytes: &[u8], cx: &Context) -> Result<Self, ModelError>;
}
