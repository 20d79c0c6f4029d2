//! Random, partly invalid models and loads: every call returns a value or a typed error — never
//! a panic (proptest fails a case that panics), never a NaN in a returned value — and invalid
//! sizes, thicknesses, constants, Gauss rules, indices and non-finite inputs are errors while
//! valid ones are not. About a fifth of the cases are fully valid and reach the solver.
//!
//! The front door too: meshes from plain arrays (partly invalid: non-finite, duplicate and
//! unused nodes, out-of-range and repeated indices, random named sets) are validated, oriented
//! and selected from against brute-force references, and random builder calls on small valid
//! meshes (missing sets, dofs the layout lacks, conflicting supports, non-finite values, pressure
//! on bars, forces on held dofs) give the `BuildError` each fault predicts, while valid ones
//! build, evaluate and solve.
use dualfem::material::{Hookean, Mooney};
use dualfem::membrane::{Axisym2Error, Bar2Error, Tri3Error};
use dualfem::mesh::{CellKind, Mesh, MeshError, SetKind};
use dualfem::model::{BuildError, Dof, Layout, Model, ModelBuilder, Problem, XYZ};
use dualfem::shell::{LinearElastic, ShellMeridian};
use dualfem::solve::{load_control, Equilibrium, NewtonOptions, Path};
use nalgebra::Vector3;
use proptest::prelude::*;
use std::collections::{BTreeMap, BTreeSet};

/// A number that is usually in `lo..hi` and otherwise one of the values a careless caller
/// passes: zero, negative, NaN, ±∞.
fn maybe_bad(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        16 => lo..hi,
        1 => Just(0.0),
        1 => -hi..-lo,
        1 => Just(f64::NAN),
        1 => prop_oneof![Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
    ]
}

/// Positive and finite: what every size, thickness and modulus must be.
fn valid(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// A count of cells or elements: usually 1 … 3, sometimes 0.
fn cells() -> impl Strategy<Value = usize> {
    prop_oneof![6 => 1usize..4, 1 => Just(0usize)]
}

/// Up to a few extra supports: dofs mostly in range, sometimes far out of it; values possibly
/// NaN.
fn supports() -> impl Strategy<Value = Vec<(usize, f64)>> {
    let dof = prop_oneof![8 => 0usize..12, 1 => 0usize..1000];
    proptest::collection::vec((dof, maybe_bad(0.0, 0.05)), 0..3)
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Every Ok value of a path is finite; a failed path keeps finite converged steps.
fn check_path<E: std::error::Error + 'static>(
    res: Result<Path<f64>, dualfem::solve::PathError<f64, E>>,
) -> Result<(), TestCaseError> {
    let steps = match res {
        Ok(path) => path.steps,
        Err(e) => {
            // the error renders (its Display walks every field)
            let _ = e.source.to_string();
            e.converged.steps
        }
    };
    for s in &steps {
        prop_assert!(all_finite(&s.u) && s.lambda.is_finite(), "NaN in a step");
    }
    Ok(())
}

/// Evaluate, then one load-controlled step, on any assembled problem.
fn exercise<S: Equilibrium<f64>>(sys: &S, lambda: f64) -> Result<(), TestCaseError>
where
    S::Error: std::fmt::Display,
{
    let u = vec![0.0; sys.n()];
    if let Ok(ev) = sys.evaluate(&u, lambda) {
        // an Ok evaluation of finite inputs is finite
        prop_assert!(
            all_finite(&ev.residual) && all_finite(&ev.load),
            "NaN residual"
        );
        prop_assert!(all_finite(ev.tangent.val()), "NaN tangent");
    }
    let opts = NewtonOptions {
        max_iterations: 12,
        ..NewtonOptions::for_precision::<f64>()
    };
    check_path(load_control(sys, &[lambda * 0.5, lambda], &opts))
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// A membrane sheet: random sides, cells, thickness, Mooney constants, supports (indices
    /// possibly out of range, values possibly NaN), pressure and load factor; each support and
    /// the pressure ramped or held at every λ at random.
    #[test]
    fn membrane_sheet_never_panics(
        side in maybe_bad(0.5, 5.0),
        nx in cells(),
        ny in cells(),
        thickness in maybe_bad(0.01, 0.5),
        c1 in maybe_bad(0.1, 5.0),
        c2 in maybe_bad(0.0, 1.0),
        constraints in supports(),
        pressure in maybe_bad(0.001, 0.1),
        lambda in maybe_bad(0.1, 1.0),
        held in proptest::collection::vec(any::<bool>(), 4),
    ) {
        let mesh = Mesh::<f64>::rectangle(side, side, nx, ny);
        // invalid requests are errors, valid ones are not
        prop_assert_eq!(mesh.is_ok(), valid(side) && nx > 0 && ny > 0);
        let Ok(mut mesh) = mesh else { return Ok(()) };
        let material = Mooney::new(c1, c2);
        prop_assert_eq!(material.is_ok(), valid(c1) && c2.is_finite() && c2 >= 0.0);
        let Ok(material) = material else { return Ok(()) };
        // the three dofs of node 0 always held, so that a valid model has no rigid translation
        mesh.add_node_set("corner", vec![0]).unwrap();
        let ndof = 3 * mesh.nodes.len();
        let inputs_ok = pressure.is_finite()
            && constraints.iter().all(|&(d, v)| d < ndof && v.is_finite());
        // each random support on its own node set: a node out of range is the mesh's error
        let mut named = Vec::new();
        for (i, &(d, v)) in constraints.iter().enumerate() {
            let name = format!("support {i}");
            let added = mesh.add_node_set(&name, vec![d / 3]);
            prop_assert_eq!(added.is_ok(), d < ndof);
            if added.is_err() {
                prop_assert!(!inputs_ok);
                return Ok(());
            }
            named.push((name, [Dof::X, Dof::Y, Dof::Z][d % 3], v));
        }
        let mut builder = Model::builder(&mesh)
            .membrane("sheet", "all", material, thickness)
            .fix("corner", &XYZ);
        builder = if held[3] {
            builder.held(|b| b.follower_pressure("all", pressure))
        } else {
            builder.follower_pressure("all", pressure)
        };
        for ((name, dof, v), &at_every_lambda) in named.iter().zip(&held) {
            builder = if at_every_lambda {
                builder.held(|b| b.prescribe(name, *dof, *v))
            } else {
                builder.prescribe(name, *dof, *v)
            };
        }
        let asm = builder.build();
        // invalid inputs are errors, named; a conflicting pair of random supports may also be
        // refused; everything else builds
        match &asm {
            Ok(_) => prop_assert!(valid(thickness) && inputs_ok),
            Err(BuildError::Triangle { cell: 0, source: Tri3Error::Thickness { .. }, .. }) => {
                prop_assert!(!valid(thickness))
            }
            Err(BuildError::NonFinite { .. }) => prop_assert!(!inputs_ok),
            Err(BuildError::ConflictingSupport { .. } | BuildError::RampedAndHeld { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected {}", e),
        }
        let Ok(asm) = asm else { return Ok(()) };
        exercise(&asm, lambda)?;
    }

    /// A clamped shell cap: random thickness, element count, Gauss rule, elastic constants,
    /// pressure and load factor.
    #[test]
    fn shell_cap_never_panics(
        h in maybe_bad(0.5, 3.0),
        n in cells(),
        n_xi in prop_oneof![6 => 1usize..7, 1 => 0usize..36],
        n_eta in prop_oneof![6 => 1usize..7, 1 => 0usize..36],
        young in maybe_bad(1e4, 1e6),
        nu in maybe_bad(-0.5, 0.49),
        extra in supports(),
        pressure in maybe_bad(0.1, 10.0),
        lambda in maybe_bad(0.1, 1.0),
    ) {
        let cap = ShellMeridian::<f64>::spherical(31.57, h, 0.6, n, 1.0, (n_xi, n_eta));
        let rule = |k: usize| (1..=dualfem::shell::element::MAX_GAUSS_POINTS).contains(&k);
        prop_assert_eq!(cap.is_ok(), valid(h) && n > 0 && rule(n_xi) && rule(n_eta));
        let Ok(mut cap) = cap else { return Ok(()) };
        let material = LinearElastic::new(young, nu);
        prop_assert_eq!(material.is_ok(), valid(young) && nu > -1.0 && nu < 0.5);
        let Ok(material) = material else { return Ok(()) };
        // each extra support a node set of one node (possibly out of range: a typed error)
        let nodes = cap.mesh.nodes.len();
        let mut named = Vec::new();
        for (i, &(d, v)) in extra.iter().enumerate() {
            let name = format!("extra{i}");
            match cap.mesh.add_node_set(&name, vec![d / 3]) {
                Ok(()) => named.push((name, [Dof::R, Dof::Z, Dof::Rotation][d % 3], v)),
                Err(e) => {
                    prop_assert!(d / 3 >= nodes, "{e}");
                    prop_assert!(matches!(e, MeshError::SetOutOfRange { .. }), "{e}");
                    return Ok(());
                }
            }
        }
        let inputs_ok = pressure.is_finite() && extra.iter().all(|&(_, v)| v.is_finite());
        let mut b = Model::builder(&cap.mesh)
            .shell("cap", "all", material, &cap.section)
            .fix("apex", &[Dof::R, Dof::Rotation])
            .fix("edge", &[Dof::R, Dof::Z, Dof::Rotation])
            .follower_pressure("all", -pressure);
        for (name, dof, v) in &named {
            b = b.prescribe(name, *dof, *v);
        }
        let problem = b.build();
        // a random support that conflicts with the apex or edge may also be refused
        prop_assert!(inputs_ok || problem.is_err());
        let Ok(problem) = problem else { return Ok(()) };
        exercise(&problem, lambda)?;
    }
}

// ---- meshes from plain arrays ---------------------------------------------------------------

/// Node coordinates and triangles, and what they were meant to be.
#[derive(Debug, Clone)]
struct Arrays {
    nodes: Vec<[f64; 3]>,
    triangles: Vec<[usize; 3]>,
    /// A Möbius strip: valid, but no orientation exists.
    mobius: bool,
}

/// Flip each triangle whose flag is set (swap its last two nodes).
fn flip(mut triangles: Vec<[usize; 3]>, flips: &[bool]) -> Vec<[usize; 3]> {
    for (t, &f) in triangles.iter_mut().zip(flips) {
        if f {
            t.swap(1, 2);
        }
    }
    triangles
}

/// A nx × ny grid, two triangles a cell, heights jittered, some triangles flipped.
fn grid() -> impl Strategy<Value = Arrays> {
    (1usize..4, 1usize..4)
        .prop_flat_map(|(nx, ny)| {
            (
                Just((nx, ny)),
                proptest::collection::vec(-0.3..0.3f64, (nx + 1) * (ny + 1)),
                proptest::collection::vec(
                    prop_oneof![4 => Just(false), 1 => Just(true)],
                    2 * nx * ny,
                ),
            )
        })
        .prop_map(|((nx, ny), z, flips)| {
            let node = |i: usize, j: usize| j * (nx + 1) + i;
            let nodes = (0..=ny)
                .flat_map(|j| (0..=nx).map(move |i| (i, j)))
                .map(|(i, j)| [i as f64, j as f64, z[node(i, j)]])
                .collect();
            let mut triangles = Vec::new();
            for j in 0..ny {
                for i in 0..nx {
                    let (a, b, c, d) = (
                        node(i, j),
                        node(i + 1, j),
                        node(i, j + 1),
                        node(i + 1, j + 1),
                    );
                    triangles.push([a, b, d]);
                    triangles.push([a, d, c]);
                }
            }
            Arrays {
                nodes,
                triangles: flip(triangles, &flips),
                mobius: false,
            }
        })
}

/// The octahedron: a closed surface, faces outward, some flipped.
fn octahedron() -> impl Strategy<Value = Arrays> {
    proptest::collection::vec(any::<bool>(), 8).prop_map(|flips| {
        let e = |k: usize, s: f64| {
            let mut p = [0.0; 3];
            p[k] = s;
            p
        };
        let nodes: Vec<[f64; 3]> = (0..6)
            .map(|i| e(i / 2, if i % 2 == 0 { 1.0 } else { -1.0 }))
            .collect();
        let mut triangles = Vec::new();
        for f in 0..8usize {
            let t = [f & 1, 2 + ((f >> 1) & 1), 4 + ((f >> 2) & 1)];
            let p = t.map(|n| Vector3::from(nodes[n]));
            let outward = (p[1] - p[0])
                .cross(&(p[2] - p[0]))
                .dot(&(p[0] + p[1] + p[2]))
                > 0.0;
            triangles.push(if outward { t } else { [t[0], t[2], t[1]] });
        }
        Arrays {
            nodes,
            triangles: flip(triangles, &flips),
            mobius: false,
        }
    })
}

/// A Möbius strip of n quads (2n nodes), some triangles flipped.
fn mobius() -> impl Strategy<Value = Arrays> {
    (5usize..8)
        .prop_flat_map(|n| (Just(n), proptest::collection::vec(any::<bool>(), 2 * n)))
        .prop_map(|(n, flips)| {
            let at = |th: f64, s: f64| {
                let r = 1.0 + 0.5 * s * (th / 2.0).cos();
                [r * th.cos(), r * th.sin(), 0.5 * s * (th / 2.0).sin()]
            };
            let mut nodes = Vec::new();
            for i in 0..n {
                let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                nodes.push(at(th, 0.6)); // top 2i
                nodes.push(at(th, -0.6)); // bottom 2i + 1
            }
            let mut triangles = Vec::new();
            for i in 0..n {
                let (p, q) = (2 * i, 2 * i + 1);
                // the twist: past the last quad, the top continues as the bottom
                let (r, s) = if i + 1 < n {
                    (2 * i + 3, 2 * i + 2)
                } else {
                    (0, 1)
                };
                triangles.push([p, q, r]);
                triangles.push([p, r, s]);
            }
            Arrays {
                nodes,
                triangles: flip(triangles, &flips),
                mobius: true,
            }
        })
}

/// Anything: random coordinates, random triangles with indices up to one past the end.
fn scattered() -> impl Strategy<Value = Arrays> {
    (0usize..7)
        .prop_flat_map(|n| {
            (
                proptest::collection::vec([-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64], n),
                proptest::collection::vec([0..n + 1, 0..n + 1, 0..n + 1], 0..8),
            )
        })
        .prop_map(|(nodes, triangles)| Arrays {
            nodes,
            triangles,
            mobius: false,
        })
}

/// One defect put into the arrays (indices taken modulo the array lengths).
#[derive(Debug, Clone)]
enum Defect {
    NonFinite(usize, usize, f64),
    Duplicate(usize, usize),
    OutOfRange(usize, usize, usize),
    Repeat(usize, usize),
    Unused([f64; 3]),
    Drop(usize),
    Copy(usize),
}

fn defect() -> impl Strategy<Value = Defect> {
    let bad = prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)];
    prop_oneof![
        (any::<usize>(), 0usize..3, bad).prop_map(|(n, k, v)| Defect::NonFinite(n, k, v)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Defect::Duplicate(a, b)),
        (
            any::<usize>(),
            0usize..3,
            prop_oneof![0usize..3, Just(usize::MAX)]
        )
            .prop_map(|(t, k, past)| Defect::OutOfRange(t, k, past)),
        (any::<usize>(), 0usize..3).prop_map(|(t, k)| Defect::Repeat(t, k)),
        [-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64].prop_map(Defect::Unused),
        any::<usize>().prop_map(Defect::Drop),
        any::<usize>().prop_map(Defect::Copy),
    ]
}

fn damage(a: &mut Arrays, d: &Defect) {
    let (n, nt) = (a.nodes.len(), a.triangles.len());
    match *d {
        Defect::NonFinite(i, k, v) if n > 0 => a.nodes[i % n][k] = v,
        Defect::Duplicate(i, j) if n > 0 => a.nodes[i % n] = a.nodes[j % n],
        Defect::OutOfRange(t, k, past) if nt > 0 => a.triangles[t % nt][k] = n.saturating_add(past),
        Defect::Repeat(t, k) if nt > 0 => {
            let tri = &mut a.triangles[t % nt];
            tri[k] = tri[(k + 1) % 3];
        }
        Defect::Unused(p) => a.nodes.push(p),
        Defect::Drop(t) if nt > 0 => {
            a.triangles.remove(t % nt);
        }
        Defect::Copy(t) if nt > 0 => a.triangles.push(a.triangles[t % nt]),
        _ => {}
    }
}

/// A set added to the mesh: node, edge or cell indices (some out of range, some lists empty),
/// under a name from a small pool (so that names repeat and replace).
#[derive(Debug, Clone)]
enum SetOp {
    Node(&'static str, Vec<usize>),
    Edge(&'static str, Vec<[usize; 2]>),
    Cell(&'static str, Vec<usize>),
}

fn set_ops() -> impl Strategy<Value = Vec<SetOp>> {
    let name = proptest::sample::select(vec!["a", "b", "all", ""]);
    let index = || prop_oneof![8 => 0usize..16, 1 => Just(usize::MAX)];
    let op = prop_oneof![
        (name.clone(), proptest::collection::vec(index(), 0..4))
            .prop_map(|(n, v)| SetOp::Node(n, v)),
        (
            name.clone(),
            proptest::collection::vec([index(), index()], 0..3)
        )
            .prop_map(|(n, v)| SetOp::Edge(n, v)),
        (name, proptest::collection::vec(index(), 0..4)).prop_map(|(n, v)| SetOp::Cell(n, v)),
    ];
    proptest::collection::vec(op, 0..4)
}

/// Each undirected edge → how often triangles traverse it, and the directed uses (triangle,
/// forward as (min, max)).
fn edge_uses(triangles: &[[usize; 3]]) -> BTreeMap<[usize; 2], Vec<(usize, bool)>> {
    let mut map: BTreeMap<[usize; 2], Vec<(usize, bool)>> = BTreeMap::new();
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

/// What `validate` must say, by brute force: finite nodes, indices in range and distinct, areas
/// above 16ε·size², every node in a triangle or a node set, no two nodes within the tolerance.
fn reference_valid(mesh: &Mesh<f64>, in_sets: &BTreeSet<usize>) -> bool {
    let n = mesh.nodes.len();
    if mesh.nodes.iter().any(|p| !p.iter().all(|x| x.is_finite())) {
        return false;
    }
    let size = mesh.size();
    let floor = 16.0 * f64::EPSILON * size * size;
    for t in &mesh.triangles {
        if t.iter().any(|&i| i >= n) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return false;
        }
        let p = t.map(|i| mesh.nodes[i]);
        if !(0.5 * (p[1] - p[0]).cross(&(p[2] - p[0])).norm() > floor) {
            return false;
        }
    }
    let used = |i: usize| in_sets.contains(&i) || mesh.triangles.iter().any(|t| t.contains(&i));
    if !(0..n).all(used) {
        return false;
    }
    let tol = mesh.tolerance();
    (0..n).all(|i| (i + 1..n).all(|j| (mesh.nodes[i] - mesh.nodes[j]).norm() > tol))
}

/// Add the sets to the mesh, checking every answer against a model of the sets.
fn add_sets(mesh: &mut Mesh<f64>, ops: &[SetOp]) -> Result<BTreeSet<usize>, TestCaseError> {
    let (n, nt) = (mesh.nodes.len(), mesh.triangles.len());
    let mut nodes: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    let mut edges: BTreeMap<&str, Vec<[usize; 2]>> = BTreeMap::new();
    let mut cells: BTreeMap<&str, Vec<usize>> = BTreeMap::from([("all", (0..nt).collect())]);
    let sorted = |v: &[usize]| {
        let mut v = v.to_vec();
        v.sort_unstable();
        v.dedup();
        v
    };
    for op in ops {
        match op {
            SetOp::Node(name, v) => {
                let r = mesh.add_node_set(name, v.clone());
                if v.is_empty() {
                    prop_assert!(
                        matches!(&r, Err(MeshError::EmptySet { kind: SetKind::Node, name: m }) if m == name),
                        "{:?}",
                        r
                    );
                } else if let Some(&far) = v.iter().filter(|&&i| i >= n).max() {
                    prop_assert!(
                        matches!(r, Err(MeshError::SetOutOfRange { kind: SetKind::Node, index, count, .. }) if index == far && count == n),
                        "{r:?}"
                    );
                } else {
                    prop_assert!(r.is_ok(), "{r:?}");
                    nodes.insert(name, sorted(v));
                }
            }
            SetOp::Edge(name, v) => {
                let r = mesh.add_edge_set(name, v.clone());
                let far = v.iter().flatten().find(|&&i| i >= n);
                if v.is_empty() {
                    prop_assert!(
                        matches!(
                            r,
                            Err(MeshError::EmptySet {
                                kind: SetKind::Edge,
                                ..
                            })
                        ),
                        "{:?}",
                        r
                    );
                } else if let Some(&far) = far {
                    prop_assert!(
                        matches!(r, Err(MeshError::SetOutOfRange { kind: SetKind::Edge, index, .. }) if index == far),
                        "{r:?}"
                    );
                } else {
                    prop_assert!(r.is_ok(), "{r:?}");
                    edges.insert(name, v.clone());
                    let flat: Vec<usize> = v.iter().flatten().copied().collect();
                    nodes.entry(name).or_insert_with(|| sorted(&flat));
                }
            }
            SetOp::Cell(name, v) => {
                let r = mesh.add_cell_set(name, CellKind::Triangle, v.clone());
                if v.is_empty() {
                    prop_assert!(
                        matches!(
                            r,
                            Err(MeshError::EmptySet {
                                kind: SetKind::Cell,
                                ..
                            })
                        ),
                        "{:?}",
                        r
                    );
                } else if let Some(&far) = v.iter().filter(|&&i| i >= nt).max() {
                    prop_assert!(
                        matches!(r, Err(MeshError::SetOutOfRange { kind: SetKind::Cell, index, count, .. }) if index == far && count == nt),
                        "{r:?}"
                    );
                } else {
                    prop_assert!(r.is_ok(), "{r:?}");
                    cells.insert(name, sorted(v));
                }
            }
        }
    }
    // the mesh holds exactly the sets the model says, with their contents
    prop_assert!(mesh.node_set_names().eq(nodes.keys().copied()));
    prop_assert!(mesh.edge_set_names().eq(edges.keys().copied()));
    prop_assert!(mesh.cell_set_names().eq(cells.keys().copied()));
    for (name, v) in &nodes {
        prop_assert_eq!(mesh.node_set(name).ok(), Some(&v[..]));
    }
    for (name, v) in &edges {
        prop_assert_eq!(mesh.edge_set(name).ok(), Some(&v[..]));
    }
    for (name, v) in &cells {
        let cs = mesh.cell_set(name).ok();
        prop_assert_eq!(
            cs.map(|c| (c.kind, &c.cells[..])),
            Some((CellKind::Triangle, &v[..]))
        );
    }
    // a name never added is missing, and the error lists the names there are
    match mesh.node_set("nowhere") {
        Err(MeshError::NoSuchSet {
            kind: SetKind::Node,
            name,
            available,
        }) => {
            prop_assert_eq!(name, "nowhere");
            prop_assert!(available
                .iter()
                .map(String::as_str)
                .eq(nodes.keys().copied()));
        }
        other => prop_assert!(false, "{other:?}"),
    }
    let e = mesh.edge_set("nowhere");
    prop_assert!(
        matches!(
            e,
            Err(MeshError::NoSuchSet {
                kind: SetKind::Edge,
                ..
            })
        ),
        "{:?}",
        e
    );
    let c = mesh.cell_set("nowhere");
    prop_assert!(
        matches!(
            c,
            Err(MeshError::NoSuchSet {
                kind: SetKind::Cell,
                ..
            })
        ),
        "{:?}",
        c
    );
    Ok(nodes.values().flatten().copied().collect())
}

/// `validate` against the brute-force reference, and every error names a real defect.
fn check_validate(mesh: &Mesh<f64>, in_sets: &BTreeSet<usize>) -> Result<bool, TestCaseError> {
    let r = mesh.validate();
    let n = mesh.nodes.len();
    prop_assert_eq!(r.is_ok(), reference_valid(mesh, in_sets), "{:?}", r);
    let first_non_finite = mesh
        .nodes
        .iter()
        .position(|p| !p.iter().all(|x| x.is_finite()));
    if let Some(node) = first_non_finite {
        prop_assert_eq!(&r, &Err(MeshError::NonFinite { node }));
    }
    // the first triangle with an index out of range or repeated: no later cell is named
    let first_bad = mesh
        .triangles
        .iter()
        .position(|t| t.iter().any(|&i| i >= n) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]);
    let tri = |c: usize| mesh.triangles[c];
    match r {
        Ok(()) | Err(MeshError::NonFinite { .. }) => {}
        Err(MeshError::NodeOutOfRange {
            kind,
            cell,
            node,
            nodes,
        }) => {
            prop_assert!(kind == CellKind::Triangle && nodes == n && node >= n);
            prop_assert!(tri(cell).contains(&node) && Some(cell) == first_bad);
        }
        Err(MeshError::RepeatedNode { cell, node, .. }) => {
            prop_assert!(tri(cell).iter().filter(|&&i| i == node).count() >= 2);
            prop_assert!(Some(cell) == first_bad);
        }
        Err(MeshError::Degenerate { cell, value, .. }) => {
            prop_assert!(first_bad.is_none_or(|b| cell < b));
            let size = mesh.size();
            prop_assert!(value <= 16.0 * f64::EPSILON * size * size, "{value}");
        }
        Err(MeshError::UnusedNode { node }) => {
            prop_assert!(first_bad.is_none() && node < n && !in_sets.contains(&node));
            prop_assert!(mesh.triangles.iter().all(|t| !t.contains(&node)));
        }
        Err(MeshError::DuplicateNode {
            first,
            second,
            tolerance,
        }) => {
            prop_assert!(first < second && second < n && tolerance == mesh.tolerance());
            prop_assert!((mesh.nodes[first] - mesh.nodes[second]).norm() <= tolerance);
        }
        Err(e) => prop_assert!(false, "validate gave a set or orientation error: {e}"),
    }
    Ok(reference_valid(mesh, in_sets))
}

/// `check_orientation` and `orient` against the edge map: the same non-manifold verdict, the
/// first disagreeing pair named, a consistent mesh left alone, an oriented mesh consistent.
fn check_orient(mesh: &Mesh<f64>, mobius: bool, valid: bool) -> Result<(), TestCaseError> {
    let uses = edge_uses(&mesh.triangles);
    let non_manifold = uses.values().any(|u| u.len() > 2);
    let disagree = uses
        .iter()
        .filter(|(_, u)| u.len() == 2 && u[0].1 == u[1].1)
        .map(|(_, u)| (u[0].0.max(u[1].0), u[0].0.min(u[1].0)))
        .min();
    let checked = mesh.check_orientation();
    match &checked {
        Ok(()) => prop_assert!(!non_manifold && disagree.is_none()),
        Err(MeshError::NonManifold { a, b, count }) => {
            prop_assert!(a <= b && *count > 2 && uses.get(&[*a, *b]).map(Vec::len) == Some(*count));
        }
        Err(MeshError::Orientation {
            cell,
            neighbour,
            a,
            b,
        }) => {
            prop_assert!(!non_manifold && disagree == Some((*cell, *neighbour)));
            let u = &uses[&[*a, *b]];
            prop_assert!(u.iter().any(|x| x.0 == *cell) && u.iter().any(|x| x.0 == *neighbour));
        }
        Err(e) => prop_assert!(false, "check_orientation: {e}"),
    }
    let mut oriented = mesh.clone();
    let r = oriented.orient();
    prop_assert_eq!(
        matches!(r, Err(MeshError::NonManifold { .. })),
        non_manifold,
        "{:?}",
        r
    );
    if mobius && valid {
        prop_assert!(
            matches!(r, Err(MeshError::Orientation { .. })),
            "a Möbius strip oriented: {r:?}"
        );
    }
    match r {
        Ok(flipped) => {
            // flipped triangles are the old ones with their last two nodes swapped
            let mut changed = 0;
            for (old, new) in mesh.triangles.iter().zip(&oriented.triangles) {
                if old != new {
                    changed += 1;
                    prop_assert_eq!(*new, [old[0], old[2], old[1]]);
                }
            }
            // (a flip of [a, b, b] changes nothing but is counted)
            let no_ops = mesh.triangles.iter().filter(|t| t[1] == t[2]).count();
            prop_assert!(
                changed <= flipped && flipped <= changed + no_ops,
                "{changed} of {flipped}"
            );
            if checked.is_ok() {
                prop_assert_eq!(flipped, 0, "a consistent mesh was changed");
            }
            // (orient() refuses a triangle that repeats a node: it returned Ok once, leaving the
            // orientation check failing; found by this test)
            prop_assert!(
                oriented.check_orientation().is_ok(),
                "{:?}",
                oriented.check_orientation()
            );
            prop_assert_eq!(oriented.clone().orient(), Ok(0), "orient is idempotent");
        }
        Err(MeshError::Orientation { a, b, .. }) => {
            prop_assert!(uses.contains_key(&[a, b]));
            prop_assert_eq!(
                &oriented.triangles,
                &mesh.triangles,
                "a failed orient changed the mesh"
            );
        }
        Err(MeshError::NonManifold { .. }) => {
            prop_assert_eq!(&oriented.triangles, &mesh.triangles);
        }
        Err(MeshError::RepeatedNode { cell, node, .. }) => {
            let t = mesh.triangles[cell];
            prop_assert!(t.iter().filter(|&&n| n == node).count() > 1, "{t:?}");
            prop_assert_eq!(&oriented.triangles, &mesh.triangles);
        }
        Err(e) => prop_assert!(false, "orient: {e}"),
    }
    Ok(())
}

/// Plane, circle and axis selections, through a node or anywhere, with normals possibly zero or
/// NaN; and the boundary edges against the edge map.
fn check_selections(
    mesh: &Mesh<f64>,
    point: [f64; 3],
    through: Option<usize>,
    normal: [f64; 3],
    radius: f64,
) -> Result<(), TestCaseError> {
    let size = mesh.size();
    let tol = mesh.tolerance();
    prop_assert!(size.is_finite() && size >= 0.0 && tol.is_finite() && tol > 0.0);
    let n = mesh.nodes.len();
    // the point: a finite node if asked for (then it must be selected), else as drawn
    let node = through
        .filter(|_| n > 0)
        .map(|i| i % n)
        .filter(|&i| mesh.nodes[i].iter().all(|x| x.is_finite()));
    let point = node.map_or(point, |i| mesh.position(i).into());
    let (p, a) = (Vector3::from(point), Vector3::from(normal));
    let len = a.norm();
    let usable = len.is_finite() && len > 0.0;
    // through a node the circle has radius zero
    let radius = if node.is_some() { 0.0 } else { radius };
    let slack = tol * (1.0 + 1e-9) + 1e-300;
    type Distance = Box<dyn Fn(Vector3<f64>) -> f64>;
    let plane: Distance = Box::new(move |x| ((x - p).dot(&a) / len).abs());
    let axis: Distance = Box::new(move |x| ((x - p).cross(&a) / len).norm());
    let circle: Distance = Box::new(move |x| {
        let d = x - p;
        let along = d.dot(&a) / len;
        along
            .abs()
            .max(((d - a * (along / len)).norm() - radius).abs())
    });
    for (which, distance) in [("plane", plane), ("axis", axis), ("circle", circle)] {
        let mut m = mesh.clone();
        let r = match which {
            "plane" => m.on_plane("sel", point, normal).map(<[usize]>::to_vec),
            "axis" => m.on_axis("sel", point, normal).map(<[usize]>::to_vec),
            _ => m
                .on_circle(
                    "sel",
                    point,
                    normal,
                    if node.is_some() { 0.0 } else { radius },
                )
                .map(<[usize]>::to_vec),
        };
        let radius_ok = radius.is_finite();
        match r {
            Ok(sel) => {
                prop_assert!(usable && !sel.is_empty(), "{which}: {sel:?}");
                prop_assert!(sel.windows(2).all(|w| w[0] < w[1]) && sel.iter().all(|&i| i < n));
                {
                    for &i in &sel {
                        prop_assert!(
                            distance(mesh.position(i)) <= slack,
                            "{which}: node {i} is off it"
                        );
                    }
                }
                if let Some(i) = node {
                    prop_assert!(sel.contains(&i), "{which} through node {i} misses it");
                }
                prop_assert_eq!(m.node_set("sel").ok(), Some(&sel[..]));
            }
            Err(MeshError::EmptySet {
                kind: SetKind::Node,
                name,
            }) => {
                prop_assert_eq!(name, "sel");
                prop_assert!(
                    !(usable && node.is_some() && radius_ok),
                    "{which} through a node found nothing"
                );
                prop_assert!(m.node_set("sel").is_err(), "a failed selection named a set");
            }
            Err(e) => prop_assert!(false, "{which}: {e}"),
        }
    }
    // nodes_where and select_nodes agree
    let mut m = mesh.clone();
    let near = m.nodes_where(|x| (x - p).norm() <= 1.0);
    match m.select_nodes("near", |x| (x - p).norm() <= 1.0) {
        Ok(sel) => prop_assert!(!near.is_empty() && sel == &near[..]),
        Err(e) => prop_assert!(
            near.is_empty() && matches!(e, MeshError::EmptySet { .. }),
            "{}",
            e
        ),
    }
    // boundary edges: the edges of exactly one triangle, in its direction, in the order of
    // their (min, max) node pairs
    let expected: Vec<[usize; 2]> = edge_uses(&mesh.triangles)
        .into_iter()
        .filter(|(_, u)| u.len() == 1)
        .map(|(e, u)| if u[0].1 { e } else { [e[1], e[0]] })
        .collect();
    let boundary = mesh.boundary_edges();
    prop_assert_eq!(&boundary, &expected);
    // a triangle naming a node out of range is an error, not a panic (it was, once: an index
    // out of bounds in select_boundary_edges, found by this test)
    if let Some(&bad) = mesh.triangles.iter().flatten().find(|&&i| i >= n) {
        let mut m = mesh.clone();
        let refused = matches!(
            m.select_boundary_edges("edge", |_| true),
            Err(MeshError::NodeOutOfRange { node, .. }) if node >= n
        );
        prop_assert!(refused, "node {} of {} nodes not refused", bad, n);
    }
    if mesh.triangles.iter().flatten().all(|&i| i < n) {
        let mut m = mesh.clone();
        match m.select_boundary_edges("edge", |_| true) {
            Ok(e) => prop_assert_eq!(e, &boundary[..]),
            Err(e) => prop_assert!(
                boundary.is_empty()
                    && matches!(
                        e,
                        MeshError::EmptySet {
                            kind: SetKind::Edge,
                            ..
                        }
                    ),
                "{e}"
            ),
        }
    }
    Ok(())
}

fn mooney() -> Mooney<f64> {
    Mooney::new(1.75, 0.15).expect("valid constants")
}

// ---- random builder calls -------------------------------------------------------------------

/// One builder call.
#[derive(Debug, Clone)]
enum Call {
    Membrane(&'static str, &'static str, f64),
    Bars(&'static str, &'static str, f64),
    Fix(&'static str, Vec<Dof>),
    Prescribe(&'static str, Dof, f64),
    Symmetry(&'static str, [f64; 3]),
    Vertical(&'static str, f64),
    Follower(&'static str, f64),
    Dead(&'static str, f64),
    Nodal(&'static str, [f64; 3]),
    EdgeForce(&'static str, [f64; 3]),
}

fn apply<'a>(mut b: ModelBuilder<'a, f64>, calls: &[Call]) -> ModelBuilder<'a, f64> {
    for c in calls {
        b = match c.clone() {
            Call::Membrane(name, set, t) => b.membrane(name, set, mooney(), t),
            Call::Bars(name, set, area) => {
                b.bars(name, set, Hookean::new(1e3, 0.3).expect("valid"), area)
            }
            Call::Fix(set, dofs) => b.fix(set, &dofs),
            Call::Prescribe(set, d, v) => b.prescribe(set, d, v),
            Call::Symmetry(set, n) => b.symmetry_plane(set, n),
            Call::Vertical(set, angle) => b.vertical_symmetry(set, angle),
            Call::Follower(set, p) => b.follower_pressure(set, p),
            Call::Dead(set, p) => b.dead_pressure(set, p),
            Call::Nodal(set, f) => b.nodal_force(set, f),
            Call::EdgeForce(set, t) => b.edge_force(set, t),
        };
    }
    b
}

/// The small valid meshes: a sheet with a stiffener along y = ly, a flat disk, a tube.
#[derive(Debug, Clone, Copy)]
enum Shape {
    Sheet { side: f64, nx: usize, ny: usize },
    Disk { a: f64, n: usize },
    Tube { a: f64, length: f64, n: usize },
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        3 => (1.0..3.0f64, 1usize..4, 1usize..4).prop_map(|(side, nx, ny)| Shape::Sheet { side, nx, ny }),
        1 => (1.0..3.0f64, 2usize..6).prop_map(|(a, n)| Shape::Disk { a, n }),
        1 => (0.5..2.0f64, 1.0..3.0f64, 2usize..6).prop_map(|(a, length, n)| Shape::Tube { a, length, n }),
    ]
}

fn make_mesh(s: Shape) -> Mesh<f64> {
    match s {
        Shape::Sheet { side, nx, ny } => {
            let mut mesh = Mesh::rectangle(side, side, nx, ny).expect("valid rectangle");
            let top = mesh.edge_set("y1").expect("named").to_vec();
            mesh.segments.extend(top);
            let n = mesh.segments.len();
            mesh.add_cell_set("stiffener", CellKind::Segment, (0..n).collect())
                .expect("in range");
            let tip = mesh.nodes_where(|p| (p.x - side).abs() < 1e-9 && (p.y - side).abs() < 1e-9);
            mesh.add_node_set("tip", tip).expect("the far corner");
            mesh
        }
        Shape::Disk { a, n } => {
            let pts: Vec<(f64, f64)> = (0..=n).map(|i| (a * i as f64 / n as f64, 0.0)).collect();
            Mesh::meridian(&pts).expect("valid meridian")
        }
        Shape::Tube { a, length, n } => {
            let pts: Vec<(f64, f64)> = (0..=n).map(|i| (a, length * i as f64 / n as f64)).collect();
            Mesh::meridian(&pts).expect("valid meridian")
        }
    }
}

/// What a template knows of itself: its membrane part, a held (set, dof, value), a node set
/// that is no cell set, and dofs its layout lacks.
struct Info {
    part: &'static str,
    held: (&'static str, Dof, f64),
    node_set: &'static str,
    bad_dofs: [Dof; 2],
    spatial: bool,
    /// A set whose z may be held at zero without conflict or a held force.
    z_free_of_load: &'static str,
}

/// A valid model of the shape: template `t`, magnitude `mag` (displacement, force, pressure),
/// thickness `h`, with or without stiffener bars.
fn template(s: Shape, t: usize, mag: f64, h: f64, bars: bool) -> (Vec<Call>, Info) {
    use Call::*;
    match s {
        Shape::Sheet { .. } => {
            let mut calls = vec![Membrane("skin", "all", h)];
            if bars {
                calls.push(Bars("stiff", "stiffener", 0.05));
            }
            let (more, held) = match t % 5 {
                0 => (
                    vec![
                        Fix("all", vec![Dof::Z]),
                        Symmetry("x0", [1.0, 0.0, 0.0]),
                        Symmetry("y0", [0.0, 1.0, 0.0]),
                        Prescribe("x1", Dof::X, mag),
                    ],
                    ("x0", Dof::X, 0.0),
                ),
                1 => (
                    vec![
                        Fix("all", vec![Dof::Z]),
                        Fix("x0", vec![Dof::X, Dof::Y]),
                        Nodal("tip", [mag, 0.5 * mag, 0.0]),
                    ],
                    ("x0", Dof::Y, 0.0),
                ),
                2 => (
                    vec![
                        Fix("all", vec![Dof::Z]),
                        Symmetry("x0", [1.0, 0.0, 0.0]),
                        Symmetry("y0", [0.0, 1.0, 0.0]),
                        EdgeForce("x1", [mag, 0.0, 0.0]),
                    ],
                    ("y0", Dof::Y, 0.0),
                ),
                3 => {
                    let load = if bars {
                        Dead("all", mag)
                    } else {
                        Follower("all", mag)
                    };
                    (
                        vec![
                            Fix("x0", XYZ.to_vec()),
                            Fix("x1", XYZ.to_vec()),
                            Fix("y0", XYZ.to_vec()),
                            Fix("y1", XYZ.to_vec()),
                            load,
                        ],
                        ("x1", Dof::Z, 0.0),
                    )
                }
                _ => (
                    vec![
                        Fix("all", vec![Dof::Z]),
                        Symmetry("x0", [1.0, 0.5, 0.0]),
                        Prescribe("x1", Dof::X, mag),
                    ],
                    ("all", Dof::Z, 0.0),
                ),
            };
            calls.extend(more);
            let info = Info {
                part: "skin",
                z_free_of_load: "all",
                held,
                node_set: "x0",
                bad_dofs: [Dof::R, Dof::Rotation],
                spatial: true,
            };
            (calls, info)
        }
        Shape::Disk { .. } => {
            let load = if t.is_multiple_of(2) {
                Follower("all", mag)
            } else {
                Nodal("start", [0.0, mag, 0.0])
            };
            let calls = vec![
                Membrane("disk", "all", h),
                Fix("axis", vec![Dof::R]),
                Fix("end", vec![Dof::R, Dof::Z]),
                load,
            ];
            let info = Info {
                part: "disk",
                z_free_of_load: "end",
                held: ("end", Dof::R, 0.0),
                node_set: "end",
                bad_dofs: [Dof::X, Dof::Rotation],
                spatial: false,
            };
            (calls, info)
        }
        Shape::Tube { .. } => {
            let mut calls = vec![
                Membrane("tube", "all", h),
                Fix("start", vec![Dof::Z]),
                Prescribe("end", Dof::Z, mag),
            ];
            if t.is_multiple_of(2) {
                calls.push(Follower("all", 0.1 * mag));
            }
            let info = Info {
                part: "tube",
                z_free_of_load: "start",
                held: ("end", Dof::Z, mag),
                node_set: "end",
                bad_dofs: [Dof::Y, Dof::Rotation],
                spatial: false,
            };
            (calls, info)
        }
    }
}

/// One fault put into a valid model (or none, or a harmless variation, or random calls).
#[derive(Debug, Clone)]
enum Fault {
    None,
    Harmless(usize),
    MissingSet(usize),
    WrongSetKind(usize),
    BadDof(usize),
    NonFinite(usize, f64),
    BadPlane(usize),
    Conflict(f64),
    ForceOnSupport,
    PressureOnBars(bool),
    WrongCells,
    LayoutMix,
    DuplicatePart,
    BadSection(f64, bool),
    NoParts,
    Chaos(Vec<Call>),
}

/// Random calls on random names (some missing), dofs, normals and values.
fn chaos() -> impl Strategy<Value = Vec<Call>> {
    let set = proptest::sample::select(vec![
        "all",
        "x0",
        "x1",
        "y0",
        "y1",
        "tip",
        "stiffener",
        "start",
        "end",
        "axis",
        "nowhere",
    ]);
    let dof = proptest::sample::select(vec![Dof::X, Dof::Y, Dof::Z, Dof::R, Dof::Rotation]);
    let normal = proptest::sample::select(vec![
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 0.0],
        [1.0, 0.0, 1.0],
        [0.0, 0.0, 0.0],
        [f64::NAN, 0.0, 0.0],
    ]);
    let v = || maybe_bad(0.01, 0.2);
    let vec3 = || [v(), v(), v()];
    let name = proptest::sample::select(vec!["skin", "disk", "tube", "extra"]);
    let call = prop_oneof![
        (name.clone(), set.clone(), maybe_bad(0.05, 0.2))
            .prop_map(|(n, s, h)| Call::Membrane(n, s, h)),
        (name, set.clone(), maybe_bad(0.01, 0.1)).prop_map(|(n, s, a)| Call::Bars(n, s, a)),
        (set.clone(), proptest::collection::vec(dof.clone(), 0..3))
            .prop_map(|(s, d)| Call::Fix(s, d)),
        (set.clone(), dof, v()).prop_map(|(s, d, x)| Call::Prescribe(s, d, x)),
        (set.clone(), normal).prop_map(|(s, n)| Call::Symmetry(s, n)),
        (set.clone(), maybe_bad(0.1, 1.5)).prop_map(|(s, a)| Call::Vertical(s, a)),
        (set.clone(), v()).prop_map(|(s, p)| Call::Follower(s, p)),
        (set.clone(), v()).prop_map(|(s, p)| Call::Dead(s, p)),
        (set.clone(), vec3()).prop_map(|(s, f)| Call::Nodal(s, f)),
        (set, vec3()).prop_map(|(s, t)| Call::EdgeForce(s, t)),
    ];
    proptest::collection::vec(call, 1..4)
}

fn fault() -> impl Strategy<Value = Fault> {
    let bad = prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)];
    let bad_section = prop_oneof![
        Just(0.0),
        -1.0..-0.01f64,
        Just(f64::NAN),
        Just(f64::INFINITY)
    ];
    prop_oneof![
        8 => Just(Fault::None),
        2 => (0usize..3).prop_map(Fault::Harmless),
        1 => (0usize..8).prop_map(Fault::MissingSet),
        1 => (0usize..3).prop_map(Fault::WrongSetKind),
        1 => (0usize..6).prop_map(Fault::BadDof),
        1 => (0usize..5, bad).prop_map(|(k, v)| Fault::NonFinite(k, v)),
        1 => (0usize..4).prop_map(Fault::BadPlane),
        1 => (0.0..1.0f64).prop_map(Fault::Conflict),
        1 => Just(Fault::ForceOnSupport),
        1 => any::<bool>().prop_map(Fault::PressureOnBars),
        1 => Just(Fault::WrongCells),
        1 => Just(Fault::LayoutMix),
        1 => Just(Fault::DuplicatePart),
        1 => (bad_section, any::<bool>()).prop_map(|(v, b)| Fault::BadSection(v, b)),
        1 => Just(Fault::NoParts),
        4 => chaos().prop_map(Fault::Chaos),
    ]
}

/// What `build` must return.
enum Expect {
    Ok,
    Err(String, Box<dyn Fn(&BuildError) -> bool>),
    /// Random calls: no panic, and an Ok problem is a sound one.
    Any,
}

fn expect(what: &str, f: impl Fn(&BuildError) -> bool + 'static) -> Expect {
    Expect::Err(what.to_string(), Box::new(f))
}

fn no_such(name: &'static str, kind: Option<SetKind>) -> impl Fn(&BuildError) -> bool {
    move |e| {
        matches!(e, BuildError::Mesh(MeshError::NoSuchSet { name: n, kind: k, .. })
            if n == name && kind.is_none_or(|kind| kind == *k))
    }
}

/// Put the fault into the calls and say what `build` must do.
fn inject(calls: &mut Vec<Call>, info: &Info, fault: &Fault) -> Expect {
    use Call::*;
    let (hs, hd, hv) = info.held;
    let unit = |d: Dof| {
        let c = if info.spatial {
            Layout::Spatial
        } else {
            Layout::Meridian
        }
        .component(d)
        .expect("a held dof is in the layout");
        std::array::from_fn(|k| if k == c { 1.0 } else { 0.0 })
    };
    let is_part = |c: &Call| matches!(c, Membrane(..) | Bars(..));
    match fault {
        Fault::None => Expect::Ok,
        Fault::Harmless(k) => {
            calls.push(match k {
                // the same support again, at the same value
                0 if hv == 0.0 => Fix(hs, vec![hd]),
                0 => Prescribe(hs, hd, hv),
                // a zero force on held dofs
                1 => Nodal(hs, [0.0; 3]),
                // a symmetry plane along z with an unnormalised normal: fix z
                _ => Symmetry(info.z_free_of_load, [0.0, 0.0, 2.5]),
            });
            Expect::Ok
        }
        Fault::MissingSet(k) => {
            calls.push(match k {
                0 => Fix("nowhere", vec![Dof::Z]),
                1 => Prescribe("nowhere", Dof::Z, 0.1),
                2 => Nodal("nowhere", [0.1, 0.0, 0.0]),
                3 => EdgeForce("nowhere", [0.1, 0.0, 0.0]),
                4 => Follower("nowhere", 0.1),
                5 => Dead("nowhere", 0.1),
                6 => Membrane("extra", "nowhere", 0.1),
                _ => Symmetry("nowhere", [0.0, 0.0, 1.0]),
            });
            expect("a missing set", no_such("nowhere", None))
        }
        Fault::WrongSetKind(k) => match k {
            0 => {
                calls.push(EdgeForce("all", [0.1, 0.0, 0.0]));
                expect(
                    "an edge force on a cell set",
                    no_such("all", Some(SetKind::Edge)),
                )
            }
            1 => {
                calls.push(Follower(info.node_set, 0.1));
                expect(
                    "a pressure on a node set",
                    no_such(info.node_set, Some(SetKind::Cell)),
                )
            }
            _ => {
                calls.push(Membrane("extra", info.node_set, 0.1));
                expect(
                    "a part on a node set",
                    no_such(info.node_set, Some(SetKind::Cell)),
                )
            }
        },
        Fault::BadDof(k) => {
            let d = info.bad_dofs[k % 2];
            match k / 2 {
                0 => calls.push(Fix("all", vec![d, Dof::Z])),
                1 => calls.push(Prescribe("all", d, 0.1)),
                _ if !info.spatial => {
                    // an oblique plane rotates (x, y) frames, which a meridian has not
                    calls.push(Symmetry("all", [1.0, 1.0, 0.0]));
                    return expect("a frame on a meridian", |e| {
                        matches!(
                            e,
                            BuildError::NoSuchDof {
                                what: "symmetry plane",
                                ..
                            }
                        )
                    });
                }
                _ => calls.push(Fix("all", vec![d])),
            }
            expect(
                "a dof the layout lacks",
                move |e| matches!(e, BuildError::NoSuchDof { dof, set, .. } if *dof == d && set == "all"),
            )
        }
        Fault::NonFinite(k, v) => {
            let v = *v;
            calls.push(match k {
                0 => Prescribe("all", Dof::Z, v),
                1 => Follower("all", v),
                2 => Dead("all", v),
                3 => Nodal("all", [v, v, v]),
                _ if info.spatial => EdgeForce("x1", [v, 0.0, 0.0]),
                _ => Vertical("all", v),
            });
            expect("a non-finite value", |e| {
                matches!(e, BuildError::NonFinite { .. })
            })
        }
        Fault::BadPlane(k) => {
            let normal = [
                [0.0, 0.0, 0.0],
                [f64::NAN, 0.0, 0.0],
                [f64::INFINITY, 1.0, 0.0],
                [1.0, 0.0, 1.0],
            ][*k % 4];
            calls.push(Symmetry(info.node_set, normal));
            let set = info.node_set;
            expect(
                "a bad symmetry normal",
                move |e| matches!(e, BuildError::Plane { set: s, .. } if s == set),
            )
        }
        Fault::Conflict(x) => {
            calls.push(Prescribe(hs, hd, hv + 0.01 + x));
            expect("two values on one dof", move |e| {
                matches!(e, BuildError::ConflictingSupport { first_set, second_set, dof, .. }
                    if (first_set == hs || second_set == hs) && *dof == hd)
            })
        }
        Fault::ForceOnSupport => {
            calls.push(Nodal(hs, unit(hd)));
            // (on a meridian the error named R or Z by the spatial list once; found here)
            expect("a force on a held dof", move |e| {
                matches!(e, BuildError::ForceOnSupport { set, dof, .. }
                    if set == hs && *dof == hd)
            })
        }
        Fault::PressureOnBars(dead) if info.spatial => {
            if !calls.iter().any(|c| matches!(c, Bars(..))) {
                calls.push(Bars("stiff", "stiffener", 0.05));
            }
            calls.push(if *dead {
                Dead("stiffener", 0.1)
            } else {
                Follower("stiffener", 0.1)
            });
            expect(
                "a pressure on bars",
                |e| matches!(e, BuildError::Pressure { set, .. } if set == "stiffener"),
            )
        }
        Fault::WrongCells if info.spatial => {
            calls.push(Bars("rod", "all", 0.1));
            expect(
                "bars on triangles",
                |e| matches!(e, BuildError::WrongCells { part, call: "bars", .. } if part == "rod"),
            )
        }
        Fault::LayoutMix | Fault::WrongCells | Fault::PressureOnBars(_) => {
            // frusta beside triangles, bars (spatial) beside frusta
            let (part, call) = if info.spatial {
                ("frusta", Membrane("frusta", "stiffener", 0.1))
            } else {
                ("rod", Bars("rod", "all", 0.1))
            };
            calls.push(call);
            expect(
                "two layouts",
                move |e| matches!(e, BuildError::Layout { part: p, .. } if p == part),
            )
        }
        Fault::DuplicatePart => {
            calls.push(Membrane(info.part, "all", 0.1));
            let name = info.part;
            expect(
                "two parts of one name",
                move |e| matches!(e, BuildError::DuplicatePart { part } if part == name),
            )
        }
        Fault::BadSection(v, on_bars) => {
            let v = *v;
            if *on_bars && info.spatial {
                calls.retain(|c| !matches!(c, Bars(..)));
                calls.push(Bars("stiff", "stiffener", v));
                expect(
                    "a bad bar area",
                    |e| matches!(e, BuildError::Bar { part, source: Bar2Error::Area { .. }, .. } if part == "stiff"),
                )
            } else {
                for c in calls.iter_mut() {
                    if let Membrane(_, _, h) = c {
                        *h = v;
                    }
                }
                let name = info.part;
                expect("a bad thickness", move |e| match e {
                    BuildError::Triangle {
                        part,
                        source: Tri3Error::Thickness { .. },
                        ..
                    }
                    | BuildError::Frustum {
                        part,
                        source: Axisym2Error::Thickness { .. },
                        ..
                    } => part.starts_with(name),
                    _ => false,
                })
            }
        }
        Fault::NoParts => {
            calls.retain(|c| !is_part(c));
            expect("no parts", |e| matches!(e, BuildError::NoParts))
        }
        Fault::Chaos(more) => {
            calls.extend(more.iter().cloned());
            Expect::Any
        }
    }
}

/// The nodes a support or load names: a node set, else a cell set's nodes.
fn nodes_named(mesh: &Mesh<f64>, set: &str) -> Vec<usize> {
    if let Ok(n) = mesh.node_set(set) {
        return n.to_vec();
    }
    let cs = mesh.cell_set(set).expect("a set the build accepted");
    let cells = mesh.cells(cs.kind);
    let nodes: BTreeSet<usize> = cs
        .cells
        .iter()
        .flat_map(|&c| cells[c].iter().copied())
        .collect();
    nodes.into_iter().collect()
}

/// A problem the builder returned, checked against its calls: the free dofs counted, the
/// prescribed displacements where asked, R(0, λ) = −λ q without prescribed motion, and the
/// total load of the nodal and edge forces.
fn check_problem(
    problem: &Problem<f64>,
    mesh: &Mesh<f64>,
    calls: &[Call],
    lambda: f64,
) -> Result<(), TestCaseError> {
    let layout = problem.layout();
    let k = layout.dofs_per_node();
    let mut held = BTreeSet::new();
    let mut frames = BTreeSet::new();
    for c in calls {
        let (set, dofs) = match c {
            Call::Fix(set, dofs) => (set, dofs.clone()),
            Call::Prescribe(set, d, _) => (set, vec![*d]),
            Call::Symmetry(set, normal) => {
                let nonzero: Vec<usize> = (0..3).filter(|&i| normal[i] != 0.0).collect();
                if let [i] = nonzero[..] {
                    (set, vec![XYZ[i]])
                } else {
                    frames.extend(nodes_named(mesh, set));
                    continue;
                }
            }
            Call::Vertical(set, _) => {
                frames.extend(nodes_named(mesh, set));
                continue;
            }
            _ => continue,
        };
        for n in nodes_named(mesh, set) {
            for d in &dofs {
                held.insert(k * n + layout.component(*d).expect("accepted"));
            }
        }
    }
    for n in frames {
        if !(held.contains(&(k * n)) && held.contains(&(k * n + 1))) {
            held.insert(k * n + 1);
        }
    }
    prop_assert_eq!(problem.n_dofs(), k * mesh.nodes.len());
    prop_assert_eq!(problem.n(), k * mesh.nodes.len() - held.len(), "free dofs");
    let zero = vec![0.0; problem.n()];
    let ev = problem.evaluate(&zero, lambda);
    let ev = match ev {
        Ok(ev) => ev,
        Err(e) => {
            prop_assert!(false, "a valid problem fails at the reference state: {e}");
            unreachable!()
        }
    };
    prop_assert!(
        all_finite(&ev.residual) && all_finite(&ev.load),
        "NaN at u = 0"
    );
    let mut moving = false;
    for c in calls {
        if let Call::Prescribe(set, d, v) = c {
            moving |= *v != 0.0;
            let comp = layout.component(*d).expect("accepted");
            let u = problem.displacement(set, &zero, lambda);
            prop_assert!(u.is_ok(), "{u:?}");
            for du in u.unwrap_or_default() {
                prop_assert!(
                    (du[comp] - lambda * v).abs() <= 1e-15 * (1.0 + v.abs()),
                    "{du:?}"
                );
            }
        }
    }
    if !moving {
        // the reference state is stress-free: R(0, λ) = −λ q
        for (r, q) in ev.residual.iter().zip(&ev.load) {
            prop_assert!(
                (r + lambda * q).abs() <= 1e-12 * (1.0 + q.abs()),
                "R = {r}, q = {q}"
            );
        }
        let pressure = calls
            .iter()
            .any(|c| matches!(c, Call::Follower(..) | Call::Dead(..)));
        if !pressure {
            let mut total = 0.0;
            for c in calls {
                match c {
                    Call::Nodal(set, f) => {
                        total += f[..k].iter().sum::<f64>() * nodes_named(mesh, set).len() as f64
                    }
                    Call::EdgeForce(set, t) => {
                        let edges = mesh.edge_set(set).expect("accepted");
                        let length: f64 = edges
                            .iter()
                            .map(|&[a, b]| (mesh.position(b) - mesh.position(a)).norm())
                            .sum();
                        total += t[..k].iter().sum::<f64>() * length;
                    }
                    _ => {}
                }
            }
            let sum: f64 = ev.load.iter().sum();
            prop_assert!(
                (sum - total).abs() <= 1e-12 * (1.0 + total.abs()),
                "{sum} vs {total}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Meshes from plain arrays — grids, octahedra, Möbius strips, scattered triangles — with
    /// defects (non-finite, duplicate and unused nodes, out-of-range and repeated indices,
    /// dropped and copied triangles) and random named sets: every answer is typed and right.
    #[test]
    fn mesh_arrays_never_panic(
        base in prop_oneof![3 => grid(), 1 => octahedron(), 1 => mobius(), 2 => scattered()],
        defects in prop_oneof![3 => Just(vec![]), 2 => proptest::collection::vec(defect(), 1..3)],
        sets in set_ops(),
        point in [maybe_bad(-2.0, 2.0), maybe_bad(-2.0, 2.0), maybe_bad(-2.0, 2.0)],
        through in proptest::option::of(any::<usize>()),
        normal in [maybe_bad(0.1, 1.0), maybe_bad(0.1, 1.0), maybe_bad(0.1, 1.0)],
        radius in maybe_bad(0.1, 2.0),
    ) {
        let mut arrays = base;
        for d in &defects {
            damage(&mut arrays, d);
        }
        let mut mesh = Mesh::<f64>::from_triangles(arrays.nodes.clone(), arrays.triangles.clone());
        prop_assert_eq!(mesh.triangles.len(), arrays.triangles.len());
        let in_sets = add_sets(&mut mesh, &sets)?;
        let valid = check_validate(&mesh, &in_sets)?;
        if let Err(e) = mesh.validate() {
            let _ = e.to_string();
        }
        check_orient(&mesh, arrays.mobius && defects.is_empty(), valid)?;
        check_selections(&mesh, point, through, normal, radius)?;
        // a valid mesh builds (or names a triangle the element refuses, or has no cells) and
        // is stress-free at the reference state
        if valid {
            let built = Model::builder(&mesh).membrane("skin", "all", mooney(), 0.1).build();
            match built {
                Ok(p) => {
                    prop_assert_eq!(p.n(), 3 * mesh.nodes.len());
                    let ev = p.evaluate(&vec![0.0; p.n()], 1.0);
                    prop_assert!(ev.is_ok(), "{:?}", ev.err());
                    if let Ok(ev) = ev {
                        prop_assert!(ev.residual.iter().all(|r| r.abs() <= 1e-12), "{:?}", ev.residual);
                    }
                }
                // a part on an empty cell set is refused as the parts' NoParts
                Err(BuildError::Parts(_)) => prop_assert!(mesh.triangles.is_empty()),
                Err(BuildError::Triangle { cell, .. }) => prop_assert!(cell < mesh.triangles.len()),
                Err(e) => prop_assert!(false, "a valid mesh: {e}"),
            }
        }
    }

    /// Builder calls on a small valid sheet, disk or tube, with at most one fault put in (or
    /// random calls): the fault's error, or a sound problem that evaluates and, for some, solves.
    #[test]
    fn builder_calls_never_panic(
        shape in shape(),
        t in 0usize..5,
        mag in 0.01..0.1f64,
        h in 0.05..0.2f64,
        bars in any::<bool>(),
        fault in fault(),
        lambda in 0.2..1.0f64,
        solve in prop_oneof![2 => Just(false), 1 => Just(true)],
    ) {
        let mesh = make_mesh(shape);
        prop_assert!(mesh.validate().is_ok());
        let (mut calls, info) = template(shape, t, mag, h, bars);
        let expected = inject(&mut calls, &info, &fault);
        let built = apply(Model::builder(&mesh), &calls).build();
        if let Err(e) = &built {
            let _ = e.to_string();
        }
        match (&expected, &built) {
            (Expect::Ok, Err(e)) => prop_assert!(false, "a valid model refused: {e:?}"),
            (Expect::Err(what, _), Ok(_)) => prop_assert!(false, "{what} accepted"),
            (Expect::Err(what, f), Err(e)) => prop_assert!(f(e), "{what}: got {e:?}"),
            _ => {}
        }
        if let Ok(problem) = built {
            check_problem(&problem, &mesh, &calls, lambda)?;
            if solve && matches!(expected, Expect::Ok) {
                exercise(&problem, 0.1 * lambda)?;
            }
        }
    }
}
