//! Every scene as a figure: run it, write `figures/<scene>.csv` and `.png`, and return the rows of
//! the paper-comparison table (scene, quantity, paper, ours). One file per paper section or
//! scene; [`SCENES`] lists them in the order `--example paper` runs them.
use crate::report::{Chart, ReportError, Series, Style};
use crate::scenes::SceneError;

pub mod atlas;
pub mod creep;
pub mod disk_transient;
pub mod fabric_tube;
pub mod gas;
pub mod membrane;
pub mod membrane_materials;
pub mod modes;
pub mod panel;
pub mod scale;
pub mod shell;
pub mod shell_modes;
pub mod square_airbag;
pub mod tension_view;
pub mod vtk_scenes;
pub mod wrinkling;

pub use creep::{creep_buckling, creep_life};
pub use disk_transient::disk_transient;
pub use fabric_tube::fabric_tube;
pub use gas::{gas_balloon, sealed_disk_modes, twin_balloons};
pub use membrane::{balloon, disk_inflation, natural_rubber_disk, sheet_stretch};
pub use membrane_materials::{aluminium_membrane, voigt_creep};
pub use modes::{balloon_modes, inflated_disk_modes, prestressed_disk_modes};
pub use panel::{stiffened_panel, stiffened_panel_wrinkling};
pub use shell::{cap_limit_loads, pmma_cap, shallow_cap};
pub use shell_modes::shell_modes;
pub use square_airbag::square_airbag;
pub use wrinkling::annulus_torsion;

/// A failure while producing a figure.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The scene failed.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// Writing the CSV or PNG failed.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// Writing a VTK file failed.
    #[error(transparent)]
    Vtk(#[from] crate::report::vtk::VtkError),
    /// The fields of a model's state could not be formed.
    #[error(transparent)]
    Fields(#[from] crate::membrane::fields::FieldsError),
    /// The fields of a part posed on a mesh could not be formed.
    #[error(transparent)]
    PartFields(#[from] crate::model::fields::PartFieldsError),
}

/// A scene that writes its figures into a directory and returns its comparison rows.
pub type SceneFn = fn(&std::path::Path) -> Result<Vec<Comparison>, FigureError>;

/// Every scene of the two papers (and of the issues that grew from them), by name, in the
/// order `--example paper` runs them.
pub const SCENES: [(&str, SceneFn); 25] = [
    ("sheet_stretch", sheet_stretch),
    ("disk_inflation", disk_inflation),
    ("natural_rubber_disk", natural_rubber_disk),
    ("balloon", balloon),
    ("shallow_cap", shallow_cap),
    ("cap_limit_loads", cap_limit_loads),
    ("pmma_cap", pmma_cap),
    ("shell_modes", shell_modes),
    ("creep_buckling", creep_buckling),
    ("creep_life", creep_life),
    ("stiffened_panel", stiffened_panel),
    ("stiffened_panel_wrinkling", stiffened_panel_wrinkling),
    ("aluminium_membrane", aluminium_membrane),
    ("voigt_creep", voigt_creep),
    ("scale", scale::paper),
    ("prestressed_disk_modes", prestressed_disk_modes),
    ("inflated_disk_modes", inflated_disk_modes),
    ("balloon_modes", balloon_modes),
    ("disk_transient", disk_transient),
    ("gas_balloon", gas_balloon),
    ("sealed_disk_modes", sealed_disk_modes),
    ("twin_balloons", twin_balloons),
    ("annulus_torsion", annulus_torsion),
    ("square_airbag", square_airbag),
    ("fabric_tube", fabric_tube),
];

/// Run the named scenes (all of [`SCENES`] when `names` is empty) into `dir`; failures are
/// printed and counted, the other scenes still run. Returns the comparison rows and the number
/// of failed scenes.
pub fn run_scenes(dir: &std::path::Path, names: &[String]) -> (Vec<Comparison>, usize) {
    use rayon::prelude::*;
    let chosen: Vec<&(&'static str, SceneFn)> = SCENES
        .iter()
        .filter(|(name, _)| names.is_empty() || names.iter().any(|n| n == name))
        .collect();
    let run =
        |entry: &&(&'static str, SceneFn)| -> (&'static str, Result<Vec<Comparison>, FigureError>) {
            let (name, scene) = **entry;
            (name, scene(dir))
        };
    // independent scenes side by side (each writes its own files; results do not depend on
    // it), then the ones that time or measure the whole process alone
    let alone = |name: &str| MEASURES_THE_PROCESS.contains(&name);
    let mut results: Vec<_> = chosen
        .par_iter()
        .filter(|(name, _)| !alone(name))
        .map(run)
        .collect();
    results.extend(chosen.iter().filter(|(name, _)| alone(name)).map(run));
    let mut rows = Vec::new();
    let mut failed = 0;
    // the comparison rows in the order of SCENES
    for (name, _) in &chosen {
        for (_, result) in results.iter_mut().filter(|(n, _)| n == name) {
            match std::mem::replace(result, Ok(Vec::new())) {
                Ok(r) => rows.extend(r),
                Err(e) => {
                    eprintln!("{name}: {e}");
                    failed += 1;
                }
            }
        }
    }
    (rows, failed)
}

/// Scenes that report wall times or the process's peak memory: run one at a time, after the
/// others, so that no other scene shares the machine or the process with them.
const MEASURES_THE_PROCESS: [&str; 2] = ["disk_inflation", "scale"];

/// One line of the comparison table (`Comparison::new(scene, quantity, reference, ours)`).
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Scene name.
    pub scene: &'static str,
    /// What is compared, with units.
    pub quantity: String,
    /// The paper's (or closed form's) value, if it has one.
    pub reference: Option<f64>,
    /// Ours.
    pub ours: f64,
}

impl Comparison {
    /// A row: `reference` is the paper's or the closed form's value where one exists.
    pub fn new(
        scene: &'static str,
        quantity: impl Into<String>,
        reference: Option<f64>,
        ours: f64,
    ) -> Self {
        Self {
            scene,
            quantity: quantity.into(),
            reference,
            ours,
        }
    }
}

/// A labelled series (the figure files' shorthand).
pub(crate) fn series(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Series {
    Series::new(label, points, style)
}

/// A chart with a title, axis labels and series (the figure files' shorthand).
pub(crate) fn chart(title: &str, x: &str, y: &str, series: Vec<Series>) -> Chart {
    Chart::with_series(title, x, y, series)
}

/// Print the comparison table.
pub fn print_table(rows: &[Comparison]) {
    println!(
        "{:<22} {:<58} {:>12} {:>12} {:>9}",
        "scene", "quantity", "reference", "ours", "diff %"
    );
    for r in rows {
        let (refv, diff) = match r.reference {
            Some(v) => (
                format!("{v:.6}"),
                format!("{:+.3}", 100.0 * (r.ours - v) / v),
            ),
            None => ("-".into(), "-".into()),
        };
        println!(
            "{:<22} {:<58} {:>12} {:>12.6} {:>9}",
            r.scene, r.quantity, refv, r.ours, diff
        );
    }
}
