//! The continuum pole: a 3D hexahedral Neo-Hookean tube (Eq. 2 of Drücker et al. 2018) with rigid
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
//! * [`fields`] — F, E, σ, von Mises, axial (fibre) strain and stress per element and at the wall, extremes.
//! * [`vtk`] — `.vtu` / `.pvd` export for ParaView (half model mirrored into the full tube).

//! # Plugging into `System` (what the element abstraction must offer)
//! * **Unknowns**: the group owns `n_dof` unknowns with its own numbering; mesh nodes have 3 (u_x, u_y, u_z)
//!   or 2 (on the symmetry plane) *displacement* components, the two reference nodes 3 each (u_x, u_y, θ;
//!   displacements from (0, 0) and (L, 0), θ from the reference) — a beam node's unknowns, so the planting
//!   box pin and the vaulter's connector constrain them exactly as the beam's end nodes
//!   ([`SolidModel::ref_dof`], [`SolidModel::ref_state`]). `System` needs variable dof counts per node and a
//!   map from this local numbering into its global vector (positions = reference + displacement).
//! * **Element-group trait**: `assemble(u, ff_int, Some(values), bufs) -> energies` (internal force,
//!   tangent values in this group's upper-triangle CSC pattern `col_ptr`/`row_idx`, strain and hourglass
//!   energy), `lumped_mass()` (constant and diagonal in these unknowns, exact kinetic energy of the rigid
//!   faces because each reference node sits at its face's centroid, so no convective terms), and
//!   `gravity_force(g)`. Dynamics: K_eff = K + M/(βh²) on the diagonal slots ([`SolidModel::diag_slot`]).
//! * **Constraints**: the end ties are eliminated inside the group (no multipliers); the vault's own
//!   constraints act on the reference nodes' unknowns only. Keep multipliers of other constraints *after*
//!   the solid's unknowns or factorise the solid block with [`SolidLlt`] and condense it onto the reference
//!   unknowns (6 of them): the coupling to the rest of the model is through those 6 only.
//! * **Errors**: `Hex8Error::Inverted` (det F ≤ 0) should make the Newton driver cut the step.
//! * **Fields**: build one [`SolidFields`] per run, call [`SolidFields::evaluate`] with the
//!   converged unknowns after each step (no allocation; 0.3–1.3 ms at the default mesh on this shared machine,
//!   i.e. 3–13 % of one Newton iteration) for the per-step outputs (largest axial strain and stress and
//!   largest von Mises stress with their arc length s, outside the tie end zones); at chosen instants
//!   [`VtkSeries::write_step`] writes `results/<stem>_NNNN.vtu` and rewrites `results/<stem>.pvd`.
//!
pub mod fields;
pub mod hex8;
pub mod material;
pub mod mesh;
pub mod model;
pub mod profile_table;
pub mod sparse;
pub mod statics;
pub mod tie;
pub mod vtk;

pub use fields::{ElementAxes, ElementField, FieldExtremes, SolidFields};
pub use hex8::{Hex8, Hex8Error, Hex8Eval};
pub use material::NeoHooke;
pub use mesh::{TubeMesh, TubeMeshParams, TubeProfile};
pub use model::{AssemblyBuffers, NodeKind, RefFix, SolidEnergies, SolidModel};
pub use profile_table::{ProfileTable, PROFILE_TABLE_HEADER};
pub use sparse::{SolidLlt, SparseError};
pub use statics::{SolidSolveError, SolidStaticStats, SolidStatics};
pub use vtk::{write_pvd, write_vtu, VtkSeries, VtuFrame};
