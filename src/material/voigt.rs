//! Voigt (Kelvin–Voigt) viscoelastic membranes — Oden & Kubitza §4.2, Eqs. (62)–(64).
//!
//! Eq. (62): the stress is an elastic part in the strain plus a viscous part in the strain rate,
//! σ = A e + B ė (small strain, large displacement, as in the paper). We keep the elastic part
//! general — any law without history on the membrane strain vector e = (E₁₁, E₂₂, E₁₂): the
//! membrane Hooke of Eq. (56) gives the paper's linear law, a rubber energy (Mooney, Eq. 42) its
//! large-strain extension — and take B = η D̂ with D̂ the plane-stress operator of unit Young's
//! modulus (so with the Hooke part A = E D̂ of the same ν, B = τ A with the retardation time
//! τ = η/E, and every strain component creeps with the one time constant τ).
//!
//! One step of length Δt from the committed strain eₙ (the history: the strain of the last step)
//! with the rate (e − eₙ)/Δt (backward Euler):
//! σₙ₊₁ = σ_el(e) + B (e − eₙ)/Δt, ψ = ψ_el(e) + ½ (e − eₙ)·B(e − eₙ)/Δt (the step's incremental
//! potential), tangent ∂σ_el/∂e + B/Δt — the elastic part by the elastic law's own AD, the viscous
//! part by AD of its update ([`Voigt::viscous_stress`]).
//!
//! Δt = 0 is not an instantaneous step for a Voigt solid (it is rigid at the instant of loading;
//! the viscous stiffness B/Δt is infinite): `response` with Δt = 0 returns the elastic part alone,
//! the relaxed equilibrium the creep tends to. Apply loads to a Voigt model at t = 0 in the load
//! history's first point (λ(0) ≠ 0: the strain at t = 0 is zero) rather than by a jump.
use super::law::{history_response, ConstitutiveLaw, Response, StateVariable};
use super::linear_elastic::LinearElastic;
use super::MaterialError;
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};

/// A Voigt solid: an elastic law without history plus a linear viscous part B = η D̂(ν_v).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Voigt<F: Float, E> {
    elastic: E,
    viscosity: F,
    /// B = η D̂ (membrane strain vector, tensor shear).
    b: SMatrix<F, 3, 3>,
}

/// The committed history: the strain of the last converged step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoigtState<F: Float> {
    /// (E₁₁, E₂₂, E₁₂) at the end of the last step.
    pub strain: SVector<F, 3>,
}

impl<F: Float, E: ConstitutiveLaw<F, 3, State = ()>> Voigt<F, E> {
    /// A Voigt law with viscosity η > 0 (stress × time) and viscous Poisson's ratio ν ∈ (−1, ½).
    pub fn new(elastic: E, viscosity: F, nu: F) -> Result<Self, MaterialError> {
        super::positive("eta", viscosity.as_f64())?;
        let b = LinearElastic::unit_operator(nu, F::one())? * viscosity;
        Ok(Self {
            elastic,
            viscosity,
            b,
        })
    }

    /// The elastic part.
    pub fn elastic(&self) -> &E {
        &self.elastic
    }
    /// Viscosity η.
    pub fn viscosity(&self) -> F {
        self.viscosity
    }
    /// B = η D̂.
    pub fn viscous_operator(&self) -> &SMatrix<F, 3, 3> {
        &self.b
    }

    /// The viscous stress B (e − eₙ)/Δt of a step over any scalar (Eq. 62's second term with the
    /// backward-Euler rate); zero for Δt = 0.
    pub fn viscous_stress<T: Scalar<F>>(
        &self,
        e: &SVector<T, 3>,
        state: &VoigtState<F>,
        dt: F,
    ) -> SVector<T, 3> {
        if dt == F::zero() {
            return SVector::zeros();
        }
        // B's entries and 1/Δt stay plain numbers: each product scales a dual number by an F
        // (where B lifted to T would multiply duals whose derivative parts are zero)
        let inv_dt = F::one() / dt;
        let rate: SVector<T, 3> = SVector::from_fn(|k, _| (e[k] - state.strain[k]) * inv_dt);
        SVector::from_fn(|i, _| {
            rate[0] * self.b[(i, 0)] + rate[1] * self.b[(i, 1)] + rate[2] * self.b[(i, 2)]
        })
    }
}

impl<F: Float, E: ConstitutiveLaw<F, 3, State = ()>> ConstitutiveLaw<F, 3> for Voigt<F, E> {
    type State = VoigtState<F>;

    fn initial_state(&self) -> Self::State {
        VoigtState {
            strain: SVector::zeros(),
        }
    }

    fn response(&self, e: &SVector<F, 3>, state: &Self::State, dt: F) -> Response<F, 3> {
        let (w, s, c) = self.elastic.response(e, &(), dt);
        if dt == F::zero() {
            return (w, s, c);
        }
        let de = e - state.strain;
        let psi = w + de.dot(&(self.b * de)) * F::HALF / dt;
        let (_, sv, cv) = history_response(psi, |x| self.viscous_stress(&x, state, dt), e);
        (psi, s + sv, c + cv)
    }

    fn advance(&self, e: &SVector<F, 3>, _state: &Self::State, _dt: F) -> Self::State {
        VoigtState { strain: *e }
    }

    /// The strain (E₁₁, E₂₂, E₁₂) of the last step, from which the next step's rate is taken.
    fn state_variables(&self, state: &Self::State) -> Vec<StateVariable> {
        let s = state.strain;
        vec![StateVariable::new(
            "voigt_strain_11_22_12",
            vec![s[0].as_f64(), s[1].as_f64(), s[2].as_f64()],
        )]
    }
}
