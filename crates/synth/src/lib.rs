//! stancelab-synth: synthetic measured trials whose truth is known.
//!
//! A [`TruthModel`] (foot, contact law and stiffness map, walking loads, [`SensorModel`]) is
//! simulated with the core's load-driven stance, rasterised onto the sensor grid, resampled to
//! the sensor rate and read through the sensor's imperfections; [`synthesize`] returns the
//! measured [`stancelab_trial::Trial`] and, separately, the [`Truth`] ([`truth_json`]).
//! [`generate_cohort`] draws the healthy and diabetic neuropathic cohorts of seed
//! 000_fd93c816cbd773c1.txt (Table 1 foot sizes; diabetic forefoot stiffer, less dissipative).
//!
//! Pure Rust, no I/O: bytes come out of [`stancelab_trial::write_bundle`] and [`truth_json`]; it
//! builds for `wasm32-unknown-unknown`. SI units inside (m, N, Pa, s, Hz).
//!
//! # Conventions
//! - Lab frame: the walking stance's ([`stancelab_core::gait::WalkingStance::load_frames`]):
//!   z up, ground z = 0, the flat foot's heel at the origin, its long axis along +x.
//! - Sensor grid: [`stancelab_core::raster::SensorGrid`]'s (grid-local x along columns, y
//!   along rows, origin at the outer corner of cell (0, 0), rotated by `angle_rad` then
//!   translated by `origin_m` into the lab). Maps are row-major `frames x rows x cols`, Pa.
//! - Times: the trial's clock starts at the truth's initial contact (t = 0); pressure frames at
//!   `k / rate_hz`, the force plate and markers at the simulated frames.
//! - Nothing of the truth model (law, stiffness, dissipation, sensor corruption) is written into
//!   the trial; the trial holds what a lab measures (subject size and mass, side, pressure,
//!   plate, markers, events).
//!
//! # Example
//! ```
//! use stancelab_synth::{synthesize, truth_json, TruthModel};
//!
//! let (trial, truth) = synthesize(&TruthModel::healthy_default(), 42)?;
//! let bundle = stancelab_trial::write_bundle(&trial)?; // the measured trial
//! let json = truth_json(&truth); // kept apart
//! assert!(truth.noiseless.peaks.foot_pa > 0.0 && !bundle.is_empty() && !json.is_empty());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod cohort;
pub mod error;
mod record;
mod recording;
pub mod rng;
pub mod sensor;
pub mod subarea;
mod synthesize;
pub mod truth;

pub use cohort::{
    generate_cohort, CohortMember, CohortOptions, FootSize, GroupPeaks, DIABETIC_FOOT,
    DIABETIC_PEAKS, HEALTHY_FOOT, HEALTHY_PEAKS,
};
pub use error::SynthError;
pub use recording::{
    lengthen_recording, two_step_walkway, walkway, WalkwayStep, WALKWAY_LANDING_FRACTION,
    WALKWAY_STEP_LENGTH_M, WALKWAY_STEP_WIDTH_M,
};
pub use rng::Rng;
pub use sensor::SensorModel;
pub use subarea::{Subarea, SubareaPeaks};
pub use synthesize::{
    synthesize, synthesize_detailed, synthesize_hidden, truth_json, MapSummary, RegionValues,
    Synthesis, Truth,
};
pub use truth::{
    FootTruth, HiddenEffects, RegionMultipliers, StiffnessMap, SubjectTruth, TruthModel,
};
