//! Models of several parts: element sets of different kinds and materials (membrane triangles and
//! bar stiffeners, regions of different rubbers) assembled together over one set of dofs.
//!
//! Every part is a [`Model`] (one element kind, one material, its own follower pressure) over the
//! *same* global dofs and constraints, wrapped in its own [`Assembler`]; [`Parts`] is the
//! [`Equilibrium`] (and [`Evolution`], for history) that sums the parts' residuals, loads,
//! energies and tangents, adds nodal (dead) point loads, and hands the sum to the solvers
//! unchanged. Built on the public `Assembler` API only.
//!
//! The union sparsity pattern of the tangent and each part's value positions in it are computed
//! once, in [`PartsBuilder::build`], from the parts' connectivities (the pattern `Assembler`
//! analyses); an evaluation then adds each part's tangent values at those positions — no sort,
//! no search. A part whose assembled tangent does not have the pattern it was analysed with is a
//! typed error ([`PartsError::Pattern`]), never a silent mismatch. A single part is passed
//! through without copying its tangent.
//!
//! Rotated nodal frames ([`Assembler::with_frames`]) are the assemblers' own: give every part the
//! same frames. The damping metric (see `solve::newton`) is the sum of the metrics of the parts
//! that define one.
//!
//! Cost: each part's assembler makes its own full-length vectors (displacements, residual), and
//! the sum adds O(n + nnz) per part; a single part is returned as it is (plus nodal loads).
//! Scenes of one part use their `Assembler` directly and pay nothing.
use crate::assemble::{Assembler, AssemblyError, Bordered, BorderedEvaluation, ResidualEvaluation};
use crate::discrete::{DofMap, Element, ElementError, Model};
use crate::dynamics::ModalError;
use crate::material::MaterialError;
use crate::membrane::mesh::TriMesh;
use crate::membrane::{Bar2, Bar2Error, Tri3Error};
use crate::scalar::Float;
use crate::solve::{Equilibrium, Evaluation, Evolution, Pattern, Tangent};
use faer::sparse::{SparseColMat, SymbolicSparseColMat, SymbolicSparseColMatRef};
use nalgebra::Vector3;
use std::any::Any;
use std::sync::Arc;

/// Why a multi-part model cannot be built or evaluated; every variant names the part.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PartsError {
    /// No parts at all.
    #[error("a model needs at least one part")]
    NoParts,
    /// A part without elements.
    #[error("part `{part}` has no elements")]
    Empty { part: String },
    /// A part over a different number of dofs than the first part.
    #[error("part `{part}` has {got} dofs, part `{first}` has {expected}")]
    DofCount {
        part: String,
        first: String,
        expected: usize,
        got: usize,
    },
    /// A part whose constraints differ from the first part's.
    #[error("part `{part}`: constraints differ from those of part `{first}`")]
    Constraints { part: String, first: String },
    /// A nodal load on a dof that does not exist or is constrained.
    #[error("nodal load on dof {dof}: {reason}")]
    Load { dof: usize, reason: &'static str },
    /// Bad material constants of a part.
    #[error("part `{part}`: {source}")]
    Material { part: String, source: MaterialError },
    /// A bar of a part cannot be built.
    #[error("part `{part}`, bar {element}: {source}")]
    Bar {
        part: String,
        element: usize,
        source: Bar2Error,
    },
    /// A triangle of a part cannot be built.
    #[error("part `{part}`, triangle {element}: {source}")]
    Tri {
        part: String,
        element: usize,
        source: Tri3Error,
    },
    /// An element of a part failed during an evaluation (the source names the element).
    #[error("part `{part}`, {source}")]
    Element { part: String, source: ElementError },
    /// A part's model cannot be assembled (an index out of range, a non-finite input, invalid
    /// element data).
    #[error("part `{part}`: {source}")]
    Assembly { part: String, source: AssemblyError },
    /// A bar names a node that the node list does not have.
    #[error("part `{part}`, bar {element} names node {node}, the list has {nodes}")]
    Node {
        part: String,
        element: usize,
        node: usize,
        nodes: usize,
    },
    /// A part's history is not a history of that part.
    #[error("part `{part}`: history of another model")]
    History { part: String },
    /// A history with a record set per part, for a different number of parts.
    #[error("history of {got} parts for a model of {expected}")]
    HistoryCount { expected: usize, got: usize },
    /// A part's assembled tangent does not have the pattern analysed for it.
    #[error("part `{part}`: the assembled tangent pattern differs from the analysed one")]
    Pattern { part: String },
}

/// The committed history of one part (its assembler's `Vec` of records, type-erased).
pub type PartHistory = Arc<dyn Any + Send + Sync>;

/// What [`Parts`] needs of one part: an assembler seen through its public API, type-erased so
/// that parts of different element kinds and materials sit in one list.
pub trait Part<F: Float>: Sync {
    /// The part's name (used in errors).
    fn name(&self) -> &str;
    /// Number of global dofs of the part's model.
    fn ndof(&self) -> usize;
    /// Number of elements.
    fn n_elements(&self) -> usize;
    /// The part's equation numbering.
    fn dofs(&self) -> &DofMap;
    /// The free–free tangent pattern, as the part's assembler analyses it (from connectivity),
    /// shared with the part's evaluations.
    fn pattern(&self) -> Pattern;
    /// The part's virgin history.
    fn initial_history(&self) -> PartHistory;
    /// R, K, q of the part at the end of a step.
    fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &PartHistory,
        dt: F,
    ) -> Result<Evaluation<F>, PartsError>;
    /// The part's history at the end of a converged step.
    fn advance(
        &self,
        u: &[F],
        lambda: F,
        history: &PartHistory,
        dt: F,
    ) -> Result<PartHistory, PartsError>;
    /// The part's unit-tension metric, if its elements define one.
    fn metric(&self) -> Option<&Tangent<F>>;
    /// Internal minus pressure forces at every dof (virgin history).
    fn nodal_forces(&self, u: &[F], lambda: F) -> Result<Vec<F>, PartsError>;
    /// The residual and energy alone at (u, λ), virgin history, without the tangent (the
    /// assembler's residual-only pass; by default a full evaluation that keeps them).
    fn residual(&self, u: &[F], lambda: F) -> Result<ResidualEvaluation<F>, PartsError> {
        let ev = self.evaluate_step(u, lambda, &self.initial_history(), F::zero())?;
        Ok(ResidualEvaluation {
            residual: ev.residual,
            energy: ev.energy,
        })
    }
    /// Number of block colours of the part's parallel element loop (0 when it is sequential).
    fn colors(&self) -> usize {
        0
    }
    /// Whether a gas chamber over `cells` can be evaluated in the part's element loop
    /// ([`Assembler::carries_chamber`]); false by default.
    fn carries_chamber(&self, cells: &[&[usize]]) -> bool {
        let _ = cells;
        false
    }
    /// The part's tangent pattern as its assembler keeps it, if it has one to lend.
    fn own_pattern(&self) -> Option<SymbolicSparseColMatRef<'_, usize>> {
        None
    }
    /// [`Assembler::evaluate_bordered`] of the part (`None` if it cannot carry a chamber).
    fn evaluate_bordered(
        &self,
        u: &[F],
        lambda: F,
        history: &PartHistory,
        dt: F,
        into: Bordered<'_, F>,
    ) -> Option<Result<BorderedEvaluation<F>, PartsError>> {
        let _ = (u, lambda, history, dt, into);
        None
    }
    /// The part's discrete model (a `Model<F, E, M, N>`), for a caller who knows its element
    /// and law types and wants its elements, say (`downcast_ref`); `None` if the part has none.
    fn model(&self) -> Option<&dyn Any> {
        None
    }
    /// The part's consistent mass over the free dofs at `density` and the full displacement
    /// `u_full`; `None` if its elements have none (bars).
    fn mass(&self, density: F, u_full: &[F]) -> Option<Result<SparseColMat<usize, F>, ModalError>> {
        let _ = (density, u_full);
        None
    }
}

/// One named part: an [`Assembler`] over a part's [`Model`].
pub struct NamedPart<'m, F: Float, E: Element<F, M, N>, M, const N: usize> {
    /// Name used in errors.
    pub name: String,
    /// The part's assembler.
    pub assembler: Assembler<'m, F, E, M, N>,
    /// The part's consistent mass, where its element has one (see [`MassFn`]).
    pub mass: Option<MassFn<'m, F, E, M, N>>,
}

/// A part's consistent mass over the free dofs at a density and a full displacement (global
/// frame), from its model: set by whoever built the part and knows the element has a
/// [`crate::discrete::ConsistentMass`] (membrane triangles and frusta, shells; not bars).
pub type MassFn<'m, F, E, M, const N: usize> = Box<
    dyn Fn(&Model<F, E, M, N>, &DofMap, F, &[F]) -> Result<SparseColMat<usize, F>, ModalError>
        + Send
        + Sync
        + 'm,
>;

impl<'m, F, E, M, const N: usize> Part<F> for NamedPart<'m, F, E, M, N>
where
    F: Float,
    M: Sync + 'static,
    E: Element<F, M, N> + 'static,
    E::State: 'static,
{
    fn name(&self) -> &str {
        &self.name
    }
    fn model(&self) -> Option<&dyn Any> {
        Some(self.assembler.model())
    }
    fn ndof(&self) -> usize {
        self.assembler.model().x_ref.len()
    }
    fn n_elements(&self) -> usize {
        self.assembler.model().elements.len()
    }
    fn dofs(&self) -> &DofMap {
        &self.assembler.dofs
    }
    fn pattern(&self) -> Pattern {
        self.assembler.shared_pattern().clone()
    }
    fn initial_history(&self) -> PartHistory {
        Arc::new(self.assembler.initial_history())
    }
    fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &PartHistory,
        dt: F,
    ) -> Result<Evaluation<F>, PartsError> {
        let h = self.history(history)?;
        self.assembler
            .evaluate_step(u, lambda, h, dt)
            .map_err(|source| self.element_error(source))
    }
    fn advance(
        &self,
        u: &[F],
        lambda: F,
        history: &PartHistory,
        dt: F,
    ) -> Result<PartHistory, PartsError> {
        let h = self.history(history)?;
        let next = self
            .assembler
            .advance(u, lambda, h, dt)
            .map_err(|source| self.element_error(source))?;
        Ok(Arc::new(next))
    }
    fn metric(&self) -> Option<&Tangent<F>> {
        Equilibrium::metric(&self.assembler)
    }
    fn nodal_forces(&self, u: &[F], lambda: F) -> Result<Vec<F>, PartsError> {
        self.assembler
            .nodal_forces(u, lambda)
            .map_err(|source| self.element_error(source))
    }
    fn residual(&self, u: &[F], lambda: F) -> Result<ResidualEvaluation<F>, PartsError> {
        self.assembler
            .residual(u, lambda)
            .map_err(|source| self.element_error(source))
    }
    fn colors(&self) -> usize {
        self.assembler.colors()
    }
    fn carries_chamber(&self, cells: &[&[usize]]) -> bool {
        self.assembler.carries_chamber(cells)
    }
    fn own_pattern(&self) -> Option<SymbolicSparseColMatRef<'_, usize>> {
        Some(self.assembler.pattern())
    }
    fn evaluate_bordered(
        &self,
        u: &[F],
        lambda: F,
        history: &PartHistory,
        dt: F,
        into: Bordered<'_, F>,
    ) -> Option<Result<BorderedEvaluation<F>, PartsError>> {
        Some(self.history(history).and_then(|h| {
            self.assembler
                .evaluate_bordered(u, lambda, h, dt, into)
                .map_err(|source| self.element_error(source))
        }))
    }
    fn mass(&self, density: F, u_full: &[F]) -> Option<Result<SparseColMat<usize, F>, ModalError>> {
        self.mass.as_ref().map(|m| {
            m(
                self.assembler.model(),
                &self.assembler.dofs,
                density,
                u_full,
            )
        })
    }
}

impl<F: Float, E: Element<F, M, N>, M, const N: usize> NamedPart<'_, F, E, M, N>
where
    E::State: 'static,
{
    fn history<'h>(&self, h: &'h PartHistory) -> Result<&'h Vec<E::State>, PartsError> {
        h.downcast_ref::<Vec<E::State>>()
            .ok_or_else(|| PartsError::History {
                part: self.name.clone(),
            })
    }
    fn element_error(&self, source: ElementError) -> PartsError {
        PartsError::Element {
            part: self.name.clone(),
            source,
        }
    }
}

/// Collects parts and nodal loads; [`Self::build`] checks them and analyses the union pattern.
pub struct PartsBuilder<'m, F: Float> {
    parts: Vec<Box<dyn Part<F> + 'm>>,
    nodal_loads: Vec<(usize, F)>,
    held_loads: Vec<(usize, F)>,
    /// The first part whose model could not be assembled: [`Self::build`] reports it.
    error: Option<PartsError>,
}

impl<'m, F: Float> PartsBuilder<'m, F> {
    /// Add a part: a model with its own element kind, material and pressure over the common dofs.
    /// A model that cannot be assembled (see [`Assembler::new`]) makes [`Self::build`] return
    /// [`PartsError::Assembly`] naming the part.
    pub fn part<E, M, const N: usize>(mut self, name: &str, model: &'m Model<F, E, M, N>) -> Self
    where
        M: Sync + 'static,
        E: Element<F, M, N> + 'static,
        E::State: 'static,
    {
        match Assembler::new(model) {
            Ok(asm) => self.assembled(name, asm),
            Err(source) => {
                self.error.get_or_insert(PartsError::Assembly {
                    part: name.to_string(),
                    source,
                });
                self
            }
        }
    }

    /// Add a part from a ready assembler (e.g. one with rotated frames).
    pub fn assembled<E, M, const N: usize>(
        mut self,
        name: &str,
        assembler: Assembler<'m, F, E, M, N>,
    ) -> Self
    where
        M: Sync + 'static,
        E: Element<F, M, N> + 'static,
        E::State: 'static,
    {
        self.parts.push(Box::new(NamedPart {
            mass: None,
            name: name.to_string(),
            assembler,
        }));
        self
    }

    /// Add a part already type-erased (what the model builder makes).
    pub fn boxed(mut self, part: Box<dyn Part<F> + 'm>) -> Self {
        self.parts.push(part);
        self
    }

    /// Dead point loads at load factor 1: (global dof, force), on free dofs.
    pub fn nodal_loads(mut self, loads: Vec<(usize, F)>) -> Self {
        self.nodal_loads.extend(loads);
        self
    }

    /// Dead point loads held at their value whatever the load factor (a prestress kept while
    /// other loads ramp): in the residual at every λ, λ = 0 included, and not in the path's load
    /// vector q = −∂R/∂λ. (global dof, force), on free dofs.
    pub fn held_loads(mut self, loads: Vec<(usize, F)>) -> Self {
        self.held_loads.extend(loads);
        self
    }

    /// Check the parts against each other and analyse the union tangent pattern.
    pub fn build(self) -> Result<Parts<'m, F>, PartsError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        let first = self.parts.first().ok_or(PartsError::NoParts)?;
        let (ndof, dofs0, name0) = (first.ndof(), first.dofs().clone(), first.name().to_string());
        for p in &self.parts {
            if p.n_elements() == 0 {
                return Err(PartsError::Empty {
                    part: p.name().to_string(),
                });
            }
            if p.ndof() != ndof {
                return Err(PartsError::DofCount {
                    part: p.name().to_string(),
                    first: name0.clone(),
                    expected: ndof,
                    got: p.ndof(),
                });
            }
            let d = p.dofs();
            if d.equation != dofs0.equation || d.fixed != dofs0.fixed || d.held != dofs0.held {
                return Err(PartsError::Constraints {
                    part: p.name().to_string(),
                    first: name0.clone(),
                });
            }
        }
        let n = dofs0.free.len();
        let on_free_dofs = |list: &[(usize, F)]| -> Result<Vec<F>, PartsError> {
            let mut loads = vec![F::zero(); n];
            for &(dof, f) in list {
                match dofs0.equation.get(dof) {
                    None => {
                        return Err(PartsError::Load {
                            dof,
                            reason: "no such dof",
                        })
                    }
                    Some(None) => {
                        return Err(PartsError::Load {
                            dof,
                            reason: "the dof is constrained",
                        })
                    }
                    Some(Some(_)) if !f.is_finite() => {
                        return Err(PartsError::Load {
                            dof,
                            reason: "the load is not finite",
                        })
                    }
                    Some(Some(i)) => loads[*i] += f,
                }
            }
            Ok(loads)
        };
        let loads = on_free_dofs(&self.nodal_loads)?;
        let held = on_free_dofs(&self.held_loads)?;
        // union pattern and each part's value positions in it, once
        let patterns: Vec<Pattern> = self.parts.iter().map(|p| p.pattern()).collect();
        let (symbolic, positions) = union_pattern(n, &patterns);
        let virgin = self.parts.iter().map(|p| p.initial_history()).collect();
        let mut this = Parts {
            virgin,
            parts: self.parts,
            dofs: dofs0,
            loads,
            held,
            symbolic,
            patterns,
            positions,
            metric: None,
            metric_of_part: None,
        };
        // the metric: the sum of the parts' metrics, on the union pattern; one part's own where
        // it alone has one on the union pattern (borrowed, not copied)
        let with_metric: Vec<usize> = (0..this.parts.len())
            .filter(|&k| {
                this.parts[k]
                    .metric()
                    .is_some_and(|g| this.same_pattern(k, g))
            })
            .collect();
        if let [k] = with_metric[..] {
            if this.positions[k].is_none() {
                this.metric_of_part = Some(k);
                return Ok(this);
            }
        }
        if !with_metric.is_empty() {
            let mut vals = vec![F::zero(); this.symbolic.row_idx().len()];
            for &k in &with_metric {
                let g = this.parts[k].metric().expect("filtered above");
                this.add_at(k, g.val(), &mut vals);
            }
            this.metric = Some(Tangent::new(this.symbolic.clone(), vals));
        }
        Ok(this)
    }
}

/// The union of the parts' patterns and each part's value positions in it. Where every part has
/// the same pattern (one part, or parts on one mesh) that pattern is the union, shared, and no
/// positions are made (None: position = index).
fn union_pattern(n: usize, patterns: &[Pattern]) -> (Pattern, Vec<Option<Vec<usize>>>) {
    let first = &patterns[0];
    let same = |s: &Pattern| {
        Arc::ptr_eq(s, first) || (s.col_ptr() == first.col_ptr() && s.row_idx() == first.row_idx())
    };
    if patterns.iter().all(same) {
        return (first.clone(), vec![None; patterns.len()]);
    }
    let mut col_ptr = vec![0usize; n + 1];
    let mut row_idx = Vec::new();
    for j in 0..n {
        let mut rows: Vec<usize> = patterns
            .iter()
            .flat_map(|s| {
                s.row_idx()[s.col_ptr()[j]..s.col_ptr()[j + 1]]
                    .iter()
                    .copied()
            })
            .collect();
        rows.sort_unstable();
        rows.dedup();
        row_idx.extend(rows);
        col_ptr[j + 1] = row_idx.len();
    }
    let positions = patterns
        .iter()
        .map(|s| {
            let mut pos = Vec::with_capacity(s.row_idx().len());
            for j in 0..n {
                let col = &row_idx[col_ptr[j]..col_ptr[j + 1]];
                for &i in &s.row_idx()[s.col_ptr()[j]..s.col_ptr()[j + 1]] {
                    pos.push(col_ptr[j] + col.binary_search(&i).expect("in the union"));
                }
            }
            Some(pos)
        })
        .collect();
    let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
    (Arc::new(symbolic), positions)
}

/// A model of several parts: the [`Equilibrium`] and [`Evolution`] the solvers see.
pub struct Parts<'m, F: Float> {
    parts: Vec<Box<dyn Part<F> + 'm>>,
    /// The common equation numbering.
    pub dofs: DofMap,
    /// Nodal loads at load factor 1 on the free dofs.
    loads: Vec<F>,
    /// Nodal loads held at every load factor, on the free dofs.
    held: Vec<F>,
    /// The union pattern (a part's own, shared, where it is the union).
    symbolic: Pattern,
    patterns: Vec<Pattern>,
    /// Position in the union values of each value of each part's tangent (None: the part's
    /// pattern is the union, position = index).
    positions: Vec<Option<Vec<usize>>>,
    /// The summed metric, unless one part's own serves ([`Self::metric_of_part`]).
    metric: Option<Tangent<F>>,
    /// The one part whose metric is the model's (on the union pattern), borrowed.
    metric_of_part: Option<usize>,
    /// The virgin history of every part (for [`Equilibrium::evaluate`]).
    virgin: Vec<PartHistory>,
}

impl<'m, F: Float> Parts<'m, F> {
    /// Start a model of parts.
    pub fn builder() -> PartsBuilder<'m, F> {
        PartsBuilder {
            parts: Vec::new(),
            nodal_loads: Vec::new(),
            held_loads: Vec::new(),
            error: None,
        }
    }

    /// The parts, in the order they were added.
    pub fn parts(&self) -> &[Box<dyn Part<F> + 'm>] {
        &self.parts
    }

    /// Number of non-zeros of the union tangent pattern.
    pub fn nnz(&self) -> usize {
        self.symbolic.row_idx().len()
    }

    fn same_pattern(&self, k: usize, m: &Tangent<F>) -> bool {
        m.same_pattern(self.patterns[k].as_ref().as_ref())
    }

    /// Add part `k`'s tangent values into the union values `vals`.
    fn add_at(&self, k: usize, values: &[F], vals: &mut [F]) {
        match &self.positions[k] {
            Some(pos) => {
                for (v, &p) in values.iter().zip(pos) {
                    vals[p] += *v;
                }
            }
            None => {
                for (v, x) in vals.iter_mut().zip(values) {
                    *v += *x;
                }
            }
        }
    }

    /// Internal minus pressure forces of all parts minus λ times the nodal loads and the held
    /// loads, at every dof (reactions at constrained dofs), virgin history.
    pub fn nodal_forces(&self, u: &[F], lambda: F) -> Result<Vec<F>, PartsError> {
        let mut out = vec![F::zero(); self.parts[0].ndof()];
        for p in &self.parts {
            for (o, f) in out.iter_mut().zip(p.nodal_forces(u, lambda)?) {
                *o += f;
            }
        }
        for (i, &d) in self.dofs.free.iter().enumerate() {
            out[d] -= self.loads[i] * lambda + self.held[i];
        }
        Ok(out)
    }

    fn add_loads(&self, ev: &mut Evaluation<F>, lambda: F) {
        for (i, (&f, &h)) in self.loads.iter().zip(&self.held).enumerate() {
            if f != F::zero() || h != F::zero() {
                ev.residual[i] -= f * lambda + h;
                ev.load[i] += f;
            }
        }
    }

    fn sum(
        &self,
        u: &[F],
        lambda: F,
        history: &[PartHistory],
        dt: F,
    ) -> Result<Evaluation<F>, PartsError> {
        if history.len() != self.parts.len() {
            return Err(PartsError::HistoryCount {
                expected: self.parts.len(),
                got: history.len(),
            });
        }
        let mut evals = Vec::with_capacity(self.parts.len());
        for (k, (p, h)) in self.parts.iter().zip(history).enumerate() {
            let ev = p.evaluate_step(u, lambda, h, dt)?;
            if !self.same_pattern(k, &ev.tangent) {
                return Err(PartsError::Pattern {
                    part: p.name().to_string(),
                });
            }
            evals.push(ev);
        }
        if evals.len() == 1 {
            let mut ev = evals.pop().expect("one part");
            self.add_loads(&mut ev, lambda);
            return Ok(ev);
        }
        let n = self.dofs.free.len();
        let mut residual = vec![F::zero(); n];
        let mut load = vec![F::zero(); n];
        let mut vals = vec![F::zero(); self.nnz()];
        let (mut energy, mut roundoff, mut internal) = (F::zero(), 0.0, 0.0);
        for (k, ev) in evals.iter().enumerate() {
            for (r, x) in residual.iter_mut().zip(&ev.residual) {
                *r += *x;
            }
            for (q, x) in load.iter_mut().zip(&ev.load) {
                *q += *x;
            }
            self.add_at(k, ev.tangent.val(), &mut vals);
            energy += ev.energy;
            // the floors are norms of sums of magnitudes: the sum of the norms bounds them
            roundoff += ev.roundoff;
            internal += ev.internal_magnitude;
        }
        let mut ev = Evaluation {
            residual,
            tangent: Tangent::new(self.symbolic.clone(), vals),
            load,
            energy,
            roundoff,
            internal_magnitude: internal,
            symmetric: std::cell::OnceCell::new(),
            bordered: 0,
        };
        self.add_loads(&mut ev, lambda);
        Ok(ev)
    }
}

impl<F: Float> Equilibrium<F> for Parts<'_, F> {
    type Error = PartsError;
    fn n(&self) -> usize {
        self.dofs.free.len()
    }
    fn evaluate(&self, u: &[F], lambda: F) -> Result<Evaluation<F>, PartsError> {
        self.sum(u, lambda, &self.virgin, F::zero())
    }
    /// The parts' residual passes (no tangent assembled), summed, less the nodal loads.
    fn residual_only(&self, u: &[F], lambda: F) -> Result<Vec<F>, PartsError> {
        let mut residual = vec![F::zero(); self.dofs.free.len()];
        for p in &self.parts {
            for (r, x) in residual.iter_mut().zip(p.residual(u, lambda)?.residual) {
                *r += x;
            }
        }
        for (r, (&f, &h)) in residual.iter_mut().zip(self.loads.iter().zip(&self.held)) {
            if f != F::zero() || h != F::zero() {
                *r -= f * lambda + h;
            }
        }
        Ok(residual)
    }
    fn metric(&self) -> Option<&Tangent<F>> {
        match self.metric_of_part {
            Some(k) => self.parts[k].metric(),
            None => self.metric.as_ref(),
        }
    }
}

impl<F: Float> Evolution<F> for Parts<'_, F> {
    type History = Vec<PartHistory>;
    fn initial_history(&self) -> Vec<PartHistory> {
        self.virgin.clone()
    }
    fn evaluate_step(
        &self,
        u: &[F],
        lambda: F,
        history: &Vec<PartHistory>,
        dt: F,
    ) -> Result<Evaluation<F>, PartsError> {
        self.sum(u, lambda, history, dt)
    }
    fn advance(
        &self,
        u: &[F],
        lambda: F,
        history: &Vec<PartHistory>,
        dt: F,
    ) -> Result<Vec<PartHistory>, PartsError> {
        self.parts
            .iter()
            .zip(history)
            .map(|(p, h)| p.advance(u, lambda, h, dt))
            .collect()
    }
}

/// Bars between node pairs of a node list (3 dofs per node), for a part named `part`.
pub fn bar_elements<F: Float>(
    part: &str,
    nodes: &[Vector3<F>],
    pairs: &[[usize; 2]],
    area: F,
) -> Result<(Vec<Bar2<F>>, Vec<[usize; 6]>), PartsError> {
    let mut els = Vec::with_capacity(pairs.len());
    let mut conn = Vec::with_capacity(pairs.len());
    for (element, &[a, b]) in pairs.iter().enumerate() {
        if let Some(&node) = [a, b].iter().find(|&&n| n >= nodes.len()) {
            return Err(PartsError::Node {
                part: part.to_string(),
                element,
                node,
                nodes: nodes.len(),
            });
        }
        let bar = Bar2::new([nodes[a], nodes[b]], area).map_err(|source| PartsError::Bar {
            part: part.to_string(),
            element,
            source,
        })?;
        els.push(bar);
        conn.push([3 * a, 3 * a + 1, 3 * a + 2, 3 * b, 3 * b + 1, 3 * b + 2]);
    }
    Ok((els, conn))
}

/// Triangles of a mesh, for a part named `part`.
pub fn tri_elements<F: Float>(
    part: &str,
    mesh: &TriMesh<F>,
    thickness: F,
) -> Result<(Vec<crate::membrane::Tri3<F>>, Vec<[usize; 9]>), PartsError> {
    mesh.elements(thickness)
        .map_err(|(element, source)| PartsError::Tri {
            part: part.to_string(),
            element,
            source,
        })
}
