//! Bad input gets a typed error, never a panic or a NaN; failed paths keep their converged part.
use dualfem::assemble::Assembler;
use dualfem::material::{MaterialError, Mooney, NeoHookean};
use dualfem::membrane::{Tri3, Tri3Error};
use dualfem::mesh::{Meridian, TriMesh};
use dualfem::model::{ElementError, Model};
use dualfem::solve::linear::LinearError;
use dualfem::solve::{
    arc_length, load_control, ArcLengthOptions, Equilibrium, LinearSolver, NewtonOptions,
    SolveError, Step,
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
    assert!(matches!(
        t.force_and_stiffness(&m, &x),
        Err(Tri3Error::Collapsed { .. })
    ));
    assert!(matches!(
        t.force_and_stiffness_ad(&m, &x),
        Err(Tri3Error::Collapsed { .. })
    ));
}

#[test]
fn assembled_model_names_the_failing_element() {
    let mesh = TriMesh::<f64>::rectangle(1.0, 1.0, 2, 2);
    let (elements, connectivity) = mesh.elements(0.1).unwrap();
    let model = Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: Mooney::new(1.0, 0.1).unwrap(),
        pressure: 0.0,
        constraints: vec![],
    };
    let asm = Assembler::new(&model);
    // squash node 4 (the centre) onto node 0 → the triangles around it collapse
    let mut u = vec![0.0; asm.n()];
    u[12] = -0.5;
    u[13] = -0.5;
    match asm.evaluate(&u, 0.0) {
        Err(ElementError::Tri3 {
            element,
            source: Tri3Error::Collapsed { .. },
        }) => assert!(element < 8),
        other => panic!("expected a collapsed element, got {:?}", other.err()),
    }
}

#[test]
fn unconstrained_model_reports_a_singular_tangent() {
    // a stretched sheet with no supports at all: rigid-body modes make K singular
    let mesh = TriMesh::<f64>::rectangle(1.0, 1.0, 2, 2);
    let (elements, connectivity) = mesh.elements(0.1).unwrap();
    let model = Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: Mooney::new(1.0, 0.1).unwrap(),
        pressure: 0.1,
        constraints: vec![],
    };
    let asm = Assembler::new(&model);
    // rigid-body modes: the tangent at the start is singular and the solver says so
    let ev = asm.evaluate(&vec![0.0; asm.n()], 1.0).unwrap();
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

#[test]
fn divergence_keeps_the_converged_part_of_the_path() {
    // a neo-Hookean balloon has a pressure maximum: load control past it cannot converge
    let n = 8;
    let pts: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let th = std::f64::consts::FRAC_PI_2 * i as f64 / n as f64;
            (10.0 * th.sin(), 10.0 * th.cos())
        })
        .collect();
    let mer = Meridian::new(pts, 0.1).unwrap();
    let c1 = 1.0;
    let p_max = 4.0 * 0.1 * c1 / 10.0 * 0.62; // closed-form maximum ≈ 0.62 · 4HC₁/R at λ = 7^(1/6)
    let model = Model {
        x_ref: mer.x_ref(),
        elements: mer.elements,
        connectivity: mer.connectivity,
        material: NeoHookean::new(c1).unwrap(),
        pressure: p_max,
        constraints: vec![(0, 0.0), (2 * n + 1, 0.0)],
    };
    let asm = Assembler::new(&model);
    let loads = [0.3, 0.6, 0.9, 1.2, 1.5];
    let err = load_control(&asm, &loads, &NewtonOptions::for_precision::<f64>())
        .err()
        .expect("no equilibrium above the maximum");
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
    let stop = |s: &Step<f64>| s.u[asm.dofs.equation[2 * n].unwrap()] > 10.0;
    let path = arc_length(&asm, &ArcLengthOptions::new(0.1, 10.0, &stop)).unwrap();
    assert!(path.steps.iter().any(|s| s.lambda < 0.9) && path.critical.len() == 1);
}

#[test]
fn shell_gauss_rule_meridian_and_inverted_state_are_typed_errors() {
    use dualfem::shell::{CapMesh, Edge, LinearElastic, Shell4, ShellError, ShellNode};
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
            CapMesh::meridian(pts, false, Edge::Clamped, 4, 3),
            Err(ShellError::Meridian { nodes }) if nodes == nn
        ));
    }
    assert!(matches!(
        CapMesh::<f64>::spherical(31.57, 2.5, 0.6, 0, 1.0, Edge::Clamped, 4, 3),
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
    let mesh = CapMesh::<f64>::spherical(31.57, 2.5, 0.6, 2, 1.0, Edge::Clamped, 4, 3).unwrap();
    let model = Model {
        x_ref: mesh.x_ref.clone(),
        elements: mesh.elements,
        connectivity: mesh.connectivity,
        material: LinearElastic::new(4.5e5, 0.35).unwrap(),
        pressure: -1.0,
        constraints: mesh.constraints,
    };
    let asm = Assembler::new(&model);
    let mut u = vec![0.0; asm.n()];
    for (i, &d) in asm.dofs.free.iter().enumerate() {
        if d % 3 == 0 {
            u[i] = -2.0 * mesh.x_ref[d] - 1.0;
        }
    }
    assert!(matches!(
        asm.evaluate(&u, 1.0),
        Err(ElementError::ShellState { .. })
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
