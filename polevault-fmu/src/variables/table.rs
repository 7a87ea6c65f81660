//! THE table: [`VARIABLES`], sorted by value reference. The parameters are generated from the one parameter
//! list of [`polevault::vault::VaultParams`] (the `for_each_parameter!` callback below): name, value reference,
//! type, unit, range (as min/max), description and the getter/setter all come from there. The calculated
//! parameters, inputs and outputs follow, one line each.

use super::{Binding, Causality, Initial, InputSlot, VarType, Variability, Variable};
use polevault::vault::{Outputs, ParamKind, ParamValue, VALID_X};

/// The FMI type of a parameter kind.
const fn param_type(kind: ParamKind) -> VarType {
    match kind {
        ParamKind::Real => VarType::Real,
        ParamKind::Integer => VarType::Integer,
        ParamKind::Enumeration(name, _) => VarType::Enumeration(name),
    }
}

/// The FMI min / max of a parameter: the bounds of its range (none for enumerations).
const fn param_bound(kind: ParamKind, bound: Option<f64>) -> Option<f64> {
    match kind {
        ParamKind::Enumeration(..) => None,
        _ => bound,
    }
}

macro_rules! calculated {
    ($vr:expr, $name:expr, $field:ident, $unit:expr, $desc:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::Real,
            causality: Causality::CalculatedParameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Calculated),
            unit: Some($unit),
            display_unit: None,
            min: None,
            max: None,
            description: $desc,
            binding: Binding::Calculated(|c| c.$field),
        }
    };
}

macro_rules! out {
    ($vr:expr, $name:expr, Real, $variability:ident, $unit:expr, $display:expr, $field:ident, $desc:expr) => {
        out!(
            $vr,
            $name,
            Real,
            $variability,
            $unit,
            $display,
            $field,
            None,
            $desc
        )
    };
    ($vr:expr, $name:expr, Real, $variability:ident, $unit:expr, $display:expr, $field:ident => $rate:ident, $desc:expr) => {
        out!(
            $vr,
            $name,
            Real,
            $variability,
            $unit,
            $display,
            $field,
            Some(|o: &Outputs| o.$rate),
            $desc
        )
    };
    ($vr:expr, $name:expr, Real, $variability:ident, $unit:expr, $display:expr, $field:ident, $rate:expr, $desc:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::Real,
            causality: Causality::Output,
            variability: Variability::$variability,
            initial: Some(Initial::Calculated),
            unit: Some($unit),
            display_unit: $display,
            min: None,
            max: None,
            description: $desc,
            binding: Binding::OutReal {
                get: |o| o.$field,
                rate: $rate,
            },
        }
    };
    ($vr:expr, $name:expr, Integer, $field:ident, $desc:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::Integer,
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: Some(Initial::Calculated),
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: $desc,
            binding: Binding::OutInt(|o| o.$field),
        }
    };
    ($vr:expr, $name:expr, Boolean, $field:ident, $desc:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            ty: VarType::Boolean,
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: Some(Initial::Calculated),
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: $desc,
            binding: Binding::OutBool(|o| o.$field),
        }
    };
}

macro_rules! shape {
    ($vr:expr, $axis:literal, $field:ident, $i:literal, $n:literal) => {
        Variable {
            name: concat!("pole.shape.", $axis, "[", $n, "]"),
            vr: $vr + $i,
            ty: VarType::Real,
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            unit: Some("m"),
            display_unit: None,
            min: None,
            max: None,
            description: concat!(
                "Global ",
                $axis,
                " of pole station ",
                $n,
                " of 11, equally spaced along the pole from the box (1) to the tip (11)"
            ),
            binding: Binding::OutReal {
                get: |o| o.$field[$i],
                rate: None,
            },
        }
    };
}

const DEG: Option<&str> = Some("deg");

/// Generates [`VARIABLES`]: the parameters from the one list of [`polevault::vault::VaultParams`] (called back by
/// `for_each_parameter!`), then the calculated parameters, inputs and outputs.
macro_rules! variable_table {
    ($(
        $(#[$meta:meta])*
        $field:ident : $ty:ty = $default:expr => {
            vr: $vr:literal, name: $name:literal, unit: $unit:expr, display: $display:expr,
            range: $range:expr, description: $desc:literal
        };
    )*) => {
/// The variables, sorted by value reference.
pub static VARIABLES: &[Variable] = &[
    // ---- parameters, from the one list ----
    $( Variable {
        name: $name,
        vr: $vr,
        ty: param_type(<$ty as ParamValue>::KIND),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        unit: $unit,
        display_unit: $display,
        min: param_bound(<$ty as ParamValue>::KIND, $range.lower()),
        max: param_bound(<$ty as ParamValue>::KIND, $range.upper()),
        description: $desc,
        binding: Binding::Param {
            field: stringify!($field),
            get: |p| ParamValue::to_f64(p.$field),
            set: |p, v| {
                p.$field = ParamValue::from_f64(v)?;
                Ok(())
            },
        },
    }, )*
    // ---- calculated parameters ----
    // ---- the FMU's own parameter ----
    Variable {
        name: "vaulter.applyScenario",
        vr: 99,
        ty: VarType::Boolean,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        description: "true: every parameter named on the '# scenario:' line of the vaulter.reference keyframe file (in resources/) that the importer does not set takes the scenario's value",
        binding: Binding::ApplyScenario,
    },
    calculated!(100, "pole.EI", bending_stiffness, "N.m2", "Bending stiffness EI of the pole at mid-length (modulus used, profile)"),
    calculated!(101, "pole.flexNumber", flex_number, "cm", "Flex number: mid-span deflection of the simulated flex test (flexTest.mass at mid-span, pinned supports flexTest.overhang from the ends)"),
    calculated!(102, "pole.bucklingLoad", buckling_load, "N", "Euler buckling load pi^2 EI / L^2 of the pinned-pinned pole (mid-length EI)"),
    calculated!(103, "pole.modulusUsed", modulus_used, "Pa", "Base Young's modulus the pole is built with: pole.E, or calibrated so that the flex number is pole.flexTarget"),
    Variable {
        binding: Binding::Constant(VALID_X.0),
        ..calculated!(104, "vault.validXMin", modulus_used, "m", "Valid trial (vault.valid): the least distance behind the box at which the maximum height may lie (section 3)")
    },
    Variable {
        binding: Binding::Constant(VALID_X.1),
        ..calculated!(105, "vault.validXMax", modulus_used, "m", "Valid trial (vault.valid): the greatest distance behind the box at which the maximum height may lie (section 3)")
    },
    // ---- inputs ----
    Variable {
        name: "input.xRel",
        vr: 200,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        unit: Some("m"),
        display_unit: None,
        min: None,
        max: None,
        description: "Vaulter's mass position along the tip-frame axis x2 (vaulter.motionSource = external). Set at communication point t_c, it acts from t_c on: the FMU predicts the motion over the step by a cubic that is exact for a driver moving along a cubic (without der(input.xRel): the cubic through the last four values, for one sampling interval, straight beyond); once fmi2SetRealInputDerivatives has been called for it (orders 1 and 2), the master's own polynomial u_c + u'(t - t_c) (+ u''(t - t_c)^2/2) instead. The connector joins the prediction from the motion it enforced until t_c within one sampling interval (at most 0.01 s; position and rate continuous; at once if the value lies on the previous line u_prev + u'_prev (t_c - t_prev)). Enforced speed at most 25 m/s, distance at most 3 m. Ignored after the release",
        binding: Binding::Input(InputSlot::XRel),
    },
    Variable {
        name: "input.yRel",
        vr: 201,
        ty: VarType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        unit: Some("m"),
        display_unit: None,
        min: None,
        max: None,
        description: "Vaulter's mass position along the tip-frame axis y2 (vaulter.motionSource = external); as input.xRel, with der(input.yRel)",
        binding: Binding::Input(InputSlot::YRel),
    },
    Variable {
        name: "input.release",
        vr: 202,
        ty: VarType::Boolean,
        causality: Causality::Input,
        variability: Variability::Discrete,
        initial: None,
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        description: "true: the vaulter releases the pole at the start of the next fmi2DoStep (vaulter.motionSource = external); from then on input.xRel and input.yRel are not used",
        binding: Binding::Input(InputSlot::Release),
    },
    // ---- outputs ----
    out!(300, "mass.x", Real, Continuous, "m", None, mass_x => mass_vx, "Horizontal position of the vaulter's mass (global frame, origin at the planting box)"),
    out!(301, "mass.y", Real, Continuous, "m", None, mass_y => mass_vy, "Height of the vaulter's mass above the ground"),
    out!(302, "mass.vx", Real, Continuous, "m/s", None, mass_vx => mass_ax, "Horizontal velocity of the vaulter's mass"),
    out!(303, "mass.vy", Real, Continuous, "m/s", None, mass_vy => mass_ay, "Vertical velocity of the vaulter's mass"),
    out!(304, "mass.ax", Real, Continuous, "m/s2", None, mass_ax, "Horizontal acceleration of the vaulter's mass"),
    out!(305, "mass.ay", Real, Continuous, "m/s2", None, mass_ay, "Vertical acceleration of the vaulter's mass"),
    out!(306, "tip.x", Real, Continuous, "m", None, tip_x => tip_vx, "Horizontal position of the pole tip"),
    out!(307, "tip.y", Real, Continuous, "m", None, tip_y => tip_vy, "Height of the pole tip"),
    out!(308, "pole.chordAngle", Real, Continuous, "rad", DEG, chord_angle, "Chord angle phi of the pole above the horizontal (Eq. 3)"),
    out!(309, "pole.chordLength", Real, Continuous, "m", None, chord_length, "Distance from the pole's box end to its tip"),
    out!(310, "pole.chordShortening", Real, Continuous, "1", None, chord_shortening, "Relative chord shortening 1 - chord / L"),
    out!(311, "vaulter.hRel", Real, Continuous, "1", None, h_rel, "Relative height h_m,rel = h_m / L of the vaulter's mass (Eq. 3)"),
    out!(312, "vaulter.xRel", Real, Continuous, "m", None, x_rel, "Enforced position of the mass along the tip-frame axis x2"),
    out!(313, "vaulter.yRel", Real, Continuous, "m", None, y_rel, "Enforced position of the mass along the tip-frame axis y2"),
    out!(314, "connector.fx", Real, Continuous, "N", None, connector_fx, "Horizontal force the connector exerts on the vaulter's mass"),
    out!(315, "connector.fy", Real, Continuous, "N", None, connector_fy, "Vertical force the connector exerts on the vaulter's mass"),
    out!(316, "connector.moment", Real, Continuous, "N.m", None, connector_moment, "Moment the connector exerts on the pole tip"),
    out!(317, "box.fx", Real, Continuous, "N", None, box_fx, "Horizontal reaction force of the planting box on the pole"),
    out!(318, "box.fy", Real, Continuous, "N", None, box_fy, "Vertical reaction force of the planting box on the pole"),
    out!(319, "energy.kineticMass", Real, Continuous, "J", None, e_kin_mass, "Kinetic energy of the vaulter's mass"),
    out!(320, "energy.kineticPole", Real, Continuous, "J", None, e_kin_pole, "Kinetic energy of the pole"),
    out!(321, "energy.strain", Real, Continuous, "J", None, e_strain, "Strain energy stored in the pole"),
    out!(322, "energy.potential", Real, Continuous, "J", None, e_pot, "Potential energy of mass and pole in the gravity field"),
    out!(323, "energy.connectorWork", Real, Continuous, "J", None, w_connector, "Work done on the system by the connector (the vaulter's muscles) since the start"),
    out!(324, "energy.residual", Real, Continuous, "J", None, e_residual, "Energy balance residual: (kinetic + strain + potential) - initial - connector work + damping + friction"),
    out!(325, "vault.phase", Integer, phase, "Phase of the vault: 1 = control by the pole angle, 2 = control by the relative height, 3 = flight"),
    out!(326, "vault.released", Boolean, released, "true once the vaulter has released the pole"),
    out!(327, "vault.releaseTime", Real, Discrete, "s", None, release_time, "Time of the pole release (-1 before it)"),
    out!(328, "vault.hMax", Real, Continuous, "m", None, h_max, "Running maximum of the mass height since take-off"),
    out!(329, "vault.xAtHMax", Real, Continuous, "m", None, x_at_h_max, "Horizontal position of the mass where its running maximum height was reached"),
    out!(330, "vault.valid", Boolean, valid, "Valid trial: the maximum height is reached 0 to 0.8 m behind the box"),
    out!(331, "pole.maxChordShortening", Real, Continuous, "1", None, max_chord_shortening, "Largest relative chord shortening seen so far"),
    out!(332, "pole.timeMaxChordShortening", Real, Continuous, "s", None, time_max_chord_shortening, "Time of the largest chord shortening"),
    out!(333, "pole.maxBendingStrain", Real, Continuous, "1", None, max_bending_strain, "Largest bending strain |kappa| R seen so far"),
    out!(334, "vault.releaseX", Real, Discrete, "m", None, release_x, "x-position of the mass at the release (0 before it)"),
    out!(335, "vault.releaseY", Real, Discrete, "m", None, release_y, "Height of the mass at the release (0 before it)"),
    out!(336, "vault.releaseVx", Real, Discrete, "m/s", None, release_vx, "Horizontal velocity of the mass at the release (0 before it)"),
    out!(337, "vault.releaseVy", Real, Discrete, "m/s", None, release_vy, "Vertical velocity of the mass at the release (0 before it)"),
    out!(338, "energy.damping", Real, Continuous, "J", None, e_damping, "Energy dissipated by the pole's material damping since the start (pole.lossFactor)"),
    out!(339, "energy.friction", Real, Continuous, "J", None, e_friction, "Energy dissipated by friction in the box since the start (box.frictionMoment)"),
    out!(340, "energy.plantLoss", Real, Continuous, "J", None, e_plant_loss, "Kinetic energy of the mass lost at the plant (vaulter.plantLoss), before the initial energy"),
    out!(341, "vaulter.limitTime", Real, Continuous, "s", None, vaulter_limit_time, "Time during which the muscle limit (vaulter.maxForce, vaulter.maxPower) slowed the prescribed relative motion"),
    out!(342, "vaulter.maxMuscleForce", Real, Continuous, "N", None, vaulter_max_muscle_force, "Largest connector force on the mass in a step in which the muscles did positive work"),
    out!(343, "vaulter.maxMusclePower", Real, Continuous, "W", None, vaulter_max_muscle_power, "Largest power F.v_rel the muscles gave through the connector in a step"),
    out!(350, "pole.maxAxialStrain", Real, Continuous, "1", None, max_axial_strain, "Axial (fibre) strain of largest magnitude in the pole now, signed (continuum: logarithmic, outside 5 R of the ends; beam: |kappa| R)"),
    out!(351, "pole.maxAxialStrainPosition", Real, Continuous, "m", None, max_axial_strain_position, "Position of pole.maxAxialStrain along the pole from the base (beam: 0)"),
    out!(352, "pole.maxAxialStress", Real, Continuous, "Pa", None, max_axial_stress, "Axial Cauchy stress of largest magnitude in the pole now, signed (beam: E times pole.maxAxialStrain)"),
    out!(353, "pole.maxAxialStressPosition", Real, Continuous, "m", None, max_axial_stress_position, "Position of pole.maxAxialStress along the pole from the base (beam: 0)"),
    out!(354, "pole.maxVonMises", Real, Continuous, "Pa", None, max_von_mises, "Largest von Mises stress in the pole wall now (beam: the uniaxial fibre stress)"),
    out!(355, "pole.maxVonMisesPosition", Real, Continuous, "m", None, max_von_mises_position, "Position of pole.maxVonMises along the pole from the base (beam: 0)"),
    out!(356, "energy.artificial", Real, Continuous, "J", None, e_artificial, "Artificial (hourglass) energy of the continuum pole, included in energy.strain (beam: 0)"),
    // ---- the tip frame x2-y2 (what a body model holding the pole needs), with exact derivatives ----
    out!(360, "tip.angle", Real, Continuous, "rad", DEG, tip_angle => tip_omega, "Angle psi of the tip frame x2-y2 above the horizontal: the pole's tangent at the upper tip, the frame of input.xRel, input.yRel"),
    out!(361, "tip.vx", Real, Continuous, "m/s", None, tip_vx => tip_ax, "Horizontal velocity of the upper pole tip (the origin of x2-y2, where the hands hold)"),
    out!(362, "tip.vy", Real, Continuous, "m/s", None, tip_vy => tip_ay, "Vertical velocity of the upper pole tip"),
    out!(363, "tip.ax", Real, Continuous, "m/s2", None, tip_ax, "Horizontal acceleration of the upper pole tip"),
    out!(364, "tip.ay", Real, Continuous, "m/s2", None, tip_ay, "Vertical acceleration of the upper pole tip"),
    out!(365, "tip.angularVelocity", Real, Continuous, "rad/s", None, tip_omega => tip_alpha, "Angular velocity d(tip.angle)/dt of the tip frame"),
    out!(366, "tip.angularAcceleration", Real, Continuous, "rad/s2", None, tip_alpha, "Angular acceleration of the tip frame"),
    // ---- outputs: pole shape ----
    shape!(400, "x", shape_x, 0, "1"),
    shape!(400, "x", shape_x, 1, "2"),
    shape!(400, "x", shape_x, 2, "3"),
    shape!(400, "x", shape_x, 3, "4"),
    shape!(400, "x", shape_x, 4, "5"),
    shape!(400, "x", shape_x, 5, "6"),
    shape!(400, "x", shape_x, 6, "7"),
    shape!(400, "x", shape_x, 7, "8"),
    shape!(400, "x", shape_x, 8, "9"),
    shape!(400, "x", shape_x, 9, "10"),
    shape!(400, "x", shape_x, 10, "11"),
    shape!(420, "y", shape_y, 0, "1"),
    shape!(420, "y", shape_y, 1, "2"),
    shape!(420, "y", shape_y, 2, "3"),
    shape!(420, "y", shape_y, 3, "4"),
    shape!(420, "y", shape_y, 4, "5"),
    shape!(420, "y", shape_y, 5, "6"),
    shape!(420, "y", shape_y, 6, "7"),
    shape!(420, "y", shape_y, 7, "8"),
    shape!(420, "y", shape_y, 8, "9"),
    shape!(420, "y", shape_y, 9, "10"),
    shape!(420, "y", shape_y, 10, "11"),
];
    };
}

polevault::vault::for_each_parameter!(variable_table);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{by_name, param_field};
    use polevault::vault::VaultParams;

    #[test]
    fn every_parameter_is_a_variable_with_its_declaration() {
        use polevault::vault::{field_name_of, PARAMETERS};
        let mapped: Vec<_> = VARIABLES.iter().filter_map(|v| param_field(v)).collect();
        assert_eq!(mapped.len(), PARAMETERS.len());
        for info in PARAMETERS {
            let v = by_name(info.name).unwrap();
            assert_eq!(v.vr, info.vr, "{}", info.name);
            assert_eq!(param_field(v), Some(info.field));
            assert_eq!(info.field, field_name_of(v.name));
            assert_eq!(
                (v.unit, v.display_unit, v.description),
                (info.unit, info.display_unit, info.description)
            );
            if !matches!(info.kind, ParamKind::Enumeration(..)) {
                assert_eq!(
                    (v.min, v.max),
                    (info.range.lower(), info.range.upper()),
                    "{}",
                    info.name
                );
            }
        }
        // A setter writes exactly its own field, and getter and setter agree.
        for v in VARIABLES {
            let mut p = VaultParams::default();
            let Binding::Param { get, set, .. } = v.binding else {
                continue;
            };
            // A Real, an Integer, or the enumeration item that is not the default.
            let x = match v.ty {
                VarType::Real => 0.123,
                VarType::Integer => 17.0,
                _ => 3.0 - get(&p),
            };
            set(&mut p, x).unwrap();
            assert_eq!(get(&p), x);
            let changed = VARIABLES
                .iter()
                .filter(|w| match w.binding {
                    Binding::Param { get, .. } => {
                        get(&p).to_bits() != get(&VaultParams::default()).to_bits()
                    }
                    _ => false,
                })
                .count();
            assert_eq!(changed, 1, "{}", v.name);
        }
    }
}
