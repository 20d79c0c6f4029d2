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
    /// The path or a solve failed (message carries the solver's numbers).
    #[error("{0}")]
    Path(String),
}
pub mod aluminium;
pub mod atlas;
pub mod disk;
pub mod modes;
pub mod panel;
pub mod scale;
pub mod sheet;
pub mod voigt;
pub mod work_precision;
