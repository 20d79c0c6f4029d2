//! Oden & Kubitza, *Numerical analysis of nonlinear pneumatic structures*: flat membrane triangles
//! at finite strain (§2), the axisymmetric reduced model, follower pressure (§5.2).
pub mod assembly;
pub mod axisym2;
pub mod bar;
pub mod fields;
pub mod hand;
pub mod mass;
pub mod mesh;
pub mod pressure;
pub mod tri3;
pub use axisym2::{Axisym2, Axisym2Error};
pub use bar::{Bar2, Bar2Error};
pub use tri3::{Tri3, Tri3Error};
