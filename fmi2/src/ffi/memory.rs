//! Reading and writing host memory: input arrays as slices only for lengths that fit an allocation, outputs
//! computed into buffers of this layer and copied with `ptr::write` (no `&mut T` is ever formed over host
//! memory, which FMI allows to be uninitialised), C strings, and fallible copies of what the host sizes.

use std::borrow::Cow;
use std::ffi::{c_char, CStr, CString};
use std::mem::MaybeUninit;
use std::ptr;

use super::{fmi2ValueReference, CHUNK};
use crate::status::{Arg, ArgError, Status};

/// Whether `n` values of `T` can be one allocation (the precondition of `slice::from_raw_parts`).
fn fits<T>(n: usize) -> bool {
    n.checked_mul(size_of::<T>())
        .is_some_and(|b| b <= isize::MAX as usize)
}

/// A C input array as a slice: empty for `n == 0` (whatever the pointer), an error for NULL with `n > 0` or a
/// length no array can have.
///
/// # Safety
/// A non-NULL `p` points to `n` initialised values that stay valid and unaliased by writes for `'a`; `T` is a
/// plain number or pointer type (every initialised bit pattern valid).
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, name: &'static str) -> Arg<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(ArgError::null(name))
    } else if !fits::<T>(n) || !p.is_aligned() {
        Err(ArgError(format!(
            "argument {name} cannot be an array of {n} values at {p:p} (too long or misaligned)"
        )))
    } else {
        // SAFETY: non-NULL, aligned, `n` elements fit an allocation and, by the contract, are valid.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// Writes `v` to the host's `p` (which may be uninitialised memory).
///
/// # Safety
/// `p` is non-NULL, aligned and writable for one `T`.
pub(crate) unsafe fn put<T>(p: *mut T, v: T) {
    // SAFETY: by the contract; `ptr::write` neither reads nor drops the old contents.
    unsafe { ptr::write(p.cast::<MaybeUninit<T>>(), MaybeUninit::new(v)) }
}

/// A host pointer argument that must be non-NULL and aligned.
pub(crate) fn pointer<T>(p: *mut T, name: &'static str) -> Arg<*mut T> {
    if p.is_null() {
        Err(ArgError::null(name))
    } else if !p.is_aligned() {
        Err(ArgError(format!("argument {name} is misaligned")))
    } else {
        Ok(p)
    }
}

/// An output computed into a local and written to the host when the call succeeds.
///
/// # Safety
/// A non-NULL, aligned `p` is writable for one `T`.
pub(crate) unsafe fn with_out<T: Copy>(
    p: *mut T,
    name: &'static str,
    init: T,
    f: impl FnOnce(Arg<&mut T>) -> Status,
) -> Status {
    let mut local = init;
    let arg = pointer(p, name).map(|_| &mut local);
    let ok = arg.is_ok();
    let st = f(arg);
    if st <= Status::Warning && ok {
        // SAFETY: non-NULL, aligned and writable by the contract.
        unsafe { put(p, local) };
    }
    st
}

/// The get functions: values computed in chunks of [`CHUNK`] into a stack buffer and written to the host with
/// `ptr::write`. `extra` is a second input array of `nvr` values (the derivative orders) or NULL.
///
/// # Safety
/// Non-NULL arrays have `nvr` elements (`vr` and `extra` initialised, `value` writable).
pub(crate) unsafe fn get_chunked<T: Copy + Default, E: Copy>(
    vr: *const fmi2ValueReference,
    extra: Option<(*const E, &'static str)>,
    nvr: usize,
    value: *mut T,
    write: bool,
    mut f: impl FnMut(Arg<&[u32]>, Option<Arg<&[E]>>, Arg<&mut [T]>) -> Status,
) -> Status {
    if nvr == 0 {
        return f(Ok(&[]), extra.map(|_| Ok(&[][..])), Ok(&mut []));
    }
    // NULL arrays: the slave reports the first one, in its own order (the others are passed empty).
    if vr.is_null() || value.is_null() || extra.is_some_and(|(p, _)| p.is_null()) {
        let v: Arg<&[u32]> = if vr.is_null() {
            Err(ArgError::null("vr[]"))
        } else {
            Ok(&[])
        };
        let e = extra.map(|(p, name)| {
            if p.is_null() {
                Err(ArgError::null(name))
            } else {
                Ok(&[][..])
            }
        });
        let o: Arg<&mut [T]> = if value.is_null() {
            Err(ArgError::null("value[]"))
        } else {
            Ok(&mut [])
        };
        return f(v, e, o);
    }
    if !vr.is_aligned() || !value.is_aligned() || extra.is_some_and(|(p, _)| !p.is_aligned()) {
        let why = Err(ArgError(format!("an array of {nvr} values is misaligned")));
        return f(why, extra.map(|_| Ok(&[][..])), Ok(&mut []));
    }
    let mut buf = [T::default(); CHUNK];
    let mut worst = Status::Ok;
    let mut start = 0;
    while start < nvr {
        let len = CHUNK.min(nvr - start);
        // SAFETY: `vr` has `nvr` initialised elements by the contract, so `start..start + len` is inside it.
        let vrs = unsafe { std::slice::from_raw_parts(vr.add(start), len) };
        // SAFETY: as for `vr`.
        let ex = extra.map(|(p, _)| Ok(unsafe { std::slice::from_raw_parts(p.add(start), len) }));
        let st = f(Ok(vrs), ex, Ok(&mut buf[..len]));
        worst = worst.max(st);
        if st > Status::Warning {
            return st;
        }
        if write {
            for (k, v) in buf[..len].iter().enumerate() {
                // SAFETY: `value` has `nvr` writable elements by the contract.
                unsafe { put(value.add(start + k), *v) };
            }
        }
        start += len;
    }
    worst
}

/// A C string, `None` for NULL.
///
/// # Safety
/// A non-NULL `p` is NUL-terminated and valid for `'a`.
pub(crate) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: non-NULL and NUL-terminated by the contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// `bytes` as text, invalid UTF-8 replaced, allocating fallibly (only when there is something to replace).
pub(crate) fn lossy(bytes: &[u8]) -> Result<Cow<'_, str>, std::collections::TryReserveError> {
    if let Ok(s) = std::str::from_utf8(bytes) {
        return Ok(Cow::Borrowed(s));
    }
    let mut s = String::new();
    s.try_reserve_exact(bytes.len().saturating_add(bytes.len() / 2))?;
    for chunk in bytes.utf8_chunks() {
        s.try_reserve(chunk.valid().len() + 3)?;
        s.push_str(chunk.valid());
        if !chunk.invalid().is_empty() {
            s.push('\u{FFFD}');
        }
    }
    Ok(Cow::Owned(s))
}

/// A string that is only compared and echoed in messages: cut to `max` bytes (with its length said).
pub(crate) fn echoed(bytes: &[u8], max: usize) -> String {
    if bytes.len() <= max {
        String::from_utf8_lossy(bytes).into_owned()
    } else {
        format!(
            "{}… ({} bytes)",
            String::from_utf8_lossy(&bytes[..max]),
            bytes.len()
        )
    }
}

/// A copy of a C string as a `CString`, allocated fallibly.
pub(crate) fn try_cstring(s: &CStr) -> Option<CString> {
    let b = s.to_bytes_with_nul();
    let mut v = Vec::new();
    v.try_reserve_exact(b.len()).ok()?;
    v.extend_from_slice(b);
    CString::from_vec_with_nul(v).ok()
}
