//! Mooney–Rivlin rubber, Oden & Kubitza Eq. (42).
use super::{incompressible_invariants, positive, MaterialError, MembraneEnergy};
use crate::scalar::{Float, Scalar};
use nalgebra::Matrix2;

/// Mooney solid, W = C₁(I₁ − 3) + C₂(I₂ − 3) (Eq. 42), constants in kg/cm². Built by
/// [`Mooney::new`] only, so that C₁ > 0 and C₂ ≥ 0 always hold; read them by [`Mooney::c1`],
/// [`Mooney::c2`]:
///
/// ```compile_fail
/// // the fields are private: a negative C₁ cannot be set past the constructor
/// let m = dualfem::material::Mooney { c1: -1.0f64, c2: 0.0 };
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mooney<F> {
    /// C₁, kg/cm²
    c1: F,
    /// C₂, kg/cm²
    c2: F,
}

impl<F: Float> Mooney<F> {
    /// A Mooney material; C₁ must be positive, C₂ non-negative (C₂ = 0 is neo-Hookean).
    pub fn new(c1: F, c2: F) -> Result<Self, MaterialError> {
        positive("C1", c1.as_f64())?;
        if !(c2.as_f64().is_finite() && c2.as_f64() >= 0.0) {
            return Err(MaterialError::NonPositive {
                name: "C2",
                value: c2.as_f64(),
            });
        }
        Ok(Self { c1, c2 })
    }

    /// C₁, kg/cm².
    pub fn c1(&self) -> F {
        self.c1
    }

    /// C₂, kg/cm².
    pub fn c2(&self) -> F {
        self.c2
    }
}

impl<F: Float> MembraneEnergy<F> for Mooney<F> {
    #[inline]
    fn energy<T: Scalar<F>>(&self, c: &Matrix2<T>) -> T {
        let (i1, i2) = incompressible_invariants::<F, T>(c);
        let three = F::of(3.0);
        (i1 - three) * self.c1 + (i2 - three) * self.c2
    }
}
