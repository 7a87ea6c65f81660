//! Benchmark of `engine::linsolve::SparseLdlt` on the pole's saddle-point pattern:
//! a 2-D frame of `n_el` elements (3 dofs per node, node-by-node numbering → band), 2 point-mass dofs,
//! 2 pin multipliers (node 0: u, w) and 3 connector multipliers (tip node ↔ mass), in that order.
//! Run with `cargo bench --bench linsolve`.

use std::hint::black_box;
use std::time::Instant;

use polevault::engine::SparseLdlt;

mod common;
use common::allocations;

struct Problem {
    n: usize,
    nd: usize,
    tip: usize,
    mass: usize,
    lam: usize,
    n_el: usize,
}

impl Problem {
    fn new(n_el: usize) -> Self {
        let nd = 3 * (n_el + 1);
        let mass = nd;
        let lam = nd + 2;
        Problem {
            n: lam + 5,
            nd,
            tip: 3 * n_el,
            mass,
            lam,
            n_el,
        }
    }

    fn pattern(&self) -> Vec<(usize, usize)> {
        let mut p = Vec::new();
        for e in 0..self.n_el {
            for a in 0..6 {
                for b in 0..6 {
                    p.push((3 * e + a, 3 * e + b));
                }
            }
        }
        p.push((self.mass, self.mass + 1));
        for r in 0..2 {
            p.push((r, self.lam + r)); // pin: node 0 u, w
        }
        for r in 0..3 {
            for a in 0..3 {
                p.push((self.tip + a, self.lam + 2 + r)); // connector: tip node
            }
            for a in 0..2 {
                p.push((self.mass + a, self.lam + 2 + r)); // ... and point mass
            }
        }
        p
    }

    /// Assemble a generalized-α-like effective stiffness (frame element + lumped mass / (β h²)) and the
    /// constraint rows; `t` perturbs the values like a changing configuration.
    fn assemble(&self, s: &mut SparseLdlt, t: f64) {
        s.clear();
        let (ea, ei, len) = (2.0e6, 450.0, 5.0 / self.n_el as f64);
        let m_node = 2.0 * len / 2.0;
        let c = 1.0 / (0.25 * 1e-3 * 1e-3);
        for e in 0..self.n_el {
            let phi = 0.3 * (t + e as f64 * 0.05).sin();
            let (cs, sn) = (phi.cos(), phi.sin());
            let (a, b) = (ea / len, ei / (len * len * len));
            // local frame stiffness [u1 w1 th1 u2 w2 th2]
            let l = len;
            let kl = [
                [a, 0., 0., -a, 0., 0.],
                [0., 12. * b, 6. * b * l, 0., -12. * b, 6. * b * l],
                [
                    0.,
                    6. * b * l,
                    4. * b * l * l,
                    0.,
                    -6. * b * l,
                    2. * b * l * l,
                ],
                [-a, 0., 0., a, 0., 0.],
                [0., -12. * b, -6. * b * l, 0., 12. * b, -6. * b * l],
                [
                    0.,
                    6. * b * l,
                    2. * b * l * l,
                    0.,
                    -6. * b * l,
                    4. * b * l * l,
                ],
            ];
            let mut r = [[0.0; 6]; 6];
            for k in 0..2 {
                r[3 * k][3 * k] = cs;
                r[3 * k][3 * k + 1] = sn;
                r[3 * k + 1][3 * k] = -sn;
                r[3 * k + 1][3 * k + 1] = cs;
                r[3 * k + 2][3 * k + 2] = 1.0;
            }
            // kg = rᵀ kl r
            for i in 0..6 {
                for j in 0..6 {
                    let mut v = 0.0;
                    for p in 0..6 {
                        for q in 0..6 {
                            v += r[p][i] * kl[p][q] * r[q][j];
                        }
                    }
                    if i <= j {
                        s.add(3 * e + i, 3 * e + j, v);
                    }
                }
            }
        }
        for d in 0..self.nd {
            let rot = d % 3 == 2;
            s.add(d, d, c * m_node * if rot { 1e-4 } else { 1.0 });
        }
        s.add(self.mass, self.mass, c * 70.0);
        s.add(self.mass + 1, self.mass + 1, c * 70.0);
        s.add(self.mass, self.mass + 1, 1e3 * t.cos());
        s.add(0, self.lam, 1.0);
        s.add(1, self.lam + 1, 1.0);
        for r in 0..3 {
            let row = self.lam + 2 + r;
            let ang = t + r as f64;
            s.add(self.tip, row, ang.cos());
            s.add(self.tip + 1, row, ang.sin());
            s.add(self.tip + 2, row, 0.1 * r as f64);
            s.add(self.mass, row, -ang.cos() + 0.2 * r as f64);
            s.add(self.mass + 1, row, -ang.sin() + 0.1);
        }
    }
}

fn main() {
    println!("SparseLdlt factorize + solve (faer 0.24 simplicial LDLᵀ, identity ordering)");
    println!(
        "{:>6} {:>5} {:>8} {:>9} {:>13} {:>11} {:>11} {:>9} {:>7}",
        "n_el",
        "n",
        "nnz(A)",
        "nnz(L)",
        "fact+solve µs",
        "factor µs",
        "solve µs",
        "resid",
        "allocs"
    );
    for n_el in [20usize, 40, 80] {
        let p = Problem::new(n_el);
        let mut s = SparseLdlt::new(p.n, &p.pattern()).unwrap();
        p.assemble(&mut s, 0.1);
        let b: Vec<f64> = (0..p.n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let mut x = b.clone();
        s.factorize().unwrap();
        s.solve_in_place(&mut x);
        let mut y = vec![0.0; p.n];
        s.mul_vec(&x, &mut y);
        let res = y
            .iter()
            .zip(&b)
            .map(|(y, b)| (y - b).powi(2))
            .sum::<f64>()
            .sqrt()
            / b.iter().map(|b| b * b).sum::<f64>().sqrt();

        // values change between factorisations, as in a Newton loop (assembly not timed)
        let reps = 20_000;
        let a0 = allocations();
        let mut t_total = 0.0;
        let mut t_fact = 0.0;
        for k in 0..reps {
            if k % 100 == 0 {
                p.assemble(&mut s, 0.1 + k as f64 * 1e-4);
            }
            x.copy_from_slice(&b);
            let t0 = Instant::now();
            s.factorize().unwrap();
            let t1 = Instant::now();
            s.solve_in_place(black_box(&mut x));
            let t2 = Instant::now();
            t_total += (t2 - t0).as_secs_f64();
            t_fact += (t1 - t0).as_secs_f64();
        }
        // allocations in the timed part only: assembly does not allocate either
        let allocs = allocations() - a0;
        let us = |t: f64| 1e6 * t / reps as f64;
        println!(
            "{:>6} {:>5} {:>8} {:>9} {:>13.2} {:>11.2} {:>11.2} {:>9.1e} {:>7}",
            n_el,
            p.n,
            s.nnz(),
            s.nnz_factor(),
            us(t_total),
            us(t_fact),
            us(t_total - t_fact),
            res,
            allocs
        );
    }
}
