//! Every parameter and input of Vaulter.fmu, set to a value other than its start, survives a serialized FMU
//! state of the generic layer: read back bit for bit in a fresh instance, in initialization mode and after it.

use fmi2::{Causality, Status, VarType, CO_SIMULATION};
use vaulter::{Instance, GUID, VARIABLES};

fn fresh() -> Instance {
    Instance::instantiate(
        fmi2::Instantiate {
            name: Some("v"),
            fmu_type: CO_SIMULATION,
            guid: Some(GUID),
            resource_location: None,
            logging_on: false,
        },
        None,
    )
    .unwrap()
}

/// Every parameter and input with its new value (as f64).
fn changed() -> Vec<(u32, VarType, f64)> {
    VARIABLES
        .iter()
        .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
        .map(|v| {
            let s = v.binding.start.unwrap();
            let x = match v.ty {
                VarType::Real => match (v.min, v.max) {
                    (_, Some(hi)) if s * 1.05 > hi => s * 0.95,
                    _ => s * 1.05 + 0.01,
                },
                VarType::Boolean => 1.0 - s,
                // both enumerations have an item 2 and start elsewhere or at 2 (then 1)
                VarType::Enumeration(_) | VarType::Integer => {
                    if s == 2.0 {
                        1.0
                    } else {
                        2.0
                    }
                }
            };
            (v.vr, v.ty, x)
        })
        .collect()
}

fn read(i: &mut Instance, vars: &[(u32, VarType, f64)]) -> Vec<f64> {
    vars.iter()
        .map(|&(vr, ty, _)| match ty {
            VarType::Real => {
                let mut x = [0.0];
                assert_eq!(i.get_real(Ok(&[vr]), Ok(&mut x)), Status::Ok);
                x[0]
            }
            VarType::Boolean => {
                let mut x = [0];
                assert_eq!(i.get_boolean(Ok(&[vr]), Ok(&mut x)), Status::Ok);
                f64::from(x[0])
            }
            _ => {
                let mut x = [0];
                assert_eq!(i.get_integer(Ok(&[vr]), Ok(&mut x)), Status::Ok);
                f64::from(x[0])
            }
        })
        .collect()
}

#[test]
fn every_parameter_and_input_survives_a_serialized_state() {
    let vars = changed();
    assert_eq!(
        vars.len(),
        VARIABLES
            .iter()
            .filter(|v| v.causality != Causality::Output)
            .count()
    );
    let mut i = fresh();
    for &(vr, ty, x) in &vars {
        let st = match ty {
            VarType::Real => i.set_real(Ok(&[vr]), Ok(&[x])),
            VarType::Boolean => i.set_boolean(Ok(&[vr]), Ok(&[x as i32])),
            _ => i.set_integer(Ok(&[vr]), Ok(&[x as i32])),
        };
        assert_eq!(st, Status::Ok, "vr {vr} = {x}");
    }
    assert_eq!(i.setup_experiment(false, 0.0, 0.0, false, 0.0), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    let want: Vec<f64> = vars.iter().map(|v| v.2).collect();
    assert_eq!(read(&mut i, &vars), want);
    for initialized in [false, true] {
        if initialized {
            assert!(i.exit_initialization_mode() <= Status::Warning);
        }
        let bytes = i.serialize_snapshot();
        let mut j = fresh();
        let snap = j.deserialize_snapshot(&bytes).unwrap();
        assert_eq!(j.set_fmu_state(Ok(&snap)), Status::Ok);
        let got = read(&mut j, &vars);
        for ((vr, _, _), (a, b)) in vars.iter().zip(got.iter().zip(&want)) {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "vr {vr} (initialized: {initialized})"
            );
        }
        assert_eq!(j.serialize_snapshot(), bytes);
    }
}
