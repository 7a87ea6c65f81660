//! The C ABI of FMI 2.0 Co-Simulation: the 34 exported functions, the C types of `fmi2FunctionTypes.h` and
//! `fmi2TypesPlatform.h`, and ALL the unsafe code of the FMU.
//!
//! What this layer guarantees beyond the standard:
//!
//! - **No panic crosses the ABI.** Every export with an instance runs inside [`guard`]; fmi2Instantiate and
//!   fmi2FreeInstance catch panics themselves. A panic is logged, the call returns fmi2Fatal and the instance only
//!   accepts fmi2FreeInstance afterwards.
//! - **No Rust type with a validity invariant is read from or written to host memory.** `fmi2Status`,
//!   `fmi2Boolean`, `fmi2Type` and `fmi2StatusKind` are C ints at the ABI ([`fmi2Status`] is a transparent
//!   wrapper of `c_int`: every bit pattern is a value). Outputs are computed into buffers of this layer and
//!   copied to the host with `ptr::write`: no `&mut T` / `&mut [T]` is ever formed over host memory, which FMI
//!   allows to be uninitialised. Inputs are read as `&[T]` only where T is a plain number or pointer (any
//!   initialised bit pattern is valid) and only for lengths that fit an allocation.
//! - **The component is recognised before it is trusted**: its alignment and magic number are checked through
//!   a raw pointer (`ptr::read`) before any reference to it exists.
//! - **A per-instance lock**: a call that arrives while the instance is inside another call (a second thread,
//!   or a callback re-entering the FMU) gets fmi2Error and a logged message; it never blocks and never touches
//!   the instance, whose owner continues unaffected.
//! - **Fallible allocation for every size the host controls** (instance name, GUID, resource location, log
//!   categories, the copy of a serialization buffer): exhaustion is fmi2Error (NULL from fmi2Instantiate) with
//!   a message, never an abort. Value arrays are not copied at all: outputs go through a fixed-size buffer in
//!   chunks of [`CHUNK`] values.
//! - **FMU-state handles come from a table with generation counters** ([`StateTable`]): a handle encodes the
//!   instance, the slot and the slot's generation, so a handle used after fmi2FreeFMUstate, a handle of another
//!   instance or a garbage pointer is refused with a message naming it. A handle is never dereferenced.
//!
//! Errors found here (a NULL or misaligned argument, a handle that is no FMU state of the instance, no memory
//! for a copy) are handed to the [`Slave`](crate::Slave) as an [`ArgError`](crate::ArgError) carrying the whole message, after its state
//! machine has allowed the call: it reports them like its own, so its state moves to `error` and its log filter
//! applies exactly as for any bad argument.
//!
//! # Safety
//! The functions are `unsafe` because they take C pointers. What remains the caller's (the FMU importer's)
//! duty, as in the FMI 2.0 standard: a non-NULL component is one that fmi2Instantiate returned and that was not
//! freed; every non-NULL array has at least the given number of elements and input arrays are initialised;
//! strings are NUL-terminated; `*FMUstate` is initialised (NULL or a handle) where the standard reads it.

#![allow(
    non_camel_case_types,
    non_snake_case,
    non_upper_case_globals,
    clippy::missing_safety_doc
)]

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::fmt;

use crate::status::Status;

mod component;
mod handles;
mod imp_common;
mod imp_cosim;
mod logger;
mod memory;
#[macro_use]
mod exports;

pub use component::{guard, live_fmu_states};
pub use handles::StateTable;

/// The generic functions that [`fmi2_exports!`](crate::fmi2_exports) forwards to.
pub mod imp {
    pub use super::imp_common::*;
    pub use super::imp_cosim::*;
}
pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
/// fmi2Type, taken as an int so that any value a caller passes is defined behaviour.
pub type fmi2Type = c_int;
/// fmi2StatusKind, taken as an int for the same reason.
pub type fmi2StatusKind = c_int;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// fmi2Status as the C int it is: every bit pattern is a value, so reading or writing one in host memory is
/// always defined. The associated constants carry the names of [`Status`] (`fmi2Status::Ok`, ...).
#[repr(transparent)]
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct fmi2Status(pub c_int);

impl fmi2Status {
    pub const Ok: fmi2Status = fmi2Status(0);
    pub const Warning: fmi2Status = fmi2Status(1);
    pub const Discard: fmi2Status = fmi2Status(2);
    pub const Error: fmi2Status = fmi2Status(3);
    pub const Fatal: fmi2Status = fmi2Status(4);
    pub const Pending: fmi2Status = fmi2Status(5);

    /// The status as the Rust enum, `None` for an int that is no fmi2Status.
    pub fn status(self) -> Option<Status> {
        Some(match self.0 {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            _ => return None,
        })
    }
}

pub const fmi2OK: fmi2Status = fmi2Status::Ok;
pub const fmi2Warning: fmi2Status = fmi2Status::Warning;
pub const fmi2Discard: fmi2Status = fmi2Status::Discard;
pub const fmi2Error: fmi2Status = fmi2Status::Error;
pub const fmi2Fatal: fmi2Status = fmi2Status::Fatal;
pub const fmi2Pending: fmi2Status = fmi2Status::Pending;

impl From<Status> for fmi2Status {
    fn from(s: Status) -> Self {
        fmi2Status(s as c_int)
    }
}

impl PartialEq<Status> for fmi2Status {
    fn eq(&self, other: &Status) -> bool {
        self.0 == *other as c_int
    }
}

impl PartialEq<fmi2Status> for Status {
    fn eq(&self, other: &fmi2Status) -> bool {
        *self as c_int == other.0
    }
}

impl fmt::Debug for fmi2Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.status() {
            Some(s) => write!(f, "{s:?}"),
            None => write!(f, "fmi2Status({})", self.0),
        }
    }
}

/// The variadic logger of the standard. This FMU always passes a complete message as the format, with every
/// '%' doubled, and no variadic arguments.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

pub(crate) type LoggerFn = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

// ================================================================= limits

/// Values per chunk when outputs are computed here and copied to the host (a stack buffer, no allocation).
pub const CHUNK: usize = 256;
/// A string the host passes that is only echoed in messages (GUID, log category) is cut to this many bytes.
pub const MAX_ECHOED_STRING: usize = 256;
/// A resource location longer than this cannot name a directory (PATH_MAX is 4096 on Linux); it is cut.
pub const MAX_RESOURCE_LOCATION: usize = 64 * 1024;
/// A serialization buffer larger than this is refused as the wrong size without allocating a copy of it:
/// serialized states are a few hundred kilobytes at most.
pub const MAX_SERIALIZED_STATE: usize = 64 * 1024 * 1024;
