//! `stancelab`: the native command-line front door to the stancelab solvers.
//!
//! Every subcommand prints JSON on standard output (SI units) and, on failure, one readable
//! error on standard error with exit status 2. `calibrate` exits with 3 when it prints a fit
//! that did not converge; a closed standard output ends the run quietly with 141.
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
use stancelab_core::text::one_line;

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
    let not_converged = match (&cli.command, &result) {
        (Command::Calibrate(_), Ok(v)) => calibrate::not_converged(v),
        _ => None,
    };
    match result.and_then(|v| Ok(serde_json::to_string(&v)?)) {
        Ok(json) => {
            if let Err(e) = print_line(&json) {
                if e.kind() == std::io::ErrorKind::BrokenPipe {
                    // The reader went away (`| head`): end quietly, as a shell tool killed by
                    // SIGPIPE would.
                    return ExitCode::from(EXIT_BROKEN_PIPE);
                }
                eprintln!("error: cannot write the result to standard output: {e}");
                return ExitCode::from(2);
            }
            if let Some(why) = not_converged {
                eprintln!(
                    "error: the fit did not converge ({why}); the result above is the best reached"
                );
                return ExitCode::from(EXIT_NOT_CONVERGED);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            // File names and file contents reach messages: one printable line, always.
            eprintln!("error: {}", one_line(&format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}

/// A finite number for a flag (`NaN` and `inf` parse as `f64` but no setting means them).
fn finite_f64(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{}` is not a number", one_line(text)))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("{value} is not a finite number"))
    }
}

/// Exit status when standard output closes early: 128 + SIGPIPE, what a shell reports for a
/// tool the signal ended.
const EXIT_BROKEN_PIPE: u8 = 141;

/// Exit status of `calibrate` when its result is printed but the optimiser did not converge.
const EXIT_NOT_CONVERGED: u8 = 3;

/// Writes `line` and a newline to standard output and flushes it.
fn print_line(line: &str) -> std::io::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_all(line.as_bytes())?;
    out.write_all(b"\n")?;
    out.flush()
}
