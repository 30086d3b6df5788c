//! `stancelab export`: the results document of a synthetic trial reads back with the results
//! crate, carries the simulated force in its element pressures and the measured maps of the
//! stance, and bad input is an `error:` line with exit status 2.
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::path::PathBuf;
use std::process::{Command, Output};

use glam::DVec2;
use serde_json::Value;
use stancelab_core::geometry::ReliefMap;
use stancelab_pipeline::ModelConfig;
use stancelab_results::{read_document, ResultsDocument};

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("stancelab-export-document-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn stancelab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stancelab"))
        .args(args)
        .output()
        .unwrap()
}

fn synthetic_trial() -> PathBuf {
    synthetic_trial_named("trial")
}

/// A synthetic trial in its own file (tests run in parallel).
fn synthetic_trial_named(stem: &str) -> PathBuf {
    let trial = scratch(&format!("{stem}.stlb"));
    let truth = scratch(&format!("{stem}.truth.json"));
    let out = stancelab(&[
        "synth",
        "--seed",
        "7",
        "--out",
        trial.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    trial
}

#[test]
fn export_writes_a_version_1_document_of_the_simulated_stance() {
    let trial = synthetic_trial();
    let file = scratch("results.json");
    let out = stancelab(&[
        "export",
        trial.to_str().unwrap(),
        "--out",
        file.to_str().unwrap(),
        "--max-frames",
        "40",
        "--ankle",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: Value = serde_json::from_slice(&out.stdout).unwrap();
    let doc = read_document(&std::fs::read_to_string(&file).unwrap()).expect("reads back");
    assert_eq!(
        summary["bytes"].as_u64(),
        Some(std::fs::metadata(&file).unwrap().len())
    );
    assert_eq!((doc.format.as_str(), doc.version), ("stancelab-results", 1));
    assert_eq!(doc.model.name, "dem");
    assert!(doc.simulation.times_s.len() <= 40 && doc.simulation.times_s.len() >= 20);

    // Element pressure x area is the simulated vertical force (rounding: < 0.02 N).
    for (k, p) in doc.simulation.pressure_pa.iter().enumerate() {
        let fz: f64 = p
            .iter()
            .zip(&doc.sole.triangle_area_m2)
            .map(|(p, a)| p * a)
            .sum();
        let expected = doc.simulation.simulated.force_n[k][2];
        assert!(
            (fz - expected).abs() < 0.02 + 1e-9 * expected,
            "frame {k}: {fz} vs {expected}"
        );
    }
    // Load-driven: the simulation carries the measured vertical load it was driven with (the
    // solver's force tolerance is well under 1 N).
    let peak = doc
        .simulation
        .measured
        .force_n
        .iter()
        .map(|f| f[2])
        .fold(0.0, f64::max);
    assert!(
        peak > 300.0,
        "a walking stance carries body weight: {peak} N"
    );
    for (s, m) in doc
        .simulation
        .simulated
        .force_n
        .iter()
        .zip(&doc.simulation.measured.force_n)
    {
        assert!(
            (s[2] - m[2]).abs() < 1.0,
            "simulated {} N vs measured {} N",
            s[2],
            m[2]
        );
    }
    // The maps are the stance's measured frames on the measured grid.
    let stance = doc.trial.stance;
    assert_eq!(doc.maps.times_s.len(), stance.end - stance.first);
    assert!((doc.maps.times_s[0] - stance.start_s).abs() < 1e-9);
    let cells = doc.maps.grid.rows * doc.maps.grid.cols;
    assert!(doc
        .maps
        .measured_pa
        .iter()
        .chain(&doc.maps.simulated_pa)
        .all(|f| f.len() == cells));
    let names: Vec<&str> = doc.instants.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(names, ["IC", "LR", "MS", "PO"]);
    // The ankle view: 65 time points over this stance, pressures on every talar triangle.
    let ankle = doc.ankle.expect("--ankle adds the section");
    assert_eq!(ankle.times_s.len(), 65);
    assert!((ankle.times_s[64] - stance.end_s).abs() < 1e-9);
    assert!(ankle.pressure_pa.iter().flatten().any(|&p| p > 0.0));
}

#[test]
fn export_of_a_missing_trial_or_to_an_unwritable_path_is_an_error_line() {
    let out = stancelab(&["export", "/nonexistent/trial.stlb", "--out", "/tmp/x.json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: ") && err.contains("/nonexistent/trial.stlb"),
        "{err}"
    );

    let trial = synthetic_trial();
    let out = stancelab(&[
        "export",
        trial.to_str().unwrap(),
        "--out",
        "/nonexistent/dir/r.json",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: ") && err.contains("/nonexistent/dir/r.json"),
        "{err}"
    );
}

fn export(trial: &std::path::Path, out: &std::path::Path, extra: &[&str]) -> ResultsDocument {
    let mut args = vec![
        "export",
        trial.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--max-frames",
        "10",
    ];
    args.extend_from_slice(extra);
    let done = stancelab(&args);
    assert_eq!(
        done.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    read_document(&std::fs::read_to_string(out).unwrap()).expect("reads back")
}

#[test]
fn export_with_a_model_file_carries_its_relief_into_the_model_and_the_sole() {
    let trial = synthetic_trial_named("relief-trial");
    // A foot-sized raster (zero outside it) with the midfoot raised 3 mm.
    let mut relief =
        ReliefMap::covering(DVec2::new(0.0, -0.06), DVec2::new(0.28, 0.06), 0.01).unwrap();
    for i in 0..relief.heights_m.len() {
        let x = relief.node_m(i).x;
        relief.heights_m[i] = 0.003 * (-((x - 0.12) / 0.03).powi(2)).exp();
    }
    let model = ModelConfig {
        relief: Some(relief.clone()),
        ..ModelConfig::default()
    };
    let model_file = scratch("relief-model.json");
    std::fs::write(&model_file, serde_json::to_vec(&model).unwrap()).unwrap();

    let personal = export(
        &trial,
        &scratch("relief-results.json"),
        &["--model", model_file.to_str().unwrap()],
    );
    let generic = export(&trial, &scratch("generic-results.json"), &[]);
    let back: ModelConfig = serde_json::from_value(personal.model.config.clone()).unwrap();
    assert_eq!(
        back, model,
        "the document's model is the file's, relief included"
    );
    // The sole is the generic one raised by the relief (1e-15 m: one f64 addition).
    let pairs = personal
        .sole
        .positions_m
        .chunks_exact(3)
        .zip(generic.sole.positions_m.chunks_exact(3));
    let mut raised = 0;
    for (p, g) in pairs {
        let h = relief.height_m(DVec2::new(g[0], g[1]));
        assert!((p[2] - g[2] - h).abs() < 1e-15, "{p:?} vs {g:?}");
        raised += usize::from(h > 1e-3);
    }
    assert!(raised > 50, "{raised} vertices raised by more than 1 mm");

    // A model file and law options at once is refused, naming both.
    let out = stancelab(&[
        "export",
        trial.to_str().unwrap(),
        "--out",
        scratch("both.json").to_str().unwrap(),
        "--model",
        model_file.to_str().unwrap(),
        "--law",
        "neptune",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--model") && err.contains("not both"), "{err}");
}
