//! `stancelab export`: simulate a measured trial and write the results document (format
//! `stancelab-results`, version 1: `crates/results/RESULTS.md`) for viewers such as the Python
//! companion in `companion/`.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::json;
use stancelab_ankle::{default_stance, AnkleConfig, AnkleModel, ParametricAnkle};
use stancelab_pipeline::{ModelConfig, PreparedTrial};
use stancelab_results::{ankle_section, document_from_pipeline, AnkleSection, DEFAULT_MAX_FRAMES};

use crate::calibrate::start_model;
use crate::compare::{load_and_prepare, ModelArgs};
use crate::io::write_bytes;

/// Arguments of `stancelab export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The measured trial (.stlb bundle, or any file `stancelab import` reads).
    pub trial: PathBuf,
    /// Where to write the results JSON.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
    /// The whole model as JSON instead of the law options (a `ModelConfig`, e.g. a
    /// diagnosis's `final_model`: its personal relief goes into the document's model and
    /// sole).
    #[arg(long = "model", value_name = "MODEL.json")]
    pub model_json: Option<PathBuf>,
    /// Which detected stance to simulate (0-based); default: the first complete one.
    #[arg(long)]
    pub stance: Option<usize>,
    /// Which foot, overriding what the trial declares and what its footprint reads; default:
    /// the trial's, else the footprint's.
    #[arg(long, value_enum)]
    pub side: Option<crate::compare::SideArg>,
    /// Keep at most this many simulation frames, evenly spread over the stance (2 to
    /// 100000: the first and last frames are always kept).
    #[arg(long, default_value_t = DEFAULT_MAX_FRAMES as u32, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub max_frames: u32,
    /// Add the ankle view: seed 002's parametric talus under its default stance (EDEM, 65
    /// points spread over this stance), placed between the sole's malleoli.
    #[arg(long)]
    pub ankle: bool,
}

/// Time points of seed 002's default stance (Table 1 interpolated).
const ANKLE_POINTS: usize = 65;

/// The ankle section: the default parametric ankle's EDEM stance, its stance percentages
/// mapped onto the trial's stance, the ankle axis origin at the midpoint of the sole's
/// malleoli (a placement for viewing; the ankle model is not driven by the trial).
fn ankle(prepared: &PreparedTrial) -> Result<AnkleSection> {
    let geometry = ParametricAnkle::default().build()?;
    let talus = geometry.talus.clone();
    let stance = default_stance(ANKLE_POINTS);
    let solution = AnkleModel::new(geometry)?.simulate(&stance, &AnkleConfig::default())?;
    let (t0, t1) = (prepared.stance().start_s, prepared.stance().end_s);
    let times_s: Vec<f64> = stance
        .iter()
        .map(|p| t0 + 0.01 * p.stance_percent * (t1 - t0))
        .collect();
    let lm = &prepared.sole().landmarks;
    let origin = 0.5 * (lm.medial_malleolus + lm.lateral_malleolus);
    Ok(ankle_section(
        &talus,
        prepared.sole().side,
        origin,
        &times_s,
        &solution.pressures_pa,
    )?)
}

/// The model of `--model`, or of the law options; both at once is an error.
fn export_model(args: &ExportArgs) -> Result<ModelConfig> {
    let from_options = args.model.config()?;
    match &args.model_json {
        None => Ok(from_options),
        Some(_) if from_options != ModelConfig::default() => {
            bail!("give either --model or law options (--law, --stiffness, ...), not both")
        }
        Some(path) => start_model(Some(path)),
    }
}

/// Runs the subcommand: writes the document and returns a summary of it.
pub fn run(args: &ExportArgs) -> Result<serde_json::Value> {
    let model = export_model(args)?;
    let (trial, prepared) = load_and_prepare(
        &args.trial,
        &stancelab_pipeline::PrepareOptions {
            stance: args.stance,
            side: args.side.map(crate::compare::SideArg::side),
            ..Default::default()
        },
    )?;
    let simulation = prepared
        .simulate(&model)
        .with_context(|| args.trial.display().to_string())?;
    let file = args.trial.display().to_string();
    let subject = trial.subject.as_ref().map_or_else(
        || {
            args.trial
                .file_stem()
                .map_or_else(|| file.clone(), |s| s.to_string_lossy().into_owned())
        },
        |s| s.id.clone(),
    );
    let document = document_from_pipeline(
        &file,
        &subject,
        &prepared,
        &simulation,
        &model,
        args.max_frames as usize,
    )
    .with_context(|| format!("{file}: building the results document"))?;
    let mut document = document;
    if args.ankle {
        document.ankle = Some(ankle(&prepared).context("the ankle view")?);
    }
    let bytes = serde_json::to_vec(&document)?;
    write_bytes(&args.out, &bytes)?;
    Ok(json!({
        "out": args.out.display().to_string(),
        "format": document.format,
        "version": document.version,
        "model": document.model.name,
        "simulation_frames": document.simulation.times_s.len(),
        "map_frames": document.maps.times_s.len(),
        "triangles": document.sole.triangle_segment.len(),
        "ankle": document.ankle.is_some(),
        "relief": model.relief.is_some(),
        "bytes": bytes.len(),
    }))
}
