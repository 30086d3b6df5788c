//! stancelab-ankle: tibiotalar cartilage contact pressure over stance with the extended
//! discrete element method (EDEM, the talus tracks its translation) and classic DEM
//! (seed 002_e0727bf93a70e9fa.txt).
//!
//! Pure Rust, no I/O: callers pass bytes in. SI units inside (m, N, Pa, rad). Frames: the ankle
//! frame of [`geometry`] (x anterior, y medial, z superior, ankle axis +y).

pub mod bones;
pub mod bvh;
pub mod curve;
pub mod cylinder_fit;
pub mod equilibrium;
pub mod error;
pub mod geometry;
pub mod ligaments;
pub mod material;
mod remesh;
pub mod sensitivity;
pub mod simulate;
pub mod springs;
pub mod sto;

pub use bones::{AxisSource, BoneImport, BoneReport, JointFrames};
pub use curve::{default_stance, parse_curve_csv, StancePoint};
pub use cylinder_fit::{fit_cylinder, CylinderFit};
pub use error::AnkleError;
pub use geometry::{AnkleGeometry, Depression, ParametricAnkle};
pub use material::Cartilage;
pub use sensitivity::{sensitivity, SensitivityGrid, SensitivityRun, SensitivitySurface};
pub use simulate::{
    AnkleConfig, AnkleModel, ContactModel, ForceFrame, PointSummary, StanceSolution,
};
pub use sto::parse_joint_reaction_sto;
