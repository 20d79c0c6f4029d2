//! One scene: writes figures/disk_inflation.png and figures/disk_inflation.csv and prints paper vs ours.
//! `cargo run --release --example disk_inflation` (see `dualfem::app::figures::disk_inflation` for the scene and its source).
fn main() {
    match dualfem::app::figures::disk_inflation(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("disk_inflation: {e}");
            std::process::exit(1);
        }
    }
}
