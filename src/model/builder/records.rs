//! What each call of the builder records — a part to build, a support, a load — and what the
//! parts are built with once the supports are resolved.
use super::error::BuildError;
use crate::assemble::PressureTangent;
use crate::mesh::CellKind;
use crate::model::layout::{Dof, Layout};
use crate::parts::Part;
use crate::scalar::Float;
use nalgebra::Vector3;

/// What the builder has resolved when the parts are built: the common dofs, supports and frames.
pub(super) struct Common<F: Float> {
    pub(super) x_ref: Vec<F>,
    pub(super) constraints: Vec<(usize, F)>,
    /// Constrained dofs held at a displacement at every λ.
    pub(super) held_displacements: Vec<(usize, f64)>,
    pub(super) frames: Vec<(usize, usize, F)>,
    pub(super) pressure_tangent: PressureTangent,
}

/// Builds a part's elements on some of its cells, at one follower pressure.
pub(super) type Factory<'a, F> = Box<
    dyn Fn(&Common<F>, &str, &[usize], CellPressure) -> Result<Box<dyn Part<F>>, BuildError> + 'a,
>;

/// A part as posed, built by [`ModelBuilder::build`] once the supports are resolved.
pub(super) struct PendingPart<'a, F: Float> {
    pub(super) name: String,
    pub(super) set: String,
    pub(super) kind: CellKind,
    pub(super) layout: Layout,
    pub(super) pressurable: bool,
    pub(super) factory: Factory<'a, F>,
}

/// A support as posed, on the nodes of one set.
pub(super) enum Support<'a> {
    Fix(Vec<Dof>),
    Prescribe(Dof, f64),
    /// A displacement at λ = 1 that varies with the node's reference position.
    PrescribeField(Dof, Box<dyn Fn(Vector3<f64>) -> f64 + 'a>),
    /// Normal in the x–y plane: the frame angle β with ũ_b along (−sin β, cos β).
    Frame(f64),
}

/// A load as posed: its set, its magnitude at λ = 1, and whether it is held at every λ.
pub(super) struct Load<T> {
    pub(super) set: String,
    pub(super) value: T,
    pub(super) at_every_lambda: bool,
}

/// The follower pressure on one cell: λ·`ramped` + `held`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct CellPressure {
    pub(super) ramped: f64,
    pub(super) held: f64,
}
