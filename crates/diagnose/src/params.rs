//! The fitted parameters as unknowns of the optimiser: each parameter's box and difference
//! step, each effect's start values. The vocabulary itself (names, parameter lists, values in a
//! model) is the pipeline's ([`Effect`], [`Param`]).

pub use stancelab_pipeline::{Effect, Param};

use crate::lm::Unknown;

/// Box and difference step of `param` in the fitted scale ([`Param::get`]).
#[must_use]
pub fn unknown(param: Param) -> Unknown {
    let (lower, upper, step) = match param {
        Param::LogStiffness => (libm::log(1e5f64), libm::log(1e9f64), 0.01),
        Param::Dissipation => (0.0, 20.0, 0.05),
        Param::NonlinearExponent => (1.0, 3.5, 0.01),
        Param::ForefootMultiplier | Param::ToesMultiplier => (0.1, 10.0, 0.01),
        Param::ThicknessExponent => (-2.0, 3.0, 0.01),
        Param::OffsetX | Param::OffsetY => (-0.03, 0.03, 2e-4),
        Param::OffsetYaw => (-0.3, 0.3, 2e-3),
        Param::ExtraMtp => (-0.6, 0.9, 5e-3),
        Param::BlurSigma => (0.1, 5.0, 0.01),
        Param::LogCeiling => (libm::log(1e4f64), libm::log(5e6f64), 0.005),
    };
    Unknown { lower, upper, step }
}

/// Start values of `effect`'s parameters (one set per start; several where the fit is not
/// convex): the effect switched off (or as near as its box allows), so a refit can only
/// improve on the current model. `max_measured_pa` seeds the saturation ceiling (the
/// largest reading: no clipping yet).
#[must_use]
pub fn starts(effect: Effect, max_measured_pa: f64) -> Vec<Vec<f64>> {
    match effect {
        Effect::Damping => vec![vec![0.0]],
        Effect::NonlinearStiffness => vec![vec![1.0]],
        Effect::RegionalStiffness => vec![vec![1.0, 1.0]],
        Effect::ThicknessStiffness => vec![vec![0.0]],
        Effect::GeometryOffset => vec![vec![0.0, 0.0, 0.0]],
        Effect::ToeFlexion => vec![vec![0.15]],
        Effect::SensorBlur => vec![vec![0.3], vec![1.2]],
        Effect::SensorSaturation => vec![vec![libm::log(max_measured_pa.max(1e4))]],
    }
}

/// The parameters fitted for a base model plus `effects`: `ln k` first, then each effect's.
#[must_use]
pub fn parameters_of(effects: &[Effect]) -> Vec<Param> {
    let mut params = vec![Param::LogStiffness];
    for e in effects {
        params.extend_from_slice(e.parameters());
    }
    params
}
