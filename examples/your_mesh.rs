//! Your own structure from your own mesh, with no dof numbers in sight: a Gmsh file with physical
//! groups, a model built on its named sets, an inflation path traced by arc length past the
//! pressure maximum, outputs by set (centre deflection, volume, rim reaction), a CSV of the path
//! and a `.vtu` file of the last shape for ParaView.
//!
//! `cargo run --release --example your_mesh` inflates the 40 × 20 cm rubber cushion of
//! `assets/meshes/cushion.msh` (groups `skin`, `rim`, `centre`); `-- FILE.msh SKIN RIM CENTRE`
//! takes your own flat mesh and the names of its surface, clamped boundary and a node to follow.
//!
//! Check it makes of itself: the rim is clamped in its plane, so the follower pressure on the
//! skin resultant is p·A ẑ whatever shape the skin takes (∫ n dA over a surface depends on its
//! boundary only), and the rim's reaction must balance it to the solver's tolerance.
use dualfem::material::Mooney;
use dualfem::mesh::gmsh;
use dualfem::model::{Model, XYZ};
use dualfem::report::vtk::{write_vtu, Field, TriangleMesh};
use dualfem::report::{write_csv, Cell, Table};
use dualfem::solve::{arc_length, ArcLengthOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let default = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/meshes/cushion.msh");
    let file = args.first().map_or(default, String::as_str);
    let name = |i: usize, d: &'static str| args.get(i).map_or(d, String::as_str);
    let (skin, rim, centre) = (name(1, "skin"), name(2, "rim"), name(3, "centre"));

    // 1. the mesh, its sets named by the Gmsh physical groups; one orientation for the pressure
    let mut mesh = gmsh::read(file)?;
    mesh.validate()?;
    let flipped = mesh.orient()?;
    println!(
        "{file}: {} nodes, {} triangles ({flipped} flipped to one orientation)",
        mesh.nodes.len(),
        mesh.triangles.len()
    );

    // 2. the model: a Mooney rubber skin 0.1 cm thick (kg, cm; C₂/C₁ = 0.02), clamped rim,
    //    0.01 kg/cm² at λ = 1. (With the disk's C₂/C₁ = 0.1 the clamped cushion stiffens before
    //    it softens: its pressure rises without a maximum up to w = 60 cm, as the disk's does.)
    let p = 0.01;
    let problem = Model::builder(&mesh)
        .membrane("skin", skin, Mooney::new(1.8, 0.036)?, 0.1)
        .fix(rim, &XYZ)
        .follower_pressure(skin, p)
        .build()?;

    // 3. the path by arc length from a first load step on the flat, stress-free skin, past the
    //    pressure maximum (p = 0.0591 kg/cm² at w = 17.3 cm on this mesh: the skin thins faster
    //    than its curvature grows), to w = 25 cm, short of the bifurcations of the unstable
    //    branch beyond (an asymmetric mode at w ≈ 27 cm)
    let w_centre = |u: &[f64], l: f64| problem.displacement(centre, u, l).map(|d| d[0][2]);
    let stop = |s: &dualfem::solve::Step<f64>| w_centre(&s.u, s.lambda).is_ok_and(|w| w > 25.0);
    let mut opts = ArcLengthOptions::new(0.05, 1e3, &stop);
    opts.max_step_ratio = 4.0;
    let path = arc_length(&problem, &opts)?;

    // 4. outputs by set
    let area: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|n| mesh.position(n));
            0.5 * (b - a).cross(&(c - a)).norm()
        })
        .sum();
    let mut table = Table::new(&[
        "pressure_kg_cm2",
        "centre_deflection_cm",
        "volume_cm3",
        "rim_reaction_z_over_pA",
        "iterations",
    ]);
    println!("   p kg/cm²   w(centre) cm   volume cm³   rim reaction z / (p·A)");
    for (i, s) in path.steps.iter().enumerate().skip(1) {
        let w = w_centre(&s.u, s.lambda)?;
        let v = problem.swept_volume(skin, &s.u, s.lambda)?;
        let r = -problem.reaction(rim, &s.u, s.lambda)?[2] / (p * s.lambda * area);
        table.push(vec![
            Cell::from(p * s.lambda),
            Cell::from(w),
            Cell::from(v),
            Cell::from(r),
            Cell::from(s.iterations),
        ])?;
        if i % 4 == 1 || i + 1 == path.steps.len() {
            println!(
                "{:>11.6} {:>14.4} {:>12.1} {:>24.12}",
                p * s.lambda,
                w,
                v,
                r
            );
        }
    }
    for c in &path.critical {
        let w = w_centre(&c.step.u, c.step.lambda)?;
        println!(
            "{:?} at p = {:.6} kg/cm², w(centre) = {w:.3} cm",
            c.kind,
            p * c.step.lambda
        );
    }
    let dir = std::env::temp_dir();
    write_csv(&dir.join("your_mesh.csv"), &table)?;
    println!("path: {}", dir.join("your_mesh.csv").display());

    // 5. the inflated shape with its displacement, for ParaView
    let last = path.steps.last().ok_or("no converged step")?;
    let x = problem.positions(&last.u, last.lambda);
    let u = problem.full_displacement(&last.u, last.lambda);
    let shape = TriangleMesh {
        points: x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect(),
        cells: mesh.triangles.clone(),
        point_fields: vec![Field::new("displacement", 3, u)],
        cell_fields: Vec::new(),
    };
    let out = dir.join("your_mesh.vtu");
    write_vtu(&out, "inflated cushion", &shape)?;
    println!("inflated shape: {}", out.display());
    Ok(())
}
