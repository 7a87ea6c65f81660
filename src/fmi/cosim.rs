//! A generic FMI 2.0 Co-Simulation slave in safe Rust: the state machine, variable access through a typed
//! table, fmi2DoStep with all-or-nothing steps, FMU states and their serialized form, logging — written once
//! for any model that implements [`CoSimModel`] (the model-specific part: the variable table, get / set of
//! one variable, the step, the model state as numbers). [`Slave<M>`] implements [`Fmi2Instance`], so
//! `polevault::fmi2_exports!(polevault::fmi::cosim::Slave<MyModel>);` in a cdylib is a complete FMU with the
//! hardening of [`super::ffi`]. The allowed states per function are THE table of [`super::masks`] (shared
//! with PoleVault.fmu's instance); [`model_description_xml`] writes a model's modelDescription.xml from its
//! table, and [`guid_of_text`](super::model_description::guid_of_text) gives its GUID at compile time.
//!
//! Used by Vaulter.fmu (`vaulter/`). PoleVault.fmu's own [`super::Instance`] predates it and implements
//! [`Fmi2Instance`] directly (it shares the masks, the status and machine-state types and the C boundary).

use std::collections::HashMap;
use std::ffi::c_void;
use std::path::PathBuf;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer as XmlWriter;

use super::abi::Fmi2Instance;
use super::instance::{
    file_uri_to_path, masks, Arg, Logger, NullArg, StateHandle, Status, CO_SIMULATION,
    DO_STEP_STATUS, LAST_SUCCESSFUL_TIME, MODEL_EXCHANGE, PENDING_STATUS, TERMINATED,
};
use super::state::MachineState;
use super::variables::{Causality, EnumItem, Initial, UnitDef, VarType, Variability};
use crate::vault::serial::{Reader, Writer};

/// One scalar variable of a [`CoSimModel`]'s table.
#[derive(Clone, Copy, Debug)]
pub struct ModelVariable {
    /// Name (structured naming convention).
    pub name: &'static str,
    /// Value reference (the table is sorted by it).
    pub vr: u32,
    /// Type (Real, Integer, Boolean).
    pub ty: VarType,
    /// parameter, input or output.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Unit (Reals).
    pub unit: Option<&'static str>,
    /// Display unit.
    pub display_unit: Option<&'static str>,
    /// Lower and upper bound.
    pub min: Option<f64>,
    /// Upper bound.
    pub max: Option<f64>,
    /// Start value of parameters and inputs (Booleans and Integers as 0 / 1 / n).
    pub start: Option<f64>,
    /// Outputs: the value references of the inputs it depends on directly (`dependencies`; empty when inputs
    /// act only through fmi2DoStep).
    pub depends_on: &'static [u32],
    /// Real outputs: whether fmi2GetRealOutputDerivatives gives its first derivative.
    pub has_derivative: bool,
    /// One-line description.
    pub description: &'static str,
}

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
    /// generationTool.
    pub generation_tool: &'static str,
    /// Units used by the variables.
    pub units: &'static [UnitDef],
    /// Enumeration types (TypeDefinitions) the variables declare: name, description, items.
    pub enumerations: &'static [(&'static str, &'static str, &'static [EnumItem])],
    /// Log categories beyond logStatusError and logStatusWarning (name, description).
    pub log_categories: &'static [(&'static str, &'static str)],
    /// DefaultExperiment: start, stop, step.
    pub default_experiment: [f64; 3],
}

/// Why a step failed: discarded (the model is as before the step and may retry) or an error.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// fmi2Discard.
    Discard(String),
    /// fmi2Error.
    Error(String),
}

/// The model-specific part of a Co-Simulation FMU.
pub trait CoSimModel: Clone + Send + 'static {
    /// Magic of the C component (8 ASCII bytes, distinct per model).
    const MAGIC: u64;
    /// Magic of its serialized FMU states.
    const STATE_MAGIC: [u8; 8];
    /// Version of the serialized model state.
    const STATE_VERSION: u32;
    /// The GUID (the hash of the committed model description).
    fn guid() -> &'static str;
    /// modelDescription.xml's header data.
    fn description() -> &'static Description;
    /// The variable table, sorted by value reference.
    fn variables() -> &'static [ModelVariable];
    /// The model at fmi2Instantiate (parameters and inputs at their start values); `resources` is the
    /// instance's resource directory, if any. The string is a warning to log.
    fn instantiate(resources: Option<PathBuf>) -> Result<(Self, Option<String>), String>;
    /// The value of `v` (every type as f64); from fmi2EnterInitializationMode on, outputs too (before
    /// fmi2ExitInitializationMode computed from the parameters and the inputs as set).
    fn get(&self, v: &ModelVariable) -> Result<f64, String>;
    /// Sets a parameter or input (already checked: type, causality, state).
    fn set(&mut self, v: &ModelVariable, x: f64) -> Result<(), String>;
    /// fmi2SetRealInputDerivatives for one input (order 1 only is ever passed).
    fn set_input_derivative(&mut self, v: &ModelVariable, x: f64) -> Result<(), String>;
    /// The first time derivative of a Real output with `has_derivative`.
    fn output_derivative(&self, v: &ModelVariable) -> Result<f64, String>;
    /// fmi2ExitInitializationMode at `start_time`: checks the parameters and starts the model. `Some` warning:
    /// logged, and fmi2ExitInitializationMode answers fmi2Warning (the model is started all the same).
    fn initialize(&mut self, start_time: f64) -> Result<Option<String>, String>;
    /// One communication step from `t` to `t + h`. On error the slave keeps the model as before the call.
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(&str)) -> Result<(), StepError>;
    /// The model's state as numbers (for FMU states).
    fn save(&self) -> Vec<f64>;
    /// The model of `save`'s numbers, validated like the values it replaces; `fresh` is a newly instantiated
    /// model (resources).
    fn load(fresh: &Self, data: &[f64]) -> Result<Self, String>;
}

/// Everything an FMU state of a slave holds.
#[derive(Clone, Debug)]
struct Snapshot<M> {
    machine: MachineState,
    model: M,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    last_successful_time: f64,
}

/// A failed call: the status and the message.
struct Fail(Status, String);

fn error(msg: impl Into<String>) -> Fail {
    Fail(Status::Error, msg.into())
}

impl From<NullArg> for Fail {
    fn from(a: NullArg) -> Self {
        error(format!("argument {} is NULL", a.0))
    }
}

type Res = Result<Status, Fail>;

/// THE generic Co-Simulation slave of a [`CoSimModel`].
pub struct Slave<M: CoSimModel> {
    logger: Option<Box<dyn Logger>>,
    /// Per category: logStatusError, logStatusWarning, then the model's.
    enabled: Vec<bool>,
    fresh: M,
    s: Snapshot<M>,
    states: HashMap<usize, Box<Snapshot<M>>>,
}

const ERR: usize = 0;
const WARN: usize = 1;

fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl<M: CoSimModel> Slave<M> {
    fn category_names() -> Vec<&'static str> {
        let mut v = vec!["logStatusError", "logStatusWarning"];
        v.extend(M::description().log_categories.iter().map(|(n, _)| *n));
        v
    }

    fn emit(&self, status: Status, category: usize, msg: &str) {
        if let (Some(l), true) = (&self.logger, self.enabled[category]) {
            l.log(status, Self::category_names()[category], msg);
        }
    }

    fn log_status(&self, status: Status, msg: &str) {
        let cat = match status {
            Status::Error | Status::Fatal => ERR,
            _ => WARN,
        };
        self.emit(status, cat, msg);
    }

    /// The state machine: runs `f` if `func` is allowed now; logs a failure and moves to `error` for errors.
    fn call(
        &mut self,
        func: &'static str,
        allowed: u32,
        f: impl FnOnce(&mut Self) -> Res,
    ) -> Status {
        let st = self.s.machine;
        if st == MachineState::Fatal {
            self.log_status(
                Status::Fatal,
                &format!("{func}: Illegal call sequence: the instance is fatal after an internal error; only fmi2FreeInstance is allowed"),
            );
            return Status::Fatal;
        }
        if st.bit() & allowed == 0 {
            let names: Vec<_> = MachineState::ALL
                .iter()
                .filter(|s| s.bit() & allowed != 0)
                .map(|s| s.name())
                .collect();
            self.log_status(
                Status::Error,
                &format!(
                    "{func}: Illegal call sequence: not allowed in state {} (allowed in: {})",
                    st.name(),
                    names.join(", ")
                ),
            );
            self.s.machine = MachineState::Error;
            return Status::Error;
        }
        match f(self) {
            Ok(s) => s,
            Err(Fail(status, msg)) => {
                self.log_status(status, &format!("{func}: {msg}"));
                if status >= Status::Error && self.s.machine != MachineState::Fatal {
                    self.s.machine = MachineState::Error;
                }
                status
            }
        }
    }

    fn lookup(vr: u32) -> Result<&'static ModelVariable, Fail> {
        let t = M::variables();
        t.binary_search_by_key(&vr, |v| v.vr)
            .map(|i| &t[i])
            .map_err(|_| error(format!("unknown value reference {vr}")))
    }

    fn label(v: &ModelVariable) -> String {
        format!("{} (vr {})", v.name, v.vr)
    }

    fn check_family(v: &ModelVariable, family: &str) -> Result<(), Fail> {
        if v.ty.access_name() != family {
            return Err(error(format!(
                "{} is of type {}; use fmi2Get{}/fmi2Set{}",
                Self::label(v),
                v.ty.access_name(),
                v.ty.access_name(),
                v.ty.access_name()
            )));
        }
        Ok(())
    }

    fn check_len<T, U>(a: &[T], b: &[U]) -> Result<(), Fail> {
        if a.len() != b.len() {
            return Err(error(format!(
                "{} value references but {} values",
                a.len(),
                b.len()
            )));
        }
        Ok(())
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
            let (vr, values) = (vr?, values?);
            Self::check_len(vr, values)?;
            for (r, out) in vr.iter().zip(values.iter_mut()) {
                let v = Self::lookup(*r)?;
                Self::check_family(v, family)?;
                *out = convert(
                    s.s.model
                        .get(v)
                        .map_err(|m| error(format!("{}: {m}", Self::label(v))))?,
                );
            }
            Ok(Status::Ok)
        })
    }

    fn set<T: Copy>(
        &mut self,
        func: &'static str,
        family: &'static str,
        vr: Arg<&[u32]>,
        values: Arg<&[T]>,
        convert: fn(T) -> Result<f64, String>,
    ) -> Status {
        self.call(func, masks::SET_VALUES, |s| {
            let (vr, values) = (vr?, values?);
            Self::check_len(vr, values)?;
            let mut model = s.s.model.clone();
            for (r, x) in vr.iter().zip(values) {
                let v = Self::lookup(*r)?;
                Self::check_family(v, family)?;
                match v.causality {
                    Causality::Input => {}
                    Causality::Parameter
                        if matches!(
                            s.s.machine,
                            MachineState::Instantiated | MachineState::InitializationMode
                        ) => {}
                    Causality::Parameter => {
                        return Err(error(format!(
                        "{} is a fixed parameter; it cannot be set after initialization (state {})",
                        Self::label(v),
                        s.s.machine.name()
                    )))
                    }
                    c => {
                        return Err(error(format!(
                            "{} is a{} {} and cannot be set",
                            Self::label(v),
                            if c == Causality::Output { "n" } else { "" },
                            c.name()
                        )))
                    }
                }
                let x = convert(*x).map_err(|m| error(format!("{}: {m}", Self::label(v))))?;
                if let (Some(lo), true) = (v.min, v.ty != VarType::Boolean) {
                    if x < lo {
                        return Err(error(format!(
                            "{}: {x} is below the minimum {lo}",
                            Self::label(v)
                        )));
                    }
                }
                if let Some(hi) = v.max {
                    if x > hi {
                        return Err(error(format!(
                            "{}: {x} is above the maximum {hi}",
                            Self::label(v)
                        )));
                    }
                }
                model
                    .set(v, x)
                    .map_err(|m| error(format!("{}: {m}", Self::label(v))))?;
            }
            s.s.model = model;
            Ok(Status::Ok)
        })
    }

    fn known(&self, h: StateHandle, arg: &str) -> Result<usize, Fail> {
        if h.is_null() {
            return Err(error(format!("{arg} is NULL")));
        }
        let key = h as usize;
        if !self.states.contains_key(&key) {
            return Err(error(format!(
                "{arg} {h:p} is not an FMU state of this instance (or was freed)"
            )));
        }
        Ok(key)
    }

    fn store(&mut self, snap: Snapshot<M>) -> StateHandle {
        let b = Box::new(snap);
        let h = &*b as *const Snapshot<M> as *mut c_void;
        self.states.insert(h as usize, b);
        h
    }

    fn serialize(snap: &Snapshot<M>) -> Vec<u8> {
        let mut w = Writer::default();
        w.u8(snap.machine as u8);
        w.f64(snap.start_time);
        w.bool(snap.stop_time.is_some());
        w.f64(snap.stop_time.unwrap_or(0.0));
        w.f64(snap.time);
        w.f64(snap.last_successful_time);
        let data = snap.model.save();
        w.u64(data.len() as u64);
        w.f64s(&data);
        let payload = w.0;
        let guid = M::guid().as_bytes();
        let mut h = Writer(Vec::with_capacity(payload.len() + 64));
        h.0.extend_from_slice(&M::STATE_MAGIC);
        h.u32(M::STATE_VERSION);
        h.u32(guid.len() as u32);
        h.0.extend_from_slice(guid);
        h.u64(payload.len() as u64);
        h.u64(fnv1a64(&payload));
        h.0.extend_from_slice(&payload);
        h.0
    }

    fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let mut r = Reader::new(bytes);
        if r.take(8, "magic")? != M::STATE_MAGIC {
            return Err(format!(
                "not a {} FMU state (wrong magic)",
                M::description().model_name
            ));
        }
        let version = r.u32("format version")?;
        if version != M::STATE_VERSION {
            return Err(format!(
                "format version {version}, this FMU reads version {}",
                M::STATE_VERSION
            ));
        }
        let glen = r.u32("GUID length")? as usize;
        let guid = r.take(glen, "GUID")?;
        if guid != M::guid().as_bytes() {
            return Err(format!(
                "state of another FMU (GUID {}, this FMU is {})",
                String::from_utf8_lossy(guid),
                M::guid()
            ));
        }
        let plen = r.len("payload length")?;
        let checksum = r.u64("checksum")?;
        let payload = r.take(plen, "payload")?;
        if r.pos() != bytes.len() {
            return Err(format!(
                "{} bytes after the end of the state",
                bytes.len() - r.pos()
            ));
        }
        if fnv1a64(payload) != checksum {
            return Err("checksum mismatch: the state is corrupted".into());
        }
        let mut r = Reader::new(payload);
        let m = r.u8("state-machine state")?;
        let machine = MachineState::ALL
            .get(m as usize)
            .copied()
            .filter(|s| {
                !matches!(
                    s,
                    MachineState::Fatal | MachineState::StepInProgress | MachineState::StepCanceled
                )
            })
            .ok_or_else(|| format!("{m} is not a state an FMU state can be taken in"))?;
        let start_time = r.f64("start time")?;
        let has_stop = r.bool("stop time defined")?;
        let stop = r.f64("stop time")?;
        let time = r.f64("time")?;
        let last = r.f64("last successful time")?;
        for (name, v) in [
            ("start time", start_time),
            ("stop time", stop),
            ("time", time),
            ("last successful time", last),
        ] {
            if !v.is_finite() {
                return Err(format!("{name}: {v} is not finite"));
            }
        }
        if time < start_time || last > time || (has_stop && stop < start_time) {
            return Err(format!(
                "times out of order: start {start_time}, last successful {last}, time {time}"
            ));
        }
        let n = r.len("model state length")?;
        let data = r.f64s("model state", n)?;
        r.finish("the payload")?;
        let model = M::load(&self.fresh, &data)?;
        Ok(Snapshot {
            machine,
            model,
            start_time,
            stop_time: has_stop.then_some(stop),
            time,
            last_successful_time: last,
        })
    }

    fn status_kind(func: &str, kind: i32, wanted: i32) -> Res {
        if !(DO_STEP_STATUS..=TERMINATED).contains(&kind) {
            return Err(error(format!("{kind} is not an fmi2StatusKind")));
        }
        if kind != wanted {
            return Err(Fail(
                Status::Discard,
                format!("status kind {kind} is not available through {func}"),
            ));
        }
        Ok(Status::Ok)
    }

    /// The state of the state machine.
    pub fn machine_state(&self) -> MachineState {
        self.s.machine
    }

    /// The model (for tests and tools).
    pub fn model(&self) -> &M {
        &self.s.model
    }
}

fn real_value(x: f64) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("value {x} is not finite"))
    }
}

impl<M: CoSimModel> Fmi2Instance for Slave<M> {
    const MAGIC: u64 = M::MAGIC;

    fn instantiate(
        name: Option<&str>,
        fmu_type: i32,
        guid: Option<&str>,
        resource_location: Option<&str>,
        logging_on: bool,
        logger: Option<Box<dyn Logger>>,
    ) -> Option<Self> {
        let n = 2 + M::description().log_categories.len();
        let mut enabled = vec![logging_on; n];
        enabled[ERR] = true;
        enabled[WARN] = true;
        let fail = |msg: String| {
            if let Some(l) = &logger {
                l.log(
                    Status::Error,
                    "logStatusError",
                    &format!("fmi2Instantiate: {msg}"),
                );
            }
        };
        if name.is_none_or(str::is_empty) {
            fail("instanceName is NULL or empty".into());
            return None;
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
            Some(g) if g == M::guid() => {}
            Some(g) => {
                fail(format!("wrong GUID {g:?}; this FMU is {}", M::guid()));
                return None;
            }
            None => {
                fail(format!("fmuGUID is NULL; this FMU is {}", M::guid()));
                return None;
            }
        }
        let resources = resource_location.and_then(file_uri_to_path);
        let (model, warning) = match M::instantiate(resources) {
            Ok(m) => m,
            Err(msg) => {
                fail(msg);
                return None;
            }
        };
        let slave = Slave {
            logger,
            enabled,
            fresh: model.clone(),
            s: Snapshot {
                machine: MachineState::Instantiated,
                model,
                start_time: 0.0,
                stop_time: None,
                time: 0.0,
                last_successful_time: 0.0,
            },
            states: HashMap::new(),
        };
        if let Some(w) = warning {
            slave.log_status(Status::Warning, &format!("fmi2Instantiate: {w}"));
        }
        Some(slave)
    }

    fn enter_fatal(&mut self, func: &str, panic_message: &str) {
        self.s.machine = MachineState::Fatal;
        self.log_status(
            Status::Fatal,
            &format!("{func}: internal error (panic: {panic_message}); the instance is unusable, free it"),
        );
    }

    fn log_error(&self, msg: &str) {
        self.log_status(Status::Error, msg);
    }

    fn set_debug_logging(&mut self, on: bool, categories: Arg<&[Option<String>]>) -> Status {
        self.call("fmi2SetDebugLogging", masks::SET_DEBUG_LOGGING, |s| {
            let cats = categories?;
            let names = Self::category_names();
            let mut parsed = Vec::with_capacity(cats.len());
            for c in cats {
                let Some(name) = c else {
                    return Err(error("a category is NULL"));
                };
                let Some(k) = names.iter().position(|n| n == name) else {
                    return Err(error(format!(
                        "unknown log category {name:?} (this FMU has {})",
                        names.join(", ")
                    )));
                };
                parsed.push(k);
            }
            let errors = s.enabled[ERR];
            if parsed.is_empty() {
                s.enabled.iter_mut().for_each(|e| *e = on);
                s.enabled[ERR] = errors || on;
            } else if on {
                s.enabled.iter_mut().for_each(|e| *e = false);
                s.enabled[ERR] = errors;
                for k in parsed {
                    s.enabled[k] = true;
                }
            } else {
                for k in parsed {
                    s.enabled[k] = false;
                }
            }
            Ok(Status::Ok)
        })
    }

    fn setup_experiment(&mut self, td: bool, tol: f64, start: f64, sd: bool, stop: f64) -> Status {
        self.call("fmi2SetupExperiment", masks::SETUP_EXPERIMENT, |s| {
            if !start.is_finite() {
                return Err(error(format!("startTime {start} is not finite")));
            }
            if sd && !(stop.is_finite() && stop >= start) {
                return Err(error(format!(
                    "stopTime {stop} is not a finite time >= startTime {start}"
                )));
            }
            if td && !(tol.is_finite() && tol > 0.0) {
                return Err(error(format!("tolerance {tol} is not finite and > 0")));
            }
            s.s.start_time = start;
            s.s.time = start;
            s.s.last_successful_time = start;
            s.s.stop_time = sd.then_some(stop);
            Ok(Status::Ok)
        })
    }

    fn enter_initialization_mode(&mut self) -> Status {
        self.call(
            "fmi2EnterInitializationMode",
            masks::ENTER_INITIALIZATION_MODE,
            |s| {
                s.s.machine = MachineState::InitializationMode;
                Ok(Status::Ok)
            },
        )
    }

    fn exit_initialization_mode(&mut self) -> Status {
        self.call(
            "fmi2ExitInitializationMode",
            masks::EXIT_INITIALIZATION_MODE,
            |s| {
                let mut model = s.s.model.clone();
                let warning = model.initialize(s.s.start_time).map_err(error)?;
                s.s.model = model;
                s.s.time = s.s.start_time;
                s.s.last_successful_time = s.s.start_time;
                s.s.machine = MachineState::StepComplete;
                match warning {
                    None => Ok(Status::Ok),
                    Some(w) => {
                        s.log_status(Status::Warning, &format!("fmi2ExitInitializationMode: {w}"));
                        Ok(Status::Warning)
                    }
                }
            },
        )
    }

    fn terminate(&mut self) -> Status {
        self.call("fmi2Terminate", masks::TERMINATE, |s| {
            s.s.machine = MachineState::Terminated;
            Ok(Status::Ok)
        })
    }

    fn reset(&mut self) -> Status {
        self.call("fmi2Reset", masks::RESET, |s| {
            s.s = Snapshot {
                machine: MachineState::Instantiated,
                model: s.fresh.clone(),
                start_time: 0.0,
                stop_time: None,
                time: 0.0,
                last_successful_time: 0.0,
            };
            Ok(Status::Ok)
        })
    }

    fn get_real(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [f64]>) -> Status {
        self.get("fmi2GetReal", "Real", vr, values, |x| x)
    }
    fn get_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        self.get("fmi2GetInteger", "Integer", vr, values, |x| x as i32)
    }
    fn get_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [i32]>) -> Status {
        self.get("fmi2GetBoolean", "Boolean", vr, values, |x| {
            i32::from(x != 0.0)
        })
    }
    fn get_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&mut [T]>) -> Status {
        self.call("fmi2GetString", masks::GET_VALUES, |_| {
            let (vr, values) = (vr?, values?);
            Self::check_len(vr, values)?;
            for r in vr {
                Self::check_family(Self::lookup(*r)?, "String")?;
            }
            Ok(Status::Ok)
        })
    }
    fn set_real(&mut self, vr: Arg<&[u32]>, values: Arg<&[f64]>) -> Status {
        self.set("fmi2SetReal", "Real", vr, values, real_value)
    }
    fn set_integer(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        self.set("fmi2SetInteger", "Integer", vr, values, |x| {
            Ok(f64::from(x))
        })
    }
    fn set_boolean(&mut self, vr: Arg<&[u32]>, values: Arg<&[i32]>) -> Status {
        self.set("fmi2SetBoolean", "Boolean", vr, values, |x| {
            Ok(f64::from(u8::from(x != 0)))
        })
    }
    fn set_string<T>(&mut self, vr: Arg<&[u32]>, values: Arg<&[T]>) -> Status {
        self.call("fmi2SetString", masks::SET_VALUES, |_| {
            let (vr, values) = (vr?, values?);
            Self::check_len(vr, values)?;
            for r in vr {
                Self::check_family(Self::lookup(*r)?, "String")?;
            }
            Ok(Status::Ok)
        })
    }

    fn get_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status {
        self.call("fmi2GetFMUstate", masks::FMU_STATE, |s| {
            let state = state?;
            if state.is_null() {
                *state = s.store(s.s.clone());
            } else {
                let key = s.known(*state, "*FMUstate")?;
                **s.states.get_mut(&key).expect("known") = s.s.clone();
            }
            Ok(Status::Ok)
        })
    }
    fn set_fmu_state(&mut self, state: StateHandle) -> Status {
        self.call("fmi2SetFMUstate", masks::FMU_STATE, |s| {
            let key = s.known(state, "FMUstate")?;
            s.s = (*s.states[&key]).clone();
            Ok(Status::Ok)
        })
    }
    fn free_fmu_state(&mut self, state: Arg<&mut StateHandle>) -> Status {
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
    fn serialized_fmu_state_size(&mut self, state: StateHandle, size: Arg<&mut usize>) -> Status {
        self.call("fmi2SerializedFMUstateSize", masks::FMU_STATE, |s| {
            let size = size?;
            let key = s.known(state, "FMUstate")?;
            *size = Self::serialize(&s.states[&key]).len();
            Ok(Status::Ok)
        })
    }
    fn serialize_fmu_state(&mut self, state: StateHandle, buffer: Arg<&mut [u8]>) -> Status {
        self.call("fmi2SerializeFMUstate", masks::FMU_STATE, |s| {
            let key = s.known(state, "FMUstate")?;
            let bytes = Self::serialize(&s.states[&key]);
            let buffer = buffer?;
            if buffer.len() != bytes.len() {
                return Err(error(format!(
                    "size {} is not the serialized size {} (fmi2SerializedFMUstateSize)",
                    buffer.len(),
                    bytes.len()
                )));
            }
            buffer.copy_from_slice(&bytes);
            Ok(Status::Ok)
        })
    }
    fn deserialize_fmu_state(&mut self, bytes: Arg<&[u8]>, state: Arg<&mut StateHandle>) -> Status {
        self.call("fmi2DeSerializeFMUstate", masks::FMU_STATE, |s| {
            let bytes = bytes?;
            let state = state?;
            let snap = s
                .deserialize(bytes)
                .map_err(|m| error(format!("cannot read the serialized FMU state: {m}")))?;
            *state = s.store(snap);
            Ok(Status::Ok)
        })
    }
    fn get_directional_derivative(&mut self) -> Status {
        self.call(
            "fmi2GetDirectionalDerivative",
            masks::GET_DIRECTIONAL_DERIVATIVE,
            |_| {
                Err(error(
                "directional derivatives are not provided (providesDirectionalDerivative = false)",
            ))
            },
        )
    }

    fn set_real_input_derivatives(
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
                Self::check_len(vr, order)?;
                Self::check_len(vr, values)?;
                let mut model = s.s.model.clone();
                for ((r, o), x) in vr.iter().zip(order).zip(values) {
                    let v = Self::lookup(*r)?;
                    if !(v.causality == Causality::Input && v.ty == VarType::Real) {
                        return Err(error(format!("{} is not a Real input", Self::label(v))));
                    }
                    if *o != 1 {
                        return Err(error(format!(
                            "{}: derivative order {o} is not supported (only order 1)",
                            Self::label(v)
                        )));
                    }
                    if !x.is_finite() {
                        return Err(error(format!(
                            "{}: derivative {x} is not finite",
                            Self::label(v)
                        )));
                    }
                    model
                        .set_input_derivative(v, *x)
                        .map_err(|m| error(format!("{}: {m}", Self::label(v))))?;
                }
                s.s.model = model;
                Ok(Status::Ok)
            },
        )
    }

    fn get_real_output_derivatives(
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
                Self::check_len(vr, order)?;
                Self::check_len(vr, values)?;
                for ((r, o), x) in vr.iter().zip(order).zip(values.iter_mut()) {
                    let v = Self::lookup(*r)?;
                    if !v.has_derivative {
                        return Err(error(format!(
                            "{} has no output derivative",
                            Self::label(v)
                        )));
                    }
                    if *o != 1 {
                        return Err(error(format!(
                        "{}: derivative order {o} is not supported (maxOutputDerivativeOrder = 1)",
                        Self::label(v)
                    )));
                    }
                    *x =
                        s.s.model
                            .output_derivative(v)
                            .map_err(|m| error(format!("{}: {m}", Self::label(v))))?;
                }
                Ok(Status::Ok)
            },
        )
    }

    fn do_step(&mut self, current: f64, step: f64, _no_prior: bool) -> Status {
        self.call("fmi2DoStep", masks::DO_STEP, |s| {
            if !(step.is_finite() && step > 0.0) {
                return Err(error(format!("communicationStepSize {step} is not finite and > 0")));
            }
            let time = s.s.time;
            let tol = 1e-6 * step + 8.0 * f64::EPSILON * time.abs();
            if !current.is_finite() || (current - time).abs() > tol {
                return Err(error(format!(
                    "currentCommunicationPoint {current} s is not the FMU's time {time} s (tolerance {tol:e} s)"
                )));
            }
            let t_end = current + step;
            if let Some(stop) = s.s.stop_time {
                if t_end > stop + tol {
                    return Err(error(format!(
                        "the step would end at {t_end} s, after the stop time {stop} s"
                    )));
                }
            }
            let mut model = s.s.model.clone();
            let mut lines = Vec::new();
            let r = model.do_step(time, t_end - time, &mut |m| lines.push(m.to_owned()));
            for l in &lines {
                if s.enabled.len() > 2 && s.enabled[2] {
                    s.emit(Status::Ok, 2, &format!("fmi2DoStep: {l}"));
                }
            }
            match r {
                Ok(()) => {
                    s.s.model = model;
                    s.s.time = t_end;
                    s.s.last_successful_time = t_end;
                    Ok(Status::Ok)
                }
                Err(StepError::Discard(m)) => {
                    s.s.machine = MachineState::StepFailed;
                    Err(Fail(
                        Status::Discard,
                        format!(
                            "step from {time} s to {t_end} s discarded: {m}; the FMU is still at {time} s \
                             (fmi2LastSuccessfulTime); restore a state with fmi2SetFMUstate to retry"
                        ),
                    ))
                }
                Err(StepError::Error(m)) => Err(error(format!("step from {time} s to {t_end} s failed: {m}"))),
            }
        })
    }

    fn cancel_step(&mut self) -> Status {
        self.call("fmi2CancelStep", masks::CANCEL_STEP, |_| {
            Err(error(
                "no asynchronous step (canRunAsynchronuously = false)",
            ))
        })
    }

    fn get_status(&mut self, kind: i32, value: Arg<&mut Status>) -> Status {
        self.call("fmi2GetStatus", masks::GET_STATUS, |_| {
            let _ = value?;
            Self::status_kind("fmi2GetStatus", kind, DO_STEP_STATUS)?;
            Err(Fail(
                Status::Discard,
                "fmi2DoStepStatus: no asynchronous step (fmi2DoStep never returns fmi2Pending)"
                    .into(),
            ))
        })
    }
    fn get_real_status(&mut self, kind: i32, value: Arg<&mut f64>) -> Status {
        self.call("fmi2GetRealStatus", masks::GET_STATUS, |s| {
            let value = value?;
            Self::status_kind("fmi2GetRealStatus", kind, LAST_SUCCESSFUL_TIME)?;
            *value = s.s.last_successful_time;
            Ok(Status::Ok)
        })
    }
    fn get_integer_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status {
        self.call("fmi2GetIntegerStatus", masks::GET_STATUS, |_| {
            let _ = value?;
            Self::status_kind("fmi2GetIntegerStatus", kind, -1)
        })
    }
    /// fmi2Terminated: always false (a discarded step can be retried from an FMU state).
    fn get_boolean_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status {
        self.call("fmi2GetBooleanStatus", masks::GET_STATUS, |_| {
            let value = value?;
            Self::status_kind("fmi2GetBooleanStatus", kind, TERMINATED)?;
            *value = 0;
            Ok(Status::Ok)
        })
    }
    fn get_string_status<T>(&mut self, kind: i32, value: Arg<&mut T>) -> Status {
        self.call("fmi2GetStringStatus", masks::GET_STATUS, |_| {
            let _ = value?;
            Self::status_kind("fmi2GetStringStatus", kind, PENDING_STATUS)?;
            Err(Fail(
                Status::Discard,
                "fmi2PendingStatus: no asynchronous step (fmi2DoStep never returns fmi2Pending)"
                    .into(),
            ))
        })
    }
}

// ================================================================= modelDescription.xml

fn real(x: f64) -> String {
    format!("{x:?}")
}

struct Xml(XmlWriter<Vec<u8>>);

impl Xml {
    fn el(&mut self, name: &str, attrs: &[(&str, String)], empty: bool) {
        let mut e = BytesStart::new(name);
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        let ev = if empty {
            Event::Empty(e)
        } else {
            Event::Start(e)
        };
        self.0.write_event(ev).expect("write to Vec");
    }
    fn close(&mut self, name: &str) {
        self.0
            .write_event(Event::End(BytesEnd::new(name)))
            .expect("write to Vec");
    }
}

fn a(k: &'static str, v: impl Into<String>) -> (&'static str, String) {
    (k, v.into())
}

/// The modelDescription.xml of model `M` with `guid` (FMI 2.0 Co-Simulation): generated from its table.
pub fn model_description_xml<M: CoSimModel>(guid: &str) -> String {
    let d = M::description();
    let vars = M::variables();
    let mut x = Xml(XmlWriter::new_with_indent(Vec::new(), b' ', 2));
    x.0.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("write to Vec");
    x.el(
        "fmiModelDescription",
        &[
            a("fmiVersion", "2.0"),
            a("modelName", d.model_name),
            a("guid", guid),
            a("description", d.description),
            a("version", d.version),
            a("license", "MIT"),
            a("generationTool", d.generation_tool),
            a("variableNamingConvention", "structured"),
            a("numberOfEventIndicators", "0"),
        ],
        false,
    );
    let any_derivative = vars.iter().any(|v| v.has_derivative);
    x.el(
        "CoSimulation",
        &[
            a("modelIdentifier", d.model_identifier),
            a("needsExecutionTool", "false"),
            a("canHandleVariableCommunicationStepSize", "true"),
            a("canInterpolateInputs", "true"),
            a(
                "maxOutputDerivativeOrder",
                if any_derivative { "1" } else { "0" },
            ),
            a("canRunAsynchronuously", "false"),
            a("canBeInstantiatedOnlyOncePerProcess", "false"),
            a("canNotUseMemoryManagementFunctions", "true"),
            a("canGetAndSetFMUstate", "true"),
            a("canSerializeFMUstate", "true"),
            a("providesDirectionalDerivative", "false"),
        ],
        true,
    );
    x.el("UnitDefinitions", &[], false);
    for u in d.units {
        x.el("Unit", &[a("name", u.name)], false);
        let mut base = Vec::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                base.push(a(k, e.to_string()));
            }
        }
        if u.factor != 1.0 {
            base.push(a("factor", real(u.factor)));
        }
        if !base.is_empty() {
            x.el("BaseUnit", &base, true);
        }
        for (name, factor) in u.display {
            x.el(
                "DisplayUnit",
                &[a("name", *name), a("factor", real(*factor))],
                true,
            );
        }
        x.close("Unit");
    }
    x.close("UnitDefinitions");
    if !d.enumerations.is_empty() {
        x.el("TypeDefinitions", &[], false);
        for (name, description, items) in d.enumerations {
            x.el(
                "SimpleType",
                &[a("name", *name), a("description", *description)],
                false,
            );
            x.el("Enumeration", &[], false);
            for (item, value, desc) in *items {
                x.el(
                    "Item",
                    &[
                        a("name", *item),
                        a("value", value.to_string()),
                        a("description", *desc),
                    ],
                    true,
                );
            }
            x.close("Enumeration");
            x.close("SimpleType");
        }
        x.close("TypeDefinitions");
    }
    x.el("LogCategories", &[], false);
    let mut cats = vec![
        (
            "logStatusError",
            "Errors: illegal call sequences, invalid arguments (status fmi2Error / fmi2Fatal).",
        ),
        (
            "logStatusWarning",
            "Warnings and discarded steps (status fmi2Warning / fmi2Discard).",
        ),
    ];
    cats.extend(d.log_categories.iter().copied());
    for (n, desc) in cats {
        x.el("Category", &[a("name", n), a("description", desc)], true);
    }
    x.close("LogCategories");
    let [t0, t1, h] = d.default_experiment;
    x.el(
        "DefaultExperiment",
        &[
            a("startTime", real(t0)),
            a("stopTime", real(t1)),
            a("stepSize", real(h)),
        ],
        true,
    );
    x.el("ModelVariables", &[], false);
    for (i, v) in vars.iter().enumerate() {
        x.0.write_event(Event::Comment(BytesText::new(&format!(
            " index {} ",
            i + 1
        ))))
        .expect("write to Vec");
        let mut attrs = vec![
            a("name", v.name),
            a("valueReference", v.vr.to_string()),
            a("description", v.description),
            a("causality", v.causality.name()),
            a("variability", v.variability.name()),
        ];
        match v.causality {
            Causality::Parameter => attrs.push(a("initial", Initial::Exact.name())),
            Causality::Output | Causality::CalculatedParameter => {
                attrs.push(a("initial", Initial::Calculated.name()))
            }
            Causality::Input => {}
        }
        x.el("ScalarVariable", &attrs, false);
        let mut t = Vec::new();
        let elem = match v.ty {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Enumeration(declared) => {
                t.push(a("declaredType", declared));
                "Enumeration"
            }
            VarType::Boolean => "Boolean",
        };
        let fmt = |b: f64| {
            if v.ty == VarType::Real {
                real(b)
            } else {
                (b as i64).to_string()
            }
        };
        if let Some(u) = v.unit {
            t.push(a("unit", u));
        }
        if let Some(du) = v.display_unit {
            t.push(a("displayUnit", du));
        }
        if let Some(m) = v.min {
            t.push(a("min", fmt(m)));
        }
        if let Some(m) = v.max {
            t.push(a("max", fmt(m)));
        }
        if let Some(s) = v.start {
            t.push(a(
                "start",
                if v.ty == VarType::Boolean {
                    (if s != 0.0 { "true" } else { "false" }).to_owned()
                } else {
                    fmt(s)
                },
            ));
        }
        x.el(elem, &t, true);
        x.close("ScalarVariable");
    }
    x.close("ModelVariables");
    let index_of = |vr: u32| {
        vars.iter()
            .position(|w| w.vr == vr)
            .expect("dependency in the table")
            + 1
    };
    let deps = |v: &ModelVariable| -> Vec<(&'static str, String)> {
        let list: Vec<String> = v
            .depends_on
            .iter()
            .map(|r| index_of(*r).to_string())
            .collect();
        vec![a("dependencies", list.join(" "))]
    };
    x.el("ModelStructure", &[], false);
    x.el("Outputs", &[], false);
    for (i, v) in vars.iter().enumerate() {
        if v.causality == Causality::Output {
            let mut at = vec![a("index", (i + 1).to_string())];
            at.extend(deps(v));
            x.el("Unknown", &at, true);
        }
    }
    x.close("Outputs");
    x.el("InitialUnknowns", &[], false);
    for (i, v) in vars.iter().enumerate() {
        if v.causality == Causality::Output {
            // At initialization an output is computed from the parameters and the inputs as set.
            let list: Vec<usize> = vars
                .iter()
                .enumerate()
                .filter(|(_, w)| matches!(w.causality, Causality::Input | Causality::Parameter))
                .map(|(k, _)| k + 1)
                .collect();
            let list: Vec<String> = list.iter().map(|k| k.to_string()).collect();
            x.el(
                "Unknown",
                &[
                    a("index", (i + 1).to_string()),
                    a("dependencies", list.join(" ")),
                ],
                true,
            );
        }
    }
    x.close("InitialUnknowns");
    x.close("ModelStructure");
    x.close("fmiModelDescription");
    let mut s = String::from_utf8(x.0.into_inner()).expect("UTF-8");
    s.push('\n');
    s
}
