//! The dynamics figures (Oden & Kubitza §3, Eqs. 31–33): the prestressed disk against the Bessel
//! zeros, the inflated §6.4 disk's modes against pressure, the balloon's breathing mode through
//! its pressure maximum.
use super::{Comparison, FigureError};
use crate::exact::balloon::balloon_pressure_maximum;
use crate::report::{write_csv, write_figure, Cell, Chart, Series, Style, Table};
use crate::scenes::balloon;
use crate::scenes::modes::{
    balloon_modes as balloon_scene, inflated_disk_axisym, inflated_disk_sector, prestressed_disk,
    InflatedModes, InflatedParams, PrestressModel, PrestressParams, PrestressRun,
};
use std::path::Path;

/// The prestressed-disk models of the figure (axisymmetric and whole-disk triangles).
pub const PRESTRESS_MODELS: [PrestressModel; 7] = [
    PrestressModel::Axisym(10),
    PrestressModel::Axisym(20),
    PrestressModel::Axisym(40),
    PrestressModel::Axisym(80),
    PrestressModel::Disk { rings: 6 },
    PrestressModel::Disk { rings: 12 },
    PrestressModel::Disk { rings: 24 },
];

/// Transverse modes wanted of a model.
pub fn prestress_wanted(m: PrestressModel) -> usize {
    match m {
        PrestressModel::Axisym(_) => 4,
        PrestressModel::Disk { .. } => 12,
    }
}

/// `prestressed_disk_modes`: ω_mn of the stretched clamped disk against the Bessel zeros.
pub fn prestressed_disk_modes(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = PrestressParams::standard();
    let runs: Vec<PrestressRun> = PRESTRESS_MODELS
        .iter()
        .map(|&m| prestressed_disk::<f64>(&p, m, prestress_wanted(m)))
        .collect::<Result<_, _>>()?;
    let mut t = Table::new(&[
        "model",
        "mode",
        "omega_rad_s",
        "omega_exact_rad_s",
        "unknowns",
    ]);
    for r in &runs {
        for row in &r.rows {
            t.push(vec![
                Cell::from(r.model.as_str()),
                Cell::from(row.name()),
                row.omega.into(),
                row.omega_exact.into(),
                Cell::Int(r.unknowns as i64),
            ])?;
        }
    }
    write_csv(&dir.join("prestressed_disk_modes.csv"), &t)?;
    // panel 1: the finest models' frequencies against the exact ones
    let finest_axi = &runs[3];
    let finest_tri = &runs[6];
    let exact_pts: Vec<(f64, f64)> = finest_tri
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| (i as f64 + 1.0, r.omega_exact))
        .collect();
    let tri_pts: Vec<(f64, f64)> = finest_tri
        .rows
        .iter()
        .enumerate()
        .map(|(i, r)| (i as f64 + 1.0, r.omega))
        .collect();
    let axi_pts: Vec<(f64, f64)> = finest_axi
        .rows
        .iter()
        .filter_map(|r| {
            let i = finest_tri
                .rows
                .iter()
                .position(|q| q.m == 0 && q.n == r.n)?;
            Some((i as f64 + 1.0, r.omega))
        })
        .collect();
    let mut c1 = Chart::with_series(
        "Stretched (1.2) clamped Mooney disk: transverse modes",
        "mode number (ascending; pairs m > 0 twice)",
        "omega (rad/s)",
        vec![
            Series::new("exact j_mn/a sqrt(T/rho_a)", exact_pts, Style::Markers)
                .of_groups([finest_tri.model.as_str(), "omega_exact_rad_s"]),
            Series::new(
                format!("{} triangles", finest_tri.model),
                tri_pts,
                Style::LineMarkers,
            )
            .of_groups([finest_tri.model.as_str(), "omega_rad_s"]),
            Series::new(
                format!("{} (m = 0)", finest_axi.model),
                axi_pts,
                Style::Markers,
            )
            .of_group(finest_axi.model.as_str()),
        ],
    );
    c1.y_range = None;
    // panel 2: convergence of the relative error with the unknowns
    let mut conv = Vec::new();
    for name in ["m0n1", "m0n2", "m1n1", "m2n1"] {
        for kind in ["axisym", "disk"] {
            // |ω/ω_exact − 1| of the mode's rows of the kind's models, against their unknowns
            let pts: Vec<(f64, f64)> = t
                .rows
                .iter()
                .filter(|r| {
                    t.text(r, "mode") == Some(name)
                        && t.text(r, "model").is_some_and(|m| m.starts_with(kind))
                })
                .filter_map(|r| {
                    let (w, we) = (t.num(r, "omega_rad_s")?, t.num(r, "omega_exact_rad_s")?);
                    Some((t.num(r, "unknowns")?, ((w - we) / we).abs()))
                })
                .collect();
            if !pts.is_empty() {
                conv.push(
                    Series::new(format!("{kind} {name}"), pts, Style::LineMarkers).of_group(name),
                );
            }
        }
    }
    let mut c2 = Chart::with_series(
        "Mesh convergence",
        "free unknowns",
        "|omega/omega_exact - 1|",
        conv,
    );
    c2.log_x = true;
    c2.log_y = true;
    write_figure(&dir.join("prestressed_disk_modes.png"), &[c1, c2], 2, &[&t])?;
    let mut out = Vec::new();
    for r in [finest_axi, finest_tri] {
        for row in r.rows.iter().take(3) {
            out.push(Comparison::new(
                "prestressed_disk_modes",
                format!("{} {} omega rad/s", r.model, row.name()),
                Some(row.omega_exact),
                row.omega,
            ));
        }
    }
    Ok(out)
}

/// The axisymmetric mesh sizes of the inflated-disk study.
pub const INFLATED_AXISYM: [usize; 3] = [100, 200, 400];
/// Rings of the 30° segment model.
pub const INFLATED_SECTOR_RINGS: usize = 16;

/// All models of `inflated_disk_modes`.
pub fn inflated_runs() -> Result<Vec<InflatedModes>, FigureError> {
    let ip = InflatedParams::standard();
    let mut runs = Vec::new();
    for n in INFLATED_AXISYM {
        runs.push(inflated_disk_axisym::<f64>(&ip, n)?);
    }
    runs.push(inflated_disk_sector::<f64>(
        &ip,
        INFLATED_SECTOR_RINGS,
        ip.count,
    )?);
    Ok(runs)
}

/// `inflated_disk_modes`: the §6.4 disk's lowest modes at five pressures.
pub fn inflated_disk_modes(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let runs = inflated_runs()?;
    let mut t = Table::new(&[
        "model",
        "pressure_kg_cm2",
        "mode",
        "omega_rad_s",
        "omega_no_load_stiffness_rad_s",
        "omega_symmetrized_rad_s",
        "asymmetry_k",
    ]);
    for r in &runs {
        for pm in &r.pressures {
            for (i, w) in pm.omega.iter().enumerate() {
                t.push(vec![
                    Cell::from(r.model.as_str()),
                    pm.pressure.into(),
                    Cell::Int(i as i64 + 1),
                    (*w).into(),
                    pm.omega_no_load_stiffness[i].into(),
                    pm.omega_symmetrized[i].into(),
                    pm.asymmetry.into(),
                ])?;
            }
        }
    }
    write_csv(&dir.join("inflated_disk_modes.csv"), &t)?;
    let fine = runs
        .iter()
        .rev()
        .find(|r| r.model.starts_with("axisym"))
        .expect("axisym run");
    let count = fine.pressures[0].omega.len();
    let of_mode = |model: &str, mode: usize, y: &str| {
        t.points("pressure_kg_cm2", y, |r| {
            t.text(r, "model") == Some(model) && t.num(r, "mode") == Some(mode as f64)
        })
    };
    let mut s1 = Vec::new();
    for mode in 1..=count {
        s1.push(
            Series::new(
                format!("{} mode {mode}", fine.model),
                of_mode(&fine.model, mode, "omega_rad_s"),
                Style::LineMarkers,
            )
            .of_groups([fine.model.clone(), format!("mode={mode}")]),
        );
    }
    for r in runs.iter().filter(|r| r.model != fine.model) {
        s1.push(
            Series::new(
                format!("{} (all modes)", r.model),
                t.group_points("model", &r.model, "pressure_kg_cm2", "omega_rad_s"),
                Style::Markers,
            )
            .of_group(r.model.as_str()),
        );
    }
    let c1 = Chart::with_series(
        "Inflated disk (Sec. 6.4): lowest frequencies, gas pressure constant",
        "pressure (kg/cm2)",
        "omega (rad/s)",
        s1,
    );
    // panel 2: the load stiffness's effect, relative: ω of another tangent / ω of the full one
    let relative = |mode: Option<usize>, y: &str| -> Vec<(f64, f64)> {
        t.rows
            .iter()
            .filter(|r| {
                t.text(r, "model") == Some(fine.model.as_str())
                    && mode.is_none_or(|m| t.num(r, "mode") == Some(m as f64))
            })
            .filter_map(|r| {
                let (p, w, other) = (
                    t.num(r, "pressure_kg_cm2")?,
                    t.num(r, "omega_rad_s")?,
                    t.num(r, y)?,
                );
                Some((p, 100.0 * (other / w - 1.0)))
            })
            .collect()
    };
    let mut s2 = Vec::new();
    for mode in 1..=count {
        s2.push(
            Series::new(
                format!("mode {mode}: without load stiffness"),
                relative(Some(mode), "omega_no_load_stiffness_rad_s"),
                Style::LineMarkers,
            )
            .of_groups([
                fine.model.clone(),
                format!("mode={mode}"),
                "omega_no_load_stiffness_rad_s".into(),
            ]),
        );
    }
    s2.push(
        Series::new(
            "symmetrised K (all modes)",
            relative(None, "omega_symmetrized_rad_s"),
            Style::Markers,
        )
        .of_groups([fine.model.as_str(), "omega_symmetrized_rad_s"]),
    );
    let c2 = Chart::with_series(
        format!("{}: change of omega against the full tangent", fine.model),
        "pressure (kg/cm2)",
        "omega / omega_full - 1 (%)",
        s2,
    );
    // panel 3: mode shapes at the highest pressure, as drawn (scaled), in a CSV of their own
    let top = fine.pressures.last().expect("pressures");
    let mut shapes = Table::new(&["model", "pressure_kg_cm2", "curve", "r_cm", "z_cm"]);
    let meridian = format!("deformed meridian, p = {}", top.pressure);
    for &(r, z) in &top.profile {
        shapes.push(vec![
            Cell::from(fine.model.as_str()),
            top.pressure.into(),
            Cell::from(meridian.as_str()),
            r.into(),
            z.into(),
        ])?;
    }
    let mut curves = vec![(meridian.clone(), Style::Line)];
    for (i, sh) in top.shapes.iter().enumerate() {
        let amax = sh
            .iter()
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max)
            .max(1e-300);
        let scale = 0.4 / amax;
        let curve = format!("mode {} (scaled)", i + 1);
        for ((r, z), (dr, dz)) in top.profile.iter().zip(sh) {
            shapes.push(vec![
                Cell::from(fine.model.as_str()),
                top.pressure.into(),
                Cell::from(curve.as_str()),
                (r + scale * dr).into(),
                (z + scale * dz).into(),
            ])?;
        }
        curves.push((curve, Style::Dashed));
    }
    write_csv(&dir.join("inflated_disk_mode_shapes.csv"), &shapes)?;
    let s3 = curves
        .into_iter()
        .map(|(curve, style)| {
            let pts = shapes.group_points("curve", &curve, "r_cm", "z_cm");
            Series::new(curve, pts, style)
        })
        .collect();
    let mut c3 = Chart::with_series(
        format!("{} mode shapes at p = {} kg/cm2", fine.model, top.pressure),
        "r (cm)",
        "z (cm)",
        s3,
    );
    c3.equal_aspect = true;
    write_figure(
        &dir.join("inflated_disk_modes.png"),
        &[c1, c2, c3],
        3,
        &[&t, &shapes],
    )?;
    let mut out = Vec::new();
    for pm in &fine.pressures {
        out.push(Comparison::new(
            "inflated_disk_modes",
            format!("{} p = {} omega1 rad/s", fine.model, pm.pressure),
            None,
            pm.omega[0],
        ));
    }
    Ok(out)
}

/// Density of the balloon rubber, kg·s²/cm⁴.
pub const BALLOON_DENSITY: f64 = 1.0e-6;

/// The rows of `balloon_modes.csv` of one material's breathing points.
fn push_breathing(
    t: &mut Table,
    material: &str,
    pts: &[crate::scenes::modes::BreathingPoint],
) -> Result<(), FigureError> {
    for q in pts {
        t.push(vec![
            Cell::from(material),
            q.stretch.into(),
            q.pressure.into(),
            q.omega2_fe.into(),
            q.omega2_exact.into(),
            q.overlap.into(),
        ])?;
    }
    Ok(())
}

/// `balloon_modes`: the breathing ω² along the inflation path against the closed form.
pub fn balloon_modes(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = balloon::Params::standard();
    // the same scene in f32 beside it (its rows follow the f64 ones in the CSV)
    let (curves, curves32) = rayon::join(
        || balloon_scene::<f64>(&p, BALLOON_DENSITY),
        || balloon_scene::<f32>(&p, BALLOON_DENSITY),
    );
    let (curves, curves32) = (curves?, curves32?);
    let mut t = Table::new(&[
        "material",
        "stretch",
        "pressure_kg_cm2",
        "omega2_fe",
        "omega2_exact",
        "overlap",
    ]);
    let mut s = Vec::new();
    let mut out = Vec::new();
    let mut maxima = Vec::new();
    for (name, pts) in &curves {
        push_breathing(&mut t, name, pts)?;
        let c2 = if *name == "mooney" { p.c2 } else { 0.0 };
        // FE and closed form at the FE's stretches: both columns of the material's rows
        s.push(
            Series::new(
                format!("{name} FE ({} frusta), every 4th state", p.elements),
                t.group_points("material", name, "stretch", "omega2_fe")
                    .into_iter()
                    .step_by(4)
                    .collect(),
                Style::Markers,
            )
            .of_groups([*name, "omega2_fe"]),
        );
        s.push(
            Series::new(
                format!("{name} closed form"),
                t.group_points("material", name, "stretch", "omega2_exact"),
                Style::Line,
            )
            .of_groups([*name, "omega2_exact"]),
        );
        let (lm, pm) = balloon_pressure_maximum(p.c1, c2, p.radius, p.thickness)
            .map_err(crate::scenes::SceneError::from)?;
        if lm.is_finite() {
            maxima.push((name.to_string(), lm, pm));
            // the FE stretch where ω² changes sign
            if let Some(w) = pts
                .windows(2)
                .find(|w| w[0].omega2_fe > 0.0 && w[1].omega2_fe <= 0.0)
            {
                let (a, b) = (&w[0], &w[1]);
                let l0 =
                    a.stretch - a.omega2_fe * (b.stretch - a.stretch) / (b.omega2_fe - a.omega2_fe);
                out.push(Comparison::new(
                    "balloon_modes",
                    format!("{name} stretch where omega2 = 0"),
                    Some(lm),
                    l0,
                ));
            }
        }
        if let Some(q) = pts.iter().find(|q| q.stretch > 1.2) {
            out.push(Comparison::new(
                "balloon_modes",
                format!("{name} omega2 at stretch {:.4}", q.stretch),
                Some(q.omega2_exact),
                q.omega2_fe,
            ));
        }
    }
    for (name, pts) in &curves32 {
        push_breathing(&mut t, &f32_name(name), pts)?;
    }
    // the closed form's pressure maxima (where ω² = 0 with the pressure held), rows of their own
    for (name, lm, pm) in &maxima {
        let row = format!("{name} pressure maximum (exact)");
        t.push(vec![
            Cell::from(row.as_str()),
            (*lm).into(),
            (*pm).into(),
            "".into(),
            0.0.into(),
            "".into(),
        ])?;
        let at = t.group_points("material", &row, "stretch", "omega2_exact");
        s.push(Series::new(row, at, Style::Markers));
    }
    write_csv(&dir.join("balloon_modes.csv"), &t)?;
    s.push(Series::level("omega2 = 0", 0.0, (1.0, p.max_stretch)));
    let c = Chart::with_series(
        format!(
            "Balloon breathing mode, p constant (R = {} cm, H = {} cm, rho = {:e})",
            p.radius, p.thickness, BALLOON_DENSITY
        ),
        "equatorial stretch r/R",
        "omega^2 (rad/s)^2",
        s,
    );
    let names: Vec<&str> = curves.iter().map(|(n, _)| *n).collect();
    let (c2, c3) = precision_charts(&t, &names);
    for (name, _) in &curves {
        out.extend(precision_comparison(&t, name));
    }
    write_figure(&dir.join("balloon_modes.png"), &[c, c2, c3], 3, &[&t])?;
    Ok(out)
}

/// The `material` of a balloon's f32 rows.
pub fn f32_name(material: &str) -> String {
    format!("{material}-f32")
}

/// (stretch, ω²_FE − ω²_exact) of the rows of `material`.
fn fe_error(t: &Table, material: &str) -> Vec<(f64, f64)> {
    t.rows
        .iter()
        .filter(|r| t.text(r, "material") == Some(material))
        .filter_map(|r| {
            let (fe, exact) = (t.num(r, "omega2_fe")?, t.num(r, "omega2_exact")?);
            Some((t.num(r, "stretch")?, fe - exact))
        })
        .collect()
}

/// The scale of a balloon's ω², max |ω²_exact| over its f64 rows.
fn omega2_scale(t: &Table, material: &str) -> f64 {
    t.rows
        .iter()
        .filter(|r| t.text(r, "material") == Some(material))
        .filter_map(|r| t.num(r, "omega2_exact"))
        .fold(0.0, |a, b| a.max(b.abs()))
}

/// (stretch, (ω²_f32 − ω²_f64)/max|ω²|) at the f32 rows' stretches.
fn precision_difference(t: &Table, material: &str) -> Vec<(f64, f64)> {
    let scale = omega2_scale(t, material);
    crate::scenes::modes::same_stretch_difference(
        &fe_error(t, material),
        &fe_error(t, &f32_name(material)),
    )
    .into_iter()
    .map(|(x, d)| (x, d / scale))
    .collect()
}

/// The f32 panels, from the table's rows: the FE error against the closed form in both
/// precisions, and their difference at the same stretch.
fn precision_charts(t: &Table, materials: &[&str]) -> (Chart, Chart) {
    let mut err = Vec::new();
    let mut diff = Vec::new();
    for &m in materials {
        let m32 = f32_name(m);
        err.push(Series::new(m, fe_error(t, m), Style::Line));
        err.push(Series::new(m32.clone(), fe_error(t, &m32), Style::Dashed));
        diff.push(Series::new(m32, precision_difference(t, m), Style::Line));
    }
    let c2 = Chart::with_series(
        "FE error against the closed form, f64 (solid) and f32 (dashed)",
        "equatorial stretch r/R",
        "omega2_fe - omega2_exact (rad/s)^2",
        err,
    );
    let c3 = Chart::with_series(
        "f32 against f64 at the same stretch (f32 eps = 1.19e-7)",
        "equatorial stretch r/R",
        "(omega2_f32 - omega2_f64) / max |omega2_exact|",
        diff,
    );
    (c2, c3)
}

/// The comparison rows of a balloon's f32 run against its f64 run, from the table's rows: the
/// largest difference of ω² at the same stretch over the scale of ω², and the largest relative
/// difference of ω where |ω²| is above a tenth of that scale.
fn precision_comparison(t: &Table, material: &'static str) -> Vec<Comparison> {
    let scale = omega2_scale(t, material);
    let d = precision_difference(t, material);
    let worst = d.iter().map(|(_, v)| v.abs()).fold(0.0, f64::max);
    let f32_rows = fe_error(t, &f32_name(material));
    let omega2: Vec<(f64, f64)> = t.points("stretch", "omega2_fe", |r| {
        t.text(r, "material") == Some(f32_name(material).as_str())
    });
    let worst_omega = d
        .iter()
        .filter_map(|&(x, v)| {
            let w2 = omega2.iter().find(|q| q.0 == x)?.1;
            // ω = √ω²: δω/ω = δω²/(2ω²)
            (w2.abs() > 0.1 * scale).then(|| (v * scale / (2.0 * w2)).abs())
        })
        .fold(0.0, f64::max);
    vec![
        Comparison::new(
            "balloon_modes",
            format!(
                "{}: max |w2 - w2_f64|/max w2 at {} of {} pts",
                f32_name(material),
                d.len(),
                f32_rows.len()
            ),
            None,
            worst,
        ),
        Comparison::new(
            "balloon_modes",
            format!(
                "{}: max |w/w_f64 - 1| where w2 > max w2/10",
                f32_name(material)
            ),
            None,
            worst_omega,
        ),
    ]
}
