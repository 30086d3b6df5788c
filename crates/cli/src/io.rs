//! File reading with errors that name the file.

use std::io::Read;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use stancelab_core::geometry::TriMesh;
use stancelab_core::solve::StanceFrame;
use stancelab_meshio::{read_mesh, read_poses, ImportedMesh, MeshIoErrorKind, Units};

/// The largest input file read, MiB: a pressure recording of `stancelab_trial`'s
/// `DEFAULT_MAX_VALUES` (2^28) values as text takes up to about 4 GiB.
pub const MAX_INPUT_MIB: u64 = 4096;

/// Why an input file was not read.
#[derive(Debug, thiserror::Error)]
pub enum InputFileError {
    /// A device, pipe or socket: it may never end, so it is not read.
    #[error("file {path} is not a regular file ({kind}); give a file saved on disk")]
    NotAFile {
        /// The path given.
        path: PathBuf,
        /// What it is instead.
        kind: &'static str,
    },
    /// More bytes than [`MAX_INPUT_MIB`].
    #[error("file {path} is larger than {limit_mib} MiB; cut the recording to the stances you need (or split it) before reading it")]
    TooLarge {
        /// The path given.
        path: PathBuf,
        /// The limit, MiB.
        limit_mib: u64,
    },
    /// The system refused to open or read it.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path given.
        path: PathBuf,
        /// The system's reason.
        source: std::io::Error,
    },
}

/// What a non-regular file is, for [`InputFileError::NotAFile`].
fn file_kind(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a pipe";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// Opens a regular file (not a device, pipe, socket or directory) and reads its metadata.
///
/// # Errors
/// [`InputFileError::NotAFile`] or [`InputFileError::Io`].
pub fn open_regular(path: &Path) -> Result<(std::fs::File, std::fs::Metadata), InputFileError> {
    let io = |source| InputFileError::Io {
        path: path.to_owned(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(InputFileError::NotAFile {
            path: path.to_owned(),
            kind: file_kind(&meta),
        });
    }
    Ok((file, meta))
}

/// Reads a whole regular file of at most `limit_bytes`; reads at most one byte past the
/// limit, so an endless or growing file is refused, not read until memory runs out.
///
/// # Errors
/// [`InputFileError`]: not a regular file, larger than the limit, or unreadable.
pub fn read_bounded(path: &Path, limit_bytes: u64) -> Result<Vec<u8>, InputFileError> {
    let io = |source| InputFileError::Io {
        path: path.to_owned(),
        source,
    };
    let (file, meta) = open_regular(path)?;
    let too_large = || InputFileError::TooLarge {
        path: path.to_owned(),
        limit_mib: limit_bytes >> 20,
    };
    if meta.len() > limit_bytes {
        return Err(too_large());
    }
    let capacity = usize::try_from(meta.len()).unwrap_or(0);
    let mut bytes = Vec::with_capacity(capacity);
    file.take(limit_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit_bytes {
        return Err(too_large());
    }
    Ok(bytes)
}

/// Reads a whole input file (at most [`MAX_INPUT_MIB`]).
///
/// # Errors
/// [`InputFileError`], as [`read_bounded`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    Ok(read_bounded(path, MAX_INPUT_MIB << 20)?)
}

/// Reads and validates a mesh file in the given units; a unit error names the `--units` value
/// that fixes it.
pub fn mesh(path: &Path, units: Units) -> Result<ImportedMesh> {
    let bytes = read_bytes(path)?;
    let name = path.to_string_lossy();
    read_mesh(&bytes, Some(&name), units).map_err(|e| {
        let hint = match &e.kind {
            MeshIoErrorKind::UnitsImplausible {
                alternative: Some(a),
                ..
            } => format!("; pass --units {}", a.unit.symbol()),
            MeshIoErrorKind::UnitsUndetermined { .. } => "; pass --units m or --units mm".into(),
            _ => String::new(),
        };
        anyhow!("{e}{hint}")
    })
}

/// Reads a poses CSV into stance frames; missing velocity columns are filled by finite
/// differences of the poses.
pub fn poses(path: &Path) -> Result<Vec<StanceFrame>> {
    let bytes = read_bytes(path)?;
    let rows = read_poses(&bytes).with_context(|| format!("in {}", path.display()))?;
    Ok(rows.stance_frames())
}

/// Writes bytes to a file.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).with_context(|| format!("cannot write {}", path.display()))
}

/// A mesh's triangle count and extent, for reports.
pub fn extent_m(mesh: &TriMesh) -> f64 {
    mesh.bounds()
        .map_or(0.0, |(lo, hi)| (hi - lo).max_element())
}

#[cfg(test)]
mod tests {
    use super::{read_bounded, InputFileError};

    #[test]
    fn a_file_past_the_limit_is_refused_naming_the_limit() {
        let path = std::env::temp_dir().join(format!("stancelab-io-{}.bin", std::process::id()));
        std::fs::write(&path, vec![7_u8; (2 << 20) + 1]).unwrap();
        let err = read_bounded(&path, 2 << 20).unwrap_err();
        assert!(
            matches!(err, InputFileError::TooLarge { limit_mib: 2, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("is larger than 2 MiB"), "{err}");
        assert_eq!(read_bounded(&path, 3 << 20).unwrap().len(), (2 << 20) + 1);
        std::fs::remove_file(&path).unwrap();
    }
}
