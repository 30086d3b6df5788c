//! Cells of the sensor grid sorted into the seed's subareas, the insole mask, and peak pressures.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use stancelab_core::geometry::SoleMesh;
use stancelab_core::raster::SensorGrid;

/// The subareas of seed 000 (defined in the core with the sole's regions).
pub use stancelab_core::geometry::Subarea;

/// Peak pressures of seed 000 Table 1 (the largest cell pressure over the stance), Pa.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SubareaPeaks {
    /// Whole foot.
    pub foot_pa: f64,
    /// Forefoot.
    pub forefoot_pa: f64,
    /// Midfoot.
    pub midfoot_pa: f64,
    /// Hindfoot.
    pub hindfoot_pa: f64,
}

impl SubareaPeaks {
    fn raise(&mut self, subarea: Subarea, pressure_pa: f64) {
        self.foot_pa = self.foot_pa.max(pressure_pa);
        let slot = match subarea {
            Subarea::Hindfoot => &mut self.hindfoot_pa,
            Subarea::Midfoot => &mut self.midfoot_pa,
            Subarea::Forefoot => &mut self.forefoot_pa,
        };
        *slot = slot.max(pressure_pa);
    }
}

/// A cell further than this from every element centroid (plan view, foot flat) belongs to no
/// subarea, m: off the footprint only noise lands.
const FOOTPRINT_REACH_M: f64 = 0.015;

/// The subarea of each cell (row-major): that of the nearest element centroid of the flat
/// foot seen from above, `None` off the footprint. The flat foot's frame is the walking lab's.
#[must_use]
pub fn cell_subareas(sole: &SoleMesh, grid: &SensorGrid) -> Vec<Option<Subarea>> {
    let centroids: Vec<(DVec2, Subarea)> = (0..sole.mesh.len())
        .filter_map(|i| {
            let region = sole.region.get(i)?;
            Some((sole.mesh.centroid(i).truncate(), Subarea::of(*region)))
        })
        .collect();
    let reach2 = FOOTPRINT_REACH_M * FOOTPRINT_REACH_M;
    let mut out = Vec::with_capacity(grid.len());
    for r in 0..grid.rows {
        for c in 0..grid.cols {
            let p = grid.cell_center_lab(r, c);
            let nearest = centroids
                .iter()
                .map(|(q, s)| ((*q - p).length_squared(), *s))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            out.push(nearest.filter(|(d2, _)| *d2 <= reach2).map(|(_, s)| s));
        }
    }
    out
}

/// The insole mask (row-major, true = sensor): a cell is kept when its centre or one of its
/// corners lies inside the sole outline of the flat foot seen from above.
#[must_use]
pub fn outline_mask(sole: &SoleMesh, grid: &SensorGrid) -> Vec<bool> {
    let (h, w) = (grid.row_pitch_m, grid.col_pitch_m);
    let mut out = Vec::with_capacity(grid.len());
    for r in 0..grid.rows {
        for c in 0..grid.cols {
            let (x0, y0) = (c as f64 * w, r as f64 * h);
            let probes = [
                DVec2::new(x0 + 0.5 * w, y0 + 0.5 * h),
                DVec2::new(x0, y0),
                DVec2::new(x0 + w, y0),
                DVec2::new(x0, y0 + h),
                DVec2::new(x0 + w, y0 + h),
            ];
            out.push(
                probes
                    .iter()
                    .any(|&p| inside(&sole.outline, grid.to_lab(p))),
            );
        }
    }
    out
}

/// Even-odd point-in-polygon test.
fn inside(polygon: &[DVec2], p: DVec2) -> bool {
    let mut result = false;
    let n = polygon.len();
    for i in 0..n {
        let a = polygon[i];
        let b = polygon[(i + 1) % n];
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                result = !result;
            }
        }
    }
    result
}

/// Peaks over every frame of `maps_pa` (frames x cells, Pa) per subarea of `subareas`.
#[must_use]
pub fn subarea_peaks(maps_pa: &[f64], subareas: &[Option<Subarea>]) -> SubareaPeaks {
    let mut peaks = SubareaPeaks::default();
    if subareas.is_empty() {
        return peaks;
    }
    for frame in maps_pa.chunks_exact(subareas.len()) {
        for (p, s) in frame.iter().zip(subareas) {
            if let Some(s) = s {
                peaks.raise(*s, *p);
            }
        }
    }
    peaks
}
