//! The model a trial is simulated with: contact law, friction, and how stiffness varies over
//! the sole. Plain data (serde), so the CLI, the page and the diagnosis can pass it as JSON.

use serde::{Deserialize, Serialize};
use std::borrow::Cow;

use stancelab_core::geometry::{ContactElements, OutlineWarp, ReliefMap, SoleMesh};
use stancelab_core::laws::{
    ContactModel, ElementProperties, Friction, LinearSpringDamper, NormalLaw, RegionalModuli,
};

use crate::effects::Effects;
use crate::error::{AtStage, PipelineError};

/// Linear stiffness per unit area of [`ModelConfig::default`], Pa/m (the CLI's `--law dem`
/// default).
pub const DEFAULT_STIFFNESS_PA_PER_M: f64 = 2.0e7;

/// A contact model for one trial. Missing JSON fields take their [`Default`] values.
///
/// ```
/// let model: stancelab_pipeline::ModelConfig =
///     serde_json::from_str(r#"{"law": {"kind": "linear", "stiffness_pa_per_m": 3e7,
///                                      "dissipation_s_per_m": 0.5}}"#).unwrap();
/// assert!(!model.regional_stiffness);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModelConfig {
    /// Normal contact law and its parameters.
    pub law: NormalLaw,
    /// Tangential law.
    pub friction: Friction,
    /// Stiffness per element from seed 003's regional moduli through seed 002 eq. 2 and the
    /// sole's tissue thickness, replacing the linear law's uniform `k` (linear law only).
    pub regional_stiffness: bool,
    /// The catalogue effects (all off by default).
    pub effects: Effects,
    /// The personal plantar relief added to the prepared sole ([`SoleMesh::with_relief`]);
    /// `None` simulates the prepared sole as it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relief: Option<ReliefMap>,
    /// The personal outline: the prepared sole's plan reshaped before the relief is added
    /// ([`SoleMesh::with_outline`]); `None` keeps the prepared sole's outline.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outline: Option<OutlineWarp>,
}

impl Default for ModelConfig {
    fn default() -> Self {
        Self {
            law: NormalLaw::Linear(LinearSpringDamper {
                stiffness_pa_per_m: DEFAULT_STIFFNESS_PA_PER_M,
                dissipation_s_per_m: 0.0,
            }),
            friction: Friction::None,
            regional_stiffness: false,
            effects: Effects::default(),
            relief: None,
            outline: None,
        }
    }
}

impl ModelConfig {
    /// The model's name in study tables: `dem` (seed 000's model), `dem_regional`, `neptune`
    /// or `hyperelastic`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match (&self.law, self.regional_stiffness) {
            (NormalLaw::Linear(_), false) => "dem",
            (NormalLaw::Linear(_), true) => "dem_regional",
            (NormalLaw::Neptune(_), _) => "neptune",
            (NormalLaw::Hyperelastic(_), _) => "hyperelastic",
        }
    }

    /// True when the model reshapes the prepared sole's plan (an outline that is not the
    /// identity), which moves its landmarks and so the marker start poses.
    #[must_use]
    pub fn moves_landmarks(&self) -> bool {
        self.outline.as_ref().is_some_and(|w| !w.is_identity())
    }

    /// `sole` with this model's outline and relief applied, and its contact elements (the
    /// given ones when the model has neither).
    ///
    /// # Errors
    /// [`PipelineError::Model`] for an outline or relief out of range; the contact elements'
    /// errors.
    pub fn shaped_sole<'a>(
        &self,
        sole: &'a SoleMesh,
        elements: &'a ContactElements,
    ) -> Result<(Cow<'a, SoleMesh>, Cow<'a, ContactElements>), PipelineError> {
        let outline = self.outline.as_ref().filter(|w| !w.is_identity());
        let relief = self.relief.as_ref().filter(|r| !r.is_zero());
        if outline.is_none() && relief.is_none() {
            return Ok((Cow::Borrowed(sole), Cow::Borrowed(elements)));
        }
        let mut shaped = Cow::Borrowed(sole);
        if let Some(warp) = outline {
            warp.validate().map_err(|e| PipelineError::Model {
                reason: format!("the model's outline: {e}"),
            })?;
            shaped = Cow::Owned(shaped.with_outline(warp));
        }
        if let Some(relief) = relief {
            relief.validate().map_err(|e| PipelineError::Model {
                reason: format!("the model's relief: {e}"),
            })?;
            shaped = Cow::Owned(shaped.with_relief(relief));
        }
        let elements =
            ContactElements::from_sole(&shaped).at("contact elements of the shaped sole")?;
        Ok((shaped, Cow::Owned(elements)))
    }

    /// The contact model of `sole`'s elements.
    ///
    /// # Errors
    /// [`PipelineError::Model`] for regional stiffness with a non-linear law, and the law's
    /// own parameter errors.
    pub fn contact_model(
        &self,
        sole: &SoleMesh,
        elements: &ContactElements,
    ) -> Result<ContactModel, PipelineError> {
        let mut props = ElementProperties {
            tissue_thickness_m: Some(sole.tissue_thickness_m.clone()),
            ..ElementProperties::default()
        };
        if self.regional_stiffness {
            if !matches!(self.law, NormalLaw::Linear(_)) {
                return Err(PipelineError::Model {
                    reason: "regional stiffness sets the linear law's k; use the linear (dem) law with it or turn it off".to_owned(),
                });
            }
            props.stiffness_pa_per_m = Some(
                RegionalModuli::default()
                    .element_stiffness(&sole.region, &sole.tissue_thickness_m)
                    .at("regional stiffness")?,
            );
        }
        self.effects.validate()?;
        props.force_scale = self.effects.force_scale(sole);
        let law = self.effects.normal_law(&self.law)?;
        ContactModel::new(law, self.friction, elements, &props).at("contact model")
    }
}
