//! Checking the inputs of the FMU and zipping them.

use crate::binary::{self, Checked, GlibcVersion, Platform, Requirements};
use crate::model::{self, MODEL_IDENTIFIER};
use crate::{doc, xml, Error, FMI2_CS_FUNCTIONS};
use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The file of the reference vault that `resources/` must contain.
pub const REFERENCE_VAULT: &str = polevault::vault::ReferenceSet::Drucker2018.file_name();
/// The files of every keyframe set of `vaulter.reference` that `resources/` must contain (the first is
/// [`REFERENCE_VAULT`]).
pub fn keyframe_files() -> impl Iterator<Item = &'static str> {
    polevault::vault::ReferenceSet::ALL
        .into_iter()
        .map(polevault::vault::ReferenceSet::file_name)
}

/// Everything an FMU is made of.
#[derive(Clone, Debug)]
pub struct Inputs {
    /// The committed `modelDescription/modelDescription.xml`.
    pub model_description: PathBuf,
    /// The library of each platform folder, at least one, each platform once.
    pub binaries: Vec<(Platform, PathBuf)>,
    /// The `resources/` folder.
    pub resources: PathBuf,
    /// What the Rust variable table generates ([`model::model_description_xml`]).
    pub generated_xml: String,
    /// The GUID the library was built with ([`model::GUID`]).
    pub library_guid: String,
    /// linux64: the highest glibc symbol version allowed; `None` reports it without enforcing.
    pub glibc_max: Option<GlibcVersion>,
    /// The `.fmu` to write.
    pub output: PathBuf,
}

/// What was written.
#[derive(Clone, Debug)]
pub struct Packed {
    pub output: PathBuf,
    /// Entry names and uncompressed sizes, in the order written.
    pub entries: Vec<(String, u64)>,
    pub header: xml::Header,
    pub binaries: Vec<Checked>,
    pub fmu_size: u64,
}

/// An FMU entry: name, contents, unix mode.
pub type Entry = (String, Vec<u8>, u32);

fn read_file(path: &Path, what: &str, hint: &str) -> Result<Vec<u8>, Error> {
    match fs::read(path) {
        Ok(b) => Ok(b),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(Error::new(format!(
            "{what} not found: {} does not exist{hint}",
            path.display()
        ))),
        Err(e) => Err(Error::new(format!(
            "cannot read {what} {}: {e}",
            path.display()
        ))),
    }
}

/// Checks that the library contains the GUID string of the model description, i.e. that it was built from the
/// same sources (the Rust side compares the GUID in fmi2Instantiate).
pub fn check_library_guid(library: &[u8], guid: &str, library_path: &Path) -> Result<(), Error> {
    let needle = guid.as_bytes();
    if needle.is_empty() || !library.windows(needle.len()).any(|w| w == needle) {
        return Err(Error::new(format!(
            "GUID mismatch: the library {} does not contain the GUID {guid} of modelDescription.xml; it was built from other sources (rebuild it)",
            library_path.display()
        )));
    }
    Ok(())
}

/// Reads and checks one platform's library.
pub fn check_binary(
    platform: Platform,
    path: &Path,
    guid: &str,
    glibc_max: Option<GlibcVersion>,
) -> Result<(Checked, Vec<u8>), Error> {
    let bytes = read_file(
        path,
        &format!("the {platform} library"),
        " (build it with `cargo run --release -p fmu-pack`, or pass --lib PATH)",
    )?;
    let req = Requirements {
        exports: &FMI2_CS_FUNCTIONS,
        glibc_max: if platform == Platform::Linux64 {
            glibc_max
        } else {
            None
        },
    };
    let checked = binary::check(platform, &bytes, &req)
        .map_err(|e| Error::new(format!("{e} ({})", path.display())))?;
    check_library_guid(&bytes, guid, path)?;
    Ok((checked, bytes))
}

/// Every regular file under `dir`, as (path relative to `dir` with '/' separators, absolute path), sorted.
fn collect_files(dir: &Path) -> Result<Vec<(String, PathBuf)>, Error> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<(String, PathBuf)>) -> Result<(), Error> {
        let entries = fs::read_dir(dir)
            .map_err(|e| Error::new(format!("cannot list {}: {e}", dir.display())))?;
        for entry in entries {
            let entry =
                entry.map_err(|e| Error::new(format!("cannot list {}: {e}", dir.display())))?;
            let path = entry.path();
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') {
                continue;
            }
            let ft = entry
                .file_type()
                .map_err(|e| Error::new(format!("cannot stat {}: {e}", path.display())))?;
            if ft.is_dir() {
                walk(base, &path, out)?;
            } else if path.is_file() {
                let rel = path
                    .strip_prefix(base)
                    .expect("below base")
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
                    .join("/");
                out.push((rel, path));
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out)?;
    out.sort();
    Ok(out)
}

/// Runs every check; on success returns the model description's header, the checked binaries and the entries of
/// the FMU.
pub fn check_inputs(inputs: &Inputs) -> Result<(xml::Header, Vec<Checked>, Vec<Entry>), Error> {
    let committed = read_file(
        &inputs.model_description,
        "modelDescription.xml",
        ": run `cargo run -p fmu-pack -- --write-model-description` to write it",
    )?;
    let committed = String::from_utf8(committed).map_err(|e| {
        Error::new(format!(
            "modelDescription.xml is not UTF-8 ({}): {e}",
            inputs.model_description.display()
        ))
    })?;
    let header = xml::validate(&committed, MODEL_IDENTIFIER, &inputs.library_guid)?;
    xml::check_up_to_date(&committed, &inputs.generated_xml)?;

    if inputs.binaries.is_empty() {
        return Err(Error::new("no binary to pack".to_string()));
    }
    let mut entries: Vec<Entry> =
        vec![("modelDescription.xml".into(), committed.into_bytes(), 0o644)];
    let mut binaries = Vec::new();
    for platform in Platform::ALL {
        let mut of_platform = inputs.binaries.iter().filter(|(p, _)| *p == platform);
        let Some((_, path)) = of_platform.next() else {
            continue;
        };
        if of_platform.next().is_some() {
            return Err(Error::new(format!("two binaries given for {platform}")));
        }
        let (checked, bytes) =
            check_binary(platform, path, header.root_attr("guid"), inputs.glibc_max)?;
        entries.push((platform.entry(MODEL_IDENTIFIER), bytes, 0o755));
        binaries.push(checked);
    }

    if !inputs.resources.is_dir() {
        return Err(Error::new(format!(
            "resources folder not found: {} does not exist (it must hold {REFERENCE_VAULT}, the reference vault data)",
            inputs.resources.display()
        )));
    }
    // Every keyframe set of vaulter.reference: the FMU reads each from its file at run time.
    for file in keyframe_files() {
        let reference = inputs.resources.join(file);
        if !reference.is_file() {
            return Err(Error::new(format!(
                "resources/{file} not found: {} does not exist; the FMU reads a keyframe set of vaulter.reference from it at run time",
                reference.display()
            )));
        }
    }
    for (rel, path) in collect_files(&inputs.resources)? {
        let bytes = read_file(&path, "a resource", "")?;
        entries.push((format!("resources/{rel}"), bytes, 0o644));
    }
    entries.push((
        "documentation/index.html".into(),
        doc::index_html(
            &model::doc_model::<polevault_fmu::PoleVault>(),
            &header,
            &binaries,
        )
        .into_bytes(),
        0o644,
    ));
    for (name, bytes, _) in &entries {
        if bytes.is_empty() {
            return Err(Error::new(format!("{name} would be empty in the FMU")));
        }
    }
    Ok((header, binaries, entries))
}

/// Writes the zip (deterministically: fixed timestamps, fixed order) and reads it back to check that every
/// entry is there with its contents.
pub fn write_zip(output: &Path, entries: &[Entry]) -> Result<u64, Error> {
    if let Some(dir) = output.parent() {
        fs::create_dir_all(dir)
            .map_err(|e| Error::new(format!("cannot create {}: {e}", dir.display())))?;
    }
    let tmp = output.with_extension("fmu.partial");
    let io_err = |e: std::io::Error| Error::new(format!("cannot write {}: {e}", tmp.display()));
    let zip_err =
        |e: zip::result::ZipError| Error::new(format!("cannot write {}: {e}", tmp.display()));
    {
        let file = fs::File::create(&tmp).map_err(io_err)?;
        let mut zip = zip::ZipWriter::new(std::io::BufWriter::new(file));
        for (name, bytes, mode) in entries {
            let options = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated)
                .last_modified_time(zip::DateTime::default())
                .unix_permissions(*mode)
                .large_file(bytes.len() as u64 >= u32::MAX as u64);
            zip.start_file(name.as_str(), options).map_err(zip_err)?;
            zip.write_all(bytes).map_err(io_err)?;
        }
        let mut w = zip.finish().map_err(zip_err)?;
        w.flush().map_err(io_err)?;
    }
    verify_zip(&tmp, entries)?;
    fs::rename(&tmp, output).map_err(|e| {
        Error::new(format!(
            "cannot move {} to {}: {e}",
            tmp.display(),
            output.display()
        ))
    })?;
    Ok(fs::metadata(output).map(|m| m.len()).unwrap_or(0))
}

/// Reads the archive back: every entry present, byte for byte, and nothing else.
pub fn verify_zip(path: &Path, entries: &[Entry]) -> Result<(), Error> {
    let err = |e: String| Error::new(format!("the written FMU {} is broken: {e}", path.display()));
    let file = fs::File::open(path).map_err(|e| err(e.to_string()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| err(e.to_string()))?;
    if zip.len() != entries.len() {
        return Err(err(format!(
            "{} entries instead of {}",
            zip.len(),
            entries.len()
        )));
    }
    for (name, bytes, _) in entries {
        let mut f = zip
            .by_name(name)
            .map_err(|e| err(format!("{name} is missing: {e}")))?;
        let mut back = Vec::with_capacity(bytes.len());
        f.read_to_end(&mut back)
            .map_err(|e| err(format!("{name}: {e}")))?;
        if &back != bytes {
            return Err(err(format!("{name} differs from its source")));
        }
    }
    Ok(())
}

/// Checks everything, then writes the FMU.
pub fn pack(inputs: &Inputs) -> Result<Packed, Error> {
    let (header, binaries, entries) = check_inputs(inputs)?;
    let fmu_size = write_zip(&inputs.output, &entries)?;
    Ok(Packed {
        output: inputs.output.clone(),
        entries: entries
            .iter()
            .map(|(n, b, _)| (n.clone(), b.len() as u64))
            .collect(),
        header,
        binaries,
        fmu_size,
    })
}

/// `--write-model-description`: writes the generated XML over the committed file (creating the folder).
pub fn write_model_description(path: &Path, generated: &str) -> Result<bool, Error> {
    xml::read(generated).map_err(|e| {
        Error::new(format!(
            "model_description_xml() produced an invalid document, not writing it: {e}"
        ))
    })?;
    if fs::read_to_string(path).ok().as_deref() == Some(generated) {
        return Ok(false);
    }
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir)
            .map_err(|e| Error::new(format!("cannot create {}: {e}", dir.display())))?;
    }
    fs::write(path, generated)
        .map_err(|e| Error::new(format!("cannot write {}: {e}", path.display())))?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testlib;
    use crate::xml::tests::{sample, GUID};

    struct Fixture {
        _dir: tempfile::TempDir,
        inputs: Inputs,
    }

    fn fixture() -> Fixture {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        let xml = sample(GUID, "PoleVault");
        fs::create_dir_all(root.join("modelDescription")).unwrap();
        fs::write(root.join("modelDescription/modelDescription.xml"), &xml).unwrap();
        fs::create_dir_all(root.join("resources")).unwrap();
        for file in keyframe_files() {
            fs::write(
                root.join("resources").join(file),
                "# reference vault\nt,x\n0,1\n",
            )
            .unwrap();
        }
        let so = testlib::elf(root, &FMI2_CS_FUNCTIONS, GUID);
        let inputs = Inputs {
            model_description: root.join("modelDescription/modelDescription.xml"),
            binaries: vec![(Platform::Linux64, so)],
            resources: root.join("resources"),
            generated_xml: xml,
            library_guid: GUID.to_string(),
            glibc_max: None,
            output: root.join("out/fmu/PoleVault.fmu"),
        };
        Fixture { _dir: dir, inputs }
    }

    fn err(inputs: &Inputs) -> String {
        let e = pack(inputs).map(|_| ()).unwrap_err().to_string();
        assert!(!inputs.output.exists(), "no FMU may be written on error");
        e
    }

    #[test]
    fn packs_every_file() {
        let f = fixture();
        fs::create_dir_all(f.inputs.resources.join("extra")).unwrap();
        fs::write(f.inputs.resources.join("extra/notes.txt"), "x").unwrap();
        let packed = pack(&f.inputs).unwrap();
        let names: Vec<&str> = packed.entries.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/PoleVault.so",
                "resources/extra/notes.txt",
                "resources/realtime_vault.csv",
                "resources/reference_vault.csv",
                "resources/retimed_vault.csv",
                "documentation/index.html"
            ]
        );
        assert_eq!(packed.binaries.len(), 1);
        let mut zip = zip::ZipArchive::new(fs::File::open(&packed.output).unwrap()).unwrap();
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .unwrap()
            .read_to_string(&mut xml)
            .unwrap();
        assert_eq!(xml, f.inputs.generated_xml);
        let so = zip.by_name("binaries/linux64/PoleVault.so").unwrap();
        assert_eq!(so.unix_mode().unwrap() & 0o777, 0o755);
        drop(so);
        let mut html = String::new();
        zip.by_name("documentation/index.html")
            .unwrap()
            .read_to_string(&mut html)
            .unwrap();
        assert!(html.contains("A pole vault &amp; more"));
        assert!(html.contains("binaries/linux64/PoleVault.so"));
        assert!(!f.inputs.output.with_extension("fmu.partial").exists());
    }

    #[test]
    fn packs_several_platforms_in_folder_order() {
        let f = fixture();
        let win = f._dir.path().join("win");
        fs::create_dir_all(&win).unwrap();
        let Some(dll) = testlib::pe(&win, &FMI2_CS_FUNCTIONS, GUID) else {
            return;
        };
        let mut i = f.inputs.clone();
        i.binaries.insert(0, (Platform::Win64, dll.clone()));
        let packed = pack(&i).unwrap();
        let names: Vec<&str> = packed.entries.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names[1..3],
            [
                "binaries/linux64/PoleVault.so",
                "binaries/win64/PoleVault.dll"
            ]
        );
        // A DLL given as the Linux binary is refused before anything is written.
        let mut i = f.inputs.clone();
        i.output = i.output.with_file_name("refused.fmu");
        i.binaries = vec![(Platform::Linux64, dll.clone())];
        let e = err(&i);
        assert!(
            e.contains("binaries/linux64") && e.contains("PE file") && e.contains("lib.dll"),
            "{e}"
        );
        let mut i = f.inputs.clone();
        i.output = i.output.with_file_name("refused.fmu");
        i.binaries.push((Platform::Linux64, dll));
        assert!(err(&i).contains("two binaries given for linux64"));
    }

    #[test]
    fn packing_is_reproducible() {
        let f = fixture();
        pack(&f.inputs).unwrap();
        let a = fs::read(&f.inputs.output).unwrap();
        pack(&f.inputs).unwrap();
        let b = fs::read(&f.inputs.output).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn missing_reference_vault_is_named() {
        let f = fixture();
        fs::remove_file(f.inputs.resources.join("realtime_vault.csv")).unwrap();
        let e = err(&f.inputs);
        assert!(e.contains("resources/realtime_vault.csv not found"), "{e}");
        fs::remove_file(f.inputs.resources.join(REFERENCE_VAULT)).unwrap();
        let e = err(&f.inputs);
        assert!(e.contains("resources/reference_vault.csv not found"), "{e}");
        for file in keyframe_files() {
            let _ = fs::remove_file(f.inputs.resources.join(file));
        }
        fs::remove_dir(&f.inputs.resources).unwrap();
        let e = err(&f.inputs);
        assert!(e.contains("resources folder not found"), "{e}");
    }

    #[test]
    fn missing_library_and_model_description_are_named() {
        let f = fixture();
        let mut i = f.inputs.clone();
        i.binaries[0].1 = i.binaries[0].1.with_file_name("nope.so");
        let e = err(&i);
        assert!(
            e.contains("the linux64 library not found") && e.contains("nope.so"),
            "{e}"
        );
        let mut i = f.inputs.clone();
        i.binaries.clear();
        assert!(err(&i).contains("no binary to pack"));
        let mut i = f.inputs.clone();
        i.model_description = i.model_description.with_file_name("gone.xml");
        let e = err(&i);
        assert!(e.contains("modelDescription.xml not found"), "{e}");
        assert!(e.contains("--write-model-description"), "{e}");
    }

    #[test]
    fn library_without_all_exports_or_above_the_glibc_ceiling_is_rejected() {
        let f = fixture();
        let lib = &f.inputs.binaries[0].1;
        let dir = f._dir.path().join("short");
        fs::create_dir_all(&dir).unwrap();
        fs::copy(testlib::elf(&dir, &FMI2_CS_FUNCTIONS[..33], GUID), lib).unwrap();
        let e = err(&f.inputs);
        assert!(
            e.contains(FMI2_CS_FUNCTIONS[33]) && e.contains("lib.so"),
            "{e}"
        );
        fs::write(lib, "not an elf").unwrap();
        let e = err(&f.inputs);
        assert!(
            e.contains("not an executable format") && e.contains("lib.so"),
            "{e}"
        );
        fs::copy(testlib::elf(&dir, &FMI2_CS_FUNCTIONS, GUID), lib).unwrap();
        let mut i = f.inputs.clone();
        i.glibc_max = Some(GlibcVersion(2, 0, 0));
        let e = err(&i);
        assert!(e.contains("but the ceiling is 2.0"), "{e}");
    }

    #[test]
    fn library_with_another_guid_is_rejected() {
        let f = fixture();
        let dir = f._dir.path().join("other");
        fs::create_dir_all(&dir).unwrap();
        fs::copy(
            testlib::elf(&dir, &FMI2_CS_FUNCTIONS, "{another-guid}"),
            &f.inputs.binaries[0].1,
        )
        .unwrap();
        let e = err(&f.inputs);
        assert!(
            e.contains("GUID mismatch") && e.contains("does not contain"),
            "{e}"
        );
    }

    #[test]
    fn guid_constant_must_match_the_xml() {
        let f = fixture();
        let mut i = f.inputs.clone();
        i.library_guid = "{different}".into();
        let e = err(&i);
        assert!(
            e.contains("GUID mismatch") && e.contains("{different}"),
            "{e}"
        );
    }

    #[test]
    fn stale_model_description_is_rejected() {
        let f = fixture();
        let mut i = f.inputs.clone();
        i.generated_xml = i
            .generated_xml
            .replace("stopTime=\"2\"", "stopTime=\"2.5\"");
        let e = err(&i);
        assert!(
            e.contains("modelDescription/modelDescription.xml is out of date: run `cargo run -p fmu-pack -- --write-model-description`"),
            "{e}"
        );
    }

    #[test]
    fn malformed_or_wrong_model_description_is_rejected() {
        let f = fixture();
        let bad = f.inputs.generated_xml.replace("</ModelVariables>", "");
        fs::write(&f.inputs.model_description, &bad).unwrap();
        let mut i = f.inputs.clone();
        i.generated_xml = bad;
        let e = err(&i);
        assert!(e.contains("not well-formed"), "{e}");

        let wrong = f
            .inputs
            .generated_xml
            .replace("modelIdentifier=\"PoleVault\"", "modelIdentifier=\"Other\"");
        fs::write(&f.inputs.model_description, &wrong).unwrap();
        let mut i = f.inputs.clone();
        i.generated_xml = wrong;
        let e = err(&i);
        assert!(e.contains("modelIdentifier=\"Other\""), "{e}");
    }

    #[test]
    fn write_model_description_creates_and_updates() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("modelDescription/modelDescription.xml");
        let xml = sample(GUID, "PoleVault");
        assert!(write_model_description(&path, &xml).unwrap());
        assert_eq!(fs::read_to_string(&path).unwrap(), xml);
        assert!(!write_model_description(&path, &xml).unwrap());
        let e = write_model_description(&path, "<broken>")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not writing"), "{e}");
        assert_eq!(fs::read_to_string(&path).unwrap(), xml);
    }

    #[test]
    fn a_corrupted_zip_is_detected() {
        let f = fixture();
        let (_, _, entries) = check_inputs(&f.inputs).unwrap();
        write_zip(&f.inputs.output, &entries).unwrap();
        let mut fewer = entries.clone();
        fewer.pop();
        let e = verify_zip(&f.inputs.output, &fewer)
            .unwrap_err()
            .to_string();
        assert!(e.contains("entries instead of"), "{e}");
        let mut changed = entries.clone();
        changed[0].1.push(b' ');
        let e = verify_zip(&f.inputs.output, &changed)
            .unwrap_err()
            .to_string();
        assert!(e.contains("differs"), "{e}");
    }
}
