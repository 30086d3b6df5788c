//! The effect vocabulary: each catalogue effect's stable name and its parameters, and each
//! parameter's name, value in a [`ModelConfig`] and the scale it is set in (logarithms for the
//! multiplicative stiffness and ceiling). The physics of each effect is [`crate::Effects`]'s.

use serde::{Deserialize, Serialize};
use stancelab_core::laws::{LinearSpringDamper, NormalLaw};

use crate::effects::{
    Effects, NonlinearStiffness, RegionalMultipliers, SensorBlur, SensorSaturation,
    ThicknessStiffness, ToeFlexion,
};
use crate::model::ModelConfig;

/// An effect of the catalogue, by its stable name (the CLI's `--effects`, the page, reports).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Effect {
    /// Rate-dependent dissipation `c` of seed 000 eq. 1.
    Damping,
    /// Power-law stiffening (seed 004 eq. 3).
    NonlinearStiffness,
    /// Forefoot and toes stiffness multipliers (seed 003 regional moduli).
    RegionalStiffness,
    /// Stiffness following tissue thickness (seed 002 eq. 2).
    ThicknessStiffness,
    /// Contact geometry shifted and turned relative to the foot (seed 000 section 2.2).
    GeometryOffset,
    /// Extra MTP dorsiflexion (seed 000's two-segment foot).
    ToeFlexion,
    /// Sensor crosstalk (Gaussian blur).
    SensorBlur,
    /// Sensor ceiling.
    SensorSaturation,
}

impl Effect {
    /// Every effect, in catalogue order.
    pub const ALL: [Effect; 8] = [
        Effect::Damping,
        Effect::NonlinearStiffness,
        Effect::RegionalStiffness,
        Effect::ThicknessStiffness,
        Effect::GeometryOffset,
        Effect::ToeFlexion,
        Effect::SensorBlur,
        Effect::SensorSaturation,
    ];

    /// The stable name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Effect::Damping => "damping",
            Effect::NonlinearStiffness => "nonlinear-stiffness",
            Effect::RegionalStiffness => "regional-stiffness",
            Effect::ThicknessStiffness => "thickness-stiffness",
            Effect::GeometryOffset => "geometry-offset",
            Effect::ToeFlexion => "toe-flexion",
            Effect::SensorBlur => "sensor-blur",
            Effect::SensorSaturation => "sensor-saturation",
        }
    }

    /// The effect of a stable name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|e| e.name() == name)
    }

    /// Its parameters.
    #[must_use]
    pub fn parameters(self) -> &'static [Param] {
        match self {
            Effect::Damping => &[Param::Dissipation],
            Effect::NonlinearStiffness => &[Param::NonlinearExponent],
            Effect::RegionalStiffness => &[Param::ForefootMultiplier, Param::ToesMultiplier],
            Effect::ThicknessStiffness => &[Param::ThicknessExponent],
            Effect::GeometryOffset => &[Param::OffsetX, Param::OffsetY, Param::OffsetYaw],
            Effect::ToeFlexion => &[Param::ExtraMtp],
            Effect::SensorBlur => &[Param::BlurSigma],
            Effect::SensorSaturation => &[Param::LogCeiling],
        }
    }

    /// Removes the effect from `model`.
    pub fn remove(self, model: &mut ModelConfig) {
        let e = &mut model.effects;
        match self {
            Effect::Damping => {
                if let NormalLaw::Linear(l) = &mut model.law {
                    l.dissipation_s_per_m = 0.0;
                }
            }
            Effect::NonlinearStiffness => e.nonlinear_stiffness = None,
            Effect::RegionalStiffness => e.regional_multipliers = None,
            Effect::ThicknessStiffness => e.thickness_stiffness = None,
            Effect::GeometryOffset => e.geometry_offset = None,
            Effect::ToeFlexion => e.toe_flexion = None,
            Effect::SensorBlur => e.sensor_blur = None,
            Effect::SensorSaturation => e.sensor_saturation = None,
        }
    }
}

/// One fitted number. Stiffness and ceiling are fitted as logarithms (their effect is
/// multiplicative); the rest in their SI units.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    /// `ln k`, k in Pa/m.
    LogStiffness,
    /// `c`, s/m.
    Dissipation,
    /// Power-law exponent.
    NonlinearExponent,
    /// Forefoot stiffness multiplier.
    ForefootMultiplier,
    /// Toes stiffness multiplier.
    ToesMultiplier,
    /// Thickness exponent `beta`.
    ThicknessExponent,
    /// Geometry shift along the sole's x, m.
    OffsetX,
    /// Geometry shift along the sole's y, m.
    OffsetY,
    /// Geometry rotation about the vertical, rad.
    OffsetYaw,
    /// Extra MTP dorsiflexion, rad.
    ExtraMtp,
    /// Blur SD, cells.
    BlurSigma,
    /// `ln ceiling`, ceiling in Pa.
    LogCeiling,
}

impl Param {
    /// The name in reports (in the units reported by [`Param::report_value`]).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Param::LogStiffness => "stiffness_pa_per_m",
            Param::Dissipation => "dissipation_s_per_m",
            Param::NonlinearExponent => "exponent",
            Param::ForefootMultiplier => "forefoot_multiplier",
            Param::ToesMultiplier => "toes_multiplier",
            Param::ThicknessExponent => "thickness_exponent",
            Param::OffsetX => "x_m",
            Param::OffsetY => "y_m",
            Param::OffsetYaw => "yaw_rad",
            Param::ExtraMtp => "extra_mtp_rad",
            Param::BlurSigma => "sigma_cells",
            Param::LogCeiling => "ceiling_pa",
        }
    }

    /// The value in the reported unit from the fitted scale (exp of the logarithms).
    #[must_use]
    pub fn report_value(self, x: f64) -> f64 {
        match self {
            Param::LogStiffness | Param::LogCeiling => libm::exp(x),
            _ => x,
        }
    }

    /// The value of this parameter in `model` (fitted scale), `None` when its effect is off.
    #[must_use]
    pub fn get(self, model: &ModelConfig) -> Option<f64> {
        let e = &model.effects;
        let linear = match model.law {
            NormalLaw::Linear(l) => Some(l),
            _ => None,
        };
        match self {
            Param::LogStiffness => linear.map(|l| libm::log(l.stiffness_pa_per_m)),
            Param::Dissipation => linear.map(|l| l.dissipation_s_per_m),
            Param::NonlinearExponent => e.nonlinear_stiffness.map(|n| n.exponent),
            Param::ForefootMultiplier => e.regional_multipliers.map(|r| r.forefoot),
            Param::ToesMultiplier => e.regional_multipliers.map(|r| r.toes),
            Param::ThicknessExponent => e.thickness_stiffness.map(|t| t.exponent),
            Param::OffsetX => e.geometry_offset.map(|g| g.x_m),
            Param::OffsetY => e.geometry_offset.map(|g| g.y_m),
            Param::OffsetYaw => e.geometry_offset.map(|g| g.yaw_rad),
            Param::ExtraMtp => e.toe_flexion.map(|t| t.extra_mtp_rad),
            Param::BlurSigma => e.sensor_blur.map(|b| b.sigma_cells),
            Param::LogCeiling => e.sensor_saturation.map(|s| libm::log(s.ceiling_pa)),
        }
    }

    /// Sets this parameter in `model` from the fitted scale, turning its effect on.
    pub fn set(self, model: &mut ModelConfig, x: f64) {
        let linear = |model: &mut ModelConfig| -> LinearSpringDamper {
            match model.law {
                NormalLaw::Linear(l) => l,
                _ => LinearSpringDamper {
                    stiffness_pa_per_m: crate::DEFAULT_STIFFNESS_PA_PER_M,
                    dissipation_s_per_m: 0.0,
                },
            }
        };
        let e: &mut Effects = &mut model.effects;
        match self {
            Param::LogStiffness => {
                let mut l = linear(model);
                l.stiffness_pa_per_m = libm::exp(x);
                model.law = NormalLaw::Linear(l);
            }
            Param::Dissipation => {
                let mut l = linear(model);
                l.dissipation_s_per_m = x;
                model.law = NormalLaw::Linear(l);
            }
            Param::NonlinearExponent => {
                e.nonlinear_stiffness = Some(NonlinearStiffness { exponent: x });
            }
            Param::ForefootMultiplier | Param::ToesMultiplier => {
                let mut r = e.regional_multipliers.unwrap_or(RegionalMultipliers {
                    forefoot: 1.0,
                    toes: 1.0,
                });
                if self == Param::ForefootMultiplier {
                    r.forefoot = x;
                } else {
                    r.toes = x;
                }
                e.regional_multipliers = Some(r);
            }
            Param::ThicknessExponent => {
                e.thickness_stiffness = Some(ThicknessStiffness { exponent: x });
            }
            Param::OffsetX | Param::OffsetY | Param::OffsetYaw => {
                let mut g = e.geometry_offset.unwrap_or_default();
                match self {
                    Param::OffsetX => g.x_m = x,
                    Param::OffsetY => g.y_m = x,
                    _ => g.yaw_rad = x,
                }
                e.geometry_offset = Some(g);
            }
            Param::ExtraMtp => e.toe_flexion = Some(ToeFlexion { extra_mtp_rad: x }),
            Param::BlurSigma => e.sensor_blur = Some(SensorBlur { sigma_cells: x }),
            Param::LogCeiling => {
                e.sensor_saturation = Some(SensorSaturation {
                    ceiling_pa: libm::exp(x),
                });
            }
        }
    }
}
