//! Input files are read within a stated bound: a device or directory given as a file is
//! refused at once with a one-line error naming it, never read until memory runs out.
// The CLI's tests hand the binary paths on disk.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::process::Command;

/// Runs `stancelab` and returns (exit code, stderr).
fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stancelab"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[cfg(unix)]
#[test]
fn an_endless_character_device_is_refused_not_read() {
    for command in ["info", "compare", "import"] {
        let mut args = vec![command, "/dev/zero"];
        if command == "import" {
            args.extend(["--out", "/dev/null"]);
        }
        let (code, err) = run(&args);
        assert_eq!(code, 2, "{command}: {err}");
        assert_eq!(
            err.trim(),
            "error: file /dev/zero is not a regular file (a character device); give a file saved on disk",
            "{command}"
        );
    }
}

#[test]
fn a_directory_given_as_a_trial_is_refused() {
    let dir = std::env::temp_dir();
    let (code, err) = run(&["info", &dir.display().to_string()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is not a regular file (a directory)"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}
