//! PoleVault's communication step: the step's end checked against the clock's resolution at the solver time
//! step, the inputs' sample handed to the vault (which takes it to the step's start and predicts), the vault advanced (a
//! failed advance leaves it as before: the step is discarded), the outputs at the step's start kept for the
//! output derivatives.

use fmi2::{Context, StepError, StepLog};
use polevault::vault::{LogKind, MotionSource, VaultError};

use super::{check_clock, describe, PoleVault};
use crate::variables::{self, LogCategory};

/// The log category of a vault message.
pub(crate) fn kind_category(kind: LogKind) -> LogCategory {
    match kind {
        LogKind::Events => LogCategory::Events,
        LogKind::Solver => LogCategory::Solver,
    }
}

impl PoleVault {
    pub(super) fn step(
        &mut self,
        cx: &Context,
        t_end: f64,
        log: &mut dyn StepLog,
    ) -> Result<(), StepError> {
        check_clock(
            "the step's end currentCommunicationPoint + communicationStepSize",
            t_end,
            &self.params,
        )
        .map_err(StepError::Refused)?;
        let time = cx.time;
        let external = self.params.vaulter_motion_source == MotionSource::External;
        let Some(vault) = self.vault.as_mut() else {
            return Err(StepError::Error("no vault (internal error)".into()));
        };
        let start_values = variables::real_output_values(vault.outputs());
        let result = (|| {
            if external {
                // The driver's sample; the vault takes it to the step's start and predicts from it.
                vault.set_inputs(&self.inputs)?;
            }
            vault.advance(t_end, &mut |kind, msg| {
                let cat = kind_category(kind) as usize;
                if log.enabled(cat) {
                    log.log(cat, msg);
                }
            })
        })();
        // Not terminated either way: a discarded step goes on from fmi2SetFMUstate (or a retry).
        self.terminate_requested = false;
        match result {
            Ok(()) => {
                self.step_start = (time, start_values);
                Ok(())
            }
            Err(e @ (VaultError::Solver { .. } | VaultError::InvalidInput { .. })) => {
                Err(StepError::Discard(describe(&e)))
            }
            Err(e) => Err(StepError::Error(describe(&e))),
        }
    }
}
