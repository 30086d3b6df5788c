//! The maps a page scrubs through, kept once in wasm memory as kPa `f32` (what a canvas draws),
//! and the per-frame series (force, peak, contact area, centre of pressure) charted beside them.

use glam::DVec2;
use stancelab_compare::{MapSeries, CONTACT_THRESHOLD_PA};
use stancelab_core::raster::SensorGrid;

/// Which of the three maps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// The measured recording.
    Measured,
    /// The simulation rasterised onto the measured grid.
    Simulated,
    /// Simulated minus measured.
    Difference,
}

impl Which {
    /// `measured`, `simulated` or `difference`; `None` for anything else.
    #[must_use]
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "measured" => Some(Self::Measured),
            "simulated" => Some(Self::Simulated),
            "difference" => Some(Self::Difference),
            _ => None,
        }
    }
}

/// Measured, simulated and difference maps of every frame, kPa, row-major `frames x rows x cols`.
///
/// The three buffers are allocated once, when the session is made; a new simulation is copied
/// into them in place, so their addresses never change (views over them still break when wasm
/// memory grows: see the session's invalidation rule).
#[derive(Clone, Debug)]
pub struct MapStore {
    cells: usize,
    measured_kpa: Vec<f32>,
    simulated_kpa: Vec<f32>,
    difference_kpa: Vec<f32>,
}

fn kpa(pa: f64) -> f32 {
    (pa * 1e-3) as f32
}

impl MapStore {
    /// The measured maps, with the simulated ones zero until [`MapStore::set_simulated`].
    #[must_use]
    pub fn new(measured: &MapSeries) -> Self {
        let measured_kpa: Vec<f32> = measured.frames_pa.iter().map(|&p| kpa(p)).collect();
        let n = measured_kpa.len();
        Self {
            cells: measured.cells(),
            difference_kpa: measured_kpa.iter().map(|m| -m).collect(),
            measured_kpa,
            simulated_kpa: vec![0.0; n],
        }
    }

    /// Copies a simulation (on the measured grid and frames) in, and updates the difference.
    /// Cells past the simulated series' length (there are none when the pipeline made it) are 0.
    pub fn set_simulated(&mut self, simulated: &MapSeries) {
        let mut values = simulated.frames_pa.iter();
        for ((s, d), m) in self
            .simulated_kpa
            .iter_mut()
            .zip(self.difference_kpa.iter_mut())
            .zip(&self.measured_kpa)
        {
            *s = values.next().map_or(0.0, |&p| kpa(p));
            *d = *s - *m;
        }
    }

    /// Cells per frame.
    #[must_use]
    pub fn cells(&self) -> usize {
        self.cells
    }

    /// Number of frames.
    #[must_use]
    pub fn frame_count(&self) -> usize {
        self.measured_kpa.len().checked_div(self.cells).unwrap_or(0)
    }

    /// Frame `f` of `which`, kPa; `None` past the last frame.
    #[must_use]
    pub fn frame(&self, which: Which, f: usize) -> Option<&[f32]> {
        let all = match which {
            Which::Measured => &self.measured_kpa,
            Which::Simulated => &self.simulated_kpa,
            Which::Difference => &self.difference_kpa,
        };
        let start = f.checked_mul(self.cells)?;
        all.get(start..start.checked_add(self.cells)?)
    }

    /// The largest value of the measured and simulated maps over every frame, kPa: the shared
    /// colour scale (0 when nothing is loaded).
    #[must_use]
    pub fn max_kpa(&self) -> f32 {
        self.measured_kpa
            .iter()
            .chain(&self.simulated_kpa)
            .copied()
            .fold(0.0, f32::max)
    }

    /// The largest `|simulated - measured|` over every frame, kPa.
    #[must_use]
    pub fn max_abs_difference_kpa(&self) -> f32 {
        self.difference_kpa
            .iter()
            .map(|d| d.abs())
            .fold(0.0, f32::max)
    }

    /// The cell of frame `f`'s largest value (for the difference: largest magnitude); `None`
    /// when every cell is zero or `f` is past the end. Ties go to the first cell.
    #[must_use]
    pub fn peak_cell(&self, which: Which, f: usize) -> Option<usize> {
        let frame = self.frame(which, f)?;
        let magnitude = |v: f32| {
            if which == Which::Difference {
                v.abs()
            } else {
                v
            }
        };
        let mut best: Option<(usize, f32)> = None;
        for (cell, &v) in frame.iter().enumerate() {
            let m = magnitude(v);
            if m > 0.0 && best.is_none_or(|(_, b)| m > b) {
                best = Some((cell, m));
            }
        }
        best.map(|(cell, _)| cell)
    }
}

/// Per-frame quantities of one map series, one value per frame each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameSeries {
    /// Sum of pressure x cell area, N.
    pub force_n: Vec<f64>,
    /// Largest cell pressure, kPa.
    pub peak_kpa: Vec<f64>,
    /// Cells above the comparison's contact threshold x cell area, cm2.
    pub contact_area_cm2: Vec<f64>,
    /// Centre of pressure, grid frame, m (NaN without load).
    pub cop_grid_m: Vec<DVec2>,
    /// The same in the lab frame, m.
    pub cop_lab_m: Vec<DVec2>,
}

impl FrameSeries {
    /// The series of `maps`, placed in the lab by `grid` (`lab = origin + R(angle) local`).
    #[must_use]
    pub fn of(maps: &MapSeries, grid: &SensorGrid) -> Self {
        let mut out = Self::default();
        let cells = maps.cells();
        if cells == 0 {
            return out;
        }
        let (sin, cos) = libm::sincos(grid.angle_rad);
        for frame in maps.frames_pa.chunks_exact(cells) {
            let (mut sum_pa, mut peak_pa, mut loaded) = (0.0, 0.0_f64, 0usize);
            let mut moment = DVec2::ZERO;
            for (cell, &p) in frame.iter().enumerate() {
                sum_pa += p;
                peak_pa = peak_pa.max(p);
                if p > CONTACT_THRESHOLD_PA {
                    loaded += 1;
                }
                moment += p * maps.cell_centre_m(cell);
            }
            let cop = if sum_pa > 0.0 {
                moment / sum_pa
            } else {
                DVec2::NAN
            };
            out.force_n.push(sum_pa * maps.cell_area_m2);
            out.peak_kpa.push(peak_pa * 1e-3);
            out.contact_area_cm2
                .push(loaded as f64 * maps.cell_area_m2 * 1e4);
            out.cop_grid_m.push(cop);
            out.cop_lab_m.push(
                grid.origin_m + DVec2::new(cos * cop.x - sin * cop.y, sin * cop.x + cos * cop.y),
            );
        }
        out
    }

    /// One named quantity (`force_n`, `peak_kpa`, `contact_area_cm2`, `cop_x_m`, `cop_y_m`,
    /// `cop_lab_x_m`, `cop_lab_y_m`); `None` for another name.
    #[must_use]
    pub fn quantity(&self, name: &str) -> Option<Vec<f64>> {
        let xs = |v: &[DVec2]| v.iter().map(|c| c.x).collect();
        let ys = |v: &[DVec2]| v.iter().map(|c| c.y).collect();
        Some(match name {
            "force_n" => self.force_n.clone(),
            "peak_kpa" => self.peak_kpa.clone(),
            "contact_area_cm2" => self.contact_area_cm2.clone(),
            "cop_x_m" => xs(&self.cop_grid_m),
            "cop_y_m" => ys(&self.cop_grid_m),
            "cop_lab_x_m" => xs(&self.cop_lab_m),
            "cop_lab_y_m" => ys(&self.cop_lab_m),
            _ => return None,
        })
    }
}

/// The names [`FrameSeries::quantity`] knows, for error messages.
pub const SERIES_QUANTITIES: &str =
    "force_n, peak_kpa, contact_area_cm2, cop_x_m, cop_y_m, cop_lab_x_m, cop_lab_y_m";
