//! The timing of a vault after take-off, for the keyframe-set tests (`tests/retimed_vault.rs`,
//! `tests/realtime_vault.rs`): when the pole bends most, when it is straight again, the release, and the
//! largest energy-balance residual over the run.

use polevault::vault::{Outputs, ReferenceVault, Vault, VaultParams};

/// What [`timed_run`] measured.
pub struct TimedRun {
    /// The outputs at the end.
    pub out: Outputs,
    /// First time after the maximum bend, before the release, with the chord shortening under 1 %.
    pub t_straight: Option<f64>,
    /// Largest |energy residual| over the run (J).
    pub residual: f64,
}

/// The vault of `p` with the keyframe set it selects (`vaulter.reference`), in 1 ms steps until it is
/// finished (at most 3 s).
pub fn timed_run(p: VaultParams) -> TimedRun {
    let reference = ReferenceVault::for_params(&p);
    let mut v = Vault::new(p, reference).expect("vault builds");
    let mut hist = vec![];
    let mut residual: f64 = 0.0;
    for k in 1..=3000 {
        v.advance(k as f64 * 1e-3, &mut |_, _| {})
            .expect("no solver failure");
        let o = v.outputs();
        hist.push((o.time, o.chord_shortening, o.released));
        residual = residual.max(o.e_residual.abs());
        if v.finished() {
            break;
        }
    }
    let out = v.outputs().clone();
    let t_straight = hist
        .iter()
        .find(|h| h.0 > out.time_max_chord_shortening && !h.2 && h.1 < 0.01)
        .map(|h| h.0);
    TimedRun {
        out,
        t_straight,
        residual,
    }
}
