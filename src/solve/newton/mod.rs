//! Newton–Raphson with backtracking and a damped start — Oden & Kubitza §5.3.
//!
//! Each iteration solves K Δu = −R. Two safeguards make it robust without per-scene tuning:
//! - *backtracking*: a step that does not reduce |R| (or that makes an element collapse) is halved
//!   up to four times;
//! - *damping in the membrane metric*: when K is singular (a flat, unstressed membrane under
//!   pressure has no transverse stiffness at all) or backtracking fails, the iteration solves
//!   (K + μ G) Δu = −R instead, where G is the constant geometric stiffness of a unit isotropic
//!   membrane tension (the problem's [`Equilibrium::metric`]). A first damped step therefore
//!   deflects the sheet into the shape of a pre-tensioned membrane under that pressure — the right
//!   shape, whatever its size — and μ is cut tenfold after every accepted step and dropped to zero,
//!   so the converged state is the undamped equilibrium and the last iterations are plain Newton
//!   (quadratic convergence). This is a Levenberg–Marquardt trust region whose metric is G.
//!
//! Every iteration factors its matrix by default ([`Method::Full`]); [`Method::ReuseFactor`]
//! (modified Newton) and [`Method::Krylov`] (GMRES preconditioned by an earlier factor) make
//! fewer factorisations, [`NewtonReport::factorizations`] says how many.
use super::linear::{Factored, Inertia, LinearError, LinearSolver};
use super::{dot, norm, Equilibrium, Evaluation, SolveError};
use crate::scalar::Float;

mod kept_factor;
use super::Tangent;

/// Newton controls.
#[derive(Debug, Clone, Copy)]
pub struct NewtonOptions {
    /// Converged when |R| ≤ tolerance · max(|λ q|, |f| scale).
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Whether every iteration factors a fresh tangent ([`Method::Full`], the default) or an
    /// older factor is kept while it contracts ([`Method::ReuseFactor`]).
    pub method: Method,
}

impl NewtonOptions {
    /// Defaults for precision F: 1e-9 in f64, 2e-5 in f32; full Newton.
    pub fn for_precision<F: Float>() -> Self {
        let tolerance = crate::scalar::tolerance::<F>(2e-5, 1e-9);
        Self {
            tolerance,
            max_iterations: 60,
            method: Method::Full,
        }
    }
}

/// How Newton spends its factorisations (issue 19, item 4).
///
/// [`Method::Full`] is the default everywhere: neither variant reached the tolerance sooner on
/// the issue-9 membrane from its unstressed start (`examples/newton_reuse`: full Newton, the
/// two variants alternately in one process, medians of three, 2 cores under load 4.5–5.5).
/// Most of its iterations are the damped start's (μ cut tenfold per step from 10⁻³, so the
/// first 7–9 steps are damped), which contract by 0.6–0.9 and change the tangent too much for
/// an older factor: [`Method::ReuseFactor`] at 0.1 saves 1–2 of 9–16 factorisations for 1–3
/// more iterations (time to solution 0.97–1.11× full Newton's at 14 k–233 k; at 1 M, one run
/// each, 8 factorisations instead of 9 and 48.6 s instead of 50.5 s, within the noise);
/// [`Method::Krylov`] with 20 GMRES iterations saves 4–11 of them, but its GMRES iterations
/// (one checked solve by the kept factor each, and failed GMRES runs before a refactorisation)
/// cost more than the factorisations they replace: 1.8–3.0× slower.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Method {
    /// Every iteration evaluates the tangent and factors it (quadratic convergence; one
    /// factorisation per iteration, more where a damped retry is needed).
    #[default]
    Full,
    /// Modified Newton: a factorisation is kept for the iterations after it while it still
    /// contracts. An iteration by the kept factor solves K_j Δu = −R(u_k) with the factor of
    /// the (damped) tangent K_j of an earlier state, takes the full step and evaluates the
    /// residual alone at u_k + Δu ([`Equilibrium::residual_only`]: no tangent assembled); the
    /// step is kept if it lowers |R| (the sufficient decrease of the line search at α = 1), and
    /// the factor is kept for the next iteration if it contracted, |R_{k+1}| ≤ `contraction`
    /// · |R_k|. Otherwise — or where the solve by the kept factor fails its check — the next
    /// iteration is a full Newton iteration at the current state, with every safeguard of
    /// [`Method::Full`] (tangent evaluated and factored, backtracking, damping in the
    /// membrane metric), whose factor is then kept in turn. Convergence is judged by the same
    /// test on a full evaluation, so the tolerance is the same as full Newton's (a residual
    /// that meets the test on the floors of the last full evaluation is confirmed on a fresh
    /// one, which the report carries). A fresh factor is kept only if its own step contracted
    /// by `contraction` (the damped start's short trust-region steps, which contract by
    /// 0.8–0.9, keep none: a kept factor would only repeat them). [`NewtonReport::factorizations`]
    /// counts the factorisations.
    ReuseFactor {
        /// The largest |R_{k+1}|/|R_k| at which the kept factor is kept (in (0, 1)): smaller
        /// refactors sooner, larger reuses longer at slower linear convergence.
        contraction: f64,
    },
    /// Newton–Krylov: every iteration evaluates the tangent and its (damped) matrix A as full
    /// Newton does, but solves A Δu = −R by GMRES preconditioned on the right by the factor of
    /// an earlier iteration's matrix (each of its solves checked as any other), to a relative
    /// residual |AΔu + R|₂ ≤ 10⁻¹⁰|R|₂ (10⁻⁵ in f32): the steps are full Newton's to that
    /// accuracy, line search and damping included, so the iterations are too. Where GMRES does
    /// not get there in `max_krylov` iterations (or a solve fails its check), A is factored and
    /// solved directly, and its factor is kept for the next iterations.
    Krylov {
        /// GMRES iterations allowed before refactoring (each costs one solve by the kept
        /// factor and one product with A).
        max_krylov: usize,
    },
}

impl Method {
    /// The contraction threshold of [`Method::reuse`], 0.1: on the issue-9 membrane from the
    /// unstressed start (`examples/newton_reuse`, 2 cores under load 4.4–5.8) 0.1, 0.25 and 0.5
    /// saved the same one or two factorisations of 9–16 at 14 k–233 k unknowns; 0.1 took the
    /// fewest iterations (13 at 58 k against 13 and 17; 18 at 233 k against 21 and 21). A
    /// smaller threshold refactors sooner, a larger one iterates longer at a slower linear rate.
    pub const REUSE_CONTRACTION: f64 = 0.1;

    /// [`Method::ReuseFactor`] at [`Method::REUSE_CONTRACTION`].
    pub const fn reuse() -> Self {
        Method::ReuseFactor {
            contraction: Self::REUSE_CONTRACTION,
        }
    }

    /// Lower-case name (`newton`, `reuse-factor`, `newton-krylov`).
    pub fn name(self) -> &'static str {
        match self {
            Method::Full => "newton",
            Method::ReuseFactor { .. } => "reuse-factor",
            Method::Krylov { .. } => "newton-krylov",
        }
    }
}

/// A converged Newton solve.
pub struct NewtonReport<F: Float> {
    /// The equilibrium displacements.
    pub u: Vec<F>,
    /// Iterations used.
    pub iterations: usize,
    /// |R| before each iteration and at the end.
    pub history: Vec<f64>,
    /// The evaluation at the converged state (its tangent feeds the next predictor).
    pub evaluation: Evaluation<F>,
    /// The relative linear residual |K Δu + R|∞/|R|∞ of every linear solve, in order (damped
    /// retries included): each solve is checked ([`super::linear::Factored::solve_in_place`]),
    /// this is what the check found (K the factored matrix: for [`Method::ReuseFactor`] the
    /// kept one).
    pub linear_residuals: Vec<f64>,
    /// Numeric factorisations made (damped retries included): one per iteration or more for
    /// [`Method::Full`], fewer than the iterations where [`Method::ReuseFactor`] kept a factor.
    pub factorizations: usize,
}

/// K + μG on K's pattern (the values copied, the pattern shared); None if G has an entry
/// outside it.
pub(crate) fn add_scaled<F: Float>(k: &Tangent<F>, g: &Tangent<F>, mu: F) -> Option<Tangent<F>> {
    let mut out = k.clone();
    add_scaled_into(&mut out, g, mu).then_some(out)
}

/// K ← K + μG in place; false (K untouched) if G has an entry outside K's pattern.
pub(crate) fn add_scaled_into<F: Float>(k: &mut Tangent<F>, g: &Tangent<F>, mu: F) -> bool {
    if k.same_pattern(g.symbolic()) {
        // both assembled over the same element connectivity
        for (a, b) in k.val_mut().iter_mut().zip(g.val()) {
            *a += *b * mu;
        }
        return true;
    }
    // G's pattern within K's (a structure's metric under a bordered tangent, `crate::gas`):
    // each of G's entries added where its row sits in K's column
    let gs = g.as_ref();
    let places: Option<Vec<usize>> = {
        let ks = k.symbolic();
        if ks.ncols() != gs.ncols() {
            return false;
        }
        (0..gs.ncols())
            .flat_map(|j| gs.row_idx_of_col_raw(j).iter().map(move |&i| (i, j)))
            .map(|(i, j)| {
                let start = ks.col_ptr()[j];
                let rows = &ks.row_idx()[start..ks.col_ptr()[j + 1]];
                rows.binary_search(&i).ok().map(|at| start + at)
            })
            .collect()
    };
    let Some(places) = places else {
        return false;
    };
    let vals = k.val_mut();
    for (&p, v) in places.iter().zip(gs.val()) {
        vals[p] += *v * mu;
    }
    true
}

fn diag_max<F: Float>(k: &Tangent<F>) -> f64 {
    let k = k.as_ref();
    let mut m = 0.0f64;
    for j in 0..k.ncols() {
        for p in k.col_ptr()[j]..k.col_ptr()[j + 1] {
            if k.row_idx()[p] == j {
                m = m.max(k.val()[p].as_f64().abs());
            }
        }
    }
    m
}

/// Force scale for the convergence test: |λ q|, or 1 if that vanishes.
pub(crate) fn force_scale<F: Float>(ev: &Evaluation<F>, lambda: F) -> f64 {
    let s = norm(&ev.load).as_f64() * lambda.as_f64().abs();
    if s > 0.0 {
        s
    } else {
        1.0
    }
}

/// What the convergence test reads of an evaluation: the force scale and the two floors.
#[derive(Debug, Clone, Copy)]
pub(super) struct Floors {
    force_scale: f64,
    roundoff: f64,
    internal_magnitude: f64,
}

impl Floors {
    fn of<F: Float>(ev: &Evaluation<F>, lambda: F) -> Self {
        Self {
            force_scale: force_scale(ev, lambda),
            roundoff: ev.roundoff,
            internal_magnitude: ev.internal_magnitude,
        }
    }

    /// [`converged`] on these floors.
    fn converged(&self, tolerance: f64, rnorm: f64, last_update: f64, unorm: f64) -> bool {
        let tol = tolerance * self.force_scale;
        // the floor may relax the test, by at most 10³, relative to |λq| or — where the path
        // passes near λ = 0 in a stressed state — to the internal forces' magnitude
        let cap = 1e3 * tol.max(tolerance * self.internal_magnitude);
        rnorm <= tol
            || (rnorm <= 10.0 * self.roundoff && rnorm <= cap && last_update <= 1e-3 * unorm)
            || (rnorm <= 1e3 * tol && last_update <= tolerance * 1e-2 * unorm)
    }
}

/// Converged: |R| below the relative tolerance times the force scale; or, once the iteration has
/// settled (last update ≤ 10⁻³|u|), below ten times the residual's round-off floor, if that is
/// within 10³ times the tolerance on max(|λq|, internal-force magnitude) (f32 meets the floor
/// before the tolerance); or stagnant just above the tolerance with a negligible update.
pub(crate) fn converged<F: Float>(
    ev: &Evaluation<F>,
    lambda: F,
    tolerance: f64,
    rnorm: f64,
    last_update: f64,
    unorm: f64,
) -> bool {
    Floors::of(ev, lambda).converged(tolerance, rnorm, last_update, unorm)
}

/// The tolerance reported in errors.
pub(crate) fn threshold<F: Float>(ev: &Evaluation<F>, lambda: F, tolerance: f64) -> f64 {
    let tol = tolerance * force_scale(ev, lambda);
    (10.0 * ev.roundoff).clamp(tol, 1e3 * tol)
}

/// The metric G of a damped attempt and the factor μ s by which it is added to K (s = max diag
/// K / max diag G, fixed on first use); None for μ = 0 (K itself).
fn damping<'s, F: Float, S: Equilibrium<F>>(
    sys: &'s S,
    ev: &Evaluation<F>,
    mu: f64,
    metric_scale: &mut Option<f64>,
) -> Result<Option<(&'s Tangent<F>, F)>, SolveError<S::Error>> {
    if mu <= 0.0 {
        return Ok(None);
    }
    let g = sys
        .metric()
        .ok_or(SolveError::Linear(super::linear::LinearError::Singular {
            n: sys.n(),
        }))?;
    let s = *metric_scale
        .get_or_insert_with(|| diag_max(&ev.tangent) / diag_max(g).max(f64::MIN_POSITIVE));
    Ok(Some((g, F::of(mu * s))))
}

/// A metric G with entries outside K's pattern.
fn metric_outside<E: std::error::Error>() -> SolveError<E> {
    SolveError::Linear(super::linear::LinearError::Faer(
        "the damping metric has entries outside the tangent's pattern".into(),
    ))
}

/// The matrix of a damped attempt, K + μ s G (see [`damping`]), a copy of K's values; None for
/// μ = 0 (K itself).
pub(super) fn damped_matrix<F: Float, S: Equilibrium<F>>(
    sys: &S,
    ev: &Evaluation<F>,
    mu: f64,
    metric_scale: &mut Option<f64>,
) -> Result<Option<Tangent<F>>, SolveError<S::Error>> {
    match damping(sys, ev, mu, metric_scale)? {
        Some((g, scale)) => add_scaled(&ev.tangent, g, scale)
            .map(Some)
            .ok_or_else(metric_outside),
        None => Ok(None),
    }
}

/// The matrix of a damped attempt written over the evaluation's K: K + μ s G (see [`damping`]);
/// false for μ = 0 (K untouched). Saves the copy of K's values that [`damped_matrix`] makes
/// (170 MB at 1 M dofs, alive beside the factor); the caller restores K by evaluating again.
/// The symmetry flag is fixed on K first (G is symmetric).
pub(super) fn damp_in_place<F: Float, S: Equilibrium<F>>(
    sys: &S,
    ev: &mut Evaluation<F>,
    mu: f64,
    metric_scale: &mut Option<f64>,
) -> Result<bool, SolveError<S::Error>> {
    let Some((g, scale)) = damping(sys, ev, mu, metric_scale)? else {
        return Ok(false);
    };
    ev.is_symmetric();
    if add_scaled_into(&mut ev.tangent, g, scale) {
        Ok(true)
    } else {
        Err(metric_outside())
    }
}

/// Factor the attempt's matrix `k` (K or K + μG, which has the symmetry of K: G is symmetric).
pub(super) fn factor_attempt<'a, F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &'a mut LinearSolver,
    k: &'a Tangent<F>,
    ev: &Evaluation<F>,
) -> Result<Factored<'a, F>, LinearError> {
    let sym = ev.is_symmetric();
    // a symmetric K that breaks down goes to the damped K + μG, not to an LU of a
    // (near-)singular matrix, where the problem has a metric to damp with
    if sym && sys.metric().is_some() {
        lin.factor_symmetric_bordered(k.as_ref(), ev.bordered)
    } else {
        lin.factor_bordered(k.as_ref(), sym, ev.bordered)
    }
}

/// Δu = −K⁻¹R by a factor, with its check's relative linear residual.
pub(super) fn solve_step<F: Float>(
    f: &Factored<'_, F>,
    residual: &[F],
) -> Result<(Vec<F>, f64), LinearError> {
    let minus_r: Vec<F> = residual.iter().map(|x| -*x).collect();
    let du = f.solve(&minus_r)?;
    Ok((du, f.last_check().map_or(f64::NAN, |c| c.residual)))
}

/// An accepted step of a line search: the new state, what was evaluated there (an
/// [`Evaluation`], or the residual alone), |R| there and the step length taken.
pub(super) struct Accepted<F: Float, T> {
    u: Vec<F>,
    at: T,
    rnorm: f64,
    alpha: f64,
}

/// The line search from `u` along `du`: accept a step that lowers |R|, or — since |R| cannot fall
/// at first order along directions where K is singular — one along which the energy decreases,
/// judged by the projected residual φ'(α) = R(u + αΔu)·Δu (trapezoidal estimate of ΔΠ < 0);
/// halved (or cut at the secant root of φ') up to six times. `evaluate` gives what is kept of a
/// trial state (None where it fails), `residual` its R.
pub(super) fn line_search<F: Float, T>(
    u: &[F],
    du: &[F],
    r0: &[F],
    rnorm: f64,
    mut evaluate: impl FnMut(&[F]) -> Option<T>,
    residual: impl Fn(&T) -> &[F],
) -> Option<Accepted<F, T>> {
    let g0 = dot(r0, du).as_f64();
    let mut alpha = 1.0f64;
    for _ in 0..6 {
        let trial: Vec<F> = u
            .iter()
            .zip(du)
            .map(|(a, b)| *a + *b * F::of(alpha))
            .collect();
        let mut next_alpha = alpha * 0.5;
        if let Some(at) = evaluate(&trial) {
            let rt = norm(residual(&at)).as_f64();
            let ga = dot(residual(&at), du).as_f64();
            let energy_down = g0 < 0.0 && ga < -g0 * 0.9;
            if rt.is_finite() && (rt < rnorm * (1.0 - 1e-4 * alpha) || energy_down) {
                return Some(Accepted {
                    u: trial,
                    at,
                    rnorm: rt,
                    alpha,
                });
            }
            if g0 < 0.0 && ga.is_finite() && ga > 0.0 {
                // secant root of φ' on [0, α], kept inside [0.1α, 0.5α]
                next_alpha = (alpha * g0 / (g0 - ga)).clamp(0.1 * alpha, 0.5 * alpha);
            }
        }
        alpha = next_alpha;
    }
    None
}

/// μ after an accepted step: cut tenfold, dropped to zero below 10⁻⁹.
pub(super) fn relaxed(mu: f64) -> f64 {
    if mu > 0.0 && mu < 1e-9 {
        0.0
    } else {
        mu / 10.0
    }
}

/// μ after a failed attempt: 10⁻³ from zero, else ten times more.
pub(super) fn stiffened(mu: f64) -> f64 {
    if mu == 0.0 {
        1e-3
    } else {
        mu * 10.0
    }
}

/// Solve R(u, λ) = 0 for u at fixed λ, starting from `u0`, by the method of `opts`.
pub fn newton<F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &mut LinearSolver,
    u0: Vec<F>,
    lambda: F,
    opts: &NewtonOptions,
) -> Result<NewtonReport<F>, SolveError<S::Error>> {
    match opts.method {
        Method::Full => newton_full(sys, lin, u0, lambda, opts),
        Method::ReuseFactor { contraction } => {
            kept_factor::newton_reuse(sys, lin, u0, lambda, opts, contraction)
        }
        Method::Krylov { max_krylov } => {
            kept_factor::newton_krylov(sys, lin, u0, lambda, opts, max_krylov)
        }
    }
}

/// [`Method::Full`].
fn newton_full<F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &mut LinearSolver,
    u0: Vec<F>,
    lambda: F,
    opts: &NewtonOptions,
) -> Result<NewtonReport<F>, SolveError<S::Error>> {
    let mut u = u0;
    let mut ev = sys.evaluate(&u, lambda).map_err(SolveError::Model)?;
    // a NaN at the start state is the input's, not an iteration's
    super::error::check_finite(&ev, lambda)?;
    let mut rnorm = norm(&ev.residual).as_f64();
    let mut history = vec![rnorm];
    let mut linear_residuals = Vec::new();
    let mut factorizations = 0;
    let mut mu = 0.0f64;
    let mut metric_scale = None;
    let mut last_update = f64::INFINITY;
    for iteration in 0..=opts.max_iterations {
        if !rnorm.is_finite() {
            return Err(SolveError::Diverged {
                iteration,
                lambda: lambda.as_f64(),
                history,
            });
        }
        if converged(
            &ev,
            lambda,
            opts.tolerance,
            rnorm,
            last_update,
            norm(&u).as_f64(),
        ) {
            // converged; or stagnant at round-off just above the tolerance (update negligible)
            return Ok(NewtonReport {
                u,
                iterations: iteration,
                history,
                evaluation: ev,
                linear_residuals,
                factorizations,
            });
        }
        if iteration == opts.max_iterations {
            break;
        }
        // a step: Newton, or damped when K is singular
        let mut accepted = false;
        // whether ev's tangent no longer holds K: damped in place (K + μG), or its values given
        // back for the line search's evaluations once the step was solved
        let mut spent = false;
        for _attempt in 0..12 {
            if spent {
                // K again after a failed attempt: evaluations are deterministic (a fixed
                // summation order), so this is K bit for bit
                ev = sys.evaluate(&u, lambda).map_err(SolveError::Model)?;
            }
            // K + μG over K's values, the factor only for the solve (memory)
            let solved = {
                spent = damp_in_place(sys, &mut ev, mu, &mut metric_scale)?;
                let factored = factor_attempt(sys, lin, &ev.tangent, &ev);
                if factored.is_ok() {
                    factorizations += 1;
                }
                factored.and_then(|f| solve_step(&f, &ev.residual))
            };
            if solved.is_ok() {
                // the line search reads ev's residual alone: its K's values go to the trial
                // evaluations (one vector of values alive beside the next factor, not two)
                ev.tangent.release_values();
                spent = true;
            }
            let du = match solved {
                Ok((du, residual)) => {
                    linear_residuals.push(residual);
                    du
                }
                // damping cannot cure a NaN in K
                Err(e @ LinearError::NonFinite { .. }) => return Err(SolveError::Linear(e)),
                Err(e) => {
                    if sys.metric().is_none() || mu > 1e6 {
                        return Err(SolveError::Linear(e));
                    }
                    mu = stiffened(mu);
                    continue;
                }
            };
            let step = line_search(
                &u,
                &du,
                &ev.residual,
                rnorm,
                |trial| sys.evaluate(trial, lambda).ok(),
                |e| &e.residual,
            );
            if let Some(step) = step {
                last_update = norm(&du).as_f64() * step.alpha;
                u = step.u;
                ev = step.at;
                rnorm = step.rnorm;
                accepted = true;
                mu = relaxed(mu);
                break;
            }
            if sys.metric().is_none() {
                break;
            }
            mu = stiffened(mu);
        }
        history.push(rnorm);
        if !accepted {
            return Err(SolveError::NotConverged {
                iterations: iteration + 1,
                lambda: lambda.as_f64(),
                residual_norm: rnorm,
                tolerance: threshold(&ev, lambda, opts.tolerance),
                history,
            });
        }
    }
    let tol = threshold(&ev, lambda, opts.tolerance);
    Err(SolveError::NotConverged {
        iterations: opts.max_iterations,
        lambda: lambda.as_f64(),
        residual_norm: rnorm,
        tolerance: tol,
        history,
    })
}

/// Inertia of the tangent at an evaluation (None if it is not symmetric or L D Lᵀ breaks down).
pub fn inertia<F: Float>(lin: &mut LinearSolver, ev: &Evaluation<F>) -> Option<Inertia> {
    let k = &ev.tangent;
    if !ev.is_symmetric() {
        return None;
    }
    lin.factor_bordered(k.as_ref(), true, ev.bordered)
        .ok()
        .and_then(|f| f.inertia)
        .map(|i| Inertia {
            negative: ev.negative_eigenvalues(i.negative),
            ..i
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    fn matrix(n: usize, entries: &[(usize, usize, f64)]) -> Tangent<f64> {
        let t: Vec<_> = entries
            .iter()
            .map(|&(i, j, v)| Triplet::new(i, j, v))
            .collect();
        SparseColMat::try_new_from_triplets(n, n, &t)
            .unwrap()
            .into()
    }

    #[test]
    fn a_metric_within_a_bordered_pattern_is_added_where_its_rows_are() {
        // K bordered by a third row and column (a gas chamber), G on the structure's block alone
        let k = matrix(
            3,
            &[
                (0, 0, 4.0),
                (1, 0, 1.0),
                (2, 0, -1.0),
                (0, 1, 1.0),
                (1, 1, 3.0),
                (2, 1, -2.0),
                (0, 2, -1.0),
                (1, 2, -2.0),
                (2, 2, 0.5),
            ],
        );
        let g = matrix(3, &[(0, 0, 1.0), (1, 0, -1.0), (0, 1, -1.0), (1, 1, 1.0)]);
        let damped = add_scaled(&k, &g, 2.0).expect("G within K");
        let mut want = k.to_dense();
        want += g.to_dense() * faer::Scale(2.0);
        assert_eq!(damped.to_dense(), want);
        assert!(std::sync::Arc::ptr_eq(damped.pattern(), k.pattern()));
        // on the same pattern: the values added in order
        let same = Tangent::new(k.pattern().clone(), vec![1.0; 9]);
        let d2 = add_scaled(&k, &same, 1.0).unwrap();
        assert!(d2.val().iter().zip(k.val()).all(|(a, b)| *a == b + 1.0));
        // an entry of G outside K's pattern: refused
        let sparse_k = matrix(3, &[(0, 0, 1.0), (1, 1, 1.0), (2, 2, 1.0)]);
        assert!(add_scaled(&sparse_k, &g, 1.0).is_none());
    }
}
