//! The dynamics figures (Oden & Kubitza §3, Eqs. 31–33): the prestressed disk against the Bessel
//! zeros, the inflated §6.4 disk's modes against pressure, the balloon's breathing mode through
//! its pressure maximum.
use super::{Comparison, FigureError};
use crate::exact::balloon::balloon_pressure_maximum;
use crate::exact::vibration::balloon_breathing_omega2;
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

/// `balloon_modes`: the breathing ω² along the inflation path against the closed form.
pub fn balloon_modes(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = balloon::Params::standard();
    let curves = balloon_scene::<f64>(&p, BALLOON_DENSITY)?;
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
    for (name, pts) in &curves {
        for q in pts {
            t.push(vec![
                Cell::from(*name),
                q.stretch.into(),
                q.pressure.into(),
                q.omega2_fe.into(),
                q.omega2_exact.into(),
                q.overlap.into(),
            ])?;
        }
        let c2 = if *name == "mooney" { p.c2 } else { 0.0 };
        s.push(Series::new(
            format!("{name} FE ({} frusta)", p.elements),
            pts.iter().map(|q| (q.stretch, q.omega2_fe)).collect(),
            Style::Markers,
        ));
        s.push(Series::new(
            format!("{name} closed form"),
            (0..=300)
                .map(|i| 1.0 + (p.max_stretch - 1.0) * i as f64 / 300.0)
                .map(|l| {
                    (
                        l,
                        balloon_breathing_omega2(p.c1, c2, p.radius, BALLOON_DENSITY, l),
                    )
                })
                .collect(),
            Style::Line,
        ));
        let (lm, _) = balloon_pressure_maximum(p.c1, c2, p.radius, p.thickness)
            .map_err(crate::scenes::SceneError::from)?;
        if lm.is_finite() {
            s.push(Series::new(
                format!("{name} pressure maximum (exact)"),
                vec![(lm, 0.0)],
                Style::Markers,
            ));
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
    write_csv(&dir.join("balloon_modes.csv"), &t)?;
    let mut zero = Series::new(
        "omega2 = 0",
        vec![(1.0, 0.0), (p.max_stretch, 0.0)],
        Style::Dashed,
    );
    zero.label = "omega2 = 0".into();
    s.push(zero);
    let c = Chart::with_series(
        format!(
            "Balloon breathing mode, p constant (R = {} cm, H = {} cm, rho = {:e})",
            p.radius, p.thickness, BALLOON_DENSITY
        ),
        "equatorial stretch r/R",
        "omega^2 (rad/s)^2",
        s,
    );
    write_figure(&dir.join("balloon_modes.png"), &[c], 1, &[&t])?;
    Ok(out)
}
