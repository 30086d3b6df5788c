//! Stance solvers: evaluate a frame, drive a stance by poses or by measured loads.

pub mod effects;
pub mod element_forces;
pub mod frame;
pub mod load_driven;
pub mod pose_driven;
pub mod sole_stance;

pub use effects::thickness_factors;
pub use element_forces::PerElement;
pub use frame::{evaluate_frame, ElementForces, FrameSummary, SegmentPoses};
pub use load_driven::{simulate_load_driven, LoadDrivenOptions, LoadFrame, TiltPivot};
pub use pose_driven::{simulate_pose_driven, ElementSeries, StanceFrame, StanceResult};
pub use sole_stance::simulate_sole_stance;
