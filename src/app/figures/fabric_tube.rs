//! `fabric_tube.{csv,png}` (issue 18, item 4): the closed fabric tube at the largest pressure
//! against the fibre angle — hoop and axial stretch, twist per unit length and fibre stretch of
//! the FE segment (single ply, balanced two-ply) beside the closed form of the uniform state,
//! and where the two-ply axial strain changes sign. The PNG is drawn from the CSV's rows.
use super::{chart, series, Comparison, FigureError};
use crate::exact::fabric_tube::{axial_strain_crossing, linear_crossing, uniform_state, Layup};
use crate::report::{write_csv, write_figure, Cell, Chart, Style, Table};
use crate::scenes::fabric_tube::{self, fe_crossing, netting_angle_deg, Measured, Params, Row};
use std::path::Path;

/// The FE single ply.
pub const FE_SINGLE: &str = "FE single ply";
/// The closed form of the single ply.
pub const CLOSED_FORM: &str = "closed-form";
/// The FE balanced two-ply.
pub const FE_TWO_PLY: &str = "FE two-ply +-alpha";
/// The closed form of the balanced two-ply.
pub const CLOSED_FORM_TWO_PLY: &str = "closed-form two-ply +-alpha";
/// The FE two-ply where its axial strain is zero (interpolated between the bracketing angles).
pub const FE_CROSSING: &str = "FE two-ply axial strain zero";
/// The closed-form two-ply where its axial strain is zero (bisection on the angle).
pub const CLOSED_FORM_CROSSING: &str = "closed-form two-ply axial strain zero";

const HEADER: [&str; 7] = [
    "model",
    "angle_deg",
    "pressure_kg_cm2",
    "hoop_stretch",
    "axial_stretch",
    "twist_rad_per_cm",
    "fibre_stretch",
];

fn push(t: &mut Table, model: &str, angle: f64, p: f64, m: &Measured) -> Result<(), FigureError> {
    t.push(vec![
        Cell::from(model.to_string()),
        angle.into(),
        p.into(),
        m.hoop_stretch.into(),
        m.axial_stretch.into(),
        m.twist_per_length.into(),
        m.fibre_stretch.into(),
    ])?;
    Ok(())
}

/// The rows of `fabric_tube.csv`: per angle the FE and closed-form states of both tubes, then
/// the two-ply crossings.
pub fn tube_table(
    single: &[Row],
    balanced: &[Row],
    crossings: &[(&str, f64, Measured)],
    pressure: f64,
) -> Result<Table, FigureError> {
    let mut t = Table::new(&HEADER);
    for (rows, fe, cf) in [
        (single, FE_SINGLE, CLOSED_FORM),
        (balanced, FE_TWO_PLY, CLOSED_FORM_TWO_PLY),
    ] {
        for r in rows {
            push(&mut t, fe, r.angle_deg, r.pressure, &r.fe)?;
        }
        for r in rows {
            push(&mut t, cf, r.angle_deg, r.pressure, &r.closed_form)?;
        }
    }
    for (model, angle, m) in crossings {
        push(&mut t, model, *angle, pressure, m)?;
    }
    Ok(t)
}

fn interpolate(a: &Measured, b: &Measured, t: f64) -> Measured {
    let l = |x: f64, y: f64| x + t * (y - x);
    Measured {
        hoop_stretch: l(a.hoop_stretch, b.hoop_stretch),
        axial_stretch: l(a.axial_stretch, b.axial_stretch),
        twist_per_length: l(a.twist_per_length, b.twist_per_length),
        fibre_stretch: l(a.fibre_stretch, b.fibre_stretch),
    }
}

/// The panels, from the table alone.
fn charts(t: &Table, title_crossing: &str) -> Vec<Chart> {
    let model = |m: &'static str| move |r: &[Cell]| t.text(r, "model") == Some(m);
    let x = "fibre angle to the axis alpha [deg]";
    let pair = |y: &str, fe: &'static str, cf: &'static str, what: &str| {
        vec![
            series(
                format!("{what}, {fe}"),
                t.points("angle_deg", y, model(fe)),
                Style::Markers,
            )
            .of_groups([fe, y]),
            series(
                format!("{what}, {cf}"),
                t.points("angle_deg", y, model(cf)),
                Style::Line,
            )
            .of_groups([cf, y]),
        ]
    };
    let stretches = |fe: &'static str, cf: &'static str, title: &str, extra: Vec<_>| {
        let mut s = pair("hoop_stretch", fe, cf, "hoop");
        s.extend(pair("axial_stretch", fe, cf, "axial"));
        s.extend(extra);
        chart(title, x, "stretch [-]", s)
    };
    let crossing = vec![
        series(
            FE_CROSSING,
            t.points("angle_deg", "axial_stretch", model(FE_CROSSING)),
            Style::Markers,
        ),
        series(
            CLOSED_FORM_CROSSING,
            t.points("angle_deg", "axial_stretch", model(CLOSED_FORM_CROSSING)),
            Style::Markers,
        ),
    ];
    let mut twist = pair("twist_rad_per_cm", FE_SINGLE, CLOSED_FORM, "single");
    twist.extend(pair(
        "twist_rad_per_cm",
        FE_TWO_PLY,
        CLOSED_FORM_TWO_PLY,
        "two-ply",
    ));
    let mut fibre = pair("fibre_stretch", FE_SINGLE, CLOSED_FORM, "single");
    fibre.extend(pair(
        "fibre_stretch",
        FE_TWO_PLY,
        CLOSED_FORM_TWO_PLY,
        "two-ply",
    ));
    vec![
        stretches(
            FE_SINGLE,
            CLOSED_FORM,
            "Single ply at alpha, p = 0.05 kg/cm2",
            Vec::new(),
        ),
        stretches(FE_TWO_PLY, CLOSED_FORM_TWO_PLY, title_crossing, crossing),
        chart(
            "Twist per unit reference length",
            x,
            "twist [rad/cm]",
            twist,
        ),
        chart("Fibre stretch", x, "fibre stretch [-]", fibre),
    ]
}

/// The scene: CSV, PNG, comparison rows (per angle the FE against the closed form, and the
/// two-ply crossing angle).
pub fn fabric_tube(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = Params::standard();
    let sweep = fabric_tube::run(&p)?;
    let lo = 50f64.to_radians();
    let hi = 60f64.to_radians();
    let cf_angle = axial_strain_crossing(&p.tube, p.pressure, lo, hi)
        .map_err(crate::scenes::SceneError::from)?;
    let linear = linear_crossing(&p.tube, lo, hi).map_err(crate::scenes::SceneError::from)?;
    let cf_state: Measured = uniform_state(&p.tube, Layup::Balanced(cf_angle), p.pressure)
        .map_err(crate::scenes::SceneError::from)?
        .into();
    let mut crossings = vec![(CLOSED_FORM_CROSSING, cf_angle.to_degrees(), cf_state)];
    let fe = fe_crossing(&sweep.balanced);
    if let Some((a, b, angle)) = fe {
        let ra = sweep.balanced.iter().find(|r| r.angle_deg == a);
        let rb = sweep.balanced.iter().find(|r| r.angle_deg == b);
        if let (Some(ra), Some(rb)) = (ra, rb) {
            let m = interpolate(&ra.fe, &rb.fe, (angle - a) / (b - a));
            crossings.push((FE_CROSSING, angle, m));
        }
    }
    let table = tube_table(&sweep.single, &sweep.balanced, &crossings, p.pressure)?;
    write_csv(&dir.join("fabric_tube.csv"), &table)?;
    let title = format!(
        "Two-ply: axial strain 0 at {:.2} (FE), {:.2} deg",
        fe.map_or(f64::NAN, |c| c.2),
        cf_angle.to_degrees(),
    );
    // the small-strain estimate and the netting angle, for the comparison rows
    let (linear, netting) = (linear.to_degrees(), netting_angle_deg());
    write_figure(
        &dir.join("fabric_tube.png"),
        &charts(&table, &title),
        2,
        &[&table],
    )?;
    let mut out = Vec::new();
    for r in sweep.single.iter().chain(&sweep.balanced) {
        let which = match r.ply {
            fabric_tube::Ply::Single => "single ply",
            fabric_tube::Ply::Balanced => "two-ply",
        };
        out.push(Comparison::new(
            "fabric_tube",
            format!("hoop stretch, {which}, alpha = {:.2} deg", r.angle_deg),
            Some(r.closed_form.hoop_stretch),
            r.fe.hoop_stretch,
        ));
        out.push(Comparison::new(
            "fabric_tube",
            format!("axial stretch, {which}, alpha = {:.2} deg", r.angle_deg),
            Some(r.closed_form.axial_stretch),
            r.fe.axial_stretch,
        ));
        if r.ply == fabric_tube::Ply::Single {
            out.push(Comparison::new(
                "fabric_tube",
                format!("twist [rad/cm], single ply, alpha = {:.2} deg", r.angle_deg),
                Some(r.closed_form.twist_per_length),
                r.fe.twist_per_length,
            ));
        }
    }
    out.push(Comparison::new(
        "fabric_tube",
        "two-ply axial strain sign change, small-strain estimate vs netting [deg]",
        Some(netting),
        linear,
    ));
    out.push(Comparison::new(
        "fabric_tube",
        "two-ply axial strain changes sign [deg]",
        Some(cf_angle.to_degrees()),
        fe.map_or(f64::NAN, |c| c.2),
    ));
    Ok(out)
}
