//! Figures of the wrinkling scenes (issue 21).
use super::{chart, series, Comparison, FigureError};
use crate::report::{write_csv, write_figure, Cell, Style, Table};
use crate::scenes::annulus_torsion::{self, Params, Row};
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
    let of = |model: &str, f: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.model == model)
            .map(|r| (r.torque_ratio, f(r)))
            .collect()
    };
    let panel = |title: &str, y: &str, f: &dyn Fn(&Row) -> f64, wrinkled: &str, plain: &str| {
        chart(
            title,
            "torque ratio M/(2 pi a^2 N0)",
            y,
            vec![
                series(
                    format!("tension field, closed form ({wrinkled})"),
                    of("exact", f),
                    Style::Line,
                ),
                series(
                    format!("linear elastic, closed form ({plain})"),
                    of("exact_plain", f),
                    Style::Dashed,
                ),
                series(
                    "FE, relaxed Hookean (wrinkling)",
                    of("relaxed", f),
                    Style::Markers,
                ),
                series("FE, plain Hookean", of("plain", f), Style::Markers),
            ],
        )
    };
    let charts = [
        panel(
            "Hub rotation",
            "theta Eh/N0",
            &|r| r.hub_rotation_scaled,
            "wrinkled",
            "carries compression",
        ),
        panel(
            "Radius of the wrinkled zone",
            "R/a (plain: where the minor stress < 0)",
            &|r| r.wrinkle_radius_ratio,
            "R",
            "sqrt(tau)",
        ),
        panel(
            "Radial stress at the hub",
            "N_r(a)/N0",
            &|r| r.hub_radial_stress_ratio,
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
