//! The canvas-free bundle in a real browser (wasm-bindgen-test in headless Chromium): its
//! functions give the same numbers as the core, and errors come back as rejected calls with
//! their JSON paths.
//!   CHROMEDRIVER=/usr/bin/chromedriver cargo test -p rbkin-web-analyses --target wasm32-unknown-unknown
#![cfg(target_arch = "wasm32")]

use rbkin_web_analyses as api;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const EX8_3: &str = include_str!("../../../www/scenes/lecture/ex8-3.json");
const EX9_5: &str = include_str!("../../../www/scenes/lecture/ex9-5.json");

fn get(v: &JsValue, path: &[&str]) -> JsValue {
    path.iter().fold(v.clone(), |o, k| js_sys::Reflect::get(&o, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED))
}

fn num(v: &JsValue, path: &[&str]) -> f64 {
    get(v, path).as_f64().unwrap_or(f64::NAN)
}

#[wasm_bindgen_test]
fn analyze_gives_the_lecture_values_of_ex8_3() {
    let r = api::analyze(EX8_3, JsValue::UNDEFINED).expect("analyzes");
    // Lecture Ex. 8.3: ω_BD = 1.5 rad/s and ω_DE = 3.75 rad/s, both clockwise.
    assert!((num(&r, &["bodies", "BD", "omega"]) + 1.5).abs() < 1e-12);
    assert!((num(&r, &["bodies", "DE", "omega"]) + 3.75).abs() < 1e-12);
    let core = rbkin_core::load(EX8_3).expect("loads").analyze(0.0).expect("solves");
    assert_eq!(num(&r, &["bodies", "BD", "alpha"]), core.bodies["BD"].alpha);
}

#[wasm_bindgen_test]
fn analyze_includes_the_kinetics_of_a_scene_with_masses() {
    let r = api::analyze(EX9_5, JsValue::UNDEFINED).expect("analyzes");
    let contact = get(&r, &["kinetics", "contacts"]);
    let first = js_sys::Reflect::get_u32(&contact, 0).expect("a contact");
    assert_eq!(get(&first, &["regime"]).as_string().as_deref(), Some("rolling"));
    assert!(num(&first, &["normal"]) > 0.0);
}

#[wasm_bindgen_test]
fn check_lists_problems_with_their_paths_and_analyze_rejects() {
    let bad = r#"{"format":"rbkin-scene","version":1,"bodies":[{"name":"bar","points":{"A":[0,"x"]}}]}"#;
    let c = api::check(bad).expect("check never throws on a bad scene");
    assert_eq!(get(&c, &["ok"]).as_bool(), Some(false));
    let p = js_sys::Reflect::get_u32(&get(&c, &["problems"]), 0).expect("a problem");
    assert!(get(&p, &["path"]).as_string().unwrap_or_default().starts_with("$.bodies[0].points"));
    let e = api::analyze(bad, JsValue::UNDEFINED).expect_err("a bad scene is an error");
    let msg = e.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message())).unwrap_or_default();
    assert!(msg.contains("$.bodies[0].points"), "{msg}");
    let good = api::check(EX8_3).expect("checks");
    assert_eq!(get(&good, &["ok"]).as_bool(), Some(true));
    assert_eq!(num(&good, &["dof"]), 0.0);
}

#[wasm_bindgen_test]
fn simulate_returns_samples_and_the_energy_ledger() {
    let opts = js_sys::Object::new();
    js_sys::Reflect::set(&opts, &"until".into(), &0.2.into()).expect("set");
    js_sys::Reflect::set(&opts, &"every".into(), &0.05.into()).expect("set");
    let s = api::simulate(EX9_5, opts.into()).expect("simulates");
    let n = js_sys::Array::from(&get(&s, &["samples"])).length();
    assert!(n >= 4, "{n} samples");
    assert!(num(&s, &["energy", "residual"]).abs() < 1e-6);
}

const FOURBAR_FAMILY: &str = include_str!("../../../www/exercises/ex8-3-fourbar-velocities.json");

fn scene_opts(extra: &[(&str, JsValue)]) -> JsValue {
    let o = js_sys::Object::new();
    js_sys::Reflect::set(&o, &"scene".into(), &EX8_3.into()).expect("set");
    for (k, v) in extra {
        js_sys::Reflect::set(&o, &(*k).into(), v).expect("set");
    }
    o.into()
}

fn core_variant(seed: u64) -> rbkin_core::exercise::Variant {
    let ex = rbkin_core::exercise::Exercise::load(FOURBAR_FAMILY, &|_| Ok(EX8_3.to_string())).expect("loads");
    ex.variant(seed).expect("a variant")
}

/// `v` through JSON, as the core's serde writes it.
fn json(v: &JsValue) -> serde_json::Value {
    serde_json::from_str(&String::from(js_sys::JSON::stringify(v).expect("stringify"))).expect("JSON")
}

/// The core's `x` as a page sees it: its JSON parsed by the browser (where −0 is 0 and 1.0
/// is 1), then read back as `json` reads a binding's answer.
fn core(x: serde_json::Result<serde_json::Value>) -> serde_json::Value {
    json(&js_sys::JSON::parse(&x.expect("JSON").to_string()).expect("parses"))
}

#[wasm_bindgen_test]
fn exercise_gives_the_cores_variant() {
    for seed in [0u64, 7, 12345] {
        let v = api::exercise(FOURBAR_FAMILY, seed as f64, scene_opts(&[])).expect("a variant");
        assert_eq!(json(&v), core(serde_json::to_value(core_variant(seed))), "seed {seed}");
    }
    let v = api::exercise(FOURBAR_FAMILY, 7.0, scene_opts(&[])).expect("a variant");
    assert!(get(&v, &["given"]).as_string().unwrap_or_default().contains("rad/s"));
    // Without the scene file's text, the call says what to give.
    let e = api::exercise(FOURBAR_FAMILY, 7.0, JsValue::UNDEFINED).expect_err("no scene");
    let msg = e.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message())).unwrap_or_default();
    assert!(msg.contains("$.scene_file") && msg.contains("`scene`"), "{msg}");
    let e = api::exercise(FOURBAR_FAMILY, 1.5, scene_opts(&[])).expect_err("not a seed");
    assert!(e.dyn_ref::<js_sys::Error>().is_some());
    let bad = FOURBAR_FAMILY.replace("\"asked\"", "\"askd\"");
    let e = api::exercise(&bad, 7.0, scene_opts(&[])).expect_err("a bad file");
    let msg = e.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message())).unwrap_or_default();
    assert!(msg.contains("askd"), "{msg}");
}

#[wasm_bindgen_test]
fn check_exercise_gives_the_cores_feedback_for_every_slip() {
    let v = core_variant(7);
    let w = v.answer("omega_BD").expect("asked").value;
    let vd = v.answer("v_D").expect("asked").value;
    let sense = if w < 0.0 { "CW" } else { "CCW" };
    let other = if w < 0.0 { "CCW" } else { "CW" };
    let cases = [
        ("omega_BD", format!("{} rad/s {sense}", w.abs())),
        ("omega_BD", format!("{} rad/s {other}", w.abs())),
        ("v_D", format!("{} m/s", vd * 100.0)),
        ("v_D", "2 rad/s".to_string()),
        ("v_D", "fast".to_string()),
    ];
    for (name, text) in &cases {
        let answers = js_sys::Object::new();
        js_sys::Reflect::set(&answers, &(*name).into(), &text.into()).expect("set");
        let f = api::check_exercise(FOURBAR_FAMILY, 7.0, answers.clone().into(), scene_opts(&[])).expect("feedback");
        let want = vec![rbkin_core::exercise::check_answer(&v, name, text)];
        assert_eq!(json(&f), core(serde_json::to_value(&want)), "{name} = {text}");
        let r = api::check_exercise(FOURBAR_FAMILY, 7.0, answers.into(), scene_opts(&[("reveal", true.into())])).expect("revealed");
        let want = vec![rbkin_core::exercise::reveal(&v, name, text)];
        assert_eq!(json(&r), core(serde_json::to_value(&want)), "revealed: {name} = {text}");
    }
    // Several answers at once, in the order given.
    let answers = js_sys::Object::new();
    js_sys::Reflect::set(&answers, &"v_D".into(), &"1 m/s".into()).expect("set");
    js_sys::Reflect::set(&answers, &"omega_DE".into(), &"1 rad/s".into()).expect("set");
    let f = api::check_exercise(FOURBAR_FAMILY, 7.0, answers.into(), scene_opts(&[])).expect("feedback");
    assert_eq!(json(&f)[1]["asked"], "omega_DE");
    // A name that is not asked rejects with the command's message.
    let answers = js_sys::Object::new();
    js_sys::Reflect::set(&answers, &"omega_XY".into(), &"1 rad/s".into()).expect("set");
    let e = api::check_exercise(FOURBAR_FAMILY, 7.0, answers.into(), scene_opts(&[])).expect_err("not asked");
    let msg = e.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message())).unwrap_or_default();
    assert_eq!(msg, "nothing is asked as `omega_XY`; the exercise asks omega_BD, omega_DE, v_D");
}

#[wasm_bindgen_test]
fn score_prediction_gives_the_cores_score() {
    let v = core_variant(7);
    let ic = v.predict[0].ic;
    for guess in [ic, [ic[0] + 0.005, ic[1]], [ic[0] - 0.2, ic[1] + 0.1]] {
        let s = api::score_prediction(FOURBAR_FAMILY, 7.0, "ic_BD", guess[0], guess[1], scene_opts(&[])).expect("a score");
        let want = rbkin_core::exercise::score_prediction(&v, "ic_BD", guess).expect("scores");
        assert_eq!(json(&s), core(serde_json::to_value(&want)), "{guess:?}");
    }
    let s = api::score_prediction(FOURBAR_FAMILY, 7.0, "ic_BD", ic[0], ic[1], scene_opts(&[])).expect("a score");
    assert_eq!(get(&s, &["correct"]).as_bool(), Some(true));
    assert!(api::score_prediction(FOURBAR_FAMILY, 7.0, "ic_XY", 0.0, 0.0, scene_opts(&[])).is_err());
}
