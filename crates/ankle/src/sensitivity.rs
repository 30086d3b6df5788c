//! Global sensitivity of the EDEM peak pressure to the spring length threshold and the
//! ligaments' Young's modulus (seed 002, "Sensitivity analysis", Fig. 7): a grid over
//! [2.5, 4.5] mm x [200, 350] MPa (20 x 20 in the paper).

use serde::{Deserialize, Serialize};

use crate::curve::StancePoint;
use crate::error::AnkleError;
use crate::simulate::{AnkleConfig, AnkleModel, ContactModel};

/// The grid to sweep (SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SensitivityGrid {
    /// Threshold range, m.
    pub threshold_m: (f64, f64),
    /// Ligament modulus range, Pa.
    pub ligament_modulus_pa: (f64, f64),
    /// Threshold samples.
    pub threshold_steps: usize,
    /// Modulus samples.
    pub modulus_steps: usize,
}

impl Default for SensitivityGrid {
    fn default() -> Self {
        Self {
            threshold_m: (0.0025, 0.0045),
            ligament_modulus_pa: (200e6, 350e6),
            threshold_steps: 20,
            modulus_steps: 20,
        }
    }
}

/// The peak-pressure surface and its gradient.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensitivitySurface {
    /// Threshold samples, m.
    pub thresholds_m: Vec<f64>,
    /// Modulus samples, Pa.
    pub moduli_pa: Vec<f64>,
    /// Maximum over stance of the peak pressure, Pa, row-major (threshold rows x modulus columns).
    pub peak_pressure_pa: Vec<f64>,
    /// d(peak)/d(threshold), Pa/m, same layout (central differences, one-sided at the edges).
    pub gradient_threshold_pa_per_m: Vec<f64>,
    /// d(peak)/d(modulus), Pa/Pa, same layout.
    pub gradient_modulus_pa_per_pa: Vec<f64>,
    /// Change of the peak from the lowest to the highest threshold at the modulus column nearest
    /// the nominal one, relative to the nominal-threshold value, %.
    pub threshold_change_percent: f64,
    /// Change of the peak from the lowest to the highest modulus at the threshold row nearest
    /// the nominal one, relative to the nominal value, %.
    pub modulus_change_percent: f64,
}

fn samples(range: (f64, f64), steps: usize) -> Vec<f64> {
    if steps <= 1 {
        return vec![range.0];
    }
    (0..steps)
        .map(|i| range.0 + (range.1 - range.0) * i as f64 / (steps - 1) as f64)
        .collect()
}

/// A sweep in progress, one grid node per [`SensitivityRun::step`] (for a Web Worker that
/// reports progress between nodes).
#[derive(Clone, Debug)]
pub struct SensitivityRun {
    thresholds_m: Vec<f64>,
    moduli_pa: Vec<f64>,
    peak: Vec<f64>,
}

impl SensitivityRun {
    /// Prepares the sweep.
    ///
    /// # Errors
    /// [`AnkleError::InvalidParameter`] for no nodes or more than 10000.
    pub fn new(grid: &SensitivityGrid) -> Result<Self, AnkleError> {
        let nodes = grid.threshold_steps.saturating_mul(grid.modulus_steps);
        if nodes == 0 || nodes > 10_000 {
            return Err(AnkleError::InvalidParameter {
                name: "sensitivity grid nodes",
                value: nodes as f64,
                expected: "between 1 and 10000 grid nodes",
            });
        }
        Ok(Self {
            thresholds_m: samples(grid.threshold_m, grid.threshold_steps),
            moduli_pa: samples(grid.ligament_modulus_pa, grid.modulus_steps),
            peak: Vec::with_capacity(nodes),
        })
    }

    /// Nodes done and in total.
    #[must_use]
    pub fn progress(&self) -> (usize, usize) {
        (
            self.peak.len(),
            self.thresholds_m.len() * self.moduli_pa.len(),
        )
    }

    /// Runs the next node (threshold-major); returns `false` once all are done.
    ///
    /// # Errors
    /// The node's [`AnkleError`].
    pub fn step(
        &mut self,
        model: &AnkleModel,
        stance: &[StancePoint],
        base: &AnkleConfig,
    ) -> Result<bool, AnkleError> {
        let (done, total) = self.progress();
        if done >= total {
            return Ok(false);
        }
        let nm = self.moduli_pa.len();
        let config = AnkleConfig {
            model: ContactModel::Edem,
            threshold_m: self.thresholds_m[done / nm],
            ligament_modulus_pa: self.moduli_pa[done % nm],
            ..*base
        };
        let solution = model.simulate(stance, &config)?;
        self.peak
            .push(solution.peak_point().map_or(0.0, |p| p.peak_pressure_pa));
        Ok(self.peak.len() < total)
    }

    /// The surface, gradients and relative changes through the node nearest `base`.
    ///
    /// # Errors
    /// [`AnkleError::InvalidParameter`] if nodes are still to run.
    pub fn finish(self, base: &AnkleConfig) -> Result<SensitivitySurface, AnkleError> {
        let (done, total) = self.progress();
        if done < total {
            return Err(AnkleError::InvalidParameter {
                name: "sensitivity nodes done",
                value: done as f64,
                expected: "all grid nodes run before finish",
            });
        }
        Ok(surface(self.thresholds_m, self.moduli_pa, self.peak, base))
    }
}

/// Runs EDEM at every grid node (threshold-major) and calls `progress(done, total)` after each;
/// returning `false` from it cancels with [`AnkleError::InvalidParameter`] ("cancelled").
///
/// # Errors
/// The first [`AnkleError`] of any run (naming the time point), or a grid with no samples.
pub fn sensitivity(
    model: &AnkleModel,
    stance: &[StancePoint],
    base: &AnkleConfig,
    grid: &SensitivityGrid,
    mut progress: impl FnMut(usize, usize) -> bool,
) -> Result<SensitivitySurface, AnkleError> {
    let mut run = SensitivityRun::new(grid)?;
    loop {
        let more = run.step(model, stance, base)?;
        let (done, total) = run.progress();
        if !progress(done, total) {
            return Err(AnkleError::InvalidParameter {
                name: "sensitivity run (cancelled at node)",
                value: done as f64,
                expected: "the progress callback to return true to continue",
            });
        }
        if !more {
            return run.finish(base);
        }
    }
}

fn surface(
    thresholds_m: Vec<f64>,
    moduli_pa: Vec<f64>,
    peak: Vec<f64>,
    base: &AnkleConfig,
) -> SensitivitySurface {
    let (nt, nm) = (thresholds_m.len(), moduli_pa.len());
    let at = |i: usize, j: usize| peak[i * nm + j];
    let diff = |values: &[f64], lo: usize, hi: usize, f: &dyn Fn(usize) -> f64| {
        if hi > lo {
            (f(hi) - f(lo)) / (values[hi] - values[lo])
        } else {
            0.0
        }
    };
    let mut gt = Vec::with_capacity(nt * nm);
    let mut gm = Vec::with_capacity(nt * nm);
    for i in 0..nt {
        for j in 0..nm {
            let (i0, i1) = (i.saturating_sub(1), (i + 1).min(nt - 1));
            let (j0, j1) = (j.saturating_sub(1), (j + 1).min(nm - 1));
            gt.push(diff(&thresholds_m, i0, i1, &|k| at(k, j)));
            gm.push(diff(&moduli_pa, j0, j1, &|k| at(i, k)));
        }
    }
    let nearest = |values: &[f64], x: f64| {
        (0..values.len())
            .min_by(|&a, &b| (values[a] - x).abs().total_cmp(&(values[b] - x).abs()))
            .unwrap_or(0)
    };
    let (it, jm) = (
        nearest(&thresholds_m, base.threshold_m),
        nearest(&moduli_pa, base.ligament_modulus_pa),
    );
    let relative = |a: f64, b: f64, reference: f64| {
        if reference > 0.0 {
            100.0 * (b - a) / reference
        } else {
            0.0
        }
    };
    SensitivitySurface {
        threshold_change_percent: relative(at(0, jm), at(nt - 1, jm), at(it, jm)),
        modulus_change_percent: relative(at(it, 0), at(it, nm - 1), at(it, jm)),
        thresholds_m,
        moduli_pa,
        peak_pressure_pa: peak,
        gradient_threshold_pa_per_m: gt,
        gradient_modulus_pa_per_pa: gm,
    }
}
