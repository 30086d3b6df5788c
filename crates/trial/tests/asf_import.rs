//! Tekscan F-Scan `.asf` import on the real FrasP01 files (SOURCES.md: tekscan_fscan_footpress).

mod common;

use common::{fixture, real_data, stances, FSCAN_LEFT, FSCAN_RIGHT};
use stancelab_trial::{
    import_pressure, AnteriorDirection, ImportOptions, MeasuredPressure, SensorLayout, TrialError,
};

fn import(relative: &str) -> MeasuredPressure {
    let trial = import_pressure(&real_data(relative), relative, &ImportOptions::default())
        .unwrap_or_else(|error| panic!("{relative}: {error}"));
    assert_eq!(trial.pressure.len(), 1, "one insole per F-Scan file");
    trial
        .pressure
        .into_iter()
        .next()
        .unwrap_or_else(|| unreachable!())
}

/// Per-frame total force from tests/fixtures/fscan_reference.py (an independent plain-Python parser).
fn reference_forces() -> (Vec<f64>, Vec<f64>) {
    let text = String::from_utf8(fixture("fscan_total_force_reference.csv")).expect("ASCII");
    let (mut left, mut right) = (Vec::new(), Vec::new());
    for line in text.lines().skip(1) {
        let fields: Vec<f64> = line
            .split(',')
            .map(|field| field.parse().expect("number"))
            .collect();
        left.push(fields[1]);
        right.push(fields[2]);
    }
    (left, right)
}

#[test]
fn header_gives_grid_pitch_area_rate_and_units() {
    for file in [FSCAN_LEFT, FSCAN_RIGHT] {
        let recording = import(file);
        assert_eq!((recording.rows, recording.cols), (60, 21), "{file}");
        assert_eq!(
            recording.frame_count(),
            205,
            "{file}: START_FRAME 1 .. END_FRAME 205"
        );
        assert_eq!(recording.frames_pa.len(), 205 * 60 * 21);
        let SensorLayout::Grid {
            row_pitch_m,
            col_pitch_m,
            sensor_area_m2,
        } = recording.layout
        else {
            panic!("{file}: expected a grid layout");
        };
        // 5.08 mm and 25.8064 mm2 converted to SI; 1e-15 relative covers the one rounding of the conversion.
        assert!((row_pitch_m - 5.08e-3).abs() < 1e-15 * 5.08e-3 + 1e-18);
        assert!((col_pitch_m - 5.08e-3).abs() < 1e-15 * 5.08e-3 + 1e-18);
        assert!((sensor_area_m2 - 25.8064e-6).abs() < 1e-15 * 25.8064e-6 + 1e-21);
        assert_eq!(recording.rate_hz, 31.25, "1 / 0.032 s is exact in binary");
        assert_eq!(recording.start_time_s, 0.0);
        assert_eq!(recording.original_units, "KPa");
        assert_eq!(recording.placement.anterior, AnteriorDirection::MinusY);
    }
}

#[test]
fn b_cells_are_masked_identically_in_both_insoles() {
    let left = import(FSCAN_LEFT);
    let right = import(FSCAN_RIGHT);
    // Counted by fscan_reference.py's parser and by hand from frame 1: 305 `B` cells, 955 sensels.
    assert_eq!(left.masked_cell_count(), 305);
    assert_eq!(right.masked_cell_count(), 305);
    // Masked cells are stored as 0.0, and frame 1 row 0 is `B` x 9 then 7 sensels (file line 32);
    // file column c is grid column 20 - c (the image is seen from above: asf.rs docs).
    assert!(left.mask[12..21].iter().all(|inside| !inside));
    assert!(left.mask[5..12].iter().all(|&inside| inside));
    for (cell, inside) in left.mask.iter().enumerate() {
        if !inside {
            assert!((0..205).all(|frame| left.frames_pa[frame * 1260 + cell] == 0.0));
        }
    }
}

#[test]
fn kpa_values_become_pa() {
    let left = import(FSCAN_LEFT);
    // Frame 1, row 20 (0-based), file line 52: `0,0,0,0,0,18,0,18,...`: 18 kPa at file column
    // 5, grid column 15.
    assert_eq!(left.frame(0).expect("frame 0")[20 * 21 + 15], 18_000.0);
    assert_eq!(left.frame(0).expect("frame 0")[21 * 21 + 16], 36_000.0);
}

#[test]
fn total_force_matches_the_python_reference_every_frame() {
    let (left_reference, right_reference) = reference_forces();
    for (file, reference) in [(FSCAN_LEFT, left_reference), (FSCAN_RIGHT, right_reference)] {
        let force_n = import(file).total_force_series_n().expect("grid has areas");
        assert_eq!(force_n.len(), reference.len());
        for (frame, (got, want)) in force_n.iter().zip(&reference).enumerate() {
            // Integer kPa x 1000 is exact in f32; only the summation order differs: 1e-9 relative is ample.
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                "{file} frame {frame}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn stance_peaks_match_sources_md() {
    // SOURCES.md: the right insole peaks at about 706-783 N over 5 stances, the left at 924 N.
    // 50 N separates swing (below 40 N in every swing frame of these files) from stance.
    let right = import(FSCAN_RIGHT).total_force_series_n().expect("areas");
    let runs = stances(&right, 50.0);
    let complete: Vec<f64> = runs
        .iter()
        .filter(|(first, end)| *first > 0 && *end < right.len())
        .map(|&(first, end)| right[first..end].iter().copied().fold(f64::MIN, f64::max))
        .collect();
    assert_eq!(complete.len(), 5, "right stances {runs:?}");
    let lowest = complete.iter().copied().fold(f64::MAX, f64::min);
    let highest = complete.iter().copied().fold(f64::MIN, f64::max);
    assert!((lowest - 706.5).abs() < 0.5, "lowest right peak {lowest} N");
    assert!(
        (highest - 783.5).abs() < 0.5,
        "highest right peak {highest} N"
    );
    let left = import(FSCAN_LEFT).total_force_series_n().expect("areas");
    let left_peak = left.iter().copied().fold(f64::MIN, f64::max);
    assert!((left_peak - 924.36).abs() < 0.01, "left peak {left_peak} N");
}

#[test]
fn load_moves_from_heel_to_toes_in_the_anterior_direction() {
    // Row 0 is at the toes (AnteriorDirection::MinusY): in each complete right stance the load centroid at the
    // first loaded frame (heel strike) lies posterior to the last (push off) by more than 80 mm; the file shows
    // 106-133 mm (rows ~51 -> ~25 at 5.08 mm).
    let recording = import(FSCAN_RIGHT);
    let force = recording.total_force_series_n().expect("areas");
    let anterior = recording.placement.anterior.unit_grid();
    for (first, end) in stances(&force, 50.0)
        .into_iter()
        .filter(|(first, end)| *first > 0 && *end < force.len())
    {
        let start = recording
            .load_centroid_m(first)
            .expect("frame")
            .expect("loaded");
        let finish = recording
            .load_centroid_m(end - 1)
            .expect("frame")
            .expect("loaded");
        let progression_m =
            (finish[0] - start[0]) * anterior[0] + (finish[1] - start[1]) * anterior[1];
        assert!(
            progression_m > 0.08,
            "stance {first}..{end}: progression {progression_m} m"
        );
    }
}

#[test]
fn psi_units_are_converted() {
    let text = String::from_utf8(real_data(FSCAN_LEFT)).expect("ASCII");
    let psi = text.replacen("UNITS KPa", "UNITS PSI", 1);
    let kpa = import(FSCAN_LEFT);
    let trial = import_pressure(psi.as_bytes(), "psi.asf", &ImportOptions::default())
        .expect("PSI is known");
    let ratio = 6_894.757_293_168_361 / 1_000.0; // Pa per psi over Pa per kPa
    let (a, b) = (&kpa.frames_pa, &trial.pressure[0].frames_pa);
    for (kpa_value, psi_value) in a.iter().zip(b) {
        // Both are one f64 product rounded to f32: agree to 1e-7 relative (f32 has 24 bits, 6e-8).
        assert!(
            (f64::from(*psi_value) - f64::from(*kpa_value) * ratio).abs()
                <= 1.2e-7 * f64::from(*psi_value).abs()
        );
    }
}

#[test]
fn raw_units_are_an_error_naming_the_line() {
    let text = String::from_utf8(real_data(FSCAN_LEFT)).expect("ASCII");
    let line = text
        .lines()
        .position(|line| line.starts_with("UNITS"))
        .expect("UNITS line")
        + 1;
    let raw = text.replacen("UNITS KPa", "UNITS Raw", 1);
    let error = import_pressure(raw.as_bytes(), "raw.asf", &ImportOptions::default())
        .expect_err("Raw is not a pressure");
    assert!(
        matches!(&error, TrialError::UnknownUnits { line: l, units, .. } if *l == line && units == "Raw"),
        "{error}"
    );
}

#[test]
fn a_frame_with_an_extra_row_names_the_frame_and_counts() {
    let text = String::from_utf8(real_data(FSCAN_LEFT)).expect("ASCII");
    let extra_row = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\r\n";
    let bad = text.replacen("Frame 42\r\n", &format!("{extra_row}Frame 42\r\n"), 1);
    let error = import_pressure(bad.as_bytes(), "extra.asf", &ImportOptions::default())
        .expect_err("61 rows");
    assert_eq!(
        error.to_string().split(": ").nth(1).unwrap_or_default(),
        "frame 41 has 1281 cells, expected 60 x 21 = 1260",
        "{error}"
    );
}

#[test]
fn a_cell_masked_in_one_frame_only_is_an_error() {
    let text = String::from_utf8(real_data(FSCAN_LEFT)).expect("ASCII");
    let at = text.find("Frame 3\r\n").expect("frame 3") + "Frame 3\r\n".len();
    let mut bad = text.clone();
    bad.replace_range(at..at + 1, "0"); // row 0, column 0 of frame 3 is `B` in frame 1
    let error = import_pressure(bad.as_bytes(), "mask.asf", &ImportOptions::default())
        .expect_err("mask changed");
    assert!(
        matches!(
            error,
            TrialError::MaskChanged {
                frame: 3,
                cell: 0,
                ..
            }
        ),
        "{error}"
    );
}
