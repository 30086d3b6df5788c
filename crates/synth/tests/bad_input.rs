//! Bad truth, sensor or cohort parameters are typed errors naming the parameter, never panics.

use stancelab_core::laws::{NeptunePowerLaw, NormalLaw, RegionalModuli};
use stancelab_synth::{generate_cohort, synthesize, CohortOptions, SynthError, TruthModel};

fn parameter_name(model: &TruthModel) -> String {
    match synthesize(model, 0) {
        Err(SynthError::Parameter { name, .. }) => name.to_owned(),
        Err(other) => format!("other error: {other}"),
        Ok(_) => "accepted".to_owned(),
    }
}

/// A parameter's expected name and how to spoil it.
type Case = (&'static str, fn(&mut TruthModel));

#[test]
fn bad_sensor_and_walking_parameters_are_named() {
    let cases: [Case; 7] = [
        ("sensor.rate_hz", |m| m.sensor.rate_hz = f64::NAN),
        ("sensor.rate_hz", |m| m.sensor.rate_hz = 1e6),
        ("sensor.noise_sd_pa", |m| m.sensor.noise_sd_pa = -1.0),
        ("sensor.saturation_pa", |m| {
            m.sensor.saturation_pa = Some(1.0)
        }),
        ("sensor.blur_sigma_cells", |m| {
            m.sensor.blur_sigma_cells = Some(0.0)
        }),
        ("walking.duration_s", |m| {
            m.walking.duration_s = f64::INFINITY
        }),
        ("walking.frames", |m| m.walking.frames = 1),
    ];
    for (name, spoil) in cases {
        let mut model = TruthModel::healthy_default();
        spoil(&mut model);
        assert_eq!(parameter_name(&model), name);
    }
}

#[test]
fn a_grid_too_large_and_a_bad_foot_are_errors() {
    let mut model = TruthModel::healthy_default();
    model.sensor.grid.rows = 1 << 20;
    model.sensor.grid.cols = 1 << 20;
    assert!(matches!(synthesize(&model, 0), Err(SynthError::Raster(_))));
    let mut model = TruthModel::healthy_default();
    model.foot.foot_length_m = 2.8; // centimetres read as metres
    assert!(matches!(synthesize(&model, 0), Err(SynthError::Input(_))));
}

#[test]
fn stiffness_maps_that_do_not_fit_the_law_are_refused() {
    let mut model = TruthModel::healthy_default();
    model.stiffness.multipliers.forefoot = 0.0;
    assert_eq!(parameter_name(&model), "stiffness.multipliers");
    let mut model = TruthModel::healthy_default();
    model.law = NormalLaw::Neptune(NeptunePowerLaw::default());
    model.stiffness.regional_moduli = Some(RegionalModuli::default());
    assert_eq!(parameter_name(&model), "stiffness.regional_moduli");
}

#[test]
fn bad_cohort_options_are_refused() {
    let empty = CohortOptions {
        healthy: 0,
        diabetic: 0,
        ..CohortOptions::default()
    };
    assert!(matches!(
        generate_cohort(&empty, 1),
        Err(SynthError::Parameter { .. })
    ));
    let reversed = CohortOptions {
        duration_s: (0.8, 0.6),
        ..CohortOptions::default()
    };
    assert!(matches!(
        generate_cohort(&reversed, 1),
        Err(SynthError::Parameter { .. })
    ));
}
