//! Work–precision of the PMMA window's creep snap time (Larsen & Popov Fig. 5).
use super::{rel, row, timed, SceneStudy};
use crate::scenes::{creep, SceneError};
use crate::solve::Scheme;

/// Creep of the window at 1320 psi: snap (or passage) time against full Newton with 80 steps
/// per decade.
pub fn study() -> Result<SceneStudy, SceneError> {
    let pressure = creep::PAPER_PRESSURES[1];
    let fine = creep::CreepRun {
        steps_per_decade: 80.0,
        ..creep::CreepRun::default()
    };
    let reference = creep::creep::<f64>(pressure, Scheme::Newton, &fine)?
        .outcome
        .time()
        .ok_or(SceneError::Path(
            "the reference history did not snap".into(),
        ))?;
    let mut rows = Vec::new();
    for scheme in [Scheme::Newton, Scheme::PaperFix, Scheme::Paper] {
        for spd in [5.0, 10.0, 20.0, 40.0] {
            let run = creep::CreepRun {
                steps_per_decade: spd,
                ..creep::CreepRun::default()
            };
            let (c, t) = timed(|| creep::creep::<f64>(pressure, scheme, &run))?;
            if let Some(ts) = c.outcome.time() {
                rows.push(row(
                    "6el".into(),
                    &format!("{} {spd}/decade", scheme.name()),
                    "f64",
                    rel(ts, reference),
                    t,
                    c.steps,
                ));
            }
        }
    }
    Ok(SceneStudy {
        scene: "creep",
        quantity: "snap time at 1320 psi",
        against: "converged Newton 80/decade",
        reference: format!("snap time at {pressure} psi against full Newton with 80 steps per decade ({reference:.4e} h)"),
        rows,
    })
}
