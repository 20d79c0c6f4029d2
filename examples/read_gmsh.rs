//! Reads a Gmsh MSH 4.1 file and prints what it holds and how long it took:
//! `cargo run --release --example read_gmsh -- FILE.msh` times [`dualfem::mesh::gmsh::read`]
//! (which drops the file's bytes before building the mesh); with `--parse` it times
//! `std::fs::read` and [`dualfem::mesh::gmsh::parse`] of the bytes separately. The 1 M-node
//! measurement of issue 17 ran this under `/usr/bin/time -v` on a file Gmsh made in /tmp.
use dualfem::mesh::gmsh;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let by_parse = args.iter().any(|a| a == "--parse");
    let path = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .cloned()
        .unwrap_or_else(|| {
            concat!(env!("CARGO_MANIFEST_DIR"), "/assets/meshes/cushion.msh").into()
        });
    let size = std::fs::metadata(&path)?.len() as f64 / 1e6;
    let t0 = Instant::now();
    let mesh = if by_parse {
        let bytes = std::fs::read(&path)?;
        let t1 = Instant::now();
        let mesh = gmsh::parse(&bytes)?;
        println!(
            "std::fs::read {:.3} s, gmsh::parse {:.3} s",
            (t1 - t0).as_secs_f64(),
            t1.elapsed().as_secs_f64()
        );
        mesh
    } else {
        gmsh::read(&path)?
    };
    let total = t0.elapsed().as_secs_f64();
    println!(
        "{path}: {size:.1} MB, {} nodes, {} triangles, {} segments, {} cubics",
        mesh.nodes.len(),
        mesh.triangles.len(),
        mesh.segments.len(),
        mesh.cubics.len()
    );
    for name in mesh.node_set_names() {
        println!("  node set {name}: {} nodes", mesh.node_set(name)?.len());
    }
    for name in mesh.cell_set_names() {
        let set = mesh.cell_set(name)?;
        println!(
            "  cell set {name}: {} {}s",
            set.cells.len(),
            set.kind.name()
        );
    }
    println!("total {total:.3} s ({:.0} MB/s)", size / total);
    Ok(())
}
