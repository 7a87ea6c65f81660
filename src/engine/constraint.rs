//! Kinematic constraints enforced by Lagrange multipliers (the paper's connector elements, section 2.3).
//!
//! - [`Constraint::Fix`]: one dof held at a value (pins and clamps are two or three of them; a moving support
//!   gives displacement control in statics).
//! - [`Constraint::Connector`]: a point mass held at a relative position `(x_rel, y_rel)` in the frame x2–y2 that
//!   rotates with a beam node: `g = p_m − p_n − R(ψ0 + θ_n) r = 0`, with ψ0 the frame's reference angle. Two
//!   equations. The relative position is set by the caller before each step (motion control), and the connector
//!   can be deactivated (release); an inactive constraint keeps its multiplier rows as `λ = 0` so the matrix
//!   pattern never changes.

/// A constraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Constraint {
    /// `q[dof] − value = 0`.
    Fix {
        /// The fixed dof.
        dof: usize,
        /// Its prescribed value.
        value: f64,
        /// Whether the constraint is enforced (else its multiplier is held at 0).
        active: bool,
    },
    /// Point mass `mass_dofs` at `rel` in the frame of node `node_dofs = [x, y, θ]` rotated by `psi0 + θ`.
    Connector {
        /// Dofs (x, y, θ) of the beam node that carries the frame.
        node_dofs: [usize; 3],
        /// Dofs (x, y) of the point mass.
        mass_dofs: [usize; 2],
        /// Reference angle of the frame (rad).
        psi0: f64,
        /// Prescribed relative position of the mass in the frame (m).
        rel: [f64; 2],
        /// Whether the constraint is enforced (else its multipliers are held at 0).
        active: bool,
    },
}

impl Constraint {
    /// An active fixed dof.
    pub fn fix(dof: usize, value: f64) -> Self {
        Constraint::Fix {
            dof,
            value,
            active: true,
        }
    }

    /// An active connector between a beam node and a point mass.
    pub fn connector(
        node_dofs: [usize; 3],
        mass_dofs: [usize; 2],
        psi0: f64,
        rel: [f64; 2],
    ) -> Self {
        Constraint::Connector {
            node_dofs,
            mass_dofs,
            psi0,
            rel,
            active: true,
        }
    }

    /// Number of equations.
    pub fn n_eq(&self) -> usize {
        match self {
            Constraint::Fix { .. } => 1,
            Constraint::Connector { .. } => 2,
        }
    }

    /// Whether the constraint is enforced.
    pub fn is_active(&self) -> bool {
        match *self {
            Constraint::Fix { active, .. } | Constraint::Connector { active, .. } => active,
        }
    }

    /// Switches the constraint on or off (its multiplier rows stay in the system either way).
    pub fn set_active(&mut self, on: bool) {
        match self {
            Constraint::Fix { active, .. } | Constraint::Connector { active, .. } => *active = on,
        }
    }

    /// The relative position a connector prescribes (None for other constraints).
    pub fn connector_target(&self) -> Option<[f64; 2]> {
        match *self {
            Constraint::Connector { rel, .. } => Some(rel),
            Constraint::Fix { .. } => None,
        }
    }

    /// Sets the relative position a connector prescribes. Panics on another kind of constraint.
    pub fn set_connector_target(&mut self, target: [f64; 2]) {
        match self {
            Constraint::Connector { rel, .. } => *rel = target,
            c => panic!("not a connector: {c:?}"),
        }
    }

    /// Sets the value a fixed dof prescribes. Panics on another kind of constraint.
    pub fn set_fix_value(&mut self, v: f64) {
        match self {
            Constraint::Fix { value, .. } => *value = v,
            c => panic!("not a fixed dof: {c:?}"),
        }
    }

    /// Every (equation, dof) pair the Jacobian can touch (for the sparsity pattern).
    pub(crate) fn pattern(&self) -> Vec<(usize, usize)> {
        match *self {
            Constraint::Fix { dof, .. } => vec![(0, dof)],
            Constraint::Connector {
                node_dofs,
                mass_dofs,
                ..
            } => {
                let mut v = Vec::new();
                for eq in 0..2 {
                    v.push((eq, mass_dofs[0]));
                    v.push((eq, mass_dofs[1]));
                    for &d in &node_dofs {
                        v.push((eq, d));
                    }
                }
                v
            }
        }
    }

    /// Number of Jacobian entries (length of [`pattern`](Self::pattern)).
    pub(crate) fn n_jac(&self) -> usize {
        match self {
            Constraint::Fix { .. } => 1,
            Constraint::Connector { .. } => 10,
        }
    }

    /// Residual g(q) into `g[..n_eq]` and the Jacobian values into `jac[..n_jac]`, in the order of
    /// [`pattern`](Self::pattern).
    pub(crate) fn eval(&self, q: &[f64], g: &mut [f64], jac: &mut [f64]) {
        match *self {
            Constraint::Fix { dof, value, .. } => {
                g[0] = q[dof] - value;
                jac[0] = 1.0;
            }
            Constraint::Connector {
                node_dofs,
                mass_dofs,
                psi0,
                rel,
                ..
            } => {
                let rr = rotated(psi0 + q[node_dofs[2]], rel);
                // d(R r)/dψ = (−(R r)_y, (R r)_x).
                let drr = [-rr[1], rr[0]];
                for eq in 0..2 {
                    g[eq] = q[mass_dofs[eq]] - q[node_dofs[eq]] - rr[eq];
                    let j = &mut jac[5 * eq..5 * eq + 5];
                    j[0] = if eq == 0 { 1.0 } else { 0.0 };
                    j[1] = if eq == 1 { 1.0 } else { 0.0 };
                    j[2] = if eq == 0 { -1.0 } else { 0.0 };
                    j[3] = if eq == 1 { -1.0 } else { 0.0 };
                    j[4] = -drr[eq];
                }
            }
        }
    }

    /// Velocity terms κ of the acceleration-level constraint `G q̈ + κ = 0` (written to `kappa[..n_eq]`); the
    /// rate of the prescribed relative position is neglected.
    pub(crate) fn velocity_terms(&self, q: &[f64], v: &[f64], kappa: &mut [f64]) {
        match *self {
            Constraint::Fix { .. } => kappa[0] = 0.0,
            Constraint::Connector {
                node_dofs,
                psi0,
                rel,
                ..
            } => {
                // g̈ = a_m − a_n − R′ r ψ̈ + R r ψ̇².
                let rr = rotated(psi0 + q[node_dofs[2]], rel);
                let w2 = v[node_dofs[2]] * v[node_dofs[2]];
                kappa[0] = rr[0] * w2;
                kappa[1] = rr[1] * w2;
            }
        }
    }

    /// Curvature term Σ λ_k ∂²g_k/∂q² of the tangent: calls `add(dof_i, dof_j, value)`.
    pub(crate) fn hessian(&self, q: &[f64], lam: &[f64], mut add: impl FnMut(usize, usize, f64)) {
        if let Constraint::Connector {
            node_dofs,
            psi0,
            rel,
            ..
        } = *self
        {
            // ∂²(−R r)/∂ψ² = +R r.
            let rr = rotated(psi0 + q[node_dofs[2]], rel);
            add(node_dofs[2], node_dofs[2], lam[0] * rr[0] + lam[1] * rr[1]);
        }
    }
}

/// R(ψ) r.
#[inline]
pub fn rotated(psi: f64, r: [f64; 2]) -> [f64; 2] {
    let (s, c) = psi.sin_cos();
    [c * r[0] - s * r[1], s * r[0] + c * r[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn connector_jacobian_and_hessian_match_finite_differences() {
        let c = Constraint::connector([0, 1, 2], [3, 4], 0.4, [-0.9, 0.3]);
        let q = [0.1, 0.2, 0.7, -0.5, 0.9];
        let (mut g, mut jac) = ([0.0; 2], [0.0; 10]);
        c.eval(&q, &mut g, &mut jac);
        let pat = c.pattern();
        for (k, &(eq, dof)) in pat.iter().enumerate() {
            let h = 1e-7;
            let (mut qp, mut qm) = (q, q);
            qp[dof] += h;
            qm[dof] -= h;
            let (mut gp, mut gm, mut jj) = ([0.0; 2], [0.0; 2], [0.0; 10]);
            c.eval(&qp, &mut gp, &mut jj);
            c.eval(&qm, &mut gm, &mut jj);
            assert!(((gp[eq] - gm[eq]) / (2.0 * h) - jac[k]).abs() < 1e-8);
        }
        let lam = [2.0, -3.0];
        let mut hth = 0.0;
        c.hessian(&q, &lam, |i, j, v| {
            assert_eq!((i, j), (2, 2));
            hth = v;
        });
        let h = 1e-5;
        let jt = |th: f64| {
            let mut qq = q;
            qq[2] = th;
            let (mut g, mut j) = ([0.0; 2], [0.0; 10]);
            c.eval(&qq, &mut g, &mut j);
            lam[0] * j[4] + lam[1] * j[9]
        };
        assert!(((jt(q[2] + h) - jt(q[2] - h)) / (2.0 * h) - hth).abs() < 1e-6);
    }
}
