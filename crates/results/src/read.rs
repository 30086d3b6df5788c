//! Reading a results document back, with the checks a viewer needs before it indexes arrays.

use thiserror::Error;

use crate::build::length;
use crate::document::{AnkleSection, ResultsDocument, FORMAT, VERSION};
use crate::error::ResultsError;

/// Why a JSON text is not a results document this crate reads.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReadError {
    /// Not JSON, or a field missing or of the wrong type.
    #[error("not a {FORMAT} document: {0}")]
    Json(String),
    /// Another format.
    #[error("format is `{0}`, expected `{FORMAT}`")]
    Format(String),
    /// Another version of the schema.
    #[error("{FORMAT} version {found} cannot be read; this reader reads version {VERSION}: re-export with this stancelab")]
    Version {
        /// The document's version.
        found: u64,
    },
    /// Arrays that do not fit together.
    #[error(transparent)]
    Shape(#[from] ResultsError),
}

/// Parses and checks a document: format and version first (so a newer document says so
/// rather than which field it lacks), then the fields, then array lengths.
///
/// # Errors
/// [`ReadError`] naming what is wrong.
pub fn read_document(json: &str) -> Result<ResultsDocument, ReadError> {
    let value: serde_json::Value =
        serde_json::from_str(json).map_err(|e| ReadError::Json(e.to_string()))?;
    match value.get("format").and_then(|f| f.as_str()) {
        Some(FORMAT) => {}
        Some(other) => return Err(ReadError::Format(other.to_owned())),
        None => return Err(ReadError::Json("missing field `format`".into())),
    }
    match value.get("version").and_then(serde_json::Value::as_u64) {
        Some(v) if v == u64::from(VERSION) => {}
        Some(found) => return Err(ReadError::Version { found }),
        None => return Err(ReadError::Json("missing field `version`".into())),
    }
    let doc: ResultsDocument =
        serde_json::from_value(value).map_err(|e| ReadError::Json(e.to_string()))?;
    check_shapes(&doc)?;
    Ok(doc)
}

/// Every index of the flat vertex-index triples `triangles` names one of `vertices` vertices.
fn check_vertex_indices(triangles: &[u32], vertices: usize) -> Result<(), ResultsError> {
    match triangles
        .iter()
        .enumerate()
        .find(|(_, &v)| v as usize >= vertices)
    {
        Some((t, &v)) => Err(ResultsError::Vertex {
            triangle: t / 3,
            vertex: v,
            vertices,
        }),
        None => Ok(()),
    }
}

fn check_shapes(doc: &ResultsDocument) -> Result<(), ResultsError> {
    let sole = &doc.sole;
    let triangles = sole.triangle_segment.len();
    length("sole.triangles", sole.triangles.len(), 3 * triangles)?;
    length(
        "sole.positions_m",
        sole.positions_m.len(),
        3 * sole.vertex_segment.len(),
    )?;
    check_vertex_indices(&sole.triangles, sole.vertex_segment.len())?;
    let sim = &doc.simulation;
    let frames = sim.times_s.len();
    for (what, n) in [
        (
            "simulation.poses.foot.position_m",
            sim.poses.foot.position_m.len(),
        ),
        (
            "simulation.poses.foot.quaternion_wxyz",
            sim.poses.foot.quaternion_wxyz.len(),
        ),
        (
            "simulation.poses.toes.position_m",
            sim.poses.toes.position_m.len(),
        ),
        (
            "simulation.poses.toes.quaternion_wxyz",
            sim.poses.toes.quaternion_wxyz.len(),
        ),
        ("simulation.mtp_angle_rad", sim.mtp_angle_rad.len()),
        ("simulation.pressure_pa", sim.pressure_pa.len()),
        ("simulation.simulated.force_n", sim.simulated.force_n.len()),
        ("simulation.simulated.cop_m", sim.simulated.cop_m.len()),
        ("simulation.measured.force_n", sim.measured.force_n.len()),
        ("simulation.measured.cop_m", sim.measured.cop_m.len()),
    ] {
        length(what, n, frames)?;
    }
    for (k, p) in sim.pressure_pa.iter().enumerate() {
        length(&format!("simulation.pressure_pa[{k}]"), p.len(), triangles)?;
    }
    let maps = &doc.maps;
    let cells = maps.grid.rows * maps.grid.cols;
    length("maps.sensor_mask", maps.sensor_mask.len(), cells)?;
    for (what, frames) in [
        ("maps.measured_pa", &maps.measured_pa),
        ("maps.simulated_pa", &maps.simulated_pa),
    ] {
        length(what, frames.len(), maps.times_s.len())?;
        for (k, f) in frames.iter().enumerate() {
            length(&format!("{what}[{k}]"), f.len(), cells)?;
        }
    }
    if let Some(ankle) = &doc.ankle {
        check_ankle(ankle)?;
    }
    Ok(())
}

/// Checks the ankle section's arrays fit its mesh and time points.
///
/// # Errors
/// [`ResultsError::Length`] or [`ResultsError::Vertex`] naming the array.
pub fn check_ankle(ankle: &AnkleSection) -> Result<(), ResultsError> {
    for (what, n) in [
        ("ankle.positions_m", ankle.positions_m.len()),
        ("ankle.triangles", ankle.triangles.len()),
    ] {
        if n % 3 != 0 {
            return Err(ResultsError::NotTriples {
                what: what.to_owned(),
                found: n,
            });
        }
    }
    check_vertex_indices(&ankle.triangles, ankle.positions_m.len() / 3)?;
    length(
        "ankle.pressure_pa",
        ankle.pressure_pa.len(),
        ankle.times_s.len(),
    )?;
    for (k, p) in ankle.pressure_pa.iter().enumerate() {
        length(
            &format!("ankle.pressure_pa[{k}]"),
            p.len(),
            ankle.triangles.len() / 3,
        )?;
    }
    Ok(())
}
