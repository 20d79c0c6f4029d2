//! The discrete model that assembly takes: reference geometry, elements of one kind, a
//! material, constraints and a pressure ([`Model`]), and the contracts between the element
//! kernels below and the assembly and dynamics above, so that neither side imports the other:
//! what assembly needs of an element and how its failure travels ([`element`]; each kind's
//! adapter lives beside its kernel, in `membrane::assembly`, `membrane::bar` and
//! `shell::assembly`), the equation numbering with the errors of a model that cannot be
//! assembled ([`dofs`]), and an element's consistent mass ([`mass`]; the masses in
//! `membrane::mass` and `shell::mass`).
//!
//! The unknowns are nodal displacements u; element kernels see current positions x = X + u of
//! their own dofs only. Constraints fix a dof's displacement to λ·ū (ū = 0 for a support); the load
//! factor λ also multiplies the reference follower pressure. A user poses a structure one level
//! up, on named sets ([`crate::model::ModelBuilder`]), which builds these models.
pub mod dofs;
pub mod element;
pub mod mass;
#[cfg(test)]
mod tests;

pub use crate::material::UnitTension;
pub use dofs::{AssemblyError, DofMap};
pub(crate) use element::positive_or;
pub use element::{Element, ElementError, KernelError};
pub use mass::{ConsistentMass, DensityError};

use crate::scalar::Float;

/// A model: elements of one kind sharing one material.
pub struct Model<F: Float, E, M, const N: usize> {
    /// Reference position of every global dof (X), so x = X + u.
    pub x_ref: Vec<F>,
    /// Element reference geometries.
    pub elements: Vec<E>,
    /// Global dofs of each element, in the element's dof order.
    pub connectivity: Vec<[usize; N]>,
    /// The material of every element.
    pub material: M,
    /// Follower pressure at load factor 1 (0 for none), acting on every element.
    pub pressure: F,
    /// Constrained dofs and their displacement at load factor 1.
    pub constraints: Vec<(usize, F)>,
}
