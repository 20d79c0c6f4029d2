//! Constitutive laws, generic over the scalar: the one [`ConstitutiveLaw`] design for elastic
//! and history-dependent laws ([`law`]), the shell's plane-stress Lagrangian elasticity
//! ([`LinearElastic`], Larsen & Popov Eq. 7) and Prony viscoelasticity ([`Prony`], Eqs. 12–17),
//! and the strain-energy functions of incompressible rubber membranes.
//!
//! Oden & Kubitza §4.1.1: an isotropic incompressible membrane has W = W(I₁, I₂) with I₃ = 1
//! (Eq. 37); for a thin sheet in plane stress the through-thickness stretch follows from
//! incompressibility, λ₃² = 1/det C, where C is the 2×2 in-plane right Cauchy–Green tensor.
//! Then I₁ = tr C + 1/det C and I₂ = det C + tr C/det C (Eqs. 44–45).
//!
//! A material is a struct and one generic function [`MembraneEnergy::energy`]; stresses (Eq. 40,
//! S = 2 ∂W/∂C) and tangents come from forward AD of that one function, for every element.
use crate::scalar::{det2, Float, Scalar};
use nalgebra::Matrix2;

pub mod fabric;
pub mod hbl;
mod hookean;
pub mod law;
mod linear_elastic;
pub mod membrane_law;
mod mooney;
mod neo_hookean;
pub mod plastic;
pub mod prony;
pub mod prony_hand;
pub mod relaxed;
pub use hookean::{AxialEnergy, Hookean};
pub mod voigt;
pub use fabric::Fabric;
pub use hbl::Hbl;
pub use law::{ConstitutiveLaw, Hyperelastic, StateVariable, StrainEnergy};
pub use linear_elastic::{ElasticError, LinearElastic};
pub use membrane_law::Membrane;
pub use mooney::Mooney;
pub use neo_hookean::NeoHookean;
pub use plastic::{J2Plastic, PlasticError, PlasticState};
pub use prony::{Prony, PronyState};
pub use relaxed::{Isotropic, Relaxed, Tension, WrinkleState};
pub use voigt::{Voigt, VoigtState};

/// Bad material constants, reported by the constructors.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialError {
    /// A constant that must be positive is not (or is not finite).
    #[error("material constant {name} = {value} must be positive and finite")]
    NonPositive { name: &'static str, value: f64 },
    /// A constant of the `index`-th term of a series (1-based) that must be positive is not.
    #[error("material constant {name} of term {index} = {value} must be positive and finite")]
    NonPositiveTerm {
        name: &'static str,
        index: usize,
        value: f64,
    },
    /// Poisson's ratio outside (−1, ½).
    #[error("Poisson's ratio ν = {nu} must lie in (−1, ½)")]
    Poisson { nu: f64 },
    /// Elastic constants out of range (ν ∉ (−1, ½), say).
    #[error(transparent)]
    Elastic(#[from] ElasticError),
    /// Elasto-plastic constants out of range.
    #[error(transparent)]
    Plastic(plastic::PlasticError),
}

/// Strain energy per unit reference volume W(C) of a membrane, C the 2×2 in-plane right
/// Cauchy–Green tensor (units of stress, kg/cm² in the Oden–Kubitza scenes).
pub trait MembraneEnergy<F: Float>: Sync {
    /// W(C), written once for every scalar: f32, f64 and num-dual numbers over them.
    fn energy<T: Scalar<F>>(&self, c: &Matrix2<T>) -> T;
}

/// W = tr C / 2: the energy of a unit isotropic membrane tension (not a rubber; a metric: the
/// membrane elements' damping metric of singular starts).
pub struct UnitTension;
impl<F: Float> MembraneEnergy<F> for UnitTension {
    fn energy<T: Scalar<F>>(&self, c: &Matrix2<T>) -> T {
        (c[(0, 0)] + c[(1, 1)]) * F::HALF
    }
}

/// The invariants (I₁, I₂) of the 3-D right Cauchy–Green tensor of an incompressible membrane,
/// with C₃₃ = λ₃² = 1/det C. Oden & Kubitza Eqs. (44)–(45).
#[inline]
pub fn incompressible_invariants<F: Float, T: Scalar<F>>(c: &Matrix2<T>) -> (T, T) {
    let det_c = det2(c);
    let c33 = det_c.recip();
    let tr = c[(0, 0)] + c[(1, 1)];
    (tr + c33, det_c + tr * c33)
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), MaterialError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MaterialError::NonPositive { name, value })
    }
}

pub(crate) fn positive_term(
    name: &'static str,
    index: usize,
    value: f64,
) -> Result<(), MaterialError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MaterialError::NonPositiveTerm { name, index, value })
    }
}
