//! Vaulter.fmu through its C ABI (the exports of `fmi2_exports!`), against the built-in vaulter of
//! PoleVault: a recorded built-in vault (polevault::vault::Vault) feeds φ and h_m,rel to Vaulter.fmu, whose
//! prescription must be the one the built-in vault enforced.

use std::ffi::{c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmi2::ffi::{
    fmi2CallbackFunctions, fmi2Component, fmi2ComponentEnvironment, fmi2FMUstate, fmi2Status,
    fmi2String,
};
use polevault::engine::Model;
use polevault::vault::{ReferenceSet, ReferenceVault, Vault, VaultParams};
use vaulter_fmu::vr;
use vaulter_fmu::*;

#[derive(Default)]
struct Sink(Mutex<Vec<(i32, String)>>);

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    message: fmi2String,
) {
    // SAFETY: env is the &Sink passed at instantiation; message is a C string.
    let (sink, m) = unsafe {
        (
            &*(env as *const Sink),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    sink.0.lock().unwrap().push((status.0, m));
}

type Variadic = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

struct Fmu {
    c: fmi2Component,
    sink: Box<Sink>,
    _cb: Box<fmi2CallbackFunctions>,
}

const OK: fmi2Status = fmi2Status(0);

impl Fmu {
    fn new() -> Fmu {
        let sink = Box::<Sink>::default();
        // SAFETY: calling a function with the five fixed parameters as the variadic logger is what the FMU
        // does (no variadic arguments), see tests/fmi_abi.rs.
        let logger: Variadic =
            unsafe { std::mem::transmute(record as unsafe extern "C" fn(_, _, _, _, _)) };
        let cb = Box::new(fmi2CallbackFunctions {
            logger: Some(logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*sink as *const Sink as *mut c_void,
        });
        let name = CString::new("vaulter").unwrap();
        let guid = CString::new(GUID).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe { fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), null(), &*cb, 0, 0) };
        assert!(!c.is_null(), "{:?}", sink.0.lock().unwrap());
        Fmu { c, sink, _cb: cb }
    }
    fn set_real(&self, vrs: &[u32], x: &[f64]) -> fmi2Status {
        // SAFETY: arrays of the given length.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), x.as_ptr()) }
    }
    fn real(&self, r: u32) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: one value.
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &r, 1, &mut x) },
            OK,
            "{:?}",
            self.log()
        );
        x
    }
    fn boolean(&self, r: u32) -> bool {
        let mut x = 7;
        // SAFETY: one value.
        assert_eq!(unsafe { fmi2GetBoolean(self.c, &r, 1, &mut x) }, OK);
        x != 0
    }
    fn integer(&self, r: u32) -> i32 {
        let mut x = 7;
        // SAFETY: one value.
        assert_eq!(unsafe { fmi2GetInteger(self.c, &r, 1, &mut x) }, OK);
        x
    }
    fn der(&self, r: u32, x: f64) -> fmi2Status {
        // SAFETY: one value.
        unsafe { fmi2SetRealInputDerivatives(self.c, &r, 1, &1, &x) }
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    fn log(&self) -> Vec<(i32, String)> {
        self.sink.0.lock().unwrap().clone()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// One communication point of the built-in vault: raw φ, h_m,rel, its rate, the enforced relative position,
/// phase, released.
#[derive(Clone, Copy, Debug)]
struct Point {
    t: f64,
    phi: f64,
    hrel: f64,
    dhrel: f64,
    rel: [f64; 2],
    phase: i32,
    released: bool,
}

fn record_builtin(h: f64, t_end: f64) -> (Vec<Point>, f64, f64) {
    record_builtin_set(h, t_end, ReferenceSet::Drucker2018)
}

/// [`record_builtin`] with the keyframe set `set` (`vaulter.reference`).
fn record_builtin_set(h: f64, t_end: f64, set: ReferenceSet) -> (Vec<Point>, f64, f64) {
    let p = VaultParams {
        vaulter_reference: set,
        ..VaultParams::default()
    };
    let l = p.pole_length;
    let n = p.pole_n_elements;
    let mut v = Vault::new(p, ReferenceVault::builtin_set(set)).unwrap();
    // The raw rate of φ at take-off (the filter starts on it), from the tip velocity as the vault's sensor.
    let st = v.state();
    let d = Model::node_dof(n, 0);
    assert_eq!(st.q[d], v.outputs().tip_x, "node n is the tip");
    let (x, y, vx, vy) = (st.q[d], st.q[d + 1], st.v[d], st.v[d + 1]);
    let dphi0 = (x.abs() * vy - y * if x < 0.0 { -vx } else { vx }) / (x * x + y * y);
    let mut pts = Vec::new();
    let mut k = 0;
    loop {
        let o = v.outputs();
        pts.push(Point {
            t: o.time,
            phi: o.chord_angle,
            hrel: o.h_rel,
            dhrel: o.mass_vy / l,
            rel: [o.x_rel, o.y_rel],
            phase: o.phase,
            released: o.released,
        });
        if o.time >= t_end {
            break;
        }
        k += 1;
        v.advance(k as f64 * h, &mut |_, _| {}).unwrap();
    }
    (pts, dphi0, v.outputs().release_time)
}

fn start(f: &Fmu, p0: &Point, dphi0: f64) {
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
    }
    assert_eq!(f.set_real(&[vr::PHI, vr::HREL], &[p0.phi, p0.hrel]), OK);
    assert_eq!(f.der(vr::PHI, dphi0), OK);
    assert_eq!(f.der(vr::HREL, p0.dhrel), OK);
    // SAFETY: live instance.
    assert_eq!(
        unsafe { fmi2ExitInitializationMode(f.c) },
        OK,
        "{:?}",
        f.log()
    );
}

#[test]
fn follows_the_builtin_vault_from_its_recorded_phi_and_hrel() {
    follows_the_builtin_vault(ReferenceSet::Drucker2018);
}

/// The same with `vaulter.reference` = retimed on both sides.
#[test]
fn follows_the_builtin_retimed_vault() {
    follows_the_builtin_vault(ReferenceSet::Retimed);
}

fn follows_the_builtin_vault(set: ReferenceSet) {
    let h = 1e-3;
    let (pts, dphi0, release_time) = record_builtin_set(h, 1.6, set);
    let f = Fmu::new();
    let item = set as i32;
    // SAFETY: one value.
    assert_eq!(unsafe { fmi2SetInteger(f.c, &vr::REFERENCE, 1, &item) }, OK);
    start(&f, &pts[0], dphi0);
    let (mut worst1, mut worst2, mut n1, mut n2) = (0.0f64, 0.0f64, 0, 0);
    let mut first_release = None;
    let mut switch_k = None;
    for k in 0..pts.len() - 1 {
        let (a, b) = (&pts[k], &pts[k + 1]);
        assert_eq!(f.set_real(&[vr::PHI, vr::HREL], &[a.phi, a.hrel]), OK);
        assert_eq!(f.der(vr::HREL, a.dhrel), OK);
        assert_eq!(f.step(a.t, b.t - a.t), OK, "{:?}", f.log());
        let rel = [f.real(vr::X_REL), f.real(vr::Y_REL)];
        let phase = f.integer(vr::PHASE);
        if f.boolean(vr::RELEASE) && first_release.is_none() {
            first_release = Some(b.t);
        }
        if b.released || phase == 3 {
            continue;
        }
        let e = (rel[0] - b.rel[0]).hypot(rel[1] - b.rel[1]);
        if b.phase == 1 && phase == 1 {
            worst1 = worst1.max(e);
            n1 += 1;
        } else {
            switch_k.get_or_insert(k);
            assert_eq!((b.phase, phase), (2, 2), "t = {}", b.t);
            worst2 = worst2.max(e);
            n2 += 1;
        }
    }
    println!(
        "{set:?}: phase 1: {n1} points, largest |rel - built-in| = {worst1:.3e} m; phase 2: {n2} points, {worst2:.3e} m; \
         switch at point {switch_k:?}; release: built-in {release_time:.4} s, Vaulter.release from {first_release:?} s"
    );
    // Phase 1: the same readings through the same filter and the same Eq. (4): what the built-in vault enforced.
    assert!(n1 > 200 && worst1 < 1e-9, "{worst1:e}");
    // Phase 2: the switch is located inside a step by the built-in vault with its state there, by Vaulter
    // from the readings extrapolated to it; the second-part table is laid from the h_m,rel at the switch.
    assert!(n2 > 200 && worst2 < 2e-3, "{worst2:e}");
    let r = first_release.expect("Vaulter releases");
    // At the communication point nearest the built-in release.
    assert!(
        (r - release_time).abs() <= 0.5 * h + 1e-9,
        "{r} vs {release_time}"
    );
}

#[test]
fn fmu_states_restore_and_serialize() {
    let h = 1e-3;
    let (pts, dphi0, _) = record_builtin(h, 0.4);
    let f = Fmu::new();
    start(&f, &pts[0], dphi0);
    let run = |from: usize, to: usize| -> Vec<f64> {
        let mut out = Vec::new();
        for k in from..to {
            let a = &pts[k];
            assert_eq!(f.set_real(&[vr::PHI, vr::HREL], &[a.phi, a.hrel]), OK);
            assert_eq!(f.step(a.t, pts[k + 1].t - a.t), OK);
            out.push(f.real(vr::X_REL));
            out.push(f.real(vr::Y_REL));
        }
        out
    };
    run(0, 100);
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: live instance, s initialised to NULL.
    assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, OK);
    let first = run(100, 300);
    // SAFETY: a live state.
    assert_eq!(unsafe { fmi2SetFMUstate(f.c, s) }, OK);
    assert_eq!(
        run(100, 300),
        first,
        "restored: the same outputs bit for bit"
    );
    let mut size = 0usize;
    // SAFETY: live state; buffers of the sizes passed.
    let bytes = unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(f.c, s, &mut size), OK);
        let mut b = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr().cast(), size),
            OK
        );
        b
    };
    // Into another instance.
    let g = Fmu::new();
    let mut s2: fmi2FMUstate = null_mut();
    // SAFETY: buffer of `size` bytes.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, bytes.as_ptr().cast(), size, &mut s2),
            OK,
            "{:?}",
            g.log()
        );
        assert_eq!(fmi2SetFMUstate(g.c, s2), OK);
    }
    let again: Vec<f64> = (100..300)
        .flat_map(|k| {
            let a = &pts[k];
            assert_eq!(g.set_real(&[vr::PHI, vr::HREL], &[a.phi, a.hrel]), OK);
            assert_eq!(g.step(a.t, pts[k + 1].t - a.t), OK);
            [g.real(vr::X_REL), g.real(vr::Y_REL)]
        })
        .collect();
    assert_eq!(
        again, first,
        "deserialized in another instance: the same outputs"
    );
    // A damaged state is refused with a message; the handle of another instance is refused.
    let mut bad = bytes.clone();
    let last = bad.len() - 1;
    bad[last] ^= 1;
    let mut s3: fmi2FMUstate = null_mut();
    // SAFETY: buffers of the sizes passed; handles only looked up.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, bad.as_ptr().cast(), bad.len(), &mut s3),
            fmi2Status(3)
        );
        assert!(
            g.log().last().unwrap().1.contains("checksum"),
            "{:?}",
            g.log()
        );
        assert_eq!(fmi2Reset(g.c), OK);
        assert_eq!(fmi2SetFMUstate(g.c, s), fmi2Status(3));
        assert!(g
            .log()
            .last()
            .unwrap()
            .1
            .contains("not an FMU state of this instance"));
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), OK);
        assert!(s.is_null());
        assert_eq!(fmi2FreeFMUstate(g.c, &mut s2), OK);
    }
}

#[test]
fn joint_angle_inputs_override_the_technique() {
    let f = Fmu::new();
    let bvr = vr::USE_JOINT_ANGLES;
    // SAFETY: one value.
    assert_eq!(unsafe { fmi2SetBoolean(f.c, &bvr, 1, &1) }, OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
    }
    // The straight hang: COM 1.0909 m from the hands along -x2 (body.rs).
    let th: Vec<u32> = (0..6).map(|k| vr::THETA1 + k).collect();
    assert_eq!(
        f.set_real(&th, &[std::f64::consts::PI, 0.0, 0.0, 0.0, 0.0, 0.0]),
        OK
    );
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, OK);
    assert!(
        (f.real(vr::X_REL) + 1.09091).abs() < 1e-5,
        "{}",
        f.real(vr::X_REL)
    );
    assert!(f.real(vr::Y_REL).abs() < 1e-12);
    // The ankle, the last point: 2.53 m of chain minus the head lying back (0.363 + 0.343 + 0.526 + 0.447 + 0.521).
    assert!(
        (f.real(vr::BODY_X1 + 6) + 2.2).abs() < 1e-12,
        "{}",
        f.real(vr::BODY_X1 + 6)
    );
    // A hip flexion rate: the COM moves, and its derivative is the output derivative.
    assert_eq!(f.der(vr::THETA1 + 4, 1.0), OK);
    assert_eq!(f.step(0.0, 0.01), OK);
    let (x, vx) = (f.real(vr::X_REL), f.real(vr::VX_REL));
    let mut d = 0.0;
    let r = vr::X_REL;
    // SAFETY: one value.
    assert_eq!(
        unsafe { fmi2GetRealOutputDerivatives(f.c, &r, 1, &1, &mut d) },
        OK
    );
    assert_eq!(d, vx);
    assert!(x > -1.09091 && vx > 0.0, "{x} {vx}");
    // Every continuous Real output has its first derivative: the ankle's against the next step's motion.
    let outs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.causality == fmi2::Causality::Output && v.ty == fmi2::VarType::Real)
        .map(|v| v.vr)
        .collect();
    let mut ders = vec![f64::NAN; outs.len()];
    let ones = vec![1; outs.len()];
    // SAFETY: arrays of the length passed.
    assert_eq!(
        unsafe {
            fmi2GetRealOutputDerivatives(
                f.c,
                outs.as_ptr(),
                outs.len(),
                ones.as_ptr(),
                ders.as_mut_ptr(),
            )
        },
        OK
    );
    let k = outs.iter().position(|r| *r == vr::BODY_X1 + 6).unwrap();
    let x0 = f.real(vr::BODY_X1 + 6);
    // The master moves the input on: θ5 = 0.01 rad at t = 0.01 s, still at 1 rad/s.
    assert_eq!(f.set_real(&[vr::THETA1 + 4], &[0.01]), OK);
    assert_eq!(f.der(vr::THETA1 + 4, 1.0), OK);
    assert_eq!(f.step(0.01, 1e-4), OK);
    let fd = (f.real(vr::BODY_X1 + 6) - x0) / 1e-4;
    assert!(
        (fd - ders[k]).abs() < 1e-3 * ders[k].abs().max(1.0),
        "{fd} vs {}",
        ders[k]
    );
}

#[test]
fn protocol_errors_are_refused_and_named() {
    let f = Fmu::new();
    // An output cannot be set; an unknown vr is named; a step before initialization is an illegal call.
    assert_eq!(f.set_real(&[vr::X_REL], &[0.0]), fmi2Status(3));
    assert!(
        f.log().last().unwrap().1.contains("vaulter.xRel (vr 300)"),
        "{:?}",
        f.log()
    );
    let g = Fmu::new();
    assert_eq!(g.set_real(&[999], &[0.0]), fmi2Status(3));
    assert!(g
        .log()
        .last()
        .unwrap()
        .1
        .contains("unknown value reference 999"));
    let h = Fmu::new();
    assert_eq!(h.step(0.0, 0.1), fmi2Status(3));
    assert!(h.log().last().unwrap().1.contains("Illegal call sequence"));
    // A wrong GUID, or PoleVault's: NULL.
    let name = CString::new("x").unwrap();
    let pv = CString::new(fmi2::guid_of(include_str!(
        "../../modelDescription/modelDescription.xml"
    )))
    .unwrap();
    // SAFETY: valid strings; NULL callbacks.
    assert!(
        unsafe { fmi2Instantiate(name.as_ptr(), 1, pv.as_ptr(), null(), null(), 0, 0) }.is_null()
    );
    // A component that is none: refused without touching it.
    let mut junk = [0u64; 8];
    // SAFETY: readable memory without the magic.
    assert_eq!(
        unsafe { fmi2Terminate(junk.as_mut_ptr().cast()) },
        fmi2Status(3)
    );
    // SAFETY: the version strings are static.
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
            "default"
        );
    }
}

/// A small fuzzer of call sequences and arguments (the hostile suite's idea, on Vaulter's table): every call
/// returns a status, nothing crashes, and a freshly reset instance still runs.
#[test]
fn fuzzed_calls_return_statuses() {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let vrs: Vec<u32> = VARIABLES
        .iter()
        .map(|v| v.vr)
        .chain([0, 5, 999, u32::MAX])
        .collect();
    let values = [
        0.0,
        1.0,
        -1.0,
        0.5,
        1e300,
        f64::NAN,
        f64::INFINITY,
        2.0,
        3.0,
    ];
    for _ in 0..20 {
        let f = Fmu::new();
        let mut t = 0.0;
        for _ in 0..300 {
            let r = vrs[(next() % vrs.len() as u64) as usize];
            let x = values[(next() % values.len() as u64) as usize];
            let i = x as i32;
            let mut s: fmi2FMUstate = null_mut();
            let mut out = 0.0;
            let mut iout = 0;
            // SAFETY: every pointer is valid for the length passed.
            let st = unsafe {
                match next() % 12 {
                    0 => fmi2SetReal(f.c, &r, 1, &x),
                    1 => fmi2SetInteger(f.c, &r, 1, &i),
                    2 => fmi2SetBoolean(f.c, &r, 1, &i),
                    3 => fmi2GetReal(f.c, &r, 1, &mut out),
                    4 => fmi2GetInteger(f.c, &r, 1, &mut iout),
                    5 => fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0),
                    6 => fmi2EnterInitializationMode(f.c),
                    7 => fmi2ExitInitializationMode(f.c),
                    8 => {
                        let st = fmi2DoStep(f.c, t, 1e-3, 1);
                        if st == OK {
                            t += 1e-3;
                        }
                        st
                    }
                    9 => fmi2SetRealInputDerivatives(f.c, &r, 1, &1, &x),
                    10 => {
                        let st = fmi2GetFMUstate(f.c, &mut s);
                        if st == OK {
                            assert_eq!(fmi2SetFMUstate(f.c, s), OK);
                            assert_eq!(fmi2FreeFMUstate(f.c, &mut s), OK);
                        }
                        st
                    }
                    _ => {
                        t = 0.0;
                        fmi2Reset(f.c)
                    }
                }
            };
            assert!((0..=4).contains(&st.0), "{st:?}");
        }
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi2Reset(f.c), OK);
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(f.c), OK);
            assert_eq!(fmi2ExitInitializationMode(f.c), OK);
        }
        assert_eq!(f.step(0.0, 1e-3), OK);
    }
}

/// `dependencies=""`: setting the inputs without a step changes no output (checked on every Real output).
#[test]
fn outputs_do_not_depend_directly_on_inputs() {
    use fmi2::{Causality, VarType};
    let f = Fmu::new();
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
    }
    assert_eq!(f.set_real(&[vr::PHI, vr::HREL], &[0.6, 0.35]), OK);
    assert_eq!(f.step(0.0, 1e-3), OK);
    let outs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let read = || {
        outs.iter()
            .map(|r| f.real(*r).to_bits())
            .collect::<Vec<_>>()
    };
    let before = (read(), f.boolean(vr::RELEASE), f.integer(vr::PHASE));
    let inputs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .map(|v| v.vr)
        .collect();
    assert_eq!(f.set_real(&inputs, &vec![1.3; inputs.len()]), OK);
    assert_eq!(f.der(vr::HREL, 5.0), OK);
    assert_eq!(
        (read(), f.boolean(vr::RELEASE), f.integer(vr::PHASE)),
        before
    );
}
