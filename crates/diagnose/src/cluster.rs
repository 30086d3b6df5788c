//! Where and when the simulation disagrees with the measurement, and whether that is more than
//! noise: a cluster-based permutation test on the residual field over sole x time, as
//! pedobarographic statistical parametric mapping does (Pataky et al., the mun104 template's
//! authors; Maris and Oostenveld 2007 for the cluster statistic).
//!
//! 1. Residual field `r(f, i) = p_sim - p_meas` (kPa) over the stance frames and support cells.
//! 2. Noise level `sigma` from the field itself, robustly and blind to smooth misfit: the MAD of
//!    each cell's difference from the mean of its four neighbours, scaled by `1.4826 / sqrt(1.25)`
//!    (for white noise the difference has variance `1.25 sigma^2`).
//! 3. Cells with `r > z sigma` (positive clusters) or `r < -z sigma` (negative) are joined to
//!    their 4 neighbours in the frame and to the same cell in the frames before and after; a
//!    cluster's mass is the sum of `|r| / sigma` over its cells.
//! 4. The null is noise alone: [`ClusterOptions::permutations`] fields of independent
//!    `N(0, sigma^2)` on the cells where the residual is non-zero (elsewhere both maps read 0,
//!    the sensor threshold) give the distribution of the largest cluster mass; a cluster's
//!    p-value is `(1 + #{null max >= mass}) / (1 + permutations)` (a Monte Carlo test).
//!    Sign-flip permutations were tried first: flipping whole frames has no power against
//!    misfit that changes sign within the stance (missing damping: too little load while
//!    loading, too much while unloading), and flipping single cells of a large structured
//!    residual percolates into giant null clusters. A sensor whose noise is correlated between
//!    neighbouring cells makes this test liberal.

use serde::Serialize;
use stancelab_compare::{RegionMasks, Subarea};

/// Settings of the test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClusterOptions {
    /// Cluster-forming threshold in noise SDs.
    pub z: f64,
    /// Monte Carlo draws of the noise-only null.
    pub permutations: usize,
    /// Significance level.
    pub alpha: f64,
    /// Seed of the permutations (the test is deterministic).
    pub seed: u64,
}

impl Default for ClusterOptions {
    fn default() -> Self {
        Self {
            z: 3.0,
            permutations: 200,
            alpha: 0.01,
            seed: 0x5eed_000d,
        }
    }
}

/// One cluster of same-signed residual.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cluster {
    /// `1` where the simulation is above the measurement, `-1` below.
    pub sign: i32,
    /// Sum of `|r| / sigma` over its cells.
    pub mass: f64,
    /// Permutation p-value.
    pub p_value: f64,
    /// First and last frame (measured frame indices).
    pub frames: [usize; 2],
    /// Cell-frames in it.
    pub size: usize,
    /// Mean residual over it, kPa.
    pub mean_kpa: f64,
    /// Share of its cell-frames per seed 000 subarea (hindfoot, midfoot, forefoot, other).
    pub subarea_share: [f64; 4],
}

/// The test's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClusterTest {
    /// Noise SD estimated from the field, kPa.
    pub sigma_kpa: f64,
    /// Cluster-forming threshold, kPa.
    pub threshold_kpa: f64,
    /// The 95th percentile of the null's largest cluster mass.
    pub null_mass_95: f64,
    /// Clusters with `p < alpha`, largest mass first (at most 10).
    pub significant: Vec<Cluster>,
}

/// The residual field on the full grid: `frames x rows x cols`, kPa (0 off the support).
pub struct Field<'a> {
    /// Values, frame-major.
    pub values_kpa: &'a [f64],
    /// Frames in the field.
    pub frames: &'a [usize],
    /// Grid rows.
    pub rows: usize,
    /// Grid columns.
    pub cols: usize,
}

struct SplitMix(u64);

impl SplitMix {
    /// A standard normal draw (Box-Muller).
    fn normal(&mut self) -> f64 {
        let u1 = ((self.next() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        let u2 = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        (-2.0 * libm::log(u1)).sqrt() * libm::cos(std::f64::consts::TAU * u2)
    }

    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Robust noise SD of the field (see the module docs), kPa; only cells with a non-zero value
/// and all four neighbours on the grid count.
#[must_use]
pub fn noise_sigma_kpa(field: &Field<'_>) -> f64 {
    let (rows, cols) = (field.rows, field.cols);
    let cells = rows * cols;
    let mut d = Vec::new();
    for frame in field.values_kpa.chunks_exact(cells.max(1)) {
        for r in 1..rows.saturating_sub(1) {
            for c in 1..cols.saturating_sub(1) {
                let i = r * cols + c;
                if frame[i] == 0.0 {
                    continue;
                }
                let mean = 0.25 * (frame[i - 1] + frame[i + 1] + frame[i - cols] + frame[i + cols]);
                d.push(frame[i] - mean);
            }
        }
    }
    let m = median(&mut d.clone());
    let mut dev: Vec<f64> = d.iter().map(|v| (v - m).abs()).collect();
    1.4826 * median(&mut dev) / 1.25f64.sqrt()
}

/// Labels same-signed supra-threshold clusters; returns per cluster (mass, members).
fn clusters(
    values: &[f64],
    signs: &[f64],
    rows: usize,
    cols: usize,
    u: f64,
    sigma: f64,
    sign: f64,
) -> Vec<(f64, Vec<usize>)> {
    let cells = rows * cols;
    let frames = values.len() / cells.max(1);
    let above = |k: usize| -> bool { sign * signs[k] * values[k] > u };
    let mut seen = vec![false; values.len()];
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for start in 0..values.len() {
        if seen[start] || !above(start) {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        let mut members = Vec::new();
        let mut mass = 0.0;
        while let Some(k) = stack.pop() {
            members.push(k);
            mass += values[k].abs() / sigma;
            let (f, i) = (k / cells, k % cells);
            let (r, c) = (i / cols, i % cols);
            let mut push = |n: usize| {
                if !seen[n] && above(n) {
                    seen[n] = true;
                    stack.push(n);
                }
            };
            if c > 0 {
                push(k - 1);
            }
            if c + 1 < cols {
                push(k + 1);
            }
            if r > 0 {
                push(k - cols);
            }
            if r + 1 < rows {
                push(k + cols);
            }
            if f > 0 {
                push(k - cells);
            }
            if f + 1 < frames {
                push(k + cells);
            }
        }
        out.push((mass, members));
    }
    out
}

/// Runs the test on `field`; `masks` names the subareas of the clusters.
#[must_use]
pub fn cluster_test(
    field: &Field<'_>,
    masks: &RegionMasks,
    options: &ClusterOptions,
) -> ClusterTest {
    let (rows, cols) = (field.rows, field.cols);
    let cells = rows * cols;
    let sigma = noise_sigma_kpa(field).max(1e-6);
    let u = options.z * sigma;
    let values = field.values_kpa;
    let ones = vec![1.0; values.len()];
    let mut rng = SplitMix(options.seed);
    let noisy: Vec<usize> = (0..values.len()).filter(|&k| values[k] != 0.0).collect();
    let mut noise = vec![0.0; values.len()];
    let mut null: Vec<f64> = (0..options.permutations)
        .map(|_| {
            for &k in &noisy {
                noise[k] = sigma * rng.normal();
            }
            [1.0, -1.0]
                .iter()
                .flat_map(|&s| clusters(&noise, &ones, rows, cols, u, sigma, s))
                .map(|(m, _)| m)
                .fold(0.0, f64::max)
        })
        .collect();
    null.sort_by(f64::total_cmp);
    let null_mass_95 = null
        .get((null.len() as f64 * 0.95) as usize)
        .copied()
        .unwrap_or(0.0);
    let mut significant = Vec::new();
    for s in [1.0, -1.0] {
        for (mass, members) in clusters(values, &ones, rows, cols, u, sigma, s) {
            let exceed = null.iter().filter(|&&m| m >= mass).count();
            let p_value = (1 + exceed) as f64 / (1 + null.len()) as f64;
            if p_value >= options.alpha {
                continue;
            }
            let mut share = [0.0; 4];
            let (mut first, mut last, mut sum) = (usize::MAX, 0, 0.0);
            for &k in &members {
                let (f, i) = (k / cells, k % cells);
                let slot = match masks.subarea.get(i).copied().flatten() {
                    Some(Subarea::Hindfoot) => 0,
                    Some(Subarea::Midfoot) => 1,
                    Some(Subarea::Forefoot) => 2,
                    _ => 3,
                };
                share[slot] += 1.0 / members.len() as f64;
                let frame = field.frames.get(f).copied().unwrap_or(f);
                first = first.min(frame);
                last = last.max(frame);
                sum += values[k];
            }
            significant.push(Cluster {
                sign: s as i32,
                mass,
                p_value,
                frames: [first, last],
                size: members.len(),
                mean_kpa: sum / members.len() as f64,
                subarea_share: share,
            });
        }
    }
    significant.sort_by(|a, b| b.mass.total_cmp(&a.mass));
    significant.truncate(10);
    ClusterTest {
        sigma_kpa: sigma,
        threshold_kpa: u,
        null_mass_95,
        significant,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn masks(rows: usize, cols: usize) -> RegionMasks {
        RegionMasks {
            rows,
            cols,
            subarea: vec![None; rows * cols],
            fine: vec![None; rows * cols],
        }
    }

    /// White noise of SD 2 on a 20 x 20 x 10 field, plus a 4 x 4 x 5 block of +8 (4 SD):
    /// the noise SD comes back within 10 % (4000 values), the block is the one significant
    /// positive cluster and spans its frames; without it nothing is significant at 1 %.
    #[test]
    fn finds_a_block_and_not_noise() {
        let (rows, cols, frames) = (20, 20, 10);
        let mut rng = SplitMix(7);
        let noise: Vec<f64> = (0..rows * cols * frames)
            .map(|_| 2.0 * rng.normal())
            .collect();
        let frame_ids: Vec<usize> = (100..100 + frames).collect();
        let options = ClusterOptions::default();
        let field = Field {
            values_kpa: &noise,
            frames: &frame_ids,
            rows,
            cols,
        };
        let null = cluster_test(&field, &masks(rows, cols), &options);
        assert!(
            (null.sigma_kpa / 2.0 - 1.0).abs() < 0.1,
            "sigma {}",
            null.sigma_kpa
        );
        assert!(null.significant.is_empty(), "{:?}", null.significant);
        let mut with = noise.clone();
        for f in 3..8 {
            for r in 8..12 {
                for c in 8..12 {
                    with[f * rows * cols + r * cols + c] += 8.0;
                }
            }
        }
        let field = Field {
            values_kpa: &with,
            frames: &frame_ids,
            rows,
            cols,
        };
        let test = cluster_test(&field, &masks(rows, cols), &options);
        let top = test.significant.first().expect("a significant cluster");
        assert_eq!(top.sign, 1);
        assert!(
            top.frames[0] >= 103 && top.frames[1] <= 107,
            "{:?}",
            top.frames
        );
        assert!(top.size >= 40, "size {}", top.size);
    }
}
