//! One scene: writes figures/balloon.png and figures/balloon.csv and prints paper vs ours.
//! `cargo run --release --example balloon` (see `dualfem::app::figures::balloon` for the scene and its source).
fn main() {
    match dualfem::app::figures::balloon(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("balloon: {e}");
            std::process::exit(1);
        }
    }
}
