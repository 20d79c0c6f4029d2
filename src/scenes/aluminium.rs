//! Elasto-plastic behaviour of a metallic membrane — Oden & Kubitza §6.2, Fig. 8.
//!
//! A square 2014-T3 aluminium sheet, 60 cm a side and 0.14 cm thick, all edges fixed, under a
//! uniform follower pressure rising from zero well past first yield. The material is the bilinear
//! law of Fig. 6 (σ_y = 2 514 kg/cm², ε_y = 0.0034, E = 740 000 kg/cm², slope after yield E/20,
//! ν = 0.3) as plane-stress J2 plasticity with isotropic hardening ([`J2Plastic`], §4.3), and for
//! comparison the same sheet elastic (plane-stress Hooke on the Green–Lagrange strain, Eq. 56).
//!
//! A quarter of the sheet is modelled by symmetry (x = 0: u_x = 0; y = 0: u_y = 0) with CST
//! triangles (`TriMesh::rectangle`, n × n cells, 2n² triangles; element counts are those of the
//! whole sheet, 8n²). The sheet starts flat, with no transverse stiffness, through the damped first
//! Newton solve. The path is a time integration (`solve::integrate`, full Newton) in which time is
//! the pressure in kg/cm² (λ = t, the model's reference pressure is 1 kg/cm²), so the plastic
//! history is committed at every converged load step and never by a failed one.
use crate::material::{ConstitutiveLaw, J2Plastic, LinearElastic};
use crate::membrane::Tri3;
use crate::mesh::Mesh;
use crate::model::{Dof, Model, Problem};
use crate::scalar::Float;
use crate::scenes::SceneError;
use crate::solve::{
    integrate, newton, LinearSolver, LoadHistory, NewtonOptions, Scheme, TimeOptions,
};
use nalgebra::SVector;

/// The sheet (kg, cm).
#[derive(Debug, Clone)]
pub struct Params {
    /// Side of the square, cm.
    pub side: f64,
    /// Thickness, cm.
    pub thickness: f64,
    /// Young's modulus, kg/cm².
    pub young: f64,
    /// Poisson's ratio.
    pub nu: f64,
    /// Yield stress, kg/cm².
    pub yield_stress: f64,
    /// Slope of the stress–strain line after yield, kg/cm².
    pub tangent: f64,
    /// Load steps per decade of pressure (the time grid of the integration).
    pub steps_per_decade: f64,
    /// First pressure step, kg/cm².
    pub first_step: f64,
}

impl Params {
    /// §6.2: 2014-T3, E = σ_y/ε_y = 740 000 kg/cm², E_t = E/20, ν = 0.3.
    pub fn paper() -> Self {
        let young = 740_000.0;
        Self {
            side: 60.0,
            thickness: 0.14,
            young,
            nu: 0.3,
            yield_stress: 2514.0,
            tangent: young / 20.0,
            steps_per_decade: 12.0,
            first_step: 0.02,
        }
    }

    /// The elasto-plastic law.
    pub fn plastic<F: Float>(&self) -> Result<J2Plastic<F>, SceneError> {
        J2Plastic::new(
            F::of(self.young),
            F::of(self.nu),
            F::of(self.yield_stress),
            F::of(self.tangent),
        )
        .map_err(|e| SceneError::Material(e.into()))
    }

    /// The elastic law (membrane Hooke: shear factor 1).
    pub fn elastic<F: Float>(&self) -> Result<LinearElastic<F>, SceneError> {
        Ok(LinearElastic::with_shear_factor(
            F::of(self.young),
            F::of(self.nu),
            F::one(),
        )?)
    }

    /// The Föppl scale w₀ / (a (pa/Eh)^{1/3}) is the membrane coefficient: a (pa/Eh)^{1/3}, a the
    /// half side, at pressure p.
    pub fn deflection_scale(&self, pressure: f64) -> f64 {
        let a = self.side / 2.0;
        a * (pressure * a / (self.young * self.thickness)).cbrt()
    }
}

/// How the pressure acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Load {
    /// Normal to the deformed sheet, on its current area (Eq. 9).
    Follower,
    /// The reference nodal forces, fixed (no load stiffness).
    Dead,
}

/// The quarter sheet on the model builder: n × n cells of `Mesh::rectangle`, the far edges
/// `x1`, `y1` clamped, the symmetry planes `x0`, `y0`, and a pressure of 1 kg/cm² at λ = 1 on
/// every triangle, follower or dead (the reference load, [`crate::model::ModelBuilder::dead_pressure`]).
pub fn problem<F: Float, L>(
    p: &Params,
    n: usize,
    law: L,
    load: Load,
) -> Result<(Problem<F>, usize), SceneError>
where
    L: ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
    L::State: 'static,
{
    let mesh = quarter_mesh::<F>(p, n)?;
    let sheet = Model::builder(&mesh)
        .membrane("sheet", "all", law, F::of(p.thickness))
        .fix("x1", &[Dof::X, Dof::Y, Dof::Z])
        .fix("y1", &[Dof::X, Dof::Y, Dof::Z])
        .symmetry_plane("x0", [1.0, 0.0, 0.0])
        .symmetry_plane("y0", [0.0, 1.0, 0.0]);
    let problem = match load {
        Load::Follower => sheet.follower_pressure("all", 1.0),
        Load::Dead => sheet.dead_pressure("all", 1.0),
    }
    .build()?;
    let centre = problem
        .equation(mesh.node_set("centre")?[0], Dof::Z)
        .expect("centre deflection is free");
    Ok((problem, centre))
}

/// The quarter sheet's mesh: n × n cells of `Mesh::rectangle` over [0, a]², a the half side,
/// with the sets of the rectangle and `centre` (the node at the sheet's centre).
fn quarter_mesh<F: Float>(p: &Params, n: usize) -> Result<Mesh<F>, SceneError> {
    let half = F::of(p.side / 2.0);
    let mut mesh = Mesh::<F>::rectangle(half, half, n, n)?;
    let tol = mesh.tolerance();
    mesh.select_nodes("centre", |x| x.x.abs() <= tol && x.y.abs() <= tol)?;
    Ok(mesh)
}

/// A pressure–centre-deflection path.
#[derive(Debug, Clone)]
pub struct DeflectionPath {
    /// Triangles in the whole sheet.
    pub elements: usize,
    /// (pressure kg/cm², centre deflection cm) at every converged step, from (0, 0).
    pub points: Vec<(f64, f64)>,
    /// Newton iterations over the path.
    pub iterations: usize,
    /// Quadrature points (triangles of the quarter) that have yielded at the end.
    pub yielded: usize,
}

impl DeflectionPath {
    /// Centre deflection at pressure `p` (linear interpolation; None outside the path).
    pub fn deflection_at(&self, p: f64) -> Option<f64> {
        self.points.windows(2).find_map(|w| {
            let ((p0, w0), (p1, w1)) = (w[0], w[1]);
            (p >= p0 && p <= p1 && p1 > p0).then(|| w0 + (w1 - w0) * (p - p0) / (p1 - p0))
        })
    }
}

/// The path to pressure `p_end` of a law on an n × n quarter mesh, follower or dead.
pub fn path<F: Float, L>(
    p: &Params,
    n: usize,
    law: L,
    p_end: f64,
    load: Load,
) -> Result<(DeflectionPath, Vec<L::State>), SceneError>
where
    L: ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
    L::State: std::fmt::Debug + 'static,
{
    let virgin = law.initial_state();
    let (problem, centre) = problem(p, n, law, load)?;
    let history = LoadHistory::new(vec![(0.0, 0.0), (p_end, p_end)]).map_err(SceneError::from)?;
    let mut opts = TimeOptions::<F>::new(Scheme::Newton, p_end);
    opts.first_step = p.first_step.min(p_end);
    opts.steps_per_decade = p.steps_per_decade;
    opts.max_increment = f64::INFINITY;
    let run = integrate(&problem, &history, &opts).map_err(|e| SceneError::Path(e.to_string()))?;
    let points = run
        .points
        .iter()
        .map(|q| (q.lambda, q.u[centre].as_f64()))
        .collect();
    let states: Vec<L::State> = problem
        .states::<L::State>(&run.history, 0)
        .ok_or_else(|| SceneError::Path("the history holds no states of the sheet's law".into()))?
        .to_vec();
    let yielded = states.iter().filter(|s| **s != virgin).count();
    Ok((
        DeflectionPath {
            elements: 8 * n * n,
            points,
            iterations: run.points.iter().map(|q| q.iterations).sum(),
            yielded,
        },
        states,
    ))
}

/// The first yield of the elastic sheet.
#[derive(Debug, Clone, Copy)]
pub struct FirstYield {
    /// Triangles in the whole sheet.
    pub elements: usize,
    /// Pressure at which the largest von Mises stress first reaches σ_y, kg/cm².
    pub pressure: f64,
    /// Centre deflection there, cm.
    pub deflection: f64,
    /// Centroid (x, y) of the triangle that yields first, cm from the centre of the sheet.
    pub location: (f64, f64),
    /// σ_vM / σ_y of the triangle at the centre at that pressure.
    pub centre_ratio: f64,
}

/// The elastic sheet's triangles (as the builder makes them from the mesh) and its law: what
/// the von Mises stress of every triangle needs beside the problem's displacements.
struct Triangles<F: Float> {
    elements: Vec<(Tri3<F>, [usize; 9])>,
    law: LinearElastic<F>,
}

impl<F: Float> Triangles<F> {
    fn new(mesh: &Mesh<F>, thickness: F, law: LinearElastic<F>) -> Result<Self, SceneError> {
        let elements = mesh
            .triangles
            .iter()
            .enumerate()
            .map(|(cell, t)| {
                let e = Tri3::new(t.map(|n| mesh.nodes[n]), thickness)
                    .map_err(|err| SceneError::Tri(cell, err))?;
                Ok((e, std::array::from_fn(|i| 3 * t[i / 3] + i % 3)))
            })
            .collect::<Result<_, SceneError>>()?;
        Ok(Self { elements, law })
    }
}

/// Von Mises stress of the 2nd Piola–Kirchhoff stress and the centroid of every triangle.
fn von_mises<F: Float>(
    problem: &Problem<F>,
    cells: &Triangles<F>,
    u: &[F],
    lambda: F,
) -> Vec<(f64, (f64, f64))> {
    let x_ref = problem.reference();
    let full = problem.full_displacement(u, lambda);
    cells
        .elements
        .iter()
        .map(|(e, conn)| {
            let xr = SVector::<F, 9>::from_fn(|i, _| x_ref[conn[i]]);
            let ue = SVector::<F, 9>::from_fn(|i, _| full[conn[i]]);
            let eps = e.strain(&xr, &ue);
            let s = cells.law.response(&eps, &(), F::zero()).1;
            let st = [s[0], s[1], s[2] * F::HALF];
            let vm = J2Plastic::<F>::von_mises(&st).as_f64();
            let cx = (xr[0] + xr[3] + xr[6]).as_f64() / 3.0;
            let cy = (xr[1] + xr[4] + xr[7]).as_f64() / 3.0;
            (vm, (cx, cy))
        })
        .collect()
}

/// First yield of the elastic sheet on an n × n quarter mesh: the elastic path, the bracket in
/// which max σ_vM crosses σ_y, then secant iterations on the pressure (Newton at fixed pressure)
/// to |max σ_vM/σ_y − 1| < 1e-9.
pub fn first_yield<F: Float>(p: &Params, n: usize, p_max: f64) -> Result<FirstYield, SceneError> {
    let law = p.elastic::<F>()?;
    let (problem, centre) = problem(p, n, law, Load::Follower)?;
    let cells = Triangles::new(&quarter_mesh(p, n)?, F::of(p.thickness), law)?;
    let history = LoadHistory::new(vec![(0.0, 0.0), (p_max, p_max)]).map_err(SceneError::from)?;
    let sy = p.yield_stress;
    let stop = |q: &crate::solve::TimePoint<F>| {
        von_mises(&problem, &cells, &q.u, F::of(q.lambda))
            .iter()
            .any(|v| v.0 >= sy)
    };
    let mut opts = TimeOptions::<F>::new(Scheme::Newton, p_max);
    opts.first_step = p.first_step.min(p_max);
    opts.steps_per_decade = p.steps_per_decade;
    opts.max_increment = f64::INFINITY;
    opts.stop = Some(&stop);
    let run = integrate(&problem, &history, &opts).map_err(SceneError::from)?;
    let k = run.points.len() - 1;
    if k < 2 || !stop(&run.points[k]) {
        return Err(SceneError::Path(format!(
            "no yield up to {p_max} kg/cm² on the {n}×{n} quarter mesh"
        )));
    }
    let peak = |u: &[F], l: f64| {
        von_mises(&problem, &cells, u, F::of(l))
            .into_iter()
            .fold((0.0, (0.0, 0.0)), |a, b| if b.0 > a.0 { b } else { a })
    };
    let (mut l0, mut l1) = (run.points[k - 1].lambda, run.points[k].lambda);
    let mut u = run.points[k].u.clone();
    let (mut g0, mut g1) = (
        peak(&run.points[k - 1].u, l0).0 / sy - 1.0,
        peak(&u, l1).0 / sy - 1.0,
    );
    let mut lin = LinearSolver::new();
    let opts_n = NewtonOptions {
        tolerance: 1e-11,
        ..NewtonOptions::for_precision::<F>()
    };
    for _ in 0..30 {
        if g1.abs() < 1e-9 {
            break;
        }
        let l2 = l1 - g1 * (l1 - l0) / (g1 - g0);
        let r =
            newton(&problem, &mut lin, u.clone(), F::of(l2), &opts_n).map_err(SceneError::from)?;
        u = r.u;
        (l0, g0) = (l1, g1);
        l1 = l2;
        g1 = peak(&u, l1).0 / sy - 1.0;
    }
    let (_, location) = peak(&u, l1);
    let vm = von_mises(&problem, &cells, &u, F::of(l1));
    let at_centre = vm
        .iter()
        .fold((f64::INFINITY, 0.0), |a, &(s, (x, y))| {
            let r = x * x + y * y;
            if r < a.0 {
                (r, s)
            } else {
                a
            }
        })
        .1;
    Ok(FirstYield {
        elements: 8 * n * n,
        pressure: l1,
        deflection: u[centre].as_f64(),
        location,
        centre_ratio: at_centre / sy,
    })
}
