//! stancelab-compare: comparing simulated with measured plantar pressure the way seed
//! 000_fd93c816cbd773c1.txt (sections 2.3-2.4, Figures 3 and 5-7, Tables 1-2) does.
//!
//! The steps, each its own module:
//! 1. Stance: [`detect_stances`] finds stance intervals in a vertical force series (hysteresis threshold,
//!    minimum duration); [`detect_instants`] names IC (1 % of stance), LR (hindfoot force peak), MS (lowest
//!    foot markers, or the force valley without markers) and PO (forefoot force peak);
//!    [`find_footprints`] splits each stance in space when the plate held several feet (a walkway's
//!    left and right steps) and gives each foot its cells and its own stance.
//! 2. Registration: a [`FootFrame`] (origin at the projected calcaneus, anterior towards the middle of the
//!    metatarsal heads; Figure 3b) from markers, or from the footprint ([`register_from_footprint`]);
//!    when a recording does not say which foot, [`side_evidence`] reads it from the footprint's arch,
//!    an insole's toe box and the hallux, each cue a vote or an abstention, and takes the majority;
//!    [`artefact_lines`] finds the straight one-cell-wide runs a sensor trace makes and a foot cannot.
//! 3. Masks: [`RegionMasks`] split the sensor grid into hind-, mid- and forefoot by landmark projection
//!    (Figure 3a) and into ten fine regions.
//! 4. Metrics: [`Comparison::run`] gives per instant and area the peak pressure error (% of the maximal
//!    measured peak), the peak location errors (% of foot length and width), contact areas, and per area the
//!    pressure- and force-time integrals and series, plus the centre-of-pressure path and force RMSE.
//! 5. Study: [`Table2`], [`error_boxes`] (Figures 5-7) and [`study_tests`] (Wilcoxon signed-rank,
//!    Mann-Whitney U) over a cohort of [`CohortRecord`]s.
//!
//! # Conventions
//! - Everything is in the grid frame of the measured recording (see [`MapSeries`]): x along columns, y along
//!   rows, seen from above. Simulations are rasterised onto that grid by the caller (`core::raster`).
//! - Inside, SI (m, N, Pa, s). Result structs are reports and carry their units in field names:
//!   `_kpa`, `_mm`, `_cm2`, `_n`, `_pct`.
//! - Errors are simulated minus measured: positive = overestimate, anterior, medial.
//!
//! Pure Rust, no I/O; builds for `wasm32-unknown-unknown`.

mod artefacts;
mod error;
mod foot_frame;
mod footprints;
mod instants;
mod maps;
mod markers;
mod masks;
mod metrics;
mod rank_tests;
pub mod regional;
mod registration;
mod side;
mod stance;
mod study;

pub use artefacts::{artefact_lines, LineDirection, SensorLine, MIN_ARTEFACT_LINE_M};
pub use error::CompareError;
pub use foot_frame::{FootDimensions, FootFrame};
pub use footprints::{
    find_footprints, loaded_extent, Footprint, FootprintRegion, LOADED_FRACTION, MAX_FOOT_SPAN_M,
    MAX_FOOT_WIDTH_M, MIN_FOOT_WEIGHT_FRACTION, PATCH_GAP_M, REGION_MARGIN_M,
};
pub use instants::{
    detect_instants, Instant, InstantInputs, MidstanceMethod, PeakMethod, StanceInstants,
    MIN_INSTANT_GAP_FRACTION,
};
pub use maps::MapSeries;
pub use markers::{foot_frame_from_markers, foot_marker_height_m, lab_to_grid_m};
pub use masks::{
    Area, FloorLandmarks, RegionMasks, Subarea, HALLUX_SPLIT_FRACTION, HEADS_PROXIMAL_FRACTION,
    TOES_DISTAL_FRACTION,
};
pub use metrics::{
    AreaSeries, AreaStanceMetrics, CompareOptions, Comparison, CopPathError, InstantAreaMetrics,
    StanceComparison,
};
pub use rank_tests::{
    study_tests, ErrorQuantity, RankSumTest, SignedRankTest, StudyTests, TestOutcome,
    SIGNIFICANCE_LEVEL,
};
pub use regional::{area_force_series_n, CONTACT_THRESHOLD_PA};
pub use registration::{
    register_from_footprint, FootprintRegistration, FOOTPRINT_THRESHOLD_FRACTION,
    PROGRESSION_MIN_FRACTION, PROGRESSION_WINDOW,
};
pub use side::{
    arch_cue, hallux_cue, side_evidence, side_from_outline, toe_box_cue, SideCue, SideCueKind,
    SideEvidence, ARCH_BAND, ARCH_MIN_CONTACT_FRACTION, ARCH_MIN_OFFSET_CELLS,
    HALLUX_HEADS_FRACTION, HALLUX_MIN_OFFSET_CELLS, HALLUX_TOES_FRACTION,
    OUTLINE_MIN_MASKED_FRACTION, TOE_BOX_MIN_BULGE_CELLS,
};
pub use stance::{detect_stances, StanceInterval, StanceThresholds};
pub use stancelab_core::geometry::sole::FineRegion;
pub use study::{
    error_boxes, AbsErrorSummary, CohortRecord, ErrorBox, FiveNumber, Table2, Table2Row,
};
