//! Work against precision per scene: every row a whole scene run (wall time, Newton iterations)
//! and its relative error against the scene's exact or converged reference. Axes of variation:
//! mesh, model kind, f32/f64, tangent route (production AD, element-level AD, hand-derived,
//! finite-difference Jacobian), Gauss rule, path step and time step. Pure data.
use crate::scenes::SceneError;
use std::time::Instant;

pub mod aluminium_membrane;
pub mod balloon;
pub mod balloon_modes;
pub mod cap_limit_loads;
pub mod caps;
pub mod creep;
pub mod creep_life;
pub mod disk;
pub mod inflated_disk_modes;
pub mod natural_rubber_disk;
pub mod panel;
pub mod pmma;
pub mod prestressed_modes;
pub mod routes;
pub mod shallow_cap;
pub mod sheet;
pub mod voigt_creep;

/// One run.
#[derive(Debug, Clone)]
pub struct Row {
    /// Model: kind and element count (`axisym-25`, `sector90-256`, `5el`).
    pub model: String,
    /// Method: tangent route, path method or scheme, with its step where it varies.
    pub method: String,
    /// `f32` or `f64`.
    pub precision: &'static str,
    /// Relative error against the reference.
    pub error: f64,
    /// Wall time of the whole run, ms.
    pub wall_ms: f64,
    /// Newton iterations in all.
    pub iterations: usize,
}

/// The rows of one scene and what they are measured against.
#[derive(Debug, Clone)]
pub struct SceneStudy {
    /// Scene name (file suffix).
    pub scene: &'static str,
    /// The compared quantity and its reference (exact or converged), in full.
    pub reference: String,
    /// The compared quantity, short.
    pub quantity: &'static str,
    /// What it is compared against, short (`exact closed form`, `converged axisym-400`).
    pub against: &'static str,
    /// The runs.
    pub rows: Vec<Row>,
}

/// Run `f` and time it, ms; runs shorter than 30 ms are repeated twice more and the fastest
/// time kept (the machine is shared: the minimum is the cost, the rest is noise).
pub(crate) fn timed<T>(f: impl Fn() -> Result<T, SceneError>) -> Result<(T, f64), SceneError> {
    let t = Instant::now();
    let out = f()?;
    let mut best = t.elapsed().as_secs_f64() * 1e3;
    if best < 30.0 {
        for _ in 0..2 {
            let t = Instant::now();
            f()?;
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok((out, best))
}

pub(crate) fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Error targets of the cheapest-run summary: 1 % and 0.1 %.
pub const TARGETS: [f64; 2] = [1e-2, 1e-3];

impl SceneStudy {
    /// The cheapest run (least wall time) whose error is at most `target`, if any reaches it.
    pub fn cheapest(&self, target: f64) -> Option<&Row> {
        self.rows
            .iter()
            .filter(|r| r.error <= target)
            .min_by(|a, b| a.wall_ms.total_cmp(&b.wall_ms))
    }
}

pub(crate) fn row(
    model: String,
    method: &str,
    precision: &'static str,
    error: f64,
    wall_ms: f64,
    it: usize,
) -> Row {
    Row {
        model,
        method: method.into(),
        precision,
        error,
        wall_ms,
        iterations: it,
    }
}

/// Every scene study.
pub fn all() -> Result<Vec<SceneStudy>, SceneError> {
    Ok(vec![
        disk::study()?,
        sheet::study()?,
        balloon::study()?,
        shallow_cap::study()?,
        pmma::study()?,
        creep::study()?,
        natural_rubber_disk::study()?,
        panel::study()?,
        voigt_creep::study()?,
        prestressed_modes::study()?,
        aluminium_membrane::study()?,
        creep_life::study()?,
        inflated_disk_modes::study()?,
        balloon_modes::study()?,
        cap_limit_loads::study()?,
    ])
}
