//! stancelab-meshio: surface meshes and foot poses from bytes, for the stancelab solvers.
//!
//! No file I/O: callers (the CLI, the wasm front end) pass the file's bytes and its name.
//!
//! # Meshes
//! [`read_mesh`] reads STL (binary and ASCII), Wavefront OBJ, VTK XML PolyData (`.vtp`, as
//! OpenSim ships bones) and legacy ASCII VTK POLYDATA, and returns a
//! [`stancelab_core::geometry::TriMesh`] in metres that has passed `TriMesh::validate`:
//! - polygons are triangulated (quads split along the diagonal that keeps both halves facing
//!   like the quad; larger polygons fanned), triangle strips unrolled;
//! - STL corners are welded by exact coordinate match, so shared edges are shared and the
//!   manifold check means something;
//! - the unit is given, declared by the file (`# units: mm`), or detected from the extent
//!   (a foot or bone is 0.01-0.5 m across; 10-500 file units means millimetres), and a given
//!   unit that makes the mesh implausible (a 270 m foot) is an error that names the unit that fits;
//! - every error names the file and the line, facet, face or cell.
//!
//! [`write_stl_binary`], [`write_stl_ascii`] and [`write_obj`] write meshes for the CLI and for
//! peer scripts (OpenSim).
//!
//! # Crates
//! `quick-xml` (XML tokens), `base64` and `miniz_oxide` (binary and zlib-compressed VTK arrays):
//! well kept, pure Rust, wasm32-ready. STL and OBJ are parsed here rather than with `stl_io` or
//! `tobj`, and VTK arrays rather than with `vtkio`; the module docs of [`stl`], [`obj`] and
//! [`vtp`] say why (misdetected binary STL, errors without line numbers, a release candidate
//! with input-reachable `unwrap`s).
//!
//! # Poses
//! [`read_poses`] parses the `--poses` CSV of `stancelab contact`: time, position and
//! orientation quaternion of the foot per frame, optionally its velocities. Lab frame: ground
//! plane z = 0, z up; SI units.

pub mod error;
pub mod import;
pub mod obj;
pub mod poses;
mod raw;
pub mod stl;
mod text;
pub mod units;
mod vtk_legacy;
pub mod vtp;
mod vtp_data;
mod weld;

pub use error::{MeshIoError, MeshIoErrorKind, SourceElement, UnitAlternative};
pub use import::{detect_format, read_mesh, read_mesh_with, ImportedMesh, MeshFormat, ReadOptions};
pub use obj::write_obj;
pub use poses::{read_poses, PoseError, PoseRow, Poses};
pub use raw::{MAX_TRIANGLES, MAX_VERTICES};
pub use stl::{write_stl_ascii, write_stl_binary};
pub use units::{LengthUnit, Units, UnitsDecision};
pub use vtp_data::MAX_ARRAY_BYTES;
