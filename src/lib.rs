//! PoleVault: a finite-element simulation of pole vaulting after Drücker, Schneider, Ghothra and Bargmann,
//! "Finite element simulation of pole vaulting", Sports Engineering 21:85–93 (2018), shipped as an FMI 2.0
//! Co-Simulation unit.
//!
//! The crate has three layers that know nothing of the layer above them:
//! - [`engine`]: the pole — corotational beam elements, point masses, Lagrange-multiplier constraints,
//!   implicit (generalized-α) dynamics and static continuation, energy bookkeeping.
//! - [`vault`]: the vault of the paper on top of the engine — the 6-segment vaulter body model, the reference
//!   vault, the φ / h_m,rel motion control, release and flight, initial conditions, outcome metrics.
//! - [`fmi`]: the FMI 2.0 Co-Simulation C ABI around a [`vault::Vault`].
//!
//! No `unsafe` outside `fmi::ffi` (the C boundary) and one block of the engine's sparse solver: `vault` and
//! every module of `fmi` but `ffi` forbid it.

pub mod engine;
pub mod fmi;
#[forbid(unsafe_code)]
#[warn(missing_docs)]
pub mod vault;
