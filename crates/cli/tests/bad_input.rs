//! Bad input to the CLI: a clear error on standard error naming the file, line or element and
//! the fix, exit status 2, never a panic.
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

mod common;
use common::stancelab as run;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    stancelab_testdata::workspace_dir()
}

fn scratch(name: &str, contents: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stancelab-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

/// Runs `stancelab contact` and returns (exit code, stderr).
fn contact(mesh: &Path, poses: &Path, extra: &[&str]) -> (i32, String) {
    let (mesh, poses) = (mesh.to_string_lossy(), poses.to_string_lossy());
    let mut args = vec![
        "contact",
        "--mesh",
        mesh.as_ref(),
        "--poses",
        poses.as_ref(),
    ];
    args.extend_from_slice(extra);
    let (code, _, err) = run(&args);
    (code, err)
}

fn good_mesh() -> PathBuf {
    repo().join("tests/peer/opensim/test_body.obj")
}

fn good_poses() -> PathBuf {
    repo().join("tests/peer/opensim/rocking_poses.csv")
}

fn assert_error(code: i32, stderr: &str, needles: &[&str]) {
    assert_eq!(code, 2, "exit status; stderr: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "expected `{n}` in: {stderr}");
    }
}

#[test]
fn empty_mesh() {
    let mesh = scratch("empty.obj", b"# nothing here\n");
    let (code, err) = contact(&mesh, &good_poses(), &[]);
    assert_error(code, &err, &["empty.obj"]);
}

#[test]
fn non_manifold_mesh_names_the_edge() {
    // Three triangles on one edge (vertices 1 and 2).
    let obj =
        b"v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.1 0.1 0\nv 0.05 0.05 0.1\nf 1 2 3\nf 2 4 3\nf 2 5 3\n";
    let mesh = scratch("fan.obj", obj);
    let (code, err) = contact(&mesh, &good_poses(), &[]);
    assert_error(code, &err, &["fan.obj", "non-manifold"]);
}

#[test]
fn zero_area_triangle_names_the_face() {
    let obj = b"v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.2 0 0\nf 1 2 3\nf 1 2 4\n";
    let mesh = scratch("flat.obj", obj);
    let (code, err) = contact(&mesh, &good_poses(), &[]);
    assert_error(code, &err, &["flat.obj", "line 6"]);
}

#[test]
fn mesh_in_millimetres_read_as_metres_is_caught() {
    let text = std::fs::read_to_string(good_mesh()).unwrap();
    let scaled: String = text
        .lines()
        .map(|l| match l.strip_prefix("v ") {
            Some(rest) => {
                let v: Vec<String> = rest
                    .split_whitespace()
                    .map(|x| (x.parse::<f64>().unwrap() * 1000.0).to_string())
                    .collect();
                format!("v {}\n", v.join(" "))
            }
            None if l.starts_with('#') => String::new(),
            None => format!("{l}\n"),
        })
        .collect();
    let mesh = scratch("body_mm.obj", scaled.as_bytes());
    let (code, err) = contact(&mesh, &good_poses(), &["--units", "m"]);
    assert_error(code, &err, &["body_mm.obj", "--units mm"]);
    // Left to detect the unit, the same file is read as millimetres and simulated.
    let (code, err) = contact(&mesh, &good_poses(), &[]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn pose_file_with_missing_columns() {
    let poses = scratch("short.csv", b"t,x,y,z,qw\n0,0,0,0,1\n");
    let (code, err) = contact(&good_mesh(), &poses, &[]);
    assert_error(code, &err, &["short.csv", "qx"]);
}

#[test]
fn nan_and_infinite_poses_name_the_line() {
    let poses = scratch(
        "nan.csv",
        b"t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.01,0,NaN,0,1,0,0,0\n",
    );
    let (code, err) = contact(&good_mesh(), &poses, &[]);
    assert_error(code, &err, &["nan.csv", "line 3"]);
    let poses = scratch("inf.csv", b"t,x,y,z,qw,qx,qy,qz\n0,0,0,inf,1,0,0,0\n");
    let (code, err) = contact(&good_mesh(), &poses, &[]);
    assert_error(code, &err, &["inf.csv", "line 2"]);
}

#[test]
fn non_unit_quaternion_names_the_line_and_norm() {
    let poses = scratch(
        "quat.csv",
        b"t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.01,0,0,0,2,0,0,0\n",
    );
    let (code, err) = contact(&good_mesh(), &poses, &[]);
    assert_error(code, &err, &["quat.csv", "line 3", "2"]);
}

#[test]
fn bad_law_parameters_say_what_is_allowed() {
    let (code, err) = contact(&good_mesh(), &good_poses(), &["--stiffness=-5"]);
    assert_error(code, &err, &["stiffness", "1e2 to 1e14 Pa/m"]);
    let (code, err) = contact(
        &good_mesh(),
        &good_poses(),
        &["--law", "neptune", "--c3", "100"],
    );
    assert_error(code, &err, &["c3", "dissipate"]);
    let (code, err) = contact(
        &good_mesh(),
        &good_poses(),
        &["--law", "hyperelastic", "--tissue", "seed001"],
    );
    assert_error(code, &err, &["lose", "stability"]);
}

#[test]
fn missing_file() {
    let (code, err) = contact(Path::new("/nonexistent/foot.stl"), &good_poses(), &[]);
    assert_error(code, &err, &["/nonexistent/foot.stl"]);
}

#[test]
fn closed_standard_output_ends_quietly_with_status_141() {
    use std::io::Read;
    let example = repo().join("examples/synthetic.stlb");
    let mut child = Command::new(env!("CARGO_BIN_EXE_stancelab"))
        .arg("info")
        .arg(&example)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Read nothing and close the pipe before the result is written (`| head -c 0`).
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(141), "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
}

#[test]
fn non_finite_number_flags_are_refused() {
    let example = repo().join("examples/synthetic.stlb");
    for value in ["NaN", "inf", "-inf"] {
        let flag = format!("--min-gain={value}");
        let (code, _, err) = run(&["diagnose", example.to_str().unwrap(), &flag]);
        assert_eq!(code, 2, "{value}: {err}");
        assert!(err.contains("not a finite number"), "{value}: {err}");
    }
}

#[test]
fn export_needs_at_least_two_frames() {
    let example = repo().join("examples/synthetic.stlb");
    let (code, _, err) = run(&["export", example.to_str().unwrap(), "--max-frames", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("2..=100000") || err.contains("2..100001"),
        "{err}"
    );
}

#[test]
fn stiffness_beyond_the_physical_range_is_refused() {
    let example = repo().join("examples/synthetic.stlb");
    let (code, _, err) = run(&[
        "compare",
        example.to_str().unwrap(),
        "--stiffness",
        "1e300",
        "--json",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("1e2 to 1e14 Pa/m"), "{err}");
}

#[test]
fn control_characters_in_a_file_reach_the_message_escaped_on_one_line() {
    // A .npy header carrying an ANSI escape and a line break.
    let dict = "{'descr': '<f4\u{1b}[31m\nboom', 'fortran_order': False, 'shape': (1, 2, 2), }";
    let mut header = dict.as_bytes().to_vec();
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(b' ');
    }
    header.push(b'\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&u16::try_from(header.len()).unwrap().to_le_bytes());
    bytes.extend_from_slice(&header);
    bytes.extend_from_slice(&[0u8; 16]);
    let path = scratch("escape.npy", &bytes);
    let (code, _, err) = run(&[
        "info",
        path.to_str().unwrap(),
        "--pitch-mm",
        "5",
        "--rate-hz",
        "100",
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
    assert!(!err.trim_end().chars().any(char::is_control), "{err:?}");
    assert!(err.contains("\\u{1b}"), "{err}");
}
