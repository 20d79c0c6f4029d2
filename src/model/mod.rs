//! Models: reference geometry, elements, a material, constraints and loads — what assembly needs.
//!
//! The unknowns are nodal displacements u; element kernels see current positions x = X + u of
//! their own dofs only. Constraints fix a dof's displacement to λ·ū (ū = 0 for a support); the load
//! factor λ also multiplies the reference follower pressure.
pub mod builder;
pub mod problem;

pub use builder::{BuildError, Dof, Layout, ModelBuilder, XYZ};
pub use problem::{Problem, ProblemError};

use crate::assemble::AssemblyError;
use crate::material::ConstitutiveLaw;
use crate::material::MembraneEnergy;
use crate::membrane::pressure::{axisym_load_and_stiffness, triangle_load_and_stiffness};
use crate::membrane::{Axisym2, Axisym2Error, Bar2Error, Tri3, Tri3Error};
use crate::scalar::Float;
use crate::shell::{PressureKind, Shell4};
use nalgebra::{SMatrix, SVector};

/// Failure of one element, named by its index in the model.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ElementError {
    /// A shell element's state is not finite.
    #[error("element {element}: non-finite shell state")]
    Shell { element: usize },
    /// A shell element's state is inverted (det F ≤ 0) or across the axis (r < 0).
    #[error("element {element}: {source}")]
    ShellState {
        element: usize,
        source: crate::shell::ShellError,
    },
    /// A history of the wrong length was passed for this model.
    #[error("history has {got} records, the model {expected}")]
    History { expected: usize, got: usize },
    /// A triangle failed (degenerate or collapsed).
    #[error("element {element}: {source}")]
    Tri3 { element: usize, source: Tri3Error },
    /// A frustum failed.
    #[error("element {element}: {source}")]
    Axisym2 {
        element: usize,
        source: Axisym2Error,
    },
    /// A bar's data are invalid (an area or length set past [`crate::membrane::bar::Bar2::new`]).
    #[error("element {element}: {source}")]
    Bar2 { element: usize, source: Bar2Error },
    /// A displacement vector of the wrong length was passed: the model has `expected` unknowns.
    #[error("displacement vector has {got} entries, the model has {expected} unknowns")]
    Unknowns { expected: usize, got: usize },
}

/// A positive finite value, else `err(value)`.
pub(crate) fn positive_or<F: Float, Err>(
    value: F,
    err: impl FnOnce(f64) -> Err,
) -> Result<(), Err> {
    let v = value.as_f64();
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(err(v))
    }
}

/// What assembly needs of an element with `N` dofs and a material of type `M`.
///
/// The element sees its reference positions X and displacements u (for rotational dofs X = 0).
/// A law with history keeps one [`Element::State`] record per quadrature point; assembly stores
/// them for the whole model (see `assemble`), and every call reads a committed history and
/// returns values — nothing here mutates the committed state.
pub trait Element<F: Float, M, const N: usize>: Sync + Send {
    /// History record of one quadrature point (`()` for laws without history).
    type State: Copy + Send + Sync + std::fmt::Debug + PartialEq;
    /// Number of history records the element keeps (0 for laws without history).
    fn history_len(&self, m: &M) -> usize {
        let _ = m;
        0
    }
    /// The virgin record (no strain history).
    fn initial_state(&self, m: &M) -> Self::State;
    /// Check the element's own data (a thickness or area positive and finite, say), which
    /// public fields let a caller change after the validating constructor; [`Assembler::new`]
    /// calls it for every element. Elements with nothing to check keep the default.
    ///
    /// [`Assembler::new`]: crate::assemble::Assembler::new
    fn validate(&self, index: usize) -> Result<(), ElementError> {
        let _ = index;
        Ok(())
    }
    /// Π_e (or the step's incremental potential), the internal force and its (algorithmic)
    /// tangent at the end of a step of length `dt` from the committed `history` of the element,
    /// for reference positions `x_ref` and displacements `u`. Elements that can evaluate strains
    /// from u without forming x (losing no digits to |X| ≫ |u| in f32) do so.
    fn internal(
        &self,
        index: usize,
        m: &M,
        x_ref: &SVector<F, N>,
        u: &SVector<F, N>,
        history: &[Self::State],
        dt: F,
    ) -> Result<(F, SVector<F, N>, SMatrix<F, N, N>), ElementError>;
    /// The history at the end of a converged step, into `out` (`history_len` records).
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &self,
        index: usize,
        m: &M,
        x_ref: &SVector<F, N>,
        u: &SVector<F, N>,
        history: &[Self::State],
        dt: F,
        out: &mut [Self::State],
    ) -> Result<(), ElementError> {
        let _ = (index, m, x_ref, u, history, dt, out);
        Ok(())
    }
    /// Pressure load for unit pressure and its load stiffness ∂Q/∂x (zero for a dead load).
    fn pressure_load(&self, x: &SVector<F, N>) -> (SVector<F, N>, SMatrix<F, N, N>);
    /// A constant positive semi-definite metric for damping singular starts: for membranes the
    /// Hessian of the "unit tension" material W = tr C / 2, the geometric stiffness of a unit
    /// isotropic tension (see `solve::newton`). `None` for elements that need none.
    fn metric_hessian(&self, x: &SVector<F, N>) -> Option<SMatrix<F, N, N>> {
        let _ = x;
        None
    }
}

/// W = tr C / 2: the energy of a unit isotropic membrane tension (not a rubber; a metric).
pub struct UnitTension;
impl<F: Float> MembraneEnergy<F> for UnitTension {
    fn energy<T: crate::scalar::Scalar<F>>(&self, c: &nalgebra::Matrix2<T>) -> T {
        (c[(0, 0)] + c[(1, 1)]) * F::HALF
    }
}

/// The triangle takes any law on the membrane strain vector (Mooney and neo-Hookean are laws;
/// other energies through `material::Membrane`), one history record per triangle.
impl<F: Float, M: ConstitutiveLaw<F, 3>> Element<F, M, 9> for Tri3<F> {
    type State = M::State;
    fn history_len(&self, _m: &M) -> usize {
        usize::from(std::mem::size_of::<M::State>() != 0)
    }
    fn initial_state(&self, m: &M) -> M::State {
        m.initial_state()
    }
    fn validate(&self, index: usize) -> Result<(), ElementError> {
        let err = |source| ElementError::Tri3 {
            element: index,
            source,
        };
        crate::membrane::tri3::check_thickness(self.thickness).map_err(err)?;
        positive_or(self.area, |area| err(Tri3Error::Degenerate { area }))?;
        if !self.g.iter().all(|v| v.is_finite()) {
            return Err(err(Tri3Error::Degenerate {
                area: self.area.as_f64(),
            }));
        }
        Ok(())
    }
    fn internal(
        &self,
        index: usize,
        m: &M,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
        history: &[M::State],
        dt: F,
    ) -> Result<(F, SVector<F, 9>, SMatrix<F, 9, 9>), ElementError> {
        self.force_and_stiffness_step(m, x_ref, u, history, dt)
            .map_err(|source| ElementError::Tri3 {
                element: index,
                source,
            })
    }
    fn advance(
        &self,
        _index: usize,
        m: &M,
        x_ref: &SVector<F, 9>,
        u: &SVector<F, 9>,
        history: &[M::State],
        dt: F,
        out: &mut [M::State],
    ) -> Result<(), ElementError> {
        self.advance_history(m, x_ref, u, history, dt, out);
        Ok(())
    }
    fn pressure_load(&self, x: &SVector<F, 9>) -> (SVector<F, 9>, SMatrix<F, 9, 9>) {
        triangle_load_and_stiffness(F::one(), x)
    }
    fn metric_hessian(&self, x: &SVector<F, 9>) -> Option<SMatrix<F, 9, 9>> {
        // W = tr C/2 = 1 + tr E is quadratic in u with a Hessian that depends neither on u nor on
        // the reference frame Q (∂²E/∂u² = ∂²(½HᵀH)/∂u²): taken at u = 0 about the current
        // positions (no collapse check needed)
        Some(crate::ad::energy_hessian(|u| self.energy(&UnitTension, x, &u), &SVector::zeros()).2)
    }
}

/// The frustum takes any law on the membrane strain vector, one history record per Gauss point.
impl<F: Float, M: ConstitutiveLaw<F, 3>> Element<F, M, 4> for Axisym2<F> {
    type State = M::State;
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
    fn validate(&self, index: usize) -> Result<(), ElementError> {
        let err = |source| ElementError::Axisym2 {
            element: index,
            source,
        };
        crate::membrane::axisym2::check_thickness(self.thickness).map_err(err)?;
        Axisym2::new(self.x_ref, self.thickness).map_err(err)?;
        positive_or(self.length, |length| {
            err(Axisym2Error::Degenerate {
                length,
                r0: self.x_ref[0].as_f64(),
                r1: self.x_ref[2].as_f64(),
            })
        })
    }
    fn internal(
        &self,
        index: usize,
        m: &M,
        _x_ref: &SVector<F, 4>,
        u: &SVector<F, 4>,
        history: &[M::State],
        dt: F,
    ) -> Result<(F, SVector<F, 4>, SMatrix<F, 4, 4>), ElementError> {
        self.force_and_stiffness_step(m, u, history, dt)
            .map_err(|source| ElementError::Axisym2 {
                element: index,
                source,
            })
    }
    fn advance(
        &self,
        _index: usize,
        m: &M,
        _x_ref: &SVector<F, 4>,
        u: &SVector<F, 4>,
        history: &[M::State],
        dt: F,
        out: &mut [M::State],
    ) -> Result<(), ElementError> {
        self.advance_history(m, u, history, dt, out);
        Ok(())
    }
    fn pressure_load(&self, x: &SVector<F, 4>) -> (SVector<F, 4>, SMatrix<F, 4, 4>) {
        axisym_load_and_stiffness(F::one(), x)
    }
    fn metric_hessian(&self, x: &SVector<F, 4>) -> Option<SMatrix<F, 4, 4>> {
        // W = tr C/2 = 1 + tr E is quadratic in u: its Hessian is the same at every state
        let _ = x;
        Some(crate::ad::energy_hessian(|u| self.energy(&UnitTension, &u), &SVector::zeros()).2)
    }
}

/// A model: elements of one kind sharing one material.
pub struct Model<F: Float, E, M, const N: usize> {
    /// Reference position of every global dof (X), so x = X + u.
    pub x_ref: Vec<F>,
    /// Element reference geometries.
    pub elements: Vec<E>,
    /// Global dofs of each element, in the element's dof order.
    pub connectivity: Vec<[usize; N]>,
    /// The material of every element.
    pub material: M,
    /// Follower pressure at load factor 1 (0 for none), acting on every element.
    pub pressure: F,
    /// Constrained dofs and their displacement at load factor 1.
    pub constraints: Vec<(usize, F)>,
}

/// Equation numbering: free dofs in ascending global order.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// Equation of each global dof, `None` if constrained.
    pub equation: Vec<Option<usize>>,
    /// Global dof of each equation.
    pub free: Vec<usize>,
    /// Constrained global dofs with their prescribed displacement at load factor 1, as f64.
    pub fixed: Vec<(usize, f64)>,
}

impl DofMap {
    /// Number the free dofs of a model with `ndof` dofs. A constraint on a dof the model does
    /// not have, a non-finite prescribed displacement, or one dof constrained twice to different
    /// values is an error (the same value twice is accepted).
    pub fn new<F: Float>(ndof: usize, constraints: &[(usize, F)]) -> Result<Self, AssemblyError> {
        let mut equation = vec![Some(0); ndof];
        let mut fixed: Vec<(usize, f64)> = Vec::new();
        for (constraint, &(d, v)) in constraints.iter().enumerate() {
            let Some(slot) = equation.get_mut(d) else {
                return Err(AssemblyError::ConstraintOutOfRange {
                    constraint,
                    dof: d,
                    ndof,
                });
            };
            let v = v.as_f64();
            if !v.is_finite() {
                return Err(AssemblyError::NonFinite {
                    what: "prescribed displacement of constraint",
                    index: constraint,
                    value: v,
                });
            }
            if slot.is_some() {
                fixed.push((d, v));
            } else if let Some(&(_, first)) = fixed.iter().find(|(e, _)| *e == d) {
                if first != v {
                    return Err(AssemblyError::ConflictingConstraint {
                        dof: d,
                        first,
                        second: v,
                    });
                }
            }
            *slot = None;
        }
        let mut free = Vec::new();
        for (d, e) in equation.iter_mut().enumerate() {
            if e.is_some() {
                *e = Some(free.len());
                free.push(d);
            }
        }
        Ok(Self {
            equation,
            free,
            fixed,
        })
    }
}

impl<F: Float, M: ConstitutiveLaw<F, 3>> Element<F, M, 12> for Shell4<F> {
    type State = M::State;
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
        index: usize,
        m: &M,
        _x_ref: &SVector<F, 12>,
        u: &SVector<F, 12>,
        history: &[M::State],
        dt: F,
    ) -> Result<(F, SVector<F, 12>, SMatrix<F, 12, 12>), ElementError> {
        if !u.iter().all(|v| v.is_finite()) {
            return Err(ElementError::Shell { element: index });
        }
        self.check_current(u)
            .map_err(|source| ElementError::ShellState {
                element: index,
                source,
            })?;
        Ok(self.force_and_stiffness_step(m, u, history, dt))
    }
    fn advance(
        &self,
        index: usize,
        m: &M,
        _x_ref: &SVector<F, 12>,
        u: &SVector<F, 12>,
        history: &[M::State],
        dt: F,
        out: &mut [M::State],
    ) -> Result<(), ElementError> {
        if !u.iter().all(|v| v.is_finite()) {
            return Err(ElementError::Shell { element: index });
        }
        self.advance_history(m, u, history, dt, out);
        Ok(())
    }
    fn pressure_load(&self, x: &SVector<F, 12>) -> (SVector<F, 12>, SMatrix<F, 12, 12>) {
        match self.pressure {
            PressureKind::Follower => crate::shell::pressure::shell_load_and_stiffness(F::one(), x),
            PressureKind::Dead => (
                crate::shell::pressure::shell_load(F::one(), &self.x_ref()),
                SMatrix::zeros(),
            ),
        }
    }
}
