//! The steps of [`crate::prepare`], in order: the stance, the side, the registration (seed 000
//! Fig. 3's foot frame), the masks and the sole, the drive and its loads, the instants. Each
//! step adds to `notes` why it left out something the trial holds.

use glam::{DQuat, DVec2, DVec3};
use stancelab_compare::{
    area_force_series_n, artefact_lines, detect_instants, find_footprints, foot_frame_from_markers,
    foot_marker_height_m, lab_to_grid_m, register_from_footprint, side_evidence, Area,
    FloorLandmarks, FootDimensions, FootFrame, Footprint, InstantInputs, LineDirection, MapSeries,
    RegionMasks, SideEvidence, StanceInstants, StanceInterval, StanceThresholds, Subarea,
};
use stancelab_core::geometry::{ContactElements, Side, SoleMesh, SoleParams};
use stancelab_core::solve::LoadFrame;
use stancelab_core::Pose;
use stancelab_trial::kinetics::{FootMarkers, ForcePlate, Markers};
use stancelab_trial::{MeasuredPressure, Trial, TrialError};

use crate::error::{AtStage, PipelineError};
use crate::markers::{marker_at, marker_frame, pose_from_markers, usable_markers};
use crate::prepare::{Drive, PrepareOptions, Registration};

/// The measured recording as the steps see it: its maps and where its grid lies in the lab.
pub(crate) struct Recording<'a> {
    /// The trial's first pressure recording.
    pub rec: &'a MeasuredPressure,
    /// Its maps.
    pub measured: &'a MapSeries,
}

impl Recording<'_> {
    /// Whether a lab point lies over the grid. Markers (and plates) only count there: an insole
    /// moves with the foot and an unplaced recording has no lab position, so lab markers say
    /// nothing about it.
    pub fn on_grid(&self, lab: DVec3) -> bool {
        let m = self.measured;
        let (grid_w, grid_h) = (m.cols as f64 * m.col_pitch_m, m.rows as f64 * m.row_pitch_m);
        let g = lab_to_grid_m(&self.rec.placement, lab.truncate());
        (0.0..=grid_w).contains(&g.x) && (0.0..=grid_h).contains(&g.y)
    }
}

/// Frames prepared either side of the stance: enough for the frame-differencing estimates
/// (the noise floor's cubic prediction from the frames either side) at the stance's ends.
pub(crate) const WINDOW_MARGIN_FRAMES: usize = 3;

/// Step 1: every footprint of the recording (`compare::find_footprints` on its per-frame
/// total load: one per stance of one foot) and the index of the one to use (the requested one,
/// else the first complete one).
pub(crate) fn footprint(
    full: &MeasuredPressure,
    options: &PrepareOptions,
) -> Result<(Vec<Footprint>, usize), PipelineError> {
    let total = full.total_force_series_n().at("total load")?;
    let footprints =
        find_footprints(full, &total, &StanceThresholds::default()).at("detecting stances")?;
    let index = choose_footprint(&footprints, options.stance)?;
    Ok((footprints, index))
}

/// The index of the footprint to use: `requested`, else the first complete one.
///
/// # Errors
/// [`PipelineError::StanceIndex`] past the end; [`PipelineError::NoCompleteStance`] when none
/// is complete.
pub fn choose_footprint(
    footprints: &[Footprint],
    requested: Option<usize>,
) -> Result<usize, PipelineError> {
    match requested {
        Some(k) if k < footprints.len() => Ok(k),
        Some(k) => Err(PipelineError::StanceIndex {
            requested: k,
            found: footprints.len(),
        }),
        None => footprints.iter().position(|f| f.stance.complete).ok_or(
            PipelineError::NoCompleteStance {
                found: footprints.len(),
            },
        ),
    }
}

/// The recording's frames prepared for `stance`: its frames and 3 frames either side (enough
/// for frame-differencing estimates at the stance's ends), within the recording's `frames`.
#[must_use]
pub fn footprint_window(stance: &StanceInterval, frames: usize) -> std::ops::Range<usize> {
    stance.first.saturating_sub(WINDOW_MARGIN_FRAMES)
        ..(stance.end + WINDOW_MARGIN_FRAMES).min(frames)
}

/// Refuses a window of more than `limit` values (frames x `cells`), before anything of it is
/// allocated.
pub(crate) fn check_window_size(
    window: &std::ops::Range<usize>,
    cells: usize,
    limit: Option<usize>,
) -> Result<(), PipelineError> {
    let frames = window.len();
    match limit {
        Some(limit) if frames.saturating_mul(cells) > limit => Err(PipelineError::TooLarge {
            frames,
            cells,
            limit,
            max_frames: limit / cells.max(1),
        }),
        _ => Ok(()),
    }
}

/// `stance` (frames of the recording) in frames of the window starting at recording frame
/// `first_frame`.
pub(crate) fn in_window(stance: &StanceInterval, first_frame: usize) -> StanceInterval {
    StanceInterval {
        first: stance.first - first_frame,
        end: stance.end - first_frame,
        ..*stance
    }
}

/// Step 1b: the maps of the stance's frames, without the straight one-cell-wide lines a sensor
/// trace lights and a foot cannot (`compare::artefact_lines`): their cells are masked out of
/// `rec` (no sensor, no load), so neither the footprint, the loads read from the maps nor any
/// comparison sees them, and a note says which they were.
pub(crate) fn without_artefact_lines(
    rec: &mut MeasuredPressure,
    stance: &StanceInterval,
    notes: &mut Vec<String>,
) -> Result<MapSeries, PipelineError> {
    let measured = MapSeries::from_measured(rec).at("pressure recording 0")?;
    let lines = artefact_lines(&measured, stance).at("sensor artefact lines")?;
    if lines.is_empty() {
        return Ok(measured);
    }
    let cells: Vec<usize> = lines.iter().flat_map(|l| l.cells(rec.cols)).collect();
    let which: Vec<String> = lines
        .iter()
        .map(|l| {
            let (along, across) = match l.direction {
                LineDirection::Column => ("column", "rows"),
                LineDirection::Row => ("row", "columns"),
            };
            format!(
                "{along} {} {across} {}-{}",
                l.index,
                l.first,
                l.first + l.len - 1
            )
        })
        .collect();
    notes.push(format!(
        "{} cells left out as sensor artefacts (0-based grid indices: {}): each a straight run one \
         cell wide with nothing loaded on either side, which a sensor trace makes and a foot cannot",
        cells.len(),
        which.join("; ")
    ));
    rec.mask_cells(&cells);
    MapSeries::from_measured(rec).at("pressure recording 0")
}

/// Step 2: the side: the subject's or the recording's, else the majority of the footprint's
/// cues (`compare::side_evidence`: the arch, an insole's toe box, the hallux), else right; the
/// evidence is returned when the side was read from it, and a note says what each cue read.
///
/// On a plate that held several feet (`several_feet`) the side the trial declares is the
/// subject's or the recording's, not each footprint's, so every footprint is read from its cues.
pub(crate) fn side(
    trial: &Trial,
    recording: &Recording<'_>,
    stance: &StanceInterval,
    several_feet: bool,
    notes: &mut Vec<String>,
) -> (Side, Option<SideEvidence>) {
    let declared = trial
        .subject
        .as_ref()
        .and_then(|s| s.side)
        .or(recording.rec.foot);
    if let Some(s) = declared.filter(|_| !several_feet) {
        return (s, None);
    }
    match side_evidence(recording.measured, stance) {
        Ok(evidence) => {
            notes.push(format!(
                "the trial does not say which foot: {} (give the side to override it: `--side`, or Side in the page)",
                evidence.summary()
            ));
            (evidence.side, Some(evidence))
        }
        Err(e) => {
            notes.push(format!(
                "the trial does not say which foot and its footprint cannot be read ({e}): right foot (give the side to override it: `--side`, or Side in the page)"
            ));
            (Side::Right, None)
        }
    }
}

/// Step 2 with the side given ([`crate::PrepareOptions::side`]): the footprint's cues are still
/// read, and a note says whether they agree (or that they could not be read); their evidence
/// is returned when they could.
pub(crate) fn side_set(
    side: Side,
    recording: &Recording<'_>,
    stance: &StanceInterval,
    notes: &mut Vec<String>,
) -> Option<SideEvidence> {
    let name = if side == Side::Left { "left" } else { "right" };
    match side_evidence(recording.measured, stance) {
        Ok(evidence) => {
            let agree = if evidence.side == side {
                "they agree"
            } else {
                "they disagree"
            };
            notes.push(format!(
                "the {name} foot, as set; the footprint's cues: {} ({agree})",
                evidence.summary()
            ));
            Some(evidence)
        }
        Err(e) => {
            notes.push(format!(
                "the {name} foot, as set; the footprint's cues cannot be read ({e})"
            ));
            None
        }
    }
}

/// The foot markers of `side` when they lie over the grid at midstance `mid_t` (s).
pub(crate) fn markers_over_grid<'a>(
    trial: &'a Trial,
    side: Side,
    recording: &Recording<'_>,
    mid_t: f64,
    notes: &mut Vec<String>,
) -> Option<(&'a Markers, FootMarkers)> {
    usable_markers(trial, side).filter(|(m, foot)| {
        let k = marker_frame(m, mid_t);
        let over = [foot.heel, foot.first_metatarsal_head, foot.fifth_metatarsal_head]
            .into_iter()
            .all(|i| marker_at(m, k, i).is_some_and(|p| recording.on_grid(p)));
        if !over {
            notes.push(
                "foot markers do not lie over the pressure grid at midstance: registered from the footprint"
                    .to_owned(),
            );
        }
        over
    })
}

/// What step 3 finds: seed 000 Fig. 3's foot frame on the grid, the foot's size, the floor
/// landmarks of the masks, and how the frame was found.
pub(crate) struct Registered {
    /// Seed 000's foot frame on the grid.
    pub frame: FootFrame,
    /// Foot length and width.
    pub dims: FootDimensions,
    /// Malleoli and metatarsal heads on the floor, grid frame.
    pub landmarks: FloorLandmarks,
    /// Markers or footprint.
    pub registration: Registration,
}

/// Step 3: the foot frame from the foot markers at midstance `mid_t` (s) when they lie over the
/// grid, else from the footprint; the subject's foot size when given, else the footprint's.
pub(crate) fn registration(
    trial: &Trial,
    recording: &Recording<'_>,
    stance: &StanceInterval,
    side: Side,
    markers: Option<(&Markers, FootMarkers)>,
    mid_t: f64,
) -> Result<Registered, PipelineError> {
    let footprint = register_from_footprint(recording.measured, stance, Some(side))
        .at("registering from the footprint");
    let subject_dims = trial
        .subject
        .as_ref()
        .and_then(|s| Some(FootDimensions::new(s.foot_length_m?, s.foot_width_m?)))
        .transpose()
        .at("subject foot size")?;
    let Some((m, foot)) = markers else {
        let r = footprint?;
        return Ok(Registered {
            frame: r.frame,
            dims: subject_dims.unwrap_or(r.dims),
            landmarks: r.landmarks,
            registration: Registration::Footprint,
        });
    };
    let placement = &recording.rec.placement;
    let k = marker_frame(m, mid_t);
    let frame =
        foot_frame_from_markers(m, &foot, k, placement, side).at("registering from markers")?;
    let dims = match subject_dims {
        Some(d) => d,
        None => footprint?.dims,
    };
    let floor =
        |i: Option<usize>| marker_at(m, k, i).map(|p| lab_to_grid_m(placement, p.truncate()));
    let landmarks = match (
        floor(foot.medial_malleolus),
        floor(foot.lateral_malleolus),
        floor(foot.first_metatarsal_head),
        floor(foot.fifth_metatarsal_head),
    ) {
        (Some(a), Some(b), Some(c), Some(d)) => FloorLandmarks {
            medial_malleolus_m: a,
            lateral_malleolus_m: b,
            mth1_m: c,
            mth5_m: d,
        },
        _ => FloorLandmarks::typical(&frame, &dims).at("typical landmarks")?,
    };
    Ok(Registered {
        frame,
        dims,
        landmarks,
        registration: Registration::Markers,
    })
}

/// Step 4: the region masks on the grid and a parametric sole of the foot's size with its
/// contact elements.
pub(crate) fn masks_and_sole(
    measured: &MapSeries,
    side: Side,
    registered: &Registered,
) -> Result<(RegionMasks, SoleMesh, ContactElements), PipelineError> {
    let (frame, dims) = (&registered.frame, &registered.dims);
    let masks =
        RegionMasks::build(measured, frame, dims, &registered.landmarks).at("region masks")?;
    let sole = SoleMesh::generate(&SoleParams::new(side, dims.length_m, dims.width_m))
        .at("sole of the subject's size")?;
    let elements = ContactElements::from_sole(&sole).at("contact elements")?;
    Ok((masks, sole, elements))
}

/// Where each load frame's start pose comes from: the foot markers (the rigid transform
/// carrying the sole's landmarks onto them, so it depends on the sole), else a flat foot on the
/// foot frame.
#[derive(Clone, Debug)]
pub(crate) struct StartPoses {
    /// The foot markers over the grid, when used.
    pub markers: Option<(Markers, FootMarkers)>,
    /// A flat foot with its heel on the foot frame's origin, heading along it, 1 cm up.
    pub flat: Pose,
}

impl StartPoses {
    /// The start poses of a trial registered to `frame` on `rec`'s grid.
    pub fn new(
        markers: Option<(&Markers, FootMarkers)>,
        rec: &MeasuredPressure,
        frame: &FootFrame,
    ) -> Self {
        let placement = &rec.placement;
        let heel_lab = DVec2::from_array(placement.to_lab_m(frame.origin_m.to_array()));
        let ahead =
            DVec2::from_array(placement.to_lab_m((frame.origin_m + frame.anterior).to_array()));
        let anterior = ahead - heel_lab;
        let q = DQuat::from_rotation_z(libm::atan2(anterior.y, anterior.x));
        Self {
            markers: markers.map(|(m, foot)| (m.clone(), foot)),
            flat: Pose::at_rest(heel_lab.extend(0.01), q),
        }
    }

    /// The start pose and MTP angle of `sole` at `t_s` (s).
    pub fn at(&self, sole: &SoleMesh, t_s: f64) -> (Pose, Option<f64>) {
        self.markers
            .as_ref()
            .and_then(|(m, foot)| pose_from_markers(sole, m, foot, marker_frame(m, t_s)))
            .unwrap_or((self.flat, None))
    }
}

/// Fills missing centres of pressure (unloaded samples) with the last earlier one, and
/// leading gaps with the first one.
fn fill_cops(cops: &[Option<DVec2>]) -> Vec<DVec2> {
    let mut last = cops.iter().flatten().next().copied().unwrap_or(DVec2::ZERO);
    cops.iter()
        .map(|c| {
            if let Some(v) = c {
                last = *v;
            }
            last
        })
        .collect()
}

fn load_frame(t_s: f64, force_n: f64, cop_m: DVec2, start: (Pose, Option<f64>)) -> LoadFrame {
    LoadFrame {
        t_s,
        vertical_force_n: force_n.max(0.0),
        cop_m,
        start: start.0,
        mtp_angle_rad: start.1,
    }
}

/// What step 5 is given: the recording, the stance, the measured total load (N) and frame
/// times (s), and the start poses on the sole.
pub(crate) struct DriveInputs<'a> {
    /// The recording and its maps.
    pub recording: &'a Recording<'a>,
    /// The stance used.
    pub stance: &'a StanceInterval,
    /// Measured total load per frame, N.
    pub total_n: &'a [f64],
    /// Measured frame times, s.
    pub times_s: &'a [f64],
    /// Where the start poses come from.
    pub poses: &'a StartPoses,
    /// The sole the start poses are found on.
    pub sole: &'a SoleMesh,
    /// Whether the plate held other feet during this footprint's stance.
    pub several_feet: bool,
}

/// The trial's first force plate when it covers the stance and its centre of pressure lies
/// over the grid at midstance (unless the maps were asked for).
fn usable_plate<'a>(
    trial: &'a Trial,
    inputs: &DriveInputs<'_>,
    options: &PrepareOptions,
    notes: &mut Vec<String>,
) -> Option<&'a ForcePlate> {
    let plate = match options.drive {
        Some(Drive::Pressure) => None,
        _ => trial.force_plates.first(),
    };
    if let Some(plate) = plate.filter(|_| inputs.several_feet) {
        notes.push(format!(
            "force plate `{}` measures every foot on the pressure plate together: driven by this footprint's pressure maps",
            plate.name
        ));
        return None;
    }
    let (stance, measured) = (inputs.stance, inputs.recording.measured);
    let mid_t = 0.5 * (stance.start_s + stance.end_s);
    plate.filter(|plate| {
        let span = plate.time_s(0)..=plate.time_s(plate.len().saturating_sub(1));
        let slack = 1.0 / measured.rate_hz;
        let covers = *span.start() <= stance.start_s + slack && *span.end() >= stance.end_s - slack;
        let k = ((mid_t - plate.t0_s) * plate.rate_hz).round().max(0.0) as usize;
        let over = plate
            .cop_m
            .get(k)
            .map(|c| DVec3::from_array(*c))
            .is_some_and(|c| c.is_finite() && inputs.recording.on_grid(c));
        if !(covers && over) {
            notes.push(format!(
                "force plate `{}` does not cover the stance or its centre of pressure is off the grid: driven by the pressure maps",
                plate.name
            ));
        }
        covers && over
    })
}

/// Step 5: the loads driving the simulation: the force plate's vertical force and centre of
/// pressure when it covers the stance over the grid, else the maps' total load and load
/// centroid; each frame starts from [`StartPoses::at`].
pub(crate) fn drive_and_loads(
    trial: &Trial,
    inputs: &DriveInputs<'_>,
    options: &PrepareOptions,
    notes: &mut Vec<String>,
) -> Result<(Vec<LoadFrame>, Drive), PipelineError> {
    let plate = usable_plate(trial, inputs, options, notes);
    if options.drive == Some(Drive::ForcePlate) && plate.is_none() {
        return Err(PipelineError::NoForcePlate {
            reason: notes
                .last()
                .cloned()
                .unwrap_or_else(|| "the trial has no force plate".to_owned()),
        });
    }
    let start_at = |t: f64| inputs.poses.at(inputs.sole, t);
    if let Some(plate) = plate {
        let cops: Vec<Option<DVec2>> = plate
            .cop_m
            .iter()
            .map(|c| {
                let v = DVec2::new(c[0], c[1]);
                v.is_finite().then_some(v)
            })
            .collect();
        // The plate's samples over the prepared frames, and one either side.
        let slack = 1.0 / plate.rate_hz;
        let span = match (inputs.times_s.first(), inputs.times_s.last()) {
            (Some(&a), Some(&b)) => (a - slack)..=(b + slack),
            _ => f64::NEG_INFINITY..=f64::INFINITY,
        };
        let loads = plate
            .force_n
            .iter()
            .zip(fill_cops(&cops))
            .enumerate()
            .filter(|(i, _)| span.contains(&plate.time_s(*i)))
            .map(|(i, (f, cop))| {
                let t = plate.time_s(i);
                load_frame(t, f[2], cop, start_at(t))
            })
            .collect();
        return Ok((loads, Drive::ForcePlate));
    }
    let (rec, measured) = (inputs.recording.rec, inputs.recording.measured);
    let cops = (0..measured.frame_count())
        .map(|f| {
            Ok(rec
                .load_centroid_m(f)?
                .map(|c| DVec2::from_array(rec.placement.to_lab_m(c))))
        })
        .collect::<Result<Vec<_>, TrialError>>()
        .at("load centroids")?;
    let loads = inputs
        .times_s
        .iter()
        .zip(inputs.total_n)
        .zip(fill_cops(&cops))
        .map(|((&t, &f), cop)| load_frame(t, f, cop, start_at(t)))
        .collect();
    Ok((loads, Drive::Pressure))
}

/// Step 6: the stance instants from the measured maps (and the foot markers' height when there
/// are markers).
pub(crate) fn instants(
    measured: &MapSeries,
    masks: &RegionMasks,
    markers: Option<(&Markers, FootMarkers)>,
    times_s: &[f64],
    stance: &StanceInterval,
) -> Result<StanceInstants, PipelineError> {
    let hind = area_force_series_n(measured, masks, Area::Subarea(Subarea::Hindfoot))
        .at("hindfoot force")?;
    let fore = area_force_series_n(measured, masks, Area::Subarea(Subarea::Forefoot))
        .at("forefoot force")?;
    let foot_total = area_force_series_n(measured, masks, Area::Foot).at("foot force")?;
    let heights = markers
        .map(|(m, foot)| foot_marker_height_m(m, &foot, times_s))
        .transpose()
        .at("foot marker height")?;
    detect_instants(
        &InstantInputs {
            total_force_n: &foot_total,
            hindfoot_force_n: Some(&hind),
            forefoot_force_n: Some(&fore),
            foot_marker_height_m: heights.as_deref(),
        },
        stance,
    )
    .at("stance instants")
}
