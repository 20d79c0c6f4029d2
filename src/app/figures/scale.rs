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
use crate::report::{write_csv, write_figure, Cell, Chart, ReportError, Series, Style, Table};
use crate::scenes::scale::{
    self, compare_orderings, measure, OrderingPoint, Params, ScaleError, ScalePoint, FELUPE,
};
use crate::solve::linear::{Ordering, Subdomains};
use std::path::Path;

/// The columns of `scale.csv`: issue 9's first eight, then issue 19's.
const COLUMNS: [&str; 17] = [
    "elements",
    "dofs",
    "evaluate_s",
    "factor_s",
    "solve_s",
    "iteration_s",
    "iterations",
    "peak_memory_mb",
    "time_to_solution_s",
    "ordering",
    "method",
    "linear_residual",
    "kernels_s",
    "analyse_s",
    "factor_nnz",
    "factorization",
    "source",
];

/// The rows of `scale.csv`: one `newton` row per size (ours: Newton from the unstressed start,
/// one iteration timed at the converged state), one `factor_only` row per ordering compared on
/// a size's converged tangent, one `peer` row per point of FElupe; a cell a row has no value
/// for is empty.
pub fn scale_table(
    points: &[ScalePoint],
    orderings: &[OrderingPoint],
) -> Result<Table, ReportError> {
    let empty = || Cell::from("");
    let opt = |v: Option<f64>| v.map_or_else(empty, Cell::from);
    let mut t = Table::new(&COLUMNS);
    for q in points {
        t.push(vec![
            q.elements.into(),
            q.dofs.into(),
            q.evaluate_s.into(),
            q.factor_s.into(),
            q.solve_s.into(),
            q.iteration_s().into(),
            q.iterations.into(),
            q.peak_memory_mb.into(),
            q.time_to_solution_s().into(),
            q.ordering.name().into(),
            "newton".into(),
            q.linear_residual.into(),
            q.kernels_s.into(),
            q.analyse_s.into(),
            q.factor_nnz.into(),
            q.factorization.name().into(),
            "measured by examples/scale (peak memory: VmHWM of /proc/self/status)".into(),
        ])?;
    }
    for o in orderings {
        t.push(vec![
            o.elements.into(),
            o.dofs.into(),
            empty(),
            opt(o.factor_s),
            empty(),
            empty(),
            empty(),
            empty(),
            empty(),
            o.ordering.name().into(),
            "factor_only".into(),
            empty(),
            empty(),
            o.analyse_s.into(),
            o.factor_nnz.into(),
            "ldlt".into(),
            "measured by examples/scale on the size's converged tangent".into(),
        ])?;
    }
    for f in FELUPE {
        t.push(vec![
            empty(),
            f.dofs.into(),
            empty(),
            empty(),
            empty(),
            f.iteration_s.into(),
            empty(),
            opt(f.peak_memory_mb),
            empty(),
            empty(),
            "peer".into(),
            empty(),
            empty(),
            empty(),
            empty(),
            empty(),
            f.source.into(),
        ])?;
    }
    Ok(t)
}

/// The panels of the scale figure, drawn from the table alone: time per iteration split into
/// its stages (with the kernels alone and the peer's iteration), time to solution, Newton
/// iterations, peak memory, the orderings' factorisation time and the solves' linear residual,
/// all against dofs on log axes.
pub fn scale_charts(t: &Table) -> Vec<Chart> {
    let method = |m: &'static str| move |r: &[Cell]| t.text(r, "method") == Some(m);
    // our Newton rows, and the peer's (its source named in the source column)
    let ours = |label: &str, y: &str, style| {
        Series::new(label, t.points("dofs", y, method("newton")), style).of_group("newton")
    };
    let peer = |y: &str| {
        Series::new(
            "FElupe + PARDISO (issue 9)",
            t.points("dofs", y, method("peer")),
            Style::Markers,
        )
        .of_group("peer")
    };
    let log_log = |mut c: Chart| {
        (c.log_x, c.log_y) = (true, true);
        c
    };
    let time = log_log(Chart::with_series(
        "Newton iteration at the converged state",
        "free dofs",
        "time per iteration [s]",
        vec![
            ours("iteration", "iteration_s", Style::LineMarkers),
            ours("evaluate (R, K)", "evaluate_s", Style::LineMarkers),
            ours("factor (L D Lt)", "factor_s", Style::LineMarkers),
            ours("solve", "solve_s", Style::LineMarkers),
            ours("element kernels alone", "kernels_s", Style::Dashed),
            peer("iteration_s"),
        ],
    ));
    let solution = log_log(Chart::with_series(
        "Time to solution from the unstressed start",
        "free dofs",
        "build + Newton [s]",
        vec![ours("ours", "time_to_solution_s", Style::LineMarkers)],
    ));
    let mut iterations = Chart::with_series(
        "Newton iterations from the unstressed start",
        "free dofs",
        "iterations [-]",
        vec![ours("ours", "iterations", Style::LineMarkers)],
    );
    iterations.log_x = true;
    iterations.y_range = Some((0.0, 20.0));
    let memory = log_log(Chart::with_series(
        "Peak memory of the solve",
        "free dofs",
        "peak resident memory [MB]",
        vec![
            ours("ours", "peak_memory_mb", Style::LineMarkers),
            peer("peak_memory_mb"),
        ],
    ));
    let ordering_series = |y: &str| -> Vec<Series> {
        // the orderings with rows (none yet while `--example scale` writes a size at a time)
        [Ordering::Amd, Ordering::Metis, Ordering::Natural]
            .iter()
            .filter_map(|o| {
                let name = o.name();
                let points = t.points("dofs", y, |r| {
                    method("factor_only")(r) && t.text(r, "ordering") == Some(name)
                });
                (!points.is_empty()).then(|| {
                    Series::new(name, points, Style::LineMarkers).of_groups(["factor_only", name])
                })
            })
            .collect()
    };
    let orderings = log_log(Chart::with_series(
        "Orderings: numeric factorisation",
        "free dofs",
        "factor time [s]",
        ordering_series("factor_s"),
    ));
    let mut residual = log_log(Chart::with_series(
        "Every solve checked: linear residual",
        "free dofs",
        "|K x + R| / |R| [-]",
        vec![ours(
            "timed solve (a solve is refused above a backward error of 1e-8)",
            "linear_residual",
            Style::LineMarkers,
        )],
    ));
    residual.y_range = Some((1e-17, 1e-6));
    vec![time, solution, iterations, memory, orderings, residual]
}

/// `dir/<stem>.csv` ([`scale_table`]) and `dir/<stem>.png` ([`scale_charts`], drawn from it).
pub fn write_scale(
    dir: &Path,
    stem: &str,
    points: &[ScalePoint],
    orderings: &[OrderingPoint],
) -> Result<(), ReportError> {
    let t = scale_table(points, orderings)?;
    write_csv(&dir.join(format!("{stem}.csv")), &t)?;
    write_figure(
        &dir.join(format!("{stem}.png")),
        &scale_charts(&t),
        3,
        &[&t],
    )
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
    let mut orderings = Vec::new();
    let mut last = None;
    for &cells in &sizes {
        let (q, u) = measure(&p, cells, Ordering::Auto, Subdomains::Auto, 2, &mut |m| {
            bar.message(m)
        })
        .map_err(scene)?;
        points.push(q);
        orderings.extend(compare_orderings(&p, cells, &u, 60_000_000).map_err(scene)?);
        if cells == 40 {
            last = Some((cells, u));
        }
        bar.step();
    }
    bar.finish();
    write_scale(dir, "scale_small", &points, &orderings)?;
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
