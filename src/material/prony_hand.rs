//! Hand-derived Prony recursion and its algorithmic tangent (Larsen & Popov Eqs. 15–17), for
//! verification of the AD route in [`super::prony`] only: plain `f64`, every term typed in from
//! the formulas, nothing shared with the production code but the data.
//!
//! With e = (E_ss, E_θθ, E_st) and the plane-stress operator of unit modulus
//!
//! D̂ = [[1, ν, 0], [ν, 1, 0], [0, 0, 0]] / (1 − ν²) + diag(0, 0, 2κ/(1 + ν))
//!
//! (the last entry because σ₃ = ∂ψ/∂E_st = 2 S_st = 4κG E_st with G = 1/(2(1 + ν))), the step
//! from (eₙ, hᵢ,ₙ) over Δt gives
//!
//! σₙ₊₁ = D̂ [E_∞ eₙ₊₁ + Σ Eᵢ (e^{−Δt/τᵢ} hᵢ,ₙ + (τᵢ/Δt)(1 − e^{−Δt/τᵢ})(eₙ₊₁ − eₙ))],
//! ∂σₙ₊₁/∂eₙ₊₁ = D̂ [E_∞ + Σ Eᵢ (τᵢ/Δt)(1 − e^{−Δt/τᵢ})],
//! hᵢ,ₙ₊₁ = e^{−Δt/τᵢ} hᵢ,ₙ + (τᵢ/Δt)(1 − e^{−Δt/τᵢ})(eₙ₊₁ − eₙ).
use nalgebra::{Matrix3, Vector3};

/// Unit-modulus plane-stress operator D̂ with shear factor κ.
pub fn unit_operator_hand(nu: f64, kappa: f64) -> Matrix3<f64> {
    let d = 1.0 / (1.0 - nu * nu);
    Matrix3::new(
        d,
        nu * d,
        0.0,
        nu * d,
        d,
        0.0,
        0.0,
        0.0,
        2.0 * kappa / (1.0 + nu),
    )
}

/// (σₙ₊₁, ∂σₙ₊₁/∂eₙ₊₁, hᵢ,ₙ₊₁) of one step, by the formulas of the module doc.
#[allow(clippy::too_many_arguments)]
pub fn prony_step_hand(
    e_inf: f64,
    terms: &[(f64, f64)],
    nu: f64,
    kappa: f64,
    e_prev: &Vector3<f64>,
    h_prev: &[Vector3<f64>],
    e_next: &Vector3<f64>,
    dt: f64,
) -> (Vector3<f64>, Matrix3<f64>, Vec<Vector3<f64>>) {
    let d = unit_operator_hand(nu, kappa);
    let mut inner = e_next * e_inf;
    let mut modulus = e_inf;
    let mut h_next = Vec::with_capacity(terms.len());
    for (&(ei, tau), h) in terms.iter().zip(h_prev) {
        let a = (-dt / tau).exp();
        let b = if dt == 0.0 { 1.0 } else { tau / dt * (1.0 - a) };
        let hn = h * a + (e_next - e_prev) * b;
        inner += hn * ei;
        modulus += ei * b;
        h_next.push(hn);
    }
    (d * inner, d * modulus, h_next)
}
