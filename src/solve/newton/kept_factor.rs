//! The factor-keeping Newton variants ([`super::Method::ReuseFactor`], modified Newton, and
//! [`super::Method::Krylov`], Newton–Krylov with an earlier factor as the preconditioner) on one
//! outer loop; full Newton, their shared steps and the measurements are in [`super`].
use super::super::linear::{Factored, LinearError, LinearSolver};
use super::super::Tangent;
use super::super::{norm, Equilibrium, Evaluation, SolveError};
use super::{
    converged, damped_matrix, factor_attempt, line_search, relaxed, solve_step, stiffened,
    threshold, Floors, NewtonOptions, NewtonReport,
};
use crate::scalar::Float;

/// [`Method::ReuseFactor`]: each pass of the outer loop starts from a full evaluation at `u`,
/// tests convergence, makes one full Newton iteration (its attempts as [`super::newton_full`]'s) and
/// then iterates by that iteration's factor while it contracts.
pub(super) fn newton_reuse<F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &mut LinearSolver,
    u0: Vec<F>,
    lambda: F,
    opts: &NewtonOptions,
    contraction: f64,
) -> Result<NewtonReport<F>, SolveError<S::Error>> {
    newton_with_kept_factor(
        sys,
        lin,
        u0,
        lambda,
        opts,
        // trial states by the residual alone: the tangent is evaluated where it is factored
        |trial| sys.residual_only(trial, lambda).ok(),
        |r: &Vec<F>| r,
        |f, base, residual_only, before, st| {
            // iterations by the kept factor f; until the next full evaluation, convergence is
            // judged on the floors of the last one
            let mut floors = Floors::of(base, lambda);
            let mut full: Option<Evaluation<F>> = None;
            let mut residual_only = residual_only;
            // the factor is kept only if its own step contracted (the damped steps of the
            // start, short trust-region steps, mostly do not: a kept factor would repeat them)
            let mut keep = st.rnorm <= contraction * before;
            while keep && st.iteration < opts.max_iterations {
                let unorm = norm(&st.u).as_f64();
                match &full {
                    Some(e) => {
                        if converged(e, lambda, opts.tolerance, st.rnorm, st.last_update, unorm) {
                            break;
                        }
                    }
                    None => {
                        if floors.converged(opts.tolerance, st.rnorm, st.last_update, unorm) {
                            // met on the last full evaluation's floors: judged on a fresh one
                            let e = sys.evaluate(&st.u, lambda).map_err(SolveError::Model)?;
                            st.rnorm = norm(&e.residual).as_f64();
                            *st.history.last_mut().expect("an entry per state") = st.rnorm;
                            floors = Floors::of(&e, lambda);
                            full = Some(e);
                            continue;
                        }
                    }
                }
                let r = match &full {
                    Some(e) => &e.residual,
                    None => &residual_only,
                };
                let Ok((du, check)) = solve_step(f, r) else {
                    break;
                };
                st.linear_residuals.push(check);
                let trial: Vec<F> = st.u.iter().zip(&du).map(|(a, b)| *a + *b).collect();
                let Ok(rt_vec) = sys.residual_only(&trial, lambda) else {
                    break;
                };
                let rt = norm(&rt_vec).as_f64();
                // the line search's sufficient decrease at α = 1
                if !(rt.is_finite() && rt < st.rnorm * (1.0 - 1e-4)) {
                    break;
                }
                keep = rt <= contraction * st.rnorm;
                st.last_update = norm(&du).as_f64();
                st.u = trial;
                st.rnorm = rt;
                residual_only = rt_vec;
                full = None;
                st.iteration += 1;
                st.history.push(st.rnorm);
            }
            Ok(match full {
                Some(e) => e,
                None => {
                    let e = sys.evaluate(&st.u, lambda).map_err(SolveError::Model)?;
                    st.rnorm = norm(&e.residual).as_f64();
                    *st.history.last_mut().expect("an entry per state") = st.rnorm;
                    e
                }
            })
        },
    )
}

/// The residual of an evaluation (a line search's `residual` for full trial evaluations).
fn residual_of<F: Float>(e: &Evaluation<F>) -> &[F] {
    &e.residual
}

/// What a factor-keeping variant carries from iteration to iteration.
struct Kept<F: Float> {
    u: Vec<F>,
    rnorm: f64,
    history: Vec<f64>,
    linear_residuals: Vec<f64>,
    factorizations: usize,
    mu: f64,
    metric_scale: Option<f64>,
    last_update: f64,
    iteration: usize,
}

impl<F: Float> Kept<F> {
    /// An accepted step of length `update` to `u`, where |R| is `rnorm`: μ relaxed, one more
    /// iteration in the history.
    fn accept(&mut self, u: Vec<F>, rnorm: f64, update: f64) {
        self.last_update = update;
        self.u = u;
        self.rnorm = rnorm;
        self.mu = relaxed(self.mu);
        self.iteration += 1;
        self.history.push(rnorm);
    }
}

/// The outer loop of [`Method::ReuseFactor`] and [`Method::Krylov`]: each pass starts from a
/// full evaluation at `u`, tests convergence and makes one full Newton iteration (its damped
/// attempts as [`super::newton_full`]'s, its line search evaluating a trial state by `trial`, whose
/// residual `residual` gives); then `follow` iterates with that iteration's factor from the
/// accepted trial state (|R| was `before` the step) and returns the full evaluation where it
/// stops, which starts the next pass.
#[allow(clippy::too_many_arguments)]
fn newton_with_kept_factor<F: Float, S: Equilibrium<F>, T>(
    sys: &S,
    lin: &mut LinearSolver,
    u0: Vec<F>,
    lambda: F,
    opts: &NewtonOptions,
    trial: impl Fn(&[F]) -> Option<T>,
    residual: impl Fn(&T) -> &[F] + Copy,
    mut follow: impl FnMut(
        &Factored<'_, F>,
        &Evaluation<F>,
        T,
        f64,
        &mut Kept<F>,
    ) -> Result<Evaluation<F>, SolveError<S::Error>>,
) -> Result<NewtonReport<F>, SolveError<S::Error>> {
    let mut ev = sys.evaluate(&u0, lambda).map_err(SolveError::Model)?;
    crate::solve::error::check_finite(&ev, lambda)?;
    let rnorm = norm(&ev.residual).as_f64();
    let mut st = Kept {
        u: u0,
        rnorm,
        history: vec![rnorm],
        linear_residuals: Vec::new(),
        factorizations: 0,
        mu: 0.0,
        metric_scale: None,
        last_update: f64::INFINITY,
        iteration: 0,
    };
    loop {
        if !st.rnorm.is_finite() {
            return Err(SolveError::Diverged {
                iteration: st.iteration,
                lambda: lambda.as_f64(),
                history: st.history,
            });
        }
        if converged(
            &ev,
            lambda,
            opts.tolerance,
            st.rnorm,
            st.last_update,
            norm(&st.u).as_f64(),
        ) {
            return Ok(NewtonReport {
                u: st.u,
                iterations: st.iteration,
                history: st.history,
                evaluation: ev,
                linear_residuals: st.linear_residuals,
                factorizations: st.factorizations,
            });
        }
        if st.iteration == opts.max_iterations {
            break;
        }
        // the full evaluation the pass's factor is made of (kept while the factor is)
        let base = ev;
        // the full evaluation at the state where the pass ends, None if no attempt succeeded
        let mut next = None;
        for _attempt in 0..12 {
            let damped = damped_matrix(sys, &base, st.mu, &mut st.metric_scale)?;
            let k = damped.as_ref().unwrap_or(&base.tangent);
            let solved = factor_attempt(sys, lin, k, &base).and_then(|f| {
                st.factorizations += 1;
                let (du, check) = solve_step(&f, &base.residual)?;
                Ok((f, du, check))
            });
            let (f, du) = match solved {
                Ok((f, du, check)) => {
                    st.linear_residuals.push(check);
                    (f, du)
                }
                Err(e @ LinearError::NonFinite { .. }) => return Err(SolveError::Linear(e)),
                Err(e) => {
                    if sys.metric().is_none() || st.mu > 1e6 {
                        return Err(SolveError::Linear(e));
                    }
                    st.mu = stiffened(st.mu);
                    continue;
                }
            };
            let step = line_search(&st.u, &du, &base.residual, st.rnorm, &trial, residual);
            let Some(step) = step else {
                if sys.metric().is_none() {
                    break;
                }
                st.mu = stiffened(st.mu);
                continue;
            };
            let before = st.rnorm;
            st.accept(step.u, step.rnorm, norm(&du).as_f64() * step.alpha);
            next = Some(follow(&f, &base, step.at, before, &mut st)?);
            break;
        }
        match next {
            Some(e) => ev = e,
            None => {
                st.history.push(st.rnorm);
                return Err(SolveError::NotConverged {
                    iterations: st.iteration + 1,
                    lambda: lambda.as_f64(),
                    residual_norm: st.rnorm,
                    tolerance: threshold(&base, lambda, opts.tolerance),
                    history: st.history,
                });
            }
        }
    }
    let tol = threshold(&ev, lambda, opts.tolerance);
    Err(SolveError::NotConverged {
        iterations: opts.max_iterations,
        lambda: lambda.as_f64(),
        residual_norm: st.rnorm,
        tolerance: tol,
        history: st.history,
    })
}

/// Right-preconditioned GMRES from x = 0 for A x = b, M⁻¹ by the factor `f`, at most `m`
/// iterations: x with |b − A x|₂ ≤ `eta`|b|₂ (checked on the true residual) and its relative
/// residual |b − A x|∞/|b|∞, or None if it did not get there. Errors: a solve by `f` that fails
/// its check.
fn gmres<F: Float>(
    a: &Tangent<F>,
    f: &Factored<'_, F>,
    b: &[F],
    eta: f64,
    m: usize,
) -> Result<Option<(Vec<F>, f64)>, LinearError> {
    let n = b.len();
    let a = a.as_ref();
    let product = |x: &[f64]| -> Vec<f64> {
        let mut y = vec![0.0f64; n];
        for (j, xj) in x.iter().enumerate() {
            for p in a.col_ptr()[j]..a.col_ptr()[j + 1] {
                y[a.row_idx()[p]] += a.val()[p].as_f64() * xj;
            }
        }
        y
    };
    let dot64 = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let b64: Vec<f64> = b.iter().map(|x| x.as_f64()).collect();
    let beta = dot64(&b64, &b64).sqrt();
    if beta == 0.0 || m == 0 {
        return Ok(None);
    }
    let mut v: Vec<Vec<f64>> = vec![b64.iter().map(|x| x / beta).collect()];
    // the preconditioned directions z_j = M⁻¹ v_j (x = Z y: no solve after the last iteration)
    let mut z: Vec<Vec<f64>> = Vec::new();
    // Hessenberg columns, Givens rotations (c, s), the rotated right-hand side
    let mut h: Vec<Vec<f64>> = Vec::new();
    let mut rot: Vec<(f64, f64)> = Vec::new();
    let mut g = vec![beta];
    for j in 0..m {
        let mut zj: Vec<F> = v[j].iter().map(|x| F::of(*x)).collect();
        f.solve_in_place(&mut zj)?;
        let zj: Vec<f64> = zj.iter().map(|x| x.as_f64()).collect();
        let mut w = product(&zj);
        z.push(zj);
        let mut col = Vec::with_capacity(j + 2);
        for vi in &v {
            let hij = dot64(&w, vi);
            w.iter_mut().zip(vi).for_each(|(wk, vk)| *wk -= hij * vk);
            col.push(hij);
        }
        let hn = dot64(&w, &w).sqrt();
        col.push(hn);
        for (i, &(c, s)) in rot.iter().enumerate() {
            let (x, y) = (col[i], col[i + 1]);
            col[i] = c * x + s * y;
            col[i + 1] = -s * x + c * y;
        }
        let r = col[j].hypot(col[j + 1]);
        let (c, s) = if r > 0.0 {
            (col[j] / r, col[j + 1] / r)
        } else {
            (1.0, 0.0)
        };
        col[j] = r;
        col[j + 1] = 0.0;
        rot.push((c, s));
        g.push(-s * g[j]);
        g[j] *= c;
        h.push(col);
        let estimate = g[j + 1].abs();
        if estimate <= eta * beta || hn == 0.0 || j + 1 == m {
            // y from the triangle, x = Z y
            let k = j + 1;
            let mut y = vec![0.0f64; k];
            for i in (0..k).rev() {
                let mut t = g[i];
                for l in i + 1..k {
                    t -= h[l][i] * y[l];
                }
                y[i] = t / h[i][i];
            }
            let mut x = vec![0.0f64; n];
            for (zl, yl) in z.iter().zip(&y) {
                x.iter_mut().zip(zl).for_each(|(xk, zk)| *xk += yl * zk);
            }
            // judged on the true residual, in F's rounding of x
            let x: Vec<F> = x.into_iter().map(F::of).collect();
            let x64: Vec<f64> = x.iter().map(|v| v.as_f64()).collect();
            let ax = product(&x64);
            let r: Vec<f64> = b64.iter().zip(&ax).map(|(p, q)| p - q).collect();
            if !r.iter().all(|v| v.is_finite()) || dot64(&r, &r).sqrt() > eta * beta {
                return Ok(None);
            }
            let rmax = r.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            let bmax = b64.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            return Ok(Some((x, rmax / bmax)));
        }
        v.push(w.into_iter().map(|x| x / hn).collect());
    }
    Ok(None)
}

/// [`Method::Krylov`]: each pass of the outer loop starts from a full evaluation at `u`, tests
/// convergence and makes one full Newton iteration (its attempts as [`super::newton_full`]'s), then
/// iterates by GMRES preconditioned with that iteration's factor while GMRES converges in
/// `max_krylov` iterations.
pub(super) fn newton_krylov<F: Float, S: Equilibrium<F>>(
    sys: &S,
    lin: &mut LinearSolver,
    u0: Vec<F>,
    lambda: F,
    opts: &NewtonOptions,
    max_krylov: usize,
) -> Result<NewtonReport<F>, SolveError<S::Error>> {
    let eta = crate::scalar::tolerance::<F>(1e-5, 1e-10);
    let evaluate = |trial: &[F]| sys.evaluate(trial, lambda).ok();
    let residual = residual_of::<F>;
    newton_with_kept_factor(
        sys,
        lin,
        u0,
        lambda,
        opts,
        evaluate,
        residual,
        |f, _base, at, _before, st| {
            // iterations by GMRES on the current (damped) tangent, preconditioned by f
            let mut cur = at;
            while st.iteration < opts.max_iterations
                && !converged(
                    &cur,
                    lambda,
                    opts.tolerance,
                    st.rnorm,
                    st.last_update,
                    norm(&st.u).as_f64(),
                )
            {
                let damped = damped_matrix(sys, &cur, st.mu, &mut st.metric_scale)?;
                let a = damped.as_ref().unwrap_or(&cur.tangent);
                let minus_r: Vec<F> = cur.residual.iter().map(|x| -*x).collect();
                let Ok(Some((du, check))) = gmres(a, f, &minus_r, eta, max_krylov) else {
                    break;
                };
                st.linear_residuals.push(check);
                let step = line_search(&st.u, &du, &cur.residual, st.rnorm, evaluate, residual);
                let Some(step) = step else {
                    // as full Newton after a failed line search: more damping, and a fresh
                    // factor at this state
                    if sys.metric().is_some() {
                        st.mu = stiffened(st.mu);
                    }
                    break;
                };
                st.accept(step.u, step.rnorm, norm(&du).as_f64() * step.alpha);
                cur = step.at;
            }
            Ok(cur)
        },
    )
}
