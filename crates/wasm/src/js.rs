//! Small structs across the boundary as plain JS objects, through JSON (STYLE.md: only for
//! small structs, never bulk arrays).
//!
//! JSON rather than serde-wasm-bindgen: the objects are then exactly what `JSON.parse` of the
//! CLI's output gives (NaN as `null`, the same keys), which is what the page and the parity
//! tests compare with, and `#[serde(deny_unknown_fields)]` holds (serde-wasm-bindgen reads only
//! the fields a struct names, so a misspelt model key would be ignored silently).

use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::prelude::{JsError, JsValue};

/// `value` as a plain JS object.
///
/// # Errors
/// A JS `Error` if serde cannot represent the value (no type of this crate triggers it).
pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    let text = serde_json::to_string(value)
        .map_err(|e| JsError::new(&format!("converting a result to JavaScript: {e}")))?;
    js_sys::JSON::parse(&text)
        .map_err(|_| JsError::new("converting a result to JavaScript: JSON.parse failed"))
}

/// A plain JS object (or `undefined`/`null` for the defaults) as `T`.
///
/// # Errors
/// A JS `Error` naming `what` and the key or type serde refused (unknown key, wrong type, a
/// value JSON cannot hold such as a function).
pub(crate) fn from_js<T: DeserializeOwned + Default>(
    value: Option<JsValue>,
    what: &str,
) -> Result<T, JsError> {
    let value = match value {
        Some(v) if !(v.is_undefined() || v.is_null()) => v,
        _ => return Ok(T::default()),
    };
    let text = js_sys::JSON::stringify(&value)
        .ok()
        .and_then(|s| s.as_string())
        .ok_or_else(|| {
            JsError::new(&format!(
                "{what}: not a plain object (JSON.stringify failed)"
            ))
        })?;
    serde_json::from_str(&text).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

/// A JS number used as an index or count: a whole number from 0 to 2^32 - 1. (A `usize`
/// parameter would take -1 as 4294967295 and NaN as 0 without a word.)
///
/// # Errors
/// A JS `Error` naming `what` and the value, for anything else.
pub(crate) fn index(value: f64, what: &str) -> Result<usize, JsError> {
    if value.is_finite() && value >= 0.0 && value.fract() == 0.0 && value <= f64::from(u32::MAX) {
        // Exact: a whole number below 2^32.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Ok(value as usize)
    } else {
        Err(JsError::new(&format!(
            "{what} is {value}; it must be a whole number from 0 (the first)"
        )))
    }
}
