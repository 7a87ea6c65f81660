//! `cargo run --release -p fmu-pack [-- OPTIONS]`: builds the release library of the host (or, with
//! `--all-platforms`, of linux64, win64 and darwin64), checks every binary and the model description, and writes
//! `target/fmu/PoleVault.fmu`.

use fmu_pack::binary::{GlibcVersion, Platform};
use fmu_pack::{build, model, pack, Error, MODEL_IDENTIFIER};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "\
usage: cargo run --release -p fmu-pack [-- OPTIONS]

Builds the release library, checks it and modelDescription/modelDescription.xml, and writes
target/fmu/PoleVault.fmu containing modelDescription.xml, binaries/<platform>/PoleVault.<so|dll|dylib>,
resources/ and documentation/index.html.

By default only the host library is built (cargo build --release --lib -p polevault-fmu) and packed as
binaries/linux64/PoleVault.so; its glibc requirement is reported, not enforced.

options:
  --all-platforms              build and pack linux64 (x86_64-unknown-linux-gnu.2.17 with cargo-zigbuild,
                               checked against glibc 2.17), win64 (x86_64-pc-windows-gnu, linked by mingw-w64)
                               and darwin64 (universal2-apple-darwin with cargo-zigbuild: x86-64 + arm64, each
                               linked by rust-lld against ziglang's libSystem stub); installs what is missing:
                               rustup targets, ziglang into .venv, cargo-zigbuild
  --lib PATH                   use this linux64 library instead of building it
  --binary PLATFORM=PATH       pack this prebuilt library for PLATFORM (linux64, win64, darwin64); repeatable,
                               nothing is built when given
  --glibc-max VERSION          linux64: fail if the library needs a glibc symbol version above VERSION
                               (default: 2.17 with --all-platforms, not enforced otherwise)
  --out PATH                   write the FMU here (default: <target dir>/fmu/PoleVault.fmu)
  --root DIR                   the workspace root (default: the one fmu-pack was built in)
  --resources DIR              the resources folder (default: <root>/resources)
  --write-model-description    write modelDescription/modelDescription.xml from the Rust variable table and exit
  -h, --help                   this text";

#[derive(Debug, Default)]
struct Args {
    all_platforms: bool,
    lib: Option<PathBuf>,
    binaries: Vec<(Platform, PathBuf)>,
    glibc_max: Option<GlibcVersion>,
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
        let mut value = |name: &str| -> Result<String, Error> {
            inline
                .clone()
                .or_else(|| it.next())
                .ok_or_else(|| Error::new(format!("{name} needs a value\n\n{USAGE}")))
        };
        match key.as_str() {
            "--all-platforms" => a.all_platforms = true,
            "--lib" => a.lib = Some(value("--lib")?.into()),
            "--binary" => {
                let v = value("--binary")?;
                let (platform, path) = v.split_once('=').ok_or_else(|| {
                    Error::new(format!("--binary needs PLATFORM=PATH, got {v:?}"))
                })?;
                let platform = Platform::from_folder(platform).ok_or_else(|| {
                    Error::new(format!(
                        "--binary: unknown platform {platform:?} (linux64, win64 or darwin64)"
                    ))
                })?;
                a.binaries.push((platform, path.into()));
            }
            "--glibc-max" => {
                let v = value("--glibc-max")?;
                a.glibc_max = Some(GlibcVersion::parse(&v).ok_or_else(|| {
                    Error::new(format!("--glibc-max: {v:?} is not a version like 2.17"))
                })?);
            }
            "--out" => a.out = Some(value("--out")?.into()),
            "--root" => a.root = Some(value("--root")?.into()),
            "--resources" => a.resources = Some(value("--resources")?.into()),
            "--write-model-description" => a.write_model_description = true,
            "-h" | "--help" => a.help = true,
            other => return Err(Error::new(format!("unknown argument {other:?}\n\n{USAGE}"))),
        }
    }
    let given = [a.all_platforms, a.lib.is_some(), !a.binaries.is_empty()];
    if given.iter().filter(|g| **g).count() > 1 {
        return Err(Error::new(
            "--all-platforms, --lib and --binary exclude each other".to_string(),
        ));
    }
    Ok(a)
}

fn default_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-pack lives in the workspace")
        .to_path_buf()
}

fn run(args: Args) -> Result<(), Error> {
    let root = args.root.clone().unwrap_or_else(default_root);
    let md_path = root.join("modelDescription/modelDescription.xml");
    let generated = model::model_description_xml();
    if args.write_model_description {
        let changed = pack::write_model_description(&md_path, &generated)?;
        println!(
            "fmu-pack: {} {}",
            if changed { "wrote" } else { "unchanged:" },
            md_path.display()
        );
        return Ok(());
    }
    let started = std::time::Instant::now();
    let (binaries, glibc_max) = if args.all_platforms {
        let tools = build::ensure_cross_tools(&root)?;
        let libs = build::cross_libraries(&root, &tools, &build::POLEVAULT)?;
        (libs, Some(args.glibc_max.unwrap_or(build::GLIBC_CEILING)))
    } else if !args.binaries.is_empty() {
        (args.binaries, args.glibc_max)
    } else {
        let lib = match args.lib {
            Some(p) => p,
            None => build::host_library(&root)?,
        };
        (vec![(Platform::Linux64, lib)], args.glibc_max)
    };
    let built = started.elapsed();
    let inputs = pack::Inputs {
        model_description: md_path,
        binaries,
        resources: args.resources.unwrap_or_else(|| root.join("resources")),
        generated_xml: generated,
        library_guid: model::GUID.to_string(),
        glibc_max,
        output: args.out.unwrap_or_else(|| {
            build::target_dir(&root)
                .join("fmu")
                .join(format!("{MODEL_IDENTIFIER}.fmu"))
        }),
    };
    let packed = pack::pack(&inputs)?;
    println!(
        "fmu-pack: wrote {} ({} bytes, {} variables, GUID {}; build {:.1} s)",
        packed.output.display(),
        packed.fmu_size,
        packed.header.variables,
        packed.header.root_attr("guid"),
        built.as_secs_f64()
    );
    for b in &packed.binaries {
        println!("  {:<9} {}", b.platform.folder(), b.summary());
        if let (Some(g), None) = (&b.glibc, glibc_max) {
            if let Some(v) = g.max().filter(|v| *v > build::GLIBC_CEILING) {
                println!(
                    "  {:<9} note: glibc {v} or newer needed ({}); --all-platforms builds for glibc {}",
                    "",
                    g.symbols.get(&v).map(|s| s.join(", ")).unwrap_or_default(),
                    build::GLIBC_CEILING
                );
            }
        }
    }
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
    fn parses_platform_options() {
        let a = args(&[
            "--binary",
            "win64=a.dll",
            "--binary=darwin64=b.dylib",
            "--glibc-max",
            "2.17",
        ])
        .unwrap();
        assert_eq!(
            a.binaries,
            [
                (Platform::Win64, "a.dll".into()),
                (Platform::Darwin64, "b.dylib".into())
            ]
        );
        assert_eq!(a.glibc_max, Some(GlibcVersion(2, 17, 0)));
        assert!(args(&["--all-platforms"]).unwrap().all_platforms);
        assert!(args(&["--binary", "win32=a.dll"])
            .unwrap_err()
            .to_string()
            .contains("unknown platform"));
        assert!(args(&["--glibc-max", "new"])
            .unwrap_err()
            .to_string()
            .contains("not a version"));
        assert!(args(&["--all-platforms", "--lib", "x.so"])
            .unwrap_err()
            .to_string()
            .contains("exclude"));
    }

    #[test]
    fn the_committed_model_description_is_up_to_date() {
        let path = default_root().join("modelDescription/modelDescription.xml");
        let committed = std::fs::read_to_string(&path).unwrap();
        fmu_pack::xml::check_up_to_date(&committed, &model::model_description_xml()).unwrap();
        fmu_pack::xml::validate(&committed, MODEL_IDENTIFIER, model::GUID).unwrap();
    }
}
