//! Hookean metal membranes — Oden & Kubitza §4.1.3, Eqs. (53)–(56).
//!
//! Small strains (large displacements allowed): the strain energy is quadratic in the
//! Green–Lagrange strain γ_αβ = ½(C_αβ − δ_αβ) (Eq. 6), W = ½ E^{αβλμ} γ_αβ γ_λμ (Eq. 53), so the
//! 2nd Piola–Kirchhoff stress is linear in it, S^{αβ} = E^{αβλμ} γ_λμ (Eq. 54) — the
//! St Venant–Kirchhoff membrane. For an isotropic sheet in plane stress (Eq. 56)
//! E^{αβλμ} = G (δ^{αλ}δ^{βμ} + δ^{αμ}δ^{βλ}) + λ* δ^{αβ}δ^{λμ}, G = E/(2(1+ν)),
//! λ* = Eν/(1−ν²) (the plane-stress Lamé constant), i.e. W = G γ:γ + ½ λ* (tr γ)².
//! The OCR of Eqs. (53)–(56) is garbled; the isotropic plane-stress form above is the standard
//! one their text describes ("E Young's modulus and ν Poisson's ratio") and reproduces
//! S₁₁ = E γ₁₁ in uniaxial stress (the tests check it).
//!
//! The same energy in one dimension, W = ½ E γ², γ = ½(λ² − 1), is the axial bar of the §6.1
//! stiffeners ([`AxialEnergy`], `membrane::bar`).
use super::{positive, MaterialError, MembraneEnergy};
use crate::scalar::{Float, Scalar};
use nalgebra::Matrix2;

/// Isotropic Hookean (St Venant–Kirchhoff) membrane in plane stress, Eqs. (53)–(56). Built by
/// [`Hookean::new`] only (E > 0, −1 < ν < ½); read the constants by [`Hookean::young`],
/// [`Hookean::nu`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hookean<F> {
    /// Young's modulus E, kg/cm².
    young: F,
    /// Poisson's ratio ν.
    nu: F,
}

impl<F: Float> Hookean<F> {
    /// E > 0 and finite, −1 < ν < ½.
    pub fn new(young: F, nu: F) -> Result<Self, MaterialError> {
        positive("E", young.as_f64())?;
        let v = nu.as_f64();
        if !(v > -1.0 && v < 0.5) {
            return Err(MaterialError::Poisson { nu: v });
        }
        Ok(Self { young, nu })
    }

    /// Young's modulus E, kg/cm².
    pub fn young(&self) -> F {
        self.young
    }

    /// Poisson's ratio ν.
    pub fn nu(&self) -> F {
        self.nu
    }

    /// Shear modulus G = E / (2(1 + ν)).
    pub fn shear_modulus(&self) -> F {
        self.young / ((F::one() + self.nu) * F::TWO)
    }

    /// Plane-stress Lamé constant λ* = Eν / (1 − ν²).
    pub fn lambda_plane_stress(&self) -> F {
        self.young * self.nu / (F::one() - self.nu * self.nu)
    }
}

impl<F: Float> MembraneEnergy<F> for Hookean<F> {
    /// W = G γ:γ + ½ λ* (tr γ)², γ = ½(C − I) (Eqs. 53, 56).
    #[inline]
    fn energy<T: Scalar<F>>(&self, c: &Matrix2<T>) -> T {
        let g00 = (c[(0, 0)] - F::one()) * F::HALF;
        let g11 = (c[(1, 1)] - F::one()) * F::HALF;
        let g01 = c[(0, 1)] * F::HALF;
        let g10 = c[(1, 0)] * F::HALF;
        let tr = g00 + g11;
        (g00 * g00 + g11 * g11 + g01 * g10 * F::TWO) * self.shear_modulus()
            + tr * tr * (self.lambda_plane_stress() * F::HALF)
    }
}

/// Strain energy per unit reference volume of an axial member as a function of C = λ² (the
/// squared stretch of its axis): the 1-D counterpart of [`MembraneEnergy`].
pub trait AxialEnergy<F: Float>: Sync {
    /// W(C), written once for every scalar.
    fn energy<T: Scalar<F>>(&self, c: T) -> T;
}

impl<F: Float> AxialEnergy<F> for Hookean<F> {
    /// W = ½ E γ², γ = ½(C − 1): the bar of Eq. (53) in one dimension (uniaxial stress, ν
    /// plays no part).
    #[inline]
    fn energy<T: Scalar<F>>(&self, c: T) -> T {
        let g = (c - F::one()) * F::HALF;
        g * g * (self.young * F::HALF)
    }
}
