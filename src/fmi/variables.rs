//! THE variable table of the FMU: every scalar variable with its value reference, type, causality,
//! variability, initial, unit, description and how it is read and written. `modelDescription.xml` is generated
//! from this table (see [`super::model_description`]) and the instance reads and writes through it, so the two
//! cannot drift apart.
//!
//! Value references are grouped: parameters 1–99, calculated parameters 100–199, inputs 200–299, outputs 300–399,
//! the pole shape 400–499. They are unique across all types and sorted in table order.

use crate::vault::{
    Interpolation, MotionSource, Outputs, ParamKind, ParamValue, PoleVelocity, Range, VaultError,
    VaultParams,
};


/// The model identifier: the name of the shared library and the prefix-free function names.
pub const MODEL_IDENTIFIER: &str = "PoleVault";

/// The model name in modelDescription.xml.
pub const MODEL_NAME: &str = "PoleVault";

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
    UnitDef {
        rad: 1,
        display: &[("deg", 57.29577951308232)],
        ..unit("rad", 0, 0, 0)
    },
    unit("1", 0, 0, 0),
];

/// An item of an Enumeration type: name, value, description.
pub type EnumItem = (&'static str, i32, &'static str);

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
    ),
];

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

/// The calculated parameters, derived from [`VaultParams`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calculated {
    /// EI in N·m².
    pub bending_stiffness: f64,
    /// Simulated flex test deflection in cm.
    pub flex_number: f64,
    /// Euler buckling load (pinned–pinned) in N.
    pub buckling_load: f64,
}

impl Calculated {
    /// The calculated parameters of `p` (the flex test is simulated).
    pub fn of(p: &VaultParams) -> Result<Self, VaultError> {
        Ok(Self {
            bending_stiffness: p.bending_stiffness(),
            flex_number: p.flex_number()?,
            buckling_load: p.buckling_load(),
        })
    }
}

/// Which input a variable is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputSlot {
    /// input.xRel
    XRel,
    /// input.yRel
    YRel,
    /// input.release
    Release,
}

/// The inputs of the FMU and the time derivatives of the real ones (fmi2SetRealInputDerivatives, order 1).
#[derive(Clone, Copy, Debug, PartialEq)]
///
/// The relative position is a line in time, u(t) = u + u′ (t − t_set): a value or derivative given at a
/// communication point holds from there, and a derivative given once keeps the position moving over the
/// following steps (until a value or derivative is set again).
pub struct Inputs {
    /// input.xRel at `t_set`.
    pub x_rel: f64,
    /// input.yRel at `t_set`.
    pub y_rel: f64,
    /// Its derivative der(input.xRel).
    pub dx_rel: f64,
    /// der(input.yRel).
    pub dy_rel: f64,
    /// input.release.
    pub release: bool,
    /// The time at which (x_rel, y_rel) hold.
    pub t_set: f64,
}

impl Default for Inputs {
    /// At rest at the take-off posture of the built-in reference vault, connector holding.
    fn default() -> Self {
        let [x_rel, y_rel] = crate::vault::ReferenceVault::builtin().takeoff_com();
        Self {
            x_rel,
            y_rel,
            dx_rel: 0.0,
            dy_rel: 0.0,
            release: false,
            t_set: 0.0,
        }
    }
}

impl Inputs {
    /// The relative position at time `t`.
    pub fn at(&self, t: f64) -> [f64; 2] {
        let d = t - self.t_set;
        [self.x_rel + self.dx_rel * d, self.y_rel + self.dy_rel * d]
    }

    /// Moves the line's origin to `t` (before a value or a derivative changes there).
    pub fn advance_to(&mut self, t: f64) {
        [self.x_rel, self.y_rel] = self.at(t);
        self.t_set = t;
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

/// The FMI variable that sets the [`VaultParams`] field `field`.
pub fn by_param_field(field: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.param_field() == Some(field))
}

/// Value references of the outputs whose first derivative fmi2GetRealOutputDerivatives provides, with the
/// derivative.
pub fn output_derivative(vr: u32, out: &Outputs) -> Option<f64> {
    match by_vr(vr)?.name {
        "mass.x" => Some(out.mass_vx),
        "mass.y" => Some(out.mass_vy),
        "mass.vx" => Some(out.mass_ax),
        "mass.vy" => Some(out.mass_ay),
        _ => None,
    }
}

/// The FMI type of a parameter kind.
const fn param_type(kind: ParamKind) -> VarType {
    match kind {
        ParamKind::Real => VarType::Real,
        ParamKind::Integer => VarType::Integer,
        ParamKind::Enumeration(name, _) => VarType::Enumeration(name),
    }
}

/// The FMI min / max of a parameter: the bounds of its range (none for enumerations).
const fn param_bound(kind: ParamKind, bound: Option<f64>) -> Option<f64> {
    match kind {
        ParamKind::Enumeration(..) => None,
        _ => bound,
    }
}

macro_rules! calculated {
    ($vr:expr, $name:expr, $field:ident, $unit:expr, $desc:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::Real,
            causality: Causality::CalculatedParameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Calculated),
            unit: Some($unit),
            display_unit: None,
            min: None,
            max: None,
            description: $desc,
            binding: Binding::Calculated(|c| c.$field),
        }
    };
}

macro_rules! out {
    ($vr:expr, $name:expr, Real, $variability:ident, $unit:expr, $display:expr, $field:ident, $desc:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::Real,
            causality: Causality::Output,
            variability: Variability::$variability,
            initial: Some(Initial::Calculated),
            unit: Some($unit),
            display_unit: $display,
            min: None,
            max: None,
            description: $desc,
            binding: Binding::OutReal(|o| o.$field),
        }
    };
    ($vr:expr, $name:expr, Integer, $field:ident, $desc:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::Integer,
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: Some(Initial::Calculated),
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: $desc,
            binding: Binding::OutInt(|o| o.$field),
        }
    };
    ($vr:expr, $name:expr, Boolean, $field:ident, $desc:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::Boolean,
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: Some(Initial::Calculated),
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: $desc,
            binding: Binding::OutBool(|o| o.$field),
        }
    };
}

macro_rules! shape {
    ($vr:expr, $axis:literal, $field:ident, $i:literal, $n:literal) => {
        Variable {
            name: concat!("pole.shape.", $axis, "[", $n, "]"),
            vr: $vr + $i,
            ty: VarType::Real,
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            unit: Some("m"),
            display_unit: None,
            min: None,
            max: None,
            description: concat!(
                "Global ",
                $axis,
                " of pole station ",
                $n,
                " of 11, equally spaced along the pole from the box (1) to the tip (11)"
            ),
            binding: Binding::OutReal(|o| o.$field[$i]),
        }
    };
}

const DEG: Option<&str> = Some("deg");


/// Generates [`VARIABLES`]: the parameters from the one list of [`crate::vault::VaultParams`] (called back by
/// `for_each_parameter!`), then the calculated parameters, inputs and outputs.
macro_rules! variable_table {
    ($(
        $(#[$meta:meta])*
        $field:ident : $ty:ty = $default:expr => {
            vr: $vr:literal, name: $name:literal, unit: $unit:expr, display: $display:expr,
            range: $range:expr, description: $desc:literal
        };
    )*) => {
/// The variables, sorted by value reference.
pub static VARIABLES: &[Variable] = &[
    // ---- parameters, from the one list ----
    $( Variable {
        name: $name,
        vr: $vr,
        ty: param_type(<$ty as ParamValue>::KIND),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        unit: $unit,
        display_unit: $display,
        min: param_bound(<$ty as ParamValue>::KIND, $range.lower()),
        max: param_bound(<$ty as ParamValue>::KIND, $range.upper()),
        description: $desc,
        binding: Binding::Param {
            field: stringify!($field),
            get: |p| ParamValue::to_f64(p.$field),
            set: |p, v| {
                p.$field = ParamValue::from_f64(v)?;
                Ok(())
            },
        },
    }, )*
    // ---- calculated parameters ----
    calculated!(100, "pole.EI", bending_stiffness, "N.m2", "Bending stiffness EI of the pole cross-section"),
    calculated!(101, "pole.flexNumber", flex_number, "cm", "Flex number: mid-span deflection of the simulated flex test (222.7 N at mid-span, pinned ends)"),
    calculated!(102, "pole.bucklingLoad", buckling_load, "N", "Euler buckling load pi^2 EI / L^2 of the pinned-pinned pole"),
    // ---- inputs ----
    Variable {
        name: "input.xRel",
        vr: 200,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        unit: Some("m"),
        display_unit: None,
        min: None,
        max: None,
        description: "Vaulter's mass position along the tip-frame axis x2 (used when vaulter.motionSource = external)",
        binding: Binding::Input(InputSlot::XRel),
    },
    Variable {
        name: "input.yRel",
        vr: 201,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        unit: Some("m"),
        display_unit: None,
        min: None,
        max: None,
        description: "Vaulter's mass position along the tip-frame axis y2 (used when vaulter.motionSource = external)",
        binding: Binding::Input(InputSlot::YRel),
    },
    Variable {
        name: "input.release",
        vr: 202,
        ty: VarType::Boolean,
        causality: Causality::Input,
        variability: Variability::Discrete,
        initial: None,
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        description: "true: the vaulter releases the pole at the start of the next step (used when vaulter.motionSource = external)",
        binding: Binding::Input(InputSlot::Release),
    },
    // ---- outputs ----
    out!(300, "mass.x", Real, Continuous, "m", None, mass_x, "Horizontal position of the vaulter's mass (global frame, origin at the planting box)"),
    out!(301, "mass.y", Real, Continuous, "m", None, mass_y, "Height of the vaulter's mass above the ground"),
    out!(302, "mass.vx", Real, Continuous, "m/s", None, mass_vx, "Horizontal velocity of the vaulter's mass"),
    out!(303, "mass.vy", Real, Continuous, "m/s", None, mass_vy, "Vertical velocity of the vaulter's mass"),
    out!(304, "mass.ax", Real, Continuous, "m/s2", None, mass_ax, "Horizontal acceleration of the vaulter's mass"),
    out!(305, "mass.ay", Real, Continuous, "m/s2", None, mass_ay, "Vertical acceleration of the vaulter's mass"),
    out!(306, "tip.x", Real, Continuous, "m", None, tip_x, "Horizontal position of the pole tip"),
    out!(307, "tip.y", Real, Continuous, "m", None, tip_y, "Height of the pole tip"),
    out!(308, "pole.chordAngle", Real, Continuous, "rad", DEG, chord_angle, "Chord angle phi of the pole above the horizontal (Eq. 3)"),
    out!(309, "pole.chordLength", Real, Continuous, "m", None, chord_length, "Distance from the pole's box end to its tip"),
    out!(310, "pole.chordShortening", Real, Continuous, "1", None, chord_shortening, "Relative chord shortening 1 - chord / L"),
    out!(311, "vaulter.hRel", Real, Continuous, "1", None, h_rel, "Relative height h_m,rel = h_m / L of the vaulter's mass (Eq. 3)"),
    out!(312, "vaulter.xRel", Real, Continuous, "m", None, x_rel, "Enforced position of the mass along the tip-frame axis x2"),
    out!(313, "vaulter.yRel", Real, Continuous, "m", None, y_rel, "Enforced position of the mass along the tip-frame axis y2"),
    out!(314, "connector.fx", Real, Continuous, "N", None, connector_fx, "Horizontal force the connector exerts on the vaulter's mass"),
    out!(315, "connector.fy", Real, Continuous, "N", None, connector_fy, "Vertical force the connector exerts on the vaulter's mass"),
    out!(316, "connector.moment", Real, Continuous, "N.m", None, connector_moment, "Moment the connector exerts on the pole tip"),
    out!(317, "box.fx", Real, Continuous, "N", None, box_fx, "Horizontal reaction force of the planting box on the pole"),
    out!(318, "box.fy", Real, Continuous, "N", None, box_fy, "Vertical reaction force of the planting box on the pole"),
    out!(319, "energy.kineticMass", Real, Continuous, "J", None, e_kin_mass, "Kinetic energy of the vaulter's mass"),
    out!(320, "energy.kineticPole", Real, Continuous, "J", None, e_kin_pole, "Kinetic energy of the pole"),
    out!(321, "energy.strain", Real, Continuous, "J", None, e_strain, "Strain energy stored in the pole"),
    out!(322, "energy.potential", Real, Continuous, "J", None, e_pot, "Potential energy of mass and pole in the gravity field"),
    out!(323, "energy.connectorWork", Real, Continuous, "J", None, w_connector, "Work done on the system by the connector (the vaulter's muscles) since the start"),
    out!(324, "energy.residual", Real, Continuous, "J", None, e_residual, "Energy balance residual: (kinetic + strain + potential) - initial - connector work"),
    out!(325, "vault.phase", Integer, phase, "Phase of the vault: 1 = control by the pole angle, 2 = control by the relative height, 3 = flight"),
    out!(326, "vault.released", Boolean, released, "true once the vaulter has released the pole"),
    out!(327, "vault.releaseTime", Real, Discrete, "s", None, release_time, "Time of the pole release (-1 before it)"),
    out!(328, "vault.hMax", Real, Continuous, "m", None, h_max, "Running maximum of the mass height since take-off"),
    out!(329, "vault.xAtHMax", Real, Continuous, "m", None, x_at_h_max, "Horizontal position of the mass where its running maximum height was reached"),
    out!(330, "vault.valid", Boolean, valid, "Valid trial: the maximum height is reached 0 to 0.8 m behind the box"),
    out!(331, "pole.maxChordShortening", Real, Continuous, "1", None, max_chord_shortening, "Largest relative chord shortening seen so far"),
    out!(332, "pole.timeMaxChordShortening", Real, Continuous, "s", None, time_max_chord_shortening, "Time of the largest chord shortening"),
    out!(333, "pole.maxBendingStrain", Real, Continuous, "1", None, max_bending_strain, "Largest bending strain |kappa| R seen so far"),
    out!(334, "vault.releaseX", Real, Discrete, "m", None, release_x, "x-position of the mass at the release (0 before it)"),
    out!(335, "vault.releaseY", Real, Discrete, "m", None, release_y, "Height of the mass at the release (0 before it)"),
    out!(336, "vault.releaseVx", Real, Discrete, "m/s", None, release_vx, "Horizontal velocity of the mass at the release (0 before it)"),
    out!(337, "vault.releaseVy", Real, Discrete, "m/s", None, release_vy, "Vertical velocity of the mass at the release (0 before it)"),
    // ---- outputs: pole shape ----
    shape!(400, "x", shape_x, 0, "1"),
    shape!(400, "x", shape_x, 1, "2"),
    shape!(400, "x", shape_x, 2, "3"),
    shape!(400, "x", shape_x, 3, "4"),
    shape!(400, "x", shape_x, 4, "5"),
    shape!(400, "x", shape_x, 5, "6"),
    shape!(400, "x", shape_x, 6, "7"),
    shape!(400, "x", shape_x, 7, "8"),
    shape!(400, "x", shape_x, 8, "9"),
    shape!(400, "x", shape_x, 9, "10"),
    shape!(400, "x", shape_x, 10, "11"),
    shape!(420, "y", shape_y, 0, "1"),
    shape!(420, "y", shape_y, 1, "2"),
    shape!(420, "y", shape_y, 2, "3"),
    shape!(420, "y", shape_y, 3, "4"),
    shape!(420, "y", shape_y, 4, "5"),
    shape!(420, "y", shape_y, 5, "6"),
    shape!(420, "y", shape_y, 6, "7"),
    shape!(420, "y", shape_y, 7, "8"),
    shape!(420, "y", shape_y, 8, "9"),
    shape!(420, "y", shape_y, 9, "10"),
    shape!(420, "y", shape_y, 10, "11"),
];
    };
}

crate::vault::for_each_parameter!(variable_table);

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
    fn every_parameter_is_a_variable_with_its_declaration() {
        use crate::vault::{field_name_of, PARAMETERS};
        let mapped: Vec<_> = VARIABLES.iter().filter_map(|v| v.param_field()).collect();
        assert_eq!(mapped.len(), PARAMETERS.len());
        for info in PARAMETERS {
            let v = by_name(info.name).unwrap();
            assert_eq!(v.vr, info.vr, "{}", info.name);
            assert_eq!(v.param_field(), Some(info.field));
            assert_eq!(info.field, field_name_of(v.name));
            assert_eq!((v.unit, v.display_unit, v.description), (info.unit, info.display_unit, info.description));
            if !matches!(info.kind, ParamKind::Enumeration(..)) {
                assert_eq!((v.min, v.max), (info.range.lower(), info.range.upper()), "{}", info.name);
            }
        }
        // A setter writes exactly its own field, and getter and setter agree.
        for v in VARIABLES {
            let mut p = VaultParams::default();
            let Binding::Param { get, set, .. } = v.binding else {
                continue;
            };
            // A Real, an Integer, or the enumeration item that is not the default.
            let x = match v.ty {
                VarType::Real => 0.123,
                VarType::Integer => 17.0,
                _ => 3.0 - get(&p),
            };
            set(&mut p, x).unwrap();
            assert_eq!(get(&p), x);
            let changed = VARIABLES
                .iter()
                .filter(|w| match w.binding {
                    Binding::Param { get, .. } => {
                        get(&p).to_bits() != get(&VaultParams::default()).to_bits()
                    }
                    _ => false,
                })
                .count();
            assert_eq!(changed, 1, "{}", v.name);
        }
    }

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
                "Interpolation" => Interpolation::KIND,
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

    #[test]
    fn shape_stations() {
        assert_eq!(N_SHAPE_STATIONS, 11);
        assert_eq!(by_vr(410).unwrap().name, "pole.shape.x[11]");
        assert_eq!(by_vr(420).unwrap().name, "pole.shape.y[1]");
    }

    #[test]
    fn calculated_parameters_match_the_paper() {
        let c = Calculated::of(&VaultParams::default()).unwrap();
        assert!((c.bending_stiffness - 2278.0).abs() < 1.0, "{c:?}");
        // Nonlinear flex test: 15 ± 0.5 cm (linear theory 15.09 cm).
        assert!((c.flex_number - 15.0).abs() < 0.5, "{c:?}");
        assert!((c.buckling_load - 1275.0).abs() < 1.0, "{c:?}");
    }
}
