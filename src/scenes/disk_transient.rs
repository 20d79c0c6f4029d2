//! The §6.4 inflated disk suddenly pressurised (Oden & Kubitza Eq. 31 in time): at rest in
//! equilibrium at p₀, the gas pressure raised at t = 0 to p₁ and held. Integrated by the
//! trapezoidal rule ([`crate::dynamics::transient::newmark`]) at several time steps Δt = T₁/N,
//! T₁ = 2π/ω₁ the period of the lowest mode about the static state at p₁. A step of 1 % keeps
//! the motion nearly linear, so the period of the mode-1 coordinate differs from T₁ by the
//! integrator's period elongation, (ωΔt/2)/atan(ωΔt/2) − 1
//! ([`crate::dynamics::transient::period_elongation`]), and by what the amplitude and the
//! coupling to the other modes add (measured below 7·10⁻⁵ of T₁ over eight periods).
use crate::scenes::modes::{sudden_pressure_disk_runs, InflatedParams, SuddenPressureRuns};
use crate::scenes::SceneError;

/// The pressure step and the time steps.
#[derive(Debug, Clone)]
pub struct Params {
    /// The disk and its density ([`InflatedParams::standard`]).
    pub disk: InflatedParams,
    /// Frusta along the radius.
    pub frusta: usize,
    /// Pressure before the step, kg/cm².
    pub p0: f64,
    /// Pressure after the step, kg/cm².
    pub p1: f64,
    /// Newmark steps per linear period, one history each.
    pub steps_per_period: Vec<usize>,
    /// Linear periods integrated.
    pub periods: usize,
}

impl Params {
    /// 40 frusta, 0.06 → 0.0606 kg/cm² (a 1 % step), 10, 20, 40 and 80 steps per period, eight
    /// periods.
    pub fn standard() -> Self {
        Self {
            disk: InflatedParams::standard(),
            frusta: 40,
            p0: 0.06,
            p1: 0.0606,
            steps_per_period: vec![10, 20, 40, 80],
            periods: 8,
        }
    }
}

/// The histories of `p`, one per time step, in f64.
pub fn run(p: &Params) -> Result<SuddenPressureRuns, SceneError> {
    sudden_pressure_disk_runs::<f64>(
        &p.disk,
        p.frusta,
        p.p0,
        p.p1,
        &p.steps_per_period,
        p.periods,
    )
}
