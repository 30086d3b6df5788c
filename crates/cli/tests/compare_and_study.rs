//! `stancelab synth` then `stancelab compare`: with the truth's own law and stiffness the peak
//! errors are near zero; with a 3x stiffer model they are not. `stancelab study` over a small
//! synthetic cohort prints seed 000's Table 2 layout.
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "stancelab-compare-and-study-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn json(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_stancelab"))
        .args(args)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stancelab {args:?}: {err}");
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Writes the default synthetic trial; returns its path and the truth's linear law (k, c).
fn synthetic_trial() -> (PathBuf, f64, f64) {
    let trial = scratch("default.stlb");
    let truth = scratch("default_truth.json");
    let summary = json(&[
        "synth",
        "--seed",
        "3",
        "--out",
        trial.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
    ]);
    assert!(summary["frames"].as_u64().unwrap() > 40, "{summary}");
    let truth: Value = serde_json::from_slice(&std::fs::read(&truth).unwrap()).unwrap();
    let law = &truth["model"]["law"];
    assert_eq!(law["kind"], "linear", "{law}");
    let k = law["stiffness_pa_per_m"].as_f64().unwrap();
    let c = law["dissipation_s_per_m"].as_f64().unwrap();
    (trial, k, c)
}

fn compare(trial: &Path, k: f64, c: f64) -> Value {
    json(&[
        "compare",
        trial.to_str().unwrap(),
        "--law",
        "dem",
        "--stiffness",
        &k.to_string(),
        "--dissipation",
        &c.to_string(),
        "--json",
    ])
}

/// Largest |peak error| (% of the area's largest measured peak) over the instants of `area`
/// (`None`: every area).
fn max_abs_peak_error(c: &Value, area: Option<&str>) -> f64 {
    c["comparison"]["instants"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| area.is_none_or(|a| m["area"] == a))
        .filter_map(|m| m["peak_error_pct"].as_f64())
        .map(f64::abs)
        .fold(0.0, f64::max)
}

#[test]
fn the_truth_model_reproduces_its_trial_and_a_stiffer_one_does_not() {
    let (trial, k, c) = synthetic_trial();
    let same = compare(&trial, k, c);
    assert_eq!(same["drive"], "force_plate");
    assert_eq!(same["registration"], "markers");
    assert_eq!(same["comparison"]["instants"].as_array().unwrap().len(), 16);
    // Tolerances. The measured maps went through the emed-like sensor (2 kPa noise SD, 5 kPa
    // threshold, f32 storage); the simulation is noiseless. A peak is the largest of hundreds of
    // cells, so noise lifts a measured peak by up to ~4 SD = 8 kPa, and an area the simulation
    // leaves unloaded reads up to that much: 8 kPa of a ~240 kPa area peak is 3.3 %. Hence 5 %
    // for every area and instant; the whole-foot peaks are high loads where the noise is < 1 %
    // of the peak, hence 2 % there.
    let all = max_abs_peak_error(&same, None);
    let foot = max_abs_peak_error(&same, Some("foot"));
    assert!(all < 5.0, "truth model: largest peak error {all} %");
    assert!(
        foot < 2.0,
        "truth model: largest whole-foot peak error {foot} %"
    );
    // The plate drives the solver to the measured load: vertical force RMSE under 1 % of peak.
    let rmse = same["comparison"]["vertical_force_rmse_pct"]
        .as_f64()
        .unwrap();
    assert!(rmse < 1.0, "force RMSE {rmse} %");
    // CoP path: the same loads on the same foot, within 2 mm on average (a 5 mm grid).
    let cop = same["comparison"]["cop"]["mean_mm"].as_f64().unwrap();
    assert!(cop < 2.0, "CoP path error {cop} mm");

    // Three times the stiffness: the same load on a third of the indentation concentrates
    // pressure; the whole-foot peak errors must grow well beyond the truth's.
    let stiff = compare(&trial, 3.0 * k, c);
    let stiff_foot = max_abs_peak_error(&stiff, Some("foot"));
    assert!(
        stiff_foot > 15.0,
        "3x stiffer: whole-foot peak error only {stiff_foot} %"
    );
    assert!(stiff_foot > 5.0 * foot, "{stiff_foot} vs truth {foot}");
    // A stiffer model overestimates the whole-foot peak at loading response and push-off.
    for m in stiff["comparison"]["instants"].as_array().unwrap() {
        if m["area"] == "foot" && (m["instant"] == "LR" || m["instant"] == "PO") {
            assert!(m["peak_error_pct"].as_f64().unwrap() > 10.0, "{m}");
        }
    }
}

#[test]
fn study_over_a_small_cohort_prints_table_2() {
    let dir = scratch("cohort");
    let made = json(&[
        "synth",
        "--cohort",
        dir.to_str().unwrap(),
        "--healthy",
        "2",
        "--diabetic",
        "2",
        "--seed",
        "11",
    ]);
    assert_eq!(made["subjects"].as_array().unwrap().len(), 4);
    assert!(dir.join("subject_04.stlb").exists() && dir.join("truth/subject_04.json").exists());
    let d = json(&["study", dir.to_str().unwrap(), "--json"]);
    assert_eq!(d["model"], "dem");
    assert_eq!(d["subjects"].as_array().unwrap().len(), 4);
    let table = &d["table2"];
    assert_eq!(table["groups"], serde_json::json!(["HS", "DNS"]));
    assert_eq!(table["models"], serde_json::json!(["dem"]));
    // 4 areas x 4 instants, each with a column per group holding mean <= max and min <= mean.
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 16);
    for row in rows {
        let columns = row["columns"].as_array().unwrap();
        assert_eq!(columns.len(), 2, "{row}");
        for col in columns {
            let (lo, mean, hi) = (
                col["min_pct"].as_f64().unwrap(),
                col["mean_pct"].as_f64().unwrap(),
                col["max_pct"].as_f64().unwrap(),
            );
            assert!(0.0 <= lo && lo <= mean && mean <= hi, "{col}");
            assert_eq!(col["count"], 2);
        }
    }
    assert_eq!(table["average"].as_array().unwrap().len(), 2);
    assert!(!d["error_boxes"].as_array().unwrap().is_empty());
    for key in ["simulated_vs_measured", "between_models", "between_groups"] {
        assert!(d["tests"][key].is_array(), "{key}");
    }
    assert!(!d["tests"]["between_groups"].as_array().unwrap().is_empty());
    assert_eq!(d["records"].as_array().unwrap().len(), 64);
}

#[test]
fn a_pressure_only_trial_is_driven_by_its_own_total_load() {
    let asf = stancelab_testdata::shared_path("data/real/tekscan_fscan_footpress/FrasP01R.asf");
    let trial = scratch("fscan.stlb");
    json(&[
        "import",
        asf.to_str().unwrap(),
        "--out",
        trial.to_str().unwrap(),
    ]);
    let d = json(&["compare", trial.to_str().unwrap(), "--json"]);
    // No plate, no markers: the maps' total load and load centroid drive the solver, the
    // footprint registers the foot.
    assert_eq!(d["drive"], "pressure");
    assert_eq!(d["registration"], "footprint");
    let c = &d["comparison"];
    // The load-driven solver matches the vertical load it is given (its tolerance is relative,
    // ~1e-3); what remains is the grid's load falling outside the measured sensor mask and the
    // sensel area differing from the pitch product: under 5 % of the peak.
    let rmse = c["vertical_force_rmse_pct"].as_f64().unwrap();
    assert!(rmse < 5.0, "force RMSE {rmse} %");
    // It also matches the centre of pressure, so the two paths lie within a cell (5.08 mm).
    let cop = c["cop"]["mean_mm"].as_f64().unwrap();
    assert!(cop < 5.08, "CoP path error {cop} mm");
    assert!(c["cop"]["frames_compared"].as_u64().unwrap() > 10);
    // The footprint gives an adult foot: 200-320 mm long.
    let length = c["foot_length_mm"].as_f64().unwrap();
    assert!((200.0..320.0).contains(&length), "{length}");

    // A plate of another recording (OpenSim's lab, no placement of this insole) is not used
    // to drive it, and the output says why.
    let mot = stancelab_testdata::shared_path(
        "data/real/opensim_gait/gait2354_subject01/subject01_walk1_grf.mot",
    );
    let mixed = scratch("fscan_with_plate.stlb");
    json(&[
        "import",
        asf.to_str().unwrap(),
        "--grf",
        mot.to_str().unwrap(),
        "--out",
        mixed.to_str().unwrap(),
    ]);
    let d = json(&["compare", mixed.to_str().unwrap(), "--json"]);
    assert_eq!(d["drive"], "pressure");
    let notes = d["notes"].as_array().unwrap();
    assert!(
        notes
            .iter()
            .any(|n| n.as_str().unwrap().contains("ground_force")),
        "{notes:?}"
    );
}

/// `--side` names the foot; the notes say what the footprint's cues read, and a mirrored sole
/// puts the right foot's peaks on the wrong side.
#[test]
fn the_side_given_is_simulated_and_the_notes_say_whether_the_footprint_agrees() {
    let (trial, _, _) = synthetic_trial();
    let path = trial.to_str().unwrap();
    let right = json(&["compare", path, "--side", "right", "--json"]);
    let left = json(&["compare", path, "--side", "left", "--json"]);
    let note = |v: &Value, side: &str| {
        v["notes"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(Value::as_str)
            .find(|n| n.starts_with(&format!("the {side} foot, as set")))
            .map(str::to_owned)
    };
    assert!(note(&right, "right").unwrap().ends_with("(they agree)"));
    assert!(note(&left, "left").unwrap().ends_with("(they disagree)"));
    // The whole foot's peak lands on the other side of the foot: its medio-lateral error
    // (% of foot width, summed over the instants) grows many times.
    let ml = |v: &Value| -> f64 {
        v["comparison"]["instants"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| m["area"] == "foot")
            .filter_map(|m| m["ml_error_pct"].as_f64())
            .map(f64::abs)
            .sum()
    };
    assert!(
        ml(&left) > 5.0 * ml(&right),
        "{} vs {}",
        ml(&left),
        ml(&right)
    );
}
