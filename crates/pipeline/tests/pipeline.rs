//! The pipeline on a synthetic trial with known truth: the truth's own model reproduces the
//! measured maps, the rasterised maps keep the simulated load, and bad requests are typed
//! errors.

use stancelab_core::laws::{NeptunePowerLaw, NormalLaw};
use stancelab_pipeline::{
    prepare, Drive, ModelConfig, PipelineError, PrepareOptions, Registration,
};
use stancelab_synth::{synthesize, TruthModel};
use stancelab_trial::Trial;

fn synthetic() -> (Trial, ModelConfig) {
    let truth = TruthModel::healthy_default();
    let (trial, _) = synthesize(&truth, 3).expect("default synthetic trial");
    let model = ModelConfig {
        law: truth.law,
        ..ModelConfig::default()
    };
    (trial, model)
}

#[test]
fn the_truth_model_reproduces_the_measured_maps() {
    let (trial, model) = synthetic();
    let prepared = prepare(&trial, &PrepareOptions::default()).unwrap();
    assert_eq!(prepared.drive(), Drive::ForcePlate);
    assert_eq!(prepared.registration(), Registration::Markers);
    assert_eq!(prepared.times_s().len(), prepared.measured().frame_count());
    let sim = prepared.simulate(&model).unwrap();
    assert_eq!(
        sim.simulated.frames_pa.len(),
        prepared.measured().frames_pa.len()
    );

    // Rasterising keeps the load, and maps are interpolated linearly in time: on every
    // measured frame inside the simulated span, the map's total equals the solver's vertical
    // force interpolated to that time. The sensor grid covers the foot, so only f64 rounding
    // separates them (1e-9 relative).
    let cell_area = prepared.measured().row_pitch_m * prepared.measured().col_pitch_m;
    let t = &sim.result.t_s;
    let mut checked = 0;
    for (f, &time) in prepared.times_s().iter().enumerate() {
        let j = t.partition_point(|&x| x <= time);
        if j == 0 || j >= t.len() {
            continue;
        }
        let w = (time - t[j - 1]) / (t[j] - t[j - 1]);
        let fz =
            (1.0 - w) * sim.result.frames[j - 1].force_n.z + w * sim.result.frames[j].force_n.z;
        let map_force: f64 = sim.simulated.frame(f).unwrap().iter().sum::<f64>() * cell_area;
        assert!(
            (map_force - fz).abs() <= 1e-9 * fz.abs().max(1.0),
            "frame {f}: map {map_force} N vs solver {fz} N"
        );
        checked += 1;
    }
    assert!(
        checked > 40,
        "only {checked} measured frames inside the simulated span"
    );

    // Seed 000 metrics: the same law on the same loads reproduces the whole-foot peaks within
    // the sensor's noise (see crates/cli/tests/compare_and_study.rs for the 2 % budget).
    let cmp = prepared.compare(&sim).unwrap();
    let worst = cmp
        .instants
        .iter()
        .filter(|m| m.area == stancelab_compare::Area::Foot)
        .filter_map(|m| m.peak_error_pct)
        .map(f64::abs)
        .fold(0.0, f64::max);
    assert!(worst < 2.0, "whole-foot peak error {worst} %");

    // A model change only needs simulate: a Neptune law gives different maps on the same
    // preparation.
    let neptune = ModelConfig {
        law: NormalLaw::Neptune(NeptunePowerLaw::default()),
        ..ModelConfig::default()
    };
    let other = prepared.simulate(&neptune).unwrap();
    let diff: f64 = other
        .simulated
        .frames_pa
        .iter()
        .zip(&sim.simulated.frames_pa)
        .map(|(a, b)| (a - b).abs())
        .sum();
    assert!(diff > 0.0);
}

#[test]
fn bad_requests_are_typed_errors() {
    let (trial, _) = synthetic();
    let found = prepare(&trial, &PrepareOptions::default())
        .unwrap()
        .stances()
        .len();
    let err = prepare(
        &trial,
        &PrepareOptions {
            stance: Some(found),
            ..PrepareOptions::default()
        },
    )
    .unwrap_err();
    assert!(matches!(err, PipelineError::StanceIndex { requested, .. } if requested == found));

    let mut empty = trial.clone();
    empty.pressure.clear();
    let err = prepare(&empty, &PrepareOptions::default()).unwrap_err();
    assert!(matches!(err, PipelineError::NoPressure), "{err}");

    let prepared = prepare(&trial, &PrepareOptions::default()).unwrap();
    let regional_neptune = ModelConfig {
        law: NormalLaw::Neptune(NeptunePowerLaw::default()),
        regional_stiffness: true,
        ..ModelConfig::default()
    };
    let err = prepared.simulate(&regional_neptune).unwrap_err();
    assert!(err.to_string().contains("linear"), "{err}");

    // A bad law parameter is the law's own message, with the stage.
    let negative: ModelConfig = serde_json::from_str(
        r#"{"law": {"kind": "linear", "stiffness_pa_per_m": -1, "dissipation_s_per_m": 0}}"#,
    )
    .unwrap();
    let err = prepared.simulate(&negative).unwrap_err();
    assert!(err.to_string().starts_with("contact model: "), "{err}");
}

#[test]
fn model_json_takes_defaults_and_refuses_unknown_fields() {
    let model: ModelConfig = serde_json::from_str("{}").unwrap();
    assert_eq!(model, ModelConfig::default());
    assert_eq!(model.name(), "dem");
    let err = serde_json::from_str::<ModelConfig>(r#"{"stifness": 1}"#).unwrap_err();
    assert!(
        err.to_string().contains("unknown field `stifness`"),
        "{err}"
    );
    let back: ModelConfig = serde_json::from_str(&serde_json::to_string(&model).unwrap()).unwrap();
    assert_eq!(back, model);
}

#[test]
fn the_drive_can_be_chosen() {
    let (trial, model) = synthetic();
    let pressure = PrepareOptions {
        drive: Some(Drive::Pressure),
        ..PrepareOptions::default()
    };
    let by_maps = prepare(&trial, &pressure).unwrap();
    assert_eq!(by_maps.drive(), Drive::Pressure);
    // Driven by the measured maps' total load: the simulated load follows it within the
    // sensor's noise and threshold losses (5 % of the peak force).
    let sim = by_maps.simulate(&model).unwrap();
    let cmp = by_maps.compare(&sim).unwrap();
    assert!(
        cmp.vertical_force_rmse_pct < 5.0,
        "{}",
        cmp.vertical_force_rmse_pct
    );

    let mut no_plate = trial.clone();
    no_plate.force_plates.clear();
    let plate = PrepareOptions {
        drive: Some(Drive::ForcePlate),
        ..PrepareOptions::default()
    };
    let err = prepare(&no_plate, &plate).unwrap_err();
    assert!(matches!(err, PipelineError::NoForcePlate { .. }), "{err}");
    assert!(err.to_string().contains("pressure maps instead"), "{err}");
}
