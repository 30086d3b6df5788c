//! `Trial.fromBytes` behind the page's file picker: every format, the options a `.npy` needs,
//! and damaged files, which must be errors with a message, never a panic (in wasm a panic is an
//! opaque "unreachable"). Native only: it reads the real files under shared/; the Node test
//! (tests/node/trial_errors.test.mjs) runs the same truncations through the wasm build.
#![cfg(not(target_arch = "wasm32"))]

use stancelab_pipeline::{ModelConfig, PrepareOptions};
use stancelab_wasm::{SessionCore, Trial, TrialLoadError, TrialOptions};

fn shared(path: &str) -> (Vec<u8>, String) {
    let bytes = stancelab_testdata::shared_bytes(&format!("data/real/{path}"));
    (bytes, path.rsplit('/').next().unwrap_or(path).to_owned())
}

/// A NumPy v1 `.npy` of `frames x rows x cols` little-endian f64 values.
fn npy(frames: usize, rows: usize, cols: usize, value: impl Fn(usize) -> f64) -> Vec<u8> {
    let mut header = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({frames}, {rows}, {cols}), }}"
    );
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&u16::try_from(header.len()).unwrap().to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for i in 0..frames * rows * cols {
        bytes.extend_from_slice(&value(i).to_le_bytes());
    }
    bytes
}

#[test]
fn each_real_format_reads_with_the_format_stancelab_info_names() {
    for (path, format) in [
        ("tekscan_fscan_footpress/FrasP01R.asf", "tekscan_asf"),
        ("pedar_salford_example/pressure_example.asc", "pedar_asc"),
        ("c3d_org_samples/Eb015pi.c3d", "c3d"),
        (
            "opensim_gait/gait2354_subject01/subject01_walk1_grf.mot",
            "opensim_mot",
        ),
        (
            "opensim_gait/gait2354_subject01/subject01_walk1.trc",
            "opensim_trc",
        ),
    ] {
        let (bytes, name) = shared(path);
        let trial = Trial::read(&bytes, &name, &TrialOptions::default())
            .unwrap_or_else(|e| panic!("{path}: {e}"));
        let info = trial.summary();
        assert_eq!(info.format, format, "{path}");
        assert!(info.frames > 10, "{path}: {} frames", info.frames);
    }
}

#[test]
fn a_kinetics_file_alone_is_no_session_and_says_so() {
    let (bytes, name) = shared("opensim_gait/gait2354_subject01/subject01_walk1_grf.mot");
    let trial = Trial::read(&bytes, &name, &TrialOptions::default()).unwrap();
    assert_eq!(trial.summary().force_plates.len(), 2);
    let err = SessionCore::new(
        trial.data(),
        &name,
        &PrepareOptions::default(),
        ModelConfig::default(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("no pressure recording"), "{err}");
}

#[test]
fn npy_needs_pitch_and_rate_and_then_reads_them() {
    let bytes = npy(3, 4, 5, |i| i as f64);
    let err = Trial::read(&bytes, "maps.npy", &TrialOptions::default()).unwrap_err();
    assert!(err.to_string().contains("pitch_mm and rate_hz"), "{err}");
    let options = TrialOptions {
        pitch_mm: Some(stancelab_wasm::trial::PitchMm::RowCol([5.0, 7.0])),
        rate_hz: Some(100.0),
        units: Some("kPa".to_owned()),
        ..TrialOptions::default()
    };
    let info = Trial::read(&bytes, "maps.npy", &options).unwrap().summary();
    let p = &info.pressure[0];
    assert_eq!((p.rows, p.cols, p.frames), (4, 5, 3));
    // 5 mm and 7 mm given as mm, stored in m, reported in mm: exact up to one rounding.
    assert!(
        (p.row_pitch_mm.unwrap() - 5.0).abs() < 1e-12
            && (p.col_pitch_mm.unwrap() - 7.0).abs() < 1e-12
    );
    let bad = TrialOptions {
        units: Some("furlongs".to_owned()),
        ..options.clone()
    };
    let err = Trial::read(&bytes, "maps.npy", &bad).unwrap_err();
    assert!(matches!(err, TrialLoadError::Options { .. }) && err.to_string().contains("furlongs"));
    let bad = TrialOptions {
        rate_hz: Some(-1.0),
        ..options
    };
    assert!(Trial::read(&bytes, "maps.npy", &bad)
        .unwrap_err()
        .to_string()
        .contains("rate_hz"));
}

#[test]
fn an_unknown_file_names_the_formats_that_are_supported() {
    let err = Trial::read(b"hello", "notes.txt", &TrialOptions::default()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "notes.txt: unknown format; supported: .asf (Tekscan), .asc (pedar), .npy, .csv (stancelab), .stlb, .mot/.sto (OpenSim GRF), .trc, .c3d"
    );
}

#[test]
fn kinetics_add_to_a_pressure_trial_and_a_bad_file_leaves_it_unchanged() {
    let (asf, asf_name) = shared("tekscan_fscan_footpress/FrasP01R.asf");
    let mut trial = Trial::read(&asf, &asf_name, &TrialOptions::default()).unwrap();
    let (trc, trc_name) = shared("opensim_gait/gait2354_subject01/subject01_walk1.trc");
    trial.add_kinetics(&trc, &trc_name).unwrap();
    assert!(trial.summary().markers.is_some_and(|m| m.count > 10));
    let before = trial.summary().force_plates.len();
    assert!(
        trial
            .add_kinetics(&trc[..trc.len() / 50], &trc_name)
            .is_err()
            || trial.summary().markers.is_some()
    );
    assert!(
        trial.add_kinetics(&asf, &asf_name).is_err(),
        "pressure is not kinetics"
    );
    assert_eq!(trial.summary().force_plates.len(), before);
}

/// Cut points: the first bytes one by one, then fractions, then the last bytes.
fn cuts(len: usize) -> Vec<usize> {
    let mut cuts: Vec<usize> = (0..24).collect();
    cuts.extend((1..16).map(|k| len * k / 16));
    cuts.extend((1..8).map(|k| len.saturating_sub(k)));
    cuts.retain(|&c| c < len);
    cuts
}

#[test]
fn truncated_and_damaged_files_are_errors_or_trials_never_panics() {
    let (synthetic, _) = {
        let (trial, _) =
            stancelab_synth::synthesize(&stancelab_synth::TruthModel::healthy_default(), 5)
                .unwrap();
        (stancelab_trial::write_bundle(&trial).unwrap(), ())
    };
    let mut files = vec![(synthetic, "synthetic.stlb".to_owned())];
    for path in [
        "tekscan_fscan_footpress/FrasP01R.asf",
        "c3d_org_samples/Eb015pi.c3d",
        "opensim_gait/gait2354_subject01/subject01_walk1_grf.mot",
        "opensim_gait/gait2354_subject01/subject01_walk1.trc",
        "mun104_emed_template/MUN104R.csv",
    ] {
        files.push(shared(path));
    }
    files.push((npy(4, 3, 3, |i| (i % 5) as f64), "maps.npy".to_owned()));
    let npy_options = TrialOptions {
        pitch_mm: Some(stancelab_wasm::trial::PitchMm::Square(5.0)),
        rate_hz: Some(100.0),
        ..TrialOptions::default()
    };
    for (bytes, name) in &files {
        let options = if name.ends_with(".npy") {
            npy_options.clone()
        } else {
            TrialOptions::default()
        };
        for cut in cuts(bytes.len()) {
            if let Ok(trial) = Trial::read(&bytes[..cut], name, &options) {
                std::hint::black_box(trial.summary());
                // What reads may still be odd (a recording cut mid-stance): the session must
                // then refuse it with a message, or work. Fractions only: each costs a simulation.
                if cut >= bytes.len() / 4 && !trial.data().pressure.is_empty() {
                    let session = SessionCore::new(
                        trial.data(),
                        name,
                        &PrepareOptions::default(),
                        ModelConfig::default(),
                    );
                    if let Err(e) = session {
                        assert!(!e.to_string().is_empty());
                    }
                }
            }
        }
        // Flip one byte at a few places (a damaged download).
        for at in [8, bytes.len() / 3, bytes.len() / 2, bytes.len() - 2] {
            let mut damaged = bytes.clone();
            if let Some(b) = damaged.get_mut(at) {
                *b ^= 0x5a;
            }
            if let Ok(trial) = Trial::read(&damaged, name, &options) {
                std::hint::black_box(trial.summary());
            }
        }
    }
}

/// The keys of a JSON object, sorted.
fn keys(value: &serde_json::Value) -> Vec<&str> {
    let mut keys: Vec<&str> = value
        .as_object()
        .map(|o| o.keys().map(String::as_str).collect())
        .unwrap_or_default();
    keys.sort_unstable();
    keys
}

#[test]
fn info_has_the_keys_the_page_reads_and_no_per_frame_arrays() {
    let (asf, asf_name) = shared("tekscan_fscan_footpress/FrasP01R.asf");
    let mut trial = Trial::read(&asf, &asf_name, &TrialOptions::default()).unwrap();
    let (mot, mot_name) = shared("opensim_gait/gait2354_subject01/subject01_walk1_grf.mot");
    trial.add_kinetics(&mot, &mot_name).unwrap();
    let (trc, trc_name) = shared("opensim_gait/gait2354_subject01/subject01_walk1.trc");
    trial.add_kinetics(&trc, &trc_name).unwrap();
    let info = serde_json::to_value(trial.summary()).unwrap();
    assert_eq!(
        keys(&info),
        [
            "file",
            "footprints",
            "force_plates",
            "format",
            "frames",
            "markers",
            "pressure",
            "rate_hz",
            "subject"
        ]
    );
    assert_eq!(
        keys(&info["pressure"][0]),
        [
            "col_pitch_mm",
            "cols",
            "foot",
            "frames",
            "layout",
            "masked_cells",
            "original_units",
            "peak_total_force_n",
            "rate_hz",
            "row_pitch_mm",
            "rows",
            "sensor_area_mm2",
            "start_time_s"
        ]
    );
    // One footprint per stance of the insole, each a few numbers (no per-frame arrays).
    assert_eq!(
        keys(&info["footprints"][0]),
        [
            "cols",
            "region_mm",
            "rows",
            "shared_plate",
            "side",
            "side_from",
            "stance"
        ]
    );
    assert_eq!(
        keys(&info["force_plates"][0]),
        ["name", "peak_vertical_n", "rate_hz", "samples", "t0_s"]
    );
    assert_eq!(
        keys(&info["markers"]),
        ["count", "frames", "names", "rate_hz"]
    );
}
