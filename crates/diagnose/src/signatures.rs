//! Residual signatures: patterns in the residual field that point at one effect, reported as
//! evidence next to the refit scores.
//!
//! Each is a Pearson correlation over the support cells of the stance frames (or a fraction):
//! - `rate_correlation` (damping): residual vs the measured loading rate `dp/dt`; in load-driven
//!   mode the total force is fixed, so missing damping shows as too little load where the tissue
//!   compresses fast.
//! - `anterior_gradient_correlation`, `medial_gradient_correlation` (geometry-offset): residual vs
//!   the simulated map's gradient along the foot axes; a shift `s` leaves `r = -s . grad p`, the
//!   dipole of a displaced pattern.
//! - `laplacian_correlation` (sensor-blur): a blur of SD `sigma` adds `sigma^2 / 2 lap p`, so a
//!   missing blur leaves `r` proportional to `-lap p_sim`.
//! - `pressure_correlation` (nonlinear-stiffness): a stiffening law concentrates load where the
//!   pressure is high: `r` follows `p_sim`.
//! - `plateau_fraction` (sensor-saturation): share of the readings above half the measured
//!   maximum that lie within 0.5 % of it (a ceiling makes a plateau), and `ceiling_readings`,
//!   the readings exactly equal to the maximum: noisy readings of a continuous pressure do not
//!   tie, a ceiling clips many to one value whatever the noise ([`CEILING_EVIDENT_READINGS`]).
//! - `subarea_mean_kpa` (regional-stiffness, thickness-stiffness, toe-flexion): mean residual in
//!   the hind-, mid- and forefoot.

use serde::Serialize;

/// Readings tied at the maximum from which a clipping ceiling counts as evident.
pub const CEILING_EVIDENT_READINGS: usize = 5;
use stancelab_compare::{FootFrame, MapSeries, RegionMasks, Subarea};

/// The signatures of one residual field.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Signatures {
    /// Residual vs measured loading rate.
    pub rate_correlation: f64,
    /// Residual vs simulated pressure gradient along the foot's anterior axis.
    pub anterior_gradient_correlation: f64,
    /// Residual vs simulated pressure gradient along the foot's medial axis.
    pub medial_gradient_correlation: f64,
    /// Residual vs simulated Laplacian.
    pub laplacian_correlation: f64,
    /// Residual vs simulated pressure.
    pub pressure_correlation: f64,
    /// Readings on the ceiling plateau.
    pub plateau_fraction: f64,
    /// Readings exactly equal to the largest one.
    pub ceiling_readings: usize,
    /// Mean residual per subarea (hindfoot, midfoot, forefoot), kPa.
    pub subarea_mean_kpa: [f64; 3],
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()) as f64;
    if n < 3.0 {
        return 0.0;
    }
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa <= 0.0 || sbb <= 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// The signatures of the residual `simulated - measured` over `frames` and `cells`.
#[must_use]
pub fn signatures(
    measured: &MapSeries,
    simulated: &MapSeries,
    frames: &[usize],
    cells: &[usize],
    frame: &FootFrame,
    masks: &RegionMasks,
) -> Signatures {
    let (rows, cols) = (measured.rows, measured.cols);
    let n = rows * cols;
    let at = |maps: &MapSeries, f: usize, i: usize| {
        maps.frames_pa.get(f * n + i).copied().unwrap_or(0.0)
    };
    let dt = 1.0 / measured.rate_hz.max(1e-9);
    let medial = frame.medial();
    let mut r = Vec::new();
    let (mut rate, mut ga, mut gm, mut lap, mut p) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut sub = [(0.0, 0.0); 3];
    for &f in frames {
        for &i in cells {
            let (row, col) = (i / cols, i % cols);
            let res = at(simulated, f, i) - at(measured, f, i);
            r.push(res);
            let prev = if f > 0 {
                at(measured, f - 1, i)
            } else {
                at(measured, f, i)
            };
            rate.push((at(measured, f + 1, i) - prev) / (2.0 * dt));
            let s = |rr: usize, cc: usize| at(simulated, f, rr * cols + cc);
            let c0 = s(row, col);
            let (xl, xr) = (
                if col > 0 { s(row, col - 1) } else { c0 },
                if col + 1 < cols { s(row, col + 1) } else { c0 },
            );
            let (yl, yr) = (
                if row > 0 { s(row - 1, col) } else { c0 },
                if row + 1 < rows { s(row + 1, col) } else { c0 },
            );
            let gx = (xr - xl) / (2.0 * measured.col_pitch_m);
            let gy = (yr - yl) / (2.0 * measured.row_pitch_m);
            ga.push(gx * frame.anterior.x + gy * frame.anterior.y);
            gm.push(gx * medial.x + gy * medial.y);
            lap.push(xl + xr + yl + yr - 4.0 * c0);
            p.push(c0);
            let slot = match masks.subarea.get(i).copied().flatten() {
                Some(Subarea::Hindfoot) => Some(0),
                Some(Subarea::Midfoot) => Some(1),
                Some(Subarea::Forefoot) => Some(2),
                None => None,
            };
            if let Some(k) = slot {
                sub[k].0 += res;
                sub[k].1 += 1.0;
            }
        }
    }
    let max = measured.frames_pa.iter().copied().fold(0.0, f64::max);
    let high: Vec<f64> = measured
        .frames_pa
        .iter()
        .copied()
        .filter(|&v| v > 0.5 * max)
        .collect();
    let plateau =
        high.iter().filter(|&&v| v >= 0.995 * max).count() as f64 / high.len().max(1) as f64;
    let ceiling_readings = high.iter().filter(|&&v| v == max).count();
    Signatures {
        rate_correlation: pearson(&r, &rate),
        anterior_gradient_correlation: pearson(&r, &ga),
        medial_gradient_correlation: pearson(&r, &gm),
        laplacian_correlation: pearson(&r, &lap),
        pressure_correlation: pearson(&r, &p),
        plateau_fraction: plateau,
        ceiling_readings,
        subarea_mean_kpa: sub.map(|(s, c)| if c > 0.0 { 1e-3 * s / c } else { 0.0 }),
    }
}
