//! The personal outline: a plan-view reshaping of the sole, so that one foot's cross-sections
//! (heel breadth, the arch's contact band, the forefoot and toe box) are as wide and sit where
//! its own do.
//!
//! First a stretch along the foot: `x` goes to `g(x)`, piecewise linear between knots (the
//! heel, the metatarsal-head line, the toe tip where their places differ from the parametric
//! sole's). Then at the stretched station `x` every point's `y` goes to
//! `shift(x) + scale(x) * y`, both read piecewise linearly between the stations and held
//! constant beyond the first and last. Each
//! cross-section is stretched and moved as a whole (its rounded edge and arch rise with it), so
//! the map is one-to-one in plan for every positive scale and the triangles, segments, regions
//! and tissue thickness stay the same; only positions (and the landmarks, the hinge and the
//! outline with them) move.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::error::InputError;

use super::SoleMesh;

/// A plan-view warp of the sole: a stretch along the foot, then per-station shift and width
/// scale of its cross-sections.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutlineWarp {
    /// Knots of the stretch along the foot: sole-frame x before, m, strictly ascending (empty:
    /// no stretch). Between knots x is mapped linearly, beyond the first and last it moves with
    /// them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub along_from_m: Vec<f64>,
    /// Where each knot goes, m, strictly ascending.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub along_to_m: Vec<f64>,
    /// Sole-frame x of the stations (after the stretch), m, strictly ascending.
    pub stations_m: Vec<f64>,
    /// Shift of each station's cross-section along the sole frame's y, m (+y is the foot's
    /// left).
    pub shift_m: Vec<f64>,
    /// Width scale of each station's cross-section about the sole's long axis (`y = 0`).
    pub scale: Vec<f64>,
}

impl OutlineWarp {
    /// Most stations.
    pub const MAX_STATIONS: usize = 64;
    /// Largest shift accepted, m (either sign).
    pub const MAX_SHIFT_M: f64 = 0.03;
    /// Scales accepted: a cross-section at most halved or doubled.
    pub const SCALE_RANGE: (f64, f64) = (0.5, 2.0);

    /// The warp that changes nothing, at `stations_m`.
    #[must_use]
    pub fn identity(stations_m: Vec<f64>) -> Self {
        let n = stations_m.len();
        Self {
            along_from_m: Vec::new(),
            along_to_m: Vec::new(),
            stations_m,
            shift_m: vec![0.0; n],
            scale: vec![1.0; n],
        }
    }

    /// Checks the stations, shifts and scales.
    ///
    /// # Errors
    /// [`InputError::Parameter`] naming what is wrong: the number of stations (2 to
    /// [`OutlineWarp::MAX_STATIONS`], one shift and one scale each), stations not finite or not
    /// ascending, a shift beyond [`OutlineWarp::MAX_SHIFT_M`] or a scale outside
    /// [`OutlineWarp::SCALE_RANGE`]; stretch knots without targets, not ascending, or moved
    /// beyond [`OutlineWarp::MAX_SHIFT_M`].
    pub fn validate(&self) -> Result<(), InputError> {
        let n = self.stations_m.len();
        if !(2..=Self::MAX_STATIONS).contains(&n) {
            return Err(InputError::Parameter {
                name: "outline stations",
                value: n as f64,
                expected: "between 2 and 64 stations",
            });
        }
        if self.shift_m.len() != n || self.scale.len() != n {
            return Err(InputError::Parameter {
                name: "outline shifts and scales",
                value: self.shift_m.len().min(self.scale.len()) as f64,
                expected: "one shift and one scale per station",
            });
        }
        self.validate_along()?;
        let ascending = self.stations_m.windows(2).all(|w| w[0] < w[1]);
        if let Some(x) = self.stations_m.iter().find(|x| !x.is_finite()) {
            return Err(InputError::Parameter {
                name: "outline station",
                value: *x,
                expected: "a finite sole-frame x, m",
            });
        }
        if !ascending {
            return Err(InputError::Parameter {
                name: "outline stations",
                value: f64::NAN,
                expected: "stations in strictly ascending order",
            });
        }
        if let Some(s) = self
            .shift_m
            .iter()
            .find(|s| !s.is_finite() || s.abs() > Self::MAX_SHIFT_M)
        {
            return Err(InputError::Parameter {
                name: "outline shift",
                value: *s,
                expected: "a shift within +-0.03 m",
            });
        }
        let (lo, hi) = Self::SCALE_RANGE;
        if let Some(s) = self
            .scale
            .iter()
            .find(|s| !s.is_finite() || !(lo..=hi).contains(*s))
        {
            return Err(InputError::Parameter {
                name: "outline scale",
                value: *s,
                expected: "a scale between 0.5 and 2",
            });
        }
        Ok(())
    }

    fn validate_along(&self) -> Result<(), InputError> {
        let (from, to) = (&self.along_from_m, &self.along_to_m);
        if from.len() != to.len() || from.len() == 1 || from.len() > Self::MAX_STATIONS {
            return Err(InputError::Parameter {
                name: "outline stretch knots",
                value: from.len() as f64,
                expected: "none, or 2 to 64 knots with one target each",
            });
        }
        let ascending =
            |v: &[f64]| v.iter().all(|x| x.is_finite()) && v.windows(2).all(|w| w[0] < w[1]);
        if !ascending(from) || !ascending(to) {
            return Err(InputError::Parameter {
                name: "outline stretch knots",
                value: f64::NAN,
                expected: "finite knots and targets in strictly ascending order",
            });
        }
        if let Some(d) = from
            .iter()
            .zip(to)
            .map(|(a, b)| b - a)
            .find(|d| d.abs() > Self::MAX_SHIFT_M)
        {
            return Err(InputError::Parameter {
                name: "outline stretch",
                value: d,
                expected: "knots moved by at most 0.03 m",
            });
        }
        Ok(())
    }

    /// True when the stretch moves no knot, every shift is zero and every scale one.
    #[must_use]
    pub fn is_identity(&self) -> bool {
        self.along_from_m
            .iter()
            .zip(&self.along_to_m)
            .all(|(a, b)| a == b)
            && self.shift_m.iter().all(|s| *s == 0.0)
            && self.scale.iter().all(|s| *s == 1.0)
    }

    /// Sole-frame `x` (m) after the stretch along the foot.
    #[must_use]
    pub fn along(&self, x: f64) -> f64 {
        let (from, to) = (&self.along_from_m, &self.along_to_m);
        let n = from.len().min(to.len());
        if n < 2 {
            return x;
        }
        // Beyond the knots: moved with the nearest one.
        if x < from[0] {
            return x - from[0] + to[0];
        }
        if x > from[n - 1] {
            return x - from[n - 1] + to[n - 1];
        }
        let k = from[..n].partition_point(|v| *v <= x).clamp(1, n - 1);
        let f = (x - from[k - 1]) / (from[k] - from[k - 1]);
        to[k - 1] + f * (to[k] - to[k - 1])
    }

    /// Shift (m) and scale at sole-frame `x` (m): linear between stations, constant beyond.
    #[must_use]
    pub fn at(&self, x: f64) -> (f64, f64) {
        let s = &self.stations_m;
        let n = s.len().min(self.shift_m.len()).min(self.scale.len());
        if n == 0 {
            return (0.0, 1.0);
        }
        if n == 1 || x <= s[0] {
            return (self.shift_m[0], self.scale[0]);
        }
        if x >= s[n - 1] {
            return (self.shift_m[n - 1], self.scale[n - 1]);
        }
        let k = s[..n].partition_point(|v| *v <= x).clamp(1, n - 1);
        let f = ((x - s[k - 1]) / (s[k] - s[k - 1])).clamp(0.0, 1.0);
        let lerp = |v: &[f64]| v[k - 1] + f * (v[k] - v[k - 1]);
        (lerp(&self.shift_m), lerp(&self.scale))
    }

    /// Sole-frame plan point `p` moved by the warp: stretched along, then its cross-section
    /// shifted and scaled at the stretched x.
    #[must_use]
    pub fn apply(&self, p: DVec2) -> DVec2 {
        let x = self.along(p.x);
        let (shift, scale) = self.at(x);
        DVec2::new(x, shift + scale * p.y)
    }
}

impl SoleMesh {
    /// This sole with its plan reshaped by `warp` ([`OutlineWarp`]): every vertex, landmark and
    /// outline point moves in y by the warp at its x; the hinge runs through the moved first and
    /// fifth heads. Triangles, segments, regions and tissue thickness stay the same.
    #[must_use]
    pub fn with_outline(&self, warp: &OutlineWarp) -> SoleMesh {
        let mut out = self.clone();
        let move3 = |p: DVec3| warp.apply(p.truncate()).extend(p.z);
        for p in &mut out.mesh.positions {
            *p = move3(*p);
        }
        let lm = &mut out.landmarks;
        for p in [
            &mut lm.calcaneus,
            &mut lm.medial_malleolus,
            &mut lm.lateral_malleolus,
            &mut lm.mth1,
            &mut lm.mth5,
            &mut lm.toe,
        ] {
            *p = move3(*p);
        }
        // The hinge axis runs through the head centres (`generate`): keep its sense.
        let old = self.landmarks.mth5 - self.landmarks.mth1;
        let sense = if old.dot(self.mtp_axis_direction) < 0.0 {
            -1.0
        } else {
            1.0
        };
        let offset = self.mtp_axis_point - self.landmarks.mth1;
        out.mtp_axis_point = out.landmarks.mth1 + offset;
        out.mtp_axis_direction = (out.landmarks.mth5 - out.landmarks.mth1)
            .try_normalize()
            .map_or(self.mtp_axis_direction, |d| d * sense);
        out.outline = self.outline.iter().map(|p| warp.apply(*p)).collect();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Side, SoleParams};

    fn warp() -> OutlineWarp {
        OutlineWarp {
            along_from_m: Vec::new(),
            along_to_m: Vec::new(),
            stations_m: vec![0.02, 0.1, 0.2],
            shift_m: vec![0.002, -0.004, 0.001],
            scale: vec![0.9, 1.2, 1.05],
        }
    }

    /// Reading between stations is linear and constant beyond them.
    #[test]
    fn warp_reads_linearly_and_holds_beyond_the_stations() {
        let w = warp();
        assert!(w.validate().is_ok());
        let (a, b) = w.at(0.06);
        assert!((a - (-0.001)).abs() < 1e-15 && (b - 1.05).abs() < 1e-15);
        assert_eq!(w.at(-1.0), (0.002, 0.9));
        assert_eq!(w.at(0.3), (0.001, 1.05));
        assert_eq!(w.at(0.1), (-0.004, 1.2));
        let p = w.apply(DVec2::new(0.1, 0.01));
        assert!((p - DVec2::new(0.1, -0.004 + 0.012)).length() < 1e-15);
    }

    /// The stretch maps knots onto their targets, linearly between and rigidly beyond them.
    #[test]
    fn stretch_maps_knots_and_moves_rigidly_beyond_them() {
        let mut w = warp();
        w.along_from_m = vec![0.0, 0.18, 0.25];
        w.along_to_m = vec![0.0, 0.172, 0.24];
        assert!(w.validate().is_ok());
        assert!((w.along(0.18) - 0.172).abs() < 1e-15);
        assert!((w.along(0.09) - 0.086).abs() < 1e-15);
        assert!((w.along(0.26) - 0.25).abs() < 1e-15);
        assert!((w.along(-0.01) + 0.01).abs() < 1e-15);
        let p = w.apply(DVec2::new(0.18, 0.02));
        let (s, k) = w.at(0.172);
        assert!((p - DVec2::new(0.172, s + k * 0.02)).length() < 1e-15);
        w.along_to_m[1] = 0.3;
        assert!(w.validate().is_err(), "a knot moved 0.12 m");
        w.along_to_m = vec![0.0];
        assert!(w.validate().is_err(), "knots without targets");
    }

    /// Out-of-range warps are refused with what is wrong.
    #[test]
    fn bad_warps_are_refused() {
        let mut w = warp();
        w.scale[1] = 0.3;
        assert!(w.validate().unwrap_err().to_string().contains("scale"));
        let mut w = warp();
        w.shift_m[0] = f64::NAN;
        assert!(w.validate().unwrap_err().to_string().contains("shift"));
        let mut w = warp();
        w.stations_m[2] = 0.05;
        assert!(w.validate().unwrap_err().to_string().contains("ascending"));
        let mut w = warp();
        w.scale.pop();
        assert!(w.validate().is_err());
        assert!(OutlineWarp::identity(vec![0.0]).validate().is_err());
    }

    /// The identity warp changes nothing; a warp moves only y, keeps the mesh's triangles and
    /// attributes, and carries the hinge with the heads, for both feet.
    #[test]
    fn warped_sole_moves_in_y_only_and_keeps_its_hinge_through_the_heads() {
        for side in [Side::Right, Side::Left] {
            let sole = SoleMesh::generate(&SoleParams::new(side, 0.25, 0.095)).unwrap();
            let same = sole.with_outline(&OutlineWarp::identity(vec![0.0, 0.25]));
            assert_eq!(same.mesh.positions, sole.mesh.positions);
            assert_eq!(same.mtp_axis_direction, sole.mtp_axis_direction);
            let w = warp();
            let shaped = sole.with_outline(&w);
            assert_eq!(shaped.mesh.triangles, sole.mesh.triangles);
            assert_eq!(shaped.region, sole.region);
            assert_eq!(shaped.tissue_thickness_m, sole.tissue_thickness_m);
            for (a, b) in sole.mesh.positions.iter().zip(&shaped.mesh.positions) {
                assert_eq!((a.x, a.z), (b.x, b.z));
                let (s, k) = w.at(a.x);
                assert!((b.y - (s + k * a.y)).abs() < 1e-15);
            }
            // With a stretch the heads move along with the vertices around them.
            let mut stretched = w.clone();
            stretched.along_from_m = vec![0.0, 0.25];
            stretched.along_to_m = vec![0.0, 0.24];
            let shorter = sole.with_outline(&stretched);
            let m1 = shorter.landmarks.mth1;
            assert!((m1.x - 0.96 * sole.landmarks.mth1.x).abs() < 1e-12);
            // The hinge passes through both moved heads and keeps its sense.
            let d = shaped.mtp_axis_direction;
            assert!(d.dot(sole.mtp_axis_direction) > 0.9);
            for head in [shaped.landmarks.mth1, shaped.landmarks.mth5] {
                let r = head - shaped.mtp_axis_point;
                assert!((r - d * r.dot(d)).length() < 1e-12);
            }
            // Each triangle keeps its orientation in plan (the map is one-to-one).
            let plan_area = |m: &crate::geometry::TriMesh, i: usize| {
                let [a, b, c] = m.triangles[i].map(|v| m.positions[v as usize].truncate());
                (b - a).perp_dot(c - a)
            };
            for i in 0..sole.mesh.len() {
                let (before, after) = (plan_area(&sole.mesh, i), plan_area(&shaped.mesh, i));
                assert!(
                    before.abs() < 1e-10 || before * after > 0.0,
                    "triangle {i} flipped"
                );
            }
        }
    }
}
