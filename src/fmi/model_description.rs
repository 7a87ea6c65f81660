//! `modelDescription.xml`, generated from the variable table with quick-xml. The committed
//! `modelDescription/modelDescription.xml` must equal [`model_description_xml`] byte for byte (tested), so the
//! table is the one source of truth.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use super::variables::{
    Causality, Initial, Start, VarType, Variable, ENUMERATIONS, LOG_CATEGORIES, MODEL_IDENTIFIER,
    MODEL_NAME, UNITS, VARIABLES,
};

/// DefaultExperiment: start, stop (covers the flight to h_max) and output step.
pub const DEFAULT_START_TIME: f64 = 0.0;
/// Stop time of the DefaultExperiment (covers the flight to h_max).
pub const DEFAULT_STOP_TIME: f64 = 2.5;
/// Output step of the DefaultExperiment.
pub const DEFAULT_STEP_SIZE: f64 = 0.01;

/// A real number as xs:double, shortest form that reads back to the same bits.
fn real(x: f64) -> String {
    format!("{x:?}")
}

struct Xml(Writer<Vec<u8>>);

impl Xml {
    fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        let mut e = BytesStart::new(name);
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        self.0.write_event(Event::Start(e)).expect("write to Vec");
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        let mut e = BytesStart::new(name);
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        self.0.write_event(Event::Empty(e)).expect("write to Vec");
    }
    fn close(&mut self, name: &str) {
        self.0
            .write_event(Event::End(BytesEnd::new(name)))
            .expect("write to Vec");
    }
}

fn a(k: &'static str, v: impl Into<String>) -> (&'static str, String) {
    (k, v.into())
}

fn scalar_variable(x: &mut Xml, v: &Variable) {
    let mut attrs = vec![
        a("name", v.name),
        a("valueReference", v.vr.to_string()),
        a("description", v.description),
        a("causality", v.causality.name()),
        a("variability", v.variability.name()),
    ];
    if let Some(i) = v.initial {
        attrs.push(a("initial", i.name()));
    }
    x.open("ScalarVariable", &attrs);
    let mut t = Vec::new();
    let int_bound = |b: f64| (b as i32).to_string();
    let (elem, bound): (&str, &dyn Fn(f64) -> String) = match v.ty {
        VarType::Real => ("Real", &real),
        VarType::Integer => ("Integer", &int_bound),
        VarType::Boolean => ("Boolean", &int_bound),
        VarType::Enumeration(declared) => {
            t.push(a("declaredType", declared));
            ("Enumeration", &int_bound)
        }
    };
    if let Some(u) = v.unit {
        t.push(a("unit", u));
    }
    if let Some(d) = v.display_unit {
        t.push(a("displayUnit", d));
    }
    if let Some(m) = v.min {
        t.push(a("min", bound(m)));
    }
    if let Some(m) = v.max {
        t.push(a("max", bound(m)));
    }
    match v.start() {
        Some(Start::Real(s)) => t.push(a("start", real(s))),
        Some(Start::Integer(s)) => t.push(a("start", s.to_string())),
        Some(Start::Boolean(s)) => t.push(a("start", if s { "true" } else { "false" })),
        None => {}
    }
    x.empty(elem, &t);
    x.close("ScalarVariable");
}

/// The `<ModelStructure>`: ModelVariables indices (1-based) of the unknowns and of the knowns each depends on.
pub struct ModelStructure {
    /// Every output, with the inputs it depends on directly: none. The inputs act only through fmi2DoStep
    /// (they shape the relative motion enforced over the next step); an output read after fmi2SetReal and
    /// before fmi2DoStep is what it was (tested), so a master sees no algebraic loop through this FMU.
    pub outputs: Vec<(usize, Vec<usize>)>,
    /// The initial unknowns (the outputs, initial = "calculated", and the calculated parameters) with the
    /// knowns (parameters and inputs) they are computed from during initialization.
    pub initial_unknowns: Vec<(usize, Vec<usize>)>,
}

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
];

/// The inputs the initial outputs depend on: in external mode the vault starts from the relative position on
/// input.xRel, input.yRel (input.release is read only by fmi2DoStep).
pub const INITIAL_INPUTS: &[&str] = &["input.xRel", "input.yRel"];

fn deps_text(deps: &[usize]) -> String {
    deps.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The model structure of the variable table. The initial outputs come from the vault built by
/// fmi2ExitInitializationMode, whose initial state (pole, mass, the pre-simulated pole velocity, the
/// connector) is computed from every parameter, and from the starting posture on [`INITIAL_INPUTS`].
pub fn model_structure() -> ModelStructure {
    let index = |name: &str| -> usize {
        VARIABLES
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            + 1
    };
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
pub const GUID: &str = match std::str::from_utf8(&GUID_TEXT) {
    Ok(s) => s,
    Err(_) => panic!("the GUID is ASCII"),
};

/// [`GUID`], for callers that want a function.
pub fn guid() -> &'static str {
    GUID
}

const COMMITTED: &str = include_str!("../../modelDescription/modelDescription.xml");
const GUID_TEXT: [u8; 38] = uuid_text(fnv1a128_without_guid(COMMITTED.as_bytes()));

const FNV128_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV128_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

/// FNV-1a 128 of `text` with the value of the first ` guid="…"` attribute skipped (so the text hashes as if
/// it were `guid=""`).
const fn fnv1a128_without_guid(text: &[u8]) -> u128 {
    const KEY: &[u8] = b" guid=\"";
    let mut h = FNV128_OFFSET;
    let mut i = 0;
    let mut skipped = false;
    while i < text.len() {
        h ^= text[i] as u128;
        h = h.wrapping_mul(FNV128_PRIME);
        i += 1;
        if !skipped && i >= KEY.len() {
            let mut k = 0;
            while k < KEY.len() && text[i - KEY.len() + k] == KEY[k] {
                k += 1;
            }
            if k == KEY.len() {
                skipped = true;
                while i < text.len() && text[i] != b'"' {
                    i += 1;
                }
            }
        }
    }
    h
}

/// `{xxxxxxxx-xxxx-8xxx-yxxx-xxxxxxxxxxxx}`: RFC 9562 version 8 and variant bits set in `h`.
const fn uuid_text(h: u128) -> [u8; 38] {
    let h = (h & !(0xf << 76)) | (0x8 << 76);
    let h = (h & !(0x3 << 62)) | (0x2 << 62);
    let hex = b"0123456789abcdef";
    let mut out = [0u8; 38];
    out[0] = b'{';
    out[37] = b'}';
    let mut pos = 1;
    let mut nibble = 0;
    while nibble < 32 {
        if nibble == 8 || nibble == 12 || nibble == 16 || nibble == 20 {
            out[pos] = b'-';
            pos += 1;
        }
        out[pos] = hex[((h >> (124 - 4 * nibble)) & 0xf) as usize];
        pos += 1;
        nibble += 1;
    }
    out
}

/// The GUID text of a model description (FNV-1a 128 without the `guid` value, as a version-8 UUID), at compile
/// time: what [`GUID`] is of PoleVault's committed description, for other models' (Vaulter.fmu's) descriptions.
pub const fn guid_of_text(text: &[u8]) -> [u8; 38] {
    uuid_text(fnv1a128_without_guid(text))
}

/// The GUID of a description text (as [`GUID`] is of the committed one).
#[cfg(test)]
fn guid_of(text: &str) -> String {
    String::from_utf8(uuid_text(fnv1a128_without_guid(text.as_bytes())).to_vec()).expect("ASCII")
}

/// The model description of this FMU.
pub fn model_description_xml() -> String {
    xml_with_guid(guid())
}

fn xml_with_guid(guid: &str) -> String {
    let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    x.0.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("write to Vec");

    x.open(
        "fmiModelDescription",
        &[
            a("fmiVersion", "2.0"),
            a("modelName", MODEL_NAME),
            a("guid", guid),
            a(
                "description",
                "Finite-element simulation of pole vaulting after Drücker, Schneider, Ghothra and Bargmann, \
                 Sports Engineering 21:85-93 (2018): a corotational beam pole planted in the box and a point-mass \
                 vaulter whose relative motion at the pole tip follows the reference vault or external inputs",
            ),
            a("version", env!("CARGO_PKG_VERSION")),
            a("license", env!("CARGO_PKG_LICENSE")),
            a(
                "generationTool",
                concat!(
                    "polevault ",
                    env!("CARGO_PKG_VERSION"),
                    " (Rust; generated from src/fmi/variables.rs)"
                ),
            ),
            a("variableNamingConvention", "structured"),
            a("numberOfEventIndicators", "0"),
        ],
    );

    x.empty(
        "CoSimulation",
        &[
            a("modelIdentifier", MODEL_IDENTIFIER),
            a("needsExecutionTool", "false"),
            a("canHandleVariableCommunicationStepSize", "true"),
            a("canInterpolateInputs", "true"),
            a("maxOutputDerivativeOrder", "1"),
            a("canRunAsynchronuously", "false"),
            a("canBeInstantiatedOnlyOncePerProcess", "false"),
            a("canNotUseMemoryManagementFunctions", "true"),
            a("canGetAndSetFMUstate", "true"),
            a("canSerializeFMUstate", "true"),
            a("providesDirectionalDerivative", "false"),
        ],
    );

    x.open("UnitDefinitions", &[]);
    for u in UNITS {
        x.open("Unit", &[a("name", u.name)]);
        let mut base = Vec::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                base.push(a(k, e.to_string()));
            }
        }
        if u.factor != 1.0 {
            base.push(a("factor", real(u.factor)));
        }
        if !base.is_empty() {
            x.empty("BaseUnit", &base);
        }
        for (name, factor) in u.display {
            x.empty(
                "DisplayUnit",
                &[a("name", *name), a("factor", real(*factor))],
            );
        }
        x.close("Unit");
    }
    x.close("UnitDefinitions");

    x.open("TypeDefinitions", &[]);
    for (name, description, items) in ENUMERATIONS {
        x.open(
            "SimpleType",
            &[a("name", *name), a("description", *description)],
        );
        x.open("Enumeration", &[]);
        for (item, value, desc) in *items {
            x.empty(
                "Item",
                &[
                    a("name", *item),
                    a("value", value.to_string()),
                    a("description", *desc),
                ],
            );
        }
        x.close("Enumeration");
        x.close("SimpleType");
    }
    x.close("TypeDefinitions");

    x.open("LogCategories", &[]);
    for (cat, desc) in LOG_CATEGORIES {
        x.empty("Category", &[a("name", cat.name()), a("description", desc)]);
    }
    x.close("LogCategories");

    x.empty(
        "DefaultExperiment",
        &[
            a("startTime", real(DEFAULT_START_TIME)),
            a("stopTime", real(DEFAULT_STOP_TIME)),
            a("stepSize", real(DEFAULT_STEP_SIZE)),
        ],
    );

    x.open("ModelVariables", &[]);
    for (i, v) in VARIABLES.iter().enumerate() {
        x.0.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            i + 1
        ))))
        .expect("write to Vec");
        scalar_variable(&mut x, v);
    }
    x.close("ModelVariables");

    // ModelStructure (see `model_structure`): every output with its dependencies, the initial unknowns with
    // theirs, in ModelVariables order.
    x.open("ModelStructure", &[]);
    x.open("Outputs", &[]);
    for (i, deps) in model_structure().outputs {
        x.empty(
            "Unknown",
            &[
                a("index", i.to_string()),
                a("dependencies", deps_text(&deps)),
            ],
        );
    }
    x.close("Outputs");
    x.open("InitialUnknowns", &[]);
    for (i, deps) in model_structure().initial_unknowns {
        x.empty(
            "Unknown",
            &[
                a("index", i.to_string()),
                a("dependencies", deps_text(&deps)),
            ],
        );
    }
    x.close("InitialUnknowns");
    x.close("ModelStructure");

    x.close("fmiModelDescription");
    let mut s = String::from_utf8(x.0.into_inner()).expect("UTF-8");
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed file is the generated one. Regenerate it with
    /// `POLEVAULT_WRITE_MODEL_DESCRIPTION=1 cargo test --lib committed_model_description`.
    #[test]
    fn committed_model_description_is_generated() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/modelDescription/modelDescription.xml"
        );
        let xml = model_description_xml();
        if std::env::var_os("POLEVAULT_WRITE_MODEL_DESCRIPTION").is_some() {
            // With the GUID of the new text (the build after this one compiles it in).
            let fresh = xml_with_guid("");
            std::fs::write(path, xml_with_guid(&guid_of(&fresh))).unwrap();
        }
        let committed = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            committed == xml,
            "modelDescription/modelDescription.xml differs from model_description_xml(); regenerate it with \
             POLEVAULT_WRITE_MODEL_DESCRIPTION=1 cargo test --lib committed_model_description"
        );
    }

    #[test]
    fn the_guid_is_the_hash_of_the_description() {
        let g = GUID;
        assert_eq!(g.len(), 38);
        assert!(
            g.starts_with('{') && g.ends_with('}') && g.as_bytes()[15] == b'8',
            "{g}"
        );
        // The compiled-in GUID is the hash of the generated text without its GUID: the table and the GUID
        // cannot disagree (a changed table fails this and the byte-for-byte check until regenerated).
        assert_eq!(guid_of(&xml_with_guid("")), g);
        assert_eq!(
            guid_of(&model_description_xml()),
            g,
            "the GUID's own value is left out"
        );
        let changed = xml_with_guid("").replace("pole.length", "pole.lengths");
        assert_ne!(guid_of(&changed), g);
        assert_ne!(guid_of("a"), guid_of("b"));
    }

    #[test]
    fn parses_back_with_the_table() {
        use quick_xml::events::Event;
        use quick_xml::Reader;
        let xml = model_description_xml();
        let mut r = Reader::from_str(&xml);
        let mut names = Vec::new();
        let mut outputs = 0;
        let mut in_outputs = false;
        loop {
            match r.read_event().unwrap() {
                Event::Eof => break,
                Event::Start(e) | Event::Empty(e) => {
                    let n = e.name();
                    if n.as_ref() == b"ScalarVariable" {
                        let name = e
                            .try_get_attribute("name")
                            .unwrap()
                            .unwrap()
                            .unescape_value()
                            .unwrap()
                            .into_owned();
                        names.push(name);
                    } else if n.as_ref() == b"Outputs" {
                        in_outputs = true;
                    } else if n.as_ref() == b"Unknown" && in_outputs {
                        outputs += 1;
                    }
                }
                Event::End(e) if e.name().as_ref() == b"Outputs" => in_outputs = false,
                _ => {}
            }
        }
        let table: Vec<_> = VARIABLES.iter().map(|v| v.name.to_owned()).collect();
        assert_eq!(names, table);
        assert_eq!(
            outputs,
            VARIABLES
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .count()
        );
    }
}
