//! Dynamics about a converged state — Oden & Kubitza §3: consistent mass (Eq. 19) and small
//! oscillations about a large deformation (Eqs. 31–33): M φ̈ + K φ = 0 with K the full tangent at
//! the state (material + geometric + follower-pressure load stiffness, the gas pressure held
//! constant during the vibration), so φ = Φ e^{iωt} with K Φ = ω² M Φ.
//!
//! - [`mass`]: the element masses behind one trait ([`mass::ConsistentMass`]) and their global
//!   assembly on the tangent's free-dof numbering and pattern ([`mass::MassAssembler`]);
//! - [`eigen`]: dense and shift-invert Arnoldi solvers of K Φ = ω² M Φ, real or complex ω² as
//!   they come, rigid (ω = 0) modes reported as such.
pub mod eigen;
pub mod mass;
pub mod transient;

pub(crate) use eigen::check_count;
pub use eigen::{
    check_base_state, dense_modes, dense_modes_with, m_product, modes, modes_about, modes_with,
    shift_invert_modes, shift_invert_modes_with, EigenOptions, Method, Mode, ModeKind, RankOne,
    Spectrum,
};
pub use mass::{ConsistentMass, MassAssembler};

impl From<crate::discrete::DensityError> for ModalError {
    fn from(e: crate::discrete::DensityError) -> Self {
        ModalError::NonPositiveDensity { density: e.density }
    }
}

/// Why a modal analysis could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalError {
    /// The mass density given is zero, negative or not finite: it must be positive and finite
    /// (an element mass's [`crate::discrete::DensityError`], converted).
    #[error("mass density must be positive and finite (got {density})")]
    NonPositiveDensity { density: f64 },
    /// More modes were asked for than the model has unknowns.
    #[error("{requested} modes requested, the model has {available} unknowns")]
    TooManyModes { requested: usize, available: usize },
    /// Zero modes were asked for.
    #[error("no modes requested")]
    NoModes,
    /// The base state is not an equilibrium: small oscillations about it are meaningless.
    #[error("base state not converged: |R| = {residual:.3e} > {tolerance:.3e}")]
    Unconverged { residual: f64, tolerance: f64 },
    /// An element failed at the base state.
    #[error(transparent)]
    Element(#[from] crate::discrete::ElementError),
    /// The model cannot be assembled (an index out of range, a non-finite input …).
    #[error(transparent)]
    Assembly(#[from] crate::assemble::AssemblyError),
    /// A rank-one stiffness term whose vector is not one entry per unknown, or whose
    /// coefficient is not finite.
    #[error("rank-one stiffness term of {got} entries (coefficient {coefficient}) on {expected} unknowns")]
    RankOne {
        expected: usize,
        got: usize,
        coefficient: f64,
    },
    /// The mass matrix is not positive definite (Cholesky failed).
    #[error("mass matrix not positive definite")]
    MassNotPositive,
    /// K − σM is singular at the shift (σ is an eigenvalue): choose another shift.
    #[error("K - sigma M singular at sigma = {shift:.6e}")]
    SingularShift { shift: f64 },
    /// The dense eigen-decomposition failed to converge.
    #[error("dense eigen-decomposition failed: {0}")]
    Dense(String),
    /// An evaluation failed during a transient.
    #[error("transient: {0}")]
    Transient(String),
    /// A Newmark step did not converge.
    #[error("Newmark step {step} did not converge (|G| = {residual:.3e})")]
    TransientStep { step: usize, residual: f64 },
    /// Arnoldi did not converge the wanted modes.
    #[error("Arnoldi: {converged} of {wanted} modes converged after {restarts} restarts (worst residual {residual:.3e})")]
    Arnoldi {
        wanted: usize,
        converged: usize,
        restarts: usize,
        residual: f64,
    },
}
