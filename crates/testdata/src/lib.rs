//! Where the tests and examples of the workspace find their data files, in one place.
//!
//! Two kinds of file:
//! - the shared data (`data/real`, `reference`), kept beside the repository and never
//!   committed: [`shared_dir`] is `$STANCELAB_SHARED` when set, else `<workspace>/../shared`;
//! - files committed in the repository (peer goldens, fixtures): [`repo_path`].
//!
//! A missing shared file is handled the way each test chooses: [`read_shared`] returns `None`
//! (the test skips, saying why), [`shared_bytes`] and [`shared_text`] panic naming the path and
//! the environment variable (the test fails).
//!
//! This crate is the one place outside the CLI allowed to use `std::fs`: it is a
//! dev-dependency only (`publish = false`), so no library reaches files through it.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::path::{Path, PathBuf};

/// The environment variable that moves the shared data directory.
pub const SHARED_ENV: &str = "STANCELAB_SHARED";

/// The workspace root (the directory of the top-level `Cargo.toml`).
#[must_use]
pub fn workspace_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The shared data directory: `$STANCELAB_SHARED` when set and not empty, else
/// `<workspace>/../shared`.
#[must_use]
pub fn shared_dir() -> PathBuf {
    match std::env::var_os(SHARED_ENV) {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => workspace_dir().join("../shared"),
    }
}

/// `relative` (e.g. `data/real/opensim_gait/geometry/r_talus.vtp`) inside [`shared_dir`].
#[must_use]
pub fn shared_path(relative: &str) -> PathBuf {
    shared_dir().join(relative)
}

/// `relative` (e.g. `tests/peer/scipy/goldens.json`) inside the workspace.
#[must_use]
pub fn repo_path(relative: &str) -> PathBuf {
    workspace_dir().join(relative)
}

/// The bytes of a shared file, or `None` (after printing `skipping: ...` on standard error)
/// when it cannot be read, for tests that skip without the shared data.
#[must_use]
pub fn read_shared(relative: &str) -> Option<Vec<u8>> {
    let path = shared_path(relative);
    match std::fs::read(&path) {
        Ok(bytes) => Some(bytes),
        Err(e) => {
            eprintln!("skipping: {} not readable ({e})", path.display());
            None
        }
    }
}

/// The bytes of a shared file.
///
/// # Panics
/// When the file cannot be read, naming it and [`SHARED_ENV`]: for tests that need the data.
#[must_use]
pub fn shared_bytes(relative: &str) -> Vec<u8> {
    let path = shared_path(relative);
    std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "cannot read {} ({e}); the shared data lives beside the repository or at ${SHARED_ENV}",
            path.display()
        )
    })
}

/// The text of a shared file; see [`shared_bytes`].
///
/// # Panics
/// When the file cannot be read or is not UTF-8.
#[must_use]
pub fn shared_text(relative: &str) -> String {
    text(shared_bytes(relative), &shared_path(relative))
}

/// The bytes of a file committed in the repository.
///
/// # Panics
/// When the file cannot be read, naming it.
#[must_use]
pub fn repo_bytes(relative: &str) -> Vec<u8> {
    let path = repo_path(relative);
    std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {} ({e})", path.display()))
}

/// The text of a file committed in the repository; see [`repo_bytes`].
///
/// # Panics
/// When the file cannot be read or is not UTF-8.
#[must_use]
pub fn repo_text(relative: &str) -> String {
    text(repo_bytes(relative), &repo_path(relative))
}

/// The bytes of any file, e.g. a path given on an example's command line.
///
/// # Errors
/// The I/O error when the file cannot be read.
pub fn read_path(path: &Path) -> std::io::Result<Vec<u8>> {
    std::fs::read(path)
}

fn text(bytes: Vec<u8>, path: &Path) -> String {
    String::from_utf8(bytes).unwrap_or_else(|e| panic!("{} is not UTF-8 ({e})", path.display()))
}

/// The longest error message a person can still read, in characters (the fuzz targets' limit).
pub const MAX_MESSAGE_CHARS: usize = 1000;

/// What makes `message` unfit to show a person, or `None`: empty, more than one line or with
/// another control character (a tab is allowed), or longer than [`MAX_MESSAGE_CHARS`].
#[must_use]
pub fn message_problem(message: &str) -> Option<String> {
    if message.trim().is_empty() {
        return Some("an empty error message".to_owned());
    }
    if message.chars().any(|c| c.is_control() && c != '\t') {
        return Some(format!(
            "the message is not one printable line: {message:?}"
        ));
    }
    let chars = message.chars().count();
    (chars > MAX_MESSAGE_CHARS).then(|| format!("a message of {chars} characters: {message:.200}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_inside_their_roots() {
        assert!(repo_path("Cargo.toml").ends_with("../../Cargo.toml"));
        assert!(repo_path("Cargo.toml").is_file());
        assert!(shared_path("reference/x.csv").starts_with(shared_dir()));
    }

    #[test]
    fn a_missing_shared_file_is_none() {
        assert_eq!(read_shared("no/such/file.bin"), None);
    }

    #[test]
    fn a_readable_message_has_no_problem_and_others_say_theirs() {
        assert_eq!(message_problem("a.mot, line 3: `x` is not a number"), None);
        assert_eq!(message_problem("tab\tallowed"), None);
        assert!(message_problem("  ").unwrap().contains("empty"));
        assert!(message_problem("two\nlines")
            .unwrap()
            .contains("not one printable line"));
        assert!(message_problem(&"x".repeat(1001))
            .unwrap()
            .contains("1001 characters"));
    }
}
