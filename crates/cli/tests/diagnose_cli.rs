//! `stancelab calibrate` and `stancelab diagnose` on a synthetic trial written by
//! `stancelab synth` (healthy default: k = 1e7 Pa/m, c = 1 s/m, 2 kPa noise).
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::path::PathBuf;
use std::process::Command;

fn stancelab(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stancelab"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A synthetic trial in a scratch directory of this test process.
fn trial(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "stancelab-diagnose-cli-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let (out, truth) = (dir.join("trial.stlb"), dir.join("truth.json"));
    let (code, _, err) = stancelab(&[
        "synth",
        "--out",
        out.to_str().unwrap(),
        "--truth",
        truth.to_str().unwrap(),
        "--seed",
        "5",
    ]);
    assert_eq!(code, 0, "{err}");
    out
}

/// The fitted k and c come back within 2 % and 5 % of the truth (the truth's own model under
/// 2 kPa noise, see crates/diagnose/tests/calibrate_recovers_truth.rs), in the documented keys.
#[test]
fn calibrate_prints_the_fit() {
    let path = trial("calibrate");
    let (code, out, err) = stancelab(&[
        "calibrate",
        path.to_str().unwrap(),
        "--effects",
        "damping",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p = &v["calibration"]["parameters"];
    let k = p["stiffness_pa_per_m"]["value"].as_f64().unwrap();
    let c = p["damping.dissipation_s_per_m"]["value"].as_f64().unwrap();
    assert!((k / 1e7 - 1.0).abs() < 0.02, "k = {k}");
    assert!((c - 1.0).abs() < 0.05, "c = {c}");
    assert!(v["calibration"]["rmse_held_out_kpa"].as_f64().unwrap() < 2.0);
}

/// An unknown effect name is refused with the list of known ones, exit status 2.
#[test]
fn unknown_effect_is_an_error() {
    let path = trial("unknown");
    let (code, _, err) = stancelab(&["calibrate", path.to_str().unwrap(), "--effects", "stiction"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("unknown effect `stiction`") && err.contains("sensor-blur"),
        "{err}"
    );
}

/// The default trial hides damping: `diagnose` names it first, with the keys.
#[test]
fn diagnose_names_damping() {
    let path = trial("diagnose");
    let (code, out, err) = stancelab(&["diagnose", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["steps"][0]["effect"], "damping", "{}", v["steps"]);
    assert_eq!(v["no_missing_effect"], false);
    let (before, after) = (
        v["steps"][0]["error_before"].as_f64().unwrap(),
        v["steps"][0]["error_after"].as_f64().unwrap(),
    );
    assert!(after < 0.7 * before, "{before} -> {after}");
    assert!(v["final_model"]["law"].is_object() && v["comparison_after"]["instants"].is_array());
    // The naming rule's keys: the data's noise floor, the rule, and `unexplained` (null when the
    // residual left is at the floor).
    assert!(
        v["data_noise"]["floor_kpa"].as_f64().unwrap() > 0.0,
        "{}",
        v["data_noise"]
    );
    assert!(v["naming_rule"].is_string());
    assert!(v.get("unexplained").is_some());
    assert!(v["steps"][0]["evidence"]["refits"][0]["p_value"].is_number());
}

/// `--naming resampled` names the hidden damping too, with nothing left unexplained.
#[test]
fn diagnose_resampled_names_damping() {
    let path = trial("diagnose-resampled");
    let (code, out, err) = stancelab(&[
        "diagnose",
        path.to_str().unwrap(),
        "--json",
        "--naming",
        "resampled",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["naming_rule"], "resampled");
    assert_eq!(v["steps"][0]["effect"], "damping", "{}", v["steps"]);
    assert!(v["unexplained"].is_null(), "{}", v["unexplained"]);
}

/// The default sole is the personalised one: its calibration and fitted relief are in the
/// output, its held-out error is no worse than the generic sole's, and the final model carries
/// the relief; `--sole generic` leaves both out.
#[test]
fn diagnose_reports_the_personal_sole() {
    let path = trial("diagnose-sole");
    let (code, out, err) = stancelab(&["diagnose", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let personal = v["personalised"]["rmse_held_out_kpa"].as_f64().unwrap();
    let generic = v["base"]["rmse_held_out_kpa"].as_f64().unwrap();
    assert!(personal <= 1.01 * generic, "{personal} vs {generic}");
    let relief = &v["personalised"]["model"]["relief"];
    let (rows, cols) = (
        relief["rows"].as_u64().unwrap(),
        relief["cols"].as_u64().unwrap(),
    );
    assert_eq!(
        relief["heights_m"].as_array().unwrap().len() as u64,
        rows * cols
    );
    assert!(v["final_model"]["relief"].is_object());
    let (code, out, err) = stancelab(&[
        "diagnose",
        path.to_str().unwrap(),
        "--json",
        "--sole",
        "generic",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["personalised"].is_null());
    assert!(
        v["final_model"].get("relief").is_none(),
        "{}",
        v["final_model"]
    );
    assert_eq!(v["steps"][0]["effect"], "damping", "{}", v["steps"]);
}
