//! Calibration (seed 000_fd93c816cbd773c1.txt section 2.2): fit the model's global parameters
//! to one trial by minimising the [`Objective`] on its fitted frames, report the error on the
//! held-out frames and each parameter's standard error.

use std::borrow::Cow;
use std::collections::BTreeMap;

use serde::Serialize;
use stancelab_core::geometry::{SoleMesh, SoleParams};
use stancelab_pipeline::{ModelConfig, PreparedTrial};

use crate::cache::Forward;
use crate::error::DiagnoseError;
use crate::lm::{minimise, LmOptions};
use crate::objective::Objective;
use crate::params::{parameters_of, unknown, Effect, Param};

/// Where a calibration starts its stiffness.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StiffnessStart {
    /// From the data: the best of a scan of `ln k` and [`stiffness_from_contact`].
    #[default]
    Data,
    /// The data's scan with the start model's own stiffness (e.g. a diagnosis's final model)
    /// among its candidates: fitted from when it fits better than the scan's points.
    Model,
}

/// Settings of a calibration (default: [`LmOptions::default`], the prepared sole, the
/// stiffness started from the data).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CalibrateOptions {
    /// The optimiser's.
    pub lm: LmOptions,
    /// Where the stiffness starts.
    pub stiffness_start: StiffnessStart,
    /// Sole refinement of the fit loop ([`SoleParams::refinement`]; 1 = seed 000's element
    /// counts). `None` keeps the prepared sole.
    pub refinement: Option<f64>,
}

/// A fitted value in its reported unit and its standard error (same unit; by the delta method
/// for the parameters fitted as logarithms).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Value.
    pub value: f64,
    /// Standard error from `s^2 (J^T J)^-1` at the optimum.
    pub standard_error: f64,
}

/// A calibrated model and how well it fits. Errors are pressure RMSE in kPa over the support
/// cells ([`Objective`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Calibration {
    /// The fitted model.
    pub model: ModelConfig,
    /// The catalogue effects in it.
    pub effects: Vec<Effect>,
    /// Fitted parameters by name (`stiffness_pa_per_m`, then `<effect>.<parameter>`).
    pub parameters: BTreeMap<String, Estimate>,
    /// RMSE on the fitted frames, kPa.
    pub rmse_fit_kpa: f64,
    /// RMSE on the held-out frames, kPa.
    pub rmse_held_out_kpa: f64,
    /// Fitted frames, held-out frames, support cells.
    pub frames_fit: usize,
    /// Held-out frames.
    pub frames_held_out: usize,
    /// Support cells.
    pub cells: usize,
    /// Sensor noise SD the simulated maps were read through ([`Objective::with_noise`]), kPa.
    pub noise_sd_kpa: f64,
    /// Optimiser iterations (Jacobians) over all starts.
    pub iterations: usize,
    /// Whether the optimiser converged from the start that gave this fit
    /// ([`crate::lm::LmStop`]); a fit that did not is reported, not hidden.
    pub converged: bool,
    /// Why the optimiser stopped there, one line.
    pub stop: String,
    /// Why the standard errors are null, when they are.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub standard_error_note: Option<String>,
    /// Contact simulations run: by the fit (in a diagnosis's steps), or by the whole
    /// calibration (from [`calibrate`]: its start and noise estimate too).
    pub simulations: usize,
    /// Sum of squared reported residuals per held-out block, kPa^2
    /// ([`Objective::held_block_sse_kpa2`]; not serialised).
    #[serde(skip)]
    pub held_out_block_sse_kpa2: Vec<f64>,
}

/// A copy of `prepared` on a sole of `refinement` (same size and side), through
/// [`PreparedTrial::with_sole`] (elements and start poses rebuilt on it).
///
/// # Errors
/// [`DiagnoseError::Data`] for a refinement the sole generator refuses.
pub fn with_refinement(
    prepared: &PreparedTrial,
    refinement: f64,
) -> Result<PreparedTrial, DiagnoseError> {
    let dims = prepared.dims();
    let mut params = SoleParams::new(prepared.side(), dims.length_m, dims.width_m);
    params.refinement = refinement;
    let fail = |e: String| DiagnoseError::Data {
        reason: format!("sole at refinement {refinement}: {e}"),
    };
    let sole = SoleMesh::generate(&params).map_err(|e| fail(e.to_string()))?;
    prepared.with_sole(sole).map_err(|e| fail(e.to_string()))
}

/// `prepared` on the fit loop's sole of `options` (a refined copy, or itself).
///
/// # Errors
/// As [`with_refinement`].
pub fn fit_sole<'a>(
    prepared: &'a PreparedTrial,
    options: &CalibrateOptions,
) -> Result<Cow<'a, PreparedTrial>, DiagnoseError> {
    Ok(match options.refinement {
        Some(r) => Cow::Owned(with_refinement(prepared, r)?),
        None => Cow::Borrowed(prepared),
    })
}

fn model_at(base: &ModelConfig, params: &[Param], x: &[f64]) -> ModelConfig {
    let mut m = base.clone();
    for (p, v) in params.iter().zip(x) {
        p.set(&mut m, *v);
    }
    m
}

/// Fits every parameter of `base` plus `effects` from each of `starts` and keeps the best fit.
///
/// # Errors
/// The pipeline's for a model that cannot be simulated; [`DiagnoseError::Fit`] for start
/// vectors of the wrong length.
pub fn fit(
    forward: &Forward<'_>,
    objective: &Objective,
    base: &ModelConfig,
    effects: &[Effect],
    starts: &[Vec<f64>],
    options: &LmOptions,
) -> Result<Calibration, DiagnoseError> {
    fit_some(
        forward,
        objective,
        base,
        effects,
        &parameters_of(effects),
        starts,
        options,
    )
}

/// Fits only `params` (the rest of `base` held) with `effects` on, from each of `starts`
/// (vectors over `params`), and keeps the best fit.
///
/// # Errors
/// As [`fit`].
pub fn fit_some(
    forward: &Forward<'_>,
    objective: &Objective,
    base: &ModelConfig,
    effects: &[Effect],
    params: &[Param],
    starts: &[Vec<f64>],
    options: &LmOptions,
) -> Result<Calibration, DiagnoseError> {
    let unknowns: Vec<_> = params.iter().map(|p| unknown(*p)).collect();
    let measured = forward.prepared().measured();
    let mut best: Option<crate::lm::LmFit> = None;
    let mut iterations = 0;
    let before = forward.simulations();
    for start in starts {
        let fit = minimise(
            |x, out| {
                let maps = forward.maps(&model_at(base, params, x), &objective.fit_frames)?;
                out.clear();
                objective.residuals_kpa(measured, &maps, &objective.fit_frames, out);
                Ok(())
            },
            start,
            &unknowns,
            options,
        )?;
        iterations += fit.iterations;
        if best
            .as_ref()
            .is_none_or(|b| fit.sum_squares < b.sum_squares)
        {
            best = Some(fit);
        }
    }
    let Some(fit) = best else {
        return Err(DiagnoseError::Fit {
            reason: "no start values given".into(),
        });
    };
    let model = model_at(base, params, &fit.x);
    let maps = forward.maps(&model, &objective.all_frames())?;
    let mut parameters = BTreeMap::new();
    let owner: Vec<String> = params
        .iter()
        .map(|p| {
            effects
                .iter()
                .find(|e| e.parameters().contains(p))
                .map_or_else(String::new, |e| format!("{}.", e.name()))
        })
        .collect();
    for ((p, (x, se)), prefix) in params
        .iter()
        .zip(fit.x.iter().zip(&fit.standard_error))
        .zip(&owner)
    {
        let value = p.report_value(*x);
        let standard_error = match p {
            Param::LogStiffness | Param::LogCeiling => value * se,
            _ => *se,
        };
        parameters.insert(
            format!("{prefix}{}", p.name()),
            Estimate {
                value,
                standard_error,
            },
        );
    }
    Ok(Calibration {
        effects: effects.to_vec(),
        parameters,
        rmse_fit_kpa: objective.rmse_kpa(measured, &maps, &objective.fit_frames),
        rmse_held_out_kpa: objective.rmse_kpa(measured, &maps, &objective.held_frames),
        frames_fit: objective.fit_frames.len(),
        frames_held_out: objective.held_frames.len(),
        cells: objective.cells.len(),
        noise_sd_kpa: objective.noise_pa * 1e-3,
        iterations,
        converged: fit.converged,
        stop: fit.stop.describe().to_owned(),
        standard_error_note: fit.standard_error_note.clone(),
        simulations: forward.simulations() - before,
        held_out_block_sse_kpa2: objective.held_block_sse_kpa2(measured, &maps),
        model,
    })
}

/// The start vectors of `base` extended by `effects` (the effects' own starts; the values
/// already in `base` for parameters it has).
#[must_use]
pub fn starts_for(base: &ModelConfig, effects: &[Effect], max_measured_pa: f64) -> Vec<Vec<f64>> {
    let mut starts = vec![vec![Param::LogStiffness
        .get(base)
        .unwrap_or(libm::log(stancelab_pipeline::DEFAULT_STIFFNESS_PA_PER_M))]];
    for e in effects {
        let current: Option<Vec<f64>> = e.parameters().iter().map(|p| p.get(base)).collect();
        let options = match (current, e) {
            // Damping's c is in every linear model (0 = off): start from the effect's values.
            (Some(c), eff) if *eff != Effect::Damping || c.iter().any(|v| *v != 0.0) => vec![c],
            _ => crate::params::starts(*e, max_measured_pa),
        };
        starts = starts
            .iter()
            .flat_map(|s| {
                options.iter().map(move |o| {
                    let mut v = s.clone();
                    v.extend_from_slice(o);
                    v
                })
            })
            .collect();
    }
    starts
}

/// Bisection steps of [`stiffness_from_contact`]: the box of `ln k` (9.2 wide) to 0.001.
pub const CONTACT_BISECTIONS: usize = 14;

/// `ln k` at which the simulated mean contact pressure of the most loaded fitted frame (its
/// load over the area of cells read above the sensor threshold) equals the measured one: a
/// start taken from the data rather than a constant. Under a given load a stiffer sole sinks
/// less and touches a smaller area, so the loaded area falls as `k` rises and bisection on
/// `ln k` over its box finds it; a measured area outside what the box can produce gives the
/// nearer bound. (The peak pressure is not monotonic in `k`: a very soft sole sinks onto its
/// heel and concentrates the load there.) One frame per step, [`CONTACT_BISECTIONS`] steps.
///
/// # Errors
/// The pipeline's, for a model it cannot simulate; [`DiagnoseError::Data`] without fitted
/// frames.
pub fn stiffness_from_contact(
    forward: &Forward<'_>,
    objective: &Objective,
    base: &ModelConfig,
) -> Result<f64, DiagnoseError> {
    let measured = forward.prepared().measured();
    let cells = measured.rows * measured.cols;
    let frame_of = |f: usize| measured.frames_pa.get(f * cells..(f + 1) * cells);
    let load = |f: usize| frame_of(f).map_or(0.0, |v| v.iter().sum::<f64>());
    let Some(frame) = objective
        .fit_frames
        .iter()
        .copied()
        .max_by(|a, b| load(*a).total_cmp(&load(*b)))
    else {
        return Err(DiagnoseError::Data {
            reason: "no fitted frame to take a start stiffness from".into(),
        });
    };
    let threshold_pa = objective.threshold_pa;
    let loaded = |v: &[f64]| {
        v.iter()
            .filter(|p| **p >= threshold_pa && **p > 0.0)
            .count()
    };
    let target = frame_of(frame).map_or(0, loaded);
    let u = unknown(Param::LogStiffness);
    let (mut lo, mut hi) = (u.lower, u.upper);
    for _ in 0..CONTACT_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let maps = forward.maps(&model_at(base, &[Param::LogStiffness], &[mid]), &[frame])?;
        let simulated = maps.frame(frame).map_or(0, loaded);
        if simulated > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Points of the scan of `ln k` that [`calibrate`] starts from: a decade either side of the
/// contact-area estimate (within the box), a factor 1.47 apart.
pub const SCAN_POINTS: usize = 13;

/// Half-width of that scan in `ln k` (a decade).
pub const SCAN_HALF_WIDTH_LN_K: f64 = std::f64::consts::LN_10;

/// Scan points [`calibrate`] fits from: the best ones.
pub const SCAN_STARTS: usize = 2;

/// The `count` start values of `ln k` among `candidates` with the smallest sums of squared
/// residuals on the fitted frames, all else as in `base`, best first: one simulation each.
/// The stiffness objective has local minima (on the example trial at 9.2e6 and 9.9e6 Pa/m),
/// so a single start, however well chosen, can end in the worse one.
fn best_starts(
    forward: &Forward<'_>,
    objective: &Objective,
    base: &ModelConfig,
    candidates: &[f64],
    count: usize,
) -> Result<Vec<f64>, DiagnoseError> {
    let measured = forward.prepared().measured();
    let mut scored = Vec::with_capacity(candidates.len());
    let mut r = Vec::new();
    for &ln_k in candidates {
        let maps = forward.maps(
            &model_at(base, &[Param::LogStiffness], &[ln_k]),
            &objective.fit_frames,
        )?;
        r.clear();
        objective.residuals_kpa(measured, &maps, &objective.fit_frames, &mut r);
        let sse: f64 = r.iter().map(|v| v * v).sum();
        scored.push((sse, ln_k));
    }
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(scored.into_iter().take(count).map(|(_, k)| k).collect())
}

/// Calibrates `model`'s stiffness and the parameters of `effects` to a prepared trial.
///
/// The stiffness starts from the best of a scan of `ln k` ([`SCAN_POINTS`] points a decade
/// either side of the contact-area estimate [`stiffness_from_contact`], and that estimate),
/// joined by `model`'s own stiffness when `options.stiffness_start` is
/// [`StiffnessStart::Model`]; the fit runs from the [`SCAN_STARTS`] best and keeps the better.
/// So a model start near the optimum is kept and a far one cannot leave the fit crawling or in
/// a worse local minimum. The sensor noise is estimated at the contact-area estimate either
/// way, so a far start cannot distort it.
/// [`Calibration::converged`] says whether the fit converged.
///
/// # Errors
/// [`DiagnoseError::Data`] for a stance too short to split; the pipeline's errors.
pub fn calibrate(
    prepared: &PreparedTrial,
    model: &ModelConfig,
    effects: &[Effect],
    options: &CalibrateOptions,
) -> Result<Calibration, DiagnoseError> {
    let prepared = fit_sole(prepared, options)?;
    let prepared = prepared.as_ref();
    let forward = Forward::new(prepared);
    let objective = Objective::new(prepared)?;
    let from_data = stiffness_from_contact(&forward, &objective, model)?;
    let data_model = model_at(model, &[Param::LogStiffness], &[from_data]);
    let objective = objective.with_estimated_noise(&forward, &data_model)?;
    let u = unknown(Param::LogStiffness);
    let lo = (from_data - SCAN_HALF_WIDTH_LN_K).max(u.lower);
    let hi = (from_data + SCAN_HALF_WIDTH_LN_K).min(u.upper);
    let mut candidates: Vec<f64> = (0..SCAN_POINTS)
        .map(|i| lo + (hi - lo) * i as f64 / (SCAN_POINTS - 1) as f64)
        .collect();
    candidates.push(from_data);
    if options.stiffness_start == StiffnessStart::Model {
        candidates.push(
            Param::LogStiffness
                .get(model)
                .unwrap_or(libm::log(stancelab_pipeline::DEFAULT_STIFFNESS_PA_PER_M))
                .clamp(u.lower, u.upper),
        );
    }
    let start_k = best_starts(&forward, &objective, model, &candidates, SCAN_STARTS)?;
    let starts: Vec<Vec<f64>> = start_k
        .iter()
        .flat_map(|ln_k| {
            let m = model_at(model, &[Param::LogStiffness], &[*ln_k]);
            starts_for(&m, effects, objective.max_measured_pa)
        })
        .collect();
    let mut calibration = fit(&forward, &objective, model, effects, &starts, &options.lm)?;
    // Every simulation of the calibration: the contact-area bisection, the noise estimate and
    // the scan as well as the fit's.
    calibration.simulations = forward.simulations();
    Ok(calibration)
}
