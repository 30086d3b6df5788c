//! The shape calibration: the personal plantar relief ([`ReliefMap`]) of one foot, fitted to
//! its stance when the catalogue leaves a misfit above the noise floor.
//!
//! The relief is a smooth field on the sole: Gaussian bumps of SD half their spacing
//! ([`ShapeOptions::basis_spacing_m`], 30 mm: about 35 on an adult foot) centred on a grid over
//! the sole's outline, sampled on a raster of the sensor's pitch. Their heights are fitted with
//! `k` by the calibration's bounded Levenberg-Marquardt ([`crate::lm::minimise`]) on the fitted
//! frames' pressure residuals, the Jacobian by forward differences through the full load-driven
//! simulation: raising the sole by `dz` where it presses the ground lowers the pressure there
//! by `k dz` (seed 000 eq. 1 with `d -> d - dz`), and the solve moves the foot to keep the
//! measured load and centre of pressure, so the pose's share of every change is in the
//! Jacobian. (A lumped Gauss-Newton step that ignored that share, a node's step the mean of
//! `(p_sim - p_meas) / k` over its cells, was not a descent direction on the project's own
//! hidden-relief trial: every length of it raised the misfit.) Each coefficient has a Gaussian
//! prior of SD [`ShapeOptions::prior_sd_m`] (a residual of one noise SD per prior SD), so bumps
//! the data cannot see (off contact, a high arch) stay near zero.
//!
//! The bumps are 15 mm smooth and cannot place the sharper features of a real sole (the
//! metatarsal heads, the toe pads, the sulcus between them), so node-by-node Gauss-Newton
//! passes follow ([`ShapeOptions::refine_passes`], `refine_relief`): the fitted frames'
//! residual linearised by seed 000 eq. 1 with the load-driven pose's response in closed form
//! (the solve holds the measured load and centre of pressure, which takes each frame's
//! least-squares plane out of a pressure change), smoothed by a graph Laplacian and solved by
//! conjugate gradients; a pass is kept only when the simulation confirms it.
//!
//! Regularised three ways, so that the relief cannot stand in for the catalogue effects: it is
//! one static field for every frame (no rate, depth or time dependence: not damping, not
//! nonlinear stiffness, not toe flexion); it is smooth (the bumps over 15 mm, the node passes
//! by their Laplacian; not sensor blur's per-frame spread); heights are bounded by
//! [`ReliefMap::MAX_HEIGHT_M`] and the bumps pulled toward zero. Only the fitted frames are
//! used; the held-out frames judge it. `k` and the current effects' parameters are refitted
//! on the final relief.

use glam::{DVec2, DVec3};
use stancelab_compare::MapSeries;
use stancelab_core::geometry::sole::{ring_contains, ring_distance};
use stancelab_core::geometry::{ReliefMap, Segment, SoleMesh};
use stancelab_core::raster::time_bracket;
use stancelab_pipeline::{
    ModelConfig, Param, PreparedTrial, Simulation, DEFAULT_STIFFNESS_PA_PER_M,
};

use crate::cache::Forward;
use crate::calibrate::{fit, starts_for, Calibration};
use crate::error::DiagnoseError;
use crate::lm::{minimise, LmOptions, Unknown};
use crate::objective::Objective;

/// Settings of [`fit_shape`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeOptions {
    /// Most Jacobian evaluations of the relief fit (one simulation per bump and `k` each).
    pub iterations: usize,
    /// Node spacing of the relief raster, m; `None`: the sensor pitch, within 4-10 mm.
    pub pitch_m: Option<f64>,
    /// Spacing of the relief's bumps (each of SD half of it), m.
    pub basis_spacing_m: f64,
    /// Prior SD of a bump's height, m.
    pub prior_sd_m: f64,
    /// Most node-by-node Gauss-Newton passes after the bump fit (`refine_relief`); 0: none.
    pub refine_passes: usize,
}

impl Default for ShapeOptions {
    fn default() -> Self {
        Self {
            iterations: 6,
            pitch_m: None,
            basis_spacing_m: 0.03,
            prior_sd_m: 0.003,
            refine_passes: 8,
        }
    }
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
    let mut model = fit_basis(forward, objective, current, options, lm)?;
    if options.refine_passes > 0 {
        model = refine_relief(forward, objective, model, options.refine_passes)?;
    }
    if let Some(relief) = &model.relief {
        relief.validate().map_err(|e| DiagnoseError::Data {
            reason: format!("the fitted relief is invalid: {e}"),
        })?;
        // Nothing fitted: the model as it came (no all-zero raster).
        if relief.is_zero() {
            model.relief.clone_from(&current.model.relief);
        }
    }
    let starts = starts_for(&model, &current.effects, objective.max_measured_pa);
    fit(forward, objective, &model, &current.effects, &starts, lm)
}

/// `current` with its relief refined by `passes` node-by-node passes (`refine_relief`) with
/// its effects in, then `k` and the effects' parameters refitted: how a candidate effect is
/// judged against a relief fitted without it, at a few simulations per pass instead of a whole
/// [`fit_shape`]. `current` itself when it has no relief.
///
/// # Errors
/// As [`fit_shape`].
pub fn touch_up_relief(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    passes: usize,
    lm: &LmOptions,
) -> Result<Calibration, DiagnoseError> {
    if current.model.relief.is_none() || passes == 0 {
        return Ok(current.clone());
    }
    let model = refine_relief(forward, objective, current.model.clone(), passes)?;
    let starts = starts_for(&model, &current.effects, objective.max_measured_pa);
    fit(forward, objective, &model, &current.effects, &starts, lm)
}

/// The smooth basis of the relief: Gaussian bumps of SD half the spacing centred on a
/// `spacing_m` grid over the sole's outline (the centres within half a spacing of it), each
/// sampled at the nodes of `relief` (row-major node weights per bump, the small ones dropped).
fn bump_basis(outline: &[DVec2], relief: &ReliefMap, spacing_m: f64) -> Vec<Vec<(usize, f64)>> {
    let (lo, hi) = outline.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let sd = 0.5 * spacing_m;
    let (nx, ny) = (
        ((hi.x - lo.x) / spacing_m).round().max(1.0) as usize,
        ((hi.y - lo.y) / spacing_m).round().max(1.0) as usize,
    );
    let (dx, dy) = ((hi.x - lo.x) / nx as f64, (hi.y - lo.y) / ny as f64);
    let mut basis = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let c = DVec2::new(lo.x + i as f64 * dx, lo.y + j as f64 * dy);
            let near = ring_contains(outline, c) || ring_distance(outline, c) < 0.5 * spacing_m;
            if !near {
                continue;
            }
            let bump: Vec<(usize, f64)> = (0..relief.heights_m.len())
                .filter_map(|n| {
                    let w = libm::exp(-(relief.node_m(n) - c).length_squared() / (2.0 * sd * sd));
                    (w > 1e-3).then_some((n, w))
                })
                .collect();
            basis.push(bump);
        }
    }
    basis
}

/// `current`'s model with its relief refitted: bump coefficients (added to its relief, else to
/// none) and `k` by the bounded Levenberg-Marquardt of the calibration, on the fitted frames,
/// each coefficient pulled toward zero with a prior SD of [`ShapeOptions::prior_sd_m`].
fn fit_basis(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    options: &ShapeOptions,
    lm: &LmOptions,
) -> Result<ModelConfig, DiagnoseError> {
    let measured = forward.prepared().measured();
    let start = match &current.model.relief {
        Some(r) => r.clone(),
        None => empty_relief(forward, options)?,
    };
    let basis = bump_basis(
        &forward.prepared().sole().outline,
        &start,
        options.basis_spacing_m,
    );
    let frames = &objective.fit_frames;
    let k0 = Param::LogStiffness
        .get(&current.model)
        .unwrap_or(libm::log(DEFAULT_STIFFNESS_PA_PER_M));
    let model_at = |x: &[f64]| {
        let mut m = current.model.clone();
        Param::LogStiffness.set(&mut m, x[0]);
        let mut r = start.clone();
        for (b, c) in basis.iter().zip(&x[1..]) {
            for (n, w) in b {
                r.heights_m[*n] += c * w;
            }
        }
        for h in &mut r.heights_m {
            *h = h.clamp(-ReliefMap::MAX_HEIGHT_M, ReliefMap::MAX_HEIGHT_M);
        }
        m.relief = Some(r);
        m
    };
    // A coefficient of one prior SD weighs as one residual of the sensor noise (at least 1 kPa).
    let prior_weight = (objective.noise_pa * 1e-3).max(1.0) / options.prior_sd_m;
    let f = |x: &[f64], out: &mut Vec<f64>| -> Result<(), DiagnoseError> {
        let maps = forward.maps(&model_at(x), frames)?;
        objective.residuals_kpa(measured, &maps, frames, out);
        out.extend(x[1..].iter().map(|c| c * prior_weight));
        Ok(())
    };
    let mut unknowns = vec![crate::params::unknown(Param::LogStiffness)];
    unknowns.extend(basis.iter().map(|_| Unknown {
        lower: -ReliefMap::MAX_HEIGHT_M,
        upper: ReliefMap::MAX_HEIGHT_M,
        step: 2e-4,
    }));
    let mut x0 = vec![k0];
    x0.resize(basis.len() + 1, 0.0);
    let lm = LmOptions {
        max_iterations: options.iterations,
        ..*lm
    };
    let fit = minimise(f, &x0, &unknowns, &lm)?;
    Ok(model_at(&fit.x))
}

/// `model`'s relief refined node by node after the bump fit: Gauss-Newton steps
/// ([`relief_step`]) of the fitted frames' pressure residual, each from one full simulation
/// (the solved poses carry every loaded cell into the sole frame through its segment), kept
/// when a step of 1, 1/2 or 1/4 lowers the fitted frames' sum of squares by 0.1 %; the passes
/// stop at the first that does not. The bump basis is 15 mm smooth and cannot place the
/// sharper features a real sole has (metatarsal heads, toe pads, the sulcus between them); the
/// node steps reach the relief raster's own resolution, the sensor pitch. The relief stays one
/// static field shared by every frame. At most four simulations per pass.
///
/// # Errors
/// The pipeline's, for a model it cannot simulate.
pub(crate) fn refine_relief(
    forward: &Forward<'_>,
    objective: &Objective,
    mut model: ModelConfig,
    passes: usize,
) -> Result<ModelConfig, DiagnoseError> {
    let Some(mut relief) = model.relief.clone() else {
        return Ok(model);
    };
    let prepared = forward.prepared();
    let (sole, _) = model.shaped_sole(prepared.sole(), prepared.elements())?;
    let segments = node_segments(&sole, &relief);
    let k = libm::exp(
        Param::LogStiffness
            .get(&model)
            .unwrap_or(libm::log(DEFAULT_STIFFNESS_PA_PER_M)),
    );
    let frames = &objective.fit_frames;
    let sse = |maps: &MapSeries| {
        let mut r = Vec::new();
        objective.residuals_kpa(prepared.measured(), maps, frames, &mut r);
        r.iter().map(|v| v * v).sum::<f64>()
    };
    let mut best = sse(&forward.maps(&model, frames)?);
    for _ in 0..passes {
        let simulation = forward.simulation(&model)?;
        let cells = frame_cells(
            prepared,
            objective,
            &simulation,
            (&sole, &segments),
            &relief,
        );
        let step = relief_step(&cells, &relief, k);
        let mut kept = false;
        for alpha in [1.0, 0.5, 0.25] {
            let mut trial = relief.clone();
            for (h, d) in trial.heights_m.iter_mut().zip(&step) {
                *h = (*h + alpha * d).clamp(-ReliefMap::MAX_HEIGHT_M, ReliefMap::MAX_HEIGHT_M);
            }
            let mut next = model.clone();
            next.relief = Some(trial.clone());
            let e = sse(&forward.maps(&next, frames)?);
            if e < best * (1.0 - 1e-3) {
                (best, relief, model, kept) = (e, trial, next, true);
                break;
            }
        }
        if !kept {
            break;
        }
    }
    Ok(model)
}

/// The segment under each relief node: that of the nearest triangle of `sole` in plan,
/// `None` beyond one node spacing of every triangle.
fn node_segments(sole: &SoleMesh, relief: &ReliefMap) -> Vec<Option<Segment>> {
    let centroids: Vec<DVec2> = (0..sole.mesh.triangles.len())
        .map(|t| sole.mesh.centroid(t).truncate())
        .collect();
    (0..relief.heights_m.len())
        .map(|n| {
            let p = relief.node_m(n);
            centroids
                .iter()
                .zip(&sole.segment)
                .map(|(c, s)| (c.distance_squared(p), *s))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .filter(|(d2, _)| *d2 <= relief.pitch_m * relief.pitch_m)
                .map(|(_, s)| s)
        })
        .collect()
}

/// One fitted frame's loaded cells for [`relief_step`]: lab plan position (about the cells'
/// mean), the relief nodes under the cell (bilinear), the pressure the simulation is short of
/// there, Pa, and the inverse Gram matrix of the plane basis `(1, x, y)` over the cells.
struct FrameCells {
    positions: Vec<DVec2>,
    nodes: Vec<[(usize, f64); 4]>,
    short_pa: Vec<f64>,
    gram_inverse: glam::DMat3,
}

impl FrameCells {
    /// The cells at lab `positions` with their nodes and shortfalls, `None` for fewer than
    /// four or all on one line (no plane to take out).
    fn new(
        positions: Vec<DVec2>,
        nodes: Vec<[(usize, f64); 4]>,
        short_pa: Vec<f64>,
    ) -> Option<Self> {
        let mean = positions.iter().copied().sum::<DVec2>() / positions.len().max(1) as f64;
        let positions: Vec<DVec2> = positions.iter().map(|p| *p - mean).collect();
        let mut gram = glam::DMat3::ZERO;
        for p in &positions {
            let basis = DVec3::new(1.0, p.x, p.y);
            gram += glam::DMat3::from_cols(basis * basis.x, basis * basis.y, basis * basis.z);
        }
        (positions.len() >= 4 && gram.determinant().abs() > 1e-18).then(|| Self {
            positions,
            nodes,
            short_pa,
            gram_inverse: gram.inverse(),
        })
    }

    /// `v` minus its least-squares plane over the cells (what the load-driven pose leaves of a
    /// pressure change: the solve holds the load and centre of pressure).
    fn without_plane(&self, v: &mut [f64]) {
        let mut b = DVec3::ZERO;
        for (p, x) in self.positions.iter().zip(v.iter()) {
            b += DVec3::new(1.0, p.x, p.y) * *x;
        }
        let c = self.gram_inverse * b;
        for (p, x) in self.positions.iter().zip(v.iter_mut()) {
            *x -= c.x + c.y * p.x + c.z * p.y;
        }
    }
}

/// The loaded cells of every fitted frame, carried into the sole frame through their segment's
/// solved pose ([`refine_relief`]).
fn frame_cells(
    prepared: &PreparedTrial,
    objective: &Objective,
    simulation: &Simulation,
    (sole, segments): (&SoleMesh, &[Option<Segment>]),
    relief: &ReliefMap,
) -> Vec<FrameCells> {
    let (measured, grid) = (prepared.measured(), prepared.grid());
    let cells = measured.rows * measured.cols;
    let hinge = sole.hinge();
    let segment_at = |q: DVec3| {
        relief.weights(q.truncate()).and_then(|w| {
            w.iter()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .and_then(|(n, _)| segments.get(*n).copied().flatten())
        })
    };
    let result = &simulation.result;
    let mut out = Vec::new();
    for &f in &objective.fit_frames {
        let Some((j, w)) = prepared
            .times_s()
            .get(f)
            .and_then(|&t| time_bracket(&result.t_s, t))
        else {
            continue;
        };
        let Some(kin) = result.kinematics.get(if w < 0.5 { j } else { j + 1 }) else {
            continue;
        };
        let poses = kin.segment_poses(Some(&hinge));
        let (Some(m), Some(s)) = (
            measured.frames_pa.get(f * cells..(f + 1) * cells),
            simulation
                .simulated
                .frames_pa
                .get(f * cells..(f + 1) * cells),
        ) else {
            continue;
        };
        let (mut positions, mut nodes, mut short_pa) = (Vec::new(), Vec::new(), Vec::new());
        for &c in &objective.cells {
            let (pm, ps) = (
                m.get(c).copied().unwrap_or(0.0),
                s.get(c).copied().unwrap_or(0.0),
            );
            // Only cells the sole presses on respond to its height (seed 000 eq. 1).
            if ps <= 0.0 {
                continue;
            }
            let lab = grid.to_lab(measured.cell_centre_m(c));
            let ground = lab.extend(0.0);
            let on_foot = poses.foot.local_point(ground);
            let q = if segment_at(on_foot) == Some(Segment::Foot) {
                on_foot
            } else {
                let on_toes = poses.toes.local_point(ground);
                if segment_at(on_toes) == Some(Segment::Toes) {
                    on_toes
                } else {
                    on_foot
                }
            };
            let Some(ws) = relief.weights(q.truncate()) else {
                continue;
            };
            positions.push(lab);
            nodes.push(ws);
            short_pa.push(pm - ps);
        }
        out.extend(FrameCells::new(positions, nodes, short_pa));
    }
    out
}

/// The relief's height step, m ([`refine_relief`]): the Gauss-Newton step of the fitted
/// frames' pressure residual linearised by seed 000 eq. 1 with the load-driven pose's
/// response. Lowering the sole by `dz` under a loaded cell raises its pressure by `k dz`, and
/// the solve then moves the foot so that the load and centre of pressure stay the measured
/// ones, which takes the least-squares plane out of each frame's change: the step `u = k dz`
/// minimises `sum_f |e_f - (I - P_f) S_f u|^2 + lambda |grad u|^2` (`e_f` the pressure the
/// simulation is short of on frame `f`'s loaded cells, `S_f` the bilinear sampling of the
/// nodes, `P_f` the plane projection), solved by conjugate gradients. `lambda` is
/// [`SMOOTHING`] times the median observation weight of a node.
fn relief_step(frames: &[FrameCells], relief: &ReliefMap, k_pa_per_m: f64) -> Vec<f64> {
    let n = relief.heights_m.len();
    let mut diagonal = vec![0.0; n];
    for f in frames {
        for ws in &f.nodes {
            for (i, w) in ws {
                diagonal[*i] += w * w;
            }
        }
    }
    let mut seen: Vec<f64> = diagonal.iter().copied().filter(|d| *d > 0.0).collect();
    if seen.is_empty() {
        return vec![0.0; n];
    }
    seen.sort_by(f64::total_cmp);
    let lambda = SMOOTHING * seen[seen.len() / 2];
    let ridge = 1e-3 * seen[seen.len() / 2];
    let (rows, cols) = (relief.rows, relief.cols);
    let active: Vec<bool> = diagonal.iter().map(|d| *d > 0.0).collect();
    // A u: data term plus the graph Laplacian of the active nodes (4-neighbours) and a ridge.
    let apply = |u: &[f64], out: &mut [f64]| {
        out.iter_mut().for_each(|v| *v = 0.0);
        let mut v = Vec::new();
        for f in frames {
            v.clear();
            v.extend(
                f.nodes
                    .iter()
                    .map(|ws| ws.iter().map(|(i, w)| w * u[*i]).sum::<f64>()),
            );
            f.without_plane(&mut v);
            for (ws, x) in f.nodes.iter().zip(&v) {
                for (i, w) in ws {
                    out[*i] += w * x;
                }
            }
        }
        for i in 0..n {
            if !active[i] {
                continue;
            }
            out[i] += ridge * u[i];
            let (r, c) = (i / cols, i % cols);
            let mut neighbour = |j: usize| {
                if active[j] {
                    out[i] += lambda * (u[i] - u[j]);
                }
            };
            if c > 0 {
                neighbour(i - 1);
            }
            if c + 1 < cols {
                neighbour(i + 1);
            }
            if r > 0 {
                neighbour(i - cols);
            }
            if r + 1 < rows {
                neighbour(i + cols);
            }
        }
    };
    // Right-hand side: -S^T (I - P) e, sign so that u > 0 raises the sole (less pressure).
    let mut rhs = vec![0.0; n];
    let mut v = Vec::new();
    for f in frames {
        v.clear();
        v.extend_from_slice(&f.short_pa);
        f.without_plane(&mut v);
        for (ws, x) in f.nodes.iter().zip(&v) {
            for (i, w) in ws {
                rhs[*i] -= w * x;
            }
        }
    }
    let u = conjugate_gradients(apply, &rhs, CG_ITERATIONS);
    u.iter().map(|x| x / k_pa_per_m).collect()
}

/// Smoothing weight of [`relief_step`], relative to a node's median observation weight.
const SMOOTHING: f64 = 0.5;
/// Conjugate-gradient iterations of [`relief_step`].
const CG_ITERATIONS: usize = 60;

/// Solves `A x = b` for a symmetric positive semi-definite `A` given as `apply`, from zero,
/// by at most `iterations` conjugate-gradient steps.
fn conjugate_gradients(
    apply: impl Fn(&[f64], &mut [f64]),
    b: &[f64],
    iterations: usize,
) -> Vec<f64> {
    let n = b.len();
    let mut x = vec![0.0; n];
    let mut r = b.to_vec();
    let mut p = r.clone();
    let mut ap = vec![0.0; n];
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut rr = dot(&r, &r);
    let stop = 1e-12 * rr.max(f64::MIN_POSITIVE);
    for _ in 0..iterations {
        if rr <= stop {
            break;
        }
        apply(&p, &mut ap);
        let pap = dot(&p, &ap);
        if pap <= 0.0 || !pap.is_finite() {
            break;
        }
        let alpha = rr / pap;
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        let next = dot(&r, &r);
        let beta = next / rr;
        rr = next;
        for i in 0..n {
            p[i] = r[i] + beta * p[i];
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The even-odd test inside and outside a square, and the bumps of a 100 x 40 mm
    /// rectangle at 20 mm: a 6 x 3 grid of centres, each bump 1 at its centre node.
    #[test]
    fn bump_basis_covers_the_outline() {
        let square = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        assert!(ring_contains(&square, DVec2::new(0.5, 0.5)));
        assert!(!ring_contains(&square, DVec2::new(1.5, 0.5)));
        let rect = [
            DVec2::new(0.0, -0.02),
            DVec2::new(0.1, -0.02),
            DVec2::new(0.1, 0.02),
            DVec2::new(0.0, 0.02),
        ];
        let relief =
            ReliefMap::covering(DVec2::new(0.0, -0.02), DVec2::new(0.1, 0.02), 0.005).unwrap();
        let basis = bump_basis(&rect, &relief, 0.02);
        assert_eq!(basis.len(), 6 * 3);
        for bump in &basis {
            let top = bump.iter().map(|(_, w)| *w).fold(0.0, f64::max);
            assert!((top - 1.0).abs() < 1e-12, "{top}");
        }
    }

    /// Conjugate gradients solve a 3 x 3 symmetric positive-definite system to 1e-10.
    #[test]
    fn conjugate_gradients_solve_a_small_system() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let x_true = [1.0, -2.0, 0.5];
        let b: Vec<f64> = a
            .iter()
            .map(|row| row.iter().zip(&x_true).map(|(r, x)| r * x).sum())
            .collect();
        let x = conjugate_gradients(
            |u, out| {
                for (o, row) in out.iter_mut().zip(&a) {
                    *o = row.iter().zip(u).map(|(r, v)| r * v).sum();
                }
            },
            &b,
            10,
        );
        for (x, t) in x.iter().zip(&x_true) {
            assert!((x - t).abs() < 1e-10, "{x} vs {t}");
        }
    }

    /// A sole that presses `k h` too hard over a smooth bump `h` (no plane in it) is raised by
    /// `h` to within 20 % (RMS, after the plane each frame's pose takes up; 14 % when this was
    /// written, the Laplacian smoothing's flattening of the bump's top), from five frames
    /// that see different parts of it; a planar shortfall gives no step (the pose absorbs it).
    #[test]
    fn the_relief_step_recovers_a_bump_and_ignores_a_plane() {
        let relief = ReliefMap::covering(DVec2::ZERO, DVec2::new(0.1, 0.06), 0.005).unwrap();
        let k = 2e7;
        let bump = |p: DVec2| {
            let d = p - DVec2::new(0.05, 0.03);
            0.001 * libm::exp(-d.length_squared() / (2.0 * 0.012 * 0.012))
        };
        let frames_for = |short: &dyn Fn(DVec2) -> f64| -> Vec<FrameCells> {
            (0..5)
                .filter_map(|f| {
                    let lo = 0.01 * f as f64;
                    let mut cells = (Vec::new(), Vec::new(), Vec::new());
                    for n in 0..relief.heights_m.len() {
                        let p = relief.node_m(n);
                        if p.x < lo || p.x > lo + 0.06 || p.y < 0.0 || p.y > 0.06 {
                            continue;
                        }
                        if let Some(ws) = relief.weights(p + DVec2::splat(1e-9)) {
                            cells.0.push(p);
                            cells.1.push(ws);
                            cells.2.push(short(p));
                        }
                    }
                    FrameCells::new(cells.0, cells.1, cells.2)
                })
                .collect()
        };
        let frames = frames_for(&|p| -k * bump(p));
        let step = relief_step(&frames, &relief, k);
        let seen: Vec<usize> = (0..step.len()).filter(|&n| step[n] != 0.0).collect();
        let deplane = |v: &dyn Fn(usize) -> f64| -> Vec<f64> {
            let ps: Vec<DVec2> = seen.iter().map(|&n| relief.node_m(n)).collect();
            let values: Vec<f64> = seen.iter().map(|&n| v(n)).collect();
            let cells =
                FrameCells::new(ps, vec![[(0, 0.0); 4]; seen.len()], values.clone()).unwrap();
            let mut out = values;
            cells.without_plane(&mut out);
            out
        };
        let want = deplane(&|n| bump(relief.node_m(n)));
        let got = deplane(&|n| step[n]);
        let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        let error: Vec<f64> = got.iter().zip(&want).map(|(g, w)| g - w).collect();
        assert!(seen.len() > 100, "{} nodes seen", seen.len());
        assert!(
            rms(&error) < 0.2 * rms(&want),
            "error {} of {}",
            rms(&error),
            rms(&want)
        );
        let planar = frames_for(&|p| 1e4 * (1.0 + 20.0 * p.x - 10.0 * p.y));
        let flat = relief_step(&planar, &relief, k);
        let largest = flat.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(largest < 1e-9, "step {largest} m from a planar shortfall");
    }
}
