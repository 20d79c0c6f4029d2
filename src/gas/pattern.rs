//! Where the entries of a sealed problem's bordered tangent go ([`super::bordered`]), worked out
//! once per sparsity pattern of the structure's tangent: the copied structure's columns with
//! their border rows, the border columns, and the place of each entry of each chamber cell's
//! load stiffness.
use crate::colouring::{adjacency, colour_blocks};
use crate::solve::symmetry::transpose_map;
use faer::sparse::{SymbolicSparseColMat, SymbolicSparseColMatRef};
use std::sync::{Arc, Mutex};

/// A chamber's cells: triangles (9 dofs) or frusta (4 dofs), as global dofs.
pub(super) enum Cells {
    Triangles(Vec<[usize; 9]>),
    Frusta(Vec<[usize; 4]>),
}

/// From this many stored entries the symmetry test of a bordered tangent runs in parallel.
const PARALLEL_ENTRIES: usize = 100_000;
/// From this many cells a chamber's cells are scattered colour by colour in parallel, or
/// carried by the structure's element loop where it can (`Sealed::carried`); a smaller chamber
/// keeps its own pass in cell order, its arithmetic that of the scenes' CSVs bit for bit.
pub(super) const PARALLEL_CELLS: usize = 512;
/// Consecutive cells per block of the parallel scatter.
pub(super) const BLOCK: usize = 64;

/// Marks a cell entry whose (i, j) is not in the structure's pattern (or a fixed dof).
pub(super) const NOWHERE: u32 = u32::MAX;

/// The bordered tangent's pattern for one pattern of the structure's tangent.
pub(super) struct Layout {
    /// (unknowns, stored entries) of the structure's tangent it was made for.
    pub(super) key: (usize, usize),
    pub(super) symbolic: crate::solve::Pattern,
    /// Start of each column of the bordered matrix, and the structure's entries in it.
    pub(super) col_ptr: Vec<usize>,
    pub(super) structural: Vec<usize>,
    /// Per structure column, its start in the bordered matrix less its start in the
    /// structure's (the border entries of the columns before it).
    pub(super) shift: Vec<usize>,
    /// Per chamber: its free unknowns on the surface, in order (the border rows and column).
    pub(super) surface: Vec<Vec<usize>>,
    /// Per chamber, per surface unknown: the border entry's place in its column.
    pub(super) border_row: Vec<Vec<usize>>,
    /// Per chamber, per cell, per (a, b) of the cell's dofs (row-major): the place of
    /// (equation a, equation b), [`NOWHERE`] if either is fixed or the pattern lacks it (or
    /// the place does not fit 32 bits: a matrix of 4·10⁹ entries goes through triplets);
    /// empty when the structure's element loop carries the chamber.
    pub(super) cell_entries: Vec<Vec<u32>>,
    /// Whether some free entry of a cell is missing from the structure's pattern.
    pub(super) incomplete: bool,
    /// Per chamber, its blocks of [`BLOCK`] cells by colour (no two blocks of one colour share a
    /// free unknown, as the element assembly colours its elements); empty for a small chamber or an incomplete pattern,
    /// whose cells are scattered in order.
    pub(super) colors: Vec<Vec<Vec<u32>>>,
    /// The position of each entry's transpose (the symmetry test).
    pub(super) transpose: Vec<u32>,
    /// Whether the symmetry test runs in parallel chunks (a large pattern).
    pub(super) parallel: bool,
}

/// The layout of the pattern last seen, made on first use.
#[derive(Default)]
pub(crate) struct LayoutCache(Mutex<Option<Arc<Layout>>>);

impl LayoutCache {
    /// The cached layout if it was made for a structure's tangent of `key` = (unknowns,
    /// entries), else a new one from `make`.
    pub(super) fn get(&self, key: (usize, usize), make: impl FnOnce() -> Layout) -> Arc<Layout> {
        let mut cache = self.0.lock().expect("layout lock");
        if let Some(l) = cache.as_ref().filter(|l| l.key == key) {
            return l.clone();
        }
        let l = Arc::new(make());
        *cache = Some(l.clone());
        l
    }
}

impl Cells {
    /// Number of cells.
    pub(super) fn len(&self) -> usize {
        match self {
            Cells::Triangles(c) => c.len(),
            Cells::Frusta(c) => c.len(),
        }
    }
}

/// The global dofs of each cell.
pub(super) fn cell_dofs(cells: &Cells) -> Box<dyn Iterator<Item = &[usize]> + '_> {
    match cells {
        Cells::Triangles(c) => Box::new(c.iter().map(|t| &t[..])),
        Cells::Frusta(c) => Box::new(c.iter().map(|f| &f[..])),
    }
}

/// The colouring of a chamber's cells for the parallel scatter, none below [`PARALLEL_CELLS`].
fn coloured<const D: usize>(
    cells: &[[usize; D]],
    equation: &[Option<usize>],
    n: usize,
) -> Vec<Vec<u32>> {
    if cells.len() < PARALLEL_CELLS {
        return Vec::new();
    }
    colour_blocks(cells, equation, &adjacency(cells, equation, n), BLOCK)
}

impl Layout {
    /// Where the entries go for a structure's tangent of pattern `k` (n unknowns, `equation`
    /// of each global dof) bordered by one chamber per entry of `chambers`; the places and
    /// colouring of the chambers' cells only if a chamber pass is to `scatter` their stiffness
    /// (not when the structure's element loop carries it).
    pub(super) fn new(
        equation: &[Option<usize>],
        chambers: &[&Cells],
        k: SymbolicSparseColMatRef<'_, usize>,
        scatter: bool,
    ) -> Self {
        let n = k.ncols();
        let m = chambers.len();
        let (cp, ri) = (k.col_ptr(), k.row_idx());
        let on: Vec<Vec<bool>> = chambers
            .iter()
            .map(|c| {
                let mut on = vec![false; n];
                for dofs in cell_dofs(c) {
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
        let shift = (0..n).map(|j| col_ptr[j] - cp[j]).collect();
        let mut incomplete = false;
        let cell_entries = chambers
            .iter()
            .filter(|_| scatter)
            .map(|c| {
                let mut places = Vec::new();
                for dofs in cell_dofs(c) {
                    for &da in dofs {
                        for &db in dofs {
                            let place = match (equation[da], equation[db]) {
                                (Some(i), Some(j)) => {
                                    let start = col_ptr[j];
                                    let found = rows[start..start + structural[j]]
                                        .binary_search(&i)
                                        .ok()
                                        .and_then(|q| u32::try_from(start + q).ok())
                                        .filter(|&q| q != NOWHERE);
                                    found.unwrap_or_else(|| {
                                        incomplete = true;
                                        NOWHERE
                                    })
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
        let colors = chambers
            .iter()
            .map(|c| match c {
                _ if incomplete || !scatter => Vec::new(),
                Cells::Triangles(t) => coloured(t, equation, n),
                Cells::Frusta(f) => coloured(f, equation, n),
            })
            .collect();
        let size = n + m;
        let symbolic = SymbolicSparseColMat::new_checked(size, size, col_ptr.clone(), None, rows);
        let parallel = symbolic.row_idx().len() >= PARALLEL_ENTRIES;
        Layout {
            key: (n, ri.len()),
            transpose: transpose_map(symbolic.as_ref(), parallel),
            parallel,
            symbolic: std::sync::Arc::new(symbolic),
            col_ptr,
            structural,
            shift,
            surface,
            border_row,
            cell_entries,
            incomplete,
            colors,
        }
    }
}
