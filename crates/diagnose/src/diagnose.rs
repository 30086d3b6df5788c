//! The discrepancy workflow: calibrate, locate significant disagreement, try every
//! missing effect, keep the best if it passes the naming rule, repeat.
//!
//! Scoring: each candidate is screened as the current model plus one effect (the stiffness and
//! the effect's parameters refitted for [`DiagnoseOptions::screen_iterations`] on the fitted
//! frames, [`crate::Objective`]); its score is the relative drop of the pressure RMSE on the
//! held-out frames (cross-validation across frame blocks). The best
//! [`DiagnoseOptions::finalists`] are refitted in full and the one with the lowest held-out
//! RMSE is named when it passes the rule ([`NamingRule`]):
//!
//! - [`NamingRule::RelativeGain`]: (a) the current residual field has a significant cluster
//!   ([`crate::cluster`]) and its RMSE is above [`DiagnoseOptions::floor_factor`] times the
//!   noise floor of the start model's residual ([`Evidence::noise_floor_kpa`]), and (b) its
//!   held-out RMSE falls by at least [`DiagnoseOptions::min_relative_gain`].
//! - [`NamingRule::Resampled`]: (a) a significant cluster and an RMSE above
//!   [`DiagnoseOptions::search_factor`] times the noise floor estimated from the measured maps
//!   alone ([`crate::noise::data_noise`]: no model in it); (b) the drop of the held-out sum of
//!   squares is significant under a paired sign-flip test over the held-out blocks
//!   ([`crate::noise::sign_flip_p`], `p <` [`DiagnoseOptions::gain_alpha`]); (c) the effect
//!   explains at least [`DiagnoseOptions::min_explained_share`] of the excess mean square over
//!   the floor, `(rmse^2 - rmse_with^2) / (rmse^2 - floor^2)`, so that an effect soaking up a
//!   small part of a large structural misfit is not named. When nothing passes and the
//!   held-out RMSE stays above [`DiagnoseOptions::floor_factor`] times the floor, the result
//!   says so ([`Unexplained`]: where, when, how far above the floor), and
//!   [`Diagnosis::no_missing_effect`] is false.
//!
//! A ceiling in the data (readings tied at their maximum, [`crate::signatures`]) is evidence of
//! its own under both rules: it opens the test for `sensor-saturation` alone, which is then
//! named on a held-out gain of 1 %. The Gaussian BIC on the fitted frames is reported too, but
//! not used: neighbouring cells are correlated, so its `n` overstates the evidence.

use serde::Serialize;
use stancelab_pipeline::{ModelConfig, PreparedTrial};

use crate::cache::Forward;
use crate::calibrate::{
    fit, fit_sole, fit_some, starts_for, CalibrateOptions, Calibration, Estimate,
};
use crate::cluster::{cluster_test, ClusterOptions, ClusterTest, Field};
use crate::error::DiagnoseError;
use crate::lm::LmOptions;
use crate::noise::{data_noise, expected_square_pa2, explained_share, sign_flip_p, DataNoise};
use crate::objective::Objective;
use crate::outline::{fit_outline, OutlineFit};
use crate::params::{Effect, Param};
use crate::shape::{fit_shape, touch_up_relief, ShapeOptions};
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
    /// Which rule names an effect.
    pub naming: NamingRule,
    /// [`NamingRule::Resampled`]: largest sign-flip p-value of a named effect's held-out gain.
    pub gain_alpha: f64,
    /// [`NamingRule::Resampled`]: smallest share of the excess mean square over the data's
    /// noise floor ([`crate::noise::explained_share`]) a named effect explains.
    pub min_explained_share: f64,
    /// [`NamingRule::Resampled`]: smallest screening gain for a full refit.
    pub screen_min_gain: f64,
    /// [`NamingRule::Resampled`]: candidates are tried when the held-out RMSE is above this
    /// factor times the data's noise floor (and the residual has a significant cluster); the
    /// result is [`Unexplained`] when nothing is named and it stays above
    /// [`DiagnoseOptions::floor_factor`] times the floor.
    pub search_factor: f64,
    /// Seed of the sign-flip test's Monte Carlo branch (more than 16 held-out blocks).
    pub seed: u64,
    /// Which sole the effects are looked for on.
    pub sole: SoleShape,
    /// The shape calibration's settings ([`SoleShape::Personalised`]).
    pub shape: ShapeOptions,
}

/// The sole the diagnosis looks for missing effects on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SoleShape {
    /// The prepared sole as it is (the parametric sole of the subject's size).
    Generic,
    /// The prepared sole, and when the catalogue explains nothing of what it leaves above
    /// the noise floor, first a personal outline fitted to the footprint ([`crate::outline`])
    /// and, if still nothing does, a personal plantar relief fitted with `k` ([`crate::shape::fit_shape`]:
    /// the foot's own arch, heads and toe pads) and the search resumed from it. The catalogue
    /// comes first because its effects have a few parameters and the relief hundreds: a relief
    /// fitted first takes up geometry offsets, thickness-following stiffness and toe flexion
    /// (on the project's own hidden-effect suite it hid all three). The outline likewise: fitted
    /// before the catalogue it took up part of a hidden geometry offset paired with regional
    /// stiffness, and neither was named.
    #[default]
    Personalised,
}

/// How the workflow decides to name an effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NamingRule {
    /// The held-out RMSE falls by [`DiagnoseOptions::min_relative_gain`] (5 %), with the noise
    /// floor from the start model's residual ([`Evidence::noise_floor_kpa`]).
    RelativeGain,
    /// The held-out gain is significant under a paired sign-flip test over the held-out blocks
    /// (`p <` [`DiagnoseOptions::gain_alpha`], [`crate::noise::sign_flip_p`]) and explains at
    /// least [`DiagnoseOptions::min_explained_share`] of the excess mean square over the noise
    /// floor estimated from the measured maps alone ([`crate::noise::data_noise`]); when nothing
    /// passes above the floor the result is [`Unexplained`].
    Resampled,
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
            naming: NamingRule::Resampled,
            gain_alpha: 0.05,
            min_explained_share: 0.5,
            screen_min_gain: 0.01,
            search_factor: 1.1,
            seed: 0x5eed_0013,
            sole: SoleShape::default(),
            shape: ShapeOptions::default(),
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
    /// Sign-flip p-value of its held-out gain over the held-out blocks.
    pub p_value: f64,
    /// Share of the excess mean square over the data's noise floor it explains.
    pub explained_share: f64,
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
    /// The noise floor estimated from the measured maps alone, kPa ([`DataNoise`]).
    pub data_noise_floor_kpa: f64,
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
    /// Relative drop of the held-out RMSE.
    pub relative_gain: f64,
    /// Sign-flip p-value of the held-out gain over the held-out blocks.
    pub p_value: f64,
    /// Share of the excess mean square over the data's noise floor it explains.
    pub explained_share: f64,
}

/// What no catalogue effect explains ([`NamingRule::Resampled`]): the held-out RMSE stays
/// above [`DiagnoseOptions::floor_factor`] times the data's noise floor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unexplained {
    /// Final held-out RMSE, kPa.
    pub rmse_held_out_kpa: f64,
    /// The data's noise floor, kPa.
    pub noise_floor_kpa: f64,
    /// RMSE over floor.
    pub ratio_to_floor: f64,
    /// Seed 000 subarea (hindfoot, midfoot, forefoot, other) whose residual mean square over
    /// the stance is furthest above the noise's own there (at each frame's SD).
    pub region: String,
    /// Its residual RMSE, kPa.
    pub region_rmse_kpa: f64,
    /// The tenth of the stance whose residual mean square is furthest above the noise's own:
    /// its start and end, % of stance.
    pub stance_percent: [f64; 2],
    /// Its first and last measured frame.
    pub frames: [usize; 2],
    /// Its residual RMSE, kPa.
    pub instant_rmse_kpa: f64,
    /// Mean residual (simulated - measured) of that region and tenth, kPa.
    pub mean_kpa: f64,
    /// The largest significant residual clusters (at most 3) of the final model.
    pub clusters: Vec<crate::cluster::Cluster>,
    /// One line for a reader.
    pub summary: String,
}

/// An effect named on the parametric sole and not named again on the personal one: the personal
/// relief is fitted without the effects named before it, and the search starts again from it,
/// so each of them has to pass the naming rule again against the foot's own shape; the misfit
/// it had taken up on the parametric sole was the sole's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Withdrawal {
    /// The effect.
    pub effect: Effect,
    /// Its parameters when it was named on the parametric sole.
    pub parameters_when_named: std::collections::BTreeMap<String, Estimate>,
    /// Held-out RMSE before and after it when it was named, kPa.
    pub error_before: f64,
    /// As above, after.
    pub error_after: f64,
    /// Its screening on the personal sole at the search's last step (gain, sign-flip p and
    /// explained share against the final model), when it was screened there.
    pub on_personal_sole: Option<Candidate>,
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
    /// The calibrated base model (on the prepared sole: `k` only).
    pub base: Calibration,
    /// The shape calibration ([`SoleShape::Personalised`]), when the parametric sole left a
    /// misfit above the floor that no effect explained: `k` and the personal relief fitted
    /// together on the model of that moment without the effects named before it (they are
    /// named again only if they pass again on it, else [`Diagnosis::withdrawn`]). The search
    /// went on from it when it lowered the held-out error of the model with them; otherwise the
    /// model stayed on the parametric sole (`final_model` has no relief).
    pub personalised: Option<Calibration>,
    /// The personal outline ([`SoleShape::Personalised`]): when the parametric sole left a
    /// misfit above the floor that no effect explained, the sole's plan fitted to the measured
    /// footprint ([`crate::outline`]), before any relief; the search resumed from it when it
    /// lowered the held-out error (`kept`). `None` when it was not needed, on the generic sole,
    /// or when no band of the footprint could be measured.
    pub outline: Option<OutlineFit>,
    /// Effects named, in order.
    pub steps: Vec<Step>,
    /// Effects named on the parametric sole that the personal sole explained as well, in the
    /// order they were withdrawn ([`Withdrawal`]); they are in neither `steps` nor the model.
    pub withdrawn: Vec<Withdrawal>,
    /// The last step's test and candidates (why the workflow stopped).
    pub stop: Evidence,
    /// The final calibrated model.
    pub final_model: ModelConfig,
    /// The final calibration.
    pub final_calibration: Calibration,
    /// No effect was named (and, under [`NamingRule::Resampled`], the residual is at the data's
    /// noise floor: no [`Diagnosis::unexplained`]).
    pub no_missing_effect: bool,
    /// The rule that named the effects.
    pub naming_rule: NamingRule,
    /// The noise estimated from the measured maps alone.
    pub data_noise: DataNoise,
    /// What is left unexplained ([`NamingRule::Resampled`] only), when the final held-out RMSE
    /// stays above [`DiagnoseOptions::floor_factor`] times the data's noise floor.
    pub unexplained: Option<Unexplained>,
    /// Contact simulations run.
    pub simulations: usize,
}

fn bic(c: &Calibration, residuals: usize) -> f64 {
    let n = residuals.max(1) as f64;
    let rss = c.rmse_fit_kpa.powi(2) * n;
    let p = c.parameters.len() as f64;
    n * libm::log((rss / n).max(1e-300)) + p * libm::log(n)
}

fn evidence(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    options: &DiagnoseOptions,
    data_floor_kpa: f64,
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
    let gate = match options.naming {
        NamingRule::RelativeGain => options.floor_factor * noise_floor_kpa,
        NamingRule::Resampled => options.search_factor * data_floor_kpa,
    };
    let misfit = !clusters.significant.is_empty() && current.rmse_held_out_kpa > gate;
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
        let screen_one = |forward: &Forward<'_>,
                          effect: Effect|
         -> Result<Calibration, DiagnoseError> {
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
        let screened = screen_all(forward, &todo, screen_one, &mut |done, effect| {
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
                p_value: sign_flip_p(
                    &current.held_out_block_sse_kpa2,
                    &c.held_out_block_sse_kpa2,
                    options.seed,
                ),
                explained_share: explained_share(
                    current.rmse_held_out_kpa,
                    c.rmse_held_out_kpa,
                    data_floor_kpa,
                ),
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
            data_noise_floor_kpa: data_floor_kpa,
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

/// `f` of every item, in order, each on its own [`Forward::fork`] of `forward`: in parallel on
/// native targets (rayon), one after the other in wasm. The forks are joined in the items'
/// order, so the results, the cache and the simulation count are the same either way.
fn par_map<T, R, F>(forward: &Forward<'_>, items: &[T], f: F) -> Result<Vec<R>, DiagnoseError>
where
    T: Sync,
    R: Send,
    F: Fn(&Forward<'_>, &T) -> Result<R, DiagnoseError> + Sync,
{
    let forks: Vec<Forward<'_>> = items.iter().map(|_| forward.fork()).collect();
    let one = |(fork, item): (&Forward<'_>, &T)| f(fork, item);
    #[cfg(not(target_arch = "wasm32"))]
    let results: Vec<Result<R, DiagnoseError>> = {
        use rayon::prelude::*;
        forks.par_iter().zip(items.par_iter()).map(one).collect()
    };
    #[cfg(target_arch = "wasm32")]
    let results: Vec<Result<R, DiagnoseError>> = forks.iter().zip(items).map(one).collect();
    forward.join(forks);
    results.into_iter().collect()
}

/// Screens every effect of `todo` with `screen`, each on its own fork of `forward` (see
/// [`par_map`]): all at once on native targets, one after the other in wasm, calling
/// `progress(done, effect)` before each (natively once, for the first). Results are in
/// `todo`'s order either way.
fn screen_all<F>(
    forward: &Forward<'_>,
    todo: &[Effect],
    screen: F,
    progress: &mut dyn FnMut(usize, Effect),
) -> Result<Vec<Calibration>, DiagnoseError>
where
    F: Fn(&Forward<'_>, Effect) -> Result<Calibration, DiagnoseError> + Sync,
{
    #[cfg(not(target_arch = "wasm32"))]
    {
        if let Some(first) = todo.first() {
            progress(0, *first);
        }
        par_map(forward, todo, |fork, e| screen(fork, *e))
    }
    #[cfg(target_arch = "wasm32")]
    {
        let forks: Vec<Forward<'_>> = todo.iter().map(|_| forward.fork()).collect();
        let results: Vec<Result<Calibration, DiagnoseError>> = forks
            .iter()
            .zip(todo)
            .enumerate()
            .map(|(done, (fork, e))| {
                progress(done, *e);
                screen(fork, *e)
            })
            .collect();
        forward.join(forks);
        results.into_iter().collect()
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
                    libm::log(e.value)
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

/// Whether a finalist's full refit `next` of `effect` is named over `current`.
fn accepted(
    options: &DiagnoseOptions,
    ceiling: bool,
    effect: Effect,
    refit: &Refit,
    min_gain: f64,
) -> bool {
    match options.naming {
        NamingRule::RelativeGain => refit.relative_gain >= min_gain,
        // A ceiling in the data is evidence of its own (readings tied at their maximum): the
        // saturation it opens is named on its held-out gain alone, as under the relative-gain
        // rule. Its gain sits in the few blocks around the peaks, where the sign-flip test over
        // blocks has little power.
        NamingRule::Resampled if ceiling && effect == Effect::SensorSaturation => {
            refit.relative_gain >= CEILING_MIN_GAIN
        }
        NamingRule::Resampled => {
            refit.p_value < options.gain_alpha
                && refit.relative_gain > 0.0
                && refit.explained_share >= options.min_explained_share
        }
    }
}

/// Node-by-node relief passes a finalist is judged with when a personal relief is in the model
/// (`shape::touch_up_relief`).
pub const FINALIST_RELIEF_PASSES: usize = 2;

/// Node-by-node relief passes the relief is refined by with a newly named effect in
/// (`shape::touch_up_relief`).
pub const NAMED_RELIEF_PASSES: usize = 4;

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
    let noise = data_noise(
        prepared.measured(),
        &objective.all_frames(),
        &objective.held_frames,
        &objective.cells,
        objective.threshold_pa,
    );
    let base = calibrate_base(&forward, &objective, model, options, progress)?;
    let mut shapes = Shapes::default();
    let mut current = base.clone();
    let mut steps: Vec<Step> = Vec::new();
    let mut pending: Vec<Step> = Vec::new();
    loop {
        let (mut ev, significant, _) = evidence(
            &forward,
            &objective,
            &current,
            options,
            noise.floor_kpa,
            progress,
        )?;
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
        let screen_gain = |e: Effect| match options.naming {
            NamingRule::RelativeGain => min_gain(e),
            NamingRule::Resampled => options.screen_min_gain.min(min_gain(e)),
        };
        let finalists = if significant && steps.len() < options.max_steps {
            finalists(&ev.candidates, ceiling, options, screen_gain)
        } else {
            Vec::new()
        };
        let (refits, judged) = judge(
            (&forward, &objective, options),
            &current,
            &finalists,
            shapes.relief_kept,
            noise.floor_kpa,
        )?;
        ev.refits = judged;
        let chosen = finalists
            .iter()
            .zip(refits)
            .zip(&ev.refits)
            .min_by(|a, b| {
                a.0 .1
                    .rmse_held_out_kpa
                    .total_cmp(&b.0 .1.rmse_held_out_kpa)
            })
            .filter(|((c, _), r)| accepted(options, ceiling, c.effect, r, min_gain(c.effect)))
            .map(|((c, next), _)| (c.clone(), next));
        let Some((best, next)) = chosen else {
            // Nothing in the catalogue explains what the parametric sole leaves above the floor:
            // fit the foot's own shape and look again from it if it lowers the held-out error.
            let above = current.rmse_held_out_kpa > options.floor_factor * noise.floor_kpa;
            if options.sole == SoleShape::Personalised && above {
                let shared = (&forward, &objective, options);
                let named: Vec<Effect> = steps.iter().map(|s| s.effect).collect();
                if let Some(shaped) = shapes.next(shared, &current, &named, progress)? {
                    if shapes.restarted {
                        // The relief was fitted without the effects named so far: they are
                        // named again only if they pass again on it.
                        shapes.restarted = false;
                        pending.append(&mut steps);
                    }
                    current = shaped;
                    continue;
                }
            }
            let unexplained = match options.naming {
                NamingRule::Resampled => {
                    unexplained(&forward, &objective, &current, &ev, &noise, options)?
                }
                NamingRule::RelativeGain => None,
            };
            return Ok(Diagnosis {
                error_unit: "pressure RMSE on held-out frames, kPa (support cells: loaded in any measured stance frame, dilated by 2)",
                no_missing_effect: steps.is_empty() && unexplained.is_none(),
                naming_rule: options.naming,
                data_noise: noise,
                unexplained,
                steps,
                withdrawn: withdrawals(pending, &ev),
                stop: ev,
                final_model: current.model.clone(),
                final_calibration: current,
                base,
                personalised: shapes.personalised,
                outline: shapes.outline,
                simulations: forward.simulations(),
            });
        };
        // The relief was fitted without the named effect and may have taken up more of it
        // than two passes give back: refine it further with the effect in.
        let next = touch_up_relief(
            &forward,
            &objective,
            &next,
            NAMED_RELIEF_PASSES,
            &options.calibrate.lm,
        )?;
        pending.retain(|p| p.effect != best.effect);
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

/// The finalists' full refits ([`refit_all`]) and their figures against `current` under the
/// naming rule (`floor_kpa`: the data's noise floor). With a personal relief in
/// (`relief_kept`), each is judged with the relief touched up with it in
/// ([`FINALIST_RELIEF_PASSES`] node passes, its parameters and k refitted on them): the relief
/// was fitted without it and may have taken up part of it.
fn judge(
    (forward, objective, options): (&Forward<'_>, &Objective, &DiagnoseOptions),
    current: &Calibration,
    finalists: &[Candidate],
    relief_kept: bool,
    floor_kpa: f64,
) -> Result<(Vec<Calibration>, Vec<Refit>), DiagnoseError> {
    let refits = refit_all(forward, objective, current, finalists, options)?;
    let refits = if relief_kept {
        par_map(forward, &refits, |forward, r| {
            touch_up_relief(
                forward,
                objective,
                r,
                FINALIST_RELIEF_PASSES,
                &options.calibrate.lm,
            )
        })?
    } else {
        refits
    };
    let judged = finalists
        .iter()
        .zip(&refits)
        .map(|(c, r)| Refit {
            effect: c.effect,
            rmse_held_out_kpa: r.rmse_held_out_kpa,
            rmse_fit_kpa: r.rmse_fit_kpa,
            relative_gain: 1.0 - r.rmse_held_out_kpa / current.rmse_held_out_kpa.max(1e-12),
            p_value: sign_flip_p(
                &current.held_out_block_sse_kpa2,
                &r.held_out_block_sse_kpa2,
                options.seed,
            ),
            explained_share: explained_share(
                current.rmse_held_out_kpa,
                r.rmse_held_out_kpa,
                floor_kpa,
            ),
        })
        .collect();
    Ok((refits, judged))
}

/// The effects `pending` (named on the parametric sole, not named again on the personal one)
/// as withdrawals, with their screening in the last step's evidence `ev`.
fn withdrawals(pending: Vec<Step>, ev: &Evidence) -> Vec<Withdrawal> {
    pending
        .into_iter()
        .map(|step| Withdrawal {
            effect: step.effect,
            on_personal_sole: ev
                .candidates
                .iter()
                .find(|c| c.effect == step.effect)
                .cloned(),
            parameters_when_named: step.parameters,
            error_before: step.error_before,
            error_after: step.error_after,
        })
        .collect()
}

/// The personal shapes tried when the catalogue explains nothing above the floor, each once:
/// first the outline (the plan, measured from the footprint), then the relief.
#[derive(Default)]
struct Shapes {
    outline_tried: bool,
    outline: Option<OutlineFit>,
    /// Set when a relief was fitted.
    personalised: Option<Calibration>,
    relief_kept: bool,
    /// Set when the relief kept was fitted without the effects named before it.
    restarted: bool,
}

impl Shapes {
    /// The next shape's calibration when it lowers the held-out error of `current` (the
    /// search resumes from it), `None` when no shape is left to try or none helped. A shape can
    /// fit the fitted frames' push-off and not hold between, so the held-out frames judge it
    /// as they judge an effect.
    ///
    /// The relief is fitted without the effects `named` so far (they are taken out and `k`
    /// and the rest refitted first): a relief fitted with them in keeps them whether the
    /// foot's shape explains them or not. It is kept when it lowers the held-out error of
    /// `current` (with them), and then [`Shapes::restarted`] is set.
    fn next(
        &mut self,
        (forward, objective, options): (&Forward<'_>, &Objective, &DiagnoseOptions),
        current: &Calibration,
        named: &[Effect],
        progress: &mut dyn FnMut(&Progress),
    ) -> Result<Option<Calibration>, DiagnoseError> {
        if !self.outline_tried {
            self.outline_tried = true;
            progress(&Progress {
                step: current.effects.len(),
                stage: "fitting the personal outline".into(),
                fraction_of_step: 0.25,
            });
            self.outline = fit_outline(forward, objective, current, &options.calibrate.lm)?;
            if let Some(fit) = self.outline.as_ref().filter(|o| o.kept) {
                return Ok(Some(fit.calibration.clone()));
            }
        }
        if self.personalised.is_none() {
            let bare = if named.is_empty() {
                current.clone()
            } else {
                let mut model = current.model.clone();
                for e in named {
                    e.remove(&mut model);
                }
                let effects: Vec<Effect> = current
                    .effects
                    .iter()
                    .copied()
                    .filter(|e| !named.contains(e))
                    .collect();
                let starts = starts_for(&model, &effects, objective.max_measured_pa);
                fit(
                    forward,
                    objective,
                    &model,
                    &effects,
                    &starts,
                    &options.calibrate.lm,
                )?
            };
            self.personalised = personal_sole(forward, objective, &bare, options, progress)?;
            let held = current.rmse_held_out_kpa;
            if let Some(shaped) = self
                .personalised
                .as_ref()
                .filter(|s| s.rmse_held_out_kpa < held)
            {
                self.relief_kept = true;
                self.restarted = !named.is_empty();
                return Ok(Some(shaped.clone()));
            }
        }
        Ok(None)
    }
}

/// The base calibration: `model`'s effects and k on the prepared sole.
fn calibrate_base(
    forward: &Forward<'_>,
    objective: &Objective,
    model: &ModelConfig,
    options: &DiagnoseOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Calibration, DiagnoseError> {
    progress(&Progress {
        step: 0,
        stage: "calibrating the base model".into(),
        fraction_of_step: 0.0,
    });
    let effects = effects_in(model);
    let starts = starts_for(model, &effects, objective.max_measured_pa);
    fit(
        forward,
        objective,
        model,
        &effects,
        &starts,
        &options.calibrate.lm,
    )
}

/// `current` with the personal relief fitted ([`reshape`]), or `None` when no relief fits the
/// fitted frames better.
fn personal_sole(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    options: &DiagnoseOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Option<Calibration>, DiagnoseError> {
    progress(&Progress {
        step: current.effects.len(),
        stage: "fitting the personal relief".into(),
        fraction_of_step: 0.5,
    });
    let shaped = reshape(forward, objective, current.clone(), options)
        .map_err(|e| DiagnoseError::Shape(Box::new(e)))?;
    Ok(shaped.model.relief.is_some().then_some(shaped))
}

/// `calibration` with its relief refitted ([`fit_shape`]) both from its own relief and from
/// none (its other parameters refitted on the parametric sole first: a relief fitted before an
/// effect was named may have taken up part of it), whichever fits the fitted frames best, or
/// `calibration` itself when neither fits them better.
fn reshape(
    forward: &Forward<'_>,
    objective: &Objective,
    calibration: Calibration,
    options: &DiagnoseOptions,
) -> Result<Calibration, DiagnoseError> {
    let lm = &options.calibrate.lm;
    let mut best = calibration;
    let mut tries = vec![fit_shape(forward, objective, &best, &options.shape, lm)?];
    if best.model.relief.is_some() {
        let mut flat = best.model.clone();
        flat.relief = None;
        let starts = starts_for(&flat, &best.effects, objective.max_measured_pa);
        let refit = fit(forward, objective, &flat, &best.effects, &starts, lm)?;
        tries.push(fit_shape(forward, objective, &refit, &options.shape, lm)?);
    }
    for t in tries {
        if t.rmse_fit_kpa < best.rmse_fit_kpa {
            best = t;
        }
    }
    Ok(best)
}

/// The full refit of every finalist (every parameter, from its screened values).
fn refit_all(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    finalists: &[Candidate],
    options: &DiagnoseOptions,
) -> Result<Vec<Calibration>, DiagnoseError> {
    par_map(forward, finalists, |forward, best| {
        let mut effects = current.effects.clone();
        effects.push(best.effect);
        let starts = starts_for(
            &best_model(&current.model, best),
            &effects,
            objective.max_measured_pa,
        );
        fit(
            forward,
            objective,
            &current.model,
            &effects,
            &starts,
            &options.calibrate.lm,
        )
    })
}

const SUBAREAS: [&str; 4] = ["hindfoot", "midfoot", "forefoot", "other"];

/// [`Unexplained`] of the final model `current`, or `None` when its held-out RMSE is within
/// [`DiagnoseOptions::floor_factor`] of the data's floor. Where: the residual field over every
/// stance frame, split by seed 000 subarea and by tenth of the stance; the worst of each, and
/// the mean residual of their crossing. One simulation.
fn unexplained(
    forward: &Forward<'_>,
    objective: &Objective,
    current: &Calibration,
    ev: &Evidence,
    noise: &DataNoise,
    options: &DiagnoseOptions,
) -> Result<Option<Unexplained>, DiagnoseError> {
    let floor = noise.floor_kpa.max(1e-9);
    let ratio = current.rmse_held_out_kpa / floor;
    if ratio <= options.floor_factor {
        return Ok(None);
    }
    let prepared = forward.prepared();
    let measured = prepared.measured();
    let frames = objective.all_frames();
    let maps = forward.maps(&current.model, &frames)?;
    let values = objective.residual_field(measured, &maps, &frames);
    let n = measured.rows * measured.cols;
    let slot = |i: usize| match prepared.masks().subarea.get(i).copied().flatten() {
        Some(stancelab_compare::Subarea::Hindfoot) => 0,
        Some(stancelab_compare::Subarea::Midfoot) => 1,
        Some(stancelab_compare::Subarea::Forefoot) => 2,
        _ => 3,
    };
    let tenth = |k: usize| (10 * k / frames.len().max(1)).min(9);
    // [region][tenth] sums of r^2, r, counts and the noise's own expected r^2 (the floor's
    // terms, at each frame's SD) over the support cells, kPa.
    let mut acc = [[(0.0f64, 0.0f64, 0usize, 0.0f64); 10]; 4];
    for (k, frame) in values.chunks_exact(n.max(1)).enumerate() {
        let f = frames.get(k).copied().unwrap_or(0);
        let sigma = noise.frame_sd_pa.get(f).copied().unwrap_or(0.0);
        for &i in &objective.cells {
            let r = frame.get(i).copied().unwrap_or(0.0);
            let m = measured.frames_pa.get(f * n + i).copied().unwrap_or(0.0);
            let a = &mut acc[slot(i)][tenth(k)];
            a.0 += r * r;
            a.1 += r;
            a.2 += 1;
            a.3 += expected_square_pa2(m, sigma, objective.threshold_pa) * 1e-6;
        }
    }
    let rms = |ss: f64, c: usize| (ss / c.max(1) as f64).sqrt();
    // Where: the region and the stance tenth whose mean square is furthest over the noise's own
    // there (push-off's larger noise is not a misfit).
    let sums = |cells: &mut dyn Iterator<Item = &(f64, f64, usize, f64)>| {
        cells.fold((0.0, 0, 0.0), |(s, n, e), a| (s + a.0, n + a.2, e + a.3))
    };
    let region_sums: Vec<(f64, usize, f64)> = acc.iter().map(|row| sums(&mut row.iter())).collect();
    let tenth_sums: Vec<(f64, usize, f64)> = (0..10)
        .map(|t| sums(&mut acc.iter().map(|row| &row[t])))
        .collect();
    let by_region: Vec<f64> = region_sums.iter().map(|&(ss, c, _)| rms(ss, c)).collect();
    let by_tenth: Vec<f64> = tenth_sums.iter().map(|&(ss, c, _)| rms(ss, c)).collect();
    let argmax_excess = |v: &[(f64, usize, f64)]| {
        v.iter()
            .enumerate()
            .max_by(|a, b| {
                let excess = |x: &(f64, usize, f64)| (x.0 - x.2) / x.1.max(1) as f64;
                excess(a.1).total_cmp(&excess(b.1))
            })
            .map_or(0, |(i, _)| i)
    };
    let (region, t) = (argmax_excess(&region_sums), argmax_excess(&tenth_sums));
    let cross = acc[region][t];
    let in_tenth: Vec<usize> = (0..frames.len()).filter(|&k| tenth(k) == t).collect();
    let first = in_tenth
        .first()
        .and_then(|&k| frames.get(k))
        .copied()
        .unwrap_or(0);
    let last = in_tenth
        .last()
        .and_then(|&k| frames.get(k))
        .copied()
        .unwrap_or(first);
    let mean = cross.1 / cross.2.max(1) as f64;
    let summary = format!(
        "held-out RMSE {:.2} kPa is {:.1}x the noise floor {:.2} kPa and no catalogue effect explains it; \
         furthest above the noise in the {} ({:.1} kPa RMSE) and at {}-{} % of stance ({:.1} kPa), where the \
         simulation is {} the measurement by {:.1} kPa on average",
        current.rmse_held_out_kpa,
        ratio,
        noise.floor_kpa,
        SUBAREAS[region],
        by_region[region],
        10 * t,
        10 * (t + 1),
        by_tenth[t],
        if mean >= 0.0 { "above" } else { "below" },
        mean.abs()
    );
    Ok(Some(Unexplained {
        rmse_held_out_kpa: current.rmse_held_out_kpa,
        noise_floor_kpa: noise.floor_kpa,
        ratio_to_floor: ratio,
        region: SUBAREAS[region].into(),
        region_rmse_kpa: by_region[region],
        stance_percent: [10.0 * t as f64, 10.0 * (t + 1) as f64],
        frames: [first, last],
        instant_rmse_kpa: by_tenth[t],
        mean_kpa: mean,
        clusters: ev.clusters.significant.iter().take(3).cloned().collect(),
        summary,
    }))
}
