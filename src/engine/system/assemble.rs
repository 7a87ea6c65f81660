//! Assembly proper: one pass over the beams (statically dispatched, packed tangent), the elements of other
//! kinds (through the [`Element`] trait), the continuum poles (through their slot maps), the mass matrix and
//! the constraint rows (Jacobian, augmented term ρ_a GᵀG, connector curvature, `λ = 0` rows of inactive
//! constraints) into the residual and, when asked, into the matrix values at the slots laid out by
//! `System::new`.

use super::{
    acc_max, add_aug_terms, AssemblyInfo, Coefficients, GroupSlots, Parts, Solver, System,
};
use crate::engine::continuum::ContinuumPole;
use crate::engine::element::Element;
use crate::engine::error::ElementError;
use crate::engine::model::Model;
use crate::engine::CorotBeam;

/// What one element pass adds: the residual at `q` and, if `matrix`, the tangent with weight `c_k`.
#[derive(Clone, Copy)]
struct Pass<'q> {
    q: &'q [f64],
    c_k: f64,
    matrix: bool,
}

impl System {
    /// Adds `weight ·` the n × n block `kk` (row-major, n the element's dof count) on the dofs of element `e`
    /// (beams first, as assembled) to the matrix: the tangent of forces that are not the elements' own
    /// (damping, see `damping.rs`).
    pub(crate) fn add_element_block(&mut self, e: usize, kk: &[f64], weight: f64) {
        let nd = self.el_dof_off[e + 1] - self.el_dof_off[e];
        let vals = self.ldlt.values_mut();
        let s = &self.el_slots[self.el_slot_off[e]..self.el_slot_off[e + 1]];
        let mut k = 0;
        for a in 0..nd {
            for &v in &kk[a * nd + a..(a + 1) * nd] {
                vals[s[k]] += weight * v;
                k += 1;
            }
        }
    }

    /// Adds the beams (elements 0..) to the residual and, if `matrix`, to the matrix with weight `c_k`: what
    /// [`assemble_elements`](Self::assemble_elements) does for them, the same sums in the same order, with the
    /// packed tangent and the slots as arrays; accumulates into `info`.
    #[inline]
    fn assemble_beams(&mut self, beams: &[CorotBeam], pass: Pass, info: &mut AssemblyInfo) {
        let Pass { q, c_k, matrix } = pass;
        // The values only with the matrix: a residual alone leaves the factorisation valid.
        let mut vals = if matrix {
            Some(self.ldlt.values_mut())
        } else {
            None
        };
        for ((el, d), s) in beams.iter().zip(&self.beam_dofs).zip(&self.beam_slots) {
            // (element by element: `map` here became a call whose stored result was reloaded as vectors)
            let qe = [q[d[0]], q[d[1]], q[d[2]], q[d[3]], q[d[4]], q[d[5]]];
            let ev = if let Some(vals) = vals.as_deref_mut() {
                let mut kp = [0.0; 21];
                let ev = el.jacobian_packed(&qe, &mut kp);
                for (&sl, &v) in s.iter().zip(&kp) {
                    vals[sl] += c_k * v;
                }
                ev
            } else {
                el.calc_f_int(&qe)
            };
            // The element's largest |f| first, then the running maximum: the same maximum, a short chain.
            let mut f_max = 0.0;
            for (&i, &f) in d.iter().zip(&ev.ff_int) {
                self.rr[i] += f;
                f_max = acc_max(f_max, f.abs());
            }
            info.f_int_max = acc_max(info.f_int_max, f_max);
            info.strain_energy += ev.energy;
            info.max_bending_strain =
                acc_max(info.max_bending_strain, el.max_bending_strain(&ev.f_l));
        }
    }

    /// Adds the elements `els` (numbered from `*e` on) to the residual and, if `matrix`, to the matrix with
    /// weight `c_k`; accumulates energy, strain and max |f_int| into `info`.
    #[inline]
    fn assemble_elements<'a, E: Element + ?Sized + 'a>(
        &mut self,
        els: impl Iterator<Item = &'a E>,
        e: &mut usize,
        pass: Pass,
        info: &mut AssemblyInfo,
    ) {
        let Pass { q, c_k, matrix } = pass;
        for el in els {
            let d = &self.el_dofs[self.el_dof_off[*e]..self.el_dof_off[*e + 1]];
            let nd = d.len();
            let qe = &mut self.qe[..nd];
            for (x, &i) in qe.iter_mut().zip(d) {
                *x = q[i];
            }
            let ff = &mut self.ff_el[..nd];
            let ev = if matrix {
                let kk = &mut self.kk_el[..nd * nd];
                let ev = el.calc_jacobian(qe, kk, ff);
                let vals = self.ldlt.values_mut();
                let s = &self.el_slots[self.el_slot_off[*e]..self.el_slot_off[*e + 1]];
                let mut k = 0;
                for a in 0..nd {
                    for &v in &kk[a * nd + a..(a + 1) * nd] {
                        vals[s[k]] += c_k * v;
                        k += 1;
                    }
                }
                ev
            } else {
                el.calc_f_int(qe, ff)
            };
            for (&i, &f) in d.iter().zip(ff.iter()) {
                self.rr[i] += f;
                info.f_int_max = acc_max(info.f_int_max, f.abs());
            }
            info.strain_energy += ev.energy;
            info.max_bending_strain = acc_max(info.max_bending_strain, ev.max_strain);
            *e += 1;
        }
    }

    /// Assembles the residual `rr = [f_int + Gᵀλ − f_grav − load·f_dead; g]` (unscaled, without inertia), the
    /// constraint forces `ff_con = Gᵀλ`, the augmented right-hand side `rr_aug = −ρ_a Gᵀ g` and, with
    /// [`Parts::ResidualAndMatrix`], the matrix `c_m M + c_k (K + H) + ρ_a GᵀG` with the constraint blocks.
    pub fn assemble(
        &mut self,
        model: &Model,
        q: &[f64],
        lam: &[f64],
        coef: &Coefficients,
        parts: Parts,
    ) -> Result<AssemblyInfo, ElementError> {
        let matrix = parts == Parts::ResidualAndMatrix;
        let Coefficients {
            load,
            mass: c_m,
            stiffness: c_k,
        } = *coef;
        let rho_a = self.augmentation(coef);
        let n_dof = self.n_dof;
        let mut info = AssemblyInfo::default();
        if matrix {
            self.ldlt.clear();
        }
        for i in 0..n_dof {
            self.rr[i] = -self.ff_grav[i] - load * self.ff_dead[i];
        }
        // The beams statically dispatched (inlined), the other kinds through the trait object.
        let pass = Pass { q, c_k, matrix };
        self.assemble_beams(&model.elements, pass, &mut info);
        let mut e = model.elements.len();
        self.assemble_elements(model.other_elements(), &mut e, pass, &mut info);
        for (p, g) in model.continuum_poles().iter().zip(self.groups.iter_mut()) {
            g.assemble(p, &mut self.ldlt, &mut self.rr, pass, &mut info)?;
        }
        if matrix && c_m != 0.0 {
            let vals = self.ldlt.values_mut();
            for (&sl, &m) in self.mm_slots.iter().zip(&self.mm_vals) {
                vals[sl] += c_m * m;
            }
        }
        self.ff_con.iter_mut().for_each(|v| *v = 0.0);
        self.rr_aug.iter_mut().for_each(|v| *v = 0.0);
        let mut g = [0.0; 2];
        let mut lag_diag = 0;
        let mut aug = 0;
        for (k, c) in model.constraints.iter().enumerate() {
            let off = self.lag_offsets[k];
            let neq = c.n_eq();
            let jo = self.jac_offsets[k];
            if c.is_active() {
                let nj = c.n_jac();
                c.eval(q, &mut g, &mut self.jac[jo..jo + nj]);
                for p in 0..nj {
                    let (eq, dof) = self.jac_pat[jo + p];
                    let jv = self.jac[jo + p];
                    self.ff_con[dof] += jv * lam[off + eq];
                    if matrix {
                        let s = self.jac_slots[jo + p];
                        self.ldlt.values_mut()[s] += jv;
                    }
                }
                for eq in 0..neq {
                    self.rr[n_dof + off + eq] = g[eq];
                }
                // ρ_a Gᵀ G into the matrix, ρ_a Gᵀ (−g) into the augmented right-hand side.
                let (pat, jac) = (&self.jac_pat[jo..jo + nj], &self.jac[jo..jo + nj]);
                add_aug_terms(pat, jac, rho_a, |eq| -g[eq], &mut self.rr_aug);
                if matrix {
                    let vals = self.ldlt.values_mut();
                    for p in 0..nj {
                        for q2 in p..nj {
                            if pat[q2].0 == pat[p].0 {
                                vals[self.aug_slots[aug]] += rho_a * jac[p] * jac[q2];
                                aug += 1;
                            }
                        }
                    }
                    if let Some(s) = self.hess_slots[k] {
                        let lk = &lam[off..off + neq];
                        c.hessian(q, lk, |_, _, v| vals[s] += c_k * v);
                    }
                }
            } else {
                if matrix {
                    let nj = c.n_jac();
                    for p in 0..nj {
                        for q2 in p..nj {
                            if self.jac_pat[jo + q2].0 == self.jac_pat[jo + p].0 {
                                aug += 1;
                            }
                        }
                    }
                }
                for eq in 0..neq {
                    // λ = 0 row: residual λ itself, with the multiplier scaled like Δλ' = c_k Δλ.
                    self.rr[n_dof + off + eq] = c_k * lam[off + eq];
                    if matrix {
                        let s = self.lag_diag_slots[lag_diag + eq];
                        self.ldlt.values_mut()[s] += 1.0;
                    }
                }
            }
            lag_diag += neq;
        }
        for i in 0..n_dof {
            self.rr[i] += self.ff_con[i];
        }
        Ok(info)
    }
}

impl GroupSlots {
    /// Adds the internal force of continuum pole `p` (whose slot map this is) to `rr` and (if `matrix`) c_k
    /// times its tangent to the solver's values: gather its local unknowns, assemble the solid, rotate the
    /// reference rows into the global frame, scatter through the slot map.
    fn assemble(
        &mut self,
        p: &ContinuumPole,
        solver: &mut Solver,
        rr: &mut [f64],
        pass: Pass,
        info: &mut AssemblyInfo,
    ) -> Result<(), ElementError> {
        let Pass { q, c_k, matrix } = pass;
        let g = self;
        let s = &mut g.scratch;
        p.gather(q, &mut s.u);
        let vals = if matrix { Some(&mut s.vals[..]) } else { None };
        let en = p
            .solid()
            .assemble(&s.u, &mut s.ff, vals, &mut s.bufs)
            .map_err(|_| ElementError::Inverted)?;
        p.force_to_global(&mut s.ff);
        for (&d, &f) in p.global_dofs().iter().zip(&s.ff) {
            rr[d] += f;
            info.f_int_max = acc_max(info.f_int_max, f.abs());
        }
        info.strain_energy += en.strain + en.hourglass;
        info.artificial_energy += en.hourglass;
        if matrix {
            p.tangent_to_global(&mut s.vals);
            let out = solver.values_mut();
            for (&sl, &v) in g.slots.iter().zip(&s.vals) {
                out[sl] += c_k * v;
            }
        }
        Ok(())
    }
}
