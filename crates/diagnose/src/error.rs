//! Why a calibration or diagnosis could not be made.

use stancelab_pipeline::PipelineError;
use thiserror::Error;

/// Errors of [`crate::calibrate()`] and [`crate::diagnose()`].
#[derive(Debug, Clone, Error)]
pub enum DiagnoseError {
    /// Preparing or simulating the trial failed.
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// The trial gives nothing to fit.
    #[error("{reason}")]
    Data {
        /// What is missing and how to get it.
        reason: String,
    },
    /// The stance has too few measured frames to split into fitted and held-out blocks.
    #[error("the stance has {frames} frames; calibration needs at least {needed} (record at a higher rate or choose a longer stance by its index)")]
    StanceTooShort {
        /// Frames in the stance.
        frames: usize,
        /// Frames needed.
        needed: usize,
    },
    /// Fitting the personal relief failed (a simulation on it failed, or it left the valid
    /// range); the stage is named so that `--sole generic` can be tried.
    #[error("fitting the personal relief: {0} (run with the generic sole to skip this stage)")]
    Shape(Box<DiagnoseError>),
    /// The optimiser was misused (a bug if it reaches a user).
    #[error("calibration: {reason}")]
    Fit {
        /// What went wrong.
        reason: String,
    },
}
