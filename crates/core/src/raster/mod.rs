//! Simulated element pressures rasterised onto a measured sensor grid.
//!
//! A pressure plate reports the mean pressure over each sensing cell. To compare a simulated
//! frame with it cell by cell, each loaded element's normal force is spread uniformly over its
//! triangle projected on the ground plane and shared among the cells in proportion to the
//! exact overlap area (see [`rasterize`]). Every newton is accounted for: what lands on the
//! grid is in the map, what misses it is reported in [`RasterStats::force_outside_n`].
//!
//! # Conventions
//! - Lab frame: z up, ground plane z = 0 (as in [`crate::solve::evaluate_frame`]).
//! - Grid-local frame: x along the columns, y along the rows, origin at the outer corner of
//!   cell (0, 0). Cell `(r, c)` covers `x in [c, c + 1] * col_pitch_m`,
//!   `y in [r, r + 1] * row_pitch_m`.
//! - Grid-local to lab: rotate by `angle_rad` about +z (counter-clockwise seen from above),
//!   then translate by `origin_m`: `lab = origin_m + R(angle_rad) * local`.
//! - Maps are row-major `rows x cols` arrays of `f64` in Pa: cell `(r, c)` is at
//!   `r * cols + c`.

mod blur;
mod clip;
mod error;
mod grid;
mod rasterize;
mod stance;

pub use blur::gaussian_blur;
pub use error::RasterError;
pub use grid::{SensorGrid, MAX_GRID_CELLS, PITCH_RANGE_M};
pub use rasterize::{rasterize, RasterStats, DEGENERATE_PROJECTION_RATIO};
pub use stance::{
    lerp_frames, rasterize_frame, rasterize_stance, resample_frames, time_bracket,
    time_bracket_held, OutsideSpan, StanceMaps, StanceRasterError,
};
