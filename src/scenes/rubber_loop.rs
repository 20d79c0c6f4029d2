//! The loading–hold–unloading loop of the §6.5 natural-rubber disk (Oden & Kubitza Fig. 13) by
//! a Voigt (Kelvin–Voigt) membrane, §4.2 Eqs. (62)–(64), whose elastic part is the paper's Mooney
//! energy (Eq. 42, C₁ = 1.14, C₂ = 0.14 kg/cm²).
//!
//! The experiment: the clamped disk inflated in stages to a polar extension ratio of about 5,
//! held 45 minutes at the maximum pressure, deflated in stages until all pressure was removed; a
//! residual polar extension of about 1.25 remained, recovered within 24 hours. The paper models
//! none of it ("no attempt was made to predict the obvious viscoelastic character").
//!
//! Here: the disk of [`super::disk::Params::natural_rubber`] on axisymmetric frusta with
//! σ = σ_Mooney(e) + η D̂(ν) ė (Eq. 62 with B = η D̂; [`crate::material::Voigt`]), under a
//! follower pressure staged as the [`Schedule`] says (the paper gives no stage duration: every
//! stage is a short ramp and a hold, a few minutes in all). The one viscous constant, the
//! retardation time τ = η / E₀ with E₀ = 6(C₁ + C₂) the Mooney sheet's small-strain Young's
//! modulus, is fitted so that the pole stretch is the experiment's 1.25 at the instant the last
//! pressure is removed ([`fit`]); the 24 h at zero pressure that follow are then a prediction.
//!
//! The top pressure is not the elastic path's 74 mm of water at λ = 5: at large stretch the
//! Mooney disk is soft (dp/dλ ≈ 6.5 mm of water per unit λ at λ = 5, twenty times less than at
//! rest) while the viscous stress B ė = η D̂ λ λ̇ grows with λ, so the creep toward the elastic
//! state is slow there and 45 minutes at 74 mm end far below λ = 5. The fit therefore has two
//! unknowns, τ and the top pressure, and two targets: λ = 5 at the end of the hold and 1.25 at
//! the removal of the pressure.
//!
//! A Voigt solid creeps toward the elastic state at every held pressure and recovers completely
//! at zero pressure, so it can show both the loop and the full recovery. The loading and the
//! unloading branches lag the elastic path in opposite directions: the loop dissipates.
//!
//! **The recovery at zero pressure** is not a finite-element run: without pressure the membrane's
//! total stress vanishes (the elastic part balanced by the viscous one), a stress-free membrane
//! has no transverse stiffness, and Newton stalls on the nearly singular tangent (step cuts
//! without end for the fitted constants). With zero stress Eq. (62) reads σ_el(e) + B ė = 0 at
//! every point, and at the pole (equibiaxial, e = (E, E, 0)) it is the scalar law
//! [`pole_recovery_rate`], integrated from the finite-element stretch at the removal
//! ([`pole_recovery`]). Where the finite-element recovery does converge (the module's test) it
//! follows this law to the time discretization's accuracy.
use crate::exact::inflated_disk::inflated_disk;
use crate::material::{Mooney, Voigt};
use crate::model::{Dof, Problem};
use crate::scalar::Float;
use crate::scenes::disk::{self, axisym_problem, reference_pressure};
use crate::scenes::SceneError;
use crate::solve::{integrate, LoadHistory, Scheme, TimeOptions};

/// 1 mm of water = 0.1 g/cm² = 1e-4 kg/cm².
pub const KG_CM2_PER_MM_WATER: f64 = 1e-4;

/// The pressure schedule (times in s). Loading: `stages` equal pressure increments up to the
/// top pressure, each ramped over `ramp` and held to the end of its `stage`; the hold at the top;
/// unloading by the same stages down to zero; then zero pressure to the end of `recovery`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// Loading (and unloading) stages.
    pub stages: usize,
    /// Duration of one stage (ramp and hold), s.
    pub stage: f64,
    /// The pressure change of a stage takes this long, s.
    pub ramp: f64,
    /// Hold at the top pressure, s (the paper: 45 min).
    pub hold: f64,
    /// Zero pressure after the last unloading stage, s (the paper: recovered within 24 h).
    pub recovery: f64,
}

impl Schedule {
    /// Seven stages of 5 min (each a 30 s ramp and a 4.5 min hold) up and down, 45 min at the
    /// top, 24 h at zero.
    pub fn paper() -> Self {
        Self {
            stages: 7,
            stage: 300.0,
            ramp: 30.0,
            hold: 45.0 * 60.0,
            recovery: 24.0 * 3600.0,
        }
    }

    /// The end of loading (the last loading stage held), s.
    pub fn loaded(&self) -> f64 {
        self.stages as f64 * self.stage
    }
    /// The end of the hold at the top, s.
    pub fn held(&self) -> f64 {
        self.loaded() + self.hold
    }
    /// The instant the last pressure is removed (the end of the last unloading ramp), s.
    pub fn unloaded(&self) -> f64 {
        self.held() + (self.stages - 1) as f64 * self.stage + self.ramp
    }
    /// The end of the recovery, s.
    pub fn end(&self) -> f64 {
        self.unloaded() + self.recovery
    }

    /// The load history: the fraction of the top pressure against time (0 at t = 0: a Voigt
    /// solid is rigid at the instant of loading, so every change is a ramp).
    pub fn history(&self) -> Result<LoadHistory, SceneError> {
        let n = self.stages as f64;
        let mut pts = vec![(0.0, 0.0)];
        for k in 1..=self.stages {
            let t0 = (k - 1) as f64 * self.stage;
            let level = k as f64 / n;
            pts.push((t0 + self.ramp, level));
            pts.push((t0 + self.stage, level));
        }
        pts.push((self.held(), 1.0));
        for k in 1..=self.stages {
            let t0 = self.held() + (k - 1) as f64 * self.stage;
            let level = (self.stages - k) as f64 / n;
            pts.push((t0 + self.ramp, level));
            if k < self.stages {
                pts.push((t0 + self.stage, level));
            }
        }
        Ok(LoadHistory::new(pts)?)
    }

    /// The phase of the history at time t.
    pub fn phase(&self, t: f64) -> Phase {
        let eps = 1e-9 * self.end();
        if t <= self.loaded() + eps {
            Phase::Loading
        } else if t <= self.held() + eps {
            Phase::Hold
        } else if t <= self.unloaded() + eps {
            Phase::Unloading
        } else {
            Phase::Recovery
        }
    }
}

/// Where in the schedule a state is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Staged loading to the top pressure.
    Loading,
    /// The hold at the top pressure.
    Hold,
    /// Staged unloading to zero.
    Unloading,
    /// Zero pressure.
    Recovery,
}

impl Phase {
    /// Name used in CSV files.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Loading => "loading",
            Phase::Hold => "hold",
            Phase::Unloading => "unloading",
            Phase::Recovery => "recovery",
        }
    }
}

/// The loop's model and targets.
#[derive(Debug, Clone)]
pub struct Params {
    /// The disk (radius, thickness, Mooney constants).
    pub disk: disk::Params,
    /// Frusta along the radius.
    pub elements: usize,
    /// The pressure schedule.
    pub schedule: Schedule,
    /// The pole stretch the loop is to reach at the end of the hold at the top pressure.
    pub top_stretch: f64,
    /// The pole stretch at the instant the last pressure is removed.
    pub residual_stretch: f64,
    /// Poisson's ratio of the viscous operator D̂.
    pub viscous_nu: f64,
    /// First time step of every piece of the history, s.
    pub first_step: f64,
    /// Accuracy of the time grid (Δt ≤ t (10^{1/n} − 1)).
    pub steps_per_decade: f64,
    /// Where the fit starts: (τ s, top pressure kg/cm²).
    pub start: (f64, f64),
    /// The fit stops when both stretches are within this of their targets.
    pub fit_tolerance: f64,
}

impl Params {
    /// §6.5 with the experiment's numbers: λ = 5 at the end of the hold, 1.25 when the pressure
    /// is removed; ν = 0.3 in the viscous part (as in [`super::voigt`]); 20 frusta.
    pub fn natural_rubber() -> Self {
        Self {
            disk: disk::Params::natural_rubber(),
            elements: 20,
            schedule: Schedule::paper(),
            top_stretch: 5.0,
            residual_stretch: 1.25,
            viscous_nu: 0.3,
            first_step: 2.5,
            steps_per_decade: 40.0,
            start: (35.0, 83.0 * KG_CM2_PER_MM_WATER),
            fit_tolerance: 1e-4,
        }
    }

    /// The small-strain Young's modulus E₀ = 6(C₁ + C₂) of the Mooney sheet, kg/cm².
    pub fn young(&self) -> f64 {
        6.0 * (self.disk.c1 + self.disk.c2)
    }

    /// The exact membrane's pressure at the pole stretch `top_stretch`, kg/cm²: the elastic
    /// path's pressure for the loop's top stretch.
    pub fn elastic_top_pressure(&self) -> Result<f64, SceneError> {
        let d = &self.disk;
        Ok(inflated_disk(d.c1, d.c2, d.radius, d.thickness, self.top_stretch)?.pressure)
    }
}

/// One state of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPoint {
    /// Time, s.
    pub t: f64,
    /// Pressure, kg/cm².
    pub pressure: f64,
    /// Polar extension ratio.
    pub pole_stretch: f64,
    /// Phase of the schedule.
    pub phase: Phase,
}

/// One time integration of the loop at a retardation time τ.
#[derive(Debug, Clone)]
pub struct LoopRun {
    /// τ = η / E₀, s.
    pub tau: f64,
    /// The top pressure, kg/cm².
    pub top_pressure: f64,
    /// Every converged state from the flat disk at t = 0.
    pub points: Vec<LoopPoint>,
    /// Newton iterations in all.
    pub iterations: usize,
}

impl LoopRun {
    /// The pole stretch at time t (a state of the run; the schedule's corners are states).
    pub fn stretch_at(&self, t: f64) -> Option<f64> {
        let tol = 1e-9 * t.abs().max(1.0);
        self.points
            .iter()
            .find(|q| (q.t - t).abs() <= tol)
            .map(|q| q.pole_stretch)
    }
}

/// The disk with the Voigt–Mooney law of retardation time τ; the pole stretch's unknowns.
fn problem<F: Float>(
    p: &Params,
    tau: f64,
) -> Result<(Problem<F>, impl Fn(&[F]) -> f64), SceneError> {
    let d = &p.disk;
    let law = Voigt::new(
        Mooney::new(F::of(d.c1), F::of(d.c2))?,
        F::of(tau * p.young()),
        F::of(p.viscous_nu),
    )?;
    let problem = axisym_problem(d, p.elements, law)?;
    let eq = |node: usize, dof: Dof| {
        problem
            .equation(node, dof)
            .ok_or_else(|| SceneError::Path(format!("node {node} {dof:?} is not free")))
    };
    let (z0, r1, z1) = (eq(0, Dof::Z)?, eq(1, Dof::R)?, eq(1, Dof::Z)?);
    let l0 = d.radius / p.elements as f64;
    // the first frustum's meridian stretch: at the pole, meridian and hoop stretches are one
    let pole_stretch = move |u: &[F]| {
        let (dr, dz) = (l0 + u[r1].as_f64(), u[z1].as_f64() - u[z0].as_f64());
        (dr * dr + dz * dz).sqrt() / l0
    };
    Ok((problem, pole_stretch))
}

/// Integrate the loop at retardation time τ (s) to `t_end` (s; the schedule's end or earlier),
/// full Newton at every step of backward Euler in the strain rate.
pub fn run<F: Float>(
    p: &Params,
    tau: f64,
    top_pressure: f64,
    t_end: f64,
) -> Result<LoopRun, SceneError> {
    let (problem, pole_stretch) = problem::<F>(p, tau)?;
    let lambda_top = top_pressure / reference_pressure(&p.disk);
    let history = p.schedule.history()?;
    let scaled = LoadHistory::new(
        history
            .points()
            .iter()
            .map(|&(t, f)| (t, f * lambda_top))
            .collect(),
    )?;
    let mut opts = TimeOptions::<F>::new(Scheme::Newton, t_end);
    opts.first_step = p.first_step;
    opts.steps_per_decade = p.steps_per_decade;
    opts.max_increment = f64::INFINITY;
    // at zero pressure the membrane's total stress is nearly zero (the elastic part balanced by
    // the viscous one): the tangent is close to singular and Newton converges slowly there
    opts.step_iterations = 20;
    let h = integrate(&problem, &scaled, &opts).map_err(SceneError::from)?;
    let p_ref = reference_pressure(&p.disk);
    let points = h
        .points
        .iter()
        .map(|q| LoopPoint {
            t: q.t,
            pressure: q.lambda * p_ref,
            pole_stretch: pole_stretch(&q.u),
            phase: p.schedule.phase(q.t),
        })
        .collect();
    Ok(LoopRun {
        tau,
        top_pressure,
        points,
        iterations: h.points.iter().map(|q| q.iterations).sum(),
    })
}

/// The stress-free pole's recovery rate dλ/dt (1/s) at zero pressure: with e = (E, E, 0),
/// E = (λ² − 1)/2, Eq. (62) with σ = 0 is η/(1 − ν) Ė = −S(λ), where
/// S = 2C₁(1 − λ⁻⁶) + 2C₂(λ² − λ⁻⁴) is the Mooney membrane's equibiaxial 2nd Piola–Kirchhoff
/// stress (Eq. 42 with λ₃ = λ⁻²) and η/(1 − ν) is B's equibiaxial entry; so
/// λ̇ = −(1 − ν) S(λ) / (η λ), with η = τ E₀.
pub fn pole_recovery_rate(p: &Params, tau: f64, stretch: f64) -> f64 {
    let (c1, c2, l) = (p.disk.c1, p.disk.c2, stretch);
    let s = 2.0 * c1 * (1.0 - l.powi(-6)) + 2.0 * c2 * (l * l - l.powi(-4));
    -(1.0 - p.viscous_nu) * s / (tau * p.young() * l)
}

/// The stress-free pole's stretch at the times `times` (s after the removal, increasing) from
/// `stretch0` at the removal: [`pole_recovery_rate`] by classical RK4 with steps of at most τ/200
/// (the decay time at small strain is τ/(2(1 − ν)): a relative error far below 10⁻⁶); once
/// λ − 1 < 10⁻¹⁰ by the linearised law, λ − 1 ∝ exp(−2(1 − ν) t/τ), exactly (its error is of
/// the order of (λ − 1)² there).
pub fn pole_recovery(p: &Params, tau: f64, stretch0: f64, times: &[f64]) -> Vec<f64> {
    let f = |l: f64| pole_recovery_rate(p, tau, l);
    let (mut t, mut l) = (0.0, stretch0);
    times
        .iter()
        .map(|&tk| {
            while t < tk {
                if l - 1.0 < 1e-10 {
                    l = 1.0 + (l - 1.0) * (-2.0 * (1.0 - p.viscous_nu) * (tk - t) / tau).exp();
                    t = tk;
                    break;
                }
                let h = (tk - t).min(tau / 200.0);
                let k1 = f(l);
                let k2 = f(l + 0.5 * h * k1);
                let k3 = f(l + 0.5 * h * k2);
                let k4 = f(l + h * k3);
                l += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                t += h;
            }
            l
        })
        .collect()
}

/// The fitted loop.
#[derive(Debug, Clone)]
pub struct Loop {
    /// The fitted top pressure, kg/cm².
    pub top_pressure: f64,
    /// The fitted τ = η / E₀, s.
    pub tau: f64,
    /// η = τ E₀, kg s/cm².
    pub viscosity: f64,
    /// Every trial of the fit: (τ s, top pressure kg/cm², pole stretch at the end of the hold,
    /// pole stretch when the pressure is removed).
    pub trials: Vec<(f64, f64, f64, f64)>,
    /// The finite-element history at the fitted constants, to the removal of the pressure.
    pub run: LoopRun,
    /// The stress-free pole's recovery at zero pressure ([`pole_recovery`]): (s after the
    /// removal, pole stretch), to the end of the schedule's recovery.
    pub recovery: Vec<(f64, f64)>,
    /// The pole stretch at the end of the hold at the top pressure.
    pub held: f64,
    /// The pole stretch when the last pressure is removed.
    pub residual: f64,
    /// The pole stretch at the end of the recovery.
    pub recovered: f64,
}

/// The pole stretches (end of the hold, pressure removed) of one run to the removal.
fn targets<F: Float>(p: &Params, tau: f64, top: f64) -> Result<(f64, f64), SceneError> {
    let s = &p.schedule;
    let r = run::<F>(p, tau, top, s.unloaded())?;
    let at = |t: f64| {
        r.stretch_at(t)
            .ok_or_else(|| SceneError::Path(format!("the loop stopped before t = {t} s")))
    };
    Ok((at(s.held())?, at(s.unloaded())?))
}

/// Fit τ and the top pressure so that the pole stretch is `top_stretch` at the end of the hold
/// and `residual_stretch` when the last pressure is removed: Newton on (ln τ, top pressure) with
/// a finite-difference Jacobian at the start and Broyden updates after (each trial a time
/// integration to the removal); then the history at the fitted constants and the recovery by
/// [`pole_recovery`] on a geometric time grid (the recovery is fast: its decay time at small
/// strain is τ/(2(1 − ν))).
pub fn fit<F: Float>(p: &Params) -> Result<Loop, SceneError> {
    let mut trials = Vec::new();
    let mut g = |x: [f64; 2]| -> Result<[f64; 2], SceneError> {
        let (tau, top) = (x[0].exp(), x[1] * KG_CM2_PER_MM_WATER);
        let (held, off) = targets::<F>(p, tau, top)?;
        trials.push((tau, top, held, off));
        Ok([held - p.top_stretch, off - p.residual_stretch])
    };
    // unknowns ln τ and the top pressure in mm of water (both of order one per unit change)
    let mut x = [p.start.0.ln(), p.start.1 / KG_CM2_PER_MM_WATER];
    let mut gx = g(x)?;
    let h = [0.02, 0.5];
    let mut jac = [[0.0; 2]; 2];
    for k in 0..2 {
        let mut xk = x;
        xk[k] += h[k];
        let gk = g(xk)?;
        for i in 0..2 {
            jac[i][k] = (gk[i] - gx[i]) / h[k];
        }
    }
    let small = |r: &[f64; 2]| r.iter().all(|v| v.abs() <= p.fit_tolerance);
    let mut iterations = 0;
    while !small(&gx) {
        iterations += 1;
        if iterations > 12 {
            return Err(SceneError::Path(format!(
                "the loop's fit did not converge: residuals {gx:?} at τ = {} s, {} mm",
                x[0].exp(),
                x[1]
            )));
        }
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        let dx = [
            -(jac[1][1] * gx[0] - jac[0][1] * gx[1]) / det,
            -(-jac[1][0] * gx[0] + jac[0][0] * gx[1]) / det,
        ];
        let xn = [x[0] + dx[0], x[1] + dx[1]];
        let gn = g(xn)?;
        // Broyden: J += (Δg − J Δx) Δxᵀ / |Δx|²
        let dd = dx[0] * dx[0] + dx[1] * dx[1];
        for i in 0..2 {
            let jdx = jac[i][0] * dx[0] + jac[i][1] * dx[1];
            let miss = gn[i] - gx[i] - jdx;
            for k in 0..2 {
                jac[i][k] += miss * dx[k] / dd;
            }
        }
        x = xn;
        gx = gn;
    }
    let (tau, top) = (x[0].exp(), x[1] * KG_CM2_PER_MM_WATER);
    let s = &p.schedule;
    let run = run::<F>(p, tau, top, s.unloaded())?;
    let at = |t: f64| {
        run.stretch_at(t)
            .ok_or_else(|| SceneError::Path(format!("no state at t = {t} s")))
    };
    let (held, residual) = (at(s.held())?, at(s.unloaded())?);
    // 20 points per decade from τ/100 to the end of the recovery, and the end itself
    let t0 = tau / 100.0;
    let decades = (s.recovery / t0).log10();
    let n = (20.0 * decades).ceil() as usize;
    let times: Vec<f64> = (0..=n)
        .map(|k| t0 * 10f64.powf(decades * k as f64 / n as f64))
        .collect();
    let stretches = pole_recovery(p, tau, residual, &times);
    let recovery: Vec<(f64, f64)> = std::iter::once((0.0, residual))
        .chain(times.into_iter().zip(stretches))
        .collect();
    let recovered = recovery.last().map_or(f64::NAN, |q| q.1);
    Ok(Loop {
        top_pressure: top,
        tau,
        viscosity: tau * p.young(),
        trials,
        run,
        held,
        residual,
        recovered,
        recovery,
    })
}
