//! The harness: [`Check`] (what to verify), [`Report`] (what was found). See the module doc of
//! [`crate::verify`] for the equations.
use super::fd::fd_jacobian;
use super::states::{rng, States};
use nalgebra::{DMatrix, SMatrix, SVector};
use num_dual::{Dual2SVec, DualSVec};
use std::fmt;
use std::rc::Rc;

/// Thresholds and sampling of a [`Check`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Number of deformed states (default 20; a [`States::List`] uses its own length).
    pub states: usize,
    /// Seed of the generator (default 2024).
    pub seed: u64,
    /// Largest relative difference allowed between a candidate and AD (default 1e-10).
    pub tol: f64,
    /// Largest relative difference allowed against central finite differences (default 1e-6).
    pub fd_tol: f64,
    /// Finite-difference step, relative: h = `fd_step`·max(1, ‖x‖∞) (default 1e-6); the error
    /// estimate uses h and 2h.
    pub fd_step: f64,
    /// Samples drawn per accepted state before giving up (default 50).
    pub max_tries: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            states: 20,
            seed: 2024,
            tol: 1e-10,
            fd_tol: 1e-6,
            fd_step: 1e-6,
            max_tries: 50,
        }
    }
}

/// What the reference tangent is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Conservative: residual ∇Π, tangent ∇²Π (the AD Hessian).
    Energy,
    /// Residual R(x) (follower load, a step of a history-dependent law); tangent ∂R/∂x.
    Residual,
}

type Eval<'a, const M: usize, const N: usize> =
    Box<dyn Fn(&SVector<f64, N>) -> (SVector<f64, M>, SMatrix<f64, M, N>) + 'a>;
type CandEval<'a, const M: usize, const N: usize> =
    Box<dyn Fn(&SVector<f64, N>) -> (Option<SVector<f64, M>>, SMatrix<f64, M, N>) + 'a>;

type VecFn<'a, const M: usize, const N: usize> =
    Box<dyn Fn(&SVector<f64, N>) -> SVector<f64, M> + 'a>;
type ScalarFn<'a, const N: usize> = Box<dyn Fn(&SVector<f64, N>) -> f64 + 'a>;
type Predicate<'a, const N: usize> = Box<dyn Fn(&SVector<f64, N>) -> bool + 'a>;

/// A hand-derived (or otherwise independent) residual and tangent to check.
pub struct Candidate<'a, const M: usize, const N: usize> {
    name: String,
    eval: CandEval<'a, M, N>,
}

/// A verification problem: the reference (energy or residual, written once over the scalar and
/// differentiated by AD), the candidates, the states, the options. Build it, then [`Check::run`].
pub struct Check<'a, const M: usize, const N: usize> {
    name: String,
    kind: Kind,
    /// AD residual and tangent.
    reference: Eval<'a, M, N>,
    /// The reference residual in f64, differentiated by FD.
    residual_f64: VecFn<'a, M, N>,
    /// The energy in f64 (energies only), whose FD gradient checks the AD residual.
    energy_f64: Option<ScalarFn<'a, N>>,
    candidates: Vec<Candidate<'a, M, N>>,
    energy_candidates: Vec<(String, ScalarFn<'a, N>)>,
    states: Option<States<'a, N>>,
    accept: Option<Predicate<'a, N>>,
    /// Called with the state index before anything is evaluated at that state (the parameters
    /// of a [`super::Parametric`] check: committed history, Δt, configuration).
    pub(super) prepare: Option<Box<dyn Fn(usize) + 'a>>,
    options: Options,
}

impl<'a, const N: usize> Check<'a, N, N> {
    /// A conservative element: Π(x) written over `Dual2SVec<f64, N>` (call your generic energy
    /// from the closure). Reference residual r = ∇Π and tangent K = ∇²Π by second-order forward
    /// AD; FD differentiates the AD residual for K and the energy for r.
    pub fn energy(
        energy: impl Fn(SVector<Dual2SVec<f64, N>, N>) -> Dual2SVec<f64, N> + 'a,
    ) -> Self {
        let e = Rc::new(energy);
        let (e1, e2) = (e.clone(), e.clone());
        let reference: Eval<'a, N, N> = Box::new(move |x| {
            let (_, g, h) = num_dual::hessian(|x| e(x), x);
            (g, h)
        });
        let residual_f64 = Box::new(move |x: &SVector<f64, N>| num_dual::hessian(|x| e1(x), x).1);
        let energy_f64 = Box::new(move |x: &SVector<f64, N>| e2(x.map(Dual2SVec::from)).re);
        Self::new(Kind::Energy, reference, residual_f64, Some(energy_f64))
    }
}

impl<'a, const M: usize, const N: usize> Check<'a, M, N> {
    /// A residual R(x) written over `DualSVec<f64, N>`: a non-conservative load, or one step of a
    /// history-dependent update with the committed state captured by the closure (the tangent is
    /// then the consistent tangent of the step). Reference tangent K = ∂R/∂x by forward AD.
    pub fn residual(
        residual: impl Fn(SVector<DualSVec<f64, N>, N>) -> SVector<DualSVec<f64, N>, M> + 'a,
    ) -> Self {
        let r = Rc::new(residual);
        let r1 = r.clone();
        let reference: Eval<'a, M, N> = Box::new(move |x| num_dual::jacobian(|x| r(x), x));
        let residual_f64 =
            Box::new(move |x: &SVector<f64, N>| r1(x.map(DualSVec::from)).map(|v| v.re));
        Self::new(Kind::Residual, reference, residual_f64, None)
    }

    fn new(
        kind: Kind,
        reference: Eval<'a, M, N>,
        residual_f64: VecFn<'a, M, N>,
        energy_f64: Option<ScalarFn<'a, N>>,
    ) -> Self {
        Self {
            name: String::from("element"),
            kind,
            reference,
            residual_f64,
            energy_f64,
            candidates: Vec::new(),
            energy_candidates: Vec::new(),
            states: None,
            accept: None,
            prepare: None,
            options: Options::default(),
        }
    }

    /// A name for the printed report.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The hand-derived residual and tangent, as two plain f64 functions (candidate "hand").
    pub fn hand(
        self,
        residual: impl Fn(&SVector<f64, N>) -> SVector<f64, M> + 'a,
        tangent: impl Fn(&SVector<f64, N>) -> SMatrix<f64, M, N> + 'a,
    ) -> Self {
        self.candidate("hand", move |x| (residual(x), tangent(x)))
    }

    /// The hand-derived tangent only (candidate "hand").
    pub fn hand_tangent(
        self,
        tangent: impl Fn(&SVector<f64, N>) -> SMatrix<f64, M, N> + 'a,
    ) -> Self {
        self.candidate_tangent("hand", tangent)
    }

    /// A named candidate returning residual and tangent together (a kernel that computes both in
    /// one pass). Any number of candidates may be checked in one run.
    pub fn candidate(
        mut self,
        name: impl Into<String>,
        eval: impl Fn(&SVector<f64, N>) -> (SVector<f64, M>, SMatrix<f64, M, N>) + 'a,
    ) -> Self {
        self.candidates.push(Candidate {
            name: name.into(),
            eval: Box::new(move |x| {
                let (r, k) = eval(x);
                (Some(r), k)
            }),
        });
        self
    }

    /// A named candidate tangent without a residual.
    pub fn candidate_tangent(
        mut self,
        name: impl Into<String>,
        tangent: impl Fn(&SVector<f64, N>) -> SMatrix<f64, M, N> + 'a,
    ) -> Self {
        self.candidates.push(Candidate {
            name: name.into(),
            eval: Box::new(move |x| (None, tangent(x))),
        });
        self
    }

    /// A hand-written energy value to compare with Π (energies only): |Π_c − Π| / max(|Π_c|, |Π|).
    pub fn candidate_energy(
        mut self,
        name: impl Into<String>,
        energy: impl Fn(&SVector<f64, N>) -> f64 + 'a,
    ) -> Self {
        assert!(
            self.kind == Kind::Energy,
            "Check::candidate_energy: the reference is a residual, not an energy"
        );
        self.energy_candidates.push((name.into(), Box::new(energy)));
        self
    }

    /// How to sample the deformed states (required).
    pub fn states(mut self, states: States<'a, N>) -> Self {
        self.states = Some(states);
        self
    }

    /// Reject sampled states the kernel cannot evaluate (inverted, outside its domain).
    pub fn accept(mut self, accept: impl Fn(&SVector<f64, N>) -> bool + 'a) -> Self {
        self.accept = Some(Box::new(accept));
        self
    }

    /// All options at once.
    pub fn options(mut self, options: Options) -> Self {
        self.options = options;
        self
    }

    /// Number of states.
    pub fn count(mut self, states: usize) -> Self {
        self.options.states = states;
        self
    }

    /// Seed of the state generator.
    pub fn seed(mut self, seed: u64) -> Self {
        self.options.seed = seed;
        self
    }

    /// Thresholds: candidate vs AD, and anything vs FD.
    pub fn tolerances(mut self, tol: f64, fd_tol: f64) -> Self {
        self.options.tol = tol;
        self.options.fd_tol = fd_tol;
        self
    }

    /// Relative finite-difference step.
    pub fn fd_step(mut self, h: f64) -> Self {
        self.options.fd_step = h;
        self
    }

    /// The options as set so far.
    pub(super) fn options_ref(&self) -> Options {
        self.options
    }

    fn sample(&mut self) -> Vec<SVector<f64, N>> {
        let o = self.options;
        let states = self.states.as_mut().expect(
            "Check::run: no states; call .states(States::positions(..)) or another sampler",
        );
        if let States::List(v) = states {
            return v.clone();
        }
        let mut g = rng(o.seed);
        let mut out = Vec::with_capacity(o.states);
        let mut tries = 0;
        while out.len() < o.states {
            let x = states.sample(&mut g, out.len());
            tries += 1;
            if self.accept.as_ref().is_none_or(|a| a(&x)) && x.iter().all(|v| v.is_finite()) {
                out.push(x);
            } else {
                assert!(
                    tries < o.max_tries * o.states.max(1),
                    "Check::run: the accept predicate rejected {tries} samples in a row"
                );
            }
        }
        out
    }

    /// Sample the states, evaluate AD, FD and every candidate on each, and compare.
    pub fn run(mut self) -> Report {
        let xs = self.sample();
        let o = self.options;
        let mut ad_fd = Acc::new("tangent  AD vs FD", o.fd_tol, M, N);
        let mut ad_fd_res = self
            .energy_f64
            .as_ref()
            .map(|_| Acc::new("residual AD vs FD", o.fd_tol, M, 1));
        let mut cands: Vec<[Acc; 3]> = self
            .candidates
            .iter()
            .map(|c| {
                [
                    Acc::new(&format!("residual {} vs AD", c.name), o.tol, M, 1),
                    Acc::new(&format!("tangent  {} vs AD", c.name), o.tol, M, N),
                    Acc::new(&format!("tangent  {} vs FD", c.name), o.fd_tol, M, N),
                ]
            })
            .collect();
        let mut energies: Vec<Acc> = self
            .energy_candidates
            .iter()
            .map(|(name, _)| Acc::new(&format!("energy   {name} vs Π"), o.tol, 1, 1))
            .collect();
        let mut has_res = vec![false; self.candidates.len()];
        let (mut fd_error, mut ad_asym) = (0.0f64, 0.0f64);
        for (s, x) in xs.iter().enumerate() {
            if let Some(prepare) = self.prepare.as_ref() {
                prepare(s);
            }
            let (r_ad, k_ad) = (self.reference)(x);
            let h = o.fd_step * x.amax().max(1.0);
            let k_h = fd_jacobian(|y| (self.residual_f64)(y), x, h);
            let k_2h = fd_jacobian(|y| (self.residual_f64)(y), x, 2.0 * h);
            let err = rel(&k_h, &k_2h, k_ad.amax());
            fd_error = fd_error.max(err);
            if M == N {
                let asym = (0..M)
                    .flat_map(|i| (0..N).map(move |j| (i, j)))
                    .map(|(i, j)| (k_ad[(i, j)] - k_ad[(j, i)]).abs())
                    .fold(0.0f64, f64::max);
                ad_asym = ad_asym.max(asym / k_ad.amax().max(1e-300));
            }
            ad_fd.add(s, x.as_slice(), &k_ad, &k_h, Some(err));
            if let (Some(e), Some(acc)) = (self.energy_f64.as_ref(), ad_fd_res.as_mut()) {
                let g_h = super::fd::fd_gradient(|y| e(y), x, h);
                let g_2h = super::fd::fd_gradient(|y| e(y), x, 2.0 * h);
                let err = rel(&g_h, &g_2h, r_ad.amax());
                // the gradient is M = N long here; compare as column vectors
                let r = SMatrix::<f64, M, 1>::from_fn(|i, _| r_ad[i]);
                let gh = SMatrix::<f64, M, 1>::from_fn(|i, _| g_h[i]);
                acc.add(s, x.as_slice(), &r, &gh, Some(err));
            }
            if let Some(e) = self.energy_f64.as_ref() {
                let pi = SMatrix::<f64, 1, 1>::new(e(x));
                for ((_, ec), acc) in self.energy_candidates.iter().zip(energies.iter_mut()) {
                    acc.add(
                        s,
                        x.as_slice(),
                        &SMatrix::<f64, 1, 1>::new(ec(x)),
                        &pi,
                        None,
                    );
                }
            }
            for (c, (cand, acc)) in self.candidates.iter().zip(cands.iter_mut()).enumerate() {
                let (r_c, k_c) = (cand.eval)(x);
                if let Some(r_c) = r_c {
                    has_res[c] = true;
                    acc[0].add(s, x.as_slice(), &r_c, &r_ad, None);
                }
                acc[1].add(s, x.as_slice(), &k_c, &k_ad, None);
                acc[2].add(s, x.as_slice(), &k_c, &k_h, Some(err));
            }
        }
        Report {
            name: self.name,
            kind: self.kind,
            rows: M,
            cols: N,
            states: xs.len(),
            sampled: xs.iter().map(|x| x.as_slice().to_vec()).collect(),
            options: o,
            fd_error,
            ad_asymmetry: (M == N).then_some(ad_asym),
            residual_ad_vs_fd: ad_fd_res.map(Acc::finish),
            energies: energies.into_iter().map(Acc::finish).collect(),
            tangent_ad_vs_fd: ad_fd.finish(),
            candidates: self
                .candidates
                .iter()
                .zip(cands)
                .zip(has_res)
                .map(|((c, [r, k, kf]), has)| CandidateReport {
                    name: c.name.clone(),
                    residual_vs_ad: has.then(|| r.finish()),
                    tangent_vs_ad: k.finish(),
                    tangent_vs_fd: kf.finish(),
                })
                .collect(),
        }
    }
}

/// max|a − b| / max(max|a|, max|b|, floor); non-finite differences count as infinite.
fn rel<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    floor: f64,
) -> f64 {
    let scale = a.amax().max(b.amax()).max(floor).max(1e-300);
    let d = (a - b).iter().fold(0.0f64, |m, v| {
        if v.is_finite() {
            m.max(v.abs())
        } else {
            f64::INFINITY
        }
    });
    d / scale
}

/// Running maxima of one comparison.
struct Acc {
    what: String,
    tol: f64,
    max_rel: f64,
    sym: f64,
    antisym: f64,
    square: bool,
    worst: Worst,
    worst_x: Vec<f64>,
    fd_error: Option<f64>,
    fd_error_at_worst: Option<f64>,
    entry: DMatrix<f64>,
}

impl Acc {
    fn new(what: &str, tol: f64, rows: usize, cols: usize) -> Self {
        Self {
            what: what.to_string(),
            tol,
            max_rel: 0.0,
            sym: 0.0,
            antisym: 0.0,
            square: rows == cols && cols > 1,
            worst: Worst {
                state: 0,
                row: 0,
                col: 0,
                candidate: 0.0,
                reference: 0.0,
            },
            worst_x: Vec::new(),
            fd_error: None,
            fd_error_at_worst: None,
            entry: DMatrix::zeros(rows, cols),
        }
    }

    /// Compare candidate `a` with reference `b` at state s.
    fn add<const R: usize, const C: usize>(
        &mut self,
        s: usize,
        x: &[f64],
        a: &SMatrix<f64, R, C>,
        b: &SMatrix<f64, R, C>,
        fd_err: Option<f64>,
    ) {
        let scale = a.amax().max(b.amax()).max(1e-300);
        let finite = |v: f64| {
            if v.is_finite() {
                v.abs()
            } else {
                f64::INFINITY
            }
        };
        let mut state_max = -1.0f64;
        let mut at = (0, 0);
        for i in 0..R {
            for j in 0..C {
                let d = finite(a[(i, j)] - b[(i, j)]) / scale;
                self.entry[(i, j)] = self.entry[(i, j)].max(d);
                if d > state_max {
                    state_max = d;
                    at = (i, j);
                }
            }
        }
        if let Some(e) = fd_err {
            self.fd_error = Some(self.fd_error.unwrap_or(0.0).max(e));
        }
        if self.square {
            let (mut sy, mut sk) = (0.0f64, 0.0f64);
            for i in 0..R {
                for j in 0..C {
                    let (ai, bi) = (a[(j, i)], b[(j, i)]);
                    let ds = finite(0.5 * ((a[(i, j)] + ai) - (b[(i, j)] + bi))) / scale;
                    let dk = finite(0.5 * ((a[(i, j)] - ai) - (b[(i, j)] - bi))) / scale;
                    sy = sy.max(ds);
                    sk = sk.max(dk);
                }
            }
            self.sym = self.sym.max(sy);
            self.antisym = self.antisym.max(sk);
        }
        if state_max > self.max_rel || self.worst_x.is_empty() {
            self.max_rel = state_max.max(0.0);
            self.worst = Worst {
                state: s,
                row: at.0,
                col: at.1,
                candidate: a[at],
                reference: b[at],
            };
            self.worst_x = x.to_vec();
            self.fd_error_at_worst = fd_err;
        }
    }

    fn finish(self) -> Comparison {
        Comparison {
            what: self.what,
            tol: self.tol,
            max_rel: self.max_rel,
            sym_rel: self.square.then_some(self.sym),
            antisym_rel: self.square.then_some(self.antisym),
            worst: self.worst,
            worst_state: self.worst_x,
            fd_error: self.fd_error,
            fd_error_at_worst: self.fd_error_at_worst,
            entry_rel: self.entry,
        }
    }
}

/// Where the largest difference of a comparison occurred.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Worst {
    /// Index of the state (0-based, in sampling order).
    pub state: usize,
    /// Row i of the entry (for a residual: the dof).
    pub row: usize,
    /// Column j of the entry (0 for a residual).
    pub col: usize,
    /// The candidate's value there.
    pub candidate: f64,
    /// The reference's (AD or FD) value there.
    pub reference: f64,
}

/// How to read a comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Within the threshold.
    Agree,
    /// Beyond the threshold, and (against FD) more than 10× the FD error estimate at that state.
    Disagree,
    /// Beyond the threshold against FD, but the FD error estimate is of the same size: FD cannot
    /// tell (change the step; the AD leg decides).
    Inconclusive,
}

/// One comparison (candidate vs reference) over all the states.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// What was compared, e.g. "tangent  hand vs AD".
    pub what: String,
    /// The threshold used.
    pub tol: f64,
    /// max over states of max_ij |A_ij − B_ij| / max(‖A‖max, ‖B‖max).
    pub max_rel: f64,
    /// The same for the symmetric parts ½(A + Aᵀ), ½(B + Bᵀ) (square tangents).
    pub sym_rel: Option<f64>,
    /// The same for the antisymmetric parts ½(A − Aᵀ), ½(B − Bᵀ) (square tangents).
    pub antisym_rel: Option<f64>,
    /// The worst entry and state.
    pub worst: Worst,
    /// The state x where the worst entry occurred.
    pub worst_state: Vec<f64>,
    /// Against FD: the largest FD error estimate over the states.
    pub fd_error: Option<f64>,
    /// Against FD: the FD error estimate at the worst state.
    pub fd_error_at_worst: Option<f64>,
    /// Per entry: max over states of |A_ij − B_ij| / scale.
    pub entry_rel: DMatrix<f64>,
}

impl Comparison {
    /// max_rel ≤ tol.
    pub fn passed(&self) -> bool {
        self.max_rel <= self.tol
    }

    /// Agree, disagree, or (against FD) inconclusive because of FD noise.
    pub fn verdict(&self) -> Verdict {
        if self.passed() {
            Verdict::Agree
        } else if self
            .fd_error_at_worst
            .is_some_and(|e| self.max_rel <= 10.0 * e)
        {
            Verdict::Inconclusive
        } else {
            Verdict::Disagree
        }
    }

    /// The entries (i, j) whose relative difference exceeds the threshold in some state.
    pub fn flagged(&self) -> Vec<(usize, usize)> {
        let mut v = Vec::new();
        for i in 0..self.entry_rel.nrows() {
            for j in 0..self.entry_rel.ncols() {
                let e = self.entry_rel[(i, j)];
                if e > self.tol || e.is_nan() {
                    v.push((i, j));
                }
            }
        }
        v
    }
}

/// The results of one candidate.
#[derive(Debug, Clone)]
pub struct CandidateReport {
    /// The candidate's name ("hand" by default).
    pub name: String,
    /// Its residual against the AD residual (when it gave one).
    pub residual_vs_ad: Option<Comparison>,
    /// Its tangent against the AD tangent.
    pub tangent_vs_ad: Comparison,
    /// Its tangent against central finite differences of the reference residual.
    pub tangent_vs_fd: Comparison,
}

impl CandidateReport {
    /// Every comparison of this candidate passed.
    pub fn passed(&self) -> bool {
        self.comparisons().iter().all(|c| c.passed())
    }

    /// The comparisons of this candidate.
    pub fn comparisons(&self) -> Vec<&Comparison> {
        let mut v: Vec<&Comparison> = self.residual_vs_ad.iter().collect();
        v.push(&self.tangent_vs_ad);
        v.push(&self.tangent_vs_fd);
        v
    }
}

/// What a [`Check`] found. `Display` prints the table; the fields are for assertions.
#[derive(Debug, Clone)]
pub struct Report {
    /// Name given with [`Check::name`].
    pub name: String,
    /// Energy (tangent = Hessian) or residual (tangent = Jacobian).
    pub kind: Kind,
    /// Tangent rows M.
    pub rows: usize,
    /// Tangent columns N.
    pub cols: usize,
    /// Number of states.
    pub states: usize,
    /// The states themselves, in sampling order (the `state` of a [`Worst`] indexes them).
    pub sampled: Vec<Vec<f64>>,
    /// The options used.
    pub options: Options,
    /// Largest FD error estimate ε_FD = max|K^h − K^{2h}| / max|K| over the states.
    pub fd_error: f64,
    /// Largest max|K − Kᵀ| / max|K| of the AD tangent (square tangents): ~0 for an energy,
    /// O(1) for a follower load.
    pub ad_asymmetry: Option<f64>,
    /// Energies: the AD residual ∇Π against central differences of Π.
    pub residual_ad_vs_fd: Option<Comparison>,
    /// The AD tangent against central differences of the reference residual.
    pub tangent_ad_vs_fd: Comparison,
    /// Hand-written energies against Π (see [`Check::candidate_energy`]).
    pub energies: Vec<Comparison>,
    /// One entry per candidate, in the order given.
    pub candidates: Vec<CandidateReport>,
}

impl Report {
    /// Every comparison passed (AD vs FD and every candidate).
    pub fn passed(&self) -> bool {
        self.tangent_ad_vs_fd.passed()
            && self.residual_ad_vs_fd.as_ref().is_none_or(|c| c.passed())
            && self.candidates.iter().all(|c| c.passed())
            && self.energies.iter().all(|c| c.passed())
    }

    /// The candidate of that name.
    pub fn candidate(&self, name: &str) -> Option<&CandidateReport> {
        self.candidates.iter().find(|c| c.name == name)
    }

    /// Panic with the printed report unless every comparison passed.
    pub fn assert_passed(&self) {
        assert!(self.passed(), "verification failed:\n{self}");
    }

    fn comparisons(&self) -> Vec<&Comparison> {
        let mut v: Vec<&Comparison> = self.residual_ad_vs_fd.iter().collect();
        v.push(&self.tangent_ad_vs_fd);
        v.extend(self.energies.iter());
        for c in &self.candidates {
            v.extend(c.comparisons());
        }
        v
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |v| format!("{v:.2e}"))
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self.kind {
            Kind::Energy => "energy; tangent = Hessian",
            Kind::Residual => "residual; tangent = Jacobian",
        };
        writeln!(
            f,
            "verify {} ({kind}, {}×{}): {} states, seed {}, FD step {:.0e}·max(1,|x|), FD error estimate {:.2e}{}",
            self.name,
            self.rows,
            self.cols,
            self.states,
            self.options.seed,
            self.options.fd_step,
            self.fd_error,
            self.ad_asymmetry
                .map_or(String::new(), |a| format!(", AD tangent asymmetry {a:.2e}")),
        )?;
        writeln!(
            f,
            "  {:<30} {:>9} {:>8} {:>9} {:>9} {:>9} {:>10} {:>5}  verdict",
            "comparison", "max rel", "tol", "sym", "antisym", "FD err", "worst i,j", "state"
        )?;
        for c in self.comparisons() {
            let verdict = match c.verdict() {
                Verdict::Agree => "ok",
                Verdict::Disagree => "DISAGREE",
                Verdict::Inconclusive => "inconclusive (FD noise)",
            };
            writeln!(
                f,
                "  {:<30} {:>9.2e} {:>8.0e} {:>9} {:>9} {:>9} {:>10} {:>5}  {verdict}",
                c.what,
                c.max_rel,
                c.tol,
                opt(c.sym_rel),
                opt(c.antisym_rel),
                opt(c.fd_error_at_worst),
                format!("{},{}", c.worst.row, c.worst.col),
                c.worst.state,
            )?;
        }
        for c in self.comparisons().into_iter().filter(|c| !c.passed()) {
            let flagged = c.flagged();
            let shown: Vec<String> = flagged
                .iter()
                .take(12)
                .map(|(i, j)| format!("({i},{j})"))
                .collect();
            writeln!(
                f,
                "  {}: worst entry ({},{}) = {:.6e}, reference {:.6e}, at state {} x = {:.4?}",
                c.what.trim(),
                c.worst.row,
                c.worst.col,
                c.worst.candidate,
                c.worst.reference,
                c.worst.state,
                c.worst_state
            )?;
            writeln!(
                f,
                "    {} entries beyond tol: {}{}",
                flagged.len(),
                shown.join(" "),
                if flagged.len() > 12 { " …" } else { "" }
            )?;
        }
        Ok(())
    }
}
