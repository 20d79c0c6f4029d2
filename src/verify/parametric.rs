//! Checks whose function depends on sampled parameters besides the dofs: the consistent tangent
//! of a history-dependent step (committed state and Δt), and a matrix that is a second
//! derivative in some variables at a sampled configuration (the consistent mass).
//!
//! # Equations
//! Each sample s is a pair (p_s, x_s) of parameters p (any type `P`: a committed state, a time
//! step, a configuration) and dofs x ∈ ℝᴺ, drawn by the user's sampler from the harness'
//! generator. At sample s every evaluation — AD, both finite-difference step sizes, every
//! candidate — sees the same p_s, so
//!
//! - [`Check::step`]: r(x) = R(x; p_s) and the reference tangent K = ∂R/∂x|_{p_s} (forward AD,
//!   `DualSVec<f64, N>`). For a history-dependent update σ_{n+1} = σ(e_{n+1}; state_n, Δt) with
//!   p = (state_n, Δt) this is the consistent (algorithmic) tangent ∂σ_{n+1}/∂e_{n+1} of the step,
//!   which a converged Newton iteration on the global equilibrium needs; the central difference
//!   (R(x + h e_j; p_s) − R(x − h e_j; p_s)) / 2h freezes the committed state exactly as the
//!   algorithm does (it is *not* the continuum tangent, and not a difference of two steps).
//! - [`Check::energy_at`]: Π(x; p_s), residual ∇ₓΠ and tangent ∇ₓ²Π (second-order AD). A matrix
//!   that is not itself a tangent of the equilibrium problem, such as the consistent mass
//!   M(u) = ∂²T/∂v² of the kinetic energy T(v; u) = ½ vᵀ M(u) v (Oden & Kubitza Eq. 19), is
//!   checked as that Hessian with the configuration u as the parameter and the velocities v as
//!   the dofs: M is constant in v, so its FD leg has no truncation error, only round-off.
//!
//! The numbers reported are those of [`Check`] (see [`crate::verify`]); the state index of a
//! worst entry also indexes the parameters [`Parametric::run_with_parameters`] returns, so the
//! failing (p_s, x_s) can be inspected or reproduced from the seed.
use super::harness::{Check, Options, Report};
use super::states::{rng, Rng};
use nalgebra::{SMatrix, SVector};
use num_dual::{Dual2SVec, DualSVec};
use std::cell::{Cell, RefCell};
use std::rc::Rc;

type PairSampler<'a, P, const N: usize> = Box<dyn FnMut(&mut Rng) -> (P, SVector<f64, N>) + 'a>;
type PairPredicate<'a, P, const N: usize> = Box<dyn Fn(&P, &SVector<f64, N>) -> bool + 'a>;

/// The sampled parameters and the index of the sample being evaluated, shared by the closures.
struct Context<P> {
    params: RefCell<Vec<P>>,
    at: Cell<usize>,
}

impl<P> Context<P> {
    fn with<R>(&self, f: impl FnOnce(&P) -> R) -> R {
        f(&self.params.borrow()[self.at.get()])
    }
}

/// A check over sampled (parameters, dofs) pairs; build it with [`Check::step`] or
/// [`Check::energy_at`], add candidates, then [`Parametric::run`].
pub struct Parametric<'a, P: 'a, const M: usize, const N: usize> {
    ctx: Rc<Context<P>>,
    sampler: PairSampler<'a, P, N>,
    accept: Option<PairPredicate<'a, P, N>>,
    check: Check<'a, M, N>,
}

impl<'a, const M: usize, const N: usize> Check<'a, M, N> {
    /// One step of a history-dependent update (or any residual with parameters): `sample` draws
    /// the parameters p (committed state, Δt, …) and the dofs x together (x may depend on p, e.g.
    /// a strain about the committed plastic strain); `residual` is R(x; p) written over
    /// `DualSVec<f64, N>`. Reference tangent ∂R/∂x at fixed p: the consistent tangent of the step.
    pub fn step<P: 'a>(
        sample: impl FnMut(&mut Rng) -> (P, SVector<f64, N>) + 'a,
        residual: impl Fn(&P, SVector<DualSVec<f64, N>, N>) -> SVector<DualSVec<f64, N>, M> + 'a,
    ) -> Parametric<'a, P, M, N> {
        let ctx = Rc::new(Context {
            params: RefCell::new(Vec::new()),
            at: Cell::new(0),
        });
        let c = ctx.clone();
        let check = Check::residual(move |x| c.with(|p| residual(p, x)));
        Parametric::new(ctx, Box::new(sample), check)
    }
}

impl<'a, const N: usize> Check<'a, N, N> {
    /// An energy with parameters, Π(x; p), written over `Dual2SVec<f64, N>`: tangent ∇ₓ²Π at the
    /// sampled p. The consistent mass is the Hessian of the kinetic energy in the velocities x at
    /// a sampled configuration p.
    pub fn energy_at<P: 'a>(
        sample: impl FnMut(&mut Rng) -> (P, SVector<f64, N>) + 'a,
        energy: impl Fn(&P, SVector<Dual2SVec<f64, N>, N>) -> Dual2SVec<f64, N> + 'a,
    ) -> Parametric<'a, P, N, N> {
        let ctx = Rc::new(Context {
            params: RefCell::new(Vec::new()),
            at: Cell::new(0),
        });
        let c = ctx.clone();
        let check = Check::energy(move |x| c.with(|p| energy(p, x)));
        Parametric::new(ctx, Box::new(sample), check)
    }
}

impl<'a, P: 'a, const M: usize, const N: usize> Parametric<'a, P, M, N> {
    fn new(ctx: Rc<Context<P>>, sampler: PairSampler<'a, P, N>, check: Check<'a, M, N>) -> Self {
        Self {
            ctx,
            sampler,
            accept: None,
            check,
        }
    }

    /// A name for the printed report.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.check = self.check.name(name);
        self
    }

    /// The hand-derived residual and tangent at the sample's parameters (candidate "hand").
    pub fn hand(
        self,
        residual: impl Fn(&P, &SVector<f64, N>) -> SVector<f64, M> + 'a,
        tangent: impl Fn(&P, &SVector<f64, N>) -> SMatrix<f64, M, N> + 'a,
    ) -> Self {
        self.candidate("hand", move |p, x| (residual(p, x), tangent(p, x)))
    }

    /// The hand-derived tangent only (candidate "hand").
    pub fn hand_tangent(
        self,
        tangent: impl Fn(&P, &SVector<f64, N>) -> SMatrix<f64, M, N> + 'a,
    ) -> Self {
        self.candidate_tangent("hand", tangent)
    }

    /// A named candidate returning residual and tangent together.
    pub fn candidate(
        mut self,
        name: impl Into<String>,
        eval: impl Fn(&P, &SVector<f64, N>) -> (SVector<f64, M>, SMatrix<f64, M, N>) + 'a,
    ) -> Self {
        let c = self.ctx.clone();
        self.check = self.check.candidate(name, move |x| c.with(|p| eval(p, x)));
        self
    }

    /// A named candidate tangent without a residual.
    pub fn candidate_tangent(
        mut self,
        name: impl Into<String>,
        tangent: impl Fn(&P, &SVector<f64, N>) -> SMatrix<f64, M, N> + 'a,
    ) -> Self {
        let c = self.ctx.clone();
        self.check = self
            .check
            .candidate_tangent(name, move |x| c.with(|p| tangent(p, x)));
        self
    }

    /// A hand-written energy Π_c(x; p) to compare with Π (parametric energies only; see
    /// [`Check::candidate_energy`]).
    pub fn candidate_energy(
        mut self,
        name: impl Into<String>,
        energy: impl Fn(&P, &SVector<f64, N>) -> f64 + 'a,
    ) -> Self {
        let c = self.ctx.clone();
        self.check = self
            .check
            .candidate_energy(name, move |x| c.with(|p| energy(p, x)));
        self
    }

    /// Reject sampled pairs the kernel cannot evaluate.
    pub fn accept(mut self, accept: impl Fn(&P, &SVector<f64, N>) -> bool + 'a) -> Self {
        self.accept = Some(Box::new(accept));
        self
    }

    /// All options at once.
    pub fn options(mut self, options: Options) -> Self {
        self.check = self.check.options(options);
        self
    }

    /// Number of samples.
    pub fn count(mut self, states: usize) -> Self {
        self.check = self.check.count(states);
        self
    }

    /// Seed of the generator.
    pub fn seed(mut self, seed: u64) -> Self {
        self.check = self.check.seed(seed);
        self
    }

    /// Thresholds: candidate vs AD, and anything vs FD.
    pub fn tolerances(mut self, tol: f64, fd_tol: f64) -> Self {
        self.check = self.check.tolerances(tol, fd_tol);
        self
    }

    /// Relative finite-difference step.
    pub fn fd_step(mut self, h: f64) -> Self {
        self.check = self.check.fd_step(h);
        self
    }

    /// Draw the samples (p_s, x_s), then run the check with every evaluation at sample s seeing
    /// p_s.
    pub fn run(self) -> Report {
        self.run_with_parameters().0
    }

    /// As [`Self::run`], also returning the sampled parameters (index = the report's state).
    pub fn run_with_parameters(mut self) -> (Report, Vec<P>) {
        let o = self.check.options_ref();
        let mut g = rng(o.seed);
        let (mut params, mut xs) = (Vec::with_capacity(o.states), Vec::with_capacity(o.states));
        let mut tries = 0;
        while xs.len() < o.states {
            let (p, x) = (self.sampler)(&mut g);
            tries += 1;
            let ok =
                x.iter().all(|v| v.is_finite()) && self.accept.as_ref().is_none_or(|a| a(&p, &x));
            if ok {
                params.push(p);
                xs.push(x);
            } else {
                assert!(
                    tries < o.max_tries * o.states.max(1),
                    "Parametric::run: the accept predicate rejected {tries} samples in a row"
                );
            }
        }
        *self.ctx.params.borrow_mut() = params;
        let at = self.ctx.clone();
        self.check.prepare = Some(Box::new(move |s| at.at.set(s)));
        let report = self.check.states(super::States::List(xs)).run();
        let params = std::mem::take(&mut *self.ctx.params.borrow_mut());
        (report, params)
    }
}
