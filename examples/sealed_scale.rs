//! What sealing the gas costs at scale (issue 20): the scale membrane of issue 9 (n × n cells,
//! 3(n − 1)² unknowns; n = 140 is 57 963) solved under its held pressure, then its gas sealed at
//! that state (`Sealed::seal_at`), and one Newton iteration timed both ways at the same state:
//! evaluation (residual, tangent, load), factorisation and solve, alternating held, sealed (the
//! border eliminated by its Schur complement) and sealed factored whole (the default),
//! `repeats` times in one run; prints the medians and their ratios to the held iteration.
//! `cargo run --release --example sealed_scale [-- CELLS REPEATS]`
use dualfem::gas::{Chamber, Isothermal, Sealed};
use dualfem::scenes::scale::{build, Params};
use dualfem::solve::linear::{Bordering, LinearSolver};
use dualfem::solve::{newton, Equilibrium, NewtonOptions};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// (evaluate, factor, solve) seconds of one iteration of `sys` at `u`.
fn iteration<S: Equilibrium<f64>>(sys: &S, lin: &mut LinearSolver, u: &[f64]) -> [f64; 3] {
    let t = Instant::now();
    let ev = sys.evaluate(u, 1.0).expect("evaluates");
    let evaluate = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let f = lin.factor_tangent(&ev).expect("factors");
    let factor = t.elapsed().as_secs_f64();
    let minus_r: Vec<f64> = ev.residual.iter().map(|r| -r).collect();
    let t = Instant::now();
    f.solve(&minus_r).expect("solves");
    [evaluate, factor, t.elapsed().as_secs_f64()]
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let cells = args.first().copied().unwrap_or(140);
    let repeats = args.get(1).copied().unwrap_or(5);
    let p = Params::issue9();
    let (_, held) = build::<f64>(&p, cells).expect("builds");
    let n = held.n();
    let opts = NewtonOptions::for_precision::<f64>();
    let mut lin = LinearSolver::new();
    let t = Instant::now();
    let u = newton(&held, &mut lin, vec![0.0; n], 1.0, &opts)
        .expect("converges")
        .u;
    println!(
        "{cells} x {cells} cells, {n} unknowns: held pressure solved in {:.2} s",
        t.elapsed().as_secs_f64()
    );
    let (_, structure) = build::<f64>(
        &Params {
            pressure: 0.0,
            ..p.clone()
        },
        cells,
    )
    .expect("builds");
    let chamber =
        Chamber::new("gas", "all", Isothermal::new(1.0332).expect("gas"), 1.0).expect("chamber");
    let mut sealed = Sealed::new(structure, vec![chamber]).expect("seals");
    let us = sealed
        .seal_at(&u, 1.0, &[p.pressure])
        .expect("seals at the state");
    let r = sealed.evaluate(&us, 1.0).expect("evaluates").residual;
    let r_max = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!(
        "sealed at p = {} kg/cm2, V = {:.4} cm3: |R|max = {r_max:.2e} (an equilibrium)",
        p.pressure,
        sealed.volume(0, &us, 1.0)
    );
    let mut lin_schur = LinearSolver::new().with_bordering(Bordering::Schur);
    let mut lin_whole = LinearSolver::new().with_bordering(Bordering::Whole);
    // warm up all three (symbolic analysis once per pattern)
    iteration(&held, &mut lin, &u);
    iteration(&sealed, &mut lin_schur, &us);
    iteration(&sealed, &mut lin_whole, &us);
    let mut runs = [Vec::new(), Vec::new(), Vec::new()];
    for _ in 0..repeats {
        runs[0].push(iteration(&held, &mut lin, &u));
        runs[1].push(iteration(&sealed, &mut lin_schur, &us));
        runs[2].push(iteration(&sealed, &mut lin_whole, &us));
    }
    let names = ["evaluate", "factor", "solve"];
    let mut total = [0.0; 3];
    for (k, name) in names.iter().enumerate() {
        let m: Vec<f64> = runs
            .iter()
            .map(|r| median(r.iter().map(|x| x[k]).collect()))
            .collect();
        for (t, v) in total.iter_mut().zip(&m) {
            *t += v;
        }
        println!(
            "{name:>9}: held {:.4} s, sealed Schur {:.4} s (ratio {:.3}), sealed whole {:.4} s (ratio {:.3})",
            m[0],
            m[1],
            m[1] / m[0],
            m[2],
            m[2] / m[0]
        );
    }
    println!(
        "iteration: held {:.4} s, sealed Schur {:.4} s (ratio {:.3}), sealed whole {:.4} s (ratio {:.3}); medians of {repeats}, alternating",
        total[0],
        total[1],
        total[1] / total[0],
        total[2],
        total[2] / total[0]
    );
}
