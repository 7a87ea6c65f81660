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

use std::fmt;

use super::serial::{Reader, Writer};
use super::{Interpolation, VaultError};

/// Where the vaulter's relative motion (position of the mass in the tip frame x2–y2) comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionSource {
    /// The built-in reference vault: f(φ) then f(h_m,rel) (paper Eq. 4).
    Reference = 1,
    /// Supplied from outside (FMU inputs / [`super::Vault::set_external_input`]).
    External = 2,
}

/// Which keyframe set the reference vault uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceSet {
    /// `resources/reference_vault.csv`: the postures after the paper's section 2.1 (the default).
    Drucker2018 = 1,
    /// `resources/retimed_vault.csv`: the same postures re-timed towards the timing of real vaults.
    Retimed = 2,
    /// `resources/realtime_vault.csv`: re-timed together with a scenario of real-pole and loss parameters
    /// (its `# scenario:` line) so that the vault runs in the timing of real vaults.
    RealTime = 3,
}

/// Where the pole's profile along its length comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileSource {
    /// The standard profile of parameters: linear taper, raised-cosine stiffness bump (each neutral by default).
    Standard = 1,
    /// A table of radius, wall and modulus ratios along the pole ([`VaultParams::pole_profile_table`]; the
    /// FMU reads it from `resources/pole_profile.csv`).
    Table = 2,
}

/// How the pole starts moving (paper section 2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PoleVelocity {
    /// Cubic velocity profile fitted to a pre-simulation with the pole density reduced by 1e-6.
    Presimulated = 1,
    /// Pole at rest; only the mass has the take-off velocity.
    AtRest = 2,
}

/// Where the pole's stiffness comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StiffnessFrom {
    /// `pole.E` as given.
    YoungsModulus = 1,
    /// `pole.E` calibrated so that the simulated flex test gives `pole.flexTarget`.
    FlexNumber = 2,
}

/// How the pole is discretised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PoleModel {
    /// Corotational Euler–Bernoulli beams along the axis (`pole.nElements`).
    Beam = 1,
    /// Neo-Hookean hexahedral tube (one-point + physical hourglass), half model about the vault plane, end
    /// faces tied to the base / tip reference nodes (`pole.nCirc` × `pole.nWall` × `pole.nAxial`).
    Continuum = 2,
}

/// What kind of value a parameter holds (its FMI type).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// A real number.
    Real,
    /// A count (an FMI Integer).
    Integer,
    /// An item of an enumeration: the type's name and its items (name, value).
    Enumeration(&'static str, &'static [(&'static str, i32)]),
}

/// The valid range of a real or integer parameter; the value must also be finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower bound (−∞: none).
    pub min: f64,
    /// Upper bound (+∞: none).
    pub max: f64,
    /// Whether `min` itself is excluded.
    pub min_open: bool,
    /// Whether `max` itself is excluded.
    pub max_open: bool,
}

impl Range {
    /// Any finite value (enumerations: any item).
    pub const ANY: Range = Range::new(f64::NEG_INFINITY, f64::INFINITY, false, false);
    /// Finite and > 0.
    pub const POSITIVE: Range = Range::new(0.0, f64::INFINITY, true, false);
    /// Finite and ≥ 0.
    pub const NON_NEGATIVE: Range = Range::new(0.0, f64::INFINITY, false, false);

    /// A range with the given bounds.
    pub const fn new(min: f64, max: f64, min_open: bool, max_open: bool) -> Self {
        Self {
            min,
            max,
            min_open,
            max_open,
        }
    }
    /// (min, max).
    pub const fn open(min: f64, max: f64) -> Self {
        Self::new(min, max, true, true)
    }
    /// [min, max].
    pub const fn closed(min: f64, max: f64) -> Self {
        Self::new(min, max, false, false)
    }
    /// The lower bound, if there is one (the FMI `min` attribute).
    pub const fn lower(&self) -> Option<f64> {
        if self.min.is_finite() {
            Some(self.min)
        } else {
            None
        }
    }
    /// The upper bound, if there is one (the FMI `max` attribute).
    pub const fn upper(&self) -> Option<f64> {
        if self.max.is_finite() {
            Some(self.max)
        } else {
            None
        }
    }
    /// Whether `v` lies in the range.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && if self.min_open {
                v > self.min
            } else {
                v >= self.min
            }
            && if self.max_open {
                v < self.max
            } else {
                v <= self.max
            }
    }
    /// Ok, or "must be finite and > 0, got -1" / "must lie in [0, 1], got 1.5".
    pub fn check(&self, v: f64) -> Result<(), String> {
        if self.contains(v) {
            return Ok(());
        }
        Err(match (self.lower(), self.upper()) {
            (None, None) => format!("must be finite, got {v}"),
            (Some(lo), None) => {
                let op = if self.min_open { ">" } else { ">=" };
                format!("must be finite and {op} {lo}, got {v}")
            }
            (None, Some(hi)) => {
                let op = if self.max_open { "<" } else { "<=" };
                format!("must be finite and {op} {hi}, got {v}")
            }
            (Some(lo), Some(hi)) => format!(
                "must lie in {}{lo}, {hi}{}, got {v}",
                if self.min_open { '(' } else { '[' },
                if self.max_open { ')' } else { ']' }
            ),
        })
    }
}

/// A type a parameter can have: how it is checked, serialised, parsed and exchanged as an FMI value.
pub trait ParamValue: Copy + PartialEq + fmt::Debug + Sized {
    /// The FMI type.
    const KIND: ParamKind;
    /// The FMI value (a real, or an integer / enumeration item as a real).
    fn to_f64(self) -> f64;
    /// From an FMI value (integers and items are checked, not truncated).
    fn from_f64(v: f64) -> Result<Self, String>;
    /// From text: a number, or an enumeration item by name or value.
    fn parse(s: &str) -> Result<Self, String>;
    /// Ok when the value lies in `range`, or why not.
    fn check(self, range: &Range) -> Result<(), String>;
    /// Appends the value to a serialised state.
    fn write(self, w: &mut Writer);
    /// Reads a value written by [`write`](Self::write); `name` names it in errors.
    fn read(r: &mut Reader, name: &str) -> Result<Self, String>;
}

impl ParamValue for f64 {
    const KIND: ParamKind = ParamKind::Real;
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(v: f64) -> Result<Self, String> {
        Ok(v)
    }
    fn parse(s: &str) -> Result<Self, String> {
        s.trim()
            .parse()
            .map_err(|_| format!("{s:?} is not a number"))
    }
    fn check(self, range: &Range) -> Result<(), String> {
        range.check(self)
    }
    fn write(self, w: &mut Writer) {
        w.f64(self);
    }
    fn read(r: &mut Reader, name: &str) -> Result<Self, String> {
        r.f64(name)
    }
}

impl ParamValue for usize {
    const KIND: ParamKind = ParamKind::Integer;
    fn to_f64(self) -> f64 {
        // The FMI Integer is 32 bits; the valid range is far inside it.
        i32::try_from(self).unwrap_or(i32::MAX).into()
    }
    fn from_f64(v: f64) -> Result<Self, String> {
        if v < 0.0 {
            return Err(format!("{v} is negative"));
        }
        if v.fract() != 0.0 || v > u32::MAX as f64 {
            return Err(format!("{v} is not a count"));
        }
        Ok(v as usize)
    }
    fn parse(s: &str) -> Result<Self, String> {
        s.trim()
            .parse()
            .map_err(|_| format!("{s:?} is not a non-negative integer"))
    }
    fn check(self, range: &Range) -> Result<(), String> {
        range.check(self as f64)
    }
    fn write(self, w: &mut Writer) {
        w.u64(self as u64);
    }
    fn read(r: &mut Reader, name: &str) -> Result<Self, String> {
        r.len(name)
    }
}

/// Implements [`ParamValue`] for a fieldless enum whose discriminants are its FMI values.
macro_rules! enum_param {
    ($ty:ident, $type_name:literal, [$($item:literal => $variant:ident),+ $(,)?]) => {
        impl $ty {
            /// The item with FMI value `v`.
            pub fn from_i32(v: i32) -> Option<Self> {
                $( if v == $ty::$variant as i32 { return Some($ty::$variant); } )+
                None
            }
            /// The item's name (lowerCamelCase, as in the FMU's enumeration type).
            pub fn item_name(self) -> &'static str {
                match self { $( $ty::$variant => $item, )+ }
            }
        }
        impl ParamValue for $ty {
            const KIND: ParamKind =
                ParamKind::Enumeration($type_name, &[$(($item, $ty::$variant as i32)),+]);
            fn to_f64(self) -> f64 {
                f64::from(self as i32)
            }
            fn from_f64(v: f64) -> Result<Self, String> {
                let i = v as i32;
                if f64::from(i) == v {
                    if let Some(x) = Self::from_i32(i) {
                        return Ok(x);
                    }
                }
                Err(not_an_item(Self::KIND, v))
            }
            fn parse(s: &str) -> Result<Self, String> {
                $( if s == $item { return Ok($ty::$variant); } )+
                match s.trim().parse::<f64>() {
                    Ok(v) => Self::from_f64(v),
                    Err(_) => Err(not_an_item(Self::KIND, s)),
                }
            }
            fn check(self, _: &Range) -> Result<(), String> {
                Ok(())
            }
            fn write(self, w: &mut Writer) {
                w.i32(self as i32);
            }
            fn read(r: &mut Reader, name: &str) -> Result<Self, String> {
                let v = r.i32(name)?;
                Self::from_i32(v).ok_or_else(|| format!("{name}: {}", not_an_item(Self::KIND, v)))
            }
        }
    };
}

/// "7 is not an item of MotionSource (1 = reference, 2 = external)".
fn not_an_item(kind: ParamKind, v: impl fmt::Display) -> String {
    let ParamKind::Enumeration(type_name, items) = kind else {
        return format!("{v} is not an item");
    };
    let list: Vec<String> = items.iter().map(|(n, i)| format!("{i} = {n}")).collect();
    format!("{v} is not an item of {type_name} ({})", list.join(", "))
}

enum_param!(MotionSource, "MotionSource", ["reference" => Reference, "external" => External]);
enum_param!(PoleVelocity, "PoleVelocity", ["presimulated" => Presimulated, "atRest" => AtRest]);
enum_param!(PoleModel, "PoleModel", ["beam" => Beam, "continuum" => Continuum]);
enum_param!(Interpolation, "Interpolation", ["linear" => Linear, "monotoneCubic" => MonotoneCubic]);
enum_param!(StiffnessFrom, "StiffnessFrom", ["youngsModulus" => YoungsModulus, "flexNumber" => FlexNumber]);
enum_param!(ReferenceSet, "ReferenceSet", ["drucker2018" => Drucker2018, "retimed" => Retimed, "realTime" => RealTime]);
enum_param!(ProfileSource, "ProfileSource", ["standard" => Standard, "table" => Table]);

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
            /// energy balance within 0.1 % of the take-off energy (README, "Numerics").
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
    /// The checks that involve more than one parameter.
    fn validate_together(&self) -> Result<(), VaultError> {
        if self.pole_thickness > self.pole_radius {
            return Err(VaultError::InvalidParameter {
                name: "pole.thickness",
                msg: format!(
                    "wall {} m is thicker than the outer radius {} m (pole.radius)",
                    self.pole_thickness, self.pole_radius
                ),
            });
        }
        let (t_tip, r_tip) = (
            self.pole_thickness * self.pole_thickness_tip_ratio,
            self.pole_radius * self.pole_radius_tip_ratio,
        );
        if t_tip > r_tip {
            return Err(VaultError::InvalidParameter {
                name: "pole.thicknessTipRatio",
                msg: format!("the wall at the tip ({t_tip} m) is thicker than the outer radius there ({r_tip} m, pole.radiusTipRatio)"),
            });
        }
        if self.pole_profile == ProfileSource::Table {
            self.validate_profile_table()?;
        }
        if 2.0 * self.flex_test_overhang >= self.pole_length {
            return Err(VaultError::InvalidParameter {
                name: "flexTest.overhang",
                msg: format!(
                    "two overhangs of {} m leave no span on a pole of {} m (pole.length)",
                    self.flex_test_overhang, self.pole_length
                ),
            });
        }
        if self.pole_pre_bend.abs() > super::profile::MAX_PRE_BEND * self.pole_length {
            return Err(VaultError::InvalidParameter {
                name: "pole.preBend",
                msg: format!(
                    "a sag of {} m is more than {} of the pole length {} m",
                    self.pole_pre_bend,
                    super::profile::MAX_PRE_BEND,
                    self.pole_length
                ),
            });
        }
        if self.pole_model == PoleModel::Continuum {
            if !self.pole_n_circ.is_multiple_of(2) {
                return Err(VaultError::InvalidParameter {
                    name: "pole.nCirc",
                    msg: format!(
                        "the half model needs an even count, got {}",
                        self.pole_n_circ
                    ),
                });
            }
            if self.pole_thickness >= self.pole_radius {
                return Err(VaultError::InvalidParameter {
                    name: "pole.thickness",
                    msg: "the continuum pole needs a hollow section (wall < outer radius)".into(),
                });
            }
            if self.pole_thickness * self.pole_thickness_tip_ratio
                >= self.pole_radius * self.pole_radius_tip_ratio
            {
                return Err(VaultError::InvalidParameter {
                    name: "pole.thicknessTipRatio",
                    msg: "the continuum pole needs a hollow section at the tip too (wall < outer radius there)"
                        .into(),
                });
            }
            for (name, neutral) in [
                ("pole.lossFactor", self.pole_loss_factor == 0.0),
                ("box.frictionMoment", self.box_friction_moment == 0.0),
                ("flexTest.overhang", self.flex_test_overhang == 0.0),
            ] {
                if !neutral {
                    return Err(VaultError::InvalidParameter {
                        name,
                        msg: "the continuum pole takes the taper, the stiffness bump and the pre-bend but \
                              not damping, box friction or a flex-test overhang (built for pole.model = beam \
                              only)"
                            .into(),
                    });
                }
            }
        }
        Ok(())
    }

    /// `pole.profile` = table: a table is given, the standard taper and bump are neutral (the table replaces
    /// them), and the wall stays within the radius at every station (hollow for the continuum).
    fn validate_profile_table(&self) -> Result<(), VaultError> {
        let Some(table) = &self.pole_profile_table else {
            return Err(VaultError::InvalidParameter {
                name: "pole.profile",
                msg: "table, but no profile table is given (the FMU reads it from resources/pole_profile.csv; \
                      the Rust API takes it in VaultParams::pole_profile_table)"
                    .into(),
            });
        };
        for (name, neutral) in [
            ("pole.radiusTipRatio", self.pole_radius_tip_ratio == 1.0),
            (
                "pole.thicknessTipRatio",
                self.pole_thickness_tip_ratio == 1.0,
            ),
            ("pole.stiffnessBump", self.pole_stiffness_bump == 0.0),
        ] {
            if !neutral {
                return Err(VaultError::InvalidParameter {
                    name,
                    msg: "the profile comes from the table (pole.profile = table), which replaces the standard \
                          taper and bump: leave this at its neutral value (1 for the tip ratios, 0 for the bump)"
                        .into(),
                });
            }
        }
        let continuum = self.pole_model == PoleModel::Continuum;
        for [u, r, t, _] in table.stations() {
            let (r_u, t_u) = (self.pole_radius * r, self.pole_thickness * t);
            if t_u > r_u || (continuum && t_u >= r_u) {
                return Err(VaultError::InvalidParameter {
                    name: "pole.profile",
                    msg: format!(
                        "the profile table's station u = {u} makes the wall ({t_u} m) {} the outer radius there ({r_u} m)",
                        if continuum { "at least as thick as (the continuum pole needs a hollow section)" } else { "thicker than" }
                    ),
                });
            }
        }
        Ok(())
    }

    /// The continuum pole's mesh (the engine's default grading and exact section, the mesh counts of
    /// `pole.nCirc`, `pole.nWall`, `pole.nAxial`).
    pub fn tube_mesh(&self) -> crate::engine::solid::TubeMeshParams {
        crate::engine::solid::TubeMeshParams {
            length: self.pole_length,
            r_out: self.pole_radius,
            wall: self.pole_thickness,
            n_circ: self.pole_n_circ,
            n_wall: self.pole_n_wall,
            n_axial: self.pole_n_axial,
            profile: self.tube_profile(),
            ..crate::engine::solid::TubeMeshParams::paper()
        }
    }

    /// The continuum pole's material, density scaled by `density_factor`.
    pub fn continuum_material(&self, density_factor: f64) -> crate::engine::ContinuumMaterial {
        crate::engine::ContinuumMaterial {
            e: self.pole_e,
            nu: self.pole_poisson,
            rho: self.pole_density * density_factor,
        }
    }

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

/// Mass hung at mid-span in the flex test (section 2.2: 22.7 kg, 50 lb): the default of `flexTest.mass`.
pub const FLEX_TEST_MASS: f64 = 22.7;
/// The gravity the flex test mass is weighed with.
pub const FLEX_TEST_GRAVITY: f64 = 9.81;

impl VaultParams {
    /// The flex test on the continuum pole with modulus `e` (see [`flex_number`](Self::flex_number)): base node
    /// pinned, tip node on a roller, the load spread over the mid-span section
    /// ([`ContinuumPole::section_loads`](crate::engine::ContinuumPole::section_loads)), the deflection that of
    /// the mid-span section's centroid.
    pub(crate) fn flex_number_continuum(&self, e: f64) -> Result<f64, VaultError> {
        use crate::engine::{Constraint, Dof, Model, NewtonSettings, Statics};
        let err = |e: crate::engine::SolverError| VaultError::Solver {
            time: 0.0,
            context: "flex test",
            source: e,
        };
        let l = self.pole_length;
        let (mut m, nodes) = Model::continuum_pole(
            0.0,
            self.tube_mesh(),
            crate::engine::ContinuumMaterial {
                e,
                ..self.continuum_material(1.0)
            },
            [0.0, 0.0],
            0.0,
        )
        .map_err(err)?;
        m.pin(nodes.base);
        m.add_constraint(Constraint::fix(m.dof_of(nodes.tip, Dof::Y), 0.0));
        let pole = m.continuum_poles()[nodes.pole].clone();
        let loads = pole.section_loads(0.5 * l, [0.0, -self.flex_test_mass * FLEX_TEST_GRAVITY]);
        m.loads.extend(loads);
        let settings = NewtonSettings {
            tol: 1e-10,
            max_iter: 40,
            max_cuts: 0,
            length_scale: l,
        };
        let mut st = Statics::new(&m, settings).map_err(err)?;
        let mut q = m.reference_q();
        let mut lam = vec![0.0; m.n_lagrange()];
        const STEPS: usize = 4;
        for k in 1..=STEPS {
            st.solve(&m, &mut q, &mut lam, k as f64 / STEPS as f64)
                .map_err(err)?;
        }
        if self.pole_pre_bend == 0.0 {
            return Ok(-pole.centreline(&q, 3)[1][1] * 100.0);
        }
        // The pre-bent pole lies with its bend along the load: the deflection from its unloaded mid-span.
        let q0 = m.reference_q();
        Ok(-(pole.centreline(&q, 3)[1][1] - pole.centreline(&q0, 3)[1][1]) * 100.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
