//! Measured plantar pressure: the recording type and its importers (from bytes; no file I/O).
//!
//! [`import_pressure`] detects the format from the first bytes and the name and returns a [`Trial`] with one
//! [`MeasuredPressure`] per insole and a [`Provenance`](crate::Provenance) record.

mod asf;
mod csv;
pub mod frames;
mod geometry;
mod measured;
mod npy;
mod pedar;
mod sensor_map;
mod text;
mod units;

pub use csv::write_pressure_csv;
pub use geometry::{AnteriorDirection, GridPlacement, SensorLayout, SensorSite};
pub use measured::MeasuredPressure;
pub(crate) use measured::PressureHeader;
pub use sensor_map::PedarSensorMap;
pub use units::{PressureUnit, PRESSURE_UNITS_ACCEPTED};

use crate::error::TrialError;
use crate::model::{Side, Trial};

/// The largest `frames x cells` an importer allocates by default: 2^28 values (1 GiB of f32).
pub const DEFAULT_MAX_VALUES: u64 = 1 << 28;

/// The pressure formats, as [`TrialError::UnknownFormat`] lists them.
pub const PRESSURE_FORMATS: &str =
    "Tekscan .asf, Novel pedar .asc, NumPy .npy, stancelab pressure .csv and .stlb bundles";

/// Every format [`crate::read_any`] reads (pressure and kinetics), as its unknown-format
/// message lists them; kept beside [`PressureFormat`] so that a new format is listed where it
/// is added.
pub const SUPPORTED_FORMATS: &str = ".asf (Tekscan), .asc (pedar), .npy, .csv (stancelab), .stlb, .mot/.sto (OpenSim GRF), .trc, .c3d";

/// A pressure file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PressureFormat {
    /// Tekscan F-Scan ASCII movie export (`.asf`).
    TekscanAsf,
    /// Novel pedar ASCII export (`.asc`).
    PedarAsc,
    /// NumPy array (`.npy`), frames x rows x cols; pitch, rate and units from [`NpyOptions`].
    Npy,
    /// stancelab pressure CSV (`.csv`), see [`write_pressure_csv`] for the layout.
    StancelabCsv,
    /// stancelab bundle (`.stlb`), see BUNDLE.md.
    Bundle,
}

impl PressureFormat {
    /// The name `stancelab info` prints and `trial.info()` returns as `format`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::TekscanAsf => "tekscan_asf",
            Self::PedarAsc => "pedar_asc",
            Self::Npy => "npy",
            Self::StancelabCsv => "stancelab_csv",
            Self::Bundle => "stancelab_bundle",
        }
    }
}

/// What a NumPy array does not say about itself. Lengths in m, rate in Hz.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyOptions {
    /// Distance between row centres, m.
    pub row_pitch_m: f64,
    /// Distance between column centres, m.
    pub col_pitch_m: f64,
    /// Cell area, m2; `None` = `row_pitch_m x col_pitch_m`.
    pub sensor_area_m2: Option<f64>,
    /// Sampling rate, Hz.
    pub rate_hz: f64,
    /// Unit of the stored values.
    pub units: PressureUnit,
    /// Which grid direction is anterior.
    pub anterior: AnteriorDirection,
}

/// Options of [`import_pressure`].
#[derive(Clone, Debug, PartialEq)]
pub struct ImportOptions {
    /// Force a format instead of detecting it.
    pub format: Option<PressureFormat>,
    /// Needed for `.npy` input.
    pub npy: Option<NpyOptions>,
    /// Sensor positions and areas for pedar input; without it pedar imports as unmapped sensor lists.
    pub pedar_map: Option<PedarSensorMap>,
    /// The foot of a single-insole recording (F-Scan, NumPy, CSV files do not say).
    pub foot: Option<Side>,
    /// Upper bound on frames x cells, checked before allocating (default [`DEFAULT_MAX_VALUES`]).
    pub max_values: u64,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            format: None,
            npy: None,
            pedar_map: None,
            foot: None,
            max_values: DEFAULT_MAX_VALUES,
        }
    }
}

/// Imports a pressure file (or a bundle) from its bytes.
///
/// The format is `options.format` if set, else detected by [`detect_format`] from the magic bytes or
/// first text line, then the extension of `name_hint`. `name_hint` also names the file in error messages.
///
/// # Errors
/// [`TrialError::UnknownFormat`] when detection fails; otherwise the importer's error naming file, line and frame
/// (truncated data, a frame with the wrong number of cells, unknown units, a header claiming more than
/// `options.max_values` values, ...); [`TrialError::Invalid`] for a trial that fails
/// [`Trial::validate`] (a negative pressure, ...).
pub fn import_pressure(
    bytes: &[u8],
    name_hint: &str,
    options: &ImportOptions,
) -> Result<Trial, TrialError> {
    let format = match options.format {
        Some(format) => format,
        None => detect_format(bytes, name_hint).ok_or_else(|| TrialError::UnknownFormat {
            file: name_hint.to_owned(),
        })?,
    };
    let trial = match format {
        PressureFormat::TekscanAsf => asf::import_asf(&text::text_of(bytes), name_hint, options),
        PressureFormat::PedarAsc => pedar::import_pedar(&text::text_of(bytes), name_hint, options),
        PressureFormat::Npy => npy::import_npy(bytes, name_hint, options),
        PressureFormat::StancelabCsv => csv::import_csv(&text::text_of(bytes), name_hint, options),
        PressureFormat::Bundle => crate::bundle::read_bundle_named(bytes, name_hint),
    }?;
    // What every importer gives passes the trial's own checks (e.g. no negative pressure), so
    // that `info`, the page, `import` and a bundle write accept the same files.
    trial.validate().map_err(|e| match e {
        TrialError::Invalid { what, detail } => TrialError::Invalid {
            what: format!("{what} in {}", stancelab_core::text::quote(name_hint, 200)),
            detail,
        },
        e => e,
    })?;
    Ok(trial)
}

/// Detects the format: binary magic (`\x93NUMPY`, `STLB`), then the first text line (`DATA_TYPE` of F-Scan,
/// `file name:` of pedar, `# stancelab-pressure-csv` of the CSV), then the extension of `name_hint`.
#[must_use]
pub fn detect_format(bytes: &[u8], name_hint: &str) -> Option<PressureFormat> {
    if bytes.starts_with(npy::MAGIC) {
        return Some(PressureFormat::Npy);
    }
    if bytes.starts_with(crate::bundle::MAGIC) {
        return Some(PressureFormat::Bundle);
    }
    let head = text::text_of(bytes.get(..bytes.len().min(512)).unwrap_or_default());
    let first = head.trim_start_matches('\u{feff}').trim_start();
    if first.starts_with("DATA_TYPE") || first.starts_with("VERSION Tekscan") {
        return Some(PressureFormat::TekscanAsf);
    }
    if first.starts_with("file name:") && head.contains("sensor type") {
        return Some(PressureFormat::PedarAsc);
    }
    if first.starts_with(csv::SIGNATURE) {
        return Some(PressureFormat::StancelabCsv);
    }
    let extension = name_hint
        .rsplit_once('.')
        .map(|(_, extension)| extension.to_ascii_lowercase())?;
    match extension.as_str() {
        "asf" => Some(PressureFormat::TekscanAsf),
        "asc" => Some(PressureFormat::PedarAsc),
        "npy" => Some(PressureFormat::Npy),
        "csv" => Some(PressureFormat::StancelabCsv),
        "stlb" => Some(PressureFormat::Bundle),
        _ => None,
    }
}

/// Checks that `cell` of a later frame is masked (or measured) as it was in the first frame,
/// whose mask is `first_frame_mask`; `frame` is 1-based.
pub(crate) fn check_mask_unchanged(
    first_frame_mask: &[bool],
    cell: usize,
    inside: bool,
    file: &str,
    line: usize,
    frame: usize,
) -> Result<(), crate::TrialError> {
    if first_frame_mask.get(cell).copied() == Some(inside) {
        return Ok(());
    }
    let (now, before) = if inside {
        ("measured", "masked")
    } else {
        ("masked", "measured")
    };
    Err(crate::TrialError::MaskChanged {
        file: file.to_owned(),
        line,
        frame,
        cell,
        now,
        before,
    })
}
