//! Larsen & Popov (1974), *Large displacement analysis of viscoelastic shells of revolution*: the
//! cubic degenerate axisymmetric shell element (§5–6), linear elasticity in Lagrangian form
//! (Eq. 7), pressure loading (Eq. 32).
pub mod assembly;
pub mod element;
pub mod hand;
pub mod mass;
pub mod mesh;
pub mod pressure;
pub mod section;
pub use crate::material::{ElasticError, LinearElastic};
pub use element::{Shell4, ShellError, ShellNode};
pub use mesh::{Edge, ShellMeridian};
pub use section::{SectionError, ShellSection};
