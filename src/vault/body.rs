//! PROVISIONAL (owned by the body-model helper): the 6-segment vaulter of Table 1.

/// A body segment of Table 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub name: &'static str,
    pub length: f64,
    pub mass: f64,
}

pub const SEGMENTS: [Segment; 0] = [];

/// Segment angles θ1..θ6 (rad).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Posture {
    pub theta: [f64; 6],
}
