//! Linear elasticity in Lagrangian form, S = C E (Larsen & Popov Eq. 7), in plane stress
//! through the thickness: the Hookean material of the elastic shell examples, a
//! [`StrainEnergy`] on the shell's strain vector e = (E_ss, E_θθ, E_st).
use super::law::{hyperelastic_response, ConstitutiveLaw, Response, StrainEnergy};
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};

/// Bad elastic constants.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ElasticError {
    /// E ≤ 0, ν ∉ (−1, ½) or κ ≤ 0 (or not finite).
    #[error("elastic constants out of range: E = {young}, ν = {nu}, κ = {shear_factor}")]
    OutOfRange {
        young: f64,
        nu: f64,
        shear_factor: f64,
    },
}

/// Isotropic linear elasticity between the Green–Lagrange strain and the 2nd Piola–Kirchhoff
/// stress, plane stress (S_tt = 0) with transverse shear S_st = 2κG E_st. The fields are private:
/// the constants are validated once, by the constructors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearElastic<F> {
    /// Young's modulus, psi.
    young: F,
    /// Poisson's ratio.
    nu: F,
    /// Transverse shear factor κ (5/6 for a homogeneous section; 1 uses the 3-D shear modulus).
    shear_factor: F,
}

impl<F: Float> LinearElastic<F> {
    /// Constants with κ = 5/6; E > 0, −1 < ν < ½.
    pub fn new(young: F, nu: F) -> Result<Self, ElasticError> {
        Self::with_shear_factor(young, nu, F::of(5.0 / 6.0))
    }

    /// Constants with a chosen shear factor κ > 0.
    pub fn with_shear_factor(young: F, nu: F, shear_factor: F) -> Result<Self, ElasticError> {
        let (e, v, k) = (young.as_f64(), nu.as_f64(), shear_factor.as_f64());
        let ok = e.is_finite() && e > 0.0 && v > -1.0 && v < 0.5 && k.is_finite() && k > 0.0;
        if ok {
            Ok(Self {
                young,
                nu,
                shear_factor,
            })
        } else {
            Err(ElasticError::OutOfRange {
                young: e,
                nu: v,
                shear_factor: k,
            })
        }
    }

    /// Young's modulus E.
    pub fn young(&self) -> F {
        self.young
    }
    /// Poisson's ratio ν.
    pub fn nu(&self) -> F {
        self.nu
    }
    /// Transverse shear factor κ.
    pub fn shear_factor(&self) -> F {
        self.shear_factor
    }

    /// The plane-stress operator D̂ of unit Young's modulus, ∂²W/∂e² for E = 1 (by AD of
    /// [`Self::energy`]): the elasticity that a viscoelastic law with constant ν scales by E(t).
    pub fn unit_operator(nu: F, shear_factor: F) -> Result<SMatrix<F, 3, 3>, ElasticError> {
        let unit = Self::with_shear_factor(F::one(), nu, shear_factor)?;
        Ok(hyperelastic_response(&unit, &SVector::zeros()).2)
    }

    /// Energy density W = ½ S : E for the strains (E_ss, E_θθ, E_st):
    /// S_ss = E/(1−ν²)(E_ss + νE_θθ), S_θθ = E/(1−ν²)(E_θθ + νE_ss), S_st = 2κG E_st.
    #[inline]
    pub fn energy<T: Scalar<F>>(&self, e_ss: T, e_tt: T, e_st: T) -> T {
        let d = self.young / (F::one() - self.nu * self.nu);
        let g2 = self.young / (F::one() + self.nu) * self.shear_factor; // 2κG
        let s_ss = (e_ss + e_tt * self.nu) * d;
        let s_tt = (e_tt + e_ss * self.nu) * d;
        (s_ss * e_ss + s_tt * e_tt) * F::HALF + e_st * e_st * g2
    }
}

impl<F: Float> StrainEnergy<F, 3> for LinearElastic<F> {
    #[inline]
    fn energy<T: Scalar<F>>(&self, e: &SVector<T, 3>) -> T {
        LinearElastic::energy(self, e[0], e[1], e[2])
    }
}

impl<F: Float> ConstitutiveLaw<F, 3> for LinearElastic<F> {
    type State = ();
    fn initial_state(&self) {}
    /// W, S and C by material-level AD of [`LinearElastic::energy`].
    #[inline]
    fn response(&self, e: &SVector<F, 3>, _state: &(), _dt: F) -> Response<F, 3> {
        hyperelastic_response(self, e)
    }
    fn advance(&self, _e: &SVector<F, 3>, _state: &(), _dt: F) {}
}
