//! A pole profile given as a table along the length (`pole.profile = table`): at stations
//! u = s/L from the base (0) to the tip (1) the outer radius, the wall thickness and the modulus as ratios of
//! the pole's base values (`pole.radius`, `pole.thickness`, and the modulus `pole.E` or the one calibrated
//! to the flex number), linear between the stations. It replaces the standard taper and stiffness bump of
//! [`TubeProfile`](super::TubeProfile); both pole models read it through the same
//! `radius_at` / `wall_at` / `stiffness_multiplier`.
//!
//! # File format (`resources/pole_profile.csv`)
//! Plain comma-separated text, no quoting. Lines that are empty or whose first non-blank character is `#`
//! are ignored. The first other line is the header and must read (case-insensitive, blanks ignored)
//!
//! `u,radius_ratio,wall_ratio,stiffness_ratio`
//!
//! then one station per line: `u` strictly increasing from exactly 0 (the base) to exactly 1 (the tip),
//! every ratio finite, > 0 and at most [`ProfileTable::MAX_RATIO`], the wall ratio at most what keeps the wall within the radius (checked against
//! the pole's radius and wall when the vault is built), between 2 and [`ProfileTable::MAX_STATIONS`] stations.
//! The table is held by value (a fixed array), so a profile stays `Copy` and a vault state carries it whole.

/// The profile table: stations u and the three ratios at each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileTable {
    n: usize,
    u: [f64; ProfileTable::MAX_STATIONS],
    /// radius, wall, stiffness ratio at each station.
    ratios: [[f64; 3]; ProfileTable::MAX_STATIONS],
}

/// The header the file must have.
pub const PROFILE_TABLE_HEADER: [&str; 4] = ["u", "radius_ratio", "wall_ratio", "stiffness_ratio"];

impl ProfileTable {
    /// Largest number of stations.
    pub const MAX_STATIONS: usize = 64;
    /// Largest ratio (of the base radius, wall or modulus) a station may have.
    pub const MAX_RATIO: f64 = 10.0;

    /// A table from its stations (u, radius ratio, wall ratio, stiffness ratio); the error says which
    /// station is wrong and why (1-based station numbers).
    pub fn new(stations: &[[f64; 4]]) -> Result<Self, String> {
        if stations.len() < 2 || stations.len() > Self::MAX_STATIONS {
            return Err(format!(
                "a profile table needs 2 to {} stations, found {}",
                Self::MAX_STATIONS,
                stations.len()
            ));
        }
        let mut t = ProfileTable {
            n: stations.len(),
            u: [0.0; Self::MAX_STATIONS],
            ratios: [[0.0; 3]; Self::MAX_STATIONS],
        };
        for (k, s) in stations.iter().enumerate() {
            let at = |msg: String| format!("station {} (u = {}): {msg}", k + 1, s[0]);
            if let Some(x) = s.iter().find(|x| !x.is_finite()) {
                return Err(at(format!("{x} is not finite")));
            }
            for (j, name) in PROFILE_TABLE_HEADER[1..].iter().enumerate() {
                if s[1 + j] <= 0.0 {
                    return Err(at(format!("{name} {} is not > 0", s[1 + j])));
                }
                if s[1 + j] > Self::MAX_RATIO {
                    return Err(at(format!(
                        "{name} {} is more than {} (a ratio of the pole's base value)",
                        s[1 + j],
                        Self::MAX_RATIO
                    )));
                }
            }
            if k > 0 && s[0] <= stations[k - 1][0] {
                return Err(at(format!(
                    "u must increase strictly: {} after {}",
                    s[0],
                    stations[k - 1][0]
                )));
            }
            t.u[k] = s[0];
            t.ratios[k] = [s[1], s[2], s[3]];
        }
        if stations[0][0] != 0.0 {
            return Err(format!(
                "the first station must be at u = 0 (the base), not {}",
                stations[0][0]
            ));
        }
        if stations[t.n - 1][0] != 1.0 {
            return Err(format!(
                "the last station must be at u = 1 (the tip), not {}",
                stations[t.n - 1][0]
            ));
        }
        Ok(t)
    }

    /// Parses the file format of the module header; errors name the line (1-based).
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut header_seen = false;
        let mut stations = vec![];
        // a byte-order mark (spreadsheets write one) is not part of the header
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let l = raw.trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = l.split(',').map(str::trim).collect();
            if !header_seen {
                let got: Vec<String> = fields.iter().map(|f| f.to_ascii_lowercase()).collect();
                if got != PROFILE_TABLE_HEADER {
                    return Err(format!(
                        "line {line}: the header must be '{}', found '{l}'",
                        PROFILE_TABLE_HEADER.join(",")
                    ));
                }
                header_seen = true;
                continue;
            }
            if fields.len() != 4 {
                return Err(format!(
                    "line {line}: 4 fields expected (u, radius_ratio, wall_ratio, stiffness_ratio), found {}",
                    fields.len()
                ));
            }
            let mut s = [0.0; 4];
            for (j, f) in fields.iter().enumerate() {
                s[j] = f.parse::<f64>().map_err(|_| {
                    format!(
                        "line {line}, column {} ({}): '{f}' is not a number",
                        j + 1,
                        PROFILE_TABLE_HEADER[j]
                    )
                })?;
            }
            stations.push(s);
            if stations.len() > Self::MAX_STATIONS {
                return Err(format!(
                    "line {line}: more than {} stations",
                    Self::MAX_STATIONS
                ));
            }
        }
        if !header_seen {
            return Err(format!(
                "no header line: expected '{}'",
                PROFILE_TABLE_HEADER.join(",")
            ));
        }
        Self::new(&stations)
    }

    /// The stations (u, radius ratio, wall ratio, stiffness ratio), in order.
    pub fn stations(&self) -> Vec<[f64; 4]> {
        (0..self.n)
            .map(|k| {
                let r = self.ratios[k];
                [self.u[k], r[0], r[1], r[2]]
            })
            .collect()
    }

    /// The three ratios at u (linear between the stations, held beyond the ends).
    #[inline]
    pub fn at(&self, u: f64) -> [f64; 3] {
        let us = &self.u[..self.n];
        // (NaN: the base's ratios, not an index out of range)
        if !(u > us[0]) {
            return self.ratios[0];
        }
        if u >= us[self.n - 1] {
            return self.ratios[self.n - 1];
        }
        let k = us.partition_point(|x| *x <= u);
        let (a, b) = (self.ratios[k - 1], self.ratios[k]);
        let s = (u - us[k - 1]) / (us[k] - us[k - 1]);
        [
            a[0] + s * (b[0] - a[0]),
            a[1] + s * (b[1] - a[1]),
            a[2] + s * (b[2] - a[2]),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_is_read_and_interpolated_linearly() {
        let t = ProfileTable::parse(
            "# a comment\n\nU, Radius_Ratio, wall_ratio, stiffness_ratio\n0,1,1,1\n0.5,0.9,1.0,1.2\n1,0.8,0.9,1\n",
        )
        .unwrap();
        assert_eq!(t.stations().len(), 3);
        assert_eq!(t.at(0.0), [1.0, 1.0, 1.0]);
        assert_eq!(t.at(1.0), [0.8, 0.9, 1.0]);
        let m = t.at(0.25);
        assert!((m[0] - 0.95).abs() < 1e-15 && (m[1] - 1.0).abs() < 1e-15);
        assert!((m[2] - 1.1).abs() < 1e-15);
        let m = t.at(0.75);
        assert!((m[0] - 0.85).abs() < 1e-15 && (m[1] - 0.95).abs() < 1e-15);
        assert_eq!(t.at(0.5), [0.9, 1.0, 1.2]);
        assert_eq!(t.at(f64::NAN), [1.0, 1.0, 1.0]);
        let bom = ProfileTable::parse(
            "\u{feff}u,radius_ratio,wall_ratio,stiffness_ratio\n0,1,1,1\n1,1,1,1\n",
        );
        assert!(bom.is_ok(), "{bom:?}");
    }

    #[test]
    fn a_bad_table_is_refused_naming_what_is_wrong() {
        let h = "u,radius_ratio,wall_ratio,stiffness_ratio\n";
        let cases = [
            ("0,1,1,1\n1,1,1,1\n", "line 1: the header must be"),
            ("", "no header line"),
            (&format!("{h}0,1,1,1\n"), "2 to 64 stations, found 1"),
            (&format!("{h}0,1,1\n1,1,1,1\n"), "line 2: 4 fields expected"),
            (
                &format!("{h}0,1,x,1\n1,1,1,1\n"),
                "column 3 (wall_ratio): 'x' is not a number",
            ),
            (
                &format!("{h}0,1,1,1\n0.5,1,1,1\n0.5,1,1,1\n1,1,1,1\n"),
                "station 3 (u = 0.5): u must increase strictly",
            ),
            (
                &format!("{h}0.1,1,1,1\n1,1,1,1\n"),
                "first station must be at u = 0",
            ),
            (
                &format!("{h}0,1,1,1\n0.9,1,1,1\n"),
                "last station must be at u = 1",
            ),
            (
                &format!("{h}0,1,1,1\n1,0,1,1\n"),
                "station 2 (u = 1): radius_ratio 0 is not > 0",
            ),
            (
                &format!("{h}0,1,1,-1\n1,1,1,1\n"),
                "stiffness_ratio -1 is not > 0",
            ),
            (&format!("{h}0,1,1,inf\n1,1,1,1\n"), "inf is not finite"),
            (
                &format!("{h}0,1,1,11\n1,1,1,1\n"),
                "stiffness_ratio 11 is more than 10",
            ),
        ];
        for (text, want) in cases {
            let e = ProfileTable::parse(text).unwrap_err();
            assert!(e.contains(want), "{text:?}: {e}");
        }
        let many: String = (0..=64)
            .map(|k| format!("{},1,1,1\n", k as f64 / 64.0))
            .collect();
        let e = ProfileTable::parse(&format!("{h}{many}")).unwrap_err();
        assert!(e.contains("more than 64 stations"), "{e}");
    }
}
