//! Figures of the history-dependent membrane materials: the aluminium membrane (Oden & Kubitza
//! §6.2, Fig. 8) and the Voigt membranes (§4.2).
use super::{Comparison, FigureError};
use crate::exact::pressurised_membrane::{foppl_square_coefficient, hencky_circle};
use crate::report::{write_csv, write_figure, Cell, Chart, Series, Style, Table};
use crate::scenes::aluminium::{self, first_yield, path, Load, Params};
use crate::scenes::SceneError;
use std::path::Path;

/// Quarter meshes of the aluminium study (n × n cells; 8n² triangles in the whole sheet).
pub const ALUMINIUM_MESHES: [usize; 4] = [4, 8, 16, 32];

fn exact(e: crate::exact::ExactError) -> FigureError {
    FigureError::Scene(SceneError::Exact(e))
}

/// Fig. 8 drawn from the rows of `aluminium_membrane.csv` (`paths`) and
/// `aluminium_first_yield.csv` (`yields`): left, pressure against centre deflection — the
/// elastic and plastic paths of the finest mesh, the dead-pressure path, Föppl's and Hencky's
/// curves and the first yield of every mesh where it happens; right, what the left panel cannot
/// separate: each path's centre deflection minus the finest mesh's at the same pressure (the
/// dead path minus the follower one on its own mesh).
fn aluminium_charts(paths: &Table, yields: &Table, p_end: f64) -> Vec<Chart> {
    let curve = |model: &str| -> Vec<(f64, f64)> {
        paths.points("centre_deflection_cm", "pressure_kg_cm2", |r| {
            paths.text(r, "model") == Some(model)
        })
    };
    let models: Vec<String> = paths
        .rows
        .iter()
        .filter_map(|r| paths.text(r, "model"))
        .fold(Vec::new(), |mut m, name| {
            if !m.iter().any(|x| x == name) {
                m.push(name.to_string());
            }
            m
        });
    let finest = |kind: &str| {
        models
            .iter()
            .filter(|m| m.starts_with(kind) && !m.ends_with("-dead"))
            .max_by_key(|m| m.rsplit('-').next().and_then(|n| n.parse::<usize>().ok()))
            .cloned()
    };
    let (Some(elastic), Some(plastic)) = (finest("elastic-"), finest("plastic-")) else {
        return Vec::new();
    };
    let dead = models.iter().find(|m| m.ends_with("-dead")).cloned();
    let mut left = Vec::new();
    left.push(Series::new(elastic.clone(), curve(&elastic), Style::Dashed));
    left.push(Series::new(plastic.clone(), curve(&plastic), Style::Line));
    if let Some(d) = &dead {
        left.push(Series::new(format!("{d} pressure"), curve(d), Style::Dashed).of_group(d));
    }
    for name in ["foppl", "hencky"] {
        left.push(
            Series::new(
                format!("{name} (elastic closed form)"),
                curve(name),
                Style::Line,
            )
            .of_group(name),
        );
    }
    for row in &yields.rows {
        let (Some(model), Some(p), Some(w)) = (
            yields.text(row, "model"),
            yields.num(row, "pressure_kg_cm2"),
            yields.num(row, "centre_deflection_cm"),
        ) else {
            continue;
        };
        let at = match yields.text(row, "location") {
            Some(l) if l.contains("r=") => l
                .split("r=")
                .nth(1)
                .and_then(|r| r.split(' ').next())
                .map_or(String::new(), |r| format!(" at r = {r} cm")),
            Some(l) => format!(" at the {l}"),
            None => String::new(),
        };
        left.push(
            Series::new(
                format!("first yield, {model}: {p:.3} kg/cm²{at}"),
                vec![(w, p)],
                Style::Markers,
            )
            .of_group(model),
        );
    }
    let mut c = Chart::with_series(
        "Square aluminium membrane, Oden & Kubitza Fig. 8",
        "centre deflection (cm)",
        "pressure (kg/cm²)",
        left,
    );
    c.y_range = Some((0.0, p_end * 1.02));
    // deflection differences at equal pressure, by linear interpolation of the reference path
    let minus = |of: &[(f64, f64)], reference: &[(f64, f64)]| -> Vec<(f64, f64)> {
        of.iter()
            .filter_map(|&(w, p)| {
                let k = reference
                    .windows(2)
                    .position(|q| q[0].1 <= p && p <= q[1].1)?;
                let (a, b) = (reference[k], reference[k + 1]);
                let s = if b.1 > a.1 {
                    (p - a.1) / (b.1 - a.1)
                } else {
                    0.0
                };
                Some((p, w - (a.0 + s * (b.0 - a.0))))
            })
            .collect()
    };
    let mut right = Vec::new();
    for (kind, finest_path, style) in [
        ("elastic-", &elastic, Style::Dashed),
        ("plastic-", &plastic, Style::LineMarkers),
    ] {
        let reference = curve(finest_path);
        for m in models
            .iter()
            .filter(|m| m.starts_with(kind) && !m.ends_with("-dead") && *m != finest_path)
        {
            right.push(
                Series::new(
                    format!("{m} − {finest_path}"),
                    minus(&curve(m), &reference),
                    style,
                )
                .of_group(m.as_str()),
            );
        }
    }
    if let Some(d) = &dead {
        let mesh = d.trim_end_matches("-dead");
        right.push(
            Series::new(
                format!("{d} − {mesh} (follower)"),
                minus(&curve(d), &curve(mesh)),
                Style::Line,
            )
            .of_group(d.as_str()),
        );
    }
    let mut r = Chart::with_series(
        "Mesh convergence and dead against follower pressure",
        "pressure (kg/cm²)",
        "centre deflection difference (cm)",
        right,
    );
    r.x_range = Some((0.0, p_end * 1.02));
    vec![c, r]
}

/// §6.2, Fig. 8: centre deflection against pressure, elastic and elasto-plastic on a mesh
/// sequence, with Föppl's (one-term energy solution, square) and Hencky's (exact, inscribed
/// circle) membrane curves; the first yield on every mesh; dead against follower pressure.
pub fn aluminium_membrane(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = Params::paper();
    let a = p.side / 2.0;
    // first yield on the finest mesh sets the pressure range: to 3× first yield
    let mut yields = Vec::new();
    for n in ALUMINIUM_MESHES {
        yields.push(first_yield::<f64>(&p, n, 50.0)?);
    }
    let py = yields.last().expect("meshes").pressure;
    let p_end = 3.0 * py;
    let mut t = Table::new(&["model", "pressure_kg_cm2", "centre_deflection_cm"]);
    let mut plastic_end = Vec::new();
    let mut elastic_end = Vec::new();
    let mut fe_coefficient = 0.0;
    for n in ALUMINIUM_MESHES {
        for plastic in [false, true] {
            let (dp, name) = if plastic {
                (
                    path(&p, n, p.plastic::<f64>()?, p_end, Load::Follower)?.0,
                    "plastic",
                )
            } else {
                (
                    path(&p, n, p.elastic::<f64>()?, p_end, Load::Follower)?.0,
                    "elastic",
                )
            };
            let model = format!("{name}-{}", dp.elements);
            for &(pr, w) in &dp.points {
                t.push(vec![Cell::from(model.as_str()), pr.into(), w.into()])?;
            }
            let w_end = dp.points.last().expect("points").1;
            if plastic {
                plastic_end.push((dp.elements, w_end));
            } else {
                elastic_end.push((dp.elements, w_end));
                fe_coefficient = w_end / p.deflection_scale(p_end);
            }
        }
    }
    let c_f = foppl_square_coefficient(p.nu).map_err(exact)?;
    let hc = hencky_circle(p.nu).map_err(exact)?;
    let grid: Vec<f64> = (0..=60)
        .map(|k| p_end * (k as f64 / 60.0).powi(2))
        .collect();
    for (name, c) in [("foppl", c_f), ("hencky", hc.deflection)] {
        let pts: Vec<(f64, f64)> = grid
            .iter()
            .map(|&pr| (pr, c * p.deflection_scale(pr)))
            .collect();
        for &(pr, w) in &pts {
            t.push(vec![Cell::from(name), pr.into(), w.into()])?;
        }
    }
    // dead pressure beside follower on the 16 × 16 mesh (whose follower path is the sequence's)
    let n_dead = 16;
    let (dead, _) = path(&p, n_dead, p.plastic::<f64>()?, p_end, Load::Dead)?;
    let dead_model = format!("plastic-{}-dead", dead.elements);
    for &(pr, w) in &dead.points {
        t.push(vec![Cell::from(dead_model.as_str()), pr.into(), w.into()])?;
    }
    write_csv(&dir.join("aluminium_membrane.csv"), &t)?;

    let mut ty = Table::new(&[
        "model",
        "pressure_kg_cm2",
        "centre_deflection_cm",
        "location",
    ]);
    for y in &yields {
        let (x0, y0) = y.location;
        let r = (x0 * x0 + y0 * y0).sqrt();
        ty.push(vec![
            Cell::from(format!("elastic-{}", y.elements).as_str()),
            y.pressure.into(),
            y.deflection.into(),
            Cell::from(
                format!(
                    "triangle centroid x={x0:.3} y={y0:.3} cm (r={r:.3} cm from centre; centre triangle at {:.3} sigma_y)",
                    y.centre_ratio
                )
                .as_str(),
            ),
        ])?;
    }
    // Hencky's circle yields first at its centre (equibiaxial, σ = n(0) (E p² a²/h²)^{1/3})
    let p_hencky =
        p.thickness * (p.yield_stress / hc.centre_stress).powf(1.5) / (a * p.young.sqrt());
    ty.push(vec![
        Cell::from("hencky"),
        p_hencky.into(),
        (hc.deflection * p.deflection_scale(p_hencky)).into(),
        Cell::from("centre"),
    ])?;
    write_csv(&dir.join("aluminium_first_yield.csv"), &ty)?;
    write_figure(
        &dir.join("aluminium_membrane.png"),
        &aluminium_charts(&t, &ty, p_end),
        2,
        &[&t, &ty],
    )?;

    let fine = yields.last().expect("meshes");
    let w_dead = dead.points.last().expect("points").1;
    let w_foll = plastic_end
        .iter()
        .find(|(elements, _)| *elements == dead.elements)
        .expect("the dead-pressure mesh is one of the sequence")
        .1;
    let (ne, we) = *elastic_end.last().expect("meshes");
    let (np, wp) = *plastic_end.last().expect("meshes");
    Ok(vec![
        Comparison::new(
            "aluminium_membrane",
            format!("first-yield pressure, {} triangles, kg/cm²", fine.elements),
            None,
            fine.pressure,
        ),
        Comparison::new(
            "aluminium_membrane",
            format!(
                "first yield: distance of the yielding triangle from the centre, {} triangles, cm",
                fine.elements
            ),
            None,
            (fine.location.0.powi(2) + fine.location.1.powi(2)).sqrt(),
        ),
        Comparison::new(
            "aluminium_membrane",
            format!("elastic w0/(a (pa/Eh)^1/3), {ne} triangles vs Föppl one-term"),
            Some(c_f),
            fe_coefficient,
        ),
        Comparison::new(
            "aluminium_membrane",
            format!("elastic w0/(a (pa/Eh)^1/3), {ne} triangles vs Hencky circle"),
            Some(hc.deflection),
            fe_coefficient,
        ),
        Comparison::new(
            "aluminium_membrane",
            format!("centre deflection at 3 p_y, plastic/elastic, {np} triangles"),
            None,
            wp / we,
        ),
        Comparison::new(
            "aluminium_membrane",
            format!(
                "centre deflection at 3 p_y, dead/follower − 1, {} triangles",
                dead.elements
            ),
            None,
            w_dead / w_foll - 1.0,
        ),
    ])
}

/// Reference quantities the scene tests use: (Föppl, Hencky) coefficients for ν of the paper.
pub fn aluminium_reference_coefficients() -> Result<(f64, f64), FigureError> {
    let nu = aluminium::Params::paper().nu;
    Ok((
        foppl_square_coefficient(nu).map_err(exact)?,
        hencky_circle(nu).map_err(exact)?.deflection,
    ))
}

/// (time, strain) of one model of `voigt_creep.csv`.
fn strain(t: &Table, model: &str) -> Vec<(f64, f64)> {
    t.group_points("model", model, "time_s", "strain")
}

/// (time, strain / `scale`) of one model of `voigt_creep.csv`.
fn normalised(t: &Table, model: &str, scale: f64) -> Vec<(f64, f64)> {
    strain(t, model)
        .into_iter()
        .map(|(x, y)| (x, y / scale))
        .collect()
}

/// §4.2: creep of Voigt membranes — the sheet under a small and a large dead stress against the
/// Kelvin–Voigt closed form and the large-strain ODE, and a Mooney balloon creeping to its
/// inflated equilibrium. CSV `voigt_creep.csv`: model,time_s,strain.
pub fn voigt_creep(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    use crate::scenes::voigt::{balloon_creep, sheet_creep, SheetParams};
    let sp = SheetParams::standard();
    let small = sp.young * 1e-4;
    let large = sp.young * 0.3;
    let mut t = Table::new(&["model", "time_s", "strain"]);
    let mut charts = Vec::new();
    let mut rows = Vec::new();
    // small strain: FE against the closed form
    let fe = sheet_creep::<f64>(&sp, small)?;
    let inf_small = small / sp.young;
    let mut worst: f64 = 0.0;
    for &(tt, e) in &fe.points {
        t.push(vec![Cell::from("sheet-small"), tt.into(), e.into()])?;
        worst = worst.max((e - sp.closed_form(small, tt)).abs() / inf_small);
    }
    let grid: Vec<f64> = (0..=120).map(|k| sp.t_end * k as f64 / 120.0).collect();
    for &tt in &grid {
        t.push(vec![
            Cell::from("kelvin-voigt-closed-form"),
            tt.into(),
            sp.closed_form(small, tt).into(),
        ])?;
    }
    rows.push(Comparison::new(
        "voigt_creep",
        "sheet, small strain: max |E11 − closed form| / E11(∞) (backward Euler, 60 steps/decade)",
        None,
        worst,
    ));
    charts.push(Chart::with_series(
        "Voigt sheet, dead stress 1e-4 E held from t = 0",
        "time (s)",
        "E11 / (P/E)",
        vec![
            Series::new(
                "FE, 4 CST",
                normalised(&t, "sheet-small", inf_small),
                Style::Markers,
            )
            .of_group("sheet-small"),
            Series::new(
                "Kelvin-Voigt closed form 1 - exp(-t/tau)",
                normalised(&t, "kelvin-voigt-closed-form", inf_small),
                Style::Line,
            )
            .of_group("kelvin-voigt-closed-form"),
        ],
    ));
    // large strain: FE against the ODE
    let fe_l = sheet_creep::<f64>(&sp, large)?;
    let times: Vec<f64> = fe_l.points.iter().map(|p| p.0).collect();
    let ode = sp.large_strain(large, &times);
    let e_inf = *sp
        .large_strain(large, &[20.0 * sp.tau])
        .last()
        .expect("one");
    let mut worst_l: f64 = 0.0;
    for (&(tt, e), &r) in fe_l.points.iter().zip(&ode) {
        t.push(vec![Cell::from("sheet-large"), tt.into(), e.into()])?;
        t.push(vec![Cell::from("large-strain-ode"), tt.into(), r.into()])?;
        worst_l = worst_l.max((e - r).abs() / e_inf);
    }
    for &tt in &grid {
        t.push(vec![
            Cell::from("small-strain-closed-form-large-load"),
            tt.into(),
            sp.closed_form(large, tt).into(),
        ])?;
    }
    rows.push(Comparison::new(
        "voigt_creep",
        "sheet, large strain: max |E11 − ODE| / E11(∞)",
        None,
        worst_l,
    ));
    rows.push(Comparison::new(
        "voigt_creep",
        "sheet, large strain: final E11 (ODE equilibrium as reference)",
        Some(e_inf),
        fe_l.points.last().expect("points").1,
    ));
    charts.push(Chart::with_series(
        "Voigt sheet, dead nominal stress 0.3 E held from t = 0",
        "time (s)",
        "E11",
        vec![
            Series::new("FE", strain(&t, "sheet-large"), Style::Markers).of_group("sheet-large"),
            Series::new(
                "large-strain ODE",
                strain(&t, "large-strain-ode"),
                Style::Line,
            )
            .of_group("large-strain-ode"),
            Series::new(
                "small-strain closed form",
                strain(&t, "small-strain-closed-form-large-load"),
                Style::Dashed,
            )
            .of_group("small-strain-closed-form-large-load"),
        ],
    ));
    // the balloon creeping to its inflated equilibrium
    let bp = crate::scenes::balloon::Params::standard();
    let (bc, e_star) = balloon_creep::<f64>(&bp, 10.0, 0.7, 200.0)?;
    for &(tt, e) in &bc.points {
        t.push(vec![Cell::from("balloon"), tt.into(), e.into()])?;
    }
    for tt in [0.0, 200.0] {
        t.push(vec![
            Cell::from("balloon-equilibrium"),
            tt.into(),
            e_star.into(),
        ])?;
    }
    rows.push(Comparison::new(
        "voigt_creep",
        "Mooney balloon at 0.7 p_max: hoop E at t = 20 tau (closed-form equilibrium)",
        Some(e_star),
        bc.points.last().expect("points").1,
    ));
    charts.push(Chart::with_series(
        "Voigt-Mooney balloon, 0.7 p_max held from t = 0 (tau = 10 s)",
        "time (s)",
        "equatorial hoop E",
        vec![
            Series::new("FE, 32 frusta", strain(&t, "balloon"), Style::LineMarkers)
                .of_group("balloon"),
            Series::new(
                "inflated equilibrium (closed form)",
                strain(&t, "balloon-equilibrium"),
                Style::Dashed,
            )
            .of_group("balloon-equilibrium"),
        ],
    ));
    write_csv(&dir.join("voigt_creep.csv"), &t)?;
    write_figure(&dir.join("voigt_creep.png"), &charts, 3, &[&t])?;
    Ok(rows)
}
