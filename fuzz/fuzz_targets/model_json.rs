//! A model JSON (`ModelConfig`: law, friction, effects, relief), as `stancelab calibrate --model`
//! and the page's model panel pass it, then built into the contact model of a coarse sole.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use stancelab_core::geometry::{ContactElements, SoleMesh, SoleParams};
use stancelab_fuzz::{accepted, check, check_error};
use stancelab_pipeline::ModelConfig;

/// The coarsest parametric sole (about 450 triangles) and its elements, built once.
fn sole() -> &'static (SoleMesh, ContactElements) {
    static SOLE: OnceLock<(SoleMesh, ContactElements)> = OnceLock::new();
    SOLE.get_or_init(|| {
        let sole = SoleMesh::generate(&SoleParams::default().refined(0.4)).expect("default sole");
        let elements = ContactElements::from_sole(&sole).expect("default sole's elements");
        (sole, elements)
    })
}

fuzz_target!(|bytes: &[u8]| {
    let Some(model) = check(
        "model",
        serde_json::from_slice::<ModelConfig>(bytes),
        accepted,
    ) else {
        return;
    };
    let (sole, elements) = sole();
    match model.shaped_sole(sole, elements) {
        Ok((sole, elements)) => {
            if let Err(error) = model.contact_model(&sole, &elements) {
                check_error("contact model", &error);
            }
        }
        Err(error) => check_error("shaped sole", &error),
    }
});
