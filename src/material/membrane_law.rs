//! Membrane strain energies W(C) (Oden & Kubitza Eqs. 37–45) as laws on the membrane strain
//! vector, so that the triangle and the frustum take every material — with or without history —
//! through the one [`ConstitutiveLaw`] design.
//!
//! The membrane strain vector is e = (E₁₁, E₂₂, E₁₂), the Green–Lagrange strain in the element's
//! local reference frame with tensor shear (Eq. 6: C = I + 2E), and σ = ∂ψ/∂e = (S₁₁, S₂₂, 2S₁₂)
//! (Eq. 40, S = 2∂W/∂C). For an energy, ψ(e) = W(I + 2E) and (σ, ∂σ/∂e) are its gradient and
//! Hessian by material-level AD (`Dual2SVec<F, 3>`) — the same AD the triangle always did in C.
//! The crate's own energies ([`super::Mooney`], [`super::NeoHookean`]) are
//! laws directly; any other [`MembraneEnergy`] becomes one by [`Membrane`]`(w)`. (Rust's
//! coherence rules forbid a blanket `impl ConstitutiveLaw for W: MembraneEnergy` beside the
//! history laws.)
use super::law::{ConstitutiveLaw, Response};
use super::{Hbl, Hookean, MembraneEnergy, Mooney, NeoHookean};
use crate::scalar::{Float, Scalar};
use nalgebra::{Matrix2, SVector};
use num_dual::Dual2SVec;

/// C = I + 2E from the membrane strain vector (E₁₁, E₂₂, E₁₂).
#[inline]
pub fn cauchy_green<F: Float, T: Scalar<F>>(e: &SVector<T, 3>) -> Matrix2<T> {
    let c12 = e[2] * F::TWO;
    Matrix2::new(e[0] * F::TWO + F::one(), c12, c12, e[1] * F::TWO + F::one())
}

/// ψ = W(I + 2E), σ = ∂ψ/∂e and ∂σ/∂e of a membrane energy by material-level AD.
#[inline]
pub fn membrane_response<F: Float, W: MembraneEnergy<F>>(
    w: &W,
    e: &SVector<F, 3>,
) -> Response<F, 3> {
    crate::ad::material_hessian(
        |e: SVector<Dual2SVec<F, 3>, 3>| w.energy(&cauchy_green::<F, _>(&e)),
        e,
    )
}

/// Any membrane energy as a law without history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Membrane<W>(pub W);

impl<F: Float, W: MembraneEnergy<F> + Send> ConstitutiveLaw<F, 3> for Membrane<W> {
    type State = ();
    fn initial_state(&self) {}
    #[inline]
    fn response(&self, e: &SVector<F, 3>, _state: &(), _dt: F) -> Response<F, 3> {
        membrane_response(&self.0, e)
    }
    fn advance(&self, _e: &SVector<F, 3>, _state: &(), _dt: F) {}
}

macro_rules! membrane_law {
    ($($t:ident),*) => {$(
        impl<F: Float> ConstitutiveLaw<F, 3> for $t<F> {
            type State = ();
            fn initial_state(&self) {}
            #[inline]
            fn response(&self, e: &SVector<F, 3>, _state: &(), _dt: F) -> Response<F, 3> {
                membrane_response(self, e)
            }
            fn advance(&self, _e: &SVector<F, 3>, _state: &(), _dt: F) {}
        }
    )*};
}
membrane_law!(Mooney, NeoHookean, Hbl, Hookean);
