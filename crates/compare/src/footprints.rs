//! Footprints: where and when a foot loaded the plate. Stances are found in time from the
//! recording's per-frame total load ([`detect_stances`]); within each, the loaded cells are
//! split in space into feet (a walkway plate records left and right steps, and in double
//! support both at once), and each foot's own load series splits it again in time.
//!
//! Reads the recording's f32 frames in place: nothing per frame is allocated but the total
//! load series the caller passes and one region load series per foot.

use serde::{Deserialize, Serialize};
use stancelab_trial::MeasuredPressure;

use crate::{detect_stances, CompareError, StanceInterval, StanceThresholds};

/// A cell counts as loaded in a stance when its peak pressure over the stance reaches this
/// fraction of the stance's highest cell peak: above a plate's noise (2-5 kPa against peaks of
/// 200-1000 kPa), below a foot's lightly loaded midfoot band.
pub const LOADED_FRACTION: f64 = 0.05;

/// Loaded cells at most this far apart (m, along rows or columns) belong to one patch: the
/// unloaded gap between the toes and the metatarsal heads is up to about two 5 mm cells.
pub const PATCH_GAP_M: f64 = 0.015;

/// Patches whose union is at most this long (m, the largest distance between their cells)
/// and [`MAX_FOOT_WIDTH_M`] wide may be one foot (a heel and a forefoot without midfoot
/// contact); two steps span more. Seed 000 Table 1's longest feet are about 0.30 m.
pub const MAX_FOOT_SPAN_M: f64 = 0.34;

/// Patches whose union is wider than this across its length (m) are not one foot: seed 000
/// Table 1's widest feet are about 0.12 m.
pub const MAX_FOOT_WIDTH_M: f64 = 0.15;

/// A foot whose summed peak pressure is below this fraction of the heaviest foot's is noise.
pub const MIN_FOOT_WEIGHT_FRACTION: f64 = 0.05;

/// Cells of a stance's lightly loaded edge join the nearest foot within this distance, m.
pub const REGION_MARGIN_M: f64 = 0.02;

/// The cells of one foot on a plate that held several: `cells[r * cols + c]` is `true` on the
/// foot's cells; `rows` and `cols` are the row and column ranges `[first, end)` they span.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FootprintRegion {
    /// `true` on the foot's cells, rows x cols row-major.
    pub cells: Vec<bool>,
    /// First and one-past-last row of the foot's cells.
    pub rows: [usize; 2],
    /// First and one-past-last column of the foot's cells.
    pub cols: [usize; 2],
}

/// One footprint: a stance of one foot, in frames of the recording, and its cells when the
/// plate held more than one foot in that stance (`None`: the whole grid is this foot's, as
/// under an insole or with one foot on the plate).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Footprint {
    /// When: frames `first..end` of the recording.
    pub stance: StanceInterval,
    /// Where, when the plate held other feet too.
    pub region: Option<FootprintRegion>,
}

/// The footprints of `rec`, in order of their first frame (then of their first column).
///
/// # Arguments
/// - `total_n`: the recording's total load per frame, N
///   ([`MeasuredPressure::total_force_series_n`]).
///
/// # Behavior
/// Each stance of `total_n` whose loaded cells form one foot (or a recording that is not a
/// regular grid) is one footprint without a region, so a one-foot recording's footprints are
/// its stances. Otherwise each foot's cells get a region and the foot's own load series (its
/// cells only) gives its stances, with the same thresholds.
///
/// # Errors
/// [`CompareError::Length`] when `total_n` is not one value per frame; [`detect_stances`]'s
/// errors.
pub fn find_footprints(
    rec: &MeasuredPressure,
    total_n: &[f64],
    thresholds: &StanceThresholds,
) -> Result<Vec<Footprint>, CompareError> {
    let frames = rec.frame_count();
    if total_n.len() != frames {
        return Err(CompareError::Length {
            what: "total load series",
            got: total_n.len(),
            expected: frames,
            hint: "one total load per frame of the recording",
        });
    }
    let stances = detect_stances(total_n, rec.rate_hz, rec.start_time_s, thresholds)?;
    let mut out = Vec::new();
    for stance in stances {
        let feet = match rec.layout.grid_m() {
            Some((row_pitch_m, col_pitch_m, _)) => {
                feet_of_stance(rec, &stance, [row_pitch_m, col_pitch_m])
            }
            None => Vec::new(),
        };
        if feet.len() < 2 {
            out.push(Footprint {
                stance,
                region: None,
            });
            continue;
        }
        for region in feet {
            for foot_stance in region_stances(rec, &stance, &region, thresholds)? {
                out.push(Footprint {
                    stance: foot_stance,
                    region: Some(region.clone()),
                });
            }
        }
    }
    out.sort_by_key(|f| (f.stance.first, f.region.as_ref().map_or(0, |r| r.cols[0])));
    Ok(out)
}

/// The rows and columns `[first, end)` spanned by the cells loaded in `stance` (peak at least
/// [`LOADED_FRACTION`] of the stance's highest), restricted to `region` when given; `None`
/// when no cell is loaded.
#[must_use]
pub fn loaded_extent(
    rec: &MeasuredPressure,
    stance: &StanceInterval,
    region: Option<&FootprintRegion>,
) -> Option<([usize; 2], [usize; 2])> {
    let mut peak = peak_image(rec, stance);
    if let Some(region) = region {
        for (p, &inside) in peak.iter_mut().zip(&region.cells) {
            if !inside {
                *p = 0.0;
            }
        }
    }
    let top = peak.iter().copied().fold(0.0, f64::max);
    let cols = rec.cols.max(1);
    let on = || {
        peak.iter()
            .enumerate()
            .filter(move |(_, &p)| top > 0.0 && p >= LOADED_FRACTION * top)
            .map(|(i, _)| i)
    };
    let rows = [
        on().map(|i| i / cols).min()?,
        on().map(|i| i / cols).max()? + 1,
    ];
    let cols = [
        on().map(|i| i % cols).min()?,
        on().map(|i| i % cols).max()? + 1,
    ];
    Some((rows, cols))
}

/// The largest pressure of each cell over the stance's frames, Pa (0 on masked cells).
fn peak_image(rec: &MeasuredPressure, stance: &StanceInterval) -> Vec<f64> {
    let mut peak = vec![0.0_f64; rec.cells()];
    for f in stance.first..stance.end {
        let Some(frame) = rec.frame(f) else { break };
        for ((p, &v), &inside) in peak.iter_mut().zip(frame).zip(&rec.mask) {
            if inside {
                *p = p.max(f64::from(v));
            }
        }
    }
    peak
}

/// The cells of each foot in a stance (see the module constants): patches of loaded cells,
/// joined into feet, light feet dropped, each grown over the stance's loaded edge.
fn feet_of_stance(
    rec: &MeasuredPressure,
    stance: &StanceInterval,
    pitch_m: [f64; 2],
) -> Vec<FootprintRegion> {
    let peak = peak_image(rec, stance);
    let top = peak.iter().copied().fold(0.0, f64::max);
    if top <= 0.0 {
        return Vec::new();
    }
    let grid = Grid {
        rows: rec.rows,
        cols: rec.cols,
        pitch_m,
    };
    let loaded: Vec<bool> = peak.iter().map(|&p| p >= LOADED_FRACTION * top).collect();
    let reach = |gap_m: f64| {
        [
            (gap_m / pitch_m[0]).ceil().max(1.0) as usize,
            (gap_m / pitch_m[1]).ceil().max(1.0) as usize,
        ]
    };
    let mut labels = grid.flood(&loaded, reach(PATCH_GAP_M));
    let patches = labels
        .iter()
        .filter(|&&l| l != usize::MAX)
        .max()
        .map_or(0, |&m| m + 1);
    let feet = join_patches(&grid, &labels, patches);
    for label in &mut labels {
        if *label != usize::MAX {
            *label = feet[*label];
        }
    }
    let count = feet.iter().max().map_or(0, |&m| m + 1);
    let mut weight = vec![0.0_f64; count];
    for (&label, &p) in labels.iter().zip(&peak) {
        if label != usize::MAX {
            weight[label] += p;
        }
    }
    let heaviest = weight.iter().copied().fold(0.0, f64::max);
    for label in &mut labels {
        if *label != usize::MAX && weight[*label] < MIN_FOOT_WEIGHT_FRACTION * heaviest {
            *label = usize::MAX;
        }
    }
    let touched: Vec<bool> = peak.iter().map(|&p| p > 0.0).collect();
    let grown = grid.grow(&labels, &touched, reach(REGION_MARGIN_M));
    (0..count)
        .filter(|&foot| weight[foot] >= MIN_FOOT_WEIGHT_FRACTION * heaviest)
        .filter_map(|foot| grid.region(&grown, foot))
        .collect()
}

/// A grid's size and pitch, for the cell searches.
struct Grid {
    rows: usize,
    cols: usize,
    /// Row pitch, column pitch, m.
    pitch_m: [f64; 2],
}

impl Grid {
    /// Cells within `reach` (rows, columns) of `cell`.
    fn near(&self, cell: usize, reach: [usize; 2]) -> impl Iterator<Item = usize> + '_ {
        let (r, c) = (cell / self.cols, cell % self.cols);
        let rows = r.saturating_sub(reach[0])..(r + reach[0] + 1).min(self.rows);
        let cols = c.saturating_sub(reach[1])..(c + reach[1] + 1).min(self.cols);
        rows.flat_map(move |rr| cols.clone().map(move |cc| rr * self.cols + cc))
    }

    /// Labels the groups of `on` cells linked within `reach`, 0, 1, ... (`usize::MAX` off).
    fn flood(&self, on: &[bool], reach: [usize; 2]) -> Vec<usize> {
        let mut labels = vec![usize::MAX; on.len()];
        let mut next = 0;
        let mut stack = Vec::new();
        for seed in 0..on.len() {
            if !on[seed] || labels[seed] != usize::MAX {
                continue;
            }
            labels[seed] = next;
            stack.push(seed);
            while let Some(cell) = stack.pop() {
                for n in self.near(cell, reach) {
                    if on[n] && labels[n] == usize::MAX {
                        labels[n] = next;
                        stack.push(n);
                    }
                }
            }
            next += 1;
        }
        labels
    }

    /// Labelled cells grown, ring by ring, over the unlabelled `touched` cells within
    /// `reach`: each joins the label that reached it first.
    fn grow(&self, labels: &[usize], touched: &[bool], reach: [usize; 2]) -> Vec<usize> {
        let mut out = labels.to_vec();
        for _ in 0..reach[0].max(reach[1]) {
            let before = out.clone();
            for cell in 0..out.len() {
                if before[cell] != usize::MAX || !touched[cell] {
                    continue;
                }
                if let Some(l) = self
                    .near(cell, [1, 1])
                    .map(|n| before[n])
                    .find(|&l| l != usize::MAX)
                {
                    out[cell] = l;
                }
            }
        }
        out
    }

    /// Grid-frame centre of a cell, m.
    fn centre_m(&self, cell: usize) -> [f64; 2] {
        let (r, c) = (cell / self.cols, cell % self.cols);
        [
            (c as f64 + 0.5) * self.pitch_m[1],
            (r as f64 + 0.5) * self.pitch_m[0],
        ]
    }

    /// The region of the cells labelled `label`; `None` when there are none.
    fn region(&self, labels: &[usize], label: usize) -> Option<FootprintRegion> {
        let cells: Vec<bool> = labels.iter().map(|&l| l == label).collect();
        let on = || cells.iter().enumerate().filter(|(_, &c)| c).map(|(i, _)| i);
        let rows = [
            on().map(|i| i / self.cols).min()?,
            on().map(|i| i / self.cols).max()? + 1,
        ];
        let cols = [
            on().map(|i| i % self.cols).min()?,
            on().map(|i| i % self.cols).max()? + 1,
        ];
        Some(FootprintRegion { cells, rows, cols })
    }
}

/// Whether cells with these extreme centres (m) fit one foot: at most [`MAX_FOOT_SPAN_M`]
/// between the farthest two, and at most [`MAX_FOOT_WIDTH_M`] across the line through them.
/// Two feet side by side are wider than a foot; two steps are longer.
fn one_foot(points: &[[f64; 2]]) -> bool {
    let mut far = (0.0_f64, [0.0; 2], [0.0; 2]);
    for a in points {
        for b in points {
            let d = libm::hypot(a[0] - b[0], a[1] - b[1]);
            if d > far.0 {
                far = (d, *a, *b);
            }
        }
    }
    let (length, a, b) = far;
    if length > MAX_FOOT_SPAN_M {
        return false;
    }
    if length == 0.0 {
        return true;
    }
    let normal = [-(b[1] - a[1]) / length, (b[0] - a[0]) / length];
    let across = points
        .iter()
        .map(|p| (p[0] - a[0]) * normal[0] + (p[1] - a[1]) * normal[1]);
    let (lo, hi) = across.fold((0.0_f64, 0.0_f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    hi - lo <= MAX_FOOT_WIDTH_M
}

/// Which foot each patch belongs to: patches join the first foot (in the order they were
/// found) whose cells and theirs still fit one foot ([`one_foot`]), else start a foot.
fn join_patches(grid: &Grid, labels: &[usize], patches: usize) -> Vec<usize> {
    let mut centres: Vec<Vec<[f64; 2]>> = vec![Vec::new(); patches];
    for (cell, &label) in labels.iter().enumerate() {
        if let Some(list) = centres.get_mut(label) {
            list.push(grid.centre_m(cell));
        }
    }
    // Extreme cell centres of each patch along x, y, x + y and x - y, both ways.
    let keys: [fn(&[f64; 2]) -> f64; 4] = [|c| c[0], |c| c[1], |c| c[0] + c[1], |c| c[0] - c[1]];
    let extremes: Vec<Vec<[f64; 2]>> = centres
        .iter()
        .map(|list| {
            let mut out = Vec::with_capacity(8);
            for key in keys {
                let by = |a: &&[f64; 2], b: &&[f64; 2]| key(a).total_cmp(&key(b));
                out.extend(list.iter().min_by(by).copied());
                out.extend(list.iter().max_by(by).copied());
            }
            out
        })
        .collect();
    let mut foot_of = vec![usize::MAX; patches];
    let mut feet: Vec<Vec<[f64; 2]>> = Vec::new();
    for (p, patch) in extremes.iter().enumerate() {
        let fits = feet.iter().position(|points| {
            let union: Vec<[f64; 2]> = points.iter().chain(patch).copied().collect();
            one_foot(&union)
        });
        match fits {
            Some(k) => {
                feet[k].extend(patch.iter().copied());
                foot_of[p] = k;
            }
            None => {
                foot_of[p] = feet.len();
                feet.push(patch.clone());
            }
        }
    }
    foot_of
}

/// The stances of one foot inside `stance`: its cells' load series over the stance and a frame
/// either side (so a stance cut by the recording's ends stays incomplete), with `thresholds`.
fn region_stances(
    rec: &MeasuredPressure,
    stance: &StanceInterval,
    region: &FootprintRegion,
    thresholds: &StanceThresholds,
) -> Result<Vec<StanceInterval>, CompareError> {
    let Some((_, _, area_m2)) = rec.layout.grid_m() else {
        return Ok(Vec::new());
    };
    let first = stance.first.saturating_sub(1);
    let end = (stance.end + 1).min(rec.frame_count());
    let loads: Vec<f64> = (first..end)
        .map(|f| {
            rec.frame(f).map_or(0.0, |frame| {
                frame
                    .iter()
                    .zip(&region.cells)
                    .zip(&rec.mask)
                    .filter(|((_, &inside), &sensor)| inside && sensor)
                    .map(|((&p, _), _)| f64::from(p) * area_m2)
                    .sum()
            })
        })
        .collect();
    let start_s = rec.time_s(first);
    let found = detect_stances(&loads, rec.rate_hz, start_s, thresholds)?;
    Ok(found
        .into_iter()
        .map(|s| StanceInterval {
            first: s.first + first,
            end: s.end + first,
            ..s
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::{find_footprints, StanceThresholds};
    use stancelab_trial::pressure::{AnteriorDirection, GridPlacement, SensorLayout};
    use stancelab_trial::MeasuredPressure;

    /// A 5 mm plate of `rows x cols` cells, 100 Hz, whose frames 2..frames-2 carry 200 kPa on
    /// the cells `loaded(frame, row, col)` picks.
    fn plate(
        rows: usize,
        cols: usize,
        frames: usize,
        loaded: impl Fn(usize, usize, usize) -> bool,
    ) -> MeasuredPressure {
        let mut frames_pa = vec![0.0_f32; frames * rows * cols];
        for f in 2..frames - 2 {
            for r in 0..rows {
                for c in 0..cols {
                    if loaded(f, r, c) {
                        frames_pa[(f * rows + r) * cols + c] = 2e5;
                    }
                }
            }
        }
        MeasuredPressure {
            rows,
            cols,
            layout: SensorLayout::Grid {
                row_pitch_m: 0.005,
                col_pitch_m: 0.005,
                sensor_area_m2: 2.5e-5,
            },
            placement: GridPlacement::unplaced(AnteriorDirection::PlusX),
            rate_hz: 100.0,
            start_time_s: 0.0,
            frames_pa,
            mask: vec![true; rows * cols],
            original_units: "kPa".to_owned(),
            foot: None,
        }
    }

    fn footprints(rec: &MeasuredPressure) -> Vec<super::Footprint> {
        let total = rec.total_force_series_n().unwrap();
        find_footprints(rec, &total, &StanceThresholds::default()).unwrap()
    }

    #[test]
    fn a_heel_and_a_forefoot_without_midfoot_contact_are_one_foot() {
        // Heel columns 2..14 and forefoot 26..50 (a 60 mm unloaded arch between them), 0.24 m
        // from heel to toes: one foot, so the stance keeps the whole grid.
        let rec = plate(24, 60, 40, |_, r, c| {
            (6..18).contains(&r) && ((2..14).contains(&c) || (26..50).contains(&c))
        });
        let found = footprints(&rec);
        assert_eq!(found.len(), 1);
        assert!(found[0].region.is_none());
        assert_eq!((found[0].stance.first, found[0].stance.end), (2, 38));
    }

    #[test]
    fn two_feet_side_by_side_are_two_footprints_with_their_own_cells() {
        // Two 0.2 m x 0.06 m feet 0.1 m apart across the plate, the second landing 10 frames
        // later: two footprints, each stance from its own load.
        let rec = plate(60, 50, 60, |f, r, c| {
            (5..45).contains(&c) && ((4..16).contains(&r) || ((36..48).contains(&r) && f >= 12))
        });
        let found = footprints(&rec);
        assert_eq!(found.len(), 2, "{found:?}");
        let (a, b) = (&found[0], &found[1]);
        assert_eq!((a.stance.first, b.stance.first), (2, 12));
        let (ra, rb) = (a.region.as_ref().unwrap(), b.region.as_ref().unwrap());
        assert!(
            ra.rows[1] <= 20 && rb.rows[0] >= 32,
            "{:?} {:?}",
            ra.rows,
            rb.rows
        );
        assert!(
            ra.cells.iter().zip(&rb.cells).all(|(&x, &y)| !(x && y)),
            "no cell in both"
        );
    }
}
