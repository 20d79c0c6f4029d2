//! Neo-Hookean rubber (Treloar), Oden & Kubitza Eq. (43).
use super::{incompressible_invariants, positive, MaterialError, MembraneEnergy};
use crate::scalar::{Float, Scalar};
use nalgebra::Matrix2;

/// Neo-Hookean solid, W = C (I₁ − 3) (Eq. 43), C in kg/cm² (C = μ/2). Built by
/// [`NeoHookean::new`] only, so that C > 0 always holds; read it by [`NeoHookean::c`]:
///
/// ```compile_fail
/// let mut m = dualfem::material::NeoHookean::new(1.0f64).unwrap();
/// m.c = -1.0; // private
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeoHookean<F> {
    /// C, kg/cm²
    c: F,
}

impl<F: Float> NeoHookean<F> {
    /// A neo-Hookean material; C must be positive.
    pub fn new(c: F) -> Result<Self, MaterialError> {
        positive("C", c.as_f64())?;
        Ok(Self { c })
    }

    /// C, kg/cm².
    pub fn c(&self) -> F {
        self.c
    }
}

impl<F: Float> MembraneEnergy<F> for NeoHookean<F> {
    #[inline]
    fn energy<T: Scalar<F>>(&self, c: &Matrix2<T>) -> T {
        let (i1, _) = incompressible_invariants::<F, T>(c);
        (i1 - F::of(3.0)) * self.c
    }
}
