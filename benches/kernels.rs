//! Element residual + tangent: AD against the hand-derived kernels (Oden & Kubitza Eqs. 48, 87–96;
//! Larsen & Popov Eqs. 28–30), f64 and f32. `cargo bench --bench kernels`
use criterion::{criterion_group, criterion_main, Criterion};
use dualfem::material::Mooney;
use dualfem::membrane::hand::{mooney_triangle_hand, pressure_triangle_hand};
use dualfem::membrane::pressure::triangle_load_and_stiffness;
use dualfem::membrane::Tri3;
use dualfem::scalar::Float;
use dualfem::shell::hand::{shell_kernel_hand, ShellHandElement, ShellNodeHand};
use dualfem::shell::{LinearElastic, Shell4, ShellNode};
use nalgebra::{SVector, Vector3};
use std::hint::black_box;

/// The triangle, its reference positions X and the deformed positions x.
fn setup<F: Float>() -> (Tri3<F>, SVector<F, 9>, SVector<F, 9>) {
    let v = |a: f64, b: f64, c: f64| Vector3::new(F::of(a), F::of(b), F::of(c));
    let tri = Tri3::new(
        [v(0.0, 0.0, 0.0), v(1.0, 0.1, 0.0), v(0.2, 0.9, 0.0)],
        F::of(0.127),
    )
    .unwrap();
    let x_ref =
        SVector::<F, 9>::from_fn(|i, _| F::of([0.0, 0.0, 0.0, 1.0, 0.1, 0.0, 0.2, 0.9, 0.0][i]));
    let x =
        SVector::<F, 9>::from_fn(|i, _| F::of([0.0, 0.0, 0.0, 1.6, 0.2, 0.1, 0.3, 1.2, 0.2][i]));
    (tri, x_ref, x)
}

fn group<F: Float>(c: &mut Criterion, name: &str) {
    let (tri, xr, x) = setup::<F>();
    let u = x - xr;
    let m = Mooney::new(F::of(1.75), F::of(0.15)).unwrap();
    let mut g = c.benchmark_group(format!("mooney_triangle_{name}"));
    g.bench_function("ad_material_level", |b| {
        b.iter(|| {
            tri.force_and_stiffness(black_box(&m), black_box(&xr), black_box(&u))
                .unwrap()
        })
    });
    g.bench_function("ad_element_level", |b| {
        b.iter(|| {
            tri.force_and_stiffness_ad(black_box(&m), black_box(&xr), black_box(&u))
                .unwrap()
        })
    });
    // the same Hessian by other num-dual routes (kept for the measurement; slower, see README)
    g.bench_function("ad_element_level_blocks3", |b| {
        b.iter(|| {
            dualfem::ad::energy_hessian_blocks::<F, 9, 3>(
                |y| tri.energy(black_box(&m), &xr, &y),
                black_box(&u),
            )
        })
    });
    g.bench_function("ad_element_level_nested", |b| {
        b.iter(|| {
            dualfem::ad::energy_hessian_nested::<F, 9>(
                |y| tri.energy(black_box(&m), &xr, &y),
                black_box(&u),
            )
        })
    });
    // the constants go through black_box for both routes alike
    let (c1, c2) = (F::of(1.75), F::of(0.15));
    g.bench_function("hand", |b| {
        b.iter(|| {
            mooney_triangle_hand(
                black_box(c1),
                black_box(c2),
                tri.thickness,
                tri.area,
                black_box(&tri.g),
                black_box(&xr),
                black_box(&u),
            )
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("pressure_triangle_{name}"));
    g.bench_function("ad", |b| {
        b.iter(|| triangle_load_and_stiffness(F::of(0.1), black_box(&x)))
    });
    g.bench_function("hand", |b| {
        b.iter(|| pressure_triangle_hand(F::of(0.1), black_box(&x)))
    });
    g.finish();
}

/// A cubic shell element on the PMMA cap (R = 31.57, h = 2.5), deformed (rotations 0.05).
fn shell_setup<F: Float>() -> (Shell4<F>, SVector<F, 12>, [ShellNodeHand<F>; 4]) {
    let nodes: [ShellNode<F>; 4] = std::array::from_fn(|i| {
        let phi = 0.1 + 0.1 * i as f64 / 3.0;
        ShellNode {
            r: F::of(31.57 * phi.sin()),
            z: F::of(31.57 * phi.cos()),
            theta: F::of(std::f64::consts::FRAC_PI_2 - phi),
            h: F::of(2.5),
        }
    });
    let el = Shell4::new(nodes, 4, 3).unwrap();
    let q = SVector::<F, 12>::from_fn(|k, _| {
        F::of(0.01 * ((k as f64) * 0.7).sin() + if k % 3 == 2 { 0.05 } else { 0.0 })
    });
    let x = el.x_ref() + q;
    let hand = nodes.map(|n| ShellNodeHand {
        r: n.r,
        z: n.z,
        theta: n.theta,
        h: n.h,
    });
    (el, x, hand)
}

fn shell_group<F: Float>(c: &mut Criterion, name: &str) {
    let (el, x, hand) = shell_setup::<F>();
    let q = x - el.x_ref();
    let m = LinearElastic::new(F::of(4.5e5), F::of(0.35)).unwrap();
    let (e, nu, k) = (m.young(), m.nu(), m.shear_factor());
    let mut g = c.benchmark_group(format!("shell_element_{name}"));
    g.bench_function("ad_point_level", |b| {
        b.iter(|| el.force_and_stiffness(black_box(&m), black_box(&x)))
    });
    g.bench_function("ad_element_level", |b| {
        b.iter(|| el.force_and_stiffness_ad(black_box(&m), black_box(&x)))
    });
    // the same Hessian by other num-dual routes (kept for the measurement; slower, see README)
    g.bench_function("ad_element_level_blocks4", |b| {
        b.iter(|| {
            dualfem::ad::energy_hessian_blocks::<F, 12, 4>(
                |y| el.energy(black_box(&m), &y),
                black_box(&x),
            )
        })
    });
    g.bench_function("ad_element_level_nested", |b| {
        b.iter(|| {
            dualfem::ad::energy_hessian_nested::<F, 12>(
                |y| el.energy(black_box(&m), &y),
                black_box(&x),
            )
        })
    });
    // both routes with their per-element data (Gauss rule, reference kinematics) built once,
    // outside the timed loop; construction is timed separately below
    let hand_el = ShellHandElement::new(hand, 4, 3);
    g.bench_function("hand_k_i_plus_k_g", |b| {
        b.iter(|| hand_el.kernel(black_box(e), black_box(nu), black_box(k), black_box(&q)))
    });
    g.bench_function("hand_k_i_plus_k_g_with_setup", |b| {
        b.iter(|| shell_kernel_hand(black_box(&hand), e, nu, k, 4, 3, black_box(&q)))
    });
    g.finish();
    let mut g = c.benchmark_group(format!("shell_construction_{name}"));
    g.bench_function("ad_element_new", |b| {
        b.iter(|| Shell4::new(black_box(*el.nodes()), 4, 3).unwrap())
    });
    g.bench_function("hand_element_new", |b| {
        b.iter(|| ShellHandElement::new(black_box(hand), 4, 3))
    });
    g.finish();
}

fn kernels(c: &mut Criterion) {
    group::<f64>(c, "f64");
    group::<f32>(c, "f32");
    shell_group::<f64>(c, "f64");
    shell_group::<f32>(c, "f32");
}

criterion_group!(benches, kernels);
criterion_main!(benches);
