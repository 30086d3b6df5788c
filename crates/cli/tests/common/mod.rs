//! What the CLI's integration tests share.
// The CLI's tests write the files the binary reads and read back what it writes.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::process::Command;

/// Runs the binary with `args`: (exit code, stdout, stderr).
pub fn stancelab(args: &[&str]) -> (i32, String, String) {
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
