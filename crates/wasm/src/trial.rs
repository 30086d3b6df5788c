//! Measured trials for JavaScript: any importable file from its bytes, kept in wasm memory
//! behind a [`Trial`] handle, with a small summary (`info()`) as a plain object.
//!
//! The same formats and rules as `stancelab info` / `stancelab import` (crates/cli/src/import.rs),
//! which read files from disk; here the page hands over the bytes.

use serde::{Deserialize, Serialize};
use stancelab_trial::kinetics::{grf_force_plates, read_c3d, read_mot, read_trc, KineticsError};
use stancelab_trial::{
    detect_format, import_pressure, AnteriorDirection, ImportOptions, NpyOptions, PressureFormat,
    PressureUnit, Provenance, Side, Subject, TrialError,
};
use thiserror::Error;
use wasm_bindgen::prelude::{wasm_bindgen, JsError, JsValue};

use crate::js::{from_js, to_js};

/// Why a file could not be read into a trial.
#[derive(Debug, Error)]
pub enum TrialLoadError {
    /// A pressure file or bundle that its importer refused.
    #[error(transparent)]
    Trial(#[from] TrialError),
    /// A force-plate or marker file that its reader refused.
    #[error(transparent)]
    Kinetics(#[from] KineticsError),
    /// Import options that cannot be used.
    #[error("{file}: {reason}")]
    Options {
        /// The file the options were for.
        file: String,
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// No reader for this file.
    #[error("{0}: unknown format; supported: .asf (Tekscan), .asc (pedar), .npy, .csv (stancelab), .stlb, .mot/.sto (OpenSim GRF), .trc, .c3d")]
    UnknownFormat(String),
    /// Kinetics added that hold nothing to add.
    #[error("{0}: holds no force plate or markers to add")]
    NothingToAdd(String),
}

/// Options of [`Trial::from_bytes`] for files that do not say everything (plain object, keys as
/// the CLI flags: `pitch_mm`, `rate_hz`, `units`, `foot`).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrialOptions {
    /// `.npy`: row and column pitch, mm, as one number or `[row, col]`.
    pub pitch_mm: Option<PitchMm>,
    /// `.npy`: frame rate, Hz.
    pub rate_hz: Option<f64>,
    /// `.npy`: unit of the values (default kPa).
    pub units: Option<String>,
    /// The foot of a single-insole recording that does not say.
    pub foot: Option<Side>,
}

/// A pitch in mm: the same for rows and columns, or `[row, col]`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(untagged)]
pub enum PitchMm {
    /// Square cells.
    Square(f64),
    /// Row pitch, column pitch.
    RowCol([f64; 2]),
}

impl TrialOptions {
    fn npy(&self, file: &str) -> Result<Option<NpyOptions>, TrialLoadError> {
        let bad = |reason: String| TrialLoadError::Options {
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

/// The kind of file a trial was read from, as `stancelab info` names it.
fn format_name(format: PressureFormat) -> &'static str {
    match format {
        PressureFormat::TekscanAsf => "tekscan_asf",
        PressureFormat::PedarAsc => "pedar_asc",
        PressureFormat::Npy => "npy",
        PressureFormat::StancelabCsv => "stancelab_csv",
        PressureFormat::Bundle => "stancelab_bundle",
    }
}

fn extension(name: &str) -> String {
    name.rsplit_once('.')
        .map(|(_, e)| e.to_ascii_lowercase())
        .unwrap_or_default()
}

fn is_c3d(bytes: &[u8], name: &str) -> bool {
    bytes.get(1) == Some(&0x50) || extension(name) == "c3d"
}

/// Reads a kinetics file (`.mot`/`.sto`, `.trc`, `.c3d`) into a trial without pressure; `None`
/// when the name and bytes say it is none of them.
fn read_kinetics(
    bytes: &[u8],
    name: &str,
) -> Result<Option<(stancelab_trial::Trial, &'static str)>, TrialLoadError> {
    let provenance = vec![Provenance::new(name, "stancelab-wasm")];
    let trial = match extension(name).as_str() {
        "mot" | "sto" => {
            let table = read_mot(bytes, name)?;
            let plates = grf_force_plates(&table, name)?;
            let trial = stancelab_trial::Trial {
                force_plates: plates,
                provenance,
                ..Default::default()
            };
            (trial, "opensim_mot")
        }
        "trc" => {
            let trial = stancelab_trial::Trial {
                markers: Some(read_trc(bytes, name)?),
                provenance,
                ..Default::default()
            };
            (trial, "opensim_trc")
        }
        _ if is_c3d(bytes, name) => {
            let c3d = read_c3d(bytes, name)?;
            let trial = stancelab_trial::Trial {
                force_plates: c3d.force_plates,
                markers: Some(c3d.markers),
                provenance,
                ..Default::default()
            };
            (trial, "c3d")
        }
        _ => return Ok(None),
    };
    Ok(Some(trial))
}

/// A measured trial read from a file's bytes.
#[derive(Debug)]
#[wasm_bindgen]
pub struct Trial {
    pub(crate) trial: stancelab_trial::Trial,
    file: String,
    format: &'static str,
}

impl Trial {
    /// Reads any importable file: a pressure recording or bundle, or a kinetics file alone.
    ///
    /// # Errors
    /// [`TrialLoadError`] with the importer's message (file, line, frame and the fix).
    pub fn read(bytes: &[u8], name: &str, options: &TrialOptions) -> Result<Self, TrialLoadError> {
        if let Some(format) = detect_format(bytes, name) {
            let import = ImportOptions {
                npy: options.npy(name)?,
                foot: options.foot,
                ..ImportOptions::default()
            };
            if format == PressureFormat::Npy && import.npy.is_none() {
                return Err(TrialLoadError::Options {
                    file: name.to_owned(),
                    reason: "a .npy array stores no pitch, rate or units; give pitch_mm and rate_hz (and units, default kPa)".to_owned(),
                });
            }
            let trial = import_pressure(bytes, name, &import)?;
            return Ok(Self {
                trial,
                file: name.to_owned(),
                format: format_name(format),
            });
        }
        match read_kinetics(bytes, name)? {
            Some((trial, format)) => Ok(Self {
                trial,
                file: name.to_owned(),
                format,
            }),
            None => Err(TrialLoadError::UnknownFormat(name.to_owned())),
        }
    }

    /// Adds the force plates and markers of a kinetics file, as `stancelab import --grf
    /// --markers` does (markers replace any the trial had).
    ///
    /// # Errors
    /// [`TrialLoadError`] for a file that is not kinetics, holds neither, or does not combine.
    pub fn add_kinetics(&mut self, bytes: &[u8], name: &str) -> Result<(), TrialLoadError> {
        let Some((extra, _)) = read_kinetics(bytes, name)? else {
            return Err(TrialLoadError::UnknownFormat(name.to_owned()));
        };
        if extra.force_plates.is_empty() && extra.markers.is_none() {
            return Err(TrialLoadError::NothingToAdd(name.to_owned()));
        }
        let mut combined = self.trial.clone();
        combined.force_plates.extend(extra.force_plates);
        if extra.markers.is_some() {
            combined.markers = extra.markers;
        }
        combined.provenance.extend(extra.provenance);
        combined.validate()?;
        self.trial = combined;
        Ok(())
    }

    /// The trial read.
    #[must_use]
    pub fn data(&self) -> &stancelab_trial::Trial {
        &self.trial
    }

    /// The file name it was read from.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The summary `info()` returns.
    #[must_use]
    pub fn summary(&self) -> TrialInfo {
        let t = &self.trial;
        let pressure: Vec<PressureInfo> = t.pressure.iter().map(PressureInfo::of).collect();
        let (frames, rate_hz) = if let Some(p) = t.pressure.first() {
            (p.frame_count(), Some(p.rate_hz))
        } else if let Some(plate) = t.force_plates.first() {
            (plate.len(), Some(plate.rate_hz))
        } else if let Some(m) = &t.markers {
            (m.frame_count(), Some(m.rate_hz))
        } else {
            (0, None)
        };
        TrialInfo {
            file: self.file.clone(),
            format: self.format,
            frames,
            rate_hz,
            pressure,
            force_plates: t
                .force_plates
                .iter()
                .map(|plate| {
                    let peak = plate.peak_vertical_n();
                    PlateInfo {
                        name: plate.name.clone(),
                        samples: plate.len(),
                        rate_hz: plate.rate_hz,
                        t0_s: plate.t0_s,
                        peak_vertical_n: (!peak.is_nan()).then_some(peak),
                    }
                })
                .collect(),
            markers: t.markers.as_ref().map(|m| MarkerInfo {
                count: m.marker_count(),
                frames: m.frame_count(),
                rate_hz: m.rate_hz,
                names: m.names.clone(),
            }),
            subject: t.subject.clone(),
        }
    }
}

/// What `info()` returns: the keys of `stancelab info --json` without its per-frame arrays.
#[derive(Clone, Debug, Serialize)]
pub struct TrialInfo {
    /// The file name given.
    pub file: String,
    /// `stancelab_bundle`, `tekscan_asf`, `pedar_asc`, `npy`, `stancelab_csv`, `opensim_mot`,
    /// `opensim_trc` or `c3d`.
    pub format: &'static str,
    /// Frames of the first pressure recording, else samples of the first plate, else marker frames.
    pub frames: usize,
    /// Their rate, Hz.
    pub rate_hz: Option<f64>,
    /// Each pressure recording.
    pub pressure: Vec<PressureInfo>,
    /// Each force plate.
    pub force_plates: Vec<PlateInfo>,
    /// The markers.
    pub markers: Option<MarkerInfo>,
    /// The subject, when the file says.
    pub subject: Option<Subject>,
}

/// One pressure recording in [`TrialInfo`].
#[derive(Clone, Debug, Serialize)]
pub struct PressureInfo {
    /// Grid rows.
    pub rows: usize,
    /// Grid columns.
    pub cols: usize,
    /// Frames.
    pub frames: usize,
    /// Hz.
    pub rate_hz: f64,
    /// Time of frame 0, s.
    pub start_time_s: f64,
    /// `grid`, `sites` or `unmapped`.
    pub layout: &'static str,
    /// mm, grids only.
    pub row_pitch_mm: Option<f64>,
    /// mm, grids only.
    pub col_pitch_mm: Option<f64>,
    /// mm2, grids only.
    pub sensor_area_mm2: Option<f64>,
    /// Cells without a sensor.
    pub masked_cells: usize,
    /// The unit the file used.
    pub original_units: String,
    /// The foot, when known.
    pub foot: Option<Side>,
    /// Largest total load, N (none for unmapped sensors: no areas).
    pub peak_total_force_n: Option<f64>,
}

impl PressureInfo {
    fn of(p: &stancelab_trial::MeasuredPressure) -> Self {
        let grid = p.layout.grid_mm();
        let (layout, row, col, area) = (
            p.layout.kind(),
            grid.map(|g| g.0),
            grid.map(|g| g.1),
            grid.map(|g| g.2),
        );
        Self {
            rows: p.rows,
            cols: p.cols,
            frames: p.frame_count(),
            rate_hz: p.rate_hz,
            start_time_s: p.start_time_s,
            layout,
            row_pitch_mm: row,
            col_pitch_mm: col,
            sensor_area_mm2: area,
            masked_cells: p.masked_cell_count(),
            original_units: p.original_units.clone(),
            foot: p.foot,
            peak_total_force_n: p
                .total_force_series_n()
                .ok()
                .map(|f| f.iter().copied().fold(0.0, f64::max)),
        }
    }
}

/// One force plate in [`TrialInfo`].
#[derive(Clone, Debug, Serialize)]
pub struct PlateInfo {
    /// Its name.
    pub name: String,
    /// Samples.
    pub samples: usize,
    /// Hz.
    pub rate_hz: f64,
    /// Time of sample 0, s.
    pub t0_s: f64,
    /// Largest vertical force, N.
    pub peak_vertical_n: Option<f64>,
}

/// The markers in [`TrialInfo`].
#[derive(Clone, Debug, Serialize)]
pub struct MarkerInfo {
    /// Markers.
    pub count: usize,
    /// Frames.
    pub frames: usize,
    /// Hz.
    pub rate_hz: f64,
    /// Their names.
    pub names: Vec<String>,
}

#[wasm_bindgen]
impl Trial {
    /// Reads a trial from a file's bytes: `.stlb`, Tekscan `.asf`, pedar `.asc`, `.npy` (with
    /// `{pitch_mm, rate_hz, units}`), stancelab `.csv`, or a kinetics file alone (`.mot`/`.sto`,
    /// `.trc`, `.c3d`). `fileName` picks the format when the bytes do not and names the file in
    /// messages.
    ///
    /// # Errors
    /// Throws an `Error` with the importer's message.
    #[wasm_bindgen(js_name = fromBytes)]
    pub fn from_bytes(
        bytes: &[u8],
        file_name: &str,
        options: Option<JsValue>,
    ) -> Result<Trial, JsError> {
        let options: TrialOptions = from_js(options, "trial options")?;
        Ok(Self::read(bytes, file_name, &options)?)
    }

    /// Adds the force plates and markers of a `.mot`/`.sto`, `.trc` or `.c3d` file.
    ///
    /// # Errors
    /// Throws an `Error` with the reader's message; the trial is then unchanged.
    #[wasm_bindgen(js_name = addKinetics)]
    pub fn add_kinetics_js(&mut self, bytes: &[u8], file_name: &str) -> Result<(), JsError> {
        Ok(self.add_kinetics(bytes, file_name)?)
    }

    /// What the file holds, as a plain object (the keys of `stancelab info --json`).
    ///
    /// # Errors
    /// Throws if the summary cannot be converted (it always can).
    pub fn info(&self) -> Result<JsValue, JsError> {
        to_js(&self.summary())
    }

    /// Per-frame total load of the first pressure recording, N (empty without one, or for
    /// sensors without areas).
    #[wasm_bindgen(js_name = totalForceN)]
    pub fn total_force_n(&self) -> Vec<f64> {
        self.trial
            .pressure
            .first()
            .and_then(|p| p.total_force_series_n().ok())
            .unwrap_or_default()
    }
}
