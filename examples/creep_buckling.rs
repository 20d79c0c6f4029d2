//! Two scenes: writes figures/creep_buckling.{png,csv}, figures/creep_dt_convergence.csv and
//! figures/creep_life.{png,csv}, and prints paper vs ours.
//! `cargo run --release --example creep_buckling` (see `dualfem::figures_creep`).
fn main() {
    let dir = std::path::Path::new("figures");
    let mut rows = Vec::new();
    for (name, scene) in [
        (
            "creep_buckling",
            dualfem::figures_creep::creep_buckling as dualfem::figures::SceneFn,
        ),
        ("creep_life", dualfem::figures_creep::creep_life),
    ] {
        match scene(dir) {
            Ok(r) => rows.extend(r),
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(1);
            }
        }
    }
    dualfem::figures::print_table(&rows);
}
