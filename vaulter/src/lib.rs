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

use std::path::PathBuf;
use std::sync::Arc;

use polevault::fmi::cosim::{CoSimModel, Description, ModelVariable, Slave, StepError};
use polevault::fmi::variables::{
    Causality, UnitDef, VarType, Variability, INTERPOLATION_ENUMERATION, REFERENCE_SET_ENUMERATION,
};
use polevault::vault::{
    com, segment_endpoints, Interpolation, ParamValue, Phase, Posture, Readings, ReferenceSet,
    ReferenceVault, ReferenceVaults, Technique, VaultParams,
};

/// The model identifier (shared library Vaulter.so).
pub const MODEL_IDENTIFIER: &str = "Vaulter";

/// The committed description; the GUID is its hash (without the GUID's own value).
const COMMITTED: &str = include_str!("../modelDescription/modelDescription.xml");
const GUID_TEXT: [u8; 38] = polevault::fmi::model_description::guid_of_text(COMMITTED.as_bytes());
/// The GUID of Vaulter.fmu: the hash of `vaulter/modelDescription/modelDescription.xml`.
pub const GUID: &str = match std::str::from_utf8(&GUID_TEXT) {
    Ok(s) => s,
    Err(_) => panic!("the GUID is ASCII"),
};

// ------------------------------------------------------------------------------------------------ the table

/// Value references.
pub mod vr {
    /// control.switchAngle
    pub const SWITCH_ANGLE: u32 = 1;
    /// control.releaseHeight
    pub const RELEASE_HEIGHT: u32 = 2;
    /// control.interpolation
    pub const INTERPOLATION: u32 = 3;
    /// vaulter.useJointAngles
    pub const USE_JOINT_ANGLES: u32 = 4;
    /// vaulter.reference
    pub const REFERENCE: u32 = 5;
    /// pole.chordAngle (input)
    pub const PHI: u32 = 200;
    /// vaulter.hRel (input)
    pub const HREL: u32 = 201;
    /// vaulter.theta1 (input; theta2..6 follow)
    pub const THETA1: u32 = 202;
    /// vaulter.xRel
    pub const X_REL: u32 = 300;
    /// vaulter.yRel
    pub const Y_REL: u32 = 301;
    /// vaulter.vxRel
    pub const VX_REL: u32 = 302;
    /// vaulter.vyRel
    pub const VY_REL: u32 = 303;
    /// vaulter.release
    pub const RELEASE: u32 = 304;
    /// vault.phase
    pub const PHASE: u32 = 305;
    /// body.x[1] (x of the 7 points follow, then body.y[1] at 320)
    pub const BODY_X1: u32 = 310;
    /// body.y[1]
    pub const BODY_Y1: u32 = 320;
}

/// The drawn points, in order: the segment end points of the chain.
pub const POINTS: [&str; 7] = [
    "hands", "elbow", "shoulder", "crown", "hip", "knee", "ankle",
];

const fn base(
    name: &'static str,
    vr: u32,
    ty: VarType,
    causality: Causality,
    variability: Variability,
) -> ModelVariable {
    ModelVariable {
        name,
        vr,
        ty,
        causality,
        variability,
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        start: None,
        depends_on: &[],
        has_derivative: false,
        description: "",
    }
}

const fn param(
    name: &'static str,
    vr: u32,
    ty: VarType,
    unit: Option<&'static str>,
    start: f64,
    description: &'static str,
) -> ModelVariable {
    ModelVariable {
        unit,
        start: Some(start),
        description,
        ..base(name, vr, ty, Causality::Parameter, Variability::Fixed)
    }
}

const fn input(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    start: f64,
    description: &'static str,
) -> ModelVariable {
    ModelVariable {
        unit: Some(unit),
        start: Some(start),
        description,
        ..base(
            name,
            vr,
            VarType::Real,
            Causality::Input,
            Variability::Continuous,
        )
    }
}

const fn output(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    description: &'static str,
) -> ModelVariable {
    ModelVariable {
        unit: Some(unit),
        description,
        // Every continuous Real output has its first derivative (fmi2GetRealOutputDerivatives).
        has_derivative: true,
        ..base(
            name,
            vr,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
        )
    }
}

const DEG: Option<&str> = Some("deg");
/// The take-off keyframe of the built-in reference vault, θ1..θ6 in degrees (the start of the θ inputs).
const TAKEOFF_DEG: [f64; 6] = [163.0, 0.0, 1.0, 0.0, 9.0, -36.0];
const RAD: f64 = std::f64::consts::PI / 180.0;

macro_rules! theta {
    ($k:literal, $i:literal) => {
        ModelVariable {
            display_unit: DEG,
            ..input(
                concat!("vaulter.theta", $k),
                vr::THETA1 + $i,
                "rad",
                TAKEOFF_DEG[$i] * RAD,
                concat!(
                    "Joint angle theta",
                    $k,
                    " (rad; the column theta",
                    $k,
                    "_deg of reference_vault.csv); used when vaulter.useJointAngles = true"
                ),
            )
        }
    };
}

macro_rules! point {
    ($axis:literal, $first:expr, $i:literal, $n:literal) => {
        output(
            concat!("body.", $axis, "[", $n, "]"),
            $first + $i,
            "m",
            concat!(
                $axis,
                " in the tip frame x2-y2 of body point ",
                $n,
                " of 7 (hands, elbow, shoulder, crown, hip, knee, ankle)"
            ),
        )
    };
}

/// THE variable table of Vaulter.fmu, sorted by value reference.
pub static VARIABLES: &[ModelVariable] = &[
    ModelVariable {
        display_unit: DEG,
        min: Some(0.0),
        max: Some(std::f64::consts::FRAC_PI_2),
        ..param("control.switchAngle", vr::SWITCH_ANGLE, VarType::Real, Some("rad"), 60.0 * RAD,
            "Pole chord angle phi at which the control switches from f(phi) to f(h_m,rel) (Eq. 4)")
    },
    ModelVariable {
        min: Some(0.0),
        ..param("control.releaseHeight", vr::RELEASE_HEIGHT, VarType::Real, Some("1"), 1.1,
            "Relative height h_m,rel = h_m / L at which the vaulter releases the pole")
    },
    param("control.interpolation", vr::INTERPOLATION, VarType::Enumeration("Interpolation"), None, 2.0,
        "Interpolation of the reference COM tables between keyframes: linear (the paper) or monotone cubic"),
    param("vaulter.useJointAngles", vr::USE_JOINT_ANGLES, VarType::Boolean, None, 0.0,
        "true: the posture is the inputs vaulter.theta1..6 (Eq. 1) instead of the built-in technique (Eq. 4)"),
    param("vaulter.reference", vr::REFERENCE, VarType::Enumeration("ReferenceSet"), None, 1.0,
        "Keyframe set of the technique: drucker2018 (the paper's postures), retimed or realTime (re-timed towards real vaults; realTime for its scenario of PoleVault parameters); as PoleVault.fmu's vaulter.reference"),
    ModelVariable {
        display_unit: DEG,
        ..input("pole.chordAngle", vr::PHI, "rad", 30.0 * RAD,
            "Chord angle phi of the pole above the horizontal (Eq. 3): PoleVault.fmu's pole.chordAngle")
    },
    input("vaulter.hRel", vr::HREL, "1", 0.3125,
        "Relative height h_m,rel = h_m / L of the vaulter's mass (Eq. 3): PoleVault.fmu's vaulter.hRel"),
    theta!("1", 0),
    theta!("2", 1),
    theta!("3", 2),
    theta!("4", 3),
    theta!("5", 4),
    theta!("6", 5),
    ModelVariable {
        ..output("vaulter.xRel", vr::X_REL, "m", "Prescribed mass-centre position along the tip-frame axis x2 (to PoleVault.fmu's input.xRel)")
    },
    ModelVariable {
        ..output("vaulter.yRel", vr::Y_REL, "m", "Prescribed mass-centre position along the tip-frame axis y2 (to PoleVault.fmu's input.yRel)")
    },
    output("vaulter.vxRel", vr::VX_REL, "m/s", "Time derivative of vaulter.xRel"),
    output("vaulter.vyRel", vr::VY_REL, "m/s", "Time derivative of vaulter.yRel"),
    ModelVariable {
        description: "true once the vaulter releases the pole (to PoleVault.fmu's input.release)",
        ..base("vaulter.release", vr::RELEASE, VarType::Boolean, Causality::Output, Variability::Discrete)
    },
    ModelVariable {
        description: "Phase of the technique: 1 = control by the pole angle, 2 = control by the relative height, 3 = flight",
        ..base("vault.phase", vr::PHASE, VarType::Integer, Causality::Output, Variability::Discrete)
    },
    point!("x", vr::BODY_X1, 0, "1"),
    point!("x", vr::BODY_X1, 1, "2"),
    point!("x", vr::BODY_X1, 2, "3"),
    point!("x", vr::BODY_X1, 3, "4"),
    point!("x", vr::BODY_X1, 4, "5"),
    point!("x", vr::BODY_X1, 5, "6"),
    point!("x", vr::BODY_X1, 6, "7"),
    point!("y", vr::BODY_Y1, 0, "1"),
    point!("y", vr::BODY_Y1, 1, "2"),
    point!("y", vr::BODY_Y1, 2, "3"),
    point!("y", vr::BODY_Y1, 3, "4"),
    point!("y", vr::BODY_Y1, 4, "5"),
    point!("y", vr::BODY_Y1, 5, "6"),
    point!("y", vr::BODY_Y1, 6, "7"),
];

const fn unit(
    name: &'static str,
    m: i32,
    s: i32,
    rad: i32,
    display: &'static [(&'static str, f64)],
) -> UnitDef {
    UnitDef {
        name,
        kg: 0,
        m,
        s,
        rad,
        factor: 1.0,
        display,
    }
}

/// The units (as PoleVault.fmu declares them).
static VAULTER_UNITS: [UnitDef; 4] = [
    unit("m", 1, 0, 0, &[]),
    unit("m/s", 1, -1, 0, &[]),
    unit("rad", 0, 0, 1, &[("deg", 57.29577951308232)]),
    unit("1", 0, 0, 0, &[]),
];

static DESCRIPTION: Description = Description {
    model_name: "Vaulter",
    model_identifier: MODEL_IDENTIFIER,
    description: "The six-segment vaulter of Druecker, Schneider, Ghothra and Bargmann, Sports Engineering 21:85-93 \
                  (2018), Table 1 and Eq. 1, with its technique control (Eq. 4 on the reference keyframes, the \
                  switch and the release rule): from the pole's chord angle and the relative height of the mass \
                  (PoleVault.fmu) to the prescribed mass-centre position in the tip frame and the release",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("vaulter ", env!("CARGO_PKG_VERSION"), " (Rust; generated from vaulter/src/lib.rs)"),
    units: &VAULTER_UNITS,
    enumerations: &[INTERPOLATION_ENUMERATION, REFERENCE_SET_ENUMERATION],
    log_categories: &[("logEvents", "Technique events: phase switch, release.")],
    default_experiment: [0.0, 2.5, 0.001],
};

// ------------------------------------------------------------------------------------------------ the model

/// Vaulter.fmu's model state.
#[derive(Clone, Debug)]
pub struct Vaulter {
    /// Every keyframe set; `params.vaulter_reference` chooses the one used.
    references: Arc<ReferenceVaults>,
    /// control.switchAngle, control.releaseHeight, control.interpolation, vaulter.reference (the rest unused).
    params: VaultParams,
    use_joint_angles: bool,
    /// Inputs: φ, h_m,rel, θ1..θ6.
    phi: f64,
    hrel: f64,
    theta: [f64; 6],
    /// Input derivatives given for the next step (φ's is used only at the start).
    der: Option<[f64; 8]>,
    /// The inputs at the previous communication point (time, h_m,rel, θ), for backward differences.
    prev: Option<(f64, f64, [f64; 6])>,
    technique: Option<Technique>,
    out: Out,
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
    fn new(references: ReferenceVaults) -> Self {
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
            v.set(var, var.start.expect("start"))
                .expect("start values are valid");
        }
        v
    }

    /// A model with the built-in keyframe sets.
    pub fn builtin() -> Self {
        Self::new(ReferenceVaults::builtin())
    }

    /// The keyframe set in use (`vaulter.reference`).
    fn reference(&self) -> &ReferenceVault {
        self.references.get(self.params.vaulter_reference)
    }

    /// The outputs.
    pub fn outputs(&self) -> Out {
        self.out
    }

    /// The outputs from readings `r` a time `dt` after them, with the technique `t` (in its phase).
    fn compute(&self, t: &Technique, r: &Readings, dt: f64, theta_rate: [f64; 6]) -> Out {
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
    fn start_technique(&self, t0: f64) -> Technique {
        let dphi = self.der.map_or(0.0, |d| d[0]);
        Technique::start(t0, self.phi, dphi)
    }

    fn rates(&self, t: f64) -> (f64, [f64; 6]) {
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
}

fn finite(name: &str, x: f64) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{name}: {x} is not finite"))
    }
}

impl CoSimModel for Vaulter {
    const MAGIC: u64 = 0x5641_554c_5445_5246; // "VAULTERF"
    const STATE_MAGIC: [u8; 8] = *b"VLFMUST\0";
    const STATE_VERSION: u32 = 2;

    fn guid() -> &'static str {
        GUID
    }
    fn description() -> &'static Description {
        &DESCRIPTION
    }
    fn variables() -> &'static [ModelVariable] {
        VARIABLES
    }

    fn instantiate(resources: Option<PathBuf>) -> Result<(Self, Option<String>), String> {
        let Some(dir) = resources else {
            return Ok((
                Self::builtin(),
                Some("no resource directory; using the built-in reference vault (and the other built-in keyframe sets)".into()),
            ));
        };
        let (references, warnings) = ReferenceVaults::load(&dir).map_err(|e| e.to_string())?;
        let warning = (!warnings.is_empty()).then(|| warnings.join("; "));
        Ok((Self::new(references), warning))
    }

    fn get(&self, v: &ModelVariable) -> Result<f64, String> {
        let o = match &self.technique {
            Some(_) => self.out,
            None => {
                // Before fmi2ExitInitializationMode: the outputs the start would give.
                let mut probe = self.start_technique(0.0);
                let r = probe.sense(0.0, self.phi, self.hrel, 0.0);
                self.compute(&probe, &r, 0.0, [0.0; 6])
            }
        };
        Ok(match v.vr {
            vr::SWITCH_ANGLE => self.params.control_switch_angle,
            vr::RELEASE_HEIGHT => self.params.control_release_height,
            vr::INTERPOLATION => self.params.control_interpolation as i32 as f64,
            vr::USE_JOINT_ANGLES => f64::from(u8::from(self.use_joint_angles)),
            vr::REFERENCE => self.params.vaulter_reference as i32 as f64,
            vr::PHI => self.phi,
            vr::HREL => self.hrel,
            r if (vr::THETA1..vr::THETA1 + 6).contains(&r) => self.theta[(r - vr::THETA1) as usize],
            vr::X_REL => o.rel[0],
            vr::Y_REL => o.rel[1],
            vr::VX_REL => o.vrel[0],
            vr::VY_REL => o.vrel[1],
            vr::RELEASE => f64::from(u8::from(o.release)),
            vr::PHASE => f64::from(o.phase),
            r if (vr::BODY_X1..vr::BODY_X1 + 7).contains(&r) => {
                o.points[(r - vr::BODY_X1) as usize][0]
            }
            r if (vr::BODY_Y1..vr::BODY_Y1 + 7).contains(&r) => {
                o.points[(r - vr::BODY_Y1) as usize][1]
            }
            r => return Err(format!("no value for vr {r}")),
        })
    }

    fn set(&mut self, v: &ModelVariable, x: f64) -> Result<(), String> {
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

    fn set_input_derivative(&mut self, v: &ModelVariable, x: f64) -> Result<(), String> {
        let k = match v.vr {
            vr::PHI => 0,
            vr::HREL => 1,
            r => 2 + (r - vr::THETA1) as usize,
        };
        let mut d = self.der.unwrap_or_else(|| {
            // Unset rates: as without derivatives.
            let (dh, dth) = self.rates(self.prev.map_or(0.0, |p| p.0));
            let mut d = [0.0; 8];
            d[1] = dh;
            d[2..].copy_from_slice(&dth);
            d
        });
        d[k] = x;
        self.der = Some(d);
        Ok(())
    }

    fn output_derivative(&self, v: &ModelVariable) -> Result<f64, String> {
        let o = &self.out;
        match v.vr {
            vr::X_REL => Ok(o.vrel[0]),
            vr::Y_REL => Ok(o.vrel[1]),
            vr::VX_REL => Ok(o.arel[0]),
            vr::VY_REL => Ok(o.arel[1]),
            r if (vr::BODY_X1..vr::BODY_X1 + 7).contains(&r) => {
                Ok(o.dpoints[(r - vr::BODY_X1) as usize][0])
            }
            r if (vr::BODY_Y1..vr::BODY_Y1 + 7).contains(&r) => {
                Ok(o.dpoints[(r - vr::BODY_Y1) as usize][1])
            }
            r => Err(format!("vr {r} has no derivative")),
        }
    }

    fn initialize(&mut self, start_time: f64) -> Result<Option<String>, String> {
        let mut t = self.start_technique(start_time);
        let r = t.sense(
            start_time,
            self.phi,
            self.hrel,
            self.der.map_or(0.0, |d| d[1]),
        );
        self.out = self.compute(&t, &r, 0.0, [0.0; 6]);
        self.technique = Some(t);
        self.prev = Some((start_time, self.hrel, self.theta));
        self.der = None;
        // A keyframe set made for a scenario of parameters: say where this vaulter's own parameters depart
        // from it (the pole's and the losses' are PoleVault.fmu's).
        let set = self.params.vaulter_reference;
        let own = [
            "control.switchAngle",
            "control.releaseHeight",
            "control.interpolation",
        ];
        let differ: Vec<String> = self
            .params
            .scenario_differences(self.reference())
            .into_iter()
            .filter(|d| own.iter().any(|n| d.starts_with(&format!("{n} "))))
            .collect();
        Ok((!differ.is_empty()).then(|| {
            format!(
                "vaulter.reference = {} was made for its scenario of parameters (resources/{}); this vaulter \
                 differs: {}. Its timing is measured for the scenario only",
                set.item_name(),
                set.file_name(),
                differ.join(", ")
            )
        }))
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(&str)) -> Result<(), StepError> {
        let Some(mut tech) = self.technique else {
            return Err(StepError::Error("not initialized".into()));
        };
        let (dhrel, dtheta) = self.rates(t);
        let p = self.params.clone();
        let mut r = tech.sense(t, self.phi, self.hrel, dhrel);
        // The vault's loop inside one communication step: events at the start, the step cut at the coming
        // event, the readings extrapolated to it (Eq. 3 is linear over a step).
        let (mut tt, mut rem) = (t, h);
        for _ in 0..4 {
            let e = tech.events(&p, self.reference(), &r, rem);
            if e.switched {
                log(&format!("t = {tt:.4} s: pole angle {:.2} deg passes the switch angle, control by h_m,rel = {:.4}", r.phi.to_degrees(), r.hrel));
            }
            if e.released {
                log(&format!(
                    "t = {tt:.4} s: release at h_m,rel = {:.4}",
                    r.hrel
                ));
            }
            let hs = tech.event_step(&p, &r, rem);
            if tech.phase() == Phase::Flight || hs >= rem {
                break;
            }
            r = Readings {
                phi: r.phi + r.dphi * hs,
                hrel: r.hrel + r.dhrel * hs,
                ..r
            };
            tt += hs;
            rem -= hs;
        }
        let mut out = self.compute(&tech, &r, rem, dtheta);
        // The release at the end of the step: the rule at t + h, its look-ahead widened from a tenth to half a
        // step (5 h × EVENT_SNAP), so that a master applying vaulter.release at communication points releases
        // at the one nearest the release the built-in vault locates inside its step.
        if tech.phase() == Phase::RelativeHeight {
            let mut probe = tech;
            let ahead = Readings {
                phi: r.phi + r.dphi * rem,
                hrel: r.hrel + r.dhrel * rem,
                ..r
            };
            if probe.events(&p, self.reference(), &ahead, 5.0 * h).released {
                out.release = true;
            }
        }
        self.out = out;
        self.technique = Some(tech);
        self.prev = Some((t, self.hrel, self.theta));
        self.der = None;
        Ok(())
    }

    fn save(&self) -> Vec<f64> {
        let mut v = vec![
            self.params.control_switch_angle,
            self.params.control_release_height,
            self.params.control_interpolation as i32 as f64,
            f64::from(u8::from(self.use_joint_angles)),
            self.phi,
            self.hrel,
        ];
        v.extend_from_slice(&self.theta);
        v.push(f64::from(u8::from(self.der.is_some())));
        v.extend_from_slice(&self.der.unwrap_or([0.0; 8]));
        v.push(f64::from(u8::from(self.prev.is_some())));
        let (pt, ph, pth) = self.prev.unwrap_or((0.0, 0.0, [0.0; 6]));
        v.push(pt);
        v.push(ph);
        v.extend_from_slice(&pth);
        v.push(f64::from(u8::from(self.technique.is_some())));
        v.extend_from_slice(
            &self
                .technique
                .map_or([1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0], |t| t.to_array()),
        );
        let o = &self.out;
        v.extend_from_slice(&[
            o.rel[0],
            o.rel[1],
            o.vrel[0],
            o.vrel[1],
            f64::from(u8::from(o.release)),
            f64::from(o.phase),
        ]);
        for p in &o.points {
            v.extend_from_slice(p);
        }
        v.extend_from_slice(&o.arel);
        for p in &o.dpoints {
            v.extend_from_slice(p);
        }
        v.push(self.params.vaulter_reference as i32 as f64);
        v
    }

    fn load(fresh: &Self, d: &[f64]) -> Result<Self, String> {
        const N: usize = 6 + 6 + 1 + 8 + 1 + 8 + 1 + 8 + 6 + 14 + 2 + 14 + 1;
        if d.len() != N {
            return Err(format!("{} numbers, a Vaulter state has {N}", d.len()));
        }
        if let Some(x) = d.iter().find(|x| !x.is_finite()) {
            return Err(format!("{x} is not finite"));
        }
        let flag = |x: f64, what: &str| match x {
            0.0 => Ok(false),
            1.0 => Ok(true),
            _ => Err(format!("{what}: {x} is not a Boolean")),
        };
        let mut m = fresh.clone();
        // Parameters and inputs as fmi2Set* would accept them.
        for (k, r) in [vr::SWITCH_ANGLE, vr::RELEASE_HEIGHT, vr::INTERPOLATION]
            .iter()
            .enumerate()
        {
            let var = VARIABLES.iter().find(|w| w.vr == *r).expect("in the table");
            m.set(var, d[k]).map_err(|e| format!("{}: {e}", var.name))?;
        }
        let var = VARIABLES
            .iter()
            .find(|w| w.vr == vr::REFERENCE)
            .expect("in the table");
        m.set(var, d[N - 1])
            .map_err(|e| format!("{}: {e}", var.name))?;
        m.use_joint_angles = flag(d[3], "vaulter.useJointAngles")?;
        m.phi = d[4];
        m.hrel = d[5];
        m.theta.copy_from_slice(&d[6..12]);
        let mut der = [0.0; 8];
        der.copy_from_slice(&d[13..21]);
        m.der = flag(d[12], "derivatives given")?.then_some(der);
        let mut pth = [0.0; 6];
        pth.copy_from_slice(&d[24..30]);
        m.prev = flag(d[21], "previous point")?.then_some((d[22], d[23], pth));
        let mut ta = [0.0; 8];
        ta.copy_from_slice(&d[31..39]);
        m.technique = if flag(d[30], "started")? {
            Some(Technique::from_array(&ta)?)
        } else {
            None
        };
        let o = &d[39..];
        let phase = o[5];
        let valid = [1.0, 2.0, 3.0].contains(&phase) || (phase == 0.0 && m.technique.is_none());
        if !valid {
            return Err(format!("vault.phase {phase} is not a phase"));
        }
        let mut points = [[0.0; 2]; 7];
        let mut dpoints = [[0.0; 2]; 7];
        for k in 0..7 {
            points[k] = [o[6 + 2 * k], o[7 + 2 * k]];
            dpoints[k] = [o[22 + 2 * k], o[23 + 2 * k]];
        }
        m.out = Out {
            rel: [o[0], o[1]],
            vrel: [o[2], o[3]],
            release: flag(o[4], "vaulter.release")?,
            phase: phase as i32,
            points,
            arel: [o[20], o[21]],
            dpoints,
        };
        Ok(m)
    }
}

/// The FMU instance type: the generic slave of polevault's FMI layer around [`Vaulter`]. The exports are in
/// `vaulter-fmu` (`polevault::fmi2_exports!(vaulter::Instance)`), so that this crate (the model and its table)
/// can be linked by tools such as fmu-pack.
pub type Instance = Slave<Vaulter>;

/// Vaulter.fmu's modelDescription.xml, generated from [`VARIABLES`], with [`GUID`].
pub fn model_description_xml() -> String {
    polevault::fmi::cosim::model_description_xml::<Vaulter>(GUID)
}

/// The description with another GUID (to compute the GUID of a new table).
pub fn model_description_xml_with_guid(guid: &str) -> String {
    polevault::fmi::cosim::model_description_xml::<Vaulter>(guid)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn guid_of(text: &str) -> String {
        String::from_utf8(polevault::fmi::model_description::guid_of_text(text.as_bytes()).to_vec())
            .unwrap()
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
        assert_ne!(GUID, polevault::fmi::GUID);
    }

    #[test]
    fn table_is_sorted_and_named_like_polevault() {
        for w in VARIABLES.windows(2) {
            assert!(w[0].vr < w[1].vr, "{}", w[1].name);
        }
        assert_eq!(INTERPOLATION_ENUMERATION.0, "Interpolation");
        // Parameters named as PoleVault.fmu names them, with the same defaults.
        for name in [
            "control.switchAngle",
            "control.releaseHeight",
            "control.interpolation",
        ] {
            let ours = VARIABLES.iter().find(|v| v.name == name).unwrap();
            let theirs = polevault::fmi::by_name(name).unwrap();
            assert_eq!(ours.ty, theirs.ty, "{name}");
            let info = polevault::vault::VaultParams::info(name).unwrap();
            assert_eq!(
                ours.start,
                Some((info.get)(&VaultParams::default())),
                "{name}"
            );
        }
        // The coupling: PoleVault outputs -> Vaulter inputs, Vaulter outputs -> PoleVault inputs.
        use polevault::fmi::variables::Causality as C;
        for name in ["pole.chordAngle", "vaulter.hRel"] {
            assert_eq!(polevault::fmi::by_name(name).unwrap().causality, C::Output);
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
                polevault::fmi::by_name(theirs).unwrap(),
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
        m.initialize(0.0).unwrap();
        m.do_step(0.0, 1e-3, &mut |_| {}).unwrap();
        let data = m.save();
        let back = Vaulter::load(&Vaulter::builtin(), &data).unwrap();
        assert_eq!(back.save(), data);
        let mut bad = data.clone();
        bad[31] = 7.0; // phase
        assert!(Vaulter::load(&Vaulter::builtin(), &bad).is_err());
        assert!(Vaulter::load(&Vaulter::builtin(), &data[1..]).is_err());
    }

    /// `vaulter.reference` chooses the keyframe set (f(φ) of the chosen file at the start), refuses what is not an
    /// item, and is kept in the model state.
    #[test]
    fn vaulter_reference_selects_the_keyframe_set() {
        let var = |r: u32| VARIABLES.iter().find(|w| w.vr == r).unwrap();
        let phi = 45.0 * RAD;
        let run = |set: f64| {
            let mut m = Vaulter::builtin();
            m.set(var(vr::REFERENCE), set).unwrap();
            m.set(var(vr::PHI), phi).unwrap();
            m.initialize(0.0).unwrap();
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
            assert_eq!(m.get(var(vr::REFERENCE)).unwrap(), f64::from(set as i32));
        }
        let (a, b) = (paper.outputs().rel, retimed.outputs().rel);
        assert!(
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() > 0.01,
            "{a:?} {b:?}"
        );
        let mut m = Vaulter::builtin();
        for bad in [0.0, 4.0, 1.5, f64::NAN] {
            let e = m.set(var(vr::REFERENCE), bad).unwrap_err();
            assert!(e.contains("is not an item of ReferenceSet"), "{e}");
        }
        assert_eq!(m.params.vaulter_reference, ReferenceSet::Drucker2018);
        let back = Vaulter::load(&Vaulter::builtin(), &retimed.save()).unwrap();
        assert_eq!(back.params.vaulter_reference, ReferenceSet::Retimed);
        assert_eq!(back.outputs().rel, b);
        let mut bad = retimed.save();
        *bad.last_mut().unwrap() = 9.0;
        assert!(Vaulter::load(&Vaulter::builtin(), &bad)
            .unwrap_err()
            .contains("vaulter.reference"));
    }

    /// realTime is a set for a scenario: the vaulter warns at initialisation where its own parameters
    /// (control.releaseHeight here) depart from it, and not when they are the scenario's.
    #[test]
    fn the_real_time_set_warns_where_the_vaulter_departs_from_its_scenario() {
        let var = |r: u32| VARIABLES.iter().find(|w| w.vr == r).unwrap();
        let mut m = Vaulter::builtin();
        m.set(var(vr::REFERENCE), 3.0).unwrap();
        assert_eq!(m.params.vaulter_reference, ReferenceSet::RealTime);
        let w = m.clone().initialize(0.0).unwrap().expect("a warning");
        assert!(
            w.contains("vaulter.reference = realTime")
                && w.contains("control.releaseHeight = 1.1 (the set was made for 1.17)"),
            "{w}"
        );
        // the pole's and the losses' parameters of the scenario are PoleVault's, not named here
        assert!(!w.contains("pole.length"), "{w}");
        m.set(var(vr::RELEASE_HEIGHT), 1.17).unwrap();
        assert_eq!(m.initialize(0.0).unwrap(), None);
        let mut paper = Vaulter::builtin();
        assert_eq!(paper.initialize(0.0).unwrap(), None);
    }
}
