//! Work against precision of the clamped shallow caps' limit loads against λ
//! ([`cap::Params::with_lambda`], R/h = 400, ν = 0.3): the worst relative error of q_limit =
//! p/p_cl over λ ∈ [`LAMBDAS`] against the exact shallow-shell solution
//! ([`crate::exact::shallow_cap`], Chebyshev collocation, no finite element).
//!
//! The subset of the scan [`cap::lambdas`] (3.5 … 8) holds its two ends (the narrowest cap; the
//! widest, whose deflection the coarse meshes resolve worst) and λ = 5.5, where the converged
//! FE is farthest from shallow-shell theory: q(λ) is steepest there (0.62 at λ = 5 to 0.97 at
//! λ = 6), so the O(α²) terms shallow-shell theory drops move q most. The converged FE (48
//! elements, computed once, untimed) sits that floor away from the exact shallow-shell values;
//! below it the error measures the theory's difference, not the discretisation.
//!
//! Rows that fail are left out: Gauss 2 × 3 (no first step on the thin cap, as in the stability
//! atlas) and the load-reversal step Δq = 0.005, which at λ = 5.5 jumps past the snap onto an
//! inverted state (det F < 0 at a Gauss point after 200 steps).
use super::caps::{cap_limit, cap_study, cap_worst};
use super::{rel, SceneStudy};
use crate::exact::shallow_cap::clamped_cap_limit_load;
use crate::scenes::{cap, SceneError};

/// The λ values compared (a subset of [`cap::lambdas`], see the module doc).
pub const LAMBDAS: [f64; 3] = [3.5, 5.5, 8.0];
/// Elements of the converged FE that measures the shallow-shell floor.
pub const CONVERGED_ELEMENTS: usize = 48;

/// The caps of [`LAMBDAS`] with their exact shallow-shell limit loads.
pub fn cases() -> Result<Vec<(cap::Params, f64)>, SceneError> {
    LAMBDAS
        .iter()
        .map(|&lam| {
            let q = clamped_cap_limit_load(lam)
                .map_err(|e| SceneError::Path(e.to_string()))?
                .q_limit;
            Ok((cap::Params::with_lambda(lam), q))
        })
        .collect()
}

/// The relative distance of the converged FE ([`CONVERGED_ELEMENTS`]) from the exact shallow-shell
/// limit load, per case: the floor below which the FE cannot come.
pub fn shallow_shell_floor(cases: &[(cap::Params, f64)]) -> Result<Vec<f64>, SceneError> {
    cases
        .iter()
        .map(|(p, q)| {
            let (fe, _) =
                cap_limit::<f64>(p, CONVERGED_ELEMENTS, cap::GAUSS, cap::Method::ArcLength)?;
            Ok(rel(fe, *q))
        })
        .collect()
}

/// The worst relative error over `cases` of `n` elements (Gauss 4 × 3, arc length, f64).
pub fn worst_arc_length_error(cases: &[(cap::Params, f64)], n: usize) -> Result<f64, SceneError> {
    Ok(cap_worst::<f64>(cases, n, cap::GAUSS, cap::Method::ArcLength)?.0)
}

/// The clamped caps: meshes, Gauss rules, f32 and the load-reversal steps (at 8 elements).
pub fn study() -> Result<SceneStudy, SceneError> {
    let cases = cases()?;
    let floor = shallow_shell_floor(&cases)?;
    let worst_floor = floor.iter().cloned().fold(0.0, f64::max);
    cap_study(
        "cap_limit_loads",
        &cases,
        format!(
            "worst relative error of the clamped-cap limit load q = p/p_cl over λ ∈ {LAMBDAS:?} against the exact shallow-shell values; the converged {CONVERGED_ELEMENTS}-element FE sits {} from them (worst {worst_floor:.2e}: shallow-shell theory's O(α²) floor)",
            floor
                .iter()
                .map(|e| format!("{e:.2e}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        ("worst q_limit over λ = 3.5, 5.5, 8", "exact shallow-shell"),
        &[3, 4, 6, 8, 12, 24],
        8,
        &[0.02, 0.01, 0.005, 0.0025],
    )
}
