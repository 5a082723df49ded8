//! The canvas-free bundle of the browser module: every function a page calls without a
//! figure — `analyze`, `check`, `simulate`, `events`, `cycle`, `solve`, `sweep`,
//! `equilibrium`, `modes`, and the exercises' `exercise`, `checkExercise` and
//! `scorePrediction` — with the JSON of the matching `rbkin` command (`--json`), for pages
//! that compute answers, plot runs, set exercises or validate a scene being written. It has no
//! canvas and no wgpu, and `js/rbkin.js` fetches it only when a page first calls one of
//! them, so the widget bundles carry only what a figure needs. Errors come back as rejected
//! calls with a message; a panic (a bug) is reported by `lastPanic()` with its message. (The
//! scene JSON Schema is a file of the site, `scene.schema.json`: generating it here would
//! carry schemars into the bundle.)

#![cfg(target_arch = "wasm32")]

use rbkin_core::exercise::{self as ex, Exercise, Variant};
use rbkin_js::{err, get, load, number, request, to_js};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

/// The last variant made: (exercise text, scene text, seed) and the variant, so that checking
/// answers to the variant a page shows does not generate it again.
type Made = ((String, Option<String>, u64), Variant);

thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
    static LAST_VARIANT: RefCell<Option<Made>> = const { RefCell::new(None) };
}

/// Keeps a panic's message for [`last_panic`] (the bundle aborts on panic; the call that
/// panicked rejects with a `RuntimeError`, and the loader asks for the message).
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        LAST_PANIC.with(|p| *p.borrow_mut() = Some(info.to_string()));
    }));
}

/// The message of the last panic, if any.
#[wasm_bindgen(js_name = lastPanic)]
pub fn last_panic() -> Option<String> {
    LAST_PANIC.with(|p| p.borrow().clone())
}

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

/// Every crossing of every event of `scene` within its duration, in time order:
/// `rbkin analyze --events --json`.
#[wasm_bindgen(js_name = events)]
pub fn events(scene: &str) -> Result<JsValue, JsValue> {
    to_js(&load(scene)?.event_list().map_err(err)?)
}

/// The value of `{ vary }` (a JSON Pointer into the scene) in `{ range: [a, b] }` for which
/// `{ target: { path, value } }` holds, at `{ t }` or `{ event }`: `rbkin solve --json`.
/// Rejects with the message of `rbkin solve` when there is no answer.
#[wasm_bindgen(js_name = solve)]
pub fn solve(scene: &str, opts: JsValue) -> Result<JsValue, JsValue> {
    let req: rbkin_core::study::SolveRequest = request(&opts)?;
    to_js(&req.run(scene).map_err(err)?)
}

/// `{ report: [paths] }` at `{ steps } + 1` values of `{ vary }` from `{ from }` to `{ to }`,
/// at `{ t }` or `{ event }`, on this thread: `rbkin sweep --json`.
#[wasm_bindgen(js_name = sweep)]
pub fn sweep(scene: &str, opts: JsValue) -> Result<JsValue, JsValue> {
    let req: rbkin_core::study::SweepRequest = request(&opts)?;
    if req.steps > 10_000 {
        return Err(err("too many steps (at most 10000)"));
    }
    to_js(&req.run(scene).map_err(err)?)
}

/// The full-cycle analysis of `scene` with `{ driver, samples, period }` (all optional;
/// `samples` default 361): `rbkin cycle --json`.
#[wasm_bindgen(js_name = cycle)]
pub fn cycle(scene: &str, opts: JsValue) -> Result<JsValue, JsValue> {
    let s = load(scene)?;
    let driver = get(&opts, "driver");
    let driver = match driver.as_string() {
        Some(name) => Some(name),
        None if driver.is_undefined() || driver.is_null() => None,
        None => return Err(err("option `driver` must be a driver's name")),
    };
    let samples = match number(&opts, "samples")? {
        None => rbkin_core::cycle::CycleOptions::default().samples,
        Some(n) if n.fract() == 0.0 && (2.0..=100_000.0).contains(&n) => n as usize,
        Some(_) => return Err(err("option `samples` must be a whole number from 2 to 100000")),
    };
    let period = number(&opts, "period")?;
    let c = s.cycle(&rbkin_core::cycle::CycleOptions { driver, samples, period }).map_err(err)?;
    to_js(&c)
}

/// The static equilibria of `scene`, nearest the drawn pose first, with their stability,
/// reactions and driver efforts: `rbkin equilibrium --json`.
#[wasm_bindgen(js_name = equilibrium)]
pub fn equilibrium(scene: &str) -> Result<JsValue, JsValue> {
    let s = load(scene)?;
    to_js(&rbkin_core::statics::equilibria(&s.model).map_err(err)?)
}

/// The small oscillations of `scene` about equilibrium `{ at }` (an index into the list of
/// `equilibrium()`; default: the stable one nearest the drawn pose): `rbkin modes --json`.
#[wasm_bindgen(js_name = modes)]
pub fn modes(scene: &str, opts: JsValue) -> Result<JsValue, JsValue> {
    let s = load(scene)?;
    let at = match number(&opts, "at")? {
        None => None,
        Some(k) if k >= 0.0 && k.fract() == 0.0 && k < 1e6 => Some(k as usize),
        Some(_) => return Err(err("option `at` must be a whole number ≥ 0")),
    };
    to_js(&rbkin_core::statics::modes(&s.model, at).map_err(err)?)
}

/// The variant of `seed` of the exercise `file` (JSON text); `{ scene }` is the text of the
/// file's `scene_file` (the caller fetches it). The last variant is kept.
fn variant(file: &str, seed: f64, opts: &JsValue) -> Result<Variant, JsValue> {
    if !(seed.fract() == 0.0 && (0.0..=9_007_199_254_740_991.0).contains(&seed)) {
        return Err(err(format!("the seed must be a whole number from 0 to 2^53 − 1, not {seed}")));
    }
    let scene = get(opts, "scene").as_string();
    let key = (file.to_string(), scene, seed as u64);
    if let Some(v) = LAST_VARIANT.with(|c| c.borrow().as_ref().filter(|(k, _)| *k == key).map(|(_, v)| v.clone())) {
        return Ok(v);
    }
    let read = |name: &str| key.1.clone().ok_or_else(|| format!("`{name}` was not given: pass its text as the option `scene`"));
    let exercise = Exercise::load(file, &read).map_err(|e| err(e.to_string().replace("the scene has", "the exercise has")))?;
    let v = exercise.variant(key.2).map_err(err)?;
    LAST_VARIANT.with(|c| *c.borrow_mut() = Some((key, v.clone())));
    Ok(v)
}

/// The variant of `seed` of the exercise `file` (JSON text; `{ scene }`: the text of its
/// `scene_file`): the given text with the numbers filled in, the scene, the asked quantities
/// with their units, sense conventions and expected values, the hints and the predictions:
/// `rbkin exercise FILE --seed N --json`.
#[wasm_bindgen(js_name = exercise)]
pub fn exercise(file: &str, seed: f64, opts: JsValue) -> Result<JsValue, JsValue> {
    to_js(&variant(file, seed, &opts)?)
}

/// Feedback on `answers` (`{ NAME: "1.5 rad/s CW", … }`, in the order given) to the variant of
/// `seed`, with `{ reveal: true }` the expected values too: `rbkin exercise FILE --seed N
/// --check NAME=ANSWER … [--reveal] --json`. A name that is not asked rejects, as the command
/// exits 2.
#[wasm_bindgen(js_name = checkExercise)]
pub fn check_exercise(file: &str, seed: f64, answers: JsValue, opts: JsValue) -> Result<JsValue, JsValue> {
    let v = variant(file, seed, &opts)?;
    if !answers.is_object() {
        return Err(err("the answers must be an object { NAME: ANSWER }"));
    }
    let reveal = get(&opts, "reveal").is_truthy();
    let mut out = Vec::new();
    for pair in js_sys::Object::entries(answers.unchecked_ref()).iter() {
        let pair: js_sys::Array = pair.unchecked_into();
        let name = pair.get(0).as_string().unwrap_or_default();
        let value = pair.get(1);
        let text = value.as_string().or_else(|| value.as_f64().map(|x| x.to_string())).ok_or_else(|| err(format!("the answer to `{name}` must be text")))?;
        if v.answer(&name).is_none() {
            let names: Vec<&str> = v.answers.iter().map(|a| a.name.as_str()).collect();
            return Err(err(format!("nothing is asked as `{name}`; the exercise asks {}", names.join(", "))));
        }
        out.push(if reveal { ex::reveal(&v, &name, &text) } else { ex::check_answer(&v, &name, &text) });
    }
    to_js(&out)
}

/// The score of the point `x`, `y` (world m) predicted for the prediction `name` of the
/// variant of `seed`: `{ name, correct, closeness, guess, ic, distance, relative, message }`.
#[wasm_bindgen(js_name = scorePrediction)]
pub fn score_prediction(file: &str, seed: f64, name: &str, x: f64, y: f64, opts: JsValue) -> Result<JsValue, JsValue> {
    let v = variant(file, seed, &opts)?;
    to_js(&ex::score_prediction(&v, name, [x, y]).map_err(err)?)
}
