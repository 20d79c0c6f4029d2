//! `disk_transient.{csv,png}`: the §6.4 inflated disk suddenly pressurised
//! ([`crate::scenes::disk_transient`]), its period against 2π/ω₁ and the trapezoidal rule's
//! period elongation against the time step. The PNG is drawn from the CSV's rows alone.
//!
//! The CSV's rows are told apart by `model`:
//! - `axisym-40 history dt = T1/N` (N = 10, 80): the pole height along the history, t_s and
//!   pole_height_cm;
//! - `axisym-40 Newmark`: one row per N, the measured period period_fe_s, T₁ = 2π/ω₁ in
//!   period_linear_s, period_elongation = T_fe/T₁ − 1 and the closed form at that ω₁Δt in
//!   period_elongation_reference;
//! - `trapezoidal rule (w1 dt/2)/atan(w1 dt/2) - 1`: the exact period elongation of the rule on
//!   a linear oscillator ([`crate::dynamics::transient::period_elongation`]) against ω₁Δt;
//! - `leading order (w1 dt)^2/12`: its first term;
//! - `k 2pi/omega1 (mode 1 about p1)`: the times k·T₁ at the starting pole height, where a pure
//!   mode-1 oscillation at ω₁ is back at its start;
//! - `static equilibrium at p1`: the pole height of the static state the motion oscillates
//!   about.
//!
//! Empty cells are the columns a group does not have.
use super::{chart, series, Comparison, FigureError};
use crate::dynamics::transient::period_elongation;
use crate::report::{write_csv, write_png_grid, Cell, Chart, Style, Table};
use crate::scenes::disk_transient::{run, Params};
use crate::scenes::modes::SuddenPressureRuns;
use std::path::Path;

/// Steps per period whose histories are written and drawn.
pub const HISTORIES: [usize; 2] = [10, 80];
/// The closed form's group.
pub const CLOSED_FORM: &str = "trapezoidal rule (w1 dt/2)/atan(w1 dt/2) - 1";
/// Its leading term's group.
pub const LEADING_ORDER: &str = "leading order (w1 dt)^2/12";
/// The marks of k·T₁.
pub const PERIOD_MARKS: &str = "k 2pi/omega1 (mode 1 about p1)";
/// The static state at p₁.
pub const STATIC: &str = "static equilibrium at p1";

const HEADER: [&str; 10] = [
    "model",
    "steps_per_period",
    "omega1_dt",
    "dt_s",
    "t_s",
    "pole_height_cm",
    "period_fe_s",
    "period_linear_s",
    "period_elongation",
    "period_elongation_reference",
];

fn history_name(frusta: usize, spp: usize) -> String {
    format!("axisym-{frusta} history dt = T1/{spp}")
}

fn newmark_name(frusta: usize) -> String {
    format!("axisym-{frusta} Newmark")
}

/// A row of `model` with the named cells filled and the others empty.
fn row(model: &str, cells: &[(&str, Cell)]) -> Vec<Cell> {
    HEADER
        .iter()
        .enumerate()
        .map(|(i, h)| {
            if i == 0 {
                Cell::from(model)
            } else {
                cells
                    .iter()
                    .find(|(c, _)| c == h)
                    .map_or(Cell::from(""), |(_, v)| v.clone())
            }
        })
        .collect()
}

/// The rows of `disk_transient.csv` (layout in the module doc).
pub fn table(p: &Params, r: &SuddenPressureRuns) -> Result<Table, FigureError> {
    let mut t = Table::new(&HEADER);
    let w1 = r.omega1;
    let period = 2.0 * std::f64::consts::PI / w1;
    for s in r
        .runs
        .iter()
        .filter(|s| HISTORIES.contains(&s.steps_per_period))
    {
        let name = history_name(p.frusta, s.steps_per_period);
        for &(time, z) in &s.pole {
            t.push(row(
                &name,
                &[
                    ("steps_per_period", Cell::from(s.steps_per_period)),
                    ("omega1_dt", (w1 * s.dt).into()),
                    ("dt_s", s.dt.into()),
                    ("t_s", time.into()),
                    ("pole_height_cm", z.into()),
                    ("period_linear_s", s.period_linear.into()),
                ],
            ))?;
        }
    }
    for s in &r.runs {
        t.push(row(
            &newmark_name(p.frusta),
            &[
                ("steps_per_period", Cell::from(s.steps_per_period)),
                ("omega1_dt", (w1 * s.dt).into()),
                ("dt_s", s.dt.into()),
                ("period_fe_s", s.period_fe.into()),
                ("period_linear_s", s.period_linear.into()),
                (
                    "period_elongation",
                    (s.period_fe / s.period_linear - 1.0).into(),
                ),
                (
                    "period_elongation_reference",
                    period_elongation(w1 * s.dt).into(),
                ),
            ],
        ))?;
    }
    // the closed form and its leading term over ω₁Δt = 0.05 … 1, logarithmically
    let samples = 41;
    for (name, f) in [
        (CLOSED_FORM, period_elongation as fn(f64) -> f64),
        (LEADING_ORDER, |x: f64| x * x / 12.0),
    ] {
        for i in 0..samples {
            let x = 0.05 * 20f64.powf(i as f64 / (samples - 1) as f64);
            t.push(row(
                name,
                &[
                    ("omega1_dt", x.into()),
                    ("period_elongation_reference", f(x).into()),
                ],
            ))?;
        }
    }
    for k in 1..=p.periods {
        t.push(row(
            PERIOD_MARKS,
            &[
                ("t_s", (k as f64 * period).into()),
                ("pole_height_cm", r.pole_start.into()),
                ("period_linear_s", period.into()),
            ],
        ))?;
    }
    for time in [0.0, p.periods as f64 * period] {
        t.push(row(
            STATIC,
            &[
                ("t_s", time.into()),
                ("pole_height_cm", r.pole_static.into()),
            ],
        ))?;
    }
    Ok(t)
}

/// The two panels, from the table alone.
fn charts(t: &Table, p: &Params) -> Vec<Chart> {
    let model = |m: String| move |r: &[Cell]| t.text(r, "model") == Some(m.as_str());
    let mut left = Vec::new();
    for (i, &spp) in HISTORIES.iter().enumerate() {
        let name = history_name(p.frusta, spp);
        let style = if i == 0 {
            Style::LineMarkers
        } else {
            Style::Line
        };
        left.push(series(
            name.clone(),
            t.points("t_s", "pole_height_cm", model(name)),
            style,
        ));
    }
    left.push(series(
        PERIOD_MARKS,
        t.points("t_s", "pole_height_cm", model(PERIOD_MARKS.into())),
        Style::Markers,
    ));
    left.push(series(
        STATIC,
        t.points("t_s", "pole_height_cm", model(STATIC.into())),
        Style::Dashed,
    ));
    // headroom above the histories for the legend
    let (lo, hi) = left
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.1))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
    let mut c1 = chart(
        &format!(
            "Disk (Sec. 6.4), {} frusta: pressure {} -> {} kg/cm2 at t = 0",
            p.frusta, p.p0, p.p1
        ),
        "t (s)",
        "pole height (cm)",
        left,
    );
    c1.y_range = Some((lo - 0.05 * (hi - lo), hi + 0.6 * (hi - lo)));
    let fe = newmark_name(p.frusta);
    let mut c2 = chart(
        "Period of the mode-1 coordinate against 2pi/omega1",
        "omega1 dt (rad)",
        "period elongation T_fe / T1 - 1",
        vec![
            series(
                fe.clone(),
                t.points("omega1_dt", "period_elongation", model(fe)),
                Style::Markers,
            ),
            series(
                CLOSED_FORM,
                t.points(
                    "omega1_dt",
                    "period_elongation_reference",
                    model(CLOSED_FORM.into()),
                ),
                Style::Line,
            ),
            series(
                LEADING_ORDER,
                t.points(
                    "omega1_dt",
                    "period_elongation_reference",
                    model(LEADING_ORDER.into()),
                ),
                Style::Dashed,
            ),
        ],
    );
    c2.log_x = true;
    c2.log_y = true;
    vec![c1, c2]
}

/// The scene: CSV, PNG, comparison rows (per time step the measured period elongation against
/// the closed form, and T₁).
pub fn disk_transient(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = Params::standard();
    let r = run(&p)?;
    let t = table(&p, &r)?;
    write_csv(&dir.join("disk_transient.csv"), &t)?;
    write_png_grid(&dir.join("disk_transient.png"), &charts(&t, &p), 2)?;
    let mut out = vec![Comparison::new(
        "disk_transient",
        format!("T1 = 2pi/omega1 about p = {} kg/cm2 [s]", p.p1),
        None,
        2.0 * std::f64::consts::PI / r.omega1,
    )];
    for s in &r.runs {
        out.push(Comparison::new(
            "disk_transient",
            format!("T_fe/T1 - 1 at dt = T1/{}", s.steps_per_period),
            Some(period_elongation(r.omega1 * s.dt)),
            s.period_fe / s.period_linear - 1.0,
        ));
    }
    Ok(out)
}
