//! Building the libraries: the host build (`cargo build --release --lib -p polevault`, the default, fast and
//! without extra tools) and the cross builds of `--all-platforms` with cargo-zigbuild, which also installs what
//! they need (rustup targets, ziglang into the project's `.venv`, cargo-zigbuild) and says clearly what is missing
//! when it cannot.

use crate::binary::{GlibcVersion, Platform};
use crate::Error;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The Rust target of each platform; linux64 carries the glibc baseline in its name (cargo-zigbuild's syntax).
pub fn zigbuild_target(p: Platform) -> &'static str {
    match p {
        Platform::Linux64 => "x86_64-unknown-linux-gnu.2.17",
        Platform::Win64 => "x86_64-pc-windows-gnu",
        Platform::Darwin64 => "universal2-apple-darwin",
    }
}

/// The rustup targets the cross builds need (`universal2-apple-darwin` is both macOS targets, merged by
/// cargo-zigbuild).
pub const RUSTUP_TARGETS: [&str; 4] = [
    "x86_64-unknown-linux-gnu",
    "x86_64-pc-windows-gnu",
    "x86_64-apple-darwin",
    "aarch64-apple-darwin",
];

/// The glibc ceiling that the linux64 build of `--all-platforms` is checked against.
pub const GLIBC_CEILING: GlibcVersion = GlibcVersion::BASELINE;

/// Pinned tool versions, so that a fresh machine builds what was tested.
pub const ZIGLANG_VERSION: &str = "0.17.1";
pub const CARGO_ZIGBUILD_VERSION: &str = "0.25.0";

/// Where cargo puts its output.
pub fn target_dir(root: &Path) -> PathBuf {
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

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string())
}

/// Runs `cmd` with inherited output; the error names the command and what to do.
fn run(cmd: &mut Command, what: &str, hint: &str) -> Result<(), Error> {
    eprintln!("fmu-pack: {what}");
    let status = cmd
        .stdin(Stdio::null())
        .status()
        .map_err(|e| Error::new(format!("{what}: cannot start it: {e}{hint}")))?;
    if status.success() {
        Ok(())
    } else {
        Err(Error::new(format!("{what} failed ({status}){hint}")))
    }
}

fn output(cmd: &mut Command) -> Option<String> {
    let o = cmd
        .stdin(Stdio::null())
        .stderr(Stdio::null())
        .output()
        .ok()?;
    o.status
        .success()
        .then(|| String::from_utf8_lossy(&o.stdout).into_owned())
}

/// Runs `cargo build --release --lib -p polevault` and returns the path of the cdylib that cargo reports.
pub fn host_library(root: &Path) -> Result<PathBuf, Error> {
    let cargo = cargo();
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

/// The tools of the cross builds, found or installed.
#[derive(Clone, Debug)]
pub struct CrossTools {
    /// The project's virtualenv, whose python has ziglang.
    pub venv: PathBuf,
}

const NETWORK_HINT: &str = "\n  (it needs the package registries: crates.io for cargo-zigbuild, PyPI for ziglang, and the Rust \
                            distribution server for rustup targets; install the missing piece by hand and run again)";

/// Makes sure the rustup targets, ziglang in `<root>/.venv` and cargo-zigbuild are there, installing each that is
/// missing; errors name the missing piece and the command that installs it.
pub fn ensure_cross_tools(root: &Path) -> Result<CrossTools, Error> {
    // rustup targets
    let installed = output(Command::new("rustup").args(["target", "list", "--installed"]))
        .ok_or_else(|| {
            Error::new(
                "rustup not found: the cross builds need rustup to add the Rust standard library of each target \
                 (https://rustup.rs), or install the targets another way"
                    .to_string(),
            )
        })?;
    let missing: Vec<&str> = RUSTUP_TARGETS
        .iter()
        .copied()
        .filter(|t| !installed.lines().any(|l| l.trim() == *t))
        .collect();
    if !missing.is_empty() {
        run(
            Command::new("rustup")
                .args(["target", "add"])
                .args(&missing),
            &format!("rustup target add {}", missing.join(" ")),
            NETWORK_HINT,
        )?;
    }

    // ziglang in the project's virtualenv (scripts/venv.sh creates it from requirements.txt)
    let venv = std::env::var_os("POLEVAULT_VENV")
        .map(PathBuf::from)
        .map(|v| if v.is_absolute() { v } else { root.join(v) })
        .unwrap_or_else(|| root.join(".venv"));
    let python = venv.join("bin/python");
    if !python.is_file() {
        run(
            Command::new("bash")
                .args(["-c", "source scripts/venv.sh"])
                .env("POLEVAULT_VENV", &venv)
                .current_dir(root),
            &format!("creating the virtualenv {} (scripts/venv.sh)", venv.display()),
            "\n  (scripts/venv.sh needs python3 with venv; on Debian/Ubuntu: apt-get install python3-venv)",
        )?;
    }
    if output(Command::new(&python).args(["-m", "ziglang", "version"])).is_none() {
        run(
            Command::new(&python).args([
                "-m",
                "pip",
                "install",
                "--disable-pip-version-check",
                "-q",
                &format!("ziglang=={ZIGLANG_VERSION}"),
            ]),
            &format!(
                "{} -m pip install ziglang=={ZIGLANG_VERSION}",
                python.display()
            ),
            NETWORK_HINT,
        )?;
    }
    let zig =
        output(Command::new(&python).args(["-m", "ziglang", "version"])).ok_or_else(|| {
            Error::new(format!(
                "{} -m ziglang version fails after installing ziglang",
                python.display()
            ))
        })?;
    eprintln!(
        "fmu-pack: zig {} (python -m ziglang in {})",
        zig.trim(),
        venv.display()
    );

    // mingw-w64, the linker of win64 (a Debian package, not installed by fmu-pack)
    if output(Command::new(MINGW_GCC).arg("--version")).is_none() {
        return Err(Error::new(format!(
            "{MINGW_GCC} not found: win64 is linked by mingw-w64 (on Debian/Ubuntu: apt-get install -y \
             gcc-mingw-w64-x86-64)"
        )));
    }

    // cargo-zigbuild
    if output(Command::new("cargo-zigbuild").arg("--version")).is_none() {
        run(
            Command::new(cargo()).args([
                "install",
                "cargo-zigbuild",
                "--locked",
                "--version",
                CARGO_ZIGBUILD_VERSION,
            ]),
            &format!("cargo install cargo-zigbuild --locked --version {CARGO_ZIGBUILD_VERSION}"),
            NETWORK_HINT,
        )?;
    }
    Ok(CrossTools { venv })
}

/// Where cargo-zigbuild leaves the library of `p`.
pub fn cross_library_path(root: &Path, p: Platform) -> PathBuf {
    let target = zigbuild_target(p);
    let dir = target_dir(root)
        .join(target.split(".2.").next().unwrap_or(target))
        .join("release");
    dir.join(match p {
        Platform::Linux64 => "libpolevault.so",
        Platform::Win64 => "polevault.dll",
        Platform::Darwin64 => "libpolevault.dylib",
    })
}

/// Which platforms cargo-zigbuild links. win64 is linked by mingw-w64's gcc, rustc's default linker for
/// `x86_64-pc-windows-gnu`: zig's linker ignores the export list that rustc hands it and exports every global
/// symbol of the DLL (1920 of them, Rust internals included; the export check refuses that DLL).
pub fn linked_by_zig(p: Platform) -> bool {
    p != Platform::Win64
}

/// The linker of win64.
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

/// Builds the library of every platform: cargo-zigbuild for linux64 and darwin64 (one invocation), cargo with
/// mingw-w64 for win64.
pub fn cross_libraries(root: &Path, tools: &CrossTools) -> Result<Vec<(Platform, PathBuf)>, Error> {
    let bin = tools.venv.join("bin");
    let path = std::env::join_paths(std::iter::once(bin.clone()).chain(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    )))
    .map_err(|e| Error::new(format!("cannot put {} on PATH: {e}", bin.display())))?;
    let mut cmd = Command::new(cargo());
    cmd.args(["zigbuild", "--release", "--lib", "-p", "polevault"]);
    let zig_targets: Vec<&str> = Platform::ALL
        .iter()
        .filter(|p| linked_by_zig(**p))
        .map(|p| zigbuild_target(*p))
        .collect();
    for t in &zig_targets {
        cmd.args(["--target", t]);
    }
    cmd.current_dir(root)
        .env("PATH", path)
        .env("VIRTUAL_ENV", &tools.venv);
    run(
        &mut cmd,
        &format!(
            "cargo zigbuild --release --lib -p polevault --target {}",
            zig_targets.join(" --target ")
        ),
        "",
    )?;
    let win = zigbuild_target(Platform::Win64);
    run(
        Command::new(cargo())
            .args([
                "build",
                "--release",
                "--lib",
                "-p",
                "polevault",
                "--target",
                win,
            ])
            .current_dir(root),
        &format!("cargo build --release --lib -p polevault --target {win} (linked by {MINGW_GCC})"),
        "",
    )?;
    Platform::ALL
        .iter()
        .map(|p| {
            let lib = cross_library_path(root, *p);
            if lib.is_file() {
                Ok((*p, lib))
            } else {
                Err(Error::new(format!(
                    "cargo zigbuild succeeded but {} does not exist",
                    lib.display()
                )))
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_paths() {
        let root = Path::new("/r");
        let t = target_dir(root);
        assert_eq!(
            cross_library_path(root, Platform::Linux64),
            t.join("x86_64-unknown-linux-gnu/release/libpolevault.so")
        );
        assert_eq!(
            cross_library_path(root, Platform::Win64),
            t.join("x86_64-pc-windows-gnu/release/polevault.dll")
        );
        assert_eq!(
            cross_library_path(root, Platform::Darwin64),
            t.join("universal2-apple-darwin/release/libpolevault.dylib")
        );
        assert_eq!(GLIBC_CEILING.to_string(), "2.17");
    }
}
