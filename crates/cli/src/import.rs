//! `stancelab import`: any supported file (pressure, bundle, OpenSim GRF/markers, C3D) to a
//! `.stlb` bundle, and the file loading (through `stancelab_trial::read_any`) shared with the
//! other subcommands.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;
use serde::Serialize;
use stancelab_trial::{
    add_kinetics, read_any, write_bundle, FileKind, KineticsParts, PitchMm, ReadError, ReadOptions,
    Trial,
};

use crate::io;

/// Options a NumPy array needs (it stores neither pitch, rate nor units).
#[derive(Args, Clone, Debug, Default)]
pub struct NpyArgs {
    /// Row and column pitch of a .npy grid, mm, as `R,C` (e.g. 5,5).
    #[arg(long, value_name = "R,C")]
    pub pitch_mm: Option<String>,
    /// Frame rate of a .npy recording, Hz.
    #[arg(long, value_parser = crate::finite_f64)]
    pub rate_hz: Option<f64>,
    /// Unit of the .npy values: Pa, kPa, MPa, N/cm2, psi.
    #[arg(long)]
    pub units: Option<String>,
}

impl NpyArgs {
    /// The reader's options (pitch, rate and units are checked by the reader).
    fn options(&self) -> Result<ReadOptions> {
        let pitch_mm = match &self.pitch_mm {
            None => None,
            Some(pitch) => {
                let parse = |s: &str| -> Result<f64> {
                    s.parse::<f64>().ok().with_context(|| {
                        format!("--pitch-mm `{pitch}`: `{s}` is not a length in mm")
                    })
                };
                let parts: Vec<&str> = pitch.split(',').map(str::trim).collect();
                Some(match parts.as_slice() {
                    [r] => PitchMm::Square(parse(r)?),
                    [r, c] => PitchMm::RowCol([parse(r)?, parse(c)?]),
                    _ => bail!("--pitch-mm `{pitch}`: give R,C in mm (e.g. 5,5)"),
                })
            }
        };
        Ok(ReadOptions {
            pitch_mm,
            rate_hz: self.rate_hz,
            units: self.units.clone(),
            reader: "stancelab import",
            ..ReadOptions::default()
        })
    }
}

/// The reader's error as the command line shows it: importer errors after `reading PATH`, the
/// read options' with the flags that set them.
fn with_flag_hint(path: &Path, error: ReadError) -> anyhow::Error {
    match error {
        ReadError::UnknownFormat(_) => anyhow::Error::new(error),
        ReadError::Options { .. } => anyhow::anyhow!(
            "{error} (on the command line: --pitch-mm R,C --rate-hz H [--units kPa])"
        ),
        _ => anyhow::Error::new(error).context(format!("reading {}", path.display())),
    }
}

/// Reads any supported file into a trial (kinetics files give a trial without pressure).
pub fn load(path: &Path, npy: &NpyArgs) -> Result<(Trial, FileKind)> {
    let bytes = io::read_bytes(path)?;
    let name = path.to_string_lossy().into_owned();
    read_any(&bytes, &name, &npy.options()?).map_err(|e| with_flag_hint(path, e))
}

/// Arguments of `stancelab import`.
#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The input file (pressure, bundle, .mot/.sto, .trc or .c3d).
    pub file: PathBuf,
    /// The bundle to write (.stlb).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub npy: NpyArgs,
    /// An OpenSim ground reaction file (.mot/.sto) or a .c3d whose plates to add.
    #[arg(long)]
    pub grf: Option<PathBuf>,
    /// A marker file (.trc or .c3d) whose markers to add.
    #[arg(long)]
    pub markers: Option<PathBuf>,
}

#[derive(Serialize)]
struct ImportOut {
    out: String,
    format: &'static str,
    bytes: usize,
    pressure_recordings: usize,
    pressure_frames: Vec<usize>,
    force_plates: usize,
    marker_count: usize,
    marker_frames: usize,
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &ImportArgs) -> Result<serde_json::Value> {
    let (mut trial, kind) = load(&args.file, &args.npy)?;
    for (path, parts) in [
        (&args.grf, KineticsParts::ForcePlates),
        (&args.markers, KineticsParts::Markers),
    ] {
        let Some(path) = path else { continue };
        let (extra, _) = load(path, &NpyArgs::default())?;
        trial = add_kinetics(&trial, extra, &path.display().to_string(), parts).map_err(
            |e| match e {
                ReadError::NothingToAdd { .. } => anyhow::Error::new(e),
                e => {
                    anyhow::Error::new(e).context(format!("combining into {}", args.out.display()))
                }
            },
        )?;
    }
    trial
        .validate()
        .with_context(|| format!("combining into {}", args.out.display()))?;
    let bytes = write_bundle(&trial).with_context(|| format!("writing {}", args.out.display()))?;
    io::write_bytes(&args.out, &bytes)?;
    let markers = trial.markers.as_ref();
    Ok(serde_json::to_value(ImportOut {
        out: args.out.display().to_string(),
        format: kind.name(),
        bytes: bytes.len(),
        pressure_recordings: trial.pressure.len(),
        pressure_frames: trial.pressure.iter().map(|p| p.frame_count()).collect(),
        force_plates: trial.force_plates.len(),
        marker_count: markers.map_or(0, |m| m.marker_count()),
        marker_frames: markers.map_or(0, |m| m.frame_count()),
    })?)
}
