//! A part of frusta whose element kernel the caller supplies: the geometry, law, supports and
//! loads posed on named sets exactly as for [`ModelBuilder::membrane`], with each built
//! [`Axisym2`] handed to `wrap` before it is assembled — for a study that compares kernels
//! (automatic differentiation of the whole element, the paper's hand-derived matrices) on the
//! same structure.
use super::{finish, BuildError, Common, Factory, ModelBuilder};
use crate::discrete::Element;
use crate::membrane::Axisym2;
use crate::mesh::CellKind;
use crate::model::Layout;
use crate::scalar::Float;
use nalgebra::SVector;

impl<'a, F: Float + 'static> ModelBuilder<'a, F> {
    /// Frusta on the segments of the meridian set `set`, of reference `thickness` and material
    /// `material`, built as [`Self::membrane`] builds them (same nodes, dofs and order) and each
    /// turned into the element `wrap(frustum)` that the part assembles. The part has no
    /// consistent mass (the wrapped kernel need not define one). A set that is not of segments
    /// is [`BuildError::WrongCells`].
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
        let kind = match self.mesh.cell_set(set) {
            Ok(s) => s.kind,
            Err(e) => {
                self.fail(e.into());
                return self;
            }
        };
        if kind != CellKind::Segment {
            self.fail(BuildError::WrongCells {
                part: name.to_string(),
                set: set.to_string(),
                kind,
                call: "frusta_with",
                needs: "segments of a meridian",
            });
            return self;
        }
        let mesh = self.mesh;
        let factory: Factory<'a, F> =
            Box::new(move |c: &Common<F>, part: &str, cells: &[usize], p: F| {
                let mut elements = Vec::with_capacity(cells.len());
                let mut connectivity = Vec::with_capacity(cells.len());
                for &cell in cells {
                    let [a, b] = mesh.segments[cell];
                    let (pa, pb) = (mesh.nodes[a], mesh.nodes[b]);
                    let e = Axisym2::new(SVector::<F, 4>::new(pa.x, pa.y, pb.x, pb.y), thickness)
                        .map_err(|source| BuildError::Frustum {
                        part: part.to_string(),
                        cell,
                        source,
                    })?;
                    elements.push(wrap(e));
                    connectivity.push([2 * a, 2 * a + 1, 2 * b, 2 * b + 1]);
                }
                finish(c, part, elements, connectivity, material.clone(), p)
            });
        self.push_part(name, set, kind, Layout::Meridian, true, factory)
    }
}
