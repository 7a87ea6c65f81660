//! PoleVault.fmu's modelDescription.xml: the committed file is the one the variable table generates (byte for
//! byte), its GUID is the hash of the text, and it reads back with the table's variables and outputs.

use fmi2::{guid_of, Causality};
use polevault_fmu::{model_description_xml, model_description_xml_with_guid, GUID, VARIABLES};

/// The committed file is the generated one. Regenerate it with
/// `POLEVAULT_WRITE_MODEL_DESCRIPTION=1 cargo test --release -p polevault-fmu --test model_description`.
#[test]
fn committed_model_description_is_generated() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/modelDescription.xml"
    );
    let xml = model_description_xml();
    if std::env::var_os("POLEVAULT_WRITE_MODEL_DESCRIPTION").is_some() {
        // With the GUID of the new text (the build after this one compiles it in).
        let fresh = model_description_xml_with_guid("");
        std::fs::write(path, model_description_xml_with_guid(&guid_of(&fresh))).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        committed == xml,
        "modelDescription/modelDescription.xml differs from model_description_xml(); regenerate it with \
         POLEVAULT_WRITE_MODEL_DESCRIPTION=1 cargo test --release -p polevault-fmu --test model_description"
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
    assert_eq!(guid_of(&model_description_xml_with_guid("")), g);
    assert_eq!(
        guid_of(&model_description_xml()),
        g,
        "the GUID's own value is left out"
    );
    let changed = model_description_xml_with_guid("").replace("pole.length", "pole.lengths");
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
