//! One front door from a file's bytes and name to a [`Trial`]: pressure recordings and bundles
//! (through [`import_pressure`]) and the kinetics files (`.mot`/`.sto`, `.trc`, `.c3d`), with
//! the options a file may not carry (a NumPy array's pitch, rate and units; the foot).
//!
//! The command line and the web page both read files through [`read_any`]; a new pressure format
//! is added in [`crate::pressure`] alone.

use serde::Deserialize;
use thiserror::Error;

use crate::kinetics::{grf_force_plates, read_c3d, read_mot, read_trc, KineticsError};
use crate::model::{Provenance, Side, Trial};
use crate::pressure::{
    detect_format, import_pressure, AnteriorDirection, ImportOptions, NpyOptions, PressureFormat,
    PressureUnit, SUPPORTED_FORMATS,
};
use crate::TrialError;

/// Why a file could not be read into a trial, or a second file not added to one.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ReadError {
    /// A pressure file or bundle that its importer refused, or a combination that does not hold.
    #[error(transparent)]
    Trial(#[from] TrialError),
    /// A force-plate or marker file that its reader refused.
    #[error(transparent)]
    Kinetics(#[from] KineticsError),
    /// Read options that cannot be used (named as the [`ReadOptions`] fields).
    #[error("{file}: {reason}", reason = crate::error::message_text(.reason))]
    Options {
        /// The file the options were for.
        file: String,
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// Neither the name nor the bytes say which reader to use.
    #[error("{0}: unknown format; supported: {SUPPORTED_FORMATS}")]
    UnknownFormat(String),
    /// A file added to a trial that holds none of what was to be added.
    #[error("{file}: holds no {what}", what = crate::error::message_text(.what))]
    NothingToAdd {
        /// The file.
        file: String,
        /// What it lacks: `force plate`, `markers`, or `force plate or markers to add`.
        what: &'static str,
    },
}

/// What kind of file a trial was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A pressure recording or a bundle.
    Pressure(PressureFormat),
    /// An OpenSim `.mot`/`.sto` ground reaction table.
    Mot,
    /// An OpenSim `.trc` marker file.
    Trc,
    /// A C3D file.
    C3d,
}

impl FileKind {
    /// The name `stancelab info` prints and `trial.info()` returns as `format`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Pressure(format) => format.name(),
            Self::Mot => "opensim_mot",
            Self::Trc => "opensim_trc",
            Self::C3d => "c3d",
        }
    }
}

/// A NumPy grid's cell pitch in mm: the same for rows and columns, or `[row, col]`.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PitchMm {
    /// Square cells, mm.
    Square(f64),
    /// Row pitch, column pitch, mm.
    RowCol([f64; 2]),
}

/// What [`read_any`] needs for files that do not say everything. As a plain object (the web
/// page's trial options) the keys are `pitch_mm`, `rate_hz`, `units` and `foot`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReadOptions {
    /// `.npy`: row and column pitch, mm.
    pub pitch_mm: Option<PitchMm>,
    /// `.npy`: frame rate, Hz.
    pub rate_hz: Option<f64>,
    /// `.npy`: unit of the values, as [`PressureUnit::parse`] reads it (default kPa).
    pub units: Option<String>,
    /// The foot of a single-insole recording that does not say.
    pub foot: Option<Side>,
    /// The program named in the provenance of kinetics files (pressure importers name their own).
    #[serde(skip)]
    pub reader: &'static str,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            pitch_mm: None,
            rate_hz: None,
            units: None,
            foot: None,
            reader: "stancelab",
        }
    }
}

impl ReadOptions {
    /// The NumPy options these give: `None` when neither pitch, rate nor units are set.
    ///
    /// # Errors
    /// [`ReadError::Options`] for a pitch without a rate (or the reverse), a pitch or rate that
    /// is not a positive number, or an unknown unit.
    pub fn npy(&self, file: &str) -> Result<Option<NpyOptions>, ReadError> {
        let bad = |reason: String| ReadError::Options {
            file: file.to_owned(),
            reason,
        };
        let (Some(pitch), Some(rate_hz)) = (self.pitch_mm, self.rate_hz) else {
            if self.pitch_mm.is_some() || self.rate_hz.is_some() || self.units.is_some() {
                return Err(bad(
                    "a .npy import needs both pitch_mm and rate_hz".to_owned()
                ));
            }
            return Ok(None);
        };
        let [row_mm, col_mm] = match pitch {
            PitchMm::Square(p) => [p, p],
            PitchMm::RowCol(rc) => rc,
        };
        for (name, v) in [
            ("pitch_mm", row_mm),
            ("pitch_mm", col_mm),
            ("rate_hz", rate_hz),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(format!("{name} {v} is not a positive number")));
            }
        }
        let units = match &self.units {
            None => PressureUnit::KPa,
            Some(text) => PressureUnit::parse(text).ok_or_else(|| {
                bad(format!(
                    "units `{text}`: use Pa, kPa, MPa, N/cm2, psi, mmHg, kg/cm2 or bar"
                ))
            })?,
        };
        Ok(Some(NpyOptions {
            row_pitch_m: row_mm * 1e-3,
            col_pitch_m: col_mm * 1e-3,
            sensor_area_m2: None,
            rate_hz,
            units,
            anterior: AnteriorDirection::PlusY,
        }))
    }
}

/// Reads any supported file from its bytes: a pressure recording or bundle (format from the
/// bytes, then the extension of `name`), or a kinetics file alone, which gives a trial without
/// pressure. `name` also names the file in every message.
///
/// # Errors
/// [`ReadError`]: the importer's message (file, line, frame and the fix), unusable options, or
/// [`ReadError::UnknownFormat`] listing the formats.
pub fn read_any(
    bytes: &[u8],
    name: &str,
    options: &ReadOptions,
) -> Result<(Trial, FileKind), ReadError> {
    let Some(format) = detect_format(bytes, name) else {
        return read_kinetics(bytes, name, options);
    };
    let import = ImportOptions {
        npy: options.npy(name)?,
        foot: options.foot,
        ..ImportOptions::default()
    };
    if format == PressureFormat::Npy && import.npy.is_none() {
        return Err(ReadError::Options {
            file: name.to_owned(),
            reason: "a .npy array stores no pitch, rate or units; give pitch_mm and rate_hz (and units, default kPa)".to_owned(),
        });
    }
    // `import_pressure` validates what it imports (the checks `stancelab import` and a bundle
    // write make), so that `info`, the page and `import` accept the same files.
    let trial = import_pressure(bytes, name, &import)?;
    Ok((trial, FileKind::Pressure(format)))
}

fn extension(name: &str) -> String {
    name.rsplit_once('.')
        .map(|(_, e)| e.to_ascii_lowercase())
        .unwrap_or_default()
}

/// C3D by its parameter-section byte (0x50 at offset 1) or its extension.
fn is_c3d(bytes: &[u8], name: &str) -> bool {
    bytes.get(1) == Some(&0x50) || extension(name) == "c3d"
}

/// Reads a kinetics file (`.mot`/`.sto`, `.trc`, `.c3d`) into a trial without pressure.
///
/// # Errors
/// The reader's [`ReadError::Kinetics`], or [`ReadError::UnknownFormat`] when the name and
/// bytes say it is none of them.
pub fn read_kinetics(
    bytes: &[u8],
    name: &str,
    options: &ReadOptions,
) -> Result<(Trial, FileKind), ReadError> {
    let provenance = vec![Provenance::new(name, options.reader)];
    let (force_plates, markers, kind) = match extension(name).as_str() {
        "mot" | "sto" => {
            let table = read_mot(bytes, name)?;
            (grf_force_plates(&table, name)?, None, FileKind::Mot)
        }
        "trc" => (Vec::new(), Some(read_trc(bytes, name)?), FileKind::Trc),
        _ if is_c3d(bytes, name) => {
            let c3d = read_c3d(bytes, name)?;
            (c3d.force_plates, Some(c3d.markers), FileKind::C3d)
        }
        _ => return Err(ReadError::UnknownFormat(name.to_owned())),
    };
    let trial = Trial {
        force_plates,
        markers,
        provenance,
        ..Trial::default()
    };
    Ok((trial, kind))
}

/// Which parts of a second file [`add_kinetics`] adds to a trial.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KineticsParts {
    /// Its force plates (after the trial's own).
    ForcePlates,
    /// Its markers (replacing the trial's).
    Markers,
    /// Both, whichever it holds.
    Both,
}

/// `trial` with the force plates and/or markers of `extra` (read from `file`) added, checked
/// with [`Trial::validate`]; `trial` itself is left as it was.
///
/// # Errors
/// [`ReadError::NothingToAdd`] when `extra` holds none of `parts`; [`ReadError::Trial`] when the
/// combination does not validate.
pub fn add_kinetics(
    trial: &Trial,
    extra: Trial,
    file: &str,
    parts: KineticsParts,
) -> Result<Trial, ReadError> {
    let (plates, markers) = match parts {
        KineticsParts::ForcePlates => (true, false),
        KineticsParts::Markers => (false, true),
        KineticsParts::Both => (true, true),
    };
    let has_plates = plates && !extra.force_plates.is_empty();
    let has_markers = markers && extra.markers.is_some();
    if !has_plates && !has_markers {
        return Err(ReadError::NothingToAdd {
            file: file.to_owned(),
            what: match parts {
                KineticsParts::ForcePlates => "force plate",
                KineticsParts::Markers => "markers",
                KineticsParts::Both => "force plate or markers to add",
            },
        });
    }
    let mut combined = trial.clone();
    if plates {
        combined.force_plates.extend(extra.force_plates);
    }
    if has_markers {
        combined.markers = extra.markers;
    }
    combined.provenance.extend(extra.provenance);
    combined.validate()?;
    Ok(combined)
}
