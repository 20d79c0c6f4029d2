//! One scene: writes figures/disk_inflation.png and figures/disk_inflation.csv and prints paper vs ours.
//! `cargo run --release --example disk_inflation` (see `dualfem::report::figures::disk_inflation` for the scene and its source).
fn main() {
    match dualfem::report::figures::disk_inflation(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::report::figures::print_table(&rows),
        Err(e) => {
            eprintln!("disk_inflation: {e}");
            std::process::exit(1);
        }
    }
}
