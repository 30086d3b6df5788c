//! A model's plantar relief reaches the simulation: the prepared sole with the relief added,
//! the load still carried in full, the load moved away from a raised area, bad reliefs refused
//! with the model error, and the model's JSON carrying the relief only when there is one.

use glam::DVec2;
use stancelab_core::geometry::ReliefMap;
use stancelab_pipeline::{prepare, ModelConfig, PipelineError, PrepareOptions, PreparedTrial};
use stancelab_synth::{synthesize, TruthModel};

fn prepared() -> PreparedTrial {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 3).unwrap();
    prepare(&trial, &PrepareOptions::default()).unwrap()
}

/// A 4 mm raised heel (a Gaussian of 25 mm SD at 12 % of the length) over the prepared sole.
fn raised_heel(prepared: &PreparedTrial) -> ReliefMap {
    let sole = prepared.sole();
    let (l, w) = (sole.params.foot_length_m, sole.params.foot_width_m);
    let mut r =
        ReliefMap::covering(DVec2::new(0.0, -0.6 * w), DVec2::new(l, 0.6 * w), 0.005).unwrap();
    let centre = DVec2::new(0.12 * l, 0.0);
    for i in 0..r.heights_m.len() {
        let d2 = (r.node_m(i) - centre).length_squared();
        r.heights_m[i] = 0.004 * libm::exp(-d2 / (2.0 * 0.025f64.powi(2)));
    }
    r
}

/// Sum of the frames' pressure over the first and the last `share` of the stance's frames,
/// Pa (heel strike and push-off).
fn early_and_late(prepared: &PreparedTrial, frames_pa: &[f64], share: f64) -> (f64, f64) {
    let m = prepared.measured();
    let cells = m.rows * m.cols;
    let s = prepared.stance();
    let n = ((s.end - s.first) as f64 * share) as usize;
    let sum = |range: std::ops::Range<usize>| -> f64 {
        range
            .map(|f| frames_pa[f * cells..(f + 1) * cells].iter().sum::<f64>())
            .sum()
    };
    (sum(s.first..s.first + n), sum(s.end - n..s.end))
}

/// Raising the middle of the heel pad (the relief's heights are up, away from the ground)
/// flattens its curvature: the same load (the load-driven solve keeps the measured total
/// force: frame totals within 1 %, and the heel-strike maps' summed pressure within 2 %) on a
/// larger heel patch: at least 10 % more contact area at heel strike (15 % when this was
/// written) and no higher peak over the first sixth of the stance (1 % lower).
#[test]
fn a_raised_heel_centre_spreads_the_heel_load() {
    let prepared = prepared();
    let flat = ModelConfig::default();
    let mut raised = flat.clone();
    raised.relief = Some(raised_heel(&prepared));
    let a = prepared.simulate(&flat).unwrap();
    let b = prepared.simulate(&raised).unwrap();
    // The load is carried in full either way.
    for (fa, fb) in a.result.frames.iter().zip(&b.result.frames) {
        let (x, y) = (fa.force_n.z, fb.force_n.z);
        assert!((x - y).abs() <= 0.01 * x.abs().max(100.0), "{x} vs {y}");
    }
    let (early_a, _) = early_and_late(&prepared, &a.simulated.frames_pa, 0.15);
    let (early_b, _) = early_and_late(&prepared, &b.simulated.frames_pa, 0.15);
    assert!(
        (early_b / early_a - 1.0).abs() < 0.02,
        "{early_a} vs {early_b}"
    );
    let k = a.result.frames.len() / 8;
    let (area_a, area_b) = (
        a.result.frames[k].contact_area_m2,
        b.result.frames[k].contact_area_m2,
    );
    println!("heel-strike contact {area_a} -> {area_b} m2");
    assert!(
        area_b > 1.1 * area_a,
        "heel-strike contact {area_a} -> {area_b} m2"
    );
    let m = prepared.measured();
    let cells = m.rows * m.cols;
    let s = prepared.stance();
    let peak = |frames_pa: &[f64]| {
        frames_pa[s.first * cells..(s.first + (s.end - s.first) / 6) * cells]
            .iter()
            .copied()
            .fold(0.0, f64::max)
    };
    let (pa, pb) = (peak(&a.simulated.frames_pa), peak(&b.simulated.frames_pa));
    println!("heel-strike peak {pa} -> {pb} Pa");
    assert!(pb < pa, "heel-strike peak {pa} -> {pb}");
}

/// A relief out of range or of the wrong shape is the model's error, naming the relief.
#[test]
fn a_bad_relief_is_refused() {
    let prepared = prepared();
    let mut model = ModelConfig::default();
    let mut r = raised_heel(&prepared);
    r.heights_m[5] = 0.05;
    model.relief = Some(r.clone());
    let e = prepared.simulate(&model).unwrap_err();
    assert!(matches!(e, PipelineError::Model { .. }), "{e:?}");
    assert!(e.to_string().contains("relief"), "{e}");
    r.heights_m.truncate(3);
    model.relief = Some(r);
    let e = prepared.simulate_frames(&model, &[0]).unwrap_err();
    assert!(e.to_string().contains("relief"), "{e}");
}

/// The relief round-trips through the model's JSON, and a model without one writes no
/// `relief` key (older readers see the same JSON as before).
#[test]
fn relief_json_round_trip() {
    let prepared = prepared();
    let mut model = ModelConfig::default();
    assert!(!serde_json::to_string(&model).unwrap().contains("relief"));
    model.relief = Some(raised_heel(&prepared));
    let json = serde_json::to_string(&model).unwrap();
    let back: ModelConfig = serde_json::from_str(&json).unwrap();
    assert_eq!(back, model);
}
