//! The importer's logger callback: one per instance, shared by the instance (through [`Logger`]) and this
//! layer (which logs calls it refuses without touching the instance, e.g. a busy instance).

use std::ffi::CString;
use std::sync::Arc;

use super::{fmi2ComponentEnvironment, LoggerFn};
use crate::status::{Logger, Status};

/// The logger callback of one instance.
pub(crate) struct CLogger {
    pub(crate) logger: LoggerFn,
    pub(crate) environment: fmi2ComponentEnvironment,
    pub(crate) instance_name: CString,
}

// SAFETY: the environment pointer is never dereferenced here, only passed back to the logger. The standard
// lets the importer call an instance (and so its logger) from any thread.
unsafe impl Send for CLogger {}
// SAFETY: as for Send: nothing in it is mutable.
unsafe impl Sync for CLogger {}

/// A C string without interior NULs.
pub(crate) fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).expect("NULs replaced")
}

impl CLogger {
    pub(crate) fn emit(&self, status: Status, category: &str, message: &str) {
        let category = c_string(category);
        // The message is the printf format: double every '%'.
        let message = c_string(&message.replace('%', "%%"));
        // SAFETY: the logger is the importer's callback from fmi2Instantiate; all strings are valid,
        // NUL-terminated and live for the call; the format has no conversions, so no variadic arguments are read.
        unsafe {
            (self.logger)(
                self.environment,
                self.instance_name.as_ptr(),
                status.into(),
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

/// The logger handed to the instance.
pub(crate) struct SharedLogger(pub(crate) Arc<CLogger>);

impl Logger for SharedLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        self.0.emit(status, category, message);
    }
}
