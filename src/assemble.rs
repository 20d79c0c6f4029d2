//! Global residual and sparse tangent, scattered from element kernels into faer matrices.
//!
//! The sparsity pattern of the free–free block is analysed once (faer's argsort of the triplet
//! indices); each evaluation fills the values in triplet order and lets faer sum duplicates. The
//! element loop runs in parallel (rayon) for meshes large enough to pay for it.
//!
//! History: the assembler numbers the quadrature-point records of every element once
//! (`history_offsets`); a model's history is a plain `Vec` of records that the time solvers own
//! and pass in ([`crate::solve::Evolution`]). [`Equilibrium::evaluate`] is the instantaneous
//! response of the virgin history.
use crate::model::{DofMap, Element, ElementError, Model};
use crate::scalar::Float;
use crate::solve::{Equilibrium, Evaluation, Evolution};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

/// Below this many elements the loop runs sequentially.
const PARALLEL_THRESHOLD: usize = 512;

/// A model with its dof numbering and tangent pattern: the [`Equilibrium`] the solvers see.
pub struct Assembler<'m, F: Float, E: Element<F, M, N>, M, const N: usize> {
    /// The model.
    pub model: &'m Model<F, E, M, N>,
    /// Equation numbering.
    pub dofs: DofMap,
    symbolic: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    /// Prescribed displacement at load factor 1 of every global dof (0 where free).
    prescribed: Vec<F>,
    ntriplets: usize,
    /// Unit-tension metric G (see `solve::newton`), assembled once on the reference state, if
    /// the elements define one.
    metric: Option<SparseColMat<usize, F>>,
    /// Rotated nodal frames: global dof pairs (a, b) whose unknowns are ũ_a = c u_a + s u_b,
    /// ũ_b = −s u_a + c u_b (so a constraint on ũ_b is a skew symmetry plane).
    rotations: Vec<(usize, usize, F, F)>,
    /// The same pairs per element, as local indices.
    element_rotations: Vec<Vec<(usize, usize, F, F)>>,
    /// First history record of each element (and the total at the end).
    history_offsets: Vec<usize>,
    /// The virgin history of the model.
    virgin: Vec<E::State>,
}

impl<'m, F: Float, M: Sync, E: Element<F, M, N>, const N: usize> Assembler<'m, F, E, M, N> {
    /// Number the dofs and analyse the tangent's sparsity pattern.
    pub fn new(model: &'m Model<F, E, M, N>) -> Self {
        Self::with_frames(model, &[])
    }

    /// As [`Self::new`], with the dof pairs (a, b) of some nodes expressed in a frame rotated by
    /// β about the third axis (ũ_a along (cos β, sin β), ũ_b along (−sin β, cos β)); the model's
    /// constraints then act on ũ — e.g. ũ_b = 0 on a symmetry plane at angle β.
    pub fn with_frames(model: &'m Model<F, E, M, N>, frames: &[(usize, usize, F)]) -> Self {
        let rotations: Vec<(usize, usize, F, F)> = frames
            .iter()
            .map(|&(a, b, beta)| (a, b, beta.cos(), beta.sin()))
            .collect();
        let element_rotations = model
            .connectivity
            .iter()
            .map(|conn| {
                rotations
                    .iter()
                    .filter_map(|&(a, b, c, s)| {
                        let ia = conn.iter().position(|&d| d == a)?;
                        let ib = conn.iter().position(|&d| d == b)?;
                        Some((ia, ib, c, s))
                    })
                    .collect()
            })
            .collect();
        let dofs = DofMap::new(model.x_ref.len(), &model.constraints);
        let mut pairs = Vec::new();
        for conn in &model.connectivity {
            for &a in conn {
                for &b in conn {
                    if let (Some(i), Some(j)) = (dofs.equation[a], dofs.equation[b]) {
                        pairs.push(Pair { row: i, col: j });
                    }
                }
            }
        }
        let n = dofs.free.len();
        let (symbolic, argsort) =
            SymbolicSparseColMat::try_new_from_indices(n, n, &pairs).expect("indices in range");
        let ntriplets = pairs.len();
        let mut history_offsets = Vec::with_capacity(model.elements.len() + 1);
        let mut virgin = Vec::new();
        history_offsets.push(0);
        for e in &model.elements {
            let len = e.history_len(&model.material);
            virgin.extend(std::iter::repeat_n(e.initial_state(&model.material), len));
            history_offsets.push(virgin.len());
        }
        let mut this = Self {
            history_offsets,
            virgin,
            model,
            dofs,
            metric: None,
            symbolic,
            argsort,
            prescribed: vec![F::zero(); model.x_ref.len()],
            ntriplets,
            rotations,
            element_rotations,
        };
        for &(d, v) in &this.dofs.fixed {
            this.prescribed[d] = F::of(v);
        }
        let x0 = model.x_ref.clone();
        let mut vals = Vec::with_capacity(ntriplets);
        for (idx, (e, conn)) in model.elements.iter().zip(&model.connectivity).enumerate() {
            let xe = SVector::<F, N>::from_fn(|i, _| x0[conn[i]]);
            match e.metric_hessian(&xe) {
                Some(mut g) => {
                    this.rotate_block(&this.element_rotations[idx], None, Some(&mut g));
                    this.push_block(conn, &g, &mut vals)
                }
                None => return this,
            }
        }
        this.metric = Some(
            SparseColMat::new_from_argsort(this.symbolic.clone(), &this.argsort, &vals)
                .expect("pattern"),
        );
        this
    }

    /// Element vector f ↦ T f and matrix K ↦ T K Tᵀ for the rotated pairs (T orthogonal).
    fn rotate_block(
        &self,
        rot: &[(usize, usize, F, F)],
        f: Option<&mut SVector<F, N>>,
        k: Option<&mut SMatrix<F, N, N>>,
    ) {
        if rot.is_empty() {
            return;
        }
        if let Some(f) = f {
            for &(a, b, c, s) in rot {
                let (fa, fb) = (f[a], f[b]);
                f[a] = c * fa + s * fb;
                f[b] = -s * fa + c * fb;
            }
        }
        if let Some(k) = k {
            for &(a, b, c, s) in rot {
                for j in 0..N {
                    let (ka, kb) = (k[(a, j)], k[(b, j)]);
                    k[(a, j)] = c * ka + s * kb;
                    k[(b, j)] = -s * ka + c * kb;
                }
                for i in 0..N {
                    let (ka, kb) = (k[(i, a)], k[(i, b)]);
                    k[(i, a)] = c * ka + s * kb;
                    k[(i, b)] = -s * ka + c * kb;
                }
            }
        }
    }

    fn push_block(&self, conn: &[usize; N], k: &SMatrix<F, N, N>, vals: &mut Vec<F>) {
        for a in 0..N {
            if self.dofs.equation[conn[a]].is_none() {
                continue;
            }
            for b in 0..N {
                if self.dofs.equation[conn[b]].is_some() {
                    vals.push(k[(a, b)]);
                }
            }
        }
    }

    /// Full displacement vector (all dofs) from the free unknowns at load factor λ.
    pub fn full_displacement(&self, u: &[F], lambda: F) -> Vec<F> {
        let mut full = vec![F::zero(); self.model.x_ref.len()];
        for (i, &d) in self.dofs.free.iter().enumerate() {
            full[d] = u[i];
        }
        for &(d, v) in &self.dofs.fixed {
            full[d] = F::of(v) * lambda;
        }
        // rotated frames: u = Tᵀ ũ
        for &(a, b, c, s) in &self.rotations {
            let (ua, ub) = (full[a], full[b]);
            full[a] = c * ua - s * ub;
            full[b] = s * ua + c * ub;
        }
        full
    }

    /// Current positions x = X + u of all dofs.
    pub fn positions(&self, u: &[F], lambda: F) -> Vec<F> {
        let full = self.full_displacement(u, lambda);
        self.model
            .x_ref
            .iter()
            .zip(&full)
            .map(|(x, u)| *x + *u)
            .collect()
    }

    /// The virgin history (every record in its initial state).
    pub fn initial_history(&self) -> Vec<E::State> {
        self.virgin.clone()
    }

    /// The history records of element `idx`.
    fn element_history<'h>(&self, history: &'h [E::State], idx: usize) -> &'h [E::State] {
        &history[self.history_offsets[idx]..self.history_offsets[idx + 1]]
    }

    /// Check that a history belongs to this model.
    fn check_history(&self, history: &[E::State]) -> Result<(), ElementError> {
        let expected = self.virgin.len();
        if history.len() == expected {
            Ok(())
        } else {
            Err(ElementError::History {
                expected,
                got: history.len(),
            })
        }
    }

    /// The history at the end of a converged step of length `dt` that ends at (u, λ), from the
    /// committed `history` (which is left untouched).
    pub fn advance(
        &self,
        u: &[F],
        lambda: F,
        history: &[E::State],
        dt: F,
    ) -> Result<Vec<E::State>, ElementError> {
        self.check_history(history)?;
        let full = self.full_displacement(u, lambda);
        let mut next = history.to_vec();
        let model = self.model;
        let mut rest = next.as_mut_slice();
        let mut chunks = Vec::with_capacity(model.elements.len());
        for idx in 0..model.elements.len() {
            let len = self.history_offsets[idx + 1] - self.history_offsets[idx];
            let (head, tail) = rest.split_at_mut(len);
            chunks.push(head);
            rest = tail;
        }
        let work = |(idx, out): (usize, &mut [E::State])| -> Result<(), ElementError> {
            if out.is_empty() {
                return Ok(());
            }
            let conn = &model.connectivity[idx];
            let xr = SVector::<F, N>::from_fn(|i, _| model.x_ref[conn[i]]);
            let ue = SVector::<F, N>::from_fn(|i, _| full[conn[i]]);
            model.elements[idx].advance(
                idx,
                &model.material,
                &xr,
                &ue,
                self.element_history(history, idx),
                dt,
                out,
            )
        };
        if model.elements.len() >= PARALLEL_THRESHOLD {
            chunks.into_par_iter().enumerate().try_for_each(work)?;
        } else {
            chunks.into_iter().enumerate().try_for_each(work)?;
        }
        Ok(next)
    }

    /// Nodal forces f_int − λ p Q at every dof (reactions at constrained dofs), virgin history.
    pub fn nodal_forces(&self, u: &[F], lambda: F) -> Result<Vec<F>, ElementError> {
        let full = self.full_displacement(u, lambda);
        let x: Vec<F> = self
            .model
            .x_ref
            .iter()
            .zip(&full)
            .map(|(a, b)| *a + *b)
            .collect();
        let mut out = vec![F::zero(); x.len()];
        let p = self.model.pressure * lambda;
        for (idx, (e, conn)) in self
            .model
            .elements
            .iter()
            .zip(&self.model.connectivity)
            .enumerate()
        {
            let xe = SVector::<F, N>::from_fn(|i, _| x[conn[i]]);
            let xr = SVector::<F, N>::from_fn(|i, _| self.model.x_ref[conn[i]]);
            let ue = SVector::<F, N>::from_fn(|i, _| full[conn[i]]);
            let (_, mut f, _) = e.internal(
                idx,
                &self.model.material,
                &xr,
                &ue,
                self.element_history(&self.virgin, idx),
                F::zero(),
            )?;
            let mut q = if p != F::zero() {
                e.pressure_load(&xe).0
            } else {
                SVector::zeros()
            };
            let rot = &self.element_rotations[idx];
            self.rotate_block(rot, Some(&mut f), None);
            self.rotate_block(rot, Some(&mut q), None);
            for a in 0..N {
                out[conn[a]] += f[a] - q[a] * p;
            }
        }
        Ok(out)
    }
}

/// Running sums of one assembly.
struct Accumulator<F> {
    r: Vec<F>,
    magnitude: Vec<f64>,
    internal: Vec<f64>,
    q_ext: Vec<F>,
    dr_dlambda_fixed: Vec<F>,
    vals: Vec<F>,
    energy: F,
}

impl<F: Float, M: Sync, E: Element<F, M, N>, const N: usize> Assembler<'_, F, E, M, N> {
    /// Add one element block (energy, force, stiffness, unit pressure load and its stiffness) at
    /// pressure p to the global sums, in triplet order.
    fn scatter(
        &self,
        acc: &mut Accumulator<F>,
        (w, f, k, q, l): &Block<F, N>,
        conn: &[usize; N],
        x: &[F],
        p: F,
    ) {
        acc.energy += *w;
        let kt = k - l * p;
        for a in 0..N {
            let Some(i) = self.dofs.equation[conn[a]] else {
                continue;
            };
            acc.r[i] += f[a] - q[a] * p;
            // kernels work on positions x: an error ε|x| in x costs |K||x|ε in force
            let kx: f64 = (0..N)
                .map(|b| (kt[(a, b)] * x[conn[b]]).as_f64().abs())
                .sum();
            acc.magnitude[i] += f[a].as_f64().abs() + (q[a] * p).as_f64().abs() + kx;
            acc.internal[i] += f[a].as_f64().abs();
            acc.q_ext[i] += q[a] * self.model.pressure;
            for b in 0..N {
                match self.dofs.equation[conn[b]] {
                    Some(_) => acc.vals.push(kt[(a, b)]),
                    // ∂R_i/∂λ through the prescribed displacement λ·ū of dof b
                    None => acc.dr_dlambda_fixed[i] += kt[(a, b)] * self.prescribed[conn[b]],
                }
            }
        }
    }
}

type Block<F, const N: usize> = (
    F,
    SVector<F, N>,
    SMatrix<F, N, N>,
    SVector<F, N>,
    SMatrix<F, N, N>,
);

impl<F: Float, M: Sync, E: Element<F, M, N>, const N: usize> Equilibrium<F>
    for Assembler<'_, F, E, M, N>
{
    type Error = ElementError;

    fn n(&self) -> usize {
        self.dofs.free.len()
    }

    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, ElementError> {
        self.evaluate_step(u, lambda, &self.virgin, F::zero())
    }

    fn metric(&self) -> Option<&SparseColMat<usize, F>> {
        self.metric.as_ref()
    }
}

impl<F: Float, M: Sync, E: Element<F, M, N>, const N: usize> Evolution<F>
    for Assembler<'_, F, E, M, N>
{
    type History = Vec<E::State>;

    fn initial_history(&self) -> Vec<E::State> {
        self.virgin.clone()
    }

    fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &Vec<E::State>,
        dt: F,
    ) -> Result<Evaluation<F>, ElementError> {
        Assembler::evaluate_step(self, u, lambda, history, dt)
    }

    fn advance(
        &self,
        u: &[F],
        lambda: F,
        history: &Vec<E::State>,
        dt: F,
    ) -> Result<Vec<E::State>, ElementError> {
        Assembler::advance(self, u, lambda, history, dt)
    }
}

impl<F: Float, M: Sync, E: Element<F, M, N>, const N: usize> Assembler<'_, F, E, M, N> {
    /// R, K and q at the end of a step of length `dt` from the committed `history` (the
    /// instantaneous response for `dt = 0`).
    pub fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &[E::State],
        dt: F,
    ) -> Result<Evaluation<F>, ElementError> {
        self.check_history(history)?;
        let model = self.model;
        let full = self.full_displacement(u, lambda);
        let x: Vec<F> = self
            .model
            .x_ref
            .iter()
            .zip(&full)
            .map(|(a, b)| *a + *b)
            .collect();
        let pressurised = model.pressure != F::zero();
        let kernel =
            |(idx, (e, conn)): (usize, (&E, &[usize; N]))| -> Result<Block<F, N>, ElementError> {
                let xe = SVector::<F, N>::from_fn(|i, _| x[conn[i]]);
                let xr = SVector::<F, N>::from_fn(|i, _| model.x_ref[conn[i]]);
                let ue = SVector::<F, N>::from_fn(|i, _| full[conn[i]]);
                let (w, mut f, mut k) = e.internal(
                    idx,
                    &model.material,
                    &xr,
                    &ue,
                    self.element_history(history, idx),
                    dt,
                )?;
                let (mut q, mut l) = if pressurised {
                    e.pressure_load(&xe)
                } else {
                    (SVector::zeros(), SMatrix::zeros())
                };
                let rot = &self.element_rotations[idx];
                self.rotate_block(rot, Some(&mut f), Some(&mut k));
                self.rotate_block(rot, Some(&mut q), Some(&mut l));
                Ok((w, f, k, q, l))
            };
        let n = self.n();
        let p = model.pressure * lambda;
        let mut acc = Accumulator {
            r: vec![F::zero(); n],
            magnitude: vec![0.0f64; n],
            internal: vec![0.0f64; n],
            q_ext: vec![F::zero(); n],
            dr_dlambda_fixed: vec![F::zero(); n],
            vals: Vec::with_capacity(self.ntriplets),
            energy: F::zero(),
        };
        let items = model.elements.iter().zip(&model.connectivity).enumerate();
        if model.elements.len() >= PARALLEL_THRESHOLD {
            let blocks: Vec<Block<F, N>> = items
                .collect::<Vec<_>>()
                .into_par_iter()
                .map(kernel)
                .collect::<Result<_, _>>()?;
            for (block, conn) in blocks.iter().zip(&model.connectivity) {
                self.scatter(&mut acc, block, conn, &x, p);
            }
        } else {
            // small meshes: scatter each block as it is made (no intermediate storage)
            for item in items {
                let conn = item.1 .1;
                let block = kernel(item)?;
                self.scatter(&mut acc, &block, conn, &x, p);
            }
        }
        let Accumulator {
            r,
            magnitude,
            internal,
            q_ext,
            dr_dlambda_fixed,
            vals,
            energy,
        } = acc;
        let k = SparseColMat::new_from_argsort(self.symbolic.clone(), &self.argsort, &vals)
            .expect("pattern");
        // the load vector of the path: q = −∂R/∂λ
        let q: Vec<F> = q_ext
            .iter()
            .zip(&dr_dlambda_fixed)
            .map(|(a, b)| *a - *b)
            .collect();
        let eps = if std::mem::size_of::<F>() == 4 {
            f32::EPSILON as f64
        } else {
            f64::EPSILON
        };
        let roundoff = eps * magnitude.iter().map(|m| m * m).sum::<f64>().sqrt();
        Ok(Evaluation {
            residual: r,
            tangent: k,
            load: q,
            energy,
            roundoff,
            internal_magnitude: internal.iter().map(|m| m * m).sum::<f64>().sqrt(),
            symmetric: std::cell::OnceCell::new(),
        })
    }
}
