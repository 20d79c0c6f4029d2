//! Loads by set: follower and dead pressure on cell sets, nodal forces on node sets, edge
//! forces on edge sets, each at λ times its magnitude or, posed inside
//! [`ModelBuilder::held`], at its full magnitude whatever λ; resolved into the nodal load vectors
//! and each cell's pressure.
use super::error::BuildError;
use super::posed::ModelBuilder;
use super::records::{CellPressure, Load};
use super::supports::Resolved;
use crate::membrane::pressure::{axisym_load, triangle_load};
use crate::mesh::CellKind;
use crate::model::layout::Layout;
use crate::scalar::Float;
use crate::shell::pressure::shell_load;
use nalgebra::SVector;
use std::collections::BTreeMap;

/// How a pressure acts as the structure deforms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PressureKind {
    /// Normal to the deformed surface, on its current area (O&K Eq. 9, L&P Eq. 32): a load
    /// stiffness, non-symmetric where the loaded boundary is free.
    #[default]
    Follower,
    /// The reference load, fixed in magnitude and direction: no load stiffness.
    Dead,
}

/// The dead nodal loads, (global dof → force): scaled by λ, and held at every λ.
#[derive(Default)]
pub(super) struct NodalLoads {
    pub(super) ramped: BTreeMap<usize, f64>,
    pub(super) held: BTreeMap<usize, f64>,
}

impl NodalLoads {
    fn of<T>(&mut self, load: &Load<T>) -> &mut BTreeMap<usize, f64> {
        if load.at_every_lambda {
            &mut self.held
        } else {
            &mut self.ramped
        }
    }

    pub(super) fn is_empty(&self) -> bool {
        self.ramped.is_empty() && self.held.is_empty()
    }
}

impl<'a, F: Float + 'static> ModelBuilder<'a, F> {
    /// Pose the loads (and prescribed displacements) that `loads` adds at their full magnitude
    /// at every load factor, λ = 0 included, outside the path's load vector q = −∂R/∂λ: a
    /// prestress kept while another load ramps. A held follower pressure keeps its load
    /// stiffness. The usual sequence solves the prestress alone first (ramped), then builds the
    /// same structure with the prestress held and the next load ramped, and traces that path
    /// from the first one's end: the dofs are numbered the same in both.
    ///
    /// ```
    /// # use dualfem::material::Mooney;
    /// # use dualfem::mesh::Mesh;
    /// # use dualfem::model::{Dof, Model};
    /// let mesh = Mesh::<f64>::rectangle(1.0, 1.0, 4, 4).unwrap();
    /// // a sheet stretched 20 % between its grips, held there while a pressure ramps
    /// let problem = Model::builder(&mesh)
    ///     .membrane("sheet", "all", Mooney::new(1.8, 0.18).unwrap(), 0.1)
    ///     .fix("x0", &[Dof::X, Dof::Y, Dof::Z])
    ///     .fix("x1", &[Dof::Y, Dof::Z])
    ///     .held(|b| b.prescribe("x1", Dof::X, 0.2))
    ///     .follower_pressure("all", 0.01)
    ///     .build()
    ///     .unwrap();
    /// // the grips hold all three components of their nodes: 15 held, 15 clamped
    /// assert_eq!(problem.dofs().free.len(), 3 * 25 - 15 - 15);
    /// ```
    pub fn held(mut self, loads: impl FnOnce(Self) -> Self) -> Self {
        let outer = self.at_every_lambda;
        self.at_every_lambda = true;
        let mut this = loads(self);
        this.at_every_lambda = outer;
        this
    }

    fn load<T>(&self, set: &str, value: T) -> Load<T> {
        Load {
            set: set.to_string(),
            value,
            at_every_lambda: self.at_every_lambda,
        }
    }

    /// A follower pressure of magnitude `p` at λ = 1 on the membrane or shell cells of `set`
    /// (acting on the side of each triangle's right-handed normal; on a meridian of frusta or
    /// cubic shell segments, on its left, (−z′, r′), as it runs from start to end — for a shell
    /// its current midsurface, L&P Eq. 32). Several pressures on the same cells add.
    pub fn follower_pressure(mut self, set: &str, p: f64) -> Self {
        let load = self.load(set, p);
        self.pressures.push(load);
        self
    }

    /// A dead pressure of magnitude `p` at λ = 1 on the cells of `set` (triangles, meridian
    /// segments or cubic shell segments, on the same side as [`Self::follower_pressure`]): the
    /// follower load of the *reference* geometry, λ·p·A·n/3 per triangle node (O&K Eqs. 89–94 at
    /// x = X; the two-point Gauss load of a frustum; L&P Eq. 32 on the reference midsurface of a
    /// shell), fixed in magnitude and direction, so it adds no load stiffness.
    /// The share of held dofs goes to the reaction. The cells need belong to no part: a dead load
    /// is a nodal load, and it is assembled once, in f64, when the problem is built.
    pub fn dead_pressure(mut self, set: &str, p: f64) -> Self {
        let load = self.load(set, p);
        self.dead_pressures.push(load);
        self
    }

    /// A pressure of magnitude `p` at λ = 1 on the cells of `set`, follower
    /// ([`Self::follower_pressure`]) or dead ([`Self::dead_pressure`]) as `kind` says.
    pub fn pressure(self, set: &str, p: f64, kind: PressureKind) -> Self {
        match kind {
            PressureKind::Follower => self.follower_pressure(set, p),
            PressureKind::Dead => self.dead_pressure(set, p),
        }
    }

    /// A force (components in the layout's order: (x, y, z) or (r, z)) at λ = 1 on every node
    /// of `set`, fixed in direction (a dead load).
    pub fn nodal_force(mut self, set: &str, force: [f64; 3]) -> Self {
        let load = self.load(set, force);
        self.nodal.push(load);
        self
    }

    /// A traction per unit reference length at λ = 1 on the edges of an edge set, lumped half to
    /// each end of each edge (exact for linear shape functions and a uniform traction).
    pub fn edge_force(mut self, set: &str, traction: [f64; 3]) -> Self {
        let load = self.load(set, traction);
        self.edge.push(load);
        self
    }

    /// The dead nodal loads of the nodal and edge forces and the dead pressures, on the dofs no
    /// support holds (a force on a held dof is [`BuildError::ForceOnSupport`]; a dead pressure's
    /// share of a held dof goes to the support).
    pub(super) fn resolve_nodal_loads(
        &self,
        layout: Layout,
        supports: &Resolved,
    ) -> Result<NodalLoads, BuildError> {
        let k = layout.dofs_per_node();
        let mesh = self.mesh;
        let mut loads = NodalLoads::default();
        let mut add_force = |n: usize, f: [f64; 3], l: &Load<_>| -> Result<(), BuildError> {
            let set = &l.set;
            for (c, &v) in f.iter().enumerate().take(k) {
                if !v.is_finite() {
                    return Err(BuildError::NonFinite {
                        what: "force",
                        set: set.to_string(),
                        value: v,
                    });
                }
                if v != 0.0 {
                    if supports.holds(k * n + c) {
                        let dof = layout.components()[c];
                        return Err(BuildError::ForceOnSupport {
                            set: set.to_string(),
                            node: n,
                            dof,
                        });
                    }
                    *loads.of(l).entry(k * n + c).or_insert(0.0) += v;
                }
            }
            Ok(())
        };
        for l in &self.nodal {
            for n in self.nodes_of(&l.set)? {
                add_force(n, l.value, l)?;
            }
        }
        for l in &self.edge {
            let edges = mesh.edge_set(&l.set)?;
            for &[a, b] in edges {
                let len = (mesh.position(b) - mesh.position(a)).norm();
                let half = l.value.map(|v| 0.5 * v * len);
                add_force(a, half, l)?;
                add_force(b, half, l)?;
            }
        }
        // dead pressures: the reference follower load, at the free dofs
        for l in &self.dead_pressures {
            let (set, p) = (&l.set, &l.value);
            if !p.is_finite() {
                return Err(BuildError::NonFinite {
                    what: "dead pressure",
                    set: set.clone(),
                    value: *p,
                });
            }
            let cs = mesh.cell_set(set)?;
            let target = loads.of(l);
            let mut add = |dofs: &[usize], f: &[f64]| {
                for (&d, &v) in dofs.iter().zip(f) {
                    if !supports.holds(d) {
                        *target.entry(d).or_insert(0.0) += v;
                    }
                }
            };
            match (cs.kind, layout) {
                (CellKind::Triangle, Layout::Spatial) => {
                    for &c in &cs.cells {
                        let t = mesh.triangles[c];
                        let x = SVector::<f64, 9>::from_fn(|i, _| mesh.position(t[i / 3])[i % 3]);
                        let q = triangle_load(*p, &x);
                        let dofs: [usize; 9] = std::array::from_fn(|i| 3 * t[i / 3] + i % 3);
                        add(&dofs, q.as_slice());
                    }
                }
                (CellKind::Segment, Layout::Meridian) => {
                    for &c in &cs.cells {
                        let [a, b] = mesh.segments[c];
                        let (pa, pb) = (mesh.position(a), mesh.position(b));
                        let x = SVector::<f64, 4>::new(pa.x, pa.y, pb.x, pb.y);
                        let q = axisym_load(*p, &x);
                        add(&[2 * a, 2 * a + 1, 2 * b, 2 * b + 1], q.as_slice());
                    }
                }
                (CellKind::Cubic, Layout::Shell) => {
                    for &c in &cs.cells {
                        let nodes = mesh.cubics[c];
                        let x = SVector::<f64, 12>::from_fn(|i, _| {
                            if i % 3 == 2 {
                                0.0
                            } else {
                                mesh.position(nodes[i / 3])[i % 3]
                            }
                        });
                        let q = shell_load(*p, &x);
                        let dofs: [usize; 12] = std::array::from_fn(|i| 3 * nodes[i / 3] + i % 3);
                        add(&dofs, q.as_slice());
                    }
                }
                _ => {
                    return Err(BuildError::Pressure {
                        set: set.clone(),
                        reason: "a dead pressure needs triangles (spatial), segments (meridian) or cubic segments (shell)",
                    })
                }
            }
        }
        Ok(loads)
    }

    /// The follower pressure on every cell a pressure names; a pressure on cells no part has,
    /// or only bars have, is [`BuildError::Pressure`].
    pub(super) fn resolve_pressures(
        &self,
    ) -> Result<BTreeMap<(CellKind, usize), CellPressure>, BuildError> {
        let mesh = self.mesh;
        // pressures: a magnitude per cell of each kind
        let mut pressure: BTreeMap<(CellKind, usize), CellPressure> = BTreeMap::new();
        for l in &self.pressures {
            let (set, p) = (&l.set, &l.value);
            if !p.is_finite() {
                return Err(BuildError::NonFinite {
                    what: "pressure",
                    set: set.clone(),
                    value: *p,
                });
            }
            let cs = mesh.cell_set(set)?;
            let owners: Vec<_> = self.parts.iter().filter(|pp| pp.kind == cs.kind).collect();
            if owners.is_empty() {
                return Err(BuildError::Pressure {
                    set: set.clone(),
                    reason: "no part has cells of its kind",
                });
            }
            if owners.iter().all(|pp| !pp.pressurable) {
                return Err(BuildError::Pressure {
                    set: set.clone(),
                    reason: "its cells are bars, which carry no pressure",
                });
            }
            for &c in &cs.cells {
                let cell = pressure.entry((cs.kind, c)).or_default();
                if l.at_every_lambda {
                    cell.held += p;
                } else {
                    cell.ramped += p;
                }
            }
        }
        Ok(pressure)
    }
}
