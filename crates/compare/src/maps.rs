//! Pressure maps on one regular grid over time: the common form of measured and simulated data.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use stancelab_core::raster::SensorGrid;
use stancelab_trial::pressure::frames;
use stancelab_trial::MeasuredPressure;

use crate::CompareError;

/// A series of pressure maps on one regular grid.
///
/// # Conventions
/// - `frames_pa` is row-major `frames x rows x cols`, Pa: cell `(r, c)` of frame `f` is
///   `frames_pa[(f * rows + r) * cols + c]` (as [`MeasuredPressure`] and `core::raster` store maps).
/// - Grid frame, m: x along increasing column, y along increasing row, origin at the outer corner of
///   cell (0, 0); the centre of cell `(r, c)` is `((c + 0.5) col_pitch_m, (r + 0.5) row_pitch_m)`. This is
///   the grid frame of `stancelab_trial::SensorLayout`, the grid-local frame of [`SensorGrid`] and the image
///   plane of `core::geometry::footprint`, so one [`crate::FootFrame`] registers all three.
/// - `sensor_mask[r * cols + c]` is `false` for a cell without a sensor; such cells hold no load and belong
///   to no region.
/// - Frame `f` is at `start_time_s + f / rate_hz`, s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapSeries {
    /// Grid rows.
    pub rows: usize,
    /// Grid columns.
    pub cols: usize,
    /// Distance between row centres, m.
    pub row_pitch_m: f64,
    /// Distance between column centres, m.
    pub col_pitch_m: f64,
    /// Area one cell's pressure acts on, m2 (force = pressure x area).
    pub cell_area_m2: f64,
    /// Sampling rate, Hz.
    pub rate_hz: f64,
    /// Time of frame 0, s.
    pub start_time_s: f64,
    /// `true` where a sensor is, rows x cols row-major.
    pub sensor_mask: Vec<bool>,
    /// Pressures, Pa, frames x rows x cols row-major.
    pub frames_pa: Vec<f64>,
}

impl MapSeries {
    /// A series from row-major frames on a [`SensorGrid`] (every cell a sensor), e.g. the maps
    /// `core::raster::rasterize` wrote, one after another.
    ///
    /// # Errors
    /// [`CompareError::Length`] when `frames_pa` is not a whole number of grids;
    /// [`CompareError::Parameter`] for a non-positive rate or a non-finite start time or pressure.
    pub fn from_grid(
        grid: &SensorGrid,
        rate_hz: f64,
        start_time_s: f64,
        frames_pa: Vec<f64>,
    ) -> Result<Self, CompareError> {
        let series = Self {
            rows: grid.rows,
            cols: grid.cols,
            row_pitch_m: grid.row_pitch_m,
            col_pitch_m: grid.col_pitch_m,
            cell_area_m2: grid.cell_area_m2(),
            rate_hz,
            start_time_s,
            sensor_mask: vec![true; grid.len()],
            frames_pa,
        };
        series.validate()?;
        Ok(series)
    }

    /// The frames of a measured recording on a regular grid, converted to `f64`.
    ///
    /// # Errors
    /// [`CompareError::NotAGrid`] for a sensor list; the recording's own validation errors.
    pub fn from_measured(recording: &MeasuredPressure) -> Result<Self, CompareError> {
        recording.validate()?;
        let Some((row_pitch_m, col_pitch_m, sensor_area_m2)) = recording.layout.grid_m() else {
            return Err(CompareError::NotAGrid);
        };
        Ok(Self {
            rows: recording.rows,
            cols: recording.cols,
            row_pitch_m,
            col_pitch_m,
            cell_area_m2: sensor_area_m2,
            rate_hz: recording.rate_hz,
            start_time_s: recording.start_time_s,
            sensor_mask: recording.mask.clone(),
            frames_pa: recording.frames_pa.iter().map(|&p| f64::from(p)).collect(),
        })
    }

    /// Checks sizes, rate and finiteness.
    ///
    /// # Errors
    /// [`CompareError::Length`] or [`CompareError::Parameter`] naming what is wrong.
    pub fn validate(&self) -> Result<(), CompareError> {
        let cells = self.cells();
        if cells == 0 {
            return Err(CompareError::Length {
                what: "grid cells",
                got: 0,
                expected: 1,
                hint: "a map needs at least one row and one column",
            });
        }
        if self.sensor_mask.len() != cells {
            return Err(CompareError::Length {
                what: "sensor_mask",
                got: self.sensor_mask.len(),
                expected: cells,
                hint: "one entry per cell, rows x cols",
            });
        }
        if self.frames_pa.len() % cells != 0 {
            return Err(CompareError::Length {
                what: "frames_pa",
                got: self.frames_pa.len(),
                expected: (self.frames_pa.len() / cells + 1) * cells,
                hint: "a whole number of rows x cols frames",
            });
        }
        for (name, value) in [
            ("row_pitch_m", self.row_pitch_m),
            ("col_pitch_m", self.col_pitch_m),
            ("cell_area_m2", self.cell_area_m2),
            ("rate_hz", self.rate_hz),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(CompareError::Parameter {
                    name,
                    value,
                    expected: "a finite positive number",
                });
            }
        }
        if let Some(&value) = self
            .frames_pa
            .iter()
            .chain([&self.start_time_s])
            .find(|v| !v.is_finite())
        {
            return Err(CompareError::Parameter {
                name: "frames_pa / start_time_s",
                value,
                expected: "finite pressures and start time",
            });
        }
        Ok(())
    }

    /// Cells per frame.
    #[must_use]
    pub fn cells(&self) -> usize {
        frames::cells_per_frame(self.rows, self.cols)
    }

    /// Number of frames.
    #[must_use]
    pub fn frame_count(&self) -> usize {
        frames::frame_count(self.frames_pa.len(), self.cells())
    }

    /// Time of frame `frame`, s.
    #[must_use]
    pub fn time_s(&self, frame: usize) -> f64 {
        frames::frame_time_s(self.start_time_s, self.rate_hz, frame)
    }

    /// Frame `frame`, Pa, rows x cols row-major.
    ///
    /// # Errors
    /// [`CompareError::Frame`] past the end.
    pub fn frame(&self, frame: usize) -> Result<&[f64], CompareError> {
        frames::frame_slice(&self.frames_pa, self.cells(), frame).ok_or(CompareError::Frame {
            frame,
            frames: self.frame_count(),
        })
    }

    /// Grid-frame centre of cell `cell` (row-major), m.
    #[must_use]
    pub fn cell_centre_m(&self, cell: usize) -> DVec2 {
        let (row, col) = (cell / self.cols.max(1), cell % self.cols.max(1));
        DVec2::new(
            (col as f64 + 0.5) * self.col_pitch_m,
            (row as f64 + 0.5) * self.row_pitch_m,
        )
    }

    /// The largest pressure of each cell over frames `first..end`, Pa (0 on sensorless cells): the
    /// peak-pressure footprint.
    ///
    /// # Errors
    /// [`CompareError::Stance`] when the range is empty or past the end.
    pub fn max_over(&self, first: usize, end: usize) -> Result<Vec<f64>, CompareError> {
        if first >= end || end > self.frame_count() {
            return Err(CompareError::Stance {
                first,
                end,
                reason: format!("the series has {} frames", self.frame_count()),
            });
        }
        let mut peak = vec![0.0_f64; self.cells()];
        for frame in first..end {
            for (p, &value) in peak.iter_mut().zip(self.frame(frame)?) {
                *p = p.max(value);
            }
        }
        Ok(peak)
    }

    /// Checks that `other` is on the same grid (size, pitches and cell area) with the same
    /// number of frames, so the two can be compared frame by frame and cell by cell.
    ///
    /// # Errors
    /// [`CompareError::GridMismatch`] saying what differs.
    pub fn check_same_grid(&self, other: &Self) -> Result<(), CompareError> {
        let detail = if (self.rows, self.cols) != (other.rows, other.cols) {
            format!(
                "{} x {} cells against {} x {}",
                self.rows, self.cols, other.rows, other.cols
            )
        } else if (self.row_pitch_m, self.col_pitch_m, self.cell_area_m2)
            != (other.row_pitch_m, other.col_pitch_m, other.cell_area_m2)
        {
            format!(
                "pitch {} x {} m, cell area {} m2 against {} x {} m, {} m2",
                self.row_pitch_m,
                self.col_pitch_m,
                self.cell_area_m2,
                other.row_pitch_m,
                other.col_pitch_m,
                other.cell_area_m2
            )
        } else if self.frame_count() != other.frame_count() {
            format!(
                "{} frames against {}; resample the simulation at the measured frames",
                self.frame_count(),
                other.frame_count()
            )
        } else {
            return Ok(());
        };
        Err(CompareError::GridMismatch { detail })
    }
}
