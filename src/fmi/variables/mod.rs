//! THE variable table of the FMU: every scalar variable with its value reference, type, causality,
//! variability, initial, unit, description and how it is read and written. `modelDescription.xml` is generated
//! from this table (see [`super::model_description`]) and the instance reads and writes through it, so the two
//! cannot drift apart.
//!
//! Value references are grouped: parameters 1–99, calculated parameters 100–199, inputs 200–299, outputs 300–399,
//! the pole shape 400–499. They are unique across all types and sorted in table order.
//!
//! - `declarations`: the log categories, the units and the enumeration types the table refers to.
//! - `io`: the calculated parameters and the inputs (with their derivatives) the table binds.
//! - `table`: [`VARIABLES`] itself — the parameters generated from the one parameter list of
//!   [`crate::vault::VaultParams`], then the calculated parameters, inputs and outputs.

mod declarations;
mod io;
mod table;

pub use declarations::{
    EnumItem, LogCategory, UnitDef, ENUMERATIONS, INTERPOLATION_ENUMERATION, LOG_CATEGORIES,
    REFERENCE_SET_ENUMERATION, UNITS,
};
pub use io::{Calculated, InputSlot, Inputs};
pub use table::VARIABLES;

use crate::vault::{Outputs, VaultParams};

/// The model identifier: the name of the shared library and the prefix-free function names.
pub const MODEL_IDENTIFIER: &str = "PoleVault";

/// The model name in modelDescription.xml.
pub const MODEL_NAME: &str = "PoleVault";

/// The type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    /// Real
    Real,
    /// Integer
    Integer,
    /// Boolean
    Boolean,
    /// Accessed with fmi2Get/SetInteger; the name is the declaredType of [`ENUMERATIONS`].
    Enumeration(&'static str),
}

impl VarType {
    /// The fmi2Get/Set function family of this type.
    pub fn access_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer | VarType::Enumeration(_) => "Integer",
            VarType::Boolean => "Boolean",
        }
    }
}

/// The causality of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// parameter
    Parameter,
    /// calculatedParameter
    CalculatedParameter,
    /// input
    Input,
    /// output
    Output,
}

impl Causality {
    /// The attribute value.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// The variability of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// fixed
    Fixed,
    /// tunable
    Tunable,
    /// discrete
    Discrete,
    /// continuous
    Continuous,
}

impl Variability {
    /// The attribute value.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// The initial attribute of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// exact
    Exact,
    /// calculated
    Calculated,
}

impl Initial {
    /// The attribute value.
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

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
    /// An input.
    Input(InputSlot),
    /// A Real output.
    OutReal(fn(&Outputs) -> f64),
    /// An Integer output.
    OutInt(fn(&Outputs) -> i32),
    /// A Boolean output.
    OutBool(fn(&Outputs) -> bool),
}

/// A start value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    /// Of a Real.
    Real(f64),
    /// Of an Integer or Enumeration.
    Integer(i32),
    /// Of a Boolean.
    Boolean(bool),
}

/// One scalar variable.
pub struct Variable {
    /// Name (dotted, each part lowerCamelCase).
    pub name: &'static str,
    /// Value reference.
    pub vr: u32,
    /// Type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `None`: the attribute is omitted (inputs, whose only legal initial is the default).
    pub initial: Option<Initial>,
    /// Unit, if any.
    pub unit: Option<&'static str>,
    /// Display unit, if any.
    pub display_unit: Option<&'static str>,
    /// Lower bound, if any.
    pub min: Option<f64>,
    /// Upper bound, if any.
    pub max: Option<f64>,
    /// One-line description.
    pub description: &'static str,
    /// How it is read and written.
    pub binding: Binding,
}

impl Variable {
    /// The start value: parameters from [`VaultParams::default`], inputs from [`Inputs::default`]; `None` for
    /// calculated variables.
    pub fn start(&self) -> Option<Start> {
        let p = VaultParams::default();
        let i = Inputs::default();
        match self.binding {
            Binding::Param { get, .. } if self.ty == VarType::Real => Some(Start::Real(get(&p))),
            Binding::Param { get, .. } => Some(Start::Integer(get(&p) as i32)),
            Binding::Input(InputSlot::XRel) => Some(Start::Real(i.x_rel)),
            Binding::Input(InputSlot::YRel) => Some(Start::Real(i.y_rel)),
            Binding::Input(InputSlot::Release) => Some(Start::Boolean(i.release)),
            Binding::Calculated(_)
            | Binding::OutReal(_)
            | Binding::OutInt(_)
            | Binding::OutBool(_) => None,
        }
    }

    /// The Rust field of [`VaultParams`] this parameter sets.
    pub fn param_field(&self) -> Option<&'static str> {
        match self.binding {
            Binding::Param { field, .. } => Some(field),
            _ => None,
        }
    }
}

/// The variable with value reference `vr`.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    VARIABLES
        .binary_search_by_key(&vr, |v| v.vr)
        .ok()
        .map(|i| &VARIABLES[i])
}

/// The variable with this name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// The first derivative of a Real output that the vault knows exactly: the mass's velocity and acceleration.
pub fn output_derivative(vr: u32, out: &Outputs) -> Option<f64> {
    match by_vr(vr)?.name {
        "mass.x" => Some(out.mass_vx),
        "mass.y" => Some(out.mass_vy),
        "mass.vx" => Some(out.mass_ax),
        "mass.vy" => Some(out.mass_ay),
        _ => None,
    }
}

/// Every Real output (its variable and reader), in table order: what an output-derivative record holds.
pub fn real_outputs() -> impl Iterator<Item = (&'static Variable, fn(&Outputs) -> f64)> {
    VARIABLES.iter().filter_map(|v| match v.binding {
        Binding::OutReal(get) => Some((v, get)),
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
    use crate::vault::N_SHAPE_STATIONS;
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
                    assert!(v.start().is_some());
                    assert!(v.param_field().is_some());
                }
                Causality::CalculatedParameter => {
                    assert!(matches!(
                        v.variability,
                        Variability::Fixed | Variability::Tunable
                    ));
                    assert_eq!(v.initial, Some(Initial::Calculated));
                    assert!(v.start().is_none());
                    assert!(matches!(v.binding, Binding::Calculated(_)));
                }
                Causality::Input => {
                    assert!(v.initial.is_none());
                    assert!(v.start().is_some());
                    assert!(matches!(v.binding, Binding::Input(_)));
                }
                Causality::Output => {
                    assert_eq!(v.initial, Some(Initial::Calculated));
                    assert!(v.start().is_none());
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
                    | (VarType::Real, Binding::Calculated(_))
                    | (VarType::Real, Binding::OutReal(_))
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
