//! The personal plantar relief: a smooth height field added to the parametric sole's unloaded
//! surface, so that one foot's arch, metatarsal heads and toe pads sit where and as high as its
//! own do.
//!
//! The field is a raster of heights over the sole frame (x anterior, y to the left, m), read
//! bilinearly between its nodes and zero outside them. It is static (the same in every frame of
//! a stance) and its nodes are a few millimetres apart, several times fewer values than one
//! pressure map has cells. A constant or a plane added to the sole is taken up by the
//! load-driven pose (height, pitch, roll), so only the field's curvature moves load.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::InputError;

use super::SoleMesh;

/// A raster of relief heights over the sole frame.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReliefMap {
    /// Sole-frame position `(x, y)` of node `(0, 0)`, m.
    pub origin_m: [f64; 2],
    /// Distance between nodes along x and along y, m.
    pub pitch_m: f64,
    /// Nodes along x.
    pub cols: usize,
    /// Nodes along y.
    pub rows: usize,
    /// Heights, m, row-major (`rows * cols`; row `r` is at `y = origin_y + r * pitch`); positive
    /// lifts the sole off the ground there.
    pub heights_m: Vec<f64>,
}

impl ReliefMap {
    /// Largest height accepted, m (either sign): above any plantar relief the soft tissue can
    /// make (the generic sole's medial arch rises 16 mm).
    pub const MAX_HEIGHT_M: f64 = 0.02;
    /// Most nodes along either axis.
    pub const MAX_NODES: usize = 400;

    /// A zero field with nodes `pitch_m` apart covering the rectangle `lo`-`hi` (sole frame, m)
    /// with one node to spare on every side.
    ///
    /// # Errors
    /// [`InputError::Parameter`] for a pitch outside 1-50 mm or a rectangle needing more than
    /// [`ReliefMap::MAX_NODES`] nodes along an axis.
    pub fn covering(lo: DVec2, hi: DVec2, pitch_m: f64) -> Result<Self, InputError> {
        check_pitch(pitch_m)?;
        let span = (hi - lo).max(DVec2::ZERO);
        let count = |extent: f64| (extent / pitch_m).ceil() as usize + 3;
        let (cols, rows) = (count(span.x), count(span.y));
        if !span.is_finite() || cols > Self::MAX_NODES || rows > Self::MAX_NODES {
            return Err(InputError::Parameter {
                name: "relief extent",
                value: span.max_element(),
                expected: "a sole-sized rectangle (at most 400 nodes along an axis)",
            });
        }
        Ok(Self {
            origin_m: (lo - DVec2::splat(pitch_m)).to_array(),
            pitch_m,
            cols,
            rows,
            heights_m: vec![0.0; cols * rows],
        })
    }

    /// Checks the raster's shape and heights.
    ///
    /// # Errors
    /// [`InputError::Parameter`] naming what is wrong: the pitch, the node counts, the number
    /// of heights, or the first height that is not finite or exceeds
    /// [`ReliefMap::MAX_HEIGHT_M`].
    pub fn validate(&self) -> Result<(), InputError> {
        check_pitch(self.pitch_m)?;
        if self.cols > Self::MAX_NODES || self.rows > Self::MAX_NODES {
            return Err(InputError::Parameter {
                name: "relief nodes",
                value: self.cols.max(self.rows) as f64,
                expected: "at most 400 nodes along an axis",
            });
        }
        if self.heights_m.len() != self.cols * self.rows {
            return Err(InputError::Parameter {
                name: "relief heights",
                value: self.heights_m.len() as f64,
                expected: "rows x cols heights",
            });
        }
        if !DVec2::from_array(self.origin_m).is_finite() {
            return Err(InputError::Parameter {
                name: "relief origin",
                value: f64::NAN,
                expected: "a finite origin, m",
            });
        }
        if let Some(h) = self
            .heights_m
            .iter()
            .find(|h| !h.is_finite() || h.abs() > Self::MAX_HEIGHT_M)
        {
            return Err(InputError::Parameter {
                name: "relief height",
                value: *h,
                expected: "a height within +-0.02 m",
            });
        }
        Ok(())
    }

    /// True when every height is zero.
    #[must_use]
    pub fn is_zero(&self) -> bool {
        self.heights_m.iter().all(|h| *h == 0.0)
    }

    /// The bilinear weights of sole-frame point `p`: up to four `(node index, weight)` pairs
    /// summing to one, none outside the raster.
    #[must_use]
    pub fn weights(&self, p: DVec2) -> Option<[(usize, f64); 4]> {
        let g = (p - DVec2::from_array(self.origin_m)) / self.pitch_m;
        if !g.is_finite() || g.x < 0.0 || g.y < 0.0 {
            return None;
        }
        let (c, r) = (g.x.floor() as usize, g.y.floor() as usize);
        if c + 1 >= self.cols || r + 1 >= self.rows {
            return None;
        }
        let (fx, fy) = (g.x - c as f64, g.y - r as f64);
        let at = |rr: usize, cc: usize| rr * self.cols + cc;
        Some([
            (at(r, c), (1.0 - fx) * (1.0 - fy)),
            (at(r, c + 1), fx * (1.0 - fy)),
            (at(r + 1, c), (1.0 - fx) * fy),
            (at(r + 1, c + 1), fx * fy),
        ])
    }

    /// The height at sole-frame plan point `p`, m (0 outside the raster).
    #[must_use]
    pub fn height_m(&self, p: DVec2) -> f64 {
        self.weights(p).map_or(0.0, |w| {
            w.iter()
                .map(|(i, wi)| self.heights_m.get(*i).copied().unwrap_or(0.0) * wi)
                .sum()
        })
    }

    /// Sole-frame position of node `i`, m.
    #[must_use]
    pub fn node_m(&self, i: usize) -> DVec2 {
        let (r, c) = (i / self.cols.max(1), i % self.cols.max(1));
        DVec2::from_array(self.origin_m) + DVec2::new(c as f64, r as f64) * self.pitch_m
    }
}

fn check_pitch(pitch_m: f64) -> Result<(), InputError> {
    if (1e-3..=0.05).contains(&pitch_m) {
        Ok(())
    } else {
        Err(InputError::Parameter {
            name: "relief pitch",
            value: pitch_m,
            expected: "a node spacing between 1 and 50 mm",
        })
    }
}

impl SoleMesh {
    /// This sole with `relief` added to its unloaded surface: every vertex rises by the field's
    /// height under it (the rounded edge with the plantar patch), so the triangles, segments,
    /// regions, tissue thickness and landmarks stay the same.
    #[must_use]
    pub fn with_relief(&self, relief: &ReliefMap) -> SoleMesh {
        let mut out = self.clone();
        for p in &mut out.mesh.positions {
            p.z += relief.height_m(p.truncate());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Side, SoleParams};

    /// Bilinear reading: exact at nodes, linear between them, weights summing to one, zero
    /// outside.
    #[test]
    fn relief_reads_bilinearly() {
        let mut f =
            ReliefMap::covering(DVec2::new(0.0, -0.05), DVec2::new(0.25, 0.05), 0.005).unwrap();
        assert_eq!((f.cols, f.rows), (53, 23));
        let i = 7 * f.cols + 11;
        f.heights_m[i] = 0.002;
        let node = f.node_m(i);
        assert!((f.height_m(node) - 0.002).abs() < 1e-15);
        let half = node + DVec2::new(0.0025, 0.0);
        assert!((f.height_m(half) - 0.001).abs() < 1e-12);
        let w = f.weights(half + DVec2::new(0.0007, 0.0013)).unwrap();
        assert!((w.iter().map(|x| x.1).sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(f.height_m(DVec2::new(-1.0, 0.0)), 0.0);
        assert!(f.validate().is_ok());
        f.heights_m[3] = 0.03;
        assert!(f.validate().is_err());
        assert!(ReliefMap::covering(DVec2::ZERO, DVec2::splat(10.0), 0.005).is_err());
        assert!(ReliefMap::covering(DVec2::ZERO, DVec2::splat(0.1), 0.0).is_err());
    }

    /// Adding a relief moves vertices only in z, by the field under them, and keeps the mesh's
    /// triangles and attributes.
    #[test]
    fn with_relief_moves_only_heights() {
        let sole = SoleMesh::generate(&SoleParams::new(Side::Left, 0.25, 0.095)).unwrap();
        let mut f =
            ReliefMap::covering(DVec2::new(0.0, -0.06), DVec2::new(0.25, 0.06), 0.006).unwrap();
        for i in 0..f.heights_m.len() {
            let p = f.node_m(i);
            f.heights_m[i] = 0.003 * libm::sin(p.x * 40.0) * libm::cos(p.y * 30.0);
        }
        let shaped = sole.with_relief(&f);
        assert_eq!(shaped.mesh.triangles, sole.mesh.triangles);
        assert_eq!(shaped.region, sole.region);
        let mut moved = 0;
        for (a, b) in sole.mesh.positions.iter().zip(&shaped.mesh.positions) {
            assert_eq!(a.truncate(), b.truncate());
            let dz = b.z - a.z;
            assert!((dz - f.height_m(a.truncate())).abs() < 1e-15);
            if dz.abs() > 1e-4 {
                moved += 1;
            }
        }
        assert!(moved > 500, "only {moved} vertices moved");
    }
}
