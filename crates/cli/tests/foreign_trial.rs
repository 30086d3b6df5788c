//! `stancelab import` and `stancelab diagnose` on a trial the project's model did not make: the
//! foreign generator's seed 100 with no hidden effect (`tests/peer/foreign`, written apart from
//! the model's code; its README says how the files were made), as a user would run them.
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

mod common;
use common::stancelab;
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    stancelab_testdata::workspace_dir()
        .join("tests/peer/foreign/fixtures/seed100_none")
        .join(name)
}

/// On this foot (another outline, relief and tissue than the model's) the parametric sole's
/// misfit passes for a geometry offset (named first there: 52.6 -> 37.7 kPa when this was
/// written); the personal relief, fitted without it, leaves it nothing (a 1 % gain), so it is
/// withdrawn and a trial with nothing hidden names nothing. The noise floor's share of the
/// frame peak comes back within 15 % of the generator's (0.0446 against 0.0480).
#[test]
fn an_offset_the_generic_sole_passed_for_is_withdrawn_on_the_personal_sole() {
    let dir = std::env::temp_dir().join(format!("stancelab-foreign-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bundle = dir.join("trial.stlb");
    let path = |p: &PathBuf| p.to_str().unwrap().to_string();
    let (code, _, err) = stancelab(&[
        "import",
        &path(&fixture("pressure.csv")),
        "--grf",
        &path(&fixture("grf.mot")),
        "--markers",
        &path(&fixture("markers.trc")),
        "--out",
        &path(&bundle),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = stancelab(&["diagnose", &path(&bundle), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let named: Vec<&str> = v["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["effect"].as_str().unwrap())
        .collect();
    assert!(
        named.is_empty(),
        "named {named:?} on a trial with nothing hidden"
    );
    let withdrawn = v["withdrawn"].as_array().unwrap();
    assert_eq!(withdrawn.len(), 1, "{withdrawn:?}");
    let w = &withdrawn[0];
    assert_eq!(w["effect"], "geometry-offset");
    let (before, after) = (
        w["error_before"].as_f64().unwrap(),
        w["error_after"].as_f64().unwrap(),
    );
    assert!(
        after < 0.9 * before,
        "named on the generic sole: {before} -> {after} kPa"
    );
    if let Some(gain) = w["on_personal_sole"]["relative_gain"].as_f64() {
        assert!(gain < 0.05, "{gain} on the personal sole");
    }
    assert!(v["personalised"]["model"]["relief"].is_object());
    assert!(v["final_model"]["effects"]["geometry_offset"].is_null());
    let truth: serde_json::Value =
        serde_json::from_slice(&std::fs::read(fixture("truth.json")).unwrap()).unwrap();
    let share = truth["sensor"]["noise_fraction_of_frame_peak"]
        .as_f64()
        .unwrap();
    let fitted = v["data_noise"]["frame_model"]["fraction_of_frame_peak"]
        .as_f64()
        .unwrap();
    assert!(
        (fitted / share - 1.0).abs() < 0.15,
        "{fitted} against {share}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
