//! One scene: writes figures/balloon_modes.png and figures/balloon_modes.csv and prints closed form vs ours.
//! `cargo run --release --example balloon_modes` (see `dualfem::app::figures::balloon_modes` for the scene).
fn main() {
    match dualfem::app::figures::balloon_modes(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("balloon_modes: {e}");
            std::process::exit(1);
        }
    }
}
