//! The section of a shell of revolution on a meridian mesh: what a cubic element needs at each
//! node beyond its position (R, Z) — the normal angle θ (director d = (cos θ, sin θ), Larsen &
//! Popov Eq. 18) and the thickness h — and the Gauss rule of its elements (Eqs. 28–30).
use super::element::{cubic_shape, ShellError, MAX_GAUSS_POINTS};
use crate::mesh::{CellKind, Mesh};
use crate::scalar::Float;

/// Normal angle and thickness of every node of a meridian mesh, and the Gauss rule n_ξ × n_η of
/// its cubic elements. Indexed by mesh node; nodes no cubic cell uses are ignored.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellSection<F> {
    /// θ of each node, rad: the angle between the r axis and the shell normal, which must lie to
    /// the left of the meridian's running direction, along (−z′, r′) — the side a positive
    /// pressure pushes toward.
    pub normal: Vec<F>,
    /// h of each node.
    pub thickness: Vec<F>,
    /// Gauss points per element along the meridian (n_ξ) and through the thickness (n_η).
    pub gauss: (usize, usize),
}

impl<F: Float> ShellSection<F> {
    /// A section of uniform thickness `h` whose normals are those of the meridian as the mesh's
    /// cubic cells interpolate it: at each node the unit tangent x′ = Σ φ_j′ x_j of every cell
    /// through it, averaged where two cells meet, turned to the left, θ = atan2(r′, −z′). For a
    /// mesh whose exact normals are known (a sphere's, say), give them instead
    /// ([`super::ShellMeridian`] does).
    ///
    /// Errors: a zero tangent (coincident nodes) is [`ShellError::Degenerate`]; a bad rule is
    /// [`ShellError::GaussRule`]; a bad thickness [`ShellError::Thickness`].
    pub fn from_geometry(mesh: &Mesh<F>, h: F, gauss: (usize, usize)) -> Result<Self, ShellError> {
        check_rule(gauss)?;
        let n = mesh.nodes.len();
        if !(h.is_finite() && h > F::zero()) {
            return Err(ShellError::Thickness {
                node: 0,
                thickness: h.as_f64(),
            });
        }
        let mut tangent = vec![(0.0f64, 0.0f64); n];
        for cell in mesh.cells(CellKind::Cubic) {
            for (i, xi) in [-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0].into_iter().enumerate() {
                let (_, dn) = cubic_shape(xi);
                let (mut dr, mut dz) = (0.0, 0.0);
                for (j, &node) in cell.iter().enumerate() {
                    let p = mesh.position(node);
                    dr += dn[j] * p.x;
                    dz += dn[j] * p.y;
                }
                let len = dr.hypot(dz);
                if !(len.is_finite() && len > 0.0) {
                    return Err(ShellError::Degenerate {
                        det: len,
                        radius: mesh.position(cell[i]).x,
                    });
                }
                let t = &mut tangent[cell[i]];
                t.0 += dr / len;
                t.1 += dz / len;
            }
        }
        Ok(Self {
            normal: tangent
                .iter()
                .map(|&(dr, dz)| F::of(dr.atan2(-dz)))
                .collect(),
            thickness: vec![h; n],
            gauss,
        })
    }

    /// Check the section against a mesh of `nodes` nodes: one θ and one h per node, the rule
    /// implemented. Thicknesses and angles are checked by the element when it is built.
    pub fn check(&self, nodes: usize) -> Result<(), SectionError> {
        check_rule(self.gauss).map_err(SectionError::Shell)?;
        for (what, len) in [
            ("normal", self.normal.len()),
            ("thickness", self.thickness.len()),
        ] {
            if len != nodes {
                return Err(SectionError::Length {
                    what,
                    got: len,
                    nodes,
                });
            }
        }
        Ok(())
    }
}

fn check_rule((n_xi, n_eta): (usize, usize)) -> Result<(), ShellError> {
    if (1..=MAX_GAUSS_POINTS).contains(&n_xi) && (1..=MAX_GAUSS_POINTS).contains(&n_eta) {
        Ok(())
    } else {
        Err(ShellError::GaussRule { n_xi, n_eta })
    }
}

/// A section that does not fit its mesh.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SectionError {
    /// A per-node list of the wrong length.
    #[error("the section has {got} {what} values for a mesh of {nodes} nodes")]
    Length {
        what: &'static str,
        got: usize,
        nodes: usize,
    },
    /// A rule outside the implemented ones.
    #[error(transparent)]
    Shell(ShellError),
}
