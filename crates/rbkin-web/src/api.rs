//! The canvas-free functions of the widget bundles (`analyze`, `check`, `simulate`): the same
//! JSON as the `rbkin` command line, for pages that compute answers or validate a scene
//! being written. Errors come back as rejected calls with a message, never a panic. The
//! analyses beyond one instant (`cycle`, `solve`, `sweep`, `equilibrium`, `modes`, `events`)
//! are the separate analyses bundle (`crates/rbkin-web-analyses`). (The scene JSON Schema is
//! a file of the site, `scene.schema.json`: generating it here would carry schemars into
//! every bundle.)

use rbkin_js::{err, get, load, number, to_js};
use wasm_bindgen::prelude::*;

/// The report of `scene` (JSON text) at `{ t }` (default 0) or at the first occurrence of
/// `{ event }` (then `null` when the event does not happen): `rbkin analyze --json`.
#[wasm_bindgen(js_name = analyze)]
pub fn analyze(scene: &str, opts: JsValue) -> Result<JsValue, JsValue> {
    let s = load(scene)?;
    let event = get(&opts, "event").as_string();
    if let Some(name) = event {
        return match s.analyze_event(&name).map_err(err)? {
            Some(r) => to_js(&r),
            None => Ok(JsValue::NULL),
        };
    }
    let t = number(&opts, "t")?.unwrap_or(0.0);
    to_js(&s.analyze(t).map_err(err)?)
}

/// Validates `scene`: `{ ok, dof, title, problems: [{ path, message }], warnings }`. A scene
/// that loads but cannot be assembled is `ok: false` with one problem at `$`; `warnings` lists
/// what assembling changed of the drawn pose (points moved, joints that did not hold).
#[wasm_bindgen(js_name = check)]
pub fn check(scene: &str) -> Result<JsValue, JsValue> {
    let v = match rbkin_core::load(scene) {
        Ok(s) => match s.initial_state() {
            Ok(_) => serde_json::json!({ "ok": true, "dof": s.structure.dof, "title": s.model.title, "problems": [], "warnings": s.warnings }),
            Err(e) => serde_json::json!({ "ok": false, "dof": s.structure.dof, "title": s.model.title,
                "problems": [{ "path": "$", "message": format!("the mechanism does not assemble: {e}") }] }),
        },
        Err(e) => serde_json::json!({ "ok": false, "dof": null, "title": null, "problems": e.problems }),
    };
    to_js(&v)
}

/// Simulates `scene` to `{ until }` sampling `{ every }` seconds: `rbkin simulate --json`.
#[wasm_bindgen(js_name = simulate)]
pub fn simulate(scene: &str, opts: JsValue) -> Result<JsValue, JsValue> {
    let s = load(scene)?;
    let until = number(&opts, "until")?;
    let every = number(&opts, "every")?;
    if until.is_some_and(|u| u <= 0.0) || every.is_some_and(|e| e <= 0.0) {
        return Err(err("`until` and `every` must be positive"));
    }
    if let (Some(u), Some(e)) = (until.or(Some(s.model.duration)), every) {
        if u / e > 200_000.0 {
            return Err(err("too many samples (until / every > 200000)"));
        }
    }
    to_js(&s.simulation(until, every).map_err(err)?)
}
