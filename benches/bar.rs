//! The bar kernel (§6.1 stiffeners): all-AD, production (material-level AD + exact chain rule)
//! and the hand-derived closed form; and the cost of assembling a model as parts against one
//! single-part model of the same elements, each posed on the builder. `cargo bench --bench bar`
use criterion::{criterion_group, criterion_main, Criterion};
use dualfem::material::Hookean;
use dualfem::membrane::bar::hand_force_and_stiffness;
use dualfem::membrane::Bar2;
use dualfem::mesh::{CellKind, Mesh};
use dualfem::model::{Dof, Model, ModelBuilder};
use dualfem::scalar::Float;
use dualfem::solve::Equilibrium;
use nalgebra::{SVector, Vector3};
use std::hint::black_box;
use std::time::Duration;

fn bar_group<F: Float>(c: &mut Criterion, name: &str) {
    let v = |a: f64, b: f64, c: f64| Vector3::new(F::of(a), F::of(b), F::of(c));
    let bar = Bar2::new([v(0.0, 0.0, 0.0), v(3.0, 0.4, 0.1)], F::of(1.613)).unwrap();
    let x = SVector::<F, 6>::from_fn(|i, _| F::of([0.1, 0.0, 0.0, 3.3, 0.5, 0.0][i]));
    let m = Hookean::new(F::of(703_000.0), F::of(0.3)).unwrap();
    let mut g = c.benchmark_group(format!("bar_{name}"));
    g.bench_function("ad_element_level", |b| {
        b.iter(|| bar.force_and_stiffness_ad(black_box(&m), black_box(&x)))
    });
    g.bench_function("ad_material_level", |b| {
        b.iter(|| bar.force_and_stiffness(black_box(&m), black_box(&x)))
    });
    g.bench_function("hand", |b| {
        b.iter(|| hand_force_and_stiffness(m.young(), black_box(&bar), black_box(&x)))
    });
    g.finish();
}

fn assembly(c: &mut Criterion, (nx, ny): (usize, usize)) {
    let mut mesh = Mesh::<f64>::rectangle(76.2, 25.4, nx, ny).unwrap();
    let n = mesh.triangles.len();
    mesh.add_cell_set("left", CellKind::Triangle, (0..n / 2).collect())
        .unwrap();
    mesh.add_cell_set("right", CellKind::Triangle, (n / 2..n).collect())
        .unwrap();
    let m = Hookean::new(703_000.0, 0.3).unwrap();
    // z held everywhere, the edge x = 0 clamped in the plane
    fn held(b: ModelBuilder<'_, f64>) -> ModelBuilder<'_, f64> {
        b.fix("all", &[Dof::Z]).fix("x0", &[Dof::X, Dof::Y])
    }
    let one = held(Model::builder(&mesh).membrane("all", "all", m, 0.127))
        .build()
        .unwrap();
    // the same part through the sum of parts: a nodal force routes a single part through it
    let single = held(Model::builder(&mesh).membrane("all", "all", m, 0.127))
        .nodal_force("x1", [1e-9, 0.0, 0.0])
        .build()
        .unwrap();
    let two = held(
        Model::builder(&mesh)
            .membrane("left", "left", m, 0.127)
            .membrane("right", "right", m, 0.127),
    )
    .build()
    .unwrap();
    let u: Vec<f64> = (0..one.n())
        .map(|i| 1e-3 * ((i * 7919) % 13) as f64)
        .collect();
    let mut g = c.benchmark_group(format!("assemble_{n}_triangles"));
    g.bench_function("one_model", |b| {
        b.iter(|| one.evaluate(black_box(&u), 1.0).unwrap())
    });
    g.bench_function("parts_1", |b| {
        b.iter(|| single.evaluate(black_box(&u), 1.0).unwrap())
    });
    g.bench_function("parts_2_halves", |b| {
        b.iter(|| two.evaluate(black_box(&u), 1.0).unwrap())
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    bar_group::<f64>(c, "f64");
    bar_group::<f32>(c, "f32");
    assembly(c, (16, 15)); // 480 triangles: sequential element loop
    assembly(c, (48, 16)); // 1536: parallel (rayon) element loop
}

criterion_group! {
    name = group;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    targets = benches
}
criterion_main!(group);
