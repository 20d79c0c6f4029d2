//! The small models the atlas and the work–precision study run: the same geometry, material and
//! supports as the scenes in `scenes::{cap, balloon, disk}`, built here so that the comparison
//! can pick the path method, the pressure tangent, the element kernel and the precision itself.
use crate::assemble::PressureTangent;
use crate::material::Mooney;
use crate::membrane::Axisym2;
use crate::mesh::Mesh;
use crate::model::{Dof, Element, Model, ModelBuilder, Problem};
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

/// A Mooney meridian of frusta on the named sets of its mesh: the cells `all` under the
/// follower pressure `pressure` at λ = 1, the listed sets held in the listed components.
pub struct Frusta<F: Float> {
    /// The meridian (sets `all`, `start`, `end`, and `axis` if it reaches the axis).
    pub mesh: Mesh<F>,
    /// Wall thickness, cm.
    pub thickness: f64,
    /// Mooney C₁, C₂, kg/cm².
    pub mooney: (f64, f64),
    /// Follower pressure at λ = 1, kg/cm².
    pub pressure: f64,
    /// The supports: each set's components held at zero.
    pub supports: Vec<(&'static str, Vec<Dof>)>,
}

impl<F: Float> Frusta<F> {
    /// The production frusta ([`ModelBuilder::membrane`]) with pressure tangent `tangent`.
    pub fn problem(&self, tangent: PressureTangent) -> Result<Problem<F>, SceneError> {
        let law = Mooney::new(F::of(self.mooney.0), F::of(self.mooney.1))?;
        let part = Model::builder(&self.mesh).membrane("frusta", "all", law, F::of(self.thickness));
        self.pose(part.pressure_tangent(tangent))
    }

    /// The same structure assembled with the kernel `wrap(frustum)` of every frustum
    /// ([`ModelBuilder::frusta_with`]; exact pressure tangent).
    pub fn problem_with<'a, E>(
        &'a self,
        wrap: impl Fn(Axisym2<F>) -> E + 'a,
    ) -> Result<Problem<F>, SceneError>
    where
        E: Element<F, Mooney<F>, 4> + 'static,
        E::State: 'static,
    {
        let law = Mooney::new(F::of(self.mooney.0), F::of(self.mooney.1))?;
        let part = Model::builder(&self.mesh).frusta_with(
            "frusta",
            "all",
            law,
            F::of(self.thickness),
            wrap,
        );
        self.pose(part)
    }

    fn pose(&self, mut b: ModelBuilder<'_, F>) -> Result<Problem<F>, SceneError> {
        for (set, dofs) in &self.supports {
            b = b.fix(set, dofs);
        }
        Ok(b.follower_pressure("all", self.pressure).build()?)
    }
}

/// Half a balloon meridian of `p.elements` frusta ([`balloon::meridian`]: pole on the axis,
/// equator in its plane, as [`balloon::problem`] holds them), the pressure at λ = 1 being
/// p_ref = 4HC₁/R. The equator is node `p.elements`.
pub fn balloon_frusta<F: Float>(p: &balloon::Params) -> Result<Frusta<F>, SceneError> {
    Ok(Frusta {
        mesh: balloon::meridian(p)?,
        thickness: p.thickness,
        mooney: (p.c1, p.c2),
        pressure: balloon_reference_pressure(p),
        supports: vec![("axis", vec![Dof::R]), ("end", vec![Dof::Z])],
    })
}

/// p_ref = 4HC₁/R of the balloon, kg/cm².
pub fn balloon_reference_pressure(p: &balloon::Params) -> f64 {
    balloon::reference_pressure(p)
}

/// The flat clamped disk as `n` frusta along a radius (the pole on the axis, the rim `end`
/// clamped), the pressure at λ = 1 being p_ref = 4C₁H/a. Free dof 0 is the pole height.
pub fn disk_frusta<F: Float>(p: &disk::Params, n: usize) -> Result<Frusta<F>, SceneError> {
    Ok(Frusta {
        mesh: Mesh::meridian(&disk_points(p, n))?,
        thickness: p.thickness,
        mooney: (p.c1, p.c2),
        pressure: disk_reference_pressure(p),
        supports: vec![("axis", vec![Dof::R]), ("end", vec![Dof::R, Dof::Z])],
    })
}

/// The `n + 1` points (r, z) = (a i/n, 0) of the flat disk's radius.
pub fn disk_points<F: Float>(p: &disk::Params, n: usize) -> Vec<(F, F)> {
    (0..=n)
        .map(|i| (F::of(p.radius * i as f64 / n as f64), F::zero()))
        .collect()
}

/// p_ref = 4C₁H/a of the disk, kg/cm².
pub fn disk_reference_pressure(p: &disk::Params) -> f64 {
    4.0 * p.c1 * p.thickness / p.radius
}

/// An open rubber tube (the balloon's R, H and Mooney constants) of length 2L = 4R under
/// internal follower pressure, half of it modelled: `n` frusta from the free end (z = L, node
/// 0, set `start`) to the symmetry plane (z = 0, set `end`, held axially). The open end carries
/// no load and moves freely in r and z, so the pressure's load stiffness keeps its boundary term
/// p r (δz Δr − δr Δz) there and the assembled tangent is not symmetric — unlike a closed
/// surface or one whose boundary is held. The pressure at λ = 1 is p_ref = 4HC₁/R.
pub fn open_tube_frusta<F: Float>(p: &balloon::Params, n: usize) -> Result<Frusta<F>, SceneError> {
    let half_length = 2.0 * p.radius;
    // from the free end down to the symmetry plane: the meridian runs in −z like the balloon's
    // at its equator, so that the pressure acts outward
    let pts: Vec<(F, F)> = (0..=n)
        .map(|i| {
            let z = half_length * (1.0 - i as f64 / n as f64);
            (F::of(p.radius), F::of(z))
        })
        .collect();
    Ok(Frusta {
        mesh: Mesh::meridian(&pts)?,
        thickness: p.thickness,
        mooney: (p.c1, p.c2),
        pressure: balloon_reference_pressure(p),
        supports: vec![("end", vec![Dof::Z])],
    })
}
