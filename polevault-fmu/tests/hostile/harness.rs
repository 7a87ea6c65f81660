//! Shared by the hostile suites: an instance driven through the exported C functions, a recording
//! logger, a seeded generator, a watchdog and the serialized-state layout of `src/fmi/state.rs`.
#![allow(dead_code)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::mpsc;
use std::sync::Mutex;
use std::time::{Duration, Instant};

pub use fmi2::ffi::*;
pub use polevault_fmu::*;
pub use polevault_fmu::{by_name, GUID};

pub type Status = fmi2Status;

#[derive(Clone, Debug)]
pub struct Msg {
    pub status: fmi2Status,
    pub category: String,
    pub text: String,
    pub thread: std::thread::ThreadId,
}

/// Called after each message is recorded (a test's hook to act while the FMU is inside a call).
pub type Hook = Box<dyn FnMut(&Msg) + Send>;

#[derive(Default)]
pub struct Sink {
    pub msgs: Mutex<Vec<Msg>>,
    pub hook: Mutex<Option<Hook>>,
}

/// The FMU calls the logger with a complete message as the format ('%' doubled) and no variadic arguments, so
/// a function with the five fixed parameters receives everything.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    // SAFETY: env is the &Sink the test passed to fmi2Instantiate; the strings are valid C strings.
    let (sink, category, message) = unsafe {
        (
            &*(env as *const Sink),
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    let m = Msg {
        status,
        category,
        text: message.replace("%%", "%"),
        thread: std::thread::current().id(),
    };
    sink.msgs.lock().unwrap().push(m.clone());
    let hook = sink.hook.lock().unwrap().take();
    if let Some(mut h) = hook {
        h(&m);
        let mut slot = sink.hook.lock().unwrap();
        if slot.is_none() {
            *slot = Some(h);
        }
    }
}

type Fixed =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);

/// The callbacks. Under Miri there is no logger: calling a fixed-parameter function through the variadic
/// pointer type is an ABI mismatch Miri refuses (it is what every C host does, and fine on the real ABI).
pub fn callbacks(sink: &Sink) -> fmi2CallbackFunctions {
    #[cfg(not(miri))]
    // SAFETY: the FMU never passes variadic arguments (see `record`), so the fixed-parameter function is
    // called with exactly the arguments it declares.
    let logger = Some(unsafe { std::mem::transmute::<Fixed, LoggerFnPublic>(record as Fixed) });
    #[cfg(miri)]
    let logger = {
        let _ = record as Fixed;
        None
    };
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink as *const Sink as *mut c_void,
    }
}

type LoggerFnPublic = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

pub const CO_SIMULATION: c_int = 1;

pub struct Fmu {
    pub c: fmi2Component,
    pub sink: Box<Sink>,
    _functions: Box<fmi2CallbackFunctions>,
}

// SAFETY: the tests hand an instance to another thread on purpose (that is what they test); the component
// pointer is only used through the exported functions, which lock.
unsafe impl Send for Fmu {}
// SAFETY: as for Send.
unsafe impl Sync for Fmu {}

impl Fmu {
    pub fn try_new(name: &str, logging_on: bool) -> Option<Fmu> {
        let sink = Box::<Sink>::default();
        let functions = Box::new(callbacks(&sink));
        let name = CString::new(name).unwrap();
        let guid = CString::new(GUID).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance (freed in Drop first).
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                null(),
                &*functions,
                fmi2False,
                c_int::from(logging_on),
            )
        };
        (!c.is_null()).then_some(Fmu {
            c,
            sink,
            _functions: functions,
        })
    }

    pub fn new() -> Fmu {
        Self::try_new("hostile", false).expect("instantiate")
    }

    pub fn messages(&self) -> Vec<Msg> {
        self.sink.msgs.lock().unwrap().clone()
    }

    pub fn count(&self) -> usize {
        self.sink.msgs.lock().unwrap().len()
    }

    pub fn last(&self) -> String {
        self.messages()
            .last()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    pub fn clear(&self) {
        self.sink.msgs.lock().unwrap().clear();
    }

    pub fn set_hook(&self, h: Option<Hook>) {
        *self.sink.hook.lock().unwrap() = h;
    }

    pub fn setup(&self, start: f64) -> Status {
        // SAFETY: live component.
        unsafe { fmi2SetupExperiment(self.c, fmi2False, 0.0, start, fmi2False, 0.0) }
    }

    pub fn enter(&self) -> Status {
        // SAFETY: live component.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    pub fn exit(&self) -> Status {
        // SAFETY: live component.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// Instantiated → stepComplete at `start`.
    pub fn init_at(&self, start: f64) {
        assert_eq!(self.setup(start), Status::Ok, "{}", self.last());
        assert_eq!(self.enter(), Status::Ok, "{}", self.last());
        assert_eq!(self.exit(), Status::Ok, "{}", self.last());
    }

    pub fn init(&self) {
        self.init_at(0.0)
    }

    pub fn step(&self, t: f64, h: f64) -> Status {
        // SAFETY: live component.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    pub fn get_real(&self, vr: u32) -> (Status, f64) {
        let mut v = 0.0;
        // SAFETY: arrays of one element.
        let st = unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) };
        (st, v)
    }

    pub fn set_real(&self, vr: u32, x: f64) -> Status {
        // SAFETY: arrays of one element.
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }

    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: live component, writable handle.
        assert_eq!(
            unsafe { fmi2GetFMUstate(self.c, &mut s) },
            Status::Ok,
            "{}",
            self.last()
        );
        assert!(!s.is_null());
        s
    }

    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: live component, writable size, buffer of n bytes.
        unsafe {
            assert_eq!(fmi2SerializedFMUstateSize(self.c, s, &mut n), Status::Ok);
            let mut b = vec![0u8; n];
            assert_eq!(
                fmi2SerializeFMUstate(self.c, s, b.as_mut_ptr() as *mut c_char, n),
                Status::Ok
            );
            b
        }
    }

    pub fn deserialize(&self, b: &[u8]) -> (Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: buffer of b.len() bytes, writable handle.
        let st = unsafe {
            fmi2DeSerializeFMUstate(self.c, b.as_ptr() as *const c_char, b.len(), &mut s)
        };
        (st, s)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed exactly once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

pub fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

// ------------------------------------------------------------------------------------------ generator

/// xorshift64*: seeded, reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
    pub fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
}

// ------------------------------------------------------------------------------------------ watchdog

/// Runs `f` on its own thread; `Err` if it has not returned after `limit` (the thread is left behind: the
/// test fails anyway).
pub fn within<T: Send + 'static>(
    limit: Duration,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<(T, Duration), Duration> {
    let (tx, rx) = mpsc::channel();
    let t0 = Instant::now();
    std::thread::spawn(move || {
        let r = f();
        let _ = tx.send(r);
    });
    match rx.recv_timeout(limit) {
        Ok(r) => Ok((r, t0.elapsed())),
        Err(_) => Err(t0.elapsed()),
    }
}

/// A scale for time limits: valgrind and Miri are much slower than the real thing.
pub fn slowdown() -> u32 {
    std::env::var("HOSTILE_SLOWDOWN")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

// ------------------------------------------------------------------------------------------ state layout

pub fn fnv1a64(b: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &x in b {
        h ^= u64::from(x);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Offset of the payload in a serialized state: magic 8, version 4, GUID length 4, GUID, payload length 8,
/// checksum 8.
pub fn payload_offset() -> usize {
    8 + 4 + 4 + GUID.len() + 8 + 8
}

/// A serialized state with `payload` in place of its own, the length and the checksum made to match.
pub fn with_payload(b: &[u8], payload: &[u8]) -> Vec<u8> {
    let off = payload_offset();
    let mut out = b[..off].to_vec();
    let plen = off - 16;
    out[plen..plen + 8].copy_from_slice(&(payload.len() as u64).to_le_bytes());
    out[plen + 8..plen + 16].copy_from_slice(&fnv1a64(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

/// The positions of the 8-byte little-endian `x` in `b`.
pub fn find_f64(b: &[u8], x: f64) -> Vec<usize> {
    let pat = x.to_le_bytes();
    (0..b.len().saturating_sub(7))
        .filter(|&i| b[i..i + 8] == pat)
        .collect()
}
