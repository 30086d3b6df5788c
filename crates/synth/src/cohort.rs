//! Seeded cohorts of healthy and diabetic neuropathic subjects matching seed 000 Table 1.

mod peaks;

use serde::{Deserialize, Serialize};
use stancelab_core::gait::{RollOver, WalkingStance};
use stancelab_core::geometry::Side;
use stancelab_core::laws::{Friction, LinearSpringDamper, NormalLaw};
use stancelab_trial::SubjectGroup;

use crate::error::{parameter, SynthError};
use crate::rng::{splitmix64, Rng};
use crate::sensor::SensorModel;
use crate::subarea::SubareaPeaks;
use crate::truth::{
    FootTruth, RegionMultipliers, StiffnessMap, SubjectTruth, TruthModel,
    HEALTHY_DISSIPATION_S_PER_M, HEALTHY_STIFFNESS_PA_PER_M,
};

/// Foot size of one group, seed 000_fd93c816cbd773c1.txt Table 1 (mean +- SD of ten), m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootSize {
    /// Mean foot length, m.
    pub length_mean_m: f64,
    /// SD of foot length, m.
    pub length_sd_m: f64,
    /// Mean foot width, m.
    pub width_mean_m: f64,
    /// SD of foot width, m.
    pub width_sd_m: f64,
}

/// Healthy subjects (HS), seed 000 Table 1: length 28.4 +- 1.89 cm, width 10.6 +- 0.93 cm.
pub const HEALTHY_FOOT: FootSize = FootSize {
    length_mean_m: 0.284,
    length_sd_m: 0.0189,
    width_mean_m: 0.106,
    width_sd_m: 0.0093,
};

/// Diabetic neuropathic subjects (DNS), seed 000 Table 1: 28.8 +- 1.92 cm, 10.8 +- 0.94 cm.
pub const DIABETIC_FOOT: FootSize = FootSize {
    length_mean_m: 0.288,
    length_sd_m: 0.0192,
    width_mean_m: 0.108,
    width_sd_m: 0.0094,
};

pub use peaks::{GroupPeaks, DIABETIC_PEAKS, HEALTHY_PEAKS};

/// Foot length over standing height: about 0.15 in adults (anthropometric tables give
/// 0.148-0.155); used to give each subject a consistent height.
pub const FOOT_LENGTH_PER_HEIGHT: f64 = 0.152;

/// Correlation drawn between foot length and width (chosen: longer feet are broader).
pub const LENGTH_WIDTH_CORRELATION: f64 = 0.7;

/// How a cohort is drawn. Factors are dimensionless; ranges are uniform draws `[low, high)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CohortOptions {
    /// Healthy subjects (seed 000: 10).
    pub healthy: usize,
    /// Diabetic neuropathic subjects (seed 000: 10).
    pub diabetic: usize,
    /// Body mass index, mean and SD, kg/m2 (drawn, clamped to 18.5-35).
    pub bmi_mean_sd: (f64, f64),
    /// The healthy law every subject's is drawn about (default: the calibrated
    /// [`HEALTHY_STIFFNESS_PA_PER_M`] and [`HEALTHY_DISSIPATION_S_PER_M`]).
    pub healthy_law: LinearSpringDamper,
    /// SD of the log of each subject's overall stiffness factor about the healthy stiffness (seed 000 Fig. 4 shows a spread of tens of percent).
    pub stiffness_log_sd: f64,
    /// Diabetic forefoot stiffness multiplier range: +50 % (Chatzistergos et al. 2014) to
    /// +300 % (Jan et al. 2013), as seed 000's discussion cites.
    pub diabetic_forefoot_factor: (f64, f64),
    /// Diabetic dissipation factor range (seed 000: lower dissipation, less energy absorbed).
    pub diabetic_dissipation_factor: (f64, f64),
    /// Stance duration range, s.
    pub duration_s: (f64, f64),
    /// Heel-strike angle mean and SD, rad. The load-driven truth solves pitch and roll from the
    /// centre of pressure, so the angle acts through the heel-contact point of the roll-over
    /// it sets (6 % of foot length at 18 degrees, 1 % further back per degree steeper). The
    /// toe-off angle matters through the MTP dorsiflexion it prescribes.
    pub heel_strike_rad: (f64, f64),
    /// Simulated frames per stance.
    pub frames: usize,
    /// Sole mesh refinement.
    pub refinement: f64,
    /// The measuring system of every trial.
    pub sensor: SensorModel,
    /// Evaluations per subject spent on the hind- and midfoot peaks when matching each
    /// subject's drawn Table 1 peaks (then eight more for the forefoot); 0 = draw only, no
    /// matching (fast, peaks as the drawn bodies give them).
    #[serde(default)]
    pub calibration_iterations: usize,
}

impl Default for CohortOptions {
    fn default() -> Self {
        Self {
            healthy: 10,
            diabetic: 10,
            bmi_mean_sd: (24.5, 2.5),
            healthy_law: LinearSpringDamper {
                stiffness_pa_per_m: HEALTHY_STIFFNESS_PA_PER_M,
                dissipation_s_per_m: HEALTHY_DISSIPATION_S_PER_M,
            },
            stiffness_log_sd: 0.15,
            diabetic_forefoot_factor: (1.5, 4.0),
            diabetic_dissipation_factor: (0.5, 0.9),
            duration_s: (0.60, 0.75),
            heel_strike_rad: (18f64.to_radians(), 3f64.to_radians()),
            frames: 150,
            refinement: 1.0,
            sensor: SensorModel::emed_like(),
            calibration_iterations: 4,
        }
    }
}

/// One subject of a cohort: the truth model and the noise seed of their trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CohortMember {
    /// The truth model.
    pub model: TruthModel,
    /// Seed for [`crate::synthesize`].
    pub seed: u64,
    /// The subject's drawn seed 000 Table 1 peaks, Pa (`None` when not matched).
    #[serde(default)]
    pub target_peaks: Option<SubareaPeaks>,
}

/// Draws `n` standard normal scores, then shifts and scales them to sample mean 0 and sample
/// SD 1, so that the group reproduces the table's mean and SD exactly.
fn standardised(rng: &mut Rng, n: usize) -> Vec<f64> {
    let z: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    if n < 2 {
        return vec![0.0; n];
    }
    let mean = z.iter().sum::<f64>() / n as f64;
    let sd = (z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    z.iter().map(|x| (x - mean) / sd).collect()
}

/// Draws a cohort: `options.healthy` HS then `options.diabetic` DNS subjects.
///
/// # Behavior
/// Foot length and width per group reproduce seed 000 Table 1's mean and SD exactly (standard
/// scores drawn, correlated [`LENGTH_WIDTH_CORRELATION`], then standardised within the group);
/// height is foot length over [`FOOT_LENGTH_PER_HEIGHT`] (+- 2 %), body mass BMI x height^2.
/// Every subject walks a heel-toe roll-over with drawn duration, heel-strike and toe-off
/// angles and MTP dorsiflexion, on the linear law (seed 000 eq. 1) at the calibrated healthy
/// stiffness times a lognormal subject factor. DNS subjects get a forefoot multiplier and a
/// lower dissipation drawn from the option ranges.
///
/// With `calibration_iterations > 0` each subject is also given peak pressures drawn from
/// seed 000 Table 1 ([`HEALTHY_PEAKS`], [`DIABETIC_PEAKS`]: standardised to the table's mean
/// and SD per group, each subarea capped by the whole-foot peak) and their roll-over
/// (heel-contact point and heel-strike angle, forefoot CoP) and midfoot stiffness are
/// calibrated by synthesising their trial until the noiseless 5 mm peaks reach them; the
/// diabetic forefoot factor is kept. This costs about ten syntheses per subject. Same options
/// and seed, same cohort.
///
/// # Errors
/// [`SynthError::Parameter`] for an empty cohort, more than 1000 subjects, or a range with
/// `low > high` or non-positive bounds.
pub fn generate_cohort(
    options: &CohortOptions,
    seed: u64,
) -> Result<Vec<CohortMember>, SynthError> {
    let total = options.healthy + options.diabetic;
    if total == 0 || total > 1000 {
        return Err(parameter(
            "cohort size",
            total as f64,
            "between 1 and 1000 subjects in all",
        ));
    }
    for (name, (low, high)) in [
        ("diabetic_forefoot_factor", options.diabetic_forefoot_factor),
        (
            "diabetic_dissipation_factor",
            options.diabetic_dissipation_factor,
        ),
        ("duration_s", options.duration_s),
    ] {
        if !(low.is_finite() && high.is_finite() && low > 0.0 && low <= high) {
            return Err(parameter(name, low, "a range 0 < low <= high"));
        }
    }
    NormalLaw::Linear(options.healthy_law).validate()?;
    let mut rng = Rng::new(seed);
    let mut members = Vec::with_capacity(total);
    for (group, count, size, table) in [
        (
            SubjectGroup::Healthy,
            options.healthy,
            HEALTHY_FOOT,
            HEALTHY_PEAKS,
        ),
        (
            SubjectGroup::DiabeticNeuropathic,
            options.diabetic,
            DIABETIC_FOOT,
            DIABETIC_PEAKS,
        ),
    ] {
        let zl = standardised(&mut rng, count);
        let e = standardised(&mut rng, count);
        let r = LENGTH_WIDTH_CORRELATION;
        let zw = standardised_of(
            zl.iter()
                .zip(&e)
                .map(|(l, e)| r * l + (1.0 - r * r).sqrt() * e)
                .collect(),
        );
        let targets = peaks::draw_targets(&mut rng, count, &table, standardised);
        for (i, target) in targets.iter().enumerate() {
            let length = size.length_mean_m + size.length_sd_m * zl[i];
            let width = size.width_mean_m + size.width_sd_m * zw[i];
            let member_seed = {
                let mut s = seed ^ (members.len() as u64 + 1).wrapping_mul(0xA076_1D64_78BD_642F);
                splitmix64(&mut s)
            };
            let mut model = draw_subject(&mut rng, options, &group, i, length, width);
            let target_peaks = if options.calibration_iterations > 0 {
                peaks::calibrate(&mut model, target, options.calibration_iterations)?;
                Some(*target)
            } else {
                None
            };
            members.push(CohortMember {
                model,
                seed: member_seed,
                target_peaks,
            });
        }
    }
    Ok(members)
}

/// Standardises given scores to sample mean 0 and SD 1.
fn standardised_of(z: Vec<f64>) -> Vec<f64> {
    let n = z.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let mean = z.iter().sum::<f64>() / n as f64;
    let sd = (z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    z.iter().map(|x| (x - mean) / sd).collect()
}

fn draw_subject(
    rng: &mut Rng,
    options: &CohortOptions,
    group: &SubjectGroup,
    index: usize,
    length_m: f64,
    width_m: f64,
) -> TruthModel {
    let diabetic = *group == SubjectGroup::DiabeticNeuropathic;
    let height_m = length_m / FOOT_LENGTH_PER_HEIGHT * (1.0 + 0.02 * rng.normal().clamp(-2.5, 2.5));
    let (bmi_mean, bmi_sd) = options.bmi_mean_sd;
    let bmi = (bmi_mean + bmi_sd * rng.normal()).clamp(18.5, 35.0);
    let side = if rng.uniform() < 0.5 {
        Side::Right
    } else {
        Side::Left
    };
    let (hs_mean, hs_sd) = options.heel_strike_rad;
    let heel_strike_rad =
        (hs_mean + hs_sd * rng.normal()).clamp(8f64.to_radians(), 28f64.to_radians());
    // Roll-over timing and CoP path about the default (spreads chosen, a few % of stance or
    // of the foot's width); the heel contact follows the heel strike.
    let roll_over = RollOver {
        heel_contact_fraction: (0.06 - (heel_strike_rad.to_degrees() - 18.0) * 0.01)
            .clamp(0.0, 0.16),
        foot_flat_fraction: 0.16 + 0.02 * rng.normal().clamp(-2.0, 2.0),
        heel_off_fraction: 0.5 + 0.03 * rng.normal().clamp(-2.0, 2.0),
        midstance_medial_fraction: -0.12 + 0.03 * rng.normal().clamp(-2.0, 2.0),
        toe_off_medial_fraction: 0.2 + 0.04 * rng.normal().clamp(-2.0, 2.0),
        ..RollOver::default()
    };
    let walking = WalkingStance {
        body_mass_kg: bmi * height_m * height_m,
        duration_s: rng.uniform_in(options.duration_s.0, options.duration_s.1),
        frames: options.frames,
        heel_strike_angle_rad: heel_strike_rad,
        toe_off_angle_rad: (-35f64.to_radians() + 4f64.to_radians() * rng.normal())
            .clamp(-45f64.to_radians(), -25f64.to_radians()),
        max_mtp_angle_rad: (45f64.to_radians() + 5f64.to_radians() * rng.normal())
            .clamp(30f64.to_radians(), 60f64.to_radians()),
        roll_over,
    };
    let stiffness_factor = libm::exp(options.stiffness_log_sd * rng.normal().clamp(-3.0, 3.0));
    let mut dissipation =
        options.healthy_law.dissipation_s_per_m * libm::exp(0.1 * rng.normal().clamp(-3.0, 3.0));
    let mut multipliers = RegionMultipliers::default();
    if diabetic {
        let (lo, hi) = options.diabetic_forefoot_factor;
        // Seed 000's forefoot subarea holds the heads and the toes: both get the factor.
        multipliers.forefoot = rng.uniform_in(lo, hi);
        multipliers.toes = multipliers.forefoot;
        let (lo, hi) = options.diabetic_dissipation_factor;
        dissipation *= rng.uniform_in(lo, hi);
    }
    let prefix = if diabetic { "DNS" } else { "HS" };
    TruthModel {
        subject: SubjectTruth {
            id: format!("{prefix}{:02}", index + 1),
            group: group.clone(),
            height_m,
        },
        foot: FootTruth {
            side,
            foot_length_m: length_m,
            foot_width_m: width_m,
            refinement: options.refinement,
        },
        law: NormalLaw::Linear(LinearSpringDamper {
            stiffness_pa_per_m: options.healthy_law.stiffness_pa_per_m * stiffness_factor,
            dissipation_s_per_m: dissipation,
        }),
        friction: Friction::None,
        stiffness: StiffnessMap {
            regional_moduli: None,
            multipliers,
        },
        walking,
        sensor: options.sensor,
    }
}
