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
    draw_atlas(dir, &t)
}

/// `stability_atlas.png` from the rows of `stability_atlas.csv` alone (a row per run: its
/// scene, method, outcome, iterations and error), the legend the outcomes those rows hold.
pub fn draw_atlas(dir: &Path, t: &Table) -> Result<(), FigureError> {
    let text = |r: &[Cell], c: &str| t.text(r, c).unwrap_or("").to_string();
    let mut rows: Vec<String> = Vec::new();
    for r in &t.rows {
        let scene = text(r, "scene");
        if !rows.contains(&scene) {
            rows.push(scene);
        }
    }
    fn of_scene<'t>(t: &'t Table, scene: &'t str) -> impl Iterator<Item = &'t Vec<Cell>> {
        t.rows
            .iter()
            .filter(move |r| t.text(r, "scene") == Some(scene))
    }
    let slots = rows
        .iter()
        .map(|r| of_scene(t, r).count())
        .max()
        .unwrap_or(0);
    // the outcomes the rows hold, in the atlas's order; a name the atlas does not know is an
    // error, not a grey cell
    let held: Vec<String> = t.rows.iter().map(|r| text(r, "outcome")).collect();
    if let Some(unknown) = held
        .iter()
        .find(|h| !Outcome::all().iter().any(|o| o.name() == h.as_str()))
    {
        return Err(crate::report::ReportError::Plot(format!(
            "stability_atlas.csv: unknown outcome {unknown:?}"
        ))
        .into());
    }
    let shown: Vec<Outcome> = Outcome::all()
        .into_iter()
        .filter(|o| held.iter().any(|h| h == o.name()))
        .collect();
    let mut grid_cells = Vec::new();
    for (i, scene) in rows.iter().enumerate() {
        for (j, r) in of_scene(t, scene).enumerate() {
            let outcome = text(r, "outcome");
            let k = shown
                .iter()
                .position(|o| o.name() == outcome)
                .expect("checked above");
            let iterations = t.num(r, "iterations").unwrap_or(f64::NAN);
            let detail = match t.num(r, "error") {
                Some(e) => format!("{outcome} · {iterations} it · err {e:.1e}"),
                None => format!("{outcome} · {iterations} it"),
            };
            grid_cells.push((i, j, k, format!("{}\n{detail}", text(r, "method"))));
        }
    }
    let grid = CategoryGrid {
        title: "Stability atlas: every cell a run, coloured by the outcome the code detected"
            .into(),
        rows,
        columns: (1..=slots).map(|j| format!("method {j}")).collect(),
        categories: shown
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
        "quantity",
        "against",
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
                    s.quantity.into(),
                    s.against.into(),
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
    for own in &owns {
        draw_work_precision(dir, own)?;
    }
    Ok(())
}

/// `work_precision_<scene>.png` from the rows of `work_precision_<scene>.csv` alone: one series
/// per value of its `series` column (a model kind, method and precision: the models along it
/// in the order run, or the step sizes of one method), the title from its `scene`, `quantity`
/// and `against` columns.
pub fn draw_work_precision(dir: &Path, own: &Table) -> Result<(), FigureError> {
    let first = |c: &str| {
        own.rows
            .first()
            .and_then(|r| own.text(r, c))
            .unwrap_or("")
            .to_string()
    };
    let (scene, quantity, against) = (first("scene"), first("quantity"), first("against"));
    let mut names: Vec<&str> = Vec::new();
    for r in &own.rows {
        if let Some(n) = own.text(r, "series") {
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    let mut series: Vec<Series> = names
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
        format!("work–precision, {scene}: {quantity}"),
        "wall time of the whole run [ms]",
        format!("relative error vs {against} [-]"),
        series,
    );
    chart.log_x = true;
    chart.log_y = true;
    chart.y_range = headroom_for_legend(own, chart.series.len());
    write_figure(
        &dir.join(format!("work_precision_{scene}.png")),
        std::slice::from_ref(&chart),
        1,
        &[own],
    )?;
    Ok(())
}

/// A log error range whose top leaves the legend of `entries` lines (about 22 px each on a
/// plot about 480 px high, in a corner) above every point of `own`, so no legend covers data.
fn headroom_for_legend(own: &Table, entries: usize) -> Option<(f64, f64)> {
    let errors: Vec<f64> = own
        .points("wall_ms", "error", |_| true)
        .iter()
        .map(|q| q.1)
        .filter(|e| *e > 0.0)
        .collect();
    let lo = errors.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = errors.iter().copied().fold(0.0f64, f64::max);
    if !(lo.is_finite() && hi > 0.0) {
        return None;
    }
    let legend = ((entries as f64 * 22.0 + 20.0) / 480.0).min(0.6);
    let data = (hi / lo).log10().max(1.0);
    let total = data / (1.0 - legend - 0.05);
    Some((lo / 1.5, hi * 10f64.powf(total - data)))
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
