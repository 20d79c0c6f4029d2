//! One scene: writes figures/sheet_stretch.png and figures/sheet_stretch.csv and prints paper vs ours.
//! `cargo run --release --example sheet_stretch` (see `dualfem::app::figures::sheet_stretch` for the scene and its source).
fn main() {
    match dualfem::app::figures::sheet_stretch(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("sheet_stretch: {e}");
            std::process::exit(1);
        }
    }
}
