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

impl TimedRun {
    /// The timing, speed, work and height in one line.
    pub fn summary(&self) -> String {
        let o = &self.out;
        format!(
            "max bend {:.3} s (chord shortening {:.3}), pole straight {:?}, release {:.3} s, vertical speed at \
             release {:.2} m/s, connector work {:.0} J, h_max {:.3} m at x {:.3} m (valid {}), largest |residual| \
             {:.2} J",
            o.time_max_chord_shortening,
            o.max_chord_shortening,
            self.t_straight,
            o.release_time,
            o.release_vy,
            o.w_connector,
            o.h_max,
            o.x_at_h_max,
            o.valid,
            self.residual
        )
    }

    /// Asserts the timing bands of real vaults after take-off: maximum bend 0.4–0.5 s, pole straight again
    /// 1.0–1.1 s, release 1.2–1.4 s, and a vertical speed at release of 1.5–3.5 m/s; returns the straight time.
    pub fn assert_real_vault_bands(&self) -> f64 {
        let o = &self.out;
        assert!(o.released, "{}", self.summary());
        assert!(
            (0.4..=0.5).contains(&o.time_max_chord_shortening),
            "{}",
            self.summary()
        );
        let t_straight = self
            .t_straight
            .expect("the pole is straight again before the release");
        assert!((1.0..=1.1).contains(&t_straight), "{}", self.summary());
        assert!((1.2..=1.4).contains(&o.release_time), "{}", self.summary());
        assert!((1.5..=3.5).contains(&o.release_vy), "{}", self.summary());
        t_straight
    }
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
