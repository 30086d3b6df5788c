//! stancelab-trial: the trial data model, importers of measured data (from bytes), and the bundle format.
//!
//! Everything here is pure Rust over byte slices (no file I/O), so it builds for `wasm32-unknown-unknown`.
//! Inside, quantities are SI (m, m2, Pa, s, Hz); the units a file used are kept only as provenance.
//!
//! - [`model`]: [`Trial`] and what it holds ([`Subject`], [`StanceEvents`], [`Provenance`]).
//! - [`pressure`]: [`MeasuredPressure`] and its importers ([`import_pressure`]).
//! - [`bundle`]: the single-file `.stlb` bundle ([`write_bundle`], [`read_bundle`]); layout in `BUNDLE.md`.
//! - [`read`]: [`read_any`], the one reader of any supported file's bytes (pressure, bundle or kinetics).
//! - [`tables`]: the loads CSV that drives a stance and the pressure-image CSV of footprint fitting.
//! - [`kinetics`]: force plates and markers from OpenSim `.mot`/`.sto`/`.trc`/`.xml` and C3D
//!   ([`kinetics::read_c3d`], [`kinetics::read_mot`], [`kinetics::read_trc`]).
//!
//! # Example
//! ```
//! use stancelab_trial::{import_pressure, read_bundle, write_bundle, ImportOptions};
//!
//! // Two frames of a 1 x 2 grid, 5 mm pitch, in kPa (the stancelab pressure CSV; `NaN` would mask a cell).
//! let csv = "# rows: 1\n# cols: 2\n# pitch_mm: 5\n# rate_hz: 100\n# units: kPa\n0,100,300\n0.01,0,0\n";
//! let trial = import_pressure(csv.as_bytes(), "two.csv", &ImportOptions::default())?;
//! let insole = &trial.pressure[0];
//! // (100 + 300) kPa x 25 mm2 = 10 N, centroid 3/4 of the way from cell 0 to cell 1.
//! assert!((insole.total_force_n(0)? - 10.0).abs() < 1e-12);
//! let [x_m, _] = insole.load_centroid_m(0)?.expect("loaded");
//! assert!((x_m - 0.00625).abs() < 1e-15);
//! assert_eq!(read_bundle(&write_bundle(&trial)?)?, trial);
//! # Ok::<(), stancelab_trial::TrialError>(())
//! ```

pub mod bundle;
pub mod error;
pub mod kinetics;
pub mod model;
pub mod pressure;
pub mod read;
pub mod tables;

pub use bundle::{read_bundle, write_bundle};
pub use error::TrialError;
pub use model::{Provenance, Side, StanceEvents, Subject, SubjectGroup, Trial};
pub use pressure::{
    detect_format, import_pressure, write_pressure_csv, AnteriorDirection, GridPlacement,
    ImportOptions, MeasuredPressure, NpyOptions, PedarSensorMap, PressureFormat, PressureUnit,
    SensorLayout, SensorSite, DEFAULT_MAX_VALUES,
};
pub use read::{
    add_kinetics, read_any, read_kinetics, FileKind, KineticsParts, PitchMm, ReadError, ReadOptions,
};
pub use tables::{read_image_csv, read_loads_csv, ImageCsv, TableError};
