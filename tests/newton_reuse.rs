//! Newton that keeps its factor while it contracts ([`Method::ReuseFactor`], issue 19 item 4)
//! against full Newton from the unstressed start: the same converged state to within the
//! tolerance, with fewer factorisations, on the issue-9 membrane (symmetric tangent, L D Lᵀ) and
//! on a membrane pressurised over a central patch only (the follower load's stiffness is
//! non-symmetric at the patch's free boundary: LU); a threshold no step meets refactors every
//! iteration and still converges; Newton–Krylov preconditioned by an earlier factor takes full
//! Newton's steps.
use dualfem::material::Mooney;
use dualfem::mesh::{CellKind, Mesh};
use dualfem::model::{Dof, Model, Problem};
use dualfem::scenes::scale::{self, Params};
use dualfem::solve::linear::LinearSolver;
use dualfem::solve::{newton, Equilibrium, Method, NewtonOptions, NewtonReport};

fn solve(problem: &Problem<f64>, method: Method) -> NewtonReport<f64> {
    let opts = NewtonOptions {
        method,
        ..NewtonOptions::for_precision::<f64>()
    };
    let mut lin = LinearSolver::new();
    newton(problem, &mut lin, vec![0.0; problem.n()], 1.0, &opts).unwrap()
}

/// max|u − v| / max|v|.
fn difference(u: &[f64], v: &[f64]) -> f64 {
    let d = u
        .iter()
        .zip(v)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    d / v.iter().fold(0.0f64, |m, b| m.max(b.abs()))
}

/// |R| at the converged state relative to |q| (λ = 1): the quantity the tolerance bounds.
fn relative_residual(rep: &NewtonReport<f64>) -> f64 {
    let r = rep
        .evaluation
        .residual
        .iter()
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt();
    let q = rep
        .evaluation
        .load
        .iter()
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt();
    r / q
}

/// Both reports converged to the tolerance 1e-9 on |q| at nearly the same state: the states
/// differ by at most 1e-7 of max|u| (the tolerance 1e-9 on |R| allows |K⁻¹||R|, a hundred times
/// it at most on these small membranes), full Newton factored at least once per iteration and
/// the reused-factor run fewer times than full Newton and than its own iterations.
fn same_solution(full: &NewtonReport<f64>, reuse: &NewtonReport<f64>) {
    assert!(
        relative_residual(full) <= 1e-9,
        "{}",
        relative_residual(full)
    );
    assert!(
        relative_residual(reuse) <= 1e-9,
        "{}",
        relative_residual(reuse)
    );
    let d = difference(&reuse.u, &full.u);
    assert!(d <= 1e-7, "states differ by {d:e} of max|u|");
    assert!(full.factorizations >= full.iterations);
    assert!(
        reuse.factorizations < full.factorizations && reuse.factorizations < reuse.iterations,
        "full {} / {}, reuse {} / {}",
        full.factorizations,
        full.iterations,
        reuse.factorizations,
        reuse.iterations
    );
}

#[test]
fn reuse_converges_to_full_newtons_state_with_fewer_factorisations() {
    // 30 × 30 cells, 2523 unknowns, symmetric tangent
    let (_, problem) = scale::build::<f64>(&Params::issue9(), 30).unwrap();
    let full = solve(&problem, Method::Full);
    let reuse = solve(&problem, Method::reuse());
    assert!(full.evaluation.is_symmetric());
    same_solution(&full, &reuse);
}

/// The issue-9 membrane, 16 × 16 cells, with the follower pressure on the triangles of the
/// central half square only: the patch's boundary nodes are free, so the assembled load
/// stiffness is not symmetric.
fn patch_membrane() -> Problem<f64> {
    let p = Params::issue9();
    let cells = 16;
    let mut mesh = Mesh::<f64>::rectangle(p.side, p.side, cells, cells).unwrap();
    mesh.select_boundary_edges("edge", |_| true).unwrap();
    let (c, e) = (p.side / 2.0, p.prestretch);
    let patch: Vec<usize> = mesh
        .triangles
        .iter()
        .enumerate()
        .filter(|(_, t)| {
            let centroid = t.iter().fold([0.0; 2], |s, &n| {
                [s[0] + mesh.nodes[n].x / 3.0, s[1] + mesh.nodes[n].y / 3.0]
            });
            centroid.iter().all(|x| (x - c).abs() < p.side / 4.0)
        })
        .map(|(i, _)| i)
        .collect();
    mesh.add_cell_set("patch", CellKind::Triangle, patch)
        .unwrap();
    let material = Mooney::new(p.c1, p.c2).unwrap();
    Model::builder(&mesh)
        .membrane("membrane", "all", material, p.thickness)
        .prescribe_with("edge", Dof::X, move |x| e * (x.x - c))
        .prescribe_with("edge", Dof::Y, move |x| e * (x.y - c))
        .fix("edge", &[Dof::Z])
        .follower_pressure("patch", 2.0 * p.pressure)
        .build()
        .unwrap()
}

#[test]
fn reuse_converges_on_a_non_symmetric_tangent() {
    let problem = patch_membrane();
    let full = solve(&problem, Method::Full);
    assert!(!full.evaluation.is_symmetric());
    let reuse = solve(&problem, Method::reuse());
    same_solution(&full, &reuse);
    // GMRES on the non-symmetric tangent, preconditioned by an earlier LU
    let krylov = solve(&problem, Method::Krylov { max_krylov: 20 });
    assert_eq!(krylov.iterations, full.iterations);
    assert!(difference(&krylov.u, &full.u) <= 1e-12);
    assert!(krylov.factorizations < full.factorizations);
}

/// A contraction threshold that no step meets: no factor is ever kept, so every iteration
/// refactors (damped retries may add more), and the solve converges to full Newton's state.
#[test]
fn a_factor_that_stops_contracting_is_replaced() {
    let (_, problem) = scale::build::<f64>(&Params::issue9(), 20).unwrap();
    let full = solve(&problem, Method::Full);
    let never = solve(&problem, Method::ReuseFactor { contraction: 1e-30 });
    assert!(relative_residual(&never) <= 1e-9);
    assert!(difference(&never.u, &full.u) <= 1e-7);
    assert!(never.factorizations >= never.iterations);
    // the default threshold on the same start keeps some factors and replaces others: more
    // than one factorisation, fewer than the iterations
    let reuse = solve(&problem, Method::reuse());
    assert!(reuse.factorizations > 1 && reuse.factorizations < reuse.iterations);
}

/// Newton–Krylov: the steps are full Newton's to GMRES's 1e-10, so the iterations are the same
/// and the states agree to 1e-12 of max|u|; GMRES preconditioned by an earlier factor replaces
/// some factorisations (20 GMRES iterations allowed).
#[test]
fn newton_krylov_takes_full_newtons_steps_with_fewer_factorisations() {
    let (_, problem) = scale::build::<f64>(&Params::issue9(), 30).unwrap();
    let full = solve(&problem, Method::Full);
    let krylov = solve(&problem, Method::Krylov { max_krylov: 20 });
    assert_eq!(krylov.iterations, full.iterations);
    assert!(relative_residual(&krylov) <= 1e-9);
    let d = difference(&krylov.u, &full.u);
    assert!(d <= 1e-12, "states differ by {d:e} of max|u|");
    assert!(krylov.factorizations < full.factorizations);
    // no GMRES iterations allowed: every iteration factors, as full Newton
    let none = solve(&problem, Method::Krylov { max_krylov: 0 });
    assert_eq!(none.factorizations, full.factorizations);
    assert_eq!(none.iterations, full.iterations);
}
