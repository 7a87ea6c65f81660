//! Shared builders for the engine tests.
#![allow(dead_code)]

pub mod timing;

use polevault::engine::solid::TubeMeshParams;
use polevault::engine::{
    ContinuumMaterial, ContinuumPole, Model, NewtonSettings, PoleNodes, Statics, TubeSection,
};
use std::sync::Arc;

/// The pole of Table 2 (Drücker et al. 2018) with Young's modulus `e`.
pub fn table2_section(e: f64) -> TubeSection {
    TubeSection {
        r_out: 0.021,
        wall: 0.0025,
        e,
        nu: 0.285,
        rho: 1887.5,
    }
}

/// A horizontal beam along +x of length `l` with `n` elements, no gravity.
pub fn beam(l: f64, n: usize, sec: &TubeSection) -> (Model, Vec<usize>) {
    let mut m = Model::new(0.0);
    let nodes = m.add_beam([0.0, 0.0], [l, 0.0], n, sec);
    (m, nodes)
}

/// Solves statically in `steps` equal load increments up to `load`.
pub fn solve_incremental(
    model: &Model,
    load: f64,
    steps: usize,
    length: f64,
) -> (Vec<f64>, Vec<f64>) {
    let settings = NewtonSettings {
        tol: 1e-10,
        max_iter: 40,
        max_cuts: 0,
        length_scale: length,
    };
    let mut st = Statics::new(model, settings).unwrap();
    let mut q = model.reference_q();
    let mut lam = vec![0.0; model.n_lagrange()];
    for k in 1..=steps {
        st.solve(model, &mut q, &mut lam, load * k as f64 / steps as f64)
            .unwrap();
    }
    (q, lam)
}

/// The continuum material of the section `sec`.
pub fn continuum_material(sec: &TubeSection) -> ContinuumMaterial {
    ContinuumMaterial {
        e: sec.e,
        nu: sec.nu,
        rho: sec.rho,
    }
}

/// The paper's tube mesh with length `l`.
pub fn paper_mesh(l: f64) -> TubeMeshParams {
    TubeMeshParams {
        length: l,
        ..TubeMeshParams::paper()
    }
}

/// The paper's continuum tube of length `l` with the material of `sec`, along +x from the origin, no
/// gravity, its base node pinned: the model, its reference nodes and a copy of the pole.
pub fn pinned_continuum_pole(sec: &TubeSection, l: f64) -> (Model, PoleNodes, Arc<ContinuumPole>) {
    let (mut m, pn) =
        Model::continuum_pole(0.0, paper_mesh(l), continuum_material(sec), [0.0, 0.0], 0.0)
            .unwrap();
    m.pin(pn.base);
    let pole = m.continuum_poles()[pn.pole].clone();
    (m, pn, pole)
}
