//! The C ABI of FMI 2.0 Co-Simulation: the 34 exported functions, the C types of `fmi2FunctionTypes.h` and
//! `fmi2TypesPlatform.h`, and ALL the unsafe code of the FMU.
//!
//! Every export runs inside [`guard`] (or, for the functions without an instance, its own `catch_unwind`):
//! a Rust panic never unwinds into the host. A panic is logged, the call returns fmi2Fatal and the instance only
//! accepts fmi2FreeInstance afterwards. C pointers are checked by [`slice`], [`slice_mut`] and [`out`] and
//! handed to the safe [`Instance`] as slices and references; NULL arrays with a zero length are empty slices.
//!
//! # Safety
//! The functions are `unsafe` because they take C pointers. The caller (the FMU importer) must keep the
//! contract of the FMI 2.0 standard: a non-NULL component is one that fmi2Instantiate returned and that was not
//! freed; every non-NULL array has at least the given number of elements; strings are NUL-terminated; an
//! instance is not called from two threads at the same time.

#![allow(
    non_camel_case_types,
    non_snake_case,
    non_upper_case_globals,
    clippy::missing_safety_doc
)]

use std::borrow::Cow;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::instance::{Arg, Instance, Logger, NullArg, Status};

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
pub type fmi2Status = Status;
/// fmi2Type, taken as an int so that any value a caller passes is defined behaviour.
pub type fmi2Type = c_int;
/// fmi2StatusKind, taken as an int for the same reason.
pub type fmi2StatusKind = c_int;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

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

/// The logger callback of one instance.
struct CLogger {
    logger: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
}

// SAFETY: the environment pointer is never dereferenced here, only passed back to the logger. The standard
// lets the importer call an instance (and so its logger) from any thread, one call at a time, which is how
// the instance is used.
unsafe impl Send for CLogger {}

/// A C string without interior NULs.
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).expect("NULs replaced")
}

impl Logger for CLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        let category = c_string(category);
        // The message is the printf format: double every '%'.
        let message = c_string(&message.replace('%', "%%"));
        // SAFETY: the logger is the importer's callback from fmi2Instantiate; all strings are valid,
        // NUL-terminated and live for the call; the format has no conversions, so no variadic arguments are read.
        unsafe {
            (self.logger)(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

/// What a component pointer points to. The magic number catches pointers that fmi2Instantiate did not return
/// (as far as reading them is possible at all).
struct Component {
    magic: u64,
    instance: Instance,
}

const MAGIC: u64 = 0x504f_4c45_5641_554c; // "POLEVAUL"

/// The component behind `c`, or `None` for NULL or a pointer without the magic number.
///
/// # Safety
/// `c` is NULL or was returned by fmi2Instantiate and not freed, and no other reference to it is alive.
unsafe fn component<'a>(c: fmi2Component) -> Option<&'a mut Component> {
    if c.is_null() {
        return None;
    }
    // SAFETY: by the contract of this function `c` points to a live `Component` we own and nobody else
    // borrows it during this call.
    let comp = unsafe { &mut *(c as *mut Component) };
    (comp.magic == MAGIC).then_some(comp)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

/// THE panic boundary: runs `f` on the instance behind `c`. A NULL or foreign component gives fmi2Error (there
/// is no logger to tell); a panic in `f` is logged, makes the instance fatal and gives fmi2Fatal.
///
/// # Safety
/// As for [`component`].
pub unsafe fn guard(
    c: fmi2Component,
    func: &'static str,
    f: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    // SAFETY: forwarded contract of this function.
    let Some(comp) = (unsafe { component(c) }) else {
        return Status::Error;
    };
    match catch_unwind(AssertUnwindSafe(|| f(&mut comp.instance))) {
        Ok(status) => status,
        Err(payload) => {
            let msg = panic_message(&*payload);
            // Dropping a payload can itself panic; keep that inside too.
            let _ = catch_unwind(AssertUnwindSafe(move || drop(payload)));
            let _ = catch_unwind(AssertUnwindSafe(|| comp.instance.enter_fatal(func, &msg)));
            Status::Fatal
        }
    }
}

/// A C array as a slice: empty for `n == 0` (whatever the pointer), `NullArg` for NULL with `n > 0`.
///
/// # Safety
/// A non-NULL `p` points to `n` initialised values that stay valid and unaliased by writes for `'a`.
unsafe fn slice<'a, T>(p: *const T, n: usize, name: &'static str) -> Arg<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(NullArg(name))
    } else {
        // SAFETY: non-NULL and, by the contract, valid for `n` elements.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// A writable C array as a slice; see [`slice`].
///
/// # Safety
/// A non-NULL `p` points to `n` writable values of an initialised type (plain numbers or pointers) that nothing
/// else accesses for `'a`.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, name: &'static str) -> Arg<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(NullArg(name))
    } else {
        // SAFETY: non-NULL and, by the contract, valid and exclusive for `n` elements.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// An output argument as a reference, `NullArg` for NULL.
///
/// # Safety
/// A non-NULL `p` points to a writable, initialised `T` that nothing else accesses for `'a`.
unsafe fn out<'a, T>(p: *mut T, name: &'static str) -> Arg<&'a mut T> {
    // SAFETY: by the contract `p` is NULL or valid and exclusive.
    unsafe { p.as_mut() }.ok_or(NullArg(name))
}

/// A C string, `None` for NULL; invalid UTF-8 is replaced.
///
/// # Safety
/// A non-NULL `p` is NUL-terminated and valid for `'a`.
unsafe fn string<'a>(p: *const c_char) -> Option<Cow<'a, str>> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by the contract.
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy())
    }
}

// ================================================================= functions without an instance

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `functions` is NULL or points to the importer's callback struct (standard contract).
        let functions = unsafe { functions.as_ref() }?;
        // SAFETY: the strings are NULL or NUL-terminated (standard contract).
        let (name, guid, resources) = unsafe {
            (
                string(instanceName),
                string(fmuGUID),
                string(fmuResourceLocation),
            )
        };
        let logger = functions.logger.map(|logger| {
            Box::new(CLogger {
                logger,
                environment: functions.componentEnvironment,
                instance_name: c_string(name.as_deref().unwrap_or("")),
            }) as Box<dyn Logger>
        });
        let instance = Instance::instantiate(
            name.as_deref(),
            fmuType,
            guid.as_deref(),
            resources.as_deref(),
            loggingOn != fmi2False,
            logger,
        )?;
        let comp = Box::new(Component {
            magic: MAGIC,
            instance,
        });
        Some(Box::into_raw(comp) as fmi2Component)
    }));
    result.ok().flatten().unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: `c` is NULL or a live component (standard contract); after this call it is dangling and the
    // importer must not use it.
    if let Some(comp) = unsafe { component(c) } {
        comp.magic = 0;
        // SAFETY: the component was created by `Box::into_raw` in fmi2Instantiate and is freed only here.
        let boxed = unsafe { Box::from_raw(c as *mut Component) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
    }
}

// ================================================================= common functions

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: standard contract for `c`, and `categories` has `nCategories` NUL-terminated strings.
    unsafe {
        guard(c, "fmi2SetDebugLogging", |i| {
            let cats = slice(categories, nCategories, "categories[]").map(|cs| {
                cs.iter()
                    .map(|&p| string(p).map(Cow::into_owned))
                    .collect::<Vec<_>>()
            });
            i.set_debug_logging(loggingOn != fmi2False, cats.as_deref().map_err(|e| *e))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe {
        guard(c, "fmi2SetupExperiment", |i| {
            i.setup_experiment(
                toleranceDefined != fmi2False,
                tolerance,
                startTime,
                stopTimeDefined != fmi2False,
                stopTime,
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe {
        guard(c, "fmi2EnterInitializationMode", |i| {
            i.enter_initialization_mode()
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe {
        guard(c, "fmi2ExitInitializationMode", |i| {
            i.exit_initialization_mode()
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe { guard(c, "fmi2Terminate", |i| i.terminate()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe { guard(c, "fmi2Reset", |i| i.reset()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2GetReal", |i| {
            i.get_real(slice(vr, nvr, "vr[]"), slice_mut(value, nvr, "value[]"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2GetInteger", |i| {
            i.get_integer(slice(vr, nvr, "vr[]"), slice_mut(value, nvr, "value[]"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2GetBoolean", |i| {
            i.get_boolean(slice(vr, nvr, "vr[]"), slice_mut(value, nvr, "value[]"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2GetString", |i| {
            i.get_string(slice(vr, nvr, "vr[]"), slice_mut(value, nvr, "value[]"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2SetReal", |i| {
            i.set_real(slice(vr, nvr, "vr[]"), slice(value, nvr, "value[]"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2SetInteger", |i| {
            i.set_integer(slice(vr, nvr, "vr[]"), slice(value, nvr, "value[]"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2SetBoolean", |i| {
            i.set_boolean(slice(vr, nvr, "vr[]"), slice(value, nvr, "value[]"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements (the strings are not read:
    // the FMU has no String variables).
    unsafe {
        guard(c, "fmi2SetString", |i| {
            i.set_string(slice(vr, nvr, "vr[]"), slice(value, nvr, "value[]"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `FMUstate` is NULL or points to a writable handle.
    unsafe {
        guard(c, "fmi2GetFMUstate", |i| {
            i.get_fmu_state(out(FMUstate, "FMUstate"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: standard contract for `c`; the handle is only looked up, never dereferenced.
    unsafe { guard(c, "fmi2SetFMUstate", |i| i.set_fmu_state(FMUstate)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `FMUstate` is NULL or points to a writable handle.
    unsafe {
        guard(c, "fmi2FreeFMUstate", |i| {
            i.free_fmu_state(out(FMUstate, "FMUstate"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `size` is NULL or writable; the handle is only looked up.
    unsafe {
        guard(c, "fmi2SerializedFMUstateSize", |i| {
            i.serialized_fmu_state_size(FMUstate, out(size, "size"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `serializedState` has `size` writable bytes.
    unsafe {
        guard(c, "fmi2SerializeFMUstate", |i| {
            let buffer = slice_mut(serializedState as *mut u8, size, "serializedState[]");
            i.serialize_fmu_state(FMUstate, buffer)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `serializedState` has `size` bytes, `FMUstate` is NULL or
    // writable.
    unsafe {
        guard(c, "fmi2DeSerializeFMUstate", |i| {
            let bytes = slice(serializedState as *const u8, size, "serializedState[]");
            i.deserialize_fmu_state(bytes, out(FMUstate, "FMUstate"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract for `c`; the arrays are not read.
    unsafe {
        guard(c, "fmi2GetDirectionalDerivative", |i| {
            i.get_directional_derivative()
        })
    }
}

// ================================================================= Co-Simulation functions

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr`, `order` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2SetRealInputDerivatives", |i| {
            i.set_real_input_derivatives(
                slice(vr, nvr, "vr[]"),
                slice(order, nvr, "order[]"),
                slice(value, nvr, "value[]"),
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr`, `order` and `value` have `nvr` elements.
    unsafe {
        guard(c, "fmi2GetRealOutputDerivatives", |i| {
            i.get_real_output_derivatives(
                slice(vr, nvr, "vr[]"),
                slice(order, nvr, "order[]"),
                slice_mut(value, nvr, "value[]"),
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe {
        guard(c, "fmi2DoStep", |i| {
            i.do_step(
                currentCommunicationPoint,
                communicationStepSize,
                noSetFMUStatePriorToCurrentPoint != fmi2False,
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe { guard(c, "fmi2CancelStep", |i| i.cancel_step()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
    unsafe { guard(c, "fmi2GetStatus", |i| i.get_status(s, out(value, "value"))) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
    unsafe {
        guard(c, "fmi2GetRealStatus", |i| {
            i.get_real_status(s, out(value, "value"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
    unsafe {
        guard(c, "fmi2GetIntegerStatus", |i| {
            i.get_integer_status(s, out(value, "value"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
    unsafe {
        guard(c, "fmi2GetBooleanStatus", |i| {
            i.get_boolean_status(s, out(value, "value"))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
    unsafe {
        guard(c, "fmi2GetStringStatus", |i| {
            i.get_string_status(s, out(value, "value"))
        })
    }
}
