//! One scene: writes figures/natural_rubber_disk.png and figures/natural_rubber_disk.csv and prints paper vs ours.
//! `cargo run --release --example natural_rubber_disk` (see `dualfem::app::figures::natural_rubber_disk` for the scene and its source).
fn main() {
    match dualfem::app::figures::natural_rubber_disk(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("natural_rubber_disk: {e}");
            std::process::exit(1);
        }
    }
}
