//! Shells of revolution (Larsen & Popov): element tests (rigid motions, constant states, Gauss
//! rule, locking), the linear closed form, and the scenes against the exact shallow-shell
//! solution and the paper.
use dualfem::exact::reissner_cap::{
    CapWindow, ReissnerCap, ReissnerOptions, ShellModel, SphericalCap,
};
use dualfem::exact::shallow_cap::{cap_limit_load, CapEdge, CapOptions};
use dualfem::model::{Dof, Model, PressureKind, Problem};
use dualfem::scenes::cap::{self, Method, Params};
use dualfem::shell::{Edge, LinearElastic, Shell4, ShellMeridian, ShellNode};
use dualfem::solve::{load_control, CriticalKind, Equilibrium, NewtonOptions};
use nalgebra::SVector;

const GAUSS: (usize, usize) = dualfem::scenes::cap::GAUSS;

fn arc_element(phi0: f64, dphi: f64, radius: f64, h: f64) -> Shell4<f64> {
    Shell4::new(
        std::array::from_fn(|i| {
            let phi = phi0 + dphi * i as f64 / 3.0;
            ShellNode {
                r: radius * phi.sin(),
                z: radius * phi.cos(),
                theta: std::f64::consts::FRAC_PI_2 - phi,
                h,
            }
        }),
        4,
        3,
    )
    .unwrap()
}

#[test]
fn axial_translation_is_strain_free() {
    let m = LinearElastic::new(1e6, 0.3).unwrap();
    let el = arc_element(0.3, 0.2, 10.0, 0.5);
    let mut x = el.x_ref();
    for i in 0..4 {
        x[3 * i + 1] += 3.7;
    }
    let (w, f, _) = el.force_and_stiffness(&m, &x);
    // round-off only: forces ≪ E·h·R·ε
    assert!(
        w.abs() < 1e-18 && f.amax() < 1e-12 * 1e6 * 0.5 * 10.0,
        "{w} {}",
        f.amax()
    );
}

#[test]
fn large_rigid_rotation_of_the_meridian_leaves_meridional_strains_zero() {
    // rotating the meridian by 0.9 rad in the (r, z) plane about a point is rigid for the meridian
    // (exact director rotation); only the hoop strain r/R − 1 may appear
    let el = arc_element(0.2, 0.3, 10.0, 0.8);
    let (c, s) = (0.9f64.cos(), 0.9f64.sin());
    let (r0, z0) = (4.0, 2.0);
    let x = SVector::<f64, 12>::from_fn(|k, _| {
        let nd = &el.nodes()[k / 3];
        let (dr, dz) = (nd.r - r0, nd.z - z0);
        match k % 3 {
            0 => r0 + c * dr - s * dz + 20.0, // shift out to keep r > 0
            1 => z0 + s * dr + c * dz,
            _ => 0.9,
        }
    });
    for xi in [-0.9, -0.2, 0.5] {
        for eta in [-1.0, 0.0, 0.7] {
            let [e_ss, _, e_st] = el.strains(&x, xi, eta).unwrap();
            assert!(e_ss.abs() < 1e-13 && e_st.abs() < 1e-13, "{e_ss} {e_st}");
        }
    }
    // the production route: strains from the displacements through the Taylor data
    for e in el.point_strain_vectors(&(x - el.x_ref())) {
        assert!(e[0].abs() < 1e-13 && e[2].abs() < 1e-13, "{e}");
    }
}

#[test]
fn constant_membrane_state_of_a_uniformly_expanded_sphere() {
    // x = (1 + ε) X on the midsurface: E_ss = E_θθ = ε + ε²/2, E_st = 0 (up to the tilt of the
    // interpolated director against the true normal: ~3e-8 at Δφ = 0.05, ~7e-6 at Δφ = 0.3)
    let el = arc_element(0.4, 0.05, 10.0, 0.2);
    let eps = 0.05;
    let x = SVector::<f64, 12>::from_fn(|k, _| match k % 3 {
        2 => 0.0,
        i => el.x_ref()[3 * (k / 3) + i] * (1.0 + eps),
    });
    for xi in [-1.0, -0.3, 0.6, 1.0] {
        let [a, b, c] = el.strains(&x, xi, 0.0).unwrap();
        let e = eps + eps * eps / 2.0;
        assert!(
            (a - e).abs() < 1e-12 && (b - e).abs() < 1e-12 && c.abs() < 1e-6,
            "{a} {b} {c}"
        );
    }
    // the production route at the midsurface points (η = 0 is the middle of the 3-point rule)
    let strains = el.point_strain_vectors(&(x - el.x_ref()));
    for k in 0..4 {
        let v = strains[3 * k + 1];
        let e = eps + eps * eps / 2.0;
        assert!(
            (v[0] - e).abs() < 1e-12 && (v[1] - e).abs() < 1e-12 && v[2].abs() < 1e-6,
            "{v}"
        );
    }
}

#[test]
fn constant_bending_state_of_a_plate() {
    // a flat annular plate (normals along z) bent to the curvature κ: w = κr²/2, α = κr.
    // E_ss = −η (h/2) κ + (κr)²/2 (the membrane part of the slope), E_θθ = −η (h/2) κ, to O(κ²h)
    let (h, kappa) = (0.1, 1e-5);
    let el = Shell4::new(
        std::array::from_fn(|i| ShellNode {
            r: 5.0 + i as f64 / 3.0,
            z: 0.0,
            theta: std::f64::consts::FRAC_PI_2,
            h,
        }),
        4,
        3,
    )
    .unwrap();
    let x = SVector::<f64, 12>::from_fn(|k, _| {
        let r = el.nodes()[k / 3].r;
        match k % 3 {
            0 => r,
            1 => kappa * r * r / 2.0,
            _ => kappa * r,
        }
    });
    for xi in [-0.8, 0.0, 0.9] {
        for eta in [-1.0, 1.0] {
            let [e_ss, e_tt, e_st] = el.strains(&x, xi, eta).unwrap();
            let expect = -eta * h / 2.0 * kappa;
            let r = 5.5 + xi / 2.0;
            let expect_ss = expect + (kappa * r).powi(2) / 2.0;
            assert!(
                (e_ss - expect_ss).abs() < 1e-3 * expect.abs(),
                "{e_ss} vs {expect_ss}"
            );
            assert!(
                (e_tt - expect).abs() < 1e-3 * expect.abs(),
                "{e_tt} vs {expect}"
            );
            assert!(e_st.abs() < 1e-3 * expect.abs());
        }
    }
    // the production route at every Gauss point (ξ-major order of the 4 × 3 rule)
    let strains = el.point_strain_vectors(&(x - el.x_ref()));
    let rule = |n| dualfem::quadrature::gauss_legendre::<f64>(n).unwrap();
    let mut k = 0;
    for (xi, _) in rule(4).points() {
        for (eta, _) in rule(3).points() {
            let v = strains[k];
            k += 1;
            let expect = -eta * h / 2.0 * kappa;
            let expect_ss = expect + (kappa * (5.5 + xi / 2.0)).powi(2) / 2.0;
            // relative to the extreme-fibre bending strain κh/2 (η = 0 is a Gauss point)
            let scale = kappa * h / 2.0;
            assert!((v[0] - expect_ss).abs() < 1e-3 * scale, "{v}");
            assert!((v[1] - expect).abs() < 1e-3 * scale, "{v}");
            assert!(v[2].abs() < 1e-3 * scale, "{v}");
        }
    }
}

/// A hemisphere (apex to equator) of radius R under internal pressure p, linear regime: the
/// equator's radial displacement.
fn pressurised_hemisphere(n: usize, radius: f64, h: f64, p: f64) -> f64 {
    let cap =
        ShellMeridian::<f64>::spherical(radius, h, std::f64::consts::FRAC_PI_2, n, 1.0, GAUSS)
            .unwrap();
    // equator: symmetry plane (w = 0, α = 0), radial motion free
    let problem = Model::builder(&cap.mesh)
        .shell(
            "sphere",
            "all",
            LinearElastic::new(1e6, 0.3).unwrap(),
            &cap.section,
        )
        .fix("apex", &[Dof::R, Dof::Rotation])
        .fix("edge", &[Dof::Z, Dof::Rotation])
        .follower_pressure("all", p)
        .build()
        .unwrap();
    let path = load_control(&problem, &[1.0], &NewtonOptions::for_precision::<f64>()).unwrap();
    problem.displacement("edge", &path.steps[0].u, 1.0).unwrap()[0][0]
}

/// The clamped cap of `cap` (apex on the axis) in `material`, external pressure `pressure`
/// (follower) at λ = 1.
fn clamped_cap(
    cap: &ShellMeridian<f64>,
    material: LinearElastic<f64>,
    pressure: f64,
) -> Problem<f64> {
    Model::builder(&cap.mesh)
        .shell("cap", "all", material, &cap.section)
        .fix("apex", &[Dof::R, Dof::Rotation])
        .fix("edge", &[Dof::R, Dof::Z, Dof::Rotation])
        .follower_pressure("all", -pressure)
        .build()
        .unwrap()
}

#[test]
fn pressurised_sphere_converges_to_the_membrane_closed_form() {
    // δ = p R²(1 − ν)/(2 E h) at the equator (thin sphere, membrane state); R/h = 1000 also shows
    // the cubic element does not lock
    let (r, h, p) = (100.0, 0.1, 1e-3);
    let exact = p * r * r * (1.0 - 0.3) / (2.0 * 1e6 * h);
    let errs: Vec<f64> = [1, 2, 4, 8]
        .iter()
        .map(|&n| (pressurised_hemisphere(n, r, h, p) / exact - 1.0).abs())
        .collect();
    assert!(errs[3] < 2e-3, "{errs:?}");
    assert!(errs[2] < 5e-3, "{errs:?}");
}

#[test]
fn no_locking_in_thin_clamped_caps() {
    // the same λ = 4 cap at R/h = 400 and 1000 (12 cubic elements) against the exact
    // shallow-shell limit load: locking would stiffen the thinner one; both are within 0.3 %
    let exact = cap_limit_load(4.0, &CapOptions::new(CapEdge::Clamped))
        .unwrap()
        .q_limit;
    for rh in [400.0, 1000.0] {
        let mut p = Params::with_lambda(4.0);
        p.radius = rh;
        p.alpha_deg = (4.0 / ((12.0f64 * (1.0 - 0.09)).powf(0.25) * rh.sqrt())).to_degrees();
        p.max_w_over_h = 1.6;
        let r = cap::run::<f64>(&p, 12, GAUSS, Method::ArcLength).unwrap();
        let q = r.limits[0].2;
        assert!(
            (q - exact).abs() < 3e-3 * exact,
            "R/h = {rh}: {q} vs {exact}"
        );
    }
}

#[test]
fn gauss_rule_4x3_is_converged() {
    // PMMA upper limit: 4×3 against 6×6 to 1e-6; 4×2 (too few through the thickness) is 2e-4 off
    let p = Params {
        max_w_over_h: 1.2,
        ..Params::pmma()
    };
    let q = |g| cap::run::<f64>(&p, 6, g, Method::ArcLength).unwrap().limits[0].2;
    let (a, b, c) = (q((4, 2)), q((4, 3)), q((6, 6)));
    assert!((b - c).abs() < 1e-6 * c, "{b} {c}");
    assert!((a - c).abs() > 1e-5 * c);
}

#[test]
fn shallow_cap_hinged_snaps_clamped_does_not() {
    // λ = 3.16: below the clamped threshold 3.33, above the hinged one 2.14
    let clamped =
        cap::run::<f64>(&Params::shallow(Edge::Clamped), 5, GAUSS, Method::ArcLength).unwrap();
    assert!(clamped.limits.is_empty());
    let hinged =
        cap::run::<f64>(&Params::shallow(Edge::Hinged), 20, GAUSS, Method::ArcLength).unwrap();
    let exact = cap_limit_load(
        Params::shallow(Edge::Hinged).lambda(),
        &CapOptions {
            edge: CapEdge::Hinged,
            nu: 1.0 / 3.0,
            modes: 40,
        },
    )
    .unwrap()
    .q_limit;
    let (kind, _, q) = hinged.limits[0];
    assert_eq!(kind, CriticalKind::LimitMaximum);
    assert!((q - exact).abs() < 1e-3 * exact, "{q} vs {exact}");
    // stability from the inertia: stable (no negative pivot) up to the maximum, one negative
    // eigenvalue between the maximum and the minimum, stable again after it
    let (_, w_max, _) = hinged.limits[0];
    let (_, w_min, _) = hinged.limits[1];
    for (&(w, _), neg) in hinged.points.iter().zip(&hinged.negative_eigenvalues) {
        let expect = if w < w_max - 0.02 || w > w_min + 0.02 {
            0
        } else if w > w_max + 0.02 && w < w_min - 0.02 {
            1
        } else {
            continue;
        };
        assert_eq!(*neg, Some(expect), "at w/h = {w}");
    }
    // and 5 elements, as in the paper, are within 0.1 % too
    let q5 = cap::run::<f64>(&Params::shallow(Edge::Hinged), 5, GAUSS, Method::ArcLength)
        .unwrap()
        .limits[0]
        .2;
    assert!((q5 - exact).abs() < 1e-3 * exact);
}

#[test]
fn pmma_cap_in_f32_matches_f64() {
    // the thick PMMA cap, both precisions
    let p = Params {
        max_w_over_h: 1.2,
        ..Params::pmma()
    };
    let a = cap::run::<f64>(&p, 6, GAUSS, Method::ArcLength)
        .unwrap()
        .limits[0]
        .2;
    let b = cap::run::<f32>(&p, 6, GAUSS, Method::ArcLength)
        .unwrap()
        .limits[0]
        .2;
    // the README's claim: f32 and f64 agree to 1e-4 (measured 4.8e-7: the displacement-form
    // kernel loses no digits to |X| ≫ |u|)
    assert!((a - b).abs() < 1e-4 * a, "{a} {b}");
}

#[test]
fn clamped_limit_loads_match_the_exact_shallow_shell_solution() {
    // λ = 3.5 … 8: within 0.5 % (shallow-shell theory neglects O(α²) terms)
    for lam in dualfem::scenes::cap::lambdas() {
        let exact = cap_limit_load(lam, &CapOptions::new(CapEdge::Clamped))
            .unwrap()
            .q_limit;
        let mut p = Params::with_lambda(lam);
        p.max_w_over_h = 1.6;
        let r = cap::run::<f64>(&p, 12, GAUSS, Method::ArcLength).unwrap();
        let q = r.limits[0].2;
        assert!(
            (q - exact).abs() < 5e-3 * exact,
            "λ = {lam}: {q} vs {exact}"
        );
    }
}

/// Independent reference for the PMMA window (Larsen & Popov example 2): the finite-rotation
/// axisymmetric shell equations of `dualfem::exact::reissner_cap` (shooting in the meridian arc
/// length, continuation in the apex deflection; no finite element), degenerate ("solid-shell")
/// continuum — the same kinematic and material hypotheses as the cubic element, integrated
/// exactly through the thickness — at N = 400 RK4 steps and 8 Gauss points through the
/// thickness. Recomputed, with its convergence, by
/// `cargo test --release --test shell pmma_reference_converged -- --ignored`.
const PMMA_UPPER_REF: f64 = 1923.5009;
/// Lower limit (minimum after the snap), psi, and its apex deflection, in (same source).
const PMMA_LOWER_REF: f64 = 1433.5134;
const PMMA_LOWER_W_REF: f64 = 7.105;

fn pmma_reference(steps: usize, n_zeta: usize) -> CapWindow {
    let cap = Params::pmma().spherical_cap();
    let opts = ReissnerOptions {
        model: ShellModel::Degenerate { n_zeta },
        steps,
    };
    ReissnerCap::new(cap, opts)
        .unwrap()
        .window(9.0, 12)
        .unwrap()
}

#[test]
fn pmma_window_against_the_paper() {
    let p = Params::pmma();
    let pcl = p.p_classical();
    // 1. the independent reference, cheap resolution (N = 50, 4 thickness points), must
    //    reproduce the recorded converged values to its own discretisation error
    let cheap = pmma_reference(50, 4);
    let lo = cheap.lower.unwrap();
    eprintln!("cheap reference: {cheap:?}");
    assert!(
        (cheap.upper.p - PMMA_UPPER_REF).abs() < CHEAP_TOL * PMMA_UPPER_REF,
        "{cheap:?}"
    );
    assert!(
        (lo.p - PMMA_LOWER_REF).abs() < CHEAP_TOL * PMMA_LOWER_REF,
        "{cheap:?}"
    );
    assert!((lo.w - PMMA_LOWER_W_REF).abs() < 0.01);
    // 2. the FE (6 cubic elements) against the reference. Both discretise the same continuum
    //    (plane sections, inextensible director, plane-stress St Venant–Kirchhoff, follower
    //    pressure on the mid-surface), so the tolerance is the FE's discretisation error, not a
    //    modelling difference: measured 7e-6 (upper) and 1.2e-4 (lower, 1433.68 psi), allowed
    //    1e-4 and 5e-4; the reference's own error is < 2e-6. (Classical thin-shell theory, the
    //    h/R → 0 limit, is 4.5 % / 7.0 % higher here, h/R = 0.079: an O(h/R) modelling difference,
    //    coefficient ≈ 0.6 / 0.9, halving with h/R; see `thin_shell_difference_shrinks_with_h_over_r`.)
    let r = cap::run::<f64>(&p, 6, GAUSS, Method::ArcLength).unwrap();
    let limit = |kind| r.limits.iter().find(|l| l.0 == kind).unwrap();
    let upper = limit(CriticalKind::LimitMaximum).2 * pcl;
    let (_, w_lower, q_lower) = *limit(CriticalKind::LimitMinimum);
    let lower = q_lower * pcl;
    eprintln!(
        "FE: upper {upper}, lower {lower} at w = {}",
        w_lower * p.thickness
    );
    assert!(
        (upper - PMMA_UPPER_REF).abs() < 1e-4 * PMMA_UPPER_REF,
        "{upper}"
    );
    assert!(
        (lower - PMMA_LOWER_REF).abs() < 5e-4 * PMMA_LOWER_REF,
        "{lower}"
    );
    assert!((w_lower * p.thickness - PMMA_LOWER_W_REF).abs() < 0.01);
    // 3. the paper (Larsen & Popov, Fig. 4): upper critical pressure 1885 psi with 6 elements,
    //    2 % below the converged value
    assert!((upper - 1885.0).abs() < 0.025 * 1885.0, "{upper}");
    // 4. the paper's scheme (one correction per load step Δp = 0.01 p_cl ≈ 35 psi, reversal on
    //    a sign change of det K) reports a "lower critical pressure". A true limit point would be
    //    found within a step or two of Δp (the unbalanced force drifts by less than one
    //    increment per step); the scheme's minimum is instead more than 10 Δp above the
    //    independent lower limit, and within 3 Δp of the paper's own 1780 psi: the paper's lower
    //    critical pressure is this artifact of the scheme, not a limit point of the shell.
    let dp = 0.01 * pcl;
    let rev = cap::run::<f64>(&p, 6, GAUSS, Method::LoadReversal { dq: 0.01 }).unwrap();
    let spurious = rev
        .limits
        .iter()
        .find(|l| l.0 == CriticalKind::LimitMinimum)
        .unwrap()
        .2
        * pcl;
    eprintln!("load reversal: minimum {spurious} psi, Δp = {dp}");
    assert!(spurious - PMMA_LOWER_REF > 10.0 * dp, "{spurious}");
    assert!(spurious < PMMA_UPPER_REF, "{spurious}");
    assert!((spurious - 1780.0).abs() < 3.0 * dp, "{spurious}");
}

/// Relative discretisation error allowed to the cheap reference (N = 50, 4 thickness points)
/// against the converged one: measured 3.9e-7 (upper) and 1.5e-6 (lower) in
/// `pmma_reference_converged` (N = 50/100/200/400: lower 1433.515571 / .513489 / .513368 /
/// .513361 psi; 6 and 8 thickness points agree to 1e-10).
const CHEAP_TOL: f64 = 1e-5;

/// The converged reference and its convergence (N = RK4 steps, n_ζ = thickness Gauss points).
#[test]
#[ignore = "converged reference study (400 RK4 steps, 8 thickness points), tens of seconds in release"]
fn pmma_reference_converged() {
    let mut last = None;
    for (steps, nz) in [(50, 4), (100, 6), (200, 6), (400, 6), (400, 8)] {
        let t = std::time::Instant::now();
        let w = pmma_reference(steps, nz);
        let lo = w.lower.unwrap();
        eprintln!(
            "N = {steps}, n_zeta = {nz}: upper {:.6} psi at w = {:.4}, lower {:.6} psi at w = {:.4} ({:?})",
            w.upper.p, w.upper.w, lo.p, lo.w, t.elapsed()
        );
        last = Some(w);
    }
    let w = last.unwrap();
    assert!((w.upper.p - PMMA_UPPER_REF).abs() < 1e-7 * PMMA_UPPER_REF);
    assert!((w.lower.unwrap().p - PMMA_LOWER_REF).abs() < 1e-7 * PMMA_LOWER_REF);
}

/// The modelling difference between classical thin-shell theory (`ShellModel::Thin`) and the
/// degenerate continuum the element discretises, at fixed λ as h/R decreases (h/R = 0.08 is
/// the PMMA cap), and the FE at the thinnest cap against both.
#[test]
#[ignore = "thin-shell against degenerate-continuum study over three h/R, tens of seconds in release"]
fn thin_shell_difference_shrinks_with_h_over_r() {
    let base = Params::pmma();
    let mut prev: Option<(f64, f64)> = None;
    for scale in [1.0, 0.5, 0.25] {
        let h = base.thickness * scale;
        // λ ∝ α √(R/h) fixed
        let alpha = base.alpha_deg.to_radians() * scale.sqrt();
        let cap = SphericalCap {
            radius: base.radius,
            thickness: h,
            alpha,
            young: base.young,
            nu: base.nu,
            shear_factor: 5.0 / 6.0,
        };
        let run = |model| {
            ReissnerCap::new(cap, ReissnerOptions { model, steps: 200 })
                .unwrap()
                .window(3.6 * h, 12)
                .unwrap()
        };
        let deg = run(ShellModel::Degenerate { n_zeta: 6 });
        let thin = run(ShellModel::Thin);
        let pcl = cap.p_classical();
        let (du, dl) = (
            thin.upper.p / deg.upper.p - 1.0,
            thin.lower.unwrap().p / deg.lower.unwrap().p - 1.0,
        );
        eprintln!(
            "h/R = {:.4}: degenerate q = {:.6} / {:.6}, thin q = {:.6} / {:.6}, thin/deg − 1 = {du:.3e} / {dl:.3e}",
            h / cap.radius,
            deg.upper.p / pcl,
            deg.lower.unwrap().p / pcl,
            thin.upper.p / pcl,
            thin.lower.unwrap().p / pcl
        );
        // O(h/R): halving h/R halves the difference (measured ratios 0.47–0.53)
        if let Some((pu, pl)) = prev {
            for ratio in [du / pu, dl / pl] {
                assert!((0.4..0.6).contains(&ratio), "{ratio}");
            }
        }
        prev = Some((du, dl));
        if scale == 0.25 {
            let p = Params {
                thickness: h,
                alpha_deg: alpha.to_degrees(),
                ..Params::pmma()
            };
            let r = cap::run::<f64>(&p, 12, GAUSS, Method::ArcLength).unwrap();
            let fe: Vec<f64> = r.limits.iter().map(|l| l.2).collect();
            eprintln!("FE 12 el: q = {fe:?}");
            // the FE follows the degenerate continuum, not the thin shell, at this h/R too
            assert!((fe[0] * pcl / deg.upper.p - 1.0).abs() < 1e-4);
            assert!((fe[1] * pcl / deg.lower.unwrap().p - 1.0).abs() < 1e-4);
        }
    }
}

#[test]
fn follower_and_dead_pressure_differ_and_the_follower_system_is_symmetric() {
    let mut p = Params {
        max_w_over_h: 1.2,
        ..Params::pmma()
    };
    let follower = cap::run::<f64>(&p, 6, GAUSS, Method::ArcLength)
        .unwrap()
        .limits[0]
        .2;
    p.pressure = PressureKind::Dead;
    let dead = cap::run::<f64>(&p, 6, GAUSS, Method::ArcLength)
        .unwrap()
        .limits[0]
        .2;
    assert!(
        (follower - dead).abs() > 1e-3 * follower,
        "{follower} {dead}"
    );
    // assembled follower tangent of a clamped cap: symmetric (pressure × volume is a potential)
    let cap =
        ShellMeridian::<f64>::spherical(31.57, 2.5, 36f64.to_radians(), 6, 1.0, GAUSS).unwrap();
    let problem = clamped_cap(&cap, LinearElastic::new(4.5e5, 0.35).unwrap(), 1000.0);
    let u: Vec<f64> = (0..problem.n())
        .map(|i| 0.05 * (i as f64 * 0.37).sin())
        .collect();
    let ev = problem.evaluate(&u, 1.0).unwrap();
    assert!(dualfem::solve::asymmetry(&ev.tangent) < 1e-11);
}

#[test]
fn bad_shell_input_is_a_typed_error() {
    assert!(LinearElastic::new(-1.0, 0.3).is_err());
    assert!(LinearElastic::new(1e6, 0.5).is_err());
    // a zero-thickness element has a singular reference Jacobian
    let nodes = std::array::from_fn(|i| ShellNode {
        r: 1.0 + i as f64,
        z: 0.0,
        theta: std::f64::consts::FRAC_PI_2,
        h: 0.0,
    });
    assert!(Shell4::new(nodes, 4, 3).is_err());
}

#[test]
fn general_meridian_open_cylinder_under_internal_pressure() {
    // a shell of revolution from explicit meridian nodes: an open cylinder R = 100, h = 0.1,
    // L = 20√(Rh), supported (u = w = 0, hinged) at z = L only, free at z = 0. Far from the
    // support the membrane solution δ = pR²/(Eh) holds (no axial stress); checked at the free end.
    let (r, h, e, p) = (100.0f64, 0.1f64, 1e6, 1e-2);
    let len = 20.0 * (r * h).sqrt();
    let n = 12;
    let nodes: Vec<ShellNode<f64>> = (0..=3 * n)
        .map(|k| ShellNode {
            r,
            z: len * k as f64 / (3 * n) as f64,
            theta: std::f64::consts::PI,
            h,
        })
        .collect();
    let tube = ShellMeridian::from_nodes(&nodes, GAUSS).unwrap();
    // the meridian runs +z, so its normal (−z′, r′) points inward (θ = π): internal pressure is
    // negative here
    let problem = Model::builder(&tube.mesh)
        .shell(
            "tube",
            "all",
            LinearElastic::new(e, 0.3).unwrap(),
            &tube.section,
        )
        .fix("end", &[Dof::R, Dof::Z])
        .follower_pressure("all", -p)
        .build()
        .unwrap();
    let path = load_control(&problem, &[1.0], &NewtonOptions::for_precision::<f64>()).unwrap();
    let delta = problem
        .displacement("start", &path.steps[0].u, 1.0)
        .unwrap()[0][0];
    let exact = p * r * r / (e * h);
    assert!((delta / exact - 1.0).abs() < 2e-3, "{delta} vs {exact}");
}

#[test]
fn graded_meridian_gives_the_same_limit_load() {
    // elements shrinking 3:1 toward the clamped edge: PMMA upper limit unchanged to 1e-4
    let p = Params {
        max_w_over_h: 1.2,
        ..Params::pmma()
    };
    let uniform = cap::run::<f64>(&p, 6, GAUSS, Method::ArcLength)
        .unwrap()
        .limits[0]
        .2;
    let cap = ShellMeridian::<f64>::spherical(
        p.radius,
        p.thickness,
        p.alpha_deg.to_radians(),
        6,
        3.0,
        GAUSS,
    )
    .unwrap();
    let lengths: Vec<f64> = cap
        .elements()
        .unwrap()
        .iter()
        .map(|e| (e.nodes()[3].z - e.nodes()[0].z).hypot(e.nodes()[3].r - e.nodes()[0].r))
        .collect();
    assert!((lengths[0] / lengths[5] - 3.0).abs() < 0.05, "{lengths:?}");
    let problem = clamped_cap(
        &cap,
        LinearElastic::new(p.young, p.nu).unwrap(),
        p.p_classical(),
    );
    let apex = problem.equation(0, Dof::Z).unwrap();
    let stop = |s: &dualfem::solve::Step<f64>| -s.u[apex] > 1.2 * p.thickness;
    let path = dualfem::solve::arc_length(
        &problem,
        &dualfem::solve::ArcLengthOptions::new(0.02, 1e3, &stop),
    )
    .unwrap();
    let graded = path.critical[0].step.lambda;
    assert!(
        (graded - uniform).abs() < 1e-4 * uniform,
        "{graded} vs {uniform}"
    );
}

#[test]
fn thin_shallow_cap_in_f32_matches_f64() {
    // |X|/h = 500: the shell kernel evaluates strains from the displacements (Δg), so no digits
    // are lost to |X| ≫ |u|; the path also passes near q = 0 after the snap (the convergence test
    // then scales with the internal forces)
    let p = Params::shallow(Edge::Hinged);
    let a = cap::run::<f64>(&p, 5, GAUSS, Method::ArcLength).unwrap();
    let b = cap::run::<f32>(&p, 5, GAUSS, Method::ArcLength).unwrap();
    assert_eq!(a.limits.len(), b.limits.len());
    for (la, lb) in a.limits.iter().zip(&b.limits) {
        assert!(
            (la.2 - lb.2).abs() < 1e-4 * la.2.abs().max(0.1),
            "{la:?} {lb:?}"
        );
    }
}

#[test]
fn fe_brackets_the_snap_threshold_lambdas_of_the_shallow_shell_solution() {
    // The FE shell and the spectral shallow-shell solution are independent codes. Below the
    // threshold λ the path stiffens monotonically (no limit point up to w = 3h); above it, the
    // cap snaps. The exact solution's thresholds (clamped 3.3318, hinged 2.1437; see
    // `exact_cap_threshold`) must lie inside the FE's brackets.
    for (edge, below, above) in [(Edge::Clamped, 3.30, 3.36), (Edge::Hinged, 2.11, 2.17)] {
        for (lam, snaps) in [(below, false), (above, true)] {
            let mut p = Params::with_lambda(lam);
            p.edge = edge;
            let r = cap::run::<f64>(&p, 12, GAUSS, Method::ArcLength).unwrap();
            let has_limit = r.limits.iter().any(|l| l.0 == CriticalKind::LimitMaximum);
            eprintln!("{edge:?} λ = {lam}: limits {:?}", r.limits);
            assert_eq!(has_limit, snaps, "{edge:?} λ = {lam}: {:?}", r.limits);
        }
    }
}
