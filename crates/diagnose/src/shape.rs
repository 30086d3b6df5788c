//! The shape calibration: the personal plantar relief ([`ReliefMap`]) of one foot, fitted to
//! its stance before any catalogue effect is tried.
//!
//! Each iteration simulates the stance on the current relief and takes a Gauss-Newton step for
//! the relief heights with the Jacobian of a rigid foot on independent springs: raising the
//! sole by `dz` where it presses the ground lowers the pressure there by `k dz` (seed 000 eq. 1
//! with `d -> d - dz`), so the step at a node is the mean of `(p_sim - p_meas) / k` over the
//! fitted frames and the loaded cells (either map over the threshold) that read it, each cell
//! placed on the sole through the simulated pose of its frame (the toes' pose distal of the MTP
//! hinge). Where the simulation loads a cell the foot does not, the step lifts it by its
//! simulated depth; where the foot loads a cell the simulation does not, it lowers it. The
//! load-driven solve takes up the step's mean and tilt (the measured load and centre of
//! pressure are kept), which this lumped Jacobian ignores; a step is kept only when the fitted
//! frames' RMSE falls (the best of 1, 2 and 4 times it, else a half or a quarter), so that
//! approximation can slow the fit but not worsen it. (The full normal equations with the pose's
//! share projected out per frame were tried and fitted the foreign generator's trials worse:
//! median held-out RMSE 2.9-3.1 times the noise floor against 2.7 for this step, as push-off,
//! where a narrow contact strip moves with small relief changes, dominates the error and the
//! linearisation fails there.)
//!
//! Regularised three ways, so that the relief cannot stand in for the catalogue effects: it is
//! one static field for every frame (no rate, depth or time dependence: not damping, not
//! nonlinear stiffness, not toe flexion); each step is damped ([`ShapeOptions::ridge`]) and
//! smoothed over neighbouring nodes (a binomial filter: not sensor blur's per-frame spread);
//! heights are bounded by [`ReliefMap::MAX_HEIGHT_M`]. Only the fitted frames are used; the
//! held-out frames judge it. `k` and the current effects' parameters are refitted on the final
//! relief.

use glam::{DVec2, DVec3};
use stancelab_core::geometry::ReliefMap;
use stancelab_core::raster::time_bracket_held;
use stancelab_pipeline::{ModelConfig, Param, Simulation, DEFAULT_STIFFNESS_PA_PER_M};

use crate::cache::Forward;
use crate::calibrate::{fit, starts_for, Calibration};
use crate::error::DiagnoseError;
use crate::lm::LmOptions;
use crate::objective::Objective;

/// Settings of [`fit_shape`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeOptions {
    /// Most Gauss-Newton iterations (one full simulation and three to five trial steps each).
    pub iterations: usize,
    /// Node spacing of the relief, m; `None`: the sensor pitch, within 4-10 mm.
    pub pitch_m: Option<f64>,
    /// Damping of each step: a node moves by the mean residual of its cells over `1 + ridge`.
    pub ridge: f64,
    /// Passes of the 3 x 3 binomial filter over each step.
    pub smoothing_passes: usize,
}

impl Default for ShapeOptions {
    fn default() -> Self {
        Self {
            iterations: 6,
            pitch_m: None,
            ridge: 0.1,
            smoothing_passes: 1,
        }
    }
}

/// The stiffness the Jacobian uses, Pa/m: the linear law's `k`, else the default.
fn stiffness(model: &ModelConfig) -> f64 {
    Param::LogStiffness
        .get(model)
        .map_or(DEFAULT_STIFFNESS_PA_PER_M, f64::exp)
}

/// The zero relief over the prepared sole's outline.
fn empty_relief(forward: &Forward<'_>, options: &ShapeOptions) -> Result<ReliefMap, DiagnoseError> {
    let prepared = forward.prepared();
    let m = prepared.measured();
    let pitch = options
        .pitch_m
        .unwrap_or_else(|| m.row_pitch_m.min(m.col_pitch_m).clamp(0.004, 0.01));
    let outline = &prepared.sole().outline;
    let (lo, hi) = outline.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    ReliefMap::covering(lo, hi, pitch).map_err(|e| DiagnoseError::Data {
        reason: format!("personal relief: {e}"),
    })
}

/// One fitted frame's loaded cells as the step sees them: each cell's bilinear node weights
/// on the relief, its grid position in the lab (m) and its residual `(p_sim - p_meas) / k` (m).
struct FrameCells {
    weights: Vec<[(usize, f64); 4]>,
    lab_m: Vec<DVec2>,
    residual_m: Vec<f64>,
}

/// The loaded cells of fitted frame `f` (either map at or over the threshold) placed on the
/// sole through the simulated pose of that frame.
fn frame_cells(
    forward: &Forward<'_>,
    objective: &Objective,
    simulation: &Simulation,
    relief: &ReliefMap,
    k: f64,
    f: usize,
) -> Option<FrameCells> {
    let prepared = forward.prepared();
    let (measured, grid, sole) = (prepared.measured(), prepared.grid(), prepared.sole());
    let hinge = sole.hinge();
    let axis = sole.mtp_axis_direction.truncate();
    let distal = if axis.perp().x < 0.0 {
        -axis.perp()
    } else {
        axis.perp()
    };
    let hinge_plan = sole.mtp_axis_point.truncate();
    let result = &simulation.result;
    let (j, w) = time_bracket_held(&result.t_s, *prepared.times_s().get(f)?)?;
    let kin = result.kinematics.get(if w < 0.5 { j } else { j + 1 })?;
    let poses = kin.segment_poses(Some(&hinge));
    let inverse = |pose: &stancelab_core::Pose, p: DVec3| {
        (pose.orientation.inverse() * (p - pose.position_m)).truncate()
    };
    let n = measured.rows * measured.cols;
    let meas = measured.frames_pa.get(f * n..(f + 1) * n)?;
    let sim = simulation.simulated.frames_pa.get(f * n..(f + 1) * n)?;
    let mut out = FrameCells {
        weights: Vec::new(),
        lab_m: Vec::new(),
        residual_m: Vec::new(),
    };
    for &c in &objective.cells {
        let (s, m) = (sim[c], meas[c]);
        if s < objective.threshold_pa && m < objective.threshold_pa {
            continue;
        }
        let lab = grid.cell_center_lab(c / measured.cols, c % measured.cols);
        let mut p = inverse(&poses.foot, lab.extend(0.0));
        if (p - hinge_plan).dot(distal) > 0.0 {
            p = inverse(&poses.toes, lab.extend(0.0));
        }
        if let Some(weights) = relief.weights(p) {
            out.weights.push(weights);
            out.lab_m.push(lab);
            out.residual_m.push((s - m) / k);
        }
    }
    Some(out)
}

/// One Gauss-Newton step of the relief heights from `simulation` (module docs), m per node:
/// at each node the mean of the residuals `(p_sim - p_meas) / k` of the loaded cells that read
/// it (bilinear weights; the lumped normal equations `sum w r / (sum w (1 + ridge))`), then
/// [`ShapeOptions::smoothing_passes`] of the binomial filter.
fn relief_step(
    forward: &Forward<'_>,
    objective: &Objective,
    simulation: &Simulation,
    model: &ModelConfig,
    relief: &ReliefMap,
    options: &ShapeOptions,
) -> Vec<f64> {
    let k = stiffness(model);
    let mut num = vec![0.0; relief.heights_m.len()];
    let mut den = vec![0.0; relief.heights_m.len()];
    for &f in &objective.fit_frames {
        let Some(frame) = frame_cells(forward, objective, simulation, relief, k, f) else {
            continue;
        };
        for (w, r) in frame.weights.iter().zip(&frame.residual_m) {
            for (i, wi) in w {
                num[*i] += wi * r;
                den[*i] += wi;
            }
        }
    }
    let step: Vec<f64> = num
        .iter()
        .zip(&den)
        .map(|(b, a)| {
            if *a > 0.0 {
                b / (a * (1.0 + options.ridge))
            } else {
                0.0
            }
        })
        .collect();
    (0..options.smoothing_passes).fold(step, |s, _| smooth(&s, relief.rows, relief.cols))
}

/// One pass of the normalised 3 x 3 binomial filter (weights 1-2-1 along each axis) over a
/// row-major node field.
fn smooth(v: &[f64], rows: usize, cols: usize) -> Vec<f64> {
    let mut out = vec![0.0; v.len()];
    for r in 0..rows {
        for c in 0..cols {
            let (mut sum, mut weight) = (0.0, 0.0);
            for (dr, wr) in [(-1i64, 1.0), (0, 2.0), (1, 1.0)] {
                for (dc, wc) in [(-1i64, 1.0), (0, 2.0), (1, 1.0)] {
                    let (rr, cc) = (r as i64 + dr, c as i64 + dc);
                    if rr < 0 || cc < 0 || rr >= rows as i64 || cc >= cols as i64 {
                        continue;
                    }
                    sum += wr * wc * v[rr as usize * cols + cc as usize];
                    weight += wr * wc;
                }
            }
            out[r * cols + c] = sum / weight;
        }
    }
    out
}

/// Fits the personal relief to the fitted frames starting from `current` (its relief, else
/// none), then refits `k` and `current`'s effect parameters on it (module docs).
///
/// # Errors
/// [`DiagnoseError::Data`] for a sole too large for a relief raster; the pipeline's errors for
/// a model it cannot simulate.
pub fn fit_shape(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    options: &ShapeOptions,
    lm: &LmOptions,
) -> Result<Calibration, DiagnoseError> {
    let measured = forward.prepared().measured();
    let mut model = current.model.clone();
    let mut relief = match &model.relief {
        Some(r) => r.clone(),
        None => empty_relief(forward, options)?,
    };
    let frames = &objective.fit_frames;
    let maps = forward.maps(&model, frames)?;
    let mut best = objective.rmse_kpa(measured, &maps, frames);
    for _ in 0..options.iterations {
        model.relief = Some(relief.clone());
        let simulation = forward.simulation(&model)?;
        let step = relief_step(forward, objective, &simulation, &model, &relief, options);
        // The load-driven pose takes up part of every step (the foot sinks or rolls to keep
        // its load and centre of pressure), most where few cells carry the load, so the step
        // is tried longer as well as shorter: the best of 1, 2 and 4 times it, else a half or
        // a quarter.
        let mut kept: Option<(ReliefMap, f64)> = None;
        for scale in [1.0, 2.0, 4.0, 0.5, 0.25] {
            if scale < 1.0 && kept.is_some() {
                break;
            }
            let mut trial = relief.clone();
            for (h, d) in trial.heights_m.iter_mut().zip(&step) {
                *h = (*h + scale * d).clamp(-ReliefMap::MAX_HEIGHT_M, ReliefMap::MAX_HEIGHT_M);
            }
            let mut candidate = model.clone();
            candidate.relief = Some(trial.clone());
            let maps = forward.maps(&candidate, frames)?;
            let rmse = objective.rmse_kpa(measured, &maps, frames);
            let floor = kept.as_ref().map_or(best * (1.0 - 1e-3), |k| k.1);
            if rmse < floor {
                kept = Some((trial, rmse));
            }
        }
        let Some((next, rmse)) = kept else {
            break;
        };
        (relief, best) = (next, rmse);
    }
    relief.validate().map_err(|e| DiagnoseError::Data {
        reason: format!("the fitted relief is invalid: {e}"),
    })?;
    // No step kept: the model as it came (no all-zero raster).
    model.relief = if relief.is_zero() {
        current.model.relief.clone()
    } else {
        Some(relief)
    };
    let starts = starts_for(&model, &current.effects, objective.max_measured_pa);
    fit(forward, objective, &model, &current.effects, &starts, lm)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The filter keeps a constant field and spreads a spike over its neighbours, conserving
    /// its sum away from the border.
    #[test]
    fn binomial_filter() {
        let flat = smooth(&[2.0; 12], 3, 4);
        assert!(flat.iter().all(|v| (v - 2.0).abs() < 1e-12));
        let mut spike = vec![0.0; 25];
        spike[12] = 16.0;
        let s = smooth(&spike, 5, 5);
        assert!((s[12] - 4.0).abs() < 1e-12 && (s[7] - 2.0).abs() < 1e-12);
        assert!((s[6] - 1.0).abs() < 1e-12);
        assert!((s.iter().sum::<f64>() - 16.0).abs() < 1e-12);
    }
}
