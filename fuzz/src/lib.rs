//! What every fuzz target checks of a reader's verdict, beyond "it returned": an accepted input
//! gives a value that passes its own validation, and (opt-in) an error reads as one line.
//!
//! Environment:
//! - `STANCELAB_FUZZ_MESSAGES=1` also requires every error message to be one printable line of at
//!   most [`MAX_MESSAGE_CHARS`] characters (no line break or other control character but tab).
//! - `STANCELAB_FUZZ_TRACE=1` prints each verdict to stderr (to see why a seed is refused:
//!   `cargo fuzz run TARGET FILE`).

use std::fmt::Display;
use std::sync::OnceLock;

/// The longest error message `STANCELAB_FUZZ_MESSAGES=1` accepts, in characters: a message that
/// quotes a whole line of a large file is no longer readable.
pub const MAX_MESSAGE_CHARS: usize = 1000;

fn env_flag(name: &str) -> bool {
    std::env::var_os(name).is_some_and(|value| value == "1")
}

fn messages_checked() -> bool {
    static ON: OnceLock<bool> = OnceLock::new();
    *ON.get_or_init(|| env_flag("STANCELAB_FUZZ_MESSAGES"))
}

fn traced() -> bool {
    static ON: OnceLock<bool> = OnceLock::new();
    *ON.get_or_init(|| env_flag("STANCELAB_FUZZ_TRACE"))
}

/// Checks an error's message (only with `STANCELAB_FUZZ_MESSAGES=1`).
///
/// # Panics
/// When the message is empty, spans lines, holds a control character or is too long.
pub fn check_error(what: &str, error: &dyn Display) {
    let text = error.to_string();
    if traced() {
        eprintln!("{what}: error: {text}");
    }
    if !messages_checked() {
        return;
    }
    assert!(!text.trim().is_empty(), "{what}: empty error message");
    assert!(
        !text.chars().any(|c| c.is_control() && c != '\t'),
        "{what}: error message is not one printable line: {text:?}"
    );
    let chars = text.chars().count();
    assert!(
        chars <= MAX_MESSAGE_CHARS,
        "{what}: error message of {chars} characters: {text:.200}..."
    );
}

/// Checks a reader's verdict: an accepted value must pass `validate`, an error's message
/// [`check_error`].
///
/// # Panics
/// When an accepted value fails `validate` (the reader let through what it should refuse).
pub fn check<T, E: Display, V: Display>(
    what: &str,
    result: Result<T, E>,
    validate: impl FnOnce(&T) -> Result<(), V>,
) -> Option<T> {
    match result {
        Ok(value) => {
            if let Err(invalid) = validate(&value) {
                panic!("{what}: accepted input is invalid: {invalid}");
            }
            if traced() {
                eprintln!("{what}: ok");
            }
            Some(value)
        }
        Err(error) => {
            check_error(what, &error);
            None
        }
    }
}

/// A validation with nothing to check beyond the reader's own.
///
/// # Errors
/// Never.
pub fn accepted<T>(_: &T) -> Result<(), String> {
    Ok(())
}

/// Pressure and kinetics checks shared by the trial targets.
pub mod trial {
    use stancelab_trial::{read_bundle, write_bundle, Trial, TrialError};

    /// A trial an importer returned: it validates, and it writes as a bundle that reads back.
    ///
    /// # Errors
    /// What is wrong with it.
    pub fn valid(trial: &Trial) -> Result<(), TrialError> {
        trial.validate()?;
        if !trial.pressure.is_empty() {
            read_bundle(&write_bundle(trial)?)?;
        }
        Ok(())
    }
}

/// Mesh checks shared by the mesh targets.
pub mod mesh {
    use stancelab_meshio::{read_mesh_with, ReadOptions, Units};

    use super::check;

    /// Reads `bytes` with every unit choice and with the lenient options; an accepted mesh
    /// must pass `TriMesh::validate` (but for the non-manifold edges the lenient read allows)
    /// and have a finite extent.
    ///
    /// # Panics
    /// When an accepted mesh is not valid.
    pub fn read_every_way(bytes: &[u8], name: Option<&str>) {
        for units in [Units::Auto, Units::Metres, Units::Millimetres] {
            for (drop_degenerate, allow_non_manifold) in [(false, false), (true, true)] {
                let options = ReadOptions {
                    name,
                    units,
                    drop_degenerate,
                    allow_non_manifold,
                };
                check("mesh", read_mesh_with(bytes, &options), |imported| {
                    if !imported.extent_m.is_finite() {
                        return Err(format!("extent {} m", imported.extent_m));
                    }
                    match imported.mesh.validate() {
                        Err(stancelab_core::MeshError::NonManifoldEdge { .. })
                            if allow_non_manifold =>
                        {
                            Ok(())
                        }
                        other => other.map_err(|e| e.to_string()),
                    }
                });
            }
        }
    }
}
