//! Fitting the parametric sole to a measured peak-pressure footprint.
//!
//! Image plane: cell `(row, col)` of a row-major image has its centre at
//! `X = (col + 0.5) * pitch_col_m`, `Y = (row + 0.5) * pitch_row_m`, and the plate is seen from
//! above (Z up, towards the foot), so `(X, Y, Z)` is right-handed. An image drawn with row 0 at
//! the top is then the view from below, as the MUN104 templates are stored (Pataky et al. 2011).
//!
//! The fit thresholds the image, takes the principal axis of the loaded cells (PCA) as the long
//! axis, orients it heel to toes (the forefoot is the wider end), measures the footprint's length
//! along and width across it, tells the side from the arch (the loaded midfoot band lies
//! lateral), scales the sole so that its own flat-foot contact measures the same, and places it
//! to maximise the intersection-over-union of the two outlines. Seed 000_fd93c816cbd773c1.txt
//! (Figure 3) builds its local foot frame from projected markers instead (calcaneus towards the
//! middle of the metatarsal heads); without markers the principal axis stands in for it.

use glam::{DVec2, DVec3};

use crate::error::InputError;
use crate::geometry::sole::{Side, SoleMesh, SoleParams, FLAT_FOOT_CONTACT_DEPTH_M};

/// Accepted cell pitches, m: bounds the raster the sole is measured on (at most about 3000 x
/// 1500 cells at the finest).
const MIN_PITCH_M: f64 = 1e-4;
const MAX_PITCH_M: f64 = 0.05;
/// Fewest loaded cells a footprint may have.
const MIN_LOADED_CELLS: usize = 20;
/// Connected pieces of the thresholded image smaller than this fraction of all loaded cells are
/// noise and dropped (toes that separate from the forefoot are kept).
const MIN_PIECE_FRACTION: f64 = 0.01;

/// A peak-pressure image: row-major values (any unit; NaN = masked), m per cell along each axis.
#[derive(Clone, Copy, Debug)]
pub struct PressureImage<'a> {
    /// `rows * cols` values, row-major.
    pub values: &'a [f64],
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Distance between row centres, m.
    pub pitch_row_m: f64,
    /// Distance between column centres, m.
    pub pitch_col_m: f64,
}

/// Options of [`fit_footprint`].
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// A cell is loaded when its value reaches this fraction of the image's peak.
    pub threshold_fraction: f64,
    /// How deep the flat sole is pressed in to get its contact outline, m.
    pub contact_depth_m: f64,
}

impl Default for FitOptions {
    /// 5 % of the peak; [`FLAT_FOOT_CONTACT_DEPTH_M`].
    fn default() -> Self {
        Self {
            threshold_fraction: 0.05,
            contact_depth_m: FLAT_FOOT_CONTACT_DEPTH_M,
        }
    }
}

/// Where the sole lies on the image: an image-plane point is `rotation * (x, y) + translation`
/// for a foot-frame point `(x, y, z)` (a proper rotation for both sides, as the foot frame is
/// right-handed for both).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Angle from the image X axis to the foot x axis, rad (counter-clockwise seen from above).
    pub rotation_rad: f64,
    /// Image-plane position of the foot-frame origin (the rearmost heel point), m.
    pub translation_m: DVec2,
}

impl Placement {
    /// Image-plane position of foot-frame point `p`, m.
    #[must_use]
    pub fn apply(&self, p: DVec3) -> DVec2 {
        DVec2::from_angle(self.rotation_rad).rotate(p.truncate()) + self.translation_m
    }
}

/// Length, width and axis of a thresholded footprint, in the image plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootprintShape {
    /// Rearmost loaded point on the long axis, m.
    pub heel_point_m: DVec2,
    /// Unit long axis, heel to toes.
    pub axis: DVec2,
    /// Centroid of the loaded cells, m.
    pub centroid_m: DVec2,
    /// Extent of the loaded cells along the axis, m.
    pub length_m: f64,
    /// Extent of the loaded cells across the axis, m.
    pub width_m: f64,
    /// Mean offset of the loaded midfoot from the heel-forefoot line along `axis.perp()`, m:
    /// negative when the loaded band (the lateral side) is on the right of the axis.
    pub midfoot_offset_m: f64,
    /// Side told from the midfoot offset. Needs a loaded midfoot band: with a threshold above
    /// the midfoot's pressure (20 % of the peak in the MUN104 mean template) it is unreliable.
    pub side: Side,
}

/// The result of [`fit_footprint`].
#[derive(Clone, Debug)]
pub struct FootprintFit {
    /// Absolute threshold used (the image's unit).
    pub threshold: f64,
    /// Cells at or above the threshold (after dropping noise pieces).
    pub loaded_cells: usize,
    /// The measured footprint.
    pub shape: FootprintShape,
    /// A sole of the side found, sized so that its flat-foot contact measures like the footprint.
    pub params: SoleParams,
    /// Where that sole lies on the image.
    pub placement: Placement,
    /// Intersection over union of the placed sole's rasterised contact and the loaded cells.
    pub iou: f64,
}

/// Fits a sole to a peak-pressure footprint.
///
/// # Errors
/// [`InputError::ImageSize`] when `values` is not `rows * cols` long,
/// [`InputError::Parameter`] for a pitch outside 0.1-50 mm or a threshold fraction outside (0, 1),
/// [`InputError::FootprintTooSmall`] when fewer than 20 cells are loaded, and the
/// [`SoleParams::validate`] errors when the footprint is not the size of a foot.
pub fn fit_footprint(
    image: &PressureImage,
    options: &FitOptions,
) -> Result<FootprintFit, InputError> {
    let (loaded, threshold) = loaded_mask(image, options.threshold_fraction)?;
    let shape = measure(image, &loaded)?;
    // Size: scale the sole until its contact, rasterised the same way, measures like the image.
    let mut params = SoleParams::new(shape.side, 0.27, 0.10);
    let mut sole = SoleMesh::generate(&params)?;
    for _ in 0..3 {
        let model = measure_sole(&sole, image, options.contact_depth_m)?;
        params = SoleParams::new(
            shape.side,
            params.foot_length_m * shape.length_m / model.length_m,
            params.foot_width_m * shape.width_m / model.width_m,
        );
        sole = SoleMesh::generate(&params)?;
    }
    let contact = sole.contact_triangles(options.contact_depth_m);
    // Start: the sole's contact axis onto the image axis, centroid onto centroid.
    let model = measure_sole(&sole, image, options.contact_depth_m)?;
    let rotation = shape.axis.to_angle() - model.axis.to_angle();
    let start = Placement {
        rotation_rad: rotation,
        translation_m: DVec2::ZERO,
    };
    let model_centroid = start.apply(model_centroid_in_foot(&sole, &contact).extend(0.0));
    let mut best = Placement {
        rotation_rad: rotation,
        translation_m: shape.centroid_m - model_centroid,
    };
    let mut best_iou = iou(&rasterise(&sole, &contact, &best, image), &loaded);
    // Refine by a shrinking local search over rotation and shift.
    let pitch = image.pitch_row_m.max(image.pitch_col_m);
    let (mut step_rad, mut step_m) = (2f64.to_radians(), 0.5 * pitch);
    for _ in 0..4 {
        let mut improved = true;
        while improved {
            improved = false;
            for (da, dx, dy) in [
                (1.0, 0.0, 0.0),
                (-1.0, 0.0, 0.0),
                (0.0, 1.0, 0.0),
                (0.0, -1.0, 0.0),
                (0.0, 0.0, 1.0),
                (0.0, 0.0, -1.0),
            ] {
                let trial = rotate_about(
                    &best,
                    da * step_rad,
                    shape.centroid_m,
                    DVec2::new(dx, dy) * step_m,
                );
                let score = iou(&rasterise(&sole, &contact, &trial, image), &loaded);
                if score > best_iou + 1e-12 {
                    best = trial;
                    best_iou = score;
                    improved = true;
                }
            }
        }
        step_rad *= 0.5;
        step_m *= 0.5;
    }
    Ok(FootprintFit {
        threshold,
        loaded_cells: loaded.iter().filter(|&&l| l).count(),
        shape,
        params,
        placement: best,
        iou: best_iou,
    })
}

/// `placement` turned by `angle_rad` about the image point `pivot`, then shifted by `shift`.
fn rotate_about(placement: &Placement, angle_rad: f64, pivot: DVec2, shift: DVec2) -> Placement {
    let r = DVec2::from_angle(angle_rad);
    Placement {
        rotation_rad: placement.rotation_rad + angle_rad,
        translation_m: pivot + r.rotate(placement.translation_m - pivot) + shift,
    }
}

/// Cells at or above `fraction` of the peak, without pieces smaller than
/// [`MIN_PIECE_FRACTION`] of them; also returns the absolute threshold.
fn loaded_mask(image: &PressureImage, fraction: f64) -> Result<(Vec<bool>, f64), InputError> {
    let expected = image.rows.saturating_mul(image.cols);
    if image.values.len() != expected || expected == 0 {
        return Err(InputError::ImageSize {
            got: image.values.len(),
            rows: image.rows,
            cols: image.cols,
            expected,
        });
    }
    for (name, value) in [
        ("pitch_row_m", image.pitch_row_m),
        ("pitch_col_m", image.pitch_col_m),
    ] {
        if !(MIN_PITCH_M..=MAX_PITCH_M).contains(&value) {
            return Err(InputError::Parameter {
                name,
                value,
                expected: "a cell pitch between 0.0001 and 0.05 m (EMED plates: 0.005)",
            });
        }
    }
    if !(fraction > 0.0 && fraction < 1.0) {
        return Err(InputError::Parameter {
            name: "threshold_fraction",
            value: fraction,
            expected: "a fraction of the peak between 0 and 1 (exclusive), e.g. 0.05",
        });
    }
    let peak = image
        .values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    let threshold = fraction * peak;
    let mut mask: Vec<bool> = image
        .values
        .iter()
        .map(|v| v.is_finite() && peak > 0.0 && *v >= threshold)
        .collect();
    let total = mask.iter().filter(|&&m| m).count();
    // Drop small 8-connected pieces.
    let mut seen = vec![false; mask.len()];
    let mut stack = Vec::new();
    for start in 0..mask.len() {
        if !mask[start] || seen[start] {
            continue;
        }
        let mut piece = vec![start];
        seen[start] = true;
        stack.push(start);
        while let Some(i) = stack.pop() {
            let (r, c) = (i / image.cols, i % image.cols);
            for dr in -1i64..=1 {
                for dc in -1i64..=1 {
                    let (rr, cc) = (r as i64 + dr, c as i64 + dc);
                    if rr < 0 || cc < 0 || rr >= image.rows as i64 || cc >= image.cols as i64 {
                        continue;
                    }
                    let j = rr as usize * image.cols + cc as usize;
                    if mask[j] && !seen[j] {
                        seen[j] = true;
                        piece.push(j);
                        stack.push(j);
                    }
                }
            }
        }
        if (piece.len() as f64) < MIN_PIECE_FRACTION * total as f64 {
            for i in piece {
                mask[i] = false;
            }
        }
    }
    let cells = mask.iter().filter(|&&m| m).count();
    if cells < MIN_LOADED_CELLS {
        return Err(InputError::FootprintTooSmall {
            cells,
            threshold,
            peak,
            needed: MIN_LOADED_CELLS,
        });
    }
    Ok((mask, threshold))
}

/// Image-plane centre of cell `i`, m.
fn cell_centre(image: &PressureImage, i: usize) -> DVec2 {
    DVec2::new(
        ((i % image.cols) as f64 + 0.5) * image.pitch_col_m,
        ((i / image.cols) as f64 + 0.5) * image.pitch_row_m,
    )
}

/// Measures the footprint of the cells in `mask`.
///
/// # Errors
/// [`InputError::FootprintTooSmall`] when fewer than 20 cells are set.
pub fn measure(image: &PressureImage, mask: &[bool]) -> Result<FootprintShape, InputError> {
    let cells: Vec<DVec2> = (0..mask.len().min(image.rows * image.cols))
        .filter(|&i| mask[i])
        .map(|i| cell_centre(image, i))
        .collect();
    if cells.len() < MIN_LOADED_CELLS {
        return Err(InputError::FootprintTooSmall {
            cells: cells.len(),
            threshold: f64::NAN,
            peak: f64::NAN,
            needed: MIN_LOADED_CELLS,
        });
    }
    let n = cells.len() as f64;
    let centroid = cells.iter().sum::<DVec2>() / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in &cells {
        let d = *p - centroid;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    // Major axis of the 2 x 2 covariance.
    let mut axis = DVec2::from_angle(0.5 * libm::atan2(2.0 * sxy, sxx - syy));
    let along = |p: DVec2, a: DVec2| (p - centroid).dot(a);
    let half_cell =
        |a: DVec2| 0.5 * (a.x.abs() * image.pitch_col_m + a.y.abs() * image.pitch_row_m);
    let span = |a: DVec2| {
        cells
            .iter()
            .map(|p| along(*p, a))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s), hi.max(s))
            })
    };
    // Heel to toes: the forefoot band (55-80 % of the length) is wider than the heel band (5-30 %).
    let band_width = |a: DVec2, from: f64, to: f64| {
        let (lo, hi) = span(a);
        let (s0, s1) = (lo + from * (hi - lo), lo + to * (hi - lo));
        let across: Vec<f64> = cells
            .iter()
            .filter(|p| (s0..=s1).contains(&along(**p, a)))
            .map(|p| along(*p, a.perp()))
            .collect();
        across.iter().fold(f64::NEG_INFINITY, |m, t| m.max(*t))
            - across.iter().fold(f64::INFINITY, |m, t| m.min(*t))
    };
    if band_width(axis, 0.05, 0.30) > band_width(axis, 0.55, 0.80) {
        axis = -axis;
    }
    let across_axis = axis.perp();
    let (lo, hi) = span(axis);
    let (wlo, whi) = span(across_axis);
    let length_m = hi - lo + 2.0 * half_cell(axis);
    let width_m = whi - wlo + 2.0 * half_cell(across_axis);
    let mean_across = |from: f64, to: f64| {
        let (s0, s1) = (lo + from * (hi - lo), lo + to * (hi - lo));
        let sel: Vec<f64> = cells
            .iter()
            .filter(|p| (s0..=s1).contains(&along(**p, axis)))
            .map(|p| along(*p, across_axis))
            .collect();
        sel.iter().sum::<f64>() / sel.len().max(1) as f64
    };
    let heel_across = mean_across(0.0, 0.05);
    let heel_point_m = centroid + axis * (lo - half_cell(axis)) + across_axis * heel_across;
    // Side: the loaded midfoot (35-55 %) against the line from the heel (5-25 %) to the forefoot
    // (65-80 %) centres; medial is +perp for a right foot (y = z x x).
    let (heel_t, fore_t) = (mean_across(0.05, 0.25), mean_across(0.65, 0.80));
    let (heel_s, fore_s) = (lo + 0.15 * (hi - lo), lo + 0.725 * (hi - lo));
    let (s0, s1) = (lo + 0.35 * (hi - lo), lo + 0.55 * (hi - lo));
    let mid: Vec<f64> = cells
        .iter()
        .filter(|p| (s0..=s1).contains(&along(**p, axis)))
        .map(|p| {
            let s = along(*p, axis);
            let line = heel_t + (fore_t - heel_t) * (s - heel_s) / (fore_s - heel_s);
            along(*p, across_axis) - line
        })
        .collect();
    let midfoot_offset_m = mid.iter().sum::<f64>() / mid.len().max(1) as f64;
    let side = if midfoot_offset_m < 0.0 {
        Side::Right
    } else {
        Side::Left
    };
    Ok(FootprintShape {
        heel_point_m,
        axis,
        centroid_m: centroid,
        length_m,
        width_m,
        midfoot_offset_m,
        side,
    })
}

/// Measures the flat-foot contact of `sole`, rasterised at the image's pitch, as [`measure`]
/// measures an image (so both carry the same discretisation).
fn measure_sole(
    sole: &SoleMesh,
    image: &PressureImage,
    depth_m: f64,
) -> Result<FootprintShape, InputError> {
    let contact = sole.contact_triangles(depth_m);
    let (rows, cols) = (
        (sole.params.foot_length_m * 1.2 / image.pitch_row_m).ceil() as usize + 2,
        (sole.params.foot_width_m * 1.4 / image.pitch_col_m).ceil() as usize + 2,
    );
    let zeros = vec![0.0; rows * cols];
    let grid = PressureImage {
        values: &zeros,
        rows,
        cols,
        ..*image
    };
    // Foot x along the grid rows (Y), centred across.
    let placement = Placement {
        rotation_rad: std::f64::consts::FRAC_PI_2,
        translation_m: DVec2::new(
            0.5 * cols as f64 * image.pitch_col_m,
            2.0 * image.pitch_row_m,
        ),
    };
    let mask = rasterise(sole, &contact, &placement, &grid);
    let mut shape = measure(&grid, &mask)?;
    // Back to the foot frame (the measured axis is used as an angle relative to foot x).
    shape.axis = DVec2::from_angle(-placement.rotation_rad).rotate(shape.axis);
    Ok(shape)
}

/// Area-weighted plan centroid of the `contact` triangles in the foot frame, m.
fn model_centroid_in_foot(sole: &SoleMesh, contact: &[usize]) -> DVec2 {
    let (sum, area) = contact.iter().fold((DVec2::ZERO, 0.0), |(s, a), &i| {
        let [p, q, r] = sole.mesh.corners(i).map(|c| c.truncate());
        let w = 0.5 * (q - p).perp_dot(r - p).abs();
        (s + w * (p + q + r) / 3.0, a + w)
    });
    sum / area.max(1e-300)
}

/// Cells of `image` whose centre lies in the plan of one of the `triangles` of `sole` placed by
/// `placement`; masked (NaN) cells are never set.
#[must_use]
pub fn rasterise(
    sole: &SoleMesh,
    triangles: &[usize],
    placement: &Placement,
    image: &PressureImage,
) -> Vec<bool> {
    let mut mask = vec![false; image.rows * image.cols];
    for &i in triangles {
        let [a, b, c] = sole.mesh.corners(i).map(|p| placement.apply(p));
        let lo = a.min(b).min(c);
        let hi = a.max(b).max(c);
        let col_range = |x: f64| x / image.pitch_col_m - 0.5;
        let row_range = |y: f64| y / image.pitch_row_m - 0.5;
        let c0 = col_range(lo.x).ceil().max(0.0) as usize;
        let c1 = col_range(hi.x).floor().min(image.cols as f64 - 1.0);
        let r0 = row_range(lo.y).ceil().max(0.0) as usize;
        let r1 = row_range(hi.y).floor().min(image.rows as f64 - 1.0);
        if c1 < 0.0 || r1 < 0.0 {
            continue;
        }
        let orient = (b - a).perp_dot(c - a);
        for r in r0..=r1 as usize {
            for col in c0..=c1 as usize {
                let k = r * image.cols + col;
                let p = cell_centre(image, k);
                let w = [
                    (b - a).perp_dot(p - a),
                    (c - b).perp_dot(p - b),
                    (a - c).perp_dot(p - c),
                ];
                let masked = image.values.get(k).is_some_and(|v| v.is_nan());
                if !masked && w.iter().all(|x| x * orient >= 0.0) {
                    mask[k] = true;
                }
            }
        }
    }
    mask
}

/// Intersection over union of two masks of the same length; 0 when both are empty.
#[must_use]
pub fn iou(a: &[bool], b: &[bool]) -> f64 {
    let (mut both, mut either) = (0usize, 0usize);
    for (x, y) in a.iter().zip(b) {
        both += usize::from(*x && *y);
        either += usize::from(*x || *y);
    }
    if either == 0 {
        0.0
    } else {
        both as f64 / either as f64
    }
}
