//! Contact laws: normal force per element from indentation and its rate, and friction.
//!
//! Every law gives the normal force `F >= 0` of one element from its indentation `d >= 0` (m)
//! and indentation rate `d_dot` (m/s, positive while compressing). A stretched element carries
//! no load (no adhesion).

pub mod friction;
pub mod hyperelastic;
pub mod linear;
pub mod neptune;
pub mod stiffness;

use serde::{Deserialize, Serialize};

pub use friction::Friction;
pub use hyperelastic::{HyperelasticColumn, PolynomialTissue};
pub use linear::{LinearSpringDamper, STIFFNESS_RANGE_PA_PER_M};
pub use neptune::NeptunePowerLaw;
pub use stiffness::{confined_layer_stiffness, RegionalModuli};

use crate::error::InputError;
use crate::geometry::ContactElements;

/// Default plantar soft-tissue thickness where none is given, m (heel pad ~ 15-20 mm).
pub const DEFAULT_TISSUE_THICKNESS_M: f64 = 0.015;

/// The normal-force law of every element.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NormalLaw {
    /// [`LinearSpringDamper`], seed 000 eq. 1 (`dem` on the command line).
    Linear(LinearSpringDamper),
    /// [`NeptunePowerLaw`], seed 004 eq. 3-4 (`neptune`).
    Neptune(NeptunePowerLaw),
    /// [`HyperelasticColumn`], seed 001 strain energy (`hyperelastic`).
    Hyperelastic(HyperelasticColumn),
}

impl NormalLaw {
    /// Checks the law's parameters.
    ///
    /// # Errors
    /// The law's own [`InputError`].
    pub fn validate(&self) -> Result<(), InputError> {
        match self {
            Self::Linear(l) => l.validate(),
            Self::Neptune(l) => l.validate(),
            Self::Hyperelastic(l) => {
                HyperelasticColumn::new(l.tissue, l.dissipation_s_per_m).map(|_| ())
            }
        }
    }
}

/// Optional per-element inputs of a [`ContactModel`], each with one value per element.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ElementProperties {
    /// Stiffness per unit area, Pa/m, for the linear law; replaces the law's uniform `k`
    /// (e.g. from [`RegionalModuli::element_stiffness`]).
    pub stiffness_pa_per_m: Option<Vec<f64>>,
    /// Soft-tissue thickness, m, for the hyperelastic column (default
    /// [`DEFAULT_TISSUE_THICKNESS_M`]).
    pub tissue_thickness_m: Option<Vec<f64>>,
    /// Dimensionless multiplier of every element's normal force (1 = unchanged).
    pub force_scale: Option<Vec<f64>>,
}

/// A contact law bound to a set of elements, with everything per element precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactModel {
    law: NormalLaw,
    friction: Friction,
    /// Linear: `k_i A_i` (N/m); Neptune: `area(i)`; hyperelastic: `A_i` (m2); each times the
    /// force scale.
    coefficient: Vec<f64>,
    /// Hyperelastic only: `1 / h_i`, 1/m.
    inv_thickness: Vec<f64>,
    /// Seed 004 `area(i)` of each element, for [`Friction::Neptune`].
    friction_area: Vec<f64>,
    /// `coefficient` in the elements' cluster order (see [`ContactElements::cluster_order`]).
    pub(crate) slot_coefficient: Vec<f64>,
    /// `inv_thickness` in cluster order.
    pub(crate) slot_inv_thickness: Vec<f64>,
}

impl ContactModel {
    /// Binds `law` and `friction` to `elements`.
    ///
    /// # Errors
    /// [`InputError::Parameter`] for invalid law parameters or per-element arrays of the wrong
    /// length or with non-positive or non-finite values.
    pub fn new(
        law: NormalLaw,
        friction: Friction,
        elements: &ContactElements,
        props: &ElementProperties,
    ) -> Result<Self, InputError> {
        law.validate()?;
        friction.validate()?;
        let n = elements.len();
        let check = |name: &'static str, values: &Option<Vec<f64>>| -> Result<(), InputError> {
            let Some(v) = values else { return Ok(()) };
            if v.len() != n {
                return Err(InputError::Parameter {
                    name,
                    value: v.len() as f64,
                    expected: "one value per element (the number of mesh triangles)",
                });
            }
            match v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                Some(&bad) => Err(InputError::Parameter {
                    name,
                    value: bad,
                    expected: "finite values > 0",
                }),
                None => Ok(()),
            }
        };
        check("element stiffness", &props.stiffness_pa_per_m)?;
        check("element tissue thickness", &props.tissue_thickness_m)?;
        check("element force scale", &props.force_scale)?;
        let scale = |i: usize| props.force_scale.as_ref().map_or(1.0, |s| s[i]);
        let area = &elements.area_m2;
        let neptune_area = |l: &NeptunePowerLaw| area.iter().map(|&a| l.area_factor(a)).collect();
        let mut inv_thickness = Vec::new();
        let coefficient: Vec<f64> = match &law {
            NormalLaw::Linear(l) => (0..n)
                .map(|i| {
                    let k = props
                        .stiffness_pa_per_m
                        .as_ref()
                        .map_or(l.stiffness_pa_per_m, |k| k[i]);
                    k * area[i] * scale(i)
                })
                .collect(),
            NormalLaw::Neptune(l) => {
                let factors: Vec<f64> = neptune_area(l);
                factors
                    .iter()
                    .enumerate()
                    .map(|(i, f)| f * scale(i))
                    .collect()
            }
            NormalLaw::Hyperelastic(_) => {
                inv_thickness = (0..n)
                    .map(|i| {
                        1.0 / props
                            .tissue_thickness_m
                            .as_ref()
                            .map_or(DEFAULT_TISSUE_THICKNESS_M, |h| h[i])
                    })
                    .collect();
                (0..n).map(|i| area[i] * scale(i)).collect()
            }
        };
        let friction_area = match friction {
            Friction::Neptune { .. } => neptune_area(&NeptunePowerLaw::default()),
            _ => Vec::new(),
        };
        let order = elements.cluster_order();
        let slot_coefficient = order.iter().map(|&i| coefficient[i as usize]).collect();
        let slot_inv_thickness = if inv_thickness.is_empty() {
            Vec::new()
        } else {
            order.iter().map(|&i| inv_thickness[i as usize]).collect()
        };
        Ok(Self {
            law,
            friction,
            coefficient,
            inv_thickness,
            friction_area,
            slot_coefficient,
            slot_inv_thickness,
        })
    }

    /// The normal law.
    #[must_use]
    pub fn law(&self) -> &NormalLaw {
        &self.law
    }

    /// The friction law.
    #[must_use]
    pub fn friction(&self) -> &Friction {
        &self.friction
    }

    /// Number of elements the model is bound to.
    #[must_use]
    pub fn len(&self) -> usize {
        self.coefficient.len()
    }

    /// True when bound to no elements.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.coefficient.is_empty()
    }

    /// Normal force of element `i` and its partials `(F, dF/dd, dF/dd_dot)`.
    #[inline]
    #[must_use]
    pub fn normal_force(&self, i: usize, d_m: f64, d_dot_m_s: f64) -> (f64, f64, f64) {
        let coefficient = self.coefficient[i];
        match &self.law {
            NormalLaw::Linear(l) => l.force(coefficient, 1.0, d_m, d_dot_m_s),
            NormalLaw::Neptune(l) => l.force(coefficient, d_m, d_dot_m_s),
            NormalLaw::Hyperelastic(l) => {
                l.force(coefficient, self.inv_thickness[i], d_m, d_dot_m_s)
            }
        }
    }

    /// As [`ContactModel::normal_force`] for the element in cluster slot `k` (see
    /// [`ContactElements::cluster_order`]).
    #[inline]
    #[must_use]
    pub(crate) fn slot_normal_force(&self, k: usize, d_m: f64, d_dot_m_s: f64) -> (f64, f64, f64) {
        let coefficient = self.slot_coefficient[k];
        match &self.law {
            NormalLaw::Linear(l) => l.force(coefficient, 1.0, d_m, d_dot_m_s),
            NormalLaw::Neptune(l) => l.force(coefficient, d_m, d_dot_m_s),
            NormalLaw::Hyperelastic(l) => {
                l.force(coefficient, self.slot_inv_thickness[k], d_m, d_dot_m_s)
            }
        }
    }

    /// Tangential force of element `i` carrying `normal_n` while slipping at `slip_m_s`.
    #[inline]
    #[must_use]
    pub fn tangential_force(&self, i: usize, normal_n: f64, slip_m_s: glam::DVec2) -> glam::DVec2 {
        let area_factor = self.friction_area.get(i).copied().unwrap_or(1.0);
        self.friction.force(normal_n, slip_m_s, area_factor)
    }
}
