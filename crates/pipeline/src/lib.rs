//! stancelab-pipeline: one measured trial through stancelab, the same way in the CLI, the
//! WebAssembly module and the diagnosis.
//!
//! 1. [`prepare`]: stance and instants, the foot frame of seed 000_fd93c816cbd773c1.txt
//!    Fig. 3 (markers or footprint), region masks, a parametric sole of the subject's size, and
//!    the loads (force plate or maps) that drive it. Independent of the model.
//! 2. [`PreparedTrial::simulate`]: the load-driven stance of the sole under a [`ModelConfig`],
//!    rasterised onto the measured grid at the measured frame times ([`rasterise_stance`]).
//! 3. [`PreparedTrial::compare`]: seed 000's metrics ([`StanceComparison`]).
//!
//! Pure Rust, no I/O; builds for `wasm32-unknown-unknown`.

mod document;
mod effects;
mod error;
mod markers;
mod model;
mod prepare;
mod rasterise;
mod summary;

pub use document::{group_label, ComparisonDocument, TrialIdentity};
pub use effects::{
    Effects, GeometryOffset, NonlinearStiffness, RegionalMultipliers, SensorBlur, SensorSaturation,
    ThicknessStiffness, ToeFlexion, NONLINEAR_REFERENCE_DEPTH_M,
};
pub use error::{Cause, PipelineError};
pub use model::{ModelConfig, DEFAULT_STIFFNESS_PA_PER_M};
pub use prepare::{prepare, Drive, PrepareOptions, PreparedTrial, Registration};
pub use rasterise::{rasterise_stance, time_bracket};
pub use summary::{
    FootMarkerNames, MarkerSummary, PlateSummary, PressureSummary, SummaryError, TrialSummary,
};

use stancelab_compare::{CompareOptions, Comparison, MapSeries, StanceComparison};
use stancelab_core::solve::{simulate_load_driven, LoadDrivenOptions, StanceResult};

use crate::error::AtStage;

/// A simulated stance and its maps on the measured grid.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The load-driven stance (element forces kept).
    pub result: StanceResult,
    /// Simulated maps on the measured grid, at the measured frame times (Pa).
    pub simulated: MapSeries,
}

impl PreparedTrial {
    /// Simulates the stance under `model` and rasterises it onto the measured grid.
    ///
    /// # Errors
    /// [`PipelineError`] for a model that cannot be built or loads the solver refuses.
    pub fn simulate(&self, model: &ModelConfig) -> Result<Simulation, PipelineError> {
        let contact = model.contact_model(&self.sole, &self.elements)?;
        let hinge = self.sole.hinge();
        let result = simulate_load_driven(
            &contact,
            &self.elements,
            Some(&hinge),
            &model.effects.loads(&self.loads),
            &LoadDrivenOptions::default(),
            true,
        )
        .at("simulating the stance")?;
        let mut simulated = rasterise_stance(
            &self.sole,
            &result,
            &self.grid,
            &self.measured,
            &self.times_s,
        )?;
        model.effects.apply_sensor(&mut simulated);
        Ok(Simulation { result, simulated })
    }

    /// Seed 000's comparison of `simulation` with the measured maps.
    ///
    /// # Errors
    /// [`PipelineError`] when the simulated maps are not on the measured grid or a metric fails.
    pub fn compare(&self, simulation: &Simulation) -> Result<StanceComparison, PipelineError> {
        Comparison {
            measured: &self.measured,
            simulated: &simulation.simulated,
            masks: &self.masks,
            frame: &self.frame,
            dims: &self.dims,
            stance: &self.stance,
            instants: &self.instants,
        }
        .run(&CompareOptions::default())
        .at("comparing")
    }
}
