//! Constitutive laws at a quadrature point, with or without history — one design for every law.
//!
//! A law maps a strain vector e (K components; for the shell of revolution e = (E_ss, E_θθ, E_st),
//! Larsen & Popov Eq. 20) to the generalised stress σ = ∂ψ/∂e conjugate to it (so σ₃ = 2 S_st for
//! the tensor shear strain E_st). A history-dependent law carries internal variables per
//! quadrature point (its [`ConstitutiveLaw::State`], stored in `F`) and is an update over one time
//! step, σ_{n+1} = σ(e_{n+1}; state_n, Δt) (the design of DESIGN.md, "Growing the spine"):
//! - [`ConstitutiveLaw::response`] gives σ_{n+1} and the algorithmic (consistent) tangent
//!   ∂σ_{n+1}/∂e_{n+1} of the step, taken by forward AD of the update written once over the scalar;
//! - [`ConstitutiveLaw::advance`] gives the internal variables at the end of a converged step.
//!
//! Neither mutates anything: the committed state is an input, so a failed step (a Newton that does
//! not converge, a cut time step) leaves it bit-for-bit unchanged, and the solver decides what to
//! commit. An elastic law has `State = ()` and ignores Δt.
//!
//! Hyperelastic laws are written as an energy ψ(e) ([`StrainEnergy`]); σ and the tangent are its AD
//! gradient and Hessian ([`hyperelastic_response`]). History laws write σ(e; state, Δt) over the
//! scalar and take the tangent as its AD Jacobian ([`history_response`]). A user's strain energy
//! becomes a law by [`Hyperelastic`].
use crate::ad;
use crate::scalar::{Float, Scalar};
use nalgebra::{SMatrix, SVector};
use num_dual::{Dual2SVec, DualSVec};

/// ψ, σ = ∂ψ/∂e and the algorithmic tangent ∂σ/∂e at a point.
pub type Response<F, const K: usize> = (F, SVector<F, K>, SMatrix<F, K, K>);

/// A constitutive law on strain vectors of `K` components, generic over the stored precision `F`.
pub trait ConstitutiveLaw<F: Float, const K: usize>: Sync + Send {
    /// Internal variables at one quadrature point (`()` for an elastic law).
    type State: Copy + Send + Sync + std::fmt::Debug + PartialEq;

    /// The virgin state (no strain history).
    fn initial_state(&self) -> Self::State;

    /// Work density ψ (the strain energy for elastic laws, the step's incremental potential where
    /// one exists), stress σ and algorithmic tangent ∂σ/∂e at the end of a step of length `dt`
    /// from the committed `state`, for the strain `e` at the end of the step. `dt = 0` is an
    /// instantaneous (elastic) step.
    fn response(&self, e: &SVector<F, K>, state: &Self::State, dt: F) -> Response<F, K>;

    /// The internal variables at the end of a converged step that ends at strain `e`.
    fn advance(&self, e: &SVector<F, K>, state: &Self::State, dt: F) -> Self::State;

    /// The internal variables of one record as named values for output (VTK cell data, see
    /// `membrane::fields`): the same names and lengths for every state of this law. None by
    /// default, as for an elastic law; a history law names its own here, so a user's own law
    /// gets its fields by implementing this one method, and no central list knows of it.
    fn state_variables(&self, state: &Self::State) -> Vec<StateVariable> {
        let _ = state;
        Vec::new()
    }

    /// Named values that a law derives from the strain `e` at a point (not kept as history),
    /// for output beside [`Self::state_variables`]: the same names and lengths at every point.
    /// None by default; the relaxed (wrinkling) membrane names its tension state here
    /// ([`super::Relaxed`]).
    fn strain_variables(&self, e: &SVector<F, K>, state: &Self::State) -> Vec<StateVariable> {
        let _ = (e, state);
        Vec::new()
    }
}

/// One named internal variable of a law's state, for output: `values.len()` components.
#[derive(Debug, Clone, PartialEq)]
pub struct StateVariable {
    /// Name shown in the viewer, units included where there are any.
    pub name: std::borrow::Cow<'static, str>,
    /// The components (1 for a scalar, 3 for a membrane strain vector, …).
    pub values: Vec<f64>,
}

impl StateVariable {
    /// A variable named `name` with the components `values`.
    pub fn new(name: impl Into<std::borrow::Cow<'static, str>>, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            values,
        }
    }
}

/// A hyperelastic law: one strain-energy density ψ(e), written once for every scalar.
pub trait StrainEnergy<F: Float, const K: usize>: Sync + Send {
    /// ψ(e) over f32, f64 or any dual number.
    fn energy<T: Scalar<F>>(&self, e: &SVector<T, K>) -> T;
}

/// ψ, ∂ψ/∂e and ∂²ψ/∂e² of a strain energy by second-order forward AD (`Dual2SVec<F, K>`).
#[inline]
pub fn hyperelastic_response<F: Float, W: StrainEnergy<F, K>, const K: usize>(
    w: &W,
    e: &SVector<F, K>,
) -> Response<F, K> {
    ad::material_hessian(|e: SVector<Dual2SVec<F, K>, K>| w.energy(&e), e)
}

/// σ and ∂σ/∂e of a stress update written over the scalar, by first-order forward AD
/// (`DualSVec<F, K>`), with the work density ψ supplied by the caller.
#[inline]
pub fn history_response<F: Float, const K: usize>(
    psi: F,
    stress: impl FnOnce(SVector<DualSVec<F, K>, K>) -> SVector<DualSVec<F, K>, K>,
    e: &SVector<F, K>,
) -> Response<F, K> {
    let (sigma, tangent) = ad::residual_jacobian(stress, e);
    (psi, sigma, tangent)
}

/// Any strain energy as a law without history: wrap a user's own ψ(e) in `Hyperelastic(..)`
/// and every element that takes a [`ConstitutiveLaw`] accepts it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hyperelastic<W>(pub W);

impl<F: Float, W: StrainEnergy<F, K>, const K: usize> ConstitutiveLaw<F, K> for Hyperelastic<W> {
    type State = ();
    fn initial_state(&self) {}
    #[inline]
    fn response(&self, e: &SVector<F, K>, _state: &(), _dt: F) -> Response<F, K> {
        hyperelastic_response(&self.0, e)
    }
    fn advance(&self, _e: &SVector<F, K>, _state: &(), _dt: F) {}
}
