//! History-dependent membrane laws: the production AD response (σ and the algorithmic tangent by
//! forward AD through the update) against the hand-derived update and tangent, f64 and f32.
//! `cargo bench --bench membrane_materials`
use criterion::{criterion_group, criterion_main, Criterion};
use dualfem::material::{ConstitutiveLaw, J2Plastic, LinearElastic, Voigt};
use dualfem::membrane::Tri3;
use dualfem::scalar::Float;
use nalgebra::{SVector, Vector3};
use std::hint::black_box;

fn group<F: Float>(c: &mut Criterion, name: &str) {
    let law = J2Plastic::new(F::of(740_000.0), F::of(0.3), F::of(2514.0), F::of(37_000.0)).unwrap();
    let e0 = SVector::<F, 3>::new(F::of(0.004), F::of(0.001), F::of(0.0005));
    let state = law.advance(&e0, &law.initial_state(), F::zero());
    let e = SVector::<F, 3>::new(F::of(0.006), F::of(0.0015), F::of(0.001));
    let mut g = c.benchmark_group(format!("j2_plastic_{name}"));
    g.bench_function("ad", |b| {
        b.iter(|| law.response(black_box(&e), black_box(&state), F::zero()))
    });
    g.bench_function("hand", |b| {
        b.iter(|| {
            let up = law.update(black_box(&e), black_box(&state));
            (up.stress, law.hand_tangent_of(&up))
        })
    });
    g.finish();

    let el = LinearElastic::with_shear_factor(F::of(21.0), F::of(0.3), F::one()).unwrap();
    let voigt = Voigt::new(el, F::of(210.0), F::of(0.3)).unwrap();
    let vs = voigt.advance(&e0, &voigt.initial_state(), F::one());
    let dt = F::of(0.1);
    let mut g = c.benchmark_group(format!("voigt_{name}"));
    g.bench_function("ad", |b| {
        b.iter(|| voigt.response(black_box(&e), black_box(&vs), dt))
    });
    g.bench_function("hand", |b| {
        b.iter(|| {
            // σ = D e + B (e − eₙ)/Δt, tangent D + B/Δt, with D the (constant) Hooke operator
            let d = LinearElastic::unit_operator(F::of(0.3), F::one()).unwrap() * F::of(21.0);
            let bm = voigt.viscous_operator();
            let ee = black_box(&e);
            (d * ee + bm * (ee - vs.strain) / dt, d + bm / dt)
        })
    });
    g.finish();

    // the triangle with the plastic law: production (law AD + exact kinematics) vs all-AD reference
    let v = |a: f64, b: f64, c: f64| Vector3::new(F::of(a), F::of(b), F::of(c));
    let tri = Tri3::new(
        [v(0.0, 0.0, 0.0), v(1.0, 0.1, 0.0), v(0.2, 0.9, 0.0)],
        F::of(0.14),
    )
    .unwrap();
    let xr =
        SVector::<F, 9>::from_fn(|i, _| F::of([0.0, 0.0, 0.0, 1.0, 0.1, 0.0, 0.2, 0.9, 0.0][i]));
    let u = SVector::<F, 9>::from_fn(|i, _| F::of(0.004 * ((i as f64) * 0.9).sin()));
    let mut hist = [law.initial_state()];
    tri.advance_history(&law, &xr, &(u * F::of(0.7)), &[], F::zero(), &mut hist);
    // Mooney through the law route (what models now use) vs the energy route (unchanged)
    let mooney = dualfem::material::Mooney::new(F::of(1.75), F::of(0.15)).unwrap();
    let ub =
        SVector::<F, 9>::from_fn(|i, _| F::of([0.0, 0.0, 0.0, 0.6, 0.1, 0.1, 0.1, 0.3, 0.2][i]));
    let mut g = c.benchmark_group(format!("mooney_triangle_routes_{name}"));
    g.bench_function("law_route", |b| {
        b.iter(|| {
            tri.force_and_stiffness_step(&mooney, black_box(&xr), black_box(&ub), &[], F::zero())
        })
    });
    g.bench_function("energy_route", |b| {
        b.iter(|| tri.force_and_stiffness(&mooney, black_box(&xr), black_box(&ub)))
    });
    g.finish();
    let mut g = c.benchmark_group(format!("j2_triangle_{name}"));
    g.bench_function("production", |b| {
        b.iter(|| {
            tri.force_and_stiffness_step(&law, black_box(&xr), black_box(&u), &hist, F::zero())
        })
    });
    g.bench_function("reference_all_ad", |b| {
        b.iter(|| {
            tri.force_and_stiffness_reference(&law, black_box(&xr), black_box(&u), &hist, F::zero())
        })
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    group::<f64>(c, "f64");
    group::<f32>(c, "f32");
}

criterion_group!(membrane_materials, benches);
criterion_main!(membrane_materials);
