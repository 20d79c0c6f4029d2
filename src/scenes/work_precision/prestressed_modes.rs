//! Work–precision of the prestressed clamped disk's transverse frequencies.
use super::{rel, row, timed, SceneStudy};
use crate::scenes::{modes, SceneError};

/// The prestressed clamped disk: the worst of its lowest transverse frequencies against the
/// closed form, axisymmetric meshes and whole-disk triangle meshes.
pub fn study() -> Result<SceneStudy, SceneError> {
    let p = modes::PrestressParams::standard();
    let wanted = 4;
    let worst = |r: &modes::PrestressRun| {
        r.rows
            .iter()
            .map(|m| rel(m.omega, m.omega_exact))
            .fold(0.0, f64::max)
    };
    let mut rows = Vec::new();
    let models = [8, 16, 32, 64]
        .map(modes::PrestressModel::Axisym)
        .into_iter()
        .chain([4, 8].map(|rings| modes::PrestressModel::Disk { rings }));
    for m in models {
        let (r, t) = timed(|| modes::prestressed_disk::<f64>(&p, m, wanted))?;
        // a mesh that resolves none of the wanted modes has no error to show
        if !r.rows.is_empty() {
            rows.push(row(
                r.model.clone(),
                "production AD",
                "f64",
                worst(&r),
                t,
                0,
            ));
        }
    }
    Ok(SceneStudy {
        scene: "prestressed_modes",
        quantity: "worst of the lowest 4 transverse ω",
        against: "exact closed form",
        reference: format!(
            "worst relative error of the lowest {wanted} transverse frequencies (of those the model resolves) against the closed-form prestressed-membrane frequencies"
        ),
        rows,
    })
}
