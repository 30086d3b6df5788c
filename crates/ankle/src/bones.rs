//! Real bone surfaces: the talar dome and tibial plafond cut from whole-bone meshes (OpenSim
//! `.vtp` talus and tibia), placed by the OpenSim ankle joint, refined and moved into the ankle
//! frame of [`crate::geometry`] (seed 002, Methods: articular regions selected, 7617 triangles
//! of 0.15 mm2, ankle axis from a least-squares cylinder fitted to the talar surface).
//!
//! Steps ([`from_meshes`]):
//! 1. The talus is carried into the tibial body frame by the ankle joint at angle 0:
//!    `p_tibia = R_parent R_child' (p_talus - child_location) + parent_location` (OpenSim joint
//!    frames, body-fixed XYZ angles). The defaults are Rajagopal et al. 2016's `ankle_r`, the
//!    model whose `r_talus.vtp` (194 triangles) and `r_tibia.vtp` (390) ship in the shared data.
//! 2. Talar dome: talar triangles facing up (normal . body up above `dome_min_up`) in the upper
//!    part of the bone (centroid above `dome_min_height_fraction` of its height); at least 3 of
//!    them must meet the tibia along their normals within `dome_reach_m`, else the bones do not
//!    face each other. The ankle axis is the cylinder fitted to the dome or the joint's axis
//!    ([`AxisSource`]).
//! 3. Ankle frame: y the axis (sign towards `medial`), z the body's up made perpendicular to it,
//!    x = y x z (anterior), origin the fit's axis point nearest the dome's vertex centroid.
//! 4. Tibial plafond: tibial triangles (a soup will do: only rays are cast on it) whose centroid
//!    lies within `plafond_band_m` outside the fitted radius and within the dome's width plus
//!    `plafond_margin_m`, facing the axis (normal . inward radial above 0.3) and down (normal .
//!    -z above `dome_min_up`, which leaves out the malleolar facets).
//! 5. Remeshing: each dome triangle of area `A` is split into `n^2` congruent triangles,
//!    `n = round(sqrt(A / target_area))`: the mean area is near the target (0.15 mm2), the
//!    facets and their normals stay the bone's (subdivision adds no shape: the surface is as
//!    coarse as the file). Neighbouring triangles may meet at T-junctions; the springs are per
//!    triangle, so they need no shared edges.
//! 6. Gap: the spring length is the bone-to-bone distance, which eq. 2 takes as the local
//!    cartilage thickness `h` (both layers), as the paper does with its MRI bone surfaces
//!    (Limitations: the cartilage could not be segmented). With `min_gap_m` set, the talus is
//!    translated along the ankle frame's z (the direction of the stance contact force) until
//!    the shortest spring at ankle angle 0 has that length; `None` keeps the OpenSim placement.
//!    Default 1.75 mm, one typical undeformed layer (the paper's 3.5 mm threshold is "twice the
//!    thickness of a typical undeformed cartilage layer"): at the OpenSim placement the
//!    shortest spring to the plafond is 3.43 mm (the medial dome edge lies 1.4 mm inside the
//!    malleolar region, which step 4 leaves out), and most of the dome is 4-10 mm below the
//!    plafond: visualisation meshes, not a congruent joint. The talus moves up 1.79 mm.
//!
//! Measured on the shared OpenSim bones (default stance, 3.5 mm threshold; `cargo run
//! --release -p stancelab-ankle --example real_bones -- DIR 1.75 joint`): the dome is 44
//! triangles (1289 mm2) refined to 8585 of mean 0.150 mm2; the plafond 17 triangles. Mean
//! contact area 2.37 cm2 (EDEM) and 1.35 cm2 (DEM), below the 2.7-6.2 cm2 the paper cites; the
//! contact sits on the lateral and anterior dome margin (x 12-19 mm, y -16 to 2 mm). Peak
//! pressure 54 MPa (DEM, 77 % of stance) and 1.37 GPa (EDEM, 75 %), above 1.9-14 MPa: with so
//! little congruent area the EDEM talus rises 2.3 mm (seed 002: 0.57 mm) and slides 2.6 mm
//! laterally, past the 1.75 mm gap, so some springs reach h = 0.1 um and eq. 2's `A / h`
//! diverges. The meshes' 7 mm facets and incongruent placement, not the solver, set these
//! numbers; segmented articular surfaces (the paper's MRI) are needed for physiological values.
//!
//! Ligaments: the default bundles of [`crate::ligaments`], scaled by the talar radius about the
//! axis over the parametric 20 mm (the paper's MRI attachment points are not printed).

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};
use stancelab_core::geometry::TriMesh;

use crate::bvh::Bvh;
use crate::cylinder_fit::fit_cylinder;
use crate::error::AnkleError;
use crate::geometry::AnkleGeometry;
use crate::ligaments::default_ligaments;
use crate::remesh::{refine, submesh};

/// Most talar triangles refinement may make (a 7600-triangle bed is the paper's).
const MAX_REFINED: usize = 2_000_000;

/// An OpenSim joint's frames in its parent (tibia) and child (talus) bodies (m, rad, body-fixed
/// XYZ Euler angles as in `.osim` `location_in_parent`/`orientation_in_parent`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointFrames {
    /// Joint frame origin in the tibia body, m.
    pub parent_location_m: [f64; 3],
    /// Joint frame orientation in the tibia body, rad.
    pub parent_orientation_rad: [f64; 3],
    /// Joint frame origin in the talus body, m.
    pub child_location_m: [f64; 3],
    /// Joint frame orientation in the talus body, rad.
    pub child_orientation_rad: [f64; 3],
}

impl JointFrames {
    /// Rajagopal et al. 2016 (opensim-models `Rajagopal2015.osim`, PinJoint `ankle_r`).
    #[must_use]
    pub fn rajagopal_ankle_r() -> Self {
        let o = [
            0.175_895_229_127_64,
            -0.105_208_019_300_18,
            0.018_662_186_314_349_1,
        ];
        Self {
            parent_location_m: [-0.01, -0.4, 0.0],
            parent_orientation_rad: o,
            child_location_m: [0.0; 3],
            child_orientation_rad: o,
        }
    }

    /// Maps a talus-body point into the tibia body at joint angle 0.
    #[must_use]
    pub fn talus_to_tibia(&self, p: DVec3) -> DVec3 {
        let rp = body_xyz(self.parent_orientation_rad);
        let rc = body_xyz(self.child_orientation_rad);
        rp * (rc.transpose() * (p - DVec3::from(self.child_location_m)))
            + DVec3::from(self.parent_location_m)
    }
}

/// Body-fixed X-Y-Z rotation (OpenSim's convention).
fn body_xyz(a: [f64; 3]) -> DMat3 {
    DMat3::from_rotation_x(a[0]) * DMat3::from_rotation_y(a[1]) * DMat3::from_rotation_z(a[2])
}

/// The ankle axis of imported bones.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AxisSource {
    /// The least-squares cylinder fitted to the talar dome (seed 002, Methods).
    Cylinder,
    /// The OpenSim joint's rotation axis (z of its frame) through the joint origin; the radius
    /// is the dome vertices' mean distance from it. Default for the OpenSim bones: their
    /// 194-triangle dome fits a cylinder poorly (radius 27.6 mm, RMS residual 1.75 mm, axis
    /// 14 degrees off the joint's), and the model moves these bones about the joint axis.
    #[default]
    Joint,
}

/// How to cut, place and refine real bones (SI; defaults for the shared OpenSim right ankle).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct BoneImport {
    /// The ankle joint placing the talus in the tibia body.
    pub joint: JointFrames,
    /// Superior direction of the tibia body (OpenSim: +y).
    pub body_up: [f64; 3],
    /// Medial direction of the tibia body (right leg in OpenSim: -z).
    pub medial: [f64; 3],
    /// Dome triangles face up: normal . up above this.
    pub dome_min_up: f64,
    /// Dome triangles' centroids lie above this fraction of the talus's height.
    pub dome_min_height_fraction: f64,
    /// At least 3 dome triangles' normal rays must meet the tibia within this, m.
    pub dome_reach_m: f64,
    /// Plafond triangles lie within this outside the fitted talar radius, m.
    pub plafond_band_m: f64,
    /// Plafond triangles lie within the dome's width plus this on each side, m.
    pub plafond_margin_m: f64,
    /// Mean talar triangle area after refinement, m2 (seed 002: 0.15 mm2).
    pub target_triangle_area_m2: f64,
    /// Where the ankle axis comes from.
    pub axis: AxisSource,
    /// Shortest spring at ankle angle 0 after moving the talus along z, m; `None` keeps the
    /// joint's placement.
    pub min_gap_m: Option<f64>,
}

impl Default for BoneImport {
    fn default() -> Self {
        Self {
            joint: JointFrames::rajagopal_ankle_r(),
            body_up: [0.0, 1.0, 0.0],
            medial: [0.0, 0.0, -1.0],
            dome_min_up: 0.5,
            dome_min_height_fraction: 0.6,
            dome_reach_m: 0.012,
            plafond_band_m: 0.012,
            plafond_margin_m: 0.004,
            target_triangle_area_m2: 0.15e-6,
            axis: AxisSource::Joint,
            min_gap_m: Some(0.00175),
        }
    }
}

/// What [`from_meshes`] did, for reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoneReport {
    /// Talar dome triangles cut from the talus (before refinement).
    pub dome_triangles: usize,
    /// Dome area, m2.
    pub dome_area_m2: f64,
    /// Tibial plafond triangles kept.
    pub plafond_triangles: usize,
    /// Talar radius about the axis used, m (the fit's, or the dome's mean distance from the
    /// joint axis); it scales the ligament attachments.
    pub radius_m: f64,
    /// Radius of the cylinder fitted to the dome, m.
    pub fit_radius_m: f64,
    /// Cylinder fit RMS residual, m.
    pub rms_residual_m: f64,
    /// Angle between the fitted axis and the OpenSim joint axis, rad.
    pub axis_to_joint_axis_rad: f64,
    /// Shortest spring at ankle angle 0 with the joint's placement, m.
    pub placed_min_gap_m: f64,
    /// Talus translation along the ankle frame's z applied for `min_gap_m`, m.
    pub talus_shift_m: f64,
}

fn facing(which: &'static str, reason: String) -> AnkleError {
    AnkleError::NotFacing { which, reason }
}

fn check(import: &BoneImport) -> Result<(), AnkleError> {
    let lengths = [
        ("dome reach (m)", import.dome_reach_m),
        ("plafond band (m)", import.plafond_band_m),
        ("target triangle area (m2)", import.target_triangle_area_m2),
    ];
    for (name, value) in lengths {
        if !(value.is_finite() && value > 0.0) {
            return Err(AnkleError::InvalidParameter {
                name,
                value,
                expected: "a positive number (SI)",
            });
        }
    }
    if let Some(g) = import.min_gap_m {
        if !(g.is_finite() && g > 0.0 && g < 0.05) {
            return Err(AnkleError::InvalidParameter {
                name: "minimum gap (m)",
                value: g,
                expected: "a positive length below 0.05 m",
            });
        }
    }
    Ok(())
}

/// Signed spring lengths (m) from each talar triangle along its normal: the distance to the
/// tibia ahead, or minus the distance behind when the centre is already past the surface
/// (overlap); `None` when neither is met within `reach_m`.
fn signed_lengths(talus: &TriMesh, tibia: &Bvh, reach_m: f64) -> Vec<Option<f64>> {
    (0..talus.len())
        .map(|i| {
            let c = talus.centroid(i);
            let n = talus.area_vector(i).normalize_or_zero();
            let ahead = tibia.first_hit(c, n, reach_m).map(|h| h.distance_m);
            ahead.or_else(|| tibia.first_hit(c, -n, reach_m).map(|h| -h.distance_m))
        })
        .collect()
}

/// The articular surfaces of `talus` and `tibia` (whole bones in their OpenSim body frames,
/// metres) in the ankle frame, with the fitted axis and scaled default ligaments.
///
/// # Errors
/// [`AnkleError::InvalidParameter`] for bad settings, [`AnkleError::BadMesh`] for an invalid
/// talus or tibia (the tibia may be non-manifold), [`AnkleError::NotFacing`] when no talar dome
/// faces the tibia or no plafond faces the dome, and the cylinder fit's errors.
pub fn from_meshes(
    talus: &TriMesh,
    tibia: &TriMesh,
    import: &BoneImport,
) -> Result<(AnkleGeometry, BoneReport), AnkleError> {
    check(import)?;
    talus.validate().map_err(|e| AnkleError::BadMesh {
        which: "talus",
        reason: e.to_string(),
    })?;
    match tibia.validate() {
        Ok(()) | Err(stancelab_core::MeshError::NonManifoldEdge { .. }) => {}
        Err(e) => {
            return Err(AnkleError::BadMesh {
                which: "tibia",
                reason: e.to_string(),
            })
        }
    }
    let up = DVec3::from(import.body_up)
        .try_normalize()
        .ok_or_else(|| facing("talus", "the body up direction is zero".into()))?;
    let placed = TriMesh::new(
        talus
            .positions
            .iter()
            .map(|&p| import.joint.talus_to_tibia(p))
            .collect(),
        talus.triangles.clone(),
    );
    let whole_tibia = Bvh::build(tibia);
    let heights: Vec<f64> = placed.positions.iter().map(|p| p.dot(up)).collect();
    let low = heights.iter().copied().fold(f64::INFINITY, f64::min);
    let high = heights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let cut = low + import.dome_min_height_fraction * (high - low);
    let dome: Vec<usize> = (0..placed.len())
        .filter(|&i| {
            placed.area_vector(i).normalize_or_zero().dot(up) > import.dome_min_up
                && placed.centroid(i).dot(up) > cut
        })
        .collect();
    let reaching = dome
        .iter()
        .filter(|&&i| {
            let n = placed.area_vector(i).normalize_or_zero();
            whole_tibia
                .first_hit(placed.centroid(i), n, import.dome_reach_m)
                .is_some()
        })
        .count();
    if dome.len() < 3 || reaching < 3 {
        return Err(facing(
            "talus",
            format!(
                "{reaching} of {} upward talar dome triangles meet the tibia within {:.1} mm \
                 along their normals (at least 3 needed): the bones do not face each other; \
                 check the joint placement (talus and tibia in their own OpenSim body frames, \
                 metres)",
                dome.len(),
                import.dome_reach_m * 1e3
            ),
        ));
    }
    let dome_mesh = submesh(&placed, &dome);
    let medial = DVec3::from(import.medial);
    let fit = fit_cylinder(&dome_mesh, medial)?;
    let joint_axis = body_xyz(import.joint.parent_orientation_rad) * DVec3::Z;
    let joint_axis = if joint_axis.dot(medial) < 0.0 {
        -joint_axis
    } else {
        joint_axis
    };
    let (y, origin, r) = match import.axis {
        AxisSource::Cylinder => (fit.axis_direction, fit.axis_point_m, fit.radius_m),
        AxisSource::Joint => {
            let o = DVec3::from(import.joint.parent_location_m);
            let pts = &dome_mesh.positions;
            let centroid = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
            let o = o + joint_axis * (centroid - o).dot(joint_axis);
            let r = pts
                .iter()
                .map(|&p| {
                    let w = p - o;
                    (w - joint_axis * w.dot(joint_axis)).length()
                })
                .sum::<f64>()
                / pts.len() as f64;
            (joint_axis, o, r)
        }
    };
    let z = (up - y * up.dot(y))
        .try_normalize()
        .ok_or_else(|| facing("talus", "the fitted ankle axis is vertical".into()))?;
    let x = y.cross(z);
    let to_ankle = DMat3::from_cols(x, y, z).transpose();
    let frame = |p: DVec3| to_ankle * (p - origin);
    let moved = |m: &TriMesh| {
        TriMesh::new(
            m.positions.iter().map(|&p| frame(p)).collect(),
            m.triangles.clone(),
        )
    };
    let dome_ankle = moved(&dome_mesh);
    let tibia_ankle = moved(tibia);
    let (lo, hi) = dome_ankle
        .bounds()
        .ok_or_else(|| facing("talus", "empty dome".into()))?;
    let plafond: Vec<usize> = (0..tibia_ankle.len())
        .filter(|&i| {
            let c = tibia_ankle.centroid(i);
            let radial = DVec3::new(c.x, 0.0, c.z);
            let dist = radial.length();
            let n = tibia_ankle.area_vector(i).normalize_or_zero();
            dist > r - 0.003
                && dist < r + import.plafond_band_m
                && c.z > 0.0
                && c.y > lo.y - import.plafond_margin_m
                && c.y < hi.y + import.plafond_margin_m
                && n.dot(-radial / dist) > 0.3
                && -n.z > import.dome_min_up
        })
        .collect();
    if plafond.is_empty() {
        return Err(facing(
            "tibia",
            format!(
                "no tibial triangle within {:.1} mm outside the fitted talar radius {:.1} mm \
                 faces the ankle axis: the tibia does not cover the talar dome",
                import.plafond_band_m * 1e3,
                r * 1e3
            ),
        ));
    }
    let plafond_mesh = submesh(&tibia_ankle, &plafond);
    let pieces: f64 = (0..dome_ankle.len())
        .map(|i| {
            let n = (dome_ankle.triangle_area(i) / import.target_triangle_area_m2)
                .sqrt()
                .round()
                .clamp(1.0, 200.0);
            n * n
        })
        .sum();
    if pieces > MAX_REFINED as f64 {
        return Err(AnkleError::InvalidParameter {
            name: "target triangle area (m2)",
            value: import.target_triangle_area_m2,
            expected: "large enough to refine the dome into at most 2 million triangles",
        });
    }
    let mut talus_fine = refine(&dome_ankle, import.target_triangle_area_m2);
    let plafond_bvh = Bvh::build(&plafond_mesh);
    let shortest = |m: &TriMesh| {
        signed_lengths(m, &plafond_bvh, 0.02)
            .into_iter()
            .flatten()
            .fold(f64::INFINITY, f64::min)
    };
    let placed_min = shortest(&talus_fine);
    if !placed_min.is_finite() {
        return Err(facing(
            "talus",
            "no refined talar spring meets the tibial plafond within 20 mm".into(),
        ));
    }
    let mut shift = 0.0;
    if let Some(gap) = import.min_gap_m {
        // Springs are not vertical: a few fixed-point passes (each within 1e-9 m after 3).
        let mut current = placed_min;
        for _ in 0..8 {
            let step = current - gap;
            if step.abs() < 1e-9 {
                break;
            }
            shift += step;
            for p in &mut talus_fine.positions {
                p.z += step;
            }
            current = shortest(&talus_fine);
            if !current.is_finite() {
                return Err(facing(
                    "talus",
                    "the gap adjustment moved the talus out of reach".into(),
                ));
            }
        }
    }
    let scale = r / 0.020;
    let mut ligaments = default_ligaments();
    for l in &mut ligaments {
        l.leg_attachment_m *= scale;
        l.talar_attachment_m = l.talar_attachment_m * scale + DVec3::Z * shift;
    }
    let report = BoneReport {
        dome_triangles: dome.len(),
        dome_area_m2: dome_mesh.total_area(),
        plafond_triangles: plafond.len(),
        radius_m: r,
        fit_radius_m: fit.radius_m,
        rms_residual_m: fit.rms_residual_m,
        axis_to_joint_axis_rad: fit.axis_direction.dot(joint_axis).abs().min(1.0).acos(),
        placed_min_gap_m: placed_min,
        talus_shift_m: shift,
    };
    Ok((
        AnkleGeometry {
            talus: talus_fine,
            tibia: plafond_mesh,
            axis_point_m: DVec3::ZERO,
            axis_direction: DVec3::Y,
            ligaments,
        },
        report,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rajagopal_joint_only_translates_the_talus_at_angle_zero() {
        // Parent and child frames share one orientation: talus body = tibia body shifted by the
        // parent location (-0.01, -0.4, 0) m.
        let p = DVec3::new(0.01, 0.02, -0.03);
        let q = JointFrames::rajagopal_ankle_r().talus_to_tibia(p);
        assert!((q - (p + DVec3::new(-0.01, -0.4, 0.0))).length() < 1e-15);
    }
}
