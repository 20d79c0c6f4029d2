//! Time integration of history-dependent problems (Larsen & Popov §3–4 and §8): a load history
//! p(t) applied to a model whose laws carry internal variables.
//!
//! The solvers see an [`Evolution`]: an equilibrium problem with a committed history H and a step
//! length Δt, R(u, λ; H, Δt), plus the update H ↦ H' at a converged state. The history is a value
//! owned by the solver; a step that fails never touches it (rollback is free and exact).
//!
//! Three schemes ([`Scheme`]):
//! - [`Scheme::Newton`]: full Newton to equilibrium at the end of every step, with adaptive Δt —
//!   grown geometrically when easy (Δt ≤ t (10^{1/n} − 1) for n steps per decade), halved when a
//!   step fails, when its displacement increment exceeds a fraction of |u|, or when it converges to
//!   an unstable state. A step that still fails at Δt below `min_step_ratio · t` marks the loss of
//!   equilibrium under constant load (the snap-through: the tangent turns singular on the near
//!   branch). The snap itself is fast, so the far branch is found at frozen history with the
//!   instantaneous response (Δt = 0): arc length in the load factor from the last state, through
//!   the limit point and the minimum, back to the held load on the far branch; the creep goes on
//!   from there.
//! - [`Scheme::Paper`]: Larsen & Popov's incremental scheme: one correction per step,
//!   K(uₙ; Hₙ, Δt) Δu = −R(uₙ, λₙ₊₁; Hₙ, Δt), in which R carries the creep pseudo-load and the
//!   out-of-balance force R_P − R_I of the previous step into this step's load vector.
//! - [`Scheme::PaperFix`]: the paper's remedy (last paragraph of its example 2), as we read it: the
//!   creep step is driven by the creep pseudo-load and the load increment alone,
//!   K(uₙ; Hₙ, Δt) Δu_c = −[R(uₙ, λₙ₊₁; Hₙ, Δt) − R(uₙ, λₙ; Hₙ, 0)], and the out-of-balance force
//!   is then applied instantaneously (elastically: Δt = 0, the instantaneous tangent), its strain
//!   increment added to the creep one as a jump that the recursion does not relax over the step.
//!   (A first reading — the instantaneous correction applied at the start of the step, before the
//!   creep step — oscillated as much as the plain scheme.)
use super::linear::LinearSolver;
use super::newton::{inertia, newton, NewtonOptions};
use super::path::{arc_length_from, ArcLengthOptions, Step};
use super::{norm, Equilibrium, Evaluation, SolveError};
use crate::scalar::Float;
use std::cell::Cell;

/// An equilibrium problem with history: R(u, λ; H, Δt) at the end of a step of length Δt from the
/// committed history H, and the history at the end of a converged step.
pub trait Evolution<F: Float>: Equilibrium<F> {
    /// The committed history of the whole model (one record per quadrature point).
    type History: Clone + Send + Sync;
    /// The virgin history.
    fn initial_history(&self) -> Self::History;
    /// R, K (the algorithmic tangent of the step) and q at the end of a step.
    fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &Self::History,
        dt: F,
    ) -> Result<Evaluation<F>, Self::Error>;
    /// The history at the end of a converged step that ends at (u, λ).
    fn advance(
        &self,
        u: &[F],
        lambda: F,
        history: &Self::History,
        dt: F,
    ) -> Result<Self::History, Self::Error>;
}

/// One time step as a plain equilibrium problem (committed history and Δt frozen), so that
/// Newton and the path solvers run on it unchanged.
pub struct StepProblem<'a, F: Float, S: Evolution<F>> {
    /// The evolving problem.
    pub system: &'a S,
    /// The committed history at the start of the step.
    pub history: &'a S::History,
    /// Step length.
    pub dt: F,
}

impl<F: Float, S: Evolution<F>> Equilibrium<F> for StepProblem<'_, F, S> {
    type Error = S::Error;
    fn n(&self) -> usize {
        self.system.n()
    }
    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, S::Error> {
        self.system.evaluate_step(u, lambda, self.history, self.dt)
    }
    fn metric(&self) -> Option<&super::Tangent<F>> {
        self.system.metric()
    }
}

/// Bad input to a time integration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimeInputError {
    /// A parameter that must be positive and finite is not.
    #[error("time integration parameter {name} = {value} must be positive and finite")]
    NonPositive { name: &'static str, value: f64 },
    /// A load history point is not finite.
    #[error("load history point {index} (t = {time}, λ = {load}) is not finite")]
    NotFinite { index: usize, time: f64, load: f64 },
    /// Times of a load history decrease.
    #[error("load history is not monotone in time: t[{index}] = {time} < t[{}] = {previous}", index - 1)]
    NotMonotone {
        index: usize,
        time: f64,
        previous: f64,
    },
    /// A load history needs at least one point, at t ≥ 0.
    #[error("load history must start at t = 0 (got {0} points, first t = {1})")]
    Start(usize, f64),
}

/// A piecewise-linear load-factor history λ(t) from points (tᵢ, λᵢ) with non-decreasing times;
/// two points at one time are an instantaneous jump (applied in `jump_increments` steps of
/// Δt = 0); after the last point the load is held.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadHistory {
    points: Vec<(f64, f64)>,
}

impl LoadHistory {
    /// Validated history; the first point must be at t = 0 with the model unloaded there or not.
    pub fn new(points: Vec<(f64, f64)>) -> Result<Self, TimeInputError> {
        match points.first() {
            Some(&(0.0, _)) => {}
            first => {
                return Err(TimeInputError::Start(
                    points.len(),
                    first.map_or(f64::NAN, |p| p.0),
                ))
            }
        }
        for (i, &(t, l)) in points.iter().enumerate() {
            if !(t.is_finite() && l.is_finite()) {
                return Err(TimeInputError::NotFinite {
                    index: i,
                    time: t,
                    load: l,
                });
            }
            if i > 0 && t < points[i - 1].0 {
                return Err(TimeInputError::NotMonotone {
                    index: i,
                    time: t,
                    previous: points[i - 1].0,
                });
            }
        }
        Ok(Self { points })
    }

    /// Load factor `load` applied at t = 0 and held.
    pub fn step_and_hold(load: f64) -> Result<Self, TimeInputError> {
        Self::new(vec![(0.0, 0.0), (0.0, load)])
    }

    /// The points.
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// λ(t) (right-continuous at jumps; held after the last point).
    pub fn load_at(&self, t: f64) -> f64 {
        let p = &self.points;
        let k = p.partition_point(|q| q.0 <= t);
        if k == 0 {
            return p[0].1;
        }
        if k == p.len() {
            return p[k - 1].1;
        }
        let (a, b) = (p[k - 1], p[k]);
        a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
    }
}

/// How the steps of a creep history are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Full Newton at every step, adaptive Δt, snap detection, far branch after a snap.
    Newton,
    /// Larsen & Popov: one correction per step, out-of-balance carried into the next step.
    Paper,
    /// Larsen & Popov's fix: out-of-balance applied instantaneously, then the creep step.
    PaperFix,
}

impl Scheme {
    /// Name used in CSV files: `newton`, `paper`, `paper-fix`.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Newton => "newton",
            Scheme::Paper => "paper",
            Scheme::PaperFix => "paper-fix",
        }
    }
}

/// Controls of a time integration.
pub struct TimeOptions<'a, F: Float> {
    /// The scheme.
    pub scheme: Scheme,
    /// End time.
    pub t_end: f64,
    /// Steps of Δt = 0 in which an instantaneous load jump is applied (the paper: 12).
    pub jump_increments: usize,
    /// First step after t = 0 (and after a snap).
    pub first_step: f64,
    /// Accuracy of the geometric time grid: Δt ≤ t (10^{1/n} − 1) with n steps per decade (for
    /// the one-correction schemes, exactly that grid).
    pub steps_per_decade: f64,
    /// Newton scheme: largest accepted |Δu| of a step relative to |u| (+∞: none, the time grid
    /// alone sets Δt).
    pub max_increment: f64,
    /// Newton scheme: a step that fails at Δt < min_step_ratio · t is a loss of equilibrium.
    pub min_step_ratio: f64,
    /// Newton scheme: after a snap, find the far branch and continue (else stop at the snap).
    pub continue_after_snap: bool,
    /// Newton controls of every solve.
    pub newton: NewtonOptions,
    /// Newton scheme: iteration limit of a time step from a loaded state (from the extrapolated
    /// predictor a step converges in a few iterations; one that does not is cut at once rather
    /// than iterated on). A step from the unloaded state keeps `newton.max_iterations`.
    pub step_iterations: usize,
    /// Stop early when this returns true for a converged point.
    pub stop: Option<&'a dyn Fn(&TimePoint<F>) -> bool>,
}

impl<'a, F: Float> TimeOptions<'a, F> {
    /// Defaults: 12 jump increments, first step 10⁻³, 20 steps per decade, |Δu| ≤ 5 % of |u|,
    /// snap below Δt = 10⁻⁶ t.
    pub fn new(scheme: Scheme, t_end: f64) -> Self {
        Self {
            scheme,
            t_end,
            jump_increments: 12,
            first_step: 1e-3,
            steps_per_decade: 20.0,
            max_increment: 0.05,
            min_step_ratio: 1e-6,
            continue_after_snap: true,
            newton: NewtonOptions::for_precision::<F>(),
            step_iterations: 6,
            stop: None,
        }
    }

    fn validate(&self) -> Result<(), TimeInputError> {
        let pos = |name: &'static str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(TimeInputError::NonPositive { name, value })
            }
        };
        pos("t_end", self.t_end)?;
        pos("first_step (Δt)", self.first_step)?;
        pos("steps_per_decade", self.steps_per_decade)?;
        if !(self.max_increment > 0.0) {
            // +∞ is allowed: no increment control (a fixed time grid)
            return Err(TimeInputError::NonPositive {
                name: "max_increment",
                value: self.max_increment,
            });
        }
        pos("min_step_ratio", self.min_step_ratio)?;
        pos("jump_increments", self.jump_increments as f64)?;
        Ok(())
    }

    /// The largest step the accuracy control allows at time t.
    fn dt_limit(&self, t: f64) -> f64 {
        let r = 10f64.powf(1.0 / self.steps_per_decade) - 1.0;
        (t * r).max(self.first_step)
    }
}

/// One converged (or, for the one-correction schemes, corrected) state of a time history.
#[derive(Debug, Clone)]
pub struct TimePoint<F: Float> {
    /// Time.
    pub t: f64,
    /// Load factor.
    pub lambda: f64,
    /// Displacements at the free dofs.
    pub u: Vec<F>,
    /// Newton iterations of the step (1 for the one-correction schemes).
    pub iterations: usize,
    /// Negative eigenvalues of the step's tangent (None where not symmetric).
    pub negative_eigenvalues: Option<usize>,
}

/// A detected loss of equilibrium under constant load.
#[derive(Debug, Clone, PartialEq)]
pub struct Snap {
    /// Time of the last equilibrium on the near branch.
    pub t: f64,
    /// Bracket: no near-branch equilibrium was found at t + dt_fail.
    pub dt_fail: f64,
    /// Index of the last near-branch point.
    pub before: usize,
    /// Index of the first far-branch point (None if the far branch was not found or not sought).
    pub after: Option<usize>,
}

/// A time history: every accepted point, the snaps, and the committed history at the end.
#[derive(Debug, Clone)]
pub struct TimeHistory<F: Float, H> {
    /// Accepted points in time order (the first is the unloaded state at t = 0).
    pub points: Vec<TimePoint<F>>,
    /// Snaps found (Newton scheme), or times at which the tangent lost definiteness (the
    /// one-correction schemes, with `dt_fail = 0`).
    pub snaps: Vec<Snap>,
    /// Committed history at the last point.
    pub history: H,
    /// Steps rejected and retried (Newton scheme).
    pub rejected: usize,
}

/// A time integration that stopped keeps everything it converged.
#[derive(Debug, thiserror::Error)]
#[error("time integration stopped at t = {} after {} points: {source}", converged.points.last().map_or(0.0, |p| p.t), converged.points.len())]
pub struct TimeError<F: Float, H: std::fmt::Debug, E: std::error::Error + 'static> {
    /// Everything accepted before the failure.
    pub converged: TimeHistory<F, H>,
    /// The failure.
    #[source]
    pub source: SolveError<E>,
}

/// Bad input to [`integrate`]: reported before anything runs.
#[derive(Debug, thiserror::Error)]
pub enum IntegrateError<F: Float, H: std::fmt::Debug, E: std::error::Error + 'static> {
    /// Invalid options.
    #[error(transparent)]
    Input(#[from] TimeInputError),
    /// A solve failed part-way.
    #[error(transparent)]
    Solve(Box<TimeError<F, H, E>>),
}

/// Integrate a history-dependent problem along the load history from the virgin state.
pub fn integrate<F: Float, S: Evolution<F>>(
    sys: &S,
    load: &LoadHistory,
    opts: &TimeOptions<'_, F>,
) -> Result<TimeHistory<F, S::History>, IntegrateError<F, S::History, S::Error>>
where
    S::History: std::fmt::Debug,
{
    opts.validate()?;
    let mut run = Run {
        sys,
        opts,
        lin: LinearSolver::new(),
        out: TimeHistory {
            points: vec![TimePoint {
                t: 0.0,
                lambda: load.points[0].1,
                u: vec![F::zero(); sys.n()],
                iterations: 0,
                negative_eigenvalues: None,
            }],
            snaps: Vec::new(),
            history: sys.initial_history(),
            rejected: 0,
        },
        u_prev: None,
    };
    match run.all(load) {
        Ok(()) => Ok(run.out),
        Err(source) => Err(IntegrateError::Solve(Box::new(TimeError {
            converged: run.out,
            source,
        }))),
    }
}

struct Run<'s, 'o, F: Float, S: Evolution<F>> {
    sys: &'s S,
    opts: &'o TimeOptions<'o, F>,
    lin: LinearSolver,
    out: TimeHistory<F, S::History>,
    /// The point before the last, with its time (for the extrapolating predictor).
    u_prev: Option<(f64, Vec<F>)>,
}

impl<F: Float, S: Evolution<F>> Run<'_, '_, F, S> {
    fn last(&self) -> &TimePoint<F> {
        self.out.points.last().expect("the initial point")
    }

    fn stopped(&self) -> bool {
        self.opts.stop.is_some_and(|f| f(self.last()))
    }

    fn all(&mut self, load: &LoadHistory) -> Result<(), SolveError<S::Error>> {
        let pts = load.points.clone();
        // segments between consecutive points, then the hold to t_end
        let mut segments: Vec<((f64, f64), (f64, f64))> =
            pts.windows(2).map(|w| (w[0], w[1])).collect();
        let last = *pts.last().expect("non-empty");
        if last.0 < self.opts.t_end {
            segments.push((last, (self.opts.t_end, last.1)));
        }
        for (a, b) in segments {
            if a.0 >= self.opts.t_end {
                break;
            }
            if b.0 == a.0 {
                self.jump(a.1, b.1)?;
            } else {
                self.segment(a, b)?;
            }
            if self.stopped() {
                break;
            }
        }
        Ok(())
    }

    /// An instantaneous load change from λa to λb at the current time, in Δt = 0 increments.
    fn jump(&mut self, la: f64, lb: f64) -> Result<(), SolveError<S::Error>> {
        let n = self.opts.jump_increments;
        for k in 1..=n {
            let lambda = la + (lb - la) * k as f64 / n as f64;
            let t = self.last().t;
            match self.opts.scheme {
                Scheme::Newton => {
                    let (u, it, neg, hist) = self.newton_step(lambda, 0.0, None)?;
                    self.accept(t, lambda, u, it, neg, hist);
                }
                Scheme::Paper | Scheme::PaperFix => self.one_correction(t, lambda, 0.0)?,
            }
        }
        Ok(())
    }

    /// Time steps along one linear piece (ta, λa)–(tb, λb) of the load history (up to t_end).
    fn segment(
        &mut self,
        (ta, la): (f64, f64),
        (tb_piece, lb): (f64, f64),
    ) -> Result<(), SolveError<S::Error>> {
        let load_at = |t: f64| la + (lb - la) * (t - ta) / (tb_piece - ta);
        let tb = tb_piece.min(self.opts.t_end);
        let mut dt = self.opts.first_step.min(tb - ta);
        // no growth in the step right after a cut (near a snap, growth would alternate with cuts)
        let mut cut = false;
        while self.last().t < tb * (1.0 - 1e-14) {
            if self.stopped() {
                return Ok(());
            }
            let t0 = self.last().t;
            dt = dt.min(self.opts.dt_limit(t0)).min(tb - t0);
            let t1 = if tb - (t0 + dt) < 1e-12 * tb {
                tb
            } else {
                t0 + dt
            };
            let dt_step = t1 - t0;
            let lambda = load_at(t1);
            match self.opts.scheme {
                Scheme::Paper | Scheme::PaperFix => {
                    self.one_correction(t1, lambda, dt_step)?;
                    dt = self.opts.dt_limit(t1);
                }
                Scheme::Newton => {
                    match self.newton_step(lambda, dt_step, Some(self.opts.max_increment)) {
                        Ok((u, it, neg, hist)) => {
                            self.accept(t1, lambda, u, it, neg, hist);
                            // grow when easy
                            let grow = if it <= 3 && !cut { 2.0 } else { 1.0 };
                            dt = dt_step * grow;
                            cut = false;
                        }
                        Err(_)
                            if dt_step
                                > self.opts.min_step_ratio * t0.max(self.opts.first_step) =>
                        {
                            self.out.rejected += 1;
                            dt = dt_step * 0.5;
                            cut = true;
                        }
                        // a NaN that no step cut cured is the input's, not a snap
                        Err(e) if super::error::is_non_finite(&e) => return Err(e),
                        // no equilibrium at no load, or again at the time of the last snap
                        // (its far branch does not go on either), is no snap: the solve failed
                        // (the arc-length search for a far branch is scaled by the load and
                        // would search on without end)
                        Err(e)
                            if self.last().lambda == 0.0
                                || self.out.snaps.last().is_some_and(|s| s.t == t0) =>
                        {
                            return Err(e)
                        }
                        Err(e) => {
                            // no equilibrium on the near branch just after t0: a snap
                            let before = self.out.points.len() - 1;
                            self.out.snaps.push(Snap {
                                t: t0,
                                dt_fail: dt_step,
                                before,
                                after: None,
                            });
                            if !self.opts.continue_after_snap {
                                return Ok(());
                            }
                            let lambda0 = self.last().lambda;
                            let far = self.far_branch(lambda0).map_err(|_| e)?;
                            let (u, hist) = far;
                            let neg = None;
                            self.accept(t0, lambda0, u, 0, neg, hist);
                            let idx = self.out.points.len() - 1;
                            self.out.snaps.last_mut().expect("pushed").after = Some(idx);
                            self.u_prev = None;
                            dt = self.opts.first_step.max(t0 * 1e-4);
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn accept(
        &mut self,
        t: f64,
        lambda: f64,
        u: Vec<F>,
        iterations: usize,
        neg: Option<usize>,
        history: S::History,
    ) {
        let last = self.last();
        self.u_prev = Some((last.t, last.u.clone()));
        self.out.points.push(TimePoint {
            t,
            lambda,
            u,
            iterations,
            negative_eigenvalues: neg,
        });
        self.out.history = history;
    }

    /// Full Newton for the step to (t + dt, λ) from the committed state; the new history on
    /// success. Rejects increments above `max_increment`·|u| and unstable equilibria.
    #[allow(clippy::type_complexity)]
    fn newton_step(
        &mut self,
        lambda: f64,
        dt: f64,
        max_increment: Option<f64>,
    ) -> Result<(Vec<F>, usize, Option<usize>, S::History), SolveError<S::Error>> {
        let last = self.last().clone();
        let step = StepProblem {
            system: self.sys,
            history: &self.out.history,
            dt: F::of(dt),
        };
        // predictor: linear extrapolation in time of the last two points
        let guess = match &self.u_prev {
            Some((tp, up)) if dt > 0.0 && last.t > *tp => {
                let s = dt / (last.t - *tp);
                last.u
                    .iter()
                    .zip(up)
                    .map(|(a, b)| *a + (*a - *b) * F::of(s))
                    .collect()
            }
            _ => last.u.clone(),
        };
        let lam = F::of(lambda);
        let mut nopts = self.opts.newton;
        // the cap applies to creep steps from a loaded state; a first step from the unloaded
        // state (a flat membrane: singular K, damped start) keeps the full iteration limit
        let loaded = last.u.iter().any(|v| *v != F::zero());
        if dt > 0.0 && loaded {
            nopts.max_iterations = nopts.max_iterations.min(self.opts.step_iterations);
        }
        let rep = newton(&step, &mut self.lin, guess, lam, &nopts)?;
        let neg = inertia(&mut self.lin, &rep.evaluation).map(|i| i.negative);
        if let Some(limit) = max_increment {
            let du: Vec<F> = rep.u.iter().zip(&last.u).map(|(a, b)| *a - *b).collect();
            let (dn, un) = (norm(&du).as_f64(), norm(&last.u).as_f64());
            if dn > limit * un.max(f64::MIN_POSITIVE) {
                return Err(SolveError::Input("step increment above the accuracy limit"));
            }
            if neg.is_some_and(|n| n > 0) {
                return Err(SolveError::Input(
                    "step converged to an unstable equilibrium",
                ));
            }
        }
        let hist = self
            .sys
            .advance(&rep.u, lam, &self.out.history, F::of(dt))
            .map_err(SolveError::Model)?;
        Ok((rep.u, rep.iterations, neg, hist))
    }

    /// One correction of the paper's schemes for the step to (t1, λ) of length dt.
    fn one_correction(
        &mut self,
        t1: f64,
        lambda: f64,
        dt: f64,
    ) -> Result<(), SolveError<S::Error>> {
        let last = self.last().clone();
        let (un, neg, hist) = if self.opts.scheme == Scheme::PaperFix && dt > 0.0 {
            // the creep step: its load vector is the creep pseudo-load and the load increment
            // only, R(uₙ, λₙ₊₁; Hₙ, Δt) − R(uₙ, λₙ; Hₙ, 0), not the previous out-of-balance
            let lam_prev = F::of(last.lambda);
            let ev0 = self
                .sys
                .evaluate_step(&last.u, lam_prev, &self.out.history, F::zero())
                .map_err(SolveError::Model)?;
            let (uc, neg) = self.correct_with(
                &last.u,
                lambda,
                &self.out.history.clone(),
                dt,
                Some(&ev0.residual),
            )?;
            let hc = self
                .sys
                .advance(&uc, F::of(lambda), &self.out.history, F::of(dt))
                .map_err(SolveError::Model)?;
            // then the whole out-of-balance force, applied instantaneously (elastically)
            let (un, _) = self.correct(&uc, lambda, &hc, 0.0)?;
            let hist = self
                .sys
                .advance(&un, F::of(lambda), &hc, F::zero())
                .map_err(SolveError::Model)?;
            (un, neg, hist)
        } else {
            let (un, neg) = self.correct(&last.u, lambda, &self.out.history.clone(), dt)?;
            let hist = self
                .sys
                .advance(&un, F::of(lambda), &self.out.history, F::of(dt))
                .map_err(SolveError::Model)?;
            (un, neg, hist)
        };
        if let Some(n) = neg {
            let prev = last.negative_eigenvalues.unwrap_or(0);
            if n > 0 && prev == 0 && self.out.points.len() > 1 {
                self.out.snaps.push(Snap {
                    t: last.t,
                    dt_fail: 0.0,
                    before: self.out.points.len() - 1,
                    after: Some(self.out.points.len()),
                });
            }
        }
        self.accept(t1, lambda, un, 1, neg, hist);
        Ok(())
    }

    /// u + Δu with K(u; H, Δt) Δu = −R(u, λ; H, Δt), and the tangent's negative eigenvalues.
    fn correct(
        &mut self,
        u: &[F],
        lambda: f64,
        history: &S::History,
        dt: f64,
    ) -> Result<(Vec<F>, Option<usize>), SolveError<S::Error>> {
        self.correct_with(u, lambda, history, dt, None)
    }

    /// As [`Self::correct`], with `offset` subtracted from the residual (the out-of-balance force
    /// that the paper's fix applies separately).
    fn correct_with(
        &mut self,
        u: &[F],
        lambda: f64,
        history: &S::History,
        dt: f64,
        offset: Option<&[F]>,
    ) -> Result<(Vec<F>, Option<usize>), SolveError<S::Error>> {
        let ev = self
            .sys
            .evaluate_step(u, F::of(lambda), history, F::of(dt))
            .map_err(SolveError::Model)?;
        super::error::check_finite(&ev, F::of(lambda))?;
        let f = self.lin.factor_tangent(&ev)?;
        let neg = f.inertia.map(|i| ev.negative_eigenvalues(i.negative));
        let minus_r: Vec<F> = match offset {
            Some(r0) => ev.residual.iter().zip(r0).map(|(x, y)| *y - *x).collect(),
            None => ev.residual.iter().map(|x| -*x).collect(),
        };
        let du = f.solve(&minus_r)?;
        let next: Vec<F> = u.iter().zip(&du).map(|(a, b)| *a + *b).collect();
        if !next.iter().all(|v| v.is_finite()) {
            return Err(SolveError::Diverged {
                iteration: 0,
                lambda,
                history: vec![norm(&ev.residual).as_f64()],
            });
        }
        Ok((next, neg))
    }

    /// The far-branch equilibrium at the held load λ₀ after a snap: arc length in λ at frozen
    /// history with the instantaneous response (Δt = 0), from the last near-branch state through
    /// the limit point and the minimum until λ is back above λ₀, then Newton at λ₀; the history
    /// is advanced over the (instantaneous) snap.
    fn far_branch(&mut self, lambda0: f64) -> Result<(Vec<F>, S::History), SolveError<S::Error>> {
        let last = self.last().clone();
        let frozen = StepProblem {
            system: self.sys,
            history: &self.out.history,
            dt: F::zero(),
        };
        let l0 = F::of(lambda0);
        let unorm = norm(&last.u);
        let psi = if unorm > F::zero() {
            unorm / l0.abs()
        } else {
            F::one()
        };
        let ds0 = (unorm * unorm + psi * psi * l0 * l0).sqrt() * F::of(0.02);
        let below = Cell::new(false);
        let stop = |s: &Step<F>| {
            let l = s.lambda.as_f64();
            if l < lambda0 {
                below.set(true);
            }
            below.get() && l >= lambda0
        };
        let mut opts = ArcLengthOptions::new(l0, F::of(lambda0 * 10.0 + 1.0), &stop);
        opts.newton = self.opts.newton;
        opts.max_steps = 2000;
        let path =
            arc_length_from(&frozen, last.u.clone(), l0, psi, ds0, &opts).map_err(|e| e.source)?;
        if !below.get() {
            return Err(SolveError::Input("no far branch found at the held load"));
        }
        let from = path.steps.last().expect("non-empty").u.clone();
        let rep = newton(&frozen, &mut self.lin, from, l0, &self.opts.newton)?;
        let hist = self
            .sys
            .advance(&rep.u, l0, &self.out.history, F::zero())
            .map_err(SolveError::Model)?;
        Ok((rep.u, hist))
    }
}
