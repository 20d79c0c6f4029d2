//! Pneumatic structures with their gas sealed (issue 20): the balloon pumped full against the
//! balloon under a held pressure, and its breathing with the gas responding.
use super::{chart, series, Comparison, FigureError};
use crate::report::{write_csv, write_figure, Cell, Style, Table};
use crate::scenes::gas_balloon::{self, Params, State};
use std::path::Path;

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
    let mut omega_fe: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 4];
    let mut omega_exact: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 4];
    for (control, states) in [("gas", &o.gas), ("pressure", &o.pressure)] {
        for s in states {
            let exact = exact_state(control, s);
            for (k, &(gas, w2)) in s.omega2.iter().enumerate() {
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
                let panel = if control == "pressure" { 3 } else { k };
                omega_fe[panel].push((s.v_air_ratio, w));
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
                    omega_exact[panel].push((ratio, we));
                }
            }
        }
    }
    write_csv(&dir.join("gas_balloon.csv"), &t)?;
    // closed-form curves over the whole range of amounts
    let ratios: Vec<f64> = (0..=200)
        .map(|i| p.max_ratio.powf(i as f64 / 200.0))
        .collect();
    let stretches: Vec<(f64, f64)> = ratios
        .iter()
        .filter_map(|&r| Some((r, e.stretch_at(r)?)))
        .collect();
    let b = &p.balloon;
    let (l_max, p_max) =
        crate::exact::balloon::balloon_pressure_maximum(b.c1, b.c2, b.radius, b.thickness)
            .map_err(crate::scenes::SceneError::from)?;
    let ratio_max = e.free_air_ratio(l_max);
    let points = |states: &[State], f: &dyn Fn(&State) -> f64| -> Vec<(f64, f64)> {
        states.iter().map(|s| (s.v_air_ratio, f(s))).collect()
    };
    let fe = format!("FE, {} frusta", b.elements);
    let mut stretch_chart = chart(
        "Equatorial stretch against the gas pumped in",
        "free-air volume of the gas V_air/V0 (log)",
        "equatorial stretch r/R",
        vec![
            series(
                "closed form, sealed gas (isothermal)",
                stretches.clone(),
                Style::Line,
            ),
            series(
                format!("{fe}, amount controlled"),
                points(&o.gas, &|s| s.stretch),
                Style::Markers,
            ),
            series(
                format!("{fe}, pressure controlled"),
                points(&o.pressure, &|s| s.stretch),
                Style::Markers,
            ),
            series(
                "pressure maximum (closed form): the snap",
                vec![(ratio_max, l_max)],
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
            series(
                "closed form p(stretch)",
                stretches.iter().map(|&(r, l)| (r, e.pressure(l))).collect(),
                Style::Line,
            ),
            series(
                format!("{fe}, amount controlled"),
                points(&o.gas, &|s| s.pressure),
                Style::Markers,
            ),
            series(
                format!("{fe}, pressure controlled"),
                points(&o.pressure, &|s| s.pressure),
                Style::Markers,
            ),
            series(
                "pressure maximum (closed form): the snap",
                vec![(ratio_max, p_max)],
                Style::Markers,
            ),
        ],
    );
    pressure_chart.log_x = true;
    let names = ["gas isothermal", "gas adiabatic (1.4)", "pressure held"];
    let mut omega_series = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let curve: Vec<(f64, f64)> = stretches
            .iter()
            .map(|&(r, l)| {
                (
                    r,
                    signed_omega(
                        e.breathing_omega2(l, kappa(["isothermal", "adiabatic", "none"][k])),
                    ),
                )
            })
            .collect();
        omega_series.push(series(format!("closed form, {name}"), curve, Style::Line));
        omega_series.push(series(
            format!("FE, {name}"),
            omega_fe[k].clone(),
            Style::Markers,
        ));
    }
    omega_series.push(series(
        "FE, pressure controlled, pressure held",
        omega_fe[3].clone(),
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
        &[&t],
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
    let mut s = Vec::new();
    // held (lines) and adiabatic (markers); the isothermal modes, in the CSV, lie within 0.3 %
    // of the adiabatic ones
    for mode in 0..ip.count {
        for (k, label, style) in [
            (0, "pressure held", Style::Line),
            (2, "gas sealed, adiabatic", Style::Markers),
        ] {
            let pts: Vec<(f64, f64)> = runs
                .iter()
                .map(|r| (r.pressure, r.omega[k].1[mode]))
                .collect();
            s.push(series(format!("mode {}, {label}", mode + 1), pts, style));
        }
    }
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
    t.push(vec![
        Cell::from("exact"),
        "bifurcation".into(),
        ratio_max.into(),
        l_max.into(),
        l_max.into(),
        p_max.into(),
        Cell::Int(0),
    ])?;
    write_csv(&dir.join("twin_balloons.csv"), &t)?;
    // closed-form curves
    let sym_curve: Vec<(f64, f64, f64)> = (0..=200)
        .map(|i| p.max_ratio.powf(i as f64 / 200.0))
        .filter_map(|r| {
            let l = e.stretch_at(r)?;
            Some((r, l, e.pressure(l)))
        })
        .collect();
    let top = o
        .asymmetric
        .last()
        .map(|s| s.stretch_2)
        .unwrap_or(p.branch_stretch);
    let asym_curve: Vec<(f64, f64, f64, f64)> = (1..=200)
        .map(|i| l_max + (top - l_max) * i as f64 / 200.0)
        .filter_map(|l2| {
            let (l1, pr, r) = e.twin_asymmetric(l2)?;
            Some((r, l1, l2, pr))
        })
        .collect();
    let fe_points = |states: &[TwinState], f: &dyn Fn(&TwinState) -> f64| -> Vec<(f64, f64)> {
        states.iter().map(|s| (s.v_air_ratio, f(s))).collect()
    };
    let stable: Vec<TwinState> = o
        .symmetric
        .iter()
        .filter(|s| s.negative_eigenvalues == Some(0))
        .copied()
        .collect();
    let unstable: Vec<TwinState> = o
        .symmetric
        .iter()
        .filter(|s| s.negative_eigenvalues.is_some_and(|n| n > 0))
        .copied()
        .collect();
    let mut stretch_chart = chart(
        "Twin balloons sharing one gas: equatorial stretches",
        "free-air volume of the gas V_air/(2 V0) (log)",
        "equatorial stretch r/R",
        vec![
            series(
                "closed form, symmetric",
                sym_curve.iter().map(|&(r, l, _)| (r, l)).collect(),
                Style::Dashed,
            ),
            series(
                "closed form, asymmetric: larger",
                asym_curve.iter().map(|&(r, _, l2, _)| (r, l2)).collect(),
                Style::Line,
            ),
            series(
                "closed form, asymmetric: smaller",
                asym_curve.iter().map(|&(r, l1, _, _)| (r, l1)).collect(),
                Style::Line,
            ),
            series(
                "FE symmetric, stable",
                fe_points(&stable, &|s| s.stretch_1),
                Style::Markers,
            ),
            series(
                "FE symmetric, 1 negative eigenvalue (unstable)",
                fe_points(&unstable, &|s| s.stretch_1),
                Style::Markers,
            ),
            series(
                "FE asymmetric, balloon 2",
                fe_points(&o.asymmetric, &|s| s.stretch_2),
                Style::Markers,
            ),
            series(
                "FE asymmetric, balloon 1",
                fe_points(&o.asymmetric, &|s| s.stretch_1),
                Style::Markers,
            ),
            series(
                "bifurcation: FE (located) and closed form",
                vec![
                    (o.bifurcation.v_air_ratio, o.bifurcation.stretch_1),
                    (ratio_max, l_max),
                ],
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
            series(
                "closed form, symmetric",
                sym_curve.iter().map(|&(r, _, pr)| (r, pr)).collect(),
                Style::Dashed,
            ),
            series(
                "closed form, asymmetric",
                asym_curve.iter().map(|&(r, _, _, pr)| (r, pr)).collect(),
                Style::Line,
            ),
            series(
                "FE symmetric",
                fe_points(&o.symmetric, &|s| s.pressure),
                Style::Markers,
            ),
            series(
                "FE asymmetric",
                fe_points(&o.asymmetric, &|s| s.pressure),
                Style::Markers,
            ),
        ],
    );
    pressure_chart.log_x = true;
    write_figure(
        &dir.join("twin_balloons.png"),
        &[stretch_chart, pressure_chart],
        2,
        &[&t],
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
