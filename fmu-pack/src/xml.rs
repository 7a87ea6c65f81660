//! Validation of the model description that goes into the FMU, with quick-xml: the committed file is the one
//! the variable table generates, it is well-formed XML (one root, matched and closed elements, unique
//! attributes, escaped text), it is FMI 2.0 Co-Simulation only with the model identifier and the GUID that the
//! library was built with. What the documentation needs of the variables comes from the typed table
//! ([`crate::model`]); from the XML only the attributes that exist nowhere else are read (the model's description
//! and the `<CoSimulation>` capability flags).

use crate::Error;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// What the validation read from the model description.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Header {
    /// Attributes of `<fmiModelDescription>`, in document order.
    pub root: Vec<(String, String)>,
    /// Attributes of `<CoSimulation>`, in document order.
    pub co_simulation: Vec<(String, String)>,
    /// The number of `<ScalarVariable>` elements.
    pub variables: usize,
}

impl Header {
    pub fn root_attr(&self, key: &str) -> &str {
        attr(&self.root, key)
    }
}

fn attr<'a>(list: &'a [(String, String)], key: &str) -> &'a str {
    list.iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
        .unwrap_or("")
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

fn malformed(line: String, what: impl std::fmt::Display) -> Error {
    Error::new(format!(
        "modelDescription.xml is not well-formed XML ({line}): {what}"
    ))
}

fn attrs(e: &BytesStart, line: &dyn Fn() -> String) -> Result<Vec<(String, String)>, Error> {
    let mut out: Vec<(String, String)> = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| malformed(line(), err))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .unescape_value()
            .map_err(|err| malformed(line(), err))?
            .into_owned();
        if out.iter().any(|(k, _)| *k == key) {
            return Err(malformed(line(), format!("duplicate attribute {key}")));
        }
        out.push((key, value));
    }
    Ok(out)
}

/// Reads `xml` through to the end, failing on anything that is not well-formed, and collects the [`Header`].
pub fn read(xml: &str) -> Result<Header, Error> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<String> = Vec::new();
    let mut header = Header::default();
    let mut seen_root = false;
    let mut co_simulation_seen = false;
    loop {
        let pos = reader.buffer_position() as usize;
        let line = || line_of(xml, pos);
        let event = reader
            .read_event()
            .map_err(|e| malformed(line_of(xml, reader.buffer_position() as usize), e))?;
        let (e, empty) = match &event {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::End(_) => {
                stack.pop();
                continue;
            }
            Event::Text(t) => {
                if stack.is_empty() && !t.is_empty() {
                    return Err(malformed(line(), "text outside the root element"));
                }
                t.unescape().map_err(|err| malformed(line(), err))?;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let a = attrs(&e, &line)?;
        match (stack.last().map(String::as_str), name.as_str()) {
            (None, "fmiModelDescription") if !seen_root => {
                seen_root = true;
                header.root = a;
            }
            (None, other) if seen_root => {
                return Err(malformed(line(), format!("a second root element <{other}>")))
            }
            (None, other) => {
                return Err(Error::new(format!(
                    "modelDescription.xml: the root element is <{other}>, expected <fmiModelDescription>"
                )))
            }
            (Some("fmiModelDescription"), "CoSimulation") => {
                co_simulation_seen = true;
                header.co_simulation = a;
            }
            (Some("fmiModelDescription"), "ModelExchange") => {
                return Err(Error::new(
                    "modelDescription.xml declares <ModelExchange>, but the library implements FMI 2.0 \
                     Co-Simulation only"
                        .to_string(),
                ))
            }
            (Some("ModelVariables"), "ScalarVariable") => header.variables += 1,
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
    if !co_simulation_seen {
        return Err(Error::new(
            "modelDescription.xml has no <CoSimulation> element".to_string(),
        ));
    }
    Ok(header)
}

/// [`read`], then: FMI 2.0, `<CoSimulation modelIdentifier>` and the GUID the library was built with.
pub fn validate(xml: &str, model_identifier: &str, library_guid: &str) -> Result<Header, Error> {
    let h = read(xml)?;
    let version = h.root_attr("fmiVersion");
    if version != "2.0" {
        return Err(Error::new(format!(
            "modelDescription.xml: fmiVersion is \"{version}\", expected \"2.0\""
        )));
    }
    match attr(&h.co_simulation, "modelIdentifier") {
        "" => {
            return Err(Error::new(
                "modelDescription.xml: <CoSimulation> has no modelIdentifier".to_string(),
            ))
        }
        id if id != model_identifier => {
            return Err(Error::new(format!(
                "modelDescription.xml: <CoSimulation modelIdentifier=\"{id}\">, expected \"{model_identifier}\""
            )))
        }
        _ => {}
    }
    match h.root_attr("guid") {
        "" => Err(Error::new(
            "modelDescription.xml: <fmiModelDescription> has no guid".to_string(),
        )),
        g if g != library_guid => Err(Error::new(format!(
            "GUID mismatch: modelDescription.xml has {g} but the library was built with {library_guid}"
        ))),
        _ => Ok(h),
    }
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
  <LogCategories>
    <Category name="logEvents" description="pole release"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="pole.E" valueReference="1" description="Young's modulus &lt;E&gt;" causality="parameter" variability="fixed">
      <Real unit="Pa" start="37.5e9"/>
    </ScalarVariable>
    <ScalarVariable name="vault.hMax" valueReference="3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2"/></Outputs></ModelStructure>
</fmiModelDescription>
"#
        )
    }

    #[test]
    fn reads_the_sample() {
        let h = validate(&sample(GUID, "PoleVault"), "PoleVault", GUID).unwrap();
        assert_eq!(h.root_attr("description"), "A pole vault & more");
        assert_eq!(h.variables, 2);
        assert_eq!(
            h.co_simulation[0],
            ("modelIdentifier".into(), "PoleVault".into())
        );
        assert_eq!(h.co_simulation.len(), 4);
    }

    #[test]
    fn the_generated_model_description_validates() {
        let xml = crate::model::model_description_xml();
        let h = validate(&xml, crate::model::MODEL_IDENTIFIER, crate::model::GUID).unwrap();
        assert_eq!(
            h.variables,
            crate::model::doc_model::<polevault_fmu::PoleVault>()
                .variables
                .len()
        );
        assert!(h
            .co_simulation
            .iter()
            .any(|(k, v)| k == "canSerializeFMUstate" && v == "true"));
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
            good.replace(
                "<Unknown index=\"2\"/>",
                "<Unknown index=\"2\"/>a &bogus; b",
            ),
            String::new(),
            "just text".to_string(),
        ];
        for (i, bad) in cases.iter().enumerate() {
            let e = read(bad).map(|_| ()).unwrap_err().to_string();
            assert!(
                e.contains("not well-formed") || e.contains("root element"),
                "case {i}: {e}"
            );
        }
    }

    #[test]
    fn version_identifier_guid_and_interface_are_checked() {
        let s = sample(GUID, "PoleVault");
        let e = validate(
            &s.replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\""),
            "PoleVault",
            GUID,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("fmiVersion is \"3.0\""), "{e}");
        let e = validate(&sample(GUID, "Pole_Vault"), "PoleVault", GUID)
            .unwrap_err()
            .to_string();
        assert!(e.contains("modelIdentifier=\"Pole_Vault\""), "{e}");
        let e = validate(
            &s.replace("<CoSimulation", "<ModelExchange"),
            "PoleVault",
            GUID,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("<ModelExchange>"), "{e}");
        let e = validate(
            &s.replace("<CoSimulation modelIdentifier=\"PoleVault\"", "<Other"),
            "PoleVault",
            GUID,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("no <CoSimulation>"), "{e}");
        let e = validate(&sample("{other}", "PoleVault"), "PoleVault", GUID)
            .unwrap_err()
            .to_string();
        assert!(e.contains("GUID mismatch") && e.contains("{other}"), "{e}");
        let e = validate(&sample("", "PoleVault"), "PoleVault", GUID)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no guid"), "{e}");
        let e = read("<fmiModelDescriptio fmiVersion=\"2.0\"/>")
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected <fmiModelDescription>"), "{e}");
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
        assert!(e.contains("line 9"), "{e}");
        let e = check_up_to_date(&a, a.trim_end()).unwrap_err().to_string();
        assert!(e.contains("final newline"), "{e}");
    }
}
