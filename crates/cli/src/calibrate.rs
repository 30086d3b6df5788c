//! `stancelab calibrate`: fit a measured trial's contact stiffness (and the parameters of any
//! catalogue effects named) by bounded Levenberg-Marquardt on the pressure-map error
//! (seed 000_fd93c816cbd773c1.txt section 2.2; objective in `stancelab_diagnose::objective`).

use std::path::PathBuf;

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use serde_json::json;
use stancelab_diagnose::{
    calibrate, lm::LmOptions, CalibrateOptions, DiagnoseError, Effect, StiffnessStart,
};
use stancelab_pipeline::{ModelConfig, PipelineError, PrepareOptions, PreparedTrial};

use crate::compare::prepare_file;
use crate::io;

/// The trial and start model of `stancelab calibrate` and `stancelab diagnose`.
#[derive(Args, Debug)]
pub struct FitArgs {
    /// The measured trial (.stlb bundle, or any file `stancelab import` reads).
    pub trial: PathBuf,
    /// Which footprint (0-based, as `stancelab info` lists `footprints`: one per stance of each
    /// foot on the plate); default: the first complete one.
    #[arg(long)]
    pub stance: Option<usize>,
    /// Which foot, overriding what the trial declares and what its footprint reads; default:
    /// the trial's, else the footprint's.
    #[arg(long, value_enum)]
    pub side: Option<crate::compare::SideArg>,
    /// Start model as JSON (a `ModelConfig`, e.g. a diagnosis's `final_model`); default: the
    /// linear law with k = 2e7 Pa/m, c = 0.
    #[arg(long)]
    pub model: Option<PathBuf>,
}

impl FitArgs {
    /// The trial's name, the prepared trial and the start model.
    pub fn load(&self) -> Result<(String, PreparedTrial, ModelConfig)> {
        let prepared = prepare_file(
            &self.trial,
            &PrepareOptions {
                stance: self.stance,
                side: self.side.map(crate::compare::SideArg::side),
                ..PrepareOptions::default()
            },
        )?;
        let model = start_model(self.model.as_ref())?;
        Ok((self.trial.display().to_string(), prepared, model))
    }
}

/// Arguments of `stancelab calibrate`.
#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// Trial, stance and start model.
    #[command(flatten)]
    pub fit: FitArgs,
    /// Effects to fit with the stiffness, comma-separated stable names (damping,
    /// nonlinear-stiffness, regional-stiffness, thickness-stiffness, geometry-offset,
    /// toe-flexion, sensor-blur, sensor-saturation).
    #[arg(long, value_delimiter = ',')]
    pub effects: Vec<String>,
    /// Sole refinement of the fit loop (1 = seed 000's element counts; lower is faster but
    /// biases the fit); default: the trial's sole.
    #[arg(long, value_parser = crate::finite_f64)]
    pub refinement: Option<f64>,
    /// Where the stiffness starts: `data` (the best of a scan of k about the k at which the
    /// simulated contact area of the most loaded frame matches the measured one) or `model`
    /// (that scan with the --model's k among its points, so a good model k is kept and a far
    /// one cannot trap the fit); default: `model` with --model, else `data`.
    #[arg(long, value_parser = ["data", "model"])]
    pub start: Option<String>,
    /// Most Jacobian evaluations of the optimiser; a fit that needs more is reported with
    /// "converged": false and exit status 3.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub max_iterations: u32,
    /// Print JSON (the only output format).
    #[arg(long)]
    pub json: bool,
}

/// The start model of `--model`, or the default.
pub fn start_model(path: Option<&PathBuf>) -> Result<ModelConfig> {
    match path {
        Some(p) => {
            let bytes = io::read_bytes(p)?;
            serde_json::from_slice(&bytes).with_context(|| {
                format!(
                    "{}: not a model JSON (see ModelConfig in the README)",
                    p.display()
                )
            })
        }
        None => Ok(ModelConfig::default()),
    }
}

/// A calibration or diagnosis error with the command-line flag that changes the setting it
/// names (the library's errors name the setting, not the flag).
pub fn with_flag_hint(e: DiagnoseError) -> anyhow::Error {
    let hint = match &e {
        DiagnoseError::StanceTooShort { .. } => Some("pick the stance with --stance INDEX"),
        DiagnoseError::Pipeline(PipelineError::NonlinearNeedsLinearLaw) => {
            Some("give --model a model whose law has \"kind\": \"linear\"")
        }
        _ => None,
    };
    match hint {
        Some(h) => anyhow!("{e}; {h}"),
        None => e.into(),
    }
}

/// The effects of `--effects`.
pub fn parse_effects(names: &[String]) -> Result<Vec<Effect>> {
    let mut out = Vec::new();
    for name in names.iter().map(|n| n.trim()).filter(|n| !n.is_empty()) {
        let Some(e) = Effect::from_name(name) else {
            let known: Vec<_> = Effect::ALL.iter().map(|e| e.name()).collect();
            bail!("unknown effect `{name}`; known: {}", known.join(", "));
        };
        if !out.contains(&e) {
            out.push(e);
        }
    }
    Ok(out)
}

/// Why the calibration in `result` (from [`run`]) did not converge, when it did not.
pub fn not_converged(result: &serde_json::Value) -> Option<String> {
    let calibration = result.get("calibration")?;
    if calibration.get("converged")?.as_bool()? {
        return None;
    }
    Some(calibration.get("stop")?.as_str()?.to_owned())
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &CalibrateArgs) -> Result<serde_json::Value> {
    let (name, prepared, model) = args.fit.load()?;
    let effects = parse_effects(&args.effects)?;
    let stiffness_start = match (args.start.as_deref(), &args.fit.model) {
        (Some("model"), _) | (None, Some(_)) => StiffnessStart::Model,
        _ => StiffnessStart::Data,
    };
    let options = CalibrateOptions {
        refinement: args.refinement,
        stiffness_start,
        lm: LmOptions {
            max_iterations: args.max_iterations as usize,
            ..LmOptions::default()
        },
    };
    let started = std::time::Instant::now();
    let calibration = calibrate(&prepared, &model, &effects, &options)
        .map_err(with_flag_hint)
        .with_context(|| format!("{name}: calibrating"))?;
    Ok(json!({
        "trial": name,
        "error_unit": "pressure RMSE, kPa, over the cells loaded in any measured stance frame (dilated by 2 cells)",
        "calibration": calibration,
        "seconds": started.elapsed().as_secs_f64(),
    }))
}
