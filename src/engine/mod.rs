//! The pole engine: geometrically nonlinear 2D corotational beams, point masses, Lagrange-multiplier
//! constraints, implicit generalized-α dynamics, static continuation and energy bookkeeping. Knows nothing of
//! the vault or of FMI.
//!
//! Stages, one file each: [`TubeSection`] (section.rs) → [`CorotBeam`] (beam.rs), an [`Element`]
//! (element.rs) → [`Model`] with its [`DofLayout`] (model.rs, layout.rs) and [`Constraint`]s (constraint.rs) →
//! [`System`] (system.rs: assembly of the saddle-point system, [`SparseLdlt`] of linsolve.rs) → the shared
//! Newton driver (newton.rs) → [`Statics`] (statics.rs) and [`Dynamics`] (dynamics.rs). Every item has one
//! path: `engine::Item`.
//!
//! The continuum pole is an element group of the same model: [`Model::continuum_pole`] /
//! [`Model::add_continuum_pole`] put a [`ContinuumPole`] (continuum.rs, on the parts of [`solid`]) between
//! two ordinary (x, y, θ) reference nodes ([`PoleNodes`]); a model holding one is solved by the supernodal
//! LDLᵀ with AMD of supernodal.rs ([`SupernodalLdlt`]), a beam model keeps the band solver ([`Solver`]).

#![warn(missing_docs)]
// Numeric kernels index several arrays with one loop variable; iterator chains would obscure them.
#![allow(clippy::needless_range_loop)]

mod beam;
mod continuum;
mod damping;
mod dynamics;
mod element;
mod error;
mod layout;
mod linsolve;
mod model;
mod newton;
mod section;
mod statics;
mod supernodal;
mod system;

mod constraint;
/// The continuum pole's parts (3D Neo-Hookean hexahedra, tube mesher, end ties, its own supernodal solver and
/// statics), `engine::solid::Item`; in a [`Model`] it is a [`ContinuumPole`] (continuum.rs).
pub mod solid;

pub use beam::{wrap_angle, BeamEval, CorotBeam};
pub use constraint::{rotated, Constraint};
pub use continuum::{ContinuumMaterial, ContinuumPole};
pub use damping::{Dissipation, NodeFriction};
pub use dynamics::{Checkpoint, Dynamics, DynamicsConfig, Energies, GenAlpha, State, StepStats};
pub use element::{Element, ElementEval};
pub use error::{ElementError, SolverError};
pub use layout::{Dof, DofLayout, NodeKind};
pub use linsolve::{LinsolveError, SparseLdlt, DEFAULT_PIVOT_TOL};
pub use model::{Model, PointMass, PoleNodes};
pub use newton::NewtonSettings;
pub use section::TubeSection;
pub use statics::{StaticResult, Statics};
pub use supernodal::SupernodalLdlt;
pub use system::{AssemblyInfo, Coefficients, Parts, Solver, System};
