//! The hidden-effect suite: synthetic trials with one, two or no effect hidden in
//! the truth, diagnosed from the measured trial only; scored against the truth afterwards.
//!
//! Shared by `tests/hidden_effects.rs` (a reduced suite) and `examples/suite.rs` (the full
//! one, whose output is `REPORT.md`).

#![allow(dead_code)]

use stancelab_core::geometry::{OutlineWarp, ReliefMap, Side};

use stancelab_core::laws::{LinearSpringDamper, NeptunePowerLaw, NormalLaw};
use stancelab_diagnose::{diagnose, DiagnoseOptions, Diagnosis, Effect, Forward, Objective};
use stancelab_pipeline::{
    prepare, GeometryOffset, ModelConfig, NonlinearStiffness, PrepareOptions, RegionalMultipliers,
    SensorBlur, SensorSaturation, ThicknessStiffness, ToeFlexion, NONLINEAR_REFERENCE_DEPTH_M,
};
use stancelab_synth::{synthesize_hidden, HiddenEffects, TruthModel};

/// Truth stiffness of every case, Pa/m (the healthy calibration of crates/synth).
pub const K: f64 = 1.0e7;

/// The hidden values (truth) of each effect's main parameter.
pub const DAMPING_S_PER_M: f64 = 1.0;
pub const EXPONENT: f64 = 1.6;
pub const FOREFOOT: f64 = 2.0;
pub const THICKNESS_BETA: f64 = 1.0;
pub const OFFSET_M: [f64; 2] = [0.008, -0.004];
pub const EXTRA_MTP_RAD: f64 = 0.25;
pub const BLUR_SIGMA: f64 = 1.0;
pub const CEILING_PA: f64 = 180e3;

/// One synthetic subject: side, foot length and width (m), body mass (kg), noise seed.
#[derive(Clone, Copy, Debug)]
pub struct Subject {
    pub name: &'static str,
    pub side: Side,
    pub length_m: f64,
    pub width_m: f64,
    pub mass_kg: f64,
    pub seed: u64,
}

/// Three subjects of different foot size and body mass (right feet: a left foot of 68 kg gave
/// no complete stance in the synthetic trial's total load, to be looked at in crates/synth).
pub const SUBJECTS: [Subject; 3] = [
    Subject {
        name: "S1",
        side: Side::Right,
        length_m: 0.284,
        width_m: 0.106,
        mass_kg: 85.5,
        seed: 11,
    },
    Subject {
        name: "S2",
        side: Side::Right,
        length_m: 0.268,
        width_m: 0.100,
        mass_kg: 74.0,
        seed: 22,
    },
    Subject {
        name: "S3",
        side: Side::Right,
        length_m: 0.300,
        width_m: 0.112,
        mass_kg: 97.0,
        seed: 33,
    },
];

/// Noise SDs per cell, Pa.
pub const NOISE_PA: [f64; 2] = [2e3, 6e3];

/// One case: a subject, a noise level and the hidden effects.
#[derive(Clone, Debug)]
pub struct Case {
    pub subject: Subject,
    pub noise_pa: f64,
    pub hidden: Vec<Effect>,
}

/// The truth model, hidden effects and the same truth as a [`ModelConfig`] (for the RMSE the
/// truth itself leaves).
pub fn build(case: &Case) -> (TruthModel, HiddenEffects, ModelConfig) {
    let s = case.subject;
    let mut truth = TruthModel::healthy_default();
    truth.subject.id = format!("{}-{}", s.name, names(&case.hidden));
    truth.foot.side = s.side;
    truth.foot.foot_length_m = s.length_m;
    truth.foot.foot_width_m = s.width_m;
    truth.walking.body_mass_kg = s.mass_kg;
    truth.sensor.noise_sd_pa = case.noise_pa;
    // A device's threshold sits above its noise: 5 kPa (emed-like) or 2.5 noise SDs.
    truth.sensor.threshold_pa = truth.sensor.threshold_pa.max(2.5 * case.noise_pa);
    let mut c = 0.0;
    let mut hidden = HiddenEffects::default();
    let mut model = ModelConfig::default();
    for e in &case.hidden {
        match e {
            Effect::Damping => c = DAMPING_S_PER_M,
            Effect::NonlinearStiffness => {
                model.effects.nonlinear_stiffness = Some(NonlinearStiffness { exponent: EXPONENT });
            }
            Effect::RegionalStiffness => {
                truth.stiffness.multipliers.forefoot = FOREFOOT;
                model.effects.regional_multipliers = Some(RegionalMultipliers {
                    forefoot: FOREFOOT,
                    toes: 1.0,
                });
            }
            Effect::ThicknessStiffness => {
                hidden.thickness_exponent = Some(THICKNESS_BETA);
                model.effects.thickness_stiffness = Some(ThicknessStiffness {
                    exponent: THICKNESS_BETA,
                });
            }
            Effect::GeometryOffset => {
                hidden.geometry_offset = Some([OFFSET_M[0], OFFSET_M[1], 0.0]);
                model.effects.geometry_offset = Some(GeometryOffset {
                    x_m: OFFSET_M[0],
                    y_m: OFFSET_M[1],
                    yaw_rad: 0.0,
                });
            }
            Effect::ToeFlexion => {
                hidden.extra_mtp_rad = Some(EXTRA_MTP_RAD);
                model.effects.toe_flexion = Some(ToeFlexion {
                    extra_mtp_rad: EXTRA_MTP_RAD,
                });
            }
            Effect::SensorBlur => {
                truth.sensor.blur_sigma_cells = Some(BLUR_SIGMA);
                model.effects.sensor_blur = Some(SensorBlur {
                    sigma_cells: BLUR_SIGMA,
                });
            }
            Effect::SensorSaturation => {
                truth.sensor.saturation_pa = Some(CEILING_PA);
                model.effects.sensor_saturation = Some(SensorSaturation {
                    ceiling_pa: CEILING_PA,
                });
            }
        }
    }
    let linear = LinearSpringDamper {
        stiffness_pa_per_m: K,
        dissipation_s_per_m: c,
    };
    model.law = NormalLaw::Linear(linear);
    truth.law = match model.effects.nonlinear_stiffness {
        // The same power law the pipeline builds (crates/pipeline/src/effects.rs).
        Some(n) => {
            let c1 = K * libm::pow(NONLINEAR_REFERENCE_DEPTH_M, 1.0 - n.exponent);
            NormalLaw::Neptune(NeptunePowerLaw {
                c1,
                c2: n.exponent,
                c3: -(c1 * c),
                c4: n.exponent,
                c5: 1.0,
                w_m: 0.0,
                a_pend_m2: 1.0,
            })
        }
        None => NormalLaw::Linear(linear),
    };
    (truth, hidden, model)
}

pub fn names(effects: &[Effect]) -> String {
    if effects.is_empty() {
        "none".to_owned()
    } else {
        effects
            .iter()
            .map(|e| e.name())
            .collect::<Vec<_>>()
            .join("+")
    }
}

/// The relative error of an effect's main parameter in the diagnosis's final model (named
/// effects are refitted together at each step), against its truth.
pub fn parameter_error(effect: Effect, d: &Diagnosis) -> Option<f64> {
    // The final model's values: refitted with every effect named after this one too.
    d.steps.iter().find(|s| s.effect == effect)?;
    let get = |k: &str| {
        d.final_calibration
            .parameters
            .get(&format!("{}.{k}", effect.name()))
            .map(|e| e.value)
    };
    let rel = |fit: f64, truth: f64| ((fit - truth) / truth).abs();
    Some(match effect {
        Effect::Damping => rel(get("dissipation_s_per_m")?, DAMPING_S_PER_M),
        Effect::NonlinearStiffness => rel(get("exponent")?, EXPONENT),
        Effect::RegionalStiffness => rel(get("forefoot_multiplier")?, FOREFOOT),
        Effect::ThicknessStiffness => rel(get("thickness_exponent")?, THICKNESS_BETA),
        Effect::GeometryOffset => {
            let (x, y) = (get("x_m")?, get("y_m")?);
            (libm::hypot(x - OFFSET_M[0], y - OFFSET_M[1])) / libm::hypot(OFFSET_M[0], OFFSET_M[1])
        }
        Effect::ToeFlexion => rel(get("extra_mtp_rad")?, EXTRA_MTP_RAD),
        Effect::SensorBlur => rel(get("sigma_cells")?, BLUR_SIGMA),
        Effect::SensorSaturation => rel(get("ceiling_pa")?, CEILING_PA),
    })
}

/// A diagnosed case.
pub struct Outcome {
    pub case: Case,
    pub diagnosis: Diagnosis,
    /// Held-out RMSE of the truth model through the same pipeline, kPa.
    pub truth_rmse_kpa: f64,
    /// Held-out RMSE over 20-75 % of stance (the foot flat to heel rise) of the base model,
    /// the final model and the truth, kPa.
    pub mid_stance_rmse_kpa: [f64; 3],
    pub seconds: f64,
}

impl Outcome {
    /// Share of the gap between the base fit and the truth's own error that the named
    /// effects closed, on held-out frames.
    pub fn gap_closed(&self) -> f64 {
        let before = self.diagnosis.base.rmse_held_out_kpa;
        let after = self.diagnosis.final_calibration.rmse_held_out_kpa;
        let gap = before - self.truth_rmse_kpa;
        if gap <= 0.0 {
            f64::NAN
        } else {
            (before - after) / gap
        }
    }

    pub fn named(&self) -> Vec<Effect> {
        self.diagnosis.steps.iter().map(|s| s.effect).collect()
    }
}

/// Synthesises, prepares and diagnoses one case (the workflow sees only the trial).
pub fn run(case: &Case, options: &DiagnoseOptions) -> Result<Outcome, String> {
    run_with_relief(case, options, None)
}

/// [`run`] on a truth sole with `relief` added (a foot that is not the parametric one).
pub fn run_with_relief(
    case: &Case,
    options: &DiagnoseOptions,
    relief: Option<&ReliefMap>,
) -> Result<Outcome, String> {
    run_with_shape(case, options, relief, None)
}

/// [`run`] on a truth sole reshaped by `outline` in plan and with `relief` added.
pub fn run_with_shape(
    case: &Case,
    options: &DiagnoseOptions,
    relief: Option<&ReliefMap>,
    outline: Option<&OutlineWarp>,
) -> Result<Outcome, String> {
    let (truth, mut hidden, mut truth_model) = build(case);
    hidden.relief = relief.cloned();
    truth_model.relief = relief.cloned();
    hidden.outline = outline.cloned();
    truth_model.outline = outline.cloned();
    let s = synthesize_hidden(&truth, &hidden, case.subject.seed)
        .map_err(|e| format!("synthesis: {e}"))?;
    // At 6 kPa the noise over the threshold keeps the total load above the stance detector's
    // off level around the stance, so no stance counts as complete: take the first one.
    let prepared = prepare(&s.trial, &PrepareOptions::default())
        .or_else(|_| {
            prepare(
                &s.trial,
                &PrepareOptions {
                    stance: Some(0),
                    ..PrepareOptions::default()
                },
            )
        })
        .map_err(|e| format!("prepare: {e}"))?;
    let started = std::time::Instant::now();
    let diagnosis = diagnose(&prepared, &ModelConfig::default(), options)
        .map_err(|e| format!("diagnose: {e}"))?;
    let seconds = started.elapsed().as_secs_f64();
    let objective = Objective::new(&prepared)
        .map_err(|e| e.to_string())?
        .with_noise(diagnosis.base.noise_sd_kpa * 1e3);
    let forward = Forward::new(&prepared);
    let maps = forward
        .maps(&truth_model, &objective.held_frames)
        .map_err(|e| e.to_string())?;
    let truth_rmse_kpa = objective.rmse_kpa(prepared.measured(), &maps, &objective.held_frames);
    let (first, len) = (
        prepared.stance().first,
        prepared.stance().end - prepared.stance().first,
    );
    let mid: Vec<usize> = objective
        .held_frames
        .iter()
        .copied()
        .filter(|f| (0.2..0.75).contains(&((f - first) as f64 / len as f64)))
        .collect();
    let mut mid_stance_rmse_kpa = [0.0; 3];
    for (slot, model) in mid_stance_rmse_kpa.iter_mut().zip([
        &diagnosis.base.model,
        &diagnosis.final_calibration.model,
        &truth_model,
    ]) {
        let maps = forward.maps(model, &mid).map_err(|e| e.to_string())?;
        *slot = objective.rmse_kpa(prepared.measured(), &maps, &mid);
    }
    Ok(Outcome {
        case: case.clone(),
        diagnosis,
        truth_rmse_kpa,
        mid_stance_rmse_kpa,
        seconds,
    })
}

/// Every case of the full suite: each effect in each subject at each noise level, the null
/// trials, and two-effect trials.
pub fn full_suite() -> Vec<Case> {
    let mut cases = Vec::new();
    for subject in SUBJECTS {
        for noise_pa in NOISE_PA {
            cases.push(Case {
                subject,
                noise_pa,
                hidden: vec![],
            });
            for e in Effect::ALL {
                cases.push(Case {
                    subject,
                    noise_pa,
                    hidden: vec![e],
                });
            }
        }
        for pair in [
            [Effect::Damping, Effect::SensorBlur],
            [Effect::RegionalStiffness, Effect::GeometryOffset],
        ] {
            cases.push(Case {
                subject,
                noise_pa: NOISE_PA[0],
                hidden: pair.to_vec(),
            });
        }
    }
    cases
}
