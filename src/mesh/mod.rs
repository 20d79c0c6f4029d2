//! Meshes with named sets (temporary: only the Gmsh reader until the mesh type lands).
pub mod gmsh;
