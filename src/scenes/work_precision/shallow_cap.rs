//! Work–precision of the hinged shallow cap (Larsen & Popov Fig. 3).
use super::caps::cap_study;
use super::SceneStudy;
use crate::scenes::{cap, SceneError};
use crate::shell::Edge;

/// The hinged shallow cap (Fig. 3): limit load against the exact shallow-shell solution.
pub fn study() -> Result<SceneStudy, SceneError> {
    let p = cap::Params::shallow(Edge::Hinged);
    let exact = crate::scenes::atlas::cells::hinged_exact(&p)?;
    cap_study(
        "shallow_cap",
        &[(p, exact)],
        format!(
            "hinged-cap limit load q = p/p_cl against the exact shallow-shell value {exact:.5}"
        ),
        ("hinged-cap limit load q", "exact shallow-shell"),
        &[2, 3, 4, 5, 8, 12],
        5,
        &[0.02, 0.01, 0.005, 0.0025],
    )
}
