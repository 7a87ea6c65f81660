//! The pole engine (being written).

pub mod linsolve;

pub use linsolve::{LinsolveError, SparseLdlt};
