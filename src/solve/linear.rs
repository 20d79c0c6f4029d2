//! Sparse linear solves of the tangent system, on faer.
//!
//! The symbolic factorisations are computed once per sparsity pattern and reused across Newton
//! iterations and path steps (a solver that meets a different pattern analyses it afresh). A
//! symmetric tangent (the assembled follower-pressure stiffness is symmetric when the boundary is
//! fixed) is factored as L D Lᵀ under a fill-reducing ordering ([`Ordering`]: AMD, or METIS's
//! nested dissection for large systems),
//! simplicial or supernodal as faer judges from the flop count, in parallel (rayon) for large
//! systems. Its diagonal D gives the tangent's inertia — the number of negative pivots is the
//! number of negative eigenvalues (Sylvester), the stability indicator along a path. A
//! non-symmetric tangent, or one whose L D Lᵀ meets a zero pivot, falls back to sparse LU with
//! partial pivoting, unless the caller asks for the symmetric factorisation only
//! ([`LinearSolver::factor_symmetric`]: Newton's damped start prefers K + μG to an LU of a
//! singular K).
use crate::scalar::Float;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Par, Side};

/// Systems with at least this many equations are factored and solved in parallel.
const PARALLEL_MIN: usize = 20_000;

/// Below this many equations [`Storage::Auto`] factors column by column.
const SUPERNODAL_MIN: usize = 1000;

/// From this many equations [`Ordering::Auto`] orders by METIS instead of AMD.
const METIS_MIN: usize = 50_000;

/// Fill-reducing ordering of the symmetric factorisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ordering {
    /// AMD below 50 000 equations, METIS from there on (fewer factor entries on large meshes:
    /// −23 % at 119 k dofs on the issue-9 membrane; at small sizes AMD's fill is lower).
    #[default]
    Auto,
    /// Approximate minimum degree (faer's AMD).
    Amd,
    /// The equation numbering as it is (for a mesh numbered row by row: a band).
    Natural,
    /// METIS's nested dissection on the node graph (faer has no graph partitioner).
    Metis,
}

/// Linear-algebra failures.
#[derive(Debug, Clone, thiserror::Error)]
pub enum LinearError {
    /// The tangent is singular to working precision (LU found no usable pivot, or the solution
    /// is not finite).
    #[error("singular tangent matrix ({n} equations): the model is unconstrained or at a critical point")]
    Singular { n: usize },
    /// The matrix or the right-hand side holds a NaN or an infinity (`what` says which, `index`
    /// the first equation where it sits): a non-finite input reached the model — a NaN
    /// pressure, load, material constant or displacement — or the state overflowed. Detected
    /// before factorisation; not a singular matrix.
    #[error("non-finite entry in the {what} at equation {index} (a NaN or infinite input reached the model)")]
    NonFinite { what: &'static str, index: usize },
    /// faer reported a structural or allocation error.
    #[error("sparse factorisation failed: {0}")]
    Faer(String),
}

/// [`LinearError::NonFinite`] at the first column of `k` holding a NaN or an infinity.
fn check_matrix<F: Float>(k: SparseColMatRef<'_, usize, F>) -> Result<(), LinearError> {
    let (cp, vals) = (k.col_ptr(), k.val());
    match vals.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(p) => Err(LinearError::NonFinite {
            what: "matrix",
            // the column holding value p: the last j with col_ptr[j] ≤ p
            index: cp.partition_point(|&c| c <= p).saturating_sub(1),
        }),
    }
}

/// The inertia of a symmetric tangent: counts of negative and zero pivots of L D Lᵀ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Inertia {
    /// Number of negative eigenvalues.
    pub negative: usize,
    /// Number of pivots that are zero to round-off (|d| ≤ 1e-13·max|d| in f64).
    pub zero: usize,
}

/// Which factorisation a solve used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Factorization {
    /// L D Lᵀ of a symmetric tangent (inertia known).
    Ldlt,
    /// LU with partial pivoting (non-symmetric or LDLᵀ broke down; inertia unknown).
    Lu,
}

enum Factor<F: Float> {
    Ldlt(Vec<F>),
    // boxed: faer's LU is large beside the L D Lᵀ values
    Lu(Box<Lu<usize, F>>),
}

/// A factored tangent, ready for any number of right-hand sides.
pub struct Factored<'a, F: Float> {
    solver: &'a LinearSolver,
    factor: Factor<F>,
    /// Inertia when the factorisation was L D Lᵀ.
    pub inertia: Option<Inertia>,
    n: usize,
    /// The factored matrix itself, for the backward-error check of each solve.
    matrix: SparseColMatRef<'a, usize, F>,
}

/// Storage of the L D Lᵀ factor: faer's choice from the flop count, or forced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Storage {
    /// Supernodal where the factor is dense enough to pay for blocks (faer's flop-count test),
    /// simplicial below a thousand equations.
    #[default]
    Auto,
    /// Column by column.
    Simplicial,
    /// Dense blocks of columns with the same pattern.
    Supernodal,
}

/// Reusable symbolic factorisations for one sparsity pattern.
#[derive(Default)]
pub struct LinearSolver {
    ordering: Ordering,
    storage: Storage,
    /// (n, nnz) of the analysed pattern and its symbolic L D Lᵀ.
    ldlt: Option<((usize, usize), SymbolicCholesky<usize>)>,
    lu: Option<((usize, usize), SymbolicLu<usize>)>,
}

/// What the symbolic L D Lᵀ analysis found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymbolicInfo {
    /// Stored entries of L.
    pub factor_nnz: usize,
    /// Whether faer chose the supernodal (blocked) factorisation.
    pub supernodal: bool,
}

fn parallelism(n: usize) -> Par {
    if n >= PARALLEL_MIN && rayon::current_num_threads() > 1 {
        Par::rayon(0)
    } else {
        Par::Seq
    }
}

fn key<F>(k: SparseColMatRef<'_, usize, F>) -> (usize, usize) {
    (k.nrows(), k.row_idx().len())
}

impl LinearSolver {
    /// A solver with no symbolic analysis yet (made on first use), [`Ordering::Auto`].
    pub fn new() -> Self {
        Self::default()
    }

    /// A solver with the given fill-reducing ordering.
    pub fn with_ordering(ordering: Ordering) -> Self {
        Self {
            ordering,
            ..Self::default()
        }
    }

    /// A solver with the given ordering and factor storage.
    pub fn with_options(ordering: Ordering, storage: Storage) -> Self {
        Self {
            ordering,
            storage,
            ..Self::default()
        }
    }

    /// Factor `k`; `symmetric` says whether L D Lᵀ may be tried (LU if not, or if it breaks down).
    /// A NaN or infinite entry is [`LinearError::NonFinite`], found before factorisation.
    pub fn factor<'a, F: Float>(
        &'a mut self,
        k: SparseColMatRef<'a, usize, F>,
        symmetric: bool,
    ) -> Result<Factored<'a, F>, LinearError> {
        check_matrix(k)?;
        if symmetric {
            if let Some((values, inertia)) = self.try_ldlt(k)? {
                return Ok(self.ldlt_factored(k, values, inertia));
            }
        }
        self.lu(k)
    }

    /// Factor a symmetric `k` by L D Lᵀ only: a zero pivot is reported as
    /// [`LinearError::Singular`] instead of falling back to LU.
    pub fn factor_symmetric<'a, F: Float>(
        &'a mut self,
        k: SparseColMatRef<'a, usize, F>,
    ) -> Result<Factored<'a, F>, LinearError> {
        check_matrix(k)?;
        match self.try_ldlt(k)? {
            Some((values, inertia)) => Ok(self.ldlt_factored(k, values, inertia)),
            None => Err(LinearError::Singular { n: k.nrows() }),
        }
    }

    /// The symbolic L D Lᵀ analysis of `k`'s pattern (made now if not yet).
    pub fn analyse<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<SymbolicInfo, LinearError> {
        let sym = self.symbolic_ldlt(k)?;
        Ok(SymbolicInfo {
            factor_nnz: sym.len_val(),
            supernodal: matches!(sym.raw(), SymbolicCholeskyRaw::Supernodal(_)),
        })
    }

    fn ldlt_factored<'a, F: Float>(
        &'a self,
        k: SparseColMatRef<'a, usize, F>,
        values: Vec<F>,
        inertia: Inertia,
    ) -> Factored<'a, F> {
        Factored {
            solver: self,
            factor: Factor::Ldlt(values),
            inertia: Some(inertia),
            n: k.nrows(),
            matrix: k,
        }
    }

    fn lu<'a, F: Float>(
        &'a mut self,
        k: SparseColMatRef<'a, usize, F>,
    ) -> Result<Factored<'a, F>, LinearError> {
        let n = k.nrows();
        if self.lu.as_ref().map(|(key, _)| *key) != Some(key(k)) {
            let s = SymbolicLu::try_new(k.symbolic())
                .map_err(|e| LinearError::Faer(format!("{e:?}")))?;
            self.lu = Some((key(k), s));
        }
        let symbolic = self.lu.as_ref().expect("set above").1.clone();
        let lu = Lu::try_new_with_symbolic(symbolic, k).map_err(|_| LinearError::Singular { n })?;
        Ok(Factored {
            solver: self,
            factor: Factor::Lu(Box::new(lu)),
            inertia: None,
            n,
            matrix: k,
        })
    }

    fn symbolic_ldlt<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<&SymbolicCholesky<usize>, LinearError> {
        if self.ldlt.as_ref().map(|(key, _)| *key) != Some(key(k)) {
            // the natural and METIS orders as explicit permutations (faer's `Identity` skips
            // the step that reads only the `side` triangle of a full symmetric matrix)
            let chosen = match self.ordering {
                Ordering::Auto if k.nrows() >= METIS_MIN => Ordering::Metis,
                Ordering::Auto => Ordering::Amd,
                other => other,
            };
            let fwd: Vec<usize> = match chosen {
                Ordering::Natural => (0..k.nrows()).collect(),
                Ordering::Metis => metis_order(k.symbolic())?,
                Ordering::Amd | Ordering::Auto => Vec::new(),
            };
            let mut inv = vec![0usize; fwd.len()];
            for (new, &old) in fwd.iter().enumerate() {
                inv[old] = new;
            }
            let ordering = match chosen {
                Ordering::Amd | Ordering::Auto => SymmetricOrdering::Amd,
                _ => SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(
                    &fwd,
                    &inv,
                    k.nrows(),
                )),
            };
            let params = CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: match self.storage {
                    // small systems: the blocked factorisation's set-up costs more than it saves
                    Storage::Auto if k.nrows() < SUPERNODAL_MIN => {
                        SupernodalThreshold::FORCE_SIMPLICIAL
                    }
                    Storage::Auto => SupernodalThreshold::AUTO,
                    Storage::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
                    Storage::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
                },
                ..Default::default()
            };
            let s = factorize_symbolic_cholesky(k.symbolic(), Side::Upper, ordering, params)
                .map_err(|e| LinearError::Faer(format!("{e:?}")))?;
            self.ldlt = Some((key(k), s));
        }
        Ok(&self.ldlt.as_ref().expect("set above").1)
    }

    fn try_ldlt<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<Option<(Vec<F>, Inertia)>, LinearError> {
        let n = k.nrows();
        let sym = self.symbolic_ldlt(k)?;
        let mut values = Vec::new();
        values.try_reserve_exact(sym.len_val()).map_err(|_| {
            LinearError::Faer(format!("no memory for {} factor entries", sym.len_val()))
        })?;
        values.resize(sym.len_val(), F::zero());
        let par = parallelism(n);
        let req = sym.factorize_numeric_ldlt_scratch::<F>(par, Default::default());
        let mut buf = MemBuffer::try_new(req)
            .map_err(|_| LinearError::Faer("no memory for the factorisation workspace".into()))?;
        let res = sym.factorize_numeric_ldlt(
            &mut values,
            k,
            Side::Upper,
            LdltRegularization::default(),
            par,
            MemStack::new(&mut buf),
            Default::default(),
        );
        drop(buf);
        if res.is_err() {
            return Ok(None);
        }
        let d: Vec<f64> = match sym.raw() {
            // simplicial storage: column j of L starts with its diagonal entry, which holds d_j
            SymbolicCholeskyRaw::Simplicial(s) => {
                let col_ptr = s.col_ptr();
                (0..n).map(|j| values[col_ptr[j]].as_f64()).collect()
            }
            // supernodal storage: supernode s is a column-major block of (pattern + width) rows
            // and `width` columns whose square top holds L's unit diagonal block with D on it
            SymbolicCholeskyRaw::Supernodal(s) => {
                let (begin, end) = (s.supernode_begin(), s.supernode_end());
                let val_ptr = s.col_ptr_for_val();
                let mut d = Vec::with_capacity(n);
                for sn in 0..s.n_supernodes() {
                    let width = end[sn] - begin[sn];
                    let rows = (val_ptr[sn + 1] - val_ptr[sn]) / width.max(1);
                    for jj in 0..width {
                        d.push(values[val_ptr[sn] + jj * rows + jj].as_f64());
                    }
                }
                d
            }
        };
        let dmax = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !dmax.is_finite() {
            return Ok(None);
        }
        let eps = crate::scalar::tolerance::<F>(1e-6, 1e-13) * dmax;
        let zero = d.iter().filter(|x| x.abs() <= eps).count();
        if zero > 0 {
            // L D Lᵀ without pivoting is unreliable at a (near-)zero pivot
            return Ok(None);
        }
        let negative = d.iter().filter(|x| **x < 0.0).count();
        Ok(Some((values, Inertia { negative, zero })))
    }
}

impl<F: Float> Factored<'_, F> {
    /// Which factorisation this is.
    pub fn kind(&self) -> Factorization {
        match self.factor {
            Factor::Ldlt(_) => Factorization::Ldlt,
            Factor::Lu(_) => Factorization::Lu,
        }
    }

    /// Solve K x = b in place (b overwritten by x); errors if the result is not finite or does not
    /// satisfy the system (LU of an exactly singular matrix returns finite garbage: the backward
    /// error |K x − b| / (|K|∞|x| + |b|) tells, checked against 1e-8 in f64, 1e-3 in f32).
    pub fn solve_in_place(&self, b: &mut [F]) -> Result<(), LinearError> {
        let n = self.n;
        if let Some(index) = b.iter().position(|v| !v.is_finite()) {
            return Err(LinearError::NonFinite {
                what: "right-hand side",
                index,
            });
        }
        let rhs_copy = b.to_vec();
        let rhs = MatMut::from_column_major_slice_mut(b, n, 1);
        match &self.factor {
            Factor::Ldlt(values) => {
                let sym = &self.solver.ldlt.as_ref().expect("factored").1;
                let par = parallelism(n);
                let req = sym.solve_in_place_scratch::<F>(1, par);
                let mut buf = MemBuffer::new(req);
                LdltRef::new(sym, values).solve_in_place_with_conj(
                    Conj::No,
                    rhs,
                    par,
                    MemStack::new(&mut buf),
                );
            }
            Factor::Lu(lu) => lu.solve_in_place(rhs),
        }
        if !b.iter().all(|x| x.is_finite()) {
            return Err(LinearError::Singular { n });
        }
        let k = self.matrix;
        let mut kx = rhs_copy.iter().map(|v| -v.as_f64()).collect::<Vec<f64>>();
        let mut kmax = 0.0f64;
        for j in 0..n {
            for p in k.col_ptr()[j]..k.col_ptr()[j + 1] {
                let v = k.val()[p].as_f64();
                kmax = kmax.max(v.abs());
                kx[k.row_idx()[p]] += v * b[j].as_f64();
            }
        }
        let err = kx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let xmax = b.iter().fold(0.0f64, |m, v| m.max(v.as_f64().abs()));
        let bmax = rhs_copy.iter().fold(0.0f64, |m, v| m.max(v.as_f64().abs()));
        let tol = crate::scalar::tolerance::<F>(1e-3, 1e-8);
        if err <= tol * (kmax * xmax * (n as f64).sqrt() + bmax) {
            Ok(())
        } else {
            Err(LinearError::Singular { n })
        }
    }

    /// Solve K x = b, returning x.
    pub fn solve(&self, b: &[F]) -> Result<Vec<F>, LinearError> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x)?;
        Ok(x)
    }
}

/// METIS's nested dissection (`METIS_NodeND`) of a symmetric pattern, on the graph of its
/// supervariables: runs of consecutive equations with the same column pattern (the dofs of one
/// node) become one vertex weighted by its size. Returns `order[new] = old`.
fn metis_order(
    pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>,
) -> Result<Vec<usize>, LinearError> {
    let n = pattern.ncols();
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    let col = |j: usize| &ri[cp[j]..cp[j + 1]];
    let mut group = vec![0usize; n];
    let mut members: Vec<(usize, usize)> = Vec::new(); // (first equation, count)
    for j in 0..n {
        if j > 0 && col(j) == col(j - 1) {
            members.last_mut().expect("j > 0").1 += 1;
        } else {
            members.push((j, 1));
        }
        group[j] = members.len() - 1;
    }
    let too_large = || LinearError::Faer("graph too large for METIS's 32-bit indices".into());
    let idx = |v: usize| metis_sys::idx_t::try_from(v).map_err(|_| too_large());
    let mut xadj = Vec::with_capacity(members.len() + 1);
    let mut adjncy = Vec::new();
    let mut vwgt = Vec::with_capacity(members.len());
    xadj.push(0);
    for (g, &(j, count)) in members.iter().enumerate() {
        let mut last = usize::MAX;
        for &i in col(j) {
            let h = group[i];
            if h != g && h != last {
                adjncy.push(idx(h)?);
                last = h;
            }
        }
        xadj.push(idx(adjncy.len())?);
        vwgt.push(idx(count)?);
    }
    let mut nv = idx(members.len())?;
    let mut perm = vec![0 as metis_sys::idx_t; members.len()];
    let mut iperm = vec![0 as metis_sys::idx_t; members.len()];
    let mut options = [0 as metis_sys::idx_t; metis_sys::METIS_NOPTIONS as usize];
    // SAFETY: the arrays have the lengths METIS_NodeND reads and writes (nv + 1, xadj[nv], nv,
    // NOPTIONS, nv, nv), and METIS keeps no pointer past the call
    let status = unsafe {
        metis_sys::METIS_SetDefaultOptions(options.as_mut_ptr());
        metis_sys::METIS_NodeND(
            &mut nv,
            xadj.as_mut_ptr(),
            adjncy.as_mut_ptr(),
            vwgt.as_mut_ptr(),
            options.as_mut_ptr(),
            perm.as_mut_ptr(),
            iperm.as_mut_ptr(),
        )
    };
    if status != metis_sys::rstatus_et_METIS_OK {
        return Err(LinearError::Faer(format!("METIS_NodeND failed ({status})")));
    }
    let mut out = Vec::with_capacity(n);
    for &v in &perm {
        let (first, count) = members[v as usize];
        out.extend(first..first + count);
    }
    Ok(out)
}
