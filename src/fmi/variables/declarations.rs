//! What the variable table refers to and modelDescription.xml declares before the variables: the log
//! categories (fmi2SetDebugLogging), the units (UnitDefinitions) and the enumeration types (TypeDefinitions),
//! whose items are those of the Rust enums.

use crate::vault::{
    Interpolation, MotionSource, PoleModel, PoleVelocity, ProfileSource, ReferenceSet,
    StiffnessFrom,
};

/// The log categories the FMU declares and filters by (fmi2SetDebugLogging).
pub const LOG_CATEGORIES: [(LogCategory, &str); 4] = [
    (
        LogCategory::StatusError,
        "Errors: illegal call sequences, invalid arguments, failed initialisation (status fmi2Error / fmi2Fatal).",
    ),
    (
        LogCategory::StatusWarning,
        "Warnings and discarded steps (status fmi2Warning / fmi2Discard), e.g. a missing resource file.",
    ),
    (
        LogCategory::Events,
        "Vault events: phase switch, pole release, maximum height.",
    ),
    (
        LogCategory::Solver,
        "Solver statistics: Newton iterations, step cuts.",
    ),
];

/// A log category of [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogCategory {
    /// logStatusError
    StatusError = 0,
    /// logStatusWarning
    StatusWarning = 1,
    /// logEvents
    Events = 2,
    /// logSolver
    Solver = 3,
}

impl LogCategory {
    /// The category's name in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            LogCategory::StatusError => "logStatusError",
            LogCategory::StatusWarning => "logStatusWarning",
            LogCategory::Events => "logEvents",
            LogCategory::Solver => "logSolver",
        }
    }

    /// The category with this name.
    pub fn from_name(name: &str) -> Option<Self> {
        LOG_CATEGORIES
            .iter()
            .map(|(c, _)| *c)
            .find(|c| c.name() == name)
    }
}

/// A unit of UnitDefinitions: name, SI base-unit exponents (kg, m, s, rad), factor, display units
/// (name, factor, offset).
pub struct UnitDef {
    /// Unit name.
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Factor to the SI base units.
    pub factor: f64,
    /// Display units: name and factor.
    pub display: &'static [(&'static str, f64)],
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32) -> UnitDef {
    UnitDef {
        name,
        kg,
        m,
        s,
        rad: 0,
        factor: 1.0,
        display: &[],
    }
}

/// Every unit a variable uses; the test checks that each is used and each used one is here.
pub const UNITS: &[UnitDef] = &[
    UnitDef {
        display: &[("mm", 1000.0)],
        ..unit("m", 0, 1, 0)
    },
    UnitDef {
        factor: 0.01,
        ..unit("cm", 0, 1, 0)
    },
    unit("s", 0, 0, 1),
    unit("kg", 1, 0, 0),
    unit("m/s", 0, 1, -1),
    unit("m/s2", 0, 1, -2),
    unit("kg/m3", 1, -3, 0),
    unit("N", 1, 1, -2),
    unit("N.m", 1, 2, -2),
    unit("N.m2", 1, 3, -2),
    UnitDef {
        display: &[("GPa", 1e-9)],
        ..unit("Pa", 1, -1, -2)
    },
    unit("J", 1, 2, -2),
    unit("W", 1, 2, -3),
    unit("Hz", 0, 0, -1),
    UnitDef {
        rad: 1,
        display: &[("deg", 57.29577951308232)],
        ..unit("rad", 0, 0, 0)
    },
    unit("1", 0, 0, 0),
];

/// An item of an Enumeration type: name, value, description.
pub type EnumItem = (&'static str, i32, &'static str);

/// The Interpolation enumeration (how the reference tables are interpolated), also declared by Vaulter.fmu.
pub const INTERPOLATION_ENUMERATION: (&str, &str, &[EnumItem]) = (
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
pub const REFERENCE_SET_ENUMERATION: (&str, &str, &[EnumItem]) = (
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
pub const ENUMERATIONS: &[(&str, &str, &[EnumItem])] = &[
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::variables::{by_name, Binding, VARIABLES};
    use crate::vault::{ParamKind, ParamValue, VaultParams};
    use std::collections::HashSet;

    #[test]
    fn units_declared_and_used() {
        let declared: HashSet<_> = UNITS.iter().map(|u| u.name).collect();
        let used: HashSet<_> = VARIABLES.iter().filter_map(|v| v.unit).collect();
        assert_eq!(declared, used);
        for v in VARIABLES {
            if let Some(d) = v.display_unit {
                let u = UNITS.iter().find(|u| Some(u.name) == v.unit).unwrap();
                assert!(u.display.iter().any(|(n, _)| *n == d), "{}", v.name);
            }
        }
    }

    #[test]
    fn enumerations_match_rust_enums() {
        for (name, _, items) in ENUMERATIONS {
            let kind = match *name {
                "MotionSource" => MotionSource::KIND,
                "PoleVelocity" => PoleVelocity::KIND,
                "PoleModel" => PoleModel::KIND,
                "Interpolation" => Interpolation::KIND,
                "StiffnessFrom" => StiffnessFrom::KIND,
                "ReferenceSet" => ReferenceSet::KIND,
                "ProfileSource" => ProfileSource::KIND,
                _ => panic!("unknown enumeration {name}"),
            };
            let ParamKind::Enumeration(rust_name, rust_items) = kind else {
                panic!("{name}")
            };
            assert_eq!(rust_name, *name);
            let ours: Vec<_> = items.iter().map(|(n, v, _)| (*n, *v)).collect();
            assert_eq!(ours, rust_items.to_vec(), "{name}");
        }
        assert!(MotionSource::from_i32(3).is_none());
        assert!(PoleVelocity::from_i32(0).is_none());
    }

    #[test]
    fn enumeration_errors_list_the_items() {
        assert_eq!(
            MotionSource::from_f64(7.0).unwrap_err(),
            "7 is not an item of MotionSource (1 = reference, 2 = external)"
        );
        let v = by_name("control.interpolation").unwrap();
        let Binding::Param { set, .. } = v.binding else {
            panic!("an enumeration parameter")
        };
        let mut p = VaultParams::default();
        assert_eq!(
            set(&mut p, 0.0).unwrap_err(),
            "0 is not an item of Interpolation (1 = linear, 2 = monotoneCubic)"
        );
        assert_eq!(p, VaultParams::default());
    }
}
