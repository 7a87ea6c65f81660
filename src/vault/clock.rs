//! The vault's clock: a vault never takes a step that its clock cannot resolve. At construction and on every
//! call the time resolution (the spacing of f64 values, ulp) at the times involved must be at most
//! [`TIME_RESOLUTION`] of the solver time step.

use super::error::VaultError;

/// The largest time resolution (ulp of the time) allowed, as a fraction of the solver time step: 1e-6 keeps
/// every step's length exact to a millionth (with the default 1 ms step, vault times up to ~8·10⁶ s).
pub const TIME_RESOLUTION: f64 = 1e-6;

/// The spacing of f64 values at `t` (its ulp).
pub fn time_resolution(t: f64) -> f64 {
    let a = t.abs();
    if a == 0.0 {
        return f64::from_bits(1);
    }
    f64::from_bits(a.to_bits() + 1) - a
}

/// Ok when a clock at `t` resolves steps of `dt` (to [`TIME_RESOLUTION`] of them); the error names `name`.
pub fn check_time_resolution(name: &'static str, t: f64, dt: f64) -> Result<(), VaultError> {
    if !t.is_finite() {
        return Err(VaultError::InvalidInput {
            name,
            msg: format!("time {t} is not finite"),
        });
    }
    let res = time_resolution(t);
    if res > TIME_RESOLUTION * dt {
        return Err(VaultError::InvalidInput {
            name,
            msg: format!(
                "at t = {t:e} s the clock resolves only {res:e} s, more than {TIME_RESOLUTION:e} of the solver \
                 time step solver.timeStep = {dt:e} s (t + Δt is not t + Δt): use a start time nearer 0 or a \
                 larger step"
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_must_resolve_the_step() {
        assert_eq!(time_resolution(1.0), f64::EPSILON);
        assert!(check_time_resolution("t0", 0.0, 1e-3).is_ok());
        assert!(check_time_resolution("t0", 1e3, 1e-3).is_ok());
        for t in [1e13, 2f64.powi(44), 1e14, 1e300, f64::INFINITY] {
            let e = check_time_resolution("t0", t, 1e-3).unwrap_err();
            assert!(e.to_string().contains("t0"), "{e}");
        }
        // t + Δt == t: a step of 1e-17 s at t = 1 s.
        assert!(check_time_resolution("t_end", 1.0, 1e-17).is_err());
    }
}
