//! The personal outline: the sole's plan reshaped so that its simulated footprint is the
//! measured one ([`OutlineWarp`]), when the catalogue explains nothing of what the parametric
//! sole leaves above the noise floor (before the relief, [`crate::shape`]): fitted before the
//! catalogue it took up part of a hidden geometry offset on the project's own suite.
//!
//! The footprints are the peak images of the fitted frames (measured, and simulated under the
//! current model), loaded where they reach [`OUTLINE_THRESHOLD`] of the measured peak, read in
//! the foot frame of seed 000 Fig. 3b. Two steps:
//! 1. **Along the foot**: three landmarks of each footprint, its rear edge, its
//!    metatarsal-head line (the peak-weighted mean position of its cells between 55 and 90 %
//!    of its length) and its front edge (the toe line). The sole is stretched piecewise linearly so that the
//!    simulated landmarks land on the measured ones.
//! 2. **Across the foot**, on the stretched sole: [`OUTLINE_BANDS`] bands from the simulated
//!    footprint's heel to its toe; in each, a footprint's width is its loaded area over the
//!    band's length and its centre the mean medial position of its loaded cells (both robust
//!    to a stray noisy cell, unlike its extreme cells). Each band of the sole is scaled by the
//!    width ratio and shifted by the difference of centres.
//!
//! Regularised so that it cannot stand in for the catalogue effects: the landmarks'
//! displacements and the bands' shifts lose their mean (and the shifts their linear part along
//! the foot): a shift or a yaw of the whole sole is geometry-offset's; the scales lose their
//! mean in logarithm (a uniform widening is the size's, or a sensor blur's); all are smoothed
//! and bounded, and the warp is one static shape for every frame. Bands are reshaped only
//! where both footprints are in full contact across (at least half the widest band: the heel,
//! the forefoot); the arch's and the toes' loaded widths are set by their heights, which the
//! relief models ([`crate::shape`]). Bands where a footprint reaches the edge of the sensor
//! area (a partial footprint: an insole without toes, a foot half off the plate) or has too few
//! loaded cells keep the generic outline, and the result says where. `k` and the current
//! effects are refitted on the warped sole and the held-out frames judge it: it is kept only
//! when it lowers their error.

use serde::Serialize;
use stancelab_compare::MapSeries;
use stancelab_core::geometry::sole::FLAT_FOOT_CONTACT_DEPTH_M;
use stancelab_core::geometry::{OutlineWarp, Side};
use stancelab_pipeline::PreparedTrial;

use crate::cache::Forward;
use crate::calibrate::{fit, starts_for, Calibration};
use crate::error::DiagnoseError;
use crate::lm::LmOptions;
use crate::objective::Objective;

/// A cell is in a footprint when its peak reaches this fraction of the measured peak.
pub const OUTLINE_THRESHOLD: f64 = 0.1;
/// Bands along the foot.
pub const OUTLINE_BANDS: usize = 12;
/// Fewest loaded cells a band needs in both footprints to be reshaped.
const MIN_BAND_CELLS: usize = 3;
/// Bounds of a band's scale (before the mean is removed) and of its shift, m.
const SCALE_BOUNDS: (f64, f64) = (0.8, 1.25);
const MAX_SHIFT_M: f64 = 0.008;
/// Most a stretch knot moves, m.
const MAX_STRETCH_M: f64 = 0.015;
/// A band is reshaped only where both footprints are at least this share of the measured
/// footprint's widest band: where the sole is in full contact across (heel, forefoot), so the
/// footprint's edges are the outline's. In the arch and at the toes the loaded width is set by
/// the arch's height and the toes' shape, which the relief models.
const FULL_CONTACT_SHARE: f64 = 0.5;

/// The outline fitted to one stance, as the diagnosis reports it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutlineFit {
    /// The warp (in the model of `calibration` when kept).
    pub warp: OutlineWarp,
    /// The calibration on the warped sole (`k` and the effects refitted).
    pub calibration: Calibration,
    /// Whether it lowered the held-out error and was kept.
    pub kept: bool,
    /// Bands kept generic, each `(from, to)` as fractions of the footprint's length, with why.
    pub generic_bands: Vec<GenericBand>,
    /// Plain-language notes (partial footprints, bands kept generic).
    pub notes: Vec<String>,
}

/// A band the outline left generic.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GenericBand {
    /// Start of the band, fraction of the footprint's length from the heel.
    pub from: f64,
    /// End of the band.
    pub to: f64,
    /// Why: `sensor_edge` (a footprint reaches the edge of the sensor area), `no_contact`
    /// (too few loaded cells in a footprint) or `partial_contact` (a footprint narrower than
    /// half its widest band: the arch, the toes).
    pub reason: &'static str,
}

/// One band's measure of a footprint.
#[derive(Clone, Copy, Debug, Default)]
struct Band {
    cells: usize,
    medial_sum_m: f64,
    at_edge: bool,
}

/// Peak over `frames` of each cell.
fn peak(maps: &MapSeries, frames: &[usize]) -> Vec<f64> {
    let n = maps.cells();
    let mut out = vec![0.0f64; n];
    for &f in frames {
        if let Some(frame) = maps.frames_pa.get(f * n..(f + 1) * n) {
            for (o, v) in out.iter_mut().zip(frame) {
                *o = o.max(*v);
            }
        }
    }
    out
}

/// True when the cell has a neighbour (of 4) outside the grid or without a sensor.
fn at_sensor_edge(maps: &MapSeries, cell: usize) -> bool {
    let (r, c) = (cell / maps.cols, cell % maps.cols);
    if r == 0 || c == 0 || r + 1 == maps.rows || c + 1 == maps.cols {
        return true;
    }
    [cell - 1, cell + 1, cell - maps.cols, cell + maps.cols]
        .iter()
        .any(|&n| !maps.sensor_mask.get(n).copied().unwrap_or(false))
}

/// The bands of a footprint between `lo` and `hi` along the foot frame's anterior axis.
fn bands(
    prepared: &PreparedTrial,
    image: &[f64],
    threshold: f64,
    (lo, hi): (f64, f64),
) -> Vec<Band> {
    let maps = prepared.measured();
    let frame = prepared.frame();
    let h = (hi - lo) / OUTLINE_BANDS as f64;
    let mut out = vec![Band::default(); OUTLINE_BANDS];
    for (cell, &v) in image.iter().enumerate() {
        if v < threshold || v <= 0.0 {
            continue;
        }
        let foot = frame.to_foot(maps.cell_centre_m(cell));
        let k = ((foot.x - lo) / h).floor();
        if !(0.0..OUTLINE_BANDS as f64).contains(&k) {
            continue;
        }
        let b = &mut out[k as usize];
        b.cells += 1;
        b.medial_sum_m += foot.y;
        b.at_edge |= at_sensor_edge(maps, cell);
    }
    out
}

/// The extent of the loaded cells along the foot frame's anterior axis, m.
fn extent(prepared: &PreparedTrial, image: &[f64], threshold: f64) -> Option<(f64, f64)> {
    let maps = prepared.measured();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (cell, &v) in image.iter().enumerate() {
        if v >= threshold && v > 0.0 {
            let x = prepared.frame().to_foot(maps.cell_centre_m(cell)).x;
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    (hi > lo).then_some((lo, hi))
}

/// `v` smoothed by [1, 2, 1] / 4 over neighbours where `valid` (ends and gaps use the valid
/// neighbours only); invalid entries stay as they are.
fn smooth(v: &[f64], valid: &[bool]) -> Vec<f64> {
    (0..v.len())
        .map(|i| {
            if !valid[i] {
                return v[i];
            }
            let mut sum = 2.0 * v[i];
            let mut w = 2.0;
            for j in [i.wrapping_sub(1), i + 1] {
                if j < v.len() && valid[j] {
                    sum += v[j];
                    w += 1.0;
                }
            }
            sum / w
        })
        .collect()
}

/// Removes the least-squares line through `(x, v)` over the valid entries.
fn detrend(x: &[f64], v: &mut [f64], valid: &[bool]) {
    let pts: Vec<(f64, f64)> = (0..v.len())
        .filter(|&i| valid[i])
        .map(|i| (x[i], v[i]))
        .collect();
    let n = pts.len() as f64;
    if pts.is_empty() {
        return;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    for i in 0..v.len() {
        if valid[i] {
            v[i] -= my + slope * (x[i] - mx);
        }
    }
}

/// Sole-frame x of the prepared sole's rearmost flat-foot contact, m.
fn rear_contact_m(prepared: &PreparedTrial) -> f64 {
    let sole = prepared.sole();
    let rear = sole
        .contact_triangles(FLAT_FOOT_CONTACT_DEPTH_M)
        .iter()
        .map(|&i| sole.mesh.centroid(i).x)
        .fold(f64::INFINITY, f64::min);
    if rear.is_finite() {
        rear
    } else {
        0.0
    }
}

/// One pass: the warp (in the sole frame of `prepared`'s sole) that maps the simulated
/// footprint `simulated` onto the measured `measured`, and the bands it left generic.
fn measure_warp(
    prepared: &PreparedTrial,
    measured: &[f64],
    simulated: &[f64],
    rear: f64,
) -> Option<(OutlineWarp, Vec<GenericBand>)> {
    let top = measured.iter().copied().fold(0.0f64, f64::max);
    let threshold = OUTLINE_THRESHOLD * top;
    let (lo, hi) = extent(prepared, simulated, threshold)?;
    let (m, s) = (
        bands(prepared, measured, threshold, (lo, hi)),
        bands(prepared, simulated, threshold, (lo, hi)),
    );
    let maps = prepared.measured();
    let h = (hi - lo) / OUTLINE_BANDS as f64;
    let cell_area = maps.row_pitch_m * maps.col_pitch_m;
    let sign = match prepared.side() {
        Side::Right => 1.0,
        Side::Left => -1.0,
    };
    let width = |b: &Band| b.cells as f64 * cell_area / h;
    let widest = m.iter().map(width).fold(0.0f64, f64::max);
    let mut generic = Vec::new();
    let mut valid = vec![false; OUTLINE_BANDS];
    let mut log_scale = vec![0.0; OUTLINE_BANDS];
    let mut shift = vec![0.0; OUTLINE_BANDS];
    for k in 0..OUTLINE_BANDS {
        let reason = if m[k].at_edge || s[k].at_edge {
            Some("sensor_edge")
        } else if m[k].cells < MIN_BAND_CELLS || s[k].cells < MIN_BAND_CELLS {
            Some("no_contact")
        } else if width(&m[k]).min(width(&s[k])) < FULL_CONTACT_SHARE * widest {
            Some("partial_contact")
        } else {
            None
        };
        if let Some(reason) = reason {
            generic.push(GenericBand {
                from: k as f64 / OUTLINE_BANDS as f64,
                to: (k + 1) as f64 / OUTLINE_BANDS as f64,
                reason,
            });
            continue;
        }
        let centre = |b: &Band| b.medial_sum_m / b.cells as f64;
        let b = (width(&m[k]) / width(&s[k])).clamp(SCALE_BOUNDS.0, SCALE_BOUNDS.1);
        valid[k] = true;
        log_scale[k] = libm::log(b);
        // Medial coordinates: y_med -> M_c + b (y_med - S_c); the sole's y is sign * y_med.
        shift[k] = sign * (centre(&m[k]) - b * centre(&s[k]));
    }
    if !valid.iter().any(|v| *v) {
        return None;
    }
    // The sole frame's x of each band's centre: the foot frame's, moved so that the simulated
    // footprint's heel is the sole's rearmost contact (`rear`).
    let stations: Vec<f64> = (0..OUTLINE_BANDS)
        .map(|k| rear + (k as f64 + 0.5) * h)
        .collect();
    detrend(&stations, &mut shift, &valid);
    let n_valid = valid.iter().filter(|v| **v).count() as f64;
    let mean_log = (0..OUTLINE_BANDS)
        .filter(|&k| valid[k])
        .map(|k| log_scale[k])
        .sum::<f64>()
        / n_valid;
    for k in 0..OUTLINE_BANDS {
        if valid[k] {
            log_scale[k] -= mean_log;
        }
    }
    let (log_scale, shift) = (smooth(&log_scale, &valid), smooth(&shift, &valid));
    let scale = log_scale
        .iter()
        .map(|l| libm::exp(*l).clamp(SCALE_BOUNDS.0, SCALE_BOUNDS.1))
        .collect();
    let shift_m = shift
        .iter()
        .map(|a| a.clamp(-MAX_SHIFT_M, MAX_SHIFT_M))
        .collect();
    Some((
        OutlineWarp {
            along_from_m: Vec::new(),
            along_to_m: Vec::new(),
            stations_m: stations,
            shift_m,
            scale,
        },
        generic,
    ))
}

/// Rear edge, metatarsal-head line and front edge of a footprint along the foot frame's
/// anterior axis, m: the extreme loaded cells with at least two loaded neighbours (a stray
/// noisy cell is not an edge), and the mean x of those between 55 and 90 % of the length
/// weighted by their peak squared (the heads carry the forefoot's peaks).
fn landmarks(
    prepared: &PreparedTrial,
    image: &[f64],
    threshold: f64,
) -> Result<[f64; 3], &'static str> {
    let maps = prepared.measured();
    let loaded = |c: usize| image.get(c).is_some_and(|v| *v >= threshold && *v > 0.0);
    let mut xs = Vec::new();
    let (mut rear_cell, mut front_cell) = ((f64::INFINITY, 0), (f64::NEG_INFINITY, 0));
    for (cell, &peak) in image.iter().enumerate() {
        if !loaded(cell) {
            continue;
        }
        let (r, c) = (cell / maps.cols, cell % maps.cols);
        let neighbours = [
            (r > 0).then(|| cell - maps.cols),
            (r + 1 < maps.rows).then(|| cell + maps.cols),
            (c > 0).then(|| cell - 1),
            (c + 1 < maps.cols).then(|| cell + 1),
        ];
        if neighbours.iter().flatten().filter(|&&n| loaded(n)).count() >= 2 {
            let x = prepared.frame().to_foot(maps.cell_centre_m(cell)).x;
            xs.push((x, peak));
            if x < rear_cell.0 {
                rear_cell = (x, cell);
            }
            if x > front_cell.0 {
                front_cell = (x, cell);
            }
        }
    }
    let (rear, front) = (rear_cell.0, front_cell.0);
    let pitch = maps.row_pitch_m.min(maps.col_pitch_m);
    if !(front - rear).is_finite() || front - rear <= 10.0 * pitch {
        return Err("the footprint is too short to measure");
    }
    if at_sensor_edge(maps, rear_cell.1) || at_sensor_edge(maps, front_cell.1) {
        return Err("the footprint reaches the edge of the sensor area at the heel or the toes");
    }
    // The heads carry the forefoot's peaks: the peak-squared-weighted mean x of the cells
    // between 55 and 90 % of the length.
    let (lo, hi) = (rear + 0.55 * (front - rear), rear + 0.9 * (front - rear));
    let (mut sum, mut weight) = (0.0, 0.0);
    for (x, p) in &xs {
        if (lo..=hi).contains(x) {
            sum += x * p * p;
            weight += p * p;
        }
    }
    if weight <= 0.0 {
        return Err("the footprint has no forefoot");
    }
    Ok([rear, sum / weight, front])
}

/// The stretch along the foot that carries the simulated footprint's landmarks
/// ([`landmarks`]) onto the measured one's, without their mean displacement (a shift of the
/// whole sole is geometry-offset's), each knot moved by at most [`MAX_STRETCH_M`]; knots in the
/// sole frame (the simulated heel at the sole's rearmost contact `rear`).
fn measure_stretch(
    prepared: &PreparedTrial,
    measured: &[f64],
    simulated: &[f64],
    rear: f64,
) -> Result<(Vec<f64>, Vec<f64>), &'static str> {
    let top = measured.iter().copied().fold(0.0f64, f64::max);
    let threshold = OUTLINE_THRESHOLD * top;
    let m = landmarks(prepared, measured, threshold)?;
    let s = landmarks(prepared, simulated, threshold)?;
    let d: Vec<f64> = m.iter().zip(&s).map(|(a, b)| a - b).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let from: Vec<f64> = s.iter().map(|x| x - s[0] + rear).collect();
    let to: Vec<f64> = from
        .iter()
        .zip(&d)
        .map(|(x, d)| x + (d - mean).clamp(-MAX_STRETCH_M, MAX_STRETCH_M))
        .collect();
    let ascending = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
    if ascending(&from) && ascending(&to) {
        Ok((from, to))
    } else {
        Err("its landmarks are out of order")
    }
}

/// Spans of consecutive generic bands with one reason, as a note.
fn notes(generic: &[GenericBand]) -> Vec<String> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < generic.len() {
        let mut j = i;
        while j + 1 < generic.len()
            && generic[j + 1].reason == generic[i].reason
            && (generic[j + 1].from - generic[j].to).abs() < 1e-9
        {
            j += 1;
        }
        let why = match generic[i].reason {
            "sensor_edge" => "the footprint reaches the edge of the sensor area",
            "partial_contact" => "not in full contact across (arch, toes)",
            _ => "too few loaded cells",
        };
        out.push(format!(
            "outline kept generic at {:.0}-{:.0} % of the foot's length: {why}",
            100.0 * generic[i].from,
            100.0 * generic[j].to
        ));
        i = j + 1;
    }
    out
}

/// The personal outline of `current`'s foot ([`OutlineFit`]), or `None` when no band of the
/// footprint can be measured.
///
/// # Errors
/// The calibration's.
pub fn fit_outline(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    lm: &LmOptions,
) -> Result<Option<OutlineFit>, DiagnoseError> {
    let prepared = forward.prepared();
    let frames = &objective.fit_frames;
    let measured = peak(prepared.measured(), frames);
    let rear = rear_contact_m(prepared);
    // First along the foot, then across it on the stretched sole.
    let simulated = peak(&forward.maps(&current.model, frames)?, frames);
    let mut stretch_note = None;
    let (along_from_m, along_to_m) = measure_stretch(prepared, &measured, &simulated, rear)
        .unwrap_or_else(|why| {
            stretch_note = Some(format!("outline not stretched along the foot: {why}"));
            (Vec::new(), Vec::new())
        });
    let length = prepared.sole().params.foot_length_m;
    let mut model = current.model.clone();
    let stretched = OutlineWarp {
        along_from_m,
        along_to_m,
        ..OutlineWarp::identity(vec![0.0, length])
    };
    let rear = stretched.along(rear);
    if !stretched.is_identity() {
        model.outline = Some(stretched.clone());
    }
    let simulated = peak(&forward.maps(&model, frames)?, frames);
    let (warp, generic) = match measure_warp(prepared, &measured, &simulated, rear) {
        Some((across, generic)) => (
            OutlineWarp {
                along_from_m: stretched.along_from_m.clone(),
                along_to_m: stretched.along_to_m.clone(),
                ..across
            },
            generic,
        ),
        None => (stretched, Vec::new()),
    };
    if warp.is_identity() || warp.validate().is_err() {
        return Ok(None);
    }
    model.outline = Some(warp.clone());
    let starts = starts_for(&model, &current.effects, objective.max_measured_pa);
    let calibration = fit(forward, objective, &model, &current.effects, &starts, lm)?;
    let kept = calibration.rmse_held_out_kpa < current.rmse_held_out_kpa;
    let mut notes = notes(&generic);
    notes.extend(stretch_note);
    Ok(Some(OutlineFit {
        warp,
        calibration,
        kept,
        notes,
        generic_bands: generic,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothing_uses_valid_neighbours_only() {
        let v = [1.0, 5.0, 2.0, 9.0];
        let s = smooth(&v, &[true, true, true, false]);
        assert!((s[0] - (2.0 + 5.0) / 3.0).abs() < 1e-15);
        assert!((s[1] - (1.0 + 10.0 + 2.0) / 4.0).abs() < 1e-15);
        assert!((s[2] - (5.0 + 4.0) / 3.0).abs() < 1e-15);
        assert_eq!(s[3], 9.0);
    }

    #[test]
    fn detrending_removes_a_line_and_keeps_the_rest() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let bump = [0.0, 0.0, 1.0, 0.0, 0.0];
        let mut v: Vec<f64> = x.iter().zip(bump).map(|(x, b)| 0.5 + 0.2 * x + b).collect();
        let valid = [true; 5];
        detrend(&x, &mut v, &valid);
        let mut expected = bump.to_vec();
        detrend(&x, &mut expected, &valid);
        for (a, b) in v.iter().zip(&expected) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(v.iter().sum::<f64>().abs() < 1e-12);
    }

    #[test]
    fn generic_bands_are_noted_as_spans() {
        let band = |k: usize, reason| GenericBand {
            from: k as f64 / 12.0,
            to: (k + 1) as f64 / 12.0,
            reason,
        };
        let n = notes(&[
            band(0, "sensor_edge"),
            band(1, "sensor_edge"),
            band(10, "no_contact"),
            band(11, "no_contact"),
        ]);
        assert_eq!(n.len(), 2);
        assert!(n[0].contains("0-17 %") && n[0].contains("edge"), "{}", n[0]);
        assert!(
            n[1].contains("83-100 %") && n[1].contains("few"),
            "{}",
            n[1]
        );
    }
}
