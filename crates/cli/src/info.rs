//! `stancelab info`: what a measured file holds (recordings, plates, markers, stances).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use stancelab_pipeline::TrialSummary;
use stancelab_trial::pressure::SUPPORTED_FORMATS;

use crate::import::{load, NpyArgs};

/// Arguments of `stancelab info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The file to summarise (the help lists the formats it may have).
    #[arg(help = format!("The file: {SUPPORTED_FORMATS}"))]
    pub file: PathBuf,
    #[command(flatten)]
    pub npy: NpyArgs,
    /// Print JSON (the only output format; accepted for symmetry with the other subcommands).
    #[arg(long)]
    pub json: bool,
}

/// Runs the subcommand and returns its JSON (the detailed [`TrialSummary`]).
pub fn run(args: &InfoArgs) -> Result<serde_json::Value> {
    let (trial, kind) = load(&args.file, &args.npy)?;
    let summary = TrialSummary::detailed(&trial, &args.file.display().to_string(), kind)?;
    Ok(serde_json::to_value(summary)?)
}
