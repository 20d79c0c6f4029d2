//! Meridian meshes of shells of revolution: spherical caps (radius R, thickness h, half opening
//! angle α), graded toward the edge if asked, and general meridians from their nodes — each a
//! [`Mesh`] of cubic cells with named sets and the [`ShellSection`] of its nodes, ready for
//! [`crate::model::ModelBuilder::shell`].
use super::element::{Shell4, ShellError, ShellNode};
use super::section::ShellSection;
use crate::mesh::{CellKind, Mesh};
use crate::scalar::Float;
use nalgebra::Vector3;

/// Support of the cap's edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// u = w = α = 0.
    Clamped,
    /// u = w = 0, rotation free.
    Hinged,
}

impl Edge {
    /// Name used in tables.
    pub fn name(self) -> &'static str {
        match self {
            Edge::Clamped => "clamped",
            Edge::Hinged => "hinged",
        }
    }
}

/// A meridian of cubic shell elements: the mesh (nodes (R, Z, 0), one cubic cell per element,
/// cell set `all`, node sets `start` — the first node — and `end` — the last; a cap also names
/// them `apex` and `edge`) and the section of its nodes.
#[derive(Debug, Clone)]
pub struct ShellMeridian<F: Float> {
    /// The mesh.
    pub mesh: Mesh<F>,
    /// Normal angle and thickness of each node, the Gauss rule.
    pub section: ShellSection<F>,
}

impl<F: Float> ShellMeridian<F> {
    /// `n` elements on a spherical cap of radius `radius`, thickness `h`, half angle `alpha`
    /// (rad), the apex at z = R(1 − cos α) above the edge plane and each node's normal the
    /// sphere's. `grading` > 1 makes elements shrink toward the edge geometrically (ratio of the
    /// first to the last element length). Gauss rule `gauss` = (n_ξ, n_η).
    pub fn spherical(
        radius: F,
        h: F,
        alpha: F,
        n: usize,
        grading: f64,
        gauss: (usize, usize),
    ) -> Result<Self, ShellError> {
        if n == 0 {
            return Err(ShellError::Meridian { nodes: 1 });
        }
        // element end angles, geometric grading
        let q = if n > 1 {
            grading.powf(-1.0 / (n as f64 - 1.0))
        } else {
            1.0
        };
        let lens: Vec<f64> = (0..n).map(|k| q.powi(k as i32)).collect();
        let total: f64 = lens.iter().sum();
        let mut ends = vec![0.0];
        for l in &lens {
            ends.push(ends.last().copied().unwrap_or(0.0) + l / total);
        }
        let a = alpha.as_f64();
        let node_angle = |k: usize| {
            let e = k / 3;
            let local = (k % 3) as f64 / 3.0;
            if e == n {
                a
            } else {
                a * (ends[e] + (ends[e + 1] - ends[e]) * local)
            }
        };
        let nn = 3 * n + 1;
        let rr = radius.as_f64();
        let z0 = rr * a.cos();
        let node = |k: usize| {
            let phi = node_angle(k);
            ShellNode {
                r: F::of(rr * phi.sin()),
                z: F::of(rr * phi.cos() - z0),
                theta: F::of(std::f64::consts::FRAC_PI_2 - phi),
                h,
            }
        };
        let mut cap = Self::from_nodes(&(0..nn).map(node).collect::<Vec<_>>(), gauss)?;
        let bad = |_| ShellError::Meridian { nodes: nn };
        cap.mesh.add_node_set("apex", vec![0]).map_err(bad)?;
        cap.mesh.add_node_set("edge", vec![nn - 1]).map_err(bad)?;
        Ok(cap)
    }

    /// A general shell of revolution from its meridian nodes (3n + 1 of them, in order; each with
    /// radius, axial position, normal angle and thickness): cubic elements on consecutive
    /// quadruples. Each element is built once here, so that a bad node or rule is refused now.
    pub fn from_nodes(nodes: &[ShellNode<F>], gauss: (usize, usize)) -> Result<Self, ShellError> {
        let nn = nodes.len();
        if nn < 4 || !(nn - 1).is_multiple_of(3) {
            return Err(ShellError::Meridian { nodes: nn });
        }
        let n = (nn - 1) / 3;
        for e in 0..n {
            Shell4::new(std::array::from_fn(|i| nodes[3 * e + i]), gauss.0, gauss.1)?;
        }
        let mut mesh = Mesh::new(
            nodes
                .iter()
                .map(|nd| Vector3::new(nd.r, nd.z, F::zero()))
                .collect(),
        );
        mesh.cubics = (0..n).map(|e| std::array::from_fn(|i| 3 * e + i)).collect();
        let bad = |_| ShellError::Meridian { nodes: nn };
        mesh.add_cell_set("all", CellKind::Cubic, (0..n).collect())
            .map_err(bad)?;
        mesh.add_node_set("start", vec![0]).map_err(bad)?;
        mesh.add_node_set("end", vec![nn - 1]).map_err(bad)?;
        Ok(Self {
            mesh,
            section: ShellSection {
                normal: nodes.iter().map(|nd| nd.theta).collect(),
                thickness: nodes.iter().map(|nd| nd.h).collect(),
                gauss,
            },
        })
    }

    /// The elements of the mesh's cubic cells with the section's nodes and rule (what
    /// [`crate::model::ModelBuilder::shell`] builds), for element-level checks.
    pub fn elements(&self) -> Result<Vec<Shell4<F>>, ShellError> {
        shell_elements(
            &self.mesh,
            &self.section,
            &(0..self.mesh.cubics.len()).collect::<Vec<_>>(),
        )
        .map_err(|(_, e)| e)
    }
}

/// The node of mesh node `n` with the section's normal angle and thickness.
pub fn shell_node<F: Float>(mesh: &Mesh<F>, section: &ShellSection<F>, n: usize) -> ShellNode<F> {
    let p = mesh.nodes[n];
    ShellNode {
        r: p.x,
        z: p.y,
        theta: section.normal[n],
        h: section.thickness[n],
    }
}

/// The elements of the listed cubic cells; the first that cannot be built, by cell index. The
/// section must fit the mesh ([`ShellSection::check`]).
pub fn shell_elements<F: Float>(
    mesh: &Mesh<F>,
    section: &ShellSection<F>,
    cells: &[usize],
) -> Result<Vec<Shell4<F>>, (usize, ShellError)> {
    cells
        .iter()
        .map(|&c| {
            let nodes = mesh.cubics[c].map(|n| shell_node(mesh, section, n));
            Shell4::new(nodes, section.gauss.0, section.gauss.1).map_err(|e| (c, e))
        })
        .collect()
}
