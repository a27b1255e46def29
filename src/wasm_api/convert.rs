//! Values across the boundary: a result as a JavaScript object (serde-wasm-bindgen's
//! JSON-compatible serializer, so `JSON.stringify` gives the CLI's JSON) and an error as a
//! `JsError` carrying the [`ApiError`] text.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::api::ApiError;

pub(super) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&format!("cannot convert the result to JavaScript: {e}")))
}

pub(super) fn js_err(e: ApiError) -> JsError {
    JsError::new(&e.to_string())
}
