//! Oden & Kubitza §6.3–6.5 and the balloon: the stretched sheet, the inflated disks and the
//! balloon through its pressure maximum, each against its closed form or the paper's numbers.
use super::{chart, series, Comparison, FigureError};
use crate::report::{write_csv, write_figure, Cell, Chart, ReportError, Style, Table};
use crate::scenes::{balloon, disk, rubber_loop, sheet, SceneError};
use std::path::Path;

/// Balloon: FE against the closed form, Mooney and neo-Hookean, through the pressure maximum.
pub fn balloon(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = balloon::Params::standard();
    let mut curves = balloon::run::<f64>(&p)?;
    curves.push(balloon::run_hbl::<f64>(&p)?);
    let mut t = Table::new(&["material", "stretch", "pressure_fe", "pressure_exact"]);
    let mut s = Vec::new();
    let mut out = Vec::new();
    for c in &curves {
        for q in &c.points {
            t.push(vec![
                Cell::from(c.material),
                q.stretch.into(),
                q.pressure_fe.into(),
                q.pressure_exact.into(),
            ])?;
        }
        let label = material_label(&p, c.material);
        // FE and closed form at the FE's stretches: both columns of the material's rows
        s.push(
            series(
                format!("{label}: FE ({} frusta), every 4th state", p.elements),
                t.group_points("material", c.material, "stretch", "pressure_fe")
                    .into_iter()
                    .step_by(4)
                    .collect(),
                Style::Markers,
            )
            .of_groups([c.material, "pressure_fe"]),
        );
        s.push(
            series(
                format!("{label}: closed form"),
                t.group_points("material", c.material, "stretch", "pressure_exact"),
                Style::Line,
            )
            .of_groups([c.material, "pressure_exact"]),
        );
        let (lm, pm) = balloon_maximum(&p, c.material);
        if let Some(&(_, l, pr)) = c.limits.first() {
            out.push(Comparison::new(
                "balloon",
                format!("{} p_max kg/cm2", c.material),
                Some(pm),
                pr,
            ));
            out.push(Comparison::new(
                "balloon",
                format!("{} stretch at p_max", c.material),
                Some(lm),
                l,
            ));
        }
    }
    write_csv(&dir.join("balloon.csv"), &t)?;
    let title = format!(
        "Spherical balloon R = {} cm, H = {} cm (constants in kg/cm2)",
        p.radius, p.thickness
    );
    let p_top = s
        .iter()
        .flat_map(|x| x.points.iter())
        .fold(0.0f64, |m, q| m.max(q.1));
    let mut c = chart(&title, "equatorial stretch r/R", "pressure (kg/cm2)", s);
    // room above the curves for the legend
    c.y_range = Some((0.0, 1.5 * p_top));
    write_figure(&dir.join("balloon.png"), std::slice::from_ref(&c), 1, &[&t])?;
    Ok(out)
}

/// A curve's material with its own constants, for the legend.
fn material_label(p: &balloon::Params, material: &str) -> String {
    match material {
        "mooney" => format!("Mooney C1 = {}, C2 = {}", p.c1, p.c2),
        "hbl" => {
            let (b, k) = balloon::HBL_CONSTANTS;
            format!("HBL (our Eq. 51), illustrative B = {b:?}, b = {k:?}")
        }
        _ => format!("neo-Hookean C = {}", p.c1),
    }
}

/// The balloon's closed form for a curve's material (Mooney, neo-Hookean or HBL).
fn balloon_exact(p: &balloon::Params, material: &str, l: f64) -> f64 {
    use crate::exact::balloon::{balloon_pressure, balloon_pressure_invariants};
    match material {
        "mooney" => balloon_pressure(p.c1, p.c2, p.radius, p.thickness, l),
        "hbl" => {
            let (b, k) = balloon::HBL_CONSTANTS;
            let h = crate::material::Hbl::<f64>::new(b, k).expect("valid constants");
            balloon_pressure_invariants(
                |i1, i2| h.invariant_derivatives(i1, i2),
                p.radius,
                p.thickness,
                l,
            )
        }
        _ => balloon_pressure(p.c1, 0.0, p.radius, p.thickness, l),
    }
}

/// (stretch, pressure) of the closed form's first pressure maximum: Mooney and neo-Hookean in
/// closed form, HBL by a scan and golden-section refinement of p(λ).
fn balloon_maximum(p: &balloon::Params, material: &str) -> (f64, f64) {
    if material != "hbl" {
        let c2 = if material == "mooney" { p.c2 } else { 0.0 };
        // the balloon's constants are valid by construction (positive C₁, C₂ ≥ 0)
        return crate::exact::balloon::balloon_pressure_maximum(p.c1, c2, p.radius, p.thickness)
            .unwrap_or((f64::NAN, f64::NAN));
    }
    let f = |l: f64| balloon_exact(p, material, l);
    let n = 4000;
    let grid: Vec<f64> = (0..=n)
        .map(|i| 1.0 + (p.max_stretch - 1.0) * i as f64 / n as f64)
        .collect();
    let Some(k) = (1..n).find(|&i| f(grid[i]) >= f(grid[i - 1]) && f(grid[i]) >= f(grid[i + 1]))
    else {
        return (f64::INFINITY, f64::INFINITY);
    };
    let (mut a, mut b) = (grid[k - 1], grid[k + 1]);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let l = 0.5 * (a + b);
    (l, f(l))
}

/// The sheet's figure from the rows of `sheet_stretch.csv` (`meshes`) and
/// `sheet_stretch_references.csv` (`references`, one dashed line each).
fn sheet_chart(meshes: &Table, references: &Table) -> Chart {
    let pts = meshes.points("elements", "edge_force_kg", |_| true);
    let (x0, x1) = (
        pts.first().map_or(1.0, |q| q.0),
        pts.last().map_or(1.0, |q| q.0),
    );
    let mut s =
        vec![series("CST, quarter model", pts, Style::LineMarkers).of_group("edge_force_kg")];
    for row in &references.rows {
        if let (Some(model), Some(f)) = (
            references.text(row, "model"),
            references.num(row, "edge_force_kg"),
        ) {
            let value = format!("{f:.5}");
            let value = value.trim_end_matches('0').trim_end_matches('.');
            s.push(
                series(
                    format!("{model}: {value} kg"),
                    vec![(x0, f), (x1, f)],
                    Style::Dashed,
                )
                .of_group(model),
            );
        }
    }
    chart(
        "Square Mooney sheet (20 cm, clamped grips) stretched to twice its length",
        "number of elements (whole sheet)",
        "total edge force (kg)",
        s,
    )
}

/// Sheet stretching: edge force against the number of elements.
pub fn sheet_stretch(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = sheet::Params::paper(20.0);
    let mut t = Table::new(&["elements", "edge_force_kg"]);
    let mut pts = Vec::new();
    for n in [1, 2, 3, 4, 6, 8, 12, 16, 24] {
        let r = sheet::run::<f64>(&p, n)?;
        t.push(vec![Cell::from(r.elements), r.edge_force_kg.into()])?;
        pts.push((r.elements as f64, r.edge_force_kg));
    }
    write_csv(&dir.join("sheet_stretch.csv"), &t)?;
    let mut refs = Table::new(&["model", "edge_force_kg", "source"]);
    for (model, force, source) in [
        (
            "independent Q9",
            crate::exact::sheet_reference::EDGE_FORCE_KG,
            "exact::sheet_reference: biquadratic elements on graded meshes, Richardson-extrapolated (± 1.2e-7 kg)",
        ),
        (
            "Oden & Kubitza",
            16.32,
            "§6.3, converged value (for the geometry of their Fig. 9)",
        ),
        (
            "uniaxial tension",
            sheet::uniaxial_force(&p),
            "closed form of the sheet with sliding grips (a lower bound: clamped grips stiffen)",
        ),
    ] {
        refs.push(vec![model.into(), force.into(), source.into()])?;
    }
    write_csv(&dir.join("sheet_stretch_references.csv"), &refs)?;
    let last = pts.last().expect("meshes").1;
    let mut c = sheet_chart(&t, &refs);
    c.log_x = true;
    write_figure(
        &dir.join("sheet_stretch.png"),
        std::slice::from_ref(&c),
        1,
        &[&t, &refs],
    )?;
    Ok(vec![Comparison::new(
        "sheet_stretch",
        "edge force, finest mesh, kg",
        Some(16.32),
        last,
    )])
}

/// A profile's style: markers at its nodes while they stay apart, a plain line once they would
/// merge into a band.
fn profile_style(points: usize) -> Style {
    if points <= 60 {
        Style::LineMarkers
    } else {
        Style::Line
    }
}

fn disk_row(t: &mut Table, d: &disk::DiskPath) -> Result<(), ReportError> {
    for &(p, l, h) in &d.points {
        t.push(vec![
            Cell::from(d.model.as_str()),
            p.into(),
            l.into(),
            h.into(),
        ])?;
    }
    Ok(())
}

/// The disk models' families in `disk_cost.csv` (`family` column): name, model prefix, legend.
const DISK_FAMILIES: [(&str, &str, &str); 3] = [
    (
        "axisym",
        "axisym-",
        "axisymmetric frusta (12, 25, 100, 400)",
    ),
    (
        "sector30",
        "sector30-",
        "triangles, 30° segment (8, 16, 32 rings)",
    ),
    ("sector90", "sector90-", "triangles, quarter (8 rings)"),
];
/// `disk_cost.csv`'s `sign` of a model whose pressure lies below the exact one.
const BELOW_EXACT: &str = "FE below exact";

/// Accuracy against cost of the disk models, from the rows of `disk_cost.csv`: |error| on a
/// log axis per family of models, and the models whose error is negative (FE below the exact
/// pressure) marked, so that a sign change — where |error| passes through zero and a coarser
/// model can look better than it is — shows.
fn disk_cost_chart(cost: &Table) -> Chart {
    let abs = |pts: Vec<(f64, f64)>| pts.into_iter().map(|(x, e)| (x, e.abs())).collect();
    let mut s: Vec<_> = DISK_FAMILIES
        .iter()
        .map(|(family, _, label)| {
            series(
                *label,
                abs(cost.group_points("family", family, "wall_ms", "error_percent")),
                Style::LineMarkers,
            )
            .of_group(*family)
        })
        .collect();
    s.push(
        series(
            "error < 0 (FE below exact)",
            abs(cost.group_points("sign", BELOW_EXACT, "wall_ms", "error_percent")),
            Style::Markers,
        )
        .of_group(BELOW_EXACT),
    );
    let all = cost.points("wall_ms", "error_percent", |_| true);
    let (lo, hi) = all.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), q| {
        (lo.min(q.0), hi.max(q.0))
    });
    s.push(crate::report::Series::level("0.1 % target", 0.1, (lo, hi)));
    let mut c = chart(
        "Disk inflation: accuracy against cost (p at pole stretch 5.5 vs exact)",
        "wall time of the whole path (ms)",
        "|error in p| (%)",
        s,
    );
    c.log_x = true;
    c.log_y = true;
    // decades below the finest model's error, for the legend
    c.y_range = Some((1e-6, 10.0));
    c
}

/// `disk_inflation.csv`'s row of the experiment the paper cites (§6.4).
const EXPERIMENT: &str = "experiment Hart-Smith & Crisp";

/// §6.4: pressure–pole-stretch paths of both models, and the profile at 0.097 kg/cm².
pub fn disk_inflation(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = disk::Params::hart_smith_crisp();
    let exact = crate::exact::inflated_disk::inflated_disk(
        p.c1,
        p.c2,
        p.radius,
        p.thickness,
        p.compare_stretch,
    )
    .ok();
    let models = disk::Discretization::study();
    let mut t = Table::new(&["model", "pressure_kg_cm2", "pole_stretch", "pole_height_cm"]);
    let mut prof = Table::new(&["model", "r_cm", "z_cm"]);
    let mut cost = Table::new(&[
        "model",
        "elements_in_model",
        "unknowns",
        "wall_ms",
        "error_percent",
        "family",
        "sign",
    ]);
    let (mut s1, mut s2) = (Vec::new(), Vec::new());
    let mut out = Vec::new();
    for (k, d) in models.iter().enumerate() {
        // wall time of the whole path (one run; `--example timings` takes the best of five)
        let clock = std::time::Instant::now();
        let r = disk::run::<f64>(&p, *d)?;
        let ms = clock.elapsed().as_secs_f64() * 1e3;
        if let (Some(pc), Some(e)) = (r.pressure_at_compare, exact.as_ref()) {
            let err = 100.0 * (pc - e.pressure) / e.pressure;
            cost.push(vec![
                Cell::from(r.model.as_str()),
                Cell::from(r.elements),
                Cell::from(r.unknowns),
                ms.into(),
                err.into(),
                DISK_FAMILIES
                    .iter()
                    .find(|f| r.model.starts_with(f.1))
                    .map_or("", |f| f.0)
                    .into(),
                if err < 0.0 {
                    BELOW_EXACT
                } else {
                    "FE above exact"
                }
                .into(),
            ])?;
        }
        disk_row(&mut t, &r)?;
        for &(x, z) in &r.profile {
            prof.push(vec![Cell::from(r.model.as_str()), x.into(), z.into()])?;
        }
        let style = if k % 2 == 0 {
            Style::LineMarkers
        } else {
            Style::Line
        };
        s1.push(series(
            &r.model,
            t.group_points("model", &r.model, "pole_stretch", "pressure_kg_cm2"),
            style,
        ));
        s2.push(series(
            &r.model,
            prof.group_points("model", &r.model, "r_cm", "z_cm"),
            profile_style(r.profile.len()),
        ));
        if let Some(pc) = r.pressure_at_compare {
            out.push(Comparison::new(
                "disk_inflation",
                format!("{} p at pole stretch 5.5, kg/cm2 (ref: exact)", r.model),
                exact.as_ref().map(|e| e.pressure),
                pc,
            ));
        }
    }
    // the exact shape at the FE profiles' own state: the first crossing of the profile pressure
    let exact_profile = crate::exact::inflated_disk::inflated_disk_at_pressure(
        p.c1,
        p.c2,
        p.radius,
        p.thickness,
        p.profile_pressure,
        12.0,
    )
    .map_err(SceneError::from)?;
    // every RK4 node would be 4000 rows: one in 40, and the clamp
    let n = exact_profile.profile.len();
    let exact_points: Vec<(f64, f64)> = exact_profile
        .profile
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 40 == 0 || *i + 1 == n)
        .map(|(_, q)| (q.1, q.2))
        .collect();
    for &(x, z) in &exact_points {
        prof.push(vec![Cell::from("exact"), x.into(), z.into()])?;
    }
    let exact_stretch = exact_profile.stretches.first().map_or(f64::NAN, |s| s.0);
    s2.push(
        series(
            format!("exact membrane solution (pole stretch {exact_stretch:.3})"),
            prof.group_points("model", "exact", "r_cm", "z_cm"),
            Style::Dashed,
        )
        .of_group("exact"),
    );
    // the experiment's point, a row of its own (it gives no pole height)
    t.push(vec![
        Cell::from(EXPERIMENT),
        0.097.into(),
        5.5.into(),
        "".into(),
    ])?;
    s1.push(
        series(
            "experiment (Hart-Smith & Crisp): 5.5 at 0.097",
            t.group_points("model", EXPERIMENT, "pole_stretch", "pressure_kg_cm2"),
            Style::Markers,
        )
        .of_group(EXPERIMENT),
    );
    write_csv(&dir.join("disk_inflation.csv"), &t)?;
    write_csv(&dir.join("disk_profile.csv"), &prof)?;
    write_csv(&dir.join("disk_cost.csv"), &cost)?;
    let cc = disk_cost_chart(&cost);
    write_figure(
        &dir.join("disk_cost.png"),
        std::slice::from_ref(&cc),
        1,
        &[&cost],
    )?;
    let c1 = chart(
        "Inflation of a clamped flat Mooney disk (a = 2.54 cm, H = 0.02 cm)",
        "pole extension ratio",
        "pressure (kg/cm2)",
        s1,
    );
    let top = |pick: fn(&(f64, f64)) -> f64| {
        s2.iter()
            .flat_map(|s| s.points.iter().map(pick))
            .fold(0.0f64, f64::max)
    };
    let (r_top, z_top) = (top(|q| q.0), top(|q| q.1));
    let title = format!(
        "Profiles at {} kg/cm2, FE and exact at the same pressure",
        p.profile_pressure
    );
    let mut c2 = chart(&title, "r (cm)", "z (cm)", s2);
    // r from the axis, z from the clamped plane; equal scales, extended away from the axis
    c2.x_range = Some((0.0, 1.05 * r_top));
    c2.y_range = Some((0.0, 1.05 * z_top));
    c2.equal_aspect = true;
    write_figure(&dir.join("disk_inflation.png"), &[c1, c2], 2, &[&t, &prof])?;
    out.push(Comparison::new(
        "disk_inflation",
        "experiment: p at pole stretch 5.5, kg/cm2",
        Some(0.097),
        exact.map(|e| e.pressure).unwrap_or(f64::NAN),
    ));
    Ok(out)
}

/// The pole stretch to which Fig. 13's counterpart is traced (the experiment's ≈ 5).
const FIG13_STRETCH: f64 = 5.0;
/// The loading stages marked on Fig. 13's counterpart, mm of water. Our copy of the paper reads
/// "stages of approximately 100 mm of water", but the whole elastic path to λ = 5 needs only
/// 74 mm (and Fig. 14's state is at 61 mm): the stages must be about 10 mm.
const STAGE_MM: f64 = 10.0;
/// 1 mm of water = 0.1 g/cm² = 1e-4 kg/cm².
const KG_CM2_PER_MM_WATER: f64 = rubber_loop::KG_CM2_PER_MM_WATER;

/// §6.5: natural rubber disk at 61 mm of water, with the paper's 96-element network and a fine
/// mesh (Fig. 14); beside it Fig. 13's counterpart, the polar extension ratio against pressure:
/// the Mooney disk's elastic path up to a pole stretch of 5 (loading stages of 10 mm of water
/// marked) and the loading–hold–unloading loop of a Voigt membrane with the Mooney energy as its
/// elastic part (Eqs. 62–64; [`rubber_loop`]), its retardation time and top pressure fitted to
/// the experiment's λ = 5 after the 45 min hold and residual 1.25 at the removal of the pressure;
/// and the pole stretch against time through the 24 h recovery (`natural_rubber_disk_loop.csv`).
pub fn natural_rubber_disk(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = disk::Params::natural_rubber();
    let mut t = Table::new(&["model", "r_cm", "z_cm"]);
    let mut s = Vec::new();
    let mut out = Vec::new();
    for d in [
        disk::Discretization::Spokes { rings: 4 },
        disk::Discretization::Sector {
            degrees: 30.0,
            rings: 16,
            m: 1,
        },
        disk::Discretization::Axisym(400),
    ] {
        let r = disk::run::<f64>(&p, d)?;
        for &(x, z) in &r.profile {
            t.push(vec![Cell::from(r.model.as_str()), x.into(), z.into()])?;
        }
        let h = r.profile.first().map(|q| q.1).unwrap_or(f64::NAN);
        out.push(Comparison::new(
            "natural_rubber_disk",
            format!("{} pole height at 61 mm water, cm", r.model),
            None,
            h,
        ));
        let style = profile_style(r.profile.len());
        s.push(series(
            &r.model,
            t.group_points("model", &r.model, "r_cm", "z_cm"),
            style,
        ));
    }
    write_csv(&dir.join("natural_rubber_disk.csv"), &t)?;
    let mut c = chart(
        "Natural rubber disk, 38.1 cm diameter, 0.0173 cm, at 61 mm of water",
        "r (cm)",
        "z (cm)",
        s,
    );
    // r from the axis: equal scales extend the r range outward, not to an empty r < 0
    let (r_top, z_top) = c
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .fold((0.0f64, 0.0f64), |(r, z), q| (r.max(q.0), z.max(q.1)));
    c.x_range = Some((0.0, 1.05 * r_top));
    c.y_range = Some((0.0, 1.05 * z_top));
    c.equal_aspect = true;
    // Fig. 13's counterpart: the polar extension ratio against pressure, elastic
    let path = disk::run::<f64>(
        &disk::Params {
            max_pole_stretch: FIG13_STRETCH,
            ..p
        },
        disk::Discretization::Axisym(100),
    )?;
    let mut ext = Table::new(&["model", "pressure_mm_water", "pole_stretch", "kind"]);
    for &(pr, l, _) in &path.points {
        ext.push(vec![
            Cell::from(path.model.as_str()),
            (pr / KG_CM2_PER_MM_WATER).into(),
            l.into(),
            "path".into(),
        ])?;
    }
    // loading stages every STAGE_MM of water, on the path
    for (k, w) in path.points.windows(2).enumerate() {
        let stage = |pr: f64| (pr / KG_CM2_PER_MM_WATER / STAGE_MM).floor();
        if k == 0 || stage(w[1].0) > stage(w[0].0) {
            let target = stage(w[1].0) * STAGE_MM * KG_CM2_PER_MM_WATER;
            if target <= w[0].0 || target > w[1].0 {
                continue;
            }
            let f = (target - w[0].0) / (w[1].0 - w[0].0);
            ext.push(vec![
                Cell::from(path.model.as_str()),
                (target / KG_CM2_PER_MM_WATER).into(),
                (w[0].1 + f * (w[1].1 - w[0].1)).into(),
                "stage".into(),
            ])?;
        }
    }
    write_csv(&dir.join("natural_rubber_disk_extension.csv"), &ext)?;
    let of = |kind: &str| {
        ext.points("pressure_mm_water", "pole_stretch", |r| {
            ext.text(r, "kind") == Some(kind)
        })
    };
    // the loop of the Voigt–Mooney disk, fitted to λ = 5 after the hold and 1.25 at the removal
    let lp = rubber_loop::Params::natural_rubber();
    let fitted = rubber_loop::fit::<f64>(&lp)?;
    let sched = lp.schedule;
    let fe = format!("voigt-mooney-axisym-{}", lp.elements);
    let pole = "voigt-mooney-pole-stress-free";
    let mut lt = Table::new(&[
        "model",
        "time_h",
        "pressure_mm_water",
        "pole_stretch",
        "phase",
    ]);
    for q in &fitted.run.points {
        lt.push(vec![
            Cell::from(fe.as_str()),
            (q.t / 3600.0).into(),
            (q.pressure / KG_CM2_PER_MM_WATER).into(),
            q.pole_stretch.into(),
            q.phase.name().into(),
        ])?;
    }
    for &(t, l) in &fitted.recovery {
        lt.push(vec![
            Cell::from(pole),
            ((sched.unloaded() + t) / 3600.0).into(),
            0.0.into(),
            l.into(),
            rubber_loop::Phase::Recovery.name().into(),
        ])?;
    }
    write_csv(&dir.join("natural_rubber_disk_loop.csv"), &lt)?;
    let phase = |model: &str, ph: rubber_loop::Phase, x: &str| {
        lt.points(x, "pole_stretch", |r| {
            lt.text(r, "model") == Some(model) && lt.text(r, "phase") == Some(ph.name())
        })
    };
    let (top_mm, tau) = (fitted.top_pressure / KG_CM2_PER_MM_WATER, fitted.tau);
    let mut loop_series = vec![
        series(
            format!("{} elastic path", path.model),
            of("path"),
            Style::Line,
        )
        .of_groups([path.model.as_str(), "path"]),
        series(
            format!("elastic, stages of {STAGE_MM} mm"),
            of("stage"),
            Style::Markers,
        )
        .of_groups([path.model.as_str(), "stage"]),
    ];
    for ph in [
        rubber_loop::Phase::Loading,
        rubber_loop::Phase::Hold,
        rubber_loop::Phase::Unloading,
    ] {
        loop_series.push(
            series(
                format!("Voigt {}", ph.name()),
                phase(&fe, ph, "pressure_mm_water"),
                Style::Line,
            )
            .of_groups([fe.as_str(), ph.name()]),
        );
    }
    loop_series.push(
        series(
            format!("residual {:.3} at removal", fitted.residual),
            vec![(0.0, fitted.residual)],
            Style::Markers,
        )
        .of_groups([fe.as_str(), rubber_loop::Phase::Unloading.name()]),
    );
    let f13 = chart(
        &format!(
            "Fig. 13 counterpart: Voigt-Mooney loop, tau = {tau:.1} s, top {top_mm:.1} mm water"
        ),
        "pressure (mm of water)",
        "polar extension ratio",
        loop_series,
    );
    let mut history = Vec::new();
    for ph in [
        rubber_loop::Phase::Loading,
        rubber_loop::Phase::Hold,
        rubber_loop::Phase::Unloading,
    ] {
        history.push(
            series(
                format!("FE {}", ph.name()),
                // a log time axis: the flat disk at t = 0 is left out
                phase(&fe, ph, "time_h")
                    .into_iter()
                    .filter(|q| q.0 > 0.0)
                    .collect(),
                Style::Line,
            )
            .of_groups([fe.as_str(), ph.name()]),
        );
    }
    let recovery = phase(pole, rubber_loop::Phase::Recovery, "time_h");
    history.push(
        series("stress-free pole, recovery", recovery, Style::Line).of_groups([pole, "recovery"]),
    );
    let mut hc = chart(
        &format!(
            "{} stages of {:.0} min up and down, {:.0} min hold; {:.6} after 24 h",
            sched.stages,
            sched.stage / 60.0,
            sched.hold / 60.0,
            fitted.recovered
        ),
        "time (h)",
        "polar extension ratio",
        history,
    );
    hc.log_x = true;
    write_figure(
        &dir.join("natural_rubber_disk.png"),
        &[c, f13, hc],
        3,
        &[&t, &ext, &lt],
    )?;
    out.push(Comparison::new(
        "natural_rubber_disk",
        "Voigt loop: pole stretch after the 45 min hold (fitted)",
        Some(lp.top_stretch),
        fitted.held,
    ));
    out.push(Comparison::new(
        "natural_rubber_disk",
        "Voigt loop: residual pole stretch at removal (fitted)",
        Some(lp.residual_stretch),
        fitted.residual,
    ));
    out.push(Comparison::new(
        "natural_rubber_disk",
        "Voigt loop: pole stretch 24 h after removal",
        Some(1.0),
        fitted.recovered,
    ));
    out.push(Comparison::new(
        "natural_rubber_disk",
        "Voigt loop: fitted top pressure, mm water",
        None,
        top_mm,
    ));
    out.push(Comparison::new(
        "natural_rubber_disk",
        "Voigt loop: fitted retardation time eta/E0, s",
        None,
        tau,
    ));
    Ok(out)
}
