//! One scene: writes figures/pmma_cap.png and figures/pmma_cap.csv and prints paper vs ours.
//! `cargo run --release --example pmma_cap` (see `dualfem::app::figures::pmma_cap` for the scene and its source).
fn main() {
    match dualfem::app::figures::pmma_cap(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("pmma_cap: {e}");
            std::process::exit(1);
        }
    }
}
