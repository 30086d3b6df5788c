//! File reading with errors that name the file.

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use stancelab_core::geometry::TriMesh;
use stancelab_core::solve::StanceFrame;
use stancelab_meshio::{read_mesh, read_poses, ImportedMesh, MeshIoErrorKind, Units};

/// Reads a whole file.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))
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
