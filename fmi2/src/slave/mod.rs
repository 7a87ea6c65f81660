//! THE Co-Simulation slave of a [`CoSimModel`]: one instance of any FMU built on this crate. Every public
//! method is one FMI function: it checks the state machine first (a mask of allowed states per function), then
//! its arguments, and either succeeds or changes nothing; a failure is logged naming the function and the
//! variable or argument, and an error moves the instance to `error`, as the standard says. After a caught
//! panic the instance is `fatal` and refuses everything but fmi2FreeInstance.
//!
//! The jobs live in their own files: `access` (fmi2Get/Set, derivatives), `step` (fmi2DoStep and the
//! status queries) and `fmu_state` (FMU states and their framing); this file holds the instance, the life
//! cycle and logging.

mod access;
mod fmu_state;
mod step;

pub use access::check_bounds;
pub use fmu_state::{Snapshot, StateSlot};

use crate::model::{CoSimModel, Context, LOG_ERROR, LOG_WARNING};
use crate::status::{
    masks, Arg, Fail, Logger, MachineState, Res, Status, CO_SIMULATION, MODEL_EXCHANGE,
};
use crate::uri::file_uri_to_path;

/// The arguments of fmi2Instantiate as the C boundary read them (`None` for NULL strings).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Instantiate<'a> {
    /// instanceName.
    pub name: Option<&'a str>,
    /// fmuType (fmi2ModelExchange 0, fmi2CoSimulation 1; any other int is refused).
    pub fmu_type: i32,
    /// fmuGUID.
    pub guid: Option<&'a str>,
    /// fmuResourceLocation (a `file:` URI).
    pub resource_location: Option<&'a str>,
    /// loggingOn.
    pub logging_on: bool,
}

impl<'a> Instantiate<'a> {
    /// A Co-Simulation instance named `name` of the FMU with `guid`, without resources or debug logging.
    pub fn co_simulation(name: &'a str, guid: &'a str) -> Self {
        Instantiate {
            name: Some(name),
            fmu_type: CO_SIMULATION,
            guid: Some(guid),
            resource_location: None,
            logging_on: false,
        }
    }
}

/// Where messages go: the logger, filtered by category.
pub(crate) struct Sink<'a> {
    pub(crate) logger: Option<&'a dyn Logger>,
    pub(crate) enabled: &'a [bool],
    pub(crate) names: &'static [(&'static str, &'static str)],
}

impl Sink<'_> {
    /// Whether a message of `category` reaches the logger.
    pub(crate) fn is_enabled(&self, category: usize) -> bool {
        self.logger.is_some() && self.enabled.get(category).copied().unwrap_or(false)
    }

    pub(crate) fn emit(&self, status: Status, category: usize, msg: &str) {
        if let (Some(l), true) = (self.logger, self.is_enabled(category)) {
            l.log(status, self.names[category].0, msg);
        }
    }
}

/// One FMU instance of model `M`.
pub struct Slave<M: CoSimModel> {
    logger: Option<Box<dyn Logger>>,
    /// Per category of the description: whether it reaches the logger.
    enabled: Vec<bool>,
    /// The model as instantiated (fmi2Reset, and the resources of deserialized states).
    fresh: M,
    s: Snapshot<M>,
}

impl<M: CoSimModel> Slave<M> {
    fn categories() -> &'static [(&'static str, &'static str)] {
        M::description().log_categories
    }

    fn sink(&self) -> Sink<'_> {
        Sink {
            logger: self.logger.as_deref(),
            enabled: &self.enabled,
            names: Self::categories(),
        }
    }

    pub(crate) fn emit(&self, status: Status, category: usize, msg: &str) {
        self.sink().emit(status, category, msg);
    }

    /// Logs `msg` in the category of its status (errors, or warnings and discards).
    pub fn log_status(&self, status: Status, msg: &str) {
        let cat = match status {
            Status::Error | Status::Fatal => LOG_ERROR,
            _ => LOG_WARNING,
        };
        self.emit(status, cat, msg);
    }

    /// Where the instance is, for the model.
    pub(crate) fn cx(&self) -> Context {
        Context {
            machine: self.s.machine,
            start_time: self.s.start_time,
            stop_time: self.s.stop_time,
            time: self.s.time,
        }
    }

    /// The state machine: runs `f` if `func` is allowed now; logs a failure and moves to `error` for errors.
    pub fn call(
        &mut self,
        func: &'static str,
        allowed: u32,
        f: impl FnOnce(&mut Self) -> Res,
    ) -> Status {
        let st = self.s.machine;
        if st == MachineState::Fatal {
            self.log_status(
                Status::Fatal,
                &format!(
                    "{func}: Illegal call sequence: the instance is fatal after an internal error; \
                     only fmi2FreeInstance is allowed"
                ),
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
            Err(Fail { status, msg }) => {
                self.log_status(status, &format!("{func}: {msg}"));
                if status >= Status::Error && self.s.machine != MachineState::Fatal {
                    self.s.machine = MachineState::Error;
                }
                status
            }
        }
    }

    /// The state of the state machine.
    pub fn machine_state(&self) -> MachineState {
        self.s.machine
    }

    /// The model (for tests and tools).
    pub fn model(&self) -> &M {
        &self.s.model
    }

    /// fmi2Instantiate. Errors are logged and give `None` (the C side returns NULL).
    pub fn instantiate(args: Instantiate<'_>, logger: Option<Box<dyn Logger>>) -> Option<Self> {
        let Instantiate {
            name,
            fmu_type,
            guid,
            resource_location,
            logging_on,
        } = args;
        let mut enabled = vec![logging_on; Self::categories().len()];
        enabled[LOG_ERROR] = true;
        enabled[LOG_WARNING] = true;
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
        let resources = match resource_location {
            None => Err("fmuResourceLocation is NULL".to_owned()),
            Some(uri) => file_uri_to_path(uri)
                .ok_or_else(|| format!("fmuResourceLocation {uri:?} is not a file URI")),
        };
        let (model, warnings) = match M::instantiate(resources) {
            Ok(m) => m,
            Err(e) => {
                fail(access::model_message::<M>(e, None));
                return None;
            }
        };
        let slave = Slave {
            logger,
            enabled,
            fresh: model.clone(),
            s: Snapshot::fresh(model),
        };
        for w in warnings {
            slave.log_status(Status::Warning, &format!("fmi2Instantiate: {w}"));
        }
        Some(slave)
    }

    /// After a panic caught at the C boundary: log it and refuse everything but fmi2FreeInstance.
    pub fn enter_fatal(&mut self, func: &str, panic_message: &str) {
        self.s.machine = MachineState::Fatal;
        self.log_status(
            Status::Fatal,
            &format!("{func}: internal error (panic: {panic_message}); the instance is unusable, free it"),
        );
    }

    /// fmi2SetDebugLogging (`None` entries are NULL category pointers). Errors stay on unless
    /// logStatusError itself is switched off by name: a caller that asks for one category still hears why a
    /// call failed.
    pub fn set_debug_logging(&mut self, on: bool, categories: Arg<&[Option<String>]>) -> Status {
        self.call("fmi2SetDebugLogging", masks::SET_DEBUG_LOGGING, |s| {
            let cats = categories?;
            let names: Vec<&str> = Self::categories().iter().map(|(n, _)| *n).collect();
            let mut parsed = Vec::with_capacity(cats.len());
            for c in cats {
                let Some(name) = c else {
                    return Err(Fail::error("a category is NULL"));
                };
                let Some(k) = names.iter().position(|n| n == name) else {
                    return Err(Fail::error(format!(
                        "unknown log category {name:?} (this FMU has {})",
                        names.join(", ")
                    )));
                };
                parsed.push(k);
            }
            let errors = s.enabled[LOG_ERROR];
            if parsed.is_empty() {
                s.enabled.iter_mut().for_each(|e| *e = on);
                s.enabled[LOG_ERROR] = errors || on;
            } else if on {
                s.enabled.iter_mut().for_each(|e| *e = false);
                s.enabled[LOG_ERROR] = errors;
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

    /// fmi2SetupExperiment (the solver's own tolerance is the model's; the master's is not imposed on it).
    pub fn setup_experiment(
        &mut self,
        td: bool,
        tol: f64,
        start: f64,
        sd: bool,
        stop: f64,
    ) -> Status {
        self.call("fmi2SetupExperiment", masks::SETUP_EXPERIMENT, |s| {
            if !start.is_finite() {
                return Err(Fail::error(format!("startTime {start} is not finite")));
            }
            if sd && !(stop.is_finite() && stop >= start) {
                return Err(Fail::error(format!(
                    "stopTime {stop} is not a finite time >= startTime {start}"
                )));
            }
            if td && !(tol.is_finite() && tol > 0.0) {
                return Err(Fail::error(format!(
                    "tolerance {tol} is not finite and > 0"
                )));
            }
            let stop = sd.then_some(stop);
            s.s.model
                .setup_experiment(start, stop)
                .map_err(|e| Fail::error(access::model_message::<M>(e, None)))?;
            s.s.start_time = start;
            s.s.time = start;
            s.s.last_successful_time = start;
            s.s.stop_time = stop;
            Ok(Status::Ok)
        })
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Status {
        self.call(
            "fmi2EnterInitializationMode",
            masks::ENTER_INITIALIZATION_MODE,
            |s| {
                s.s.machine = MachineState::InitializationMode;
                Ok(Status::Ok)
            },
        )
    }

    /// fmi2ExitInitializationMode: the model checks its parameters and starts; its warnings are logged and
    /// answered with fmi2Warning.
    pub fn exit_initialization_mode(&mut self) -> Status {
        self.call(
            "fmi2ExitInitializationMode",
            masks::EXIT_INITIALIZATION_MODE,
            |s| {
                s.s.time = s.s.start_time;
                let cx = s.cx();
                let warnings =
                    s.s.model
                        .initialize(&cx)
                        .map_err(|e| Fail::error(access::model_message::<M>(e, None)))?;
                s.s.last_successful_time = s.s.start_time;
                s.s.machine = MachineState::StepComplete;
                if warnings.is_empty() {
                    return Ok(Status::Ok);
                }
                for w in &warnings {
                    s.log_status(Status::Warning, &format!("fmi2ExitInitializationMode: {w}"));
                }
                Ok(Status::Warning)
            },
        )
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Status {
        self.call("fmi2Terminate", masks::TERMINATE, |s| {
            s.s.machine = MachineState::Terminated;
            Ok(Status::Ok)
        })
    }

    /// fmi2Reset: back to the freshly instantiated state (logging settings and FMU states are kept).
    pub fn reset(&mut self) -> Status {
        self.call("fmi2Reset", masks::RESET, |s| {
            s.s = Snapshot::fresh(s.fresh.clone());
            Ok(Status::Ok)
        })
    }
}
