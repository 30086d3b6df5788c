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

mod cut;

pub use cut::from_meshes;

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
pub(crate) fn body_xyz(a: [f64; 3]) -> DMat3 {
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
