//! The parameter set of one vault: pole, vaulter, control, initial conditions and solver settings, declared
//! ONCE in [`for_each_parameter!`]. Defaults are the paper's (Drücker et al. 2018, Tables 2 and 3, Eq. 4,
//! section 2.4).
//!
//! # One declaration per parameter
//! Each entry of [`for_each_parameter!`] gives the Rust field and its type, the default, the public (FMI)
//! name, the value reference, the unit, the valid range and the description. From that one list are
//! generated: the [`VaultParams`] struct and its documentation, `Default`, [`VaultParams::validate`] (errors
//! name the parameter by its public name), the binary serialisation both ways, the text keys of
//! [`VaultParams::set_by_name`] (the example's command line), [`PARAMETERS`] (the list that documentation
//! tools read), and — by the same macro, called back from [`crate::fmi`] — the FMU's parameter variables.
//! Adding a parameter is one edit: one more entry.
//!
//! Forgetting a place is impossible by construction, not by a test: every generated place expands the same
//! `$( … )*` repetition over the same entries, so a field exists in the struct exactly when it is written,
//! read, validated, defaulted and published. The reader builds the struct with a literal that names every
//! field and no `..Default::default()` fill, and the writer destructures `let VaultParams { a, b, … } = self`
//! without `..`: a field added to the struct by hand outside the list is a compile error in both.
//!
//! # Naming rule
//! The public name is dotted and hierarchical, each part lowerCamelCase (`pole.nElements`, `solver.timeStep`,
//! `pole.E`). The Rust field is its snake case, mechanically: every `.` becomes `_`, every upper-case letter
//! becomes `_` + its lower case (no `_` at the start of a part, none doubled). So `pole.nElements` →
//! `pole_n_elements`, `pole.E` → `pole_e`, `solver.rhoInf` → `solver_rho_inf`. [`field_name_of`] implements
//! the rule and a test checks it for every parameter.
//!
//! # Files
//! - `value`: what a value is — [`ParamKind`], [`Range`], the [`ParamValue`] trait for reals and counts.
//! - `enums`: the enumerated parameters ([`MotionSource`], [`PoleModel`], …) as [`ParamValue`]s.
//! - `list`: THE list [`for_each_parameter!`] and what it generates ([`VaultParams`], [`PARAMETERS`], …).
//! - `checks`: the checks across parameters that [`VaultParams::validate`] ends with.
//!
//! The pole built from the parameters (its profile, mesh, material and flex test) is `super::profile`.

mod checks;
mod enums;
mod list;
mod value;

pub use checks::MAX_PRE_BEND;
pub use enums::{
    Interpolation, MotionSource, PoleModel, PoleVelocity, ProfileSource, ReferenceSet,
    StiffnessFrom,
};
pub use list::{field_name_of, ParamInfo, VaultParams, PARAMETERS};
pub use value::{ParamKind, ParamValue, Range};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vault::error::VaultError;
    use crate::vault::serial::{Reader, Writer};

    /// A value of every parameter that differs from its default and is valid.
    /// `pole.model` stays `beam`: the continuum refuses the losses and the flex-test overhang that this
    /// changes (it is covered by [`continuum_changed`]).
    pub(crate) fn all_changed() -> VaultParams {
        let mut p = VaultParams::default();
        // The profile table replaces the taper and bump changed here: continuum_changed takes it.
        for info in PARAMETERS
            .iter()
            .filter(|i| i.name != "pole.model" && i.name != "pole.profile")
        {
            let d = (info.get)(&p);
            let v = match info.kind {
                ParamKind::Real => {
                    let r = info.range;
                    let v = if d == 0.0 { 0.1 } else { d * 0.9 };
                    assert!(r.contains(v), "{}", info.name);
                    v
                }
                ParamKind::Integer => d + 2.0,
                ParamKind::Enumeration(_, items) => {
                    f64::from(items.iter().find(|(_, i)| f64::from(*i) != d).unwrap().1)
                }
            };
            (info.set)(&mut p, v).unwrap();
        }
        p
    }

    /// The continuum pole with its mesh parameters changed (losses and overhang neutral, as it requires), on
    /// a profile table.
    pub(crate) fn continuum_changed() -> VaultParams {
        let mut p = VaultParams::default();
        for (name, value) in [
            ("pole.model", "continuum"),
            ("pole.nCirc", "26"),
            ("pole.nWall", "2"),
            ("pole.nAxial", "40"),
            ("pole.profile", "table"),
        ] {
            p.set_by_name(name, value).unwrap();
        }
        p.pole_profile_table = Some(
            crate::engine::solid::ProfileTable::new(&[
                [0.0, 1.0, 1.0, 1.0],
                [0.4, 1.0, 1.1, 1.2],
                [1.0, 0.9, 0.9, 1.0],
            ])
            .unwrap(),
        );
        p
    }

    #[test]
    fn field_names_are_the_snake_case_of_the_public_names() {
        for info in PARAMETERS {
            assert_eq!(info.field, field_name_of(info.name), "{}", info.name);
        }
        assert_eq!(field_name_of("pole.E"), "pole_e");
        assert_eq!(field_name_of("solver.rhoInf"), "solver_rho_inf");
    }

    #[test]
    fn parameters_are_in_value_reference_order_with_unique_names() {
        for w in PARAMETERS.windows(2) {
            assert!(w[0].vr < w[1].vr, "{} / {}", w[0].name, w[1].name);
        }
        let mut names: Vec<_> = PARAMETERS.iter().map(|p| p.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), PARAMETERS.len());
    }

    #[test]
    fn defaults_are_valid_and_every_range_is_enforced_under_the_public_name() {
        VaultParams::default().validate().unwrap();
        for info in PARAMETERS {
            let bad = match (info.kind, info.range.lower(), info.range.upper()) {
                (ParamKind::Enumeration(..), ..) => continue,
                (_, Some(lo), _) => lo - 1.0,
                (_, None, Some(hi)) => hi + 1.0,
                (_, None, None) => f64::NAN,
            };
            let mut p = VaultParams::default();
            if (info.set)(&mut p, bad).is_err() {
                continue; // a count cannot even hold it
            }
            match p.validate() {
                Err(VaultError::InvalidParameter { name, msg }) => {
                    assert_eq!(name, info.name);
                    assert!(msg.contains("must"), "{msg}");
                }
                other => panic!("{}: {other:?}", info.name),
            }
        }
        let p = VaultParams {
            pole_thickness: 0.03,
            ..VaultParams::default()
        };
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("pole.thickness"));
        // The continuum needs a hollow tip too: a wall that fills the tapered tip section (exactly: binary
        // fractions) is refused by name; the beam takes it (a solid rod there).
        let solid_tip = |model| VaultParams {
            pole_model: model,
            pole_radius: 0.03125,
            pole_thickness: 0.015625,
            pole_radius_tip_ratio: 0.5,
            ..VaultParams::default()
        };
        assert!(solid_tip(PoleModel::Beam).validate().is_ok());
        match solid_tip(PoleModel::Continuum).validate() {
            Err(VaultError::InvalidParameter { name, msg }) => {
                assert_eq!(name, "pole.thicknessTipRatio");
                assert!(msg.contains("hollow section at the tip"), "{msg}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn every_field_round_trips_through_the_serialised_form() {
        let (p, c) = (all_changed(), continuum_changed());
        for info in PARAMETERS {
            let d = (info.get)(&VaultParams::default()).to_bits();
            assert!(
                (info.get)(&p).to_bits() != d || (info.get)(&c).to_bits() != d,
                "{} is not changed by either set",
                info.name
            );
        }
        for q in [&p, &c] {
            q.validate().unwrap();
            let mut w = Writer::default();
            q.write(&mut w);
            let mut r = Reader::new(&w.0);
            assert_eq!(&VaultParams::read(&mut r).unwrap(), q);
            r.finish("parameters").unwrap();
        }
        let mut w = Writer::default();
        p.write(&mut w);
        let mut short = Reader::new(&w.0[..w.0.len() - 1]);
        assert!(VaultParams::read(&mut short)
            .unwrap_err()
            .contains("profile table stations"));
        // cut inside the parameters: the error names the last one
        let mut w = Writer::default();
        p.write(&mut w);
        let mut short = Reader::new(&w.0[..w.0.len() - 5]);
        assert!(VaultParams::read(&mut short)
            .unwrap_err()
            .contains(PARAMETERS.last().unwrap().name));
        // and inside the table
        let mut w = Writer::default();
        c.write(&mut w);
        let mut short = Reader::new(&w.0[..w.0.len() - 1]);
        assert!(VaultParams::read(&mut short)
            .unwrap_err()
            .contains("profile table station"));
    }

    #[test]
    fn text_keys_are_the_public_names() {
        let mut p = VaultParams::default();
        p.set_by_name("pole.E", "36e9").unwrap();
        p.set_by_name("pole.initialVelocity", "atRest").unwrap();
        p.set_by_name("pole.nElements", "12").unwrap();
        p.set_by_name("vaulter.motionSource", "2").unwrap();
        assert_eq!(p.pole_e, 36e9);
        assert_eq!(p.pole_initial_velocity, PoleVelocity::AtRest);
        assert_eq!(p.pole_n_elements, 12);
        assert_eq!(p.vaulter_motion_source, MotionSource::External);
        let e = p.set_by_name("control.interpolation", "cubic").unwrap_err();
        assert!(e.to_string().contains("control.interpolation"), "{e}");
        assert!(
            e.to_string().contains("1 = linear, 2 = monotoneCubic"),
            "{e}"
        );
        assert!(p.set_by_name("E", "1").is_err());
    }

    #[test]
    fn counts_and_items_are_checked_not_truncated() {
        assert_eq!(usize::from_f64(-1.0).unwrap_err(), "-1 is negative");
        assert!(usize::from_f64(2.5).is_err());
        assert_eq!(
            MotionSource::from_f64(7.0).unwrap_err(),
            "7 is not an item of MotionSource (1 = reference, 2 = external)"
        );
        assert_eq!(PoleVelocity::AtRest.item_name(), "atRest");
    }
}
