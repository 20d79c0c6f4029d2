//! Solvers: sparse linear algebra, Newton–Raphson, path following. They see R(u, λ), K(u, λ) and
//! q = −∂R/∂λ through [`Equilibrium`], nothing of elements or materials.
pub mod control;
pub mod error;
pub mod linear;
pub mod newton;
pub mod path;
pub(crate) mod symmetry;
pub mod tangent;
pub mod time;

pub use control::{combination_control_from, displacement_control, FdJacobian, Undamped};
pub use error::SolveError;
pub use linear::{Inertia, LinearSolver};
pub use newton::{newton, Method, NewtonOptions, NewtonReport};
pub use path::{
    arc_length, arc_length_from, load_control, load_control_from, load_reversal, locate_where,
    ArcLengthOptions, CriticalKind, CriticalPoint, Path, PathError, Step,
};
pub use tangent::{AsSparse, Pattern, Recycler, Tangent};
pub use time::{
    integrate, Evolution, IntegrateError, LoadHistory, Scheme, Snap, StepProblem, TimeError,
    TimeHistory, TimeInputError, TimeOptions, TimePoint,
};

use crate::scalar::Float;

/// R(u, λ), its tangent and the path load at one state.
pub struct Evaluation<F: Float> {
    /// Out-of-balance force R = f_int(u) − λ f_ext(u) at the free dofs.
    pub residual: Vec<F>,
    /// Tangent K = ∂R/∂u (free–free), non-symmetric where the physics is, on the pattern the
    /// problem shares with all its evaluations.
    pub tangent: Tangent<F>,
    /// q = −∂R/∂λ: the load pattern (follower pressure, prescribed-displacement forces).
    pub load: Vec<F>,
    /// Stored strain energy.
    pub energy: F,
    /// Round-off floor of the residual: machine ε times the norm of the summed magnitudes of the
    /// element contributions and of |K||x| (an ε|x| error in x costs |K||x|ε in force; R is a sum
    /// of terms much larger than itself near equilibrium). A bound, not an estimate: the triangle,
    /// frustum and shell kernels work from the displacements u, so there only the follower
    /// pressure load sees x; what the membranes lose is of order ε|K|ℓ (ℓ an element size: the
    /// rounding of C = I + 2E in the material). On the thin flat disk in f32 the converged |R|
    /// lies 30–100× below it (quarter disk of triangles) and 13–330× below it (50 frusta).
    pub roundoff: f64,
    /// Norm over the free dofs of the summed magnitudes of the element internal forces: the
    /// force scale of the convergence test where the load is small (near λ = 0 on a path).
    pub internal_magnitude: f64,
    /// Whether the tangent is symmetric to round-off, checked once on first use.
    pub symmetric: std::cell::OnceCell<bool>,
    /// Negative eigenvalues that a bordering of the tangent adds and the structure does not have
    /// (one per sealed gas chamber, see [`crate::gas`]): the inertia the solvers report is the
    /// factor's less these.
    pub bordered: usize,
}

impl<F: Float> Evaluation<F> {
    /// The structure's negative eigenvalues from the factor's count of negative pivots.
    pub fn negative_eigenvalues(&self, pivots: usize) -> usize {
        pivots.saturating_sub(self.bordered)
    }

    /// Whether the tangent is symmetric to round-off (computed once per evaluation).
    pub fn is_symmetric(&self) -> bool {
        *self.symmetric.get_or_init(|| is_symmetric(&self.tangent))
    }
}

/// A discrete equilibrium problem R(u, λ) = 0 in `n` unknowns.
pub trait Equilibrium<F: Float> {
    /// Error the evaluation may raise (an inverted element, say).
    type Error: std::error::Error + Clone + Send + Sync + 'static;
    /// Number of unknowns.
    fn n(&self) -> usize;
    /// Evaluate residual, tangent and load at (u, λ).
    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, Self::Error>;
    /// The residual R(u, λ) alone, for the iterations of [`newton()`] that reuse an older
    /// factor ([`newton::Method::ReuseFactor`]): a problem that can skip the tangent's
    /// assembly overrides it; by default a full evaluation's residual.
    fn residual_only(&self, u: &[F], lambda: F) -> Result<Vec<F>, Self::Error> {
        self.evaluate(u, lambda).map(|e| e.residual)
    }
    /// A constant positive semi-definite metric for damping singular starts (the membrane's
    /// unit-tension geometric stiffness); `None` if the problem has none.
    fn metric(&self) -> Option<&Tangent<F>> {
        None
    }
}

pub(crate) fn norm<F: Float>(v: &[F]) -> F {
    v.iter().fold(F::zero(), |s, x| s + *x * *x).sqrt()
}

pub(crate) fn dot<F: Float>(a: &[F], b: &[F]) -> F {
    a.iter().zip(b).fold(F::zero(), |s, (x, y)| s + *x * *y)
}

/// Relative asymmetry max|K − Kᵀ| / max|K| of a square sparse matrix with symmetric pattern.
pub fn asymmetry<F: Float>(k: &(impl AsSparse<F> + ?Sized)) -> f64 {
    let k = k.sparse();
    let (cp, ri, vals) = (k.col_ptr(), k.row_idx(), k.val());
    let mut kmax = 0.0f64;
    let mut dmax = 0.0f64;
    for j in 0..k.ncols() {
        for p in cp[j]..cp[j + 1] {
            let i = ri[p];
            let v = vals[p].as_f64();
            kmax = kmax.max(v.abs());
            let col = &ri[cp[i]..cp[i + 1]];
            let vt = match col.binary_search(&j) {
                Ok(q) => vals[cp[i] + q].as_f64(),
                Err(_) => 0.0,
            };
            dmax = dmax.max((v - vt).abs());
        }
    }
    if kmax > 0.0 {
        dmax / kmax
    } else {
        0.0
    }
}

/// Whether a tangent is symmetric to round-off in precision F.
pub(crate) fn is_symmetric<F: Float>(k: &(impl AsSparse<F> + ?Sized)) -> bool {
    let tol = crate::scalar::tolerance::<F>(1e-5, 1e-10);
    asymmetry(k) <= tol
}
