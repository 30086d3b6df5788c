//! Hyperelastic soft-tissue column: the second-order polynomial strain energy of seed
//! 001_6edcf2ca4ffe171e.txt (encapsulated soft tissue) in confined uniaxial compression.

use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// Second-order polynomial strain energy per unit reference volume (seed 001, section 2):
/// `U = sum C_ij (I1b - 3)^i (I2b - 3)^j + (J - 1)^2 / D1`, with `I1b`, `I2b` the deviatoric
/// invariants. Coefficients in Pa, `D1` in 1/Pa.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolynomialTissue {
    /// `C10`, Pa.
    pub c10_pa: f64,
    /// `C01`, Pa.
    pub c01_pa: f64,
    /// `C20`, Pa.
    pub c20_pa: f64,
    /// `C11`, Pa.
    pub c11_pa: f64,
    /// `C02`, Pa.
    pub c02_pa: f64,
    /// `D1`, 1/Pa (bulk modulus `2 / D1`).
    pub d1_per_pa: f64,
}

impl PolynomialTissue {
    /// The coefficients exactly as seed 001 prints them (C10 0.08556, C01 -0.0841, C11 -0.02319,
    /// C02 0.00851 MPa, D1 3.65273 /MPa, no C20).
    ///
    /// In confined compression this set loses stability: the tangent modulus turns negative near
    /// 35 % strain and the stress reverses sign past about 57 %, so [`HyperelasticColumn::new`]
    /// rejects it. Seed 001 cites Cheung et al. (2005), whose set differs in C01 and adds C20:
    /// see [`PolynomialTissue::cheung_2005`].
    #[must_use]
    pub fn seed_001_as_printed() -> Self {
        Self {
            c10_pa: 0.08556e6,
            c01_pa: -0.0841e6,
            c20_pa: 0.0,
            c11_pa: -0.02319e6,
            c02_pa: 0.00851e6,
            d1_per_pa: 3.65273e-6,
        }
    }

    /// The encapsulated-soft-tissue set of Cheung, Zhang, Leung and Fan (J Biomech 38:1045,
    /// 2005), the source seed 001 cites: as seed 001 but C01 = -0.05841 MPa and C20 = 0.039 MPa.
    /// Stable and stiffening in compression (tangent 620 kPa at rest, 920 kPa at 50 % strain).
    #[must_use]
    pub fn cheung_2005() -> Self {
        Self {
            c01_pa: -0.05841e6,
            c20_pa: 0.039e6,
            ..Self::seed_001_as_printed()
        }
    }

    /// Compressive nominal stress `s = -dU/dlambda` (Pa, positive in compression) and its
    /// derivative with respect to the compressive strain `eps = 1 - lambda`, for confined
    /// uniaxial compression (`lambda_1 = lambda`, `lambda_2 = lambda_3 = 1`, `J = lambda`).
    ///
    /// The column is laterally confined, as seed 002 eq. 2's stiffness `E (1 - v) / ((1 - 2 v)
    /// (1 + v) h)` is: at small strain `ds/deps` is the confined modulus `2/D1 + 4/3 mu`.
    #[must_use]
    pub fn confined_stress(&self, strain: f64) -> (f64, f64) {
        let lambda = 1.0 - strain;
        let t = libm::cbrt(lambda); // lambda^(1/3)
        let t2 = t * t;
        let inv_t = 1.0 / t;
        let inv_t2 = inv_t * inv_t;
        let inv_l = 1.0 / lambda;
        // I1b = lambda^(4/3) + 2 lambda^(-2/3); I2b = 2 lambda^(2/3) + lambda^(-4/3).
        let a = lambda * t + 2.0 * inv_t2 - 3.0;
        let b = 2.0 * t2 + inv_l * inv_t - 3.0;
        let da = 4.0 / 3.0 * (t - inv_l * inv_t2);
        let db = 4.0 / 3.0 * (inv_t - inv_l * inv_l * inv_t);
        let dda = 4.0 / 9.0 * inv_t2 + 20.0 / 9.0 * inv_l * inv_l * inv_t2;
        let ddb = -4.0 / 9.0 * inv_l * inv_t + 28.0 / 9.0 * inv_l * inv_l * inv_l * inv_t;
        let wa = self.c10_pa + 2.0 * self.c20_pa * a + self.c11_pa * b;
        let wb = self.c01_pa + self.c11_pa * a + 2.0 * self.c02_pa * b;
        let du = wa * da + wb * db + 2.0 * (lambda - 1.0) / self.d1_per_pa;
        let ddu = 2.0 * self.c20_pa * da * da
            + 2.0 * self.c11_pa * da * db
            + 2.0 * self.c02_pa * db * db
            + wa * dda
            + wb * ddb
            + 2.0 / self.d1_per_pa;
        (-du, ddu)
    }
}

/// Largest compressive strain evaluated from the strain energy; beyond it the column is treated
/// as bottomed out and continues with the tangent stiffness at this strain.
pub const MAX_COLUMN_STRAIN: f64 = 0.9;

/// A soft-tissue column of local thickness `h` per element: `F = A s(d / h) (1 + c d_dot)`, with
/// `s` the confined compressive stress of [`PolynomialTissue`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HyperelasticColumn {
    /// The tissue's strain energy coefficients.
    pub tissue: PolynomialTissue,
    /// Dissipation coefficient `c`, s/m, as in seed 000 eq. 1.
    pub dissipation_s_per_m: f64,
}

impl HyperelasticColumn {
    /// A column law, checked for stability.
    ///
    /// # Errors
    /// [`InputError::Parameter`] when a coefficient is not finite, `D1 <= 0`, `c < 0`, or the
    /// tangent modulus is not positive somewhere in `0..MAX_COLUMN_STRAIN` (the tissue would
    /// soften and collapse), naming the strain where it fails.
    pub fn new(tissue: PolynomialTissue, dissipation_s_per_m: f64) -> Result<Self, InputError> {
        let coefficients = [
            tissue.c10_pa,
            tissue.c01_pa,
            tissue.c20_pa,
            tissue.c11_pa,
            tissue.c02_pa,
        ];
        if let Some(&bad) = coefficients.iter().find(|c| !c.is_finite()) {
            return Err(InputError::Parameter {
                name: "hyperelastic coefficient",
                value: bad,
                expected: "finite C10, C01, C20, C11, C02 in Pa",
            });
        }
        if !(tissue.d1_per_pa.is_finite() && tissue.d1_per_pa > 0.0) {
            return Err(InputError::Parameter {
                name: "D1",
                value: tissue.d1_per_pa,
                expected: "D1 > 0, 1/Pa (seed 001: 3.65273 /MPa)",
            });
        }
        if !(dissipation_s_per_m.is_finite() && dissipation_s_per_m >= 0.0) {
            return Err(InputError::Parameter {
                name: "dissipation",
                value: dissipation_s_per_m,
                expected: "a finite dissipation >= 0, s/m",
            });
        }
        const SAMPLES: usize = 360;
        for k in 0..=SAMPLES {
            let strain = MAX_COLUMN_STRAIN * k as f64 / SAMPLES as f64;
            let (_, tangent) = tissue.confined_stress(strain);
            if tangent.is_nan() || tangent <= 0.0 {
                return Err(InputError::Parameter {
                    name: "hyperelastic tangent modulus",
                    value: strain,
                    expected: "a tissue that stiffens in compression; these coefficients lose \
                               stability at the compressive strain given as the value (use \
                               PolynomialTissue::cheung_2005)",
                });
            }
        }
        Ok(Self {
            tissue,
            dissipation_s_per_m,
        })
    }

    /// Compressive stress and its strain derivative, continued linearly past
    /// [`MAX_COLUMN_STRAIN`].
    #[inline]
    #[must_use]
    pub fn stress(&self, strain: f64) -> (f64, f64) {
        if strain <= MAX_COLUMN_STRAIN {
            self.tissue.confined_stress(strain)
        } else {
            let (s, ds) = self.tissue.confined_stress(MAX_COLUMN_STRAIN);
            (s + ds * (strain - MAX_COLUMN_STRAIN), ds)
        }
    }

    /// Normal force and partial derivatives `(F, dF/dd, dF/dd_dot)` of an element of area
    /// `area_m2` over tissue of thickness `1 / inv_thickness_per_m`.
    #[inline]
    #[must_use]
    pub fn force(
        &self,
        area_m2: f64,
        inv_thickness_per_m: f64,
        d_m: f64,
        d_dot_m_s: f64,
    ) -> (f64, f64, f64) {
        if d_m <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let (s, ds) = self.stress(d_m * inv_thickness_per_m);
        let damping = 1.0 + self.dissipation_s_per_m * d_dot_m_s;
        let f = area_m2 * s * damping;
        if f <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        (
            f,
            area_m2 * ds * inv_thickness_per_m * damping,
            area_m2 * s * self.dissipation_s_per_m,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_strain_tangent_is_the_confined_modulus() {
        // Linearisation: ds/deps at rest = K + 4/3 mu with K = 2/D1 and mu = 2 (C10 + C01).
        let t = PolynomialTissue::cheung_2005();
        let expected = 2.0 / t.d1_per_pa + 4.0 / 3.0 * 2.0 * (t.c10_pa + t.c01_pa);
        let (s0, ds0) = t.confined_stress(0.0);
        assert!(s0.abs() < 1e-9);
        assert!((ds0 - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn analytic_derivative_matches_finite_difference() {
        let t = PolynomialTissue::cheung_2005();
        for strain in [0.01, 0.2, 0.5, 0.8] {
            let h = 1e-6;
            let fd =
                (t.confined_stress(strain + h).0 - t.confined_stress(strain - h).0) / (2.0 * h);
            let (_, ds) = t.confined_stress(strain);
            // Central difference error ~ h^2 s''' is far below 1e-6 relative here.
            assert!((fd - ds).abs() < 1e-6 * ds, "strain {strain}: {fd} vs {ds}");
        }
    }

    #[test]
    fn seed_001_as_printed_is_rejected_as_unstable_and_cheung_accepted() {
        let err =
            HyperelasticColumn::new(PolynomialTissue::seed_001_as_printed(), 0.0).unwrap_err();
        match err {
            InputError::Parameter { value, .. } => assert!(value > 0.3 && value < 0.4, "{value}"),
            other => panic!("unexpected {other:?}"),
        }
        assert!(HyperelasticColumn::new(PolynomialTissue::cheung_2005(), 0.0).is_ok());
    }

    #[test]
    fn force_partials_match_finite_differences() {
        let law = HyperelasticColumn::new(PolynomialTissue::cheung_2005(), 0.4).unwrap();
        let (a, inv_h, d, v) = (2e-5, 1.0 / 0.015, 0.004, 0.05);
        let (_, dfd, dfv) = law.force(a, inv_h, d, v);
        let h = 1e-9;
        let fd_d = (law.force(a, inv_h, d + h, v).0 - law.force(a, inv_h, d - h, v).0) / (2.0 * h);
        let fd_v = (law.force(a, inv_h, d, v + h).0 - law.force(a, inv_h, d, v - h).0) / (2.0 * h);
        assert!((fd_d - dfd).abs() < 1e-5 * dfd.abs());
        assert!((fd_v - dfv).abs() < 1e-5 * dfv.abs());
    }
}
