//! What wrinkling costs at a point (issue 21): the relaxed Mooney law's response (σ and tangent
//! by forward AD) at a taut and at a wrinkled strain, against the plain law at the same strains;
//! and the triangle's force and stiffness with each. A wrinkled point finds its natural width by
//! bracketed Newton in real arithmetic and takes one Newton step in the dual numbers.
//! `cargo bench --bench wrinkling`
use criterion::{criterion_group, criterion_main, Criterion};
use dualfem::material::{ConstitutiveLaw, Mooney, Relaxed, Tension};
use dualfem::membrane::Tri3;
use nalgebra::{Matrix2, SVector, Vector3};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let law = Mooney::new(1.75, 0.15).unwrap();
    let relaxed = Relaxed::new(law);
    // E = (C − I)/2 of a taut (biaxial) and a wrinkled (narrow uniaxial) stretch, at 0.3 rad
    let strain = |c1: f64, c2: f64| {
        let (co, si) = (0.3f64.cos(), 0.3f64.sin());
        let q = Matrix2::new(co, -si, si, co);
        let c = q * Matrix2::new(c1, 0.0, 0.0, c2) * q.transpose();
        SVector::<f64, 3>::new(
            (c[(0, 0)] - 1.0) / 2.0,
            (c[(1, 1)] - 1.0) / 2.0,
            c[(0, 1)] / 2.0,
        )
    };
    let (taut, wrinkled) = (strain(2.0, 1.4), strain(2.0, 0.4));
    let cg = |e: &SVector<f64, 3>| {
        Matrix2::new(1.0 + 2.0 * e[0], 2.0 * e[2], 2.0 * e[2], 1.0 + 2.0 * e[1])
    };
    assert_eq!(relaxed.state(&cg(&taut)).tension, Tension::Taut);
    assert_eq!(relaxed.state(&cg(&wrinkled)).tension, Tension::Wrinkled);
    let mut g = c.benchmark_group("relaxed_point");
    g.bench_function("plain_taut", |b| {
        b.iter(|| law.response(black_box(&taut), &(), 0.0))
    });
    g.bench_function("relaxed_taut", |b| {
        b.iter(|| relaxed.response(black_box(&taut), &(), 0.0))
    });
    g.bench_function("relaxed_wrinkled", |b| {
        b.iter(|| relaxed.response(black_box(&wrinkled), &(), 0.0))
    });
    g.finish();

    let tri = Tri3::new([Vector3::zeros(), Vector3::x(), Vector3::y()], 0.1).unwrap();
    let xr = SVector::<f64, 9>::from_column_slice(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    // u of the homogeneous deformations: x = F X with F = √C (C diagonal here)
    let u_of = |l1: f64, l2: f64| {
        SVector::<f64, 9>::from_column_slice(&[
            0.0,
            0.0,
            0.0,
            l1 - 1.0,
            0.0,
            0.0,
            0.0,
            l2 - 1.0,
            0.0,
        ])
    };
    let (ut, uw) = (
        u_of(2f64.sqrt(), 1.4f64.sqrt()),
        u_of(2f64.sqrt(), 0.4f64.sqrt()),
    );
    let mut g = c.benchmark_group("relaxed_triangle");
    g.bench_function("plain_taut", |b| {
        b.iter(|| tri.force_and_stiffness_step(&law, black_box(&xr), black_box(&ut), &[], 0.0))
    });
    g.bench_function("relaxed_taut", |b| {
        b.iter(|| tri.force_and_stiffness_step(&relaxed, black_box(&xr), black_box(&ut), &[], 0.0))
    });
    g.bench_function("relaxed_wrinkled", |b| {
        b.iter(|| tri.force_and_stiffness_step(&relaxed, black_box(&xr), black_box(&uw), &[], 0.0))
    });
    g.finish();
}

criterion_group!(wrinkling, benches);
criterion_main!(wrinkling);
