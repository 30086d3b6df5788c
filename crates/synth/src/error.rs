//! Typed errors of the synthesiser; each says what was wrong and how to fix it.

use stancelab_core::raster::{RasterError, StanceRasterError};
use stancelab_core::{InputError, MeshError};
use stancelab_trial::TrialError;
use thiserror::Error;

/// Why a synthetic trial or cohort could not be made.
#[derive(Debug, Error)]
pub enum SynthError {
    /// A parameter of the truth model, sensor model or cohort is out of range.
    #[error("{name} = {value}: expected {expected}")]
    Parameter {
        /// Which parameter (path in the model, e.g. `sensor.rate_hz`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// The sole or contact model rejected the foot or law parameters.
    #[error("truth model: {0}")]
    Input(#[from] InputError),
    /// The generated sole mesh could not be bound to contact elements.
    #[error("sole mesh: {0}")]
    Mesh(#[from] MeshError),
    /// The sensor grid or an element force could not be rasterised.
    #[error("sensor grid: {0}")]
    Raster(#[from] RasterError),
    /// The produced trial failed its own validation (a bug: please report it with the seed).
    #[error("synthetic trial: {0}")]
    Trial(#[from] TrialError),
    /// The load-driven simulation returned no per-element series (a bug: please report it).
    #[error("the stance simulation returned no per-element forces")]
    NoElementSeries,
}

impl From<StanceRasterError> for SynthError {
    fn from(e: StanceRasterError) -> Self {
        match e {
            StanceRasterError::NoElementForces { .. } => Self::NoElementSeries,
            StanceRasterError::Frame { source, .. } => Self::Raster(source),
        }
    }
}

/// Shorthand for a [`SynthError::Parameter`].
pub(crate) fn parameter(name: &'static str, value: f64, expected: &'static str) -> SynthError {
    SynthError::Parameter {
        name,
        value,
        expected,
    }
}
