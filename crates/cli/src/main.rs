//! `stancelab`: the native command-line front door to the stancelab solvers.
//!
//! Every subcommand prints JSON on standard output (SI units) and, on failure, one readable
//! error on standard error with exit status 2.
// The CLI is the front door for files: the libraries take and return bytes, and this crate
// reads and writes them (clippy.toml forbids std::fs everywhere else).
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

mod ankle;
mod bench;
mod bundle_window;
mod calibrate;
mod compare;
mod contact;
mod diagnose;
mod export;
mod footprint;
mod import;
mod info;
mod io;
mod law_args;
mod sole;
mod stance;
mod stats;
mod study;
mod synth;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Foot contact and gait solvers.
#[derive(Parser, Debug)]
#[command(name = "stancelab", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Evaluate a contact law on a rigid mesh over a pose sequence.
    Contact(contact::ContactArgs),
    /// Simulate a stance of the parametric sole, driven by loads or poses.
    Stance(stance::StanceArgs),
    /// Write the parametric foot sole as a mesh file.
    Sole(sole::SoleCommand),
    /// Fit the sole outline to a peak-pressure footprint image (CSV).
    FitFootprint(footprint::FootprintArgs),
    /// Wilcoxon signed-rank or Mann-Whitney U test on two CSV columns.
    Stats(stats::StatsArgs),
    /// Describe a measured file: recordings, plates, markers, stances, total load.
    Info(info::InfoArgs),
    /// Convert a measured file (with optional plates and markers) to a .stlb bundle.
    Import(import::ImportArgs),
    /// Write a synthetic measured trial and, apart, its truth (or a cohort).
    Synth(synth::SynthArgs),
    /// Simulate a measured trial and compare simulated with measured pressure (seed 000).
    Compare(compare::CompareArgs),
    /// Simulate a measured trial and write the results document (stancelab-results v1).
    Export(export::ExportArgs),
    /// Compare every trial of a directory with a model: seed 000 Table 2, Figures 5-7, tests.
    Study(study::StudyArgs),
    /// Time the solvers (used by the benchmark scripts in bench/).
    Bench(bench::BenchArgs),
    /// Ankle cartilage pressure over stance, EDEM or DEM (seed 002), with sensitivity.
    Ankle(ankle::AnkleArgs),
    /// Fit a trial's stiffness (and named effects) to its pressure maps; held-out error.
    Calibrate(calibrate::CalibrateArgs),
    /// Find what the model is missing: calibrate, locate, name the effect, refit.
    Diagnose(diagnose::DiagnoseArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Contact(args) => contact::run(args),
        Command::Stance(args) => stance::run(args),
        Command::Sole(args) => sole::run(args),
        Command::FitFootprint(args) => footprint::run(args),
        Command::Stats(args) => stats::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Ankle(args) => ankle::run(args),
        Command::Info(args) => info::run(args),
        Command::Import(args) => import::run(args),
        Command::Synth(args) => synth::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Export(args) => export::run(args),
        Command::Study(args) => study::run(args),
        Command::Calibrate(args) => calibrate::run(args),
        Command::Diagnose(args) => diagnose::run(args),
    };
    match result.and_then(|v| Ok(serde_json::to_string(&v)?)) {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
