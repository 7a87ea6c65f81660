//! `cargo run --release -p fmu-pack [-- OPTIONS]`: builds the release library (unless `--lib PATH`), checks it and
//! the model description, and writes `target/fmu/PoleVault.fmu`.

use fmu_pack::{pack, Error, MODEL_IDENTIFIER};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

const USAGE: &str = "\
usage: cargo run --release -p fmu-pack [-- OPTIONS]

Builds the release library (cargo build --release --lib -p polevault), checks it and
modelDescription/modelDescription.xml, and writes target/fmu/PoleVault.fmu containing
modelDescription.xml, binaries/linux64/PoleVault.so, resources/ and documentation/index.html.

options:
  --lib PATH                   use this libpolevault.so instead of building it
  --out PATH                   write the FMU here (default: <target dir>/fmu/PoleVault.fmu)
  --root DIR                   the workspace root (default: the one fmu-pack was built in)
  --resources DIR              the resources folder (default: <root>/resources)
  --write-model-description    write modelDescription/modelDescription.xml from the Rust variable table and exit
  -h, --help                   this text";

#[derive(Debug, Default)]
struct Args {
    lib: Option<PathBuf>,
    out: Option<PathBuf>,
    root: Option<PathBuf>,
    resources: Option<PathBuf>,
    write_model_description: bool,
    help: bool,
}

fn parse_args(mut it: impl Iterator<Item = String>) -> Result<Args, Error> {
    let mut a = Args::default();
    while let Some(arg) = it.next() {
        let (key, inline) = match arg.split_once('=') {
            Some((k, v)) if k.starts_with("--") => (k.to_string(), Some(v.to_string())),
            _ => (arg.clone(), None),
        };
        let mut value = |name: &str| -> Result<PathBuf, Error> {
            inline
                .clone()
                .or_else(|| it.next())
                .map(PathBuf::from)
                .ok_or_else(|| Error::new(format!("{name} needs a value\n\n{USAGE}")))
        };
        match key.as_str() {
            "--lib" => a.lib = Some(value("--lib")?),
            "--out" => a.out = Some(value("--out")?),
            "--root" => a.root = Some(value("--root")?),
            "--resources" => a.resources = Some(value("--resources")?),
            "--write-model-description" => a.write_model_description = true,
            "-h" | "--help" => a.help = true,
            other => return Err(Error::new(format!("unknown argument {other:?}\n\n{USAGE}"))),
        }
    }
    Ok(a)
}

fn default_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-pack lives in the workspace")
        .to_path_buf()
}

fn target_dir(root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => {
            let d = PathBuf::from(d);
            if d.is_absolute() {
                d
            } else {
                root.join(d)
            }
        }
        _ => root.join("target"),
    }
}

/// Runs `cargo build --release --lib -p polevault` and returns the path of the cdylib that cargo reports.
fn build_library(root: &Path) -> Result<PathBuf, Error> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    eprintln!("fmu-pack: cargo build --release --lib -p polevault");
    let output = Command::new(&cargo)
        .args([
            "build",
            "--release",
            "--lib",
            "-p",
            "polevault",
            "--message-format=json-render-diagnostics",
        ])
        .current_dir(root)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| Error::new(format!("cannot run {cargo}: {e}")))?;
    if !output.status.success() {
        return Err(Error::new(format!(
            "cargo build --release --lib -p polevault failed ({})",
            output.status
        )));
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let wanted = "libpolevault.so\"";
    for line in stdout.lines().filter(|l| l.contains("compiler-artifact")) {
        if let Some(end) = line.find(wanted) {
            if let Some(start) = line[..end].rfind('"') {
                let path = PathBuf::from(&line[start + 1..end + wanted.len() - 1]);
                if path.is_file() {
                    return Ok(path);
                }
            }
        }
    }
    let fallback = target_dir(root).join("release/libpolevault.so");
    if fallback.is_file() {
        Ok(fallback)
    } else {
        Err(Error::new(format!(
            "cargo built polevault but reported no libpolevault.so, and {} does not exist (is crate-type cdylib set?)",
            fallback.display()
        )))
    }
}

fn run(args: Args) -> Result<(), Error> {
    let root = args.root.clone().unwrap_or_else(default_root);
    let md_path = root.join("modelDescription/modelDescription.xml");
    let generated = polevault::fmi::model_description_xml();
    if args.write_model_description {
        let changed = pack::write_model_description(&md_path, &generated)?;
        println!(
            "fmu-pack: {} {}",
            if changed { "wrote" } else { "unchanged:" },
            md_path.display()
        );
        return Ok(());
    }
    let library = match args.lib {
        Some(p) => p,
        None => build_library(&root)?,
    };
    let inputs = pack::Inputs {
        model_description: md_path,
        library,
        resources: args.resources.unwrap_or_else(|| root.join("resources")),
        generated_xml: generated,
        library_guid: polevault::fmi::GUID.to_string(),
        output: args.out.unwrap_or_else(|| {
            target_dir(&root)
                .join("fmu")
                .join(format!("{MODEL_IDENTIFIER}.fmu"))
        }),
    };
    let packed = pack::pack(&inputs)?;
    println!(
        "fmu-pack: wrote {} ({} bytes, {} variables, GUID {})",
        packed.output.display(),
        packed.fmu_size,
        packed.model_description.variables.len(),
        packed.model_description.guid
    );
    for (name, size) in &packed.entries {
        println!("  {size:>10}  {name}");
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("fmu-pack: error: {e}");
            return ExitCode::from(2);
        }
    };
    if args.help {
        println!("{USAGE}");
        return ExitCode::SUCCESS;
    }
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-pack: error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(v: &[&str]) -> Result<Args, Error> {
        parse_args(v.iter().map(|s| s.to_string()))
    }

    #[test]
    fn parses_options() {
        let a = args(&["--lib", "x.so", "--out=y.fmu", "--write-model-description"]).unwrap();
        assert_eq!(a.lib.as_deref(), Some(Path::new("x.so")));
        assert_eq!(a.out.as_deref(), Some(Path::new("y.fmu")));
        assert!(a.write_model_description);
        assert!(args(&["--lib"])
            .unwrap_err()
            .to_string()
            .contains("--lib needs a value"));
        assert!(args(&["--bogus"])
            .unwrap_err()
            .to_string()
            .contains("unknown argument"));
    }

    #[test]
    fn the_generated_model_description_passes_the_checks() {
        let xml = polevault::fmi::model_description_xml();
        let md = fmu_pack::md::parse(&xml).unwrap();
        fmu_pack::md::check(&md, MODEL_IDENTIFIER, polevault::fmi::GUID).unwrap();
    }

    #[test]
    fn the_committed_model_description_is_up_to_date() {
        let path = default_root().join("modelDescription/modelDescription.xml");
        let committed = std::fs::read_to_string(&path).unwrap();
        fmu_pack::md::check_up_to_date(&committed, &polevault::fmi::model_description_xml())
            .unwrap();
    }
}
