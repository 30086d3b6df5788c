//! The measured subject.

use serde::{Deserialize, Serialize};

use crate::error::TrialError;

pub use stancelab_core::geometry::Side;

/// The population a subject belongs to (seed 000_fd93c816cbd773c1.txt, section 2.1: healthy subjects (HS) and
/// diabetic neuropathic subjects (DNS) are compared).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SubjectGroup {
    /// Healthy subject (HS).
    Healthy,
    /// Diabetic subject with peripheral neuropathy (DNS).
    DiabeticNeuropathic,
    /// Any other group, described in words.
    Other(String),
}

/// Who was measured. Lengths in m, mass in kg.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Subject {
    /// Study identifier (anonymised).
    pub id: String,
    /// Population group.
    pub group: SubjectGroup,
    /// Body mass, kg.
    pub body_mass_kg: Option<f64>,
    /// Foot length (heel to longest toe), m. Seed 000, section 2.4: normalises anterior-posterior location errors.
    pub foot_length_m: Option<f64>,
    /// Foot width (across the metatarsal heads), m. Seed 000, section 2.4: normalises medio-lateral errors.
    pub foot_width_m: Option<f64>,
    /// The foot this trial's analysis concerns, if one (seed 000 analyses each leg's stance separately).
    pub side: Option<Side>,
}

impl Subject {
    /// A subject with only an id and group; the measurements unknown.
    #[must_use]
    pub fn new(id: impl Into<String>, group: SubjectGroup) -> Self {
        Self {
            id: id.into(),
            group,
            body_mass_kg: None,
            foot_length_m: None,
            foot_width_m: None,
            side: None,
        }
    }

    /// Checks that the measurements present are finite and positive.
    ///
    /// # Errors
    /// [`TrialError::Invalid`] naming the measurement.
    pub fn validate(&self) -> Result<(), TrialError> {
        for (name, value) in [
            ("body_mass_kg", self.body_mass_kg),
            ("foot_length_m", self.foot_length_m),
            ("foot_width_m", self.foot_width_m),
        ] {
            if let Some(value) = value {
                if !(value.is_finite() && value > 0.0) {
                    return Err(TrialError::invalid(
                        format!("subject {}", self.id),
                        format!(
                            "{name} is {value}; it must be finite and positive, or None if unknown"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}
