//! Every scene of the two papers, every figure: writes figures/<scene>.{png,csv} and prints the
//! comparison with the papers' numbers.  `cargo run --release --example paper`
use dualfem::figures;
use std::path::Path;

fn main() {
    let dir = Path::new("figures");
    let t = std::time::Instant::now();
    let mut rows = Vec::new();
    type Scene = fn(&Path) -> Result<Vec<figures::Comparison>, figures::FigureError>;
    let scenes: [(&str, Scene); 16] = [
        ("sheet_stretch", figures::sheet_stretch),
        ("disk_inflation", figures::disk_inflation),
        ("natural_rubber_disk", figures::natural_rubber_disk),
        ("balloon", figures::balloon),
        ("shallow_cap", dualfem::figures_shell::shallow_cap),
        ("cap_limit_loads", dualfem::figures_shell::cap_limit_loads),
        ("pmma_cap", dualfem::figures_shell::pmma_cap),
        ("creep_buckling", dualfem::figures_creep::creep_buckling),
        ("creep_life", dualfem::figures_creep::creep_life),
        ("stiffened_panel", dualfem::figures_panel::stiffened_panel),
        (
            "aluminium_membrane",
            dualfem::figures_membrane_materials::aluminium_membrane,
        ),
        (
            "voigt_creep",
            dualfem::figures_membrane_materials::voigt_creep,
        ),
        ("scale", dualfem::figures_scale::paper),
        (
            "prestressed_disk_modes",
            dualfem::figures_modes::prestressed_disk_modes,
        ),
        (
            "inflated_disk_modes",
            dualfem::figures_modes::inflated_disk_modes,
        ),
        ("balloon_modes", dualfem::figures_modes::balloon_modes),
    ];
    let mut failed = false;
    for (name, scene) in scenes {
        match scene(dir) {
            Ok(r) => rows.extend(r),
            Err(e) => {
                eprintln!("{name}: {e}");
                failed = true;
            }
        }
    }
    figures::print_table(&rows);
    println!("all scenes in {:.2} s", t.elapsed().as_secs_f64());
    // the atlas (~4 s) would take the whole past 10 s: it has its own example
    println!("stability atlas and work–precision charts: cargo run --release --example atlas");
    if failed {
        std::process::exit(1);
    }
}
