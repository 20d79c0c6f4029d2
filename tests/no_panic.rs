//! Random, partly invalid models and loads: every call returns a value or a typed error — never
//! a panic (proptest fails a case that panics), never a NaN in a returned value — and invalid
//! sizes, thicknesses, constants, Gauss rules, indices and non-finite inputs are errors while
//! valid ones are not. About a fifth of the cases are fully valid and reach the solver.
use dualfem::assemble::Assembler;
use dualfem::material::Mooney;
use dualfem::membrane::mesh::TriMesh;
use dualfem::model::Model;
use dualfem::shell::{CapMesh, Edge, LinearElastic};
use dualfem::solve::{load_control, Equilibrium, NewtonOptions, Path};
use proptest::prelude::*;

/// A number that is usually in `lo..hi` and otherwise one of the values a careless caller
/// passes: zero, negative, NaN, ±∞.
fn maybe_bad(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        16 => lo..hi,
        1 => Just(0.0),
        1 => -hi..-lo,
        1 => Just(f64::NAN),
        1 => prop_oneof![Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
    ]
}

/// Positive and finite: what every size, thickness and modulus must be.
fn valid(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// A count of cells or elements: usually 1 … 3, sometimes 0.
fn cells() -> impl Strategy<Value = usize> {
    prop_oneof![6 => 1usize..4, 1 => Just(0usize)]
}

/// Up to a few extra supports: dofs mostly in range, sometimes far out of it; values possibly
/// NaN.
fn supports() -> impl Strategy<Value = Vec<(usize, f64)>> {
    let dof = prop_oneof![8 => 0usize..12, 1 => 0usize..1000];
    proptest::collection::vec((dof, maybe_bad(0.0, 0.05)), 0..3)
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Every Ok value of a path is finite; a failed path keeps finite converged steps.
fn check_path<E: std::error::Error + 'static>(
    res: Result<Path<f64>, dualfem::solve::PathError<f64, E>>,
) -> Result<(), TestCaseError> {
    let steps = match res {
        Ok(path) => path.steps,
        Err(e) => {
            // the error renders (its Display walks every field)
            let _ = e.source.to_string();
            e.converged.steps
        }
    };
    for s in &steps {
        prop_assert!(all_finite(&s.u) && s.lambda.is_finite(), "NaN in a step");
    }
    Ok(())
}

/// Evaluate, then one load-controlled step, on any assembled problem.
fn exercise<S: Equilibrium<f64>>(sys: &S, lambda: f64) -> Result<(), TestCaseError>
where
    S::Error: std::fmt::Display,
{
    let u = vec![0.0; sys.n()];
    if let Ok(ev) = sys.evaluate(&u, lambda) {
        // an Ok evaluation of finite inputs is finite
        prop_assert!(
            all_finite(&ev.residual) && all_finite(&ev.load),
            "NaN residual"
        );
        prop_assert!(all_finite(ev.tangent.val()), "NaN tangent");
    }
    let opts = NewtonOptions {
        max_iterations: 12,
        ..NewtonOptions::for_precision::<f64>()
    };
    check_path(load_control(sys, &[lambda * 0.5, lambda], &opts))
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 128,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// A membrane sheet: random sides, cells, thickness, Mooney constants, supports (indices
    /// possibly out of range, values possibly NaN), pressure and load factor.
    #[test]
    fn membrane_sheet_never_panics(
        side in maybe_bad(0.5, 5.0),
        nx in cells(),
        ny in cells(),
        thickness in maybe_bad(0.01, 0.5),
        c1 in maybe_bad(0.1, 5.0),
        c2 in maybe_bad(0.0, 1.0),
        constraints in supports(),
        pressure in maybe_bad(0.001, 0.1),
        lambda in maybe_bad(0.1, 1.0),
    ) {
        let mesh = TriMesh::<f64>::rectangle(side, side, nx, ny);
        // invalid requests are errors, valid ones are not
        prop_assert_eq!(mesh.is_ok(), valid(side) && nx > 0 && ny > 0);
        let Ok(mesh) = mesh else { return Ok(()) };
        let els = mesh.elements(thickness);
        prop_assert_eq!(els.is_ok(), valid(thickness));
        let Ok((elements, connectivity)) = els else { return Ok(()) };
        let material = Mooney::new(c1, c2);
        prop_assert_eq!(material.is_ok(), valid(c1) && c2.is_finite() && c2 >= 0.0);
        let Ok(material) = material else { return Ok(()) };
        let ndof = mesh.x_ref().len();
        let inputs_ok = pressure.is_finite()
            && constraints.iter().all(|&(d, v)| d < ndof && v.is_finite());
        // the three dofs of node 0 always held, so that a valid model has no rigid translation
        let mut all = vec![(0, 0.0), (1, 0.0), (2, 0.0)];
        all.extend(constraints);
        let model = Model {
            x_ref: mesh.x_ref(),
            elements,
            connectivity,
            material,
            pressure,
            constraints: all,
        };
        let asm = Assembler::new(&model);
        // a conflicting pair of random supports may also be refused
        prop_assert!(inputs_ok || asm.is_err());
        let Ok(asm) = asm else { return Ok(()) };
        exercise(&asm, lambda)?;
    }

    /// A clamped shell cap: random thickness, element count, Gauss rule, elastic constants,
    /// pressure and load factor.
    #[test]
    fn shell_cap_never_panics(
        h in maybe_bad(0.5, 3.0),
        n in cells(),
        n_xi in prop_oneof![6 => 1usize..7, 1 => 0usize..36],
        n_eta in prop_oneof![6 => 1usize..7, 1 => 0usize..36],
        young in maybe_bad(1e4, 1e6),
        nu in maybe_bad(-0.5, 0.49),
        extra in supports(),
        pressure in maybe_bad(0.1, 10.0),
        lambda in maybe_bad(0.1, 1.0),
    ) {
        let mesh = CapMesh::<f64>::spherical(31.57, h, 0.6, n, 1.0, Edge::Clamped, n_xi, n_eta);
        let rule = |k: usize| (1..=dualfem::shell::element::MAX_GAUSS_POINTS).contains(&k);
        prop_assert_eq!(mesh.is_ok(), valid(h) && n > 0 && rule(n_xi) && rule(n_eta));
        let Ok(mesh) = mesh else { return Ok(()) };
        let material = LinearElastic::new(young, nu);
        prop_assert_eq!(material.is_ok(), valid(young) && nu > -1.0 && nu < 0.5);
        let Ok(material) = material else { return Ok(()) };
        let mut constraints = mesh.constraints.clone();
        constraints.extend(extra);
        let model = Model {
            x_ref: mesh.x_ref.clone(),
            elements: mesh.elements,
            connectivity: mesh.connectivity,
            material,
            pressure: -pressure,
            constraints,
        };
        let Ok(asm) = Assembler::new(&model) else { return Ok(()) };
        exercise(&asm, lambda)?;
    }
}
