//! Work–precision of the Hart-Smith–Crisp disk (§6.4).
use super::routes::{iterations, with_tangent, Route, Tangent};
use super::{rel, row, timed, SceneStudy};
use crate::scalar::Float;
use crate::scenes::atlas::models::disk_frusta;
use crate::scenes::{disk, SceneError};
use crate::solve::{ArcLengthOptions, Step};

/// The Hart-Smith–Crisp disk (§6.4) as `n` frusta: the pressure at the comparison pole stretch.
fn disk_axisym<F: Float>(
    p: &disk::Params,
    n: usize,
    t: Tangent,
) -> Result<(f64, usize), SceneError> {
    let m = disk_frusta::<F>(p, n)?;
    let p_ref = crate::scenes::atlas::models::disk_reference_pressure(p);
    let l0 = p.radius / n as f64;
    // free dofs of the pole height z₀ and of the first node (r₁, z₁): equations 0, 1, 2
    let pole_stretch = move |u: &[F]| {
        let (dr, dz) = (l0 + u[1].as_f64(), u[2].as_f64() - u[0].as_f64());
        (dr * dr + dz * dz).sqrt() / l0
    };
    with_tangent(&m, t, p.thickness, &|sys| {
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
pub fn study() -> Result<SceneStudy, SceneError> {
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
    // the quarter-disk triangles in f32 (every route works from u, so f32 holds on the flat start)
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
