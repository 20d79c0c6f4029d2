//! One scene: writes figures/voigt_creep.{png,csv}
//! and prints the comparison. `cargo run --release --example voigt_creep`
//! (see `dualfem::app::figures::voigt_creep` for the scene and its source).
fn main() {
    match dualfem::app::figures::voigt_creep(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("voigt_creep: {e}");
            std::process::exit(1);
        }
    }
}
