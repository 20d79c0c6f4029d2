//! Elasto-plastic membranes — Oden & Kubitza §4.3, Eqs. (65)–(77), Fig. 6: plane-stress J2
//! (von Mises) plasticity with the bilinear uniaxial law of Fig. 6 (isotropic linear hardening).
//!
//! As in the paper the Green–Lagrange strain is split additively, E = Eᵉ + Eᵖ (small strain,
//! large rotation, Eq. 65b), the 2nd Piola–Kirchhoff stress is S = C Eᵉ (Eq. 66, plane-stress
//! Hooke), the yield surface is the von Mises one in the deviator (Eqs. 67–69), plastic flow is
//! normal to it (Eq. 70) and the hardening follows the strain history (Eq. 71). The paper
//! integrates the rate equations by small forward increments (Pope's method, Eqs. 72–77); we use
//! the backward-Euler return mapping of plane-stress J2 (Simo & Taylor 1986; Simo & Hughes,
//! *Computational Inelasticity* §3.4), which satisfies the yield condition exactly at the end of
//! every step whatever its size.
//!
//! Notation (engineering Voigt inside this file): ε = (E₁₁, E₂₂, 2E₁₂), S = (S₁₁, S₂₂, S₁₂),
//! P = ⅓[[2, −1, 0], [−1, 2, 0], [0, 0, 6]] so that SᵀPS = ⅔ σ²_vM, the yield function
//! φ = ½ SᵀPS − ⅓ κ²(α), κ(α) = σ_y + H α with the plastic modulus H = E E_t / (E − E_t) of a
//! bilinear law whose slope after yield is E_t (Fig. 6: E_t = E/20), and α the equivalent plastic
//! strain. The return mapping S(Δγ) = (I + Δγ C P)⁻¹ S_trial is diagonal in the common
//! eigenbasis of C and P, and the consistency condition is one scalar equation
//! φ̄(Δγ) = ½ f̄²(Δγ) − ⅓ κ²(α_n + √⅔ Δγ f̄(Δγ)) = 0 with
//! f̄² = (S₁₁+S₂₂)²_tr / (6 (1 + EΔγ/(3(1−ν)))²) + (½(S₂₂−S₁₁)² + 2S₁₂²)_tr / (1 + 2GΔγ)².
//!
//! [`J2Plastic::stress`] is that update written once over any scalar: the local Newton iteration
//! for Δγ converges on the real parts (in F), then one more iteration runs in the dual numbers of
//! the caller from the converged value, so the derivative parts are those of the implicit function
//! Δγ(ε) and the AD Jacobian of the update is the consistent (algorithmic) tangent. The hand-derived consistent
//! tangent (Simo & Hughes Eq. 3.4.x: C_alg = Ξ − (ΞPS)(ΞPS)ᵀ / (SᵀPΞPS + β̄)) is
//! [`J2Plastic::hand_tangent`], for verification only.
//!
//! The law's strain vector is that of every membrane element, e = (E₁₁, E₂₂, E₁₂) with tensor
//! shear, and σ = (S₁₁, S₂₂, 2S₁₂) is conjugate to it.
use super::law::{ConstitutiveLaw, Response, StateVariable};
use super::MaterialError;
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};

/// Inverse of a non-singular 3×3 matrix by cofactors (verification helper).
fn inv3<F: Float>(a: &SMatrix<F, 3, 3>) -> SMatrix<F, 3, 3> {
    let m = nalgebra::Matrix3::from_fn(|i, j| a[(i, j)]);
    let det = crate::scalar::det3(&m);
    SMatrix::<F, 3, 3>::from_fn(|i, j| {
        // cofactor of (j, i)
        let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
        let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
        (a[(r0, c0)] * a[(r1, c1)] - a[(r0, c1)] * a[(r1, c0)]) / det
    })
}

/// Bad constants of the elasto-plastic law.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PlasticError {
    /// Young's modulus, the yield stress or the slope after yield is not positive and finite.
    #[error("elasto-plastic constant {name} = {value} must be positive and finite")]
    NonPositive { name: &'static str, value: f64 },
    /// Poisson's ratio outside (−1, ½).
    #[error("Poisson's ratio ν = {0} must lie in (−1, 1/2)")]
    Poisson(f64),
    /// The slope after yield is not below Young's modulus (no positive plastic modulus).
    #[error("slope after yield E_t = {tangent} must be below Young's modulus E = {young}")]
    Softening { tangent: f64, young: f64 },
}

impl From<PlasticError> for MaterialError {
    fn from(e: PlasticError) -> Self {
        match e {
            PlasticError::NonPositive { name, value } => MaterialError::NonPositive { name, value },
            other => MaterialError::Plastic(other),
        }
    }
}

/// Plane-stress J2 plasticity with linear isotropic hardening (the bilinear law of Fig. 6).
/// Fields are private: build it with [`J2Plastic::new`], which validates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct J2Plastic<F> {
    young: F,
    nu: F,
    yield_stress: F,
    /// Slope of the uniaxial stress–strain line after yield, E_t.
    tangent: F,
    /// Plastic modulus H = E E_t / (E − E_t).
    hardening: F,
}

/// The committed history of one quadrature point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasticState<F: Float> {
    /// Plastic strain (Eᵖ₁₁, Eᵖ₂₂, Eᵖ₁₂), tensor shear like the law's strain vector.
    pub plastic_strain: SVector<F, 3>,
    /// Equivalent plastic strain α.
    pub alpha: F,
}

/// Result of one return mapping over a scalar `T`.
#[derive(Debug, Clone, Copy)]
pub struct Update<T> {
    /// Stress (S₁₁, S₂₂, S₁₂).
    pub stress: [T; 3],
    /// Plastic multiplier Δγ of the step (0: elastic).
    pub dgamma: T,
    /// Equivalent plastic strain at the end of the step.
    pub alpha: T,
    /// Local Newton iterations.
    pub iterations: usize,
}

impl<F: Float> J2Plastic<F> {
    /// E > 0, −1 < ν < ½, σ_y > 0, 0 < E_t < E (all finite).
    pub fn new(young: F, nu: F, yield_stress: F, tangent: F) -> Result<Self, PlasticError> {
        let pos = |name: &'static str, v: F| {
            let v = v.as_f64();
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(PlasticError::NonPositive { name, value: v })
            }
        };
        pos("E", young)?;
        pos("sigma_y", yield_stress)?;
        pos("E_t", tangent)?;
        let v = nu.as_f64();
        if !(v > -1.0 && v < 0.5) {
            return Err(PlasticError::Poisson(v));
        }
        if !(tangent < young) {
            return Err(PlasticError::Softening {
                tangent: tangent.as_f64(),
                young: young.as_f64(),
            });
        }
        Ok(Self {
            young,
            nu,
            yield_stress,
            tangent,
            hardening: young * tangent / (young - tangent),
        })
    }

    /// Young's modulus E.
    pub fn young(&self) -> F {
        self.young
    }
    /// Poisson's ratio ν.
    pub fn nu(&self) -> F {
        self.nu
    }
    /// Initial yield stress σ_y.
    pub fn yield_stress(&self) -> F {
        self.yield_stress
    }
    /// Slope after yield E_t of the uniaxial bilinear law.
    pub fn tangent_modulus(&self) -> F {
        self.tangent
    }
    /// Plastic modulus H = E E_t / (E − E_t).
    pub fn hardening(&self) -> F {
        self.hardening
    }
    /// Current yield stress κ(α) = σ_y + H α.
    pub fn kappa<T: Scalar<F>>(&self, alpha: T) -> T {
        alpha * self.hardening + self.yield_stress
    }

    /// Plane-stress elasticity in engineering Voigt notation (Eq. 66 for isotropy, Eq. 56).
    pub fn elastic_matrix(&self) -> SMatrix<F, 3, 3> {
        let d = self.young / (F::one() - self.nu * self.nu);
        SMatrix::<F, 3, 3>::new(
            d,
            d * self.nu,
            F::zero(),
            d * self.nu,
            d,
            F::zero(),
            F::zero(),
            F::zero(),
            self.young / (F::TWO * (F::one() + self.nu)),
        )
    }

    /// The elastic compliance C⁻¹ (engineering Voigt).
    pub fn compliance(&self) -> SMatrix<F, 3, 3> {
        let r = self.young.recip();
        SMatrix::<F, 3, 3>::new(
            r,
            -self.nu * r,
            F::zero(),
            -self.nu * r,
            r,
            F::zero(),
            F::zero(),
            F::zero(),
            (F::one() + self.nu) * F::TWO * r,
        )
    }

    /// The projector P (engineering Voigt): SᵀPS = ⅔ σ²_vM.
    pub fn projector() -> SMatrix<F, 3, 3> {
        let t = F::of(1.0 / 3.0);
        SMatrix::<F, 3, 3>::new(
            t * F::TWO,
            -t,
            F::zero(),
            -t,
            t * F::TWO,
            F::zero(),
            F::zero(),
            F::zero(),
            F::TWO,
        )
    }

    /// Von Mises stress of (S₁₁, S₂₂, S₁₂).
    pub fn von_mises<T: Scalar<F>>(s: &[T; 3]) -> T {
        (s[0] * s[0] + s[1] * s[1] - s[0] * s[1] + s[2] * s[2] * F::of(3.0)).sqrt()
    }

    /// The return mapping over any scalar (the one place the law is written): the trial stress
    /// from e and the committed plastic strain, the elastic check φ(S_tr) ≤ 0 and, if violated,
    /// the scalar consistency equation φ̄(Δγ) = 0 by Newton's method in T, then the scaled stress.
    pub fn update<T: Scalar<F>>(&self, e: &SVector<T, 3>, state: &PlasticState<F>) -> Update<T> {
        let (young, nu) = (self.young, self.nu);
        let g = young / (F::TWO * (F::one() + nu));
        let d = young / (F::one() - nu * nu);
        let ep = state.plastic_strain;
        // elastic strain, engineering shear
        let x0 = e[0] - T::from(ep[0]);
        let x1 = e[1] - T::from(ep[1]);
        let x2 = (e[2] - T::from(ep[2])) * F::TWO;
        let s_tr = [(x0 + x1 * nu) * d, (x1 + x0 * nu) * d, x2 * g];
        // spectral components of the trial stress: a = S₁₁ + S₂₂, b² = ½(S₂₂−S₁₁)² + 2S₁₂²
        let a = s_tr[0] + s_tr[1];
        let bdiff = s_tr[1] - s_tr[0];
        let a2 = a * a * F::of(1.0 / 6.0);
        let b2 = bdiff * bdiff * F::HALF + s_tr[2] * s_tr[2] * F::TWO;
        let alpha_n = T::from(state.alpha);
        let third = F::of(1.0 / 3.0);
        let k0 = self.kappa(alpha_n);
        let phi_tr = (a2 + b2) * F::HALF - k0 * k0 * third;
        // relative yield tolerance: round-off of φ ~ ε κ²
        let tol = F::epsilon() * F::of(64.0);
        if phi_tr.re() <= tol * (k0.re() * k0.re()) {
            return Update {
                stress: s_tr,
                dgamma: T::zero(),
                alpha: alpha_n,
                iterations: 0,
            };
        }
        let q1 = young / (F::of(3.0) * (F::one() - nu));
        let q2 = g * F::TWO;
        let r23 = F::of((2.0f64 / 3.0).sqrt());
        // the local Newton iteration on the real parts (in F, cheap), to round-off …
        let (a2r, b2r, anr) = (a2.re(), b2.re(), state.alpha);
        let mut dgr = F::zero();
        let mut iterations = 0;
        loop {
            let (r, dr) = self.consistency(dgr, a2r, b2r, anr);
            let step = r / dr;
            dgr -= step;
            iterations += 1;
            let done = step.abs() <= tol * dgr.abs() || r.abs() <= tol * (k0.re() * k0.re());
            if done || iterations > 60 {
                break;
            }
        }
        // … then one Newton iteration in the caller's scalar from the converged value: its
        // derivative parts are those of the implicit function Δγ(ε) (the consistent linearisation),
        // its real part moves by the round-off residual only
        let (r, dr) = self.consistency(T::from(dgr), a2, b2, alpha_n);
        let dg = T::from(dgr) - r / dr;
        iterations += 1;
        let s1 = (dg * q1 + F::one()).recip();
        let s2 = (dg * q2 + F::one()).recip();
        let am = a * s1;
        let bm = bdiff * s2;
        let stress = [(am - bm) * F::HALF, (am + bm) * F::HALF, s_tr[2] * s2];
        let f = (am * am * F::of(1.0 / 6.0) + bm * bm * F::HALF + stress[2] * stress[2] * F::TWO)
            .sqrt();
        Update {
            stress,
            dgamma: dg,
            alpha: alpha_n + dg * f * r23,
            iterations,
        }
    }

    /// φ̄(Δγ) and dφ̄/dΔγ over any scalar, for the trial invariants a² = (S₁₁+S₂₂)²/6,
    /// b² = ½(S₂₂−S₁₁)² + 2S₁₂² and α_n (the derivative only sets the local convergence rate).
    #[inline]
    fn consistency<T: Scalar<F>>(&self, dg: T, a2: T, b2: T, alpha_n: T) -> (T, T) {
        let g = self.young / (F::TWO * (F::one() + self.nu));
        let q1 = self.young / (F::of(3.0) * (F::one() - self.nu));
        let q2 = g * F::TWO;
        let r23 = F::of((2.0f64 / 3.0).sqrt());
        let third = F::of(1.0 / 3.0);
        let d1 = dg * q1 + F::one();
        let d2 = dg * q2 + F::one();
        let f2 = a2 / (d1 * d1) + b2 / (d2 * d2);
        let df2 = -(a2 * q1 * F::TWO) / (d1 * d1 * d1) - (b2 * q2 * F::TWO) / (d2 * d2 * d2);
        let f = f2.sqrt();
        let df = df2 / (f * F::TWO);
        let kap = self.kappa(alpha_n + dg * f * r23);
        let dkap = (f + dg * df) * (self.hardening * r23);
        (
            f2 * F::HALF - kap * kap * third,
            df2 * F::HALF - kap * dkap * (third * F::TWO),
        )
    }

    /// σ = (S₁₁, S₂₂, 2S₁₂) at the end of the step over any scalar: [`Self::update`]'s stress in
    /// the law's convention. Its AD Jacobian is the consistent tangent.
    pub fn stress<T: Scalar<F>>(
        &self,
        e: &SVector<T, 3>,
        state: &PlasticState<F>,
    ) -> SVector<T, 3> {
        let s = self.update(e, state).stress;
        SVector::from([s[0], s[1], s[2] * F::TWO])
    }

    /// The hand-derived consistent tangent of plane-stress J2 in the law's convention (verification
    /// only): with Ξ = (C⁻¹ + ΔγP)⁻¹, N = PS, β̄ = ⅔κH√⅔ f / (1 − ⅔κH√⅔ Δγ / f),
    /// C_alg = Ξ − (ΞN)(ΞN)ᵀ / (NᵀΞN + β̄) (engineering Voigt, then T C_alg T, T = diag(1, 1, 2)).
    pub fn hand_tangent(&self, e: &SVector<F, 3>, state: &PlasticState<F>) -> SMatrix<F, 3, 3> {
        self.hand_tangent_of(&self.update(e, state))
    }

    /// [`Self::hand_tangent`] from a computed real-valued update.
    pub fn hand_tangent_of(&self, up: &Update<F>) -> SMatrix<F, 3, 3> {
        let c = self.elastic_matrix();
        let t = SMatrix::<F, 3, 3>::from_diagonal(&SVector::from([F::one(), F::one(), F::TWO]));
        if up.dgamma == F::zero() {
            return t * c * t;
        }
        let p = Self::projector();
        let xi = inv3(&(self.compliance() + p * up.dgamma));
        let s = SVector::from(up.stress);
        let n = p * s;
        let f = s.dot(&n).sqrt();
        let kap = self.kappa(up.alpha);
        let r23 = F::of((2.0f64 / 3.0).sqrt());
        let c23 = F::of(2.0 / 3.0) * kap * self.hardening * r23;
        let beta = c23 * f / (F::one() - c23 * up.dgamma / f);
        let xn = xi * n;
        let calg = xi - xn * xn.transpose() / (n.dot(&xn) + beta);
        t * calg * t
    }

    /// ψ of the step from its end stress S and α: the elastic energy ½ SᵀC⁻¹S plus the hardening
    /// work σ_y Δα + ½H(α² − α_n²) (its ε-gradient is the stress).
    fn work(&self, s: &SVector<F, 3>, alpha: F, state: &PlasticState<F>) -> F {
        let cinv = self.compliance();
        let da = alpha - state.alpha;
        s.dot(&(cinv * s)) * F::HALF
            + self.yield_stress * da
            + self.hardening * (alpha * alpha - state.alpha * state.alpha) * F::HALF
    }
}

impl<F: Float> ConstitutiveLaw<F, 3> for J2Plastic<F> {
    type State = PlasticState<F>;

    fn initial_state(&self) -> Self::State {
        PlasticState {
            plastic_strain: SVector::zeros(),
            alpha: F::zero(),
        }
    }

    /// σ and the consistent tangent by AD of [`J2Plastic::stress`] through the converged local
    /// iteration (`dt` is not used: the law is rate-independent).
    fn response(&self, e: &SVector<F, 3>, state: &Self::State, _dt: F) -> Response<F, 3> {
        let mut alpha = state.alpha;
        let (sigma, tangent) = crate::ad::residual_jacobian(
            |x| {
                let up = self.update(&x, state);
                alpha = up.alpha.re;
                SVector::from([up.stress[0], up.stress[1], up.stress[2] * F::TWO])
            },
            e,
        );
        let s = SVector::from([sigma[0], sigma[1], sigma[2] * F::HALF]);
        (self.work(&s, alpha, state), sigma, tangent)
    }

    /// Eᵖ_{n+1} = E − C⁻¹S (tensor shear), α_{n+1} from the return mapping.
    fn advance(&self, e: &SVector<F, 3>, state: &Self::State, _dt: F) -> Self::State {
        let up = self.update(e, state);
        if up.dgamma == F::zero() {
            return *state;
        }
        let cinv = self.compliance();
        let ee = cinv * SVector::from(up.stress);
        PlasticState {
            plastic_strain: SVector::from([e[0] - ee[0], e[1] - ee[1], e[2] - ee[2] * F::HALF]),
            alpha: up.alpha,
        }
    }

    /// α and Eᵖ = (Eᵖ₁₁, Eᵖ₂₂, Eᵖ₁₂).
    fn state_variables(&self, state: &Self::State) -> Vec<StateVariable> {
        let p = state.plastic_strain;
        vec![
            StateVariable::new("equivalent_plastic_strain", vec![state.alpha.as_f64()]),
            StateVariable::new(
                "plastic_strain_11_22_12",
                vec![p[0].as_f64(), p[1].as_f64(), p[2].as_f64()],
            ),
        ]
    }
}
