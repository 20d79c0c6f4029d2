//! Your own structure from your own mesh, with no dof numbers in sight: a Gmsh file with physical
//! groups, a model built on its named sets, an inflation path, outputs by set, and a `.vtu` file
//! of the inflated shape for ParaView.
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
use dualfem::solve::{load_control, NewtonOptions};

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

    // 2. the model: a Mooney rubber skin 0.1 cm thick (kg, cm), clamped rim, 0.01 kg/cm² at λ = 1
    let p = 0.01;
    let problem = Model::builder(&mesh)
        .membrane("skin", skin, Mooney::new(1.8, 0.18)?, 0.1)
        .fix(rim, &XYZ)
        .follower_pressure(skin, p)
        .build()?;

    // 3. the path: twenty load steps (the first from the flat, stress-free skin)
    let lambdas: Vec<f64> = (1..=20).map(|k| k as f64 / 20.0).collect();
    let path = load_control(&problem, &lambdas, &NewtonOptions::for_precision::<f64>())?;

    // 4. outputs by set
    let area: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|n| mesh.position(n));
            0.5 * (b - a).cross(&(c - a)).norm()
        })
        .sum();
    println!("   p kg/cm²   w(centre) cm   rim reaction z / (p·A)   Newton iterations");
    for s in &path.steps {
        let w = problem.displacement(centre, &s.u, s.lambda)?[0][2];
        let r = problem.reaction(rim, &s.u, s.lambda)?[2];
        println!(
            "{:>10.4} {:>14.4} {:>24.12} {:>19}",
            p * s.lambda,
            w,
            -r / (p * s.lambda * area),
            s.iterations
        );
    }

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
    let out = std::env::temp_dir().join("your_mesh.vtu");
    write_vtu(&out, "inflated cushion", &shape)?;
    println!("inflated shape: {}", out.display());
    Ok(())
}
