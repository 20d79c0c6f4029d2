//! Two scenes: writes figures/creep_buckling.{png,csv}, figures/creep_dt_convergence.csv and
//! figures/creep_life.{png,csv}, and prints paper vs ours.
//! `cargo run --release --example creep_buckling` (see `dualfem::app::figures::creep`).
use dualfem::app::figures::{print_table, run_scenes};

fn main() {
    let names = ["creep_buckling".to_string(), "creep_life".to_string()];
    let (rows, failed) = run_scenes(std::path::Path::new("figures"), &names);
    print_table(&rows);
    if failed > 0 {
        std::process::exit(1);
    }
}
