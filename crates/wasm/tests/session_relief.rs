//! A model with a personal plantar relief (the diagnosis's `final_model`) goes into the
//! session as the page sends it, as JSON, and comes back whole: the relief is kept, shapes the
//! simulation, and dropping it gives the generic sole's numbers back (natively and as wasm).

mod support;

use glam::DVec2;
use stancelab_core::geometry::ReliefMap;
use stancelab_pipeline::{ModelConfig, PrepareOptions, PreparedTrial};
use stancelab_synth::{synthesize, TruthModel};
use stancelab_wasm::frames::Which;
use stancelab_wasm::SessionCore;

fn session() -> SessionCore {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 3).expect("synthesises");
    SessionCore::new(
        &trial,
        "synthetic.stlb",
        &PrepareOptions::default(),
        ModelConfig::default(),
    )
    .expect("the synthetic trial prepares")
}

/// The midfoot raised 4 mm and the metatarsal heads lowered 1.5 mm, in bands across the
/// sole's plan; heights with all 17 significant digits, so a lossy float round trip shows.
fn relief(prepared: &PreparedTrial) -> ReliefMap {
    let outline = &prepared.sole().outline;
    let lo = outline.iter().fold(DVec2::INFINITY, |a, p| a.min(*p));
    let hi = outline.iter().fold(DVec2::NEG_INFINITY, |a, p| a.max(*p));
    let mut relief = ReliefMap::covering(lo, hi, 0.005).expect("a sole-sized raster");
    for i in 0..relief.heights_m.len() {
        let x = (relief.node_m(i).x - lo.x) / (hi.x - lo.x);
        let band = |centre: f64, width: f64| libm::exp(-((x - centre) / width).powi(2));
        relief.heights_m[i] = 0.004 * band(0.45, 0.08) - 0.0015 * band(0.72, 0.05);
    }
    relief
}

both_targets_test!(
    fn a_model_with_a_relief_survives_the_json_round_trip_and_shapes_the_simulation() {
        let mut s = session();
        let generic = s.statistics_json().unwrap();
        let ms = s.prepared().instants().midstance;
        let generic_map = s.frame(Which::Simulated, ms).unwrap().to_vec();
        let model = ModelConfig {
            relief: Some(relief(s.prepared())),
            ..ModelConfig::default()
        };
        // The page's path: `finalModelJson()` / `model()` write the model as JSON, the page
        // parses it, and `setModel` reads `JSON.stringify` of it back (src/js.rs).
        let text = serde_json::to_string(&model).unwrap();
        let sent: ModelConfig = serde_json::from_str(&text).unwrap();
        s.set_model(sent).unwrap();
        assert_eq!(s.model(), &model, "every relief height bit for bit");
        assert_eq!(serde_json::to_string(s.model()).unwrap(), text);

        // The relief is simulated: raising the midfoot 4 mm moves load off it, so the map
        // changes (the total load stays the measured one: the simulation is load-driven).
        let shaped_map = s.frame(Which::Simulated, ms).unwrap().to_vec();
        let moved: f64 = shaped_map
            .iter()
            .zip(&generic_map)
            .map(|(a, b)| f64::from((a - b).abs()))
            .sum();
        let total: f64 = generic_map.iter().map(|v| f64::from(*v)).sum();
        assert!(
            moved > 0.05 * total,
            "the relief moved {moved} of {total} kPa"
        );
        assert_ne!(s.statistics_json().unwrap(), generic);

        // Without it, the generic sole's numbers come back bit for bit.
        s.set_model(ModelConfig::default()).unwrap();
        assert_eq!(s.statistics_json().unwrap(), generic);
        assert!(s.model().relief.is_none());
    }
);

both_targets_test!(
    fn a_relief_out_of_range_is_refused_and_the_session_keeps_its_model() {
        let mut s = session();
        let mut relief = relief(s.prepared());
        let good = ModelConfig {
            relief: Some(relief.clone()),
            ..ModelConfig::default()
        };
        s.set_model(good.clone()).unwrap();
        let before = s.statistics_json().unwrap();
        relief.heights_m[relief.cols + 1] = 0.05;
        let err = s
            .set_model(ModelConfig {
                relief: Some(relief),
                ..ModelConfig::default()
            })
            .unwrap_err()
            .to_string();
        assert!(err.contains("relief height"), "{err}");
        assert_eq!(s.model(), &good);
        assert_eq!(s.statistics_json().unwrap(), before);
    }
);
