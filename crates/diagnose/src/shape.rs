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
//! Regularised three ways, so that the relief cannot stand in for the catalogue effects: it is
//! one static field for every frame (no rate, depth or time dependence: not damping, not
//! nonlinear stiffness, not toe flexion); it is smooth over 15 mm (not sensor blur's per-frame
//! spread); heights are bounded by [`ReliefMap::MAX_HEIGHT_M`] and pulled toward zero. Only the
//! fitted frames are used; the held-out frames judge it. `k` and the current effects'
//! parameters are refitted on the final relief.

use glam::DVec2;
use stancelab_core::geometry::sole::{ring_contains, ring_distance};
use stancelab_core::geometry::ReliefMap;
use stancelab_pipeline::{ModelConfig, Param, DEFAULT_STIFFNESS_PA_PER_M};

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
}

impl Default for ShapeOptions {
    fn default() -> Self {
        Self {
            iterations: 6,
            pitch_m: None,
            basis_spacing_m: 0.03,
            prior_sd_m: 0.003,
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
}
