//! The Gmsh MSH 4.1 reader on the meshes under `assets/meshes/` (made by the real Gmsh, with the
//! scripts beside them), and on bad input: every failure a typed error, never a panic, never a
//! partial mesh.
use dualfem::mesh::gmsh::{self, GmshError, Location};
use dualfem::mesh::{CellKind, Mesh, MeshError};
use proptest::prelude::*;
use std::collections::BTreeSet;
use std::f64::consts::PI;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/meshes");

fn bytes(name: &str) -> Vec<u8> {
    std::fs::read(format!("{DIR}/{name}")).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn read(name: &str) -> Mesh {
    gmsh::read(format!("{DIR}/{name}")).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every committed `.msh` that is a valid mesh for dualfem.
const GOOD: [&str; 6] = [
    "cushion.msh",
    "cushion_binary.msh",
    "annulus.msh",
    "annulus_binary.msh",
    "meridian.msh",
    "meridian_cubic.msh",
];

fn area(mesh: &Mesh) -> f64 {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|n| mesh.nodes[n]);
            0.5 * (b - a).cross(&(c - a)).norm()
        })
        .sum()
}

fn unordered(edges: &[[usize; 2]]) -> BTreeSet<[usize; 2]> {
    edges.iter().map(|&[a, b]| [a.min(b), a.max(b)]).collect()
}

fn names<'a>(it: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    it.collect()
}

#[test]
fn every_committed_mesh_reads_and_validates() {
    for name in GOOD {
        let mesh = read(name);
        mesh.validate()
            .unwrap_or_else(|e| panic!("{name} does not validate: {e}"));
        mesh.check_orientation()
            .unwrap_or_else(|e| panic!("{name} is not consistently oriented: {e}"));
    }
}

#[test]
fn binary_files_read_exactly_as_their_ascii_twins() {
    for (ascii, binary) in [
        ("cushion.msh", "cushion_binary.msh"),
        ("annulus.msh", "annulus_binary.msh"),
    ] {
        let (a, b) = (read(ascii), read(binary));
        assert!(!a.triangles.is_empty());
        assert!(a.triangles == b.triangles, "{ascii}: triangles differ");
        assert!(a.segments == b.segments, "{ascii}: segments differ");
        for (sa, sb) in [
            (names(a.node_set_names()), names(b.node_set_names())),
            (names(a.edge_set_names()), names(b.edge_set_names())),
            (names(a.cell_set_names()), names(b.cell_set_names())),
        ] {
            assert_eq!(sa, sb);
        }
        for name in a.node_set_names() {
            assert!(
                a.node_set(name).unwrap() == b.node_set(name).unwrap(),
                "{name}"
            );
        }
        for name in a.edge_set_names() {
            assert!(
                a.edge_set(name).unwrap() == b.edge_set(name).unwrap(),
                "{name}"
            );
        }
        for name in a.cell_set_names() {
            assert!(
                a.cell_set(name).unwrap() == b.cell_set(name).unwrap(),
                "{name}"
            );
        }
        // Gmsh writes ASCII coordinates with 16 significant digits (%.16g): each ASCII coordinate
        // is exactly the binary one rounded to 16 digits
        assert_eq!(a.nodes.len(), b.nodes.len());
        for (i, (p, q)) in a.nodes.iter().zip(&b.nodes).enumerate() {
            for k in 0..3 {
                let rounded: f64 = format!("{:.15e}", q[k]).parse().unwrap();
                assert!(p[k] == rounded, "{ascii}: node {i}: {} vs {}", p[k], q[k]);
            }
        }
    }
}

#[test]
fn cushion_sets() {
    let mesh = read("cushion.msh");
    let n = mesh.nodes.len();
    assert!(
        (200..=600).contains(&mesh.triangles.len()),
        "{} triangles",
        mesh.triangles.len()
    );
    assert_eq!(names(mesh.node_set_names()), ["centre", "rim", "skin"]);
    assert_eq!(names(mesh.edge_set_names()), ["rim"]);
    assert_eq!(names(mesh.cell_set_names()), ["rim", "skin"]);

    // skin: every triangle and every node
    let skin = mesh.cell_set("skin").unwrap();
    assert_eq!(skin.kind, CellKind::Triangle);
    assert_eq!(skin.cells, (0..mesh.triangles.len()).collect::<Vec<_>>());
    assert_eq!(mesh.node_set("skin").unwrap(), (0..n).collect::<Vec<_>>());

    // rim: exactly the boundary of the triangles, its nodes on the rectangle's sides
    let rim_edges = mesh.edge_set("rim").unwrap();
    assert_eq!(unordered(rim_edges), unordered(&mesh.boundary_edges()));
    let rim = mesh.node_set("rim").unwrap();
    assert_eq!(
        rim.len(),
        rim_edges.len(),
        "a closed loop has as many nodes as edges"
    );
    let on_side = |i: usize| {
        let p = mesh.nodes[i];
        p.x == 0.0 || p.x == 40.0 || p.y == 0.0 || p.y == 20.0
    };
    assert!(rim.iter().all(|&i| on_side(i)));
    assert!((0..n).filter(|i| !rim.contains(i)).all(|i| !on_side(i)));
    // the rim's lines are segments too (bars), with a cell set of the same name
    let rim_cells = mesh.cell_set("rim").unwrap();
    assert_eq!(rim_cells.kind, CellKind::Segment);
    assert_eq!(rim_cells.cells.len(), rim_edges.len());
    let segs: Vec<[usize; 2]> = rim_cells.cells.iter().map(|&c| mesh.segments[c]).collect();
    assert_eq!(unordered(&segs), unordered(rim_edges));

    // centre: one node, a mesh node at the middle, inside the skin
    let centre = mesh.node_set("centre").unwrap();
    assert_eq!(centre.len(), 1);
    let c = mesh.nodes[centre[0]];
    assert_eq!([c.x, c.y, c.z], [20.0, 10.0, 0.0]);
    assert!(mesh.triangles.iter().flatten().any(|&i| i == centre[0]));

    // the triangles tile the 40 × 20 rectangle
    assert!(
        (area(&mesh) - 800.0).abs() < 1e-9 * 800.0,
        "{}",
        area(&mesh)
    );
    assert!(mesh.nodes.iter().all(|p| p.z == 0.0));
}

/// Area of the circular segment between a chord of length `c` and its arc of radius `r`.
fn segment_area(c: f64, r: f64) -> f64 {
    let theta = 2.0 * (c / (2.0 * r)).asin();
    0.5 * r * r * (theta - theta.sin())
}

#[test]
fn annulus_sets_and_area() {
    let mesh = read("annulus.msh");
    assert_eq!(names(mesh.node_set_names()), ["hub", "outer", "plate"]);
    assert_eq!(names(mesh.edge_set_names()), ["hub", "outer"]);
    assert_eq!(mesh.cell_set("plate").unwrap().kind, CellKind::Triangle);
    assert_eq!(
        mesh.cell_set("plate").unwrap().cells.len(),
        mesh.triangles.len()
    );
    let radius = |i: usize| mesh.nodes[i].xy().norm();
    for (set, r) in [("outer", 10.0), ("hub", 2.0)] {
        let nodes = mesh.node_set(set).unwrap();
        assert!(
            nodes.iter().all(|&i| (radius(i) - r).abs() < 1e-12 * r),
            "{set}"
        );
        assert_eq!(nodes.len(), mesh.edge_set(set).unwrap().len());
        assert_eq!(mesh.cell_set(set).unwrap().kind, CellKind::Segment);
    }
    // the two edge sets together are the boundary of the plate
    let mut both: Vec<[usize; 2]> = mesh.edge_set("outer").unwrap().to_vec();
    both.extend_from_slice(mesh.edge_set("hub").unwrap());
    assert_eq!(unordered(&both), unordered(&mesh.boundary_edges()));
    // area π(100 − 4) less the circular segments the chords cut off outside, plus those of the hub
    let chord = |e: &[usize; 2]| (mesh.nodes[e[1]] - mesh.nodes[e[0]]).norm();
    let outer_cut: f64 = mesh
        .edge_set("outer")
        .unwrap()
        .iter()
        .map(|e| segment_area(chord(e), 10.0))
        .sum();
    let hub_cut: f64 = mesh
        .edge_set("hub")
        .unwrap()
        .iter()
        .map(|e| segment_area(chord(e), 2.0))
        .sum();
    let expected = PI * (100.0 - 4.0) - outer_cut + hub_cut;
    let a = area(&mesh);
    assert!((a - expected).abs() < 1e-9 * expected, "{a} vs {expected}");
    assert!(
        (a - PI * 96.0).abs() < 0.01 * PI * 96.0,
        "chord error too big"
    );
}

/// The angle from the pole (0, 10) towards the equator (10, 0) of a node of a meridian.
fn polar_angle(mesh: &Mesh, i: usize) -> f64 {
    let p = mesh.nodes[i];
    p.x.atan2(p.y)
}

fn check_meridian_ends(mesh: &Mesh) {
    assert_eq!(
        names(mesh.node_set_names()),
        ["equator", "membrane", "pole"]
    );
    assert_eq!(names(mesh.edge_set_names()), Vec::<&str>::new());
    let pole = mesh.node_set("pole").unwrap();
    let equator = mesh.node_set("equator").unwrap();
    assert_eq!(pole.len(), 1);
    assert_eq!(equator.len(), 1);
    let (p, e) = (mesh.nodes[pole[0]], mesh.nodes[equator[0]]);
    assert_eq!([p.x, p.y], [0.0, 10.0]);
    assert_eq!([e.x, e.y], [10.0, 0.0]);
    assert_eq!(
        mesh.node_set("membrane").unwrap(),
        (0..mesh.nodes.len()).collect::<Vec<_>>()
    );
    for (i, q) in mesh.nodes.iter().enumerate() {
        assert!((q.norm() - 10.0).abs() < 1e-8, "node {i} off the circle");
    }
}

#[test]
fn meridian_of_lines() {
    let mesh = read("meridian.msh");
    check_meridian_ends(&mesh);
    assert!(mesh.triangles.is_empty() && mesh.cubics.is_empty());
    let set = mesh.cell_set("membrane").unwrap();
    assert_eq!(set.kind, CellKind::Segment);
    assert_eq!(set.cells, (0..mesh.segments.len()).collect::<Vec<_>>());
    assert_eq!(mesh.segments.len() + 1, mesh.nodes.len());
    // the segments, sorted by angle, chain from the pole to the equator without gaps or overlaps
    let mut spans: Vec<(f64, f64)> = mesh
        .segments
        .iter()
        .map(|&[a, b]| {
            let (ta, tb) = (polar_angle(&mesh, a), polar_angle(&mesh, b));
            (ta.min(tb), ta.max(tb))
        })
        .collect();
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(spans[0].0.abs() < 1e-12);
    assert!((spans.last().unwrap().1 - PI / 2.0).abs() < 1e-12);
    for w in spans.windows(2) {
        assert!((w[0].1 - w[1].0).abs() < 1e-12);
    }
}

#[test]
fn meridian_of_cubic_lines_in_order_along_the_arc() {
    let mesh = read("meridian_cubic.msh");
    check_meridian_ends(&mesh);
    assert!(mesh.triangles.is_empty() && mesh.segments.is_empty());
    let set = mesh.cell_set("membrane").unwrap();
    assert_eq!(set.kind, CellKind::Cubic);
    assert_eq!(set.cells, (0..mesh.cubics.len()).collect::<Vec<_>>());
    assert_eq!(3 * mesh.cubics.len() + 1, mesh.nodes.len());
    let mut spans = Vec::new();
    for (k, c) in mesh.cubics.iter().enumerate() {
        let t = c.map(|i| polar_angle(&mesh, i));
        // strictly monotone along the cell, in either direction
        let up = t.windows(2).all(|w| w[1] > w[0]);
        let down = t.windows(2).all(|w| w[1] < w[0]);
        assert!(up || down, "cubic {k}: angles {t:?} not in order");
        // interior nodes at the thirds of the arc (Gmsh places them by the arc's parameter)
        let (t0, t3) = (t[0], t[3]);
        assert!((t[1] - (t0 + (t3 - t0) / 3.0)).abs() < 1e-6, "cubic {k}");
        assert!(
            (t[2] - (t0 + 2.0 * (t3 - t0) / 3.0)).abs() < 1e-6,
            "cubic {k}"
        );
        spans.push((t0.min(t3), t0.max(t3)));
    }
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(spans[0].0.abs() < 1e-12);
    assert!((spans.last().unwrap().1 - PI / 2.0).abs() < 1e-12);
    for w in spans.windows(2) {
        assert!((w[0].1 - w[1].0).abs() < 1e-12);
    }
}

#[test]
fn a_missing_set_names_the_ones_there_are() {
    let mesh = read("cushion.msh");
    match mesh.node_set("edge") {
        Err(MeshError::NoSuchSet {
            name, available, ..
        }) => {
            assert_eq!(name, "edge");
            assert_eq!(available, ["centre", "rim", "skin"]);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        mesh.cell_set("centre"),
        Err(MeshError::NoSuchSet { .. })
    ));
}

/// A hand-written file: sparse node tags out of order, an unnamed group, sections to skip.
const SPARSE: &str = r#"$MeshFormat
4.1 0 8
$EndMeshFormat
$Comments
anything at all, even $Nodes
$EndComments
$PhysicalNames
1
2 7 "sheet with spaces"
$EndPhysicalNames
$Entities
0 1 1 0
3 0 0 0 1 0 0 1 5 0
1 0 0 0 1 1 0 1 7 0
$EndEntities
$Nodes
2 5 5 100
2 1 0 3
100
7
42
1 0 0
1 1 0
0 1 0
1 3 0 2
5
9
0 0 0
0.5 0 0
$EndNodes
$Elements
2 4 1 4
2 1 2 2
1 5 100 7
2 5 7 42
1 3 1 2
3 5 9
4 9 100
$EndElements
$NodeData
1
"u"
$EndNodeData
"#;

#[test]
fn sparse_tags_are_renumbered_in_file_order_and_unnamed_groups_named_by_dim_and_tag() {
    let mesh = gmsh::parse(SPARSE.as_bytes()).unwrap();
    // nodes in file order: 100, 7, 42, 5, 9
    let xy: Vec<[f64; 2]> = mesh.nodes.iter().map(|p| [p.x, p.y]).collect();
    assert_eq!(xy, [[1., 0.], [1., 1.], [0., 1.], [0., 0.], [0.5, 0.]]);
    assert_eq!(mesh.triangles, [[3, 0, 1], [3, 1, 2]]);
    assert_eq!(mesh.segments, [[3, 4], [4, 0]]);
    assert_eq!(names(mesh.cell_set_names()), ["1:5", "sheet with spaces"]);
    assert_eq!(mesh.edge_set("1:5").unwrap(), [[3, 4], [4, 0]]);
    assert_eq!(mesh.node_set("1:5").unwrap(), [0, 3, 4]);
    assert_eq!(mesh.node_set("sheet with spaces").unwrap(), [0, 1, 2, 3]);
    mesh.validate().unwrap();
}

// ---- bad input ---------------------------------------------------------------------------------

fn err(bytes: &[u8]) -> GmshError {
    match gmsh::parse(bytes) {
        Ok(m) => panic!("parsed a bad file: {} nodes", m.nodes.len()),
        Err(e) => e,
    }
}

/// 1-based number of the first line of `text` after line `after` that satisfies `pick`.
fn line_of(text: &str, after: usize, pick: impl Fn(&str) -> bool) -> usize {
    text.lines()
        .enumerate()
        .skip(after)
        .find(|(_, l)| pick(l))
        .map(|(i, _)| i + 1)
        .expect("no such line")
}

/// Replaces line `line` (1-based) of `text`.
fn with_line(text: &str, line: usize, new: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { new } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn not_msh41_is_refused() {
    let v22 = err(&bytes("square_v22.msh"));
    assert!(
        matches!(&v22, GmshError::NotMsh41 { found } if found.contains("2.2")),
        "{v22}"
    );
    // the first bytes of a PNG file (signature and header chunk)
    let png = b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\x01\0\0\0\x01\0\x08\x06\0\0\0";
    assert!(matches!(err(png), GmshError::NotMsh41 { .. }));
    assert!(matches!(err(b""), GmshError::NotMsh41 { .. }));
    assert!(matches!(
        err(b"$MeshFormat\n4.0 0 8\n$EndMeshFormat\n"),
        GmshError::NotMsh41 { .. }
    ));
    let big_endian = b"$MeshFormat\n4.1 1 8\n\0\0\0\x01\n$EndMeshFormat\n";
    assert!(matches!(
        err(big_endian),
        GmshError::UnsupportedBinary { .. }
    ));
}

#[test]
fn a_file_cut_anywhere_is_an_error_never_a_partial_mesh() {
    for name in GOOD {
        let data = bytes(name);
        let full = gmsh::parse(&data).unwrap();
        for k in 1..20 {
            let cut = data.len() * k / 20;
            match gmsh::parse(&data[..cut]) {
                Ok(_) => panic!("{name} cut at {cut} of {} bytes parsed", data.len()),
                Err(GmshError::Truncated { .. })
                | Err(GmshError::MissingSection { .. })
                | Err(GmshError::Parse { .. }) => {}
                Err(e) => panic!("{name} cut at {cut}: unexpected error {e}"),
            }
        }
        // and for the small files at every byte: an error, or (once only the last newline is
        // gone) the whole mesh
        if data.len() < 2000 {
            for cut in 0..data.len() {
                if let Ok(m) = gmsh::parse(&data[..cut]) {
                    assert!(m == full, "{name} cut at {cut} gave a different mesh");
                    assert!(data[cut..].iter().all(u8::is_ascii_whitespace));
                }
            }
        }
    }
    // the ASCII cushion cut inside $Nodes: the error says so, at the last line
    let data = bytes("cushion.msh");
    let text = String::from_utf8(data.clone()).unwrap();
    let nodes_line = line_of(&text, 0, |l| l == "$Nodes");
    let cut = text
        .lines()
        .take(nodes_line + 20)
        .map(|l| l.len() + 1)
        .sum::<usize>();
    match err(&data[..cut]) {
        GmshError::Truncated { section, at, .. } => {
            assert_eq!(section, "$Nodes");
            assert_eq!(at, Location::Line(nodes_line + 21));
        }
        e => panic!("{e}"),
    }
}

#[test]
fn an_element_type_without_an_element_is_named_with_its_block_and_group() {
    let text = String::from_utf8(bytes("quad.msh")).unwrap();
    let elements = line_of(&text, 0, |l| l == "$Elements");
    let block = line_of(&text, elements + 1, |l| {
        l.split(' ').nth(2) == Some("3") && l.split_whitespace().count() == 4
    });
    match err(text.as_bytes()) {
        GmshError::UnsupportedElement {
            gmsh_type,
            name,
            section,
            at,
            groups,
            ..
        } => {
            assert_eq!(gmsh_type, 3);
            assert_eq!(name, "4-node quadrangle");
            assert_eq!(section, "$Elements");
            assert_eq!(at, Location::Line(block));
            assert_eq!(groups, ["sheet"]);
        }
        e => panic!("{e}"),
    }
    // second-order triangles: the first unsupported block is the rim's 3-node lines
    match err(&bytes("tri6.msh")) {
        GmshError::UnsupportedElement {
            gmsh_type, groups, ..
        } => {
            assert_eq!(gmsh_type, 8);
            assert_eq!(groups, ["rim"]);
        }
        e => panic!("{e}"),
    }
}

#[test]
fn garbage_numbers_are_reported_at_their_line() {
    let text = String::from_utf8(bytes("cushion.msh")).unwrap();
    // a coordinate
    let nodes = line_of(&text, 0, |l| l == "$Nodes");
    let coord = line_of(&text, nodes, |l| {
        l.split(' ').filter(|t| !t.is_empty()).count() == 3 && l.contains('.')
    });
    let bad = with_line(&text, coord, "1.25 2.5e+x 0");
    match err(bad.as_bytes()) {
        GmshError::Parse { section, at, what } => {
            assert_eq!(section, "$Nodes");
            assert_eq!(at, Location::Line(coord));
            assert!(what.contains("2.5e+x"), "{what}");
        }
        e => panic!("{e}"),
    }
    // a NaN coordinate
    let bad = with_line(&text, coord, "1.25 NaN 0");
    assert!(matches!(err(bad.as_bytes()),
        GmshError::Parse { at, .. } if at == Location::Line(coord)));
    // a node tag of a triangle
    let elements = line_of(&text, 0, |l| l == "$Elements");
    let tri_block = line_of(&text, elements + 1, |l| l.starts_with("2 1 2 "));
    let bad = with_line(&text, tri_block + 3, "999 12 1x 13");
    match err(bad.as_bytes()) {
        GmshError::Parse { section, at, .. } => {
            assert_eq!(section, "$Elements");
            assert_eq!(at, Location::Line(tri_block + 3));
        }
        e => panic!("{e}"),
    }
    // a count of the entities
    let entities = line_of(&text, 0, |l| l == "$Entities");
    let bad = with_line(&text, entities + 1, "5 four 1 0");
    assert!(matches!(err(bad.as_bytes()),
        GmshError::Parse { section, at, .. } if section == "$Entities" && at == Location::Line(entities + 1)));
    // a count that disagrees with the blocks
    let bad = with_line(&text, elements + 1, "6 548 1 548");
    assert!(
        matches!(err(bad.as_bytes()), GmshError::Truncated { section, .. } | GmshError::Parse { section, .. } if section == "$Elements")
    );
}

#[test]
fn a_node_tag_that_does_not_exist_is_named() {
    let text = String::from_utf8(bytes("cushion.msh")).unwrap();
    let elements = line_of(&text, 0, |l| l == "$Elements");
    let tri_block = line_of(&text, elements + 1, |l| l.starts_with("2 1 2 "));
    let line = tri_block + 5;
    let old: Vec<&str> = text
        .lines()
        .nth(line - 1)
        .unwrap()
        .split_whitespace()
        .collect();
    let bad = with_line(
        &text,
        line,
        &format!("{} {} 99999 {}", old[0], old[1], old[3]),
    );
    match err(bad.as_bytes()) {
        GmshError::UnknownNode {
            tag,
            element,
            at,
            groups,
        } => {
            assert_eq!(tag, 99999);
            assert_eq!(element.to_string(), old[0]);
            assert_eq!(at, Location::Line(line));
            assert_eq!(groups, ["skin"]);
        }
        e => panic!("{e}"),
    }
}

#[test]
fn other_bad_files() {
    let sparse = SPARSE.to_string();
    // a node tag twice
    let twice = sparse.replace("\n42\n", "\n7\n");
    assert!(matches!(
        err(twice.as_bytes()),
        GmshError::DuplicateNode { tag: 7 }
    ));
    // a partitioned mesh
    let parted = sparse
        .replace("$Comments", "$PartitionedEntities")
        .replace("$EndComments", "$EndPartitionedEntities");
    assert!(matches!(
        err(parted.as_bytes()),
        GmshError::UnsupportedSection { .. }
    ));
    // elements before nodes, no elements
    let head = &sparse[..sparse.find("\n$Nodes\n").unwrap() + 1];
    let elements = &sparse[sparse.find("\n$Elements\n").unwrap() + 1..];
    assert!(matches!(
        err(format!("{head}{elements}").as_bytes()),
        GmshError::MissingSection {
            section: "$Nodes",
            ..
        }
    ));
    let no_elements = &sparse[..sparse.find("\n$Elements\n").unwrap() + 1];
    assert!(matches!(
        err(no_elements.as_bytes()),
        GmshError::MissingSection {
            section: "$Elements",
            ..
        }
    ));
    // an element block on an entity $Entities does not list
    let lost = sparse.replace("2 1 2 2\n", "2 4 2 2\n");
    assert!(matches!(
        err(lost.as_bytes()),
        GmshError::UnknownEntity {
            dim: 2,
            entity: 4,
            ..
        }
    ));
    // a group name used for two groups of different dimensions
    let clash = sparse.replace(
        "1\n2 7 \"sheet with spaces\"",
        "2\n2 7 \"sheet with spaces\"\n1 5 \"sheet with spaces\"",
    );
    assert!(matches!(
        err(clash.as_bytes()),
        GmshError::DuplicateGroupName { .. }
    ));
    // a file with points only
    let points = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n0 1 0 1\n1\n0 0 0\n\
                  $EndNodes\n$Elements\n1 1 1 1\n0 1 15 1\n1 1\n$EndElements\n";
    assert!(matches!(err(points.as_bytes()), GmshError::NoCells));
    // no file
    assert!(matches!(
        gmsh::read(format!("{DIR}/no_such_file.msh")),
        Err(GmshError::Io { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    /// Random byte mutations of a small ASCII and a binary file: an error or a mesh, never a panic.
    #[test]
    fn mutated_files_never_panic(
        binary in any::<bool>(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6),
    ) {
        let mut data = bytes(if binary { "cushion_binary.msh" } else { "meridian_cubic.msh" });
        for (at, byte) in edits {
            let i = at.index(data.len());
            data[i] = byte;
        }
        if let Ok(mesh) = gmsh::parse(&data) {
            // whatever parsed must at least be indexable
            let n = mesh.nodes.len();
            prop_assert!(mesh.triangles.iter().flatten().all(|&i| i < n));
            prop_assert!(mesh.segments.iter().flatten().all(|&i| i < n));
            prop_assert!(mesh.cubics.iter().flatten().all(|&i| i < n));
        }
    }
}
