//! One module per paper example: each builds the smallest model the scene needs, runs it and
//! returns plain tables. Examples and tests both call these; a scene knows no linear algebra.
pub mod balloon;
pub mod cap;
pub mod creep;

/// Why a scene could not run.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// Bad material constants.
    #[error(transparent)]
    Material(#[from] crate::material::MaterialError),
    /// A frustum could not be built.
    #[error(transparent)]
    Axisym(#[from] crate::membrane::Axisym2Error),
    /// A shell element could not be built.
    #[error(transparent)]
    Shell(#[from] crate::shell::ShellError),
    /// Bad elastic constants.
    #[error(transparent)]
    Elastic(#[from] crate::shell::ElasticError),
    /// A triangle could not be built.
    #[error("triangle {0}: {1}")]
    Tri(usize, crate::membrane::Tri3Error),
    /// A mesh of the requested size cannot be made.
    #[error(transparent)]
    Mesh(#[from] crate::membrane::mesh::MeshError),
    /// The model cannot be assembled (an index out of range, a non-finite input …).
    #[error(transparent)]
    Assembly(#[from] crate::assemble::AssemblyError),
    /// A modal analysis failed.
    #[error(transparent)]
    Modal(#[from] crate::dynamics::ModalError),
    /// The stiffened panel could not be built or solved.
    #[error(transparent)]
    Panel(#[from] panel::PanelError),
    /// A solve failed: the solver's typed error (the residual history of a stalled Newton, the
    /// pivot of a singular tangent, the element that inverted …).
    #[error(transparent)]
    Solve(#[from] crate::solve::SolveError<crate::model::ElementError>),
    /// A path or a time history stopped after `steps` converged steps (the solver's typed error).
    #[error("stopped after {steps} converged steps: {source}")]
    Stopped {
        /// Converged steps (path steps or time points) before the failure.
        steps: usize,
        /// The failure.
        #[source]
        source: crate::solve::SolveError<crate::model::ElementError>,
    },
    /// A model evaluation failed outside a solve (an inverted element at the start state …).
    #[error(transparent)]
    Element(#[from] crate::model::ElementError),
    /// An exact reference solution could not be computed.
    #[error(transparent)]
    Exact(#[from] crate::exact::ExactError),
    /// The shallow-cap reference could not be computed.
    #[error(transparent)]
    ShallowCap(#[from] crate::exact::shallow_cap::CapError),
    /// The shooting reference of a shell of revolution could not be computed.
    #[error(transparent)]
    Reissner(#[from] crate::exact::reissner_cap::ReissnerError),
    /// The linear-viscoelastic reference could not be computed.
    #[error(transparent)]
    Viscoelastic(#[from] crate::exact::viscoelastic::ViscoError),
    /// A time integration's options were rejected before anything ran.
    #[error(transparent)]
    TimeInput(#[from] crate::solve::TimeInputError),
    /// A model could not be built from its mesh (a missing set, a support on a dof the element
    /// kind lacks …).
    #[error(transparent)]
    Build(#[from] crate::model::BuildError),
    /// A set named for an output does not exist.
    #[error(transparent)]
    Set(#[from] crate::mesh::MeshError),
    /// A built problem failed outside an element (a history of another model, say).
    #[error(transparent)]
    Parts(#[from] crate::parts::PartsError),
    /// The scene's own check failed: a path that never reached the compared quantity, a limit
    /// point that was not found.
    #[error("{0}")]
    Path(String),
    /// A chamber of gas could not be sealed or evaluated.
    #[error(transparent)]
    Gas(#[from] crate::gas::ChamberError),
    /// The tension-field solution of the twisted annulus could not be computed.
    #[error(transparent)]
    Torsion(#[from] crate::exact::annulus_torsion::TorsionError),
    /// A path of a sealed problem stopped after `steps` converged steps.
    #[error("sealed path stopped after {steps} converged steps: {source}")]
    GasStopped {
        /// Converged steps before the failure.
        steps: usize,
        /// The failure.
        #[source]
        source: crate::solve::SolveError<crate::gas::ChamberError>,
    },
}

impl<F: crate::scalar::Float> From<crate::solve::PathError<F, crate::gas::ChamberError>>
    for SceneError
{
    fn from(e: crate::solve::PathError<F, crate::gas::ChamberError>) -> Self {
        SceneError::GasStopped {
            steps: e.converged.steps.len(),
            source: e.source,
        }
    }
}

impl<F: crate::scalar::Float, H: std::fmt::Debug>
    From<crate::solve::IntegrateError<F, H, crate::model::ElementError>> for SceneError
{
    /// The typed solver error of a failed integration (its converged part is dropped: scenes
    /// that keep it match on [`crate::solve::IntegrateError`] themselves).
    fn from(e: crate::solve::IntegrateError<F, H, crate::model::ElementError>) -> Self {
        match e {
            crate::solve::IntegrateError::Input(i) => SceneError::TimeInput(i),
            crate::solve::IntegrateError::Solve(b) => SceneError::Stopped {
                steps: b.converged.points.len().saturating_sub(1),
                source: b.source,
            },
        }
    }
}

impl<F: crate::scalar::Float> From<crate::solve::PathError<F, crate::model::ElementError>>
    for SceneError
{
    /// The typed solver error of a path that stopped part-way, with its converged step count.
    fn from(e: crate::solve::PathError<F, crate::model::ElementError>) -> Self {
        SceneError::Stopped {
            steps: e.converged.steps.len(),
            source: e.source,
        }
    }
}

/// A solve error of a built problem in the terms of the element that failed (what the atlas
/// classifies), or the problem-level failure as it is.
fn element_terms(
    e: crate::solve::SolveError<crate::parts::PartsError>,
) -> Result<crate::solve::SolveError<crate::model::ElementError>, SceneError> {
    e.try_map_model(|p| match p {
        crate::parts::PartsError::Element { source, .. } => Ok(source),
        other => Err(SceneError::Parts(other)),
    })
}

impl From<crate::solve::SolveError<crate::parts::PartsError>> for SceneError {
    fn from(e: crate::solve::SolveError<crate::parts::PartsError>) -> Self {
        match element_terms(e) {
            Ok(s) => SceneError::Solve(s),
            Err(s) => s,
        }
    }
}

impl<F: crate::scalar::Float> From<crate::solve::PathError<F, crate::parts::PartsError>>
    for SceneError
{
    /// As for a single assembler: the converged step count and the typed failure.
    fn from(e: crate::solve::PathError<F, crate::parts::PartsError>) -> Self {
        let steps = e.converged.steps.len();
        match element_terms(e.source) {
            Ok(source) => SceneError::Stopped { steps, source },
            Err(s) => s,
        }
    }
}

impl<F: crate::scalar::Float, H: std::fmt::Debug>
    From<crate::solve::IntegrateError<F, H, crate::parts::PartsError>> for SceneError
{
    /// As for a single assembler.
    fn from(e: crate::solve::IntegrateError<F, H, crate::parts::PartsError>) -> Self {
        match e {
            crate::solve::IntegrateError::Input(i) => SceneError::TimeInput(i),
            crate::solve::IntegrateError::Solve(b) => {
                let steps = b.converged.points.len().saturating_sub(1);
                match element_terms(b.source) {
                    Ok(source) => SceneError::Stopped { steps, source },
                    Err(s) => s,
                }
            }
        }
    }
}

impl From<crate::model::ProblemError> for SceneError {
    fn from(e: crate::model::ProblemError) -> Self {
        match e {
            crate::model::ProblemError::Set(s) => SceneError::Set(s),
            crate::model::ProblemError::Parts(p) => SceneError::Parts(p),
            crate::model::ProblemError::Modal(m) => SceneError::from(m),
            v @ (crate::model::ProblemError::Volume { .. }
            | crate::model::ProblemError::NoMass { .. }
            | crate::model::ProblemError::Unknowns { .. }) => SceneError::Path(v.to_string()),
        }
    }
}

impl SceneError {
    /// The solver's typed error, if a solve is what failed.
    pub fn solve_error(&self) -> Option<&crate::solve::SolveError<crate::model::ElementError>> {
        match self {
            SceneError::Solve(e) | SceneError::Stopped { source: e, .. } => Some(e),
            _ => None,
        }
    }
}
pub mod aluminium;
pub mod annulus_torsion;
pub mod atlas;
pub mod disk;
pub mod disk_transient;
pub mod fabric_tube;
pub mod gas_balloon;
pub mod modes;
pub mod panel;
pub mod rubber_loop;
pub mod scale;
pub mod sealed_disk;
pub mod sheet;
pub mod shell_modes;
pub mod square_airbag;
pub mod tension_census;
pub mod twin_balloons;
pub mod voigt;
pub mod work_precision;
