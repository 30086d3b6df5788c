//! Model templates for the page's model panel: a full [`ModelConfig`] per law, every parameter
//! at its documented default, to edit and pass back to `setModel`.

use stancelab_core::laws::{HyperelasticColumn, NeptunePowerLaw, NormalLaw, PolynomialTissue};
use stancelab_core::InputError;
use stancelab_pipeline::ModelConfig;
use thiserror::Error;

/// Why a template could not be made.
#[derive(Debug, Error)]
pub enum ModelTemplateError {
    /// A law name other than the three.
    #[error("`{0}` is not a contact law; use `linear`, `neptune` or `hyperelastic`")]
    Kind(String),
    /// The law's defaults were refused (they never are).
    #[error(transparent)]
    Input(#[from] InputError),
}

/// The default model of law `kind`: `linear` (seed 000 eq. 1, the CLI's `--law dem` defaults),
/// `neptune` (seed 004 eq. 3-4, Table II) or `hyperelastic` (seed 001, Cheung et al. 2005
/// coefficients); no friction, uniform stiffness.
///
/// # Errors
/// [`ModelTemplateError::Kind`] for another name.
pub fn default_model(kind: &str) -> Result<ModelConfig, ModelTemplateError> {
    let law = match kind {
        "linear" => return Ok(ModelConfig::default()),
        "neptune" => NormalLaw::Neptune(NeptunePowerLaw::default()),
        "hyperelastic" => NormalLaw::Hyperelastic(HyperelasticColumn::new(
            PolynomialTissue::cheung_2005(),
            0.0,
        )?),
        other => return Err(ModelTemplateError::Kind(other.to_owned())),
    };
    Ok(ModelConfig {
        law,
        ..ModelConfig::default()
    })
}
