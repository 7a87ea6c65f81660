//! Vaulter.fmu's part of an FMU state: ONE field list ([`fields`]) that writes and reads every number of the
//! model by name, through polevault's serializer; what is read back is validated like the values it replaces
//! (parameters and inputs as fmi2Set* accepts them, the technique's phase, the output phase).

use polevault::vault::serial::{Fields, Reader, Writer};
use polevault::vault::Technique;

use crate::table::{vr, VARIABLES};
use crate::{Out, Vaulter};

/// The model as plain numbers: what [`fields`] writes and reads.
#[derive(Default)]
struct Raw {
    switch_angle: f64,
    release_height: f64,
    interpolation: f64,
    reference: f64,
    use_joint_angles: bool,
    phi: f64,
    hrel: f64,
    theta: [f64; 6],
    der: Option<[f64; 8]>,
    prev: Option<[f64; 8]>,
    technique: Option<[f64; 8]>,
    out: Out,
    phase: f64,
}

/// An optional array: its presence, then its numbers (zeros when absent).
fn optional<const N: usize>(
    f: &mut impl Fields,
    name: &'static str,
    v: &mut Option<[f64; N]>,
) -> Result<(), String> {
    let mut present = v.is_some();
    f.bool(name, &mut present)?;
    let mut a = v.unwrap_or([0.0; N]);
    f.f64_array(name, &mut a)?;
    *v = present.then_some(a);
    Ok(())
}

/// THE field order of a Vaulter state, for writing and reading.
fn fields(f: &mut impl Fields, r: &mut Raw) -> Result<(), String> {
    f.f64("control.switchAngle", &mut r.switch_angle)?;
    f.f64("control.releaseHeight", &mut r.release_height)?;
    f.f64("control.interpolation", &mut r.interpolation)?;
    f.f64("vaulter.reference", &mut r.reference)?;
    f.bool("vaulter.useJointAngles", &mut r.use_joint_angles)?;
    f.f64("pole.chordAngle", &mut r.phi)?;
    f.f64("vaulter.hRel", &mut r.hrel)?;
    f.f64_array("vaulter.theta1..6", &mut r.theta)?;
    optional(f, "input derivatives", &mut r.der)?;
    optional(
        f,
        "previous communication point (time, h_m,rel, theta1..6)",
        &mut r.prev,
    )?;
    optional(f, "technique", &mut r.technique)?;
    let o = &mut r.out;
    f.f64_array("vaulter.xRel, vaulter.yRel", &mut o.rel)?;
    f.f64_array("vaulter.vxRel, vaulter.vyRel", &mut o.vrel)?;
    f.f64_array("their derivatives", &mut o.arel)?;
    f.bool("vaulter.release", &mut o.release)?;
    f.f64("vault.phase", &mut r.phase)?;
    for p in &mut o.points {
        f.f64_array("body point", p)?;
    }
    for p in &mut o.dpoints {
        f.f64_array("body point rate", p)?;
    }
    Ok(())
}

/// Appends the model's bytes to `out`.
pub(crate) fn save(m: &Vaulter, out: &mut Vec<u8>) {
    let p = &m.params;
    let mut r = Raw {
        switch_angle: p.control_switch_angle,
        release_height: p.control_release_height,
        interpolation: p.control_interpolation as i32 as f64,
        reference: p.vaulter_reference as i32 as f64,
        use_joint_angles: m.use_joint_angles,
        phi: m.phi,
        hrel: m.hrel,
        theta: m.theta,
        der: m.der,
        prev: m
            .prev
            .map(|(t, h, th)| [t, h, th[0], th[1], th[2], th[3], th[4], th[5]]),
        technique: m.technique.map(|t| t.to_array()),
        out: m.out,
        phase: f64::from(m.out.phase),
    };
    let mut w = Writer(std::mem::take(out));
    fields(&mut w, &mut r).expect("writing cannot fail");
    *out = w.0;
}

/// The model of `bytes` on the keyframe sets of `fresh`.
pub(crate) fn load(fresh: &Vaulter, bytes: &[u8]) -> Result<Vaulter, String> {
    let mut r = Raw::default();
    let mut rd = Reader::new(bytes);
    fields(&mut rd, &mut r)?;
    rd.finish("the Vaulter state")?;
    let mut m = fresh.clone();
    // Parameters and inputs as fmi2Set* would accept them.
    let mut theta_vrs = vr::THETA1..vr::THETA1 + 6;
    let values = [
        (vr::SWITCH_ANGLE, r.switch_angle),
        (vr::RELEASE_HEIGHT, r.release_height),
        (vr::INTERPOLATION, r.interpolation),
        (vr::REFERENCE, r.reference),
        (vr::PHI, r.phi),
        (vr::HREL, r.hrel),
    ]
    .into_iter()
    .chain(r.theta.iter().map(|x| (theta_vrs.next().expect("six"), *x)));
    for (k, x) in values {
        let var = VARIABLES.iter().find(|w| w.vr == k).expect("in the table");
        fmi2::check_bounds(var, x).map_err(|e| format!("{}: {e:?}", var.name))?;
        m.set_one(var, x)
            .map_err(|e| format!("{}: {e}", var.name))?;
    }
    m.use_joint_angles = r.use_joint_angles;
    for (name, a) in [
        ("input derivatives", r.der),
        ("previous communication point", r.prev),
    ] {
        if let Some(x) = a.and_then(|a| a.into_iter().find(|x| !x.is_finite())) {
            return Err(format!("{name}: {x} is not finite"));
        }
    }
    m.der = r.der;
    m.prev = r
        .prev
        .map(|a| (a[0], a[1], [a[2], a[3], a[4], a[5], a[6], a[7]]));
    m.technique = r
        .technique
        .as_ref()
        .map(Technique::from_array)
        .transpose()?;
    let phase = r.phase;
    let valid = [1.0, 2.0, 3.0].contains(&phase) || (phase == 0.0 && m.technique.is_none());
    if !valid {
        return Err(format!("vault.phase {phase} is not a phase"));
    }
    let o = &r.out;
    let numbers = o
        .rel
        .iter()
        .chain(&o.vrel)
        .chain(&o.arel)
        .chain(o.points.iter().flatten())
        .chain(o.dpoints.iter().flatten());
    if let Some(x) = numbers.copied().find(|x| !x.is_finite()) {
        return Err(format!("outputs: {x} is not finite"));
    }
    m.out = Out {
        phase: phase as i32,
        ..r.out
    };
    Ok(m)
}
