//! Building the libraries: the host build (`cargo build --release --lib -p polevault-fmu`, the default, fast and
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

/// Runs `cargo build --release --lib -p polevault-fmu` and returns the path of the cdylib that cargo reports.
pub fn host_library(root: &Path) -> Result<PathBuf, Error> {
    let cargo = cargo();
    eprintln!("fmu-pack: cargo build --release --lib -p polevault-fmu");
    let output = Command::new(&cargo)
        .args([
            "build",
            "--release",
            "--lib",
            "-p",
            "polevault-fmu",
            "--message-format=json-render-diagnostics",
        ])
        .current_dir(root)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| Error::new(format!("cannot run {cargo}: {e}")))?;
    if !output.status.success() {
        return Err(Error::new(format!(
            "cargo build --release --lib -p polevault-fmu failed ({})",
            output.status
        )));
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let wanted = "libpolevault_fmu.so\"";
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
    let fallback = target_dir(root).join("release/libpolevault_fmu.so");
    if fallback.is_file() {
        Ok(fallback)
    } else {
        Err(Error::new(format!(
            "cargo built polevault-fmu but reported no libpolevault_fmu.so, and {} does not exist (is crate-type cdylib set?)",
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

/// One prerequisite of `--all-platforms` that is not on the machine.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MissingPrerequisite {
    /// What is missing and what it is for.
    pub what: String,
    /// The command (or page) that installs it.
    pub install: String,
    /// fmu-pack installs it itself (rustup targets, ziglang, cargo-zigbuild) once the others are there.
    pub installed_by_fmu_pack: bool,
}

/// What the cross builds need, as found on the machine by [`check_cross_prerequisites`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CrossProbe {
    /// The output of `rustup target list --installed`; `None` without rustup.
    pub rustup_targets: Option<String>,
    /// mingw-w64's `x86_64-w64-mingw32-gcc`, the linker of win64.
    pub mingw_gcc: bool,
    /// rust-lld of the toolchain, the linker of darwin64.
    pub rust_lld: bool,
    /// The project's virtualenv has a python.
    pub venv_python: bool,
    /// `python3 -m venv` can create it (only asked when it is missing).
    pub python3_venv: bool,
    /// ziglang is installed in the virtualenv.
    pub ziglang: bool,
    /// `cargo-zigbuild` runs.
    pub cargo_zigbuild: bool,
}

impl CrossProbe {
    /// Everything that is missing, in the order the cross builds need it.
    pub fn missing(&self) -> Vec<MissingPrerequisite> {
        let item = |what: String, install: String, by_us: bool| MissingPrerequisite {
            what,
            install,
            installed_by_fmu_pack: by_us,
        };
        let mut m = Vec::new();
        match &self.rustup_targets {
            None => m.push(item(
                "rustup (adds the Rust standard library of each target)".into(),
                "install Rust with rustup: https://rustup.rs".into(),
                false,
            )),
            Some(installed) => {
                let absent: Vec<&str> = RUSTUP_TARGETS
                    .iter()
                    .copied()
                    .filter(|t| !installed.lines().any(|l| l.trim() == *t))
                    .collect();
                if !absent.is_empty() {
                    m.push(item(
                        format!("the rustup targets {}", absent.join(", ")),
                        format!("rustup target add {}", absent.join(" ")),
                        true,
                    ));
                }
            }
        }
        if !self.mingw_gcc {
            m.push(item(
                format!("{MINGW_GCC} (mingw-w64, the linker of win64)"),
                "apt-get install -y gcc-mingw-w64-x86-64 (Debian/Ubuntu; Fedora: dnf install mingw64-gcc)"
                    .into(),
                false,
            ));
        }
        if !self.rust_lld {
            m.push(item(
                "rust-lld (the linker of darwin64, shipped with rustup's toolchains)".into(),
                "install Rust with rustup: https://rustup.rs".into(),
                false,
            ));
        }
        if !self.venv_python && !self.python3_venv {
            m.push(item(
                "python3 with venv (for the project's .venv, which holds ziglang)".into(),
                "apt-get install -y python3-venv (Debian/Ubuntu)".into(),
                false,
            ));
        }
        if !self.ziglang {
            m.push(item(
                format!("zig (ziglang {ZIGLANG_VERSION} in the project's .venv, cargo-zigbuild's linker)"),
                format!(".venv/bin/python -m pip install ziglang=={ZIGLANG_VERSION}"),
                true,
            ));
        }
        if !self.cargo_zigbuild {
            m.push(item(
                format!("cargo-zigbuild {CARGO_ZIGBUILD_VERSION} (builds linux64 for glibc 2.17 and darwin64)"),
                format!("cargo install cargo-zigbuild --locked --version {CARGO_ZIGBUILD_VERSION}"),
                true,
            ));
        }
        m
    }

    /// The error of `--all-platforms` when something that fmu-pack cannot install is missing: it names every
    /// missing piece and how to install it. `None` when fmu-pack can go on (installing the rest itself).
    pub fn error(&self) -> Option<Error> {
        let missing = self.missing();
        if missing.iter().all(|m| m.installed_by_fmu_pack) {
            return None;
        }
        let line = |m: &MissingPrerequisite| format!("\n  - {}: {}", m.what, m.install);
        let mut msg = String::from(
            "--all-platforms needs tools that are not installed (nothing was built or installed):",
        );
        for m in missing.iter().filter(|m| !m.installed_by_fmu_pack) {
            msg.push_str(&line(m));
        }
        if missing.iter().any(|m| m.installed_by_fmu_pack) {
            msg.push_str("\n  fmu-pack then installs these itself (or install them by hand):");
            for m in missing.iter().filter(|m| m.installed_by_fmu_pack) {
                msg.push_str(&line(m));
            }
        }
        Some(Error::new(msg))
    }
}

/// The prerequisites of `--all-platforms`, checked before anything is compiled or installed: fails at once,
/// naming every missing tool and how to install it, when one that fmu-pack does not install itself (mingw-w64,
/// rustup, rust-lld, python3's venv) is missing; otherwise says what it is about to install. wine is not needed
/// here (the Windows binary is run under wine by `tests/python/test_platforms.py`, not by fmu-pack).
pub fn check_cross_prerequisites(root: &Path) -> Result<(), Error> {
    let venv_python = venv_dir(root).join("bin/python");
    let has_venv = venv_python.is_file();
    let probe = CrossProbe {
        rustup_targets: output(Command::new("rustup").args(["target", "list", "--installed"])),
        mingw_gcc: output(Command::new(MINGW_GCC).arg("--version")).is_some(),
        rust_lld: rust_lld().is_ok(),
        venv_python: has_venv,
        python3_venv: has_venv
            || output(Command::new("python3").args(["-c", "import venv, ensurepip"])).is_some(),
        ziglang: has_venv
            && output(Command::new(&venv_python).args(["-m", "ziglang", "version"])).is_some(),
        cargo_zigbuild: output(Command::new("cargo-zigbuild").arg("--version")).is_some(),
    };
    if let Some(e) = probe.error() {
        return Err(e);
    }
    for m in probe.missing() {
        eprintln!(
            "fmu-pack: missing {}: installing it ({})",
            m.what, m.install
        );
    }
    Ok(())
}

/// The project's virtualenv: `$POLEVAULT_VENV` or `<root>/.venv`.
fn venv_dir(root: &Path) -> PathBuf {
    std::env::var_os("POLEVAULT_VENV")
        .map(PathBuf::from)
        .map(|v| if v.is_absolute() { v } else { root.join(v) })
        .unwrap_or_else(|| root.join(".venv"))
}

/// Makes sure the rustup targets, ziglang in `<root>/.venv` and cargo-zigbuild are there, installing each that is
/// missing; errors name the missing piece and the command that installs it. [`check_cross_prerequisites`] runs
/// first, so a missing tool that fmu-pack cannot install stops it before anything is installed or compiled.
pub fn ensure_cross_tools(root: &Path) -> Result<CrossTools, Error> {
    check_cross_prerequisites(root)?;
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
    let venv = venv_dir(root);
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

/// The cdylib crate of one FMU: its package, its library name (`[lib] name`) and the FMU's model identifier.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FmuCrate<'a> {
    pub package: &'a str,
    pub lib_name: &'a str,
    pub model_identifier: &'a str,
}

/// PoleVault.fmu's library.
pub const POLEVAULT: FmuCrate<'static> = FmuCrate {
    package: "polevault-fmu",
    lib_name: "polevault_fmu",
    model_identifier: crate::MODEL_IDENTIFIER,
};

/// Where the cross build leaves the library of `p`.
pub fn cross_library_path(root: &Path, p: Platform, krate: &FmuCrate) -> PathBuf {
    let target = zigbuild_target(p);
    let dir = target_dir(root)
        .join(target.split(".2.").next().unwrap_or(target))
        .join("release");
    let lib = krate.lib_name;
    dir.join(match p {
        Platform::Linux64 => format!("lib{lib}.so"),
        Platform::Win64 => format!("{lib}.dll"),
        Platform::Darwin64 => format!("lib{lib}.dylib"),
    })
}

/// Which platforms go through cargo-zigbuild: linux64 (zig links it against glibc 2.17) and darwin64
/// (cargo-zigbuild's `universal2-apple-darwin` builds both macOS targets and merges them into one fat dylib; the
/// linking itself is done by rust-lld, see [`DarwinLink`]). win64 is linked by mingw-w64's gcc, rustc's default
/// linker for `x86_64-pc-windows-gnu`: zig's linker ignores the export list that rustc hands it and exports every
/// global symbol of the DLL (1920 of them, Rust internals included; the export check refuses that DLL).
pub fn built_by_zigbuild(p: Platform) -> bool {
    p != Platform::Win64
}

/// The linker of win64.
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

/// The two Rust targets that make up darwin64's universal binary.
pub const DARWIN_TRIPLES: [&str; 2] = ["x86_64-apple-darwin", "aarch64-apple-darwin"];

/// How darwin64 is linked. zig's Mach-O linker (zig 0.17.1) silently ignores `-exported_symbols_list`, so a
/// dylib it links exports every global symbol (about 1,900 Rust internals besides the 34 FMI functions, plus
/// `__mh_dylib_header` and `___dso_handle`), which the export check refuses. rust-lld, the LLVM linker that
/// ships with every rustup toolchain, links Mach-O as `ld64.lld` and honours rustc's export list. It needs the
/// system libraries the crate links (`-lSystem -lc -lm -liconv`) as text stubs (.tbd):
/// - libSystem: the stub that ziglang ships (`lib/libc/darwin/libSystem.tbd`, Apple's symbol lists), rewritten
///   by [`libsystem_tbd_for_lld`] into a form lld reads; `libc.tbd` and `libm.tbd` point to it, as in Apple's
///   SDK;
/// - libiconv: Apple's stub that cargo-zigbuild writes into `<target dir>/<triple>/release/deps/` for every Apple
///   target it builds (the `-L native=` of [`DarwinLink::rustflags`]).
///
/// Everything is passed through cargo's per-target variables, so the linux64 build of the same cargo-zigbuild run
/// is not affected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DarwinLink {
    /// `<sysroot>/lib/rustlib/<host>/bin/rust-lld`.
    pub rust_lld: PathBuf,
    /// The SDK folder given to the linker as `-syslibroot` (through `SDKROOT`).
    pub sdk: PathBuf,
}

impl DarwinLink {
    /// `CARGO_TARGET_<TRIPLE>_RUSTFLAGS` of one darwin triple: the same for both FMUs, so the dependencies
    /// compile once (each FMU crate's build script adds its own `-install_name` to its cdylib's link line).
    pub fn rustflags(&self, root: &Path, triple: &str) -> String {
        let deps = target_dir(root).join(triple).join("release/deps");
        format!("-C linker-flavor=ld64.lld -L native={}", deps.display())
    }

    /// The environment of the cargo-zigbuild run for the darwin triples.
    pub fn env(&self, root: &Path) -> Vec<(String, std::ffi::OsString)> {
        let mut env = vec![("SDKROOT".to_string(), self.sdk.clone().into_os_string())];
        for t in DARWIN_TRIPLES {
            let var = t.replace('-', "_").to_uppercase();
            env.push((
                format!("CARGO_TARGET_{var}_LINKER"),
                self.rust_lld.clone().into_os_string(),
            ));
            env.push((
                format!("CARGO_TARGET_{var}_RUSTFLAGS"),
                self.rustflags(root, t).into(),
            ));
        }
        env
    }
}

/// rust-lld of the toolchain that cargo uses: `$(rustc --print target-libdir)/../bin/rust-lld`.
pub fn rust_lld() -> Result<PathBuf, Error> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let libdir =
        output(Command::new(&rustc).args(["--print", "target-libdir"])).ok_or_else(|| {
            Error::new(format!(
            "`{rustc} --print target-libdir` failed: cannot find rust-lld, the linker of darwin64"
        ))
        })?;
    let lld = Path::new(libdir.trim()).join("../bin/rust-lld");
    if lld.is_file() {
        Ok(lld)
    } else {
        Err(Error::new(format!(
            "{} not found: darwin64 is linked by rust-lld, which rustup's toolchains ship for x86-64 Linux \
             (a Rust without rustup may lack it; install Rust with rustup)",
            lld.display()
        )))
    }
}

/// zig's library folder (`lib_dir` of `zig env`, ZON since zig 0.14, JSON before).
pub fn zig_lib_dir(zig_env: &str) -> Option<PathBuf> {
    let at = zig_env.find("lib_dir")?;
    let rest = &zig_env[at + "lib_dir".len()..];
    let rest = &rest[rest.find(['=', ':'])?..];
    let start = rest.find('"')? + 1;
    let end = start + rest[start..].find('"')?;
    Some(PathBuf::from(&rest[start..end]))
}

/// Rewrites zig's libSystem.tbd for lld. zig's stub lists the arm64 macOS libraries under `arm64e` (the arm64
/// ABI with pointer authentication, in which macOS's own libraries are built; zig's linker treats arm64 as
/// matching it) and under `arm64e.x1`, an architecture name LLVM's text-stub reader does not know. Apple's SDK
/// stubs list `arm64` beside `arm64e` (so does the libiconv.tbd that cargo-zigbuild ships), which is what this
/// produces: in every target list, each `arm64e-<platform>` gains an `arm64-<platform>` and `arm64e.x1-*` is
/// dropped. Symbols listed for x86-64 only stay x86-64 only.
pub fn libsystem_tbd_for_lld(zig_tbd: &str) -> String {
    let mut out = String::with_capacity(zig_tbd.len() + zig_tbd.len() / 20);
    let mut rest = zig_tbd;
    while let Some(open) = rest.find('[') {
        let Some(close) = rest[open..].find(']').map(|c| open + c) else {
            break;
        };
        out.push_str(&rest[..open]);
        let inner = &rest[open + 1..close];
        let items: Vec<&str> = inner
            .split(',')
            .map(str::trim)
            .filter(|t| !t.is_empty())
            .collect();
        let is_targets = !items.is_empty()
            && items
                .iter()
                .all(|t| t.ends_with("-macos") || t.ends_with("-maccatalyst"));
        if is_targets {
            let mut fixed: Vec<String> = Vec::new();
            for t in &items {
                if t.starts_with("arm64e.x1-") {
                    continue;
                }
                if let Some(platform) = t.strip_prefix("arm64e-") {
                    let arm64 = format!("arm64-{platform}");
                    if !items.contains(&arm64.as_str()) && !fixed.contains(&arm64) {
                        fixed.push(arm64);
                    }
                }
                if !fixed.iter().any(|f| f == t) {
                    fixed.push(t.to_string());
                }
            }
            out.push_str("[ ");
            out.push_str(&fixed.join(", "));
            out.push_str(" ]");
        } else {
            out.push_str(&rest[open..=close]);
        }
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

/// Writes `<target dir>/darwin-sdk/MacOSX.sdk/usr/lib/{libSystem,libc,libm}.tbd` from zig's libSystem.tbd and
/// returns the SDK folder.
pub fn darwin_sdk(root: &Path, tools: &CrossTools) -> Result<PathBuf, Error> {
    let python = tools.venv.join("bin/python");
    let env = output(Command::new(&python).args(["-m", "ziglang", "env"]))
        .ok_or_else(|| Error::new(format!("{} -m ziglang env failed", python.display())))?;
    let lib =
        zig_lib_dir(&env).ok_or_else(|| Error::new(format!("no lib_dir in `zig env`:\n{env}")))?;
    let sdk = target_dir(root).join("darwin-sdk/MacOSX.sdk");
    write_darwin_sdk(&sdk, &lib)?;
    Ok(sdk)
}

/// Writes `<sdk>/usr/lib/libSystem.tbd` ([`libsystem_tbd_for_lld`] of zig's, from `zig_lib`) and the links
/// `libc.tbd` and `libm.tbd` to it.
pub fn write_darwin_sdk(sdk: &Path, zig_lib: &Path) -> Result<(), Error> {
    let src = zig_lib.join("libc/darwin/libSystem.tbd");
    let tbd = std::fs::read_to_string(&src).map_err(|e| {
        Error::new(format!(
            "cannot read {}: {e} (darwin64 links against the libSystem stub that ziglang ships)",
            src.display()
        ))
    })?;
    let usr_lib = sdk.join("usr/lib");
    std::fs::create_dir_all(&usr_lib)
        .map_err(|e| Error::new(format!("cannot create {}: {e}", usr_lib.display())))?;
    let fixed = libsystem_tbd_for_lld(&tbd);
    let system = usr_lib.join("libSystem.tbd");
    if std::fs::read_to_string(&system).ok().as_deref() != Some(fixed.as_str()) {
        std::fs::write(&system, &fixed)
            .map_err(|e| Error::new(format!("cannot write {}: {e}", system.display())))?;
    }
    // As in Apple's SDK: libc and libm are libSystem.
    for name in ["libc.tbd", "libm.tbd"] {
        let link = usr_lib.join(name);
        if std::fs::read_link(&link).ok().as_deref() != Some(Path::new("libSystem.tbd")) {
            let _ = std::fs::remove_file(&link);
            std::os::unix::fs::symlink("libSystem.tbd", &link)
                .map_err(|e| Error::new(format!("cannot create {}: {e}", link.display())))?;
        }
    }
    Ok(())
}

/// Builds the library of every platform: cargo-zigbuild for linux64 and darwin64 (one invocation; darwin64 linked
/// by rust-lld), cargo with mingw-w64 for win64.
pub fn cross_libraries(
    root: &Path,
    tools: &CrossTools,
    krate: &FmuCrate,
) -> Result<Vec<(Platform, PathBuf)>, Error> {
    let package = krate.package;
    let bin = tools.venv.join("bin");
    let path = std::env::join_paths(std::iter::once(bin.clone()).chain(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    )))
    .map_err(|e| Error::new(format!("cannot put {} on PATH: {e}", bin.display())))?;
    for var in ["RUSTFLAGS", "CARGO_ENCODED_RUSTFLAGS"] {
        if std::env::var_os(var).is_some_and(|v| !v.is_empty()) {
            return Err(Error::new(format!(
                "{var} is set: cargo would then ignore the per-target flags that link darwin64 with rust-lld \
                 (CARGO_TARGET_<TRIPLE>_RUSTFLAGS); unset it for --all-platforms"
            )));
        }
    }
    let target = target_dir(root);
    if target.to_string_lossy().contains(char::is_whitespace) {
        return Err(Error::new(format!(
            "the target dir {} contains white space, which cargo's RUSTFLAGS variables cannot carry (set \
             CARGO_TARGET_DIR to a path without)",
            target.display()
        )));
    }
    let darwin = DarwinLink {
        rust_lld: rust_lld()?,
        sdk: darwin_sdk(root, tools)?,
    };
    let mut cmd = Command::new(cargo());
    cmd.args(["zigbuild", "--release", "--lib", "-p", package]);
    let zig_targets: Vec<&str> = Platform::ALL
        .iter()
        .filter(|p| built_by_zigbuild(**p))
        .map(|p| zigbuild_target(*p))
        .collect();
    for t in &zig_targets {
        cmd.args(["--target", t]);
    }
    cmd.current_dir(root)
        .env("PATH", path)
        .env("VIRTUAL_ENV", &tools.venv)
        .envs(darwin.env(root));
    run(
        &mut cmd,
        &format!(
            "cargo zigbuild --release --lib -p {package} --target {} (darwin64 linked by {}, -syslibroot {})",
            zig_targets.join(" --target "),
            darwin.rust_lld.display(),
            darwin.sdk.display()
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
                package,
                "--target",
                win,
            ])
            .current_dir(root),
        &format!("cargo build --release --lib -p {package} --target {win} (linked by {MINGW_GCC})"),
        "",
    )?;
    Platform::ALL
        .iter()
        .map(|p| {
            let lib = cross_library_path(root, *p, krate);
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
            cross_library_path(root, Platform::Linux64, &POLEVAULT),
            t.join("x86_64-unknown-linux-gnu/release/libpolevault_fmu.so")
        );
        assert_eq!(
            cross_library_path(root, Platform::Win64, &POLEVAULT),
            t.join("x86_64-pc-windows-gnu/release/polevault_fmu.dll")
        );
        assert_eq!(
            cross_library_path(root, Platform::Darwin64, &POLEVAULT),
            t.join("universal2-apple-darwin/release/libpolevault_fmu.dylib")
        );
        assert_eq!(GLIBC_CEILING.to_string(), "2.17");
    }

    #[test]
    fn libsystem_targets_gain_arm64_and_lose_arm64e_x1() {
        let zig = "--- !tapi-tbd\ntbd-version:     4\ntargets:         [ x86_64-macos, x86_64-maccatalyst, arm64e-macos, \n                   arm64e.x1-macos ]\ninstall-name:    '/usr/lib/libSystem.B.dylib'\nexports:\n  - targets:         [ x86_64-macos ]\n    symbols:         [ _only_x86, _b ]\n  - targets:         [ x86_64-macos, arm64-macos, arm64e-macos, arm64e.x1-macos ]\n    symbols:         [ _hypot ]\n";
        let fixed = libsystem_tbd_for_lld(zig);
        assert_eq!(
            fixed,
            "--- !tapi-tbd\ntbd-version:     4\ntargets:         [ x86_64-macos, x86_64-maccatalyst, arm64-macos, arm64e-macos ]\ninstall-name:    '/usr/lib/libSystem.B.dylib'\nexports:\n  - targets:         [ x86_64-macos ]\n    symbols:         [ _only_x86, _b ]\n  - targets:         [ x86_64-macos, arm64-macos, arm64e-macos ]\n    symbols:         [ _hypot ]\n"
        );
        // Idempotent, and symbol lists are left alone.
        assert_eq!(libsystem_tbd_for_lld(&fixed), fixed);
    }

    #[test]
    fn missing_prerequisites_are_named_with_their_install_commands() {
        let all = CrossProbe {
            rustup_targets: Some(RUSTUP_TARGETS.join("\n")),
            mingw_gcc: true,
            rust_lld: true,
            venv_python: true,
            python3_venv: true,
            ziglang: true,
            cargo_zigbuild: true,
        };
        assert!(all.missing().is_empty() && all.error().is_none());
        // What fmu-pack installs itself does not stop it.
        let installable = CrossProbe {
            rustup_targets: Some("x86_64-unknown-linux-gnu\n".into()),
            ziglang: false,
            cargo_zigbuild: false,
            ..all.clone()
        };
        assert_eq!(installable.missing().len(), 3);
        assert!(installable.error().is_none());
        // A fresh machine: mingw-w64 missing stops it at once, naming everything with its install command.
        let fresh = CrossProbe {
            mingw_gcc: false,
            ..installable
        };
        let msg = fresh.error().unwrap().to_string();
        assert!(
            msg.starts_with(
                "--all-platforms needs tools that are not installed (nothing was built"
            ),
            "{msg}"
        );
        for want in [
            "x86_64-w64-mingw32-gcc (mingw-w64, the linker of win64): apt-get install -y gcc-mingw-w64-x86-64",
            "fmu-pack then installs these itself",
            "rustup target add x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin",
            "pip install ziglang==0.17.1",
            "cargo install cargo-zigbuild --locked --version 0.25.0",
        ] {
            assert!(msg.contains(want), "{want:?} not in {msg}");
        }
        assert!(msg.find("mingw").unwrap() < msg.find("fmu-pack then").unwrap());
        // No rustup, no rust-lld, no venv.
        let bare = CrossProbe::default();
        let msg = bare.error().unwrap().to_string();
        for want in [
            "rustup (",
            "https://rustup.rs",
            "rust-lld",
            "python3-venv",
            "mingw",
        ] {
            assert!(msg.contains(want), "{want:?} not in {msg}");
        }
    }

    #[test]
    fn zig_env_lib_dir() {
        let zon = ".{\n    .zig_exe = \"/v/ziglang/zig\",\n    .lib_dir = \"/v/ziglang/lib\",\n}";
        assert_eq!(zig_lib_dir(zon), Some(PathBuf::from("/v/ziglang/lib")));
        let json = "{\"zig_exe\": \"/z/zig\", \"lib_dir\": \"/z/lib\"}";
        assert_eq!(zig_lib_dir(json), Some(PathBuf::from("/z/lib")));
        assert_eq!(zig_lib_dir("nothing"), None);
    }

    #[test]
    fn darwin_link_environment() {
        let d = DarwinLink {
            rust_lld: "/rl/rust-lld".into(),
            sdk: "/sdk/MacOSX.sdk".into(),
        };
        let root = Path::new("/r");
        let env = d.env(root);
        let get = |k: &str| {
            env.iter()
                .find(|(n, _)| n == k)
                .map(|(_, v)| v.to_string_lossy().into_owned())
        };
        assert_eq!(get("SDKROOT").as_deref(), Some("/sdk/MacOSX.sdk"));
        assert_eq!(
            get("CARGO_TARGET_AARCH64_APPLE_DARWIN_LINKER").as_deref(),
            Some("/rl/rust-lld")
        );
        let flags = get("CARGO_TARGET_X86_64_APPLE_DARWIN_RUSTFLAGS").unwrap();
        assert!(
            flags.starts_with("-C linker-flavor=ld64.lld -L native="),
            "{flags}"
        );
        // No install name here: that is each FMU crate's (its build script), so both FMUs share the flags.
        assert!(
            flags.contains("x86_64-apple-darwin/release/deps") && !flags.contains("install_name"),
            "{flags}"
        );
        assert_eq!(env.len(), 5);
    }
}
