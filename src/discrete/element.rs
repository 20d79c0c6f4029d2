//! What assembly needs of an element ([`Element`]), and how an element's failure reaches the
//! solvers ([`ElementError`]): the element's own error, typed, with the element's index.
use crate::scalar::Float;
use nalgebra::{SMatrix, SVector};
use std::any::Any;
use std::sync::Arc;

/// What assembly needs of an element with `N` dofs and a material of type `M`.
///
/// The element sees its reference positions X and displacements u (for rotational dofs X = 0).
/// A law with history keeps one [`Element::State`] record per quadrature point; assembly stores
/// them for the whole model (see `assemble`), and every call reads a committed history and
/// returns values — nothing here mutates the committed state.
///
/// # Errors
/// Each element kind says how it fails in its own type, [`Element::Error`] (a triangle's
/// [`crate::membrane::Tri3Error`], a shell's [`crate::shell::ShellError`], …), and knows nothing
/// of its place in the model. The assembler wraps it with the element's index into one
/// [`ElementError::Kernel`], which holds it type-erased and hands it back typed:
/// [`ElementError::downcast_ref`] (or [`std::error::Error::source`]) gives the `Tri3Error`
/// itself, variant and numbers, and two errors compare equal when index and kernel error do.
///
/// Why erased and not a generic `ElementError<E::Error>`: one model error type serves every
/// element kind. The solvers, scenes and multi-part models ([`crate::parts`]) hold assemblers of
/// different kinds side by side and name their failures with one type
/// (`Equilibrium<F, Error = ElementError>`, `SolveError<ElementError>`, `ModalError::Element`,
/// `PartsError::Element`); a generic error would split each of those by element kind. Erasure
/// costs one allocation when an element fails, nothing when it succeeds; and adding an element
/// kind adds its own error type beside its kernel and edits no central enum. The failures that
/// are the assembler's own (a displacement vector or a history of the wrong length) stay typed
/// variants of [`ElementError`].
pub trait Element<F: Float, M, const N: usize>: Sync + Send {
    /// History record of one quadrature point (`()` for laws without history).
    type State: Copy + Send + Sync + std::fmt::Debug + PartialEq;
    /// Why this element kind fails (invalid data, a collapsed or inverted state);
    /// [`std::convert::Infallible`] for an element that cannot fail.
    type Error: std::error::Error + Clone + PartialEq + Send + Sync + 'static;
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
    fn validate(&self) -> Result<(), Self::Error> {
        Ok(())
    }
    /// Π_e (or the step's incremental potential), the internal force and its (algorithmic)
    /// tangent at the end of a step of length `dt` from the committed `history` of the element,
    /// for reference positions `x_ref` and displacements `u`. Elements that can evaluate strains
    /// from u without forming x (losing no digits to |X| ≫ |u| in f32) do so.
    fn internal(
        &self,
        m: &M,
        x_ref: &SVector<F, N>,
        u: &SVector<F, N>,
        history: &[Self::State],
        dt: F,
    ) -> Result<(F, SVector<F, N>, SMatrix<F, N, N>), Self::Error>;
    /// The history at the end of a converged step, into `out` (`history_len` records).
    fn advance(
        &self,
        m: &M,
        x_ref: &SVector<F, N>,
        u: &SVector<F, N>,
        history: &[Self::State],
        dt: F,
        out: &mut [Self::State],
    ) -> Result<(), Self::Error> {
        let _ = (m, x_ref, u, history, dt, out);
        Ok(())
    }
    /// Pressure load for unit pressure and its load stiffness ∂Q/∂x (zero for a dead load).
    fn pressure_load(&self, x: &SVector<F, N>) -> (SVector<F, N>, SMatrix<F, N, N>);
    /// Whether [`Element::pressure_load`] is the gradient ∂V_e/∂x of the element's term of an
    /// enclosed volume (a flat triangle's, a frustum's: `crate::gas::volume`), so that a gas
    /// chamber over these elements takes its load g = ∂V/∂x and stiffness −p ∂²V/∂x² from the
    /// element loop itself. False by default.
    fn bounds_volume(&self) -> bool {
        false
    }
    /// A constant positive semi-definite metric for damping singular starts: for membranes the
    /// Hessian of the "unit tension" material W = tr C / 2, the geometric stiffness of a unit
    /// isotropic tension (see `solve::newton`). `None` for elements that need none.
    fn metric_hessian(&self, x: &SVector<F, N>) -> Option<SMatrix<F, N, N>> {
        let _ = x;
        None
    }
}

/// What [`KernelError`] needs of the error it holds: to be seen as an error, as [`Any`] (for
/// the typed read-back) and compared with another held error.
trait Erased: std::error::Error + Send + Sync + 'static {
    fn as_error(&self) -> &(dyn std::error::Error + Send + Sync + 'static);
    fn as_any(&self) -> &dyn Any;
    fn same(&self, other: &dyn Erased) -> bool;
}

impl<E: std::error::Error + PartialEq + Send + Sync + 'static> Erased for E {
    fn as_error(&self) -> &(dyn std::error::Error + Send + Sync + 'static) {
        self
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn same(&self, other: &dyn Erased) -> bool {
        other.as_any().downcast_ref::<E>() == Some(self)
    }
}

/// An element kernel's own error ([`Element::Error`]) with its type erased, read back typed by
/// [`KernelError::downcast_ref`]. Displays as the error it holds.
#[derive(Clone)]
pub struct KernelError(Arc<dyn Erased>);

impl KernelError {
    /// Hold a kernel's error.
    pub fn new<E: std::error::Error + PartialEq + Send + Sync + 'static>(error: E) -> Self {
        Self(Arc::new(error))
    }
    /// The error held, if it is an `E`.
    pub fn downcast_ref<E: std::error::Error + 'static>(&self) -> Option<&E> {
        self.0.as_any().downcast_ref()
    }
    /// The error held.
    pub fn get(&self) -> &(dyn std::error::Error + Send + Sync + 'static) {
        self.0.as_error()
    }
}

impl std::fmt::Debug for KernelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self.get(), f)
    }
}

impl std::fmt::Display for KernelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self.get(), f)
    }
}

impl PartialEq for KernelError {
    fn eq(&self, other: &Self) -> bool {
        self.0.same(&*other.0)
    }
}

/// Failure of an element evaluation: an element's own error, named by its index in the model,
/// or an input of the wrong size.
#[derive(Debug, Clone, PartialEq)]
pub enum ElementError {
    /// Element `element` failed: its kernel's error (a degenerate or collapsed triangle, an
    /// inverted shell state, …), typed — see [`ElementError::downcast_ref`].
    Kernel { element: usize, source: KernelError },
    /// A history of the wrong length was passed for this model.
    History { expected: usize, got: usize },
    /// A displacement vector of the wrong length was passed: the model has `expected` unknowns.
    Unknowns { expected: usize, got: usize },
}

impl ElementError {
    /// The failure `source` of element `element` (what the assembler makes of an
    /// [`Element::Error`]).
    pub fn kernel<E: std::error::Error + PartialEq + Send + Sync + 'static>(
        element: usize,
        source: E,
    ) -> Self {
        Self::Kernel {
            element,
            source: KernelError::new(source),
        }
    }
    /// The index of the element that failed ([`ElementError::Kernel`]), else `None`.
    pub fn element(&self) -> Option<usize> {
        match self {
            Self::Kernel { element, .. } => Some(*element),
            _ => None,
        }
    }
    /// The element's own error, if the failure is an element's and its error an `E`: e.g.
    /// `err.downcast_ref::<Tri3Error>()` is `Some(&Tri3Error::Collapsed { .. })` for a collapsed
    /// triangle.
    pub fn downcast_ref<E: std::error::Error + 'static>(&self) -> Option<&E> {
        match self {
            Self::Kernel { source, .. } => source.downcast_ref(),
            _ => None,
        }
    }
}

impl std::fmt::Display for ElementError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Kernel { element, source } => write!(f, "element {element}: {source}"),
            Self::History { expected, got } => {
                write!(f, "history has {got} records, the model {expected}")
            }
            Self::Unknowns { expected, got } => write!(
                f,
                "displacement vector has {got} entries, the model has {expected} unknowns"
            ),
        }
    }
}

impl std::error::Error for ElementError {
    /// The element's own error itself (not a wrapper), so a chain of sources reads it typed.
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Kernel { source, .. } => Some(source.get()),
            _ => None,
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::membrane::{Axisym2Error, Tri3Error};
    use crate::shell::ShellError;

    #[test]
    fn a_kernel_error_comes_back_typed_with_its_element() {
        let e = ElementError::kernel(3, Tri3Error::Degenerate { area: 0.0 });
        assert_eq!(e.element(), Some(3));
        assert_eq!(
            e.downcast_ref::<Tri3Error>(),
            Some(&Tri3Error::Degenerate { area: 0.0 })
        );
        assert_eq!(e.downcast_ref::<Axisym2Error>(), None);
        // the source is the kernel's error itself, not a wrapper
        let source = std::error::Error::source(&e).expect("a source");
        assert!(source.downcast_ref::<Tri3Error>().is_some());
        // equal when index, kind and value are
        assert_eq!(e, e.clone());
        assert_ne!(
            e,
            ElementError::kernel(4, Tri3Error::Degenerate { area: 0.0 })
        );
        assert_ne!(
            e,
            ElementError::kernel(3, Tri3Error::Degenerate { area: 1.0 })
        );
        assert_ne!(e, ElementError::kernel(3, Tri3Error::Direction));
        assert_ne!(e, ElementError::kernel(3, ShellError::NonFinite));
        let unknowns = ElementError::Unknowns {
            expected: 4,
            got: 3,
        };
        assert_eq!(unknowns.element(), None);
        assert_eq!(unknowns.downcast_ref::<Tri3Error>(), None);
        assert!(std::error::Error::source(&unknowns).is_none());
    }

    #[test]
    fn messages_name_the_element_first() {
        assert_eq!(
            ElementError::kernel(7, ShellError::NonFinite).to_string(),
            "element 7: non-finite shell state"
        );
        assert_eq!(
            ElementError::kernel(2, Tri3Error::Direction).to_string(),
            format!("element 2: {}", Tri3Error::Direction)
        );
        assert_eq!(
            ElementError::History {
                expected: 4,
                got: 2
            }
            .to_string(),
            "history has 2 records, the model 4"
        );
    }
}
