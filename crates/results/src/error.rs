//! Why a results document could not be built.

use thiserror::Error;

/// Inputs that do not fit together; each variant names the array and the sizes.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ResultsError {
    /// The simulation kept no per-element series.
    #[error("the simulation kept no element results; simulate with per-element output kept")]
    NoElementSeries,
    /// An array whose length does not match the mesh, grid or frame count.
    #[error("{what} has {found} entries, expected {expected}")]
    Length {
        /// Which array.
        what: String,
        /// Entries found.
        found: usize,
        /// Entries expected.
        expected: usize,
    },
    /// A flat array of triples whose length is not a multiple of 3.
    #[error("{what} has {found} numbers, not a whole number of triples")]
    NotTriples {
        /// Which array.
        what: String,
        /// Numbers found.
        found: usize,
    },
    /// A triangle naming a vertex past the mesh's vertices.
    #[error("triangle {triangle} names vertex {vertex} but the mesh has {vertices} vertices")]
    Vertex {
        /// Triangle index.
        triangle: usize,
        /// The vertex index it names.
        vertex: u32,
        /// Vertices in the mesh.
        vertices: usize,
    },
    /// The simulated and measured maps are not on the same grid.
    #[error("the simulated maps are {sim_rows} x {sim_cols} cells but the measured grid is {rows} x {cols}; rasterise onto the measured grid")]
    Grid {
        /// Measured rows.
        rows: usize,
        /// Measured columns.
        cols: usize,
        /// Simulated rows.
        sim_rows: usize,
        /// Simulated columns.
        sim_cols: usize,
    },
    /// The stance interval lies outside the measured frames.
    #[error("stance samples {first}..{end} lie outside the {frames} measured frames")]
    Stance {
        /// First stance sample.
        first: usize,
        /// One past the last stance sample.
        end: usize,
        /// Measured frames.
        frames: usize,
    },
    /// The model's personal relief could not be added to the sole (the pipeline's message).
    #[error("the sole with the model's relief: {0}")]
    Relief(String),
    /// A model configuration that does not serialise to JSON.
    #[error("the model configuration does not serialise to JSON: {0}")]
    Model(String),
}

/// `Ok` when `found == expected`, else [`ResultsError::Length`] naming `what`.
pub(crate) fn length(what: &str, found: usize, expected: usize) -> Result<(), ResultsError> {
    if found == expected {
        Ok(())
    } else {
        Err(ResultsError::Length {
            what: what.to_owned(),
            found,
            expected,
        })
    }
}
