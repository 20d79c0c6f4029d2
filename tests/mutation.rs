//! Proof that the harness can fail: every hand-derived kernel of the crate, mutated one term at a
//! time, must be flagged by [`dualfem::verify::Check`], and the harness must point at the entries
//! the mutation touched.
//!
//! The mutations act on the hand kernels' **outputs** (we do not edit the hand code): a sign of
//! one block, a factor 2 on one term, a dropped geometric stiffness K_G (the triangles and the
//! frustum return it apart through `*_parts_hand` / `mooney_axisym_geometric_hand`; the shell
//! through `shell_stiffness_hand`), a dropped finite-rotation term of the shell
//! (`shell_finite_rotation_stiffness_hand`, the slip of keeping the paper's Eq. 29 with an exact
//! director), a transposed pressure stiffness or pressure block, a wrong residual entry, and one
//! subtle slip (a relative 1e-7 on one entry) that finite differences cannot see but AD can.
//!
//! For each mutant, over the harness' own states (`Report::sampled`):
//! - touched T = entries where the mutant differs from the unmutated hand kernel in some state;
//!   strongly touched S = those where it differs by more than 100 × tol × max|K|;
//! - the mutant fails, S ⊆ flagged ⊆ T for the AD leg (so the harness blames exactly the entries
//!   changed, and all the ones changed by more than round-off), its worst entry is in T;
//! - T lies inside the structural mask that the mutation's name describes (a check of the test);
//! - a gross mutation (> 100 × fd_tol) is also a DISAGREE against FD, with flagged ⊆ T; a
//!   residual-only mutation leaves both tangent legs passing.
//!
//! The unmutated kernel ("hand") passes in the same run. Kernels covered: the Mooney and
//! neo-Hookean triangles, the Mooney material S and D, the triangle and frustum pressure, the
//! frustum, the shell (K_I + K_G, finite rotation, pressure), the Hookean bar, the J2 consistent
//! tangent, the fabric's Eq. (58), the triangle and shell consistent masses.
use dualfem::material::{MembraneEnergy, Mooney, NeoHookean};
use dualfem::membrane::hand::*;
use dualfem::membrane::pressure::{axisym_load, triangle_load};
use dualfem::membrane::{Axisym2, Tri3};
use dualfem::scalar::Scalar;
use dualfem::shell::hand::*;
use dualfem::shell::pressure::shell_load;
use dualfem::shell::{LinearElastic, Shell4, ShellNode};
use dualfem::verify::{Check, Comparison, Report, States, Verdict};
use nalgebra::{DMatrix, Matrix2, SMatrix, SVector, Vector3};
use std::rc::Rc;

/// (f, K_M, K_G) of a triangle kernel.
type TriParts<'a> =
    Rc<dyn Fn(&SVector<f64, 9>) -> (SVector<f64, 9>, SMatrix<f64, 9, 9>, SMatrix<f64, 9, 9>) + 'a>;
type Pair<const M: usize, const N: usize> = (SVector<f64, M>, SMatrix<f64, M, N>);
type Kernel<'a, const M: usize, const N: usize> = Rc<dyn Fn(&SVector<f64, N>) -> Pair<M, N> + 'a>;

/// One mutation of a hand kernel's output.
struct Mutant<'a, const M: usize, const N: usize> {
    name: &'static str,
    eval: Kernel<'a, M, N>,
    /// Where the mutation may act on the tangent (None: nowhere, a residual-only mutant).
    tangent_mask: Option<fn(usize, usize) -> bool>,
    /// Where it may act on the residual (None: nowhere).
    residual_mask: Option<fn(usize) -> bool>,
}

fn mutant<'a, const M: usize, const N: usize>(
    name: &'static str,
    tangent_mask: Option<fn(usize, usize) -> bool>,
    residual_mask: Option<fn(usize) -> bool>,
    eval: impl Fn(&SVector<f64, N>) -> Pair<M, N> + 'a,
) -> Mutant<'a, M, N> {
    Mutant {
        name,
        eval: Rc::new(eval),
        tangent_mask,
        residual_mask,
    }
}

/// Touched and strongly touched entries of a mutation over the states.
fn touched<const R: usize, const C: usize>(
    pairs: &[(SMatrix<f64, R, C>, SMatrix<f64, R, C>)],
    tol: f64,
) -> (DMatrix<bool>, DMatrix<bool>, f64) {
    let mut t = DMatrix::from_element(R, C, false);
    let mut s = DMatrix::from_element(R, C, false);
    let mut largest = 0.0f64;
    for (orig, mutated) in pairs {
        let scale = orig.amax().max(1e-300);
        for i in 0..R {
            for j in 0..C {
                let d = (mutated[(i, j)] - orig[(i, j)]).abs() / scale;
                largest = largest.max(d);
                t[(i, j)] |= d > 0.0;
                s[(i, j)] |= d > 100.0 * tol;
            }
        }
    }
    (t, s, largest)
}

/// S ⊆ flagged ⊆ T and the worst entry in T.
fn points_at(c: &Comparison, t: &DMatrix<bool>, s: &DMatrix<bool>, who: &str) {
    let flagged = c.flagged();
    assert!(!flagged.is_empty(), "{who}: {} flagged nothing", c.what);
    for &(i, j) in &flagged {
        assert!(
            t[(i, j)],
            "{who}: {} flagged untouched entry ({i},{j})",
            c.what
        );
    }
    for i in 0..t.nrows() {
        for j in 0..t.ncols() {
            if s[(i, j)] {
                assert!(
                    flagged.contains(&(i, j)),
                    "{who}: {} missed ({i},{j})",
                    c.what
                );
            }
        }
    }
    assert!(
        t[(c.worst.row, c.worst.col)],
        "{who}: worst entry of {} not touched",
        c.what
    );
}

/// Run the check with the unmutated kernel and every mutant as candidates; assert as described
/// in the module doc. Returns the report.
fn catch_all<'a, const M: usize, const N: usize>(
    check: Check<'a, M, N>,
    original: Kernel<'a, M, N>,
    mutants: Vec<Mutant<'a, M, N>>,
) -> Report {
    let o = original.clone();
    let mut check = check.candidate("hand", move |x| o(x));
    for m in &mutants {
        let e = m.eval.clone();
        check = check.candidate(m.name, move |x| e(x));
    }
    let report = check.run();
    let (tol, fd_tol) = (report.options.tol, report.options.fd_tol);
    let hand = report.candidate("hand").unwrap();
    assert!(hand.passed(), "the unmutated kernel fails:\n{report}");
    println!(
        "{}: {} mutants, {} states",
        report.name,
        mutants.len(),
        report.states
    );
    // change = max|ΔK|/max|K| of the mutation; S ⊆ flagged ⊆ T (strongly touched, touched)
    println!(
        "  {:<46} {:>9} {:>9} {:>9}  {:<10} {:>8} {:>4} {:>4} {:>4}",
        "mutant", "change", "AD leg", "FD leg", "FD verdict", "worst", "S", "flag", "T"
    );
    for m in &mutants {
        let c = report.candidate(m.name).unwrap();
        assert!(!c.passed(), "mutant '{}' not caught:\n{report}", m.name);
        let xs: Vec<SVector<f64, N>> = report
            .sampled
            .iter()
            .map(|x| SVector::from_column_slice(x))
            .collect();
        let evals: Vec<(Pair<M, N>, Pair<M, N>)> =
            xs.iter().map(|x| (original(x), (m.eval)(x))).collect();
        let kp: Vec<_> = evals.iter().map(|(a, b)| (a.1, b.1)).collect();
        let rp: Vec<_> = evals.iter().map(|(a, b)| (a.0, b.0)).collect();
        let (tk, sk, dk) = touched(&kp, tol);
        let (tr, sr, dr) = touched(&rp, tol);
        let who = format!("{} / {}", report.name, m.name);
        // the mutation acts where its name says
        for i in 0..M {
            for j in 0..N {
                if tk[(i, j)] {
                    assert!(
                        m.tangent_mask.is_some_and(|f| f(i, j)),
                        "{who}: touches K({i},{j})"
                    );
                }
            }
            if tr[(i, 0)] {
                assert!(
                    m.residual_mask.is_some_and(|f| f(i)),
                    "{who}: touches r({i})"
                );
            }
        }
        if dk > 0.0 {
            points_at(&c.tangent_vs_ad, &tk, &sk, &who);
            if dk > 100.0 * fd_tol {
                assert_eq!(
                    c.tangent_vs_fd.verdict(),
                    Verdict::Disagree,
                    "{who}: FD leg"
                );
                for (i, j) in c.tangent_vs_fd.flagged() {
                    assert!(tk[(i, j)], "{who}: FD leg flagged untouched ({i},{j})");
                }
            }
        } else {
            assert!(
                c.tangent_vs_ad.passed() && c.tangent_vs_fd.passed(),
                "{who}: tangent blamed"
            );
        }
        if dr > 0.0 {
            points_at(c.residual_vs_ad.as_ref().unwrap(), &tr, &sr, &who);
        } else {
            assert!(
                c.residual_vs_ad.as_ref().unwrap().passed(),
                "{who}: residual blamed"
            );
        }
        let leg = if dk > 0.0 {
            &c.tangent_vs_ad
        } else {
            c.residual_vs_ad.as_ref().unwrap()
        };
        let (t, st) = if dk > 0.0 { (&tk, &sk) } else { (&tr, &sr) };
        let count = |m: &DMatrix<bool>| m.iter().filter(|b| **b).count();
        println!(
            "  {:<46} {:>9.2e} {:>9.2e} {:>9.2e}  {:<10} {:>8} {:>4} {:>4} {:>4}",
            m.name,
            dk.max(dr),
            leg.max_rel,
            c.tangent_vs_fd.max_rel,
            format!("{:?}", c.tangent_vs_fd.verdict()),
            format!("({},{})", leg.worst.row, leg.worst.col),
            count(st),
            leg.flagged().len(),
            count(t),
        );
    }
    report
}

fn block(i: usize, j: usize, size: usize) -> (usize, usize) {
    (i / size, j / size)
}

// ---------------------------------------------------------------------------------------------
// membrane triangles (Oden & Kubitza Eqs. 48, 50)

fn triangle() -> (Tri3<f64>, SVector<f64, 9>) {
    let x0 = [
        Vector3::new(0.1, -0.2, 0.3),
        Vector3::new(2.2, 0.3, -0.1),
        Vector3::new(0.4, 1.9, 0.2),
    ];
    (
        Tri3::new(x0, 0.127).unwrap(),
        SVector::from_iterator(x0.iter().flat_map(|v| v.iter().copied())),
    )
}

fn same_direction(i: usize, j: usize) -> bool {
    i % 3 == j % 3
}

/// Mutants of a triangle kernel split as (f, K_M, K_G).
fn triangle_mutants<'a>(parts: TriParts<'a>, subtle: bool) -> Vec<Mutant<'a, 9, 9>> {
    let p = |f: fn(SVector<f64, 9>, SMatrix<f64, 9, 9>, SMatrix<f64, 9, 9>) -> Pair<9, 9>| {
        let parts = parts.clone();
        move |x: &SVector<f64, 9>| {
            let (r, km, kg) = parts(x);
            f(r, km, kg)
        }
    };
    let mut v = vec![
        mutant(
            "drop K_G",
            Some(same_direction),
            None,
            p(|r, km, _| (r, km)),
        ),
        mutant(
            "sign of K_G",
            Some(same_direction),
            None,
            p(|r, km, kg| (r, km - kg)),
        ),
        mutant(
            "2 x K_G",
            Some(same_direction),
            None,
            p(|r, km, kg| (r, km + kg * 2.0)),
        ),
        mutant(
            "2 x K_M node block (2,2)",
            Some(|i, j| block(i, j, 3) == (2, 2)),
            None,
            p(|r, km, kg| {
                let mut k = km + kg;
                let b = km.fixed_view::<3, 3>(6, 6) * 2.0 + kg.fixed_view::<3, 3>(6, 6);
                k.fixed_view_mut::<3, 3>(6, 6).copy_from(&b);
                (r, k)
            }),
        ),
        mutant(
            "sign of node blocks (0,1), (1,0)",
            Some(|i, j| matches!(block(i, j, 3), (0, 1) | (1, 0))),
            None,
            p(|r, km, kg| {
                let mut k = km + kg;
                for (a, b) in [(0, 3), (3, 0)] {
                    let blk = -k.fixed_view::<3, 3>(a, b);
                    k.fixed_view_mut::<3, 3>(a, b).copy_from(&blk);
                }
                (r, k)
            }),
        ),
        mutant(
            "residual: 2 x force on node 1",
            None,
            Some(|i| i / 3 == 1),
            p(|mut r, km, kg| {
                for i in 3..6 {
                    r[i] *= 2.0;
                }
                (r, km + kg)
            }),
        ),
    ];
    if subtle {
        v.push(mutant(
            "subtle: K(0,0) x (1 + 1e-7)",
            Some(|i, j| (i, j) == (0, 0)),
            None,
            p(|r, km, kg| {
                let mut k = km + kg;
                k[(0, 0)] *= 1.0 + 1e-7;
                (r, k)
            }),
        ));
    }
    v
}

fn check_triangle<'a, M: MembraneEnergy<f64>>(
    name: &str,
    m: &'a M,
    tri: &'a Tri3<f64>,
    x_ref: SVector<f64, 9>,
    parts: TriParts<'a>,
    subtle: bool,
) -> Report {
    let pp = parts.clone();
    let original: Kernel<'a, 9, 9> = Rc::new(move |x| {
        let (r, km, kg) = pp(x);
        (r, km + kg)
    });
    // states are positions x; the element takes (X, u = x − X)
    let check =
        Check::energy(move |x| tri.energy(m, &x_ref, &dualfem::verify::displacement(&x, &x_ref)))
            .name(name)
            .states(States::positions(x_ref, 3))
            .accept(move |x| {
                dualfem::scalar::det2(&tri.right_cauchy_green(&x_ref, &(x - x_ref))) > 0.0
            })
            .count(8);
    catch_all(check, original, triangle_mutants(parts, subtle))
}

#[test]
fn mooney_triangle_mutants_are_caught() {
    let (tri, x_ref) = triangle();
    let m = Mooney::new(1.75, 0.15).unwrap();
    let parts = Rc::new(|x: &SVector<f64, 9>| {
        let (_, f, km, kg) = mooney_triangle_parts_hand(
            1.75,
            0.15,
            tri.thickness,
            tri.area,
            &tri.g,
            &x_ref,
            &(x - x_ref),
        );
        (f, km, kg)
    });
    let report = check_triangle("Mooney triangle", &m, &tri, x_ref, parts, true);
    // the subtle slip: AD sees it, FD (tol 1e-6) does not
    let c = report.candidate("subtle: K(0,0) x (1 + 1e-7)").unwrap();
    assert!(!c.tangent_vs_ad.passed() && c.tangent_vs_fd.passed());
    assert_eq!(c.tangent_vs_ad.flagged(), vec![(0, 0)]);
}

#[test]
fn neo_hookean_triangle_mutants_are_caught() {
    let (tri, x_ref) = triangle();
    let m = NeoHookean::new(1.14).unwrap();
    let parts = Rc::new(|x: &SVector<f64, 9>| {
        let (_, f, km, kg) = neo_hookean_triangle_parts_hand(
            1.14,
            tri.thickness,
            tri.area,
            &tri.g,
            &x_ref,
            &(x - x_ref),
        );
        (f, km, kg)
    });
    check_triangle("neo-Hookean triangle", &m, &tri, x_ref, parts, false);
}

/// C = I + 2E from the Voigt strain (E11, E22, 2E12).
fn c_of<T: Scalar<f64>>(e: &SVector<T, 3>) -> Matrix2<T> {
    Matrix2::new(T::one() + e[0] * 2.0, e[2], e[2], T::one() + e[1] * 2.0)
}

#[test]
fn mooney_material_mutants_are_caught() {
    let m = Mooney::new(1.75, 0.15).unwrap();
    let original: Kernel<3, 3> = Rc::new(|e| {
        let s = mooney_stress_hand(1.75, 0.15, &c_of(e));
        (
            SVector::from([s[(0, 0)], s[(1, 1)], s[(0, 1)]]),
            mooney_material_tangent_hand(1.75, 0.15, &c_of(e)),
        )
    });
    let o = |f: fn(Pair<3, 3>) -> Pair<3, 3>| {
        let o = original.clone();
        move |e: &SVector<f64, 3>| f(o(e))
    };
    let check = Check::energy(|e| m.energy(&c_of(&e)))
        .name("Mooney S and D (Eqs. 40, 42)")
        .states(States::perturb(
            SVector::from([0.3, 0.2, 0.1]),
            SVector::from([0.35, 0.35, 0.3]),
        ))
        .accept(|e| dualfem::scalar::det2(&c_of(e)) > 0.1);
    let mutants = vec![
        mutant(
            "2 x shear modulus D(2,2)",
            Some(|i, j| (i, j) == (2, 2)),
            None,
            o(|(s, mut d)| {
                d[(2, 2)] *= 2.0;
                (s, d)
            }),
        ),
        mutant(
            "sign of D(0,1), D(1,0)",
            Some(|i, j| matches!((i, j), (0, 1) | (1, 0))),
            None,
            o(|(s, mut d)| {
                d[(0, 1)] = -d[(0, 1)];
                d[(1, 0)] = -d[(1, 0)];
                (s, d)
            }),
        ),
        mutant(
            "residual: 2 x S12",
            None,
            Some(|i| i == 2),
            o(|(mut s, d)| {
                s[2] *= 2.0;
                (s, d)
            }),
        ),
    ];
    catch_all(check, original, mutants);
}

#[test]
fn triangle_pressure_mutants_are_caught() {
    let (_, x_ref) = triangle();
    let original: Kernel<9, 9> = Rc::new(|x| pressure_triangle_hand(0.097, x));
    let o = |f: fn(Pair<9, 9>) -> Pair<9, 9>| {
        let o = original.clone();
        move |x: &SVector<f64, 9>| f(o(x))
    };
    let check = Check::residual(|x| triangle_load(0.097, &x))
        .name("triangle follower pressure")
        .states(States::positions(x_ref, 3))
        .count(10);
    let mutants = vec![
        mutant(
            "transposed L",
            Some(|i, j| i != j),
            None,
            o(|(q, l)| (q, l.transpose())),
        ),
        mutant(
            "block dQ/dx2 transposed in place",
            Some(|_, j| j / 3 == 2),
            None,
            o(|(q, mut l)| {
                for n in 0..3 {
                    let b = l.fixed_view::<3, 3>(3 * n, 6).transpose();
                    l.fixed_view_mut::<3, 3>(3 * n, 6).copy_from(&b);
                }
                (q, l)
            }),
        ),
        mutant(
            "drop dQ/dx0 columns",
            Some(|_, j| j < 3),
            None,
            o(|(q, mut l)| {
                l.fixed_view_mut::<9, 3>(0, 0).fill(0.0);
                (q, l)
            }),
        ),
        mutant(
            "residual: 2 x load",
            None,
            Some(|_| true),
            o(|(q, l)| (q * 2.0, l)),
        ),
    ];
    let report = catch_all(check, original, mutants);
    // a transposed follower stiffness has the right symmetric part and the wrong antisymmetric one
    let t = &report.candidate("transposed L").unwrap().tangent_vs_ad;
    assert!(t.sym_rel.unwrap() <= t.tol && t.antisym_rel.unwrap() > 1e-2);
}

// ---------------------------------------------------------------------------------------------
// frustum (axisymmetric membrane)

fn frustum() -> (Axisym2<f64>, SVector<f64, 4>) {
    let x_ref = SVector::<f64, 4>::new(1.2, 0.1, 2.3, -0.2);
    (Axisym2::new(x_ref, 0.02).unwrap(), x_ref)
}

fn frustum_states<'a>(x_ref: SVector<f64, 4>) -> States<'a, 4> {
    States::perturb(x_ref * 1.6, SVector::from_element(0.2))
}

#[test]
fn frustum_mutants_are_caught() {
    let (el, x_ref) = frustum();
    let (c1, c2, h0) = (1.75, 1.75 / 9.5, 0.02);
    let m = Mooney::new(c1, c2).unwrap();
    let parts = Rc::new(move |x: &SVector<f64, 4>| {
        let u = x - x_ref;
        let (_, f, k) = mooney_axisym_hand(c1, c2, h0, &x_ref, &u);
        (f, k, mooney_axisym_geometric_hand(c1, c2, h0, &x_ref, &u))
    });
    let p = |f: fn(SVector<f64, 4>, SMatrix<f64, 4, 4>, SMatrix<f64, 4, 4>) -> Pair<4, 4>| {
        let parts = parts.clone();
        move |x: &SVector<f64, 4>| {
            let (r, k, kg) = parts(x);
            f(r, k, kg)
        }
    };
    let original: Kernel<4, 4> = Rc::new(p(|r, k, _| (r, k)));
    let all = |_: usize, _: usize| true;
    let mutants = vec![
        mutant("drop K_G", Some(all), None, p(|r, k, kg| (r, k - kg))),
        mutant(
            "sign of K_G",
            Some(all),
            None,
            p(|r, k, kg| (r, k - kg * 2.0)),
        ),
        mutant(
            "sign of node blocks (0,1), (1,0)",
            Some(|i, j| matches!(block(i, j, 2), (0, 1) | (1, 0))),
            None,
            p(|r, mut k, _| {
                for (a, b) in [(0, 2), (2, 0)] {
                    let blk = -k.fixed_view::<2, 2>(a, b);
                    k.fixed_view_mut::<2, 2>(a, b).copy_from(&blk);
                }
                (r, k)
            }),
        ),
        mutant(
            "residual: 2 x f(z1)",
            None,
            Some(|i| i == 3),
            p(|mut r, k, _| {
                r[3] *= 2.0;
                (r, k)
            }),
        ),
    ];
    let check = Check::energy(|x| el.energy(&m, &dualfem::verify::displacement(&x, &x_ref)))
        .name("Mooney frustum")
        .states(frustum_states(x_ref))
        .count(10);
    catch_all(check, original, mutants);

    let original: Kernel<4, 4> = Rc::new(|x| pressure_axisym_hand(0.05, x));
    let o = |f: fn(Pair<4, 4>) -> Pair<4, 4>| {
        let o = original.clone();
        move |x: &SVector<f64, 4>| f(o(x))
    };
    let mutants = vec![
        mutant(
            "transposed L",
            Some(|i, j| i != j),
            None,
            o(|(q, l)| (q, l.transpose())),
        ),
        mutant(
            "sign of column dQ/dz0",
            Some(|_, j| j == 1),
            None,
            o(|(q, mut l)| {
                l.set_column(1, &-l.column(1));
                (q, l)
            }),
        ),
        mutant(
            "2 x rows of node 1",
            Some(|i, _| i >= 2),
            None,
            o(|(q, mut l)| {
                l.fixed_view_mut::<2, 4>(2, 0).scale_mut(2.0);
                (q, l)
            }),
        ),
        mutant(
            "residual: sign of Q(r0)",
            None,
            Some(|i| i == 0),
            o(|(mut q, l)| {
                q[0] = -q[0];
                (q, l)
            }),
        ),
    ];
    let check = Check::residual(|x| axisym_load(0.05, &x))
        .name("frustum follower pressure")
        .states(frustum_states(x_ref))
        .count(10);
    let report = catch_all(check, original, mutants);
    let t = &report.candidate("transposed L").unwrap().tangent_vs_ad;
    assert!(t.sym_rel.unwrap() <= t.tol && t.antisym_rel.unwrap() > 1e-2);
}

// ---------------------------------------------------------------------------------------------
// shell of revolution (Larsen & Popov Eqs. 28–32)

fn shell() -> (Shell4<f64>, [ShellNodeHand<f64>; 4]) {
    let nodes: [ShellNode<f64>; 4] = std::array::from_fn(|i| {
        let phi = 0.2 + 0.05 * i as f64 / 3.0;
        ShellNode {
            r: 50.0 * phi.sin(),
            z: 50.0 * phi.cos(),
            theta: std::f64::consts::FRAC_PI_2 - phi,
            h: 0.8,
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
fn reference_dofs(nodes: &[ShellNodeHand<f64>; 4]) -> SVector<f64, 12> {
    SVector::from_fn(|k, _| [nodes[k / 3].r, nodes[k / 3].z, 0.0][k % 3])
}

fn shell_states<'a>(nodes: &[ShellNodeHand<f64>; 4]) -> States<'a, 12> {
    let amp = SVector::<f64, 12>::from_fn(|k, _| if k % 3 == 2 { 0.3 } else { 0.2 });
    States::perturb(reference_dofs(nodes), amp)
}

type ShellParts = (
    SVector<f64, 12>,
    SMatrix<f64, 12, 12>,
    SMatrix<f64, 12, 12>,
    SMatrix<f64, 12, 12>,
);

#[test]
fn shell_mutants_are_caught() {
    let (el, nodes) = shell();
    let (e, nu, kappa) = (1e6, 0.3, 5.0 / 6.0);
    let mat = LinearElastic::with_shear_factor(e, nu, kappa).unwrap();
    let x_ref = reference_dofs(&nodes);
    // (R_E, K_I, K_G, K_rot) of q = x − X
    let parts = Rc::new(move |x: &SVector<f64, 12>| -> ShellParts {
        let q = x - x_ref;
        let (_, f, ki, kg) = shell_kernel_hand(&nodes, e, nu, kappa, 4, 3, &q);
        (
            f,
            ki,
            kg,
            shell_finite_rotation_stiffness_hand(&nodes, e, nu, kappa, 4, 3, &q),
        )
    });
    let p = |f: fn(ShellParts) -> Pair<12, 12>| {
        let parts = parts.clone();
        move |x: &SVector<f64, 12>| f(parts(x))
    };
    let original: Kernel<12, 12> = Rc::new(p(|(r, ki, kg, _)| (r, ki + kg)));
    let all = |_: usize, _: usize| true;
    let alpha_diagonal = |i: usize, j: usize| i == j && i % 3 == 2;
    let mutants = vec![
        mutant("drop K_G", Some(all), None, p(|(r, ki, _, _)| (r, ki))),
        mutant(
            "sign of K_G",
            Some(all),
            None,
            p(|(r, ki, kg, _)| (r, ki - kg)),
        ),
        mutant(
            "2 x K_I",
            Some(all),
            None,
            p(|(r, ki, kg, _)| (r, ki * 2.0 + kg)),
        ),
        mutant(
            "drop finite-rotation term (Eq. 29 as printed)",
            Some(alpha_diagonal),
            None,
            p(|(r, ki, kg, krot)| (r, ki + kg - krot)),
        ),
        mutant(
            "sign of the w-alpha coupling",
            Some(|i, j| (i % 3, j % 3) == (1, 2) || (i % 3, j % 3) == (2, 1)),
            None,
            p(|(r, ki, kg, _)| {
                let mut k = ki + kg;
                for i in 0..12 {
                    for j in 0..12 {
                        if (i % 3, j % 3) == (1, 2) || (i % 3, j % 3) == (2, 1) {
                            k[(i, j)] = -k[(i, j)];
                        }
                    }
                }
                (r, k)
            }),
        ),
        mutant(
            "residual: 2 x moments R_E(alpha)",
            None,
            Some(|i| i % 3 == 2),
            p(|(mut r, ki, kg, _)| {
                for i in (2..12).step_by(3) {
                    r[i] *= 2.0;
                }
                (r, ki + kg)
            }),
        ),
    ];
    let check = Check::energy(|x| el.energy(&mat, &x))
        .name("shell element K_I + K_G")
        .states(shell_states(&nodes))
        .count(4);
    catch_all(check, original, mutants);

    let original: Kernel<12, 12> =
        Rc::new(move |x| shell_pressure_hand(&nodes, -30.0, &(x - x_ref)));
    let o = |f: fn(Pair<12, 12>) -> Pair<12, 12>| {
        let o = original.clone();
        move |x: &SVector<f64, 12>| f(o(x))
    };
    let u_w = |i: usize, j: usize| (i % 3, j % 3) == (0, 1);
    let mutants = vec![
        mutant(
            "transposed L",
            Some(|i, j| i != j),
            None,
            o(|(q, l)| (q, l.transpose())),
        ),
        mutant(
            "sign of dQ_u/dw",
            Some(u_w),
            None,
            o(|(q, mut l)| {
                for i in 0..12 {
                    for j in 0..12 {
                        if (i % 3, j % 3) == (0, 1) {
                            l[(i, j)] = -l[(i, j)];
                        }
                    }
                }
                (q, l)
            }),
        ),
        mutant(
            "drop dQ_w/du",
            Some(|i, j| (i % 3, j % 3) == (1, 0)),
            None,
            o(|(q, mut l)| {
                for i in (1..12).step_by(3) {
                    for j in (0..12).step_by(3) {
                        l[(i, j)] = 0.0;
                    }
                }
                (q, l)
            }),
        ),
        mutant(
            "residual: 2 x Q_w",
            None,
            Some(|i| i % 3 == 1),
            o(|(mut q, l)| {
                for i in (1..12).step_by(3) {
                    q[i] *= 2.0;
                }
                (q, l)
            }),
        ),
    ];
    let check = Check::residual(|x| shell_load(-30.0, &x))
        .name("shell follower pressure")
        .states(shell_states(&nodes))
        .count(4);
    let report = catch_all(check, original, mutants);
    let t = &report.candidate("transposed L").unwrap().tangent_vs_ad;
    assert!(t.sym_rel.unwrap() <= t.tol && t.antisym_rel.unwrap() > 1e-2);
}

// ---------------------------------------------------------------------------------------------
// the Hookean bar (Oden & Kubitza §6.1), closed-form force and stiffness

#[test]
fn bar_mutants_are_caught() {
    use dualfem::material::Hookean;
    use dualfem::membrane::bar::hand_force_and_stiffness;
    use dualfem::membrane::Bar2;
    let e = 703_000.0;
    let m = Hookean::new(e, 0.3).unwrap();
    let (a, b) = (Vector3::new(0.3, -0.2, 0.5), Vector3::new(4.1, 1.3, -0.7));
    let bar = Bar2::new([a, b], 0.8).unwrap();
    let x_ref = SVector::<f64, 6>::from_fn(|i, _| [a, b][i / 3][i % 3]);
    let original: Kernel<6, 6> = Rc::new(move |x| {
        let (_, f, k) = hand_force_and_stiffness(e, &bar, x);
        (f, k)
    });
    // K = K_M + K_G with K_G = (N/L₀)[[I, −I], [−I, I]]; N/L₀ = f_b·d/|d|² from the output
    let kg = |x: &SVector<f64, 6>, f: &SVector<f64, 6>| {
        let d = x.fixed_rows::<3>(3) - x.fixed_rows::<3>(0);
        let n = f.fixed_rows::<3>(3).dot(&d) / d.norm_squared();
        SMatrix::<f64, 6, 6>::from_fn(|i, j| {
            let s = if (i < 3) == (j < 3) { 1.0 } else { -1.0 };
            if i % 3 == j % 3 {
                s * n
            } else {
                0.0
            }
        })
    };
    let o = |f: fn(&SVector<f64, 6>, Pair<6, 6>, SMatrix<f64, 6, 6>) -> Pair<6, 6>| {
        let o = original.clone();
        move |x: &SVector<f64, 6>| {
            let (r, k) = o(x);
            let g = kg(x, &r);
            f(x, (r, k), g)
        }
    };
    let check = Check::energy(|x| bar.energy(&m, &x))
        .name("Hookean bar (closed form)")
        .states(States::positions(x_ref, 3))
        .fd_step(1e-5);
    let mutants = vec![
        mutant(
            "drop K_G (N/L0 on the diagonal)",
            Some(same_direction),
            None,
            o(|_, (r, k), g| (r, k - g)),
        ),
        mutant(
            "2 x K_M (EA/L0^3 d d^T)",
            Some(|_, _| true),
            None,
            o(|_, (r, k), g| (r, k * 2.0 - g)),
        ),
        mutant(
            "sign of node blocks (0,1), (1,0)",
            Some(|i, j| matches!(block(i, j, 3), (0, 1) | (1, 0))),
            None,
            o(|_, (r, mut k), _| {
                for (a, b) in [(0, 3), (3, 0)] {
                    let blk = -k.fixed_view::<3, 3>(a, b);
                    k.fixed_view_mut::<3, 3>(a, b).copy_from(&blk);
                }
                (r, k)
            }),
        ),
        mutant(
            "residual: 2 x force on node 1",
            None,
            Some(|i| i / 3 == 1),
            o(|_, (mut r, k), _| {
                for i in 3..6 {
                    r[i] *= 2.0;
                }
                (r, k)
            }),
        ),
    ];
    catch_all(check, original, mutants);
}

// ---------------------------------------------------------------------------------------------
// material laws with hand forms: the J2 consistent tangent, the fabric's Eq. (58)

#[test]
fn j2_consistent_tangent_mutants_are_caught() {
    use dualfem::material::{ConstitutiveLaw, J2Plastic};
    use dualfem::scenes::aluminium;
    let law: J2Plastic<f64> = aluminium::Params::paper().plastic().unwrap();
    // a committed plastic state; the steps from it go on yielding
    let state = law.advance(
        &SVector::from([0.012, -0.004, 0.003]),
        &law.initial_state(),
        0.0,
    );
    let centre = state.plastic_strain + SVector::from([0.006, -0.002, 0.0015]);
    assert!(law.update(&centre, &state).dgamma > 0.0);
    let original: Kernel<3, 3> =
        Rc::new(move |e| (law.stress(e, &state), law.hand_tangent(e, &state)));
    let o = |f: fn(Pair<3, 3>) -> Pair<3, 3>| {
        let o = original.clone();
        move |e: &SVector<f64, 3>| f(o(e))
    };
    let elastic = {
        let t = SMatrix::<f64, 3, 3>::from_diagonal(&SVector::from([1.0, 1.0, 2.0]));
        t * law.elastic_matrix() * t
    };
    let check = Check::residual(move |e| law.stress(&e, &state))
        .name("J2 consistent tangent (plane stress)")
        .states(States::perturb(centre, SVector::repeat(1e-3)))
        .accept(move |e| law.update(e, &state).dgamma > 0.0)
        .fd_step(1e-7);
    let mutants = vec![
        mutant(
            "elastic tangent on a plastic step",
            Some(|_, _| true),
            None,
            move |e| (law.stress(e, &state), elastic),
        ),
        mutant(
            "2 x C(2,2) (the shear convention)",
            Some(|i, j| (i, j) == (2, 2)),
            None,
            o(|(s, mut c)| {
                c[(2, 2)] *= 2.0;
                (s, c)
            }),
        ),
        mutant(
            "sign of C(0,1), C(1,0)",
            Some(|i, j| matches!((i, j), (0, 1) | (1, 0))),
            None,
            o(|(s, mut c)| {
                c[(0, 1)] = -c[(0, 1)];
                c[(1, 0)] = -c[(1, 0)];
                (s, c)
            }),
        ),
        mutant(
            "residual: 2 x sigma_3",
            None,
            Some(|i| i == 2),
            o(|(mut s, c)| {
                s[2] *= 2.0;
                (s, c)
            }),
        ),
    ];
    catch_all(check, original, mutants);
}

#[test]
fn fabric_eq58_mutants_are_caught() {
    use dualfem::material::Fabric;
    let f = Fabric::new((500.0, 0.3), (20_000.0, 0.25), 0.2, 0.7).unwrap();
    let c = f.rotated_stiffness();
    let original: Kernel<3, 3> = Rc::new(move |e| (c * e, c));
    let mutated = |m: SMatrix<f64, 3, 3>| move |e: &SVector<f64, 3>| (c * e, m);
    let (mut shear2, mut coupling, mut normal) = (c, c, c);
    shear2[(2, 2)] *= 2.0;
    for (i, j) in [(0, 2), (2, 0), (1, 2), (2, 1)] {
        coupling[(i, j)] = -coupling[(i, j)];
    }
    normal[(0, 1)] *= 2.0;
    normal[(1, 0)] *= 2.0;
    let check = Check::energy(|e| f.energy(&e))
        .name("fabric, Eq. (58) at 0.7 rad")
        .states(States::perturb(SVector::zeros(), SVector::repeat(0.01)))
        .tolerances(1e-13, 1e-8);
    let mutants = vec![
        mutant(
            "2 x E1212",
            Some(|i, j| (i, j) == (2, 2)),
            None,
            mutated(shear2),
        ),
        mutant(
            "sign of the shear couplings E1112, E2212",
            Some(|i, j| (i == 2) != (j == 2)),
            None,
            mutated(coupling),
        ),
        mutant(
            "2 x E1122",
            Some(|i, j| matches!((i, j), (0, 1) | (1, 0))),
            None,
            mutated(normal),
        ),
    ];
    catch_all(check, original, mutants);
}

// ---------------------------------------------------------------------------------------------
// consistent masses (Oden & Kubitza Eq. 19) as Hessians of the kinetic energy in the velocities

#[test]
fn mass_closed_form_mutants_are_caught() {
    use dualfem::membrane::mass::{tri3_kinetic_energy, tri3_mass_closed_form};
    use dualfem::shell::mass::{shell_kinetic_energy, shell_mass_closed_form};
    let rho = 1.3e-6;
    let (tri, _) = triangle();
    let m = tri3_mass_closed_form(&tri, rho).unwrap();
    let original: Kernel<9, 9> = Rc::new(move |v| (m * v, m));
    let lumped = SMatrix::<f64, 9, 9>::from_fn(|i, j| {
        if i == j {
            (0..9).map(|k| m[(i, k)]).sum()
        } else {
            0.0
        }
    });
    let check = Check::energy(|v| tri3_kinetic_energy(&tri, rho, &v))
        .name("triangle consistent mass")
        .states(States::perturb(SVector::zeros(), SVector::repeat(1.0)))
        .tolerances(1e-14, 1e-6);
    let mutants = vec![
        mutant(
            "lumped instead of consistent",
            Some(same_direction),
            None,
            move |v: &SVector<f64, 9>| (m * v, lumped),
        ),
        mutant(
            "2 x node block (1,1)",
            Some(|i, j| block(i, j, 3) == (1, 1)),
            None,
            move |v: &SVector<f64, 9>| {
                let mut k = m;
                let b = k.fixed_view::<3, 3>(3, 3) * 2.0;
                k.fixed_view_mut::<3, 3>(3, 3).copy_from(&b);
                (m * v, k)
            },
        ),
    ];
    catch_all(check, original, mutants);

    // the shell at a rotated state: the director turns with the section
    // (a straight element of constant thickness, where the closed form is exact)
    let el = Shell4::new(
        [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|s| ShellNode {
            r: 3.0,
            z: 1.2 * s,
            theta: std::f64::consts::PI,
            h: 0.15,
        }),
        4,
        3,
    )
    .unwrap();
    let u = SVector::<f64, 12>::from_fn(|k, _| {
        if k % 3 == 2 {
            0.2 + 0.1 * k as f64
        } else {
            0.0
        }
    });
    let ms = shell_mass_closed_form(&el, 1e-4, &u).unwrap();
    let m0 = shell_mass_closed_form(&el, 1e-4, &SVector::zeros()).unwrap();
    let original: Kernel<12, 12> = Rc::new(move |v| (ms * v, ms));
    let rotational = |i: usize, j: usize| i % 3 == 2 || j % 3 == 2;
    let no_coupling = SMatrix::<f64, 12, 12>::from_fn(|i, j| {
        if (i % 3 == 2) != (j % 3 == 2) {
            0.0
        } else {
            ms[(i, j)]
        }
    });
    let check = Check::energy(|v| shell_kinetic_energy(&el, 1e-4, &u, &v))
        .name("shell consistent mass at a rotated state")
        .states(States::perturb(SVector::zeros(), SVector::repeat(1.0)))
        .tolerances(1e-13, 1e-6);
    let mutants = vec![
        mutant(
            "director not turned (mass at alpha = 0)",
            Some(rotational),
            None,
            move |v: &SVector<f64, 12>| (ms * v, m0),
        ),
        mutant(
            "drop the translation-rotation coupling",
            Some(|i, j| (i % 3 == 2) != (j % 3 == 2)),
            None,
            move |v: &SVector<f64, 12>| (ms * v, no_coupling),
        ),
    ];
    catch_all(check, original, mutants);
}
