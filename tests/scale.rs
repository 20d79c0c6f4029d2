//! Scale machinery: the precomputed-pattern assembly equals a plain dense sum of element blocks
//! (sequential and coloured-parallel paths, rotated frames), the residual-only evaluation equals
//! the full one, inertia from simplicial and supernodal L D Lᵀ equals the dense eigenvalue count,
//! the symbolic analysis follows a change of pattern, bad mesh requests are typed errors, and
//! the VTK files read back as written.
use dualfem::material::Mooney;
use dualfem::membrane::fields::membrane_fields;
use dualfem::membrane::mesh::{check_rectangle, MeshError, TriMesh};
use dualfem::membrane::Tri3;
use dualfem::mesh::Mesh;
use dualfem::model::{Element, Model, Problem, XYZ};
use dualfem::report::vtk::{read_vtu, write_vtu, Field, TriangleMesh, VtkError};
use dualfem::scenes::scale::{self, free_dofs, Params, ScaleError};
use dualfem::solve::linear::{LinearError, LinearSolver, Ordering, Storage, Subdomains};
use dualfem::solve::{newton, AsSparse, Equilibrium, NewtonOptions};
use nalgebra::{DMatrix, SVector};

fn membrane(cells: usize) -> (Mesh<f64>, Problem<f64>) {
    scale::build::<f64>(&Params::issue9(), cells).unwrap()
}

/// A deformed state: a bulge plus a little in-plane shear, at load factor λ.
fn state(problem: &Problem<f64>) -> Vec<f64> {
    let x_ref = problem.reference();
    (0..problem.n())
        .map(|i| {
            let d = problem.dofs().free[i];
            let x = x_ref[d - d % 3];
            let y = x_ref[d - d % 3 + 1];
            let bump = (x * 0.314).sin() * (y * 0.314).sin();
            match d % 3 {
                2 => 0.4 * bump,
                0 => 0.01 * bump * (y - 5.0),
                _ => -0.01 * bump * (x - 5.0),
            }
        })
        .collect()
}

/// R and K by a dense sum of element blocks over the free dofs (no rotations): the triangles of
/// the mesh built one by one, the scale membrane's law and pressure.
fn dense_reference(
    mesh: &Mesh<f64>,
    problem: &Problem<f64>,
    u: &[f64],
    lambda: f64,
) -> (Vec<f64>, DMatrix<f64>) {
    let params = Params::issue9();
    let material = Mooney::new(params.c1, params.c2).unwrap();
    let n = problem.n();
    let full = problem.full_displacement(u, lambda);
    let x_ref = problem.reference();
    let equation = &problem.dofs().equation;
    let mut r = vec![0.0; n];
    let mut k = DMatrix::zeros(n, n);
    let p = params.pressure * lambda;
    for t in &mesh.triangles {
        let e = Tri3::new(t.map(|n| mesh.nodes[n]), params.thickness).unwrap();
        let conn: [usize; 9] = std::array::from_fn(|i| 3 * t[i / 3] + i % 3);
        let xr = SVector::<f64, 9>::from_fn(|i, _| x_ref[conn[i]]);
        let ue = SVector::<f64, 9>::from_fn(|i, _| full[conn[i]]);
        let (_, f, ke) = e.internal(&material, &xr, &ue, &[], 0.0).unwrap();
        let (q, l) = Element::<f64, Mooney<f64>, 9>::pressure_load(&e, &(xr + ue));
        for a in 0..9 {
            let Some(i) = equation[conn[a]] else {
                continue;
            };
            r[i] += f[a] - q[a] * p;
            for b in 0..9 {
                if let Some(j) = equation[conn[b]] {
                    k[(i, j)] += ke[(a, b)] - l[(a, b)] * p;
                }
            }
        }
    }
    (r, k)
}

fn to_dense(k: &impl AsSparse<f64>) -> DMatrix<f64> {
    let k = k.sparse();
    let mut d = DMatrix::zeros(k.nrows(), k.ncols());
    for j in 0..k.ncols() {
        for p in k.col_ptr()[j]..k.col_ptr()[j + 1] {
            d[(k.row_idx()[p], j)] += k.val()[p];
        }
    }
    d
}

#[test]
fn assembly_equals_the_dense_sum_of_element_blocks() {
    // 4 × 4 cells: 32 elements, sequential; 20 × 20: 800 elements, coloured and parallel
    for cells in [4, 20] {
        let (mesh, problem) = membrane(cells);
        let part = problem.parts()[0];
        assert_eq!(problem.n(), free_dofs(cells));
        assert_eq!(
            part.colors() > 0,
            cells == 20,
            "parallel path only for the larger mesh"
        );
        let u = state(&problem);
        let ev = problem.evaluate(&u, 0.7).unwrap();
        let (r, k) = dense_reference(&mesh, &problem, &u, 0.7);
        let kd = to_dense(&ev.tangent);
        let kmax = k.amax();
        assert!(
            (&kd - &k).amax() <= 1e-13 * kmax,
            "{cells}: K differs by {}",
            (&kd - &k).amax()
        );
        let rmax = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in ev.residual.iter().zip(&r) {
            assert!(
                (a - b).abs() <= 1e-13 * rmax.max(1e-300),
                "{cells}: R {a} vs {b}"
            );
        }
        // the pattern holds exactly the couplings of the mesh: no entry beyond the elements'
        let nnz = part.pattern().row_idx().len();
        assert_eq!(nnz, ev.tangent.as_ref().row_idx().len());
        let structural = (0..problem.n())
            .flat_map(|i| (0..problem.n()).map(move |j| (i, j)))
            .filter(|&(i, j)| k[(i, j)] != 0.0)
            .count();
        assert!(structural <= nnz);
        // symmetric (clamped boundary: the pressure work is a potential), flagged as such
        assert!(ev.is_symmetric());
        assert_eq!(
            ev.is_symmetric(),
            dualfem::solve::asymmetry(&ev.tangent) <= 1e-10
        );
    }
}

#[test]
fn parallel_assembly_does_not_depend_on_the_threads() {
    let (_, problem) = membrane(24);
    let u = state(&problem);
    let a = problem.evaluate(&u, 1.0).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let b = one.install(|| problem.evaluate(&u, 1.0).unwrap());
    assert_eq!(
        a.residual, b.residual,
        "same summation order on 1 and 2 threads"
    );
    assert_eq!(a.tangent.as_ref().val(), b.tangent.as_ref().val());
    assert_eq!(a.load, b.load);
}

#[test]
fn rotated_frames_assemble_as_before() {
    // a disk sector with a skew symmetry plane (rotated frames), > 512 elements: the coloured
    // path with rotations; R of the rotated problem is T R of the plain one at the same state
    let beta = 30f64.to_radians();
    let mesh = Mesh::<f64>::sector(2.0, beta, 24, 1).unwrap();
    assert!(mesh.triangles.len() > 512);
    let pose = || {
        Model::builder(&mesh)
            .membrane("disk", "all", Mooney::new(1.75, 0.18).unwrap(), 0.02)
            .follower_pressure("all", 0.05)
    };
    let plain = pose().build().unwrap();
    // the far plane's nodes in the frame (along, normal to) the ray θ = β, normal held
    let rotated = pose()
        .vertical_symmetry("symmetry_1", beta)
        .build()
        .unwrap();
    assert!(rotated.parts()[0].colors() > 0);
    let (c, s) = (beta.cos(), beta.sin());
    let on_plane = plain.set("symmetry_1").unwrap().to_vec();
    assert_eq!(rotated.n(), plain.n() - on_plane.len());
    // a state that slides along the plane (no normal displacement there)
    let mut u: Vec<f64> = (0..plain.n())
        .map(|i| 0.01 * ((i as f64) * 0.37).sin())
        .collect();
    for &node in &on_plane {
        let (a, b) = (3 * node, 3 * node + 1);
        let along = c * u[a] + s * u[b];
        (u[a], u[b]) = (c * along, s * along);
    }
    // the same physical state in the rotated unknowns: ũ = T u, at the rotated problem's free dofs
    let mut ut = u.clone();
    for &node in &on_plane {
        let (a, b) = (3 * node, 3 * node + 1);
        ut[a] = c * u[a] + s * u[b];
        ut[b] = -s * u[a] + c * u[b];
    }
    let free = &rotated.dofs().free;
    let ut: Vec<f64> = free.iter().map(|&d| ut[d]).collect();
    let ra = plain.evaluate(&u, 1.0).unwrap();
    let rb = rotated.evaluate(&ut, 1.0).unwrap();
    let scale = ra.residual.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut expected = ra.residual.clone();
    for &node in &on_plane {
        let (a, b) = (3 * node, 3 * node + 1);
        expected[a] = c * ra.residual[a] + s * ra.residual[b];
        expected[b] = -s * ra.residual[a] + c * ra.residual[b];
    }
    for (x, &d) in rb.residual.iter().zip(free) {
        let y = expected[d];
        assert!((x - y).abs() <= 1e-12 * scale, "dof {d}: {x} vs {y}");
    }
    assert!((ra.energy - rb.energy).abs() <= 1e-12 * ra.energy.abs());
}

#[test]
fn residual_only_evaluation_equals_the_full_one() {
    for cells in [5, 20] {
        let (_, problem) = membrane(cells);
        let u = state(&problem);
        let full = problem.evaluate(&u, 0.9).unwrap();
        let r = problem.parts()[0].residual(&u, 0.9).unwrap();
        assert_eq!(r.residual, full.residual, "same sums in the same order");
        assert_eq!(r.energy, full.energy);
        assert!(r.energy > 0.0);
    }
}

/// Number of eigenvalues below zero of a dense symmetric matrix.
fn negative_eigenvalues(k: &DMatrix<f64>) -> (usize, f64) {
    let sym = (k + k.transpose()) * 0.5;
    let ev = sym.symmetric_eigen().eigenvalues;
    let gap = ev.iter().fold(f64::INFINITY, |m, v| m.min(v.abs()));
    (ev.iter().filter(|v| **v < 0.0).count(), gap)
}

#[test]
fn inertia_from_simplicial_and_supernodal_factors_is_the_eigenvalue_count() {
    let (_, problem) = membrane(10);
    let ev = problem.evaluate(&state(&problem), 1.0).unwrap();
    let kd = to_dense(&ev.tangent);
    let mut eig: Vec<f64> = ((&kd + kd.transpose()) * 0.5)
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .copied()
        .collect();
    eig.sort_by(f64::total_cmp);
    // shift to midway between two eigenvalues a third of the way up: an indefinite matrix
    let m = eig.len() / 3;
    let sigma = 0.5 * (eig[m] + eig[m + 1]);
    let mut shifted = ev.tangent.clone();
    {
        let cp = shifted.as_ref().col_ptr().to_vec();
        let ri = shifted.as_ref().row_idx().to_vec();
        let v = shifted.val_mut();
        for j in 0..problem.n() {
            for p in cp[j]..cp[j + 1] {
                if ri[p] == j {
                    v[p] -= sigma;
                }
            }
        }
    }
    let (neg, gap) = negative_eigenvalues(&to_dense(&shifted));
    assert_eq!(neg, m + 1);
    assert!(gap > 1e-8 * kd.amax(), "well separated from zero");
    let rhs: Vec<f64> = (0..problem.n()).map(|i| (i as f64 * 0.1).cos()).collect();
    let mut solutions = Vec::new();
    for storage in [Storage::Simplicial, Storage::Supernodal, Storage::Auto] {
        for ordering in [Ordering::Amd, Ordering::Metis, Ordering::Natural] {
            let mut lin = LinearSolver::with_options(ordering, storage);
            let info = lin.analyse(shifted.as_ref()).unwrap();
            match storage {
                Storage::Simplicial => assert!(!info.supernodal),
                Storage::Supernodal => assert!(info.supernodal),
                Storage::Auto => {}
            }
            let f = lin.factor_symmetric(shifted.as_ref()).unwrap();
            assert_eq!(
                f.inertia.map(|i| i.negative),
                Some(m + 1),
                "{storage:?} {ordering:?}"
            );
            solutions.push(f.solve(&rhs).unwrap());
        }
    }
    for x in &solutions[1..] {
        for (a, b) in x.iter().zip(&solutions[0]) {
            assert!((a - b).abs() <= 1e-8 * b.abs().max(1.0), "{a} vs {b}");
        }
    }
}

#[test]
fn symmetric_only_factorisation_reports_a_singular_start_without_lu() {
    // the flat, unstressed interior: no transverse stiffness, so L D Lᵀ meets zero pivots
    // the scale membrane's mesh and law, its edge clamped with no pre-stretch and no pressure
    let (mesh, _) = membrane(6);
    let p = Params::issue9();
    let problem = Model::builder(&mesh)
        .membrane(
            "membrane",
            "all",
            Mooney::new(p.c1, p.c2).unwrap(),
            p.thickness,
        )
        .fix("edge", &XYZ)
        .build()
        .unwrap();
    let ev = problem.evaluate(&vec![0.0; problem.n()], 1.0).unwrap();
    let mut lin = LinearSolver::new();
    assert!(matches!(
        lin.factor_symmetric(ev.tangent.as_ref()).map(|_| ()),
        Err(LinearError::Singular { .. })
    ));
}

#[test]
fn the_symbolic_analysis_follows_a_change_of_pattern() {
    let mut lin = LinearSolver::new();
    for cells in [6, 9, 6] {
        let (_, problem) = membrane(cells);
        let rep = newton(
            &problem,
            &mut lin,
            vec![0.0; problem.n()],
            1.0,
            &NewtonOptions::for_precision::<f64>(),
        )
        .unwrap();
        assert!(rep.iterations > 0);
        let f = lin.factor(rep.evaluation.tangent.as_ref(), true).unwrap();
        let b = rep.evaluation.load.clone();
        let x = f.solve(&b).unwrap();
        assert!(x.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn the_pressurised_membrane_converges_and_bulges_symmetrically() {
    let cells = 8;
    let (mesh, problem) = membrane(cells);
    let mut lin = LinearSolver::new();
    let rep = newton(
        &problem,
        &mut lin,
        vec![0.0; problem.n()],
        1.0,
        &NewtonOptions::for_precision::<f64>(),
    )
    .unwrap();
    // every solve checked and recorded (issue 19, item 5): one per iteration, at round-off
    assert_eq!(rep.linear_residuals.len(), rep.iterations);
    assert!(
        rep.linear_residuals.iter().all(|&r| r < 1e-12),
        "{:?}",
        rep.linear_residuals
    );
    let x = problem.positions(&rep.u, 1.0);
    let id = |i: usize, j: usize| j * (cells + 1) + i;
    let centre = x[3 * id(cells / 2, cells / 2) + 2];
    assert!(centre > 0.0, "the pressure pushes toward +z");
    // the mesh's alternating diagonals keep the reflections x ↔ y and x ↔ 10 − x symmetries
    for j in 0..=cells {
        for i in 0..=cells {
            let w = x[3 * id(i, j) + 2];
            assert!((w - x[3 * id(j, i) + 2]).abs() <= 1e-9 * centre);
            assert!((w - x[3 * id(cells - i, j) + 2]).abs() <= 1e-9 * centre);
        }
    }
    // small-deflection membrane: T ∇²w = −p on the pre-stretched square of side λa, with the
    // equibiaxial Mooney tension per unit current length T = 2(λ² − λ⁻⁴)(C₁ + C₂λ²) h₀/λ²
    // (λ = 1.05); the Poisson problem on a square gives w₀ = 0.07367 p (λa)²/T at the centre
    let p = Params::issue9();
    let l: f64 = 1.0 + p.prestretch;
    let t = 2.0 * (l * l - l.powi(-4)) * (p.c1 + p.c2 * l * l) * p.thickness / (l * l);
    let w0 = 0.07367 * p.pressure * (l * p.side).powi(2) / t;
    assert!(
        (centre - w0).abs() <= 0.03 * w0,
        "centre {centre} vs membrane solution {w0}"
    );
    assert_eq!(mesh.nodes.len(), (cells + 1).pow(2));
}

#[test]
fn bad_mesh_requests_are_typed_errors_before_allocation() {
    assert!(matches!(
        TriMesh::<f64>::try_rectangle(1.0, 1.0, 0, 4),
        Err(MeshError::NoCells { nx: 0, ny: 4 })
    ));
    assert!(matches!(
        TriMesh::<f64>::try_rectangle(f64::NAN, 1.0, 2, 2),
        Err(MeshError::BadSize { name: "lx", .. })
    ));
    assert!(matches!(
        TriMesh::<f64>::try_rectangle(1.0, -1.0, 2, 2),
        Err(MeshError::BadSize { name: "ly", .. })
    ));
    assert!(matches!(
        TriMesh::<f64>::try_rectangle(1.0, f64::INFINITY, 2, 2),
        Err(MeshError::BadSize { .. })
    ));
    assert!(matches!(
        check_rectangle(1.0, 1.0, usize::MAX, 2, 1),
        Err(MeshError::Overflow { .. })
    ));
    // 10⁶ × 10⁶ cells: petabytes, refused by the memory check (nothing is allocated)
    assert!(matches!(
        TriMesh::<f64>::try_rectangle(1.0, 1.0, 1_000_000, 1_000_000),
        Err(MeshError::TooLarge { .. })
    ));
    let mut p = Params::issue9();
    assert!(matches!(
        scale::build::<f64>(&p, 0),
        Err(ScaleError::Mesh(MeshError::NoCells { .. }))
    ));
    assert!(matches!(
        scale::build::<f64>(&p, 200_000),
        Err(ScaleError::Mesh(MeshError::TooLarge { .. }))
    ));
    p.pressure = f64::NAN;
    assert!(matches!(
        scale::build::<f64>(&p, 4),
        Err(ScaleError::Mesh(MeshError::BadSize {
            name: "pressure",
            ..
        }))
    ));
    assert!(
        TriMesh::<f64>::try_rectangle(1.0, 2.0, 3, 2)
            .unwrap()
            .triangles
            .len()
            == 12
    );
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir()
        .join(format!("dualfem-scale-{}", std::process::id()))
        .join(name)
}

#[test]
fn vtk_files_read_back_as_written() {
    let cells = 6;
    let (mesh, problem) = membrane(cells);
    let mut lin = LinearSolver::new();
    let rep = newton(
        &problem,
        &mut lin,
        vec![0.0; problem.n()],
        1.0,
        &NewtonOptions::for_precision::<f64>(),
    )
    .unwrap();
    let x = problem.positions(&rep.u, 1.0);
    let p = Params::issue9();
    let (elements, connectivity) = TriMesh::<f64>::rectangle(p.side, p.side, cells, cells)
        .unwrap()
        .elements(p.thickness)
        .unwrap();
    let vtk = membrane_fields(
        problem.reference(),
        &elements,
        &connectivity,
        &Mooney::new(p.c1, p.c2).unwrap(),
        &x,
        &[],
    )
    .unwrap();
    let path = temp("membrane.vtu");
    write_vtu(&path, "test", &vtk).unwrap();
    let back = read_vtu(&path).unwrap();
    assert_eq!(
        back, vtk,
        "positions, triangles and every field round-trip exactly"
    );
    let names: Vec<&str> = back.cell_fields.iter().map(|f| f.name.as_str()).collect();
    assert!(names.contains(&"principal_stretch") && names.contains(&"thickness_cm"));
    // thickness h = h₀/(λ₁λ₂) below h₀ everywhere under the pre-stretch; stretches > 1
    let h = &back
        .cell_fields
        .iter()
        .find(|f| f.name == "thickness_cm")
        .unwrap()
        .values;
    assert!(h.iter().all(|&v| v > 0.0 && v < 0.02));
    let d = &back.point_fields[0];
    assert_eq!(
        (d.name.as_str(), d.components, d.values.len()),
        ("displacement_cm", 3, 3 * mesh.nodes.len())
    );
    let _ = std::fs::remove_file(&path);
}

#[test]
fn inconsistent_vtk_data_are_refused() {
    let mesh = TriangleMesh {
        points: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        cells: vec![[0, 1, 2]],
        point_fields: vec![Field::new("u", 3, vec![0.0; 6])],
        cell_fields: vec![],
    };
    assert!(matches!(
        write_vtu(&temp("bad.vtu"), "bad", &mesh),
        Err(VtkError::Data(_))
    ));
    let mut nan = mesh.clone();
    nan.point_fields[0].values = vec![f64::NAN; 9];
    assert!(matches!(
        write_vtu(&temp("nan.vtu"), "bad", &nan),
        Err(VtkError::Data(_))
    ));
    let mut out_of_range = mesh;
    out_of_range.point_fields.clear();
    out_of_range.cells = vec![[0, 1, 3]];
    assert!(matches!(
        write_vtu(&temp("range.vtu"), "bad", &out_of_range),
        Err(VtkError::Data(_))
    ));
    assert!(matches!(
        read_vtu::<3>(&temp("missing.vtu")),
        Err(VtkError::File { .. })
    ));
}

/// The scale CSV's contract (issue 19, item 6) and its figure drawn from the rows alone: a
/// measured size gives a `newton` row with its resolved ordering, a time to solution above the
/// Newton iterations' own cost, and a linear residual at round-off (the solve's check refuses
/// backward errors above 1e-8); the ordering study gives one `factor_only` row per ordering;
/// FElupe's points are `peer` rows naming their source. Every series of every panel has points.
#[test]
fn the_scale_table_keeps_its_columns_and_draws_every_series_from_its_rows() {
    use dualfem::app::figures::scale::{scale_charts, scale_table};
    use dualfem::scenes::scale::{compare_orderings, measure};
    let p = Params::issue9();
    let (q, u) = measure(&p, 10, Ordering::Auto, Subdomains::Auto, 1, &mut |_| {}).unwrap();
    assert_eq!(q.ordering, Ordering::Amd);
    assert!(q.linear_residual < 1e-12, "{}", q.linear_residual);
    assert!(q.time_to_solution_s() > q.newton_s && q.newton_s > 0.0);
    let orderings = compare_orderings(&p, 10, &u, usize::MAX).unwrap();
    assert_eq!(orderings.len(), 3);
    let t = scale_table(&[q], &orderings).unwrap();
    for c in [
        "elements",
        "dofs",
        "evaluate_s",
        "factor_s",
        "solve_s",
        "iteration_s",
        "iterations",
        "peak_memory_mb",
        "time_to_solution_s",
        "ordering",
        "method",
        "linear_residual",
    ] {
        assert!(t.column(c).is_some(), "{c}");
    }
    let method = |m: &str| {
        t.rows
            .iter()
            .filter(|r| t.text(r, "method") == Some(m))
            .count()
    };
    assert_eq!(
        (method("newton"), method("factor_only"), method("peer")),
        (1, 3, 2)
    );
    assert!(t
        .rows
        .iter()
        .filter(|r| t.text(r, "method") == Some("peer"))
        .all(|r| t.text(r, "source").is_some_and(|s| s.contains("FElupe"))));
    let charts = scale_charts(&t);
    assert_eq!(charts.len(), 6);
    for c in &charts {
        for s in &c.series {
            assert!(!s.points.is_empty(), "{}: {}", c.title, s.label);
        }
    }
}
