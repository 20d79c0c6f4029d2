//! Meridian meshes of shells of revolution: spherical caps (radius R, thickness h, half opening
//! angle α), graded toward the edge if asked, with apex and edge conditions.
use super::element::{Shell4, ShellError, ShellNode};
use crate::scalar::Float;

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

/// A spherical cap meridian of cubic elements from the apex (node 0) to the edge.
pub struct CapMesh<F: Float> {
    /// The elements.
    pub elements: Vec<Shell4<F>>,
    /// Global dofs (u, w, α per node) of each element.
    pub connectivity: Vec<[usize; 12]>,
    /// Reference nodal (R, Z, 0) of all dofs.
    pub x_ref: Vec<F>,
    /// Supports: apex u = α = 0 and the edge condition.
    pub constraints: Vec<(usize, F)>,
    /// Number of nodes.
    pub nodes: usize,
}

impl<F: Float> CapMesh<F> {
    /// `n` elements on a cap of radius `radius`, thickness `h`, half angle `alpha` (rad), the apex
    /// at z = R(1 − cos α) above the edge plane. `grading` > 1 makes elements shrink toward the
    /// edge geometrically (ratio of the first to the last element length). Gauss rule `n_xi` ×
    /// `n_eta`.
    // the eight arguments are the cap's geometry, mesh and rule, each a plain number
    #[allow(clippy::too_many_arguments)]
    pub fn spherical(
        radius: F,
        h: F,
        alpha: F,
        n: usize,
        grading: f64,
        edge: Edge,
        n_xi: usize,
        n_eta: usize,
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
        Self::meridian((0..nn).map(node).collect(), true, edge, n_xi, n_eta)
    }

    /// A general shell of revolution from its meridian nodes (3n + 1 of them, in order; each with
    /// radius, axial position, normal angle and thickness): cubic elements on consecutive
    /// quadruples. `apex`: the first node lies on the axis (u = α = 0 there); the last node gets
    /// the `edge` support.
    pub fn meridian(
        nodes: Vec<ShellNode<F>>,
        apex: bool,
        edge: Edge,
        n_xi: usize,
        n_eta: usize,
    ) -> Result<Self, ShellError> {
        let nn = nodes.len();
        if nn < 4 || !(nn - 1).is_multiple_of(3) {
            return Err(ShellError::Meridian { nodes: nn });
        }
        let n = (nn - 1) / 3;
        let mut elements = Vec::with_capacity(n);
        let mut connectivity = Vec::with_capacity(n);
        for e in 0..n {
            elements.push(Shell4::new(
                std::array::from_fn(|i| nodes[3 * e + i]),
                n_xi,
                n_eta,
            )?);
            connectivity.push(std::array::from_fn(|d| 3 * (3 * e + d / 3) + d % 3));
        }
        let x_ref = nodes
            .iter()
            .flat_map(|nd| [nd.r, nd.z, F::zero()])
            .collect();
        let last = 3 * (nn - 1);
        let mut constraints = vec![(last, F::zero()), (last + 1, F::zero())];
        if apex {
            constraints.extend([(0, F::zero()), (2, F::zero())]);
        }
        if edge == Edge::Clamped {
            constraints.push((last + 2, F::zero()));
        }
        Ok(Self {
            elements,
            connectivity,
            x_ref,
            constraints,
            nodes: nn,
        })
    }
}
