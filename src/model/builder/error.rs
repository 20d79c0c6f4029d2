//! Why a model cannot be built: every variant names the set, part or component at fault.
use crate::assemble::AssemblyError;
use crate::membrane::{Axisym2Error, Bar2Error, Tri3Error};
use crate::mesh::{CellKind, MeshError};
use crate::model::layout::{Dof, Layout};
use crate::parts::PartsError;
use crate::shell::{SectionError, ShellError};

/// Why a model cannot be built; every variant names the set, part or component at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// A set name the mesh does not have, or a defect of the mesh.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// No part at all.
    #[error("a model needs at least one part")]
    NoParts,
    /// Two parts of the same name.
    #[error("two parts are named `{part}`")]
    DuplicatePart { part: String },
    /// A part whose cells are of a kind the call does not build.
    #[error("part `{part}`: set `{set}` holds {kind}s, {call} needs {needs}")]
    WrongCells {
        part: String,
        set: String,
        kind: CellKind,
        call: &'static str,
        needs: &'static str,
    },
    /// Parts whose element kinds carry different unknowns per node (triangles beside frusta).
    #[error("part `{part}` needs the {got:?} layout, the model's first part set {first:?}")]
    Layout {
        part: String,
        first: Layout,
        got: Layout,
    },
    /// A support or load on a component the model's element kinds do not have.
    #[error("{what} on set `{set}`: a {layout:?} model has no {dof:?} component")]
    NoSuchDof {
        what: &'static str,
        set: String,
        dof: Dof,
        layout: Layout,
    },
    /// A symmetry plane whose normal is zero, not finite, or out of the x–y plane and oblique.
    #[error("symmetry plane on set `{set}`: normal {normal:?} {reason}")]
    Plane {
        set: String,
        normal: [f64; 3],
        reason: &'static str,
    },
    /// A value that must be finite is not.
    #[error("{what} on set `{set}` is not finite ({value})")]
    NonFinite {
        what: &'static str,
        set: String,
        value: f64,
    },
    /// A pressure on cells that carry no pressure (bars), or on cells of no part.
    #[error("pressure on set `{set}`: {reason}")]
    Pressure { set: String, reason: &'static str },
    /// The same dof is held by two supports at different values.
    #[error("node {node}, {dof:?}: held at {first} by set `{first_set}` and at {second} by `{second_set}`")]
    ConflictingSupport {
        node: usize,
        dof: Dof,
        first: f64,
        first_set: String,
        second: f64,
        second_set: String,
    },
    /// The same dof prescribed to λ·ū by one support and held at ū at every λ by another.
    #[error("node {node}, {dof:?}: prescribed to λ·{value} by set `{ramped_set}` and held at {value} at every λ by `{held_set}`")]
    RampedAndHeld {
        node: usize,
        dof: Dof,
        value: f64,
        ramped_set: String,
        held_set: String,
    },
    /// A force on a node whose component is held: the support would take it silently.
    #[error("force on set `{set}`: node {node}, {dof:?} is held by a support")]
    ForceOnSupport { set: String, node: usize, dof: Dof },
    /// A triangle of a part cannot be built (degenerate, a bad thickness).
    #[error("part `{part}`, triangle {cell}: {source}")]
    Triangle {
        part: String,
        cell: usize,
        source: Tri3Error,
    },
    /// A frustum of a part cannot be built.
    #[error("part `{part}`, segment {cell}: {source}")]
    Frustum {
        part: String,
        cell: usize,
        source: Axisym2Error,
    },
    /// A cubic shell element of a part cannot be built.
    #[error("part `{part}`, cubic segment {cell}: {source}")]
    Shell {
        part: String,
        cell: usize,
        source: ShellError,
    },
    /// A shell part's section does not fit the mesh.
    #[error("part `{part}`: {source}")]
    Section { part: String, source: SectionError },
    /// A bar of a part cannot be built.
    #[error("part `{part}`, bar {cell}: {source}")]
    Bar {
        part: String,
        cell: usize,
        source: Bar2Error,
    },
    /// A part's model cannot be assembled.
    #[error("part `{part}`: {source}")]
    Assembly { part: String, source: AssemblyError },
    /// The parts cannot be summed.
    #[error(transparent)]
    Parts(#[from] PartsError),
}
