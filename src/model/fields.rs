//! Field output of a membrane part posed on a mesh: [`crate::membrane::fields`] on the triangles of a
//! cell set, at the positions a [`Problem`](super::Problem) returns — so that a model built on
//! named sets writes its stretches, thickness, stresses and state variables without anyone
//! assembling element lists by hand.
use super::builder::BuildError;
use crate::material::ConstitutiveLaw;
use crate::membrane::fields::{membrane_fields, FieldsError};
use crate::membrane::Tri3;
use crate::mesh::{CellKind, Mesh, MeshError};
use crate::report::vtk::TriangleMesh;

/// Why the fields of a part could not be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PartFieldsError {
    /// The set is missing or not of triangles.
    #[error(transparent)]
    Set(#[from] MeshError),
    /// A triangle of the set cannot be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The positions or history do not fit the part.
    #[error(transparent)]
    Fields(#[from] FieldsError),
}

/// Principal stretches, thickness, Cauchy and 2nd Piola–Kirchhoff stresses and the law's state
/// variables on the triangles of cell set `set` (reference thickness `thickness`, law `law`),
/// at positions `x` of every node of the mesh (3 per node, as [`super::Problem::positions`]
/// gives them) with the part's per-triangle `history` (empty: virgin). The points of the
/// returned mesh are all the mesh's nodes.
pub fn membrane_fields_on<L: ConstitutiveLaw<f64, 3>>(
    mesh: &Mesh<f64>,
    set: &str,
    law: &L,
    thickness: f64,
    x: &[f64],
    history: &[L::State],
) -> Result<TriangleMesh, PartFieldsError> {
    let cs = mesh.cell_set(set)?;
    if cs.kind != CellKind::Triangle {
        return Err(BuildError::WrongCells {
            part: set.to_string(),
            set: set.to_string(),
            kind: cs.kind,
            call: "membrane_fields_on",
            needs: "triangles",
        }
        .into());
    }
    let mut elements = Vec::with_capacity(cs.cells.len());
    let mut connectivity = Vec::with_capacity(cs.cells.len());
    for &cell in &cs.cells {
        let t = mesh.triangles[cell];
        let e = Tri3::new(t.map(|n| mesh.nodes[n]), thickness).map_err(|source| {
            BuildError::Triangle {
                part: set.to_string(),
                cell,
                source,
            }
        })?;
        elements.push(e);
        connectivity.push(std::array::from_fn(|i| 3 * t[i / 3] + i % 3));
    }
    let x_ref: Vec<f64> = mesh.nodes.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    Ok(membrane_fields(
        &x_ref,
        &elements,
        &connectivity,
        law,
        x,
        history,
    )?)
}
