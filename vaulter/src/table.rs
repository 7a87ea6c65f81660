//! THE variable table of Vaulter.fmu ([`VARIABLES`], sorted by value reference), its units and the header of
//! its modelDescription.xml; the text is written by the generic writer of `fmi2`.

use fmi2::{Causality, Description, Initial, UnitDef, VarType, Variability, Variable};

use crate::MODEL_IDENTIFIER;
use polevault::vault::enumerations::{INTERPOLATION_ENUMERATION, REFERENCE_SET_ENUMERATION};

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

/// How Vaulter.fmu binds a variable: its start value (parameters and inputs, Booleans and Integers as 0 / 1 /
/// n), the inputs an output depends on directly, and whether a Real output has its first derivative.
#[derive(Clone, Copy, Debug)]
pub struct Bind {
    /// Start value of parameters and inputs.
    pub start: Option<f64>,
    /// Outputs: the value references of the inputs it depends on directly (none: inputs act through fmi2DoStep).
    pub depends_on: &'static [u32],
    /// Real outputs: whether fmi2GetRealOutputDerivatives gives its first derivative.
    pub has_derivative: bool,
}

/// One variable of Vaulter.fmu.
pub type ModelVariable = Variable<Bind>;

const NO_BIND: Bind = Bind {
    start: None,
    depends_on: &[],
    has_derivative: false,
};

const fn base(
    name: &'static str,
    vr: u32,
    ty: VarType,
    causality: Causality,
    variability: Variability,
) -> ModelVariable {
    Variable {
        name,
        vr,
        ty,
        causality,
        variability,
        initial: match causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::Input => None,
            _ => Some(Initial::Calculated),
        },
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        description: "",
        binding: NO_BIND,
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
    Variable {
        unit,
        description,
        binding: Bind {
            start: Some(start),
            ..NO_BIND
        },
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
    Variable {
        unit: Some(unit),
        description,
        binding: Bind {
            start: Some(start),
            ..NO_BIND
        },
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
    Variable {
        unit: Some(unit),
        description,
        // Every continuous Real output has its first derivative (fmi2GetRealOutputDerivatives).
        binding: Bind {
            has_derivative: true,
            ..NO_BIND
        },
        ..base(
            name,
            vr,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
        )
    }
}

pub(crate) const DEG: Option<&str> = Some("deg");
/// The take-off keyframe of the built-in reference vault, θ1..θ6 in degrees (the start of the θ inputs).
pub(crate) const TAKEOFF_DEG: [f64; 6] = [163.0, 0.0, 1.0, 0.0, 9.0, -36.0];
pub(crate) const RAD: f64 = std::f64::consts::PI / 180.0;

macro_rules! theta {
    ($k:literal, $i:literal) => {
        Variable {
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
    Variable {
        display_unit: DEG,
        min: Some(0.0),
        max: Some(std::f64::consts::FRAC_PI_2),
        ..param("control.switchAngle", vr::SWITCH_ANGLE, VarType::Real, Some("rad"), 60.0 * RAD,
            "Pole chord angle phi at which the control switches from f(phi) to f(h_m,rel) (Eq. 4)")
    },
    Variable {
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
    Variable {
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
    Variable {
        ..output("vaulter.xRel", vr::X_REL, "m", "Prescribed mass-centre position along the tip-frame axis x2 (to PoleVault.fmu's input.xRel)")
    },
    Variable {
        ..output("vaulter.yRel", vr::Y_REL, "m", "Prescribed mass-centre position along the tip-frame axis y2 (to PoleVault.fmu's input.yRel)")
    },
    output("vaulter.vxRel", vr::VX_REL, "m/s", "Time derivative of vaulter.xRel"),
    output("vaulter.vyRel", vr::VY_REL, "m/s", "Time derivative of vaulter.yRel"),
    Variable {
        description: "true once the vaulter releases the pole (to PoleVault.fmu's input.release)",
        ..base("vaulter.release", vr::RELEASE, VarType::Boolean, Causality::Output, Variability::Discrete)
    },
    Variable {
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
        rad,
        display,
        ..UnitDef::si(name, 0, m, s)
    }
}

/// The units (as PoleVault.fmu declares them).
static VAULTER_UNITS: [UnitDef; 4] = [
    unit("m", 1, 0, 0, &[]),
    unit("m/s", 1, -1, 0, &[]),
    unit("rad", 0, 0, 1, &[("deg", 57.29577951308232)]),
    unit("1", 0, 0, 0, &[]),
];

/// Vaulter.fmu's header of modelDescription.xml.
pub static DESCRIPTION: Description = Description {
    model_name: "Vaulter",
    model_identifier: MODEL_IDENTIFIER,
    description: "The six-segment vaulter of Druecker, Schneider, Ghothra and Bargmann, Sports Engineering 21:85-93 \
                  (2018), Table 1 and Eq. 1, with its technique control (Eq. 4 on the reference keyframes, the \
                  switch and the release rule): from the pole's chord angle and the relative height of the mass \
                  (PoleVault.fmu) to the prescribed mass-centre position in the tip frame and the release",
    version: env!("CARGO_PKG_VERSION"),
    license: env!("CARGO_PKG_LICENSE"),
    generation_tool: concat!("vaulter ", env!("CARGO_PKG_VERSION"), " (Rust; generated from the variable table by fmi2)"),
    units: &VAULTER_UNITS,
    enumerations: &[INTERPOLATION_ENUMERATION, REFERENCE_SET_ENUMERATION],
    log_categories: &[
        (
            "logStatusError",
            "Errors: illegal call sequences, invalid arguments (status fmi2Error / fmi2Fatal).",
        ),
        (
            "logStatusWarning",
            "Warnings and discarded steps (status fmi2Warning / fmi2Discard).",
        ),
        ("logEvents", "Technique events: phase switch, release."),
    ],
    default_experiment: [0.0, 2.5, 0.001],
    max_input_derivative_order: 1,
    max_output_derivative_order: 1,
};
