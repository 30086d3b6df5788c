//! A measured trial made ready to simulate: its stance and instants, the seed 000 foot frame
//! and masks, a parametric sole of the subject's size, and the loads that drive it.
//!
//! Everything here is independent of the contact model, so a model change (the page's live
//! rerun, a calibration step) only repeats [`PreparedTrial::simulate`].

use glam::{DQuat, DVec2, DVec3};
use serde::{Deserialize, Serialize};
use stancelab_compare::{
    area_force_series_n, detect_instants, detect_stances, foot_frame_from_markers,
    foot_marker_height_m, lab_to_grid_m, register_from_footprint, side_from_outline, Area,
    FloorLandmarks, FootDimensions, FootFrame, InstantInputs, MapSeries, RegionMasks,
    StanceInstants, StanceInterval, StanceThresholds, Subarea,
};
use stancelab_core::geometry::{ContactElements, Side, SoleMesh, SoleParams};
use stancelab_core::raster::SensorGrid;
use stancelab_core::solve::LoadFrame;
use stancelab_core::Pose;
use stancelab_trial::{MeasuredPressure, Trial, TrialError};

use crate::error::{AtStage, PipelineError};
use crate::markers::{marker_at, marker_frame, pose_from_markers, usable_markers};

/// What [`prepare`] may be told.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PrepareOptions {
    /// Which detected stance to use (0-based); `None`: the first complete one.
    pub stance: Option<usize>,
    /// Where the loads come from; `None`: the first force plate when it covers the stance over
    /// the grid, else the maps.
    pub drive: Option<Drive>,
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
#[derive(Clone, Debug)]
pub struct PreparedTrial {
    /// The measured maps.
    pub measured: MapSeries,
    /// The measured grid placed in the lab, for rasterising.
    pub grid: SensorGrid,
    /// Which foot.
    pub side: Side,
    /// Every stance found in the measured total load.
    pub stances: Vec<StanceInterval>,
    /// Index of the one used.
    pub stance_index: usize,
    /// The one used.
    pub stance: StanceInterval,
    /// Its instants (frames of the measured series).
    pub instants: StanceInstants,
    /// Seed 000's foot frame on the grid.
    pub frame: FootFrame,
    /// Foot length and width.
    pub dims: FootDimensions,
    /// Region masks on the grid.
    pub masks: RegionMasks,
    /// The parametric sole of the subject's size.
    pub sole: SoleMesh,
    /// Its contact elements.
    pub elements: ContactElements,
    /// The loads (with start poses) driving the simulation.
    pub loads: Vec<LoadFrame>,
    /// The measured frame times, s.
    pub times_s: Vec<f64>,
    /// Where the loads come from.
    pub drive: Drive,
    /// How the foot frame was found.
    pub registration: Registration,
    /// Why markers or a plate present in the trial were not used.
    pub notes: Vec<String>,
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

/// A flat foot with its heel at `heel_lab` heading along `anterior_lab`, 1 cm up.
fn flat_pose(heel_lab: DVec2, anterior_lab: DVec2) -> Pose {
    let q = DQuat::from_rotation_z(anterior_lab.y.atan2(anterior_lab.x));
    Pose::at_rest(heel_lab.extend(0.01), q)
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

/// Prepares the first pressure recording of `trial` (seed 000_fd93c816cbd773c1.txt sections
/// 2.3-2.4): stances from the total load, the foot frame from the foot markers when they lie
/// over the grid (else from the footprint), masks, a sole of the subject's size (else the
/// footprint's), loads from the first force plate when it covers the stance over the grid
/// (else from the maps), and the instants.
///
/// # Errors
/// [`PipelineError`] naming the step: no pressure, no (complete) stance, registration, masks,
/// sole, or instants.
pub fn prepare(trial: &Trial, options: &PrepareOptions) -> Result<PreparedTrial, PipelineError> {
    let rec = trial.pressure.first().ok_or(PipelineError::NoPressure)?;
    let measured = MapSeries::from_measured(rec).at("pressure recording 0")?;
    let subject = trial.subject.as_ref();
    let declared = subject.and_then(|s| s.side).or(rec.foot);
    let total = rec.total_force_series_n().at("total load")?;
    let stances = detect_stances(
        &total,
        measured.rate_hz,
        measured.start_time_s,
        &StanceThresholds::default(),
    )
    .at("detecting stances")?;
    let stance_index = match options.stance {
        Some(k) if k < stances.len() => k,
        Some(k) => {
            return Err(PipelineError::StanceIndex {
                requested: k,
                found: stances.len(),
            })
        }
        None => stances
            .iter()
            .position(|s| s.complete)
            .ok_or(PipelineError::NoCompleteStance {
                found: stances.len(),
            })?,
    };
    let stance = stances[stance_index];
    let times_s: Vec<f64> = (0..measured.frame_count())
        .map(|f| measured.time_s(f))
        .collect();
    let mid_t = 0.5 * (stance.start_s + stance.end_s);

    // Markers (and plates) only count when they lie over the grid: an insole moves with the
    // foot and an unplaced recording has no lab position, so lab markers say nothing there.
    let placement = &rec.placement;
    let (grid_w, grid_h) = (
        measured.cols as f64 * measured.col_pitch_m,
        measured.rows as f64 * measured.row_pitch_m,
    );
    let on_grid = |lab: DVec3| {
        let g = lab_to_grid_m(placement, lab.truncate());
        (0.0..=grid_w).contains(&g.x) && (0.0..=grid_h).contains(&g.y)
    };
    let mut notes = Vec::new();
    // The side: the subject's or the recording's, else the insole's outline (its toe box bulges
    // to the big toe), else the footprint's arch, else right.
    let side = match declared {
        Some(s) => s,
        None => match register_from_footprint(&measured, &stance, None) {
            Ok(r) => {
                let (side, from) = match side_from_outline(&measured, &r.frame) {
                    Some(s) => (s, "the insole's outline"),
                    None => (r.frame.side, "the footprint's arch"),
                };
                notes.push(format!(
                    "the trial does not say which foot: {} foot, from {from} (set the subject's side to override)",
                    match side {
                        Side::Left => "left",
                        Side::Right => "right",
                    }
                ));
                side
            }
            Err(_) => Side::Right,
        },
    };
    let markers = usable_markers(trial, side).filter(|(m, foot)| {
        let k = marker_frame(m, mid_t);
        let over = [foot.heel, foot.first_metatarsal_head, foot.fifth_metatarsal_head]
            .into_iter()
            .all(|i| marker_at(m, k, i).is_some_and(on_grid));
        if !over {
            notes.push(
                "foot markers do not lie over the pressure grid at midstance: registered from the footprint"
                    .to_owned(),
            );
        }
        over
    });
    let footprint = register_from_footprint(&measured, &stance, Some(side))
        .at("registering from the footprint");
    let subject_dims = subject
        .and_then(|s| Some(FootDimensions::new(s.foot_length_m?, s.foot_width_m?)))
        .transpose()
        .at("subject foot size")?;
    let (frame, dims, landmarks, registration) = match markers {
        Some((m, foot)) => {
            let k = marker_frame(m, mid_t);
            let frame = foot_frame_from_markers(m, &foot, k, placement, side)
                .at("registering from markers")?;
            let dims = match subject_dims {
                Some(d) => d,
                None => footprint?.dims,
            };
            let floor = |i: Option<usize>| {
                marker_at(m, k, i).map(|p| lab_to_grid_m(placement, p.truncate()))
            };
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
            (frame, dims, landmarks, Registration::Markers)
        }
        None => {
            let r = footprint?;
            let dims = subject_dims.unwrap_or(r.dims);
            (r.frame, dims, r.landmarks, Registration::Footprint)
        }
    };
    let masks = RegionMasks::build(&measured, &frame, &dims, &landmarks).at("region masks")?;

    let sole = SoleMesh::generate(&SoleParams::new(side, dims.length_m, dims.width_m))
        .at("sole of the subject's size")?;
    let elements = ContactElements::from_sole(&sole).at("contact elements")?;

    // Loads: the force plate when it covers the stance over the grid, else the maps.
    let heel_lab = DVec2::from_array(placement.to_lab_m(frame.origin_m.to_array()));
    let ahead = DVec2::from_array(placement.to_lab_m((frame.origin_m + frame.anterior).to_array()));
    let flat = flat_pose(heel_lab, ahead - heel_lab);
    let start_at = |t: f64| -> (Pose, Option<f64>) {
        markers
            .and_then(|(m, foot)| pose_from_markers(&sole, m, &foot, marker_frame(m, t)))
            .unwrap_or((flat, None))
    };
    let plate = match options.drive {
        Some(Drive::Pressure) => None,
        _ => trial.force_plates.first(),
    };
    let plate = plate.filter(|plate| {
        let span = plate.time_s(0)..=plate.time_s(plate.len().saturating_sub(1));
        let slack = 1.0 / measured.rate_hz;
        let covers = *span.start() <= stance.start_s + slack && *span.end() >= stance.end_s - slack;
        let k = ((mid_t - plate.t0_s) * plate.rate_hz).round().max(0.0) as usize;
        let over = plate
            .cop_m
            .get(k)
            .map(|c| DVec3::from_array(*c))
            .is_some_and(|c| c.is_finite() && on_grid(c));
        if !(covers && over) {
            notes.push(format!(
                "force plate `{}` does not cover the stance or its centre of pressure is off the grid: driven by the pressure maps",
                plate.name
            ));
        }
        covers && over
    });
    if options.drive == Some(Drive::ForcePlate) && plate.is_none() {
        return Err(PipelineError::NoForcePlate {
            reason: notes
                .last()
                .cloned()
                .unwrap_or_else(|| "the trial has no force plate".to_owned()),
        });
    }
    let (loads, drive) = match plate {
        Some(plate) => {
            let cops: Vec<Option<DVec2>> = plate
                .cop_m
                .iter()
                .map(|c| {
                    let v = DVec2::new(c[0], c[1]);
                    v.is_finite().then_some(v)
                })
                .collect();
            let loads = plate
                .force_n
                .iter()
                .zip(fill_cops(&cops))
                .enumerate()
                .map(|(i, (f, cop))| {
                    let t = plate.time_s(i);
                    load_frame(t, f[2], cop, start_at(t))
                })
                .collect();
            (loads, Drive::ForcePlate)
        }
        None => {
            let cops = (0..measured.frame_count())
                .map(|f| {
                    Ok(rec
                        .load_centroid_m(f)?
                        .map(|c| DVec2::from_array(placement.to_lab_m(c))))
                })
                .collect::<Result<Vec<_>, TrialError>>()
                .at("load centroids")?;
            let loads = times_s
                .iter()
                .zip(&total)
                .zip(fill_cops(&cops))
                .map(|((&t, &f), cop)| load_frame(t, f, cop, start_at(t)))
                .collect();
            (loads, Drive::Pressure)
        }
    };

    // Instants from the measured maps (and the foot markers' height when there are markers).
    let hind = area_force_series_n(&measured, &masks, Area::Subarea(Subarea::Hindfoot))
        .at("hindfoot force")?;
    let fore = area_force_series_n(&measured, &masks, Area::Subarea(Subarea::Forefoot))
        .at("forefoot force")?;
    let foot_total = area_force_series_n(&measured, &masks, Area::Foot).at("foot force")?;
    let heights = markers
        .map(|(m, foot)| foot_marker_height_m(m, &foot, &times_s))
        .transpose()
        .at("foot marker height")?;
    let instants = detect_instants(
        &InstantInputs {
            total_force_n: &foot_total,
            hindfoot_force_n: Some(&hind),
            forefoot_force_n: Some(&fore),
            foot_marker_height_m: heights.as_deref(),
        },
        &stance,
    )
    .at("stance instants")?;

    Ok(PreparedTrial {
        grid: sensor_grid(&measured, rec),
        measured,
        side,
        stances,
        stance_index,
        stance,
        instants,
        frame,
        dims,
        masks,
        sole,
        elements,
        loads,
        times_s,
        drive,
        registration,
        notes,
    })
}
