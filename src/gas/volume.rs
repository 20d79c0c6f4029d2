//! The volume a surface encloses, written once over the scalar (f32, f64, dual numbers), so that
//! ∂V/∂x and ∂²V/∂x² come from forward AD.
//!
//! By the divergence theorem V = (1/3)∮ x·n dA over a closed surface, a sum of element terms:
//! - a flat triangle x₀x₁x₂ adds (1/6) x₀·(x₁ × x₂), the signed volume of the tetrahedron it
//!   spans with the origin, n on the side its node order turns right-handedly (the side the
//!   follower pressure of O&K Eqs. 89–94 pushes);
//! - a frustum (r₀, z₀)–(r₁, z₁) of a meridian adds (2π/3) ∫₀¹ r (z r′ − r z′) dξ, exactly by two
//!   Gauss points (a cubic), n = (−z′, r′) on the meridian's left as it runs (the side of the
//!   frustum's pressure, `membrane::pressure::axisym_load`).
//!
//! Summed over a closed surface, p ∂V/∂x is the follower-pressure load and p ∂²V/∂x² its load
//! stiffness, element terms apart (they differ element by element by terms that cancel in the
//! sum); `tests/gas.rs` shows both to round-off.
use crate::ad;
use crate::membrane::axisym2::gauss2;
use crate::scalar::{lit, Float, Scalar};
use nalgebra::{SMatrix, SVector, Vector3};

/// (1/6) x₀·(x₁ × x₂) of a triangle x = (x₀, y₀, z₀, x₁, …, z₂).
#[inline]
pub fn triangle_volume<F: Float, T: Scalar<F>>(x: &SVector<T, 9>) -> T {
    let node = |a: usize| Vector3::new(x[3 * a], x[3 * a + 1], x[3 * a + 2]);
    node(0).dot(&node(1).cross(&node(2))) * lit::<F, T>(1.0 / 6.0)
}

/// (2π/3) ∫₀¹ r (z r′ − r z′) dξ of a frustum x = (r₀, z₀, r₁, z₁).
#[inline]
pub fn frustum_volume<F: Float, T: Scalar<F>>(x: &SVector<T, 4>) -> T {
    let (dr, dz) = (x[2] - x[0], x[3] - x[1]);
    let mut v = T::zero();
    for (xi, w) in gauss2::<F>() {
        let r = x[0] * (F::one() - xi) + x[2] * xi;
        let z = x[1] * (F::one() - xi) + x[3] * xi;
        v += r * (z * dr - r * dz) * w;
    }
    v * (F::TWO * F::PI() / F::of(3.0))
}

/// A triangle's volume term, its gradient and its Hessian by second-order forward AD.
pub fn triangle_volume_hessian<F: Float>(
    x: &SVector<F, 9>,
) -> (F, SVector<F, 9>, SMatrix<F, 9, 9>) {
    ad::energy_hessian(|x| triangle_volume::<F, _>(&x), x)
}

/// A frustum's volume term, its gradient and its Hessian by second-order forward AD.
pub fn frustum_volume_hessian<F: Float>(x: &SVector<F, 4>) -> (F, SVector<F, 4>, SMatrix<F, 4, 4>) {
    ad::energy_hessian(|x| frustum_volume::<F, _>(&x), x)
}
