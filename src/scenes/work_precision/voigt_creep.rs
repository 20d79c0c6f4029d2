//! Work–precision of the Kelvin–Voigt creep of the sheet (§4.2).
use super::{row, timed, SceneStudy};
use crate::scenes::{voigt, SceneError};

/// Kelvin–Voigt creep of the sheet under a dead stress E·10⁻⁴: the worst strain error along
/// the history against the large-strain uniaxial reference (RK4, 10⁴ steps per τ), relative to
/// the final strain P/E, by steps per decade.
pub fn study() -> Result<SceneStudy, SceneError> {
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
