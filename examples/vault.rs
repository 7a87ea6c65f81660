//! Runs one vault through the Rust API and prints its headline results.
//!
//! `cargo run --release --example vault [-- [--json] [--trace DT] [--t-end T] [--csv FILE] [--vtk DIR
//! [--vtk-every DT]] [--profile FILE] [--scenario SET] [name=value ...]]`
//!
//! `--profile FILE` reads a pole profile table (the format of `resources/pole_profile.csv`) and sets
//! `pole.profile=table`. `--scenario SET` sets `vaulter.reference=SET` and the parameters of that keyframe
//! set's scenario (its `# scenario:` line; `realTime`: the vault in the timing of real vaults); the
//! `name=value` arguments after it override them.
//!
//! `--csv FILE` writes the mass's trajectory and velocity, the chord shortening and the energies every 10 ms.
//! `--vtk DIR` (with `pole.model=continuum`) writes the deformed tube with its strain, stress and
//! displacement fields as `DIR/pole_NNNN.vtu` every `--vtk-every` seconds (default 0.1) while the vaulter
//! holds the pole, and the time series `DIR/pole.pvd` for ParaView.
//!
//! Every `name=value` sets a parameter by its FMI name, in its FMI unit (SI, angles in radians), enumeration
//! items by name or value: `pole.E=36.52e9 pole.nElements=20 solver.timeStep=5e-4 control.interpolation=linear
//! pole.initialVelocity=atRest vaulter.motionSource=external`. `--list` prints every parameter with its
//! default. The vault advances in communication steps of 10 ms, like the FMU's default experiment.

use polevault::engine::solid::{vtk::VtkSeries, ProfileTable, SolidFields};
use polevault::vault::{
    LogKind, ParamKind, ProfileSource, ReferenceVault, Vault, VaultParams, PARAMETERS,
};
use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

struct Args {
    params: VaultParams,
    t_end: f64,
    json: bool,
    trace: Option<f64>,
    list: bool,
    csv: Option<String>,
    vtk: Option<String>,
    vtk_every: f64,
}

fn number(flag: &str, v: Option<&String>) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.parse::<f64>()
        .map_err(|_| format!("{flag} {v}: not a number"))
}

fn parse(args: &[String]) -> Result<Args, String> {
    let mut a = Args {
        params: VaultParams::default(),
        t_end: 2.5,
        json: false,
        trace: None,
        list: false,
        csv: None,
        vtk: None,
        vtk_every: 0.1,
    };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--json" => a.json = true,
            "--list" => a.list = true,
            "--trace" => a.trace = Some(number("--trace", it.next())?),
            "--t-end" => a.t_end = number("--t-end", it.next())?,
            "--vtk-every" => a.vtk_every = number("--vtk-every", it.next())?,
            "--csv" => a.csv = Some(it.next().ok_or("--csv needs a file")?.clone()),
            "--vtk" => a.vtk = Some(it.next().ok_or("--vtk needs a directory")?.clone()),
            "--scenario" => {
                let set = it
                    .next()
                    .ok_or("--scenario needs a keyframe set (realTime)")?;
                a.params
                    .set_by_name("vaulter.reference", set)
                    .map_err(|e| format!("--scenario {set}: {e}"))?;
                a.params
                    .apply_scenario(&ReferenceVault::for_params(&a.params))
                    .map_err(|e| format!("--scenario {set}: {e}"))?;
            }
            "--profile" => {
                let path = it.next().ok_or("--profile needs a file")?;
                let text =
                    std::fs::read_to_string(path).map_err(|e| format!("--profile {path}: {e}"))?;
                let table =
                    ProfileTable::parse(&text).map_err(|e| format!("--profile {path}: {e}"))?;
                a.params.pole_profile_table = Some(table);
                a.params.pole_profile = ProfileSource::Table;
            }
            _ => {
                let (k, v) = arg
                    .split_once('=')
                    .ok_or_else(|| format!("argument {arg}: expected name=value"))?;
                a.params.set_by_name(k, v).map_err(|e| {
                    let names: Vec<_> = PARAMETERS.iter().map(|p| p.name).collect();
                    format!("argument {arg}: {e} (parameters: {})", names.join(", "))
                })?;
            }
        }
    }
    Ok(a)
}

fn list() {
    let p = VaultParams::default();
    for info in PARAMETERS {
        let v = (info.get)(&p);
        let shown = match info.kind {
            ParamKind::Enumeration(_, items) => items
                .iter()
                .find(|(_, i)| f64::from(*i) == v)
                .map(|(n, _)| n.to_string())
                .unwrap_or_default(),
            _ => format!("{v}"),
        };
        println!(
            "{:24} = {:14} {:6} {}",
            info.name,
            shown,
            info.unit.unwrap_or(""),
            info.description
        );
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Args {
        params: p,
        t_end,
        json,
        trace,
        list: want_list,
        csv,
        vtk,
        vtk_every,
    } = match parse(&args) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("vault: {e}");
            return ExitCode::FAILURE;
        }
    };
    if want_list {
        list();
        return ExitCode::SUCCESS;
    }
    let t0 = Instant::now();
    let reference = ReferenceVault::for_params(&p);
    let mut v = match Vault::new(p, reference) {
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
    let mut csv = match csv.map(std::fs::File::create).transpose() {
        Ok(f) => f.map(std::io::BufWriter::new),
        Err(e) => {
            eprintln!("vault: --csv: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut series = match vtk.map(|d| VtkSeries::new(d, "pole", true)).transpose() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("vault: --vtk: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut fields = v
        .engine()
        .0
        .continuum_poles()
        .first()
        .map(|p| SolidFields::new(p.solid()));
    if series.is_some() && fields.is_none() {
        eprintln!("vault: --vtk needs pole.model=continuum");
        return ExitCode::FAILURE;
    }
    let mut next_vtk = 0.0;
    let mut next_trace = 0.0;
    let mut k = 0;
    loop {
        let o = v.outputs();
        if let Some(f) = &mut csv {
            if k == 0 {
                let _ = writeln!(f, "time,mass_x,mass_y,mass_vx,mass_vy,tip_x,tip_y,chord_shortening,phase,e_strain,e_artificial,e_residual,max_axial_strain,max_axial_strain_position,max_von_mises");
            }
            let _ = writeln!(
                f,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                o.time,
                o.mass_x,
                o.mass_y,
                o.mass_vx,
                o.mass_vy,
                o.tip_x,
                o.tip_y,
                o.chord_shortening,
                o.phase,
                o.e_strain,
                o.e_artificial,
                o.e_residual,
                o.max_axial_strain,
                o.max_axial_strain_position,
                o.max_von_mises
            );
        }
        if let (Some(s), Some(fl)) = (&mut series, &mut fields) {
            if !o.released && o.time >= next_vtk - 1e-9 {
                next_vtk += vtk_every;
                let (m, d) = v.engine();
                let pole = &m.continuum_poles()[0];
                let mut u = vec![0.0; pole.global_dofs().len()];
                pole.gather(&d.state().q, &mut u);
                if let Err(e) = s.write_step(o.time, pole.solid(), &u, fl) {
                    eprintln!("vault: --vtk: {e}");
                    return ExitCode::FAILURE;
                }
            }
        }
        if v.time() >= t_end - 1e-9 || v.finished() {
            break;
        }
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
        if o.e_damping != 0.0 || o.e_friction != 0.0 || o.e_plant_loss != 0.0 {
            println!(
                "losses: pole damping {:.1} J, box friction {:.1} J, plant {:.1} J; connector work {:.1} J",
                o.e_damping, o.e_friction, o.e_plant_loss, o.w_connector
            );
        }
        println!(
            "muscles: peak force {:.0} N (while doing positive work), peak power {:.0} W, limited for {:.3} s; connector work {:.1} J",
            o.vaulter_max_muscle_force, o.vaulter_max_muscle_power, o.vaulter_limit_time, o.w_connector
        );
        let p = v.params();
        if p.pole_stiffness_from == polevault::vault::StiffnessFrom::FlexNumber {
            if let Ok(e) = p.pole_modulus() {
                println!(
                    "pole calibrated to flex {} cm: E = {:.6e} Pa",
                    p.pole_flex_target, e
                );
            }
        }
    }
    ExitCode::SUCCESS
}
