//! The JavaScript boundary the rbkin wasm bundles share (the widget bundles' `api` and the
//! analyses bundle): an error becomes a rejected call with its message, results cross as
//! JSON (so they equal the command line's `--json`), and options are read from a plain
//! object with clear messages. Compiled for `wasm32` only.

#![cfg(target_arch = "wasm32")]

use wasm_bindgen::prelude::*;

/// `e` as a JavaScript `Error` (a rejected call, never a panic).
pub fn err(e: impl std::fmt::Display) -> JsValue {
    js_sys::Error::new(&e.to_string()).into()
}

/// `v` as a JavaScript value, through its JSON (the `--json` of the command line).
pub fn to_js(v: &impl serde::Serialize) -> Result<JsValue, JsValue> {
    let text = serde_json::to_string(v).map_err(err)?;
    js_sys::JSON::parse(&text)
}

/// Option `key` of an options object (undefined where `opts` is not an object).
pub fn get(opts: &JsValue, key: &str) -> JsValue {
    if opts.is_object() {
        js_sys::Reflect::get(opts, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
    } else {
        JsValue::UNDEFINED
    }
}

/// Option `key` as a finite number, if given.
pub fn number(opts: &JsValue, key: &str) -> Result<Option<f64>, JsValue> {
    let v = get(opts, key);
    if v.is_undefined() || v.is_null() {
        return Ok(None);
    }
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(Some(x)),
        _ => Err(err(format!("option `{key}` must be a finite number"))),
    }
}

/// The scene of `scene` (JSON text), or its problems as an error.
pub fn load(scene: &str) -> Result<rbkin_core::Scene, JsValue> {
    rbkin_core::load(scene).map_err(err)
}

/// The options object as the core's request type (`rbkin_core::study`), read through JSON.
pub fn request<T: serde::de::DeserializeOwned>(opts: &JsValue) -> Result<T, JsValue> {
    if !opts.is_object() {
        return Err(err("the options must be an object"));
    }
    let text = js_sys::JSON::stringify(opts).map(String::from).map_err(|_| err("the options must be a plain object"))?;
    serde_json::from_str(&text).map_err(|e| err(format!("options: {e}")))
}
