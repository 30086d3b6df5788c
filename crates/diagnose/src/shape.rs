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
//! pressure are kept), which the Jacobian ignores; a step is kept only when the fitted frames'
//! RMSE falls (halved up to twice otherwise), so that approximation can slow the fit but not
//! worsen it.
//!
//! Regularised three ways, so that the relief cannot stand in for the catalogue effects: it is
//! one static field for every frame (no rate, depth or time dependence: not damping, not
//! nonlinear stiffness, not toe flexion); each step is shrunk where few cell readings inform a
//! node and smoothed over neighbouring nodes (a binomial filter: not sensor blur's per-frame
//! spread); heights are bounded by [`ReliefMap::MAX_HEIGHT_M`]. Only the fitted frames are used;
//! the held-out frames judge it. `k` and the current effects' parameters are refitted on the
//! final relief.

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
    /// Most Gauss-Newton iterations (one full simulation and one to three trial steps each).
    pub iterations: usize,
    /// Node spacing of the relief, m; `None`: the sensor pitch, within 4-10 mm.
    pub pitch_m: Option<f64>,
    /// Ridge of the step's normal equations, relative to their diagonal (damps the nodes few
    /// loaded cells read).
    pub ridge: f64,
    /// Fitted frames with fewer measured loaded cells than this share of the most loaded
    /// one's are left out of the relief fit (heel strike and push-off: there a narrow contact
    /// patch moves with small relief changes, so a relief fitted to those instants does not
    /// hold between them); `k` is refitted on every fitted frame.
    pub min_contact_share: f64,
    /// Whether the step accounts for what the load-driven pose takes up of it (else each node
    /// moves by the mean residual of the cells that read it).
    pub pose_coupling: bool,
    /// Passes of the 3 x 3 binomial filter over each step.
    pub smoothing_passes: usize,
}

impl Default for ShapeOptions {
    fn default() -> Self {
        let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
        Self {
            iterations: env("XI", 6.0) as usize,
            pitch_m: std::env::var("XP").ok().and_then(|v| v.parse().ok()),
            ridge: env("XS", 0.1),
            min_contact_share: env("XC", 0.5),
            pose_coupling: env("XK", 1.0) > 0.5,
            smoothing_passes: env("XM", 1.0) as usize,
        }
    }
}

/// The stiffness the Jacobian uses, Pa/m: the linear law's `k`, else the default.
fn stiffness(model: &ModelConfig) -> f64 {
    Param::LogStiffness
        .get(model)
        .map_or(DEFAULT_STIFFNESS_PA_PER_M, f64::exp)
}

/// The fitted frames the relief is fitted on: those whose measured loaded cells are at least
/// [`ShapeOptions::min_contact_share`] of the most loaded fitted frame's (foot flat; heel
/// strike and push-off left out).
fn shape_frames(forward: &Forward<'_>, objective: &Objective, options: &ShapeOptions) -> Vec<usize> {
    let measured = forward.prepared().measured();
    let n = measured.rows * measured.cols;
    let loaded: Vec<usize> = objective
        .fit_frames
        .iter()
        .map(|&f| {
            measured
                .frames_pa
                .get(f * n..(f + 1) * n)
                .map_or(0, |m| m.iter().filter(|v| **v >= objective.threshold_pa).count())
        })
        .collect();
    let most = loaded.iter().copied().max().unwrap_or(0) as f64;
    objective
        .fit_frames
        .iter()
        .zip(&loaded)
        .filter(|(_, l)| **l as f64 >= options.min_contact_share * most)
        .map(|(f, _)| *f)
        .collect()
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
    let distal = if axis.perp().x < 0.0 { -axis.perp() } else { axis.perp() };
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

/// An orthonormal basis (over the cells) of the depth changes a small rigid motion of the
/// foot makes at lab points `lab_m`: `1`, `X` and `Y` (height, roll, pitch), by Gram-Schmidt;
/// fewer columns when the cells do not span them.
fn pose_basis(lab_m: &[DVec2]) -> Vec<Vec<f64>> {
    let mean = lab_m.iter().copied().sum::<DVec2>() / lab_m.len().max(1) as f64;
    let raw = [
        vec![1.0; lab_m.len()],
        lab_m.iter().map(|p| p.x - mean.x).collect(),
        lab_m.iter().map(|p| p.y - mean.y).collect(),
    ];
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(3);
    for mut v in raw {
        for q in &basis {
            let d: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(q).for_each(|(a, b)| *a -= d * b);
        }
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if norm > 1e-9 * (lab_m.len() as f64).sqrt() {
            v.iter_mut().for_each(|a| *a /= norm);
            basis.push(v);
        }
    }
    basis
}

/// One Gauss-Newton step of the relief heights from `simulation` (module docs), m per node.
///
/// Per fitted frame the depth change at a loaded cell is `B dz` (the bilinear reading of the
/// step) minus what the load-driven pose takes up: its projection `P_f` onto the rigid-motion
/// basis of that frame's loaded cells ([`pose_basis`]). The step solves
/// `(sum_f B^T (I - P_f) B + lambda D) dz = sum_f B^T (I - P_f) r_f` over the nodes any loaded
/// cell reads, with `D` the diagonal of the first sum and `lambda` =
/// [`ShapeOptions::ridge`].
fn relief_step(
    forward: &Forward<'_>,
    objective: &Objective,
    frames: &[usize],
    simulation: &Simulation,
    model: &ModelConfig,
    relief: &ReliefMap,
    options: &ShapeOptions,
) -> Vec<f64> {
    let k = stiffness(model);
    let frames: Vec<FrameCells> = frames
        .iter()
        .filter_map(|&f| frame_cells(forward, objective, simulation, relief, k, f))
        .collect();
    // The nodes any loaded cell reads, numbered densely.
    let mut slot = vec![usize::MAX; relief.heights_m.len()];
    let mut nodes = Vec::new();
    for w in frames.iter().flat_map(|f| &f.weights).flatten() {
        if slot[w.0] == usize::MAX {
            slot[w.0] = nodes.len();
            nodes.push(w.0);
        }
    }
    let m = nodes.len();
    let mut a = vec![0.0; m * m];
    let mut b = vec![0.0; m];
    for frame in &frames {
        for (w, r) in frame.weights.iter().zip(&frame.residual_m) {
            for (i, wi) in w {
                b[slot[*i]] += wi * r;
                for (j, wj) in w {
                    a[slot[*i] * m + slot[*j]] += wi * wj;
                }
            }
        }
        if !options.pose_coupling {
            continue;
        }
        for q in pose_basis(&frame.lab_m) {
            // B^T q over this frame's nodes, and q^T r.
            let mut bq: Vec<(usize, f64)> = Vec::new();
            let mut dense = std::collections::HashMap::new();
            for (w, qc) in frame.weights.iter().zip(&q) {
                for (i, wi) in w {
                    *dense.entry(slot[*i]).or_insert(0.0) += wi * qc;
                }
            }
            bq.extend(dense);
            let qr: f64 = q.iter().zip(&frame.residual_m).map(|(x, y)| x * y).sum();
            for &(i, vi) in &bq {
                b[i] -= vi * qr;
                for &(j, vj) in &bq {
                    a[i * m + j] -= vi * vj;
                }
            }
        }
    }
    if !options.pose_coupling {
        // Lumped: each node's row summed onto its diagonal (the mean residual of the cells
        // that read it, shrunk where few do).
        for i in 0..m {
            let row: f64 = a[i * m..(i + 1) * m].iter().sum();
            a[i * m..(i + 1) * m].iter_mut().for_each(|v| *v = 0.0);
            a[i * m + i] = row;
        }
    }
    let mean_diag = (0..m).map(|i| a[i * m + i]).sum::<f64>() / m.max(1) as f64;
    for i in 0..m {
        a[i * m + i] += options.ridge * a[i * m + i] + 1e-6 * mean_diag.max(1e-12);
    }
    let solved = crate::lm::cholesky_solve(&a, &b).unwrap_or_else(|| vec![0.0; m]);
    let mut step = vec![0.0; relief.heights_m.len()];
    for (n, v) in nodes.iter().zip(solved) {
        step[*n] = v;
    }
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
    let frames = shape_frames(forward, objective, options);
    let maps = forward.maps(&model, &frames)?;
    let mut best = objective.rmse_kpa(measured, &maps, &frames);
    for _ in 0..options.iterations {
        model.relief = Some(relief.clone());
        let simulation = forward.simulation(&model)?;
        let step = relief_step(
            forward,
            objective,
            &frames,
            &simulation,
            &model,
            &relief,
            options,
        );
        if std::env::var("XD").is_ok() {
            let sole = forward.prepared().sole();
            let (l, w) = (sole.params.foot_length_m, sole.params.foot_width_m);
            let med = if sole.side == stancelab_core::geometry::Side::Right { 1.0 } else { -1.0 };
            let probe = ReliefMap { heights_m: step.clone(), ..relief.clone() };
            for (name, u, v) in [("arch", 0.45, 0.25), ("head1", 0.72, 0.27), ("hallux", 0.9, 0.23), ("lat heads", 0.66, -0.4), ("heel", 0.12, 0.0), ("mid head", 0.72, 0.0)] {
                eprintln!("  step at {name}: {:.2} mm (now {:.2})", probe.height_m(DVec2::new(u * l, med * v * w)) * 1e3, relief.height_m(DVec2::new(u * l, med * v * w)) * 1e3);
            }
        }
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
            let maps = forward.maps(&candidate, &frames)?;
            let rmse = objective.rmse_kpa(measured, &maps, &frames);
            if std::env::var("XD").is_ok() { eprintln!("shape: scale {scale} rmse {rmse:.2} best {best:.2}"); }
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
    model.relief = Some(relief);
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
