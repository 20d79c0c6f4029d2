//! Prony-series (generalised Maxwell) viscoelasticity in Lagrangian form — Larsen & Popov §3–4,
//! Eqs. (13)–(17), with the recursive convolution of Taylor, Pister & Goudreau (1970).
//!
//! Eq. (13) is the linear hereditary law between the 2nd Piola–Kirchhoff stress and the
//! Green–Lagrange strain (small strain, large rotation). With Poisson's ratio constant in time
//! (the paper's PMMA example), bulk and shear relaxation moduli are both proportional to Young's
//! relaxation modulus, Eq. (14):
//!
//! E(t) = E_∞ + Σᵢ Eᵢ exp(−t/τᵢ),
//!
//! and the law is σ(t) = D̂ ∫₀ᵗ E(t − s) ė(s) ds, with D̂ the plane-stress elasticity of unit
//! Young's modulus ([`LinearElastic::unit_operator`]). Writing hᵢ(t) = ∫₀ᵗ exp(−(t−s)/τᵢ) ė(s) ds,
//! σ = D̂ [E_∞ e + Σ Eᵢ hᵢ], and with the strain linear in time over a step of length Δt
//! (Eq. 15's assumption) the hereditary integrals obey the exact recursion (Eq. 16)
//!
//! hᵢ,ₙ₊₁ = aᵢ hᵢ,ₙ + βᵢ (eₙ₊₁ − eₙ),  aᵢ = exp(−Δt/τᵢ),  βᵢ = (τᵢ/Δt)(1 − aᵢ) (→ 1 as Δt → 0),
//!
//! so only the previous step's (eₙ, hᵢ,ₙ) are stored: 3(M + 1) numbers per quadrature point.
//! The stress update is linear in eₙ₊₁; its AD derivative is the algorithmic tangent of Eq. (17),
//! D̂ (E_∞ + Σ Eᵢ βᵢ(Δt)), which depends on Δt (constant only for equal steps, as the paper notes).
//! The hand-derived recursion and tangent are in [`super::prony_hand`] for verification.
use super::law::{history_response, ConstitutiveLaw, Response, StateVariable};
use super::linear_elastic::LinearElastic;
use super::MaterialError;
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};

/// A Prony-series viscoelastic law with `M` Maxwell terms (moduli in psi, times in hours in the
/// Larsen–Popov scenes). Fields are private: build it with [`Prony::new`], which validates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prony<F: Float, const M: usize> {
    e_inf: F,
    terms: [(F, F); M],
    nu: F,
    shear_factor: F,
    /// D̂: the plane-stress operator of unit Young's modulus (AD Hessian of the unit elastic energy).
    unit: SMatrix<F, 3, 3>,
}

/// The committed history of one quadrature point: the strain eₙ and the hereditary integrals hᵢ,ₙ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PronyState<F: Float, const M: usize> {
    /// Strain (E_ss, E_θθ, E_st) at the end of the last converged step.
    pub strain: SVector<F, 3>,
    /// hᵢ = ∫ exp(−(t−s)/τᵢ) ė ds, one strain-like vector per Maxwell term.
    pub hereditary: [SVector<F, 3>; M],
}

/// The recursion's coefficients aᵢ = exp(−Δt/τᵢ) and βᵢ = (τᵢ/Δt)(1 − aᵢ), accurate for Δt → 0
/// (β = −expm1(−x)/x with x = Δt/τ).
#[inline]
pub fn recursion_coefficients<F: Float>(dt: F, tau: F) -> (F, F) {
    let x = dt / tau;
    if x.as_f64() < 1e-8 {
        (F::one() - x, F::one() - x * F::HALF)
    } else {
        let em1 = (-x).exp_m1();
        (em1 + F::one(), -em1 / x)
    }
}

impl<F: Float, const M: usize> Prony<F, M> {
    /// E_∞ > 0, Eᵢ > 0, τᵢ > 0 (all finite), −1 < ν < ½; transverse shear factor κ = 5/6.
    pub fn new(e_inf: F, terms: [(F, F); M], nu: F) -> Result<Self, MaterialError> {
        Self::with_shear_factor(e_inf, terms, nu, F::of(5.0 / 6.0))
    }

    /// As [`Self::new`] with a chosen shear factor κ > 0.
    pub fn with_shear_factor(
        e_inf: F,
        terms: [(F, F); M],
        nu: F,
        shear_factor: F,
    ) -> Result<Self, MaterialError> {
        super::positive("E_inf", e_inf.as_f64())?;
        for (i, &(e, tau)) in terms.iter().enumerate() {
            super::positive_term("E_i", i + 1, e.as_f64())?;
            super::positive_term("tau_i", i + 1, tau.as_f64())?;
        }
        let unit = LinearElastic::unit_operator(nu, shear_factor)?;
        Ok(Self {
            e_inf,
            terms,
            nu,
            shear_factor,
            unit,
        })
    }

    /// Equilibrium modulus E_∞.
    pub fn equilibrium_modulus(&self) -> F {
        self.e_inf
    }
    /// Maxwell terms (Eᵢ, τᵢ).
    pub fn terms(&self) -> &[(F, F); M] {
        &self.terms
    }
    /// Poisson's ratio (constant in time).
    pub fn nu(&self) -> F {
        self.nu
    }
    /// Transverse shear factor κ.
    pub fn shear_factor(&self) -> F {
        self.shear_factor
    }
    /// The plane-stress operator D̂ of unit Young's modulus.
    pub fn unit_operator(&self) -> &SMatrix<F, 3, 3> {
        &self.unit
    }
    /// Instantaneous modulus E(0) = E_∞ + Σ Eᵢ.
    pub fn instantaneous_modulus(&self) -> F {
        self.terms.iter().fold(self.e_inf, |s, t| s + t.0)
    }
    /// Relaxation modulus E(t), Eq. (14).
    pub fn relaxation_modulus(&self, t: F) -> F {
        self.terms
            .iter()
            .fold(self.e_inf, |s, &(e, tau)| s + e * (-t / tau).exp())
    }
    /// The elastic law of the instantaneous modulus E(0) with the same ν and κ.
    pub fn instantaneous_elastic(&self) -> LinearElastic<F> {
        LinearElastic::with_shear_factor(self.instantaneous_modulus(), self.nu, self.shear_factor)
            .expect("validated constants")
    }
    /// The elastic law of a given modulus (1/J(t) for the quasi-elastic estimate, say).
    pub fn elastic_with_modulus(&self, young: F) -> Result<LinearElastic<F>, MaterialError> {
        Ok(LinearElastic::with_shear_factor(
            young,
            self.nu,
            self.shear_factor,
        )?)
    }

    /// The effective modulus of the step, E_∞ + Σ Eᵢ βᵢ(Δt), and the relaxed history part
    /// Σ Eᵢ (aᵢ hᵢ − βᵢ eₙ), so that σ = D̂ [E_step e + g] — the stress update in closed form.
    fn step_split(&self, state: &PronyState<F, M>, dt: F) -> (F, SVector<F, 3>) {
        let mut e_step = self.e_inf;
        let mut g = SVector::<F, 3>::zeros();
        for (i, &(ei, tau)) in self.terms.iter().enumerate() {
            let (a, b) = recursion_coefficients(dt, tau);
            e_step += ei * b;
            g += (state.hereditary[i] * a - state.strain * b) * ei;
        }
        (e_step, g)
    }

    /// σₙ₊₁(e) over any scalar: D̂ [E_∞ e + Σ Eᵢ (aᵢ hᵢ,ₙ + βᵢ (e − eₙ))] (Eqs. 15–16). The one
    /// place the law is written; its AD Jacobian is the algorithmic tangent.
    pub fn stress<T: Scalar<F>>(
        &self,
        e: &SVector<T, 3>,
        state: &PronyState<F, M>,
        dt: F,
    ) -> SVector<T, 3> {
        let mut inner: SVector<T, 3> = e.map(|v| v * self.e_inf);
        for (i, &(ei, tau)) in self.terms.iter().enumerate() {
            let (a, b) = recursion_coefficients(dt, tau);
            for k in 0..3 {
                let de = e[k] - T::from(state.strain[k]);
                inner[k] += (de * b + T::from(state.hereditary[i][k] * a)) * ei;
            }
        }
        let d = self.unit.map(T::from);
        d * inner
    }
}

impl<F: Float, const M: usize> ConstitutiveLaw<F, 3> for Prony<F, M> {
    type State = PronyState<F, M>;

    fn initial_state(&self) -> Self::State {
        PronyState {
            strain: SVector::zeros(),
            hereditary: [SVector::zeros(); M],
        }
    }

    /// σ and tangent by AD of [`Prony::stress`]; ψ is the step's incremental potential
    /// ½ E_step e·D̂e + g·D̂e (σ = ∂ψ/∂e, up to a constant).
    fn response(&self, e: &SVector<F, 3>, state: &Self::State, dt: F) -> Response<F, 3> {
        let (e_step, g) = self.step_split(state, dt);
        let de = self.unit * e;
        let psi = e.dot(&de) * e_step * F::HALF + g.dot(&de);
        history_response(psi, |x| self.stress(&x, state, dt), e)
    }

    fn advance(&self, e: &SVector<F, 3>, state: &Self::State, dt: F) -> Self::State {
        let mut next = *state;
        for (i, &(_, tau)) in self.terms.iter().enumerate() {
            let (a, b) = recursion_coefficients(dt, tau);
            next.hereditary[i] = state.hereditary[i] * a + (e - state.strain) * b;
        }
        next.strain = *e;
        next
    }

    /// The strain eₙ of the last step and each hereditary integral hᵢ (strain-like, 3 components).
    fn state_variables(&self, state: &Self::State) -> Vec<StateVariable> {
        let v = |x: &SVector<F, 3>| x.iter().map(|c| c.as_f64()).collect();
        std::iter::once(StateVariable::new("prony_strain", v(&state.strain)))
            .chain(
                state
                    .hereditary
                    .iter()
                    .enumerate()
                    .map(|(i, h)| StateVariable::new(format!("prony_hereditary_{}", i + 1), v(h))),
            )
            .collect()
    }
}
