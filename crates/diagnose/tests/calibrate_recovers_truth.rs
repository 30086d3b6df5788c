//! Calibration on a synthetic trial whose truth is known: seed 000 eq. 1 with k = 1e7 Pa/m and
//! c = 1 s/m under 2 kPa sensor noise.

use stancelab_diagnose::{calibrate, CalibrateOptions, Effect};
use stancelab_pipeline::{prepare, ModelConfig, PrepareOptions, PreparedTrial};
use stancelab_synth::{synthesize, TruthModel};

fn trial() -> PreparedTrial {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 7).unwrap();
    prepare(&trial, &PrepareOptions::default()).unwrap()
}

/// With damping fitted, k and c come back within 2 % and 5 %: the model is the truth's own and
/// the sole is the same mesh, so only the noise (2 kPa per cell, ~2e4 residuals) and the
/// optimiser's stopping rule (1e-3 relative drop of S) limit the estimate. The standard errors
/// are positive and far below those margins (they assume independent residuals).
#[test]
fn stiffness_and_damping_come_back() {
    let prepared = trial();
    let c = calibrate(
        &prepared,
        &ModelConfig::default(),
        &[Effect::Damping],
        &CalibrateOptions::default(),
    )
    .unwrap();
    let k = c.parameters["stiffness_pa_per_m"];
    let damping = c.parameters["damping.dissipation_s_per_m"];
    assert!((k.value / 1e7 - 1.0).abs() < 0.02, "k = {}", k.value);
    assert!((damping.value - 1.0).abs() < 0.05, "c = {}", damping.value);
    assert!(k.standard_error > 0.0 && k.standard_error < 0.02 * k.value);
    assert!(damping.standard_error > 0.0 && damping.standard_error < 0.05);
    // Held-out error at the noise floor: below the 2 kPa noise SD (many support cells read 0
    // in both maps), and no worse than 1.2 x the fitted frames' (no over-fitting with 2 unknowns).
    assert!(
        c.rmse_held_out_kpa < 2.0,
        "held out {}",
        c.rmse_held_out_kpa
    );
    assert!(c.rmse_held_out_kpa < 1.2 * c.rmse_fit_kpa.max(0.5));
}

/// Without damping the same trial fits k only, and the held-out error is at least 50 % higher:
/// the missing dissipation is visible in the maps of a load-driven stance.
#[test]
fn leaving_damping_out_costs_error() {
    let prepared = trial();
    let opts = CalibrateOptions::default();
    let without = calibrate(&prepared, &ModelConfig::default(), &[], &opts).unwrap();
    let with = calibrate(
        &prepared,
        &ModelConfig::default(),
        &[Effect::Damping],
        &opts,
    )
    .unwrap();
    assert!(
        without.rmse_held_out_kpa > 1.5 * with.rmse_held_out_kpa,
        "{} vs {}",
        without.rmse_held_out_kpa,
        with.rmse_held_out_kpa
    );
    assert_eq!(without.parameters.len(), 1);
}
