//! `stancelab info` and `stancelab import` on the real files of `shared/data/real` (see
//! SOURCES.md there), an import round trip, and bad inputs (exit 2 naming the file).
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

mod common;
use common::stancelab;
use std::path::PathBuf;

use serde_json::Value;

fn real(relative: &str) -> PathBuf {
    stancelab_testdata::shared_path(&format!("data/real/{relative}"))
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("stancelab-info-and-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = stancelab(args);
    assert_eq!(code, 0, "stancelab {args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

const FSCAN: &str = "tekscan_fscan_footpress/FrasP01R.asf";

#[test]
fn info_on_the_tekscan_file() {
    let path = real(FSCAN);
    let d = json(&["info", path.to_str().unwrap(), "--json"]);
    assert_eq!(d["format"], "tekscan_asf");
    assert_eq!(d["frames"], 205);
    let p = &d["pressure"][0];
    assert_eq!(
        (p["rows"].as_u64(), p["cols"].as_u64()),
        (Some(60), Some(21))
    );
    // The header's 0.508 cm row and column spacing.
    for key in ["row_pitch_mm", "col_pitch_mm"] {
        assert!(
            (p[key].as_f64().unwrap() - 5.08).abs() < 1e-9,
            "{key}: {}",
            p[key]
        );
    }
    let total = numbers(&d["total_force_n"]);
    assert_eq!(total.len(), 205);
    // SOURCES.md: the right insole's total load peaks between 706 and 784 N over its stances.
    let peak = max(&total);
    assert!((706.0..=784.0).contains(&peak), "peak total load {peak} N");
    // A walking recording of several steps: more than one stance found.
    assert!(
        d["stances"].as_array().unwrap().len() >= 2,
        "{}",
        d["stances"]
    );
}

#[test]
fn info_on_the_opensim_grf_and_a_c3d() {
    let mot = real("opensim_gait/gait2354_subject01/subject01_walk1_grf.mot");
    let d = json(&["info", mot.to_str().unwrap()]);
    assert_eq!(d["format"], "opensim_mot");
    let plates = d["force_plates"].as_array().unwrap();
    assert_eq!(plates.len(), 2, "one plate per foot");
    for plate in plates {
        let fz = numbers(&plate["total_force_n"]);
        assert_eq!(fz.len() as u64, plate["samples"].as_u64().unwrap());
        // An adult's walking vertical force peaks at 1.0-1.3 body weights: 600-1000 N.
        assert!((600.0..1000.0).contains(&max(&fz)), "{}", max(&fz));
        assert!(!plate["stances"].as_array().unwrap().is_empty());
    }
    let c3d = real("c3d_org_samples/Eb015pi.c3d");
    let d = json(&["info", c3d.to_str().unwrap()]);
    assert_eq!(d["format"], "c3d");
    assert_eq!(d["force_plates"].as_array().unwrap().len(), 2);
    assert_eq!(d["markers"]["count"], 26);
    let fz = numbers(&d["total_force_n"]);
    assert_eq!(
        fz.len() as u64,
        d["force_plates"][0]["samples"].as_u64().unwrap()
    );
    assert!((600.0..1100.0).contains(&max(&fz)), "{}", max(&fz));
}

#[test]
fn import_then_info_round_trips() {
    let asf = real(FSCAN);
    let out = scratch("fscan.stlb");
    let mot = real("opensim_gait/gait2354_subject01/subject01_walk1_grf.mot");
    let trc = real("opensim_gait/gait2354_subject01/subject01_walk1.trc");
    let summary = json(&[
        "import",
        asf.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--grf",
        mot.to_str().unwrap(),
        "--markers",
        trc.to_str().unwrap(),
    ]);
    assert_eq!(summary["pressure_frames"][0], 205);
    assert_eq!(summary["force_plates"], 2);
    let bytes = std::fs::metadata(&out).unwrap().len();
    assert_eq!(summary["bytes"].as_u64(), Some(bytes));
    let original = json(&["info", asf.to_str().unwrap()]);
    let bundled = json(&["info", out.to_str().unwrap()]);
    assert_eq!(bundled["format"], "stancelab_bundle");
    for key in [
        "rows",
        "cols",
        "frames",
        "masked_cells",
        "row_pitch_mm",
        "sensor_area_mm2",
    ] {
        assert_eq!(
            bundled["pressure"][0][key], original["pressure"][0][key],
            "{key}"
        );
    }
    // The bundle stores the same f32 frames, so the totals agree exactly.
    assert_eq!(bundled["total_force_n"], original["total_force_n"]);
    assert_eq!(bundled["force_plates"].as_array().unwrap().len(), 2);
    assert_eq!(bundled["markers"]["right_foot"]["heel"], "R.Heel");
}

fn assert_error(args: &[&str], needle: &str) {
    let (code, _, err) = stancelab(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(
        err.starts_with("error: ") && !err.contains("panicked"),
        "{err}"
    );
    assert!(err.contains(needle), "expected `{needle}` in: {err}");
}

#[test]
fn bad_inputs_exit_2_naming_the_file() {
    let bytes = std::fs::read(real(FSCAN)).unwrap();
    let truncated = scratch("truncated.asf");
    std::fs::write(&truncated, &bytes[..bytes.len() / 3]).unwrap();
    assert_error(&["info", truncated.to_str().unwrap()], "truncated.asf");
    let unknown = scratch("mystery.xyz");
    std::fs::write(&unknown, b"hello\n1 2 3\n").unwrap();
    assert_error(&["info", unknown.to_str().unwrap()], "mystery.xyz");
    let garbage = scratch("garbage.stlb");
    std::fs::write(&garbage, b"STLB\x00\x01garbage").unwrap();
    assert_error(&["compare", garbage.to_str().unwrap()], "garbage.stlb");
    let npy = scratch("frames.npy");
    std::fs::write(&npy, b"\x93NUMPY\x01\x00").unwrap();
    assert_error(
        &["import", npy.to_str().unwrap(), "--out", "x.stlb"],
        "--pitch-mm",
    );
}
