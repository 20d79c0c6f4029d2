//! VTK output of deformed meshes with point and cell fields, as XML unstructured grids (`.vtu`,
//! readable by ParaView and VisIt): triangles ([`TriangleMesh`]) for the membrane surfaces and
//! line segments ([`LineMesh`]) for meridians of shells of revolution.
//!
//! The XML is written here by hand and read back through a current `quick-xml`, with the
//! arrays inline and base64-encoded (`format="binary"`, a `UInt64` byte-count header before the
//! little-endian values), so a value round-trips bit for bit. Why not a VTK crate: `vtkio` 0.6
//! pulls in nom 3 and quick-xml 0.22, which cargo already reports as code a future Rust will
//! reject; its 0.7 line exists only as release candidates (0.7.0-rc2, pinned exactly or not at
//! all, and free to break between candidates), and no other maintained crate is smaller than
//! what we need. An unstructured grid of one cell kind with `Float64` fields is a few dozen
//! lines of XML; `quick-xml` (the XML parser the Rust ecosystem keeps current) and `base64` are
//! the only dependencies, and both are maintained.
//!
//! The reader takes what this writer writes and the common variants other writers produce:
//! `ascii` or inline `binary` arrays (header and data encoded as one base64 stream or as two),
//! `UInt32` or `UInt64` headers, integer or float arrays. Compressed or appended data are
//! refused with [`VtkError::Data`], never read as something else.
//!
//! The data here are plain: positions, cells and named fields; which fields a model has
//! (displacement, stretches, stresses, thickness, history variables) is the caller's business.
use base64::engine::general_purpose::STANDARD as BASE64;
use base64::Engine;
use quick_xml::events::{BytesStart, Event};
use std::fmt::Write as _;
use std::path::Path;

/// Why a VTK file could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    /// Creating the directory or writing the file failed.
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    /// The mesh's data are inconsistent (a field of the wrong length, a non-finite value …), or
    /// a file's data are not what this reader takes.
    #[error("bad VTK data: {0}")]
    Data(String),
    /// The file could not be read or is not well-formed XML.
    #[error("{path}: {message}")]
    File { path: String, message: String },
}

/// A field on the points or the cells of a mesh: `components` values per entity, entity-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Name shown in the viewer, units included (e.g. `"displacement_cm"`).
    pub name: String,
    /// Values per point or cell (1 scalar, 3 vector, …).
    pub components: usize,
    /// `components × count` values.
    pub values: Vec<f64>,
}

impl Field {
    /// A field of `components` values per entity.
    pub fn new(name: impl Into<String>, components: usize, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            components,
            values,
        }
    }
}

/// A mesh of cells of `N` points each (2: line segments, 3: triangles, 4: quadrilaterals) in
/// its deformed position, with fields.
#[derive(Debug, Clone, PartialEq)]
pub struct CellMesh<const N: usize> {
    /// Point positions.
    pub points: Vec<[f64; 3]>,
    /// Point indices of each cell.
    pub cells: Vec<[usize; N]>,
    /// Fields on the points.
    pub point_fields: Vec<Field>,
    /// Fields on the cells.
    pub cell_fields: Vec<Field>,
}

impl<const N: usize> Default for CellMesh<N> {
    fn default() -> Self {
        Self {
            points: Vec::new(),
            cells: Vec::new(),
            point_fields: Vec::new(),
            cell_fields: Vec::new(),
        }
    }
}

/// Triangles (`VTK_TRIANGLE`): membrane surfaces.
pub type TriangleMesh = CellMesh<3>;
/// Line segments (`VTK_LINE`): meridians of shells of revolution, bars.
pub type LineMesh = CellMesh<2>;

/// The VTK cell type of cells of `n` points.
const fn cell_type(n: usize) -> Option<u8> {
    match n {
        2 => Some(3), // VTK_LINE
        3 => Some(5), // VTK_TRIANGLE
        4 => Some(9), // VTK_QUAD
        _ => None,
    }
}

fn data_error<T>(what: String) -> Result<T, VtkError> {
    Err(VtkError::Data(what))
}

fn check<const N: usize>(mesh: &CellMesh<N>) -> Result<u8, VtkError> {
    let Some(kind) = cell_type(N) else {
        return data_error(format!("no VTK cell of {N} points is written here"));
    };
    let np = mesh.points.len();
    if let Some(c) = mesh.cells.iter().find(|c| c.iter().any(|&i| i >= np)) {
        return data_error(format!("cell {c:?} names a point beyond the {np} points"));
    }
    for (fields, count, on) in [
        (&mesh.point_fields, np, "point"),
        (&mesh.cell_fields, mesh.cells.len(), "cell"),
    ] {
        for f in fields {
            if f.components == 0 || f.values.len() != f.components * count {
                return data_error(format!(
                    "{on} field `{}` has {} values, {} × {count} expected",
                    f.name,
                    f.values.len(),
                    f.components
                ));
            }
            if f.values.iter().any(|v| !v.is_finite()) {
                return data_error(format!("{on} field `{}` is not finite", f.name));
            }
        }
    }
    if mesh.points.iter().flatten().any(|v| !v.is_finite()) {
        return data_error("a point position is not finite".into());
    }
    Ok(kind)
}

/// One inline binary `DataArray`: base64 of the `UInt64` byte count and the little-endian values.
fn data_array(out: &mut String, vtk_type: &str, name: Option<&str>, components: usize, le: &[u8]) {
    let mut raw = Vec::with_capacity(8 + le.len());
    raw.extend_from_slice(&(le.len() as u64).to_le_bytes());
    raw.extend_from_slice(le);
    let name = name
        .map(|n| format!(r#" Name="{}""#, quick_xml::escape::escape(n)))
        .unwrap_or_default();
    let _ = writeln!(
        out,
        r#"        <DataArray type="{vtk_type}"{name} NumberOfComponents="{components}" format="binary">"#
    );
    let _ = writeln!(out, "          {}", BASE64.encode(raw));
    out.push_str("        </DataArray>\n");
}

fn f64_bytes(values: impl IntoIterator<Item = f64>) -> Vec<u8> {
    values.into_iter().flat_map(f64::to_le_bytes).collect()
}

fn i64_bytes(values: impl IntoIterator<Item = usize>) -> Vec<u8> {
    values
        .into_iter()
        .flat_map(|v| (v as i64).to_le_bytes())
        .collect()
}

/// Write `mesh` as an XML unstructured grid (`.vtu`, one piece, base64-encoded arrays); the
/// title is kept as a comment.
pub fn write_vtu<const N: usize>(
    path: &Path,
    title: &str,
    mesh: &CellMesh<N>,
) -> Result<(), VtkError> {
    let kind = check(mesh)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    // a comment may not hold "--"
    let _ = writeln!(s, "<!-- {} -->", title.replace("--", "- -"));
    s.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n  <UnstructuredGrid>\n",
    );
    let _ = writeln!(
        s,
        r#"    <Piece NumberOfPoints="{}" NumberOfCells="{}">"#,
        mesh.points.len(),
        mesh.cells.len()
    );
    for (tag, fields) in [
        ("PointData", &mesh.point_fields),
        ("CellData", &mesh.cell_fields),
    ] {
        let _ = writeln!(s, "      <{tag}>");
        for f in fields {
            let le = f64_bytes(f.values.iter().copied());
            data_array(&mut s, "Float64", Some(&f.name), f.components, &le);
        }
        let _ = writeln!(s, "      </{tag}>");
    }
    s.push_str("      <Points>\n");
    data_array(
        &mut s,
        "Float64",
        Some("Points"),
        3,
        &f64_bytes(mesh.points.iter().flatten().copied()),
    );
    s.push_str("      </Points>\n      <Cells>\n");
    let connectivity = i64_bytes(mesh.cells.iter().flatten().copied());
    data_array(&mut s, "Int64", Some("connectivity"), 1, &connectivity);
    let offsets = i64_bytes((1..=mesh.cells.len()).map(|k| N * k));
    data_array(&mut s, "Int64", Some("offsets"), 1, &offsets);
    data_array(
        &mut s,
        "UInt8",
        Some("types"),
        1,
        &vec![kind; mesh.cells.len()],
    );
    s.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    std::fs::write(path, s)?;
    Ok(())
}

/// A `DataArray` as read: its attributes and its text.
#[derive(Debug, Default)]
struct RawArray {
    name: String,
    vtk_type: String,
    components: usize,
    format: String,
    text: String,
}

/// Where in the file a `DataArray` sits.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Section {
    Other,
    PointData,
    CellData,
    Points,
    Cells,
}

/// Bytes per value of a VTK scalar type.
fn type_size(t: &str) -> Option<usize> {
    Some(match t {
        "Int8" | "UInt8" => 1,
        "Int16" | "UInt16" => 2,
        "Int32" | "UInt32" | "Float32" => 4,
        "Int64" | "UInt64" | "Float64" => 8,
        _ => return None,
    })
}

/// One little-endian value of VTK type `t` as f64 (integers beyond 2⁵³ lose digits; the
/// indices and counts this reads are far below).
fn value(t: &str, b: &[u8]) -> f64 {
    let a = |n: usize| -> [u8; 8] {
        let mut x = [0u8; 8];
        x[..n].copy_from_slice(&b[..n]);
        x
    };
    match t {
        "Int8" => b[0] as i8 as f64,
        "UInt8" => b[0] as f64,
        "Int16" => i16::from_le_bytes([b[0], b[1]]) as f64,
        "UInt16" => u16::from_le_bytes([b[0], b[1]]) as f64,
        "Int32" => i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
        "UInt32" => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
        "Float32" => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
        "Int64" => i64::from_le_bytes(a(8)) as f64,
        "UInt64" => u64::from_le_bytes(a(8)) as f64,
        _ => f64::from_le_bytes(a(8)),
    }
}

impl RawArray {
    /// The values, decoded from `ascii` or inline `binary` with a header of `header` bytes.
    fn values(&self, header: usize) -> Result<Vec<f64>, VtkError> {
        let size = type_size(&self.vtk_type).ok_or_else(|| {
            VtkError::Data(format!(
                "array `{}` has type `{}`, not a number",
                self.name, self.vtk_type
            ))
        })?;
        match self.format.as_str() {
            "ascii" => self
                .text
                .split_ascii_whitespace()
                .map(|w| {
                    w.parse::<f64>().map_err(|_| {
                        VtkError::Data(format!("array `{}`: `{w}` is not a number", self.name))
                    })
                })
                .collect(),
            "binary" => {
                let text: String = self.text.split_ascii_whitespace().collect();
                let bad = || VtkError::Data(format!("array `{}`: bad base64 data", self.name));
                let read_count = |h: &[u8]| {
                    let mut x = [0u8; 8];
                    x[..header].copy_from_slice(&h[..header]);
                    u64::from_le_bytes(x) as usize
                };
                // header and data as one base64 stream (this writer, meshio) or as two (VTK's)
                let one = BASE64
                    .decode(&text)
                    .ok()
                    .filter(|raw| raw.len() >= header && read_count(raw) == raw.len() - header);
                let data = match one {
                    Some(raw) => raw[header..].to_vec(),
                    None => {
                        let split = header.div_ceil(3) * 4;
                        let h = BASE64
                            .decode(text.get(..split).ok_or_else(bad)?)
                            .map_err(|_| bad())?;
                        let d = BASE64
                            .decode(text.get(split..).ok_or_else(bad)?)
                            .map_err(|_| bad())?;
                        if h.len() < header || read_count(&h) != d.len() {
                            return Err(bad());
                        }
                        d
                    }
                };
                if !data.len().is_multiple_of(size) {
                    return Err(bad());
                }
                Ok(data
                    .chunks_exact(size)
                    .map(|b| value(&self.vtk_type, b))
                    .collect())
            }
            other => data_error(format!(
                "array `{}`: format `{other}` is not read here (ascii or inline binary)",
                self.name
            )),
        }
    }
}

fn attributes(e: &BytesStart) -> Result<Vec<(String, String)>, String> {
    e.attributes()
        .map(|a| {
            let a = a.map_err(|e| e.to_string())?;
            let v = a
                .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                .map_err(|e| e.to_string())?;
            Ok((a.key.as_ref().to_string(), v.into_owned()))
        })
        .collect()
}

/// Read back a `.vtu` of one piece of cells of `N` points each, as [`write_vtu`] writes it.
pub fn read_vtu<const N: usize>(path: &Path) -> Result<CellMesh<N>, VtkError> {
    let file_error = |message: String| VtkError::File {
        path: path.display().to_string(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| file_error(e.to_string()))?;
    let mut reader = quick_xml::Reader::from_str(&text);
    let (mut section, mut header, mut pieces) = (Section::Other, 8usize, 0usize);
    let mut arrays: Vec<(Section, RawArray)> = Vec::new();
    let mut open: Option<RawArray> = None;
    loop {
        let event = reader
            .read_event()
            .map_err(|e| file_error(format!("at byte {}: {e}", reader.buffer_position())))?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let attrs = attributes(e).map_err(file_error)?;
                let get = |k: &str| attrs.iter().find(|(a, _)| a == k).map(|(_, v)| v.as_str());
                match e.name().as_ref() {
                    "VTKFile" => {
                        if get("type") != Some("UnstructuredGrid") {
                            return data_error("not an unstructured grid".into());
                        }
                        if get("compressor").is_some() {
                            return data_error("compressed data are not read here".into());
                        }
                        if get("byte_order").is_some_and(|b| b != "LittleEndian") {
                            return data_error("big-endian data are not read here".into());
                        }
                        header = match get("header_type") {
                            None | Some("UInt32") => 4,
                            Some("UInt64") => 8,
                            Some(h) => return data_error(format!("header type `{h}`")),
                        };
                    }
                    "Piece" => pieces += 1,
                    "PointData" => section = Section::PointData,
                    "CellData" => section = Section::CellData,
                    "Points" => section = Section::Points,
                    "Cells" => section = Section::Cells,
                    "AppendedData" => return data_error("appended data are not read here".into()),
                    "DataArray" => {
                        let components = match get("NumberOfComponents") {
                            None => 1,
                            Some(c) => c
                                .parse()
                                .map_err(|_| VtkError::Data(format!("NumberOfComponents `{c}`")))?,
                        };
                        let array = RawArray {
                            name: get("Name").unwrap_or_default().to_string(),
                            vtk_type: get("type").unwrap_or_default().to_string(),
                            components,
                            format: get("format").unwrap_or("ascii").to_string(),
                            text: String::new(),
                        };
                        if matches!(event, Event::Empty(_)) {
                            arrays.push((section, array));
                        } else {
                            open = Some(array);
                        }
                    }
                    _ => {}
                }
            }
            Event::Text(t) => {
                if let Some(a) = open.as_mut() {
                    a.text.push_str(&t.into_inner());
                }
            }
            Event::End(e) => match e.name().as_ref() {
                "DataArray" => {
                    if let Some(a) = open.take() {
                        arrays.push((section, a));
                    }
                }
                "PointData" | "CellData" | "Points" | "Cells" => section = Section::Other,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    if pieces != 1 {
        return data_error(format!("{pieces} pieces, one expected"));
    }
    let find = |s: Section, name: Option<&str>| {
        arrays
            .iter()
            .find(|(at, a)| *at == s && name.is_none_or(|n| a.name == n))
            .map(|(_, a)| a)
            .ok_or_else(|| VtkError::Data(format!("no {} array in {s:?}", name.unwrap_or("data"))))
    };
    let xyz = find(Section::Points, None)?.values(header)?;
    if !xyz.len().is_multiple_of(3) {
        return data_error("points are not triples".into());
    }
    let points: Vec<[f64; 3]> = xyz.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    let as_index = |v: f64| {
        (v >= 0.0 && v.fract() == 0.0)
            .then_some(v as usize)
            .ok_or_else(|| VtkError::Data(format!("`{v}` is not an index")))
    };
    let connectivity = find(Section::Cells, Some("connectivity"))?.values(header)?;
    let offsets = find(Section::Cells, Some("offsets"))?.values(header)?;
    let types = find(Section::Cells, Some("types"))?.values(header)?;
    let kind = cell_type(N)
        .ok_or_else(|| VtkError::Data(format!("no VTK cell of {N} points is read here")))?;
    if types.iter().any(|&t| t != kind as f64) || types.len() != offsets.len() {
        return data_error(format!("cells other than VTK type {kind}"));
    }
    let mut cells = Vec::with_capacity(offsets.len());
    let mut start = 0;
    for &end in &offsets {
        let end = as_index(end)?;
        if end != start + N || end > connectivity.len() {
            return data_error(format!("a cell does not have {N} points"));
        }
        let mut c = [0usize; N];
        for (k, &v) in connectivity[start..end].iter().enumerate() {
            c[k] = as_index(v)?;
        }
        cells.push(c);
        start = end;
    }
    let fields = |s: Section| -> Result<Vec<Field>, VtkError> {
        arrays
            .iter()
            .filter(|(at, _)| *at == s)
            .map(|(_, a)| Ok(Field::new(a.name.clone(), a.components, a.values(header)?)))
            .collect()
    };
    let mesh = CellMesh {
        points,
        cells,
        point_fields: fields(Section::PointData)?,
        cell_fields: fields(Section::CellData)?,
    };
    check(&mesh)?;
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir()
            .join(format!("dualfem-vtk-{}", std::process::id()))
            .join(name)
    }

    fn one_triangle() -> TriangleMesh {
        TriangleMesh {
            points: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, -1e-300]],
            cells: vec![[0, 1, 2]],
            point_fields: vec![Field::new(
                "u & <v>",
                3,
                vec![0.1, 0.2, 0.3, 1.0 / 3.0, 0.0, -7e12, 5.0, 6.0, 7.0],
            )],
            cell_fields: vec![Field::new("s", 2, vec![f64::MIN_POSITIVE, -2.5])],
        }
    }

    #[test]
    fn lines_and_triangles_round_trip_bit_for_bit() {
        let tri = one_triangle();
        let path = temp("tri.vtu");
        write_vtu(&path, "a -- title", &tri).unwrap();
        assert_eq!(read_vtu::<3>(&path).unwrap(), tri);
        // a triangle file is not read as lines
        assert!(matches!(read_vtu::<2>(&path), Err(VtkError::Data(_))));
        let lines = LineMesh {
            points: vec![[1.0, 0.0, 0.0], [1.5, 0.0, 0.5], [2.0, 0.0, 1.0]],
            cells: vec![[0, 1], [1, 2]],
            point_fields: vec![],
            cell_fields: vec![Field::new("alpha", 1, vec![0.0, 1e-3])],
        };
        let path = temp("lines.vtu");
        write_vtu(&path, "meridian", &lines).unwrap();
        assert_eq!(read_vtu::<2>(&path).unwrap(), lines);
    }

    #[test]
    fn ascii_arrays_and_split_base64_streams_are_read() {
        // the shapes other writers produce: ascii arrays, UInt32 headers, header and data
        // base64-encoded separately (VTK's own writer)
        let split = |v: &[u8]| {
            format!(
                "{}{}",
                BASE64.encode((v.len() as u32).to_le_bytes()),
                BASE64.encode(v)
            )
        };
        let conn: Vec<u8> = [0i32, 1, 2].iter().flat_map(|v| v.to_le_bytes()).collect();
        let xml = format!(
            r#"<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
  <UnstructuredGrid><Piece NumberOfPoints="3" NumberOfCells="1">
    <PointData><DataArray type="Float32" Name="t" format="ascii">1 2.5 -3e2</DataArray></PointData>
    <Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">
      0 0 0  1 0 0  0 1 0</DataArray></Points>
    <Cells>
      <DataArray type="Int32" Name="connectivity" format="binary">{}</DataArray>
      <DataArray type="Int32" Name="offsets" format="ascii">3</DataArray>
      <DataArray type="UInt8" Name="types" format="ascii">5</DataArray>
    </Cells>
  </Piece></UnstructuredGrid>
</VTKFile>"#,
            split(&conn)
        );
        let path = temp("other.vtu");
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, xml).unwrap();
        let mesh = read_vtu::<3>(&path).unwrap();
        assert_eq!(mesh.cells, vec![[0, 1, 2]]);
        assert_eq!(mesh.points[1], [1.0, 0.0, 0.0]);
        assert_eq!(
            mesh.point_fields,
            vec![Field::new("t", 1, vec![1.0, 2.5, -300.0])]
        );
    }

    #[test]
    fn files_this_reader_cannot_take_are_refused() {
        let path = temp("bad.vtu");
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        for (xml, what) in [
            ("<VTKFile type=\"PolyData\"></VTKFile>", "not an unstructured grid"),
            (
                "<VTKFile type=\"UnstructuredGrid\" compressor=\"vtkZLibDataCompressor\"></VTKFile>",
                "compressed",
            ),
            ("<VTKFile type=\"UnstructuredGrid\"></VTKFile>", "0 pieces"),
        ] {
            std::fs::write(&path, xml).unwrap();
            match read_vtu::<3>(&path) {
                Err(VtkError::Data(m)) => assert!(m.contains(what), "{m}"),
                other => panic!("{xml}: {other:?}"),
            }
        }
        std::fs::write(&path, "<VTKFile type=\"UnstructuredGrid\"><Piece>").unwrap();
        assert!(read_vtu::<3>(&path).is_err());
        std::fs::write(&path, "<a></b>").unwrap();
        assert!(matches!(read_vtu::<3>(&path), Err(VtkError::File { .. })));
    }
}
