//! The sealed problem's residual and bordered tangent ([`super::chamber`]'s module doc), built
//! on the structure's own sparsity pattern: each column of the structure's tangent is copied as
//! it is, with one border entry per chamber whose surface holds that unknown appended below,
//! and one border column per chamber appended on the right; the gas's load stiffness −p ∂²V/∂u²
//! is added into the copied entries. Where each entry goes is worked out once per pattern of
//! the structure's tangent (cached).
//!
//! A large chamber whose cells are the elements of the structure's one part is carried by the
//! part's element loop (`Assembler::evaluate_bordered`): each element adds its stiffness and its
//! exact load stiffness at the chamber's pressure straight into the bordered tangent's values
//! (its columns shifted past the border entries), and its unit-pressure load into g — one pass
//! over the cells, no copy; what is left here is V and ∂V/∂λ. Otherwise an evaluation copies
//! the structure's values and, in one pass over the cells, computes each cell's load, load
//! stiffness and volume term and adds them at known places — colour by colour, the blocks of a
//! colour in parallel, for a large chamber (the colouring of the element assembly), in cell
//! order for a small one: no triplets are sorted. A load-stiffness entry outside the
//! structure's pattern (a chamber over cells that no part stiffens) sends the whole matrix
//! through triplets instead.
use super::chamber::{ChamberError, Sealed};
use super::pattern::{Cells, Layout, BLOCK, NOWHERE};
use super::volume::{frustum_volume, triangle_volume};
use crate::assemble::Bordered;
use crate::colouring::Shared;
use crate::membrane::pressure::{axisym_load_and_stiffness, triangle_load_and_stiffness};
use crate::scalar::Float;
use crate::solve::symmetry::symmetric_values;
use crate::solve::{Equilibrium, Evaluation};
use faer::sparse::{SparseColMat, SymbolicSparseColMatRef, Triplet};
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
        let x = self.problem.positions(us, lambda);
        let equation = &self.problem.dofs().equation;
        let layout_of = |k: SymbolicSparseColMatRef<'_, usize>| {
            self.layout.get((n, k.row_idx().len()), || {
                let cells: Vec<&Cells> = self.chambers.iter().map(|c| &c.cells).collect();
                Layout::new(equation, &cells, k, !self.carried)
            })
        };
        // the structure's residual, load and tangent block, with the one chamber's load and
        // load stiffness if its element loop carries them (g then comes with them)
        let (structure, layout, mut vals, mut carried_g) = if self.carried {
            let k = self
                .problem
                .own_pattern()
                .expect("a structure that carries a chamber lends its pattern");
            let layout = layout_of(k);
            let mut vals = vec![F::zero(); layout.symbolic.row_idx().len()];
            let into = Bordered {
                vals: &mut vals,
                shift: &layout.shift,
                pressure: self.chambers[0].scale * pis[0],
            };
            let w = self
                .problem
                .evaluate_bordered(us, lambda, into)
                .expect("a structure that carries a chamber evaluates it")?;
            let structure = Structure {
                residual: w.residual,
                load: w.load,
                energy: w.energy,
                roundoff: w.roundoff,
                internal_magnitude: w.internal_magnitude,
            };
            (structure, layout, vals, Some(w.unit_load))
        } else {
            let ev = self.problem.evaluate(us, lambda)?;
            let layout = layout_of(ev.tangent.symbolic());
            // the structure's values in place, the border zero
            let k = ev.tangent.as_ref();
            let (cp, kv) = (k.col_ptr(), k.val());
            let mut vals = vec![F::zero(); layout.symbolic.row_idx().len()];
            for j in 0..n {
                let start = layout.col_ptr[j];
                vals[start..start + layout.structural[j]].copy_from_slice(&kv[cp[j]..cp[j + 1]]);
            }
            let structure = Structure {
                residual: ev.residual,
                load: ev.load,
                energy: ev.energy,
                roundoff: ev.roundoff,
                internal_magnitude: ev.internal_magnitude,
            };
            (structure, layout, vals, None)
        };
        let mut extra = Vec::new();
        let mut residual = structure.residual;
        let mut load = structure.load;
        let mut roundoff = structure.roundoff;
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
            let pass = Pass {
                x: &x,
                p,
                places: layout.cell_entries.get(c).map_or(&[], Vec::as_slice),
                colors: layout.colors.get(c).map_or(&[], Vec::as_slice),
                equation,
                ramp: ramp.as_deref(),
                closure: chamber.closure(),
            };
            let (g, (volume, dv_dlambda)) = match carried_g.take() {
                // the element loop gave g, −p g in R and −p ∂²V/∂u² in the tangent: V and
                // ∂V/∂λ = gᵀẋ remain
                Some(g) => {
                    let sums = match &chamber.cells {
                        Cells::Triangles(cells) => pass.enclosed(
                            cells,
                            |xe| triangle_load_and_stiffness(F::one(), xe),
                            triangle_volume::<F, F>,
                        ),
                        Cells::Frusta(cells) => pass.enclosed(
                            cells,
                            |xe| axisym_load_and_stiffness(F::one(), xe),
                            frustum_volume::<F, F>,
                        ),
                    };
                    (g, sums)
                }
                // g = ∂V/∂u at the free unknowns, −p ∂²V/∂u² into the structure's block, V
                // and ∂V/∂λ = gᵀẋ over the ramped dofs, in one pass over the cells; −p g in R
                None => {
                    let mut g = vec![F::zero(); n];
                    let mut sink = Sink {
                        vals: &mut vals,
                        g: &mut g,
                        load: &mut load,
                        extra: &mut extra,
                    };
                    let sums = match &chamber.cells {
                        Cells::Triangles(cells) => pass.run(
                            cells,
                            |xe| triangle_load_and_stiffness(F::one(), xe),
                            triangle_volume::<F, F>,
                            &mut sink,
                        ),
                        Cells::Frusta(cells) => pass.run(
                            cells,
                            |xe| axisym_load_and_stiffness(F::one(), xe),
                            frustum_volume::<F, F>,
                            &mut sink,
                        ),
                    };
                    for (r, &gi) in residual.iter_mut().zip(&g) {
                        *r -= p * gi;
                    }
                    (g, sums)
                }
            };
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
            crate::solve::Tangent::new(layout.symbolic.clone(), vals)
        } else {
            debug_assert!(layout.incomplete);
            let sym = layout.symbolic.as_ref();
            for j in 0..size {
                for p in sym.col_ptr()[j]..sym.col_ptr()[j + 1] {
                    extra.push(Triplet::new(sym.row_idx()[p], j, vals[p]));
                }
            }
            SparseColMat::try_new_from_triplets(size, size, &extra)
                .expect("indices in range")
                .into()
        };
        Ok(Evaluation {
            residual,
            tangent,
            load,
            energy: structure.energy,
            roundoff,
            internal_magnitude: structure.internal_magnitude,
            symmetric,
            bordered: m,
        })
    }

    fn metric(&self) -> Option<&crate::solve::Tangent<F>> {
        self.metric.as_ref()
    }
}

/// The structure's share of a sealed evaluation (its tangent block is in the bordered values).
struct Structure<F> {
    residual: Vec<F>,
    load: Vec<F>,
    energy: F,
    roundoff: f64,
    internal_magnitude: f64,
}

/// Where a chamber pass writes: the bordered tangent's values, g = ∂V/∂u at the free unknowns,
/// the path load, and the triplets of entries outside the structure's pattern.
struct Sink<'a, F> {
    vals: &'a mut [F],
    g: &'a mut [F],
    load: &'a mut [F],
    extra: &'a mut Vec<Triplet<usize, usize, F>>,
}

/// The same targets shared by the blocks of one colour, which write disjoint entries.
#[derive(Clone, Copy)]
struct SharedSink<F> {
    vals: Shared<F>,
    g: Shared<F>,
    load: Shared<F>,
}

/// What a cell adds: a tangent entry (its place, or the equations of an entry outside the
/// pattern), a term of g, a term of the path load.
trait Target<F> {
    fn stiffness(&mut self, place: u32, i: usize, j: usize, v: F);
    fn gradient(&mut self, i: usize, v: F);
    fn load(&mut self, i: usize, v: F);
}

impl<F: Float> Target<F> for Sink<'_, F> {
    fn stiffness(&mut self, place: u32, i: usize, j: usize, v: F) {
        match place {
            NOWHERE => self.extra.push(Triplet::new(i, j, v)),
            place => self.vals[place as usize] += v,
        }
    }
    fn gradient(&mut self, i: usize, v: F) {
        self.g[i] += v;
    }
    fn load(&mut self, i: usize, v: F) {
        self.load[i] += v;
    }
}

impl<F: Float> Target<F> for SharedSink<F> {
    fn stiffness(&mut self, place: u32, _: usize, _: usize, v: F) {
        // a coloured pass runs on complete layouts only: every free entry has its place
        debug_assert!(place != NOWHERE);
        // SAFETY: the blocks of one colour share no free unknown, so no two threads write the
        // entry (i, j), g_i or load_i of one cell's free unknowns at once
        unsafe { self.vals.add(place as usize, v) }
    }
    fn gradient(&mut self, i: usize, v: F) {
        // SAFETY: as above
        unsafe { self.g.add(i, v) }
    }
    fn load(&mut self, i: usize, v: F) {
        // SAFETY: as above
        unsafe { self.load.add(i, v) }
    }
}

/// One chamber's cells at pressure p: the state, the cells' entry places and colouring, and
/// the rate ẋ = ∂x/∂λ of the dofs a prescribed displacement ramps (if any).
struct Pass<'a, F> {
    x: &'a [F],
    p: F,
    places: &'a [u32],
    colors: &'a [Vec<u32>],
    equation: &'a [Option<usize>],
    ramp: Option<&'a [F]>,
    /// The volume the cells' terms are added to (a closing plane's or axis's).
    closure: F,
}

impl<F: Float> Pass<'_, F> {
    /// Every cell's load q and load stiffness l at unit pressure (`kernel`) and volume term
    /// (`volume`), written into `sink`: −p l into the tangent, q into g, and where prescribed
    /// displacements ramp with λ, p (∂q/∂x) ẋ into the load; returns (V, ∂V/∂λ), V the closure's
    /// volume and the cells' terms.
    /// In cell order for a small chamber (or an incomplete pattern); colour by colour, the
    /// blocks of a colour in parallel, for a large one, its sums in a fixed order.
    fn run<const D: usize>(
        &self,
        cells: &[[usize; D]],
        kernel: impl Fn(&SVector<F, D>) -> (SVector<F, D>, SMatrix<F, D, D>) + Sync,
        volume: impl Fn(&SVector<F, D>) -> F + Sync,
        sink: &mut Sink<'_, F>,
    ) -> (F, F) {
        let mut sums = (self.closure, F::zero());
        if self.colors.is_empty() {
            for k in 0..cells.len() {
                self.cell(&cells[k], k, &kernel, &volume, sink, &mut sums);
            }
            return sums;
        }
        let shared = SharedSink {
            vals: Shared(sink.vals.as_mut_ptr()),
            g: Shared(sink.g.as_mut_ptr()),
            load: Shared(sink.load.as_mut_ptr()),
        };
        for color in self.colors {
            let parts: Vec<(F, F)> = color
                .par_iter()
                .map(|&blk| {
                    let (mut target, mut part) = (shared, (F::zero(), F::zero()));
                    let first = blk as usize * BLOCK;
                    for k in first..cells.len().min(first + BLOCK) {
                        self.cell(&cells[k], k, &kernel, &volume, &mut target, &mut part);
                    }
                    part
                })
                .collect();
            for part in parts {
                sums.0 += part.0;
                sums.1 += part.1;
            }
        }
        sums
    }

    /// (V, ∂V/∂λ) alone, for a chamber whose load and load stiffness the structure's element
    /// loop carries (the ramp's load p (∂q/∂x) ẋ with them): the closure's volume and every
    /// cell's term, and qᵀẋ of the cells that hold a ramped dof, in cell order.
    fn enclosed<const D: usize>(
        &self,
        cells: &[[usize; D]],
        kernel: impl Fn(&SVector<F, D>) -> (SVector<F, D>, SMatrix<F, D, D>),
        volume: impl Fn(&SVector<F, D>) -> F,
    ) -> (F, F) {
        let (mut v, mut dv_dlambda) = (self.closure, F::zero());
        for dofs in cells {
            let xe = SVector::<F, D>::from_fn(|i, _| self.x[dofs[i]]);
            v += volume(&xe);
            let Some(rate) = self.ramp else { continue };
            let ramped = |&d: &usize| self.equation[d].is_none() && rate[d] != F::zero();
            if dofs.iter().any(ramped) {
                let (q, _) = kernel(&xe);
                for (b, d) in dofs.iter().enumerate().filter(|(_, d)| ramped(d)) {
                    dv_dlambda += q[b] * rate[*d];
                }
            }
        }
        (v, dv_dlambda)
    }

    /// Cell `k` (global dofs `dofs`) into `target`, its volume term and ∂V/∂λ share into `sums`.
    #[inline(always)]
    fn cell<const D: usize, T: Target<F>>(
        &self,
        dofs: &[usize; D],
        k: usize,
        kernel: &impl Fn(&SVector<F, D>) -> (SVector<F, D>, SMatrix<F, D, D>),
        volume: &impl Fn(&SVector<F, D>) -> F,
        target: &mut T,
        sums: &mut (F, F),
    ) {
        let xe = SVector::<F, D>::from_fn(|i, _| self.x[dofs[i]]);
        let (q, l) = kernel(&xe);
        sums.0 += volume(&xe);
        if let Some(rate) = self.ramp {
            self.ramp_terms(dofs, &q, &l, rate, target, &mut sums.1);
        }
        let places = &self.places[k * D * D..(k + 1) * D * D];
        for (a, &da) in dofs.iter().enumerate() {
            let Some(i) = self.equation[da] else { continue };
            target.gradient(i, q[a]);
            for (b, &db) in dofs.iter().enumerate() {
                if let Some(j) = self.equation[db] {
                    target.stiffness(places[a * D + b], i, j, -self.p * l[(a, b)]);
                }
            }
        }
    }

    /// A cell's share of the path load where prescribed displacements ramp with λ (rate ẋ at
    /// the fixed dofs): R_u = −p q(x) gives −∂R_u/∂λ = p (∂q/∂x) ẋ at the free rows, and V(x)
    /// gives ∂V/∂λ = qᵀẋ (q = ∂V/∂x, the load at unit pressure).
    fn ramp_terms<const D: usize, T: Target<F>>(
        &self,
        dofs: &[usize; D],
        q: &SVector<F, D>,
        l: &SMatrix<F, D, D>,
        rate: &[F],
        target: &mut T,
        dv_dlambda: &mut F,
    ) {
        for (b, &db) in dofs.iter().enumerate() {
            if self.equation[db].is_some() || rate[db] == F::zero() {
                continue;
            }
            *dv_dlambda += q[b] * rate[db];
            for (a, &da) in dofs.iter().enumerate() {
                if let Some(i) = self.equation[da] {
                    target.load(i, self.p * l[(a, b)] * rate[db]);
                }
            }
        }
    }
}
