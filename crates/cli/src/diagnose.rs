//! `stancelab diagnose`: the discrepancy workflow of issue 5 on one measured trial: calibrate,
//! locate significant disagreement, name the missing effect, refit, and show the gap shrink
//! (`stancelab_diagnose::diagnose`), with seed 000's error tables before and after.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;
use stancelab_diagnose::{diagnose, DiagnoseOptions};
use stancelab_pipeline::{prepare, PrepareOptions};

use crate::calibrate::start_model;
use crate::import::{load, NpyArgs};

/// Arguments of `stancelab diagnose`.
#[derive(Args, Debug)]
pub struct DiagnoseArgs {
    /// The measured trial (.stlb bundle, or any file `stancelab import` reads).
    pub trial: PathBuf,
    /// Which detected stance (0-based); default: the first complete one.
    #[arg(long)]
    pub stance: Option<usize>,
    /// Start model as JSON (a `ModelConfig`); default: the linear law, k = 2e7 Pa/m, c = 0.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Smallest relative drop of the held-out RMSE that names an effect.
    #[arg(long, default_value_t = 0.05)]
    pub min_gain: f64,
    /// Most effects named.
    #[arg(long, default_value_t = 3)]
    pub max_steps: usize,
    /// Print JSON (the only output format).
    #[arg(long)]
    pub json: bool,
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &DiagnoseArgs) -> Result<serde_json::Value> {
    let (trial, _) = load(&args.trial, &NpyArgs::default())?;
    let name = args.trial.display().to_string();
    let prepared = prepare(
        &trial,
        &PrepareOptions {
            stance: args.stance,
            ..PrepareOptions::default()
        },
    )
    .with_context(|| format!("{name}: preparing the trial"))?;
    let model = start_model(args.model.as_ref())?;
    let options = DiagnoseOptions {
        min_relative_gain: args.min_gain,
        max_steps: args.max_steps,
        ..DiagnoseOptions::default()
    };
    let started = std::time::Instant::now();
    let d = diagnose(&prepared, &model, &options).with_context(|| format!("{name}: diagnosing"))?;
    let seconds = started.elapsed().as_secs_f64();
    let table = |m| -> Result<serde_json::Value> {
        let sim = prepared
            .simulate(m)
            .with_context(|| format!("{name}: simulating"))?;
        Ok(serde_json::to_value(
            prepared
                .compare(&sim)
                .with_context(|| format!("{name}: comparing"))?,
        )?)
    };
    Ok(json!({
        "trial": name,
        "steps": d.steps,
        "final_model": d.final_model,
        "no_missing_effect": d.no_missing_effect,
        "error_unit": d.error_unit,
        "base": d.base,
        "final_calibration": d.final_calibration,
        "stop": d.stop,
        "comparison_before": table(&d.base.model)?,
        "comparison_after": table(&d.final_model)?,
        "simulations": d.simulations,
        "seconds": seconds,
    }))
}
