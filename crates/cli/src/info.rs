//! `stancelab info`: what a measured file holds (recordings, plates, markers, stances).

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;
use stancelab_compare::{detect_stances, StanceInterval, StanceThresholds};
use stancelab_trial::kinetics::{FootMarkers, ForcePlate, Markers};
use stancelab_trial::{MeasuredPressure, Trial};

use crate::import::{load, NpyArgs};

/// Arguments of `stancelab info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The file (pressure .asf/.asc/.npy/.csv, .stlb bundle, .mot/.sto, .trc, .c3d).
    pub file: PathBuf,
    #[command(flatten)]
    pub npy: NpyArgs,
    /// Print JSON (the only output format; accepted for symmetry with the other subcommands).
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct PressureInfo {
    rows: usize,
    cols: usize,
    frames: usize,
    rate_hz: f64,
    start_time_s: f64,
    layout: &'static str,
    row_pitch_mm: Option<f64>,
    col_pitch_mm: Option<f64>,
    sensor_area_mm2: Option<f64>,
    masked_cells: usize,
    original_units: String,
    foot: Option<stancelab_trial::Side>,
    peak_total_force_n: Option<f64>,
    total_force_n: Option<Vec<f64>>,
    stances: Vec<StanceInterval>,
}

#[derive(Serialize)]
struct PlateInfo {
    name: String,
    samples: usize,
    rate_hz: f64,
    t0_s: f64,
    peak_vertical_n: Option<f64>,
    total_force_n: Vec<f64>,
    stances: Vec<StanceInterval>,
}

#[derive(Serialize)]
struct FootMarkerNames {
    heel: Option<String>,
    first_metatarsal_head: Option<String>,
    fifth_metatarsal_head: Option<String>,
    toe: Option<String>,
    lateral_malleolus: Option<String>,
    medial_malleolus: Option<String>,
}

#[derive(Serialize)]
struct MarkerInfo {
    count: usize,
    frames: usize,
    rate_hz: f64,
    names: Vec<String>,
    left_foot: FootMarkerNames,
    right_foot: FootMarkerNames,
}

#[derive(Serialize)]
struct InfoOut {
    file: String,
    format: &'static str,
    /// Frames of the first pressure recording, else samples of the first plate, else marker frames.
    frames: usize,
    rate_hz: Option<f64>,
    subject: Option<stancelab_trial::Subject>,
    pressure: Vec<PressureInfo>,
    force_plates: Vec<PlateInfo>,
    markers: Option<MarkerInfo>,
    events: Vec<stancelab_trial::StanceEvents>,
    /// Stances of the first pressure recording, else of the first plate.
    stances: Vec<StanceInterval>,
    /// Per-frame total load, N: of the first pressure recording (pressure x sensor area), else the
    /// vertical force of the first plate (every plate's is under `force_plates`).
    total_force_n: Vec<f64>,
}

fn stances(force_n: &[f64], rate_hz: f64, t0_s: f64, what: &str) -> Result<Vec<StanceInterval>> {
    detect_stances(force_n, rate_hz, t0_s, &StanceThresholds::default())
        .with_context(|| format!("detecting stances in {what}"))
}

fn pressure_info(p: &MeasuredPressure, index: usize) -> Result<PressureInfo> {
    let grid = p.layout.grid_mm();
    let (layout, row, col, area) = (
        p.layout.kind(),
        grid.map(|g| g.0),
        grid.map(|g| g.1),
        grid.map(|g| g.2),
    );
    // Unmapped sensor lists have no areas, hence no force.
    let force = p.total_force_series_n().ok();
    let stances = match &force {
        Some(f) => stances(
            f,
            p.rate_hz,
            p.start_time_s,
            &format!("pressure recording {index}"),
        )?,
        None => Vec::new(),
    };
    Ok(PressureInfo {
        rows: p.rows,
        cols: p.cols,
        frames: p.frame_count(),
        rate_hz: p.rate_hz,
        start_time_s: p.start_time_s,
        layout,
        row_pitch_mm: row,
        col_pitch_mm: col,
        sensor_area_mm2: area,
        masked_cells: p.masked_cell_count(),
        original_units: p.original_units.clone(),
        foot: p.foot,
        peak_total_force_n: force
            .as_ref()
            .map(|f| f.iter().copied().fold(0.0, f64::max)),
        total_force_n: force,
        stances,
    })
}

fn plate_info(plate: &ForcePlate) -> Result<PlateInfo> {
    let vertical: Vec<f64> = plate.force_n.iter().map(|f| f[2]).collect();
    let peak = plate.peak_vertical_n();
    Ok(PlateInfo {
        name: plate.name.clone(),
        samples: plate.len(),
        rate_hz: plate.rate_hz,
        t0_s: plate.t0_s,
        peak_vertical_n: (!peak.is_nan()).then_some(peak),
        stances: stances(&vertical, plate.rate_hz, plate.t0_s, &plate.name)?,
        total_force_n: vertical,
    })
}

fn foot_names(markers: &Markers, foot: &FootMarkers) -> FootMarkerNames {
    let name = |i: Option<usize>| i.and_then(|i| markers.names.get(i).cloned());
    FootMarkerNames {
        heel: name(foot.heel),
        first_metatarsal_head: name(foot.first_metatarsal_head),
        fifth_metatarsal_head: name(foot.fifth_metatarsal_head),
        toe: name(foot.toe),
        lateral_malleolus: name(foot.lateral_malleolus),
        medial_malleolus: name(foot.medial_malleolus),
    }
}

/// Summarises a loaded trial.
fn summary(file: String, format: &'static str, trial: &Trial) -> Result<InfoOut> {
    let pressure = trial
        .pressure
        .iter()
        .enumerate()
        .map(|(i, p)| pressure_info(p, i))
        .collect::<Result<Vec<_>>>()?;
    let plates = trial
        .force_plates
        .iter()
        .map(plate_info)
        .collect::<Result<Vec<_>>>()?;
    let markers = trial.markers.as_ref().map(|m| {
        let feet = m.foot_markers();
        MarkerInfo {
            count: m.marker_count(),
            frames: m.frame_count(),
            rate_hz: m.rate_hz,
            names: m.names.clone(),
            left_foot: foot_names(m, &feet.left),
            right_foot: foot_names(m, &feet.right),
        }
    });
    let (frames, rate_hz, stances, total) = if let Some(p) = pressure.first() {
        let total = p.total_force_n.clone().unwrap_or_default();
        (p.frames, Some(p.rate_hz), p.stances.clone(), total)
    } else if let Some(p) = plates.first() {
        (
            p.samples,
            Some(p.rate_hz),
            p.stances.clone(),
            p.total_force_n.clone(),
        )
    } else if let Some(m) = &markers {
        (m.frames, Some(m.rate_hz), Vec::new(), Vec::new())
    } else {
        (0, None, Vec::new(), Vec::new())
    };
    Ok(InfoOut {
        file,
        format,
        frames,
        rate_hz,
        subject: trial.subject.clone(),
        pressure,
        force_plates: plates,
        markers,
        events: trial.events.clone(),
        stances,
        total_force_n: total,
    })
}

/// Runs the subcommand and returns its JSON.
pub fn run(args: &InfoArgs) -> Result<serde_json::Value> {
    let (trial, kind) = load(&args.file, &args.npy)?;
    let out = summary(args.file.display().to_string(), kind.name(), &trial)?;
    Ok(serde_json::to_value(out)?)
}
