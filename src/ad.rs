//! Derivatives of fixed-size element functions, thin over num-dual.
//!
//! Two routes, both exact:
//! - [`energy_hessian`]: Π(u) written once over `Dual2SVec<F, N>`; returns Π, ∇Π, ∇²Π. The reference
//!   path for conservative kernels (any element, any energy).
//! - [`residual_jacobian`]: R(u) written once over `DualSVec<F, N>`; returns R and ∂R/∂u. Used for
//!   non-conservative parts (follower pressure), whose Jacobian is non-symmetric.
//! - [`material_hessian`]: W(v) of a few strain components (v = the 3 components of the 2×2 C), the
//!   cheap material-level AD that the production membrane kernel chains with exact kinematics.
//! - [`energy_hessian_blocks`], [`energy_hessian_nested`]: the same Π, ∇Π, ∇²Π by hyper-dual row
//!   blocks and by the Jacobian of the AD gradient; exact, measured slower than the single
//!   second-order pass of [`energy_hessian`] (see README, "What is AD in each tangent").
use crate::scalar::Float;
use nalgebra::{Const, SMatrix, SVector, U1};
use num_dual::{Derivative, Dual2, Dual2SVec, DualSVec, HyperDualVec};

/// A hyper-dual number with K ε₁ and N ε₂ directions.
pub type HyperDualSVec<F, const K: usize, const N: usize> = HyperDualVec<F, Const<K>, Const<N>>;

/// Π, ∇Π and ∇²Π of a scalar function of `N` variables by second-order forward AD.
pub fn energy_hessian<F: Float, const N: usize>(
    energy: impl Fn(SVector<Dual2SVec<F, N>, N>) -> Dual2SVec<F, N>,
    u: &SVector<F, N>,
) -> (F, SVector<F, N>, SMatrix<F, N, N>) {
    num_dual::hessian(energy, u)
}

/// Fallible variant of [`energy_hessian`]: an energy that returns `Err` (an inverted element, say)
/// passes the error through untouched.
pub fn try_energy_hessian<F: Float, E, const N: usize>(
    energy: impl Fn(SVector<Dual2SVec<F, N>, N>) -> Result<Dual2SVec<F, N>, E>,
    u: &SVector<F, N>,
) -> Result<(F, SVector<F, N>, SMatrix<F, N, N>), E> {
    num_dual::hessian(energy, u)
}

/// Π and ∇Π of a scalar function by first-order forward AD.
pub fn energy_gradient<F: Float, const N: usize>(
    energy: impl Fn(SVector<DualSVec<F, N>, N>) -> DualSVec<F, N>,
    u: &SVector<F, N>,
) -> (F, SVector<F, N>) {
    num_dual::gradient(energy, u)
}

/// R(u) and its Jacobian ∂R/∂u (row i = ∂R_i/∂u) by first-order forward AD.
pub fn residual_jacobian<F: Float, const M: usize, const N: usize>(
    residual: impl FnOnce(SVector<DualSVec<F, N>, N>) -> SVector<DualSVec<F, N>, M>,
    u: &SVector<F, N>,
) -> (SVector<F, M>, SMatrix<F, M, N>) {
    num_dual::jacobian(residual, u)
}

/// W, W′ and W″ of a material function of one variable (one `Dual2<F>`: three components, where
/// [`material_hessian`] with K = 1 carries a 1-vector and a 1 × 1 matrix).
pub fn scalar_second_derivative<F: Float>(w: impl Fn(Dual2<F>) -> Dual2<F>, v: F) -> (F, F, F) {
    num_dual::second_derivative(w, v)
}

/// W, ∂W/∂v and ∂²W/∂v² of a material function of `K` strain components.
pub fn material_hessian<F: Float, const K: usize>(
    w: impl Fn(SVector<Dual2SVec<F, K>, K>) -> Dual2SVec<F, K>,
    v: &SVector<F, K>,
) -> (F, SVector<F, K>, SMatrix<F, K, K>) {
    num_dual::hessian(w, v)
}

/// Π, ∇Π and ∇²Π by K-row blocks of hyper-dual numbers (`HyperDualSVec<F, K, N>`), exact like
/// [`energy_hessian`]: pass b seeds ε₁ on the K dofs bK … bK + K − 1 and ε₂ on all N, so the
/// ε₁ε₂ part of Π(u + Σ_a ε₁ₐ e_{bK+a} + Σ_j ε₂ⱼ e_j) is rows bK … bK + K − 1 of ∇²Π (and ε₂ is
/// ∇Π). ⌈N/K⌉ passes of numbers of 1 + K + N + KN components instead of one pass of
/// 1 + N + N² (`Dual2SVec<F, N>`): about the same arithmetic in a working set K/N as large, but
/// the primal and its transcendentals are evaluated ⌈N/K⌉ times. Measured (benches/kernels.rs,
/// f64, loaded 2-core machine): 1.15–1.9× the cost of [`energy_hessian`] on the shell element
/// (K = 2, 4, 6) and 1.1–1.4× on the triangle (K = 3) — kept as an exact alternative, not used.
pub fn energy_hessian_blocks<F: Float, const N: usize, const K: usize>(
    energy: impl Fn(SVector<HyperDualSVec<F, K, N>, N>) -> HyperDualSVec<F, K, N>,
    u: &SVector<F, N>,
) -> (F, SVector<F, N>, SMatrix<F, N, N>) {
    let (mut value, mut grad) = (F::zero(), SVector::<F, N>::zeros());
    let mut hess = SMatrix::<F, N, N>::zeros();
    for b in (0..N).step_by(K) {
        let x = SVector::<HyperDualSVec<F, K, N>, N>::from_fn(|i, _| {
            let mut d = HyperDualSVec::from_re(u[i]);
            d.eps2 = Derivative::derivative_generic(U1, Const::<N>, i);
            if (b..b + K).contains(&i) {
                d.eps1 = Derivative::derivative_generic(Const::<K>, U1, i - b);
            }
            d
        });
        let r = energy(x);
        if b == 0 {
            value = r.re;
            grad = r.eps2.unwrap_generic(U1, Const::<N>).transpose();
        }
        let rows = r.eps1eps2.unwrap_generic(Const::<K>, Const::<N>);
        for a in 0..K.min(N - b) {
            hess.set_row(b + a, &rows.row(a));
        }
    }
    (value, grad, hess)
}

/// Π, ∇Π and ∇²Π as the forward-AD Jacobian of the forward-AD gradient (nested
/// `DualSVec<DualSVec<F, N>, N>`: the tangent's columns by first-order duals of an AD gradient),
/// exact like [`energy_hessian`]. Numbers of (1 + N)² components; measured 1.2–1.9× the cost of
/// [`energy_hessian`] on the shell and triangle elements (f64) — kept as an exact alternative.
pub fn energy_hessian_nested<F: Float, const N: usize>(
    energy: impl Fn(SVector<DualSVec<DualSVec<F, N>, N>, N>) -> DualSVec<DualSVec<F, N>, N>,
    u: &SVector<F, N>,
) -> (F, SVector<F, N>, SMatrix<F, N, N>) {
    let mut value = F::zero();
    let (grad, hess) = num_dual::jacobian(
        |x: SVector<DualSVec<F, N>, N>| {
            let (v, g) = num_dual::gradient(&energy, &x);
            value = v.re;
            g
        },
        u,
    );
    (value, grad, hess)
}
