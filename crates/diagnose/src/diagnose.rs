//! The discrepancy workflow: calibrate, locate significant disagreement, try every
//! missing effect, keep the best if it beats the penalty, repeat.
//!
//! Scoring: each candidate is screened as the current model plus one effect (the stiffness and
//! the effect's parameters refitted for [`DiagnoseOptions::screen_iterations`] on the fitted
//! frames, [`crate::Objective`]); its score is the relative drop of the pressure RMSE on the
//! held-out frames (cross-validation across frame blocks). The best
//! [`DiagnoseOptions::finalists`] are refitted in full and the lowest held-out RMSE is named
//! when (a) the current residual field has a significant cluster ([`crate::cluster`]) and its
//! RMSE is above [`DiagnoseOptions::floor_factor`] times the noise floor, and (b) its held-out
//! RMSE falls by at least [`DiagnoseOptions::min_relative_gain`]. A ceiling in the data
//! (readings tied at their maximum, [`crate::signatures`]) is evidence of its own: it opens the
//! test for `sensor-saturation` alone, which is then named on a held-out gain of 1 %. The
//! Gaussian BIC on the fitted frames is reported too, but not used: neighbouring cells are
//! correlated, so its `n` overstates the evidence.

use serde::Serialize;
use stancelab_pipeline::{ModelConfig, PreparedTrial};

use crate::cache::Forward;
use crate::calibrate::{
    fit, fit_sole, fit_some, starts_for, CalibrateOptions, Calibration, Estimate,
};
use crate::cluster::{cluster_test, ClusterOptions, ClusterTest, Field};
use crate::error::DiagnoseError;
use crate::lm::LmOptions;
use crate::objective::Objective;
use crate::params::{Effect, Param};
use crate::signatures::{signatures, Signatures, CEILING_EVIDENT_READINGS};

/// Settings of [`diagnose`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiagnoseOptions {
    /// Calibration settings (optimiser, fit-loop sole refinement).
    pub calibrate: CalibrateOptions,
    /// The significance test's.
    pub cluster: ClusterOptions,
    /// Smallest relative drop of the held-out RMSE that names an effect.
    pub min_relative_gain: f64,
    /// The search stops when the held-out RMSE is within this factor of the noise floor
    /// (what is left is noise, whatever the clusters say).
    pub floor_factor: f64,
    /// Most effects added.
    pub max_steps: usize,
    /// Optimiser iterations when screening a candidate (its own parameters only); the best
    /// [`DiagnoseOptions::finalists`] are then refitted with every parameter.
    pub screen_iterations: usize,
    /// Screened candidates (over the gain threshold) refitted in full before one is named.
    pub finalists: usize,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        Self {
            calibrate: CalibrateOptions::default(),
            cluster: ClusterOptions::default(),
            min_relative_gain: 0.05,
            floor_factor: 1.25,
            max_steps: 3,
            screen_iterations: 3,
            finalists: 2,
        }
    }
}

/// One candidate's refit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Candidate {
    /// The effect's stable name.
    pub effect: Effect,
    /// Its fitted parameters (with the stiffness), reported units.
    pub parameters: std::collections::BTreeMap<String, Estimate>,
    /// Held-out RMSE with it, kPa.
    pub rmse_held_out_kpa: f64,
    /// Fitted-frame RMSE with it, kPa.
    pub rmse_fit_kpa: f64,
    /// Relative drop of the held-out RMSE.
    pub relative_gain: f64,
    /// Change of the Gaussian BIC on the fitted frames (negative favours the effect).
    pub delta_bic: f64,
}

/// The evidence behind a step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Evidence {
    /// Significant clusters of the residual before the step.
    pub clusters: ClusterTest,
    /// The RMSE noise alone would leave, kPa (noise SD x root of the share of non-zero
    /// residuals).
    pub noise_floor_kpa: f64,
    /// Residual signatures before the step.
    pub signatures: Signatures,
    /// Every candidate, best first (by the screening's held-out gain).
    pub candidates: Vec<Candidate>,
    /// The finalists refitted in full, in screening order; the lowest held-out error is named.
    pub refits: Vec<Refit>,
}

/// A finalist's full refit (every parameter of the model plus the effect).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Refit {
    /// The effect.
    pub effect: Effect,
    /// Held-out RMSE after the refit, kPa.
    pub rmse_held_out_kpa: f64,
    /// Fitted-frame RMSE after the refit, kPa.
    pub rmse_fit_kpa: f64,
}

/// One named effect.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Step {
    /// The effect.
    pub effect: Effect,
    /// Its fitted parameters and their standard errors.
    pub parameters: std::collections::BTreeMap<String, Estimate>,
    /// Held-out RMSE before, kPa.
    pub error_before: f64,
    /// Held-out RMSE after, kPa.
    pub error_after: f64,
    /// Why.
    pub evidence: Evidence,
}

/// The workflow's result. Errors are pressure RMSE on the held-out frames, kPa.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnosis {
    /// The unit and meaning of every error.
    pub error_unit: &'static str,
    /// The calibrated base model.
    pub base: Calibration,
    /// Effects named, in order.
    pub steps: Vec<Step>,
    /// The last step's test and candidates (why the workflow stopped).
    pub stop: Evidence,
    /// The final calibrated model.
    pub final_model: ModelConfig,
    /// The final calibration.
    pub final_calibration: Calibration,
    /// No effect was named.
    pub no_missing_effect: bool,
    /// Contact simulations run.
    pub simulations: usize,
}

fn bic(c: &Calibration, residuals: usize) -> f64 {
    let n = residuals.max(1) as f64;
    let rss = c.rmse_fit_kpa.powi(2) * n;
    let p = c.parameters.len() as f64;
    n * (rss / n).max(1e-300).ln() + p * n.ln()
}

fn evidence(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    options: &DiagnoseOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<(Evidence, bool, Option<Calibration>), DiagnoseError> {
    let prepared = forward.prepared();
    let measured = prepared.measured();
    let maps = forward.maps(&current.model, &objective.all_frames())?;
    let frames = objective.all_frames();
    // The test and the noise floor read the residual through the hard threshold: where both
    // maps read 0 the residual is 0, as the noise model of the test assumes.
    let values = objective.residual_field(measured, &maps, &frames);
    let clusters = cluster_test(
        &Field {
            values_kpa: &values,
            frames: &frames,
            rows: measured.rows,
            cols: measured.cols,
        },
        prepared.masks(),
        &options.cluster,
    );
    let sig = signatures(
        measured,
        &maps,
        &frames,
        &objective.cells,
        prepared.frame(),
        prepared.masks(),
    );
    // Noise floor: the RMSE that noise of the estimated SD leaves on the cells where the
    // residual is not zero (elsewhere both maps read 0).
    let nonzero = values.iter().filter(|v| **v != 0.0).count() as f64 / values.len().max(1) as f64;
    let noise_floor_kpa = clusters.sigma_kpa * nonzero.sqrt();
    let misfit = !clusters.significant.is_empty()
        && current.rmse_held_out_kpa > options.floor_factor * noise_floor_kpa;
    // A ceiling in the data is evidence of its own: readings tied at the maximum (see
    // `signatures`), whatever the size of the misfit it leaves.
    let ceiling = clipping_evident(&sig, current);
    let significant = misfit || ceiling;
    let n_fit = objective.fit_frames.len() * objective.cells.len();
    let bic_before = bic(current, n_fit);
    let mut candidates = Vec::new();
    let mut best: Option<Calibration> = None;
    if significant {
        let todo: Vec<Effect> = Effect::ALL
            .into_iter()
            .filter(|e| !current.effects.contains(e))
            .filter(|e| misfit || *e == Effect::SensorSaturation)
            .collect();
        let screen_one = |effect: Effect| -> Result<Calibration, DiagnoseError> {
            let mut effects = current.effects.clone();
            effects.push(effect);
            // Screening: the stiffness and the new effect's parameters, the rest held at the
            // current fit, a few iterations.
            let screen = LmOptions {
                max_iterations: options.screen_iterations,
                ..options.calibrate.lm
            };
            let mut params = vec![Param::LogStiffness];
            params.extend_from_slice(effect.parameters());
            let k = Param::LogStiffness.get(&current.model).unwrap_or(0.0);
            let starts: Vec<Vec<f64>> = crate::params::starts(effect, objective.max_measured_pa)
                .into_iter()
                .map(|s| std::iter::once(k).chain(s).collect())
                .collect();
            fit_some(
                forward,
                objective,
                &current.model,
                &effects,
                &params,
                &starts,
                &screen,
            )
        };
        let screened = screen_all(&todo, screen_one, &mut |done, effect| {
            progress(&Progress {
                step: current.effects.len(),
                stage: format!("trying {}", effect.name()),
                fraction_of_step: done as f64 / todo.len().max(1) as f64,
            });
        })?;
        for (effect, c) in todo.iter().copied().zip(screened) {
            if best
                .as_ref()
                .is_none_or(|b| c.rmse_held_out_kpa < b.rmse_held_out_kpa)
            {
                best = Some(c.clone());
            }
            candidates.push(Candidate {
                effect,
                relative_gain: 1.0 - c.rmse_held_out_kpa / current.rmse_held_out_kpa.max(1e-12),
                delta_bic: bic(&c, n_fit) - bic_before,
                rmse_held_out_kpa: c.rmse_held_out_kpa,
                rmse_fit_kpa: c.rmse_fit_kpa,
                parameters: c.parameters,
            });
        }
        candidates.sort_by(|a, b| b.relative_gain.total_cmp(&a.relative_gain));
    }
    Ok((
        Evidence {
            clusters,
            noise_floor_kpa,
            signatures: sig,
            candidates,
            refits: Vec::new(),
        },
        significant,
        best,
    ))
}

/// Smallest held-out gain that names `sensor-saturation` when the data show a ceiling.
const CEILING_MIN_GAIN: f64 = 0.01;

/// The measured readings tie at their maximum ([`CEILING_EVIDENT_READINGS`]) and the model
/// has no ceiling yet.
fn clipping_evident(sig: &Signatures, current: &Calibration) -> bool {
    sig.ceiling_readings >= CEILING_EVIDENT_READINGS
        && !current.effects.contains(&Effect::SensorSaturation)
}

/// `f` of every item, in order: in parallel on native targets (rayon), one after the other in
/// wasm (same results).
fn par_map<T, R, F>(items: &[T], f: F) -> Result<Vec<R>, DiagnoseError>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> Result<R, DiagnoseError> + Sync,
{
    #[cfg(not(target_arch = "wasm32"))]
    {
        use rayon::prelude::*;
        items.par_iter().map(&f).collect()
    }
    #[cfg(target_arch = "wasm32")]
    {
        items.iter().map(f).collect()
    }
}

/// Screens every effect of `todo` with `screen`: all at once on native targets, one after the
/// other in wasm, calling `progress(done, effect)` before each (natively once, for the first).
/// Results are in `todo`'s order either way.
fn screen_all<F>(
    todo: &[Effect],
    screen: F,
    progress: &mut dyn FnMut(usize, Effect),
) -> Result<Vec<Calibration>, DiagnoseError>
where
    F: Fn(Effect) -> Result<Calibration, DiagnoseError> + Sync,
{
    #[cfg(not(target_arch = "wasm32"))]
    {
        if let Some(first) = todo.first() {
            progress(0, *first);
        }
        par_map(todo, |e| screen(*e))
    }
    #[cfg(target_arch = "wasm32")]
    {
        todo.iter()
            .enumerate()
            .map(|(done, e)| {
                progress(done, *e);
                screen(*e)
            })
            .collect()
    }
}

/// `model` with the screened candidate's parameters set (the start of its full refit).
fn best_model(model: &ModelConfig, candidate: &Candidate) -> ModelConfig {
    let mut m = model.clone();
    for p in candidate.effect.parameters() {
        let key = format!("{}.{}", candidate.effect.name(), p.name());
        if let Some(e) = candidate.parameters.get(&key) {
            let x = match p {
                crate::params::Param::LogStiffness | crate::params::Param::LogCeiling => {
                    e.value.ln()
                }
                _ => e.value,
            };
            p.set(&mut m, x);
        }
    }
    m
}

/// Runs the workflow on a prepared trial, starting from `model` (its stiffness is the start
/// value; its effects are kept and refitted).
///
/// # Errors
/// [`DiagnoseError::Data`] for a stance too short to split; the pipeline's errors.
pub fn diagnose(
    prepared: &PreparedTrial,
    model: &ModelConfig,
    options: &DiagnoseOptions,
) -> Result<Diagnosis, DiagnoseError> {
    diagnose_with_progress(prepared, model, options, &mut |_| {})
}

/// Where the workflow is, for a progress bar.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Progress {
    /// Effects named so far.
    pub step: usize,
    /// What it is doing.
    pub stage: String,
    /// Share of the current step's candidates tried, 0-1.
    pub fraction_of_step: f64,
}

/// The catalogue effects already on in `model` (damping only with `c != 0`).
fn effects_in(model: &ModelConfig) -> Vec<Effect> {
    let mut effects: Vec<Effect> = Effect::ALL
        .into_iter()
        .filter(|e| {
            e.parameters().iter().all(|p| {
                p.get(model)
                    .is_some_and(|v| *e != Effect::Damping || v != 0.0)
            })
        })
        .collect();
    effects.dedup();
    effects
}

/// The best few screened `candidates` (those gaining at least `min_gain`), refitted in full
/// afterwards; an evident `ceiling` always puts the saturation among them.
fn finalists(
    candidates: &[Candidate],
    ceiling: bool,
    options: &DiagnoseOptions,
    min_gain: impl Fn(Effect) -> f64,
) -> Vec<Candidate> {
    let mut f: Vec<Candidate> = candidates
        .iter()
        .filter(|c| c.relative_gain >= min_gain(c.effect))
        .take(options.finalists.max(1))
        .cloned()
        .collect();
    if let Some(c) = candidates.iter().find(|c| {
        ceiling && c.effect == Effect::SensorSaturation && c.relative_gain >= CEILING_MIN_GAIN
    }) {
        if !f.iter().any(|x| x.effect == c.effect) {
            f.push(c.clone());
        }
    }
    f
}

/// [`diagnose`], calling `progress` before the base fit and each candidate.
///
/// # Errors
/// As [`diagnose`].
pub fn diagnose_with_progress(
    prepared: &PreparedTrial,
    model: &ModelConfig,
    options: &DiagnoseOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Diagnosis, DiagnoseError> {
    let prepared = fit_sole(prepared, &options.calibrate)?;
    let prepared = prepared.as_ref();
    let forward = Forward::new(prepared);
    let objective = Objective::new(prepared)?.with_estimated_noise(&forward, model)?;
    let effects = effects_in(model);
    progress(&Progress {
        step: 0,
        stage: "calibrating the base model".into(),
        fraction_of_step: 0.0,
    });
    let starts = starts_for(model, &effects, objective.max_measured_pa);
    let base = fit(
        &forward,
        &objective,
        model,
        &effects,
        &starts,
        &options.calibrate.lm,
    )?;
    let mut current = base.clone();
    let mut steps = Vec::new();
    loop {
        let (ev, significant, best_fit) =
            evidence(&forward, &objective, &current, options, progress)?;
        // The best few screened candidates are refitted in full (every parameter, from the
        // screened values) and the one with the lowest held-out error is named: a few
        // screening iterations can leave a many-parameter effect short of its optimum.
        let ceiling = clipping_evident(&ev.signatures, &current);
        let min_gain = |e: Effect| {
            if ceiling && e == Effect::SensorSaturation {
                CEILING_MIN_GAIN
            } else {
                options.min_relative_gain
            }
        };
        let finalists = if significant && steps.len() < options.max_steps {
            finalists(&ev.candidates, ceiling, options, min_gain)
        } else {
            Vec::new()
        };
        let _ = best_fit;
        let refits = par_map(&finalists, |best| {
            let mut effects = current.effects.clone();
            effects.push(best.effect);
            let starts = starts_for(
                &best_model(&current.model, best),
                &effects,
                objective.max_measured_pa,
            );
            fit(
                &forward,
                &objective,
                &current.model,
                &effects,
                &starts,
                &options.calibrate.lm,
            )
        })?;
        let mut ev = ev;
        ev.refits = finalists
            .iter()
            .zip(&refits)
            .map(|(c, r)| Refit {
                effect: c.effect,
                rmse_held_out_kpa: r.rmse_held_out_kpa,
                rmse_fit_kpa: r.rmse_fit_kpa,
            })
            .collect();
        let chosen = finalists
            .iter()
            .zip(refits)
            .min_by(|a, b| a.1.rmse_held_out_kpa.total_cmp(&b.1.rmse_held_out_kpa))
            .filter(|(c, r)| {
                1.0 - r.rmse_held_out_kpa / current.rmse_held_out_kpa.max(1e-12)
                    >= min_gain(c.effect)
            });
        let Some((best, next)) = chosen else {
            return Ok(Diagnosis {
                error_unit: "pressure RMSE on held-out frames, kPa (support cells: loaded in any measured stance frame, dilated by 2)",
                no_missing_effect: steps.is_empty(),
                steps,
                stop: ev,
                final_model: current.model.clone(),
                final_calibration: current,
                base,
                simulations: forward.simulations(),
            });
        };
        let best = best.clone();
        steps.push(Step {
            effect: best.effect,
            parameters: next.parameters.clone(),
            error_before: current.rmse_held_out_kpa,
            error_after: next.rmse_held_out_kpa,
            evidence: ev,
        });
        current = next;
    }
}
