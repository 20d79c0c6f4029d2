//! The inflated disk of §6.4 sealed (issue 20, item 7): the disk clamped on a rigid base,
//! inflated under a held gas pressure to p, then its gas sealed; its lowest modes with the gas
//! compressed isothermally and adiabatically (γ = 1.4) against today's with the pressure held
//! ([`super::modes::inflated_disk_axisym`]'s, which the held response reproduces).
//!
//! The axisymmetric model (frusta along a radius) has only axisymmetric modes, each of which
//! pumps volume in and out, so each is stiffened; the volume the gas fills is closed by the axis
//! and the base (the clamped rim's plane). The gas's own inertia is neglected.
use super::modes::{inflated_axisym_problem, inflated_states, InflatedParams};
use crate::assemble::PressureTangent;
use crate::dynamics::EigenOptions;
use crate::gas::{Chamber, Isothermal, Response, Sealed};
use crate::scenes::{disk, SceneError};

/// The modes at one pressure, by the gas's response.
#[derive(Debug, Clone)]
pub struct SealedModes {
    /// Gauge pressure at which the gas was sealed, kg/cm².
    pub pressure: f64,
    /// Volume of the gas at that state, cm³.
    pub volume: f64,
    /// (response, lowest ω in rad/s): `none` (pressure held), `isothermal`, `adiabatic`.
    pub omega: Vec<(&'static str, Vec<f64>)>,
}

/// Seal the disk at each of `ip.pressures` with `n` frusta, ambient `ambient`, and solve
/// `ip.count` modes three ways.
pub fn sealed_disk_modes(
    ip: &InflatedParams,
    n: usize,
    ambient: f64,
    gamma: f64,
) -> Result<Vec<SealedModes>, SceneError> {
    let p = &ip.disk;
    let p_ref = disk::reference_pressure(p);
    let held = inflated_axisym_problem::<f64>(p, n, PressureTangent::Exact, p_ref)?;
    let states = inflated_states(&held, p_ref, &ip.pressures)?;
    let structure = inflated_axisym_problem::<f64>(p, n, PressureTangent::Exact, 0.0)?;
    let law = Isothermal::new(ambient).map_err(|source| crate::gas::ChamberError::Gas {
        chamber: "gas".into(),
        source,
    })?;
    // the amount is set from the state by seal_at
    let mut sealed = Sealed::new(structure, vec![Chamber::new("gas", "all", law, 1.0)?])?;
    let opts = EigenOptions::new(ip.count);
    let responses = [
        ("none", Response::Held),
        ("isothermal", Response::Polytropic(1.0)),
        ("adiabatic", Response::Polytropic(gamma)),
    ];
    let mut out = Vec::with_capacity(states.len());
    for (s, &pr) in states.iter().zip(&ip.pressures) {
        let u = sealed.seal_at(&s.u, 1.0, &[pr])?;
        let mut omega = Vec::new();
        for (name, response) in responses {
            let spec = sealed.modes_about(ip.density, &u, 1.0, response, 1e-8, &opts)?;
            omega.push((name, spec.modes.iter().map(|m| m.omega()).collect()));
        }
        out.push(SealedModes {
            pressure: pr,
            volume: sealed.volume(0, &u, 1.0),
            omega,
        });
    }
    Ok(out)
}
