//! The resampled naming rule ([`NamingRule::Resampled`]): nothing named on a null trial, the
//! hidden effect named on a clear case, and `unexplained` for a misfit outside the catalogue.

mod suite;

use stancelab_diagnose::{diagnose, DiagnoseOptions, Effect, NamingRule};
use stancelab_pipeline::{prepare, ModelConfig, PrepareOptions};
use stancelab_synth::synthesize_hidden;

fn options() -> DiagnoseOptions {
    DiagnoseOptions {
        naming: NamingRule::Resampled,
        ..DiagnoseOptions::default()
    }
}

fn case(hidden: Vec<Effect>) -> suite::Case {
    suite::Case {
        subject: suite::SUBJECTS[0],
        noise_pa: suite::NOISE_PA[0],
        hidden,
    }
}

/// Noise alone: nothing named, no `unexplained`, and the floor estimated from the measured
/// maps is within 25 % of the truth model's own held-out RMSE (the floor a perfect model
/// leaves).
#[test]
fn null_trial_names_nothing() {
    let o = suite::run(&case(vec![]), &options()).unwrap();
    let d = &o.diagnosis;
    assert!(d.steps.is_empty(), "named {:?}", o.named());
    assert!(d.unexplained.is_none(), "{:?}", d.unexplained);
    assert!(d.no_missing_effect);
    let ratio = d.data_noise.floor_kpa / o.truth_rmse_kpa;
    assert!(
        (0.75..1.25).contains(&ratio),
        "floor {} vs truth {}",
        d.data_noise.floor_kpa,
        o.truth_rmse_kpa
    );
    // The noise SD from the maps alone: within 20 % of the generator's 2 kPa.
    assert!(
        (d.data_noise.sd_kpa / 2.0 - 1.0).abs() < 0.2,
        "{:?}",
        d.data_noise
    );
}

/// A hidden sensor blur is named first, significant (p < 0.05 over the held-out blocks), and
/// the residual left is at the floor (no `unexplained`).
#[test]
fn clear_blur_is_named() {
    let o = suite::run(&case(vec![Effect::SensorBlur]), &options()).unwrap();
    assert_eq!(
        o.named().first(),
        Some(&Effect::SensorBlur),
        "named {:?}",
        o.named()
    );
    let step = &o.diagnosis.steps[0];
    let refit = step
        .evidence
        .refits
        .iter()
        .find(|r| r.effect == Effect::SensorBlur)
        .unwrap();
    assert!(
        refit.p_value < 0.05 && refit.explained_share >= 0.5,
        "{refit:?}"
    );
    assert!(
        o.diagnosis.unexplained.is_none(),
        "{:?}",
        o.diagnosis.unexplained
    );
    let err = suite::parameter_error(Effect::SensorBlur, &o.diagnosis).unwrap();
    assert!(err < 0.15, "sigma error {err}");
}

/// A misfit no catalogue effect makes: every third sensor column of the plate reads 1.6 times
/// the load (a miscalibrated stripe pattern), on a trial with no hidden effect. Nothing in the
/// catalogue explains it, so the result is `unexplained`, well above the floor, and
/// `no_missing_effect` is false.
#[test]
fn striped_sensor_is_unexplained() {
    let c = case(vec![]);
    let (truth, hidden, _) = suite::build(&c);
    let mut s = synthesize_hidden(&truth, &hidden, c.subject.seed).unwrap();
    for p in &mut s.trial.pressure {
        let (rows, cols) = (p.rows, p.cols);
        for (k, v) in p.frames_pa.iter_mut().enumerate() {
            let col = (k % (rows * cols)) % cols;
            if col % 3 == 0 {
                *v *= 1.6;
            }
        }
    }
    let prepared = prepare(&s.trial, &PrepareOptions::default()).unwrap();
    let d = diagnose(&prepared, &ModelConfig::default(), &options()).unwrap();
    let u = d.unexplained.as_ref().unwrap_or_else(|| {
        panic!(
            "named {:?}, final {} kPa, floor {} kPa",
            d.steps.iter().map(|s| s.effect).collect::<Vec<_>>(),
            d.final_calibration.rmse_held_out_kpa,
            d.data_noise.floor_kpa
        )
    });
    eprintln!(
        "named {:?}; {}",
        d.steps.iter().map(|s| s.effect).collect::<Vec<_>>(),
        u.summary
    );
    assert!(u.ratio_to_floor > 2.0, "{u:?}");
    assert!(!d.no_missing_effect);
    assert!(!u.summary.is_empty() && u.stance_percent[1] > u.stance_percent[0]);
}
