//! Bad input gets a typed error, never a panic or a NaN; failed paths keep their converged part.
//!
//! Structures are posed through the model builder; the errors of hand-built discrete models
//! (indices out of range, a thickness edited past the constructor, parts that do not fit) are
//! checked beside the discrete code, in `src/discrete/tests.rs`.
use dualfem::material::{MaterialError, Mooney, NeoHookean};
use dualfem::membrane::mesh::{Meridian, TriMesh};
use dualfem::membrane::{Tri3, Tri3Error};
use dualfem::mesh::Mesh;
use dualfem::model::{BuildError, Dof, ElementError, Model, Problem, XYZ};
use dualfem::parts::PartsError;
use dualfem::solve::linear::LinearError;
use dualfem::solve::{
    arc_length, load_control, ArcLengthOptions, Equilibrium, Evolution, LinearSolver,
    NewtonOptions, SolveError, Step,
};
use nalgebra::Vector3;

#[test]
fn non_positive_material_constants_are_refused() {
    assert!(matches!(
        Mooney::new(-1.0, 0.1),
        Err(MaterialError::NonPositive { name: "C1", .. })
    ));
    assert!(matches!(
        Mooney::new(1.0, -0.1),
        Err(MaterialError::NonPositive { name: "C2", .. })
    ));
    assert!(matches!(
        NeoHookean::new(0.0),
        Err(MaterialError::NonPositive { .. })
    ));
    assert!(matches!(
        NeoHookean::new(f64::NAN),
        Err(MaterialError::NonPositive { .. })
    ));
}

#[test]
fn degenerate_reference_triangle_is_named() {
    let mesh = TriMesh::<f64> {
        nodes: vec![
            Vector3::zeros(),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ],
        triangles: vec![[0, 1, 3], [0, 1, 2]],
    };
    match mesh.elements(0.1) {
        Err((1, Tri3Error::Degenerate { .. })) => {}
        other => panic!("expected element 1 degenerate, got {:?}", other.map(|_| ())),
    }
}

#[test]
fn collapsed_triangle_is_an_error_not_nan() {
    let t = Tri3::new(
        [
            Vector3::zeros(),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ],
        0.1,
    )
    .unwrap();
    let m = Mooney::new(1.75, 0.15).unwrap();
    // all three nodes on a line: det C = 0
    let x = nalgebra::SVector::<f64, 9>::from_row_slice(&[0., 0., 0., 1., 0., 0., 2., 0., 0.]);
    let xr = nalgebra::SVector::<f64, 9>::from_row_slice(&[0., 0., 0., 1., 0., 0., 0., 1., 0.]);
    let u = x - xr;
    assert!(matches!(
        t.force_and_stiffness(&m, &xr, &u),
        Err(Tri3Error::Collapsed { .. })
    ));
    assert!(matches!(
        t.force_and_stiffness_ad(&m, &xr, &u),
        Err(Tri3Error::Collapsed { .. })
    ));
}

#[test]
fn assembled_model_names_the_failing_element() {
    let mesh = Mesh::<f64>::rectangle(1.0, 1.0, 2, 2).unwrap();
    let problem = Model::builder(&mesh)
        .membrane("sheet", "all", Mooney::new(1.0, 0.1).unwrap(), 0.1)
        .build()
        .unwrap();
    // squash node 4 (the centre) onto node 0 → the triangles around it collapse
    assert_eq!(mesh.position(4), Vector3::new(0.5, 0.5, 0.0));
    let mut u = vec![0.0; problem.n()];
    u[problem.equation(4, Dof::X).unwrap()] = -0.5;
    u[problem.equation(4, Dof::Y).unwrap()] = -0.5;
    match problem.evaluate(&u, 0.0) {
        Err(PartsError::Element {
            part,
            source: e @ ElementError::Kernel { element, .. },
        }) => {
            assert_eq!(part, "sheet");
            assert!(element < 8);
            assert!(matches!(
                e.downcast_ref::<Tri3Error>(),
                Some(Tri3Error::Collapsed { .. })
            ));
        }
        other => panic!("expected a collapsed element, got {:?}", other.err()),
    }
}

#[test]
fn unconstrained_model_reports_a_singular_tangent() {
    // a stretched sheet with no supports at all: rigid-body modes make K singular
    let mesh = Mesh::<f64>::rectangle(1.0, 1.0, 2, 2).unwrap();
    let problem = Model::builder(&mesh)
        .membrane("sheet", "all", Mooney::new(1.0, 0.1).unwrap(), 0.1)
        .follower_pressure("all", 0.1)
        .build()
        .unwrap();
    assert_eq!(problem.n(), problem.n_dofs(), "nothing held");
    // rigid-body modes: the tangent at the start is singular and the solver says so
    let ev = problem.evaluate(&vec![0.0; problem.n()], 1.0).unwrap();
    let mut lin = LinearSolver::new();
    let res = lin
        .factor(ev.tangent.as_ref(), true)
        .and_then(|f| f.solve(&ev.load));
    assert!(
        matches!(res, Err(LinearError::Singular { .. })),
        "{:?}",
        res.map(|_| ())
    );
}

/// A quarter meridian of a neo-Hookean balloon (radius 10, thickness 0.1, C₁ = `c1`) of `n`
/// frusta from the pole to the equator, the pole on the axis, the equator held in z, follower
/// pressure `p`.
fn balloon(n: usize, c1: f64, p: f64) -> Problem<f64> {
    let pts: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let th = std::f64::consts::FRAC_PI_2 * i as f64 / n as f64;
            (10.0 * th.sin(), 10.0 * th.cos())
        })
        .collect();
    let mesh = Mesh::meridian(&pts).unwrap();
    assert_eq!(mesh.node_set("axis").unwrap(), [0]);
    Model::builder(&mesh)
        .membrane("balloon", "all", NeoHookean::new(c1).unwrap(), 0.1)
        .fix("axis", &[Dof::R])
        .fix("end", &[Dof::Z])
        .follower_pressure("all", p)
        .build()
        .unwrap()
}

#[test]
fn divergence_keeps_the_converged_part_of_the_path() {
    // a neo-Hookean balloon has a pressure maximum: load control past it cannot converge
    let n = 8;
    let c1 = 1.0;
    let p_max = 4.0 * 0.1 * c1 / 10.0 * 0.62; // closed-form maximum ≈ 0.62 · 4HC₁/R at λ = 7^(1/6)
    let asm = balloon(n, c1, p_max);
    assert_eq!(asm.n(), 2 * (n + 1) - 2);
    let loads = [0.3, 0.6, 0.9, 1.2, 1.5];
    let err = load_control(&asm, &loads, &NewtonOptions::for_precision::<f64>())
        .expect_err("no equilibrium above the maximum");
    assert_eq!(
        err.converged.steps.len(),
        3,
        "the three loads below the maximum converge and are kept"
    );
    assert!(err
        .converged
        .steps
        .iter()
        .all(|s| s.u.iter().all(|x| x.is_finite())));
    match err.source {
        SolveError::NotConverged { history, .. } => assert!(!history.is_empty()),
        SolveError::Diverged { history, .. } => assert!(!history.is_empty()),
        SolveError::Model(_) => {}
        other => panic!("unexpected {other}"),
    }
    // arc length passes the same maximum
    let equator = asm.equation(n, Dof::R).unwrap();
    let stop = |s: &Step<f64>| s.u[equator] > 10.0;
    let path = arc_length(&asm, &ArcLengthOptions::new(0.1, 10.0, &stop)).unwrap();
    assert!(path.steps.iter().any(|s| s.lambda < 0.9) && path.critical.len() == 1);
}

#[test]
fn shell_gauss_rule_meridian_and_inverted_state_are_typed_errors() {
    use dualfem::model::Dof;
    use dualfem::shell::{LinearElastic, Shell4, ShellError, ShellMeridian, ShellNode};
    let node = |phi: f64| ShellNode {
        r: 30.0 * phi.sin(),
        z: 30.0 * phi.cos(),
        theta: std::f64::consts::FRAC_PI_2 - phi,
        h: 2.5,
    };
    let nodes = [0.30, 0.32, 0.34, 0.36].map(node);
    // a Gauss rule outside the implemented 1 … MAX_POINTS is refused, not silently replaced
    let max = dualfem::quadrature::MAX_POINTS;
    for (a, b) in [(0, 3), (max + 1, 3), (4, 0), (4, max + 3)] {
        assert_eq!(
            Shell4::new(nodes, a, b).err(),
            Some(ShellError::GaussRule { n_xi: a, n_eta: b })
        );
    }
    // meridians of no or the wrong number of points, a cap of no elements
    for nn in [0, 1, 3, 5] {
        let pts: Vec<ShellNode<f64>> = (0..nn).map(|k| node(0.3 + 0.01 * k as f64)).collect();
        assert!(matches!(
            ShellMeridian::from_nodes(&pts, (4, 3)),
            Err(ShellError::Meridian { nodes }) if nodes == nn
        ));
    }
    assert!(matches!(
        ShellMeridian::<f64>::spherical(31.57, 2.5, 0.6, 0, 1.0, (4, 3)),
        Err(ShellError::Meridian { .. })
    ));
    // a current state that turns the element inside out or across the axis
    let el = Shell4::new(nodes, 4, 3).unwrap();
    let mut q = nalgebra::SVector::<f64, 12>::zeros();
    assert!(el.check_current(&q).is_ok());
    for i in 0..4 {
        q[3 * i] = -2.0 * nodes[i].r; // mirrored through the axis: r < 0
    }
    assert!(matches!(
        el.check_current(&q),
        Err(ShellError::Inverted { .. })
    ));
    let mut q = nalgebra::SVector::<f64, 12>::zeros();
    q[9] = -(nodes[3].r - nodes[0].r) * 2.0; // last node pulled back past the first
    q[10] = -(nodes[3].z - nodes[0].z) * 2.0;
    assert!(matches!(
        el.check_current(&q),
        Err(ShellError::Inverted { .. })
    ));
    // through assembly: a typed element error naming the element, no NaN
    let cap = ShellMeridian::<f64>::spherical(31.57, 2.5, 0.6, 2, 1.0, (4, 3)).unwrap();
    let problem = Model::builder(&cap.mesh)
        .shell(
            "cap",
            "all",
            LinearElastic::new(4.5e5, 0.35).unwrap(),
            &cap.section,
        )
        .fix("apex", &[Dof::R, Dof::Rotation])
        .fix("edge", &[Dof::R, Dof::Z, Dof::Rotation])
        .follower_pressure("all", -1.0)
        .build()
        .unwrap();
    let mut u = vec![0.0; problem.n()];
    for (i, &d) in problem.dofs().free.iter().enumerate() {
        if d % 3 == 0 {
            u[i] = -2.0 * problem.reference()[d] - 1.0;
        }
    }
    let err = problem.evaluate(&u, 1.0).err().expect("an inverted shell");
    let dualfem::parts::PartsError::Element { source: err, .. } = err else {
        panic!("an element error, got {err}")
    };
    assert!(err.element().is_some());
    assert!(matches!(
        err.downcast_ref::<ShellError>(),
        Some(ShellError::Inverted { .. })
    ));
}

#[test]
fn exact_solutions_refuse_invalid_constants() {
    use dualfem::exact::{balloon_pressure_maximum, ExactError};
    for (c1, c2) in [(0.0, 0.1), (-1.0, 0.0), (1.0, -0.1), (f64::NAN, 0.0)] {
        assert!(matches!(
            balloon_pressure_maximum(c1, c2, 10.0, 0.1),
            Err(ExactError::InvalidInput { .. })
        ));
    }
    assert!(balloon_pressure_maximum(1.0, 0.1, 10.0, 0.1).is_ok());
}

/// The mesh of `bad_input`'s sheet: a 2 × 2 rectangle with node 0 (the corner at the origin)
/// named `corner`.
fn sheet_mesh() -> Mesh<f64> {
    let mut mesh = Mesh::<f64>::rectangle(1.0, 1.0, 2, 2).unwrap();
    assert_eq!(mesh.position(0), Vector3::zeros());
    mesh.add_node_set("corner", vec![0]).unwrap();
    mesh
}

/// The sheet of `bad_input`'s other tests: Mooney triangles of thickness 0.1 and the law
/// `law`, the corner held, follower pressure p.
fn sheet(mesh: &Mesh<f64>, law: Mooney<f64>, pressure: f64) -> Result<Problem<f64>, BuildError> {
    Model::builder(mesh)
        .membrane("sheet", "all", law, 0.1)
        .fix("corner", &XYZ)
        .follower_pressure("all", pressure)
        .build()
}

#[test]
fn membrane_thickness_zero_negative_or_nan_is_refused() {
    use dualfem::membrane::{Axisym2, Axisym2Error, Bar2, Bar2Error};
    use nalgebra::SVector;
    let tri = [
        Vector3::zeros(),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, 1.0, 0.0),
    ];
    let mesh = TriMesh::<f64>::rectangle(1.0, 1.0, 1, 1).unwrap();
    let pts = vec![(1.0, 0.0), (2.0, 0.0), (3.0, 0.0)];
    // and through the builder, each named by part and cell
    let mut sheet = Mesh::<f64>::rectangle(1.0, 1.0, 1, 1).unwrap();
    sheet.add_segments_on("stiffener", "y1").unwrap();
    let meridian = Mesh::<f64>::meridian(&pts).unwrap();
    let mooney = Mooney::new(1.0, 0.1).unwrap();
    let steel = dualfem::material::Hookean::new(2.1e6, 0.3).unwrap();
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY, -0.0] {
        let is_h = |t: f64| t == h || (t.is_nan() && h.is_nan());
        assert!(
            matches!(Tri3::new(tri, h), Err(Tri3Error::Thickness { thickness }) if is_h(thickness))
        );
        assert!(matches!(
            Tri3::with_direction(tri, h, Vector3::new(1.0, 0.0, 0.0)),
            Err(Tri3Error::Thickness { .. })
        ));
        assert!(matches!(
            Axisym2::new(SVector::<f64, 4>::new(1.0, 0.0, 2.0, 0.0), h),
            Err(Axisym2Error::Thickness { .. })
        ));
        assert!(matches!(
            Meridian::new(pts.clone(), h),
            Err(Axisym2Error::Thickness { .. })
        ));
        assert!(matches!(
            mesh.elements(h),
            Err((0, Tri3Error::Thickness { .. }))
        ));
        // bars: the cross-section area plays the thickness's part
        assert!(matches!(
            Bar2::new([Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)], h),
            Err(Bar2Error::Area { .. })
        ));
        assert!(matches!(
            Model::builder(&sheet).membrane("skin", "all", mooney, h).build().err(),
            Some(BuildError::Triangle { part, cell: 0, source: Tri3Error::Thickness { .. } })
                if part == "skin"
        ));
        assert!(matches!(
            Model::builder(&meridian).membrane("chain", "all", mooney, h).build().err(),
            Some(BuildError::Frustum { part, cell: 0, source: Axisym2Error::Thickness { .. } })
                if part == "chain"
        ));
        assert!(matches!(
            Model::builder(&sheet)
                .membrane("skin", "all", mooney, 0.1)
                .bars("stiffener", "stiffener", steel, h)
                .build()
                .err(),
            Some(BuildError::Bar { part, cell: 0, source: Bar2Error::Area { .. } })
                if part == "stiffener"
        ));
    }
}

#[test]
fn mass_density_zero_negative_or_nan_is_refused() {
    use dualfem::dynamics::ModalError;
    use dualfem::membrane::mass::{
        axisym2_mass, axisym2_mass_closed_form, tri3_mass, tri3_mass_closed_form,
    };
    use dualfem::membrane::Axisym2;
    use dualfem::model::{DensityError, ProblemError};
    use nalgebra::SVector;
    let tri = Tri3::new(
        [
            Vector3::zeros(),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ],
        0.1,
    )
    .unwrap();
    let fr = Axisym2::new(SVector::<f64, 4>::new(1.0, 0.0, 2.0, 0.0), 0.1).unwrap();
    let mesh = sheet_mesh();
    let problem = sheet(&mesh, Mooney::new(1.0, 0.1).unwrap(), 0.0).unwrap();
    let u = vec![0.0; problem.n()];
    for rho in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let is_rho = |d: f64| d == rho || (d.is_nan() && rho.is_nan());
        let bad = |e: Result<(), DensityError>| matches!(e, Err(DensityError { density }) if is_rho(density));
        assert!(bad(tri3_mass(&tri, rho).map(|_| ())));
        assert!(bad(tri3_mass_closed_form(&tri, rho).map(|_| ())));
        assert!(bad(axisym2_mass(&fr, rho).map(|_| ())));
        assert!(bad(axisym2_mass_closed_form(&fr, rho).map(|_| ())));
        assert!(matches!(
            problem.mass(rho, &u, 0.0),
            Err(ProblemError::Modal(ModalError::NonPositiveDensity { density })) if is_rho(density)
        ));
    }
    assert!(tri3_mass(&tri, 1.0).is_ok() && problem.mass(1.0, &u, 0.0).is_ok());
}

#[test]
fn material_constants_are_read_through_accessors_of_validated_laws() {
    use dualfem::material::{Fabric, Hookean};
    let m = Mooney::new(1.75, 0.15).unwrap();
    assert_eq!((m.c1(), m.c2()), (1.75, 0.15));
    assert_eq!(NeoHookean::new(2.0).unwrap().c(), 2.0);
    let h = Hookean::new(7e5, 0.33).unwrap();
    assert_eq!((h.young(), h.nu()), (7e5, 0.33));
    for (e, nu) in [
        (0.0, 0.3),
        (-1.0, 0.3),
        (f64::NAN, 0.3),
        (1.0, 0.5),
        (1.0, f64::NAN),
    ] {
        assert!(Hookean::new(e, nu).is_err(), "E = {e}, nu = {nu}");
    }
    let f: Fabric<f64> = Fabric::new((1e4, 0.3), (1e5, 0.3), 0.4, 0.5).unwrap();
    assert_eq!(f.angle(), 0.5);
    assert!(f.mean().iter().all(|v| v.is_finite() && *v > 0.0));
    assert!(Fabric::new((1e4, 0.3), (1e5, 0.3), 0.4, f64::NAN).is_err());
    assert!(Fabric::new((1e4, 0.3), (1e5, 0.3), 1.5, 0.0).is_err());
}

#[test]
fn degenerate_mesh_requests_are_mesh_errors() {
    use dualfem::membrane::mesh::MeshError;
    let count = |r: Result<TriMesh<f64>, MeshError>, name: &str| matches!(r, Err(MeshError::Count { name: n, .. }) if n == name);
    let size = |r: Result<TriMesh<f64>, MeshError>| matches!(r, Err(MeshError::BadSize { .. }));
    // spokes: fewer than two rings, no segments, more than a full turn, bad radius
    assert!(count(TriMesh::spokes(10.0, 1, 0), "rings"));
    assert!(count(TriMesh::spokes(10.0, 1, 1), "rings"));
    assert!(count(TriMesh::spokes(10.0, 0, 4), "segments"));
    assert!(count(TriMesh::spokes(10.0, 13, 4), "segments"));
    for a in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(size(TriMesh::spokes(a, 1, 4)));
        assert!(size(TriMesh::sector(a, 1.0, 2, 1)));
        assert!(size(TriMesh::sector(1.0, a, 2, 1)));
        assert!(size(TriMesh::rectangle(a, 1.0, 2, 2)));
    }
    assert!(
        size(TriMesh::sector(1.0, 7.0, 2, 1)),
        "more than a full turn"
    );
    assert!(count(TriMesh::sector(1.0, 1.0, 0, 1), "rings"));
    assert!(count(TriMesh::sector(1.0, 1.0, 2, 0), "m"));
    assert!(matches!(
        TriMesh::<f64>::rectangle(1.0, 1.0, 0, 2),
        Err(MeshError::NoCells { .. })
    ));
    // the valid ones still mesh: the paper's 8 triangles per segment, 2 rings band the pole
    assert_eq!(
        TriMesh::<f64>::spokes(10.0, 1, 4).unwrap().triangles.len(),
        8
    );
    assert_eq!(
        TriMesh::<f64>::spokes(10.0, 12, 2).unwrap().triangles.len(),
        48
    );
    assert_eq!(
        TriMesh::<f64>::sector(1.0, 1.0, 2, 1)
            .unwrap()
            .triangles
            .len(),
        4
    );
    // a triangle naming a node that does not exist
    let mesh = TriMesh::<f64> {
        nodes: vec![Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)],
        triangles: vec![[0, 1, 2]],
    };
    assert!(matches!(
        mesh.elements(0.1),
        Err((0, Tri3Error::Node { node: 2, nodes: 2 }))
    ));
}

#[test]
fn meridian_of_no_or_one_point_and_gauss_rules_out_of_range_are_refused() {
    use dualfem::membrane::Axisym2Error;
    use dualfem::quadrature::{gauss_legendre, GaussRuleError, MAX_POINTS};
    for pts in [vec![], vec![(1.0, 0.0)]] {
        let n = pts.len();
        assert!(matches!(
            Meridian::<f64>::new(pts, 0.1),
            Err(Axisym2Error::Meridian { points }) if points == n
        ));
    }
    // no silent fallback to another rule
    for n in [0, MAX_POINTS + 1, 100] {
        assert_eq!(
            gauss_legendre::<f64>(n).err(),
            Some(GaussRuleError { points: n })
        );
    }
    for n in 1..=MAX_POINTS {
        let rule = gauss_legendre::<f64>(n).unwrap();
        assert_eq!(rule.len(), n);
        let total: f64 = rule.points().map(|(_, w)| w).sum();
        assert!((total - 2.0).abs() < 1e-14, "{n}: weights sum to {total}");
    }
}

#[test]
fn out_of_range_indices_are_assembly_errors_not_panics() {
    use dualfem::assemble::AssemblyError;
    use dualfem::mesh::{MeshError, SetKind};
    use dualfem::model::DofMap;
    use dualfem::parts::bar_elements;
    assert!(matches!(
        DofMap::new(4, &[(4usize, 0.0f64)]),
        Err(AssemblyError::ConstraintOutOfRange { dof: 4, .. })
    ));
    // the same dof held at two displacements; the same one twice is fine
    assert!(matches!(
        DofMap::new(4, &[(1usize, 0.0f64), (1, 0.5)]),
        Err(AssemblyError::ConflictingConstraint { dof: 1, .. })
    ));
    assert_eq!(
        DofMap::new(4, &[(1usize, 0.5f64), (1, 0.5)]).unwrap().free,
        [0, 2, 3]
    );
    // a support on a node the mesh does not have
    let mut mesh = sheet_mesh();
    let nodes = mesh.nodes.len();
    assert!(matches!(
        mesh.add_node_set("beyond", vec![nodes]),
        Err(MeshError::SetOutOfRange { kind: SetKind::Node, index, .. }) if index == nodes
    ));
    // non-finite inputs are named before anything is built
    let mooney = Mooney::new(1.0, 0.1).unwrap();
    assert!(matches!(
        sheet(&mesh, mooney, f64::NAN).err(),
        Some(BuildError::NonFinite {
            what: "pressure",
            ..
        })
    ));
    assert!(matches!(
        Model::builder(&mesh)
            .membrane("sheet", "all", mooney, 0.1)
            .fix("corner", &XYZ)
            .prescribe("x1", Dof::X, f64::INFINITY)
            .build()
            .err(),
        Some(BuildError::NonFinite {
            what: "prescribed displacement",
            ..
        })
    ));
    // a displacement vector of the wrong length
    let problem = sheet(&mesh, mooney, 0.1).unwrap();
    assert!(matches!(
        problem.evaluate(&[0.0; 3], 1.0).err(),
        Some(PartsError::Element {
            source: ElementError::Unknowns { got: 3, .. },
            ..
        })
    ));
    assert!(matches!(
        problem.nodal_forces(&[0.0; 3], 1.0).err(),
        Some(PartsError::Element {
            source: ElementError::Unknowns { got: 3, .. },
            ..
        })
    ));
    // a bar between nodes that do not exist
    let nodes = [Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)];
    assert!(matches!(
        bar_elements("stringer", &nodes, &[[0, 1], [1, 2]], 0.5).err(),
        Some(PartsError::Node {
            element: 1,
            node: 2,
            nodes: 2,
            ..
        })
    ));
}

#[test]
fn nan_in_the_tangent_is_non_finite_not_singular() {
    use faer::sparse::{SparseColMat, Triplet};
    let k = |v: f64| {
        SparseColMat::<usize, f64>::try_new_from_triplets(
            2,
            2,
            &[
                Triplet::new(0, 0, 2.0),
                Triplet::new(1, 1, v),
                Triplet::new(0, 1, 0.5),
                Triplet::new(1, 0, 0.5),
            ],
        )
        .unwrap()
    };
    let mut lin = LinearSolver::new();
    for v in [f64::NAN, f64::INFINITY] {
        let m = k(v);
        for sym in [true, false] {
            assert!(matches!(
                lin.factor(m.as_ref(), sym).err(),
                Some(LinearError::NonFinite {
                    what: "matrix",
                    index: 1
                })
            ));
        }
        assert!(matches!(
            lin.factor_symmetric(m.as_ref()).err(),
            Some(LinearError::NonFinite { what: "matrix", .. })
        ));
    }
    let m = k(3.0);
    let f = lin.factor(m.as_ref(), true).unwrap();
    assert!(matches!(
        f.solve(&[1.0, f64::NAN]),
        Err(LinearError::NonFinite {
            what: "right-hand side",
            index: 1
        })
    ));
    assert!(f.solve(&[1.0, 1.0]).unwrap().iter().all(|x| x.is_finite()));
    // through a model: constants so large that the element arithmetic overflows (∞ · 0 in
    // the load of the supports): reported as non-finite, not as a singular tangent
    let mesh = sheet_mesh();
    let asm = sheet(&mesh, Mooney::new(1e308, 1e308).unwrap(), 0.1).unwrap();
    let err = load_control(&asm, &[0.5], &NewtonOptions::for_precision::<f64>()).unwrap_err();
    assert!(
        matches!(
            err.source,
            SolveError::NonFinite { .. } | SolveError::Linear(LinearError::NonFinite { .. })
        ),
        "{}",
        err.source
    );
}

/// A problem whose residual turns NaN above a load factor (as an overflowing law or a NaN input
/// would make it): every solver must say so, keeping what converged below it.
struct NanAbove<'a, S> {
    inner: &'a S,
    lambda: f64,
}

impl<S: Equilibrium<f64>> Equilibrium<f64> for NanAbove<'_, S> {
    type Error = S::Error;
    fn n(&self) -> usize {
        self.inner.n()
    }
    fn evaluate(
        &self,
        u: &[f64],
        lambda: f64,
    ) -> Result<dualfem::solve::Evaluation<f64>, S::Error> {
        let mut ev = self.inner.evaluate(u, lambda)?;
        if lambda > self.lambda {
            ev.residual[0] = f64::NAN;
        }
        Ok(ev)
    }
    fn metric(&self) -> Option<&dualfem::solve::Tangent<f64>> {
        self.inner.metric()
    }
}

impl<S: Evolution<f64>> Evolution<f64> for NanAbove<'_, S> {
    type History = S::History;
    fn initial_history(&self) -> S::History {
        self.inner.initial_history()
    }
    fn evaluate_step(
        &self,
        u: &[f64],
        lambda: f64,
        history: &S::History,
        dt: f64,
    ) -> Result<dualfem::solve::Evaluation<f64>, S::Error> {
        let mut ev = self.inner.evaluate_step(u, lambda, history, dt)?;
        if lambda > self.lambda {
            ev.residual[0] = f64::INFINITY;
        }
        Ok(ev)
    }
    fn advance(
        &self,
        u: &[f64],
        lambda: f64,
        history: &S::History,
        dt: f64,
    ) -> Result<S::History, S::Error> {
        self.inner.advance(u, lambda, history, dt)
    }
}

#[test]
fn nan_residual_is_a_typed_error_in_every_solver_and_the_converged_part_is_kept() {
    use dualfem::scenes::creep;
    use dualfem::solve::{integrate, IntegrateError, LoadHistory, Scheme, TimeOptions};
    // the inflated neo-Hookean balloon of `divergence_keeps_the_converged_part_of_the_path`
    let asm = balloon(8, 1.0, 0.01);
    let sys = NanAbove {
        inner: &asm,
        lambda: 0.5,
    };
    let opts = NewtonOptions::for_precision::<f64>();
    // Newton at a NaN state
    let mut lin = LinearSolver::new();
    assert!(matches!(
        dualfem::solve::newton(&sys, &mut lin, vec![0.0; sys.n()], 0.6, &opts).err(),
        Some(SolveError::NonFinite {
            what: "residual",
            index: 0,
            ..
        })
    ));
    // load control keeps the two loads below 0.5
    let err = load_control(&sys, &[0.2, 0.4, 0.6, 0.8], &opts).unwrap_err();
    assert_eq!(err.converged.steps.len(), 2);
    assert!(
        matches!(err.source, SolveError::NonFinite { .. }),
        "{}",
        err.source
    );
    // arc length cuts its step at the NaN, then reports it with the path below 0.5
    let stop = |_: &Step<f64>| false;
    let mut aopts = ArcLengthOptions::new(0.1, 10.0, &stop);
    aopts.max_steps = 200;
    let err = arc_length(&sys, &aopts).unwrap_err();
    assert!(
        matches!(err.source, SolveError::NonFinite { .. }),
        "{}",
        err.source
    );
    assert!(!err.converged.steps.is_empty());
    assert!(err
        .converged
        .steps
        .iter()
        .all(|s| s.lambda <= 0.5 && s.u.iter().all(|x| x.is_finite())));
    // time integration: a typed error, not a snap; the points before the NaN are kept
    let (cap, _) = creep::window::<f64>(6, (4, 3)).unwrap();
    let csys = NanAbove {
        inner: &cap,
        lambda: 500.0,
    };
    let load =
        LoadHistory::new(vec![(0.0, 0.0), (0.0, 400.0), (10.0, 400.0), (20.0, 800.0)]).unwrap();
    for scheme in [Scheme::Newton, Scheme::Paper] {
        let mut topts = TimeOptions::new(scheme, 30.0);
        topts.jump_increments = 2;
        match integrate(&csys, &load, &topts) {
            Err(IntegrateError::Solve(e)) => {
                assert!(
                    matches!(
                        e.source,
                        SolveError::NonFinite { .. }
                            | SolveError::Linear(LinearError::NonFinite { .. })
                    ),
                    "{scheme:?}: {}",
                    e.source
                );
                assert!(e.converged.points.len() > 2, "{scheme:?}");
                assert!(
                    e.converged.snaps.is_empty(),
                    "{scheme:?}: a NaN is not a snap"
                );
                assert!(e
                    .converged
                    .points
                    .iter()
                    .all(|p| p.lambda <= 500.0 && p.u.iter().all(|x| x.is_finite())));
            }
            other => panic!(
                "{scheme:?}: expected a NaN error, got {:?}",
                other.map(|h| h.points.len())
            ),
        }
    }
}
