//! Finite stretching of a square rubber sheet — Oden & Kubitza §6.3, Fig. 9.
//!
//! A square Mooney sheet (C₁ = 1.75, C₂ = 0.15 kg/cm², 0.127 cm thick) is held in rigid grips along
//! two opposite edges and stretched in its plane to twice its length; the total edge force is
//! recorded against the number of elements. Fig. 9's geometry is not in the text: we take fully
//! clamped grips (no lateral slip — with sliding grips the deformation is homogeneous, every CST
//! mesh is exact and there is nothing to converge, whereas the paper reports monotone convergence)
//! and free lateral edges. By symmetry a quarter of the sheet is modelled (centre lines held);
//! element counts are those of the whole sheet.
use crate::material::Mooney;
use crate::mesh::Mesh;
use crate::model::{Dof, Model, Problem};
use crate::scalar::Float;
use crate::scenes::SceneError;
use crate::solve::{load_control, NewtonOptions};

/// Sheet parameters (kg, cm).
#[derive(Debug, Clone)]
pub struct Params {
    /// Side length of the square, cm.
    pub side: f64,
    /// Thickness, cm.
    pub thickness: f64,
    /// Mooney C₁, kg/cm².
    pub c1: f64,
    /// Mooney C₂, kg/cm².
    pub c2: f64,
    /// Final length / initial length.
    pub stretch: f64,
    /// Load steps to the final stretch.
    pub steps: usize,
}

impl Params {
    /// §6.3 with the side chosen as discussed in the module doc.
    pub fn paper(side: f64) -> Self {
        Self {
            side,
            thickness: 0.127,
            c1: 1.75,
            c2: 0.15,
            stretch: 2.0,
            steps: 8,
        }
    }
}

/// Result for one mesh.
#[derive(Debug, Clone, Copy)]
pub struct EdgeForce {
    /// Triangles in the whole sheet.
    pub elements: usize,
    /// Total grip force at the final stretch, kg.
    pub edge_force_kg: f64,
    /// Newton iterations over all load steps.
    pub iterations: usize,
}

/// The quarter sheet as a problem: an n × n mesh of the quarter (8n² triangles in the whole
/// sheet), in-plane, centre lines `x0`/`y0` held normal to themselves, the grip `x1` pulled to
/// the final stretch at λ = 1 and held laterally.
pub fn problem<F: Float>(p: &Params, n: usize) -> Result<Problem<F>, SceneError> {
    problem_on(p, &mesh(p, n)?)
}

/// The quarter sheet's n × n mesh (`Mesh::rectangle`, sets `all`, `x0`, `x1`, `y0`, `y1`).
pub fn mesh<F: Float>(p: &Params, n: usize) -> Result<Mesh<F>, SceneError> {
    let half = F::of(p.side / 2.0);
    Ok(Mesh::<F>::rectangle(half, half, n, n)?)
}

/// The quarter sheet's problem (see [`problem`]) on a mesh with its sets.
pub fn problem_on<F: Float>(p: &Params, mesh: &Mesh<F>) -> Result<Problem<F>, SceneError> {
    let pull = (p.stretch - 1.0) * p.side / 2.0;
    Ok(Model::builder(mesh)
        .membrane(
            "sheet",
            "all",
            Mooney::new(F::of(p.c1), F::of(p.c2))?,
            F::of(p.thickness),
        )
        .fix("all", &[Dof::Z]) // in-plane problem
        .symmetry_plane("x0", [1.0, 0.0, 0.0])
        .symmetry_plane("y0", [0.0, 1.0, 0.0])
        .prescribe("x1", Dof::X, pull) // grip: pulled …
        .fix("x1", &[Dof::Y]) // … and clamped laterally
        .build()?)
}

/// Stretch the sheet with an n × n quarter mesh (8n² triangles in the whole sheet).
pub fn run<F: Float>(p: &Params, n: usize) -> Result<EdgeForce, SceneError> {
    let problem = problem::<F>(p, n)?;
    let loads: Vec<F> = (1..=p.steps)
        .map(|k| F::of(k as f64 / p.steps as f64))
        .collect();
    let path = load_control(&problem, &loads, &NewtonOptions::for_precision::<F>())
        .map_err(SceneError::from)?;
    let last = path.steps.last().expect("at least one step");
    // the quarter's grip carries half the total force
    let edge = problem.reaction("x1", &last.u, last.lambda)?[0] * 2.0;
    Ok(EdgeForce {
        elements: 8 * n * n,
        edge_force_kg: edge,
        iterations: path.steps.iter().map(|s| s.iterations).sum(),
    })
}

/// Uniaxial-tension force of the same strip with free lateral contraction (no grip constraint),
/// the homogeneous lower bound: F = 2h₀W(λ − λ⁻²)(C₁ + C₂/λ).
pub fn uniaxial_force(p: &Params) -> f64 {
    let l = p.stretch;
    2.0 * p.thickness * p.side * (l - 1.0 / (l * l)) * (p.c1 + p.c2 / l)
}
