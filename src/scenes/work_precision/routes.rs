//! The tangent routes a frustum model can run with (production AD, element-level AD, the
//! paper's hand-derived matrices, a finite-difference Jacobian), for the disk and balloon studies.
use crate::material::Mooney;
use crate::membrane::hand::{mooney_axisym_hand, pressure_axisym_hand};
use crate::membrane::{Axisym2, Axisym2Error};
use crate::model::Element;
use crate::scalar::Float;
use crate::scenes::atlas::models::Frusta;
use crate::scenes::SceneError;
use crate::solve::{
    arc_length, locate_where, ArcLengthOptions, Equilibrium, FdJacobian, NewtonOptions, PathError,
    Step,
};
use nalgebra::{SMatrix, SVector};

/// How a frustum forms its force and tangent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Route {
    /// The production route: material-level AD chained with the exact kinematics (from u).
    Production,
    /// AD of the whole element energy (`Dual2SVec<F, 4>`) in the displacements u.
    ElementAd,
    /// The paper's hand-derived matrices (`membrane::hand`, strains from u), load stiffness
    /// included.
    Hand,
}

impl Route {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Route::Production => "production AD",
            Route::ElementAd => "element-level AD",
            Route::Hand => "hand-derived",
        }
    }
}

/// A Mooney frustum whose kernel is chosen by [`Route`].
pub struct Routed<F: Float> {
    /// The element.
    pub element: Axisym2<F>,
    /// Its kernel.
    pub route: Route,
}

impl<F: Float> Element<F, Mooney<F>, 4> for Routed<F> {
    type State = ();
    type Error = Axisym2Error;
    fn initial_state(&self, _m: &Mooney<F>) {}
    fn internal(
        &self,
        m: &Mooney<F>,
        x_ref: &SVector<F, 4>,
        u: &SVector<F, 4>,
        history: &[()],
        dt: F,
    ) -> Result<(F, SVector<F, 4>, SMatrix<F, 4, 4>), Axisym2Error> {
        match self.route {
            Route::Production => self.element.internal(m, x_ref, u, history, dt),
            Route::ElementAd => self.element.force_and_stiffness(m, u),
            Route::Hand => {
                // the same admissibility check as the AD routes
                self.element.admissible(u)?;
                Ok(mooney_axisym_hand(
                    m.c1(),
                    m.c2(),
                    self.element.thickness,
                    &self.element.x_ref,
                    u,
                ))
            }
        }
    }
    fn pressure_load(&self, x: &SVector<F, 4>) -> (SVector<F, 4>, SMatrix<F, 4, 4>) {
        match self.route {
            Route::Hand => pressure_axisym_hand(F::one(), x),
            _ => <Axisym2<F> as Element<F, Mooney<F>, 4>>::pressure_load(&self.element, x),
        }
    }
    fn metric_hessian(&self, x: &SVector<F, 4>) -> Option<SMatrix<F, 4, 4>> {
        <Axisym2<F> as Element<F, Mooney<F>, 4>>::metric_hessian(&self.element, x)
    }
}

/// Tangent by a route or by finite differences.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tangent {
    /// An element kernel.
    Kernel(Route),
    /// Newton with a central-difference Jacobian of the production residual.
    FiniteDifferences,
}

impl Tangent {
    /// Every tangent, production first.
    pub fn all() -> [Tangent; 4] {
        [
            Tangent::Kernel(Route::Production),
            Tangent::Kernel(Route::ElementAd),
            Tangent::Kernel(Route::Hand),
            Tangent::FiniteDifferences,
        ]
    }
    pub(crate) fn name(self) -> &'static str {
        match self {
            Tangent::Kernel(r) => r.name(),
            Tangent::FiniteDifferences => "FD Jacobian",
        }
    }
}

/// Run `f` on the frusta `m` assembled with tangent `t` (every frustum [`Routed`]).
pub(crate) fn with_tangent<F: Float, T>(
    m: &Frusta<F>,
    t: Tangent,
    scale: f64,
    f: &dyn Fn(&dyn Traced<F>) -> Result<T, SceneError>,
) -> Result<T, SceneError> {
    let route = match t {
        Tangent::Kernel(r) => r,
        Tangent::FiniteDifferences => Route::Production,
    };
    let problem = m.problem_with(move |element| Routed { element, route })?;
    match t {
        Tangent::FiniteDifferences => f(&FdJacobian {
            inner: &problem,
            scale,
        }),
        Tangent::Kernel(_) => f(&problem),
    }
}

/// An equilibrium whose error type is shown as text (so runs over different wrappers share one
/// code path).
pub trait Traced<F: Float> {
    /// Arc length, its path as (λ, u) steps and located limits.
    fn arc(&self, opts: &ArcLengthOptions<'_, F>) -> Result<crate::solve::Path<F>, SceneError>;
    /// The state where g first reaches `target` on `path`.
    fn locate(
        &self,
        path: &crate::solve::Path<F>,
        g: &dyn Fn(&[F], F) -> f64,
        target: f64,
    ) -> Option<Step<F>>;
}

impl<F: Float, S: Equilibrium<F>> Traced<F> for S
where
    SceneError: From<PathError<F, S::Error>>,
{
    fn arc(&self, opts: &ArcLengthOptions<'_, F>) -> Result<crate::solve::Path<F>, SceneError> {
        Ok(arc_length(self, opts)?)
    }
    fn locate(
        &self,
        path: &crate::solve::Path<F>,
        g: &dyn Fn(&[F], F) -> f64,
        target: f64,
    ) -> Option<Step<F>> {
        locate_where(self, path, g, target, &NewtonOptions::for_precision::<F>())
    }
}

pub(crate) fn iterations<F: Float>(path: &crate::solve::Path<F>) -> usize {
    path.steps.iter().map(|s| s.iterations).sum()
}
