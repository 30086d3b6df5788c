//! Sensor artefacts a foot cannot make: straight lines of loaded cells one cell wide.
//!
//! A resistive sensor matrix (Tekscan F-Scan, for one) reads through row and column traces; a
//! damaged trace or crosstalk along it lights a whole run of one column or one row, the same
//! reading in several places of one row at once, outside the foot as readily as inside it. Soft
//! tissue spreads its load over its own thickness (about 10 mm under the heads, more under the
//! heel), so the plantar surface cannot press one 5 mm cell hard while both cells beside it stay
//! unloaded all the way along 30 mm. On the shared F-Scan right insole such lines run from the
//! toes to the insole's tip and stretch the footprint read from it by 50 mm.

use crate::{CompareError, MapSeries, StanceInterval, FOOTPRINT_THRESHOLD_FRACTION};

/// Shortest line read as an artefact, m: six 5 mm cells. A toe is about two cells long and a lightly
/// loaded lateral midfoot band is wider than one cell or follows the curved border; only a trace
/// along the grid lights one cell's width in a straight run this long.
pub const MIN_ARTEFACT_LINE_M: f64 = 0.03;

/// Which way a [`SensorLine`] runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineDirection {
    /// Down one column (cells `(first..first + len, index)`).
    Column,
    /// Along one row (cells `(index, first..first + len)`).
    Row,
}

/// One straight run of loaded cells one cell wide, with nothing loaded on either side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SensorLine {
    /// Down a column or along a row.
    pub direction: LineDirection,
    /// The column (or row) it runs in.
    pub index: usize,
    /// Its first row (or column).
    pub first: usize,
    /// Its length in cells.
    pub len: usize,
}

impl SensorLine {
    /// Its cells, row-major indices on a grid of `cols` columns.
    pub fn cells(&self, cols: usize) -> impl Iterator<Item = usize> + '_ {
        (self.first..self.first + self.len).map(move |k| match self.direction {
            LineDirection::Column => k * cols + self.index,
            LineDirection::Row => self.index * cols + k,
        })
    }
}

/// The artefact lines of `stance` in `maps`: runs of at least [`MIN_ARTEFACT_LINE_M`] along a
/// column or a row whose cells are loaded (peak over the stance at least
/// [`FOOTPRINT_THRESHOLD_FRACTION`] of the stance's highest, the footprint's own threshold) while
/// both neighbours across the run are not (unloaded, without a sensor, or off the grid).
///
/// # Errors
/// [`CompareError::Stance`] for a stance outside the series.
pub fn artefact_lines(
    maps: &MapSeries,
    stance: &StanceInterval,
) -> Result<Vec<SensorLine>, CompareError> {
    let peak = maps.max_over(stance.first, stance.end)?;
    let highest = peak.iter().copied().fold(0.0, f64::max);
    let (rows, cols) = (maps.rows, maps.cols);
    let loaded = |r: usize, c: usize| {
        let i = r * cols + c;
        highest > 0.0
            && maps.sensor_mask.get(i).copied().unwrap_or(false)
            && peak[i] >= FOOTPRINT_THRESHOLD_FRACTION * highest
    };
    let mut lines = Vec::new();
    // Down each column: a cell is on a line when it is loaded and its left and right are not.
    let min_rows = min_cells(maps.row_pitch_m);
    for c in 0..cols {
        let thin = |r: usize| {
            loaded(r, c) && !(c > 0 && loaded(r, c - 1)) && !(c + 1 < cols && loaded(r, c + 1))
        };
        runs(rows, thin, min_rows, |first, len| {
            lines.push(SensorLine {
                direction: LineDirection::Column,
                index: c,
                first,
                len,
            });
        });
    }
    let min_cols = min_cells(maps.col_pitch_m);
    for r in 0..rows {
        let thin = |c: usize| {
            loaded(r, c) && !(r > 0 && loaded(r - 1, c)) && !(r + 1 < rows && loaded(r + 1, c))
        };
        runs(cols, thin, min_cols, |first, len| {
            lines.push(SensorLine {
                direction: LineDirection::Row,
                index: r,
                first,
                len,
            });
        });
    }
    Ok(lines)
}

/// Cells in [`MIN_ARTEFACT_LINE_M`] at `pitch_m` (at least 3, so a coarse grid's toe is not one).
fn min_cells(pitch_m: f64) -> usize {
    let n = (MIN_ARTEFACT_LINE_M / pitch_m - 1e-9).ceil();
    if n.is_finite() && n >= 3.0 {
        n as usize
    } else {
        3
    }
}

/// Calls `found(first, len)` for each maximal run of `on` over `0..n` at least `min_len` long.
fn runs(n: usize, on: impl Fn(usize) -> bool, min_len: usize, mut found: impl FnMut(usize, usize)) {
    let mut start = None;
    for k in 0..=n {
        match (k < n && on(k), start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                if k - s >= min_len {
                    found(s, k - s);
                }
                start = None;
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 20 x 12 grid at 5 mm, one frame: a foot-like blob and whatever `extra` adds.
    fn maps(extra: &[(usize, usize, f64)]) -> MapSeries {
        let (rows, cols) = (20, 12);
        let mut frame = vec![0.0; rows * cols];
        for r in 6..16 {
            for c in 3..8 {
                frame[r * cols + c] = 200e3;
            }
        }
        for &(r, c, p) in extra {
            frame[r * cols + c] = p;
        }
        MapSeries {
            rows,
            cols,
            row_pitch_m: 0.005,
            col_pitch_m: 0.005,
            cell_area_m2: 25e-6,
            rate_hz: 100.0,
            start_time_s: 0.0,
            sensor_mask: vec![true; rows * cols],
            frames_pa: frame,
        }
    }

    fn stance() -> StanceInterval {
        StanceInterval {
            first: 0,
            end: 1,
            start_s: 0.0,
            end_s: 0.01,
            complete: true,
        }
    }

    #[test]
    fn a_column_run_beyond_the_foot_is_an_artefact_and_the_foot_is_not() {
        // A stripe up column 4 from the blob's front edge to the grid's end (rows 0-5), and a
        // short one (rows 0-2 of column 10) that is too short to be told from a toe.
        let stripe: Vec<_> = (0..6).map(|r| (r, 4, 60e3)).collect();
        let short: Vec<_> = (0..3).map(|r| (r, 10, 60e3)).collect();
        let found = artefact_lines(&maps(&[stripe, short].concat()), &stance()).unwrap();
        assert_eq!(
            found,
            vec![SensorLine {
                direction: LineDirection::Column,
                index: 4,
                first: 0,
                len: 6
            }]
        );
        assert_eq!(
            found[0].cells(12).collect::<Vec<_>>(),
            vec![4, 16, 28, 40, 52, 64]
        );
        assert!(artefact_lines(&maps(&[]), &stance()).unwrap().is_empty());
    }

    #[test]
    fn a_row_run_is_found_and_a_two_cell_wide_band_is_not() {
        let row: Vec<_> = (0..12).map(|c| (18, c, 50e3)).collect();
        let found = artefact_lines(&maps(&row), &stance()).unwrap();
        assert_eq!(found.len(), 1);
        assert_eq!(
            (found[0].direction, found[0].index, found[0].len),
            (LineDirection::Row, 18, 12)
        );
        // Two cells wide, it is something the foot could press: kept.
        let band: Vec<_> = (0..6).flat_map(|r| [(r, 9, 60e3), (r, 10, 60e3)]).collect();
        assert!(artefact_lines(&maps(&band), &stance()).unwrap().is_empty());
    }

    #[test]
    fn a_run_below_the_footprint_threshold_is_not_loaded() {
        // 2 % of the 200 kPa peak: below the footprint's 5 %, so not part of the footprint at all.
        let faint: Vec<_> = (0..6).map(|r| (r, 4, 4e3)).collect();
        assert!(artefact_lines(&maps(&faint), &stance()).unwrap().is_empty());
    }
}
