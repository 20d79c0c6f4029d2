//! The front door: meshes with named sets, the model builder and its typed errors.
use dualfem::material::{Hookean, Mooney};
use dualfem::membrane::mesh::TriMesh;
use dualfem::mesh::{CellKind, Mesh, MeshError, SetKind};
use dualfem::model::{BuildError, Dof, Model, ModelBuilder, XYZ};
use dualfem::scenes::sheet;
use dualfem::solve::{load_control, Equilibrium, NewtonOptions};

fn mooney() -> Mooney<f64> {
    Mooney::new(1.75, 0.15).unwrap()
}

/// A strip pulled between sliding grips is in homogeneous uniaxial tension: every CST mesh is
/// exact, and the grip reaction is the closed form 2h·W(λ − λ⁻²)(C₁ + C₂/λ) to round-off.
#[test]
fn sliding_grips_give_the_uniaxial_closed_form() {
    let p = sheet::Params::paper(20.0);
    let mesh = Mesh::<f64>::rectangle(10.0, 10.0, 3, 3).unwrap();
    let problem = Model::builder(&mesh)
        .membrane("sheet", "all", mooney(), 0.127)
        .fix("all", &[Dof::Z])
        .symmetry_plane("x0", [1.0, 0.0, 0.0])
        .symmetry_plane("y0", [0.0, 1.0, 0.0])
        .prescribe("x1", Dof::X, 10.0 * (p.stretch - 1.0))
        .build()
        .unwrap();
    let loads: Vec<f64> = (1..=8).map(|k| k as f64 / 8.0).collect();
    let path = load_control(&problem, &loads, &NewtonOptions::for_precision::<f64>()).unwrap();
    let last = path.steps.last().unwrap();
    let force = 2.0 * problem.reaction("x1", &last.u, last.lambda).unwrap()[0];
    let exact = sheet::uniaxial_force(&p);
    assert!(
        ((force - exact) / exact).abs() < 1e-9,
        "{force} against {exact}"
    );
    // the lateral edge moved inwards by the uniaxial contraction λ^(-1/2)
    let y1 = problem.displacement("y1", &last.u, last.lambda).unwrap();
    let contraction = 10.0 * (1.0 / p.stretch.sqrt() - 1.0);
    assert!(y1.iter().all(|d| (d[1] - contraction).abs() < 1e-9));
}

/// A part of frusta with the caller's kernel (`frusta_with`) poses the same structure as
/// `membrane`: with the frustum itself as the kernel it evaluates bit for bit alike; a set of
/// triangles is refused by name.
#[test]
fn frusta_with_a_kernel_is_the_membrane_part() {
    let pts: Vec<(f64, f64)> = (0..=12).map(|i| (5.0 * i as f64 / 12.0, 0.0)).collect();
    let mesh = Mesh::meridian(&pts).unwrap();
    let pose = |b: ModelBuilder<'_, f64>| {
        b.fix("axis", &[Dof::R])
            .fix("end", &[Dof::R, Dof::Z])
            .follower_pressure("all", 0.3)
            .build()
            .unwrap()
    };
    let plain = pose(Model::builder(&mesh).membrane("disk", "all", mooney(), 0.2));
    let wrapped = pose(Model::builder(&mesh).frusta_with("disk", "all", mooney(), 0.2, |e| e));
    assert_eq!(plain.n(), wrapped.n());
    let u: Vec<f64> = (0..plain.n())
        .map(|i| 0.01 * ((i * 7) % 5) as f64)
        .collect();
    let (a, b) = (
        plain.evaluate(&u, 0.7).unwrap(),
        wrapped.evaluate(&u, 0.7).unwrap(),
    );
    assert_eq!(a.residual, b.residual);
    assert_eq!(a.load, b.load);
    assert_eq!(a.tangent.val(), b.tangent.val());
    let square = Mesh::<f64>::rectangle(1.0, 1.0, 1, 1).unwrap();
    assert!(matches!(
        Model::builder(&square)
            .frusta_with("disk", "all", mooney(), 0.2, |e| e)
            .build(),
        Err(BuildError::WrongCells {
            call: "frusta_with",
            ..
        })
    ));
}

/// A pressure on part of a part's cells splits the part; pressures on two halves add up to the
/// pressure on the whole.
#[test]
fn pressure_on_subsets_adds_up() {
    let mut mesh = Mesh::<f64>::rectangle(4.0, 2.0, 4, 2).unwrap();
    let n = mesh.triangles.len();
    mesh.add_cell_set("left", CellKind::Triangle, (0..n / 2).collect())
        .unwrap();
    mesh.add_cell_set("right", CellKind::Triangle, (n / 2..n).collect())
        .unwrap();
    let build = |sets: &[&str]| {
        let mut b = Model::builder(&mesh)
            .membrane("skin", "all", mooney(), 0.1)
            .fix("x0", &XYZ)
            .fix("x1", &XYZ)
            .fix("y0", &XYZ)
            .fix("y1", &XYZ);
        for s in sets {
            b = b.follower_pressure(s, 0.5);
        }
        b.build().unwrap()
    };
    let (whole, halves) = (build(&["all"]), build(&["left", "right"]));
    let split = build(&["left"]);
    assert_eq!(split.parts().len(), 2, "pressurised and unloaded cells");
    let u: Vec<f64> = (0..whole.n())
        .map(|i| 0.02 * ((i * 3) % 7) as f64)
        .collect();
    let (a, b) = (
        whole.evaluate(&u, 1.0).unwrap(),
        halves.evaluate(&u, 1.0).unwrap(),
    );
    for (x, y) in a.load.iter().zip(&b.load) {
        assert!((x - y).abs() <= 1e-14 * (1.0 + x.abs()));
    }
    assert!(a.load.iter().any(|q| q.abs() > 1e-3));
}

/// Triangles with bar stiffeners and a nodal force: the reactions balance the load.
#[test]
fn bars_beside_triangles_balance_the_load() {
    let mut mesh = Mesh::<f64>::rectangle(10.0, 2.0, 5, 2).unwrap();
    let top: Vec<[usize; 2]> = mesh.edge_set("y1").unwrap().to_vec();
    let first = mesh.segments.len();
    mesh.segments
        .extend(top.iter().map(|&[a, b]| [a.min(b), a.max(b)]));
    mesh.add_cell_set(
        "stiffener",
        CellKind::Segment,
        (first..mesh.segments.len()).collect(),
    )
    .unwrap();
    let tip = mesh.nodes_where(|p| (p.x - 10.0).abs() < 1e-9 && (p.y - 2.0).abs() < 1e-9);
    mesh.add_node_set("tip", tip).unwrap();
    let steel = Hookean::new(2.1e6, 0.3).unwrap();
    let problem = Model::builder(&mesh)
        .membrane("sheet", "all", steel, 0.1)
        .bars("stiffener", "stiffener", steel, 0.5)
        .fix("all", &[Dof::Z])
        .fix("x0", &[Dof::X, Dof::Y])
        .nodal_force("tip", [100.0, 0.0, 0.0])
        .build()
        .unwrap();
    assert_eq!(problem.parts().len(), 2);
    let path = load_control(&problem, &[1.0], &NewtonOptions::for_precision::<f64>()).unwrap();
    let last = path.steps.last().unwrap();
    let r = problem.reaction("x0", &last.u, last.lambda).unwrap();
    assert!((r[0] + 100.0).abs() < 1e-6, "{r:?}");
    assert!(r[1].abs() < 1e-6, "{r:?}");
}

#[test]
fn builder_errors_are_typed() {
    let mesh = Mesh::<f64>::rectangle(1.0, 1.0, 2, 2).unwrap();
    let b = || Model::builder(&mesh).membrane("skin", "all", mooney(), 0.1);
    // a set that does not exist, with the names that do
    match b().fix("rim", &XYZ).build() {
        Err(BuildError::Mesh(MeshError::NoSuchSet {
            kind: SetKind::Node,
            name,
            available,
        })) => {
            assert_eq!(name, "rim");
            assert!(available.contains(&"x0".to_string()));
        }
        other => panic!("{:?}", other.err()),
    }
    // a support on a dof a triangle does not have
    assert!(matches!(
        b().fix("x0", &[Dof::Rotation]).build(),
        Err(BuildError::NoSuchDof {
            dof: Dof::Rotation,
            ..
        })
    ));
    // two supports that disagree
    assert!(matches!(
        b().prescribe("x0", Dof::X, 0.1).fix("y0", &XYZ).build(),
        Err(BuildError::ConflictingSupport { .. })
    ));
    // no part; a part on a set that does not exist
    assert!(matches!(
        Model::builder(&mesh).fix("x0", &XYZ).build(),
        Err(BuildError::NoParts)
    ));
    assert!(matches!(
        Model::builder(&mesh)
            .membrane("skin", "skin", mooney(), 0.1)
            .build(),
        Err(BuildError::Mesh(MeshError::NoSuchSet { .. }))
    ));
    // bars on triangles; a non-finite pressure; a bad thickness
    let steel = Hookean::new(2.1e6, 0.3).unwrap();
    assert!(matches!(
        b().bars("bars", "all", steel, 1.0).build(),
        Err(BuildError::WrongCells { .. })
    ));
    assert!(matches!(
        b().follower_pressure("all", f64::NAN).build(),
        Err(BuildError::NonFinite { .. })
    ));
    assert!(matches!(
        Model::builder(&mesh)
            .membrane("skin", "all", mooney(), -1.0)
            .build(),
        Err(BuildError::Triangle { cell: 0, .. })
    ));
    // a symmetry plane with a zero normal
    assert!(matches!(
        b().symmetry_plane("x0", [0.0; 3]).build(),
        Err(BuildError::Plane { .. })
    ));
}

#[test]
fn pressure_on_bars_and_layout_mixes_are_refused() {
    let mut mesh = Mesh::<f64>::rectangle(1.0, 1.0, 1, 1).unwrap();
    mesh.segments.push([0, 1]);
    mesh.add_cell_set("bar", CellKind::Segment, vec![0])
        .unwrap();
    let steel = Hookean::new(2.1e6, 0.3).unwrap();
    assert!(matches!(
        Model::builder(&mesh)
            .bars("bar", "bar", steel, 1.0)
            .follower_pressure("bar", 1.0)
            .build(),
        Err(BuildError::Pressure { .. })
    ));
    // frusta (meridian layout) beside triangles (spatial)
    assert!(matches!(
        Model::builder(&mesh)
            .membrane("skin", "all", mooney(), 0.1)
            .membrane("frusta", "bar", mooney(), 0.1)
            .build(),
        Err(BuildError::Layout { .. })
    ));
}

#[test]
fn mesh_validation_names_the_defect() {
    let ok = Mesh::<f64>::from_triangles(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ],
        vec![[0, 1, 3], [0, 3, 2]],
    );
    ok.validate().unwrap();
    ok.check_orientation().unwrap();
    let mut m = ok.clone();
    m.triangles[1] = [0, 4, 2];
    assert!(matches!(
        m.validate(),
        Err(MeshError::NodeOutOfRange {
            cell: 1,
            node: 4,
            ..
        })
    ));
    let mut m = ok.clone();
    m.triangles[1] = [0, 3, 3];
    assert!(matches!(m.validate(), Err(MeshError::RepeatedNode { .. })));
    let mut m = ok.clone();
    m.nodes[3] = m.nodes[0] + (m.nodes[1] - m.nodes[0]) * 0.5; // on the edge 0–1: zero area
    m.nodes[2] = m.nodes[0] + (m.nodes[1] - m.nodes[0]) * 0.25;
    assert!(matches!(m.validate(), Err(MeshError::Degenerate { .. })));
    let mut m = ok.clone();
    m.nodes.push(m.nodes[0]);
    assert!(matches!(
        m.validate(),
        Err(MeshError::UnusedNode { node: 4 })
    ));
    m.triangles.push([4, 1, 3]);
    assert!(matches!(
        m.validate(),
        Err(MeshError::DuplicateNode {
            first: 0,
            second: 4,
            ..
        })
    ));
    let mut m = ok.clone();
    m.nodes[1].x = f64::NAN;
    assert!(matches!(
        m.validate(),
        Err(MeshError::NonFinite { node: 1 })
    ));
    // an empty set; a set out of range
    let mut m = ok.clone();
    assert!(matches!(
        m.add_node_set("none", vec![]),
        Err(MeshError::EmptySet { .. })
    ));
    assert!(matches!(
        m.add_cell_set("far", CellKind::Triangle, vec![7]),
        Err(MeshError::SetOutOfRange { index: 7, .. })
    ));
}

/// A flipped triangle is named against its neighbour, and `orient` turns it back: the follower
/// load is then the same as on the consistent mesh.
#[test]
fn orientation_is_checked_and_repaired() {
    let tri = TriMesh::<f64>::rectangle(2.0, 1.0, 4, 2).unwrap();
    let good: Mesh<f64> = tri.into();
    good.check_orientation().unwrap();
    let mut bad = good.clone();
    bad.triangles[5].swap(0, 1);
    match bad.check_orientation() {
        Err(MeshError::Orientation {
            cell, neighbour, ..
        }) => assert!(cell == 5 || neighbour == 5),
        other => panic!("{other:?}"),
    }
    assert_eq!(bad.orient().unwrap(), 1);
    bad.check_orientation().unwrap();
    // the repaired triangle has the original node cycle
    let cyc = |t: [usize; 3]| {
        let k = (0..3)
            .find(|&k| t[k] == t.iter().copied().min().unwrap())
            .unwrap();
        [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
    };
    assert_eq!(cyc(bad.triangles[5]), cyc(good.triangles[5]));
}

/// Selections take their tolerance from the mesh: an f32 sector finds every rim and symmetry
/// node that an f64 sector finds.
#[test]
fn f32_selection_finds_every_boundary_node() {
    let a = Mesh::<f64>::sector(10.0, 30f64.to_radians(), 12, 2).unwrap();
    let b = Mesh::<f32>::sector(10.0, 30f32.to_radians(), 12, 2).unwrap();
    for set in ["rim", "pole", "symmetry_0", "symmetry_1"] {
        assert_eq!(a.node_set(set).unwrap(), b.node_set(set).unwrap(), "{set}");
    }
    assert_eq!(a.node_set("rim").unwrap().len(), 12 * 2 + 1);
    let mut c = a.clone();
    let on = c
        .on_circle("circle", [0.0; 3], [0.0, 0.0, 1.0], 10.0)
        .unwrap()
        .len();
    assert_eq!(on, 25);
    let axis = c.on_axis("ray", [0.0; 3], [1.0, 0.0, 0.0]).unwrap().len();
    assert_eq!(axis, a.node_set("symmetry_0").unwrap().len());
}

/// A dead pressure is the follower load of the reference geometry, fixed: on the flat sheet at
/// u = 0 the two loads agree to rounding, the dead one is the same at any u, its total over the
/// free and held dofs is p·A (triangles) and p·πa² (a meridian of a disk), and it adds no load
/// stiffness (the tangents of dead and unloaded problems agree).
#[test]
fn dead_pressure_is_the_reference_follower_load() {
    let mesh = Mesh::<f64>::rectangle(3.0, 2.0, 3, 2).unwrap();
    fn clamp(b: ModelBuilder<'_, f64>) -> ModelBuilder<'_, f64> {
        b.membrane("skin", "all", mooney(), 0.1)
            .fix("x0", &XYZ)
            .fix("x1", &XYZ)
            .fix("y0", &XYZ)
            .fix("y1", &XYZ)
    }
    let follower = clamp(Model::builder(&mesh))
        .follower_pressure("all", 0.7)
        .build()
        .unwrap();
    let dead = clamp(Model::builder(&mesh))
        .dead_pressure("all", 0.7)
        .build()
        .unwrap();
    let unloaded = clamp(Model::builder(&mesh)).build().unwrap();
    let zero = vec![0.0; dead.n()];
    let (qf, qd) = (
        follower.evaluate(&zero, 1.0).unwrap().load,
        dead.evaluate(&zero, 1.0).unwrap().load,
    );
    for (a, b) in qf.iter().zip(&qd) {
        assert!((a - b).abs() <= 1e-15, "{a} vs {b}");
    }
    let u: Vec<f64> = (0..dead.n())
        .map(|i| 0.05 * ((i * 5) % 11) as f64 - 0.2)
        .collect();
    let (ed, e0) = (
        dead.evaluate(&u, 0.6).unwrap(),
        unloaded.evaluate(&u, 0.6).unwrap(),
    );
    assert_eq!(ed.load, qd, "a dead load does not follow the sheet");
    for (r, (a, q)) in ed.residual.iter().zip(e0.residual.iter().zip(&qd)) {
        assert!((r - (a - 0.6 * q)).abs() <= 1e-13 * (1.0 + a.abs()));
    }
    let (kd, k0) = (ed.tangent.to_dense(), e0.tangent.to_dense());
    assert!(
        (kd - &k0).norm_l2() <= 1e-12 * k0.norm_l2(),
        "no load stiffness"
    );
    // the whole load, free and held dofs alike: with nothing held it is all in `load`
    let free = Model::builder(&mesh)
        .membrane("skin", "all", mooney(), 0.1)
        .fix("x0", &[Dof::X, Dof::Y])
        .fix("y0", &[Dof::X])
        .dead_pressure("all", 0.7)
        .build()
        .unwrap();
    let q = free.evaluate(&vec![0.0; free.n()], 1.0).unwrap().load;
    let total: f64 = q.iter().sum();
    assert!((total - 0.7 * 6.0).abs() <= 1e-13, "{total}");
    // a meridian: the axisymmetric load of a flat disk of radius 2 is p·π·a² upward
    let pts: Vec<(f64, f64)> = (0..=8).map(|i| (0.25 * i as f64, 0.0)).collect();
    let disk = Mesh::meridian(&pts).unwrap();
    let p = Model::builder(&disk)
        .membrane("disk", "all", mooney(), 0.1)
        .fix("axis", &[Dof::R])
        .dead_pressure("all", 0.3)
        .build()
        .unwrap();
    let q = p.evaluate(&vec![0.0; p.n()], 1.0).unwrap().load;
    let lift: f64 = (0..disk.nodes.len())
        .filter_map(|n| p.equation(n, Dof::Z))
        .map(|e| q[e])
        .sum();
    // the frustum load is that of the whole circumference (Q = 2π q ∫ N r n ds)
    assert!(
        (lift - 0.3 * std::f64::consts::PI * 4.0).abs() <= 1e-12,
        "{lift}"
    );
    assert!(matches!(
        clamp(Model::builder(&mesh))
            .dead_pressure("all", f64::NAN)
            .build(),
        Err(BuildError::NonFinite { .. })
    ));
}

/// Volumes by set: the swept volume of a clamped sheet lifted to a piecewise-linear bump is the
/// volume under the bump, Σ A (w₀ + w₁ + w₂)/3; the enclosed volume of a closed meridian (a
/// cylinder of revolution, R = 1.5, H = 2) is πR²H; a set of the wrong kind is a typed error.
#[test]
fn volumes_by_set_are_exact() {
    let mesh = Mesh::<f64>::rectangle(4.0, 2.0, 4, 2).unwrap();
    let sheet = Model::builder(&mesh)
        .membrane("skin", "all", mooney(), 0.1)
        .fix("x0", &XYZ)
        .fix("x1", &XYZ)
        .fix("y0", &XYZ)
        .fix("y1", &XYZ)
        .build()
        .unwrap();
    let bump = |n: usize| {
        let p = mesh.position(n);
        p.x * (4.0 - p.x) * p.y * (2.0 - p.y) * (1.0 + 0.1 * p.x)
    };
    let u: Vec<f64> = sheet
        .dofs()
        .free
        .iter()
        .map(|&d| if d % 3 == 2 { bump(d / 3) } else { 0.0 })
        .collect();
    let exact: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|n| mesh.position(n));
            let area = 0.5 * (b - a).cross(&(c - a)).norm();
            area * t.iter().map(|&n| bump(n)).sum::<f64>() / 3.0
        })
        .sum();
    let swept = sheet.swept_volume("all", &u, 1.0).unwrap();
    assert!(
        exact > 1.0 && (swept - exact).abs() <= 1e-13 * exact,
        "{swept} vs {exact}"
    );
    let (r, h) = (1.5, 2.0);
    let mut pts: Vec<(f64, f64)> = (0..4).map(|i| (r * i as f64 / 4.0, h)).collect();
    pts.extend((0..=5).map(|i| (r, h - h * i as f64 / 5.0)));
    pts.extend((1..=4).map(|i| (r - r * i as f64 / 4.0, 0.0)));
    let can = Mesh::meridian(&pts).unwrap();
    let closed = Model::builder(&can)
        .membrane("can", "all", mooney(), 0.1)
        .fix("axis", &[Dof::R])
        .build()
        .unwrap();
    let v = closed.volume("all", &vec![0.0; closed.n()], 0.0).unwrap();
    let exact = std::f64::consts::PI * r * r * h;
    assert!((v - exact).abs() <= 1e-13 * exact, "{v} vs {exact}");
    assert!(matches!(
        sheet.volume("x0", &u, 1.0),
        Err(dualfem::model::ProblemError::Set(_))
    ));
}

/// The mesh's fields are public: sets named before the nodes or cells were cut index past
/// them. `validate` and `build` say so (found by the proptest of tests/no_panic.rs as panics).
#[test]
fn sets_past_edited_fields_are_errors_not_panics() {
    let square = || {
        Mesh::from_triangles(
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, 0.0],
            ],
            vec![[0, 1, 3], [0, 3, 2]],
        )
    };
    let mut mesh = square();
    mesh.add_node_set("s", vec![3]).unwrap();
    mesh.triangles.truncate(1);
    mesh.nodes.truncate(3);
    assert!(matches!(
        mesh.validate(),
        Err(MeshError::SetOutOfRange {
            kind: SetKind::Node,
            index: 3,
            count: 3,
            ..
        })
    ));
    let mut mesh = square();
    mesh.triangles.push([0, 1, 2]);
    mesh.add_cell_set("last", CellKind::Triangle, vec![2])
        .unwrap();
    mesh.triangles.pop();
    assert!(matches!(
        mesh.validate(),
        Err(MeshError::SetOutOfRange {
            kind: SetKind::Cell,
            index: 2,
            count: 2,
            ..
        })
    ));
    assert!(matches!(
        Model::builder(&mesh)
            .membrane("skin", "last", mooney(), 0.1)
            .build(),
        Err(BuildError::Mesh(MeshError::SetOutOfRange { index: 2, .. }))
    ));
    let mut mesh = square();
    mesh.triangles[1] = [0, 3, 7];
    assert!(matches!(
        mesh.select_boundary_edges("edge", |_| true),
        Err(MeshError::NodeOutOfRange { node: 7, .. })
    ));
}

/// Every output by set checks the state's length: a short or long `u` is a typed error, not
/// an index panic.
#[test]
fn outputs_of_a_state_of_the_wrong_length_are_typed_errors() {
    use dualfem::model::ProblemError;
    let mesh = Mesh::<f64>::rectangle(1.0, 1.0, 2, 2).unwrap();
    let problem = Model::builder(&mesh)
        .membrane("sheet", "all", mooney(), 0.1)
        .fix("x0", &XYZ)
        .fix("x1", &XYZ)
        .follower_pressure("all", 0.01)
        .build()
        .unwrap();
    let n = problem.n();
    for len in [0, n - 1, n + 1] {
        let u = vec![0.0; len];
        let wrong = |e: ProblemError| {
            e == ProblemError::Unknowns {
                expected: n,
                got: len,
            }
        };
        assert!(wrong(problem.displacement("all", &u, 1.0).unwrap_err()));
        assert!(wrong(problem.position("all", &u, 1.0).unwrap_err()));
        assert!(wrong(problem.reaction("x0", &u, 1.0).unwrap_err()));
        assert!(wrong(problem.volume("all", &u, 1.0).unwrap_err()));
        assert!(wrong(problem.swept_volume("all", &u, 1.0).unwrap_err()));
        assert!(wrong(problem.mass(1.0, &u, 1.0).unwrap_err()));
    }
    // the right length still works
    assert!(problem.mass(1.0, &vec![0.0; n], 1.0).is_ok());
}

/// A shell part on the builder: its section must fit the mesh and its cells must be cubic; a
/// section from the meridian's own geometry gives the sphere's normals; follower and dead
/// pressure differ only by the load stiffness at the reference state.
#[test]
fn shell_parts_are_checked_and_their_sections_follow_the_geometry() {
    use dualfem::model::PressureKind;
    use dualfem::shell::{LinearElastic, SectionError, ShellMeridian, ShellSection};
    let law = LinearElastic::new(4.5e5, 0.35).unwrap();
    let cap = ShellMeridian::<f64>::spherical(31.57, 2.5, 0.6, 4, 1.0, (4, 3)).unwrap();
    // the normals of the cubic interpolation of the nodes are the sphere's to the
    // interpolation error (4 elements over 0.6 rad: φ′′′′ h⁴ ≈ 1e-5)
    let from_nodes = ShellSection::from_geometry(&cap.mesh, 2.5, (4, 3)).unwrap();
    for (a, b) in from_nodes.normal.iter().zip(&cap.section.normal) {
        assert!((a - b).abs() < 1e-4, "{a} vs {b}");
    }
    // a section of the wrong length, a bad rule, a set of triangles, a membrane on cubics
    let mut short = cap.section.clone();
    short.thickness.pop();
    let err = Model::builder(&cap.mesh)
        .shell("cap", "all", law, &short)
        .build()
        .err()
        .expect("a short section");
    assert!(matches!(
        err,
        BuildError::Section {
            source: SectionError::Length {
                what: "thickness",
                ..
            },
            ..
        }
    ));
    let mut rule = cap.section.clone();
    rule.gauss = (0, 3);
    assert!(matches!(
        Model::builder(&cap.mesh)
            .shell("cap", "all", law, &rule)
            .build(),
        Err(BuildError::Section {
            source: SectionError::Shell(_),
            ..
        })
    ));
    let sheet = Mesh::<f64>::rectangle(1.0, 1.0, 1, 1).unwrap();
    let section = ShellSection {
        normal: vec![0.0; sheet.nodes.len()],
        thickness: vec![0.1; sheet.nodes.len()],
        gauss: (4, 3),
    };
    assert!(matches!(
        Model::builder(&sheet)
            .shell("s", "all", law, &section)
            .build(),
        Err(BuildError::WrongCells { call: "shell", .. })
    ));
    assert!(matches!(
        Model::builder(&cap.mesh)
            .membrane("m", "all", mooney(), 0.1)
            .build(),
        Err(BuildError::WrongCells {
            call: "membrane",
            ..
        })
    ));
    // a node's thickness made zero: the element is refused, naming the cell
    let mut thin = cap.section.clone();
    thin.thickness[5] = 0.0;
    assert!(matches!(
        Model::builder(&cap.mesh)
            .shell("cap", "all", law, &thin)
            .build(),
        Err(BuildError::Shell { cell: 1, .. })
    ));
    // no symmetry frames on a shell; a rotation is a component of its nodes
    assert!(matches!(
        Model::builder(&cap.mesh)
            .shell("cap", "all", law, &cap.section)
            .vertical_symmetry("edge", 0.3)
            .build(),
        Err(BuildError::NoSuchDof { .. })
    ));
    // follower and dead pressure: the same load at the reference state, the follower adds a
    // load stiffness
    let build = |kind| {
        Model::builder(&cap.mesh)
            .shell("cap", "all", law, &cap.section)
            .fix("apex", &[Dof::R, Dof::Rotation])
            .fix("edge", &[Dof::R, Dof::Z, Dof::Rotation])
            .pressure("all", -100.0, kind)
            .build()
            .unwrap()
    };
    let (follower, dead) = (build(PressureKind::Follower), build(PressureKind::Dead));
    let u = vec![0.0; follower.n()];
    let (ef, ed) = (
        follower.evaluate(&u, 1.0).unwrap(),
        dead.evaluate(&u, 1.0).unwrap(),
    );
    for (a, b) in ef.residual.iter().zip(&ed.residual) {
        assert!(
            (a - b).abs() < 1e-9 * ef.load.iter().fold(0.0f64, |m, x| m.max(x.abs())),
            "{a} vs {b}"
        );
    }
    // the two problems store their tangents on their own patterns: compare them dense
    let dense = |k: &dualfem::solve::Tangent<f64>| {
        let n = k.nrows();
        let mut d = vec![0.0; n * n];
        let k = k.as_ref();
        for j in 0..n {
            for p in k.col_ptr()[j]..k.col_ptr()[j + 1] {
                d[j * n + k.row_idx()[p]] += k.val()[p];
            }
        }
        d
    };
    let (kf, kd) = (dense(&ef.tangent), dense(&ed.tangent));
    let scale = kd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = kf
        .iter()
        .zip(&kd)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        diff > 1e-8 * scale,
        "the follower load adds a stiffness: {diff} of {scale}"
    );
}

/// The quarter of a 20 × 20 cm Mooney sheet (symmetry planes x = 0 and y = 0, the far edges
/// held in z), stretched by 20 % in both directions at its far edges — by grips (`grips`) or by
/// edge tractions — and with a follower pressure on its face; what is held and what ramps is
/// up to `pose`.
fn stretched_sheet(
    mesh: &Mesh<f64>,
    pose: impl FnOnce(ModelBuilder<'_, f64>) -> ModelBuilder<'_, f64>,
) -> dualfem::model::Problem<f64> {
    let b = Model::builder(mesh)
        .membrane("sheet", "all", mooney(), 0.127)
        .symmetry_plane("x0", [1.0, 0.0, 0.0])
        .symmetry_plane("y0", [0.0, 1.0, 0.0])
        .fix("x1", &[Dof::Z])
        .fix("y1", &[Dof::Z]);
    pose(b).build().unwrap()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// A prestress held while a pressure ramps (`ModelBuilder::held`): the prestress solved alone
/// first, then held at every λ while the pressure ramps from that state
/// (`load_control_from`), ends in the state of the same structure with both ramped together
/// (a hyperelastic membrane: one equilibrium at the full loads), to 1e-9 of the displacement,
/// for a prestretch by grips and by edge tractions. At λ = 0 the held problem is in equilibrium
/// in the prestressed state, and its load vector is the pressure's alone: q = −∂R/∂λ
/// (central differences, 1e-6) with the held loads outside it.
#[test]
fn a_held_prestress_then_a_ramped_pressure_ends_where_both_ramped_end() {
    use dualfem::solve::load_control_from;
    let mesh = Mesh::<f64>::rectangle(10.0, 10.0, 4, 4).unwrap();
    let p = 0.01;
    fn grips(b: ModelBuilder<'_, f64>) -> ModelBuilder<'_, f64> {
        b.prescribe("x1", Dof::X, 2.0).prescribe("y1", Dof::Y, 2.0)
    }
    fn tractions(b: ModelBuilder<'_, f64>) -> ModelBuilder<'_, f64> {
        b.edge_force("x1", [0.5, 0.0, 0.0])
            .edge_force("y1", [0.0, 0.5, 0.0])
    }
    type Pose = for<'a> fn(ModelBuilder<'a, f64>) -> ModelBuilder<'a, f64>;
    let opts = NewtonOptions::for_precision::<f64>();
    let ramp: Vec<f64> = (1..=4).map(|k| k as f64 / 4.0).collect();
    for (name, prestress) in [("grips", grips as Pose), ("tractions", tractions as Pose)] {
        let alone = stretched_sheet(&mesh, prestress);
        let stage1 = load_control(&alone, &ramp, &opts).unwrap();
        let prestressed = stage1.steps.last().unwrap().u.clone();
        assert!(
            max_abs(&prestressed) > 1.0,
            "{name}: the sheet is stretched"
        );
        let held = stretched_sheet(&mesh, |b| b.held(prestress).follower_pressure("all", p));
        assert_eq!(held.n(), alone.n(), "{name}: the same unknowns");
        // in equilibrium at λ = 0 in the prestressed state
        let start = held.evaluate(&prestressed, 0.0).unwrap();
        assert!(
            max_abs(&start.residual) <= 1e-9 * start.internal_magnitude,
            "{name}: residual {} at the start of the held path",
            max_abs(&start.residual)
        );
        let short = load_control_from(&held, vec![0.0; 3], 0.0, &ramp, &opts);
        assert!(
            short.is_err_and(|e| e.converged.steps.is_empty()),
            "{name}: a start state of the wrong length is the path's error"
        );
        let stage2 = load_control_from(&held, prestressed, 0.0, &ramp, &opts).unwrap();
        let last = stage2.steps.last().unwrap();
        let both = stretched_sheet(&mesh, |b| prestress(b).follower_pressure("all", p));
        let steps: Vec<f64> = (1..=8).map(|k| k as f64 / 8.0).collect();
        let together = load_control(&both, &steps, &opts).unwrap();
        let reference = &together.steps.last().unwrap().u;
        let diff: Vec<f64> = last.u.iter().zip(reference).map(|(a, b)| a - b).collect();
        assert!(
            max_abs(&diff) <= 1e-9 * max_abs(reference),
            "{name}: {} apart of {}",
            max_abs(&diff),
            max_abs(reference)
        );
        let w = held.displacement("x0", &last.u, 1.0).unwrap();
        assert!(
            w.iter().any(|d| d[2] > 0.1),
            "{name}: the pressure inflated it"
        );
        // q = −∂R/∂λ at a state on the held path, and only the pressure's
        let mid = &stage2.steps[1];
        let q = held.evaluate(&mid.u, mid.lambda).unwrap().load;
        let h = 1e-4;
        let (rp, rm) = (
            held.evaluate(&mid.u, mid.lambda + h).unwrap().residual,
            held.evaluate(&mid.u, mid.lambda - h).unwrap().residual,
        );
        let fd: Vec<f64> = rp
            .iter()
            .zip(&rm)
            .map(|(a, b)| -(a - b) / (2.0 * h))
            .collect();
        let err: Vec<f64> = q.iter().zip(&fd).map(|(a, b)| a - b).collect();
        assert!(
            max_abs(&err) <= 1e-6 * max_abs(&q),
            "{name}: q against −∂R/∂λ"
        );
        if name == "tractions" {
            // nothing prescribed: the load vector is the pressure's, bit for bit
            let pressure_only = stretched_sheet(&mesh, |b| b.follower_pressure("all", p));
            let q_p = pressure_only.evaluate(&mid.u, mid.lambda).unwrap().load;
            assert_eq!(q, q_p, "{name}: held loads stay out of q");
        }
    }
}

/// A follower pressure held beside a ramped one on the same cells acts as p_held + λ·p: residual
/// and tangent (load stiffness included) are those of the single pressure p_held + λ·p, and the
/// load vector is the ramped pressure's share of it. A ramped and a held prescription of one
/// dof (λ·ū against ū) is a conflict, named.
#[test]
fn a_held_pressure_adds_to_the_ramped_one() {
    let mesh = Mesh::<f64>::rectangle(4.0, 2.0, 4, 2).unwrap();
    let (held_p, ramped_p, lambda) = (0.3, 0.2, 0.6);
    fn clamp(b: ModelBuilder<'_, f64>) -> ModelBuilder<'_, f64> {
        b.membrane("skin", "all", mooney(), 0.1)
            .fix("x0", &XYZ)
            .fix("x1", &XYZ)
            .fix("y0", &XYZ)
            .fix("y1", &XYZ)
    }
    let both = clamp(Model::builder(&mesh))
        .held(|b| b.follower_pressure("all", held_p))
        .follower_pressure("all", ramped_p)
        .build()
        .unwrap();
    let total = held_p + lambda * ramped_p;
    let single = clamp(Model::builder(&mesh))
        .follower_pressure("all", total)
        .build()
        .unwrap();
    let u: Vec<f64> = (0..both.n())
        .map(|i| 0.05 * (((i * 5) % 11) as f64 - 5.0) / 5.0)
        .collect();
    let (a, b) = (
        both.evaluate(&u, lambda).unwrap(),
        single.evaluate(&u, 1.0).unwrap(),
    );
    let scale = max_abs(&b.residual);
    for (x, y) in a.residual.iter().zip(&b.residual) {
        assert!((x - y).abs() <= 1e-13 * scale, "{x} against {y}");
    }
    let kscale = max_abs(b.tangent.val());
    for (x, y) in a.tangent.val().iter().zip(b.tangent.val()) {
        assert!((x - y).abs() <= 1e-13 * kscale);
    }
    let unloaded = clamp(Model::builder(&mesh)).build().unwrap();
    let k0 = unloaded.evaluate(&u, lambda).unwrap().tangent;
    let stiffening = a
        .tangent
        .val()
        .iter()
        .zip(k0.val())
        .map(|(x, y)| (x - y).abs());
    assert!(
        stiffening.fold(0.0, f64::max) > 1e-3 * kscale,
        "the load stiffness is there"
    );
    for (x, y) in a.load.iter().zip(&b.load) {
        assert!((x - y * ramped_p / total).abs() <= 1e-13 * max_abs(&b.load));
    }
    let conflict = Model::builder(&mesh)
        .membrane("skin", "all", mooney(), 0.1)
        .fix("x0", &XYZ)
        .prescribe("x1", Dof::X, 0.1)
        .held(|b| b.prescribe("x1", Dof::X, 0.1))
        .build();
    assert!(
        matches!(&conflict, Err(BuildError::RampedAndHeld { dof: Dof::X, ramped_set, held_set, .. })
            if ramped_set == "x1" && held_set == "x1"),
        "{:?}",
        conflict.err()
    );
}
