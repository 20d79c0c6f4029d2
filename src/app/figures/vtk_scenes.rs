//! VTK output of the 3-D membrane scenes (`figures/vtk/*.vtu`), for ParaView: the scenes'
//! own problems (the disk's sector supports, the sheet's grips), solved by load control, their
//! fields by set.
use super::FigureError;
use crate::material::Mooney;
use crate::mesh::Mesh;
use crate::model::fields::membrane_fields_on;
use crate::model::Problem;
use crate::report::vtk::write_vtu;
use crate::scenes::{disk, sheet, SceneError};
use crate::solve::{load_control, NewtonOptions};
use std::path::Path;

/// Positions of every node after load control to λ = `lambda` in `steps` equal steps.
fn loaded(problem: &Problem<f64>, lambda: f64, steps: usize) -> Result<Vec<f64>, SceneError> {
    let loads: Vec<f64> = (1..=steps)
        .map(|k| lambda * k as f64 / steps as f64)
        .collect();
    let path = load_control(problem, &loads, &NewtonOptions::for_precision::<f64>())?;
    let last = path
        .steps
        .last()
        .ok_or(SceneError::Path("no load step".into()))?;
    Ok(problem.positions(&last.u, last.lambda))
}

/// `dir/vtk/<scene>.vtu` for the 3-D membrane scenes: the two inflated disks of §6.4–6.5 (a
/// quarter of 8 rings, at the profile pressures of the scenes, 0.097 and 0.0061 kg/cm², in ten
/// load steps) and the sheet of §6.3 pulled to twice its length (a quarter, 8 × 8 cells).
pub fn vtk_scenes(dir: &Path) -> Result<(), FigureError> {
    let dir = dir.join("vtk");
    for (name, p) in [
        ("disk_inflation", disk::Params::hart_smith_crisp()),
        ("natural_rubber_disk", disk::Params::natural_rubber()),
    ] {
        let mesh = Mesh::<f64>::sector(p.radius, std::f64::consts::FRAC_PI_2, 8, 2)
            .map_err(SceneError::from)?;
        let law = Mooney::new(p.c1, p.c2).map_err(SceneError::from)?;
        let problem = disk::sector_problem(&p, &mesh, 90.0, law)?;
        let x = loaded(
            &problem,
            p.profile_pressure / disk::reference_pressure(&p),
            10,
        )?;
        let vtk = membrane_fields_on(&mesh, "all", &law, p.thickness, &x, &[])?;
        write_vtu(&dir.join(format!("{name}.vtu")), name, &vtk)?;
    }
    let sp = sheet::Params::paper(20.0);
    let mesh = sheet::mesh::<f64>(&sp, 8)?;
    let problem = sheet::problem_on(&sp, &mesh)?;
    let x = loaded(&problem, 1.0, sp.steps)?;
    let law = Mooney::new(sp.c1, sp.c2).map_err(SceneError::from)?;
    let vtk = membrane_fields_on(&mesh, "all", &law, sp.thickness, &x, &[])?;
    Ok(write_vtu(
        &dir.join("sheet_stretch.vtu"),
        "sheet_stretch",
        &vtk,
    )?)
}
