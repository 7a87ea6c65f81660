//! The shared library of Vaulter.fmu (model identifier `Vaulter`): the 34 FMI 2.0 Co-Simulation exports of
//! polevault's shared C boundary (`src/fmi/ffi.rs`: panic boundary, per-instance lock, generation-checked
//! FMU-state handles, `ptr::write` outputs) for [`vaulter::Instance`]. Everything else is in the `vaulter`
//! crate (the model and its table) and in polevault (the generic slave, the control law, the body).
//!
//! Build it on its own: `cargo build --release -p vaulter-fmu`. A build together with a package that needs
//! PoleVault's exports (polevault's default feature `fmi2-exports`) unifies the features and is refused below.

pub use vaulter::*;

polevault::fmi2_exports!(vaulter::Instance);

// Polevault must be linked without its own fmi2 exports (see the workspace Cargo.toml).
const _: () = assert!(
    !polevault::fmi::ffi::POLEVAULT_EXPORTS,
    "polevault's fmi2-exports feature is on: build Vaulter.fmu's library on its own, `cargo build -p vaulter-fmu` \
     (the features of a workspace build unify, and two sets of fmi2* symbols cannot be linked into one library)"
);
