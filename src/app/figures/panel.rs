//! §6.1 stiffened panel as a figure (Oden & Kubitza Fig. 5c): the normal stress in the exterior
//! stiffener against the distance from the fixed edge, for a mesh sequence, against Kuhn's
//! shear-lag theory. Writes `stiffened_panel.csv` (model, x_cm, stiffener_stress_kg_cm2; the
//! `kuhn` rows beside `tri-<elements>`) and `stiffened_panel.png`.
use super::{Comparison, FigureError};
use crate::report::{write_csv, write_figure, Cell, Chart, Series, Style, Table};
use crate::scenes::panel::{self, PanelError, Params, MESHES};
use crate::scenes::SceneError;
use std::path::Path;

fn scene(e: PanelError) -> FigureError {
    FigureError::Scene(SceneError::Path(format!("stiffened_panel: {e}")))
}

/// The row of the exterior stiffener's stress at the load: load / stiffener area at x = L.
const END_LOAD: &str = "load / stiffener area at x = L";

/// Run the mesh sequence, write the CSV and PNG, return the comparison rows.
pub fn stiffened_panel(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = Params::paper();
    let kuhn = p.kuhn().map_err(|e| scene(e.into()))?;
    let mut t = Table::new(&["model", "x_cm", "stiffener_stress_kg_cm2"]);
    let kuhn_pts: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let x = p.length * i as f64 / 200.0;
            (x, kuhn.edge_stress(x))
        })
        .collect();
    for &(x, s) in &kuhn_pts {
        t.push(vec![Cell::from("kuhn"), x.into(), s.into()])?;
    }
    let mut centre = Table::new(&["model", "x_cm", "stiffener_stress_kg_cm2"]);
    for &(x, _) in &kuhn_pts {
        centre.push(vec![
            Cell::from("kuhn"),
            x.into(),
            kuhn.centre_stress(x).into(),
        ])?;
    }
    let mut runs = Vec::new();
    for (nx, ny) in MESHES {
        let r = panel::run::<f64>(&p, nx, ny).map_err(scene)?;
        for &(x, s) in &r.exterior {
            t.push(vec![Cell::from(r.model.as_str()), x.into(), s.into()])?;
        }
        for &(x, s) in &r.centre {
            centre.push(vec![Cell::from(r.model.as_str()), x.into(), s.into()])?;
        }
        runs.push(r);
    }
    // the stress the load puts into the exterior stiffener where it acts
    t.push(vec![
        Cell::from(END_LOAD),
        p.length.into(),
        (p.load / p.edge_area).into(),
    ])?;
    write_csv(&dir.join("stiffened_panel.csv"), &t)?;
    write_csv(&dir.join("stiffened_panel_centre.csv"), &centre)?;
    let shown: Vec<&str> = [0usize, 1, MESHES.len() - 1]
        .iter()
        .map(|&k| runs[k].model.as_str())
        .collect();
    let panel_chart = |table: &Table, title: String, y: &str, kuhn_label: &str| {
        let rows = |model: &str| {
            table.points("x_cm", "stiffener_stress_kg_cm2", |r| {
                table.text(r, "model") == Some(model)
            })
        };
        let mut series =
            vec![Series::new(kuhn_label, rows("kuhn"), Style::Dashed).of_group("kuhn")];
        for (k, model) in shown.iter().enumerate() {
            let style = if k + 1 == shown.len() {
                Style::Line
            } else {
                Style::LineMarkers
            };
            let triangles = model.trim_start_matches("tri-");
            series.push(
                Series::new(
                    format!("FE {triangles} triangles + bars"),
                    rows(model),
                    style,
                )
                .of_group(*model),
            );
        }
        let end = rows(END_LOAD);
        if !end.is_empty() {
            series.push(Series::new(END_LOAD, end, Style::Markers));
        }
        let mut c = Chart::with_series(title, "distance x from the fixed edge (cm)", y, series);
        c.x_range = Some((0.0, p.length));
        c
    };
    let a = panel_chart(
        &t,
        format!(
            "Exterior stiffener ({} cm², load {} kg at x = {} cm)",
            p.edge_area, p.load, p.length
        ),
        "normal stress in exterior stiffener (kg/cm²)",
        "Kuhn, shear-lag theory (two-stringer substitute)",
    );
    let b = panel_chart(
        &centre,
        format!("Centre stiffener ({} cm²)", p.centre_area),
        "normal stress in centre stiffener (kg/cm²)",
        "Kuhn, shear-lag theory",
    );
    write_figure(&dir.join("stiffened_panel.png"), &[a, b], 2, &[&t, &centre])?;
    let finest = runs.last().expect("meshes");
    let mut out = Vec::new();
    for x in [
        p.length / 3.0,
        p.length * 2.0 / 3.0,
        p.length - p.half_width,
    ] {
        out.push(Comparison::new(
            "stiffened_panel",
            format!(
                "exterior stiffener stress at x = {x:.1} cm, {} el. (vs Kuhn), kg/cm²",
                finest.elements
            ),
            Some(kuhn.edge_stress(x)),
            panel::stress_at(&finest.exterior, x),
        ));
    }
    Ok(out)
}

/// The meshes of the wrinkled panel (half-panel cells nx × ny).
const WRINKLING_MESHES: [(usize, usize); 2] = [(48, 8), (96, 16)];

/// Residual stiffnesses ε of the relaxed sheet: at ε ≤ 1e-4 Newton does not converge (the
/// limit is a mechanism, module doc of [`stiffened_panel_wrinkling`]).
const RESIDUALS: [f64; 2] = [1e-2, 1e-3];

/// §6.1's panel with a sheet that wrinkles (issue 21, item 6): the stiffener stresses with the
/// relaxed Hookean sheet (residual stiffness ε = 1e-2, 1e-3) against the plain one on two
/// meshes, where the relaxed sheet wrinkles, and Kuhn's estimate for the real sheet: its shear
/// stress τ(x) from the shear-lag theory against its shear buckling stress τ_cr, and his
/// diagonal-tension factor k. A membrane (τ_cr = 0) between longitudinal stiffeners has nothing
/// to react the transverse pull of a tension field (no uprights; a stiffener without bending
/// stiffness cannot), so as ε → 0 the sheet transfers ever less shear and the limit is a
/// mechanism: the load stays in the exterior stiffener.
///
/// Writes `stiffened_panel_wrinkling.csv` (model, skin, residual, elements, stiffener, x_cm,
/// stress_kg_cm2, wrinkled_points, slack_points; the `kuhn` rows: the shear-lag stresses, the
/// sheet's τ and k, and its shear buckling stress τ_cr), `stiffened_panel_wrinkling_points.csv` (the finest ε = 1e-3 half panel
/// from above) and the PNG, drawn from the two CSVs.
pub fn stiffened_panel_wrinkling(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    use super::tension_view::{top_view_table, wrinkle_rays};
    use crate::exact::shear_lag::{diagonal_tension_factor, shear_buckling_stress};
    use crate::scenes::panel::{run_with, Skin};
    let p = Params::paper();
    let kuhn = p.kuhn().map_err(|e| scene(e.into()))?;
    let tau_cr = shear_buckling_stress(p.young, p.nu, p.thickness, p.half_width);
    let mut t = Table::new(&[
        "model",
        "skin",
        "residual",
        "elements",
        "stiffener",
        "x_cm",
        "stress_kg_cm2",
        "wrinkled_points",
        "slack_points",
    ]);
    let empty = || Cell::from("");
    let fe_model = |elements: usize, residual: Option<f64>| match residual {
        None => format!("tri-{elements}-plain"),
        Some(residual) => format!("tri-{elements}-wrinkling-eps{residual:e}"),
    };
    for i in 0..=100 {
        let x = p.length * i as f64 / 100.0;
        let tau = kuhn.shear_stress(x);
        for (what, v) in [
            ("exterior", kuhn.edge_stress(x)),
            ("centre", kuhn.centre_stress(x)),
            ("sheet shear", tau),
            (
                "diagonal tension factor",
                diagonal_tension_factor(tau, tau_cr),
            ),
        ] {
            t.push(vec![
                "kuhn".into(),
                "shear-lag theory".into(),
                empty(),
                empty(),
                what.into(),
                x.into(),
                v.into(),
                empty(),
                empty(),
            ])?;
        }
    }
    let mut last = None;
    for (nx, ny) in WRINKLING_MESHES {
        let skins = std::iter::once(Skin::Plain).chain(
            RESIDUALS
                .iter()
                .map(|&residual| Skin::Wrinkling { residual }),
        );
        for skin in skins {
            let r = run_with::<f64>(&p, nx, ny, skin).map_err(scene)?;
            let (name, residual, model) = match skin {
                Skin::Plain => ("plain", empty(), fe_model(r.elements, None)),
                Skin::Wrinkling { residual } => (
                    "wrinkling",
                    Cell::from(residual),
                    fe_model(r.elements, Some(residual)),
                ),
            };
            for (stiffener, pts) in [("exterior", &r.exterior), ("centre", &r.centre)] {
                for &(x, s) in pts {
                    t.push(vec![
                        model.as_str().into(),
                        name.into(),
                        residual.clone(),
                        r.elements.into(),
                        stiffener.into(),
                        x.into(),
                        s.into(),
                        r.wrinkled.into(),
                        r.slack.into(),
                    ])?;
                }
            }
            if skin == (Skin::Wrinkling { residual: 1e-3 }) {
                last = Some(((nx, ny), r));
            }
        }
    }
    // the real sheet's shear buckling stress, the level its shear is read against
    let buckling = "plate shear buckling, k_s = 5.35";
    for x in [0.0, p.length] {
        t.push(vec![
            "kuhn".into(),
            buckling.into(),
            empty(),
            empty(),
            "shear buckling stress".into(),
            x.into(),
            tau_cr.into(),
            empty(),
            empty(),
        ])?;
    }
    let ((nx, ny), wrinkled) = last.expect("an ε = 1e-3 run");
    let mesh = crate::mesh::Mesh::<f64>::rectangle(p.length, p.half_width, nx, ny)
        .map_err(|e| scene(e.into()))?;
    let top = top_view_table(&mesh, &wrinkled.positions, &wrinkled.census, "cm")?;
    write_csv(&dir.join("stiffened_panel_wrinkling.csv"), &t)?;
    write_csv(&dir.join("stiffened_panel_wrinkling_points.csv"), &top)?;
    let t = &t;
    let rows = |stiffener: &'static str, keep: &dyn Fn(&[Cell]) -> bool| {
        t.points("x_cm", "stress_kg_cm2", |r| {
            t.text(r, "stiffener") == Some(stiffener) && keep(r)
        })
    };
    let fe = |elements: usize, residual: Option<f64>| {
        move |r: &[Cell]| {
            t.num(r, "elements") == Some(elements as f64) && t.num(r, "residual") == residual
        }
    };
    let is_kuhn = |r: &[Cell]| t.text(r, "model") == Some("kuhn");
    // one model's rows of one stiffener, naming both
    let drawn = |label: String, model: &str, stiffener: &'static str, style| {
        Series::new(
            label,
            rows(stiffener, &|r| t.text(r, "model") == Some(model)),
            style,
        )
        .of_groups([model, stiffener])
    };
    let stiffener_chart = |stiffener: &'static str, title: String| {
        let (coarse, fine) = (4 * 48 * 8, 4 * 96 * 16);
        let mut c = Chart::with_series(
            title,
            "distance x from the fixed edge (cm)",
            format!("normal stress in {stiffener} stiffener (kg/cm²)"),
            vec![
                drawn(
                    "Kuhn, shear-lag theory (sheet in shear)".into(),
                    "kuhn",
                    stiffener,
                    Style::Dashed,
                ),
                drawn(
                    format!("FE {fine}, plain sheet"),
                    &fe_model(fine, None),
                    stiffener,
                    Style::Line,
                ),
                drawn(
                    format!("FE {fine}, wrinkling sheet, eps = 1e-2"),
                    &fe_model(fine, Some(1e-2)),
                    stiffener,
                    Style::Line,
                ),
                drawn(
                    format!("FE {fine}, wrinkling sheet, eps = 1e-3"),
                    &fe_model(fine, Some(1e-3)),
                    stiffener,
                    Style::Line,
                ),
                drawn(
                    format!("FE {coarse}, wrinkling sheet, eps = 1e-3"),
                    &fe_model(coarse, Some(1e-3)),
                    stiffener,
                    Style::Dashed,
                ),
            ],
        );
        c.x_range = Some((0.0, p.length));
        c
    };
    let ext = stiffener_chart(
        "exterior",
        format!("Exterior stiffener, load {} kg at x = L", p.load),
    );
    let cen = stiffener_chart("centre", "Centre stiffener".into());
    let mut shear = Chart::with_series(
        format!("Kuhn: the real sheet's shear against its buckling stress {tau_cr:.0} kg/cm²"),
        "distance x from the fixed edge (cm)",
        "kg/cm² (k: x 1000)",
        vec![
            drawn(
                "sheet shear stress tau (shear-lag theory)".into(),
                "kuhn",
                "sheet shear",
                Style::Line,
            ),
            Series::new(
                "shear buckling stress tau_cr (k_s = 5.35, t/b = 0.01)",
                rows("shear buckling stress", &is_kuhn),
                Style::Dashed,
            )
            .of_groups(["kuhn", buckling]),
            Series::new(
                "1000 k, diagonal-tension factor tanh(log10(tau/tau_cr)/2)",
                rows("diagonal tension factor", &is_kuhn)
                    .into_iter()
                    .map(|(x, k)| (x, 1e3 * k))
                    .collect(),
                Style::Line,
            )
            .of_groups(["kuhn", "diagonal tension factor"]),
        ],
    );
    shear.x_range = Some((0.0, p.length));
    let rays = wrinkle_rays(&top, "cm", 0.8 * p.half_width / ny as f64);
    let outline = top.points("x_cm", "y_cm", |r| top.text(r, "kind") == Some("outline"));
    let mut view = Chart::with_series(
        format!(
            "Relaxed sheet, eps = 1e-3: {} of {} triangles wrinkled, {} slack",
            wrinkled.wrinkled,
            2 * nx * ny,
            wrinkled.slack
        ),
        "x (cm), fixed edge at 0, load at L",
        "y (cm), centre line at 0",
        vec![
            Series::new("half panel (deformed)", outline, Style::Dashed).of_group("outline"),
            Series::new("wrinkle direction (tension ray)", rays, Style::Line)
                .of_groups(["triangle", "wrinkled"]),
            Series::new(
                "slack triangle",
                top.points("x_cm", "y_cm", |r| top.text(r, "state") == Some("slack")),
                Style::Markers,
            )
            .of_groups(["triangle", "slack"]),
        ],
    );
    view.equal_aspect = true;
    write_figure(
        &dir.join("stiffened_panel_wrinkling.png"),
        &[ext, cen, shear, view],
        2,
        &[t, &top],
    )?;
    let tau_max = kuhn.shear_stress(p.length);
    let fine = 4 * 96 * 16;
    let at =
        |residual: Option<f64>, x: f64| panel::stress_at(&rows("exterior", &fe(fine, residual)), x);
    let mut out = vec![Comparison::new(
        "stiffened_panel_wrinkling",
        format!("Kuhn k at the load (tau {tau_max:.0}, tau_cr {tau_cr:.0} kg/cm²)"),
        None,
        diagonal_tension_factor(tau_max, tau_cr),
    )];
    for x in [p.length / 3.0, p.length * 2.0 / 3.0] {
        for (name, residual) in [("plain", None), ("eps 1e-3", Some(1e-3))] {
            out.push(Comparison::new(
                "stiffened_panel_wrinkling",
                format!("exterior stiffener at x = {x:.1} cm, {name} sheet, kg/cm²"),
                Some(kuhn.edge_stress(x)),
                at(residual, x),
            ));
        }
    }
    Ok(out)
}
