//! `stancelab calibrate` and `stancelab diagnose` on a synthetic trial written by
//! `stancelab synth` (healthy default: k = 1e7 Pa/m, c = 1 s/m, 2 kPa noise).
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

mod common;
use common::stancelab;
use std::path::PathBuf;

/// A synthetic trial in a scratch directory of this test process.
fn trial(name: &str) -> PathBuf {
    trial_hiding(name, None, None)
}

/// A synthetic trial of the truth `model` (a `TruthModel` JSON; default: the healthy default)
/// whose simulation hides `hidden` (a `HiddenEffects` JSON).
fn trial_hiding(
    name: &str,
    model: Option<&serde_json::Value>,
    hidden: Option<&serde_json::Value>,
) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "stancelab-diagnose-cli-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let (out, truth) = (dir.join("trial.stlb"), dir.join("truth.json"));
    let mut args = vec![
        "synth".to_string(),
        "--out".into(),
        out.to_str().unwrap().into(),
        "--truth".into(),
        truth.to_str().unwrap().into(),
        "--seed".into(),
        "5".into(),
    ];
    if let Some(model) = model {
        let path = dir.join("model.json");
        std::fs::write(&path, model.to_string()).unwrap();
        args.extend(["--model".into(), path.to_str().unwrap().into()]);
    }
    if let Some(hidden) = hidden {
        let path = dir.join("hidden.json");
        std::fs::write(&path, hidden.to_string()).unwrap();
        args.extend(["--hidden".into(), path.to_str().unwrap().into()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = stancelab(&args);
    assert_eq!(code, 0, "{err}");
    if let Some(hidden) = hidden {
        let truth: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&truth).unwrap()).unwrap();
        assert_eq!(&truth["hidden"]["relief"], &hidden["relief"]);
    }
    out
}

/// A plantar relief for the default subject (right foot, 284 x 106 mm) in the `HiddenEffects`
/// JSON: a higher medial arch, a lower first head and hallux, higher lateral heads (Gaussian
/// bumps of SD 14 mm on a 4 mm raster).
fn hidden_relief() -> serde_json::Value {
    let (length, width, pitch) = (0.284_f64, 0.106_f64, 0.004_f64);
    let bumps = [
        (0.45, 0.25, 0.004),
        (0.72, 0.27, -0.002),
        (0.90, 0.23, -0.002),
        (0.66, -0.40, 0.0015),
    ];
    let origin = [0.0, -0.6 * width];
    let cols = (length / pitch).ceil() as usize + 1;
    let rows = (1.2 * width / pitch).ceil() as usize + 1;
    let sd = 0.05 * length;
    let mut heights = Vec::with_capacity(rows * cols);
    for r in 0..rows {
        for c in 0..cols {
            let (x, y) = (origin[0] + c as f64 * pitch, origin[1] + r as f64 * pitch);
            let h: f64 = bumps
                .iter()
                .map(|(u, v, h)| {
                    let (dx, dy) = (x - u * length, y - v * width);
                    h * (-(dx * dx + dy * dy) / (2.0 * sd * sd)).exp()
                })
                .sum();
            heights.push(h);
        }
    }
    serde_json::json!({
        "relief": {
            "origin_m": origin,
            "pitch_m": pitch,
            "cols": cols,
            "rows": rows,
            "heights_m": heights,
        }
    })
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

/// Without `--model`, k starts from the data (the contact area of the most loaded frame) and
/// the fit converges to the truth; the result says it converged.
#[test]
fn calibrate_from_the_data_converges_and_says_so() {
    let path = trial("data-start");
    let (code, out, err) = stancelab(&["calibrate", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &v["calibration"];
    assert_eq!(c["converged"], true, "{c}");
    let k = c["parameters"]["stiffness_pa_per_m"]["value"]
        .as_f64()
        .unwrap();
    assert!((k / 1e7 - 1.0).abs() < 0.1, "k = {k}");
    assert!(
        c["parameters"]["stiffness_pa_per_m"]["standard_error"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

/// A fit cut short by the iteration limit is printed with `"converged": false` and the
/// reason, and the command exits with status 3 and one line on standard error.
#[test]
fn calibrate_that_does_not_converge_exits_with_status_3() {
    let path = trial("far-start");
    let model = path.with_file_name("far.json");
    let far = serde_json::json!({
        "law": { "kind": "linear", "stiffness_pa_per_m": 1e5, "dissipation_s_per_m": 0.0 },
        "friction": { "kind": "none" }
    });
    std::fs::write(&model, far.to_string()).unwrap();
    let (code, out, err) = stancelab(&[
        "calibrate",
        path.to_str().unwrap(),
        "--model",
        model.to_str().unwrap(),
        "--max-iterations",
        "1",
        "--json",
    ]);
    assert_eq!(code, 3, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["calibration"]["converged"], false);
    assert!(
        v["calibration"]["stop"]
            .as_str()
            .unwrap()
            .contains("iteration limit"),
        "{}",
        v["calibration"]
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("did not converge"), "{err}");
}

/// A model start three decades from the optimum and one a decade beyond it on the other side
/// end at the data start's k (within 1 %), converged: the model's k joins the data's scan
/// and does not trap the fit.
#[test]
fn calibrate_from_far_model_starts_finds_the_data_start_k() {
    let path = trial("far-model-starts");
    let k_of = |args: &[&str]| {
        let (code, out, err) = stancelab(args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["calibration"]["converged"], true, "{}", v["calibration"]);
        v["calibration"]["parameters"]["stiffness_pa_per_m"]["value"]
            .as_f64()
            .unwrap()
    };
    let from_data = k_of(&["calibrate", path.to_str().unwrap(), "--json"]);
    for start in [1e4, 1e8] {
        let model = path.with_file_name(format!("start-{start}.json"));
        let m = serde_json::json!({
            "law": { "kind": "linear", "stiffness_pa_per_m": start, "dissipation_s_per_m": 0.0 },
            "friction": { "kind": "none" }
        });
        std::fs::write(&model, m.to_string()).unwrap();
        let k = k_of(&[
            "calibrate",
            path.to_str().unwrap(),
            "--model",
            model.to_str().unwrap(),
            "--json",
        ]);
        assert!(
            (k / from_data - 1.0).abs() < 0.01,
            "start {start}: k {k} vs {from_data}"
        );
    }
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
    // How the noise follows the frame's peak, and the effects withdrawn on the personal sole.
    let model = &v["data_noise"]["frame_model"];
    assert!(
        model["constant_kpa"].as_f64().unwrap() >= 0.0
            && model["fraction_of_frame_peak"].as_f64().unwrap() >= 0.0,
        "{model}"
    );
    assert!(v["withdrawn"].is_array());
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

/// On an undamped foot whose relief is not the parametric sole's, the default (personalised)
/// sole fits a relief: its calibration and relief are in the output, its held-out error is at
/// most 70 % of the generic sole's (47 % when this was written), and the final model carries
/// the relief; `--sole generic` leaves both out and starts from the same generic fit.
#[test]
fn diagnose_reports_the_personal_sole() {
    let truth = trial("diagnose-sole-truth").with_file_name("truth.json");
    let mut model = serde_json::from_slice::<serde_json::Value>(&std::fs::read(truth).unwrap())
        .unwrap()["model"]
        .clone();
    model["law"]["dissipation_s_per_m"] = 0.0.into();
    let path = trial_hiding("diagnose-sole", Some(&model), Some(&hidden_relief()));
    let (code, out, err) = stancelab(&["diagnose", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let personal = v["personalised"]["rmse_held_out_kpa"].as_f64().unwrap();
    let generic = v["base"]["rmse_held_out_kpa"].as_f64().unwrap();
    assert!(personal <= 0.7 * generic, "{personal} vs {generic}");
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
    let g = v["base"]["rmse_held_out_kpa"].as_f64().unwrap();
    assert!((g - generic).abs() <= 1e-9 * generic, "{g} vs {generic}");
}

/// On a damped foot with a hidden relief (the healthy default's 1 s/m) the catalogue names
/// nothing on the parametric sole; the personal relief lowers the held-out error and is kept,
/// and from it the damping is named, with c within 5 % of the truth's 1 s/m (1.002 when this
/// was written) and k within 5 % of its 1e7 Pa/m.
#[test]
fn diagnose_fits_the_relief_and_then_names_the_damping_it_hid() {
    let path = trial_hiding("diagnose-sole-damped", None, Some(&hidden_relief()));
    let (code, out, err) = stancelab(&["diagnose", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let generic = v["base"]["rmse_held_out_kpa"].as_f64().unwrap();
    let personal = &v["personalised"];
    assert!(personal["model"]["relief"].is_object(), "{personal}");
    let held = personal["rmse_held_out_kpa"].as_f64().unwrap();
    assert!(held < generic, "personal {held} vs generic {generic}");
    assert!(
        v["final_model"]["relief"].is_object(),
        "{}",
        v["final_model"]
    );
    let steps = v["steps"].as_array().unwrap();
    assert_eq!(steps[0]["effect"], "damping", "{}", v["steps"]);
    let c = steps[0]["parameters"]["damping.dissipation_s_per_m"]["value"]
        .as_f64()
        .unwrap();
    let k = steps[0]["parameters"]["stiffness_pa_per_m"]["value"]
        .as_f64()
        .unwrap();
    assert!((c - 1.0).abs() < 0.05, "c = {c} s/m");
    assert!((k / 1e7 - 1.0).abs() < 0.05, "k = {k} Pa/m");
    let last = v["final_calibration"]["rmse_held_out_kpa"]
        .as_f64()
        .unwrap();
    assert!(last < 0.6 * generic, "final {last} vs generic {generic}");
}
