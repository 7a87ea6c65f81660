//! PoleVault.fmu's `modelDescription.xml`: its header ([`DESCRIPTION`]), its model structure (the
//! dependencies of the calculated parameters and initial outputs) and its GUID; the text is written by the
//! generic writer of `fmi2` from the variable table. The committed `modelDescription/modelDescription.xml`
//! must equal [`model_description_xml`] byte for byte (tested), so the table is the one source of truth.

use fmi2::{Description, ModelStructure};
use polevault::vault::enumerations::ENUMERATIONS;

use crate::variables::{
    Causality, Initial, LOG_CATEGORIES, MODEL_IDENTIFIER, MODEL_NAME, UNITS, VARIABLES,
};

/// DefaultExperiment: start, stop (covers the flight to h_max) and output step.
pub const DEFAULT_START_TIME: f64 = 0.0;
/// Stop time of the DefaultExperiment (covers the flight to h_max).
pub const DEFAULT_STOP_TIME: f64 = 2.5;
/// Output step of the DefaultExperiment.
pub const DEFAULT_STEP_SIZE: f64 = 0.01;

/// The parameters the pole's stiffness is computed from, structurally (in some mode): the section along the
/// pole (radius, wall and their taper, the stiffness bump), the modulus (pole.E, or the modulus calibrated to
/// pole.flexTarget by the simulated flex test, which depends on the mesh, ν, the pre-bend and the flex test's
/// load and supports), and the discretisation (the continuum's ring has the tube's A and I only to rounding, and
/// its flex test runs on its own mesh).
const FLEX_DEPENDENCIES: &[&str] = &[
    "pole.length",
    "pole.radius",
    "pole.thickness",
    "pole.poisson",
    "pole.E",
    "pole.nElements",
    "pole.stiffnessFrom",
    "pole.flexTarget",
    "flexTest.mass",
    "flexTest.overhang",
    "pole.radiusTipRatio",
    "pole.thicknessTipRatio",
    "pole.stiffnessBump",
    "pole.stiffnessBumpWidth",
    "pole.stiffnessBumpCenter",
    "pole.preBend",
    "pole.model",
    "pole.nCirc",
    "pole.nWall",
    "pole.nAxial",
];

/// The parameters each calculated parameter is computed from, structurally: a parameter that can change the
/// value in some mode is listed (checked in `tests/coupling_structure.rs` by perturbing every parameter at two
/// probe points, the default pole and a calibrated, tapered, pre-bent one). All four depend on the pole's
/// stiffness (EI at mid-length, the flex test, the buckling load π²EI/L², the modulus used).
pub const CALCULATED_DEPENDENCIES: &[(&str, &[&str])] = &[
    ("pole.EI", FLEX_DEPENDENCIES),
    ("pole.flexNumber", FLEX_DEPENDENCIES),
    ("pole.bucklingLoad", FLEX_DEPENDENCIES),
    ("pole.modulusUsed", FLEX_DEPENDENCIES),
    ("vault.validXMin", &[]),
    ("vault.validXMax", &[]),
];

/// The inputs the initial outputs depend on: in external mode the vault starts from the relative position on
/// input.xRel, input.yRel (input.release is read only by fmi2DoStep).
pub const INITIAL_INPUTS: &[&str] = &["input.xRel", "input.yRel"];

/// The model structure of the variable table. The initial outputs come from the vault built by
/// fmi2ExitInitializationMode, whose initial state (pole, mass, the pre-simulated pole velocity, the
/// connector) is computed from every parameter, and from the starting posture on [`INITIAL_INPUTS`].
pub fn model_structure() -> ModelStructure {
    let index = |name: &str| fmi2::index_of(VARIABLES, name);
    let parameters: Vec<usize> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Parameter)
        .map(|(i, _)| i + 1)
        .collect();
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (i, v) in VARIABLES.iter().enumerate() {
        if v.causality == Causality::Output {
            outputs.push((i + 1, vec![]));
            if v.initial == Some(Initial::Calculated) {
                let mut d = parameters.clone();
                d.extend(INITIAL_INPUTS.iter().map(|n| index(n)));
                d.sort_unstable();
                initial_unknowns.push((i + 1, d));
            }
        } else if v.causality == Causality::CalculatedParameter {
            let (_, names) = CALCULATED_DEPENDENCIES
                .iter()
                .find(|(n, _)| *n == v.name)
                .unwrap_or_else(|| panic!("{} has no entry in CALCULATED_DEPENDENCIES", v.name));
            let mut d: Vec<usize> = names.iter().map(|n| index(n)).collect();
            d.sort_unstable();
            initial_unknowns.push((i + 1, d));
        }
    }
    ModelStructure {
        outputs,
        initial_unknowns,
    }
}

/// The GUID of this FMU, derived from the model description: the FNV-1a 128 hash of the text of
/// `modelDescription/modelDescription.xml` with the value of its `guid` attribute left out, formatted as a UUID
/// (version 8, "custom"), computed at compile time. That file is the generated description (a test checks it
/// byte for byte against [`model_description_xml`], and regenerating it writes the GUID of the new text), so
/// any change of the variable table, the units, the types, a start value or the capabilities changes the GUID;
/// fmi2Instantiate refuses any other.
pub const GUID: &str = fmi2::guid_const!("../../modelDescription/modelDescription.xml");

/// [`GUID`], for callers that want a function.
pub fn guid() -> &'static str {
    GUID
}

/// PoleVault.fmu's header of modelDescription.xml.
pub static DESCRIPTION: Description = Description {
    model_name: MODEL_NAME,
    model_identifier: MODEL_IDENTIFIER,
    description: "Finite-element simulation of pole vaulting after Drücker, Schneider, Ghothra and Bargmann, \
                  Sports Engineering 21:85-93 (2018): a corotational beam pole planted in the box and a point-mass \
                  vaulter whose relative motion at the pole tip follows the reference vault or external inputs",
    version: env!("CARGO_PKG_VERSION"),
    license: env!("CARGO_PKG_LICENSE"),
    generation_tool: concat!(
        "polevault-fmu ",
        env!("CARGO_PKG_VERSION"),
        " (Rust; generated from the variable table by fmi2)"
    ),
    units: UNITS,
    enumerations: ENUMERATIONS,
    log_categories: &LOG_CATEGORY_NAMES,
    default_experiment: [DEFAULT_START_TIME, DEFAULT_STOP_TIME, DEFAULT_STEP_SIZE],
    max_input_derivative_order: 2,
    max_output_derivative_order: 1,
};

/// The log categories as (name, description), in [`LogCategory`] order.
static LOG_CATEGORY_NAMES: [(&str, &str); LOG_CATEGORIES.len()] = {
    let mut out = [("", ""); LOG_CATEGORIES.len()];
    let mut i = 0;
    while i < LOG_CATEGORIES.len() {
        out[i] = (LOG_CATEGORIES[i].0.name(), LOG_CATEGORIES[i].1);
        i += 1;
    }
    out
};
