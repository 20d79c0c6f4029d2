//! The runs of the stability atlas, one function per group of cells.
use super::models::{
    balloon_frusta, balloon_reference_pressure, cap_problem, disk_frusta, disk_reference_pressure,
    open_tube_frusta, Frusta,
};
use super::{
    classify, convergence_rate, failed_iterations, outcome_of, AtlasCell, Outcome, INACCURATE,
};
use crate::assemble::PressureTangent;
use crate::exact::balloon::balloon_pressure_maximum;
use crate::exact::shallow_cap::{cap_limit_load, CapEdge, CapOptions};
use crate::model::Dof;
use crate::scalar::Float;
use crate::scenes::{balloon, cap, creep, disk, SceneError};
use crate::shell::Edge;
use crate::solve::{
    arc_length, displacement_control, load_control, load_reversal, newton, ArcLengthOptions,
    CriticalKind, Equilibrium, LinearSolver, NewtonOptions, Path, PathError, Scheme, Step,
    Undamped,
};
use std::time::Instant;

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// A scene whose path passes a load maximum, with the quantities the path methods need.
struct LimitScene<'a, S> {
    name: &'static str,
    sys: &'a S,
    /// Free dof of the controlled displacement and its sign (the apex w of a cap is negative).
    dof: usize,
    sign: f64,
    /// Stop when the controlled displacement reaches this.
    end: f64,
    /// The reference load maximum (load factor) and what it is.
    reference: f64,
    /// First load factor of arc length; Δλ of load reversal.
    first: f64,
    dq: f64,
}

/// The hinged cap's exact shallow-shell limit load at the cap's own ν (40 modes).
pub fn hinged_exact(p: &cap::Params) -> Result<f64, SceneError> {
    let opts = CapOptions {
        edge: CapEdge::Hinged,
        nu: p.nu,
        modes: 40,
    };
    Ok(cap_limit_load(p.lambda(), &opts)
        .map_err(SceneError::from)?
        .q_limit)
}

/// The load factor of the first load maximum along a path (the last step before λ first
/// decreases; the largest λ if it never does).
fn first_peak<F: Float>(path: &Path<F>) -> f64 {
    let mut best = f64::NEG_INFINITY;
    for s in &path.steps {
        let l = s.lambda.as_f64();
        if l < best {
            return best;
        }
        best = l;
    }
    best
}

/// Largest load factor on a path.
fn peak<F: Float>(path: &Path<F>) -> f64 {
    path.steps
        .iter()
        .map(|s| s.lambda.as_f64())
        .fold(f64::NEG_INFINITY, f64::max)
}

fn iterations<F: Float>(path: &Path<F>) -> usize {
    path.steps.iter().map(|s| s.iterations).sum()
}

/// A converged increment more than this many times the tangent predictor's is a jump.
pub const JUMP_RATIO: f64 = 4.0;

/// The first load step whose converged increment |Δu| exceeds [`JUMP_RATIO`] times the tangent
/// predictor Δλ|K⁻¹q| from the step before: (step index, ratio).
fn first_jump<F: Float, S: Equilibrium<F>>(sys: &S, path: &Path<F>) -> Option<(usize, f64)> {
    let mut lin = LinearSolver::new();
    let mut prev: (Vec<F>, F) = (vec![F::zero(); sys.n()], F::zero());
    for (k, s) in path.steps.iter().enumerate() {
        let ev = sys.evaluate(&prev.0, prev.1).ok()?;
        let v = lin.factor_tangent(&ev).and_then(|f| f.solve(&ev.load));
        if let (Ok(v), true) = (v, k > 0) {
            let dl = (s.lambda - prev.1).as_f64();
            let pred = dl.abs() * v.iter().map(|x| x.as_f64().powi(2)).sum::<f64>().sqrt();
            let du =
                s.u.iter()
                    .zip(&prev.0)
                    .map(|(a, b)| (*a - *b).as_f64().powi(2))
                    .sum::<f64>()
                    .sqrt();
            if du > JUMP_RATIO * pred {
                return Some((k, du / pred));
            }
        }
        prev = (s.u.clone(), s.lambda);
    }
    None
}

fn failure<F: Float, E: std::error::Error>(
    scene: &'static str,
    method: &str,
    e: &PathError<F, E>,
    reference: f64,
    t: Instant,
) -> AtlasCell {
    let (outcome, reason) = classify(&e.source);
    let lam = peak(&e.converged);
    AtlasCell {
        scene,
        method: method.into(),
        outcome,
        reason: format!(
            "{reason} (last converged λ = {:.4}, reference maximum {:.4})",
            if lam.is_finite() { lam } else { 0.0 },
            reference
        ),
        iterations: iterations(&e.converged) + failed_iterations(&e.source),
        wall_ms: ms(t),
        error: None,
        rate: None,
    }
}

fn finished(
    scene: &'static str,
    method: &str,
    error: f64,
    iterations: usize,
    what: String,
    t: Instant,
) -> AtlasCell {
    let outcome = if error > INACCURATE {
        Outcome::Inaccurate
    } else {
        Outcome::Converged
    };
    AtlasCell {
        scene,
        method: method.into(),
        outcome,
        reason: what,
        iterations,
        wall_ms: ms(t),
        error: Some(error),
        rate: None,
    }
}

/// Load control, displacement control, arc length and load reversal through a load maximum.
fn path_methods<F: Float, S: Equilibrium<F>>(sc: &LimitScene<'_, S>) -> Vec<AtlasCell> {
    let opts = NewtonOptions::for_precision::<F>();
    let monitor = |u: &[F]| sc.sign * u[sc.dof].as_f64();
    let mut out = Vec::new();
    // load control in 23 equal steps to 1.2 × the reference maximum (no step lands on it)
    let t = Instant::now();
    let loads: Vec<F> = (1..=23)
        .map(|k| F::of(1.2 * sc.reference * k as f64 / 23.0))
        .collect();
    out.push(match load_control(sc.sys, &loads, &opts) {
        Ok(path) => match first_jump(sc.sys, &path) {
            Some((k, ratio)) => AtlasCell {
                scene: sc.name,
                method: "load control".into(),
                outcome: Outcome::WrongBranch,
                reason: format!(
                    "step {k} to λ = {:.4} jumped: |Δu| = {ratio:.1} × the tangent predictor (past the maximum {:.4}, onto the far branch)",
                    path.steps[k].lambda.as_f64(),
                    sc.reference
                ),
                iterations: iterations(&path),
                wall_ms: ms(t),
                error: None,
                rate: None,
            },
            None => finished(
                sc.name,
                "load control",
                0.0,
                iterations(&path),
                "reached 1.2 × the reference maximum without a jump".into(),
                t,
            ),
        },
        Err(e) => failure(sc.name, "load control", &e, sc.reference, t),
    });
    // displacement control in 60 equal steps of the controlled displacement
    let t = Instant::now();
    let targets: Vec<F> = (1..=60)
        .map(|k| F::of(sc.end * k as f64 / 60.0 / sc.sign))
        .collect();
    out.push(
        match displacement_control(sc.sys, sc.dof, &targets, &opts) {
            Ok(path) => finished(
                sc.name,
                "displacement control",
                rel(first_peak(&path), sc.reference),
                iterations(&path),
                format!(
                    "passed the maximum; first load maximum of the 60 steps λ = {:.4}",
                    first_peak(&path)
                ),
                t,
            ),
            Err(e) => failure(sc.name, "displacement control", &e, sc.reference, t),
        },
    );
    // arc length with the located limit point
    let t = Instant::now();
    let stop = |s: &Step<F>| monitor(&s.u) >= sc.end;
    let mut al = ArcLengthOptions::new(F::of(sc.first), F::of(1e3 * sc.reference), &stop);
    al.max_step_ratio = 3.0;
    out.push(match arc_length(sc.sys, &al) {
        Ok(path) => match path
            .critical
            .iter()
            .find(|c| c.kind == CriticalKind::LimitMaximum)
        {
            Some(c) => finished(
                sc.name,
                "arc length",
                rel(c.step.lambda.as_f64(), sc.reference),
                iterations(&path),
                format!("located the maximum λ = {:.5}", c.step.lambda.as_f64()),
                t,
            ),
            None => AtlasCell {
                scene: sc.name,
                method: "arc length".into(),
                outcome: Outcome::WrongBranch,
                reason: "no load maximum on the traced path".into(),
                iterations: iterations(&path),
                wall_ms: ms(t),
                error: None,
                rate: None,
            },
        },
        Err(e) => failure(sc.name, "arc length", &e, sc.reference, t),
    });
    // the paper's load reversal (one correction per step, reversed when det K changes sign)
    let t = Instant::now();
    let stop_lr = |s: &Step<F>| monitor(&s.u) >= sc.end;
    out.push(
        match load_reversal(sc.sys, F::of(sc.dq), 20_000, &stop_lr) {
            Ok(path) => finished(
                sc.name,
                "load reversal",
                rel(first_peak(&path), sc.reference),
                iterations(&path),
                format!(
                    "Δλ = {}: first reversal at λ = {:.4} (drift of the unbalanced force)",
                    sc.dq,
                    first_peak(&path)
                ),
                t,
            ),
            Err(e) => failure(sc.name, "load reversal", &e, sc.reference, t),
        },
    );
    out
}

/// The hinged shallow cap (Larsen & Popov Fig. 3), 5 elements, against the exact limit load.
pub fn hinged_cap_paths() -> Result<Vec<AtlasCell>, SceneError> {
    let p = cap::Params::shallow(Edge::Hinged);
    let exact = hinged_exact(&p)?;
    cap_paths("hinged cap", &p, 5, exact, 0.005)
}

/// The PMMA window (Larsen & Popov Fig. 4, instantaneous), 6 elements, against the converged
/// maximum of 24 elements by arc length.
pub fn pmma_paths() -> Result<Vec<AtlasCell>, SceneError> {
    let p = cap::Params::pmma();
    let reference = cap::run::<f64>(&p, 24, (4, 3), cap::Method::ArcLength)?
        .limits
        .iter()
        .find(|l| l.0 == CriticalKind::LimitMaximum)
        .map(|l| l.2)
        .ok_or(SceneError::Path("no maximum on the 24-element path".into()))?;
    cap_paths("PMMA window", &p, 6, reference, 0.01)
}

/// Every path method through a cap of `n` elements (full Gauss rule), followed by its apex
/// deflection w/h, against the limit load `reference`; `dq` is the load-reversal step.
fn cap_paths(
    name: &'static str,
    p: &cap::Params,
    n: usize,
    reference: f64,
    dq: f64,
) -> Result<Vec<AtlasCell>, SceneError> {
    let (problem, dof) = cap_problem::<f64>(p, n, (4, 3))?;
    Ok(path_methods(&LimitScene {
        name,
        sys: &problem,
        dof,
        sign: -1.0 / p.thickness,
        end: p.max_w_over_h,
        reference,
        first: 0.02,
        dq,
    }))
}

/// The Mooney balloon through its pressure maximum, 32 frusta, against the closed form.
pub fn balloon_paths() -> Result<Vec<AtlasCell>, SceneError> {
    let p = balloon::Params::standard();
    let (_, p_max) =
        balloon_pressure_maximum(p.c1, p.c2, p.radius, p.thickness).map_err(SceneError::from)?;
    let problem = balloon_frusta::<f64>(&p)?.problem(PressureTangent::Exact)?;
    let dof = problem
        .equation(p.elements, Dof::R)
        .ok_or(SceneError::Path("equator fixed".into()))?;
    Ok(path_methods(&LimitScene {
        name: "balloon",
        sys: &problem,
        dof,
        sign: 1.0 / p.radius,
        end: 2.0,
        reference: p_max / balloon_reference_pressure(&p),
        first: 0.05,
        dq: 0.01,
    }))
}

/// Plain Newton against the damped start on the flat clamped disk at its first load level:
/// `n` frusta (the axisymmetric model).
pub fn flat_start(n: usize) -> Result<Vec<AtlasCell>, SceneError> {
    let p = disk::Params::hart_smith_crisp();
    let problem = disk_frusta::<f64>(&p, n)?.problem(PressureTangent::Exact)?;
    let opts = NewtonOptions::for_precision::<f64>();
    let lambda = 0.02;
    let mut out = Vec::new();
    for (method, damped) in [("plain Newton", false), ("damped start", true)] {
        let t = Instant::now();
        let mut lin = LinearSolver::new();
        let u0 = vec![0.0; problem.n()];
        let res = if damped {
            newton(&problem, &mut lin, u0, lambda, &opts)
        } else {
            newton(&Undamped(&problem), &mut lin, u0, lambda, &opts)
        };
        out.push(match res {
            Ok(r) => AtlasCell {
                scene: "flat disk",
                method: method.into(),
                outcome: Outcome::Converged,
                reason: format!(
                    "converged from the flat state at p = {:.2e} kg/cm²",
                    lambda * disk_reference_pressure(&p)
                ),
                iterations: r.iterations,
                wall_ms: ms(t),
                error: None,
                rate: None,
            },
            Err(e) => {
                let (outcome, reason) = classify(&e);
                AtlasCell {
                    scene: "flat disk",
                    method: method.into(),
                    outcome,
                    reason: format!("from the flat state: {reason}"),
                    iterations: failed_iterations(&e),
                    wall_ms: ms(t),
                    error: None,
                    rate: None,
                }
            }
        });
    }
    Ok(out)
}

/// One Newton solve from the converged state at λ_a (reached with the exact pressure tangent)
/// to λ_b with each pressure tangent; the reported error is |R|'s last contraction, the reason
/// the observed order.
fn tangent_modes<F: Float>(
    scene: &'static str,
    frusta: &Frusta<F>,
    lambda_a: f64,
    lambda_b: f64,
) -> Result<Vec<AtlasCell>, SceneError> {
    let opts = NewtonOptions::for_precision::<F>();
    let steps: Vec<F> = (1..=10)
        .map(|k| F::of(lambda_a * k as f64 / 10.0))
        .collect();
    let start = match load_control(&frusta.problem(PressureTangent::Exact)?, &steps, &opts) {
        Ok(p) => p.steps.last().map(|s| s.u.clone()),
        Err(_) => None,
    };
    let mut out = Vec::new();
    let Some(u_a) = start else {
        return Ok(out);
    };
    for (method, mode) in [
        ("exact pressure tangent", PressureTangent::Exact),
        ("symmetrised pressure tangent", PressureTangent::Symmetrised),
        ("no pressure tangent", PressureTangent::None),
    ] {
        let problem = frusta.problem(mode)?;
        let t = Instant::now();
        let mut lin = LinearSolver::new();
        let res = newton(&problem, &mut lin, u_a.clone(), F::of(lambda_b), &opts);
        out.push(match res {
            Ok(r) => {
                let floor = 10.0 * r.evaluation.roundoff;
                let rate = convergence_rate(&r.history, floor);
                let reason = match rate {
                    Some(rt) => format!(
                        "{}: observed order {:.2}, last contraction {:.1e}",
                        rt.name(),
                        rt.order,
                        rt.contraction
                    ),
                    None => "converged in too few steps to measure an order".into(),
                };
                AtlasCell {
                    scene,
                    method: method.into(),
                    outcome: Outcome::Converged,
                    reason,
                    iterations: r.iterations,
                    wall_ms: ms(t),
                    error: None,
                    rate,
                }
            }
            Err(e) => {
                let (outcome, reason) = classify(&e);
                AtlasCell {
                    scene,
                    method: method.into(),
                    outcome,
                    reason: format!("none: {reason}"),
                    iterations: failed_iterations(&e),
                    wall_ms: ms(t),
                    error: None,
                    rate: None,
                }
            }
        });
    }
    Ok(out)
}

/// Pressure tangents on the disk (25 frusta, λ 1 → 1.5) and the balloon (32 frusta,
/// λ 0.4 → 0.5, below its maximum), whose boundaries are held or closed (the assembled tangent
/// is symmetric), and on the open tube (32 frusta, λ 0.2 → 0.3), whose loaded end is free (it
/// is not: the free-end term 2πpr).
pub fn pressure_tangents() -> Result<Vec<AtlasCell>, SceneError> {
    let pd = disk::Params::hart_smith_crisp();
    let md = disk_frusta::<f64>(&pd, 25)?;
    let mut out = tangent_modes("disk (pressure tangent)", &md, 1.0, 1.5)?;
    let pb = balloon::Params::standard();
    let mb = balloon_frusta::<f64>(&pb)?;
    out.extend(tangent_modes("balloon (pressure tangent)", &mb, 0.4, 0.5)?);
    let mt = open_tube_frusta::<f64>(&pb, 32)?;
    out.extend(tangent_modes(
        "open tube (pressure tangent)",
        &mt,
        0.2,
        0.3,
    )?);
    Ok(out)
}

/// The thin natural-rubber disk (§6.5, h/a ≈ 10⁻³) traced in f32 and f64: the pressure at the
/// comparison pole stretch, f32 against f64.
pub fn precision() -> Result<Vec<AtlasCell>, SceneError> {
    let p = disk::Params::natural_rubber();
    let mut out = Vec::new();
    for d in [
        disk::Discretization::Axisym(50),
        disk::Discretization::Sector {
            degrees: 90.0,
            rings: 8,
            m: 2,
        },
    ] {
        let t = Instant::now();
        let r64 = disk::run::<f64>(&p, d)?;
        let ms64 = ms(t);
        let p64 = r64.pressure_at_compare.ok_or(SceneError::Path(
            "f64 path never reached the stretch".into(),
        ))?;
        out.push(AtlasCell {
            scene: "thin disk",
            method: format!("f64 {}", r64.model),
            outcome: Outcome::Converged,
            reason: format!("p(λ = {}) = {p64:.6e} kg/cm²", p.compare_stretch),
            iterations: r64.iterations,
            wall_ms: ms64,
            error: Some(0.0),
            rate: None,
        });
        let t = Instant::now();
        out.push(match disk::run::<f32>(&p, d) {
            Ok(r) => match r.pressure_at_compare {
                Some(p32) => finished(
                    "thin disk",
                    &format!("f32 {}", r.model),
                    rel(p32, p64),
                    r.iterations,
                    format!(
                        "p(λ = {}) = {p32:.6e} kg/cm² against f64",
                        p.compare_stretch
                    ),
                    t,
                ),
                None => AtlasCell {
                    scene: "thin disk",
                    method: format!("f32 {}", r.model),
                    outcome: Outcome::Stalled,
                    reason: "the f32 path never reached the comparison stretch".into(),
                    iterations: r.iterations,
                    wall_ms: ms(t),
                    error: None,
                    rate: None,
                },
            },
            Err(e) => AtlasCell {
                scene: "thin disk",
                method: format!("f32 {}", r64.model),
                outcome: outcome_of(&e),
                reason: e.to_string(),
                iterations: scene_iterations(&e),
                wall_ms: ms(t),
                error: None,
                rate: None,
            },
        });
    }
    Ok(out)
}

/// Iterations a failed scene spent in its last solve before giving up.
fn scene_iterations(e: &SceneError) -> usize {
    e.solve_error().map_or(0, failed_iterations)
}

/// The symmetric spectrum of an unloaded tangent: how many eigenvalues lie below
/// 10⁻¹² of the largest (zero-energy modes: round-off sits near 10⁻¹⁷ here, the softest true
/// mode of the reduced rules near 10⁻⁸), and the smallest over the largest.
struct Spectrum {
    zero_modes: usize,
    lowest_over_highest: f64,
}

fn unloaded_spectrum(k: &crate::solve::Tangent<f64>) -> Spectrum {
    let d = k.to_dense();
    let n = d.nrows();
    let m = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| 0.5 * (d[(i, j)] + d[(j, i)]));
    let e = m.symmetric_eigenvalues();
    let top = e.amax();
    Spectrum {
        zero_modes: e.iter().filter(|x| x.abs() <= 1e-12 * top).count(),
        lowest_over_highest: e.min() / top,
    }
}

/// The hinged shallow cap (5 elements) with full and reduced Gauss rules (n_ξ along the
/// meridian × n_η through the thickness) against the exact limit load.
pub fn reduced_gauss() -> Result<Vec<AtlasCell>, SceneError> {
    let p = cap::Params::shallow(Edge::Hinged);
    let exact = hinged_exact(&p)?;
    let mut out = Vec::new();
    for g in [(4, 3), (3, 3), (2, 3), (1, 3), (4, 1)] {
        let t = Instant::now();
        let method = format!("Gauss {}×{}", g.0, g.1);
        // the unloaded tangent: eigenvalues at round-off level are spurious zero-energy modes
        // (the LDLᵀ pivots do not show them: a round-off pivot passes as positive)
        let (problem, _) = cap_problem::<f64>(&p, 5, g)?;
        let u0 = vec![0.0; problem.n()];
        let spectrum = unloaded_spectrum(&problem.evaluate(&u0, 0.0)?.tangent);
        let spurious = (spectrum.zero_modes > 0).then(|| {
            format!(
                "{} eigenvalues of the unloaded tangent below 1e-12 of its largest",
                spectrum.zero_modes
            )
        });
        if let Some(why) = spurious {
            out.push(AtlasCell {
                scene: "hinged cap (Gauss)",
                method,
                outcome: Outcome::Singular,
                reason: format!("spurious zero-energy modes: {why}"),
                iterations: 0,
                wall_ms: ms(t),
                error: None,
                rate: None,
            });
            continue;
        }
        out.push(match cap::run::<f64>(&p, 5, g, cap::Method::ArcLength) {
            Ok(r) => match r.limits.iter().find(|l| l.0 == CriticalKind::LimitMaximum) {
                Some(l) => {
                    let err = rel(l.2, exact);
                    let what = if err <= INACCURATE {
                        "limit load".to_string()
                    } else if l.2 > exact {
                        "limit load too high (locking)".to_string()
                    } else {
                        "limit load too low (spurious softening)".to_string()
                    };
                    finished(
                        "hinged cap (Gauss)",
                        &method,
                        err,
                        r.iterations,
                        format!("{what}: q = {:.4} against exact {exact:.4}", l.2),
                        t,
                    )
                }
                None => AtlasCell {
                    scene: "hinged cap (Gauss)",
                    method,
                    outcome: Outcome::WrongBranch,
                    reason: "no load maximum on the traced path".into(),
                    iterations: r.iterations,
                    wall_ms: ms(t),
                    error: None,
                    rate: None,
                },
            },
            Err(e) => AtlasCell {
                scene: "hinged cap (Gauss)",
                method,
                outcome: outcome_of(&e),
                reason: format!(
                    "{e}; unloaded tangent's smallest/largest eigenvalue {:.1e}",
                    spectrum.lowest_over_highest
                ),
                iterations: scene_iterations(&e),
                wall_ms: ms(t),
                error: None,
                rate: None,
            },
        });
    }
    Ok(out)
}

/// Direction reversals of w(t) after loading (t > 0), ignoring changes below 10⁻⁹ in.
pub fn reversals(points: &[(f64, f64)]) -> usize {
    let mut sign = 0.0f64;
    let mut n = 0;
    for w in points.windows(2).filter(|w| w[0].0 > 0.0) {
        let d = w[1].1 - w[0].1;
        if d.abs() < 1e-9 {
            continue;
        }
        if sign != 0.0 && d.signum() != sign {
            n += 1;
        }
        sign = d.signum();
    }
    n
}

/// The creep schemes on the PMMA window at the paper's 1320 and 1510 psi (70 % and 80 % of its
/// 1885 psi): the snap time of each against full Newton's; the one-correction scheme's
/// oscillation counted as direction reversals of the apex deflection under constant load.
pub fn creep_schemes() -> Result<Vec<AtlasCell>, SceneError> {
    let mut out = creep_schemes_at(1)?;
    out.extend(creep_schemes_at(2)?);
    Ok(out)
}

/// [`creep_schemes`] at the paper's `k`-th pressure.
fn creep_schemes_at(k: usize) -> Result<Vec<AtlasCell>, SceneError> {
    let run = creep::CreepRun::default();
    let pressure = creep::PAPER_PRESSURES[k];
    let scene = [
        "PMMA creep 1130 psi",
        "PMMA creep 1320 psi",
        "PMMA creep 1510 psi",
    ][k];
    let mut out = Vec::new();
    let mut t_ref = None;
    for scheme in [Scheme::Newton, Scheme::Paper, Scheme::PaperFix] {
        let t = Instant::now();
        let c = creep::creep::<f64>(pressure, scheme, &run)?;
        let wall = ms(t);
        let time = match c.outcome {
            creep::Outcome::Snap(t) | creep::Outcome::Gradual(t) => Some(t),
            creep::Outcome::Neither => None,
        };
        if scheme == Scheme::Newton {
            t_ref = time;
        }
        let rev = reversals(&c.points);
        let error = match (time, t_ref) {
            (Some(a), Some(b)) => Some(rel(a, b)),
            _ => None,
        };
        let (outcome, reason) = if rev > 2 {
            (
                Outcome::Oscillating,
                format!("w(t) reversed direction {rev} times under constant load"),
            )
        } else if let Some(s) = &c.stopped {
            (classify(s).0, format!("{s} (w(t) reversed {rev} times)"))
        } else if time.is_none() {
            (Outcome::Stalled, "neither snap nor passage".into())
        } else if error.is_some_and(|e| e > INACCURATE) {
            (
                Outcome::Inaccurate,
                format!(
                    "snap time {:.3e} h; w(t) reversed {rev} times",
                    time.unwrap_or(0.0)
                ),
            )
        } else {
            (
                Outcome::Converged,
                format!("snap time {:.3e} h", time.unwrap_or(0.0)),
            )
        };
        out.push(AtlasCell {
            scene,
            method: scheme.name().into(),
            outcome,
            reason,
            iterations: c.steps,
            wall_ms: wall,
            error,
            rate: None,
        });
    }
    Ok(out)
}

/// Every cell of the atlas, in row order.
pub fn all() -> Result<Vec<AtlasCell>, SceneError> {
    let mut out = hinged_cap_paths()?;
    out.extend(pmma_paths()?);
    out.extend(balloon_paths()?);
    out.extend(flat_start(25)?);
    out.extend(pressure_tangents()?);
    out.extend(precision()?);
    out.extend(reduced_gauss()?);
    out.extend(creep_schemes()?);
    out.extend(super::gas::twin_paths()?);
    out.extend(super::wrinkling::annulus_cells()?);
    out.extend(super::wrinkling::airbag_cells()?);
    out.extend(super::wrinkling::panel_cells()?);
    Ok(out)
}
