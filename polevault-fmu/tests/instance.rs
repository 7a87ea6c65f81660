//! PoleVault.fmu's instance in Rust (the generic slave of `fmi2` around [`PoleVault`]), without the C
//! boundary: resources, keyframe sets and scenarios, the profile table, variable access, calculated
//! parameters, outputs in initialization mode, discarded steps, the state machine and the clock checks.

use std::sync::{Arc, Mutex};

use fmi2::{Logger, MachineState, Status, CO_SIMULATION, LAST_SUCCESSFUL_TIME, TERMINATED};
use polevault::engine::solid::ProfileTable;
use polevault::vault::{ProfileSource, ReferenceSet, ReferenceVault, Vault, VaultParams};
use polevault_fmu::{by_name, Instance, GUID, PROFILE_FILE, REFERENCE_FILE};

/// A logger that keeps every message: (status, category, text).
#[derive(Clone, Default)]
struct Recorder(Arc<Mutex<Vec<(Status, String, String)>>>);

impl Logger for Recorder {
    fn log(&self, status: Status, category: &str, message: &str) {
        self.0
            .lock()
            .unwrap()
            .push((status, category.to_owned(), message.to_owned()));
    }
}

/// An instance logging to `rec`, without resources (the built-in reference vault).
fn new(rec: &Recorder) -> Instance {
    Instance::instantiate(
        fmi2::Instantiate {
            name: Some("test"),
            fmu_type: CO_SIMULATION,
            guid: Some(GUID),
            resource_location: None,
            logging_on: false,
        },
        Some(Box::new(rec.clone())),
    )
    .expect("instantiate")
}

#[test]
fn instance_is_send() {
    fn send<T: Send>() {}
    send::<Instance>();
}

#[test]
fn an_illegal_call_moves_to_error_and_names_the_allowed_states() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert_eq!(i.machine_state(), MachineState::Error);
    let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
    assert!(
        msg.contains("not allowed in state instantiated (allowed in: initializationMode)"),
        "{msg}"
    );
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::Instantiated);
}

#[test]
fn a_start_time_the_clock_cannot_step_is_refused() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    assert_eq!(
        i.setup_experiment(false, 0.0, 1e13, false, 0.0),
        Status::Error
    );
    let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
    assert!(
        msg.starts_with("fmi2SetupExperiment: startTime = 1e13 s refused"),
        "{msg}"
    );
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.setup_experiment(false, 0.0, 1e3, false, 0.0), Status::Ok);
}

#[test]
fn unknown_categories_are_refused_and_errors_stay_on() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    let cats = [Some("logSolver".to_string())];
    assert_eq!(i.set_debug_logging(true, Ok(&cats)), Status::Ok);
    let bad = [Some("logEverything".to_string())];
    assert_eq!(i.set_debug_logging(true, Ok(&bad)), Status::Error);
    let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
    assert!(
        msg.contains("unknown log category \"logEverything\""),
        "{msg}"
    );
    assert!(msg.contains("logStatusError"), "{msg}");
}

/// A snapshot serialized and read back restores the instance exactly; a damaged one is refused.
#[test]
fn snapshots_round_trip_through_their_bytes() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 2.5), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.01, true), Status::Ok);
    let bytes = i.serialize_snapshot();
    let back = i.deserialize_snapshot(&bytes).unwrap();
    assert_eq!(i.serialize_of(&back), bytes);
    let mut x = [0.0];
    assert_eq!(
        i.get_real(Ok(&[by_name("mass.x").unwrap().vr]), Ok(&mut x)),
        Status::Ok
    );
    assert_eq!(i.do_step(0.01, 0.01, true), Status::Ok);
    assert_eq!(i.set_fmu_state(Ok(&back)), Status::Ok);
    let mut y = [0.0];
    assert_eq!(
        i.get_real(Ok(&[by_name("mass.x").unwrap().vr]), Ok(&mut y)),
        Status::Ok
    );
    assert_eq!(x[0].to_bits(), y[0].to_bits());
    let mut damaged = bytes.clone();
    *damaged.last_mut().unwrap() ^= 1;
    assert!(i
        .deserialize_snapshot(&damaged)
        .unwrap_err()
        .contains("checksum"));
}

/// The file of the `vaulter.reference` = retimed keyframe set, inside the FMU's `resources/` folder.
const RETIMED_REFERENCE_FILE: &str = ReferenceSet::Retimed.file_name();

/// Every keyframe file of `vaulter.reference` as shipped, into `dir`.
fn write_keyframe_files(dir: &std::path::Path) {
    for (set, text) in [
        (
            ReferenceSet::Drucker2018,
            include_str!("../../resources/reference_vault.csv"),
        ),
        (
            ReferenceSet::Retimed,
            include_str!("../../resources/retimed_vault.csv"),
        ),
        (
            ReferenceSet::RealTime,
            include_str!("../../resources/realtime_vault.csv"),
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
    let dir = std::env::temp_dir().join(format!("polevault fmi profile {}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // the keyframe files as shipped (so that no warning is logged)
    write_keyframe_files(&dir);
    let uri = format!("file://{}", dir.display().to_string().replace(' ', "%20"));
    let by = |n: &str| by_name(n).unwrap().vr;
    let (profile, flex) = (by("pole.profile"), by("pole.flexNumber"));
    let instantiate = || {
        let rec = Recorder::default();
        let i = Instance::instantiate(
            fmi2::Instantiate {
                name: Some("p"),
                fmu_type: CO_SIMULATION,
                guid: Some(GUID),
                resource_location: Some(&uri),
                logging_on: false,
            },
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
    let text = include_str!("../../resources/pole_profile.csv");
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
        let vr = by_name("vaulter.reference").unwrap().vr;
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
    let by = |n: &str| by_name(n).unwrap().vr;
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
            fmi2::Instantiate {
                name: Some("r"),
                fmu_type: CO_SIMULATION,
                guid: Some(GUID),
                resource_location: Some(&uri),
                logging_on: false,
            },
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
        include_str!("../../resources/retimed_vault.csv"),
    )
    .unwrap();
    let (i, log) = instantiate();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(log.is_empty(), "{log:?}");
    assert_eq!(
        *i.unwrap().model().references().get(ReferenceSet::Retimed),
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
        fmi2::Instantiate {
            name: Some("r"),
            fmu_type: CO_SIMULATION,
            guid: Some(GUID),
            resource_location: Some(&uri),
            logging_on: false,
        },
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

#[test]
fn a_failed_set_changes_nothing() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    let st = i.set_real(Ok(&[1, 2, 9999]), Ok(&[5.0, 0.03, 1.0]));
    assert_eq!(st, Status::Error);
    assert_eq!(*i.model().params(), VaultParams::default());
    assert!(rec.0.lock().unwrap().last().unwrap().2.contains("9999"));
}

/// A step that cannot be taken: an external driver asks the connector for a 1.5 m jump in 10 ms.

#[test]
fn outputs_in_initialization_mode_and_parameter_errors_name_the_variable() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    let mut y = [0.0];
    assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y)), Status::Ok);
    // Thicker wall than radius: the preview vault and fmi2ExitInitializationMode refuse it.
    assert_eq!(i.set_real(Ok(&[3]), Ok(&[0.05])), Status::Ok);
    assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y)), Status::Error);
    let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
    assert!(msg.contains("pole.thickness (vr 3)"), "{msg}");
    assert_eq!(i.machine_state(), MachineState::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.set_integer(Ok(&[7]), Ok(&[1])), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
    assert!(
        msg.starts_with("fmi2ExitInitializationMode: parameter pole.nElements (vr 7)"),
        "{msg}"
    );
}

#[test]
fn calculated_parameters_follow_the_parameters() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    let mut ei = [0.0];
    assert_eq!(i.get_real(Ok(&[100]), Ok(&mut ei)), Status::Ok);
    assert_eq!(i.set_real(Ok(&[6]), Ok(&[2.0 * 37.5e9])), Status::Ok);
    let mut ei2 = [0.0];
    assert_eq!(i.get_real(Ok(&[100]), Ok(&mut ei2)), Status::Ok);
    assert!((ei2[0] / ei[0] - 2.0).abs() < 1e-12);
}

#[test]
fn a_failed_step_is_discarded_and_recoverable() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    assert_eq!(i.set_integer(Ok(&[13]), Ok(&[2])), Status::Ok); // vaulter.motionSource = external
    assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 2.5), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let mut x0 = [0.0];
    assert_eq!(i.get_real(Ok(&[200]), Ok(&mut x0)), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.01, true), Status::Ok);
    let saved = i.snapshot();
    let mut y0 = [0.0];
    assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y0)), Status::Ok);

    assert_eq!(i.set_real(Ok(&[200]), Ok(&[x0[0] + 1.5])), Status::Ok);
    assert_eq!(i.do_step(0.01, 0.01, true), Status::Discard);
    assert_eq!(i.machine_state(), MachineState::StepFailed);
    let last = rec.0.lock().unwrap().last().unwrap().clone();
    assert_eq!(last.0, Status::Discard);
    assert_eq!(last.1, "logStatusWarning");
    assert!(
        last.2.starts_with("fmi2DoStep: step from 0.01 s"),
        "{}",
        last.2
    );

    let mut t = 0.0;
    assert_eq!(
        i.get_real_status(LAST_SUCCESSFUL_TIME, Ok(&mut t)),
        Status::Ok
    );
    assert_eq!(t, 0.01);
    let mut term = 0;
    assert_eq!(i.get_boolean_status(TERMINATED, Ok(&mut term)), Status::Ok);
    assert_eq!(term, 0, "a discarded step does not terminate the instance");
    // The state is that of the start of the step.
    let mut y1 = [0.0];
    assert_eq!(i.get_real(Ok(&[301]), Ok(&mut y1)), Status::Ok);
    assert_eq!(y1[0].to_bits(), y0[0].to_bits());
    // No DoStep from stepFailed (it moves to error); restoring a state recovers.
    assert_eq!(i.do_step(0.01, 0.01, true), Status::Error);
    assert_eq!(i.machine_state(), MachineState::Error);
    assert_eq!(i.set_fmu_state(Ok(&saved)), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::StepComplete);
    assert_eq!(i.do_step(0.01, 0.01, true), Status::Ok);
    assert_eq!(i.get_boolean_status(TERMINATED, Ok(&mut term)), Status::Ok);
    assert_eq!(term, 0);
    // fmi2Terminate is allowed after a discarded step.
    assert_eq!(i.set_real(Ok(&[200]), Ok(&[x0[0] + 1.5])), Status::Ok);
    assert_eq!(i.do_step(0.02, 0.01, true), Status::Discard);
    assert_eq!(i.terminate(), Status::Ok);
}

#[test]
fn a_step_whose_end_the_clock_cannot_resolve_is_an_error() {
    let rec = Recorder::default();
    let mut i = new(&rec);
    assert_eq!(i.setup_experiment(false, 0.0, 0.0, false, 0.0), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 1e13, true), Status::Error);
    let msg = rec.0.lock().unwrap().last().unwrap().2.clone();
    assert!(msg.starts_with("fmi2DoStep: the step's end"), "{msg}");
    assert!(msg.contains("solver.timeStep"), "{msg}");
}

/// `vaulter.applyScenario` = true: the parameters of the keyframe set's `# scenario:` line (read from the
/// resources by the vault's one parser) take the scenario's values unless the importer set them; the values
/// read back are the ones the vault is built with, and a scenario changed in the resources changes them.
#[test]
fn apply_scenario_takes_the_scenario_from_the_resources_unless_the_importer_sets_a_parameter() {
    let dir = std::env::temp_dir().join(format!("polevault fmi scenario {}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for set in ReferenceSet::ALL {
        let text = match set {
            ReferenceSet::Drucker2018 => include_str!("../../resources/reference_vault.csv"),
            ReferenceSet::Retimed => include_str!("../../resources/retimed_vault.csv"),
            ReferenceSet::RealTime => include_str!("../../resources/realtime_vault.csv"),
        };
        std::fs::write(dir.join(set.file_name()), text).unwrap();
    }
    let uri = format!("file://{}", dir.display().to_string().replace(' ', "%20"));
    let by = |n: &str| by_name(n).unwrap().vr;
    let run = |e: Option<f64>| {
        let rec = Recorder::default();
        let mut i = Instance::instantiate(
            fmi2::Instantiate {
                name: Some("s"),
                fmu_type: CO_SIMULATION,
                guid: Some(GUID),
                resource_location: Some(&uri),
                logging_on: false,
            },
            Some(Box::new(rec.clone())),
        )
        .unwrap();
        assert_eq!(
            i.set_integer(
                Ok(&[by("vaulter.reference")]),
                Ok(&[ReferenceSet::RealTime as i32])
            ),
            Status::Ok
        );
        assert_eq!(
            i.set_boolean(Ok(&[by("vaulter.applyScenario")]), Ok(&[1])),
            Status::Ok
        );
        if let Some(e) = e {
            assert_eq!(i.set_real(Ok(&[by("pole.E")]), Ok(&[e])), Status::Ok);
        }
        assert_eq!(i.setup_experiment(false, 0.0, 0.0, false, 0.0), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        let mut x = [0.0; 3];
        let vrs = [by("pole.length"), by("pole.E"), by("vaulter.maxPower")];
        assert_eq!(i.get_real(Ok(&vrs), Ok(&mut x)), Status::Ok);
        let st = i.exit_initialization_mode();
        let log = rec.0.lock().unwrap().clone();
        (x, st, log)
    };
    // The scenario as the vault reads it.
    let mut want = VaultParams::default();
    want.apply_scenario(&ReferenceVault::builtin_set(ReferenceSet::RealTime))
        .unwrap();
    let (x, st, log) = run(None);
    assert_eq!(x, [want.pole_length, want.pole_e, want.vaulter_max_power]);
    assert_eq!(st, Status::Ok, "{log:?}");
    // pole.E set by the importer stays; the rest of the scenario applies; the warning names pole.E only.
    let (x, st, log) = run(Some(30e9));
    assert_eq!(x, [want.pole_length, 30e9, want.vaulter_max_power]);
    assert_eq!(st, Status::Warning);
    assert!(
        log.last().unwrap().2.contains("pole.E = 30000000000"),
        "{log:?}"
    );
    assert!(!log.last().unwrap().2.contains("pole.length"), "{log:?}");
    // A scenario changed in the resources changes what the FMU applies.
    let text = include_str!("../../resources/realtime_vault.csv")
        .replace("pole.length=4.4", "pole.length=4.5");
    assert_ne!(
        text,
        include_str!("../../resources/realtime_vault.csv"),
        "the shipped scenario names pole.length=4.4"
    );
    std::fs::write(dir.join(ReferenceSet::RealTime.file_name()), text).unwrap();
    let (x, _, _) = run(None);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(x[0], 4.5);
}
