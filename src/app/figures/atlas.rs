//! The stability atlas and the work–precision charts as figures: `figures/stability_atlas.{csv,png}`,
//! `figures/work_precision.csv` and `figures/work_precision_<scene>.png`. The runs are in
//! `scenes::atlas` and `scenes::work_precision`.
use super::{Comparison, FigureError};
use crate::report::{
    write_category_grid, write_csv, write_figure, CategoryGrid, Cell, Chart, Series, Style, Table,
};
use crate::scenes::atlas::{cells, AtlasCell, Outcome};
use crate::scenes::work_precision::{self, SceneStudy};
use std::path::Path;

fn colour(o: Outcome) -> (u8, u8, u8) {
    match o {
        Outcome::Converged => (44, 160, 44),
        Outcome::Inaccurate => (188, 189, 34),
        Outcome::Oscillating => (255, 187, 120),
        Outcome::Unstable => (23, 190, 207),
        Outcome::WrongBranch => (255, 127, 14),
        Outcome::Stalled => (214, 39, 40),
        Outcome::Diverged => (140, 20, 20),
        Outcome::Singular => (148, 103, 189),
        Outcome::Inverted => (90, 90, 90),
    }
}

/// Write the atlas of `cells` (CSV and PNG) into `dir`.
pub fn write_atlas(dir: &Path, cells: &[AtlasCell]) -> Result<(), FigureError> {
    let mut t = Table::new(&[
        "scene",
        "method",
        "outcome",
        "reason",
        "iterations",
        "wall_ms",
        "error",
    ]);
    for c in cells {
        t.push(vec![
            c.scene.into(),
            c.method.clone().into(),
            c.outcome.name().into(),
            c.reason.replace(',', ";").into(),
            c.iterations.into(),
            c.wall_ms.into(),
            c.error.map_or(Cell::Text(String::new()), Cell::from),
        ])?;
    }
    write_csv(&dir.join("stability_atlas.csv"), &t)?;
    let mut rows: Vec<&'static str> = Vec::new();
    for c in cells {
        if !rows.contains(&c.scene) {
            rows.push(c.scene);
        }
    }
    let slots = rows
        .iter()
        .map(|r| cells.iter().filter(|c| c.scene == *r).count())
        .max()
        .unwrap_or(0);
    let all = Outcome::all();
    let mut grid_cells = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        for (j, c) in cells.iter().filter(|c| c.scene == *r).enumerate() {
            let k = all.iter().position(|o| *o == c.outcome).unwrap_or(0);
            let detail = match c.error {
                Some(e) => format!("{} · {} it · err {:.1e}", c.outcome.name(), c.iterations, e),
                None => format!("{} · {} it", c.outcome.name(), c.iterations),
            };
            grid_cells.push((i, j, k, format!("{}\n{detail}", c.method)));
        }
    }
    let grid = CategoryGrid {
        title: "Stability atlas: every cell a run, coloured by the outcome the code detected"
            .into(),
        rows: rows.iter().map(|r| r.to_string()).collect(),
        columns: (1..=slots).map(|j| format!("method {j}")).collect(),
        categories: all
            .iter()
            .map(|o| (o.name().to_string(), colour(*o)))
            .collect(),
        cells: grid_cells,
        note: "err: relative error against the scene's exact or converged reference; the detected reasons are in stability_atlas.csv".into(),
    };
    write_category_grid(&dir.join("stability_atlas.png"), &grid)?;
    Ok(())
}

/// Run the atlas and write it.
pub fn stability_atlas(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let cells = cells::all()?;
    write_atlas(dir, &cells)?;
    Ok(Vec::new())
}

/// Write the work–precision CSV (all scenes) and one chart per scene.
pub fn write_work_precision(dir: &Path, studies: &[SceneStudy]) -> Result<(), FigureError> {
    let header = [
        "scene",
        "model",
        "method",
        "precision",
        "error",
        "wall_ms",
        "iterations",
        "series",
    ];
    // one table of all scenes, and each scene's rows beside its chart
    let mut t = Table::new(&header);
    let mut owns = Vec::new();
    for s in studies {
        let mut own = Table::new(&header);
        for r in &s.rows {
            for table in [&mut t, &mut own] {
                table.push(vec![
                    s.scene.into(),
                    r.model.clone().into(),
                    r.method.clone().into(),
                    r.precision.into(),
                    r.error.into(),
                    r.wall_ms.into(),
                    r.iterations.into(),
                    series_name(r).into(),
                ])?;
            }
        }
        write_csv(&dir.join(format!("work_precision_{}.csv", s.scene)), &own)?;
        owns.push(own);
    }
    write_csv(&dir.join("work_precision.csv"), &t)?;
    // per scene and target, the cheapest run that reaches it (or none)
    let mut best = Table::new(&[
        "scene",
        "target",
        "model",
        "method",
        "precision",
        "error",
        "wall_ms",
        "reference",
    ]);
    for s in studies {
        for target in work_precision::TARGETS {
            let r = s.cheapest(target);
            best.push(vec![
                s.scene.into(),
                target.into(),
                r.map_or("not reached".into(), |r| r.model.clone()).into(),
                r.map_or(String::new(), |r| r.method.clone()).into(),
                r.map_or("", |r| r.precision).into(),
                r.map_or(Cell::from(""), |r| r.error.into()),
                r.map_or(Cell::from(""), |r| r.wall_ms.into()),
                s.reference.clone().into(),
            ])?;
        }
    }
    write_csv(&dir.join("work_precision_cheapest.csv"), &best)?;
    for (s, own) in studies.iter().zip(&owns) {
        // one series per (model kind, method, precision), the `series` column: the models
        // along it in the order run (refinement), or the step sizes of one method
        let mut names: Vec<&str> = Vec::new();
        for r in &own.rows {
            if let Some(n) = own.text(r, "series") {
                if !names.contains(&n) {
                    names.push(n);
                }
            }
        }
        let series = names
            .iter()
            .map(|&n| {
                let pts = own.group_points("series", n, "wall_ms", "error");
                let style = if pts.len() > 1 {
                    Style::LineMarkers
                } else {
                    Style::Markers
                };
                Series::new(n, pts, style)
            })
            .collect();
        let mut series: Vec<Series> = series;
        if let Some(floor) = model_error_floor(own) {
            let (lo, hi) = own
                .points("wall_ms", "error", |_| true)
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), q| {
                    (lo.min(q.0), hi.max(q.0))
                });
            series.push(Series::level(
                format!("model-error floor {floor:.2e} (finest shell); below it, errors cancel"),
                floor,
                (lo, hi),
            ));
        }
        let mut chart = Chart::with_series(
            format!("work–precision, {}: {}", s.scene, s.quantity),
            "wall time of the whole run [ms]",
            format!("relative error vs {} [-]", s.against),
            series,
        );
        chart.log_x = true;
        chart.log_y = true;
        write_figure(
            &dir.join(format!("work_precision_{}.png", s.scene)),
            std::slice::from_ref(&chart),
            1,
            &[own],
        )?;
    }
    Ok(())
}

/// Scenes measured against a different theory (the shallow-shell closed form), whose converged
/// error is that theory's model error, not a discretisation error.
const AGAINST_ANOTHER_THEORY: [&str; 2] = ["shallow_cap", "cap_limit_loads"];

/// The model-error floor of a scene of [`AGAINST_ANOTHER_THEORY`]: the error of its finest
/// f64 arc-length shell (most elements), from its rows.
fn model_error_floor(own: &Table) -> Option<f64> {
    let scene = own.rows.first().and_then(|r| own.text(r, "scene"))?;
    if !AGAINST_ANOTHER_THEORY.contains(&scene) {
        return None;
    }
    own.rows
        .iter()
        .filter(|r| own.text(r, "method") == Some("arc length"))
        .filter(|r| own.text(r, "precision") == Some("f64"))
        .filter_map(|r| {
            let elements = own
                .text(r, "model")?
                .strip_suffix("el")?
                .parse::<usize>()
                .ok()?;
            Some((elements, own.num(r, "error")?))
        })
        .max_by_key(|q| q.0)
        .map(|q| q.1)
}

/// The legend series of a work–precision row: its model kind, method (without the step size
/// that varies along the series) and precision.
fn series_name(r: &work_precision::Row) -> String {
    format!(
        "{} {} {}",
        model_kind(&r.model),
        series_key(&r.method),
        r.precision
    )
}

/// The kind of a model name (`axisym-25` → `axisym`, `5el` → `shell`, `sheet` → `sheet`).
fn model_kind(model: &str) -> String {
    match model.find('-') {
        Some(i) => model[..i].to_string(),
        None if model.ends_with("el") => "shell".into(),
        None => model.into(),
    }
}

/// Methods that differ only in a step size share a series (the step varies along it).
fn series_key(method: &str) -> String {
    if let Some(i) = method.find(" dq=") {
        return method[..i].to_string();
    }
    if let Some(i) = method.rfind(' ') {
        if method.ends_with("/decade") {
            return method[..i].to_string();
        }
    }
    method.to_string()
}

/// Run the work–precision study and write it.
pub fn work_precision(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let studies = work_precision::all()?;
    write_work_precision(dir, &studies)?;
    Ok(Vec::new())
}
