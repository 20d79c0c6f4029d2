//! The scenes' meshes as [`Mesh`]es with named sets: each generator names the sets a model of
//! it needs, so supports and loads are posed by name. The node and cell numbering is that of
//! the underlying builders (`membrane::mesh::TriMesh`, `membrane::mesh::Meridian`), so a model
//! built on these meshes does the same arithmetic as one built on those.
use super::{CellKind, Mesh, MeshError};
use crate::membrane::mesh::TriMesh;
use crate::scalar::Float;
use nalgebra::Vector3;

impl<F: Float> From<TriMesh<F>> for Mesh<F> {
    /// The triangles of a `TriMesh` with the cell set `"all"`.
    fn from(t: TriMesh<F>) -> Self {
        let mut mesh = Mesh::new(t.nodes);
        mesh.triangles = t.triangles;
        if !mesh.triangles.is_empty() {
            let all = (0..mesh.triangles.len()).collect();
            mesh.add_cell_set("all", CellKind::Triangle, all)
                .expect("indices in range");
        }
        mesh
    }
}

impl<F: Float> Mesh<F> {
    /// A flat rectangle [0, lx] × [0, ly] of nx × ny cells, two triangles each
    /// (`TriMesh::rectangle`), with the cell set `"all"` and the boundary edge (and node) sets
    /// `"x0"` (x = 0), `"x1"` (x = lx), `"y0"` (y = 0) and `"y1"` (y = ly).
    pub fn rectangle(lx: F, ly: F, nx: usize, ny: usize) -> Result<Self, MeshError> {
        let mut mesh: Mesh<F> = TriMesh::rectangle(lx, ly, nx, ny)?.into();
        let tol = mesh.tolerance();
        let (lx, ly) = (lx.as_f64(), ly.as_f64());
        let boundary = mesh.boundary_edges();
        mesh.name_edges_among("x0", &boundary, |p| p.x.abs() <= tol)?;
        mesh.name_edges_among("x1", &boundary, |p| (p.x - lx).abs() <= tol)?;
        mesh.name_edges_among("y0", &boundary, |p| p.y.abs() <= tol)?;
        mesh.name_edges_among("y1", &boundary, |p| (p.y - ly).abs() <= tol)?;
        Ok(mesh)
    }

    /// A circular sector of radius `a` between the x-axis and the ray at `angle`
    /// (`TriMesh::sector`), with the sets `"all"` (cells), `"pole"` (the centre node), `"rim"`
    /// (edges and nodes at r = a), and, for an opening below 2π, `"symmetry_0"` (nodes on the
    /// ray θ = 0) and `"symmetry_1"` (nodes on the ray θ = angle).
    pub fn sector(a: F, angle: F, rings: usize, m: usize) -> Result<Self, MeshError> {
        let mesh: Mesh<F> = TriMesh::sector(a, angle, rings, m)?.into();
        mesh.name_polar(a.as_f64(), angle.as_f64())
    }

    /// A full annulus a ≤ r ≤ b of `rings` bands and `segments` nodes round each ring, the
    /// ring radii in geometric progression r_k = a (b/a)^(k/rings), so that the elements are
    /// finest at the hub and of one aspect ratio (about square for segments ≈ 2π rings /
    /// ln(b/a)); each quadrilateral cut into two triangles along alternating diagonals. Sets:
    /// `"all"` (cells), `"inner"` (edges and nodes at r = a), `"outer"` (at r = b).
    ///
    /// Errors ([`MeshError::Generator`]): `a` or `b − a` not positive and finite (`BadSize`);
    /// no band or fewer than three segments (`Count`).
    pub fn annulus(a: F, b: F, rings: usize, segments: usize) -> Result<Self, MeshError> {
        use crate::membrane::mesh::{count, positive_size, MAX_RINGS};
        positive_size("a", a.as_f64())?;
        positive_size("b - a", (b - a).as_f64())?;
        count("rings", rings, 1, MAX_RINGS)?;
        count("segments", segments, 3, MAX_RINGS)?;
        let ratio = (b / a).as_f64();
        let mut nodes = Vec::with_capacity((rings + 1) * segments);
        for k in 0..=rings {
            let r = if k == rings {
                b
            } else {
                a * F::of(ratio.powf(k as f64 / rings as f64))
            };
            for j in 0..segments {
                let th = F::of(2.0 * std::f64::consts::PI * j as f64 / segments as f64);
                nodes.push(Vector3::new(r * th.cos(), r * th.sin(), F::zero()));
            }
        }
        let mut mesh = Mesh::new(nodes);
        let at = |k: usize, j: usize| k * segments + j % segments;
        for k in 0..rings {
            for j in 0..segments {
                let (p, q, r, s) = (at(k, j), at(k, j + 1), at(k + 1, j + 1), at(k + 1, j));
                // counter-clockwise (normal +z), diagonals alternating with the band and segment
                if (j + k) % 2 == 0 {
                    mesh.triangles.extend([[p, s, r], [p, r, q]]);
                } else {
                    mesh.triangles.extend([[p, s, q], [q, s, r]]);
                }
            }
        }
        let all = (0..mesh.triangles.len()).collect();
        mesh.add_cell_set("all", CellKind::Triangle, all)?;
        let tol = mesh.tolerance();
        let (a, b) = (a.as_f64(), b.as_f64());
        let boundary = mesh.boundary_edges();
        mesh.name_edges_among("inner", &boundary, |p| (p.x.hypot(p.y) - a).abs() <= tol)?;
        mesh.name_edges_among("outer", &boundary, |p| (p.x.hypot(p.y) - b).abs() <= tol)?;
        Ok(mesh)
    }

    /// Oden & Kubitza's §6.5 network of 30° segments (`TriMesh::spokes`), with the sets of
    /// [`Self::sector`] for the opening `segments` × 30°.
    pub fn spokes(a: F, segments: usize, rings: usize) -> Result<Self, MeshError> {
        let mesh: Mesh<F> = TriMesh::spokes(a, segments, rings)?.into();
        mesh.name_polar(a.as_f64(), segments as f64 * std::f64::consts::PI / 6.0)
    }

    fn name_polar(mut self, a: f64, angle: f64) -> Result<Self, MeshError> {
        let tol = self.tolerance();
        self.add_node_set("pole", vec![0])?;
        self.select_boundary_edges("rim", |p| (p.x.hypot(p.y) - a).abs() <= tol)?;
        if angle < 2.0 * std::f64::consts::PI * (1.0 - 1e-12) {
            let (c, s) = (angle.cos(), angle.sin());
            self.select_nodes("symmetry_0", |p| p.y.abs() <= tol && p.x >= -tol)?;
            self.select_nodes("symmetry_1", |p| {
                (p.y * c - p.x * s).abs() <= tol && p.x * c + p.y * s >= -tol
            })?;
        }
        Ok(self)
    }

    /// A meridian of 2-node segments (frusta) through the points (R, Z), stored as (R, Z, 0),
    /// with the sets `"all"` (cells), `"start"` and `"end"` (the first and last node) and, if
    /// any point lies on the axis (R = 0 within the tolerance), `"axis"`.
    pub fn meridian(points: &[(F, F)]) -> Result<Self, MeshError> {
        if points.len() < 2 {
            return Err(MeshError::EmptySet {
                kind: super::SetKind::Cell,
                name: "all".to_string(),
            });
        }
        let mut mesh = Mesh::new(
            points
                .iter()
                .map(|&(r, z)| Vector3::new(r, z, F::zero()))
                .collect(),
        );
        mesh.segments = (0..points.len() - 1).map(|i| [i, i + 1]).collect();
        mesh.add_cell_set("all", CellKind::Segment, (0..points.len() - 1).collect())?;
        mesh.add_node_set("start", vec![0])?;
        mesh.add_node_set("end", vec![points.len() - 1])?;
        let tol = mesh.tolerance();
        let axis = mesh.nodes_where(|p| p.x.abs() <= tol);
        if !axis.is_empty() {
            mesh.add_node_set("axis", axis)?;
        }
        Ok(mesh)
    }
}
