//! Central finite differences of an energy or a residual, and the relative difference of two
//! matrices: the primitives under the harness (and the third leg of AD = hand = FD).
use nalgebra::{SMatrix, SVector};

/// Central-difference gradient of a scalar function: g_j = (f(x + h e_j) − f(x − h e_j)) / 2h.
pub fn fd_gradient<const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> f64,
    x: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    SVector::from_fn(|j, _| {
        let (mut xp, mut xm) = (*x, *x);
        xp[j] += h;
        xm[j] -= h;
        (f(&xp) - f(&xm)) / (2.0 * h)
    })
}

/// Central-difference Jacobian (row i = ∂v_i/∂x) of a vector function.
pub fn fd_jacobian<const M: usize, const N: usize>(
    v: impl Fn(&SVector<f64, N>) -> SVector<f64, M>,
    x: &SVector<f64, N>,
    h: f64,
) -> SMatrix<f64, M, N> {
    let mut jac = SMatrix::<f64, M, N>::zeros();
    for j in 0..N {
        let (mut xp, mut xm) = (*x, *x);
        xp[j] += h;
        xm[j] -= h;
        jac.set_column(j, &((v(&xp) - v(&xm)) / (2.0 * h)));
    }
    jac
}

/// max|a − b| / max(max|a|, max|b|): the relative difference the verification tests bound.
pub fn relative_difference<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
) -> f64 {
    (a - b).amax() / a.amax().max(b.amax()).max(1e-300)
}
