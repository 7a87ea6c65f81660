//! `cargo run --release -p fmu-pack --bin pack-vaulter`: builds Vaulter.fmu's library on its own
//! (`cargo build --release --lib -p vaulter-fmu`), checks it and `vaulter/modelDescription/` like
//! PoleVault's, and writes `<target dir>/fmu/Vaulter.fmu` (modelDescription.xml, binaries/linux64/Vaulter.so,
//! resources/ with the keyframe files of every vaulter.reference set). With `--all-platforms`, as PoleVault.fmu's `--all-platforms`: linux64 for glibc
//! 2.17, win64 and darwin64 (`binaries/<platform>/Vaulter.{so,dll,dylib}`), each checked the same way.
//! documentation/index.html is generated from Vaulter's table as PoleVault's is from its.
//!
//! Kept apart from `main.rs` on purpose: the one place where fmu-pack knows Vaulter.fmu.

use fmu_pack::binary::Platform;
use fmu_pack::{build, pack, xml, Error};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-pack lives in the workspace")
        .to_path_buf()
}

/// `cargo build --release --lib -p vaulter-fmu`, and the path of libvaulter_fmu.so it reports.
fn library(root: &Path) -> Result<PathBuf, Error> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    eprintln!("pack-vaulter: cargo build --release --lib -p vaulter-fmu");
    let out = Command::new(&cargo)
        .args([
            "build",
            "--release",
            "--lib",
            "-p",
            "vaulter-fmu",
            "--message-format=json-render-diagnostics",
        ])
        .current_dir(root)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| Error::new(format!("cannot run {cargo}: {e}")))?;
    if !out.status.success() {
        return Err(Error::new(format!(
            "cargo build --release --lib -p vaulter-fmu failed ({})",
            out.status
        )));
    }
    let wanted = "libvaulter_fmu.so\"";
    for line in String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.contains("compiler-artifact"))
    {
        if let Some(end) = line.find(wanted) {
            if let Some(start) = line[..end].rfind('"') {
                let p = PathBuf::from(&line[start + 1..end + wanted.len() - 1]);
                if p.is_file() {
                    return Ok(p);
                }
            }
        }
    }
    let fallback = build::target_dir(root).join("release/libvaulter_fmu.so");
    fallback.is_file().then_some(fallback).ok_or_else(|| {
        Error::new("cargo built vaulter-fmu but reported no libvaulter_fmu.so".into())
    })
}

/// Vaulter.fmu's library for the cross builds of `--all-platforms`.
const VAULTER: build::FmuCrate<'static> = build::FmuCrate {
    package: "vaulter-fmu",
    lib_name: "vaulter_fmu",
    model_identifier: vaulter::MODEL_IDENTIFIER,
};

fn run() -> Result<(), Error> {
    let root = root();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (libs, glibc_max) = match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["--lib", path] => (vec![(Platform::Linux64, PathBuf::from(path))], None),
        ["--all-platforms"] => {
            let tools = build::ensure_cross_tools(&root)?;
            (
                build::cross_libraries(&root, &tools, &VAULTER)?,
                Some(build::GLIBC_CEILING),
            )
        }
        [] => (vec![(Platform::Linux64, library(&root)?)], None),
        _ => {
            return Err(Error::new(format!(
                "unknown arguments {args:?} (--lib PATH, or --all-platforms: linux64 for glibc 2.17, win64 and \
                 darwin64 as for PoleVault.fmu)"
            )))
        }
    };
    let md_path = root.join("vaulter/modelDescription/modelDescription.xml");
    let committed = std::fs::read_to_string(&md_path)
        .map_err(|e| Error::new(format!("cannot read {}: {e}", md_path.display())))?;
    if committed != vaulter::model_description_xml() {
        return Err(Error::new(format!(
            "{} differs from the Vaulter table; regenerate it: VAULTER_WRITE_MODEL_DESCRIPTION=1 cargo test -p vaulter --lib committed",
            md_path.display()
        )));
    }
    let header = xml::validate(&committed, vaulter::MODEL_IDENTIFIER, vaulter::GUID)?;
    let mut checked = Vec::new();
    let mut entries: Vec<pack::Entry> =
        vec![("modelDescription.xml".into(), committed.into_bytes(), 0o644)];
    for (platform, lib) in &libs {
        let (c, bytes) = pack::check_binary(*platform, lib, vaulter::GUID, glibc_max)?;
        entries.push((platform.entry(vaulter::MODEL_IDENTIFIER), bytes, 0o755));
        checked.push(c);
    }
    // Every keyframe set of vaulter.reference: Vaulter.fmu reads each from its file at run time.
    for file in pack::keyframe_files() {
        let reference = root.join("resources").join(file);
        let csv = std::fs::read(&reference)
            .map_err(|e| Error::new(format!("cannot read {}: {e}", reference.display())))?;
        entries.push((format!("resources/{file}"), csv, 0o644));
    }
    entries.push((
        "documentation/index.html".into(),
        fmu_pack::doc::index_html(
            &fmu_pack::model::doc_model::<vaulter::Vaulter>(),
            &header,
            &checked,
        )
        .into_bytes(),
        0o644,
    ));
    let dir = build::target_dir(&root).join("fmu");
    std::fs::create_dir_all(&dir)
        .map_err(|e| Error::new(format!("cannot create {}: {e}", dir.display())))?;
    let out = dir.join(format!("{}.fmu", vaulter::MODEL_IDENTIFIER));
    let size = pack::write_zip(&out, &entries)?;
    pack::verify_zip(&out, &entries)?;
    println!(
        "pack-vaulter: wrote {} ({size} bytes, {} variables, GUID {})",
        out.display(),
        header.variables,
        header.root_attr("guid"),
    );
    for c in &checked {
        println!("  {:<9} {}", c.platform.folder(), c.summary());
    }
    for (name, data, _) in &entries {
        println!("  {:>10}  {name}", data.len());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("pack-vaulter: error: {e}");
            ExitCode::FAILURE
        }
    }
}
