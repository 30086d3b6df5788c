//! A model's personal outline reaches the simulation: the identity warp changes nothing, a
//! narrower forefoot narrows the simulated forefoot contact while the load is still carried in
//! full, bad outlines are refused with the model error, and the model's JSON carries the
//! outline only when there is one.

use stancelab_core::geometry::OutlineWarp;
use stancelab_pipeline::{prepare, ModelConfig, PipelineError, PrepareOptions, PreparedTrial};
use stancelab_synth::{synthesize, TruthModel};

fn prepared() -> PreparedTrial {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 3).unwrap();
    prepare(&trial, &PrepareOptions::default()).unwrap()
}

/// The forefoot (55-85 % of the length) `scale` times as wide, the rest as it is.
fn forefoot(prepared: &PreparedTrial, scale: f64) -> OutlineWarp {
    let l = prepared.sole().params.foot_length_m;
    OutlineWarp {
        along_from_m: Vec::new(),
        along_to_m: Vec::new(),
        stations_m: [0.0, 0.45, 0.6, 0.8, 0.95].iter().map(|u| u * l).collect(),
        shift_m: vec![0.0; 5],
        scale: vec![1.0, 1.0, scale, scale, 1.0],
    }
}

/// Loaded cells of the peak map whose foot-frame x lies within 60-80 % of the foot's length.
fn forefoot_cells(prepared: &PreparedTrial, frames_pa: &[f64]) -> usize {
    let m = prepared.measured();
    let cells = m.rows * m.cols;
    let l = prepared.dims().length_m;
    let s = prepared.stance();
    (0..cells)
        .filter(|&c| {
            let x = prepared.frame().to_foot(m.cell_centre_m(c)).x / l;
            (0.6..0.8).contains(&x) && (s.first..s.end).any(|f| frames_pa[f * cells + c] > 5e3)
        })
        .count()
}

#[test]
fn a_narrower_forefoot_narrows_the_simulated_forefoot_and_keeps_the_load() {
    let prepared = prepared();
    let generic = ModelConfig::default();
    let same = ModelConfig {
        outline: Some(OutlineWarp::identity(vec![0.0, 0.25])),
        ..ModelConfig::default()
    };
    let narrow = ModelConfig {
        outline: Some(forefoot(&prepared, 0.8)),
        ..ModelConfig::default()
    };
    let a = prepared.simulate(&generic).unwrap();
    assert_eq!(
        prepared.simulate(&same).unwrap().simulated.frames_pa,
        a.simulated.frames_pa,
        "the identity warp changes nothing"
    );
    let b = prepared.simulate(&narrow).unwrap();
    for (fa, fb) in a.result.frames.iter().zip(&b.result.frames) {
        let (x, y) = (fa.force_n.z, fb.force_n.z);
        assert!((x - y).abs() <= 0.01 * x.abs().max(100.0), "{x} vs {y}");
    }
    let (wide, thin) = (
        forefoot_cells(&prepared, &a.simulated.frames_pa),
        forefoot_cells(&prepared, &b.simulated.frames_pa),
    );
    // A fifth narrower: at least a tenth fewer loaded forefoot cells.
    assert!(
        (thin as f64) < 0.9 * wide as f64,
        "{thin} vs {wide} forefoot cells"
    );
}

#[test]
fn bad_outlines_are_refused_and_json_carries_only_a_real_one() {
    let prepared = prepared();
    let mut warp = forefoot(&prepared, 0.8);
    warp.scale[2] = 3.0;
    let bad = ModelConfig {
        outline: Some(warp),
        ..ModelConfig::default()
    };
    match prepared.simulate(&bad) {
        Err(PipelineError::Model { reason }) => assert!(reason.contains("outline"), "{reason}"),
        other => panic!("expected a model error, got {:?}", other.map(|_| ())),
    }
    let json = serde_json::to_string(&ModelConfig::default()).unwrap();
    assert!(!json.contains("outline"), "{json}");
    let with = ModelConfig {
        outline: Some(forefoot(&prepared, 0.9)),
        ..ModelConfig::default()
    };
    let text = serde_json::to_string(&with).unwrap();
    let back: ModelConfig = serde_json::from_str(&text).unwrap();
    assert_eq!(back, with);
    assert!(
        !text.contains("along_from_m"),
        "an empty stretch is left out: {text}"
    );
    let unknown = text.replace("\"scale\"", "\"scales\"");
    assert!(serde_json::from_str::<ModelConfig>(&unknown).is_err());
}
