//! What a vault reports at its current time ([`Outputs`]), computed from the engine's state, and the running
//! outcome metrics (maximum height and where it was reached, largest chord shortening, largest bending strain)
//! that the outputs carry.

use super::control::{Control, Phase};
use super::params::VaultParams;
use super::rig::Rig;
use super::sensor::pole_angle;
use crate::engine::{rotated, Dof, Dynamics};

/// Number of stations along the pole at which its shape is reported.
pub const N_SHAPE_STATIONS: usize = 11;

/// Crossbar window behind the box for a valid trial (section 3, IAAF).
/// The valid trial: the maximum height reached between these distances behind the box (m), section 3.
pub const VALID_X: (f64, f64) = (0.0, 0.8);

/// Everything a vault reports at its current time. SI units, angles in radians.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Outputs {
    /// Vault time.
    pub time: f64,
    /// Mass position (global frame, origin at the box).
    pub mass_x: f64,
    /// Mass height.
    pub mass_y: f64,
    /// Mass velocity, horizontal.
    pub mass_vx: f64,
    /// Mass velocity, vertical.
    pub mass_vy: f64,
    /// Mass acceleration, horizontal.
    pub mass_ax: f64,
    /// Mass acceleration, vertical.
    pub mass_ay: f64,
    /// Pole tip position, horizontal.
    pub tip_x: f64,
    /// Pole tip height.
    pub tip_y: f64,
    /// Angle ψ of the tip frame x2–y2 (the pole's tangent at the tip) above the horizontal.
    pub tip_angle: f64,
    /// Velocity of the pole tip, horizontal.
    pub tip_vx: f64,
    /// Velocity of the pole tip, vertical.
    pub tip_vy: f64,
    /// Acceleration of the pole tip, horizontal.
    pub tip_ax: f64,
    /// Acceleration of the pole tip, vertical.
    pub tip_ay: f64,
    /// Angular velocity dψ/dt of the tip frame.
    pub tip_omega: f64,
    /// Angular acceleration d²ψ/dt² of the tip frame.
    pub tip_alpha: f64,
    /// φ, Eq. (3).
    pub chord_angle: f64,
    /// Distance from the box end to the tip.
    pub chord_length: f64,
    /// 1 − chord/L.
    pub chord_shortening: f64,
    /// h_m / L, Eq. (3).
    pub h_rel: f64,
    /// Relative position of the mass in the tip frame x2–y2 (enforced while connected, measured after).
    pub x_rel: f64,
    /// See [`x_rel`](Self::x_rel).
    pub y_rel: f64,
    /// Force the connector exerts on the mass (global x).
    pub connector_fx: f64,
    /// Force the connector exerts on the mass (global y).
    pub connector_fy: f64,
    /// Moment of the connector on the pole tip.
    pub connector_moment: f64,
    /// Force of the planting box on the pole (x).
    pub box_fx: f64,
    /// Force of the planting box on the pole (y).
    pub box_fy: f64,
    /// Kinetic energy of the mass.
    pub e_kin_mass: f64,
    /// Kinetic energy of the pole.
    pub e_kin_pole: f64,
    /// Strain energy of the pole.
    pub e_strain: f64,
    /// Potential energy of mass and pole.
    pub e_pot: f64,
    /// Work done on the system by the connector (the vaulter's muscles) since the start.
    pub w_connector: f64,
    /// (E_kin + E_strain + E_pot) − (initial) − W_connector + E_damping + E_friction.
    pub e_residual: f64,
    /// Energy dissipated by the pole's material damping since the start.
    pub e_damping: f64,
    /// Energy dissipated by friction in the box since the start.
    pub e_friction: f64,
    /// Kinetic energy of the mass lost at the plant (taken before the initial energy of the balance).
    pub e_plant_loss: f64,
    /// Time during which the muscle limit (`vaulter.maxForce`, `vaulter.maxPower`) held the prescribed
    /// relative motion back, s.
    pub vaulter_limit_time: f64,
    /// Largest connector force |F| on the mass in a step in which the muscles did positive work (N).
    pub vaulter_max_muscle_force: f64,
    /// Largest power F·v_rel the muscles gave through the connector in a step (W).
    pub vaulter_max_muscle_power: f64,
    /// [`Phase`] as its number.
    pub phase: i32,
    /// Whether the pole was released.
    pub released: bool,
    /// Release time (−1 before the release).
    pub release_time: f64,
    /// Position of the mass at the release (0 before it), x.
    pub release_x: f64,
    /// … y.
    pub release_y: f64,
    /// Velocity of the mass at the release (0 before it), x.
    pub release_vx: f64,
    /// … y.
    pub release_vy: f64,
    /// Running maximum of the mass height since take-off.
    pub h_max: f64,
    /// x-position where [`h_max`](Self::h_max) was reached.
    pub x_at_h_max: f64,
    /// 0 ≤ x_at_h_max ≤ 0.8 m (section 3).
    pub valid: bool,
    /// Largest chord shortening so far.
    pub max_chord_shortening: f64,
    /// Its time.
    pub time_max_chord_shortening: f64,
    /// Largest bending strain |κ| R seen so far (continuum: the largest |axial strain| of the wall, the
    /// fibre stretch λ − 1 of the elements' mean deformation gradient, ends included).
    pub max_bending_strain: f64,
    /// Now: the axial (fibre) strain of largest magnitude in the wall, signed (continuum: logarithmic, at
    /// the element corners, outside 5 R of the tied ends; beam: |κ| R of the most bent element).
    pub max_axial_strain: f64,
    /// Its position along the pole, reference arc length from the base (beam: 0, not located).
    pub max_axial_strain_position: f64,
    /// Now: the axial Cauchy stress of largest magnitude, signed (beam: E · [`max_axial_strain`](Self::max_axial_strain)).
    pub max_axial_stress: f64,
    /// Its position along the pole (beam: 0).
    pub max_axial_stress_position: f64,
    /// Now: the largest von Mises stress in the wall (beam: |E ε|, the uniaxial fibre stress).
    pub max_von_mises: f64,
    /// Its position along the pole (beam: 0).
    pub max_von_mises_position: f64,
    /// Artificial (hourglass) energy, part of [`e_strain`](Self::e_strain) (beam: 0).
    pub e_artificial: f64,
    /// Global x of the shape stations from the box to the tip.
    pub shape_x: [f64; N_SHAPE_STATIONS],
    /// Global y of the shape stations.
    pub shape_y: [f64; N_SHAPE_STATIONS],
}

/// Outcome metrics accumulated during the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Metrics {
    pub(crate) h_max: f64,
    pub(crate) x_at_h_max: f64,
    pub(crate) max_short: f64,
    pub(crate) t_max_short: f64,
    pub(crate) max_strain: f64,
}

impl Metrics {
    /// At take-off, with the mass at (x0, y0).
    pub(crate) fn start(x0: f64, y0: f64) -> Self {
        Self {
            h_max: y0,
            x_at_h_max: x0,
            max_short: 0.0,
            t_max_short: 0.0,
            max_strain: 0.0,
        }
    }
}

/// Whether a maximum height reached at `x` makes a valid trial.
pub(crate) fn valid_trial(x: f64) -> bool {
    (VALID_X.0..=VALID_X.1).contains(&x)
}

/// What the outputs are computed from: the parameters, the engine (model and solver) and the control.
pub(crate) struct OutputSources<'a> {
    pub(crate) params: &'a VaultParams,
    pub(crate) rig: &'a mut Rig,
    pub(crate) dynamics: &'a Dynamics,
    pub(crate) control: &'a Control,
}

/// Updates the running `metrics` and recomputes the outputs `out` from the engine's state.
pub(crate) fn update(src: OutputSources, metrics: &mut Metrics, out: &mut Outputs) {
    {
        let st = src.dynamics.state();
        let l = src.params.pole_length;
        let model = &src.rig.model;
        let (tx, ty) = (
            st.q[model.dof_of(src.rig.tip, Dof::X)],
            st.q[model.dof_of(src.rig.tip, Dof::Y)],
        );
        let [mx, my] = [st.q[src.rig.mass_dofs[0]], st.q[src.rig.mass_dofs[1]]];
        let chord = tx.hypot(ty);
        let (phi, _) = pole_angle(tx, ty, 0.0, 0.0);
        let m = metrics;
        if my > m.h_max {
            m.h_max = my;
            m.x_at_h_max = mx;
        }
        let short = 1.0 - chord / l;
        if short > m.max_short {
            m.max_short = short;
            m.t_max_short = st.t;
        }
        let mut fx = crate::engine::solid::FieldExtremes::default();
        if let Some(c) = &mut src.rig.continuum {
            m.max_strain = m.max_strain.max(c.pole.max_axial_strain(&st.q).0.abs());
            c.pole.gather(&st.q, &mut c.u);
            // An inverted element cannot be in an accepted state (the engine cuts the step); zeros if so.
            fx = c.fields.evaluate(c.pole.solid(), &c.u).unwrap_or_default();
        } else {
            m.max_strain = m.max_strain.max(src.dynamics.bending_strain());
            fx.max_axial_strain = src.dynamics.bending_strain();
            fx.max_axial_stress = src.params.pole_e * src.dynamics.bending_strain();
            fx.max_von_mises = fx.max_axial_stress.abs();
        }
        // Relative position in x2–y2: R(ψ)ᵀ (p_m − p_tip).
        let psi = src.rig.psi0 + st.q[model.dof_of(src.rig.tip, Dof::Theta)];
        let (s, c) = psi.sin_cos();
        let (dx, dy) = (mx - tx, my - ty);
        let lam_c = src
            .dynamics
            .constraint_multipliers(&src.rig.model, src.rig.conn);
        let (lc0, lc1) = (lam_c[0], lam_c[1]);
        let rr = rotated(psi, [c * dx + s * dy, -s * dx + c * dy]);
        let lam_p = [
            src.dynamics
                .constraint_multipliers(&src.rig.model, src.rig.pins[0])[0],
            src.dynamics
                .constraint_multipliers(&src.rig.model, src.rig.pins[1])[0],
        ];
        let e = src.dynamics.energies();
        let ctl: &Control = src.control;
        let o = out;
        o.time = st.t;
        o.mass_x = mx;
        o.mass_y = my;
        o.mass_vx = st.v[src.rig.mass_dofs[0]];
        o.mass_vy = st.v[src.rig.mass_dofs[1]];
        o.mass_ax = st.acc[src.rig.mass_dofs[0]];
        o.mass_ay = st.acc[src.rig.mass_dofs[1]];
        o.tip_x = tx;
        o.tip_y = ty;
        let tip = |d: Dof| model.dof_of(src.rig.tip, d);
        o.tip_angle = psi;
        o.tip_vx = st.v[tip(Dof::X)];
        o.tip_vy = st.v[tip(Dof::Y)];
        o.tip_ax = st.acc[tip(Dof::X)];
        o.tip_ay = st.acc[tip(Dof::Y)];
        o.tip_omega = st.v[tip(Dof::Theta)];
        o.tip_alpha = st.acc[tip(Dof::Theta)];
        o.chord_angle = phi;
        o.chord_length = chord;
        o.chord_shortening = short;
        o.h_rel = my / l;
        o.x_rel = c * dx + s * dy;
        o.y_rel = -s * dx + c * dy;
        // Constraint force on the system is −Gᵀλ: on the mass −λ; on the tip rotation −λ·∂g/∂θ = −λ·(−dR/dψ r).
        o.connector_fx = -lc0;
        o.connector_fy = -lc1;
        o.connector_moment = -(lc0 * rr[1] - lc1 * rr[0]);
        o.box_fx = -lam_p[0];
        o.box_fy = -lam_p[1];
        o.e_kin_mass = e.kinetic_masses;
        o.e_kin_pole = e.kinetic_beams;
        o.e_strain = e.strain;
        o.e_pot = e.potential;
        o.w_connector = e.work_constraints;
        o.e_residual = e.residual();
        o.e_damping = e.work_damping;
        o.e_friction = e.work_friction;
        o.e_plant_loss = src.params.plant_loss_energy();
        o.vaulter_limit_time = ctl.limiter.active_time;
        o.vaulter_max_muscle_force = ctl.limiter.max_force;
        o.vaulter_max_muscle_power = ctl.limiter.max_power;
        o.phase = ctl.phase as i32;
        o.released = ctl.phase == Phase::Flight;
        o.release_time = ctl.release_time;
        [o.release_x, o.release_y, o.release_vx, o.release_vy] = ctl.release_state;
        o.h_max = m.h_max;
        o.x_at_h_max = m.x_at_h_max;
        o.valid = valid_trial(m.x_at_h_max);
        o.max_chord_shortening = m.max_short;
        o.time_max_chord_shortening = m.t_max_short;
        o.max_bending_strain = m.max_strain;
        o.max_axial_strain = fx.max_axial_strain;
        o.max_axial_strain_position = fx.s_axial_strain;
        o.max_axial_stress = fx.max_axial_stress;
        o.max_axial_stress_position = fx.s_axial_stress;
        o.max_von_mises = fx.max_von_mises;
        o.max_von_mises_position = fx.s_von_mises;
        o.e_artificial = src.dynamics.artificial_energy();
        if let Some(c) = &src.rig.continuum {
            let line = c.pole.centreline(&st.q, N_SHAPE_STATIONS);
            for (k, p) in line.iter().enumerate() {
                o.shape_x[k] = p[0];
                o.shape_y[k] = p[1];
            }
            return;
        }
        let n_el = src.rig.model.elements.len();
        for k in 0..N_SHAPE_STATIONS {
            let x = k as f64 / (N_SHAPE_STATIONS - 1) as f64 * n_el as f64;
            let i = (x.floor() as usize).min(n_el - 1);
            let f = x - i as f64;
            let (a, b) = (model.dof_of(i, Dof::X), model.dof_of(i + 1, Dof::X));
            let (ay, by) = (model.dof_of(i, Dof::Y), model.dof_of(i + 1, Dof::Y));
            o.shape_x[k] = (1.0 - f) * st.q[a] + f * st.q[b];
            o.shape_y[k] = (1.0 - f) * st.q[ay] + f * st.q[by];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crossbar_window() {
        assert!(valid_trial(0.0) && valid_trial(0.8) && valid_trial(0.4));
        assert!(!valid_trial(-0.01) && !valid_trial(0.81));
    }
}
