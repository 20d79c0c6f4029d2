//! One scene: writes figures/shallow_cap.png and figures/shallow_cap.csv and prints paper vs ours.
//! `cargo run --release --example shallow_cap` (see `dualfem::app::figures::shallow_cap` for the scene and its source).
fn main() {
    match dualfem::app::figures::shallow_cap(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("shallow_cap: {e}");
            std::process::exit(1);
        }
    }
}
