//! The stancelab results document: one simulated stance of one trial, with the measurement it
//! is compared with, as one versioned JSON document (format `stancelab-results`, version 1) for
//! viewers outside the browser page, such as the Python companion in `companion/`.
//!
//! `RESULTS.md` beside this crate's manifest is the schema. Everything is SI (m, s, N, Pa,
//! rad); arrays follow the README's conventions (flat meshes, row-major maps).
//!
//! Pure Rust, no I/O: [`document_from_pipeline`] takes the pipeline's prepared trial and
//! simulation ([`build_document`] the pieces), the CLI's `stancelab export` writes the JSON.

mod ankle_section;
mod build;
mod document;
mod error;
mod pipeline;
mod read;
mod sole_section;

pub use ankle_section::ankle_section;
pub use build::{build_document, ResultsInput, DEFAULT_MAX_FRAMES};
pub use document::{
    AnkleSection, ForceTrack, GridPlacement, InstantEntry, MapsSection, ModelSection, PoseTracks,
    ResultsDocument, SegmentTrack, SimulationSection, SoleSection, TrialSection, Units, FORMAT,
    VERSION,
};
pub use error::ResultsError;
pub use pipeline::document_from_pipeline;
pub use read::{check_ankle, read_document, ReadError};
pub use sole_section::{sole_section, SEGMENTS};
