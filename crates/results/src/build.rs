//! Assembling a [`ResultsDocument`] from a simulated stance and its measurement.

use stancelab_compare::{MapSeries, StanceInstants, StanceInterval};
use stancelab_core::geometry::SoleMesh;
use stancelab_core::raster::SensorGrid;
use stancelab_core::solve::{LoadFrame, StanceResult};
use stancelab_core::Pose;

use crate::document::{
    ForceTrack, GridPlacement, InstantEntry, MapsSection, ModelSection, PoseTracks,
    ResultsDocument, SegmentTrack, SimulationSection, TrialSection, Units, FORMAT, VERSION,
};
use crate::error::{length, ResultsError};
use crate::sole_section::sole_section;

/// Default limit on exported simulation frames: a force plate at 1 kHz gives ~700 frames per
/// stance; 200 keep the document near 10 MB with a 2,800-triangle sole and still give a
/// frame every few milliseconds of a typical 0.6-0.8 s stance.
pub const DEFAULT_MAX_FRAMES: usize = 200;

/// Everything a document is built from; the pipeline's `PreparedTrial` and `Simulation`
/// hold all of it.
#[derive(Clone, Copy, Debug)]
pub struct ResultsInput<'a> {
    /// Trial, subject, side, stance, drive, registration, notes.
    pub trial: &'a TrialSection,
    /// The model's name and its configuration JSON.
    pub model: &'a ModelSection,
    /// The simulated sole.
    pub sole: &'a SoleMesh,
    /// The simulation, element series kept.
    pub result: &'a StanceResult,
    /// The measured loads it was driven with, one per simulation frame.
    pub loads: &'a [LoadFrame],
    /// The measured maps (every frame of the recording).
    pub measured: &'a MapSeries,
    /// The simulation rasterised onto the measured grid at the measured frame times.
    pub simulated: &'a MapSeries,
    /// The measured grid's placement in the lab.
    pub grid: &'a SensorGrid,
    /// Instants of the stance, as samples of `measured`.
    pub instants: &'a StanceInstants,
    /// At most this many simulation frames are exported, evenly spread.
    pub max_frames: usize,
}

/// Indices of `times` inside `[start, end]`, evenly thinned to at most `max` (first and last
/// kept).
pub(crate) fn frames_in_span(times: &[f64], start_s: f64, end_s: f64, max: usize) -> Vec<usize> {
    let eps = 1e-9;
    let inside: Vec<usize> = (0..times.len())
        .filter(|&k| {
            times
                .get(k)
                .is_some_and(|&t| t >= start_s - eps && t <= end_s + eps)
        })
        .collect();
    let max = max.max(2);
    if inside.len() <= max {
        return inside;
    }
    let n = inside.len() - 1;
    (0..max)
        .filter_map(|i| inside.get((i * n + (max - 1) / 2) / (max - 1)).copied())
        .collect()
}

fn track(poses: impl Iterator<Item = Pose>) -> SegmentTrack {
    let (position_m, quaternion_wxyz) = poses
        .map(|p| {
            let q = p.orientation.normalize();
            (p.position_m.to_array(), [q.w, q.x, q.y, q.z])
        })
        .unzip();
    SegmentTrack {
        position_m,
        quaternion_wxyz,
    }
}

fn rounded(values: &[f64]) -> Vec<f64> {
    values.iter().map(|v| v.round()).collect()
}

fn nearest(times: &[f64], t: f64) -> usize {
    let mut best = 0;
    for (k, &x) in times.iter().enumerate() {
        if (x - t).abs() < (times.get(best).copied().unwrap_or(f64::INFINITY) - t).abs() {
            best = k;
        }
    }
    best
}

/// The measured and simulated maps of the stance's frames on the measured grid.
fn maps_section(
    input: &ResultsInput<'_>,
    stance: &StanceInterval,
) -> Result<MapsSection, ResultsError> {
    let (measured, simulated) = (input.measured, input.simulated);
    let map_frames = stance.first..stance.end;
    let frame = |maps: &MapSeries, f: usize| -> Result<Vec<f64>, ResultsError> {
        maps.frame(f)
            .map(rounded)
            .map_err(|_| ResultsError::Stance {
                first: stance.first,
                end: stance.end,
                frames: maps.frame_count(),
            })
    };
    Ok(MapsSection {
        grid: GridPlacement {
            rows: input.grid.rows,
            cols: input.grid.cols,
            row_pitch_m: input.grid.row_pitch_m,
            col_pitch_m: input.grid.col_pitch_m,
            origin_m: input.grid.origin_m.to_array(),
            angle_rad: input.grid.angle_rad,
        },
        sensor_mask: measured.sensor_mask.clone(),
        times_s: map_frames.clone().map(|f| measured.time_s(f)).collect(),
        measured_pa: map_frames
            .clone()
            .map(|f| frame(measured, f))
            .collect::<Result<_, _>>()?,
        simulated_pa: map_frames
            .map(|f| frame(simulated, f))
            .collect::<Result<_, _>>()?,
    })
}

/// Builds the document.
///
/// # Errors
/// [`ResultsError`] when the pieces do not fit together: no element series, element, frame,
/// load or map counts that differ, simulated maps on another grid, a stance outside the
/// measured frames.
pub fn build_document(input: &ResultsInput<'_>) -> Result<ResultsDocument, ResultsError> {
    let sole = sole_section(input.sole)?;
    let triangles = sole.triangle_segment.len();
    let result = input.result;
    let series = result
        .elements
        .as_ref()
        .ok_or(ResultsError::NoElementSeries)?;
    let frames = result.t_s.len();
    length("simulated element count", series.n_elements, triangles)?;
    length("simulated frame summaries", result.frames.len(), frames)?;
    length("simulated kinematics", result.kinematics.len(), frames)?;
    length("measured loads", input.loads.len(), frames)?;

    let (measured, simulated) = (input.measured, input.simulated);
    if (simulated.rows, simulated.cols) != (measured.rows, measured.cols) {
        return Err(ResultsError::Grid {
            rows: measured.rows,
            cols: measured.cols,
            sim_rows: simulated.rows,
            sim_cols: simulated.cols,
        });
    }
    length(
        "simulated map frames",
        simulated.frame_count(),
        measured.frame_count(),
    )?;
    let stance = input.trial.stance;
    if stance.first >= stance.end || stance.end > measured.frame_count() {
        return Err(ResultsError::Stance {
            first: stance.first,
            end: stance.end,
            frames: measured.frame_count(),
        });
    }

    let picked = frames_in_span(&result.t_s, stance.start_s, stance.end_s, input.max_frames);
    let hinge = input.sole.hinge();
    let mut poses = Vec::with_capacity(picked.len());
    let mut pressure_pa = Vec::with_capacity(picked.len());
    for &k in &picked {
        let frame = series.pressure_frame(k).ok_or(ResultsError::Length {
            what: "simulated element pressures".into(),
            found: series.pressure_pa.len(),
            expected: frames * triangles,
        })?;
        pressure_pa.push(rounded(frame));
        if let Some(kin) = result.kinematics.get(k) {
            poses.push((kin.segment_poses(Some(&hinge)), kin.mtp_angle_rad));
        }
    }
    let times_s: Vec<f64> = picked
        .iter()
        .filter_map(|&k| result.t_s.get(k).copied())
        .collect();
    let summaries = picked.iter().filter_map(|&k| result.frames.get(k));
    let loads = picked.iter().filter_map(|&k| input.loads.get(k));
    let simulation = SimulationSection {
        poses: PoseTracks {
            foot: track(poses.iter().map(|(p, _)| p.foot)),
            toes: track(poses.iter().map(|(p, _)| p.toes)),
        },
        mtp_angle_rad: poses.iter().map(|(_, a)| *a).collect(),
        pressure_pa,
        simulated: ForceTrack {
            force_n: summaries.clone().map(|s| s.force_n.to_array()).collect(),
            cop_m: summaries.map(|s| s.cop_m.map(|c| [c.x, c.y])).collect(),
        },
        measured: ForceTrack {
            force_n: loads
                .clone()
                .map(|l| [0.0, 0.0, l.vertical_force_n])
                .collect(),
            cop_m: loads
                .map(|l| (l.vertical_force_n > 0.0).then_some(l.cop_m.to_array()))
                .collect(),
        },
        times_s,
    };

    let maps = maps_section(input, &stance)?;
    length(
        "grid cells",
        measured.cells(),
        input.grid.rows * input.grid.cols,
    )?;

    let instants = InstantEntry::names(input.instants)
        .into_iter()
        .map(|(name, sample)| {
            let t_s = measured.time_s(sample);
            InstantEntry {
                name: name.to_owned(),
                t_s,
                map_frame: sample.clamp(stance.first, stance.end - 1) - stance.first,
                simulation_frame: nearest(&simulation.times_s, t_s),
            }
        })
        .collect();

    Ok(ResultsDocument {
        format: FORMAT.to_owned(),
        version: VERSION,
        units: Units::default(),
        trial: input.trial.clone(),
        model: input.model.clone(),
        sole,
        simulation,
        maps,
        instants,
        ankle: None,
    })
}
