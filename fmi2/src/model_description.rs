//! THE modelDescription.xml writer (FMI 2.0 Co-Simulation), for any [`CoSimModel`]: header, capabilities,
//! units, enumeration types, log categories, default experiment, the variables of the table and the model
//! structure, written with quick-xml. A model commits the generated text and takes its GUID from it
//! ([`crate::guid_const!`]); its tests check that the committed file is the generated one.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

use crate::model::CoSimModel;
use crate::variable::{Start, VarType, Variable};

/// A real number as xs:double, shortest form that reads back to the same bits.
fn real(x: f64) -> String {
    format!("{x:?}")
}

struct Xml(Writer<Vec<u8>>);

impl Xml {
    fn element(&mut self, name: &str, attrs: &[(&str, String)], empty: bool) {
        let mut e = BytesStart::new(name);
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        let ev = if empty {
            Event::Empty(e)
        } else {
            Event::Start(e)
        };
        self.0.write_event(ev).expect("write to Vec");
    }
    fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.element(name, attrs, false);
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.element(name, attrs, true);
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

fn scalar_variable<M: CoSimModel>(x: &mut Xml, v: &Variable<M::Binding>) {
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
    match M::start(v) {
        Some(Start::Real(s)) => t.push(a("start", real(s))),
        Some(Start::Integer(s)) => t.push(a("start", s.to_string())),
        Some(Start::Boolean(s)) => t.push(a("start", if s { "true" } else { "false" })),
        None => {}
    }
    x.empty(elem, &t);
    x.close("ScalarVariable");
}

fn deps_text(deps: &[usize]) -> String {
    deps.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The modelDescription.xml of model `M` with `guid`.
pub fn model_description_xml<M: CoSimModel>(guid: &str) -> String {
    let d = M::description();
    let vars = M::variables();
    let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    x.0.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect("write to Vec");
    x.open(
        "fmiModelDescription",
        &[
            a("fmiVersion", "2.0"),
            a("modelName", d.model_name),
            a("guid", guid),
            a("description", d.description),
            a("version", d.version),
            a("license", d.license),
            a("generationTool", d.generation_tool),
            a("variableNamingConvention", "structured"),
            a("numberOfEventIndicators", "0"),
        ],
    );
    let bool_text = |b: bool| if b { "true" } else { "false" };
    x.empty(
        "CoSimulation",
        &[
            a("modelIdentifier", d.model_identifier),
            a("needsExecutionTool", "false"),
            a("canHandleVariableCommunicationStepSize", "true"),
            a(
                "canInterpolateInputs",
                bool_text(d.max_input_derivative_order > 0),
            ),
            a(
                "maxOutputDerivativeOrder",
                d.max_output_derivative_order.to_string(),
            ),
            a("canRunAsynchronuously", "false"),
            a("canBeInstantiatedOnlyOncePerProcess", "false"),
            a("canNotUseMemoryManagementFunctions", "true"),
            a("canGetAndSetFMUstate", "true"),
            a("canSerializeFMUstate", "true"),
            a("providesDirectionalDerivative", "false"),
        ],
    );
    x.open("UnitDefinitions", &[]);
    for u in d.units {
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
    if !d.enumerations.is_empty() {
        x.open("TypeDefinitions", &[]);
        for (name, description, items) in d.enumerations {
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
    }
    x.open("LogCategories", &[]);
    for (name, desc) in d.log_categories {
        x.empty("Category", &[a("name", *name), a("description", *desc)]);
    }
    x.close("LogCategories");
    let [t0, t1, h] = d.default_experiment;
    x.empty(
        "DefaultExperiment",
        &[
            a("startTime", real(t0)),
            a("stopTime", real(t1)),
            a("stepSize", real(h)),
        ],
    );
    x.open("ModelVariables", &[]);
    for (i, v) in vars.iter().enumerate() {
        x.0.write_event(Event::Comment(BytesText::new(&format!(
            " index {} ",
            i + 1
        ))))
        .expect("write to Vec");
        scalar_variable::<M>(&mut x, v);
    }
    x.close("ModelVariables");
    let s = M::model_structure();
    x.open("ModelStructure", &[]);
    for (section, list) in [
        ("Outputs", &s.outputs),
        ("InitialUnknowns", &s.initial_unknowns),
    ] {
        x.open(section, &[]);
        for (i, deps) in list {
            x.empty(
                "Unknown",
                &[
                    a("index", i.to_string()),
                    a("dependencies", deps_text(deps)),
                ],
            );
        }
        x.close(section);
    }
    x.close("ModelStructure");
    x.close("fmiModelDescription");
    let mut s = String::from_utf8(x.0.into_inner()).expect("UTF-8");
    s.push('\n');
    s
}
