//! Work against precision of the PMMA window's life curve (Larsen & Popov example 2, Fig. 5; the
//! `creep_life` figure): the time to snap at load fractions p/p_cr = 0.65, 0.8 and 0.95 of the
//! instantaneous upper critical pressure (the low end, middle and high end of the snapping part
//! of the figure's curve: lives of about 480, 61 and 6 h), the worst relative error over them
//! against full Newton with 80 steps per decade. Every row is a whole life curve (three creep
//! histories) on the 6-element window.
//!
//! Axes: the scheme (full Newton, the paper's one-correction scheme and its fix) and the steps
//! per decade of the time grid. A one-correction scheme has no equilibrium check, so it never
//! detects a snap: its time is that of the largest deflection rate of a gradual passage
//! ([`creep::gradual`]); where it shows no passage into the snapped shape at some fraction, or
//! one completed within the loading increments, the curve has no worst error and no row
//! ([`LifeCurve::missed`]).
use super::{rel, row, timed, SceneStudy};
use crate::scenes::creep::{self, CreepRun, Outcome};
use crate::scenes::SceneError;
use crate::solve::Scheme;

/// Load fractions of the instantaneous upper critical pressure.
pub const FRACTIONS: [f64; 3] = [0.65, 0.8, 0.95];
/// Steps per decade of the rows.
pub const STEPPINGS: [f64; 4] = [5.0, 10.0, 20.0, 40.0];
/// Steps per decade of the Newton reference.
pub const REFERENCE_STEPPING: f64 = 80.0;

/// One scheme's life curve at one time grid.
#[derive(Debug, Clone)]
pub struct LifeCurve {
    /// The scheme.
    pub scheme: Scheme,
    /// Steps per decade of the time grid.
    pub steps_per_decade: f64,
    /// (load fraction, how the history ended) per fraction of [`FRACTIONS`].
    pub outcomes: Vec<(f64, Outcome)>,
    /// Accepted points of all its histories.
    pub steps: usize,
}

impl LifeCurve {
    /// The worst relative error of the life times against `reference` (one per fraction);
    /// None if some fraction has no time.
    pub fn worst_error(&self, reference: &[f64]) -> Option<f64> {
        self.outcomes
            .iter()
            .zip(reference)
            .map(|((_, o), &r)| o.time().map(|t| rel(t, r)))
            .try_fold(0.0, |worst: f64, e| e.map(|e| worst.max(e)))
    }

    /// Fractions at which the history has no life time.
    pub fn missed(&self) -> Vec<f64> {
        self.outcomes
            .iter()
            .filter(|(_, o)| o.time().is_none())
            .map(|(f, _)| *f)
            .collect()
    }

    /// Fractions at which the end was classified a gradual passage, not a snap.
    pub fn gradual(&self) -> Vec<f64> {
        self.outcomes
            .iter()
            .filter(|(_, o)| matches!(o, Outcome::Gradual(t) if t.is_finite()))
            .map(|(f, _)| *f)
            .collect()
    }
}

/// The life curve of `scheme` on the window, the fractions of `p_cr` psi.
pub fn life_curve(
    p_cr: f64,
    scheme: Scheme,
    steps_per_decade: f64,
) -> Result<LifeCurve, SceneError> {
    let run = CreepRun {
        steps_per_decade,
        ..CreepRun::default()
    };
    let mut outcomes = Vec::new();
    let mut steps = 0;
    for f in FRACTIONS {
        let c = creep::creep::<f64>(f * p_cr, scheme, &run)?;
        steps += c.steps;
        outcomes.push((f, c.outcome));
    }
    Ok(LifeCurve {
        scheme,
        steps_per_decade,
        outcomes,
        steps,
    })
}

/// The study with its reference snap times and every curve (those without a row included).
#[derive(Debug, Clone)]
pub struct LifeStudy {
    /// The rows.
    pub study: SceneStudy,
    /// The instantaneous upper critical pressure, psi.
    pub p_cr: f64,
    /// Reference snap times per fraction, h.
    pub reference: Vec<f64>,
    /// Every scheme × time grid, in row order.
    pub curves: Vec<LifeCurve>,
}

/// The study.
pub fn study() -> Result<SceneStudy, SceneError> {
    Ok(life_study()?.study)
}

/// The study, the reference and every curve.
pub fn life_study() -> Result<LifeStudy, SceneError> {
    let base = CreepRun::default();
    let p_cr = creep::instantaneous_upper_critical::<f64>(base.elements, base.gauss)?;
    let fine = life_curve(p_cr, Scheme::Newton, REFERENCE_STEPPING)?;
    let reference = fine
        .outcomes
        .iter()
        .map(|&(f, o)| match o {
            Outcome::Snap(t) => Ok(t),
            _ => Err(SceneError::Path(format!(
                "the reference history at {f} p_cr did not snap ({o:?})"
            ))),
        })
        .collect::<Result<Vec<f64>, SceneError>>()?;
    let mut rows = Vec::new();
    let mut curves = Vec::new();
    for scheme in [Scheme::Newton, Scheme::PaperFix, Scheme::Paper] {
        for spd in STEPPINGS {
            let (c, t) = timed(|| life_curve(p_cr, scheme, spd))?;
            if let Some(e) = c.worst_error(&reference) {
                rows.push(row(
                    format!("{}el", base.elements),
                    &format!("{} {spd}/decade", scheme.name()),
                    "f64",
                    e,
                    t,
                    c.steps,
                ));
            }
            curves.push(c);
        }
    }
    let times: Vec<String> = reference.iter().map(|t| format!("{t:.4e}")).collect();
    let study = SceneStudy {
        scene: "creep_life",
        quantity: "worst life error at 0.65/0.8/0.95 p_cr",
        against: "converged Newton 80/decade",
        reference: format!(
            "worst relative time to snap over p/p_cr = {FRACTIONS:?} (p_cr = {p_cr:.1} psi) against full Newton with {REFERENCE_STEPPING} steps per decade ({} h)",
            times.join(", ")
        ),
        rows,
    };
    Ok(LifeStudy {
        study,
        p_cr,
        reference,
        curves,
    })
}
