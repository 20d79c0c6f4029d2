//! One scene: writes figures/prestressed_disk_modes.png and figures/prestressed_disk_modes.csv and prints closed form vs ours.
//! `cargo run --release --example prestressed_disk_modes` (see `dualfem::app::figures::prestressed_disk_modes` for the scene).
fn main() {
    match dualfem::app::figures::prestressed_disk_modes(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("prestressed_disk_modes: {e}");
            std::process::exit(1);
        }
    }
}
