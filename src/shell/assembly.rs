//! The shell in assembly: the [`Element`] adapter that joins the kernel ([`super::element`]) to
//! its follower pressure load ([`super::pressure`], Eq. 32 with the load stiffness of
//! Eqs. 9–10) and passes the kernel's own error up ([`ShellError`]). A dead pressure is a nodal
//! load of the reference geometry, assembled once by the model builder
//! ([`crate::model::ModelBuilder::dead_pressure`]).
use crate::discrete::Element;
use crate::material::ConstitutiveLaw;
use crate::scalar::Float;
use crate::shell::pressure::shell_load_and_stiffness;
use crate::shell::{Shell4, ShellError};
use nalgebra::{SMatrix, SVector};

/// The shell in assembly: any law on the shell's strain vector, one history record per
/// quadrature point; its pressure a follower load.
impl<F: Float, M: ConstitutiveLaw<F, 3>> Element<F, M, 12> for Shell4<F> {
    type State = M::State;
    type Error = ShellError;
    fn history_len(&self, _m: &M) -> usize {
        if std::mem::size_of::<M::State>() == 0 {
            0
        } else {
            self.n_points()
        }
    }
    fn initial_state(&self, m: &M) -> M::State {
        m.initial_state()
    }
    fn internal(
        &self,
        m: &M,
        _x_ref: &SVector<F, 12>,
        u: &SVector<F, 12>,
        history: &[M::State],
        dt: F,
    ) -> Result<(F, SVector<F, 12>, SMatrix<F, 12, 12>), ShellError> {
        if !u.iter().all(|v| v.is_finite()) {
            return Err(ShellError::NonFinite);
        }
        self.check_current(u)?;
        Ok(self.force_and_stiffness_step(m, u, history, dt))
    }
    fn advance(
        &self,
        m: &M,
        _x_ref: &SVector<F, 12>,
        u: &SVector<F, 12>,
        history: &[M::State],
        dt: F,
        out: &mut [M::State],
    ) -> Result<(), ShellError> {
        if !u.iter().all(|v| v.is_finite()) {
            return Err(ShellError::NonFinite);
        }
        self.advance_history(m, u, history, dt, out);
        Ok(())
    }
    fn pressure_load(&self, x: &SVector<F, 12>) -> (SVector<F, 12>, SMatrix<F, 12, 12>) {
        shell_load_and_stiffness(F::one(), x)
    }
}
