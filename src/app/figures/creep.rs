//! Larsen & Popov example 2: creep buckling of the PMMA window (Fig. 5), its convergence in Δt,
//! and the life expectancy against the load fraction.
use super::{Comparison, FigureError};
use crate::exact::viscoelastic::PronySeries;
use crate::report::{write_csv, write_figure, Cell, Chart, Series, Style, Table};
use crate::scenes::creep::{self, CreepCurve, CreepRun, Outcome, E_INF, PAPER_PRESSURES, TERMS};
use crate::scenes::SceneError;
use crate::solve::Scheme;
use std::path::Path;

/// The three schemes of the issue, in plotting order.
pub const SCHEMES: [Scheme; 3] = [Scheme::Newton, Scheme::Paper, Scheme::PaperFix];
/// Load fractions of our instantaneous upper critical pressure in Fig. 5.
pub const FRACTIONS: [f64; 3] = [0.6, 0.7, 0.8];
/// Steps per decade of the Δt-convergence study (geometric grid; increments above 25 % of |u|
/// are still cut, which only guards against a jump to the far branch within one step).
pub const DT_STUDY: [f64; 7] = [2.5, 5.0, 10.0, 20.0, 40.0, 80.0, 160.0];

fn outcome_kind(o: Outcome) -> &'static str {
    match o {
        Outcome::Snap(_) => "snap",
        Outcome::Gradual(_) => "gradual",
        Outcome::Neither => "neither",
    }
}

/// First time after loading at which the apex deflection decreases: the onset of the
/// oscillation of the paper's scheme.
pub fn oscillation_onset(c: &CreepCurve) -> Option<f64> {
    c.points
        .windows(2)
        .find(|w| w[0].0 > 0.0 && w[1].0 > w[0].0 && w[1].1 < w[0].1 - 1e-9)
        .map(|w| w[0].0)
}

/// The instantaneous upper critical pressure of the 6-element window, psi.
pub fn p_critical() -> Result<f64, SceneError> {
    creep::instantaneous_upper_critical::<f64>(6, (4, 3))
}

/// The y range of every history panel, in: what a snap to the far branch spans, with room for
/// its legend; a point beyond it is named in its series' label.
const W_FRAME: (f64, f64) = (-12.0, 17.0);

/// Fig. 5 drawn from the rows of `creep_buckling.csv` (`histories`) and
/// `creep_buckling_outcomes.csv` (`outcomes`): per scheme (columns), the paper's pressures in
/// linear hours as the paper draws it, the same on a log time axis, and 60/70/80 % of our
/// critical pressure in linear and log time (rows).
fn creep_charts(histories: &Table, outcomes: &Table) -> Vec<Chart> {
    let mut charts = Vec::new();
    for (set, title) in [
        ("paper", "the paper's pressures"),
        ("ours", "60/70/80 % of our p_cr"),
    ] {
        for log in [false, true] {
            for scheme in SCHEMES {
                let mut series = Vec::new();
                let mut t_max = 0.0f64;
                for row in outcomes.rows.iter().filter(|r| {
                    outcomes.text(r, "set") == Some(set)
                        && outcomes.text(r, "scheme") == Some(scheme.name())
                }) {
                    let (Some(p), Some(frac)) = (
                        outcomes.num(row, "pressure_psi"),
                        outcomes.num(row, "load_fraction"),
                    ) else {
                        continue;
                    };
                    let pts = histories.points("time_h", "apex_w_in", |r| {
                        histories.text(r, "scheme") == Some(scheme.name())
                            && histories.num(r, "pressure_psi") == Some(p)
                    });
                    t_max = pts.iter().fold(t_max, |m, q| m.max(q.0));
                    series.push(
                        Series::new(
                            history_label(outcomes, row, p, frac, &pts),
                            pts,
                            Style::Line,
                        )
                        .of_groups([scheme.name().to_string(), format!("pressure_psi={p}")]),
                    );
                }
                let axis = if log { "log" } else { "linear" };
                let mut ch = Chart::with_series(
                    format!("{}: {title} ({axis} time)", scheme.name()),
                    "time t (h)",
                    "apex displacement w (in)",
                    series,
                );
                if log {
                    ch.log_x = true;
                    ch.x_range = Some((1e-2, 1e5));
                } else {
                    ch.x_range = Some((0.0, 1.05 * t_max));
                }
                ch.y_range = Some(W_FRAME);
                charts.push(ch);
            }
        }
    }
    charts
}

/// "1510 psi (78 %): snap 76.6 h", with how the history stopped and, for a history that leaves
/// [`W_FRAME`], its extreme deflections.
fn history_label(outcomes: &Table, row: &[Cell], p: f64, frac: f64, pts: &[(f64, f64)]) -> String {
    let mut label = format!("{p:.0} psi ({:.0} %)", frac * 100.0);
    match (
        outcomes.text(row, "outcome"),
        outcomes.num(row, "outcome_time_h"),
    ) {
        (Some("snap"), Some(ts)) => label += &format!(": snap {ts:.1} h"),
        (Some("gradual"), Some(ts)) => label += &format!(": gradual, {ts:.0} h"),
        _ => {}
    }
    if let (Some(why), Some(last)) = (
        outcomes.text(row, "stopped"),
        outcomes.num(row, "last_time_h"),
    ) {
        if !why.is_empty() {
            label += &format!("; {why} at {last:.0} h");
        }
    }
    let (lo, hi) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
            (lo.min(q.1), hi.max(q.1))
        });
    let beyond: Vec<String> = [(lo < W_FRAME.0, lo), (hi > W_FRAME.1, hi)]
        .iter()
        .filter(|b| b.0)
        .map(|b| format!("{:.1}", b.1))
        .collect();
    if !beyond.is_empty() {
        label += &format!(" [leaves the frame: w = {} in]", beyond.join(", "));
    }
    label
}

/// Fig. 5: apex displacement against time for the paper's three pressures and 60/70/80 % of ours,
/// by each scheme; the Δt convergence of the snap time.
pub fn creep_buckling(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let pcr = p_critical()?;
    let run = CreepRun::default();
    let mut t = Table::new(&[
        "scheme",
        "pressure_psi",
        "load_fraction",
        "time_h",
        "apex_w_in",
    ]);
    let mut out = vec![Comparison::new(
        "creep_buckling",
        "instantaneous upper critical pressure, psi (E(0) = 4.5082e5)",
        Some(1885.0),
        pcr,
    )];
    let mut outcomes = Table::new(&[
        "scheme",
        "pressure_psi",
        "load_fraction",
        "set",
        "outcome",
        "outcome_time_h",
        "stopped",
        "last_time_h",
    ]);
    let cases: Vec<(f64, &str)> = PAPER_PRESSURES
        .iter()
        .map(|&p| (p, "paper"))
        .chain(FRACTIONS.iter().map(|&f| (f * pcr, "ours")))
        .collect();
    // rows in the order of the panels: the paper's pressures, then ours, by scheme
    for set in ["paper", "ours"] {
        for (scheme, &(p, which)) in SCHEMES.iter().flat_map(|&s| {
            cases
                .iter()
                .filter(move |c| c.1 == set)
                .map(move |c| (s, c))
        }) {
            let c = creep::creep::<f64>(p, scheme, &run)?;
            let frac = p / pcr;
            for &(time, w) in &c.points {
                t.push(vec![
                    scheme.name().into(),
                    p.into(),
                    frac.into(),
                    time.into(),
                    w.into(),
                ])?;
            }
            let stopped = match &c.stopped {
                Some(crate::solve::SolveError::Model(_)) => "shell inverted",
                Some(_) => "solve failed",
                None => "",
            };
            outcomes.push(vec![
                scheme.name().into(),
                p.into(),
                frac.into(),
                which.into(),
                outcome_kind(c.outcome).into(),
                c.outcome.time().map_or(Cell::from(""), Cell::from),
                stopped.into(),
                c.points.last().map_or(0.0, |q| q.0).into(),
            ])?;
            if let Some(ts) = c.outcome.time() {
                out.push(Comparison::new(
                    "creep_buckling",
                    format!(
                        "{} {which} {p:.0} psi: {} time, h",
                        scheme.name(),
                        outcome_kind(c.outcome)
                    ),
                    None,
                    ts,
                ));
            }
            if scheme == Scheme::Paper && which == "paper" && p == PAPER_PRESSURES[2] {
                if let Some(t0) = oscillation_onset(&c) {
                    out.push(Comparison::new(
                        "creep_buckling",
                        "paper scheme, 1510 psi: onset of oscillation, h",
                        Some(60.0),
                        t0,
                    ));
                }
            }
        }
    }
    write_csv(&dir.join("creep_buckling.csv"), &t)?;
    write_csv(&dir.join("creep_buckling_outcomes.csv"), &outcomes)?;
    write_figure(
        &dir.join("creep_buckling.png"),
        &creep_charts(&t, &outcomes),
        3,
        &[&t, &outcomes],
    )?;
    // Δt convergence of the snap time on a fixed geometric grid
    let mut conv = Table::new(&[
        "case",
        "pressure_psi",
        "steps_per_decade",
        "snap_time_h",
        "kind",
    ]);
    let mut series = Vec::new();
    for (name, p) in [
        ("80% of ours", 0.8 * pcr),
        ("70% of ours", 0.7 * pcr),
        ("paper 1510 psi", PAPER_PRESSURES[2]),
        ("paper 1320 psi", PAPER_PRESSURES[1]),
    ] {
        let mut pts = Vec::new();
        for spd in DT_STUDY {
            let r = CreepRun {
                steps_per_decade: spd,
                max_increment: 0.25,
                ..run
            };
            let c = creep::creep::<f64>(p, Scheme::Newton, &r)?;
            if let Some(ts) = c.outcome.time() {
                conv.push(vec![
                    name.into(),
                    p.into(),
                    spd.into(),
                    ts.into(),
                    outcome_kind(c.outcome).into(),
                ])?;
                pts.push((spd, ts));
            }
        }
        if let (Some(&(spd, fine)), true) = (pts.last(), pts.len() > 1) {
            out.push(Comparison::new(
                "creep_buckling",
                format!("newton {name}: snap time at {spd} steps/decade, h"),
                None,
                fine,
            ));
            let rel: Vec<(f64, f64)> = pts
                .iter()
                .map(|&(s, v)| (s, 100.0 * (v - fine) / fine))
                .collect();
            series.push(Series::new(name, rel, Style::LineMarkers));
        }
    }
    write_csv(&dir.join("creep_dt_convergence.csv"), &conv)?;
    let mut ch = Chart::with_series(
        "snap time against Δt, newton (steps cut above 25 % of |u|)",
        "steps per decade of time (Δt = t(10^(1/n) − 1))",
        "snap time − finest (% of finest)",
        series,
    );
    ch.log_x = true;
    write_figure(
        &dir.join("creep_dt_convergence.png"),
        std::slice::from_ref(&ch),
        1,
        &[&conv],
    )?;
    Ok(out)
}

/// Life expectancy: time to snap (or of the gradual passage) against the load fraction, full
/// Newton against the quasi-elastic estimate (E replaced by 1/J(t)).
pub fn creep_life(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let pcr = p_critical()?;
    let run = CreepRun::default();
    let prony = PronySeries::new(E_INF, TERMS.to_vec()).map_err(SceneError::from)?;
    let mut t = Table::new(&[
        "method",
        "load_fraction",
        "pressure_psi",
        "snap_time_h",
        "kind",
    ]);
    let mut out = Vec::new();
    for k in 0..9 {
        let f = (55 + 5 * k) as f64 / 100.0;
        let p = f * pcr;
        let c = creep::creep::<f64>(p, Scheme::Newton, &run)?;
        if let Some(ts) = c.outcome.time() {
            t.push(vec![
                "newton".into(),
                f.into(),
                p.into(),
                ts.into(),
                outcome_kind(c.outcome).into(),
            ])?;
        }
        if let Some(tq) = prony.quasi_elastic_life(f).map_err(SceneError::from)? {
            t.push(vec![
                "quasi-elastic".into(),
                f.into(),
                p.into(),
                tq.into(),
                "snap".into(),
            ])?;
            if let Some(ts) = c.outcome.time() {
                out.push(Comparison::new(
                    "creep_life",
                    format!("load fraction {f:.2}: newton life, h (reference: quasi-elastic)"),
                    Some(tq),
                    ts,
                ));
            }
        }
    }
    write_csv(&dir.join("creep_life.csv"), &t)?;
    // time on the x axis (log), load fraction on y: the usual creep-rupture chart
    let of = |method: &str, kind: &str| {
        t.points("snap_time_h", "load_fraction", |r| {
            t.text(r, "method") == Some(method) && t.text(r, "kind") == Some(kind)
        })
    };
    let mut series = vec![
        Series::new(
            "full Newton: snap",
            of("newton", "snap"),
            Style::LineMarkers,
        )
        .of_groups(["newton", "snap"]),
        Series::new(
            "quasi-elastic: E → 1/J(t)",
            of("quasi-elastic", "snap"),
            Style::Dashed,
        )
        .of_groups(["quasi-elastic", "snap"]),
    ];
    let gradual = of("newton", "gradual");
    if !gradual.is_empty() {
        series.insert(
            1,
            Series::new(
                "full Newton: gradual (largest dw/dt)",
                gradual,
                Style::Markers,
            )
            .of_groups(["newton", "gradual"]),
        );
    }
    let mut ch = Chart::with_series(
        "PMMA window: life against load (p / p_cr, p_cr = instantaneous upper critical)",
        "time to snap t (h)",
        "load fraction p / p_cr",
        series,
    );
    ch.log_x = true;
    ch.y_range = Some((0.5, 1.0));
    write_figure(
        &dir.join("creep_life.png"),
        std::slice::from_ref(&ch),
        1,
        &[&t],
    )?;
    Ok(out)
}
