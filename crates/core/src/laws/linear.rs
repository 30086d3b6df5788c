//! Linear spring-damper per unit area: seed 000_fd93c816cbd773c1.txt, eq. 1.

use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// The stiffness per unit area [`LinearSpringDamper::validate`] accepts, Pa/m: from soft foam
/// (~1e5) past the heel pad (~1e7) to cartilage on bone (~1e10), with two decades to spare each
/// side; beyond it the forces overflow or the penetration leaves the sole.
pub const STIFFNESS_RANGE_PA_PER_M: (f64, f64) = (1e2, 1e14);

/// `F_N = k d A (1 + c d_dot)` (seed 000, eq. 1), Simbody/OpenSim's ElasticFoundationForce.
///
/// `d` is the indentation (m, >= 0), `d_dot` its rate (m/s, positive while compressing), `A` the
/// element area (m2). The damping term raises the force while compressing and lowers it while
/// releasing, so for `c >= 0` it always dissipates; the force is clamped at zero (no adhesion).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSpringDamper {
    /// Stiffness per unit area `k`, Pa/m (N/m3).
    pub stiffness_pa_per_m: f64,
    /// Dissipation coefficient `c`, s/m.
    pub dissipation_s_per_m: f64,
}

impl LinearSpringDamper {
    /// Checks `k` within [`STIFFNESS_RANGE_PA_PER_M`] and `c >= 0`, finite.
    ///
    /// # Errors
    /// [`InputError::Parameter`] naming the bad parameter.
    pub fn validate(&self) -> Result<(), InputError> {
        if !(STIFFNESS_RANGE_PA_PER_M.0..=STIFFNESS_RANGE_PA_PER_M.1)
            .contains(&self.stiffness_pa_per_m)
        {
            return Err(InputError::Parameter {
                name: "stiffness",
                value: self.stiffness_pa_per_m,
                expected: "a stiffness per unit area from 1e2 to 1e14 Pa/m (foam ~1e5, heel pad ~1e7, cartilage ~1e10)",
            });
        }
        if !(self.dissipation_s_per_m.is_finite() && self.dissipation_s_per_m >= 0.0) {
            return Err(InputError::Parameter {
                name: "dissipation",
                value: self.dissipation_s_per_m,
                expected: "a finite dissipation >= 0, s/m (damping must dissipate)",
            });
        }
        Ok(())
    }

    /// Normal force and its partial derivatives `(F, dF/dd, dF/dd_dot)` for an element of
    /// stiffness `k_pa_per_m` (the law's own or a stiffness map's) and area `area_m2`.
    #[inline]
    #[must_use]
    pub fn force(
        &self,
        k_pa_per_m: f64,
        area_m2: f64,
        d_m: f64,
        d_dot_m_s: f64,
    ) -> (f64, f64, f64) {
        let c = self.dissipation_s_per_m;
        let spring = k_pa_per_m * area_m2;
        let f = spring * d_m * (1.0 + c * d_dot_m_s);
        if f > 0.0 {
            (f, spring * (1.0 + c * d_dot_m_s), spring * d_m * c)
        } else {
            (0.0, 0.0, 0.0)
        }
    }
}
