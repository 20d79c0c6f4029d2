//! Fibre-reinforced fabric membranes — Oden & Kubitza §4.1.3, Eqs. (56)–(59), Fig. 3.
//!
//! An isotropic core (E, ν, G = E/2(1+ν)) reinforced by fibres (E_f, ν_f, G_f) occupying the area
//! fraction k, at angle α to the material's y₁ axis. The mean constants of the composite (Eq. 57):
//! E₁ = kE_f + (1−k)E along the fibres, E₂ = E E_f / (kE + (1−k)E_f) across them,
//! G_c = G G_f / (kG + (1−k)G_f), ν_c = kν_f + (1−k)ν. With ν₁₂ = ν_c, ν₂₁ = ν_c E₂/E₁ and
//! Δ = 1 − ν₁₂ν₂₁ (Eq. 59): a₁₁ = E₁/Δ, a₂₂ = E₂/Δ, a₁₂ = ν₁₂E₂/Δ, and the stiffness rotated by α
//! is Eq. (58). Small strain, large rotation: S = E_rot E on the Green–Lagrange strain (Eq. 53).
//!
//! The energy is written once, W = ½ εᶠ·a εᶠ with εᶠ the strain rotated into the fibre frame
//! ([`Fabric::energy`]), so the rotated constants of Eq. (58) come out of AD; the hand-written
//! Eq. (58) is [`Fabric::rotated_stiffness`], for verification.
//!
//! The strain vector is the membrane one, e = (E₁₁, E₂₂, E₁₂), in the element's frame. For the
//! fibre angle to mean the same thing in every triangle, build the triangles in a material frame
//! ([`crate::membrane::Tri3::with_direction`]: the local y₁ axis along a given in-plane direction,
//! not along the element's first edge); for the frustum y₁ is the meridian.
use super::law::{hyperelastic_response, ConstitutiveLaw, Response, StrainEnergy};
use super::MaterialError;
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};

/// A fibre-reinforced fabric (moduli in kg/cm²). Build it with [`Fabric::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fabric<F> {
    /// (E₁, E₂, G_c, ν_c) of Eq. (57).
    mean: [F; 4],
    /// Fibre angle α to the y₁ axis, rad.
    angle: F,
    /// (a₁₁, a₂₂, a₁₂) of Eq. (59).
    a: [F; 3],
}

impl<F: Float> Fabric<F> {
    /// Core (E, ν), fibres (E_f, ν_f), fibre area fraction k ∈ [0, 1], fibre angle α.
    /// Moduli positive, Poisson's ratios in (−1, ½), and the composite positive definite.
    pub fn new(core: (F, F), fibre: (F, F), fraction: F, angle: F) -> Result<Self, MaterialError> {
        let (e, nu) = core;
        let (ef, nuf) = fibre;
        super::positive("E", e.as_f64())?;
        super::positive("E_f", ef.as_f64())?;
        for (name, v) in [("nu", nu), ("nu_f", nuf)] {
            let v = v.as_f64();
            if !(v > -1.0 && v < 0.5) {
                return Err(MaterialError::NonPositive { name, value: v });
            }
        }
        let k = fraction;
        if !((0.0..=1.0).contains(&k.as_f64()) && angle.as_f64().is_finite()) {
            return Err(MaterialError::NonPositive {
                name: "k (fibre fraction in [0, 1]) or alpha",
                value: k.as_f64(),
            });
        }
        let one = F::one();
        let g = e / (F::TWO * (one + nu));
        let gf = ef / (F::TWO * (one + nuf));
        let e1 = k * ef + (one - k) * e;
        let e2 = e * ef / (k * e + (one - k) * ef);
        let gc = g * gf / (k * g + (one - k) * gf);
        let nuc = k * nuf + (one - k) * nu;
        let nu21 = nuc * e2 / e1;
        let delta = one - nuc * nu21;
        if !(delta.as_f64() > 0.0) {
            return Err(MaterialError::NonPositive {
                name: "1 - nu12 nu21",
                value: delta.as_f64(),
            });
        }
        Ok(Self {
            mean: [e1, e2, gc, nuc],
            angle,
            a: [e1 / delta, e2 / delta, nuc * e2 / delta],
        })
    }

    /// The mean constants (E₁, E₂, G_c, ν_c) of Eq. (57).
    pub fn mean(&self) -> [F; 4] {
        self.mean
    }

    /// Fibre angle α to the y₁ axis, rad.
    pub fn angle(&self) -> F {
        self.angle
    }

    /// The strain in the fibre frame (rotation of the tensor by −α): εᶠ = (E_ff, E_tt, E_ft).
    #[inline]
    pub fn fibre_strain<T: Scalar<F>>(&self, e: &SVector<T, 3>) -> [T; 3] {
        let (s, c) = (self.angle.sin(), self.angle.cos());
        let eff = e[0] * (c * c) + e[1] * (s * s) + e[2] * (F::TWO * s * c);
        let ett = e[0] * (s * s) + e[1] * (c * c) - e[2] * (F::TWO * s * c);
        let eft = (e[1] - e[0]) * (s * c) + e[2] * (c * c - s * s);
        [eff, ett, eft]
    }

    /// W = ½(a₁₁ε_f² + a₂₂ε_t² + 2a₁₂ε_fε_t) + 2G_c ε_ft² (tensor shear), over any scalar.
    #[inline]
    pub fn energy<T: Scalar<F>>(&self, e: &SVector<T, 3>) -> T {
        let [f, t, ft] = self.fibre_strain(e);
        let [a11, a22, a12] = self.a;
        (f * f * a11 + t * t * a22 + f * t * (a12 * F::TWO)) * F::HALF
            + ft * ft * (self.mean[2] * F::TWO)
    }

    /// Eq. (58) by hand in engineering Voigt (S₁₁, S₂₂, S₁₂) vs (E₁₁, E₂₂, 2E₁₂), then in the
    /// law's convention (σ₃ = 2S₁₂, e₃ = E₁₂): T E_rot T with T = diag(1, 1, 2). Verification only.
    pub fn rotated_stiffness(&self) -> SMatrix<F, 3, 3> {
        let (s, c) = (self.angle.sin(), self.angle.cos());
        let [a11, a22, a12] = self.a;
        let gc = self.mean[2];
        let (s2, c2) = (s * s, c * c);
        let two = F::TWO;
        let e1111 = a11 * c2 * c2 + a22 * s2 * s2 + two * (a12 + two * gc) * s2 * c2;
        let e2222 = a11 * s2 * s2 + a22 * c2 * c2 + two * (a12 + two * gc) * s2 * c2;
        let e1122 = (a11 + a22 - F::of(4.0) * gc) * s2 * c2 + a12 * (s2 * s2 + c2 * c2);
        let e1212 = (a11 + a22 - two * a12) * s2 * c2 + gc * (c2 - s2) * (c2 - s2);
        let e1112 = (a11 * c2 - a22 * s2 - (a12 + two * gc) * (c2 - s2)) * s * c;
        let e2212 = (a11 * s2 - a22 * c2 + (a12 + two * gc) * (c2 - s2)) * s * c;
        let m = SMatrix::<F, 3, 3>::new(
            e1111, e1122, e1112, e1122, e2222, e2212, e1112, e2212, e1212,
        );
        let t = SMatrix::<F, 3, 3>::from_diagonal(&SVector::from([F::one(), F::one(), two]));
        t * m * t
    }
}

impl<F: Float> StrainEnergy<F, 3> for Fabric<F> {
    #[inline]
    fn energy<T: Scalar<F>>(&self, e: &SVector<T, 3>) -> T {
        Fabric::energy(self, e)
    }
}

impl<F: Float> ConstitutiveLaw<F, 3> for Fabric<F> {
    type State = ();
    fn initial_state(&self) {}
    /// ψ, σ and the rotated stiffness by material-level AD of [`Fabric::energy`].
    #[inline]
    fn response(&self, e: &SVector<F, 3>, _state: &(), _dt: F) -> Response<F, 3> {
        hyperelastic_response(self, e)
    }
    fn advance(&self, _e: &SVector<F, 3>, _state: &(), _dt: F) {}
}
