//! The sealed problem's residual and bordered tangent ([`super::chamber`]'s module doc), built
//! on the structure's own sparsity pattern: each column of the structure's tangent is copied as
//! it is, with one border entry per chamber whose surface holds that unknown appended below,
//! and one border column per chamber appended on the right; the gas's load stiffness −p ∂²V/∂u²
//! is added into the copied entries. Where each entry goes is worked out once per pattern of
//! the structure's tangent (cached); an evaluation then copies the structure's values,
//! computes the cells' load and stiffness in parallel and adds them at known places: no triplets
//! are sorted. A load-stiffness entry outside the structure's pattern (a chamber over cells that
//! no part stiffens) sends the whole matrix through triplets instead.
use super::chamber::{ChamberError, Sealed};
use super::pattern::{cell_dofs, Cells, Layout, NOWHERE};
use crate::membrane::pressure::{axisym_load_and_stiffness, triangle_load_and_stiffness};
use crate::scalar::Float;
use crate::solve::symmetry::symmetric_values;
use crate::solve::{Equilibrium, Evaluation};
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

impl<F: Float> Equilibrium<F> for Sealed<F> {
    type Error = ChamberError;
    fn n(&self) -> usize {
        self.problem.n() + self.chambers.len()
    }

    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, ChamberError> {
        let n = self.problem.n();
        let m = self.chambers.len();
        if u.len() != n + m {
            return Err(ChamberError::Unknowns {
                expected: n + m,
                got: u.len(),
            });
        }
        let (us, pis) = u.split_at(n);
        let ev = self.problem.evaluate(us, lambda)?;
        let x = self.problem.positions(us, lambda);
        let equation = &self.problem.dofs().equation;
        let layout = self.layout.get((n, ev.tangent.row_idx().len()), || {
            let cells: Vec<&Cells> = self.chambers.iter().map(|c| &c.cells).collect();
            Layout::new(equation, &cells, ev.tangent.symbolic())
        });
        // the structure's values in place, the border zero
        let k = ev.tangent.as_ref();
        let (cp, kv) = (k.col_ptr(), k.val());
        let mut vals = vec![F::zero(); layout.symbolic.row_idx().len()];
        for j in 0..n {
            let start = layout.col_ptr[j];
            vals[start..start + layout.structural[j]].copy_from_slice(&kv[cp[j]..cp[j + 1]]);
        }
        let mut extra = Vec::new();
        let mut residual = ev.residual;
        let mut load = ev.load;
        let mut roundoff = ev.roundoff;
        // the rate ẋ = ∂x/∂λ of each global dof that a prescribed displacement ramps with λ
        let fixed = &self.problem.dofs().fixed;
        let ramp: Option<Vec<F>> = fixed.iter().any(|&(_, v)| v != 0.0).then(|| {
            let mut r = vec![F::zero(); equation.len()];
            for &(d, v) in fixed {
                r[d] = F::of(v);
            }
            r
        });
        for (c, (chamber, &pi)) in self.chambers.iter().zip(pis).enumerate() {
            let s = chamber.scale;
            let p = s * pi;
            let law = &chamber.chamber.law;
            let p_abs = p.as_f64() + law.ambient();
            if !(p_abs > 0.0) {
                return Err(ChamberError::Vacuum {
                    chamber: chamber.chamber.name.clone(),
                    pressure: p_abs,
                });
            }
            // the cells' load and stiffness at unit pressure, in parallel (column-major l)
            let (size, qs, ls) = match &chamber.cells {
                Cells::Triangles(cells) => unit_kernels(cells, |t: &[usize; 9]| {
                    let xe = SVector::<F, 9>::from_fn(|i, _| x[t[i]]);
                    triangle_load_and_stiffness(F::one(), &xe)
                }),
                Cells::Frusta(cells) => unit_kernels(cells, |f: &[usize; 4]| {
                    let xe = SVector::<F, 4>::from_fn(|i, _| x[f[i]]);
                    axisym_load_and_stiffness(F::one(), &xe)
                }),
            };
            // g = ∂V/∂u at the free unknowns, −p ∂²V/∂u² into the structure's block
            let mut g = vec![F::zero(); n];
            let places = &layout.cell_entries[c];
            let mut at = 0;
            let kernels = qs.chunks(size).zip(ls.chunks(size * size));
            // ∂V/∂λ = gᵀẋ over the ramped dofs
            let mut dv_dlambda = F::zero();
            for (dofs, (q, l)) in cell_dofs(&chamber.cells).zip(kernels) {
                if let Some(rate) = &ramp {
                    ramp_terms(dofs, q, l, equation, rate, p, &mut load, &mut dv_dlambda);
                }
                for (a, &da) in dofs.iter().enumerate() {
                    if let Some(i) = equation[da] {
                        g[i] += q[a];
                    }
                    for (bb, &db) in dofs.iter().enumerate() {
                        let v = -p * l[a + size * bb];
                        match places[at] {
                            NOWHERE => {
                                if let (Some(i), Some(j)) = (equation[da], equation[db]) {
                                    extra.push(Triplet::new(i, j, v));
                                }
                            }
                            place => vals[place] += v,
                        }
                        at += 1;
                    }
                }
            }
            for (i, &gi) in g.iter().enumerate() {
                residual[i] -= p * gi;
            }
            // the border: −s g in row and column n + c, s² ∂V_gas/∂p on the diagonal
            let column = layout.col_ptr[n + c];
            for (q, (&j, &place)) in layout.surface[c]
                .iter()
                .zip(&layout.border_row[c])
                .enumerate()
            {
                vals[place] = -s * g[j];
                vals[column + q] = -s * g[j];
            }
            let volume = chamber.volume(&x);
            let amount = chamber.amount(lambda.as_f64());
            let (v_gas, dv_dp, dv_dn) = law.volume(p_abs, amount);
            vals[column + layout.surface[c].len()] = s * s * F::of(dv_dp);
            residual.push(-s * (volume - F::of(v_gas)));
            let dn_dlambda = if chamber.chamber.sealed {
                0.0
            } else {
                chamber.chamber.amount
            };
            // q = −∂R/∂λ of R_π = −s (V(x(λ)) − V_gas(p, λ n₁))
            load.push(s * dv_dlambda - s * F::of(dv_dn * dn_dlambda));
            roundoff += crate::scalar::epsilon::<F>() * (s * volume).as_f64().abs();
        }
        let size = n + m;
        let symmetric = std::cell::OnceCell::new();
        let tangent = if extra.is_empty() {
            // the test of Evaluation::is_symmetric by the layout's transpose map, in one pass
            let _ = symmetric.set(symmetric_values(&vals, &layout.transpose, layout.parallel));
            SparseColMat::new(layout.symbolic.clone(), vals)
        } else {
            debug_assert!(layout.incomplete);
            let sym = layout.symbolic.as_ref();
            for j in 0..size {
                for p in sym.col_ptr()[j]..sym.col_ptr()[j + 1] {
                    extra.push(Triplet::new(sym.row_idx()[p], j, vals[p]));
                }
            }
            SparseColMat::try_new_from_triplets(size, size, &extra).expect("indices in range")
        };
        Ok(Evaluation {
            residual,
            tangent,
            load,
            energy: ev.energy,
            roundoff,
            internal_magnitude: ev.internal_magnitude,
            symmetric,
            bordered: m,
        })
    }

    fn metric(&self) -> Option<&SparseColMat<usize, F>> {
        self.metric.as_ref()
    }
}

/// Each cell's load q (D entries) and load stiffness l (D × D, column-major) at unit pressure,
/// computed in parallel into two flat arrays: (D, q's, l's).
fn unit_kernels<F: Float, const D: usize>(
    cells: &[[usize; D]],
    kernel: impl Fn(&[usize; D]) -> (SVector<F, D>, SMatrix<F, D, D>) + Sync,
) -> (usize, Vec<F>, Vec<F>) {
    let mut qs = vec![F::zero(); cells.len() * D];
    let mut ls = vec![F::zero(); cells.len() * D * D];
    qs.par_chunks_mut(D)
        .zip(ls.par_chunks_mut(D * D))
        .zip(cells.par_iter())
        .for_each(|((q, l), cell)| {
            let (qe, le) = kernel(cell);
            q.copy_from_slice(qe.as_slice());
            l.copy_from_slice(le.as_slice());
        });
    (D, qs, ls)
}

/// A cell's share of the path load where prescribed displacements ramp with λ (rate ẋ at the
/// fixed dofs): R_u = −p q(x) gives −∂R_u/∂λ = p (∂q/∂x) ẋ at the free rows, and V(x) gives
/// ∂V/∂λ = qᵀẋ (q = ∂V/∂x, the load at unit pressure).
#[allow(clippy::too_many_arguments)]
fn ramp_terms<F: Float>(
    dofs: &[usize],
    q: &[F],
    l: &[F],
    equation: &[Option<usize>],
    rate: &[F],
    p: F,
    load: &mut [F],
    dv_dlambda: &mut F,
) {
    let size = dofs.len();
    for (b, &db) in dofs.iter().enumerate() {
        if equation[db].is_some() || rate[db] == F::zero() {
            continue;
        }
        *dv_dlambda += q[b] * rate[db];
        for (a, &da) in dofs.iter().enumerate() {
            if let Some(i) = equation[da] {
                load[i] += p * l[a + size * b] * rate[db];
            }
        }
    }
}
