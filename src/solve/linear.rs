//! Sparse linear solves of the tangent system, on faer.
//!
//! The symbolic factorisations are computed once per sparsity pattern and reused across Newton
//! iterations and path steps (a solver that meets a different pattern analyses it afresh). A
//! symmetric tangent (the assembled follower-pressure stiffness is symmetric when the boundary is
//! fixed) is factored as L D Lᵀ under a fill-reducing ordering ([`Ordering`], AMD by default),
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

/// Fill-reducing ordering of the symmetric factorisation (the orderings faer offers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ordering {
    /// Approximate minimum degree (faer's AMD).
    #[default]
    Amd,
    /// The equation numbering as it is (for a mesh numbered row by row: a band).
    Natural,
    /// Nested dissection by breadth-first level-set separators on the node graph (ours; faer
    /// has no graph partitioner).
    NestedDissection,
}

/// Linear-algebra failures.
#[derive(Debug, Clone, thiserror::Error)]
pub enum LinearError {
    /// The tangent is singular to working precision (LU found no usable pivot, or the solution
    /// is not finite).
    #[error("singular tangent matrix ({n} equations): the model is unconstrained or at a critical point")]
    Singular { n: usize },
    /// faer reported a structural or allocation error.
    #[error("sparse factorisation failed: {0}")]
    Faer(String),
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
    Lu(Lu<usize, F>),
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
    /// Supernodal where the factor is dense enough to pay for blocks, else simplicial.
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
    /// A solver with no symbolic analysis yet (made on first use), AMD ordering.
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
    pub fn factor<'a, F: Float>(
        &'a mut self,
        k: SparseColMatRef<'a, usize, F>,
        symmetric: bool,
    ) -> Result<Factored<'a, F>, LinearError> {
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
            factor: Factor::Lu(lu),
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
            // the natural and the nested-dissection orders as explicit permutations (faer's
            // `Identity` skips the step that reads only the `side` triangle of a full matrix)
            let fwd: Vec<usize> = match self.ordering {
                Ordering::Natural => (0..k.nrows()).collect(),
                Ordering::NestedDissection => nested_dissection(k.symbolic()),
                Ordering::Amd => Vec::new(),
            };
            let mut inv = vec![0usize; fwd.len()];
            for (new, &old) in fwd.iter().enumerate() {
                inv[old] = new;
            }
            let ordering = match self.ordering {
                Ordering::Amd => SymmetricOrdering::Amd,
                _ => SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(
                    &fwd,
                    &inv,
                    k.nrows(),
                )),
            };
            let params = CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: match self.storage {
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
        let eps = if std::mem::size_of::<F>() == 4 {
            1e-6
        } else {
            1e-13
        } * dmax;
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
        let tol = if std::mem::size_of::<F>() == 4 {
            1e-3
        } else {
            1e-8
        };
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

/// A nested-dissection elimination order of a symmetric pattern: consecutive equations with the
/// same column pattern (the dofs of one node) are merged into one vertex; each connected part is
/// split by the smallest breadth-first level set near its middle (from a pseudo-peripheral
/// vertex), the two sides are ordered first, recursively, and the separator last. Parts below
/// a few hundred vertices keep their breadth-first order. Returns `order[new] = old`.
fn nested_dissection(pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>) -> Vec<usize> {
    let n = pattern.ncols();
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    let col = |j: usize| &ri[cp[j]..cp[j + 1]];
    // supervariables: runs of consecutive columns with identical patterns
    let mut group = vec![0usize; n];
    let mut members: Vec<(usize, usize)> = Vec::new(); // (first column, count)
    for j in 0..n {
        if j > 0 && col(j) == col(j - 1) {
            group[j] = members.len() - 1;
            members.last_mut().expect("j > 0").1 += 1;
        } else {
            group[j] = members.len();
            members.push((j, 1));
        }
    }
    let m = members.len();
    // vertex graph (CSR, no self loops)
    let mut start = Vec::with_capacity(m + 1);
    let mut adj = Vec::new();
    start.push(0usize);
    for &(j, _) in &members {
        let g = group[j];
        let mut last = usize::MAX;
        for &i in col(j) {
            let h = group[i];
            if h != g && h != last {
                adj.push(h);
                last = h;
            }
        }
        start.push(adj.len());
    }
    let neighbours = |v: usize| &adj[start[v]..start[v + 1]];
    let mut mark = vec![usize::MAX; m]; // which part a vertex currently belongs to
    let mut level = vec![0usize; m];
    let mut order: Vec<usize> = Vec::with_capacity(m);
    let mut stamp = 0usize;
    // breadth-first levels of `part` from `root`, within the vertices marked `tag`
    let bfs =
        |root: usize, tag: usize, mark: &[usize], level: &mut [usize], seen: &mut Vec<usize>| {
            let mut out = vec![root];
            let mut head = 0;
            level[root] = 0;
            seen[root] = tag;
            while head < out.len() {
                let v = out[head];
                head += 1;
                for &w in neighbours(v) {
                    if mark[w] == tag && seen[w] != tag {
                        seen[w] = tag;
                        level[w] = level[v] + 1;
                        out.push(w);
                    }
                }
            }
            out
        };
    let mut seen = vec![usize::MAX; m];
    const LEAF: usize = 256;
    // work stack of parts; each entry: vertices of the part and whether its separator is placed
    enum Task {
        Split(Vec<usize>),
        Emit(Vec<usize>),
    }
    let mut stack = vec![Task::Split((0..m).collect())];
    while let Some(task) = stack.pop() {
        let part = match task {
            Task::Emit(sep) => {
                order.extend(sep);
                continue;
            }
            Task::Split(part) => part,
        };
        if part.len() <= LEAF {
            stamp += 1;
            for &v in &part {
                mark[v] = stamp;
            }
            // breadth-first order of each component
            let tag = stamp;
            for &v in &part {
                if seen[v] != tag {
                    order.extend(bfs(v, tag, &mark, &mut level, &mut seen));
                }
            }
            continue;
        }
        stamp += 1;
        let tag = stamp;
        for &v in &part {
            mark[v] = tag;
        }
        // one component from the first vertex; the rest of the part is split later
        let mut comp = bfs(part[0], tag, &mark, &mut level, &mut seen);
        if comp.len() < part.len() {
            let rest: Vec<usize> = part.iter().copied().filter(|&v| seen[v] != tag).collect();
            stack.push(Task::Split(rest));
            stack.push(Task::Split(comp));
            continue;
        }
        // pseudo-peripheral root: restart from the last vertex reached, twice
        for _ in 0..2 {
            stamp += 1;
            let t2 = stamp;
            for &v in &comp {
                mark[v] = t2;
            }
            let root = *comp.last().expect("non-empty");
            comp = bfs(root, t2, &mark, &mut level, &mut seen);
        }
        let depth = level[*comp.last().expect("non-empty")] + 1;
        if depth < 3 {
            order.extend(comp);
            continue;
        }
        let mut count = vec![0usize; depth];
        for &v in &comp {
            count[level[v]] += 1;
        }
        // the smallest level among those whose cumulative count lies within 35–65 %
        let total = comp.len();
        let mut below = 0usize;
        let mut best = (usize::MAX, depth / 2);
        for (l, &c) in count.iter().enumerate().take(depth - 1).skip(1) {
            let frac = (below + c / 2) as f64 / total as f64;
            if (0.35..=0.65).contains(&frac) && c < best.0 {
                best = (c, l);
            }
            below += c;
        }
        let cut = best.1;
        let (mut a, mut b, mut sep) = (Vec::new(), Vec::new(), Vec::new());
        for &v in &comp {
            match level[v].cmp(&cut) {
                std::cmp::Ordering::Less => a.push(v),
                std::cmp::Ordering::Greater => b.push(v),
                std::cmp::Ordering::Equal => sep.push(v),
            }
        }
        stack.push(Task::Emit(sep));
        stack.push(Task::Split(b));
        stack.push(Task::Split(a));
    }
    // expand vertices to equations
    let mut out = Vec::with_capacity(n);
    for v in order {
        let (first, count) = members[v];
        out.extend(first..first + count);
    }
    out
}
