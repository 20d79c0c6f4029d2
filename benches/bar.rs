//! The bar kernel (§6.1 stiffeners): all-AD, production (material-level AD + exact chain rule)
//! and the hand-derived closed form; and the cost of assembling a model as parts against one
//! single-part model of the same elements. `cargo bench --bench bar`
use criterion::{criterion_group, criterion_main, Criterion};
use dualfem::assemble::Assembler;
use dualfem::material::Hookean;
use dualfem::membrane::bar::hand_force_and_stiffness;
use dualfem::membrane::mesh::TriMesh;
use dualfem::membrane::Bar2;
use dualfem::model::Model;
use dualfem::parts::Parts;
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
    let mesh = TriMesh::<f64>::rectangle(76.2, 25.4, nx, ny).unwrap();
    let (els, conn) = mesh.elements(0.127).unwrap();
    let mut constraints = Vec::new();
    for (k, x) in mesh.nodes.iter().enumerate() {
        constraints.push((3 * k + 2, 0.0));
        if x.x < 1e-9 {
            constraints.push((3 * k, 0.0));
            constraints.push((3 * k + 1, 0.0));
        }
    }
    let m = Hookean::new(703_000.0, 0.3).unwrap();
    let model = |r: std::ops::Range<usize>| Model {
        x_ref: mesh.x_ref(),
        elements: els[r.clone()].to_vec(),
        connectivity: conn[r].to_vec(),
        material: m,
        pressure: 0.0,
        constraints: constraints.clone(),
    };
    let n = els.len();
    let (whole, left, right) = (model(0..n), model(0..n / 2), model(n / 2..n));
    let one = Assembler::new(&whole).unwrap();
    let single = Parts::builder().part("all", &whole).build().unwrap();
    let two = Parts::builder()
        .part("left", &left)
        .part("right", &right)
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
