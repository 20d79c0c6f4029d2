//! Time integration of history-dependent problems (Larsen & Popov §3–4 and §8): a load history
//! p(t) applied to a model whose laws carry internal variables.
//!
//! The solvers see an [`Evolution`]: an equilibrium problem with a committed history H and a step
//! length Δt, R(u, λ; H, Δt), plus the update H ↦ H' at a converged state. The history is a value
//! owned by the solver; a step that fails never touches it (rollback is free and exact).
use super::{Equilibrium, Evaluation};
use crate::scalar::Float;

/// An equilibrium problem with history: R(u, λ; H, Δt) at the end of a step of length Δt from the
/// committed history H, and the history at the end of a converged step.
pub trait Evolution<F: Float>: Equilibrium<F> {
    /// The committed history of the whole model (one record per quadrature point).
    type History: Clone + Send + Sync;
    /// The virgin history.
    fn initial_history(&self) -> Self::History;
    /// R, K (the algorithmic tangent of the step) and q at the end of a step.
    fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &Self::History,
        dt: F,
    ) -> Result<Evaluation<F>, Self::Error>;
    /// The history at the end of a converged step that ends at (u, λ).
    fn advance(
        &self,
        u: &[F],
        lambda: F,
        history: &Self::History,
        dt: F,
    ) -> Result<Self::History, Self::Error>;
}

/// One time step as a plain equilibrium problem (committed history and Δt frozen), so that
/// Newton and the path solvers run on it unchanged.
pub struct StepProblem<'a, F: Float, S: Evolution<F>> {
    /// The evolving problem.
    pub system: &'a S,
    /// The committed history at the start of the step.
    pub history: &'a S::History,
    /// Step length.
    pub dt: F,
}

impl<F: Float, S: Evolution<F>> Equilibrium<F> for StepProblem<'_, F, S> {
    type Error = S::Error;
    fn n(&self) -> usize {
        self.system.n()
    }
    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, S::Error> {
        self.system.evaluate_step(u, lambda, self.history, self.dt)
    }
    fn metric(&self) -> Option<&faer::sparse::SparseColMat<usize, F>> {
        self.system.metric()
    }
}
