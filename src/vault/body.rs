//! The six-segment planar vaulter of Drücker et al. (2018), section 2.1, after Ekevad & Lundberg:
//! segments A forearm, B upper arm, C head, D trunk, E thigh, F shank (Table 1), reduced to one mass
//! centre by Eq. (1).
//!
//! # Frame
//! Everything here is expressed in the tip frame x2–y2 of the paper: origin at the upper pole tip, which
//! is the top hand; x2 = unit tangent of the pole at the tip pointing from base to tip; y2 = x2 rotated
//! +90° (CCW). The vaulter hangs on the underside of the pole, +y2.
//!
//! # Geometry (the definition for which Eq. (1) is evaluated exactly)
//! The paper names the chain A–B–C–D–E–F "sequentially connected" with an extra neck joint, but does not
//! draw how a head can sit between the upper arm and the trunk. We use the planar reading that keeps the
//! chain sequential and puts the head where it is in a hang with the arms overhead, *between the arms*:
//!
//! * Every segment has a unit direction `u_i = (cos ψ_i, sin ψ_i)`, the absolute angles being the running
//!   sums of the relative angles: `ψ_A = θ1` (measured from x2), `ψ_B = ψ_A + θ2`, `ψ_C = ψ_B + θ3`,
//!   `ψ_D = ψ_C + θ4`, `ψ_E = ψ_D + θ5`, `ψ_F = ψ_E + θ6` (all CCW positive, radians).
//! * A forearm runs from the hands (origin) to the elbow `W = l_A u_A`; B upper arm from the elbow to the
//!   shoulder `S = W + l_B u_B`.
//! * C head is attached at the shoulder (the base of the neck) and points **along the chain towards the
//!   shoulder**: `u_C` runs from the crown to the neck, so the head occupies `S − l_C u_C … S`. With
//!   `θ3 = 0` the head lies back along the upper arms, between the arms overhead.
//! * D trunk runs from the shoulder to the hip `P = S + l_D u_D`; θ4 is the neck angle (head vs trunk),
//!   so the anatomical shoulder angle between upper arm and trunk is `θ3 + θ4`.
//! * E thigh runs from the hip to the knee `K = P + l_E u_E`, F shank from the knee to the ankle
//!   `K + l_F u_F`.
//! * Mass centres at mid-length of each segment (as in Ekevad & Lundberg).
//!
//! With this definition the straight chain with the arms overhead (`θ = (π, 0, 0, 0, 0, 0)`, body hanging
//! along −x2) has its COM 87.316 36 kg·m / 80.04 kg = 1.090 91 m from the hands, the 1.09 m of the
//! published description. (A head continuing the chain beyond the shoulders instead would give 1.390 m.)
//!
//! # Sign conventions for readers of the keyframes
//! A vaulter hanging along −x2 faces −y2 (the pole side): the front of every segment is `u_i` rotated +90°.
//! Hence hip flexion is θ5 > 0, knee flexion θ6 < 0, elbow flexion θ2 < 0 (the elbow moves to the front),
//! closing the shoulder (arms from overhead towards the hips) is θ3 + θ4 > 0, and the rock-back is a CCW
//! rotation of the body (ψ increasing).

/// A body segment of Table 1 (Drücker et al. 2018, data from Ekevad & Lundberg).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Segment name as in Table 1.
    pub name: &'static str,
    /// Segment length, m.
    pub length: f64,
    /// Segment mass, kg.
    pub mass: f64,
}

/// Table 1, in chain order A forearm, B upper arm, C head, D trunk, E thigh, F shank. Arms and legs are one
/// equivalent segment each (both limbs together).
pub const SEGMENTS: [Segment; 6] = [
    Segment {
        name: "forearm",
        length: 0.363,
        mass: 3.52,
    },
    Segment {
        name: "upper arm",
        length: 0.343,
        mass: 4.48,
    },
    Segment {
        name: "head",
        length: 0.332,
        mass: 6.48,
    },
    Segment {
        name: "trunk",
        length: 0.526,
        mass: 39.8,
    },
    Segment {
        name: "thigh",
        length: 0.447,
        mass: 16.0,
    },
    Segment {
        name: "shank",
        length: 0.521,
        mass: 9.76,
    },
];

/// Indices into [`SEGMENTS`] and into the arrays returned by this module.
pub const FOREARM: usize = 0;
/// Upper arm index.
pub const UPPER_ARM: usize = 1;
/// Head index.
pub const HEAD: usize = 2;
/// Trunk index.
pub const TRUNK: usize = 3;
/// Thigh index.
pub const THIGH: usize = 4;
/// Shank index.
pub const SHANK: usize = 5;

/// Segment angles θ1..θ6 (rad): θ1 from x2 to the forearm, θ2..θ6 between consecutive segments of the chain
/// A→B→C→D→E→F, CCW positive (see the module documentation for the exact geometry).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Posture {
    /// Relative segment angles θ1–θ6 (rad), as in the reference vault file.
    pub theta: [f64; 6],
}

impl Posture {
    /// A posture from angles in degrees.
    pub fn from_degrees(deg: [f64; 6]) -> Self {
        Posture {
            theta: deg.map(f64::to_radians),
        }
    }

    /// The straight chain with the arms overhead, hanging along −x2: θ = (π, 0, 0, 0, 0, 0).
    pub fn straight_hang() -> Self {
        Posture {
            theta: [std::f64::consts::PI, 0.0, 0.0, 0.0, 0.0, 0.0],
        }
    }

    /// Absolute segment directions ψ_A..ψ_F (rad from x2): the running sums of θ.
    pub fn absolute_angles(&self) -> [f64; 6] {
        let mut psi = [0.0; 6];
        let mut acc = 0.0;
        for (p, t) in psi.iter_mut().zip(self.theta.iter()) {
            acc += t;
            *p = acc;
        }
        psi
    }
}

/// Both end points of every segment in x2–y2 (m), hands at the origin, in chain order. Each pair is
/// ordered along the segment direction `u_i`: forearm hands→elbow, upper arm elbow→shoulder, head
/// crown→shoulder, trunk shoulder→hip, thigh hip→knee, shank knee→ankle.
pub fn segment_endpoints(p: &Posture) -> [[[f64; 2]; 2]; 6] {
    let psi = p.absolute_angles();
    let u = psi.map(|a| [a.cos(), a.sin()]);
    let l = SEGMENTS.map(|s| s.length);
    let add = |a: [f64; 2], s: f64, d: [f64; 2]| [a[0] + s * d[0], a[1] + s * d[1]];
    let hands = [0.0, 0.0];
    let elbow = add(hands, l[FOREARM], u[FOREARM]);
    let shoulder = add(elbow, l[UPPER_ARM], u[UPPER_ARM]);
    let crown = add(shoulder, -l[HEAD], u[HEAD]);
    let hip = add(shoulder, l[TRUNK], u[TRUNK]);
    let knee = add(hip, l[THIGH], u[THIGH]);
    let ankle = add(knee, l[SHANK], u[SHANK]);
    [
        [hands, elbow],
        [elbow, shoulder],
        [crown, shoulder],
        [shoulder, hip],
        [hip, knee],
        [knee, ankle],
    ]
}

/// Mass centres x_i of the segments (mid-length) in x2–y2 (m), hands at the origin, in chain order.
pub fn segment_positions(p: &Posture) -> [[f64; 2]; 6] {
    segment_endpoints(p).map(|[a, b]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])])
}

/// Total mass Σ m_i of Table 1 (80.04 kg; the paper rounds it to the 80 kg point mass).
pub fn total_mass() -> f64 {
    SEGMENTS.iter().map(|s| s.mass).sum()
}

/// Eq. (1): the mass centre x_m = Σ x_i m_i / Σ m_i in x2–y2 (m), hands at the origin.
pub fn com(p: &Posture) -> [f64; 2] {
    let x = segment_positions(p);
    let mut s = [0.0, 0.0];
    for (xi, seg) in x.iter().zip(SEGMENTS.iter()) {
        s[0] += seg.mass * xi[0];
        s[1] += seg.mass * xi[1];
    }
    let m = total_mass();
    [s[0] / m, s[1] / m]
}
