//! Vaulter.fmu: the vaulter of Drücker et al. (2018) as a stand-alone FMI 2.0 Co-Simulation FMU — the
//! six-segment body with the neck joint (Table 1, Eq. 1: [`polevault::vault::com`]) and its technique control
//! (Eq. 4 on the reference keyframes of `resources/reference_vault.csv`, the switch at `control.switchAngle`
//! and the release at `control.releaseHeight`: [`polevault::vault::Technique`], THE control law of the
//! polevault crate, not a copy).
//!
//! # Coupling
//! Inputs `pole.chordAngle` and `vaulter.hRel` are outputs of PoleVault.fmu; outputs `vaulter.xRel`,
//! `vaulter.yRel` and `vaulter.release` go to PoleVault.fmu's `input.xRel`, `input.yRel`, `input.release`
//! (with `vaulter.motionSource = external`), `vaulter.vxRel` / `vaulter.vyRel` to its input derivatives.
//!
//! # Semantics of a step
//! `fmi2DoStep(t, h)` reads the inputs at t, exactly as PoleVault.fmu's built-in vaulter reads its sensors at
//! the start of an internal step: φ through the tracking filter (its rate from the filter), h_m,rel as given
//! with its rate from `fmi2SetRealInputDerivatives` (given for this step) or else the backward difference of
//! the last two communication points; then the switch and the release rule at t, the event location inside
//! the step (the readings extrapolated linearly, as Eq. 3 is), and Eq. (4) at t + h. The outputs after the
//! step are the prescription at t + h: no output depends directly on an input (`dependencies=""`), so a
//! master sees no algebraic loop. `vaulter.release` at t + h is true once the rule has fired, or when the
//! readings extrapolated to t + h reach `control.releaseHeight` within half a step after it: a master that
//! applies the release at communication points then releases at the one nearest the release time.
//!
//! With `vaulter.useJointAngles = true` the posture is the inputs θ1…θ6 (rad, extrapolated over the step with
//! their derivatives, or held) and x_rel, y_rel are its Eq. (1) mass centre; the phase and release logic still
//! run on φ and h_m,rel. With the built-in technique the COM follows the Eq. (4) tables exactly and the
//! drawn posture is the keyframe angles interpolated linearly at the same table key (the tables interpolate
//! the COM, not the angles, so the drawn body's own Eq. (1) COM is off x_rel, y_rel between keyframes — measured
//! on a sweep through both tables: up to 0.7 cm by φ, 8.9 cm by h_m,rel — and exact at them).

#![forbid(unsafe_op_in_unsafe_fn)]

use std::sync::Arc;

use fmi2::{Causality, Slave};
use polevault::vault::{
    com, segment_endpoints, Interpolation, ParamValue, Phase, Posture, Readings, ReferenceSet,
    ReferenceVault, ReferenceVaults, Technique, VaultParams,
};

mod model;
mod state;
mod table;

pub use table::{vr, Bind, ModelVariable, DESCRIPTION, POINTS, VARIABLES};
use table::{RAD, TAKEOFF_DEG};

/// The model identifier (shared library Vaulter.so).
pub const MODEL_IDENTIFIER: &str = "Vaulter";

/// The GUID of Vaulter.fmu: the hash of `vaulter/modelDescription/modelDescription.xml` (without the GUID's
/// own value).
pub const GUID: &str = fmi2::guid_const!("../modelDescription/modelDescription.xml");

/// Vaulter.fmu's model state.
#[derive(Clone, Debug)]
pub struct Vaulter {
    /// Every keyframe set; `params.vaulter_reference` chooses the one used.
    pub(crate) references: Arc<ReferenceVaults>,
    /// control.switchAngle, control.releaseHeight, control.interpolation, vaulter.reference (the rest unused).
    pub(crate) params: VaultParams,
    pub(crate) use_joint_angles: bool,
    /// Inputs: φ, h_m,rel, θ1..θ6.
    pub(crate) phi: f64,
    pub(crate) hrel: f64,
    pub(crate) theta: [f64; 6],
    /// Input derivatives given for the next step (φ's is used only at the start).
    pub(crate) der: Option<[f64; 8]>,
    /// The inputs at the previous communication point (time, h_m,rel, θ), for backward differences.
    pub(crate) prev: Option<(f64, f64, [f64; 6])>,
    pub(crate) technique: Option<Technique>,
    pub(crate) out: Out,
}

/// The outputs.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Out {
    /// vaulter.xRel, vaulter.yRel.
    pub rel: [f64; 2],
    /// Their time derivatives.
    pub vrel: [f64; 2],
    /// vaulter.release.
    pub release: bool,
    /// vault.phase.
    pub phase: i32,
    /// The 7 body points in x2–y2.
    pub points: [[f64; 2]; 7],
    /// Time derivative of vrel (the output derivative of vaulter.vxRel, vaulter.vyRel).
    pub arel: [f64; 2],
    /// Time derivatives of the body points.
    pub dpoints: [[f64; 2]; 7],
}

/// Time step of the central differences of the output derivatives (s).
const DIFF_DT: f64 = 1e-6;
/// Time step of the second difference of the acceleration (s): larger, for rounding.
const DIFF2_DT: f64 = 1e-4;

/// The posture of a keyframe table at `key`: the angles interpolated linearly between the bracketing
/// keyframes, clamped at the ends.
fn posture_at(reference: &ReferenceVault, phase: Phase, key: f64) -> Posture {
    let frames: Vec<(f64, Posture)> = reference
        .keyframes()
        .iter()
        .filter_map(|k| {
            match phase {
                Phase::PoleAngle => k.phi,
                _ => k.hrel,
            }
            .map(|x| (x, k.posture))
        })
        .collect();
    let (first, last) = (frames[0], frames[frames.len() - 1]);
    if key.is_nan() || key <= first.0 {
        return first.1;
    }
    if key >= last.0 {
        return last.1;
    }
    let i = frames.partition_point(|f| f.0 <= key);
    let ((k0, a), (k1, b)) = (frames[i - 1], frames[i]);
    let s = (key - k0) / (k1 - k0);
    let mut theta = [0.0; 6];
    for (j, t) in theta.iter_mut().enumerate() {
        *t = a.theta[j] + s * (b.theta[j] - a.theta[j]);
    }
    Posture { theta }
}

fn points_of(p: &Posture) -> [[f64; 2]; 7] {
    let e = segment_endpoints(p);
    // hands, elbow, shoulder, crown, hip, knee, ankle
    [
        e[0][0], e[0][1], e[1][1], e[2][0], e[3][1], e[4][1], e[5][1],
    ]
}

impl Vaulter {
    pub(crate) fn new(references: ReferenceVaults) -> Self {
        let mut v = Self {
            references: Arc::new(references),
            params: VaultParams::default(),
            use_joint_angles: false,
            phi: 30.0 * RAD,
            hrel: 0.3125,
            theta: TAKEOFF_DEG.map(|d| d * RAD),
            der: None,
            prev: None,
            technique: None,
            out: Out::default(),
        };
        for var in VARIABLES
            .iter()
            .filter(|w| w.causality != Causality::Output)
        {
            v.set_one(var, var.binding.start.expect("start"))
                .expect("start values are valid");
        }
        v
    }

    /// A model with the built-in keyframe sets.
    pub fn builtin() -> Self {
        Self::new(ReferenceVaults::builtin())
    }

    /// The keyframe set in use (`vaulter.reference`).
    pub(crate) fn reference(&self) -> &ReferenceVault {
        self.references.get(self.params.vaulter_reference)
    }

    /// The outputs.
    pub fn outputs(&self) -> Out {
        self.out
    }

    /// The outputs from readings `r` a time `dt` after them, with the technique `t` (in its phase).
    pub(crate) fn compute(
        &self,
        t: &Technique,
        r: &Readings,
        dt: f64,
        theta_rate: [f64; 6],
    ) -> Out {
        let p = &self.params;
        let mut out = Out {
            phase: t.phase() as i32,
            release: t.phase() == Phase::Flight,
            ..Out::default()
        };
        if t.phase() == Phase::Flight {
            // After the release the vaulter is no longer on the pole: the last prescription holds.
            return Out {
                vrel: [0.0; 2],
                arel: [0.0; 2],
                dpoints: [[0.0; 2]; 7],
                ..self.out_flight()
            };
        }
        // The Real outputs a time s after the readings: the COM and the body points.
        let shape = |s: f64| -> ([f64; 2], [[f64; 2]; 7]) {
            if self.use_joint_angles {
                let mut th = self.theta;
                for (k, x) in th.iter_mut().enumerate() {
                    *x += theta_rate[k] * s;
                }
                let posture = Posture { theta: th };
                (com(&posture), points_of(&posture))
            } else {
                let rel = t.target(p, self.reference(), r, s).expect("not in flight");
                let (phase, key) = t.table_key(r, s).expect("not in flight");
                (rel, points_of(&posture_at(self.reference(), phase, key)))
            }
        };
        let (rel, points) = shape(dt);
        let ((ra, pa), (rb, pb)) = (shape(dt + DIFF_DT), shape(dt - DIFF_DT));
        let ((r2a, _), (r2b, _)) = (shape(dt + DIFF2_DT), shape(dt - DIFF2_DT));
        let d = |a: f64, b: f64| (a - b) / (2.0 * DIFF_DT);
        out.rel = rel;
        out.points = points;
        out.vrel = [d(ra[0], rb[0]), d(ra[1], rb[1])];
        let dd = |a: f64, c: f64, b: f64| (a - 2.0 * c + b) / (DIFF2_DT * DIFF2_DT);
        out.arel = [dd(r2a[0], rel[0], r2b[0]), dd(r2a[1], rel[1], r2b[1])];
        for k in 0..7 {
            out.dpoints[k] = [d(pa[k][0], pb[k][0]), d(pa[k][1], pb[k][1])];
        }
        out
    }

    fn out_flight(&self) -> Out {
        Out {
            phase: Phase::Flight as i32,
            release: true,
            ..self.out
        }
    }

    /// The readings at the current inputs without touching the filter (initialization).
    pub(crate) fn start_technique(&self, t0: f64) -> Technique {
        let dphi = self.der.map_or(0.0, |d| d[0]);
        Technique::start(t0, self.phi, dphi)
    }

    pub(crate) fn rates(&self, t: f64) -> (f64, [f64; 6]) {
        if let Some(d) = self.der {
            let mut th = [0.0; 6];
            th.copy_from_slice(&d[2..8]);
            return (d[1], th);
        }
        match self.prev {
            Some((t0, h0, th0)) if t > t0 => {
                let dt = t - t0;
                let mut th = [0.0; 6];
                for k in 0..6 {
                    th[k] = (self.theta[k] - th0[k]) / dt;
                }
                ((self.hrel - h0) / dt, th)
            }
            _ => (0.0, [0.0; 6]),
        }
    }

    /// Sets one parameter or input (its bounds checked by the caller).
    pub(crate) fn set_one(&mut self, v: &ModelVariable, x: f64) -> Result<(), String> {
        match v.vr {
            vr::SWITCH_ANGLE => {
                if !(x > 0.0 && x < std::f64::consts::FRAC_PI_2) {
                    return Err(format!("{x} is not in (0, pi/2)"));
                }
                self.params.control_switch_angle = x;
            }
            vr::RELEASE_HEIGHT => {
                if x.is_nan() || x <= 0.0 {
                    return Err(format!("{x} is not > 0"));
                }
                self.params.control_release_height = x;
            }
            vr::INTERPOLATION => {
                self.params.control_interpolation = match x as i32 {
                    1 if x == 1.0 => Interpolation::Linear,
                    2 if x == 2.0 => Interpolation::MonotoneCubic,
                    _ => {
                        return Err(format!(
                            "{x} is not an item of Interpolation (1 = linear, 2 = monotoneCubic)"
                        ))
                    }
                }
            }
            vr::USE_JOINT_ANGLES => self.use_joint_angles = x != 0.0,
            vr::REFERENCE => self.params.vaulter_reference = ReferenceSet::from_f64(x)?,
            vr::PHI => self.phi = finite(v.name, x)?,
            vr::HREL => self.hrel = finite(v.name, x)?,
            r if (vr::THETA1..vr::THETA1 + 6).contains(&r) => {
                self.theta[(r - vr::THETA1) as usize] = finite(v.name, x)?
            }
            r => return Err(format!("vr {r} cannot be set")),
        }
        Ok(())
    }
}

pub(crate) fn finite(name: &str, x: f64) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{name}: {x} is not finite"))
    }
}

/// The FMU instance type: the generic slave of `fmi2` around [`Vaulter`]. The exports are in `vaulter-fmu`
/// (`fmi2::fmi2_exports!(vaulter::Vaulter)`), so that this crate (the model and its table) can be linked by
/// tools such as fmu-pack.
pub type Instance = Slave<Vaulter>;

/// Vaulter.fmu's modelDescription.xml, generated from [`VARIABLES`], with [`GUID`].
pub fn model_description_xml() -> String {
    fmi2::model_description_xml::<Vaulter>(GUID)
}

/// The description with another GUID (to compute the GUID of a new table).
pub fn model_description_xml_with_guid(guid: &str) -> String {
    fmi2::model_description_xml::<Vaulter>(guid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2::{CoSimModel, Context, StepLog};

    fn guid_of(text: &str) -> String {
        String::from_utf8(fmi2::guid_of_text(text.as_bytes()).to_vec()).unwrap()
    }

    /// The committed file is the generated one. Regenerate it with
    /// `VAULTER_WRITE_MODEL_DESCRIPTION=1 cargo test -p vaulter --lib committed` (then build again: the GUID
    /// is compiled in from the file).
    #[test]
    fn committed_model_description_is_generated() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/modelDescription/modelDescription.xml"
        );
        if std::env::var_os("VAULTER_WRITE_MODEL_DESCRIPTION").is_some() {
            let fresh = model_description_xml_with_guid("");
            std::fs::write(path, model_description_xml_with_guid(&guid_of(&fresh))).unwrap();
        }
        let committed = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            committed == model_description_xml(),
            "vaulter/modelDescription/modelDescription.xml differs from the table; regenerate it with \
             VAULTER_WRITE_MODEL_DESCRIPTION=1 cargo test -p vaulter --lib committed"
        );
        assert_eq!(guid_of(&committed), GUID);
        assert_eq!(guid_of(&model_description_xml_with_guid("")), GUID);
        assert_ne!(GUID, polevault_fmu::GUID);
    }

    #[test]
    fn table_is_sorted_and_named_like_polevault() {
        for w in VARIABLES.windows(2) {
            assert!(w[0].vr < w[1].vr, "{}", w[1].name);
        }
        assert_eq!(
            polevault::vault::enumerations::INTERPOLATION_ENUMERATION.0,
            "Interpolation"
        );
        // Parameters named as PoleVault.fmu names them, with the same defaults.
        for name in [
            "control.switchAngle",
            "control.releaseHeight",
            "control.interpolation",
        ] {
            let ours = VARIABLES.iter().find(|v| v.name == name).unwrap();
            let theirs = polevault_fmu::by_name(name).unwrap();
            assert_eq!(ours.ty, theirs.ty, "{name}");
            let info = polevault::vault::VaultParams::info(name).unwrap();
            assert_eq!(
                ours.binding.start,
                Some((info.get)(&VaultParams::default())),
                "{name}"
            );
        }
        // The coupling: PoleVault outputs -> Vaulter inputs, Vaulter outputs -> PoleVault inputs.
        use fmi2::Causality as C;
        for name in ["pole.chordAngle", "vaulter.hRel"] {
            assert_eq!(polevault_fmu::by_name(name).unwrap().causality, C::Output);
            assert_eq!(
                VARIABLES.iter().find(|v| v.name == name).unwrap().causality,
                C::Input
            );
        }
        for (ours, theirs) in [
            ("vaulter.xRel", "input.xRel"),
            ("vaulter.yRel", "input.yRel"),
            ("vaulter.release", "input.release"),
        ] {
            let (o, t) = (
                VARIABLES.iter().find(|v| v.name == ours).unwrap(),
                polevault_fmu::by_name(theirs).unwrap(),
            );
            assert_eq!((o.causality, t.causality), (C::Output, C::Input));
            assert_eq!((o.ty, o.unit), (t.ty, t.unit), "{ours} -> {theirs}");
        }
        // Start values of the joint angles: the take-off keyframe.
        let r = ReferenceVault::builtin();
        let k0 = &r.keyframes()[0];
        for (a, b) in TAKEOFF_DEG.iter().zip(k0.posture.theta) {
            assert!((a * RAD - b).abs() < 1e-15);
        }
    }

    #[test]
    fn model_state_round_trips() {
        let mut m = Vaulter::builtin();
        m.initialize(&cx(0.0)).unwrap();
        m.do_step(&cx(0.0), 1e-3, &mut Quiet).unwrap();
        let data = bytes(&m);
        let back = Vaulter::load(&Vaulter::builtin(), &data, &cx(1e-3)).unwrap();
        assert_eq!(bytes(&back), data);
        let mut bad = data.clone();
        bad[PHASE_OFFSET..PHASE_OFFSET + 8].copy_from_slice(&7.0f64.to_le_bytes());
        let e = Vaulter::load(&Vaulter::builtin(), &bad, &cx(1e-3)).unwrap_err();
        assert!(format!("{e:?}").contains("vault.phase 7"), "{e:?}");
        assert!(Vaulter::load(&Vaulter::builtin(), &data[1..], &cx(1e-3)).is_err());
        assert!(Vaulter::load(&Vaulter::builtin(), &data[..data.len() - 1], &cx(1e-3)).is_err());
    }

    /// Where vault.phase is in a state: 4 + 2 + 6 reals, a boolean, three optional arrays of 8 (a boolean
    /// each), six reals of outputs and the release boolean before it.
    const PHASE_OFFSET: usize = 8 * 12 + 1 + 3 * (1 + 64) + 8 * 6 + 1;

    fn cx(t: f64) -> Context {
        Context {
            machine: fmi2::MachineState::StepComplete,
            start_time: 0.0,
            stop_time: None,
            time: t,
        }
    }

    struct Quiet;
    impl StepLog for Quiet {
        fn enabled(&self, _: usize) -> bool {
            false
        }
        fn log(&mut self, _: usize, _: &str) {}
    }

    fn bytes(m: &Vaulter) -> Vec<u8> {
        let mut v = Vec::new();
        m.save(&mut v);
        v
    }

    #[test]
    fn vaulter_reference_selects_the_keyframe_set() {
        let var = |r: u32| VARIABLES.iter().find(|w| w.vr == r).unwrap();
        let phi = 45.0 * RAD;
        let run = |set: f64| {
            let mut m = Vaulter::builtin();
            m.set_one(var(vr::REFERENCE), set).unwrap();
            m.set_one(var(vr::PHI), phi).unwrap();
            m.initialize(&cx(0.0)).unwrap();
            m
        };
        let (paper, retimed) = (run(1.0), run(2.0));
        for (m, set) in [
            (&paper, ReferenceSet::Drucker2018),
            (&retimed, ReferenceSet::Retimed),
        ] {
            // the first part of Eq. (4) is linear in φ whatever control.interpolation says
            let want = ReferenceVault::builtin_set(set).com_by_angle(phi);
            let got = m.outputs().rel;
            assert!(
                (got[0] - want[0]).abs() < 1e-12 && (got[1] - want[1]).abs() < 1e-12,
                "{set:?}: {got:?} against {want:?}"
            );
            assert_eq!(
                m.clone().get(var(vr::REFERENCE), &cx(0.0)).unwrap(),
                f64::from(set as i32)
            );
        }
        let (a, b) = (paper.outputs().rel, retimed.outputs().rel);
        assert!(
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() > 0.01,
            "{a:?} {b:?}"
        );
        let mut m = Vaulter::builtin();
        for bad in [0.0, 4.0, 1.5, f64::NAN] {
            let e = m.set_one(var(vr::REFERENCE), bad).unwrap_err();
            assert!(e.contains("is not an item of ReferenceSet"), "{e}");
        }
        assert_eq!(m.params.vaulter_reference, ReferenceSet::Drucker2018);
        let back = Vaulter::load(&Vaulter::builtin(), &bytes(&retimed), &cx(0.0)).unwrap();
        assert_eq!(back.params.vaulter_reference, ReferenceSet::Retimed);
        assert_eq!(back.outputs().rel, b);
        let mut bad = bytes(&retimed);
        bad[24..32].copy_from_slice(&9.0f64.to_le_bytes()); // vaulter.reference, the fourth real
        let e = Vaulter::load(&Vaulter::builtin(), &bad, &cx(0.0)).unwrap_err();
        assert!(format!("{e:?}").contains("vaulter.reference"), "{e:?}");
    }

    /// realTime is a set for a scenario: the vaulter warns at initialisation where its own parameters
    /// (control.releaseHeight here) depart from it, and not when they are the scenario's.
    #[test]
    fn the_real_time_set_warns_where_the_vaulter_departs_from_its_scenario() {
        let var = |r: u32| VARIABLES.iter().find(|w| w.vr == r).unwrap();
        let mut m = Vaulter::builtin();
        m.set_one(var(vr::REFERENCE), 3.0).unwrap();
        assert_eq!(m.params.vaulter_reference, ReferenceSet::RealTime);
        let w = m
            .clone()
            .initialize(&cx(0.0))
            .unwrap()
            .pop()
            .expect("a warning");
        assert!(
            w.contains("vaulter.reference = realTime")
                && w.contains("control.releaseHeight = 1.1 (the set was made for 1.17)"),
            "{w}"
        );
        // the pole's and the losses' parameters of the scenario are PoleVault's, not named here
        assert!(!w.contains("pole.length"), "{w}");
        m.set_one(var(vr::RELEASE_HEIGHT), 1.17).unwrap();
        assert!(m.initialize(&cx(0.0)).unwrap().is_empty());
        let mut paper = Vaulter::builtin();
        assert!(paper.initialize(&cx(0.0)).unwrap().is_empty());
    }
}
