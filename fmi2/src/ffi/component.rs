//! The component behind an fmi2Component: its magic (checked through a raw pointer before anything else),
//! the per-instance lock (a call that arrives while the instance is in another call is refused, never
//! blocked), and THE panic boundary every call with an instance runs in.

use std::cell::UnsafeCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use super::handles::StateTable;
use super::logger::CLogger;
use super::{fmi2Component, fmi2Error, fmi2Status};
use crate::model::CoSimModel;
use crate::slave::{Slave, Snapshot};
use crate::status::Status;

/// What a component pointer points to. `magic` comes first and is read through a raw pointer before anything
/// else; the rest is reached through `&Component` only after the check and, for the mutable parts, through
/// the lock.
#[repr(C)]
pub(crate) struct Component<M: CoSimModel> {
    magic: u64,
    /// 0 while no call is in progress, else the token of the thread in the call.
    owner: AtomicU64,
    log: Option<Arc<CLogger>>,
    inner: UnsafeCell<Inner<M>>,
}

/// The instance and its FMU states: what a call works on.
pub(crate) struct Inner<M: CoSimModel> {
    pub(crate) slave: Slave<M>,
    pub(crate) states: StateTable<Snapshot<M>>,
}

static NEXT_THREAD: AtomicU64 = AtomicU64::new(1);
thread_local! {
    static THREAD: u64 = NEXT_THREAD.fetch_add(1, Ordering::Relaxed);
}

fn thread_token() -> u64 {
    THREAD.with(|t| *t)
}

/// A call in progress on a component: the lock, released on drop.
struct Locked<'a, M: CoSimModel> {
    comp: &'a Component<M>,
}

impl<M: CoSimModel> Drop for Locked<'_, M> {
    fn drop(&mut self) {
        self.comp.owner.store(0, Ordering::Release);
    }
}

impl<M: CoSimModel> Locked<'_, M> {
    fn parts(&mut self) -> (&mut Inner<M>, Option<&CLogger>) {
        // SAFETY: this `Locked` holds the component's lock, so no other reference to `inner` exists; the
        // borrow is tied to `self`.
        let inner = unsafe { &mut *self.comp.inner.get() };
        (inner, self.comp.log.as_deref())
    }
}

/// Why a component pointer was not entered.
pub(crate) enum Refused {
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
unsafe fn enter<'a, M: CoSimModel>(c: fmi2Component, func: &str) -> Result<Locked<'a, M>, Refused> {
    let p = c as *const Component<M>;
    if p.is_null() || !p.is_aligned() {
        return Err(Refused::NotAComponent);
    }
    // SAFETY: non-NULL, aligned, readable by the contract; `magic` is a plain integer (every bit pattern is
    // valid) and is written only by fmi2FreeInstance, under the lock, just before the memory is freed. No
    // reference to the component is formed before the magic matches.
    let magic = unsafe { ptr::read(ptr::addr_of!((*p).magic)) };
    if magic != M::MAGIC {
        return Err(Refused::NotAComponent);
    }
    // SAFETY: the magic says this is a live `Component` from fmi2Instantiate. A shared reference is sound
    // while other threads use it too: everything mutable in it is atomic or behind `UnsafeCell` + lock.
    let comp: &'a Component<M> = unsafe { &*p };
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

impl<M: CoSimModel> Component<M> {
    /// A new component (fmi2Instantiate).
    pub(crate) fn new(slave: Slave<M>, log: Option<Arc<CLogger>>) -> Self {
        Component {
            magic: M::MAGIC,
            owner: AtomicU64::new(0),
            log,
            inner: UnsafeCell::new(Inner {
                slave,
                states: StateTable::new(),
            }),
        }
    }
}

/// THE panic boundary: runs `f` on the instance behind `c` under its lock. A NULL or foreign component gives
/// fmi2Error (there is no logger to tell); a busy one fmi2Error with a message; a panic in `f` is logged,
/// makes the instance fatal and gives fmi2Fatal.
///
/// # Safety
/// As for [`enter`].
pub(crate) unsafe fn guard_call<M: CoSimModel>(
    c: fmi2Component,
    func: &'static str,
    f: impl FnOnce(&mut Inner<M>) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded contract of this function.
    let mut locked = match unsafe { enter::<M>(c, func) } {
        Ok(l) => l,
        Err(_) => return fmi2Error,
    };
    let (inner, _) = locked.parts();
    let status = catch_unwind(AssertUnwindSafe(|| f(inner)));
    let status = match status {
        Ok(status) => status,
        Err(payload) => {
            let msg = panic_message(&*payload);
            // Dropping a payload can itself panic; keep that inside too.
            let _ = catch_unwind(AssertUnwindSafe(move || drop(payload)));
            let _ = catch_unwind(AssertUnwindSafe(|| inner.slave.enter_fatal(func, &msg)));
            Status::Fatal
        }
    };
    status.into()
}

/// The panic boundary for a closure on the instance alone (open to tests): see [`guard_call`]. A returned int
/// that is no fmi2Status counts as fmi2Error.
///
/// # Safety
/// As for [`enter`].
pub unsafe fn guard<M: CoSimModel>(
    c: fmi2Component,
    func: &'static str,
    f: impl FnOnce(&mut Slave<M>) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard_call::<M>(c, func, |inner| {
            f(&mut inner.slave).status().unwrap_or(Status::Error)
        })
    }
}

/// Live FMU states of the instance behind `c` as the handle table counts them (for tests), `None` for a
/// pointer that is no component or one busy in a call.
///
/// # Safety
/// As for the exported functions.
pub unsafe fn live_fmu_states<M: CoSimModel>(c: fmi2Component) -> Option<usize> {
    // SAFETY: forwarded contract.
    let mut locked = unsafe { enter::<M>(c, "live_fmu_states") }.ok()?;
    let (inner, _) = locked.parts();
    Some(inner.states.live())
}

/// Frees the component behind `c` (fmi2FreeInstance); not a component, or one in a call on another thread:
/// nothing happens (the refusal is logged).
///
/// # Safety
/// `c` is NULL or a live component; after this call it is dangling and must not be used.
pub(crate) unsafe fn free<M: CoSimModel>(c: fmi2Component) {
    // SAFETY: `c` is NULL or a live component (standard contract).
    let Ok(locked) = (unsafe { enter::<M>(c, "fmi2FreeInstance") }) else {
        return;
    };
    // The lock is never released: the memory goes away. The shared reference is not used after this.
    std::mem::forget(locked);
    let p = c as *mut Component<M>;
    // SAFETY: `p` is the pointer `Box::into_raw` returned in fmi2Instantiate, we hold the lock and no
    // reference into the component is alive; zeroing the magic makes a later use of the dangling pointer more
    // likely to be refused (it is still the caller's error).
    unsafe { ptr::write(ptr::addr_of_mut!((*p).magic), 0) };
    // SAFETY: created by `Box::into_raw` in fmi2Instantiate and freed only here.
    let boxed = unsafe { Box::from_raw(p) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}
