//! §6.1 stiffened panel as a figure (Oden & Kubitza Fig. 5c): the normal stress in the exterior
//! stiffener against the distance from the fixed edge, for a mesh sequence, against Kuhn's
//! shear-lag theory. Writes `stiffened_panel.csv` (model, x_cm, stiffener_stress_kg_cm2; the
//! `kuhn` rows beside `tri-<elements>`) and `stiffened_panel.png`.
use super::{Comparison, FigureError};
use crate::report::{write_csv, write_png_grid, Cell, Chart, Series, Style, Table};
use crate::scenes::panel::{self, PanelError, Params, MESHES};
use crate::scenes::SceneError;
use std::path::Path;

fn scene(e: PanelError) -> FigureError {
    FigureError::Scene(SceneError::Path(format!("stiffened_panel: {e}")))
}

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
    let kuhn_centre: Vec<(f64, f64)> = kuhn_pts
        .iter()
        .map(|&(x, _)| (x, kuhn.centre_stress(x)))
        .collect();
    let mut runs = Vec::new();
    for (nx, ny) in MESHES {
        let r = panel::run::<f64>(&p, nx, ny).map_err(scene)?;
        for &(x, s) in &r.exterior {
            t.push(vec![Cell::from(r.model.as_str()), x.into(), s.into()])?;
        }
        runs.push(r);
    }
    write_csv(&dir.join("stiffened_panel.csv"), &t)?;
    let style = |k: usize| {
        if k + 1 == MESHES.len() {
            Style::Line
        } else {
            Style::LineMarkers
        }
    };
    let shown = [0usize, 1, MESHES.len() - 1];
    let mut ext = vec![Series::new(
        "Kuhn, shear-lag theory (two-stringer substitute)",
        kuhn_pts.clone(),
        Style::Dashed,
    )];
    let mut cen = vec![Series::new(
        "Kuhn, shear-lag theory",
        kuhn_centre,
        Style::Dashed,
    )];
    for &k in &shown {
        let r = &runs[k];
        let label = format!("FE {} triangles + bars", r.elements);
        ext.push(Series::new(label.clone(), r.exterior.clone(), style(k)));
        cen.push(Series::new(label, r.centre.clone(), style(k)));
    }
    ext.push(Series::new(
        "load / stiffener area at x = L",
        vec![(p.length, p.load / p.edge_area)],
        Style::Markers,
    ));
    let mut a = Chart::with_series(
        format!(
            "Exterior stiffener ({} cm², load {} kg at x = {} cm)",
            p.edge_area, p.load, p.length
        ),
        "distance x from the fixed edge (cm)",
        "normal stress in exterior stiffener (kg/cm²)",
        ext,
    );
    a.x_range = Some((0.0, p.length));
    let mut b = Chart::with_series(
        format!("Centre stiffener ({} cm²)", p.centre_area),
        "distance x from the fixed edge (cm)",
        "normal stress in centre stiffener (kg/cm²)",
        cen,
    );
    b.x_range = Some((0.0, p.length));
    write_png_grid(&dir.join("stiffened_panel.png"), &[a, b], 2)?;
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
