//! Effects a model may add to a stance's inputs: the contact geometry placed off the foot's
//! markers, toes flexed beyond them, stiffness following the soft-tissue thickness. The
//! pipeline's effect catalogue and the synthetic truth both apply them through these functions.

use glam::{DQuat, DVec3};

use crate::geometry::SoleMesh;
use crate::solve::load_driven::LoadFrame;

impl LoadFrame {
    /// Moves the start pose's contact geometry relative to the foot: by `x_m` along the foot's
    /// long axis and `y_m` to its left (m, in the foot frame), then turned by `yaw_rad` about
    /// the foot's vertical (counter-clockwise from above). Seed 000_fd93c816cbd773c1.txt
    /// section 2.2 calibrates "the contact geometry position with respect to the foot".
    pub fn offset_contact_geometry(&mut self, x_m: f64, y_m: f64, yaw_rad: f64) {
        let q = self.start.orientation;
        self.start.position_m += q * DVec3::new(x_m, y_m, 0.0);
        self.start.orientation = (q * DQuat::from_rotation_z(yaw_rad)).normalize();
    }

    /// Adds `extra_rad` of MTP dorsiflexion (positive lifts the toes) to the frame's angle (0
    /// when the frame has none): seed 000 section 2.2's two-segment foot.
    pub fn raise_mtp(&mut self, extra_rad: f64) {
        self.mtp_angle_rad = Some(self.mtp_angle_rad.unwrap_or(0.0) + extra_rad);
    }
}

/// Per-element stiffness factors following the local soft-tissue thickness,
/// `(h_mean / h_i)^exponent` (seed 002_e0727bf93a70e9fa.txt eq. 2: `k = E (1-v) / ((1-2v)(1+v))
/// A / h`, so exponent 1 for a confined layer); 1 where the thickness is not positive.
/// Dimensionless, one per triangle of `sole`.
#[must_use]
pub fn thickness_factors(sole: &SoleMesh, exponent: f64) -> Vec<f64> {
    let h = &sole.tissue_thickness_m;
    let mean_h = h.iter().sum::<f64>() / h.len().max(1) as f64;
    h.iter()
        .map(|&h_i| {
            if h_i > 0.0 {
                libm::pow(mean_h / h_i, exponent)
            } else {
                1.0
            }
        })
        .collect()
}
