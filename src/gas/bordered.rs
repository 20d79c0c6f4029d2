//! The sealed problem's residual and bordered tangent ([`super::chamber`]'s module doc), built
//! on the structure's own sparsity pattern: each column of the structure's tangent is copied as
//! it is, with one border entry per chamber whose surface holds that unknown appended below,
//! and one border column per chamber appended on the right; the gas's load stiffness −p ∂²V/∂u²
//! is added into the copied entries. Where each entry goes is worked out once per pattern of
//! the structure's tangent (cached); an evaluation then copies the structure's values,
//! computes the cells' load and stiffness in parallel and adds them at known places: no triplets
//! are sorted. A load-stiffness entry outside the structure's pattern (a chamber over cells that
//! no part stiffens) sends the whole matrix through triplets instead.
use super::chamber::{Cells, ChamberError, Sealed};
use crate::membrane::pressure::{axisym_load_and_stiffness, triangle_load_and_stiffness};
use crate::scalar::Float;
use crate::solve::{Equilibrium, Evaluation};
use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};
use nalgebra::SVector;
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// Marks a cell entry whose (i, j) is not in the structure's pattern (or a fixed dof).
const NOWHERE: usize = usize::MAX;

/// The bordered tangent's pattern for one pattern of the structure's tangent.
pub(crate) struct Layout {
    /// (unknowns, stored entries) of the structure's tangent it was made for.
    key: (usize, usize),
    symbolic: SymbolicSparseColMat<usize>,
    /// Start of each column of the bordered matrix, and the structure's entries in it.
    col_ptr: Vec<usize>,
    structural: Vec<usize>,
    /// Per chamber: its free unknowns on the surface, in order (the border rows and column).
    surface: Vec<Vec<usize>>,
    /// Per chamber, per surface unknown: the border entry's place in its column.
    border_row: Vec<Vec<usize>>,
    /// Per chamber, per cell, per (a, b) of the cell's dofs (row-major): the place of
    /// (equation a, equation b), [`NOWHERE`] if either is fixed or the pattern lacks it.
    cell_entries: Vec<Vec<usize>>,
    /// Whether some free entry of a cell is missing from the structure's pattern.
    incomplete: bool,
}

/// The layout of the pattern last seen, made on first use.
#[derive(Default)]
pub(crate) struct LayoutCache(Mutex<Option<Arc<Layout>>>);

fn cell_dofs(cells: &Cells) -> Box<dyn Iterator<Item = &[usize]> + '_> {
    match cells {
        Cells::Triangles(c) => Box::new(c.iter().map(|t| &t[..])),
        Cells::Frusta(c) => Box::new(c.iter().map(|f| &f[..])),
    }
}

impl<F: Float> Sealed<F> {
    /// The layout for a structure's tangent of this pattern (cached).
    fn layout(&self, k: &SparseColMat<usize, F>) -> Arc<Layout> {
        let key = (k.ncols(), k.row_idx().len());
        let mut cache = self.layout.0.lock().expect("layout lock");
        if let Some(l) = cache.as_ref().filter(|l| l.key == key) {
            return l.clone();
        }
        let l = Arc::new(self.make_layout(k));
        *cache = Some(l.clone());
        l
    }

    fn make_layout(&self, k: &SparseColMat<usize, F>) -> Layout {
        let n = self.problem.n();
        let m = self.chambers.len();
        let equation = &self.problem.dofs().equation;
        let k = k.as_ref();
        let (cp, ri) = (k.col_ptr(), k.row_idx());
        let on: Vec<Vec<bool>> = self
            .chambers
            .iter()
            .map(|c| {
                let mut on = vec![false; n];
                for dofs in cell_dofs(&c.cells) {
                    for &d in dofs {
                        if let Some(i) = equation[d] {
                            on[i] = true;
                        }
                    }
                }
                on
            })
            .collect();
        let mut col_ptr = Vec::with_capacity(n + m + 1);
        let mut rows = Vec::with_capacity(ri.len() + 3 * n);
        let mut structural = Vec::with_capacity(n);
        for j in 0..n {
            col_ptr.push(rows.len());
            structural.push(cp[j + 1] - cp[j]);
            rows.extend_from_slice(&ri[cp[j]..cp[j + 1]]);
            rows.extend((0..m).filter(|&c| on[c][j]).map(|c| n + c));
        }
        let mut surface = Vec::with_capacity(m);
        let mut border_row = Vec::with_capacity(m);
        for c in 0..m {
            col_ptr.push(rows.len());
            let s: Vec<usize> = (0..n).filter(|&i| on[c][i]).collect();
            // column j's border rows follow its structure's entries in chamber order
            border_row.push(
                s.iter()
                    .map(|&j| col_ptr[j] + structural[j] + (0..c).filter(|&c2| on[c2][j]).count())
                    .collect(),
            );
            rows.extend_from_slice(&s);
            rows.push(n + c);
            surface.push(s);
        }
        col_ptr.push(rows.len());
        let mut incomplete = false;
        let cell_entries = self
            .chambers
            .iter()
            .map(|c| {
                let mut places = Vec::new();
                for dofs in cell_dofs(&c.cells) {
                    for &da in dofs {
                        for &db in dofs {
                            let place = match (equation[da], equation[db]) {
                                (Some(i), Some(j)) => {
                                    let start = col_ptr[j];
                                    match rows[start..start + structural[j]].binary_search(&i) {
                                        Ok(q) => start + q,
                                        Err(_) => {
                                            incomplete = true;
                                            NOWHERE
                                        }
                                    }
                                }
                                _ => NOWHERE,
                            };
                            places.push(place);
                        }
                    }
                }
                places
            })
            .collect();
        let size = n + m;
        Layout {
            key: (n, ri.len()),
            symbolic: SymbolicSparseColMat::new_checked(size, size, col_ptr.clone(), None, rows),
            col_ptr,
            structural,
            surface,
            border_row,
            cell_entries,
            incomplete,
        }
    }
}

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
        let layout = self.layout(&ev.tangent);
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
            let kernels: Vec<(Vec<F>, Vec<F>)> = match &chamber.cells {
                Cells::Triangles(cells) => cells
                    .par_iter()
                    .map(|t| {
                        let xe = SVector::<F, 9>::from_fn(|i, _| x[t[i]]);
                        let (q, l) = triangle_load_and_stiffness(F::one(), &xe);
                        (q.as_slice().to_vec(), l.as_slice().to_vec())
                    })
                    .collect(),
                Cells::Frusta(cells) => cells
                    .par_iter()
                    .map(|f| {
                        let xe = SVector::<F, 4>::from_fn(|i, _| x[f[i]]);
                        let (q, l) = axisym_load_and_stiffness(F::one(), &xe);
                        (q.as_slice().to_vec(), l.as_slice().to_vec())
                    })
                    .collect(),
            };
            // g = ∂V/∂u at the free unknowns, −p ∂²V/∂u² into the structure's block
            let mut g = vec![F::zero(); n];
            let places = &layout.cell_entries[c];
            let mut at = 0;
            for (dofs, (q, l)) in cell_dofs(&chamber.cells).zip(&kernels) {
                let size = dofs.len();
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
            // q = −∂R/∂λ of R_π = −s (V − V_gas(p, λ n₁))
            load.push(-s * F::of(dv_dn * dn_dlambda));
            roundoff += crate::scalar::epsilon::<F>() * (s * volume).as_f64().abs();
        }
        let size = n + m;
        let tangent = if extra.is_empty() {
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
            symmetric: std::cell::OnceCell::new(),
            bordered: m,
        })
    }

    fn metric(&self) -> Option<&SparseColMat<usize, F>> {
        self.metric.as_ref()
    }
}
