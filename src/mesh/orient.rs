//! Consistent orientation of a triangulated surface.
//!
//! Two triangles that share an edge are consistently oriented when they traverse it in opposite
//! directions; then their right-handed normals lie on the same side of the surface, and a
//! follower pressure (Oden & Kubitza's load on the side of (x₂ − x₁) × (x₃ − x₁)) pushes the whole
//! surface the same way.
use super::{Mesh, MeshError};
use crate::scalar::Float;
use std::collections::{HashMap, VecDeque};

/// Each undirected edge → the triangles that use it, with the direction each traverses it
/// (`true` if as (min, max)).
fn edge_map(triangles: &[[usize; 3]]) -> HashMap<[usize; 2], Vec<(usize, bool)>> {
    let mut map: HashMap<[usize; 2], Vec<(usize, bool)>> = HashMap::new();
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            map.entry([a.min(b), a.max(b)])
                .or_default()
                .push((t, a < b));
        }
    }
    map
}

/// For a triangle flipped or not, does it traverse edge (min, max) forwards?
fn forward(dir: bool, flipped: bool) -> bool {
    dir != flipped
}

impl<F: Float> Mesh<F> {
    /// Check that every pair of triangles sharing an edge traverses it in opposite directions.
    /// Errors: [`MeshError::Orientation`] naming the first triangle (in index order) that
    /// disagrees with a lower-numbered neighbour, [`MeshError::NonManifold`] for an edge of more
    /// than two triangles.
    pub fn check_orientation(&self) -> Result<(), MeshError> {
        let map = edge_map(&self.triangles);
        let mut worst: Option<(usize, usize, [usize; 2])> = None;
        for (edge, users) in &map {
            if users.len() > 2 {
                return Err(MeshError::NonManifold {
                    a: edge[0],
                    b: edge[1],
                    count: users.len(),
                });
            }
            if let [(t0, d0), (t1, d1)] = users[..] {
                if d0 == d1 {
                    let (cell, neighbour) = (t0.max(t1), t0.min(t1));
                    if worst.is_none_or(|(c, n, _)| (cell, neighbour) < (c, n)) {
                        worst = Some((cell, neighbour, *edge));
                    }
                }
            }
        }
        match worst {
            None => Ok(()),
            Some((cell, neighbour, [a, b])) => Err(MeshError::Orientation {
                cell,
                neighbour,
                a,
                b,
            }),
        }
    }

    /// Make every connected surface consistently oriented: in each connected set of triangles
    /// the lowest-numbered one keeps its node order and the others follow it across shared
    /// edges (a flip swaps the last two nodes). Returns how many triangles were flipped.
    /// Errors: [`MeshError::NonManifold`]; [`MeshError::RepeatedNode`] for a triangle that
    /// names a node twice; [`MeshError::Orientation`] for a surface that cannot be oriented at
    /// all (a Möbius strip), naming a triangle where the walk met itself. On an error the
    /// triangles are as they were.
    pub fn orient(&mut self) -> Result<usize, MeshError> {
        let map = edge_map(&self.triangles);
        if let Some((edge, users)) = map.iter().find(|(_, u)| u.len() > 2) {
            return Err(MeshError::NonManifold {
                a: edge[0],
                b: edge[1],
                count: users.len(),
            });
        }
        // a triangle that repeats a node has no orientation to give (its degenerate edge is
        // traversed "backwards" whichever way it turns)
        for (cell, t) in self.triangles.iter().enumerate() {
            if let Some(k) = (1..3).find(|&k| t[..k].contains(&t[k])) {
                return Err(MeshError::RepeatedNode {
                    kind: super::CellKind::Triangle,
                    cell,
                    node: t[k],
                });
            }
        }
        let nt = self.triangles.len();
        let mut flipped: Vec<Option<bool>> = vec![None; nt];
        let mut queue = VecDeque::new();
        for seed in 0..nt {
            if flipped[seed].is_some() {
                continue;
            }
            flipped[seed] = Some(false);
            queue.push_back(seed);
            while let Some(t) = queue.pop_front() {
                let ft = flipped[t].expect("visited");
                let tri = self.triangles[t];
                for k in 0..3 {
                    let (a, b) = (tri[k], tri[(k + 1) % 3]);
                    let edge = [a.min(b), a.max(b)];
                    let dt = forward(a < b, ft);
                    for &(o, dir) in &map[&edge] {
                        if o == t {
                            continue;
                        }
                        // o must traverse the edge opposite to t
                        let need = dir == dt; // flip o if it goes the same way
                        match flipped[o] {
                            None => {
                                flipped[o] = Some(need);
                                queue.push_back(o);
                            }
                            Some(f) if forward(dir, f) == dt => {
                                return Err(MeshError::Orientation {
                                    cell: o.max(t),
                                    neighbour: o.min(t),
                                    a: edge[0],
                                    b: edge[1],
                                });
                            }
                            Some(_) => {}
                        }
                    }
                }
            }
        }
        let mut count = 0;
        for (tri, f) in self.triangles.iter_mut().zip(&flipped) {
            if *f == Some(true) {
                tri.swap(1, 2);
                count += 1;
            }
        }
        Ok(count)
    }
}
