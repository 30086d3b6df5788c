//! Registration without markers: the foot frame and size from the peak-pressure footprint of a stance.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use stancelab_core::geometry::footprint::{measure, FootprintShape, PressureImage};
use stancelab_core::geometry::Side;

use crate::{CompareError, FloorLandmarks, FootDimensions, FootFrame, MapSeries, StanceInterval};

/// A cell belongs to the footprint when its peak over stance reaches this fraction of the image's peak:
/// core's `FitOptions` default (5 %), with which the default sole's outline matches the MUN104 template.
pub const FOOTPRINT_THRESHOLD_FRACTION: f64 = 0.05;

/// Foot frame, size and landmarks found from a footprint, with the footprint itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootprintRegistration {
    /// Origin at the heel point, anterior along the principal axis.
    pub frame: FootFrame,
    /// Length along and width across the axis of the loaded cells.
    pub dims: FootDimensions,
    /// Landmarks at typical proportions ([`FloorLandmarks::typical`]).
    pub landmarks: FloorLandmarks,
    /// Loaded cells (peak over stance at or above [`FOOTPRINT_THRESHOLD_FRACTION`] of its maximum).
    pub loaded: Vec<bool>,
    /// The largest pressure of each cell over stance, Pa.
    pub peak_pa: Vec<f64>,
}

/// Registers a stance from its footprint: the max-over-stance image thresholded at
/// [`FOOTPRINT_THRESHOLD_FRACTION`], measured by `core::geometry::footprint::measure` (heel point, principal
/// axis, length, width, side from the arch). `side` overrides the side found (give it for in-shoe insoles,
/// whose outline hides the arch).
///
/// Core orients the axis by the wider forefoot; an insole's loaded toes can make the front look narrow, so
/// the axis is then checked against the stance's load progression (heel strike to push-off, seed 000
/// section 2.3): when the force-weighted mean centre of pressure of the last [`PROGRESSION_WINDOW`] of
/// stance lies behind that of the first by more than [`PROGRESSION_MIN_FRACTION`] of the footprint's
/// length, the axis is reversed, the heel point taken at the other end, and the side found flipped.
/// Windows rather than the first and last frames: those hold the least load (the stance threshold) and on
/// an insole a heel or toe artefact can dominate them; a progression shorter than the margin leaves
/// core's orientation alone.
///
/// # Errors
/// [`CompareError::Stance`] for a bad interval; [`CompareError::Footprint`] when fewer than 20 cells are
/// loaded; [`CompareError::Registration`] for a degenerate footprint.
pub fn register_from_footprint(
    maps: &MapSeries,
    stance: &StanceInterval,
    side: Option<Side>,
) -> Result<FootprintRegistration, CompareError> {
    let peak_pa = maps.max_over(stance.first, stance.end)?;
    let highest = peak_pa.iter().copied().fold(0.0, f64::max);
    let loaded: Vec<bool> = peak_pa
        .iter()
        .zip(&maps.sensor_mask)
        .map(|(&p, &sensor)| sensor && highest > 0.0 && p >= FOOTPRINT_THRESHOLD_FRACTION * highest)
        .collect();
    let shape: FootprintShape = measure(
        &PressureImage {
            values: &peak_pa,
            rows: maps.rows,
            cols: maps.cols,
            pitch_row_m: maps.row_pitch_m,
            pitch_col_m: maps.col_pitch_m,
        },
        &loaded,
    )?;
    let shape = oriented_by_progression(maps, stance, &loaded, shape)?;
    let frame = FootFrame::from_footprint(&shape, side)?;
    let dims = FootDimensions::from_footprint(&shape)?;
    let landmarks = FloorLandmarks::typical(&frame, &dims)?;
    Ok(FootprintRegistration {
        frame,
        dims,
        landmarks,
        loaded,
        peak_pa,
    })
}

/// Fraction of stance at each end whose load-weighted centre of pressure decides the heel-to-toe
/// direction (a third: heel strike to about loading response, and push-off).
pub const PROGRESSION_WINDOW: f64 = 1.0 / 3.0;

/// Least backward progression, fraction of the footprint length, that reverses core's axis (walking
/// moves the centre of pressure over about 60 % of the length from the first to the last third).
pub const PROGRESSION_MIN_FRACTION: f64 = 0.1;

/// Pressure-weighted mean position of the loaded sensor cells over `frames`: the centre of pressure of
/// their summed maps. `None` without load.
fn mean_cop(
    maps: &MapSeries,
    frames: std::ops::Range<usize>,
) -> Result<Option<DVec2>, CompareError> {
    let mut sum = 0.0;
    let mut moment = DVec2::ZERO;
    for frame in frames {
        for (cell, &p) in maps.frame(frame)?.iter().enumerate() {
            if maps.sensor_mask.get(cell).copied().unwrap_or(false) && p > 0.0 {
                sum += p;
                moment += p * maps.cell_centre_m(cell);
            }
        }
    }
    Ok((sum > 0.0).then(|| moment / sum))
}

/// Reverses `shape` when the centre of pressure moves from its toes towards its heel over the stance.
fn oriented_by_progression(
    maps: &MapSeries,
    stance: &StanceInterval,
    loaded: &[bool],
    shape: FootprintShape,
) -> Result<FootprintShape, CompareError> {
    let len = stance.end.saturating_sub(stance.first);
    let window = ((PROGRESSION_WINDOW * len as f64).round() as usize).clamp(1, len.max(1));
    let early = mean_cop(maps, stance.first..stance.first + window)?;
    let late = mean_cop(maps, stance.end.saturating_sub(window)..stance.end)?;
    let (Some(start), Some(finish)) = (early, late) else {
        return Ok(shape);
    };
    if (finish - start).dot(shape.axis) >= -PROGRESSION_MIN_FRACTION * shape.length_m {
        return Ok(shape);
    }
    let axis = -shape.axis;
    let across = axis.perp();
    let cells: Vec<DVec2> = (0..maps.cells())
        .filter(|&c| loaded.get(c).copied().unwrap_or(false))
        .map(|c| maps.cell_centre_m(c))
        .collect();
    let along = |p: &DVec2| (*p - shape.centroid_m).dot(axis);
    let lo = cells.iter().map(along).fold(f64::INFINITY, f64::min);
    let hi = cells.iter().map(along).fold(f64::NEG_INFINITY, f64::max);
    // As core's `measure`: the heel point is half a cell behind the rearmost cell centre, across the
    // axis at the mean of the rear 5 % of the cells.
    let half_cell = 0.5 * (axis.x.abs() * maps.col_pitch_m + axis.y.abs() * maps.row_pitch_m);
    let rear: Vec<f64> = cells
        .iter()
        .filter(|p| along(p) <= lo + 0.05 * (hi - lo))
        .map(|p| (*p - shape.centroid_m).dot(across))
        .collect();
    let rear_across = rear.iter().sum::<f64>() / rear.len().max(1) as f64;
    Ok(FootprintShape {
        heel_point_m: shape.centroid_m + axis * (lo - half_cell) + across * rear_across,
        axis,
        midfoot_offset_m: -shape.midfoot_offset_m,
        side: match shape.side {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        },
        ..shape
    })
}
