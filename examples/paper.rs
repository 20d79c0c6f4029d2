//! Every scene of the two papers, every figure: writes figures/<scene>.{png,csv} and prints the
//! comparison with the papers' numbers.  `cargo run --release --example paper [-- <scene>...]`
//! (no names: every scene of `dualfem::app::figures::SCENES`).
use dualfem::app::figures::{print_table, run_scenes};
use std::path::Path;

fn main() {
    let names: Vec<String> = std::env::args().skip(1).collect();
    let t = std::time::Instant::now();
    let (rows, failed) = run_scenes(Path::new("figures"), &names);
    print_table(&rows);
    println!("all scenes in {:.2} s", t.elapsed().as_secs_f64());
    // the atlas (~5 s) would take the whole past 10 s: it has its own example
    println!("stability atlas and work–precision charts: cargo run --release --example atlas");
    if failed > 0 {
        std::process::exit(1);
    }
}
