//! One scene: writes figures/voigt_creep.{png,csv}
//! and prints the comparison. `cargo run --release --example voigt_creep`
//! (see `dualfem::figures_membrane_materials::voigt_creep` for the scene and its source).
fn main() {
    match dualfem::figures_membrane_materials::voigt_creep(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::figures::print_table(&rows),
        Err(e) => {
            eprintln!("voigt_creep: {e}");
            std::process::exit(1);
        }
    }
}
