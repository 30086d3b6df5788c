//! Helpers shared by the integration tests: the real data files of ../shared and small builders.
#![allow(dead_code)] // each test binary uses a different subset

use stancelab_trial::{AnteriorDirection, GridPlacement, MeasuredPressure, SensorLayout};

/// `shared/data/real/<relative>`, beside the repository (see SOURCES.md there).
pub fn real_data(relative: &str) -> Vec<u8> {
    stancelab_testdata::shared_bytes(&format!("data/real/{relative}"))
}

/// A file in tests/fixtures.
pub fn fixture(name: &str) -> Vec<u8> {
    stancelab_testdata::repo_bytes(&format!("crates/trial/tests/fixtures/{name}"))
}

pub const FSCAN_LEFT: &str = "tekscan_fscan_footpress/FrasP01L.asf";
pub const FSCAN_RIGHT: &str = "tekscan_fscan_footpress/FrasP01R.asf";
pub const PEDAR: &str = "pedar_salford_example/pressure_example.asc";

/// A deterministic grid recording: `frames` frames of rows x cols, cell value depending on frame and cell,
/// with the cells listed in `masked` masked out (stored as 0.0).
pub fn synthetic_grid(
    frames: usize,
    rows: usize,
    cols: usize,
    masked: &[usize],
) -> MeasuredPressure {
    let cells = rows * cols;
    let mask: Vec<bool> = (0..cells).map(|cell| !masked.contains(&cell)).collect();
    let mut frames_pa = Vec::with_capacity(frames * cells);
    for frame in 0..frames {
        for (cell, &inside) in mask.iter().enumerate() {
            let value = if inside {
                ((frame * 7919 + cell * 104_729) % 400_000) as f32 * 1.25 + 0.1
            } else {
                0.0
            };
            frames_pa.push(value);
        }
    }
    MeasuredPressure {
        rows,
        cols,
        layout: SensorLayout::Grid {
            row_pitch_m: 0.005,
            col_pitch_m: 0.00508,
            sensor_area_m2: 0.005 * 0.00508,
        },
        placement: GridPlacement {
            origin_m: [0.125, -0.3],
            angle_rad: 0.3,
            anterior: AnteriorDirection::MinusY,
        },
        rate_hz: 150.0,
        start_time_s: 0.4,
        frames_pa,
        mask,
        original_units: "kPa".to_owned(),
        foot: None,
    }
}

/// Stances as runs of frames whose force exceeds `threshold_n`, returned as (first, last + 1).
pub fn stances(force_n: &[f64], threshold_n: f64) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut start = None;
    for (frame, &force) in force_n.iter().enumerate() {
        match (force > threshold_n, start) {
            (true, None) => start = Some(frame),
            (false, Some(first)) => {
                runs.push((first, frame));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(first) = start {
        runs.push((first, force_n.len()));
    }
    runs
}
