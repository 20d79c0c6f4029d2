//! Sparse linear solves of the tangent system, on faer.
//!
//! The symbolic factorisations are computed once per sparsity pattern and reused across Newton
//! iterations and path steps (a solver that meets a different pattern analyses it afresh). A
//! symmetric tangent (the assembled follower-pressure stiffness is symmetric when the boundary is
//! fixed) is factored as L D Lᵀ under a fill-reducing ordering ([`Ordering`]: AMD, or METIS's
//! nested dissection for large systems),
//! simplicial or supernodal as faer judges from the flop count, on one thread (faer's `Par`
//! acts only inside each supernode: on two cores that cost 1.3–2.0× the time of one thread at
//! 58 k, 234 k and 1 M dofs); from 50 000 equations it is factored as the two parts below
//! METIS's top separator at once, each on one thread ([`Subdomains`], `split.rs`). Its diagonal
//! D gives the tangent's inertia — the number of negative pivots is the number of negative
//! eigenvalues (Sylvester), the stability indicator along a path. A
//! non-symmetric tangent, or one whose L D Lᵀ meets a zero pivot, falls back to sparse LU with
//! partial pivoting, unless the caller asks for the symmetric factorisation only
//! ([`LinearSolver::factor_symmetric`]: Newton's damped start prefers K + μG to an LU of a
//! singular K).
//!
//! A tangent bordered by extra unknowns at its end (a sealed gas chamber's pressure, see
//! [`crate::gas`]) is factored whole, or by block elimination ([`Bordering::Schur`]): the
//! structure's block on its own, the border through its Schur complement
//! ([`LinearSolver::factor_bordered`]).
mod metis;
mod schur;
mod spare;
mod split;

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
use metis::metis_order;
use spare::Spare;

/// From this many equations a symmetric tangent is factored as two parts at once
/// ([`Subdomains::Auto`]; below it the parts are too small for two threads to pay).
const SPLIT_MIN: usize = 50_000;

/// Below this many equations [`Storage::Auto`] factors column by column, from it on in
/// supernodes.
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

impl Ordering {
    /// The ordering used for `n` equations ([`Ordering::Auto`] resolved by size).
    pub fn for_size(self, n: usize) -> Ordering {
        match self {
            Ordering::Auto if n >= METIS_MIN => Ordering::Metis,
            Ordering::Auto => Ordering::Amd,
            other => other,
        }
    }

    /// Lower-case name, as in the CSVs.
    pub fn name(self) -> &'static str {
        match self {
            Ordering::Auto => "auto",
            Ordering::Amd => "amd",
            Ordering::Natural => "natural",
            Ordering::Metis => "metis",
        }
    }
}

/// How a tangent with border rows and columns ([`LinearSolver::factor_bordered`]) is factored.
///
/// Measured on the issue-9 membrane sealed at 140 × 140 cells (57 963 unknowns, one border;
/// `examples/sealed_scale`, three runs on 2 cores under load 5.7–5.9): the factorisation costs
/// 0.88–1.07× the structure's factored whole (3.7 % more factor entries) and 0.99–1.41× by the
/// Schur complement — the dense border row adds little fill, and the Schur route's extra solve
/// costs about as much.
/// Whole is the default; the Schur route keeps the structure's block and its factor apart (a
/// factor that could be reused while only the border changes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Bordering {
    /// The bordered matrix factored as any other (its dense border rows join the supernodes
    /// below them).
    #[default]
    Whole,
    /// The structure's block by L D Lᵀ on its own pattern, the border by block elimination
    /// through its dense Schur complement S = C − BᵀA⁻¹B (m extra solves per factorisation
    /// for m border columns, none per solve); inertia In(A) + In(S) (Haynsworth). The whole
    /// bordered matrix where the block is singular to round-off or the matrix is not
    /// symmetric.
    Schur,
}

/// Whether a large symmetric tangent is factored as the two parts below its top separator at
/// once (`split.rs`: tree-level parallelism on faer's public API).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Subdomains {
    /// Two parts from 50 000 equations, where the ordering is METIS's, rayon has two threads
    /// or more and the tangent has no border; the whole matrix otherwise, or where a separator
    /// row is determined by no part's interior (a singular trailing block). A zero pivot in a
    /// part's interior or in S is one of K's L D Lᵀ in the parts' order, reported as a
    /// breakdown as the whole matrix's would be.
    #[default]
    Auto,
    /// Always the whole matrix.
    One,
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
    /// L D Lᵀ of the structure's block and the dense Schur complement of its border (inertia
    /// known).
    Schur,
    /// L D Lᵀ of the two parts below the top separator and the separator's dense Schur
    /// complement (inertia known).
    Split,
}

enum Factor<F: Float> {
    Ldlt(Vec<F>),
    Schur(Box<schur::Schur<F>>),
    Split(Box<split::SplitFactor<F>>),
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
    /// What the last solve's check found.
    last: std::cell::Cell<Option<SolveCheck>>,
}

/// The check of one solve (issue 19, item 5): the relative linear residual |b − K x|∞/|b|∞ it
/// ended with, the refinement steps it took and whether its L D Lᵀ had to be factored again on
/// one thread.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveCheck {
    pub residual: f64,
    pub refinements: usize,
    pub refactored_sequentially: bool,
}

/// Storage of the L D Lᵀ factor: faer's choice from the flop count, or forced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Storage {
    /// Simplicial below a thousand equations, supernodal from there on (faer's own flop-count
    /// test keeps the membranes simplicial to ~6 000 equations, 1.6–2.8× slower there).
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
    bordering: Bordering,
    /// (n, nnz) of the analysed pattern and its symbolic L D Lᵀ.
    ldlt: Option<(Key, SymbolicCholesky<usize>)>,
    lu: Option<(Key, SymbolicLu<usize>)>,
    /// The structure's block of a bordered pattern, with its own symbolic L D Lᵀ.
    block: Option<schur::Block>,
    subdomains: Subdomains,
    /// The two parts of the analysed pattern (None inside: it does not split).
    split: Option<(Key, Option<split::Split>)>,
    /// The last factor's values and faer's workspace, kept for the next factorisation.
    spare: Spare,
}

/// (equations, stored entries) of a pattern: what tells a solver that the pattern changed.
type Key = (usize, usize);

/// What the symbolic L D Lᵀ analysis found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymbolicInfo {
    /// Stored entries of L.
    pub factor_nnz: usize,
    /// Whether faer chose the supernodal (blocked) factorisation.
    pub supernodal: bool,
}

fn key<F>(k: SparseColMatRef<'_, usize, F>) -> Key {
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

    /// The same solver with large symmetric tangents factored as `subdomains` says.
    pub fn with_subdomains(self, subdomains: Subdomains) -> Self {
        Self { subdomains, ..self }
    }

    /// The same solver with the bordered tangents factored as `bordering` says.
    pub fn with_bordering(self, bordering: Bordering) -> Self {
        Self { bordering, ..self }
    }

    /// Factor `k`; `symmetric` says whether L D Lᵀ may be tried (LU if not, or if it breaks down).
    /// A NaN or infinite entry is [`LinearError::NonFinite`], found before factorisation.
    pub fn factor<'a, F: Float>(
        &'a mut self,
        k: SparseColMatRef<'a, usize, F>,
        symmetric: bool,
    ) -> Result<Factored<'a, F>, LinearError> {
        self.factor_bordered(k, symmetric, 0)
    }

    /// Factor the tangent of an evaluation with its border ([`Evaluation::bordered`]) as the
    /// solver's [`Bordering`] says.
    ///
    /// [`Evaluation::bordered`]: crate::solve::Evaluation::bordered
    pub fn factor_tangent<'a, F: Float>(
        &'a mut self,
        ev: &'a crate::solve::Evaluation<F>,
    ) -> Result<Factored<'a, F>, LinearError> {
        self.factor_bordered(ev.tangent.as_ref(), ev.is_symmetric(), ev.bordered)
    }

    /// Factor `k` whose last `border` rows and columns border the structure's block
    /// ([`Bordering`]); as [`LinearSolver::factor`] otherwise.
    pub fn factor_bordered<'a, F: Float>(
        &'a mut self,
        k: SparseColMatRef<'a, usize, F>,
        symmetric: bool,
        border: usize,
    ) -> Result<Factored<'a, F>, LinearError> {
        check_matrix(k)?;
        if symmetric {
            if let Some((factor, inertia)) = self.try_symmetric(k, border)? {
                return Ok(self.factored(k, factor, Some(inertia)));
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
        self.factor_symmetric_bordered(k, 0)
    }

    /// [`LinearSolver::factor_symmetric`] of a bordered `k` ([`LinearSolver::factor_bordered`]).
    pub fn factor_symmetric_bordered<'a, F: Float>(
        &'a mut self,
        k: SparseColMatRef<'a, usize, F>,
        border: usize,
    ) -> Result<Factored<'a, F>, LinearError> {
        check_matrix(k)?;
        match self.try_symmetric(k, border)? {
            Some((factor, inertia)) => Ok(self.factored(k, factor, Some(inertia))),
            None => Err(LinearError::Singular { n: k.nrows() }),
        }
    }

    /// The symmetric factorisation of `k`: by the Schur complement of its border if it has
    /// one, whole if not or where that fails; None at a zero pivot.
    fn try_symmetric<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
        border: usize,
    ) -> Result<Option<(Factor<F>, Inertia)>, LinearError> {
        if let Some(s) = self.schur_if_bordered(k, border)? {
            let inertia = s.inertia;
            return Ok(Some((Factor::Schur(Box::new(s)), inertia)));
        }
        if border == 0 {
            if let Some(split) = self.split_of(k)? {
                match split.factor(k)? {
                    split::Outcome::Factored(f) => {
                        let inertia = f.inertia;
                        return Ok(Some((Factor::Split(f), inertia)));
                    }
                    // a zero pivot of K's own L D Lᵀ in the parts' order
                    split::Outcome::Breakdown => return Ok(None),
                    split::Outcome::Whole => {}
                }
            }
        }
        Ok(self
            .try_ldlt(k)?
            .map(|(values, inertia)| (Factor::Ldlt(values), inertia)))
    }

    fn factored<'a, F: Float>(
        &'a self,
        k: SparseColMatRef<'a, usize, F>,
        factor: Factor<F>,
        inertia: Option<Inertia>,
    ) -> Factored<'a, F> {
        Factored {
            solver: self,
            factor,
            inertia,
            n: k.nrows(),
            matrix: k,
            last: std::cell::Cell::new(None),
        }
    }

    fn schur_if_bordered<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
        border: usize,
    ) -> Result<Option<schur::Schur<F>>, LinearError> {
        if border == 0 || border >= k.nrows() || self.bordering != Bordering::Schur {
            return Ok(None);
        }
        self.try_schur(k, border)
    }

    /// The two parts of `k`'s pattern if it is factored by them ([`Subdomains`]), analysed now
    /// if not yet.
    fn split_of<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<Option<&split::Split>, LinearError> {
        let n = k.nrows();
        let wanted = self.subdomains == Subdomains::Auto
            && n >= SPLIT_MIN
            && rayon::current_num_threads() > 1
            && self.ordering.for_size(n) == Ordering::Metis
            && self.storage != Storage::Simplicial;
        if !wanted {
            return Ok(None);
        }
        if self.split.as_ref().map(|(key, _)| *key) != Some(key(k)) {
            self.split = Some((key(k), split::Split::new(k.symbolic())?));
        }
        Ok(self.split.as_ref().and_then(|(_, s)| s.as_ref()))
    }

    /// The symbolic L D Lᵀ analysis of `k`'s pattern (made now if not yet): the two parts'
    /// where the tangent is factored by them, the whole matrix's otherwise.
    pub fn analyse<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<SymbolicInfo, LinearError> {
        if let Some(split) = self.split_of(k)? {
            return Ok(SymbolicInfo {
                factor_nnz: split.factor_nnz(),
                supernodal: true,
            });
        }
        let sym = self.symbolic_ldlt(k)?;
        Ok(SymbolicInfo {
            factor_nnz: sym.len_val(),
            supernodal: matches!(sym.raw(), SymbolicCholeskyRaw::Supernodal(_)),
        })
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
            last: std::cell::Cell::new(None),
        })
    }

    fn symbolic_ldlt<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<&SymbolicCholesky<usize>, LinearError> {
        analyse_ldlt(&mut self.ldlt, self.ordering, self.storage, k)
    }

    fn try_ldlt<F: Float>(
        &mut self,
        k: SparseColMatRef<'_, usize, F>,
    ) -> Result<Option<(Vec<F>, Inertia)>, LinearError> {
        let sym = analyse_ldlt(&mut self.ldlt, self.ordering, self.storage, k)?;
        numeric_ldlt(sym, k, &self.spare)
    }
}

/// |r|∞ / |b|∞ (|r|∞ for b = 0).
fn relative<F: Float>(r: &[f64], b: &[F]) -> f64 {
    let err = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let bmax = b.iter().fold(0.0f64, |m, v| m.max(v.as_f64().abs()));
    if bmax > 0.0 {
        err / bmax
    } else {
        err
    }
}

/// The symbolic L D Lᵀ of `k`'s pattern, kept in `slot` (made afresh when the pattern changed).
fn analyse_ldlt<'s, F: Float>(
    slot: &'s mut Option<(Key, SymbolicCholesky<usize>)>,
    ordering: Ordering,
    storage: Storage,
    k: SparseColMatRef<'_, usize, F>,
) -> Result<&'s SymbolicCholesky<usize>, LinearError> {
    if slot.as_ref().map(|(key, _)| *key) != Some(key(k)) {
        // the natural and METIS orders as explicit permutations (faer's `Identity` skips
        // the step that reads only the `side` triangle of a full symmetric matrix)
        let chosen = ordering.for_size(k.nrows());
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
            _ => SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(&fwd, &inv, k.nrows())),
        };
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: match storage {
                // small systems: the blocked factorisation's set-up costs more than it saves
                Storage::Auto if k.nrows() < SUPERNODAL_MIN => {
                    SupernodalThreshold::FORCE_SIMPLICIAL
                }
                // from a thousand equations up faer's flop-count test still picks the
                // simplicial factor for the membranes (up to ~6 000 equations), which the
                // supernodal one beats 1.6–2.8× there (3008 equations, aluminium 32 × 32
                // quarter sheet: 1.8 against 4.5 ms)
                Storage::Auto => SupernodalThreshold::FORCE_SUPERNODAL,
                Storage::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
                Storage::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
            },
            ..Default::default()
        };
        let s = factorize_symbolic_cholesky(k.symbolic(), Side::Upper, ordering, params)
            .map_err(|e| LinearError::Faer(format!("{e:?}")))?;
        *slot = Some((key(k), s));
    }
    Ok(&slot.as_ref().expect("set above").1)
}

/// The numeric L D Lᵀ of `k` on its symbolic factor, with the inertia; None at a zero pivot.
/// The values and faer's workspace come from `spare` where it keeps them.
fn numeric_ldlt<F: Float>(
    sym: &SymbolicCholesky<usize>,
    k: SparseColMatRef<'_, usize, F>,
    spare: &Spare,
) -> Result<Option<(Vec<F>, Inertia)>, LinearError> {
    numeric_ldlt_with(sym, k, Par::Seq, spare)
}

/// [`numeric_ldlt`] with the parallelism `par`.
fn numeric_ldlt_with<F: Float>(
    sym: &SymbolicCholesky<usize>,
    k: SparseColMatRef<'_, usize, F>,
    par: Par,
    spare: &Spare,
) -> Result<Option<(Vec<F>, Inertia)>, LinearError> {
    let Some((values, d)) = numeric_pivots(sym, k, par, spare)? else {
        return Ok(None);
    };
    match inertia_of::<F>(&d) {
        Some(inertia) => Ok(Some((values, inertia))),
        None => {
            spare.keep_values(values);
            Ok(None)
        }
    }
}

/// The inertia of the pivots `d`; None at a pivot that is zero to round-off (|d| ≤ 1e-13 max|d|
/// in f64) or not finite: L D Lᵀ without pivoting is unreliable there.
fn inertia_of<F: Float>(d: &[f64]) -> Option<Inertia> {
    let dmax = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !dmax.is_finite() {
        return None;
    }
    let eps = crate::scalar::tolerance::<F>(1e-6, 1e-13) * dmax;
    if d.iter().any(|x| x.abs() <= eps) {
        return None;
    }
    let negative = d.iter().filter(|x| **x < 0.0).count();
    Some(Inertia { negative, zero: 0 })
}

/// The numeric L D Lᵀ of `k` on its symbolic factor and its pivots D in the factor's order;
/// None where faer refuses it. The values and faer's workspace come from `spare`.
fn numeric_pivots<I: faer::Index, F: Float>(
    sym: &SymbolicCholesky<I>,
    k: SparseColMatRef<'_, I, F>,
    par: Par,
    spare: &Spare,
) -> Result<Option<(Vec<F>, Vec<f64>)>, LinearError> {
    let n = k.nrows();
    let mut values = spare.values::<F>(sym.len_val())?;
    let req = sym.factorize_numeric_ldlt_scratch::<F>(par, Default::default());
    let res = spare.with_scratch(req, |stack| {
        sym.factorize_numeric_ldlt(
            &mut values,
            k,
            Side::Upper,
            LdltRegularization::default(),
            par,
            stack,
            Default::default(),
        )
        .is_err()
    })?;
    if res {
        spare.keep_values(values);
        return Ok(None);
    }
    let d: Vec<f64> = match sym.raw() {
        // simplicial storage: column j of L starts with its diagonal entry, which holds d_j
        SymbolicCholeskyRaw::Simplicial(s) => {
            let col_ptr = s.col_ptr();
            (0..n).map(|j| values[col_ptr[j].zx()].as_f64()).collect()
        }
        // supernodal storage: supernode s is a column-major block of (pattern + width) rows
        // and `width` columns whose square top holds L's unit diagonal block with D on it
        SymbolicCholeskyRaw::Supernodal(s) => {
            let (begin, end) = (s.supernode_begin(), s.supernode_end());
            let val_ptr = s.col_ptr_for_val();
            let mut d = Vec::with_capacity(n);
            for sn in 0..s.n_supernodes() {
                let width = end[sn].zx() - begin[sn].zx();
                let base = val_ptr[sn].zx();
                let rows = (val_ptr[sn + 1].zx() - base) / width.max(1);
                for jj in 0..width {
                    d.push(values[base + jj * rows + jj].as_f64());
                }
            }
            d
        }
    };
    Ok(Some((values, d)))
}

impl<F: Float> Drop for Factored<'_, F> {
    /// An L D Lᵀ's values go back to the solver for its next factorisation.
    fn drop(&mut self) {
        let solver = self.solver;
        match &mut self.factor {
            Factor::Ldlt(values) => solver.spare.keep_values(std::mem::take(values)),
            Factor::Split(f) => {
                if let Some((_, Some(split))) = &solver.split {
                    split.keep(f);
                }
            }
            _ => {}
        }
    }
}

impl Factorization {
    /// Lower-case name, as in the CSVs.
    pub fn name(self) -> &'static str {
        match self {
            Factorization::Ldlt => "ldlt",
            Factorization::Lu => "lu",
            Factorization::Schur => "schur",
            Factorization::Split => "split",
        }
    }
}

impl<F: Float> Factored<'_, F> {
    /// The solver's two parts, of a factor made by them.
    fn split(&self) -> &split::Split {
        self.solver
            .split
            .as_ref()
            .and_then(|(_, s)| s.as_ref())
            .expect("factored by its parts")
    }

    /// Which factorisation this is.
    pub fn kind(&self) -> Factorization {
        match self.factor {
            Factor::Ldlt(_) => Factorization::Ldlt,
            Factor::Lu(_) => Factorization::Lu,
            Factor::Schur(_) => Factorization::Schur,
            Factor::Split(_) => Factorization::Split,
        }
    }

    /// Solve K x = b in place (b overwritten by x), every solve checked: the backward error
    /// |K x − b| / (|K|∞|x|√n + |b|) must be below 1e-8 in f64, 1e-3 in f32 (LU of an exactly
    /// singular matrix returns finite garbage; a wrong factor is possible — a faer 0.24 report
    /// saw 2.7e-4 from a parallel supernodal Cholesky). A solve through a Schur complement
    /// above it is refined (twice at most); an L D Lᵀ whose solve fails the check is factored
    /// again on one thread and solved sequentially, and must then meet the same check
    /// ([`Factored::last_check`] says what happened), so an ill-conditioned K is still reported,
    /// not passed off as solved (neither refinement nor LU is tried: both can meet the check on
    /// an unsupported model, whose solution is meaningless). Errors if nothing meets the check
    /// or the result is not finite.
    pub fn solve_in_place(&self, b: &mut [F]) -> Result<(), LinearError> {
        let n = self.n;
        if let Some(index) = b.iter().position(|v| !v.is_finite()) {
            return Err(LinearError::NonFinite {
                what: "right-hand side",
                index,
            });
        }
        let rhs = b.to_vec();
        self.apply(b);
        // block elimination loses digits where the structure's block is ill-conditioned (near
        // a pressure maximum, which the border makes regular): up to two steps of refinement
        // no refinement of L D Lᵀ or LU: refining the solve of a (near-)singular K, whose small
        // pivots are not always below the zero-pivot bound, would pass it off as solved
        let regular = self.inertia.is_some_and(|i| i.zero == 0);
        let refinements = match self.factor {
            Factor::Schur(_) => 2,
            // the separator's dense L D Lᵀ is not pivoted
            Factor::Split(_) => 1,
            _ => 0,
        };
        for step in 0..=refinements {
            if !b.iter().all(|x| x.is_finite()) {
                break;
            }
            let (residual, small) = self.backward_error(&rhs, b);
            if small {
                self.record(&residual, &rhs, step, false);
                return Ok(());
            }
            if step < refinements {
                let mut d: Vec<F> = residual.into_iter().map(F::of).collect();
                self.apply(&mut d);
                b.iter_mut().zip(&d).for_each(|(x, dx)| *x += *dx);
            }
        }
        // an L D Lᵀ whose solve fails its check: factored again whole on one thread and solved
        // sequentially (a wrong kernel is the known way to a wrong factor; the parts' symbolic
        // analysis is not the whole matrix's, which is made for it); an ill-conditioned K
        // fails again and is reported, as before
        if regular && matches!(self.factor, Factor::Ldlt(_) | Factor::Split(_)) {
            let mut fresh = None;
            let sym = match (&self.factor, &self.solver.ldlt) {
                (Factor::Ldlt(_), Some((_, sym))) => Some(sym),
                _ => {
                    let s = self.solver;
                    analyse_ldlt(&mut fresh, s.ordering, s.storage, self.matrix).ok()
                }
            };
            if let Some(Ok(Some((values, _)))) =
                sym.map(|sym| numeric_ldlt_with(sym, self.matrix, Par::Seq, &self.solver.spare))
            {
                let sym = sym.expect("factored above");
                b.copy_from_slice(&rhs);
                let req = sym.solve_in_place_scratch::<F>(1, Par::Seq);
                let mut buf = MemBuffer::new(req);
                LdltRef::new(sym, &values).solve_in_place_with_conj(
                    Conj::No,
                    MatMut::from_column_major_slice_mut(b, n, 1),
                    Par::Seq,
                    MemStack::new(&mut buf),
                );
                self.solver.spare.keep_values(values);
                if b.iter().all(|x| x.is_finite()) {
                    let (residual, small) = self.backward_error(&rhs, b);
                    if small {
                        self.record(&residual, &rhs, refinements, true);
                        return Ok(());
                    }
                }
            }
        }
        Err(LinearError::Singular { n })
    }

    /// What the last successful solve's check found (None before any).
    pub fn last_check(&self) -> Option<SolveCheck> {
        self.last.get()
    }

    /// Keep the check of a solve whose residual b − K x is `residual`.
    fn record(&self, residual: &[f64], rhs: &[F], refinements: usize, sequential: bool) {
        self.last.set(Some(SolveCheck {
            residual: relative(residual, rhs),
            refinements,
            refactored_sequentially: sequential,
        }));
    }

    /// x = K⁻¹b in place by the factor, unchecked.
    fn apply(&self, b: &mut [F]) {
        let n = self.n;
        match &self.factor {
            Factor::Ldlt(values) => {
                let sym = &self.solver.ldlt.as_ref().expect("factored").1;
                let par = Par::Seq;
                let req = sym.solve_in_place_scratch::<F>(1, par);
                let mut buf = MemBuffer::new(req);
                LdltRef::new(sym, values).solve_in_place_with_conj(
                    Conj::No,
                    MatMut::from_column_major_slice_mut(b, n, 1),
                    par,
                    MemStack::new(&mut buf),
                );
            }
            Factor::Lu(lu) => lu.solve_in_place(MatMut::from_column_major_slice_mut(b, n, 1)),
            Factor::Schur(s) => s.solve_in_place(self.solver, b),
            Factor::Split(f) => self.split().solve_in_place(f, b),
        }
    }

    /// The relative linear residual |b − K x|∞ / |b|∞ of a solution `x` of K x = b (in f64; 0
    /// for b = 0 solved by x = 0), the number each checked solve is judged by.
    pub fn relative_residual(&self, b: &[F], x: &[F]) -> f64 {
        relative(&self.backward_error(b, x).0, b)
    }

    /// The residual b − K x (in f64) and whether the backward error |K x − b| / (|K|∞|x|√n + |b|)
    /// is below 1e-8 (f64) or 1e-3 (f32).
    fn backward_error(&self, rhs: &[F], x: &[F]) -> (Vec<f64>, bool) {
        let (n, k) = (self.n, self.matrix);
        let mut r = rhs.iter().map(|v| v.as_f64()).collect::<Vec<f64>>();
        let mut kmax = 0.0f64;
        for j in 0..n {
            for p in k.col_ptr()[j]..k.col_ptr()[j + 1] {
                let v = k.val()[p].as_f64();
                kmax = kmax.max(v.abs());
                r[k.row_idx()[p]] -= v * x[j].as_f64();
            }
        }
        let err = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let xmax = x.iter().fold(0.0f64, |m, v| m.max(v.as_f64().abs()));
        let bmax = rhs.iter().fold(0.0f64, |m, v| m.max(v.as_f64().abs()));
        let tol = crate::scalar::tolerance::<F>(1e-3, 1e-8);
        let small = err <= tol * (kmax * xmax * (n as f64).sqrt() + bmax);
        (r, small)
    }

    /// Solve K x = b, returning x.
    pub fn solve(&self, b: &[F]) -> Result<Vec<F>, LinearError> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x)?;
        Ok(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// The 1-D Laplacian tridiag(−1, 2, −1) of order n (symmetric positive definite).
    fn laplacian(n: usize) -> SparseColMat<usize, f64> {
        let mut t = Vec::new();
        for i in 0..n {
            t.push(Triplet::new(i, i, 2.0));
            if i + 1 < n {
                t.push(Triplet::new(i, i + 1, -1.0));
                t.push(Triplet::new(i + 1, i, -1.0));
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// Every solve checked (issue 19, item 5): a right factor passes; a wrong one (its L D Lᵀ
    /// values doubled, as a faulty kernel would leave them) fails the check and is factored
    /// again on one thread, which meets it, by either factorisation call.
    #[test]
    fn a_wrong_factor_is_caught_and_factored_again() {
        let k = laplacian(6);
        let b: Vec<f64> = (0..6).map(|i| 1.0 + i as f64).collect();
        let mut lin = LinearSolver::new();
        let f = lin.factor(k.as_ref(), true).unwrap();
        assert_eq!(f.kind(), Factorization::Ldlt);
        f.solve(&b).unwrap();
        let right = f.last_check().unwrap();
        assert!(right.residual < 1e-14 && right.refinements == 0 && !right.refactored_sequentially);
        fn corrupt(mut f: Factored<'_, f64>) -> Factored<'_, f64> {
            if let Factor::Ldlt(v) = &mut f.factor {
                v.iter_mut().for_each(|x| *x *= 2.0);
            }
            f
        }
        drop(f);
        let f = corrupt(lin.factor(k.as_ref(), true).unwrap());
        let x = f.solve(&b).unwrap();
        let check = f.last_check().unwrap();
        assert!(check.refactored_sequentially, "{check:?}");
        assert!(check.residual < 1e-14, "{check:?}");
        assert!(f.relative_residual(&b, &x) < 1e-14);
        drop(f);
        let f = corrupt(lin.factor_symmetric(k.as_ref()).unwrap());
        let x = f.solve(&b).unwrap();
        assert!(f.last_check().unwrap().refactored_sequentially);
        assert!(f.relative_residual(&b, &x) < 1e-14);
    }
}
