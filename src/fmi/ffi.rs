//! The C ABI of FMI 2.0 Co-Simulation: the 34 exported functions, the C types of `fmi2FunctionTypes.h` and
//! `fmi2TypesPlatform.h`, and ALL the unsafe code of the FMU.
//!
//! What this layer guarantees beyond the standard (issue 9):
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
//! Errors found here (not by the [`Instance`]) still go through the instance, so that its state machine
//! moves to `error` exactly as for its own errors and its log filter applies: the call is made with an argument
//! the instance refuses (a tagged [`NullArg`] or an unknown state handle) and the instance's message is
//! rewritten by the logger to say what was actually wrong ([`Redirect`]).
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

use std::borrow::Cow;
use std::cell::UnsafeCell;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::fmt;
use std::mem::MaybeUninit;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use super::abi::Fmi2Instance;
#[cfg(feature = "fmi2-exports")]
use super::instance::Instance;
use super::instance::{Arg, Logger, NullArg, StateHandle, Status};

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

type LoggerFn = unsafe extern "C" fn(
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

// ================================================================= the logger

/// A rewrite of the next instance message that contains `needle` (see the module documentation).
struct Redirect {
    needle: String,
    replacement: String,
}

/// The logger callback of one instance, shared by the instance and this layer (which logs refused calls
/// without touching the instance).
struct CLogger {
    logger: LoggerFn,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    redirect: Mutex<Option<Redirect>>,
}

// SAFETY: the environment pointer is never dereferenced here, only passed back to the logger. The standard
// lets the importer call an instance (and so its logger) from any thread; the redirect is behind a mutex.
unsafe impl Send for CLogger {}
// SAFETY: as for Send: the only shared mutable part is the mutex.
unsafe impl Sync for CLogger {}

/// A C string without interior NULs.
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).expect("NULs replaced")
}

impl CLogger {
    fn emit(&self, status: Status, category: &str, message: &str) {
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

    /// Sets the rewrite unless one is set already: the instance reports the first bad argument, in the order
    /// this layer checks them, so the first rewrite is the one that applies.
    fn set_redirect(&self, needle: String, replacement: String) {
        let mut r = self.redirect.lock().unwrap_or_else(|e| e.into_inner());
        if r.is_none() {
            *r = Some(Redirect {
                needle,
                replacement,
            });
        }
    }

    fn clear_redirect(&self) {
        *self.redirect.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }
}

/// The logger handed to the instance.
struct SharedLogger(Arc<CLogger>);

impl Logger for SharedLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        let l = &self.0;
        let rewritten = {
            let mut r = l.redirect.lock().unwrap_or_else(|e| e.into_inner());
            match r.as_ref() {
                Some(red) if message.contains(&red.needle) => {
                    let red = r.take().expect("checked");
                    Some(message.replacen(&red.needle, &red.replacement, 1))
                }
                _ => None,
            }
        };
        l.emit(status, category, rewritten.as_deref().unwrap_or(message));
    }
}

// ================================================================= FMU-state handles

/// The bits of a handle (a pointer-sized integer): instance id, slot index, generation, and a set low bit (so
/// that a handle is never the address of anything aligned, in particular never an instance-internal key).
const W: u32 = usize::BITS;
const ID_BITS: u32 = W / 4;
const INDEX_BITS: u32 = W / 4;
const GEN_BITS: u32 = W / 2 - 1;
const MAX_SLOTS: usize = (1 << INDEX_BITS) - 1;
const GEN_MASK: usize = (1 << GEN_BITS) - 1;

/// The instance-internal handle this layer passes for a handle it refused: odd, so never an instance key.
const UNKNOWN_STATE: usize = 0x5EA1ED;

/// A slot of the state table: its generation and the instance's own handle (NULL while free).
struct Slot {
    generation: usize,
    inner: StateHandle,
}

/// The FMU states of one instance as the host sees them.
pub struct StateTable {
    id: usize,
    slots: Vec<Slot>,
    free: Vec<usize>,
}

/// What a host handle is.
#[derive(Debug, PartialEq, Eq)]
enum Lookup {
    Live(usize),
    Stale,
    Foreign,
}

static NEXT_INSTANCE_ID: AtomicUsize = AtomicUsize::new(1);

impl StateTable {
    fn new() -> Self {
        let id = NEXT_INSTANCE_ID.fetch_add(1, Ordering::Relaxed) & ((1 << ID_BITS) - 1);
        Self {
            id,
            slots: Vec::new(),
            free: Vec::new(),
        }
    }

    fn encode(&self, index: usize) -> fmi2FMUstate {
        let g = self.slots[index].generation & GEN_MASK;
        let h = (self.id << (W - ID_BITS)) | (index << (GEN_BITS + 1)) | (g << 1) | 1;
        // An integer made into a pointer: a name for the slot, never dereferenced.
        ptr::without_provenance_mut(h)
    }

    fn lookup(&self, h: fmi2FMUstate) -> Lookup {
        let h = h as usize;
        if h & 1 == 0 || h >> (W - ID_BITS) != self.id {
            return Lookup::Foreign;
        }
        let index = (h >> (GEN_BITS + 1)) & MAX_SLOTS;
        let g = (h >> 1) & GEN_MASK;
        match self.slots.get(index) {
            Some(s) if s.generation & GEN_MASK == g && !s.inner.is_null() => Lookup::Live(index),
            Some(s) if g < s.generation & GEN_MASK => Lookup::Stale,
            _ => Lookup::Foreign,
        }
    }

    /// A free slot for a new state (not yet filled), or why there is none.
    fn reserve(&mut self) -> Result<usize, String> {
        if let Some(&i) = self.free.last() {
            return Ok(i);
        }
        if self.slots.len() >= MAX_SLOTS {
            return Err(format!(
                "too many FMU states: {MAX_SLOTS} are alive; free some with fmi2FreeFMUstate"
            ));
        }
        self.slots
            .try_reserve(1)
            .and_then(|()| {
                self.free
                    .try_reserve(self.slots.len() + 1 - self.free.len())
            })
            .map_err(|_| "out of memory for one more FMU state".to_owned())?;
        self.slots.push(Slot {
            generation: 0,
            inner: ptr::null_mut(),
        });
        self.free.push(self.slots.len() - 1);
        Ok(self.slots.len() - 1)
    }

    /// Fills the slot [`StateTable::reserve`] returned.
    fn fill(&mut self, index: usize, inner: StateHandle) -> fmi2FMUstate {
        debug_assert_eq!(self.free.last(), Some(&index));
        self.free.pop();
        self.slots[index].inner = inner;
        self.encode(index)
    }

    fn release(&mut self, index: usize) {
        let s = &mut self.slots[index];
        s.inner = ptr::null_mut();
        s.generation += 1;
        // A slot whose generation would wrap is retired, so a handle can never come back to life.
        if s.generation < GEN_MASK {
            // Capacity for every slot was reserved when the slot was created.
            self.free.push(index);
        }
    }

    fn live(&self) -> usize {
        self.slots.iter().filter(|s| !s.inner.is_null()).count()
    }
}

// ================================================================= the component

/// What a component pointer points to. `magic` comes first and is read through a raw pointer before anything
/// else; the rest is reached through `&Component` only after the check and, for the mutable parts, through
/// the lock.
#[repr(C)]
struct Component<I> {
    magic: u64,
    /// 0 while no call is in progress, else the token of the thread in the call.
    owner: AtomicU64,
    log: Option<Arc<CLogger>>,
    inner: UnsafeCell<Inner<I>>,
}

struct Inner<I> {
    instance: I,
    states: StateTable,
}

static NEXT_THREAD: AtomicU64 = AtomicU64::new(1);
thread_local! {
    static THREAD: u64 = NEXT_THREAD.fetch_add(1, Ordering::Relaxed);
}

fn thread_token() -> u64 {
    THREAD.with(|t| *t)
}

/// A call in progress on a component: the lock, released on drop.
struct Locked<'a, I> {
    comp: &'a Component<I>,
}

impl<I> Drop for Locked<'_, I> {
    fn drop(&mut self) {
        self.comp.owner.store(0, Ordering::Release);
    }
}

impl<I> Locked<'_, I> {
    fn parts(&mut self) -> (&mut Inner<I>, Option<&CLogger>) {
        // SAFETY: this `Locked` holds the component's lock, so no other reference to `inner` exists; the
        // borrow is tied to `self`.
        let inner = unsafe { &mut *self.comp.inner.get() };
        (inner, self.comp.log.as_deref())
    }
}

/// Why a component pointer was not entered.
enum Refused {
    /// NULL, misaligned or without the magic: nothing to tell it to.
    NotAComponent,
    /// Another call is in progress (logged).
    Busy,
}

/// Locks the component behind `c`.
///
/// # Safety
/// `c` is NULL, or points to readable memory of at least `size_of::<u64>()` bytes (what fmi2Instantiate
/// returned and did not free, by the contract; anything else is read only for its first 8 bytes).
unsafe fn enter<'a, I: Fmi2Instance>(
    c: fmi2Component,
    func: &str,
) -> Result<Locked<'a, I>, Refused> {
    let p = c as *const Component<I>;
    if p.is_null() || !p.is_aligned() {
        return Err(Refused::NotAComponent);
    }
    // SAFETY: non-NULL, aligned, readable by the contract; `magic` is a plain integer (every bit pattern is
    // valid) and is written only by fmi2FreeInstance, under the lock, just before the memory is freed. No
    // reference to the component is formed before the magic matches.
    let magic = unsafe { ptr::read(ptr::addr_of!((*p).magic)) };
    if magic != I::MAGIC {
        return Err(Refused::NotAComponent);
    }
    // SAFETY: the magic says this is a live `Component` from fmi2Instantiate. A shared reference is sound
    // while other threads use it too: everything mutable in it is atomic or behind `UnsafeCell` + lock.
    let comp: &'a Component<I> = unsafe { &*p };
    let me = thread_token();
    match comp
        .owner
        .compare_exchange(0, me, Ordering::Acquire, Ordering::Acquire)
    {
        Ok(_) => Ok(Locked { comp }),
        Err(other) => {
            if let Some(log) = &comp.log {
                let name = log.instance_name.to_string_lossy();
                let msg = if other == me {
                    format!(
                        "{func}: instance {name:?} is already in a call on this thread (re-entered from a \
                         callback); the call is refused and the instance is unchanged"
                    )
                } else {
                    format!(
                        "{func}: instance {name:?} is already in a call on another thread; the call is \
                         refused and the instance is unchanged (an FMU instance must not be called from \
                         two threads at the same time)"
                    )
                };
                log.emit(Status::Error, "logStatusError", &msg);
            }
            Err(Refused::Busy)
        }
    }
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

/// What a call closure gets: the instance, its state table and the tools to refuse arguments.
struct Call<'a, I> {
    i: &'a mut I,
    states: &'a mut StateTable,
    log: Option<&'a CLogger>,
}

/// The tag of a [`NullArg`] that stands for an argument this layer refused.
const REFUSED_ARG: &str = "<refused by the C boundary>";

impl<I> Call<'_, I> {
    /// An argument the instance will refuse, with `why` as its message (after "<function>: ").
    fn refuse_arg<T>(&self, why: String) -> Arg<T> {
        if let Some(l) = self.log {
            l.set_redirect(format!("argument {REFUSED_ARG} is NULL"), why);
        }
        Err(NullArg(REFUSED_ARG))
    }

    /// The instance handle for the host's `h`: its own for a live handle, an unknown one (whose message is
    /// rewritten to say what `h` is) otherwise. NULL stays NULL.
    fn state(&self, h: fmi2FMUstate) -> (StateHandle, Option<usize>) {
        if h.is_null() {
            return (ptr::null_mut(), None);
        }
        let why = match self.states.lookup(h) {
            Lookup::Live(index) => return (self.states.slots[index].inner, Some(index)),
            Lookup::Stale => {
                "is not an FMU state of this instance any more: it was freed by fmi2FreeFMUstate (stale handle)"
            }
            Lookup::Foreign => {
                "is not an FMU state of this instance (not a handle it handed out, or of another instance)"
            }
        };
        let unknown: StateHandle = ptr::without_provenance_mut(UNKNOWN_STATE);
        if let Some(l) = self.log {
            l.set_redirect(
                format!("{unknown:p} is not an FMU state of this instance (or was freed)"),
                format!("{h:p} {why}"),
            );
        }
        (unknown, None)
    }
}

/// THE panic boundary: runs `f` on the instance behind `c` under its lock. A NULL or foreign component gives
/// fmi2Error (there is no logger to tell); a busy one fmi2Error with a message; a panic in `f` is logged,
/// makes the instance fatal and gives fmi2Fatal.
///
/// # Safety
/// As for [`enter`].
unsafe fn guard_call<I: Fmi2Instance>(
    c: fmi2Component,
    func: &'static str,
    f: impl FnOnce(&mut Call<I>) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded contract of this function.
    let mut locked = match unsafe { enter::<I>(c, func) } {
        Ok(l) => l,
        Err(_) => return fmi2Error,
    };
    let (inner, log) = locked.parts();
    let Inner { instance, states } = inner;
    let status = {
        let mut call = Call {
            i: instance,
            states,
            log,
        };
        catch_unwind(AssertUnwindSafe(|| f(&mut call)))
    };
    let status = match status {
        Ok(status) => status,
        Err(payload) => {
            let msg = panic_message(&*payload);
            // Dropping a payload can itself panic; keep that inside too.
            let _ = catch_unwind(AssertUnwindSafe(move || drop(payload)));
            let _ = catch_unwind(AssertUnwindSafe(|| instance.enter_fatal(func, &msg)));
            Status::Fatal
        }
    };
    if let Some(l) = log {
        l.clear_redirect();
    }
    status.into()
}

/// The panic boundary for a closure on the instance alone (what the exports use, open to tests): see
/// [`guard_call`]. A returned int that is no fmi2Status counts as fmi2Error.
///
/// # Safety
/// As for [`enter`].
pub unsafe fn guard_of<I: Fmi2Instance>(
    c: fmi2Component,
    func: &'static str,
    f: impl FnOnce(&mut I) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { guard_call::<I>(c, func, |call| f(call.i).status().unwrap_or(Status::Error)) }
}

/// [`guard_of`] for PoleVault's [`Instance`].
///
/// # Safety
/// As for [`enter`].
#[cfg(feature = "fmi2-exports")]
pub unsafe fn guard(
    c: fmi2Component,
    func: &'static str,
    f: impl FnOnce(&mut Instance) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { guard_of::<Instance>(c, func, f) }
}

// ================================================================= reading and writing host memory

/// Whether `n` values of `T` can be one allocation (the precondition of `slice::from_raw_parts`).
fn fits<T>(n: usize) -> bool {
    n.checked_mul(size_of::<T>())
        .is_some_and(|b| b <= isize::MAX as usize)
}

/// A C input array as a slice: empty for `n == 0` (whatever the pointer), `NullArg` for NULL with `n > 0`, a
/// refused argument for a length no array can have.
///
/// # Safety
/// A non-NULL `p` points to `n` initialised values that stay valid and unaliased by writes for `'a`; `T` is a
/// plain number or pointer type (every initialised bit pattern valid).
unsafe fn slice<'a, T, I>(
    call: &Call<I>,
    p: *const T,
    n: usize,
    name: &'static str,
) -> Arg<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(NullArg(name))
    } else if !fits::<T>(n) || !p.is_aligned() {
        call.refuse_arg(format!(
            "argument {name} cannot be an array of {n} values at {p:p} (too long or misaligned)"
        ))
    } else {
        // SAFETY: non-NULL, aligned, `n` elements fit an allocation and, by the contract, are valid.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// Writes `v` to the host's `p` (which may be uninitialised memory).
///
/// # Safety
/// `p` is non-NULL, aligned and writable for one `T`.
unsafe fn put<T>(p: *mut T, v: T) {
    // SAFETY: by the contract; `ptr::write` neither reads nor drops the old contents.
    unsafe { ptr::write(p.cast::<MaybeUninit<T>>(), MaybeUninit::new(v)) }
}

/// An output argument: `Ok(p)` when writable, `NullArg` for NULL.
fn out_ptr<T>(p: *mut T, name: &'static str) -> Arg<*mut T> {
    if p.is_null() {
        Err(NullArg(name))
    } else {
        Ok(p)
    }
}

/// An output computed into a local and written to the host when the call succeeds.
///
/// # Safety
/// A non-NULL `p` is aligned and writable for one `T`.
unsafe fn with_out<T: Copy, I>(
    call: &mut Call<I>,
    p: *mut T,
    name: &'static str,
    init: T,
    f: impl FnOnce(&mut I, Arg<&mut T>) -> Status,
) -> Status {
    let mut local = init;
    let arg = out_ptr(p, name).map(|_| &mut local);
    let st = f(call.i, arg);
    if st <= Status::Warning && !p.is_null() {
        // SAFETY: non-NULL and writable by the contract.
        unsafe { put(p, local) };
    }
    st
}

/// The get functions: values computed in chunks of [`CHUNK`] into a stack buffer and written to the host with
/// `ptr::write`. `extra` is a second input array of `nvr` values (the derivative orders) or NULL.
///
/// # Safety
/// Non-NULL arrays have `nvr` elements (`vr` and `extra` initialised, `value` writable).
#[allow(clippy::too_many_arguments)]
unsafe fn get_chunked<T: Copy + Default, E: Copy, I>(
    call: &mut Call<I>,
    vr: *const fmi2ValueReference,
    extra: Option<(*const E, &'static str)>,
    nvr: usize,
    value: *mut T,
    write: bool,
    f: impl Fn(&mut I, Arg<&[u32]>, Option<Arg<&[E]>>, Arg<&mut [T]>) -> Status,
) -> Status {
    if nvr == 0 {
        return f(call.i, Ok(&[]), extra.map(|_| Ok(&[][..])), Ok(&mut []));
    }
    // NULL arrays: the instance reports the first one, in its own order (the others are passed empty).
    if vr.is_null() || value.is_null() || extra.is_some_and(|(p, _)| p.is_null()) {
        let v: Arg<&[u32]> = if vr.is_null() {
            Err(NullArg("vr[]"))
        } else {
            Ok(&[])
        };
        let e = extra.map(|(p, name)| {
            if p.is_null() {
                Err(NullArg(name))
            } else {
                Ok(&[][..])
            }
        });
        let o: Arg<&mut [T]> = if value.is_null() {
            Err(NullArg("value[]"))
        } else {
            Ok(&mut [])
        };
        return f(call.i, v, e, o);
    }
    if !vr.is_aligned() || !value.is_aligned() || extra.is_some_and(|(p, _)| !p.is_aligned()) {
        let why = call.refuse_arg(format!("an array of {nvr} values is misaligned"));
        return f(call.i, why, extra.map(|_| Ok(&[][..])), Ok(&mut []));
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
        let st = f(call.i, Ok(vrs), ex, Ok(&mut buf[..len]));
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
unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: non-NULL and NUL-terminated by the contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// `bytes` as text, invalid UTF-8 replaced, allocating fallibly (only when there is something to replace).
fn lossy(bytes: &[u8]) -> Result<Cow<'_, str>, std::collections::TryReserveError> {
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
fn echoed(bytes: &[u8], max: usize) -> String {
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
fn try_cstring(s: &CStr) -> Option<CString> {
    let b = s.to_bytes_with_nul();
    let mut v = Vec::new();
    v.try_reserve_exact(b.len()).ok()?;
    v.extend_from_slice(b);
    CString::from_vec_with_nul(v).ok()
}

/// The generic FMI 2.0 functions: [`fmi2_exports!`](crate::fmi2_exports) forwards to these.
pub mod imp {
    #![allow(clippy::missing_safety_doc)]
    use super::*;

    // ================================================================= functions without an instance

    pub fn fmi2GetTypesPlatform() -> *const c_char {
        c"default".as_ptr()
    }

    pub fn fmi2GetVersion() -> *const c_char {
        c"2.0".as_ptr()
    }

    pub unsafe fn fmi2Instantiate<I: Fmi2Instance>(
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
                    redirect: Mutex::new(None),
                })
            });
            let instance = I::instantiate(
                name_text.as_deref(),
                fmuType,
                guid.as_deref(),
                resources.as_deref(),
                loggingOn != fmi2False,
                log.clone()
                    .map(|l| Box::new(SharedLogger(l)) as Box<dyn Logger>),
            )?;
            let comp = Box::new(Component {
                magic: I::MAGIC,
                owner: AtomicU64::new(0),
                log,
                inner: UnsafeCell::new(Inner {
                    instance,
                    states: StateTable::new(),
                }),
            });
            Some(Box::into_raw(comp) as fmi2Component)
        }));
        result.ok().flatten().unwrap_or(ptr::null_mut())
    }

    pub unsafe fn fmi2FreeInstance<I: Fmi2Instance>(c: fmi2Component) {
        // SAFETY: `c` is NULL or a live component (standard contract); after this call it is dangling and the
        // importer must not use it.
        let Ok(locked) = (unsafe { enter::<I>(c, "fmi2FreeInstance") }) else {
            // Not a component, or in a call on another thread: then it is not freed (the refusal is logged).
            return;
        };
        // The lock is never released: the memory goes away. The shared reference is not used after this.
        std::mem::forget(locked);
        let p = c as *mut Component<I>;
        // SAFETY: `p` is the pointer `Box::into_raw` returned in fmi2Instantiate, we hold the lock and no
        // reference into the component is alive; zeroing the magic makes a later use of the dangling pointer more
        // likely to be refused (it is still the caller's error).
        unsafe { ptr::write(ptr::addr_of_mut!((*p).magic), 0) };
        // SAFETY: created by `Box::into_raw` in fmi2Instantiate and freed only here.
        let boxed = unsafe { Box::from_raw(p) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
    }

    // ================================================================= common functions

    pub unsafe fn fmi2SetDebugLogging<I: Fmi2Instance>(
        c: fmi2Component,
        loggingOn: fmi2Boolean,
        nCategories: usize,
        categories: *const fmi2String,
    ) -> fmi2Status {
        // SAFETY: standard contract for `c`, and `categories` has `nCategories` NUL-terminated strings.
        unsafe {
            guard_call::<I>(c, "fmi2SetDebugLogging", |call| {
                let on = loggingOn != fmi2False;
                if nCategories == 0 {
                    return call.i.set_debug_logging(on, Ok(&[]));
                }
                if categories.is_null() {
                    return call.i.set_debug_logging(on, Err(NullArg("categories[]")));
                }
                if !categories.is_aligned() {
                    let why = call.refuse_arg("argument categories[] is misaligned".into());
                    return call.i.set_debug_logging(on, why);
                }
                let mut cats: Vec<Option<String>> = Vec::new();
                if cats.try_reserve_exact(nCategories).is_err() {
                    let why = call.refuse_arg(format!(
                        "out of memory: cannot copy {nCategories} log categories"
                    ));
                    return call.i.set_debug_logging(on, why);
                }
                for k in 0..nCategories {
                    // SAFETY: `categories` has `nCategories` initialised pointers by the contract.
                    let p = ptr::read(categories.add(k));
                    // SAFETY: NULL or NUL-terminated by the contract.
                    cats.push(c_str(p).map(|s| echoed(s.to_bytes(), MAX_ECHOED_STRING)));
                }
                call.i.set_debug_logging(on, Ok(&cats))
            })
        }
    }

    pub unsafe fn fmi2SetupExperiment<I: Fmi2Instance>(
        c: fmi2Component,
        toleranceDefined: fmi2Boolean,
        tolerance: fmi2Real,
        startTime: fmi2Real,
        stopTimeDefined: fmi2Boolean,
        stopTime: fmi2Real,
    ) -> fmi2Status {
        // SAFETY: standard contract for `c`.
        unsafe {
            guard_call::<I>(c, "fmi2SetupExperiment", |call| {
                call.i.setup_experiment(
                    toleranceDefined != fmi2False,
                    tolerance,
                    startTime,
                    stopTimeDefined != fmi2False,
                    stopTime,
                )
            })
        }
    }

    pub unsafe fn fmi2EnterInitializationMode<I: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
        // SAFETY: standard contract for `c`.
        unsafe {
            guard_call::<I>(c, "fmi2EnterInitializationMode", |call| {
                call.i.enter_initialization_mode()
            })
        }
    }

    pub unsafe fn fmi2ExitInitializationMode<I: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
        // SAFETY: standard contract for `c`.
        unsafe {
            guard_call::<I>(c, "fmi2ExitInitializationMode", |call| {
                call.i.exit_initialization_mode()
            })
        }
    }

    pub unsafe fn fmi2Terminate<I: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
        // SAFETY: standard contract for `c`.
        unsafe { guard_call::<I>(c, "fmi2Terminate", |call| call.i.terminate()) }
    }

    pub unsafe fn fmi2Reset<I: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
        // SAFETY: standard contract for `c`.
        unsafe { guard_call::<I>(c, "fmi2Reset", |call| call.i.reset()) }
    }

    pub unsafe fn fmi2GetReal<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Real,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
        unsafe {
            guard_call::<I>(c, "fmi2GetReal", |call| {
                get_chunked::<f64, (), I>(call, vr, None, nvr, value, true, |i, v, _, o| {
                    i.get_real(v, o)
                })
            })
        }
    }

    pub unsafe fn fmi2GetInteger<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Integer,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
        unsafe {
            guard_call::<I>(c, "fmi2GetInteger", |call| {
                get_chunked::<i32, (), I>(call, vr, None, nvr, value, true, |i, v, _, o| {
                    i.get_integer(v, o)
                })
            })
        }
    }

    pub unsafe fn fmi2GetBoolean<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Boolean,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
        unsafe {
            guard_call::<I>(c, "fmi2GetBoolean", |call| {
                get_chunked::<i32, (), I>(call, vr, None, nvr, value, true, |i, v, _, o| {
                    i.get_boolean(v, o)
                })
            })
        }
    }

    pub unsafe fn fmi2GetString<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2String,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements. The FMU has no String
        // variables: nothing is ever written to `value` (a zero-sized buffer stands for it).
        unsafe {
            guard_call::<I>(c, "fmi2GetString", |call| {
                get_chunked::<(), (), I>(
                    call,
                    vr,
                    None,
                    nvr,
                    value.cast::<()>(),
                    false,
                    |i, v, _, o| i.get_string(v, o),
                )
            })
        }
    }

    /// An [`Instance`] set function.
    type SetFn<I, T> = fn(&mut I, Arg<&[u32]>, Arg<&[T]>) -> Status;

    /// The set functions: the whole arrays as slices (a set is validated as a whole and commits all or nothing).
    ///
    /// # Safety
    /// Non-NULL arrays have `nvr` initialised elements.
    unsafe fn set_values<T: Copy, I: Fmi2Instance>(
        c: fmi2Component,
        func: &'static str,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const T,
        f: SetFn<I, T>,
    ) -> fmi2Status {
        // SAFETY: forwarded contract.
        unsafe {
            guard_call::<I>(c, func, |call| {
                let v = slice(call, vr, nvr, "vr[]");
                let x = slice(call, value, nvr, "value[]");
                f(call.i, v, x)
            })
        }
    }

    pub unsafe fn fmi2SetReal<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Real,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
        unsafe { set_values(c, "fmi2SetReal", vr, nvr, value, I::set_real) }
    }

    pub unsafe fn fmi2SetInteger<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Integer,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
        unsafe { set_values(c, "fmi2SetInteger", vr, nvr, value, I::set_integer) }
    }

    pub unsafe fn fmi2SetBoolean<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Boolean,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements.
        unsafe { set_values(c, "fmi2SetBoolean", vr, nvr, value, I::set_boolean) }
    }

    pub unsafe fn fmi2SetString<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2String,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr` and `value` have `nvr` elements (the strings are not read:
        // the FMU has no String variables).
        unsafe {
            set_values(c, "fmi2SetString", vr, nvr, value, |i: &mut I, v, x| {
                i.set_string(v, x)
            })
        }
    }

    // ================================================================= FMU states

    /// Reads the host's `*FMUstate`.
    ///
    /// # Safety
    /// `p` is non-NULL, aligned and points to an initialised handle (NULL or one this FMU returned), as the
    /// standard requires of fmi2GetFMUstate and fmi2FreeFMUstate.
    unsafe fn read_handle(p: *mut fmi2FMUstate) -> fmi2FMUstate {
        // SAFETY: by the contract. A pointer value is only compared and decoded, never dereferenced.
        unsafe { ptr::read(p) }
    }

    pub unsafe fn fmi2GetFMUstate<I: Fmi2Instance>(
        c: fmi2Component,
        FMUstate: *mut fmi2FMUstate,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `FMUstate` is NULL or points to a writable, initialised handle.
        unsafe {
            guard_call::<I>(c, "fmi2GetFMUstate", |call| {
                if FMUstate.is_null() {
                    return call.i.get_fmu_state(Err(NullArg("FMUstate")));
                }
                if !FMUstate.is_aligned() {
                    let why = call.refuse_arg("argument FMUstate is misaligned".into());
                    return call.i.get_fmu_state(why);
                }
                let h = read_handle(FMUstate);
                if !h.is_null() {
                    // Overwrite an existing state (or refuse a handle that is none).
                    let (mut inner, _) = call.state(h);
                    return call.i.get_fmu_state(Ok(&mut inner));
                }
                let slot = match call.states.reserve() {
                    Ok(s) => s,
                    Err(why) => {
                        let why = call.refuse_arg(why);
                        return call.i.get_fmu_state(why);
                    }
                };
                let mut inner: StateHandle = ptr::null_mut();
                let st = call.i.get_fmu_state(Ok(&mut inner));
                if st <= Status::Warning && !inner.is_null() {
                    let handle = call.states.fill(slot, inner);
                    put(FMUstate, handle);
                }
                st
            })
        }
    }

    pub unsafe fn fmi2SetFMUstate<I: Fmi2Instance>(
        c: fmi2Component,
        FMUstate: fmi2FMUstate,
    ) -> fmi2Status {
        // SAFETY: standard contract for `c`; the handle is only looked up, never dereferenced.
        unsafe {
            guard_call::<I>(c, "fmi2SetFMUstate", |call| {
                let (inner, _) = call.state(FMUstate);
                call.i.set_fmu_state(inner)
            })
        }
    }

    pub unsafe fn fmi2FreeFMUstate<I: Fmi2Instance>(
        c: fmi2Component,
        FMUstate: *mut fmi2FMUstate,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `FMUstate` is NULL or points to a writable, initialised handle.
        unsafe {
            guard_call::<I>(c, "fmi2FreeFMUstate", |call| {
                if FMUstate.is_null() {
                    return call.i.free_fmu_state(Err(NullArg("FMUstate")));
                }
                if !FMUstate.is_aligned() {
                    let why = call.refuse_arg("argument FMUstate is misaligned".into());
                    return call.i.free_fmu_state(why);
                }
                let h = read_handle(FMUstate);
                let (mut inner, slot) = call.state(h);
                let st = call.i.free_fmu_state(Ok(&mut inner));
                if st <= Status::Warning {
                    if let Some(slot) = slot {
                        call.states.release(slot);
                    }
                    if !h.is_null() {
                        put(FMUstate, ptr::null_mut());
                    }
                }
                st
            })
        }
    }

    pub unsafe fn fmi2SerializedFMUstateSize<I: Fmi2Instance>(
        c: fmi2Component,
        FMUstate: fmi2FMUstate,
        size: *mut usize,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `size` is NULL or writable; the handle is only looked up.
        unsafe {
            guard_call::<I>(c, "fmi2SerializedFMUstateSize", |call| {
                let (inner, _) = call.state(FMUstate);
                with_out(call, size, "size", 0usize, |i, s| {
                    i.serialized_fmu_state_size(inner, s)
                })
            })
        }
    }

    pub unsafe fn fmi2SerializeFMUstate<I: Fmi2Instance>(
        c: fmi2Component,
        FMUstate: fmi2FMUstate,
        serializedState: *mut fmi2Byte,
        size: usize,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `serializedState` has `size` writable bytes (maybe
        // uninitialised: they are only written, with `copy_nonoverlapping`, never read or borrowed).
        unsafe {
            guard_call::<I>(c, "fmi2SerializeFMUstate", |call| {
                let (inner, _) = call.state(FMUstate);
                if size == 0 {
                    return call.i.serialize_fmu_state(inner, Ok(&mut []));
                }
                if serializedState.is_null() {
                    return call
                        .i
                        .serialize_fmu_state(inner, Err(NullArg("serializedState[]")));
                }
                if size > MAX_SERIALIZED_STATE {
                    // Certainly the wrong size: the instance reports it for an empty buffer, rewritten to say `size`.
                    // (Only for a live handle: otherwise the instance reports the handle first.)
                    if let (Some(l), Lookup::Live(_)) = (call.log, call.states.lookup(FMUstate)) {
                        l.set_redirect("size 0 is not".into(), format!("size {size} is not"));
                    }
                    return call.i.serialize_fmu_state(inner, Ok(&mut []));
                }
                let mut buffer: Vec<u8> = Vec::new();
                if buffer.try_reserve_exact(size).is_err() {
                    let why = call.refuse_arg(format!(
                    "out of memory: cannot allocate a copy of the {size}-byte serializedState[]"
                ));
                    return call.i.serialize_fmu_state(inner, why);
                }
                buffer.resize(size, 0);
                let st = call.i.serialize_fmu_state(inner, Ok(&mut buffer));
                if st <= Status::Warning {
                    // SAFETY: the host's buffer has `size` writable bytes by the contract; ours has `size` bytes;
                    // they cannot overlap (ours is a fresh allocation).
                    ptr::copy_nonoverlapping(buffer.as_ptr(), serializedState.cast::<u8>(), size);
                }
                st
            })
        }
    }

    pub unsafe fn fmi2DeSerializeFMUstate<I: Fmi2Instance>(
        c: fmi2Component,
        serializedState: *const fmi2Byte,
        size: usize,
        FMUstate: *mut fmi2FMUstate,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `serializedState` has `size` initialised bytes, `FMUstate` is
        // NULL or writable (it is only written).
        unsafe {
            guard_call::<I>(c, "fmi2DeSerializeFMUstate", |call| {
                let bytes = slice(
                    call,
                    serializedState.cast::<u8>(),
                    size,
                    "serializedState[]",
                );
                if FMUstate.is_null() {
                    return call
                        .i
                        .deserialize_fmu_state(bytes, Err(NullArg("FMUstate")));
                }
                if !FMUstate.is_aligned() {
                    let why = call.refuse_arg("argument FMUstate is misaligned".into());
                    return call.i.deserialize_fmu_state(bytes, why);
                }
                let slot = match call.states.reserve() {
                    Ok(s) => s,
                    Err(why) => {
                        let why = call.refuse_arg(why);
                        return call.i.deserialize_fmu_state(bytes, why);
                    }
                };
                let mut inner: StateHandle = ptr::null_mut();
                let st = call.i.deserialize_fmu_state(bytes, Ok(&mut inner));
                if st <= Status::Warning && !inner.is_null() {
                    let handle = call.states.fill(slot, inner);
                    put(FMUstate, handle);
                }
                st
            })
        }
    }

    pub unsafe fn fmi2GetDirectionalDerivative<I: Fmi2Instance>(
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
            guard_call::<I>(c, "fmi2GetDirectionalDerivative", |call| {
                call.i.get_directional_derivative()
            })
        }
    }

    // ================================================================= Co-Simulation functions

    pub unsafe fn fmi2SetRealInputDerivatives<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        order: *const fmi2Integer,
        value: *const fmi2Real,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr`, `order` and `value` have `nvr` elements.
        unsafe {
            guard_call::<I>(c, "fmi2SetRealInputDerivatives", |call| {
                let v = slice(call, vr, nvr, "vr[]");
                let o = slice(call, order, nvr, "order[]");
                let x = slice(call, value, nvr, "value[]");
                call.i.set_real_input_derivatives(v, o, x)
            })
        }
    }

    pub unsafe fn fmi2GetRealOutputDerivatives<I: Fmi2Instance>(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        order: *const fmi2Integer,
        value: *mut fmi2Real,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `vr`, `order` and `value` have `nvr` elements.
        unsafe {
            guard_call::<I>(c, "fmi2GetRealOutputDerivatives", |call| {
                get_chunked::<f64, c_int, I>(
                    call,
                    vr,
                    Some((order, "order[]")),
                    nvr,
                    value,
                    true,
                    |i, v, o, x| i.get_real_output_derivatives(v, o.expect("order given"), x),
                )
            })
        }
    }

    pub unsafe fn fmi2DoStep<I: Fmi2Instance>(
        c: fmi2Component,
        currentCommunicationPoint: fmi2Real,
        communicationStepSize: fmi2Real,
        noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    ) -> fmi2Status {
        // SAFETY: standard contract for `c`.
        unsafe {
            guard_call::<I>(c, "fmi2DoStep", |call| {
                call.i.do_step(
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint != fmi2False,
                )
            })
        }
    }

    pub unsafe fn fmi2CancelStep<I: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
        // SAFETY: standard contract for `c`.
        unsafe { guard_call::<I>(c, "fmi2CancelStep", |call| call.i.cancel_step()) }
    }

    pub unsafe fn fmi2GetStatus<I: Fmi2Instance>(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2Status,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `value` is NULL or writable (an int: no validity invariant).
        unsafe {
            guard_call::<I>(c, "fmi2GetStatus", |call| {
                let mut local = Status::Ok;
                let arg = out_ptr(value, "value").map(|_| &mut local);
                let st = call.i.get_status(s, arg);
                if st <= Status::Warning && !value.is_null() {
                    put(value, local.into());
                }
                st
            })
        }
    }

    pub unsafe fn fmi2GetRealStatus<I: Fmi2Instance>(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2Real,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
        unsafe {
            guard_call::<I>(c, "fmi2GetRealStatus", |call| {
                with_out(call, value, "value", 0.0, |i, v| i.get_real_status(s, v))
            })
        }
    }

    pub unsafe fn fmi2GetIntegerStatus<I: Fmi2Instance>(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2Integer,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
        unsafe {
            guard_call::<I>(c, "fmi2GetIntegerStatus", |call| {
                with_out(call, value, "value", 0, |i, v| i.get_integer_status(s, v))
            })
        }
    }

    pub unsafe fn fmi2GetBooleanStatus<I: Fmi2Instance>(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2Boolean,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `value` is NULL or writable.
        unsafe {
            guard_call::<I>(c, "fmi2GetBooleanStatus", |call| {
                with_out(call, value, "value", 0, |i, v| i.get_boolean_status(s, v))
            })
        }
    }

    pub unsafe fn fmi2GetStringStatus<I: Fmi2Instance>(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2String,
    ) -> fmi2Status {
        // SAFETY: standard contract: `c` is live, `value` is NULL or writable. Nothing is ever written to it (no
        // string status exists): a zero-sized local stands for it.
        unsafe {
            guard_call::<I>(c, "fmi2GetStringStatus", |call| {
                let mut local = ();
                let arg = out_ptr(value, "value").map(|_| &mut local);
                call.i.get_string_status(s, arg)
            })
        }
    }
}

/// Live FMU states of the instance behind `c` as the handle table counts them (for tests), `None` for a
/// pointer that is no component or one busy in a call.
///
/// # Safety
/// As for the exported functions.
pub unsafe fn live_fmu_states_of<I: Fmi2Instance>(c: fmi2Component) -> Option<usize> {
    // SAFETY: forwarded contract.
    let mut locked = unsafe { enter::<I>(c, "live_fmu_states") }.ok()?;
    let (inner, _) = locked.parts();
    Some(inner.states.live())
}

/// [`live_fmu_states_of`] for PoleVault's [`Instance`].
///
/// # Safety
/// As for the exported functions.
#[cfg(feature = "fmi2-exports")]
pub unsafe fn live_fmu_states(c: fmi2Component) -> Option<usize> {
    // SAFETY: forwarded contract.
    unsafe { live_fmu_states_of::<Instance>(c) }
}

/// The 34 exported functions of FMI 2.0 Co-Simulation for the instance type `$instance` (an
/// [`Fmi2Instance`]): thin `extern "C"` forwarders to the generic functions of [`imp`], which hold all the
/// code. Invoke it once, at the root of exactly one cdylib per model (`polevault::fmi2_exports!(MyInstance);`);
/// a library that links two invocations fails to link (duplicate symbols), which is what the standard wants.
#[macro_export]
macro_rules! fmi2_exports {
    ($instance:ty) => {
        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::fmi::ffi::imp::fmi2GetTypesPlatform()
        }
        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi::ffi::imp::fmi2GetVersion()
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::fmi::ffi::fmi2String,
            fmuType: $crate::fmi::ffi::fmi2Type,
            fmuGUID: $crate::fmi::ffi::fmi2String,
            fmuResourceLocation: $crate::fmi::ffi::fmi2String,
            functions: *const $crate::fmi::ffi::fmi2CallbackFunctions,
            _visible: $crate::fmi::ffi::fmi2Boolean,
            loggingOn: $crate::fmi::ffi::fmi2Boolean,
        ) -> $crate::fmi::ffi::fmi2Component {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2Instantiate::<$instance>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    fmuResourceLocation,
                    functions,
                    _visible,
                    loggingOn,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::fmi::ffi::fmi2Component) {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2FreeInstance::<$instance>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::fmi::ffi::fmi2Component,
            loggingOn: $crate::fmi::ffi::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::fmi::ffi::fmi2String,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2SetDebugLogging::<$instance>(
                    c,
                    loggingOn,
                    nCategories,
                    categories,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::fmi::ffi::fmi2Component,
            toleranceDefined: $crate::fmi::ffi::fmi2Boolean,
            tolerance: $crate::fmi::ffi::fmi2Real,
            startTime: $crate::fmi::ffi::fmi2Real,
            stopTimeDefined: $crate::fmi::ffi::fmi2Boolean,
            stopTime: $crate::fmi::ffi::fmi2Real,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2SetupExperiment::<$instance>(
                    c,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::fmi::ffi::fmi2Component,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2EnterInitializationMode::<$instance>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::fmi::ffi::fmi2Component,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2ExitInitializationMode::<$instance>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::fmi::ffi::fmi2Component,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2Terminate::<$instance>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::fmi::ffi::fmi2Component,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2Reset::<$instance>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi::ffi::fmi2Real,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetReal::<$instance>(c, vr, nvr, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi::ffi::fmi2Integer,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetInteger::<$instance>(c, vr, nvr, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi::ffi::fmi2Boolean,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetBoolean::<$instance>(c, vr, nvr, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi::ffi::fmi2String,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetString::<$instance>(c, vr, nvr, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi::ffi::fmi2Real,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2SetReal::<$instance>(c, vr, nvr, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi::ffi::fmi2Integer,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2SetInteger::<$instance>(c, vr, nvr, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi::ffi::fmi2Boolean,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2SetBoolean::<$instance>(c, vr, nvr, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi::ffi::fmi2String,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2SetString::<$instance>(c, vr, nvr, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::fmi::ffi::fmi2Component,
            FMUstate: *mut $crate::fmi::ffi::fmi2FMUstate,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetFMUstate::<$instance>(c, FMUstate) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::fmi::ffi::fmi2Component,
            FMUstate: $crate::fmi::ffi::fmi2FMUstate,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2SetFMUstate::<$instance>(c, FMUstate) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::fmi::ffi::fmi2Component,
            FMUstate: *mut $crate::fmi::ffi::fmi2FMUstate,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2FreeFMUstate::<$instance>(c, FMUstate) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::fmi::ffi::fmi2Component,
            FMUstate: $crate::fmi::ffi::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2SerializedFMUstateSize::<$instance>(c, FMUstate, size)
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::fmi::ffi::fmi2Component,
            FMUstate: $crate::fmi::ffi::fmi2FMUstate,
            serializedState: *mut $crate::fmi::ffi::fmi2Byte,
            size: usize,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2SerializeFMUstate::<$instance>(
                    c,
                    FMUstate,
                    serializedState,
                    size,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::fmi::ffi::fmi2Component,
            serializedState: *const $crate::fmi::ffi::fmi2Byte,
            size: usize,
            FMUstate: *mut $crate::fmi::ffi::fmi2FMUstate,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2DeSerializeFMUstate::<$instance>(
                    c,
                    serializedState,
                    size,
                    FMUstate,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::fmi::ffi::fmi2Component,
            _vUnknown_ref: *const $crate::fmi::ffi::fmi2ValueReference,
            _nUnknown: usize,
            _vKnown_ref: *const $crate::fmi::ffi::fmi2ValueReference,
            _nKnown: usize,
            _dvKnown: *const $crate::fmi::ffi::fmi2Real,
            _dvUnknown: *mut $crate::fmi::ffi::fmi2Real,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2GetDirectionalDerivative::<$instance>(
                    c,
                    _vUnknown_ref,
                    _nUnknown,
                    _vKnown_ref,
                    _nKnown,
                    _dvKnown,
                    _dvUnknown,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::fmi::ffi::fmi2Integer,
            value: *const $crate::fmi::ffi::fmi2Real,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2SetRealInputDerivatives::<$instance>(
                    c, vr, nvr, order, value,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::fmi::ffi::fmi2Component,
            vr: *const $crate::fmi::ffi::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::fmi::ffi::fmi2Integer,
            value: *mut $crate::fmi::ffi::fmi2Real,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2GetRealOutputDerivatives::<$instance>(
                    c, vr, nvr, order, value,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::fmi::ffi::fmi2Component,
            currentCommunicationPoint: $crate::fmi::ffi::fmi2Real,
            communicationStepSize: $crate::fmi::ffi::fmi2Real,
            noSetFMUStatePriorToCurrentPoint: $crate::fmi::ffi::fmi2Boolean,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe {
                $crate::fmi::ffi::imp::fmi2DoStep::<$instance>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint,
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::fmi::ffi::fmi2Component,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2CancelStep::<$instance>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::fmi::ffi::fmi2Component,
            s: $crate::fmi::ffi::fmi2StatusKind,
            value: *mut $crate::fmi::ffi::fmi2Status,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetStatus::<$instance>(c, s, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::fmi::ffi::fmi2Component,
            s: $crate::fmi::ffi::fmi2StatusKind,
            value: *mut $crate::fmi::ffi::fmi2Real,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetRealStatus::<$instance>(c, s, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::fmi::ffi::fmi2Component,
            s: $crate::fmi::ffi::fmi2StatusKind,
            value: *mut $crate::fmi::ffi::fmi2Integer,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetIntegerStatus::<$instance>(c, s, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::fmi::ffi::fmi2Component,
            s: $crate::fmi::ffi::fmi2StatusKind,
            value: *mut $crate::fmi::ffi::fmi2Boolean,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetBooleanStatus::<$instance>(c, s, value) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::fmi::ffi::fmi2Component,
            s: $crate::fmi::ffi::fmi2StatusKind,
            value: *mut $crate::fmi::ffi::fmi2String,
        ) -> $crate::fmi::ffi::fmi2Status {
            // SAFETY: the caller's contract is the one of the generic function (FMI 2.0, section 2.1).
            unsafe { $crate::fmi::ffi::imp::fmi2GetStringStatus::<$instance>(c, s, value) }
        }
    };
}

/// Whether this library exports PoleVault.fmu's functions (feature `fmi2-exports`): a cdylib of another model
/// linking it must see `false`.
pub const POLEVAULT_EXPORTS: bool = cfg!(feature = "fmi2-exports");

#[cfg(feature = "fmi2-exports")]
crate::fmi2_exports!(crate::fmi::Instance);
