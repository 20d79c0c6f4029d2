//! `shell_modes` (issue 18, item 5): shell vibrations with the consistent shell mass (O&K Eq. 19
//! on L&P's element) — (a) the free thin sphere's axisymmetric modes against the thin-shell
//! closed form, with their mesh convergence; (b) the PMMA window's lowest ω² against the
//! pressure up to its upper limit point. Every plotted series is drawn from the CSV's rows.
use super::{Comparison, FigureError};
use crate::report::{write_csv, write_figure, Cell, Chart, Series, Style, Table};
use crate::scenes::cap::GAUSS;
use crate::scenes::shell_modes::{
    sphere_modes, window_modes, SphereParams, SphereRun, WindowParams, WindowRun,
};
use std::path::Path;

/// Meshes of the sphere (cubic elements pole to pole); the last is the compared one.
pub const SPHERE_MESHES: [usize; 3] = [6, 10, 14];

fn mode_name(n: usize, branch: &str) -> String {
    if n == 0 {
        "n0-breathing".into()
    } else {
        format!("n{n}-{branch}")
    }
}

/// The CSV of both cases.
fn table(spheres: &[SphereRun], window: &WindowRun) -> Result<Table, FigureError> {
    let mut t = Table::new(&[
        "model",
        "case",
        "pressure_psi",
        "mode",
        "omega_rad_s",
        "omega_reference_rad_s",
        "legendre_n",
        "branch",
        "legendre_share",
        "omega2_rad2_s2",
        "omega2_reference_rad2_s2",
        "apex_w_in",
        "state",
        "unknowns",
    ]);
    for r in spheres {
        for m in &r.modes {
            let b = m.id.branch.name();
            t.push(vec![
                Cell::from(r.model.as_str()),
                "sphere".into(),
                0.0.into(),
                Cell::from(mode_name(m.id.n, b)),
                m.omega.into(),
                m.omega_reference.into(),
                Cell::Int(m.id.n as i64),
                b.into(),
                m.id.share.into(),
                (m.omega * m.omega).into(),
                (m.omega_reference * m.omega_reference).into(),
                "".into(),
                "unloaded".into(),
                Cell::Int(r.unknowns as i64),
            ])?;
        }
    }
    for s in &window.states {
        let (reference, state) = if s.at_limit {
            (Cell::Num(0.0), "limit point")
        } else if s.pressure == 0.0 {
            ("".into(), "unloaded")
        } else {
            ("".into(), "pre-buckled")
        };
        t.push(vec![
            Cell::from(window.model.as_str()),
            "pmma_window".into(),
            s.pressure.into(),
            "lowest".into(),
            s.omega2.max(0.0).sqrt().into(),
            reference.clone(),
            "".into(),
            "".into(),
            "".into(),
            s.omega2.into(),
            reference,
            s.apex_w.into(),
            state.into(),
            "".into(),
        ])?;
    }
    Ok(t)
}

/// The three panels, from the table's rows only.
fn charts(t: &Table, finest: &str, window: &str) -> Vec<Chart> {
    let is = |model: &str, branch: &str| {
        let (model, branch) = (model.to_string(), branch.to_string());
        move |r: &[crate::report::Cell]| {
            t.text(r, "model") == Some(model.as_str()) && t.text(r, "branch") == Some(&branch)
        }
    };
    let mut a = Vec::new();
    for (branch, label) in [
        ("lower", "lower (bending-membrane)"),
        ("upper", "upper (extensional)"),
    ] {
        // the closed form is the reference column of the same rows
        a.push(
            Series::new(
                format!("{finest} FE, {label}"),
                t.points("legendre_n", "omega_rad_s", is(finest, branch)),
                Style::Markers,
            )
            .of_groups([finest, branch]),
        );
        a.push(
            Series::new(
                format!("thin-shell closed form, {branch}"),
                t.points("legendre_n", "omega_reference_rad_s", is(finest, branch)),
                Style::Line,
            )
            .of_groups([finest, branch]),
        );
    }
    let mut c1 = Chart::with_series(
        "(a) Free sphere R 10 in, h 0.1 in: axisymmetric modes",
        "Legendre order n",
        "omega (rad/s)",
        a,
    );
    c1.log_y = true;
    c1.y_range = Some((1.0e4, 4.0e5));
    // convergence: |omega/omega_ref - 1| against unknowns for a few modes; the points where
    // the FE frequency lies below the closed form are marked, so that a sign change (n4-lower
    // and n6-upper cross between 10 and 14 elements) does not read as steady convergence
    let names = [
        "n0-breathing",
        "n2-lower",
        "n4-lower",
        "n6-lower",
        "n6-upper",
    ];
    let error = |r: &[crate::report::Cell]| {
        let (w, w0) = (t.num(r, "omega_rad_s")?, t.num(r, "omega_reference_rad_s")?);
        Some((t.num(r, "unknowns")?, w / w0 - 1.0))
    };
    let mode_rows = |name: &'static str| {
        t.rows
            .iter()
            .filter(move |r| t.text(r, "case") == Some("sphere") && t.text(r, "mode") == Some(name))
            .filter_map(|r| error(r))
    };
    let mut conv: Vec<Series> = names
        .iter()
        .map(|&name| {
            let pts = mode_rows(name).map(|(n, e)| (n, e.abs())).collect();
            Series::new(name, pts, Style::LineMarkers).of_groups(["sphere", name])
        })
        .collect();
    let below: Vec<(f64, f64)> = names
        .iter()
        .flat_map(|&name| mode_rows(name))
        .filter(|&(_, e)| e < 0.0)
        .map(|(n, e)| (n, -e))
        .collect();
    conv.push(
        Series::new(
            "marked: omega_FE below the closed form (error < 0)",
            below,
            Style::Markers,
        )
        .of_group("sphere"),
    );
    let mut c2 = Chart::with_series(
        "(a) Mesh convergence against the closed form",
        "free unknowns",
        "|omega_FE / omega_ref - 1|",
        conv,
    );
    c2.log_y = true;
    let in_window = |r: &[crate::report::Cell]| t.text(r, "model") == Some(window);
    let c3 = Chart::with_series(
        "(b) PMMA window (L&P Fig. 4): lowest mode, follower pressure",
        "pressure p (psi)",
        "omega^2 (rad/s)^2",
        vec![
            Series::new(
                format!("{window} FE lowest omega^2"),
                t.points("pressure_psi", "omega2_rad2_s2", in_window),
                Style::LineMarkers,
            )
            .of_group(window),
            Series::new(
                "omega^2 = 0 at the arc-length limit point",
                t.points("pressure_psi", "omega2_reference_rad2_s2", in_window),
                Style::Markers,
            )
            .of_groups([window, "limit point"]),
        ],
    );
    vec![c1, c2, c3]
}

/// `shell_modes`: write `shell_modes.csv` and `.png`, return the comparison rows.
pub fn shell_modes(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = SphereParams::standard();
    let spheres: Vec<SphereRun> = SPHERE_MESHES
        .iter()
        .map(|&n| sphere_modes::<f64>(&p, n, GAUSS))
        .collect::<Result<_, _>>()?;
    let window = window_modes::<f64>(&WindowParams::pmma())?;
    let t = table(&spheres, &window)?;
    write_csv(&dir.join("shell_modes.csv"), &t)?;
    let finest = spheres.last().expect("meshes");
    write_figure(
        &dir.join("shell_modes.png"),
        &charts(&t, &finest.model, &window.model),
        3,
        &[&t],
    )?;
    let mut out: Vec<Comparison> = finest
        .modes
        .iter()
        .map(|m| {
            Comparison::new(
                "shell_modes",
                format!(
                    "{} {} omega rad/s",
                    finest.model,
                    mode_name(m.id.n, m.id.branch.name())
                ),
                Some(m.omega_reference),
                m.omega,
            )
        })
        .collect();
    if let Some(p0) = window.extrapolated_zero_pressure() {
        out.push(Comparison::new(
            "shell_modes",
            format!("{} pressure where omega^2 -> 0, psi", window.model),
            Some(window.limit_pressure),
            p0,
        ));
    }
    Ok(out)
}
