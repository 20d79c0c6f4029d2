//! Walk-through: check a stiffness matrix you derived by hand, against AD and finite differences.
//! `cargo run --release --example verify_your_matrix`
//!
//! The element is the flat membrane triangle of Oden & Kubitza with the incompressible
//! neo-Hookean energy W = c (I₁ − 3), I₁ = tr C + 1/det C (Eq. 43). Its force and tangent are
//! typed in below from the formulas, as a reader would after a derivation on paper:
//!
//! - kinematics: F = Σ_N x_N ⊗ g_N (3×2), C = FᵀF, J = det C;
//! - stress: S = 2 ∂W/∂C = 2c (I − C⁻¹/J);
//! - material tangent: dS = (2c/J)[(C⁻¹ : dC) C⁻¹ + C⁻¹ dC C⁻¹], so with dC = 2 dE
//!   ℂ_αβγδ = (4c/J)[C⁻¹_αβ C⁻¹_γδ + ½(C⁻¹_αγ C⁻¹_βδ + C⁻¹_αδ C⁻¹_βγ)];
//! - force: f_Ni = A₀h₀ F_iα S_αβ g_Nβ;
//! - tangent: K_Ni,Mk = A₀h₀ [δ_ik g_Nα S_αβ g_Mβ + F_iα g_Nβ ℂ_αβγδ F_kγ g_Mδ].
//!
//! Then the same matrix with a typical slip — J = det C treated as a constant when
//! differentiating S, which drops the C⁻¹ ⊗ C⁻¹ term of ℂ — and the harness' report that finds it.
use dualfem::material::NeoHookean;
use dualfem::membrane::Tri3;
use dualfem::verify::{Check, States, Verdict};
use nalgebra::{Matrix2, Matrix3x2, SMatrix, SVector, Vector3};

const C: f64 = 1.14; // kg/cm², the neo-Hookean constant (μ/2)

/// F, C⁻¹, J and S at the current positions x.
fn kinematics(
    tri: &Tri3<f64>,
    x: &SVector<f64, 9>,
) -> (Matrix3x2<f64>, Matrix2<f64>, f64, Matrix2<f64>) {
    let f = Matrix3x2::from_fn(|i, a| (0..3).map(|n| x[3 * n + i] * tri.g[(n, a)]).sum());
    let c = f.transpose() * f;
    let j = c.determinant();
    let ci = c.try_inverse().expect("collapsed triangle");
    let s = (Matrix2::identity() - ci / j) * (2.0 * C);
    (f, ci, j, s)
}

/// Hand-derived internal force f_Ni = A₀h₀ F_iα S_αβ g_Nβ.
fn my_force(tri: &Tri3<f64>, x: &SVector<f64, 9>) -> SVector<f64, 9> {
    let (f, _, _, s) = kinematics(tri, x);
    let fs = f * s;
    let ah = tri.area * tri.thickness;
    SVector::from_fn(|r, _| {
        let (n, i) = (r / 3, r % 3);
        ah * (0..2).map(|b| fs[(i, b)] * tri.g[(n, b)]).sum::<f64>()
    })
}

/// Hand-derived tangent; `slip = true` forgets that J depends on C.
fn my_stiffness(tri: &Tri3<f64>, x: &SVector<f64, 9>, slip: bool) -> SMatrix<f64, 9, 9> {
    let (f, ci, j, s) = kinematics(tri, x);
    let vol = if slip { 0.0 } else { 1.0 };
    let tangent = |a: usize, b: usize, c: usize, d: usize| {
        4.0 * C / j
            * (vol * ci[(a, b)] * ci[(c, d)]
                + 0.5 * (ci[(a, c)] * ci[(b, d)] + ci[(a, d)] * ci[(b, c)]))
    };
    let g = &tri.g;
    let ah = tri.area * tri.thickness;
    SMatrix::from_fn(|r, q| {
        let (n, i, m, k) = (r / 3, r % 3, q / 3, q % 3);
        let mut v = 0.0;
        for a in 0..2 {
            for b in 0..2 {
                if i == k {
                    v += g[(n, a)] * s[(a, b)] * g[(m, b)];
                }
                for c in 0..2 {
                    for d in 0..2 {
                        v += f[(i, a)] * g[(n, b)] * tangent(a, b, c, d) * f[(k, c)] * g[(m, d)];
                    }
                }
            }
        }
        ah * v
    })
}

fn main() {
    let x_ref = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(2.0, 0.2, 0.0),
        Vector3::new(0.3, 1.7, 0.4),
    ];
    let tri = Tri3::new(x_ref, 0.127).unwrap();
    let mat = NeoHookean::new(C).unwrap();
    let x0 = SVector::<f64, 9>::from_iterator(x_ref.iter().flatten().copied());

    println!("1. The energy, written once over the scalar (the crate's Tri3::energy), is the");
    println!("   reference: AD gives its gradient and Hessian, central differences check both.");
    println!("   The typed-in force and tangent are the candidate \"hand\".\n");
    // the crate's energy takes (X, u = x − X); the states are positions x
    let report = Check::energy(|x| tri.energy(&mat, &x0, &dualfem::verify::displacement(&x, &x0)))
        .name("neo-Hookean triangle, typed in")
        .hand(|x| my_force(&tri, x), |x| my_stiffness(&tri, x, false))
        .states(States::positions(x0, 3))
        .run();
    println!("{report}");
    assert!(report.passed());

    println!("2. The same matrix with a derivation slip: J = det C held constant in dS/dC.\n");
    let slipped = Check::energy(|x| tri.energy(&mat, &x0, &dualfem::verify::displacement(&x, &x0)))
        .name("neo-Hookean triangle, with the slip")
        .hand(|x| my_force(&tri, x), |x| my_stiffness(&tri, x, true))
        .states(States::positions(x0, 3))
        .run();
    println!("{slipped}");
    let hand = slipped.candidate("hand").unwrap();
    assert!(!slipped.passed());
    assert!(hand.residual_vs_ad.as_ref().unwrap().passed());
    assert_eq!(hand.tangent_vs_fd.verdict(), Verdict::Disagree);
    println!("How to read it: the residual still agrees (the slip is in the tangent only); the");
    println!(
        "tangent is off by {:.1e} against AD and by {:.1e} against FD, whose own error estimate is",
        hand.tangent_vs_ad.max_rel, hand.tangent_vs_fd.max_rel
    );
    println!(
        "{:.1e} — a real disagreement, not FD noise. The antisymmetric part agrees ({:.1e}): the",
        slipped.fd_error,
        hand.tangent_vs_ad.antisym_rel.unwrap()
    );
    println!(
        "error is symmetric, as a missing term of ℂ is. The worst entry is K({},{}) in state {}, and",
        hand.tangent_vs_ad.worst.row, hand.tangent_vs_ad.worst.col, hand.tangent_vs_ad.worst.state
    );
    println!(
        "{} of the 81 entries are beyond the threshold: every one that ℂ reaches.",
        hand.tangent_vs_ad.flagged().len()
    );
}
