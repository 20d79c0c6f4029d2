//! Work–precision of the balloon's pressure maximum.
use super::routes::{iterations, with_tangent, Route, Tangent};
use super::{rel, row, timed, SceneStudy};
use crate::exact::balloon::balloon_pressure_maximum;
use crate::scalar::Float;
use crate::scenes::atlas::models::balloon_frusta;
use crate::scenes::{balloon, SceneError};
use crate::solve::{ArcLengthOptions, CriticalKind, Step};

/// The balloon's pressure maximum against the closed form.
fn balloon_max<F: Float>(p: &balloon::Params, t: Tangent) -> Result<(f64, usize), SceneError> {
    let m = balloon_frusta::<F>(p)?;
    let p_ref = crate::scenes::atlas::models::balloon_reference_pressure(p);
    let n = p.elements;
    // the equator radius is global dof 2n; the pole r (dof 0) is fixed, so it is equation 2n − 1
    let eq = 2 * n - 1;
    let radius = p.radius;
    with_tangent(&m, t, p.radius * 1e-2, &|sys| {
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
pub fn study() -> Result<SceneStudy, SceneError> {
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
