//! The two ways a model becomes maps agree, and a sole change keeps the prepared trial
//! consistent: a frame subset gives the full simulation's maps at those frames, and a new sole
//! brings its own elements and start poses.

use stancelab_core::geometry::{Side, SoleMesh, SoleParams};
use stancelab_core::laws::{LinearSpringDamper, NormalLaw};
use stancelab_pipeline::{
    prepare, GeometryOffset, ModelConfig, PipelineError, PrepareOptions, PreparedTrial, SensorBlur,
};
use stancelab_synth::{synthesize, TruthModel};

fn prepared() -> PreparedTrial {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 3).unwrap();
    prepare(&trial, &PrepareOptions::default()).unwrap()
}

/// Every requested frame agrees to 1e-9 of the largest simulated pressure (the element forces
/// are the solver's to rounding: same depth, same backward-difference rate), with damping (the
/// rate path), a geometry offset (the load path) and a blur (the sensor path) on; the frames
/// not asked for are zero.
#[test]
fn a_frame_subset_gives_the_full_simulation_at_those_frames() {
    let prepared = prepared();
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
    let stance = prepared.stance();
    let frames: Vec<usize> = (stance.first..stance.end).step_by(3).collect();
    let full = prepared.simulate(&model).unwrap().simulated;
    let subset = prepared.simulate_frames(&model, &frames).unwrap();
    let cells = prepared.measured().rows * prepared.measured().cols;
    let peak = full.frames_pa.iter().copied().fold(0.0, f64::max);
    assert!(peak > 1e5, "peak {peak}");
    let mut worst = 0.0f64;
    for (f, (a, b)) in full
        .frames_pa
        .chunks_exact(cells)
        .zip(subset.frames_pa.chunks_exact(cells))
        .enumerate()
    {
        if frames.contains(&f) {
            worst = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(worst, f64::max);
        } else {
            assert!(b.iter().all(|v| *v == 0.0), "frame {f} not asked for");
        }
    }
    assert!(worst < 1e-9 * peak, "worst difference {worst} Pa of {peak}");
}

/// The same sole again changes nothing; a refined sole brings its own elements and start
/// poses (its landmarks move with the mesh); a sole of the other foot is refused.
#[test]
fn a_new_sole_brings_its_own_elements_and_start_poses() {
    let prepared = prepared();
    let params = prepared.sole().params.clone();
    let same = prepared
        .with_sole(SoleMesh::generate(&params).unwrap())
        .unwrap();
    assert_eq!(same.loads(), prepared.loads());
    assert_eq!(same.elements().len(), prepared.elements().len());

    let refined = prepared
        .with_sole(SoleMesh::generate(&params.clone().refined(0.6)).unwrap())
        .unwrap();
    assert_eq!(refined.elements().len(), refined.sole().mesh.len());
    assert!(refined.elements().len() < prepared.elements().len());
    let moved = refined
        .loads()
        .iter()
        .zip(prepared.loads())
        .any(|(a, b)| a.start != b.start);
    assert!(moved, "start poses follow the refined sole's landmarks");
    assert!(refined.simulate(&ModelConfig::default()).is_ok());

    let other = SoleParams::new(
        match prepared.side() {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        },
        params.foot_length_m,
        params.foot_width_m,
    );
    let err = prepared
        .with_sole(SoleMesh::generate(&other).unwrap())
        .unwrap_err();
    assert!(matches!(err, PipelineError::Model { .. }), "{err}");
}
