//! Work–precision of the stiffened panel (§6.1).
use super::{rel, row, timed, SceneStudy};
use crate::scenes::{panel, SceneError};

/// The stiffened panel (Oden & Kubitza §6.1, Kuhn's shear-lag case): the edge-bar
/// stress at x = L − 2b against the converged 192 × 32 mesh.
pub fn study() -> Result<SceneStudy, SceneError> {
    let p = panel::Params::paper();
    let x = p.length - 2.0 * p.half_width;
    let stress = |nx: usize, ny: usize| -> Result<(f64, String, usize), SceneError> {
        let r = panel::run::<f64>(&p, nx, ny)?;
        Ok((panel::stress_at(&r.exterior, x), r.model, r.iterations))
    };
    let (reference, ref_model, _) = stress(192, 32)?;
    let mut rows = Vec::new();
    for (nx, ny) in [(6, 1), (12, 2), (24, 4), (48, 8), (96, 16)] {
        let ((s, model, it), t) = timed(|| stress(nx, ny))?;
        rows.push(row(model, "production AD", "f64", rel(s, reference), t, it));
    }
    Ok(SceneStudy {
        scene: "panel",
        quantity: "edge-bar stress at x = L − 2b",
        against: "converged 192 × 32",
        reference: format!(
            "edge-bar stress at x = L − 2b against the converged {ref_model} value {reference:.5} kg/cm²"
        ),
        rows,
    })
}
