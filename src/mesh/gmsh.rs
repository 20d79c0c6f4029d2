//! Gmsh MSH 4.1 files → [`super::Mesh`] with physical groups as named sets (being written).
