//! `stancelab compare`: simulate a measured trial with a contact model and compare the
//! simulated with the measured pressure maps (seed 000_fd93c816cbd773c1.txt, sections 2.3-2.4),
//! through `stancelab-pipeline`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;
use stancelab_pipeline::{
    prepare, prepare_window, ComparisonDocument, Drive, ModelConfig, PrepareOptions, PreparedTrial,
    TrialIdentity,
};
use stancelab_trial::Trial;

use crate::bundle_window;
use crate::import::{load, NpyArgs};
use crate::law_args::{LawArgs, LawName};

/// The model options shared by `compare`, `study` and `export`.
#[derive(Args, Clone, Debug)]
pub struct ModelArgs {
    #[command(flatten)]
    pub law: LawArgs,
    /// Use seed 003's regional moduli with seed 002 eq. 2 and the sole's tissue thickness
    /// (replaces --stiffness for --law dem).
    #[arg(long)]
    pub regional_stiffness: bool,
}

impl ModelArgs {
    /// The pipeline's model.
    pub fn config(&self) -> Result<ModelConfig> {
        if self.regional_stiffness && self.law.law != LawName::Dem {
            bail!("--regional-stiffness applies to --law dem only");
        }
        Ok(ModelConfig {
            law: self.law.normal_law()?,
            friction: self.law.friction_law()?,
            regional_stiffness: self.regional_stiffness,
            ..ModelConfig::default()
        })
    }
}

/// Arguments of `stancelab compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The measured trial (.stlb bundle, or any file `stancelab import` reads).
    pub trial: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Which footprint to compare (0-based, as `stancelab info` lists `footprints`: one per
    /// stance of each foot on the plate); default: the first complete one.
    #[arg(long)]
    pub stance: Option<usize>,
    /// Which foot, overriding what the trial declares and what its footprint reads (a note
    /// says whether the footprint's cues agree); default: the trial's, else the footprint's.
    #[arg(long, value_enum)]
    pub side: Option<SideArg>,
    /// Where the loads come from; default: the force plate when it covers the stance over the
    /// grid, else the pressure maps.
    #[arg(long, value_enum)]
    pub drive: Option<DriveArg>,
    /// Print JSON (the only output format).
    #[arg(long)]
    pub json: bool,
}

/// `--drive`: the source of the loads.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveArg {
    /// The trial's first force plate (vertical force and centre of pressure).
    ForcePlate,
    /// The maps' total load and load centroid.
    Pressure,
}

impl DriveArg {
    /// The pipeline's drive.
    pub fn drive(self) -> Drive {
        match self {
            Self::ForcePlate => Drive::ForcePlate,
            Self::Pressure => Drive::Pressure,
        }
    }
}

/// `--side`: which foot, when the trial does not say or says it wrong.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SideArg {
    /// The left foot.
    Left,
    /// The right foot.
    Right,
}

impl SideArg {
    /// The geometry's side.
    pub fn side(self) -> stancelab_core::geometry::Side {
        match self {
            Self::Left => stancelab_core::geometry::Side::Left,
            Self::Right => stancelab_core::geometry::Side::Right,
        }
    }
}

/// Reads and prepares one trial file, with the file name on every error.
pub fn prepare_file(file: &Path, options: &PrepareOptions) -> Result<PreparedTrial> {
    Ok(load_and_prepare(file, options)?.1)
}

/// Reads one trial file for the footprint `options.stance` picks and prepares it: of a long
/// bundle only that footprint's frames are read (`bundle_window`), any other file whole.
pub fn load_and_prepare(file: &Path, options: &PrepareOptions) -> Result<(Trial, PreparedTrial)> {
    let context = || format!("{}: preparing the trial", file.display());
    if let Some((trial, window)) =
        bundle_window::read_footprint(file, options.stance, bundle_window::READ_WHOLE_BELOW_BYTES)?
    {
        let prepared = prepare_window(&trial, options, &window).with_context(context)?;
        return Ok((trial, prepared));
    }
    let (trial, _) = load(file, &NpyArgs::default())?;
    let prepared = prepare(&trial, options).with_context(context)?;
    Ok((trial, prepared))
}

/// The comparison document of one trial.
pub fn compare_trial(
    trial: &Trial,
    file: &Path,
    model_args: &ModelArgs,
    options: &PrepareOptions,
) -> Result<ComparisonDocument> {
    let model = model_args.config()?;
    let prepared = prepare(trial, options).with_context(|| format!("{}", file.display()))?;
    compare_prepared(trial, &prepared, file, &model)
}

/// The comparison document of a prepared trial under `model`.
fn compare_prepared(
    trial: &Trial,
    prepared: &PreparedTrial,
    file: &Path,
    model: &ModelConfig,
) -> Result<ComparisonDocument> {
    let name = file.display().to_string();
    let simulation = prepared.simulate(model).with_context(|| name.clone())?;
    let comparison = prepared
        .compare(&simulation)
        .with_context(|| name.clone())?;
    Ok(ComparisonDocument::new(
        TrialIdentity::of(&name, trial),
        model,
        prepared,
        comparison,
    ))
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &CompareArgs) -> Result<serde_json::Value> {
    let options = PrepareOptions {
        stance: args.stance,
        drive: args.drive.map(DriveArg::drive),
        side: args.side.map(SideArg::side),
        ..PrepareOptions::default()
    };
    let (trial, prepared) = load_and_prepare(&args.trial, &options)?;
    let model = args.model.config()?;
    let out = compare_prepared(&trial, &prepared, &args.trial, &model)?;
    Ok(serde_json::to_value(out)?)
}
