//! Why a trial could not be prepared, simulated or compared.

use std::fmt;

use stancelab_compare::CompareError;
use stancelab_core::raster::RasterError;
use stancelab_core::{InputError, MeshError};
use stancelab_trial::TrialError;
use thiserror::Error;

/// The error of a step below the pipeline, each saying what was wrong and how to fix it.
#[derive(Debug, Clone)]
pub enum Cause {
    /// Stance, registration, masks or metrics.
    Compare(CompareError),
    /// The measured recording.
    Trial(TrialError),
    /// Model parameters, loads or sole size.
    Input(InputError),
    /// Contact geometry.
    Mesh(MeshError),
    /// Rasterising the simulation onto the sensor grid.
    Raster(RasterError),
}

impl fmt::Display for Cause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Compare(e) => e.fmt(f),
            Self::Trial(e) => e.fmt(f),
            Self::Input(e) => e.fmt(f),
            Self::Mesh(e) => e.fmt(f),
            Self::Raster(e) => e.fmt(f),
        }
    }
}

macro_rules! cause_from {
    ($($variant:ident($error:ty)),*) => {$(
        impl From<$error> for Cause {
            fn from(e: $error) -> Self {
                Self::$variant(e)
            }
        }
    )*};
}
cause_from!(
    Compare(CompareError),
    Trial(TrialError),
    Input(InputError),
    Mesh(MeshError),
    Raster(RasterError)
);

/// Errors of [`crate::prepare`], [`crate::PreparedTrial::simulate`] and
/// [`crate::PreparedTrial::compare`].
#[derive(Debug, Clone, Error)]
pub enum PipelineError {
    /// The trial has no pressure recording.
    #[error("the trial holds no pressure recording to compare with; import one (Tekscan .asf, .npy, .csv, or a bundle with pressure)")]
    NoPressure,
    /// No stance both starts and ends inside the recording.
    #[error("no complete stance in the measured total load ({found} found, none both starting and ending inside the recording); record a whole stance or choose one by index")]
    NoCompleteStance {
        /// Stances found (all partial).
        found: usize,
    },
    /// A footprint whose prepared frames hold more values than the host allows.
    #[error("the stance and its margin span {frames} frames of {cells} cells, more than the {limit} values ({max_frames} frames of this grid) that can be prepared here; choose a stance that ends sooner or compare this one with the native stancelab CLI")]
    TooLarge {
        /// Prepared frames the stance needs.
        frames: usize,
        /// Cells per frame.
        cells: usize,
        /// The limit on frames x cells.
        limit: usize,
        /// The most frames of this grid within the limit.
        max_frames: usize,
    },
    /// A stance index past the stances found.
    #[error(
        "stance {requested} was asked for but {found} stances were found (one per footprint, indices 0-based)"
    )]
    StanceIndex {
        /// The requested index.
        requested: usize,
        /// Stances found.
        found: usize,
    },
    /// Force-plate drive was asked for but no plate can drive this stance.
    #[error(
        "no force plate can drive this stance ({reason}); drive it by the pressure maps instead"
    )]
    NoForcePlate {
        /// Why the plate cannot be used.
        reason: String,
    },
    /// A model configuration that cannot be built.
    #[error("model: {reason}")]
    Model {
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// [`crate::NonlinearStiffness`] on a law other than the linear one, which it extends.
    #[error("model: nonlinear-stiffness extends the linear spring-damper law (seed 000 eq. 1), not this model's law; set the model's law to the linear one to use it")]
    NonlinearNeedsLinearLaw,
    /// A step failed.
    #[error("{stage}: {cause}")]
    Step {
        /// What the pipeline was doing.
        stage: String,
        /// Why it failed.
        cause: Box<Cause>,
    },
}

/// Attaches the pipeline stage to a step's error.
pub(crate) trait AtStage<T> {
    fn at(self, stage: &str) -> Result<T, PipelineError>;
}

impl<T, E: Into<Cause>> AtStage<T> for Result<T, E> {
    fn at(self, stage: &str) -> Result<T, PipelineError> {
        self.map_err(|e| PipelineError::Step {
            stage: stage.to_owned(),
            cause: Box::new(e.into()),
        })
    }
}
