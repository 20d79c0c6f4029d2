//! Two subtrees of the elimination tree factored at once (issue 19, item 3): tree-level
//! parallelism for a large symmetric tangent, built on faer's public sparse and dense L D Lᵀ.
//!
//! faer's supernodal loop is sequential and its `Par` acts only inside each dense supernode,
//! which on two cores costs more than it gains (at 58 k, 234 k and 1 M dofs the factorisation
//! on two threads took 1.3–2.0× as long as on one). Here METIS's top vertex separator S splits
//! the equations into two parts D₁, D₂ that share no entry, and K (permuted) is
//!
//! ```text
//!     [ A₁  0   B₁ ]
//!     [ 0   A₂  B₂ ]      S = C − B₁ᵀA₁⁻¹B₁ − B₂ᵀA₂⁻¹B₂  (dense, s × s)
//!     [ B₁ᵀ B₂ᵀ C  ]
//! ```
//!
//! Each part is closed by the separator rows it touches, S_i, with an empty diagonal block,
//!
//! ```text
//!     M_i = [ A_i  B_i ]  = L_i D_i L_iᵀ   (ordered by METIS inside D_i, S_i last),
//!           [ B_iᵀ  0  ]
//! ```
//!
//! and the two M_i are factored at the same time, each on one thread. The trailing block of
//! M_i's factor is that of T_i = −B_iᵀA_i⁻¹B_i, so T_i = L_SS D_SS L_SSᵀ comes from it by one
//! dense triangular product (no solve with A_i), and S = C + T₁ + T₂ is factored densely.
//! Inertia: In(K) = In(A₁) + In(A₂) + In(S) (Haynsworth), In(A_i) from M_i's pivots in D_i.
//!
//! A solve of K x = b is two solves with each M_i, the parts again at once:
//!
//! ```text
//!     M_i⁻¹ [b_i; 0] = [·; q_i]    ⇒  B_iᵀA_i⁻¹b_i = −T_i q_i
//!     x_S = S⁻¹(b_S + T₁q₁ + T₂q₂)
//!     M_i⁻¹ [b_i; T_i(x_S − q_i)] = [x_i; x_S]
//! ```
//!
//! (with t = T_i(x_S − q_i), M_i [p; q] = [b_i; t] gives T_i q = t − B_iᵀA_i⁻¹b_i, so q = x_S
//! and p = A_i⁻¹(b_i − B_i x_S) = x_i). Where a part has a zero pivot, T_i is singular (a
//! separator row that no part's interior determines) or S has a zero pivot, the caller factors
//! K whole.
use super::{inertia_of, numeric_pivots, spare::Spare, Inertia, LinearError};
use crate::scalar::Float;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::linalg::solvers::{Ldlt, Solve};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Accum, Conj, Mat, MatMut, Par, Side};

/// Marks the separator's own diagonal in a part's closed matrix (its value is zero).
const SEPARATOR_DIAGONAL: u32 = u32::MAX;

/// The two parts below the top separator of one sparsity pattern, analysed once.
pub(super) struct Split {
    /// Separator equations, ascending.
    separator: Vec<usize>,
    /// K's separator–separator entries of the lower triangle: (row, column) in the separator
    /// and the position in K's values.
    c_entries: Vec<(usize, usize, usize)>,
    parts: [Part; 2],
}

/// One part closed by the separator rows it touches.
struct Part {
    /// Its equations in its own numbering: the interior ascending, then the separator rows
    /// it touches, ascending.
    global: Vec<usize>,
    /// How many of them are interior.
    interior: usize,
    /// Index in [`Split::separator`] of each of its separator rows.
    separator: Vec<usize>,
    /// The upper triangle of M_i in its own numbering (32-bit indices: K's entries are fewer
    /// than 2³², which [`Split::new`] checks).
    pattern: SymbolicSparseColMat<u32>,
    /// Position in K's values of each entry of `pattern` ([`SEPARATOR_DIAGONAL`] on the
    /// separator's diagonal).
    source: Vec<u32>,
    /// M_i's symbolic L D Lᵀ, the separator rows last.
    symbolic: SymbolicCholesky<u32>,
    /// Its factor's values and faer's workspace, kept between factorisations.
    spare: Spare,
    /// The vector of M_i's values, kept between factorisations (a fresh one of this size is
    /// faulted in page by page: see `spare.rs`).
    input: Spare,
}

/// A part's factor.
struct PartFactor<F> {
    values: Vec<F>,
    /// T_i = −B_iᵀA_i⁻¹B_i, s_i × s_i, both triangles.
    t: Mat<F>,
    /// Negative pivots in the interior (the inertia of A_i).
    negative: usize,
}

/// What factoring by the parts came to.
pub(super) enum Outcome<F: Float> {
    Factored(Box<SplitFactor<F>>),
    /// A zero pivot of K's own L D Lᵀ in the parts' order (in a part's interior or in S): K
    /// breaks down as it would whole.
    Breakdown,
    /// T_i singular (a separator row that no part's interior determines): K is factored whole.
    Whole,
}

/// What factoring one part came to.
enum PartOutcome<F> {
    Factored(PartFactor<F>),
    Breakdown,
    Whole,
}

/// K factored by its two parts and the separator's dense Schur complement.
pub(super) struct SplitFactor<F: Float> {
    parts: [PartFactor<F>; 2],
    s: Ldlt<F>,
    pub(super) inertia: Inertia,
}

impl Split {
    /// The split of the symmetric pattern `k` (full, rows sorted), with each part's symbolic
    /// factor; None where METIS leaves a part or the separator empty.
    pub(super) fn new(k: SymbolicSparseColMatRef<'_, usize>) -> Result<Option<Split>, LinearError> {
        let n = k.ncols();
        if k.row_idx().len() >= u32::MAX as usize {
            return Ok(None);
        }
        let side = super::metis::metis_separator(k)?;
        let separator: Vec<usize> = (0..n).filter(|&i| side[i] == 2).collect();
        if separator.is_empty() || separator.len() * 4 > n {
            return Ok(None);
        }
        let mut in_separator = vec![usize::MAX; n];
        for (s, &i) in separator.iter().enumerate() {
            in_separator[i] = s;
        }
        let (cp, ri) = (k.col_ptr(), k.row_idx());
        let mut c_entries = Vec::new();
        for (sj, &j) in separator.iter().enumerate() {
            for p in cp[j]..cp[j + 1] {
                let si = in_separator[ri[p]];
                if si != usize::MAX && si >= sj {
                    c_entries.push((si, sj, p));
                }
            }
        }
        let mut local = vec![usize::MAX; n];
        let mut parts = Vec::with_capacity(2);
        for d in 0..2u8 {
            match Part::new(k, &side, d, &in_separator, &mut local)? {
                Some(p) => parts.push(p),
                None => return Ok(None),
            }
        }
        let parts: [Part; 2] = parts.try_into().ok().expect("two parts");
        Ok(Some(Split {
            separator,
            c_entries,
            parts,
        }))
    }

    /// Stored entries of the factor: both parts' and the dense separator's lower triangle.
    pub(super) fn factor_nnz(&self) -> usize {
        let s = self.separator.len();
        self.parts
            .iter()
            .map(|p| p.symbolic.len_val())
            .sum::<usize>()
            + s * (s + 1) / 2
    }

    /// Factor `k` (of the analysed pattern), the two parts at once.
    pub(super) fn factor<F: Float>(
        &self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<Outcome<F>, LinearError> {
        let (a, b) = rayon::join(|| self.parts[0].factor(k), || self.parts[1].factor(k));
        let (a, b) = match (a?, b?) {
            (PartOutcome::Factored(a), PartOutcome::Factored(b)) => (a, b),
            (a, b) => {
                let mut breakdown = false;
                for (part, o) in self.parts.iter().zip([a, b]) {
                    match o {
                        PartOutcome::Factored(f) => part.spare.keep_values(f.values),
                        PartOutcome::Breakdown => breakdown = true,
                        PartOutcome::Whole => {}
                    }
                }
                return Ok(if breakdown {
                    Outcome::Breakdown
                } else {
                    Outcome::Whole
                });
            }
        };
        // S = C + T₁ + T₂, its lower triangle
        let s = self.separator.len();
        let kv = k.val();
        let mut smat = Mat::<F>::zeros(s, s);
        for &(i, j, p) in &self.c_entries {
            smat[(i, j)] = kv[p];
        }
        for (part, f) in self.parts.iter().zip([&a, &b]) {
            for (lj, &sj) in part.separator.iter().enumerate() {
                for (li, &si) in part.separator.iter().enumerate().skip(lj) {
                    smat[(si, sj)] += f.t[(li, lj)];
                }
            }
        }
        let inertia = Ldlt::new(smat.as_ref(), Side::Lower).ok().and_then(|f| {
            let d: Vec<f64> = (0..s).map(|i| f.D()[i].as_f64()).collect();
            inertia_of::<F>(&d).map(|i| (f, i))
        });
        let Some((s_factor, s_inertia)) = inertia else {
            self.parts[0].spare.keep_values(a.values);
            self.parts[1].spare.keep_values(b.values);
            return Ok(Outcome::Breakdown);
        };
        let inertia = Inertia {
            negative: a.negative + b.negative + s_inertia.negative,
            zero: 0,
        };
        Ok(Outcome::Factored(Box::new(SplitFactor {
            parts: [a, b],
            s: s_factor,
            inertia,
        })))
    }

    /// The parts' factor values go back to their spares.
    pub(super) fn keep<F: Float>(&self, f: &mut SplitFactor<F>) {
        for (part, pf) in self.parts.iter().zip(f.parts.iter_mut()) {
            part.spare.keep_values(std::mem::take(&mut pf.values));
        }
    }

    /// x = K⁻¹b in place (unchecked).
    pub(super) fn solve_in_place<F: Float>(&self, f: &SplitFactor<F>, b: &mut [F]) {
        let bb: &[F] = b;
        // first pass: q_i, the separator part of M_i⁻¹ [b_i; 0]
        let first = |i: usize| self.parts[i].solve(&f.parts[i].values, bb, None);
        let (q0, q1) = rayon::join(|| first(0), || first(1));
        let q = [q0, q1];
        // x_S = S⁻¹(b_S + T₁q₁ + T₂q₂)
        let s = self.separator.len();
        let mut h = Mat::<F>::from_fn(s, 1, |i, _| bb[self.separator[i]]);
        for ((part, pf), qi) in self.parts.iter().zip(&f.parts).zip(&q) {
            for (li, &si) in part.separator.iter().enumerate() {
                // (T_i q_i)_l by T_i's column l (symmetric; the column is contiguous)
                let tq = (0..qi.len()).fold(F::zero(), |acc, lj| acc + pf.t[(lj, li)] * qi[lj]);
                h[(si, 0)] += tq;
            }
        }
        f.s.solve_in_place(h.as_mut());
        // second pass: x_i from M_i⁻¹ [b_i; T_i(x_S − q_i)]
        let second = |i: usize| {
            let (part, pf) = (&self.parts[i], &f.parts[i]);
            let dx: Vec<F> = part
                .separator
                .iter()
                .zip(&q[i])
                .map(|(&si, &qi)| h[(si, 0)] - qi)
                .collect();
            let t: Vec<F> = (0..dx.len())
                .map(|li| (0..dx.len()).fold(F::zero(), |acc, lj| acc + pf.t[(lj, li)] * dx[lj]))
                .collect();
            part.solve(&pf.values, bb, Some(&t))
        };
        let (x0, x1) = rayon::join(|| second(0), || second(1));
        for (part, x) in self.parts.iter().zip([x0, x1]) {
            for (&g, &v) in part.global[..part.interior].iter().zip(&x) {
                b[g] = v;
            }
        }
        for (i, &g) in self.separator.iter().enumerate() {
            b[g] = h[(i, 0)];
        }
    }
}

impl Part {
    /// Part `d` (0 or 1) of `side`, closed by the separator rows it touches; None if it is
    /// empty. `local` is a scratch map of n entries, all `usize::MAX` on entry and on return.
    fn new(
        k: SymbolicSparseColMatRef<'_, usize>,
        side: &[u8],
        d: u8,
        in_separator: &[usize],
        local: &mut [usize],
    ) -> Result<Option<Part>, LinearError> {
        let n = k.ncols();
        let (cp, ri) = (k.col_ptr(), k.row_idx());
        let mut global: Vec<usize> = (0..n).filter(|&i| side[i] == d).collect();
        let interior = global.len();
        if interior == 0 {
            return Ok(None);
        }
        let mut touched = vec![false; n];
        for &j in &global {
            for &i in &ri[cp[j]..cp[j + 1]] {
                if side[i] == 2 {
                    touched[i] = true;
                }
            }
        }
        global.extend((0..n).filter(|&i| touched[i]));
        drop(touched);
        for (l, &g) in global.iter().enumerate() {
            local[g] = l;
        }
        let len = global.len();
        // the upper triangle of M_i, with K's positions; and A_i's full pattern for METIS
        let mut col_ptr = Vec::with_capacity(len + 1);
        let mut rows = Vec::new();
        let mut source = Vec::new();
        let mut a_col_ptr = Vec::with_capacity(interior + 1);
        let mut a_rows = Vec::new();
        col_ptr.push(0u32);
        a_col_ptr.push(0usize);
        let mut column: Vec<(usize, u32)> = Vec::new();
        for (lj, &j) in global.iter().enumerate() {
            column.clear();
            for p in cp[j]..cp[j + 1] {
                let li = local[ri[p]];
                if li == usize::MAX {
                    continue;
                }
                if lj < interior && li < interior {
                    a_rows.push(li);
                }
                // upper triangle; of the separator block only the (zero) diagonal
                if li <= lj && (li < interior || li == lj) && !(lj >= interior && li == lj) {
                    column.push((li, p as u32));
                }
            }
            if lj >= interior {
                column.push((lj, SEPARATOR_DIAGONAL));
            } else {
                a_col_ptr.push(a_rows.len());
            }
            column.sort_unstable_by_key(|e| e.0);
            // below 2³²: as many entries as K's upper triangle at most, and K's are checked
            rows.extend(column.iter().map(|e| e.0 as u32));
            source.extend(column.iter().map(|e| e.1));
            col_ptr.push(rows.len() as u32);
        }
        for &g in &global {
            local[g] = usize::MAX;
        }
        // A_i's rows sorted per column (local numbering is increasing in the global one)
        let a = SymbolicSparseColMat::new_checked(interior, interior, a_col_ptr, None, a_rows);
        let order = super::metis::metis_order(a.as_ref())?;
        drop(a);
        let fwd: Vec<u32> = order
            .into_iter()
            .chain(interior..len)
            .map(|i| i as u32)
            .collect();
        let mut inv = vec![0u32; len];
        for (new, &old) in fwd.iter().enumerate() {
            inv[old as usize] = new as u32;
        }
        let pattern = SymbolicSparseColMat::new_checked(len, len, col_ptr, None, rows);
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_cholesky(
            pattern.as_ref(),
            Side::Upper,
            SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(&fwd, &inv, len)),
            params,
        )
        .map_err(|e| LinearError::Faer(format!("{e:?}")))?;
        let separator = global[interior..]
            .iter()
            .map(|&g| in_separator[g])
            .collect();
        Ok(Some(Part {
            global,
            interior,
            separator,
            pattern,
            source,
            symbolic,
            spare: Spare::default(),
            input: Spare::default(),
        }))
    }

    /// M_i's L D Lᵀ (on one thread) and T_i from its trailing block.
    fn factor<F: Float>(
        &self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<PartOutcome<F>, LinearError> {
        let kv = k.val();
        let mut vals = self.input.values::<F>(self.source.len())?;
        for (v, &p) in vals.iter_mut().zip(&self.source) {
            if p != SEPARATOR_DIAGONAL {
                *v = kv[p as usize];
            }
        }
        let m = SparseColMatRef::new(self.pattern.as_ref(), &vals);
        let r = numeric_pivots(&self.symbolic, m, Par::Seq, &self.spare)?;
        self.input.keep_values(vals);
        let Some((values, pivots)) = r else {
            return Ok(PartOutcome::Breakdown);
        };
        // the interior's pivots are K's; the separator's are T_i's
        let (interior, trailing) = pivots.split_at(self.interior);
        let outcome = match (inertia_of::<F>(interior), inertia_of::<F>(trailing)) {
            (None, _) => Some(PartOutcome::Breakdown),
            (_, None) => Some(PartOutcome::Whole),
            _ => None,
        };
        if let Some(o) = outcome {
            self.spare.keep_values(values);
            return Ok(o);
        }
        let negative = inertia_of::<F>(interior).map_or(0, |i| i.negative);
        let SymbolicCholeskyRaw::Supernodal(sn) = self.symbolic.raw() else {
            self.spare.keep_values(values);
            return Ok(PartOutcome::Whole);
        };
        // L_SS (unit lower) and D_SS: the last s columns of the supernodal factor
        let len = self.global.len();
        let s = len - self.interior;
        let first = self.interior;
        let mut l = Mat::<F>::zeros(s, s);
        let mut d = vec![F::zero(); s];
        let (begin, end) = (sn.supernode_begin(), sn.supernode_end());
        let (val_ptr, row_ptr, row_idx) =
            (sn.col_ptr_for_val(), sn.col_ptr_for_row_idx(), sn.row_idx());
        for node in (0..sn.n_supernodes()).rev() {
            let (b, e) = (begin[node] as usize, end[node] as usize);
            if e <= first {
                break;
            }
            let width = e - b;
            let base = val_ptr[node] as usize;
            let pattern = &row_idx[row_ptr[node] as usize..row_ptr[node + 1] as usize];
            let rows = width + pattern.len();
            for jj in 0..width {
                let j = b + jj;
                if j < first {
                    continue;
                }
                let col = &values[base + jj * rows..base + (jj + 1) * rows];
                d[j - first] = col[jj];
                l[(j - first, j - first)] = F::one();
                for ii in jj + 1..width {
                    l[(b + ii - first, j - first)] = col[ii];
                }
                for (t, &r) in pattern.iter().enumerate() {
                    l[(r as usize - first, j - first)] = col[width + t];
                }
            }
        }
        // T = L D Lᵀ: (L D) Lᵀ, the lower triangle, then mirrored
        let ld = Mat::<F>::from_fn(
            s,
            s,
            |i, j| if i >= j { l[(i, j)] * d[j] } else { F::zero() },
        );
        let mut t = Mat::<F>::zeros(s, s);
        triangular::matmul(
            t.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            ld.as_ref(),
            BlockStructure::TriangularLower,
            l.as_ref().transpose(),
            BlockStructure::UnitTriangularUpper,
            F::one(),
            Par::Seq,
        );
        for j in 0..s {
            for i in 0..j {
                t[(i, j)] = t[(j, i)];
            }
        }
        Ok(PartOutcome::Factored(PartFactor {
            values,
            t,
            negative,
        }))
    }

    /// The interior part of M_i⁻¹ [b_i; tail] (`tail` given) or the separator part of
    /// M_i⁻¹ [b_i; 0] (`tail` None), `b` in the global numbering.
    fn solve<F: Float>(&self, values: &[F], b: &[F], tail: Option<&[F]>) -> Vec<F> {
        let len = self.global.len();
        let mut x: Vec<F> = self.global[..self.interior].iter().map(|&g| b[g]).collect();
        match tail {
            Some(t) => x.extend_from_slice(t),
            None => x.resize(len, F::zero()),
        }
        let req = self.symbolic.solve_in_place_scratch::<F>(1, Par::Seq);
        let mut buf = MemBuffer::new(req);
        LdltRef::new(&self.symbolic, values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut x, len, 1),
            Par::Seq,
            MemStack::new(&mut buf),
        );
        match tail {
            Some(_) => x.truncate(self.interior),
            None => {
                x.drain(..self.interior);
            }
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Factor, Factorization, LinearSolver, Subdomains};
    use faer::sparse::{SparseColMat, Triplet};

    /// The five-point Laplacian of an m × m grid shifted by −σ (indefinite for σ above its
    /// smallest eigenvalue), with a weak coupling along one diagonal so that no two columns
    /// repeat a pattern by accident.
    fn grid(m: usize, sigma: f64) -> SparseColMat<usize, f64> {
        let id = |i: usize, j: usize| i * m + j;
        let mut t = Vec::new();
        for i in 0..m {
            for j in 0..m {
                t.push(Triplet::new(id(i, j), id(i, j), 4.0 - sigma));
                for (di, dj, v) in [(1, 0, -1.0), (0, 1, -1.0), (1, 1, -0.1)] {
                    if i + di < m && j + dj < m {
                        t.push(Triplet::new(id(i, j), id(i + di, j + dj), v));
                        t.push(Triplet::new(id(i + di, j + dj), id(i, j), v));
                    }
                }
            }
        }
        SparseColMat::try_new_from_triplets(m * m, m * m, &t).unwrap()
    }

    /// The normwise backward error |b − K x|∞ / (‖K‖∞ |x|∞ + |b|∞) of a solution x.
    fn backward_error(k: &SparseColMat<usize, f64>, b: &[f64], x: &[f64]) -> f64 {
        let n = b.len();
        let mut r = b.to_vec();
        let mut rows = vec![0.0f64; n];
        for j in 0..n {
            for (i, &v) in k.row_idx_of_col(j).zip(k.val_of_col(j)) {
                r[i] -= v * x[j];
                rows[i] += v.abs();
            }
        }
        let inf = |v: &[f64]| v.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        inf(&r) / (inf(&rows) * inf(x) + inf(b))
    }

    /// By the parts or whole: the same inertia (SPD and indefinite) and the same solution, the
    /// parts' solve checked to round-off.
    #[test]
    fn the_parts_agree_with_the_whole_factor() {
        if rayon::current_num_threads() < 2 {
            return; // one thread: the whole matrix is factored (asserted below otherwise)
        }
        for sigma in [0.0, 0.05] {
            let k = grid(240, sigma);
            let n = k.nrows();
            let b: Vec<f64> = (0..n)
                .map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
                .collect();
            let mut parts = LinearSolver::new();
            let mut whole = LinearSolver::new().with_subdomains(Subdomains::One);
            let fp = parts.factor(k.as_ref(), true).unwrap();
            let fw = whole.factor(k.as_ref(), true).unwrap();
            assert_eq!(fp.kind(), Factorization::Split, "σ = {sigma}");
            assert_eq!(fw.kind(), Factorization::Ldlt);
            assert_eq!(fp.inertia, fw.inertia, "σ = {sigma}");
            if sigma > 0.0 {
                assert!(fp.inertia.unwrap().negative > 0);
            }
            let (xp, xw) = (fp.solve(&b).unwrap(), fw.solve(&b).unwrap());
            // normwise backward errors: the whole factor's within 10 √n ε (5.3e-13 here;
            // measured 0.9e-13 and 1.0e-13), the parts' within 100 √n ε: block elimination
            // through the Schur complement is backward stable with a larger constant (measured
            // 2.9e-13 positive definite, 1.4e-12 indefinite)
            let bound = 10.0 * (n as f64).sqrt() * f64::EPSILON;
            let (ep, ew) = (backward_error(&k, &b, &xp), backward_error(&k, &b, &xw));
            assert!(ew < bound, "σ = {sigma}: whole {ew:e}");
            assert!(
                ep < 10.0 * bound,
                "σ = {sigma}: by the parts {ep:e}, whole {ew:e}"
            );
            let check = fp.last_check().unwrap();
            assert!(
                !check.refactored_sequentially && check.refinements == 0,
                "{check:?}"
            );
            let scale = xw.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (a, c) in xp.iter().zip(&xw) {
                assert!((a - c).abs() <= 1e-10 * scale, "{a} against {c}");
            }
        }
    }

    /// A wrong factor by the parts (a part's values doubled, as a faulty kernel would leave
    /// them) fails the solve's check and is factored again whole on one thread.
    #[test]
    fn a_wrong_factor_by_the_parts_is_factored_again_whole() {
        if rayon::current_num_threads() < 2 {
            return;
        }
        let k = grid(240, 0.0);
        let n = k.nrows();
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 13) as f64).collect();
        let mut lin = LinearSolver::new();
        let mut f = lin.factor(k.as_ref(), true).unwrap();
        assert_eq!(f.kind(), Factorization::Split);
        if let Factor::Split(s) = &mut f.factor {
            s.parts[0].values.iter_mut().for_each(|x| *x *= 2.0);
        }
        let x = f.solve(&b).unwrap();
        let check = f.last_check().unwrap();
        assert!(check.refactored_sequentially, "{check:?}");
        let bound = 10.0 * (n as f64).sqrt() * f64::EPSILON;
        assert!(backward_error(&k, &b, &x) < bound, "{check:?}");
    }

    /// A tangent singular on its own (zero rows: an unconstrained node) is refused by the
    /// parts as by the whole matrix, and LU reports it singular.
    #[test]
    fn a_singular_tangent_is_refused_by_the_parts() {
        let m = 240;
        let mut t = Vec::new();
        let k0 = grid(m, 0.0);
        for j in 0..k0.ncols() {
            for (i, &v) in k0.row_idx_of_col(j).zip(k0.val_of_col(j)) {
                // node 1000 left without stiffness (its rows and columns zero, kept in the pattern)
                let v = if i == 1000 || j == 1000 { 0.0 } else { v };
                t.push(Triplet::new(i, j, v));
            }
        }
        let k = SparseColMat::try_new_from_triplets(m * m, m * m, &t).unwrap();
        let mut lin = LinearSolver::new();
        assert!(lin.factor_symmetric(k.as_ref()).is_err());
    }
}
