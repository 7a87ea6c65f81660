//! Runs the reference vault through the Rust API and prints its headline results.
//! `cargo run --release --example vault [-- --json] [-- key=value ...]`

use polevault::vault::{ReferenceVault, Vault, VaultParams};
use std::time::Instant;

fn main() {
    let mut json = false;
    let mut p = VaultParams::default();
    let mut t_end = 2.5;
    for a in std::env::args().skip(1) {
        if a == "--json" {
            json = true;
            continue;
        }
        let (k, v) = a
            .split_once('=')
            .unwrap_or_else(|| panic!("argument {a}: expected key=value"));
        let x: f64 = v
            .parse()
            .unwrap_or_else(|_| panic!("argument {a}: not a number"));
        match k {
            "E" => p.pole_youngs_modulus = x,
            "n" => p.n_elements = x as usize,
            "dt" => p.time_step = x,
            "rho_inf" => p.rho_inf = x,
            "release" => p.release_hrel = x,
            "angle" => p.pole_angle = x.to_radians(),
            "speed" => p.takeoff_speed = x,
            "at_rest" => {
                p.pole_velocity = if x != 0.0 {
                    polevault::vault::PoleVelocity::AtRest
                } else {
                    p.pole_velocity
                }
            }
            "t_end" => t_end = x,
            "tol" => p.tolerance = x,
            "v0" => p.takeoff_speed = x,
            "external" => p.motion_source = polevault::vault::MotionSource::External,
            _ => panic!("unknown key {k}"),
        }
    }
    let t0 = Instant::now();
    let mut v = Vault::new(p, ReferenceVault::builtin()).expect("vault");
    let mut log = |_: polevault::vault::LogKind, m: &str| {
        if !json {
            println!("  {m}");
        }
    };
    let mut k = 0;
    let dt_print: f64 = std::env::var("DTP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.01);
    while v.time() < t_end - 1e-9 {
        k += 1;
        v.advance((k as f64 * dt_print).min(t_end), &mut log)
            .expect("advance");
        if !json && (k % 10 == 0 || std::env::var("EVERY").is_ok()) {
            let o = v.outputs();
            println!(
                "t {:.3} phase {} Es {:.1} Ek {:.1} mass ({:.3},{:.3}) v ({:.3},{:.3}) tip ({:.3},{:.3}) short {:.3} rel ({:.3},{:.3}) F ({:.0},{:.0}) E res {:.2} W {:.1}",
                o.time, o.phase, o.e_strain, o.e_kin_pole, o.mass_x, o.mass_y, o.mass_vx, o.mass_vy, o.tip_x, o.tip_y, o.chord_shortening, o.x_rel, o.y_rel,
                o.connector_fx, o.connector_fy, o.e_residual, o.w_connector
            );
        }
        if v.finished() {
            break;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let o = v.outputs();
    if json {
        println!(
            "{{\"h_max\": {:.17e}, \"x_at_h_max\": {:.17e}, \"valid\": {}, \"release_time\": {:.17e}, \"max_chord_shortening\": {:.17e}, \"e_residual\": {:.17e}, \"wall_time\": {wall}}}",
            o.h_max, o.x_at_h_max, o.valid, o.release_time, o.max_chord_shortening, o.e_residual
        );
    } else {
        println!(
            "h_max {:.4} m at x {:.4} m, valid {}, release {:.4} s, max shortening {:.3} at {:.3} s, residual {:.3} J, wall {:.1} ms, stats {:?}",
            o.h_max, o.x_at_h_max, o.valid, o.release_time, o.max_chord_shortening, o.time_max_chord_shortening, o.e_residual,
            wall * 1e3, v.solver_stats()
        );
    }
}
