//! The calibration objective: pressure-map error on the measured grid, in kPa.
//!
//! Seed 000 section 2.2 calibrated k, c and the contact-geometry position by minimising the
//! feedback forces of its tracking simulation. stancelab's simulation is load-driven (the
//! measured vertical force and centre of pressure drive height, pitch and roll), so force and
//! centre of pressure are matched by construction and the information left is in the maps:
//! the objective is the sum over fitted frames `f` and support cells `i` of
//! `(p_sim(f, i) - p_meas(f, i))^2` in kPa^2. Reported as RMSE in kPa,
//! `sqrt(mean((p_sim - p_meas)^2))` over the same cells and frames.
//!
//! - Support: cells loaded in any measured frame of the stance, dilated by two cells (so load
//!   the simulation puts next to the footprint counts).
//! - Frames: the stance's measured frames in blocks of [`BLOCK_FRAMES`]; even blocks are fitted,
//!   odd blocks held out (blocked so that a held-out frame is not a near-copy of a fitted one).
//! - The simulated maps are read through the sensor threshold seen in the data: simulated
//!   values below the smallest positive measured reading are set to 0.

use stancelab_compare::MapSeries;
use stancelab_pipeline::PreparedTrial;

use crate::error::DiagnoseError;

/// Frames per block of the fitted / held-out split.
pub const BLOCK_FRAMES: usize = 5;

/// Which frames and cells the objective uses, and the measured values there.
#[derive(Clone, Debug)]
pub struct Objective {
    /// Support cells (row-major indices).
    pub cells: Vec<usize>,
    /// Fitted frames (measured frame indices).
    pub fit_frames: Vec<usize>,
    /// Held-out frames.
    pub held_frames: Vec<usize>,
    /// Smallest positive measured reading, Pa.
    pub threshold_pa: f64,
    /// Largest measured reading, Pa.
    pub max_measured_pa: f64,
}

impl Objective {
    /// The objective of a prepared trial.
    ///
    /// # Errors
    /// [`DiagnoseError::Data`] when the stance has fewer than two blocks of frames or no
    /// loaded cell.
    pub fn new(prepared: &PreparedTrial) -> Result<Self, DiagnoseError> {
        let m = &prepared.measured;
        let cells = m.rows * m.cols;
        let frames: Vec<usize> =
            (prepared.stance.first..prepared.stance.end.min(m.frame_count())).collect();
        if frames.len() < 2 * BLOCK_FRAMES {
            return Err(DiagnoseError::Data {
                reason: format!(
                    "the stance has {} frames; calibration needs at least {} (record at a higher rate or choose a longer stance with --stance)",
                    frames.len(),
                    2 * BLOCK_FRAMES
                ),
            });
        }
        let mut loaded = vec![false; cells];
        let mut threshold_pa = f64::INFINITY;
        let mut max_measured_pa = 0.0f64;
        for &f in &frames {
            let Some(frame) = m.frames_pa.get(f * cells..(f + 1) * cells) else {
                continue;
            };
            for (i, &v) in frame.iter().enumerate() {
                if v > 0.0 {
                    loaded[i] = true;
                    threshold_pa = threshold_pa.min(v);
                    max_measured_pa = max_measured_pa.max(v);
                }
            }
        }
        let support = dilate(&loaded, m.rows, m.cols, 2);
        let cells: Vec<usize> = (0..cells).filter(|&i| support[i]).collect();
        if cells.is_empty() {
            return Err(DiagnoseError::Data {
                reason:
                    "no measured cell is loaded during the stance: nothing to calibrate against"
                        .into(),
            });
        }
        let (fit_frames, held_frames) = frames
            .iter()
            .partition(|&&f| ((f - prepared.stance.first) / BLOCK_FRAMES) % 2 == 0);
        Ok(Self {
            cells,
            fit_frames,
            held_frames,
            threshold_pa: if threshold_pa.is_finite() {
                threshold_pa
            } else {
                0.0
            },
            max_measured_pa,
        })
    }

    /// Every stance frame, fitted and held out, in order.
    #[must_use]
    pub fn all_frames(&self) -> Vec<usize> {
        let mut all = [self.fit_frames.clone(), self.held_frames.clone()].concat();
        all.sort_unstable();
        all
    }

    /// Appends the residuals `(p_sim - p_meas)` in kPa of `frames` x support cells to `out`.
    pub fn residuals_kpa(
        &self,
        measured: &MapSeries,
        simulated: &MapSeries,
        frames: &[usize],
        out: &mut Vec<f64>,
    ) {
        let cells = measured.rows * measured.cols;
        for &f in frames {
            let (Some(m), Some(s)) = (
                measured.frames_pa.get(f * cells..(f + 1) * cells),
                simulated.frames_pa.get(f * cells..(f + 1) * cells),
            ) else {
                continue;
            };
            out.extend(self.cells.iter().map(|&i| {
                let sim = if s[i] < self.threshold_pa { 0.0 } else { s[i] };
                (sim - m[i]) * 1e-3
            }));
        }
    }

    /// Pressure RMSE over `frames`, kPa.
    #[must_use]
    pub fn rmse_kpa(&self, measured: &MapSeries, simulated: &MapSeries, frames: &[usize]) -> f64 {
        let mut r = Vec::new();
        self.residuals_kpa(measured, simulated, frames, &mut r);
        (r.iter().map(|v| v * v).sum::<f64>() / r.len().max(1) as f64).sqrt()
    }
}

/// Cells within `radius` (Chebyshev) of a true cell.
fn dilate(mask: &[bool], rows: usize, cols: usize, radius: usize) -> Vec<bool> {
    let mut out = vec![false; mask.len()];
    for r in 0..rows {
        for c in 0..cols {
            if !mask[r * cols + c] {
                continue;
            }
            for rr in r.saturating_sub(radius)..(r + radius + 1).min(rows) {
                for cc in c.saturating_sub(radius)..(c + radius + 1).min(cols) {
                    out[rr * cols + cc] = true;
                }
            }
        }
    }
    out
}
