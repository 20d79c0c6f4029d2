//! Parts, the Hookean membrane (Oden & Kubitza Eqs. 53–56), the bar, and the §6.1 stiffened panel
//! against Kuhn's shear-lag theory; bad input.
use dualfem::material::{Hookean, MaterialError, MembraneEnergy};
use dualfem::membrane::bar::hand_force_and_stiffness;
use dualfem::membrane::{Axisym2, Bar2, Bar2Error, Tri3};
use dualfem::mesh::{CellKind, Mesh};
use dualfem::model::{BuildError, Dof, Model, ModelBuilder};
use dualfem::parts::{bar_elements, PartsError};
use dualfem::scenes::panel::{self, PanelError, Params};
use dualfem::solve::{Equilibrium, Evaluation, Evolution};
use dualfem::verify::{rng as seeded, Check, Rng};
use nalgebra::{DMatrix, SVector, Vector3};
use rand::Rng as _;

/// Uniform in [−1, 1) from the crate's one seeded generator (`verify::rng`, PCG64).
fn sym(g: &mut Rng) -> f64 {
    g.random_range(-1.0..1.0)
}

fn dense(ev: &Evaluation<f64>) -> DMatrix<f64> {
    let k = ev.tangent.as_ref();
    let n = k.ncols();
    let mut d = DMatrix::zeros(n, n);
    for j in 0..n {
        for p in k.col_ptr()[j]..k.col_ptr()[j + 1] {
            d[(k.row_idx()[p], j)] += k.val()[p];
        }
    }
    d
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale.max(1e-300)
}

/// A pressurised, pre-stretched 4 × 3 rectangle of Hookean triangles with bars along two mesh
/// lines (y = 1 and x = 2), over one node set; boundary held (stretched in x at load factor 1).
/// Cell sets: `all`, `left` and `right` (the first and second half of the triangles), `bars`
/// (the bars), `bars a` and `bars b` (its first three and the rest); node set `boundary`, and
/// `load`, the interior node at (1, 1).
fn fixture() -> Mesh<f64> {
    let (nx, ny) = (4, 3);
    let mut mesh = Mesh::<f64>::rectangle(4.0, 3.0, nx, ny).unwrap();
    let n = mesh.triangles.len();
    mesh.add_cell_set("left", CellKind::Triangle, (0..n / 2).collect())
        .unwrap();
    mesh.add_cell_set("right", CellKind::Triangle, (n / 2..n).collect())
        .unwrap();
    let boundary = mesh.nodes_where(|x| {
        x.x < 1e-12 || x.y < 1e-12 || (x.x - 4.0).abs() < 1e-12 || (x.y - 3.0).abs() < 1e-12
    });
    assert_eq!(boundary.len(), 2 * (nx + ny));
    mesh.add_node_set("boundary", boundary).unwrap();
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut lines: Vec<[usize; 2]> = (0..nx).map(|i| [id(i, 1), id(i + 1, 1)]).collect();
    lines.extend((0..ny).map(|j| [id(2, j), id(2, j + 1)]));
    mesh.add_edge_set("bar lines", lines).unwrap();
    let bars = mesh
        .add_segments_on("bars", "bar lines")
        .unwrap()
        .cells
        .clone();
    assert_eq!(bars.len(), nx + ny);
    mesh.add_cell_set("bars a", CellKind::Segment, bars[..3].to_vec())
        .unwrap();
    mesh.add_cell_set("bars b", CellKind::Segment, bars[3..].to_vec())
        .unwrap();
    assert_eq!(mesh.position(id(1, 1)), Vector3::new(1.0, 1.0, 0.0));
    mesh.add_node_set("load", vec![id(1, 1)]).unwrap();
    mesh
}

fn hookean() -> Hookean<f64> {
    Hookean::new(70.0, 0.3).unwrap()
}

/// The fixture's supports on a builder.
fn held(b: ModelBuilder<'_, f64>) -> ModelBuilder<'_, f64> {
    b.prescribe_with("boundary", Dof::X, |x| 0.05 * x.x)
        .fix("boundary", &[Dof::Y, Dof::Z])
}

fn compare(a: &Evaluation<f64>, b: &Evaluation<f64>) {
    assert!(max_rel(&a.residual, &b.residual) < 1e-12);
    assert!(max_rel(&a.load, &b.load) < 1e-12);
    assert!((a.energy - b.energy).abs() < 1e-12 * a.energy.abs().max(1e-300));
    let (da, db) = (dense(a), dense(b));
    assert!((&da - &db).amax() < 1e-12 * da.amax());
}

/// Parts summed = one single-part model: triangles split into two regions (with follower
/// pressure on both), bars split into two sets; residual, load, energy and tangent to 1e-12 on a
/// random deformed state. Nodal loads enter R as −λf and q as +f; evaluate = evaluate_step of
/// the virgin history.
#[test]
fn parts_equal_one_model() {
    let mesh = fixture();
    let whole = held(
        Model::builder(&mesh)
            .membrane("sheet", "all", hookean(), 0.1)
            .follower_pressure("all", 0.02),
    )
    .build()
    .unwrap();
    let parts = held(
        Model::builder(&mesh)
            .membrane("left", "left", hookean(), 0.1)
            .membrane("right", "right", hookean(), 0.1)
            .follower_pressure("all", 0.02),
    )
    .build()
    .unwrap();
    assert_eq!((whole.parts().len(), parts.parts().len()), (1, 2));
    assert_eq!(parts.n(), whole.n());
    let mut rng = seeded(7);
    let u: Vec<f64> = (0..whole.n()).map(|_| 0.2 * sym(&mut rng)).collect();
    let lambda = 0.7;
    let one = whole.evaluate(&u, lambda).unwrap();
    compare(&parts.evaluate(&u, lambda).unwrap(), &one);
    assert!(parts.metric().is_some());

    // bars: one part of all = two parts (different areas would not fit one part, so equal here)
    let all_bars = held(Model::builder(&mesh).bars("bars", "bars", hookean(), 0.3))
        .build()
        .unwrap();
    let bars = held(
        Model::builder(&mesh)
            .bars("a", "bars a", hookean(), 0.3)
            .bars("b", "bars b", hookean(), 0.3),
    )
    .build()
    .unwrap();
    assert_eq!((all_bars.parts().len(), bars.parts().len()), (1, 2));
    compare(
        &bars.evaluate(&u, lambda).unwrap(),
        &all_bars.evaluate(&u, lambda).unwrap(),
    );

    // sheet + bars: the sum of the separate evaluations, plus nodal loads
    let mixed = held(
        Model::builder(&mesh)
            .membrane("sheet", "all", hookean(), 0.1)
            .follower_pressure("all", 0.02)
            .bars("bars", "bars", hookean(), 0.3)
            .nodal_force("load", [3.0, 0.0, 0.0]),
    )
    .build()
    .unwrap();
    let free = mixed
        .equation(mesh.node_set("load").unwrap()[0], Dof::X)
        .unwrap();
    let ev = mixed.evaluate(&u, lambda).unwrap();
    let (es, eb) = (
        whole.evaluate(&u, lambda).unwrap(),
        all_bars.evaluate(&u, lambda).unwrap(),
    );
    let mut r: Vec<f64> = es
        .residual
        .iter()
        .zip(&eb.residual)
        .map(|(a, b)| a + b)
        .collect();
    let mut q: Vec<f64> = es.load.iter().zip(&eb.load).map(|(a, b)| a + b).collect();
    r[free] -= lambda * 3.0;
    q[free] += 3.0;
    assert!(max_rel(&ev.residual, &r) < 1e-12);
    assert!(max_rel(&ev.load, &q) < 1e-12);
    let k = dense(&es) + dense(&eb);
    assert!((dense(&ev) - &k).amax() < 1e-12 * k.amax());
    let h = Evolution::initial_history(&mixed);
    compare(&mixed.evaluate_step(&u, lambda, &h, 0.0).unwrap(), &ev);
    assert_eq!(mixed.advance(&u, lambda, &h, 1.0).unwrap().len(), 2);
}

/// Uniaxial plane stress, exact St Venant–Kirchhoff: stretch λ₁ with free contraction
/// γ₂₂ = −ν γ₁₁ gives S₁₁ = E γ₁₁, S₂₂ = 0; the nominal edge force is λ₁ S₁₁ h per unit width.
/// Equibiaxial: S = E γ/(1 − ν), W = E γ²/(1 − ν). Both through the triangle's nodal forces and
/// the frustum's energy and force.
#[test]
fn hookean_membrane_closed_forms() {
    let (e, nu, h) = (703_000.0, 0.3, 0.127);
    let m = Hookean::new(e, nu).unwrap();
    let sq = |x: f64, y: f64| Vector3::new(x, y, 0.0);
    let tris = [
        Tri3::new([sq(0.0, 0.0), sq(1.0, 0.0), sq(1.0, 1.0)], h).unwrap(),
        Tri3::new([sq(0.0, 0.0), sq(1.0, 1.0), sq(0.0, 1.0)], h).unwrap(),
    ];
    let nodes = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    let conn = [[0usize, 1, 2], [0, 2, 3]];
    for (l1, l2, s11, s22) in {
        let g = (1.3f64 * 1.3 - 1.0) / 2.0; // large on purpose: the law is exact at any strain
        let l2u = (1.0 - 2.0 * nu * g).sqrt();
        let gb = (1.1f64 * 1.1 - 1.0) / 2.0;
        [
            (1.3, l2u, e * g, 0.0),
            (1.1, 1.1, e * gb / (1.0 - nu), e * gb / (1.0 - nu)),
        ]
    } {
        let mut f = [[0.0f64; 3]; 4];
        let mut energy = 0.0;
        for (t, c) in tris.iter().zip(&conn) {
            let xr = SVector::<f64, 9>::from_fn(|i, _| {
                let (xx, yy) = nodes[c[i / 3]];
                [xx, yy, 0.0][i % 3]
            });
            let u = SVector::<f64, 9>::from_fn(|i, _| {
                let (xx, yy) = nodes[c[i / 3]];
                [(l1 - 1.0) * xx, (l2 - 1.0) * yy, 0.0][i % 3]
            });
            let (w, fe, _) = t.force_and_stiffness(&m, &xr, &u).unwrap();
            energy += w;
            for (a, &node) in c.iter().enumerate() {
                for i in 0..3 {
                    f[node][i] += fe[3 * a + i];
                }
            }
        }
        // edge x = 1 (nodes 1, 2): P11 h; edge y = 1 (nodes 2, 3): P22 h
        let fx = f[1][0] + f[2][0];
        let fy = f[2][1] + f[3][1];
        assert!((fx - l1 * s11 * h).abs() < 1e-12 * (l1 * s11 * h), "{fx}");
        assert!((fy - l2 * s22 * h).abs() < 1e-9 * (l1 * s11 * h), "{fy}");
        let (g1, g2) = ((l1 * l1 - 1.0) / 2.0, (l2 * l2 - 1.0) / 2.0);
        let w_exact = 0.5 * (s11 * g1 + s22 * g2) * h;
        assert!((energy - w_exact).abs() < 1e-12 * w_exact);
    }
    // the frustum takes the same energy unchanged: a flat annulus R ∈ [1, 2] expanded r = λR
    let fr = Axisym2::new(SVector::<f64, 4>::new(1.0, 0.0, 2.0, 0.0), h).unwrap();
    let l = 1.1f64;
    let u = SVector::<f64, 4>::new(l - 1.0, 0.0, 2.0 * (l - 1.0), 0.0);
    let (w, force, _) = fr.force_and_stiffness(&m, &u).unwrap();
    let g = (l * l - 1.0) / 2.0;
    let area = std::f64::consts::PI * (4.0 - 1.0);
    let w_exact = area * h * e * g * g / (1.0 - nu);
    assert!((w - w_exact).abs() < 1e-12 * w_exact);
    // dΠ/dλ = Σ f · ∂x/∂λ = area h dW/dλ, dW/dλ = 2Eγλ/(1 − ν)
    let dpi = force[0] * 1.0 + force[2] * 2.0;
    let exact = area * h * 2.0 * e * g * l / (1.0 - nu);
    assert!((dpi - exact).abs() < 1e-11 * exact);
    // and W(C) itself, at a sheared state: W = G γ:γ + ½ λ* (tr γ)²
    let c = nalgebra::Matrix2::new(1.2, 0.1, 0.1, 0.9);
    let (g11, g22, g12) = (0.1, -0.05, 0.05);
    let w = m.energy(&c);
    let lam = e * nu / (1.0 - nu * nu);
    let gm = e / (2.0 * (1.0 + nu));
    let exact = gm * (g11 * g11 + g22 * g22 + 2.0 * g12 * g12) + 0.5 * lam * (g11 + g22).powi(2);
    assert!((w - exact).abs() < 1e-12 * exact);
}

/// The Hookean membrane (Eqs. 53–56) on the triangle, random deformed states: the production
/// route (material-level AD of W(C) chained with the exact kinematics) = the all-AD Hessian of Π
/// (1e-12) = central differences (1e-6).
#[test]
fn hookean_triangle_production_equals_all_ad_and_fd() {
    let m = Hookean::new(703_000.0, 0.3).unwrap();
    let x0 = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.0, 0.1, 0.0),
        Vector3::new(0.2, 0.9, 0.0),
    ];
    let t = Tri3::new(x0, 0.127).unwrap();
    // states are positions x; the element takes (X, u = x − X)
    let xr: SVector<f64, 9> = SVector::from_iterator(x0.iter().flatten().copied());
    let report = Check::energy(|x| t.energy(&m, &xr, &dualfem::verify::displacement(&x, &xr)))
        .name("Hookean triangle")
        .candidate("production", |x| {
            let (_, f, k) = t.force_and_stiffness(&m, &xr, &(x - xr)).unwrap();
            (f, k)
        })
        .candidate("all-AD", |x| {
            let (_, f, k) = t.force_and_stiffness_ad(&m, &xr, &(x - xr)).unwrap();
            (f, k)
        })
        .states(dualfem::verify::States::positions(
            SVector::from_iterator(x0.iter().flatten().copied()),
            3,
        ))
        .tolerances(1e-12, 1e-6)
        .run();
    eprintln!("{report}");
    report.assert_passed();
}

/// The bar on 20 random bars and deformed states (Check::energy_at, the bar the parameter): the
/// AD Hessian of Π = the hand-derived force and stiffness, the production route and the all-AD
/// route (1e-10), and the hand energy = Π (1e-10); everything = central differences (1e-6);
/// closed form N = E A γ, |f| = N λ, Π = ½ E A L₀ γ².
#[test]
fn bar_ad_hand_fd_and_closed_form() {
    let m = Hookean::new(703_000.0, 0.3).unwrap();
    let report = Check::energy_at(
        |g: &mut Rng| {
            let a = Vector3::new(sym(g), sym(g), sym(g)) * 10.0;
            let b = a + Vector3::new(sym(g), sym(g), sym(g)) * 5.0;
            let bar = Bar2::new([a, b], 1.0 + sym(g).abs()).unwrap();
            // stretches from ~0 to ~3
            let x = SVector::<f64, 6>::from_fn(|i, _| [a, b][i / 3][i % 3] + 2.0 * sym(g));
            (bar, x)
        },
        |bar: &Bar2<f64>, x| bar.energy(&m, &x),
    )
    .name("bar")
    .candidate("hand", |bar, x| {
        let (_, f, k) = hand_force_and_stiffness(703_000.0, bar, x);
        (f, k)
    })
    .candidate_energy("hand", |bar, x| {
        hand_force_and_stiffness(703_000.0, bar, x).0
    })
    .candidate("production", |bar, x| {
        let (_, f, k) = bar.force_and_stiffness(&m, x);
        (f, k)
    })
    .candidate("all-AD", |bar, x| {
        let (_, f, k) = bar.force_and_stiffness_ad(&m, x);
        (f, k)
    })
    .count(20)
    .seed(42)
    .tolerances(1e-10, 1e-6)
    .fd_step(1e-5)
    .run();
    eprintln!("{report}");
    report.assert_passed();
    // closed form: a bar along a skew axis stretched by λ
    let axis = Vector3::new(1.0, 2.0, -2.0) / 3.0;
    let (l0, area, e) = (4.0, 0.5, 703_000.0);
    let bar = Bar2::new([Vector3::zeros(), axis * l0], area).unwrap();
    for lam in [0.5, 1.001, 2.0] {
        let x = SVector::<f64, 6>::from_fn(|i, _| if i < 3 { 0.0 } else { axis[i - 3] * lam * l0 });
        let (w, f, _) = bar.force_and_stiffness(&m, &x);
        let g = (lam * lam - 1.0) / 2.0;
        let n = e * area * g;
        assert!((w - 0.5 * e * area * l0 * g * g).abs() < 1e-12 * w);
        let f1 = Vector3::new(f[3], f[4], f[5]);
        assert!((f1 - axis * (n * lam)).amax() < 1e-12 * (n * lam).abs());
        assert!((f[0] + f[3]).abs() < 1e-9 * (n * lam).abs());
    }
    // the f32 build runs the same kernel
    let b32 = Bar2::<f32>::new([Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)], 1.0).unwrap();
    let x32 = SVector::<f32, 6>::new(0.0, 0.0, 0.0, 1.1, 0.0, 0.0);
    let m32 = Hookean::<f32>::new(1.0, 0.3).unwrap();
    let (_, f32_, _) = b32.force_and_stiffness(&m32, &x32);
    assert!((f32_[3] - 0.105 * 1.1).abs() < 1e-6);
}

/// §6.1: the exterior stiffener stress against Kuhn's shear-lag theory within 4 % over
/// b/2 ≤ x ≤ L − 2b (near the clamped root Kuhn ignores the Poisson restraint; within two bays of
/// the load he lumps the sheet into the stringers where its stress is far from linear), the
/// FE converging in the mesh (each halving of h at least halves the change at every station, the
/// last change below 0.05 % for x ≤ L − 2b; observed ratios 2.6–4, O(h²) where the stress varies), total reaction
/// = 2P, and f32 agreeing with f64.
#[test]
fn stiffened_panel_against_kuhn() {
    let p = Params::paper();
    let kuhn = p.kuhn().unwrap();
    let meshes = &panel::MESHES[..4];
    let runs: Vec<_> = meshes
        .iter()
        .map(|&(nx, ny)| panel::run::<f64>(&p, nx, ny).unwrap())
        .collect();
    let finest = runs.last().unwrap();
    assert!((finest.reaction + 2.0 * p.load).abs() < 1e-8 * p.load);
    let mut x = p.half_width / 2.0;
    while x <= p.length - 2.0 * p.half_width + 1e-9 {
        let s = panel::stress_at(&finest.exterior, x);
        let k = kuhn.edge_stress(x);
        assert!((s / k - 1.0).abs() < 0.04, "x = {x}: FE {s}, Kuhn {k}");
        x += p.half_width / 2.0;
    }
    for x in [25.4, 50.8, 63.5] {
        let s: Vec<f64> = runs
            .iter()
            .map(|r| panel::stress_at(&r.exterior, x))
            .collect();
        for w in s.windows(3) {
            let (d1, d2) = ((w[1] - w[0]).abs(), (w[2] - w[1]).abs());
            assert!(d2 * 2.0 <= d1, "x = {x}: {s:?}");
        }
        let last = (s[s.len() - 1] - s[s.len() - 2]).abs() / s[s.len() - 1];
        // the 0.05 % bar holds where Kuhn is compared (x ≤ L − 2b); one bay from the load the
        // stress still changes by 0.3 % at this mesh (ratios 3–4, converging)
        assert!(
            x > p.length - 2.0 * p.half_width || last < 5e-4,
            "x = {x}: {s:?}"
        );
    }
    // f32: the kernels see positions x = X + u, so a bar's strain carries an error of about
    // ε₃₂ |X| / L₀ (|X| ≤ L) against γ = σ/E: the bound below is 4 ε₃₂ L / (L₀ γ) (≈ 2 %; the
    // observed difference is ~0.1 %)
    let r32 = panel::run::<f32>(&p, 24, 4).unwrap();
    let l0 = p.length / 24.0;
    for (a, b) in r32.exterior.iter().zip(&runs[1].exterior) {
        let gamma = b.1 / p.young;
        let tol = 4.0 * f32::EPSILON as f64 * p.length / (l0 * gamma);
        assert!((a.1 - b.1).abs() < tol * b.1, "{a:?} {b:?}");
    }
}

/// Bad input: typed errors naming the part (and the element).
#[test]
fn panel_and_parts_bad_input() {
    let run = |f: &dyn Fn(&mut Params)| {
        let mut p = Params::paper();
        f(&mut p);
        panel::run::<f64>(&p, 6, 1)
    };
    for e in [0.0, -1.0, f64::NAN] {
        match run(&|p| p.young = e) {
            Err(PanelError::Parts(PartsError::Material { part, source })) => {
                assert_eq!(part, "sheet");
                assert!(matches!(
                    source,
                    MaterialError::NonPositive { name: "E", .. }
                ));
            }
            other => panic!("E = {e}: {other:?}"),
        }
    }
    for nu in [0.5, -1.0, 0.7, f64::NAN] {
        assert!(matches!(
            run(&|p| p.nu = nu),
            Err(PanelError::Parts(PartsError::Material {
                source: MaterialError::Poisson { .. },
                ..
            }))
        ));
    }
    match run(&|p| p.edge_area = 0.0) {
        Err(PanelError::Build(BuildError::Bar {
            part,
            cell: 0,
            source: Bar2Error::Area { .. },
        })) => assert_eq!(part, "exterior stiffener"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        run(&|p| p.centre_area = -1.0),
        Err(PanelError::Build(BuildError::Bar { .. }))
    ));
    assert!(matches!(
        panel::run::<f64>(&Params::paper(), 0, 1),
        Err(PanelError::Mesh { .. })
    ));
    // a bar of zero length: named by part and element
    let nodes = [Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)];
    match bar_elements("ribs", &nodes, &[[0, 1], [1, 1]], 1.0) {
        Err(PartsError::Bar {
            part,
            element: 1,
            source: Bar2Error::ZeroLength { .. },
        }) => assert_eq!(part, "ribs"),
        other => panic!("{:?}", other.map(|_| ())),
    }
    // parts that do not fit together (one without elements, other constraints, another number
    // of dofs, none at all, a load on a held dof) cannot be posed on the builder: the typed
    // errors of `Parts` for them are checked in src/discrete/tests.rs
    // histories of the wrong shape are typed errors, not panics
    let mesh = fixture();
    let ok = held(Model::builder(&mesh).membrane("sheet", "all", hookean(), 0.1))
        .build()
        .unwrap();
    let u = vec![0.0; ok.n()];
    assert!(matches!(
        ok.evaluate_step(&u, 1.0, &vec![], 0.0),
        Err(PartsError::HistoryCount {
            expected: 1,
            got: 0
        })
    ));
    let wrong: dualfem::parts::PartHistory = std::sync::Arc::new(vec![1.0f64]);
    assert!(matches!(
        ok.evaluate_step(&u, 1.0, &vec![wrong], 0.0),
        Err(PartsError::History { part }) if part == "sheet"
    ));
}
