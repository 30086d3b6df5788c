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

/// Settings of a calibration (default: [`LmOptions::default`], the prepared sole).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CalibrateOptions {
    /// The optimiser's.
    pub lm: LmOptions,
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
    /// Contact simulations run.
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
        .unwrap_or(stancelab_pipeline::DEFAULT_STIFFNESS_PA_PER_M.ln())]];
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

/// Calibrates `model`'s stiffness and the parameters of `effects` to a prepared trial.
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
    let objective = Objective::new(prepared)?.with_estimated_noise(&forward, model)?;
    let starts = starts_for(model, effects, objective.max_measured_pa);
    fit(&forward, &objective, model, effects, &starts, &options.lm)
}

