//! The scale problem of issue 9: a square Mooney membrane (10 × 10 cm, 0.02 cm thick) on an
//! n × n grid of cells, each cut into two triangles, its edges clamped after a 5 % biaxial
//! pre-stretch, under a follower pressure of 2·10⁻⁴ kg/cm². The interior starts flat and
//! unstressed (no transverse stiffness), so the first Newton steps are damped (`solve::newton`);
//! 3(n − 1)² unknowns.
use crate::material::Mooney;
use crate::membrane::mesh::{check_rectangle, MeshError};
use crate::membrane::pressure::triangle_load_and_stiffness;
use crate::membrane::Tri3;
use crate::mesh::Mesh;
use crate::model::{Dof, Model, Problem};
use crate::scalar::Float;
use crate::solve::linear::{Factorization, LinearSolver, Ordering, Subdomains};
use crate::solve::{newton, Equilibrium, NewtonOptions};
use nalgebra::SVector;
use rayon::prelude::*;
use std::time::Instant;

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
    /// The mesh's sets could not be named.
    #[error(transparent)]
    Sets(#[from] crate::mesh::MeshError),
    /// The model could not be built on the mesh.
    #[error(transparent)]
    Build(#[from] crate::model::BuildError),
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

/// The mesh and the problem of an n × n membrane: `Mesh::rectangle` with its whole boundary
/// named `edge`, every edge node prescribed to the pre-stretch ū = e (X − c, Y − c, 0) about the
/// centre c, the follower pressure on every triangle (none at pressure 0). The request is checked before anything is
/// allocated: zero cells, bad sizes, and a solve that would not fit in the available memory (at
/// [`SOLVE_BYTES_PER_CELL`]) are typed errors.
pub fn build<F: Float>(p: &Params, cells: usize) -> Result<(Mesh<F>, Problem<F>), ScaleError> {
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
    let mut mesh = Mesh::<F>::rectangle(F::of(p.side), F::of(p.side), cells, cells)?;
    mesh.select_boundary_edges("edge", |_| true)?;
    let (c, e) = (p.side / 2.0, p.prestretch);
    let mut builder = Model::builder(&mesh)
        .membrane("membrane", "all", material, F::of(p.thickness))
        .prescribe_with("edge", Dof::X, move |x| e * (x.x - c))
        .prescribe_with("edge", Dof::Y, move |x| e * (x.y - c))
        .fix("edge", &[Dof::Z]);
    // no pressure at all: the structure under a sealed gas, whose chamber brings its own
    if p.pressure != 0.0 {
        builder = builder.follower_pressure("all", p.pressure);
    }
    let problem = builder.build()?;
    Ok((mesh, problem))
}

// ---- the scale study: Newton from the flat start, one iteration timed at the converged state ----

/// One size of the study: timings at the converged state (best of a few repeats), seconds.
#[derive(Debug, Clone)]
pub struct ScalePoint {
    /// Cells per side.
    pub cells: usize,
    /// Triangles.
    pub elements: usize,
    /// Free unknowns.
    pub dofs: usize,
    /// Stored non-zeros of the tangent.
    pub nnz: usize,
    /// Stored entries of the L D Lᵀ factor.
    pub factor_nnz: usize,
    /// The fill-reducing ordering the factorisations used ([`Ordering::Auto`] resolved).
    pub ordering: Ordering,
    /// The timed factorisation: L D Lᵀ of the whole matrix, or by the two parts below the top
    /// separator ([`Subdomains`]).
    pub factorization: Factorization,
    /// Newton iterations from the flat start to convergence.
    pub iterations: usize,
    /// Wall time of building the mesh and the problem (sets, supports, pattern).
    pub build_s: f64,
    /// Wall time of the whole Newton solve (symbolic analysis, line searches and damped
    /// retries included).
    pub newton_s: f64,
    /// Symbolic analysis (ordering and elimination tree), once per pattern.
    pub analyse_s: f64,
    /// Residual, tangent and load: one evaluation.
    pub evaluate_s: f64,
    /// Residual alone.
    pub residual_s: f64,
    /// The element kernels alone (internal force and stiffness, pressure load and stiffness),
    /// parallel, no assembly.
    pub kernels_s: f64,
    /// Numeric L D Lᵀ factorisation.
    pub factor_s: f64,
    /// One solve (with its backward-error check).
    pub solve_s: f64,
    /// The timed solve's relative linear residual |K x + R|∞ / |R|∞.
    pub linear_residual: f64,
    /// Peak resident memory of the size's solve, MB.
    pub peak_memory_mb: f64,
}

impl ScalePoint {
    /// Evaluate + factor + solve.
    pub fn iteration_s(&self) -> f64 {
        self.evaluate_s + self.factor_s + self.solve_s
    }

    /// What a user waits for: from nothing to the converged state (build, then Newton from
    /// the unstressed start with its pattern analysis and ordering).
    pub fn time_to_solution_s(&self) -> f64 {
        self.build_s + self.newton_s
    }
}

/// One ordering's cost on the converged tangent of one size ([`compare_orderings`]).
#[derive(Debug, Clone)]
pub struct OrderingPoint {
    pub elements: usize,
    pub dofs: usize,
    pub ordering: Ordering,
    /// Stored entries of L.
    pub factor_nnz: usize,
    /// Symbolic analysis (the ordering included), s.
    pub analyse_s: f64,
    /// Numeric factorisation (of the whole matrix), s; None where it was skipped as too large.
    pub factor_s: Option<f64>,
}

/// Peak resident memory of this process since the last [`reset_peak_memory`], MB (VmHWM).
pub fn peak_memory_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Reset the peak-memory mark to the current resident size (Linux `clear_refs` 5).
pub fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

fn best<T>(repeats: usize, mut f: impl FnMut() -> T) -> (T, f64) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..repeats.max(1) {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(r);
    }
    (out.expect("ran at least once"), best)
}

fn solve_error(e: impl std::fmt::Display) -> ScaleError {
    ScaleError::Solve(e.to_string())
}

/// The element kernels of the membrane at displacements `full` (all dofs) without any
/// assembly, in parallel: the floor that assembly is compared with.
fn kernels_only(p: &Params, model: &Model<f64, Tri3<f64>, Mooney<f64>, 9>, full: &[f64]) -> f64 {
    let (material, x_ref) = (&model.material, &model.x_ref);
    model
        .elements
        .par_iter()
        .zip(&model.connectivity)
        .with_min_len(256)
        .map(|(e, conn)| {
            let x_ref = SVector::<f64, 9>::from_fn(|i, _| x_ref[conn[i]]);
            let u = SVector::<f64, 9>::from_fn(|i, _| full[conn[i]]);
            let x = x_ref + u;
            let (w, f, k) = e.force_and_stiffness(material, &x_ref, &u).unwrap_or((
                0.0,
                SVector::zeros(),
                nalgebra::SMatrix::zeros(),
            ));
            let (q, l) = triangle_load_and_stiffness(p.pressure, &x);
            w + f[0] + k[(0, 0)] + q[0] + l[(0, 1)]
        })
        .sum()
}

/// Solve the n × n membrane and time one iteration at the converged state. Returns the point
/// and the converged displacements. `progress` gets a message per stage.
pub fn measure(
    p: &Params,
    cells: usize,
    ordering: Ordering,
    subdomains: Subdomains,
    repeats: usize,
    progress: &mut dyn FnMut(String),
) -> Result<(ScalePoint, Vec<f64>), ScaleError> {
    reset_peak_memory();
    let t = Instant::now();
    let (mesh, problem) = build::<f64>(p, cells)?;
    let build_s = t.elapsed().as_secs_f64();
    let n = problem.n();
    progress(format!("{n} dofs: Newton"));
    let mut lin = LinearSolver::with_ordering(ordering).with_subdomains(subdomains);
    let t = Instant::now();
    let rep = newton(
        &problem,
        &mut lin,
        vec![0.0; n],
        1.0,
        &NewtonOptions::for_precision::<f64>(),
    )
    .map_err(solve_error)?;
    let newton_s = t.elapsed().as_secs_f64();
    let u = rep.u;
    let iterations = rep.iterations;
    drop(rep.evaluation);
    progress(format!("{n} dofs: timing"));
    let (ev, evaluate_s) = best(repeats, || problem.evaluate(&u, 1.0));
    let ev = ev.map_err(solve_error)?;
    let membrane = problem.parts()[0];
    let (_, residual_s) = best(repeats, || {
        membrane.residual(&u, 1.0).map(|r| r.residual[0])
    });
    let full = problem.full_displacement(&u, 1.0);
    // the problem's own triangles: its one part is a membrane of Tri3 in Mooney
    let model = membrane
        .model()
        .and_then(|m| m.downcast_ref::<Model<f64, Tri3<f64>, Mooney<f64>, 9>>())
        .ok_or_else(|| ScaleError::Solve("the scale model is one Mooney membrane".into()))?;
    let (_, kernels_s) = best(repeats, || kernels_only(p, model, &full));
    let mut fresh = LinearSolver::with_ordering(ordering).with_subdomains(subdomains);
    let (info, analyse_s) = best(1, || fresh.analyse(ev.tangent.as_ref()));
    let info = info.map_err(solve_error)?;
    drop(fresh);
    let sym = ev.is_symmetric();
    let minus_r: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
    let mut factor_s = f64::INFINITY;
    let mut solve_s = f64::INFINITY;
    let mut linear_residual = 0.0f64;
    let mut factorization = Factorization::Ldlt;
    for _ in 0..repeats.clamp(1, 2) {
        let t = Instant::now();
        let f = lin
            .factor_bordered(ev.tangent.as_ref(), sym, ev.bordered)
            .map_err(solve_error)?;
        factor_s = factor_s.min(t.elapsed().as_secs_f64());
        factorization = f.kind();
        let (x, s) = best(repeats, || f.solve(&minus_r));
        x.map_err(solve_error)?;
        solve_s = solve_s.min(s);
        // what the solve's own check found (no second product)
        let check = f.last_check().map_or(f64::NAN, |c| c.residual);
        linear_residual = linear_residual.max(check);
    }
    let point = ScalePoint {
        cells,
        elements: mesh.triangles.len(),
        dofs: n,
        nnz: ev.tangent.as_ref().row_idx().len(),
        factor_nnz: info.factor_nnz,
        ordering: ordering.for_size(n),
        factorization,
        iterations,
        build_s,
        newton_s,
        analyse_s,
        evaluate_s,
        residual_s,
        kernels_s,
        factor_s,
        solve_s,
        linear_residual,
        peak_memory_mb: peak_memory_mb().unwrap_or(f64::NAN),
    };
    Ok((point, u))
}

/// Symbolic analysis and numeric factorisation of the converged tangent of an n × n membrane
/// under each ordering, of the whole matrix ([`Subdomains::One`]). Orderings whose factor would exceed `max_factor_nnz` entries
/// (estimated before factoring) are analysed but not factored.
pub fn compare_orderings(
    p: &Params,
    cells: usize,
    u: &[f64],
    max_factor_nnz: usize,
) -> Result<Vec<OrderingPoint>, ScaleError> {
    let (mesh, problem) = build::<f64>(p, cells)?;
    let ev = problem.evaluate(u, 1.0).map_err(solve_error)?;
    let mut out = Vec::new();
    for ordering in [Ordering::Amd, Ordering::Metis, Ordering::Natural] {
        let mut lin = LinearSolver::with_ordering(ordering).with_subdomains(Subdomains::One);
        let t = Instant::now();
        let info = lin.analyse(ev.tangent.as_ref()).map_err(solve_error)?;
        let analyse_s = t.elapsed().as_secs_f64();
        let factor_s = if info.factor_nnz > max_factor_nnz {
            None
        } else {
            let t = Instant::now();
            lin.factor(ev.tangent.as_ref(), true).map_err(solve_error)?;
            Some(t.elapsed().as_secs_f64())
        };
        out.push(OrderingPoint {
            elements: mesh.triangles.len(),
            dofs: problem.n(),
            ordering,
            factor_nnz: info.factor_nnz,
            analyse_s,
            factor_s,
        });
    }
    Ok(out)
}

/// A peer code's point on the same membrane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeerPoint {
    pub dofs: f64,
    /// Seconds per Newton iteration.
    pub iteration_s: f64,
    /// Peak memory, MB, where it was measured.
    pub peak_memory_mb: Option<f64>,
    /// Who measured it, where and how.
    pub source: &'static str,
}

/// FElupe with MKL PARDISO on this machine, measured in issue 9 (the issue's text gives them).
pub const FELUPE: [PeerPoint; 2] = [
    PeerPoint {
        dofs: 59e3,
        iteration_s: 1.06,
        peak_memory_mb: None,
        source: "FElupe + MKL PARDISO, same membrane, this machine (issue 9)",
    },
    PeerPoint {
        dofs: 595e3,
        iteration_s: 16.3,
        peak_memory_mb: Some(10.0 * 1024.0),
        source: "FElupe + MKL PARDISO, same membrane, this machine (issue 9)",
    },
];
