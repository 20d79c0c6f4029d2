//! Work–precision of the natural-rubber disk (§6.5).
use super::routes::{Route, Tangent};
use super::{rel, row, timed, SceneStudy};
use crate::scenes::{disk, SceneError};

/// The natural-rubber disk (§6.5, h/a ≈ 10⁻³): the pressure at pole stretch 3 against the
/// converged 400-frustum value, axisymmetric meshes and the quarter-disk triangles, f64 and f32.
pub fn study() -> Result<SceneStudy, SceneError> {
    let p = disk::Params::natural_rubber();
    let at = |r: disk::DiskPath| match r.pressure_at_compare {
        Some(v) => Ok((v, r.model, r.iterations)),
        None => Err(SceneError::Path(format!(
            "{} never reached the stretch",
            r.model
        ))),
    };
    let (reference, _, _) = at(disk::run::<f64>(&p, disk::Discretization::Axisym(400))?)?;
    let mut rows = Vec::new();
    let prod = Tangent::Kernel(Route::Production);
    let models = [6, 12, 25, 50, 100]
        .map(disk::Discretization::Axisym)
        .into_iter()
        .chain([disk::Discretization::study()[4]]);
    for d in models {
        let ((v, model, it), t) = timed(|| at(disk::run::<f64>(&p, d)?))?;
        rows.push(row(model, prod.name(), "f64", rel(v, reference), t, it));
        if let Ok(((v, model, it), t)) = timed(|| at(disk::run::<f32>(&p, d)?)) {
            rows.push(row(model, prod.name(), "f32", rel(v, reference), t, it));
        }
    }
    Ok(SceneStudy {
        scene: "natural_rubber_disk",
        quantity: "pressure at pole stretch 3",
        against: "converged axisym-400",
        reference: format!(
            "pressure at pole stretch {} against the converged axisym-400 value {reference:.6e} kg/cm²",
            p.compare_stretch
        ),
        rows,
    })
}
