//! Wasm only: a Rust error reaches JavaScript as an `Error` carrying the Rust message.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test]
fn mesh_area_throws_an_error_with_the_message() {
    let err = stancelab_wasm::mesh_area(&[0.0; 9], &[0, 1, 5]).unwrap_err();
    let value = JsValue::from(err);
    let error: &js_sys::Error = value.dyn_ref().expect("JsError converts to a JS Error");
    assert_eq!(
        String::from(error.message()),
        "triangle 0 refers to vertex 5 but the mesh has only 3 vertices"
    );
}
