//! Global residual and sparse tangent, scattered from element kernels into faer matrices.
//!
//! Everything that depends only on the mesh is computed once per model: the CSC pattern of the
//! free–free block (built column by column from the dof → element adjacency, no triplet list),
//! for every element the position of each of its N × N entries in the CSC value array, the
//! position of each entry's transpose (for the symmetry test), and a colouring of blocks of
//! consecutive elements in which no two blocks of one colour share a free dof. An evaluation
//! then writes every element block straight into the value array and the residual: sequentially
//! for small meshes, and colour by colour in parallel (rayon) for large ones, the blocks of a
//! colour writing disjoint entries and each block's elements, neighbours in the mesh numbering,
//! keeping their writes in cache — no sort, no triplet buffer, no buffer of element blocks. The order in which
//! contributions are summed is fixed by the colouring, so results do not depend on the threads.
//! [`Assembler::residual_step`] evaluates R and the energy alone (line searches, energy checks).
//!
//! History: the assembler numbers the quadrature-point records of every element once
//! (`history_offsets`); a model's history is a plain `Vec` of records that the time solvers own
//! and pass in ([`crate::solve::Evolution`]). [`Equilibrium::evaluate`] is the instantaneous
//! response of the virgin history.
use crate::colouring::{adjacency, colour_blocks, Shared};
pub use crate::discrete::AssemblyError;
use crate::discrete::{DofMap, Element, ElementError, Model};
use crate::scalar::Float;
use crate::solve::{Equilibrium, Evaluation, Evolution, Recycler, Tangent};
use faer::sparse::SymbolicSparseColMat;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;
use std::sync::Arc;

/// Below this many elements the loop runs sequentially.
const PARALLEL_THRESHOLD: usize = 512;
/// Consecutive elements per block of the parallel loop (blocks are coloured, not elements).
const BLOCK: usize = 64;
/// Scatter position of an entry that couples to a constrained dof.
const NONE: u32 = u32::MAX;

/// Check a model's inputs before anything is built from them: as many connectivity rows as
/// elements, finite reference positions, pressure and prescribed displacements, and every
/// element's own data (see [`Element::validate`]). Indices are checked by [`DofMap::new`] and
/// the pattern analysis.
fn check_model<F: Float, E: Element<F, M, N>, M, const N: usize>(
    model: &Model<F, E, M, N>,
) -> Result<(), AssemblyError> {
    if model.elements.len() != model.connectivity.len() {
        return Err(AssemblyError::ElementCount {
            elements: model.elements.len(),
            connectivity: model.connectivity.len(),
        });
    }
    let non_finite = |what, index, value: F| {
        if value.is_finite() {
            Ok(())
        } else {
            Err(AssemblyError::NonFinite {
                what,
                index,
                value: value.as_f64(),
            })
        }
    };
    for (i, &x) in model.x_ref.iter().enumerate() {
        non_finite("reference position of dof", i, x)?;
    }
    non_finite("pressure", 0, model.pressure)?;
    for (i, &(_, v)) in model.constraints.iter().enumerate() {
        non_finite("prescribed displacement of constraint", i, v)?;
    }
    for (i, e) in model.elements.iter().enumerate() {
        e.validate()
            .map_err(|source| ElementError::kernel(i, source))?;
    }
    Ok(())
}

/// A model an assembler borrows (the scenes' `Assembler::new(&model)`) or owns (the problems
/// the model builder returns, which carry no borrow lifetime).
enum Held<'m, T> {
    Borrowed(&'m T),
    Owned(Box<T>),
}

impl<T> std::ops::Deref for Held<'_, T> {
    type Target = T;
    fn deref(&self) -> &T {
        match self {
            Held::Borrowed(t) => t,
            Held::Owned(t) => t,
        }
    }
}

/// R and the stored energy without the tangent.
#[derive(Debug, Clone)]
pub struct ResidualEvaluation<F> {
    /// Out-of-balance force at the free dofs.
    pub residual: Vec<F>,
    /// Stored strain energy (the step's incremental potential for history laws).
    pub energy: F,
}

/// A model with its dof numbering and tangent pattern: the [`Equilibrium`] the solvers see.
pub struct Assembler<'m, F: Float, E: Element<F, M, N>, M, const N: usize> {
    /// The model, borrowed or owned (see [`Self::owned`]); read it through [`Self::model`].
    model: Held<'m, Model<F, E, M, N>>,
    /// Equation numbering.
    pub dofs: DofMap,
    /// CSC pattern of the free–free tangent (sorted rows in every column): one copy of the
    /// index arrays per model, shared with the metric and every evaluation's tangent.
    pattern: crate::solve::Pattern,
    /// A spare vector of tangent values, given back by dropped evaluations.
    recycler: Arc<Recycler<F>>,
    /// Per element, N × N positions in the CSC value array, column-major in the element's local
    /// indices (entry (a, b) at `b * N + a`), [`NONE`] where a or b is constrained.
    scatter: Vec<u32>,
    /// Position of the transpose of every CSC entry.
    transpose: Vec<u32>,
    /// Blocks of [`BLOCK`] consecutive elements grouped by colour (no two blocks of one colour
    /// share a free dof), for the parallel loop; empty below [`PARALLEL_THRESHOLD`] elements.
    colors: Vec<Vec<u32>>,
    /// Prescribed displacement at load factor 1 of every global dof (0 where free).
    prescribed: Vec<F>,
    /// Unit-tension metric G (see `solve::newton`), assembled once on the reference state, if
    /// the elements define one.
    metric: Option<Tangent<F>>,
    /// Rotated nodal frames: global dof pairs (a, b) whose unknowns are ũ_a = c u_a + s u_b,
    /// ũ_b = −s u_a + c u_b (so a constraint on ũ_b is a skew symmetry plane).
    rotations: Vec<(usize, usize, F, F)>,
    /// The same pairs per element, as local indices (empty without rotated frames: see
    /// [`Self::element_rotation`]).
    element_rotations: Vec<Vec<(usize, usize, F, F)>>,
    /// First history record of each element (and the total at the end).
    history_offsets: Vec<usize>,
    /// The virgin history of the model.
    virgin: Vec<E::State>,
    /// Which follower-pressure stiffness enters the tangent (the residual is unchanged).
    pressure_tangent: PressureTangent,
    /// A follower pressure held whatever the load factor, beside λ times the model's.
    held_pressure: F,
}

/// The load stiffness −p ∂Q/∂x of a follower pressure in the tangent: exact (the non-symmetric
/// AD/closed-form term), its symmetric part (what codes that need a symmetric tangent use), or
/// none (the dead-load tangent). The residual always carries the follower load; only Newton's
/// convergence changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PressureTangent {
    /// The exact ∂Q/∂x.
    #[default]
    Exact,
    /// ½(∂Q/∂x + ∂Q/∂xᵀ), element by element.
    Symmetrised,
    /// Omitted.
    None,
}

/// The free–free CSC pattern of a mesh, each element's scatter positions, the transpose map
/// and the element colouring.
struct Pattern {
    symbolic: SymbolicSparseColMat<usize>,
    scatter: Vec<u32>,
    transpose: Vec<u32>,
    colors: Vec<Vec<u32>>,
}

fn analyse<const N: usize>(
    connectivity: &[[usize; N]],
    dofs: &DofMap,
) -> Result<Pattern, AssemblyError> {
    let ndof = dofs.equation.len();
    let n = dofs.free.len();
    let ne = connectivity.len();
    for (element, conn) in connectivity.iter().enumerate() {
        if let Some(&dof) = conn.iter().find(|&&d| d >= ndof) {
            return Err(AssemblyError::DofOutOfRange { element, dof, ndof });
        }
    }
    // free dof → elements (CSR)
    let adj = adjacency(connectivity, &dofs.equation, n);
    let (start, elems) = (&adj.start, &adj.cells);
    // rows of column j: the free dofs of every element at j
    let rows_of = |j: usize| -> Vec<usize> {
        let mut rows: Vec<usize> = elems[start[j]..start[j + 1]]
            .iter()
            .flat_map(|&e| connectivity[e as usize].iter())
            .filter_map(|&d| dofs.equation[d])
            .collect();
        rows.sort_unstable();
        rows.dedup();
        rows
    };
    let columns: Vec<Vec<usize>> = if ne >= PARALLEL_THRESHOLD {
        (0..n).into_par_iter().map(rows_of).collect()
    } else {
        (0..n).map(rows_of).collect()
    };
    let mut col_ptr = Vec::with_capacity(n + 1);
    col_ptr.push(0usize);
    for c in &columns {
        col_ptr.push(col_ptr.last().copied().unwrap_or(0) + c.len());
    }
    let nnz = col_ptr[n];
    if nnz >= NONE as usize {
        return Err(AssemblyError::TooManyNonZeros {
            nnz,
            max: NONE as usize - 1,
        });
    }
    let mut row_idx = Vec::with_capacity(nnz);
    for c in columns {
        row_idx.extend_from_slice(&c);
    }
    let find = |i: usize, j: usize| -> u32 {
        let col = &row_idx[col_ptr[j]..col_ptr[j + 1]];
        // present by construction: i and j share an element
        (col_ptr[j] + col.binary_search(&i).unwrap_or(0)) as u32
    };
    let block = |conn: &[usize; N]| -> Vec<u32> {
        let mut out = vec![NONE; N * N];
        for b in 0..N {
            if let Some(j) = dofs.equation[conn[b]] {
                for a in 0..N {
                    if let Some(i) = dofs.equation[conn[a]] {
                        out[b * N + a] = find(i, j);
                    }
                }
            }
        }
        out
    };
    let scatter: Vec<u32> = if ne >= PARALLEL_THRESHOLD {
        connectivity.par_iter().flat_map_iter(block).collect()
    } else {
        connectivity.iter().flat_map(block).collect()
    };
    let transpose = crate::solve::symmetry::transpose_map(
        faer::sparse::SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx),
        ne >= PARALLEL_THRESHOLD,
    );
    // blocks of BLOCK consecutive elements (neighbours in the mesh numbering, so a block's
    // writes stay in cache), coloured greedily: no two blocks of one colour share a free dof
    let colors = if ne >= PARALLEL_THRESHOLD {
        colour_blocks(connectivity, &dofs.equation, &adj, BLOCK)
    } else {
        Vec::new()
    };
    // SAFETY of the construction: column pointers are non-decreasing and rows sorted, unique
    let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
    Ok(Pattern {
        symbolic,
        scatter,
        transpose,
        colors,
    })
}

impl<'m, F: Float, M: Sync, E: Element<F, M, N>, const N: usize> Assembler<'m, F, E, M, N> {
    /// Check the model, number the dofs and analyse the tangent's sparsity pattern.
    ///
    /// Errors: a connectivity, constraint or frame index out of range, a dof constrained twice
    /// to different values, as many elements as connectivity rows not given, a non-finite
    /// reference position, pressure or prescribed displacement, invalid element data
    /// ([`Element::validate`]), or more than 4·10⁹ tangent non-zeros.
    pub fn new(model: &'m Model<F, E, M, N>) -> Result<Self, AssemblyError> {
        Self::with_frames(model, &[])
    }

    /// The same as [`Self::new`]; kept for callers written when `new` panicked.
    pub fn try_new(model: &'m Model<F, E, M, N>) -> Result<Self, AssemblyError> {
        Self::with_frames(model, &[])
    }

    /// As [`Self::new`], with the dof pairs (a, b) of some nodes expressed in a frame rotated by
    /// β about the third axis (ũ_a along (cos β, sin β), ũ_b along (−sin β, cos β)); the model's
    /// constraints then act on ũ — e.g. ũ_b = 0 on a symmetry plane at angle β.
    pub fn with_frames(
        model: &'m Model<F, E, M, N>,
        frames: &[(usize, usize, F)],
    ) -> Result<Self, AssemblyError> {
        Self::hold(Held::Borrowed(model), frames)
    }

    /// As [`Self::with_frames`] for a model the assembler keeps: no borrow lifetime, so the
    /// assembler can be returned, stored and moved (what the model builder hands to users).
    pub fn owned(
        model: Model<F, E, M, N>,
        frames: &[(usize, usize, F)],
    ) -> Result<Assembler<'static, F, E, M, N>, AssemblyError>
    where
        F: 'static,
        E: 'static,
        M: 'static,
    {
        Assembler::hold(Held::Owned(Box::new(model)), frames)
    }

    fn hold(
        held: Held<'m, Model<F, E, M, N>>,
        frames: &[(usize, usize, F)],
    ) -> Result<Self, AssemblyError> {
        let model: &Model<F, E, M, N> = &held;
        check_model(model)?;
        let ndof = model.x_ref.len();
        for (frame, &(a, b, beta)) in frames.iter().enumerate() {
            if a >= ndof || b >= ndof || a == b {
                return Err(AssemblyError::FrameOutOfRange { frame, a, b, ndof });
            }
            if !beta.is_finite() {
                return Err(AssemblyError::NonFinite {
                    what: "angle of rotated frame",
                    index: frame,
                    value: beta.as_f64(),
                });
            }
        }
        let rotations: Vec<(usize, usize, F, F)> = frames
            .iter()
            .map(|&(a, b, beta)| (a, b, beta.cos(), beta.sin()))
            .collect();
        // none at all without rotated frames (not an empty list per element: 16 MB at 1 M dofs)
        let element_rotations = model
            .connectivity
            .iter()
            .take(if rotations.is_empty() { 0 } else { usize::MAX })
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
        let dofs = DofMap::new(model.x_ref.len(), &model.constraints)?;
        let Pattern {
            symbolic,
            scatter,
            transpose,
            colors,
        } = analyse(&model.connectivity, &dofs)?;
        let mut history_offsets = Vec::with_capacity(model.elements.len() + 1);
        let mut virgin = Vec::new();
        history_offsets.push(0);
        for e in &model.elements {
            let len = e.history_len(&model.material);
            virgin.extend(std::iter::repeat_n(e.initial_state(&model.material), len));
            history_offsets.push(virgin.len());
        }
        let ndof = model.x_ref.len();
        let mut this = Self {
            history_offsets,
            virgin,
            model: held,
            dofs,
            metric: None,
            pattern: Arc::new(symbolic),
            recycler: Arc::default(),
            scatter,
            transpose,
            colors,
            prescribed: vec![F::zero(); ndof],
            rotations,
            element_rotations,
            pressure_tangent: PressureTangent::Exact,
            held_pressure: F::zero(),
        };
        for &(d, v) in &this.dofs.fixed {
            this.prescribed[d] = F::of(v);
        }
        let model = this.model();
        let x0 = &model.x_ref;
        let mut vals = vec![F::zero(); this.nnz()];
        for (idx, (e, conn)) in model.elements.iter().zip(&model.connectivity).enumerate() {
            let xe = SVector::<F, N>::from_fn(|i, _| x0[conn[i]]);
            match e.metric_hessian(&xe) {
                Some(mut g) => {
                    this.rotate_block(this.element_rotation(idx), None, Some(&mut g));
                    let pos = &this.scatter[idx * N * N..(idx + 1) * N * N];
                    for (p, v) in pos.iter().zip(g.as_slice()) {
                        if *p != NONE {
                            vals[*p as usize] += *v;
                        }
                    }
                }
                None => return Ok(this),
            }
        }
        this.metric = Some(Tangent::new(this.pattern.clone(), vals));
        Ok(this)
    }

    /// The model assembled.
    pub fn model(&self) -> &Model<F, E, M, N> {
        &self.model
    }

    /// Choose the follower-pressure stiffness of the tangent (default [`PressureTangent::Exact`]).
    pub fn set_pressure_tangent(&mut self, mode: PressureTangent) {
        self.pressure_tangent = mode;
    }

    /// Hold a follower pressure and the displacements of constrained dofs at their values at
    /// every load factor: the pressure acts as p_held + λ·p (its load stiffness with it) and the
    /// dofs move to ū_held + λ·ū, while the path's load vector q = −∂R/∂λ sees only the
    /// ramped parts — a prestress kept while another load ramps. A non-finite pressure, or a
    /// held displacement on a free dof, is an error (see [`DofMap::hold`]).
    pub fn set_held(
        &mut self,
        pressure: F,
        displacements: &[(usize, f64)],
    ) -> Result<(), AssemblyError> {
        if !pressure.is_finite() {
            return Err(AssemblyError::NonFinite {
                what: "held pressure",
                index: 0,
                value: pressure.as_f64(),
            });
        }
        self.dofs.hold(displacements)?;
        self.held_pressure = pressure;
        Ok(())
    }

    /// The follower pressure at load factor λ: λ·p + p_held.
    fn pressure_at(&self, lambda: F) -> F {
        self.model().pressure * lambda + self.held_pressure
    }

    /// The CSC pattern of the tangent.
    pub fn pattern(&self) -> faer::sparse::SymbolicSparseColMatRef<'_, usize> {
        self.pattern.as_ref().as_ref()
    }

    /// The shared CSC pattern of the tangent (what every evaluation's [`Tangent`] holds).
    pub fn shared_pattern(&self) -> &crate::solve::Pattern {
        &self.pattern
    }

    /// Number of stored non-zeros of the tangent.
    pub fn nnz(&self) -> usize {
        self.pattern().row_idx().len()
    }

    /// Number of block colours of the parallel loop (0 when the loop is sequential).
    pub fn colors(&self) -> usize {
        self.colors.len()
    }

    /// Bytes held by the assembler's mesh-sized tables (pattern, scatter positions, transpose
    /// map, colours, metric), for memory accounting.
    pub fn table_bytes(&self) -> usize {
        let idx = std::mem::size_of::<usize>();
        let pattern = (self.pattern().col_ptr().len() + self.pattern().row_idx().len()) * idx;
        let metric = self
            .metric
            .as_ref()
            .map(|g| std::mem::size_of_val(g.val()))
            .unwrap_or(0);
        pattern
            + 4 * (self.scatter.len()
                + self.transpose.len()
                + self.colors.iter().map(Vec::len).sum::<usize>())
            + metric
    }

    /// The rotated pairs of element `idx`, as its local indices.
    fn element_rotation(&self, idx: usize) -> &[(usize, usize, F, F)] {
        self.element_rotations.get(idx).map_or(&[], Vec::as_slice)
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

    /// Full displacement vector (all dofs) from the free unknowns at load factor λ.
    ///
    /// # Panics
    /// If `u` has fewer entries than the model has unknowns (the evaluations check this and
    /// return [`ElementError::Unknowns`] instead).
    pub fn full_displacement(&self, u: &[F], lambda: F) -> Vec<F> {
        let mut full = self.dofs.expand(u, lambda);
        // rotated frames: u = Tᵀ ũ
        for &(a, b, c, s) in &self.rotations {
            let (ua, ub) = (full[a], full[b]);
            full[a] = c * ua - s * ub;
            full[b] = s * ua + c * ub;
        }
        full
    }

    /// Current positions x = X + u of all dofs.
    ///
    /// # Panics
    /// As [`Self::full_displacement`].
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

    /// Check that a displacement vector has one entry per unknown.
    fn check_unknowns(&self, u: &[F]) -> Result<(), ElementError> {
        let expected = self.dofs.free.len();
        if u.len() == expected {
            Ok(())
        } else {
            Err(ElementError::Unknowns {
                expected,
                got: u.len(),
            })
        }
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
        self.check_unknowns(u)?;
        self.check_history(history)?;
        let full = self.full_displacement(u, lambda);
        let mut next = history.to_vec();
        let model = self.model();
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
            model.elements[idx]
                .advance(
                    &model.material,
                    &xr,
                    &ue,
                    self.element_history(history, idx),
                    dt,
                    out,
                )
                .map_err(|source| ElementError::kernel(idx, source))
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
        self.check_unknowns(u)?;
        let full = self.full_displacement(u, lambda);
        let x: Vec<F> = self
            .model()
            .x_ref
            .iter()
            .zip(&full)
            .map(|(a, b)| *a + *b)
            .collect();
        let mut out = vec![F::zero(); x.len()];
        let p = self.pressure_at(lambda);
        for (idx, (e, conn)) in self
            .model
            .elements
            .iter()
            .zip(&self.model().connectivity)
            .enumerate()
        {
            let xe = SVector::<F, N>::from_fn(|i, _| x[conn[i]]);
            let xr = SVector::<F, N>::from_fn(|i, _| self.model().x_ref[conn[i]]);
            let ue = SVector::<F, N>::from_fn(|i, _| full[conn[i]]);
            let (_, mut f, _) = e
                .internal(
                    &self.model().material,
                    &xr,
                    &ue,
                    self.element_history(&self.virgin, idx),
                    F::zero(),
                )
                .map_err(|source| ElementError::kernel(idx, source))?;
            let mut q = if p != F::zero() {
                e.pressure_load(&xe).0
            } else {
                SVector::zeros()
            };
            let rot = self.element_rotation(idx);
            self.rotate_block(rot, Some(&mut f), None);
            self.rotate_block(rot, Some(&mut q), None);
            for a in 0..N {
                out[conn[a]] += f[a] - q[a] * p;
            }
        }
        Ok(out)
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

    fn residual_only(&self, u: &[F], lambda: F) -> Result<Vec<F>, ElementError> {
        self.residual(u, lambda).map(|r| r.residual)
    }

    fn metric(&self) -> Option<&Tangent<F>> {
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

/// Where one evaluation accumulates (pointers into vectors owned by the caller).
#[derive(Clone, Copy)]
struct Sinks<'a, F> {
    r: Shared<F>,
    magnitude: Shared<f64>,
    internal: Shared<f64>,
    q_ext: Shared<F>,
    dr_dlambda_fixed: Shared<F>,
    vals: Shared<F>,
    /// Per column, how much later its entries sit in `vals` than in the assembler's pattern
    /// (none: `vals` is the assembler's own pattern).
    shift: Option<&'a [usize]>,
    /// The elements' unit-pressure loads, summed (a chamber's g = ∂V/∂u), if asked for.
    unit_load: Option<Shared<F>>,
}

/// The tangent of [`Assembler::evaluate_bordered`]: the structure's block of a larger matrix
/// (one bordered by the pressures of gas chambers, `crate::gas`), and a follower pressure over
/// the part's own elements beside the model's (a sealed chamber's gauge pressure).
pub struct Bordered<'a, F> {
    /// The larger matrix's values, zero on entry; the structure's entries are added in.
    pub vals: &'a mut [F],
    /// Per free unknown j: where column j's structural entries start in `vals`, less where they
    /// start in the assembler's own pattern (the border entries of earlier columns).
    pub shift: &'a [usize],
    /// The chamber's gauge pressure, acting on every element with its exact load stiffness.
    pub pressure: F,
}

/// What [`Assembler::evaluate_bordered`] returns beside the tangent values it wrote.
#[derive(Debug, Clone)]
pub struct BorderedEvaluation<F> {
    /// R at the free unknowns, the chamber's pressure load included.
    pub residual: Vec<F>,
    /// q = −∂R/∂λ (the chamber's pressure is held, not ramped).
    pub load: Vec<F>,
    /// Stored strain energy.
    pub energy: F,
    /// As [`Evaluation::roundoff`].
    pub roundoff: f64,
    /// As [`Evaluation::internal_magnitude`].
    pub internal_magnitude: f64,
    /// g = Σ_e Q_e at the free unknowns: the elements' loads at unit pressure, which for
    /// elements that bound a volume ([`Element::bounds_volume`]) is ∂V/∂u.
    pub unit_load: Vec<F>,
}

/// The sums of one pass over the elements.
struct Sums<F> {
    residual: Vec<F>,
    magnitude: Vec<f64>,
    internal: Vec<f64>,
    q_ext: Vec<F>,
    dr_dlambda_fixed: Vec<F>,
    unit_load: Vec<F>,
    energy: F,
}

impl<F: Float> Sums<F> {
    /// q = −∂R/∂λ, the roundoff bound and the internal force's magnitude.
    fn load_and_magnitudes(&self) -> (Vec<F>, f64, f64) {
        let q = self
            .q_ext
            .iter()
            .zip(&self.dr_dlambda_fixed)
            .map(|(a, b)| *a - *b)
            .collect();
        let eps = crate::scalar::epsilon::<F>();
        let roundoff = eps * self.magnitude.iter().map(|m| m * m).sum::<f64>().sqrt();
        let internal = self.internal.iter().map(|m| m * m).sum::<f64>().sqrt();
        (q, roundoff, internal)
    }
}

impl<F: Float, M: Sync, E: Element<F, M, N>, const N: usize> Assembler<'_, F, E, M, N> {
    /// Run `work` on every element and sum the energies it returns: in element order for small
    /// meshes; colour by colour, each colour in parallel chunks, for large ones. `work` may
    /// write to the entries of its own element's free dofs only.
    fn for_each_element(
        &self,
        work: impl Fn(usize) -> Result<F, ElementError> + Sync,
    ) -> Result<F, ElementError> {
        let mut energy = F::zero();
        if self.colors.is_empty() {
            for idx in 0..self.model().elements.len() {
                energy += work(idx)?;
            }
            return Ok(energy);
        }
        let ne = self.model().elements.len();
        for color in &self.colors {
            let parts: Vec<Result<F, ElementError>> = color
                .par_iter()
                .map(|&blk| {
                    let blk = blk as usize;
                    let mut s = F::zero();
                    for idx in blk * BLOCK..ne.min((blk + 1) * BLOCK) {
                        s += work(idx)?;
                    }
                    Ok(s)
                })
                .collect();
            for part in parts {
                energy += part?;
            }
        }
        Ok(energy)
    }

    /// Element block (energy, force, stiffness, unit pressure load and its stiffness), rotated.
    #[allow(clippy::too_many_arguments)]
    fn element_block(
        &self,
        idx: usize,
        x: &[F],
        full: &[F],
        history: &[E::State],
        dt: F,
        pressurised: bool,
    ) -> Result<Block<F, N>, ElementError> {
        let model = self.model();
        let e = &model.elements[idx];
        let conn = &model.connectivity[idx];
        let xe = SVector::<F, N>::from_fn(|i, _| x[conn[i]]);
        let xr = SVector::<F, N>::from_fn(|i, _| model.x_ref[conn[i]]);
        let ue = SVector::<F, N>::from_fn(|i, _| full[conn[i]]);
        // a match, not `map_err(..)?`: the latter builds a second Result around the (f, K) block
        // and copies it (measured: one extra memcpy of the block per element and evaluation)
        let (w, mut f, mut k) = match e.internal(
            &model.material,
            &xr,
            &ue,
            self.element_history(history, idx),
            dt,
        ) {
            Ok(block) => block,
            Err(source) => return Err(ElementError::kernel(idx, source)),
        };
        let (mut q, mut l) = if pressurised {
            e.pressure_load(&xe)
        } else {
            (SVector::zeros(), SMatrix::zeros())
        };
        match self.pressure_tangent {
            PressureTangent::Exact => {}
            PressureTangent::Symmetrised => l = (l + l.transpose()) * F::HALF,
            PressureTangent::None => l = SMatrix::zeros(),
        }
        let rot = self.element_rotation(idx);
        self.rotate_block(rot, Some(&mut f), Some(&mut k));
        self.rotate_block(rot, Some(&mut q), Some(&mut l));
        Ok((w, f, k, q, l))
    }

    /// Add one element block at pressure p to the global sums.
    ///
    /// # Safety
    /// The sinks point to vectors of the model's sizes (n free dofs, nnz values), and no other
    /// thread writes to the entries of this element's free dofs meanwhile (the colouring).
    unsafe fn write_block(
        &self,
        idx: usize,
        (_, f, k, q, l): &Block<F, N>,
        x: &[F],
        p: F,
        s: Sinks<'_, F>,
    ) {
        let conn = &self.model().connectivity[idx];
        let kt = k - l * p;
        let eq: [Option<usize>; N] = std::array::from_fn(|a| self.dofs.equation[conn[a]]);
        let xe: [F; N] = std::array::from_fn(|b| x[conn[b]]);
        let constrained = eq.iter().any(Option::is_none);
        for a in 0..N {
            let Some(i) = eq[a] else {
                continue;
            };
            s.r.add(i, f[a] - q[a] * p);
            // an error ε|x| in x costs |K||x|ε in force: a bound (the triangle, frustum and shell
            // kernels work from u, only the pressure load sees x; see `Evaluation::roundoff`)
            let kx: f64 = (0..N).map(|b| (kt[(a, b)] * xe[b]).as_f64().abs()).sum();
            s.magnitude
                .add(i, f[a].as_f64().abs() + (q[a] * p).as_f64().abs() + kx);
            s.internal.add(i, f[a].as_f64().abs());
            s.q_ext.add(i, q[a] * self.model().pressure);
            if let Some(g) = s.unit_load {
                g.add(i, q[a]);
            }
            if constrained {
                for b in 0..N {
                    if eq[b].is_none() {
                        // ∂R_i/∂λ through the prescribed displacement λ·ū of dof b
                        s.dr_dlambda_fixed
                            .add(i, kt[(a, b)] * self.prescribed[conn[b]]);
                    }
                }
            }
        }
        let pos = &self.scatter[idx * N * N..(idx + 1) * N * N];
        match s.shift {
            None => {
                for (p, v) in pos.iter().zip(kt.as_slice()) {
                    if *p != NONE {
                        s.vals.add(*p as usize, *v);
                    }
                }
            }
            // column-major: the entries of column b (equation j) move by shift[j]
            Some(shift) => {
                for (b, column) in kt.as_slice().chunks_exact(N).enumerate() {
                    let Some(j) = eq[b] else { continue };
                    for (p, v) in pos[b * N..(b + 1) * N].iter().zip(column) {
                        if *p != NONE {
                            s.vals.add(*p as usize + shift[j], *v);
                        }
                    }
                }
            }
        }
    }

    /// Whether assembled values are symmetric to round-off, max|K − Kᵀ| ≤ tol · max|K| (tol 1e-10
    /// in f64, 1e-5 in f32: the test of [`Evaluation::is_symmetric`]), with the transpose map.
    fn values_symmetric(&self, vals: &[F]) -> bool {
        crate::solve::symmetry::symmetric_values(vals, &self.transpose, !self.colors.is_empty())
    }

    /// Every element's block at the end of a step, scattered: the tangent's values into `vals`
    /// (the assembler's pattern, or a larger one by `shift`), the rest into the returned sums;
    /// with `chamber` = Some(p) a follower pressure p beside the model's on every element, and
    /// the elements' unit-pressure loads summed.
    fn scatter(
        &self,
        (u, lambda, history, dt): (&[F], F, &[E::State], F),
        vals: &mut [F],
        shift: Option<&[usize]>,
        chamber: Option<F>,
    ) -> Result<Sums<F>, ElementError> {
        self.check_unknowns(u)?;
        self.check_history(history)?;
        let model = self.model();
        let full = self.full_displacement(u, lambda);
        let x: Vec<F> = model
            .x_ref
            .iter()
            .zip(&full)
            .map(|(a, b)| *a + *b)
            .collect();
        let pressurised =
            model.pressure != F::zero() || self.held_pressure != F::zero() || chamber.is_some();
        let n = self.n();
        let p = match chamber {
            Some(pc) => self.pressure_at(lambda) + pc,
            None => self.pressure_at(lambda),
        };
        let mut sums = Sums {
            residual: vec![F::zero(); n],
            magnitude: vec![0.0f64; n],
            internal: vec![0.0f64; n],
            q_ext: vec![F::zero(); n],
            dr_dlambda_fixed: vec![F::zero(); n],
            unit_load: vec![F::zero(); if chamber.is_some() { n } else { 0 }],
            energy: F::zero(),
        };
        let sinks = Sinks {
            r: Shared(sums.residual.as_mut_ptr()),
            magnitude: Shared(sums.magnitude.as_mut_ptr()),
            internal: Shared(sums.internal.as_mut_ptr()),
            q_ext: Shared(sums.q_ext.as_mut_ptr()),
            dr_dlambda_fixed: Shared(sums.dr_dlambda_fixed.as_mut_ptr()),
            vals: Shared(vals.as_mut_ptr()),
            shift,
            unit_load: chamber.map(|_| Shared(sums.unit_load.as_mut_ptr())),
        };
        sums.energy = self.for_each_element(|idx| {
            let block = self.element_block(idx, &x, &full, history, dt, pressurised)?;
            // SAFETY: the vectors above have sizes n and nnz (or the shifted pattern's), and
            // `for_each_element` runs elements sharing a free dof one after another (colours),
            // never concurrently
            unsafe { self.write_block(idx, &block, &x, p, sinks) };
            Ok(block.0)
        })?;
        Ok(sums)
    }

    /// R, K and q at the end of a step of length `dt` from the committed `history` (the
    /// instantaneous response for `dt = 0`).
    pub fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &[E::State],
        dt: F,
    ) -> Result<Evaluation<F>, ElementError> {
        let mut vals = self.recycler.zeros(self.nnz());
        let sums = self.scatter((u, lambda, history, dt), &mut vals, None, None)?;
        let symmetric = self.values_symmetric(&vals);
        let (load, roundoff, internal_magnitude) = sums.load_and_magnitudes();
        Ok(Evaluation {
            residual: sums.residual,
            // the values on the model's pattern, shared (no copy of the index arrays)
            tangent: Tangent::recycled(self.pattern.clone(), vals, self.recycler.clone()),
            load,
            energy: sums.energy,
            roundoff,
            internal_magnitude,
            symmetric: std::cell::OnceCell::from(symmetric),
            bordered: 0,
        })
    }

    /// Whether a gas chamber over `cells` (the global dofs of each, in order) can be evaluated
    /// in this assembler's element loop ([`Self::evaluate_bordered`]): its elements are these
    /// cells one for one, each bounds a volume ([`Element::bounds_volume`]), no nodal frame is
    /// rotated and the pressure stiffness is exact.
    pub fn carries_chamber(&self, cells: &[&[usize]]) -> bool {
        let model = self.model();
        self.pressure_tangent == PressureTangent::Exact
            && self.rotations.is_empty()
            && model.connectivity.len() == cells.len()
            && model
                .connectivity
                .iter()
                .zip(cells)
                .all(|(c, d)| c[..] == d[..])
            && model.elements.iter().all(|e| e.bounds_volume())
    }

    /// R and q at the end of a step with a chamber's follower pressure on every element, the
    /// tangent (its load stiffness included) written into the structure's block of a bordered
    /// matrix ([`Bordered`]): one pass over the elements for the structure and its chamber, no
    /// copy of the values. The chamber's g comes back as [`BorderedEvaluation::unit_load`].
    pub fn evaluate_bordered(
        &self,
        u: &[F],
        lambda: F,
        history: &[E::State],
        dt: F,
        into: Bordered<'_, F>,
    ) -> Result<BorderedEvaluation<F>, ElementError> {
        let sums = self.scatter(
            (u, lambda, history, dt),
            into.vals,
            Some(into.shift),
            Some(into.pressure),
        )?;
        let (load, roundoff, internal_magnitude) = sums.load_and_magnitudes();
        Ok(BorderedEvaluation {
            residual: sums.residual,
            load,
            energy: sums.energy,
            roundoff,
            internal_magnitude,
            unit_load: sums.unit_load,
        })
    }

    /// R and the energy alone at the end of a step (no tangent assembled): for line searches
    /// and energy checks. The element kernels still form their stiffness (the [`Element`] trait
    /// has one entry point); the scatter of K, the load stiffness and the pattern copy are saved.
    pub fn residual_step(
        &self,
        u: &[F],
        lambda: F,
        history: &[E::State],
        dt: F,
    ) -> Result<ResidualEvaluation<F>, ElementError> {
        self.check_unknowns(u)?;
        self.check_history(history)?;
        let model = self.model();
        let full = self.full_displacement(u, lambda);
        let x: Vec<F> = model
            .x_ref
            .iter()
            .zip(&full)
            .map(|(a, b)| *a + *b)
            .collect();
        let pressurised = model.pressure != F::zero() || self.held_pressure != F::zero();
        let p = self.pressure_at(lambda);
        let mut r = vec![F::zero(); self.n()];
        let rp = Shared(r.as_mut_ptr());
        let energy = self.for_each_element(|idx| {
            let e = &model.elements[idx];
            let conn = &model.connectivity[idx];
            let xr = SVector::<F, N>::from_fn(|i, _| model.x_ref[conn[i]]);
            let ue = SVector::<F, N>::from_fn(|i, _| full[conn[i]]);
            let (w, mut f, _) = e
                .internal(
                    &model.material,
                    &xr,
                    &ue,
                    self.element_history(history, idx),
                    dt,
                )
                .map_err(|source| ElementError::kernel(idx, source))?;
            let mut q = if pressurised {
                e.pressure_load(&SVector::<F, N>::from_fn(|i, _| x[conn[i]]))
                    .0
            } else {
                SVector::zeros()
            };
            let rot = self.element_rotation(idx);
            self.rotate_block(rot, Some(&mut f), None);
            self.rotate_block(rot, Some(&mut q), None);
            for a in 0..N {
                if let Some(i) = self.dofs.equation[conn[a]] {
                    // SAFETY: i < n, and elements sharing a free dof never run concurrently
                    unsafe { rp.add(i, f[a] - q[a] * p) };
                }
            }
            Ok(w)
        })?;
        Ok(ResidualEvaluation {
            residual: r,
            energy,
        })
    }

    /// [`Self::residual_step`] of the virgin history (the instantaneous response).
    pub fn residual(&self, u: &[F], lambda: F) -> Result<ResidualEvaluation<F>, ElementError> {
        self.residual_step(u, lambda, &self.virgin, F::zero())
    }
}
