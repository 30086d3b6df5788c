//! stancelab's linear law against OpenSim 4.6's ElasticFoundationForce on the same closed mesh
//! and poses. The reference numbers were made by tests/peer/opensim/make_golden.py (see the
//! README there); this test runs the CLI exactly as a user would.
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn repo() -> PathBuf {
    stancelab_testdata::workspace_dir()
}

fn golden() -> Value {
    let path = repo().join("tests/peer/opensim/golden_rocking.json");
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn run_contact(extra: &[&str]) -> Value {
    let peer = repo().join("tests/peer/opensim");
    let out = Command::new(env!("CARGO_BIN_EXE_stancelab"))
        .arg("contact")
        .arg("--mesh")
        .arg(peer.join("test_body.obj"))
        .arg("--poses")
        .arg(peer.join("rocking_poses.csv"))
        .args(["--law", "dem"])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    ]
}

/// Compares every frame: force relative to the frame's vertical force, free moment relative to
/// |F| x 0.1 m, centre of pressure in metres. OpenSim evaluates the same sums in another order,
/// so agreement is to round-off: 1e-9 leaves six orders of margin over the 1e-14 seen.
fn compare(case: &str, ours: &Value) {
    let reference = &golden()["cases"][case];
    let theirs = reference["frames"].as_array().unwrap();
    let mine = ours["frames"].as_array().unwrap();
    assert_eq!(mine.len(), theirs.len());
    let mut loaded = 0;
    for (a, b) in mine.iter().zip(theirs) {
        assert!((a["t"].as_f64().unwrap() - b["t"].as_f64().unwrap()).abs() < 1e-12);
        let (fa, fb) = (vec3(&a["force"]), vec3(&b["force"]));
        let scale = fb[2].abs().max(1.0);
        for k in 0..3 {
            assert!(
                (fa[k] - fb[k]).abs() < 1e-9 * scale,
                "{case} t={}: {fa:?} vs {fb:?}",
                a["t"]
            );
        }
        let moment_scale = scale * 0.1;
        let (ma, mb) = (
            a["free_moment"].as_f64().unwrap(),
            b["free_moment"].as_f64().unwrap(),
        );
        assert!(
            (ma - mb).abs() < 1e-9 * moment_scale,
            "{case}: free moment {ma} vs {mb}"
        );
        match (a["cop"].is_null(), b["cop"].is_null()) {
            (true, true) => {}
            (false, false) => {
                loaded += 1;
                let (ca, cb) = (vec3(&a["cop"]), vec3(&b["cop"]));
                for k in 0..3 {
                    assert!((ca[k] - cb[k]).abs() < 1e-9, "{case}: cop {ca:?} vs {cb:?}");
                }
            }
            _ => panic!(
                "{case} t={}: one side has a centre of pressure, the other not",
                a["t"]
            ),
        }
    }
    // The stance must actually load the body in most frames for this to mean anything.
    assert!(loaded > 100, "{case}: only {loaded} loaded frames");
}

#[test]
fn elastic_case_matches_opensim() {
    let ours = run_contact(&["--stiffness", "2e7", "--dissipation", "0"]);
    compare("elastic", &ours);
}

#[test]
fn damped_friction_case_matches_opensim() {
    let ours = run_contact(&[
        "--stiffness",
        "2e7",
        "--dissipation",
        "0.5",
        "--friction",
        "stribeck",
        "--static-friction",
        "0.8",
        "--dynamic-friction",
        "0.6",
        "--viscous-friction",
        "0.5",
        "--transition-velocity",
        "0.01",
    ]);
    compare("damped_friction", &ours);
}
