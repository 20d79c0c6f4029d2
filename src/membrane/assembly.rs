//! The membrane elements in assembly: the triangle's and the frustum's [`Element`] adapters,
//! which join each kernel ([`super::tri3`], [`super::axisym2`]) to its follower-pressure load
//! ([`super::pressure`]) and pass the kernel's own error up ([`Element::Error`]). The bar, which
//! carries no pressure, has its adapter beside its kernel in [`super::bar`].
use crate::ad;
use crate::discrete::{positive_or, Element};
use crate::material::{ConstitutiveLaw, UnitTension};
use crate::membrane::axisym2::check_thickness as check_frustum_thickness;
use crate::membrane::pressure::{axisym_load_and_stiffness, triangle_load_and_stiffness};
use crate::membrane::tri3::check_thickness as check_triangle_thickness;
use crate::membrane::{Axisym2, Axisym2Error, Tri3, Tri3Error};
use crate::scalar::Float;
use nalgebra::{SMatrix, SVector};

/// The triangle in assembly: any law on the membrane strain vector (Mooney and neo-Hookean are
/// laws; other energies through `material::Membrane`), one history record per triangle.
impl<F: Float, M: ConstitutiveLaw<F, 3>> Element<F, M, 9> for Tri3<F> {
    type State = M::State;
    type Error = Tri3Error;
    fn history_len(&self, _m: &M) -> usize {
        usize::from(std::mem::size_of::<M::State>() != 0)
    }
    fn initial_state(&self, m: &M) -> M::State {
        m.initial_state()
    }
    fn validate(&self) -> Result<(), Tri3Error> {
        check_triangle_thickness(self.thickness)?;
        positive_or(self.area, |area| Tri3Error::Degenerate { area })?;
        if !self.g.iter().all(|v| v.is_finite()) {
            return Err(Tri3Error::Degenerate {
                area: self.area.as_f64(),
            });
        }
        Ok(())
    }
    fn internal(
        &self,
        m: &M,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
        history: &[M::State],
        dt: F,
    ) -> Result<(F, SVector<F, 9>, SMatrix<F, 9, 9>), Tri3Error> {
        self.force_and_stiffness_step(m, x_ref, u, history, dt)
    }
    fn advance(
        &self,
        m: &M,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
        history: &[M::State],
        dt: F,
        out: &mut [M::State],
    ) -> Result<(), Tri3Error> {
        self.advance_history(m, x_ref, u, history, dt, out);
        Ok(())
    }
    fn pressure_load(&self, x: &SVector<F, 9>) -> (SVector<F, 9>, SMatrix<F, 9, 9>) {
        triangle_load_and_stiffness(F::one(), x)
    }
    fn bounds_volume(&self) -> bool {
        true
    }
    fn metric_hessian(&self, x: &SVector<F, 9>) -> Option<SMatrix<F, 9, 9>> {
        // W = tr C/2 = 1 + tr E is quadratic in u with a Hessian that depends neither on u nor on
        // the reference frame Q (∂²E/∂u² = ∂²(½HᵀH)/∂u²): taken at u = 0 about the current
        // positions (no collapse check needed)
        Some(ad::energy_hessian(|u| self.energy(&UnitTension, x, &u), &SVector::zeros()).2)
    }
}

/// The frustum in assembly: any law on the membrane strain vector, one history record per Gauss
/// point.
impl<F: Float, M: ConstitutiveLaw<F, 3>> Element<F, M, 4> for Axisym2<F> {
    type State = M::State;
    type Error = Axisym2Error;
    fn history_len(&self, _m: &M) -> usize {
        if std::mem::size_of::<M::State>() == 0 {
            0
        } else {
            2
        }
    }
    fn initial_state(&self, m: &M) -> M::State {
        m.initial_state()
    }
    fn validate(&self) -> Result<(), Axisym2Error> {
        check_frustum_thickness(self.thickness)?;
        Axisym2::new(self.x_ref, self.thickness)?;
        positive_or(self.length, |length| Axisym2Error::Degenerate {
            length,
            r0: self.x_ref[0].as_f64(),
            r1: self.x_ref[2].as_f64(),
        })
    }
    fn internal(
        &self,
        m: &M,
        _x_ref: &SVector<F, 4>,
        u: &SVector<F, 4>,
        history: &[M::State],
        dt: F,
    ) -> Result<(F, SVector<F, 4>, SMatrix<F, 4, 4>), Axisym2Error> {
        self.force_and_stiffness_step(m, u, history, dt)
    }
    fn advance(
        &self,
        m: &M,
        _x_ref: &SVector<F, 4>,
        u: &SVector<F, 4>,
        history: &[M::State],
        dt: F,
        out: &mut [M::State],
    ) -> Result<(), Axisym2Error> {
        self.advance_history(m, u, history, dt, out);
        Ok(())
    }
    fn pressure_load(&self, x: &SVector<F, 4>) -> (SVector<F, 4>, SMatrix<F, 4, 4>) {
        axisym_load_and_stiffness(F::one(), x)
    }
    fn bounds_volume(&self) -> bool {
        true
    }
    fn metric_hessian(&self, x: &SVector<F, 4>) -> Option<SMatrix<F, 4, 4>> {
        // W = tr C/2 = 1 + tr E is quadratic in u: its Hessian is the same at every state
        let _ = x;
        Some(ad::energy_hessian(|u| self.energy(&UnitTension, &u), &SVector::zeros()).2)
    }
}
