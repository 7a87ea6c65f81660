//! The tip frame as outputs: what a body model holding the pole reads. The mass sits at
//! tip + R(tip.angle)·(vaulter.xRel, vaulter.yRel) at every communication point, and the frame's velocities and
//! accelerations are the rates of its position and angle (integrated over windows of steps).

use fmi2::{Status, CO_SIMULATION};
use polevault_fmu::{by_name, Instance, GUID};

fn reals(i: &mut Instance, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| by_name(n).unwrap().vr).collect();
    let mut out = vec![0.0; vrs.len()];
    assert_eq!(i.get_real(Ok(&vrs), Ok(&mut out)), Status::Ok);
    out
}

#[test]
fn the_mass_is_where_the_tip_frame_puts_it_and_the_frame_moves_with_its_rates() {
    let mut i = Instance::instantiate(
        fmi2::Instantiate {
            name: Some("t"),
            fmu_type: CO_SIMULATION,
            guid: Some(GUID),
            resource_location: None,
            logging_on: false,
        },
        None,
    )
    .unwrap();
    assert_eq!(i.setup_experiment(false, 0.0, 0.0, true, 0.7), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let names = [
        "mass.x",
        "mass.y",
        "tip.x",
        "tip.y",
        "tip.angle",
        "vaulter.xRel",
        "vaulter.yRel",
        "tip.vx",
        "tip.vy",
        "tip.angularVelocity",
        "tip.ax",
        "tip.angularAcceleration",
    ];
    let h = 1e-3;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut worst_pos = 0.0f64;
    for k in 0..650 {
        assert_eq!(i.do_step(k as f64 * h, h, true), Status::Ok);
        let o = reals(&mut i, &names);
        let (s, c) = o[4].sin_cos();
        let (x, y) = (o[2] + c * o[5] - s * o[6], o[3] + s * o[5] + c * o[6]);
        worst_pos = worst_pos.max((x - o[0]).hypot(y - o[1]));
        rows.push(o);
    }
    // Each rate integrated over windows of 20 steps against the change of what it is the rate of (the tip's
    // accelerations carry the integrator's high-frequency content step to step, their integral does not),
    // once the start's transient has decayed (from 0.1 s) and away from the switch (0.369 s).
    let w = 20;
    let mut worst_rate = 0.0f64;
    for k in (100..640 - w)
        .step_by(w)
        .filter(|k| !(340..390).contains(k))
    {
        // (what, its rate, tolerance): the velocities to 2 %; the accelerations to 15 % (generalized-α's
        // physical accelerations integrate to the velocity change only to the method's order).
        for (x, v, tol) in [
            (2, 7, 0.02),
            (3, 8, 0.02),
            (4, 9, 0.02),
            (7, 10, 0.15),
            (9, 11, 0.15),
        ] {
            let change = rows[k + w][x] - rows[k][x];
            // trapezoidal sum of the rate
            let sum: f64 = (k..k + w)
                .map(|j| 0.5 * (rows[j][v] + rows[j + 1][v]) * h)
                .sum();
            let e = (sum - change).abs() / change.abs().max(1e-3) / tol;
            if e > 1.0 && std::env::var_os("TIP_DEBUG").is_some() {
                println!("k {k} {} sum {sum:e} change {change:e}", names[v]);
            }
            worst_rate = worst_rate.max(e);
        }
    }
    println!("mass from the tip frame: {worst_pos:e} m; rates integrated over windows against the changes, worst error / tolerance {worst_rate:e}");
    assert!(worst_pos < 1e-12, "{worst_pos:e}");
    assert!(worst_rate < 1.0, "worst error / tolerance {worst_rate:e}");
}
