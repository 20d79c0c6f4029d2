//! Two balloons joined by a tube, one isothermal gas between them, inflated by pumping (issue 20,
//! item 6): a bifurcation the path must find.
//!
//! Each balloon is the balloon of [`balloon`] as a whole meridian from pole to pole (both poles
//! on the axis, the equator held in z against the rigid motion), the second 3R above the first;
//! one chamber holds both ([`crate::gas::Chamber`] over several chains). Pumped in along the
//! symmetric path, both stretch alike; past the pressure maximum exchanging volume between them
//! costs energy no longer, the tangent gains a negative eigenvalue with no limit point in the
//! amount. Plain continuation converges on those unstable states all the same. Here the change
//! of inertia is located by bisection in the amount, the tangent's eigenvector there (the one of
//! least |eigenvalue|: one balloon grows as the other shrinks) gives the direction of the other
//! branch, and [`combination_control_from`] traces it by its amplitude along that eigenvector.
//! The closed forms are [`crate::exact::sealed_balloon`]'s: bifurcation at λ_max, the asymmetric
//! states at equal pressures on either side of it.
use crate::dynamics::{dense_modes_with, EigenOptions};
use crate::gas::Response;
use crate::material::Mooney;
use crate::mesh::{CellKind, Mesh};
use crate::model::{Dof, Model};
use crate::scenes::{balloon, SceneError};
use crate::solve::{combination_control_from, load_control_from, Equilibrium, NewtonOptions, Step};
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::Vector3;

/// The twin balloons' constants.
#[derive(Debug, Clone)]
pub struct Params {
    /// Each balloon (geometry, Mooney constants; `elements` frusta per half meridian).
    pub balloon: balloon::Params,
    /// Ambient absolute pressure, kg/cm².
    pub ambient: f64,
    /// The symmetric path's end, V_air/(2V₀).
    pub max_ratio: f64,
    /// Amount steps of the symmetric path (geometric).
    pub steps: usize,
    /// Trace the asymmetric branch until the larger balloon's stretch reaches this.
    pub branch_stretch: f64,
    /// Steps of the asymmetric branch, in the larger stretch (about).
    pub branch_steps: usize,
}

impl Params {
    /// The balloon of the issue, 32 frusta per half meridian, pumped to V_air/(2V₀) = 12.
    pub fn standard() -> Self {
        Self {
            balloon: balloon::Params::standard(),
            ambient: 1.0332,
            max_ratio: 12.0,
            steps: 40,
            branch_stretch: 3.0,
            branch_steps: 40,
        }
    }
}

/// One state of either branch.
#[derive(Debug, Clone, Copy)]
pub struct TwinState {
    /// Free-air volume of the gas over the pair's reference volume, V_air/(2V₀).
    pub v_air_ratio: f64,
    /// Equatorial stretch of the first balloon.
    pub stretch_1: f64,
    /// Equatorial stretch of the second.
    pub stretch_2: f64,
    /// Gauge pressure, kg/cm².
    pub pressure: f64,
    /// Negative eigenvalues of the tangent with the gas (bordered, corrected).
    pub negative_eigenvalues: Option<usize>,
}

/// Both branches and the located bifurcation.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The symmetric path by plain continuation in the amount, through the bifurcation.
    pub symmetric: Vec<TwinState>,
    /// The last stable symmetric state, the bifurcation located to 1e-9 in the amount.
    pub bifurcation: TwinState,
    /// The asymmetric branch from the bifurcation, the second balloon the larger.
    pub asymmetric: Vec<TwinState>,
    /// What stopped the asymmetric branch before `branch_stretch`, if anything.
    pub branch_stop: Option<String>,
    /// Unknowns of the sealed problem.
    pub unknowns: usize,
    /// Newton iterations of the symmetric path, and of the bisection and the branch.
    pub iterations: (usize, usize),
    /// Wall time of the symmetric path, and of the bisection and the branch, ms.
    pub wall_ms: (f64, f64),
}

/// Two whole meridians, the second `lift` above the first: cell set `all`, node sets `axis`
/// (the four poles), `equator_1`, `equator_2`.
fn twin_mesh(p: &balloon::Params, lift: f64) -> Result<Mesh<f64>, SceneError> {
    let n = 2 * p.elements;
    let mut nodes = Vec::with_capacity(2 * (n + 1));
    for z0 in [0.0, lift] {
        for i in 0..=n {
            let th = std::f64::consts::PI * i as f64 / n as f64;
            nodes.push(Vector3::new(
                p.radius * th.sin(),
                z0 + p.radius * th.cos(),
                0.0,
            ));
        }
    }
    let mut mesh = Mesh::new(nodes);
    for k in 0..2 {
        let o = k * (n + 1);
        mesh.segments.extend((0..n).map(|i| [o + i, o + i + 1]));
    }
    mesh.add_cell_set("all", CellKind::Segment, (0..2 * n).collect())?;
    mesh.add_node_set("axis", vec![0, n, n + 1, 2 * n + 1])?;
    mesh.add_node_set("equator_1", vec![n / 2])?;
    mesh.add_node_set("equator_2", vec![n + 1 + n / 2])?;
    Ok(mesh)
}

/// Trace both branches.
pub fn run(p: &Params) -> Result<Outcome, SceneError> {
    let b = &p.balloon;
    let mesh = twin_mesh(b, 3.0 * b.radius)?;
    let problem = Model::builder(&mesh)
        .membrane("skin", "all", Mooney::new(b.c1, b.c2)?, b.thickness)
        .fix("axis", &[Dof::R])
        .fix("equator_1", &[Dof::Z])
        .fix("equator_2", &[Dof::Z])
        .build()?;
    let equator = |set: &str| -> Result<usize, SceneError> {
        let node = mesh.node_set(set)?[0];
        problem
            .equation(node, Dof::R)
            .ok_or_else(|| SceneError::Path(format!("{set}: radius not free")))
    };
    let (e1, e2) = (equator("equator_1")?, equator("equator_2")?);
    let sealed = super::gas_balloon::pumped(problem, p.ambient, p.max_ratio)?;
    let n = sealed.problem().n();
    let state = |s: &Step<f64>| TwinState {
        v_air_ratio: s.lambda * p.max_ratio,
        stretch_1: 1.0 + s.u[e1] / b.radius,
        stretch_2: 1.0 + s.u[e2] / b.radius,
        pressure: sealed.pressure(0, &s.u),
        negative_eigenvalues: s.negative_eigenvalues,
    };
    let opts = NewtonOptions::for_precision::<f64>();
    // the symmetric path: plain continuation in the amount
    let start = 1.0 / p.max_ratio;
    let factors: Vec<f64> = (0..=p.steps)
        .map(|k| p.max_ratio.powf(k as f64 / p.steps as f64) / p.max_ratio)
        .collect();
    let clock = std::time::Instant::now();
    let path = load_control_from(&sealed, sealed.rest_state(start), start, &factors, &opts)?;
    let symmetric: Vec<TwinState> = path.steps.iter().map(state).collect();
    let symmetric_ms = clock.elapsed().as_secs_f64() * 1e3;
    let symmetric_iterations = path.steps.iter().map(|s| s.iterations).sum();
    let clock = std::time::Instant::now();
    let mut branch_iterations = 0;
    // the change of inertia, bisected in the amount from the last stable state
    let k = path
        .steps
        .iter()
        .position(|s| s.negative_eigenvalues.is_some_and(|m| m > 0))
        .ok_or_else(|| SceneError::Path("the symmetric path never lost stability".into()))?;
    if k == 0 {
        return Err(SceneError::Path("unstable at the start".into()));
    }
    let (mut stable, mut hi) = (path.steps[k - 1].clone(), path.steps[k].lambda);
    while hi - stable.lambda > 1e-9 * hi {
        let mid = 0.5 * (stable.lambda + hi);
        let at = load_control_from(&sealed, stable.u.clone(), stable.lambda, &[mid], &opts)?;
        let s = at.steps.last().expect("one step").clone();
        branch_iterations += s.iterations;
        if s.negative_eigenvalues == Some(0) {
            stable = s;
        } else {
            hi = mid;
        }
    }
    let bifurcation = state(&stable);
    // its direction: the eigenvector of least |eigenvalue| of the structure's tangent with the gas
    let (kt, terms) = sealed.vibration(&stable.u, stable.lambda, Response::Law)?;
    let identity = SparseColMat::try_new_from_triplets(
        n,
        n,
        &(0..n).map(|i| Triplet::new(i, i, 1.0)).collect::<Vec<_>>(),
    )
    .expect("diagonal");
    let all = EigenOptions {
        dense_limit: n,
        ..EigenOptions::new(1)
    };
    let spec = dense_modes_with(&kt, &terms, &identity, &all)?;
    let mut phi = spec.modes[0].shape.clone();
    if phi[e2] < 0.0 {
        phi.iter_mut().for_each(|v| *v = -*v);
    }
    let mut weights = phi.clone();
    weights.push(0.0);
    // steps in the amplitude along φ of about (branch_stretch − λ_c)/branch_steps in stretch
    let dt =
        (p.branch_stretch - bifurcation.stretch_2) * b.radius / (p.branch_steps as f64 * phi[e2]);
    let amplitude = |u: &[f64]| weights.iter().zip(u).map(|(a, b)| a * b).sum::<f64>();
    let mut u = stable.u.clone();
    u.iter_mut().zip(&weights).for_each(|(x, w)| *x += dt * w);
    let mut lambda = stable.lambda;
    let mut asymmetric = Vec::new();
    let mut branch_stop = None;
    for i in 1..=4 * p.branch_steps {
        let target = amplitude(&stable.u) + dt * i as f64;
        match combination_control_from(&sealed, u.clone(), lambda, &weights, &[target], &opts) {
            Ok(path) => {
                let s = path.steps.last().expect("one step");
                branch_iterations += s.iterations;
                u = s.u.clone();
                lambda = s.lambda;
                let t = state(s);
                asymmetric.push(t);
                if t.stretch_2 >= p.branch_stretch {
                    break;
                }
            }
            Err(e) => {
                branch_stop = Some(e.source.to_string());
                break;
            }
        }
    }
    Ok(Outcome {
        symmetric,
        bifurcation,
        asymmetric,
        branch_stop,
        unknowns: n + 1,
        iterations: (symmetric_iterations, branch_iterations),
        wall_ms: (symmetric_ms, clock.elapsed().as_secs_f64() * 1e3),
    })
}
