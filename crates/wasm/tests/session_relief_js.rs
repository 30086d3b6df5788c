//! Wasm only: a model with a personal relief crosses the real JavaScript boundary of `Session`
//! (`new Session(trial, { model })`, `setModel`, `model()`) as a plain object and comes back
//! with every relief height bit for bit.
#![cfg(target_arch = "wasm32")]

use glam::DVec2;
use stancelab_core::geometry::ReliefMap;
use stancelab_pipeline::ModelConfig;
use stancelab_synth::{synthesize, TruthModel};
use stancelab_wasm::{Session, Trial, TrialOptions};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::wasm_bindgen_test;

/// `value` as JSON.stringify writes it, read as a model.
fn model_of(value: &JsValue) -> ModelConfig {
    let text = js_sys::JSON::stringify(value).unwrap().as_string().unwrap();
    serde_json::from_str(&text).unwrap()
}

fn object(json: &str) -> JsValue {
    js_sys::JSON::parse(json).unwrap()
}

#[wasm_bindgen_test]
fn a_relief_model_goes_through_session_options_set_model_and_model() {
    let (synthetic, _) = synthesize(&TruthModel::healthy_default(), 3).unwrap();
    let bytes = stancelab_trial::write_bundle(&synthetic).unwrap();
    let trial = Trial::read(&bytes, "synthetic.stlb", &TrialOptions::default()).unwrap();
    // Heights of a few millimetres with all their digits, over a foot-sized raster.
    let mut relief =
        ReliefMap::covering(DVec2::new(0.0, -0.06), DVec2::new(0.27, 0.06), 0.006).unwrap();
    for i in 0..relief.heights_m.len() {
        let p = relief.node_m(i);
        relief.heights_m[i] = 0.002 * libm::sin(p.x * 37.0) * libm::cos(p.y * 23.0);
    }
    let model = ModelConfig {
        relief: Some(relief),
        ..ModelConfig::default()
    };
    let text = serde_json::to_string(&model).unwrap();

    let mut session = Session::new(&trial, Some(object(&format!("{{\"model\": {text}}}"))))
        .expect("a session with the relief model");
    assert_eq!(model_of(&session.model().unwrap()), model);

    session.set_model(object("{}")).unwrap();
    assert_eq!(model_of(&session.model().unwrap()), ModelConfig::default());
    // What the page does with the diagnosis's final model: JSON.parse it, then setModel.
    session.set_model(object(&text)).unwrap();
    let back = session.model().unwrap();
    assert_eq!(model_of(&back), model);
    // And what the model panel sends back after a change: the object model() gave.
    session.set_model(back).unwrap();
    assert_eq!(model_of(&session.model().unwrap()), model);
}
