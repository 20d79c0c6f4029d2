//! Creep buckling of the PMMA window — Larsen & Popov example 2 (Fig. 5) — and its life
//! expectancy: the clamped spherical cap of `cap::Params::pmma` (R 31.57 in, h 2.5 in, α 36°,
//! ν 0.35) in Plexiglas G, whose relaxation modulus is the paper's four-term Prony series
//! (psi, hours):
//!
//! E(t) = 1.25·10⁵ + 0.9765·10⁵ e^{−t/20} + 0.8102·10⁵ e^{−t/200} + 0.5776·10⁵ e^{−t/2000}
//!        + 0.8939·10⁵ e^{−t/20000}.
//!
//! The moduli sum to E(0) = 4.5082·10⁵ psi, 0.18 % above the instantaneous modulus the paper
//! states (4.5·10⁵ psi): the table is the paper's least-squares fit, rounded. We use the table as
//! printed, so "our instantaneous upper critical pressure" is that of E(0) = 4.5082·10⁵ psi.
//! The pressure is applied in 12 increments at t = 0 and held.
use crate::material::Prony;
use crate::model::Problem;
use crate::scalar::Float;
use crate::scenes::cap::Params;
use crate::scenes::SceneError;
use crate::solve::{
    arc_length, integrate, ArcLengthOptions, CriticalKind, LoadHistory, Scheme, Step, TimeOptions,
};

/// Equilibrium modulus E_∞ of the paper's Prony table, psi.
pub const E_INF: f64 = 1.25e5;
/// The paper's Maxwell terms (Eᵢ psi, τᵢ h).
pub const TERMS: [(f64, f64); 4] = [
    (0.9765e5, 20.0),
    (0.8102e5, 200.0),
    (0.5776e5, 2000.0),
    (0.8939e5, 20000.0),
];
/// The pressures of the paper's creep cases, psi (60, 70, 80 % of its 1885 psi).
pub const PAPER_PRESSURES: [f64; 3] = [1130.0, 1320.0, 1510.0];

/// The PMMA law of the paper (κ = 5/6).
pub fn pmma_law<F: Float>() -> Result<Prony<F, 4>, SceneError> {
    Ok(Prony::new(
        F::of(E_INF),
        TERMS.map(|(e, t)| (F::of(e), F::of(t))),
        F::of(Params::pmma().nu),
    )?)
}

/// The window as a problem: `n` elements, Gauss rule (n_ξ, n_η), external pressure of 1 psi at
/// load factor 1 (so the load factor is the pressure in psi). Returns the problem and the
/// equation of the apex's axial displacement.
pub fn window<F: Float>(
    n: usize,
    gauss: (usize, usize),
) -> Result<(Problem<F>, usize), SceneError> {
    super::cap::problem_with(&Params::pmma(), n, gauss, pmma_law()?, 1.0)
}

/// Apex displacement, in, positive inward, from the apex w's equation `apex` ([`window`]).
pub fn apex_w<F: Float>(apex: usize, u: &[F]) -> f64 {
    -u[apex].as_f64()
}

/// The instantaneous upper critical pressure (psi) of the window in the virgin state, with the
/// instantaneous modulus E(0): the first load maximum of the arc-length path.
pub fn instantaneous_upper_critical<F: Float>(
    n: usize,
    gauss: (usize, usize),
) -> Result<f64, SceneError> {
    let (problem, apex) = window::<F>(n, gauss)?;
    let stop = |s: &Step<F>| apex_w(apex, &s.u) > 4.0 * Params::pmma().thickness;
    let mut opts = ArcLengthOptions::new(F::of(20.0), F::of(1e5), &stop);
    opts.max_step_ratio = 3.0;
    let path = arc_length(&problem, &opts).map_err(SceneError::from)?;
    path.critical
        .iter()
        .find(|c| c.kind == CriticalKind::LimitMaximum)
        .map(|c| c.step.lambda.as_f64())
        .ok_or_else(|| SceneError::Path("no load maximum on the instantaneous path".into()))
}

/// How a creep history ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Equilibrium lost under constant load at this time (h).
    Snap(f64),
    /// The cap passed continuously into the snapped shape; the time (h) of the largest deflection
    /// rate dw/dt beyond w = h.
    Gradual(f64),
    /// Neither within the integrated time.
    Neither,
}

impl Outcome {
    /// The time of the snap or of the gradual passage, h; None for neither, and for a gradual
    /// passage with no time (one completed within the loading increments at t = 0, so no
    /// deflection rate beyond w = h at t > 0 to take the largest of).
    pub fn time(self) -> Option<f64> {
        match self {
            Outcome::Snap(t) | Outcome::Gradual(t) if t.is_finite() => Some(t),
            _ => None,
        }
    }
}

/// A computed creep history.
#[derive(Debug, Clone)]
pub struct CreepCurve {
    /// Scheme used.
    pub scheme: Scheme,
    /// Held pressure, psi.
    pub pressure: f64,
    /// (t h, apex w in) from t = 0 (the loading increments at t = 0 included).
    pub points: Vec<(f64, f64)>,
    /// How it ended.
    pub outcome: Outcome,
    /// Accepted points and rejected steps.
    pub steps: usize,
    /// Rejected (cut) steps.
    pub rejected: usize,
    /// Why a one-correction history stopped before its end, the solver's typed error (None: it
    /// ran to its end).
    pub stopped: Option<crate::solve::SolveError<crate::model::ElementError>>,
}

/// Options of a creep run.
#[derive(Debug, Clone, Copy)]
pub struct CreepRun {
    /// Elements.
    pub elements: usize,
    /// Gauss rule.
    pub gauss: (usize, usize),
    /// Steps per decade of the time grid.
    pub steps_per_decade: f64,
    /// First step after loading, h.
    pub first_step: f64,
    /// End time, h.
    pub t_end: f64,
    /// Largest |Δu|/|u| of a Newton step (+∞: the time grid alone sets Δt).
    pub max_increment: f64,
}

impl Default for CreepRun {
    fn default() -> Self {
        Self {
            elements: 6,
            gauss: (4, 3),
            steps_per_decade: 20.0,
            first_step: 1e-2,
            t_end: 1e5,
            max_increment: 0.05,
        }
    }
}

/// The snapped shape: once the apex deflection exceeds this many thicknesses the run stops.
pub const SNAPPED_W_OVER_H: f64 = 4.0;

/// Creep of the window under `pressure` psi, held after 12 increments at t = 0.
pub fn creep<F: Float>(
    pressure: f64,
    scheme: Scheme,
    run: &CreepRun,
) -> Result<CreepCurve, SceneError> {
    let (problem, apex) = window::<F>(run.elements, run.gauss)?;
    let h = Params::pmma().thickness;
    let load = LoadHistory::step_and_hold(pressure).map_err(SceneError::from)?;
    let stop = |p: &crate::solve::TimePoint<F>| apex_w(apex, &p.u) > SNAPPED_W_OVER_H * h;
    let mut opts = TimeOptions::new(scheme, run.t_end);
    opts.steps_per_decade = run.steps_per_decade;
    opts.first_step = run.first_step;
    opts.max_increment = run.max_increment;
    opts.stop = Some(&stop);
    // a one-correction scheme may drive the shell into an inverted state after its oscillation
    // (the state no longer a shell: det F ≤ 0); its history up to there is kept and reported
    let (hist, stopped) = match integrate(&problem, &load, &opts) {
        Ok(h) => (h, None),
        Err(crate::solve::IntegrateError::Solve(e)) if scheme != Scheme::Newton => {
            (e.converged, Some(super::element_terms(e.source)?))
        }
        Err(e) => return Err(e.into()),
    };
    let points: Vec<(f64, f64)> = hist
        .points
        .iter()
        .map(|p| (p.t, apex_w(apex, &p.u)))
        .collect();
    let outcome = match (scheme, hist.snaps.first()) {
        (Scheme::Newton, Some(s)) => Outcome::Snap(s.t + 0.5 * s.dt_fail),
        _ => gradual(&points, h),
    };
    Ok(CreepCurve {
        scheme,
        pressure,
        points,
        outcome,
        steps: hist.points.len(),
        rejected: hist.rejected,
        stopped,
    })
}

/// A continuous passage into the snapped shape: the apex deflection reaches the snapped range
/// (w > 2h, beyond the instantaneous path's load minimum at w = 2.84h); its time is that of the
/// largest deflection rate dw/dt while the apex passes from w = h toward the snapped shape (the
/// one-correction schemes' loading transient, which still works off the out-of-balance force of
/// the load increments, lies below w = h and is not counted).
pub fn gradual(points: &[(f64, f64)], h: f64) -> Outcome {
    if !points.iter().any(|p| p.1 > 2.0 * h) {
        return Outcome::Neither;
    }
    let mut best = (f64::NEG_INFINITY, f64::NAN);
    for w in points.windows(2) {
        let ((t0, w0), (t1, w1)) = (w[0], w[1]);
        if t0 > 0.0 && w0 >= h && t1 > t0 {
            let rate = (w1 - w0) / (t1 - t0);
            if rate > best.0 {
                best = (rate, 0.5 * (t0 + t1));
            }
        }
    }
    Outcome::Gradual(best.1)
}
