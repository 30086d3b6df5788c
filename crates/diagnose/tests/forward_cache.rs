//! The fit loop's forward model reuses a contact simulation when only sensor effects change,
//! and gives the pipeline's frame-subset maps.

use stancelab_diagnose::{Forward, Objective};
use stancelab_pipeline::{prepare, ModelConfig, PrepareOptions, SensorBlur};
use stancelab_synth::{synthesize, TruthModel};

#[test]
fn a_sensor_only_change_reuses_the_contact_simulation() {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 3).unwrap();
    let prepared = prepare(&trial, &PrepareOptions::default()).unwrap();
    let objective = Objective::new(&prepared).unwrap();
    let mut model = ModelConfig::default();
    model.effects.sensor_blur = Some(SensorBlur { sigma_cells: 0.8 });
    let forward = Forward::new(&prepared);
    let maps = forward.maps(&model, &objective.fit_frames).unwrap();
    let direct = prepared
        .simulate_frames(&model, &objective.fit_frames)
        .unwrap();
    assert_eq!(maps.frames_pa, direct.frames_pa);
    model.effects.sensor_blur = Some(SensorBlur { sigma_cells: 1.1 });
    forward.maps(&model, &objective.fit_frames).unwrap();
    assert_eq!(forward.simulations(), 1);
}
