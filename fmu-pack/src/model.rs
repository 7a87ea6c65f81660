//! The one module of fmu-pack that reads the models' API: PoleVault's constants, and any model's typed
//! variable table (through `fmi2::CoSimModel`) turned into the plain rows that the documentation page prints.

use fmi2::{CoSimModel, Start, VarType, Variable};

/// `<CoSimulation modelIdentifier>` and the file name of the library in the FMU.
pub const MODEL_IDENTIFIER: &str = polevault_fmu::MODEL_IDENTIFIER;
/// The GUID the library was compiled with.
pub const GUID: &str = polevault_fmu::GUID;

/// The model description that the variable table generates.
pub fn model_description_xml() -> String {
    polevault_fmu::model_description_xml()
}

/// One variable as the documentation shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct DocVariable {
    pub name: &'static str,
    pub value_reference: u32,
    pub causality: &'static str,
    pub variability: &'static str,
    /// `Real`, `Integer`, `Boolean` or `Enumeration (Type)`.
    pub type_name: String,
    /// `m`, `rad (display deg)` or empty.
    pub unit: String,
    /// The start value as the model description writes it, empty if none.
    pub start: String,
    /// `[min, max]` or empty.
    pub range: String,
    pub description: &'static str,
}

/// An Enumeration type: name, description, items (name, value, description).
#[derive(Clone, Debug, PartialEq)]
pub struct DocEnumeration {
    pub name: &'static str,
    pub description: &'static str,
    pub items: Vec<(&'static str, i32, &'static str)>,
}

/// What the documentation page shows of the model, all of it from the typed table.
#[derive(Clone, Debug, PartialEq)]
pub struct DocModel {
    pub variables: Vec<DocVariable>,
    /// (unit, display units).
    pub units: Vec<(&'static str, Vec<&'static str>)>,
    pub enumerations: Vec<DocEnumeration>,
    /// (category, description).
    pub log_categories: Vec<(&'static str, &'static str)>,
    /// startTime, stopTime, stepSize.
    pub default_experiment: [(&'static str, f64); 3],
}

/// A real number as the model description writes it (shortest form that reads back to the same bits).
fn real(x: f64) -> String {
    format!("{x:?}")
}

fn doc_variable<M: CoSimModel>(v: &Variable<M::Binding>) -> DocVariable {
    let type_name = match v.ty {
        VarType::Real => "Real".to_string(),
        VarType::Integer => "Integer".to_string(),
        VarType::Boolean => "Boolean".to_string(),
        VarType::Enumeration(t) => format!("Enumeration ({t})"),
    };
    let unit = match (v.unit, v.display_unit) {
        (Some(u), Some(d)) => format!("{u} (display {d})"),
        (Some(u), None) => u.to_string(),
        (None, _) => String::new(),
    };
    let start = match M::start(v) {
        Some(Start::Real(x)) => real(x),
        Some(Start::Integer(i)) => i.to_string(),
        Some(Start::Boolean(b)) => b.to_string(),
        None => String::new(),
    };
    let bound = |b: Option<f64>| match (b, v.ty) {
        (None, _) => String::new(),
        (Some(x), VarType::Real) => real(x),
        (Some(x), _) => (x as i64).to_string(),
    };
    let range = if v.min.is_none() && v.max.is_none() {
        String::new()
    } else {
        format!("[{}, {}]", bound(v.min), bound(v.max))
    };
    DocVariable {
        name: v.name,
        value_reference: v.vr,
        causality: v.causality.name(),
        variability: v.variability.name(),
        type_name,
        unit,
        start,
        range,
        description: v.description,
    }
}

/// The documentation's view of the table of model `M`.
pub fn doc_model<M: CoSimModel>() -> DocModel {
    let d = M::description();
    let [t0, t1, h] = d.default_experiment;
    DocModel {
        variables: M::variables().iter().map(doc_variable::<M>).collect(),
        units: d
            .units
            .iter()
            .map(|u| (u.name, u.display.iter().map(|(d, _)| *d).collect()))
            .collect(),
        enumerations: d
            .enumerations
            .iter()
            .map(|(name, description, items)| DocEnumeration {
                name,
                description,
                items: items.to_vec(),
            })
            .collect(),
        log_categories: d.log_categories.to_vec(),
        default_experiment: [("startTime", t0), ("stopTime", t1), ("stepSize", h)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_doc_model_covers_the_table() {
        let m = doc_model::<polevault_fmu::PoleVault>();
        assert_eq!(m.variables.len(), polevault_fmu::VARIABLES.len());
        let h = m.variables.iter().find(|v| v.name == "vault.hMax").unwrap();
        assert_eq!(
            (h.causality, h.type_name.as_str(), h.unit.as_str()),
            ("output", "Real", "m")
        );
        let e = m.variables.iter().find(|v| v.name == "pole.E").unwrap();
        assert_eq!(e.causality, "parameter");
        assert!(!e.start.is_empty());
        let xml = model_description_xml();
        for v in &m.variables {
            assert!(xml.contains(&format!("name=\"{}\"", v.name)), "{}", v.name);
            if !v.start.is_empty() {
                assert!(
                    xml.contains(&format!("start=\"{}\"", v.start)),
                    "{}",
                    v.name
                );
            }
        }
        assert_eq!(m.default_experiment[1].0, "stopTime");
        assert!(xml.contains(&format!("stopTime=\"{}\"", real(m.default_experiment[1].1))));
        assert!(!m.log_categories.is_empty() && !m.enumerations.is_empty() && !m.units.is_empty());
    }
}
