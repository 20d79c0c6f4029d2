//! The stability atlas (scenes × methods, every cell a run, coloured by the detected outcome) and
//! the work–precision charts (error against wall time per scene):
//! `cargo run --release --example atlas` writes figures/stability_atlas.{csv,png},
//! figures/work_precision.csv and figures/work_precision_<scene>.png.
use std::path::Path;

fn main() {
    let dir = Path::new("figures");
    let t = std::time::Instant::now();
    let mut failed = false;
    for (name, f) in [
        (
            "stability_atlas",
            dualfem::app::figures::atlas::stability_atlas as dualfem::app::figures::SceneFn,
        ),
        (
            "work_precision",
            dualfem::app::figures::atlas::work_precision,
        ),
    ] {
        let t0 = std::time::Instant::now();
        match f(dir) {
            Ok(_) => println!("{name}: {:.2} s", t0.elapsed().as_secs_f64()),
            Err(e) => {
                eprintln!("{name}: {e}");
                failed = true;
            }
        }
    }
    println!("atlas in {:.2} s", t.elapsed().as_secs_f64());
    if failed {
        std::process::exit(1);
    }
}
