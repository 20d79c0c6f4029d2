//! The shell caps' shared study: meshes, Gauss rules, path methods and f32 on one cap or
//! several, each against its reference limit load.
use super::{rel, row, timed, SceneStudy};
use crate::scalar::Float;
use crate::scenes::{cap, SceneError};
use crate::solve::CriticalKind;

pub(crate) fn cap_limit<F: Float>(
    p: &cap::Params,
    n: usize,
    g: (usize, usize),
    m: cap::Method,
) -> Result<(f64, usize), SceneError> {
    let r = cap::run::<F>(p, n, g, m)?;
    let q = match m {
        cap::Method::ArcLength => r
            .limits
            .iter()
            .find(|l| l.0 == CriticalKind::LimitMaximum)
            .map(|l| l.2)
            .ok_or(SceneError::Path("no limit point".into()))?,
        cap::Method::LoadReversal { .. } => {
            // the first load maximum (the path rises again past its minimum)
            let mut best = f64::NEG_INFINITY;
            for p in &r.points {
                if p.1 < best {
                    break;
                }
                best = p.1;
            }
            best
        }
    };
    Ok((q, r.iterations))
}

pub(crate) fn method_name(m: cap::Method) -> String {
    match m {
        cap::Method::ArcLength => "arc length".into(),
        cap::Method::LoadReversal { dq } => format!("load reversal dq={dq}"),
    }
}

/// The worst relative limit-load error over `cases` (caps and their reference q) of one model and
/// method, and the iterations of all the runs.
pub(crate) fn cap_worst<F: Float>(
    cases: &[(cap::Params, f64)],
    n: usize,
    g: (usize, usize),
    m: cap::Method,
) -> Result<(f64, usize), SceneError> {
    let mut worst = (0.0f64, 0);
    for (p, reference) in cases {
        let (q, it) = cap_limit::<F>(p, n, g, m)?;
        worst = (worst.0.max(rel(q, *reference)), worst.1 + it);
    }
    Ok(worst)
}

/// Shell caps: meshes, Gauss rules, path methods and f32; every row the worst error over `cases`
/// (one cap or several, each with its reference limit load).
pub(crate) fn cap_study(
    scene: &'static str,
    cases: &[(cap::Params, f64)],
    what: String,
    labels: (&'static str, &'static str),
    meshes: &[usize],
    base_n: usize,
    dqs: &[f64],
) -> Result<SceneStudy, SceneError> {
    let mut rows = Vec::new();
    let al = cap::Method::ArcLength;
    for &n in meshes {
        let ((e, it), t) = timed(|| cap_worst::<f64>(cases, n, (4, 3), al))?;
        rows.push(row(format!("{n}el"), "arc length", "f64", e, t, it));
    }
    if let Ok(((e, it), t)) = timed(|| cap_worst::<f32>(cases, base_n, (4, 3), al)) {
        rows.push(row(format!("{base_n}el"), "arc length", "f32", e, t, it));
    }
    for g in [(3, 3), (2, 3), (4, 2)] {
        if let Ok(((e, it), t)) = timed(|| cap_worst::<f64>(cases, base_n, g, al)) {
            rows.push(row(
                format!("{base_n}el"),
                &format!("arc length, Gauss {}×{}", g.0, g.1),
                "f64",
                e,
                t,
                it,
            ));
        }
    }
    for &dq in dqs {
        let m = cap::Method::LoadReversal { dq };
        if let Ok(((e, it), t)) = timed(|| cap_worst::<f64>(cases, base_n, (4, 3), m)) {
            rows.push(row(format!("{base_n}el"), &method_name(m), "f64", e, t, it));
        }
    }
    Ok(SceneStudy {
        scene,
        reference: what,
        quantity: labels.0,
        against: labels.1,
        rows,
    })
}
