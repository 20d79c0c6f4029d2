//! `square_airbag.{csv,png}` and `square_airbag_points.csv` (issue 21, item 5): the airbag's
//! centre deflection and edge-midpoint displacement against the mesh, relaxed and plain,
//! beside the published values; the finest relaxed quarter seen from above with its wrinkled
//! triangles and their wrinkle directions. Both PNG panels are drawn from the CSVs' rows.
use super::tension_view::{top_view_table, wrinkle_rays};
use super::{chart, series, Comparison, FigureError};
use crate::report::{write_csv, write_figure, Cell, Chart, Style, Table};
use crate::scenes::square_airbag::{self, Params, Row, PUBLISHED};
use std::path::Path;

fn opt_f(v: Option<f64>) -> Cell {
    v.map_or_else(|| Cell::from(""), Cell::from)
}

fn opt_n(v: Option<usize>) -> Cell {
    v.map_or_else(|| Cell::from(""), Cell::from)
}

/// The `kind` of the rows of `square_airbag_points.csv` that trace the undeformed quarter.
const UNDEFORMED: &str = "undeformed outline";

/// The rows of `square_airbag.csv`.
pub fn airbag_table(rows: &[Row]) -> Result<Table, crate::report::ReportError> {
    let mut t = Table::new(&[
        "model",
        "wrinkling",
        "elements",
        "centre_deflection_m",
        "edge_inward_m",
        "wrinkled_points",
        "cells_per_side",
        "corner_inward_m",
        "slack_points",
        "newton_iterations",
        "source",
    ]);
    for r in rows {
        t.push(vec![
            r.model.into(),
            (if r.wrinkling { "yes" } else { "no" }).into(),
            r.elements.into(),
            opt_f(r.centre_deflection_m),
            opt_f(r.edge_inward_m),
            opt_n(r.wrinkled_points),
            r.cells_per_side.into(),
            opt_f(r.corner_inward_m),
            opt_n(r.slack_points),
            opt_n(r.newton_iterations),
            r.source.into(),
        ])?;
    }
    Ok(t)
}

/// The panels, from the two tables alone.
fn charts(rows: &Table, top: &Table, cells: usize, side: f64) -> Vec<Chart> {
    let kind = |k: &'static str| move |r: &[Cell]| top.text(r, "kind") == Some(k);
    let state = |s: &'static str| move |r: &[Cell]| top.text(r, "state") == Some(s);
    let rays = wrinkle_rays(top, "m", 0.6 * side / cells as f64);
    let mut view = chart(
        &format!("Relaxed quarter from above, {cells} x {cells} cells, 5 kPa"),
        "x [m] (bag centre at 0, 0)",
        "y [m]",
        vec![
            series(
                "reference quarter",
                top.points("x_m", "y_m", kind(UNDEFORMED)),
                Style::Dashed,
            )
            .of_group(UNDEFORMED),
            series(
                "deformed outline",
                top.points("x_m", "y_m", kind("outline")),
                Style::Line,
            )
            .of_group("outline"),
            series("wrinkle direction (wrinkled triangle)", rays, Style::Line)
                .of_groups(["triangle", "wrinkled"]),
        ],
    );
    let slack = top.points("x_m", "y_m", state("slack"));
    if !slack.is_empty() {
        view.series
            .push(series("slack triangle", slack, Style::Markers).of_groups(["triangle", "slack"]));
    }
    view.equal_aspect = true;
    view.x_range = Some((-0.02, side + 0.02));
    view.y_range = Some((-0.02, side + 0.02));
    let model = |m: &'static str| move |r: &[Cell]| rows.text(r, "model") == Some(m);
    let mut published: Vec<&str> = PUBLISHED.iter().map(|p| p.0).collect();
    published.dedup();
    let against_mesh = |title: &str, y: &str, column: &str| {
        let mut s = vec![
            series(
                "ours, relaxed (wrinkling), linear triangles",
                rows.points("cells_per_side", column, model("relaxed")),
                Style::LineMarkers,
            )
            .of_group("relaxed"),
            series(
                "ours, plain St Venant-Kirchhoff",
                rows.points("cells_per_side", column, model("plain")),
                Style::LineMarkers,
            )
            .of_group("plain"),
        ];
        for &work in &published {
            let pts = rows.points("cells_per_side", column, |r| {
                rows.text(r, "model") == Some(work)
            });
            if !pts.is_empty() {
                s.push(
                    series(format!("{work}, wrinkling, quads"), pts, Style::Markers).of_group(work),
                );
            }
        }
        let mut c = chart(title, "cells per side of the quarter", y, s);
        c.log_x = true;
        c
    };
    vec![
        view,
        against_mesh("Centre deflection", "w_M [m]", "centre_deflection_m"),
        against_mesh(
            "Inward displacement of the edge midpoint B",
            "-u_x(B) [m]",
            "edge_inward_m",
        ),
    ]
}

/// The scene: CSVs, PNG, comparison rows (the finest relaxed mesh against Jarasjarungkiat
/// et al. 2009's 10 × 10 quadrilaterals).
pub fn square_airbag(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = Params::standard();
    let (rows, finest) = square_airbag::run(&p)?;
    let table = airbag_table(&rows)?;
    let mut top = top_view_table(&finest.mesh, &finest.x, &finest.census, "m")?;
    // the undeformed quarter's boundary, drawn under the deformed one
    let side = p.side();
    for (x, y) in [
        (0.0, 0.0),
        (0.0, side),
        (side, side),
        (side, 0.0),
        (0.0, 0.0),
    ] {
        top.push(vec![
            UNDEFORMED.into(),
            Cell::from(x),
            y.into(),
            0.0.into(),
            "".into(),
            "".into(),
            "".into(),
        ])?;
    }
    write_csv(&dir.join("square_airbag.csv"), &table)?;
    write_csv(&dir.join("square_airbag_points.csv"), &top)?;
    write_figure(
        &dir.join("square_airbag.png"),
        &charts(&table, &top, finest.row.cells_per_side, p.side()),
        3,
        &[&table, &top],
    )?;
    let reference = PUBLISHED
        .iter()
        .find(|r| r.0.starts_with("Jarasjarungkiat") && r.1 == 10)
        .copied();
    let mut out = vec![Comparison::new(
        "square_airbag",
        format!(
            "centre deflection w_M [m], relaxed, {0} x {0} cells",
            finest.row.cells_per_side
        ),
        reference.map(|r| r.2),
        finest.row.centre_deflection_m.unwrap_or(f64::NAN),
    )];
    if let Some(u) = finest.row.edge_inward_m {
        out.push(Comparison::new(
            "square_airbag",
            format!(
                "edge midpoint inward [m], relaxed, {0} x {0} cells",
                finest.row.cells_per_side
            ),
            reference.and_then(|r| r.3),
            u,
        ));
    }
    Ok(out)
}
