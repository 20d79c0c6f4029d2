//! Equation numbering of a model's dofs ([`DofMap`]) and why a model cannot be assembled
//! ([`AssemblyError`]): the numbering is the first check of a model's constraints, so its errors
//! live here, beside it.
use crate::discrete::element::ElementError;
use crate::scalar::Float;

/// Why a model cannot be assembled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssemblyError {
    /// The tangent has more non-zeros than 32-bit scatter positions can address.
    #[error("tangent pattern has {nnz} non-zeros, more than the {max} the assembler addresses")]
    TooManyNonZeros { nnz: usize, max: usize },
    /// A connectivity entry names a dof the model does not have.
    #[error("element {element} names dof {dof}, the model has {ndof}")]
    DofOutOfRange {
        element: usize,
        dof: usize,
        ndof: usize,
    },
    /// The model lists a different number of elements and connectivity rows.
    #[error("the model has {elements} elements but {connectivity} connectivity rows")]
    ElementCount {
        elements: usize,
        connectivity: usize,
    },
    /// Constraint number `constraint` (0-based in the model's list) names a dof the model does
    /// not have.
    #[error("constraint {constraint} names dof {dof}, the model has {ndof}")]
    ConstraintOutOfRange {
        constraint: usize,
        dof: usize,
        ndof: usize,
    },
    /// The same dof is constrained twice to different displacements.
    #[error("dof {dof} is constrained twice, to {first} and to {second}")]
    ConflictingConstraint { dof: usize, first: f64, second: f64 },
    /// A displacement held on a dof that no constraint holds.
    #[error("dof {dof} is free: only a constrained dof can be held at a displacement")]
    HeldFree { dof: usize },
    /// A rotated nodal frame names a dof the model does not have, or the same dof twice.
    #[error("rotated frame {frame} names dofs ({a}, {b}), the model has {ndof}")]
    FrameOutOfRange {
        frame: usize,
        a: usize,
        b: usize,
        ndof: usize,
    },
    /// An input that must be finite is NaN or infinite: `what` says which (a reference
    /// position, a prescribed displacement, the pressure, a frame angle), `index` its position
    /// in the model's list.
    #[error("{what} {index} is not finite ({value})")]
    NonFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    /// An element's own data are invalid (a thickness or area set to zero, a negative or NaN
    /// value past the validating constructor): the [`ElementError::Kernel`] of its
    /// [`Element::validate`](crate::discrete::Element::validate).
    #[error(transparent)]
    Element(#[from] ElementError),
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
    /// Constrained global dofs held at a displacement whatever the load factor (a prestretch
    /// kept while a load ramps), as f64: added to λ times their entry of `fixed`.
    pub held: Vec<(usize, f64)>,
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
            held: Vec::new(),
        })
    }

    /// Hold constrained dofs at displacements that do not scale with the load factor: (global
    /// dof, value). A dof that is free or out of range, or a value that is not finite, is an
    /// error; holding a dof twice adds the values.
    pub fn hold(&mut self, held: &[(usize, f64)]) -> Result<(), AssemblyError> {
        let ndof = self.equation.len();
        for (constraint, &(dof, value)) in held.iter().enumerate() {
            match self.equation.get(dof) {
                None => {
                    return Err(AssemblyError::ConstraintOutOfRange {
                        constraint,
                        dof,
                        ndof,
                    })
                }
                Some(Some(_)) => return Err(AssemblyError::HeldFree { dof }),
                Some(None) if !value.is_finite() => {
                    return Err(AssemblyError::NonFinite {
                        what: "held displacement of constraint",
                        index: constraint,
                        value,
                    })
                }
                Some(None) => self.held.push((dof, value)),
            }
        }
        Ok(())
    }

    /// The displacement of every global dof at load factor λ, in the dofs' own frames (rotated
    /// frames not turned back): the unknowns `u` at the free dofs, λ·ū + ū_held at the
    /// constrained ones.
    ///
    /// # Panics
    /// If `u` has fewer entries than there are free dofs.
    pub fn expand<F: Float>(&self, u: &[F], lambda: F) -> Vec<F> {
        let mut full = vec![F::zero(); self.equation.len()];
        for (i, &d) in self.free.iter().enumerate() {
            full[d] = u[i];
        }
        for &(d, v) in &self.fixed {
            full[d] = F::of(v) * lambda;
        }
        for &(d, v) in &self.held {
            full[d] += F::of(v);
        }
        full
    }
}
