//! The model builder: a structure posed by named sets, never by dof numbers.
//!
//! ```text
//! mesh (named sets) ──► ModelBuilder: parts · supports · loads ──► build() ──► Problem
//! ```
//! A **part** is a cell set with an element kind, a law and a section: membrane triangles
//! ([`ModelBuilder::membrane`] on a triangle set), axisymmetric frusta (the same call on a set of
//! segments of a meridian), bars ([`ModelBuilder::bars`]), the cubic shell of revolution
//! ([`ModelBuilder::shell`] on a set of cubic segments, with a [`ShellSection`]). The law's type
//! must fit the kind — a membrane or a shell takes a [`ConstitutiveLaw<F, 3>`] of its strain
//! vector, a bar an [`AxialEnergy`] — so a law that does not fit is a compile error (the types
//! cannot tell a membrane's strain from a shell's: both are three components). Several parts
//! share the nodes and their dofs.
//!
//! **Supports** act on the nodes of a set (a node set, an edge set's nodes, or a cell set's
//! nodes) by component ([`Dof`]): fixed ([`ModelBuilder::fix`]), prescribed to λ·ū
//! ([`ModelBuilder::prescribe`]), or a symmetry plane given by its normal
//! ([`ModelBuilder::symmetry_plane`], [`ModelBuilder::vertical_symmetry`]) — along a coordinate
//! axis it fixes that component, oblique in the x–y plane it makes the rotated nodal frames of
//! the assembler (`Assembler::with_frames`) and fixes the normal component in them.
//!
//! **Loads** act on sets too, each at load factor λ times its magnitude: follower pressure on a
//! cell set of membranes or shells ([`ModelBuilder::follower_pressure`]), dead pressure
//! ([`ModelBuilder::dead_pressure`]), either by [`PressureKind`] ([`ModelBuilder::pressure`]),
//! nodal forces on the nodes of a
//! set and edge forces per unit length on an edge set. A pressure on a part of a part's cells
//! splits that part into the pressurised and the unloaded cells.
//!
//! [`ModelBuilder::build`] checks everything against the mesh and the layout (typed
//! [`BuildError`]s naming the set, the part or the component), builds the elements, numbers the
//! dofs and analyses the tangent pattern once, and returns an owning [`Problem`] — no borrow
//! lifetime — that Newton, the path and time solvers, and the writers take.
mod kernel;

use super::layout::{Dof, Layout};
use super::problem::{Inner, Problem};
use crate::assemble::{AssemblyError, PressureTangent};
use crate::discrete::{ConsistentMass, Element, Model};
use crate::dynamics::{MassAssembler, ModalError};
use crate::material::{AxialEnergy, ConstitutiveLaw};
use crate::membrane::pressure::{axisym_load, triangle_load};
use crate::membrane::{Axisym2, Axisym2Error, Bar2, Bar2Error, Tri3, Tri3Error};
use crate::mesh::{CellKind, Mesh, MeshError};
use crate::parts::{NamedPart, Part, Parts, PartsError};
use crate::scalar::Float;
use crate::shell::mesh::shell_elements;
use crate::shell::pressure::shell_load;
use crate::shell::{SectionError, ShellError, ShellSection};
use nalgebra::{SVector, Vector3};
use std::collections::BTreeMap;

/// Why a model cannot be built; every variant names the set, part or component at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// A set name the mesh does not have, or a defect of the mesh.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// No part at all.
    #[error("a model needs at least one part")]
    NoParts,
    /// Two parts of the same name.
    #[error("two parts are named `{part}`")]
    DuplicatePart { part: String },
    /// A part whose cells are of a kind the call does not build.
    #[error("part `{part}`: set `{set}` holds {kind}s, {call} needs {needs}")]
    WrongCells {
        part: String,
        set: String,
        kind: CellKind,
        call: &'static str,
        needs: &'static str,
    },
    /// Parts whose element kinds carry different unknowns per node (triangles beside frusta).
    #[error("part `{part}` needs the {got:?} layout, the model's first part set {first:?}")]
    Layout {
        part: String,
        first: Layout,
        got: Layout,
    },
    /// A support or load on a component the model's element kinds do not have.
    #[error("{what} on set `{set}`: a {layout:?} model has no {dof:?} component")]
    NoSuchDof {
        what: &'static str,
        set: String,
        dof: Dof,
        layout: Layout,
    },
    /// A symmetry plane whose normal is zero, not finite, or out of the x–y plane and oblique.
    #[error("symmetry plane on set `{set}`: normal {normal:?} {reason}")]
    Plane {
        set: String,
        normal: [f64; 3],
        reason: &'static str,
    },
    /// A value that must be finite is not.
    #[error("{what} on set `{set}` is not finite ({value})")]
    NonFinite {
        what: &'static str,
        set: String,
        value: f64,
    },
    /// A pressure on cells that carry no pressure (bars), or on cells of no part.
    #[error("pressure on set `{set}`: {reason}")]
    Pressure { set: String, reason: &'static str },
    /// The same dof is held by two supports at different values.
    #[error("node {node}, {dof:?}: held at {first} by set `{first_set}` and at {second} by `{second_set}`")]
    ConflictingSupport {
        node: usize,
        dof: Dof,
        first: f64,
        first_set: String,
        second: f64,
        second_set: String,
    },
    /// A force on a node whose component is held: the support would take it silently.
    #[error("force on set `{set}`: node {node}, {dof:?} is held by a support")]
    ForceOnSupport { set: String, node: usize, dof: Dof },
    /// A triangle of a part cannot be built (degenerate, a bad thickness).
    #[error("part `{part}`, triangle {cell}: {source}")]
    Triangle {
        part: String,
        cell: usize,
        source: Tri3Error,
    },
    /// A frustum of a part cannot be built.
    #[error("part `{part}`, segment {cell}: {source}")]
    Frustum {
        part: String,
        cell: usize,
        source: Axisym2Error,
    },
    /// A cubic shell element of a part cannot be built.
    #[error("part `{part}`, cubic segment {cell}: {source}")]
    Shell {
        part: String,
        cell: usize,
        source: ShellError,
    },
    /// A shell part's section does not fit the mesh.
    #[error("part `{part}`: {source}")]
    Section { part: String, source: SectionError },
    /// A bar of a part cannot be built.
    #[error("part `{part}`, bar {cell}: {source}")]
    Bar {
        part: String,
        cell: usize,
        source: Bar2Error,
    },
    /// A part's model cannot be assembled.
    #[error("part `{part}`: {source}")]
    Assembly { part: String, source: AssemblyError },
    /// The parts cannot be summed.
    #[error(transparent)]
    Parts(#[from] PartsError),
}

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

/// What the builder has resolved when the parts are built: the common dofs, supports and frames.
pub(super) struct Common<F: Float> {
    pub(super) x_ref: Vec<F>,
    pub(super) constraints: Vec<(usize, F)>,
    pub(super) frames: Vec<(usize, usize, F)>,
    pub(super) pressure_tangent: PressureTangent,
}

type Factory<'a, F> =
    Box<dyn Fn(&Common<F>, &str, &[usize], F) -> Result<Box<dyn Part<F>>, BuildError> + 'a>;

struct PendingPart<'a, F: Float> {
    name: String,
    set: String,
    kind: CellKind,
    layout: Layout,
    pressurable: bool,
    factory: Factory<'a, F>,
}

enum Support<'a> {
    Fix(Vec<Dof>),
    Prescribe(Dof, f64),
    /// A displacement at λ = 1 that varies with the node's reference position.
    PrescribeField(Dof, Box<dyn Fn(Vector3<f64>) -> f64 + 'a>),
    /// Normal in the x–y plane: the frame angle β with ũ_b along (−sin β, cos β).
    Frame(f64),
}

/// Collects parts, supports and loads on the sets of one mesh; [`Self::build`] checks them.
pub struct ModelBuilder<'a, F: Float> {
    mesh: &'a Mesh<F>,
    parts: Vec<PendingPart<'a, F>>,
    supports: Vec<(String, Support<'a>)>,
    pressures: Vec<(String, f64)>,
    dead_pressures: Vec<(String, f64)>,
    nodal: Vec<(String, [f64; 3])>,
    edge: Vec<(String, [f64; 3])>,
    pressure_tangent: PressureTangent,
    error: Option<BuildError>,
}

impl<F: Float> Model<F, (), (), 0> {
    /// Start a model on a mesh.
    pub fn builder(mesh: &Mesh<F>) -> ModelBuilder<'_, F> {
        ModelBuilder::new(mesh)
    }
}

impl<'a, F: Float + 'static> ModelBuilder<'a, F> {
    /// Start a model on a mesh.
    pub fn new(mesh: &'a Mesh<F>) -> Self {
        Self {
            mesh,
            parts: Vec::new(),
            supports: Vec::new(),
            pressures: Vec::new(),
            dead_pressures: Vec::new(),
            nodal: Vec::new(),
            edge: Vec::new(),
            pressure_tangent: PressureTangent::Exact,
            error: None,
        }
    }

    fn fail(&mut self, e: BuildError) {
        self.error.get_or_insert(e);
    }

    /// The kind of the cells of `set` if `call` builds parts on it (`allowed`), else the failure
    /// recorded ([`BuildError::WrongCells`], or the mesh's error for a missing set).
    pub(super) fn part_cells(
        &mut self,
        name: &str,
        set: &str,
        call: &'static str,
        allowed: &[CellKind],
        needs: &'static str,
    ) -> Option<CellKind> {
        let kind = match self.mesh.cell_set(set) {
            Ok(s) => s.kind,
            Err(e) => {
                self.fail(e.into());
                return None;
            }
        };
        if allowed.contains(&kind) {
            return Some(kind);
        }
        self.fail(BuildError::WrongCells {
            part: name.to_string(),
            set: set.to_string(),
            kind,
            call,
            needs,
        });
        None
    }

    /// A membrane part: the triangles of `set` (spatial membrane, `Tri3`) or the segments of a
    /// meridian (axisymmetric frusta, `Axisym2`), of uniform reference `thickness`, with the
    /// membrane law `law` (any law on the membrane strain: Mooney, neo-Hookean, Hookean, a
    /// fabric, J2, Voigt, a user's own energy through `material::Membrane`).
    pub fn membrane<M>(mut self, name: &str, set: &str, law: M, thickness: F) -> Self
    where
        M: ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
        M::State: 'static,
    {
        let allowed = [CellKind::Triangle, CellKind::Segment];
        let needs = "triangles or segments";
        let Some(kind) = self.part_cells(name, set, "membrane", &allowed, needs) else {
            return self;
        };
        let mesh = self.mesh;
        let (layout, factory): (Layout, Factory<'a, F>) = match kind {
            CellKind::Triangle => (
                Layout::Spatial,
                Box::new(move |c: &Common<F>, part: &str, cells: &[usize], p: F| {
                    let mut elements = Vec::with_capacity(cells.len());
                    let mut connectivity = Vec::with_capacity(cells.len());
                    for &cell in cells {
                        let t = mesh.triangles[cell];
                        let e =
                            Tri3::new(t.map(|n| mesh.nodes[n]), thickness).map_err(|source| {
                                BuildError::Triangle {
                                    part: part.to_string(),
                                    cell,
                                    source,
                                }
                            })?;
                        elements.push(e);
                        connectivity.push(std::array::from_fn(|i| 3 * t[i / 3] + i % 3));
                    }
                    finish_with_mass(c, part, elements, connectivity, law.clone(), p)
                }),
            ),
            _ => (
                Layout::Meridian,
                Box::new(move |c: &Common<F>, part: &str, cells: &[usize], p: F| {
                    let (elements, connectivity) = frusta(mesh, part, cells, thickness)?;
                    finish_with_mass(c, part, elements, connectivity, law.clone(), p)
                }),
            ),
        };
        self.push_part(name, set, kind, layout, true, factory)
    }

    /// A part of bars on the segments of `set` (stiffeners beside triangles), each of
    /// cross-section `area`, with the axial law `law` (Hookean, say).
    pub fn bars<M>(mut self, name: &str, set: &str, law: M, area: F) -> Self
    where
        M: AxialEnergy<F> + Clone + Send + 'static,
    {
        let Some(kind) = self.part_cells(name, set, "bars", &[CellKind::Segment], "segments")
        else {
            return self;
        };
        let mesh = self.mesh;
        let factory: Factory<'a, F> =
            Box::new(move |c: &Common<F>, part: &str, cells: &[usize], p: F| {
                let mut elements = Vec::with_capacity(cells.len());
                let mut connectivity = Vec::with_capacity(cells.len());
                for &cell in cells {
                    let [a, b] = mesh.segments[cell];
                    let e = Bar2::new([mesh.nodes[a], mesh.nodes[b]], area).map_err(|source| {
                        BuildError::Bar {
                            part: part.to_string(),
                            cell,
                            source,
                        }
                    })?;
                    elements.push(e);
                    connectivity.push([3 * a, 3 * a + 1, 3 * a + 2, 3 * b, 3 * b + 1, 3 * b + 2]);
                }
                let bars = named_part(c, part, elements, connectivity, law.clone(), p)?;
                Ok(Box::new(bars))
            });
        self.push_part(name, set, kind, Layout::Spatial, false, factory)
    }

    /// A part of cubic shell-of-revolution elements (Larsen & Popov §5–6, `Shell4`) on the cubic
    /// segments of `set`, each node's normal angle and thickness and the Gauss rule from
    /// `section`, with a law on the shell's strain vector (E_ss, E_θθ, E_st) — linear elastic
    /// (Eq. 7), a Prony series (Eqs. 11–16), a user's energy. The nodes carry (u, w, α)
    /// ([`Layout::Shell`]: [`Dof::R`], [`Dof::Z`], [`Dof::Rotation`]).
    pub fn shell<M>(mut self, name: &str, set: &str, law: M, section: &ShellSection<F>) -> Self
    where
        M: ConstitutiveLaw<F, 3> + Clone + Sync + Send + 'static,
        M::State: 'static,
    {
        let needs = "cubic segments";
        let Some(kind) = self.part_cells(name, set, "shell", &[CellKind::Cubic], needs) else {
            return self;
        };
        if let Err(source) = section.check(self.mesh.nodes.len()) {
            self.fail(BuildError::Section {
                part: name.to_string(),
                source,
            });
            return self;
        }
        let mesh = self.mesh;
        let section = section.clone();
        let factory: Factory<'a, F> =
            Box::new(move |c: &Common<F>, part: &str, cells: &[usize], p: F| {
                let elements =
                    shell_elements(mesh, &section, cells).map_err(|(cell, source)| {
                        BuildError::Shell {
                            part: part.to_string(),
                            cell,
                            source,
                        }
                    })?;
                let connectivity = cells
                    .iter()
                    .map(|&cell| {
                        let nodes = mesh.cubics[cell];
                        std::array::from_fn(|d| 3 * nodes[d / 3] + d % 3)
                    })
                    .collect();
                finish_with_mass(c, part, elements, connectivity, law.clone(), p)
            });
        self.push_part(name, set, kind, Layout::Shell, true, factory)
    }

    fn push_part(
        mut self,
        name: &str,
        set: &str,
        kind: CellKind,
        layout: Layout,
        pressurable: bool,
        factory: Factory<'a, F>,
    ) -> Self {
        if self.parts.iter().any(|p| p.name == name) {
            self.fail(BuildError::DuplicatePart {
                part: name.to_string(),
            });
            return self;
        }
        if let Some(first) = self.parts.first() {
            if first.layout != layout {
                let first = first.layout;
                self.fail(BuildError::Layout {
                    part: name.to_string(),
                    first,
                    got: layout,
                });
                return self;
            }
        }
        self.parts.push(PendingPart {
            name: name.to_string(),
            set: set.to_string(),
            kind,
            layout,
            pressurable,
            factory,
        });
        self
    }

    /// Hold the listed components of every node of `set` at zero.
    pub fn fix(mut self, set: &str, dofs: &[Dof]) -> Self {
        self.supports
            .push((set.to_string(), Support::Fix(dofs.to_vec())));
        self
    }

    /// Prescribe one component of every node of `set` to λ·`value`.
    pub fn prescribe(mut self, set: &str, dof: Dof, value: f64) -> Self {
        self.supports
            .push((set.to_string(), Support::Prescribe(dof, value)));
        self
    }

    /// Prescribe the component `dof` of every node of `set` to λ·ū(X), a displacement that
    /// varies with the node's reference position X (a rim pulled radially, ū = εX, say).
    /// A non-finite value at any node is [`BuildError::NonFinite`].
    pub fn prescribe_with(
        mut self,
        set: &str,
        dof: Dof,
        value: impl Fn(Vector3<f64>) -> f64 + 'a,
    ) -> Self {
        self.supports.push((
            set.to_string(),
            Support::PrescribeField(dof, Box::new(value)),
        ));
        self
    }

    /// A symmetry plane through the nodes of `set` with normal `normal`: no displacement along
    /// the normal. A normal along a coordinate axis fixes that component; an oblique normal in
    /// the x–y plane rotates the nodes' (x, y) frame (see [`Self::vertical_symmetry`]).
    pub fn symmetry_plane(mut self, set: &str, normal: [f64; 3]) -> Self {
        let [nx, ny, nz] = normal;
        let len = (nx * nx + ny * ny + nz * nz).sqrt();
        let bad = |reason| BuildError::Plane {
            set: set.to_string(),
            normal,
            reason,
        };
        if !(len.is_finite() && len > 0.0) {
            self.fail(bad("is zero or not finite"));
            return self;
        }
        let axes = [Dof::X, Dof::Y, Dof::Z];
        let nonzero: Vec<usize> = (0..3).filter(|&k| normal[k] != 0.0).collect();
        match nonzero[..] {
            [k] => self.fix(set, &[axes[k]]),
            _ if nz == 0.0 => self.vertical_symmetry(set, (-nx).atan2(ny)),
            _ => {
                self.fail(bad(
                    "is oblique out of the x–y plane (frames rotate about z only)",
                ));
                self
            }
        }
    }

    /// A symmetry plane that contains the z axis at angle `angle` (radians) from the x axis:
    /// every node of `set` gets an (x, y) frame rotated by `angle` and no displacement normal
    /// to the plane. Nodes whose x and y are both held anyway keep their plain frame.
    pub fn vertical_symmetry(mut self, set: &str, angle: f64) -> Self {
        if !angle.is_finite() {
            self.fail(BuildError::NonFinite {
                what: "symmetry plane angle",
                set: set.to_string(),
                value: angle,
            });
            return self;
        }
        self.supports.push((set.to_string(), Support::Frame(angle)));
        self
    }

    /// A follower pressure of magnitude `p` at λ = 1 on the membrane or shell cells of `set`
    /// (acting on the side of each triangle's right-handed normal; on a meridian of frusta or
    /// cubic shell segments, on its left, (−z′, r′), as it runs from start to end — for a shell
    /// its current midsurface, L&P Eq. 32). Several pressures on the same cells add.
    pub fn follower_pressure(mut self, set: &str, p: f64) -> Self {
        self.pressures.push((set.to_string(), p));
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
        self.dead_pressures.push((set.to_string(), p));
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
        self.nodal.push((set.to_string(), force));
        self
    }

    /// A traction per unit reference length at λ = 1 on the edges of an edge set, lumped half to
    /// each end of each edge (exact for linear shape functions and a uniform traction).
    pub fn edge_force(mut self, set: &str, traction: [f64; 3]) -> Self {
        self.edge.push((set.to_string(), traction));
        self
    }

    /// Which follower-pressure stiffness enters the tangent (default exact).
    pub fn pressure_tangent(mut self, mode: PressureTangent) -> Self {
        self.pressure_tangent = mode;
        self
    }

    /// The nodes a support or load names: a node set, else the nodes of a cell set.
    fn nodes_of(&self, set: &str) -> Result<Vec<usize>, BuildError> {
        if let Ok(n) = self.mesh.node_set(set) {
            return Ok(n.to_vec());
        }
        match self.mesh.cell_set(set) {
            Ok(cs) => {
                let cells = self.mesh.cells(cs.kind);
                let mut nodes: Vec<usize> = cs
                    .cells
                    .iter()
                    .flat_map(|&c| cells[c].iter().copied())
                    .collect();
                nodes.sort_unstable();
                nodes.dedup();
                Ok(nodes)
            }
            Err(_) => Err(self.mesh.node_set(set).map(|_| ()).unwrap_err().into()),
        }
    }

    /// Check everything, build every part's elements, number the dofs and analyse the tangent
    /// pattern: the owning [`Problem`].
    pub fn build(self) -> Result<Problem<F>, BuildError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        // the mesh's public fields may have been edited after its sets were named
        self.mesh.check_sets()?;
        self.mesh.check_cell_nodes()?;
        let first = self.parts.first().ok_or(BuildError::NoParts)?;
        let layout = first.layout;
        let k = layout.dofs_per_node();
        let mesh = self.mesh;
        // supports → constraints (dof, value, set) and frames
        let mut held: BTreeMap<usize, (f64, String)> = BTreeMap::new();
        let mut frame_of: BTreeMap<usize, f64> = BTreeMap::new();
        let mut hold = |node: usize, dof: Dof, value: f64, set: &str| -> Result<(), BuildError> {
            let c = layout.component(dof).ok_or(BuildError::NoSuchDof {
                what: "support",
                set: set.to_string(),
                dof,
                layout,
            })?;
            if !value.is_finite() {
                return Err(BuildError::NonFinite {
                    what: "prescribed displacement",
                    set: set.to_string(),
                    value,
                });
            }
            match held.get(&(k * node + c)) {
                Some((v, s)) if *v != value => Err(BuildError::ConflictingSupport {
                    node,
                    dof,
                    first: *v,
                    first_set: s.clone(),
                    second: value,
                    second_set: set.to_string(),
                }),
                Some(_) => Ok(()),
                None => {
                    held.insert(k * node + c, (value, set.to_string()));
                    Ok(())
                }
            }
        };
        let mut frames_wanted: Vec<(usize, f64, String)> = Vec::new();
        for (set, s) in &self.supports {
            let nodes = self.nodes_of(set)?;
            match s {
                Support::Fix(dofs) => {
                    for &n in &nodes {
                        for &d in dofs {
                            hold(n, d, 0.0, set)?;
                        }
                    }
                }
                Support::Prescribe(d, v) => {
                    for &n in &nodes {
                        hold(n, *d, *v, set)?;
                    }
                }
                Support::PrescribeField(d, v) => {
                    for &n in &nodes {
                        hold(n, *d, v(mesh.position(n)), set)?;
                    }
                }
                Support::Frame(angle) => {
                    if layout != Layout::Spatial {
                        return Err(BuildError::NoSuchDof {
                            what: "symmetry plane",
                            set: set.clone(),
                            dof: Dof::Y,
                            layout,
                        });
                    }
                    frames_wanted.extend(nodes.iter().map(|&n| (n, *angle, set.clone())));
                }
            }
        }
        // a frame on a node whose x and y are both held at zero changes nothing: plain frame
        let mut frames = Vec::new();
        for (n, angle, set) in frames_wanted {
            let zero = |d: usize| held.get(&d).is_some_and(|(v, _)| *v == 0.0);
            if zero(k * n) && zero(k * n + 1) {
                continue;
            }
            if let Some(&a) = frame_of.get(&n) {
                if a != angle {
                    return Err(BuildError::ConflictingSupport {
                        node: n,
                        dof: Dof::Y,
                        first: a,
                        first_set: "a symmetry plane".to_string(),
                        second: angle,
                        second_set: set,
                    });
                }
                continue;
            }
            if held.contains_key(&(k * n)) || held.contains_key(&(k * n + 1)) {
                // a support in x or y of a node on an oblique plane: in which frame?
                return Err(BuildError::ConflictingSupport {
                    node: n,
                    dof: Dof::X,
                    first: 0.0,
                    first_set: "a support in x or y".to_string(),
                    second: angle,
                    second_set: set,
                });
            }
            frame_of.insert(n, angle);
            held.insert(k * n + 1, (0.0, set));
            frames.push((k * n, k * n + 1, F::of(angle)));
        }
        let constraints: Vec<(usize, F)> = held.iter().map(|(&d, (v, _))| (d, F::of(*v))).collect();
        // the reference of a shell node's rotation is zero, whatever the mesh's third coordinate
        let third = |p: &Vector3<F>| {
            if layout == Layout::Shell {
                F::zero()
            } else {
                p.z
            }
        };
        let x_ref: Vec<F> = mesh
            .nodes
            .iter()
            .flat_map(|p| [p.x, p.y, third(p)].into_iter().take(k))
            .collect();
        // loads on nodes
        let mut loads: BTreeMap<usize, f64> = BTreeMap::new();
        let mut add_force = |n: usize, f: [f64; 3], set: &str| -> Result<(), BuildError> {
            for (c, &v) in f.iter().enumerate().take(k) {
                if !v.is_finite() {
                    return Err(BuildError::NonFinite {
                        what: "force",
                        set: set.to_string(),
                        value: v,
                    });
                }
                if v != 0.0 {
                    if held.contains_key(&(k * n + c)) {
                        let dof = layout.components()[c];
                        return Err(BuildError::ForceOnSupport {
                            set: set.to_string(),
                            node: n,
                            dof,
                        });
                    }
                    *loads.entry(k * n + c).or_insert(0.0) += v;
                }
            }
            Ok(())
        };
        for (set, f) in &self.nodal {
            for n in self.nodes_of(set)? {
                add_force(n, *f, set)?;
            }
        }
        for (set, t) in &self.edge {
            let edges = mesh.edge_set(set)?;
            for &[a, b] in edges {
                let len = (mesh.position(b) - mesh.position(a)).norm();
                let half = t.map(|v| 0.5 * v * len);
                add_force(a, half, set)?;
                add_force(b, half, set)?;
            }
        }
        // dead pressures: the reference follower load, at the free dofs
        for (set, p) in &self.dead_pressures {
            if !p.is_finite() {
                return Err(BuildError::NonFinite {
                    what: "dead pressure",
                    set: set.clone(),
                    value: *p,
                });
            }
            let cs = mesh.cell_set(set)?;
            let mut add = |dofs: &[usize], f: &[f64]| {
                for (&d, &v) in dofs.iter().zip(f) {
                    if !held.contains_key(&d) {
                        *loads.entry(d).or_insert(0.0) += v;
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
        // pressures: a magnitude per cell of each kind
        let mut pressure: BTreeMap<(CellKind, usize), f64> = BTreeMap::new();
        for (set, p) in &self.pressures {
            if !p.is_finite() {
                return Err(BuildError::NonFinite {
                    what: "pressure",
                    set: set.clone(),
                    value: *p,
                });
            }
            let cs = mesh.cell_set(set)?;
            let owners: Vec<&PendingPart<F>> =
                self.parts.iter().filter(|pp| pp.kind == cs.kind).collect();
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
                *pressure.entry((cs.kind, c)).or_insert(0.0) += p;
            }
        }
        let common = Common {
            x_ref,
            constraints,
            frames,
            pressure_tangent: self.pressure_tangent,
        };
        let mut built: Vec<Box<dyn Part<F>>> = Vec::new();
        let mut covered: BTreeMap<(CellKind, usize), bool> = BTreeMap::new();
        for pp in self.parts {
            let cells = mesh.cell_set(&pp.set)?.cells.clone();
            // group the part's cells by pressure, keeping their order within each group
            let mut groups: Vec<(f64, Vec<usize>)> = Vec::new();
            for &c in &cells {
                covered.insert((pp.kind, c), pp.pressurable);
                let p = if pp.pressurable {
                    pressure.get(&(pp.kind, c)).copied().unwrap_or(0.0)
                } else {
                    0.0
                };
                match groups.iter_mut().find(|(q, _)| *q == p) {
                    Some((_, g)) => g.push(c),
                    None => groups.push((p, vec![c])),
                }
            }
            let several = groups.len() > 1;
            for (p, cells) in groups {
                let name = if several {
                    format!("{} (p = {p})", pp.name)
                } else {
                    pp.name.clone()
                };
                built.push((pp.factory)(&common, &name, &cells, F::of(p))?);
            }
        }
        for (set, _) in &self.pressures {
            let cs = mesh.cell_set(set)?;
            if cs
                .cells
                .iter()
                .any(|&c| covered.get(&(cs.kind, c)) != Some(&true))
            {
                return Err(BuildError::Pressure {
                    set: set.clone(),
                    reason: "names cells that belong to no membrane part",
                });
            }
        }
        let n_dofs = common.x_ref.len();
        let inner = if built.len() == 1 && loads.is_empty() {
            Inner::One(built.pop().expect("one part"))
        } else {
            let mut b = Parts::builder();
            for part in built {
                b = b.boxed(part);
            }
            let nodal: Vec<(usize, F)> = loads.iter().map(|(&d, &v)| (d, F::of(v))).collect();
            Inner::Many(Box::new(b.nodal_loads(nodal).build()?))
        };
        Ok(Problem::new(
            inner,
            layout,
            mesh,
            common.x_ref,
            common.frames,
            n_dofs,
        ))
    }
}

/// The frusta of the listed segments of a meridian mesh, of reference `thickness`, and their
/// (r, z) dofs; the first that cannot be built named by its cell.
pub(super) fn frusta<F: Float>(
    mesh: &Mesh<F>,
    part: &str,
    cells: &[usize],
    thickness: F,
) -> Result<(Vec<Axisym2<F>>, Vec<[usize; 4]>), BuildError> {
    let mut elements = Vec::with_capacity(cells.len());
    let mut connectivity = Vec::with_capacity(cells.len());
    for &cell in cells {
        let [a, b] = mesh.segments[cell];
        let (pa, pb) = (mesh.nodes[a], mesh.nodes[b]);
        let e = Axisym2::new(SVector::<F, 4>::new(pa.x, pa.y, pb.x, pb.y), thickness).map_err(
            |source| BuildError::Frustum {
                part: part.to_string(),
                cell,
                source,
            },
        )?;
        elements.push(e);
        connectivity.push([2 * a, 2 * a + 1, 2 * b, 2 * b + 1]);
    }
    Ok((elements, connectivity))
}

/// One part's model and owning assembler (no mass: bars, a wrapped kernel).
pub(super) fn named_part<F, E, M, const N: usize>(
    c: &Common<F>,
    part: &str,
    elements: Vec<E>,
    connectivity: Vec<[usize; N]>,
    material: M,
    pressure: F,
) -> Result<NamedPart<'static, F, E, M, N>, BuildError>
where
    F: Float + 'static,
    M: Sync + Send + 'static,
    E: Element<F, M, N> + 'static,
    E::State: 'static,
{
    let model = Model {
        x_ref: c.x_ref.clone(),
        elements,
        connectivity,
        material,
        pressure,
        constraints: c.constraints.clone(),
    };
    let mut assembler = crate::assemble::Assembler::owned(model, &c.frames).map_err(|source| {
        BuildError::Assembly {
            part: part.to_string(),
            source,
        }
    })?;
    assembler.set_pressure_tangent(c.pressure_tangent);
    Ok(NamedPart {
        name: part.to_string(),
        assembler,
        mass: None,
    })
}

/// One part of elements with a consistent mass (membrane triangles, frusta, shells), boxed with
/// its mass assembler on the part's numbering and rotated frames, made when first asked for.
fn finish_with_mass<F, E, M, const N: usize>(
    c: &Common<F>,
    part: &str,
    elements: Vec<E>,
    connectivity: Vec<[usize; N]>,
    material: M,
    pressure: F,
) -> Result<Box<dyn Part<F>>, BuildError>
where
    F: Float + 'static,
    M: Sync + Send + 'static,
    E: Element<F, M, N> + ConsistentMass<F, N> + 'static,
    E::State: 'static,
{
    let mut named = named_part(c, part, elements, connectivity, material, pressure)?;
    // the mass pattern is analysed on the first call: most problems never ask for a mass
    let frames = c.frames.clone();
    let assembler = std::sync::OnceLock::new();
    named.mass = Some(Box::new(move |model, dofs, density, u_full| {
        assembler
            .get_or_init(|| MassAssembler::new(model, dofs, &frames))
            .as_ref()
            .map_err(|e| ModalError::Assembly(e.clone()))?
            .mass(model, density, u_full)
    }));
    Ok(Box::new(named))
}
