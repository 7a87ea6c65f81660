//! The continuum pole (issue 12): a 3D hexahedral Neo-Hookean tube (Eq. 2 of Drücker et al. 2018) with rigid
//! end ties to two reference nodes that carry the same unknowns as a beam node (x, y, θ), so the rest of
//! the engine can treat it as one more element group. Self-contained: its own dof layout, sparsity pattern,
//! (optionally two-threaded) assembly, supernodal LLᵀ with AMD ordering and a static Newton solver.
//!
//! * [`material`] — Neo-Hookean S and ℂ.
//! * [`hex8`] — one-point hexahedron with physical, objective hourglass stiffness (formulation and its
//!   justification in that module's header).
//! * [`mesh`] — structured tube mesh (half model about the vault plane, exact-section polygon radii).
//! * [`tie`] — master–slave rigid end ties.
//! * [`model`] — unknowns, pattern, assembly, energies.
//! * [`sparse`] — faer supernodal LLᵀ, symbolic once.
//! * [`statics`] — Newton on the solid alone.

pub mod hex8;
pub mod material;
pub mod mesh;
pub mod model;
pub mod sparse;
pub mod statics;
pub mod tie;

pub use hex8::{Hex8, Hex8Error, Hex8Eval};
pub use material::NeoHooke;
pub use mesh::{TubeMesh, TubeMeshParams};
pub use model::{AssemblyBuffers, NodeKind, RefFix, SolidEnergies, SolidModel};
pub use sparse::{SolidLlt, SparseError};
pub use statics::{SolidSolveError, SolidStaticStats, SolidStatics};
