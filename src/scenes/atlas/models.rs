//! The small models the atlas and the work–precision study run: the same geometry, material and
//! supports as the scenes in `scenes::{cap, balloon, disk}`, built here so that the comparison
//! can pick the path method, the pressure tangent and the precision itself.
use crate::material::Mooney;
use crate::membrane::mesh::Meridian;
use crate::membrane::Axisym2;
use crate::model::{Model, Problem};
use crate::scalar::Float;
use crate::scenes::{balloon, cap, disk, SceneError};

/// A cap of `n` shell elements with Gauss rule `gauss`, loaded by p_cl·λ (λ = q = p/p_cl), and
/// the equation of its apex w.
pub fn cap_problem<F: Float>(
    p: &cap::Params,
    n: usize,
    gauss: (usize, usize),
) -> Result<(Problem<F>, usize), SceneError> {
    cap::problem(p, n, gauss)
}

/// Half a balloon meridian of `p.elements` frusta (pole on the axis, equator in its plane), the
/// pressure at λ = 1 being p_ref = 4HC₁/R. Global dof `2n` is the equator radius.
pub fn balloon_model<F: Float>(
    p: &balloon::Params,
) -> Result<Model<F, Axisym2<F>, Mooney<F>, 4>, SceneError> {
    let m = Mooney::new(F::of(p.c1), F::of(p.c2))?;
    Ok(balloon::model(p, m, balloon_reference_pressure(p))?.0)
}

/// p_ref = 4HC₁/R of the balloon, kg/cm².
pub fn balloon_reference_pressure(p: &balloon::Params) -> f64 {
    balloon::reference_pressure(p)
}

/// The flat clamped disk as `n` frusta along a radius, the pressure at λ = 1 being
/// p_ref = 4C₁H/a. Global dof 1 is the pole height.
pub fn disk_axisym_model<F: Float>(
    p: &disk::Params,
    n: usize,
) -> Result<Model<F, Axisym2<F>, Mooney<F>, 4>, SceneError> {
    let pts: Vec<(F, F)> = (0..=n)
        .map(|i| (F::of(p.radius * i as f64 / n as f64), F::zero()))
        .collect();
    let constraints = vec![(0, F::zero()), (2 * n, F::zero()), (2 * n + 1, F::zero())];
    let pressure = disk_reference_pressure(p);
    mooney_meridian(pts, p.thickness, (p.c1, p.c2), pressure, constraints)
}

/// p_ref = 4C₁H/a of the disk, kg/cm².
pub fn disk_reference_pressure(p: &disk::Params) -> f64 {
    4.0 * p.c1 * p.thickness / p.radius
}

/// An open rubber tube (the balloon's R, H and Mooney constants) of length 2L = 4R under
/// internal follower pressure, half of it modelled: `n` frusta from the free end (z = L, global
/// node 0) to the symmetry plane (z = 0, held axially). The open end carries no load and moves
/// freely in r and z, so the pressure's load stiffness keeps its boundary term
/// p r (δz Δr − δr Δz) there and the assembled tangent is not symmetric — unlike a closed
/// surface or one whose boundary is held. The pressure at λ = 1 is p_ref = 4HC₁/R.
pub fn open_tube_model<F: Float>(
    p: &balloon::Params,
    n: usize,
) -> Result<Model<F, Axisym2<F>, Mooney<F>, 4>, SceneError> {
    let half_length = 2.0 * p.radius;
    // from the free end down to the symmetry plane: the meridian runs in −z like the balloon's
    // at its equator, so that the pressure acts outward
    let pts: Vec<(F, F)> = (0..=n)
        .map(|i| {
            let z = half_length * (1.0 - i as f64 / n as f64);
            (F::of(p.radius), F::of(z))
        })
        .collect();
    let pressure = balloon_reference_pressure(p);
    mooney_meridian(
        pts,
        p.thickness,
        (p.c1, p.c2),
        pressure,
        vec![(2 * n + 1, F::zero())],
    )
}

/// Mooney frusta along the meridian `pts` (r, z), wall thickness `thickness`, constants
/// (C₁, C₂), the follower pressure `pressure` at λ = 1, the dofs `constraints` held.
fn mooney_meridian<F: Float>(
    pts: Vec<(F, F)>,
    thickness: f64,
    (c1, c2): (f64, f64),
    pressure: f64,
    constraints: Vec<(usize, F)>,
) -> Result<Model<F, Axisym2<F>, Mooney<F>, 4>, SceneError> {
    let mer = Meridian::new(pts, F::of(thickness))?;
    Ok(Model {
        x_ref: mer.x_ref(),
        elements: mer.elements,
        connectivity: mer.connectivity,
        material: Mooney::new(F::of(c1), F::of(c2))?,
        pressure: F::of(pressure),
        constraints,
    })
}
