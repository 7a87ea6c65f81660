//! PoleVault's part of an FMU state ([`save`], [`load`]): the bytes after the generic frame of `fmi2`
//! (magic, version, GUID, checksum, state machine and times). Layout (little-endian): the parameters
//! (`VaultParams::write`, each once), the inputs with their derivatives, fmi2Terminated, the outputs at the
//! start of the last step, then the vault's body (`Vault::write_body`, the vault without its parameters) if
//! there is one.
//!
//! What is read back is validated like the values it replaces: parameters as fmi2SetReal / fmi2SetInteger
//! and — when it holds a vault — as fmi2ExitInitializationMode would (the error names the FMI variable);
//! times finite, ordered, and resolvable by the clock at the solver time step. Logging settings are not part
//! of the state.

use fmi2::{Context, MachineState};
use polevault::vault::serial::{Fields, Reader, Writer};
use polevault::vault::{ParamKind, Vault, VaultParams, PARAMETERS, STATE_VERSION};

use crate::model::{check_clock, describe, PoleVault};
use crate::variables;

/// Version of the serialized layout: THE state version of the vault and FMU states.
pub const FORMAT_VERSION: u32 = STATE_VERSION;

/// THE field order of the payload between the parameters and the vault, for writing and reading.
fn fields(f: &mut impl Fields, s: &mut PoleVault) -> Result<(), String> {
    let i = &mut s.inputs;
    f.f64("input.xRel", &mut i.value[0])?;
    f.f64("input.yRel", &mut i.value[1])?;
    f.f64("der(input.xRel)", &mut i.rate[0])?;
    f.f64("der(input.yRel)", &mut i.rate[1])?;
    f.f64("input time", &mut i.t_set)?;
    f.bool("input.release", &mut i.release)?;
    f.bool("der(input.xRel) given", &mut i.rate_given[0])?;
    f.bool("der(input.yRel) given", &mut i.rate_given[1])?;
    f.f64_array("second derivatives of input.xRel, input.yRel", &mut i.acc)?;
    f.bool("second derivative of input.xRel given", &mut i.acc_given[0])?;
    f.bool("second derivative of input.yRel given", &mut i.acc_given[1])?;
    f.bool("terminated", &mut s.terminate_requested)?;
    f.bool("vaulter.applyScenario", &mut s.apply_scenario)?;
    f.u64("parameters set by the importer", &mut s.host_set)?;
    let mut has_start = !s.step_start.1.is_empty();
    f.bool("step start present", &mut has_start)?;
    if has_start {
        s.step_start
            .1
            .resize(variables::real_outputs().count(), 0.0);
        f.f64("step start time", &mut s.step_start.0)?;
        f.f64s("step start outputs", &mut s.step_start.1)?;
    } else {
        s.step_start = (0.0, Vec::new());
    }
    Ok(())
}

/// Appends the model's bytes to `out`.
pub fn save(m: &PoleVault, out: &mut Vec<u8>) {
    let mut w = Writer(std::mem::take(out));
    m.params.write(&mut w);
    let mut copy = PoleVault {
        vault: None,
        preview: None,
        calc: None,
        ..m.clone()
    };
    fields(&mut w, &mut copy).expect("writing cannot fail");
    match &m.vault {
        Some(v) => {
            w.bool(true);
            v.write_body(&mut w);
        }
        None => w.bool(false),
    }
    *out = w.0;
}

/// The model of `bytes` on the resources of `fresh`; every malformed value is an error naming it.
pub fn load(fresh: &PoleVault, bytes: &[u8], cx: &Context) -> Result<PoleVault, String> {
    let mut r = Reader::new(bytes);
    let params = VaultParams::read(&mut r)?;
    let mut m = PoleVault {
        params,
        ..fresh.clone()
    };
    fields(&mut r, &mut m)?;
    if m.host_set >> PARAMETERS.len() != 0 {
        return Err(format!(
            "parameters set by the importer: {:#x} names more than the {} parameters",
            m.host_set,
            PARAMETERS.len()
        ));
    }
    let has_vault = r.bool("vault present")?;
    // Parameters as fmi2SetReal / fmi2SetInteger accept them: reals finite (counts and items are checked by
    // reading them).
    for info in PARAMETERS {
        let v = (info.get)(&m.params);
        if info.kind == ParamKind::Real && !v.is_finite() {
            return Err(format!(
                "parameter {} (vr {}): {v} is not finite",
                info.name, info.vr
            ));
        }
    }
    if has_vault {
        // As fmi2ExitInitializationMode would (read_body checks again): the parameters before the times, which
        // are checked against the solver time step.
        m.params.validate().map_err(|e| describe(&e))?;
    }
    validate_times(&m, cx)?;
    if has_vault {
        let reference = m.reference.get(m.params.vaulter_reference).clone();
        let v = Vault::read_body(&mut r, m.params.clone(), reference).map_err(|e| describe(&e))?;
        // The vault runs on the experiment's clock (to within the end of its last internal step).
        if (v.time() - cx.time).abs() > m.params.solver_time_step || v.time().is_nan() {
            return Err(format!(
                "vault time {} s is not the FMU time {} s",
                v.time(),
                cx.time
            ));
        }
        m.vault = Some(v);
    }
    r.finish("the payload")?;
    let needs_vault = matches!(
        cx.machine,
        MachineState::StepComplete | MachineState::StepFailed | MachineState::Terminated
    );
    if needs_vault && m.vault.is_none() {
        return Err(format!("state {} without a vault", cx.machine.name()));
    }
    Ok(m)
}

/// The inputs and times as fmi2SetupExperiment and fmi2DoStep would leave them: finite, in order, and
/// resolvable at the solver time step.
fn validate_times(m: &PoleVault, cx: &Context) -> Result<(), String> {
    let i = &m.inputs;
    for (name, v) in [
        ("input.xRel", i.value[0]),
        ("input.yRel", i.value[1]),
        ("der(input.xRel)", i.rate[0]),
        ("der(input.yRel)", i.rate[1]),
        ("second derivative of input.xRel", i.acc[0]),
        ("second derivative of input.yRel", i.acc[1]),
        ("input time", i.t_set),
        ("step start time", m.step_start.0),
    ] {
        if !v.is_finite() {
            return Err(format!("{name}: {v} is not finite"));
        }
    }
    let (t_start, values) = &m.step_start;
    if !values.is_empty() && (*t_start >= cx.time || values.iter().any(|x| !x.is_finite())) {
        return Err(format!(
            "the outputs at the start of the last step (t = {t_start} s) are not finite or not before the time {} s",
            cx.time
        ));
    }
    check_clock("startTime", cx.start_time, &m.params)
        .and_then(|()| check_clock("time", cx.time, &m.params))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Instance;
    use fmi2::CO_SIMULATION;

    /// A stepped instance, its snapshot serialized.
    fn sample() -> (Instance, Vec<u8>) {
        let mut i = Instance::instantiate(
            fmi2::Instantiate {
                name: Some("s"),
                fmu_type: CO_SIMULATION,
                guid: Some(crate::GUID),
                resource_location: None,
                logging_on: false,
            },
            None,
        )
        .unwrap();
        let by = |n: &str| variables::by_name(n).unwrap().vr;
        assert_eq!(
            i.set_real(Ok(&[by("pole.E")]), Ok(&[36.52e9])),
            fmi2::Status::Ok
        );
        assert_eq!(
            i.set_integer(Ok(&[by("vaulter.motionSource")]), Ok(&[2])),
            fmi2::Status::Ok
        );
        assert_eq!(
            i.setup_experiment(false, 0.0, 0.0, true, 2.5),
            fmi2::Status::Ok
        );
        assert_eq!(i.enter_initialization_mode(), fmi2::Status::Ok);
        assert_eq!(i.exit_initialization_mode(), fmi2::Status::Ok);
        assert_eq!(
            i.set_real_input_derivatives(Ok(&[by("input.yRel")]), Ok(&[1]), Ok(&[-1.5])),
            fmi2::Status::Ok
        );
        assert_eq!(
            i.set_boolean(Ok(&[by("input.release")]), Ok(&[1])),
            fmi2::Status::Ok
        );
        assert_eq!(i.do_step(0.0, 0.01, true), fmi2::Status::Ok);
        let b = i.serialize_snapshot();
        (i, b)
    }

    #[test]
    fn round_trip() {
        let (i, b) = sample();
        let s = i.deserialize_snapshot(&b).unwrap();
        assert_eq!(s.model().params, i.model().params);
        assert_eq!(s.model().inputs, i.model().inputs);
        assert_eq!(i.serialize_of(&s), b);
    }

    #[test]
    fn rejects_damaged_buffers() {
        let (i, b) = sample();
        for n in [0, 7, 8, 20, b.len() - 1] {
            assert!(i.deserialize_snapshot(&b[..n]).is_err(), "truncated to {n}");
        }
        let mut longer = b.clone();
        longer.push(0);
        assert!(i.deserialize_snapshot(&longer).is_err());
        let mut flipped = b.clone();
        let last = flipped.len() - 1;
        flipped[last] ^= 1;
        assert!(i
            .deserialize_snapshot(&flipped)
            .unwrap_err()
            .contains("checksum"));
        let mut foreign = b.clone();
        foreign[20] ^= 0x20; // inside the GUID
        assert!(i
            .deserialize_snapshot(&foreign)
            .unwrap_err()
            .contains("GUID"));
        let mut version = b.clone();
        version[8] = 99;
        assert!(i
            .deserialize_snapshot(&version)
            .unwrap_err()
            .contains("version"));
        assert!(i.deserialize_snapshot(b"PVFMUST\0garbage").is_err());
    }
}
