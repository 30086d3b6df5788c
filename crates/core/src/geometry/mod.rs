//! Surfaces in contact: triangle meshes, contact elements, the parametric foot sole.

pub mod elements;
pub mod footprint;
pub mod mesh;
pub mod primitives;
pub mod sole;

pub use elements::{Cluster, ContactElements};
pub use mesh::TriMesh;
pub use sole::{OutlineWarp, Region, ReliefMap, Segment, Side, SoleMesh, SoleParams, Subarea};
