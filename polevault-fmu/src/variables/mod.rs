//! THE variable table of the FMU: every scalar variable with its value reference, type, causality,
//! variability, initial, unit, description and how it is read and written. `modelDescription.xml` is generated
//! from this table (see [`crate::description`]) and the instance reads and writes through it, so the two
//! cannot drift apart.
//!
//! Value references are grouped: parameters 1–99, calculated parameters 100–199, inputs 200–299, outputs 300–399,
//! the pole shape 400–499. They are unique across all types and sorted in table order.
//!
//! - `declarations`: the log categories and the units the table refers to (the enumeration types are the
//!   vault's, [`polevault::vault::enumerations`]).
//! - `io`: the calculated parameters and the inputs (with their derivatives) the table binds.
//! - `table`: [`VARIABLES`] itself — the parameters generated from the one parameter list of
//!   [`polevault::vault::VaultParams`], then the calculated parameters, inputs and outputs.

mod declarations;
mod io;
mod table;

pub use declarations::{LogCategory, LOG_CATEGORIES, UNITS};
pub use fmi2::{Causality, Initial, Start, VarType, Variability};
pub use io::{initial_inputs, Calculated, InputSlot};
pub use table::VARIABLES;

use polevault::vault::{Outputs, VaultParams};

/// The model identifier: the name of the shared library and the prefix-free function names.
pub const MODEL_IDENTIFIER: &str = "PoleVault";

/// The model name in modelDescription.xml.
pub const MODEL_NAME: &str = "PoleVault";

/// How a variable is read and written.
#[derive(Clone, Copy)]
pub enum Binding {
    /// A field of [`VaultParams`] (`field` is its Rust name), as an FMI value: a real, or an integer /
    /// enumeration item as a real; `set` rejects values that have no meaning (a fraction for a count, a
    /// value that is no item).
    Param {
        /// The Rust field.
        field: &'static str,
        /// Reads the field.
        get: fn(&VaultParams) -> f64,
        /// Writes the field.
        set: fn(&mut VaultParams, f64) -> Result<(), String>,
    },
    /// A calculated parameter.
    Calculated(fn(&Calculated) -> f64),
    /// A calculated parameter that is a constant of the model (a rule of the sport, not of the pole).
    Constant(f64),
    /// `vaulter.applyScenario`: the FMU's own parameter (not the vault's).
    ApplyScenario,
    /// An input.
    Input(InputSlot),
    /// A Real output.
    OutReal {
        /// Reads the output.
        get: fn(&Outputs) -> f64,
        /// Its time derivative where the vault knows it exactly (fmi2GetRealOutputDerivatives), else `None`.
        rate: Option<fn(&Outputs) -> f64>,
    },
    /// An Integer output.
    OutInt(fn(&Outputs) -> i32),
    /// A Boolean output.
    OutBool(fn(&Outputs) -> bool),
}

/// One scalar variable of PoleVault.fmu: the generic descriptor with PoleVault's [`Binding`].
pub type Variable = fmi2::Variable<Binding>;

/// The start value: parameters from [`VaultParams::default`], inputs from [`initial_inputs`]; `None` for
/// calculated variables.
pub fn start(v: &Variable) -> Option<Start> {
    let p = VaultParams::default();
    let i = initial_inputs();
    match v.binding {
        Binding::Param { get, .. } if v.ty == VarType::Real => Some(Start::Real(get(&p))),
        Binding::Param { get, .. } => Some(Start::Integer(get(&p) as i32)),
        Binding::ApplyScenario => Some(Start::Boolean(false)),
        Binding::Input(InputSlot::XRel) => Some(Start::Real(i.value[0])),
        Binding::Input(InputSlot::YRel) => Some(Start::Real(i.value[1])),
        Binding::Input(InputSlot::Release) => Some(Start::Boolean(i.release)),
        Binding::Calculated(_)
        | Binding::Constant(_)
        | Binding::OutReal { .. }
        | Binding::OutInt(_)
        | Binding::OutBool(_) => None,
    }
}

/// The Rust field of [`VaultParams`] a parameter sets.
pub fn param_field(v: &Variable) -> Option<&'static str> {
    match v.binding {
        Binding::Param { field, .. } => Some(field),
        _ => None,
    }
}

/// The variable with value reference `vr`.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    fmi2::by_vr(VARIABLES, vr)
}

/// The variable with this name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    fmi2::by_name(VARIABLES, name)
}

/// The first derivative of a Real output that the vault knows exactly (its binding's `rate`): the velocities
/// and accelerations of the mass and of the tip frame.
pub fn output_derivative(vr: u32, out: &Outputs) -> Option<f64> {
    match by_vr(vr)?.binding {
        Binding::OutReal {
            rate: Some(rate), ..
        } => Some(rate(out)),
        _ => None,
    }
}

/// Every Real output (its variable and reader), in table order: what an output-derivative record holds.
pub fn real_outputs() -> impl Iterator<Item = (&'static Variable, fn(&Outputs) -> f64)> {
    VARIABLES.iter().filter_map(|v| match v.binding {
        Binding::OutReal { get, .. } => Some((v, get)),
        _ => None,
    })
}

/// The values of every Real output ([`real_outputs`] order).
pub fn real_output_values(out: &Outputs) -> Vec<f64> {
    real_outputs().map(|(_, get)| get(out)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use polevault::vault::N_SHAPE_STATIONS;
    use std::collections::HashSet;

    #[test]
    fn sorted_unique_value_references_and_names() {
        for w in VARIABLES.windows(2) {
            assert!(w[0].vr < w[1].vr, "{} / {}", w[0].name, w[1].name);
        }
        let names: HashSet<_> = VARIABLES.iter().map(|v| v.name).collect();
        assert_eq!(names.len(), VARIABLES.len());
        for v in VARIABLES {
            assert_eq!(by_vr(v.vr).unwrap().name, v.name);
            assert_eq!(by_name(v.name).unwrap().vr, v.vr);
            assert!(!v.description.is_empty(), "{}", v.name);
        }
    }

    #[test]
    fn legal_combinations_and_bindings() {
        for v in VARIABLES {
            match v.causality {
                Causality::Parameter => {
                    assert!(matches!(
                        v.variability,
                        Variability::Fixed | Variability::Tunable
                    ));
                    assert_eq!(v.initial, Some(Initial::Exact), "{}", v.name);
                    assert!(start(v).is_some());
                    assert!(
                        param_field(v).is_some() || matches!(v.binding, Binding::ApplyScenario)
                    );
                }
                Causality::CalculatedParameter => {
                    assert!(matches!(
                        v.variability,
                        Variability::Fixed | Variability::Tunable
                    ));
                    assert_eq!(v.initial, Some(Initial::Calculated));
                    assert!(start(v).is_none());
                    assert!(matches!(
                        v.binding,
                        Binding::Calculated(_) | Binding::Constant(_)
                    ));
                }
                Causality::Input => {
                    assert!(v.initial.is_none());
                    assert!(start(v).is_some());
                    assert!(matches!(v.binding, Binding::Input(_)));
                }
                Causality::Output => {
                    assert_eq!(v.initial, Some(Initial::Calculated));
                    assert!(start(v).is_none());
                }
            }
            if v.ty != VarType::Real {
                assert_ne!(v.variability, Variability::Continuous, "{}", v.name);
                assert!(v.unit.is_none());
            } else {
                assert!(v.unit.is_some(), "{} has no unit", v.name);
            }
            let type_ok = matches!(
                (v.ty, v.binding),
                (_, Binding::Param { .. })
                    | (VarType::Real, Binding::Calculated(_) | Binding::Constant(_))
                    | (VarType::Boolean, Binding::ApplyScenario)
                    | (VarType::Real, Binding::OutReal { .. })
                    | (
                        VarType::Real,
                        Binding::Input(InputSlot::XRel | InputSlot::YRel)
                    )
                    | (VarType::Boolean, Binding::Input(InputSlot::Release))
                    | (VarType::Boolean, Binding::OutBool(_))
                    | (VarType::Integer, Binding::OutInt(_))
            );
            assert!(type_ok, "{}: type and binding disagree", v.name);
        }
    }

    #[test]
    fn shape_stations() {
        assert_eq!(N_SHAPE_STATIONS, 11);
        assert_eq!(by_vr(410).unwrap().name, "pole.shape.x[11]");
        assert_eq!(by_vr(420).unwrap().name, "pole.shape.y[1]");
    }
}
