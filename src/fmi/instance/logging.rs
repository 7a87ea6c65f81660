//! Logging of an instance: the logger callback, the category filter of fmi2SetDebugLogging (errors and
//! warnings are reported even without debug logging, until switched off by name), and the vault's log kinds
//! mapped to the FMU's categories.

use super::state_machine::{masks, Fail};
use super::{Arg, Instance, Logger, Status};
use crate::fmi::variables::{LogCategory, LOG_CATEGORIES};
use crate::vault::LogKind;

/// The logger and the category filter (not part of the FMU state).
pub(super) struct Log {
    pub(super) logger: Option<Box<dyn Logger>>,
    pub(super) enabled: [bool; LOG_CATEGORIES.len()],
}

impl Log {
    pub(super) fn new(logger: Option<Box<dyn Logger>>, logging_on: bool) -> Self {
        let mut enabled = [logging_on; LOG_CATEGORIES.len()];
        // Errors and warnings are reported even without debug logging, until fmi2SetDebugLogging says otherwise.
        enabled[LogCategory::StatusError as usize] = true;
        enabled[LogCategory::StatusWarning as usize] = true;
        Self { logger, enabled }
    }

    /// Whether a message of `category` reaches the logger (to skip formatting it otherwise).
    pub(super) fn is_enabled(&self, category: LogCategory) -> bool {
        self.logger.is_some() && self.enabled[category as usize]
    }

    pub(super) fn emit(&self, status: Status, category: LogCategory, msg: &str) {
        if let Some(l) = &self.logger {
            if self.enabled[category as usize] {
                l.log(status, category.name(), msg);
            }
        }
    }

    pub(super) fn status(&self, status: Status, msg: &str) {
        let cat = match status {
            Status::Error | Status::Fatal => LogCategory::StatusError,
            Status::Warning | Status::Discard | Status::Pending => LogCategory::StatusWarning,
            Status::Ok => LogCategory::Events,
        };
        self.emit(status, cat, msg);
    }
}
pub(super) fn kind_category(kind: LogKind) -> LogCategory {
    match kind {
        LogKind::Events => LogCategory::Events,
        LogKind::Solver => LogCategory::Solver,
    }
}
impl Instance {
    /// Logs an error for a call whose arguments could not even be read (used by the C boundary).
    pub fn log_error(&self, msg: &str) {
        self.log.status(Status::Error, msg);
    }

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
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{new, Recorder};
    use super::*;

    #[test]
    fn unknown_categories_are_refused_and_errors_stay_on() {
        let rec = Recorder::default();
        let mut i = new(&rec);
        let cats = [Some("logSolver".to_string())];
        assert_eq!(i.set_debug_logging(true, Ok(&cats)), Status::Ok);
        let bad = [Some("logEverything".to_string())];
        assert_eq!(i.set_debug_logging(true, Ok(&bad)), Status::Error);
        let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
        assert!(
            msg.contains("unknown log category \"logEverything\""),
            "{msg}"
        );
        assert!(msg.contains("logStatusError"), "{msg}");
        assert_eq!(kind_category(LogKind::Events), LogCategory::Events);
    }
}
