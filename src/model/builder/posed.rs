//! What the builder has been told: the parts, supports and loads posed so far on one mesh's
//! sets, and the first error of a call (reported by `build`).
use super::error::BuildError;
use super::records::{Load, PendingPart, Support};
use crate::assemble::PressureTangent;
use crate::discrete::Model;
use crate::mesh::Mesh;
use crate::scalar::Float;

/// Collects parts, supports and loads on the sets of one mesh; [`Self::build`] checks them.
pub struct ModelBuilder<'a, F: Float> {
    pub(super) mesh: &'a Mesh<F>,
    pub(super) parts: Vec<PendingPart<'a, F>>,
    /// Each support on its set, and whether it was posed inside [`Self::held`].
    pub(super) supports: Vec<(String, Support<'a>, bool)>,
    pub(super) pressures: Vec<Load<f64>>,
    pub(super) dead_pressures: Vec<Load<f64>>,
    pub(super) nodal: Vec<Load<[f64; 3]>>,
    pub(super) edge: Vec<Load<[f64; 3]>>,
    pub(super) pressure_tangent: PressureTangent,
    /// Inside [`Self::held`]: loads posed now act at every λ.
    pub(super) at_every_lambda: bool,
    pub(super) error: Option<BuildError>,
}

impl<F: Float> Model<F, (), (), 0> {
    /// Start a model on a mesh.
    pub fn builder(mesh: &Mesh<F>) -> ModelBuilder<'_, F> {
        ModelBuilder::new(mesh)
    }
}

impl<'a, F: Float + 'static> ModelBuilder<'a, F> {
    /// Start a model on a mesh.
    pub fn new(mesh: &'a Mesh<F>) -> Self {
        Self {
            mesh,
            parts: Vec::new(),
            supports: Vec::new(),
            pressures: Vec::new(),
            dead_pressures: Vec::new(),
            nodal: Vec::new(),
            edge: Vec::new(),
            pressure_tangent: PressureTangent::Exact,
            at_every_lambda: false,
            error: None,
        }
    }

    pub(super) fn fail(&mut self, e: BuildError) {
        self.error.get_or_insert(e);
    }

    /// Which follower-pressure stiffness enters the tangent (default exact).
    pub fn pressure_tangent(mut self, mode: PressureTangent) -> Self {
        self.pressure_tangent = mode;
        self
    }

    /// The nodes a support or load names: a node set, else the nodes of a cell set.
    pub(super) fn nodes_of(&self, set: &str) -> Result<Vec<usize>, BuildError> {
        if let Ok(n) = self.mesh.node_set(set) {
            return Ok(n.to_vec());
        }
        match self.mesh.cell_set(set) {
            Ok(cs) => {
                let cells = self.mesh.cells(cs.kind);
                let mut nodes: Vec<usize> = cs
                    .cells
                    .iter()
                    .flat_map(|&c| cells[c].iter().copied())
                    .collect();
                nodes.sort_unstable();
                nodes.dedup();
                Ok(nodes)
            }
            Err(_) => Err(self.mesh.node_set(set).map(|_| ()).unwrap_err().into()),
        }
    }
}
