//! The FMI 2.0 functions of Co-Simulation, generic over the model: input and output derivatives, the step
//! and the status queries.

#![allow(clippy::missing_safety_doc)]

use std::ffi::c_int;

use super::component::guard_call;
use super::memory::{get_chunked, pointer, put, slice, with_out};
use super::*;
use crate::model::CoSimModel;
use crate::status::Status;

pub unsafe fn fmi2SetRealInputDerivatives<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr`, `order` and `value` have `nvr` elements.
    unsafe {
        guard_call::<M>(c, "fmi2SetRealInputDerivatives", |inner| {
            let v = slice(vr, nvr, "vr[]");
            let o = slice(order, nvr, "order[]");
            let x = slice(value, nvr, "value[]");
            inner.slave.set_real_input_derivatives(v, o, x)
        })
    }
}

pub unsafe fn fmi2GetRealOutputDerivatives<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `vr`, `order` and `value` have `nvr` elements.
    unsafe {
        guard_call::<M>(c, "fmi2GetRealOutputDerivatives", |inner| {
            get_chunked::<f64, c_int>(vr, Some((order, "order[]")), nvr, value, true, |v, o, x| {
                inner
                    .slave
                    .get_real_output_derivatives(v, o.expect("order given"), x)
            })
        })
    }
}

pub unsafe fn fmi2DoStep<M: CoSimModel>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe {
        guard_call::<M>(c, "fmi2DoStep", |inner| {
            inner.slave.do_step(
                currentCommunicationPoint,
                communicationStepSize,
                noSetFMUStatePriorToCurrentPoint != fmi2False,
            )
        })
    }
}

pub unsafe fn fmi2CancelStep<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: standard contract for `c`.
    unsafe { guard_call::<M>(c, "fmi2CancelStep", |i| i.slave.cancel_step()) }
}

pub unsafe fn fmi2GetStatus<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable (an int: no validity invariant).
    unsafe {
        guard_call::<M>(c, "fmi2GetStatus", |inner| {
            let mut local = Status::Ok;
            let arg = pointer(value, "value").map(|_| &mut local);
            let ok = arg.is_ok();
            let st = inner.slave.get_status(s, arg);
            if st <= Status::Warning && ok {
                // SAFETY: `value` is non-NULL, aligned (checked) and writable for one status by the contract.
                put(value, local.into());
            }
            st
        })
    }
}

pub unsafe fn fmi2GetRealStatus<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
    unsafe {
        guard_call::<M>(c, "fmi2GetRealStatus", |inner| {
            with_out(value, "value", 0.0, |v| inner.slave.get_real_status(s, v))
        })
    }
}

pub unsafe fn fmi2GetIntegerStatus<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
    unsafe {
        guard_call::<M>(c, "fmi2GetIntegerStatus", |inner| {
            with_out(value, "value", 0, |v| inner.slave.get_integer_status(s, v))
        })
    }
}

pub unsafe fn fmi2GetBooleanStatus<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
    unsafe {
        guard_call::<M>(c, "fmi2GetBooleanStatus", |inner| {
            with_out(value, "value", 0, |v| inner.slave.get_boolean_status(s, v))
        })
    }
}

pub unsafe fn fmi2GetStringStatus<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: standard contract: `c` is live, `value` is NULL or writable. Nothing is ever written to it (no
    // string status exists): a zero-sized local stands for it.
    unsafe {
        guard_call::<M>(c, "fmi2GetStringStatus", |inner| {
            let mut local = ();
            let arg = pointer(value, "value").map(|_| &mut local);
            inner.slave.get_string_status(s, arg)
        })
    }
}
