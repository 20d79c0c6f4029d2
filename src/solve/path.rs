//! Equilibrium paths: load control and arc-length continuation through limit points, with the
//! stability of every converged state from the tangent's inertia.
//!
//! Arc length is Riks' normal-plane method: the corrector stays in the hyperplane through the
//! predictor normal to the path tangent t, in the metric |Δu|² + ψ²Δλ² (ψ = |u₁|/λ₁ from the first
//! point, so displacements and load share the step). Each corrector iteration solves K a = −R and
//! K b = q with one factorisation. The tangent's orientation is kept by t·t_prev > 0, which carries
//! the path through limit points, where dλ/ds changes sign. A limit point is then located by a
//! secant iteration on the step length for dλ/ds = 0; a change of the number of negative pivots
//! without a sign change of dλ/ds is reported as a bifurcation.
//!
//! The first point is found by damped Newton at a small load (see `newton`): a flat membrane has
//! no transverse stiffness at λ = 0, so the path cannot start from the tangent there.
use super::linear::{LinearError, LinearSolver};
use super::newton::{converged, inertia, newton, NewtonOptions};
use super::{dot, norm, Equilibrium, Evaluation, SolveError};
use crate::scalar::Float;

/// One converged state of a path.
#[derive(Debug, Clone)]
pub struct Step<F: Float> {
    /// Displacements at the free dofs.
    pub u: Vec<F>,
    /// Load factor.
    pub lambda: F,
    /// Newton (corrector) iterations used.
    pub iterations: usize,
    /// Negative eigenvalues of the tangent (None when not symmetric).
    pub negative_eigenvalues: Option<usize>,
    /// dλ/ds of the unit path tangent (sign tells loading or unloading).
    pub dlambda_ds: f64,
}

/// Kind of a critical point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CriticalKind {
    /// Load maximum (dλ/ds from + to −).
    LimitMaximum,
    /// Load minimum (dλ/ds from − to +).
    LimitMinimum,
    /// The inertia changed with no sign change of dλ/ds.
    Bifurcation,
}

/// A located critical point.
#[derive(Debug, Clone)]
pub struct CriticalPoint<F: Float> {
    /// Its kind.
    pub kind: CriticalKind,
    /// The state at the critical point (for a limit point: dλ/ds ≈ 0 to the stated tolerance).
    pub step: Step<F>,
    /// Index of the path step after which it lies.
    pub after_step: usize,
}

/// A traced equilibrium path.
#[derive(Debug, Clone)]
pub struct Path<F: Float> {
    /// Converged states in order, the first being the starting state.
    pub steps: Vec<Step<F>>,
    /// Limit points and bifurcations found along the path, located.
    pub critical: Vec<CriticalPoint<F>>,
}

/// A path that stopped part-way keeps every converged state.
#[derive(Debug, thiserror::Error)]
#[error("path stopped after {} converged steps: {source}", converged.steps.len())]
pub struct PathError<F: Float, E: std::error::Error + 'static> {
    /// Everything converged before the failure.
    pub converged: Path<F>,
    /// The failure.
    #[source]
    pub source: SolveError<E>,
}

/// Load control: Newton at each load factor in turn, with a tangent predictor
/// u ← u + Δλ K⁻¹q (exact to first order, also for prescribed displacements), from u = 0.
pub fn load_control<F: Float, S: Equilibrium<F>>(
    sys: &S,
    load_factors: &[F],
    opts: &NewtonOptions,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let u = vec![F::zero(); sys.n()];
    load_steps(
        sys,
        &mut LinearSolver::new(),
        u,
        F::zero(),
        None,
        load_factors,
        opts,
    )
}

/// [`load_control`] from a converged state (u₀, λ₀) — the end of an earlier path, such as a
/// prestress now held while another load ramps (`ModelBuilder::held`) — with the tangent
/// predictor from the first step on. The start state is not repeated in the path's steps. A
/// start state that cannot be evaluated is the path's error, with no step converged.
pub fn load_control_from<F: Float, S: Equilibrium<F>>(
    sys: &S,
    u0: Vec<F>,
    lambda0: F,
    load_factors: &[F],
    opts: &NewtonOptions,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let path = Path {
        steps: Vec::new(),
        critical: Vec::new(),
    };
    let start = match sys.evaluate(&u0, lambda0) {
        Ok(ev) => ev,
        Err(e) => {
            return Err(PathError {
                converged: path,
                source: SolveError::Model(e),
            })
        }
    };
    let mut lin = LinearSolver::new();
    load_steps(sys, &mut lin, u0, lambda0, Some(start), load_factors, opts)
}

/// Newton at each load factor from (u, λ_prev), predicting from `last` where there is one.
fn load_steps<F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &mut LinearSolver,
    mut u: Vec<F>,
    mut lambda_prev: F,
    mut last: Option<Evaluation<F>>,
    load_factors: &[F],
    opts: &NewtonOptions,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let mut path = Path {
        steps: Vec::new(),
        critical: Vec::new(),
    };
    for &lambda in load_factors {
        let mut guess = u.clone();
        if let Some(ev) = &last {
            if let Ok(v) = lin.factor_tangent(ev).and_then(|f| f.solve(&ev.load)) {
                let dl = lambda - lambda_prev;
                let trial: Vec<F> = u.iter().zip(&v).map(|(a, b)| *a + *b * dl).collect();
                // a predictor that overflows is dropped (Newton starts from the last state)
                let finite =
                    |ev: &Evaluation<F>| ev.residual.iter().chain(&ev.load).all(|x| x.is_finite());
                if sys.evaluate(&trial, lambda).is_ok_and(|ev| finite(&ev)) {
                    guess = trial;
                }
            }
        }
        match newton(sys, lin, guess, lambda, opts) {
            Ok(rep) => {
                let neg = inertia(lin, &rep.evaluation).map(|i| i.negative);
                path.steps.push(Step {
                    u: rep.u.clone(),
                    lambda,
                    iterations: rep.iterations,
                    negative_eigenvalues: neg,
                    dlambda_ds: 1.0,
                });
                u = rep.u;
                lambda_prev = lambda;
                last = Some(rep.evaluation);
            }
            Err(source) => {
                return Err(PathError {
                    converged: path,
                    source,
                })
            }
        }
    }
    Ok(path)
}

/// Arc-length controls.
pub struct ArcLengthOptions<'a, F: Float> {
    /// Load factor of the first point (found by damped Newton from u = 0).
    pub first_load_factor: F,
    /// Stop when λ exceeds this.
    pub max_load_factor: F,
    /// Step limit.
    pub max_steps: usize,
    /// Growth limit of the arc-length step relative to the first one.
    pub max_step_ratio: f64,
    /// Smallest step relative to the first one before giving up.
    pub min_step_ratio: f64,
    /// Target corrector iterations per step (steps adapt to it).
    pub target_iterations: usize,
    /// Relative tolerance on dλ/ds when locating limit points.
    pub limit_tolerance: f64,
    /// Newton controls (tolerance and iteration limit of the corrector).
    pub newton: NewtonOptions,
    /// Stop when this returns true for a converged step (e.g. a stretch reached).
    pub stop: &'a dyn Fn(&Step<F>) -> bool,
}

impl<'a, F: Float> ArcLengthOptions<'a, F> {
    /// Sensible defaults: first point at λ₁, up to λ_max.
    pub fn new(
        first_load_factor: F,
        max_load_factor: F,
        stop: &'a dyn Fn(&Step<F>) -> bool,
    ) -> Self {
        Self {
            first_load_factor,
            max_load_factor,
            max_steps: 400,
            max_step_ratio: 8.0,
            min_step_ratio: 1e-6,
            target_iterations: 5,
            limit_tolerance: 1e-6,
            newton: NewtonOptions::for_precision::<F>(),
            stop,
        }
    }
}

struct Tangent<F: Float> {
    du: Vec<F>,
    dl: F,
}

/// Unit path tangent at a converged evaluation, oriented along `prev` (or loading if none).
fn path_tangent<F: Float>(
    lin: &mut LinearSolver,
    ev: &Evaluation<F>,
    psi: F,
    prev: Option<&Tangent<F>>,
) -> Result<(Tangent<F>, Option<usize>), LinearError> {
    let f = lin.factor_tangent(ev)?;
    let neg = f.inertia.map(|i| ev.negative_eigenvalues(i.negative));
    let v = f.solve(&ev.load)?;
    let len = (dot(&v, &v) + psi * psi).sqrt();
    let mut t = Tangent {
        du: v.iter().map(|x| *x / len).collect(),
        dl: F::one() / len,
    };
    let orient = match prev {
        Some(p) => dot(&t.du, &p.du) + psi * psi * t.dl * p.dl,
        None => t.dl,
    };
    if orient < F::zero() {
        t.du.iter_mut().for_each(|x| *x = -*x);
        t.dl = -t.dl;
    }
    Ok((t, neg))
}

/// One arc-length step of length ds from (u, λ) along t: returns the converged state.
#[allow(clippy::too_many_arguments)]
fn corrector<F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &mut LinearSolver,
    u: &[F],
    lambda: F,
    t: &Tangent<F>,
    ds: F,
    psi: F,
    opts: &NewtonOptions,
) -> Result<(Vec<F>, F, usize, Evaluation<F>), SolveError<S::Error>> {
    let mut uk: Vec<F> = u.iter().zip(&t.du).map(|(a, b)| *a + *b * ds).collect();
    let mut lk = lambda + t.dl * ds;
    let mut history = Vec::new();
    let mut last_update = f64::INFINITY;
    for it in 0..opts.max_iterations {
        let ev = sys.evaluate(&uk, lk).map_err(SolveError::Model)?;
        let rn = norm(&ev.residual).as_f64();
        history.push(rn);
        if it == 0 {
            // the predicted state: a NaN there may be an overflow (the path cuts the step) or a
            // non-finite input (reported as such when cutting does not help)
            super::error::check_finite(&ev, lk)?;
        }
        if !rn.is_finite() {
            return Err(SolveError::Diverged {
                iteration: it,
                lambda: lk.as_f64(),
                history,
            });
        }
        if converged(&ev, lk, opts.tolerance, rn, last_update, norm(&uk).as_f64()) {
            // converged, or stagnant at round-off just above the tolerance
            return Ok((uk, lk, it, ev));
        }
        let f = lin.factor_tangent(&ev)?;
        let minus_r: Vec<F> = ev.residual.iter().map(|x| -*x).collect();
        let a = f.solve(&minus_r)?;
        let b = f.solve(&ev.load)?;
        let dlam = -dot(&t.du, &a) / (dot(&t.du, &b) + psi * psi * t.dl);
        let mut upd = F::zero();
        for i in 0..uk.len() {
            let d = a[i] + b[i] * dlam;
            uk[i] += d;
            upd += d * d;
        }
        last_update = upd.sqrt().as_f64();
        lk += dlam;
        if history.len() > 3 && rn > 1e3 * history[0] {
            break;
        }
    }
    let rn = history.last().copied().unwrap_or(f64::NAN);
    Err(SolveError::NotConverged {
        iterations: history.len(),
        lambda: lk.as_f64(),
        residual_norm: rn,
        tolerance: opts.tolerance,
        history,
    })
}

/// Arc-length continuation from the unloaded state.
pub fn arc_length<F: Float, S: Equilibrium<F>>(
    sys: &S,
    opts: &ArcLengthOptions<'_, F>,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let mut lin = LinearSolver::new();
    let mut path = Path {
        steps: Vec::new(),
        critical: Vec::new(),
    };
    let n = sys.n();
    let lambda1 = opts.first_load_factor;
    let first = match newton(sys, &mut lin, vec![F::zero(); n], lambda1, &opts.newton) {
        Ok(r) => r,
        Err(source) => {
            return Err(PathError {
                converged: path,
                source,
            })
        }
    };
    let unorm = norm(&first.u);
    let psi = if unorm > F::zero() {
        unorm / lambda1
    } else {
        F::one()
    };
    let (t, neg) = match path_tangent(&mut lin, &first.evaluation, psi, None) {
        Ok(t) => t,
        Err(e) => {
            return Err(PathError {
                converged: path,
                source: SolveError::Linear(e),
            })
        }
    };
    path.steps.push(Step {
        u: first.u.clone(),
        lambda: lambda1,
        iterations: first.iterations,
        negative_eigenvalues: neg,
        dlambda_ds: t.dl.as_f64(),
    });
    let ds0 = (unorm * unorm + psi * psi * lambda1 * lambda1).sqrt();
    continue_path(sys, &mut lin, path, t, psi, ds0, opts)
}

/// Arc-length continuation from a converged state (u₀, λ₀) — for instance a state on a creep
/// history, where the load is then varied at frozen history — with the displacement–load metric
/// ψ and first step ds₀; the path starts along increasing λ.
pub fn arc_length_from<F: Float, S: Equilibrium<F>>(
    sys: &S,
    u0: Vec<F>,
    lambda0: F,
    psi: F,
    ds0: F,
    opts: &ArcLengthOptions<'_, F>,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let mut lin = LinearSolver::new();
    let path = Path {
        steps: Vec::new(),
        critical: Vec::new(),
    };
    let ev = match sys.evaluate(&u0, lambda0) {
        Ok(ev) => ev,
        Err(e) => {
            return Err(PathError {
                converged: path,
                source: SolveError::Model(e),
            })
        }
    };
    if let Err(source) = super::error::check_finite(&ev, lambda0) {
        return Err(PathError {
            converged: path,
            source,
        });
    }
    let (t, neg) = match path_tangent(&mut lin, &ev, psi, None) {
        Ok(t) => t,
        Err(e) => {
            return Err(PathError {
                converged: path,
                source: SolveError::Linear(e),
            })
        }
    };
    let mut path = path;
    path.steps.push(Step {
        u: u0,
        lambda: lambda0,
        iterations: 0,
        negative_eigenvalues: neg,
        dlambda_ds: t.dl.as_f64(),
    });
    continue_path(sys, &mut lin, path, t, psi, ds0, opts)
}

/// The continuation loop from the last step of `path` with tangent `t`.
fn continue_path<F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &mut LinearSolver,
    mut path: Path<F>,
    mut t: Tangent<F>,
    psi: F,
    ds0: F,
    opts: &ArcLengthOptions<'_, F>,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let mut ds = ds0;
    let last = path.steps.last().expect("a start state");
    let (mut u, mut lambda) = (last.u.clone(), last.lambda);
    while path.steps.len() < opts.max_steps {
        let prev = path.steps.last().expect("non-empty").clone();
        if (opts.stop)(&prev) || lambda > opts.max_load_factor {
            break;
        }
        let (un, ln, iters, ev) = match corrector(sys, lin, &u, lambda, &t, ds, psi, &opts.newton) {
            Ok(ok) => ok,
            Err(e) => {
                ds *= F::HALF;
                if ds < ds0 * F::of(opts.min_step_ratio) {
                    let source = match e {
                        SolveError::NotConverged { .. } | SolveError::Diverged { .. } => {
                            SolveError::StepTooSmall {
                                ds_min: (ds0 * F::of(opts.min_step_ratio)).as_f64(),
                                lambda: lambda.as_f64(),
                            }
                        }
                        other => other,
                    };
                    return Err(PathError {
                        converged: path,
                        source,
                    });
                }
                continue;
            }
        };
        let (tn, neg) = match path_tangent(lin, &ev, psi, Some(&t)) {
            Ok(t) => t,
            Err(e @ LinearError::NonFinite { .. }) => {
                // a converged state with a NaN in K: no step size cures the input
                return Err(PathError {
                    converged: path,
                    source: SolveError::Linear(e),
                });
            }
            Err(_) => {
                // exactly singular at the new point: step a little less
                ds *= F::of(0.9);
                continue;
            }
        };
        let step = Step {
            u: un.clone(),
            lambda: ln,
            iterations: iters,
            negative_eigenvalues: neg,
            dlambda_ds: tn.dl.as_f64(),
        };
        // critical points between prev and step
        let idx = path.steps.len() - 1;
        if prev.dlambda_ds.signum() != step.dlambda_ds.signum() {
            let kind = if prev.dlambda_ds > 0.0 {
                CriticalKind::LimitMaximum
            } else {
                CriticalKind::LimitMinimum
            };
            if let Some(cp) = locate_limit(sys, lin, &prev, &t, ds, psi, opts) {
                path.critical.push(CriticalPoint {
                    kind,
                    step: cp,
                    after_step: idx,
                });
            }
        } else if let (Some(a), Some(b)) = (prev.negative_eigenvalues, step.negative_eigenvalues) {
            if a != b {
                path.critical.push(CriticalPoint {
                    kind: CriticalKind::Bifurcation,
                    step: step.clone(),
                    after_step: idx,
                });
            }
        }
        path.steps.push(step);
        u = un;
        lambda = ln;
        t = tn;
        let ratio = (opts.target_iterations.max(1) as f64 / iters.max(1) as f64)
            .sqrt()
            .clamp(0.5, 2.0);
        ds = (ds * F::of(ratio)).min(ds0 * F::of(opts.max_step_ratio));
    }
    Ok(path)
}

/// Illinois regula falsi for h(s) = 0 on [s0, s1] with h(s0), h(s1) of opposite sign: `eval`
/// returns h and the state at s (or None if it cannot); stops when |h| ≤ `h_tol` or the bracket
/// shrinks below `s_tol`. Returns the last state evaluated.
fn illinois<F: Float>(
    (mut s0, mut h0): (F, f64),
    (mut s1, mut h1): (F, f64),
    h_tol: f64,
    s_tol: f64,
    mut eval: impl FnMut(F) -> Option<(f64, Step<F>)>,
) -> Option<Step<F>> {
    let mut best = None;
    for _ in 0..60 {
        let s = if h1 != h0 {
            s1 - F::of(h1 * (s1 - s0).as_f64() / (h1 - h0))
        } else {
            (s0 + s1) * F::HALF
        };
        let s = if s <= s0.min(s1) || s >= s0.max(s1) {
            (s0 + s1) * F::HALF
        } else {
            s
        };
        let (h, step) = eval(s)?;
        best = Some(step);
        if h.abs() <= h_tol || (s1 - s0).abs().as_f64() <= s_tol {
            break;
        }
        if h.signum() == h0.signum() {
            (s0, h0) = (s, h);
            h1 *= 0.5;
        } else {
            (s1, h1) = (s, h);
            h0 *= 0.5;
        }
    }
    best
}

/// Limit point between `prev` and the step ds_hi further along its tangent: regula falsi on the
/// step length for dλ/ds = 0.
fn locate_limit<F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &mut LinearSolver,
    prev: &Step<F>,
    t: &Tangent<F>,
    ds_hi: F,
    psi: F,
    opts: &ArcLengthOptions<'_, F>,
) -> Option<Step<F>> {
    let mut at = |s: F| -> Option<(f64, Step<F>)> {
        let (u, lambda, iterations, ev) =
            corrector(sys, lin, &prev.u, prev.lambda, t, s, psi, &opts.newton).ok()?;
        let (tn, neg) = path_tangent(lin, &ev, psi, Some(t)).ok()?;
        let g = tn.dl.as_f64();
        Some((
            g,
            Step {
                u,
                lambda,
                iterations,
                negative_eigenvalues: neg,
                dlambda_ds: g,
            },
        ))
    };
    let g1 = at(ds_hi).map_or(-prev.dlambda_ds.signum() * 1e-300, |(g, _)| g);
    let tol = opts.limit_tolerance * prev.dlambda_ds.abs().max(1e-300);
    illinois(
        (F::zero(), prev.dlambda_ds),
        (ds_hi, g1),
        tol,
        1e-12 * ds_hi.as_f64(),
        at,
    )
}

/// The state on a traced path where `g(u, λ)` first reaches `target`, located by regula falsi on
/// the arc length from the last step before the crossing (well conditioned even where the load is
/// stationary, unlike a solve at fixed load). `None` if the path never crosses `target`.
pub fn locate_where<F: Float, S: Equilibrium<F>>(
    sys: &S,
    path: &Path<F>,
    g: &dyn Fn(&[F], F) -> f64,
    target: f64,
    opts: &NewtonOptions,
) -> Option<Step<F>> {
    let psi = {
        let s = &path.steps[0];
        let un = norm(&s.u);
        if un > F::zero() {
            un / s.lambda
        } else {
            F::one()
        }
    };
    let k = path.steps.windows(2).position(|w| {
        (g(&w[0].u, w[0].lambda) - target) * (g(&w[1].u, w[1].lambda) - target) <= 0.0
    })?;
    let (a, b) = (&path.steps[k], &path.steps[k + 1]);
    if g(&a.u, a.lambda) == target {
        return Some(a.clone());
    }
    let mut lin = LinearSolver::new();
    let ev = sys.evaluate(&a.u, a.lambda).ok()?;
    // orient the tangent at a toward b
    let chord = Tangent {
        du: b.u.iter().zip(&a.u).map(|(x, y)| *x - *y).collect(),
        dl: b.lambda - a.lambda,
    };
    let (t, _) = path_tangent(&mut lin, &ev, psi, Some(&chord)).ok()?;
    let ds_hi = (dot(&chord.du, &chord.du) + psi * psi * chord.dl * chord.dl).sqrt();
    let h0 = g(&a.u, a.lambda) - target;
    let h1 = g(&b.u, b.lambda) - target;
    let at = |s: F| -> Option<(f64, Step<F>)> {
        let (u, lambda, iterations, ev) =
            corrector(sys, &mut lin, &a.u, a.lambda, &t, s, psi, opts).ok()?;
        let h = g(&u, lambda) - target;
        let neg = inertia(&mut lin, &ev).map(|i| i.negative);
        Some((
            h,
            Step {
                u,
                lambda,
                iterations,
                negative_eigenvalues: neg,
                dlambda_ds: f64::NAN,
            },
        ))
    };
    illinois(
        (F::zero(), h0),
        (ds_hi, h1),
        1e-10 * target.abs().max(1e-300),
        1e-13 * ds_hi.as_f64(),
        at,
    )
}

/// Larsen & Popov's scheme (§8): fixed load increments Δλ, each followed by one Newton
/// correction from the out-of-balance force, K Δu = Δλ q − R, with the increment reversed
/// whenever the sign of det K (the parity of its negative pivots) changes — which carries the
/// path through limit points without arc length, at the price of a drift of the order of the
/// unbalanced force (reported per step as `iterations = 1`). The tangent must be symmetric (the
/// inertia is needed); the path stops when `stop` says so or after `max_steps`.
pub fn load_reversal<F: Float, S: Equilibrium<F>>(
    sys: &S,
    dlambda: F,
    max_steps: usize,
    stop: &dyn Fn(&Step<F>) -> bool,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let mut lin = LinearSolver::new();
    let mut path = Path {
        steps: Vec::new(),
        critical: Vec::new(),
    };
    let mut u = vec![F::zero(); sys.n()];
    let mut lambda = F::zero();
    let mut dl = dlambda;
    let mut parity: Option<usize> = None;
    for k in 0..max_steps {
        let fail = |path: Path<F>, source| {
            Err(PathError {
                converged: path,
                source,
            })
        };
        let ev = match sys.evaluate(&u, lambda) {
            Ok(ev) => ev,
            Err(e) => return fail(path, SolveError::Model(e)),
        };
        let f = match lin.factor_bordered(ev.tangent.as_ref(), true, ev.bordered) {
            Ok(f) => f,
            Err(e) => return fail(path, SolveError::Linear(e)),
        };
        let Some(inertia) = f.inertia else {
            return fail(
                path,
                SolveError::Input("load reversal needs a symmetric tangent with known inertia"),
            );
        };
        let neg = ev.negative_eigenvalues(inertia.negative);
        if let Some(p) = parity {
            if p % 2 != neg % 2 {
                // det K changed sign between the last two states: a limit point was passed
                let kind = if dl > F::zero() {
                    CriticalKind::LimitMaximum
                } else {
                    CriticalKind::LimitMinimum
                };
                if let Some(last) = path.steps.last() {
                    path.critical.push(CriticalPoint {
                        kind,
                        step: last.clone(),
                        after_step: k.saturating_sub(1),
                    });
                }
                dl = -dl;
            }
        }
        parity = Some(neg);
        let rhs: Vec<F> = ev
            .load
            .iter()
            .zip(&ev.residual)
            .map(|(q, r)| *q * dl - *r)
            .collect();
        let du = match f.solve(&rhs) {
            Ok(du) => du,
            Err(e) => return fail(path, SolveError::Linear(e)),
        };
        u.iter_mut().zip(&du).for_each(|(a, b)| *a += *b);
        lambda += dl;
        let step = Step {
            u: u.clone(),
            lambda,
            iterations: 1,
            negative_eigenvalues: Some(neg),
            dlambda_ds: dl.as_f64().signum(),
        };
        let done = stop(&step);
        path.steps.push(step);
        if done {
            break;
        }
    }
    Ok(path)
}
