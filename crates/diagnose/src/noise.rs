//! The data's noise floor, from the measured maps alone (no model in it), and the paired
//! sign-flip test of a held-out gain over the held-out blocks.
//!
//! # Noise SD from the measured maps
//! A reading is `m(f, i) = p(f, i) + e(f, i)` with `p` the loading, smooth in time at the
//! plate's frame rate, and `e` white sensor noise of SD `sigma` (independent between frames).
//! The temporal difference `d(f, i) = m(f) - (4 (m(f - 1) + m(f + 1)) - (m(f - 2) + m(f + 2))) / 6`
//! ([`DIFFERENCE_WEIGHTS`]: the reading minus its cubic prediction from its four neighbours in
//! time) is zero for any loading that is a cubic over five frames, and leaves the noise with
//! variance `sigma^2 (1 + 2 (2/3)^2 + 2 (1/6)^2) = 35/18 sigma^2` ([`DIFFERENCE_VARIANCE`]).
//! (The three-point `m(f) - (m(f - 1) + m(f + 1)) / 2`, variance `1.5 sigma^2`, was tried
//! first: its leftover curvature `p'' dt^2 / 2` put the SD 18 % high at 2 kPa of noise on the
//! synthetic suite; the five-point one is within 6 % there.) The estimate is robust:
//! `sigma = 1.4826 MAD(d) / sqrt(35/18)` (the MAD of a normal is `0.6745 sigma`; heel strike and
//! push-off, where the loading is not locally cubic, are a minority of the values and move the
//! median little).
//!
//! Only cells loaded in all five frames count, and, in a second pass, only those whose five
//! readings are all above `threshold + 3 sigma_0` (`sigma_0` the first pass's estimate): near
//! the threshold the sensor censors the noise (a reading pushed below it reads 0 and drops
//! out), which would shrink the estimate. When the second pass keeps fewer than
//! [`MIN_DIFFERENCES`] values the first pass's estimate stands.
//!
//! # Noise that grows with the load
//! A sensor's error is often a share of what it reads (resistive and capacitive insoles are
//! specified in % of reading), so one SD for the whole stance understates the noise at push-off
//! (peaks 2-3 times mid-stance's) and overstates it at heel strike. The SD is therefore modelled
//! per frame as `sigma_f^2 = s0^2 + (r q_f)^2`, `q_f` the frame's highest reading: `r = 0` is
//! the constant SD above. Each frame with at least [`MIN_FRAME_DIFFERENCES`] second-pass
//! differences centred on it gives its own MAD estimate `v_f` of `sigma_f^2`; `(s0^2, r^2)`
//! are their weighted least squares (weights `n_f / sigma_f^4`, the inverse variance of a
//! variance estimate from `n_f` values, from the previous fit, starting from the constant SD),
//! non-negative, refitted [`MODEL_PASSES`] times, leaving out the frames more than
//! [`OUTLIER_RATIO`] times their model's SD (heel strike and push-off, where the loading is not
//! locally cubic and the loading itself leaks into the difference). A constant SD comes back
//! with `r` near 0; the foreign generator's noise (a share of the frame peak) is followed frame
//! by frame. With fewer than [`MIN_MODEL_FRAMES`] such frames the constant SD stands.
//! # Noise floor
//! The held-out RMSE a perfect model, read through the hard threshold as the reported errors
//! are ([`crate::Objective::reading_residuals_kpa`]), would leave against the sensor: the root
//! of the mean over the held-out support cell-frames of [`expected_square_pa2`] at the loading
//! `p` estimated by the mean of the three readings around the frame. Well inside the footprint
//! that is `sigma^2`; outside it 0; at its edge the threshold adds the cells the noise pushes
//! across it (a reading of about the threshold against 0, or 0 against about the threshold),
//! which is most of the floor at 6 kPa of noise and a 5 kPa threshold. (`sigma` times the root
//! of the share of positive readings, tried first, was 27 % under the truth model's own RMSE
//! there.)
//!
//! # Sign-flip test of a gain
//! The held-out frames are blocks of [`crate::objective::block_frames`] frames
//! ([`crate::Objective::held_blocks`]). For a candidate against the current model, `d_b` is the
//! drop of the sum of squared held-out residuals in block `b`; the statistic is `T = sum d_b`.
//! Under "the candidate is no better", each `d_b` is symmetric about 0 (blocks are far enough
//! apart in time to be taken as exchangeable), so flipping the signs of the `d_b` gives the
//! null distribution of `T`: `p = #{sign patterns with T* >= T} / #{patterns}`, enumerated
//! exactly for up to [`EXACT_BLOCKS`] blocks (the observed pattern is one of them, so
//! `p >= 2^-B`), else over [`MONTE_CARLO_DRAWS`] seeded draws, `p = (1 + #{T* >= T}) / (1 +
//! draws)`. Integer arithmetic and a fixed seed: the same p natively and in wasm. With fewer than
//! 5 held-out blocks no p below 0.05 is possible (`2^-4 = 0.0625`).

use serde::Serialize;
use stancelab_compare::MapSeries;

/// Second differences below which the censoring-safe second pass is not trusted.
pub const MIN_DIFFERENCES: usize = 200;

/// Blocks up to which the sign-flip null is enumerated exactly.
pub const EXACT_BLOCKS: usize = 16;

/// Seeded draws of the sign-flip null for more blocks.
pub const MONTE_CARLO_DRAWS: usize = 20_000;

/// Per-frame second differences below which a frame gives no estimate of its own SD.
pub const MIN_FRAME_DIFFERENCES: usize = 20;

/// Frames with their own SD estimate below which the SD is taken as constant.
pub const MIN_MODEL_FRAMES: usize = 8;

/// Fits of the per-frame SD model (each from the weights and outliers of the previous one).
pub const MODEL_PASSES: usize = 4;

/// A frame whose own SD is more than this many times its model's is left out of the next fit.
pub const OUTLIER_RATIO: f64 = 2.0;

/// The SD of a reading in a frame whose highest reading is `q`: `sqrt(s0^2 + (r q)^2)`
/// ([module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FrameNoiseModel {
    /// The constant part `s0`, kPa.
    pub constant_kpa: f64,
    /// The share `r` of the frame's highest reading.
    pub fraction_of_frame_peak: f64,
    /// Frames whose own SD estimate the model was fitted to (0: the constant SD alone).
    pub frames_fitted: usize,
}

impl FrameNoiseModel {
    /// The SD of a reading in a frame whose highest reading is `peak_pa`, Pa.
    #[must_use]
    pub fn sd_pa(&self, peak_pa: f64) -> f64 {
        let s0 = self.constant_kpa * 1e3;
        (s0 * s0 + (self.fraction_of_frame_peak * peak_pa).powi(2)).sqrt()
    }
}

/// The noise estimated from the measured maps ([module docs](self)).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DataNoise {
    /// Noise SD per reading, kPa: the root mean square of the frames' SDs over the held-out
    /// cell-frames with a positive reading (the constant SD when none has one).
    pub sd_kpa: f64,
    /// How the SD follows the frame's highest reading.
    pub frame_model: FrameNoiseModel,
    /// The SD of each frame of the series, Pa (index = frame; 0 past the frames analysed).
    #[serde(skip)]
    pub frame_sd_pa: Vec<f64>,
    /// Held-out RMSE a perfect model would leave, kPa.
    pub floor_kpa: f64,
    /// Temporal second differences the SD was estimated from.
    pub differences: usize,
    /// Share of the held-out support cell-frames with a positive reading.
    pub loaded_share: f64,
    /// How it was estimated.
    pub method: &'static str,
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn mad_sigma(d: &mut [f64]) -> f64 {
    let m = median(d);
    let mut dev: Vec<f64> = d.iter().map(|v| (v - m).abs()).collect();
    1.4826 * median(&mut dev) / DIFFERENCE_VARIANCE.sqrt()
}

/// Temporal differences ([`DIFFERENCE_WEIGHTS`]) of `frames` (runs of five consecutive frames
/// only) on `cells`, Pa, with every reading of the run above `floor_pa` (and positive).
fn second_differences(
    measured: &MapSeries,
    frames: &[usize],
    cells: &[usize],
    floor_pa: f64,
) -> Vec<f64> {
    let n = measured.rows * measured.cols;
    let at = |f: usize, i: usize| measured.frames_pa.get(f * n + i).copied();
    let mut d = Vec::new();
    for w in frames.windows(5) {
        if w.windows(2).any(|p| p[1] != p[0] + 1) {
            continue;
        }
        for &i in cells {
            let mut sum = 0.0;
            let mut ok = true;
            for (&f, wgt) in w.iter().zip(DIFFERENCE_WEIGHTS) {
                match at(f, i) {
                    Some(v) if v > floor_pa && v > 0.0 => sum += wgt * v,
                    _ => ok = false,
                }
            }
            if ok {
                d.push(sum);
            }
        }
    }
    d
}

/// Weights of the temporal difference over frames `f - 2 .. f + 2`: the reading minus its
/// cubic prediction from the four neighbours, `m(f) - (4 (m(f-1) + m(f+1)) - (m(f-2) + m(f+2)))
/// / 6`. Exact (zero) for any cubic in time; for white noise its variance is
/// `sigma^2 (1 + 2 (4/6)^2 + 2 (1/6)^2) = sigma^2 35 / 18` ([`DIFFERENCE_VARIANCE`]).
pub const DIFFERENCE_WEIGHTS: [f64; 5] = [1.0 / 6.0, -4.0 / 6.0, 1.0, -4.0 / 6.0, 1.0 / 6.0];

/// Variance of the difference over the noise variance, for white noise.
pub const DIFFERENCE_VARIANCE: f64 = 35.0 / 18.0;

/// The MAD estimate of each frame's noise variance from the differences centred on it (runs of
/// five consecutive `frames`, every reading of a cell's run above `floor_pa`), Pa^2, with the
/// number of differences, for the frames with at least [`MIN_FRAME_DIFFERENCES`].
fn frame_variances(
    measured: &MapSeries,
    frames: &[usize],
    cells: &[usize],
    floor_pa: f64,
) -> Vec<(usize, f64, usize)> {
    let mut out = Vec::new();
    for w in frames.windows(5) {
        if w.windows(2).any(|p| p[1] != p[0] + 1) {
            continue;
        }
        let mut d = second_differences(measured, w, cells, floor_pa);
        if d.len() >= MIN_FRAME_DIFFERENCES {
            let used = d.len();
            out.push((w[2], mad_sigma(&mut d).powi(2), used));
        }
    }
    out
}

/// The highest reading of frame `f`, Pa (0 past the series).
fn frame_peak_pa(measured: &MapSeries, f: usize) -> f64 {
    measured
        .frame(f)
        .map_or(0.0, |v| v.iter().copied().fold(0.0, f64::max))
}

/// Fits [`FrameNoiseModel`] to per-frame variance estimates `(frame, v_f, n_f)` from the
/// constant SD `sigma_pa` ([module docs](self)).
fn fit_frame_model(
    measured: &MapSeries,
    estimates: &[(usize, f64, usize)],
    sigma_pa: f64,
) -> FrameNoiseModel {
    let constant = FrameNoiseModel {
        constant_kpa: sigma_pa * 1e-3,
        fraction_of_frame_peak: 0.0,
        frames_fitted: 0,
    };
    if estimates.len() < MIN_MODEL_FRAMES {
        return constant;
    }
    let rows: Vec<(f64, f64, f64)> = estimates
        .iter()
        .map(|&(f, v, n)| (frame_peak_pa(measured, f).powi(2), v, n as f64))
        .collect();
    let mut model = constant;
    for _ in 0..MODEL_PASSES {
        // Weighted least squares of v = a + b x (a = s0^2, b = r^2, x = q^2), a, b >= 0.
        let (mut sw, mut sx, mut sy, mut sxx, mut sxy, mut used) = (0.0, 0.0, 0.0, 0.0, 0.0, 0);
        for &(x, v, n) in &rows {
            let m = model.sd_pa(x.sqrt()).powi(2).max(1e-12);
            if v > OUTLIER_RATIO.powi(2) * m {
                continue;
            }
            let w = n / (m * m);
            sw += w;
            sx += w * x;
            sy += w * v;
            sxx += w * x * x;
            sxy += w * x * v;
            used += 1;
        }
        if used < MIN_MODEL_FRAMES || sw <= 0.0 {
            return constant;
        }
        let det = sw * sxx - sx * sx;
        let (mut a, mut b) = if det > 1e-12 * sw * sxx {
            ((sxx * sy - sx * sxy) / det, (sw * sxy - sx * sy) / det)
        } else {
            (sy / sw, 0.0)
        };
        if b < 0.0 {
            (a, b) = (sy / sw, 0.0);
        } else if a < 0.0 {
            (a, b) = (0.0, if sxx > 0.0 { sxy / sxx } else { 0.0 });
        }
        model = FrameNoiseModel {
            constant_kpa: a.max(0.0).sqrt() * 1e-3,
            fraction_of_frame_peak: b.max(0.0).sqrt(),
            frames_fitted: used,
        };
    }
    model
}

/// The noise SD of `measured` over `frames` (in order) and `cells`, Pa, and the differences
/// used ([module docs](self)); `threshold_pa` is the sensor's smallest positive reading.
#[must_use]
pub fn noise_sd_pa(
    measured: &MapSeries,
    frames: &[usize],
    cells: &[usize],
    threshold_pa: f64,
) -> (f64, usize) {
    let (sd_pa, used, _) = constant_sd(measured, frames, cells, threshold_pa);
    (sd_pa, used)
}

/// [`noise_sd_pa`]'s SD and differences, with the censoring-safe floor of its second pass
/// (`threshold + 3 sigma_0`), Pa.
fn constant_sd(
    measured: &MapSeries,
    frames: &[usize],
    cells: &[usize],
    threshold_pa: f64,
) -> (f64, usize, f64) {
    let mut first = second_differences(measured, frames, cells, 0.0);
    let sigma0 = mad_sigma(&mut first);
    let censor_pa = threshold_pa + 3.0 * sigma0;
    let mut second = second_differences(measured, frames, cells, censor_pa);
    if second.len() >= MIN_DIFFERENCES {
        (mad_sigma(&mut second), second.len(), censor_pa)
    } else {
        (sigma0, first.len(), censor_pa)
    }
}

/// [`DataNoise`] of `measured`: the SD and its frame model over `all_frames`, the floor over
/// `held_frames`.
#[must_use]
pub fn data_noise(
    measured: &MapSeries,
    all_frames: &[usize],
    held_frames: &[usize],
    cells: &[usize],
    threshold_pa: f64,
) -> DataNoise {
    let (sd_pa, differences, censor_pa) = constant_sd(measured, all_frames, cells, threshold_pa);
    let estimates = frame_variances(measured, all_frames, cells, censor_pa);
    // Without frames to fit, the model is the constant SD (`r = 0`).
    let frame_model = fit_frame_model(measured, &estimates, sd_pa);
    let last = all_frames.iter().copied().max().map_or(0, |f| f + 1);
    let mut frame_sd_pa = vec![0.0; last];
    for &f in all_frames {
        frame_sd_pa[f] = frame_model.sd_pa(frame_peak_pa(measured, f));
    }
    let floor = floor_terms(
        measured,
        all_frames,
        held_frames,
        cells,
        threshold_pa,
        |f| frame_sd_pa.get(f).copied().unwrap_or(sd_pa),
    );
    let (loaded, total, ms, loaded_var) =
        (floor.loaded, floor.total, floor.sum_sq, floor.loaded_var);
    let loaded_share = loaded as f64 / total.max(1) as f64;
    let sd_kpa = if loaded > 0 {
        (loaded_var / loaded as f64).sqrt() * 1e-3
    } else {
        sd_pa * 1e-3
    };
    DataNoise {
        sd_kpa,
        frame_model,
        frame_sd_pa,
        floor_kpa: (ms / total.max(1) as f64).sqrt() * 1e-3,
        differences,
        loaded_share,
        method: "temporal 5-point difference, MAD, per frame as s0 + r x frame peak (in quadrature); floor through the threshold",
    }
}

/// Sums over the `held_frames` x `cells` cell-frames for the floor at the SD `sigma(frame)`.
struct FloorTerms {
    /// Cell-frames with a positive reading.
    loaded: usize,
    /// All cell-frames.
    total: usize,
    /// Sum of [`expected_square_pa2`], Pa^2.
    sum_sq: f64,
    /// Sum of `sigma^2` over the loaded cell-frames, Pa^2.
    loaded_var: f64,
}

fn floor_terms(
    measured: &MapSeries,
    all_frames: &[usize],
    held_frames: &[usize],
    cells: &[usize],
    threshold_pa: f64,
    sigma: impl Fn(usize) -> f64,
) -> FloorTerms {
    let n = measured.rows * measured.cols;
    let at = |f: usize, i: usize| measured.frames_pa.get(f * n + i).copied();
    let mut t = FloorTerms {
        loaded: 0,
        total: 0,
        sum_sq: 0.0,
        loaded_var: 0.0,
    };
    for &f in held_frames {
        let sigma = sigma(f);
        for &i in cells {
            t.total += 1;
            if at(f, i).unwrap_or(0.0) > 0.0 {
                t.loaded += 1;
                t.loaded_var += sigma * sigma;
            }
            // The loading, estimated by the mean of the three readings around `f`.
            let window: Vec<f64> = [f.checked_sub(1), Some(f), Some(f + 1)]
                .into_iter()
                .flatten()
                .filter(|g| all_frames.contains(g))
                .filter_map(|g| at(g, i))
                .collect();
            let p = window.iter().sum::<f64>() / window.len().max(1) as f64;
            t.sum_sq += expected_square_pa2(p, sigma, threshold_pa);
        }
    }
    t
}

/// The expected square of `read(p) - read(p + e)`, `e ~ N(0, sigma^2)`, `read(x) = x` for
/// `x >= theta` and 0 below (the residual a perfect model read through the hard threshold
/// leaves against the sensor), Pa^2. With `a = (theta - p) / sigma`, `Q = 1 - Phi(a)` and the
/// truncated moments `E[e^2; e >= theta - p] = sigma^2 (a phi(a) + Q)`, `E[e; e >= theta - p] =
/// sigma phi(a)`: for `p >= theta`, `sigma^2 (a phi + Q) + p^2 Phi(a)` (noise where the reading
/// stays over the threshold, `p` where it drops under); for `p < theta`,
/// `E[(p + e)^2; e >= theta - p] = p^2 Q + 2 p sigma phi + sigma^2 (a phi + Q)`.
#[must_use]
pub fn expected_square_pa2(p: f64, sigma: f64, theta: f64) -> f64 {
    if sigma <= 0.0 {
        return 0.0;
    }
    let a = (theta - p) / sigma;
    let q = 0.5 * libm::erfc(a / std::f64::consts::SQRT_2);
    let phi = libm::exp(-0.5 * a * a) / (2.0 * std::f64::consts::PI).sqrt();
    let noise = sigma * sigma * (a * phi + q);
    if p >= theta {
        noise + p * p * (1.0 - q)
    } else {
        p * p * q + 2.0 * p * sigma * phi + noise
    }
}

/// One-sided sign-flip p-value of `sum(before - after)` over blocks ([module docs](self)):
/// small when `after` (the candidate's per-block sums of squares) is lower than `before`
/// consistently across blocks. 1 for no blocks or mismatched lengths.
#[must_use]
pub fn sign_flip_p(before: &[f64], after: &[f64], seed: u64) -> f64 {
    if before.is_empty() || before.len() != after.len() {
        return 1.0;
    }
    let d: Vec<f64> = before.iter().zip(after).map(|(b, a)| b - a).collect();
    let observed: f64 = d.iter().sum();
    // A relative tolerance so that ties (T* equal to T up to rounding) count as exceeding.
    let tol = 1e-12 * d.iter().map(|v| v.abs()).sum::<f64>();
    let stat = |mask: u64| -> f64 {
        d.iter()
            .enumerate()
            .map(|(k, v)| if mask >> (k % 64) & 1 == 1 { -v } else { *v })
            .sum()
    };
    if d.len() <= EXACT_BLOCKS {
        let patterns = 1u64 << d.len();
        let exceed = (0..patterns).filter(|&m| stat(m) >= observed - tol).count();
        return exceed as f64 / patterns as f64;
    }
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let mut exceed = 0usize;
    for _ in 0..MONTE_CARLO_DRAWS {
        let t: f64 = d
            .iter()
            .map(|v| if next() & 1 == 1 { -v } else { *v })
            .sum();
        exceed += usize::from(t >= observed - tol);
    }
    (1 + exceed) as f64 / (1 + MONTE_CARLO_DRAWS) as f64
}

/// Share of the excess mean square over the floor that a candidate explains:
/// `(before^2 - after^2) / (before^2 - floor^2)` (RMSEs, kPa); 0 when `before` is at or under
/// the floor.
#[must_use]
pub fn explained_share(before_kpa: f64, after_kpa: f64, floor_kpa: f64) -> f64 {
    let excess = before_kpa.powi(2) - floor_kpa.powi(2);
    if excess <= 0.0 {
        return 0.0;
    }
    (before_kpa.powi(2) - after_kpa.powi(2)) / excess
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth load moving along a 30 x 12 grid over 120 frames (a Gaussian blob of peak
    /// 150 kPa whose centre and height change slowly), read with white noise of SD 3 kPa and a
    /// 5 kPa threshold. The SD comes back within 10 %: about 12 000 differences give a MAD
    /// standard error near 1.5 %, and the signal's curvature and the censoring add a few %.
    /// The moving blob of [`recovers_a_known_noise_sd`], its noise SD `sd(peak)` for a frame
    /// whose loading peaks at `peak` Pa, read through the threshold `theta`.
    fn blob(seed: u64, theta: f64, sd: impl Fn(f64) -> f64) -> MapSeries {
        let (rows, cols, frames) = (30usize, 12usize, 120usize);
        let n = rows * cols;
        let mut rng = stancelab_synth::Rng::new(seed);
        let mut values = vec![0.0; frames * n];
        for f in 0..frames {
            let t = f as f64 / frames as f64;
            let (r0, c0) = (5.0 + 20.0 * t, 6.0 + 1.5 * libm::sin(3.0 * t));
            let peak = 150e3 * libm::sin(std::f64::consts::PI * t).max(0.1);
            for r in 0..rows {
                for c in 0..cols {
                    let q =
                        libm::exp((r as f64 - r0).powi(2) / 30.0 + (c as f64 - c0).powi(2) / 8.0);
                    let v = peak / q + sd(peak) * rng.normal();
                    values[f * n + r * cols + c] = if v < theta { 0.0 } else { v };
                }
            }
        }
        MapSeries {
            rows,
            cols,
            row_pitch_m: 0.005,
            col_pitch_m: 0.005,
            cell_area_m2: 25e-6,
            rate_hz: 100.0,
            start_time_s: 0.0,
            sensor_mask: vec![true; n],
            frames_pa: values,
        }
    }

    #[test]
    fn recovers_a_known_noise_sd() {
        let (sd, theta) = (3e3, 5e3);
        let measured = blob(3, theta, |_| sd);
        let all: Vec<usize> = (0..measured.frame_count()).collect();
        let cells: Vec<usize> = (0..measured.cells()).collect();
        let (est, used) = noise_sd_pa(&measured, &all, &cells, theta);
        eprintln!("estimated {est:.0} Pa from {used} differences (truth {sd:.0} Pa)");
        assert!(used > 2_000, "{used} differences");
        assert!(
            (est / sd - 1.0).abs() < 0.10,
            "estimated {est} Pa, truth {sd}"
        );
        let noise = data_noise(&measured, &all, &all, &cells, theta);
        assert!(noise.floor_kpa < noise.sd_kpa && noise.floor_kpa > 0.0);
        // A constant SD: the frame model's share of the peak stays near 0 and its SD near 3 kPa
        // in every frame (the peak of 150 kPa would add 1.5 kPa at a share of 1 %).
        let m = noise.frame_model;
        eprintln!("constant noise: {m:?}");
        assert!(m.frames_fitted >= MIN_MODEL_FRAMES, "{m:?}");
        assert!(m.fraction_of_frame_peak < 0.01, "{m:?}");
        for sd_f in noise.frame_sd_pa {
            assert!((sd_f / sd - 1.0).abs() < 0.15, "{sd_f} Pa against {sd}");
        }
    }

    /// Noise of SD 4 % of the frame's peak (the foreign generator's sensor): the frame model
    /// finds the share within 15 % and a constant part under 1.5 kPa (the share gives 6 kPa at
    /// the 150 kPa peak; the highest reading carries noise too), each frame's SD follows the
    /// truth within 20 %, and the floor is above the constant SD's (which the small mid-stance
    /// noise of most frames pulls down).
    #[test]
    fn follows_noise_that_is_a_share_of_the_frame_peak() {
        let theta = 5e3;
        let share = 0.04;
        let measured = blob(5, theta, |peak| share * peak);
        let all: Vec<usize> = (0..measured.frame_count()).collect();
        let cells: Vec<usize> = (0..measured.cells()).collect();
        let noise = data_noise(&measured, &all, &all, &cells, theta);
        let m = noise.frame_model;
        eprintln!(
            "noise at {share} of the peak: {m:?}, floor {:.2} kPa",
            noise.floor_kpa
        );
        assert!(
            (m.fraction_of_frame_peak / share - 1.0).abs() < 0.15,
            "{m:?}"
        );
        assert!(m.constant_kpa < 1.5, "{m:?}");
        for f in all.iter().copied().filter(|f| (20..100).contains(f)) {
            let t = f as f64 / 120.0;
            let truth = share * 150e3 * libm::sin(std::f64::consts::PI * t).max(0.1);
            let got = noise.frame_sd_pa[f];
            assert!(
                (got / truth - 1.0).abs() < 0.2,
                "frame {f}: {got} Pa against {truth}"
            );
        }
        let (constant, _) = noise_sd_pa(&measured, &all, &cells, theta);
        let flat = floor_terms(&measured, &all, &all, &cells, theta, |_| constant);
        let flat_kpa = (flat.sum_sq / flat.total as f64).sqrt() * 1e-3;
        assert!(
            noise.floor_kpa > flat_kpa,
            "{} against {flat_kpa}",
            noise.floor_kpa
        );
    }

    /// Exact enumeration: all 6 blocks better gives 1/64; no difference gives 1; the Monte
    /// Carlo branch is deterministic.
    #[test]
    fn sign_flip_limits() {
        let before = [10.0, 11.0, 9.0, 12.0, 10.0, 10.5];
        let after = [9.0, 10.0, 8.5, 11.0, 9.2, 9.9];
        assert!((sign_flip_p(&before, &after, 1) - 1.0 / 64.0).abs() < 1e-12);
        assert_eq!(sign_flip_p(&before, &before, 1), 1.0);
        let b: Vec<f64> = (0..20).map(|k| 10.0 + k as f64 * 0.1).collect();
        let a: Vec<f64> = b.iter().map(|v| v - 0.5).collect();
        let p = sign_flip_p(&b, &a, 7);
        assert_eq!(p, sign_flip_p(&b, &a, 7));
        assert!(p < 0.001, "{p}");
        assert!((explained_share(5.0, 3.0, 3.0) - 1.0).abs() < 1e-12);
        assert_eq!(explained_share(2.0, 1.0, 3.0), 0.0);
    }
}
