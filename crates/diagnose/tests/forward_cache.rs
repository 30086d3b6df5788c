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

#[test]
fn a_fork_starts_from_the_cache_and_its_simulations_join_in_order() {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 3).unwrap();
    let prepared = prepare(&trial, &PrepareOptions::default()).unwrap();
    let objective = Objective::new(&prepared).unwrap();
    let frames = &objective.fit_frames;
    let base = ModelConfig::default();
    let mut softer = ModelConfig::default();
    if let stancelab_core::laws::NormalLaw::Linear(law) = &mut softer.law {
        law.stiffness_pa_per_m *= 0.75;
    }
    assert_ne!(softer, base);
    let forward = Forward::new(&prepared);
    forward.maps(&base, frames).unwrap();
    let fork = forward.fork();
    // The fork sees what was cached before it: no new simulation.
    fork.maps(&base, frames).unwrap();
    assert_eq!(fork.simulations(), 0);
    fork.maps(&softer, frames).unwrap();
    assert_eq!(fork.simulations(), 1);
    // Until joined, the parent neither counts nor sees the fork's simulation.
    assert_eq!(forward.simulations(), 1);
    forward.join(vec![fork]);
    assert_eq!(forward.simulations(), 2);
    forward.maps(&softer, frames).unwrap();
    assert_eq!(forward.simulations(), 2, "the joined simulation is reused");
}
