//! `stancelab study`: compare every trial of a directory with one model and report seed
//! 000_fd93c816cbd773c1.txt's Table 2, the data of Figures 5-7 and its tests.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use serde::Serialize;
use stancelab_compare::{error_boxes, study_tests, CohortRecord, ErrorBox, StudyTests, Table2};
use stancelab_trial::read_bundle;

use crate::compare::{compare_trial, ModelArgs};
use crate::io;

/// Arguments of `stancelab study`.
#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Directory of measured trials (every `*.stlb` in it, in name order).
    pub dir: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Print JSON (the only output format).
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct SubjectSummary {
    trial: String,
    subject: String,
    group: String,
    drive: stancelab_pipeline::Drive,
    registration: stancelab_pipeline::Registration,
    records: usize,
    vertical_force_rmse_pct: f64,
    cop_mean_mm: f64,
}

#[derive(Serialize)]
struct StudyOut {
    dir: String,
    model: String,
    subjects: Vec<SubjectSummary>,
    /// Seed 000 Table 2: mean, min, max absolute peak error per group x model x area x instant.
    table2: Table2,
    /// Seed 000 Figures 5-7: per group x model x area x instant, the subjects' signed errors.
    error_boxes: Vec<ErrorBox>,
    /// Wilcoxon signed-rank (simulated vs measured) and Mann-Whitney U (between models, groups).
    tests: StudyTests,
    records: Vec<CohortRecord>,
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &StudyArgs) -> Result<serde_json::Value> {
    let entries = std::fs::read_dir(&args.dir)
        .with_context(|| format!("cannot list {}", args.dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("stlb"))
        })
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("{}: no .stlb trial in this directory", args.dir.display());
    }
    let model = args.model.config()?.name();
    let mut records = Vec::new();
    let mut subjects = Vec::with_capacity(files.len());
    for path in &files {
        let bytes = io::read_bytes(path)?;
        let trial = read_bundle(&bytes).with_context(|| format!("reading {}", path.display()))?;
        let c = compare_trial(&trial, path, &args.model, &Default::default())?;
        let mine = CohortRecord::from_comparison(&c.subject, &c.group, model, &c.comparison);
        subjects.push(SubjectSummary {
            trial: c.trial.clone(),
            subject: c.subject.clone(),
            group: c.group.clone(),
            drive: c.drive,
            registration: c.registration,
            records: mine.len(),
            vertical_force_rmse_pct: c.comparison.vertical_force_rmse_pct,
            cop_mean_mm: c.comparison.cop.mean_mm,
        });
        records.extend(mine);
    }
    let out = StudyOut {
        dir: args.dir.display().to_string(),
        model: model.to_owned(),
        subjects,
        table2: Table2::from_records(&records),
        error_boxes: error_boxes(&records),
        tests: study_tests(&records),
        records,
    };
    Ok(serde_json::to_value(out)?)
}
