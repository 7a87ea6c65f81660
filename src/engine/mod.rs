//! The pole engine: geometrically nonlinear 2D corotational beams, point masses, Lagrange-multiplier
//! constraints, implicit generalized-α dynamics, static continuation and energy bookkeeping. Knows nothing of
//! the vault or of FMI.

// Numeric kernels index several arrays with one loop variable; iterator chains would obscure them.
#![allow(clippy::needless_range_loop)]

pub mod beam;
pub mod constraint;
pub mod dynamics;
pub mod error;
pub mod linsolve;
pub mod model;
pub mod section;
pub mod solid;
pub mod statics;
pub mod system;

pub use beam::{wrap_angle, BeamEval, CorotBeam};
pub use constraint::Constraint;
pub use dynamics::{Dynamics, Energies, GenAlpha, NewtonSettings, State, StepStats};
pub use error::SolverError;
pub use linsolve::{LinsolveError, SparseLdlt};
pub use model::{Model, PointMass};
pub use section::TubeSection;
pub use solid::{NeoHooke, RefFix, SolidModel, SolidStatics, TubeMesh, TubeMeshParams};
pub use statics::{StaticResult, Statics};
pub use system::{AssemblyInfo, System};
