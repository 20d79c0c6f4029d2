//! Meshes of the membrane elements (meshes live beside their elements; the shell's is `crate::shell::mesh`):
//! meridians of the axisymmetric model and triangulated sectors and sheets.
//! Each builder returns reference geometry only; a scene adds material, loads and constraints.
use crate::membrane::{Axisym2, Axisym2Error, Tri3, Tri3Error};
use crate::scalar::Float;
use nalgebra::{SVector, Vector3};

/// Why a mesh of the requested size cannot be made.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// Zero cells in a direction.
    #[error("a mesh needs at least one cell in each direction, got {nx} × {ny}")]
    NoCells { nx: usize, ny: usize },
    /// A count of rings, segments or nodes per ring outside what the builder can mesh (fewer
    /// than two rings of spokes, zero segments, more segments than fit in a full turn …).
    #[error("mesh count {name} = {value} must lie in {min} ..= {max}")]
    Count {
        name: &'static str,
        value: usize,
        min: usize,
        max: usize,
    },
    /// A side length that is not positive and finite.
    #[error("mesh size {name} = {value} must be positive and finite")]
    BadSize { name: &'static str, value: f64 },
    /// The node or element count overflows.
    #[error("{nx} × {ny} cells overflow the node and element counts")]
    Overflow { nx: usize, ny: usize },
    /// The mesh (and what is built on it, at the stated bytes per cell) would not fit in memory.
    #[error("a {nx} × {ny} mesh needs about {needed_mb} MB, only {available_mb} MB are available")]
    TooLarge {
        nx: usize,
        ny: usize,
        needed_mb: u64,
        available_mb: u64,
    },
}

/// Memory the system can still give (MemAvailable of /proc/meminfo), in bytes; `None` where the
/// system does not say.
pub fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Bytes of a [`TriMesh::rectangle`] per cell (one node, two triangles) in precision F.
fn rectangle_bytes_per_cell<F>() -> u64 {
    (std::mem::size_of::<Vector3<F>>() + 2 * std::mem::size_of::<[usize; 3]>()) as u64
}

/// Check a rectangle request before anything is allocated: at least one cell each way, finite
/// positive sides, counts that do not overflow, and `bytes_per_cell` × cells within the memory
/// the system has available (where it says).
pub fn check_rectangle(
    lx: f64,
    ly: f64,
    nx: usize,
    ny: usize,
    bytes_per_cell: u64,
) -> Result<(), MeshError> {
    for (name, value) in [("lx", lx), ("ly", ly)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(MeshError::BadSize { name, value });
        }
    }
    if nx == 0 || ny == 0 {
        return Err(MeshError::NoCells { nx, ny });
    }
    let nodes = (nx.checked_add(1))
        .zip(ny.checked_add(1))
        .and_then(|(a, b)| a.checked_mul(b));
    let cells = nx.checked_mul(ny).and_then(|c| c.checked_mul(2));
    let dofs = nodes.and_then(|n| n.checked_mul(3));
    let (Some(_), Some(cells), Some(_)) = (nodes, cells, dofs) else {
        return Err(MeshError::Overflow { nx, ny });
    };
    let needed = (cells as u128 / 2) * bytes_per_cell as u128;
    if let Some(available) = available_memory() {
        if needed > available as u128 {
            return Err(MeshError::TooLarge {
                nx,
                ny,
                needed_mb: u64::try_from(needed >> 20).unwrap_or(u64::MAX),
                available_mb: available >> 20,
            });
        }
    }
    Ok(())
}

/// Largest ring (or per-ring) count of the polar meshes: far more than any scene needs, small
/// enough that node counts cannot overflow.
pub(crate) const MAX_RINGS: usize = 1 << 16;

pub(crate) fn positive_size(name: &'static str, value: f64) -> Result<(), MeshError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MeshError::BadSize { name, value })
    }
}

pub(crate) fn count(
    name: &'static str,
    value: usize,
    min: usize,
    max: usize,
) -> Result<(), MeshError> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(MeshError::Count {
            name,
            value,
            min,
            max,
        })
    }
}

/// A meridian of `n` frusta through the points `(R, Z)` (n + 1 of them); dofs (r, z) per node.
pub struct Meridian<F: Float> {
    /// Reference (R, Z) of each node.
    pub points: Vec<(F, F)>,
    /// The frusta.
    pub elements: Vec<Axisym2<F>>,
    /// Global dofs per frustum: (r_a, z_a, r_b, z_b).
    pub connectivity: Vec<[usize; 4]>,
}

impl<F: Float> Meridian<F> {
    /// Frusta joining consecutive points: at least two points ([`Axisym2Error::Meridian`]), a
    /// positive finite thickness ([`Axisym2Error::Thickness`]), no degenerate frustum.
    pub fn new(points: Vec<(F, F)>, thickness: F) -> Result<Self, Axisym2Error> {
        if points.len() < 2 {
            return Err(Axisym2Error::Meridian {
                points: points.len(),
            });
        }
        crate::membrane::axisym2::check_thickness(thickness)?;
        let mut elements = Vec::new();
        let mut connectivity = Vec::new();
        for i in 0..points.len() - 1 {
            let (a, b) = (points[i], points[i + 1]);
            elements.push(Axisym2::new(
                SVector::<F, 4>::new(a.0, a.1, b.0, b.1),
                thickness,
            )?);
            connectivity.push([2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3]);
        }
        Ok(Self {
            points,
            elements,
            connectivity,
        })
    }

    /// Reference positions of all dofs.
    pub fn x_ref(&self) -> Vec<F> {
        self.points.iter().flat_map(|p| [p.0, p.1]).collect()
    }
}

/// A flat triangulated patch in 3-D (z = 0 in the reference state); dofs (x, y, z) per node.
pub struct TriMesh<F: Float> {
    /// Reference node positions.
    pub nodes: Vec<Vector3<F>>,
    /// Node triples, counter-clockwise seen from +z.
    pub triangles: Vec<[usize; 3]>,
}

impl<F: Float> TriMesh<F> {
    /// Element geometries and dof connectivity; a failing triangle is named by its index (a
    /// thickness that is not positive and finite, a node index out of range, a degenerate
    /// triangle).
    pub fn elements(
        &self,
        thickness: F,
    ) -> Result<(Vec<Tri3<F>>, Vec<[usize; 9]>), (usize, Tri3Error)> {
        let mut els = Vec::with_capacity(self.triangles.len());
        let mut conn = Vec::with_capacity(self.triangles.len());
        let nodes = self.nodes.len();
        for (e, t) in self.triangles.iter().enumerate() {
            if let Some(&node) = t.iter().find(|&&n| n >= nodes) {
                return Err((e, Tri3Error::Node { node, nodes }));
            }
            els.push(
                Tri3::new(
                    [self.nodes[t[0]], self.nodes[t[1]], self.nodes[t[2]]],
                    thickness,
                )
                .map_err(|err| (e, err))?,
            );
            conn.push(std::array::from_fn(|i| 3 * t[i / 3] + i % 3));
        }
        Ok((els, conn))
    }

    /// Reference positions of all dofs.
    pub fn x_ref(&self) -> Vec<F> {
        self.nodes.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
    }

    /// The same as [`Self::rectangle`] (which checks its request too); kept for callers written
    /// when only this form was checked.
    pub fn try_rectangle(lx: F, ly: F, nx: usize, ny: usize) -> Result<Self, MeshError> {
        Self::rectangle(lx, ly, nx, ny)
    }

    /// A circular sector of radius `a` and opening angle `angle` (radians) between the x-axis and
    /// the ray at `angle`: `rings` rings of nodes, ring k with k·m + 1 nodes (m = nodes per ring
    /// step, ≥ 1), the pole at the origin. Triangles: m·k² per ring band… m(2k − 1) in band k.
    ///
    /// Errors: `a` not positive and finite, `angle` not in (0, 2π] ([`MeshError::BadSize`]);
    /// no rings or m = 0 ([`MeshError::Count`]).
    pub fn sector(a: F, angle: F, rings: usize, m: usize) -> Result<Self, MeshError> {
        positive_size("a", a.as_f64())?;
        positive_size("angle", angle.as_f64())?;
        if angle.as_f64() > 2.0 * std::f64::consts::PI * (1.0 + 1e-12) {
            return Err(MeshError::BadSize {
                name: "angle (at most 2π)",
                value: angle.as_f64(),
            });
        }
        count("rings", rings, 1, MAX_RINGS)?;
        count("m", m, 1, MAX_RINGS)?;
        // 1 + Σ_k (k m + 1) nodes, about twice as many triangles
        let (r, mm) = (rings as u128, m as u128);
        let nodes = 1 + r + mm * r * (r + 1) / 2;
        let needed = nodes * rectangle_bytes_per_cell::<F>() as u128;
        if let Some(available) = available_memory() {
            if needed > available as u128 {
                return Err(MeshError::TooLarge {
                    nx: rings,
                    ny: m,
                    needed_mb: u64::try_from(needed >> 20).unwrap_or(u64::MAX),
                    available_mb: available >> 20,
                });
            }
        }
        let mut nodes = vec![Vector3::zeros()];
        let mut start = vec![0usize];
        for k in 1..=rings {
            start.push(nodes.len());
            let rk = a * F::of(k as f64 / rings as f64);
            let nk = k * m;
            for j in 0..=nk {
                let th = angle * F::of(j as f64 / nk as f64);
                nodes.push(Vector3::new(rk * th.cos(), rk * th.sin(), F::zero()));
            }
        }
        let mut triangles = Vec::new();
        for k in 1..=rings {
            // band between ring k-1 (n_in = (k-1)m + 1 nodes, or 1 at the pole) and ring k
            let (si, so) = (start[k - 1], start[k]);
            let n_in = if k == 1 { 1 } else { (k - 1) * m + 1 };
            let n_out = k * m + 1;
            let (mut i, mut o) = (0usize, 0usize);
            // walk both rings by angle, always advancing the one whose next node is behind
            while i + 1 < n_in || o + 1 < n_out {
                let ang_i = if i + 1 < n_in {
                    (i + 1) as f64 / (n_in - 1) as f64
                } else {
                    f64::INFINITY
                };
                let ang_o = if o + 1 < n_out {
                    (o + 1) as f64 / (n_out - 1) as f64
                } else {
                    f64::INFINITY
                };
                if ang_o <= ang_i {
                    triangles.push([si + i, so + o, so + o + 1]);
                    o += 1;
                } else {
                    triangles.push([si + i, so + o, si + i + 1]);
                    i += 1;
                }
            }
        }
        Ok(Self { nodes, triangles })
    }

    /// A rectangle [0, lx] × [0, ly] with nx × ny cells, each cut into 2 triangles along
    /// alternating diagonals (a "union-jack"-free criss-cross that keeps the mesh symmetric).
    ///
    /// The request is checked before anything is allocated (see [`check_rectangle`]): zero
    /// cells, non-finite or non-positive sides and a mesh that would not fit in memory are
    /// errors.
    pub fn rectangle(lx: F, ly: F, nx: usize, ny: usize) -> Result<Self, MeshError> {
        check_rectangle(
            lx.as_f64(),
            ly.as_f64(),
            nx,
            ny,
            rectangle_bytes_per_cell::<F>(),
        )?;
        let mut nodes = Vec::new();
        for j in 0..=ny {
            for i in 0..=nx {
                nodes.push(Vector3::new(
                    lx * F::of(i as f64 / nx as f64),
                    ly * F::of(j as f64 / ny as f64),
                    F::zero(),
                ));
            }
        }
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let mut triangles = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if (i + j) % 2 == 0 {
                    triangles.push([a, b, c]);
                    triangles.push([a, c, d]);
                } else {
                    triangles.push([a, b, d]);
                    triangles.push([b, c, d]);
                }
            }
        }
        Ok(Self { nodes, triangles })
    }

    /// Oden & Kubitza's §6.5 network: `segments` 30° segments from the x-axis, `rings` equally
    /// spaced nodes along each radial spoke (the pole besides), and one extra node mid-arc on the
    /// rim of each segment. Each segment has 1 + 2(rings − 2) + 3 = 2·rings triangles (8 for the
    /// paper's four nodes per spoke, 96 in the whole disk).
    ///
    /// Errors: `a` not positive and finite ([`MeshError::BadSize`]); segments outside 1 ..= 12
    /// (a full turn) or fewer than two rings ([`MeshError::Count`]).
    pub fn spokes(a: F, segments: usize, rings: usize) -> Result<Self, MeshError> {
        positive_size("a", a.as_f64())?;
        count("segments", segments, 1, 12)?;
        count("rings", rings, 2, MAX_RINGS)?;
        let step = std::f64::consts::PI / 6.0;
        let mut nodes = vec![Vector3::zeros()];
        let at =
            |r: f64, th: f64| Vector3::new(F::of(r * th.cos()), F::of(r * th.sin()), F::zero());
        let af = a.as_f64();
        // spoke j, ring k (1..=rings) → node index
        let id = |j: usize, k: usize| 1 + j * rings + (k - 1);
        for j in 0..=segments {
            for k in 1..=rings {
                nodes.push(at(af * k as f64 / rings as f64, step * j as f64));
            }
        }
        let mut triangles = Vec::new();
        for j in 0..segments {
            triangles.push([0, id(j, 1), id(j + 1, 1)]);
            for k in 1..rings - 1 {
                triangles.push([id(j, k), id(j, k + 1), id(j + 1, k + 1)]);
                triangles.push([id(j, k), id(j + 1, k + 1), id(j + 1, k)]);
            }
            let mid = nodes.len();
            nodes.push(at(af, step * (j as f64 + 0.5)));
            let k = rings - 1;
            triangles.push([id(j, k), id(j, k + 1), mid]);
            triangles.push([id(j, k), mid, id(j + 1, k)]);
            triangles.push([id(j + 1, k), mid, id(j + 1, k + 1)]);
        }
        Ok(Self { nodes, triangles })
    }
}
