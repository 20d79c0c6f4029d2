//! Gmsh MSH 4.1 files (ASCII and binary) → a mesh with the physical groups as named sets.
//!
//! # Why a parser of our own
//! The `mshio` crate (0.4.2, last released in 2020) reads MSH 4.1 nodes, elements and entities,
//! but it ignores `$PhysicalNames`, its errors are nom errors that borrow the input (a byte
//! position at best, no line number, no section) and it does not check the mesh for consistency
//! (an element may name a node that does not exist). What dualfem needs on top — names, errors that
//! say *which section, which line and which physical group*, sparse tags renumbered, unknown
//! nodes and truncated files caught — is most of a parser, and the format itself is small: a few
//! hundred lines read the whole file once, straight from a byte slice, with no per-line
//! allocation and no new dependency. So this module parses MSH 4.1 itself.
//!
//! # What is read
//! - `$MeshFormat` must say version 4.1, ASCII (`4.1 0 8`) or binary (`4.1 1 8` followed by the
//!   binary int 1, little-endian; a data size of 4 is accepted as well);
//! - `$PhysicalNames` (always ASCII), `$Entities` (the physical tags of every point, curve and
//!   surface entity), `$Nodes` and `$Elements`;
//! - sections this reader does not need (`$Periodic`, `$NodeData`, `$ElementData`, comments, …)
//!   are skipped; `$PartitionedEntities` is an error ([`GmshError::UnsupportedSection`]): the
//!   entities of a partitioned mesh carry their groups elsewhere, and reading it as if unpartitioned
//!   would lose them.
//!
//! Element types with a dualfem element: 15 (point), 1 (2-node line), 2 (3-node triangle) and 26
//! (4-node cubic line, Gmsh order end, end, interior near the first end, interior near the second,
//! stored along the line as `[n0, n2, n3, n1]`). Any other type is a
//! [`GmshError::UnsupportedElement`] naming the Gmsh type number and name.
//!
//! # Physical groups → named sets
//! The mesh's dimension is the highest of its cells: 2 if it has triangles, otherwise 1.
//! - every group gives a **node set** (the nodes of its elements);
//! - a group of the mesh's dimension gives a **cell set** (triangles of a 2-D mesh; segments or
//!   cubics of a 1-D meridian);
//! - in a 2-D mesh, a group of lines gives an **edge set**, and its lines become 2-node
//!   [`Mesh::segments`] with a cell set of the same name (so they can become bars);
//! - a group of points gives a node set;
//! - a group without a `$PhysicalNames` entry is named `"<dim>:<tag>"`.
//!
//! Triangles and 1-D cells outside any group are kept (they are the mesh); lines and points outside
//! any group in a 2-D mesh are dropped (they are Gmsh's discretisation of the geometry's curves and
//! points, not cells). Nodes no kept cell or point refers to are dropped too, and the others are
//! numbered in file order, so the sparse Gmsh node tags become `0..n`.
//!
//! Errors name the section and the line (ASCII files) or the byte offset (binary files), and the
//! physical groups of the element block concerned; the reader never panics and never returns a
//! partial mesh: every section must end with its `$End…` line, and the counts in every header must
//! match what follows.
use super::{CellKind, Mesh, MeshError};
use nalgebra::Vector3;
use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::path::{Path, PathBuf};

/// Where in the file an error is: a line of an ASCII file, a byte offset of a binary file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// 1-based line number (ASCII files).
    Line(usize),
    /// 0-based byte offset (binary files, whose binary sections have no lines).
    Byte(usize),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}"),
            Location::Byte(b) => write!(f, "byte {b}"),
        }
    }
}

/// Why a Gmsh file could not be read; every variant names the section, the place in the file and,
/// where one is concerned, the physical group.
#[derive(Debug, thiserror::Error)]
pub enum GmshError {
    /// The file could not be read at all.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The path given.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// Not a Gmsh MSH 4.1 file (another version, or not a Gmsh file at all).
    #[error("not a Gmsh MSH 4.1 file: {found}")]
    NotMsh41 {
        /// What the file has instead.
        found: String,
    },
    /// A binary MSH 4.1 file in a layout this reader does not take (big-endian, odd data size).
    #[error("unsupported binary MSH layout: {what}")]
    UnsupportedBinary {
        /// What is unsupported.
        what: String,
    },
    /// The file ends before the section does.
    #[error("the file ends in section {section} ({at}) where {what} was expected")]
    Truncated {
        /// The section being read, e.g. `$Nodes`.
        section: String,
        /// The last line (or byte) reached.
        at: Location,
        /// What was expected next.
        what: String,
    },
    /// Something in a section that is not what the format says should be there.
    #[error("{at} of {section}: {what}")]
    Parse {
        /// The section being read.
        section: String,
        /// Where the offending item starts.
        at: Location,
        /// What was expected and what was found.
        what: String,
    },
    /// A section the mesh needs is missing (or comes in the wrong order).
    #[error("the file has no {section} section{why}")]
    MissingSection {
        /// The section, e.g. `$Elements`.
        section: &'static str,
        /// Empty, or why it counts as missing (e.g. ` before $Elements`).
        why: &'static str,
    },
    /// A section this reader refuses to read past.
    #[error("{at}: section {section} is not supported ({why})")]
    UnsupportedSection {
        /// The section.
        section: String,
        /// Where it starts.
        at: Location,
        /// Why it is refused.
        why: &'static str,
    },
    /// An element type that dualfem has no element for.
    #[error(
        "{at} of {section}: Gmsh element type {gmsh_type} ({name}) in the block of entity \
         ({dim}, {entity}){}: dualfem has no element for it",
        groups_phrase(groups)
    )]
    UnsupportedElement {
        /// The Gmsh element type number.
        gmsh_type: i32,
        /// Gmsh's name of the type, e.g. `4-node quadrangle`.
        name: &'static str,
        /// The section (`$Elements`).
        section: &'static str,
        /// Where the element block starts.
        at: Location,
        /// The dimension of the block's entity.
        dim: i32,
        /// The tag of the block's entity.
        entity: i32,
        /// The physical groups of that entity.
        groups: Vec<String>,
    },
    /// An element type dualfem has, in a mesh where it cannot be a cell of a group (a cubic line
    /// in a triangle mesh).
    #[error(
        "{at} of $Elements: Gmsh element type {gmsh_type} ({name}) in the block of entity \
         ({dim}, {entity}){} cannot be a set of a triangle mesh (its edges are 2-node lines)",
        groups_phrase(groups)
    )]
    IncompatibleElement {
        /// The Gmsh element type number.
        gmsh_type: i32,
        /// Gmsh's name of the type.
        name: &'static str,
        /// Where the element block starts.
        at: Location,
        /// The dimension of the block's entity.
        dim: i32,
        /// The tag of the block's entity.
        entity: i32,
        /// The physical groups of that entity.
        groups: Vec<String>,
    },
    /// An element refers to a node tag that `$Nodes` does not define.
    #[error(
        "{at} of $Elements: element {element} refers to node {tag}, which $Nodes does not \
         define{}",
        groups_phrase(groups)
    )]
    UnknownNode {
        /// The node tag.
        tag: u64,
        /// The element's tag.
        element: u64,
        /// Where the element is.
        at: Location,
        /// The physical groups of the element's entity.
        groups: Vec<String>,
    },
    /// Two nodes with the same tag.
    #[error("$Nodes: node tag {tag} is defined twice")]
    DuplicateNode {
        /// The tag.
        tag: u64,
    },
    /// An element block whose entity is not in `$Entities`, so its physical groups are unknown.
    #[error("{at} of $Elements: entity ({dim}, {entity}) of an element block is not in $Entities")]
    UnknownEntity {
        /// Where the block starts.
        at: Location,
        /// The entity's dimension.
        dim: i32,
        /// The entity's tag.
        entity: i32,
    },
    /// Two physical groups (of different dimensions) with one name: their node sets would clash.
    #[error("physical groups ({}, {}) and ({}, {}) are both named `{name}`", first.0, first.1, second.0, second.1)]
    DuplicateGroupName {
        /// The name.
        name: String,
        /// (dimension, tag) of the first group.
        first: (i32, i32),
        /// (dimension, tag) of the second.
        second: (i32, i32),
    },
    /// A group of a 1-D mesh holding both 2-node and cubic lines (a cell set has one kind).
    #[error("physical group `{name}` holds both 2-node and cubic lines; a cell set has one kind")]
    MixedGroup {
        /// The group's name.
        name: String,
    },
    /// No triangles, lines or cubic lines at all.
    #[error("the file has no triangles, lines or cubic lines")]
    NoCells,
    /// The sets could not be added to the mesh.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

fn groups_phrase(groups: &[String]) -> String {
    match groups.len() {
        0 => " (in no physical group)".to_string(),
        1 => format!(" of physical group `{}`", groups[0]),
        _ => format!(
            " of physical groups {}",
            groups
                .iter()
                .map(|g| format!("`{g}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Gmsh's name of an element type number (the table of the Gmsh reference manual).
pub fn element_name(gmsh_type: i32) -> &'static str {
    match gmsh_type {
        1 => "2-node line",
        2 => "3-node triangle",
        3 => "4-node quadrangle",
        4 => "4-node tetrahedron",
        5 => "8-node hexahedron",
        6 => "6-node prism",
        7 => "5-node pyramid",
        8 => "3-node second order line",
        9 => "6-node second order triangle",
        10 => "9-node second order quadrangle",
        11 => "10-node second order tetrahedron",
        12 => "27-node second order hexahedron",
        13 => "18-node second order prism",
        14 => "14-node second order pyramid",
        15 => "1-node point",
        16 => "8-node second order quadrangle",
        17 => "20-node second order hexahedron",
        18 => "15-node second order prism",
        19 => "13-node second order pyramid",
        20 => "9-node third order incomplete triangle",
        21 => "10-node third order triangle",
        22 => "12-node fourth order incomplete triangle",
        23 => "15-node fourth order triangle",
        24 => "15-node fifth order incomplete triangle",
        25 => "21-node fifth order complete triangle",
        26 => "4-node third order edge",
        27 => "5-node fourth order edge",
        28 => "6-node fifth order edge",
        29 => "20-node third order tetrahedron",
        30 => "35-node fourth order tetrahedron",
        31 => "56-node fifth order tetrahedron",
        92 => "64-node third order hexahedron",
        93 => "125-node fourth order hexahedron",
        _ => "a type unknown to this reader",
    }
}

/// The element types read: Gmsh number → (kind, dimension, node count).
fn supported(gmsh_type: i32) -> Option<(Kind, i32, usize)> {
    match gmsh_type {
        15 => Some((Kind::Point, 0, 1)),
        1 => Some((Kind::Line, 1, 2)),
        2 => Some((Kind::Triangle, 2, 3)),
        26 => Some((Kind::Cubic, 1, 4)),
        _ => None,
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Point,
    Line,
    Triangle,
    Cubic,
}

// ---- the byte reader ---------------------------------------------------------------------------

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b'\x0b' | b'\x0c')
}

/// A cursor over the whole file; ASCII tokens or little-endian binary values, one section at a
/// time.
struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
    /// 1-based line of `pos` (meaningful in ASCII files only).
    line: usize,
    /// The file is binary: every location is a byte offset.
    binary_file: bool,
    /// The current section's data are binary.
    binary: bool,
    /// sizeof(size_t) of a binary file.
    size_t: usize,
    section: &'static str,
}

impl<'a> Reader<'a> {
    fn at(&self) -> Location {
        if self.binary_file {
            Location::Byte(self.pos)
        } else {
            Location::Line(self.line)
        }
    }

    /// Where the next item starts (an ASCII file's next token; a binary section's next byte).
    fn here(&mut self) -> Location {
        if !self.binary {
            self.skip_space();
        }
        self.at()
    }

    fn skip_space(&mut self) {
        while let Some(&b) = self.data.get(self.pos) {
            if !is_space(b) {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
    }

    /// The next whitespace-separated token and where it starts, or `None` at the end of the file.
    fn token(&mut self) -> Option<(&'a [u8], Location)> {
        self.skip_space();
        let start = self.pos;
        let at = self.at();
        while self.pos < self.data.len() && !is_space(self.data[self.pos]) {
            self.pos += 1;
        }
        (self.pos > start).then(|| (&self.data[start..self.pos], at))
    }

    fn truncated(&self, what: &str) -> GmshError {
        GmshError::Truncated {
            section: self.section.to_string(),
            at: self.at(),
            what: what.to_string(),
        }
    }

    fn parse_error(&self, at: Location, what: String) -> GmshError {
        GmshError::Parse {
            section: self.section.to_string(),
            at,
            what,
        }
    }

    fn bad_token(&self, at: Location, what: &str, token: &[u8]) -> GmshError {
        self.parse_error(at, format!("expected {what}, found `{}`", shown(token)))
    }

    fn need_token(&mut self, what: &str) -> Result<(&'a [u8], Location), GmshError> {
        self.token().ok_or_else(|| self.truncated(what))
    }

    fn take_bytes(&mut self, n: usize, what: &str) -> Result<&'a [u8], GmshError> {
        if self.data.len() - self.pos < n {
            self.pos = self.data.len();
            return Err(self.truncated(what));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    /// A count or tag (`size_t` in binary sections, an unsigned integer in ASCII).
    fn size(&mut self, what: &str) -> Result<u64, GmshError> {
        if self.binary {
            let b = self.take_bytes(self.size_t, what)?;
            Ok(if self.size_t == 8 {
                u64::from_le_bytes(b.try_into().expect("8 bytes"))
            } else {
                u64::from(u32::from_le_bytes(b.try_into().expect("4 bytes")))
            })
        } else {
            let (tok, at) = self.need_token(what)?;
            parse_u64(tok).ok_or_else(|| self.bad_token(at, what, tok))
        }
    }

    /// A count of items to read.
    fn count(&mut self, what: &str) -> Result<usize, GmshError> {
        let at = self.here();
        let n = self.size(what)?;
        usize::try_from(n).map_err(|_| self.parse_error(at, format!("{what} = {n} is too large")))
    }

    /// Capacity to reserve for `n` items of at least `min_bytes` each: no more than the rest of
    /// the file could hold, so that a corrupt count cannot ask for an absurd allocation (the
    /// reading itself then stops where the data end, and says so).
    fn capacity(&self, n: usize, min_bytes: usize) -> usize {
        n.min((self.data.len() - self.pos) / min_bytes.max(1))
    }

    /// An `int` (binary: 4 bytes).
    fn int(&mut self, what: &str) -> Result<i32, GmshError> {
        if self.binary {
            let b = self.take_bytes(4, what)?;
            Ok(i32::from_le_bytes(b.try_into().expect("4 bytes")))
        } else {
            let (tok, at) = self.need_token(what)?;
            parse_i32(tok).ok_or_else(|| self.bad_token(at, what, tok))
        }
    }

    /// A finite `double`.
    fn float(&mut self, what: &str) -> Result<f64, GmshError> {
        let (x, at, tok) = if self.binary {
            let at = self.at();
            let b = self.take_bytes(8, what)?;
            (f64::from_le_bytes(b.try_into().expect("8 bytes")), at, b)
        } else {
            let (tok, at) = self.need_token(what)?;
            let x = std::str::from_utf8(tok)
                .ok()
                .and_then(|s| s.parse::<f64>().ok())
                .ok_or_else(|| self.bad_token(at, what, tok))?;
            (x, at, tok)
        };
        if x.is_finite() {
            Ok(x)
        } else if self.binary {
            Err(self.parse_error(at, format!("{what} is not finite ({x})")))
        } else {
            Err(self.bad_token(at, &format!("{what} (a finite number)"), tok))
        }
    }

    /// The `$End…` line closing the current section.
    fn end(&mut self, marker: &'static str) -> Result<(), GmshError> {
        match self.token() {
            None => Err(self.truncated(marker)),
            Some((tok, _)) if tok == marker.as_bytes() => Ok(()),
            Some((tok, at)) => Err(self.bad_token(at, marker, tok)),
        }
    }

    /// Skips the rest of an unknown section `$name`, up to and including its `$Endname` line.
    fn skip_section(&mut self, name: &[u8]) -> Result<(), GmshError> {
        let mut marker = b"$End".to_vec();
        marker.extend_from_slice(name);
        loop {
            // at the start of a line (after the header's line or a previous line)
            let rest = &self.data[self.pos..];
            let eol = rest.iter().position(|&b| b == b'\n');
            let line = &rest[..eol.unwrap_or(rest.len())];
            let trimmed = trim(line);
            if trimmed == marker.as_slice() {
                self.pos += line.len();
                return Ok(());
            }
            match eol {
                Some(e) => {
                    self.pos += e + 1;
                    self.line += 1;
                }
                None => {
                    self.pos = self.data.len();
                    return Err(GmshError::Truncated {
                        section: format!("${}", shown(name)),
                        at: self.at(),
                        what: shown(&marker),
                    });
                }
            }
        }
    }

    /// Moves past the end of the current line (the line of a section header).
    fn next_line(&mut self) {
        while let Some(&b) = self.data.get(self.pos) {
            self.pos += 1;
            if b == b'\n' {
                self.line += 1;
                return;
            }
        }
    }
}

fn trim(s: &[u8]) -> &[u8] {
    let start = s.iter().position(|&b| !is_space(b)).unwrap_or(s.len());
    let end = s
        .iter()
        .rposition(|&b| !is_space(b))
        .map_or(start, |e| e + 1);
    &s[start..end]
}

/// A token as text for an error message (at most 40 characters).
fn shown(tok: &[u8]) -> String {
    let s = String::from_utf8_lossy(&tok[..tok.len().min(40)]);
    let s: String = s
        .chars()
        .map(|c| if c.is_control() { '\u{fffd}' } else { c })
        .collect();
    if tok.len() > 40 {
        format!("{s}…")
    } else {
        s
    }
}

fn parse_u64(tok: &[u8]) -> Option<u64> {
    if tok.is_empty() || tok.len() > 20 {
        return None;
    }
    let mut v: u64 = 0;
    for &b in tok {
        let d = b.wrapping_sub(b'0');
        if d > 9 {
            return None;
        }
        v = v.checked_mul(10)?.checked_add(u64::from(d))?;
    }
    Some(v)
}

fn parse_i32(tok: &[u8]) -> Option<i32> {
    let (neg, digits) = match tok.first() {
        Some(b'-') => (true, &tok[1..]),
        Some(b'+') => (false, &tok[1..]),
        _ => (false, tok),
    };
    let v = i64::try_from(parse_u64(digits)?).ok()?;
    i32::try_from(if neg { -v } else { v }).ok()
}

// ---- the file, section by section --------------------------------------------------------------

/// An element block as read: its entity, kind, and where its cells are in the kind's list.
struct Block {
    dim: i32,
    entity: i32,
    gmsh_type: i32,
    kind: Kind,
    first: usize,
    count: usize,
    at: Location,
}

/// The file's contents with node tags resolved to file-order indices.
#[derive(Default)]
struct File {
    names: HashMap<(i32, i32), String>,
    /// (dim, entity tag) → physical tags; `None` when the file has no `$Entities`.
    entities: Option<HashMap<(i32, i32), Vec<i32>>>,
    nodes: Vec<[f64; 3]>,
    tags: Option<TagMap>,
    points: Vec<usize>,
    lines: Vec<[usize; 2]>,
    triangles: Vec<[usize; 3]>,
    cubics: Vec<[usize; 4]>,
    blocks: Vec<Block>,
}

enum TagMap {
    Dense(Vec<usize>),
    Sparse(HashMap<u64, usize>),
}

impl TagMap {
    fn new(tags: &[u64]) -> Result<Self, GmshError> {
        let max = tags.iter().copied().max().unwrap_or(0);
        if max <= 4 * tags.len() as u64 + 1024 {
            let mut map = vec![usize::MAX; max as usize + 1];
            for (i, &t) in tags.iter().enumerate() {
                if map[t as usize] != usize::MAX {
                    return Err(GmshError::DuplicateNode { tag: t });
                }
                map[t as usize] = i;
            }
            Ok(TagMap::Dense(map))
        } else {
            let mut map = HashMap::with_capacity(tags.len());
            for (i, &t) in tags.iter().enumerate() {
                if map.insert(t, i).is_some() {
                    return Err(GmshError::DuplicateNode { tag: t });
                }
            }
            Ok(TagMap::Sparse(map))
        }
    }

    #[inline]
    fn get(&self, tag: u64) -> Option<usize> {
        match self {
            TagMap::Dense(map) => map
                .get(usize::try_from(tag).ok()?)
                .copied()
                .filter(|&i| i != usize::MAX),
            TagMap::Sparse(map) => map.get(&tag).copied(),
        }
    }
}

impl File {
    fn group_name(&self, dim: i32, tag: i32) -> String {
        self.names
            .get(&(dim, tag))
            .cloned()
            .unwrap_or_else(|| format!("{dim}:{tag}"))
    }

    fn groups_of(&self, dim: i32, entity: i32) -> Vec<String> {
        self.entities
            .as_ref()
            .and_then(|e| e.get(&(dim, entity)))
            .map(|tags| tags.iter().map(|&t| self.group_name(dim, t)).collect())
            .unwrap_or_default()
    }
}

fn read_file(data: &[u8]) -> Result<File, GmshError> {
    let mut r = Reader {
        data,
        pos: 0,
        line: 1,
        binary_file: false,
        binary: false,
        size_t: 8,
        section: "$MeshFormat",
    };
    mesh_format(&mut r)?;
    let mut file = File::default();
    let mut seen_elements = false;
    while let Some((tok, at)) = r.token() {
        r.binary = false;
        let Some(name) = tok.strip_prefix(b"$") else {
            r.section = "(between sections)";
            return Err(r.bad_token(at, "a section header `$…`", tok));
        };
        r.next_line();
        match name {
            b"PhysicalNames" => {
                r.section = "$PhysicalNames";
                physical_names(&mut r, &mut file)?;
            }
            b"Entities" => {
                r.section = "$Entities";
                r.binary = r.binary_file;
                entities(&mut r, &mut file)?;
            }
            b"Nodes" => {
                r.section = "$Nodes";
                r.binary = r.binary_file;
                nodes(&mut r, &mut file)?;
            }
            b"Elements" => {
                r.section = "$Elements";
                r.binary = r.binary_file;
                if file.tags.is_none() {
                    return Err(GmshError::MissingSection {
                        section: "$Nodes",
                        why: " before $Elements",
                    });
                }
                elements(&mut r, &mut file)?;
                seen_elements = true;
            }
            b"PartitionedEntities" => {
                return Err(GmshError::UnsupportedSection {
                    section: "$PartitionedEntities".into(),
                    at,
                    why: "partitioned meshes are not read; save the mesh unpartitioned",
                })
            }
            b"MeshFormat" => {
                r.section = "$MeshFormat";
                return Err(r.parse_error(at, "a second $MeshFormat".into()));
            }
            other => r.skip_section(other)?,
        }
    }
    if file.tags.is_none() {
        return Err(GmshError::MissingSection {
            section: "$Nodes",
            why: "",
        });
    }
    if !seen_elements {
        return Err(GmshError::MissingSection {
            section: "$Elements",
            why: "",
        });
    }
    Ok(file)
}

fn mesh_format(r: &mut Reader<'_>) -> Result<(), GmshError> {
    let not_msh = |found: String| GmshError::NotMsh41 { found };
    match r.token() {
        None => return Err(not_msh("an empty file".into())),
        Some((tok, _)) if tok == b"$MeshFormat" => {}
        Some((tok, _)) => {
            return Err(not_msh(format!(
                "it starts with `{}`, not `$MeshFormat`",
                shown(tok)
            )))
        }
    }
    let (version, at) = r.need_token("the format version")?;
    if version != b"4.1" {
        return Err(not_msh(format!("MSH version {} ({at})", shown(version))));
    }
    let file_type = r.int("the file type (0 ASCII, 1 binary)")?;
    let (data_size, at) = r.need_token("the data size")?;
    match (file_type, data_size) {
        (0, _) => {}
        (1, b"8") => r.size_t = 8,
        (1, b"4") => r.size_t = 4,
        (1, other) => {
            return Err(GmshError::UnsupportedBinary {
                what: format!("data size {} ({at})", shown(other)),
            })
        }
        (t, _) => return Err(r.parse_error(at, format!("file type {t}: expected 0 or 1"))),
    }
    if file_type == 1 {
        r.next_line();
        let b = r.take_bytes(4, "the binary int 1")?;
        match i32::from_le_bytes(b.try_into().expect("4 bytes")) {
            1 => {}
            0x0100_0000 => {
                return Err(GmshError::UnsupportedBinary {
                    what: "big-endian".into(),
                })
            }
            x => {
                return Err(GmshError::UnsupportedBinary {
                    what: format!("the binary int is {x}, not 1"),
                })
            }
        }
        r.binary_file = true;
    }
    r.end("$EndMeshFormat")
}

fn physical_names(r: &mut Reader<'_>, file: &mut File) -> Result<(), GmshError> {
    let n = r.count("the number of physical names")?;
    for _ in 0..n {
        let dim = r.int("a physical dimension")?;
        let tag = r.int("a physical tag")?;
        r.skip_space();
        let at = r.here();
        let rest = &r.data[r.pos..];
        if rest.first() != Some(&b'"') {
            let tok = r.token().map_or(&b""[..], |t| t.0);
            return Err(r.bad_token(at, "a quoted physical name", tok));
        }
        let Some(len) = rest[1..].iter().position(|&b| b == b'"' || b == b'\n') else {
            return Err(r.truncated("the closing quote of a physical name"));
        };
        if rest[1 + len] == b'\n' {
            return Err(r.parse_error(at, "a physical name without its closing quote".into()));
        }
        let name = String::from_utf8_lossy(&rest[1..1 + len]).into_owned();
        r.pos += len + 2;
        file.names.insert((dim, tag), name);
    }
    r.end("$EndPhysicalNames")
}

fn entities(r: &mut Reader<'_>, file: &mut File) -> Result<(), GmshError> {
    let mut counts = [0usize; 4];
    for (d, c) in counts.iter_mut().enumerate() {
        *c = r.count(
            [
                "the number of points",
                "the number of curves",
                "the number of surfaces",
                "the number of volumes",
            ][d],
        )?;
    }
    let mut map = HashMap::new();
    for (dim, &count) in counts.iter().enumerate() {
        for _ in 0..count {
            let tag = r.int("an entity tag")?;
            let bounds = if dim == 0 { 3 } else { 6 };
            for _ in 0..bounds {
                r.float("an entity coordinate")?;
            }
            let n = r.count("the number of physical tags")?;
            let mut phys = Vec::with_capacity(r.capacity(n, 1));
            for _ in 0..n {
                phys.push(r.int("a physical tag")?);
            }
            if dim > 0 {
                let nb = r.count("the number of bounding entities")?;
                for _ in 0..nb {
                    r.int("a bounding entity tag")?;
                }
            }
            map.insert((dim as i32, tag), phys);
        }
    }
    file.entities = Some(map);
    r.end("$EndEntities")
}

fn nodes(r: &mut Reader<'_>, file: &mut File) -> Result<(), GmshError> {
    if file.tags.is_some() {
        return Err(r.parse_error(r.at(), "a second $Nodes section".into()));
    }
    let blocks = r.count("the number of node blocks")?;
    let header_at = r.here();
    let total = r.count("the number of nodes")?;
    r.size("the smallest node tag")?;
    r.size("the largest node tag")?;
    let mut tags: Vec<u64> = Vec::with_capacity(r.capacity(total, 2));
    file.nodes = Vec::with_capacity(r.capacity(total, 8));
    for _ in 0..blocks {
        let dim = r.int("a node block's entity dimension")?;
        r.int("a node block's entity tag")?;
        let at = r.here();
        let parametric = r.int("a node block's parametric flag")?;
        let n = r.count("the number of nodes in a block")?;
        let extra = match (parametric, dim) {
            (0, _) => 0,
            (1, 0..=3) => dim as usize,
            _ => {
                return Err(r.parse_error(
                    at,
                    format!("parametric flag {parametric} for an entity of dimension {dim}"),
                ))
            }
        };
        if n > total - tags.len() {
            return Err(r.parse_error(
                at,
                format!("the blocks hold more than the {total} nodes of the header"),
            ));
        }
        for _ in 0..n {
            tags.push(r.size("a node tag")?);
        }
        for _ in 0..n {
            let x = r.float("a node's x")?;
            let y = r.float("a node's y")?;
            let z = r.float("a node's z")?;
            for _ in 0..extra {
                r.float("a node's parametric coordinate")?;
            }
            file.nodes.push([x, y, z]);
        }
    }
    if tags.len() != total {
        return Err(r.parse_error(
            header_at,
            format!(
                "the header says {total} nodes, the blocks hold {}",
                tags.len()
            ),
        ));
    }
    r.end("$EndNodes")?;
    file.tags = Some(TagMap::new(&tags)?);
    Ok(())
}

fn elements(r: &mut Reader<'_>, file: &mut File) -> Result<(), GmshError> {
    if !file.blocks.is_empty() {
        return Err(r.parse_error(r.at(), "a second $Elements section".into()));
    }
    let blocks = r.count("the number of element blocks")?;
    let header_at = r.here();
    let total = r.count("the number of elements")?;
    r.size("the smallest element tag")?;
    r.size("the largest element tag")?;
    let tags = file.tags.take().expect("checked by the caller");
    let mut read = 0usize;
    let mut conn = [0usize; 4];
    for _ in 0..blocks {
        let at = r.here();
        let dim = r.int("an element block's entity dimension")?;
        let entity = r.int("an element block's entity tag")?;
        let gmsh_type = r.int("an element type")?;
        let n = r.count("the number of elements in a block")?;
        if let Some(entities) = &file.entities {
            if !entities.contains_key(&(dim, entity)) {
                return Err(GmshError::UnknownEntity { at, dim, entity });
            }
        }
        let Some((kind, kind_dim, nodes)) = supported(gmsh_type) else {
            return Err(GmshError::UnsupportedElement {
                gmsh_type,
                name: element_name(gmsh_type),
                section: "$Elements",
                at,
                dim,
                entity,
                groups: file.groups_of(dim, entity),
            });
        };
        if kind_dim != dim {
            return Err(r.parse_error(
                at,
                format!(
                    "a block of {}s (dimension {kind_dim}) in an entity of dimension {dim}",
                    element_name(gmsh_type)
                ),
            ));
        }
        if n > total - read {
            return Err(r.parse_error(
                at,
                format!("the blocks hold more than the {total} elements of the header"),
            ));
        }
        read += n;
        let first = match kind {
            Kind::Point => file.points.len(),
            Kind::Line => file.lines.len(),
            Kind::Triangle => file.triangles.len(),
            Kind::Cubic => file.cubics.len(),
        };
        for _ in 0..n {
            let el_at = r.here();
            let element = r.size("an element tag")?;
            for c in conn.iter_mut().take(nodes) {
                let tag = r.size("a node tag of an element")?;
                *c = tags.get(tag).ok_or_else(|| GmshError::UnknownNode {
                    tag,
                    element,
                    at: el_at,
                    groups: file.groups_of(dim, entity),
                })?;
            }
            match kind {
                Kind::Point => file.points.push(conn[0]),
                Kind::Line => file.lines.push([conn[0], conn[1]]),
                Kind::Triangle => file.triangles.push([conn[0], conn[1], conn[2]]),
                // Gmsh: end, end, interior near the first end, interior near the second
                Kind::Cubic => file.cubics.push([conn[0], conn[2], conn[3], conn[1]]),
            }
        }
        file.blocks.push(Block {
            dim,
            entity,
            gmsh_type,
            kind,
            first,
            count: n,
            at,
        });
    }
    file.tags = Some(tags);
    if read != total {
        return Err(r.parse_error(
            header_at,
            format!("the header says {total} elements, the blocks hold {read}"),
        ));
    }
    r.end("$EndElements")
}

// ---- physical groups → named sets --------------------------------------------------------------

/// The mesh as read, before it becomes a [`Mesh`]: nodes renumbered in file order, cells, and
/// the physical groups as named sets (in the order of the groups' (dimension, tag)).
#[derive(Default)]
struct Read {
    nodes: Vec<[f64; 3]>,
    triangles: Vec<[usize; 3]>,
    segments: Vec<[usize; 2]>,
    cubics: Vec<[usize; 4]>,
    node_sets: Vec<(String, Vec<usize>)>,
    edge_sets: Vec<(String, Vec<[usize; 2]>)>,
    cell_sets: Vec<(String, CellKind, Vec<usize>)>,
}

fn build(file: File) -> Result<Read, GmshError> {
    let two_d = !file.triangles.is_empty();
    if !two_d && file.lines.is_empty() && file.cubics.is_empty() {
        return Err(GmshError::NoCells);
    }
    let block_groups = |b: &Block| -> Vec<(i32, i32)> {
        file.entities
            .as_ref()
            .and_then(|e| e.get(&(b.dim, b.entity)))
            .map(|t| t.iter().map(|&t| (b.dim, t)).collect())
            .unwrap_or_default()
    };

    // the blocks of every group, and a clash of names before any work
    let mut by_name: HashMap<String, (i32, i32)> = HashMap::new();
    let mut groups: BTreeMap<(i32, i32), Vec<usize>> = BTreeMap::new();
    for (i, b) in file.blocks.iter().enumerate() {
        for key in block_groups(b) {
            let name = file.group_name(key.0, key.1);
            match by_name.get(&name) {
                Some(&first) if first != key => {
                    return Err(GmshError::DuplicateGroupName {
                        name,
                        first,
                        second: key,
                    })
                }
                Some(_) => {}
                None => {
                    by_name.insert(name, key);
                }
            }
            groups.entry(key).or_default().push(i);
        }
    }

    // which lines and points are kept (in a 2-D mesh, only those of a group)
    let mut keep_line = vec![!two_d; file.lines.len()];
    let mut keep_point = vec![false; file.points.len()];
    for b in &file.blocks {
        let grouped = !block_groups(b).is_empty();
        match b.kind {
            Kind::Line if grouped => keep_line[b.first..b.first + b.count].fill(true),
            Kind::Point if grouped => keep_point[b.first..b.first + b.count].fill(true),
            Kind::Cubic if two_d && grouped => {
                return Err(GmshError::IncompatibleElement {
                    gmsh_type: b.gmsh_type,
                    name: element_name(b.gmsh_type),
                    at: b.at,
                    dim: b.dim,
                    entity: b.entity,
                    groups: file.groups_of(b.dim, b.entity),
                })
            }
            _ => {}
        }
    }

    // the nodes in use, renumbered in file order
    let mut new_index = vec![usize::MAX; file.nodes.len()];
    {
        let mut mark = |n: usize| new_index[n] = 0;
        file.triangles.iter().flatten().for_each(|&n| mark(n));
        if !two_d {
            file.cubics.iter().flatten().for_each(|&n| mark(n));
        }
        for (l, _) in file.lines.iter().zip(&keep_line).filter(|(_, &k)| k) {
            l.iter().for_each(|&n| mark(n));
        }
        for (&p, _) in file.points.iter().zip(&keep_point).filter(|(_, &k)| k) {
            mark(p);
        }
    }
    let File {
        names,
        nodes: file_nodes,
        mut points,
        lines,
        mut triangles,
        mut cubics,
        blocks,
        ..
    } = file;
    let group_name = |dim: i32, tag: i32| {
        names
            .get(&(dim, tag))
            .cloned()
            .unwrap_or_else(|| format!("{dim}:{tag}"))
    };
    let mut nodes = Vec::with_capacity(file_nodes.len());
    for (i, slot) in new_index.iter_mut().enumerate() {
        if *slot == 0 {
            *slot = nodes.len();
            nodes.push(file_nodes[i]);
        }
    }
    drop(file_nodes);
    let re = |n: &mut usize| *n = new_index[*n];
    triangles.iter_mut().flatten().for_each(re);
    points.iter_mut().for_each(re);
    if two_d {
        cubics = Vec::new();
    } else {
        cubics.iter_mut().flatten().for_each(re);
    }
    let mut line_index = vec![usize::MAX; lines.len()];
    let mut segments = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        if keep_line[i] {
            line_index[i] = segments.len();
            segments.push(l.map(|n| new_index[n]));
        }
    }
    drop(lines);

    let mut mesh = Read::default();
    // node sets through a stamp per group: linear in the group's cells, no sorting of repeats
    let mut stamp = vec![0u32; nodes.len()];
    for (id, (&(dim, tag), block_ids)) in (1u32..).zip(&groups) {
        let name = group_name(dim, tag);
        let mut set = Vec::new();
        let mut add = |n: usize| {
            if stamp[n] != id {
                stamp[n] = id;
                set.push(n);
            }
        };
        let (mut tris, mut segs, mut cubs, mut edges) = (vec![], vec![], vec![], vec![]);
        for &i in block_ids {
            let b = &blocks[i];
            let range = b.first..b.first + b.count;
            match b.kind {
                Kind::Point => points[range].iter().for_each(|&p| add(p)),
                Kind::Triangle => {
                    triangles[range.clone()]
                        .iter()
                        .flatten()
                        .for_each(|&n| add(n));
                    tris.extend(range);
                }
                Kind::Line => {
                    for &s in &line_index[range] {
                        segments[s].iter().for_each(|&n| add(n));
                        segs.push(s);
                        if two_d {
                            edges.push(segments[s]);
                        }
                    }
                }
                Kind::Cubic => {
                    cubics[range.clone()].iter().flatten().for_each(|&n| add(n));
                    cubs.extend(range);
                }
            }
        }
        if set.is_empty() {
            continue;
        }
        if set.len() > nodes.len() / 16 {
            set = (0..nodes.len()).filter(|&n| stamp[n] == id).collect();
        } else {
            set.sort_unstable();
        }
        mesh.node_sets.push((name.clone(), set));
        if !edges.is_empty() {
            mesh.edge_sets.push((name.clone(), edges));
        }
        let cells = match (tris.is_empty(), segs.is_empty(), cubs.is_empty()) {
            (false, true, true) => Some((CellKind::Triangle, tris)),
            (true, false, true) => Some((CellKind::Segment, segs)),
            (true, true, false) => Some((CellKind::Cubic, cubs)),
            (true, true, true) => None,
            _ => return Err(GmshError::MixedGroup { name }),
        };
        if let Some((kind, mut cells)) = cells {
            cells.sort_unstable();
            cells.dedup();
            mesh.cell_sets.push((name, kind, cells));
        }
    }
    mesh.nodes = nodes;
    mesh.triangles = triangles;
    mesh.segments = segments;
    mesh.cubics = cubics;
    Ok(mesh)
}

impl Read {
    fn into_mesh(self) -> Result<Mesh<f64>, GmshError> {
        let mut mesh = Mesh::new(
            self.nodes
                .into_iter()
                .map(|[x, y, z]| Vector3::new(x, y, z))
                .collect(),
        );
        mesh.triangles = self.triangles;
        mesh.segments = self.segments;
        mesh.cubics = self.cubics;
        for (name, nodes) in self.node_sets {
            mesh.add_node_set(&name, nodes)?;
        }
        for (name, edges) in self.edge_sets {
            mesh.add_edge_set(&name, edges)?;
        }
        for (name, kind, cells) in self.cell_sets {
            mesh.add_cell_set(&name, kind, cells)?;
        }
        Ok(mesh)
    }
}

/// Parses the bytes of a Gmsh MSH 4.1 file (ASCII or binary) into a [`Mesh`] whose named sets
/// are the file's physical groups (see the [module documentation](self) for which sets each group
/// gives). The mesh is not validated: call [`Mesh::validate`].
pub fn parse(bytes: &[u8]) -> Result<Mesh<f64>, GmshError> {
    build(read_file(bytes)?)?.into_mesh()
}

/// Reads a Gmsh MSH 4.1 file (ASCII or binary) into a [`Mesh`]: [`parse`] of the file's bytes.
pub fn read(path: impl AsRef<Path>) -> Result<Mesh<f64>, GmshError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| GmshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let file = read_file(&bytes)?;
    drop(bytes); // the file's bytes go before the mesh is built: a lower peak
    build(file)?.into_mesh()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_parse_strictly() {
        assert_eq!(parse_u64(b"0"), Some(0));
        assert_eq!(parse_u64(b"18446744073709551615"), Some(u64::MAX));
        assert_eq!(parse_u64(b"18446744073709551616"), None);
        assert_eq!(parse_u64(b"1e3"), None);
        assert_eq!(parse_u64(b""), None);
        assert_eq!(parse_i32(b"-2147483648"), Some(i32::MIN));
        assert_eq!(parse_i32(b"2147483648"), None);
        assert_eq!(parse_i32(b"-"), None);
    }

    #[test]
    fn sparse_tags_map_both_ways() {
        let dense = TagMap::new(&[5, 3, 9]).unwrap();
        let sparse = TagMap::new(&[5, 3, 1 << 40]).unwrap();
        assert!(matches!(dense, TagMap::Dense(_)));
        assert!(matches!(sparse, TagMap::Sparse(_)));
        assert_eq!(dense.get(3), Some(1));
        assert_eq!(dense.get(4), None);
        assert_eq!(dense.get(u64::MAX), None);
        assert_eq!(sparse.get(1 << 40), Some(2));
        assert!(matches!(
            TagMap::new(&[2, 2]),
            Err(GmshError::DuplicateNode { tag: 2 })
        ));
    }
}
