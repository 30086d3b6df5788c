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
    /// the nominal one, relative to the lowest-threshold value, %: seed 002 (Results) "keeping
    /// Young's modulus fix to 255 MPa and increasing the threshold from 2.5 to 4.5 mm, one
    /// obtains a variation of 30%", a change from the start of the range.
    pub threshold_change_percent: f64,
    /// Change of the peak from the lowest to the highest modulus at the threshold row nearest
    /// the nominal one, relative to the lowest-modulus value, %: seed 002 "an increase ... from
    /// 200 to 350 MPa causes the maximum peak contact pressure to decrease by 3%".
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
    /// Ray-walk hints per time point, carried along the current threshold row.
    row_hints: Vec<Vec<u32>>,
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
            row_hints: Vec::new(),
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
        if done % nm == 0 {
            self.row_hints.clear();
        }
        let config = self.node(done, base);
        self.peak.push(model.peak_pressure_with_hints(
            stance,
            &config,
            Some(&mut self.row_hints),
        )?);
        Ok(self.peak.len() < total)
    }

    /// The EDEM settings of node `index` (threshold-major).
    fn node(&self, index: usize, base: &AnkleConfig) -> AnkleConfig {
        let nm = self.moduli_pa.len().max(1);
        AnkleConfig {
            model: ContactModel::Edem,
            threshold_m: self
                .thresholds_m
                .get(index / nm)
                .copied()
                .unwrap_or(base.threshold_m),
            ligament_modulus_pa: self
                .moduli_pa
                .get(index % nm)
                .copied()
                .unwrap_or(base.ligament_modulus_pa),
            ..*base
        }
    }

    /// All nodes of threshold row `row`, as [`SensitivityRun::step`] runs them (hints carried
    /// along the row from fresh ones), so rows run in parallel give the same bits.
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    fn row(
        &self,
        model: &AnkleModel,
        stance: &[StancePoint],
        base: &AnkleConfig,
        row: usize,
    ) -> Result<Vec<f64>, AnkleError> {
        let nm = self.moduli_pa.len();
        let mut hints = Vec::new();
        (row * nm..(row + 1) * nm)
            .map(|k| model.peak_pressure_with_hints(stance, &self.node(k, base), Some(&mut hints)))
            .collect()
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
    let cancelled = |done: usize| AnkleError::InvalidParameter {
        name: "sensitivity run (cancelled at node)",
        value: done as f64,
        expected: "the progress callback to return true to continue",
    };
    // Natively, rows run in parallel, one batch of rows per thread at a time; progress is
    // reported node by node after each batch (cancelling stops before the next batch).
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    {
        use rayon::prelude::*;
        let rows = run.thresholds_m.len();
        let batch = rayon::current_num_threads().max(1);
        for first in (0..rows).step_by(batch) {
            let done: Vec<Result<Vec<f64>, AnkleError>> = (first..(first + batch).min(rows))
                .into_par_iter()
                .map(|row| run.row(model, stance, base, row))
                .collect();
            for row in done {
                for value in row? {
                    run.peak.push(value);
                    let (done, total) = run.progress();
                    if !progress(done, total) {
                        return Err(cancelled(done));
                    }
                }
            }
        }
        run.finish(base)
    }
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    loop {
        let more = run.step(model, stance, base)?;
        let (done, total) = run.progress();
        if !progress(done, total) {
            return Err(cancelled(done));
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
        threshold_change_percent: relative(at(0, jm), at(nt - 1, jm), at(0, jm)),
        modulus_change_percent: relative(at(it, 0), at(it, nm - 1), at(it, 0)),
        thresholds_m,
        moduli_pa,
        peak_pressure_pa: peak,
        gradient_threshold_pa_per_m: gt,
        gradient_modulus_pa_per_pa: gm,
    }
}
