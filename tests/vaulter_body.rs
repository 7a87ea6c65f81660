//! Vaulter body model (Table 1, Eq. 1) and reference vault tables (Eq. 4) of Drücker et al. (2018).

use polevault::vault::{
    com, segment_endpoints, segment_positions, total_mass, Posture, ReferenceVault, VaultError,
    SEGMENTS,
};

const BUILTIN: &str = include_str!("../resources/reference_vault.csv");

fn close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol
}

/// Eq. (1) written out by hand, independently of the library: with the segment directions
/// u_i = (cos ψ_i, sin ψ_i), ψ the running sums of θ, every mass centre is a sum of l_j u_j terms, so
/// M x_m = Σ_j c_j u_j with
///   c_A = l_A (m_A/2 + m_B + m_C + m_D + m_E + m_F)   (everything hangs beyond the elbow)
///   c_B = l_B (m_B/2 + m_C + m_D + m_E + m_F)
///   c_C = −l_C m_C / 2                                 (head centre half a head back from the shoulder)
///   c_D = l_D (m_D/2 + m_E + m_F)
///   c_E = l_E (m_E/2 + m_F)
///   c_F = l_F m_F / 2
fn hand_com(deg: [f64; 6]) -> [f64; 2] {
    let m_total = 3.52 + 4.48 + 6.48 + 39.8 + 16.0 + 9.76;
    let c = [
        0.363 * (3.52 / 2.0 + 4.48 + 6.48 + 39.8 + 16.0 + 9.76),
        0.343 * (4.48 / 2.0 + 6.48 + 39.8 + 16.0 + 9.76),
        -0.332 * 6.48 / 2.0,
        0.526 * (39.8 / 2.0 + 16.0 + 9.76),
        0.447 * (16.0 / 2.0 + 9.76),
        0.521 * 9.76 / 2.0,
    ];
    let mut psi = 0.0_f64;
    let (mut x, mut y) = (0.0, 0.0);
    for k in 0..6 {
        psi += deg[k];
        x += c[k] * psi.to_radians().cos();
        y += c[k] * psi.to_radians().sin();
    }
    [x / m_total, y / m_total]
}

/// Keyframe angles and COMs of resources/reference_vault.csv, the COMs computed separately (Python,
/// joint by joint) when the table was built.
const KEYFRAMES: [(&str, [f64; 6], [f64; 2]); 10] = [
    (
        "takeoff",
        [163., 0., 1., 0., 9., -36.],
        [-1.041111, 0.309620],
    ),
    (
        "drive",
        [162., -2., 5., 0., 29., -51.],
        [-1.035227, 0.287883],
    ),
    (
        "swing",
        [160., -9., 21., 0., 55., -45.],
        [-0.995239, 0.241989],
    ),
    (
        "max_bend",
        [158., -11., 33., 0., 75., -44.],
        [-0.935654, 0.194195],
    ),
    (
        "rockback_start",
        [161., -12., 92., 6., 114., -55.],
        [-0.601415, -0.008896],
    ),
    (
        "rockback",
        [192., 0., 147., 7., 70., -57.],
        [-0.292792, -0.126097],
    ),
    (
        "extension",
        [240., -3., 146., 5., 36., -22.],
        [-0.031221, -0.328395],
    ),
    (
        "inversion",
        [284., -33., 148., 0., 18., -7.],
        [0.279440, -0.357551],
    ),
    (
        "pull_turn",
        [313., -36., 117., 0., 20., -10.],
        [0.599687, -0.313001],
    ),
    (
        "release",
        [333., -17., 56., 6., 29., -13.],
        [0.911512, -0.202063],
    ),
];

#[test]
fn table1_segments_and_total_mass() {
    let names: Vec<_> = SEGMENTS.iter().map(|s| s.name).collect();
    assert_eq!(
        names,
        ["forearm", "upper arm", "head", "trunk", "thigh", "shank"]
    );
    let lengths = SEGMENTS.map(|s| s.length);
    let masses = SEGMENTS.map(|s| s.mass);
    assert_eq!(lengths, [0.363, 0.343, 0.332, 0.526, 0.447, 0.521]);
    assert_eq!(masses, [3.52, 4.48, 6.48, 39.8, 16.0, 9.76]);
    assert!((total_mass() - 80.04).abs() < 1e-12, "{}", total_mass());
}

#[test]
fn straight_chain_arms_overhead_com_is_1_09_m_from_hands() {
    let p = Posture::straight_hang();
    let c = com(&p);
    let r = c[0].hypot(c[1]);
    assert!((r - 1.09).abs() <= 1e-3, "|COM| = {r}");
    assert!(c[0] < 0.0 && c[1].abs() < 1e-12, "{c:?}");
    // by hand: mass centres along −x2 at 0.1815, 0.5345, 0.706 − 0.166, 0.706 + 0.263,
    // 1.232 + 0.2235, 1.679 + 0.2605 m from the hands
    let moment: f64 =
        3.52 * 0.1815 + 4.48 * 0.5345 + 6.48 * 0.540 + 39.8 * 0.969 + 16.0 * 1.4555 + 9.76 * 1.9395;
    assert!((moment - 87.31636).abs() < 1e-9);
    assert!((-c[0] - moment / 80.04).abs() < 1e-12, "{c:?}");
    // same, straight along any direction (a rigid rotation of the hang)
    let mut q = p;
    q.theta[0] = 0.3;
    let c = com(&q);
    assert!((c[0].hypot(c[1]) - 87.31636 / 80.04).abs() < 1e-12);
}

#[test]
fn segment_geometry_of_the_straight_hang() {
    let p = Posture::straight_hang();
    let x = segment_positions(&p);
    let expect = [-0.1815, -0.5345, -0.540, -0.969, -1.4555, -1.9395];
    for (i, (xi, e)) in x.iter().zip(expect).enumerate() {
        assert!(close(*xi, [e, 0.0], 1e-12), "segment {i}: {xi:?}");
    }
    let ends = segment_endpoints(&p);
    // head: crown 0.332 m back towards the hands from the shoulder at 0.706 m
    assert!(close(ends[2][0], [-0.374, 0.0], 1e-12));
    assert!(close(ends[2][1], [-0.706, 0.0], 1e-12));
    // ankle at the end of the chain
    assert!(close(ends[5][1], [-2.2, 0.0], 1e-12), "{:?}", ends[5][1]);
    // consecutive segments share joints
    assert_eq!(ends[0][1], ends[1][0]);
    assert_eq!(ends[1][1], ends[2][1]);
    assert_eq!(ends[1][1], ends[3][0]);
    assert_eq!(ends[3][1], ends[4][0]);
    assert_eq!(ends[4][1], ends[5][0]);
}

#[test]
fn bent_posture_matches_hand_computation() {
    // a right angle at the hip: thigh and shank along −y2 from the hip at (−1.232, 0)
    let p = Posture::from_degrees([180., 0., 0., 0., 90., 0.]);
    let c = com(&p);
    let mx =
        3.52 * -0.1815 + 4.48 * -0.5345 + 6.48 * -0.540 + 39.8 * -0.969 + (16.0 + 9.76) * -1.232;
    let my = 16.0 * -0.2235 + 9.76 * -(0.447 + 0.2605);
    assert!(close(c, [mx / 80.04, my / 80.04], 1e-12), "{c:?}");
    assert!(close(c, hand_com([180., 0., 0., 0., 90., 0.]), 1e-12));
}

#[test]
fn builtin_keyframes_have_the_hand_computed_com() {
    let rv = ReferenceVault::builtin();
    assert_eq!(rv.keyframes().len(), KEYFRAMES.len());
    for (k, (name, deg, c_py)) in rv.keyframes().iter().zip(KEYFRAMES) {
        assert_eq!(k.name, name);
        let rad = deg.map(f64::to_radians);
        for (a, b) in k.posture.theta.iter().zip(rad) {
            assert!((a - b).abs() < 1e-12, "{name}: θ {a} vs {b}");
        }
        let hand = hand_com(deg);
        assert!(close(k.com, hand, 1e-12), "{name}: {:?} vs {hand:?}", k.com);
        assert!(close(k.com, c_py, 1e-6), "{name}: {:?} vs {c_py:?}", k.com);
    }
}

#[test]
fn builtin_tables_follow_the_published_phases() {
    let rv = ReferenceVault::builtin();
    let at = rv.angle_table();
    let ht = rv.hrel_table();
    assert_eq!(at.len(), 4);
    assert_eq!(ht.len(), 7);
    assert!((at[0].0 - 30f64.to_radians()).abs() < 1e-12);
    assert!((at[3].0 - 60f64.to_radians()).abs() < 1e-12);
    assert!((ht[0].0 - 0.58).abs() < 1e-12 && (ht[6].0 - 1.22).abs() < 1e-12);
    // continuity at the φ = 60° switch
    assert_eq!(at[3].1, ht[0].1);
    assert_eq!(rv.switch_gap(), 0.0);
    // take-off ≈ 1.1 m below the top hand, on the underside; h_m ≈ 1.3 m with φ0 = 30°, L = 4.2 m
    let t = rv.takeoff_com();
    assert!(t[0] < -1.0 && t[0] > -1.1 && t[1] > 0.0, "{t:?}");
    let (s, c) = (150f64.to_radians().sin(), 150f64.to_radians().cos());
    let h = 2.1 + t[0] * s + t[1] * c;
    assert!((1.2..1.4).contains(&h), "h_m at take-off {h}");
    // max bend 0.8–1.0 m below; release 0.6–1.1 m above
    assert!((-1.0..=-0.8).contains(&at[3].1[0]));
    assert!((0.6..=1.1).contains(&ht[6].1[0]));
    // along-pole COM rises monotonically through the vault, neighbours less than 0.4 m apart
    let all: Vec<[f64; 2]> = rv.keyframes().iter().map(|k| k.com).collect();
    for w in all.windows(2) {
        assert!(w[1][0] > w[0][0], "{w:?}");
        assert!((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) < 0.4, "{w:?}");
    }
    // Default is the built-in vault and the shipped file reads the same
    assert_eq!(ReferenceVault::default(), rv);
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/reference_vault.csv");
    assert_eq!(ReferenceVault::from_file(&path).unwrap(), rv);
}

type Case<'a> = (&'a [(f64, [f64; 2])], &'a dyn Fn(f64) -> [f64; 2]);

#[test]
fn interpolation_at_and_between_keyframes_and_clamping() {
    let rv = ReferenceVault::builtin();
    let by_angle = |x: f64| rv.com_by_angle(x);
    let by_hrel = |x: f64| rv.com_by_hrel(x);
    let cases: [Case; 2] = [(rv.angle_table(), &by_angle), (rv.hrel_table(), &by_hrel)];
    for (table, f) in cases {
        for &(k, c) in table {
            assert!(close(f(k), c, 1e-12), "at {k}");
        }
        for w in table.windows(2) {
            let (k0, a) = w[0];
            let (k1, b) = w[1];
            let k = k0 + 0.25 * (k1 - k0);
            let want = [a[0] + 0.25 * (b[0] - a[0]), a[1] + 0.25 * (b[1] - a[1])];
            assert!(close(f(k), want, 1e-12), "between {k0} and {k1}");
            let mid = f(0.5 * (k0 + k1));
            assert!(close(
                mid,
                [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])],
                1e-12
            ));
        }
        let (first, last) = (table[0], table[table.len() - 1]);
        assert_eq!(f(first.0 - 1.0), first.1);
        assert_eq!(f(-1e300), first.1);
        assert_eq!(f(last.0 + 1.0), last.1);
        assert_eq!(f(f64::INFINITY), last.1);
        assert_eq!(f(f64::NAN), first.1);
    }
    // a worked number: half way from take-off (30°) to drive (40°)
    let c = rv.com_by_angle(35f64.to_radians());
    assert!(close(c, [-1.038169, 0.2987515], 1e-6), "{c:?}");
    // and between rockback (0.77) and extension (0.92) at 0.80: 20 % of the way
    let c = rv.com_by_hrel(0.80);
    let want = [
        -0.292792 + 0.2 * (-0.031221 + 0.292792),
        -0.126097 + 0.2 * (-0.328395 + 0.126097),
    ];
    assert!(close(c, want, 1e-5), "{c:?}");
}

const HEADER: &str =
    "name,phi_deg,hrel,theta1_deg,theta2_deg,theta3_deg,theta4_deg,theta5_deg,theta6_deg";

fn parse_err(body: &str) -> String {
    let text = format!("# comment\n{HEADER}\n{body}");
    match ReferenceVault::parse(&text) {
        Err(VaultError::Reference(m)) => m,
        other => panic!("expected a reference error, got {other:?}"),
    }
}

#[test]
fn minimal_file_parses() {
    let text = format!(
        "{HEADER}\n\n  # blank and comment lines are skipped\na,30,-,180,0,0,0,0,0\r\nb,60,0.5,170,0,0,0,10,-10\nc,,1.2,0,0,0,0,0,0\n"
    );
    let rv = ReferenceVault::parse(&text).unwrap();
    assert_eq!(rv.keyframes().len(), 3);
    assert_eq!(rv.keyframes()[0].hrel, None);
    assert_eq!(rv.keyframes()[2].phi, None);
    assert_eq!(rv.angle_table().len(), 2);
    assert_eq!(rv.hrel_table().len(), 2);
    assert!(close(rv.takeoff_com(), [-87.31636 / 80.04, 0.0], 1e-12));
    assert!(close(rv.hrel_table()[1].1, [87.31636 / 80.04, 0.0], 1e-12));
}

#[test]
fn parse_errors_name_line_and_column() {
    // line numbers count the comment (1) and header (2) lines
    let m = parse_err("a,30,-,180,0,0,0,0,0\nb,abc,-,180,0,0,0,0,0\n");
    assert!(
        m.contains("line 4")
            && m.contains("column 2")
            && m.contains("phi_deg")
            && m.contains("abc"),
        "{m}"
    );

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\nb,40,0.4,180,0,0,0,0\n");
    assert!(
        m.contains("line 4") && m.contains("9") && m.contains("8"),
        "{m}"
    );

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\nb,40,0.4,180,0,0,x,0,0\n");
    assert!(
        m.contains("line 4") && m.contains("column 7") && m.contains("theta4_deg"),
        "{m}"
    );

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\nb,40,0.4,180,0,0,0,inf,0\n");
    assert!(
        m.contains("line 4") && m.contains("column 8") && m.contains("finite"),
        "{m}"
    );

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\nb,30,0.4,180,0,0,0,0,0\n");
    assert!(
        m.contains("line 4") && m.contains("column 2") && m.contains("line 3"),
        "{m}"
    );

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\nb,40,0.2,180,0,0,0,0,0\n");
    assert!(
        m.contains("line 4") && m.contains("column 3") && m.contains("hrel"),
        "{m}"
    );

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\nb,-,-,180,0,0,0,0,0\n");
    assert!(m.contains("line 4") && m.contains("neither"), "{m}");

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\n,40,0.4,180,0,0,0,0,0\n");
    assert!(m.contains("line 4") && m.contains("column 1"), "{m}");

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\nb,-,0.4,180,0,0,0,0,0\n");
    assert!(
        m.contains("phi") && m.contains("at least 2") && m.contains("found 1"),
        "{m}"
    );

    let m = parse_err("a,30,0.3,180,0,0,0,0,0\nb,40,-,180,0,0,0,0,0\n");
    assert!(m.contains("hrel") && m.contains("at least 2"), "{m}");

    // bad header
    let text =
        "# x\nname,phi,hrel,theta1_deg,theta2_deg,theta3_deg,theta4_deg,theta5_deg,theta6_deg\n";
    match ReferenceVault::parse(text) {
        Err(VaultError::Reference(m)) => {
            assert!(
                m.contains("line 2") && m.contains("column 2") && m.contains("phi_deg"),
                "{m}"
            )
        }
        other => panic!("{other:?}"),
    }
    // no header at all
    assert!(matches!(
        ReferenceVault::parse("# only comments\n\n"),
        Err(VaultError::Reference(_))
    ));
    // unreadable file names the path
    let missing = std::path::Path::new("/nonexistent/reference_vault.csv");
    match ReferenceVault::from_file(missing) {
        Err(VaultError::Reference(m)) => {
            assert!(m.contains("/nonexistent/reference_vault.csv"), "{m}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn builtin_text_is_the_shipped_file() {
    assert_eq!(
        ReferenceVault::parse(BUILTIN).unwrap(),
        ReferenceVault::builtin()
    );
}
