//! stancelab-diagnose: calibration and the discrepancy workflow (what a model is missing).
//!
//! - [`calibrate()`]: fit a trial's stiffness (and any catalogue effect's parameters) by
//!   bounded Levenberg-Marquardt ([`lm`]) on the pressure-map objective ([`objective`]), with
//!   standard errors from the Jacobian and the error on held-out frames.
//! - [`diagnose()`]: calibrate, locate significant disagreement (cluster-based permutation over
//!   sole x time, [`cluster`]), try each missing effect of the catalogue ([`Effect`]), keep the
//!   one that lowers the held-out error most if it passes the naming rule ([`NamingRule`]: a
//!   sign-flip test over the held-out blocks and a gain large against the residual above the
//!   noise floor estimated from the measured maps, [`noise`]), repeat; "no missing effect" and
//!   "unexplained" ([`Unexplained`]: above the floor, nothing in the catalogue explains it) are
//!   valid answers.
//!
//! Pure Rust, no I/O; builds for `wasm32-unknown-unknown`. Errors are pressure RMSE in kPa.

pub mod cache;
pub mod calibrate;
pub mod cluster;
mod diagnose;
pub mod error;
pub mod lm;
pub mod noise;
pub mod objective;
pub mod outline;
pub mod params;
mod report;
pub mod shape;
pub mod signatures;

pub use cache::Forward;
pub use calibrate::{calibrate, CalibrateOptions, Calibration, Estimate, StiffnessStart};
pub use diagnose::{
    diagnose, diagnose_with_progress, Candidate, DiagnoseOptions, Diagnosis, Evidence, NamingRule,
    Progress, Refit, SoleShape, Step, Unexplained, Withdrawal,
};
pub use error::DiagnoseError;
pub use objective::Objective;
pub use params::{Effect, Param};
pub use report::{DiagnosisReport, ReportedDiagnosis};
