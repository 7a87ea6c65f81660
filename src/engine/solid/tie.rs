//! Rigid end ties (kinematic coupling) by **master–slave elimination**: every node of an end face follows the
//! planar rigid motion of a reference node on the axis,
//!
//! ```text
//!     x_a = x_r + R(θ) (X_a − X_r)  (x–y components),     z_a = Z_a,
//! ```
//!
//! with the reference node's unknowns (u_x, u_y, θ) — the same three as a beam node, so the vaulter's
//! connector, the pin of the planting box and every tip output attach to it unchanged. The face nodes own no
//! unknowns. Why elimination and not Lagrange multipliers: the tangent stays symmetric positive definite
//! (dynamics) so a supernodal LLᵀ with an AMD ordering applies without pivoting worries (a multiplier pivot
//! ordered before its dofs is a structural zero, see `linsolve.rs`); there are fewer unknowns; and the ties
//! hold exactly at every iterate. The cost is the nonlinear map: with `d = x_a − x_r` (current, in-plane)
//!
//! ```text
//!     T_a = ∂x_a/∂(u_x, u_y, θ) = [[1, 0, −d_y], [0, 1, d_x], [0, 0, 0]],    ∂²x_a/∂θ² = (−d_x, −d_y, 0)
//! ```
//!
//! so `f_r = Σ_a T_aᵀ f_a`, `K_r = Σ T_aᵀ K_ab T_b + Σ_a (f_a · ∂²x_a/∂θ²) e_θ e_θᵀ` (consistent).
//! Out of the plane: the face nodes keep z = Z (no rotation about x or y, no z translation), which with the
//! symmetric half model (u_z = 0 on z = 0) removes every out-of-plane rigid mode.

/// A face node tied to reference node `r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tie {
    /// Reference node index.
    pub r: usize,
    /// In-plane offset X_a − X_r in the reference configuration.
    pub d0: [f64; 2],
    /// Out-of-plane coordinate Z_a (kept).
    pub z: f64,
}

impl Tie {
    /// Current position from the reference node's current position `xr` and rotation `th`.
    #[inline]
    pub fn position(&self, xr: [f64; 2], th: f64) -> [f64; 3] {
        let (s, c) = th.sin_cos();
        [
            xr[0] + c * self.d0[0] - s * self.d0[1],
            xr[1] + s * self.d0[0] + c * self.d0[1],
            self.z,
        ]
    }

    /// `T` (3×3, row = x-component, column = reference unknown) and ∂²x/∂θ² at rotation `th`.
    #[inline]
    pub fn jacobian(&self, th: f64) -> ([[f64; 3]; 3], [f64; 3]) {
        let (s, c) = th.sin_cos();
        let d = [
            c * self.d0[0] - s * self.d0[1],
            s * self.d0[0] + c * self.d0[1],
        ];
        (
            [[1.0, 0.0, -d[1]], [0.0, 1.0, d[0]], [0.0, 0.0, 0.0]],
            [-d[0], -d[1], 0.0],
        )
    }
}
