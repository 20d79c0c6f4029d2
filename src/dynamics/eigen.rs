//! K Φ = ω² M Φ about a converged state — Oden & Kubitza Eqs. (31)–(33).
//!
//! K is the full tangent at the state (material + geometric + follower-pressure load stiffness),
//! non-symmetric in general; M the consistent mass, symmetric positive definite. Two solvers, both
//! in f64 whatever the model's precision:
//! - [`dense_modes`]: M = LLᵀ (Cholesky), A = L⁻¹ K L⁻ᵀ, eigen-decomposition of A — symmetric
//!   (real ω², faer's self-adjoint solver) when K is symmetric to round-off, otherwise the general
//!   real Schur route (faer), eigenvalues real or complex as they come;
//! - [`shift_invert_modes`]: the modes nearest a shift σ by shift-invert block Arnoldi on the
//!   sparse LU of K − σM (faer), OP = (K − σM)⁻¹M, with the Krylov basis orthonormal in the M
//!   inner product (iterated Gram–Schmidt), Rayleigh–Ritz on K in that basis (WᵀKW y = ω² WᵀMW y),
//!   and the normwise backward error of every wanted pair checked; unconverged, the basis is
//!   extended by a further Krylov block from fresh pseudo-random starts. Blocks of 3 see the
//!   pairs (m > 0) of a rotationally symmetric mesh, which a single Krylov sequence sees only
//!   through round-off. The backward error stagnates near 10⁻⁹ on the larger membranes (in-plane
//!   stiffness ≫ prestress stiffness), hence the default tolerance 10⁻⁸; the test holds the
//!   eigenvalues equal to the dense solver's to 10⁻⁹.
//!
//! No maintained Rust crate offers a sparse generalized non-symmetric eigen-solver on faer: the
//! ARPACK bindings (`arpack-ng`, `eigs`) need the Fortran library, `linfa-linalg`'s LOBPCG is
//! symmetric-only on ndarray; hence this Arnoldi.
//!
//! A stiffness may carry symmetric rank-one terms c g gᵀ beside its sparse part ([`RankOne`]: a
//! sealed gas, c = κ p_abs/V, g = ∂V/∂u, see [`crate::gas`]), never formed: the dense route adds
//! them to its dense K, the Arnoldi route applies them as products and solves K − σM + G C Gᵀ by
//! the Woodbury identity on the sparse factor of K − σM (one solve per term, once; each Krylov
//! step then costs one solve and a few dot products), see [`modes_with`].
//!
//! Which modes: the `count` eigenvalues ω² of least modulus (the lowest frequencies, and any
//! unstable ω² < 0 near zero), reported in ascending real part. A mode with |ω²| below
//! `rigid_tolerance` × the largest diagonal ratio K_ii/M_ii is [`ModeKind::Rigid`] (ω = 0: a rigid
//! motion or a mechanism, not an error).
use super::mass::{ConsistentMass, MassAssembler};
use super::ModalError;
use crate::assemble::Assembler;
use crate::discrete::Element;
use crate::scalar::Float;
use crate::solve::{asymmetry, AsSparse, Equilibrium};
use faer::sparse::{SparseColMat, SparseColMatRef};
use faer::{Mat, Side};

/// Which solver produced a spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Dense, symmetric route (K symmetric to round-off, or symmetrised).
    DenseSymmetric,
    /// Dense, general real route.
    DenseGeneral,
    /// Shift-invert Arnoldi on the sparse LU of K − σM.
    ShiftInvertArnoldi,
}

/// What a mode is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeKind {
    /// ω² > 0: a vibration.
    Oscillatory,
    /// ω² = 0 to round-off: a rigid-body motion or mechanism.
    Rigid,
    /// ω² < 0: the state is unstable in this mode (divergence).
    Unstable,
    /// Complex ω² (one of a conjugate pair): flutter, possible with a non-symmetric K.
    Complex,
}

/// One eigenpair.
#[derive(Debug, Clone)]
pub struct Mode {
    /// Re ω², (rad/s)².
    pub omega2: f64,
    /// Im ω² (0 for real eigenvalues).
    pub omega2_imag: f64,
    /// Classification.
    pub kind: ModeKind,
    /// Real part of the shape on the free dofs, normalised to ΦᵀMΦ = 1.
    pub shape: Vec<f64>,
    /// Normwise backward error ‖KΦ − ω²MΦ‖ / ((‖K‖₁ + |ω²|‖M‖₁)‖Φ‖) of the (complex) pair.
    pub residual: f64,
}

impl Mode {
    /// The circular frequency ω = √(Re ω²) in rad/s (0 for rigid and unstable modes).
    pub fn omega(&self) -> f64 {
        if self.kind == ModeKind::Rigid {
            0.0
        } else {
            self.omega2.max(0.0).sqrt()
        }
    }
}

/// The modes of one (K, M).
#[derive(Debug, Clone)]
pub struct Spectrum {
    /// The modes, ascending in Re ω².
    pub modes: Vec<Mode>,
    /// Solver used.
    pub method: Method,
    /// max|K − Kᵀ|/max|K| of the stiffness as given (before any symmetrising).
    pub asymmetry: f64,
    /// Whether K was replaced by (K + Kᵀ)/2.
    pub symmetrized: bool,
    /// Unknowns.
    pub n: usize,
}

/// Controls of the eigen-solvers.
#[derive(Debug, Clone, Copy)]
pub struct EigenOptions {
    /// Number of modes wanted.
    pub count: usize,
    /// Replace K by (K + Kᵀ)/2 (to measure what the non-symmetric part does).
    pub symmetrize: bool,
    /// Shift σ of the Arnoldi solver, (rad/s)²; `None`: −10⁻⁸ × max K_ii/M_ii (just below 0, so
    /// rigid modes do not make K − σM singular).
    pub shift: Option<f64>,
    /// Krylov block length of the Arnoldi solver (extended by as much again until converged).
    pub krylov: usize,
    /// Backward error (see [`Mode::residual`]) for an Arnoldi mode to count as converged.
    pub tolerance: f64,
    /// Extensions of the Krylov sequence before giving up.
    pub max_extensions: usize,
    /// |ω²| ≤ this × max K_ii/M_ii: a rigid mode.
    pub rigid_tolerance: f64,
    /// |Im ω²| ≤ this × |ω²|: a real eigenvalue.
    pub complex_tolerance: f64,
    /// [`modes`] uses the dense solver up to this many unknowns.
    pub dense_limit: usize,
}

impl EigenOptions {
    /// Defaults for `count` modes.
    pub fn new(count: usize) -> Self {
        Self {
            count,
            symmetrize: false,
            shift: None,
            krylov: (3 * count + 20).max(40),
            tolerance: 1e-8,
            max_extensions: 12,
            rigid_tolerance: 1e-10,
            complex_tolerance: 1e-9,
            dense_limit: 60,
        }
    }
}

/// The stiffness and mass in f64 with a common pattern check.
fn to_f64<F: Float>(a: SparseColMatRef<'_, usize, F>) -> SparseColMat<usize, f64> {
    let vals: Vec<f64> = a.val().iter().map(|v| v.as_f64()).collect();
    SparseColMat::new(a.symbolic().to_owned().expect("alloc"), vals)
}

/// A symmetric rank-one term c g gᵀ of a stiffness on the free unknowns, kept apart from the
/// sparse part: a sealed gas adds κ p_abs/V · g gᵀ, g = ∂V/∂u (see [`crate::gas::Sealed::vibration`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RankOne {
    /// c.
    pub coefficient: f64,
    /// g, one entry per free unknown.
    pub vector: Vec<f64>,
}

/// A sparse stiffness with its rank-one terms: K + Σ c g gᵀ.
struct Stiffness {
    sparse: SparseColMat<usize, f64>,
    terms: Vec<RankOne>,
}

/// The checked inputs of a modal solve in f64: K (symmetrised if asked) with its acting rank-one
/// terms, M, and the asymmetry of K as given.
fn prepare<F: Float>(
    k: &(impl AsSparse<F> + ?Sized),
    terms: &[RankOne],
    m: &SparseColMat<usize, F>,
    opts: &EigenOptions,
) -> Result<(Stiffness, SparseColMat<usize, f64>, f64), ModalError> {
    let k = k.sparse();
    let n = k.nrows();
    check_count(opts.count, n)?;
    let terms = check_terms(terms, n)?;
    let k64 = to_f64(k);
    let asym = asymmetry(&k64);
    let sparse = if opts.symmetrize {
        symmetrized(&k64)
    } else {
        k64
    };
    Ok((Stiffness { sparse, terms }, to_f64(m.as_ref()), asym))
}

impl Stiffness {
    /// y = (K + Σ c g gᵀ) x.
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        matvec(&self.sparse, x, y);
        for t in &self.terms {
            let a = t.coefficient * dot(&t.vector, x);
            y.iter_mut().zip(&t.vector).for_each(|(y, g)| *y += a * g);
        }
    }

    /// The 1-norm, bounded by ‖K‖₁ + Σ |c| ‖g‖∞ ‖g‖₁.
    fn norm1(&self) -> f64 {
        norm1(&self.sparse)
            + self
                .terms
                .iter()
                .map(|t| {
                    let (inf, one) = t
                        .vector
                        .iter()
                        .fold((0.0f64, 0.0), |(i, o), g| (i.max(g.abs()), o + g.abs()));
                    t.coefficient.abs() * inf * one
                })
                .sum::<f64>()
    }

    /// The diagonal K_ii + Σ c g_i².
    fn diagonal(&self) -> Vec<f64> {
        let mut d = diagonal(&self.sparse);
        for t in &self.terms {
            d.iter_mut()
                .zip(&t.vector)
                .for_each(|(d, g)| *d += t.coefficient * g * g);
        }
        d
    }
}

/// The terms that act (c ≠ 0), each checked: one entry per unknown, finite.
fn check_terms(terms: &[RankOne], n: usize) -> Result<Vec<RankOne>, ModalError> {
    if let Some(t) = terms.iter().find(|t| {
        t.vector.len() != n || !t.coefficient.is_finite() || t.vector.iter().any(|g| !g.is_finite())
    }) {
        return Err(ModalError::RankOne {
            expected: n,
            got: t.vector.len(),
            coefficient: t.coefficient,
        });
    }
    Ok(terms
        .iter()
        .filter(|t| t.coefficient != 0.0)
        .cloned()
        .collect())
}

fn symmetrized(k: &SparseColMat<usize, f64>) -> SparseColMat<usize, f64> {
    let kr = k.as_ref();
    let (cp, ri, v) = (kr.col_ptr(), kr.row_idx(), kr.val());
    let mut out = v.to_vec();
    for j in 0..kr.ncols() {
        for p in cp[j]..cp[j + 1] {
            let i = ri[p];
            let vt = match ri[cp[i]..cp[i + 1]].binary_search(&j) {
                Ok(q) => v[cp[i] + q],
                Err(_) => 0.0,
            };
            out[p] = 0.5 * (v[p] + vt);
        }
    }
    SparseColMat::new(kr.symbolic().to_owned().expect("alloc"), out)
}

/// y = A x for a sparse column matrix.
pub(crate) fn matvec(a: &SparseColMat<usize, f64>, x: &[f64], y: &mut [f64]) {
    let a = a.as_ref();
    y.iter_mut().for_each(|v| *v = 0.0);
    let (cp, ri, v) = (a.col_ptr(), a.row_idx(), a.val());
    for (j, &xj) in x.iter().enumerate().take(a.ncols()) {
        if xj == 0.0 {
            continue;
        }
        for p in cp[j]..cp[j + 1] {
            y[ri[p]] += v[p] * xj;
        }
    }
}

/// max column sum |a_ij|.
fn norm1(a: &SparseColMat<usize, f64>) -> f64 {
    let a = a.as_ref();
    (0..a.ncols())
        .map(|j| {
            a.val()[a.col_ptr()[j]..a.col_ptr()[j + 1]]
                .iter()
                .map(|v| v.abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn diagonal(a: &SparseColMat<usize, f64>) -> Vec<f64> {
    let a = a.as_ref();
    (0..a.ncols())
        .map(|j| {
            let r = &a.row_idx()[a.col_ptr()[j]..a.col_ptr()[j + 1]];
            r.binary_search(&j)
                .map(|q| a.val()[a.col_ptr()[j] + q])
                .unwrap_or(0.0)
        })
        .collect()
}

fn diag_ratio(k: &Stiffness, m: &SparseColMat<usize, f64>) -> f64 {
    let (kd, md) = (k.diagonal(), diagonal(m));
    kd.iter()
        .zip(&md)
        .filter(|(_, m)| **m > 0.0)
        .map(|(k, m)| k.abs() / m)
        .fold(0.0, f64::max)
}

pub(crate) fn check_count(count: usize, n: usize) -> Result<(), ModalError> {
    if count == 0 {
        return Err(ModalError::NoModes);
    }
    if count > n {
        return Err(ModalError::TooManyModes {
            requested: count,
            available: n,
        });
    }
    Ok(())
}

/// Classify and finish one eigenpair (λ, re + i·im): true residual, M-normalised real part.
#[allow(clippy::too_many_arguments)]
fn finish_mode(
    k: &Stiffness,
    m: &SparseColMat<usize, f64>,
    lam: (f64, f64),
    re: Vec<f64>,
    im: Vec<f64>,
    scale: f64,
    opts: &EigenOptions,
) -> Mode {
    let n = re.len();
    let (mut kr, mut ki, mut mr, mut mi) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    k.apply(&re, &mut kr);
    k.apply(&im, &mut ki);
    matvec(m, &re, &mut mr);
    matvec(m, &im, &mut mi);
    let (lr, li) = lam;
    let mut rr = 0.0;
    for i in 0..n {
        let a = kr[i] - lr * mr[i] + li * mi[i];
        let b = ki[i] - lr * mi[i] - li * mr[i];
        rr += a * a + b * b;
    }
    // normwise backward error: ‖r‖ / ((‖K‖ + |ω²|‖M‖)‖Φ‖), 1-norms of the matrices
    let xn = (dot(&re, &re) + dot(&im, &im)).sqrt();
    let lmod = lr.hypot(li);
    let residual = rr.sqrt() / ((k.norm1() + lmod * norm1(m)) * xn).max(f64::MIN_POSITIVE);
    let kind = if lmod <= opts.rigid_tolerance * scale {
        ModeKind::Rigid
    } else if li.abs() > opts.complex_tolerance * lmod {
        ModeKind::Complex
    } else if lr < 0.0 {
        ModeKind::Unstable
    } else {
        ModeKind::Oscillatory
    };
    // normalise the real part (or the imaginary part if the real part vanishes)
    let (shape, mv) = if dot(&re, &mr) > 1e-6 * dot(&im, &mi) {
        (re, mr)
    } else {
        (im, mi)
    };
    let norm = dot(&shape, &mv).abs().sqrt().max(f64::MIN_POSITIVE);
    Mode {
        omega2: lr,
        omega2_imag: li,
        kind,
        shape: shape.iter().map(|v| v / norm).collect(),
        residual,
    }
}

/// Keep the `count` eigenvalues of least modulus, ascending in real part.
fn select(mut modes: Vec<Mode>, count: usize) -> Vec<Mode> {
    modes.sort_by(|a, b| {
        a.omega2
            .hypot(a.omega2_imag)
            .total_cmp(&b.omega2.hypot(b.omega2_imag))
    });
    modes.truncate(count);
    modes.sort_by(|a, b| a.omega2.total_cmp(&b.omega2));
    modes
}

/// All-or-lowest modes by a dense eigen-decomposition (see the module doc).
pub fn dense_modes<F: Float>(
    k: &(impl AsSparse<F> + ?Sized),
    m: &SparseColMat<usize, F>,
    opts: &EigenOptions,
) -> Result<Spectrum, ModalError> {
    dense_modes_with(k, &[], m, opts)
}

/// [`dense_modes`] of K + Σ c g gᵀ (the rank-one terms added to the dense K).
pub fn dense_modes_with<F: Float>(
    k: &(impl AsSparse<F> + ?Sized),
    terms: &[RankOne],
    m: &SparseColMat<usize, F>,
    opts: &EigenOptions,
) -> Result<Spectrum, ModalError> {
    let n = k.sparse().nrows();
    let (kk, m64, asym) = prepare(k, terms, m, opts)?;
    let terms = &kk.terms;
    let scale = diag_ratio(&kk, &m64);
    let md: Mat<f64> = m64.to_dense();
    let llt = md
        .llt(Side::Lower)
        .map_err(|_| ModalError::MassNotPositive)?;
    let l = llt.L();
    // A = L⁻¹ K L⁻ᵀ: Y = L⁻¹K, Aᵀ = L⁻¹Yᵀ
    let mut y: Mat<f64> = kk.sparse.to_dense();
    for t in terms {
        for j in 0..n {
            for i in 0..n {
                y[(i, j)] += t.coefficient * t.vector[i] * t.vector[j];
            }
        }
    }
    l.solve_lower_triangular_in_place(&mut y);
    let mut at: Mat<f64> = y.transpose().to_owned();
    l.solve_lower_triangular_in_place(&mut at);
    let symmetric = opts.symmetrize || asym <= 1e-12;
    let mut modes = Vec::with_capacity(n);
    let method;
    if symmetric {
        method = Method::DenseSymmetric;
        let mut a: Mat<f64> = at.transpose().to_owned();
        for j in 0..n {
            for i in 0..j {
                let s = 0.5 * (a[(i, j)] + a[(j, i)]);
                a[(i, j)] = s;
                a[(j, i)] = s;
            }
        }
        let evd = a
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| ModalError::Dense(format!("{e:?}")))?;
        let mut u: Mat<f64> = evd.U().to_owned();
        l.transpose().solve_upper_triangular_in_place(&mut u);
        let s = evd.S().column_vector();
        // least modulus first: only finish (residual, normalise) the wanted ones
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| s[a].abs().total_cmp(&s[b].abs()));
        for &j in order.iter().take(opts.count) {
            let re: Vec<f64> = (0..n).map(|i| u[(i, j)]).collect();
            modes.push(finish_mode(
                &kk,
                &m64,
                (s[j], 0.0),
                re,
                vec![0.0; n],
                scale,
                opts,
            ));
        }
    } else {
        method = Method::DenseGeneral;
        let a: Mat<f64> = at.transpose().to_owned();
        let evd = faer::linalg::solvers::Eigen::new_from_real(a.as_ref())
            .map_err(|e| ModalError::Dense(format!("{e:?}")))?;
        let s = evd.S().column_vector();
        let uc = evd.U();
        let mut re = Mat::<f64>::zeros(n, n);
        let mut im = Mat::<f64>::zeros(n, n);
        for j in 0..n {
            for i in 0..n {
                re[(i, j)] = uc[(i, j)].re;
                im[(i, j)] = uc[(i, j)].im;
            }
        }
        let lt = l.transpose();
        lt.solve_upper_triangular_in_place(&mut re);
        lt.solve_upper_triangular_in_place(&mut im);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| s[a].re.hypot(s[a].im).total_cmp(&s[b].re.hypot(s[b].im)));
        for &j in order.iter().take(opts.count) {
            modes.push(finish_mode(
                &kk,
                &m64,
                (s[j].re, s[j].im),
                (0..n).map(|i| re[(i, j)]).collect(),
                (0..n).map(|i| im[(i, j)]).collect(),
                scale,
                opts,
            ));
        }
    }
    Ok(Spectrum {
        modes: select(modes, opts.count),
        method,
        asymmetry: asym,
        symmetrized: opts.symmetrize,
        n,
    })
}

/// The `count` modes nearest the shift by shift-invert Arnoldi (see the module doc).
pub fn shift_invert_modes<F: Float>(
    k: &(impl AsSparse<F> + ?Sized),
    m: &SparseColMat<usize, F>,
    opts: &EigenOptions,
) -> Result<Spectrum, ModalError> {
    shift_invert_modes_with(k, &[], m, opts)
}

/// K − σM of two sparse matrices, on K's pattern when M shares it (as [`MassAssembler`]
/// guarantees for an assembler's K), else on the union of the two.
fn shifted(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    sigma: f64,
) -> SparseColMat<usize, f64> {
    if k.col_ptr() == m.col_ptr() && k.row_idx() == m.row_idx() {
        return SparseColMat::new(
            k.symbolic().to_owned().expect("alloc"),
            k.val()
                .iter()
                .zip(m.val())
                .map(|(a, b)| a - sigma * b)
                .collect(),
        );
    }
    let mut t = Vec::with_capacity(k.val().len() + m.val().len());
    for (a, c) in [(k, 1.0), (m, -sigma)] {
        let a = a.as_ref();
        for j in 0..a.ncols() {
            for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                t.push(faer::sparse::Triplet::new(i, j, c * v));
            }
        }
    }
    SparseColMat::try_new_from_triplets(k.nrows(), k.ncols(), &t).expect("indices in range")
}

/// [`shift_invert_modes`] of K + G C Gᵀ (the rank-one terms, C diagonal): the operator
/// (K − σM + G C Gᵀ)⁻¹ M by the Woodbury identity, A⁻¹b − Z (C⁻¹ + GᵀZ)⁻¹ Gᵀ A⁻¹b with
/// A = K − σM factored once and Z = A⁻¹G solved once (C⁻¹ + GᵀZ is as small as the terms).
pub fn shift_invert_modes_with<F: Float>(
    k: &(impl AsSparse<F> + ?Sized),
    terms: &[RankOne],
    m: &SparseColMat<usize, F>,
    opts: &EigenOptions,
) -> Result<Spectrum, ModalError> {
    let n = k.sparse().nrows();
    let (kk, m64, asym) = prepare(k, terms, m, opts)?;
    let terms = &kk.terms;
    let symmetric = opts.symmetrize || asym <= 1e-12;
    let scale = diag_ratio(&kk, &m64);
    let sigma = opts.shift.unwrap_or(-1e-8 * scale);
    let shifted = shifted(&kk.sparse, &m64, sigma);
    let singular = ModalError::SingularShift { shift: sigma };
    // the crate's linear solver: L D Lᵀ with its fill-reducing ordering when K is symmetric
    // (the usual case: follower pressure on a closed boundary), LU otherwise
    let mut lin = crate::solve::LinearSolver::new();
    let fac = lin
        .factor(shifted.as_ref(), symmetric)
        .map_err(|_| singular.clone())?;
    // Woodbury: Z = A⁻¹G and the capacitance S = C⁻¹ + GᵀZ, LU-factored (as small as the terms)
    let z: Vec<Vec<f64>> = terms
        .iter()
        .map(|t| {
            let mut z = t.vector.clone();
            fac.solve_in_place(&mut z).map(|_| z)
        })
        .collect::<Result<_, _>>()
        .map_err(|_| singular.clone())?;
    let r = terms.len();
    let capacitance = Mat::<f64>::from_fn(r, r, |i, j| {
        let inverse = if i == j {
            1.0 / terms[i].coefficient
        } else {
            0.0
        };
        inverse + dot(&terms[i].vector, &z[j])
    });
    let capacitance = capacitance.partial_piv_lu();
    let op = |x: &[f64], out: &mut [f64]| -> Result<(), ModalError> {
        matvec(&m64, x, out);
        fac.solve_in_place(out).map_err(|_| singular.clone())?;
        if r > 0 {
            let mut c = Mat::<f64>::from_fn(r, 1, |i, _| dot(&terms[i].vector, out));
            c = faer::linalg::solvers::Solve::solve(&capacitance, c.as_ref());
            for (zi, ci) in z.iter().zip(c.col(0).iter()) {
                out.iter_mut().zip(zi).for_each(|(o, z)| *o -= ci * z);
            }
        }
        if out.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(singular.clone())
        }
    };
    // M-orthonormal basis W and MW
    let mut w: Vec<Vec<f64>> = Vec::new();
    let mut mw: Vec<Vec<f64>> = Vec::new();
    let mut tmp = vec![0.0; n];
    // add x to the basis (two passes of classical Gram–Schmidt in the M inner product)
    let push = |x: &mut Vec<f64>, w: &mut Vec<Vec<f64>>, mw: &mut Vec<Vec<f64>>| -> bool {
        let mut mx = vec![0.0; n];
        matvec(&m64, x, &mut mx);
        let n0 = dot(x, &mx).sqrt();
        // Gram–Schmidt passes until the norm stops dropping ("twice is enough" unless it fell
        // by more than 1/√2, Kahan–Parlett); a vector that cancels to 10⁻⁸ is refused
        let mut prev = n0;
        let mut nn = n0;
        for _ in 0..4 {
            let c: Vec<f64> = mw.iter().map(|mv| dot(mv, x)).collect();
            for (ci, wi) in c.iter().zip(w.iter()) {
                x.iter_mut().zip(wi).for_each(|(a, b)| *a -= ci * b);
            }
            matvec(&m64, x, &mut mx);
            nn = dot(x, &mx).sqrt();
            if nn > std::f64::consts::FRAC_1_SQRT_2 * prev {
                break;
            }
            prev = nn;
        }
        if !(nn > 1e-6 * n0) {
            return false;
        }
        x.iter_mut().for_each(|v| *v /= nn);
        mx.iter_mut().for_each(|v| *v /= nn);
        w.push(std::mem::take(x));
        mw.push(mx);
        true
    };
    // block Krylov sequence from BLOCK pseudo-random starts (a block of b vectors sees an
    // eigenvalue of multiplicity ≤ b — the pairs of a rotationally symmetric mesh); each
    // extension continues from a fresh random block
    const BLOCK: usize = 3;
    // the crate's one seeded generator (PCG64), so the starts are the same on every machine
    let mut gen = crate::verify::rng(0);
    let mut fresh = || -> Vec<f64> {
        (0..n)
            .map(|_| rand::Rng::random_range(&mut gen, -0.5..0.5))
            .collect()
    };
    let mut kw: Vec<Vec<f64>> = Vec::new();
    let mut last: Vec<Mode> = Vec::new();
    let max_dim = n;
    for extension in 0..=opts.max_extensions {
        let target = (w.len() + opts.krylov).min(max_dim);
        let mut block: Vec<Vec<f64>> = (0..BLOCK.min(n))
            .map(|_| {
                let s0 = fresh();
                let mut x = vec![0.0; n];
                op(&s0, &mut x).map(|_| x)
            })
            .collect::<Result<_, _>>()?;
        while w.len() < target && !block.is_empty() {
            let mut next = Vec::with_capacity(block.len());
            for mut x in block.drain(..) {
                if w.len() >= target {
                    break;
                }
                if push(&mut x, &mut w, &mut mw) {
                    let mut y = vec![0.0; n];
                    op(w.last().expect("pushed"), &mut y)?;
                    next.push(y);
                }
            }
            block = next;
        }
        // Rayleigh–Ritz on K in the M-orthonormal basis: G = Wᵀ K W
        while kw.len() < w.len() {
            let j = kw.len();
            kk.apply(&w[j], &mut tmp);
            kw.push(tmp.clone());
        }
        let d = w.len();
        // G = WᵀKW and B = WᵀMW (= 1 up to the orthogonality of W); reduce with B = LLᵀ
        let mut g = Mat::<f64>::zeros(d, d);
        let mut bm = Mat::<f64>::zeros(d, d);
        for j in 0..d {
            for i in 0..d {
                g[(i, j)] = dot(&w[i], &kw[j]);
                bm[(i, j)] = 0.5 * (dot(&w[i], &mw[j]) + dot(&w[j], &mw[i]));
            }
        }
        let bl = bm
            .llt(Side::Lower)
            .map_err(|_| ModalError::MassNotPositive)?;
        let bl = bl.L().to_owned();
        bl.solve_lower_triangular_in_place(&mut g);
        let mut gt: Mat<f64> = g.transpose().to_owned();
        bl.solve_lower_triangular_in_place(&mut gt);
        let mut g: Mat<f64> = gt.transpose().to_owned();
        let back = |y: &mut Vec<f64>| {
            let mut c = faer::MatMut::from_column_major_slice_mut(y.as_mut_slice(), d, 1);
            bl.transpose().solve_upper_triangular_in_place(c.as_mut());
        };
        let mut ritz: Vec<(f64, f64, Vec<f64>, Vec<f64>)> = Vec::with_capacity(d);
        if symmetric {
            for j in 0..d {
                for i in 0..j {
                    let s = 0.5 * (g[(i, j)] + g[(j, i)]);
                    g[(i, j)] = s;
                    g[(j, i)] = s;
                }
            }
            let evd = g
                .self_adjoint_eigen(Side::Lower)
                .map_err(|e| ModalError::Dense(format!("{e:?}")))?;
            let s = evd.S().column_vector();
            for c in 0..d {
                let mut y: Vec<f64> = (0..d).map(|i| evd.U()[(i, c)]).collect();
                back(&mut y);
                ritz.push((s[c], 0.0, y, vec![0.0; d]));
            }
        } else {
            let evd = faer::linalg::solvers::Eigen::new_from_real(g.as_ref())
                .map_err(|e| ModalError::Dense(format!("{e:?}")))?;
            let s = evd.S().column_vector();
            for c in 0..d {
                let mut yr: Vec<f64> = (0..d).map(|i| evd.U()[(i, c)].re).collect();
                let mut yi: Vec<f64> = (0..d).map(|i| evd.U()[(i, c)].im).collect();
                back(&mut yr);
                back(&mut yi);
                ritz.push((s[c].re, s[c].im, yr, yi));
            }
        }
        ritz.sort_by(|a, b| ((a.0 - sigma).hypot(a.1)).total_cmp(&(b.0 - sigma).hypot(b.1)));
        let wanted = opts.count.min(d);
        let mut modes = Vec::with_capacity(wanted);
        let mut unconverged = Vec::new();
        for (lr, li, yr, yi) in ritz.into_iter().take(wanted) {
            let combine = |y: &[f64]| -> Vec<f64> {
                let mut v = vec![0.0; n];
                for (c, wc) in y.iter().zip(&w) {
                    if *c != 0.0 {
                        v.iter_mut().zip(wc).for_each(|(a, b)| *a += c * b);
                    }
                }
                v
            };
            let (re, im) = (combine(&yr), combine(&yi));
            let mode = finish_mode(&kk, &m64, (lr, li), re, im, scale, opts);
            if mode.residual > opts.tolerance {
                unconverged.push(());
            }
            modes.push(mode);
        }
        let done = unconverged.is_empty() && wanted == opts.count;
        if done || w.len() >= max_dim {
            if !unconverged.is_empty() {
                last = modes;
                break;
            }
            return Ok(Spectrum {
                modes: select(modes, opts.count),
                method: Method::ShiftInvertArnoldi,
                asymmetry: asym,
                symmetrized: opts.symmetrize,
                n,
            });
        }
        last = modes;
        if extension == opts.max_extensions {
            break;
        }
    }
    let converged = last.iter().filter(|m| m.residual <= opts.tolerance).count();
    Err(ModalError::Arnoldi {
        wanted: opts.count,
        converged,
        restarts: opts.max_extensions,
        residual: last.iter().map(|m| m.residual).fold(0.0, f64::max),
    })
}

/// Dense up to `opts.dense_limit` unknowns, shift-invert Arnoldi above.
pub fn modes<F: Float>(
    k: &(impl AsSparse<F> + ?Sized),
    m: &SparseColMat<usize, F>,
    opts: &EigenOptions,
) -> Result<Spectrum, ModalError> {
    modes_with(k, &[], m, opts)
}

/// [`modes`] of K + Σ c g gᵀ: dense up to `opts.dense_limit` unknowns ([`dense_modes_with`]),
/// shift-invert Arnoldi with the Woodbury solve above ([`shift_invert_modes_with`]).
pub fn modes_with<F: Float>(
    k: &(impl AsSparse<F> + ?Sized),
    terms: &[RankOne],
    m: &SparseColMat<usize, F>,
    opts: &EigenOptions,
) -> Result<Spectrum, ModalError> {
    if k.sparse().nrows() <= opts.dense_limit {
        dense_modes_with(k, terms, m, opts)
    } else {
        shift_invert_modes_with(k, terms, m, opts)
    }
}

/// Small oscillations about the state (u, λ) of an assembled model (Eqs. 31–33): checks that the
/// state is an equilibrium (|R| ≤ `tolerance` × max(|λq|, internal-force magnitude), or within
/// ten times the residual's round-off floor), assembles M at the state and K there (full tangent,
/// incl. the follower-pressure stiffness at pressure λp) and solves.
#[allow(clippy::too_many_arguments)]
pub fn modes_about<F: Float, E, M: Sync, const N: usize>(
    asm: &Assembler<'_, F, E, M, N>,
    mass: &MassAssembler<F, N>,
    density: F,
    u: &[F],
    lambda: F,
    tolerance: f64,
    opts: &EigenOptions,
) -> Result<Spectrum, ModalError>
where
    E: Element<F, M, N> + ConsistentMass<F, N>,
{
    if !(density.as_f64() > 0.0 && density.is_finite()) {
        return Err(ModalError::NonPositiveDensity {
            density: density.as_f64(),
        });
    }
    check_count(opts.count, asm.n())?;
    let ev = asm.evaluate(u, lambda)?;
    check_base_state(&ev, lambda, tolerance)?;
    let full = asm.full_displacement(u, lambda);
    let m = mass.mass(asm.model(), density, &full)?;
    modes(&ev.tangent, &m, opts)
}

/// The base state of a modal analysis must be an equilibrium: |R| within `tolerance` of the
/// larger of the load λ|q| and the internal-force magnitude (and above the round-off floor),
/// else [`ModalError::Unconverged`].
pub fn check_base_state<F: Float>(
    ev: &crate::solve::Evaluation<F>,
    lambda: F,
    tolerance: f64,
) -> Result<(), ModalError> {
    let r = ev
        .residual
        .iter()
        .map(|v| v.as_f64().powi(2))
        .sum::<f64>()
        .sqrt();
    let q = ev
        .load
        .iter()
        .map(|v| v.as_f64().powi(2))
        .sum::<f64>()
        .sqrt()
        * lambda.as_f64().abs();
    let tol = (tolerance * q.max(ev.internal_magnitude)).max(10.0 * ev.roundoff);
    if !(r <= tol) {
        return Err(ModalError::Unconverged {
            residual: r,
            tolerance: tol,
        });
    }
    Ok(())
}

/// aᵀ M b for a sparse matrix in any precision and f64 vectors (mode overlaps, component shares).
pub fn m_product<F: Float>(m: &SparseColMat<usize, F>, a: &[f64], b: &[f64]) -> f64 {
    let mr = m.as_ref();
    let (cp, ri, v) = (mr.col_ptr(), mr.row_idx(), mr.val());
    let mut s = 0.0;
    for j in 0..mr.ncols() {
        for p in cp[j]..cp[j + 1] {
            s += a[ri[p]] * v[p].as_f64() * b[j];
        }
    }
    s
}
