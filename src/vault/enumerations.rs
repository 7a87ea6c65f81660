//! The item descriptions of the vault's enumerations, as both FMUs declare them (the TypeDefinitions of their
//! model descriptions): name, description and items (name, value, description) per type; the values are those
//! of the Rust enums and the names those of the parameter list.

use super::{
    Interpolation, MotionSource, PoleModel, PoleVelocity, ProfileSource, ReferenceSet,
    StiffnessFrom,
};

/// An enumeration type: its name, description and items (name, value, description).
pub type EnumerationType = (
    &'static str,
    &'static str,
    &'static [(&'static str, i32, &'static str)],
);

/// The Interpolation enumeration (how the reference tables are interpolated), also declared by Vaulter.fmu.
pub const INTERPOLATION_ENUMERATION: EnumerationType = (
    "Interpolation",
    "How the reference COM tables f(phi), f(h_m,rel) are interpolated between keyframes",
    &[
        (
            "linear",
            Interpolation::Linear as i32,
            "Straight lines between keyframes, as in the paper (the relative velocity jumps at keyframes)",
        ),
        (
            "monotoneCubic",
            Interpolation::MonotoneCubic as i32,
            "C1 monotone cubic (Fritsch-Carlson) through the same keyframes",
        ),
    ],
);

/// The ReferenceSet enumeration (the keyframe set of the reference vault), also declared by Vaulter.fmu.
pub const REFERENCE_SET_ENUMERATION: EnumerationType = (
    "ReferenceSet",
    "Keyframe set of the reference vault",
    &[
        (
            "drucker2018",
            ReferenceSet::Drucker2018 as i32,
            "resources/reference_vault.csv: postures after Druecker et al. (2018), section 2.1",
        ),
        (
            "retimed",
            ReferenceSet::Retimed as i32,
            "resources/retimed_vault.csv: the same postures re-timed towards the timing of real vaults",
        ),
        (
            "realTime",
            ReferenceSet::RealTime as i32,
            "resources/realtime_vault.csv: re-timed to the timing of real vaults for the scenario of pole and loss parameters on its '# scenario:' line (the FMU warns at initialisation where the parameters differ)",
        ),
    ],
);

/// The Enumeration types of TypeDefinitions; the values are those of the Rust enums.
pub const ENUMERATIONS: &[EnumerationType] = &[
    (
        "MotionSource",
        "Where the vaulter's relative motion in the tip frame x2-y2 comes from",
        &[
            (
                "reference",
                MotionSource::Reference as i32,
                "The built-in reference vault: f(phi), then f(h_m,rel) (Eq. 4)",
            ),
            (
                "external",
                MotionSource::External as i32,
                "The inputs input.xRel, input.yRel and input.release",
            ),
        ],
    ),
    (
        "PoleVelocity",
        "How the pole starts moving",
        &[
            (
                "presimulated",
                PoleVelocity::Presimulated as i32,
                "Cubic velocity profile fitted to a pre-simulation with the pole density reduced by 1e-6",
            ),
            (
                "atRest",
                PoleVelocity::AtRest as i32,
                "Pole at rest; only the vaulter's mass has the take-off velocity",
            ),
        ],
    ),
    (
        "PoleModel",
        "How the pole is discretised",
        &[
            (
                "beam",
                PoleModel::Beam as i32,
                "Corotational Euler-Bernoulli beam elements along the axis (pole.nElements)",
            ),
            (
                "continuum",
                PoleModel::Continuum as i32,
                "3D Neo-Hookean hexahedral tube, one-point integration with hourglass control (pole.nCirc x pole.nWall x pole.nAxial)",
            ),
        ],
    ),
    INTERPOLATION_ENUMERATION,
    (
        "StiffnessFrom",
        "Where the pole stiffness comes from",
        &[
            (
                "youngsModulus",
                StiffnessFrom::YoungsModulus as i32,
                "pole.E as given (the paper)",
            ),
            (
                "flexNumber",
                StiffnessFrom::FlexNumber as i32,
                "pole.E calibrated so that the simulated flex test gives pole.flexTarget",
            ),
        ],
    ),
    REFERENCE_SET_ENUMERATION,
    (
        "ProfileSource",
        "Where the pole's profile along its length comes from",
        &[
            (
                "standard",
                ProfileSource::Standard as i32,
                "The standard profile of the parameters: linear taper (pole.radiusTipRatio, pole.thicknessTipRatio) and raised-cosine stiffness bump (pole.stiffnessBump)",
            ),
            (
                "table",
                ProfileSource::Table as i32,
                "resources/pole_profile.csv: radius, wall and modulus ratios at stations along the pole, linear between them",
            ),
        ],
    ),
];
