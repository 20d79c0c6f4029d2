//! The balloon sealed: a fixed amount of gas pumped in, against the balloon of today whose
//! pressure is held (issue 20, item 5).
//!
//! The balloon of [`balloon`] (R = 10 cm, H = 0.127 cm, Mooney C₁ = 1.75, C₂ = 0.15 kg/cm²,
//! half meridian of 32 frusta), its gas isothermal at the ambient p_a = 1.0332 kg/cm², the
//! amount (free-air volume V_air) pumped in slowly from V_air/V₀ = 1 to 60 as the load factor of
//! a path ([`crate::gas::Chamber`]). With the pressure controlled instead, the path stops at the
//! pressure maximum (the snap); with the amount controlled, it rises through it. About each state
//! the breathing mode is solved three ways ([`crate::gas::Response`]): the gas compressed
//! isothermally, adiabatically (γ = 1.4, the physical response of a fast vibration), and the
//! pressure held (ω² → 0 at p_max). The closed forms are [`crate::exact::sealed_balloon`].
//!
//! The breathing mode is the one most like a uniform expansion of the sphere (its overlap with
//! the positions, as [`super::modes::balloon_breathing`] chooses it), among all the modes: the
//! gas lifts it far above the lowest, volume-preserving modes, which it leaves as they were.
use crate::dynamics::{m_product, EigenOptions, Spectrum};
use crate::exact::sealed_balloon::SealedBalloon;
use crate::gas::{Chamber, Isothermal, Response, Sealed};
use crate::material::Mooney;
use crate::model::Problem;
use crate::scalar::Float;
use crate::scenes::{balloon, SceneError};
use crate::solve::{load_control, load_control_from, Equilibrium, NewtonOptions};

/// The sealed balloon's constants.
#[derive(Debug, Clone)]
pub struct Params {
    /// The balloon (geometry, Mooney constants, frusta).
    pub balloon: balloon::Params,
    /// Ambient absolute pressure p_a, kg/cm².
    pub ambient: f64,
    /// Mass density ρ, kg·s²/cm⁴ (that of [`super::modes::balloon_modes`]'s figure).
    pub density: f64,
    /// γ of the adiabatic breathing.
    pub gamma: f64,
    /// The amount pumped in at the end, V_air/V₀.
    pub max_ratio: f64,
    /// Amount steps, geometric from V_air/V₀ = 1 to `max_ratio`.
    pub gas_steps: usize,
    /// Pressure steps up to the closed form's p_max (denser near it).
    pub pressure_steps: usize,
}

impl Params {
    /// The balloon: V_air/V₀ from 1 to 60 in 60 steps, 24 pressure steps.
    pub fn standard() -> Self {
        Self {
            balloon: balloon::Params::standard(),
            ambient: 1.0332,
            density: 1.0e-6,
            gamma: 1.4,
            max_ratio: 60.0,
            gas_steps: 60,
            pressure_steps: 24,
        }
    }

    /// The closed form of this balloon.
    pub fn exact(&self) -> SealedBalloon {
        let b = &self.balloon;
        SealedBalloon {
            c1: b.c1,
            c2: b.c2,
            radius: b.radius,
            thickness: b.thickness,
            density: self.density,
            ambient: self.ambient,
        }
    }
}

/// How the path was driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// The gauge pressure (a reservoir), today's balloon.
    Pressure,
    /// The amount of sealed gas.
    Gas,
}

/// One equilibrium state and its breathing.
#[derive(Debug, Clone)]
pub struct State {
    /// Free-air volume of the gas the state holds (isothermal), V_air/V₀.
    pub v_air_ratio: f64,
    /// Equatorial stretch r/R.
    pub stretch: f64,
    /// Gauge pressure, kg/cm².
    pub pressure: f64,
    /// Breathing ω², (rad/s)², by the gas's response: isothermal, adiabatic, held (the
    /// pressure-controlled states only have the held one).
    pub omega2: Vec<(&'static str, f64)>,
    /// Overlap of the chosen mode with the uniform expansion (1 = pure breathing), per response.
    pub overlap: Vec<f64>,
    /// Negative eigenvalues of the path's tangent (bordered, corrected for the gas).
    pub negative_eigenvalues: Option<usize>,
}

/// Both paths.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The amount-controlled path, from V_air/V₀ = 1.
    pub gas: Vec<State>,
    /// The pressure-controlled path, up to the last converged pressure.
    pub pressure: Vec<State>,
    /// What stopped the pressure-controlled path past its last state (the snap at p_max).
    pub pressure_stop: Option<String>,
    /// The unknowns of the sealed problem (structure and one gas pressure).
    pub unknowns: usize,
}

/// The balloon's problem with no pressure of its own and its equator's radial equation.
fn structure<F: Float>(p: &Params, pressure: f64) -> Result<(Problem<F>, usize), SceneError> {
    let b = &p.balloon;
    balloon::problem::<F, _>(b, Mooney::new(F::of(b.c1), F::of(b.c2))?, pressure)
}

/// The cell set `all` of `problem` sealed with an isothermal gas at ambient `ambient`, pumped in
/// with the load factor up to `max_ratio` times the reference volume V₀ of free air at λ = 1 (so
/// at λ = 1/max_ratio it fills V₀ at rest).
pub(crate) fn pumped(
    problem: Problem<f64>,
    ambient: f64,
    max_ratio: f64,
) -> Result<Sealed<f64>, SceneError> {
    let v0 = problem.volume("all", &vec![0.0; problem.n()], 0.0)?;
    let law = Isothermal::new(ambient).map_err(|source| crate::gas::ChamberError::Gas {
        chamber: "gas".into(),
        source,
    })?;
    let chamber = Chamber::new("gas", "all", law, max_ratio * v0)?;
    Ok(Sealed::new(problem, vec![chamber])?)
}

/// The breathing mode of a spectrum: the one most like the uniform expansion `b`.
fn breathing(spec: &Spectrum, m: &faer::sparse::SparseColMat<usize, f64>, b: &[f64]) -> (f64, f64) {
    let bb = m_product(m, b, b);
    spec.modes
        .iter()
        .map(|md| (md.omega2, m_product(m, &md.shape, b).powi(2) / bb))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("modes")
}

/// Trace both paths and solve the breathing about each state (in f64: the modal solvers are).
pub fn run(p: &Params) -> Result<Outcome, SceneError> {
    let radius = p.balloon.radius;
    let opts = NewtonOptions::for_precision::<f64>();
    let responses = [
        ("isothermal", Response::Polytropic(1.0)),
        ("adiabatic", Response::Polytropic(p.gamma)),
        ("none", Response::Held),
    ];
    // amount control: the sealed balloon pumped up from the amount that fills V₀
    let (problem, equator) = structure::<f64>(p, 0.0)?;
    let v0 = problem.volume("all", &vec![0.0; problem.n()], 0.0)?;
    let sealed = pumped(problem, p.ambient, p.max_ratio)?;
    let n = sealed.problem().n();
    // every mode, densely (64 unknowns): with the gas the breathing mode is far above the
    // lowest, volume-preserving ones, which the gas does not stiffen
    let eigen = EigenOptions {
        dense_limit: n,
        ..EigenOptions::new(n)
    };
    let start = 1.0 / p.max_ratio;
    // the first "step" is the start itself (no increment), so the path reports its inertia
    let factors: Vec<f64> = (0..=p.gas_steps)
        .map(|k| p.max_ratio.powf(k as f64 / p.gas_steps as f64) / p.max_ratio)
        .collect();
    let path = load_control_from(&sealed, sealed.rest_state(start), start, &factors, &opts)?;
    let mut gas = Vec::with_capacity(path.steps.len());
    for step in &path.steps {
        let (u, lambda) = (&step.u, step.lambda);
        let m = sealed
            .problem()
            .mass(p.density, sealed.displacements(u), lambda)?;
        let x = sealed.problem().positions(sealed.displacements(u), lambda);
        let b: Vec<f64> = sealed.problem().dofs().free.iter().map(|&d| x[d]).collect();
        let mut omega2 = Vec::new();
        let mut overlap = Vec::new();
        for (name, response) in responses {
            let spec = sealed.modes_about(p.density, u, lambda, response, 1e-8, &eigen)?;
            let (w2, o) = breathing(&spec, &m, &b);
            omega2.push((name, w2));
            overlap.push(o);
        }
        gas.push(State {
            v_air_ratio: lambda * p.max_ratio,
            stretch: 1.0 + u[equator] / radius,
            pressure: sealed.pressure(0, u),
            omega2,
            overlap,
            negative_eigenvalues: step.negative_eigenvalues,
        });
    }
    // pressure control: load steps up to the closed form's p_max (denser near it), then past it
    let b = &p.balloon;
    let (_, p_max) =
        crate::exact::balloon::balloon_pressure_maximum(b.c1, b.c2, b.radius, b.thickness)?;
    let (held, equator) = structure::<f64>(p, p_max)?;
    let k = p.pressure_steps as f64;
    let mut factors: Vec<f64> = (1..=p.pressure_steps)
        .map(|i| 1.0 - (1.0 - i as f64 / k).powi(2))
        .collect();
    *factors.last_mut().expect("steps") = 0.9995;
    factors.push(1.02);
    // a step past p_max either fails (the path stops there) or converges far out on the
    // branch beyond the pressure minimum: either way the snap, not a state of this path
    let (steps, failure) = match load_control(&held, &factors, &opts) {
        Ok(path) => (path.steps, None),
        Err(e) => (e.converged.steps.clone(), Some(e.source.to_string())),
    };
    let stretch_of = |u: &[f64]| 1.0 + u[equator] / radius;
    let pressure_stop = match (steps.iter().find(|s| s.lambda > 1.0), failure) {
        (Some(s), _) => Some(format!(
            "at {:.3} p_max Newton converged on the far branch, stretch {:.3}",
            s.lambda,
            stretch_of(&s.u)
        )),
        (None, Some(e)) => Some(e),
        (None, None) => None,
    };
    let mut pressure = Vec::with_capacity(steps.len());
    for step in steps.iter().skip(1).filter(|s| s.lambda <= 1.0) {
        let (u, lambda) = (&step.u, step.lambda);
        let spec = held.modes_about(p.density, u, lambda, 1e-8, &eigen)?;
        let m = held.mass(p.density, u, lambda)?;
        let x = held.positions(u, lambda);
        let bx: Vec<f64> = held.dofs().free.iter().map(|&d| x[d]).collect();
        let (w2, o) = breathing(&spec, &m, &bx);
        let gauge = lambda * p_max;
        let v = held.volume("all", u, lambda)?;
        pressure.push(State {
            v_air_ratio: (gauge + p.ambient) * v / (p.ambient * v0),
            stretch: stretch_of(u),
            pressure: gauge,
            omega2: vec![("none", w2)],
            overlap: vec![o],
            negative_eigenvalues: step.negative_eigenvalues,
        });
    }
    Ok(Outcome {
        gas,
        pressure,
        pressure_stop,
        unknowns: n + 1,
    })
}
