//! The scale study (issue 9): the pre-stretched pressurised square membrane of
//! [`crate::scenes::scale`] at growing sizes — Newton iterations to convergence, the cost of one
//! iteration at the converged state split into evaluation (residual and tangent), factorisation
//! and solve, the element kernels alone for comparison, and peak memory; CSV, PNG, VTK output,
//! the measurement itself is [`crate::scenes::scale::measure`].
use super::{Comparison, FigureError};
use crate::material::Mooney;
use crate::model::fields::membrane_fields_on;
use crate::report::progress::Progress;
use crate::report::vtk::write_vtu;
use crate::report::{write_csv, write_png_grid, Cell, Chart, ReportError, Series, Style, Table};
use crate::scenes::scale::{self, measure, Params, ScaleError, ScalePoint, FELUPE};
use crate::solve::linear::Ordering;
use std::path::Path;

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

/// Write the deformed n × n membrane as `path`.
pub fn write_membrane_vtu(
    path: &Path,
    p: &Params,
    cells: usize,
    u: &[f64],
) -> Result<(), FigureError> {
    let (mesh, problem) = scale::build::<f64>(p, cells).map_err(scene)?;
    let x = problem.positions(u, 1.0);
    let law = Mooney::new(p.c1, p.c2).map_err(|e| scene(e.into()))?;
    let vtk = membrane_fields_on(&mesh, "all", &law, p.thickness, &x, &[])?;
    Ok(write_vtu(
        path,
        "pressurised square membrane (issue 9)",
        &vtk,
    )?)
}

fn scene(e: ScaleError) -> FigureError {
    FigureError::Scene(crate::scenes::SceneError::Path(e.to_string()))
}

/// The sweep of `--example paper`: sizes up to about 15 000 dofs (`figures/scale_small.*`), the
/// deformed 40 × 40 membrane as `figures/vtk/scale_membrane.vtu`, and the VTK files of
/// the other 3-D membrane scenes ([`super::vtk_scenes::vtk_scenes`]).
pub fn paper(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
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
    super::vtk_scenes::vtk_scenes(dir)?;
    let q = points.last().expect("sizes is not empty");
    Ok(vec![
        Comparison::new(
            "scale",
            format!("ms per Newton iteration at {} dofs", q.dofs),
            None,
            1e3 * q.iteration_s(),
        ),
        Comparison::new(
            "scale",
            format!("Newton iterations at {} dofs", q.dofs),
            None,
            q.iterations as f64,
        ),
    ])
}
