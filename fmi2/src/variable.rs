//! The variable-table types a model declares its variables with: [`Variable`] (name, value reference, type,
//! causality, variability, initial, unit, bounds, description and the model's own binding), the units and
//! enumeration types of the description, and the model structure. The table is the one source of the
//! model description and of the slave's checks.

/// The type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    /// Real
    Real,
    /// Integer
    Integer,
    /// Boolean
    Boolean,
    /// Accessed with fmi2Get/SetInteger; the name is the declaredType (a `SimpleType` of the description).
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

    /// The name a message gives the type: the declared type of an enumeration, else the family.
    pub fn type_name(self) -> &'static str {
        match self {
            VarType::Enumeration(e) => e,
            t => t.access_name(),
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

/// A unit of UnitDefinitions: name, SI base-unit exponents (kg, m, s, rad), factor, display units.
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

impl UnitDef {
    /// A unit with these exponents of kg, m and s, factor 1 and no display units.
    pub const fn si(name: &'static str, kg: i32, m: i32, s: i32) -> UnitDef {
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
}

/// An item of an Enumeration type: name, value, description.
pub type EnumItem = (&'static str, i32, &'static str);

/// An Enumeration type of TypeDefinitions: name, description, items.
pub type EnumType = (&'static str, &'static str, &'static [EnumItem]);

/// One scalar variable; `B` is how the model reads and writes it (the slave never looks at it).
#[derive(Clone, Copy, Debug)]
pub struct Variable<B: 'static> {
    /// Name (structured naming convention).
    pub name: &'static str,
    /// Value reference (the table is sorted by it).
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
    /// Lower bound, if any (checked by the slave for Reals and Integers).
    pub min: Option<f64>,
    /// Upper bound, if any.
    pub max: Option<f64>,
    /// One-line description.
    pub description: &'static str,
    /// The model's binding.
    pub binding: B,
}

impl<B> Variable<B> {
    /// `name (vr N)`: how messages name the variable.
    pub fn label(&self) -> String {
        format!("{} (vr {})", self.name, self.vr)
    }
}

/// The `<ModelStructure>`: ModelVariables indices (1-based) of the unknowns and of the knowns each depends on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelStructure {
    /// Every output with the inputs it depends on directly.
    pub outputs: Vec<(usize, Vec<usize>)>,
    /// The initial unknowns (outputs and calculated parameters) with the knowns they are computed from.
    pub initial_unknowns: Vec<(usize, Vec<usize>)>,
}

/// The variable with value reference `vr` in a table sorted by value reference.
pub fn by_vr<B>(table: &'static [Variable<B>], vr: u32) -> Option<&'static Variable<B>> {
    table
        .binary_search_by_key(&vr, |v| v.vr)
        .ok()
        .map(|i| &table[i])
}

/// The variable named `name`.
pub fn by_name<B>(table: &'static [Variable<B>], name: &str) -> Option<&'static Variable<B>> {
    table.iter().find(|v| v.name == name)
}

/// The default model structure of a table: every output without direct input dependencies (inputs act
/// through fmi2DoStep), every output and calculated parameter an initial unknown of every parameter and input.
pub fn default_structure<B>(vars: &[Variable<B>]) -> ModelStructure {
    let knowns: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, w)| matches!(w.causality, Causality::Input | Causality::Parameter))
        .map(|(k, _)| k + 1)
        .collect();
    let mut s = ModelStructure {
        outputs: Vec::new(),
        initial_unknowns: Vec::new(),
    };
    for (i, v) in vars.iter().enumerate() {
        if v.causality == Causality::Output {
            s.outputs.push((i + 1, Vec::new()));
        }
        let calculated = v.causality == Causality::CalculatedParameter
            || (v.causality == Causality::Output && v.initial == Some(Initial::Calculated));
        if calculated {
            s.initial_unknowns.push((i + 1, knowns.clone()));
        }
    }
    s
}

/// The 1-based ModelVariables index of the variable named `name` (a table without it is a programming error).
pub fn index_of<B>(vars: &[Variable<B>], name: &str) -> usize {
    vars.iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        + 1
}
