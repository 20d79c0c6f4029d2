//! Work against precision of the balloon's breathing vibration about the inflated state
//! ([`modes::balloon_breathing`], Mooney): the breathing ω² along the whole inflation path
//! against the closed form [`balloon_breathing_omega2`] at the FE stretch.
//!
//! ω² = λ²p′(λ)/(ρ₀RH) changes sign at the pressure maximum and again at the minimum, so its
//! relative error is unbounded there; the error is measured against the scale of ω² instead:
//! max over the path |ω²_FE − ω²_exact| / ω₀², ω₀² = 24(C₁ + C₂)/(ρ₀R²) the breathing ω² of the
//! unstretched sphere (≈ ω² at the first path point).
use super::{row, timed, SceneStudy};
use crate::exact::vibration::balloon_breathing_omega2;
use crate::material::Mooney;
use crate::scalar::Float;
use crate::scenes::modes::{self, BreathingPoint};
use crate::scenes::{balloon, SceneError};

/// Density of the rubber, kg·s²/cm⁴ (that of the `balloon_modes` figure). FE and closed-form ω²
/// are both ∝ 1/ρ₀, so the scaled error does not depend on it.
const DENSITY: f64 = 1.0e-6;

/// The scaled worst error of a breathing curve, max |ω²_FE − ω²_exact| / ω₀².
pub fn worst(pts: &[BreathingPoint], omega0_sq: f64) -> f64 {
    pts.iter()
        .map(|q| (q.omega2_fe - q.omega2_exact).abs() / omega0_sq)
        .fold(0.0, f64::max)
}

/// The Mooney balloon's breathing curve ([`modes::balloon_breathing`]) of `p` in precision `F`.
pub fn breathing<F: Float>(p: &balloon::Params) -> Result<Vec<BreathingPoint>, SceneError> {
    let m = Mooney::new(F::of(p.c1), F::of(p.c2))?;
    modes::balloon_breathing::<F, _>(p, m, p.c2, DENSITY)
}

/// ω₀² of the unstretched sphere, the error scale.
pub fn omega0_sq(p: &balloon::Params) -> f64 {
    balloon_breathing_omega2(p.c1, p.c2, p.radius, DENSITY, 1.0)
}

/// The Mooney balloon's breathing mode: quarter-meridian meshes in f64 and f32.
pub fn study() -> Result<SceneStudy, SceneError> {
    let base = balloon::Params::standard();
    let omega0_sq = omega0_sq(&base);
    let mut rows = Vec::new();
    for n in [4, 8, 16, 32, 64, 128] {
        let p = balloon::Params {
            elements: n,
            ..base.clone()
        };
        let (pts, t) = timed(|| breathing::<f64>(&p))?;
        rows.push(row(
            format!("axisym-{n}"),
            "production AD",
            "f64",
            worst(&pts, omega0_sq),
            t,
            0,
        ));
        if let Ok((pts, t)) = timed(|| breathing::<f32>(&p)) {
            rows.push(row(
                format!("axisym-{n}"),
                "production AD",
                "f32",
                worst(&pts, omega0_sq),
                t,
                0,
            ));
        }
    }
    Ok(SceneStudy {
        scene: "balloon_modes",
        quantity: "breathing ω² along the path / ω₀²",
        against: "exact closed form",
        reference: format!(
            "worst |ω²_FE − ω²_exact| / ω₀² of the breathing mode along the inflation path to stretch {} (through the pressure maximum and minimum), ω²_exact the closed form at the FE stretch, ω₀² = {omega0_sq:.6e} (rad/s)² that of the unstretched sphere",
            base.max_stretch
        ),
        rows,
    })
}
