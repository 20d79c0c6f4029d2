//! Work–precision of the PMMA window's upper critical load (Larsen & Popov Fig. 4).
use super::caps::cap_study;
use super::SceneStudy;
use crate::scenes::{cap, SceneError};

/// The PMMA window (Fig. 4, instantaneous): upper critical load against the independent
/// shooting solution.
pub fn study() -> Result<SceneStudy, SceneError> {
    use crate::exact::reissner_cap::{ReissnerCap, ReissnerOptions, ShellModel};
    let p = cap::Params::pmma();
    // the element's own continuum (plane sections, 8 points through the thickness) by shooting:
    // 100 RK4 steps are within 1e-6 of the 400-step value (4th order)
    let opts = ReissnerOptions {
        model: ShellModel::Degenerate { n_zeta: 8 },
        steps: 100,
    };
    let window = ReissnerCap::new(p.spherical_cap(), opts)?.window(9.0, 12)?;
    let reference = window.upper.p / p.p_classical();
    cap_study(
        "pmma",
        &[(p, reference)],
        format!(
            "upper critical q = p/p_cl against the independent shooting solution of the same continuum (exact::reissner_cap) {reference:.6} ({:.4} psi)",
            window.upper.p
        ),
        ("upper critical load q", "independent shooting"),
        &[2, 3, 4, 6, 12],
        6,
        &[0.04, 0.02, 0.01],
    )
}
