//! The dynamics figures (Oden & Kubitza §3, Eqs. 31–33): the prestressed disk against the Bessel
//! zeros, the inflated §6.4 disk's modes against pressure, the balloon's breathing mode through
//! its pressure maximum.
use super::{Comparison, FigureError};
use crate::exact::balloon::balloon_pressure_maximum;
use crate::exact::vibration::balloon_breathing_omega2;
use crate::report::{write_csv, write_png_grid, Cell, Chart, Series, Style, Table};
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
            Series::new("exact j_mn/a sqrt(T/rho_a)", exact_pts, Style::Markers),
            Series::new(
                format!("{} triangles", finest_tri.model),
                tri_pts,
                Style::LineMarkers,
            ),
            Series::new(
                format!("{} (m = 0)", finest_axi.model),
                axi_pts,
                Style::Markers,
            ),
        ],
    );
    c1.y_range = None;
    // panel 2: convergence of the relative error with the unknowns
    let mut conv = Vec::new();
    for (name, m, n) in [
        ("m0n1", 0, 1),
        ("m0n2", 0, 2),
        ("m1n1", 1, 1),
        ("m2n1", 2, 1),
    ] {
        for kind in ["axisym", "disk"] {
            let pts: Vec<(f64, f64)> = runs
                .iter()
                .filter(|r| r.model.starts_with(kind))
                .filter_map(|r| {
                    let row = r.rows.iter().find(|q| q.m == m && q.n == n)?;
                    Some((
                        r.unknowns as f64,
                        ((row.omega - row.omega_exact) / row.omega_exact)
                            .abs()
                            .log10(),
                    ))
                })
                .collect();
            if !pts.is_empty() {
                conv.push(Series::new(
                    format!("{kind} {name}"),
                    pts,
                    Style::LineMarkers,
                ));
            }
        }
    }
    let mut c2 = Chart::with_series(
        "Mesh convergence",
        "free unknowns",
        "log10 |omega/omega_exact - 1|",
        conv,
    );
    c2.log_x = true;
    write_png_grid(&dir.join("prestressed_disk_modes.png"), &[c1, c2], 2)?;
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
    let mut s1 = Vec::new();
    for mode in 0..count {
        s1.push(Series::new(
            format!("{} mode {}", fine.model, mode + 1),
            fine.pressures
                .iter()
                .map(|pm| (pm.pressure, pm.omega[mode]))
                .collect(),
            Style::LineMarkers,
        ));
    }
    for r in runs.iter().filter(|r| r.model != fine.model) {
        let pts: Vec<(f64, f64)> = r
            .pressures
            .iter()
            .flat_map(|pm| pm.omega.iter().map(move |w| (pm.pressure, *w)))
            .collect();
        s1.push(Series::new(
            format!("{} (all modes)", r.model),
            pts,
            Style::Markers,
        ));
    }
    let c1 = Chart::with_series(
        "Inflated disk (Sec. 6.4): lowest frequencies, gas pressure constant",
        "pressure (kg/cm2)",
        "omega (rad/s)",
        s1,
    );
    // panel 2: the load stiffness's effect, relative
    let mut s2 = Vec::new();
    for mode in 0..count {
        s2.push(Series::new(
            format!("mode {}: without load stiffness", mode + 1),
            fine.pressures
                .iter()
                .map(|pm| {
                    (
                        pm.pressure,
                        100.0 * (pm.omega_no_load_stiffness[mode] / pm.omega[mode] - 1.0),
                    )
                })
                .collect(),
            Style::LineMarkers,
        ));
    }
    s2.push(Series::new(
        "symmetrised K (all modes)",
        fine.pressures
            .iter()
            .flat_map(|pm| {
                pm.omega
                    .iter()
                    .zip(&pm.omega_symmetrized)
                    .map(move |(a, b)| (pm.pressure, 100.0 * (b / a - 1.0)))
            })
            .collect(),
        Style::Markers,
    ));
    let c2 = Chart::with_series(
        format!("{}: change of omega against the full tangent", fine.model),
        "pressure (kg/cm2)",
        "omega / omega_full - 1 (%)",
        s2,
    );
    // panel 3: mode shapes at the highest pressure
    let top = fine.pressures.last().expect("pressures");
    let mut s3 = vec![Series::new(
        format!("deformed meridian, p = {}", top.pressure),
        top.profile.clone(),
        Style::Line,
    )];
    for (i, sh) in top.shapes.iter().enumerate() {
        let amax = sh
            .iter()
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max)
            .max(1e-300);
        let scale = 0.4 / amax;
        s3.push(Series::new(
            format!("mode {} (scaled)", i + 1),
            top.profile
                .iter()
                .zip(sh)
                .map(|((r, z), (dr, dz))| (r + scale * dr, z + scale * dz))
                .collect(),
            Style::Dashed,
        ));
    }
    let mut c3 = Chart::with_series(
        format!("{} mode shapes at p = {} kg/cm2", fine.model, top.pressure),
        "r (cm)",
        "z (cm)",
        s3,
    );
    c3.equal_aspect = true;
    write_png_grid(&dir.join("inflated_disk_modes.png"), &[c1, c2, c3], 3)?;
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
    for (name, pts) in &curves32 {
        let name = f32_name(name);
        for q in pts {
            t.push(vec![
                Cell::from(name.as_str()),
                q.stretch.into(),
                q.pressure.into(),
                q.omega2_fe.into(),
                q.omega2_exact.into(),
                q.overlap.into(),
            ])?;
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
    let names: Vec<&str> = curves.iter().map(|(n, _)| *n).collect();
    let (c2, c3) = precision_charts(&t, &names);
    for (name, _) in &curves {
        out.extend(precision_comparison(&t, name));
    }
    write_png_grid(&dir.join("balloon_modes.png"), &[c, c2, c3], 3)?;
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
