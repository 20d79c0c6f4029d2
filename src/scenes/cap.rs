//! Spherical caps under external pressure — Larsen & Popov example 1 (Fig. 3, the elastic shallow
//! cap), the classical clamped-cap limit loads against λ, and example 2's instantaneous PMMA
//! window (Fig. 4).
//!
//! The load is given as q = p/p_cl with p_cl = 2E h²/(R²√(3(1−ν²))), the classical buckling
//! pressure of the complete sphere; the geometry by λ = [12(1−ν²)]^{1/4} α √(R/h).
use crate::material::ConstitutiveLaw;
use crate::model::{Dof, Model, PressureKind, Problem};
use crate::scalar::Float;
use crate::scenes::SceneError;
use crate::shell::{Edge, LinearElastic, ShellMeridian};
use crate::solve::{arc_length, load_reversal, ArcLengthOptions, CriticalKind, Step};

/// Gauss rule of the cubic element (n_ξ × n_η): 4 × 3 integrates the PMMA cap's limit load to
/// 1e-7 relative against 6 × 6 (see the convergence test).
pub const GAUSS: (usize, usize) = (4, 3);

/// λ values of the limit-load scan (3.5 … 8 in steps of 0.5).
pub fn lambdas() -> Vec<f64> {
    (0..=9).map(|k| 3.5 + 0.5 * k as f64).collect()
}

/// Cap parameters (psi, in).
#[derive(Debug, Clone)]
pub struct Params {
    /// Sphere radius R, in.
    pub radius: f64,
    /// Thickness h, in.
    pub thickness: f64,
    /// Half opening angle α, degrees.
    pub alpha_deg: f64,
    /// Young's modulus E, psi.
    pub young: f64,
    /// Poisson's ratio ν.
    pub nu: f64,
    /// Edge support.
    pub edge: Edge,
    /// Trace until the apex deflection reaches this many thicknesses.
    pub max_w_over_h: f64,
    /// Follower (Eq. 9) or dead pressure (the reference load, for comparison).
    pub pressure: PressureKind,
}

impl Params {
    /// The same cap for the independent shooting solution [`crate::exact::reissner_cap`]
    /// (transverse shear factor 5/6).
    pub fn spherical_cap(&self) -> crate::exact::reissner_cap::SphericalCap {
        crate::exact::reissner_cap::SphericalCap {
            radius: self.radius,
            thickness: self.thickness,
            alpha: self.alpha_deg.to_radians(),
            young: self.young,
            nu: self.nu,
            shear_factor: 5.0 / 6.0,
        }
    }
    /// Fig. 3: R = 50 in, h = 0.1 in, α = 4.48°, E = 10⁶ psi, ν = 1/3.
    pub fn shallow(edge: Edge) -> Self {
        Self {
            radius: 50.0,
            thickness: 0.1,
            alpha_deg: 4.48,
            young: 1e6,
            nu: 1.0 / 3.0,
            edge,
            max_w_over_h: 3.0,
            pressure: PressureKind::Follower,
        }
    }
    /// Fig. 4 (instantaneous response): R = 31.57 in, h = 2.5 in, α = 36°, E = 4.5·10⁵ psi, ν = 0.35.
    ///
    /// The paper reports upper and lower critical pressures of 1885 and 1780 psi with 6 elements.
    /// The converged path (6 or 24 elements, full Newton with arc length) has its maximum at
    /// 1923.5 psi (+2 %) and its minimum at 1434 psi, at an apex displacement of 7.1 in. The
    /// paper's own scheme ([`Method::LoadReversal`], one correction per load step, reversal on a
    /// sign change of det K) with Δp ≈ 35 psi gives 1948 psi and then a spurious re-stabilisation
    /// at 1878 psi, where the drift of the unbalanced force flips det K back: the paper's "lower
    /// critical pressure" is most likely such an artifact, not a limit point of the shell.
    ///
    /// Independent reference ([`crate::exact::reissner_cap`], shooting on the same continuum, no
    /// finite element): 1923.5009 psi at w = 2.2918 in and 1433.5134 psi at w = 7.1052 in; the
    /// 6-element FE is within 7e-6 and 1.2e-4 of it. Classical thin-shell theory gives
    /// 2010.1 / 1533.3 psi (+4.5 % / +7.0 %: an O(h/R) modelling difference at h/R = 0.079).
    pub fn pmma() -> Self {
        Self {
            radius: 31.57,
            thickness: 2.5,
            alpha_deg: 36.0,
            young: 4.5e5,
            nu: 0.35,
            edge: Edge::Clamped,
            max_w_over_h: 4.0,
            pressure: PressureKind::Follower,
        }
    }
    /// A clamped shallow cap with geometric parameter λ (ν = 0.3, R/h = 400).
    pub fn with_lambda(lambda: f64) -> Self {
        let (radius, thickness, nu) = (400.0f64, 1.0f64, 0.3f64);
        let alpha = lambda / ((12.0f64 * (1.0 - nu * nu)).powf(0.25) * (radius / thickness).sqrt());
        Self {
            radius,
            thickness,
            alpha_deg: alpha.to_degrees(),
            young: 1e6,
            nu,
            edge: Edge::Clamped,
            max_w_over_h: 3.0,
            pressure: PressureKind::Follower,
        }
    }
    /// The classical sphere buckling pressure p_cl, psi.
    pub fn p_classical(&self) -> f64 {
        2.0 * self.young * self.thickness.powi(2)
            / (self.radius.powi(2) * (3.0 * (1.0 - self.nu * self.nu)).sqrt())
    }
    /// λ = [12(1−ν²)]^{1/4} α √(R/h).
    pub fn lambda(&self) -> f64 {
        (12.0 * (1.0 - self.nu * self.nu)).powf(0.25)
            * self.alpha_deg.to_radians()
            * (self.radius / self.thickness).sqrt()
    }
}

/// A traced cap.
#[derive(Debug, Clone)]
pub struct CapPath {
    /// Model name: element count, e.g. `5el`.
    pub model: String,
    /// (apex deflection w/h (positive inward), q = p/p_cl) along the path, from the unloaded state.
    pub points: Vec<(f64, f64)>,
    /// Negative eigenvalues of the tangent at each point (the stability indicator; `None` where the
    /// tangent was not symmetric).
    pub negative_eigenvalues: Vec<Option<usize>>,
    /// Located limit points: (kind, w/h, q).
    pub limits: Vec<(CriticalKind, f64, f64)>,
    /// Bifurcations flagged by an inertia change: (w/h, q).
    pub bifurcations: Vec<(f64, f64)>,
    /// Corrector iterations in all.
    pub iterations: usize,
}

/// How the path is followed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Full Newton with Riks arc length (the robust method).
    ArcLength,
    /// Larsen & Popov: load increments of Δq, one correction each, reversed when det K changes
    /// sign.
    LoadReversal { dq: f64 },
}

/// The components held at the cap's edge: u = w = 0, and α = 0 if clamped.
pub fn edge_dofs(edge: Edge) -> &'static [Dof] {
    match edge {
        Edge::Clamped => &[Dof::R, Dof::Z, Dof::Rotation],
        Edge::Hinged => &[Dof::R, Dof::Z],
    }
}

/// The cap as a problem of `n` shell elements with Gauss rule `gauss` on the meridian of
/// [`ShellMeridian::spherical`], law `material`, apex on the axis (u = α = 0), the edge support
/// of `p`, and an external pressure `pressure` at load factor 1 (a positive value pushes
/// against the outward normal (−z′, r′)), follower or dead as `p` says. Returns the problem
/// and the equation of the apex's axial displacement w.
pub fn problem_with<F: Float, M>(
    p: &Params,
    n: usize,
    gauss: (usize, usize),
    material: M,
    pressure: f64,
) -> Result<(Problem<F>, usize), SceneError>
where
    M: ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
    M::State: 'static,
{
    let cap = ShellMeridian::<F>::spherical(
        F::of(p.radius),
        F::of(p.thickness),
        F::of(p.alpha_deg.to_radians()),
        n,
        1.0,
        gauss,
    )?;
    let problem = Model::builder(&cap.mesh)
        .shell("cap", "all", material, &cap.section)
        .fix("apex", &[Dof::R, Dof::Rotation])
        .fix("edge", edge_dofs(p.edge))
        .pressure("all", -pressure, p.pressure)
        .build()?;
    let apex_w = problem
        .equation(0, Dof::Z)
        .ok_or(SceneError::Path("apex w is fixed".into()))?;
    Ok((problem, apex_w))
}

/// The elastic cap of `n` elements loaded by p_cl·λ (so that λ = q = p/p_cl).
pub fn problem<F: Float>(
    p: &Params,
    n: usize,
    gauss: (usize, usize),
) -> Result<(Problem<F>, usize), SceneError> {
    let m = LinearElastic::new(F::of(p.young), F::of(p.nu))?;
    problem_with(p, n, gauss, m, p.p_classical())
}

/// Trace a cap of `n` elements with `gauss` = (n_ξ, n_η) points per element.
pub fn run<F: Float>(
    p: &Params,
    n: usize,
    gauss: (usize, usize),
    method: Method,
) -> Result<CapPath, SceneError> {
    let (problem, w_apex) = problem::<F>(p, n, gauss)?;
    let h = p.thickness;
    let wh = move |u: &[F]| -u[w_apex].as_f64() / h;
    let stop = |s: &Step<F>| wh(&s.u) >= p.max_w_over_h;
    let path = match method {
        Method::ArcLength => {
            let mut opts = ArcLengthOptions::new(F::of(0.02), F::of(1e3), &stop);
            opts.max_step_ratio = 3.0;
            arc_length(&problem, &opts)
        }
        Method::LoadReversal { dq } => load_reversal(&problem, F::of(dq), 20_000, &stop),
    }
    .map_err(SceneError::from)?;
    let points = std::iter::once((0.0, 0.0))
        .chain(path.steps.iter().map(|s| (wh(&s.u), s.lambda.as_f64())))
        .collect();
    let negative_eigenvalues = std::iter::once(Some(0))
        .chain(path.steps.iter().map(|s| s.negative_eigenvalues))
        .collect();
    let limits = path
        .critical
        .iter()
        .filter(|c| c.kind != CriticalKind::Bifurcation)
        .map(|c| (c.kind, wh(&c.step.u), c.step.lambda.as_f64()))
        .collect();
    let bifurcations = path
        .critical
        .iter()
        .filter(|c| c.kind == CriticalKind::Bifurcation)
        .map(|c| (wh(&c.step.u), c.step.lambda.as_f64()))
        .collect();
    Ok(CapPath {
        model: format!("{n}el"),
        points,
        negative_eigenvalues,
        limits,
        bifurcations,
        iterations: path.steps.iter().map(|s| s.iterations).sum(),
    })
}
