//! One scene: writes figures/aluminium_membrane.{png,csv} and figures/aluminium_first_yield.csv
//! and prints the comparison. `cargo run --release --example aluminium_membrane`
//! (see `dualfem::app::figures::aluminium_membrane` for the scene and its source).
fn main() {
    match dualfem::app::figures::aluminium_membrane(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("aluminium_membrane: {e}");
            std::process::exit(1);
        }
    }
}
