//! VTK output of deformed triangle meshes with point and cell fields, as XML unstructured grids
//! (`.vtu`, readable by ParaView and VisIt), written and read through the `vtkio` crate.
//!
//! The data here are plain: positions, triangles and named fields; which fields a model has
//! (displacement, stretches, stresses, thickness, history variables) is the caller's business.
use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, IOBuffer, UnstructuredGridPiece,
    Version, VertexNumbers, Vtk,
};

/// Why a VTK file could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    /// Creating the directory failed.
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    /// The mesh's data are inconsistent (a field of the wrong length, a non-finite value …).
    #[error("bad VTK data: {0}")]
    Data(String),
    /// `vtkio` failed to write or parse the file.
    #[error("{path}: {message}")]
    File { path: String, message: String },
}

/// A field on the points or the cells of a mesh: `components` values per entity, entity-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Name shown in the viewer, units included (e.g. `"displacement_cm"`).
    pub name: String,
    /// Values per point or cell (1 scalar, 3 vector, …).
    pub components: usize,
    /// `components × count` values.
    pub values: Vec<f64>,
}

impl Field {
    /// A field of `components` values per entity.
    pub fn new(name: impl Into<String>, components: usize, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            components,
            values,
        }
    }
}

/// A triangle mesh in its deformed position with fields.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriangleMesh {
    /// Point positions.
    pub points: Vec<[f64; 3]>,
    /// Point triples.
    pub triangles: Vec<[usize; 3]>,
    /// Fields on the points.
    pub point_fields: Vec<Field>,
    /// Fields on the triangles.
    pub cell_fields: Vec<Field>,
}

fn check(mesh: &TriangleMesh) -> Result<(), VtkError> {
    let np = mesh.points.len();
    let bad = |what: String| Err(VtkError::Data(what));
    if let Some(t) = mesh.triangles.iter().find(|t| t.iter().any(|&i| i >= np)) {
        return bad(format!(
            "triangle {t:?} names a point beyond the {np} points"
        ));
    }
    for (fields, count, on) in [
        (&mesh.point_fields, np, "point"),
        (&mesh.cell_fields, mesh.triangles.len(), "cell"),
    ] {
        for f in fields {
            if f.components == 0 || f.values.len() != f.components * count {
                return bad(format!(
                    "{on} field `{}` has {} values, {} × {count} expected",
                    f.name,
                    f.values.len(),
                    f.components
                ));
            }
            if f.values.iter().any(|v| !v.is_finite()) {
                return bad(format!("{on} field `{}` is not finite", f.name));
            }
        }
    }
    if mesh.points.iter().flatten().any(|v| !v.is_finite()) {
        return bad("a point position is not finite".into());
    }
    Ok(())
}

fn file_error(path: &Path, e: vtkio::Error) -> VtkError {
    VtkError::File {
        path: path.display().to_string(),
        message: format!("{e:?}"),
    }
}

fn attribute(f: &Field) -> Attribute {
    Attribute::generic(f.name.clone(), f.components as u32).with_data(f.values.clone())
}

/// Write `mesh` as an XML unstructured grid (`.vtu`, binary-encoded arrays).
pub fn write_vtu(path: &Path, title: &str, mesh: &TriangleMesh) -> Result<(), VtkError> {
    check(mesh)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let connectivity: Vec<u64> = mesh.triangles.iter().flatten().map(|&i| i as u64).collect();
    let offsets: Vec<u64> = (1..=mesh.triangles.len() as u64).map(|k| 3 * k).collect();
    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: title.to_string(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: IOBuffer::F64(mesh.points.iter().flatten().copied().collect()),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    connectivity,
                    offsets,
                },
                types: vec![CellType::Triangle; mesh.triangles.len()],
            },
            data: Attributes {
                point: mesh.point_fields.iter().map(attribute).collect(),
                cell: mesh.cell_fields.iter().map(attribute).collect(),
            },
        }),
    };
    vtk.export(path).map_err(|e| file_error(path, e))
}

fn fields(attrs: Vec<Attribute>) -> Result<Vec<Field>, VtkError> {
    attrs
        .into_iter()
        .map(|a| match a {
            Attribute::DataArray(d) => {
                let components = d.num_comp();
                let values = d
                    .data
                    .cast_into::<f64>()
                    .ok_or_else(|| VtkError::Data(format!("field `{}` not numeric", d.name)))?;
                Ok(Field::new(d.name, components, values))
            }
            Attribute::Field { name, .. } => {
                Err(VtkError::Data(format!("unexpected field data `{name}`")))
            }
        })
        .collect()
}

/// Read back a `.vtu` written by [`write_vtu`] (one inline piece of triangles).
pub fn read_vtu(path: &Path) -> Result<TriangleMesh, VtkError> {
    let vtk = Vtk::import(path).map_err(|e| file_error(path, e))?;
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        return Err(VtkError::Data("not an unstructured grid".into()));
    };
    let piece = pieces
        .into_iter()
        .next()
        .ok_or_else(|| VtkError::Data("no piece".into()))?
        .into_loaded_piece_data(None)
        .map_err(|e| VtkError::Data(e.to_string()))?;
    let xyz = piece
        .points
        .cast_into::<f64>()
        .ok_or_else(|| VtkError::Data("points not numeric".into()))?;
    let points = xyz.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    if piece.cells.types.iter().any(|t| *t != CellType::Triangle) {
        return Err(VtkError::Data("cells other than triangles".into()));
    }
    let (connectivity, _) = piece.cells.cell_verts.into_xml();
    let triangles = connectivity
        .chunks_exact(3)
        .map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
        .collect();
    Ok(TriangleMesh {
        points,
        triangles,
        point_fields: fields(piece.data.point)?,
        cell_fields: fields(piece.data.cell)?,
    })
}
