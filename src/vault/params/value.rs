//! What a parameter's value is: its FMI type ([`ParamKind`]), its valid range ([`Range`]) and the trait
//! [`ParamValue`] by which a value is checked, serialised, parsed and exchanged as an FMI value, with its
//! implementations for reals (`f64`) and counts (`usize`); the enumerations implement it in `enums`.

use std::fmt;

use crate::vault::serial::{Reader, Writer};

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
