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
