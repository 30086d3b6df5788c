//! The four ankle ligaments as bundles of linear springs (seed 002, Methods: anterior and
//! posterior tibiotalar, anterior and posterior talofibular, E = 255 MPa).
//!
//! Each bundle is `fibres` parallel fibres between a leg point (tibia or fibula, moving with
//! the tibia) and a talar point. Fibre stiffness is `E A / L` (A the fibre cross-section, L
//! its length at the current ankle angle). The ligaments are linear about the configuration
//! of each time point (rest length = length with the talus at its original position; talus
//! translations are under 1 mm against lengths of 12 to 25 mm, so the direction is frozen).
//! The paper does not print its MRI attachment points; the defaults below are placed on a
//! typical right ankle in the ankle frame of [`crate::geometry`] (x anterior, y medial, z
//! superior, origin on the axis at the top of the talar dome's axis), after the anatomical
//! descriptions it cites (Siegler et al. 1988).

use glam::{DMat3, DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// One ligament bundle; positions in the ankle frame (m) at ankle angle 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ligament {
    /// Anatomical name.
    pub name: String,
    /// Attachment on the tibia or fibula (moves with the tibia), m.
    pub leg_attachment_m: DVec3,
    /// Attachment on the talus, m.
    pub talar_attachment_m: DVec3,
    /// Cross-sectional area of the whole bundle, m2.
    pub cross_section_m2: f64,
}

/// The four default ligaments of a right ankle (ankle frame, m).
#[must_use]
pub fn default_ligaments() -> Vec<Ligament> {
    let mm = |x: f64, y: f64, z: f64| DVec3::new(x, y, z) * 1e-3;
    vec![
        Ligament {
            name: "anterior tibiotalar".into(),
            leg_attachment_m: mm(8.0, 19.0, -2.0),
            talar_attachment_m: mm(15.0, 15.0, -14.0),
            cross_section_m2: 20.0e-6,
        },
        Ligament {
            name: "posterior tibiotalar".into(),
            leg_attachment_m: mm(-6.0, 19.0, -4.0),
            talar_attachment_m: mm(-14.0, 14.0, -17.0),
            cross_section_m2: 28.0e-6,
        },
        Ligament {
            name: "anterior talofibular".into(),
            leg_attachment_m: mm(4.0, -21.0, -16.0),
            talar_attachment_m: mm(19.0, -12.0, -12.0),
            cross_section_m2: 40.0e-6,
        },
        Ligament {
            name: "posterior talofibular".into(),
            leg_attachment_m: mm(-6.0, -21.0, -16.0),
            talar_attachment_m: mm(-21.0, -10.0, -14.0),
            cross_section_m2: 50.0e-6,
        },
    ]
}

/// The ligaments' translational stiffness matrix at ankle angle `angle_rad`, N/m: the force on
/// the talus is `-K u` for a talus translation `u` from the point's reference position.
#[must_use]
pub fn stiffness_matrix(
    ligaments: &[Ligament],
    modulus_pa: f64,
    axis_point_m: DVec3,
    axis_direction: DVec3,
    angle_rad: f64,
) -> DMat3 {
    let rotation = DQuat::from_axis_angle(axis_direction, angle_rad);
    let mut k = DMat3::ZERO;
    for lig in ligaments {
        let leg = rotation * (lig.leg_attachment_m - axis_point_m) + axis_point_m;
        let span = leg - lig.talar_attachment_m;
        let length = span.length();
        if length <= 1e-9 {
            continue;
        }
        let d = span / length;
        let stiffness = modulus_pa * lig.cross_section_m2 / length;
        k += DMat3::from_cols(d * d.x, d * d.y, d * d.z) * stiffness;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_vertical_ligament_resists_only_along_itself() {
        let lig = vec![Ligament {
            name: "test".into(),
            leg_attachment_m: DVec3::new(0.0, 0.0, 0.02),
            talar_attachment_m: DVec3::ZERO,
            cross_section_m2: 1e-5,
        }];
        let k = stiffness_matrix(&lig, 255e6, DVec3::ZERO, DVec3::Y, 0.0);
        // E A / L = 255e6 * 1e-5 / 0.02 = 127500 N/m along z, nothing across.
        assert!((k.z_axis.z - 127_500.0).abs() < 1e-6);
        assert!(k.x_axis.x.abs() < 1e-9 && k.y_axis.y.abs() < 1e-9);
    }
}
