//! The hexahedron alone: consistent tangent and force against finite differences, objectivity, and the
//! patch test on a distorted mesh.
//!
//! `cargo test --release --test solid_element -- --nocapture`

// Numeric kernels index several arrays with one loop variable.
#![allow(clippy::needless_range_loop)]

use polevault::engine::solid::{Hex8, Hex8Eval, NeoHooke};

/// SplitMix64 — deterministic randomness without a dependency.
struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 * 2.0 - 1.0
    }
}

const XI: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

fn mat() -> NeoHooke {
    NeoHooke::from_e_nu(37.5e9, 0.285, 1887.5)
}

/// A distorted brick with edge lengths (a, b, c), corners moved by `dist` of the edge.
fn distorted(rng: &mut Rng, abc: [f64; 3], dist: f64) -> [[f64; 3]; 8] {
    let mut xx = [[0.0; 3]; 8];
    for a in 0..8 {
        for i in 0..3 {
            xx[a][i] = 0.5 * abc[i] * XI[a][i] + dist * abc[i] * rng.f();
        }
    }
    xx
}

/// Displacements x − X.
fn disp(x: &[[f64; 3]; 8], xx: &[[f64; 3]; 8]) -> [[f64; 3]; 8] {
    let mut u = [[0.0; 3]; 8];
    for a in 0..8 {
        for i in 0..3 {
            u[a][i] = x[a][i] - xx[a][i];
        }
    }
    u
}

fn rot(ax: [f64; 3], ang: f64) -> [[f64; 3]; 3] {
    let n = (ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]).sqrt();
    let k = [ax[0] / n, ax[1] / n, ax[2] / n];
    let (s, c) = ang.sin_cos();
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (1.0 - c) * k[i] * k[j] + if i == j { c } else { 0.0 };
        }
    }
    r[0][1] -= s * k[2];
    r[0][2] += s * k[1];
    r[1][0] += s * k[2];
    r[1][2] -= s * k[0];
    r[2][0] -= s * k[1];
    r[2][1] += s * k[0];
    r
}

/// Deformed configuration: rotation × (X + random displacement of relative size `eps`) + shift.
fn deformed(rng: &mut Rng, xx: &[[f64; 3]; 8], eps: f64, r: [[f64; 3]; 3]) -> [[f64; 3]; 8] {
    let mut x = [[0.0; 3]; 8];
    for a in 0..8 {
        let y: Vec<f64> = (0..3)
            .map(|i| xx[a][i] * (1.0 + eps * rng.f()) + eps * 0.01 * rng.f())
            .collect();
        for i in 0..3 {
            x[a][i] = 0.3 + (0..3).map(|j| r[i][j] * y[j]).sum::<f64>();
        }
    }
    x
}

#[test]
fn tangent_matches_finite_differences() {
    let m = mat();
    let mut rng = Rng(42);
    let mut worst: f64 = 0.0;
    let mut worst_f: f64 = 0.0;
    for case in 0..6 {
        let abc = [
            [0.0025, 0.008, 0.07],
            [0.01, 0.01, 0.01],
            [0.003, 0.02, 0.01],
        ][case % 3];
        let xx = distorted(&mut rng, abc, 0.08);
        let el = Hex8::new([0; 8], &xx, &m).unwrap();
        let eps = [0.01, 0.05][case / 3];
        let x = disp(
            &deformed(&mut rng, &xx, eps, rot([1.0, 2.0, -0.5], 0.3 + case as f64)),
            &xx,
        );
        let mut ev = Hex8Eval::default();
        el.eval(&x, &m, true, &mut ev).unwrap();
        let kmax = ev.kk.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
        let mut e_fd = Hex8Eval::default();
        let mut err: f64 = 0.0;
        let mut err_f: f64 = 0.0;
        let fmax = ev.ff.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
        for q in 0..24 {
            let (a, i) = (q / 3, q % 3);
            let h = 1e-6 * abc[i];
            let mut xp = x;
            xp[a][i] += h;
            el.eval(&xp, &m, false, &mut e_fd).unwrap();
            let (fp, wp) = (e_fd.ff, e_fd.w_strain + e_fd.w_hg);
            let mut xm = x;
            xm[a][i] -= h;
            el.eval(&xm, &m, false, &mut e_fd).unwrap();
            let (fm, wm) = (e_fd.ff, e_fd.w_strain + e_fd.w_hg);
            for p in 0..24 {
                let fd = (fp[p] - fm[p]) / (2.0 * h);
                err = err.max((fd - ev.kk[p * 24 + q]).abs() / kmax);
            }
            // force = gradient of the energy
            err_f = err_f.max(((wp - wm) / (2.0 * h) - ev.ff[q]).abs() / fmax);
        }
        // symmetry
        for p in 0..24 {
            for q in 0..24 {
                assert!((ev.kk[p * 24 + q] - ev.kk[q * 24 + p]).abs() <= 1e-12 * kmax);
            }
        }
        println!(
            "case {case}: strain {eps}, W_strain {:.3e} J, W_hg {:.3e} J, |K − K_fd|max/|K|max = {err:.2e}, \
             |f − dW/dx|max/|f|max = {err_f:.2e}",
            ev.w_strain, ev.w_hg
        );
        worst = worst.max(err);
        worst_f = worst_f.max(err_f);
    }
    assert!(worst < 1e-6, "tangent vs FD: {worst:e}");
    assert!(worst_f < 1e-6, "force vs dW/dx: {worst_f:e}");
}

#[test]
fn rigid_motion_is_stress_free_and_objective() {
    let m = mat();
    let mut rng = Rng(7);
    let xx = distorted(&mut rng, [0.003, 0.01, 0.05], 0.1);
    let el = Hex8::new([0; 8], &xx, &m).unwrap();
    let mut ev = Hex8Eval::default();
    // pure rigid rotation by 1.2 rad
    let r = rot([0.2, -0.4, 1.0], 1.2);
    let mut x = [[0.0; 3]; 8];
    for a in 0..8 {
        for i in 0..3 {
            x[a][i] = 1.0 + (0..3).map(|j| r[i][j] * xx[a][j]).sum::<f64>();
        }
    }
    el.eval(&disp(&x, &xx), &m, false, &mut ev).unwrap();
    let fmax = ev.ff.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    assert!(fmax < 1e-3, "rigid rotation force {fmax}");
    // round-off of μ/2 (J^(-2/3) I₁ − 3) at E = 37.5 GPa: ~μ·1e-16·V
    println!(
        "rigid rotation: max |f| = {fmax:.1e} N, W = {:.1e} J, W_hg = {:.1e} J",
        ev.w_strain, ev.w_hg
    );
    assert!(ev.w_strain.abs() < 1e-9 && ev.w_hg.abs() < 1e-12);
    // deformed state, then the same state rotated: same energies, rotated forces
    let x1 = deformed(&mut rng, &xx, 0.02, rot([1.0, 0.0, 0.0], 0.0));
    let mut e1 = Hex8Eval::default();
    el.eval(&disp(&x1, &xx), &m, false, &mut e1).unwrap();
    let mut x2 = [[0.0; 3]; 8];
    for a in 0..8 {
        for i in 0..3 {
            x2[a][i] = (0..3).map(|j| r[i][j] * x1[a][j]).sum::<f64>();
        }
    }
    let mut e2 = Hex8Eval::default();
    el.eval(&disp(&x2, &xx), &m, false, &mut e2).unwrap();
    assert!((e1.w_strain - e2.w_strain).abs() <= 1e-10 * e1.w_strain);
    assert!((e1.w_hg - e2.w_hg).abs() <= 1e-10 * e1.w_hg.max(1e-300));
    let fmax = e1.ff.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    for a in 0..8 {
        for i in 0..3 {
            let rf: f64 = (0..3).map(|j| r[i][j] * e1.ff[3 * a + j]).sum();
            assert!((rf - e2.ff[3 * a + i]).abs() <= 1e-9 * fmax);
        }
    }
}

/// Patch test: a 3×3×3-element block with every interior node moved at random (distorted hexahedra), any
/// homogeneous deformation x = A X + c (here finite: 3 % stretch, shear and a rotation) gives zero force at the
/// interior nodes, the exact uniform stress in every element and zero hourglass energy.
#[test]
fn patch_test_distorted_mesh() {
    let m = mat();
    let mut rng = Rng(3);
    let n = 4; // nodes per direction
    let h = [0.004, 0.01, 0.02];
    let id = |i: usize, j: usize, k: usize| (k * n + j) * n + i;
    let mut xx = vec![[0.0; 3]; n * n * n];
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let mut p = [i as f64 * h[0], j as f64 * h[1], k as f64 * h[2]];
                let interior =
                    (1..n - 1).contains(&i) && (1..n - 1).contains(&j) && (1..n - 1).contains(&k);
                if interior {
                    for d in 0..3 {
                        p[d] += 0.25 * h[d] * rng.f();
                    }
                }
                xx[id(i, j, k)] = p;
            }
        }
    }
    let mut elems = Vec::new();
    for k in 0..n - 1 {
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let nodes = [
                    id(i, j, k),
                    id(i + 1, j, k),
                    id(i + 1, j + 1, k),
                    id(i, j + 1, k),
                    id(i, j, k + 1),
                    id(i + 1, j, k + 1),
                    id(i + 1, j + 1, k + 1),
                    id(i, j + 1, k + 1),
                ];
                let mut ex = [[0.0; 3]; 8];
                for a in 0..8 {
                    ex[a] = xx[nodes[a]];
                }
                elems.push(Hex8::new(nodes, &ex, &m).unwrap());
            }
        }
    }
    let r = rot([0.3, 0.1, 1.0], 0.7);
    let s = [[1.03, 0.01, 0.02], [0.0, 0.98, 0.015], [0.005, 0.0, 1.01]];
    let mut aa = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            aa[i][j] = (0..3).map(|k| r[i][k] * s[k][j]).sum();
        }
    }
    let x: Vec<[f64; 3]> = xx
        .iter()
        .map(|p| {
            let mut y = [0.1, -0.2, 0.05];
            for i in 0..3 {
                for j in 0..3 {
                    y[i] += aa[i][j] * p[j];
                }
            }
            y
        })
        .collect();
    let mut f = vec![[0.0; 3]; xx.len()];
    let mut ev = Hex8Eval::default();
    let (mut w, mut whg, mut vol) = (0.0, 0.0, 0.0);
    let mut fscale: f64 = 0.0;
    for el in &elems {
        let mut ex = [[0.0; 3]; 8];
        for a in 0..8 {
            for i in 0..3 {
                ex[a][i] = x[el.nodes[a]][i] - xx[el.nodes[a]][i];
            }
        }
        el.eval(&ex, &m, false, &mut ev).unwrap();
        for a in 0..8 {
            for i in 0..3 {
                f[el.nodes[a]][i] += ev.ff[3 * a + i];
                fscale = fscale.max(ev.ff[3 * a + i].abs());
            }
        }
        w += ev.w_strain;
        whg += ev.w_hg;
        vol += el.vol;
    }
    let mut worst: f64 = 0.0;
    for k in 1..n - 1 {
        for j in 1..n - 1 {
            for i in 1..n - 1 {
                for d in 0..3 {
                    worst = worst.max(f[id(i, j, k)][d].abs() / fscale);
                }
            }
        }
    }
    // energy of the homogeneous state
    let mut cc = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            cc[i][j] = (0..3).map(|k| aa[k][i] * aa[k][j]).sum();
        }
    }
    let psi = m.response(&cc).unwrap().psi;
    println!("patch test: interior force / max element force = {worst:.2e}, W = {w:.6e} vs V Ψ(A) = {:.6e}, W_hg = {whg:.1e}", vol * psi);
    assert!(
        worst < 1e-10,
        "interior nodes not in equilibrium: {worst:e}"
    );
    assert!((w - vol * psi).abs() < 1e-10 * w);
    assert!(whg < 1e-20 * w.max(1.0));
    assert!((vol - 27.0 * h[0] * h[1] * h[2]).abs() < 1e-12 * vol);
}
