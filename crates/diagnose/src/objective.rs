//! The calibration objective: pressure-map error on the measured grid, in kPa.
//!
//! Seed 000 section 2.2 calibrated k, c and the contact-geometry position by minimising the
//! feedback forces of its tracking simulation. stancelab's simulation is load-driven (the
//! measured vertical force and centre of pressure drive height, pitch and roll), so force and
//! centre of pressure are matched by construction and the information left is in the maps:
//! the objective is the sum over fitted frames `f` and support cells `i` of
//! `(E[reading of p_sim(f, i)] - p_meas(f, i))^2` in kPa^2. Reported as RMSE in kPa,
//! `sqrt(mean((p_sim - p_meas)^2))` over the same cells and frames.
//!
//! - Support: cells loaded in any measured frame of the stance, dilated by two cells (so load
//!   the simulation puts next to the footprint counts).
//! - Frames: the stance's measured frames in blocks of [`BLOCK_FRAMES`]; even blocks are fitted,
//!   odd blocks held out (blocked so that a held-out frame is not a near-copy of a fitted one).
//!   A stance too short for [`MIN_HELD_BLOCKS`] held-out blocks of that size (under 50 frames)
//!   is cut into shorter blocks ([`block_frames`]), so that the sign-flip test over the
//!   held-out blocks can reach significance at all: with `b` blocks its smallest p-value is
//!   `2^-b` (two blocks could never pass `p < 0.05`).
//! - The simulated maps are read through the sensor as the data were: a reading is the value
//!   plus Gaussian noise of SD `sigma`, and 0 below the threshold `theta` (the smallest positive
//!   measured reading). The simulated value `p` is compared through its expected reading,
//!   `E = p (1 - Phi(a)) + sigma phi(a)`, `a = (theta - p) / sigma` (the mean of a normal
//!   censored below `theta`). Unlike a hard threshold (`p < theta` reads 0) it is smooth in the
//!   model's parameters, so finite differences see the trend and not cells flipping across the
//!   threshold, and it is unbiased at the footprint's edge, where noise lifts some cells below
//!   the threshold over it. With `sigma = 0` (noise not estimated) it is the hard threshold.
//!   `sigma` comes from the residual field at the start model ([`Objective::with_noise`],
//!   [`crate::cluster::noise_sigma_kpa`]: blind to smooth misfit).
//! - Reported errors (RMSE, held-out gains, the residual field of the significance test) read
//!   the simulated map through the hard threshold, as a user comparing the two maps sees it.

use stancelab_compare::MapSeries;
use stancelab_pipeline::PreparedTrial;

use crate::error::DiagnoseError;

/// Frames per block of the fitted / held-out split (the most; see [`block_frames`]).
pub const BLOCK_FRAMES: usize = 5;

/// Fewest held-out blocks a stance is split into when it has the frames for them: five, the
/// fewest whose sign-flip test can reach `p < 0.05` (`2^-5 = 0.031`).
pub const MIN_HELD_BLOCKS: usize = 5;

/// Frames per block for a stance of `frames` frames: [`BLOCK_FRAMES`], or fewer (down to one)
/// when that would leave under [`MIN_HELD_BLOCKS`] held-out blocks.
#[must_use]
pub fn block_frames(frames: usize) -> usize {
    (frames / (2 * MIN_HELD_BLOCKS)).clamp(1, BLOCK_FRAMES)
}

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
    /// Sensor noise SD the simulated values are read through, Pa (0: a hard threshold).
    pub noise_pa: f64,
}

impl Objective {
    /// The objective of a prepared trial.
    ///
    /// # Errors
    /// [`DiagnoseError::StanceTooShort`] when the stance has fewer than two blocks of frames;
    /// [`DiagnoseError::Data`] when no cell is loaded.
    pub fn new(prepared: &PreparedTrial) -> Result<Self, DiagnoseError> {
        let m = prepared.measured();
        let cells = m.rows * m.cols;
        let frames: Vec<usize> =
            (prepared.stance().first..prepared.stance().end.min(m.frame_count())).collect();
        if frames.len() < 2 * BLOCK_FRAMES {
            return Err(DiagnoseError::StanceTooShort {
                frames: frames.len(),
                needed: 2 * BLOCK_FRAMES,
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
        let block = block_frames(frames.len());
        let (fit_frames, held_frames) = frames
            .iter()
            .partition(|&&f| ((f - prepared.stance().first) / block) % 2 == 0);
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
            noise_pa: 0.0,
        })
    }

    /// The same objective reading simulated values through noise of SD `noise_pa`.
    #[must_use]
    pub fn with_noise(mut self, noise_pa: f64) -> Self {
        self.noise_pa = if noise_pa.is_finite() {
            noise_pa.max(0.0)
        } else {
            0.0
        };
        self
    }

    /// This objective with the noise SD estimated from the residual field of `model` (read
    /// through the hard threshold) by [`crate::cluster::noise_sigma_kpa`]. One simulation.
    ///
    /// # Errors
    /// The pipeline's, for a model it cannot simulate.
    pub fn with_estimated_noise(
        self,
        forward: &crate::Forward<'_>,
        model: &stancelab_pipeline::ModelConfig,
    ) -> Result<Self, DiagnoseError> {
        let hard = self.with_noise(0.0);
        let frames = hard.all_frames();
        let measured = forward.prepared().measured();
        let maps = forward.maps(model, &frames)?;
        let values = hard.residual_field(measured, &maps, &frames);
        let sigma_kpa = crate::cluster::noise_sigma_kpa(&crate::cluster::Field {
            values_kpa: &values,
            frames: &frames,
            rows: measured.rows,
            cols: measured.cols,
        });
        Ok(hard.with_noise(sigma_kpa * 1e3))
    }

    /// The reported residual field `p_sim - p_meas`, kPa, of `frames` over the whole grid
    /// (frame-major, row-major cells; 0 off the support cells; hard threshold).
    #[must_use]
    pub fn residual_field(
        &self,
        measured: &MapSeries,
        simulated: &MapSeries,
        frames: &[usize],
    ) -> Vec<f64> {
        let n = measured.rows * measured.cols;
        let mut out = vec![0.0; frames.len() * n];
        let mut r = Vec::with_capacity(self.cells.len());
        for (k, &f) in frames.iter().enumerate() {
            r.clear();
            self.reading_residuals_kpa(measured, simulated, &[f], &mut r);
            for (&i, v) in self.cells.iter().zip(&r) {
                if let Some(o) = out.get_mut(k * n + i) {
                    *o = *v;
                }
            }
        }
        out
    }

    /// The expected reading of a simulated value `p_pa` (module docs), Pa.
    #[must_use]
    pub fn expected_reading_pa(&self, p_pa: f64) -> f64 {
        let (theta, sigma) = (self.threshold_pa, self.noise_pa);
        if sigma <= 0.0 {
            return if p_pa < theta { 0.0 } else { p_pa };
        }
        let a = (theta - p_pa) / sigma;
        // 1 - Phi(a) and phi(a).
        let survival = 0.5 * libm::erfc(a / std::f64::consts::SQRT_2);
        let density = libm::exp(-0.5 * a * a) / (2.0 * std::f64::consts::PI).sqrt();
        p_pa * survival + sigma * density
    }

    /// Every stance frame, fitted and held out, in order.
    #[must_use]
    pub fn all_frames(&self) -> Vec<usize> {
        let mut all = [self.fit_frames.clone(), self.held_frames.clone()].concat();
        all.sort_unstable();
        all
    }

    /// Appends the fitting residuals `(E[reading of p_sim] - p_meas)` in kPa of `frames` x
    /// support cells to `out` (the censored expected reading of the module docs).
    pub fn residuals_kpa(
        &self,
        measured: &MapSeries,
        simulated: &MapSeries,
        frames: &[usize],
        out: &mut Vec<f64>,
    ) {
        self.each_residual(measured, simulated, frames, out, |p| {
            self.expected_reading_pa(p)
        });
    }

    /// Appends the reported residuals in kPa: the simulated value read through the hard
    /// threshold (below it reads 0), as a user comparing the two maps sees them.
    pub fn reading_residuals_kpa(
        &self,
        measured: &MapSeries,
        simulated: &MapSeries,
        frames: &[usize],
        out: &mut Vec<f64>,
    ) {
        let theta = self.threshold_pa;
        self.each_residual(measured, simulated, frames, out, |p| {
            if p < theta {
                0.0
            } else {
                p
            }
        });
    }

    fn each_residual(
        &self,
        measured: &MapSeries,
        simulated: &MapSeries,
        frames: &[usize],
        out: &mut Vec<f64>,
        read: impl Fn(f64) -> f64,
    ) {
        let cells = measured.rows * measured.cols;
        for &f in frames {
            let (Some(m), Some(s)) = (
                measured.frames_pa.get(f * cells..(f + 1) * cells),
                simulated.frames_pa.get(f * cells..(f + 1) * cells),
            ) else {
                continue;
            };
            out.extend(
                self.cells
                    .iter()
                    .filter_map(|&i| Some((read(*s.get(i)?) - m.get(i)?) * 1e-3)),
            );
        }
    }

    /// The held-out frames in their blocks of [`block_frames`] (runs of consecutive frames), in
    /// order: the units of the sign-flip test ([`crate::noise::sign_flip_p`]).
    #[must_use]
    pub fn held_blocks(&self) -> Vec<Vec<usize>> {
        let mut blocks: Vec<Vec<usize>> = Vec::new();
        for &f in &self.held_frames {
            match blocks.last_mut() {
                Some(b) if b.last().is_some_and(|&l| l + 1 == f) => b.push(f),
                _ => blocks.push(vec![f]),
            }
        }
        blocks
    }

    /// Sum of squared reported residuals ([`Objective::reading_residuals_kpa`]) per held-out
    /// block ([`Objective::held_blocks`]), kPa^2.
    #[must_use]
    pub fn held_block_sse_kpa2(&self, measured: &MapSeries, simulated: &MapSeries) -> Vec<f64> {
        let mut r = Vec::new();
        self.held_blocks()
            .iter()
            .map(|b| {
                r.clear();
                self.reading_residuals_kpa(measured, simulated, b, &mut r);
                r.iter().map(|v| v * v).sum()
            })
            .collect()
    }

    /// Reported pressure RMSE over `frames` ([`Objective::reading_residuals_kpa`]), kPa.
    #[must_use]
    pub fn rmse_kpa(&self, measured: &MapSeries, simulated: &MapSeries, frames: &[usize]) -> f64 {
        let mut r = Vec::new();
        self.reading_residuals_kpa(measured, simulated, frames, &mut r);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn objective(threshold_pa: f64, noise_pa: f64) -> Objective {
        Objective {
            cells: vec![],
            fit_frames: vec![],
            held_frames: vec![],
            threshold_pa,
            max_measured_pa: 0.0,
            noise_pa: 0.0,
        }
        .with_noise(noise_pa)
    }

    /// The expected reading against a Monte Carlo of the sensor itself (value plus N(0, s^2)
    /// noise, 0 below the threshold), 400 000 draws per value: within 4 standard errors.
    #[test]
    fn expected_reading_matches_a_simulated_sensor() {
        let (theta, sigma) = (15e3, 6e3);
        let o = objective(theta, sigma);
        let mut rng = stancelab_synth::Rng::new(7);
        for p in [0.0, 5e3, 12e3, 15e3, 20e3, 60e3] {
            let n = 400_000;
            let draws: Vec<f64> = (0..n)
                .map(|_| {
                    let v = p + sigma * rng.normal();
                    if v < theta {
                        0.0
                    } else {
                        v
                    }
                })
                .collect();
            let mean = draws.iter().sum::<f64>() / n as f64;
            let var = draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            let se = (var / n as f64).sqrt();
            let e = o.expected_reading_pa(p);
            assert!(
                (e - mean).abs() < 4.0 * se + 1e-9,
                "p {p}: formula {e}, simulated {mean} +- {se}"
            );
        }
    }

    /// Long stances keep five-frame blocks; short ones get shorter blocks, so that they have
    /// five held-out blocks when they have the frames.
    #[test]
    fn block_length_follows_the_stance() {
        assert_eq!(block_frames(120), BLOCK_FRAMES);
        assert_eq!(block_frames(60), BLOCK_FRAMES);
        assert_eq!(block_frames(50), BLOCK_FRAMES);
        assert_eq!(block_frames(49), 4);
        assert_eq!(block_frames(21), 2);
        assert_eq!(block_frames(10), 1);
        for n in [10, 16, 21, 33, 48, 49] {
            let b = block_frames(n);
            assert!(n / b / 2 >= MIN_HELD_BLOCKS, "{n} frames in blocks of {b}");
        }
    }

    /// Without noise the reading is the hard threshold; far above it, the value itself.
    #[test]
    fn expected_reading_limits() {
        let hard = objective(5e3, 0.0);
        assert_eq!(hard.expected_reading_pa(4.9e3), 0.0);
        assert_eq!(hard.expected_reading_pa(5e3), 5e3);
        let noisy = objective(5e3, 2e3);
        assert!((noisy.expected_reading_pa(100e3) - 100e3).abs() < 1e-6);
        // Noise readings over the threshold where nothing is loaded: s phi(theta / s).
        let phi = libm::exp(-0.5f64 * 2.5 * 2.5) / (2.0 * std::f64::consts::PI).sqrt();
        assert!((noisy.expected_reading_pa(0.0) - 2e3 * phi).abs() < 1e-9);
        // A negative or non-finite noise SD is treated as none.
        assert_eq!(objective(5e3, f64::NAN).noise_pa, 0.0);
        assert_eq!(objective(5e3, -1.0).noise_pa, 0.0);
    }
}
