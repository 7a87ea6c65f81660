//! The FMI 2.0 C ABI exercised from Rust through the rlib: what an importer written in Python cannot reach
//! (NULL pointers, foreign handles, the panic boundary) and the protocol itself.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmi2::ffi::*;
use polevault_fmu::*;
// fmi2Status is a C int at the ABI; its constants carry the names of the Rust enum.
use fmi2::ffi::fmi2Status as Status;
use polevault_fmu::{by_name, GUID, VARIABLES};

// ------------------------------------------------------------------------------------------ a recording logger

#[derive(Clone, Debug)]
struct Msg {
    status: Status,
    category: String,
    text: String,
}

#[derive(Default)]
struct Sink(Mutex<Vec<Msg>>);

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
    sink.0.lock().unwrap().push(Msg {
        status,
        category,
        text: message.replace("%%", "%"),
    });
}

type Fixed =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
type Variadic = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

fn callbacks(sink: &Sink) -> fmi2CallbackFunctions {
    // SAFETY: the FMU never passes variadic arguments (see `record`), so the fixed-parameter function is
    // called with exactly the arguments it declares.
    let logger = unsafe { std::mem::transmute::<Fixed, Variadic>(record as Fixed) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink as *const Sink as *mut c_void,
    }
}

// ------------------------------------------------------------------------------------------ an instance

const CO_SIMULATION: c_int = 1;

struct Fmu {
    c: fmi2Component,
    sink: Box<Sink>,
    _functions: Box<fmi2CallbackFunctions>,
}

impl Fmu {
    fn try_new(name: &str, guid: &str, fmu_type: c_int, logging_on: bool) -> Result<Fmu, Vec<Msg>> {
        let sink = Box::<Sink>::default();
        let functions = Box::new(callbacks(&sink));
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance (freed in Drop first).
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                null(),
                &*functions,
                fmi2False,
                c_int::from(logging_on),
            )
        };
        if c.is_null() {
            return Err(sink.0.lock().unwrap().clone());
        }
        Ok(Fmu {
            c,
            sink,
            _functions: functions,
        })
    }

    fn new() -> Fmu {
        Self::try_new("test", GUID, CO_SIMULATION, false).expect("instantiate")
    }

    fn messages(&self) -> Vec<Msg> {
        self.sink.0.lock().unwrap().clone()
    }

    fn last(&self) -> String {
        self.messages()
            .last()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    fn clear(&self) {
        self.sink.0.lock().unwrap().clear();
    }

    fn setup(&self) -> Status {
        // SAFETY: live component.
        unsafe { fmi2SetupExperiment(self.c, fmi2False, 0.0, 0.0, fmi2True, 10.0) }
    }

    fn enter(&self) -> Status {
        // SAFETY: live component.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    fn exit(&self) -> Status {
        // SAFETY: live component.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// Instantiated → stepComplete at t = 0.
    fn init(&self) {
        assert_eq!(self.setup(), Status::Ok);
        assert_eq!(self.enter(), Status::Ok);
        assert_eq!(self.exit(), Status::Ok, "{}", self.last());
    }

    fn step(&self, t: f64, h: f64) -> Status {
        // SAFETY: live component.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    fn get_reals(&self, vr: &[u32]) -> Vec<f64> {
        let mut v = vec![0.0; vr.len()];
        // SAFETY: arrays of nvr elements.
        let st = unsafe { fmi2GetReal(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        assert_eq!(st, Status::Ok, "{}", self.last());
        v
    }

    fn set_real(&self, vr: u32, x: f64) -> Status {
        // SAFETY: arrays of one element.
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }

    fn set_integer(&self, vr: u32, x: i32) -> Status {
        // SAFETY: arrays of one element.
        unsafe { fmi2SetInteger(self.c, &vr, 1, &x) }
    }

    fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: live component, writable handle.
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut s) }, Status::Ok);
        assert!(!s.is_null());
        s
    }

    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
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

    fn deserialize(&self, b: &[u8]) -> (Status, fmi2FMUstate) {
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

fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

fn all_output_vrs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == polevault_fmu::variables::Causality::Output)
        .filter(|v| v.ty == polevault_fmu::variables::VarType::Real)
        .map(|v| v.vr)
        .collect()
}

// ------------------------------------------------------------------------------------------ tests

#[test]
fn version_and_platform() {
    // SAFETY: static C strings.
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
            "default"
        );
    }
}

#[test]
fn instantiate_refuses_bad_arguments() {
    let e = Fmu::try_new(
        "x",
        "{00000000-0000-0000-0000-000000000000}",
        CO_SIMULATION,
        false,
    )
    .err()
    .unwrap();
    assert!(e.last().unwrap().text.contains("wrong GUID"), "{e:?}");
    assert_eq!(e.last().unwrap().status, Status::Error);
    assert_eq!(e.last().unwrap().category, "logStatusError");

    let e = Fmu::try_new("", GUID, CO_SIMULATION, false).err().unwrap();
    assert!(e.last().unwrap().text.contains("instanceName"), "{e:?}");

    let e = Fmu::try_new("x", GUID, 0, false).err().unwrap();
    assert!(e.last().unwrap().text.contains("ModelExchange"), "{e:?}");

    let e = Fmu::try_new("x", GUID, 7, false).err().unwrap();
    assert!(e.last().unwrap().text.contains("fmuType 7"), "{e:?}");

    let sink = Sink::default();
    let functions = callbacks(&sink);
    let guid = CString::new(GUID).unwrap();
    // SAFETY: NULL strings and NULL callbacks are what is tested; valid otherwise.
    unsafe {
        let c = fmi2Instantiate(null(), 1, guid.as_ptr(), null(), &functions, 0, 0);
        assert!(c.is_null());
        let name = CString::new("n").unwrap();
        let c = fmi2Instantiate(name.as_ptr(), 1, null(), null(), &functions, 0, 0);
        assert!(c.is_null());
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), null(), null(), 0, 0);
        assert!(c.is_null());
        // A NULL logger is allowed: the instance simply cannot log.
        let mut quiet = callbacks(&sink);
        quiet.logger = None;
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), null(), &quiet, 0, 1);
        assert!(!c.is_null());
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2Terminate(c), Status::Error);
        fmi2FreeInstance(c);
    }
    let log = sink.0.lock().unwrap();
    assert!(log.iter().any(|m| m.text.contains("instanceName is NULL")));
    assert!(log.iter().any(|m| m.text.contains("fmuGUID is NULL")));
}

#[test]
fn missing_resources_fall_back_with_a_warning() {
    let f = Fmu::new();
    let m = f.messages();
    assert_eq!(m.len(), 1, "{m:?}");
    assert_eq!(m[0].status, Status::Warning);
    assert_eq!(m[0].category, "logStatusWarning");
    assert!(m[0].text.contains("built-in reference vault"));
}

#[test]
fn null_component_everywhere() {
    let c: fmi2Component = null_mut();
    let vr = [1u32];
    let mut r = [0.0];
    let mut i = [0];
    let mut s: fmi2FMUstate = null_mut();
    let mut n = 0usize;
    let mut st = Status::Ok;
    let mut p: fmi2String = null();
    // SAFETY: a NULL component is what is tested; all other pointers are valid.
    unsafe {
        fmi2FreeInstance(c);
        assert_eq!(fmi2SetDebugLogging(c, 1, 0, null()), Status::Error);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Status::Error);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Error);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Error);
        assert_eq!(fmi2Terminate(c), Status::Error);
        assert_eq!(fmi2Reset(c), Status::Error);
        assert_eq!(
            fmi2GetReal(c, vr.as_ptr(), 1, r.as_mut_ptr()),
            Status::Error
        );
        assert_eq!(
            fmi2GetInteger(c, vr.as_ptr(), 1, i.as_mut_ptr()),
            Status::Error
        );
        assert_eq!(
            fmi2GetBoolean(c, vr.as_ptr(), 1, i.as_mut_ptr()),
            Status::Error
        );
        assert_eq!(fmi2GetString(c, vr.as_ptr(), 1, &mut p), Status::Error);
        assert_eq!(fmi2SetReal(c, vr.as_ptr(), 1, r.as_ptr()), Status::Error);
        assert_eq!(fmi2SetInteger(c, vr.as_ptr(), 1, i.as_ptr()), Status::Error);
        assert_eq!(fmi2SetBoolean(c, vr.as_ptr(), 1, i.as_ptr()), Status::Error);
        assert_eq!(fmi2SetString(c, vr.as_ptr(), 1, &p), Status::Error);
        assert_eq!(fmi2GetFMUstate(c, &mut s), Status::Error);
        assert_eq!(fmi2SetFMUstate(c, s), Status::Error);
        assert_eq!(fmi2FreeFMUstate(c, &mut s), Status::Error);
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut n), Status::Error);
        assert_eq!(fmi2SerializeFMUstate(c, s, null_mut(), 0), Status::Error);
        assert_eq!(fmi2DeSerializeFMUstate(c, null(), 0, &mut s), Status::Error);
        assert_eq!(
            fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()),
            Status::Error
        );
        assert_eq!(
            fmi2SetRealInputDerivatives(c, vr.as_ptr(), 1, i.as_ptr(), r.as_ptr()),
            Status::Error
        );
        assert_eq!(
            fmi2GetRealOutputDerivatives(c, vr.as_ptr(), 1, i.as_ptr(), r.as_mut_ptr()),
            Status::Error
        );
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, 1), Status::Error);
        assert_eq!(fmi2CancelStep(c), Status::Error);
        assert_eq!(fmi2GetStatus(c, 0, &mut st), Status::Error);
        assert_eq!(fmi2GetRealStatus(c, 2, r.as_mut_ptr()), Status::Error);
        assert_eq!(fmi2GetIntegerStatus(c, 0, i.as_mut_ptr()), Status::Error);
        assert_eq!(fmi2GetBooleanStatus(c, 3, i.as_mut_ptr()), Status::Error);
        assert_eq!(fmi2GetStringStatus(c, 1, &mut p), Status::Error);
    }
}

#[test]
fn null_arrays_and_arguments() {
    type Call = fn(fmi2Component) -> Status;
    let cases: &[(&str, &str, Call)] = &[
        // SAFETY (all): NULL pointers with a non-zero count are what is tested; the FMU must not read them.
        ("fmi2GetReal", "vr[]", |c| unsafe {
            fmi2GetReal(c, null(), 1, [0.0].as_mut_ptr())
        }),
        ("fmi2GetReal", "value[]", |c| unsafe {
            fmi2GetReal(c, [1u32].as_ptr(), 1, null_mut())
        }),
        ("fmi2GetInteger", "value[]", |c| unsafe {
            fmi2GetInteger(c, [7u32].as_ptr(), 1, null_mut())
        }),
        ("fmi2GetBoolean", "vr[]", |c| unsafe {
            fmi2GetBoolean(c, null(), 2, [0; 2].as_mut_ptr())
        }),
        ("fmi2GetString", "value[]", |c| unsafe {
            fmi2GetString(c, [1u32].as_ptr(), 1, null_mut())
        }),
        ("fmi2SetReal", "value[]", |c| unsafe {
            fmi2SetReal(c, [200u32].as_ptr(), 1, null())
        }),
        ("fmi2SetInteger", "vr[]", |c| unsafe {
            fmi2SetInteger(c, null(), 1, [1].as_ptr())
        }),
        ("fmi2SetBoolean", "value[]", |c| unsafe {
            fmi2SetBoolean(c, [202u32].as_ptr(), 1, null())
        }),
        ("fmi2SetString", "value[]", |c| unsafe {
            fmi2SetString(c, [1u32].as_ptr(), 1, null())
        }),
        ("fmi2SetDebugLogging", "categories[]", |c| unsafe {
            fmi2SetDebugLogging(c, 1, 2, null())
        }),
        ("fmi2GetFMUstate", "FMUstate", |c| unsafe {
            fmi2GetFMUstate(c, null_mut())
        }),
        ("fmi2FreeFMUstate", "FMUstate", |c| unsafe {
            fmi2FreeFMUstate(c, null_mut())
        }),
        ("fmi2SetFMUstate", "FMUstate is NULL", |c| unsafe {
            fmi2SetFMUstate(c, null_mut())
        }),
        (
            "fmi2SerializedFMUstateSize",
            "FMUstate is NULL",
            |c| unsafe { fmi2SerializedFMUstateSize(c, null_mut(), &mut 0) },
        ),
        ("fmi2DeSerializeFMUstate", "serializedState[]", |c| unsafe {
            fmi2DeSerializeFMUstate(c, null(), 10, &mut null_mut())
        }),
        ("fmi2DeSerializeFMUstate", "FMUstate", |c| unsafe {
            fmi2DeSerializeFMUstate(c, [0 as c_char; 4].as_ptr(), 4, null_mut())
        }),
        ("fmi2SetRealInputDerivatives", "order[]", |c| unsafe {
            fmi2SetRealInputDerivatives(c, [200u32].as_ptr(), 1, null(), [0.0].as_ptr())
        }),
        ("fmi2GetRealStatus", "value", |c| unsafe {
            fmi2GetRealStatus(c, 2, null_mut())
        }),
        ("fmi2GetBooleanStatus", "value", |c| unsafe {
            fmi2GetBooleanStatus(c, 3, null_mut())
        }),
        ("fmi2GetStatus", "value", |c| unsafe {
            fmi2GetStatus(c, 0, null_mut())
        }),
    ];
    for (func, arg, call) in cases {
        let f = Fmu::new();
        f.init();
        f.clear();
        assert_eq!(call(f.c), Status::Error, "{func} {arg}");
        let m = f.last();
        assert!(m.starts_with(func) && m.contains(arg), "{func} {arg}: {m}");
    }
    // The output-derivative call needs stepComplete, like all of the above.
    let f = Fmu::new();
    f.init();
    // SAFETY: NULL value array with a non-zero count.
    let st = unsafe {
        fmi2GetRealOutputDerivatives(f.c, [300u32].as_ptr(), 1, [1].as_ptr(), null_mut())
    };
    assert_eq!(st, Status::Error);
    assert!(f.last().contains("value[]"));

    // NULL arrays with a zero count are empty arrays.
    let f = Fmu::new();
    f.init();
    // SAFETY: nvr = 0, nothing is read or written.
    unsafe {
        assert_eq!(fmi2GetReal(f.c, null(), 0, null_mut()), Status::Ok);
        assert_eq!(fmi2SetReal(f.c, null(), 0, null()), Status::Ok);
        assert_eq!(fmi2GetString(f.c, null(), 0, null_mut()), Status::Ok);
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 0, null()), Status::Ok);
        assert_eq!(
            fmi2SetRealInputDerivatives(f.c, null(), 0, null(), null()),
            Status::Ok
        );
    }
}

/// The states an instance can be brought to from outside.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Reach {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

const REACHABLE: [Reach; 6] = [
    Reach::Instantiated,
    Reach::InitializationMode,
    Reach::StepComplete,
    Reach::StepFailed,
    Reach::Terminated,
    Reach::Error,
];

/// FNV-1a 64, as the FMU checksums its state payload.
fn fnv1a64(b: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &x in b {
        h ^= u64::from(x);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Offset of the payload in a serialized state: magic, version, GUID length, GUID, payload length, checksum.
fn payload_offset() -> usize {
    8 + 4 + 4 + GUID.len() + 8 + 8
}

/// A serialized state with its state-machine byte replaced (and the checksum fixed).
fn with_machine_state(mut b: Vec<u8>, state: u8) -> Vec<u8> {
    let p = payload_offset();
    b[p] = state;
    let sum = fnv1a64(&b[p..]);
    b[p - 8..p].copy_from_slice(&sum.to_le_bytes());
    b
}

/// A fresh instance in `state`. stepFailed, which the provisional vault cannot produce by itself, comes from
/// a serialized state whose state-machine byte says stepFailed.
fn in_state(state: Reach) -> Fmu {
    let f = Fmu::new();
    match state {
        Reach::Instantiated => {}
        Reach::InitializationMode => assert_eq!(f.enter(), Status::Ok),
        Reach::StepComplete => f.init(),
        Reach::StepFailed => {
            f.init();
            let s = f.get_state();
            let b = with_machine_state(f.serialize(s), 4);
            let (st, failed) = f.deserialize(&b);
            assert_eq!(st, Status::Ok, "{}", f.last());
            // SAFETY: live component and a handle it returned.
            assert_eq!(unsafe { fmi2SetFMUstate(f.c, failed) }, Status::Ok);
        }
        Reach::Terminated => {
            f.init();
            // SAFETY: live component.
            assert_eq!(unsafe { fmi2Terminate(f.c) }, Status::Ok);
        }
        Reach::Error => {
            // SAFETY: live component.
            assert_eq!(unsafe { fmi2Terminate(f.c) }, Status::Error);
        }
    }
    f.clear();
    f
}

#[test]
fn illegal_call_sequences() {
    use Reach::*;
    type Call = fn(&Fmu) -> Status;
    // (function, states it is allowed in, a call with valid arguments)
    let table: Vec<(&str, Vec<Reach>, Call)> = vec![
        // SAFETY (all): valid arguments on a live component.
        ("fmi2SetupExperiment", vec![Instantiated], |f| unsafe {
            fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0)
        }),
        ("fmi2EnterInitializationMode", vec![Instantiated], |f| {
            f.enter()
        }),
        (
            "fmi2ExitInitializationMode",
            vec![InitializationMode],
            |f| f.exit(),
        ),
        (
            "fmi2Terminate",
            vec![StepComplete, StepFailed],
            |f| unsafe { fmi2Terminate(f.c) },
        ),
        (
            "fmi2Reset",
            vec![
                Instantiated,
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ],
            |f| unsafe { fmi2Reset(f.c) },
        ),
        (
            "fmi2SetDebugLogging",
            vec![
                Instantiated,
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ],
            |f| unsafe { fmi2SetDebugLogging(f.c, 1, 0, null()) },
        ),
        (
            "fmi2GetReal",
            vec![
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ],
            |f| unsafe { fmi2GetReal(f.c, [1u32].as_ptr(), 1, [0.0].as_mut_ptr()) },
        ),
        (
            "fmi2GetInteger",
            vec![
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ],
            |f| unsafe { fmi2GetInteger(f.c, [7u32].as_ptr(), 1, [0].as_mut_ptr()) },
        ),
        (
            "fmi2GetBoolean",
            vec![
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ],
            |f| unsafe { fmi2GetBoolean(f.c, [202u32].as_ptr(), 1, [0].as_mut_ptr()) },
        ),
        (
            "fmi2GetString",
            vec![
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ],
            |f| unsafe { fmi2GetString(f.c, null(), 0, null_mut()) },
        ),
        (
            "fmi2SetReal",
            vec![Instantiated, InitializationMode, StepComplete],
            |f| f.set_real(200, 0.5),
        ),
        (
            "fmi2SetInteger",
            // In stepComplete the call is legal; setting a fixed parameter then is a different error.
            vec![Instantiated, InitializationMode, StepComplete],
            |f| f.set_integer(7, 20),
        ),
        (
            "fmi2SetBoolean",
            vec![Instantiated, InitializationMode, StepComplete],
            |f| unsafe { fmi2SetBoolean(f.c, [202u32].as_ptr(), 1, [1].as_ptr()) },
        ),
        (
            "fmi2SetString",
            vec![Instantiated, InitializationMode, StepComplete],
            |f| unsafe { fmi2SetString(f.c, null(), 0, null()) },
        ),
        (
            "fmi2GetFMUstate",
            vec![
                Instantiated,
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ],
            |f| unsafe { fmi2GetFMUstate(f.c, &mut null_mut()) },
        ),
        (
            "fmi2DeSerializeFMUstate",
            vec![
                Instantiated,
                InitializationMode,
                StepComplete,
                StepFailed,
                Terminated,
                Error,
            ],
            |f| {
                let g = Fmu::new();
                let b = g.serialize(g.get_state());
                f.deserialize(&b).0
            },
        ),
        (
            "fmi2SetRealInputDerivatives",
            vec![Instantiated, InitializationMode, StepComplete],
            |f| unsafe {
                fmi2SetRealInputDerivatives(f.c, [200u32].as_ptr(), 1, [1].as_ptr(), [0.1].as_ptr())
            },
        ),
        (
            "fmi2GetRealOutputDerivatives",
            vec![StepComplete, StepFailed, Terminated, Error],
            |f| unsafe {
                fmi2GetRealOutputDerivatives(
                    f.c,
                    [300u32].as_ptr(),
                    1,
                    [1].as_ptr(),
                    [0.0].as_mut_ptr(),
                )
            },
        ),
        ("fmi2DoStep", vec![StepComplete], |f| f.step(0.0, 0.01)),
        ("fmi2CancelStep", vec![], |f| unsafe { fmi2CancelStep(f.c) }),
        (
            "fmi2GetRealStatus",
            vec![StepComplete, StepFailed, Terminated],
            |f| unsafe { fmi2GetRealStatus(f.c, 2, &mut 0.0) },
        ),
        (
            "fmi2GetBooleanStatus",
            vec![StepComplete, StepFailed, Terminated],
            |f| unsafe { fmi2GetBooleanStatus(f.c, 3, &mut 0) },
        ),
        (
            "fmi2GetStatus",
            vec![StepComplete, StepFailed, Terminated],
            |f| unsafe { fmi2GetStatus(f.c, 0, &mut { Status::Ok }) },
        ),
        (
            "fmi2GetIntegerStatus",
            vec![StepComplete, StepFailed, Terminated],
            |f| unsafe { fmi2GetIntegerStatus(f.c, 0, &mut 0) },
        ),
        (
            "fmi2GetStringStatus",
            vec![StepComplete, StepFailed, Terminated],
            |f| unsafe { fmi2GetStringStatus(f.c, 1, &mut null()) },
        ),
    ];
    let mut illegal = 0;
    for (func, allowed, call) in &table {
        for state in REACHABLE {
            let f = in_state(state);
            let st = call(&f);
            let msg = f.last();
            if allowed.contains(&state) {
                assert!(
                    !msg.contains("Illegal call sequence"),
                    "{func} in {state:?}: {msg}"
                );
            } else {
                illegal += 1;
                assert_eq!(st, Status::Error, "{func} in {state:?}");
                assert!(
                    msg.starts_with(func) && msg.contains("Illegal call sequence"),
                    "{func} in {state:?}: {msg:?}"
                );
                // Any error leaves the instance in the error state: only reset, FMU states, getters and
                // fmi2FreeInstance remain.
                assert_eq!(f.step(0.0, 0.01), Status::Error);
                // SAFETY: live component.
                assert_eq!(unsafe { fmi2Reset(f.c) }, Status::Ok, "{}", f.last());
            }
        }
    }
    assert!(illegal > 60, "{illegal}");
    // fmi2GetDirectionalDerivative: illegal before initialisation, an error with a message afterwards.
    let f = in_state(Instantiated);
    // SAFETY: valid (empty) arrays.
    let st = unsafe { fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut()) };
    assert_eq!(st, Status::Error);
    assert!(f.last().contains("Illegal call sequence"));
    let f = in_state(StepComplete);
    // SAFETY: valid (empty) arrays.
    let st = unsafe { fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut()) };
    assert_eq!(st, Status::Error);
    assert!(f.last().contains("providesDirectionalDerivative = false"));
}

#[test]
fn value_errors_name_the_variable() {
    let f = Fmu::new();
    assert_eq!(f.set_real(12345, 1.0), Status::Error);
    assert!(
        f.last().contains("unknown value reference 12345"),
        "{}",
        f.last()
    );

    let f = Fmu::new();
    assert_eq!(f.set_real(vr("pole.length"), f64::NAN), Status::Error);
    assert!(f.last().contains("pole.length (vr 1)") && f.last().contains("NaN"));

    let f = Fmu::new();
    assert_eq!(f.set_real(vr("input.xRel"), f64::INFINITY), Status::Error);
    assert!(f.last().contains("input.xRel"));

    let f = Fmu::new();
    assert_eq!(f.set_real(vr("pole.nElements"), 3.0), Status::Error);
    assert!(
        f.last()
            .contains("pole.nElements (vr 7) is of type Integer"),
        "{}",
        f.last()
    );

    let f = Fmu::new();
    assert_eq!(f.set_integer(vr("vaulter.motionSource"), 3), Status::Error);
    assert!(f.last().contains("vaulter.motionSource") && f.last().contains("not an item"));

    let f = Fmu::new();
    assert_eq!(f.set_integer(vr("pole.initialVelocity"), 0), Status::Error);
    assert!(f.last().contains("PoleVelocity"));

    let f = Fmu::new();
    assert_eq!(f.set_real(vr("mass.x"), 1.0), Status::Error);
    assert!(
        f.last().contains("mass.x (vr 300) is a output"),
        "{}",
        f.last()
    );

    let f = Fmu::new();
    assert_eq!(f.set_real(vr("pole.EI"), 1.0), Status::Error);
    assert!(f.last().contains("calculatedParameter"));

    let f = Fmu::new();
    f.init();
    assert_eq!(f.set_real(vr("pole.E"), 40e9), Status::Error);
    assert!(
        f.last().contains("pole.E (vr 6) is a fixed parameter"),
        "{}",
        f.last()
    );

    let f = Fmu::new();
    f.init();
    // SAFETY: arrays of one element.
    let st = unsafe { fmi2GetInteger(f.c, [vr("mass.x")].as_ptr(), 1, [0].as_mut_ptr()) };
    assert_eq!(st, Status::Error);
    assert!(f.last().contains("mass.x (vr 300) is of type Real"));

    let f = Fmu::new();
    f.init();
    // SAFETY: arrays of one element.
    let st = unsafe { fmi2GetString(f.c, [1u32].as_ptr(), 1, [null()].as_mut_ptr()) };
    assert_eq!(st, Status::Error);
    assert!(f.last().contains("pole.length (vr 1) is of type Real"));
}

#[test]
fn a_run_reads_parameters_inputs_and_outputs() {
    let f = Fmu::new();
    assert_eq!(f.set_real(vr("vaulter.takeoffSpeed"), 9.0), Status::Ok);
    assert_eq!(f.set_integer(vr("pole.nElements"), 20), Status::Ok);
    f.init();
    let v = f.get_reals(&[
        vr("vaulter.takeoffSpeed"),
        vr("pole.EI"),
        vr("pole.flexNumber"),
    ]);
    assert_eq!(v[0], 9.0);
    assert!((v[1] - 2278.0).abs() < 1.0);
    // The simulated (nonlinear) flex test: 15 ± 0.5 cm, linear theory 15.09 cm.
    assert!((v[2] - 15.0).abs() < 0.5, "{}", v[2]);
    let mut n = [0];
    // SAFETY: arrays of one element.
    unsafe {
        assert_eq!(
            fmi2GetInteger(f.c, [vr("pole.nElements")].as_ptr(), 1, n.as_mut_ptr()),
            Status::Ok
        );
    }
    assert_eq!(n[0], 20);
    let y0 = f.get_reals(&[vr("mass.y")])[0];
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(f.step(t, 0.01), Status::Ok, "{}", f.last());
        t += 0.01;
    }
    let y1 = f.get_reals(&[vr("mass.y")])[0];
    assert_ne!(y0, y1);
    let mut last = 0.0;
    // SAFETY: writable value.
    unsafe {
        assert_eq!(fmi2GetRealStatus(f.c, 2, &mut last), Status::Ok);
    }
    assert!((last - 0.1).abs() < 1e-15);
    let mut term = 7;
    // SAFETY: writable value.
    unsafe {
        assert_eq!(fmi2GetBooleanStatus(f.c, 3, &mut term), Status::Ok);
    }
    assert_eq!(term, 0);
    // SAFETY: live component.
    assert_eq!(unsafe { fmi2Terminate(f.c) }, Status::Ok);
    assert_eq!(f.get_reals(&[vr("mass.y")])[0], y1);
}

#[test]
fn communication_points_and_steps() {
    let f = Fmu::new();
    f.init();
    // Jitter in the last bits, as fmpy produces, is accepted.
    assert_eq!(f.step(0.0, 0.009999999999999998), Status::Ok);
    assert_eq!(f.step(0.01, 0.01), Status::Ok);
    assert_eq!(f.step(0.020000000000000004, 0.01), Status::Ok);
    // A gap is not.
    assert_eq!(f.step(0.05, 0.01), Status::Error);
    assert!(
        f.last().contains("currentCommunicationPoint"),
        "{}",
        f.last()
    );

    for h in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let f = Fmu::new();
        f.init();
        assert_eq!(f.step(0.0, h), Status::Error, "{h}");
        assert!(f.last().contains("communicationStepSize"));
    }
    // Past the stop time of fmi2SetupExperiment (10 s).
    let f = Fmu::new();
    f.init();
    assert_eq!(f.step(0.0, 11.0), Status::Error);
    assert!(f.last().contains("stop time"));
}

#[test]
fn status_functions() {
    let f = Fmu::new();
    f.init();
    let mut st = Status::Ok;
    let mut i = 0;
    let mut p: fmi2String = null();
    let mut r = 0.0;
    // SAFETY: valid output pointers.
    unsafe {
        assert_eq!(fmi2GetStatus(f.c, 0, &mut st), Status::Discard);
        assert!(f.last().contains("fmi2Pending"));
        assert_eq!(fmi2GetStringStatus(f.c, 1, &mut p), Status::Discard);
        assert_eq!(fmi2GetIntegerStatus(f.c, 0, &mut i), Status::Discard);
        assert_eq!(fmi2GetRealStatus(f.c, 3, &mut r), Status::Discard);
        // Discard is not an error: the instance goes on.
        assert_eq!(f.step(0.0, 0.01), Status::Ok);
        assert_eq!(fmi2GetRealStatus(f.c, 99, &mut r), Status::Error);
        assert!(f.last().contains("99 is not an fmi2StatusKind"));
    }
}

#[test]
fn derivatives() {
    let f = Fmu::new();
    f.init();
    assert_eq!(f.step(0.0, 0.05), Status::Ok);
    let o = f.get_reals(&[vr("mass.vx"), vr("mass.vy"), vr("mass.ax"), vr("mass.ay")]);
    let vrs = [vr("mass.x"), vr("mass.y"), vr("mass.vx"), vr("mass.vy")];
    let mut d = [0.0; 4];
    // SAFETY: arrays of four elements.
    unsafe {
        assert_eq!(
            fmi2GetRealOutputDerivatives(f.c, vrs.as_ptr(), 4, [1; 4].as_ptr(), d.as_mut_ptr()),
            Status::Ok
        );
    }
    assert_eq!(d.to_vec(), o);
    for (vrs, order, needle) in [
        (vr("vault.phase"), 1, "not a Real output"),
        (vr("mass.x"), 2, "order 2"),
    ] {
        let f = Fmu::new();
        f.init();
        // SAFETY: arrays of one element.
        let st = unsafe { fmi2GetRealOutputDerivatives(f.c, &vrs, 1, &order, [0.0].as_mut_ptr()) };
        assert_eq!(st, Status::Error);
        assert!(f.last().contains(needle), "{}", f.last());
    }
    for (vrs, order, needle) in [
        (vr("input.release"), 1, "not a continuous Real input"),
        (vr("mass.x"), 1, "not a continuous Real input"),
        (vr("input.xRel"), 3, "order 3"),
        (vr("input.yRel"), 0, "order 0"),
    ] {
        let f = Fmu::new();
        // SAFETY: arrays of one element.
        let st = unsafe { fmi2SetRealInputDerivatives(f.c, &vrs, 1, &order, &0.5) };
        assert_eq!(st, Status::Error);
        assert!(f.last().contains(needle), "{}", f.last());
    }
    let f = Fmu::new();
    // SAFETY: arrays of one element.
    let st = unsafe { fmi2SetRealInputDerivatives(f.c, &vr("input.xRel"), 1, &1, &f64::NAN) };
    assert_eq!(st, Status::Error);
}

/// Runs `n` steps of 0.01 s from the instance's time `t0` and returns all real outputs after each step.
fn run(f: &Fmu, t0: f64, n: usize) -> Vec<Vec<u64>> {
    let vrs = all_output_vrs();
    (0..n)
        .map(|k| {
            let t = t0 + k as f64 * 0.01;
            assert_eq!(f.step(t, 0.01), Status::Ok, "{}", f.last());
            f.get_reals(&vrs).iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

#[test]
fn fmu_state_round_trips_continue_bit_identically() {
    let f = Fmu::new();
    assert_eq!(f.set_real(vr("vaulter.takeoffAngle"), 0.3), Status::Ok);
    f.init();
    run(&f, 0.0, 10);
    let s = f.get_state();
    let reference = run(&f, 0.1, 10);

    // Back in the same instance.
    // SAFETY: a handle of this instance.
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Status::Ok);
    assert_eq!(run(&f, 0.1, 10), reference);

    // Overwriting a state handle in place (with the state it already holds).
    // SAFETY: a handle of this instance.
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, Status::Ok);
    let mut s2 = s;
    // SAFETY: a handle of this instance.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s2) }, Status::Ok);
    assert_eq!(s2, s);

    // Serialized, into a fresh instance (never initialised).
    let bytes = f.serialize(f.get_state());
    let g = Fmu::new();
    let (st, gs) = g.deserialize(&bytes);
    assert_eq!(st, Status::Ok, "{}", g.last());
    // SAFETY: a handle of g.
    assert_eq!(unsafe { fmi2SetFMUstate(g.c, gs) }, Status::Ok);
    assert_eq!(run(&g, 0.1, 10), reference);
    // The parameters came along.
    assert_eq!(g.get_reals(&[vr("vaulter.takeoffAngle")])[0], 0.3);
    // The serialized form is stable.
    assert_eq!(g.serialize(gs), bytes);

    // Freeing sets the handle to NULL; a freed or foreign handle is refused.
    let mut h = gs;
    // SAFETY: handles of g; the freed one is only looked up, never dereferenced.
    unsafe {
        assert_eq!(fmi2FreeFMUstate(g.c, &mut h), Status::Ok);
        assert!(h.is_null());
        assert_eq!(fmi2FreeFMUstate(g.c, &mut h), Status::Ok); // NULL: nothing to do
        assert_eq!(fmi2SetFMUstate(g.c, gs), Status::Error);
        assert!(g.last().contains("not an FMU state of this instance"));
        assert_eq!(fmi2Reset(g.c), Status::Ok);
        assert_eq!(fmi2SetFMUstate(g.c, s), Status::Error); // f's handle
        assert_eq!(fmi2Reset(g.c), Status::Ok);
        let mut foreign = 0x1234usize as fmi2FMUstate;
        assert_eq!(fmi2GetFMUstate(g.c, &mut foreign), Status::Error);
    }
}

#[test]
fn damaged_serialized_states_are_refused() {
    let f = Fmu::new();
    f.init();
    run(&f, 0.0, 3);
    let s = f.get_state();
    let b = f.serialize(s);
    let mut cases: Vec<(&str, Vec<u8>)> = vec![
        ("empty", vec![]),
        ("truncated", b[..b.len() - 1].to_vec()),
        ("header only", b[..payload_offset()].to_vec()),
        ("one byte too many", [b.clone(), vec![0]].concat()),
        ("garbage", vec![0x42; b.len()]),
    ];
    let mut flipped = b.clone();
    let n = flipped.len();
    flipped[n - 3] ^= 0x10;
    cases.push(("checksum", flipped));
    let mut guid = b.clone();
    guid[17] ^= 0x01;
    cases.push(("GUID", guid));
    cases.push(("fatal state", with_machine_state(b.clone(), 8)));
    cases.push(("unknown state", with_machine_state(b.clone(), 200)));
    for (what, bytes) in cases {
        let g = Fmu::new();
        let (st, h) = g.deserialize(&bytes);
        assert_eq!(st, Status::Error, "{what}");
        assert!(h.is_null(), "{what}");
        assert!(
            g.last().starts_with("fmi2DeSerializeFMUstate: cannot read"),
            "{what}: {}",
            g.last()
        );
    }
    // Serializing into a buffer of the wrong size.
    let mut small = vec![0u8; b.len() - 1];
    // SAFETY: buffer of small.len() bytes.
    let st =
        unsafe { fmi2SerializeFMUstate(f.c, s, small.as_mut_ptr() as *mut c_char, small.len()) };
    assert_eq!(st, Status::Error);
    assert!(f.last().contains("serialized size"));
}

#[test]
fn reset_gives_a_freshly_instantiated_instance() {
    let fresh = Fmu::new();
    fresh.init();
    let expected = run(&fresh, 0.0, 5);

    let f = Fmu::new();
    assert_eq!(f.set_real(vr("vaulter.mass"), 70.0), Status::Ok);
    assert_eq!(f.set_real(vr("input.xRel"), 0.7), Status::Ok);
    f.init();
    run(&f, 0.0, 7);
    // SAFETY: live component.
    assert_eq!(unsafe { fmi2Reset(f.c) }, Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    // Back to the start values: the input rests at the reference take-off posture.
    let x0 = polevault::vault::ReferenceVault::builtin().takeoff_com()[0];
    assert_eq!(
        f.get_reals(&[vr("vaulter.mass"), vr("input.xRel")]),
        vec![80.0, x0]
    );
    assert_eq!(f.exit(), Status::Ok);
    assert_eq!(run(&f, 0.0, 5), expected);
    // Reset from terminated and from error too.
    // SAFETY: live component.
    unsafe {
        assert_eq!(fmi2Terminate(f.c), Status::Ok);
        assert_eq!(fmi2Reset(f.c), Status::Ok);
        assert_eq!(fmi2Terminate(f.c), Status::Error);
        assert_eq!(fmi2Reset(f.c), Status::Ok);
    }
    f.init();
    assert_eq!(run(&f, 0.0, 5), expected);
}

#[test]
fn two_instances_in_two_threads() {
    let single = |speed: f64| {
        let f = Fmu::new();
        assert_eq!(f.set_real(vr("vaulter.takeoffSpeed"), speed), Status::Ok);
        f.init();
        run(&f, 0.0, 50)
    };
    let a = single(8.0);
    let b = single(9.5);
    assert_ne!(a, b);
    let ta = std::thread::spawn(move || single(8.0));
    let tb = std::thread::spawn(move || single(9.5));
    assert_eq!(ta.join().unwrap(), a);
    assert_eq!(tb.join().unwrap(), b);

    // One instance created in one thread and stepped in another (one call at a time).
    struct SendPtr(fmi2Component);
    // SAFETY: the instance is Send; only one thread uses it at a time.
    unsafe impl Send for SendPtr {}
    let f = Fmu::new();
    f.init();
    let p = SendPtr(f.c);
    let st = std::thread::spawn(move || {
        let p = p;
        // SAFETY: live component, used by this thread alone while the other waits.
        unsafe { fmi2DoStep(p.0, 0.0, 0.01, 1) }
    })
    .join()
    .unwrap();
    assert_eq!(st, Status::Ok);
    assert_eq!(f.step(0.01, 0.01), Status::Ok);
}

#[test]
fn many_instantiations() {
    for _ in 0..2000 {
        let f = Fmu::new();
        f.init();
        assert_eq!(f.step(0.0, 0.01), Status::Ok);
        let s = f.get_state();
        let _ = f.serialize(s);
    }
}

#[test]
fn panic_boundary() {
    let f = Fmu::new();
    f.init();
    f.clear();
    // SAFETY: live component.
    let st = unsafe { guard::<PoleVault>(f.c, "fmi2DoStep", |_| panic!("boom at 50% load")) };
    assert_eq!(st, Status::Fatal);
    let m = f.messages();
    let last = m.last().unwrap();
    assert_eq!(last.status, Status::Fatal);
    assert_eq!(last.category, "logStatusError");
    assert!(
        last.text
            .starts_with("fmi2DoStep: internal error (panic: boom at 50% load)"),
        "{}",
        last.text
    );
    // Everything but fmi2FreeInstance is refused from now on.
    assert_eq!(f.step(0.0, 0.01), Status::Fatal);
    assert!(f.last().contains("fatal"));
    // SAFETY: live component.
    unsafe {
        assert_eq!(fmi2Reset(f.c), Status::Fatal);
        assert_eq!(
            fmi2GetReal(f.c, [1u32].as_ptr(), 1, [0.0].as_mut_ptr()),
            Status::Fatal
        );
        assert_eq!(fmi2GetFMUstate(f.c, &mut null_mut()), Status::Fatal);
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 0, null()), Status::Fatal);
    }
    // A panic carrying a String payload, and a non-panicking call through the same boundary.
    let g = Fmu::new();
    // SAFETY: live component.
    unsafe {
        assert_eq!(
            guard::<PoleVault>(g.c, "x", |_| Status::Warning),
            Status::Warning
        );
        let st = guard::<PoleVault>(g.c, "fmi2GetReal", |_| {
            std::panic::panic_any(String::from("owned"))
        });
        assert_eq!(st, Status::Fatal);
    }
    assert!(g.last().contains("panic: owned"));
    // Dropping f and g calls fmi2FreeInstance on fatal instances.
}

#[test]
fn logging_categories() {
    let f = Fmu::try_new("log", GUID, CO_SIMULATION, true).unwrap();
    f.init();
    f.clear();
    assert_eq!(f.step(0.0, 0.01), Status::Ok);
    let m = f.messages();
    assert!(
        m.iter()
            .any(|m| m.category == "logSolver" && m.status == Status::Ok),
        "{m:?}"
    );
    let cats = [CString::new("logSolver").unwrap()];
    let ptrs: Vec<fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: one valid category string.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2False, 1, ptrs.as_ptr()) },
        Status::Ok
    );
    f.clear();
    assert_eq!(f.step(0.01, 0.01), Status::Ok);
    assert!(f.messages().is_empty(), "{:?}", f.messages());
    // Errors still reach the logger.
    assert_eq!(f.step(1.0, 0.01), Status::Error);
    assert_eq!(f.messages().len(), 1);
    assert_eq!(f.messages()[0].category, "logStatusError");

    // Without debug logging: errors and warnings only.
    let f = Fmu::new();
    f.init();
    f.clear();
    assert_eq!(f.step(0.0, 0.01), Status::Ok);
    assert!(f.messages().is_empty());
    // loggingOn = true with one category: only that one.
    let cats = [CString::new("logEvents").unwrap()];
    let ptrs: Vec<fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: one valid category string.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, ptrs.as_ptr()) },
        Status::Ok
    );
    assert_eq!(f.step(0.01, 0.01), Status::Ok);
    assert!(f.messages().is_empty(), "{:?}", f.messages());
    // ... and the errors, which stay on unless switched off by name.
    assert_eq!(f.step(5.0, 0.01), Status::Error);
    let m = f.messages();
    assert!(m.len() == 1 && m[0].category == "logStatusError", "{m:?}");
    // All debug logging off: errors still reach the logger.
    f.clear();
    // SAFETY: live component.
    unsafe {
        assert_eq!(fmi2Reset(f.c), Status::Ok);
        assert_eq!(fmi2SetDebugLogging(f.c, fmi2False, 0, null()), Status::Ok);
        assert_eq!(fmi2Terminate(f.c), Status::Error);
    }
    let m = f.messages();
    assert!(
        m.len() == 1 && m[0].text.contains("Illegal call sequence"),
        "{m:?}"
    );
    // logStatusError switched off by name: silence.
    f.clear();
    let cats = [CString::new("logStatusError").unwrap()];
    let ptrs: Vec<fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: live component, one valid category string.
    unsafe {
        assert_eq!(fmi2Reset(f.c), Status::Ok);
        assert_eq!(
            fmi2SetDebugLogging(f.c, fmi2False, 1, ptrs.as_ptr()),
            Status::Ok
        );
        assert_eq!(fmi2Terminate(f.c), Status::Error);
    }
    assert!(f.messages().is_empty(), "{:?}", f.messages());

    // An unknown category is an error; '%' survives the printf format.
    let f = Fmu::new();
    let cats = [CString::new("logEverything 100%").unwrap()];
    let ptrs: Vec<fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: one valid category string.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, ptrs.as_ptr()) },
        Status::Error
    );
    assert!(
        f.last()
            .contains("unknown log category \"logEverything 100%\""),
        "{}",
        f.last()
    );
    let f = Fmu::new();
    let nul: [fmi2String; 1] = [null()];
    // SAFETY: an array with one NULL string.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, nul.as_ptr()) },
        Status::Error
    );
    assert!(f.last().contains("NULL"));
}

#[test]
fn external_inputs_are_accepted() {
    let f = Fmu::new();
    assert_eq!(f.set_integer(vr("vaulter.motionSource"), 2), Status::Ok);
    f.init();
    // Close to the reference take-off position (−1.041, 0.310) m, which the vault starts from.
    assert_eq!(f.set_real(vr("input.xRel"), -1.03), Status::Ok);
    assert_eq!(f.set_real(vr("input.yRel"), 0.30), Status::Ok);
    // SAFETY: arrays of two elements.
    unsafe {
        let vrs = [vr("input.xRel"), vr("input.yRel")];
        assert_eq!(
            fmi2SetRealInputDerivatives(f.c, vrs.as_ptr(), 2, [1, 1].as_ptr(), [0.5, 0.2].as_ptr()),
            Status::Ok
        );
        assert_eq!(
            fmi2SetBoolean(f.c, [vr("input.release")].as_ptr(), 1, [fmi2True].as_ptr()),
            Status::Ok
        );
        let mut b = [0];
        assert_eq!(
            fmi2GetBoolean(f.c, [vr("input.release")].as_ptr(), 1, b.as_mut_ptr()),
            Status::Ok
        );
        assert_eq!(b[0], fmi2True);
    }
    assert_eq!(f.step(0.0, 0.01), Status::Ok, "{}", f.last());
    // The inputs move along their derivatives: u(t) = u(0) + u′·t.
    let u = f.get_reals(&[vr("input.xRel"), vr("input.yRel")]);
    assert!(
        (u[0] - (-1.03 + 0.005)).abs() < 1e-12 && (u[1] - (0.30 + 0.002)).abs() < 1e-12,
        "{u:?}"
    );
}

/// A derivative given once keeps the input moving over the following steps (no jump back at each step).
#[test]
fn an_input_derivative_given_once_holds_over_several_steps() {
    let f = Fmu::new();
    assert_eq!(f.set_integer(vr("vaulter.motionSource"), 2), Status::Ok);
    f.init();
    let x0 = f.get_reals(&[vr("input.xRel")])[0];
    // SAFETY: arrays of one element.
    unsafe {
        assert_eq!(
            fmi2SetRealInputDerivatives(
                f.c,
                [vr("input.xRel")].as_ptr(),
                1,
                [1].as_ptr(),
                [0.5].as_ptr()
            ),
            Status::Ok
        );
    }
    for k in 1..=4 {
        assert_eq!(
            f.step((k - 1) as f64 * 0.01, 0.01),
            Status::Ok,
            "{}",
            f.last()
        );
        let x = f.get_reals(&[vr("vaulter.xRel")])[0];
        let expect = x0 + 0.5 * k as f64 * 0.01;
        assert!(
            (x - expect).abs() < 1e-6,
            "step {k}: enforced x_rel {x}, expected {expect}"
        );
    }
}

/// With a start time other than 0, every time the FMU reports is on the experiment's clock.
#[test]
fn times_are_on_the_experiments_clock() {
    let f = Fmu::new();
    // SAFETY: live component.
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(f.c, fmi2False, 0.0, 1.0, fmi2True, 4.0),
            Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(f.c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(f.c), Status::Ok);
    }
    for k in 0..100 {
        assert_eq!(
            f.step(1.0 + k as f64 * 0.01, 0.01),
            Status::Ok,
            "{}",
            f.last()
        );
    }
    let t = f.get_reals(&[vr("vault.releaseTime"), vr("pole.timeMaxChordShortening")]);
    let reference = {
        let mut v = polevault::vault::Vault::new(
            Default::default(),
            polevault::vault::ReferenceVault::builtin(),
        )
        .unwrap();
        for k in 1..=100 {
            v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        }
        [
            v.outputs().release_time,
            v.outputs().time_max_chord_shortening,
        ]
    };
    assert!(
        (t[0] - 1.0 - reference[0]).abs() < 1e-6,
        "{t:?} vs {reference:?}"
    );
    assert!(
        (t[1] - 1.0 - reference[1]).abs() < 1e-6,
        "{t:?} vs {reference:?}"
    );
}

/// An external driver starts the vault from the relative position on its inputs at the end of initialisation.
#[test]
fn an_external_driver_sets_the_starting_posture() {
    let f = Fmu::new();
    assert_eq!(f.set_integer(vr("vaulter.motionSource"), 2), Status::Ok);
    assert_eq!(f.set_real(vr("input.xRel"), -0.9), Status::Ok);
    assert_eq!(f.set_real(vr("input.yRel"), 0.2), Status::Ok);
    f.init();
    let rel = f.get_reals(&[vr("vaulter.xRel"), vr("vaulter.yRel")]);
    assert!(
        (rel[0] + 0.9).abs() < 1e-12 && (rel[1] - 0.2).abs() < 1e-12,
        "{rel:?}"
    );
    assert_eq!(f.step(0.0, 0.01), Status::Ok, "{}", f.last());
    let rel = f.get_reals(&[vr("vaulter.xRel"), vr("vaulter.yRel")]);
    assert!(
        (rel[0] + 0.9).abs() < 1e-6 && (rel[1] - 0.2).abs() < 1e-6,
        "{rel:?}"
    );
}

/// Every parameter set to a value other than its default (and valid), serialized with the FMU state,
/// restored in a fresh instance: every parameter reads back bit for bit.
#[test]
fn every_parameter_survives_a_serialized_state() {
    use polevault::vault::{ParamKind, VaultParams, PARAMETERS};
    let f = Fmu::new();
    let defaults = VaultParams::default();
    let mut wanted = Vec::new();
    // pole.model stays beam: the continuum refuses the changed losses and the flex-test overhang (its own round
    // trip is in tests/continuum_vault.rs). pole.profile stays standard: the table replaces the taper and bump
    // changed here (the table's round trip through a state: tests/real_poles.rs, src/vault/params.rs).
    let kept = |name: &str| name != "pole.model" && name != "pole.profile";
    for info in PARAMETERS.iter().filter(|i| kept(i.name)) {
        let d = (info.get)(&defaults);
        let st = match info.kind {
            ParamKind::Real => {
                let x = d * 0.9;
                assert!(info.range.contains(x), "{}", info.name);
                wanted.push((info.vr, x));
                f.set_real(info.vr, x)
            }
            ParamKind::Integer => {
                wanted.push((info.vr, d + 2.0));
                f.set_integer(info.vr, d as i32 + 2)
            }
            ParamKind::Enumeration(_, items) => {
                let other = items.iter().find(|(_, i)| f64::from(*i) != d).unwrap().1;
                wanted.push((info.vr, f64::from(other)));
                f.set_integer(info.vr, other)
            }
        };
        assert_eq!(st, Status::Ok, "{}: {}", info.name, f.last());
    }
    let read = |g: &Fmu| -> Vec<f64> {
        PARAMETERS
            .iter()
            .filter(|i| kept(i.name))
            .map(|info| match info.kind {
                ParamKind::Real => g.get_reals(&[info.vr])[0],
                _ => {
                    let mut v = 0;
                    // SAFETY: arrays of one element.
                    let st = unsafe { fmi2GetInteger(g.c, &info.vr, 1, &mut v) };
                    assert_eq!(st, Status::Ok, "{}", g.last());
                    f64::from(v)
                }
            })
            .collect()
    };
    // Values are readable in initialization mode; the state is taken there and after the initialization.
    assert_eq!(f.enter(), Status::Ok);
    let before = read(&f);
    for ((vr, x), got) in wanted.iter().zip(&before) {
        assert_eq!(x.to_bits(), got.to_bits(), "vr {vr}");
    }
    for initialized in [false, true] {
        if initialized {
            assert_eq!(f.exit(), Status::Ok, "{}", f.last());
        }
        let s = f.get_state();
        let bytes = f.serialize(s);
        let g = Fmu::new();
        let (st, h) = g.deserialize(&bytes);
        assert_eq!(st, Status::Ok, "{}", g.last());
        // SAFETY: live component, a state of this instance.
        assert_eq!(unsafe { fmi2SetFMUstate(g.c, h) }, Status::Ok);
        let after = read(&g);
        for ((info, a), b) in PARAMETERS
            .iter()
            .filter(|i| kept(i.name))
            .zip(&before)
            .zip(&after)
        {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{} after a restore (initialized: {initialized})",
                info.name
            );
        }
        assert_eq!(
            g.serialize(h),
            bytes,
            "the restored state serializes to the same bytes"
        );
    }
}

/// Runs `f` on a watchdog: it must return within 1 s.
fn within_a_second<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(std::time::Duration::from_secs(1))
        .unwrap_or_else(|_| panic!("{what}: no return within 1 s"))
}

/// A start time at which t + Δt cannot be stepped is refused by fmi2SetupExperiment, naming it; the DoStep
/// that follows returns an error at once (these calls once never returned).
#[test]
fn start_times_the_clock_cannot_step_are_refused() {
    for t0 in [1e13, 2f64.powi(44), 1e14, 1e300] {
        let (setup, step, msgs) = within_a_second(&format!("startTime {t0:e}"), move || {
            let f = Fmu::new();
            // SAFETY: live component.
            let setup = unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, t0, fmi2False, 0.0) };
            let _ = f.enter();
            let _ = f.exit();
            let step = f.step(t0, 0.01);
            (setup, step, f.messages())
        });
        assert_eq!(setup, Status::Error, "startTime {t0:e}");
        assert_eq!(step, Status::Error, "startTime {t0:e}");
        let first = &msgs
            .iter()
            .find(|m| m.status == Status::Error)
            .unwrap()
            .text;
        assert!(
            first.starts_with("fmi2SetupExperiment: startTime = ")
                && first.contains("solver.timeStep"),
            "{first}"
        );
    }
}

/// solver.timeStep = 1e-17 with startTime 1 (t + Δt == t): refused when initializing, naming the step.
#[test]
fn a_time_step_the_clock_cannot_resolve_is_refused() {
    let (setup, exit, step, msgs) = within_a_second("solver.timeStep 1e-17", || {
        let f = Fmu::new();
        // SAFETY: live component.
        let setup = unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 1.0, fmi2False, 0.0) };
        assert_eq!(f.set_real(vr("solver.timeStep"), 1e-17), Status::Ok);
        let _ = f.enter();
        let exit = f.exit();
        let step = f.step(1.0, 0.01);
        (setup, exit, step, f.messages())
    });
    assert_eq!(setup, Status::Ok);
    assert_eq!(exit, Status::Error);
    assert_eq!(step, Status::Error);
    let first = &msgs
        .iter()
        .find(|m| m.status == Status::Error)
        .unwrap()
        .text;
    assert!(
        first.starts_with("fmi2ExitInitializationMode: parameter solver.timeStep (vr 17)"),
        "{first}"
    );
    // The same time step set after the experiment at t = 1 with a valid one, and stepping: refused.
    let f = Fmu::new();
    // SAFETY: live component.
    let st = unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 1e6, fmi2False, 0.0) };
    assert_eq!(st, Status::Ok, "{}", f.last());
    assert_eq!(f.set_real(vr("solver.timeStep"), 1e-6), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.exit(), Status::Error);
    assert!(
        f.last().contains("startTime = 1e6 s refused"),
        "{}",
        f.last()
    );
}

/// A serialized state whose solver time step is 1e-20 or 1e300 (checksum fixed) is refused by
/// fmi2DeSerializeFMUstate, naming the parameter, within 1 s.
#[test]
fn deserialized_states_are_validated_like_parameters() {
    let f = Fmu::new();
    let dt = 0.000_987_654_321; // a distinctive valid step, to find in the bytes
    assert_eq!(f.set_real(vr("solver.timeStep"), dt), Status::Ok);
    f.init();
    assert_eq!(f.step(0.0, 0.01), Status::Ok, "{}", f.last());
    let b = f.serialize(f.get_state());
    let p = payload_offset();
    let pattern = dt.to_le_bytes();
    let at: Vec<usize> = (p..b.len() - 8)
        .filter(|&i| b[i..i + 8] == pattern)
        .collect();
    assert_eq!(at.len(), 1, "the parameters are serialized once");
    for bad in [1e-20f64, 1e300] {
        let mut m = b.clone();
        m[at[0]..at[0] + 8].copy_from_slice(&bad.to_le_bytes());
        let sum = fnv1a64(&m[p..]);
        m[p - 8..p].copy_from_slice(&sum.to_le_bytes());
        let (st, msg) = within_a_second(&format!("timeStep {bad:e}"), move || {
            let g = Fmu::new();
            let (st, h) = g.deserialize(&m);
            if st == Status::Ok {
                // SAFETY: live component, a state of this instance.
                unsafe { fmi2SetFMUstate(g.c, h) };
                return (g.step(0.01, 0.01), g.last());
            }
            (st, g.last())
        });
        assert_eq!(st, Status::Error, "timeStep {bad:e}");
        assert!(
            msg.starts_with("fmi2DeSerializeFMUstate: cannot read the serialized FMU state: parameter solver.timeStep (vr 17)"),
            "{msg}"
        );
    }
}
