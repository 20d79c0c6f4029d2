//! VTK output of the 3-D membrane scenes (`figures/vtk/*.vtu`), for ParaView.
use super::FigureError;
use crate::assemble::Assembler;
use crate::material::Mooney;
use crate::membrane::fields::membrane_fields;
use crate::membrane::mesh::TriMesh;
use crate::membrane::Tri3;
use crate::report::vtk::write_vtu;
use crate::solve::NewtonOptions;
use std::path::Path;

/// A flat Mooney disk (a 90° sector of `rings` rings, `m` node steps per ring; symmetry planes
/// x = 0 and y = 0, clamped rim) inflated by load control to `pressure`, as the VTK scenes'
/// states: (mesh, model, displacements at λ = 1).
#[allow(clippy::type_complexity)]
fn inflated_quarter_disk(
    p: &crate::scenes::disk::Params,
    rings: usize,
    m: usize,
    pressure: f64,
) -> Result<
    (
        TriMesh<f64>,
        crate::model::Model<f64, Tri3<f64>, Mooney<f64>, 9>,
        Vec<f64>,
    ),
    String,
> {
    let mesh = TriMesh::<f64>::sector(p.radius, std::f64::consts::FRAC_PI_2, rings, m)
        .map_err(|e| e.to_string())?;
    let (elements, connectivity) = mesh
        .elements(p.thickness)
        .map_err(|(e, err)| format!("triangle {e}: {err}"))?;
    let tol = 1e-9 * p.radius;
    let mut constraints = Vec::new();
    for (i, x) in mesh.nodes.iter().enumerate() {
        if x.x.hypot(x.y) >= p.radius - tol {
            constraints.extend([(3 * i, 0.0), (3 * i + 1, 0.0), (3 * i + 2, 0.0)]);
            continue;
        }
        if x.x.abs() <= tol {
            constraints.push((3 * i, 0.0));
        }
        if x.y.abs() <= tol {
            constraints.push((3 * i + 1, 0.0));
        }
    }
    let model = crate::model::Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: Mooney::new(p.c1, p.c2).map_err(|e| e.to_string())?,
        pressure,
        constraints,
    };
    let loads: Vec<f64> = (1..=10).map(|k| k as f64 / 10.0).collect();
    let u = {
        let asm = Assembler::try_new(&model).map_err(|e| e.to_string())?;
        let path = crate::solve::load_control(&asm, &loads, &NewtonOptions::for_precision::<f64>())
            .map_err(|e| e.to_string())?;
        path.steps.last().map(|s| s.u.clone()).unwrap_or_default()
    };
    Ok((mesh, model, u))
}

/// `dir/vtk/<scene>.vtu` for the 3-D membrane scenes: the two inflated disks of §6.4–6.5 (a
/// quarter, at the profile pressures of the scenes, 0.097 and 0.0061 kg/cm²) and the sheet of
/// §6.3 pulled to twice its length (a quarter).
pub fn vtk_scenes(dir: &Path) -> Result<(), FigureError> {
    let fail = |e: String| FigureError::Scene(crate::scenes::SceneError::Path(e));
    let dir = dir.join("vtk");
    for (name, p, rings, m) in [
        (
            "disk_inflation",
            crate::scenes::disk::Params::hart_smith_crisp(),
            8,
            2,
        ),
        (
            "natural_rubber_disk",
            crate::scenes::disk::Params::natural_rubber(),
            8,
            2,
        ),
    ] {
        let (_, model, u) =
            inflated_quarter_disk(&p, rings, m, p.profile_pressure).map_err(fail)?;
        let asm = Assembler::try_new(&model).map_err(|e| fail(e.to_string()))?;
        let x = asm.positions(&u, 1.0);
        let vtk = membrane_fields(
            &model.x_ref,
            &model.elements,
            &model.connectivity,
            &model.material,
            &x,
            &[],
        )?;
        write_vtu(&dir.join(format!("{name}.vtu")), name, &vtk)?;
    }
    // the sheet: a quarter (centre lines held), grip at x = 10 cm pulled by 10 cm and clamped
    let sp = crate::scenes::sheet::Params::paper(20.0);
    let half = sp.side / 2.0;
    let mesh = TriMesh::<f64>::rectangle(half, half, 8, 8).map_err(|e| fail(e.to_string()))?;
    let (elements, connectivity) = mesh
        .elements(sp.thickness)
        .map_err(|(e, err)| fail(format!("triangle {e}: {err}")))?;
    let tol = 1e-9 * sp.side;
    let mut constraints = Vec::new();
    for (i, x) in mesh.nodes.iter().enumerate() {
        constraints.push((3 * i + 2, 0.0));
        if x.x <= tol {
            constraints.push((3 * i, 0.0));
        }
        if x.y <= tol {
            constraints.push((3 * i + 1, 0.0));
        }
        if (x.x - half).abs() <= tol {
            constraints.push((3 * i, (sp.stretch - 1.0) * half));
            if x.y > tol {
                constraints.push((3 * i + 1, 0.0));
            }
        }
    }
    let model = crate::model::Model {
        x_ref: mesh.x_ref(),
        elements,
        connectivity,
        material: Mooney::new(sp.c1, sp.c2).map_err(|e| fail(e.to_string()))?,
        pressure: 0.0,
        constraints,
    };
    let asm = Assembler::try_new(&model).map_err(|e| fail(e.to_string()))?;
    let loads: Vec<f64> = (1..=sp.steps).map(|k| k as f64 / sp.steps as f64).collect();
    let path = crate::solve::load_control(&asm, &loads, &NewtonOptions::for_precision::<f64>())
        .map_err(|e| fail(e.to_string()))?;
    let u = path.steps.last().map(|s| s.u.clone()).unwrap_or_default();
    let x = asm.positions(&u, 1.0);
    let vtk = membrane_fields(
        &model.x_ref,
        &model.elements,
        &model.connectivity,
        &model.material,
        &x,
        &[],
    )?;
    Ok(write_vtu(
        &dir.join("sheet_stretch.vtu"),
        "sheet_stretch",
        &vtk,
    )?)
}
