//! What a measured file holds: the report of `stancelab info --json` and of `trial.info()` on
//! the web page, one type for both.
//!
//! [`TrialSummary::of`] gives the counts, rates, grid geometry and peaks; [`TrialSummary::detailed`]
//! adds the per-frame total loads, the stances found in them, the events and the foot markers'
//! names (what `stancelab info` prints). The fields only the detailed summary fills are left out
//! of the JSON of the short one.

use serde::Serialize;
use stancelab_compare::{detect_stances, CompareError, StanceInterval, StanceThresholds};
use stancelab_trial::kinetics::{FootMarkers, ForcePlate, Markers};
use stancelab_trial::{FileKind, MeasuredPressure, Side, StanceEvents, Subject, Trial};
use thiserror::Error;

use crate::footprints::{footprint_summaries, FootprintSummary};

/// Why a detailed summary could not be made.
#[derive(Clone, Debug, Error)]
pub enum SummaryError {
    /// Stance detection refused a series (a rate that is not positive, ...).
    #[error("detecting stances in {what}")]
    Stances {
        /// `pressure recording N` or the plate's name.
        what: String,
        /// Why (boxed: the error is large).
        #[source]
        source: Box<CompareError>,
    },
}

/// What a trial file holds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrialSummary {
    /// The file name given.
    pub file: String,
    /// The format's name ([`FileKind::name`]): `stancelab_bundle`, `tekscan_asf`, `pedar_asc`,
    /// `npy`, `stancelab_csv`, `opensim_mot`, `opensim_trc` or `c3d`.
    pub format: &'static str,
    /// Frames of the first pressure recording, else samples of the first plate, else marker frames.
    pub frames: usize,
    /// Their rate, Hz.
    pub rate_hz: Option<f64>,
    /// Each pressure recording.
    pub pressure: Vec<PressureSummary>,
    /// Each force plate.
    pub force_plates: Vec<PlateSummary>,
    /// The markers.
    pub markers: Option<MarkerSummary>,
    /// The subject, when the file says.
    pub subject: Option<Subject>,
    /// The footprints of the first pressure recording ([`crate::footprint_summaries`]): one
    /// per stance of each foot, with its side and plate region, in `--stance` order.
    pub footprints: Vec<FootprintSummary>,
    /// Detailed only: the trial's stance events.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub events: Option<Vec<StanceEvents>>,
    /// Detailed only: stances of the first pressure recording, else of the first plate.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stances: Option<Vec<StanceInterval>>,
    /// Detailed only: per-frame total load, N, of the first pressure recording (pressure x
    /// sensor area), else the vertical force of the first plate.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total_force_n: Option<Vec<f64>>,
}

/// One pressure recording in a [`TrialSummary`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PressureSummary {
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
    /// Detailed only: per-frame total load, N (`null` for unmapped sensors).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total_force_n: Option<Option<Vec<f64>>>,
    /// Detailed only: the stances in that load.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stances: Option<Vec<StanceInterval>>,
}

/// One force plate in a [`TrialSummary`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlateSummary {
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
    /// Detailed only: per-sample vertical force, N.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub total_force_n: Option<Vec<f64>>,
    /// Detailed only: the stances in that force.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stances: Option<Vec<StanceInterval>>,
}

/// The markers in a [`TrialSummary`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MarkerSummary {
    /// Markers.
    pub count: usize,
    /// Frames.
    pub frames: usize,
    /// Hz.
    pub rate_hz: f64,
    /// Their names.
    pub names: Vec<String>,
    /// Detailed only: the left foot's markers as recognised by name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub left_foot: Option<FootMarkerNames>,
    /// Detailed only: the right foot's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub right_foot: Option<FootMarkerNames>,
}

/// The names of one foot's markers, where recognised.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FootMarkerNames {
    /// Posterior heel.
    pub heel: Option<String>,
    /// First metatarsal head.
    pub first_metatarsal_head: Option<String>,
    /// Fifth metatarsal head.
    pub fifth_metatarsal_head: Option<String>,
    /// Toe.
    pub toe: Option<String>,
    /// Lateral malleolus.
    pub lateral_malleolus: Option<String>,
    /// Medial malleolus.
    pub medial_malleolus: Option<String>,
}

impl FootMarkerNames {
    fn of(markers: &Markers, foot: &FootMarkers) -> Self {
        let name = |i: Option<usize>| i.and_then(|i| markers.names.get(i).cloned());
        Self {
            heel: name(foot.heel),
            first_metatarsal_head: name(foot.first_metatarsal_head),
            fifth_metatarsal_head: name(foot.fifth_metatarsal_head),
            toe: name(foot.toe),
            lateral_malleolus: name(foot.lateral_malleolus),
            medial_malleolus: name(foot.medial_malleolus),
        }
    }
}

fn stances(
    force_n: &[f64],
    rate_hz: f64,
    t0_s: f64,
    what: impl FnOnce() -> String,
) -> Result<Vec<StanceInterval>, SummaryError> {
    detect_stances(force_n, rate_hz, t0_s, &StanceThresholds::default()).map_err(|source| {
        SummaryError::Stances {
            what: what(),
            source: Box::new(source),
        }
    })
}

impl PressureSummary {
    fn of(p: &MeasuredPressure) -> Self {
        let grid = p.layout.grid_mm();
        // Unmapped sensor lists have no areas, hence no force.
        let force = p.total_force_series_n().ok();
        Self {
            rows: p.rows,
            cols: p.cols,
            frames: p.frame_count(),
            rate_hz: p.rate_hz,
            start_time_s: p.start_time_s,
            layout: p.layout.kind(),
            row_pitch_mm: grid.map(|g| g.0),
            col_pitch_mm: grid.map(|g| g.1),
            sensor_area_mm2: grid.map(|g| g.2),
            masked_cells: p.masked_cell_count(),
            original_units: p.original_units.clone(),
            foot: p.foot,
            peak_total_force_n: force.map(|f| f.iter().copied().fold(0.0, f64::max)),
            total_force_n: None,
            stances: None,
        }
    }

    fn detailed(p: &MeasuredPressure, index: usize) -> Result<Self, SummaryError> {
        let force = p.total_force_series_n().ok();
        let stances = match &force {
            Some(f) => stances(f, p.rate_hz, p.start_time_s, || {
                format!("pressure recording {index}")
            })?,
            None => Vec::new(),
        };
        Ok(Self {
            total_force_n: Some(force),
            stances: Some(stances),
            ..Self::of(p)
        })
    }
}

impl PlateSummary {
    fn of(plate: &ForcePlate) -> Self {
        let peak = plate.peak_vertical_n();
        Self {
            name: plate.name.clone(),
            samples: plate.len(),
            rate_hz: plate.rate_hz,
            t0_s: plate.t0_s,
            peak_vertical_n: (!peak.is_nan()).then_some(peak),
            total_force_n: None,
            stances: None,
        }
    }

    fn detailed(plate: &ForcePlate) -> Result<Self, SummaryError> {
        let vertical: Vec<f64> = plate.force_n.iter().map(|f| f[2]).collect();
        Ok(Self {
            stances: Some(stances(&vertical, plate.rate_hz, plate.t0_s, || {
                plate.name.clone()
            })?),
            total_force_n: Some(vertical),
            ..Self::of(plate)
        })
    }
}

impl MarkerSummary {
    fn of(m: &Markers) -> Self {
        Self {
            count: m.marker_count(),
            frames: m.frame_count(),
            rate_hz: m.rate_hz,
            names: m.names.clone(),
            left_foot: None,
            right_foot: None,
        }
    }

    fn detailed(m: &Markers) -> Self {
        let feet = m.foot_markers();
        Self {
            left_foot: Some(FootMarkerNames::of(m, &feet.left)),
            right_foot: Some(FootMarkerNames::of(m, &feet.right)),
            ..Self::of(m)
        }
    }
}

impl TrialSummary {
    /// The short summary of `trial`, read from `file` as `kind`: counts, rates, grid geometry
    /// and peaks, without per-frame arrays (what the web page's `trial.info()` returns).
    #[must_use]
    pub fn of(trial: &Trial, file: &str, kind: FileKind) -> Self {
        let pressure: Vec<PressureSummary> =
            trial.pressure.iter().map(PressureSummary::of).collect();
        let force_plates: Vec<PlateSummary> =
            trial.force_plates.iter().map(PlateSummary::of).collect();
        let markers = trial.markers.as_ref().map(MarkerSummary::of);
        Self::assemble(trial, file, kind, pressure, force_plates, markers)
    }

    /// The detailed summary (what `stancelab info --json` prints): the short one with each
    /// recording's and plate's per-frame total load and stances, the trial's events, the
    /// stances and total load of the first recording (else plate), and the foot markers.
    ///
    /// # Errors
    /// [`SummaryError::Stances`] when a series' rate does not allow stance detection.
    pub fn detailed(trial: &Trial, file: &str, kind: FileKind) -> Result<Self, SummaryError> {
        let pressure = trial
            .pressure
            .iter()
            .enumerate()
            .map(|(i, p)| PressureSummary::detailed(p, i))
            .collect::<Result<Vec<_>, _>>()?;
        let plates = trial
            .force_plates
            .iter()
            .map(PlateSummary::detailed)
            .collect::<Result<Vec<_>, _>>()?;
        let markers = trial.markers.as_ref().map(MarkerSummary::detailed);
        let (stances, total) = if let Some(p) = pressure.first() {
            (p.stances.clone(), p.total_force_n.clone().flatten())
        } else if let Some(p) = plates.first() {
            (p.stances.clone(), p.total_force_n.clone())
        } else {
            (None, None)
        };
        Ok(Self {
            events: Some(trial.events.clone()),
            stances: Some(stances.unwrap_or_default()),
            total_force_n: Some(total.unwrap_or_default()),
            ..Self::assemble(trial, file, kind, pressure, plates, markers)
        })
    }

    fn assemble(
        trial: &Trial,
        file: &str,
        kind: FileKind,
        pressure: Vec<PressureSummary>,
        force_plates: Vec<PlateSummary>,
        markers: Option<MarkerSummary>,
    ) -> Self {
        let (frames, rate_hz) = if let Some(p) = pressure.first() {
            (p.frames, Some(p.rate_hz))
        } else if let Some(p) = force_plates.first() {
            (p.samples, Some(p.rate_hz))
        } else if let Some(m) = &markers {
            (m.frames, Some(m.rate_hz))
        } else {
            (0, None)
        };
        Self {
            file: file.to_owned(),
            format: kind.name(),
            frames,
            rate_hz,
            pressure,
            force_plates,
            markers,
            subject: trial.subject.clone(),
            footprints: footprint_summaries(trial),
            events: None,
            stances: None,
            total_force_n: None,
        }
    }
}
