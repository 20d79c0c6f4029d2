//! Bordered tangents factored by block elimination.
//!
//! A sealed gas chamber makes its scaled pressure one more unknown ([`crate::gas`]): the tangent
//! is the structure's, K = A (n × n, sparse), bordered by m rows and columns at its end,
//!
//! ```text
//!     [ A   B ]      B = −s g  (n × m, one column per chamber: g = ∂V/∂u)
//!     [ Bᵀ  C ]      C = s² ∂V_gas/∂p  (m × m, diagonal)
//! ```
//!
//! Factored as a whole, the border rows are dense: whatever the ordering puts them, they join
//! every supernode below them. Here ([`super::Bordering::Schur`]) A is factored alone, on its own pattern and with its own symbolic analysis, and the
//! border is eliminated by block Gaussian elimination:
//!
//! ```text
//!     W = A⁻¹B  (m sparse solves, once per factorisation),   S = C − BᵀW  (dense, m × m),
//!     solve [f; h]:  z = A⁻¹f,  y = S⁻¹(h − Bᵀz),  x = z − W y,
//! ```
//!
//! so a factorisation costs A's plus m solves, and every solve one solve with A. The inertia is
//! In(K) = In(A) + In(S) (Haynsworth's inertia additivity of the Schur complement), counted from
//! A's pivots and S's eigenvalues. Where A is singular to round-off (a balloon held at its
//! pressure maximum, which the gas makes regular) or S has a zero eigenvalue, the caller factors
//! the bordered matrix whole instead.
use super::{numeric_ldlt, Inertia, Key, LinearError, LinearSolver};
use crate::scalar::Float;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::sparse::linalg::cholesky::{LdltRef, SymbolicCholesky};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Mat, MatMut, Par, Side};

/// The structure block's pattern, worked out once per pattern of the bordered matrix.
pub(super) struct Block {
    /// (n + m, nnz) of the bordered matrix it was cut from.
    bordered: Key,
    /// A's pattern: each of the first n columns up to its first border row.
    pattern: SymbolicSparseColMat<usize>,
    /// A's symbolic L D Lᵀ (made on first factorisation).
    pub(super) ldlt: Option<(Key, SymbolicCholesky<usize>)>,
}

/// The factored bordered matrix.
pub(super) struct Schur<F: Float> {
    /// L D Lᵀ values of A (its symbolic factor in the solver's [`Block`]).
    a: Vec<F>,
    /// B, n × m, column-major.
    b: Vec<F>,
    /// W = A⁻¹B, n × m, column-major.
    w: Vec<F>,
    /// S = C − BᵀW, LU-factored.
    s: PartialPivLu<F>,
    n: usize,
    m: usize,
    pub(super) inertia: Inertia,
}

/// Split the bordered `k` ((n + m) square, rows sorted in each column) into A's values, B and C.
fn split<F: Float>(k: SparseColMatRef<'_, usize, F>, n: usize) -> (Vec<F>, Vec<F>, Mat<F>) {
    let m = k.nrows() - n;
    let (cp, ri, v) = (k.col_ptr(), k.row_idx(), k.val());
    let mut a = Vec::with_capacity(cp[n]);
    let mut b = vec![F::zero(); n * m];
    let mut c = Mat::<F>::zeros(m, m);
    for j in 0..n {
        for p in cp[j]..cp[j + 1] {
            if ri[p] < n {
                a.push(v[p]);
            }
        }
    }
    // B from the border columns (the rows below give it again: the matrix is symmetric)
    for jb in 0..m {
        for p in cp[n + jb]..cp[n + jb + 1] {
            match ri[p] {
                i if i < n => b[jb * n + i] = v[p],
                i => c[(i - n, jb)] = v[p],
            }
        }
    }
    (a, b, c)
}

impl Block {
    /// A's pattern cut from the bordered `k` with `m` border rows and columns; None if a column's
    /// rows are not sorted (the split relies on the border rows coming last).
    fn new<F: Float>(k: SparseColMatRef<'_, usize, F>, m: usize) -> Option<Block> {
        let n = k.nrows() - m;
        let (cp, ri) = (k.col_ptr(), k.row_idx());
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut rows = Vec::with_capacity(cp[n]);
        col_ptr.push(0);
        for j in 0..n {
            let col = &ri[cp[j]..cp[j + 1]];
            if col.windows(2).any(|w| w[0] >= w[1]) {
                return None;
            }
            rows.extend(col.iter().copied().take_while(|&i| i < n));
            col_ptr.push(rows.len());
        }
        Some(Block {
            bordered: super::key(k),
            pattern: SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows),
            ldlt: None,
        })
    }
}

impl LinearSolver {
    /// Factor the symmetric bordered `k` (its last `m` rows and columns the border) by block
    /// elimination; Ok(None) where A or S is singular to round-off, or the pattern does not split.
    pub(super) fn try_schur<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
        m: usize,
    ) -> Result<Option<Schur<F>>, LinearError> {
        let n = k.nrows() - m;
        if self.block.as_ref().map(|b| b.bordered) != Some(super::key(k)) {
            self.block = Block::new(k, m);
        }
        let (ordering, storage) = (self.ordering, self.storage);
        let spare = &self.spare;
        let Some(block) = self.block.as_mut() else {
            return Ok(None);
        };
        let (a_vals, b, c) = split(k, n);
        let a = SparseColMatRef::new(block.pattern.as_ref(), &a_vals);
        let sym = super::analyse_ldlt(&mut block.ldlt, ordering, storage, a)?;
        let Some((a_factor, a_inertia)) = numeric_ldlt(sym, a, spare)? else {
            return Ok(None);
        };
        // W = A⁻¹B, all m columns in one solve
        let mut w = b.clone();
        solve_block(
            sym,
            &a_factor,
            MatMut::from_column_major_slice_mut(&mut w, n, m),
        );
        // S = C − BᵀW, and the scale its entries cancel from
        let mut s = c;
        let mut scale = 0.0f64;
        for i in 0..m {
            for j in 0..m {
                let btw = (0..n).fold(F::zero(), |acc, r| acc + b[i * n + r] * w[j * n + r]);
                scale = scale.max(s[(i, j)].as_f64().abs() + btw.as_f64().abs());
                s[(i, j)] -= btw;
            }
        }
        let Ok(eig) = s.self_adjoint_eigenvalues(Side::Lower) else {
            return Ok(None);
        };
        let eps = crate::scalar::tolerance::<F>(1e-6, 1e-13) * scale;
        if !scale.is_finite() || eig.iter().any(|e| !(e.as_f64().abs() > eps)) {
            return Ok(None);
        }
        let inertia = Inertia {
            negative: a_inertia.negative + eig.iter().filter(|e| e.as_f64() < 0.0).count(),
            zero: 0,
        };
        Ok(Some(Schur {
            a: a_factor,
            b,
            w,
            s: s.partial_piv_lu(),
            n,
            m,
            inertia,
        }))
    }
}

/// Solve A X = R in place for the columns of `rhs`.
fn solve_block<F: Float>(sym: &SymbolicCholesky<usize>, values: &[F], rhs: MatMut<'_, F>) {
    let par = Par::Seq;
    let req = sym.solve_in_place_scratch::<F>(rhs.ncols(), par);
    let mut buf = MemBuffer::new(req);
    LdltRef::new(sym, values).solve_in_place_with_conj(Conj::No, rhs, par, MemStack::new(&mut buf));
}

impl<F: Float> Schur<F> {
    /// Solve the bordered system in place: `rhs` = [f; h] becomes [x; y].
    pub(super) fn solve_in_place(&self, solver: &LinearSolver, rhs: &mut [F]) {
        let (n, m) = (self.n, self.m);
        let block = solver.block.as_ref().expect("factored");
        let sym = &block.ldlt.as_ref().expect("factored").1;
        let (f, h) = rhs.split_at_mut(n);
        solve_block(sym, &self.a, MatMut::from_column_major_slice_mut(f, n, 1));
        // y = S⁻¹(h − Bᵀz)
        let mut t = Mat::<F>::from_fn(m, 1, |i, _| {
            h[i] - (0..n).fold(F::zero(), |acc, r| acc + self.b[i * n + r] * f[r])
        });
        self.s.solve_in_place(t.as_mut());
        for (i, hi) in h.iter_mut().enumerate() {
            *hi = t[(i, 0)];
        }
        // x = z − W y
        for (j, &yj) in h.iter().enumerate() {
            for (x, &wr) in f.iter_mut().zip(&self.w[j * n..(j + 1) * n]) {
                *x -= wr * yj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Bordering, Factorization, LinearSolver};
    use faer::sparse::{SparseColMat, Triplet};

    fn matrix(n: usize, entries: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
        let mut t = Vec::new();
        for &(i, j, v) in entries {
            t.push(Triplet::new(i, j, v));
            if i != j {
                t.push(Triplet::new(j, i, v));
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// A tridiagonal block (indefinite: one diagonal entry negative) with two border columns: the
    /// Schur route and the whole factorisation agree on inertia and solution.
    #[test]
    fn two_border_columns_agree_with_the_whole_factor() {
        let n = 6;
        let mut e = Vec::new();
        for i in 0..n {
            e.push((i, i, if i == 2 { -3.0 } else { 4.0 + i as f64 }));
            if i + 1 < n {
                e.push((i + 1, i, -1.0));
            }
            e.push((n, i, 0.5 + 0.1 * i as f64));
            if i % 2 == 0 {
                e.push((n + 1, i, -0.3));
            }
        }
        e.extend([(n, n, -2.0), (n + 1, n + 1, -1.5), (n + 1, n, 0.2)]);
        let k = matrix(n + 2, &e);
        let b: Vec<f64> = (0..n + 2).map(|i| 1.0 + i as f64).collect();
        let mut schur = LinearSolver::new().with_bordering(Bordering::Schur);
        let mut whole = LinearSolver::new().with_bordering(Bordering::Whole);
        let fs = schur.factor_bordered(k.as_ref(), true, 2).unwrap();
        let fw = whole.factor_bordered(k.as_ref(), true, 2).unwrap();
        assert_eq!(fs.kind(), Factorization::Schur);
        assert_eq!(fs.inertia, fw.inertia);
        assert_eq!(fs.inertia.unwrap().negative, 3);
        let (xs, xw) = (fs.solve(&b).unwrap(), fw.solve(&b).unwrap());
        for (a, c) in xs.iter().zip(&xw) {
            assert!((a - c).abs() <= 1e-12 * c.abs().max(1.0), "{a} against {c}");
        }
    }

    /// A structure block singular on its own (a zero pivot) that the border makes regular: the
    /// Schur route gives way to the whole matrix, which still solves it.
    #[test]
    fn a_singular_block_falls_back_to_the_whole_matrix() {
        let k = matrix(
            4,
            &[
                (0, 0, 2.0),
                (2, 2, 3.0),
                (3, 0, 1.0),
                (3, 1, 1.0),
                (3, 3, -1.0),
            ],
        );
        // row 1 holds only the border entry: A = diag(2, 0, 3)
        let b = [1.0, 2.0, 3.0, 4.0];
        let mut lin = LinearSolver::new().with_bordering(Bordering::Schur);
        let f = lin.factor_bordered(k.as_ref(), true, 1).unwrap();
        assert_ne!(f.kind(), Factorization::Schur);
        let x = f.solve(&b).unwrap();
        // K x = b by hand: x₃ = 2, 2x₀ + x₃ = 1, 3x₂ = 3, x₀ + x₁ − x₃ = 4
        let expected = [-0.5, 6.5, 1.0, 2.0];
        for (a, c) in x.iter().zip(&expected) {
            assert!((a - c).abs() <= 1e-12, "{x:?}");
        }
    }
}
