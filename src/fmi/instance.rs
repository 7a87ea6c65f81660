//! One FMU instance in safe Rust: the state machine of FMI 2.0 Co-Simulation, variable access through the
//! table of [`super::variables`], stepping, FMU states and logging. [`super::ffi`] turns C pointers into the
//! slices and references taken here; nothing in this file is `unsafe`.
//!
//! Every public method checks the state machine first (a mask of allowed states per function, from the
//! standard's table of Co-Simulation calling sequences), then its arguments. A method that returns
//! [`Status::Error`] logs why, naming the function and the variable, and moves the instance to the `error` state,
//! as the standard says; from there fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance continue. After a caught panic
//! the instance is `fatal` and refuses everything but fmi2FreeInstance.

use std::collections::HashMap;
use std::ffi::c_void;
use std::path::PathBuf;

use super::model_description::guid as this_guid;
use super::state::{self, MachineState, ModelState};
use super::variables::{
    self, Binding, Calculated, Causality, InputSlot, LogCategory, VarType, Variable,
    LOG_CATEGORIES,
};
use crate::vault::{
    LogKind, MotionSource, Outputs, ReferenceVault, Vault, VaultError, VaultParams,
};

/// fmi2Status.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK
    Ok = 0,
    /// fmi2Warning
    Warning = 1,
    /// fmi2Discard
    Discard = 2,
    /// fmi2Error
    Error = 3,
    /// fmi2Fatal
    Fatal = 4,
    /// fmi2Pending
    Pending = 5,
}

/// fmi2Type values.
pub const MODEL_EXCHANGE: i32 = 0;
/// fmi2CoSimulation.
pub const CO_SIMULATION: i32 = 1;

/// fmi2StatusKind values.
pub const DO_STEP_STATUS: i32 = 0;
/// fmi2PendingStatus.
pub const PENDING_STATUS: i32 = 1;
/// fmi2LastSuccessfulTime.
pub const LAST_SUCCESSFUL_TIME: i32 = 2;
/// fmi2Terminated.
pub const TERMINATED: i32 = 3;

/// The file the reference vault is read from, inside the FMU's `resources/` folder.
pub const REFERENCE_FILE: &str = "reference_vault.csv";

/// Receives the log messages of an instance (the C logger callback behind [`super::ffi`], or a test's recorder).
pub trait Logger: Send {
    /// Receives one message: its status, the category name of [`super::variables::LOG_CATEGORIES`], the text.
    fn log(&self, status: Status, category: &str, message: &str);
}

/// An opaque FMU-state handle (fmi2FMUstate). The instance never dereferences it: it is the address of a
/// snapshot the instance owns and looks up.
pub type StateHandle = *mut c_void;

/// A C pointer that was NULL although the call needed it; the name is the argument's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NullArg(pub &'static str);

/// An argument that [`super::ffi`] got from C: the slice or reference, or which one was NULL.
pub type Arg<T> = Result<T, NullArg>;

const fn mask(states: &[MachineState]) -> u32 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

use MachineState as S;

/// Allowed states per function (FMI 2.0, section 4.2.4, Co-Simulation).
pub mod masks {
    use super::{mask, S};
    /// fmi2SetDebugLogging.
    pub const SET_DEBUG_LOGGING: u32 = mask(&[
        S::Instantiated,
        S::InitializationMode,
        S::StepComplete,
        S::StepInProgress,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ]);
    /// fmi2Reset.
    pub const RESET: u32 = mask(&[
        S::Instantiated,
        S::InitializationMode,
        S::StepComplete,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ]);
    /// fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate and the serialization functions.
    pub const FMU_STATE: u32 = RESET;
    /// fmi2SetupExperiment.
    pub const SETUP_EXPERIMENT: u32 = mask(&[S::Instantiated]);
    /// fmi2EnterInitializationMode.
    pub const ENTER_INITIALIZATION_MODE: u32 = mask(&[S::Instantiated]);
    /// fmi2ExitInitializationMode.
    pub const EXIT_INITIALIZATION_MODE: u32 = mask(&[S::InitializationMode]);
    /// fmi2Terminate.
    pub const TERMINATE: u32 = mask(&[S::StepComplete, S::StepFailed]);
    /// fmi2GetReal/Integer/Boolean/String.
    pub const GET_VALUES: u32 = mask(&[
        S::InitializationMode,
        S::StepComplete,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ]);
    /// fmi2SetReal/Integer/Boolean/String.
    pub const SET_VALUES: u32 = mask(&[S::Instantiated, S::InitializationMode, S::StepComplete]);
    /// fmi2GetDirectionalDerivative.
    pub const GET_DIRECTIONAL_DERIVATIVE: u32 = GET_VALUES;
    /// fmi2SetRealInputDerivatives.
    pub const SET_REAL_INPUT_DERIVATIVES: u32 =
        mask(&[S::Instantiated, S::InitializationMode, S::StepComplete]);
    /// fmi2GetRealOutputDerivatives.
    pub const GET_REAL_OUTPUT_DERIVATIVES: u32 = mask(&[
        S::StepComplete,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ]);
    /// fmi2DoStep.
    pub const DO_STEP: u32 = mask(&[S::StepComplete]);
    /// fmi2CancelStep.
    pub const CANCEL_STEP: u32 = mask(&[S::StepInProgress]);
    /// fmi2GetStatus and the typed status functions.
    pub const GET_STATUS: u32 = mask(&[
        S::StepComplete,
        S::StepInProgress,
        S::StepFailed,
        S::Terminated,
    ]);
}

/// Why a call failed: the status to return and the message to log.
struct Fail {
    status: Status,
    msg: String,
}

impl Fail {
    fn error(msg: impl Into<String>) -> Self {
        Self {
            status: Status::Error,
            msg: msg.into(),
        }
    }
    fn discard(msg: impl Into<String>) -> Self {
        Self {
            status: Status::Discard,
            msg: msg.into(),
        }
    }
}

impl From<NullArg> for Fail {
    fn from(a: NullArg) -> Self {
        Fail::error(format!("argument {} is NULL", a.0))
    }
}

type Res = Result<Status, Fail>;

/// The logger and the category filter (not part of the FMU state).
struct Log {
    logger: Option<Box<dyn Logger>>,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Log {
    fn new(logger: Option<Box<dyn Logger>>, logging_on: bool) -> Self {
        let mut enabled = [logging_on; LOG_CATEGORIES.len()];
        // Errors and warnings are reported even without debug logging, until fmi2SetDebugLogging says otherwise.
        enabled[LogCategory::StatusError as usize] = true;
        enabled[LogCategory::StatusWarning as usize] = true;
        Self { logger, enabled }
    }

    /// Whether a message of `category` reaches the logger (to skip formatting it otherwise).
    fn is_enabled(&self, category: LogCategory) -> bool {
        self.logger.is_some() && self.enabled[category as usize]
    }

    fn emit(&self, status: Status, category: LogCategory, msg: &str) {
        if let Some(l) = &self.logger {
            if self.enabled[category as usize] {
                l.log(status, category.name(), msg);
            }
        }
    }

    fn status(&self, status: Status, msg: &str) {
        let cat = match status {
            Status::Error | Status::Fatal => LogCategory::StatusError,
            Status::Warning | Status::Discard | Status::Pending => LogCategory::StatusWarning,
            Status::Ok => LogCategory::Events,
        };
        self.emit(status, cat, msg);
    }
}

fn kind_category(kind: LogKind) -> LogCategory {
    match kind {
        LogKind::Events => LogCategory::Events,
        LogKind::Solver => LogCategory::Solver,
    }
}

/// Ok when the clock at `t` (an FMU time) resolves the solver time step of `params` (the same rule as the
/// vault's, see [`crate::vault::TIME_RESOLUTION`]); the error names `what` and its value.
pub(crate) fn check_clock(what: &str, t: f64, params: &VaultParams) -> Result<(), String> {
    crate::vault::check_time_resolution("t", t, params.solver_time_step).map_err(|e| match e {
        VaultError::InvalidInput { msg, .. } => format!("{what} = {t:e} s refused: {msg}"),
        e => e.to_string(),
    })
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

fn var_label(v: &Variable) -> String {
    format!("{} (vr {})", v.name, v.vr)
}

fn lookup(vr: u32) -> Result<&'static Variable, Fail> {
    variables::by_vr(vr).ok_or_else(|| Fail::error(format!("unknown value reference {vr}")))
}

fn check_access(v: &Variable, family: &str) -> Result<(), Fail> {
    if v.ty.access_name() != family {
        return Err(Fail::error(format!(
            "{} is of type {}; use fmi2Get{}/fmi2Set{}",
            var_label(v),
            match v.ty {
                VarType::Enumeration(e) => e,
                t => t.access_name(),
            },
            v.ty.access_name(),
            v.ty.access_name()
        )));
    }
    Ok(())
}

fn check_len<T, U>(vr: &[T], values: &[U]) -> Result<(), Fail> {
    if vr.len() != values.len() {
        return Err(Fail::error(format!(
            "{} value references but {} values",
            vr.len(),
            values.len()
        )));
    }
    Ok(())
}

/// The FMU has no String variables: every value reference is unknown or of another type (an error naming it).
fn no_string_variables(vr: &[u32]) -> Res {
    for r in vr {
        check_access(lookup(*r)?, "String")?;
    }
    Ok(Status::Ok)
}

/// The path of a `file:` URI, percent-decoded (`file:///a/b`, `file://localhost/a/b`, `file:/a/b`).
pub fn file_uri_to_path(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://")
        .map(|r| r.strip_prefix("localhost").unwrap_or(r))
        .or_else(|| uri.strip_prefix("file:"))?;
    if !rest.starts_with('/') {
        return None;
    }
    let b = rest.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3)?;
            let s = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(s, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    let s = String::from_utf8(out).ok()?;
    // On Windows a file URI path reads /C:/dir.
    #[cfg(windows)]
    let s = s.strip_prefix('/').map(str::to_owned).unwrap_or(s);
    Some(PathBuf::from(s))
}

/// One FMU instance.
pub struct Instance {
    log: Log,
    reference: ReferenceVault,
    model: ModelState,
    /// Outputs during initialization mode: a vault built from the current parameters (dropped when one changes).
    preview: Option<Vault>,
    /// The calculated parameters of `params`.
    calc: Option<(VaultParams, Result<Calculated, String>)>,
    /// The FMU states handed out, by handle.
    states: HashMap<usize, Box<ModelState>>,
}

impl Instance {
    /// fmi2Instantiate. Errors are logged and give `None` (the C side returns NULL).
    pub fn instantiate(
        name: Option<&str>,
        fmu_type: i32,
        guid: Option<&str>,
        resource_location: Option<&str>,
        logging_on: bool,
        logger: Option<Box<dyn Logger>>,
    ) -> Option<Instance> {
        let log = Log::new(logger, logging_on);
        let fail = |msg: String| {
            log.status(Status::Error, &format!("fmi2Instantiate: {msg}"));
        };
        match name {
            Some(n) if !n.is_empty() => {}
            _ => {
                fail("instanceName is NULL or empty".into());
                return None;
            }
        }
        match fmu_type {
            CO_SIMULATION => {}
            MODEL_EXCHANGE => {
                fail(
                    "fmuType fmi2ModelExchange is not supported: this FMU is Co-Simulation only"
                        .into(),
                );
                return None;
            }
            t => {
                fail(format!(
                    "fmuType {t} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ));
                return None;
            }
        }
        match guid {
            Some(g) if g == this_guid() => {}
            Some(g) => {
                fail(format!("wrong GUID {g:?}; this FMU is {}", this_guid()));
                return None;
            }
            None => {
                fail(format!("fmuGUID is NULL; this FMU is {}", this_guid()));
                return None;
            }
        }
        let reference = match Self::load_reference(resource_location) {
            Ok((r, None)) => r,
            Ok((r, Some(warning))) => {
                log.status(Status::Warning, &format!("fmi2Instantiate: {warning}"));
                r
            }
            Err(msg) => {
                fail(msg);
                return None;
            }
        };
        Some(Instance {
            log,
            reference,
            model: ModelState::fresh(),
            preview: None,
            calc: None,
            states: HashMap::new(),
        })
    }

    /// The reference vault from `<resources>/reference_vault.csv`, or the built-in one with a warning when the
    /// resources cannot be found. A file that exists but does not parse is an error.
    fn load_reference(
        resource_location: Option<&str>,
    ) -> Result<(ReferenceVault, Option<String>), String> {
        let fallback = |why: String| {
            Ok((
                ReferenceVault::builtin(),
                Some(format!("{why}; using the built-in reference vault")),
            ))
        };
        let Some(uri) = resource_location else {
            return fallback("fmuResourceLocation is NULL".into());
        };
        let Some(dir) = file_uri_to_path(uri) else {
            return fallback(format!("fmuResourceLocation {uri:?} is not a file URI"));
        };
        let path = dir.join(REFERENCE_FILE);
        match std::fs::read_to_string(&path) {
            Ok(text) => ReferenceVault::parse(&text)
                .map(|r| (r, None))
                .map_err(|e| format!("{}: {e}", path.display())),
            Err(e) => fallback(format!("cannot read {}: {e}", path.display())),
        }
    }

    /// The state of the state machine.
    pub fn machine_state(&self) -> MachineState {
        self.model.machine
    }

    /// Runs `f` if the state machine allows `func` now; logs and returns the failure otherwise.
    fn call(
        &mut self,
        func: &'static str,
        allowed: u32,
        f: impl FnOnce(&mut Self) -> Res,
    ) -> Status {
        let st = self.model.machine;
        if st == MachineState::Fatal {
            self.log.status(
                Status::Fatal,
                &format!(
                    "{func}: Illegal call sequence: the instance is fatal after an internal error; \
                     only fmi2FreeInstance is allowed"
                ),
            );
            return Status::Fatal;
        }
        if st.bit() & allowed == 0 {
            let allowed_names: Vec<_> = MachineState::ALL
                .iter()
                .filter(|s| s.bit() & allowed != 0)
                .map(|s| s.name())
                .collect();
            self.log.status(
                Status::Error,
                &format!(
                    "{func}: Illegal call sequence: not allowed in state {} (allowed in: {})",
                    st.name(),
                    allowed_names.join(", ")
                ),
            );
            self.model.machine = MachineState::Error;
            return Status::Error;
        }
        match f(self) {
            Ok(s) => s,
            Err(fail) => {
                self.log
                    .status(fail.status, &format!("{func}: {}", fail.msg));
                if fail.status >= Status::Error && self.model.machine != MachineState::Fatal {
                    self.model.machine = MachineState::Error;
                }
                fail.status
            }
        }
    }

    /// After a panic caught at the C boundary: log it and refuse everything but fmi2FreeInstance.
    pub fn enter_fatal(&mut self, func: &str, panic_message: &str) {
        self.model.machine = MachineState::Fatal;
        self.log.status(
            Status::Fatal,
            &format!("{func}: internal error (panic: {panic_message}); the instance is unusable, free it"),
        );
    }

    /// Logs an error for a call whose arguments could not even be read (used by the C boundary).
    pub fn log_error(&self, msg: &str) {
        self.log.status(Status::Error, msg);
    }

    // ---------------------------------------------------------------- logging

    /// fmi2SetDebugLogging. `categories` entries are `None` for NULL pointers.
    pub fn set_debug_logging(&mut self, on: bool, categories: Arg<&[Option<String>]>) -> Status {
        self.call("fmi2SetDebugLogging", masks::SET_DEBUG_LOGGING, |s| {
            let cats = categories?;
            let mut parsed = Vec::with_capacity(cats.len());
            for c in cats {
                let Some(name) = c else {
                    return Err(Fail::error("a category is NULL"));
                };
                let Some(cat) = LogCategory::from_name(name) else {
                    let known: Vec<_> = LOG_CATEGORIES.iter().map(|(c, _)| c.name()).collect();
                    return Err(Fail::error(format!(
                        "unknown log category {name:?} (this FMU has {})",
                        known.join(", ")
                    )));
                };
                parsed.push(cat);
            }
            // Error messages stay on unless logStatusError itself is switched off by name: a caller that asks
            // for, say, only logSolver still hears why a call failed.
            let errors = s.log.enabled[LogCategory::StatusError as usize];
            if parsed.is_empty() {
                s.log.enabled = [on; LOG_CATEGORIES.len()];
                s.log.enabled[LogCategory::StatusError as usize] = errors || on;
            } else if on {
                s.log.enabled = [false; LOG_CATEGORIES.len()];
                s.log.enabled[LogCategory::StatusError as usize] = errors;
                for c in parsed {
                    s.log.enabled[c as usize] = true;
                }
            } else {
                for c in parsed {
                    s.log.enabled[c as usize] = false;
                }
            }
            Ok(Status::Ok)
        })
    }

    // ---------------------------------------------------------------- life cycle

    /// fmi2SetupExperiment.
    pub fn setup_experiment(
        &mut self,
        tolerance_defined: bool,
        tolerance: f64,
        start_time: f64,
        stop_time_defined: bool,
        stop_time: f64,
    ) -> Status {
        self.call("fmi2SetupExperiment", masks::SETUP_EXPERIMENT, |s| {
            if !start_time.is_finite() {
                return Err(Fail::error(format!("startTime {start_time} is not finite")));
            }
            if stop_time_defined && !(stop_time.is_finite() && stop_time >= start_time) {
                return Err(Fail::error(format!(
                    "stopTime {stop_time} is not a finite time >= startTime {start_time}"
                )));
            }
            if tolerance_defined && !(tolerance.is_finite() && tolerance > 0.0) {
                return Err(Fail::error(format!(
                    "tolerance {tolerance} is not finite and > 0"
                )));
            }
            check_clock("startTime", start_time, &s.model.params).map_err(Fail::error)?;
            if let Some(stop) = stop_time_defined.then_some(stop_time) {
                check_clock("stopTime", stop, &s.model.params).map_err(Fail::error)?;
            }
            // The solver's own tolerance is the parameter solver.tolerance; the master's is not imposed on it.
            s.model.start_time = start_time;
            s.model.time = start_time;
            s.model.last_successful_time = start_time;
            s.model.stop_time = stop_time_defined.then_some(stop_time);
            // Inputs given before the experiment is set up hold at its start.
            s.model.inputs.t_set = start_time;
            Ok(Status::Ok)
        })
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Status {
        self.call(
            "fmi2EnterInitializationMode",
            masks::ENTER_INITIALIZATION_MODE,
            |s| {
                s.model.machine = MachineState::InitializationMode;
                Ok(Status::Ok)
            },
        )
    }

    /// fmi2ExitInitializationMode: checks the parameters and builds the vault.
    pub fn exit_initialization_mode(&mut self) -> Status {
        self.call(
            "fmi2ExitInitializationMode",
            masks::EXIT_INITIALIZATION_MODE,
            |s| {
                // The time step may have changed since fmi2SetupExperiment.
                s.model
                    .params
                    .validate()
                    .map_err(|e| Fail::error(describe(&e)))?;
                check_clock("startTime", s.model.start_time, &s.model.params).map_err(Fail::error)?;
                let vault = match s.preview.take() {
                    Some(v) => v,
                    None => s
                        .model
                        .initial_vault(&s.reference)
                        .map_err(|e| Fail::error(describe(&e)))?,
                };
                s.model.vault = Some(vault);
                s.model.time = s.model.start_time;
                s.model.last_successful_time = s.model.start_time;
                s.model.terminate_requested = false;
                s.model.machine = MachineState::StepComplete;
                Ok(Status::Ok)
            },
        )
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Status {
        self.call("fmi2Terminate", masks::TERMINATE, |s| {
            s.model.machine = MachineState::Terminated;
            Ok(Status::Ok)
        })
    }

    /// fmi2Reset: back to the freshly instantiated state (logging settings and FMU states are kept).
    pub fn reset(&mut self) -> Status {
        self.call("fmi2Reset", masks::RESET, |s| {
            s.model = ModelState::fresh();
            s.preview = None;
            s.calc = None;
            Ok(Status::Ok)
        })
    }

    // ---------------------------------------------------------------- values

    fn calculated(&mut self) -> Result<Calculated, String> {
        if let Some((p, r)) = &self.calc {
            if *p == self.model.params {
                return r.clone();
            }
        }
        let r = Calculated::of(&self.model.params).map_err(|e| describe(&e));
        self.calc = Some((self.model.params.clone(), r.clone()));
        r
    }

    fn outputs(&mut self) -> Result<&Outputs, String> {
        if self.model.vault.is_none() && self.preview.is_none() {
            if self.model.machine != MachineState::InitializationMode {
                return Err(format!(
                    "outputs are computed from fmi2EnterInitializationMode on (state {})",
                    self.model.machine.name()
                ));
            }
            let v = self
                .model
                .initial_vault(&self.reference)
                .map_err(|e| describe(&e))?;
            self.preview = Some(v);
        }
        match (&self.model.vault, &self.preview) {
            (Some(v), _) | (None, Some(v)) => Ok(v.outputs()),
            (None, None) => Err("no outputs".into()),
        }
    }

    fn read(&mut self, v: &Variable) -> Result<f64, Fail> {
        let label = || var_label(v);
        Ok(match v.binding {
            Binding::Param { get, .. } => get(&self.model.params),
            Binding::Calculated(get) => get(&self
                .calculated()
                .map_err(|m| Fail::error(format!("{}: {m}", label())))?),
            Binding::Input(InputSlot::XRel) => self.model.inputs.at(self.model.time)[0],
            Binding::Input(InputSlot::YRel) => self.model.inputs.at(self.model.time)[1],
            Binding::Input(InputSlot::Release) => f64::from(u8::from(self.model.inputs.release)),
            Binding::OutReal(get) => get(self
                .outputs()
                .map_err(|m| Fail::error(format!("{}: {m}", label())))?),
            Binding::OutInt(get) => f64::from(get(self
                .outputs()
                .map_err(|m| Fail::error(format!("{}: {m}", label())))?)),
            Binding::OutBool(get) => f64::from(u8::from(get(self
                .outputs()
                .map_err(|m| Fail::error(format!("{}: {m}", label())))?))),
        })
    }

    fn get<T>(
        &mut self,
        func: &'static str,
        family: &'static str,
        vr: Arg<&[u32]>,
        values: Arg<&mut [T]>,
        convert: fn(f64) -> T,
    ) -> Status {
        self.call(func, masks::GET_VALUES, |s| {
            let vr = vr?;
            let values = values?;
            check_len(vr, values)?;
            for (r, out) in vr.iter().zip(values.iter_mut()) {
                let v = lookup(*r)?;
                check_access(v, family)?;
                *out = convert(s.read(v)?);
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [f64]>) -> Status {
        self.get("fmi2GetReal", "Real", vr, values, |x| x)
    }

    /// fmi2GetInteger (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        self.get("fmi2GetInteger", "Integer", vr, values, |x| x as i32)
    }

    /// fmi2GetBoolean (fmi2True = 1, fmi2False = 0).
    pub fn get_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        self.get("fmi2GetBoolean", "Boolean", vr, values, |x| {
            i32::from(x != 0.0)
        })
    }

    /// fmi2GetString: the FMU has no String variables.
    pub fn get_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [T]>) -> Status {
        self.call("fmi2GetString", masks::GET_VALUES, |_| {
            let (vr, values) = (vr?, values?);
            check_len(vr, values)?;
            no_string_variables(vr)
        })
    }

    /// Checks that `v` may be set now.
    fn check_settable(&self, v: &Variable) -> Result<(), Fail> {
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter => {
                if matches!(
                    self.model.machine,
                    MachineState::Instantiated | MachineState::InitializationMode
                ) {
                    Ok(())
                } else {
                    Err(Fail::error(format!(
                        "{} is a fixed parameter; it cannot be set after initialization (state {})",
                        var_label(v),
                        self.model.machine.name()
                    )))
                }
            }
            Causality::CalculatedParameter | Causality::Output => Err(Fail::error(format!(
                "{} is a {} and cannot be set",
                var_label(v),
                v.causality.name()
            ))),
        }
    }

    /// Validates every value on copies of the parameters and inputs, then commits them together: a call that
    /// fails changes nothing.
    fn set<T: Copy>(
        &mut self,
        func: &'static str,
        family: &'static str,
        vr: Arg<&[u32]>,
        values: Arg<&[T]>,
        apply: fn(&Variable, T, &mut VaultParams, &mut variables::Inputs) -> Result<(), String>,
    ) -> Status {
        self.call(func, masks::SET_VALUES, |s| {
            let vr = vr?;
            let values = values?;
            check_len(vr, values)?;
            let mut params = s.model.params.clone();
            let mut inputs = s.model.inputs;
            if vr
                .iter()
                .any(|r| matches!(lookup(*r).map(|v| v.binding), Ok(Binding::Input(_))))
            {
                inputs.advance_to(s.model.time);
            }
            for (r, x) in vr.iter().zip(values) {
                let v = lookup(*r)?;
                check_access(v, family)?;
                s.check_settable(v)?;
                apply(v, *x, &mut params, &mut inputs)
                    .map_err(|m| Fail::error(format!("{}: {m}", var_label(v))))?;
            }
            // The preview vault depends on the parameters and, with an external driver, on the inputs (its
            // starting posture).
            if params != s.model.params || inputs != s.model.inputs {
                s.preview = None;
            }
            s.model.params = params;
            s.model.inputs = inputs;
            Ok(Status::Ok)
        })
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vr: Arg<&[u32]>, values: Arg<&[f64]>) -> Status {
        self.set("fmi2SetReal", "Real", vr, values, |v, x, p, i| {
            if !x.is_finite() {
                return Err(format!("value {x} is not finite"));
            }
            match v.binding {
                Binding::Param { set, .. } => set(p, x),
                Binding::Input(InputSlot::XRel) => {
                    i.x_rel = x;
                    Ok(())
                }
                Binding::Input(InputSlot::YRel) => {
                    i.y_rel = x;
                    Ok(())
                }
                _ => Err("not a settable Real".into()),
            }
        })
    }

    /// fmi2SetInteger (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        self.set(
            "fmi2SetInteger",
            "Integer",
            vr,
            values,
            |v, x, p, _| match v.binding {
                Binding::Param { set, .. } => set(p, f64::from(x)),
                _ => Err("not a settable Integer".into()),
            },
        )
    }

    /// fmi2SetBoolean (any non-zero value is fmi2True).
    pub fn set_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        self.set(
            "fmi2SetBoolean",
            "Boolean",
            vr,
            values,
            |v, x, _, i| match v.binding {
                Binding::Input(InputSlot::Release) => {
                    i.release = x != 0;
                    Ok(())
                }
                _ => Err("not a settable Boolean".into()),
            },
        )
    }

    /// fmi2SetString: the FMU has no String variables.
    pub fn set_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&[T]>) -> Status {
        self.call("fmi2SetString", masks::SET_VALUES, |_| {
            let (vr, values) = (vr?, values?);
            check_len(vr, values)?;
            no_string_variables(vr)
        })
    }

    // ---------------------------------------------------------------- derivatives

    /// fmi2SetRealInputDerivatives: first derivatives of input.xRel and input.yRel, used for a linear input
    /// inside the next communication steps (until set again).
    pub fn set_real_input_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        order: Arg<&[i32]>,
        values: Arg<&[f64]>,
    ) -> Status {
        self.call(
            "fmi2SetRealInputDerivatives",
            masks::SET_REAL_INPUT_DERIVATIVES,
            |s| {
                let (vr, order, values) = (vr?, order?, values?);
                check_len(vr, order)?;
                check_len(vr, values)?;
                let mut inputs = s.model.inputs;
                for ((r, o), x) in vr.iter().zip(order).zip(values) {
                    let v = lookup(*r)?;
                    let slot = match v.binding {
                        Binding::Input(slot @ (InputSlot::XRel | InputSlot::YRel)) => slot,
                        _ => {
                            return Err(Fail::error(format!(
                            "{} is not a continuous Real input; only input.xRel and input.yRel \
                                 take derivatives",
                            var_label(v)
                        )))
                        }
                    };
                    if *o != 1 {
                        return Err(Fail::error(format!(
                            "{}: derivative order {o} is not supported (only order 1; \
                             maxOutputDerivativeOrder = 1)",
                            var_label(v)
                        )));
                    }
                    if !x.is_finite() {
                        return Err(Fail::error(format!(
                            "{}: derivative {x} is not finite",
                            var_label(v)
                        )));
                    }
                    inputs.advance_to(s.model.time);
                    match slot {
                        InputSlot::XRel => inputs.dx_rel = *x,
                        _ => inputs.dy_rel = *x,
                    }
                }
                s.model.inputs = inputs;
                Ok(Status::Ok)
            },
        )
    }

    /// fmi2GetRealOutputDerivatives: order 1 of mass.x, mass.y (velocity) and mass.vx, mass.vy (acceleration).
    pub fn get_real_output_derivatives(
        &mut self,
        vr: Arg<&[u32]>,
        order: Arg<&[i32]>,
        values: Arg<&mut [f64]>,
    ) -> Status {
        self.call(
            "fmi2GetRealOutputDerivatives",
            masks::GET_REAL_OUTPUT_DERIVATIVES,
            |s| {
                let (vr, order, values) = (vr?, order?, values?);
                check_len(vr, order)?;
                check_len(vr, values)?;
                let out = s.outputs().map_err(Fail::error)?;
                for ((r, o), x) in vr.iter().zip(order).zip(values.iter_mut()) {
                    let v = lookup(*r)?;
                    let Some(d) = variables::output_derivative(*r, out) else {
                        return Err(Fail::error(format!(
                            "{} has no output derivative; only mass.x, mass.y, mass.vx and mass.vy do",
                            var_label(v)
                        )));
                    };
                    if *o != 1 {
                        return Err(Fail::error(format!(
                            "{}: derivative order {o} is not supported (maxOutputDerivativeOrder = 1)",
                            var_label(v)
                        )));
                    }
                    *x = d;
                }
                Ok(Status::Ok)
            },
        )
    }

    /// fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false).
    pub fn get_directional_derivative(&mut self) -> Status {
        self.call(
            "fmi2GetDirectionalDerivative",
            masks::GET_DIRECTIONAL_DERIVATIVE,
            |_| {
                Err(Fail::error(
                    "directional derivatives are not provided (providesDirectionalDerivative = false)",
                ))
            },
        )
    }

    // ---------------------------------------------------------------- stepping

    /// fmi2DoStep.
    pub fn do_step(&mut self, current: f64, step: f64, _no_set_fmu_state_prior: bool) -> Status {
        self.call("fmi2DoStep", masks::DO_STEP, |s| {
            if !(step.is_finite() && step > 0.0) {
                return Err(Fail::error(format!(
                    "communicationStepSize {step} is not finite and > 0"
                )));
            }
            let time = s.model.time;
            // The master's time may differ from ours in the last bits (t + h computed differently).
            let tol = 1e-6 * step + 8.0 * f64::EPSILON * time.abs();
            if !current.is_finite() || (current - time).abs() > tol {
                return Err(Fail::error(format!(
                    "currentCommunicationPoint {current} s is not the FMU's time {time} s \
                     (tolerance {tol:e} s)"
                )));
            }
            let t_end = current + step;
            check_clock("the step's end currentCommunicationPoint + communicationStepSize", t_end, &s.model.params)
                .map_err(Fail::error)?;
            if let Some(stop) = s.model.stop_time {
                if t_end > stop + tol {
                    return Err(Fail::error(format!(
                        "the step would end at {t_end} s, after the stop time {stop} s"
                    )));
                }
            }
            let external = s.model.params.vaulter_motion_source == MotionSource::External;
            let i = s.model.inputs;
            let [x_rel, y_rel] = i.at(time);
            let log = &s.log;
            let Some(vault) = s.model.vault.as_mut() else {
                return Err(Fail::error("no vault (internal error)"));
            };
            let result = (|| {
                if external {
                    vault.set_external_input(x_rel, y_rel, i.dx_rel, i.dy_rel, i.release)?;
                }
                vault.advance(t_end, &mut |kind, msg| {
                    let cat = kind_category(kind);
                    if log.is_enabled(cat) {
                        log.emit(Status::Ok, cat, &format!("fmi2DoStep: {msg}"));
                    }
                })
            })();
            match result {
                Ok(()) => {
                    s.model.time = t_end;
                    s.model.last_successful_time = t_end;
                    s.model.terminate_requested = false;
                    Ok(Status::Ok)
                }
                Err(e @ (VaultError::Solver { .. } | VaultError::InvalidInput { .. })) => {
                    s.model.machine = MachineState::StepFailed;
                    s.model.last_successful_time = time;
                    s.model.terminate_requested = true;
                    Err(Fail::discard(format!(
                        "step from {time} s to {t_end} s discarded: {}; the FMU is still at {time} s \
                         (fmi2LastSuccessfulTime); restore a state with fmi2SetFMUstate to retry",
                        describe(&e)
                    )))
                }
                Err(e) => Err(Fail::error(format!(
                    "step from {time} s to {t_end} s failed: {}",
                    describe(&e)
                ))),
            }
        })
    }

    /// fmi2CancelStep: there is never an asynchronous step to cancel (canRunAsynchronuously = false).
    pub fn cancel_step(&mut self) -> Status {
        self.call("fmi2CancelStep", masks::CANCEL_STEP, |_| {
            Err(Fail::error(
                "no asynchronous step (canRunAsynchronuously = false)",
            ))
        })
    }

    fn status_kind(&mut self, func: &'static str, kind: i32, wanted: i32) -> Res {
        if !(DO_STEP_STATUS..=TERMINATED).contains(&kind) {
            return Err(Fail::error(format!("{kind} is not an fmi2StatusKind")));
        }
        if kind != wanted {
            return Err(Fail::discard(format!(
                "status kind {kind} is not available through {func}"
            )));
        }
        Ok(Status::Ok)
    }

    /// fmi2GetStatus: fmi2DoStepStatus only exists after fmi2Pending, which this FMU never returns.
    pub fn get_status(&mut self, kind: i32, value: Arg<&mut Status>) -> Status {
        self.call("fmi2GetStatus", masks::GET_STATUS, |s| {
            let _ = value?;
            s.status_kind("fmi2GetStatus", kind, DO_STEP_STATUS)?;
            Err(Fail::discard(
                "fmi2DoStepStatus: no asynchronous step (fmi2DoStep never returns fmi2Pending)",
            ))
        })
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn get_real_status(&mut self, kind: i32, value: Arg<&mut f64>) -> Status {
        self.call("fmi2GetRealStatus", masks::GET_STATUS, |s| {
            let value = value?;
            s.status_kind("fmi2GetRealStatus", kind, LAST_SUCCESSFUL_TIME)?;
            *value = s.model.last_successful_time;
            Ok(Status::Ok)
        })
    }

    /// fmi2GetIntegerStatus: FMI 2.0 defines no integer status.
    pub fn get_integer_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status {
        self.call("fmi2GetIntegerStatus", masks::GET_STATUS, |s| {
            let _ = value?;
            s.status_kind("fmi2GetIntegerStatus", kind, -1)
        })
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): true after a discarded step.
    pub fn get_boolean_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status {
        self.call("fmi2GetBooleanStatus", masks::GET_STATUS, |s| {
            let value = value?;
            s.status_kind("fmi2GetBooleanStatus", kind, TERMINATED)?;
            *value = i32::from(s.model.terminate_requested);
            Ok(Status::Ok)
        })
    }

    /// fmi2GetStringStatus: fmi2PendingStatus only exists after fmi2Pending, which this FMU never returns.
    pub fn get_string_status<T>(&mut self, kind: i32, value: Arg<&mut T>) -> Status {
        self.call("fmi2GetStringStatus", masks::GET_STATUS, |s| {
            let _ = value?;
            s.status_kind("fmi2GetStringStatus", kind, PENDING_STATUS)?;
            Err(Fail::discard(
                "fmi2PendingStatus: no asynchronous step (fmi2DoStep never returns fmi2Pending)",
            ))
        })
    }

    // ---------------------------------------------------------------- FMU state

    fn handle_of(b: &ModelState) -> StateHandle {
        b as *const ModelState as *mut c_void
    }

    fn known(&self, h: StateHandle, arg: &str) -> Result<usize, Fail> {
        let key = h as usize;
        if h.is_null() {
            return Err(Fail::error(format!("{arg} is NULL")));
        }
        if !self.states.contains_key(&key) {
            return Err(Fail::error(format!(
                "{arg} {h:p} is not an FMU state of this instance (or was freed)"
            )));
        }
        Ok(key)
    }

    fn store(&mut self, snapshot: ModelState) -> StateHandle {
        let b = Box::new(snapshot);
        let h = Self::handle_of(&b);
        self.states.insert(h as usize, b);
        h
    }

    /// fmi2GetFMUstate: a NULL `*state` gets a new state, a known one is overwritten.
    pub fn get_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status {
        self.call("fmi2GetFMUstate", masks::FMU_STATE, |s| {
            let state = state?;
            if state.is_null() {
                *state = s.store(s.model.clone());
            } else {
                let key = s.known(*state, "*FMUstate")?;
                **s.states.get_mut(&key).expect("known") = s.model.clone();
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2SetFMUstate.
    pub fn set_fmu_state(&mut self, state: StateHandle) -> Status {
        self.call("fmi2SetFMUstate", masks::FMU_STATE, |s| {
            let key = s.known(state, "FMUstate")?;
            s.model = (*s.states[&key]).clone();
            s.preview = None;
            Ok(Status::Ok)
        })
    }

    /// fmi2FreeFMUstate: frees `*state` and sets it to NULL (NULL is a no-op).
    pub fn free_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status {
        self.call("fmi2FreeFMUstate", masks::FMU_STATE, |s| {
            let state = state?;
            if state.is_null() {
                return Ok(Status::Ok);
            }
            let key = s.known(*state, "*FMUstate")?;
            s.states.remove(&key);
            *state = std::ptr::null_mut();
            Ok(Status::Ok)
        })
    }

    /// fmi2SerializedFMUstateSize.
    pub fn serialized_fmu_state_size(
        &mut self,
        state: StateHandle,
        size: Arg<&mut usize>,
    ) -> Status {
        self.call("fmi2SerializedFMUstateSize", masks::FMU_STATE, |s| {
            let size = size?;
            let key = s.known(state, "FMUstate")?;
            *size = state::serialize(&s.states[&key]).len();
            Ok(Status::Ok)
        })
    }

    /// fmi2SerializeFMUstate: `buffer` must have exactly the size of fmi2SerializedFMUstateSize.
    pub fn serialize_fmu_state(&mut self, state: StateHandle, buffer: Arg<&mut [u8]>) -> Status {
        self.call("fmi2SerializeFMUstate", masks::FMU_STATE, |s| {
            let key = s.known(state, "FMUstate")?;
            let bytes = state::serialize(&s.states[&key]);
            let buffer = buffer?;
            if buffer.len() != bytes.len() {
                return Err(Fail::error(format!(
                    "size {} is not the serialized size {} (fmi2SerializedFMUstateSize)",
                    buffer.len(),
                    bytes.len()
                )));
            }
            buffer.copy_from_slice(&bytes);
            Ok(Status::Ok)
        })
    }

    /// fmi2DeSerializeFMUstate: always a new FMU state in `*state`.
    pub fn deserialize_fmu_state(
        &mut self,
        bytes: Arg<&[u8]>,
        state: Arg<&mut StateHandle>,
    ) -> Status {
        self.call("fmi2DeSerializeFMUstate", masks::FMU_STATE, |s| {
            let bytes = bytes?;
            let state = state?;
            let snapshot = state::deserialize(bytes, &s.reference)
                .map_err(|m| Fail::error(format!("cannot read the serialized FMU state: {m}")))?;
            *state = s.store(snapshot);
            Ok(Status::Ok)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    #[derive(Clone, Default)]
    struct Recorder(Arc<Mutex<Vec<(Status, String, String)>>>);

    impl Logger for Recorder {
        fn log(&self, status: Status, category: &str, message: &str) {
            self.0
                .lock()
                .unwrap()
                .push((status, category.to_owned(), message.to_owned()));
        }
    }

    fn new(rec: &Recorder) -> Instance {
        Instance::instantiate(
            Some("test"),
            CO_SIMULATION,
            Some(this_guid()),
            None,
            false,
            Some(Box::new(rec.clone())),
        )
        .expect("instantiate")
    }

    #[test]
    fn instance_is_send() {
        fn send<T: Send>() {}
        send::<Instance>();
    }

    #[test]
    fn file_uris() {
        assert_eq!(
            file_uri_to_path("file:///tmp/a%20b/resources").unwrap(),
            PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(
            file_uri_to_path("file:/tmp/x").unwrap(),
            PathBuf::from("/tmp/x")
        );
        assert_eq!(
            file_uri_to_path("file://localhost/tmp/x/").unwrap(),
            PathBuf::from("/tmp/x/")
        );
        assert!(file_uri_to_path("http://example.org/x").is_none());
        assert!(file_uri_to_path("file:///bad%2").is_none());
        assert!(file_uri_to_path("file:relative").is_none());
    }

    #[test]
    fn missing_resources_warn_and_fall_back() {
        let rec = Recorder::default();
        let _i = new(&rec);
        let log = rec.0.lock().unwrap();
        assert_eq!(log.len(), 1);
        assert_eq!(log[0].0, Status::Warning);
        assert_eq!(log[0].1, "logStatusWarning");
        assert!(log[0].2.contains("built-in reference vault"));
    }

    /// The file behind the resource URI is read (percent-decoded path): no fallback warning. Whether this
    /// content parses depends on the reference-vault format; if it does not, the error names the file.
    #[test]
    fn reference_file_is_read_from_the_resource_uri() {
        let dir = std::env::temp_dir().join(format!("polevault fmi {}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(REFERENCE_FILE);
        std::fs::write(&file, "not a reference vault\n").unwrap();
        let uri = format!("file://{}", dir.display().to_string().replace(' ', "%20"));
        let rec = Recorder::default();
        let i = Instance::instantiate(
            Some("r"),
            CO_SIMULATION,
            Some(this_guid()),
            Some(&uri),
            false,
            Some(Box::new(rec.clone())),
        );
        let log = rec.0.lock().unwrap().clone();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(!log.iter().any(|m| m.2.contains("built-in")), "{log:?}");
        if i.is_none() {
            assert_eq!(log.len(), 1);
            assert!(log[0].2.contains(&file.display().to_string()), "{log:?}");
        } else {
            assert!(log.is_empty(), "{log:?}");
        }
    }

    #[test]
    fn a_failed_set_changes_nothing() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        let st = i.set_real(Ok(&[1, 2, 9999]), Ok(&[5.0, 0.03, 1.0]));
        assert_eq!(st, Status::Error);
        assert_eq!(i.model.params, VaultParams::default());
        assert!(rec.0.lock().unwrap().last().unwrap().2.contains("9999"));
    }

    /// A step that cannot be taken: an external driver asks the connector for a 1.5 m jump in 10 ms.
    #[test]
    fn a_failed_step_is_discarded_and_recoverable() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        assert_eq!(i.set_integer(Ok(&[13]), Ok(&[2])), Status::Ok); // vaulter.motionSource = external
        assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 2.5), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        let mut x0 = [0.0];
        assert_eq!(i.get_real(Ok(&[200]), Ok(&mut x0)), Status::Ok);
        assert_eq!(i.do_step(0.0, 0.01, true), Status::Ok);
        let mut saved: StateHandle = std::ptr::null_mut();
        assert_eq!(i.get_fmu_state(Ok(&mut saved)), Status::Ok);
        let mut y0 = [0.0];
        assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y0)), Status::Ok);

        assert_eq!(i.set_real(Ok(&[200]), Ok(&[x0[0] + 1.5])), Status::Ok);
        assert_eq!(i.do_step(0.01, 0.01, true), Status::Discard);
        assert_eq!(i.machine_state(), MachineState::StepFailed);
        let last = rec.0.lock().unwrap().last().unwrap().clone();
        assert_eq!(last.0, Status::Discard);
        assert_eq!(last.1, "logStatusWarning");
        assert!(
            last.2.starts_with("fmi2DoStep: step from 0.01 s"),
            "{}",
            last.2
        );

        let mut t = 0.0;
        assert_eq!(
            i.get_real_status(LAST_SUCCESSFUL_TIME, Ok(&mut t)),
            Status::Ok
        );
        assert_eq!(t, 0.01);
        let mut term = 0;
        assert_eq!(i.get_boolean_status(TERMINATED, Ok(&mut term)), Status::Ok);
        assert_eq!(term, 1);
        // The state is that of the start of the step.
        let mut y1 = [0.0];
        assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y1)), Status::Ok);
        assert_eq!(y1[0].to_bits(), y0[0].to_bits());
        // No DoStep from stepFailed; restoring a state recovers.
        let mut j = new(&rec);
        j.model = i.model.clone();
        assert_eq!(j.do_step(0.01, 0.01, true), Status::Error);
        assert_eq!(i.set_fmu_state(saved), Status::Ok);
        assert_eq!(i.machine_state(), MachineState::StepComplete);
        assert_eq!(i.do_step(0.01, 0.01, true), Status::Ok);
        assert_eq!(i.get_boolean_status(TERMINATED, Ok(&mut term)), Status::Ok);
        assert_eq!(term, 0);
        // fmi2Terminate is allowed after a discarded step.
        assert_eq!(i.set_real(Ok(&[200]), Ok(&[x0[0] + 1.5])), Status::Ok);
        assert_eq!(i.do_step(0.02, 0.01, true), Status::Discard);
        assert_eq!(i.terminate(), Status::Ok);
    }

    #[test]
    fn outputs_in_initialization_mode_and_parameter_errors_name_the_variable() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        let mut y = [0.0];
        assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y)), Status::Ok);
        // Thicker wall than radius: the preview vault and fmi2ExitInitializationMode refuse it.
        assert_eq!(i.set_real(Ok(&[3]), Ok(&[0.05])), Status::Ok);
        assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y)), Status::Error);
        let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
        assert!(msg.contains("pole.thickness (vr 3)"), "{msg}");
        assert_eq!(i.machine_state(), MachineState::Error);
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.set_integer(Ok(&[7]), Ok(&[1])), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Error);
        let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
        assert!(
            msg.starts_with("fmi2ExitInitializationMode: parameter pole.nElements (vr 7)"),
            "{msg}"
        );
    }

    #[test]
    fn calculated_parameters_follow_the_parameters() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        let mut ei = [0.0];
        assert_eq!(i.get_real(Ok(&[100]), Ok(&mut ei)), Status::Ok);
        assert_eq!(i.set_real(Ok(&[6]), Ok(&[2.0 * 37.5e9])), Status::Ok);
        let mut ei2 = [0.0];
        assert_eq!(i.get_real(Ok(&[100]), Ok(&mut ei2)), Status::Ok);
        assert!((ei2[0] / ei[0] - 2.0).abs() < 1e-12);
    }
}
