//! The state machine of FMI 2.0 Co-Simulation: the allowed states of every function (a mask per function,
//! from the standard's table of calling sequences, section 4.2.4), the one entry point [`Instance::call`] that
//! checks it, logs a failure and moves to `error`, and the life-cycle transitions (fmi2SetupExperiment,
//! fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2Terminate, fmi2Reset). A start time whose
//! clock cannot resolve the solver time step is refused here (issue 9: such calls never returned).

use super::access::{check_clock, describe};
use super::{Instance, NullArg, Status};
use crate::fmi::state::MachineState;

/// The mask of allowed states of a function.
pub(super) const fn mask(states: &[MachineState]) -> u32 {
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
pub(super) struct Fail {
    pub(super) status: Status,
    pub(super) msg: String,
}

impl Fail {
    pub(super) fn error(msg: impl Into<String>) -> Self {
        Self {
            status: Status::Error,
            msg: msg.into(),
        }
    }
    pub(super) fn discard(msg: impl Into<String>) -> Self {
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

pub(super) type Res = Result<Status, Fail>;
impl Instance {
    /// The state of the state machine.
    pub fn machine_state(&self) -> MachineState {
        self.model.machine
    }

    /// Runs `f` if the state machine allows `func` now; logs and returns the failure otherwise.
    pub(super) fn call(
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
                s.check_profile().map_err(Fail::error)?;
                // The time step may have changed since fmi2SetupExperiment.
                s.model
                    .params
                    .validate()
                    .map_err(|e| Fail::error(describe(&e)))?;
                check_clock("startTime", s.model.start_time, &s.model.params)
                    .map_err(Fail::error)?;
                let vault = match s.preview.take() {
                    Some(v) => v,
                    None => s
                        .model
                        .initial_vault(s.reference.get(s.model.params.vaulter_reference))
                        .map_err(|e| Fail::error(describe(&e)))?,
                };
                s.model.vault = Some(vault);
                s.model.time = s.model.start_time;
                s.model.last_successful_time = s.model.start_time;
                s.model.terminate_requested = false;
                s.model.machine = MachineState::StepComplete;
                // A keyframe set made for a scenario of parameters: say where this instance departs from it
                // (an external driver does not use the keyframes).
                let set = s.model.params.vaulter_reference;
                if s.model.params.vaulter_motion_source == crate::vault::MotionSource::External {
                    return Ok(Status::Ok);
                }
                let differ = s.model.params.scenario_differences(s.reference.get(set));
                if differ.is_empty() {
                    return Ok(Status::Ok);
                }
                s.log.status(
                    Status::Warning,
                    &format!(
                        "fmi2ExitInitializationMode: vaulter.reference = {} was made for its scenario of \
                         parameters (resources/{}); this instance differs: {}. Its timing is measured for the \
                         scenario only",
                        set.item_name(),
                        set.file_name(),
                        differ.join(", ")
                    ),
                );
                Ok(Status::Warning)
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
            s.model = Instance::fresh_model(&s.profile);
            s.preview = None;
            s.calc = None;
            Ok(Status::Ok)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{new, Recorder};
    use super::*;

    #[test]
    fn an_illegal_call_moves_to_error_and_names_the_allowed_states() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        assert_eq!(i.exit_initialization_mode(), Status::Error);
        assert_eq!(i.machine_state(), MachineState::Error);
        let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
        assert!(
            msg.contains("not allowed in state instantiated (allowed in: initializationMode)"),
            "{msg}"
        );
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.machine_state(), MachineState::Instantiated);
    }

    #[test]
    fn a_start_time_the_clock_cannot_step_is_refused() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        assert_eq!(
            i.setup_experiment(false, 0.0, 1e13, false, 0.0),
            Status::Error
        );
        let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
        assert!(
            msg.starts_with("fmi2SetupExperiment: startTime = 1e13 s refused"),
            "{msg}"
        );
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.setup_experiment(false, 0.0, 1e3, false, 0.0), Status::Ok);
    }
}
