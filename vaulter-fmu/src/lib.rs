//! The shared library of Vaulter.fmu (model identifier `Vaulter`): the 34 FMI 2.0 Co-Simulation exports of
//! the generic layer `fmi2` (panic boundary, per-instance lock, generation-checked FMU-state handles,
//! `ptr::write` outputs) for [`vaulter::Vaulter`]. Everything else is in the `vaulter` crate (the model and its
//! table), in `fmi2` (the slave) and in polevault (the control law, the body).

pub use vaulter::*;

fmi2::fmi2_exports!(vaulter::Vaulter);
