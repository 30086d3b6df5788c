//! Tangential (friction) force per element.

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// Friction law of each element, applied against the element's slip velocity on the ground.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
pub enum Friction {
    /// No tangential force.
    None,
    /// Simbody's Stribeck/Hollars law (Sherman et al. 2011; seed 000 section 2.2):
    /// `f = fn [min(vs/vt, 1) (ud + 2 (us - ud) / (1 + (vs/vt)^2)) + uv vs]`.
    Stribeck {
        /// Static coefficient `us`.
        static_coefficient: f64,
        /// Dynamic coefficient `ud`.
        dynamic_coefficient: f64,
        /// Viscous coefficient `uv`, s/m.
        viscous_s_per_m: f64,
        /// Transition velocity `vt`, m/s.
        transition_velocity_m_s: f64,
    },
    /// Seed 004_0e85f2c9b50cf357.txt eq. 5: viscous `area(i) c6 v` capped at the Coulomb limit
    /// `c7 F_contact`.
    Neptune {
        /// Viscous coefficient `c6` per relative area, N s/m (Table II: 3000).
        c6_n_s_per_m: f64,
        /// Coulomb coefficient `c7` (Table II: 0.7).
        c7: f64,
    },
}

impl Friction {
    /// A Stribeck law from its static, dynamic and viscous (s/m) coefficients and transition
    /// velocity (m/s).
    #[must_use]
    pub fn stribeck(us: f64, ud: f64, uv: f64, vt: f64) -> Self {
        Self::Stribeck {
            static_coefficient: us,
            dynamic_coefficient: ud,
            viscous_s_per_m: uv,
            transition_velocity_m_s: vt,
        }
    }

    /// Seed 004 Table II values (c6 = 3000, c7 = 0.7).
    #[must_use]
    pub fn neptune_table_ii() -> Self {
        Self::Neptune {
            c6_n_s_per_m: 3000.0,
            c7: 0.7,
        }
    }

    /// Checks the coefficients.
    ///
    /// # Errors
    /// [`InputError::Parameter`] for negative or non-finite coefficients, a zero transition
    /// velocity, or `us < ud`.
    pub fn validate(&self) -> Result<(), InputError> {
        let bad = |name, value, expected| {
            Err(InputError::Parameter {
                name,
                value,
                expected,
            })
        };
        match *self {
            Self::None => Ok(()),
            Self::Stribeck {
                static_coefficient: us,
                dynamic_coefficient: ud,
                viscous_s_per_m: uv,
                transition_velocity_m_s: vt,
            } => {
                if !(ud.is_finite() && ud >= 0.0) {
                    return bad("dynamic friction", ud, "a finite coefficient >= 0");
                }
                if !(us.is_finite() && us >= ud) {
                    return bad(
                        "static friction",
                        us,
                        "finite and >= the dynamic coefficient",
                    );
                }
                if !(uv.is_finite() && uv >= 0.0) {
                    return bad("viscous friction", uv, "a finite coefficient >= 0, s/m");
                }
                if !(vt.is_finite() && vt > 0.0) {
                    return bad("transition velocity", vt, "a finite velocity > 0, m/s");
                }
                Ok(())
            }
            Self::Neptune { c6_n_s_per_m, c7 } => {
                if !(c6_n_s_per_m.is_finite() && c6_n_s_per_m > 0.0) {
                    return bad("c6", c6_n_s_per_m, "c6 > 0, N s/m (Table II: 3000)");
                }
                if !(c7.is_finite() && c7 >= 0.0) {
                    return bad("c7", c7, "c7 >= 0 (Table II: 0.7)");
                }
                Ok(())
            }
        }
    }

    /// Tangential force (N, in the ground plane) on an element carrying normal force
    /// `normal_n` while its contact point slips at `slip_m_s`; `area_factor` is seed 004's
    /// `area(i)` (used by [`Friction::Neptune`] only). Always opposes the slip.
    #[inline]
    #[must_use]
    pub fn force(&self, normal_n: f64, slip_m_s: DVec2, area_factor: f64) -> DVec2 {
        if normal_n <= 0.0 {
            return DVec2::ZERO;
        }
        match *self {
            Self::None => DVec2::ZERO,
            Self::Stribeck {
                static_coefficient: us,
                dynamic_coefficient: ud,
                viscous_s_per_m: uv,
                transition_velocity_m_s: vt,
            } => {
                let vs = slip_m_s.length();
                if vs == 0.0 {
                    return DVec2::ZERO;
                }
                let r = vs / vt;
                let mu = r.min(1.0) * (ud + 2.0 * (us - ud) / (1.0 + r * r)) + uv * vs;
                -normal_n * mu * (slip_m_s / vs)
            }
            Self::Neptune { c6_n_s_per_m, c7 } => {
                let viscous = -area_factor * c6_n_s_per_m * slip_m_s;
                let limit = c7 * normal_n;
                let magnitude = viscous.length();
                if magnitude <= limit {
                    viscous
                } else {
                    viscous * (limit / magnitude)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stribeck_peaks_at_the_transition_velocity_and_tends_to_dynamic() {
        let f = Friction::stribeck(0.9, 0.6, 0.0, 0.1);
        let at = |v: f64| f.force(100.0, DVec2::new(v, 0.0), 1.0).x.abs() / 100.0;
        // At vs = vt: ud + 2 (us - ud) / 2 = us.
        assert!((at(0.1) - 0.9).abs() < 1e-12);
        // Far beyond: ud + 2 (us - ud) / (1 + r^2) -> ud.
        assert!((at(100.0) - 0.6).abs() < 1e-5);
        // Below: proportional to vs / vt times the bracket.
        let r: f64 = 0.5;
        assert!((at(0.05) - r * (0.6 + 0.6 / (1.0 + r * r))).abs() < 1e-12);
    }

    #[test]
    fn friction_opposes_slip_and_neptune_caps_at_coulomb() {
        let slip = DVec2::new(0.3, -0.4);
        for law in [
            Friction::stribeck(0.9, 0.6, 0.1, 0.05),
            Friction::neptune_table_ii(),
        ] {
            let f = law.force(50.0, slip, 0.05);
            assert!(f.dot(slip) < 0.0);
            assert!(f.perp_dot(slip).abs() < 1e-12);
        }
        let f = Friction::neptune_table_ii().force(50.0, slip, 1.0);
        assert!((f.length() - 0.7 * 50.0).abs() < 1e-12);
        let slow = Friction::neptune_table_ii().force(50.0, DVec2::new(1e-4, 0.0), 1.0);
        assert!((slow.x + 3000.0 * 1e-4).abs() < 1e-12);
    }
}
