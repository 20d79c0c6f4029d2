//! A spherical rubber balloon inflated through its pressure maximum — the closed-form check of the
//! axisymmetric membrane, the follower pressure and arc-length continuation.
//!
//! A sphere of radius R and wall thickness H, stretched equibiaxially by λ, carries
//! p(λ) = (4H/R)(1/λ − 1/λ⁷)(C₁ + λ²C₂) (Mooney; neo-Hookean with C₂ = 0), see [`crate::exact::balloon`].
//! p has a maximum (λ = 7^{1/6} ≈ 1.38 for neo-Hookean), so pressure control fails there; arc length
//! passes it. Half the meridian is modelled (pole to equator), the equator held in its plane.
use crate::exact::balloon::{balloon_pressure, balloon_pressure_invariants};
use crate::material::{Hbl, Mooney, NeoHookean};
use crate::mesh::Mesh;
use crate::model::{Dof, Model, Problem};
use crate::scalar::Float;
use crate::scenes::SceneError;
use crate::solve::{arc_length, ArcLengthOptions, CriticalKind};

/// Balloon parameters (kg, cm).
#[derive(Debug, Clone)]
pub struct Params {
    /// Reference radius R, cm.
    pub radius: f64,
    /// Wall thickness H, cm.
    pub thickness: f64,
    /// Mooney C₁, C₂ in kg/cm² (the neo-Hookean balloon uses C = C₁).
    pub c1: f64,
    /// Mooney C₂, kg/cm².
    pub c2: f64,
    /// Frusta along the quarter meridian.
    pub elements: usize,
    /// Trace up to this stretch.
    pub max_stretch: f64,
}

impl Params {
    /// The scene as plotted: R = 10 cm, H = 0.127 cm, the sheet's Mooney constants.
    pub fn standard() -> Self {
        Self {
            radius: 10.0,
            thickness: 0.127,
            c1: 1.75,
            c2: 0.15,
            elements: 32,
            max_stretch: 4.0,
        }
    }
}

/// One point of a traced balloon path.
#[derive(Debug, Clone, Copy)]
pub struct Point {
    /// Equatorial stretch r/R.
    pub stretch: f64,
    /// FE pressure, kg/cm².
    pub pressure_fe: f64,
    /// Closed-form pressure at that stretch, kg/cm².
    pub pressure_exact: f64,
}

/// A traced balloon.
#[derive(Debug, Clone)]
pub struct Curve {
    /// "mooney" or "neo-hookean".
    pub material: &'static str,
    /// The path.
    pub points: Vec<Point>,
    /// Located pressure maxima and minima: (kind, stretch, pressure).
    pub limits: Vec<(CriticalKind, f64, f64)>,
    /// Arc-length steps and total corrector iterations.
    pub steps: usize,
    /// Total corrector iterations.
    pub iterations: usize,
}

/// The balloon's meridian: `p.elements` frusta from the pole (node 0, on the axis: set `axis`)
/// to the equator (the last node: set `end`).
pub fn meridian<F: Float>(p: &Params) -> Result<Mesh<F>, SceneError> {
    Ok(Mesh::meridian(&meridian_points(p))?)
}

/// The quarter meridian's points (r, z) = R (sin θ, cos θ), θ from 0 (pole) to π/2 (equator).
fn meridian_points<F: Float>(p: &Params) -> Vec<(F, F)> {
    let (n, r) = (p.elements, F::of(p.radius));
    (0..=n)
        .map(|i| {
            let th = F::of(std::f64::consts::FRAC_PI_2 * i as f64 / n as f64);
            (r * th.sin(), r * th.cos())
        })
        .collect()
}

/// The balloon as a problem: the quarter meridian of [`meridian`] with law `m`, the pole held
/// on the axis, the equator in the symmetry plane, follower pressure `pressure` × λ. Returns
/// the problem and the equation of the equator's radius.
pub fn problem<F: Float, M>(
    p: &Params,
    m: M,
    pressure: f64,
) -> Result<(Problem<F>, usize), SceneError>
where
    M: crate::material::ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
{
    let mesh = meridian::<F>(p)?;
    let problem = Model::builder(&mesh)
        .membrane("balloon", "all", m, F::of(p.thickness))
        .fix("axis", &[Dof::R])
        .fix("end", &[Dof::Z])
        .follower_pressure("all", pressure)
        .build()?;
    let equator = problem
        .equation(p.elements, Dof::R)
        .expect("equator radius is free");
    Ok((problem, equator))
}

/// The reference pressure 4 C₁ H / R of the balloon's load factor.
pub fn reference_pressure(p: &Params) -> f64 {
    4.0 * p.thickness * p.c1 / p.radius
}

/// Trace one balloon with material `m` (the exact curve uses c1, c2).
pub fn trace<F: Float, M>(
    p: &Params,
    m: M,
    exact: impl Fn(f64) -> f64,
    name: &'static str,
) -> Result<Curve, SceneError>
where
    M: crate::material::ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
{
    let p_ref = reference_pressure(p);
    let (asm, eq_dof) = problem(p, m, p_ref)?;
    let stretch = |u: &[F]| 1.0 + u[eq_dof].as_f64() / p.radius;
    let stop = |s: &crate::solve::Step<F>| stretch(&s.u) >= p.max_stretch;
    let mut opts = ArcLengthOptions::new(F::of(0.05), F::of(50.0), &stop);
    opts.max_step_ratio = 2.0;
    let path = arc_length(&asm, &opts).map_err(SceneError::from)?;
    let points = path
        .steps
        .iter()
        .map(|s| {
            let l = stretch(&s.u);
            Point {
                stretch: l,
                pressure_fe: s.lambda.as_f64() * p_ref,
                pressure_exact: exact(l),
            }
        })
        .collect();
    let limits = path
        .critical
        .iter()
        .filter(|c| c.kind != CriticalKind::Bifurcation)
        .map(|c| (c.kind, stretch(&c.step.u), c.step.lambda.as_f64() * p_ref))
        .collect();
    Ok(Curve {
        material: name,
        points,
        limits,
        steps: path.steps.len(),
        iterations: path.steps.iter().map(|s| s.iterations).sum(),
    })
}

/// Both balloons, Mooney and neo-Hookean (C = C₁), in precision F.
pub fn run<F: Float>(p: &Params) -> Result<Vec<Curve>, SceneError> {
    Ok(vec![
        trace::<F, _>(
            p,
            Mooney::new(F::of(p.c1), F::of(p.c2))?,
            |l| balloon_pressure(p.c1, p.c2, p.radius, p.thickness, l),
            "mooney",
        )?,
        trace::<F, _>(
            p,
            NeoHookean::new(F::of(p.c1))?,
            |l| balloon_pressure(p.c1, 0.0, p.radius, p.thickness, l),
            "neo-hookean",
        )?,
    ])
}

/// Illustrative Hutchinson–Becker–Landel constants (B₁ … B₄ kg/cm², b₁, b₂): the paper gives
/// none; the Mooney part is the sheet's (B₁ = C₁, B₂ = C₂) with mild exponential stiffening.
pub const HBL_CONSTANTS: ([f64; 4], [f64; 2]) = ([1.75, 0.15, 0.05, 0.01], [0.1, 0.005]);

/// The balloon of the Hutchinson–Becker–Landel rubber (Eqs. 51–52) against the closed form
/// p = (4H/R)(1/λ − 1/λ⁷)(W₁ + λ²W₂).
pub fn run_hbl<F: Float>(p: &Params) -> Result<Curve, SceneError> {
    let (b, k) = HBL_CONSTANTS;
    let m = Hbl::new(b.map(F::of), k.map(F::of))?;
    let h = Hbl::<f64>::new(b, k)?;
    trace::<F, _>(
        p,
        m,
        |l| {
            balloon_pressure_invariants(
                |i1, i2| h.invariant_derivatives(i1, i2),
                p.radius,
                p.thickness,
                l,
            )
        },
        "hbl",
    )
}
