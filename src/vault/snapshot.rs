//! THE rollback of a vault: a [`Snapshot`] holds everything a step changes — the engine's checkpoint (state,
//! energies, counters, the model's constraints with the connector's target) and the vault's own records
//! (inputs, control, sensor filter, running metrics, outputs) — so that returning to it is bit for bit. A
//! call that fails returns to the snapshot taken at its start; a call that ends between two solver steps
//! keeps the snapshot at the last step it completed (the grid anchor) and continues from it next time.

use super::control::Control;
use super::input::External;
use super::outputs::{Metrics, Outputs};
use super::sensor::TrackingFilter;
use crate::engine::{Checkpoint, Dynamics, Model};

/// The vault's records besides the engine: what a step changes outside the engine.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Records {
    /// The external inputs' predictor.
    pub(crate) ext: External,
    /// Phase, release, the second-part map and the muscle limiter.
    pub(crate) control: Control,
    /// The tracking filter of φ.
    pub(crate) filter: TrackingFilter,
    /// The running outcome metrics.
    pub(crate) metrics: Metrics,
    /// The outputs at the snapshot's time.
    pub(crate) out: Outputs,
}

/// Everything a step changes, to return to bit for bit.
#[derive(Clone, Debug)]
pub(crate) struct Snapshot {
    engine: Checkpoint,
    records: Records,
}

impl Snapshot {
    /// The snapshot of the engine (`dynamics`, `model`) and the vault's `records` now.
    pub(crate) fn new(dynamics: &Dynamics, model: &Model, records: Records) -> Self {
        Self {
            engine: Checkpoint::new(dynamics, model),
            records,
        }
    }

    /// Saves the engine and the records into this snapshot (the engine's buffers are reused).
    pub(crate) fn save(&mut self, dynamics: &Dynamics, model: &Model, records: Records) {
        dynamics.save(model, &mut self.engine);
        self.records = records;
    }

    /// Returns the engine to the snapshot and gives its records back.
    pub(crate) fn restore(&self, dynamics: &mut Dynamics, model: &mut Model) -> Records {
        dynamics.restore(model, &self.engine);
        self.records.clone()
    }
}
