//! PoleVault: a finite-element simulation of pole vaulting after Drücker, Schneider, Ghothra and Bargmann,
//! "Finite element simulation of pole vaulting", Sports Engineering 21:85–93 (2018).
//!
//! The crate has two layers; the lower knows nothing of the upper:
//! - [`engine`]: the pole — corotational beam elements, 3D Neo-Hookean solid elements, point masses,
//!   Lagrange-multiplier constraints, implicit (generalized-α) dynamics and static continuation, energy
//!   bookkeeping.
//! - [`vault`]: the vault of the paper on top of the engine — the 6-segment vaulter body model, the reference
//!   vault, the φ / h_m,rel motion control, release and flight, initial conditions, outcome metrics.
//!
//! The FMUs are other crates of the workspace: `polevault-fmu` (PoleVault.fmu) and `vaulter-fmu`
//! (Vaulter.fmu), both models on the generic FMI 2.0 layer `fmi2`. No `unsafe` but one block of the engine's
//! sparse solver: `vault` forbids it.

pub mod engine;
#[forbid(unsafe_code)]
#[warn(missing_docs)]
pub mod vault;
