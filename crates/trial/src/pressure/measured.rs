//! A measured plantar pressure recording: frames of a sensor grid (or sensor list) in Pa.

use serde::{Deserialize, Serialize};

use super::frames;
use super::geometry::{GridPlacement, SensorLayout};
use crate::error::TrialError;
use crate::model::Side;

/// Plantar pressure over time from one insole or plate.
///
/// # Conventions
/// - `frames_pa` is one contiguous row-major array of `frame_count() x rows x cols` pressures in Pa:
///   cell `(r, c)` of frame `f` is `frames_pa[(f * rows + r) * cols + c]`.
/// - `mask[r * cols + c]` is `true` where the cell is a real sensor (inside the insole outline) and `false` where
///   it is masked out (outside the outline: F-Scan `B` cells, NaN or empty CSV cells). Masked cells hold 0.0 in
///   `frames_pa` and are skipped by every sum; a masked cell is "no sensor", not "zero pressure".
/// - Cell positions are in the grid frame of [`SensorLayout`]; [`GridPlacement`] maps them to the lab or plate.
/// - Frame `f` is at time `start_time_s + f / rate_hz`, s.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredPressure {
    /// Grid rows (1 for a sensor list).
    pub rows: usize,
    /// Grid columns (the number of sensors for a sensor list).
    pub cols: usize,
    /// Where the cells are and how large they are.
    pub layout: SensorLayout,
    /// Where the grid lies in the lab or plate frame, and which way is anterior.
    pub placement: GridPlacement,
    /// Sampling rate, Hz.
    pub rate_hz: f64,
    /// Time of frame 0, s.
    pub start_time_s: f64,
    /// Pressures, Pa, frames x rows x cols, row-major (see Conventions).
    pub frames_pa: Vec<f32>,
    /// `true` = sensor present, `false` = masked (outside the outline); rows x cols, row-major.
    pub mask: Vec<bool>,
    /// The pressure unit the source file used (e.g. "KPa"), kept for provenance; values are converted to Pa.
    pub original_units: String,
    /// The foot this insole was under, when known.
    pub foot: Option<Side>,
}

/// Which numbers [`MeasuredPressure::validate`] found wrong is said in the error; this is just a shorthand.
fn bad(detail: String) -> TrialError {
    TrialError::invalid("pressure recording", detail)
}

impl MeasuredPressure {
    /// Cells per frame, `rows x cols`.
    #[must_use]
    pub fn cells(&self) -> usize {
        frames::cells_per_frame(self.rows, self.cols)
    }

    /// Number of frames (0 when the grid is empty).
    #[must_use]
    pub fn frame_count(&self) -> usize {
        frames::frame_count(self.frames_pa.len(), self.cells())
    }

    /// Number of masked cells (outside the outline).
    #[must_use]
    pub fn masked_cell_count(&self) -> usize {
        self.mask.iter().filter(|&&inside| !inside).count()
    }

    /// The pressures of frame `frame` (0-based), Pa, rows x cols row-major; `None` past the end.
    #[must_use]
    pub fn frame(&self, frame: usize) -> Option<&[f32]> {
        frames::frame_slice(&self.frames_pa, self.cells(), frame)
    }

    /// Time of frame `frame` (0-based), s.
    #[must_use]
    pub fn time_s(&self, frame: usize) -> f64 {
        frames::frame_time_s(self.start_time_s, self.rate_hz, frame)
    }

    /// The frame nearest to `time_s`, or `None` if `time_s` lies more than half a frame outside the recording.
    #[must_use]
    pub fn frame_at(&self, time_s: f64) -> Option<usize> {
        let position = ((time_s - self.start_time_s) * self.rate_hz).round();
        if !(position >= 0.0 && position < self.frame_count() as f64) {
            return None;
        }
        Some(position as usize)
    }

    /// Checks the invariants: non-empty grid, frames a whole number of grids, mask and layout of the grid's size,
    /// positive finite rate, pitches and areas, finite pressures that are not negative.
    ///
    /// # Errors
    /// [`TrialError::Invalid`] saying which invariant failed.
    pub fn validate(&self) -> Result<(), TrialError> {
        let cells = self.cells();
        if cells == 0 {
            return Err(bad(format!(
                "the grid is {} x {}; it needs at least one cell",
                self.rows, self.cols
            )));
        }
        if self.frames_pa.len() % cells != 0 {
            return Err(bad(format!(
                "frames_pa has {} values, not a whole number of {} x {} = {cells}-cell frames",
                self.frames_pa.len(),
                self.rows,
                self.cols
            )));
        }
        if self.mask.len() != cells {
            return Err(bad(format!(
                "mask has {} cells, expected {} x {} = {cells}",
                self.mask.len(),
                self.rows,
                self.cols
            )));
        }
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0) {
            return Err(bad(format!(
                "rate_hz is {}; it must be finite and positive",
                self.rate_hz
            )));
        }
        if !self.start_time_s.is_finite() {
            return Err(bad(format!(
                "start_time_s is {}; it must be finite",
                self.start_time_s
            )));
        }
        if let Some(index) = self.frames_pa.iter().position(|value| !value.is_finite()) {
            return Err(bad(format!(
                "frame {} cell {} holds {} Pa; pressures must be finite, at most {:.1e} kPa (mark missing cells in the mask)",
                index / cells,
                index % cells,
                self.frames_pa[index],
                f64::from(f32::MAX) * 1e-3
            )));
        }
        if let Some(index) = self.frames_pa.iter().position(|value| *value < 0.0) {
            return Err(bad(format!(
                "frame {} cell {} holds {} Pa; pressures must be >= 0 (a plate reads no suction: remove the sensor's baseline offset or set negative readings to 0 before export)",
                index / cells,
                index % cells,
                self.frames_pa[index]
            )));
        }
        self.placement.validate().map_err(bad)?;
        self.layout.validate(self.rows, self.cols).map_err(bad)
    }

    /// Total normal force of frame `frame`, N: the sum of pressure x sensor area over the unmasked cells
    /// (seed 000_fd93c816cbd773c1.txt, eq. 1 summed: the force a pressure map carries is sum(p_i A_i)).
    ///
    /// # Errors
    /// [`TrialError::FrameOutOfRange`]; [`TrialError::NoSensorGeometry`] for a sensor list without areas.
    pub fn total_force_n(&self, frame: usize) -> Result<f64, TrialError> {
        let pressures = self.checked_frame(frame)?;
        let mut force_n = 0.0;
        for (cell, &pressure_pa) in pressures.iter().enumerate() {
            if self.mask.get(cell).copied().unwrap_or(false) {
                force_n += f64::from(pressure_pa)
                    * self
                        .layout
                        .cell_area_m2(cell)
                        .ok_or(TrialError::NoSensorGeometry)?;
            }
        }
        Ok(force_n)
    }

    /// [`total_force_n`](Self::total_force_n) of every frame, N.
    ///
    /// # Errors
    /// [`TrialError::NoSensorGeometry`] for a sensor list without areas.
    pub fn total_force_series_n(&self) -> Result<Vec<f64>, TrialError> {
        (0..self.frame_count())
            .map(|frame| self.total_force_n(frame))
            .collect()
    }

    /// Load centroid (centre of pressure) of frame `frame` in the grid frame, m:
    /// sum(p_i A_i x_i) / sum(p_i A_i) over unmasked cells. `None` when the frame carries no load.
    /// Map it to the lab with [`GridPlacement::to_lab_m`].
    ///
    /// # Errors
    /// [`TrialError::FrameOutOfRange`]; [`TrialError::NoSensorGeometry`] for a sensor list without positions.
    pub fn load_centroid_m(&self, frame: usize) -> Result<Option<[f64; 2]>, TrialError> {
        let pressures = self.checked_frame(frame)?;
        let (mut force_n, mut moment_x, mut moment_y) = (0.0, 0.0, 0.0);
        for (cell, &pressure_pa) in pressures.iter().enumerate() {
            if !self.mask.get(cell).copied().unwrap_or(false) {
                continue;
            }
            let area_m2 = self
                .layout
                .cell_area_m2(cell)
                .ok_or(TrialError::NoSensorGeometry)?;
            let [x_m, y_m] = self
                .layout
                .cell_position_m(cell, self.cols)
                .ok_or(TrialError::NoSensorGeometry)?;
            let cell_force_n = f64::from(pressure_pa) * area_m2;
            force_n += cell_force_n;
            moment_x += cell_force_n * x_m;
            moment_y += cell_force_n * y_m;
        }
        if force_n > 0.0 {
            Ok(Some([moment_x / force_n, moment_y / force_n]))
        } else {
            Ok(None)
        }
    }

    /// Highest pressure of frame `frame` over unmasked cells, Pa, with its cell index (row-major);
    /// `None` when every cell is masked.
    ///
    /// # Errors
    /// [`TrialError::FrameOutOfRange`].
    pub fn peak_pressure_pa(&self, frame: usize) -> Result<Option<(usize, f32)>, TrialError> {
        let pressures = self.checked_frame(frame)?;
        Ok(pressures
            .iter()
            .enumerate()
            .filter(|(cell, _)| self.mask.get(*cell).copied().unwrap_or(false))
            .fold(
                None,
                |best: Option<(usize, f32)>, (cell, &pressure_pa)| match best {
                    Some((_, best_pa)) if best_pa >= pressure_pa => best,
                    _ => Some((cell, pressure_pa)),
                },
            ))
    }

    /// Frames `frames` of this recording as a recording of its own, starting at the time of
    /// the first of them (so every frame keeps its time), with the pressure of each cell outside
    /// `keep` (rows x cols row-major, when given) set to 0 Pa: one foot's frames on a plate that
    /// held others. Copies only those frames.
    ///
    /// # Errors
    /// [`TrialError::FrameOutOfRange`] for a range past the end or an empty one;
    /// [`TrialError::Invalid`] for a `keep` that is not one entry per cell.
    pub fn window(
        &self,
        frames: std::ops::Range<usize>,
        keep: Option<&[bool]>,
    ) -> Result<Self, TrialError> {
        let cells = self.cells();
        if frames.start >= frames.end || frames.end > self.frame_count() {
            return Err(TrialError::FrameOutOfRange {
                frame: frames.end.max(frames.start),
                frames: self.frame_count(),
            });
        }
        if let Some(keep) = keep {
            if keep.len() != cells {
                return Err(bad(format!(
                    "a window's cell selection has {} cells, expected {} x {} = {cells}",
                    keep.len(),
                    self.rows,
                    self.cols
                )));
            }
        }
        let mut frames_pa = self.frames_pa[frames.start * cells..frames.end * cells].to_vec();
        if let Some(keep) = keep {
            for frame in frames_pa.chunks_exact_mut(cells.max(1)) {
                for (p, &kept) in frame.iter_mut().zip(keep) {
                    if !kept {
                        *p = 0.0;
                    }
                }
            }
        }
        Ok(Self {
            rows: self.rows,
            cols: self.cols,
            layout: self.layout.clone(),
            placement: self.placement,
            rate_hz: self.rate_hz,
            start_time_s: self.time_s(frames.start),
            frames_pa,
            mask: self.mask.clone(),
            original_units: self.original_units.clone(),
            foot: self.foot,
        })
    }

    /// Masks out `cells` (row-major indices; those past the grid are ignored): they become "no
    /// sensor" and read 0 Pa in every frame, as the Conventions say of masked cells.
    pub fn mask_cells(&mut self, cells: &[usize]) {
        let n = self.cells();
        let cells: Vec<usize> = cells.iter().copied().filter(|&c| c < n).collect();
        for &c in &cells {
            if let Some(m) = self.mask.get_mut(c) {
                *m = false;
            }
        }
        for frame in self.frames_pa.chunks_exact_mut(n.max(1)) {
            for &c in &cells {
                frame[c] = 0.0;
            }
        }
    }

    fn checked_frame(&self, frame: usize) -> Result<&[f32], TrialError> {
        self.frame(frame).ok_or(TrialError::FrameOutOfRange {
            frame,
            frames: self.frame_count(),
        })
    }
}

/// The recording's scalar description, as the bundle header stores it (the arrays go in the binary part).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct PressureHeader {
    pub rows: usize,
    pub cols: usize,
    pub frames: usize,
    pub layout: SensorLayout,
    pub placement: GridPlacement,
    pub rate_hz: f64,
    pub start_time_s: f64,
    pub original_units: String,
    pub foot: Option<Side>,
}

impl PressureHeader {
    pub(crate) fn of(recording: &MeasuredPressure) -> Self {
        Self {
            rows: recording.rows,
            cols: recording.cols,
            frames: recording.frame_count(),
            layout: recording.layout.clone(),
            placement: recording.placement,
            rate_hz: recording.rate_hz,
            start_time_s: recording.start_time_s,
            original_units: recording.original_units.clone(),
            foot: recording.foot,
        }
    }
}
