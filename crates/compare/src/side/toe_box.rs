//! The toe-box cue: an insole's outline bulges towards the big toe.

use glam::DVec2;
use stancelab_core::geometry::Side;

use super::{cell_m, SideCue, SideCueKind};
use crate::{FootFrame, MapSeries};

/// Least share of the grid's cells outside the sensor outline for [`side_from_outline`] to read
/// an insole's outline (a plate has none).
pub const OUTLINE_MIN_MASKED_FRACTION: f64 = 0.1;

/// Least toe-box bulge, in cells, that reads a side: a quarter of a cell. The real Tekscan
/// insoles' outline bulges 3.8 mm (0.74 of a 5.08 mm cell); a mirror-symmetric outline,
/// rasterised, bulges by a fraction of a cell either way.
pub const TOE_BOX_MIN_BULGE_CELLS: f64 = 0.25;

/// Distal share of the outline's length whose cells make the toe box.
const TOE_BOX_FRACTION: f64 = 0.2;

/// Which foot an insole is for, from its outline: the toe box bulges towards the big toe (see
/// [`toe_box_cue`], whose vote this is). `None` when the recording has no outline (fewer than
/// [`OUTLINE_MIN_MASKED_FRACTION`] of the cells outside it: a plate), its long axis lies across
/// `frame`'s, or the bulge is under [`TOE_BOX_MIN_BULGE_CELLS`]. Insoles are shaped by the foot
/// they are made for, so this holds where the footprint's arch does not (a shod foot loads its
/// arch on the insole).
#[must_use]
pub fn side_from_outline(maps: &MapSeries, frame: &FootFrame) -> Option<Side> {
    toe_box_cue(maps, frame).vote
}

/// The toe box: the centroid of the outline's distal fifth (its toe box) lies medial of the
/// centroid of the whole outline. Both are measured along and across the outline's own long axis
/// (its cells' principal axis), directed as `frame.anterior`: the toe box is the insole's, so the
/// reading does not depend on how the foot lies in it (on the real insoles the footprint's axis is
/// 0.4 to 1.5 degrees off the outline's, which alone moves the toe box by 0.8 to 2.5 mm across it,
/// against a bulge of 3.8 mm).
/// Abstains on a plate (no outline), when the outline's axis is more than 60 degrees off
/// `frame.anterior`, or under [`TOE_BOX_MIN_BULGE_CELLS`].
#[must_use]
pub fn toe_box_cue(maps: &MapSeries, frame: &FootFrame) -> SideCue {
    SideCue::new(
        SideCueKind::ToeBox,
        toe_box_bulge_m(maps, frame),
        TOE_BOX_MIN_BULGE_CELLS * cell_m(maps),
    )
}

/// The bulge, m, along the outline axis' `perp()` (the medial side of a right foot).
fn toe_box_bulge_m(maps: &MapSeries, frame: &FootFrame) -> Option<f64> {
    let cells = maps.rows * maps.cols;
    let points: Vec<DVec2> = (0..cells)
        .filter(|&c| maps.sensor_mask.get(c).copied().unwrap_or(false))
        .map(|c| maps.cell_centre_m(c))
        .collect();
    let masked = cells - points.len();
    if points.is_empty() || (masked as f64) < OUTLINE_MIN_MASKED_FRACTION * cells as f64 {
        return None;
    }
    let centroid = points.iter().copied().sum::<DVec2>() / points.len() as f64;
    let (sxx, sxy, syy) = points.iter().fold((0.0, 0.0, 0.0), |(xx, xy, yy), p| {
        let d = *p - centroid;
        (xx + d.x * d.x, xy + d.x * d.y, yy + d.y * d.y)
    });
    // Major axis of the 2 x 2 covariance, as core's `footprint::measure` finds a footprint's.
    let axis = DVec2::from_angle(0.5 * libm::atan2(2.0 * sxy, sxx - syy));
    let cos = axis.dot(frame.anterior);
    if cos.abs() < 0.5 {
        return None;
    }
    let axis = axis * cos.signum();
    let along: Vec<f64> = points.iter().map(|p| (*p - centroid).dot(axis)).collect();
    let (lo, hi) = along
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let cut = hi - TOE_BOX_FRACTION * (hi - lo);
    let toe_box: Vec<f64> = points
        .iter()
        .zip(&along)
        .filter(|(_, a)| **a >= cut)
        .map(|(p, _)| (*p - centroid).dot(axis.perp()))
        .collect();
    (!toe_box.is_empty()).then(|| toe_box.iter().sum::<f64>() / toe_box.len() as f64)
}
