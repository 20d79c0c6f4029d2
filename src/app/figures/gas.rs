//! Pneumatic structures with their gas sealed (issue 20): the balloon pumped full against the
//! balloon under a held pressure, and its breathing with the gas responding.
use super::{chart, series, Comparison, FigureError};
use crate::report::{write_csv, write_figure, Cell, Series, Style, Table};
use crate::scenes::gas_balloon::{self, Params, State};
use std::path::Path;

/// Whether a row of `t` carries each `(column, value)` of `group` in that text column.
pub(crate) fn in_group<'a>(
    t: &'a Table,
    group: &'a [(&str, &str)],
) -> impl Fn(&[Cell]) -> bool + 'a {
    move |r| group.iter().all(|&(c, v)| t.text(r, c) == Some(v))
}

/// The series of the rows of `t` in `group` (`(column, value)` pairs: text values one row
/// carries together), `x` against `y`, naming that group: what a figure drawn from its CSV plots.
pub(crate) fn drawn(
    t: &Table,
    label: impl Into<String>,
    group: &[(&str, &str)],
    (x, y): (&str, &str),
    style: Style,
) -> Series {
    Series::new(label, t.points(x, y, in_group(t, group)), style)
        .of_groups(group.iter().map(|g| g.1))
}

/// ω with the sign of ω²: −√(−ω²) marks a state unstable in that mode.
fn signed_omega(omega2: f64) -> f64 {
    omega2.signum() * omega2.abs().sqrt()
}

/// `figures/gas_balloon.{csv,png}`: stretch, pressure and breathing frequency against the gas
/// pumped in, FE against [`crate::exact::sealed_balloon`].
pub fn gas_balloon(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = Params::standard();
    let o = gas_balloon::run(&p)?;
    let e = p.exact();
    let kappa = |gas: &str| match gas {
        "isothermal" => 1.0,
        "adiabatic" => p.gamma,
        _ => 0.0,
    };
    let mut t = Table::new(&[
        "model",
        "control",
        "gas",
        "v_air_ratio",
        "stretch",
        "pressure_kg_cm2",
        "omega_rad_s",
    ]);
    // the closed form's state matched by the control variable: the amount, or the pressure
    let exact_state = |control: &str, s: &State| -> Option<(f64, f64)> {
        let l = match control {
            "gas" => e.stretch_at(s.v_air_ratio)?,
            _ => e.stretch_at_pressure(s.pressure)?,
        };
        Some((l, e.free_air_ratio(l)))
    };
    for (control, states) in [("gas", &o.gas), ("pressure", &o.pressure)] {
        for s in states {
            let exact = exact_state(control, s);
            for &(gas, w2) in &s.omega2 {
                let w = signed_omega(w2);
                t.push(vec![
                    Cell::from("fe"),
                    control.into(),
                    gas.into(),
                    s.v_air_ratio.into(),
                    s.stretch.into(),
                    s.pressure.into(),
                    w.into(),
                ])?;
                if let Some((l, ratio)) = exact {
                    let we = signed_omega(e.breathing_omega2(l, kappa(gas)));
                    t.push(vec![
                        Cell::from("exact"),
                        control.into(),
                        gas.into(),
                        ratio.into(),
                        l.into(),
                        e.pressure(l).into(),
                        we.into(),
                    ])?;
                }
            }
        }
    }
    // the closed form over the whole range of amounts (`exact-curve`: the amount on a
    // logarithmic grid, each gas law's breathing frequency), and its pressure maximum, where
    // the pressure-controlled path snaps (`exact-maximum`)
    let gases = ["isothermal", "adiabatic", "none"];
    for r in (0..=200).map(|i| p.max_ratio.powf(i as f64 / 200.0)) {
        let Some(l) = e.stretch_at(r) else { continue };
        for gas in gases {
            t.push(vec![
                Cell::from("exact-curve"),
                "gas".into(),
                gas.into(),
                r.into(),
                l.into(),
                e.pressure(l).into(),
                signed_omega(e.breathing_omega2(l, kappa(gas))).into(),
            ])?;
        }
    }
    let b = &p.balloon;
    let (l_max, p_max) =
        crate::exact::balloon::balloon_pressure_maximum(b.c1, b.c2, b.radius, b.thickness)
            .map_err(crate::scenes::SceneError::from)?;
    t.push(vec![
        Cell::from("exact-maximum"),
        "pressure".into(),
        "none".into(),
        e.free_air_ratio(l_max).into(),
        l_max.into(),
        p_max.into(),
        signed_omega(e.breathing_omega2(l_max, 0.0)).into(),
    ])?;
    write_csv(&dir.join("gas_balloon.csv"), &t)?;
    let fe = format!("FE, {} frusta", b.elements);
    let t = &t;
    let ratio = "v_air_ratio";
    let amount = [("model", "fe"), ("control", "gas"), ("gas", "isothermal")];
    let held = [("model", "fe"), ("control", "pressure")];
    let curve = [("model", "exact-curve"), ("gas", "isothermal")];
    let maximum = [("model", "exact-maximum")];
    let mut stretch_chart = chart(
        "Equatorial stretch against the gas pumped in",
        "free-air volume of the gas V_air/V0 (log)",
        "equatorial stretch r/R",
        vec![
            drawn(
                t,
                "closed form, sealed gas (isothermal)",
                &curve,
                (ratio, "stretch"),
                Style::Line,
            ),
            drawn(
                t,
                format!("{fe}, amount controlled"),
                &amount,
                (ratio, "stretch"),
                Style::Markers,
            ),
            drawn(
                t,
                format!("{fe}, pressure controlled"),
                &held,
                (ratio, "stretch"),
                Style::Markers,
            ),
            drawn(
                t,
                "pressure maximum (closed form): the snap",
                &maximum,
                (ratio, "stretch"),
                Style::Markers,
            ),
        ],
    );
    stretch_chart.log_x = true;
    let mut pressure_chart = chart(
        "Gauge pressure against the gas pumped in",
        "free-air volume of the gas V_air/V0 (log)",
        "gauge pressure (kg/cm2)",
        vec![
            drawn(
                t,
                "closed form p(stretch)",
                &curve,
                (ratio, "pressure_kg_cm2"),
                Style::Line,
            ),
            drawn(
                t,
                format!("{fe}, amount controlled"),
                &amount,
                (ratio, "pressure_kg_cm2"),
                Style::Markers,
            ),
            drawn(
                t,
                format!("{fe}, pressure controlled"),
                &held,
                (ratio, "pressure_kg_cm2"),
                Style::Markers,
            ),
            drawn(
                t,
                "pressure maximum (closed form): the snap",
                &maximum,
                (ratio, "pressure_kg_cm2"),
                Style::Markers,
            ),
        ],
    );
    pressure_chart.log_x = true;
    let omega = (ratio, "omega_rad_s");
    let mut omega_series = Vec::new();
    for (gas, name) in gases
        .iter()
        .zip(["gas isothermal", "gas adiabatic (1.4)", "pressure held"])
    {
        omega_series.push(drawn(
            t,
            format!("closed form, {name}"),
            &[("model", "exact-curve"), ("gas", gas)],
            omega,
            Style::Line,
        ));
        omega_series.push(drawn(
            t,
            format!("FE, {name}"),
            &[("model", "fe"), ("control", "gas"), ("gas", gas)],
            omega,
            Style::Markers,
        ));
    }
    omega_series.push(drawn(
        t,
        "FE, pressure controlled, pressure held",
        &held,
        omega,
        Style::Markers,
    ));
    let mut omega_chart = chart(
        "Breathing frequency (negative: -sqrt(-omega^2), unstable)",
        "free-air volume of the gas V_air/V0 (log)",
        "breathing frequency omega (rad/s)",
        omega_series,
    );
    omega_chart.log_x = true;
    write_figure(
        &dir.join("gas_balloon.png"),
        &[stretch_chart, pressure_chart, omega_chart],
        3,
        &[t],
    )?;
    // comparison rows: the end of the amount-controlled path, and the snap
    let mut out = Vec::new();
    if let Some(last) = o.gas.last() {
        let l = e.stretch_at(last.v_air_ratio);
        out.push(Comparison::new(
            "gas_balloon",
            format!("stretch at V_air/V0 = {:.0}", last.v_air_ratio),
            l,
            last.stretch,
        ));
        for &(gas, w2) in last.omega2.iter().take(2) {
            out.push(Comparison::new(
                "gas_balloon",
                format!(
                    "breathing omega {gas} at V_air/V0 = {:.0} rad/s",
                    last.v_air_ratio
                ),
                l.map(|l| e.breathing_omega2(l, kappa(gas)).sqrt()),
                signed_omega(w2),
            ));
        }
    }
    if let Some(top) = o.pressure.last() {
        out.push(Comparison::new(
            "gas_balloon",
            "pressure control: last converged pressure (snap) kg/cm2",
            Some(p_max),
            top.pressure,
        ));
    }
    Ok(out)
}

/// `figures/sealed_disk_modes.{csv,png}`: the §6.4 disk's lowest axisymmetric modes with its
/// gas sealed at each pressure, against those with the pressure held
/// ([`crate::scenes::sealed_disk`], 400 frusta as in `inflated_disk_modes`).
pub fn sealed_disk_modes(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    use crate::scenes::modes::InflatedParams;
    let ip = InflatedParams::standard();
    let runs = crate::scenes::sealed_disk::sealed_disk_modes(&ip, 400, AMBIENT, GAMMA)?;
    let mut t = Table::new(&[
        "model",
        "pressure_kg_cm2",
        "mode",
        "gas",
        "omega_rad_s",
        "stiffening",
    ]);
    for r in &runs {
        let held = &r.omega[0].1;
        for (gas, omega) in &r.omega {
            for (i, w) in omega.iter().enumerate() {
                t.push(vec![
                    Cell::from("axisym-400"),
                    r.pressure.into(),
                    Cell::Int(i as i64 + 1),
                    (*gas).into(),
                    (*w).into(),
                    (w / held[i]).into(),
                ])?;
            }
        }
    }
    write_csv(&dir.join("sealed_disk_modes.csv"), &t)?;
    // held (lines) and adiabatic (markers); the isothermal modes, in the CSV, lie within 0.3 %
    // of the adiabatic ones
    let mut s = Vec::new();
    for mode in 1..=ip.count {
        for (gas, label, style) in [
            ("none", "pressure held", Style::Line),
            ("adiabatic", "gas sealed, adiabatic", Style::Markers),
        ] {
            let group = [("model", "axisym-400"), ("gas", gas)];
            let pts = t.points("pressure_kg_cm2", "omega_rad_s", |r| {
                in_group(&t, &group)(r) && t.num(r, "mode") == Some(mode as f64)
            });
            s.push(
                series(format!("mode {mode}, {label}"), pts, style)
                    .of_groups(group.iter().map(|g| g.1)),
            );
        }
    }
    write_figure(
        &dir.join("sealed_disk_modes.png"),
        &[chart(
            "Inflated disk (6.4) on its base, 400 frusta: lowest modes",
            "gauge pressure at which the gas is sealed (kg/cm2)",
            "omega (rad/s)",
            s,
        )],
        1,
        &[&t],
    )?;
    let top = runs.last().expect("pressures");
    Ok(top
        .omega
        .iter()
        .skip(1)
        .map(|(gas, w)| {
            Comparison::new(
                "sealed_disk_modes",
                format!(
                    "lowest omega at p = {} sealed, {gas}, rad/s (reference: held)",
                    top.pressure
                ),
                Some(top.omega[0].1[0]),
                w[0],
            )
        })
        .collect())
}

/// Ambient pressure of the gas scenes, kg/cm² (1 atm).
pub const AMBIENT: f64 = 1.0332;
/// γ of air.
pub const GAMMA: f64 = 1.4;

/// `figures/twin_balloons.{csv,png}`: the two balloons sharing their gas, the symmetric path
/// through the bifurcation and the asymmetric branch from it, FE against the closed forms.
pub fn twin_balloons(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    use crate::scenes::twin_balloons::{self, TwinState};
    let p = twin_balloons::Params::standard();
    let o = twin_balloons::run(&p)?;
    let gp = Params {
        balloon: p.balloon.clone(),
        ambient: p.ambient,
        ..Params::standard()
    };
    let e = gp.exact();
    let mut t = Table::new(&[
        "model",
        "branch",
        "v_air_ratio",
        "stretch_1",
        "stretch_2",
        "pressure_kg_cm2",
        "negative_eigenvalues",
    ]);
    let count = |n: Option<usize>| n.map(|n| Cell::Int(n as i64)).unwrap_or(Cell::from(""));
    let mut row = |model: &str, branch: &str, s: &TwinState| {
        t.push(vec![
            Cell::from(model),
            branch.into(),
            s.v_air_ratio.into(),
            s.stretch_1.into(),
            s.stretch_2.into(),
            s.pressure.into(),
            count(s.negative_eigenvalues),
        ])
    };
    // the closed form matched by the control: the amount on the symmetric path, the larger
    // stretch on the asymmetric branch
    let symmetric_exact = |s: &TwinState| -> Option<TwinState> {
        let l = e.stretch_at(s.v_air_ratio)?;
        Some(TwinState {
            v_air_ratio: s.v_air_ratio,
            stretch_1: l,
            stretch_2: l,
            pressure: e.pressure(l),
            negative_eigenvalues: Some(e.twin_negative_eigenvalues(l, l)),
        })
    };
    let asymmetric_exact = |s: &TwinState| -> Option<TwinState> {
        let (small, pressure, ratio) = e.twin_asymmetric(s.stretch_2)?;
        Some(TwinState {
            v_air_ratio: ratio,
            stretch_1: small,
            stretch_2: s.stretch_2,
            pressure,
            negative_eigenvalues: Some(e.twin_negative_eigenvalues(small, s.stretch_2)),
        })
    };
    for s in &o.symmetric {
        row("fe", "symmetric", s)?;
        if let Some(x) = symmetric_exact(s) {
            row("exact", "symmetric", &x)?;
        }
    }
    row("fe", "bifurcation", &o.bifurcation)?;
    for s in &o.asymmetric {
        row("fe", "asymmetric", s)?;
        if let Some(x) = asymmetric_exact(s) {
            row("exact", "asymmetric", &x)?;
        }
    }
    let b = &p.balloon;
    let (l_max, p_max) =
        crate::exact::balloon::balloon_pressure_maximum(b.c1, b.c2, b.radius, b.thickness)
            .map_err(crate::scenes::SceneError::from)?;
    let ratio_max = e.free_air_ratio(l_max);
    let exact_bifurcation = TwinState {
        v_air_ratio: ratio_max,
        stretch_1: l_max,
        stretch_2: l_max,
        pressure: p_max,
        negative_eigenvalues: Some(0),
    };
    row("exact", "bifurcation", &exact_bifurcation)?;
    // the closed forms over the whole range (`exact-curve`): the symmetric path on a
    // logarithmic grid of amounts, the asymmetric branch on a grid of the larger stretch from
    // the bifurcation to the FE branch's last state
    for r in (0..=200).map(|i| p.max_ratio.powf(i as f64 / 200.0)) {
        if let Some(l) = e.stretch_at(r) {
            let s = TwinState {
                v_air_ratio: r,
                stretch_1: l,
                stretch_2: l,
                pressure: e.pressure(l),
                negative_eigenvalues: Some(e.twin_negative_eigenvalues(l, l)),
            };
            row("exact-curve", "symmetric", &s)?;
        }
    }
    let top = o
        .asymmetric
        .last()
        .map(|s| s.stretch_2)
        .unwrap_or(p.branch_stretch);
    for l2 in (1..=200).map(|i| l_max + (top - l_max) * i as f64 / 200.0) {
        if let Some((l1, pressure, r)) = e.twin_asymmetric(l2) {
            let s = TwinState {
                v_air_ratio: r,
                stretch_1: l1,
                stretch_2: l2,
                pressure,
                negative_eigenvalues: Some(e.twin_negative_eigenvalues(l1, l2)),
            };
            row("exact-curve", "asymmetric", &s)?;
        }
    }
    write_csv(&dir.join("twin_balloons.csv"), &t)?;
    let t = &t;
    let ratio = "v_air_ratio";
    let curve = |branch| [("model", "exact-curve"), ("branch", branch)];
    let fe = |branch| [("model", "fe"), ("branch", branch)];
    let symmetric = fe("symmetric");
    // the FE symmetric path split by the inertia of its tangent
    let inertia = |label: &str, unstable: bool| {
        let pts = t.points(ratio, "stretch_1", |r| {
            in_group(t, &symmetric)(r)
                && t.num(r, "negative_eigenvalues")
                    .is_some_and(|n| (n > 0.0) == unstable)
        });
        Series::new(label, pts, Style::Markers).of_groups(symmetric.iter().map(|g| g.1))
    };
    let mut stretch_chart = chart(
        "Twin balloons sharing one gas: equatorial stretches",
        "free-air volume of the gas V_air/(2 V0) (log)",
        "equatorial stretch r/R",
        vec![
            drawn(
                t,
                "closed form, symmetric",
                &curve("symmetric"),
                (ratio, "stretch_1"),
                Style::Dashed,
            ),
            drawn(
                t,
                "closed form, asymmetric: larger",
                &curve("asymmetric"),
                (ratio, "stretch_2"),
                Style::Line,
            ),
            drawn(
                t,
                "closed form, asymmetric: smaller",
                &curve("asymmetric"),
                (ratio, "stretch_1"),
                Style::Line,
            ),
            inertia("FE symmetric, stable", false),
            inertia("FE symmetric, 1 negative eigenvalue (unstable)", true),
            drawn(
                t,
                "FE asymmetric, balloon 2",
                &fe("asymmetric"),
                (ratio, "stretch_2"),
                Style::Markers,
            ),
            drawn(
                t,
                "FE asymmetric, balloon 1",
                &fe("asymmetric"),
                (ratio, "stretch_1"),
                Style::Markers,
            ),
            drawn(
                t,
                "bifurcation, FE (located)",
                &fe("bifurcation"),
                (ratio, "stretch_1"),
                Style::Markers,
            ),
            drawn(
                t,
                "bifurcation, closed form (the pressure maximum)",
                &[("model", "exact"), ("branch", "bifurcation")],
                (ratio, "stretch_1"),
                Style::Markers,
            ),
        ],
    );
    stretch_chart.log_x = true;
    let mut pressure_chart = chart(
        "Twin balloons: the shared pressure",
        "free-air volume of the gas V_air/(2 V0) (log)",
        "gauge pressure (kg/cm2)",
        vec![
            drawn(
                t,
                "closed form, symmetric",
                &curve("symmetric"),
                (ratio, "pressure_kg_cm2"),
                Style::Dashed,
            ),
            drawn(
                t,
                "closed form, asymmetric",
                &curve("asymmetric"),
                (ratio, "pressure_kg_cm2"),
                Style::Line,
            ),
            drawn(
                t,
                "FE symmetric",
                &symmetric,
                (ratio, "pressure_kg_cm2"),
                Style::Markers,
            ),
            drawn(
                t,
                "FE asymmetric",
                &fe("asymmetric"),
                (ratio, "pressure_kg_cm2"),
                Style::Markers,
            ),
        ],
    );
    pressure_chart.log_x = true;
    write_figure(
        &dir.join("twin_balloons.png"),
        &[stretch_chart, pressure_chart],
        2,
        &[t],
    )?;
    Ok(vec![
        Comparison::new(
            "twin_balloons",
            "bifurcation stretch (inertia change, bisected)",
            Some(l_max),
            o.bifurcation.stretch_1,
        ),
        Comparison::new(
            "twin_balloons",
            "bifurcation amount V_air/(2 V0)",
            Some(ratio_max),
            o.bifurcation.v_air_ratio,
        ),
    ])
}
