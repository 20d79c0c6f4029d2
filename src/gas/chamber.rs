//! Chambers of gas over a problem's surfaces, and the sealed problem: the structure and its gas
//! pressures solved together (the pressure of each chamber one more unknown, a bordered system).
//!
//! With p the gauge pressure of a chamber (absolute p + p_a) and V(x) its volume:
//! - R_u = f_int(u) − λ f_ext − p g(x), g = ∂V/∂x (the follower load at unit pressure);
//! - R_π = −s (V(x) − V_gas(p + p_a, n)), the gas law as an equation, with p = s π: π is the
//!   unknown, s = 1/L with L = max(V₀^{1/3}, a tenth of the surface's extent) (V₀ the chamber's
//!   reference volume, zero for a flat surface on its base) puts π in the units of a
//!   length times a pressure and R_π in those of a force over the structure's size.
//!
//! The Jacobian is symmetric wherever the structure's is ([K − pH, −s g; −s gᵀ, s² ∂V_gas/∂p],
//! H = ∂²V/∂x²), and sparse: one bordering row and column per chamber. Eliminating π gives the
//! tangent of the structure with its gas, K − pH + (κ p_abs/V) g gᵀ (κ = −V/(p_abs ∂V_gas/∂p):
//! 1 isothermal, γ adiabatic): a dense rank-one term that is never formed. Its inertia is the
//! bordered matrix's less one negative eigenvalue per chamber (∂V_gas/∂p < 0; Haynsworth), so the
//! path solvers' inertia counts, limit points and bifurcations hold unchanged.
//!
//! The amount n (a free-air volume) is pumped in with the load factor, n(λ) = λ n₁, so a path in
//! λ is a path in the amount (q_π = s ∂V_gas/∂n · n₁); a sealed chamber holds n₁ at every λ.
use super::law::{GasError, GasLaw};
use super::pattern::{cell_dofs, Cells, LayoutCache, PARALLEL_CELLS};
use super::volume::{frustum_volume, triangle_volume};
use crate::model::problem::Surface;
use crate::model::{Layout, Problem, ProblemError};
use crate::parts::PartsError;
use crate::scalar::Float;
use crate::solve::Equilibrium;
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::{SVector, Vector3};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Why a chamber cannot be posed or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChamberError {
    /// The chamber's cell set does not exist or bounds no volume.
    #[error("chamber `{chamber}`: {source}")]
    Surface {
        chamber: String,
        source: ProblemError,
    },
    /// A bad constant of the gas.
    #[error("chamber `{chamber}`: {source}")]
    Gas { chamber: String, source: GasError },
    /// The surface has a boundary that no support holds fixed (nor on a symmetry plane through
    /// the origin), so it encloses no definite volume.
    #[error("chamber `{chamber}`: the surface is open at node {node}, which is neither held fixed nor held on a coordinate plane through the origin (an open chamber is closed by the plane of its fixed boundary, by symmetry planes through the origin, or by the axis)")]
    Open { chamber: String, node: usize },
    /// The fixed boundary of an open surface is not plane, so no flat base closes it.
    #[error("chamber `{chamber}`: its fixed boundary is {distance} out of plane (size {size})")]
    NotPlane {
        chamber: String,
        distance: f64,
        size: f64,
    },
    /// A meridian whose segments branch (two start or end at one node) or do not form chains.
    #[error("chamber `{chamber}`: its segments are not chains from start to end (node {node})")]
    Chain { chamber: String, node: usize },
    /// The enclosed volume is not positive: the surface's normal points inwards (see
    /// `Mesh::orient`, or reverse the meridian).
    #[error("chamber `{chamber}`: enclosed volume {volume} is not positive (normals point in)")]
    Volume { chamber: String, volume: f64 },
    /// Node dofs in rotated frames (an oblique symmetry plane) on the chamber's surface.
    #[error("chamber `{chamber}`: rotated nodal frames on its surface are not supported")]
    Frames { chamber: String },
    /// The gas pressure fell to or below absolute zero in an iteration.
    #[error("chamber `{chamber}`: absolute pressure {pressure} is not positive")]
    Vacuum { chamber: String, pressure: f64 },
    /// The state has the wrong number of unknowns.
    #[error("a state of {got} unknowns given to a sealed problem of {expected}")]
    Unknowns { expected: usize, got: usize },
    /// The structure's evaluation failed.
    #[error(transparent)]
    Parts(#[from] PartsError),
    /// The model under the chambers could not be built.
    #[error(transparent)]
    Build(#[from] crate::model::BuildError),
    /// The structure's mass or a modal solve failed.
    #[error(transparent)]
    Problem(#[from] ProblemError),
}

/// A chamber as posed: a cell set of the problem, a gas law and an amount (free-air volume).
#[derive(Clone)]
pub struct Chamber {
    pub(super) name: String,
    set: String,
    pub(super) law: Arc<dyn GasLaw>,
    pub(super) amount: f64,
    pub(super) sealed: bool,
}

impl Chamber {
    /// A chamber of the cells of `set` (triangles, or frusta of a meridian), the normals on the
    /// gas's side (the side a follower pressure pushes), holding `amount` free-air volume of a gas
    /// of `law` at λ = 1, pumped in with the load factor. A non-positive amount is an error.
    pub fn new(
        name: &str,
        set: &str,
        law: impl GasLaw + 'static,
        amount: f64,
    ) -> Result<Self, ChamberError> {
        if !(amount.is_finite() && amount > 0.0) {
            return Err(ChamberError::Gas {
                chamber: name.to_string(),
                source: GasError::NotPositive {
                    what: "gas amount",
                    value: amount,
                },
            });
        }
        Ok(Self {
            name: name.to_string(),
            set: set.to_string(),
            law: Arc::new(law),
            amount,
            sealed: false,
        })
    }

    /// A chamber holding a mass `mass` of an ideal gas of specific gas constant `gas_constant`
    /// at temperature `temperature` (p V = m R T): its free-air volume m R T / p_a at the law's
    /// ambient pressure p_a (consistent units: kg·s²/cm, kg·cm/(kg·s²/cm·K) … as the model's).
    /// Non-positive or non-finite constants are errors.
    pub fn of_mass(
        name: &str,
        set: &str,
        law: impl GasLaw + 'static,
        mass: f64,
        gas_constant: f64,
        temperature: f64,
    ) -> Result<Self, ChamberError> {
        for (what, value) in [
            ("gas mass", mass),
            ("gas constant", gas_constant),
            ("temperature", temperature),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ChamberError::Gas {
                    chamber: name.to_string(),
                    source: GasError::NotPositive { what, value },
                });
            }
        }
        let amount = mass * gas_constant * temperature / law.ambient();
        Self::new(name, set, law, amount)
    }

    /// The free-air volume of the gas at λ = 1.
    pub fn amount(&self) -> f64 {
        self.amount
    }

    /// The amount held at every load factor (a sealed chamber while another load ramps).
    pub fn sealed(mut self) -> Self {
        self.sealed = true;
        self
    }

    /// The chamber's name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// A chamber resolved on the problem's dofs.
pub(super) struct Resolved<F: Float> {
    pub(super) chamber: Chamber,
    /// Triangles (9 dofs) or frusta (4 dofs), as global dofs.
    pub(super) cells: Cells,
    /// The constant volume of the closure (a base plate on the fixed boundary, the axis).
    closure: F,
    /// p = s π.
    pub(super) scale: F,
}

/// A problem with chambers of gas: the unknowns are the problem's, then one gauge pressure per
/// chamber (scaled: p = s π, see the module doc).
pub struct Sealed<F: Float> {
    pub(super) problem: Problem<F>,
    pub(super) chambers: Vec<Resolved<F>>,
    pub(super) metric: Option<crate::solve::Tangent<F>>,
    /// Where the bordered tangent's entries go, for the structure's pattern last seen.
    pub(super) layout: LayoutCache,
    /// Whether the one chamber's load and load stiffness are the structure's element loop's
    /// (a large chamber, a structure of one part whose elements are the chamber's cells): one
    /// pass over the cells, written straight into the bordered tangent. Otherwise a pass over
    /// the chamber's cells adds them to a copy of the structure's tangent.
    pub(super) carried: bool,
}

/// Whether global dof `d` is held at zero displacement at every λ.
fn held_at_zero<F: Float>(problem: &Problem<F>, d: usize) -> bool {
    let dofs = problem.dofs();
    dofs.equation[d].is_none()
        && dofs.fixed.iter().all(|&(e, v)| e != d || v == 0.0)
        && dofs.held.iter().all(|&(e, _)| e != d)
}

/// Whether every component of `node` is held at zero.
fn held_fixed<F: Float>(problem: &Problem<F>, node: usize) -> bool {
    let k = problem.layout().dofs_per_node();
    (0..k).all(|c| held_at_zero(problem, k * node + c))
}

/// Whether `node` lies on a coordinate plane through the origin (x_c = 0) and stays there (its
/// component c held at zero): a closing face on such a plane adds nothing to (1/3)∮ x·n dA.
fn on_origin_plane<F: Float>(problem: &Problem<F>, node: usize, x: &[F], size: f64) -> bool {
    let k = problem.layout().dofs_per_node();
    let coordinates = if problem.layout() == Layout::Meridian {
        2
    } else {
        3
    };
    (0..coordinates).any(|c| {
        x[k * node + c].as_f64().abs() <= 1e-12 * size && held_at_zero(problem, k * node + c)
    })
}

impl<F: Float> Sealed<F> {
    /// Seal `chambers` in `problem`: each surface checked closed (or open on a fixed plane
    /// boundary, or on the axis), its reference volume positive.
    pub fn new(problem: Problem<F>, chambers: Vec<Chamber>) -> Result<Self, ChamberError> {
        let x_ref = problem.positions(&vec![F::zero(); problem.n()], F::zero());
        let mut resolved = Vec::new();
        for chamber in chambers {
            let name = chamber.name.clone();
            let surface =
                problem
                    .surface(&chamber.set)
                    .map_err(|source| ChamberError::Surface {
                        chamber: name.clone(),
                        source,
                    })?;
            let k = problem.layout().dofs_per_node();
            let (cells, closure) = match (surface, problem.layout()) {
                (Surface::Triangles(t), Layout::Spatial) => {
                    let closure = triangle_closure(&problem, &name, t, &x_ref)?;
                    let cells = t
                        .iter()
                        .map(|t| std::array::from_fn(|i| 3 * t[i / 3] + i % 3))
                        .collect();
                    (Cells::Triangles(cells), closure)
                }
                (Surface::Segments(s), Layout::Meridian) => {
                    let closure = meridian_closure(&problem, &name, s, &x_ref)?;
                    let cells = s
                        .iter()
                        .map(|&[a, b]| [k * a, k * a + 1, k * b, k * b + 1])
                        .collect();
                    (Cells::Frusta(cells), closure)
                }
                _ => {
                    return Err(ChamberError::Surface {
                        chamber: name,
                        source: ProblemError::Volume {
                            set: chamber.set.clone(),
                            reason: "a chamber needs triangles in space or segments of a meridian",
                        },
                    })
                }
            };
            let on_surface = |d: usize| match &cells {
                Cells::Triangles(c) => c.iter().any(|t| t.contains(&d)),
                Cells::Frusta(c) => c.iter().any(|t| t.contains(&d)),
            };
            if problem
                .frames()
                .iter()
                .any(|&(a, b, _, _)| on_surface(a) || on_surface(b))
            {
                return Err(ChamberError::Frames { chamber: name });
            }
            let mut this = Resolved {
                chamber,
                cells,
                closure,
                scale: F::one(),
            };
            let v0 = this.volume(&x_ref).as_f64();
            let extent = this.extent(&x_ref);
            // a flat surface on its base (a cushion, the inflated disk) encloses nothing at
            // rest: V₀ = 0 to round-off is allowed, a negative one is not (normals in)
            if !(v0 >= -1e-12 * extent.powi(3)) {
                return Err(ChamberError::Volume {
                    chamber: name,
                    volume: v0,
                });
            }
            // the length of p = sπ: V₀^{1/3}, or a tenth of the surface's extent if larger
            this.scale = F::of(1.0 / v0.max(0.0).cbrt().max(0.1 * extent));
            resolved.push(this);
        }
        let n = problem.n();
        let m = resolved.len();
        let metric = problem.metric().map(|g| {
            let mut t = Vec::new();
            for j in 0..n {
                let g = g.as_ref();
                let (rows, vals) = (g.row_idx_of_col_raw(j), g.val_of_col(j));
                for (&i, &v) in rows.iter().zip(vals) {
                    t.push(Triplet::new(i, j, v));
                }
            }
            SparseColMat::try_new_from_triplets(n + m, n + m, &t)
                .expect("indices in range")
                .into()
        });
        let carried = match resolved.as_slice() {
            [one] if one.cells.len() >= PARALLEL_CELLS => {
                problem.carries_chamber(&cell_dofs(&one.cells).collect::<Vec<_>>())
            }
            _ => false,
        };
        Ok(Self {
            carried,
            problem,
            chambers: resolved,
            metric,
            layout: Default::default(),
        })
    }

    /// The structure.
    pub fn problem(&self) -> &Problem<F> {
        &self.problem
    }

    /// The structure's unknowns of a sealed state.
    pub fn displacements<'u>(&self, u: &'u [F]) -> &'u [F] {
        &u[..self.problem.n()]
    }

    /// The gauge pressure of chamber `k` in a sealed state.
    pub fn pressure(&self, k: usize, u: &[F]) -> F {
        self.chambers[k].scale * u[self.problem.n() + k]
    }

    /// The volume of chamber `k` in a sealed state at load factor λ.
    pub fn volume(&self, k: usize, u: &[F], lambda: F) -> F {
        let x = self.problem.positions(self.displacements(u), lambda);
        self.chambers[k].volume(&x)
    }

    /// Seal the gas of a structure inflated under a held pressure: each chamber's amount set so
    /// that at the structural state (u, λ) its gas at gauge pressure `pressures[k]` fills its
    /// volume, and held at every λ from then on ([`Chamber::sealed`]). Returns the sealed state
    /// (u, then each chamber's unknown). The amount is found by Newton on V_gas(p, n) = V from
    /// the ideal-gas guess n = (p + p_a)V/p_a (exact for the isothermal law).
    pub fn seal_at(
        &mut self,
        u: &[F],
        lambda: F,
        pressures: &[f64],
    ) -> Result<Vec<F>, ChamberError> {
        let n = self.problem.n();
        if u.len() != n || pressures.len() != self.chambers.len() {
            return Err(ChamberError::Unknowns {
                expected: n + self.chambers.len(),
                got: u.len() + pressures.len(),
            });
        }
        let x = self.problem.positions(u, lambda);
        let mut state = u.to_vec();
        for (c, &p) in self.chambers.iter_mut().zip(pressures) {
            let law = &c.chamber.law;
            let p_abs = p + law.ambient();
            let name = &c.chamber.name;
            if !(p_abs > 0.0 && p_abs.is_finite()) {
                return Err(ChamberError::Vacuum {
                    chamber: name.clone(),
                    pressure: p_abs,
                });
            }
            let volume = c.volume(&x).as_f64();
            if !(volume > 0.0) {
                return Err(ChamberError::Volume {
                    chamber: name.clone(),
                    volume,
                });
            }
            let mut amount = p_abs * volume / law.ambient();
            for _ in 0..50 {
                let (v, _, dv_dn) = law.volume(p_abs, amount);
                let step = (v - volume) / dv_dn;
                amount -= step;
                if step.abs() <= 1e-14 * amount.abs() {
                    break;
                }
            }
            if !(amount.is_finite() && amount > 0.0) {
                return Err(ChamberError::Gas {
                    chamber: name.clone(),
                    source: GasError::NotPositive {
                        what: "gas amount",
                        value: amount,
                    },
                });
            }
            c.chamber.amount = amount;
            c.chamber.sealed = true;
            state.push(F::of(p) / c.scale);
        }
        Ok(state)
    }

    /// The start of a path: the structure at rest (u = 0) with each chamber's gauge pressure
    /// such that its gas at λ (times its amount, or all of it when sealed) fills the reference
    /// volume.
    pub fn rest_state(&self, lambda: f64) -> Vec<F> {
        let n = self.problem.n();
        let x = self.problem.positions(&vec![F::zero(); n], F::of(lambda));
        let mut u = vec![F::zero(); n + self.chambers.len()];
        for (k, c) in self.chambers.iter().enumerate() {
            let law = &c.chamber.law;
            let amount = c.amount(lambda);
            let p = law.pressure(c.volume(&x).as_f64(), amount) - law.ambient();
            u[n + k] = F::of(p) / c.scale;
        }
        u
    }
}

impl<F: Float> Resolved<F> {
    pub(super) fn amount(&self, lambda: f64) -> f64 {
        if self.chamber.sealed {
            self.chamber.amount
        } else {
            self.chamber.amount * lambda
        }
    }

    /// The largest coordinate range of the surface's nodes.
    fn extent(&self, x: &[F]) -> f64 {
        let (dim, dofs): (usize, Vec<usize>) = match &self.cells {
            Cells::Triangles(c) => (3, c.iter().flatten().copied().collect()),
            Cells::Frusta(c) => (2, c.iter().flatten().copied().collect()),
        };
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for (i, &d) in dofs.iter().enumerate() {
            let c = i % dim;
            lo[c] = lo[c].min(x[d].as_f64());
            hi[c] = hi[c].max(x[d].as_f64());
        }
        (0..dim).map(|c| hi[c] - lo[c]).fold(0.0, f64::max)
    }

    /// The volume of the plane or axis that closes an open surface (0 for a closed one).
    pub(super) fn closure(&self) -> F {
        self.closure
    }

    pub(super) fn volume(&self, x: &[F]) -> F {
        let mut v = self.closure;
        match &self.cells {
            Cells::Triangles(c) => {
                for t in c {
                    v += triangle_volume::<F, F>(&SVector::from_fn(|i, _| x[t[i]]));
                }
            }
            Cells::Frusta(c) => {
                for s in c {
                    v += frustum_volume::<F, F>(&SVector::from_fn(|i, _| x[s[i]]));
                }
            }
        }
        v
    }
}

/// The boundary edges of a triangle surface, as they run in their triangles.
fn boundary(t: &[[usize; 3]]) -> Vec<[usize; 2]> {
    let mut uses: BTreeMap<[usize; 2], Vec<[usize; 2]>> = BTreeMap::new();
    for tri in t {
        for e in 0..3 {
            let (a, b) = (tri[e], tri[(e + 1) % 3]);
            uses.entry([a.min(b), a.max(b)]).or_default().push([a, b]);
        }
    }
    uses.into_values()
        .filter(|u| u.len() == 1)
        .map(|u| u[0])
        .collect()
}

/// The volume of the flat base that closes an open triangle surface on its fixed boundary: a fan
/// of triangles from the boundary's centroid, run against the boundary's sense.
fn triangle_closure<F: Float>(
    problem: &Problem<F>,
    name: &str,
    t: &[[usize; 3]],
    x: &[F],
) -> Result<F, ChamberError> {
    let edges = boundary(t);
    if edges.is_empty() {
        return Ok(F::zero());
    }
    let at = |n: usize| Vector3::new(x[3 * n], x[3 * n + 1], x[3 * n + 2]).map(|v| v.as_f64());
    let extent = t
        .iter()
        .flatten()
        .map(|&n| at(n).amax())
        .fold(0.0, f64::max);
    // closed by symmetry planes through the origin: nothing to add
    if edges.iter().all(|&[a, b]| {
        on_origin_plane(problem, a, x, extent) && on_origin_plane(problem, b, x, extent)
    }) {
        return Ok(F::zero());
    }
    for &[a, b] in &edges {
        for n in [a, b] {
            if !held_fixed(problem, n) {
                return Err(ChamberError::Open {
                    chamber: name.to_string(),
                    node: n,
                });
            }
        }
    }
    let c = edges.iter().map(|&[a, _]| at(a)).sum::<Vector3<f64>>() / edges.len() as f64;
    // Newell's normal of the boundary polygon, and the distance of every node from its plane
    let normal: Vector3<f64> = edges
        .iter()
        .map(|&[a, b]| (at(a) - c).cross(&(at(b) - c)))
        .sum();
    let size = edges
        .iter()
        .map(|&[a, _]| (at(a) - c).norm())
        .fold(0.0, f64::max);
    if normal.norm() > 0.0 {
        let n = normal.normalize();
        let distance = edges
            .iter()
            .map(|&[a, _]| n.dot(&(at(a) - c)).abs())
            .fold(0.0, f64::max);
        if distance > 1e-9 * size {
            return Err(ChamberError::NotPlane {
                chamber: name.to_string(),
                distance,
                size,
            });
        }
    }
    let cf = c.map(F::of);
    let mut v = F::zero();
    for &[a, b] in &edges {
        let p = |n: usize| Vector3::new(x[3 * n], x[3 * n + 1], x[3 * n + 2]);
        v += cf.dot(&p(b).cross(&p(a))) / F::of(6.0);
    }
    Ok(v)
}

/// The volume of the closure of a meridian of one or several chains (several bodies of revolution
/// sharing one gas): nothing where a chain starts and ends on the axis, else the flat ends from
/// its fixed end nodes to the axis.
fn meridian_closure<F: Float>(
    problem: &Problem<F>,
    name: &str,
    s: &[[usize; 2]],
    x: &[F],
) -> Result<F, ChamberError> {
    let k = problem.layout().dofs_per_node();
    let mut starts: BTreeMap<usize, usize> = BTreeMap::new();
    let mut ends: BTreeMap<usize, usize> = BTreeMap::new();
    for &[a, b] in s {
        for (map, n) in [(&mut starts, a), (&mut ends, b)] {
            let c = map.entry(n).or_insert(0);
            *c += 1;
            if *c > 1 {
                return Err(ChamberError::Chain {
                    chamber: name.to_string(),
                    node: n,
                });
            }
        }
    }
    // each chain from a node that no segment ends at to one that no segment starts at (a
    // closed loop, a torus, needs no closure)
    let next: BTreeMap<usize, usize> = s.iter().map(|&[a, b]| (a, b)).collect();
    let mut chains = Vec::new();
    for &first in starts.keys().filter(|n| !ends.contains_key(n)) {
        let mut last = first;
        while let Some(&b) = next.get(&last) {
            last = b;
        }
        chains.push((first, last));
    }
    let unreached = ends.keys().filter(|n| !starts.contains_key(n)).count();
    if unreached != chains.len() {
        return Err(ChamberError::Chain {
            chamber: name.to_string(),
            node: chains.first().map(|c| c.0).unwrap_or(0),
        });
    }
    let size = s
        .iter()
        .flat_map(|&[a, b]| [a, b])
        .map(|n| x[k * n].as_f64().abs().max(x[k * n + 1].as_f64().abs()))
        .fold(0.0, f64::max);
    let mut v = F::zero();
    let ends = chains
        .iter()
        .flat_map(|&(first, last)| [(last, true), (first, false)]);
    for (n, to_axis) in ends {
        let (r, z) = (x[k * n], x[k * n + 1]);
        // on the axis, or on the plane z = 0 and held there: the closing disk adds nothing
        if r.as_f64().abs() <= 1e-12 * size
            || (on_origin_plane(problem, n, x, size) && z.as_f64().abs() <= 1e-12 * size)
        {
            continue;
        }
        if !held_fixed(problem, n) {
            return Err(ChamberError::Open {
                chamber: name.to_string(),
                node: n,
            });
        }
        let seg = if to_axis {
            SVector::<F, 4>::new(r, z, F::zero(), z)
        } else {
            SVector::<F, 4>::new(F::zero(), z, r, z)
        };
        v += frustum_volume::<F, F>(&seg);
    }
    Ok(v)
}
