//! The global consistent mass matrix (Eq. 19), assembled from the element masses (the
//! [`ConsistentMass`] of each kind, beside its kernel) on the tangent's free-dof numbering and
//! sparsity pattern.
//!
//! The pattern is built from the same (row, column) pairs in the same order as the tangent's
//! (`Assembler::new`), so M and K share one symbolic structure and `K − σM` is a sum of value
//! arrays. Nodes given rotated frames (symmetry planes) get the same rotation as in the tangent,
//! M ↦ T M Tᵀ.
use super::ModalError;
use crate::discrete::mass::check_density;
pub use crate::discrete::mass::ConsistentMass;
use crate::discrete::{AssemblyError, DofMap, Model};
use crate::scalar::Float;
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use nalgebra::{SMatrix, SVector};

/// A free–free block pattern identical to the tangent's, with the element scatter and the
/// rotated frames; assembles M (and any other element-block matrix) into it.
pub struct MassAssembler<F: Float, const N: usize> {
    /// Equation numbering (the tangent's).
    pub dofs: DofMap,
    symbolic: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    connectivity: Vec<[usize; N]>,
    element_rotations: Vec<Vec<(usize, usize, F, F)>>,
    ntriplets: usize,
}

impl<F: Float, const N: usize> MassAssembler<F, N> {
    /// The pattern of `model` on the numbering `dofs` (pass the assembler's `dofs`), with the
    /// rotated frames given to `Assembler::with_frames` (empty if none). A connectivity entry
    /// outside the numbering is [`AssemblyError::DofOutOfRange`].
    pub fn new<E, M>(
        model: &Model<F, E, M, N>,
        dofs: &DofMap,
        frames: &[(usize, usize, F)],
    ) -> Result<Self, AssemblyError> {
        let ndof = dofs.equation.len();
        for (element, conn) in model.connectivity.iter().enumerate() {
            if let Some(&dof) = conn.iter().find(|&&d| d >= ndof) {
                return Err(AssemblyError::DofOutOfRange { element, dof, ndof });
            }
        }
        let mut pairs = Vec::new();
        for conn in &model.connectivity {
            for &a in conn {
                for &b in conn {
                    if let (Some(i), Some(j)) = (dofs.equation[a], dofs.equation[b]) {
                        pairs.push(Pair { row: i, col: j });
                    }
                }
            }
        }
        let n = dofs.free.len();
        // every index is below n: the connectivity was checked against the numbering above
        let (symbolic, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &pairs)
            .map_err(|_| AssemblyError::TooManyNonZeros {
                nnz: pairs.len(),
                max: usize::MAX,
            })?;
        let element_rotations = model
            .connectivity
            .iter()
            .map(|conn| {
                frames
                    .iter()
                    .filter_map(|&(a, b, beta)| {
                        let ia = conn.iter().position(|&d| d == a)?;
                        let ib = conn.iter().position(|&d| d == b)?;
                        Some((ia, ib, beta.cos(), beta.sin()))
                    })
                    .collect()
            })
            .collect();
        Ok(Self {
            dofs: dofs.clone(),
            symbolic,
            argsort,
            connectivity: model.connectivity.clone(),
            element_rotations,
            ntriplets: pairs.len(),
        })
    }

    /// Number of free unknowns.
    pub fn n(&self) -> usize {
        self.dofs.free.len()
    }

    /// Assemble Σ T_e B_e T_eᵀ over the elements, `block(e)` giving element e's matrix.
    pub fn assemble_blocks<Err>(
        &self,
        mut block: impl FnMut(usize) -> Result<SMatrix<F, N, N>, Err>,
    ) -> Result<SparseColMat<usize, F>, Err> {
        let mut vals = Vec::with_capacity(self.ntriplets);
        for (idx, conn) in self.connectivity.iter().enumerate() {
            let mut k = block(idx)?;
            for &(a, b, c, s) in &self.element_rotations[idx] {
                for j in 0..N {
                    let (ka, kb) = (k[(a, j)], k[(b, j)]);
                    k[(a, j)] = c * ka + s * kb;
                    k[(b, j)] = -s * ka + c * kb;
                }
                for i in 0..N {
                    let (ka, kb) = (k[(i, a)], k[(i, b)]);
                    k[(i, a)] = c * ka + s * kb;
                    k[(i, b)] = -s * ka + c * kb;
                }
            }
            for a in 0..N {
                if self.dofs.equation[conn[a]].is_none() {
                    continue;
                }
                for b in 0..N {
                    if self.dofs.equation[conn[b]].is_some() {
                        vals.push(k[(a, b)]);
                    }
                }
            }
        }
        Ok(
            SparseColMat::new_from_argsort(self.symbolic.clone(), &self.argsort, &vals)
                .expect("pattern"),
        )
    }

    /// The global consistent mass at the full displacement vector `u_full` (all dofs, in the
    /// global — unrotated — frame, as `Assembler::full_displacement` returns it).
    pub fn mass<E: ConsistentMass<F, N>, M>(
        &self,
        model: &Model<F, E, M, N>,
        density: F,
        u_full: &[F],
    ) -> Result<SparseColMat<usize, F>, ModalError> {
        check_density(density)?;
        if model.elements.len() != self.connectivity.len() {
            return Err(AssemblyError::ElementCount {
                elements: model.elements.len(),
                connectivity: self.connectivity.len(),
            }
            .into());
        }
        let ndof = self.dofs.equation.len();
        if u_full.len() != ndof {
            return Err(crate::discrete::ElementError::Unknowns {
                expected: ndof,
                got: u_full.len(),
            }
            .into());
        }
        self.assemble_blocks(|idx| {
            let conn = &model.connectivity[idx];
            let ue = SVector::<F, N>::from_fn(|i, _| u_full[conn[i]]);
            Ok(model.elements[idx].consistent_mass(density, &ue)?)
        })
    }
}
