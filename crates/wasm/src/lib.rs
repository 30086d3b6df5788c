//! stancelab-wasm: the JavaScript face of stancelab-core.
//!
//! The only crate that knows about JavaScript. Each module wraps one concept of the core;
//! every export comes in two layers:
//! - a plain Rust function returning a typed error (callable and testable natively), and
//! - a `#[wasm_bindgen]` export that turns that error into a JS `Error` with the same message
//!   (`Result<T, JsError>`), so nothing a page sends can end in an opaque "unreachable".
//!
//! Arrays cross the boundary once, as typed arrays (`Float64Array`, `Uint32Array`), never one
//! call per element. Units are SI, as in the core.
//!
//! Build: `wasm-pack build crates/wasm --target web --out-dir ../../pkg` (see
//! `scripts/build-wasm.sh`); the same `--target web` package serves the page and Node
//! (`initSync({ module: bytes })`).

pub mod ankle;
pub mod diagnose;
pub mod frames;
mod js;
pub mod mesh;
pub mod model;
pub mod session;
pub mod session_js;
pub mod stance;
pub mod trial;

pub use mesh::{mesh_area, mesh_area_m2, tri_mesh_from_flat, FlatMeshError};
pub use session::{SessionCore, SessionError};
pub use session_js::{Session, Simulator};
pub use stance::{contact_stance, DefaultStance, StanceError};
pub use trial::{Trial, TrialLoadError, TrialOptions};

use wasm_bindgen::prelude::wasm_bindgen;

/// The version of this package, as in `Cargo.toml` (and `pkg/package.json`).
#[wasm_bindgen]
#[must_use]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_owned()
}
