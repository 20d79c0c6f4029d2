//! Work against precision of the elasto-plastic aluminium membrane (Oden & Kubitza §6.2, Fig. 8):
//! the centre deflection of the J2 sheet under follower pressure at 6.8 kg/cm², three times the
//! first-yield pressure of the finest mesh of the figure (p_y = 2.262 kg/cm² on 8192 triangles;
//! Fig. 8 ends at 3 p_y = 6.786 kg/cm²), far into the plastic range.
//!
//! Axes: the quarter mesh (CST triangles) in f64 and f32, and the load steps per decade of the
//! path (the plastic history is committed at every converged step: the return mapping is a
//! backward-Euler step in the strain increment, so the path carries a step-size error). The
//! elastic law is not an axis: it is other physics, not a cheaper approximation of this one.
//!
//! The reference is a Richardson extrapolation in mesh and step, taken as separable,
//! w(h, Δ) ≈ w* + A h^p + B Δ^q: the mesh limit from 128, 512 and 2048 triangles at 48 steps per
//! decade, plus the step correction from 48, 96 and 192 steps per decade on 512 triangles, each
//! with its observed order. (Doubling the steps per decade halves Δp = p (10^{1/s} − 1) up to
//! 2.5 %, which the order estimate log₂ of the difference ratio absorbs.) The runs it uses are
//! the study's own rows, so it costs nothing beyond them.
use super::{rel, row, timed, SceneStudy};
use crate::exact::sheet_reference::{richardson, Extrapolation};
use crate::scalar::Float;
use crate::scenes::aluminium::{path, Load, Params};
use crate::scenes::SceneError;

/// The compared pressure, kg/cm² (3.0 p_y of the 8192-triangle sheet).
pub const PRESSURE: f64 = 6.8;
/// Quarter meshes n × n of the mesh axis (8n² triangles in the whole sheet).
pub const MESHES: [usize; 4] = [2, 4, 8, 16];
/// Load steps per decade of the mesh axis.
pub const MESH_STEPPING: f64 = 48.0;
/// Load steps per decade of the step axis (the figure's path has 12).
pub const STEPPINGS: [f64; 6] = [6.0, 12.0, 24.0, 48.0, 96.0, 192.0];
/// Quarter mesh of the step axis (512 triangles).
pub const STEP_MESH: usize = 8;

/// The Richardson reference and its two extrapolations.
#[derive(Debug, Clone, Copy)]
pub struct Reference {
    /// Extrapolated centre deflection, cm: the mesh limit plus the step correction.
    pub deflection: f64,
    /// In the mesh: 128, 512, 2048 triangles at [`MESH_STEPPING`].
    pub mesh: Extrapolation,
    /// In the load step: [`STEPPINGS`] 48, 96, 192 on [`STEP_MESH`].
    pub step: Extrapolation,
}

/// Centre deflection (cm) at [`PRESSURE`] of the plastic sheet on the n × n quarter mesh, full
/// Newton with `steps_per_decade`; and the Newton iterations of the path.
fn deflection<F: Float>(n: usize, steps_per_decade: f64) -> Result<(f64, usize), SceneError> {
    let p = Params {
        steps_per_decade,
        ..Params::paper()
    };
    let (d, _) = path(&p, n, p.plastic::<F>()?, PRESSURE, Load::Follower)?;
    let w = d.deflection_at(PRESSURE).ok_or(SceneError::Path(format!(
        "the path never reached {PRESSURE} kg/cm²"
    )))?;
    Ok((w, d.iterations))
}

fn triangles(n: usize) -> String {
    format!("tri-{}", 8 * n * n)
}

fn extrapolate(f: [f64; 3], what: &str) -> Result<Extrapolation, SceneError> {
    richardson(f).ok_or(SceneError::Path(format!(
        "{what}: the differences {f:?} are not in the asymptotic range"
    )))
}

/// The study.
pub fn study() -> Result<SceneStudy, SceneError> {
    Ok(study_and_reference()?.0)
}

/// The study and its reference (the observed orders with it).
pub fn study_and_reference() -> Result<(SceneStudy, Reference), SceneError> {
    // (model, method, precision, w, ms, iterations); errors once the reference is known
    let mut runs = Vec::new();
    let mut mesh_w = Vec::new();
    for n in MESHES {
        let ((w, it), t) = timed(|| deflection::<f64>(n, MESH_STEPPING))?;
        mesh_w.push(w);
        let method = format!("Newton, {MESH_STEPPING} load steps per decade");
        runs.push((triangles(n), method.clone(), "f64", w, t, it));
        if let Ok(((w, it), t)) = timed(|| deflection::<f32>(n, MESH_STEPPING)) {
            runs.push((triangles(n), method, "f32", w, t, it));
        }
    }
    let mut step_w = Vec::new();
    for spd in STEPPINGS {
        let ((w, it), t) = timed(|| deflection::<f64>(STEP_MESH, spd))?;
        step_w.push(w);
        let model = triangles(STEP_MESH);
        runs.push((
            model.clone(),
            format!("Newton on {model} {spd}/decade"),
            "f64",
            w,
            t,
            it,
        ));
    }
    let mesh = extrapolate([mesh_w[1], mesh_w[2], mesh_w[3]], "mesh")?;
    let step = extrapolate([step_w[3], step_w[4], step_w[5]], "load step")?;
    // separable errors: the step correction of 48 steps per decade measured on 512 triangles
    let reference = Reference {
        deflection: mesh.value + (step.value - step_w[3]),
        mesh,
        step,
    };
    let w_ref = reference.deflection;
    let rows = runs
        .into_iter()
        .map(|(model, method, precision, w, t, it)| {
            row(model, &method, precision, rel(w, w_ref), t, it)
        })
        .collect();
    let study = SceneStudy {
        scene: "aluminium_membrane",
        quantity: "centre deflection at 6.8 kg/cm² (3 p_y)",
        against: "Richardson mesh × step",
        reference: format!(
            "J2 sheet, follower pressure: centre deflection at {PRESSURE} kg/cm² against the Richardson extrapolation {w_ref:.6} cm (mesh: 128/512/2048 triangles at {MESH_STEPPING}/decade, observed order {:.2}, correction {:.2e} cm; load step: 48/96/192 per decade on 512 triangles, observed order {:.2}, correction {:.2e} cm)",
            mesh.order, mesh.error, step.order, step.error
        ),
        rows,
    };
    Ok((study, reference))
}
