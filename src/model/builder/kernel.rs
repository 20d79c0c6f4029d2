//! A part of frusta whose element kernel the caller supplies: the geometry, law, supports and
//! loads posed on named sets exactly as for [`ModelBuilder::membrane`], with each built
//! [`Axisym2`] handed to `wrap` before it is assembled — for a study that compares kernels
//! (automatic differentiation of the whole element, the paper's hand-derived matrices) on the
//! same structure.
use super::parts::{frusta, named_part};
use super::posed::ModelBuilder;
use super::records::{CellPressure, Common, Factory};
use crate::discrete::Element;
use crate::membrane::Axisym2;
use crate::mesh::CellKind;
use crate::model::layout::Layout;
use crate::scalar::Float;

impl<'a, F: Float + 'static> ModelBuilder<'a, F> {
    /// Frusta on the segments of the meridian set `set`, of reference `thickness` and material
    /// `material`, built as [`Self::membrane`] builds them (same nodes, dofs and order) and each
    /// turned into the element `wrap(frustum)` that the part assembles. The part has no
    /// consistent mass (the wrapped kernel need not define one). A set that is not of segments
    /// is [`super::BuildError::WrongCells`].
    pub fn frusta_with<E, M>(
        mut self,
        name: &str,
        set: &str,
        material: M,
        thickness: F,
        wrap: impl Fn(Axisym2<F>) -> E + 'a,
    ) -> Self
    where
        E: Element<F, M, 4> + 'static,
        E::State: 'static,
        M: Clone + Sync + Send + 'static,
    {
        let needs = "segments of a meridian";
        let Some(kind) = self.part_cells(name, set, "frusta_with", &[CellKind::Segment], needs)
        else {
            return self;
        };
        let mesh = self.mesh;
        let factory: Factory<'a, F> = Box::new(
            move |c: &Common<F>, part: &str, cells: &[usize], p: CellPressure| {
                let (elements, connectivity) = frusta(mesh, part, cells, thickness)?;
                let elements = elements.into_iter().map(&wrap).collect();
                let part = named_part(c, part, elements, connectivity, material.clone(), p)?;
                Ok(Box::new(part))
            },
        );
        self.push_part(name, set, kind, Layout::Meridian, true, factory)
    }
}
