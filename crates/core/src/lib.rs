//! stancelab-core: foot-ground contact laws, foot-sole geometry and stance solvers.
//!
//! Pure Rust: no JavaScript types and no I/O; callers pass numbers in and read numbers out.
//! SI units throughout (m, N, Pa, s).

pub mod error;
pub mod gait;
pub mod geometry;
pub mod laws;
pub mod pose;
pub mod raster;
pub mod solve;
pub mod text;

pub use error::{CoreError, InputError, MeshError};
pub use pose::{Hinge, Pose};
