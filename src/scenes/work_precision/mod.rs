//! Work against precision per scene: every row a whole scene run (wall time, Newton iterations)
//! and its relative error against the scene's exact or converged reference. Axes of variation:
//! mesh, model kind, f32/f64, tangent route (production AD, element-level AD, hand-derived,
//! finite-difference Jacobian), Gauss rule, path step and time step. Pure data.
use crate::assemble::Assembler;
use crate::exact::balloon::balloon_pressure_maximum;
use crate::material::Mooney;
use crate::membrane::hand::{mooney_axisym_hand, pressure_axisym_hand};
use crate::membrane::{Axisym2, Axisym2Error};
use crate::model::{Element, ElementError, Model};
use crate::scalar::Float;
use crate::scenes::atlas::models::{balloon_model, disk_axisym_model};
use crate::scenes::{balloon, cap, creep, disk, modes, panel, sheet, voigt, SceneError};
use crate::shell::Edge;
use crate::solve::{
    arc_length, locate_where, ArcLengthOptions, CriticalKind, Equilibrium, FdJacobian,
    NewtonOptions, Scheme, Step,
};
use nalgebra::{SMatrix, SVector};
use std::time::Instant;

pub mod aluminium_membrane;
pub mod balloon_modes;
pub mod cap_limit_loads;
pub mod creep_life;
pub mod inflated_disk_modes;

/// One run.
#[derive(Debug, Clone)]
pub struct Row {
    /// Model: kind and element count (`axisym-25`, `sector90-256`, `5el`).
    pub model: String,
    /// Method: tangent route, path method or scheme, with its step where it varies.
    pub method: String,
    /// `f32` or `f64`.
    pub precision: &'static str,
    /// Relative error against the reference.
    pub error: f64,
    /// Wall time of the whole run, ms.
    pub wall_ms: f64,
    /// Newton iterations in all.
    pub iterations: usize,
}

/// The rows of one scene and what they are measured against.
#[derive(Debug, Clone)]
pub struct SceneStudy {
    /// Scene name (file suffix).
    pub scene: &'static str,
    /// The compared quantity and its reference (exact or converged), in full.
    pub reference: String,
    /// The compared quantity, short.
    pub quantity: &'static str,
    /// What it is compared against, short (`exact closed form`, `converged axisym-400`).
    pub against: &'static str,
    /// The runs.
    pub rows: Vec<Row>,
}

/// Run `f` and time it, ms; runs shorter than 30 ms are repeated twice more and the fastest
/// time kept (the machine is shared: the minimum is the cost, the rest is noise).
pub(crate) fn timed<T>(f: impl Fn() -> Result<T, SceneError>) -> Result<(T, f64), SceneError> {
    let t = Instant::now();
    let out = f()?;
    let mut best = t.elapsed().as_secs_f64() * 1e3;
    if best < 30.0 {
        for _ in 0..2 {
            let t = Instant::now();
            f()?;
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok((out, best))
}

pub(crate) fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Error targets of the cheapest-run summary: 1 % and 0.1 %.
pub const TARGETS: [f64; 2] = [1e-2, 1e-3];

impl SceneStudy {
    /// The cheapest run (least wall time) whose error is at most `target`, if any reaches it.
    pub fn cheapest(&self, target: f64) -> Option<&Row> {
        self.rows
            .iter()
            .filter(|r| r.error <= target)
            .min_by(|a, b| a.wall_ms.total_cmp(&b.wall_ms))
    }
}

/// How a frustum forms its force and tangent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Route {
    /// The production route: material-level AD chained with the exact kinematics (from u).
    Production,
    /// AD of the whole element energy (`Dual2SVec<F, 4>`) in the displacements u.
    ElementAd,
    /// The paper's hand-derived matrices (`membrane::hand`, strains from u), load stiffness
    /// included.
    Hand,
}

impl Route {
    fn name(self) -> &'static str {
        match self {
            Route::Production => "production AD",
            Route::ElementAd => "element-level AD",
            Route::Hand => "hand-derived",
        }
    }
}

/// A Mooney frustum whose kernel is chosen by [`Route`].
pub struct Routed<F: Float> {
    /// The element.
    pub element: Axisym2<F>,
    /// Its kernel.
    pub route: Route,
}

impl<F: Float> Element<F, Mooney<F>, 4> for Routed<F> {
    type State = ();
    fn initial_state(&self, _m: &Mooney<F>) {}
    fn internal(
        &self,
        index: usize,
        m: &Mooney<F>,
        x_ref: &SVector<F, 4>,
        u: &SVector<F, 4>,
        history: &[()],
        dt: F,
    ) -> Result<(F, SVector<F, 4>, SMatrix<F, 4, 4>), ElementError> {
        let err = |source: Axisym2Error| ElementError::Axisym2 {
            element: index,
            source,
        };
        match self.route {
            Route::Production => self.element.internal(index, m, x_ref, u, history, dt),
            Route::ElementAd => self.element.force_and_stiffness(m, u).map_err(err),
            Route::Hand => {
                // the same admissibility check as the AD routes
                self.element.admissible(u).map_err(err)?;
                Ok(mooney_axisym_hand(
                    m.c1(),
                    m.c2(),
                    self.element.thickness,
                    &self.element.x_ref,
                    u,
                ))
            }
        }
    }
    fn pressure_load(&self, x: &SVector<F, 4>) -> (SVector<F, 4>, SMatrix<F, 4, 4>) {
        match self.route {
            Route::Hand => pressure_axisym_hand(F::one(), x),
            _ => <Axisym2<F> as Element<F, Mooney<F>, 4>>::pressure_load(&self.element, x),
        }
    }
    fn metric_hessian(&self, x: &SVector<F, 4>) -> Option<SMatrix<F, 4, 4>> {
        <Axisym2<F> as Element<F, Mooney<F>, 4>>::metric_hessian(&self.element, x)
    }
}

fn routed<F: Float>(
    m: Model<F, Axisym2<F>, Mooney<F>, 4>,
    route: Route,
) -> Model<F, Routed<F>, Mooney<F>, 4> {
    Model {
        x_ref: m.x_ref,
        elements: m
            .elements
            .into_iter()
            .map(|element| Routed { element, route })
            .collect(),
        connectivity: m.connectivity,
        material: m.material,
        pressure: m.pressure,
        constraints: m.constraints,
    }
}

/// Tangent by a route or by finite differences.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tangent {
    /// An element kernel.
    Kernel(Route),
    /// Newton with a central-difference Jacobian of the production residual.
    FiniteDifferences,
}

impl Tangent {
    /// Every tangent, production first.
    pub fn all() -> [Tangent; 4] {
        [
            Tangent::Kernel(Route::Production),
            Tangent::Kernel(Route::ElementAd),
            Tangent::Kernel(Route::Hand),
            Tangent::FiniteDifferences,
        ]
    }
    fn name(self) -> &'static str {
        match self {
            Tangent::Kernel(r) => r.name(),
            Tangent::FiniteDifferences => "FD Jacobian",
        }
    }
}

/// Run `f` on the frustum model with tangent `t`.
fn with_tangent<F: Float, T>(
    m: Model<F, Axisym2<F>, Mooney<F>, 4>,
    t: Tangent,
    scale: f64,
    f: &dyn Fn(&dyn Traced<F>) -> Result<T, SceneError>,
) -> Result<T, SceneError> {
    let route = match t {
        Tangent::Kernel(r) => r,
        Tangent::FiniteDifferences => Route::Production,
    };
    let m = routed(m, route);
    let asm = Assembler::new(&m)?;
    match t {
        Tangent::FiniteDifferences => f(&FdJacobian { inner: &asm, scale }),
        Tangent::Kernel(_) => f(&asm),
    }
}

/// An equilibrium whose error type is shown as text (so runs over different wrappers share one
/// code path).
pub trait Traced<F: Float> {
    /// Arc length, its path as (λ, u) steps and located limits.
    fn arc(&self, opts: &ArcLengthOptions<'_, F>) -> Result<crate::solve::Path<F>, SceneError>;
    /// The state where g first reaches `target` on `path`.
    fn locate(
        &self,
        path: &crate::solve::Path<F>,
        g: &dyn Fn(&[F], F) -> f64,
        target: f64,
    ) -> Option<Step<F>>;
}

impl<F: Float, S: Equilibrium<F, Error = ElementError>> Traced<F> for S {
    fn arc(&self, opts: &ArcLengthOptions<'_, F>) -> Result<crate::solve::Path<F>, SceneError> {
        Ok(arc_length(self, opts)?)
    }
    fn locate(
        &self,
        path: &crate::solve::Path<F>,
        g: &dyn Fn(&[F], F) -> f64,
        target: f64,
    ) -> Option<Step<F>> {
        locate_where(self, path, g, target, &NewtonOptions::for_precision::<F>())
    }
}

fn iterations<F: Float>(path: &crate::solve::Path<F>) -> usize {
    path.steps.iter().map(|s| s.iterations).sum()
}

/// The Hart-Smith–Crisp disk (§6.4) as `n` frusta: the pressure at the comparison pole stretch.
fn disk_axisym<F: Float>(
    p: &disk::Params,
    n: usize,
    t: Tangent,
) -> Result<(f64, usize), SceneError> {
    let m = disk_axisym_model::<F>(p, n)?;
    let p_ref = crate::scenes::atlas::models::disk_reference_pressure(p);
    let l0 = p.radius / n as f64;
    // free dofs of the pole height z₀ and of the first node (r₁, z₁): equations 0, 1, 2
    let pole_stretch = move |u: &[F]| {
        let (dr, dz) = (l0 + u[1].as_f64(), u[2].as_f64() - u[0].as_f64());
        (dr * dr + dz * dz).sqrt() / l0
    };
    with_tangent(m, t, p.thickness, &|sys| {
        let stop = |s: &Step<F>| pole_stretch(&s.u) >= p.max_pole_stretch;
        let mut opts = ArcLengthOptions::new(F::of(0.02), F::of(1e6), &stop);
        opts.max_step_ratio = 4.0;
        let path = sys.arc(&opts)?;
        let at = sys
            .locate(&path, &|u, _| pole_stretch(u), p.compare_stretch)
            .ok_or(SceneError::Path("never reached the stretch".into()))?;
        Ok((at.lambda.as_f64() * p_ref, iterations(&path)))
    })
}

/// The disk: axisymmetric meshes in f64 and f32, triangle sectors, and the four tangents.
pub fn disk() -> Result<SceneStudy, SceneError> {
    let p = disk::Params::hart_smith_crisp();
    // the exact membrane solution (shooting; an independent Ritz solution agrees to 1e-8)
    let reference = crate::exact::inflated_disk::inflated_disk(
        p.c1,
        p.c2,
        p.radius,
        p.thickness,
        p.compare_stretch,
    )
    .map_err(SceneError::from)?
    .pressure;
    let mut rows = Vec::new();
    let prod = Tangent::Kernel(Route::Production);
    for n in [6, 12, 25, 50, 100, 200] {
        let ((v, it), t) = timed(|| disk_axisym::<f64>(&p, n, prod))?;
        rows.push(row(
            format!("axisym-{n}"),
            prod.name(),
            "f64",
            rel(v, reference),
            t,
            it,
        ));
        if let Ok(((v, it), t)) = timed(|| disk_axisym::<f32>(&p, n, prod)) {
            rows.push(row(
                format!("axisym-{n}"),
                prod.name(),
                "f32",
                rel(v, reference),
                t,
                it,
            ));
        }
    }
    for tg in Tangent::all().into_iter().skip(1) {
        let ((v, it), t) = timed(|| disk_axisym::<f64>(&p, 25, tg))?;
        rows.push(row(
            "axisym-25".into(),
            tg.name(),
            "f64",
            rel(v, reference),
            t,
            it,
        ));
    }
    for d in disk::Discretization::study().into_iter().skip(4) {
        let (r, t) = timed(|| disk::run::<f64>(&p, d))?;
        if let Some(v) = r.pressure_at_compare {
            rows.push(row(
                r.model,
                prod.name(),
                "f64",
                rel(v, reference),
                t,
                r.iterations,
            ));
        }
    }
    // the quarter-disk triangles in f32 (positions X + u lose digits on the flat start)
    let quarter = disk::Discretization::study()[4];
    if let Ok((r, t)) = timed(|| disk::run::<f32>(&p, quarter)) {
        if let Some(v) = r.pressure_at_compare {
            rows.push(row(
                r.model,
                prod.name(),
                "f32",
                rel(v, reference),
                t,
                r.iterations,
            ));
        }
    }
    Ok(SceneStudy {
        scene: "disk",
        quantity: "pressure at pole stretch 5.5",
        against: "exact membrane solution",
        reference: format!(
            "pressure at pole stretch {} against the exact membrane solution {reference:.6} kg/cm²",
            p.compare_stretch
        ),
        rows,
    })
}

pub(crate) fn row(
    model: String,
    method: &str,
    precision: &'static str,
    error: f64,
    wall_ms: f64,
    it: usize,
) -> Row {
    Row {
        model,
        method: method.into(),
        precision,
        error,
        wall_ms,
        iterations: it,
    }
}

/// The balloon's pressure maximum against the closed form.
fn balloon_max<F: Float>(p: &balloon::Params, t: Tangent) -> Result<(f64, usize), SceneError> {
    let m = balloon_model::<F>(p)?;
    let p_ref = crate::scenes::atlas::models::balloon_reference_pressure(p);
    let n = p.elements;
    // the equator radius is global dof 2n; the pole r (dof 0) is fixed, so it is equation 2n − 1
    let eq = 2 * n - 1;
    let radius = p.radius;
    with_tangent(m, t, p.radius * 1e-2, &|sys| {
        let stop = |s: &Step<F>| s.u[eq].as_f64() / radius >= 1.0;
        let mut opts = ArcLengthOptions::new(F::of(0.05), F::of(50.0), &stop);
        opts.max_step_ratio = 2.0;
        let path = sys.arc(&opts)?;
        let c = path
            .critical
            .iter()
            .find(|c| c.kind == CriticalKind::LimitMaximum)
            .ok_or(SceneError::Path("no pressure maximum".into()))?;
        Ok((c.step.lambda.as_f64() * p_ref, iterations(&path)))
    })
}

/// The balloon: meshes in f64 and f32 and the four tangents.
pub fn balloon() -> Result<SceneStudy, SceneError> {
    let base = balloon::Params::standard();
    let (_, exact) = balloon_pressure_maximum(base.c1, base.c2, base.radius, base.thickness)?;
    let prod = Tangent::Kernel(Route::Production);
    let mut rows = Vec::new();
    for n in [4, 8, 16, 32, 64] {
        let p = balloon::Params {
            elements: n,
            ..base.clone()
        };
        let ((v, it), t) = timed(|| balloon_max::<f64>(&p, prod))?;
        rows.push(row(
            format!("axisym-{n}"),
            prod.name(),
            "f64",
            rel(v, exact),
            t,
            it,
        ));
        if let Ok(((v, it), t)) = timed(|| balloon_max::<f32>(&p, prod)) {
            rows.push(row(
                format!("axisym-{n}"),
                prod.name(),
                "f32",
                rel(v, exact),
                t,
                it,
            ));
        }
    }
    let p = balloon::Params {
        elements: 16,
        ..base.clone()
    };
    for tg in Tangent::all().into_iter().skip(1) {
        let ((v, it), t) = timed(|| balloon_max::<f64>(&p, tg))?;
        rows.push(row(
            "axisym-16".into(),
            tg.name(),
            "f64",
            rel(v, exact),
            t,
            it,
        ));
    }
    Ok(SceneStudy {
        scene: "balloon",
        quantity: "pressure maximum",
        against: "exact closed form",
        reference: format!("pressure maximum against the exact {exact:.6} kg/cm² (closed form)"),
        rows,
    })
}

/// The sheet of §6.3 (20 cm, clamped grips): the grip force at stretch 2 against the
/// independent Q9 reference [`crate::exact::sheet_reference::EDGE_FORCE_KG`] (Richardson
/// extrapolated, ± 1.2·10⁻⁷ kg), CST meshes in f64 and f32.
pub fn sheet() -> Result<SceneStudy, SceneError> {
    use crate::exact::sheet_reference::{EDGE_FORCE_ERR_KG, EDGE_FORCE_KG};
    let p = sheet::Params::paper(20.0);
    let reference = EDGE_FORCE_KG;
    let mut rows = Vec::new();
    for n in [1, 2, 3, 4, 6, 8, 12] {
        let (r, t) = timed(|| sheet::run::<f64>(&p, n))?;
        rows.push(row(
            format!("tri-{}", r.elements),
            "production AD",
            "f64",
            rel(r.edge_force_kg, reference),
            t,
            r.iterations,
        ));
        if let Ok((r, t)) = timed(|| sheet::run::<f32>(&p, n)) {
            rows.push(row(
                format!("tri-{}", r.elements),
                "production AD",
                "f32",
                rel(r.edge_force_kg, reference),
                t,
                r.iterations,
            ));
        }
    }
    Ok(SceneStudy {
        scene: "sheet",
        quantity: "grip force at stretch 2",
        against: "independent Q9 reference",
        reference: format!(
            "grip force at stretch 2 against the independent extrapolated Q9 value {reference:.9} ± {EDGE_FORCE_ERR_KG:.0e} kg (exact::sheet_reference)"
        ),
        rows,
    })
}

pub(crate) fn cap_limit<F: Float>(
    p: &cap::Params,
    n: usize,
    g: (usize, usize),
    m: cap::Method,
) -> Result<(f64, usize), SceneError> {
    let r = cap::run::<F>(p, n, g, m)?;
    let q = match m {
        cap::Method::ArcLength => r
            .limits
            .iter()
            .find(|l| l.0 == CriticalKind::LimitMaximum)
            .map(|l| l.2)
            .ok_or(SceneError::Path("no limit point".into()))?,
        cap::Method::LoadReversal { .. } => {
            // the first load maximum (the path rises again past its minimum)
            let mut best = f64::NEG_INFINITY;
            for p in &r.points {
                if p.1 < best {
                    break;
                }
                best = p.1;
            }
            best
        }
    };
    Ok((q, r.iterations))
}

fn method_name(m: cap::Method) -> String {
    match m {
        cap::Method::ArcLength => "arc length".into(),
        cap::Method::LoadReversal { dq } => format!("load reversal dq={dq}"),
    }
}

/// The worst relative limit-load error over `cases` (caps and their reference q) of one model and
/// method, and the iterations of all the runs.
pub(crate) fn cap_worst<F: Float>(
    cases: &[(cap::Params, f64)],
    n: usize,
    g: (usize, usize),
    m: cap::Method,
) -> Result<(f64, usize), SceneError> {
    let mut worst = (0.0f64, 0);
    for (p, reference) in cases {
        let (q, it) = cap_limit::<F>(p, n, g, m)?;
        worst = (worst.0.max(rel(q, *reference)), worst.1 + it);
    }
    Ok(worst)
}

/// Shell caps: meshes, Gauss rules, path methods and f32; every row the worst error over `cases`
/// (one cap or several, each with its reference limit load).
pub(crate) fn cap_study(
    scene: &'static str,
    cases: &[(cap::Params, f64)],
    what: String,
    labels: (&'static str, &'static str),
    meshes: &[usize],
    base_n: usize,
    dqs: &[f64],
) -> Result<SceneStudy, SceneError> {
    let mut rows = Vec::new();
    let al = cap::Method::ArcLength;
    for &n in meshes {
        let ((e, it), t) = timed(|| cap_worst::<f64>(cases, n, (4, 3), al))?;
        rows.push(row(format!("{n}el"), "arc length", "f64", e, t, it));
    }
    if let Ok(((e, it), t)) = timed(|| cap_worst::<f32>(cases, base_n, (4, 3), al)) {
        rows.push(row(format!("{base_n}el"), "arc length", "f32", e, t, it));
    }
    for g in [(3, 3), (2, 3), (4, 2)] {
        if let Ok(((e, it), t)) = timed(|| cap_worst::<f64>(cases, base_n, g, al)) {
            rows.push(row(
                format!("{base_n}el"),
                &format!("arc length, Gauss {}×{}", g.0, g.1),
                "f64",
                e,
                t,
                it,
            ));
        }
    }
    for &dq in dqs {
        let m = cap::Method::LoadReversal { dq };
        if let Ok(((e, it), t)) = timed(|| cap_worst::<f64>(cases, base_n, (4, 3), m)) {
            rows.push(row(format!("{base_n}el"), &method_name(m), "f64", e, t, it));
        }
    }
    Ok(SceneStudy {
        scene,
        reference: what,
        quantity: labels.0,
        against: labels.1,
        rows,
    })
}

/// The hinged shallow cap (Fig. 3): limit load against the exact shallow-shell solution.
pub fn shallow_cap() -> Result<SceneStudy, SceneError> {
    let p = cap::Params::shallow(Edge::Hinged);
    let exact = crate::scenes::atlas::cells::hinged_exact(&p)?;
    cap_study(
        "shallow_cap",
        &[(p, exact)],
        format!(
            "hinged-cap limit load q = p/p_cl against the exact shallow-shell value {exact:.5}"
        ),
        ("hinged-cap limit load q", "exact shallow-shell"),
        &[2, 3, 4, 5, 8, 12],
        5,
        &[0.02, 0.01, 0.005, 0.0025],
    )
}

/// The PMMA window (Fig. 4, instantaneous): upper critical load against the independent
/// shooting solution.
pub fn pmma() -> Result<SceneStudy, SceneError> {
    use crate::exact::reissner_cap::{ReissnerCap, ReissnerOptions, ShellModel};
    let p = cap::Params::pmma();
    // the element's own continuum (plane sections, 8 points through the thickness) by shooting:
    // 100 RK4 steps are within 1e-6 of the 400-step value (4th order)
    let opts = ReissnerOptions {
        model: ShellModel::Degenerate { n_zeta: 8 },
        steps: 100,
    };
    let window = ReissnerCap::new(p.spherical_cap(), opts)?.window(9.0, 12)?;
    let reference = window.upper.p / p.p_classical();
    cap_study(
        "pmma",
        &[(p, reference)],
        format!(
            "upper critical q = p/p_cl against the independent shooting solution of the same continuum (exact::reissner_cap) {reference:.6} ({:.4} psi)",
            window.upper.p
        ),
        ("upper critical load q", "independent shooting"),
        &[2, 3, 4, 6, 12],
        6,
        &[0.04, 0.02, 0.01],
    )
}

/// Creep of the window at 1320 psi: snap (or passage) time against full Newton with 80 steps
/// per decade.
pub fn creep() -> Result<SceneStudy, SceneError> {
    let pressure = creep::PAPER_PRESSURES[1];
    let fine = creep::CreepRun {
        steps_per_decade: 80.0,
        ..creep::CreepRun::default()
    };
    let reference = creep::creep::<f64>(pressure, Scheme::Newton, &fine)?
        .outcome
        .time()
        .ok_or(SceneError::Path(
            "the reference history did not snap".into(),
        ))?;
    let mut rows = Vec::new();
    for scheme in [Scheme::Newton, Scheme::PaperFix, Scheme::Paper] {
        for spd in [5.0, 10.0, 20.0, 40.0] {
            let run = creep::CreepRun {
                steps_per_decade: spd,
                ..creep::CreepRun::default()
            };
            let (c, t) = timed(|| creep::creep::<f64>(pressure, scheme, &run))?;
            if let Some(ts) = c.outcome.time() {
                rows.push(row(
                    "6el".into(),
                    &format!("{} {spd}/decade", scheme.name()),
                    "f64",
                    rel(ts, reference),
                    t,
                    c.steps,
                ));
            }
        }
    }
    Ok(SceneStudy {
        scene: "creep",
        quantity: "snap time at 1320 psi",
        against: "converged Newton 80/decade",
        reference: format!("snap time at {pressure} psi against full Newton with 80 steps per decade ({reference:.4e} h)"),
        rows,
    })
}

/// The natural-rubber disk (§6.5, h/a ≈ 10⁻³): the pressure at pole stretch 3 against the
/// converged 400-frustum value, axisymmetric meshes and the quarter-disk triangles, f64 and f32.
pub fn natural_rubber_disk() -> Result<SceneStudy, SceneError> {
    let p = disk::Params::natural_rubber();
    let at = |r: disk::DiskPath| match r.pressure_at_compare {
        Some(v) => Ok((v, r.model, r.iterations)),
        None => Err(SceneError::Path(format!(
            "{} never reached the stretch",
            r.model
        ))),
    };
    let (reference, _, _) = at(disk::run::<f64>(&p, disk::Discretization::Axisym(400))?)?;
    let mut rows = Vec::new();
    let prod = Tangent::Kernel(Route::Production);
    let models = [6, 12, 25, 50, 100]
        .map(disk::Discretization::Axisym)
        .into_iter()
        .chain([disk::Discretization::study()[4]]);
    for d in models {
        let ((v, model, it), t) = timed(|| at(disk::run::<f64>(&p, d)?))?;
        rows.push(row(model, prod.name(), "f64", rel(v, reference), t, it));
        if let Ok(((v, model, it), t)) = timed(|| at(disk::run::<f32>(&p, d)?)) {
            rows.push(row(model, prod.name(), "f32", rel(v, reference), t, it));
        }
    }
    Ok(SceneStudy {
        scene: "natural_rubber_disk",
        quantity: "pressure at pole stretch 3",
        against: "converged axisym-400",
        reference: format!(
            "pressure at pole stretch {} against the converged axisym-400 value {reference:.6e} kg/cm²",
            p.compare_stretch
        ),
        rows,
    })
}

/// The stiffened panel (Oden & Kubitza §6.1, Kuhn's shear-lag case): the edge-bar
/// stress at x = L − 2b against the converged 192 × 32 mesh.
pub fn panel() -> Result<SceneStudy, SceneError> {
    let p = panel::Params::paper();
    let x = p.length - 2.0 * p.half_width;
    let stress = |nx: usize, ny: usize| -> Result<(f64, String, usize), SceneError> {
        let r = panel::run::<f64>(&p, nx, ny)?;
        Ok((panel::stress_at(&r.exterior, x), r.model, r.iterations))
    };
    let (reference, ref_model, _) = stress(192, 32)?;
    let mut rows = Vec::new();
    for (nx, ny) in [(6, 1), (12, 2), (24, 4), (48, 8), (96, 16)] {
        let ((s, model, it), t) = timed(|| stress(nx, ny))?;
        rows.push(row(model, "production AD", "f64", rel(s, reference), t, it));
    }
    Ok(SceneStudy {
        scene: "panel",
        quantity: "edge-bar stress at x = L − 2b",
        against: "converged 192 × 32",
        reference: format!(
            "edge-bar stress at x = L − 2b against the converged {ref_model} value {reference:.5} kg/cm²"
        ),
        rows,
    })
}

/// Kelvin–Voigt creep of the sheet under a dead stress E·10⁻⁴: the worst strain error along
/// the history against the large-strain uniaxial reference (RK4, 10⁴ steps per τ), relative to
/// the final strain P/E, by steps per decade.
pub fn voigt_creep() -> Result<SceneStudy, SceneError> {
    let base = voigt::SheetParams::standard();
    let stress = base.young * 1e-4;
    let mut rows = Vec::new();
    for spd in [2.0, 5.0, 10.0, 20.0, 60.0, 200.0] {
        let sp = voigt::SheetParams {
            steps_per_decade: spd,
            ..base.clone()
        };
        let (c, t) = timed(|| voigt::sheet_creep::<f64>(&sp, stress))?;
        let times: Vec<f64> = c.points.iter().map(|q| q.0).collect();
        let exact = sp.large_strain(stress, &times);
        let worst = c
            .points
            .iter()
            .zip(&exact)
            .map(|(q, e)| (q.1 - e).abs() / (stress / sp.young))
            .fold(0.0, f64::max);
        rows.push(row(
            "sheet".into(),
            &format!("Newton {spd}/decade"),
            "f64",
            worst,
            t,
            c.iterations,
        ));
    }
    Ok(SceneStudy {
        scene: "voigt_creep",
        quantity: "worst strain along the history",
        against: "large-strain RK4 reference",
        reference: format!(
            "worst |E₁₁ − E_ref|/(P/E) over the history to t = {} s, against the large-strain uniaxial Kelvin–Voigt ODE by RK4 (10⁴ steps per τ)",
            base.t_end
        ),
        rows,
    })
}

/// The prestressed clamped disk: the worst of its lowest transverse frequencies against the
/// closed form, axisymmetric meshes and whole-disk triangle meshes.
pub fn prestressed_modes() -> Result<SceneStudy, SceneError> {
    let p = modes::PrestressParams::standard();
    let wanted = 4;
    let worst = |r: &modes::PrestressRun| {
        r.rows
            .iter()
            .map(|m| rel(m.omega, m.omega_exact))
            .fold(0.0, f64::max)
    };
    let mut rows = Vec::new();
    let models = [8, 16, 32, 64]
        .map(modes::PrestressModel::Axisym)
        .into_iter()
        .chain([4, 8].map(|rings| modes::PrestressModel::Disk { rings }));
    for m in models {
        let (r, t) = timed(|| modes::prestressed_disk::<f64>(&p, m, wanted))?;
        // a mesh that resolves none of the wanted modes has no error to show
        if !r.rows.is_empty() {
            rows.push(row(
                r.model.clone(),
                "production AD",
                "f64",
                worst(&r),
                t,
                0,
            ));
        }
    }
    Ok(SceneStudy {
        scene: "prestressed_modes",
        quantity: "worst of the lowest transverse frequencies",
        against: "exact closed form",
        reference: format!(
            "worst relative error of the lowest {wanted} transverse frequencies (of those the model resolves) against the closed-form prestressed-membrane frequencies"
        ),
        rows,
    })
}

/// Every scene study.
pub fn all() -> Result<Vec<SceneStudy>, SceneError> {
    Ok(vec![
        disk()?,
        sheet()?,
        balloon()?,
        shallow_cap()?,
        pmma()?,
        creep()?,
        natural_rubber_disk()?,
        panel()?,
        voigt_creep()?,
        prestressed_modes()?,
        aluminium_membrane::study()?,
        creep_life::study()?,
        inflated_disk_modes::study()?,
        balloon_modes::study()?,
        cap_limit_loads::study()?,
    ])
}
