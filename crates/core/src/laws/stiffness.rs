//! Per-element stiffness maps: regional moduli and tissue-thickness-dependent stiffness.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::geometry::Region;

/// Stiffness per unit area of a laterally confined layer of modulus `E`, Poisson ratio `v` and
/// thickness `h`: `k = E (1 - v) / ((1 - 2 v) (1 + v) h)`, Pa/m (seed 002_e0727bf93a70e9fa.txt,
/// eq. 2, there per spring; here per unit area).
#[must_use]
pub fn confined_layer_stiffness(modulus_pa: f64, poisson: f64, thickness_m: f64) -> f64 {
    modulus_pa * (1.0 - poisson) / ((1.0 - 2.0 * poisson) * (1.0 + poisson) * thickness_m)
}

/// Young's moduli of plantar soft tissue by region (seed 003_b8978b31d29a84d2.txt, Table 1:
/// heel 800 kPa, forefoot 700, toes 600, rest 200; Poisson ratio 0.4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionalModuli {
    /// Plantar heel, Pa.
    pub heel_pa: f64,
    /// Midfoot (seed 003's "rest"), Pa.
    pub midfoot_pa: f64,
    /// Plantar forefoot (metatarsal heads), Pa.
    pub forefoot_pa: f64,
    /// Toes, Pa.
    pub toes_pa: f64,
    /// Poisson ratio, < 0.5.
    pub poisson: f64,
}

impl Default for RegionalModuli {
    fn default() -> Self {
        Self {
            heel_pa: 800e3,
            midfoot_pa: 200e3,
            forefoot_pa: 700e3,
            toes_pa: 600e3,
            poisson: 0.4,
        }
    }
}

impl RegionalModuli {
    /// Modulus of a region, Pa.
    #[must_use]
    pub fn modulus(&self, region: Region) -> f64 {
        match region {
            Region::Heel => self.heel_pa,
            Region::Midfoot => self.midfoot_pa,
            Region::Forefoot => self.forefoot_pa,
            Region::Toes => self.toes_pa,
        }
    }

    /// Per-element stiffness per unit area (Pa/m) from each element's region and tissue
    /// thickness (seed 002 eq. 2 with seed 003 moduli).
    ///
    /// # Errors
    /// [`InputError::Parameter`] for a non-positive modulus or thickness, a Poisson ratio
    /// outside `[0, 0.5)`, or arrays of different lengths.
    pub fn element_stiffness(
        &self,
        regions: &[Region],
        thickness_m: &[f64],
    ) -> Result<Vec<f64>, InputError> {
        if regions.len() != thickness_m.len() {
            return Err(InputError::Parameter {
                name: "thickness map length",
                value: thickness_m.len() as f64,
                expected: "one thickness per element, as many as regions",
            });
        }
        if !(self.poisson.is_finite() && (0.0..0.5).contains(&self.poisson)) {
            return Err(InputError::Parameter {
                name: "poisson",
                value: self.poisson,
                expected: "0 <= v < 0.5 (seed 003: 0.4)",
            });
        }
        for e in [
            self.heel_pa,
            self.midfoot_pa,
            self.forefoot_pa,
            self.toes_pa,
        ] {
            if !(e.is_finite() && e > 0.0) {
                return Err(InputError::Parameter {
                    name: "regional modulus",
                    value: e,
                    expected: "a finite modulus > 0, Pa",
                });
            }
        }
        regions
            .iter()
            .zip(thickness_m)
            .map(|(&r, &h)| {
                if h.is_finite() && h > 0.0 {
                    Ok(confined_layer_stiffness(self.modulus(r), self.poisson, h))
                } else {
                    Err(InputError::Parameter {
                        name: "tissue thickness",
                        value: h,
                        expected: "a finite thickness > 0, m",
                    })
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn confined_stiffness_formula() {
        // E = 800 kPa, v = 0.4, h = 15 mm: 800e3 * 0.6 / (0.2 * 1.4 * 0.015).
        let k = confined_layer_stiffness(800e3, 0.4, 0.015);
        assert!((k - 800e3 * 0.6 / (0.2 * 1.4 * 0.015)).abs() < 1e-6);
        // Seed 002 cartilage: E = 10.35 MPa, v = 0.4247.
        let factor = confined_layer_stiffness(1.0, 0.4247, 1.0);
        assert!((factor - 0.5753 / (0.1506 * 1.4247)).abs() < 1e-12);
    }

    #[test]
    fn regional_map_follows_region_and_thickness() {
        let m = RegionalModuli::default();
        let k = m
            .element_stiffness(
                &[Region::Heel, Region::Heel, Region::Midfoot],
                &[0.01, 0.02, 0.01],
            )
            .unwrap();
        assert!((k[0] / k[1] - 2.0).abs() < 1e-12);
        assert!((k[0] / k[2] - 4.0).abs() < 1e-12);
        assert!(m.element_stiffness(&[Region::Toes], &[0.0]).is_err());
    }
}
