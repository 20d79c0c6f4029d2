//! The tangent of an evaluation: the values of a sparse matrix over a CSC pattern shared by
//! reference count with the assembler that analysed it.
//!
//! A faer [`SparseColMat`] owns its index arrays, so an evaluation that handed out one would
//! copy the pattern each time (at 1 M dofs 21 M row indices, 170 MB, and a memmove of as much
//! per evaluation). A [`Tangent`] holds the values and an [`Arc`] of the pattern: the
//! assembler, its unit-tension metric, every evaluation and every damped copy K + μG share one
//! set of indices. Solvers read it through faer's view ([`Tangent::as_ref`]); the methods a
//! caller used on the faer matrix (`val`, `symbolic`, `to_dense`, `nrows`) keep their names.
use crate::scalar::Float;
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::Mat;
use std::sync::Arc;

/// A CSC pattern shared between an assembler, its metric and its evaluations.
pub type Pattern = Arc<SymbolicSparseColMat<usize>>;

/// Values of a sparse matrix on a shared CSC pattern (see the module doc).
#[derive(Debug, Clone)]
pub struct Tangent<F> {
    pattern: Pattern,
    values: Vec<F>,
    /// Where the values go when the tangent is dropped, if they came from a [`Recycler`].
    recycler: Option<Arc<Recycler<F>>>,
}

/// One spare vector of tangent values, kept by an assembler between evaluations: a fresh vector
/// of this size (170 MB at 1 M dofs) is mapped from the OS, faulted in page by page as the
/// scatter first writes it, and unmapped again when the evaluation is dropped, which on a
/// two-core virtual machine took as long as the rest of the evaluation. A kept vector is only
/// cleared. It costs one more vector of values alive at the peak of a solve.
#[derive(Debug)]
pub struct Recycler<F> {
    spare: std::sync::Mutex<Vec<F>>,
}

impl<F> Default for Recycler<F> {
    fn default() -> Self {
        Self {
            spare: std::sync::Mutex::new(Vec::new()),
        }
    }
}

impl<F: Float> Recycler<F> {
    /// `len` zeros, in the spare vector if there is one.
    pub fn zeros(&self, len: usize) -> Vec<F> {
        let mut v = self
            .spare
            .lock()
            .map(|mut s| std::mem::take(&mut *s))
            .unwrap_or_default();
        v.clear();
        v.resize(len, F::zero());
        v
    }
}

impl<F> Recycler<F> {
    /// Keep `values` as the spare (the larger of it and the one kept).
    fn keep(&self, values: Vec<F>) {
        if let Ok(mut s) = self.spare.lock() {
            if values.capacity() > s.capacity() {
                *s = values;
            }
        }
    }
}

impl<F> Drop for Tangent<F> {
    fn drop(&mut self) {
        if let Some(r) = &self.recycler {
            r.keep(std::mem::take(&mut self.values));
        }
    }
}

impl<F: Float> Tangent<F> {
    /// The matrix with `values` on `pattern` (one value per stored entry, in CSC order).
    ///
    /// # Panics
    /// If the number of values is not the pattern's number of entries.
    pub fn new(pattern: Pattern, values: Vec<F>) -> Self {
        assert_eq!(
            values.len(),
            pattern.row_idx().len(),
            "one value per entry of the pattern"
        );
        Self {
            pattern,
            values,
            recycler: None,
        }
    }

    /// [`Self::new`] with values that go back to `recycler` when the tangent is dropped.
    pub fn recycled(pattern: Pattern, values: Vec<F>, recycler: Arc<Recycler<F>>) -> Self {
        let mut t = Self::new(pattern, values);
        t.recycler = Some(recycler);
        t
    }

    /// faer's view of the matrix (what the sparse solvers take).
    pub fn as_ref(&self) -> SparseColMatRef<'_, usize, F> {
        SparseColMatRef::new(self.pattern.as_ref().as_ref(), &self.values)
    }

    /// The pattern's view.
    pub fn symbolic(&self) -> SymbolicSparseColMatRef<'_, usize> {
        self.pattern.as_ref().as_ref()
    }

    /// The shared pattern itself.
    pub fn pattern(&self) -> &Pattern {
        &self.pattern
    }

    /// Whether `other` is stored on the same pattern: the same shared arrays (one pointer
    /// comparison), or equal ones.
    pub fn same_pattern(&self, other: SymbolicSparseColMatRef<'_, usize>) -> bool {
        let mine = self.symbolic();
        std::ptr::eq(mine.row_idx(), other.row_idx())
            && std::ptr::eq(mine.col_ptr(), other.col_ptr())
            || (mine.nrows() == other.nrows()
                && other.col_nnz().is_none()
                && mine.col_ptr() == other.col_ptr()
                && mine.row_idx() == other.row_idx())
    }

    /// The stored values, in CSC order.
    pub fn val(&self) -> &[F] {
        &self.values
    }

    /// The stored values, writable (the pattern stays).
    pub fn val_mut(&mut self) -> &mut [F] {
        &mut self.values
    }

    /// Give the values back to the recycler they came from (or free them), leaving no values:
    /// for a solver done with a tangent whose evaluation it keeps (Newton's line search reads
    /// only the residual), so that the next evaluation reuses them. The tangent must not be
    /// read after this.
    pub(crate) fn release_values(&mut self) {
        let values = std::mem::take(&mut self.values);
        if let Some(r) = &self.recycler {
            r.keep(values);
        }
    }

    /// The values, giving up the pattern's share.
    pub fn into_values(mut self) -> Vec<F> {
        self.recycler = None;
        std::mem::take(&mut self.values)
    }

    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.pattern.nrows()
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.pattern.ncols()
    }

    /// The dense matrix (small systems and tests).
    pub fn to_dense(&self) -> Mat<F> {
        self.as_ref().to_dense()
    }

    /// A faer matrix that owns a copy of the pattern.
    pub fn to_sparse(&self) -> SparseColMat<usize, F> {
        SparseColMat::new(self.pattern.as_ref().clone(), self.values.clone())
    }
}

impl<F: Float> From<SparseColMat<usize, F>> for Tangent<F> {
    /// The matrix's pattern moved behind a share (no copy).
    fn from(m: SparseColMat<usize, F>) -> Self {
        let (symbolic, values) = m.into_parts();
        Self::new(Arc::new(symbolic), values)
    }
}

/// A square CSC matrix read through faer's view: faer's own matrices, their views and
/// [`Tangent`]s, so that the functions reading a tangent take any of them.
pub trait AsSparse<F> {
    /// faer's view of the matrix.
    fn sparse(&self) -> SparseColMatRef<'_, usize, F>;
}

impl<F: Float> AsSparse<F> for Tangent<F> {
    fn sparse(&self) -> SparseColMatRef<'_, usize, F> {
        self.as_ref()
    }
}

impl<F: Float> AsSparse<F> for SparseColMat<usize, F> {
    fn sparse(&self) -> SparseColMatRef<'_, usize, F> {
        self.as_ref()
    }
}

impl<F: Float> AsSparse<F> for SparseColMatRef<'_, usize, F> {
    fn sparse(&self) -> SparseColMatRef<'_, usize, F> {
        *self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    #[test]
    fn evaluations_on_one_pattern_share_its_arrays() {
        let m = SparseColMat::<usize, f64>::try_new_from_triplets(
            2,
            2,
            &[
                Triplet::new(0, 0, 2.0),
                Triplet::new(1, 0, -1.0),
                Triplet::new(0, 1, -1.0),
                Triplet::new(1, 1, 2.0),
            ],
        )
        .unwrap();
        let dense = m.to_dense();
        let a = Tangent::from(m);
        let mut b = Tangent::new(a.pattern().clone(), vec![0.0; 4]);
        b.val_mut().copy_from_slice(a.val());
        assert!(Arc::ptr_eq(a.pattern(), b.pattern()));
        assert!(a.same_pattern(b.symbolic()));
        assert_eq!(b.to_dense(), dense);
        assert_eq!(a.to_sparse().to_dense(), dense);
        let other = SymbolicSparseColMat::new_checked(2, 2, vec![0, 1, 2], None, vec![0, 1]);
        assert!(!a.same_pattern(other.as_ref()));
    }

    #[test]
    fn a_dropped_tangent_gives_its_values_back_cleared() {
        let pattern: Pattern = Arc::new(SymbolicSparseColMat::new_checked(
            2,
            2,
            vec![0, 2, 4],
            None,
            vec![0, 1, 0, 1],
        ));
        let recycler = Arc::new(Recycler::<f64>::default());
        let mut values = recycler.zeros(4);
        values.copy_from_slice(&[1.0, 2.0, 3.0, 4.0]);
        let at = values.as_ptr();
        let t = Tangent::recycled(pattern.clone(), values, recycler.clone());
        assert_eq!(t.val(), &[1.0, 2.0, 3.0, 4.0]);
        drop(t);
        // the same vector again, zeroed
        let again = recycler.zeros(4);
        assert_eq!(again.as_ptr(), at);
        assert_eq!(again, vec![0.0; 4]);
        // released values go back too, and a tangent that gave its values away keeps none
        let mut t = Tangent::recycled(pattern, again, recycler.clone());
        t.release_values();
        assert!(t.val().is_empty());
        let third = recycler.zeros(4);
        assert_eq!(third.as_ptr(), at);
    }
}
