//! The symmetry test of an assembled tangent by a transpose map: the position of every entry's
//! transpose, worked out once per pattern, so that each evaluation compares its values in one
//! pass (in parallel chunks) instead of searching each transpose.
use crate::scalar::Float;
use faer::sparse::SymbolicSparseColMatRef;
use rayon::prelude::*;

/// Entries per chunk of the parallel passes.
const CHUNK: usize = 4096;

/// The position of the transpose of every entry of a structurally symmetric pattern with rows
/// sorted in each column (an entry whose transpose is absent maps to the column's first).
pub(crate) fn transpose_map(k: SymbolicSparseColMatRef<'_, usize>, parallel: bool) -> Vec<u32> {
    let (cp, ri) = (k.col_ptr(), k.row_idx());
    let find = |i: usize, j: usize| -> u32 {
        let col = &ri[cp[j]..cp[j + 1]];
        (cp[j] + col.binary_search(&i).unwrap_or(0)) as u32
    };
    let transpose_of =
        |j: usize| -> Vec<u32> { (cp[j]..cp[j + 1]).map(|p| find(j, ri[p])).collect() };
    if parallel {
        (0..k.ncols())
            .into_par_iter()
            .flat_map_iter(transpose_of)
            .collect()
    } else {
        (0..k.ncols()).flat_map(transpose_of).collect()
    }
}

/// Whether `vals` are symmetric to round-off, max|K − Kᵀ| ≤ tol · max|K| (tol 1e-10 in f64,
/// 1e-5 in f32: the test of [`super::Evaluation::is_symmetric`]), by the `transpose` map.
pub(crate) fn symmetric_values<F: Float>(vals: &[F], transpose: &[u32], parallel: bool) -> bool {
    let tol = crate::scalar::tolerance::<F>(1e-5, 1e-10);
    let part = |(c, chunk): (usize, &[F])| -> (f64, f64) {
        let base = c * CHUNK;
        chunk
            .iter()
            .enumerate()
            .fold((0.0f64, 0.0f64), |(kmax, dmax), (o, v)| {
                let t = vals[transpose[base + o] as usize];
                (
                    kmax.max(v.as_f64().abs()),
                    dmax.max((v.as_f64() - t.as_f64()).abs()),
                )
            })
    };
    let merge = |a: (f64, f64), b: (f64, f64)| (a.0.max(b.0), a.1.max(b.1));
    let (kmax, dmax) = if parallel {
        vals.par_chunks(CHUNK)
            .enumerate()
            .map(part)
            .reduce(|| (0.0, 0.0), merge)
    } else {
        vals.chunks(CHUNK)
            .enumerate()
            .map(part)
            .fold((0.0, 0.0), merge)
    };
    let asym = if kmax > 0.0 { dmax / kmax } else { 0.0 };
    asym <= tol
}
