mod common;
use common::*;
use polevault::engine::{Dynamics, GenAlpha, Model, NewtonSettings};
const L: f64 = 4.2;
fn tip_at(n: usize, h: f64, t_end: f64, rho: f64) -> [f64; 2] {
    let sec = table2_section(37.5e9);
    let (mut m, nodes) = beam(L, n, &sec);
    m.clamp(nodes[0]);
    let q0 = m.reference_q();
    let mut v0 = vec![0.0; m.n_dof()];
    for (i, &nd) in nodes.iter().enumerate() {
        let s = i as f64 / n as f64;
        v0[Model::node_dof(nd, 1)] = 12.0 * s * s * (3.0 - s) / 2.0;
        v0[Model::node_dof(nd, 2)] = 12.0 * (6.0 * s - 3.0 * s * s) / 2.0 / L;
    }
    let settings = NewtonSettings { tol: 1e-12, max_iter: 30, max_cuts: 4, length_scale: L };
    let mut d = Dynamics::new(&m, 0.0, q0, v0, GenAlpha::new(rho), settings).unwrap();
    let steps = (t_end / h).round() as usize;
    for _ in 0..steps { d.advance(&mut m, h, &mut |_, _, _| {}).unwrap(); }
    let tip = *nodes.last().unwrap();
    [d.state.q[Model::node_dof(tip, 0)], d.state.q[Model::node_dof(tip, 1)]]
}
fn order(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let e1 = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let e2 = ((b[0] - c[0]).powi(2) + (b[1] - c[1]).powi(2)).sqrt();
    (e1 / e2).log2()
}
#[test]
fn scan() {
    for &(n, rho) in &[(4usize, 1.0), (4, 0.9), (8, 0.9)] {
        let hs = [1e-4, 5e-5, 2.5e-5, 1.25e-5, 6.25e-6];
        let r: Vec<_> = hs.iter().map(|&h| tip_at(n, h, 0.1, rho)).collect();
        println!("n {n} rho {rho}: {:.3} {:.3} {:.3}", order(r[0],r[1],r[2]), order(r[1],r[2],r[3]), order(r[2],r[3],r[4]));
        for w in r.windows(2) { println!("   diff {:.3e} {:.3e}", w[0][0]-w[1][0], w[0][1]-w[1][1]); }
    }
}
