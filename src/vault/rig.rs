//! Construction of the model of section 2 (Drücker et al. 2018): the pole straight at its initial chord angle,
//! pinned in the box, the vaulter's point mass held at the upper tip by the connector, and where each part sits
//! in the engine's numbering (tip node, mass dofs, pin and connector constraints).
//!
//! The tip frame x2–y2 has x2 along the pole's tangent at the tip (base → tip) and rotates with the tip node:
//! ψ = π − φ0 + θ_tip; [`Rig::psi0`] is its reference angle π − φ0.

use super::profile::{add_pole, centre_line, stations};
use super::{PoleModel, VaultError, VaultParams};
use crate::engine::rotated;
use crate::engine::solid::SolidFields;
use crate::engine::{ContinuumMaterial, ContinuumPole, Dof, Dynamics, Model, NewtonSettings};
use std::sync::Arc;

/// The continuum pole of a rig (`pole.model = continuum`) and the scratch of its field outputs.
#[derive(Clone, Debug)]
pub(crate) struct ContinuumRig {
    pub(crate) pole: Arc<ContinuumPole>,
    /// Field evaluator (element axes once, per-element fields of the last evaluation).
    pub(crate) fields: SolidFields,
    /// The solid's local unknowns (gathered from q).
    pub(crate) u: Vec<f64>,
}

/// The model of section 2 — pole, pin, mass and connector — and where its parts sit.
#[derive(Clone, Debug)]
pub(crate) struct Rig {
    pub(crate) model: Model,
    /// Tip node (node n; node 0 is the base).
    pub(crate) tip: usize,
    /// The mass's x and y dofs.
    pub(crate) mass_dofs: [usize; 2],
    /// The pin's two constraints (x and y of the base).
    pub(crate) pins: [usize; 2],
    /// The connector constraint.
    pub(crate) conn: usize,
    /// Reference angle of the tip frame x2 (base → tip).
    pub(crate) psi0: f64,
    /// The continuum pole (None: the beam).
    pub(crate) continuum: Option<ContinuumRig>,
}

impl Rig {
    /// The pole of `pole.model` at the initial chord angle, base modulus `e` (`VaultParams::pole_modulus`),
    /// pinned at the base, the mass at `rel0` in x2–y2; the pole density scaled by `density_factor` (1, or the
    /// pre-simulation's 1e-6).
    pub(crate) fn new(
        p: &VaultParams,
        e: f64,
        density_factor: f64,
        rel0: [f64; 2],
    ) -> Result<Self, VaultError> {
        match p.pole_model {
            PoleModel::Beam => Ok(Self::beam(p, e, density_factor, rel0)),
            PoleModel::Continuum => Self::continuum(p, e, density_factor, rel0),
        }
    }

    /// The continuum pole: base reference node 0 pinned (free to rotate), the connector on the tip reference
    /// node 1 exactly as on the beam's tip node (dofs 3..6, as a two-node beam's tip would have).
    fn continuum(
        p: &VaultParams,
        e: f64,
        density_factor: f64,
        rel0: [f64; 2],
    ) -> Result<Self, VaultError> {
        let psi0 = std::f64::consts::PI - p.pole_initial_angle;
        let (mut model, nodes) = Model::continuum_pole(
            p.gravity,
            p.tube_mesh(),
            ContinuumMaterial {
                e,
                ..p.continuum_material(density_factor)
            },
            [0.0, 0.0],
            psi0,
        )
        .map_err(|source| VaultError::Solver {
            time: 0.0,
            context: "continuum pole",
            source,
        })?;
        let pins = model.pin(nodes.base);
        let (tp, psi0) = if p.pole_pre_bend == 0.0 {
            (
                [p.pole_length * psi0.cos(), p.pole_length * psi0.sin()],
                psi0,
            )
        } else {
            // The pre-bent tube (its axis on the beam's arc): x2 along the axis tangent at the tip.
            let t = model.continuum_poles()[nodes.pole]
                .solid()
                .mesh
                .axis_at(1.0)
                .1;
            let tip = model.nodes[nodes.tip];
            ([tip[0], tip[1]], psi0 + t[1].atan2(t[0]))
        };
        let r = rotated(psi0, rel0);
        let mass = model.add_mass(p.vaulter_mass, [tp[0] + r[0], tp[1] + r[1]]);
        let mass_dofs = model.mass_dofs(mass);
        let conn = model.add_connector(nodes.tip, mass, psi0, rel0);
        let pole = model.continuum_poles()[nodes.pole].clone();
        let continuum = Some(ContinuumRig {
            fields: SolidFields::new(pole.solid()),
            u: vec![0.0; pole.global_dofs().len()],
            pole,
        });
        Ok(Self {
            model,
            tip: nodes.tip,
            mass_dofs,
            pins,
            conn,
            psi0,
            continuum,
        })
    }

    /// The beam pole: straight, or pre-bent with its profile (see `profile`); also the pre-simulation's pole
    /// for either model (its profile is a centreline velocity field).
    pub(crate) fn beam(p: &VaultParams, e: f64, density_factor: f64, rel0: [f64; 2]) -> Self {
        let (c, s) = (p.pole_initial_angle.cos(), p.pole_initial_angle.sin());
        let mut model = Model::new(p.gravity);
        let st = stations(p.pole_n_elements);
        let chord_end = [-p.pole_length * c, p.pole_length * s];
        // The pre-bend bows the pole upwards and forwards (+x, +y: the normal (s, c) of the chord direction
        // (−c, s)), as the vault bends it.
        let pts = centre_line(p, &st, [0.0, 0.0], chord_end, [s, c]);
        let nodes = add_pole(&mut model, p, e, density_factor, &st, &pts);
        let tip = *nodes.last().expect("at least two nodes");
        let pins = model.pin(nodes[0]);
        // x2 along the tangent at the tip: the chord of a straight pole, the last element of a pre-bent one.
        let psi0 = if p.pole_pre_bend == 0.0 {
            std::f64::consts::PI - p.pole_initial_angle
        } else {
            let (a, b) = (pts[pts.len() - 2], pts[pts.len() - 1]);
            (b[1] - a[1]).atan2(b[0] - a[0])
        };
        let r = rotated(psi0, rel0);
        let tp = model.nodes[tip];
        let mass = model.add_mass(p.vaulter_mass, [tp[0] + r[0], tp[1] + r[1]]);
        let mass_dofs = model.mass_dofs(mass);
        let conn = model.add_connector(tip, mass, psi0, rel0);
        Self {
            model,
            tip,
            mass_dofs,
            pins,
            conn,
            psi0,
            continuum: None,
        }
    }

    /// The connector's target in x2–y2 and whether it still holds.
    pub(crate) fn connector(&self) -> ([f64; 2], bool) {
        let c = &self.model.constraints[self.conn];
        let rel = c
            .connector_target()
            .expect("the rig's connector constraint");
        (rel, c.is_active())
    }

    /// The connector force on the mass in the tip frame x2–y2 at the engine's current state (N).
    pub(crate) fn connector_force(&self, dynamics: &Dynamics) -> [f64; 2] {
        let st = dynamics.state();
        let psi = self.psi0 + st.q[self.model.dof_of(self.tip, Dof::Theta)];
        let lam = dynamics.constraint_multipliers(&self.model, self.conn);
        // The force on the mass is −λ (global); in x2–y2 it is R(ψ)ᵀ(−λ) = R(−ψ)(−λ).
        rotated(-psi, [-lam[0], -lam[1]])
    }

    /// Restores the connector's target and whether it holds (from a serialized state).
    pub(crate) fn set_connector(&mut self, rel: [f64; 2], active: bool) {
        self.model.set_connector_target(self.conn, rel);
        self.model.constraints[self.conn].set_active(active);
    }
}

/// Sets the target of connector `conn` of `model` (inside the engine's prescribe callback, where only the model
/// is at hand).
pub(crate) fn set_connector_target(model: &mut Model, conn: usize, rel: [f64; 2]) {
    model.set_connector_target(conn, rel);
}

/// The Newton settings of the vault's dynamic solver.
pub(crate) fn settings(p: &VaultParams) -> NewtonSettings {
    NewtonSettings {
        tol: p.solver_tolerance,
        max_iter: 25,
        max_cuts: 6,
        length_scale: p.pole_length,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_sits_at_the_relative_position_in_the_tip_frame() {
        let p = VaultParams::default();
        let rel0 = [-1.0, 0.3];
        let rig = Rig::new(&p, p.pole_e, 1.0, rel0).unwrap();
        let n = p.pole_n_elements;
        assert_eq!(rig.tip, n);
        assert_eq!(rig.model.nodes.len(), n + 1);
        let tip = rig.model.nodes[rig.tip];
        let (c, s) = (p.pole_initial_angle.cos(), p.pole_initial_angle.sin());
        assert!(
            (tip[0] + p.pole_length * c).abs() < 1e-12
                && (tip[1] - p.pole_length * s).abs() < 1e-12
        );
        // x2 points from the base to the tip: the mass 1 m behind the hands along the pole lies towards the base.
        let q = rig.model.reference_q();
        let m = [q[rig.mass_dofs[0]], q[rig.mass_dofs[1]]];
        let r = rotated(rig.psi0, rel0);
        assert!((m[0] - tip[0] - r[0]).abs() < 1e-12 && (m[1] - tip[1] - r[1]).abs() < 1e-12);
        assert_eq!(rig.connector(), (rel0, true));
    }

    #[test]
    fn connector_target_and_state_round_trip() {
        let mut rig = Rig::new(&VaultParams::default(), 37.5e9, 1.0, [0.0, 0.0]).unwrap();
        set_connector_target(&mut rig.model, rig.conn, [0.5, -0.25]);
        assert_eq!(rig.connector(), ([0.5, -0.25], true));
        rig.set_connector([0.1, 0.2], false);
        assert_eq!(rig.connector(), ([0.1, 0.2], false));
    }
}
