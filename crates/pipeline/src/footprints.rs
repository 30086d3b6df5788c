//! The footprints of a trial as `stancelab info` and the page's stance selector list them:
//! when, which foot, and where on the plate.

use serde::Serialize;
use stancelab_compare::{
    find_footprints, loaded_extent, side_evidence, Footprint, MapSeries, StanceInterval,
    StanceThresholds,
};
use stancelab_trial::{MeasuredPressure, Side, Trial};

use crate::steps;

/// Where a footprint's side comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SideSource {
    /// The subject or the recording says (one foot on the plate).
    Declared,
    /// The majority of the footprint's cues (`compare::side_evidence`).
    Footprint,
    /// Neither: right, as [`crate::prepare`] takes it.
    Default,
}

/// One footprint: its stance (frames of the recording), its side and the cells it spans.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FootprintSummary {
    /// When, frames and seconds of the recording.
    pub stance: StanceInterval,
    /// Which foot.
    pub side: Side,
    /// How the side was found.
    pub side_from: SideSource,
    /// Rows `[first, end)` of its loaded cells.
    pub rows: [usize; 2],
    /// Columns `[first, end)` of its loaded cells.
    pub cols: [usize; 2],
    /// Its loaded cells' extent in the grid frame, mm: `[x_min, y_min, x_max, y_max]` (outer
    /// cell edges).
    pub region_mm: [f64; 4],
    /// Whether the plate held other feet during its stance (their cells are masked out).
    pub shared_plate: bool,
}

/// The footprints of the first pressure recording of `trial`, each with its side and extent,
/// in the order `--stance` / `PrepareOptions::stance` index them; empty without a gridded
/// recording or when its load cannot be summed.
#[must_use]
pub fn footprint_summaries(trial: &Trial) -> Vec<FootprintSummary> {
    let Some(rec) = trial.pressure.first() else {
        return Vec::new();
    };
    let Some((row_pitch_m, col_pitch_m, _)) = rec.layout.grid_m() else {
        return Vec::new();
    };
    let Ok(total) = rec.total_force_series_n() else {
        return Vec::new();
    };
    let Ok(footprints) = find_footprints(rec, &total, &StanceThresholds::default()) else {
        return Vec::new();
    };
    let declared = trial.subject.as_ref().and_then(|s| s.side).or(rec.foot);
    footprints
        .iter()
        .map(|f| {
            let (rows, cols) = loaded_extent(rec, &f.stance, f.region.as_ref())
                .unwrap_or(([0, rec.rows], [0, rec.cols]));
            let (side, side_from) = match declared.filter(|_| f.region.is_none()) {
                Some(side) => (side, SideSource::Declared),
                None => read_side(rec, f),
            };
            FootprintSummary {
                stance: f.stance,
                side,
                side_from,
                rows,
                cols,
                region_mm: [
                    cols[0] as f64 * col_pitch_m * 1e3,
                    rows[0] as f64 * row_pitch_m * 1e3,
                    cols[1] as f64 * col_pitch_m * 1e3,
                    rows[1] as f64 * row_pitch_m * 1e3,
                ],
                shared_plate: f.region.is_some(),
            }
        })
        .collect()
}

/// The side the footprint's cues read, on its own frames and cells.
fn read_side(rec: &MeasuredPressure, footprint: &Footprint) -> (Side, SideSource) {
    let window = steps::footprint_window(&footprint.stance, rec.frame_count());
    let stance = steps::in_window(&footprint.stance, window.start);
    let keep = footprint.region.as_ref().map(|r| r.cells.as_slice());
    rec.window(window, keep)
        .ok()
        .and_then(|w| MapSeries::from_measured(&w).ok())
        .and_then(|maps| side_evidence(&maps, &stance).ok())
        .map_or((Side::Right, SideSource::Default), |e| {
            (e.side, SideSource::Footprint)
        })
}
