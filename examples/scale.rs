//! The issue-9 membrane at growing sizes, up to about 1 M free dofs: Newton iterations from the
//! flat start, time to solution, the cost of one iteration at the converged state (evaluate /
//! factor / solve, and the element kernels alone), the solve's linear residual, peak memory;
//! the fill-reducing orderings compared on the sizes up to 120 k dofs; `figures/scale.{csv,png}`
//! (written after each size, then with the orderings at the end).
//!
//! `cargo run --release --example scale [-- --max-dofs N] [--ordering auto|amd|metis|natural]
//! [--subdomains auto|one] [--repeats R] [--vtk] [--cells N]` (`--cells N`: that size alone, no
//! files written; `--subdomains one`: every tangent factored whole, not by the two parts below
//! its top separator from 50 000 dofs)
use dualfem::app::figures::scale::{write_membrane_vtu, write_scale};
use dualfem::report::progress::Progress;
use dualfem::scenes::scale::{compare_orderings, free_dofs, measure, Params};
use dualfem::solve::linear::{Ordering, Subdomains};
use std::path::Path;

fn main() {
    let mut max_dofs = 1_010_000usize;
    let mut ordering = Ordering::Auto;
    let mut subdomains = Subdomains::Auto;
    let mut repeats = 3usize;
    let mut vtk = false;
    let mut only: Option<usize> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_default();
        match a.as_str() {
            "--max-dofs" => max_dofs = value().parse().unwrap_or(max_dofs),
            "--repeats" => repeats = value().parse().unwrap_or(repeats),
            "--ordering" => {
                ordering = match value().as_str() {
                    "natural" => Ordering::Natural,
                    "metis" => Ordering::Metis,
                    "amd" => Ordering::Amd,
                    _ => Ordering::Auto,
                }
            }
            "--subdomains" => {
                subdomains = match value().as_str() {
                    "one" => Subdomains::One,
                    _ => Subdomains::Auto,
                }
            }
            "--vtk" => vtk = true,
            "--cells" => only = value().parse().ok(),
            other => {
                eprintln!("unknown argument {other}");
                std::process::exit(2);
            }
        }
    }
    let p = Params::issue9();
    let sizes: Vec<usize> = match only {
        Some(c) => vec![c],
        None => [20usize, 40, 70, 100, 140, 200, 280, 400, 580]
            .into_iter()
            .filter(|&c| free_dofs(c) <= max_dofs)
            .collect(),
    };
    println!(
        "{:>8} {:>9} {:>10} {:>11} {:>5} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "elements",
        "dofs",
        "nnz",
        "factor_nnz",
        "iters",
        "newton_s",
        "eval_s",
        "resid_s",
        "kernel_s",
        "factor_s",
        "solve_s",
        "iter_s",
        "total_s",
        "lin_res",
        "peak_MB"
    );
    let dir = Path::new("figures");
    let mut bar = Progress::new(sizes.len() as u64, "scale");
    let mut points = Vec::new();
    let mut small = Vec::new();
    for &cells in &sizes {
        let (q, u) = match measure(&p, cells, ordering, subdomains, repeats, &mut |m| {
            bar.message(m)
        }) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("{cells} × {cells} cells: {e}");
                std::process::exit(1);
            }
        };
        bar.suspend(|| {
            println!(
                "{:>8} {:>9} {:>10} {:>11} {:>5} {:>9.3} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.3} {:>9.1e} {:>9.0}",
                q.elements,
                q.dofs,
                q.nnz,
                q.factor_nnz,
                q.iterations,
                q.newton_s,
                q.evaluate_s,
                q.residual_s,
                q.kernels_s,
                q.factor_s,
                q.solve_s,
                q.iteration_s(),
                q.time_to_solution_s(),
                q.linear_residual,
                q.peak_memory_mb
            );
        });
        if vtk && cells == *sizes.last().unwrap_or(&0) {
            if let Err(e) = write_membrane_vtu(&dir.join("vtk").join("scale.vtu"), &p, cells, &u) {
                eprintln!("vtk: {e}");
            }
        }
        if q.dofs <= 120_000 && only.is_none() {
            small.push((cells, u));
        }
        points.push(q);
        if only.is_some() {
            bar.step();
            continue;
        }
        if let Err(e) = write_scale(dir, "scale", &points, &[]) {
            eprintln!("figures/scale: {e}");
            std::process::exit(1);
        }
        bar.step();
    }
    bar.finish();
    println!("\nassembly against kernels (elements per second, both parallel):");
    for q in &points {
        println!(
            "{:>9} dofs: evaluate {:>6.2} M el/s, residual {:>6.2} M el/s, kernels alone {:>6.2} M el/s (evaluate / kernels = {:.2})",
            q.dofs,
            q.elements as f64 / q.evaluate_s / 1e6,
            q.elements as f64 / q.residual_s / 1e6,
            q.elements as f64 / q.kernels_s / 1e6,
            q.evaluate_s / q.kernels_s
        );
    }
    println!("\norderings (symbolic analysis, factor entries, numeric factorisation):");
    let mut orderings = Vec::new();
    for (cells, u) in &small {
        match compare_orderings(&p, *cells, u, 60_000_000) {
            Ok(rows) => {
                for o in rows {
                    println!(
                        "{:>9} dofs {:>8}: analyse {:>7.4} s, L entries {:>11}, factor {}",
                        o.dofs,
                        o.ordering.name(),
                        o.analyse_s,
                        o.factor_nnz,
                        o.factor_s
                            .map_or_else(|| "skipped (too large)".into(), |f| format!("{f:.4} s"))
                    );
                    orderings.push(o);
                }
            }
            Err(e) => eprintln!("orderings at {cells}: {e}"),
        }
    }
    if only.is_none() {
        if let Err(e) = write_scale(dir, "scale", &points, &orderings) {
            eprintln!("figures/scale: {e}");
            std::process::exit(1);
        }
    }
}
