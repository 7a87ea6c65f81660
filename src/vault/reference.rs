//! The reference vault of Drücker et al. (2018), sections 2.1 and 2.3: keyframes of the six segment
//! angles, their Eq. (1) mass centres in the tip frame x2–y2, and the two tables f(φ) and f(h_m,rel) that
//! Eq. (4) interpolates linearly ("A linear interpolation was performed between the discrete values").
//!
//! # File format
//! Plain comma-separated text, no quoting. Lines that are empty or whose first non-blank character is `#`
//! are ignored. The first other line is the header and must read (case-insensitive, blanks ignored)
//!
//! `name,phi_deg,hrel,theta1_deg,theta2_deg,theta3_deg,theta4_deg,theta5_deg,theta6_deg`
//!
//! Every following line is one keyframe: `phi_deg` is the pole chord angle φ (degrees) at which it applies
//! in the first part of the vault, `hrel` the relative mass height h_m/L at which it applies in the
//! second part; either may be `-` or empty (the keyframe is then not in that table) but not both. The θ
//! columns are θ1..θ6 in degrees as defined in [`super::body`]. Within each table the keys must increase
//! strictly in file order, every number must be finite and each table needs at least two keyframes.
//!
//! A comment line `# scenario: name=value name=value ...` (any number of them) lists the parameters, by FMI
//! name, that the set was made for ([`ReferenceVault::scenario`]; [`VaultParams::apply_scenario`] sets them,
//! [`VaultParams::scenario_differences`] lists where a parameter set departs from them). Each item must be a
//! parameter and a value it takes (the default parameters with the scenario must validate, so a scenario
//! cannot choose `pole.profile = table`: it has no table to give); `vaulter.reference` itself cannot be one.

use super::body::{self, Posture};
use super::error::VaultError;
use super::params::{Interpolation, ReferenceSet, StiffnessFrom, VaultParams, PARAMETERS};

/// The comment that lists the parameters a keyframe set was made for: `# scenario: name=value name=value ...`.
pub const SCENARIO_DIRECTIVE: &str = "scenario:";

impl ReferenceSet {
    /// Every keyframe set, in item order.
    pub const ALL: [ReferenceSet; 3] = [
        ReferenceSet::Drucker2018,
        ReferenceSet::Retimed,
        ReferenceSet::RealTime,
    ];

    /// The file the set is read from, in the FMUs' `resources/` (and in this repository's `resources/`).
    pub const fn file_name(self) -> &'static str {
        match self {
            ReferenceSet::Drucker2018 => "reference_vault.csv",
            ReferenceSet::Retimed => "retimed_vault.csv",
            ReferenceSet::RealTime => "realtime_vault.csv",
        }
    }

    /// The warning of an FMU whose parameters depart from this set's scenario: `who` ("this instance", "this
    /// vaulter") and the departures of [`VaultParams::scenario_differences`]; `None` when there are none.
    pub fn scenario_warning(self, who: &str, differ: &[String]) -> Option<String> {
        (!differ.is_empty()).then(|| {
            format!(
                "vaulter.reference = {} was made for its scenario of parameters (resources/{}); {who} differs: \
                 {}. Its timing is measured for the scenario only",
                self.item_name(),
                self.file_name(),
                differ.join(", ")
            )
        })
    }

    /// The text of the file built into the crate.
    fn builtin_text(self) -> &'static str {
        match self {
            ReferenceSet::Drucker2018 => include_str!("../../resources/reference_vault.csv"),
            ReferenceSet::Retimed => include_str!("../../resources/retimed_vault.csv"),
            ReferenceSet::RealTime => include_str!("../../resources/realtime_vault.csv"),
        }
    }
}

/// The keyframe sets of `vaulter.reference`, one reference vault per item (the FMUs read each from their
/// resources at instantiation).
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceVaults {
    /// Indexed by item order, as [`ReferenceSet::ALL`].
    sets: [ReferenceVault; ReferenceSet::ALL.len()],
}

impl ReferenceVaults {
    /// The sets built into the crate.
    pub fn builtin() -> Self {
        Self {
            sets: ReferenceSet::ALL.map(ReferenceVault::builtin_set),
        }
    }

    /// Every set from its file in `dir` ([`ReferenceSet::file_name`]). A file that cannot be read gives the
    /// built-in set and a warning naming the file; a file that exists but does not parse is an error naming it.
    /// A folder that cannot be read at all gives every built-in set and one warning.
    pub fn load(dir: &std::path::Path) -> Result<(Self, Vec<String>), VaultError> {
        if let Err(e) = std::fs::read_dir(dir) {
            return Ok((
                Self::builtin(),
                vec![format!(
                    "cannot read the resources folder {}: {e}; using the built-in reference vault {} (and the \
                     other built-in keyframe sets)",
                    dir.display(),
                    ReferenceSet::Drucker2018.file_name()
                )],
            ));
        }
        let mut warnings = vec![];
        let mut sets = Self::builtin().sets;
        for (set, slot) in ReferenceSet::ALL.into_iter().zip(sets.iter_mut()) {
            let path = dir.join(set.file_name());
            match std::fs::read_to_string(&path) {
                Ok(text) => {
                    *slot = ReferenceVault::parse(&text).map_err(|e| match e {
                        VaultError::Reference(m) => {
                            VaultError::Reference(format!("{}: {m}", path.display()))
                        }
                        other => other,
                    })?
                }
                Err(e) => warnings.push(format!(
                    "cannot read {}: {e}; using the built-in reference vault {}",
                    path.display(),
                    set.file_name()
                )),
            }
        }
        Ok((Self { sets }, warnings))
    }

    /// The set `set`.
    pub fn get(&self, set: ReferenceSet) -> &ReferenceVault {
        let i = ReferenceSet::ALL
            .iter()
            .position(|s| *s == set)
            .expect("every set is in ReferenceSet::ALL");
        &self.sets[i]
    }
}

impl Default for ReferenceVaults {
    fn default() -> Self {
        Self::builtin()
    }
}

/// The expected header columns.
const COLUMNS: [&str; 9] = [
    "name",
    "phi_deg",
    "hrel",
    "theta1_deg",
    "theta2_deg",
    "theta3_deg",
    "theta4_deg",
    "theta5_deg",
    "theta6_deg",
];

/// One keyframe of the reference vault.
#[derive(Clone, Debug, PartialEq)]
pub struct Keyframe {
    /// Phase name from the file.
    pub name: String,
    /// Pole chord angle φ (rad) at which the keyframe applies in the first part, if it belongs to it.
    pub phi: Option<f64>,
    /// Relative mass height h_m/L at which the keyframe applies in the second part, if it belongs to it.
    pub hrel: Option<f64>,
    /// Segment angles θ1..θ6.
    pub posture: Posture,
    /// Mass centre of the posture in x2–y2 (m), Eq. (1), hands at the origin.
    pub com: [f64; 2],
}

/// The reference vault: keyframes in file order plus the derived COM tables of Eq. (4).
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceVault {
    keyframes: Vec<Keyframe>,
    angle_table: Vec<(f64, [f64; 2])>,
    hrel_table: Vec<(f64, [f64; 2])>,
    /// The `# scenario:` parameters (FMI name, value as written), in file order.
    scenario: Vec<(String, String)>,
}

impl Default for ReferenceVault {
    /// The built-in reference vault.
    fn default() -> Self {
        Self::builtin()
    }
}

fn err(line: usize, msg: impl std::fmt::Display) -> VaultError {
    VaultError::Reference(format!("line {line}: {msg}"))
}

fn err_col(line: usize, col: usize, msg: impl std::fmt::Display) -> VaultError {
    VaultError::Reference(format!(
        "line {line}, column {col} ({}): {msg}",
        COLUMNS[col - 1]
    ))
}

fn parse_number(field: &str, line: usize, col: usize) -> Result<f64, VaultError> {
    let v: f64 = field
        .parse()
        .map_err(|_| err_col(line, col, format!("cannot read '{field}' as a number")))?;
    if !v.is_finite() {
        return Err(err_col(line, col, format!("'{field}' is not finite")));
    }
    Ok(v)
}

fn parse_optional(field: &str, line: usize, col: usize) -> Result<Option<f64>, VaultError> {
    if field.is_empty() || field == "-" {
        Ok(None)
    } else {
        parse_number(field, line, col).map(Some)
    }
}

/// Linear interpolation in a table with strictly increasing keys, clamped outside it.
fn interpolate(table: &[(f64, [f64; 2])], key: f64, mode: Interpolation) -> [f64; 2] {
    let (first, last) = (table[0], table[table.len() - 1]);
    if key.is_nan() || key <= first.0 {
        return first.1;
    }
    if key >= last.0 {
        return last.1;
    }
    // first index with table[i].0 > key; 1 <= i <= len-1 here
    let i = table.partition_point(|e| e.0 <= key);
    let (k0, a) = table[i - 1];
    let (k1, b) = table[i];
    let s = (key - k0) / (k1 - k0);
    if mode == Interpolation::Linear {
        return [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
    }
    // Fritsch–Carlson monotone cubic Hermite: slopes are harmonic means of the neighbouring secants (zero at
    // the ends and at local extrema), so the curve is C¹, passes through every keyframe and never overshoots.
    let n = table.len();
    let secant =
        |j: usize, c: usize| (table[j + 1].1[c] - table[j].1[c]) / (table[j + 1].0 - table[j].0);
    let slope = |j: usize, c: usize| -> f64 {
        if j == 0 || j == n - 1 {
            return 0.0;
        }
        let (s0, s1) = (secant(j - 1, c), secant(j, c));
        if s0 * s1 <= 0.0 {
            0.0
        } else {
            2.0 * s0 * s1 / (s0 + s1)
        }
    };
    let h = k1 - k0;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let mut out = [0.0; 2];
    for (c, o) in out.iter_mut().enumerate() {
        *o = h00 * a[c] + h10 * h * slope(i - 1, c) + h01 * b[c] + h11 * h * slope(i, c);
    }
    out
}

impl ReferenceVault {
    /// Parses the keyframe text described in the module documentation. Errors name the line (1-based,
    /// counting every line of `text`) and, where one field is at fault, the column (1-based) and its name.
    pub fn parse(text: &str) -> Result<Self, VaultError> {
        let mut header_seen = false;
        let mut keyframes = Vec::new();
        // (key, line) of the previous entry of each table, for the monotonicity message
        let mut last_phi: Option<(f64, usize)> = None;
        let mut last_hrel: Option<(f64, usize)> = None;
        let mut scenario: Vec<(String, String)> = Vec::new();
        let mut probe = VaultParams::default();

        for (idx, raw) in text.lines().enumerate() {
            let line = idx + 1;
            let trimmed = raw.trim();
            if let Some(list) = trimmed
                .strip_prefix('#')
                .and_then(|c| c.trim_start().strip_prefix(SCENARIO_DIRECTIVE))
            {
                for item in list.split_whitespace() {
                    let (name, value) = item.split_once('=').ok_or_else(|| {
                        err(line, format!("scenario item '{item}' is not name=value"))
                    })?;
                    probe
                        .set_by_name(name, value)
                        .map_err(|e| err(line, format!("scenario item '{item}': {e}")))?;
                    if name == "vaulter.reference" {
                        return Err(err(line, "the scenario cannot choose the keyframe set itself (vaulter.reference)"));
                    }
                    scenario.push((name.to_string(), value.to_string()));
                }
                probe
                    .validate()
                    .map_err(|e| err(line, format!("scenario: {e}")))?;
                continue;
            }
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = trimmed.split(',').map(str::trim).collect();
            if fields.len() != COLUMNS.len() {
                return Err(err(
                    line,
                    format!(
                        "expected {} comma-separated columns, found {}",
                        COLUMNS.len(),
                        fields.len()
                    ),
                ));
            }
            if !header_seen {
                for (c, (got, want)) in fields.iter().zip(COLUMNS.iter()).enumerate() {
                    if !got.eq_ignore_ascii_case(want) {
                        return Err(err_col(
                            line,
                            c + 1,
                            format!("header must name '{want}', found '{got}'"),
                        ));
                    }
                }
                header_seen = true;
                continue;
            }

            let name = fields[0];
            if name.is_empty() {
                return Err(err_col(line, 1, "empty keyframe name"));
            }
            let phi_deg = parse_optional(fields[1], line, 2)?;
            let hrel = parse_optional(fields[2], line, 3)?;
            if phi_deg.is_none() && hrel.is_none() {
                return Err(err(
                    line,
                    format!("keyframe '{name}' has neither phi_deg nor hrel, so no table uses it"),
                ));
            }
            let mut deg = [0.0; 6];
            for (k, d) in deg.iter_mut().enumerate() {
                *d = parse_number(fields[3 + k], line, 4 + k)?;
            }
            let phi = phi_deg.map(f64::to_radians);

            if let Some(p) = phi_deg {
                if let Some((prev, prev_line)) = last_phi {
                    if p <= prev {
                        return Err(err_col(
                            line,
                            2,
                            format!(
                                "phi_deg must increase strictly: {p} after {prev} on line {prev_line}"
                            ),
                        ));
                    }
                }
                last_phi = Some((p, line));
            }
            if let Some(h) = hrel {
                if let Some((prev, prev_line)) = last_hrel {
                    if h <= prev {
                        return Err(err_col(
                            line,
                            3,
                            format!(
                                "hrel must increase strictly: {h} after {prev} on line {prev_line}"
                            ),
                        ));
                    }
                }
                last_hrel = Some((h, line));
            }

            let posture = Posture::from_degrees(deg);
            keyframes.push(Keyframe {
                name: name.to_string(),
                phi,
                hrel,
                posture,
                com: body::com(&posture),
            });
        }

        if !header_seen {
            return Err(VaultError::Reference(
                "no header line: expected 'name,phi_deg,hrel,theta1_deg,...,theta6_deg'".into(),
            ));
        }
        let angle_table: Vec<_> = keyframes
            .iter()
            .filter_map(|k| k.phi.map(|p| (p, k.com)))
            .collect();
        let hrel_table: Vec<_> = keyframes
            .iter()
            .filter_map(|k| k.hrel.map(|h| (h, k.com)))
            .collect();
        if angle_table.len() < 2 {
            return Err(VaultError::Reference(format!(
                "the phi table (column 2, phi_deg) needs at least 2 keyframes, found {}",
                angle_table.len()
            )));
        }
        if hrel_table.len() < 2 {
            return Err(VaultError::Reference(format!(
                "the hrel table (column 3, hrel) needs at least 2 keyframes, found {}",
                hrel_table.len()
            )));
        }
        Ok(ReferenceVault {
            keyframes,
            angle_table,
            hrel_table,
            scenario,
        })
    }

    /// The reference vault shipped with the crate, `resources/reference_vault.csv` (see its header for
    /// where every number comes from).
    pub fn builtin() -> Self {
        Self::parse(include_str!("../../resources/reference_vault.csv"))
            .expect("built-in resources/reference_vault.csv is valid")
    }

    /// The built-in keyframe set `set` (`vaulter.reference`): [`builtin`](Self::builtin) for drucker2018,
    /// `resources/retimed_vault.csv` for retimed, `resources/realtime_vault.csv` for realTime (see each file's
    /// header for where its numbers come from).
    pub fn builtin_set(set: ReferenceSet) -> Self {
        Self::parse(set.builtin_text())
            .unwrap_or_else(|e| panic!("built-in resources/{} is invalid: {e}", set.file_name()))
    }

    /// The built-in keyframe set that the parameters select (`vaulter.reference`).
    pub fn for_params(p: &VaultParams) -> Self {
        Self::builtin_set(p.vaulter_reference)
    }

    /// Reads and parses a keyframe file; errors are prefixed with the path.
    pub fn from_file(path: &std::path::Path) -> Result<Self, VaultError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| VaultError::Reference(format!("{}: {e}", path.display())))?;
        Self::parse(&text).map_err(|e| match e {
            VaultError::Reference(m) => VaultError::Reference(format!("{}: {m}", path.display())),
            other => other,
        })
    }

    /// The parameters the set was made for (its `# scenario:` lines: FMI name, value as written), in file
    /// order; empty for a set made for the default parameters.
    pub fn scenario(&self) -> &[(String, String)] {
        &self.scenario
    }

    /// All keyframes in file order.
    pub fn keyframes(&self) -> &[Keyframe] {
        &self.keyframes
    }

    /// The first-part table (φ in rad, COM in x2–y2 in m), φ strictly increasing.
    pub fn angle_table(&self) -> &[(f64, [f64; 2])] {
        &self.angle_table
    }

    /// The second-part table (h_m,rel, COM in x2–y2 in m), h_m,rel strictly increasing.
    pub fn hrel_table(&self) -> &[(f64, [f64; 2])] {
        &self.hrel_table
    }

    /// Eq. (4), first part: COM in x2–y2 at pole chord angle `phi` (rad), linear between keyframes and
    /// clamped to the first/last entry outside the table (also for NaN, which gives the first entry).
    pub fn com_by_angle(&self, phi: f64) -> [f64; 2] {
        interpolate(&self.angle_table, phi, Interpolation::Linear)
    }

    /// [`com_by_angle`](Self::com_by_angle) with a choice of interpolation.
    pub fn com_by_angle_with(&self, phi: f64, mode: Interpolation) -> [f64; 2] {
        interpolate(&self.angle_table, phi, mode)
    }

    /// [`com_by_hrel`](Self::com_by_hrel) with a choice of interpolation.
    pub fn com_by_hrel_with(&self, hrel: f64, mode: Interpolation) -> [f64; 2] {
        interpolate(&self.hrel_table, hrel, mode)
    }

    /// Eq. (4), second part: COM in x2–y2 at relative mass height `hrel` = h_m/L, linear between
    /// keyframes and clamped outside the table (NaN gives the first entry).
    pub fn com_by_hrel(&self, hrel: f64) -> [f64; 2] {
        interpolate(&self.hrel_table, hrel, Interpolation::Linear)
    }

    /// COM in x2–y2 of the first keyframe (the take-off posture), m.
    pub fn takeoff_com(&self) -> [f64; 2] {
        self.keyframes[0].com
    }

    /// Distance (m) between the COM at the end of the φ table and at the start of the h_m,rel table: the
    /// jump Eq. (4) makes at the switch if the h_m,rel there is at or below the table start. Zero for the
    /// built-in vault, whose maximum-bend keyframe ends one table and begins the other.
    pub fn switch_gap(&self) -> f64 {
        let a = self.angle_table[self.angle_table.len() - 1].1;
        let b = self.hrel_table[0].1;
        (a[0] - b[0]).hypot(a[1] - b[1])
    }
}

impl VaultParams {
    /// Sets the parameters of `reference`'s scenario ([`ReferenceVault::scenario`]), the others unchanged.
    pub fn apply_scenario(&mut self, reference: &ReferenceVault) -> Result<(), VaultError> {
        for (name, value) in reference.scenario() {
            self.set_by_name(name, value)?;
        }
        Ok(())
    }

    /// The parameters of `reference`'s scenario that these parameters do not have: "name = value (the set
    /// was made for value)", in the scenario's order.
    pub fn scenario_differences(&self, reference: &ReferenceVault) -> Vec<String> {
        let mut want = self.clone();
        if want.apply_scenario(reference).is_err() {
            return vec!["the scenario does not apply".into()];
        }
        reference
            .scenario()
            .iter()
            .filter_map(|(name, value)| {
                let info = PARAMETERS.iter().find(|i| i.name == name)?;
                let made = (info.get)(&want);
                // With the stiffness from a flex number pole.E is only the calibration's first guess: the
                // modulus the pole is built with is the one to compare.
                if name == "pole.E" && self.pole_stiffness_from == StiffnessFrom::FlexNumber {
                    return match self.pole_modulus() {
                        Ok(e) if ((e - made) / made).abs() <= 1e-6 => None,
                        Ok(e) => Some(format!(
                            "pole.E = {e} calibrated to pole.flexTarget = {} cm (the set was made for {value})",
                            self.pole_flex_target
                        )),
                        Err(_) => Some(format!(
                            "pole.E: the calibration to pole.flexTarget = {} cm fails (the set was made for {value})",
                            self.pole_flex_target
                        )),
                    };
                }
                let have = (info.get)(self);
                (have.to_bits() != made.to_bits())
                    .then(|| format!("{name} = {have} (the set was made for {value})"))
            })
            .collect()
    }
}
