//! `<ModelStructure>` checked against what the outputs actually depend on: an input set
//! without a step changes no output; each calculated parameter moves with exactly the parameters it declares.

use fmi2::{Logger, Status, CO_SIMULATION};
use polevault::vault::{ParamKind, VaultParams, PARAMETERS};
use polevault_fmu::description::{model_structure, CALCULATED_DEPENDENCIES};
use polevault_fmu::variables::{Binding, Causality, VarType};
use polevault_fmu::{by_name, Instance, GUID, VARIABLES};

struct Quiet;
impl Logger for Quiet {
    fn log(&self, _: Status, _: &str, _: &str) {}
}

fn vr(name: &str) -> u32 {
    by_name(name).unwrap().vr
}

fn instance() -> Instance {
    Instance::instantiate(
        fmi2::Instantiate {
            name: Some("s"),
            fmu_type: CO_SIMULATION,
            guid: Some(GUID),
            resource_location: None,
            logging_on: false,
        },
        Some(Box::new(Quiet)),
    )
    .unwrap()
}

fn real_outputs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect()
}

fn read(i: &mut Instance, vrs: &[u32]) -> Vec<u64> {
    let mut v = vec![0.0; vrs.len()];
    assert_eq!(i.get_real(Ok(vrs), Ok(&mut v)), Status::Ok);
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn every_output_declares_no_direct_dependency() {
    let s = model_structure();
    let n_out = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .count();
    assert_eq!(s.outputs.len(), n_out);
    assert!(s.outputs.iter().all(|(_, d)| d.is_empty()));
    let xml = polevault_fmu::model_description_xml();
    assert_eq!(
        xml.matches("<Unknown index=").count(),
        s.outputs.len() + s.initial_unknowns.len()
    );
    // ... and the constants among the calculated parameters (the valid band) depend on nothing either.
    let constants = VARIABLES
        .iter()
        .filter(|v| matches!(v.binding, Binding::Constant(_)))
        .count();
    assert_eq!(constants, 2);
    assert_eq!(xml.matches("dependencies=\"\"").count(), n_out + constants);
}

/// Inputs set after a step, before the next: every output reads back bit for bit (dependencies="").
#[test]
fn inputs_change_no_output_before_the_next_step() {
    for external in [true, false] {
        let mut i = instance();
        if external {
            assert_eq!(
                i.set_integer(Ok(&[vr("vaulter.motionSource")]), Ok(&[2])),
                Status::Ok
            );
        }
        assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 2.5), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        for k in 0..5 {
            assert_eq!(i.do_step(k as f64 * 0.01, 0.01, false), Status::Ok);
        }
        let outs = real_outputs();
        let before = read(&mut i, &outs);
        let mut b = [0];
        assert_eq!(
            i.get_boolean(Ok(&[vr("vault.released")]), Ok(&mut b)),
            Status::Ok
        );
        assert_eq!(
            i.set_real(Ok(&[vr("input.xRel"), vr("input.yRel")]), Ok(&[-0.5, 0.1])),
            Status::Ok
        );
        assert_eq!(
            i.set_real_input_derivatives(
                Ok(&[vr("input.xRel"), vr("input.yRel")]),
                Ok(&[1, 1]),
                Ok(&[3.0, -2.0])
            ),
            Status::Ok
        );
        assert_eq!(
            i.set_boolean(Ok(&[vr("input.release")]), Ok(&[1])),
            Status::Ok
        );
        assert_eq!(read(&mut i, &outs), before, "external {external}");
        let mut b2 = [0];
        assert_eq!(
            i.get_boolean(Ok(&[vr("vault.released")]), Ok(&mut b2)),
            Status::Ok
        );
        assert_eq!(b, b2);
        // …and they act through the step.
        assert_eq!(i.do_step(0.05, 0.01, false), Status::Ok);
        assert_ne!(read(&mut i, &outs), before);
    }
}

/// Each calculated parameter changes only when a parameter it declares changes, and every declared parameter
/// changes it at one of four probe points: the default (beam) pole; a beam pole calibrated to a flex number,
/// tapered, with a stiffer middle, pre-bent and tested on inset supports; the continuum pole given by E and
/// calibrated to a flex number — together they make every structural dependency live.
#[test]
fn calculated_parameters_depend_on_exactly_their_declared_parameters() {
    let mut live = VaultParams::default();
    for (name, value) in [
        ("pole.stiffnessFrom", "flexNumber"),
        ("pole.flexTarget", "16"),
        ("pole.radiusTipRatio", "0.9"),
        ("pole.thicknessTipRatio", "0.9"),
        ("pole.stiffnessBump", "0.2"),
        ("pole.preBend", "0.05"),
        ("flexTest.overhang", "0.1"),
    ] {
        live.set_by_name(name, value).unwrap();
    }
    live.validate().unwrap();
    // Coarse continuum meshes keep the flex tests quick; the second is calibrated to a flex number.
    let mut continuum = VaultParams::default();
    for (name, value) in [
        ("pole.model", "continuum"),
        ("pole.nCirc", "8"),
        ("pole.nAxial", "10"),
    ] {
        continuum.set_by_name(name, value).unwrap();
    }
    continuum.validate().unwrap();
    let mut continuum_flex = continuum.clone();
    for (name, value) in [
        ("pole.stiffnessFrom", "flexNumber"),
        ("pole.flexTarget", "16"),
    ] {
        continuum_flex.set_by_name(name, value).unwrap();
    }
    let calculated: Vec<_> = CALCULATED_DEPENDENCIES
        .iter()
        .filter_map(|(name, deps)| match by_name(name).unwrap().binding {
            Binding::Calculated(get) => Some((*name, *deps, get)),
            // a constant of the model: it depends on no parameter
            Binding::Constant(_) => {
                assert!(deps.is_empty(), "{name}");
                None
            }
            _ => panic!("{name} is not a calculated parameter"),
        })
        .collect();
    let values = |p: &VaultParams| {
        let c = polevault_fmu::variables::Calculated::of(p).unwrap();
        calculated
            .iter()
            .map(|(_, _, get)| get(&c))
            .collect::<Vec<f64>>()
    };
    let mut changed_somewhere = vec![vec![false; PARAMETERS.len()]; calculated.len()];
    for base in [&VaultParams::default(), &live, &continuum, &continuum_flex] {
        let c0 = values(base);
        for (j, info) in PARAMETERS.iter().enumerate() {
            let Some(w) = by_name(info.name) else {
                continue;
            };
            let Binding::Param { get: pget, set, .. } = w.binding else {
                continue;
            };
            let x0 = pget(base);
            let x1 = match info.kind {
                ParamKind::Enumeration(..) => 3.0 - x0,
                ParamKind::Integer => x0 + 2.0,
                _ if x0 == 0.0 => 0.01,
                _ => x0 * 0.99,
            };
            let mut p = base.clone();
            if set(&mut p, x1).is_err() || p.validate().is_err() {
                continue;
            }
            let c1 = values(&p);
            for (k, (name, deps, _)) in calculated.iter().enumerate() {
                let changed = c1[k] != c0[k];
                assert!(
                    !changed || deps.contains(&info.name),
                    "{name} changes on {} ({x0} -> {x1}), which it does not declare",
                    info.name
                );
                changed_somewhere[k][j] |= changed;
            }
        }
    }
    for (k, (name, deps, _)) in calculated.iter().enumerate() {
        for (j, info) in PARAMETERS.iter().enumerate() {
            if by_name(info.name).is_none() {
                continue;
            }
            assert_eq!(
                changed_somewhere[k][j],
                deps.contains(&info.name),
                "{name} declares {} but changes with it at no probe point",
                info.name
            );
        }
    }
}
