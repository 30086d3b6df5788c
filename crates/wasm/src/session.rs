//! One measured trial prepared, simulated and compared (crates/pipeline), kept in wasm memory
//! so that a model change only re-simulates: the page's live rerun.
//!
//! This file is the Rust side (callable and testable natively); `session_js.rs` is its
//! JavaScript face.

use serde::Serialize;
use stancelab_compare::{Area, Instant, MapSeries, MidstanceMethod, PeakMethod, StanceComparison};
use stancelab_core::geometry::sole::FineRegion;
use stancelab_pipeline::{
    prepare, ComparisonDocument, ModelConfig, PipelineError, PrepareOptions, PreparedTrial,
    TrialIdentity,
};
use thiserror::Error;

use crate::frames::{FrameSeries, MapStore, Which, SERIES_QUANTITIES};

/// Why a session call failed.
#[derive(Debug, Error)]
pub enum SessionError {
    /// Preparing, simulating or comparing.
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// Simulated maps handed to [`SessionCore::adopt`] that cannot be this session's.
    #[error("simulated maps not taken: {reason}")]
    Simulated {
        /// What is wrong with them.
        reason: String,
    },
    /// A frame past the end.
    #[error("frame {frame} does not exist: the trial has {frames} frames (0 to {last})", last = frames.saturating_sub(1))]
    Frame {
        /// Requested frame.
        frame: usize,
        /// Number of frames.
        frames: usize,
    },
    /// A map name other than the three.
    #[error("`{0}` is not a map; use `measured`, `simulated` or `difference`")]
    Which(String),
    /// A series of the difference map, or an unknown one.
    #[error("`{0}` is not a series of this session; use `measured` or `simulated`")]
    SeriesOf(String),
    /// An unknown series quantity.
    #[error("`{0}` is not a series quantity; use one of {SERIES_QUANTITIES}")]
    Quantity(String),
    /// An unknown region scheme.
    #[error("`{0}` is not a region scheme; use `subarea` or `fine`")]
    Scheme(String),
    /// An area the comparison has no series for.
    #[error("the comparison has no area `{0}`; use foot, forefoot, midfoot or hindfoot")]
    Area(String),
    /// A caller's buffer of the wrong size.
    #[error("the output buffer has {len} values but a frame has {cells} cells (rows x cols)")]
    Buffer {
        /// Its length.
        len: usize,
        /// Cells per frame.
        cells: usize,
    },
    /// The comparison as JSON.
    #[error("converting the comparison to JSON: {0}")]
    Json(#[from] serde_json::Error),
}

/// One stance instant as the page marks it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InstantMark {
    /// `IC`, `LR`, `MS` or `PO`.
    pub name: &'static str,
    /// Frame of the measured series.
    pub frame: usize,
    /// Its time, s.
    pub time_s: f64,
    /// Where it lies in the stance: 0 at its first frame, 1 at its last.
    pub stance_fraction: f64,
}

/// The three subareas in mask order (mask value k = index + 1).
pub const SUBAREA_NAMES: [&str; 3] = ["hindfoot", "midfoot", "forefoot"];

/// Seed 000's foot frame in the grid frame, for orienting maps and projecting the CoP.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FootAxes {
    /// The projected calcaneus, grid frame, m.
    pub origin_m: [f64; 2],
    /// Unit vector heel to metatarsal heads.
    pub anterior: [f64; 2],
    /// Unit vector towards the medial side.
    pub medial: [f64; 2],
    /// Foot length used to normalise AP errors, m.
    pub length_m: f64,
    /// Foot width used to normalise ML errors, m.
    pub width_m: f64,
}

/// How the instants were found, as `instantMethods()` returns it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct InstantMethods {
    /// How LR and PO were found.
    pub peak_method: PeakMethod,
    /// How MS was found.
    pub midstance_method: MidstanceMethod,
}

/// The most values (prepared frames x cells) a `Session` prepares: a session keeps about 40
/// bytes per value (measured and simulated maps in f64, the measured, simulated and difference
/// views in f32, the window's f32 copy), so 2^24 values are about 640 MiB of wasm32's 4 GiB,
/// beside the trial and the file's bytes. A stance above it is refused before its maps are
/// allocated ([`stancelab_pipeline::PipelineError::TooLarge`] names the frames it can take).
pub const SESSION_MAX_VALUES: usize = 1 << 24;

/// A prepared trial, its current model, simulation maps and comparison.
#[derive(Debug)]
pub struct SessionCore {
    /// The file name, subject id and group label `stancelab compare` reports.
    identity: TrialIdentity,
    prepared: PreparedTrial,
    model: ModelConfig,
    comparison: StanceComparison,
    maps: MapStore,
    measured_series: FrameSeries,
    simulated_series: FrameSeries,
}

impl SessionCore {
    /// Prepares `trial` (read from `file`, which names it in the results) and simulates it
    /// with `model`.
    ///
    /// # Errors
    /// [`SessionError::Pipeline`] with the step that failed and why.
    pub fn new(
        trial: &stancelab_trial::Trial,
        file: &str,
        options: &PrepareOptions,
        model: ModelConfig,
    ) -> Result<Self, SessionError> {
        let prepared = prepare(trial, options)?;
        let simulation = prepared.simulate(&model)?;
        let comparison = prepared.compare(&simulation)?;
        let mut maps = MapStore::new(prepared.measured());
        maps.set_simulated(&simulation.simulated);
        Ok(Self {
            identity: TrialIdentity::of(file, trial),
            measured_series: FrameSeries::of(prepared.measured(), prepared.grid()),
            simulated_series: FrameSeries::of(&simulation.simulated, prepared.grid()),
            prepared,
            model,
            comparison,
            maps,
        })
    }

    /// Re-simulates and re-compares with `model`. On an error nothing changes.
    ///
    /// # Errors
    /// [`SessionError::Pipeline`] for a model that cannot be built or simulated.
    pub fn set_model(&mut self, model: ModelConfig) -> Result<(), SessionError> {
        let simulation = self.prepared.simulate(&model)?;
        let comparison = self.prepared.compare(&simulation)?;
        self.maps.set_simulated(&simulation.simulated);
        self.simulated_series = FrameSeries::of(&simulation.simulated, self.prepared.grid());
        self.comparison = comparison;
        self.model = model;
        Ok(())
    }

    /// The simulated maps of `model` on the measured grid (Pa, frames x rows x cols over the
    /// session's frames), leaving the session as it is: what a second session of the same trial
    /// and options, in a worker, computes for this one to [`SessionCore::adopt`].
    ///
    /// # Errors
    /// [`SessionError::Pipeline`] for a model that cannot be built or simulated.
    pub fn simulate(&self, model: &ModelConfig) -> Result<Vec<f64>, SessionError> {
        Ok(self.prepared.simulate(model)?.simulated.frames_pa)
    }

    /// Whether `len` values can be this session's simulated maps (frames x rows x cols), checked
    /// before they are copied in.
    ///
    /// # Errors
    /// [`SessionError::Simulated`] for another count.
    pub fn check_simulated_len(&self, len: usize) -> Result<(), SessionError> {
        let expected = self.prepared.measured().frames_pa.len();
        if len == expected {
            return Ok(());
        }
        Err(SessionError::Simulated {
            reason: format!(
                "{len} values, but this session's maps have {expected} (frames x rows x cols); simulate with a session of the same trial, stance and drive"
            ),
        })
    }

    /// Takes `frames_pa` as the simulated maps of `model` (what [`SessionCore::simulate`] of a
    /// session of the same trial and options gave) and re-compares: [`SessionCore::set_model`]
    /// without the simulation. On an error nothing changes.
    ///
    /// # Errors
    /// [`SessionError::Simulated`] for maps of another size, or with a negative or non-finite
    /// pressure; [`SessionError::Pipeline`] when they cannot be compared.
    pub fn adopt(&mut self, model: ModelConfig, frames_pa: Vec<f64>) -> Result<(), SessionError> {
        self.check_simulated_len(frames_pa.len())?;
        let measured = self.prepared.measured();
        if let Some(i) = frames_pa.iter().position(|p| !p.is_finite() || *p < 0.0) {
            return Err(SessionError::Simulated {
                reason: format!(
                    "value {i} is {}; pressures are finite and not negative",
                    frames_pa[i]
                ),
            });
        }
        let simulated = MapSeries {
            rows: measured.rows,
            cols: measured.cols,
            row_pitch_m: measured.row_pitch_m,
            col_pitch_m: measured.col_pitch_m,
            cell_area_m2: measured.cell_area_m2,
            rate_hz: measured.rate_hz,
            start_time_s: measured.start_time_s,
            sensor_mask: measured.sensor_mask.clone(),
            frames_pa,
        };
        let comparison = self.prepared.compare_maps(&simulated)?;
        self.maps.set_simulated(&simulated);
        self.simulated_series = FrameSeries::of(&simulated, self.prepared.grid());
        self.comparison = comparison;
        self.model = model;
        Ok(())
    }

    /// The prepared trial (grid, stance, masks, sole, loads).
    #[must_use]
    pub fn prepared(&self) -> &PreparedTrial {
        &self.prepared
    }

    /// The current model.
    #[must_use]
    pub fn model(&self) -> &ModelConfig {
        &self.model
    }

    /// The current comparison (seed 000 metrics).
    #[must_use]
    pub fn comparison(&self) -> &StanceComparison {
        &self.comparison
    }

    /// The maps in kPa.
    #[must_use]
    pub fn maps(&self) -> &MapStore {
        &self.maps
    }

    /// Frame `f` of `which`, kPa.
    ///
    /// # Errors
    /// [`SessionError::Frame`] past the last frame.
    pub fn frame(&self, which: Which, f: usize) -> Result<&[f32], SessionError> {
        self.maps.frame(which, f).ok_or(SessionError::Frame {
            frame: f,
            frames: self.maps.frame_count(),
        })
    }

    /// A per-frame series (`quantity` of [`FrameSeries::quantity`]) of `measured` or `simulated`.
    ///
    /// # Errors
    /// [`SessionError::SeriesOf`] or [`SessionError::Quantity`] for unknown names.
    pub fn series(&self, quantity: &str, which: &str) -> Result<Vec<f64>, SessionError> {
        let series = match which {
            "measured" => &self.measured_series,
            "simulated" => &self.simulated_series,
            other => return Err(SessionError::SeriesOf(other.to_owned())),
        };
        series
            .quantity(quantity)
            .ok_or_else(|| SessionError::Quantity(quantity.to_owned()))
    }

    /// The four instants with times and stance fractions.
    #[must_use]
    pub fn instants(&self) -> Vec<InstantMark> {
        let p = &self.prepared;
        let span = p.stance().duration_s();
        Instant::ALL
            .iter()
            .map(|&instant| {
                let frame = p.instants().frame(instant);
                let time_s = p.measured().time_s(frame);
                InstantMark {
                    name: instant.name(),
                    frame,
                    time_s,
                    stance_fraction: if span > 0.0 {
                        (time_s - p.stance().start_s) / span
                    } else {
                        0.0
                    },
                }
            })
            .collect()
    }

    /// The region names of `scheme` (`subarea` or `fine`), in mask order.
    ///
    /// # Errors
    /// [`SessionError::Scheme`] for another scheme.
    pub fn region_names(scheme: &str) -> Result<Vec<&'static str>, SessionError> {
        match scheme {
            "subarea" => Ok(SUBAREA_NAMES.to_vec()),
            "fine" => Ok(FineRegion::ALL
                .iter()
                .map(|&r| Area::Fine(r).name())
                .collect()),
            other => Err(SessionError::Scheme(other.to_owned())),
        }
    }

    /// Per cell: 0 outside every region of `scheme`, k for `region_names(scheme)[k - 1]`.
    ///
    /// # Errors
    /// [`SessionError::Scheme`] for another scheme.
    pub fn region_mask(&self, scheme: &str) -> Result<Vec<u8>, SessionError> {
        let names = Self::region_names(scheme)?;
        let masks = &self.prepared.masks();
        let code = |name: &str| {
            names
                .iter()
                .position(|n| *n == name)
                .map_or(0, |i| i as u8 + 1)
        };
        Ok(match scheme {
            "subarea" => masks
                .subarea
                .iter()
                .map(|s| s.map_or(0, |s| code(Area::Subarea(s).name())))
                .collect(),
            _ => masks
                .fine
                .iter()
                .map(|r| r.map_or(0, |r| code(Area::Fine(r).name())))
                .collect(),
        })
    }

    /// The comparison's per-frame series over the stance for one area (`foot`, `forefoot`, ...).
    ///
    /// # Errors
    /// [`SessionError::Area`], [`SessionError::SeriesOf`] or [`SessionError::Quantity`].
    pub fn area_series(
        &self,
        area: &str,
        which: &str,
        quantity: &str,
    ) -> Result<Vec<f64>, SessionError> {
        let metrics = self
            .comparison
            .areas
            .iter()
            .find(|a| a.area.name() == area)
            .ok_or_else(|| SessionError::Area(area.to_owned()))?;
        let series = match which {
            "measured" => &metrics.measured,
            "simulated" => &metrics.simulated,
            other => return Err(SessionError::SeriesOf(other.to_owned())),
        };
        match quantity {
            "peak_kpa" => Ok(series.peak_kpa.clone()),
            "force_n" => Ok(series.force_n.clone()),
            "contact_area_cm2" => Ok(series.contact_area_cm2.clone()),
            other => Err(SessionError::Quantity(other.to_owned())),
        }
    }

    /// How the instants were found.
    #[must_use]
    pub fn instant_methods(&self) -> InstantMethods {
        let i = &self.prepared.instants();
        InstantMethods {
            peak_method: i.peak_method,
            midstance_method: i.midstance_method,
        }
    }

    /// Seed 000's foot frame (origin, axes) and the foot size used.
    #[must_use]
    pub fn foot_axes(&self) -> FootAxes {
        let p = &self.prepared;
        FootAxes {
            origin_m: p.frame().origin_m.to_array(),
            anterior: p.frame().anterior.to_array(),
            medial: p.frame().medial().to_array(),
            length_m: p.dims().length_m,
            width_m: p.dims().width_m,
        }
    }

    /// The whole `stancelab compare --json` document of this trial and model (per-frame
    /// arrays included), `trial` being the file name given.
    ///
    /// # Errors
    /// [`SessionError::Json`] if serde cannot represent it (it always can).
    pub fn results_json(&self) -> Result<serde_json::Value, SessionError> {
        Ok(serde_json::to_value(ComparisonDocument::new(
            self.identity.clone(),
            &self.model,
            &self.prepared,
            self.comparison.clone(),
        ))?)
    }

    /// The comparison as JSON without its per-frame arrays (`time_s` and each area's series),
    /// each instant and area entry with its short `area_name`: what `statistics()` returns.
    ///
    /// # Errors
    /// [`SessionError::Json`] if serde cannot represent it (the comparison has no such field).
    pub fn statistics_json(&self) -> Result<serde_json::Value, SessionError> {
        let mut value = serde_json::to_value(&self.comparison)?;
        if let Some(object) = value.as_object_mut() {
            object.remove("time_s");
        }
        let names: Vec<(&str, Vec<&str>)> = vec![
            (
                "instants",
                self.comparison
                    .instants
                    .iter()
                    .map(|m| m.area.name())
                    .collect(),
            ),
            (
                "areas",
                self.comparison
                    .areas
                    .iter()
                    .map(|m| m.area.name())
                    .collect(),
            ),
        ];
        for (key, area_names) in names {
            let Some(entries) = value.get_mut(key).and_then(|v| v.as_array_mut()) else {
                continue;
            };
            for (entry, name) in entries.iter_mut().zip(area_names) {
                if let Some(object) = entry.as_object_mut() {
                    object.remove("measured");
                    object.remove("simulated");
                    object.insert("area_name".to_owned(), name.into());
                }
            }
        }
        Ok(value)
    }
}
