//! Work–precision of the clamped rubber sheet (§6.3).
use super::{rel, row, timed, SceneStudy};
use crate::scenes::{sheet, SceneError};

/// The sheet of §6.3 (20 cm, clamped grips): the grip force at stretch 2 against the
/// independent Q9 reference [`crate::exact::sheet_reference::EDGE_FORCE_KG`] (Richardson
/// extrapolated, ± 1.2·10⁻⁷ kg), CST meshes in f64 and f32.
pub fn study() -> Result<SceneStudy, SceneError> {
    use crate::exact::sheet_reference::{EDGE_FORCE_ERR_KG, EDGE_FORCE_KG};
    let p = sheet::Params::paper(20.0);
    let reference = EDGE_FORCE_KG;
    let mut rows = Vec::new();
    let to_row = |(r, t): (sheet::EdgeForce, f64), precision| {
        row(
            format!("tri-{}", r.elements),
            "production AD",
            precision,
            rel(r.edge_force_kg, reference),
            t,
            r.iterations,
        )
    };
    for n in [1, 2, 3, 4, 6, 8, 12] {
        rows.push(to_row(timed(|| sheet::run::<f64>(&p, n))?, "f64"));
        // an f32 run that fails has no row
        if let Ok(run) = timed(|| sheet::run::<f32>(&p, n)) {
            rows.push(to_row(run, "f32"));
        }
    }
    Ok(SceneStudy {
        scene: "sheet",
        quantity: "grip force at stretch 2",
        against: "independent Q9 reference",
        reference: format!(
            "grip force at stretch 2 against the independent extrapolated Q9 value {reference:.9} ± {EDGE_FORCE_ERR_KG:.0e} kg (exact::sheet_reference)"
        ),
        rows,
    })
}
