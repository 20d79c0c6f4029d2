//! The discrete route itself — hand-built [`Model`]s, their `Assembler`, `DofMap`,
//! `MassAssembler` and `Parts` — checked where a `Model` literal belongs: the errors of inputs
//! the model builder cannot produce (a thickness edited past the constructor, indices out of
//! range, unpaired elements, parts that do not fit together, rotated frames with no support),
//! and the parity of a built problem with the hand-built model it stands for.
use super::{AssemblyError, DofMap, ElementError, Model};
use crate::assemble::Assembler;
use crate::dynamics::{modes_about, EigenOptions, MassAssembler, ModalError};
use crate::material::{Hookean, Mooney, NeoHookean};
use crate::membrane::mesh::{Meridian, TriMesh};
use crate::membrane::{Axisym2Error, Bar2, Tri3, Tri3Error};
use crate::model::Dof;
use crate::parts::{bar_elements, tri_elements, Parts, PartsError};
use crate::solve::{load_control, Equilibrium, NewtonOptions};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// A 2 × 2 rectangle of Mooney triangles, node 0 held, pressure p.
fn sheet_model(thickness: f64, pressure: f64) -> Model<f64, Tri3<f64>, Mooney<f64>, 9> {
    let mesh = TriMesh::<f64>::rectangle(1.0, 1.0, 2, 2).unwrap();
    let (elements, connectivity) = mesh.elements(thickness).unwrap();
    Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: Mooney::new(1.0, 0.1).unwrap(),
        pressure,
        constraints: vec![(0, 0.0), (1, 0.0), (2, 0.0)],
    }
}

/// A straight chain of `n` Mooney frusta on [0, n], its end pulled out radially to 1.2 n.
fn chain_model(n: usize) -> Model<f64, crate::membrane::Axisym2<f64>, Mooney<f64>, 4> {
    let mer = Meridian::new((0..=n).map(|i| (i as f64, 0.0)).collect(), 0.1).unwrap();
    Model {
        x_ref: mer.x_ref(),
        elements: mer.elements,
        connectivity: mer.connectivity,
        material: Mooney::new(1.75, 0.15).unwrap(),
        pressure: 0.0,
        constraints: vec![(0, 0.0), (2 * n, 0.2 * n as f64), (2 * n + 1, 0.0)],
    }
}

/// The free unknowns of the chain's uniform radial stretch 1.2 (an equilibrium).
fn chain_stretch(
    asm: &Assembler<'_, f64, crate::membrane::Axisym2<f64>, Mooney<f64>, 4>,
) -> Vec<f64> {
    let x_ref = &asm.model().x_ref;
    asm.dofs
        .free
        .iter()
        .map(|&d| if d % 2 == 0 { 0.2 * x_ref[d] } else { 0.0 })
        .collect()
}

/// A thickness set directly past the constructor (the builder always goes through it) is
/// caught when the model is assembled, naming the element, instead of silently flipping the
/// internal force.
#[test]
fn a_thickness_edited_past_the_constructor_is_caught_at_assembly() {
    let mut model = sheet_model(0.1, 0.1);
    model.elements[3].thickness = -0.1;
    match Assembler::new(&model).err() {
        Some(AssemblyError::Element(e)) => {
            assert_eq!(e.element(), Some(3));
            assert!(matches!(
                e.downcast_ref::<Tri3Error>(),
                Some(Tri3Error::Thickness { .. })
            ));
        }
        other => panic!("expected triangle 3's thickness, got {other:?}"),
    }
    let mut mer = Meridian::new(vec![(1.0, 0.0), (2.0, 0.0), (3.0, 0.0)], 0.1).unwrap();
    mer.elements[1].thickness = f64::NAN;
    let model = Model {
        x_ref: mer.x_ref(),
        elements: mer.elements,
        connectivity: mer.connectivity,
        material: NeoHookean::new(1.0).unwrap(),
        pressure: 0.0,
        constraints: vec![(0, 0.0)],
    };
    match Assembler::new(&model).err() {
        Some(AssemblyError::Element(e)) => {
            assert_eq!(e.element(), Some(1));
            assert!(matches!(
                e.downcast_ref::<Axisym2Error>(),
                Some(Axisym2Error::Thickness { .. })
            ));
        }
        other => panic!("expected frustum 1's thickness, got {other:?}"),
    }
}

/// Indices out of range, unpaired element lists, bad frames and non-finite inputs of a hand
/// model are assembly errors, not panics; so are a mass pattern on another numbering, a
/// displacement of the wrong length, a broken part and a NaN nodal load.
#[test]
fn out_of_range_and_non_finite_inputs_of_a_hand_model_are_assembly_errors() {
    let ndof = sheet_model(0.1, 0.1).x_ref.len();
    // a constraint on a dof the model does not have
    let mut model = sheet_model(0.1, 0.1);
    model.constraints.push((ndof, 0.0));
    assert_eq!(
        Assembler::new(&model).err(),
        Some(AssemblyError::ConstraintOutOfRange {
            constraint: 3,
            dof: ndof,
            ndof
        })
    );
    // a connectivity entry out of range
    let mut model = sheet_model(0.1, 0.1);
    model.connectivity[2][4] = ndof + 7;
    assert_eq!(
        Assembler::new(&model).err(),
        Some(AssemblyError::DofOutOfRange {
            element: 2,
            dof: ndof + 7,
            ndof
        })
    );
    // elements and connectivity rows that do not pair up
    let mut model = sheet_model(0.1, 0.1);
    model.elements.pop();
    assert!(matches!(
        Assembler::new(&model).err(),
        Some(AssemblyError::ElementCount { .. })
    ));
    // a rotated frame on dofs the model does not have
    let model = sheet_model(0.1, 0.1);
    assert!(matches!(
        Assembler::with_frames(&model, &[(3, ndof, 0.1)]).err(),
        Some(AssemblyError::FrameOutOfRange { frame: 0, .. })
    ));
    assert!(matches!(
        Assembler::with_frames(&model, &[(3, 4, f64::NAN)]).err(),
        Some(AssemblyError::NonFinite { .. })
    ));
    // non-finite inputs are named before anything is built
    let mut model = sheet_model(0.1, f64::NAN);
    assert!(matches!(
        Assembler::new(&model).err(),
        Some(AssemblyError::NonFinite {
            what: "pressure",
            ..
        })
    ));
    model.pressure = 0.1;
    model.constraints[1].1 = f64::INFINITY;
    assert!(matches!(
        Assembler::new(&model).err(),
        Some(AssemblyError::NonFinite { index: 1, .. })
    ));
    model.constraints[1].1 = 0.0;
    model.x_ref[5] = f64::NAN;
    assert!(matches!(
        Assembler::new(&model).err(),
        Some(AssemblyError::NonFinite { index: 5, .. })
    ));
    // a mass pattern on a numbering that is not the model's
    let model = sheet_model(0.1, 0.1);
    let small = DofMap::new::<f64>(6, &[]).unwrap();
    assert!(matches!(
        MassAssembler::new(&model, &small, &[]).err(),
        Some(AssemblyError::DofOutOfRange { ndof: 6, .. })
    ));
    // a displacement vector of the wrong length
    let asm = Assembler::new(&model).unwrap();
    assert!(matches!(
        asm.evaluate(&[0.0; 3], 1.0).err(),
        Some(ElementError::Unknowns { got: 3, .. })
    ));
    assert!(matches!(
        asm.residual(&[0.0; 3], 1.0).err(),
        Some(ElementError::Unknowns { got: 3, .. })
    ));
    // parts: a model that cannot be assembled; a NaN nodal load
    let mut bad = sheet_model(0.1, 0.1);
    bad.constraints.push((ndof + 1, 0.0));
    let good = sheet_model(0.1, 0.1);
    let built = Parts::builder()
        .part("skin", &good)
        .part("broken", &bad)
        .build();
    assert!(matches!(
        built.err(),
        Some(PartsError::Assembly { part, source: AssemblyError::ConstraintOutOfRange { .. } }) if part == "broken"
    ));
    let built = Parts::builder()
        .part("skin", &good)
        .nodal_loads(vec![(5, f64::NAN)])
        .build();
    assert!(matches!(built.err(), Some(PartsError::Load { dof: 5, .. })));
}

/// The mass assembler of a hand model refuses a density that is zero, negative or not finite,
/// and a displacement vector of the wrong length.
#[test]
fn mass_assembler_refuses_a_bad_density_and_a_short_displacement() {
    let model = sheet_model(0.1, 0.0);
    let asm = Assembler::new(&model).unwrap();
    let mass = MassAssembler::new(&model, &asm.dofs, &[]).unwrap();
    let u = vec![0.0; model.x_ref.len()];
    for rho in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let is_rho = |d: f64| d == rho || (d.is_nan() && rho.is_nan());
        assert!(matches!(
            mass.mass(&model, rho, &u),
            Err(ModalError::NonPositiveDensity { density }) if is_rho(density)
        ));
    }
    assert!(mass.mass(&model, 1.0, &u).is_ok());
    assert!(matches!(
        mass.mass(&model, 1.0, &u[1..]),
        Err(ModalError::Element(ElementError::Unknowns { .. }))
    ));
}

/// `dynamics::modes_about` on a hand model (a clamped, stretched frustum chain): a bad density,
/// a state out of equilibrium and more modes than unknowns are typed errors; the stretched
/// state itself is fine.
#[test]
fn discrete_modes_about_refuses_bad_input() {
    let model = chain_model(4);
    let asm = Assembler::new(&model).unwrap();
    let mass = MassAssembler::new(&model, &asm.dofs, &[]).unwrap();
    let u = chain_stretch(&asm);
    let opts = EigenOptions::new(2);
    for rho in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            modes_about(&asm, &mass, rho, &u, 1.0, 1e-9, &opts),
            Err(ModalError::NonPositiveDensity { .. })
        ));
        assert!(matches!(
            mass.mass(&model, rho, &vec![0.0; model.x_ref.len()]),
            Err(ModalError::NonPositiveDensity { .. })
        ));
    }
    assert!(modes_about(&asm, &mass, 1e-6, &u, 1.0, 1e-9, &opts).is_ok());
    let mut off = u.clone();
    off[0] += 0.05;
    assert!(matches!(
        modes_about(&asm, &mass, 1e-6, &off, 1.0, 1e-9, &opts),
        Err(ModalError::Unconverged { .. })
    ));
    assert!(matches!(
        modes_about(&asm, &mass, 1e-6, &u, 1.0, 1e-9, &EigenOptions::new(100)),
        Err(ModalError::TooManyModes { .. })
    ));
}

/// A problem of one part evaluates exactly as the hand-built model and assembler.
#[test]
fn one_part_problem_is_the_hand_built_assembler_bit_for_bit() {
    let mooney = Mooney::new(1.75, 0.15).unwrap();
    let pts: Vec<(f64, f64)> = (0..=12).map(|i| (5.0 * i as f64 / 12.0, 0.0)).collect();
    let mesh = crate::mesh::Mesh::meridian(&pts).unwrap();
    let problem = Model::builder(&mesh)
        .membrane("disk", "all", mooney, 0.2)
        .fix("axis", &[Dof::R])
        .fix("end", &[Dof::R, Dof::Z])
        .follower_pressure("all", 0.3)
        .build()
        .unwrap();
    let mer = Meridian::new(pts, 0.2).unwrap();
    let model = Model {
        x_ref: mer.x_ref(),
        elements: mer.elements,
        connectivity: mer.connectivity,
        material: mooney,
        pressure: 0.3,
        constraints: vec![(0, 0.0), (24, 0.0), (25, 0.0)],
    };
    let asm = Assembler::new(&model).unwrap();
    assert_eq!(problem.n(), asm.n());
    let u: Vec<f64> = (0..asm.n()).map(|i| 0.01 * ((i * 7) % 5) as f64).collect();
    let (a, b) = (
        problem.evaluate(&u, 0.7).unwrap(),
        asm.evaluate(&u, 0.7).unwrap(),
    );
    assert_eq!(a.residual, b.residual);
    assert_eq!(a.load, b.load);
    assert_eq!(a.tangent.val(), b.tangent.val());
}

/// Modes through a built problem: the same spectrum as the discrete route (the hand-built
/// model, its `MassAssembler` and `dynamics::modes_about`) to 1e-13.
#[test]
fn problem_modes_equal_the_discrete_route() {
    let n = 6;
    let pts: Vec<(f64, f64)> = (0..=n).map(|i| (i as f64, 0.0)).collect();
    let mesh = crate::mesh::Mesh::meridian(&pts).unwrap();
    let chain = Model::builder(&mesh)
        .membrane("chain", "all", Mooney::new(1.75, 0.15).unwrap(), 0.1)
        .fix("axis", &[Dof::R])
        .prescribe("end", Dof::R, 0.2 * n as f64)
        .fix("end", &[Dof::Z])
        .build()
        .unwrap();
    let u = chain.dilatation(0.2);
    let opts = EigenOptions::new(3);
    let ours = chain.modes_about(1e-6, &u, 1.0, 1e-9, &opts).unwrap();
    let model = chain_model(n);
    let asm = Assembler::new(&model).unwrap();
    assert_eq!(u, chain_stretch(&asm));
    let mass = MassAssembler::new(&model, &asm.dofs, &[]).unwrap();
    let theirs = modes_about(&asm, &mass, 1e-6, &u, 1.0, 1e-9, &opts).unwrap();
    assert_eq!(ours.modes.len(), 3);
    assert_eq!(theirs.modes.len(), 3);
    for (a, b) in ours.modes.iter().zip(&theirs.modes) {
        assert!(rel(a.omega2, b.omega2) < 1e-13, "{} {}", a.omega2, b.omega2);
    }
}

/// The skew-symmetry machinery: expressing interior nodes' (x, y) in frames rotated by
/// arbitrary angles, with no constraint on them (which the builder never makes: its frames
/// always carry a symmetry support), must give the same equilibrium positions.
#[test]
fn rotated_nodal_frames_leave_the_solution_unchanged() {
    let mesh = TriMesh::<f64>::sector(1.0, std::f64::consts::FRAC_PI_2, 3, 2).unwrap();
    let (elements, connectivity) = mesh.elements(0.02).unwrap();
    let mut constraints = Vec::new();
    let mut frames = Vec::new();
    for (i, x) in mesh.nodes.iter().enumerate() {
        let r = x.x.hypot(x.y);
        if r > 1.0 - 1e-9 {
            constraints.extend([(3 * i, 0.0), (3 * i + 1, 0.0), (3 * i + 2, 0.0)]);
            continue;
        }
        let on_x = x.y.abs() < 1e-12;
        let on_y = x.x.abs() < 1e-12;
        if on_x {
            constraints.push((3 * i + 1, 0.0));
        }
        if on_y {
            constraints.push((3 * i, 0.0));
        }
        if !on_x && !on_y {
            frames.push((3 * i, 3 * i + 1, 0.3 + 0.7 * i as f64));
        }
    }
    let model = Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: Mooney::new(1.75, 0.18).unwrap(),
        pressure: 0.02,
        constraints,
    };
    assert!(!frames.is_empty());
    let opts = NewtonOptions::for_precision::<f64>();
    let plain = Assembler::new(&model).unwrap();
    let rotated = Assembler::with_frames(&model, &frames).unwrap();
    let a = load_control(&plain, &[1.0], &opts).unwrap();
    let b = load_control(&rotated, &[1.0], &opts).unwrap();
    let xa = plain.positions(&a.steps[0].u, 1.0);
    let xb = rotated.positions(&b.steps[0].u, 1.0);
    let d = xa
        .iter()
        .zip(&xb)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(d < 1e-9, "{d}");
    assert!(
        xa.iter()
            .zip(&model.x_ref)
            .any(|(x, x0)| (x - x0).abs() > 1e-2),
        "the membrane did deflect"
    );
}

/// Parts that do not fit together — one without elements, other constraints, another number
/// of dofs, none at all, a nodal load on a held dof — are typed errors of `Parts`.
#[test]
fn parts_that_do_not_fit_together_are_typed_errors() {
    // the stretched 4 × 3 panel of Hookean triangles, boundary held, bars on two mesh lines
    let (nx, ny) = (4, 3);
    let mesh = TriMesh::<f64>::rectangle(4.0, 3.0, nx, ny).unwrap();
    let mut constraints = Vec::new();
    for (k, x) in mesh.nodes.iter().enumerate() {
        if x.x < 1e-12 || x.y < 1e-12 || (x.x - 4.0).abs() < 1e-12 || (x.y - 3.0).abs() < 1e-12 {
            constraints.push((3 * k, 0.05 * x.x));
            constraints.push((3 * k + 1, 0.0));
            constraints.push((3 * k + 2, 0.0));
        }
    }
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut bars: Vec<[usize; 2]> = (0..nx).map(|i| [id(i, 1), id(i + 1, 1)]).collect();
    bars.extend((0..ny).map(|j| [id(2, j), id(2, j + 1)]));
    let law = Hookean::new(70.0, 0.3).unwrap();
    let (elements, connectivity) = tri_elements("sheet", &mesh, 0.1).unwrap();
    let whole = Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: law,
        pressure: 0.0,
        constraints: constraints.clone(),
    };
    let empty: Model<f64, Tri3<f64>, Hookean<f64>, 9> = Model {
        x_ref: mesh.x_ref(),
        elements: vec![],
        connectivity: vec![],
        material: law,
        pressure: 0.0,
        constraints: constraints.clone(),
    };
    let bar_model = || -> Model<f64, Bar2<f64>, Hookean<f64>, 6> {
        let (elements, connectivity) = bar_elements("bars", &mesh.nodes, &bars, 1.0).unwrap();
        Model {
            x_ref: mesh.x_ref(),
            elements,
            connectivity,
            material: law,
            pressure: 0.0,
            constraints: constraints.clone(),
        }
    };
    let mut other = bar_model();
    other.constraints.pop();
    let mut short = bar_model();
    short.x_ref.extend([9.0, 9.0, 0.0]); // one node more than the sheet's model
    let e = |b: crate::parts::PartsBuilder<'_, f64>| b.build().err().unwrap();
    assert_eq!(
        e(Parts::builder().part("sheet", &whole).part("void", &empty)),
        PartsError::Empty {
            part: "void".into()
        }
    );
    assert!(matches!(
        e(Parts::builder().part("sheet", &whole).part("ribs", &other)),
        PartsError::Constraints { part, .. } if part == "ribs"
    ));
    assert!(matches!(
        e(Parts::builder().part("sheet", &whole).part("ribs", &short)),
        PartsError::DofCount { part, .. } if part == "ribs"
    ));
    assert_eq!(e(Parts::builder()), PartsError::NoParts);
    let fixed = constraints[0].0;
    assert!(matches!(
        e(Parts::builder()
            .part("sheet", &whole)
            .nodal_loads(vec![(fixed, 1.0)])),
        PartsError::Load { .. }
    ));
}
