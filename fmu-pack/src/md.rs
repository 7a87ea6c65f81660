//! Reading and checking `modelDescription.xml` with quick-xml: well-formedness, the FMI version, the
//! Co-Simulation model identifier, the GUID, and what the documentation page needs (variables, units,
//! capabilities, log categories, default experiment).

use crate::Error;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::BTreeMap;

/// One `<ScalarVariable>`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: String,
    pub description: String,
    pub causality: String,
    pub variability: String,
    pub initial: String,
    /// Real, Integer, Boolean, String or Enumeration.
    pub type_name: String,
    pub declared_type: String,
    pub unit: String,
    pub display_unit: String,
    pub start: String,
}

/// One `<SimpleType>` of `<TypeDefinitions>`; for an enumeration, its items (name, value, description).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimpleType {
    pub name: String,
    pub description: String,
    pub base: String,
    pub items: Vec<(String, String, String)>,
}

/// What fmu-pack reads from a model description.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub description: String,
    pub generation_tool: String,
    pub version: String,
    pub author: String,
    pub license: String,
    /// Attributes of `<CoSimulation>`, `None` if the element is absent.
    pub co_simulation: Option<BTreeMap<String, String>>,
    pub has_model_exchange: bool,
    /// Attributes of `<DefaultExperiment>`.
    pub default_experiment: BTreeMap<String, String>,
    /// (name, description) of each `<Category>`.
    pub log_categories: Vec<(String, String)>,
    /// (unit name, display units) of each `<Unit>`.
    pub units: Vec<(String, Vec<String>)>,
    pub types: Vec<SimpleType>,
    pub variables: Vec<Variable>,
}

impl ModelDescription {
    pub fn model_identifier(&self) -> Option<&str> {
        self.co_simulation
            .as_ref()?
            .get("modelIdentifier")
            .map(String::as_str)
    }
}

fn attrs(e: &BytesStart, line: impl Fn() -> String) -> Result<BTreeMap<String, String>, Error> {
    let mut map = BTreeMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| {
            Error::new(format!(
                "modelDescription.xml is not well-formed XML ({}): {err}",
                line()
            ))
        })?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|err| {
                Error::new(format!(
                    "modelDescription.xml is not well-formed XML ({}): {err}",
                    line()
                ))
            })?
            .into_owned();
        if map.insert(key.clone(), value).is_some() {
            return Err(Error::new(format!(
                "modelDescription.xml is not well-formed XML ({}): duplicate attribute {key}",
                line()
            )));
        }
    }
    Ok(map)
}

fn line_of(text: &str, pos: usize) -> String {
    let pos = pos.min(text.len());
    let line = text.as_bytes()[..pos]
        .iter()
        .filter(|&&c| c == b'\n')
        .count()
        + 1;
    format!("line {line}")
}

/// Parses `xml`, failing on anything that is not well-formed (mismatched or unclosed elements, bad
/// attributes, several roots, text outside the root).
pub fn parse(xml: &str) -> Result<ModelDescription, Error> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<String> = Vec::new();
    let mut md = ModelDescription::default();
    let mut seen_root = false;
    let mut current_type: Option<SimpleType> = None;
    loop {
        let pos = reader.buffer_position() as usize;
        let line = || line_of(xml, pos);
        let event = reader.read_event().map_err(|err| {
            Error::new(format!(
                "modelDescription.xml is not well-formed XML ({}): {err}",
                line_of(xml, reader.buffer_position() as usize)
            ))
        })?;
        let (e, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::End(_) => {
                let closed = stack.pop();
                if closed.as_deref() == Some("SimpleType") {
                    if let Some(t) = current_type.take() {
                        md.types.push(t);
                    }
                }
                continue;
            }
            Event::Text(t) => {
                if stack.is_empty() && !t.is_empty() {
                    return Err(Error::new(format!(
                        "modelDescription.xml is not well-formed XML ({}): text outside the root element",
                        line()
                    )));
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let e = e.expect("start or empty");
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        if stack.is_empty() {
            if seen_root {
                return Err(Error::new(format!(
                    "modelDescription.xml is not well-formed XML ({}): a second root element <{name}>",
                    line()
                )));
            }
            seen_root = true;
        }
        let a = attrs(&e, line)?;
        let parent = stack.last().map(String::as_str);
        let get = |k: &str| a.get(k).cloned().unwrap_or_default();
        match (parent, name.as_str()) {
            (None, "fmiModelDescription") => {
                md.fmi_version = get("fmiVersion");
                md.model_name = get("modelName");
                md.guid = get("guid");
                md.description = get("description");
                md.generation_tool = get("generationTool");
                md.version = get("version");
                md.author = get("author");
                md.license = get("license");
            }
            (None, other) => {
                return Err(Error::new(format!(
                    "modelDescription.xml: the root element is <{other}>, expected <fmiModelDescription>"
                )));
            }
            (Some("fmiModelDescription"), "CoSimulation") => md.co_simulation = Some(a.clone()),
            (Some("fmiModelDescription"), "ModelExchange") => md.has_model_exchange = true,
            (Some("fmiModelDescription"), "DefaultExperiment") => md.default_experiment = a.clone(),
            (Some("LogCategories"), "Category") => {
                md.log_categories.push((get("name"), get("description")))
            }
            (Some("UnitDefinitions"), "Unit") => md.units.push((get("name"), Vec::new())),
            (Some("Unit"), "DisplayUnit") => {
                if let Some(u) = md.units.last_mut() {
                    u.1.push(get("name"));
                }
            }
            (Some("TypeDefinitions"), "SimpleType") => {
                let t = SimpleType {
                    name: get("name"),
                    description: get("description"),
                    ..Default::default()
                };
                if empty {
                    md.types.push(t);
                } else {
                    current_type = Some(t);
                }
            }
            (Some("SimpleType"), base) => {
                if let Some(t) = current_type.as_mut() {
                    t.base = base.to_string();
                }
            }
            (Some("Enumeration"), "Item") => {
                if let Some(t) = current_type.as_mut() {
                    t.items
                        .push((get("name"), get("value"), get("description")));
                }
            }
            (Some("ModelVariables"), "ScalarVariable") => md.variables.push(Variable {
                name: get("name"),
                value_reference: get("valueReference"),
                description: get("description"),
                causality: a
                    .get("causality")
                    .cloned()
                    .unwrap_or_else(|| "local".into()),
                variability: a
                    .get("variability")
                    .cloned()
                    .unwrap_or_else(|| "continuous".into()),
                initial: get("initial"),
                ..Default::default()
            }),
            (Some("ScalarVariable"), ty) => {
                if let Some(v) = md.variables.last_mut() {
                    v.type_name = ty.to_string();
                    v.declared_type = get("declaredType");
                    v.unit = get("unit");
                    v.display_unit = get("displayUnit");
                    v.start = get("start");
                }
            }
            _ => {}
        }
        if !empty {
            stack.push(name);
        }
    }
    if !seen_root {
        return Err(Error::new(
            "modelDescription.xml is not well-formed XML: it has no root element".to_string(),
        ));
    }
    if let Some(open) = stack.last() {
        return Err(Error::new(format!(
            "modelDescription.xml is not well-formed XML: <{open}> is never closed (the file ends early)"
        )));
    }
    Ok(md)
}

/// The checks fmu-pack makes before zipping: FMI 2.0, a `<CoSimulation>` with the expected model identifier,
/// and the GUID that the library was built with.
pub fn check(
    md: &ModelDescription,
    model_identifier: &str,
    library_guid: &str,
) -> Result<(), Error> {
    if md.fmi_version != "2.0" {
        return Err(Error::new(format!(
            "modelDescription.xml: fmiVersion is \"{}\", expected \"2.0\"",
            md.fmi_version
        )));
    }
    match md.model_identifier() {
        None if md.co_simulation.is_none() => {
            return Err(Error::new(
                "modelDescription.xml has no <CoSimulation> element".to_string(),
            ))
        }
        None => {
            return Err(Error::new(
                "modelDescription.xml: <CoSimulation> has no modelIdentifier".to_string(),
            ))
        }
        Some(id) if id != model_identifier => {
            return Err(Error::new(format!(
                "modelDescription.xml: <CoSimulation modelIdentifier=\"{id}\">, expected \"{model_identifier}\""
            )))
        }
        Some(_) => {}
    }
    if md.guid.is_empty() {
        return Err(Error::new(
            "modelDescription.xml: <fmiModelDescription> has no guid".to_string(),
        ));
    }
    if md.guid != library_guid {
        return Err(Error::new(format!(
            "GUID mismatch: modelDescription.xml has {} but the library was built with {}",
            md.guid, library_guid
        )));
    }
    Ok(())
}

/// The committed `modelDescription/modelDescription.xml` must be exactly what the Rust variable table generates.
pub fn check_up_to_date(committed: &str, generated: &str) -> Result<(), Error> {
    if committed == generated {
        return Ok(());
    }
    let mut detail = String::new();
    let (mut a, mut b) = (committed.lines(), generated.lines());
    for n in 1.. {
        match (a.next(), b.next()) {
            (Some(x), Some(y)) if x == y => continue,
            (None, None) => {
                detail = "they differ in line endings or the final newline".into();
                break;
            }
            (x, y) => {
                detail = format!(
                    "first difference at line {n}: committed {:?}, generated {:?}",
                    x.unwrap_or("<end of file>"),
                    y.unwrap_or("<end of file>")
                );
                break;
            }
        }
    }
    Err(Error::new(format!(
        "modelDescription/modelDescription.xml is out of date: run `cargo run -p fmu-pack -- --write-model-description` ({detail})"
    )))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub const GUID: &str = "{0b7c0c2e-1234-4abc-9def-000000000001}";

    pub fn sample(guid: &str, model_identifier: &str) -> String {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PoleVault" guid="{guid}" description="A pole vault &amp; more"
  generationTool="test" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="{model_identifier}" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="MotionSource" description="where the motion comes from">
      <Enumeration><Item name="reference" value="1" description="built in"/><Item name="external" value="2"/></Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="pole release"/>
    <Category name="logSolver"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="pole.E" valueReference="1" description="Young's modulus &lt;E&gt;" causality="parameter" variability="fixed">
      <Real unit="Pa" start="37.5e9"/>
    </ScalarVariable>
    <ScalarVariable name="motion" valueReference="2" causality="parameter" variability="fixed">
      <Enumeration declaredType="MotionSource" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="h_max" valueReference="3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3"/></Outputs></ModelStructure>
</fmiModelDescription>
"#
        )
    }

    #[test]
    fn parses_the_sample() {
        let md = parse(&sample(GUID, "PoleVault")).unwrap();
        assert_eq!(md.fmi_version, "2.0");
        assert_eq!(md.guid, GUID);
        assert_eq!(md.description, "A pole vault & more");
        assert_eq!(md.model_identifier(), Some("PoleVault"));
        assert_eq!(md.variables.len(), 3);
        assert_eq!(md.variables[0].name, "pole.E");
        assert_eq!(md.variables[0].description, "Young's modulus <E>");
        assert_eq!(md.variables[0].unit, "Pa");
        assert_eq!(md.variables[0].type_name, "Real");
        assert_eq!(md.variables[1].declared_type, "MotionSource");
        assert_eq!(md.variables[2].causality, "output");
        assert_eq!(md.log_categories.len(), 2);
        assert_eq!(md.units[1], ("rad".to_string(), vec!["deg".to_string()]));
        assert_eq!(md.types.len(), 1);
        assert_eq!(md.types[0].base, "Enumeration");
        assert_eq!(md.types[0].items.len(), 2);
        assert_eq!(md.default_experiment["stopTime"], "2");
        check(&md, "PoleVault", GUID).unwrap();
    }

    #[test]
    fn malformed_xml_is_rejected() {
        let good = sample(GUID, "PoleVault");
        let cases = [
            good.replace("</ModelVariables>", ""),
            good.replace("</fmiModelDescription>", ""),
            good.replace("<ModelStructure>", "<ModelStructur>"),
            good.replace("causality=\"output\"", "causality=output"),
            good.replace(
                "description=\"pole release\"",
                "description=\"pole release\" description=\"x\"",
            ),
            format!("{good}<fmiModelDescription/>"),
            good.replace("&amp;", "&"),
            String::new(),
            "just text".to_string(),
        ];
        for (i, bad) in cases.iter().enumerate() {
            let e = parse(bad).map(|_| ()).unwrap_err().to_string();
            assert!(
                e.contains("not well-formed") || e.contains("root element"),
                "case {i}: {e}"
            );
        }
    }

    #[test]
    fn wrong_root_is_rejected() {
        let e = parse("<fmiModelDescriptio fmiVersion=\"2.0\"/>")
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected <fmiModelDescription>"), "{e}");
    }

    #[test]
    fn version_identifier_and_guid_are_checked() {
        let md =
            parse(&sample(GUID, "PoleVault").replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\""))
                .unwrap();
        let e = check(&md, "PoleVault", GUID).unwrap_err().to_string();
        assert!(e.contains("fmiVersion is \"3.0\""), "{e}");

        let md = parse(&sample(GUID, "Pole_Vault")).unwrap();
        let e = check(&md, "PoleVault", GUID).unwrap_err().to_string();
        assert!(e.contains("modelIdentifier=\"Pole_Vault\""), "{e}");

        let no_cs = sample(GUID, "PoleVault").replace("<CoSimulation", "<ModelExchange");
        let md = parse(&no_cs).unwrap();
        let e = check(&md, "PoleVault", GUID).unwrap_err().to_string();
        assert!(e.contains("no <CoSimulation>"), "{e}");

        let md = parse(&sample("{other}", "PoleVault")).unwrap();
        let e = check(&md, "PoleVault", GUID).unwrap_err().to_string();
        assert!(e.contains("GUID mismatch") && e.contains("{other}"), "{e}");

        let md = parse(&sample("", "PoleVault")).unwrap();
        let e = check(&md, "PoleVault", GUID).unwrap_err().to_string();
        assert!(e.contains("no guid"), "{e}");
    }

    #[test]
    fn out_of_date_names_the_command_and_the_line() {
        let a = sample(GUID, "PoleVault");
        check_up_to_date(&a, &a).unwrap();
        let b = a.replace("stopTime=\"2\"", "stopTime=\"3\"");
        let e = check_up_to_date(&a, &b).unwrap_err().to_string();
        assert!(
            e.contains("modelDescription/modelDescription.xml is out of date"),
            "{e}"
        );
        assert!(
            e.contains("cargo run -p fmu-pack -- --write-model-description"),
            "{e}"
        );
        assert!(e.contains("line 19"), "{e}");
        let e = check_up_to_date(&a, a.trim_end()).unwrap_err().to_string();
        assert!(e.contains("final newline"), "{e}");
    }
}
