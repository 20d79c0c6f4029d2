//! The scalar bounds used everywhere: [`Float`] for stored values (f32, f64) and [`Scalar`] for
//! anything an energy or residual is evaluated in (the float itself or a num-dual number over it).
//!
//! num-dual 0.15 made the primitive an associated type, so the bound reads
//! `T: DualNum<Primitive = F> + Copy`; `Float` adds `DualNum<Primitive = Self>` so that the compiler
//! knows `F::Primitive == F` (without it `hessian::<Dual2SVec<F, N>>` fails with E0271).
use nalgebra::{Matrix2, Matrix3};
use num_dual::{DualNum, DualNumFloat};
use num_traits::Zero;

/// Stored precision: `f32` or `f64` (also a faer `RealField`, for the sparse solves).
pub trait Float:
    DualNumFloat + DualNum<Primitive = Self> + faer::traits::RealField + std::fmt::Display + Send + Sync
{
    /// Lossless-enough conversion from an `f64` literal or parameter.
    fn of(x: f64) -> Self {
        <Self as num_traits::NumCast>::from(x).expect("f64 literal representable")
    }
    /// Conversion to `f64` for reporting.
    fn as_f64(self) -> f64 {
        self.to_f64().unwrap_or(f64::NAN)
    }
}
impl<F> Float for F where
    F: DualNumFloat
        + DualNum<Primitive = F>
        + faer::traits::RealField
        + std::fmt::Display
        + Send
        + Sync
{
}

/// The crate's one precision-dependent tolerance: `single` when `F` is f32, `double` when it is
/// f64 (told apart by the machine epsilon of `F`, so any future precision with ε ≥ f32's takes
/// `single`).
#[inline]
pub fn tolerance<F: Float>(single: f64, double: f64) -> f64 {
    if epsilon::<F>() >= f64::from(f32::EPSILON) {
        single
    } else {
        double
    }
}

/// The distance within which a node generated in precision `F` counts as lying on a boundary
/// line or circle of a body of size `length`: 10⁻⁹·length in f64, 10⁻⁵·length in f32 (84 ε). Node
/// coordinates computed in `F` (products, sines and cosines) are off by a few ε·length, so a
/// tolerance below ε_F·length misses boundary nodes: in f32 the quarter disk's 10⁻⁹·a left the
/// rim and the symmetry plane at 90° unsupported (227 unknowns instead of 176), a mechanism
/// whose flat start the damped Newton could not get past.
#[inline]
pub fn node_tolerance<F: Float>(length: f64) -> f64 {
    tolerance::<F>(1e-5, 1e-9) * length
}

/// The machine epsilon of `F` as an f64 (2⁻²³ for f32, 2⁻⁵² for f64).
#[inline]
pub fn epsilon<F: Float>() -> f64 {
    <F as num_traits::Float>::epsilon().as_f64()
}

/// A number an energy can be evaluated in: `F` itself or any dual number over `F`.
pub trait Scalar<F: Float>: DualNum<Primitive = F> + Copy {}
impl<F: Float, T: DualNum<Primitive = F> + Copy> Scalar<F> for T {}

/// Lift an `f64` constant into any scalar over `F`.
#[inline]
pub fn lit<F: Float, T: Scalar<F>>(x: f64) -> T {
    T::from(F::of(x))
}

/// Determinant of a 2×2 matrix (written out: nalgebra's needs `RealField`, which we avoid).
#[inline]
pub fn det2<T: DualNum + Copy>(a: &Matrix2<T>) -> T {
    a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)]
}

/// Inverse of a 2×2 matrix, `None` when the determinant is exactly zero.
#[inline]
pub fn inv2<T: DualNum + Copy>(a: &Matrix2<T>) -> Option<Matrix2<T>> {
    let d = det2(a);
    if d.re() == T::Primitive::zero() {
        return None;
    }
    let r = d.recip();
    Some(Matrix2::new(
        a[(1, 1)] * r,
        -a[(0, 1)] * r,
        -a[(1, 0)] * r,
        a[(0, 0)] * r,
    ))
}

/// Determinant of a 3×3 matrix.
#[inline]
pub fn det3<T: DualNum + Copy>(a: &Matrix3<T>) -> T {
    a[(0, 0)] * (a[(1, 1)] * a[(2, 2)] - a[(1, 2)] * a[(2, 1)])
        - a[(0, 1)] * (a[(1, 0)] * a[(2, 2)] - a[(1, 2)] * a[(2, 0)])
        + a[(0, 2)] * (a[(1, 0)] * a[(2, 1)] - a[(1, 1)] * a[(2, 0)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerance_and_epsilon_follow_the_precision() {
        assert_eq!(tolerance::<f32>(1e-5, 1e-10), 1e-5);
        assert_eq!(tolerance::<f64>(1e-5, 1e-10), 1e-10);
        assert_eq!(epsilon::<f32>(), f32::EPSILON as f64);
        assert_eq!(epsilon::<f64>(), f64::EPSILON);
        assert_eq!(node_tolerance::<f64>(2.0), 2e-9);
        // above f32's rounding of a coordinate of that size, far below any mesh spacing
        assert!(node_tolerance::<f32>(2.0) > 16.0 * 2.0 * epsilon::<f32>());
    }
}
