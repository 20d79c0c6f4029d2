//! Solver errors: typed, carrying the numbers that matter.
use super::linear::LinearError;
use super::Evaluation;
use crate::scalar::Float;

/// [`SolveError::NonFinite`] if the residual or the load of `ev` holds a NaN or an infinity.
pub(crate) fn check_finite<F: Float, E: std::error::Error + 'static>(
    ev: &Evaluation<F>,
    lambda: F,
) -> Result<(), SolveError<E>> {
    for (what, v) in [("residual", &ev.residual), ("load", &ev.load)] {
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            return Err(SolveError::NonFinite {
                what,
                index,
                lambda: lambda.as_f64(),
            });
        }
    }
    Ok(())
}

/// Whether an error is a non-finite input (no step size or damping cures it at the state
/// where it was found).
pub(crate) fn is_non_finite<E: std::error::Error + 'static>(e: &SolveError<E>) -> bool {
    matches!(
        e,
        SolveError::NonFinite { .. } | SolveError::Linear(LinearError::NonFinite { .. })
    )
}

/// Why a solve failed. `E` is the model's own error (an inverted element, say).
#[derive(Debug, Clone, thiserror::Error)]
pub enum SolveError<E: std::error::Error + 'static> {
    /// Newton stopped without meeting the tolerance; the residual norms per iteration are kept.
    #[error("Newton did not converge after {iterations} iterations at load factor {lambda:.6e} (|R| = {residual_norm:.3e}, tolerance {tolerance:.3e})")]
    NotConverged {
        iterations: usize,
        lambda: f64,
        residual_norm: f64,
        tolerance: f64,
        history: Vec<f64>,
    },
    /// A residual or update became NaN or infinite.
    #[error(
        "Newton diverged (non-finite residual) at iteration {iteration}, load factor {lambda:.6e}"
    )]
    Diverged {
        iteration: usize,
        lambda: f64,
        history: Vec<f64>,
    },
    /// The model returned a residual or load vector holding a NaN or an infinity (`what` says
    /// which, `index` the first equation where it sits) at a state the solver had to start
    /// from — a non-finite input (pressure, load, material constant, displacement) reached the
    /// model. Unlike [`SolveError::Diverged`] no step of the solver caused it.
    #[error("non-finite {what} at equation {index}, load factor {lambda:.6e}: a NaN or infinite input reached the model")]
    NonFinite {
        what: &'static str,
        index: usize,
        lambda: f64,
    },
    /// The tangent could not be factored or solved.
    #[error(transparent)]
    Linear(#[from] LinearError),
    /// The model failed to evaluate at the requested state.
    #[error("model evaluation failed: {0}")]
    Model(E),
    /// Arc-length continuation could not proceed even with the smallest allowed step.
    #[error("arc-length step fell below the minimum {ds_min:.3e} at load factor {lambda:.6e}")]
    StepTooSmall { ds_min: f64, lambda: f64 },
    /// Bad solver input (an empty load schedule, a non-positive tolerance …).
    #[error("invalid solver input: {0}")]
    Input(&'static str),
}

impl<E: std::error::Error + 'static> SolveError<E> {
    /// The same failure with the model's error converted by `f` (which may refuse: a model
    /// error that has no counterpart comes back as `Err`).
    pub fn try_map_model<G: std::error::Error + 'static, X>(
        self,
        f: impl FnOnce(E) -> Result<G, X>,
    ) -> Result<SolveError<G>, X> {
        Ok(match self {
            SolveError::NotConverged {
                iterations,
                lambda,
                residual_norm,
                tolerance,
                history,
            } => SolveError::NotConverged {
                iterations,
                lambda,
                residual_norm,
                tolerance,
                history,
            },
            SolveError::Diverged {
                iteration,
                lambda,
                history,
            } => SolveError::Diverged {
                iteration,
                lambda,
                history,
            },
            SolveError::NonFinite {
                what,
                index,
                lambda,
            } => SolveError::NonFinite {
                what,
                index,
                lambda,
            },
            SolveError::Linear(l) => SolveError::Linear(l),
            SolveError::Model(e) => SolveError::Model(f(e)?),
            SolveError::StepTooSmall { ds_min, lambda } => {
                SolveError::StepTooSmall { ds_min, lambda }
            }
            SolveError::Input(s) => SolveError::Input(s),
        })
    }
}
