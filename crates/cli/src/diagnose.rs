//! `stancelab diagnose`: the discrepancy workflow of issue 5 on one measured trial: calibrate,
//! locate significant disagreement, name the missing effect, refit, and show the gap shrink
//! (`stancelab_diagnose::diagnose`), with seed 000's error tables before and after.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;
use stancelab_diagnose::{diagnose, DiagnoseOptions};
use stancelab_pipeline::PrepareOptions;

use crate::calibrate::start_model;
use crate::compare::prepare_file;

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
    let name = args.trial.display().to_string();
    let prepared = prepare_file(
        &args.trial,
        &PrepareOptions {
            stance: args.stance,
            ..PrepareOptions::default()
        },
    )?;
    let model = start_model(args.model.as_ref())?;
    let options = DiagnoseOptions {
        min_relative_gain: args.min_gain,
        max_steps: args.max_steps,
        ..DiagnoseOptions::default()
    };
    let started = std::time::Instant::now();
    let d = diagnose(&prepared, &model, &options).with_context(|| format!("{name}: diagnosing"))?;
    let seconds = started.elapsed().as_secs_f64();
    let report = d
        .report(&prepared)
        .with_context(|| format!("{name}: comparing before and after"))?
        .report;
    let mut out = serde_json::to_value(report)?;
    if let Some(map) = out.as_object_mut() {
        map.insert("trial".to_owned(), json!(name));
        map.insert("seconds".to_owned(), json!(seconds));
    }
    Ok(out)
}
