//! `stancelab ankle`: JSON on standard output for the default stance and a user's curve, typed
//! errors with exit status 2 for bad input.

use std::path::PathBuf;
use std::process::Command;

fn shared() -> PathBuf {
    stancelab_testdata::shared_dir()
}

fn ankle(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stancelab"))
        .arg("ankle")
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn edem_and_dem_json_on_the_default_stance() {
    let (code, edem, err) = ankle(&["--model", "edem", "--json"]);
    assert_eq!(code, 0, "{err}");
    let (_, dem, _) = ankle(&["--model", "dem", "--json"]);
    let e: serde_json::Value = serde_json::from_str(&edem).expect("json");
    let d: serde_json::Value = serde_json::from_str(&dem).expect("json");
    assert_eq!(e["stance"]["points"].as_array().map(Vec::len), Some(65));
    assert_eq!(e["talar_triangles"], 7600);
    let area = |v: &serde_json::Value| v["stance"]["mean_contact_area_m2"].as_f64().expect("area");
    // Seed 002: EDEM's mean active area exceeds DEM's.
    assert!(area(&e) > area(&d), "{} vs {}", area(&e), area(&d));
}

#[test]
fn reads_the_papers_table_as_a_curve() {
    // The seven rows of seed 002 Table 1 as the user's curve.
    let table = shared().join("reference/edem_table1_ankle_stance.csv");
    let (code, out, err) = ankle(&["--curve", table.to_str().expect("utf-8"), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let points = v["stance"]["points"].as_array().expect("points");
    assert_eq!(points.len(), 7);
    // The 78 % row carries the largest load and so the highest peak.
    assert_eq!(v["stance"]["max_peak_stance_percent"], 78.0);
}

#[test]
fn bad_threshold_and_missing_file_are_errors() {
    let (code, _, err) = ankle(&["--threshold-mm", "1.0"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("leaves no springs") && err.contains("--threshold-mm"),
        "{err}"
    );
    let (code, _, err) = ankle(&["--curve", "/nonexistent/curve.csv"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read /nonexistent/curve.csv"), "{err}");
}
