//! A measured trial made ready to simulate: its stance and instants, the seed 000 foot frame
//! and masks, a parametric sole of the subject's size, and the loads that drive it.
//!
//! Everything here is independent of the contact model, so a model change (the page's live
//! rerun, a calibration step) only repeats [`PreparedTrial::simulate`].

use glam::DVec2;
use serde::{Deserialize, Serialize};
use stancelab_compare::{
    find_footprints, CompareError, FootDimensions, FootFrame, Footprint, MapSeries, RegionMasks,
    SideEvidence, StanceInstants, StanceInterval, StanceThresholds,
};
use stancelab_core::geometry::{ContactElements, Side, SoleMesh};
use stancelab_core::raster::SensorGrid;
use stancelab_core::solve::LoadFrame;
use stancelab_trial::{MeasuredPressure, Trial};

use crate::error::{AtStage, PipelineError};
use crate::steps::{self, DriveInputs, Recording, StartPoses};

/// What [`prepare`] may be told.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PrepareOptions {
    /// Which footprint to use (0-based, in the order of [`PreparedTrial::footprints`]: one per
    /// stance of each foot); `None`: the first complete one.
    pub stance: Option<usize>,
    /// Where the loads come from; `None`: the first force plate when it covers the stance over
    /// the grid, else the maps.
    pub drive: Option<Drive>,
    /// Which foot it is, overriding what the trial declares and what the footprint's cues read
    /// (a note says what they read); `None`: the trial's, else the cues'.
    pub side: Option<Side>,
    /// The most values (prepared frames x cells) to prepare; a footprint whose frames hold
    /// more is refused before its maps are allocated ([`PipelineError::TooLarge`]). `None`: no
    /// limit. Set by hosts with a memory bound (the wasm module); not read from JSON.
    #[serde(skip)]
    pub max_prepared_values: Option<usize>,
}

/// Where the simulation's loads come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Drive {
    /// The trial's first force plate: vertical force and centre of pressure.
    ForcePlate,
    /// The maps' total load and load centroid.
    Pressure,
}

/// How the foot frame of seed 000 Fig. 3 was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Registration {
    /// Calcaneus and metatarsal-head markers over the grid.
    Markers,
    /// The footprint: heel point and principal axis of the loaded cells.
    Footprint,
}

/// A trial ready to simulate and compare. Grid quantities are in the measured recording's grid
/// frame (see [`MapSeries`]), loads and poses in the lab.
///
/// It holds only the chosen footprint's frames: its stance and a few frames either side,
/// recording frames `first_frame()..` (the measured maps, their times, the loads, the stance
/// and the instants count frames from there), and on a plate that held other feet the other
/// feet's cells are 0 Pa. Only [`PreparedTrial::footprints`] and [`PreparedTrial::stances`]
/// count frames of the whole recording.
///
/// Made by [`prepare`]; the sole changes only through [`PreparedTrial::with_sole`], which keeps
/// the contact elements and the loads' start poses in step with it.
#[derive(Clone, Debug)]
pub struct PreparedTrial {
    measured: MapSeries,
    grid: SensorGrid,
    side: Side,
    side_evidence: Option<SideEvidence>,
    footprints: Vec<Footprint>,
    stances: Vec<StanceInterval>,
    first_frame: usize,
    stance_index: usize,
    stance: StanceInterval,
    instants: StanceInstants,
    frame: FootFrame,
    dims: FootDimensions,
    masks: RegionMasks,
    sole: SoleMesh,
    elements: ContactElements,
    loads: Vec<LoadFrame>,
    start_poses: StartPoses,
    times_s: Vec<f64>,
    drive: Drive,
    registration: Registration,
    notes: Vec<String>,
}

impl PreparedTrial {
    /// The measured maps of the prepared frames (see [`PreparedTrial::first_frame`]).
    #[must_use]
    pub fn measured(&self) -> &MapSeries {
        &self.measured
    }
    /// The measured grid placed in the lab, for rasterising.
    #[must_use]
    pub fn grid(&self) -> &SensorGrid {
        &self.grid
    }
    /// Which foot.
    #[must_use]
    pub fn side(&self) -> Side {
        self.side
    }
    /// What each of the footprint's cues read when the trial did not say which foot (the
    /// subject's side, else the recording's); `None` when it did, or when its footprint could
    /// not be read (then the side is right and [`PreparedTrial::notes`] says why).
    #[must_use]
    pub fn side_evidence(&self) -> Option<&SideEvidence> {
        self.side_evidence.as_ref()
    }
    /// Every footprint of the recording (frames of the whole recording), in order of their
    /// first frame: one per stance of one foot, with its cells when the plate held other feet.
    #[must_use]
    pub fn footprints(&self) -> &[Footprint] {
        &self.footprints
    }
    /// The stance of every footprint, frames of the whole recording.
    #[must_use]
    pub fn stances(&self) -> &[StanceInterval] {
        &self.stances
    }
    /// Index of the footprint used.
    #[must_use]
    pub fn stance_index(&self) -> usize {
        self.stance_index
    }
    /// The recording frame of the prepared frame 0.
    #[must_use]
    pub fn first_frame(&self) -> usize {
        self.first_frame
    }
    /// The stance used, in prepared frames (recording frames minus
    /// [`PreparedTrial::first_frame`]).
    #[must_use]
    pub fn stance(&self) -> &StanceInterval {
        &self.stance
    }
    /// Its instants (frames of the measured series).
    #[must_use]
    pub fn instants(&self) -> &StanceInstants {
        &self.instants
    }
    /// Seed 000's foot frame on the grid.
    #[must_use]
    pub fn frame(&self) -> &FootFrame {
        &self.frame
    }
    /// Foot length and width.
    #[must_use]
    pub fn dims(&self) -> &FootDimensions {
        &self.dims
    }
    /// Region masks on the grid.
    #[must_use]
    pub fn masks(&self) -> &RegionMasks {
        &self.masks
    }
    /// The sole simulated: the parametric sole of the subject's size, unless replaced by
    /// [`PreparedTrial::with_sole`].
    #[must_use]
    pub fn sole(&self) -> &SoleMesh {
        &self.sole
    }
    /// The sole's contact elements.
    #[must_use]
    pub fn elements(&self) -> &ContactElements {
        &self.elements
    }
    /// The loads (with start poses on the sole) driving the simulation.
    #[must_use]
    pub fn loads(&self) -> &[LoadFrame] {
        &self.loads
    }
    /// The prepared frames' times, s.
    #[must_use]
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }
    /// Where the loads come from.
    #[must_use]
    pub fn drive(&self) -> Drive {
        self.drive
    }
    /// How the foot frame was found.
    #[must_use]
    pub fn registration(&self) -> Registration {
        self.registration
    }
    /// Where the side came from when the trial did not say, and why markers or a plate present
    /// in the trial were not used.
    #[must_use]
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// This trial on another sole of the same foot (a refined or personalised one): its contact
    /// elements are rebuilt and every load's start pose is found again on it (the marker
    /// transform carries the sole's own landmarks onto the markers).
    ///
    /// # Errors
    /// [`PipelineError::Model`] for a sole of the other foot; the contact elements' errors.
    pub fn with_sole(&self, sole: SoleMesh) -> Result<Self, PipelineError> {
        if sole.side != self.side {
            return Err(PipelineError::Model {
                reason: format!(
                    "the sole is of the {} foot but the trial's is the {}; give a sole of the trial's foot",
                    side_name(sole.side),
                    side_name(self.side)
                ),
            });
        }
        let elements = ContactElements::from_sole(&sole).at("contact elements")?;
        let mut out = self.clone();
        out.loads = self.loads_on(&sole);
        out.sole = sole;
        out.elements = elements;
        Ok(out)
    }
}

impl PreparedTrial {
    /// The loads with every start pose found again on `sole` (a sole of this foot whose
    /// landmarks moved, as a personal outline moves them).
    pub(crate) fn loads_on(&self, sole: &SoleMesh) -> Vec<LoadFrame> {
        let mut loads = self.loads.clone();
        for load in &mut loads {
            (load.start, load.mtp_angle_rad) = self.start_poses.at(sole, load.t_s);
        }
        loads
    }
}

fn side_name(side: Side) -> &'static str {
    match side {
        Side::Left => "left",
        Side::Right => "right",
    }
}

/// The lab placement of a recording's grid.
fn sensor_grid(maps: &MapSeries, rec: &MeasuredPressure) -> SensorGrid {
    SensorGrid {
        rows: maps.rows,
        cols: maps.cols,
        row_pitch_m: maps.row_pitch_m,
        col_pitch_m: maps.col_pitch_m,
        origin_m: DVec2::from_array(rec.placement.origin_m),
        angle_rad: rec.placement.angle_rad,
    }
}

/// Prepares the first pressure recording of `trial` (seed 000_fd93c816cbd773c1.txt sections
/// 2.3-2.4) in six steps (`steps.rs`): the footprints from the per-frame total load and the
/// chosen footprint's frames cut out (nothing per frame is allocated for the rest of the
/// recording); the side; the foot frame from the foot markers when they lie over the grid (else
/// from the footprint); the masks and a sole of the subject's size (else the footprint's); the
/// loads from the first force plate when it covers the stance over the grid (else from the
/// maps); the instants.
///
/// # Performance
/// Work and memory beyond the recording itself grow with the footprint's frames, not the
/// recording's: the whole recording is read twice in place (total load, the stances' peak
/// images), and one f64 per frame is kept for the total load.
///
/// # Errors
/// [`PipelineError`] naming the step: no pressure, no (complete) stance, registration, masks,
/// sole, or instants.
pub fn prepare(trial: &Trial, options: &PrepareOptions) -> Result<PreparedTrial, PipelineError> {
    let full = trial.pressure.first().ok_or(PipelineError::NoPressure)?;
    if full.layout.grid_m().is_none() {
        return Err(CompareError::NotAGrid).at("pressure recording 0");
    }
    let (footprints, stance_index) = steps::footprint(full, options)?;
    let footprint = &footprints[stance_index];
    let window = steps::footprint_window(&footprint.stance, full.frame_count());
    steps::check_window_size(&window, full.cells(), options.max_prepared_values)?;
    let first_frame = window.start;
    let keep = footprint.region.as_ref().map(|r| r.cells.as_slice());
    let mut rec = full.window(window, keep).at("pressure recording 0")?;
    let stance = steps::in_window(&footprint.stance, first_frame);
    let mut notes = Vec::new();
    let measured = steps::without_artefact_lines(&mut rec, &stance, &mut notes)?;
    let total = rec.total_force_series_n().at("total load")?;
    let several_feet = footprint.region.is_some();
    let times_s: Vec<f64> = (0..measured.frame_count())
        .map(|f| measured.time_s(f))
        .collect();
    let mid_t = 0.5 * (stance.start_s + stance.end_s);
    let recording = Recording {
        rec: &rec,
        measured: &measured,
    };
    let (side, side_evidence) = match options.side {
        Some(side) => (side, steps::side_set(side, &recording, &stance, &mut notes)),
        None => steps::side(trial, &recording, &stance, several_feet, &mut notes),
    };
    let markers = steps::markers_over_grid(trial, side, &recording, mid_t, &mut notes);
    let registered = steps::registration(trial, &recording, &stance, side, markers, mid_t)?;
    let (masks, sole, elements) = steps::masks_and_sole(&measured, side, &registered)?;
    let start_poses = StartPoses::new(markers, &rec, &registered.frame);
    let drive_inputs = DriveInputs {
        recording: &recording,
        stance: &stance,
        total_n: &total,
        times_s: &times_s,
        poses: &start_poses,
        sole: &sole,
        several_feet,
    };
    let (loads, drive) = steps::drive_and_loads(trial, &drive_inputs, options, &mut notes)?;
    let instants = steps::instants(&measured, &masks, markers, &times_s, &stance)?;
    let stances = footprints.iter().map(|f| f.stance).collect();
    Ok(PreparedTrial {
        grid: sensor_grid(&measured, &rec),
        measured,
        side,
        side_evidence,
        footprints,
        stances,
        first_frame,
        stance_index,
        stance,
        instants,
        frame: registered.frame,
        dims: registered.dims,
        masks,
        sole,
        elements,
        loads,
        start_poses,
        times_s,
        drive,
        registration: registered.registration,
        notes,
    })
}

/// Where a trial read for one footprint comes from (a long recording of which only that
/// footprint's frames were read): the recording frame its first frame is, and every footprint of
/// the whole recording (frames of the recording, as [`PreparedTrial::footprints`] lists them).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordingWindow {
    /// The recording frame of the trial's frame 0.
    pub first_frame: usize,
    /// Every footprint of the recording.
    pub footprints: Vec<Footprint>,
}

/// [`prepare`] of a trial that holds only some frames of a recording (`window` says which and
/// lists the recording's footprints): `options.stance` indexes `window.footprints`, and the
/// prepared trial's footprints, stances, stance index and first frame are the recording's, as
/// [`prepare`] on the whole recording gives them.
///
/// # Errors
/// [`prepare`]'s; [`PipelineError::StanceIndex`] or [`PipelineError::NoCompleteStance`] on
/// `window.footprints`; [`PipelineError::Model`] when the trial's frames do not hold the
/// chosen footprint.
pub fn prepare_window(
    trial: &Trial,
    options: &PrepareOptions,
    window: &RecordingWindow,
) -> Result<PreparedTrial, PipelineError> {
    let index = steps::choose_footprint(&window.footprints, options.stance)?;
    let chosen = window.footprints[index].stance;
    let rec = trial.pressure.first().ok_or(PipelineError::NoPressure)?;
    let total = rec.total_force_series_n().at("total load")?;
    let local =
        find_footprints(rec, &total, &StanceThresholds::default()).at("detecting stances")?;
    let held = local.iter().position(|f| {
        f.stance.first + window.first_frame == chosen.first
            && f.stance.end + window.first_frame == chosen.end
    });
    let Some(local_index) = held else {
        return Err(PipelineError::Model {
            reason: format!(
                "the frames read (from recording frame {}) do not hold stance {index} (frames {}..{}); read the recording whole",
                window.first_frame, chosen.first, chosen.end
            ),
        });
    };
    let mut prepared = prepare(
        trial,
        &PrepareOptions {
            stance: Some(local_index),
            ..*options
        },
    )?;
    prepared.first_frame += window.first_frame;
    prepared.stances = window.footprints.iter().map(|f| f.stance).collect();
    prepared.footprints.clone_from(&window.footprints);
    prepared.stance_index = index;
    Ok(prepared)
}
