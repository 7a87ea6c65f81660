//! The pre-simulation of section 2.4 (Drücker et al. 2018) and the cubic fit of the initial pole velocity.
//!
//! The pole density is reduced by six orders of magnitude and only the mass gets the take-off velocity; after
//! 0.01 s (the oscillations decay) the nodal speeds are fitted by a cubic along the pole for each velocity
//! component, v(s) = c1 s + c2 s² + c3 s³ (the profile "has velocity components in the horizontal and vertical
//! directions and is not necessarily perpendicular to the pole"), meeting the paper's four conditions on the
//! speed: zero at the base; the pre-simulation's tip velocity; the position s_m and the value of the maximum
//! (the velocity at s_m equals the pre-simulation's and v′(s_m) = 0, so |v| is stationary there).

use super::rig::{settings, Rig};
use super::{VaultError, VaultParams};
use crate::engine::{Dof, Dynamics, GenAlpha, Model};

/// Pole density factor of the pre-simulation.
const PRESIM_DENSITY_FACTOR: f64 = 1e-6;
/// Its duration (s).
const PRESIM_DURATION: f64 = 0.01;
/// Its step (s).
const PRESIM_STEP: f64 = 1e-4;

/// The pre-simulated initial pole velocity (see the module header).
#[derive(Clone, Debug, PartialEq)]
pub struct PoleProfile {
    /// Nodal speeds of the pre-simulation at its end, from base to tip.
    pub presim_speed: Vec<f64>,
    /// Arc length of the speed maximum.
    pub s_max: f64,
    /// The maximum speed.
    pub v_max: f64,
    /// The tip speed of the pre-simulation.
    pub v_tip: f64,
    /// Cubic coefficients of v_x(s) and v_y(s).
    pub coef: [[f64; 3]; 2],
}

impl PoleProfile {
    /// The fitted velocity at arc length s.
    pub fn velocity(&self, s: f64) -> [f64; 2] {
        self.coef.map(|[a, b, c]| s * (a + s * (b + s * c)))
    }

    /// The fitted speed at arc length s.
    pub fn speed(&self, s: f64) -> f64 {
        let [vx, vy] = self.velocity(s);
        vx.hypot(vy)
    }
}

/// Runs the pre-simulation with the mass at `rel0` in x2–y2 moving at `v0`, and fits the profile.
pub(crate) fn presimulate(
    p: &VaultParams,
    e: f64,
    rel0: [f64; 2],
    v0: [f64; 2],
) -> Result<PoleProfile, VaultError> {
    let Rig {
        mut model,
        mass_dofs,
        ..
    } = Rig::beam(p, e, PRESIM_DENSITY_FACTOR, rel0);
    let err = |time: f64| {
        move |source| VaultError::Solver {
            time,
            context: "pre-simulation",
            source,
        }
    };
    let mut vel = vec![0.0; model.n_dof()];
    vel[mass_dofs[0]] = v0[0];
    vel[mass_dofs[1]] = v0[1];
    let ga = GenAlpha::new(p.solver_rho_inf);
    let mut d = Dynamics::config(ga, settings(p))
        .start(&model, 0.0, model.reference_q(), vel)
        .map_err(err(0.0))?;
    // Every correction with its own matrix, as before modified Newton: the fit below picks the nodal speed
    // maximum, a discrete choice, and the pre-simulation's iterates end near the tolerance (its round-off
    // floor is high: a near-massless pole), so iterates that differ within the tolerance would move the
    // reference vault's take-off velocities by more than the solver's error elsewhere.
    d.set_factorization_reuse(false);
    d.project_velocities(&model, &vec![0.0; model.n_lagrange()])
        .map_err(err(0.0))?;
    let steps = (PRESIM_DURATION / PRESIM_STEP).round() as usize;
    for _ in 0..steps {
        let t = d.state.t;
        d.advance(&mut model, PRESIM_STEP, &mut |_, _, _| {})
            .map_err(err(t))?;
    }
    let n = model.nodes.len();
    let v = &d.state().v;
    let vel_of = |i: usize| [v[model.dof_of(i, Dof::X)], v[model.dof_of(i, Dof::Y)]];
    Ok(fit(p.pole_length, &(0..n).map(vel_of).collect::<Vec<_>>()))
}

/// The cubic fit to nodal velocities `vel` (base to tip, equally spaced along a pole of length `l`).
pub(crate) fn fit(l: f64, vel: &[[f64; 2]]) -> PoleProfile {
    let n = vel.len();
    let ds = l / (n - 1) as f64;
    let speed: Vec<f64> = vel.iter().map(|v| v[0].hypot(v[1])).collect();
    // The maximum of the profile (Fig. 6): the largest interior local maximum of the nodal speeds (the tip,
    // carried by the mass, can be faster still; that is condition 2, not 3–4). None: the end nodes.
    let (i_max, v_max) = (1..n - 1)
        .filter(|&i| speed[i] >= speed[i - 1] && speed[i] >= speed[i + 1])
        .map(|i| (i, speed[i]))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((n - 1, speed[n - 1]));
    let v_tip = speed[n - 1];
    let s_max = i_max as f64 * ds;
    let coef = [0, 1].map(|c| {
        let (vm, vt) = (vel[i_max][c], vel[n - 1][c]);
        if i_max < n - 1 {
            // [s_m, s_m², s_m³; 1, 2 s_m, 3 s_m²; L, L², L³] c = [v_m, 0, v_tip].
            solve3(
                [
                    [s_max, s_max * s_max, s_max.powi(3)],
                    [1.0, 2.0 * s_max, 3.0 * s_max * s_max],
                    [l, l * l, l.powi(3)],
                ],
                [vm, 0.0, vt],
            )
        } else {
            // No interior maximum: the tip velocity with zero slope there.
            solve3(
                [
                    [l, l * l, l.powi(3)],
                    [1.0, 2.0 * l, 3.0 * l * l],
                    [0.5 * l, 0.25 * l * l, 0.125 * l.powi(3)],
                ],
                [vt, 0.0, vel[(n - 1) / 2][c]],
            )
        }
    });
    PoleProfile {
        presim_speed: speed,
        s_max,
        v_max,
        v_tip,
        coef,
    }
}

/// Initial pole velocities from the profile at the nodes; nodal rotation rates from the tangent's rate
/// (central differences of the velocity along the pole).
pub(crate) fn apply_profile(model: &Model, p: &VaultParams, pr: &PoleProfile, vel: &mut [f64]) {
    if let Some(pole) = model.continuum_poles().first() {
        // The continuum pole: the same centreline field, each section rotating at θ̇ = t × dv/ds (the
        // cubic's derivative by a central difference).
        let (c, s) = (p.pole_initial_angle.cos(), p.pole_initial_angle.sin());
        let ds = 1e-4 * p.pole_length;
        let mesh = &pole.solid().mesh;
        pole.set_velocity(vel, |x| {
            let (a, b) = (pr.velocity(x - ds), pr.velocity(x + ds));
            let dv = [(b[0] - a[0]) / (2.0 * ds), (b[1] - a[1]) / (2.0 * ds)];
            if p.pole_pre_bend == 0.0 {
                (pr.velocity(x), -c * dv[1] - s * dv[0])
            } else {
                // The pre-bent tube's own tangent, the local (t_x, t_y) turned by the axis angle π − φ0.
                let t = mesh.axis_at(x / p.pole_length).1;
                let tg = [-c * t[0] - s * t[1], s * t[0] - c * t[1]];
                (pr.velocity(x), tg[0] * dv[1] - tg[1] * dv[0])
            }
        });
        return;
    }
    let n = model.nodes.len();
    let ds = p.pole_length / (n - 1) as f64;
    let dof = |i: usize, k: usize| model.dof_of(i, [Dof::X, Dof::Y, Dof::Theta][k]);
    for i in 0..n {
        let [vx, vy] = pr.velocity(i as f64 * ds);
        vel[dof(i, 0)] = vx;
        vel[dof(i, 1)] = vy;
    }
    let (c, s) = (p.pole_initial_angle.cos(), p.pole_initial_angle.sin());
    for i in 0..n {
        let (a, b) = if i == 0 {
            (0, 1)
        } else if i == n - 1 {
            (n - 2, n - 1)
        } else {
            (i - 1, i + 1)
        };
        let h = (b - a) as f64 * ds;
        let dv = [
            (vel[dof(b, 0)] - vel[dof(a, 0)]) / h,
            (vel[dof(b, 1)] - vel[dof(a, 1)]) / h,
        ];
        if p.pole_pre_bend == 0.0 {
            // θ̇ = t × dv/ds with t = (−c, s).
            vel[dof(i, 2)] = -c * dv[1] - s * dv[0];
        } else {
            // The pre-bent pole's own tangent.
            let (xa, xb) = (model.nodes[a], model.nodes[b]);
            let (tx, ty) = (xb[0] - xa[0], xb[1] - xa[1]);
            let tl = tx.hypot(ty);
            vel[dof(i, 2)] = (tx * dv[1] - ty * dv[0]) / tl;
        }
    }
}

/// Solves a 3×3 system by Cramer's rule.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for i in 0..3 {
            m[i][k] = b[i];
        }
        *xk = det(m) / d;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cramer() {
        let a = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let x = [1.0, -2.0, 0.5];
        let b = [0, 1, 2].map(|i| (0..3).map(|j| a[i][j] * x[j]).sum::<f64>());
        let y = solve3(a, b);
        for k in 0..3 {
            assert!((y[k] - x[k]).abs() < 1e-14);
        }
    }

    #[test]
    fn the_fit_meets_the_four_conditions() {
        // A speed hump at s = 1 (node 2 of 5 on a 2 m pole), the tip moving faster still.
        let l = 2.0;
        let vel = [[0.0, 0.0], [0.5, 0.4], [1.0, 0.8], [0.6, 0.6], [2.0, 1.0]];
        let pr = fit(l, &vel);
        assert_eq!((pr.s_max, pr.v_max), (1.0, 1.0f64.hypot(0.8)));
        assert_eq!(pr.velocity(0.0), [0.0, 0.0]);
        let close =
            |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
        assert!(close(pr.velocity(l), vel[4]));
        assert!(close(pr.velocity(1.0), vel[2]));
        let h = 1e-6;
        let slope = (pr.speed(1.0 + h) - pr.speed(1.0 - h)) / (2.0 * h);
        assert!(slope.abs() < 1e-6, "{slope}");
        assert_eq!(pr.v_tip, 2.0f64.hypot(1.0));
    }

    #[test]
    fn the_paper_s_pre_simulation_gives_a_forward_profile() {
        let p = VaultParams::default();
        let rel0 = crate::vault::ReferenceVault::builtin().takeoff_com();
        let v0 = [
            8.0 * 18f64.to_radians().cos(),
            8.0 * 18f64.to_radians().sin(),
        ];
        let pr = presimulate(&p, p.pole_e, rel0, v0).unwrap();
        assert_eq!(pr.presim_speed.len(), p.pole_n_elements + 1);
        assert!(pr.presim_speed[0].abs() < 1e-9, "the base is pinned");
        assert!(
            pr.v_tip > 1.0 && pr.v_max > 0.0 && pr.v_tip.is_finite(),
            "{}",
            pr.v_tip
        );
    }
}
