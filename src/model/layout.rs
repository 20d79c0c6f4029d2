//! How the nodes of a model carry their unknowns, and the names of the components a support
//! or a load acts on: shared by the builder and the problem it returns.

/// A displacement component of a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    /// x of a spatial model (triangles, bars).
    X,
    /// y of a spatial model.
    Y,
    /// z of a spatial model; the axial coordinate of a meridian.
    Z,
    /// The radius of a meridian (frusta, shell).
    R,
    /// The director rotation of a shell node.
    Rotation,
}

/// All three translations of a spatial model.
pub const XYZ: [Dof; 3] = [Dof::X, Dof::Y, Dof::Z];

/// How the nodes carry their unknowns: what the parts' element kinds share.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// (x, y, z) per node: membrane triangles and bars.
    Spatial,
    /// (r, z) per node: axisymmetric membrane frusta.
    Meridian,
    /// (u, w, α) per node — radial and axial displacement and the director rotation: the cubic
    /// shell of revolution (Larsen & Popov Eq. 18).
    Shell,
}

impl Layout {
    /// Unknowns per node.
    pub fn dofs_per_node(self) -> usize {
        match self {
            Layout::Spatial => 3,
            Layout::Meridian => 2,
            Layout::Shell => 3,
        }
    }

    /// The position of a component in a node's unknowns, if the layout has it.
    pub fn component(self, dof: Dof) -> Option<usize> {
        match (self, dof) {
            (Layout::Spatial, Dof::X) => Some(0),
            (Layout::Spatial, Dof::Y) => Some(1),
            (Layout::Spatial, Dof::Z) => Some(2),
            (Layout::Meridian, Dof::R) => Some(0),
            (Layout::Meridian, Dof::Z) => Some(1),
            (Layout::Shell, Dof::R) => Some(0),
            (Layout::Shell, Dof::Z) => Some(1),
            (Layout::Shell, Dof::Rotation) => Some(2),
            _ => None,
        }
    }

    /// The components of a node, in the layout's order.
    pub fn components(self) -> &'static [Dof] {
        match self {
            Layout::Spatial => &XYZ,
            Layout::Meridian => &[Dof::R, Dof::Z],
            Layout::Shell => &[Dof::R, Dof::Z, Dof::Rotation],
        }
    }
}
