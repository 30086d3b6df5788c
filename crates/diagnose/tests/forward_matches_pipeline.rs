//! The fit loop's forward model (only the needed frames rasterised, element forces recomputed
//! from the solved kinematics) gives the pipeline's own simulated maps.

use stancelab_core::laws::{LinearSpringDamper, NormalLaw};
use stancelab_diagnose::{Forward, Objective};
use stancelab_pipeline::{prepare, GeometryOffset, ModelConfig, PrepareOptions, SensorBlur};
use stancelab_synth::{synthesize, TruthModel};

/// Every fitted frame agrees to 1e-9 of the largest simulated pressure (the forces are the
/// solver's to rounding: same depth, same backward-difference rate), with damping (the rate
/// path), a geometry offset (the load path) and a blur (the sensor path) on.
#[test]
fn fit_frames_equal_the_pipeline_simulation() {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 3).unwrap();
    let prepared = prepare(&trial, &PrepareOptions::default()).unwrap();
    let mut model = ModelConfig {
        law: NormalLaw::Linear(LinearSpringDamper {
            stiffness_pa_per_m: 1.2e7,
            dissipation_s_per_m: 1.5,
        }),
        ..ModelConfig::default()
    };
    model.effects.geometry_offset = Some(GeometryOffset {
        x_m: 0.004,
        y_m: -0.002,
        yaw_rad: 0.02,
    });
    model.effects.sensor_blur = Some(SensorBlur { sigma_cells: 0.8 });
    let objective = Objective::new(&prepared).unwrap();
    let pipeline = prepared.simulate(&model).unwrap().simulated;
    let forward = Forward::new(&prepared);
    let ours = forward.maps(&model, &objective.fit_frames).unwrap();
    let cells = prepared.measured.rows * prepared.measured.cols;
    let peak = pipeline.frames_pa.iter().copied().fold(0.0, f64::max);
    assert!(peak > 1e5, "peak {peak}");
    let mut worst = 0.0f64;
    for &f in &objective.fit_frames {
        let a = &pipeline.frames_pa[f * cells..(f + 1) * cells];
        let b = &ours.frames_pa[f * cells..(f + 1) * cells];
        worst = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(worst, f64::max);
    }
    assert!(worst < 1e-9 * peak, "worst difference {worst} Pa of {peak}");
    // The sensor-only change reuses the contact simulation.
    model.effects.sensor_blur = Some(SensorBlur { sigma_cells: 1.1 });
    forward.maps(&model, &objective.fit_frames).unwrap();
    assert_eq!(forward.simulations(), 1);
}
