//! The truth of a synthetic trial: foot, contact law and stiffness map, walking loads, sensor.

use serde::{Deserialize, Serialize};
use stancelab_core::gait::WalkingStance;
use stancelab_core::geometry::{Region, Side, SoleMesh, SoleParams};
use stancelab_core::laws::{
    ElementProperties, Friction, LinearSpringDamper, NormalLaw, RegionalModuli,
};
use stancelab_trial::SubjectGroup;

use crate::error::{parameter, SynthError};
use crate::sensor::SensorModel;

/// Healthy plantar stiffness per unit area of the linear law, Pa/m: calibrated so that the
/// healthy default stance peaks near seed 000_fd93c816cbd773c1.txt Table 1 (pmax foot
/// 249.5 kPa) on 5 mm maps: 250.9 kPa (forefoot 250.9, midfoot 137.7, hindfoot 237.2).
/// `examples/calibrate.rs` prints the sweep it was read from; the forefoot peak is not
/// monotone in `k` (it jumps between the heads and the toes at push-off).
pub const HEALTHY_STIFFNESS_PA_PER_M: f64 = 1.0e7;

/// Healthy dissipation of the linear law, s/m. Chosen, not measured (seed 000 Fig. 4 gives no
/// numbers): 1 s/m adds about 10 % to an element compressing at 0.1 m/s (eq. 1).
pub const HEALTHY_DISSIPATION_S_PER_M: f64 = 1.0;

/// Who the synthetic subject is (what a real trial would record about them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SubjectTruth {
    /// Study identifier.
    pub id: String,
    /// Population group (seed 000: HS or DNS).
    pub group: SubjectGroup,
    /// Standing height, m (only to make the body mass plausible; not simulated).
    pub height_m: f64,
}

/// The foot: which one and its size, and the mesh resolution of the truth simulation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootTruth {
    /// Which foot.
    pub side: Side,
    /// Heel to longest toe, m.
    pub foot_length_m: f64,
    /// Forefoot breadth, m.
    pub foot_width_m: f64,
    /// Sole mesh refinement (1 = seed 000's element counts), see [`SoleParams::refinement`].
    pub refinement: f64,
}

impl FootTruth {
    /// The sole parameters.
    #[must_use]
    pub fn sole_params(&self) -> SoleParams {
        SoleParams {
            side: self.side,
            foot_length_m: self.foot_length_m,
            foot_width_m: self.foot_width_m,
            refinement: self.refinement,
        }
    }
}

/// Dimensionless stiffness multipliers per plantar region (1 = unchanged).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegionMultipliers {
    /// Heel pad.
    pub heel: f64,
    /// Midfoot.
    pub midfoot: f64,
    /// Metatarsal heads.
    pub forefoot: f64,
    /// Toes.
    pub toes: f64,
}

impl Default for RegionMultipliers {
    fn default() -> Self {
        Self {
            heel: 1.0,
            midfoot: 1.0,
            forefoot: 1.0,
            toes: 1.0,
        }
    }
}

impl RegionMultipliers {
    /// The multiplier of a region.
    #[must_use]
    pub fn of(&self, region: Region) -> f64 {
        match region {
            Region::Heel => self.heel,
            Region::Midfoot => self.midfoot,
            Region::Forefoot => self.forefoot,
            Region::Toes => self.toes,
        }
    }

    fn is_identity(&self) -> bool {
        [self.heel, self.midfoot, self.forefoot, self.toes] == [1.0; 4]
    }

    fn validate(&self) -> Result<(), SynthError> {
        for value in [self.heel, self.midfoot, self.forefoot, self.toes] {
            if !(value.is_finite() && value > 0.0) {
                return Err(parameter(
                    "stiffness.multipliers",
                    value,
                    "finite multipliers > 0 (1 = unchanged; seed 000: diabetic forefoot 1.5 to 4)",
                ));
            }
        }
        Ok(())
    }
}

/// How stiffness varies over the sole.
///
/// For the linear law (seed 000 eq. 1) element `i` gets `k_i = base_i * m(region_i)`, where
/// `base_i` is the law's uniform `k` or, with `regional_moduli`, the confined-layer stiffness of
/// the region's modulus over the element's tissue thickness (seed 002 eq. 2 with seed 003
/// Table 1 moduli, so thinner tissue is stiffer). For the other laws the multiplier scales the
/// element force (the same as scaling their stiffness coefficient) and `regional_moduli` must
/// be `None`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StiffnessMap {
    /// Regional moduli replacing the law's uniform stiffness (linear law only).
    pub regional_moduli: Option<RegionalModuli>,
    /// Per-region multipliers applied on top.
    pub multipliers: RegionMultipliers,
}

impl StiffnessMap {
    /// The per-element inputs of the contact model for `sole` under `law`.
    ///
    /// # Errors
    /// [`SynthError::Parameter`] for a non-positive multiplier or regional moduli with a
    /// non-linear law; [`SynthError::Input`] for bad moduli or thicknesses.
    pub fn element_properties(
        &self,
        law: &NormalLaw,
        sole: &SoleMesh,
    ) -> Result<ElementProperties, SynthError> {
        self.multipliers.validate()?;
        let multiplier: Vec<f64> = sole
            .region
            .iter()
            .map(|&r| self.multipliers.of(r))
            .collect();
        let mut props = ElementProperties {
            tissue_thickness_m: Some(sole.tissue_thickness_m.clone()),
            ..ElementProperties::default()
        };
        match law {
            NormalLaw::Linear(LinearSpringDamper {
                stiffness_pa_per_m, ..
            }) => {
                let base = match &self.regional_moduli {
                    Some(moduli) => {
                        moduli.element_stiffness(&sole.region, &sole.tissue_thickness_m)?
                    }
                    None => vec![*stiffness_pa_per_m; sole.region.len()],
                };
                props.stiffness_pa_per_m =
                    Some(base.iter().zip(&multiplier).map(|(k, m)| k * m).collect());
            }
            _ => {
                if self.regional_moduli.is_some() {
                    return Err(parameter(
                        "stiffness.regional_moduli",
                        f64::NAN,
                        "None for the Neptune and hyperelastic laws (regional moduli set the linear law's k)",
                    ));
                }
                if !self.multipliers.is_identity() {
                    props.force_scale = Some(multiplier);
                }
            }
        }
        Ok(props)
    }
}

/// Everything that determines a synthetic trial except the noise seed.
///
/// Goes to the truth output only ([`crate::truth_json`]); the trial carries what a lab would
/// have measured (subject size and mass, pressure frames, force plate, markers, events).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TruthModel {
    /// The subject.
    pub subject: SubjectTruth,
    /// The foot.
    pub foot: FootTruth,
    /// Normal contact law and its parameters.
    pub law: NormalLaw,
    /// Tangential law.
    pub friction: Friction,
    /// Stiffness over the sole.
    pub stiffness: StiffnessMap,
    /// Loads and start kinematics of the stance (body mass, duration, frames, angles).
    pub walking: WalkingStance,
    /// The measuring system.
    pub sensor: SensorModel,
}

impl TruthModel {
    /// The mean healthy subject of the cohort: seed 000 Table 1 mean foot (right, 0.284 m x
    /// 0.106 m), the height that foot implies (foot length / 0.152 = 1.868 m) and BMI 24.5
    /// (85.5 kg), with the calibrated linear law, walking otherwise as
    /// [`WalkingStance::default`], on [`SensorModel::emed_like`].
    #[must_use]
    pub fn healthy_default() -> Self {
        Self {
            subject: SubjectTruth {
                id: "HS-default".to_owned(),
                group: SubjectGroup::Healthy,
                height_m: 1.868,
            },
            foot: FootTruth {
                side: Side::Right,
                foot_length_m: 0.284,
                foot_width_m: 0.106,
                refinement: 1.0,
            },
            law: NormalLaw::Linear(LinearSpringDamper {
                stiffness_pa_per_m: HEALTHY_STIFFNESS_PA_PER_M,
                dissipation_s_per_m: HEALTHY_DISSIPATION_S_PER_M,
            }),
            friction: Friction::None,
            stiffness: StiffnessMap::default(),
            walking: WalkingStance {
                body_mass_kg: 85.5,
                ..WalkingStance::default()
            },
            sensor: SensorModel::emed_like(),
        }
    }

    /// Checks the walking and sensor parameters (the sole and law check their own).
    ///
    /// # Errors
    /// [`SynthError::Parameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), SynthError> {
        let w = &self.walking;
        if !(w.body_mass_kg.is_finite() && (20.0..=300.0).contains(&w.body_mass_kg)) {
            return Err(parameter(
                "walking.body_mass_kg",
                w.body_mass_kg,
                "a body mass between 20 and 300 kg",
            ));
        }
        if !(w.duration_s.is_finite() && (0.1..=5.0).contains(&w.duration_s)) {
            return Err(parameter(
                "walking.duration_s",
                w.duration_s,
                "a stance duration between 0.1 and 5 s (walking: 0.6-0.75 s)",
            ));
        }
        if !(2..=20_000).contains(&w.frames) {
            return Err(parameter(
                "walking.frames",
                w.frames as f64,
                "between 2 and 20000 simulated frames",
            ));
        }
        for (name, value) in [
            ("walking.heel_strike_angle_rad", w.heel_strike_angle_rad),
            ("walking.toe_off_angle_rad", w.toe_off_angle_rad),
            ("walking.max_mtp_angle_rad", w.max_mtp_angle_rad),
        ] {
            if !(value.is_finite() && value.abs() < 1.2) {
                return Err(parameter(
                    name,
                    value,
                    "a finite angle below 1.2 rad (69 degrees)",
                ));
            }
        }
        if let Some((name, value, range)) = w.roll_over.problem() {
            return Err(parameter(name, value, range));
        }
        self.sensor.validate(w.duration_s)
    }
}

/// Effects hidden in a synthetic trial beyond what [`TruthModel`] describes (the
/// pipeline's effect catalogue; the others are already in the model: `damping` is the linear law's `c`,
/// `regional-stiffness` the [`StiffnessMap`] multipliers, `nonlinear-stiffness` a power law,
/// `sensor-blur` and `sensor-saturation` the [`SensorModel`]). Given to
/// [`crate::synthesize_hidden`]; recorded in [`crate::Truth::hidden`] only.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HiddenEffects {
    /// `thickness-stiffness`: every element's stiffness times `(h_mean / h_i)^beta`, with `h_i`
    /// the element's tissue thickness and `h_mean` the sole's mean (seed 002 eq. 2: `beta = 1`).
    pub thickness_exponent: Option<f64>,
    /// `geometry-offset`: the contact geometry moved relative to the foot (and its markers) by
    /// `[x_m, y_m, yaw_rad]` in the sole frame; the markers stay where the foot is.
    pub geometry_offset: Option<[f64; 3]>,
    /// `toe-flexion`: MTP dorsiflexion added to the walking's, rad, that the toe marker does not
    /// show.
    pub extra_mtp_rad: Option<f64>,
    /// A plantar relief added to the truth sole ([`stancelab_core::geometry::SoleMesh::with_relief`]):
    /// a foot whose arch, heads or toe pads are not the parametric sole's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relief: Option<stancelab_core::geometry::ReliefMap>,
    /// A plan-view reshaping of the truth sole, applied before the relief
    /// ([`stancelab_core::geometry::SoleMesh::with_outline`]): a foot whose heel, arch band or
    /// forefoot is wider, narrower or set further across than the parametric sole's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outline: Option<stancelab_core::geometry::OutlineWarp>,
}
