//! One scene: writes figures/stiffened_panel.png and figures/stiffened_panel.csv and prints Kuhn vs ours.
//! `cargo run --release --example stiffened_panel` (see `dualfem::scenes::panel` for the scene and its geometry).
fn main() {
    match dualfem::app::figures::stiffened_panel(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("stiffened_panel: {e}");
            std::process::exit(1);
        }
    }
}
