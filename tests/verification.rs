//! Verification: AD tangents = hand-derived matrices (Oden & Kubitza Eqs. 48, 50, 87–96; Larsen &
//! Popov Eqs. 28–32) = central finite differences, on random deformed states from a fixed seed —
//! every kernel through the public harness [`dualfem::verify::Check`].
use dualfem::material::{MembraneEnergy, Mooney, NeoHookean};
use dualfem::membrane::hand::*;
use dualfem::membrane::pressure::{
    axisym_load, axisym_load_and_stiffness, triangle_load, triangle_load_and_stiffness,
};
use dualfem::membrane::{Axisym2, Tri3};
use dualfem::scalar::Scalar;
use dualfem::verify::{self, relative_difference as rel, Check, Report, States};
use nalgebra::{Matrix2, SVector, Vector3};
use rand::Rng;

/// A random reference triangle in 3-D (stretched and sheared, not equilateral).
fn reference_triangle(rng: &mut verify::Rng) -> [Vector3<f64>; 3] {
    let mut u = || rng.random_range(-1.0..1.0);
    [
        Vector3::new(u(), u(), u()),
        Vector3::new(2.0 + u(), u(), 0.3 * u()),
        Vector3::new(u(), 2.0 + u(), 0.3 * u()),
    ]
}

fn flat(x0: &[Vector3<f64>; 3]) -> SVector<f64, 9> {
    SVector::from_iterator(x0.iter().flat_map(|v| v.iter().copied()))
}

fn show(report: &Report) {
    println!("{report}");
    report.assert_passed();
}

/// Π by AD (reference), the production route (material AD + exact kinematics), the element-AD
/// method and the hand kernel: residual, tangent and energy.
fn check_triangle<M: MembraneEnergy<f64>>(
    name: &str,
    m: &M,
    hand: impl Fn(
        &Tri3<f64>,
        &SVector<f64, 9>,
        &SVector<f64, 9>,
    ) -> (f64, SVector<f64, 9>, nalgebra::SMatrix<f64, 9, 9>),
) {
    let mut rng = verify::rng(2024);
    for k in 0..3 {
        let x0 = reference_triangle(&mut rng);
        let tri = Tri3::new(x0, 0.127).unwrap();
        // states are positions x; every route takes (X, u = x − X)
        let xr = flat(&x0);
        let report = Check::energy(|x| tri.energy(m, &xr, &dualfem::verify::displacement(&x, &xr)))
            .name(format!("{name} triangle, reference {k}"))
            .candidate("fast AD", |x| {
                let (_, f, k) = tri.force_and_stiffness(m, &xr, &(x - xr)).unwrap();
                (f, k)
            })
            .candidate("element AD", |x| {
                let (_, f, k) = tri.force_and_stiffness_ad(m, &xr, &(x - xr)).unwrap();
                (f, k)
            })
            .candidate("hand", |x| {
                let (_, f, k) = hand(&tri, &xr, &(x - xr));
                (f, k)
            })
            .candidate_energy("hand", |x| hand(&tri, &xr, &(x - xr)).0)
            .states(States::positions(flat(&x0), 3))
            .accept(|x| dualfem::scalar::det2(&tri.right_cauchy_green(&xr, &(x - xr))) > 0.0)
            .seed(100 + k)
            .count(8)
            .run();
        show(&report);
    }
}

#[test]
fn mooney_triangle_ad_equals_hand_equals_fd() {
    let m = Mooney::new(1.75, 0.15).unwrap();
    check_triangle("Mooney", &m, |t, xr, u| {
        mooney_triangle_hand(1.75, 0.15, t.thickness, t.area, &t.g, xr, u)
    });
}

#[test]
fn neo_hookean_triangle_ad_equals_hand_equals_fd() {
    let m = NeoHookean::new(1.14).unwrap();
    check_triangle("neo-Hookean", &m, |t, xr, u| {
        neo_hookean_triangle_hand(1.14, t.thickness, t.area, &t.g, xr, u)
    });
}

/// C(e) from the Voigt strain e = (E11, E22, 2E12): C = I + 2E.
fn c_of<T: Scalar<f64>>(e: &SVector<T, 3>) -> Matrix2<T> {
    let one = T::one();
    Matrix2::new(one + e[0] * 2.0, e[2], e[2], one + e[1] * 2.0)
}

#[test]
fn mooney_stress_and_material_tangent_ad_equal_hand() {
    // S = 2 ∂W/∂C (Eq. 40) = ∂W/∂e and D = ∂S/∂e: the hand formulas against AD of W(C(e))
    let m = Mooney::new(1.75, 0.15).unwrap();
    let s_voigt = |e: &SVector<f64, 3>| {
        let s = mooney_stress_hand(1.75, 0.15, &c_of(e));
        SVector::<f64, 3>::new(s[(0, 0)], s[(1, 1)], s[(0, 1)])
    };
    let report = Check::energy(|e| m.energy(&c_of(&e)))
        .name("Mooney W(E) (Eqs. 40, 42)")
        .hand(s_voigt, |e| {
            mooney_material_tangent_hand(1.75, 0.15, &c_of(e))
        })
        .states(States::perturb(
            SVector::from([0.3, 0.2, 0.1]),
            SVector::from([0.35, 0.35, 0.3]),
        ))
        .accept(|e| dualfem::scalar::det2(&c_of(e)) > 0.1)
        .seed(7)
        .run();
    show(&report);
}

#[test]
fn triangle_pressure_ad_equals_hand_equals_fd() {
    let x0 = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.3, 0.1, 0.2),
        Vector3::new(0.2, 0.9, -0.1),
    ];
    let report = Check::residual(|x| triangle_load(0.097, &x))
        .name("triangle follower pressure (Eqs. 87–96)")
        .candidate("edge AD", |x| triangle_load_and_stiffness(0.097, x))
        .candidate("hand", |x| pressure_triangle_hand(0.097, x))
        .states(States::positions(flat(&x0), 3))
        .seed(99)
        .run();
    show(&report);
    // a single element's load stiffness is not symmetric
    assert!(report.ad_asymmetry.unwrap() > 1e-3);
}

/// Reference frusta (every other one with a pole node at r = 0) and states around them.
fn frusta() -> Vec<(Axisym2<f64>, SVector<f64, 4>)> {
    let mut rng = verify::rng(5);
    (0..4)
        .map(|k| {
            let r0 = if k % 2 == 0 {
                0.0
            } else {
                1.0 + rng.random_range(0.0..1.0)
            };
            let x_ref = SVector::<f64, 4>::new(
                r0,
                0.2 * rng.random_range(-1.0..1.0),
                r0 + 1.0 + 0.3 * rng.random_range(-1.0..1.0),
                0.3 * rng.random_range(-1.0..1.0),
            );
            (Axisym2::new(x_ref, 0.02).unwrap(), x_ref)
        })
        .collect()
}

/// x = 1.8 X + δ, |δ_k| ≤ 0.2, a pole node staying on the axis.
fn frustum_states<'a>(x_ref: SVector<f64, 4>) -> States<'a, 4> {
    States::custom(move |rng| {
        let mut x =
            x_ref * 1.8 + SVector::<f64, 4>::from_fn(|_, _| 0.2 * rng.random_range(-1.0..1.0));
        if x_ref[0] == 0.0 {
            x[0] = 0.0;
        }
        x
    })
}

#[test]
fn axisym_pressure_and_mooney_ad_equal_hand_equal_fd() {
    let (c1, c2) = (1.75, 1.75 / 9.5);
    let m = Mooney::new(c1, c2).unwrap();
    for (k, (el, x_ref)) in frusta().into_iter().enumerate() {
        let report = Check::energy(|x| el.energy(&m, &dualfem::verify::displacement(&x, &x_ref)))
            .name(format!("Mooney frustum {k}"))
            .candidate("fast AD", |x| {
                let (_, f, k) = el.force_and_stiffness(&m, &(x - x_ref)).unwrap();
                (f, k)
            })
            .candidate("hand", |x| {
                let (_, f, k) = mooney_axisym_hand(c1, c2, 0.02, &x_ref, &(x - x_ref));
                (f, k)
            })
            .candidate_energy("hand", |x| {
                mooney_axisym_hand(c1, c2, 0.02, &x_ref, &(x - x_ref)).0
            })
            .states(frustum_states(x_ref))
            .seed(50 + k as u64)
            .count(5)
            .run();
        show(&report);
        let report = Check::residual(|x| axisym_load(0.05, &x))
            .name(format!("frustum follower pressure {k}"))
            .candidate("AD", |x| axisym_load_and_stiffness(0.05, x))
            .candidate("hand", |x| pressure_axisym_hand(0.05, x))
            .states(frustum_states(x_ref))
            .seed(60 + k as u64)
            .count(5)
            .run();
        show(&report);
    }
}

/// One step of a one-term Prony (standard linear solid) law on the Voigt strain e, by the
/// recursive convolution of Taylor, Pister & Goudreau: with the instantaneous nonlinear stress
/// S⁰(e) = D e + β (e·e) e, γ the relaxing fraction, a = exp(−Δt/τ), g = (1 − a)/(Δt/τ), the
/// relaxing part q_{n+1} = a q_n + γ g (S⁰(e_{n+1}) − S⁰(e_n)) and
/// S_{n+1} = (1 − γ) S⁰(e_{n+1}) + q_{n+1}; q_n and S⁰(e_n) are the committed state.
struct Prony {
    d: nalgebra::Matrix3<f64>,
    beta: f64,
    gamma: f64,
    a: f64,
    g: f64,
}

impl Prony {
    fn s0<T: Scalar<f64>>(&self, e: &SVector<T, 3>) -> SVector<T, 3> {
        let ee = e.dot(e);
        let de = SVector::<T, 3>::from_fn(|i, _| {
            e[0] * self.d[(i, 0)] + e[1] * self.d[(i, 1)] + e[2] * self.d[(i, 2)]
        });
        de + e * (ee * self.beta)
    }
    /// S_{n+1}(e_{n+1}; q_n, S⁰_n): the step, written once over the scalar.
    fn step<T: Scalar<f64>>(
        &self,
        e: &SVector<T, 3>,
        q_n: &SVector<f64, 3>,
        s0_n: &SVector<f64, 3>,
    ) -> SVector<T, 3> {
        let s0 = self.s0(e);
        let (c, a) = (self.gamma * self.g, self.a);
        let q = (s0 - s0_n.map(T::from)).map(|v| v * c) + q_n.map(|v| T::from(v * a));
        s0.map(|v| v * (1.0 - self.gamma)) + q
    }
    /// Hand-derived consistent tangent of the step: (1 − γ + γ g)(D + β(2 e eᵀ + (e·e) I)).
    fn tangent_hand(&self, e: &SVector<f64, 3>) -> nalgebra::Matrix3<f64> {
        let ds0 = self.d
            + (e * e.transpose() * 2.0 + nalgebra::Matrix3::identity() * e.dot(e)) * self.beta;
        ds0 * (1.0 - self.gamma + self.gamma * self.g)
    }
}

#[test]
fn history_dependent_step_consistent_tangent() {
    let (dt, tau): (f64, f64) = (1.0, 1.0);
    let a = (-dt / tau).exp();
    let law = Prony {
        d: nalgebra::Matrix3::new(4.0, 1.0, 0.0, 1.0, 4.0, 0.0, 0.0, 0.0, 1.5),
        beta: 20.0,
        gamma: 0.6,
        a,
        g: (1.0 - a) / (dt / tau),
    };
    // committed state after a first step from zero to e₁
    let e1 = SVector::<f64, 3>::new(0.05, -0.02, 0.03);
    let zero = SVector::<f64, 3>::zeros();
    let s0_1 = law.s0(&e1);
    let q_1 = law.step(&e1, &zero, &zero) - s0_1 * (1.0 - law.gamma);
    let report = Check::residual(|e| law.step(&e, &q_1, &s0_1))
        .name("Prony step, committed state captured")
        .hand(|e| law.step(e, &q_1, &s0_1), |e| law.tangent_hand(e))
        .states(States::perturb(e1, SVector::from([0.05, 0.05, 0.05])))
        .seed(3)
        .run();
    show(&report);
    // the consistent tangent differs from the instantaneous one by the factor 1 − γ + γ g
    let e = SVector::<f64, 3>::new(0.08, 0.0, 0.01);
    let (_, k) = dualfem::ad::residual_jacobian(|e| law.step(&e, &q_1, &s0_1), &e);
    let k0 = law.tangent_hand(&e) / (1.0 - law.gamma + law.gamma * law.g);
    assert!(rel(&k, &k0) > 0.1);
}

#[test]
fn f32_kernels_agree_with_f64() {
    let m64 = Mooney::new(1.75, 0.15).unwrap();
    let m32 = Mooney::new(1.75f32, 0.15f32).unwrap();
    let mut rng = verify::rng(11);
    let x0 = reference_triangle(&mut rng);
    let tri = Tri3::new(x0, 0.127).unwrap();
    let x = flat(&x0) * 1.3 + SVector::<f64, 9>::from_fn(|_, _| 0.1 * rng.random_range(-1.0..1.0));
    let tri32 = Tri3 {
        g: tri.g.cast::<f32>(),
        area: tri.area as f32,
        thickness: tri.thickness as f32,
    };
    let (xr, u) = (flat(&x0), x - flat(&x0));
    let (_, f64_, k64) = tri.force_and_stiffness(&m64, &xr, &u).unwrap();
    let (_, f32_, k32) = tri32
        .force_and_stiffness(&m32, &xr.cast::<f32>(), &u.cast::<f32>())
        .unwrap();
    assert!(rel(&f64_, &f32_.cast::<f64>()) < 1e-4);
    assert!(rel(&k64, &k32.cast::<f64>()) < 1e-4);
}

mod shell {
    use super::*;
    use dualfem::shell::hand::*;
    use dualfem::shell::pressure::{shell_load, shell_load_and_stiffness};
    use dualfem::shell::{LinearElastic, Shell4, ShellNode};

    /// A cubic element on a spherical arc of radius 50 (φ from φ0 to φ0 + 0.05), radial normals.
    /// Returns the element and its nodes for the hand kernels.
    pub fn cap_element(phi0: f64, h: f64) -> (Shell4<f64>, [ShellNodeHand<f64>; 4]) {
        let nodes: [ShellNode<f64>; 4] = std::array::from_fn(|i| {
            let phi = phi0 + 0.05 * i as f64 / 3.0;
            ShellNode {
                r: 50.0 * phi.sin(),
                z: 50.0 * phi.cos(),
                theta: std::f64::consts::FRAC_PI_2 - phi,
                h,
            }
        });
        let hand = nodes.map(|n| ShellNodeHand {
            r: n.r,
            z: n.z,
            theta: n.theta,
            h: n.h,
        });
        (Shell4::new(nodes, 4, 3).unwrap(), hand)
    }

    /// The reference dofs X = (R_i, Z_i, 0) of the nodes.
    pub fn reference_dofs(nodes: &[ShellNodeHand<f64>; 4]) -> SVector<f64, 12> {
        SVector::from_fn(|k, _| [nodes[k / 3].r, nodes[k / 3].z, 0.0][k % 3])
    }

    /// x = X + δ: translations up to 0.2, rotations up to 0.3 rad.
    pub fn states<'a>(nodes: &[ShellNodeHand<f64>; 4]) -> States<'a, 12> {
        let amp = SVector::<f64, 12>::from_fn(|k, _| if k % 3 == 2 { 0.3 } else { 0.2 });
        States::perturb(reference_dofs(nodes), amp)
    }

    #[test]
    fn shell_ad_equals_hand_k_i_plus_k_g_equals_fd() {
        // Larsen & Popov Eqs. (28)–(30) by hand (with the finite-rotation α–α term) against AD
        let (e, nu, kappa) = (1e6, 1.0 / 3.0, 5.0 / 6.0);
        let m = LinearElastic::with_shear_factor(e, nu, kappa).unwrap();
        for k in 0..3u32 {
            let (el, nodes) = cap_element(0.01 + 0.05 * k as f64, 0.1 + 0.9 * k as f64);
            let x_ref = reference_dofs(&nodes);
            let report = Check::energy(|x| el.energy(&m, &x))
                .name(format!("shell element {k}"))
                .candidate("fast AD", |x| {
                    let (_, f, k) = el.force_and_stiffness(&m, x);
                    (f, k)
                })
                .candidate("element AD", |x| {
                    let (_, f, k) = el.force_and_stiffness_ad(&m, x);
                    (f, k)
                })
                .candidate("hand", |x| {
                    // the hand kernels take displacements q = x − X
                    let (_, f, ki, kg) =
                        shell_kernel_hand(&nodes, e, nu, kappa, 4, 3, &(x - x_ref));
                    (f, ki + kg)
                })
                .candidate_energy("hand", |x| {
                    shell_energy_hand(&nodes, e, nu, kappa, 4, 3, &(x - x_ref))
                })
                .states(states(&nodes))
                .seed(77 + k as u64)
                .count(4)
                .run();
            show(&report);
            let report = Check::residual(|x| shell_load(-30.0, &x))
                .name(format!("shell follower pressure {k} (Eq. 32)"))
                .candidate("AD", |x| shell_load_and_stiffness(-30.0, x))
                .candidate("hand", |x| shell_pressure_hand(&nodes, -30.0, &(x - x_ref)))
                .states(states(&nodes))
                .seed(31 + k as u64)
                .count(4)
                .run();
            show(&report);
            // the follower load stiffness of one element is not symmetric
            assert!(report.ad_asymmetry.unwrap() > 1e-3);
        }
    }
}

#[test]
fn position_sampler_keeps_stretches_in_bounds_and_elements_upright() {
    // noise-free: every in-plane principal stretch of the triangle lies in the stretch range of
    // U (the Rayleigh quotient of UᵀU), and no state inverts (det C > 0)
    let x0 = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.3, 0.1, 0.2),
        Vector3::new(0.2, 0.9, -0.1),
    ];
    let tri = Tri3::new(x0, 0.1).unwrap();
    let deform = verify::Deform {
        noise: 0.0,
        ..Default::default()
    };
    let mut states = States::positions_with(flat(&x0), 3, deform);
    let mut rng = verify::rng(1);
    let (lo, hi) = deform.stretch;
    for k in 0..200 {
        let x = states.sample(&mut rng, k);
        let c = tri.right_cauchy_green(&flat(&x0), &(x - flat(&x0)));
        let eig = c.symmetric_eigenvalues();
        for l in eig.iter() {
            let l = l.sqrt();
            assert!(l >= lo - 1e-12 && l <= hi + 1e-12, "stretch {l}");
        }
    }
}

#[test]
fn fd_noise_is_told_apart_from_a_real_disagreement() {
    // a far too small FD step: round-off ε‖r‖/h dominates; the two-step estimate sees it and the
    // verdict against FD is "inconclusive", while the exact AD leg still passes
    let m = Mooney::new(1.75, 0.15).unwrap();
    let x0 = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.3, 0.1, 0.2),
        Vector3::new(0.2, 0.9, -0.1),
    ];
    let tri = Tri3::new(x0, 0.127).unwrap();
    let xr = flat(&x0);
    let report = Check::energy(|x| tri.energy(&m, &xr, &dualfem::verify::displacement(&x, &xr)))
        .hand_tangent(|x| {
            mooney_triangle_hand(1.75, 0.15, tri.thickness, tri.area, &tri.g, &xr, &(x - xr)).2
        })
        .states(States::positions(flat(&x0), 3))
        .fd_step(1e-13)
        .count(5)
        .run();
    println!("{report}");
    let hand = report.candidate("hand").unwrap();
    assert!(hand.tangent_vs_ad.passed());
    assert!(report.fd_error > report.options.fd_tol);
    assert_eq!(hand.tangent_vs_fd.verdict(), verify::Verdict::Inconclusive);
    assert!(!report.passed());
}

/// The other exact num-dual routes to an element Hessian (hyper-dual row blocks, the Jacobian of
/// the AD gradient) equal the second-order route, on the triangle and the shell, 1e-12.
#[test]
fn alternative_all_ad_routes_equal_the_second_order_route() {
    use dualfem::ad::{energy_hessian_blocks, energy_hessian_nested};
    let mut g = verify::rng(5);
    let x0 = reference_triangle(&mut g);
    let tri = Tri3::new(x0, 0.1).unwrap();
    let m = Mooney::new(1.75, 0.15).unwrap();
    let xr = flat(&x0);
    let report = Check::energy(|x| tri.energy(&m, &xr, &verify::displacement(&x, &xr)))
        .name("triangle: all-AD routes")
        .candidate("hyper-dual blocks of 3", |x| {
            let (_, f, k) = energy_hessian_blocks::<f64, 9, 3>(
                |y| tri.energy(&m, &xr, &verify::displacement(&y, &xr)),
                x,
            );
            (f, k)
        })
        .candidate("hyper-dual blocks of 4", |x| {
            let (_, f, k) = energy_hessian_blocks::<f64, 9, 4>(
                |y| tri.energy(&m, &xr, &verify::displacement(&y, &xr)),
                x,
            );
            (f, k)
        })
        .candidate("Jacobian of the gradient", |x| {
            let (_, f, k) = energy_hessian_nested::<f64, 9>(
                |y| tri.energy(&m, &xr, &verify::displacement(&y, &xr)),
                x,
            );
            (f, k)
        })
        .states(States::positions(flat(&x0), 3))
        .count(5)
        .tolerances(1e-12, 1e-6)
        .run();
    show(&report);
    let (el, nodes) = shell::cap_element(0.2, 1.0);
    let ms = dualfem::shell::LinearElastic::with_shear_factor(1e6, 0.3, 5.0 / 6.0).unwrap();
    let report = Check::energy(|x| el.energy(&ms, &x))
        .name("shell: all-AD routes")
        .candidate("hyper-dual blocks of 5", |x| {
            let (_, f, k) = energy_hessian_blocks::<f64, 12, 5>(|y| el.energy(&ms, &y), x);
            (f, k)
        })
        .candidate("Jacobian of the gradient", |x| {
            let (_, f, k) = energy_hessian_nested::<f64, 12>(|y| el.energy(&ms, &y), x);
            (f, k)
        })
        .states(shell::states(&nodes))
        .count(3)
        .tolerances(1e-12, 1e-6)
        .run();
    show(&report);
}
