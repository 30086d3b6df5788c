//! `stancelab diagnose`: the discrepancy workflow on one measured trial: calibrate,
//! locate significant disagreement, name the missing effect, refit, and show the gap shrink
//! (`stancelab_diagnose::diagnose`), with seed 000's error tables before and after.

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;
use stancelab_diagnose::{diagnose, DiagnoseOptions, NamingRule, SoleShape};

use crate::calibrate::{with_flag_hint, FitArgs};

/// Arguments of `stancelab diagnose`.
#[derive(Args, Debug)]
pub struct DiagnoseArgs {
    /// Trial, stance and start model.
    #[command(flatten)]
    pub fit: FitArgs,
    /// Smallest relative drop of the held-out RMSE that names an effect (`--naming
    /// relative-gain`).
    #[arg(long, default_value_t = 0.05, value_parser = crate::finite_f64)]
    pub min_gain: f64,
    /// Naming rule: `relative-gain` (the held-out RMSE falls by `--min-gain`) or `resampled`
    /// (a sign-flip test over the held-out blocks, a gain large against the residual left over
    /// the noise floor estimated from the data, and an `unexplained` result when nothing in
    /// the catalogue explains what is left). Default: the library's.
    #[arg(long, value_enum)]
    pub naming: Option<Naming>,
    /// The sole effects are looked for on: `personalised` (a personal plantar relief fitted
    /// with k first: the foot's own arch, metatarsal heads and toe pads) or `generic` (the
    /// parametric sole of the subject's size as it is). Default: the library's.
    #[arg(long, value_enum)]
    pub sole: Option<Sole>,
    /// Most effects named.
    #[arg(long, default_value_t = 3)]
    pub max_steps: usize,
    /// Print JSON (the only output format).
    #[arg(long)]
    pub json: bool,
}

/// The `--naming` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Naming {
    /// [`NamingRule::RelativeGain`].
    RelativeGain,
    /// [`NamingRule::Resampled`].
    Resampled,
}

/// The `--sole` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sole {
    /// [`SoleShape::Generic`].
    Generic,
    /// [`SoleShape::Personalised`].
    Personalised,
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &DiagnoseArgs) -> Result<serde_json::Value> {
    let (name, prepared, model) = args.fit.load()?;
    let options = DiagnoseOptions {
        min_relative_gain: args.min_gain,
        max_steps: args.max_steps,
        naming: match args.naming {
            Some(Naming::RelativeGain) => NamingRule::RelativeGain,
            Some(Naming::Resampled) => NamingRule::Resampled,
            None => DiagnoseOptions::default().naming,
        },
        sole: match args.sole {
            Some(Sole::Generic) => SoleShape::Generic,
            Some(Sole::Personalised) => SoleShape::Personalised,
            None => DiagnoseOptions::default().sole,
        },
        ..DiagnoseOptions::default()
    };
    let started = std::time::Instant::now();
    let d = diagnose(&prepared, &model, &options)
        .map_err(with_flag_hint)
        .with_context(|| format!("{name}: diagnosing"))?;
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
