//! The hostile suite, over the exported C functions: what a buggy or malicious host can send.
//!
//! - `abi_*`: the boundary itself without stepping the solver (fast; the subset run under Miri and valgrind):
//!   outputs into uninitialised memory, FMU-state handles (stale, foreign, garbage), the per-instance lock,
//!   impossible lengths.
//! - `fuzz_random_call_sequences`: a seeded random call sequence over all 34 functions.
//! - `mutated_serialized_states`: structural mutations of serialized states, checksum recomputed, each case
//!   under a watchdog.
//! - `two_hundred_live_instances`, `two_threads_during_a_step`, `a_callback_reentering_the_fmu_is_refused`.
//! - `timing_*`: the calls that once never returned, under a watchdog.
//! - `fallible_allocation_under_a_memory_limit`: a child process with RLIMIT_AS.
//!
//! Sizes: HOSTILE_FUZZ_CALLS (default 20000), HOSTILE_MUTATIONS (default 3000), HOSTILE_SLOWDOWN (time-limit
//! factor for valgrind/Miri, default 1).

// Under Miri only the `abi_*` tests exist; their helpers for the rest are unused there.
#![cfg_attr(miri, allow(dead_code, unused_imports))]

#[path = "hostile/harness.rs"]
mod harness;
use harness::*;

use std::collections::BTreeMap;
use std::ffi::{c_char, c_int, c_void, CString};
use std::mem::MaybeUninit;
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::{Duration, Instant};

const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
const FMI2_TERMINATED: c_int = 3;

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

// ================================================================================== the boundary (Miri subset)

/// fmi2Status is a C int: a status kind or boolean of any value is defined behaviour, and an output status is
/// written into memory that held garbage.
#[test]
fn abi_status_and_boolean_are_c_ints() {
    assert_eq!(size_of::<fmi2Status>(), size_of::<c_int>());
    assert_eq!(align_of::<fmi2Status>(), align_of::<c_int>());
    assert_eq!(fmi2Status(3), Status::Error);
    assert_eq!(format!("{:?}", fmi2Status(17)), "fmi2Status(17)");
    let f = Fmu::new();
    f.init_at_no_vault();
    // A boolean of 7 is fmi2True; it is read back as 1 into uninitialised memory.
    let release = vr("input.release");
    // SAFETY: live component; arrays of one; the outputs are writable ints.
    unsafe {
        assert_eq!(fmi2SetBoolean(f.c, &release, 1, &7), Status::Ok);
        let mut b = MaybeUninit::<fmi2Boolean>::uninit();
        assert_eq!(fmi2GetBoolean(f.c, &release, 1, b.as_mut_ptr()), Status::Ok);
        assert_eq!(b.assume_init(), fmi2True);
        // A status output is an int in host memory: refused here (no status in initializationMode), with the
        // output left alone.
        let mut st = MaybeUninit::new(fmi2Status(-77));
        assert_eq!(fmi2GetStatus(f.c, -5, st.as_mut_ptr()), Status::Error);
        assert_eq!(st.assume_init(), fmi2Status(-77));
        expect_last(
            &f,
            "fmi2GetStatus: Illegal call sequence: not allowed in state initializationMode (allowed in: \
             stepComplete, stepInProgress, stepFailed, terminated)",
        );
    }
}

impl Fmu {
    /// initializationMode: the values are readable without building the solver's vault.
    fn init_at_no_vault(&self) {
        assert_eq!(self.setup(0.0), Status::Ok);
        assert_eq!(self.enter(), Status::Ok);
    }
}

/// Outputs go into uninitialised host memory (FMI promises nothing else) and are written only on success.
#[test]
fn abi_outputs_into_uninitialised_memory() {
    let f = Fmu::new();
    f.init_at_no_vault();
    let vrs: Vec<u32> = [
        "pole.length",
        "pole.radius",
        "vaulter.mass",
        "gravity",
        "solver.timeStep",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    // More values than one chunk of the boundary's buffer: 3 chunks.
    let many: Vec<u32> = (0..(2 * CHUNK + 7)).map(|k| vrs[k % vrs.len()]).collect();
    let mut out: Vec<MaybeUninit<f64>> = Vec::with_capacity(many.len());
    // SAFETY: live component; `out` has capacity for `many.len()` values (uninitialised).
    unsafe {
        assert_eq!(
            fmi2GetReal(f.c, many.as_ptr(), many.len(), out.as_mut_ptr().cast()),
            Status::Ok
        );
        out.set_len(many.len());
    }
    // SAFETY: fmi2OK: every value was written.
    let got: Vec<f64> = out.iter().map(|x| unsafe { x.assume_init() }).collect();
    assert_eq!(got[0], got[vrs.len()]);
    assert_eq!(got[2 * CHUNK + 6], got[(2 * CHUNK + 6) % vrs.len()]);
    assert_eq!(got[4], 1e-3); // solver.timeStep default
    let mut n = MaybeUninit::<fmi2Integer>::uninit();
    let ne = vr("pole.nElements");
    // SAFETY: live component, one writable int.
    unsafe {
        assert_eq!(fmi2GetInteger(f.c, &ne, 1, n.as_mut_ptr()), Status::Ok);
        assert_eq!(n.assume_init(), 40);
    }
    // A failing get writes nothing: the buffer keeps its canary.
    let mut canary = [f64::from_bits(0x7ff8_dead_beef_0001); 3];
    let bad = [vrs[0], 99_999, vrs[1]];
    // SAFETY: arrays of three.
    let st = unsafe { fmi2GetReal(f.c, bad.as_ptr(), 3, canary.as_mut_ptr()) };
    assert_eq!(st, Status::Error);
    assert!(canary.iter().all(|x| x.to_bits() == 0x7ff8_dead_beef_0001));
    #[cfg(not(miri))]
    assert_eq!(f.last(), "fmi2GetReal: unknown value reference 99999");
    // Status outputs into uninitialised memory.
    let g = Fmu::new();
    g.init_at_no_vault();
    // SAFETY: live component; one writable value each.
    unsafe {
        let mut t = MaybeUninit::<f64>::uninit();
        // Not allowed in initializationMode: an error, nothing written.
        assert_eq!(
            fmi2GetRealStatus(g.c, FMI2_LAST_SUCCESSFUL_TIME, t.as_mut_ptr()),
            Status::Error
        );
        let mut size = MaybeUninit::<usize>::uninit();
        let mut s: fmi2FMUstate = null_mut();
        let h = Fmu::new();
        h.init_at_no_vault();
        assert_eq!(fmi2GetFMUstate(h.c, &mut s), Status::Ok);
        assert_eq!(
            fmi2SerializedFMUstateSize(h.c, s, size.as_mut_ptr()),
            Status::Ok
        );
        let size = size.assume_init();
        assert!(size > 100, "{size}");
        // The serialization buffer is uninitialised malloc'ed memory.
        let mut buf: Vec<MaybeUninit<u8>> = Vec::with_capacity(size);
        assert_eq!(
            fmi2SerializeFMUstate(h.c, s, buf.as_mut_ptr().cast::<c_char>(), size),
            Status::Ok
        );
        buf.set_len(size);
        let bytes: Vec<u8> = buf.iter().map(|b| b.assume_init()).collect();
        assert_eq!(&bytes[..8], b"PVFMUST\0");
        let (st, s2) = h.deserialize(&bytes);
        assert_eq!(st, Status::Ok);
        assert_eq!(fmi2SetFMUstate(h.c, s2), Status::Ok);
        // The wrong size, even an absurd one, is refused without touching (or allocating) the buffer.
        assert_eq!(
            fmi2SerializeFMUstate(h.c, s, buf.as_mut_ptr().cast::<c_char>(), size - 1),
            Status::Error
        );
        #[cfg(not(miri))]
        assert_eq!(
            h.last(),
            format!(
                "fmi2SerializeFMUstate: size {} is not the serialized size {size} (fmi2SerializedFMUstateSize)",
                size - 1
            )
        );
        assert_eq!(fmi2Reset(h.c), Status::Ok);
        assert_eq!(
            fmi2SerializeFMUstate(h.c, s, buf.as_mut_ptr().cast::<c_char>(), usize::MAX / 2),
            Status::Error
        );
        #[cfg(not(miri))]
        assert_eq!(
            h.last(),
            format!(
                "fmi2SerializeFMUstate: size {} is not the serialized size {size} (fmi2SerializedFMUstateSize)",
                usize::MAX / 2
            )
        );
    }
}

fn expect_last(f: &Fmu, text: &str) {
    #[cfg(not(miri))]
    {
        let m = f.messages();
        let last = m.last().expect("a message");
        assert_eq!(last.status, Status::Error);
        assert_eq!(last.category, "logStatusError");
        assert_eq!(last.text, text);
    }
    #[cfg(miri)]
    let _ = (f, text);
}

/// FMU-state handles come from a table with generations: freed, foreign and garbage handles are refused with a
/// message naming them, the instance moves to `error` as for any error, and a live handle still works.
#[test]
fn abi_stale_foreign_and_garbage_state_handles() {
    let f = Fmu::new();
    let g = Fmu::new();
    // In `instantiated`: no vault, no solver.
    let s1 = f.get_state();
    assert_eq!(s1 as usize & 1, 1, "handles are odd: never an address");
    let mut h = s1;
    // SAFETY: live components; handles are only looked up.
    unsafe {
        assert_eq!(fmi2FreeFMUstate(f.c, &mut h), Status::Ok);
        assert!(h.is_null());
        // The slot is reused with a new generation: a different handle; the old one stays refused.
        let s2 = f.get_state();
        assert_ne!(s2, s1);
        assert_eq!(ffi_live(&f), 1);
        let stale = format!(
            "FMUstate {s1:p} is not an FMU state of this instance any more: it was freed by fmi2FreeFMUstate \
             (stale handle)"
        );
        assert_eq!(fmi2SetFMUstate(f.c, s1), Status::Error);
        expect_last(&f, &format!("fmi2SetFMUstate: {stale}"));
        // The instance is in `error` now, as after any error: only reset/set-state/free continue.
        assert_eq!(fmi2EnterInitializationMode(f.c), Status::Error);
        expect_last(
            &f,
            "fmi2EnterInitializationMode: Illegal call sequence: not allowed in state error (allowed in: \
             instantiated)",
        );
        assert_eq!(fmi2SetFMUstate(f.c, s2), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(f.c), Status::Ok);
        assert_eq!(fmi2Reset(f.c), Status::Ok);

        let mut stale_h = s1;
        assert_eq!(fmi2FreeFMUstate(f.c, &mut stale_h), Status::Error);
        assert_eq!(stale_h, s1, "a refused handle is left as it was");
        expect_last(&f, &format!("fmi2FreeFMUstate: *{stale}"));
        assert_eq!(fmi2Reset(f.c), Status::Ok);
        assert_eq!(fmi2GetFMUstate(f.c, &mut stale_h), Status::Error);
        expect_last(&f, &format!("fmi2GetFMUstate: *{stale}"));
        assert_eq!(fmi2Reset(f.c), Status::Ok);
        let mut n = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(f.c, s1, &mut n), Status::Error);
        expect_last(&f, &format!("fmi2SerializedFMUstateSize: {stale}"));
        assert_eq!(n, 0);
        assert_eq!(fmi2Reset(f.c), Status::Ok);

        // Another instance's handle, and garbage: a stack address, an odd number, all ones.
        let gs = g.get_state();
        let mut local = 0u64;
        for foreign in [
            gs,
            &mut local as *mut u64 as fmi2FMUstate,
            std::ptr::without_provenance_mut(0x1234_5677),
            std::ptr::without_provenance_mut(usize::MAX),
        ] {
            assert_eq!(fmi2SetFMUstate(f.c, foreign), Status::Error, "{foreign:p}");
            expect_last(
                &f,
                &format!(
                    "fmi2SetFMUstate: FMUstate {foreign:p} is not an FMU state of this instance (not a handle \
                     it handed out, or of another instance)"
                ),
            );
            assert_eq!(fmi2Reset(f.c), Status::Ok);
        }
        assert_eq!(local, 0, "a foreign handle is never dereferenced");
        // The live handles still work, in both instances.
        assert_eq!(fmi2SetFMUstate(f.c, s2), Status::Ok);
        assert_eq!(fmi2SetFMUstate(g.c, gs), Status::Ok);
        let mut s2m = s2;
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s2m), Status::Ok);
        assert_eq!(ffi_live(&f), 0);
        // Many states: each a distinct handle; all freed.
        let mut hs: Vec<fmi2FMUstate> = (0..50).map(|_| f.get_state()).collect();
        let mut sorted = hs.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), 50);
        for h in &mut hs {
            assert_eq!(fmi2FreeFMUstate(f.c, h), Status::Ok);
        }
        assert_eq!(ffi_live(&f), 0);
    }
}

fn ffi_live(f: &Fmu) -> usize {
    // SAFETY: live component, not in a call.
    unsafe { live_fmu_states::<PoleVault>(f.c) }.expect("a component")
}

/// Lengths no array can have, NULL and misaligned arrays: refused with a message, nothing read.
#[test]
fn abi_impossible_lengths_and_pointers() {
    let f = Fmu::new();
    f.init_at_no_vault();
    let vrs = [vr("pole.length")];
    let x = [5.0f64];
    // SAFETY: live component; the pointers are valid for one element and the lengths are rejected before any
    // element beyond the first could be read.
    unsafe {
        assert_eq!(
            fmi2SetReal(f.c, vrs.as_ptr(), usize::MAX / 4, x.as_ptr()),
            Status::Error
        );
        expect_last(
            &f,
            &format!(
                "fmi2SetReal: argument vr[] cannot be an array of {} values at {:p} (too long or misaligned)",
                usize::MAX / 4,
                vrs.as_ptr()
            ),
        );
        assert_eq!(fmi2Reset(f.c), Status::Ok);
        f.init_at_no_vault();
        let bytes = [0u8; 16];
        let misaligned = bytes.as_ptr().add(1).cast::<fmi2Real>();
        assert_eq!(fmi2SetReal(f.c, vrs.as_ptr(), 1, misaligned), Status::Error);
        expect_last(
            &f,
            &format!(
                "fmi2SetReal: argument value[] cannot be an array of 1 values at {misaligned:p} (too long or \
                 misaligned)"
            ),
        );
        assert_eq!(fmi2Reset(f.c), Status::Ok);
        f.init_at_no_vault();
        // A category count no memory can hold: refused before a single category is read.
        let cats = [c"logSolver".as_ptr()];
        assert_eq!(
            fmi2SetDebugLogging(f.c, 1, usize::MAX / 8, cats.as_ptr()),
            Status::Error
        );
        expect_last(
            &f,
            &format!(
                "fmi2SetDebugLogging: out of memory: cannot copy {} log categories",
                usize::MAX / 8
            ),
        );
        assert_eq!(fmi2Reset(f.c), Status::Ok);
        // A huge unknown category is cut in the message.
        let long = CString::new("x".repeat(10_000)).unwrap();
        let cats = [long.as_ptr()];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()), Status::Error);
        #[cfg(not(miri))]
        assert!(f
            .last()
            .contains(&format!("{}… (10000 bytes)", "x".repeat(MAX_ECHOED_STRING))));
        #[cfg(not(miri))]
        assert!(f.last().len() < 1000, "{}", f.last().len());
        // A garbage component: NULL, misaligned, no magic.
        let zeros = [0u64; 8];
        assert_eq!(fmi2Reset(null_mut()), Status::Error);
        assert_eq!(fmi2Reset(zeros.as_ptr() as fmi2Component), Status::Error);
        assert_eq!(
            fmi2Reset((zeros.as_ptr() as *const u8).add(1) as fmi2Component),
            Status::Error
        );
        fmi2FreeInstance(zeros.as_ptr() as fmi2Component);
        assert_eq!(zeros, [0u64; 8]);
    }
    // Instantiate: a 1 MB GUID and a 1 MB resource location are cut in the messages, not copied whole.
    let sink = Box::<Sink>::default();
    let functions = Box::new(callbacks(&sink));
    let big = CString::new("{".repeat(1 << 20)).unwrap();
    let long_uri = CString::new(format!("file:///{}", "a".repeat(1 << 20))).unwrap();
    // SAFETY: valid strings and callbacks.
    unsafe {
        let c = fmi2Instantiate(
            c"n".as_ptr(),
            CO_SIMULATION,
            big.as_ptr(),
            null(),
            &*functions,
            0,
            0,
        );
        assert!(c.is_null());
        let c = fmi2Instantiate(
            c"n".as_ptr(),
            CO_SIMULATION,
            CString::new(GUID).unwrap().as_ptr(),
            long_uri.as_ptr(),
            &*functions,
            0,
            0,
        );
        assert!(!c.is_null());
        fmi2FreeInstance(c);
    }
    #[cfg(not(miri))]
    {
        let m = sink.msgs.lock().unwrap();
        assert_eq!(m.len(), 2, "{m:?}");
        assert!(
            m[0].text.starts_with("fmi2Instantiate: wrong GUID \"{{{{"),
            "{}",
            &m[0].text[..60]
        );
        assert!(m[0].text.contains(&format!("… ({} bytes)", 1 << 20)));
        assert!(m[0].text.len() < 1000);
        assert_eq!(m[1].status, Status::Warning);
        assert!(
            m[1].text.contains("using the built-in reference vault"),
            "{}",
            m[1].text
        );
        assert!(m[1].text.len() < 2000);
    }
}

/// A second thread calling the instance while its owner is inside a call gets fmi2Error at once (no blocking,
/// no crash); the owner finishes its call and continues as if nothing happened. The owner is held inside the
/// call by the boundary's own guard (no solver needed: runs under Miri).
#[test]
fn abi_second_thread_is_refused_and_the_owner_continues() {
    let f = Arc::new(Fmu::new());
    let (inside_tx, inside_rx) = mpsc::channel();
    let (go_tx, go_rx) = mpsc::channel::<()>();
    let owner = {
        let f = f.clone();
        std::thread::spawn(move || {
            // SAFETY: live component.
            unsafe {
                guard::<PoleVault>(f.c, "fmi2DoStep", |_| {
                    inside_tx.send(()).unwrap();
                    go_rx.recv().unwrap();
                    fmi2OK
                })
            }
        })
    };
    inside_rx.recv().unwrap();
    let x = 5.5f64;
    let l = vr("pole.length");
    let t0 = Instant::now();
    // SAFETY: live component; arrays of one.
    unsafe {
        assert_eq!(fmi2SetReal(f.c, &l, 1, &x), Status::Error);
        expect_last(
            &f,
            "fmi2SetReal: instance \"hostile\" is already in a call on another thread; the call is refused and \
             the instance is unchanged (an FMU instance must not be called from two threads at the same time)",
        );
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(f.c, &mut s), Status::Error);
        assert!(s.is_null());
        // Freeing an instance that is in a call is refused too (it stays alive).
        fmi2FreeInstance(f.c);
        #[cfg(not(miri))]
        assert!(f.last().starts_with(
            "fmi2FreeInstance: instance \"hostile\" is already in a call on another thread"
        ));
    }
    assert!(
        t0.elapsed() < Duration::from_secs(10 * u64::from(slowdown())),
        "no blocking"
    );
    go_tx.send(()).unwrap();
    assert_eq!(owner.join().unwrap(), Status::Ok);
    // The owner's instance is untouched and usable: still `instantiated`, the parameter not set.
    assert_eq!(f.set_real(l, 4.2), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.get_real(l), (Status::Ok, 4.2));
}

// ================================================================================== threads with the solver

/// Two threads on one instance during a real step (the logger holds the owner inside fmi2DoStep while the other
/// thread calls): the intruder gets fmi2Error, the step completes and the results are bit-identical to an
/// undisturbed instance's.
#[cfg(not(miri))]
#[test]
fn two_threads_during_a_step() {
    let f = Fmu::try_new("owner", true).unwrap();
    let reference = Fmu::try_new("owner", true).unwrap();
    f.init();
    reference.init();
    let c = f.c as usize;
    let intruder_statuses = Arc::new(Mutex::new(Vec::new()));
    let owner_thread = std::thread::current().id();
    {
        let statuses = intruder_statuses.clone();
        let fired = AtomicBool::new(false);
        f.set_hook(Some(Box::new(move |m: &Msg| {
            if m.thread != owner_thread || fired.swap(true, Ordering::SeqCst) {
                return;
            }
            // The owner is inside fmi2DoStep (it is logging); another thread calls now.
            let st = std::thread::scope(|s| {
                s.spawn(|| {
                    let c = c as fmi2Component;
                    let mut x = 0.0;
                    let v = vr("mass.x");
                    // SAFETY: the live component (deliberately used concurrently: that is the test).
                    unsafe {
                        vec![
                            fmi2GetReal(c, &v, 1, &mut x),
                            fmi2DoStep(c, 0.0, 0.01, 1),
                            fmi2Reset(c),
                            fmi2SetupExperiment(c, 0, 0.0, 1e13, 0, 0.0),
                        ]
                    }
                })
                .join()
                .unwrap()
            });
            statuses.lock().unwrap().extend(st);
        })));
    }
    let outs: Vec<u32> = ["mass.x", "mass.y", "mass.vx", "mass.vy", "pole.tipForce"]
        .iter()
        .filter_map(|n| by_name(n).map(|v| v.vr))
        .collect();
    let mut t = 0.0;
    for _ in 0..5 {
        assert_eq!(f.step(t, 0.01), Status::Ok, "{}", f.last());
        assert_eq!(reference.step(t, 0.01), Status::Ok);
        t += 0.01;
        for &o in &outs {
            assert_eq!(f.get_real(o).1.to_bits(), reference.get_real(o).1.to_bits());
        }
    }
    assert_eq!(
        *intruder_statuses.lock().unwrap(),
        vec![Status::Error; 4],
        "the intruder is refused"
    );
    let refused: Vec<Msg> = f
        .messages()
        .into_iter()
        .filter(|m| m.thread != owner_thread)
        .collect();
    assert_eq!(refused.len(), 4, "{refused:?}");
    for (m, func) in refused.iter().zip([
        "fmi2GetReal",
        "fmi2DoStep",
        "fmi2Reset",
        "fmi2SetupExperiment",
    ]) {
        assert_eq!(m.status, Status::Error);
        assert_eq!(
            m.text,
            format!(
                "{func}: instance \"owner\" is already in a call on another thread; the call is refused and the \
                 instance is unchanged (an FMU instance must not be called from two threads at the same time)"
            )
        );
    }
}

/// A logger that calls back into the instance it is logging for gets fmi2Error (no deadlock, no aliasing).
#[cfg(not(miri))]
#[test]
fn a_callback_reentering_the_fmu_is_refused() {
    let f = Fmu::try_new("re", false).unwrap();
    let c = f.c as usize;
    let got = Arc::new(Mutex::new(None));
    {
        let got = got.clone();
        f.set_hook(Some(Box::new(move |_m: &Msg| {
            let mut g = got.lock().unwrap();
            if g.is_none() {
                // SAFETY: the live component, re-entered from its own logger (that is the test).
                *g = Some(unsafe { fmi2Reset(c as fmi2Component) });
            }
        })));
    }
    f.clear();
    // An error makes the FMU log; the logger re-enters.
    assert_eq!(f.set_real(99_999, 1.0), Status::Error);
    assert_eq!(*got.lock().unwrap(), Some(Status::Error));
    let m = f.messages();
    assert_eq!(m.len(), 2, "{m:?}");
    assert_eq!(m[0].text, "fmi2SetReal: unknown value reference 99999");
    assert_eq!(
        m[1].text,
        "fmi2Reset: instance \"re\" is already in a call on this thread (re-entered from a callback); the call \
         is refused and the instance is unchanged"
    );
    f.set_hook(None);
    assert_eq!(unsafe { fmi2Reset(f.c) }, Status::Ok);
}

/// 200 live instances at once, each stepped: all independent and identical.
#[cfg(not(miri))]
#[test]
fn two_hundred_live_instances() {
    let fmus: Vec<Fmu> = (0..200)
        .map(|k| Fmu::try_new(&format!("i{k}"), false).expect("instantiate"))
        .collect();
    for f in &fmus {
        f.init();
    }
    let x = vr("mass.x");
    let mut first = None;
    for f in &fmus {
        assert_eq!(f.step(0.0, 0.01), Status::Ok, "{}", f.last());
        let (st, v) = f.get_real(x);
        assert_eq!(st, Status::Ok);
        assert_eq!(*first.get_or_insert(v.to_bits()), v.to_bits());
    }
    // Every instance has its own state table: a state of one is foreign to the others.
    let s0 = fmus[0].get_state();
    // SAFETY: live components.
    unsafe {
        assert_eq!(fmi2SetFMUstate(fmus[199].c, s0), Status::Error);
        assert_eq!(fmi2SetFMUstate(fmus[0].c, s0), Status::Ok);
    }
    for (k, f) in fmus.iter().enumerate() {
        assert!(
            f.messages().iter().all(|m| m.status != Status::Fatal),
            "instance {k}"
        );
    }
}

// ================================================================================== the call-sequence fuzzer

const FUNCS: &[&str] = &[
    "fmi2SetDebugLogging",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
    "fmi2FreeInstance+fmi2Instantiate",
    "garbage component",
    "fmi2Reset+SetupExperiment+EnterInit+ExitInit",
];

struct Fuzz {
    rng: Rng,
    fmus: Vec<Fmu>,
    /// Handles ever handed out (live, freed, of other instances): the fuzzer passes any of them anywhere.
    handles: Vec<fmi2FMUstate>,
    blobs: Vec<Vec<u8>>,
    vrs: Vec<u32>,
}

const REALS: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    5e-324,
    f64::MAX,
];

impl Fuzz {
    fn vr_list(&mut self, n: usize) -> Vec<u32> {
        (0..n)
            .map(|_| {
                if self.rng.chance(90) {
                    let k = self.rng.below(self.vrs.len());
                    self.vrs[k]
                } else {
                    self.rng.pick(&[0, 9_999, u32::MAX, 299, 1_000])
                }
            })
            .collect()
    }

    fn real_for(&mut self, v: u32) -> f64 {
        // Values that are valid but make a step arbitrarily long (a solver step of 5e-324, 1000 elements) are
        // the timing cases, tested on their own below; the fuzzer probes validity, not patience.
        match v {
            17 => self
                .rng
                .pick(&[1e-3, 2e-3, 0.0, -1.0, f64::NAN, f64::INFINITY]),
            _ => {
                if self.rng.chance(50) {
                    self.rng.pick(REALS)
                } else {
                    self.rng
                        .pick(&[0.1, 0.3, 4.5, 9.0, 80.0, 36e9, 0.02, 0.003])
                }
            }
        }
    }

    fn handle(&mut self) -> fmi2FMUstate {
        if self.handles.is_empty() || self.rng.chance(10) {
            self.rng.pick(&[
                null_mut(),
                std::ptr::without_provenance_mut(0x1235),
                std::ptr::without_provenance_mut(8),
            ])
        } else {
            let k = self.rng.below(self.handles.len());
            self.handles[k]
        }
    }

    /// One call; its name and status.
    fn call(&mut self, k: usize) -> (&'static str, fmi2Status) {
        // The protocol moves more often than the rest, so that the sequence gets to stepComplete and steps.
        let op = match self.rng.below(100) {
            0..=4 => 32,
            5..=14 => 23,
            15..=21 => 3,
            22..=27 => 2,
            28..=31 => 5,
            32..=35 => 14,
            36..=39 => 15,
            _ => self.rng.below(FUNCS.len()),
        };
        let name = FUNCS[op];
        let c = self.fmus[k].c;
        let n = self.rng.pick(&[0usize, 1, 1, 1, 2, 3, 5]);
        let null_arrays = self.rng.chance(5);
        let vrs = self.vr_list(n);
        let vp = if null_arrays && n > 0 {
            null()
        } else {
            vrs.as_ptr()
        };
        // SAFETY: `c` is live; every non-NULL array has `n` elements; outputs are writable.
        let st = unsafe {
            match op {
                0 => {
                    let on = self.rng.below(2) as c_int * (1 + self.rng.below(3) as c_int);
                    // Never switch logStatusError off: every error must stay visible (checked below).
                    let names: &[&std::ffi::CStr] = if on != 0 {
                        &[
                            c"logSolver",
                            c"logEvents",
                            c"logStatusWarning",
                            c"logStatusError",
                            c"bogus",
                        ]
                    } else {
                        &[c"logSolver", c"logEvents", c"bogus"]
                    };
                    let cats: Vec<*const c_char> =
                        (0..n).map(|_| self.rng.pick(names).as_ptr()).collect();
                    let p = if null_arrays && n > 0 {
                        null()
                    } else {
                        cats.as_ptr()
                    };
                    fmi2SetDebugLogging(c, on, n, p)
                }
                1 => {
                    let start = self
                        .rng
                        .pick(&[0.0, 0.0, 1.0, -5.0, f64::NAN, f64::INFINITY]);
                    let stop = self.rng.pick(&[10.0, 0.5, -1.0, f64::NAN]);
                    fmi2SetupExperiment(
                        c,
                        self.rng.below(2) as c_int,
                        self.rng.pick(REALS),
                        start,
                        self.rng.below(2) as c_int,
                        stop,
                    )
                }
                2 => fmi2EnterInitializationMode(c),
                3 => fmi2ExitInitializationMode(c),
                4 => fmi2Terminate(c),
                5 => fmi2Reset(c),
                6 => {
                    let mut out = vec![MaybeUninit::<f64>::uninit(); n];
                    let op = if null_arrays {
                        null_mut()
                    } else {
                        out.as_mut_ptr().cast()
                    };
                    fmi2GetReal(c, vp, n, op)
                }
                7 => {
                    let mut out = vec![MaybeUninit::<c_int>::uninit(); n];
                    fmi2GetInteger(c, vp, n, out.as_mut_ptr().cast())
                }
                8 => {
                    let mut out = vec![MaybeUninit::<c_int>::uninit(); n];
                    fmi2GetBoolean(c, vp, n, out.as_mut_ptr().cast())
                }
                9 => {
                    let mut out = vec![MaybeUninit::<fmi2String>::uninit(); n];
                    fmi2GetString(c, vp, n, out.as_mut_ptr().cast())
                }
                10 => {
                    let xs: Vec<f64> = vrs.clone().iter().map(|&v| self.real_for(v)).collect();
                    fmi2SetReal(c, vp, n, xs.as_ptr())
                }
                11 => {
                    let xs: Vec<c_int> = (0..n)
                        .map(|_| {
                            self.rng
                                .pick(&[-1, 0, 1, 2, 3, 10, 40, 1001, i32::MIN, i32::MAX])
                        })
                        .collect();
                    fmi2SetInteger(c, vp, n, xs.as_ptr())
                }
                12 => {
                    let xs: Vec<c_int> = (0..n).map(|_| self.rng.pick(&[0, 1, -7, 2])).collect();
                    fmi2SetBoolean(c, vp, n, xs.as_ptr())
                }
                13 => {
                    let xs: Vec<fmi2String> = (0..n).map(|_| c"s".as_ptr()).collect();
                    fmi2SetString(c, vp, n, xs.as_ptr())
                }
                14 => {
                    let mut h = if self.rng.chance(70) {
                        null_mut()
                    } else {
                        self.handle()
                    };
                    let st = fmi2GetFMUstate(c, if null_arrays { null_mut() } else { &mut h });
                    if st == Status::Ok && !h.is_null() {
                        self.handles.push(h);
                    }
                    st
                }
                15 => fmi2SetFMUstate(c, self.handle()),
                16 => {
                    let mut h = self.handle();
                    fmi2FreeFMUstate(c, if null_arrays { null_mut() } else { &mut h })
                }
                17 => {
                    let mut size = MaybeUninit::<usize>::uninit();
                    fmi2SerializedFMUstateSize(
                        c,
                        self.handle(),
                        if null_arrays {
                            null_mut()
                        } else {
                            size.as_mut_ptr()
                        },
                    )
                }
                18 => {
                    let h = self.handle();
                    let mut size = 0usize;
                    let _ = fmi2SerializedFMUstateSize(c, h, &mut size);
                    let size = match self.rng.below(4) {
                        0 => size.saturating_sub(1),
                        1 => size + 1,
                        _ => size,
                    };
                    let mut buf: Vec<MaybeUninit<u8>> = Vec::with_capacity(size);
                    let st = fmi2SerializeFMUstate(c, h, buf.as_mut_ptr().cast(), size);
                    if st == Status::Ok {
                        buf.set_len(size);
                        let b: Vec<u8> = buf.iter().map(|b| b.assume_init()).collect();
                        if self.blobs.len() < 50 {
                            self.blobs.push(b);
                        }
                    }
                    st
                }
                19 => {
                    let mut blob = if self.blobs.is_empty() || self.rng.chance(20) {
                        (0..self.rng.below(200))
                            .map(|_| self.rng.next() as u8)
                            .collect()
                    } else {
                        let k = self.rng.below(self.blobs.len());
                        self.blobs[k].clone()
                    };
                    if self.rng.chance(20) && !blob.is_empty() {
                        let p = self.rng.below(blob.len());
                        blob[p] ^= 1 + (self.rng.next() % 255) as u8;
                    }
                    let mut h: fmi2FMUstate = null_mut();
                    let st = fmi2DeSerializeFMUstate(c, blob.as_ptr().cast(), blob.len(), &mut h);
                    if st == Status::Ok {
                        self.handles.push(h);
                    }
                    st
                }
                20 => {
                    let mut out = vec![0.0; n];
                    let dv = vec![1.0; n];
                    fmi2GetDirectionalDerivative(c, vp, n, vp, n, dv.as_ptr(), out.as_mut_ptr())
                }
                21 => {
                    let order: Vec<c_int> =
                        (0..n).map(|_| self.rng.pick(&[1, 1, 0, 2, -1])).collect();
                    let xs: Vec<f64> = (0..n).map(|_| self.rng.pick(REALS)).collect();
                    fmi2SetRealInputDerivatives(c, vp, n, order.as_ptr(), xs.as_ptr())
                }
                22 => {
                    let order: Vec<c_int> = (0..n).map(|_| self.rng.pick(&[1, 1, 0, 2])).collect();
                    let mut out = vec![MaybeUninit::<f64>::uninit(); n];
                    fmi2GetRealOutputDerivatives(c, vp, n, order.as_ptr(), out.as_mut_ptr().cast())
                }
                23 => {
                    let mut t = 0.0;
                    let _ = fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t);
                    let cur = if self.rng.chance(90) {
                        t
                    } else {
                        self.rng.pick(REALS)
                    };
                    let h = if self.rng.chance(75) {
                        self.rng.pick(&[0.001, 0.005, 0.01, 0.02])
                    } else {
                        self.rng.pick(&[0.0, -0.01, f64::NAN, f64::INFINITY, -0.0])
                    };
                    fmi2DoStep(c, cur, h, self.rng.below(2) as c_int)
                }
                24 => fmi2CancelStep(c),
                25 => {
                    let mut s = MaybeUninit::<fmi2Status>::uninit();
                    fmi2GetStatus(c, self.rng.pick(&[0, 1, 2, 3, 4, -1]), s.as_mut_ptr())
                }
                26 => {
                    let mut x = MaybeUninit::<f64>::uninit();
                    fmi2GetRealStatus(c, self.rng.pick(&[0, 1, 2, 3, 99]), x.as_mut_ptr())
                }
                27 => {
                    let mut x = MaybeUninit::<c_int>::uninit();
                    fmi2GetIntegerStatus(c, self.rng.pick(&[0, 1, 2, 3]), x.as_mut_ptr())
                }
                28 => {
                    let mut x = MaybeUninit::<c_int>::uninit();
                    fmi2GetBooleanStatus(
                        c,
                        self.rng.pick(&[0, 1, 2, 3, FMI2_TERMINATED]),
                        x.as_mut_ptr(),
                    )
                }
                29 => {
                    let mut x = MaybeUninit::<fmi2String>::uninit();
                    fmi2GetStringStatus(c, self.rng.pick(&[0, 1, 2, 3]), x.as_mut_ptr())
                }
                30 => {
                    if self.rng.chance(20) {
                        self.fmus[k] = Fmu::try_new(&format!("fuzz{k}"), self.rng.chance(50))
                            .expect("instantiate");
                    }
                    fmi2OK
                }
                31 => {
                    let junk = [self.rng.next(), 0, 0, 0];
                    fmi2Reset(junk.as_ptr() as fmi2Component)
                }
                _ => {
                    // The protocol to stepComplete at t = 0, so that the sequence steps (the last status counts).
                    let _ = fmi2Reset(c);
                    let _ = fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
                    let _ = fmi2EnterInitializationMode(c);
                    fmi2ExitInitializationMode(c)
                }
            }
        };
        (name, st)
    }
}

#[cfg(not(miri))]
#[test]
fn fuzz_random_call_sequences() {
    let calls = env_usize("HOSTILE_FUZZ_CALLS", 20_000);
    let seed = env_usize("HOSTILE_SEED", 0x9E37_79B9) as u64;
    let limit = Duration::from_secs(240 * u64::from(slowdown()));
    let progress = Arc::new(AtomicUsize::new(0));
    let last_call = Arc::new(Mutex::new(String::new()));
    let (p2, l2) = (progress.clone(), last_call.clone());
    let result = within(limit, move || {
        let vrs = polevault_fmu::VARIABLES.iter().map(|v| v.vr).collect();
        let mut fz = Fuzz {
            rng: Rng(seed | 1),
            fmus: (0..3)
                .map(|k| Fmu::try_new(&format!("fuzz{k}"), k == 0).unwrap())
                .collect(),
            handles: Vec::new(),
            blobs: Vec::new(),
            vrs,
        };
        let mut counts: BTreeMap<&'static str, [u64; 6]> = BTreeMap::new();
        let mut problems = Vec::new();
        let mut k = 0;
        for n in 0..calls {
            // Runs of calls on one instance.
            if fz.rng.chance(20) {
                k = fz.rng.below(fz.fmus.len());
            }
            let before = fz.fmus[k].count();
            let (name, st) = fz.call(k);
            *l2.lock().unwrap() = format!("call {n}: {name} on instance {k}");
            p2.store(n + 1, Ordering::Relaxed);
            let Some(s) = st.status() else {
                problems.push(format!("call {n}: {name} returned {st:?}, no fmi2Status"));
                continue;
            };
            counts.entry(name).or_default()[s as usize] += 1;
            if st == Status::Fatal || st == Status::Pending {
                problems.push(format!(
                    "call {n}: {name} returned {st:?}: {}",
                    fz.fmus[k].last()
                ));
            }
            // Every error on an instance is logged, naming the function (garbage components have no logger).
            if st == Status::Error
                && name != "garbage component"
                && !name.starts_with("fmi2FreeInstance")
            {
                let m = fz.fmus[k].messages();
                let new: Vec<&Msg> = m[before.min(m.len())..]
                    .iter()
                    .filter(|m| m.status == Status::Error)
                    .collect();
                if !new.iter().any(|m| m.text.starts_with(name)) {
                    problems.push(format!(
                        "call {n}: {name} returned fmi2Error without a message naming it: {new:?}"
                    ));
                }
            }
            // Keep the message logs small.
            for f in &fz.fmus {
                if f.count() > 1000 {
                    f.clear();
                }
            }
        }
        (counts, problems)
    });
    let (counts, problems) = match result {
        Ok(((c, p), took)) => {
            println!(
                "fuzzer: {calls} calls, seed {seed:#x}, {:.1} s",
                took.as_secs_f64()
            );
            (c, p)
        }
        Err(_) => panic!(
            "fuzzer hang: no return within {limit:?}; {} calls done, last: {}",
            progress.load(Ordering::Relaxed),
            last_call.lock().unwrap()
        ),
    };
    let mut total = [0u64; 6];
    println!(
        "{:<36} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}",
        "function", "OK", "Warning", "Discard", "Error", "Fatal", "Pending"
    );
    for (name, c) in &counts {
        println!(
            "{name:<36} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}",
            c[0], c[1], c[2], c[3], c[4], c[5]
        );
        for i in 0..6 {
            total[i] += c[i];
        }
    }
    println!(
        "{:<36} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}",
        "total", total[0], total[1], total[2], total[3], total[4], total[5]
    );
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
    assert_eq!(total.iter().sum::<u64>(), calls as u64);
    // The sequence reaches the interesting states: steps succeed, states round-trip, errors happen (the
    // thresholds scale with the number of calls; 20,000 calls give about 200 successful steps).
    let ok = |f: &str| counts.get(f).map_or(0, |c| c[0]);
    let at_least = |per_20000: usize| (per_20000 * calls / 20_000).max(1) as u64;
    assert!(
        ok("fmi2DoStep") >= at_least(50),
        "{:?}",
        counts.get("fmi2DoStep")
    );
    assert!(
        ok("fmi2DeSerializeFMUstate") >= at_least(50),
        "{:?}",
        counts.get("fmi2DeSerializeFMUstate")
    );
    assert!(
        ok("fmi2SetFMUstate") >= at_least(10),
        "{:?}",
        counts.get("fmi2SetFMUstate")
    );
    assert!(
        total[0] >= at_least(1000) && total[3] >= at_least(1000),
        "{total:?}"
    );
}

// ================================================================================== mutated serialized states

#[derive(Default, Debug)]
struct MutationCounts {
    cases: usize,
    accepted: usize,
    rejected: usize,
    restored: usize,
    stepped: usize,
    discarded: usize,
    hangs: usize,
    crashes: usize,
}

/// The base states: one in initializationMode (no vault) and one in stepComplete after 5 steps.
fn base_states() -> Vec<Vec<u8>> {
    let f = Fmu::new();
    f.init_at_no_vault();
    let a = f.serialize(f.get_state());
    assert_eq!(f.exit(), Status::Ok);
    let mut t = 0.0;
    for _ in 0..5 {
        assert_eq!(f.step(t, 0.01), Status::Ok);
        t += 0.01;
    }
    let b = f.serialize(f.get_state());
    vec![a, b]
}

/// A structural mutation of `payload` (and its description).
fn mutate(rng: &mut Rng, payload: &[u8]) -> (String, Vec<u8>) {
    let mut p = payload.to_vec();
    let len = p.len();
    let pos = rng.below(len.max(1));
    let desc;
    match rng.below(8) {
        0 => {
            let x = 1 + (rng.next() % 255) as u8;
            p[pos] ^= x;
            desc = format!("xor byte {pos} with {x:#x}");
        }
        1 => {
            let x = rng.pick(&[0u8, 1, 2, 3, 7, 8, 0x7f, 0x80, 0xfe, 0xff]);
            p[pos] = x;
            desc = format!("set byte {pos} to {x:#x}");
        }
        2 | 3 => {
            let x = rng.pick(&[
                0.0,
                -0.0,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                1e300,
                -1e300,
                1e-20,
                5e-324,
                -1.0,
                1e13,
                f64::MAX,
            ]);
            let at = pos.min(len.saturating_sub(8));
            p[at..at + 8].copy_from_slice(&x.to_le_bytes());
            desc = format!("f64 {x:e} at {at}");
        }
        4 => {
            let x = rng.pick(&[
                0u64,
                1,
                2,
                8,
                255,
                1 << 16,
                1 << 31,
                1 << 32,
                (len as u64) * 2,
                u64::MAX,
                u64::MAX / 8,
            ]);
            let at = pos.min(len.saturating_sub(8));
            p[at..at + 8].copy_from_slice(&x.to_le_bytes());
            desc = format!("u64 {x} at {at}");
        }
        5 => {
            p.truncate(pos);
            desc = format!("truncate to {pos}");
        }
        6 => {
            let n = 1 + rng.below(16);
            let junk: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
            p.splice(pos..pos, junk);
            desc = format!("insert {n} bytes at {pos}");
        }
        _ => {
            let n = 1 + rng.below(64).min(len - pos - 1);
            let chunk = p[pos..pos + n].to_vec();
            if rng.chance(50) {
                p.drain(pos..pos + n);
                desc = format!("delete {n} bytes at {pos}");
            } else {
                p.splice(pos..pos, chunk);
                desc = format!("duplicate {n} bytes at {pos}");
            }
        }
    }
    (desc, p)
}

/// One case: deserialize, and if accepted restore it, step from its time and read every output.
fn run_case(f: &Fmu, bytes: &[u8], counts: &Mutex<MutationCounts>) {
    let (st, h) = f.deserialize(bytes);
    let bump = |g: fn(&mut MutationCounts) -> &mut usize| *g(&mut counts.lock().unwrap()) += 1;
    match st {
        s if s == Status::Ok => bump(|c| &mut c.accepted),
        s if s == Status::Error => {
            bump(|c| &mut c.rejected);
            assert!(
                f.last().starts_with("fmi2DeSerializeFMUstate: "),
                "{}",
                f.last()
            );
            // SAFETY: live component.
            assert_eq!(unsafe { fmi2Reset(f.c) }, Status::Ok);
            return;
        }
        s => {
            bump(|c| &mut c.crashes);
            panic!("fmi2DeSerializeFMUstate returned {s:?}: {}", f.last());
        }
    }
    // SAFETY: live component; handle of this instance.
    unsafe {
        let st = fmi2SetFMUstate(f.c, h);
        assert!(
            st == Status::Ok || st == Status::Error,
            "{st:?} {}",
            f.last()
        );
        if st == Status::Ok {
            bump(|c| &mut c.restored);
            let mut t = 0.0;
            let _ = fmi2GetRealStatus(f.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t);
            let st = f.step(t, 0.01);
            assert!(
                st != Status::Fatal && st != Status::Pending,
                "{st:?} {}",
                f.last()
            );
            if st == Status::Ok {
                bump(|c| &mut c.stepped);
            } else if st == Status::Discard {
                bump(|c| &mut c.discarded);
            }
            let vrs: Vec<u32> = polevault_fmu::VARIABLES
                .iter()
                .filter(|v| v.ty == polevault_fmu::variables::VarType::Real)
                .map(|v| v.vr)
                .collect();
            let mut out = vec![0.0; vrs.len()];
            let st = fmi2GetReal(f.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr());
            assert!(st != Status::Fatal, "{}", f.last());
        }
        let mut h = h;
        let st = fmi2FreeFMUstate(f.c, &mut h);
        assert!(st == Status::Ok || st == Status::Error, "{st:?}");
        assert_eq!(fmi2Reset(f.c), Status::Ok, "{}", f.last());
    }
    f.clear();
}

#[cfg(not(miri))]
#[test]
fn mutated_serialized_states() {
    let n_cases = env_usize("HOSTILE_MUTATIONS", 3000);
    let per_case = Duration::from_secs(2 * u64::from(slowdown()));
    let bases = base_states();
    let mut rng = Rng(0x5EED_0009);
    let mut cases = Vec::with_capacity(n_cases);
    for k in 0..n_cases {
        let base = &bases[k % bases.len()];
        let off = payload_offset();
        let (desc, payload) = mutate(&mut rng, &base[off..]);
        cases.push((
            format!("base {} {desc}", k % bases.len()),
            with_payload(base, &payload),
        ));
    }
    let counts = Arc::new(Mutex::new(MutationCounts::default()));
    let current = Arc::new(Mutex::new((0usize, Instant::now())));
    let done = Arc::new(AtomicBool::new(false));
    let worker = {
        let (counts, current, done) = (counts.clone(), current.clone(), done.clone());
        let cases: Vec<Vec<u8>> = cases.iter().map(|c| c.1.clone()).collect();
        std::thread::spawn(move || {
            let f = Fmu::new();
            for (k, b) in cases.iter().enumerate() {
                *current.lock().unwrap() = (k, Instant::now());
                counts.lock().unwrap().cases += 1;
                run_case(&f, b, &counts);
            }
            done.store(true, Ordering::SeqCst);
        })
    };
    let t0 = Instant::now();
    loop {
        std::thread::sleep(Duration::from_millis(20));
        if done.load(Ordering::SeqCst) || worker.is_finished() {
            break;
        }
        let (k, since) = *current.lock().unwrap();
        if since.elapsed() > per_case {
            counts.lock().unwrap().hangs += 1;
            panic!(
                "hang: case {k} ({}) has not returned after {per_case:?}; counts {:?}",
                cases[k].0,
                counts.lock().unwrap()
            );
        }
    }
    if let Err(e) = worker.join() {
        let (k, _) = *current.lock().unwrap();
        counts.lock().unwrap().crashes += 1;
        panic!(
            "crash: case {k} ({}): {:?}; counts {:?}",
            cases[k].0,
            e.downcast_ref::<String>(),
            counts.lock().unwrap()
        );
    }
    let c = counts.lock().unwrap();
    println!(
        "mutated states: cases={} accepted={} rejected={} (restored={} stepped={} discarded={}) hangs={} crashes={} \
         in {:.1} s",
        c.cases,
        c.accepted,
        c.rejected,
        c.restored,
        c.stepped,
        c.discarded,
        c.hangs,
        c.crashes,
        t0.elapsed().as_secs_f64()
    );
    assert_eq!(c.cases, n_cases);
    assert_eq!(c.accepted + c.rejected, n_cases);
    assert_eq!((c.hangs, c.crashes), (0, 0));
    assert!(c.rejected > n_cases / 4, "most mutations are caught: {c:?}");
    assert!(c.stepped > 0, "some mutated states still run: {c:?}");
}

// ================================================================================== timing

/// `f` returns within `limit` (1 s in the issue) and what it returns satisfies `check`.
fn returns_within<T: Send + 'static + std::fmt::Debug>(
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> T {
    let limit = Duration::from_secs(u64::from(slowdown()));
    match within(limit, f) {
        Ok((r, took)) => {
            println!("{what}: {r:?} in {:.3} s", took.as_secs_f64());
            r
        }
        Err(t) => panic!("{what}: no return after {t:?} (hang)"),
    }
}

/// After fmi2SetupExperiment(startTime) the first fmi2DoStep(0.01) returns: either call refuses with an error
/// naming the start time, or the step works.
#[cfg(not(miri))]
#[test]
fn timing_huge_start_times_return() {
    for start in [1e13, 2f64.powi(44), 1e14, 1e300] {
        let (setup, step, msg) = returns_within(&format!("startTime {start:e}"), move || {
            let f = Fmu::new();
            let setup = f.setup(start);
            let step = if setup == Status::Ok {
                assert_eq!(f.enter(), Status::Ok);
                let exit = f.exit();
                if exit == Status::Ok {
                    f.step(start, 0.01)
                } else {
                    exit
                }
            } else {
                setup
            };
            (setup, step, f.last())
        });
        assert!(
            setup == Status::Error || step == Status::Error || step == Status::Ok,
            "{setup:?} {step:?} {msg}"
        );
        if step != Status::Ok {
            assert!(msg.contains("startTime") || msg.contains("time"), "{msg}");
        }
    }
}

#[cfg(not(miri))]
#[test]
fn timing_a_solver_step_below_the_resolution_of_time_returns() {
    let (st, msg) = returns_within("solver.timeStep 1e-17 at startTime 1", || {
        let f = Fmu::new();
        assert_eq!(f.setup(1.0), Status::Ok);
        let set = f.set_real(vr("solver.timeStep"), 1e-17);
        if set != Status::Ok {
            return (set, f.last());
        }
        assert_eq!(f.enter(), Status::Ok);
        let exit = f.exit();
        if exit != Status::Ok {
            return (exit, f.last());
        }
        (f.step(1.0, 0.01), f.last())
    });
    assert_eq!(st, Status::Error, "{msg}");
    assert!(msg.contains("solver.timeStep"), "{msg}");
}

/// A deserialized state whose solver time step would be refused as a parameter is refused as a state (or, at
/// the latest, by the next fmi2DoStep), naming the field.
#[cfg(not(miri))]
#[test]
fn timing_a_state_with_an_impossible_solver_step_returns() {
    // A distinctive valid time step, to find the field in the serialized state.
    let marker = 1.234_567_890_123e-3;
    let f = Fmu::new();
    assert_eq!(f.set_real(vr("solver.timeStep"), marker), Status::Ok);
    f.init();
    assert_eq!(f.step(0.0, 0.01), Status::Ok);
    let b = f.serialize(f.get_state());
    let off = payload_offset();
    let at = find_f64(&b[off..], marker);
    assert!(!at.is_empty());
    for bad in [1e-20f64, 1e300, 5e-324] {
        let mut payload = b[off..].to_vec();
        for &p in &at {
            payload[p..p + 8].copy_from_slice(&bad.to_le_bytes());
        }
        let bytes = with_payload(&b, &payload);
        let (st, msg) =
            returns_within(&format!("state with solver time step {bad:e}"), move || {
                let g = Fmu::new();
                let (st, h) = g.deserialize(&bytes);
                if st != Status::Ok {
                    return (st, g.last());
                }
                // SAFETY: live component, its own handle.
                let st = unsafe { fmi2SetFMUstate(g.c, h) };
                if st != Status::Ok {
                    return (st, g.last());
                }
                (g.step(0.01, 0.01), g.last())
            });
        assert_eq!(st, Status::Error, "{msg}");
        assert!(
            msg.contains("solver.timeStep") || msg.contains("time step"),
            "{msg}"
        );
    }
}

#[cfg(not(miri))]
#[test]
fn timing_a_long_step_is_cheap() {
    let (st, msg) = returns_within("fmi2DoStep(10000)", || {
        let f = Fmu::new();
        f.init();
        (f.step(0.0, 10_000.0), f.last())
    });
    assert!(st == Status::Ok || st == Status::Discard, "{st:?} {msg}");
}

// ================================================================================== fallible allocation

#[cfg(all(target_os = "linux", not(miri)))]
mod oom {
    use super::*;

    #[repr(C)]
    struct RLimit {
        cur: u64,
        max: u64,
    }
    extern "C" {
        fn setrlimit(resource: c_int, rlim: *const RLimit) -> c_int;
    }
    const RLIMIT_AS: c_int = 9;

    fn vm_size() -> u64 {
        let s = std::fs::read_to_string("/proc/self/statm").unwrap();
        s.split_whitespace().next().unwrap().parse::<u64>().unwrap() * 4096
    }

    /// The child: a 256 MB instance name and a 60 MB serialization buffer with 48 MB of address space left.
    #[test]
    #[ignore = "helper: run by fallible_allocation_under_a_memory_limit in a child process"]
    fn oom_child() {
        if std::env::var("HOSTILE_OOM_CHILD").is_err() {
            return;
        }
        let name = CString::new(vec![b'n'; 256 << 20]).unwrap();
        let f = Fmu::new();
        f.init_at_no_vault();
        let s = f.get_state();
        let mut host = vec![0u8; 60 << 20];
        let sink = Box::<Sink>::default();
        let functions = Box::new(callbacks(&sink));
        let guid = CString::new(GUID).unwrap();
        let limit = RLimit {
            cur: vm_size() + (48 << 20),
            max: u64::MAX,
        };
        // SAFETY: a plain syscall with a valid struct.
        assert_eq!(unsafe { setrlimit(RLIMIT_AS, &limit) }, 0);
        // The name cannot be copied: NULL and a message, no abort.
        // SAFETY: valid strings and callbacks.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                null(),
                &*functions,
                0,
                0,
            )
        };
        assert!(c.is_null());
        {
            let m = sink.msgs.lock().unwrap();
            assert_eq!(m.len(), 1);
            assert_eq!(m[0].status, Status::Error);
            assert_eq!(
                m[0].text,
                format!(
                    "fmi2Instantiate: out of memory: cannot copy the instance name ({} bytes)",
                    256 << 20
                )
            );
        }
        // A 60 MB buffer (under the 64 MB cap) cannot be copied: fmi2Error, the instance goes on.
        // SAFETY: live component; `host` has that many bytes.
        let st = unsafe { fmi2SerializeFMUstate(f.c, s, host.as_mut_ptr().cast(), host.len()) };
        assert_eq!(st, Status::Error);
        assert_eq!(
            f.last(),
            format!("fmi2SerializeFMUstate: out of memory: cannot allocate a copy of the {}-byte serializedState[]", 60 << 20)
        );
        // SAFETY: live component.
        assert_eq!(unsafe { fmi2Reset(f.c) }, Status::Ok);
        // Still under the limit: an ordinary instance works.
        let g = Fmu::new();
        g.init_at_no_vault();
        assert_eq!(g.get_real(vr("pole.length")).0, Status::Ok);
        println!("OOM-CHILD-OK");
    }

    #[test]
    fn fallible_allocation_under_a_memory_limit() {
        if std::env::var_os("HOSTILE_NO_CHILD").is_some() {
            return; // under valgrind: its own address-space accounting
        }
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args([
                "--exact",
                "oom::oom_child",
                "--ignored",
                "--nocapture",
                "--test-threads=1",
            ])
            .env("HOSTILE_OOM_CHILD", "1")
            // One malloc arena: glibc's per-thread arenas are reserved up front and would serve a 60 MB block
            // from address space already counted.
            .env("MALLOC_ARENA_MAX", "1")
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && stdout.contains("OOM-CHILD-OK"),
            "child: {:?}\n{stdout}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[allow(dead_code)]
fn _unused(_: *mut c_void) {}
