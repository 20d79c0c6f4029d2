//! Consistent mass (Eq. 19) and small oscillations (Eqs. 31–33): element masses AD = closed form,
//! total mass and rigid-body kinetic energy exact, eigen-solvers against each other and against
//! matrices with known spectra, typed errors on bad input, and the modal scenes against their
//! closed forms.
use dualfem::dynamics::{
    dense_modes, shift_invert_modes, ConsistentMass, EigenOptions, ModalError, ModeKind,
};
use dualfem::membrane::mass::{
    axisym2_kinetic_energy, axisym2_mass, axisym2_mass_closed_form, tri3_kinetic_energy, tri3_mass,
    tri3_mass_closed_form,
};
use dualfem::membrane::{Axisym2, Tri3};
use dualfem::shell::mass::{shell_kinetic_energy, shell_mass, shell_mass_closed_form};
use dualfem::shell::{Shell4, ShellNode};
use dualfem::verify::{Check, Rng};
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::{Matrix3, SVector, Vector3};
use rand::Rng as _;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn sym(g: &mut Rng) -> f64 {
    g.random_range(-1.0..1.0)
}

/// The consistent masses as Hessians of the kinetic energy in the velocities (Check::energy_at:
/// the element — and for the shell its current rotations — the parameter, the velocities the
/// dofs): AD Hessian of T = the closed form (1e-14 membranes, 1e-13 shell) = the kernel's own AD
/// mass; the closed form's M v = ∂T/∂v; FD of ∂T/∂v (exact for the quadratic T but round-off,
/// 1e-6).
#[test]
fn element_masses_ad_equal_closed_forms_and_fd_on_random_elements() {
    let rho = 1.3e-6;
    let report = Check::energy_at(
        |g: &mut Rng| {
            let x = [
                Vector3::new(sym(g), sym(g), sym(g)) * 0.2,
                Vector3::new(2.0 + sym(g), 0.4 * sym(g), 0.3 * sym(g)),
                Vector3::new(0.7 * sym(g), 2.0 + sym(g), 0.5 * sym(g)),
            ];
            let tri = Tri3::new(x, 0.05 + 0.05 * sym(g).abs()).unwrap();
            (tri, SVector::<f64, 9>::from_fn(|_, _| sym(g)))
        },
        |tri: &Tri3<f64>, v| tri3_kinetic_energy(tri, rho, &v),
    )
    .name("triangle mass")
    .hand(
        |tri, v| tri3_mass_closed_form(tri, rho).unwrap() * v,
        |tri, _| tri3_mass_closed_form(tri, rho).unwrap(),
    )
    .candidate_tangent("kernel", |tri, _| tri3_mass(tri, rho).unwrap())
    .count(10)
    .tolerances(1e-14, 1e-6)
    .run();
    eprintln!("{report}");
    report.assert_passed();

    let report = Check::energy_at(
        |g: &mut Rng| {
            let x = SVector::<f64, 4>::new(0.5 + sym(g).abs(), sym(g), 2.0 + sym(g), sym(g));
            (
                Axisym2::new(x, 0.02).unwrap(),
                SVector::from_fn(|_, _| sym(g)),
            )
        },
        |el: &Axisym2<f64>, v| axisym2_kinetic_energy(el, rho, &v),
    )
    .name("frustum mass")
    .hand(
        |el, v| axisym2_mass_closed_form(el, rho).unwrap() * v,
        |el, _| axisym2_mass_closed_form(el, rho).unwrap(),
    )
    .candidate_tangent("kernel", |el, _| axisym2_mass(el, rho).unwrap())
    .count(10)
    .tolerances(1e-14, 1e-6)
    .run();
    eprintln!("{report}");
    report.assert_passed();

    // the shell: a cylinder element at random current rotations (the rotational entries turn
    // with the director)
    let el = cylinder_element(3.0, 1.2, 0.15);
    let report = Check::energy_at(
        |g: &mut Rng| {
            let u = SVector::<f64, 12>::from_fn(|k, _| if k % 3 == 2 { 0.5 * sym(g) } else { 0.0 });
            (u, SVector::from_fn(|_, _| sym(g)))
        },
        |u: &SVector<f64, 12>, v| shell_kinetic_energy(&el, 1.1e-4, u, &v),
    )
    .name("shell mass")
    .hand(
        |u, v| shell_mass_closed_form(&el, 1.1e-4, u).unwrap() * v,
        |u, _| shell_mass_closed_form(&el, 1.1e-4, u).unwrap(),
    )
    .candidate_tangent("kernel", |u, _| shell_mass(&el, 1.1e-4, u).unwrap())
    .count(10)
    .tolerances(1e-13, 1e-6)
    .run();
    eprintln!("{report}");
    report.assert_passed();
}

#[test]
fn tri3_mass_ad_equals_closed_form_total_mass_and_rigid_rotation() {
    let x = [
        Vector3::new(0.3, -0.2, 0.1),
        Vector3::new(2.1, 0.4, -0.3),
        Vector3::new(0.7, 1.9, 0.5),
    ];
    let (rho, h) = (1.3e-6, 0.07);
    let tri = Tri3::new(x, h).unwrap();
    let m = tri3_mass(&tri, rho).unwrap();
    assert!((m - m.transpose()).amax() == 0.0);
    // total mass: a unit translation in each direction
    let mass = rho * h * tri.area;
    for c in 0..3 {
        let v = SVector::<f64, 9>::from_fn(|i, _| if i % 3 == c { 1.0 } else { 0.0 });
        assert!(rel((v.transpose() * m * v)[0], mass) < 1e-14);
    }
    // rigid rotation ω about the origin: 2T = ωᵀ I ω, I = ρh ∫(|x|² 1 − x xᵀ) dA,
    // ∫ x xᵀ dA = A/12 (Σ x_i x_iᵀ + s sᵀ), s = Σ x_i
    let s = x[0] + x[1] + x[2];
    let second = (x.iter().map(|p| p * p.transpose()).sum::<Matrix3<f64>>() + s * s.transpose())
        * (tri.area / 12.0);
    let inertia = (Matrix3::identity() * second.trace() - second) * (rho * h);
    let w = Vector3::new(0.4, -1.1, 0.7);
    let v = SVector::<f64, 9>::from_fn(|i, _| w.cross(&x[i / 3])[i % 3]);
    let t_exact = 0.5 * (w.transpose() * inertia * w)[0];
    assert!(rel(tri3_kinetic_energy(&tri, rho, &v), t_exact) < 1e-13);
    assert!(rel(0.5 * (v.transpose() * m * v)[0], t_exact) < 1e-13);
    // f32 builds and agrees
    let t32 = Tri3::new(x.map(|p| p.cast::<f32>()), h as f32).unwrap();
    let m32 = tri3_mass(&t32, rho as f32).unwrap();
    assert!((m32.cast::<f64>() - m).amax() < 1e-6 * m.amax());
    // the trait route is the same matrix
    assert_eq!(
        ConsistentMass::<f64, 9>::consistent_mass(&tri, rho, &SVector::zeros()).unwrap(),
        m
    );
}

#[test]
fn axisym2_mass_ad_equals_closed_form_total_mass_and_expansion_energy() {
    let (rho, h) = (1.0e-6, 0.02);
    let el = Axisym2::new(SVector::<f64, 4>::new(0.8, 0.1, 1.7, -0.4), h).unwrap();
    let m = axisym2_mass(&el, rho).unwrap();
    let (r0, r1, l) = (0.8, 1.7, el.length);
    // total mass ρ h 2π L (R₀ + R₁)/2: unit axial translation
    let vz = SVector::<f64, 4>::new(0.0, 1.0, 0.0, 1.0);
    let mass = rho * h * 2.0 * std::f64::consts::PI * l * 0.5 * (r0 + r1);
    assert!(rel((vz.transpose() * m * vz)[0], mass) < 1e-14);
    // uniform radial expansion at unit rate, v_r = R: T = ½ ρ h 2π L (R₁⁴ − R₀⁴)/(4(R₁ − R₀))
    let ve = SVector::<f64, 4>::new(r0, 0.0, r1, 0.0);
    let t_exact = 0.5 * rho * h * 2.0 * std::f64::consts::PI * l * (r1.powi(4) - r0.powi(4))
        / (4.0 * (r1 - r0));
    assert!(rel(axisym2_kinetic_energy(&el, rho, &ve), t_exact) < 1e-13);
    assert!(rel(0.5 * (ve.transpose() * m * ve)[0], t_exact) < 1e-13);
}

fn cylinder_element(r0: f64, length: f64, h: f64) -> Shell4<f64> {
    // meridian along +z at radius r0; the normal (−z′, r′) = (−1, 0) points to the axis
    let nodes = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|s| ShellNode {
        r: r0,
        z: length * s,
        theta: std::f64::consts::PI,
        h,
    });
    Shell4::new(nodes, 4, 3).unwrap()
}

#[test]
fn shell_mass_ad_equals_hand_total_mass_and_rigid_section_rotation() {
    let (r0, len, h, rho) = (3.0, 1.2, 0.15, 1.1e-4);
    let el = cylinder_element(r0, len, h);
    // AD = hand at rotated states: element_masses_ad_equal_closed_forms_and_fd_on_random_elements
    let m = shell_mass(&el, rho, &SVector::zeros()).unwrap();
    // total mass ρ 2π R₀ h L
    let vz = SVector::<f64, 12>::from_fn(|i, _| if i % 3 == 1 { 1.0 } else { 0.0 });
    let mass = rho * 2.0 * std::f64::consts::PI * r0 * h * len;
    assert!(rel((vz.transpose() * m * vz)[0], mass) < 1e-13);
    // rigid rotation ω of the section about its centre (R₀, L/2): v = ω e_θ × (X − X_c), the
    // nodes translate and every director turns by ω; T = ½ω²ρ 2πR₀ (h³L + hL³)/12
    let w = 0.7;
    let v = SVector::<f64, 12>::from_fn(|k, _| {
        let z = len * (k / 3) as f64 / 3.0;
        match k % 3 {
            0 => -w * (z - 0.5 * len),
            1 => 0.0,
            _ => w,
        }
    });
    let t_exact =
        0.5 * w * w * rho * 2.0 * std::f64::consts::PI * r0 * (h.powi(3) * len + h * len.powi(3))
            / 12.0;
    assert!(
        rel(
            shell_kinetic_energy(&el, rho, &SVector::zeros(), &v),
            t_exact
        ) < 1e-13
    );
    assert!(rel(0.5 * (v.transpose() * m * v)[0], t_exact) < 1e-13);
}

fn sparse(n: usize, entries: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
    let t: Vec<Triplet<usize, usize, f64>> = entries
        .iter()
        .map(|&(i, j, v)| Triplet::new(i, j, v))
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
}

#[test]
fn known_spectra_complex_pair_rigid_mode_and_dense_equals_arnoldi() {
    // K = [[2, 1], [−1, 2]], M = 1: ω² = 2 ± i, a flutter pair
    let k = sparse(2, &[(0, 0, 2.0), (0, 1, 1.0), (1, 0, -1.0), (1, 1, 2.0)]);
    let m = sparse(2, &[(0, 0, 1.0), (0, 1, 0.0), (1, 0, 0.0), (1, 1, 1.0)]);
    let s = dense_modes(&k, &m, &EigenOptions::new(2)).unwrap();
    assert!(s.asymmetry > 0.5);
    for md in &s.modes {
        assert_eq!(md.kind, ModeKind::Complex);
        assert!((md.omega2 - 2.0).abs() < 1e-12 && (md.omega2_imag.abs() - 1.0).abs() < 1e-12);
        assert!(md.residual < 1e-12);
    }
    // symmetrised: (K + Kᵀ)/2 = 2·1, ω² = 2 twice
    let s = dense_modes(
        &k,
        &m,
        &EigenOptions {
            symmetrize: true,
            ..EigenOptions::new(2)
        },
    )
    .unwrap();
    assert!(s.modes.iter().all(|md| (md.omega2 - 2.0).abs() < 1e-12));
    // a free two-mass spring: one rigid mode, one at ω² = k(1/m₁ + 1/m₂)
    let k = sparse(2, &[(0, 0, 3.0), (0, 1, -3.0), (1, 0, -3.0), (1, 1, 3.0)]);
    let m = sparse(2, &[(0, 0, 1.0), (0, 1, 0.0), (1, 0, 0.0), (1, 1, 2.0)]);
    let s = dense_modes(&k, &m, &EigenOptions::new(2)).unwrap();
    assert_eq!(s.modes[0].kind, ModeKind::Rigid);
    assert_eq!(s.modes[0].omega(), 0.0);
    assert!(rel(s.modes[1].omega2, 4.5) < 1e-13);
    // a chain of 300 springs and masses, fixed at one end: ω_j² = 4(k/m) sin²((2j−1)π/(2(2n+1)))
    let n = 300;
    let mut e = Vec::new();
    let mut me = Vec::new();
    for i in 0..n {
        e.push((i, i, if i + 1 < n { 2.0 } else { 1.0 }));
        me.push((i, i, 1.0));
        if i + 1 < n {
            e.push((i, i + 1, -1.0));
            e.push((i + 1, i, -1.0));
            me.push((i, i + 1, 0.0));
            me.push((i + 1, i, 0.0));
        }
    }
    let (k, m) = (sparse(n, &e), sparse(n, &me));
    let opts = EigenOptions::new(6);
    let a = shift_invert_modes(&k, &m, &opts).unwrap();
    let d = dense_modes(&k, &m, &opts).unwrap();
    for j in 0..6 {
        let exact = 4.0
            * (((2 * j + 1) as f64) * std::f64::consts::PI / (2.0 * (2 * n + 1) as f64))
                .sin()
                .powi(2);
        assert!(rel(a.modes[j].omega2, exact) < 1e-9, "Arnoldi mode {j}");
        assert!(rel(d.modes[j].omega2, exact) < 1e-9, "dense mode {j}");
        assert!(a.modes[j].residual < 1e-9);
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    use dualfem::model::{Dof, Model, ProblemError};
    use dualfem::scenes::modes::{prestressed_disk, PrestressModel, PrestressParams};
    let k = sparse(1, &[(0, 0, 1.0)]);
    assert!(matches!(
        dense_modes(&k, &k, &EigenOptions::new(2)),
        Err(ModalError::TooManyModes {
            requested: 2,
            available: 1
        })
    ));
    assert!(matches!(
        dense_modes(&k, &k, &EigenOptions::new(0)),
        Err(ModalError::NoModes)
    ));
    // a clamped stretched frustum chain: bad density, an unconverged state
    // (the same errors of the discrete route, `dynamics::modes_about` on a hand-built model,
    // are checked in src/discrete/tests.rs)
    let n = 4;
    let pts: Vec<(f64, f64)> = (0..=n).map(|i| (i as f64, 0.0)).collect();
    let mesh = dualfem::mesh::Mesh::meridian(&pts).unwrap();
    let chain = Model::builder(&mesh)
        .membrane(
            "chain",
            "all",
            dualfem::material::Mooney::new(1.75, 0.15).unwrap(),
            0.1,
        )
        .fix("axis", &[Dof::R])
        .prescribe("end", Dof::R, 0.2 * n as f64)
        .fix("end", &[Dof::Z])
        .build()
        .unwrap();
    let u = chain.dilatation(0.2);
    let opts = EigenOptions::new(2);
    for rho in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            chain.modes_about(rho, &u, 1.0, 1e-9, &opts),
            Err(ProblemError::Modal(ModalError::NonPositiveDensity { .. }))
        ));
        assert!(matches!(
            chain.mass(rho, &vec![0.0; chain.dofs().free.len()], 0.0),
            Err(ProblemError::Modal(ModalError::NonPositiveDensity { .. }))
        ));
    }
    assert!(chain.modes_about(1e-6, &u, 1.0, 1e-9, &opts).is_ok());
    let mut off = u.clone();
    off[0] += 0.05;
    assert!(matches!(
        chain.modes_about(1e-6, &off, 1.0, 1e-9, &opts),
        Err(ProblemError::Modal(ModalError::Unconverged { .. }))
    ));
    assert!(matches!(
        chain.modes_about(1e-6, &u, 1.0, 1e-9, &EigenOptions::new(100)),
        Err(ProblemError::Modal(ModalError::TooManyModes { .. }))
    ));
    // and through a scene
    let mut p = PrestressParams::standard();
    p.density = -1.0;
    assert!(prestressed_disk::<f64>(&p, PrestressModel::Axisym(8), 2).is_err());
}

#[test]
fn prestressed_disk_against_bessel_zeros_with_mesh_convergence() {
    use dualfem::scenes::modes::{prestressed_disk, PrestressModel, PrestressParams};
    let p = PrestressParams::standard();
    // axisymmetric: linear elements converge at second order, 20 → 40 frusta cuts the error 4×
    let a20 = prestressed_disk::<f64>(&p, PrestressModel::Axisym(20), 3).unwrap();
    let a40 = prestressed_disk::<f64>(&p, PrestressModel::Axisym(40), 3).unwrap();
    assert_eq!(a40.rows.len(), 3);
    for (r20, r40) in a20.rows.iter().zip(&a40.rows) {
        assert_eq!(r40.name(), format!("m0n{}", r40.n));
        let (e20, e40) = (
            r20.omega / r20.omega_exact - 1.0,
            r40.omega / r40.omega_exact - 1.0,
        );
        assert!(e40 > 0.0 && e40 < 2e-3, "{} {e40}", r40.name());
        assert!((e20 / e40 - 4.0).abs() < 0.3, "order {}", e20 / e40);
    }
    assert!(a40.asymmetry < 1e-14);
    // whole disk of triangles: the identified (m, n) come in the order of the Bessel zeros
    let d = prestressed_disk::<f64>(&p, PrestressModel::Disk { rings: 12 }, 6).unwrap();
    let names: Vec<String> = d.rows.iter().map(|r| r.name()).collect();
    assert_eq!(names, ["m0n1", "m1n1", "m1n1", "m2n1", "m2n1", "m0n2"]);
    for r in &d.rows {
        let e = r.omega / r.omega_exact - 1.0;
        assert!(e > 0.0 && e < 1.5e-2, "{} {e}", r.name());
    }
}

#[test]
fn arnoldi_equals_dense_on_the_prestressed_triangle_disk() {
    let mooney = dualfem::material::Mooney::new(1.75, 0.15).unwrap();
    let (_, disk, u) =
        dualfem::scenes::modes::prestretched_disk(10.0, 6, 0.2, mooney, 0.1).unwrap();
    let opts = EigenOptions::new(12);
    let arnoldi = disk.modes_about(1e-6, &u, 1.0, 1e-9, &opts).unwrap();
    let dense = disk
        .modes_about(
            1e-6,
            &u,
            1.0,
            1e-9,
            &EigenOptions {
                dense_limit: usize::MAX,
                ..opts
            },
        )
        .unwrap();
    assert_eq!(dense.method, dualfem::dynamics::Method::DenseSymmetric);
    assert_eq!(
        arnoldi.method,
        dualfem::dynamics::Method::ShiftInvertArnoldi
    );
    for (a, d) in arnoldi.modes.iter().zip(&dense.modes) {
        assert!(rel(a.omega2, d.omega2) < 1e-9, "{} {}", a.omega2, d.omega2);
        assert_eq!(a.kind, ModeKind::Oscillatory);
    }
}

/// Modes through a built problem: the mass summed over several parts, and typed errors for a
/// bad density, a state out of equilibrium and a part of bars. (Its spectrum equals the
/// discrete route's — a hand-built model, its `MassAssembler` and `dynamics::modes_about` — to
/// 1e-13: `problem_modes_equal_the_discrete_route` in src/discrete/tests.rs.)
#[test]
fn problem_modes_refuse_bad_input_and_sum_the_mass_over_parts() {
    use dualfem::model::{Dof, Model, ProblemError, XYZ};
    let n = 6;
    let pts: Vec<(f64, f64)> = (0..=n).map(|i| (i as f64, 0.0)).collect();
    let mesh = dualfem::mesh::Mesh::meridian(&pts).unwrap();
    let mooney = dualfem::material::Mooney::new(1.75, 0.15).unwrap();
    let chain = Model::builder(&mesh)
        .membrane("chain", "all", mooney, 0.1)
        .fix("axis", &[Dof::R])
        .prescribe("end", Dof::R, 0.2 * n as f64)
        .fix("end", &[Dof::Z])
        .build()
        .unwrap();
    let x_ref = chain.reference();
    let u: Vec<f64> = chain
        .dofs()
        .free
        .iter()
        .map(|&d| if d % 2 == 0 { 0.2 * x_ref[d] } else { 0.0 })
        .collect();
    let opts = EigenOptions::new(3);
    assert_eq!(
        chain
            .modes_about(1e-6, &u, 1.0, 1e-9, &opts)
            .unwrap()
            .modes
            .len(),
        3
    );
    for rho in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            chain.modes_about(rho, &u, 1.0, 1e-9, &opts),
            Err(ProblemError::Modal(ModalError::NonPositiveDensity { .. }))
        ));
    }
    let mut off = u.clone();
    off[0] += 0.05;
    assert!(matches!(
        chain.modes_about(1e-6, &off, 1.0, 1e-9, &opts),
        Err(ProblemError::Modal(ModalError::Unconverged { .. }))
    ));
    assert!(matches!(
        chain.modes_about(1e-6, &u, 1.0, 1e-9, &EigenOptions::new(0)),
        Err(ProblemError::Modal(ModalError::NoModes))
    ));
    // two parts (the same sheet split in halves) give the one-part mass; bars have none
    let mut sheet = dualfem::mesh::Mesh::<f64>::rectangle(2.0, 1.0, 4, 2).unwrap();
    let nt = sheet.triangles.len();
    sheet
        .add_cell_set(
            "left",
            dualfem::mesh::CellKind::Triangle,
            (0..nt / 2).collect(),
        )
        .unwrap();
    sheet
        .add_cell_set(
            "right",
            dualfem::mesh::CellKind::Triangle,
            (nt / 2..nt).collect(),
        )
        .unwrap();
    sheet.add_segments_on("stiffener", "y1").unwrap();
    fn clamp(b: dualfem::model::ModelBuilder<'_, f64>) -> dualfem::model::ModelBuilder<'_, f64> {
        b.fix("x0", &XYZ).fix("x1", &XYZ)
    }
    let whole = clamp(Model::builder(&sheet).membrane("skin", "all", mooney, 0.1))
        .build()
        .unwrap();
    let halves = clamp(
        Model::builder(&sheet)
            .membrane("left", "left", mooney, 0.1)
            .membrane("right", "right", mooney, 0.1),
    )
    .build()
    .unwrap();
    let zero = vec![0.0; whole.dofs().free.len()];
    let (m1, m2) = (
        whole.mass(2.0, &zero, 0.0).unwrap().to_dense(),
        halves.mass(2.0, &zero, 0.0).unwrap().to_dense(),
    );
    assert!((&m1 - &m2).norm_l2() <= 1e-14 * m1.norm_l2(), "split mass");
    let steel = dualfem::material::Hookean::new(2.1e6, 0.3).unwrap();
    let stiffened = clamp(
        Model::builder(&sheet)
            .membrane("skin", "all", mooney, 0.1)
            .bars("stiffener", "stiffener", steel, 0.5),
    )
    .build()
    .unwrap();
    assert!(matches!(
        stiffened.mass(2.0, &zero, 0.0),
        Err(ProblemError::NoMass { part }) if part == "stiffener"
    ));
}

#[test]
fn inflated_disk_modes_converge_and_the_load_stiffness_matters() {
    use dualfem::scenes::modes::{inflated_disk_axisym, InflatedParams};
    let mut ip = InflatedParams::standard();
    ip.pressures = vec![0.06];
    let a = inflated_disk_axisym::<f64>(&ip, 50).unwrap();
    let b = inflated_disk_axisym::<f64>(&ip, 100).unwrap();
    let (pa, pb) = (&a.pressures[0], &b.pressures[0]);
    for i in 0..4 {
        assert!(rel(pa.omega[i], pb.omega[i]) < 1e-3, "mode {i}");
        assert!(pb.omega[i] > 0.0 && pb.kinds[i] == ModeKind::Oscillatory);
        // the clamped disk's assembled K is symmetric (the pressure work is p·ΔV): symmetrising
        // changes nothing
        assert!(rel(pb.omega_symmetrized[i], pb.omega[i]) < 1e-9);
    }
    assert!(pb.asymmetry < 1e-12);
    // dropping the follower load stiffness raises the lowest frequency by a quarter at 0.06
    assert!(pb.omega_no_load_stiffness[0] / pb.omega[0] > 1.2);
    assert!(pb.omega.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn balloon_breathing_mode_against_closed_form_and_vanishing_at_the_pressure_maximum() {
    use dualfem::exact::balloon::balloon_pressure_maximum;
    use dualfem::scenes::{balloon, modes::balloon_modes};
    let mut p = balloon::Params::standard();
    p.max_stretch = 2.0;
    for (name, pts) in balloon_modes::<f64>(&p, 1e-6).unwrap() {
        let c2 = if name == "mooney" { p.c2 } else { 0.0 };
        let (lm, _) = balloon_pressure_maximum(p.c1, c2, p.radius, p.thickness).unwrap();
        let w = pts
            .windows(2)
            .find(|w| w[0].omega2_fe > 0.0 && w[1].omega2_fe <= 0.0)
            .expect("sign change");
        assert!(w[0].stretch <= lm + 1e-3 && w[1].stretch >= lm - 1e-3);
        let scale = pts[0].omega2_exact.abs();
        for q in &pts {
            assert!(
                (q.omega2_fe - q.omega2_exact).abs() < 2e-3 * scale,
                "{name} {q:?}"
            );
            assert!(q.overlap > 0.99);
        }
    }
}

#[test]
fn suddenly_pressurised_disk_oscillates_at_the_lowest_frequency() {
    use dualfem::scenes::modes::{sudden_pressure_disk, InflatedParams};
    // a 1 % pressure step at 0.06 kg/cm²: nearly linear; Newmark with 40 steps per period
    // elongates the period by (2π/40)²/12 ≈ 0.2 %
    let s =
        sudden_pressure_disk::<f64>(&InflatedParams::standard(), 40, 0.06, 0.0606, 40, 4).unwrap();
    let e = s.period_fe / s.period_linear - 1.0;
    assert!(e > 0.0 && e < 5e-3, "period error {e}");
    assert!(s.pole.iter().all(|(_, z)| z.is_finite()));
}

#[test]
fn disk_transient_period_is_2pi_over_omega1_elongated_as_the_trapezoidal_rule_says() {
    use dualfem::dynamics::transient::period_elongation;
    use dualfem::scenes::disk_transient::{run, Params};
    let p = Params::standard();
    let r = run(&p).unwrap();
    assert_eq!(r.runs.len(), p.steps_per_period.len());
    for s in &r.runs {
        let x = r.omega1 * s.dt;
        assert!((x - 2.0 * std::f64::consts::PI / s.steps_per_period as f64).abs() < 1e-12);
        let e = s.period_fe / s.period_linear - 1.0;
        let exact = period_elongation(x);
        // a 1 % step over eight periods: the measured period is the rule's elongation of 2π/ω₁
        // to 0.2 % (Δt = T₁/10), 0.18 %, 0.36 % and 0.87 % (T₁/80) of that elongation — the
        // rest, 1–6·10⁻⁵ of T₁, is what the amplitude and the other modes add; 2 % allowed
        assert!(
            (e - exact).abs() < 0.02 * exact,
            "N = {}: {e} against {exact}",
            s.steps_per_period
        );
        // the history starts at rest at the p₀ state
        assert_eq!(s.pole[0], (0.0, r.pole_start));
        assert_eq!(s.pole.len(), s.steps_per_period * p.periods + 1);
        assert!(s.pole.iter().all(|(_, z)| z.is_finite()));
    }
    // at Δt = T₁/10 the exact discrete form (3.2075 %) and its leading term (ωΔt)²/12 (3.2899 %)
    // differ by 8·10⁻⁴; the measurement (3.2137 %) sides with the exact form by a factor > 10
    let s = &r.runs[0];
    assert_eq!(s.steps_per_period, 10);
    let x = r.omega1 * s.dt;
    let e = s.period_fe / s.period_linear - 1.0;
    assert!((e - period_elongation(x)).abs() * 10.0 < (e - x * x / 12.0).abs());
    // a rising pressure lifts the pole: the static state at p₁ lies above the start
    assert!(r.pole_static > r.pole_start);
}

#[test]
fn same_stretch_difference_is_exact_on_quadratics_and_skips_points_outside() {
    use dualfem::scenes::modes::same_stretch_difference;
    let f = |x: f64| 3.0 - 2.0 * x + 0.5 * x * x;
    let reference: Vec<(f64, f64)> = [1.0, 1.1, 1.3, 1.6, 2.0].map(|x| (x, f(x))).to_vec();
    let other: Vec<(f64, f64)> = [0.9, 1.05, 1.45, 1.99, 2.1]
        .map(|x| (x, f(x) + 1e-3))
        .to_vec();
    let d = same_stretch_difference(&reference, &other);
    assert_eq!(d.len(), 3);
    for (x, v) in d {
        assert!((v - 1e-3).abs() < 1e-13, "{x}: {v}");
    }
}

#[test]
fn balloon_breathing_in_f32_matches_f64_at_the_same_stretch_within_f32_rounding() {
    use dualfem::scenes::balloon;
    use dualfem::scenes::modes::{balloon_modes, same_stretch_difference, BreathingPoint};
    let p = balloon::Params::standard();
    let error = |pts: &[BreathingPoint]| -> Vec<(f64, f64)> {
        pts.iter()
            .map(|q| (q.stretch, q.omega2_fe - q.omega2_exact))
            .collect()
    };
    let a = balloon_modes::<f64>(&p, 1e-6).unwrap();
    let b = balloon_modes::<f32>(&p, 1e-6).unwrap();
    let eps = f32::EPSILON as f64;
    for ((name, pa), (_, pb)) in a.iter().zip(&b) {
        let scale = pa.iter().map(|q| q.omega2_exact.abs()).fold(0.0, f64::max);
        let d = same_stretch_difference(&error(pa), &error(pb));
        // every f32 point but the last (past the f64 path's end) is compared
        assert!(
            d.len() + 1 >= pb.len(),
            "{name}: {} of {}",
            d.len(),
            pb.len()
        );
        let worst = d.iter().map(|(_, v)| v.abs()).fold(0.0, f64::max) / scale;
        // The breathing ω² = ΦᵀKΦ/ΦᵀMΦ is a small difference of large stiffness terms: along
        // the path Φᵀ|K|Φ / |ΦᵀKΦ| ≥ 300 (10⁴ near the pressure extrema), and rounding each
        // entry of K to ε_f32 moves ω² by up to ε_f32·Φᵀ|K|Φ/ΦᵀMΦ, measured ≤ 3.8·10⁻⁵ of
        // max ω² along both paths. Measured: 1.1·10⁻⁵ (Mooney, at stretch 3.8) and 6.1·10⁻⁶
        // (neo-Hookean, at 1.73).
        assert!(worst < 4e-5, "{name}: {worst:e}");
        // and f32 is f32: it differs from f64 by more than its own rounding of ω²
        assert!(worst > eps, "{name}: {worst:e}");
    }
}
