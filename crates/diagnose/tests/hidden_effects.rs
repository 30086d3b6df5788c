//! The reduced hidden-effect suite (the full one is `examples/suite.rs`, output in REPORT.md):
//! a null trial and two single-effect trials of subject S1 at 2 kPa noise.

mod suite;

use stancelab_diagnose::{DiagnoseOptions, Effect};

fn case(hidden: Vec<Effect>) -> suite::Case {
    suite::Case {
        subject: suite::SUBJECTS[0],
        noise_pa: suite::NOISE_PA[0],
        hidden,
    }
}

/// Noise alone is not reported: no effect named, because the held-out error is within 1.25 x
/// the noise floor (the few small clusters left are the sensor threshold at the footprint's
/// edge, where the simulation's sub-threshold values are read as 0 but noise is not).
#[test]
fn null_trial_has_no_missing_effect() {
    let o = suite::run(&case(vec![]), &DiagnoseOptions::default()).unwrap();
    assert!(o.diagnosis.no_missing_effect, "named {:?}", o.named());
    let d = &o.diagnosis;
    assert!(
        d.base.rmse_held_out_kpa <= 1.25 * d.stop.noise_floor_kpa,
        "{} vs floor {}",
        d.base.rmse_held_out_kpa,
        d.stop.noise_floor_kpa
    );
    assert!(d.stop.candidates.is_empty());
}

/// Hidden damping is named first, with c within 15 % of the truth, and the
/// held-out gap to the truth model closes by at least 80 %.
#[test]
fn hidden_damping_is_named() {
    let o = suite::run(&case(vec![Effect::Damping]), &DiagnoseOptions::default()).unwrap();
    assert_eq!(
        o.named().first(),
        Some(&Effect::Damping),
        "named {:?}",
        o.named()
    );
    let err = suite::parameter_error(Effect::Damping, &o.diagnosis).unwrap();
    assert!(err < 0.15, "c error {err}");
    assert!(o.gap_closed() >= 0.8, "gap closed {}", o.gap_closed());
}

/// A hidden sensor blur is named (only sensor post-processing: cheap to refit), sigma within
/// 15 %.
#[test]
fn hidden_blur_is_named() {
    let o = suite::run(&case(vec![Effect::SensorBlur]), &DiagnoseOptions::default()).unwrap();
    assert_eq!(
        o.named().first(),
        Some(&Effect::SensorBlur),
        "named {:?}",
        o.named()
    );
    let err = suite::parameter_error(Effect::SensorBlur, &o.diagnosis).unwrap();
    assert!(err < 0.15, "sigma error {err}");
}
