//! Rigid-body poses and velocities of the foot and toes segments.

use glam::{DMat3, DQuat, DVec3};
use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// Tolerance on `|q| - 1` for an orientation quaternion.
pub const UNIT_QUATERNION_TOLERANCE: f64 = 1e-3;

/// Pose and velocity of a rigid segment in the lab frame (z up, ground plane z = 0).
///
/// A point `p` of the segment frame is at `orientation * p + position_m` in the lab.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// Segment origin in the lab, m.
    pub position_m: DVec3,
    /// Segment-to-lab rotation (unit quaternion).
    pub orientation: DQuat,
    /// Velocity of the segment origin in the lab, m/s.
    pub linear_velocity_m_s: DVec3,
    /// Angular velocity in the lab frame, rad/s.
    pub angular_velocity_rad_s: DVec3,
}

impl Default for Pose {
    fn default() -> Self {
        Self::at_rest(DVec3::ZERO, DQuat::IDENTITY)
    }
}

impl Pose {
    /// A pose with zero velocity.
    #[must_use]
    pub fn at_rest(position_m: DVec3, orientation: DQuat) -> Self {
        Self {
            position_m,
            orientation,
            linear_velocity_m_s: DVec3::ZERO,
            angular_velocity_rad_s: DVec3::ZERO,
        }
    }

    /// Checks that every number is finite and the quaternion is unit within
    /// [`UNIT_QUATERNION_TOLERANCE`]; `frame` names the frame in the error.
    ///
    /// # Errors
    /// [`InputError::NonFinite`] or [`InputError::NonUnitQuaternion`].
    pub fn validate(&self, frame: usize) -> Result<(), InputError> {
        let fields: [(&'static str, DVec3); 3] = [
            ("position", self.position_m),
            ("linear velocity", self.linear_velocity_m_s),
            ("angular velocity", self.angular_velocity_rad_s),
        ];
        for (field, v) in fields {
            if let Some(&value) = v.to_array().iter().find(|x| !x.is_finite()) {
                return Err(InputError::NonFinite {
                    frame,
                    field,
                    value,
                });
            }
        }
        let q = self.orientation;
        if let Some(&value) = q.to_array().iter().find(|x| !x.is_finite()) {
            return Err(InputError::NonFinite {
                frame,
                field: "orientation",
                value,
            });
        }
        let norm = q.length();
        if (norm - 1.0).abs() > UNIT_QUATERNION_TOLERANCE {
            return Err(InputError::NonUnitQuaternion { frame, norm });
        }
        Ok(())
    }

    /// The rotation matrix of the (renormalised) orientation.
    #[must_use]
    pub fn rotation(&self) -> DMat3 {
        DMat3::from_quat(self.orientation.normalize())
    }

    /// Lab position of a segment-frame point, m.
    #[must_use]
    pub fn transform_point(&self, p: DVec3) -> DVec3 {
        self.orientation.normalize() * p + self.position_m
    }

    /// Segment-frame position of a lab point, m: the inverse of [`Pose::transform_point`].
    #[must_use]
    pub fn local_point(&self, p: DVec3) -> DVec3 {
        self.orientation.normalize().inverse() * (p - self.position_m)
    }

    /// Lab velocity of the material point now at lab position `p`, m/s.
    #[must_use]
    pub fn point_velocity(&self, p: DVec3) -> DVec3 {
        self.linear_velocity_m_s + self.angular_velocity_rad_s.cross(p - self.position_m)
    }
}

/// A hinge joining the toes to the foot (the MTP joint), in the foot frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hinge {
    /// A point on the axis, m.
    pub point_m: DVec3,
    /// Unit axis; positive rotation dorsiflexes the toes.
    pub axis: DVec3,
}

impl Hinge {
    /// Pose of the toes frame (coincident with the foot frame at angle 0) for a foot pose, a
    /// hinge angle (rad) and its rate (rad/s).
    #[must_use]
    pub fn child_pose(&self, foot: &Pose, angle_rad: f64, rate_rad_s: f64) -> Pose {
        let q_rel = DQuat::from_axis_angle(self.axis, angle_rad);
        let t_rel = self.point_m - q_rel * self.point_m;
        let q_foot = foot.orientation.normalize();
        let origin = foot.position_m + q_foot * t_rel;
        let hinge_lab = foot.position_m + q_foot * self.point_m;
        let omega_rel = q_foot * (self.axis * rate_rad_s);
        Pose {
            position_m: origin,
            orientation: q_foot * q_rel,
            linear_velocity_m_s: foot.point_velocity(origin) + omega_rel.cross(origin - hinge_lab),
            angular_velocity_rad_s: foot.angular_velocity_rad_s + omega_rel,
        }
    }
}

/// Fills the velocities of a pose sequence by finite differences of positions and
/// orientations (central inside, one-sided at the ends), for pose files without velocity
/// columns. `t_s` must be strictly increasing.
pub fn differentiate_poses(t_s: &[f64], poses: &mut [Pose]) {
    let n = poses.len().min(t_s.len());
    if n < 2 {
        for p in poses.iter_mut() {
            p.linear_velocity_m_s = DVec3::ZERO;
            p.angular_velocity_rad_s = DVec3::ZERO;
        }
        return;
    }
    let snapshot: Vec<(DVec3, DQuat)> = poses
        .iter()
        .map(|p| (p.position_m, p.orientation.normalize()))
        .collect();
    for (i, pose) in poses.iter_mut().enumerate().take(n) {
        let (a, b) = if i == 0 {
            (0, 1)
        } else if i == n - 1 {
            (n - 2, n - 1)
        } else {
            (i - 1, i + 1)
        };
        let dt = t_s[b] - t_s[a];
        let (pa, qa) = snapshot[a];
        let (pb, qb) = snapshot[b];
        // Lab-frame angular velocity from qb = dq * qa.
        let mut dq = qb * qa.conjugate();
        if dq.w < 0.0 {
            dq = -dq;
        }
        let (axis, angle) = dq.to_axis_angle();
        pose.linear_velocity_m_s = (pb - pa) / dt;
        pose.angular_velocity_rad_s = axis * (angle / dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hinge_child_velocity_matches_finite_difference() {
        let hinge = Hinge {
            point_m: DVec3::new(0.19, 0.0, 0.03),
            axis: DVec3::new(0.2, 1.0, 0.0).normalize(),
        };
        let foot = Pose {
            position_m: DVec3::new(0.1, 0.2, 0.05),
            orientation: DQuat::from_rotation_y(0.3) * DQuat::from_rotation_z(0.2),
            linear_velocity_m_s: DVec3::new(1.0, -0.2, 0.3),
            angular_velocity_rad_s: DVec3::new(0.5, -2.0, 0.7),
        };
        let (angle, rate, h) = (0.4, 3.0, 1e-6);
        let advance = |s: f64| {
            let dq = DQuat::from_scaled_axis(foot.angular_velocity_rad_s * s);
            let f = Pose {
                position_m: foot.position_m + foot.linear_velocity_m_s * s,
                orientation: dq * foot.orientation,
                ..foot
            };
            hinge.child_pose(&f, angle + rate * s, rate)
        };
        let now = hinge.child_pose(&foot, angle, rate);
        let p_toe = DVec3::new(0.25, 0.01, 0.0);
        let lab = |pose: &Pose| pose.transform_point(p_toe);
        let fd = (lab(&advance(h)) - lab(&advance(-h))) / (2.0 * h);
        let v = now.point_velocity(lab(&now));
        assert!((fd - v).length() < 1e-6, "{fd} vs {v}");
    }

    /// `local_point` undoes `transform_point` to 1e-15 m (a turned and shifted pose).
    #[test]
    fn local_point_inverts_transform_point() {
        let pose = Pose::at_rest(
            DVec3::new(0.1, -0.2, 0.05),
            DQuat::from_rotation_y(0.3) * DQuat::from_rotation_z(-1.1),
        );
        let p = DVec3::new(0.25, 0.01, -0.02);
        let back = pose.local_point(pose.transform_point(p));
        assert!((back - p).length() < 1e-15, "{back} vs {p}");
    }

    #[test]
    fn differentiated_velocities_recover_a_constant_twist() {
        let omega = DVec3::new(0.0, 1.5, 0.0);
        let v = DVec3::new(1.2, 0.0, -0.1);
        let t: Vec<f64> = (0..5).map(|i| i as f64 * 0.01).collect();
        let mut poses: Vec<Pose> = t
            .iter()
            .map(|&s| Pose::at_rest(v * s, DQuat::from_scaled_axis(omega * s)))
            .collect();
        differentiate_poses(&t, &mut poses);
        for p in &poses {
            assert!((p.linear_velocity_m_s - v).length() < 1e-12);
            assert!((p.angular_velocity_rad_s - omega).length() < 1e-9);
        }
    }

    #[test]
    fn validate_catches_nan_and_non_unit_quaternions() {
        let mut p = Pose::default();
        p.position_m.y = f64::NAN;
        assert!(matches!(
            p.validate(3),
            Err(InputError::NonFinite { frame: 3, .. })
        ));
        let q = Pose::at_rest(DVec3::ZERO, DQuat::from_xyzw(0.0, 0.0, 0.0, 2.0));
        assert!(matches!(
            q.validate(0),
            Err(InputError::NonUnitQuaternion { .. })
        ));
    }
}
