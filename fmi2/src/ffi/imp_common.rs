//! The FMI 2.0 functions common to Model Exchange and Co-Simulation, generic over the model: instantiation
//! and freeing, logging, the life cycle, the get and set functions and FMU states. Each reads the host's
//! arguments (an [`ArgError`] for what it cannot read) and hands them to the [`Slave`] inside the panic
//! boundary.

#![allow(clippy::missing_safety_doc)]

use std::borrow::Cow;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;
use std::sync::Arc;

use super::component::{free, guard_call, Component};
use super::logger::{c_string, CLogger, SharedLogger};
use super::memory::{
    c_str, echoed, get_chunked, lossy, pointer, put, slice, try_cstring, with_out,
};
use super::*;
use crate::model::CoSimModel;
use crate::slave::{Slave, StateSlot};
use crate::status::{Arg, ArgError, Logger, Status};

pub fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

pub unsafe fn fmi2Instantiate<M: CoSimModel>(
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
                c_str(instanceName),
                c_str(fmuGUID),
                c_str(fmuResourceLocation),
            )
        };
        // Before there is an instance, errors of this layer go straight to the callback.
        let early_error = |msg: &str| {
            if let Some(logger) = functions.logger {
                let msg = c_string(&format!("fmi2Instantiate: {msg}").replace('%', "%%"));
                let empty = c"";
                // SAFETY: the importer's callback with valid NUL-terminated strings; no variadic arguments.
                unsafe {
                    logger(
                        functions.componentEnvironment,
                        if instanceName.is_null() {
                            empty.as_ptr()
                        } else {
                            instanceName
                        },
                        fmi2Error,
                        c"logStatusError".as_ptr(),
                        msg.as_ptr(),
                    )
                }
            }
        };
        let name_bytes = name.map(CStr::to_bytes);
        let Some(name_copy) = try_cstring(name.unwrap_or(c"")) else {
            early_error(&format!(
                "out of memory: cannot copy the instance name ({} bytes)",
                name_bytes.map_or(0, <[u8]>::len)
            ));
            return None;
        };
        let name_text = match name_bytes.map(lossy).transpose() {
            Ok(t) => t,
            Err(_) => {
                early_error("out of memory: cannot read the instance name");
                return None;
            }
        };
        let guid = guid.map(|g| echoed(g.to_bytes(), MAX_ECHOED_STRING));
        let resources = match resources.map(|r| r.to_bytes()) {
            Some(r) if r.len() > MAX_RESOURCE_LOCATION => {
                Some(Cow::Owned(echoed(r, MAX_ECHOED_STRING)))
            }
            Some(r) => match lossy(r) {
                Ok(t) => Some(t),
                Err(_) => {
                    early_error("out of memory: cannot read fmuResourceLocation");
                    return None;
                }
            },
            None => None,
        };
        let log = functions.logger.map(|logger| {
            Arc::new(CLogger {
                logger,
                environment: functions.componentEnvironment,
                instance_name: name_copy,
            })
        });
        let slave = Slave::<M>::instantiate(
            crate::slave::Instantiate {
                name: name_text.as_deref(),
                fmu_type: fmuType,
                guid: guid.as_deref(),
                resource_location: resources.as_deref(),
                logging_on: loggingOn != fmi2False,
            },
            log.clone()
                .map(|l| Box::new(SharedLogger(l)) as Box<dyn Logger>),
        )?;
        let comp = Box::new(Component::new(slave, log));
        Some(Box::into_raw(comp) as fmi2Component)
    }));
    result.ok().flatten().unwrap_or(ptr::null_mut())
}

pub unsafe fn fmi2FreeInstance<M: CoSimModel>(c: fmi2Component) {
    // SAFETY: `c` is NULL or a live component (standard contract).
    unsafe { free::<M>(c) }
}

pub unsafe fn fmi2SetDebugLogging<M: CoSimModel>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: standard contract for `c`, and `categories` has `nCategories` NUL-terminated strings.
    unsafe {
        guard_call::<M>(c, "fmi2SetDebugLogging", |inner| {
            let on = loggingOn != fmi2False;
            let s = &mut inner.slave;
            if nCategories == 0 {
                return s.set_debug_logging(on, Ok(&[]));
            }
            if categories.is_null() {
                return s.set_debug_logging(on, Err(ArgError::null("categories[]")));
            }
            if !categories.is_aligned() {
                return s.set_debug_logging(
                    on,
                    Err(ArgError("argument categories[] is misaligned".into())),
                );
            }
            let mut cats: Vec<Option<String>> = Vec::new();
            if cats.try_reserve_exact(nCategories).is_err() {
                let why = format!("out of memory: cannot copy {nCategories} log categories");
                return s.set_debug_logging(on, Err(ArgError(why)));
            }
            for k in 0..nCategories {
                // SAFETY: `categories` has `nCategories` initialised pointers by the contract.
                let p = ptr::read(categories.add(k));
                // SAFETY: NULL or NUL-terminated by the contract.
                cats.push(c_str(p).map(|s| echoed(s.to_bytes(), MAX_ECHOED_STRING)));
            }
            s.set_debug_logging(on, Ok(&cats))
        })
    }
}

pub unsafe fn fmi2SetupExperiment<M: CoSimModel>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe {
        guard_call::<M>(c, "fmi2SetupExperiment", |inner| {
            inner.slave.setup_experiment(
                toleranceDefined != fmi2False,
                tolerance,
                startTime,
                stopTimeDefined != fmi2False,
                stopTime,
            )
        })
    }
}

pub unsafe fn fmi2EnterInitializationMode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe {
        guard_call::<M>(c, "fmi2EnterInitializationMode", |i| {
            i.slave.enter_initialization_mode()
        })
    }
}

pub unsafe fn fmi2ExitInitializationMode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe {
        guard_call::<M>(c, "fmi2ExitInitializationMode", |i| {
            i.slave.exit_initialization_mode()
        })
    }
}

pub unsafe fn fmi2Terminate<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe { guard_call::<M>(c, "fmi2Terminate", |i| i.slave.terminate()) }
}

pub unsafe fn fmi2Reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe { guard_call::<M>(c, "fmi2Reset", |i| i.slave.reset()) }
}

/// A get function of the slave.
type GetFn<M, T> = fn(&mut Slave<M>, Arg<&[u32]>, Arg<&mut [T]>) -> Status;

/// The get functions (see `get_chunked`).
///
/// # Safety
/// Standard contract: `c` is live, `vr` and `value` have `nvr` elements.
unsafe fn get_values<T: Copy + Default, M: CoSimModel>(
    c: fmi2Component,
    func: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    write: bool,
    f: GetFn<M, T>,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard_call::<M>(c, func, |inner| {
            get_chunked::<T, ()>(vr, None, nvr, value, write, |v, _, o| {
                f(&mut inner.slave, v, o)
            })
        })
    }
}

pub unsafe fn fmi2GetReal<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract.
    unsafe { get_values(c, "fmi2GetReal", vr, nvr, value, true, Slave::<M>::get_real) }
}

pub unsafe fn fmi2GetInteger<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: standard contract.
    unsafe {
        get_values(
            c,
            "fmi2GetInteger",
            vr,
            nvr,
            value,
            true,
            Slave::<M>::get_integer,
        )
    }
}

pub unsafe fn fmi2GetBoolean<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: standard contract.
    unsafe {
        get_values(
            c,
            "fmi2GetBoolean",
            vr,
            nvr,
            value,
            true,
            Slave::<M>::get_boolean,
        )
    }
}

pub unsafe fn fmi2GetString<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: standard contract. No model has String variables: nothing is ever written to `value` (a
    // zero-sized buffer stands for it).
    unsafe {
        get_values::<(), M>(
            c,
            "fmi2GetString",
            vr,
            nvr,
            value.cast::<()>(),
            false,
            |s, v, o| s.get_string(v, o),
        )
    }
}

/// A set function of the slave.
type SetFn<M, T> = fn(&mut Slave<M>, Arg<&[u32]>, Arg<&[T]>) -> Status;

/// The set functions: the whole arrays as slices (a set is validated as a whole and commits all or nothing).
///
/// # Safety
/// Standard contract: `c` is live, non-NULL arrays have `nvr` initialised elements.
unsafe fn set_values<T: Copy, M: CoSimModel>(
    c: fmi2Component,
    func: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    f: SetFn<M, T>,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard_call::<M>(c, func, |inner| {
            let v = slice(vr, nvr, "vr[]");
            let x = slice(value, nvr, "value[]");
            f(&mut inner.slave, v, x)
        })
    }
}

pub unsafe fn fmi2SetReal<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract.
    unsafe { set_values(c, "fmi2SetReal", vr, nvr, value, Slave::<M>::set_real) }
}

pub unsafe fn fmi2SetInteger<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: standard contract.
    unsafe { set_values(c, "fmi2SetInteger", vr, nvr, value, Slave::<M>::set_integer) }
}

pub unsafe fn fmi2SetBoolean<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: standard contract.
    unsafe { set_values(c, "fmi2SetBoolean", vr, nvr, value, Slave::<M>::set_boolean) }
}

pub unsafe fn fmi2SetString<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: standard contract (the strings are not read: no String variables).
    unsafe {
        set_values(
            c,
            "fmi2SetString",
            vr,
            nvr,
            value,
            |s: &mut Slave<M>, v, x| s.set_string(v, x),
        )
    }
}

// ================================================================= FMU states

pub unsafe fn fmi2GetFMUstate<M: CoSimModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `FMUstate` is NULL or points to a writable, initialised handle.
    unsafe {
        guard_call::<M>(c, "fmi2GetFMUstate", |inner| {
            let p = match pointer(FMUstate, "FMUstate") {
                Ok(p) => p,
                Err(e) => return inner.slave.get_fmu_state(Err(e)),
            };
            // SAFETY: by the contract; a handle is only compared and decoded, never dereferenced.
            let h = ptr::read(p);
            if !h.is_null() {
                // Overwrite an existing state (or refuse a handle that is none).
                return match inner.states.lookup(h, "*FMUstate") {
                    Ok(k) => inner
                        .slave
                        .get_fmu_state(Ok(StateSlot::Existing(inner.states.get_mut(k)))),
                    Err(e) => inner.slave.get_fmu_state(Err(e)),
                };
            }
            let slot = match inner.states.reserve() {
                Ok(s) => s,
                Err(e) => return inner.slave.get_fmu_state(Err(e)),
            };
            let mut new = None;
            let st = inner.slave.get_fmu_state(Ok(StateSlot::New(&mut new)));
            if let (true, Some(snap)) = (st <= Status::Warning, new) {
                // SAFETY: `p` is non-NULL, aligned (checked) and writable for one handle by the contract.
                put(p, inner.states.fill(slot, snap));
            }
            st
        })
    }
}

pub unsafe fn fmi2SetFMUstate<M: CoSimModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: standard contract for `c`; the handle is only looked up, never dereferenced.
    unsafe {
        guard_call::<M>(c, "fmi2SetFMUstate", |inner| {
            let state = inner
                .states
                .lookup(FMUstate, "FMUstate")
                .map(|k| inner.states.get(k));
            inner.slave.set_fmu_state(state)
        })
    }
}

pub unsafe fn fmi2FreeFMUstate<M: CoSimModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `FMUstate` is NULL or points to a writable, initialised handle.
    unsafe {
        guard_call::<M>(c, "fmi2FreeFMUstate", |inner| {
            let p = match pointer(FMUstate, "FMUstate") {
                Ok(p) => p,
                Err(e) => return inner.slave.free_fmu_state(Err(e)),
            };
            // SAFETY: `p` is non-NULL and aligned (checked), and the host's handle there is initialised by the
            // contract; a handle is only compared and decoded, never dereferenced.
            let h = ptr::read(p);
            if h.is_null() {
                return inner.slave.free_fmu_state(Ok(()));
            }
            let slot = inner.states.lookup(h, "*FMUstate");
            let st = inner.slave.free_fmu_state(slot.clone().map(|_| ()));
            if let (true, Ok(k)) = (st <= Status::Warning, slot) {
                inner.states.release(k);
                // SAFETY: `p` is non-NULL, aligned (checked) and writable for one handle by the contract.
                put(p, ptr::null_mut());
            }
            st
        })
    }
}

pub unsafe fn fmi2SerializedFMUstateSize<M: CoSimModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `size` is NULL or writable; the handle is only looked up.
    unsafe {
        guard_call::<M>(c, "fmi2SerializedFMUstateSize", |inner| {
            let state = inner
                .states
                .lookup(FMUstate, "FMUstate")
                .map(|k| inner.states.get(k));
            with_out(size, "size", 0usize, |s| {
                inner.slave.serialized_fmu_state_size(state, s)
            })
        })
    }
}

pub unsafe fn fmi2SerializeFMUstate<M: CoSimModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `serializedState` has `size` writable bytes (maybe
    // uninitialised: they are only written, with `copy_nonoverlapping`, never read or borrowed).
    unsafe {
        guard_call::<M>(c, "fmi2SerializeFMUstate", |inner| {
            let state = inner
                .states
                .lookup(FMUstate, "FMUstate")
                .map(|k| inner.states.get(k));
            if size == 0 {
                return inner.slave.serialize_fmu_state(state, 0, Ok(Some(&mut [])));
            }
            if serializedState.is_null() {
                return inner.slave.serialize_fmu_state(
                    state,
                    size,
                    Err(ArgError::null("serializedState[]")),
                );
            }
            if size > MAX_SERIALIZED_STATE {
                // Certainly the wrong size: refused by the size check without a copy.
                return inner.slave.serialize_fmu_state(state, size, Ok(None));
            }
            let mut buffer: Vec<u8> = Vec::new();
            if buffer.try_reserve_exact(size).is_err() {
                let why = format!(
                    "out of memory: cannot allocate a copy of the {size}-byte serializedState[]"
                );
                return inner
                    .slave
                    .serialize_fmu_state(state, size, Err(ArgError(why)));
            }
            buffer.resize(size, 0);
            let st = inner
                .slave
                .serialize_fmu_state(state, size, Ok(Some(&mut buffer)));
            if st <= Status::Warning {
                // SAFETY: the host's buffer has `size` writable bytes by the contract; ours has `size` bytes;
                // they cannot overlap (ours is a fresh allocation).
                ptr::copy_nonoverlapping(buffer.as_ptr(), serializedState.cast::<u8>(), size);
            }
            st
        })
    }
}

pub unsafe fn fmi2DeSerializeFMUstate<M: CoSimModel>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `serializedState` has `size` initialised bytes, `FMUstate` is
    // NULL or writable (it is only written).
    unsafe {
        guard_call::<M>(c, "fmi2DeSerializeFMUstate", |inner| {
            let bytes = slice(serializedState.cast::<u8>(), size, "serializedState[]");
            let p = match pointer(FMUstate, "FMUstate") {
                Ok(p) => p,
                Err(e) => return inner.slave.deserialize_fmu_state(bytes, Err(e)),
            };
            let slot = match inner.states.reserve() {
                Ok(s) => s,
                Err(e) => return inner.slave.deserialize_fmu_state(bytes, Err(e)),
            };
            let mut new = None;
            let st = inner.slave.deserialize_fmu_state(bytes, Ok(&mut new));
            if let (true, Some(snap)) = (st <= Status::Warning, new) {
                // SAFETY: `p` is non-NULL, aligned (checked) and writable for one handle by the contract.
                put(p, inner.states.fill(slot, snap));
            }
            st
        })
    }
}

pub unsafe fn fmi2GetDirectionalDerivative<M: CoSimModel>(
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
        guard_call::<M>(c, "fmi2GetDirectionalDerivative", |i| {
            i.slave.get_directional_derivative()
        })
    }
}
