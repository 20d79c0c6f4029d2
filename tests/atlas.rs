//! The stability atlas's qualitative findings, pinned (outcomes and rates, not timings).
use dualfem::scenes::atlas::{cells, AtlasCell, Outcome};

fn cell<'a>(cells: &'a [AtlasCell], method: &str) -> &'a AtlasCell {
    cells
        .iter()
        .find(|c| c.method == method)
        .unwrap_or_else(|| panic!("no cell {method}"))
}

#[test]
fn balloon_load_control_fails_past_the_pressure_maximum_arc_length_passes() {
    let c = cells::balloon_paths().unwrap();
    let lc = cell(&c, "load control");
    assert!(
        matches!(
            lc.outcome,
            Outcome::WrongBranch | Outcome::Stalled | Outcome::Diverged
        ),
        "{lc:?}"
    );
    assert!(!lc.reason.is_empty());
    for m in ["arc length", "displacement control"] {
        let a = cell(&c, m);
        assert_eq!(a.outcome, Outcome::Converged, "{a:?}");
        // the closed-form pressure maximum, to the 32-frustum discretisation error
        assert!(a.error.unwrap() < 2e-3, "{a:?}");
    }
}

#[test]
fn hinged_cap_and_pmma_window_load_control_stops_at_the_snap_arc_length_passes() {
    for c in [
        cells::hinged_cap_paths().unwrap(),
        cells::pmma_paths().unwrap(),
    ] {
        let lc = cell(&c, "load control");
        assert_ne!(lc.outcome, Outcome::Converged, "{lc:?}");
        let al = cell(&c, "arc length");
        assert_eq!(al.outcome, Outcome::Converged, "{al:?}");
        let dc = cell(&c, "displacement control");
        assert_ne!(dc.outcome, Outcome::Stalled, "{dc:?}");
    }
}

#[test]
fn flat_disk_needs_the_damped_start() {
    let c = cells::flat_start(25).unwrap();
    let plain = cell(&c, "plain Newton");
    assert!(
        matches!(plain.outcome, Outcome::Singular | Outcome::Stalled),
        "{plain:?}"
    );
    assert_eq!(cell(&c, "damped start").outcome, Outcome::Converged);
}

#[test]
fn dead_load_tangent_loses_quadratic_convergence_symmetrised_keeps_it_on_closed_boundaries() {
    let c = cells::pressure_tangents().unwrap();
    for scene in ["disk (pressure tangent)", "balloon (pressure tangent)"] {
        let of = |m: &str| {
            c.iter()
                .find(|x| x.scene == scene && x.method == m)
                .unwrap()
        };
        let exact = of("exact pressure tangent");
        assert_eq!(exact.outcome, Outcome::Converged);
        assert!(exact.reason.starts_with("quadratic"), "{exact:?}");
        // the assembled follower stiffness of a pressure on a surface with a fixed (or
        // symmetry-plane) boundary is symmetric: symmetrising changes nothing here
        let sym = of("symmetrised pressure tangent");
        assert!(sym.reason.starts_with("quadratic"), "{sym:?}");
        assert_eq!(sym.iterations, exact.iterations);
        let none = of("no pressure tangent");
        assert!(
            none.outcome != Outcome::Converged || none.reason.starts_with("linear"),
            "{none:?}"
        );
        assert!(none.iterations > 2 * exact.iterations, "{none:?}");
    }
}

#[test]
fn symmetrised_pressure_tangent_fails_on_a_tube_whose_loaded_end_is_free() {
    let c = cells::pressure_tangents().unwrap();
    let of = |m: &str| {
        c.iter()
            .find(|x| x.scene == "open tube (pressure tangent)" && x.method == m)
            .unwrap()
    };
    let exact = of("exact pressure tangent");
    assert_eq!(exact.outcome, Outcome::Converged);
    assert!(exact.reason.starts_with("quadratic"), "{exact:?}");
    // the symmetric part of the exact tangent is indefinite here (next test): Newton with it
    // never converges, while even the dead-load tangent does, slowly
    let sym = of("symmetrised pressure tangent");
    assert_eq!(sym.outcome, Outcome::Stalled, "{sym:?}");
    let none = of("no pressure tangent");
    assert_eq!(none.outcome, Outcome::Converged, "{none:?}");
    assert!(!none.reason.starts_with("quadratic"), "{none:?}");
    assert!(none.iterations > 2 * exact.iterations, "{none:?}");
}

/// The open tube's tangent at λ = 0.3 from the converged λ = 0.2 state: its only asymmetry is
/// the pressure's boundary term at the free end, K(r, z) − K(z, r) = ±2π p r (closed form, the
/// load on the ring's own motion), and while the exact tangent is stable (every eigenvalue has
/// a positive real part), its symmetric part — what a symmetrising code factors — is not.
#[test]
fn open_tube_asymmetry_is_the_free_end_term_and_its_symmetric_part_is_indefinite() {
    use dualfem::assemble::Assembler;
    use dualfem::scenes::atlas::models::{balloon_reference_pressure, open_tube_model};
    use dualfem::solve::{load_control, Equilibrium, NewtonOptions};
    let pb = dualfem::scenes::balloon::Params::standard();
    let m = open_tube_model::<f64>(&pb, 32).unwrap();
    let asm = Assembler::new(&m).unwrap();
    let steps: Vec<f64> = (1..=10).map(|k| 0.02 * k as f64).collect();
    let path = load_control(&asm, &steps, &NewtonOptions::for_precision::<f64>()).unwrap();
    let u = &path.steps.last().unwrap().u;
    let lambda = 0.3;
    let k = asm.evaluate(u, lambda).unwrap().tangent.to_dense();
    let n = k.nrows();
    let k = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| k[(i, j)]);
    let (er, ez) = (asm.dofs.equation[0].unwrap(), asm.dofs.equation[1].unwrap());
    let r_end = pb.radius + u[er];
    let boundary = 2.0 * std::f64::consts::PI * lambda * balloon_reference_pressure(&pb) * r_end;
    let skew = k[(er, ez)] - k[(ez, er)];
    assert!(
        (skew.abs() - boundary).abs() < 1e-9 * boundary,
        "{skew} against 2πpr = {boundary}"
    );
    for i in 0..n {
        for j in 0..n {
            if (i, j) != (er, ez) && (i, j) != (ez, er) {
                let a = (k[(i, j)] - k[(j, i)]).abs();
                assert!(a < 1e-9 * boundary, "({i}, {j}): {a}");
            }
        }
    }
    let lowest_real = k
        .complex_eigenvalues()
        .iter()
        .map(|c| c.re)
        .fold(f64::INFINITY, f64::min);
    let sym = (&k + k.transpose()) * 0.5;
    let lowest_sym = sym.symmetric_eigenvalues().min();
    assert!(lowest_real > 0.05, "exact tangent: {lowest_real}");
    assert!(lowest_sym < -0.01, "symmetric part: {lowest_sym}");
}

#[test]
fn f32_agrees_with_f64_on_the_thin_flat_membrane() {
    let c = cells::precision().unwrap();
    // the axisymmetric model and the 512-triangle quarter disk, both converged in f32
    let f32_cells: Vec<_> = c.iter().filter(|x| x.method.starts_with("f32 ")).collect();
    assert_eq!(f32_cells.len(), 2, "{c:?}");
    assert!(
        f32_cells.iter().any(|x| x.method == "f32 sector90-512"),
        "{c:?}"
    );
    for x in f32_cells {
        assert_eq!(x.outcome, Outcome::Converged, "{x:?}");
        // pressure at pole stretch 3 of the natural-rubber disk, f32 against f64. At that state
        // (λ ≈ 1.5) the f32 residual of the converged f64 solution is 2.5e-6 against |λq| = 1.1
        // (≈ 19 ε_f32): f32's floor. The pressure of a located stretch carries that relative
        // error times a condition of order one (p against λ_pole is smooth and monotonic there):
        // 1e-5 is 4× the floor; measured 4.6e-8 (axisym-50) and 5.9e-7 (sector90-512, 5 ε).
        assert!(x.error.unwrap() < 1e-5, "{x:?}");
    }
}

#[test]
fn f32_triangle_disks_are_supported_as_in_f64() {
    // node coordinates in f32 are off by ~ε·a from the rim and the symmetry planes: the support
    // classification must see them there, or the f32 model is another problem (a free rim:
    // 227 unknowns instead of 176 on the quarter disk), which stalled on its flat start
    use dualfem::scenes::disk::{run, Discretization, Params};
    let p = Params::natural_rubber();
    for d in [
        Discretization::Sector {
            degrees: 90.0,
            rings: 8,
            m: 2,
        },
        Discretization::Spokes { rings: 4 },
    ] {
        let (a, b) = (run::<f32>(&p, d).unwrap(), run::<f64>(&p, d).unwrap());
        assert_eq!(a.unknowns, b.unknowns, "{d:?}");
        let (pa, pb) = (
            a.pressure_at_compare.unwrap(),
            b.pressure_at_compare.unwrap(),
        );
        assert!(((pa - pb) / pb).abs() < 1e-5, "{d:?}: {pa} against {pb}");
    }
}

#[test]
fn reduced_gauss_rules_fail_on_the_thin_cap_full_and_three_point_rules_converge() {
    let c = cells::reduced_gauss().unwrap();
    for m in ["Gauss 4×3", "Gauss 3×3"] {
        assert_eq!(cell(&c, m).outcome, Outcome::Converged, "{:?}", cell(&c, m));
    }
    // two or one points along the meridian: spurious zero-energy modes in the unloaded tangent
    // (one per element with two points, 19 of 44 with one)
    for (m, modes) in [("Gauss 2×3", 5), ("Gauss 1×3", 19)] {
        let x = cell(&c, m);
        assert_eq!(x.outcome, Outcome::Singular, "{x:?}");
        assert!(x.reason.contains(&format!("{modes} eigenvalues")), "{x:?}");
    }
    // one point through the thickness: no bending stiffness, no zero mode, but Newton stalls at
    // the first step; the outcome comes from the solver's typed error
    let x = cell(&c, "Gauss 4×1");
    assert_eq!(x.outcome, Outcome::Stalled, "{x:?}");
    assert!(x.iterations >= 1, "{x:?}");
    assert!(x.reason.contains("after 0 converged steps"), "{x:?}");
}

#[test]
fn one_correction_creep_schemes_are_less_accurate_than_newton() {
    let c = cells::creep_schemes().unwrap();
    for scene in ["PMMA creep 1320 psi", "PMMA creep 1510 psi"] {
        let at = |m: &str| {
            c.iter()
                .find(|x| x.scene == scene && x.method == m)
                .unwrap_or_else(|| panic!("{scene} {m}"))
        };
        assert_eq!(at("newton").outcome, Outcome::Converged);
        for m in ["paper", "paper-fix"] {
            let x = at(m);
            assert!(
                x.outcome != Outcome::Converged || x.error.unwrap_or(1.0) > 0.01,
                "{x:?}"
            );
        }
    }
    // at 80 % our reading of the paper's fix oscillates under constant load
    let fix = c
        .iter()
        .find(|x| x.scene == "PMMA creep 1510 psi" && x.method == "paper-fix")
        .unwrap();
    assert_eq!(fix.outcome, Outcome::Oscillating, "{fix:?}");
}

#[test]
fn tangent_routes_agree_on_the_balloon() {
    let s = dualfem::scenes::work_precision::balloon().unwrap();
    let at16: Vec<f64> = s
        .rows
        .iter()
        .filter(|r| r.model == "axisym-16" && r.precision == "f64")
        .map(|r| r.error)
        .collect();
    // production AD, element-level AD, hand-derived and FD Jacobian: the same discrete answer
    assert_eq!(at16.len(), 4);
    for e in &at16 {
        assert!((e - at16[0]).abs() < 1e-9, "{at16:?}");
    }
}
