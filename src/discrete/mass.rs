//! What a modal or transient analysis needs of an element beside [`super::Element`]: its
//! consistent mass ([`ConsistentMass`]), and the one way a mass fails, a density that is not
//! positive and finite ([`DensityError`]). The element masses live beside their kernels
//! (`membrane::mass`, `shell::mass`); `dynamics` assembles them and turns a [`DensityError`]
//! into its `ModalError::NonPositiveDensity`.
use crate::scalar::Float;
use nalgebra::{SMatrix, SVector};

/// A mass density per unit reference volume that is zero, negative or not finite.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("mass density must be positive and finite (got {density})")]
pub struct DensityError {
    /// The density given.
    pub density: f64,
}

/// A mass density that is positive and finite, else [`DensityError`].
pub fn check_density<F: Float>(density: F) -> Result<(), DensityError> {
    let d = density.as_f64();
    if d.is_finite() && d > 0.0 {
        Ok(())
    } else {
        Err(DensityError { density: d })
    }
}

/// The consistent mass of an element with `N` dofs at its current displacements `u` (only the
/// shell's rotational inertia depends on them), for a density per unit reference volume.
pub trait ConsistentMass<F: Float, const N: usize> {
    /// M_e = ∂²T/∂v_e² (Oden & Kubitza Eq. 19); a density that is not positive and finite is a
    /// [`DensityError`].
    fn consistent_mass(
        &self,
        density: F,
        u: &SVector<F, N>,
    ) -> Result<SMatrix<F, N, N>, DensityError>;
}
