//! The parametric ankle: talar dome and tibial plafond about the ankle axis (seed 002).
//!
//! Ankle frame (metres): origin on the ankle axis at mid-width of the talar dome, x anterior,
//! y medial (right ankle), z superior; the ankle axis is +y, and a positive (dorsiflexion)
//! rotation of the tibia about it carries the plafond anteriorly over the talus. A surface
//! point at arc angle `phi` (from +z towards +x) and width `y` on radius `r` is
//! `(r sin phi, y, r cos phi)`.
//!
//! The talar dome is a cylinder of radius `talar_radius_m`. The tibial plafond lies at radius
//! `talar_radius_m + gap(s, y)` in the tibial frame, `s` the arc length from the plafond apex:
//! `gap = min_gap + ap_curvature s^2 + ml_curvature y^2 + lateral_slope y + depressions`, so
//! the spring length at talar arc angle `phi` and ankle angle `theta` is `gap` evaluated at
//! plafond angle `phi - theta`. The two depressions deepen the gap beyond the threshold, which
//! leaves a central talar region inactive throughout stance, as the paper describes (seed 002,
//! Discussion).

use glam::DVec3;
use serde::{Deserialize, Serialize};
use stancelab_core::geometry::TriMesh;

use crate::error::AnkleError;
use crate::ligaments::Ligament;

/// A depression of the tibial plafond: a flat-bottomed dip of the bone surface that deepens the
/// cartilage gap by `depth_m` over the inner half of an ellipse, tapering as `cos^2` to zero at
/// its rim (all lengths m, in the tibial frame).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Depression {
    /// Arc position of the centre from the plafond apex, m (anterior positive).
    pub centre_arc_m: f64,
    /// Medial position of the centre, m.
    pub centre_y_m: f64,
    /// Half-length along the arc, m.
    pub half_length_m: f64,
    /// Half-width along the axis, m.
    pub half_width_m: f64,
    /// Extra gap at the centre, m.
    pub depth_m: f64,
}

impl Depression {
    /// Extra gap at `(s, y)`, m.
    #[must_use]
    pub fn extra_gap_m(&self, s_m: f64, y_m: f64) -> f64 {
        let a = (s_m - self.centre_arc_m) / self.half_length_m;
        let b = (y_m - self.centre_y_m) / self.half_width_m;
        let r = (a * a + b * b).sqrt();
        if r >= 1.0 {
            0.0
        } else if r <= 0.5 {
            self.depth_m
        } else {
            self.depth_m * libm::cos(std::f64::consts::PI * (r - 0.5)).powi(2)
        }
    }
}

/// Shape and resolution of the parametric ankle (lengths m, angles rad).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ParametricAnkle {
    /// Radius of the talar dome about the ankle axis, m.
    pub talar_radius_m: f64,
    /// Arc length of the talar articular surface, m (centred on +z).
    pub talar_arc_m: f64,
    /// Width of the talar articular surface along the axis, m.
    pub talar_width_m: f64,
    /// Cells along the arc (two triangles each).
    pub arc_cells: usize,
    /// Cells across the width.
    pub width_cells: usize,
    /// Smallest cartilage gap, at the plafond apex, m.
    pub min_gap_m: f64,
    /// Arc position of the plafond apex in the tibial frame, m (anterior positive).
    pub apex_arc_m: f64,
    /// Gap growth along the arc, 1/m (gap += c s^2).
    pub ap_curvature_per_m: f64,
    /// Gap growth across the width, 1/m (gap += c y^2).
    pub ml_curvature_per_m: f64,
    /// Gap slope across the width (gap += c y; positive: thinner laterally).
    pub lateral_slope: f64,
    /// Plafond depressions.
    pub depressions: Vec<Depression>,
    /// Edge length of the tibial grid, m.
    pub tibia_cell_m: f64,
    /// Ankle angles the plafond must cover, rad (it extends beyond the talus by these).
    pub angle_range_rad: (f64, f64),
}

impl Default for ParametricAnkle {
    fn default() -> Self {
        Self {
            talar_radius_m: 0.020,
            talar_arc_m: 0.038,
            talar_width_m: 0.030,
            // 76 x 50 cells of 0.5 x 0.6 mm: 7600 triangles of 0.15 mm2 (seed 002: 7617, 0.15 mm2).
            arc_cells: 76,
            width_cells: 50,
            min_gap_m: 0.0021,
            apex_arc_m: 0.002,
            ap_curvature_per_m: 12.0,
            ml_curvature_per_m: 3.0,
            lateral_slope: 0.004,
            depressions: vec![
                Depression {
                    centre_arc_m: -0.007,
                    centre_y_m: 0.0045,
                    half_length_m: 0.008,
                    half_width_m: 0.0032,
                    depth_m: 0.0028,
                },
                Depression {
                    centre_arc_m: -0.007,
                    centre_y_m: -0.0045,
                    half_length_m: 0.008,
                    half_width_m: 0.0032,
                    depth_m: 0.0028,
                },
            ],
            tibia_cell_m: 0.0008,
            angle_range_rad: (-25f64.to_radians(), 30f64.to_radians()),
        }
    }
}

/// Talar and tibial articular surfaces in the ankle frame, with the ankle axis and ligaments.
#[derive(Clone, Debug)]
pub struct AnkleGeometry {
    /// Talar articular surface, m; normals (counter-clockwise) point towards the tibia.
    pub talus: TriMesh,
    /// Tibial articular surface at ankle angle 0, m.
    pub tibia: TriMesh,
    /// A point on the ankle axis, m.
    pub axis_point_m: DVec3,
    /// Unit direction of the ankle axis; positive rotation about it is dorsiflexion.
    pub axis_direction: DVec3,
    /// Ligament bundles (seed 002: four, E = 255 MPa).
    pub ligaments: Vec<Ligament>,
}

impl AnkleGeometry {
    /// Real bones: the articular regions of a whole talus and tibia (OpenSim body frames,
    /// metres), placed by the ankle joint and refined; see [`crate::bones`].
    ///
    /// # Errors
    /// See [`crate::bones::from_meshes`].
    pub fn from_meshes(
        talus: &TriMesh,
        tibia: &TriMesh,
        import: &crate::bones::BoneImport,
    ) -> Result<(Self, crate::bones::BoneReport), AnkleError> {
        crate::bones::from_meshes(talus, tibia, import)
    }

    /// [`AnkleGeometry::from_meshes`] from file bytes (STL, OBJ, VTP, VTK; `name` picks the
    /// format and names errors), read in metres; the tibia may be a non-manifold soup.
    ///
    /// # Errors
    /// [`AnkleError::BadMesh`] naming the file that cannot be read, else as
    /// [`crate::bones::from_meshes`].
    pub fn from_mesh_bytes(
        talus: (&[u8], &str),
        tibia: (&[u8], &str),
        import: &crate::bones::BoneImport,
    ) -> Result<(Self, crate::bones::BoneReport), AnkleError> {
        let read = |(bytes, name): (&[u8], &str), which: &'static str, soup: bool| {
            let options = stancelab_meshio::ReadOptions {
                name: Some(name),
                units: stancelab_meshio::Units::Metres,
                drop_degenerate: false,
                allow_non_manifold: soup,
            };
            stancelab_meshio::read_mesh_with(bytes, &options)
                .map(|m| m.mesh)
                .map_err(|e| AnkleError::BadMesh {
                    which,
                    reason: e.to_string(),
                })
        };
        let talus = read(talus, "talus", false)?;
        let tibia = read(tibia, "tibia", true)?;
        Self::from_meshes(&talus, &tibia, import)
    }
}

impl ParametricAnkle {
    /// The cartilage gap at plafond arc length `s_m` and width `y_m`, m.
    #[must_use]
    pub fn gap_m(&self, s_m: f64, y_m: f64) -> f64 {
        self.min_gap_m
            + self.ap_curvature_per_m * (s_m - self.apex_arc_m).powi(2)
            + self.ml_curvature_per_m * y_m * y_m
            + self.lateral_slope * y_m
            + self
                .depressions
                .iter()
                .map(|d| d.extra_gap_m(s_m, y_m))
                .sum::<f64>()
    }

    /// Checks the shape parameters.
    ///
    /// # Errors
    /// [`AnkleError::InvalidParameter`] naming the first bad one.
    pub fn validate(&self) -> Result<(), AnkleError> {
        let positive = [
            ("talar radius (m)", self.talar_radius_m),
            ("talar arc (m)", self.talar_arc_m),
            ("talar width (m)", self.talar_width_m),
            ("minimum gap (m)", self.min_gap_m),
            ("tibia cell (m)", self.tibia_cell_m),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(AnkleError::InvalidParameter {
                    name,
                    value,
                    expected: "a positive length in metres",
                });
            }
        }
        if self.talar_arc_m >= std::f64::consts::PI * self.talar_radius_m {
            return Err(AnkleError::InvalidParameter {
                name: "talar arc (m)",
                value: self.talar_arc_m,
                expected: "less than half the dome circumference (pi r)",
            });
        }
        for (name, cells) in [
            ("arc cells", self.arc_cells),
            ("width cells", self.width_cells),
        ] {
            if !(1..=2000).contains(&cells) {
                return Err(AnkleError::InvalidParameter {
                    name,
                    value: cells as f64,
                    expected: "between 1 and 2000",
                });
            }
        }
        if self.tibia_cell_m < 1e-4 {
            return Err(AnkleError::InvalidParameter {
                name: "tibia cell (m)",
                value: self.tibia_cell_m,
                expected: "at least 1e-4 m (0.1 mm)",
            });
        }
        Ok(())
    }

    /// Builds the meshes (talus: `2 arc_cells width_cells` triangles) and the default ligaments.
    ///
    /// # Errors
    /// [`AnkleError::InvalidParameter`] from [`ParametricAnkle::validate`].
    pub fn build(&self) -> Result<AnkleGeometry, AnkleError> {
        self.validate()?;
        let r = self.talar_radius_m;
        let half_arc = 0.5 * self.talar_arc_m / r;
        let half_width = 0.5 * self.talar_width_m;
        let talus = cylinder_patch(
            r,
            (-half_arc, half_arc),
            (-half_width, half_width),
            (self.arc_cells, self.width_cells),
            |_, _| 0.0,
            true,
        );
        // The plafond spans the talus for every angle in range, plus a margin of 2 mm.
        let margin = 0.002;
        let (lo, hi) = self.angle_range_rad;
        let phi = (-half_arc - hi - margin / r, half_arc - lo + margin / r);
        let ys = (-half_width - margin, half_width + margin);
        let arc_cells = (((phi.1 - phi.0) * r) / self.tibia_cell_m).ceil() as usize;
        let width_cells = ((ys.1 - ys.0) / self.tibia_cell_m).ceil() as usize;
        let tibia = cylinder_patch(
            r,
            phi,
            ys,
            (arc_cells.max(1), width_cells.max(1)),
            |p, y| self.gap_m(p * r, y),
            false,
        );
        Ok(AnkleGeometry {
            talus,
            tibia,
            axis_point_m: DVec3::ZERO,
            axis_direction: DVec3::Y,
            ligaments: crate::ligaments::default_ligaments(),
        })
    }
}

/// A grid on the cylinder about +y: radius `r + offset(phi, y)`; `outward` orients the
/// triangles so their normals point away from the axis.
fn cylinder_patch(
    r: f64,
    phi: (f64, f64),
    ys: (f64, f64),
    cells: (usize, usize),
    offset: impl Fn(f64, f64) -> f64,
    outward: bool,
) -> TriMesh {
    let (na, nw) = cells;
    let mut positions = Vec::with_capacity((na + 1) * (nw + 1));
    for i in 0..=na {
        let p = phi.0 + (phi.1 - phi.0) * i as f64 / na as f64;
        for j in 0..=nw {
            let y = ys.0 + (ys.1 - ys.0) * j as f64 / nw as f64;
            let rr = r + offset(p, y);
            positions.push(DVec3::new(rr * libm::sin(p), y, rr * libm::cos(p)));
        }
    }
    let id = |i: usize, j: usize| (i * (nw + 1) + j) as u32;
    let mut triangles = Vec::with_capacity(2 * na * nw);
    for i in 0..na {
        for j in 0..nw {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            // (b - a) is +phi (towards +x at the top), (d - a) is +y: (+x) x (+y) = +z, outward.
            if outward {
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            } else {
                triangles.push([a, c, b]);
                triangles.push([a, d, c]);
            }
        }
    }
    TriMesh::new(positions, triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_talus_has_the_papers_resolution() {
        let g = ParametricAnkle::default()
            .build()
            .expect("default is valid");
        g.talus.validate().expect("talus valid");
        g.tibia.validate().expect("tibia valid");
        assert_eq!(g.talus.len(), 7600);
        let mean_mm2 = g.talus.total_area() / g.talus.len() as f64 * 1e6;
        // Chords of a 20 mm radius cylinder at 0.5 mm steps: area within 0.1 % of 0.15 mm2.
        assert!((mean_mm2 - 0.15).abs() < 1.5e-4, "{mean_mm2}");
        // Outward normals at the dome top point up.
        let top = (0..g.talus.len())
            .min_by(|&a, &b| {
                g.talus
                    .centroid(a)
                    .x
                    .abs()
                    .total_cmp(&g.talus.centroid(b).x.abs())
            })
            .expect("non-empty");
        assert!(g.talus.area_vector(top).normalize().z > 0.99);
    }
}
