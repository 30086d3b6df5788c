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

mod catalogue;
mod document;
mod effects;
mod error;
mod footprints;
mod markers;
mod model;
mod prepare;
mod rasterise;
mod steps;
mod summary;

pub use catalogue::{Effect, Param};
pub use document::{group_label, ComparisonDocument, TrialIdentity};
pub use effects::{
    Effects, GeometryOffset, NonlinearStiffness, RegionalMultipliers, SensorBlur, SensorSaturation,
    ThicknessStiffness, ToeFlexion, NONLINEAR_REFERENCE_DEPTH_M,
};
pub use error::{Cause, PipelineError};
pub use footprints::{footprint_summaries, FootprintSummary, SideSource};
pub use model::{ModelConfig, DEFAULT_STIFFNESS_PA_PER_M};
pub use prepare::{
    prepare, prepare_window, Drive, PrepareOptions, PreparedTrial, RecordingWindow, Registration,
};
pub use rasterise::rasterise_stance;
pub use steps::{choose_footprint, footprint_window};
pub use summary::{
    FootMarkerNames, MarkerSummary, PlateSummary, PressureSummary, SummaryError, TrialSummary,
};

use stancelab_compare::{CompareOptions, Comparison, MapSeries, StanceComparison};
use stancelab_core::geometry::{ContactElements, SoleMesh};
use stancelab_core::laws::ContactModel;
use stancelab_core::solve::{simulate_sole_stance, PerElement, StanceResult, TiltPivot};

use crate::error::AtStage;
use crate::rasterise::{rasterise_frames, Solved};

/// A simulated stance and its maps on the measured grid.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The load-driven stance (element forces kept).
    pub result: StanceResult,
    /// Simulated maps on the measured grid, at the measured frame times (Pa).
    pub simulated: MapSeries,
}

impl PreparedTrial {
    /// The load-driven stance of `sole` under `model` (the loads through the model's effects),
    /// keeping or dropping the per-element series.
    fn solve(
        &self,
        model: &ModelConfig,
        shaped: (&SoleMesh, &ContactElements),
        contact: &ContactModel,
        per_element: PerElement,
    ) -> Result<StanceResult, PipelineError> {
        let moved;
        let loads = if model.moves_landmarks() {
            moved = self.loads_on(shaped.0);
            &moved
        } else {
            self.loads()
        };
        simulate_sole_stance(
            contact,
            shaped.0,
            shaped.1,
            &model.effects.loads(loads),
            // The measured loads fix the tilt; turning it about the measured centre of pressure
            // keeps the loaded region where the plate measured it.
            TiltPivot::CentreOfPressure,
            per_element,
        )
        .at("simulating the stance")
    }

    /// Simulates the stance under `model` (on the prepared sole with the model's relief) and
    /// rasterises it onto the measured grid.
    ///
    /// # Errors
    /// [`PipelineError`] for a model that cannot be built or loads the solver refuses.
    pub fn simulate(&self, model: &ModelConfig) -> Result<Simulation, PipelineError> {
        let (sole, elements) = model.shaped_sole(self.sole(), self.elements())?;
        let contact = model.contact_model(&sole, &elements)?;
        let result = self.solve(model, (&sole, &elements), &contact, PerElement::Keep)?;
        let mut simulated =
            rasterise_stance(&sole, &result, self.grid(), self.measured(), self.times_s())?;
        model.effects.apply_sensor(&mut simulated);
        Ok(Simulation { result, simulated })
    }

    /// The simulated maps of `model` at the measured `frames` only (the other frames are
    /// zero), Pa, on the measured grid: [`PreparedTrial::simulate`]'s maps at those frames (to
    /// rounding), at about half the cost. The solver drops its per-element series and only the
    /// simulated frames around the requested ones are rasterised, their element forces
    /// recomputed from the solved kinematics ([`StanceResult::element_normal_forces`]). For
    /// calibration, which needs only the fitted frames.
    ///
    /// # Errors
    /// As [`PreparedTrial::simulate`].
    pub fn simulate_frames(
        &self,
        model: &ModelConfig,
        frames: &[usize],
    ) -> Result<MapSeries, PipelineError> {
        let (sole, elements) = model.shaped_sole(self.sole(), self.elements())?;
        let contact = model.contact_model(&sole, &elements)?;
        let result = self.solve(model, (&sole, &elements), &contact, PerElement::Drop)?;
        let solved = Solved {
            sole: &sole,
            elements: &elements,
            contact: &contact,
            result: &result,
        };
        let mut simulated = rasterise_frames(
            &solved,
            self.grid(),
            self.measured(),
            self.times_s(),
            frames,
        )?;
        model.effects.apply_sensor(&mut simulated);
        Ok(simulated)
    }

    /// Seed 000's comparison of `simulation` with the measured maps.
    ///
    /// # Errors
    /// [`PipelineError`] when the simulated maps are not on the measured grid or a metric fails.
    pub fn compare(&self, simulation: &Simulation) -> Result<StanceComparison, PipelineError> {
        self.compare_maps(&simulation.simulated)
    }

    /// [`PreparedTrial::compare`] of simulated maps alone (on the measured grid, at the
    /// measured frames): all the comparison reads of a simulation.
    ///
    /// # Errors
    /// [`PipelineError`] at step `comparing` when the maps do not match the measured ones.
    pub fn compare_maps(&self, simulated: &MapSeries) -> Result<StanceComparison, PipelineError> {
        Comparison {
            measured: self.measured(),
            simulated,
            masks: self.masks(),
            frame: self.frame(),
            dims: self.dims(),
            stance: self.stance(),
            instants: self.instants(),
        }
        .run(&CompareOptions::default())
        .at("comparing")
    }
}
