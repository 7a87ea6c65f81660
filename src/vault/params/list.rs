//! THE parameter list, [`for_each_parameter!`] (one entry per parameter: field, type, default, public name,
//! value reference, unit, range, description), and what is generated from it here: the [`VaultParams`]
//! struct, `Default`, [`PARAMETERS`] with its [`ParamInfo`]s, [`VaultParams::validate`] (each range; the
//! checks across parameters are in `checks`), the binary form both ways and [`VaultParams::set_by_name`];
//! also the naming rule's [`field_name_of`].

use super::value::{ParamKind, ParamValue, Range};
use crate::vault::error::VaultError;
use crate::vault::serial::{Reader, Writer};

/// THE list of parameters. Calls `$callback! { entries }` with one entry per parameter:
///
/// ```text
/// /// docs of the Rust field
/// field: Type = default => { vr: 1, name: "fmi.name", unit: Some("m"), display: None,
///                            range: Range::POSITIVE, description: "FMI description" };
/// ```
///
/// in value-reference order. [`VaultParams`] and the FMU's parameter variables are generated from it.
#[macro_export]
macro_rules! for_each_parameter {
    ($callback:ident) => {
        $callback! {
            /// Pole length L (Table 2: 4.2 m).
            pole_length: f64 = 4.2 => { vr: 1, name: "pole.length", unit: Some("m"), display: None,
                range: $crate::vault::Range::POSITIVE, description: "Pole length L" };
            /// Outer radius R (Table 2: 21 mm).
            pole_radius: f64 = 0.021 => { vr: 2, name: "pole.radius", unit: Some("m"), display: Some("mm"),
                range: $crate::vault::Range::POSITIVE, description: "Outer radius R of the pole tube" };
            /// Wall thickness t (Table 2: 2.5 mm); at most the outer radius.
            pole_thickness: f64 = 0.0025 => { vr: 3, name: "pole.thickness", unit: Some("m"), display: Some("mm"),
                range: $crate::vault::Range::POSITIVE, description: "Wall thickness t of the pole tube" };
            /// Density ρ (Table 2: 1887.5 kg/m³).
            pole_density: f64 = 1887.5 => { vr: 4, name: "pole.density", unit: Some("kg/m3"), display: None,
                range: $crate::vault::Range::POSITIVE, description: "Density of the pole material" };
            /// Poisson's ratio ν (Table 2: 0.285).
            pole_poisson: f64 = 0.285 => { vr: 5, name: "pole.poisson", unit: Some("1"), display: None,
                range: $crate::vault::Range::open(-1.0, 0.5), description: "Poisson's ratio of the pole material" };
            /// Young's modulus E (Table 2: 37.5 GPa).
            pole_e: f64 = 37.5e9 => { vr: 6, name: "pole.E", unit: Some("Pa"), display: Some("GPa"),
                range: $crate::vault::Range::POSITIVE, description: "Young's modulus E of the pole material" };
            /// Number of beam elements along the pole.
            pole_n_elements: usize = 40 => { vr: 7, name: "pole.nElements", unit: None, display: None,
                range: $crate::vault::Range::closed(2.0, 1000.0), description: "Number of beam elements along the pole" };
            /// Initial chord angle of the pole above the horizontal at the start of the simulation. With the
            /// reference take-off posture (COM at (−1.041, 0.310) m in x2–y2) a straight pole at 30° puts the
            /// top hand at 2.10 m and the COM at 1.31 m, inside the 1.2–1.4 m measured at take-off.
            pole_initial_angle: f64 = 30f64.to_radians() => { vr: 8, name: "pole.initialAngle", unit: Some("rad"),
                display: Some("deg"), range: $crate::vault::Range::open(0.0, ::std::f64::consts::FRAC_PI_2),
                description: "Chord angle of the pole above the horizontal at take-off (start of the simulation)" };
            /// Initial pole velocity option (section 2.4).
            pole_initial_velocity: $crate::vault::PoleVelocity = $crate::vault::PoleVelocity::Presimulated => { vr: 9, name: "pole.initialVelocity",
                unit: None, display: None, range: $crate::vault::Range::ANY,
                description: "Initial pole velocity: pre-simulated profile or pole at rest" };
            /// Point mass of the vaulter (section 2.1: 80 kg).
            vaulter_mass: f64 = 80.0 => { vr: 10, name: "vaulter.mass", unit: Some("kg"), display: None,
                range: $crate::vault::Range::POSITIVE, description: "Point mass of the vaulter" };
            /// Take-off speed v0 (Table 3: 8 m/s).
            vaulter_takeoff_speed: f64 = 8.0 => { vr: 11, name: "vaulter.takeoffSpeed", unit: Some("m/s"), display: None,
                range: $crate::vault::Range::NON_NEGATIVE, description: "Take-off speed v0 of the vaulter's mass" };
            /// Take-off angle α above the horizontal (Table 3: 18°).
            vaulter_takeoff_angle: f64 = 18f64.to_radians() => { vr: 12, name: "vaulter.takeoffAngle", unit: Some("rad"),
                display: Some("deg"), range: $crate::vault::Range::open(-::std::f64::consts::FRAC_PI_2, ::std::f64::consts::FRAC_PI_2),
                description: "Take-off angle of the mass velocity above the horizontal" };
            /// Source of the relative motion.
            vaulter_motion_source: $crate::vault::MotionSource = $crate::vault::MotionSource::Reference => { vr: 13, name: "vaulter.motionSource",
                unit: None, display: None, range: $crate::vault::Range::ANY,
                description: "Source of the vaulter's relative motion: the built-in reference vault or the inputs" };
            /// Pole angle φ at which the control switches from f(φ) to f(h_m,rel) (Eq. 4: 60°).
            control_switch_angle: f64 = 60f64.to_radians() => { vr: 14, name: "control.switchAngle", unit: Some("rad"),
                display: Some("deg"), range: $crate::vault::Range::open(0.0, ::std::f64::consts::FRAC_PI_2),
                description: "Pole chord angle phi at which the control switches from f(phi) to f(h_m,rel) (Eq. 4)" };
            /// h_m,rel = h_m / L at which the connector fails and the vaulter releases the pole (section 2.3:
            /// "when the pole was completely recovered"). 1.1 is the largest value that every pole of the
            /// paper's sweep (E = 30–45 GPa) reaches promptly with the reference vault (at 1.2 the 45 GPa pole
            /// releases only after 1.6 s, at 1.25 no pole does); the Table 2 pole then releases with its chord
            /// 8 % short.
            control_release_height: f64 = 1.1 => { vr: 15, name: "control.releaseHeight", unit: Some("1"), display: None,
                range: $crate::vault::Range::POSITIVE,
                description: "Relative height h_m,rel = h_m / L at which the vaulter releases the pole" };
            /// Gravitational acceleration (section 2.4: 9.81 m/s²).
            gravity: f64 = 9.81 => { vr: 16, name: "gravity", unit: Some("m/s2"), display: None,
                range: $crate::vault::Range::NON_NEGATIVE, description: "Gravitational acceleration" };
            /// Internal solver time step (upper bound). Between 1 µs (a communication step of 10 ms is then
            /// 10,000 internal steps) and 10 s (beyond, Newton fails anyway: the step is discarded).
            solver_time_step: f64 = 1e-3 => { vr: 17, name: "solver.timeStep", unit: Some("s"), display: None,
                range: $crate::vault::Range::closed(1e-6, 10.0),
                description: "Internal solver time step (upper bound; the solver may cut it)" };
            /// Spectral radius at infinite frequency ρ∞ of the generalized-α integrator (1 = no numerical
            /// damping). ABAQUS' implicit default (HHT α = −0.05) corresponds to ρ∞ = (1 + α)/(1 − α) ≈ 0.905;
            /// with it the pole's connector-driven vibration is damped so little that h_max moves by ±1.5 cm
            /// with the step size. ρ∞ = 0.8 gives h_max converged in the step to a few mm and still closes the
            /// energy balance within 0.1 % of the take-off energy (docs/model.md, "Numerics").
            solver_rho_inf: f64 = 0.8 => { vr: 18, name: "solver.rhoInf", unit: Some("1"), display: None,
                range: $crate::vault::Range::closed(0.0, 1.0),
                description: "Spectral radius at infinite frequency of the generalized-alpha integrator (1 = no numerical damping)" };
            /// Relative Newton tolerance on the scaled residual and increment.
            solver_tolerance: f64 = 1e-8 => { vr: 19, name: "solver.tolerance", unit: Some("1"), display: None,
                range: $crate::vault::Range::open(0.0, 1.0),
                description: "Relative Newton tolerance on the scaled residual and increment" };
            /// How the reference COM tables f(φ), f(h_m,rel) are interpolated between keyframes. The paper
            /// interpolates linearly; the default monotone cubic removes the jumps of the prescribed relative
            /// velocity at the keyframes (with linear tables they cost ~20 J of the energy balance to
            /// numerical damping).
            control_interpolation: $crate::vault::Interpolation = $crate::vault::Interpolation::MonotoneCubic => { vr: 20,
                name: "control.interpolation", unit: None, display: None, range: $crate::vault::Range::ANY,
                description: "Interpolation of the reference COM tables between keyframes: linear (the paper) or monotone cubic" };
            /// Where the pole's stiffness comes from: `pole.E` as given (the paper), or `pole.E` found from the
            /// simulated flex test so that the flex number is `pole.flexTarget`. FMI variables
            /// cannot change causality, so `pole.E` stays a parameter (ignored in the flexNumber mode) and the
            /// modulus actually used is the calculated parameter `pole.modulusUsed`.
            pole_stiffness_from: $crate::vault::StiffnessFrom = $crate::vault::StiffnessFrom::YoungsModulus => { vr: 21,
                name: "pole.stiffnessFrom", unit: None, display: None, range: $crate::vault::Range::ANY,
                description: "Where the pole stiffness comes from: pole.E as given, or pole.E calibrated to the flex number pole.flexTarget" };
            /// The flex number (cm) the pole must have when `pole.stiffnessFrom` = flexNumber: the modulus (the
            /// stiffness scale of the whole profile) is found from the simulated flex test to 1e-10 relative.
            /// The default is the Table 2 pole's simulated flex number rounded to 0.1 cm.
            pole_flex_target: f64 = 15.0 => { vr: 22, name: "pole.flexTarget", unit: Some("cm"), display: None,
                range: $crate::vault::Range::POSITIVE,
                description: "Flex number (cm) the pole is calibrated to when pole.stiffnessFrom = flexNumber" };
            /// Mass hung at mid-span in the flex test (section 2.2: 22.7 kg, 50 lb).
            flex_test_mass: f64 = 22.7 => { vr: 23, name: "flexTest.mass", unit: Some("kg"), display: None,
                range: $crate::vault::Range::POSITIVE, description: "Mass hung at mid-span in the flex test" };
            /// Distance of each support of the flex test from its pole end (0: pinned at the ends, section 2.2);
            /// the span is the pole length minus twice this.
            flex_test_overhang: f64 = 0.0 => { vr: 24, name: "flexTest.overhang", unit: Some("m"), display: None,
                range: $crate::vault::Range::NON_NEGATIVE,
                description: "Distance of each flex-test support from its pole end (span = length - 2 overhang)" };
            /// Outer radius at the tip as a fraction of `pole.radius` (the base); linear in between (1: uniform).
            pole_radius_tip_ratio: f64 = 1.0 => { vr: 25, name: "pole.radiusTipRatio", unit: Some("1"), display: None,
                range: $crate::vault::Range::new(0.0, 2.0, true, false),
                description: "Outer radius at the tip over pole.radius at the base (linear taper; 1 = uniform)" };
            /// Wall thickness at the tip as a fraction of `pole.thickness`; linear in between (1: uniform).
            pole_thickness_tip_ratio: f64 = 1.0 => { vr: 26, name: "pole.thicknessTipRatio", unit: Some("1"), display: None,
                range: $crate::vault::Range::new(0.0, 2.0, true, false),
                description: "Wall thickness at the tip over pole.thickness at the base (linear taper; 1 = uniform)" };
            /// Amplitude A of the stiffer middle: the modulus is multiplied by 1 + A (1 + cos(2π (u − u_c)/w))/2
            /// within |u − u_c| < w/2, u the fraction of the length (a raised cosine; 0: none).
            pole_stiffness_bump: f64 = 0.0 => { vr: 27, name: "pole.stiffnessBump", unit: Some("1"), display: None,
                range: $crate::vault::Range::closed(-0.9, 10.0),
                description: "Amplitude A of the raised-cosine stiffness multiplier 1 + A at its centre (0 = none)" };
            /// Width w of the stiffness bump as a fraction of the length.
            pole_stiffness_bump_width: f64 = 0.5 => { vr: 28, name: "pole.stiffnessBumpWidth", unit: Some("1"), display: None,
                range: $crate::vault::Range::new(0.0, 2.0, true, false),
                description: "Width of the raised-cosine stiffness bump as a fraction of the pole length" };
            /// Centre u_c of the stiffness bump as a fraction of the length from the base.
            pole_stiffness_bump_center: f64 = 0.5 => { vr: 29, name: "pole.stiffnessBumpCenter", unit: Some("1"), display: None,
                range: $crate::vault::Range::closed(0.0, 1.0),
                description: "Centre of the stiffness bump as a fraction of the pole length from the base" };
            /// Pre-bend: the unloaded pole's sag at mid-chord, a half sine across its chord; positive bows the
            /// pole upwards and forwards, the side the reference vault bends it. 0: straight (the paper).
            pole_pre_bend: f64 = 0.0 => { vr: 30, name: "pole.preBend", unit: Some("m"), display: Some("mm"),
                range: $crate::vault::Range::ANY,
                description: "Sag at mid-chord of the unloaded pole (half sine; > 0 on the side the vault bends it)" };
            /// Loss factor η of the pole material: stiffness-proportional (Rayleigh β) damping of the beam's
            /// deformation rates, β = η / (2π f), so that the loss factor is η at `pole.lossFrequency` (and
            /// rises in proportion above it). 0: elastic (the paper).
            pole_loss_factor: f64 = 0.0 => { vr: 31, name: "pole.lossFactor", unit: Some("1"), display: None,
                range: $crate::vault::Range::closed(0.0, 2.0),
                description: "Material loss factor of the pole at pole.lossFrequency (stiffness-proportional damping; 0 = elastic)" };
            /// The frequency at which the pole's damping has the loss factor `pole.lossFactor`; default 1 Hz,
            /// the order of the vault's bend-and-recoil cycle.
            pole_loss_frequency: f64 = 1.0 => { vr: 32, name: "pole.lossFrequency", unit: Some("Hz"), display: None,
                range: $crate::vault::Range::POSITIVE,
                description: "Frequency at which the pole damping has the loss factor pole.lossFactor" };
            /// Fraction of the take-off kinetic energy of the mass lost at the plant (the mass's velocity is
            /// scaled by √(1 − f) before the connector takes the mass up). 0: none (the paper).
            vaulter_plant_loss: f64 = 0.0 => { vr: 33, name: "vaulter.plantLoss", unit: Some("1"), display: None,
                range: $crate::vault::Range::new(0.0, 1.0, false, true),
                description: "Fraction of the take-off kinetic energy of the mass lost at the plant" };
            /// Friction moment in the box: the rotation rate ω of the pole's end (its first element) is resisted
            /// by M_f tanh(ω / 0.05 rad/s) (a Coulomb moment, regularised). 0: frictionless pin (the paper).
            box_friction_moment: f64 = 0.0 => { vr: 34, name: "box.frictionMoment", unit: Some("N.m"), display: None,
                range: $crate::vault::Range::NON_NEGATIVE,
                description: "Coulomb friction moment resisting the pole's rotation in the box (0 = frictionless)" };
            /// Largest force (N) the vaulter's muscles give through the connector while they do positive work
            /// on the body (F·v_rel > 0): the prescribed relative motion slows down (it lags the reference
            /// and catches up afterwards) instead of being forced through. 0: no limit (the paper).
            vaulter_max_force: f64 = 0.0 => { vr: 35, name: "vaulter.maxForce", unit: Some("N"), display: None,
                range: $crate::vault::Range::NON_NEGATIVE,
                description: "Largest connector force the muscles give while doing positive work (the prescribed motion slows down at it; 0 = no limit)" };
            /// Largest power (W) the vaulter's muscles give through the connector, F·v_rel (the force on the
            /// body times the relative velocity of the mass in the tip frame): the prescribed relative motion
            /// slows down instead of being forced through. 0: no limit (the paper).
            vaulter_max_power: f64 = 0.0 => { vr: 36, name: "vaulter.maxPower", unit: Some("W"), display: None,
                range: $crate::vault::Range::NON_NEGATIVE,
                description: "Largest power F.v_rel the muscles give through the connector (the prescribed motion slows down at it; 0 = no limit)" };
            /// Discretisation of the pole: `beam` (the default) or `continuum` (3D Neo-Hookean solid
            /// tube). Pre-simulation, control, release, flight and every output work with both; the
            /// pre-simulation always runs on the beam (the profile is a centreline velocity field).
            pole_model: $crate::vault::PoleModel = $crate::vault::PoleModel::Beam => { vr: 40, name: "pole.model",
                unit: None, display: None, range: $crate::vault::Range::ANY,
                description: "Discretisation of the pole: corotational beams or 3D Neo-Hookean solid elements" };
            /// Continuum pole: elements around the full circumference (the half model meshes half of them).
            pole_n_circ: usize = 24 => { vr: 41, name: "pole.nCirc", unit: None, display: None,
                range: $crate::vault::Range::closed(8.0, 256.0),
                description: "Continuum pole: solid elements around the full circumference (even)" };
            /// Continuum pole: elements through the wall. 2 by default: with one, the ovalising wall's bending
            /// through its thickness is carried by the one-point element's hourglass stiffness (1.6 % of the
            /// strain energy at the peak bend of the reference vault); with two it is 0.88 % (max 0.94 %), under
            /// the 1 % that ABAQUS users check, at 2.6× the cost per iteration.
            pole_n_wall: usize = 2 => { vr: 42, name: "pole.nWall", unit: None, display: None,
                range: $crate::vault::Range::closed(1.0, 16.0),
                description: "Continuum pole: solid elements through the wall" };
            /// Continuum pole: elements along the axis (graded 0.8 towards the tied ends).
            pole_n_axial: usize = 60 => { vr: 43, name: "pole.nAxial", unit: None, display: None,
                range: $crate::vault::Range::closed(2.0, 2000.0),
                description: "Continuum pole: solid elements along the axis" };
            /// The keyframe set of the reference vault: the paper's postures
            /// (`resources/reference_vault.csv`, the default), the same postures re-timed towards the timing
            /// of real vaults (`resources/retimed_vault.csv`), or re-timed together with a scenario of pole and
            /// loss parameters to the timing of real vaults (`resources/realtime_vault.csv`, its `# scenario:`
            /// line; see [`VaultParams::apply_scenario`]). Each file's header says what it reaches.
            vaulter_reference: $crate::vault::ReferenceSet = $crate::vault::ReferenceSet::Drucker2018 => { vr: 44,
                name: "vaulter.reference", unit: None, display: None, range: $crate::vault::Range::ANY,
                description: "Keyframe set of the reference vault: drucker2018 (the paper's postures), retimed (re-timed towards real vaults) or realTime (re-timed with its scenario of pole and loss parameters to the timing of real vaults)" };
            /// Where the pole's profile comes from: the standard taper and bump of the
            /// parameters (the default), or the table [`VaultParams::pole_profile_table`] (the FMU reads it from
            /// `resources/pole_profile.csv`), which then replaces the taper and the bump (they must be neutral).
            pole_profile: $crate::vault::ProfileSource = $crate::vault::ProfileSource::Standard => { vr: 45,
                name: "pole.profile", unit: None, display: None, range: $crate::vault::Range::ANY,
                description: "Profile of the pole along its length: standard (pole.radiusTipRatio, pole.thicknessTipRatio, pole.stiffnessBump) or table (resources/pole_profile.csv: radius, wall and modulus ratios along the pole)" };
        }
    };
}

/// What documentation and tools need to know of one parameter (see [`PARAMETERS`]).
#[derive(Clone, Copy, Debug)]
pub struct ParamInfo {
    /// Public (FMI) name.
    pub name: &'static str,
    /// Rust field of [`VaultParams`] (the snake case of `name`).
    pub field: &'static str,
    /// The FMU's value reference.
    pub vr: u32,
    /// Type.
    pub kind: ParamKind,
    /// Unit (SI), if any.
    pub unit: Option<&'static str>,
    /// Display unit, if any.
    pub display_unit: Option<&'static str>,
    /// Valid range (reals and integers).
    pub range: Range,
    /// One-line description.
    pub description: &'static str,
    /// The value as an FMI value (real, or integer / item as a real).
    pub get: fn(&VaultParams) -> f64,
    /// Sets the value from an FMI value (integers and items checked).
    pub set: fn(&mut VaultParams, f64) -> Result<(), String>,
}

macro_rules! define_params {
    ($(
        $(#[$meta:meta])*
        $field:ident : $ty:ty = $default:expr => {
            vr: $vr:literal, name: $name:literal, unit: $unit:expr, display: $display:expr,
            range: $range:expr, description: $desc:literal
        };
    )*) => {
        /// All inputs of one vault simulation. Angles in radians, SI units throughout. Each field is the
        /// snake case of its public (FMI) name (see the module's naming rule).
        #[derive(Clone, Debug, PartialEq)]
        pub struct VaultParams {
            $( $(#[$meta])* #[doc = concat!("\n\nFMI: `", $name, "` (value reference ", $vr, ").")]
            pub $field: $ty, )*
            /// The profile table used when `pole.profile` = table (not an FMI variable: the FMU reads it from
            /// `resources/pole_profile.csv`; the Rust API sets it here, e.g. from
            /// [`ProfileTable::parse`](crate::engine::solid::ProfileTable::parse)). Ignored with the standard
            /// profile.
            pub pole_profile_table: Option<crate::engine::solid::ProfileTable>,
        }

        impl Default for VaultParams {
            fn default() -> Self {
                Self { $( $field: $default, )* pole_profile_table: None }
            }
        }

        /// Every parameter, in value-reference order.
        pub const PARAMETERS: &[ParamInfo] = &[$(
            ParamInfo {
                name: $name,
                field: stringify!($field),
                vr: $vr,
                kind: <$ty as ParamValue>::KIND,
                unit: $unit,
                display_unit: $display,
                range: $range,
                description: $desc,
                get: |p| ParamValue::to_f64(p.$field),
                set: |p, v| {
                    p.$field = ParamValue::from_f64(v)?;
                    Ok(())
                },
            },
        )*];

        impl VaultParams {
            /// Checks every parameter against its range; the error names the first one out of range by its
            /// public name.
            pub fn validate(&self) -> Result<(), VaultError> {
                $(
                    ParamValue::check(self.$field, &$range)
                        .map_err(|msg| VaultError::InvalidParameter { name: $name, msg })?;
                )*
                self.validate_together()
            }

            /// Appends every field (in list order) to a serialised state.
            pub fn write(&self, w: &mut Writer) {
                // No `..`: a field missing from the list would not compile.
                let VaultParams { $( $field, )* pole_profile_table } = self;
                $( ParamValue::write(*$field, w); )*
                match pole_profile_table {
                    None => w.u32(0),
                    Some(t) => {
                        let st = t.stations();
                        w.u32(st.len() as u32);
                        for s in st {
                            w.f64s(&s);
                        }
                    }
                }
            }

            /// Reads a parameter set written by [`write`](Self::write) (not validated: parameters may be in
            /// any state before an FMU's initialisation).
            pub fn read(r: &mut Reader) -> Result<Self, String> {
                // Every field named, no `..Default::default()`: a field missing from the list would not compile.
                $( let $field = <$ty as ParamValue>::read(r, $name)?; )*
                let n = r.u32("profile table stations")? as usize;
                let pole_profile_table = if n == 0 {
                    None
                } else {
                    if n > crate::engine::solid::ProfileTable::MAX_STATIONS {
                        return Err(format!("profile table: {n} stations"));
                    }
                    let mut st = Vec::with_capacity(n);
                    for _ in 0..n {
                        let v = r.f64s("profile table station", 4)?;
                        st.push([v[0], v[1], v[2], v[3]]);
                    }
                    Some(crate::engine::solid::ProfileTable::new(&st).map_err(|e| format!("profile table: {e}"))?)
                };
                Ok(VaultParams { $( $field, )* pole_profile_table })
            }

            /// Sets the parameter with public name `name` from text (a number or an enumeration item): the
            /// example's `pole.E=36e9` command-line keys.
            pub fn set_by_name(&mut self, name: &str, text: &str) -> Result<(), VaultError> {
                match name {
                    $( $name => {
                        self.$field = <$ty as ParamValue>::parse(text)
                            .map_err(|msg| VaultError::InvalidParameter { name: $name, msg })?;
                    } )*
                    _ => return Err(VaultError::UnknownParameter(name.to_string())),
                }
                Ok(())
            }
        }
    };
}

for_each_parameter!(define_params);

impl VaultParams {
    /// The parameter with public name `name`.
    pub fn info(name: &str) -> Option<&'static ParamInfo> {
        PARAMETERS.iter().find(|p| p.name == name)
    }
}

/// The Rust field name of a public parameter name, by the module's naming rule (`pole.nElements` →
/// `pole_n_elements`).
pub fn field_name_of(name: &str) -> String {
    let mut out = String::with_capacity(name.len() + 4);
    for c in name.chars() {
        if c == '.' {
            out.push('_');
        } else if c.is_ascii_uppercase() {
            if !(out.is_empty() || out.ends_with('_')) {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}
