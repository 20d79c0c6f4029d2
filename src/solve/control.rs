//! Variants of the solvers for comparing methods (the stability atlas and the work–precision
//! study): displacement control, Newton without the damped start, Newton with a finite-difference
//! Jacobian. They wrap any [`Equilibrium`] and know nothing of elements.
use super::linear::LinearSolver;
use super::newton::{converged, inertia, threshold, NewtonOptions};
use super::path::{Path, PathError, Step};
use super::{norm, Equilibrium, Evaluation, SolveError, Tangent};
use crate::scalar::Float;

/// The problem without its damping metric: [`super::newton()`] then runs plain Newton (a singular
/// tangent is an error instead of a damped step).
pub struct Undamped<'a, S>(pub &'a S);

impl<F: Float, S: Equilibrium<F>> Equilibrium<F> for Undamped<'_, S> {
    type Error = S::Error;
    fn n(&self) -> usize {
        self.0.n()
    }
    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, S::Error> {
        self.0.evaluate(u, lambda)
    }
    fn residual_only(&self, u: &[F], lambda: F) -> Result<Vec<F>, S::Error> {
        self.0.residual_only(u, lambda)
    }
}

/// The problem with its tangent replaced by central differences of the residual,
/// K_ij ≈ (R_i(u + h_j e_j) − R_i(u − h_j e_j)) / 2h_j on the assembled pattern, with
/// h_j = ε^{1/3} max(|u_j|, `scale`) (ε of the precision): 2n residual evaluations per tangent.
pub struct FdJacobian<'a, S> {
    /// The problem.
    pub inner: &'a S,
    /// Displacement scale of the steps (a characteristic length of the model).
    pub scale: f64,
}

impl<F: Float, S: Equilibrium<F>> Equilibrium<F> for FdJacobian<'_, S> {
    type Error = S::Error;
    fn n(&self) -> usize {
        self.inner.n()
    }
    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, S::Error> {
        let ev = self.inner.evaluate(u, lambda)?;
        let eps = if std::mem::size_of::<F>() == 4 {
            f32::EPSILON as f64
        } else {
            f64::EPSILON
        };
        let k = ev.tangent.as_ref();
        let (cp, ri) = (k.col_ptr(), k.row_idx());
        let mut vals = vec![F::zero(); ri.len()];
        let mut trial = u.to_vec();
        for j in 0..u.len() {
            let h = eps.cbrt() * u[j].as_f64().abs().max(self.scale);
            trial[j] = u[j] + F::of(h);
            let plus = self.inner.evaluate(&trial, lambda)?.residual;
            trial[j] = u[j] - F::of(h);
            let minus = self.inner.evaluate(&trial, lambda)?.residual;
            trial[j] = u[j];
            // the actual steps (rounded in F)
            let two_h = (u[j] + F::of(h)) - (u[j] - F::of(h));
            for p in cp[j]..cp[j + 1] {
                vals[p] = (plus[ri[p]] - minus[ri[p]]) / two_h;
            }
        }
        Ok(Evaluation {
            tangent: Tangent::new(ev.tangent.pattern().clone(), vals),
            symmetric: std::cell::OnceCell::new(),
            ..ev
        })
    }
    fn metric(&self) -> Option<&Tangent<F>> {
        self.inner.metric()
    }
}

/// Displacement control: the free unknown `dof` is driven through `targets` (from u = 0, λ = 0)
/// and the load factor is the extra unknown, by Newton on the bordered system
/// K Δu − q Δλ = −R, Δu_dof = target − u_dof (one factorisation, two solves per iteration: K a = −R,
/// K b = q, Δλ = (target − u_dof − a_dof)/b_dof, Δu = a + Δλ b). It passes load maxima where the
/// controlled displacement keeps growing, and fails where that displacement turns back (a
/// snap-back): b_dof → 0 there.
pub fn displacement_control<F: Float, S: Equilibrium<F>>(
    sys: &S,
    dof: usize,
    targets: &[F],
    opts: &NewtonOptions,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let u = vec![F::zero(); sys.n()];
    controlled(sys, u, F::zero(), &Control::Dof(dof), targets, opts)
}

/// Control of a combination cᵀu of the unknowns, from a converged state (u₀, λ₀): as
/// [`displacement_control`] with cᵀ(u + Δu) = target, Δλ = (target − cᵀu − cᵀa)/cᵀb. With c an
/// eigenvector of a bifurcation's tangent (and u₀ the bifurcation state moved along it), it traces
/// the branch that leaves there, whose amplitude along c grows (the symmetric branch keeps cᵀu
/// fixed); cᵀb → 0 where that amplitude turns back.
pub fn combination_control_from<F: Float, S: Equilibrium<F>>(
    sys: &S,
    u0: Vec<F>,
    lambda0: F,
    weights: &[F],
    targets: &[F],
    opts: &NewtonOptions,
) -> Result<Path<F>, PathError<F, S::Error>> {
    if u0.len() != sys.n() || weights.len() != sys.n() {
        return Err(PathError {
            converged: Path {
                steps: Vec::new(),
                critical: Vec::new(),
            },
            source: SolveError::Input("start state or weights of the wrong length"),
        });
    }
    controlled(
        sys,
        u0,
        lambda0,
        &Control::Combination(weights),
        targets,
        opts,
    )
}

/// What a controlled path drives.
enum Control<'a, F> {
    /// One unknown, set exactly after each update.
    Dof(usize),
    /// cᵀu.
    Combination(&'a [F]),
}

impl<F: Float> Control<'_, F> {
    fn of(&self, v: &[F]) -> F {
        match self {
            Control::Dof(d) => v[*d],
            Control::Combination(c) => c.iter().zip(v).fold(F::zero(), |s, (a, b)| s + *a * *b),
        }
    }
}

/// The Newton of [`displacement_control`] and [`combination_control_from`].
fn controlled<F: Float, S: Equilibrium<F>>(
    sys: &S,
    mut u: Vec<F>,
    mut lambda: F,
    control: &Control<'_, F>,
    targets: &[F],
    opts: &NewtonOptions,
) -> Result<Path<F>, PathError<F, S::Error>> {
    let mut lin = LinearSolver::new();
    let mut path = Path {
        steps: Vec::new(),
        critical: Vec::new(),
    };
    let fail = |path: Path<F>, source| {
        Err(PathError {
            converged: path,
            source,
        })
    };
    for &target in targets {
        let mut last_update = f64::INFINITY;
        let mut iterations = 0;
        let mut history = Vec::new();
        let lambda_prev = lambda;
        loop {
            let ev = match sys.evaluate(&u, lambda) {
                Ok(ev) => ev,
                Err(e) => return fail(path, SolveError::Model(e)),
            };
            let rnorm = norm(&ev.residual).as_f64();
            history.push(rnorm);
            if !rnorm.is_finite() {
                return fail(
                    path,
                    SolveError::Diverged {
                        iteration: iterations,
                        lambda: lambda.as_f64(),
                        history,
                    },
                );
            }
            let off = (target - control.of(&u)).as_f64().abs();
            let on_target = off <= 1e-9 * target.as_f64().abs().max(f64::MIN_POSITIVE);
            if iterations > 0
                && on_target
                && converged(
                    &ev,
                    lambda,
                    opts.tolerance,
                    rnorm,
                    last_update,
                    norm(&u).as_f64(),
                )
            {
                let neg = inertia(&mut lin, &ev).map(|i| i.negative);
                path.steps.push(Step {
                    u: u.clone(),
                    lambda,
                    iterations,
                    negative_eigenvalues: neg,
                    dlambda_ds: (lambda - lambda_prev).as_f64().signum(),
                });
                break;
            }
            if iterations == opts.max_iterations {
                let tolerance = threshold(&ev, lambda, opts.tolerance);
                return fail(
                    path,
                    SolveError::NotConverged {
                        iterations,
                        lambda: lambda.as_f64(),
                        residual_norm: rnorm,
                        tolerance,
                        history,
                    },
                );
            }
            let solved = lin.factor_tangent(&ev).and_then(|f| {
                let minus_r: Vec<F> = ev.residual.iter().map(|x| -*x).collect();
                Ok((f.solve(&minus_r)?, f.solve(&ev.load)?))
            });
            let (a, b) = match solved {
                Ok(ab) => ab,
                Err(e) => return fail(path, SolveError::Linear(e)),
            };
            let dl = (target - control.of(&u) - control.of(&a)) / control.of(&b);
            if !dl.is_finite() {
                return fail(
                    path,
                    SolveError::Diverged {
                        iteration: iterations,
                        lambda: lambda.as_f64(),
                        history,
                    },
                );
            }
            let du: Vec<F> = a.iter().zip(&b).map(|(x, y)| *x + *y * dl).collect();
            last_update = norm(&du).as_f64();
            u.iter_mut().zip(&du).for_each(|(x, d)| *x += *d);
            if let Control::Dof(dof) = control {
                u[*dof] = target;
            }
            lambda += dl;
            iterations += 1;
        }
    }
    Ok(path)
}
