//! Work against precision of the inflated §6.4 disk's small vibrations
//! ([`modes::inflated_disk_axisym`], [`modes::inflated_disk_sector`]): the worst relative error of
//! the lowest four axisymmetric frequencies at the five gas pressures of
//! [`modes::InflatedParams::standard`], against a converged axisymmetric mesh.
//!
//! [`crate::exact::inflated_disk()`] gives the inflated shape exactly but not its vibrations (the
//! linearised membrane-of-revolution eigenproblem about it is not solved there), so the reference
//! is the 800-frustum model: its frequencies differ from the 400-frustum ones by at most 5e-6 and
//! the error falls at second order, so its own error is about 2e-6 (a third of that difference).
use super::{rel, row, timed, Row, SceneStudy};
use crate::scalar::Float;
use crate::scenes::modes::{self, InflatedModes, InflatedParams};
use crate::scenes::SceneError;

/// Frequencies compared per pressure.
pub const MODES: usize = 4;
/// Frusta of the converged reference.
pub const REFERENCE_FRUSTA: usize = 800;
/// Modes computed on the 30° segment to find [`MODES`] axisymmetric ones among its m = 6, 12
/// modes.
pub const SEGMENT_MODES: usize = 10;

/// The lowest [`MODES`] axisymmetric ω per pressure: every mode of the axisymmetric model, the
/// modes of the segment whose transverse motion is mostly angle-independent
/// ([`crate::scenes::modes::PressureModes::axisymmetric_share`] > ½).
pub fn axisymmetric_omegas(r: &InflatedModes) -> Vec<Vec<f64>> {
    r.pressures
        .iter()
        .map(|pm| {
            pm.omega
                .iter()
                .zip(&pm.axisymmetric_share)
                .filter(|(_, &share)| share > 0.5)
                .map(|(&w, _)| w)
                .take(MODES)
                .collect()
        })
        .collect()
}

/// The worst relative error of `r`'s axisymmetric frequencies against `reference`, and how many
/// were compared.
pub fn worst(r: &InflatedModes, reference: &[Vec<f64>]) -> (f64, usize) {
    let got = axisymmetric_omegas(r);
    let mut compared = 0;
    let mut e = 0.0f64;
    for (g, x) in got.iter().zip(reference) {
        for (a, b) in g.iter().zip(x) {
            e = e.max(rel(*a, *b));
            compared += 1;
        }
    }
    (e, compared)
}

/// A model of the disk.
#[derive(Debug, Clone, Copy)]
enum Disk {
    Axisym(usize),
    Segment(usize),
}

fn run<F: Float>(ip: &InflatedParams, d: Disk) -> Result<InflatedModes, SceneError> {
    match d {
        Disk::Axisym(n) => modes::inflated_disk_axisym::<F>(ip, n),
        Disk::Segment(rings) => modes::inflated_disk_sector::<F>(ip, rings, SEGMENT_MODES),
    }
}

/// [`InflatedParams::standard`] with [`MODES`] modes and no stiffness variants.
pub fn params() -> InflatedParams {
    InflatedParams {
        count: MODES,
        variants: false,
        ..InflatedParams::standard()
    }
}

/// The converged reference: the lowest [`MODES`] ω per pressure of axisym-[`REFERENCE_FRUSTA`].
pub fn reference(ip: &InflatedParams) -> Result<Vec<Vec<f64>>, SceneError> {
    Ok(axisymmetric_omegas(&modes::inflated_disk_axisym::<f64>(
        ip,
        REFERENCE_FRUSTA,
    )?))
}

/// The inflated disk's modes: axisymmetric meshes and 30° triangle segments, f64 and f32.
pub fn study() -> Result<SceneStudy, SceneError> {
    let ip = params();
    let reference = reference(&ip)?;
    let wanted = MODES * ip.pressures.len();
    let mut rows: Vec<Row> = Vec::new();
    let mut push = |r: &InflatedModes, precision: &'static str, t: f64| {
        let (e, compared) = worst(r, &reference);
        // a segment that resolves fewer axisymmetric modes is not compared on the same quantity
        if compared == wanted {
            rows.push(row(r.model.clone(), "production AD", precision, e, t, 0));
        }
    };
    let models = [12, 25, 50, 100, 200, 400]
        .map(Disk::Axisym)
        .into_iter()
        .chain([4, 8, 12, 16].map(Disk::Segment));
    for d in models {
        let (r, t) = timed(|| run::<f64>(&ip, d))?;
        push(&r, "f64", t);
        let f32_too = match d {
            Disk::Axisym(_) => true,
            Disk::Segment(rings) => rings <= 8,
        };
        if f32_too {
            if let Ok((r, t)) = timed(|| run::<f32>(&ip, d)) {
                push(&r, "f32", t);
            }
        }
    }
    Ok(SceneStudy {
        scene: "inflated_disk_modes",
        quantity: "lowest 4 axisymmetric ω at 5 pressures",
        against: "converged axisym-800",
        reference: format!(
            "worst relative error of the lowest {MODES} axisymmetric frequencies at the gas pressures {:?} kg/cm² (held constant; K with the load stiffness) against the converged axisym-{REFERENCE_FRUSTA} values (the segment's m = 6, 12 modes left out)",
            ip.pressures
        ),
        rows,
    })
}
