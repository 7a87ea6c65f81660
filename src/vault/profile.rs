//! The pole as it is built: its profile along the length (linear taper of the outer
//! radius and of the wall, a raised-cosine stiffness multiplier for a stiffer middle, a pre-bend), the
//! continuum pole's mesh and material, the simulated flex test of that pole, and the calibration of the
//! modulus from a flex number.
//!
//! # Profile
//! At the arc-length fraction u = s/L from the base (0) to the tip (1):
//! - outer radius R(u) = R (1 + (r_tip − 1) u), wall t(u) = t (1 + (t_tip − 1) u) (`pole.radiusTipRatio`,
//!   `pole.thicknessTipRatio`);
//! - modulus E(u) = E m(u), m(u) = 1 + A (1 + cos(2π (u − u_c)/w))/2 for |u − u_c| < w/2, else 1
//!   (`pole.stiffnessBump` A, `…Width` w, `…Center` u_c): a sail piece or extra wraps stiffen the laminate,
//!   so the multiplier scales the whole section (EA, EI and κGA alike);
//! - pre-bend: the unloaded centre line is a half sine across the chord, w(ξ) = sag sin(π ξ), ξ the chord
//!   fraction, with the chord shortened so that the centre line is still L long (`pole.preBend`).
//!
//! Each beam element takes the section at its mid-length; the nodes lie on the pre-bent centre line, so the
//! pre-bent pole is stress-free in its initial shape (the corotational element measures deformation from its
//! own reference chord). A uniform straight pole is built with exactly the arithmetic of
//! [`Model::add_beam`], so the paper's vault stays bit-identical.
//!
//! # The continuum pole (`pole.model = continuum`)
//! The same law ([`TubeProfile`], whose arithmetic [`VaultParams::section_at`] uses too): the mesher gives
//! each node ring its station's R(u) and t(u) (with its own exact-section polygon radii, so every ring has the
//! tube's exact A and I there), each hexahedron the multiplier m(u) at its axial centre on E, μ and κ
//! (ν and the density unchanged). For a tube a modulus multiplier scales EA, EI and GA alike — exactly what
//! the beam's multiplier on E does (EA, EI and κGA; density unchanged), so the two models take the bump
//! identically. The pre-bend puts the tube's stress-free axis on the same half sine (sag along the side the
//! beam bends, chord from the arc length L), each ring normal to the axis; the top reference node sits at the
//! chord's end and the tip frame x2 along the axis tangent there. `pole.EI` is E m(½) I(½) for both. The
//! flex test on the continuum is `VaultParams::flex_number_continuum` on that
//! mesh (a pre-bent one measured from its unloaded mid-span). Refused for the continuum: damping, box
//! friction and a flex-test overhang.
//!
//! # Flex test and calibration
//! The flex test (section 2.2) supports the pole on two pins `flexTest.overhang` from its ends (0: at the
//! ends, the paper's), one free to slide, and hangs `flexTest.mass` at mid-span (no self-weight); the flex
//! number is the nonlinear static mid-span deflection in cm. A pre-bent pole lies with its bend along the
//! load. With `pole.stiffnessFrom` = flexNumber the modulus E (the stiffness scale of the whole profile) is
//! found so that the flex number is `pole.flexTarget`: the deflection is nearly ∝ 1/E, so a secant on
//! (ln E, ln f) from E = pole.E converges in a few flex tests, to 1e-10 relative (1e-9 cm).

use super::error::VaultError;
use super::params::{PoleModel, ProfileSource, StiffnessFrom, VaultParams};
use crate::engine::solid::TubeProfile;
use crate::engine::{
    Constraint, CorotBeam, Dof, Model, NewtonSettings, NodeKind, Statics, TubeSection,
};
use std::f64::consts::PI;

/// Relative tolerance of the calibrated flex number.
const CALIBRATION_REL_TOL: f64 = 1e-10;
/// Flex tests a calibration may take.
const CALIBRATION_MAX_TESTS: usize = 40;
/// Load steps of the flex test.
const FLEX_LOAD_STEPS: usize = 4;

impl VaultParams {
    /// Whether the pole is a uniform tube (no taper, no stiffness bump).
    pub fn is_uniform_pole(&self) -> bool {
        self.pole_profile == ProfileSource::Standard
            && self.pole_radius_tip_ratio == 1.0
            && self.pole_thickness_tip_ratio == 1.0
            && self.pole_stiffness_bump == 0.0
    }

    /// The stiffness multiplier m(u) at the arc-length fraction u (module header).
    pub fn stiffness_multiplier(&self, u: f64) -> f64 {
        self.tube_profile().stiffness_multiplier(u)
    }

    /// The profile as the continuum mesher takes it (the same law: the beam's sections use its arithmetic).
    pub fn tube_profile(&self) -> TubeProfile {
        TubeProfile {
            radius_tip_ratio: self.pole_radius_tip_ratio,
            wall_tip_ratio: self.pole_thickness_tip_ratio,
            bump: self.pole_stiffness_bump,
            bump_width: self.pole_stiffness_bump_width,
            bump_center: self.pole_stiffness_bump_center,
            // The bend to the local −y of the tube: in the vault the pole's axis runs at π − φ0, whose −y
            // normal is the beam's bend side (s, c) (see `Rig::beam`); in the flex test along +x, so −y is
            // along the load, as the beam's flex test lies.
            pre_bend: -self.pole_pre_bend,
            table: match self.pole_profile {
                ProfileSource::Standard => None,
                ProfileSource::Table => self.pole_profile_table,
            },
        }
    }

    /// The cross-section at the arc-length fraction u with base modulus `e` (module header).
    pub fn section_at(&self, e: f64, u: f64) -> TubeSection {
        let prof = self.tube_profile();
        TubeSection {
            r_out: prof.radius_at(self.pole_radius, u),
            wall: prof.wall_at(self.pole_thickness, u),
            e: e * prof.stiffness_multiplier(u),
            nu: self.pole_poisson,
            rho: self.pole_density,
        }
    }

    /// The base cross-section with `pole.E` (the paper's uniform tube).
    pub fn section(&self) -> TubeSection {
        TubeSection {
            r_out: self.pole_radius,
            wall: self.pole_thickness,
            e: self.pole_e,
            nu: self.pole_poisson,
            rho: self.pole_density,
        }
    }

    /// Bending stiffness E I of the base section with `pole.E` (N·m²), the paper's EI_eff.
    pub fn bending_stiffness(&self) -> f64 {
        self.section().ei()
    }

    /// Bending stiffness at mid-length of the pole as built (calibrated modulus, profile), N·m²: the FMU's
    /// `pole.EI`. For the uniform pole given by E it is [`bending_stiffness`](Self::bending_stiffness).
    /// With `pole.model = continuum`, the E·I of the meshed section at mid-length (the polygonal ring with
    /// the tube's exact area and second moment: equal to the beam's to rounding).
    pub fn bending_stiffness_used(&self) -> Result<f64, VaultError> {
        let e = self.pole_modulus()?;
        if self.pole_model == PoleModel::Continuum {
            let (m, nodes) = crate::engine::Model::continuum_pole(
                0.0,
                self.tube_mesh(),
                crate::engine::ContinuumMaterial {
                    e,
                    ..self.continuum_material(1.0)
                },
                [0.0, 0.0],
                0.0,
            )
            .map_err(|source| VaultError::Solver {
                time: 0.0,
                context: "continuum pole",
                source,
            })?;
            return Ok(m.continuum_poles()[nodes.pole].ei());
        }
        Ok(self.section_at(e, 0.5).ei())
    }

    /// Euler buckling load of the pinned–pinned pole π² EI/L² (N) with the mid-length EI of
    /// [`bending_stiffness_used`](Self::bending_stiffness_used).
    pub fn buckling_load(&self) -> Result<f64, VaultError> {
        Ok(PI * PI * self.bending_stiffness_used()? / self.pole_length.powi(2))
    }

    /// The base modulus the pole is built with: `pole.E`, or in the flexNumber mode the calibrated one.
    pub fn pole_modulus(&self) -> Result<f64, VaultError> {
        match self.pole_stiffness_from {
            StiffnessFrom::YoungsModulus => Ok(self.pole_e),
            StiffnessFrom::FlexNumber => self.calibrate_modulus(),
        }
    }

    /// The flex number (cm) of the pole as built (module header).
    pub fn flex_number(&self) -> Result<f64, VaultError> {
        self.validate()?;
        self.flex_number_for(self.pole_modulus()?)
    }

    /// The flex number (cm) of this pole's profile with base modulus `e`.
    /// With `pole.model = continuum` the same test on the solid tube
    /// ([`flex_number_continuum`](Self::flex_number_continuum)).
    pub fn flex_number_for(&self, e: f64) -> Result<f64, VaultError> {
        if self.pole_model == PoleModel::Continuum {
            return self.flex_number_continuum(e);
        }
        let l = self.pole_length;
        let n = 2 * self.pole_n_elements.div_ceil(2).max(10);
        let f_o = self.flex_test_overhang / l;
        let n_o = if f_o > 0.0 {
            ((n as f64 * f_o).ceil() as usize).max(1)
        } else {
            0
        };
        // Stations (arc-length fractions): overhang, span, overhang; for no overhang exactly those of add_beam.
        let mut st: Vec<f64> = Vec::with_capacity(n + 2 * n_o + 1);
        st.extend((0..n_o).map(|k| k as f64 / n_o as f64 * f_o));
        st.extend((0..=n).map(|k| {
            let s = k as f64 / n as f64;
            if n_o == 0 {
                s
            } else {
                f_o + s * (1.0 - 2.0 * f_o)
            }
        }));
        st.extend((1..=n_o).map(|k| 1.0 - f_o + k as f64 / n_o as f64 * f_o));
        let (a, b) = ([0.0, 0.0], [l, 0.0]);
        // The bend along the load (−y).
        let pts = centre_line(self, &st, a, b, [0.0, -1.0]);
        let mut m = Model::new(0.0);
        let nodes = add_pole(&mut m, self, e, 1.0, &st, &pts);
        let (left, right, mid) = (nodes[n_o], nodes[n_o + n], nodes[n_o + n / 2]);
        m.pin(left);
        m.add_constraint(Constraint::fix(m.dof_of(right, Dof::Y), pts[n_o + n][1]));
        m.loads.push((
            m.dof_of(mid, Dof::Y),
            -self.flex_test_mass * FLEX_TEST_GRAVITY,
        ));
        let settings = NewtonSettings {
            tol: 1e-10,
            max_iter: 40,
            max_cuts: 0,
            length_scale: l,
        };
        let err = |e: crate::engine::SolverError| VaultError::Solver {
            time: 0.0,
            context: "flex test",
            source: e,
        };
        let mut sol = Statics::new(&m, settings).map_err(err)?;
        let mut q = m.reference_q();
        let mut lam = vec![0.0; m.n_lagrange()];
        for k in 1..=FLEX_LOAD_STEPS {
            sol.solve(&m, &mut q, &mut lam, k as f64 / FLEX_LOAD_STEPS as f64)
                .map_err(err)?;
        }
        Ok(-(q[m.dof_of(mid, Dof::Y)] - pts[n_o + n / 2][1]) * 100.0)
    }

    /// The base modulus whose flex test gives `pole.flexTarget` (module header).
    fn calibrate_modulus(&self) -> Result<f64, VaultError> {
        let target = self.pole_flex_target;
        let fail = |msg: String| VaultError::InvalidParameter {
            name: "pole.flexTarget",
            msg,
        };
        let flex = |e: f64| {
            self.flex_number_for(e).map_err(|err| {
                fail(format!(
                    "the flex test of the calibration failed at E = {e:.6e} Pa: {err}"
                ))
            })
        };
        let (mut e0, mut f0) = (self.pole_e, flex(self.pole_e)?);
        if (f0 - target).abs() <= CALIBRATION_REL_TOL * target {
            return Ok(e0);
        }
        let mut e1 = e0 * f0 / target;
        for _ in 0..CALIBRATION_MAX_TESTS {
            let f1 = flex(e1)?;
            if (f1 - target).abs() <= CALIBRATION_REL_TOL * target {
                return Ok(e1);
            }
            let slope = (f1.ln() - f0.ln()) / (e1.ln() - e0.ln());
            let slope = if slope.is_finite() && slope < 0.0 {
                slope
            } else {
                -1.0
            };
            let e2 = (e1.ln() + (target.ln() - f1.ln()) / slope).exp();
            (e0, f0, e1) = (e1, f1, e2);
            if !(e1.is_finite() && e1 > 0.0) {
                break;
            }
        }
        Err(fail(format!(
            "no modulus gives a flex number of {target} cm (last E = {e1:.6e} Pa gave {f0} cm)"
        )))
    }
}

/// The centre line at the arc-length fractions `st` of a pole from `a` towards `b` (straight: the chord of
/// length L), pre-bent to the side `normal` (unit) by `pole.preBend`. Straight: exactly add_beam's points.
pub(crate) fn centre_line(
    p: &VaultParams,
    st: &[f64],
    a: [f64; 2],
    b: [f64; 2],
    normal: [f64; 2],
) -> Vec<[f64; 2]> {
    let sag = p.pole_pre_bend;
    if sag == 0.0 {
        return st
            .iter()
            .map(|&s| [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])])
            .collect();
    }
    let l = p.pole_length;
    let w = |x: f64| sag * (PI * x).sin();
    // The chord c for which the polyline through the stations is L long (c ← c L / length(c)).
    let length = |c: f64| {
        st.windows(2)
            .map(|s| (c * (s[1] - s[0])).hypot(w(s[1]) - w(s[0])))
            .sum::<f64>()
    };
    let mut c = l;
    for _ in 0..60 {
        c *= l / length(c);
    }
    let d = [(b[0] - a[0]) / l, (b[1] - a[1]) / l];
    st.iter()
        .map(|&s| {
            [
                a[0] + s * c * d[0] + w(s) * normal[0],
                a[1] + s * c * d[1] + w(s) * normal[1],
            ]
        })
        .collect()
}

/// Adds the pole's beam nodes at `pts` (stations `st`) with the section of each element at its mid-station,
/// base modulus `e` and density scaled by `density_factor`; returns the node indices. The same arithmetic as
/// [`Model::add_beam`] for a uniform pole.
pub(crate) fn add_pole(
    model: &mut Model,
    p: &VaultParams,
    e: f64,
    density_factor: f64,
    st: &[f64],
    pts: &[[f64; 2]],
) -> Vec<usize> {
    let nodes: Vec<usize> = pts
        .iter()
        .map(|x| model.add_node(NodeKind::Beam2d, [x[0], x[1], 0.0]))
        .collect();
    for i in 0..nodes.len() - 1 {
        let u = 0.5 * (st[i] + st[i + 1]);
        let sec = TubeSection {
            rho: p.pole_density * density_factor,
            ..p.section_at(e, u)
        };
        let (n1, n2) = (nodes[i], nodes[i + 1]);
        model
            .elements
            .push(CorotBeam::new([n1, n2], pts[i], pts[i + 1], &sec));
    }
    nodes
}

/// The equally spaced stations of a pole of `n` elements (exactly add_beam's).
pub(crate) fn stations(n: usize) -> Vec<f64> {
    (0..=n).map(|i| i as f64 / n as f64).collect()
}

/// Mass hung at mid-span in the flex test (section 2.2: 22.7 kg, 50 lb): the default of `flexTest.mass`.
pub const FLEX_TEST_MASS: f64 = 22.7;
/// The gravity the flex test mass is weighed with.
pub const FLEX_TEST_GRAVITY: f64 = 9.81;

impl VaultParams {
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

    /// The flex test on the continuum pole with modulus `e` (see [`flex_number`](Self::flex_number)): base node
    /// pinned, tip node on a roller, the load spread over the mid-span section
    /// ([`ContinuumPole::section_loads`](crate::engine::ContinuumPole::section_loads)), the deflection that of
    /// the mid-span section's centroid.
    pub(crate) fn flex_number_continuum(&self, e: f64) -> Result<f64, VaultError> {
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

    #[test]
    fn the_uniform_pole_is_built_as_add_beam_builds_it() {
        let p = VaultParams::default();
        let (a, b) = ([0.0, 0.0], [-3.1, 2.2]);
        let mut m1 = Model::new(0.0);
        m1.add_beam(a, b, 7, &p.section());
        let mut m2 = Model::new(0.0);
        let st = stations(7);
        add_pole(
            &mut m2,
            &p,
            p.pole_e,
            1.0,
            &st,
            &centre_line(&p, &st, a, b, [0.0, 1.0]),
        );
        assert_eq!(m1.nodes, m2.nodes);
        assert_eq!(m1.elements, m2.elements);
        assert_eq!(m1.reference_q(), m2.reference_q());
    }

    #[test]
    fn the_bump_and_the_taper() {
        let p = VaultParams {
            pole_stiffness_bump: 0.5,
            pole_stiffness_bump_width: 0.4,
            pole_radius_tip_ratio: 0.8,
            ..VaultParams::default()
        };
        assert_eq!(p.stiffness_multiplier(0.5), 1.5);
        assert_eq!(p.stiffness_multiplier(0.3), 1.0);
        assert!((p.stiffness_multiplier(0.4) - 1.25).abs() < 1e-12);
        assert!((p.section_at(1.0, 1.0).r_out - 0.8 * p.pole_radius).abs() < 1e-15);
        assert!(!p.is_uniform_pole() && VaultParams::default().is_uniform_pole());
    }

    #[test]
    fn a_flex_target_that_no_pole_reaches_names_the_parameter() {
        let p = VaultParams {
            pole_stiffness_from: StiffnessFrom::FlexNumber,
            pole_flex_target: 1e4,
            ..VaultParams::default()
        };
        let e = p.pole_modulus().unwrap_err().to_string();
        assert!(e.contains("pole.flexTarget"), "{e}");
    }
}
