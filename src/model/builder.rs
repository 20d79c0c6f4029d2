//! The model builder: a structure posed by named sets, never by dof numbers.
//!
//! ```text
//! mesh (named sets) ──► ModelBuilder: parts · supports · loads ──► build() ──► Problem
//! ```
//! A **part** is a cell set with an element kind, a law and a section: membrane triangles
//! ([`ModelBuilder::membrane`] on a triangle set), axisymmetric frusta (the same call on a set of
//! segments of a meridian), bars ([`ModelBuilder::bars`]), the cubic shell of revolution
//! ([`ModelBuilder::shell`] on a set of cubic segments, with a [`ShellSection`](crate::shell::ShellSection)). The law's type
//! must fit the kind — a membrane or a shell takes a [`ConstitutiveLaw<F, 3>`](crate::material::ConstitutiveLaw) of its strain
//! vector, a bar an [`AxialEnergy`](crate::material::AxialEnergy) — so a law that does not fit is a compile error (the types
//! cannot tell a membrane's strain from a shell's: both are three components). Several parts
//! share the nodes and their dofs.
//!
//! **Supports** act on the nodes of a set (a node set, an edge set's nodes, or a cell set's
//! nodes) by component ([`Dof`](super::Dof)): fixed ([`ModelBuilder::fix`]), prescribed to λ·ū
//! ([`ModelBuilder::prescribe`]), or a symmetry plane given by its normal
//! ([`ModelBuilder::symmetry_plane`], [`ModelBuilder::vertical_symmetry`]) — along a coordinate
//! axis it fixes that component, oblique in the x–y plane it makes the rotated nodal frames of
//! the assembler (`Assembler::with_frames`) and fixes the normal component in them.
//!
//! **Loads** act on sets too, each at load factor λ times its magnitude: follower pressure on a
//! cell set of membranes or shells ([`ModelBuilder::follower_pressure`]), dead pressure
//! ([`ModelBuilder::dead_pressure`]), either by [`PressureKind`] ([`ModelBuilder::pressure`]),
//! nodal forces on the nodes of a set and edge forces per unit length on an edge set. Loads and
//! prescribed displacements posed inside [`ModelBuilder::held`] keep their full value at every
//! λ instead (a prestress while a pressure ramps). A pressure on a part of a part's cells
//! splits that part into cells of equal pressure.
//!
//! [`ModelBuilder::build`] checks everything against the mesh and the layout (typed
//! [`BuildError`]s naming the set, the part or the component), builds the elements, numbers the
//! dofs and analyses the tangent pattern once, and returns an owning [`Problem`] — no borrow
//! lifetime — that Newton, the path and time solvers, and the writers take.
mod error;
mod kernel;
mod loads;
mod parts;
mod posed;
mod records;
mod supports;

pub use error::BuildError;
pub use loads::PressureKind;
pub use posed::ModelBuilder;

use super::layout::Layout;
use super::problem::{Inner, Problem};
use crate::mesh::CellKind;
use crate::parts::{Part, Parts};
use crate::scalar::Float;
use nalgebra::Vector3;
use records::{CellPressure, Common, Load};
use std::collections::BTreeMap;

impl<'a, F: Float + 'static> ModelBuilder<'a, F> {
    /// Check everything, build every part's elements, number the dofs and analyse the tangent
    /// pattern: the owning [`Problem`].
    pub fn build(self) -> Result<Problem<F>, BuildError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        // the mesh's public fields may have been edited after its sets were named
        self.mesh.check_sets()?;
        self.mesh.check_cell_nodes()?;
        let first = self.parts.first().ok_or(BuildError::NoParts)?;
        let layout = first.layout;
        let k = layout.dofs_per_node();
        let mesh = self.mesh;
        let supports = self.resolve_supports(layout)?;
        // the reference of a shell node's rotation is zero, whatever the mesh's third coordinate
        let third = |p: &Vector3<F>| {
            if layout == Layout::Shell {
                F::zero()
            } else {
                p.z
            }
        };
        let x_ref: Vec<F> = mesh
            .nodes
            .iter()
            .flat_map(|p| [p.x, p.y, third(p)].into_iter().take(k))
            .collect();
        let loads = self.resolve_nodal_loads(layout, &supports)?;
        let pressure = self.resolve_pressures()?;
        let common = Common {
            x_ref,
            constraints: supports.constraints(),
            held_displacements: supports.held_displacements(),
            frames: supports
                .frames
                .iter()
                .map(|&(a, b, angle)| (a, b, F::of(angle)))
                .collect(),
            pressure_tangent: self.pressure_tangent,
        };
        let mut built: Vec<Box<dyn Part<F>>> = Vec::new();
        let mut covered: BTreeMap<(CellKind, usize), bool> = BTreeMap::new();
        for pp in self.parts {
            let cells = mesh.cell_set(&pp.set)?.cells.clone();
            // group the part's cells by pressure, keeping their order within each group
            let mut groups: Vec<(CellPressure, Vec<usize>)> = Vec::new();
            for &c in &cells {
                covered.insert((pp.kind, c), pp.pressurable);
                let p = if pp.pressurable {
                    pressure.get(&(pp.kind, c)).copied().unwrap_or_default()
                } else {
                    CellPressure::default()
                };
                match groups.iter_mut().find(|(q, _)| *q == p) {
                    Some((_, g)) => g.push(c),
                    None => groups.push((p, vec![c])),
                }
            }
            let several = groups.len() > 1;
            for (p, cells) in groups {
                let name = match (several, p.held) {
                    (false, _) => pp.name.clone(),
                    (true, 0.0) => format!("{} (p = {})", pp.name, p.ramped),
                    (true, held) => format!("{} (p = {}, held {held})", pp.name, p.ramped),
                };
                built.push((pp.factory)(&common, &name, &cells, p)?);
            }
        }
        for Load { set, .. } in &self.pressures {
            let cs = mesh.cell_set(set)?;
            if cs
                .cells
                .iter()
                .any(|&c| covered.get(&(cs.kind, c)) != Some(&true))
            {
                return Err(BuildError::Pressure {
                    set: set.clone(),
                    reason: "names cells that belong to no membrane part",
                });
            }
        }
        let n_dofs = common.x_ref.len();
        let inner = if built.len() == 1 && loads.is_empty() {
            Inner::One(built.pop().expect("one part"))
        } else {
            let mut b = Parts::builder();
            for part in built {
                b = b.boxed(part);
            }
            let on = |m: &BTreeMap<usize, f64>| m.iter().map(|(&d, &v)| (d, F::of(v))).collect();
            let b = b.nodal_loads(on(&loads.ramped)).held_loads(on(&loads.held));
            Inner::Many(Box::new(b.build()?))
        };
        Ok(Problem::new(
            inner,
            layout,
            mesh,
            common.x_ref,
            common.frames,
            n_dofs,
        ))
    }
}
