//! Runs one vault through the Rust API and prints its headline results.
//!
//! `cargo run --release --example vault [-- [--json] [--trace DT] [key=value ...]]`
//!
//! Keys: E (Pa), n (elements), dt (s), rho_inf, tol, release (h_m,rel), angle (initial chord angle, deg),
//! speed (take-off speed, m/s), at_rest (1: pole starts at rest), linear (1: linear reference tables),
//! external (1: external motion source, inputs held at the take-off posture), t_end (s).
//! The vault advances in communication steps of 10 ms, like the FMU's default experiment.

use polevault::vault::{
    Interpolation, LogKind, MotionSource, PoleVelocity, ReferenceVault, Vault, VaultParams,
};
use std::process::ExitCode;
use std::time::Instant;

fn parse(args: &[String]) -> Result<(VaultParams, f64, bool, Option<f64>), String> {
    let mut p = VaultParams::default();
    let (mut t_end, mut json, mut trace) = (2.5, false, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--json" => json = true,
            "--trace" => {
                let v = it.next().ok_or("--trace needs an interval in s")?;
                trace = Some(
                    v.parse::<f64>()
                        .map_err(|_| format!("--trace {v}: not a number"))?,
                );
            }
            _ => {
                let (k, v) = a
                    .split_once('=')
                    .ok_or_else(|| format!("argument {a}: expected key=value"))?;
                let x: f64 = v
                    .parse()
                    .map_err(|_| format!("argument {a}: {v} is not a number"))?;
                match k {
                    "E" => p.pole_youngs_modulus = x,
                    "n" => p.n_elements = x as usize,
                    "dt" => p.time_step = x,
                    "rho_inf" => p.rho_inf = x,
                    "tol" => p.tolerance = x,
                    "release" => p.release_hrel = x,
                    "angle" => p.pole_angle = x.to_radians(),
                    "speed" => p.takeoff_speed = x,
                    "atRest" if x != 0.0 => p.pole_velocity = PoleVelocity::AtRest,
                    "linear" if x != 0.0 => p.interpolation = Interpolation::Linear,
                    "external" if x != 0.0 => p.motion_source = MotionSource::External,
                    "atRest" | "linear" | "external" => {}
                    "t_end" => t_end = x,
                    _ => return Err(format!("unknown key {k}")),
                }
            }
        }
    }
    Ok((p, t_end, json, trace))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (p, t_end, json, trace) = match parse(&args) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("vault: {e}");
            return ExitCode::FAILURE;
        }
    };
    let t0 = Instant::now();
    let mut v = match Vault::new(p, ReferenceVault::builtin()) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("vault: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut log = |k: LogKind, m: &str| {
        if !json && k == LogKind::Events {
            println!("  {m}");
        }
    };
    let mut next_trace = 0.0;
    let mut k = 0;
    while v.time() < t_end - 1e-9 && !v.finished() {
        k += 1;
        if let Err(e) = v.advance((k as f64 * 0.01).min(t_end), &mut log) {
            eprintln!("vault: {e}");
            return ExitCode::FAILURE;
        }
        let o = v.outputs();
        if let Some(dt) = trace.filter(|_| o.time >= next_trace - 1e-9) {
            next_trace += dt;
            println!(
                "t {:.3} phase {} mass ({:.3}, {:.3}) v ({:.3}, {:.3}) chord shortening {:.3} rel ({:.3}, {:.3}) \
                 connector ({:.0}, {:.0}) N, strain {:.1} J, work {:.1} J, residual {:.2} J",
                o.time, o.phase, o.mass_x, o.mass_y, o.mass_vx, o.mass_vy, o.chord_shortening, o.x_rel, o.y_rel,
                o.connector_fx, o.connector_fy, o.e_strain, o.w_connector, o.e_residual
            );
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let o = v.outputs();
    if json {
        println!(
            "{{\"h_max\": {:.17e}, \"x_at_h_max\": {:.17e}, \"valid\": {}, \"release_time\": {:.17e}, \
             \"max_chord_shortening\": {:.17e}, \"e_residual\": {:.17e}, \"wall_time\": {wall}}}",
            o.h_max, o.x_at_h_max, o.valid, o.release_time, o.max_chord_shortening, o.e_residual
        );
    } else {
        println!(
            "h_max {:.4} m at x {:.4} m, valid {}, release {:.4} s, max shortening {:.3} at {:.3} s, \
             residual {:.3} J, wall {:.1} ms, {:?}",
            o.h_max,
            o.x_at_h_max,
            o.valid,
            o.release_time,
            o.max_chord_shortening,
            o.time_max_chord_shortening,
            o.e_residual,
            wall * 1e3,
            v.solver_stats()
        );
    }
    ExitCode::SUCCESS
}
