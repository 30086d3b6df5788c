//! A synthetic walking stance: measured-like loads and start kinematics of a heel-toe roll-over.
//!
//! Used as the default stance of the viewer and the benchmarks, and as the truth of synthetic
//! trials. The vertical force has the double hump of walking (about 1.1 body weight at loading
//! response and push-off, 0.8 at mid-stance), the centre of pressure rolls from the heel to the
//! hallux, the foot rotates about the heel (heel rocker), lies flat, then rotates about the
//! metatarsal heads (forefoot rocker) while the MTP joint dorsiflexes. Seed 000 (section 2.4)
//! names the instants: IC at 1 % of stance, LR at the first force peak, MS, PO at the forefoot
//! peak.

use glam::{DQuat, DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::geometry::{Side, SoleMesh};
use crate::pose::{Hinge, Pose};
use crate::solve::LoadFrame;

/// Standard gravity, m/s2.
pub const GRAVITY_M_S2: f64 = 9.81;

/// Parameters of the synthetic stance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkingStance {
    /// Body mass, kg.
    pub body_mass_kg: f64,
    /// Stance duration, s (walking at self-selected speed: about 0.6-0.7 s).
    pub duration_s: f64,
    /// Number of frames, first at t = 0 and last at the end of stance.
    pub frames: usize,
    /// Foot-ground angle at initial contact, rad (toes up, positive). Load-driven solvers
    /// take it as the first guess only: the tilt they solve follows the centre of pressure,
    /// so a steeper strike shows in the maps through [`RollOver::heel_contact_fraction`].
    pub heel_strike_angle_rad: f64,
    /// Foot-ground angle at toe-off, rad (heel up, negative).
    pub toe_off_angle_rad: f64,
    /// Largest MTP dorsiflexion, rad.
    pub max_mtp_angle_rad: f64,
    /// Timing and path of the roll-over (centre of pressure and foot-flat phase).
    #[serde(default)]
    pub roll_over: RollOver,
}

/// The heel-toe roll-over: when the foot is flat and where the centre of pressure runs.
///
/// Stance fractions are of the stance duration; positions are fractions of foot length
/// (anterior, from the heel) and width (positive medial) in the flat-foot frame. The defaults
/// are the synthetic stance's original path: heel contact 6 % of the length, foot flat at 16 %
/// of stance, heel off at 50 %, 72 % of the length reached at 64 % of stance, toe-off at 90 %
/// of the length and 20 % of the width medial, mid-stance 12 % of the width lateral (typical
/// barefoot CoP paths rise from the lateral heel to the hallux; Chiu et al. 2013 give similar
/// shapes, values chosen here).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RollOver {
    /// CoP at initial contact, fraction of foot length: smaller for a steeper heel strike
    /// (the contact lies further back on the rounded heel).
    pub heel_contact_fraction: f64,
    /// Stance fraction at which the foot is flat (end of the heel rocker).
    pub foot_flat_fraction: f64,
    /// Stance fraction at which the heel rises (start of the forefoot rocker).
    pub heel_off_fraction: f64,
    /// CoP 14 % of stance after heel off, fraction of foot length (over the metatarsal heads).
    pub forefoot_fraction: f64,
    /// CoP at toe-off, fraction of foot length (under the hallux near 0.9).
    pub toe_off_fraction: f64,
    /// CoP at mid-stance, fraction of foot width (negative: lateral).
    pub midstance_medial_fraction: f64,
    /// CoP at toe-off, fraction of foot width (positive: medial, towards the hallux).
    pub toe_off_medial_fraction: f64,
}

impl Default for RollOver {
    fn default() -> Self {
        Self {
            heel_contact_fraction: 0.06,
            foot_flat_fraction: 0.16,
            heel_off_fraction: 0.5,
            forefoot_fraction: 0.72,
            toe_off_fraction: 0.9,
            midstance_medial_fraction: -0.12,
            toe_off_medial_fraction: 0.2,
        }
    }
}

impl RollOver {
    /// The first parameter out of range, with its value and the range it must lie in.
    ///
    /// The knots of the paths must stay in order: `0.05 <= foot_flat`, `foot_flat + 0.1 <=
    /// heel_off <= 0.75`; CoP fractions `0 <= heel_contact < 0.2`, `0.5 < forefoot <
    /// toe_off <= 1`, mid-stance width fraction within +-0.4, toe-off within +-0.45.
    #[must_use]
    pub fn problem(&self) -> Option<(&'static str, f64, &'static str)> {
        let checks: [(&'static str, f64, bool, &'static str); 7] = [
            (
                "walking.roll_over.heel_contact_fraction",
                self.heel_contact_fraction,
                (0.0..0.2).contains(&self.heel_contact_fraction),
                "a fraction of foot length in [0, 0.2)",
            ),
            (
                "walking.roll_over.foot_flat_fraction",
                self.foot_flat_fraction,
                (0.05..=0.4).contains(&self.foot_flat_fraction),
                "a stance fraction in [0.05, 0.4]",
            ),
            (
                "walking.roll_over.heel_off_fraction",
                self.heel_off_fraction,
                self.heel_off_fraction >= self.foot_flat_fraction + 0.1
                    && self.heel_off_fraction <= 0.75,
                "a stance fraction at least 0.1 after foot flat and at most 0.75",
            ),
            (
                "walking.roll_over.forefoot_fraction",
                self.forefoot_fraction,
                self.forefoot_fraction > 0.52 && self.forefoot_fraction < self.toe_off_fraction,
                "a fraction of foot length above 0.52 and below toe_off_fraction",
            ),
            (
                "walking.roll_over.toe_off_fraction",
                self.toe_off_fraction,
                self.toe_off_fraction <= 1.0,
                "a fraction of foot length at most 1",
            ),
            (
                "walking.roll_over.midstance_medial_fraction",
                self.midstance_medial_fraction,
                self.midstance_medial_fraction.abs() <= 0.4,
                "a fraction of foot width within +-0.4",
            ),
            (
                "walking.roll_over.toe_off_medial_fraction",
                self.toe_off_medial_fraction,
                self.toe_off_medial_fraction.abs() <= 0.45,
                "a fraction of foot width within +-0.45",
            ),
        ];
        checks
            .into_iter()
            .find(|(_, value, ok, _)| !(value.is_finite() && *ok))
            .map(|(name, value, _, range)| (name, value, range))
    }
}

impl Default for WalkingStance {
    fn default() -> Self {
        Self {
            body_mass_kg: 72.0,
            duration_s: 0.65,
            frames: 150,
            heel_strike_angle_rad: 18f64.to_radians(),
            toe_off_angle_rad: -35f64.to_radians(),
            max_mtp_angle_rad: 45f64.to_radians(),
            roll_over: RollOver::default(),
        }
    }
}

/// Smooth step from 0 at `a` to 1 at `b` (cubic Hermite).
fn smoothstep(a: f64, b: f64, s: f64) -> f64 {
    let x = ((s - a) / (b - a)).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Piecewise-smooth interpolation through `(s, value)` knots with flat tangents at each knot.
fn knots(points: &[(f64, f64)], s: f64) -> f64 {
    let Some(&(s0, v0)) = points.first() else {
        return 0.0;
    };
    if s <= s0 {
        return v0;
    }
    for w in points.windows(2) {
        let ((a, va), (b, vb)) = (w[0], w[1]);
        if s <= b {
            return va + (vb - va) * smoothstep(a, b, s);
        }
    }
    points.last().map_or(0.0, |p| p.1)
}

impl WalkingStance {
    /// Vertical ground reaction force at stance fraction `s` in `[0, 1]`, N.
    #[must_use]
    pub fn vertical_force_n(&self, s: f64) -> f64 {
        let weight = self.body_mass_kg * GRAVITY_M_S2;
        let g = |c: f64, w: f64| libm::exp(-((s - c) / w).powi(2));
        let shape = 1.2 * g(0.24, 0.115) + 1.152 * g(0.76, 0.115) + 0.78 * g(0.5, 0.2);
        // Taper to zero at contact and toe-off.
        let taper = libm::pow(libm::sin(std::f64::consts::PI * s.clamp(0.0, 1.0)), 0.6);
        weight * shape * taper
    }

    /// Foot-ground angle at stance fraction `s`, rad (positive toes up).
    #[must_use]
    pub fn foot_angle_rad(&self, s: f64) -> f64 {
        let r = &self.roll_over;
        knots(
            &[
                (0.0, self.heel_strike_angle_rad),
                (r.foot_flat_fraction, 0.0),
                (r.heel_off_fraction, 0.0),
                (1.0, self.toe_off_angle_rad),
            ],
            s,
        )
    }

    /// MTP dorsiflexion at stance fraction `s`, rad: the toes stay flat while the heel rises.
    #[must_use]
    pub fn mtp_angle_rad(&self, s: f64) -> f64 {
        (-self.foot_angle_rad(s)).clamp(0.0, self.max_mtp_angle_rad)
    }

    /// Centre of pressure in the flat-foot frame at stance fraction `s`, as fractions of foot
    /// length (anterior) and width (towards medial), along the [`RollOver`] path: from heel
    /// contact 6 % of the length further forward at foot flat, 52 % of the length at heel off,
    /// the forefoot 14 % of stance later, then the toe; laterally to mid-stance (5 % of stance
    /// before heel off), back to 2 % medial 20 % of stance after heel off, then medially.
    #[must_use]
    pub fn cop_fraction(&self, s: f64) -> DVec2 {
        let r = &self.roll_over;
        let x = knots(
            &[
                (0.0, r.heel_contact_fraction),
                (r.foot_flat_fraction, r.heel_contact_fraction + 0.06),
                (r.heel_off_fraction, 0.52),
                (r.heel_off_fraction + 0.14, r.forefoot_fraction),
                (1.0, r.toe_off_fraction),
            ],
            s,
        );
        let y = knots(
            &[
                (0.0, -0.02),
                (r.foot_flat_fraction, -0.05),
                (r.heel_off_fraction - 0.05, r.midstance_medial_fraction),
                (r.heel_off_fraction + 0.2, 0.02),
                (1.0, r.toe_off_medial_fraction),
            ],
            s,
        );
        DVec2::new(x, y)
    }

    /// Measured-like load frames and start poses for a sole.
    ///
    /// The lab frame has the flat foot's heel at the origin and its long axis along +x. Start
    /// poses rotate the foot about the heel while the toes are up and about the MTP axis while
    /// the heel is up; their heights are first guesses that the load-driven solver replaces.
    #[must_use]
    pub fn load_frames(&self, sole: &SoleMesh) -> Vec<LoadFrame> {
        let n = self.frames.max(2);
        let length = sole.params.foot_length_m;
        let width = sole.params.foot_width_m;
        let medial = match sole.side {
            Side::Right => 1.0,
            Side::Left => -1.0,
        };
        let mtp_pivot = DVec3::new(sole.mtp_axis_point.x, 0.0, 0.0);
        (0..n)
            .map(|k| {
                let s = k as f64 / (n - 1) as f64;
                let angle = self.foot_angle_rad(s);
                // Positive foot angle lifts the toes: rotation about -y.
                let q = DQuat::from_rotation_y(-angle);
                let pivot = if angle >= 0.0 { DVec3::ZERO } else { mtp_pivot };
                let origin = pivot - q * pivot;
                let cop = self.cop_fraction(s);
                LoadFrame {
                    t_s: s * self.duration_s,
                    vertical_force_n: self.vertical_force_n(s),
                    cop_m: DVec2::new(cop.x * length, cop.y * width * medial),
                    start: Pose::at_rest(origin, q),
                    mtp_angle_rad: Some(self.mtp_angle_rad(s)),
                }
            })
            .collect()
    }
}

impl SoleMesh {
    /// The MTP hinge of this sole.
    #[must_use]
    pub fn hinge(&self) -> Hinge {
        Hinge {
            point_m: self.mtp_axis_point,
            axis: self.mtp_axis_direction,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertical_force_has_the_walking_double_hump() {
        let w = WalkingStance::default();
        let bw = w.body_mass_kg * GRAVITY_M_S2;
        let f: Vec<f64> = (0..=200)
            .map(|k| w.vertical_force_n(k as f64 / 200.0))
            .collect();
        assert_eq!(f[0], 0.0);
        assert!(f[200].abs() < 1e-9 * bw);
        let first = f[..100].iter().copied().fold(0.0, f64::max) / bw;
        let second = f[100..].iter().copied().fold(0.0, f64::max) / bw;
        let valley = f[90..110].iter().copied().fold(f64::INFINITY, f64::min) / bw;
        // Typical walking: peaks 1.0-1.25 BW, mid-stance valley 0.6-0.9 BW.
        assert!((1.0..1.25).contains(&first), "first peak {first}");
        assert!((1.0..1.25).contains(&second), "second peak {second}");
        assert!((0.6..0.9).contains(&valley), "valley {valley}");
    }

    #[test]
    fn default_roll_over_keeps_the_original_path() {
        // The path before the roll-over was parameterised, as its knots were written.
        let w = WalkingStance::default();
        for (s, x, y) in [
            (0.0, 0.06, -0.02),
            (0.16, 0.12, -0.05),
            (0.45, 0.12 + 0.40 * smoothstep(0.16, 0.5, 0.45), -0.12),
            (0.5, 0.52, -0.12 + 0.14 * smoothstep(0.45, 0.7, 0.5)),
            (0.64, 0.72, -0.12 + 0.14 * smoothstep(0.45, 0.7, 0.64)),
            (0.7, 0.72 + 0.18 * smoothstep(0.64, 1.0, 0.7), 0.02),
            (1.0, 0.9, 0.2),
        ] {
            let cop = w.cop_fraction(s);
            assert!(
                (cop.x - x).abs() < 1e-12 && (cop.y - y).abs() < 1e-12,
                "{s}: {cop}"
            );
        }
        assert_eq!(w.foot_angle_rad(0.3), 0.0);
        assert!(w.roll_over.problem().is_none());
    }

    #[test]
    fn roll_over_parameters_move_the_path() {
        let base = WalkingStance::default();
        let late = WalkingStance {
            roll_over: RollOver {
                heel_contact_fraction: 0.03,
                foot_flat_fraction: 0.22,
                heel_off_fraction: 0.6,
                toe_off_medial_fraction: 0.1,
                ..RollOver::default()
            },
            ..base
        };
        assert!((late.cop_fraction(0.0).x - 0.03).abs() < 1e-12);
        // Still toes up at 16 % (foot flat later), still flat at 55 % (heel off later).
        assert!(late.foot_angle_rad(0.16) > 0.01 && base.foot_angle_rad(0.16) == 0.0);
        assert!(late.foot_angle_rad(0.55) == 0.0 && base.foot_angle_rad(0.55) < -0.001);
        assert!((late.cop_fraction(1.0).y - 0.1).abs() < 1e-12);
        // The CoP path still runs forward monotonically.
        let xs: Vec<f64> = (0..=100)
            .map(|k| late.cop_fraction(k as f64 / 100.0).x)
            .collect();
        assert!(xs.windows(2).all(|w| w[1] >= w[0]));
    }

    #[test]
    fn roll_over_problems_are_named() {
        let bad = RollOver {
            heel_off_fraction: 0.2,
            ..RollOver::default()
        };
        assert_eq!(
            bad.problem().map(|p| p.0),
            Some("walking.roll_over.heel_off_fraction")
        );
        let bad = RollOver {
            toe_off_fraction: f64::NAN,
            ..RollOver::default()
        };
        assert_eq!(
            bad.problem().map(|p| p.0),
            Some("walking.roll_over.forefoot_fraction")
        );
    }
}
