//! Pneumatic structures hold gas: the volume a surface encloses, written once over the scalar
//! ([`volume`]), gas laws ([`law`]), and chambers that seal an amount of gas in a problem's
//! surfaces so that its pressure follows the volume ([`chamber`]), and small vibrations about a
//! sealed state with the gas compressed as it breathes ([`vibration`]).
//!
//! A fixed pressure acts as if the gas came from an infinite reservoir. A sealed amount of gas
//! stiffens the structure by κ p/V g gᵀ (g = ∂V/∂x): it removes a balloon's snap, stiffens its
//! breathing, and lets two balloons joined by a tube share their gas.
pub mod bordered;
pub mod builder;
pub mod chamber;
pub mod law;
mod pattern;
pub mod vibration;
pub mod volume;

pub use builder::{SealedBuilder, WithChambers};
pub use chamber::{Chamber, ChamberError, Sealed};
pub use law::{Adiabatic, GasError, GasLaw, Isothermal};
pub use vibration::Response;
