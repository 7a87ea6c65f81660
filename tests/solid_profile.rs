//! The continuum pole takes the beam's pole profile (taper of the outer radius and the wall, stiffness
//! bump, pre-bend), against the beam pole with the same profile.
//!
//! `cargo test --release --test solid_profile -- --nocapture` prints the measured figures; the whole
//! continuum vault on the default mesh (≈ 40 s) is `#[ignore]`d and runs in `.ci/run` (`-- --ignored`),
//! `cargo test` runs it on a coarse mesh (12 × 1 × 24).

use polevault::engine::solid::{SolidModel, TubeMesh, TubeProfile};
use polevault::vault::{PoleModel, ReferenceVault, Vault, VaultParams};
use std::f64::consts::PI;

fn continuum(p: &VaultParams) -> VaultParams {
    VaultParams {
        pole_model: PoleModel::Continuum,
        ..p.clone()
    }
}

/// Tip radius 80 %, tip wall 90 % (no bump).
fn taper() -> VaultParams {
    VaultParams {
        pole_radius_tip_ratio: 0.8,
        pole_thickness_tip_ratio: 0.9,
        ..VaultParams::default()
    }
}

/// A 30 % stiffer middle over half the length (no taper).
fn bump() -> VaultParams {
    VaultParams {
        pole_stiffness_bump: 0.3,
        pole_stiffness_bump_width: 0.5,
        ..VaultParams::default()
    }
}

/// (beam, continuum) flex numbers in cm.
fn flex_pair(p: &VaultParams) -> (f64, f64) {
    (
        p.flex_number().unwrap(),
        continuum(p).flex_number().unwrap(),
    )
}

#[test]
fn a_tapered_continuum_pole_s_flex_number_is_the_tapered_beam_s() {
    let (ub, uc) = flex_pair(&VaultParams::default());
    println!(
        "uniform: beam {ub:.4} cm, continuum {uc:.4} cm ({:+.3} %)",
        100.0 * (uc / ub - 1.0)
    );
    for (name, p) in [
        ("taper 0.8/0.9", taper()),
        (
            "taper 0.8/0.9 + bump 0.3",
            VaultParams {
                pole_stiffness_bump: 0.3,
                pole_stiffness_bump_width: 0.5,
                ..taper()
            },
        ),
    ] {
        let (fb, fc) = flex_pair(&p);
        println!(
            "{name}: beam {fb:.4} cm, continuum {fc:.4} cm ({:+.3} %)",
            100.0 * (fc / fb - 1.0)
        );
        assert!((fc / fb - 1.0).abs() < 5e-3, "{name}: {fc} vs {fb}");
        // The taper matters: softer than the uniform pole by more than 10 %.
        assert!(
            fb > 1.1 * ub && fc > 1.1 * uc,
            "{name}: {fb} {fc} vs {ub} {uc}"
        );
    }
}

/// The profile table shipped in resources/pole_profile.csv (`pole.profile` = table) on both pole models: the
/// same flex number to the models' own difference (the uniform pole's −0.1 %), and the table's stiffer
/// middle and tapered top in both.
#[test]
fn the_continuum_pole_takes_a_profile_table_as_the_beam() {
    let table = polevault::engine::solid::ProfileTable::parse(include_str!(
        "../resources/pole_profile.csv"
    ))
    .unwrap();
    let p = VaultParams {
        pole_profile: polevault::vault::ProfileSource::Table,
        pole_profile_table: Some(table),
        ..VaultParams::default()
    };
    let (ub, uc) = flex_pair(&VaultParams::default());
    let (fb, fc) = flex_pair(&p);
    println!(
        "profile table: beam {fb:.4} cm, continuum {fc:.4} cm ({:+.3} %; uniform {:+.3} %)",
        100.0 * (fc / fb - 1.0),
        100.0 * (uc / ub - 1.0)
    );
    assert!((fc / fb - 1.0).abs() < 5e-3, "{fc} vs {fb}");
    assert!(
        ((fc / fb) / (uc / ub) - 1.0).abs() < 1e-3,
        "{fc} {fb} {uc} {ub}"
    );
    // stiffer than the uniform pole in both models (the sail piece)
    assert!(fb < ub && fc < uc, "{fb} {fc} vs {ub} {uc}");
}

#[test]
fn a_stiffness_bump_raises_the_continuum_flex_stiffness_as_the_beam_s() {
    let (ub, uc) = flex_pair(&VaultParams::default());
    let (bb, bc) = flex_pair(&bump());
    // Flex stiffness ∝ 1/flex number: the bump's gain.
    let (gb, gc) = (ub / bb, uc / bc);
    println!("bump 0.3 over 0.5 L: flex stiffness ×{gb:.5} (beam), ×{gc:.5} (continuum)");
    assert!(gb > 1.1, "the bump stiffens the beam: {gb}");
    assert!((gc / gb - 1.0).abs() < 1e-2, "{gc} vs {gb}");
}

#[test]
fn the_continuum_pole_s_ei_is_the_beam_s_at_mid_length() {
    for p in [taper(), bump()] {
        let (eb, ec) = (
            p.bending_stiffness_used().unwrap(),
            continuum(&p).bending_stiffness_used().unwrap(),
        );
        let uniform = VaultParams::default().bending_stiffness();
        println!("EI at mid-length: beam {eb:.3}, continuum {ec:.3} N m2 (uniform {uniform:.3})");
        assert!((ec / eb - 1.0).abs() < 1e-12, "{ec} vs {eb}");
        assert!((eb / uniform - 1.0).abs() > 0.05);
    }
}

/// Every node ring has the exact area and second moment of the tapered tube at its station, and every
/// element the beam's modulus multiplier at its axial centre.
#[test]
fn the_mesh_follows_the_beam_s_profile_law_ring_by_ring() {
    let p = VaultParams {
        pole_stiffness_bump: 0.3,
        pole_stiffness_bump_width: 0.5,
        pole_stiffness_bump_center: 0.4,
        ..taper()
    };
    let c = continuum(&p);
    let mp = c.tube_mesh();
    assert_eq!(mp.profile, p.tube_profile());
    let mesh = TubeMesh::new(mp);
    let n = mp.n_circ as f64;
    let phi = 2.0 * PI / n;
    for ia in 0..=mp.n_axial {
        let sec = mesh.section_nodes(ia);
        let x0 = mesh.nodes[sec.start];
        let u = x0[0] / mp.length;
        // Outer and inner vertex radii of the ring (first circumferential node: on the y axis).
        let nw = mp.n_wall + 1;
        let (ri, ro) = (mesh.nodes[sec.start][1], mesh.nodes[sec.start + nw - 1][1]);
        let area = 0.5 * n * phi.sin() * (ro * ro - ri * ri);
        let inertia = n * phi.sin() * (2.0 + phi.cos()) / 24.0 * (ro.powi(4) - ri.powi(4));
        let s = p.section_at(1.0, u);
        let r_in = s.r_out - s.wall;
        let a_ex = PI * (s.r_out.powi(2) - r_in.powi(2));
        let i_ex = PI / 4.0 * (s.r_out.powi(4) - r_in.powi(4));
        assert!((area / a_ex - 1.0).abs() < 1e-12, "A at u = {u}");
        assert!((inertia / i_ex - 1.0).abs() < 1e-12, "I at u = {u}");
    }
    let mat = polevault::engine::solid::NeoHooke::from_e_nu(37.5e9, 0.3, 1800.0);
    let sm = SolidModel::new(mesh, mat, [Default::default(); 2]).unwrap();
    let mut raised = 0;
    for (el, me) in sm.elems.iter().zip(&sm.mats) {
        let u = el.nodes.iter().map(|&a| sm.mesh.nodes[a][0]).sum::<f64>() / 8.0 / mp.length;
        let m = p.stiffness_multiplier(u);
        assert!((me.e / (m * mat.e) - 1.0).abs() < 1e-14);
        assert!((me.mu / mat.mu - m).abs() < 1e-15 && (me.kappa / mat.kappa - m).abs() < 1e-15);
        assert_eq!(me.rho, mat.rho);
        raised += usize::from(m > 1.0);
    }
    assert!(raised > 0);
    // The uniform profile is the uniform tube, bit for bit.
    let uni = VaultParams::default();
    let a = TubeMesh::new(continuum(&uni).tube_mesh());
    let b = TubeMesh::new(polevault::engine::solid::TubeMeshParams {
        profile: TubeProfile::UNIFORM,
        ..continuum(&uni).tube_mesh()
    });
    assert_eq!(a.nodes, b.nodes);
    assert!(a.modulus_factor.iter().all(|&m| m == 1.0));
}

/// The refusal is lifted for the taper and the bump (a short vault runs), kept for the rest, naming it.
#[test]
fn a_profiled_continuum_pole_vaults_and_what_it_does_not_take_is_refused_by_name() {
    let p = continuum(&VaultParams {
        pole_stiffness_bump: 0.3,
        pole_stiffness_bump_width: 0.5,
        ..taper()
    });
    let mut v = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
    v.advance(0.02, &mut |_, _| {}).unwrap();
    assert!(v.outputs().tip_y.is_finite() && v.outputs().time > 0.019);
    for (name, q) in [
        (
            "pole.lossFactor",
            VaultParams {
                pole_loss_factor: 0.01,
                ..p.clone()
            },
        ),
        (
            "flexTest.overhang",
            VaultParams {
                flex_test_overhang: 0.2,
                ..p.clone()
            },
        ),
    ] {
        let e = q.validate().unwrap_err().to_string();
        assert!(e.contains(name), "{e}");
    }
}

fn pre_bent(sag: f64) -> VaultParams {
    VaultParams {
        pole_pre_bend: sag,
        ..VaultParams::default()
    }
}

/// The pre-bent tube's reference geometry is its stress-free state: at zero displacement (the vault's
/// initial configuration) every element's internal force and strain energy vanish and the largest von Mises
/// stress is 0; its axis is the beam's half sine with the same sag; its tip lies where the beam's pre-bent tip
/// lies in the vault (the same arc, chord to 0.03 mm), and the vaulter's mass with it (to the tip frame's
/// discretisation on the beam).
#[test]
fn a_pre_bent_continuum_pole_is_stress_free_unloaded_with_its_tip_where_the_beam_s_is() {
    use polevault::engine::solid::{RefFix, SolidFields};
    let sag = 0.12;
    let p = pre_bent(sag);
    let c = continuum(&p);
    let mp = c.tube_mesh();
    let mesh = TubeMesh::new(mp);
    // The axis: the half sine with the sag, to the bend side −y of the tube's own frame.
    let mid = mesh.axis[mp.n_axial / 2];
    assert!((mid[1] + sag).abs() < 1e-12, "{mid:?}");
    let mat =
        polevault::engine::solid::NeoHooke::from_e_nu(p.pole_e, p.pole_poisson, p.pole_density);
    let sm = SolidModel::new(mesh, mat, [RefFix::PIN, RefFix::ROLLER_Y]).unwrap();
    let u = vec![0.0; sm.n_dof];
    let mut ff = vec![1.0; sm.n_dof];
    let mut vals = vec![0.0; sm.nnz()];
    let en = sm
        .assemble(&u, &mut ff, Some(&mut vals), &mut [sm.buffers()])
        .unwrap();
    let f_max = ff.iter().fold(0.0f64, |a, f| a.max(f.abs()));
    let vm = SolidFields::new(&sm)
        .evaluate(&sm, &u)
        .unwrap()
        .max_von_mises;
    println!(
        "pre-bent {sag} m, unloaded: max |f_int| {f_max:.3e} N, strain energy {:.3e} J, max von Mises {vm:.3e} Pa",
        en.strain + en.hourglass
    );
    assert!(f_max < 1e-6 && vm.abs() < 1e-3 && (en.strain + en.hourglass).abs() < 1e-12);
    // Tip and mass in the vault's initial configuration, against the beam.
    let (vb, vc) = (
        Vault::new(p.clone(), ReferenceVault::builtin()).unwrap(),
        Vault::new(c.clone(), ReferenceVault::builtin()).unwrap(),
    );
    let (ob, oc) = (vb.outputs(), vc.outputs());
    let d_tip = (ob.tip_x - oc.tip_x).hypot(ob.tip_y - oc.tip_y);
    let d_mass = (ob.mass_x - oc.mass_x).hypot(ob.mass_y - oc.mass_y);
    let straight = Vault::new(VaultParams::default(), ReferenceVault::builtin()).unwrap();
    let d_straight =
        (ob.tip_x - straight.outputs().tip_x).hypot(ob.tip_y - straight.outputs().tip_y);
    println!(
        "tip: beam ({:.5}, {:.5}) m, continuum ({:.5}, {:.5}) m: {:.4} mm apart (the straight pole's tip is \
         {:.1} mm away); the vaulter's mass {:.4} mm apart",
        ob.tip_x,
        ob.tip_y,
        oc.tip_x,
        oc.tip_y,
        1e3 * d_tip,
        1e3 * d_straight,
        1e3 * d_mass
    );
    // The tips agree to 0.01 mm; the mass to 0.5 mm: the tip frame x2 is the tube's exact axis tangent at the
    // tip, the beam's is its last element's chord (1.4e-4 rad apart at 40 elements), over |rel0| ≈ 0.7 m.
    assert!(d_tip < 1e-5 && d_mass < 5e-4, "{d_tip} {d_mass}");
    assert!(d_straight > 1e-3);
}

#[test]
fn a_pre_bent_continuum_pole_s_flex_number_is_the_pre_bent_beam_s_and_it_vaults() {
    let (ub, uc) = flex_pair(&VaultParams::default());
    let p = pre_bent(0.12);
    let (fb, fc) = flex_pair(&p);
    println!(
        "pre-bent 0.12 m: beam {fb:.4} cm, continuum {fc:.4} cm ({:+.3} %); straight: beam {ub:.4}, continuum {uc:.4}",
        100.0 * (fc / fb - 1.0)
    );
    assert!((fc / fb - 1.0).abs() < 5e-3, "{fc} vs {fb}");
    // The pre-bend changes the flex number (the bend lies along the load).
    assert!((fb / ub - 1.0).abs() > 1e-3);
    let mut v = Vault::new(continuum(&p), ReferenceVault::builtin()).unwrap();
    v.advance(0.02, &mut |_, _| {}).unwrap();
    assert!(v.outputs().tip_y.is_finite() && v.outputs().time > 0.019);
}

/// (h_max, release time, largest |energy residual| / take-off energy) of a whole vault.
fn whole_vault(p: VaultParams) -> (f64, f64, f64) {
    let mut v = Vault::new(p, ReferenceVault::builtin()).unwrap();
    let e0 = v.outputs().e_kin_mass + v.outputs().e_kin_pole;
    let (mut balance, mut k) = (0.0f64, 0);
    while !v.finished() && v.time() < 2.5 {
        k += 1;
        v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        balance = balance.max(v.outputs().e_residual.abs() / e0);
    }
    let o = v.outputs();
    assert!(o.released);
    (o.h_max, o.release_time, balance)
}

/// The tapered, bumped and pre-bent pole of the vault tests.
fn profiled() -> VaultParams {
    VaultParams {
        pole_stiffness_bump: 0.3,
        pole_stiffness_bump_width: 0.5,
        pole_pre_bend: 0.08,
        ..taper()
    }
}

/// The whole reference vault on the profiled pole with a coarse continuum mesh (12 × 1 × 24): the
/// continuum as the beam within the coarse mesh's difference, its energy balance closed.
#[test]
fn a_tapered_bumped_pre_bent_continuum_pole_on_a_coarse_mesh_vaults_as_the_beam() {
    let p = profiled();
    let (hb, rb, bb) = whole_vault(p.clone());
    let coarse = VaultParams {
        pole_n_circ: 12,
        pole_n_wall: 1,
        pole_n_axial: 24,
        ..continuum(&p)
    };
    let (hc, rc, bc) = whole_vault(coarse);
    println!(
        "profiled pole, coarse mesh: h_max beam {hb:.4} m, continuum {hc:.4} m ({:+.1} cm); release \
         {rb:.4} / {rc:.4} s; largest |residual| {:.3} % / {:.3} % of the take-off energy",
        100.0 * (hc - hb),
        100.0 * bb,
        100.0 * bc
    );
    assert!((hc - hb).abs() < 0.15, "{hc} vs {hb}");
    assert!((rc - rb).abs() < 0.02, "{rc} vs {rb}");
    assert!(bc < 5e-3, "{bc}");
}

/// The whole reference vault on a tapered, bumped and pre-bent pole: the continuum as the beam, within the
/// uniform poles' difference (−3.1 cm, `tests/continuum_vault.rs`), and its energy balance closed (heavy,
/// ≈ 40 s).
#[test]
#[ignore = "heavy: runs in .ci/run"]
fn a_tapered_bumped_pre_bent_continuum_pole_vaults_as_the_beam() {
    let p = profiled();
    let (hb, rb, bb) = whole_vault(p.clone());
    let (hc, rc, bc) = whole_vault(continuum(&p));
    println!(
        "profiled pole: h_max beam {hb:.4} m, continuum {hc:.4} m ({:+.1} cm); release {rb:.4} / \
         {rc:.4} s; largest |residual| {:.3} % / {:.3} % of the take-off energy",
        100.0 * (hc - hb),
        100.0 * bb,
        100.0 * bc
    );
    assert!((hc - hb).abs() < 0.05, "{hc} vs {hb}");
    assert!((rc - rb).abs() < 0.01, "{rc} vs {rb}");
    assert!(bc < 5e-3, "{bc}");
}
