//! Nonlinear viscoelastic power law of Neptune, Wright and van den Bogert:
//! seed 004_0e85f2c9b50cf357.txt, eq. 3 with the area scaling of eq. 4 and Table II.

use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// `F = area(i) (c1 d^c2 - c3 d^c4 sgn(d_dot) |d_dot|^c5)`, clamped at zero (seed 004, eq. 3).
///
/// Seed 004 writes the rate term `c3 dz^c4 dz_dot^c5` with `dz_dot` the element's vertical
/// velocity (negative while it sinks) and `c3 < 0`. A real power of a negative velocity is
/// undefined, so the rate is raised as a signed power: with `d_dot = -dz_dot` the indentation
/// rate (positive while compressing) the term is `-c3 d^c4 sgn(d_dot)|d_dot|^c5`. For `c3 <= 0`
/// it adds force while compressing and removes it while releasing: it always dissipates
/// ([`NeptunePowerLaw::validate`] rejects `c3 > 0`).
///
/// `area(i) = (A + 4 w sqrt(A)) / (A_pend + w sqrt(pi A_pend))` (eq. 4) scales each element
/// relative to the pendulum of the shoe test. Note that with many small elements the perimeter
/// term `4 w sqrt(A)` dominates, so the total force of this law grows with mesh refinement: it
/// was calibrated for 66 elements and is not mesh-convergent.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeptunePowerLaw {
    /// Stiffness coefficient, N/m^c2. Table II prints "60,00,000", read as 6,000,000.
    pub c1: f64,
    /// Stiffness exponent.
    pub c2: f64,
    /// Damping coefficient (negative), N per (m^c4 (m/s)^c5).
    pub c3: f64,
    /// Damping indentation exponent.
    pub c4: f64,
    /// Damping rate exponent.
    pub c5: f64,
    /// Perimeter width `w` of eq. 4, m.
    pub w_m: f64,
    /// Pendulum area `A_pend` of eq. 4, m2.
    pub a_pend_m2: f64,
}

impl Default for NeptunePowerLaw {
    /// Seed 004 Table II, soft running shoe (Aerts and De Clercq 1993).
    fn default() -> Self {
        Self {
            c1: 6.0e6,
            c2: 2.20,
            c3: -16_000.0,
            c4: 0.80,
            c5: 1.50,
            w_m: 0.01,
            a_pend_m2: 32.2e-4,
        }
    }
}

impl NeptunePowerLaw {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`InputError::Parameter`] for a non-finite value, `c1 <= 0`, exponents `c2 < 1`,
    /// `c4 < 0` or `c5 <= 0`, `c3 > 0` (damping that would add energy) or non-positive
    /// `w`/`A_pend`.
    pub fn validate(&self) -> Result<(), InputError> {
        let checks: [(&'static str, f64, bool, &'static str); 7] = [
            (
                "c1",
                self.c1,
                self.c1 > 0.0,
                "c1 > 0, N/m^c2 (Table II: 6e6)",
            ),
            ("c2", self.c2, self.c2 >= 1.0, "c2 >= 1 (Table II: 2.2)"),
            (
                "c3",
                self.c3,
                self.c3 <= 0.0,
                "c3 <= 0 so that damping dissipates (Table II: -16000)",
            ),
            ("c4", self.c4, self.c4 >= 0.0, "c4 >= 0 (Table II: 0.8)"),
            ("c5", self.c5, self.c5 > 0.0, "c5 > 0 (Table II: 1.5)"),
            ("w", self.w_m, self.w_m >= 0.0, "w >= 0, m (seed 004: 0.01)"),
            (
                "a_pend",
                self.a_pend_m2,
                self.a_pend_m2 > 0.0,
                "A_pend > 0, m2 (seed 004: 32.2 cm2)",
            ),
        ];
        for (name, value, ok, expected) in checks {
            if !value.is_finite() || !ok {
                return Err(InputError::Parameter {
                    name,
                    value,
                    expected,
                });
            }
        }
        Ok(())
    }

    /// Relative area scaling factor of an element of area `area_m2` (seed 004, eq. 4).
    #[must_use]
    pub fn area_factor(&self, area_m2: f64) -> f64 {
        let a = area_m2.max(0.0);
        (a + 4.0 * self.w_m * a.sqrt())
            / (self.a_pend_m2 + self.w_m * (std::f64::consts::PI * self.a_pend_m2).sqrt())
    }

    /// Normal force and partial derivatives `(F, dF/dd, dF/dd_dot)` for an element with area
    /// factor `area_factor` (from [`NeptunePowerLaw::area_factor`]).
    #[inline]
    #[must_use]
    pub fn force(&self, area_factor: f64, d_m: f64, d_dot_m_s: f64) -> (f64, f64, f64) {
        if d_m <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let spring = self.c1 * libm::pow(d_m, self.c2);
        let rate = libm::pow(d_dot_m_s.abs(), self.c5);
        let d_c4 = libm::pow(d_m, self.c4);
        let damper = -self.c3 * d_c4 * rate * d_dot_m_s.signum();
        let f = area_factor * (spring + damper);
        if f <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let df_dd = area_factor * (self.c2 * spring / d_m + self.c4 * damper / d_m);
        let df_ddot = if d_dot_m_s == 0.0 {
            0.0
        } else {
            area_factor * (-self.c3 * d_c4 * self.c5 * libm::pow(d_dot_m_s.abs(), self.c5 - 1.0))
        };
        (f, df_dd, df_ddot)
    }
}
