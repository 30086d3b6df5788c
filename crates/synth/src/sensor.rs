//! The measuring system: grid, placement, rate, and how it corrupts the true cell pressures.
//!
//! Per frame, in this order: the noiseless area-overlap map (core raster), an optional Gaussian
//! blur (the sensor spreading load to its neighbours), additive Gaussian noise, clipping of
//! negative readings to 0, the threshold (readings below it read 0), the saturation ceiling
//! (readings above it read the ceiling), and the insole mask (masked cells read 0).

use glam::DVec2;
use serde::{Deserialize, Serialize};
use stancelab_core::raster::{gaussian_blur, SensorGrid};

use crate::error::{parameter, SynthError};
use crate::rng::Rng;

/// Most `frames x cells` one synthetic recording may hold (2^24 values, 128 MiB as `f64`).
pub const MAX_SENSOR_VALUES: usize = 1 << 24;

/// A pressure plate (or insole) and what it does to the load on it. Lengths in m, pressures
/// in Pa, rate in Hz, blur width in cells.
///
/// The grid is [`SensorGrid`]'s: cell `(r, c)` covers grid-local
/// `[c, c + 1] col_pitch_m x [r, r + 1] row_pitch_m`, and a grid-local point goes to the lab by
/// a rotation of `angle_rad` about +z then a translation by `origin_m`. The lab is the walking
/// stance's (flat foot's heel at the origin, long axis +x, see
/// [`stancelab_core::gait::WalkingStance::load_frames`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorModel {
    /// The grid and its placement in the lab (its fields stand at this level in JSON).
    #[serde(flatten)]
    pub grid: SensorGrid,
    /// Sampling rate, Hz: frames at `k / rate_hz` from initial contact, each interpolated
    /// linearly in time between the two simulated frames around it.
    pub rate_hz: f64,
    /// Standard deviation of the additive Gaussian noise per cell and frame, Pa.
    pub noise_sd_pa: f64,
    /// Readings below this read 0, Pa (0 = no threshold).
    pub threshold_pa: f64,
    /// Readings above this read this, Pa; `None` = never saturates.
    pub saturation_pa: Option<f64>,
    /// Standard deviation of a Gaussian blur, in cells (along rows and columns alike); `None`
    /// = no blur. The kernel is cut at 3 SD and normalised, so load is only lost off the grid.
    pub blur_sigma_cells: Option<f64>,
    /// Mask the cells outside the sole outline (seen from above, foot flat), as an insole's
    /// or a footprint mask's cells: a cell is kept when its centre or a corner lies inside.
    /// The outline is the flat foot's, so at push-off, when the toes roll about 1 cm forward,
    /// up to about 9 % of the load falls on masked cells (`tests/sensor_effects.rs`).
    pub insole_mask: bool,
}

impl SensorModel {
    /// An emed-like plate: 5 mm cells (4 sensors/cm2), 100 Hz, 32 x 92 cells under the walking
    /// stance's foot (0.16 m across, 0.46 m along from 30 mm behind the heel), 2 kPa noise,
    /// 5 kPa threshold, 1270 kPa ceiling, no blur, no mask. Typical figures, not one device's
    /// data sheet.
    #[must_use]
    pub fn emed_like() -> Self {
        Self {
            grid: SensorGrid::aligned(32, 92, 0.005, 0.005, DVec2::new(-0.03, -0.08)),
            rate_hz: 100.0,
            noise_sd_pa: 2e3,
            threshold_pa: 5e3,
            saturation_pa: Some(1.27e6),
            blur_sigma_cells: None,
            insole_mask: false,
        }
    }

    /// The same plate with no corruption at all: no noise, threshold, saturation, blur or mask.
    #[must_use]
    pub fn ideal(mut self) -> Self {
        self.noise_sd_pa = 0.0;
        self.threshold_pa = 0.0;
        self.saturation_pa = None;
        self.blur_sigma_cells = None;
        self.insole_mask = false;
        self
    }

    /// The core raster grid.
    #[must_use]
    pub fn grid(&self) -> SensorGrid {
        self.grid
    }

    /// Sensor frame times over a stance of `duration_s`, s: `k / rate_hz` up to the end.
    #[must_use]
    pub fn sample_times(&self, duration_s: f64) -> Vec<f64> {
        // The relative 1e-9 keeps a last sample that lands on the end up to rounding.
        let last = (duration_s * self.rate_hz * (1.0 + 1e-9)).floor() as usize;
        (0..=last).map(|k| k as f64 / self.rate_hz).collect()
    }

    /// Checks the sensor for a stance of `duration_s`.
    ///
    /// # Errors
    /// [`SynthError::Parameter`] naming the first bad value; [`SynthError::Raster`] for a bad
    /// grid.
    pub fn validate(&self, duration_s: f64) -> Result<(), SynthError> {
        self.grid().validate()?;
        if !(self.rate_hz.is_finite() && (1.0..=20_000.0).contains(&self.rate_hz)) {
            return Err(parameter(
                "sensor.rate_hz",
                self.rate_hz,
                "a sampling rate between 1 and 20000 Hz (plates: 50-500 Hz)",
            ));
        }
        let frames = (duration_s * self.rate_hz).floor() + 1.0;
        if frames * self.grid().len() as f64 > MAX_SENSOR_VALUES as f64 {
            return Err(parameter(
                "sensor.rate_hz",
                self.rate_hz,
                "frames x cells at most 2^24: lower the rate or the grid size",
            ));
        }
        for (name, value) in [
            ("sensor.noise_sd_pa", self.noise_sd_pa),
            ("sensor.threshold_pa", self.threshold_pa),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(parameter(
                    name,
                    value,
                    "a finite pressure >= 0, Pa (e.g. 2000 for 2 kPa)",
                ));
            }
        }
        if let Some(ceiling) = self.saturation_pa {
            if !(ceiling.is_finite() && ceiling > self.threshold_pa) {
                return Err(parameter(
                    "sensor.saturation_pa",
                    ceiling,
                    "a finite ceiling above the threshold, Pa (emed: 1.27e6)",
                ));
            }
        }
        if let Some(sigma) = self.blur_sigma_cells {
            if !(sigma.is_finite() && sigma > 0.0 && sigma <= 20.0) {
                return Err(parameter(
                    "sensor.blur_sigma_cells",
                    sigma,
                    "a blur SD between 0 and 20 cells, or None for no blur",
                ));
            }
        }
        Ok(())
    }

    /// Turns one noiseless map (row-major `rows x cols`, Pa) into a reading, in place.
    ///
    /// `mask[i]` is true for a real sensor. `scratch` is reused between frames.
    pub(crate) fn read_frame(
        &self,
        map_pa: &mut [f64],
        mask: &[bool],
        rng: &mut Rng,
        scratch: &mut Vec<f64>,
    ) {
        if let Some(sigma) = self.blur_sigma_cells {
            gaussian_blur(map_pa, self.grid.rows, self.grid.cols, sigma, scratch);
        }
        for (value, &sensor) in map_pa.iter_mut().zip(mask) {
            let mut v = *value;
            if self.noise_sd_pa > 0.0 {
                v += self.noise_sd_pa * rng.normal();
            }
            v = v.max(0.0);
            if v < self.threshold_pa {
                v = 0.0;
            }
            if let Some(ceiling) = self.saturation_pa {
                v = v.min(ceiling);
            }
            *value = if sensor { v } else { 0.0 };
        }
    }
}
