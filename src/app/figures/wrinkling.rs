//! Figures of the wrinkling scenes (issue 21).
use super::{chart, series, Comparison, FigureError};
use crate::report::{write_csv, write_figure, Cell, Style, Table};
use crate::scenes::annulus_torsion::{self, Params};
use std::path::Path;

/// `annulus_torsion.{csv,png}`: the twisted annulus, relaxed and plain FE against the
/// tension-field and linear closed forms.
pub fn annulus_torsion(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = Params::standard();
    let rows = annulus_torsion::run(&p)?;
    let mut t = Table::new(&[
        "model",
        "torque_ratio",
        "wrinkle_radius_ratio",
        "hub_rotation_scaled",
        "hub_radial_stress_ratio",
        "wrinkled_points",
        "slack_points",
        "newton_iterations",
        "secant_steps",
    ]);
    for r in &rows {
        t.push(vec![
            Cell::from(r.model),
            r.torque_ratio.into(),
            r.wrinkle_radius_ratio.into(),
            r.hub_rotation_scaled.into(),
            r.hub_radial_stress_ratio.into(),
            Cell::Int(r.wrinkled_points as i64),
            Cell::Int(r.slack_points as i64),
            Cell::Int(r.newton_iterations as i64),
            Cell::Int(r.secant_steps as i64),
        ])?;
    }
    write_csv(&dir.join("annulus_torsion.csv"), &t)?;
    // every series is one model's rows of the table
    let of = |label: String, model: &str, y: &str, style| {
        series(
            label,
            t.group_points("model", model, "torque_ratio", y),
            style,
        )
        .of_group(model)
    };
    let panel = |title: &str, y: &str, column: &str, wrinkled: &str, plain: &str| {
        chart(
            title,
            "torque ratio M/(2 pi a^2 N0)",
            y,
            vec![
                of(
                    format!("tension field, closed form ({wrinkled})"),
                    "exact",
                    column,
                    Style::Line,
                ),
                of(
                    format!("linear elastic, closed form ({plain})"),
                    "exact_plain",
                    column,
                    Style::Dashed,
                ),
                of(
                    "FE, relaxed Hookean (wrinkling)".into(),
                    "relaxed",
                    column,
                    Style::Markers,
                ),
                of("FE, plain Hookean".into(), "plain", column, Style::Markers),
            ],
        )
    };
    let charts = [
        panel(
            "Hub rotation",
            "theta Eh/N0",
            "hub_rotation_scaled",
            "wrinkled",
            "carries compression",
        ),
        panel(
            "Radius of the wrinkled zone",
            "R/a (plain: where the minor stress < 0)",
            "wrinkle_radius_ratio",
            "R",
            "sqrt(tau)",
        ),
        panel(
            "Radial stress at the hub",
            "N_r(a)/N0",
            "hub_radial_stress_ratio",
            "wrinkled",
            "N0",
        ),
    ];
    write_figure(&dir.join("annulus_torsion.png"), &charts, 3, &[&t])?;
    let at = |model: &str, tau: f64| {
        rows.iter()
            .find(|r| r.model == model && r.torque_ratio == tau)
    };
    let mut out = Vec::new();
    for &tau in &p.torque_ratios {
        if let (Some(fe), Some(ex)) = (at("relaxed", tau), at("exact", tau)) {
            out.push(Comparison::new(
                "annulus_torsion",
                format!("hub rotation theta Eh/N0 at tau = {tau}"),
                Some(ex.hub_rotation_scaled),
                fe.hub_rotation_scaled,
            ));
            out.push(Comparison::new(
                "annulus_torsion",
                format!("wrinkled radius R/a at tau = {tau}"),
                Some(ex.wrinkle_radius_ratio),
                fe.wrinkle_radius_ratio,
            ));
        }
    }
    Ok(out)
}
