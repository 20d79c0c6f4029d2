//! Gas laws: the volume a gas of a given amount fills at an absolute pressure.
//!
//! The amount is its free-air volume V_air, the volume it fills at the ambient pressure p_a (a
//! balloon's "litres of air pumped in"). An ideal gas compressed or expanded from (p_a, V_air):
//! - isothermally, p V = p_a V_air, so V(p) = p_a V_air / p and −V/(p ∂V/∂p) = κ = 1;
//! - adiabatically (reversibly, no heat exchanged), p V^γ = p_a V_air^γ, so
//!   V(p) = V_air (p_a / p)^{1/γ} and κ = γ (1.4 for air).
//!
//! The stiffness a sealed gas adds to a structure is κ p/V g gᵀ (g = ∂V/∂x): κ is what tells
//! the laws apart (see [`crate::gas`]). A law is a trait, so a user adds a gas of their own.

/// Why a gas law cannot be made or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GasError {
    /// A constant that must be positive and finite is not.
    #[error("{what} must be positive and finite, got {value}")]
    NotPositive { what: &'static str, value: f64 },
}

fn positive(what: &'static str, value: f64) -> Result<f64, GasError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GasError::NotPositive { what, value })
    }
}

/// What a gas does: the volume V that an amount (free-air volume at the ambient pressure) fills
/// at the absolute pressure p, with ∂V/∂p and ∂V/∂amount. Laws take f64: a chamber evaluates its
/// gas once per evaluation, whatever the structure's scalar.
pub trait GasLaw: Send + Sync {
    /// The ambient (absolute) pressure p_a, which also measures the amount.
    fn ambient(&self) -> f64;
    /// (V, ∂V/∂p, ∂V/∂amount) at absolute pressure `p` for `amount` (a free-air volume).
    fn volume(&self, p: f64, amount: f64) -> (f64, f64, f64);
    /// The absolute pressure at which `amount` fills `volume` (the inverse of
    /// [`Self::volume`] in p).
    fn pressure(&self, volume: f64, amount: f64) -> f64;
}

/// An ideal gas at constant temperature: p V = p_a V_air.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Isothermal {
    ambient: f64,
}

impl Isothermal {
    /// An isothermal gas at ambient pressure `ambient` (absolute, e.g. 1.0332 kg/cm²).
    pub fn new(ambient: f64) -> Result<Self, GasError> {
        Ok(Self {
            ambient: positive("ambient pressure", ambient)?,
        })
    }
}

impl GasLaw for Isothermal {
    fn ambient(&self) -> f64 {
        self.ambient
    }
    fn volume(&self, p: f64, amount: f64) -> (f64, f64, f64) {
        let v = self.ambient * amount / p;
        (v, -v / p, self.ambient / p)
    }
    fn pressure(&self, volume: f64, amount: f64) -> f64 {
        self.ambient * amount / volume
    }
}

/// An ideal gas compressed without heat exchange: p V^γ = p_a V_air^γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adiabatic {
    ambient: f64,
    gamma: f64,
}

impl Adiabatic {
    /// An adiabatic gas at ambient pressure `ambient` with heat-capacity ratio `gamma` (1.4 for
    /// air).
    pub fn new(ambient: f64, gamma: f64) -> Result<Self, GasError> {
        Ok(Self {
            ambient: positive("ambient pressure", ambient)?,
            gamma: positive("heat-capacity ratio γ", gamma)?,
        })
    }

    /// γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
}

impl GasLaw for Adiabatic {
    fn ambient(&self) -> f64 {
        self.ambient
    }
    fn volume(&self, p: f64, amount: f64) -> (f64, f64, f64) {
        let v = amount * (self.ambient / p).powf(1.0 / self.gamma);
        (v, -v / (self.gamma * p), v / amount)
    }
    fn pressure(&self, volume: f64, amount: f64) -> f64 {
        self.ambient * (amount / volume).powf(self.gamma)
    }
}
