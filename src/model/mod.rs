//! Posing a structure: a mesh's named sets, parts, supports and loads
//! ([`ModelBuilder`]), built into an owning [`Problem`] that every solver takes, with outputs by
//! set and fields by part. The discrete model underneath ([`Model`], the element contracts) is
//! [`crate::discrete`]'s, re-exported here.
pub mod builder;
pub mod fields;
pub mod layout;
pub mod problem;

pub use builder::{BuildError, ModelBuilder, PressureKind};
pub use layout::{Dof, Layout, XYZ};
pub use problem::{Problem, ProblemError};

pub use crate::discrete::{
    AssemblyError, ConsistentMass, DensityError, DofMap, Element, ElementError, KernelError, Model,
    UnitTension,
};
