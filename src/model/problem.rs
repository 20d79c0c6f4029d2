//! The owning problem the model builder returns: the [`Equilibrium`] and [`Evolution`] every
//! solver takes, with outputs by named set so that a scene never indexes a dof by hand.
//!
//! A problem of one part with no nodal loads evaluates that part's assembler directly (the
//! arithmetic of a hand-built `Assembler`, bit for bit, and no extra pass over the tangent);
//! several parts or nodal loads go through [`Parts`].
use super::layout::{Dof, Layout};
use crate::dynamics::{check_base_state, check_count, modes, EigenOptions, ModalError, Spectrum};
use crate::mesh::{CellKind, Mesh, MeshError};
use crate::parts::{Part, PartHistory, Parts, PartsError};
use crate::scalar::Float;
use crate::solve::{Equilibrium, Evaluation, Evolution};
use faer::sparse::SparseColMat;
use std::collections::BTreeMap;

/// The cells of one cell set, by node.
pub(crate) enum Surface {
    Triangles(Vec<[usize; 3]>),
    Segments(Vec<[usize; 2]>),
    /// Cells of a kind with no volume formula here (cubic shell segments).
    Other(CellKind),
}

pub(super) enum Inner<F: Float> {
    One(Box<dyn Part<F>>),
    Many(Box<Parts<'static, F>>),
}

/// A model ready to solve: parts, supports and loads over one set of dofs.
pub struct Problem<F: Float> {
    inner: Inner<F>,
    layout: Layout,
    /// Named node sets of the mesh (and the nodes of its edge and cell sets under their names).
    sets: BTreeMap<String, Vec<usize>>,
    /// The triangles (spatial) or segments (meridian) of every cell set, for volumes.
    surfaces: BTreeMap<String, Surface>,
    nodes: usize,
    x_ref: Vec<F>,
    frames: Vec<(usize, usize, F, F)>,
    n_dofs: usize,
    virgin: Vec<PartHistory>,
}

impl<F: Float> Problem<F> {
    pub(super) fn new(
        inner: Inner<F>,
        layout: Layout,
        mesh: &Mesh<F>,
        x_ref: Vec<F>,
        frames: Vec<(usize, usize, F)>,
        n_dofs: usize,
    ) -> Self {
        let mut sets = BTreeMap::new();
        let mut surfaces = BTreeMap::new();
        for name in mesh.cell_set_names() {
            if let Ok(cs) = mesh.cell_set(name) {
                let surface = match cs.kind {
                    CellKind::Triangle => {
                        Surface::Triangles(cs.cells.iter().map(|&c| mesh.triangles[c]).collect())
                    }
                    CellKind::Segment => {
                        Surface::Segments(cs.cells.iter().map(|&c| mesh.segments[c]).collect())
                    }
                    kind => Surface::Other(kind),
                };
                surfaces.insert(name.to_string(), surface);
                let cells = mesh.cells(cs.kind);
                let mut nodes: Vec<usize> = cs
                    .cells
                    .iter()
                    .flat_map(|&c| cells[c].iter().copied())
                    .collect();
                nodes.sort_unstable();
                nodes.dedup();
                sets.insert(name.to_string(), nodes);
            }
        }
        for name in mesh.node_set_names() {
            if let Ok(n) = mesh.node_set(name) {
                sets.insert(name.to_string(), n.to_vec());
            }
        }
        let virgin = match &inner {
            Inner::One(p) => vec![p.initial_history()],
            Inner::Many(_) => Vec::new(),
        };
        Self {
            inner,
            layout,
            sets,
            surfaces,
            nodes: mesh.nodes.len(),
            x_ref,
            frames: frames
                .into_iter()
                .map(|(a, b, beta)| (a, b, beta.cos(), beta.sin()))
                .collect(),
            n_dofs,
            virgin,
        }
    }

    /// The cells of a cell set by node (triangles, segments), for the volume they bound.
    pub(crate) fn surface(&self, set: &str) -> Result<&Surface, ProblemError> {
        Ok(self.surfaces.get(set).ok_or_else(|| MeshError::NoSuchSet {
            kind: crate::mesh::SetKind::Cell,
            name: set.to_string(),
            available: self.surfaces.keys().cloned().collect(),
        })?)
    }

    /// The rotated nodal frames: global dof pairs (a, b) with cos β, sin β.
    pub(crate) fn frames(&self) -> &[(usize, usize, F, F)] {
        &self.frames
    }

    /// How the nodes carry their unknowns.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Number of mesh nodes.
    pub fn nodes(&self) -> usize {
        self.nodes
    }

    /// Number of global dofs (free and held).
    pub fn n_dofs(&self) -> usize {
        self.n_dofs
    }

    /// The equation numbering.
    pub fn dofs(&self) -> &crate::discrete::DofMap {
        match &self.inner {
            Inner::One(p) => p.dofs(),
            Inner::Many(p) => &p.dofs,
        }
    }

    /// Whether a gas chamber over `cells` (global dofs of each) can be evaluated in the
    /// problem's element loop: a problem of one part whose elements are those cells
    /// ([`Part::carries_chamber`]).
    pub(crate) fn carries_chamber(&self, cells: &[&[usize]]) -> bool {
        match &self.inner {
            Inner::One(p) => p.carries_chamber(cells),
            Inner::Many(_) => false,
        }
    }

    /// The tangent's pattern of a problem of one part that lends it ([`Part::own_pattern`]).
    pub(crate) fn own_pattern(&self) -> Option<faer::sparse::SymbolicSparseColMatRef<'_, usize>> {
        match &self.inner {
            Inner::One(p) => p.own_pattern(),
            Inner::Many(_) => None,
        }
    }

    /// R and q of the virgin history with a chamber's pressure on the one part's elements, the
    /// tangent written into a bordered matrix ([`crate::assemble::Assembler::evaluate_bordered`]);
    /// `None` where the problem cannot carry a chamber ([`Self::carries_chamber`]).
    pub(crate) fn evaluate_bordered(
        &self,
        u: &[F],
        lambda: F,
        into: crate::assemble::Bordered<'_, F>,
    ) -> Option<Result<crate::assemble::BorderedEvaluation<F>, PartsError>> {
        match &self.inner {
            Inner::One(p) => p.evaluate_bordered(u, lambda, &self.virgin[0], F::zero(), into),
            Inner::Many(_) => None,
        }
    }

    /// The parts, in the order they were added.
    pub fn parts(&self) -> Vec<&dyn Part<F>> {
        match &self.inner {
            Inner::One(p) => vec![p.as_ref()],
            Inner::Many(p) => p.parts().iter().map(|b| b.as_ref()).collect(),
        }
    }

    /// The nodes of a named set (node, edge or cell set of the mesh).
    pub fn set(&self, name: &str) -> Result<&[usize], MeshError> {
        self.sets
            .get(name)
            .map(Vec::as_slice)
            .ok_or_else(|| MeshError::NoSuchSet {
                kind: crate::mesh::SetKind::Node,
                name: name.to_string(),
                available: self.sets.keys().cloned().collect(),
            })
    }

    /// The equation of a node's component, `None` if it is held (or the layout lacks it).
    pub fn equation(&self, node: usize, dof: Dof) -> Option<usize> {
        let c = self.layout.component(dof)?;
        let d = self.layout.dofs_per_node() * node + c;
        self.dofs().equation.get(d).copied().flatten()
    }

    /// The state must have one entry per free unknown.
    fn check_unknowns(&self, u: &[F]) -> Result<(), ProblemError> {
        let expected = self.dofs().free.len();
        if u.len() == expected {
            Ok(())
        } else {
            Err(ProblemError::Unknowns {
                expected,
                got: u.len(),
            })
        }
    }

    /// Displacement of every global dof (constrained ones at λ times their prescribed value plus
    /// any held value), in the global frame (rotated nodal frames turned back).
    ///
    /// # Panics
    /// If `u` has fewer entries than the problem has unknowns (the outputs by set below check
    /// it and return [`ProblemError::Unknowns`]).
    pub fn full_displacement(&self, u: &[F], lambda: F) -> Vec<F> {
        let mut full = self.dofs().expand(u, lambda);
        for &(a, b, c, s) in &self.frames {
            let (ua, ub) = (full[a], full[b]);
            full[a] = c * ua - s * ub;
            full[b] = s * ua + c * ub;
        }
        full
    }

    /// The free unknowns of a displacement `full` of every global dof in the global frame — the
    /// inverse of [`Self::full_displacement`] at the free dofs (rotated nodal frames turned
    /// back): a start state from a displacement field, a guess or a solution carried over from
    /// another mesh.
    ///
    /// # Panics
    /// If `full` has fewer entries than the problem has global dofs.
    pub fn unknowns_of(&self, full: &[F]) -> Vec<F> {
        let mut local = full.to_vec();
        for &(a, b, c, s) in &self.frames {
            let (ua, ub) = (local[a], local[b]);
            local[a] = c * ua + s * ub;
            local[b] = c * ub - s * ua;
        }
        self.dofs().free.iter().map(|&d| local[d]).collect()
    }

    /// Current positions x = X + u of every global dof.
    ///
    /// # Panics
    /// As [`Self::full_displacement`].
    pub fn positions(&self, u: &[F], lambda: F) -> Vec<F> {
        self.full_displacement(u, lambda)
            .iter()
            .zip(&self.x_ref)
            .map(|(a, b)| *a + *b)
            .collect()
    }

    /// The displacement of each node of a set (components in the layout's order, padded with
    /// zeros to three).
    pub fn displacement(
        &self,
        set: &str,
        u: &[F],
        lambda: F,
    ) -> Result<Vec<[f64; 3]>, ProblemError> {
        let nodes = self.set(set)?;
        self.check_unknowns(u)?;
        let full = self.full_displacement(u, lambda);
        let k = self.layout.dofs_per_node();
        Ok(nodes
            .iter()
            .map(|&n| std::array::from_fn(|c| if c < k { full[k * n + c].as_f64() } else { 0.0 }))
            .collect())
    }

    /// The current position of each node of a set (components in the layout's order: (x, y, z);
    /// (r, z, 0) on a meridian; (r, z, α) on a shell, whose third unknown is the director
    /// rotation from its reference angle).
    pub fn position(&self, set: &str, u: &[F], lambda: F) -> Result<Vec<[f64; 3]>, ProblemError> {
        let nodes = self.set(set)?;
        self.check_unknowns(u)?;
        let x = self.positions(u, lambda);
        let k = self.layout.dofs_per_node();
        Ok(nodes
            .iter()
            .map(|&n| std::array::from_fn(|c| if c < k { x[k * n + c].as_f64() } else { 0.0 }))
            .collect())
    }

    /// Nodal forces f_int − λ f_ext at every dof (reactions where held; in a rotated node's
    /// frame for the nodes of an oblique symmetry plane), virgin history.
    pub fn nodal_forces(&self, u: &[F], lambda: F) -> Result<Vec<F>, PartsError> {
        match &self.inner {
            Inner::One(p) => p.nodal_forces(u, lambda),
            Inner::Many(p) => p.nodal_forces(u, lambda),
        }
    }

    /// The volume of the cells of a cell set at positions `x` (all global dofs): the flux
    /// (1/3)∮ x·n dA through them with n on the side the pressure pushes (the normal of
    /// [`crate::model::ModelBuilder::follower_pressure`]). Triangles: (1/6) Σ x₀·(x₁ × x₂);
    /// frusta: (2π/3) Σ ∫₀¹ r (−r z′ + z r′) dξ (two Gauss points, exact). For a closed surface
    /// that is the volume it encloses, for an open one the volume of the cone from the origin.
    fn volume_at(&self, set: &str, x: &[F]) -> Result<f64, ProblemError> {
        let surface = self.surface(set)?;
        let k = self.layout.dofs_per_node();
        let at = |n: usize, c: usize| x[k * n + c].as_f64();
        match (surface, self.layout) {
            (Surface::Triangles(t), Layout::Spatial) => Ok(t
                .iter()
                .map(|&[a, b, c]| {
                    let p = |n| nalgebra::Vector3::new(at(n, 0), at(n, 1), at(n, 2));
                    p(a).dot(&p(b).cross(&p(c))) / 6.0
                })
                .sum()),
            (Surface::Segments(s), Layout::Meridian) => {
                let g = 0.5 / 3f64.sqrt();
                Ok(s.iter()
                    .map(|&[a, b]| {
                        let (r0, z0, r1, z1) = (at(a, 0), at(a, 1), at(b, 0), at(b, 1));
                        let (dr, dz) = (r1 - r0, z1 - z0);
                        [0.5 - g, 0.5 + g]
                            .iter()
                            .map(|&xi| {
                                let (r, z) = (r0 + xi * dr, z0 + xi * dz);
                                0.5 * r * (z * dr - r * dz)
                            })
                            .sum::<f64>()
                            * (2.0 * std::f64::consts::PI / 3.0)
                    })
                    .sum())
            }
            (Surface::Other(kind), _) => Err(ProblemError::Volume {
                set: set.to_string(),
                reason: match kind {
                    CellKind::Cubic => "its cells are cubic shell segments",
                    _ => "its cells bound no volume",
                },
            }),
            _ => Err(ProblemError::Volume {
                set: set.to_string(),
                reason: "its cells are not of the problem's layout (triangles in space, segments of a meridian)",
            }),
        }
    }

    /// The volume bounded by the cells of a cell set in the deformed state (see
    /// [`Self::swept_volume`] for the formula): the enclosed volume of a closed surface — a
    /// balloon's whole meridian from pole to pole, a closed bag of triangles.
    pub fn volume(&self, set: &str, u: &[F], lambda: F) -> Result<f64, ProblemError> {
        self.check_unknowns(u)?;
        self.volume_at(set, &self.positions(u, lambda))
    }

    /// The volume the cells of a cell set sweep from the reference to the deformed state,
    /// V(x) − V(X) with V(x) = (1/3)∮ x·n dA and n on the pressure's side: exact for a surface
    /// whose boundary is held (a cushion clamped on its rim, a disk clamped at its edge), where
    /// it is the volume the inflation adds (the pressure's work conjugate, dW = p dV).
    pub fn swept_volume(&self, set: &str, u: &[F], lambda: F) -> Result<f64, ProblemError> {
        self.check_unknowns(u)?;
        Ok(self.volume_at(set, &self.positions(u, lambda))? - self.volume_at(set, &self.x_ref)?)
    }

    /// The consistent mass over the free dofs (O&K Eq. 19, summed over the parts; in the rotated
    /// frames of oblique symmetry planes, like the tangent) at mass density `density` and the
    /// state (u, λ). A part of bars has none: [`ProblemError::NoMass`].
    pub fn mass(
        &self,
        density: F,
        u: &[F],
        lambda: F,
    ) -> Result<SparseColMat<usize, F>, ProblemError> {
        self.check_unknowns(u)?;
        let full = self.full_displacement(u, lambda);
        let mut masses = Vec::new();
        for part in self.parts() {
            let m = part
                .mass(density, &full)
                .ok_or_else(|| ProblemError::NoMass {
                    part: part.name().to_string(),
                })??;
            masses.push(m);
        }
        if masses.len() == 1 {
            return Ok(masses.pop().expect("one part"));
        }
        // several parts: their patterns differ, so sum by triplets (duplicates add)
        let n = self.dofs().free.len();
        let mut triplets = Vec::new();
        for m in &masses {
            let m = m.as_ref();
            let (cp, ri, v) = (m.col_ptr(), m.row_idx(), m.val());
            for j in 0..n {
                for k in cp[j]..cp[j + 1] {
                    triplets.push(faer::sparse::Triplet::new(ri[k], j, v[k]));
                }
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &triplets).map_err(|_| {
            ProblemError::Modal(ModalError::Assembly(
                crate::assemble::AssemblyError::TooManyNonZeros {
                    nnz: triplets.len(),
                    max: usize::MAX,
                },
            ))
        })
    }

    /// Small vibrations about the deformed state (u, λ) (O&K §3: (K − ω²M) φ = 0 with the
    /// tangent K, including the follower-pressure load stiffness, and the consistent mass M at
    /// `density`): the state must be an equilibrium to `tolerance`
    /// ([`crate::dynamics::check_base_state`]), the modes come from [`crate::dynamics::modes`].
    pub fn modes_about(
        &self,
        density: F,
        u: &[F],
        lambda: F,
        tolerance: f64,
        opts: &EigenOptions,
    ) -> Result<Spectrum, ProblemError> {
        if !(density.as_f64() > 0.0 && density.is_finite()) {
            return Err(ModalError::NonPositiveDensity {
                density: density.as_f64(),
            }
            .into());
        }
        check_count(opts.count, self.dofs().free.len())?;
        let ev = self.evaluate(u, lambda)?;
        check_base_state(&ev, lambda, tolerance)?;
        let m = self.mass(density, u, lambda)?;
        Ok(modes(&ev.tangent, &m, opts)?)
    }

    /// The free unknowns of the uniform in-plane dilatation u = e·X of the reference: (eX, eY, 0)
    /// on a spatial model, (eR, 0) on a meridian — the homogeneous stretched state 1 + e of a
    /// flat membrane whose boundary is pulled out radially.
    pub fn dilatation(&self, e: f64) -> Vec<F> {
        let k = self.layout.dofs_per_node();
        self.dofs()
            .free
            .iter()
            .map(|&d| {
                if d % k == k - 1 {
                    F::zero()
                } else {
                    self.x_ref[d] * F::of(e)
                }
            })
            .collect()
    }

    /// The reference position X of every global dof (the layout's components of each node).
    pub fn reference(&self) -> &[F] {
        &self.x_ref
    }

    /// The per-element states of part `part` (in the order [`Self::parts`] lists them) in a
    /// history that [`Evolution`] produced: `None` if there is no such part or its states are
    /// not of type `S` (the state of its material law, e.g. `J2State` of `J2Plastic`).
    pub fn states<'h, S: 'static>(
        &self,
        history: &'h [PartHistory],
        part: usize,
    ) -> Option<&'h [S]> {
        history
            .get(part)?
            .downcast_ref::<Vec<S>>()
            .map(|v| v.as_slice())
    }

    /// The total reaction on the nodes of a set: the sum of their nodal forces, per component.
    pub fn reaction(&self, set: &str, u: &[F], lambda: F) -> Result<[f64; 3], ProblemError> {
        let nodes = self.set(set)?.to_vec();
        self.check_unknowns(u)?;
        let f = self.nodal_forces(u, lambda)?;
        let k = self.layout.dofs_per_node();
        let mut sum = [0.0; 3];
        for n in nodes {
            for (c, s) in sum.iter_mut().enumerate().take(k) {
                *s += f[k * n + c].as_f64();
            }
        }
        Ok(sum)
    }
}

/// An output asked of a problem that it cannot give.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProblemError {
    /// No such set.
    #[error(transparent)]
    Set(#[from] MeshError),
    /// The evaluation failed.
    #[error(transparent)]
    Parts(#[from] PartsError),
    /// The modal analysis failed (base state not in equilibrium, bad density, eigen-solver).
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// A part whose elements have no consistent mass (bars).
    #[error("part `{part}` has no consistent mass")]
    NoMass {
        /// The part.
        part: String,
    },
    /// A state vector whose length is not the problem's number of free unknowns.
    #[error("a state of {got} unknowns given to a problem of {expected}")]
    Unknowns {
        /// Free unknowns of the problem.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// A volume asked of a set that bounds none.
    #[error("no volume of the cell set {set:?}: {reason}")]
    Volume {
        /// The set asked for.
        set: String,
        /// Why it bounds no volume.
        reason: &'static str,
    },
}

impl<F: Float> Equilibrium<F> for Problem<F> {
    type Error = PartsError;
    fn n(&self) -> usize {
        self.dofs().free.len()
    }
    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, PartsError> {
        match &self.inner {
            Inner::One(p) => p.evaluate_step(u, lambda, &self.virgin[0], F::zero()),
            Inner::Many(p) => p.evaluate(u, lambda),
        }
    }
    fn residual_only(&self, u: &[F], lambda: F) -> Result<Vec<F>, PartsError> {
        match &self.inner {
            Inner::One(p) => p.residual(u, lambda).map(|r| r.residual),
            Inner::Many(p) => p.residual_only(u, lambda),
        }
    }
    fn metric(&self) -> Option<&crate::solve::Tangent<F>> {
        match &self.inner {
            Inner::One(p) => p.metric(),
            Inner::Many(p) => Equilibrium::metric(p.as_ref()),
        }
    }
}

impl<F: Float> Evolution<F> for Problem<F> {
    type History = Vec<PartHistory>;
    fn initial_history(&self) -> Vec<PartHistory> {
        match &self.inner {
            Inner::One(_) => self.virgin.clone(),
            Inner::Many(p) => p.initial_history(),
        }
    }
    fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &Vec<PartHistory>,
        dt: F,
    ) -> Result<Evaluation<F>, PartsError> {
        match &self.inner {
            Inner::One(p) => match history.as_slice() {
                [h] => p.evaluate_step(u, lambda, h, dt),
                _ => Err(PartsError::HistoryCount {
                    expected: 1,
                    got: history.len(),
                }),
            },
            Inner::Many(p) => p.evaluate_step(u, lambda, history, dt),
        }
    }
    fn advance(
        &self,
        u: &[F],
        lambda: F,
        history: &Vec<PartHistory>,
        dt: F,
    ) -> Result<Vec<PartHistory>, PartsError> {
        match &self.inner {
            Inner::One(p) => match history.as_slice() {
                [h] => Ok(vec![p.advance(u, lambda, h, dt)?]),
                _ => Err(PartsError::HistoryCount {
                    expected: 1,
                    got: history.len(),
                }),
            },
            Inner::Many(p) => p.advance(u, lambda, history, dt),
        }
    }
}
