//! VTK fields for every law (issue 17, item 6): a J2, a Voigt and a Mooney membrane of triangles,
//! a Prony meridian of frusta and a user's own law, each posed on a mesh by the model builder
//! and driven through the problem's own history (`Evolution::advance`), written as `.vtu`, read
//! back, and checked against what the law and the homogeneous deformation say.
use dualfem::material::{ConstitutiveLaw, Hookean, J2Plastic, Mooney, Prony, StateVariable, Voigt};
use dualfem::membrane::fields::{membrane_fields, meridian_fields, FieldsError};
use dualfem::membrane::mesh::{Meridian, TriMesh};
use dualfem::membrane::{Axisym2, Tri3};
use dualfem::mesh::Mesh;
use dualfem::model::{Dof, Model, Problem};
use dualfem::report::vtk::{read_vtu, write_vtu, CellMesh, Field};
use dualfem::scenes::{aluminium, balloon};
use dualfem::solve::{Equilibrium, Evolution};
use nalgebra::{SMatrix, SVector};

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir()
        .join(format!("dualfem-fields-{}", std::process::id()))
        .join(name)
}

/// A part in the homogeneous deformation x = diag(s) X, every dof prescribed (so the state needs
/// no solve and every cell is in the same, known state), with the discrete pieces the field
/// writers take: the reference positions, the elements and connectivity, the law.
struct Stretched<E, L, const N: usize> {
    problem: Problem<f64>,
    x_ref: Vec<f64>,
    elements: Vec<E>,
    connectivity: Vec<[usize; N]>,
    material: L,
}

/// A quarter sheet of `law` (the aluminium sheet's 3 × 3 cells) in the equibiaxial stretch λ
/// (z held).
fn sheet<L>(law: L, lambda: f64) -> Stretched<Tri3<f64>, L, 9>
where
    L: ConstitutiveLaw<f64, 3> + Clone + Sync + Send + 'static,
    L::State: 'static,
{
    let p = aluminium::Params::paper();
    let half = p.side / 2.0;
    let mesh = Mesh::<f64>::rectangle(half, half, 3, 3).unwrap();
    let problem = Model::builder(&mesh)
        .membrane("sheet", "all", law.clone(), p.thickness)
        .prescribe_with("all", Dof::X, move |x| (lambda - 1.0) * x.x)
        .prescribe_with("all", Dof::Y, move |x| (lambda - 1.0) * x.y)
        .fix("all", &[Dof::Z])
        .build()
        .unwrap();
    let (elements, connectivity) = TriMesh::<f64>::rectangle(half, half, 3, 3)
        .unwrap()
        .elements(p.thickness)
        .unwrap();
    Stretched {
        x_ref: problem.reference().to_vec(),
        problem,
        elements,
        connectivity,
        material: law,
    }
}

/// The balloon's quarter meridian of `law` in the uniform stretch x = λX (r and z).
fn stretched_balloon<L>(law: L, lambda: f64) -> Stretched<Axisym2<f64>, L, 4>
where
    L: ConstitutiveLaw<f64, 3> + Clone + Sync + Send + 'static,
    L::State: 'static,
{
    let bp = balloon::Params::standard();
    let mesh = balloon::meridian::<f64>(&bp).unwrap();
    let problem = Model::builder(&mesh)
        .membrane("balloon", "all", law.clone(), bp.thickness)
        .prescribe_with("all", Dof::R, move |x| (lambda - 1.0) * x.x)
        .prescribe_with("all", Dof::Z, move |x| (lambda - 1.0) * x.y)
        .build()
        .unwrap();
    let points = mesh.nodes.iter().map(|p| (p.x, p.y)).collect();
    let mer = Meridian::new(points, bp.thickness).unwrap();
    Stretched {
        x_ref: problem.reference().to_vec(),
        problem,
        elements: mer.elements,
        connectivity: mer.connectivity,
        material: law,
    }
}

/// The part's states after load steps (λ, Δt) of the prescribed deformation, and the positions
/// at the last step.
fn steps<E, L: ConstitutiveLaw<f64, 3>, const N: usize>(
    model: &Stretched<E, L, N>,
    steps: &[(f64, f64)],
) -> (Vec<f64>, Vec<L::State>)
where
    L::State: 'static,
{
    let problem = &model.problem;
    assert_eq!(problem.n(), 0, "every dof prescribed");
    let mut history = problem.initial_history();
    for &(lambda, dt) in steps {
        history = problem.advance(&[], lambda, &history, dt).unwrap();
    }
    let lambda = steps.last().map_or(1.0, |s| s.0);
    let states = problem
        .states::<L::State>(&history, 0)
        .expect("the states of the part's law")
        .to_vec();
    (problem.positions(&[], lambda), states)
}

fn field<'m, const N: usize>(mesh: &'m CellMesh<N>, name: &str) -> &'m Field {
    mesh.cell_fields
        .iter()
        .find(|f| f.name == name)
        .unwrap_or_else(|| panic!("no cell field `{name}`"))
}

/// Write, read back, and check the round trip is exact.
fn round_trip<const N: usize>(name: &str, mesh: &CellMesh<N>) -> CellMesh<N> {
    let path = temp(name);
    write_vtu(&path, name, mesh).unwrap();
    let back = read_vtu::<N>(&path).unwrap();
    assert_eq!(&back, mesh, "{name}: every value round-trips exactly");
    let _ = std::fs::remove_file(&path);
    back
}

/// The `components` values of `f` in its first cell, which every cell must share (to rounding).
fn uniform(f: &Field) -> Vec<f64> {
    let first = f.values[..f.components].to_vec();
    let scale = first.iter().fold(1e-300_f64, |m, v| m.max(v.abs()));
    for (k, cell) in f.values.chunks_exact(f.components).enumerate() {
        for (a, b) in cell.iter().zip(&first) {
            assert!(
                (a - b).abs() <= 1e-12 * scale,
                "{}: cell {k} {cell:?} vs {first:?}",
                f.name
            );
        }
    }
    first
}

#[test]
fn j2_fields_show_the_plastic_strain_and_a_stress_on_the_yield_surface() {
    let p = aluminium::Params::paper();
    let law: J2Plastic<f64> = p.plastic().unwrap();
    let lambda = 1.01; // e = 0.01 equibiaxial, three times the yield strain
    let model = sheet(law, lambda);
    let (x, history) = steps(&model, &[(0.5, 1.0), (1.0, 1.0)]);
    assert_eq!(
        history.len(),
        model.elements.len(),
        "one record per triangle"
    );
    let mesh = membrane_fields(
        &model.x_ref,
        &model.elements,
        &model.connectivity,
        &model.material,
        &x,
        &history,
    )
    .unwrap();
    let back = round_trip("j2.vtu", &mesh);
    let alpha = uniform(field(&back, "equivalent_plastic_strain"))[0];
    assert!(alpha > 1e-3, "yielded: alpha = {alpha}");
    assert_eq!(alpha, history[0].alpha);
    let ep = uniform(field(&back, "plastic_strain_11_22_12"));
    assert!((ep[0] - ep[1]).abs() < 1e-12 && ep[2].abs() < 1e-12 && ep[0] > 0.0);
    // the stress of the committed history is on the hardened yield surface, not the trial
    // stress of the virgin state (which is three times past it)
    let s = uniform(field(&back, "pk2_stress_11_22_12_kg_per_cm2"));
    let vm = J2Plastic::<f64>::von_mises(&[s[0], s[1], s[2]]);
    let kappa = law.kappa(alpha);
    assert!(
        (vm - kappa).abs() < 1e-8 * kappa,
        "σ_vM = {vm}, κ(α) = {kappa}"
    );
    assert_eq!(
        uniform(field(&back, "principal_stretch")),
        vec![lambda, lambda]
    );
    let h = uniform(field(&back, "thickness_cm"))[0];
    assert!((h - p.thickness / (lambda * lambda)).abs() < 1e-15);
    let d = &back.point_fields[0];
    assert_eq!((d.name.as_str(), d.components), ("displacement_cm", 3));
}

#[test]
fn voigt_fields_show_the_last_strain_and_the_elastic_stress() {
    let elastic = Hookean::new(1000.0, 0.3).unwrap();
    let law = Voigt::new(elastic, 50.0, 0.3).unwrap();
    let lambda = 1.1;
    let model = sheet(law, lambda);
    let (x, history) = steps(&model, &[(1.0, 0.5)]);
    let mesh = membrane_fields(
        &model.x_ref,
        &model.elements,
        &model.connectivity,
        &model.material,
        &x,
        &history,
    )
    .unwrap();
    let back = round_trip("voigt.vtu", &mesh);
    let e = 0.5 * (lambda * lambda - 1.0);
    let strain = uniform(field(&back, "voigt_strain_11_22_12"));
    assert!((strain[0] - e).abs() < 1e-14 && (strain[1] - e).abs() < 1e-14);
    assert!(strain[2].abs() < 1e-14);
    // the committed state holds no rate: the stress is the elastic part
    let sigma = elastic.response(&SVector::from([e, e, 0.0]), &(), 0.0).1;
    let s = uniform(field(&back, "pk2_stress_11_22_12_kg_per_cm2"));
    for k in 0..2 {
        assert!(
            (s[k] - sigma[k]).abs() < 1e-9 * sigma[k].abs(),
            "{s:?} vs {sigma}"
        );
    }
}

#[test]
fn mooney_fields_match_the_equibiaxial_closed_form() {
    let (c1, c2) = (1.8, 0.15);
    let lambda = 1.6;
    let model = sheet(Mooney::new(c1, c2).unwrap(), lambda);
    let (x, history) = steps(&model, &[(1.0, 0.0)]);
    assert!(history.is_empty(), "no records for a law without history");
    let mesh = membrane_fields(
        &model.x_ref,
        &model.elements,
        &model.connectivity,
        &model.material,
        &x,
        &[],
    )
    .unwrap();
    let back = round_trip("mooney.vtu", &mesh);
    assert_eq!(back.cell_fields.len(), 4, "no state variables");
    // incompressible equibiaxial membrane: σ = 2(λ² − λ⁻⁴)(C₁ + λ²C₂)
    let l2 = lambda * lambda;
    let exact = 2.0 * (l2 - 1.0 / (l2 * l2)) * (c1 + l2 * c2);
    for s in uniform(field(&back, "principal_cauchy_stress_kg_per_cm2")) {
        assert!((s - exact).abs() < 1e-12 * exact, "{s} vs {exact}");
    }
}

#[test]
fn prony_meridian_fields_average_the_two_gauss_points_of_the_assembler_history() {
    let (e_inf, e1, tau, nu) = (100.0, 300.0, 2.0, 0.35);
    let law = Prony::<f64, 1>::new(e_inf, [(e1, tau)], nu).unwrap();
    let bp = balloon::Params::standard();
    let lambda = 1.05;
    let model = stretched_balloon(law, lambda);
    let dt = 0.5;
    // the stretch at t = 0.5, held to t = 1
    let (x, history) = steps(&model, &[(1.0, dt), (1.0, dt)]);
    assert_eq!(
        history.len(),
        2 * model.elements.len(),
        "two records per frustum"
    );
    let mesh = meridian_fields(
        &model.x_ref,
        &model.elements,
        &model.connectivity,
        &model.material,
        &x,
        &history,
    )
    .unwrap();
    let back = round_trip("prony.vtu", &mesh);
    assert_eq!(back.cells.len(), bp.elements);
    assert_eq!(back.points.len(), bp.elements + 1);
    // the meridian lies in the (x = R, z = Z) plane
    assert!(back.points.iter().all(|p| p[1] == 0.0));
    let e = 0.5 * (lambda * lambda - 1.0);
    let a = (-dt / tau).exp();
    let beta = tau / dt * (1.0 - a);
    let h = uniform(field(&back, "prony_hereditary_1"));
    for k in 0..2 {
        assert!((h[k] - a * beta * e).abs() < 1e-12, "{h:?}");
    }
    let strain = uniform(field(&back, "prony_strain"));
    assert!((strain[0] - e).abs() < 1e-12 && (strain[1] - e).abs() < 1e-12);
    // S = D̂ (E∞ e + E₁ h): equibiaxial, D̂ e = e/(1 − ν) per component
    let s_exact = (e_inf * e + e1 * a * beta * e) / (1.0 - nu);
    let s = uniform(field(
        &back,
        "pk2_stress_meridional_circumferential_kg_per_cm2",
    ));
    for v in &s {
        assert!((v - s_exact).abs() < 1e-9 * s_exact, "{s:?} vs {s_exact}");
    }
    let st = uniform(field(&back, "stretch_meridional_circumferential"));
    assert!((st[0] - lambda).abs() < 1e-12 && (st[1] - lambda).abs() < 1e-12);
    let c = uniform(field(
        &back,
        "cauchy_stress_meridional_circumferential_kg_per_cm2",
    ));
    assert!((c[0] - lambda * lambda * s_exact).abs() < 1e-9 * s_exact);
}

/// A user's own law with one internal variable, a damage d ∈ [0, 1) that grows with the largest
/// strain seen (σ = (1 − d) E e): it names its variable and the fields carry it, with no edit
/// anywhere in the crate. `rename` makes it name its variable by its value, which is wrong.
#[derive(Clone, Copy)]
struct Damage {
    young: f64,
    rename: bool,
}

impl ConstitutiveLaw<f64, 3> for Damage {
    type State = f64;
    fn initial_state(&self) -> f64 {
        0.0
    }
    fn response(
        &self,
        e: &SVector<f64, 3>,
        d: &f64,
        _dt: f64,
    ) -> (f64, SVector<f64, 3>, SMatrix<f64, 3, 3>) {
        let k = (1.0 - d) * self.young;
        (0.5 * k * e.dot(e), e * k, SMatrix::identity() * k)
    }
    fn advance(&self, e: &SVector<f64, 3>, d: &f64, _dt: f64) -> f64 {
        d.max(e.amax() / (1.0 + e.amax()))
    }
    fn state_variables(&self, d: &f64) -> Vec<StateVariable> {
        let name = if self.rename && *d > 0.0 {
            "d>0"
        } else {
            "damage"
        };
        vec![StateVariable::new(name, vec![*d])]
    }
}

#[test]
fn a_users_own_law_names_its_state_variables() {
    let lambda = 1.2;
    let model = sheet(
        Damage {
            young: 10.0,
            rename: false,
        },
        lambda,
    );
    let (x, history) = steps(&model, &[(1.0, 1.0)]);
    let mesh = membrane_fields(
        &model.x_ref,
        &model.elements,
        &model.connectivity,
        &model.material,
        &x,
        &history,
    )
    .unwrap();
    let back = round_trip("damage.vtu", &mesh);
    let e = 0.5 * (lambda * lambda - 1.0);
    let d = uniform(field(&back, "damage"))[0];
    assert!((d - e / (1.0 + e)).abs() < 1e-14);
    let s = uniform(field(&back, "pk2_stress_11_22_12_kg_per_cm2"));
    assert!((s[0] - (1.0 - d) * 10.0 * e).abs() < 1e-12);

    // the virgin history (empty) is accepted and shows d = 0
    let virgin = membrane_fields(
        &model.x_ref,
        &model.elements,
        &model.connectivity,
        &model.material,
        &x,
        &[],
    )
    .unwrap();
    assert!(field(&virgin, "damage").values.iter().all(|&v| v == 0.0));

    let call = |positions: &[f64], history: &[f64], law: &Damage| {
        membrane_fields(
            &model.x_ref,
            &model.elements,
            &model.connectivity,
            law,
            positions,
            history,
        )
    };
    assert_eq!(
        call(&x, &history[1..], &model.material).unwrap_err(),
        FieldsError::History {
            expected: model.elements.len(),
            got: model.elements.len() - 1
        }
    );
    assert_eq!(
        call(&x[1..], &history, &model.material).unwrap_err(),
        FieldsError::Positions {
            expected: x.len(),
            got: x.len() - 1
        }
    );
    // names that change between records are refused, naming the first cell that differs
    let mut mixed = history.clone();
    mixed[0] = 0.0;
    let renaming = Damage {
        young: 10.0,
        rename: true,
    };
    assert_eq!(
        call(&x, &mixed, &renaming).unwrap_err(),
        FieldsError::StateVariables { element: 1 }
    );
}

#[test]
fn frusta_without_state_and_bad_connectivity() {
    let bp = balloon::Params::standard();
    let law = Mooney::new(bp.c1, bp.c2).unwrap();
    let model = stretched_balloon(law, 1.3);
    let (x, _) = steps(&model, &[(1.0, 0.0)]);
    let mesh = meridian_fields(
        &model.x_ref,
        &model.elements,
        &model.connectivity,
        &model.material,
        &x,
        &[],
    )
    .unwrap();
    assert_eq!(mesh.cell_fields.len(), 4, "no state variables");
    let h = uniform(field(&mesh, "thickness_cm"))[0];
    assert!((h - bp.thickness / 1.69).abs() < 1e-15);
    let mut connectivity = model.connectivity.clone();
    connectivity[2] = [5, 4, 6, 7];
    let elements: Vec<Axisym2<f64>> = model.elements.clone();
    assert_eq!(
        meridian_fields(
            &model.x_ref,
            &elements,
            &connectivity,
            &model.material,
            &x,
            &[]
        )
        .unwrap_err(),
        FieldsError::Connectivity {
            element: 2,
            dofs: vec![5, 4, 6, 7],
            per_node: 2
        }
    );
    assert!(matches!(
        meridian_fields(
            &model.x_ref,
            &elements[1..],
            &connectivity,
            &model.material,
            &x,
            &[]
        ),
        Err(FieldsError::Elements { .. })
    ));
}
