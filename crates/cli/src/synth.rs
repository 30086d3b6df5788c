//! `stancelab synth`: a synthetic measured trial (bundle) and, apart, its truth (JSON); or a
//! whole cohort.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use serde::Serialize;
use stancelab_synth::{
    generate_cohort, lengthen_recording, synthesize_hidden, truth_json, two_step_walkway,
    CohortOptions, HiddenEffects, TruthModel,
};
use stancelab_trial::write_bundle;

use crate::io;

/// Arguments of `stancelab synth`.
#[derive(Args, Debug)]
pub struct SynthArgs {
    /// Truth model JSON (a `TruthModel`, e.g. the `model` of a truth file); default: the mean
    /// healthy subject.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Effects hidden in the truth simulation beyond the model (a `HiddenEffects` JSON, e.g. the
    /// `hidden` of a truth file: thickness_exponent, geometry_offset, extra_mtp_rad, relief).
    /// The trial does not show them; the truth records them.
    #[arg(long)]
    pub hidden: Option<PathBuf>,
    /// Noise seed (for --cohort: the cohort seed).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The measured trial to write (.stlb).
    #[arg(long, required_unless_present = "cohort")]
    pub out: Option<PathBuf>,
    /// Where the truth goes (JSON), never into the trial.
    #[arg(long, required_unless_present = "cohort")]
    pub truth: Option<PathBuf>,
    /// Write seed 000's cohort instead: DIR/subject_XX.stlb and DIR/truth/subject_XX.json.
    #[arg(long, conflicts_with_all = ["model", "hidden", "out", "truth"])]
    pub cohort: Option<PathBuf>,
    /// Healthy subjects of --cohort.
    #[arg(long, default_value_t = 10)]
    pub healthy: usize,
    /// Diabetic neuropathic subjects of --cohort.
    #[arg(long, default_value_t = 10)]
    pub diabetic: usize,
    /// Simulated frames per stance (default: the cohort's 150); fewer is faster.
    #[arg(long)]
    pub frames: Option<usize>,
    /// Pressure frames of the written recording: the stance in the middle, unloaded frames
    /// before and after it (a long recording of one stance).
    #[arg(long, conflicts_with = "cohort")]
    pub recording_frames: Option<usize>,
    /// Write a walkway plate with two footprints instead: the model's foot as the right foot
    /// and its mirror as the left, 0.18 m to the left and 0.3 m ahead, landing at 60 % of the
    /// right's stance; neither the trial nor the subject says which foot. The truth is the
    /// right foot's.
    #[arg(long, conflicts_with_all = ["cohort", "recording_frames"])]
    pub walkway: bool,
}

#[derive(Serialize)]
struct TrialOut {
    out: String,
    truth: String,
    subject: String,
    frames: usize,
    bytes: usize,
}

#[derive(Serialize)]
struct CohortOut {
    dir: String,
    subjects: Vec<TrialOut>,
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &SynthArgs) -> Result<serde_json::Value> {
    if let Some(dir) = &args.cohort {
        return cohort(args, dir);
    }
    let (Some(out), Some(truth_path)) = (&args.out, &args.truth) else {
        bail!("give --out TRIAL.stlb and --truth TRUTH.json (or --cohort DIR)");
    };
    let mut model = match &args.model {
        Some(path) => {
            let bytes = io::read_bytes(path)?;
            serde_json::from_slice::<TruthModel>(&bytes)
                .with_context(|| format!("{}: not a truth model JSON", path.display()))?
        }
        None => TruthModel::healthy_default(),
    };
    let hidden = match &args.hidden {
        Some(path) => {
            let bytes = io::read_bytes(path)?;
            serde_json::from_slice::<HiddenEffects>(&bytes)
                .with_context(|| format!("{}: not a hidden-effects JSON", path.display()))?
        }
        None => HiddenEffects::default(),
    };
    if let Some(frames) = args.frames {
        model.walking.frames = frames;
    }
    let layout = if args.walkway {
        Layout::Walkway
    } else {
        args.recording_frames.map_or(Layout::Stance, Layout::Long)
    };
    let written = write_one(&model, &hidden, args.seed, (out, truth_path), layout)?;
    Ok(serde_json::to_value(written)?)
}

/// How the synthetic stance is recorded.
#[derive(Clone, Copy, Debug)]
enum Layout {
    /// The stance alone.
    Stance,
    /// The stance in the middle of this many frames.
    Long(usize),
    /// Two footprints, right and left, on one plate.
    Walkway,
}

fn write_one(
    model: &TruthModel,
    hidden: &HiddenEffects,
    seed: u64,
    (out, truth_path): (&std::path::Path, &std::path::Path),
    layout: Layout,
) -> Result<TrialOut> {
    let (mut trial, truth) = match layout {
        Layout::Walkway => two_step_walkway(model, hidden, seed),
        _ => synthesize_hidden(model, hidden, seed).map(|s| (s.trial, s.truth)),
    }
    .with_context(|| format!("synthesising subject {}", model.subject.id))?;
    match layout {
        Layout::Stance => {}
        Layout::Long(frames) => {
            let stance = trial.pressure.first().map_or(0, |p| p.frame_count());
            let before = frames.saturating_sub(stance) / 2;
            trial = lengthen_recording(&trial, before, frames)
                .with_context(|| format!("--recording-frames {frames}"))?;
        }
        Layout::Walkway => {}
    }
    let bytes = write_bundle(&trial).with_context(|| format!("writing {}", out.display()))?;
    io::write_bytes(out, &bytes)?;
    io::write_bytes(truth_path, truth_json(&truth).as_bytes())?;
    Ok(TrialOut {
        out: out.display().to_string(),
        truth: truth_path.display().to_string(),
        subject: model.subject.id.clone(),
        frames: trial.pressure.first().map_or(0, |p| p.frame_count()),
        bytes: bytes.len(),
    })
}

fn cohort(args: &SynthArgs, dir: &std::path::Path) -> Result<serde_json::Value> {
    let mut options = CohortOptions {
        healthy: args.healthy,
        diabetic: args.diabetic,
        ..CohortOptions::default()
    };
    if let Some(frames) = args.frames {
        options.frames = frames;
    }
    let members = generate_cohort(&options, args.seed).context("drawing the cohort")?;
    let truth_dir = dir.join("truth");
    std::fs::create_dir_all(&truth_dir)
        .with_context(|| format!("cannot create {}", truth_dir.display()))?;
    let mut subjects = Vec::with_capacity(members.len());
    for (i, member) in members.iter().enumerate() {
        let stem = format!("subject_{:02}", i + 1);
        subjects.push(write_one(
            &member.model,
            &HiddenEffects::default(),
            member.seed,
            (
                &dir.join(format!("{stem}.stlb")),
                &truth_dir.join(format!("{stem}.json")),
            ),
            Layout::Stance,
        )?);
    }
    Ok(serde_json::to_value(CohortOut {
        dir: dir.display().to_string(),
        subjects,
    })?)
}
