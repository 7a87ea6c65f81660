//! One FMU instance in safe Rust: the [`Instance`], its C-facing types (status, argument, handle) and its
//! instantiation (the resources, the reference vault). The jobs live in their own files: `state_machine`
//! (allowed calls, life cycle), `access` (fmi2Get/Set, derivatives), `step` (fmi2DoStep, status),
//! `fmu_state` (FMU states) and `logging`. [`super::ffi`] turns C pointers into the slices and references
//! taken here; nothing in this folder is `unsafe`.
//!
//! Every public method checks the state machine first (a mask of allowed states per function, from the
//! standard's table of Co-Simulation calling sequences), then its arguments. A method that returns
//! [`Status::Error`] logs why, naming the function and the variable, and moves the instance to the `error` state,
//! as the standard says; from there fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance continue. After a caught panic
//! the instance is `fatal` and refuses everything but fmi2FreeInstance.

use std::collections::HashMap;
use std::ffi::c_void;
use std::path::PathBuf;

use super::model_description::guid as this_guid;
use super::state::ModelState;
use super::variables::Calculated;
use crate::engine::solid::ProfileTable;
use crate::vault::{ProfileSource, ReferenceSet, ReferenceVaults, Vault, VaultParams};

/// fmi2Status.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK
    Ok = 0,
    /// fmi2Warning
    Warning = 1,
    /// fmi2Discard
    Discard = 2,
    /// fmi2Error
    Error = 3,
    /// fmi2Fatal
    Fatal = 4,
    /// fmi2Pending
    Pending = 5,
}

/// fmi2Type values.
pub const MODEL_EXCHANGE: i32 = 0;
/// fmi2CoSimulation.
pub const CO_SIMULATION: i32 = 1;

/// fmi2StatusKind values.
pub const DO_STEP_STATUS: i32 = 0;
/// fmi2PendingStatus.
pub const PENDING_STATUS: i32 = 1;
/// fmi2LastSuccessfulTime.
pub const LAST_SUCCESSFUL_TIME: i32 = 2;
/// fmi2Terminated.
pub const TERMINATED: i32 = 3;

/// The file the reference vault is read from, inside the FMU's `resources/` folder.
pub const REFERENCE_FILE: &str = ReferenceSet::Drucker2018.file_name();
/// The file the profile table of `pole.profile` = table is read from, inside the FMU's `resources/` folder.
pub const PROFILE_FILE: &str = "pole_profile.csv";

/// Receives the log messages of an instance (the C logger callback behind [`super::ffi`], or a test's recorder).
pub trait Logger: Send {
    /// Receives one message: its status, the category name of [`super::variables::LOG_CATEGORIES`], the text.
    fn log(&self, status: Status, category: &str, message: &str);
}

/// An opaque FMU-state handle (fmi2FMUstate). The instance never dereferences it: it is the address of a
/// snapshot the instance owns and looks up.
pub type StateHandle = *mut c_void;

/// A C pointer that was NULL although the call needed it; the name is the argument's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NullArg(pub &'static str);

/// An argument that [`super::ffi`] got from C: the slice or reference, or which one was NULL.
pub type Arg<T> = Result<T, NullArg>;
mod access;
mod fmu_state;
mod logging;
mod state_machine;
mod step;

pub(crate) use access::{check_clock, describe};
pub use state_machine::masks;

use logging::Log;

/// The path of a `file:` URI, percent-decoded (`file:///a/b`, `file://localhost/a/b`, `file:/a/b`).
pub fn file_uri_to_path(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://")
        .map(|r| r.strip_prefix("localhost").unwrap_or(r))
        .or_else(|| uri.strip_prefix("file:"))?;
    if !rest.starts_with('/') {
        return None;
    }
    let b = rest.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3)?;
            let s = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(s, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    let s = String::from_utf8(out).ok()?;
    // On Windows a file URI path reads /C:/dir.
    #[cfg(windows)]
    let s = s.strip_prefix('/').map(str::to_owned).unwrap_or(s);
    Some(PathBuf::from(s))
}
/// One FMU instance.
pub struct Instance {
    log: Log,
    /// The keyframe sets of `vaulter.reference`.
    reference: ReferenceVaults,
    /// The profile table of `pole.profile` = table (`resources/pole_profile.csv`), or why there is none.
    profile: Result<ProfileTable, String>,
    model: ModelState,
    /// Outputs during initialization mode: a vault built from the current parameters (dropped when one changes).
    preview: Option<Vault>,
    /// The calculated parameters of `params`.
    calc: Option<(VaultParams, Result<Calculated, String>)>,
    /// The FMU states handed out, by handle.
    states: HashMap<usize, Box<ModelState>>,
}
impl Instance {
    /// fmi2Instantiate. Errors are logged and give `None` (the C side returns NULL).
    pub fn instantiate(
        name: Option<&str>,
        fmu_type: i32,
        guid: Option<&str>,
        resource_location: Option<&str>,
        logging_on: bool,
        logger: Option<Box<dyn Logger>>,
    ) -> Option<Instance> {
        let log = Log::new(logger, logging_on);
        let fail = |msg: String| {
            log.status(Status::Error, &format!("fmi2Instantiate: {msg}"));
        };
        match name {
            Some(n) if !n.is_empty() => {}
            _ => {
                fail("instanceName is NULL or empty".into());
                return None;
            }
        }
        match fmu_type {
            CO_SIMULATION => {}
            MODEL_EXCHANGE => {
                fail(
                    "fmuType fmi2ModelExchange is not supported: this FMU is Co-Simulation only"
                        .into(),
                );
                return None;
            }
            t => {
                fail(format!(
                    "fmuType {t} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ));
                return None;
            }
        }
        match guid {
            Some(g) if g == this_guid() => {}
            Some(g) => {
                fail(format!("wrong GUID {g:?}; this FMU is {}", this_guid()));
                return None;
            }
            None => {
                fail(format!("fmuGUID is NULL; this FMU is {}", this_guid()));
                return None;
            }
        }
        let reference = match Self::load_references(resource_location) {
            Ok((r, warnings)) => {
                for warning in warnings {
                    log.status(Status::Warning, &format!("fmi2Instantiate: {warning}"));
                }
                r
            }
            Err(msg) => {
                fail(msg);
                return None;
            }
        };
        let profile = Self::load_profile(resource_location);
        let model = Self::fresh_model(&profile);
        Some(Instance {
            log,
            reference,
            profile,
            model,
            preview: None,
            calc: None,
            states: HashMap::new(),
        })
    }

    /// The model state of a fresh instance (fmi2Instantiate, fmi2Reset): the default parameters with the
    /// resources' profile table.
    pub(super) fn fresh_model(profile: &Result<ProfileTable, String>) -> ModelState {
        let mut m = ModelState::fresh();
        m.params.pole_profile_table = profile.as_ref().ok().copied();
        m
    }

    /// The profile table of `pole.profile` = table from `<resources>/pole_profile.csv`, or why there is none:
    /// no file to read, or a file that does not parse (an error only when the table is asked for, so that a
    /// broken table does not stop the standard profile).
    fn load_profile(resource_location: Option<&str>) -> Result<ProfileTable, String> {
        let Some(uri) = resource_location else {
            return Err("fmuResourceLocation was NULL at fmi2Instantiate".into());
        };
        let Some(dir) = file_uri_to_path(uri) else {
            return Err(format!("fmuResourceLocation {uri:?} is not a file URI"));
        };
        let path = dir.join(PROFILE_FILE);
        match std::fs::read_to_string(&path) {
            Ok(text) => ProfileTable::parse(&text).map_err(|e| format!("{}: {e}", path.display())),
            Err(e) => Err(format!("cannot read {}: {e}", path.display())),
        }
    }

    /// With `pole.profile` = table, an error saying why the FMU has no table (the parameters' own check would
    /// only say that none is given).
    pub(super) fn check_profile(&self) -> Result<(), String> {
        match (&self.model.params.pole_profile, &self.profile) {
            (ProfileSource::Table, Err(why)) => Err(format!(
                "pole.profile = table needs resources/{PROFILE_FILE}: {why}"
            )),
            _ => Ok(()),
        }
    }

    /// The keyframe sets of `vaulter.reference`, each from its file in the resources
    /// ([`ReferenceVaults::load`]: `reference_vault.csv`, `retimed_vault.csv`, `realtime_vault.csv`), the built-in one with a
    /// warning when it cannot be read. A file that exists but does not parse is an error.
    fn load_references(
        resource_location: Option<&str>,
    ) -> Result<(ReferenceVaults, Vec<String>), String> {
        let fallback = |why: String| {
            Ok((
                ReferenceVaults::builtin(),
                vec![format!(
                    "{why}; using the built-in reference vault {REFERENCE_FILE} (and the other built-in keyframe sets)"
                )],
            ))
        };
        let Some(uri) = resource_location else {
            return fallback("fmuResourceLocation is NULL".into());
        };
        let Some(dir) = file_uri_to_path(uri) else {
            return fallback(format!("fmuResourceLocation {uri:?} is not a file URI"));
        };
        ReferenceVaults::load(&dir).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
pub(super) mod test_support {
    use super::*;
    use std::sync::{Arc, Mutex};

    /// A logger that keeps every message: (status, category, text).
    #[derive(Clone, Default)]
    pub(crate) struct Recorder(pub(crate) Arc<Mutex<Vec<(Status, String, String)>>>);

    impl Logger for Recorder {
        fn log(&self, status: Status, category: &str, message: &str) {
            self.0
                .lock()
                .unwrap()
                .push((status, category.to_owned(), message.to_owned()));
        }
    }

    /// An instance logging to `rec`, without resources (the built-in reference vault).
    pub(crate) fn new(rec: &Recorder) -> Instance {
        Instance::instantiate(
            Some("test"),
            CO_SIMULATION,
            Some(this_guid()),
            None,
            false,
            Some(Box::new(rec.clone())),
        )
        .expect("instantiate")
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::{new, Recorder};
    use super::*;
    use crate::vault::ReferenceVault;

    /// The file of the `vaulter.reference` = retimed keyframe set, inside the FMU's `resources/` folder.
    const RETIMED_REFERENCE_FILE: &str = ReferenceSet::Retimed.file_name();

    /// Every keyframe file of `vaulter.reference` as shipped, into `dir`.
    fn write_keyframe_files(dir: &std::path::Path) {
        for (set, text) in [
            (
                ReferenceSet::Drucker2018,
                include_str!("../../../resources/reference_vault.csv"),
            ),
            (
                ReferenceSet::Retimed,
                include_str!("../../../resources/retimed_vault.csv"),
            ),
            (
                ReferenceSet::RealTime,
                include_str!("../../../resources/realtime_vault.csv"),
            ),
        ] {
            std::fs::write(dir.join(set.file_name()), text).unwrap();
        }
    }

    /// `pole.profile` = table reads `resources/pole_profile.csv`: the calculated flex number is the Rust API's
    /// with that table; without the file, or with a file that does not parse, the table is refused naming the
    /// file (and the line) while the standard profile still runs; fmi2Reset keeps the table.
    #[test]
    fn pole_profile_table_is_read_from_the_resources() {
        let dir =
            std::env::temp_dir().join(format!("polevault fmi profile {}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // the keyframe files as shipped (so that no warning is logged)
        write_keyframe_files(&dir);
        let uri = format!("file://{}", dir.display().to_string().replace(' ', "%20"));
        let by = |n: &str| crate::fmi::variables::by_name(n).unwrap().vr;
        let (profile, flex) = (by("pole.profile"), by("pole.flexNumber"));
        let instantiate = || {
            let rec = Recorder::default();
            let i = Instance::instantiate(
                Some("p"),
                CO_SIMULATION,
                Some(this_guid()),
                Some(&uri),
                false,
                Some(Box::new(rec.clone())),
            );
            (i, rec)
        };
        let flex_of = |i: &mut Instance| {
            let mut f = [f64::NAN];
            let st = i.get_real(Ok(&[flex]), Ok(&mut f));
            (st, f[0])
        };
        // no file: the standard profile runs, the table is refused at initialisation naming the file
        let (i, rec) = instantiate();
        let mut i = i.unwrap();
        assert!(
            rec.0.lock().unwrap().is_empty(),
            "{:?}",
            rec.0.lock().unwrap()
        );
        assert_eq!(i.set_integer(Ok(&[profile]), Ok(&[2])), Status::Ok);
        assert_eq!(i.setup_experiment(false, 0.0, 0.0, false, 0.0), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Error);
        let log = rec.0.lock().unwrap().clone();
        assert!(
            log.last()
                .unwrap()
                .2
                .contains("pole.profile = table needs resources/pole_profile.csv"),
            "{log:?}"
        );
        // the shipped table
        let text = include_str!("../../../resources/pole_profile.csv");
        std::fs::write(dir.join(PROFILE_FILE), text).unwrap();
        let (i, rec) = instantiate();
        let mut i = i.unwrap();
        assert!(rec.0.lock().unwrap().is_empty());
        assert_eq!(i.setup_experiment(false, 0.0, 0.0, false, 0.0), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        let (st, uniform) = flex_of(&mut i);
        assert_eq!(st, Status::Ok, "{:?}", rec.0.lock().unwrap());
        assert_eq!(
            i.set_integer(Ok(&[profile]), Ok(&[2])),
            Status::Ok,
            "{:?}",
            rec.0.lock().unwrap()
        );
        let (st, tabled) = flex_of(&mut i);
        assert_eq!(st, Status::Ok);
        let api = VaultParams {
            pole_profile: ProfileSource::Table,
            pole_profile_table: Some(ProfileTable::parse(text).unwrap()),
            ..VaultParams::default()
        };
        assert_eq!(tabled, api.flex_number().unwrap());
        assert_eq!(uniform, VaultParams::default().flex_number().unwrap());
        assert_ne!(tabled, uniform);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.set_integer(Ok(&[profile]), Ok(&[2])), Status::Ok);
        assert_eq!(i.setup_experiment(false, 0.0, 0.0, false, 0.0), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(flex_of(&mut i), (Status::Ok, tabled));
        // a broken table: the standard profile runs; the table is refused naming the file and the line
        std::fs::write(
            dir.join(PROFILE_FILE),
            "u,radius_ratio,wall_ratio,stiffness_ratio\n0,1,1,1\n0.5,1,1\n",
        )
        .unwrap();
        let start = || {
            let (i, rec) = instantiate();
            let mut i = i.unwrap();
            assert!(rec.0.lock().unwrap().is_empty());
            assert_eq!(i.setup_experiment(false, 0.0, 0.0, false, 0.0), Status::Ok);
            assert_eq!(i.enter_initialization_mode(), Status::Ok);
            (i, rec)
        };
        let (mut i, _) = start();
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        let (mut i, rec) = start();
        assert_eq!(i.set_integer(Ok(&[profile]), Ok(&[2])), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Error);
        std::fs::remove_dir_all(&dir).unwrap();
        let log = rec.0.lock().unwrap().clone();
        assert_eq!(log.len(), 1, "{log:?}");
        for l in &log {
            assert!(
                l.2.contains(PROFILE_FILE) && l.2.contains("line 3: 4 fields expected"),
                "{log:?}"
            );
        }
    }

    #[test]
    fn instance_is_send() {
        fn send<T: Send>() {}
        send::<Instance>();
    }

    #[test]
    fn file_uris() {
        assert_eq!(
            file_uri_to_path("file:///tmp/a%20b/resources").unwrap(),
            PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(
            file_uri_to_path("file:/tmp/x").unwrap(),
            PathBuf::from("/tmp/x")
        );
        assert_eq!(
            file_uri_to_path("file://localhost/tmp/x/").unwrap(),
            PathBuf::from("/tmp/x/")
        );
        assert!(file_uri_to_path("http://example.org/x").is_none());
        assert!(file_uri_to_path("file:///bad%2").is_none());
        assert!(file_uri_to_path("file:relative").is_none());
    }

    #[test]
    fn missing_resources_warn_and_fall_back() {
        let rec = Recorder::default();
        let _i = new(&rec);
        let log = rec.0.lock().unwrap();
        assert_eq!(log.len(), 1);
        assert_eq!(log[0].0, Status::Warning);
        assert_eq!(log[0].1, "logStatusWarning");
        assert!(log[0].2.contains("built-in reference vault"));
    }

    /// `vaulter.reference` = retimed runs the retimed keyframe set: the FMU's vault is the Rust API's
    /// (`ReferenceVault::for_params`; to 1e-9, the FMU's stepping differs in the last digits), and differs
    /// from the default's.
    #[test]
    fn vaulter_reference_selects_the_keyframe_set() {
        let run = |set: i32| {
            let rec = Recorder::default();
            let mut i = new(&rec);
            let vr = crate::fmi::variables::by_name("vaulter.reference")
                .unwrap()
                .vr;
            assert_eq!(i.set_integer(Ok(&[vr]), Ok(&[set])), Status::Ok);
            assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 2.5), Status::Ok);
            assert_eq!(i.enter_initialization_mode(), Status::Ok);
            assert_eq!(i.exit_initialization_mode(), Status::Ok);
            for k in 0..250 {
                assert_eq!(i.do_step(k as f64 * 0.01, 0.01, true), Status::Ok);
            }
            let mut out = [0.0; 2];
            assert_eq!(i.get_real(Ok(&[327, 328]), Ok(&mut out)), Status::Ok);
            out
        };
        let api = |set: ReferenceSet| {
            let p = VaultParams {
                vaulter_reference: set,
                ..VaultParams::default()
            };
            let mut v = Vault::new(p.clone(), ReferenceVault::for_params(&p)).unwrap();
            for k in 1..=250 {
                v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
            }
            [v.outputs().release_time, v.outputs().h_max]
        };
        let (paper, retimed) = (run(1), run(2));
        let close = |a: [f64; 2], b: [f64; 2]| (0..2).all(|k| (a[k] - b[k]).abs() < 1e-9);
        assert!(close(paper, api(ReferenceSet::Drucker2018)), "{paper:?}");
        assert!(close(retimed, api(ReferenceSet::Retimed)), "{retimed:?}");
        assert!(retimed[0] > paper[0] + 0.05, "{retimed:?} {paper:?}");
    }

    /// `vaulter.reference` = realTime with its scenario's parameters runs as the Rust API's scenario and
    /// initialises with fmi2OK; with other parameters it still runs, but fmi2ExitInitializationMode answers
    /// fmi2Warning naming each parameter that departs from the scenario.
    #[test]
    fn the_real_time_set_warns_where_the_parameters_depart_from_its_scenario() {
        let set = ReferenceSet::RealTime;
        let mut p = VaultParams {
            vaulter_reference: set,
            ..VaultParams::default()
        };
        p.apply_scenario(&ReferenceVault::builtin_set(set)).unwrap();
        let by = |n: &str| crate::fmi::variables::by_name(n).unwrap().vr;
        let start = |scenario: bool| {
            let rec = Recorder::default();
            let mut i = new(&rec);
            rec.0.lock().unwrap().clear(); // the no-resources warning
            assert_eq!(
                i.set_integer(Ok(&[by("vaulter.reference")]), Ok(&[set as i32])),
                Status::Ok
            );
            if scenario {
                let names = [
                    "pole.length",
                    "pole.E",
                    "vaulter.plantLoss",
                    "vaulter.maxPower",
                    "control.releaseHeight",
                ];
                let vrs: Vec<u32> = names.iter().map(|n| by(n)).collect();
                let xs = [
                    p.pole_length,
                    p.pole_e,
                    p.vaulter_plant_loss,
                    p.vaulter_max_power,
                    p.control_release_height,
                ];
                assert_eq!(i.set_real(Ok(&vrs), Ok(&xs)), Status::Ok);
            }
            assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 2.5), Status::Ok);
            assert_eq!(i.enter_initialization_mode(), Status::Ok);
            let st = i.exit_initialization_mode();
            (i, rec, st)
        };
        let (mut i, rec, st) = start(true);
        assert_eq!(st, Status::Ok);
        assert!(
            rec.0.lock().unwrap().is_empty(),
            "{:?}",
            rec.0.lock().unwrap()
        );
        for k in 0..250 {
            assert_eq!(i.do_step(k as f64 * 0.01, 0.01, true), Status::Ok);
        }
        let mut out = [0.0; 2];
        assert_eq!(
            i.get_real(
                Ok(&[by("vault.releaseTime"), by("vault.hMax")]),
                Ok(&mut out)
            ),
            Status::Ok
        );
        let mut v = Vault::new(p.clone(), ReferenceVault::for_params(&p)).unwrap();
        for k in 1..=250 {
            v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        }
        assert!((out[0] - v.outputs().release_time).abs() < 1e-9, "{out:?}");
        assert!((out[1] - v.outputs().h_max).abs() < 1e-9, "{out:?}");
        assert!((1.2..=1.4).contains(&out[0]), "{out:?}");
        let (mut i, rec, st) = start(false);
        assert_eq!(st, Status::Warning);
        let log = rec.0.lock().unwrap().clone();
        assert_eq!(log.len(), 1, "{log:?}");
        assert_eq!(log[0].0, Status::Warning);
        for want in [
            "vaulter.reference = realTime",
            "pole.length = 4.2 (the set was made for 4.4)",
            "vaulter.maxPower = 0 (the set was made for 1500)",
        ] {
            assert!(log[0].2.contains(want), "{want}: {log:?}");
        }
        assert_eq!(i.do_step(0.0, 0.01, true), Status::Ok);
    }

    /// Both keyframe files are read from the resources: a broken retimed_vault.csv is an error naming it; a
    /// missing one falls back to the built-in set with a warning.
    #[test]
    fn retimed_file_is_read_from_the_resources() {
        let dir = std::env::temp_dir().join(format!("polevault fmi rt {}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        write_keyframe_files(&dir);
        std::fs::remove_file(dir.join(RETIMED_REFERENCE_FILE)).unwrap();
        let uri = format!("file://{}", dir.display().to_string().replace(' ', "%20"));
        let instantiate = || {
            let rec = Recorder::default();
            let i = Instance::instantiate(
                Some("r"),
                CO_SIMULATION,
                Some(this_guid()),
                Some(&uri),
                false,
                Some(Box::new(rec.clone())),
            );
            let log = rec.0.lock().unwrap().clone();
            (i, log)
        };
        let (i, log) = instantiate();
        assert!(i.is_some());
        assert_eq!(log.len(), 1, "{log:?}");
        assert_eq!(log[0].0, Status::Warning);
        assert!(log[0].2.contains(RETIMED_REFERENCE_FILE), "{log:?}");
        std::fs::write(dir.join(RETIMED_REFERENCE_FILE), "not a reference vault\n").unwrap();
        let (i, log) = instantiate();
        assert!(i.is_none());
        assert!(log[0].2.contains(RETIMED_REFERENCE_FILE), "{log:?}");
        std::fs::write(
            dir.join(RETIMED_REFERENCE_FILE),
            include_str!("../../../resources/retimed_vault.csv"),
        )
        .unwrap();
        let (i, log) = instantiate();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(log.is_empty(), "{log:?}");
        assert_eq!(
            *i.unwrap().reference.get(ReferenceSet::Retimed),
            ReferenceVault::builtin_set(ReferenceSet::Retimed)
        );
    }

    /// The file behind the resource URI is read (percent-decoded path): no fallback warning. Whether this
    /// content parses depends on the reference-vault format; if it does not, the error names the file.

    #[test]
    fn reference_file_is_read_from_the_resource_uri() {
        let dir = std::env::temp_dir().join(format!("polevault fmi {}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(REFERENCE_FILE);
        std::fs::write(&file, "not a reference vault\n").unwrap();
        let uri = format!("file://{}", dir.display().to_string().replace(' ', "%20"));
        let rec = Recorder::default();
        let i = Instance::instantiate(
            Some("r"),
            CO_SIMULATION,
            Some(this_guid()),
            Some(&uri),
            false,
            Some(Box::new(rec.clone())),
        );
        let log = rec.0.lock().unwrap().clone();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(!log.iter().any(|m| m.2.contains("built-in")), "{log:?}");
        if i.is_none() {
            assert_eq!(log.len(), 1);
            assert!(log[0].2.contains(&file.display().to_string()), "{log:?}");
        } else {
            assert!(log.is_empty(), "{log:?}");
        }
    }
}
