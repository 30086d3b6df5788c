//! Stance input: ankle angle and joint contact force at each time point (seed 002, Table 1).
//!
//! The default stance has 65 points at 0.01 s (seed 002: "subdividing the stance phase into 65
//! time points") and passes exactly through the seven points of Table 1: a monotone cubic
//! (Fritsch-Carlson) interpolant through them, with heel-strike and toe-off end values that the
//! paper gives only as a figure (Fig. 1; chosen here: 2 deg, 40 N at 0 %; 6 deg, 250 N at 100 %).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::error::AnkleError;

/// One time point of stance, in the ankle frame (x anterior, y medial, z superior).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StancePoint {
    /// Percentage of stance, 0 to 100.
    pub stance_percent: f64,
    /// Ankle angle, rad, dorsiflexion positive.
    pub angle_rad: f64,
    /// Joint contact force applied on the talus, N (superior positive pushes it into the tibia).
    pub force_n: DVec3,
}

impl StancePoint {
    /// From seed 002 Table 1 conventions: degrees, medial(+)/lateral, posterior(+)/anterior,
    /// superior(+)/inferior, N.
    #[must_use]
    pub fn from_table(
        stance_percent: f64,
        angle_deg: f64,
        medial_n: f64,
        posterior_n: f64,
        superior_n: f64,
    ) -> Self {
        Self {
            stance_percent,
            angle_rad: angle_deg.to_radians(),
            force_n: DVec3::new(-posterior_n, medial_n, superior_n),
        }
    }
}

/// Seed 002 Table 1 (stance %, angle deg, medial N, posterior N, superior N), with the two end
/// points this module adds.
pub const TABLE_1: [[f64; 5]; 7] = [
    [12.0, -0.57, 13.64, 21.7, 72.5],
    [20.0, 5.37, 65.25, 143.87, 1071.0],
    [55.0, 10.7, 106.86, -22.14, 2047.0],
    [69.0, 12.92, 158.82, -35.45, 3209.7],
    [78.0, 16.31, 159.94, -52.52, 4078.26],
    [87.0, 17.1, 89.32, -33.88, 3714.94],
    [92.0, 15.1, 28.2, -29.46, 2741.62],
];
const HEEL_STRIKE: [f64; 5] = [0.0, 2.0, 2.0, 10.0, 40.0];
const TOE_OFF: [f64; 5] = [100.0, 6.0, 5.0, -10.0, 250.0];

/// The default stance sampled at `points` evenly spaced stance percentages (65 in the paper).
#[must_use]
pub fn default_stance(points: usize) -> Vec<StancePoint> {
    let knots: Vec<[f64; 5]> = std::iter::once(HEEL_STRIKE)
        .chain(TABLE_1)
        .chain(std::iter::once(TOE_OFF))
        .collect();
    let xs: Vec<f64> = knots.iter().map(|k| k[0]).collect();
    let channels: Vec<Vec<f64>> = (1..5)
        .map(|c| knots.iter().map(|k| k[c]).collect())
        .collect();
    (0..points)
        .map(|i| {
            let pct = if points > 1 {
                100.0 * i as f64 / (points - 1) as f64
            } else {
                0.0
            };
            let v: Vec<f64> = channels.iter().map(|ys| pchip(&xs, ys, pct)).collect();
            StancePoint::from_table(pct, v[0], v[1], v[2], v[3])
        })
        .collect()
}

/// The default stance curve evaluated at any stance percentage (for checking Table 1).
#[must_use]
pub fn default_stance_at(stance_percent: f64) -> StancePoint {
    let knots: Vec<[f64; 5]> = std::iter::once(HEEL_STRIKE)
        .chain(TABLE_1)
        .chain(std::iter::once(TOE_OFF))
        .collect();
    let xs: Vec<f64> = knots.iter().map(|k| k[0]).collect();
    let v: Vec<f64> = (1..5)
        .map(|c| {
            let ys: Vec<f64> = knots.iter().map(|k| k[c]).collect();
            pchip(&xs, &ys, stance_percent)
        })
        .collect();
    StancePoint::from_table(stance_percent, v[0], v[1], v[2], v[3])
}

/// Monotone piecewise-cubic Hermite interpolation (Fritsch and Carlson 1980); `xs` strictly
/// increasing, clamped outside.
fn pchip(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if n == 0 {
        return 0.0;
    }
    if n == 1 || x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let h: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<f64> = (0..n - 1).map(|i| (ys[i + 1] - ys[i]) / h[i]).collect();
    let mut m = vec![0.0; n];
    m[0] = d[0];
    m[n - 1] = d[n - 2];
    for i in 1..n - 1 {
        if d[i - 1] * d[i] > 0.0 {
            let w1 = 2.0 * h[i] + h[i - 1];
            let w2 = h[i] + 2.0 * h[i - 1];
            m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
        }
    }
    let i = xs.windows(2).position(|w| x < w[1]).unwrap_or(n - 2);
    let t = (x - xs[i]) / h[i];
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * ys[i]
        + (t3 - 2.0 * t2 + t) * h[i] * m[i]
        + (-2.0 * t3 + 3.0 * t2) * ys[i + 1]
        + (t3 - t2) * h[i] * m[i + 1]
}

/// Reads a stance curve from CSV bytes with the header of
/// `shared/reference/edem_table1_ankle_stance.csv`:
/// `stance_percent,ankle_angle_deg,medial_lateral_n,posterior_anterior_n,superior_inferior_n`
/// (seed 002 Table 1 signs). Lines starting with `#` and blank lines are skipped.
///
/// # Errors
/// [`AnkleError::Curve`] with the line: a missing column, a number that does not parse, stance
/// percentages not increasing, or no data rows.
pub fn parse_curve_csv(bytes: &[u8], file: &str) -> Result<Vec<StancePoint>, AnkleError> {
    const COLUMNS: [&str; 5] = [
        "stance_percent",
        "ankle_angle_deg",
        "medial_lateral_n",
        "posterior_anterior_n",
        "superior_inferior_n",
    ];
    let err = |line: usize, reason: String| AnkleError::Curve {
        file: file.to_owned(),
        line,
        reason,
    };
    let text = String::from_utf8_lossy(bytes);
    let mut index: Option<[usize; 5]> = None;
    let mut points: Vec<StancePoint> = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line_no = n + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some(idx) = index else {
            let mut found = [0usize; 5];
            for (slot, name) in found.iter_mut().zip(COLUMNS) {
                *slot = cells
                    .iter()
                    .position(|c| c.eq_ignore_ascii_case(name))
                    .ok_or_else(|| {
                        err(
                            line_no,
                            format!(
                                "header has no column `{name}`; expected {}",
                                COLUMNS.join(",")
                            ),
                        )
                    })?;
            }
            index = Some(found);
            continue;
        };
        let mut v = [0.0f64; 5];
        for (slot, (&col, name)) in v.iter_mut().zip(idx.iter().zip(COLUMNS)) {
            let cell = cells.get(col).ok_or_else(|| {
                err(
                    line_no,
                    format!("row has {} cells, column `{name}` missing", cells.len()),
                )
            })?;
            *slot = cell
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    err(
                        line_no,
                        format!("`{cell}` in column `{name}` is not a number"),
                    )
                })?;
        }
        if points.last().is_some_and(|p| v[0] <= p.stance_percent) {
            return Err(err(
                line_no,
                "stance_percent must increase from row to row".into(),
            ));
        }
        points.push(StancePoint::from_table(v[0], v[1], v[2], v[3], v[4]));
    }
    if index.is_none() || points.is_empty() {
        return Err(err(
            0,
            "no data rows: expected a header and at least one row".into(),
        ));
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_passes_through_table_1() {
        for row in TABLE_1 {
            let p = default_stance_at(row[0]);
            let want = StancePoint::from_table(row[0], row[1], row[2], row[3], row[4]);
            // The interpolant reproduces knots to rounding.
            assert!((p.angle_rad - want.angle_rad).abs() < 1e-12);
            assert!((p.force_n - want.force_n).length() < 1e-9);
        }
        let s = default_stance(65);
        assert_eq!(s.len(), 65);
        assert!((s[64].stance_percent - 100.0).abs() < 1e-12);
    }

    #[test]
    fn csv_errors_name_the_line() {
        let bad = b"stance_percent,ankle_angle_deg,medial_lateral_n,posterior_anterior_n,superior_inferior_n\n0,1,2,3,x\n";
        let e = parse_curve_csv(bad, "c.csv").unwrap_err();
        assert!(e.to_string().contains("c.csv, line 2"), "{e}");
        let e = parse_curve_csv(b"a,b\n1,2\n", "c.csv").unwrap_err();
        assert!(e.to_string().contains("stance_percent"), "{e}");
    }
}
