//! Footprints and the prepared frames: a long recording of one stance is prepared from that
//! stance's frames only and compares as the stance alone does; two feet on one plate are two
//! footprints, each with its side, its own cells and its own comparison.

use stancelab_pipeline::{
    footprint_summaries, prepare, ModelConfig, PipelineError, PrepareOptions, SideSource,
};
use stancelab_synth::{
    lengthen_recording, synthesize, two_step_walkway, HiddenEffects, TruthModel,
};
use stancelab_trial::{Side, Trial};

/// A short synthetic stance (40 simulated frames) of the default healthy subject.
fn model() -> TruthModel {
    let mut truth = TruthModel::healthy_default();
    truth.walking.frames = 40;
    truth
}

fn stance_alone() -> Trial {
    synthesize(&model(), 5).expect("synthetic trial").0
}

#[test]
fn a_long_recording_is_prepared_from_its_stance_frames_only() {
    let alone = stance_alone();
    let frames = alone.pressure[0].frame_count();
    let long = lengthen_recording(&alone, 3000, 6000).unwrap();
    let options = PrepareOptions::default();
    let (short, prepared) = (
        prepare(&alone, &options).unwrap(),
        prepare(&long, &options).unwrap(),
    );
    // The maps, times and loads hold the stance and at most 3 frames either side, however
    // long the recording: the same count as the stance alone.
    let stance = prepared.stances()[prepared.stance_index()];
    let held = prepared.measured().frame_count();
    assert!(
        held <= stance.len() + 6,
        "{held} frames held for a {}-frame stance",
        stance.len()
    );
    assert_eq!(held, short.measured().frame_count());
    assert_eq!(
        prepared.measured().frames_pa.len(),
        held * prepared.measured().cells()
    );
    assert_eq!(prepared.times_s().len(), held);
    assert!(
        prepared.loads().len() < 2 * held + 10,
        "{} loads",
        prepared.loads().len()
    );
    // Frames count from the window: recording frame = first_frame + prepared frame.
    assert_eq!(
        prepared.first_frame() + prepared.stance().first,
        stance.first
    );
    assert_eq!(stance.first, short.stances()[0].first + 3000);
    assert!(frames < 6000);
    // The same frames give the same comparison (same arithmetic: exactly equal).
    let model = ModelConfig::default();
    let a = short.compare(&short.simulate(&model).unwrap()).unwrap();
    let b = prepared
        .compare(&prepared.simulate(&model).unwrap())
        .unwrap();
    assert_eq!(a.instants, b.instants);
    assert_eq!(a.vertical_force_rmse_n, b.vertical_force_rmse_n);
}

#[test]
fn a_stance_above_the_host_limit_is_refused_with_the_frames_it_can_take() {
    let trial = stance_alone();
    let cells = trial.pressure[0].cells();
    let options = PrepareOptions {
        max_prepared_values: Some(10 * cells),
        ..PrepareOptions::default()
    };
    match prepare(&trial, &options) {
        Err(PipelineError::TooLarge {
            cells: c,
            max_frames,
            ..
        }) => assert_eq!((c, max_frames), (cells, 10)),
        other => panic!("expected TooLarge, got {other:?}"),
    }
}

#[test]
fn two_feet_on_one_plate_are_two_footprints_each_with_its_side_and_cells() {
    let (trial, _) = two_step_walkway(&model(), &HiddenEffects::default(), 7).unwrap();
    let feet = footprint_summaries(&trial);
    assert_eq!(feet.len(), 2, "{feet:?}");
    assert_eq!(
        feet.iter().map(|f| f.side).collect::<Vec<_>>(),
        [Side::Right, Side::Left]
    );
    assert!(feet
        .iter()
        .all(|f| f.shared_plate && f.side_from == SideSource::Footprint));
    // The left foot lands later, further along and further left (higher rows) on the plate.
    assert!(feet[1].stance.first > feet[0].stance.first);
    assert!(feet[1].cols[0] > feet[0].cols[0] && feet[1].rows[0] >= feet[0].rows[1]);
    // Their stances overlap: both feet are on the plate in those frames.
    assert!(feet[1].stance.first < feet[0].stance.end);

    let model = ModelConfig::default();
    for (index, foot) in feet.iter().enumerate() {
        let options = PrepareOptions {
            stance: Some(index),
            ..PrepareOptions::default()
        };
        let prepared =
            prepare(&trial, &options).unwrap_or_else(|e| panic!("footprint {index}: {e}"));
        assert_eq!(prepared.side(), foot.side);
        // Only this foot's cells carry load; the other foot's are masked out.
        let region = prepared.footprints()[index].region.as_ref().unwrap();
        let m = prepared.measured();
        for f in 0..m.frame_count() {
            let frame = m.frame(f).unwrap();
            assert!(frame
                .iter()
                .zip(&region.cells)
                .all(|(&p, &inside)| inside || p == 0.0));
        }
        // A foot's size (the footprint's) is one foot's, not the plate's two.
        let dims = prepared.dims();
        assert!(
            (0.2..0.34).contains(&dims.length_m) && (0.07..0.15).contains(&dims.width_m),
            "{dims:?}"
        );
        let comparison = prepared
            .compare(&prepared.simulate(&model).unwrap())
            .unwrap();
        assert!(
            comparison.vertical_force_rmse_pct < 5.0,
            "footprint {index}: {}",
            comparison.vertical_force_rmse_pct
        );
    }
}
