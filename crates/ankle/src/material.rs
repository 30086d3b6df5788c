//! Cartilage spring stiffness, seed 002_e0727bf93a70e9fa.txt, eq. 2.

use serde::{Deserialize, Serialize};

use crate::error::AnkleError;

/// Linear elastic cartilage, homogeneous over the joint (seed 002, eq. 2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Cartilage {
    /// Young's modulus, Pa (seed 002: 10.35 MPa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio (seed 002: 0.4247).
    pub poisson_ratio: f64,
}

impl Default for Cartilage {
    fn default() -> Self {
        Self {
            youngs_modulus_pa: 10.35e6,
            poisson_ratio: 0.4247,
        }
    }
}

impl Cartilage {
    /// The confined (oedometric) modulus `E (1 - v) / ((1 - 2v)(1 + v))`, Pa: eq. 2 without
    /// the `A / h` factor.
    #[must_use]
    pub fn aggregate_modulus_pa(&self) -> f64 {
        let v = self.poisson_ratio;
        self.youngs_modulus_pa * (1.0 - v) / ((1.0 - 2.0 * v) * (1.0 + v))
    }

    /// Stiffness of one spring, N/m: eq. 2, `k = E (1 - v) / ((1 - 2v)(1 + v)) A / h` with the
    /// triangle area `A` (m2) and the local cartilage thickness `h` (m, the spring length).
    #[must_use]
    pub fn spring_stiffness_n_per_m(&self, area_m2: f64, thickness_m: f64) -> f64 {
        self.aggregate_modulus_pa() * area_m2 / thickness_m
    }

    /// Checks `E > 0` and `-1 < v < 0.5`.
    ///
    /// # Errors
    /// [`AnkleError::InvalidParameter`] naming the parameter.
    pub fn validate(&self) -> Result<(), AnkleError> {
        if !(self.youngs_modulus_pa.is_finite() && self.youngs_modulus_pa > 0.0) {
            return Err(AnkleError::InvalidParameter {
                name: "cartilage Young's modulus (Pa)",
                value: self.youngs_modulus_pa,
                expected: "a positive number (seed 002: 10.35e6)",
            });
        }
        if !(self.poisson_ratio > -1.0 && self.poisson_ratio < 0.5) {
            return Err(AnkleError::InvalidParameter {
                name: "cartilage Poisson's ratio",
                value: self.poisson_ratio,
                expected: "between -1 and 0.5 exclusive (seed 002: 0.4247)",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aggregate_modulus_matches_hand_computation() {
        // 10.35 * 0.5753 / (0.1506 * 1.4247) = 27.750 MPa, computed by hand to 4 digits.
        let m = Cartilage::default().aggregate_modulus_pa();
        assert!((m / 1e6 - 27.750).abs() < 0.005, "{m}");
    }
}
