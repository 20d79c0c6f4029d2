//! Creep of Voigt membranes — Oden & Kubitza §4.2, Eqs. (62)–(64).
//!
//! 1. A sheet (a strip of CST triangles, in-plane, one edge on rollers) under a dead uniaxial
//!    nominal stress P applied at t = 0 and held. With the membrane Hooke elastic part
//!    A = E D̂(ν) and B = τA the stress stays uniaxial and S₁₁ = E (E₁₁ + τ Ė₁₁) exactly, with the
//!    dead load P = λ₁ S₁₁, λ₁ = √(1 + 2E₁₁). In the small-strain limit this is the Kelvin–Voigt
//!    solid, E₁₁(t) = (P/E)(1 − e^{−t/τ}); at large strain it is the ODE
//!    τ Ė₁₁ = P/(E √(1 + 2E₁₁)) − E₁₁, integrated here by RK4 as the reference.
//! 2. A spherical Mooney balloon ([`super::balloon`]'s meridian) with a Voigt viscous part, under a
//!    constant follower pressure below its maximum applied at t = 0: it creeps from the reference
//!    sphere to the inflated equilibrium λ* of the closed form p(λ*) = p.
//!
//! Loads are applied at t = 0 by the first point of the load history (a Voigt solid is rigid at
//! the instant of loading: zero strain at t = 0), then time steps of full Newton (backward Euler
//! in the strain rate).
use crate::exact::balloon::{balloon_pressure, balloon_pressure_maximum};
use crate::material::{LinearElastic, Mooney, Voigt};
use crate::mesh::Mesh;
use crate::model::{Dof, Model};
use crate::scalar::Float;
use crate::scenes::{balloon, SceneError};
use crate::solve::{integrate, LoadHistory, Scheme, TimeOptions};
use nalgebra::SVector;

/// The creep sheet (kg, cm, s).
#[derive(Debug, Clone)]
pub struct SheetParams {
    /// Length and width of the strip, cm.
    pub length: f64,
    /// Width, cm.
    pub width: f64,
    /// Thickness, cm.
    pub thickness: f64,
    /// Young's modulus of the elastic part, kg/cm².
    pub young: f64,
    /// Poisson's ratio (elastic and viscous parts).
    pub nu: f64,
    /// Retardation time τ = η/E, s.
    pub tau: f64,
    /// End time, s.
    pub t_end: f64,
    /// Time steps per decade.
    pub steps_per_decade: f64,
    /// First time step, s.
    pub first_step: f64,
}

impl SheetParams {
    /// A rubber-like strip: E = 21 kg/cm² (6(C₁ + C₂) of the sheet's Mooney constants), ν = 0.3,
    /// τ = 10 s, to t = 60 s.
    pub fn standard() -> Self {
        Self {
            length: 10.0,
            width: 5.0,
            thickness: 0.127,
            young: 21.0,
            nu: 0.3,
            tau: 10.0,
            t_end: 60.0,
            steps_per_decade: 60.0,
            first_step: 0.01,
        }
    }

    /// Kelvin–Voigt closed form E₁₁(t) = (P/E)(1 − e^{−t/τ}).
    pub fn closed_form(&self, stress: f64, t: f64) -> f64 {
        stress / self.young * (1.0 - (-t / self.tau).exp())
    }

    /// The large-strain reference: τ Ė = P/(E √(1 + 2E)) − E by RK4 (10⁴ steps per τ).
    pub fn large_strain(&self, stress: f64, times: &[f64]) -> Vec<f64> {
        let f = |e: f64| (stress / (self.young * (1.0 + 2.0 * e).sqrt()) - e) / self.tau;
        let mut out = Vec::with_capacity(times.len());
        let (mut t, mut e) = (0.0, 0.0);
        for &tk in times {
            let n = (((tk - t) / self.tau) * 1e4).ceil().max(1.0) as usize;
            let h = (tk - t) / n as f64;
            for _ in 0..n {
                let k1 = f(e);
                let k2 = f(e + 0.5 * h * k1);
                let k3 = f(e + 0.5 * h * k2);
                let k4 = f(e + h * k3);
                e += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
            t = tk;
            out.push(e);
        }
        out
    }
}

/// A creep history: (t, strain) at every converged step.
#[derive(Debug, Clone)]
pub struct Creep {
    /// (time s, strain) from (0, 0).
    pub points: Vec<(f64, f64)>,
    /// Newton iterations.
    pub iterations: usize,
}

/// The sheet under a dead nominal stress `stress` (kg/cm²) held from t = 0: the Green–Lagrange
/// strain E₁₁ of the strip (from its end displacement) against time.
pub fn sheet_creep<F: Float>(p: &SheetParams, stress: f64) -> Result<Creep, SceneError> {
    let law = Voigt::new(
        LinearElastic::with_shear_factor(F::of(p.young), F::of(p.nu), F::one())?,
        F::of(p.tau * p.young),
        F::of(p.nu),
    )?;
    let (nx, ny) = (2, 1);
    let mut mesh = Mesh::<F>::rectangle(F::of(p.length), F::of(p.width), nx, ny)?;
    let tol = mesh.tolerance();
    mesh.select_nodes("corner", |x| x.x.abs() <= tol && x.y.abs() <= tol)?;
    // a uniform edge traction P h along the right edge, lumped to its nodes
    let sys = Model::builder(&mesh)
        .membrane("strip", "all", law, F::of(p.thickness))
        .fix("all", &[Dof::Z])
        .fix("x0", &[Dof::X])
        .fix("corner", &[Dof::Y])
        .edge_force("x1", [stress * p.thickness, 0.0, 0.0])
        .build()?;
    let end = sys.equation(mesh.node_set("x1")?[0], Dof::X).expect("free");
    let history = LoadHistory::new(vec![(0.0, 1.0)]).map_err(SceneError::from)?;
    let mut opts = TimeOptions::<F>::new(Scheme::Newton, p.t_end);
    opts.first_step = p.first_step;
    opts.steps_per_decade = p.steps_per_decade;
    opts.max_increment = f64::INFINITY;
    let run = integrate(&sys, &history, &opts).map_err(SceneError::from)?;
    let points = run
        .points
        .iter()
        .map(|pt| {
            let l = 1.0 + pt.u[end].as_f64() / p.length;
            (pt.t, 0.5 * (l * l - 1.0))
        })
        .collect();
    Ok(Creep {
        points,
        iterations: run.points.iter().map(|q| q.iterations).sum(),
    })
}

/// The balloon's creep: equatorial hoop Green–Lagrange strain against time under a constant
/// pressure `fraction` × the pressure maximum, and the closed-form equilibrium strain.
pub fn balloon_creep<F: Float>(
    p: &balloon::Params,
    tau: f64,
    fraction: f64,
    t_end: f64,
) -> Result<(Creep, f64), SceneError> {
    let young = 6.0 * (p.c1 + p.c2);
    let law = Voigt::new(
        Mooney::new(F::of(p.c1), F::of(p.c2))?,
        F::of(tau * young),
        F::of(0.3),
    )?;
    let (_, p_max) =
        balloon_pressure_maximum(p.c1, p.c2, p.radius, p.thickness).map_err(SceneError::from)?;
    let pressure = fraction * p_max;
    let (asm, eq) = balloon::problem(p, law, pressure)?;
    let history = LoadHistory::new(vec![(0.0, 1.0)]).map_err(SceneError::from)?;
    let mut opts = TimeOptions::<F>::new(Scheme::Newton, t_end);
    opts.first_step = tau * 1e-3;
    opts.steps_per_decade = 40.0;
    opts.max_increment = f64::INFINITY;
    let run = integrate(&asm, &history, &opts).map_err(SceneError::from)?;
    let points = run
        .points
        .iter()
        .map(|pt| {
            let l = 1.0 + pt.u[eq].as_f64() / p.radius;
            (pt.t, 0.5 * (l * l - 1.0))
        })
        .collect();
    // the equilibrium stretch below the maximum: bisection on p(λ) = pressure
    let (l_max, _) =
        balloon_pressure_maximum(p.c1, p.c2, p.radius, p.thickness).map_err(SceneError::from)?;
    let (mut lo, mut hi) = (1.0, l_max);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if balloon_pressure(p.c1, p.c2, p.radius, p.thickness, mid) < pressure {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let ls = 0.5 * (lo + hi);
    let _ = SVector::<F, 1>::zeros();
    Ok((
        Creep {
            points,
            iterations: run.points.iter().map(|q| q.iterations).sum(),
        },
        0.5 * (ls * ls - 1.0),
    ))
}
