//! The scale problem of issue 9: a square Mooney membrane (10 × 10 cm, 0.02 cm thick) on an
//! n × n grid of cells, each cut into two triangles, its edges clamped after a 5 % biaxial
//! pre-stretch, under a follower pressure of 2·10⁻⁴ kg/cm². The interior starts flat and
//! unstressed (no transverse stiffness), so the first Newton steps are damped (`solve::newton`);
//! 3(n − 1)² unknowns.
use crate::material::Mooney;
use crate::membrane::Tri3;
use crate::mesh::{check_rectangle, MeshError, TriMesh};
use crate::model::Model;
use crate::scalar::Float;

/// Membrane parameters (kg, cm).
#[derive(Debug, Clone)]
pub struct Params {
    /// Side of the square, cm.
    pub side: f64,
    /// Thickness, cm.
    pub thickness: f64,
    /// Mooney C₁, kg/cm².
    pub c1: f64,
    /// Mooney C₂, kg/cm².
    pub c2: f64,
    /// Biaxial pre-stretch of the clamped edges (0.05 = 5 %).
    pub prestretch: f64,
    /// Follower pressure, kg/cm².
    pub pressure: f64,
}

impl Params {
    /// The membrane of issue 9, in the Hart-Smith & Crisp rubber of §6.4.
    pub fn issue9() -> Self {
        Self {
            side: 10.0,
            thickness: 0.02,
            c1: 1.75,
            c2: 1.75 / 9.5,
            prestretch: 0.05,
            pressure: 2e-4,
        }
    }
}

/// Why the scale model cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum ScaleError {
    /// The mesh request is bad or would not fit in memory.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// Bad material constants.
    #[error(transparent)]
    Material(#[from] crate::material::MaterialError),
    /// A triangle could not be built.
    #[error("triangle {0}: {1}")]
    Tri(usize, crate::membrane::Tri3Error),
    /// The solve or the report failed (the message carries the numbers).
    #[error("{0}")]
    Solve(String),
}

/// Free unknowns of an n × n membrane.
pub fn free_dofs(cells: usize) -> usize {
    3 * cells.saturating_sub(1).pow(2)
}

/// Cells per side whose membrane has at least `dofs` unknowns.
pub fn cells_for_dofs(dofs: usize) -> usize {
    ((dofs as f64 / 3.0).sqrt().ceil() as usize) + 1
}

/// Measured peak memory of a whole Newton solve, with headroom, per cell (bytes): the bound the
/// size check uses before anything is allocated.
pub const SOLVE_BYTES_PER_CELL: u64 = 8 * 1024;

/// The mesh and the model of an n × n membrane. The request is checked before anything is
/// allocated: zero cells, bad sizes, and a solve that would not fit in the available memory
/// (at [`SOLVE_BYTES_PER_CELL`]) are typed errors.
#[allow(clippy::type_complexity)]
pub fn build<F: Float>(
    p: &Params,
    cells: usize,
) -> Result<(TriMesh<F>, Model<F, Tri3<F>, Mooney<F>, 9>), ScaleError> {
    check_rectangle(p.side, p.side, cells, cells, SOLVE_BYTES_PER_CELL)?;
    for (name, value) in [
        ("thickness", p.thickness),
        ("pressure", p.pressure),
        ("prestretch", p.prestretch),
    ] {
        if !value.is_finite() {
            return Err(MeshError::BadSize { name, value }.into());
        }
    }
    let material = Mooney::new(F::of(p.c1), F::of(p.c2))?;
    let mesh = TriMesh::<F>::rectangle(F::of(p.side), F::of(p.side), cells, cells)?;
    let (elements, connectivity) = mesh
        .elements(F::of(p.thickness))
        .map_err(|(e, err)| ScaleError::Tri(e, err))?;
    let tol = 1e-9 * p.side;
    let c = p.side / 2.0;
    let mut constraints = Vec::new();
    for (i, x) in mesh.nodes.iter().enumerate() {
        let (xx, yy) = (x.x.as_f64(), x.y.as_f64());
        let edge = xx <= tol || yy <= tol || xx >= p.side - tol || yy >= p.side - tol;
        if edge {
            constraints.push((3 * i, F::of(p.prestretch * (xx - c))));
            constraints.push((3 * i + 1, F::of(p.prestretch * (yy - c))));
            constraints.push((3 * i + 2, F::zero()));
        }
    }
    let model = Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material,
        pressure: F::of(p.pressure),
        constraints,
    };
    Ok((mesh, model))
}
