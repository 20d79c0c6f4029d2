//! The scale study (issue 9): the pre-stretched pressurised square membrane of
//! [`crate::scenes::scale`] at growing sizes — Newton iterations to convergence, the cost of one
//! iteration at the converged state split into evaluation (residual and tangent), factorisation
//! and solve, the element kernels alone for comparison, and peak memory; CSV, PNG, VTK output,
//! and a progress display for long sweeps.
use crate::assemble::Assembler;
use crate::figures::FigureError;
use crate::material::{MembraneEnergy, Mooney};
use crate::membrane::pressure::triangle_load_and_stiffness;
use crate::membrane::Tri3;
use crate::mesh::TriMesh;
use crate::report::vtk::{write_vtu, Field, TriangleMesh, VtkError};
use crate::report::{write_csv, write_png_grid, Cell, Chart, ReportError, Series, Style, Table};
use crate::scenes::scale::{self, Params, ScaleError};
use crate::solve::linear::{LinearSolver, Ordering};
use crate::solve::{newton, Equilibrium, NewtonOptions};
use nalgebra::{Matrix2, SVector};
use num_dual::Dual2SVec;
use rayon::prelude::*;
use std::path::Path;
use std::time::{Duration, Instant};

/// A progress bar on the terminal for work that runs longer than about two seconds: hidden at
/// first, drawn (to stderr) from the first update after 2 s, and never drawn when stderr is not
/// a terminal (indicatif's own test).
pub struct Progress {
    bar: indicatif::ProgressBar,
    start: Instant,
    shown: bool,
}

impl Progress {
    /// A bar over `len` steps labelled `label` (hidden until 2 s have passed).
    pub fn new(len: u64, label: &str) -> Self {
        let bar = indicatif::ProgressBar::hidden();
        bar.set_length(len);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_prefix(label.to_string());
        Self {
            bar,
            start: Instant::now(),
            shown: false,
        }
    }

    fn reveal(&mut self) {
        if !self.shown && self.start.elapsed() > Duration::from_secs(2) {
            self.bar
                .set_draw_target(indicatif::ProgressDrawTarget::stderr());
            self.shown = true;
        }
    }

    /// Show `msg` beside the bar.
    pub fn message(&mut self, msg: String) {
        self.reveal();
        self.bar.set_message(msg);
    }

    /// One step done.
    pub fn step(&mut self) {
        self.reveal();
        self.bar.inc(1);
    }

    /// Run `f` with the bar cleared (to print lines under it).
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        self.bar.suspend(f)
    }

    /// Remove the bar.
    pub fn finish(self) {
        self.bar.finish_and_clear();
    }
}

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
    /// Newton iterations from the flat start to convergence.
    pub iterations: usize,
    /// Wall time of the whole Newton solve (line searches and damped retries included).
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
    /// Peak resident memory of the size's solve, MB.
    pub peak_memory_mb: f64,
}

impl ScalePoint {
    /// Evaluate + factor + solve.
    pub fn iteration_s(&self) -> f64 {
        self.evaluate_s + self.factor_s + self.solve_s
    }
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

/// The element kernels of a model at displacements `full` (all dofs) without any assembly, in
/// parallel: the floor that assembly is compared with.
fn kernels_only(model: &crate::model::Model<f64, Tri3<f64>, Mooney<f64>, 9>, full: &[f64]) -> f64 {
    model
        .elements
        .par_iter()
        .zip(&model.connectivity)
        .with_min_len(256)
        .map(|(e, conn)| {
            let x = SVector::<f64, 9>::from_fn(|i, _| model.x_ref[conn[i]] + full[conn[i]]);
            let (w, f, k) = e.force_and_stiffness(&model.material, &x).unwrap_or((
                0.0,
                SVector::zeros(),
                nalgebra::SMatrix::zeros(),
            ));
            let (q, l) = triangle_load_and_stiffness(model.pressure, &x);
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
    repeats: usize,
    progress: &mut dyn FnMut(String),
) -> Result<(ScalePoint, Vec<f64>), ScaleError> {
    reset_peak_memory();
    let (_mesh, model) = scale::build::<f64>(p, cells)?;
    let asm = Assembler::try_new(&model).map_err(solve_error)?;
    let n = asm.n();
    progress(format!("{n} dofs: Newton"));
    let mut lin = LinearSolver::with_ordering(ordering);
    let t = Instant::now();
    let rep = newton(
        &asm,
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
    let (ev, evaluate_s) = best(repeats, || asm.evaluate(&u, 1.0));
    let ev = ev.map_err(solve_error)?;
    let (_, residual_s) = best(repeats, || asm.residual(&u, 1.0).map(|r| r.residual[0]));
    let full = asm.full_displacement(&u, 1.0);
    let (_, kernels_s) = best(repeats, || kernels_only(&model, &full));
    let mut fresh = LinearSolver::with_ordering(ordering);
    let (info, analyse_s) = best(1, || fresh.analyse(ev.tangent.as_ref()));
    let info = info.map_err(solve_error)?;
    drop(fresh);
    let sym = ev.is_symmetric();
    let minus_r: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
    let mut factor_s = f64::INFINITY;
    let mut solve_s = f64::INFINITY;
    for _ in 0..repeats.clamp(1, 2) {
        let t = Instant::now();
        let f = lin.factor(ev.tangent.as_ref(), sym).map_err(solve_error)?;
        factor_s = factor_s.min(t.elapsed().as_secs_f64());
        let (x, s) = best(repeats, || f.solve(&minus_r));
        x.map_err(solve_error)?;
        solve_s = solve_s.min(s);
    }
    let point = ScalePoint {
        cells,
        elements: model.elements.len(),
        dofs: n,
        nnz: asm.nnz(),
        factor_nnz: info.factor_nnz,
        iterations,
        newton_s,
        analyse_s,
        evaluate_s,
        residual_s,
        kernels_s,
        factor_s,
        solve_s,
        peak_memory_mb: peak_memory_mb().unwrap_or(f64::NAN),
    };
    Ok((point, u))
}

/// Symbolic analysis and numeric factorisation of the converged tangent of an n × n membrane
/// under each ordering: (ordering, factor entries, analyse s, factor s). Orderings whose factor
/// would exceed `max_factor_nnz` entries (estimated before factoring) are skipped.
pub fn compare_orderings(
    p: &Params,
    cells: usize,
    u: &[f64],
    max_factor_nnz: usize,
) -> Result<Vec<(Ordering, usize, f64, f64)>, ScaleError> {
    let (_mesh, model) = scale::build::<f64>(p, cells)?;
    let asm = Assembler::try_new(&model).map_err(solve_error)?;
    let ev = asm.evaluate(u, 1.0).map_err(solve_error)?;
    let mut out = Vec::new();
    for ordering in [Ordering::Amd, Ordering::Metis, Ordering::Natural] {
        let mut lin = LinearSolver::with_ordering(ordering);
        let t = Instant::now();
        let info = lin.analyse(ev.tangent.as_ref()).map_err(solve_error)?;
        let analyse_s = t.elapsed().as_secs_f64();
        if info.factor_nnz > max_factor_nnz {
            out.push((ordering, info.factor_nnz, analyse_s, f64::NAN));
            continue;
        }
        let t = Instant::now();
        lin.factor(ev.tangent.as_ref(), true).map_err(solve_error)?;
        out.push((
            ordering,
            info.factor_nnz,
            analyse_s,
            t.elapsed().as_secs_f64(),
        ));
    }
    Ok(out)
}

/// FElupe (MKL PARDISO) on this machine, from issue 9: (dofs, s per Newton iteration, peak MB).
pub const FELUPE: [(f64, f64, Option<f64>); 2] =
    [(59e3, 1.06, None), (595e3, 16.3, Some(10.0 * 1024.0))];

/// `dir/<stem>.csv` (elements, dofs, evaluate_s, factor_s, solve_s, iteration_s, iterations,
/// peak_memory_mb) and `dir/<stem>.png`: time per iteration and peak memory against dofs,
/// log–log, with FElupe's points beside ours.
pub fn write_scale(dir: &Path, stem: &str, points: &[ScalePoint]) -> Result<(), ReportError> {
    let mut t = Table::new(&[
        "elements",
        "dofs",
        "evaluate_s",
        "factor_s",
        "solve_s",
        "iteration_s",
        "iterations",
        "peak_memory_mb",
    ]);
    for q in points {
        t.push(vec![
            Cell::from(q.elements),
            q.dofs.into(),
            q.evaluate_s.into(),
            q.factor_s.into(),
            q.solve_s.into(),
            q.iteration_s().into(),
            q.iterations.into(),
            q.peak_memory_mb.into(),
        ])?;
    }
    write_csv(&dir.join(format!("{stem}.csv")), &t)?;
    let pts = |f: &dyn Fn(&ScalePoint) -> f64| -> Vec<(f64, f64)> {
        points
            .iter()
            .map(|q| (q.dofs as f64, f(q).log10()))
            .collect()
    };
    let felupe_t: Vec<(f64, f64)> = FELUPE.iter().map(|f| (f.0, f.1.log10())).collect();
    let felupe_m: Vec<(f64, f64)> = FELUPE
        .iter()
        .filter_map(|f| f.2.map(|m| (f.0, m.log10())))
        .collect();
    let mut time = Chart::with_series(
        "Newton iteration at the converged state",
        "free dofs",
        "log10 time per iteration [s]",
        vec![
            Series::new("iteration", pts(&|q| q.iteration_s()), Style::LineMarkers),
            Series::new(
                "evaluate (R, K)",
                pts(&|q| q.evaluate_s),
                Style::LineMarkers,
            ),
            Series::new("factor (L D Lt)", pts(&|q| q.factor_s), Style::LineMarkers),
            Series::new("solve", pts(&|q| q.solve_s), Style::LineMarkers),
            Series::new(
                "element kernels alone",
                pts(&|q| q.kernels_s),
                Style::Dashed,
            ),
            Series::new("FElupe + PARDISO (issue 9)", felupe_t, Style::Markers),
        ],
    );
    time.log_x = true;
    let mut memory = Chart::with_series(
        "Peak memory of the solve",
        "free dofs",
        "log10 peak memory [MB]",
        vec![
            Series::new("ours", pts(&|q| q.peak_memory_mb), Style::LineMarkers),
            Series::new("FElupe + PARDISO (issue 9)", felupe_m, Style::Markers),
        ],
    );
    memory.log_x = true;
    write_png_grid(&dir.join(format!("{stem}.png")), &[time, memory], 2)
}

/// Principal values (descending) of the symmetric 2 × 2 matrix `a`.
fn principal(a: &Matrix2<f64>) -> [f64; 2] {
    let m = 0.5 * (a[(0, 0)] + a[(1, 1)]);
    let d = (0.25 * (a[(0, 0)] - a[(1, 1)]).powi(2) + a[(0, 1)] * a[(1, 0)])
        .max(0.0)
        .sqrt();
    [m + d, m - d]
}

/// The deformed membrane with its fields: displacement (points); principal stretches, thickness,
/// principal Cauchy stresses (incompressible, J = 1: eigenvalues of S C) and the second
/// Piola–Kirchhoff stress S = 2 ∂W/∂C in the element frame (cells). Membranes carry no history
/// variables; a law with history would add its records as further cell fields.
pub fn membrane_fields<M: MembraneEnergy<f64>>(
    mesh: &TriMesh<f64>,
    elements: &[Tri3<f64>],
    material: &M,
    positions: &[f64],
) -> TriangleMesh {
    let np = mesh.nodes.len();
    let points: Vec<[f64; 3]> = (0..np)
        .map(|i| [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]])
        .collect();
    let displacement: Vec<f64> = (0..np)
        .flat_map(|i| {
            let x = mesh.nodes[i];
            [
                positions[3 * i] - x.x,
                positions[3 * i + 1] - x.y,
                positions[3 * i + 2] - x.z,
            ]
        })
        .collect();
    let ne = elements.len();
    let (mut stretch, mut thickness, mut cauchy, mut pk2) = (
        Vec::with_capacity(2 * ne),
        Vec::with_capacity(ne),
        Vec::with_capacity(2 * ne),
        Vec::with_capacity(3 * ne),
    );
    for (e, t) in elements.iter().zip(&mesh.triangles) {
        let x = SVector::<f64, 9>::from_fn(|k, _| positions[3 * t[k / 3] + k % 3]);
        let c = e.right_cauchy_green(&x);
        let v = SVector::<f64, 3>::new(c[(0, 0)], c[(1, 1)], c[(0, 1)]);
        let (_, dw, _) = crate::ad::material_hessian(
            |v: SVector<Dual2SVec<f64, 3>, 3>| {
                material.energy(&Matrix2::new(v[0], v[2], v[2], v[1]))
            },
            &v,
        );
        // v₃ = C₁₂ enters both off-diagonal entries: ∂W/∂C₁₂ = dw₂/2, S = 2 ∂W/∂C
        let s = Matrix2::new(2.0 * dw[0], dw[2], dw[2], 2.0 * dw[1]);
        let [c1, c2] = principal(&c);
        let (l1, l2) = (c1.max(0.0).sqrt(), c2.max(0.0).sqrt());
        stretch.extend([l1, l2]);
        thickness.push(e.thickness / (l1 * l2));
        // S C is similar to F S Fᵀ (the Cauchy stress for J = 1); S and C are coaxial
        let sc = s * c;
        let sym = 0.5 * (sc + sc.transpose());
        cauchy.extend(principal(&sym));
        pk2.extend([s[(0, 0)], s[(1, 1)], s[(0, 1)]]);
    }
    TriangleMesh {
        points,
        triangles: mesh.triangles.clone(),
        point_fields: vec![Field::new("displacement_cm", 3, displacement)],
        cell_fields: vec![
            Field::new("principal_stretch", 2, stretch),
            Field::new("thickness_cm", 1, thickness),
            Field::new("principal_cauchy_stress_kg_per_cm2", 2, cauchy),
            Field::new("pk2_stress_11_22_12_kg_per_cm2", 3, pk2),
        ],
    }
}

/// Write the deformed n × n membrane as `path`.
pub fn write_membrane_vtu(
    path: &Path,
    p: &Params,
    cells: usize,
    u: &[f64],
) -> Result<(), FigureError> {
    let (mesh, model) = scale::build::<f64>(p, cells).map_err(scene)?;
    let asm = Assembler::try_new(&model).map_err(|e| scene(solve_error(e)))?;
    let x = asm.positions(u, 1.0);
    let vtk = membrane_fields(&mesh, &model.elements, &model.material, &x);
    write_vtu(path, "pressurised square membrane (issue 9)", &vtk).map_err(vtk_error)
}

fn scene(e: ScaleError) -> FigureError {
    FigureError::Scene(crate::scenes::SceneError::Path(e.to_string()))
}

fn vtk_error(e: VtkError) -> FigureError {
    FigureError::Report(ReportError::Io(std::io::Error::other(e.to_string())))
}

/// The sweep of `--example paper`: sizes up to about 15 000 dofs (`figures/scale_small.*`), the
/// deformed 40 × 40 membrane as `figures/vtk/scale_membrane.vtu`, and the VTK files of
/// the other 3-D membrane scenes ([`vtk_scenes`]).
pub fn paper(dir: &Path) -> Result<Vec<crate::figures::Comparison>, FigureError> {
    let p = Params::issue9();
    let sizes = [10usize, 20, 40, 70];
    let mut bar = Progress::new(sizes.len() as u64, "scale");
    let mut points = Vec::new();
    let mut last = None;
    for &cells in &sizes {
        let (q, u) =
            measure(&p, cells, Ordering::Auto, 2, &mut |m| bar.message(m)).map_err(scene)?;
        points.push(q);
        if cells == 40 {
            last = Some((cells, u));
        }
        bar.step();
    }
    bar.finish();
    write_scale(dir, "scale_small", &points)?;
    if let Some((cells, u)) = last {
        write_membrane_vtu(&dir.join("vtk").join("scale_membrane.vtu"), &p, cells, &u)?;
    }
    vtk_scenes(dir)?;
    let q = points.last().expect("sizes is not empty");
    Ok(vec![
        crate::figures::Comparison::new(
            "scale",
            format!("ms per Newton iteration at {} dofs", q.dofs),
            None,
            1e3 * q.iteration_s(),
        ),
        crate::figures::Comparison::new(
            "scale",
            format!("Newton iterations at {} dofs", q.dofs),
            None,
            q.iterations as f64,
        ),
    ])
}

/// A flat Mooney disk (a 90° sector of `rings` rings, `m` node steps per ring; symmetry planes
/// x = 0 and y = 0, clamped rim) inflated by load control to `pressure`, as the VTK scenes'
/// states: (mesh, model, displacements at λ = 1).
#[allow(clippy::type_complexity)]
fn inflated_quarter_disk(
    p: &crate::scenes::disk::Params,
    rings: usize,
    m: usize,
    pressure: f64,
) -> Result<
    (
        TriMesh<f64>,
        crate::model::Model<f64, Tri3<f64>, Mooney<f64>, 9>,
        Vec<f64>,
    ),
    String,
> {
    let mesh = TriMesh::<f64>::sector(p.radius, std::f64::consts::FRAC_PI_2, rings, m)
        .map_err(|e| e.to_string())?;
    let (elements, connectivity) = mesh
        .elements(p.thickness)
        .map_err(|(e, err)| format!("triangle {e}: {err}"))?;
    let tol = 1e-9 * p.radius;
    let mut constraints = Vec::new();
    for (i, x) in mesh.nodes.iter().enumerate() {
        if x.x.hypot(x.y) >= p.radius - tol {
            constraints.extend([(3 * i, 0.0), (3 * i + 1, 0.0), (3 * i + 2, 0.0)]);
            continue;
        }
        if x.x.abs() <= tol {
            constraints.push((3 * i, 0.0));
        }
        if x.y.abs() <= tol {
            constraints.push((3 * i + 1, 0.0));
        }
    }
    let model = crate::model::Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: Mooney::new(p.c1, p.c2).map_err(|e| e.to_string())?,
        pressure,
        constraints,
    };
    let loads: Vec<f64> = (1..=10).map(|k| k as f64 / 10.0).collect();
    let u = {
        let asm = Assembler::try_new(&model).map_err(|e| e.to_string())?;
        let path = crate::solve::load_control(&asm, &loads, &NewtonOptions::for_precision::<f64>())
            .map_err(|e| e.to_string())?;
        path.steps.last().map(|s| s.u.clone()).unwrap_or_default()
    };
    Ok((mesh, model, u))
}

/// `dir/vtk/<scene>.vtu` for the 3-D membrane scenes: the two inflated disks of §6.4–6.5 (a
/// quarter, at the profile pressures of the scenes, 0.097 and 0.0061 kg/cm²) and the sheet of
/// §6.3 pulled to twice its length (a quarter).
pub fn vtk_scenes(dir: &Path) -> Result<(), FigureError> {
    let fail = |e: String| FigureError::Scene(crate::scenes::SceneError::Path(e));
    let dir = dir.join("vtk");
    for (name, p, rings, m) in [
        (
            "disk_inflation",
            crate::scenes::disk::Params::hart_smith_crisp(),
            8,
            2,
        ),
        (
            "natural_rubber_disk",
            crate::scenes::disk::Params::natural_rubber(),
            8,
            2,
        ),
    ] {
        let (mesh, model, u) =
            inflated_quarter_disk(&p, rings, m, p.profile_pressure).map_err(fail)?;
        let asm = Assembler::try_new(&model).map_err(|e| fail(e.to_string()))?;
        let x = asm.positions(&u, 1.0);
        let vtk = membrane_fields(&mesh, &model.elements, &model.material, &x);
        write_vtu(&dir.join(format!("{name}.vtu")), name, &vtk).map_err(vtk_error)?;
    }
    // the sheet: a quarter (centre lines held), grip at x = 10 cm pulled by 10 cm and clamped
    let sp = crate::scenes::sheet::Params::paper(20.0);
    let half = sp.side / 2.0;
    let mesh = TriMesh::<f64>::rectangle(half, half, 8, 8).map_err(|e| fail(e.to_string()))?;
    let (elements, connectivity) = mesh
        .elements(sp.thickness)
        .map_err(|(e, err)| fail(format!("triangle {e}: {err}")))?;
    let tol = 1e-9 * sp.side;
    let mut constraints = Vec::new();
    for (i, x) in mesh.nodes.iter().enumerate() {
        constraints.push((3 * i + 2, 0.0));
        if x.x <= tol {
            constraints.push((3 * i, 0.0));
        }
        if x.y <= tol {
            constraints.push((3 * i + 1, 0.0));
        }
        if (x.x - half).abs() <= tol {
            constraints.push((3 * i, (sp.stretch - 1.0) * half));
            if x.y > tol {
                constraints.push((3 * i + 1, 0.0));
            }
        }
    }
    let model = crate::model::Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: Mooney::new(sp.c1, sp.c2).map_err(|e| fail(e.to_string()))?,
        pressure: 0.0,
        constraints,
    };
    let asm = Assembler::try_new(&model).map_err(|e| fail(e.to_string()))?;
    let loads: Vec<f64> = (1..=sp.steps).map(|k| k as f64 / sp.steps as f64).collect();
    let path = crate::solve::load_control(&asm, &loads, &NewtonOptions::for_precision::<f64>())
        .map_err(|e| fail(e.to_string()))?;
    let u = path.steps.last().map(|s| s.u.clone()).unwrap_or_default();
    let x = asm.positions(&u, 1.0);
    let vtk = membrane_fields(&mesh, &model.elements, &model.material, &x);
    write_vtu(&dir.join("sheet_stretch.vtu"), "sheet_stretch", &vtk).map_err(vtk_error)
}
