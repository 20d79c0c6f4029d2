//! One scene: writes figures/cap_limit_loads.png and figures/cap_limit_loads.csv and prints paper vs ours.
//! `cargo run --release --example cap_limit_loads` (see `dualfem::app::figures::cap_limit_loads` for the scene and its source).
fn main() {
    match dualfem::app::figures::cap_limit_loads(std::path::Path::new("figures")) {
        Ok(rows) => dualfem::app::figures::print_table(&rows),
        Err(e) => {
            eprintln!("cap_limit_loads: {e}");
            std::process::exit(1);
        }
    }
}
