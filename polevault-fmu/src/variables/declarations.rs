//! What the variable table refers to and modelDescription.xml declares before the variables: the log
//! categories (fmi2SetDebugLogging) and the units (UnitDefinitions).

use fmi2::UnitDef;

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
    pub const fn name(self) -> &'static str {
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

const fn unit(name: &'static str, kg: i32, m: i32, s: i32) -> UnitDef {
    UnitDef::si(name, kg, m, s)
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
    UnitDef {
        rad: 1,
        ..unit("rad/s", 0, 0, -1)
    },
    UnitDef {
        rad: 1,
        ..unit("rad/s2", 0, 0, -2)
    },
    unit("1", 0, 0, 0),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{by_name, Binding, VARIABLES};
    use polevault::vault::enumerations::ENUMERATIONS;
    use polevault::vault::{
        Interpolation, MotionSource, ParamKind, ParamValue, PoleModel, PoleVelocity, ProfileSource,
        ReferenceSet, StiffnessFrom, VaultParams,
    };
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
