//! The document of a model with a personal plantar relief: its sole section is the sole the
//! simulation ran on (the parametric sole raised by the relief), and its model carries the
//! relief.

use glam::DVec2;
use stancelab_core::geometry::ReliefMap;
use stancelab_pipeline::{prepare, ModelConfig, PrepareOptions, PreparedTrial};
use stancelab_results::{document_from_pipeline, ResultsDocument};
use stancelab_synth::{synthesize, TruthModel};

/// A relief over the sole's plan: the midfoot raised 4 mm and the metatarsal heads lowered
/// 1.5 mm (smooth bands across the foot), zero elsewhere.
fn relief(prepared: &PreparedTrial) -> ReliefMap {
    let outline = &prepared.sole().outline;
    let lo = outline.iter().fold(DVec2::INFINITY, |a, p| a.min(*p));
    let hi = outline.iter().fold(DVec2::NEG_INFINITY, |a, p| a.max(*p));
    let length = hi.x - lo.x;
    let mut relief = ReliefMap::covering(lo, hi, 0.005).expect("a sole-sized raster");
    for i in 0..relief.heights_m.len() {
        let x = (relief.node_m(i).x - lo.x) / length;
        let band = |centre: f64, width: f64| libm::exp(-((x - centre) / width).powi(2));
        relief.heights_m[i] = 0.004 * band(0.45, 0.08) - 0.0015 * band(0.72, 0.05);
    }
    relief
}

fn document(prepared: &PreparedTrial, model: &ModelConfig) -> ResultsDocument {
    let simulation = prepared.simulate(model).expect("the model simulates");
    document_from_pipeline("synthetic.stlb", "S", prepared, &simulation, model, 20)
        .expect("a document")
}

#[test]
fn the_sole_section_is_the_parametric_sole_raised_by_the_models_relief() {
    let (trial, _) = synthesize(&TruthModel::healthy_default(), 3).expect("synthesises");
    let prepared = prepare(&trial, &PrepareOptions::default()).expect("prepares");
    let relief = relief(&prepared);
    let personal = ModelConfig {
        relief: Some(relief.clone()),
        ..ModelConfig::default()
    };
    let doc = document(&prepared, &personal);
    let generic = document(&prepared, &ModelConfig::default());

    // The relief moves vertices only in z, by its height under them: the same vertices in the
    // same order, x and y bit for bit, z up by the height (one f64 addition: within an ulp of
    // a sole height of centimetres, far below 1e-15 m).
    let (shaped, flat) = (&doc.sole.positions_m, &generic.sole.positions_m);
    assert_eq!(shaped.len(), flat.len());
    assert_eq!(doc.sole.triangles, generic.sole.triangles);
    let mut raised = 0;
    for (s, f) in shaped.chunks_exact(3).zip(flat.chunks_exact(3)) {
        assert_eq!((s[0], s[1]), (f[0], f[1]));
        let height = relief.height_m(DVec2::new(f[0], f[1]));
        assert!((s[2] - f[2] - height).abs() < 1e-15, "{s:?} vs {f:?}");
        if height > 1e-3 {
            raised += 1;
        }
    }
    assert!(
        raised > 100,
        "only {raised} vertices raised by more than 1 mm"
    );

    // Element pressure x the section's element areas is the simulated vertical force: the areas
    // are those of the raised sole the simulation used (the generic sole's differ by the
    // relief's slope, several newtons at body weight). Rounding to 1 Pa: < 0.02 N.
    for (k, p) in doc.simulation.pressure_pa.iter().enumerate() {
        let fz: f64 = p
            .iter()
            .zip(&doc.sole.triangle_area_m2)
            .map(|(p, a)| p * a)
            .sum();
        let expected = doc.simulation.simulated.force_n[k][2];
        assert!(
            (fz - expected).abs() < 0.02 + 1e-9 * expected,
            "frame {k}: {fz} vs {expected} N"
        );
    }

    // The model section carries the relief exactly (the document is what the companion reads).
    let back: ModelConfig = serde_json::from_value(doc.model.config.clone()).expect("a model");
    assert_eq!(back.relief.as_ref(), Some(&relief));
    assert!(generic.model.config.get("relief").is_none());
}
