//! Runs with recorded outputs: a vault advanced in equal output intervals, each interval's [`Outputs`] kept.

use super::{Outputs, Vault, VaultError};

impl Vault {
    /// Runs to `t_end` (or until the apex after release when `stop_at_apex`) and returns the outputs every
    /// `dt_out` (including the start). Output times are counted in whole intervals from the vault's time at
    /// the call, t = t₀ + k·dt_out, so they do not drift.
    pub fn run(
        &mut self,
        t_end: f64,
        dt_out: f64,
        stop_at_apex: bool,
    ) -> Result<Vec<Outputs>, VaultError> {
        if !(dt_out.is_finite() && dt_out > 0.0) {
            return Err(VaultError::InvalidInput {
                name: "dt_out",
                msg: format!("output interval {dt_out} is not finite and > 0"),
            });
        }
        let t0 = self.time();
        let mut hist = vec![self.out.clone()];
        let n = ((t_end - t0) / dt_out).round().max(0.0) as usize;
        for k in 1..=n {
            self.advance(t0 + k as f64 * dt_out, &mut |_, _| {})?;
            hist.push(self.out.clone());
            if stop_at_apex && self.finished() {
                break;
            }
        }
        Ok(hist)
    }
}

#[cfg(test)]
mod tests {
    use crate::vault::{ReferenceVault, Vault, VaultParams};

    #[test]
    fn outputs_every_interval_and_the_same_as_advancing_by_hand() {
        let p = VaultParams::default();
        let mut a = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
        let h = a.run(0.05, 0.01, false).unwrap();
        assert_eq!(h.len(), 6);
        for (k, o) in h.iter().enumerate() {
            assert!((o.time - k as f64 * 0.01).abs() < 1e-12, "{}", o.time);
        }
        let mut b = Vault::new(p, ReferenceVault::builtin()).unwrap();
        for k in 1..=5 {
            b.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        }
        assert_eq!(b.outputs(), h.last().unwrap());
        assert!(a.run(1.0, 0.0, false).is_err());
    }
}
