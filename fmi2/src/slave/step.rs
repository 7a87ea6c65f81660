//! Stepping: fmi2DoStep (the communication point checked against the FMU's time, the step's end against the
//! stop time; a failed step is discarded with the model as before it, or an error), fmi2CancelStep and the
//! status queries.

use super::Slave;
use crate::model::{CoSimModel, StepError, StepLog};
use crate::status::{
    masks, Arg, Fail, MachineState, Res, Status, DO_STEP_STATUS, LAST_SUCCESSFUL_TIME,
    PENDING_STATUS, TERMINATED,
};

/// The slave's log as the model's step sees it: messages prefixed with fmi2DoStep, filtered by category.
struct Log<'a>(super::Sink<'a>);

impl StepLog for Log<'_> {
    fn enabled(&self, category: usize) -> bool {
        self.0.is_enabled(category)
    }
    fn log(&mut self, category: usize, message: &str) {
        if self.0.is_enabled(category) {
            self.0
                .emit(Status::Ok, category, &format!("fmi2DoStep: {message}"));
        }
    }
}

fn status_kind(func: &str, kind: i32, wanted: i32) -> Res {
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

impl<M: CoSimModel> Slave<M> {
    /// fmi2DoStep.
    pub fn do_step(&mut self, current: f64, step: f64, _no_set_fmu_state_prior: bool) -> Status {
        self.call("fmi2DoStep", masks::DO_STEP, |s| {
            if !(step.is_finite() && step > 0.0) {
                return Err(Fail::error(format!("communicationStepSize {step} is not finite and > 0")));
            }
            let time = s.s.time;
            // The master's time may differ from ours in the last bits (t + h computed differently).
            let tol = 1e-6 * step + 8.0 * f64::EPSILON * time.abs();
            if !current.is_finite() || (current - time).abs() > tol {
                return Err(Fail::error(format!(
                    "currentCommunicationPoint {current} s is not the FMU's time {time} s (tolerance {tol:e} s)"
                )));
            }
            let t_end = current + step;
            if let Some(stop) = s.s.stop_time {
                if t_end > stop + tol {
                    return Err(Fail::error(format!(
                        "the step would end at {t_end} s, after the stop time {stop} s"
                    )));
                }
            }
            let cx = s.cx();
            let sink = super::Sink {
                logger: s.logger.as_deref(),
                enabled: &s.enabled,
                names: Self::categories(),
            };
            let r = s.s.model.do_step(&cx, t_end, &mut Log(sink));
            match r {
                Ok(()) => {
                    s.s.time = t_end;
                    s.s.last_successful_time = t_end;
                    Ok(Status::Ok)
                }
                Err(StepError::Discard(m)) => {
                    s.s.machine = MachineState::StepFailed;
                    Err(Fail::discard(format!(
                        "step from {time} s to {t_end} s discarded: {m}; the FMU is still at {time} s \
                         (fmi2LastSuccessfulTime); restore a state with fmi2SetFMUstate to retry"
                    )))
                }
                Err(StepError::Refused(m)) => Err(Fail::error(m)),
                Err(StepError::Error(m)) => {
                    Err(Fail::error(format!("step from {time} s to {t_end} s failed: {m}")))
                }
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

    /// fmi2GetStatus: fmi2DoStepStatus only exists after fmi2Pending, which fmi2DoStep never returns.
    pub fn get_status(&mut self, kind: i32, value: Arg<&mut Status>) -> Status {
        self.call("fmi2GetStatus", masks::GET_STATUS, |_| {
            let _ = value?;
            status_kind("fmi2GetStatus", kind, DO_STEP_STATUS)?;
            Err(Fail::discard(
                "fmi2DoStepStatus: no asynchronous step (fmi2DoStep never returns fmi2Pending)",
            ))
        })
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn get_real_status(&mut self, kind: i32, value: Arg<&mut f64>) -> Status {
        self.call("fmi2GetRealStatus", masks::GET_STATUS, |s| {
            let value = value?;
            status_kind("fmi2GetRealStatus", kind, LAST_SUCCESSFUL_TIME)?;
            *value = s.s.last_successful_time;
            Ok(Status::Ok)
        })
    }

    /// fmi2GetIntegerStatus: FMI 2.0 defines no integer status.
    pub fn get_integer_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status {
        self.call("fmi2GetIntegerStatus", masks::GET_STATUS, |_| {
            let _ = value?;
            status_kind("fmi2GetIntegerStatus", kind, -1)
        })
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): the model's answer (a discarded step is not terminal: the master
    /// retries from an FMU state).
    pub fn get_boolean_status(&mut self, kind: i32, value: Arg<&mut i32>) -> Status {
        self.call("fmi2GetBooleanStatus", masks::GET_STATUS, |s| {
            let value = value?;
            status_kind("fmi2GetBooleanStatus", kind, TERMINATED)?;
            *value = i32::from(s.s.model.terminated());
            Ok(Status::Ok)
        })
    }

    /// fmi2GetStringStatus: fmi2PendingStatus only exists after fmi2Pending, which fmi2DoStep never returns.
    pub fn get_string_status<T>(&mut self, kind: i32, value: Arg<&mut T>) -> Status {
        self.call("fmi2GetStringStatus", masks::GET_STATUS, |_| {
            let _ = value?;
            status_kind("fmi2GetStringStatus", kind, PENDING_STATUS)?;
            Err(Fail::discard(
                "fmi2PendingStatus: no asynchronous step (fmi2DoStep never returns fmi2Pending)",
            ))
        })
    }
}
