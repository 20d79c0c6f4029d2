//! Full Newton against Newton that keeps its factor while it contracts (issue 19, item 4), on
//! the issue-9 membrane of `examples/scale` from the unstressed start at full pressure: time to
//! solution of the whole `newton` call (symbolic analysis included, a fresh `LinearSolver` per
//! run), iterations, factorisations, and the largest difference of the converged states. The
//! methods run alternately in one process, `--repeats` times each; the table gives medians and
//! the load average seen before and after each size. Prints only, writes nothing.
//!
//! `cargo run --release --example newton_reuse [-- --cells 70,140,280] [--repeats 3]
//! [--contraction 0.1,0.25,0.5] [--krylov 8] [--verbose]` (`--verbose`: the |R| history of every run)
use dualfem::scenes::scale::{build, Params};
use dualfem::solve::linear::LinearSolver;
use dualfem::solve::{newton, Equilibrium, Method, NewtonOptions};
use std::time::Instant;

fn list<T: std::str::FromStr>(s: &str) -> Vec<T> {
    s.split(',').filter_map(|x| x.trim().parse().ok()).collect()
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".into())
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

struct Run {
    iterations: usize,
    factorizations: usize,
    seconds: f64,
    residual: f64,
    u: Vec<f64>,
}

fn main() {
    let mut cells = vec![70usize, 140, 280];
    let mut repeats = 3usize;
    let mut contractions = vec![Method::REUSE_CONTRACTION, 0.25, 0.5];
    let mut krylov = vec![8usize];
    let mut verbose = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--verbose" {
            verbose = true;
            continue;
        }
        let value = args.next().unwrap_or_default();
        match a.as_str() {
            "--cells" => cells = list(&value),
            "--repeats" => repeats = value.parse().unwrap_or(repeats),
            "--contraction" => contractions = list(&value),
            "--krylov" => krylov = list(&value),
            other => {
                eprintln!("unknown argument {other}");
                std::process::exit(2);
            }
        }
    }
    let mut methods = vec![Method::Full];
    methods.extend(
        contractions
            .iter()
            .map(|&c| Method::ReuseFactor { contraction: c }),
    );
    methods.extend(krylov.iter().map(|&m| Method::Krylov { max_krylov: m }));
    let p = Params::issue9();
    println!(
        "{:>9} {:>22} {:>6} {:>8} {:>10} {:>10} {:>10} {:>11}  load (before / after)",
        "dofs", "method", "iters", "factors", "median_s", "min_s", "max_s", "max|Δu|/|u|"
    );
    for &c in &cells {
        let before = load();
        let (_, problem) = match build::<f64>(&p, c) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("{c} cells: {e}");
                std::process::exit(1);
            }
        };
        let n = problem.n();
        let mut runs: Vec<Vec<Run>> = methods.iter().map(|_| Vec::new()).collect();
        for _ in 0..repeats.max(1) {
            for (m, method) in methods.iter().enumerate() {
                let opts = NewtonOptions {
                    method: *method,
                    ..NewtonOptions::for_precision::<f64>()
                };
                let mut lin = LinearSolver::new();
                let t = Instant::now();
                let rep = match newton(&problem, &mut lin, vec![0.0; n], 1.0, &opts) {
                    Ok(r) => r,
                    Err(e) => {
                        eprintln!("{n} dofs, {method:?}: {e}");
                        std::process::exit(1);
                    }
                };
                let seconds = t.elapsed().as_secs_f64();
                if verbose {
                    let h: Vec<String> = rep.history.iter().map(|r| format!("{r:.1e}")).collect();
                    eprintln!("{n} {method:?}: |R| {}", h.join(" "));
                }
                runs[m].push(Run {
                    iterations: rep.iterations,
                    factorizations: rep.factorizations,
                    seconds,
                    residual: *rep.history.last().unwrap_or(&f64::NAN),
                    u: rep.u,
                });
            }
        }
        let after = load();
        let reference = &runs[0][0].u;
        let umax = reference.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (method, rs) in methods.iter().zip(&runs) {
            let mut t: Vec<f64> = rs.iter().map(|r| r.seconds).collect();
            let du = rs
                .iter()
                .flat_map(|r| r.u.iter().zip(reference).map(|(a, b)| (a - b).abs()))
                .fold(0.0f64, f64::max);
            let name = match method {
                Method::Full => "full".to_string(),
                Method::ReuseFactor { contraction } => format!("reuse ρ={contraction}"),
                Method::Krylov { max_krylov } => format!("krylov m={max_krylov}"),
            };
            let (lo, hi) = (
                t.iter().copied().fold(f64::INFINITY, f64::min),
                t.iter().copied().fold(0.0, f64::max),
            );
            println!(
                "{:>9} {:>22} {:>6} {:>8} {:>10.4} {:>10.4} {:>10.4} {:>11.1e}  {before} / {after}   |R| {:.1e}",
                n,
                name,
                rs[0].iterations,
                rs[0].factorizations,
                median(&mut t),
                lo,
                hi,
                du / umax,
                rs[0].residual
            );
        }
    }
}
