//! The measured sensor grid: size, pitch and placement in the lab.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::RasterError;

/// Most cells a [`SensorGrid`] may have (2^22, 32 MiB of `f64`): far above any plate or
/// walkway (a 2 m Tekscan walkway at 5 mm pitch has about 10^5), small enough that a bad
/// header is an error rather than an allocation.
pub const MAX_GRID_CELLS: usize = 1 << 22;

/// Smallest and largest accepted pitch, m: 10 um to 1 m. Real sensor pitches are 2 to 10 mm;
/// the bounds catch a pitch given in millimetres and keep cell coordinates far from overflow.
pub const PITCH_RANGE_M: (f64, f64) = (1e-5, 1.0);

/// A rectangular grid of pressure-sensing cells lying in the ground plane z = 0.
///
/// Cell `(r, c)` covers grid-local `x in [c * col_pitch_m, (c + 1) * col_pitch_m]` and
/// `y in [r * row_pitch_m, (r + 1) * row_pitch_m]`. A grid-local point goes to the lab by a
/// rotation of `angle_rad` about +z (counter-clockwise seen from above) followed by a
/// translation by `origin_m`, so `origin_m` is the lab position of the outer corner of cell
/// (0, 0) and columns run along the lab direction `(cos angle, sin angle)`. Maps over the grid
/// are row-major: cell `(r, c)` is entry `r * cols + c`.
///
/// Lengths in metres, angle in radians. Check a grid with [`SensorGrid::validate`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorGrid {
    /// Number of rows (cells along grid-local y).
    pub rows: usize,
    /// Number of columns (cells along grid-local x).
    pub cols: usize,
    /// Cell size along grid-local y, m.
    pub row_pitch_m: f64,
    /// Cell size along grid-local x, m.
    pub col_pitch_m: f64,
    /// Lab (x, y) of the grid-local origin, the outer corner of cell (0, 0), m.
    pub origin_m: DVec2,
    /// Rotation of the grid-local axes from the lab axes about +z, rad.
    pub angle_rad: f64,
}

impl SensorGrid {
    /// An axis-aligned grid (`angle_rad = 0`) with its cell (0, 0) corner at `origin_m`.
    #[must_use]
    pub fn aligned(
        rows: usize,
        cols: usize,
        row_pitch_m: f64,
        col_pitch_m: f64,
        origin_m: DVec2,
    ) -> Self {
        Self {
            rows,
            cols,
            row_pitch_m,
            col_pitch_m,
            origin_m,
            angle_rad: 0.0,
        }
    }

    /// Checks that the grid can be rasterised onto.
    ///
    /// # Errors
    /// [`RasterError::EmptyGrid`], [`RasterError::GridTooLarge`] (more than
    /// [`MAX_GRID_CELLS`]), [`RasterError::Pitch`] (not positive and finite) or
    /// [`RasterError::Placement`] (non-finite origin or angle).
    pub fn validate(&self) -> Result<(), RasterError> {
        let (rows, cols) = (self.rows, self.cols);
        if rows == 0 || cols == 0 {
            return Err(RasterError::EmptyGrid { rows, cols });
        }
        if rows.checked_mul(cols).is_none_or(|n| n > MAX_GRID_CELLS) {
            return Err(RasterError::GridTooLarge {
                rows,
                cols,
                max: MAX_GRID_CELLS,
            });
        }
        for (name, value) in [
            ("row_pitch_m", self.row_pitch_m),
            ("col_pitch_m", self.col_pitch_m),
        ] {
            if !(PITCH_RANGE_M.0..=PITCH_RANGE_M.1).contains(&value) {
                return Err(RasterError::Pitch { name, value });
            }
        }
        let placement = [
            ("origin_m.x", self.origin_m.x),
            ("origin_m.y", self.origin_m.y),
            ("angle_rad", self.angle_rad),
        ];
        if let Some(&(name, value)) = placement.iter().find(|(_, v)| !v.is_finite()) {
            return Err(RasterError::Placement { name, value });
        }
        Ok(())
    }

    /// Number of cells, `rows * cols` (saturating; a valid grid never saturates).
    #[must_use]
    pub fn len(&self) -> usize {
        self.rows.saturating_mul(self.cols)
    }

    /// True when the grid has no cells.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Area of one cell, m2.
    #[must_use]
    pub fn cell_area_m2(&self) -> f64 {
        self.row_pitch_m * self.col_pitch_m
    }

    /// Unit lab direction of the grid-local x axis, `(cos angle, sin angle)`.
    #[must_use]
    pub fn x_axis(&self) -> DVec2 {
        let (sin, cos) = libm::sincos(self.angle_rad);
        DVec2::new(cos, sin)
    }

    /// Grid-local position (m) of a lab point (x, y in m).
    #[must_use]
    pub fn to_local(&self, lab_xy: DVec2) -> DVec2 {
        // Inverse rotation: rotate by -angle.
        let a = self.x_axis();
        let d = lab_xy - self.origin_m;
        DVec2::new(a.x * d.x + a.y * d.y, a.x * d.y - a.y * d.x)
    }

    /// Lab position (x, y in m) of a grid-local point (m).
    #[must_use]
    pub fn to_lab(&self, local: DVec2) -> DVec2 {
        self.origin_m + self.x_axis().rotate(local)
    }

    /// The cell `(row, col)` containing a lab point, or `None` off the grid (or for NaN).
    ///
    /// Cells are half-open for this point query, `[c, c + 1) x [r, r + 1)` in pitch units, so
    /// every point on the grid has exactly one cell and the far edges belong to no cell.
    #[must_use]
    pub fn cell_of(&self, lab_xy: DVec2) -> Option<(usize, usize)> {
        let p = self.to_local(lab_xy);
        let u = (p.x / self.col_pitch_m).floor();
        let v = (p.y / self.row_pitch_m).floor();
        // Comparisons are false for NaN, so NaN lands in `None`.
        let inside = u >= 0.0 && v >= 0.0 && u < self.cols as f64 && v < self.rows as f64;
        inside.then_some((v as usize, u as usize))
    }

    /// Lab position (x, y in m) of the centre of cell `(r, c)`.
    ///
    /// Indices past the grid are not an error: the result is where that cell would be.
    #[must_use]
    pub fn cell_center_lab(&self, r: usize, c: usize) -> DVec2 {
        let local = DVec2::new(
            (c as f64 + 0.5) * self.col_pitch_m,
            (r as f64 + 0.5) * self.row_pitch_m,
        );
        self.to_lab(local)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_and_lab_are_inverse_and_centres_map_to_their_cells() {
        let g = SensorGrid {
            rows: 7,
            cols: 5,
            row_pitch_m: 0.005,
            col_pitch_m: 0.008,
            origin_m: DVec2::new(0.3, -0.1),
            angle_rad: 2.4,
        };
        g.validate().unwrap();
        for r in 0..g.rows {
            for c in 0..g.cols {
                let p = g.cell_center_lab(r, c);
                assert_eq!(g.cell_of(p), Some((r, c)));
                // Rounding of one rotation and translation at 0.3 m: 1e-15 m.
                assert!((g.to_lab(g.to_local(p)) - p).length() < 1e-15);
            }
        }
        // Column direction: cell (0, 1) is one column pitch from (0, 0) along x_axis().
        let step = g.cell_center_lab(0, 1) - g.cell_center_lab(0, 0);
        assert!((step - 0.008 * g.x_axis()).length() < 1e-15);
        assert_eq!(g.cell_of(g.to_lab(DVec2::new(-1e-6, 0.001))), None);
        assert_eq!(
            g.cell_of(g.to_lab(DVec2::new(0.001, 7.0 * 0.005 + 1e-9))),
            None
        );
        assert_eq!(g.cell_of(DVec2::NAN), None);
    }
}
