//! Dissipation in the dynamics: stiffness-proportional (Rayleigh β) material damping of
//! the corotational beams, and a Coulomb friction moment against the rotation of one element's chord (the
//! pole's end turning in the box).
//!
//! Material damping acts on the local bending rates of each beam, ḋ_l = B(q) v_e with B the corotational
//! map of `beam.rs` (δu, δθ1l, δθ2l), so that rigid-body motion is never damped: f_e = Bᵀ β k_b ḋ_l with
//! k_b the bending block of the local stiffness. The axial rate is left undamped: the tube's axial modes lie
//! at kHz, where a stiffness-proportional law would overdamp them by orders of magnitude (β ω ≫ 1) and turn
//! every axial velocity of the take-off into a stiff jolt; the vault's elastic energy is bending energy. For a mode of frequency ω this gives the damping ratio ζ = β ω / 2, the loss factor
//! η = 2ζ = β ω (Clough & Penzien, Dynamics of Structures, 1993, §12-5). The friction moment against the
//! chord rotation rate β̇_c of an element is −M_f tanh(β̇_c / ω_0) (Coulomb, regularised so that Newton sees
//! a smooth law). It acts on the chord, not on the end node's rotation: that dof carries almost no inertia,
//! and Newton on a saturating law of a stiffness-dominated dof cycles; the chord turns with the whole pole.
//!
//! The generalized-α step evaluates the damping at (q_{n+1}, v_{n+1}) with v_{n+1} = v_n + h(1 − γ) a_n +
//! hγ a_{n+1}: its tangent in q_{n+1} is ∂f/∂v · γ/(βh) (the change of B with q is left out of the
//! tangent: it only slows Newton a little). The friction is taken at the start of the step (explicit): the
//! vault's pole turns one way through the whole vault at 1–3 rad/s, far in the saturated branch. The work each does is booked (the force the step applied,
//! along Δq) into [`Energies`](super::Energies) `work_damping` and `work_friction`.

use super::model::Model;

/// A receiver of element blocks: (element index, row-major 6 × 6 block).
pub type ElementBlock<'a> = dyn FnMut(usize, &[f64; 36]) + 'a;

/// A Coulomb friction moment against the chord rotation of one beam element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeFriction {
    /// The beam element (index in `Model::elements`) whose chord rotation is resisted.
    pub element: usize,
    /// Moment magnitude M_f (N·m).
    pub moment: f64,
    /// Regularisation rate ω_0 (rad/s): the moment is M_f tanh(θ̇/ω_0).
    pub rate: f64,
}

/// The dissipative forces of a model (see the module header).
#[derive(Clone, Debug, PartialEq)]
pub struct Dissipation {
    /// Stiffness-proportional damping coefficient β (s) of every beam element (0: none).
    pub beta: f64,
    /// Friction against an element's chord rotation, if any.
    pub friction: Option<NodeFriction>,
}

impl Dissipation {
    /// Damping β on every beam of `model` and optional friction.
    pub fn new(model: &Model, beta: f64, friction: Option<NodeFriction>) -> Self {
        Self {
            beta,
            friction: friction.filter(|f| f.element < model.elements.len() && f.moment > 0.0),
        }
    }

    /// Whether there is anything to dissipate.
    pub fn is_active(&self) -> bool {
        self.beta > 0.0 || self.friction.is_some()
    }

    /// Adds the damping forces at (q, v) to `f` (n_dof, internal-force sign: they enter the residual as f_int
    /// does) and, with `block`, calls it with each element's 6 × 6 ∂f/∂v (row-major, element dofs).
    pub fn damping(
        &self,
        model: &Model,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
        mut block: Option<&mut ElementBlock>,
    ) {
        if self.beta <= 0.0 {
            return;
        }
        for (e, el) in model.elements.iter().enumerate() {
            let dofs = el_dofs(model, el.nodes);
            let qe = dofs.map(|i| q[i]);
            let ve = dofs.map(|i| v[i]);
            let b = b_matrix(&qe);
            let [_, k11, k12] = el.local_stiffness();
            let dd: [f64; 3] =
                std::array::from_fn(|r| (0..6).map(|c| b[r][c] * ve[c]).sum::<f64>());
            let fl = [
                0.0,
                self.beta * (k11 * dd[1] + k12 * dd[2]),
                self.beta * (k12 * dd[1] + k11 * dd[2]),
            ];
            for c in 0..6 {
                f[dofs[c]] += b[0][c] * fl[0] + b[1][c] * fl[1] + b[2][c] * fl[2];
            }
            if let Some(add) = block.as_mut() {
                let kl = [[0.0, 0.0, 0.0], [0.0, k11, k12], [0.0, k12, k11]];
                let mut kk = [0.0; 36];
                for r in 0..6 {
                    for c in 0..6 {
                        let mut s = 0.0;
                        for i in 0..3 {
                            for j in 0..3 {
                                s += b[i][r] * kl[i][j] * b[j][c];
                            }
                        }
                        kk[6 * r + c] = self.beta * s;
                    }
                }
                add(e, &kk);
            }
        }
    }

    /// Adds the friction force at (q, v) to `f` (n_dof, internal-force sign). The steps take it at the
    /// start of the step (explicitly, see [`Dynamics`](super::Dynamics)): a saturating law on the end
    /// element, whose transverse motion is stiffness-dominated, makes Newton cycle when it is implicit.
    pub fn friction_force(&self, model: &Model, q: &[f64], v: &[f64], f: &mut [f64]) {
        let Some(fr) = self.friction else {
            return;
        };
        let dofs = el_dofs(model, model.elements[fr.element].nodes);
        // β̇_c = g · v_e, g = ∂β_c/∂q_e (the chord angle's gradient).
        let qe = dofs.map(|i| q[i]);
        let (dx, dy) = (qe[3] - qe[0], qe[4] - qe[1]);
        let l2 = dx * dx + dy * dy;
        let g = [dy / l2, -dx / l2, 0.0, -dy / l2, dx / l2, 0.0];
        let rate: f64 = (0..6).map(|c| g[c] * v[dofs[c]]).sum();
        let m = fr.moment * (rate / fr.rate).tanh();
        for r in 0..6 {
            f[dofs[r]] += m * g[r];
        }
    }
}

/// Global dofs (x1, y1, θ1, x2, y2, θ2) of a beam between `nodes`.
fn el_dofs(model: &Model, nodes: [usize; 2]) -> [usize; 6] {
    let (a, b) = (
        model.node_dofs(nodes[0]).start,
        model.node_dofs(nodes[1]).start,
    );
    [a, a + 1, a + 2, b, b + 1, b + 2]
}

/// The corotational map B: δ[u, θ1l, θ2l] = B δ[x1, y1, θ1, x2, y2, θ2] at the element's configuration.
fn b_matrix(qe: &[f64; 6]) -> [[f64; 6]; 3] {
    let (dx, dy) = (qe[3] - qe[0], qe[4] - qe[1]);
    let l = dx.hypot(dy);
    let (c, s) = (dx / l, dy / l);
    let (sl, cl) = (s / l, c / l);
    [
        [-c, -s, 0.0, c, s, 0.0],
        [-sl, cl, 1.0, sl, -cl, 0.0],
        [-sl, cl, 0.0, sl, -cl, 1.0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::TubeSection;

    fn beam() -> Model {
        let sec = TubeSection {
            r_out: 0.021,
            wall: 0.0025,
            e: 37.5e9,
            nu: 0.285,
            rho: 1887.5,
        };
        let mut m = Model::new(0.0);
        m.add_beam([0.0, 0.0], [1.0, 0.5], 3, &sec);
        m
    }

    #[test]
    fn rigid_motion_is_not_damped_and_the_tangent_is_the_derivative() {
        let m = beam();
        let d = Dissipation::new(&m, 0.01, None);
        let q = m.reference_q();
        let n = q.len();
        // A rigid rotation about the origin with rate 2 rad/s: v = ω × x, θ̇ = ω.
        let mut v = vec![0.0; n];
        for (i, x) in m.nodes.iter().enumerate() {
            v[3 * i] = -2.0 * x[1];
            v[3 * i + 1] = 2.0 * x[0];
            v[3 * i + 2] = 2.0;
        }
        let mut f = vec![0.0; n];
        d.damping(&m, &q, &v, &mut f, None);
        assert!(f.iter().all(|x| x.abs() < 1e-6), "{f:?}");
        // Linear in v: f(v) = (∂f/∂v) v, element by element.
        let v: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut f = vec![0.0; n];
        let mut fk = vec![0.0; n];
        let mut add = |e: usize, kk: &[f64; 36]| {
            let dofs = el_dofs(&m, m.elements[e].nodes);
            for r in 0..6 {
                for c in 0..6 {
                    fk[dofs[r]] += kk[6 * r + c] * v[dofs[c]];
                }
            }
        };
        d.damping(&m, &q, &v, &mut f, Some(&mut add));
        for i in 0..n {
            assert!((f[i] - fk[i]).abs() < 1e-9 * f[i].abs().max(1.0), "{i}");
        }
    }

    #[test]
    fn friction_resists_the_chord_rotation() {
        let m = beam();
        let fr = NodeFriction {
            element: 0,
            moment: 50.0,
            rate: 0.05,
        };
        let d = Dissipation::new(&m, 0.0, Some(fr));
        let q = m.reference_q();
        // Node 1 moves normal to the first chord at 1 m/s: the chord turns at 1/l rad/s.
        let (x1, l) = (m.nodes[1], m.elements[0].l0);
        let mut v = vec![0.0; q.len()];
        v[3] = -x1[1] / l;
        v[4] = x1[0] / l;
        let (mut f, mut g) = (vec![0.0; q.len()], vec![0.0; q.len()]);
        d.damping(&m, &q, &v, &mut f, None);
        d.friction_force(&m, &q, &v, &mut g);
        let moment = 50.0 * (1.0 / l / 0.05).tanh();
        let power: f64 = g.iter().zip(&v).map(|(a, b)| a * b).sum();
        assert!((power - moment / l).abs() < 1e-9, "{power}");
        assert!(f.iter().all(|x| *x == 0.0));
    }
}
