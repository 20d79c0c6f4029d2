//! Consistent mass of the membrane elements — Oden & Kubitza §3, Eq. (19): the kinetic energy
//! T = ½ ∫_{V₀} ρ₀ v·v dV₀ (ρ₀ the mass density per unit *reference* volume) with the velocity
//! interpolated by the element's own shape functions, v = Σ_N ψ_N v_N, so T = ½ v_eᵀ M_e v_e and
//! M_e = ∂²T/∂v_e² (Eq. 19: m_NM = ∫ ρ₀ ψ_N ψ_M dV₀ times the identity in the components).
//!
//! T is written once over the scalar ([`tri3_kinetic_energy`], [`axisym2_kinetic_energy`]) and M
//! is its Hessian by AD ([`tri3_mass`], [`axisym2_mass`]); the closed forms beside them
//! ([`tri3_mass_closed_form`], [`axisym2_mass_closed_form`]) are for the tests. Both masses are
//! constant: they do not depend on the deformation (the reference volume carries the mass).
use crate::ad;
use crate::discrete::mass::{check_density, ConsistentMass, DensityError};
use crate::membrane::axisym2::gauss2;
use crate::membrane::{Axisym2, Tri3};
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};

/// Kinetic energy ½ ρ₀ h₀ ∫_{A₀} |v|² dA₀ of a triangle with nodal velocities v (9, node-major),
/// integrated by the edge-midpoint rule (exact for the quadratic integrand). A building block:
/// the density is not checked here, [`tri3_mass`] checks it.
pub fn tri3_kinetic_energy<F: Float, T: Scalar<F>>(
    tri: &Tri3<F>,
    density: F,
    v: &SVector<T, 9>,
) -> T {
    let mut sum = T::zero();
    // midpoints of the edges: ψ = ½ at two nodes, 0 at the third
    for (a, b) in [(0usize, 1usize), (1, 2), (2, 0)] {
        for i in 0..3 {
            let vi = (v[3 * a + i] + v[3 * b + i]) * F::HALF;
            sum += vi * vi;
        }
    }
    sum * (F::HALF * density * tri.thickness * tri.area / F::of(3.0))
}

/// Consistent mass of a triangle, M_e = ∂²T/∂v² by AD of [`tri3_kinetic_energy`] (Eq. 19); the
/// density must be positive and finite ([`DensityError`]).
pub fn tri3_mass<F: Float>(tri: &Tri3<F>, density: F) -> Result<SMatrix<F, 9, 9>, DensityError> {
    check_density(density)?;
    Ok(ad::energy_hessian(|v| tri3_kinetic_energy(tri, density, &v), &SVector::zeros()).2)
}

/// Closed form: m_NM = ρ₀ h₀ A₀ (1 + δ_NM)/12 times the 3×3 identity (density checked as by
/// [`tri3_mass`]).
pub fn tri3_mass_closed_form<F: Float>(
    tri: &Tri3<F>,
    density: F,
) -> Result<SMatrix<F, 9, 9>, DensityError> {
    check_density(density)?;
    let m = density * tri.thickness * tri.area / F::of(12.0);
    Ok(SMatrix::from_fn(|r, c| {
        if r % 3 != c % 3 {
            F::zero()
        } else if r / 3 == c / 3 {
            m * F::TWO
        } else {
            m
        }
    }))
}

/// Kinetic energy of a frustum, ½ ρ₀ h₀ 2π L ∫₀¹ R(ξ) (ṙ² + ż²) dξ with the velocities
/// v = (ṙ₀, ż₀, ṙ₁, ż₁) interpolated linearly; two Gauss points integrate the cubic exactly. A
/// building block: the density is not checked here, [`axisym2_mass`] checks it.
pub fn axisym2_kinetic_energy<F: Float, T: Scalar<F>>(
    el: &Axisym2<F>,
    density: F,
    v: &SVector<T, 4>,
) -> T {
    let mut sum = T::zero();
    for (xi, w) in gauss2::<F>() {
        let big_r = el.x_ref[0] * (F::one() - xi) + el.x_ref[2] * xi;
        let vr = v[0] * (F::one() - xi) + v[2] * xi;
        let vz = v[1] * (F::one() - xi) + v[3] * xi;
        sum += (vr * vr + vz * vz) * (w * big_r);
    }
    sum * (F::HALF * density * el.thickness * F::TWO * F::PI() * el.length)
}

/// Consistent mass of a frustum by AD of [`axisym2_kinetic_energy`] (Eq. 19, axisymmetric); the
/// density must be positive and finite ([`DensityError`]).
pub fn axisym2_mass<F: Float>(
    el: &Axisym2<F>,
    density: F,
) -> Result<SMatrix<F, 4, 4>, DensityError> {
    check_density(density)?;
    Ok(ad::energy_hessian(
        |v| axisym2_kinetic_energy(el, density, &v),
        &SVector::zeros(),
    )
    .2)
}

/// Closed form: with c = 2π ρ₀ h₀ L, m₀₀ = c (R₀/4 + R₁/12), m₀₁ = c (R₀ + R₁)/12,
/// m₁₁ = c (R₀/12 + R₁/4), the same for r and z, no r–z coupling (density checked as by
/// [`axisym2_mass`]).
pub fn axisym2_mass_closed_form<F: Float>(
    el: &Axisym2<F>,
    density: F,
) -> Result<SMatrix<F, 4, 4>, DensityError> {
    check_density(density)?;
    let c = F::TWO * F::PI() * density * el.thickness * el.length;
    let (r0, r1) = (el.x_ref[0], el.x_ref[2]);
    let twelve = F::of(12.0);
    let m = [
        [c * (r0 / F::of(4.0) + r1 / twelve), c * (r0 + r1) / twelve],
        [c * (r0 + r1) / twelve, c * (r0 / twelve + r1 / F::of(4.0))],
    ];
    Ok(SMatrix::from_fn(|r, cc| {
        if r % 2 != cc % 2 {
            F::zero()
        } else {
            m[r / 2][cc / 2]
        }
    }))
}

impl<F: Float> ConsistentMass<F, 9> for Tri3<F> {
    fn consistent_mass(
        &self,
        density: F,
        _u: &SVector<F, 9>,
    ) -> Result<SMatrix<F, 9, 9>, DensityError> {
        tri3_mass(self, density)
    }
}

impl<F: Float> ConsistentMass<F, 4> for Axisym2<F> {
    fn consistent_mass(
        &self,
        density: F,
        _u: &SVector<F, 4>,
    ) -> Result<SMatrix<F, 4, 4>, DensityError> {
        axisym2_mass(self, density)
    }
}
