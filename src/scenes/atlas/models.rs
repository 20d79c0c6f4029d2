//! The small models the atlas and the work–precision study run: the same geometry, material and
//! supports as the scenes in `scenes::{cap, balloon, disk}`, built here so that the comparison
//! can pick the path method, the pressure tangent and the precision itself.
use crate::material::{LinearElastic, Mooney};
use crate::membrane::mesh::Meridian;
use crate::membrane::Axisym2;
use crate::model::Model;
use crate::scalar::Float;
use crate::scenes::{balloon, cap, disk, SceneError};
use crate::shell::{CapMesh, Shell4};

/// A cap of `n` shell elements with Gauss rule `gauss`, loaded by p_cl·λ (λ = q = p/p_cl).
pub fn cap_model<F: Float>(
    p: &cap::Params,
    n: usize,
    gauss: (usize, usize),
) -> Result<Model<F, Shell4<F>, LinearElastic<F>, 12>, SceneError> {
    let mut mesh = CapMesh::<F>::spherical(
        F::of(p.radius),
        F::of(p.thickness),
        F::of(p.alpha_deg.to_radians()),
        n,
        1.0,
        p.edge,
        gauss.0,
        gauss.1,
    )?;
    mesh.elements
        .iter_mut()
        .for_each(|e| e.pressure = p.pressure);
    Ok(Model {
        x_ref: mesh.x_ref,
        elements: mesh.elements,
        connectivity: mesh.connectivity,
        material: LinearElastic::new(F::of(p.young), F::of(p.nu))?,
        pressure: F::of(-p.p_classical()),
        constraints: mesh.constraints,
    })
}

/// Half a balloon meridian of `p.elements` frusta (pole on the axis, equator in its plane), the
/// pressure at λ = 1 being p_ref = 4HC₁/R. Global dof `2n` is the equator radius.
pub fn balloon_model<F: Float>(
    p: &balloon::Params,
) -> Result<Model<F, Axisym2<F>, Mooney<F>, 4>, SceneError> {
    let n = p.elements;
    let r = F::of(p.radius);
    let pts: Vec<(F, F)> = (0..=n)
        .map(|i| {
            let th = F::of(std::f64::consts::FRAC_PI_2 * i as f64 / n as f64);
            (r * th.sin(), r * th.cos())
        })
        .collect();
    let mer = Meridian::new(pts, F::of(p.thickness))?;
    Ok(Model {
        x_ref: mer.x_ref(),
        elements: mer.elements,
        connectivity: mer.connectivity,
        material: Mooney::new(F::of(p.c1), F::of(p.c2))?,
        pressure: F::of(balloon_reference_pressure(p)),
        constraints: vec![(0, F::zero()), (2 * n + 1, F::zero())],
    })
}

/// p_ref = 4HC₁/R of the balloon, kg/cm².
pub fn balloon_reference_pressure(p: &balloon::Params) -> f64 {
    4.0 * p.thickness * p.c1 / p.radius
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
    let mer = Meridian::new(pts, F::of(p.thickness))?;
    Ok(Model {
        x_ref: mer.x_ref(),
        elements: mer.elements,
        connectivity: mer.connectivity,
        material: Mooney::new(F::of(p.c1), F::of(p.c2))?,
        pressure: F::of(disk_reference_pressure(p)),
        constraints: vec![(0, F::zero()), (2 * n, F::zero()), (2 * n + 1, F::zero())],
    })
}

/// p_ref = 4C₁H/a of the disk, kg/cm².
pub fn disk_reference_pressure(p: &disk::Params) -> f64 {
    4.0 * p.c1 * p.thickness / p.radius
}
