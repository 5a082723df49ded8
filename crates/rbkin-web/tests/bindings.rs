//! The wasm bindings in a real browser (wasm-bindgen-test in headless Chromium): the
//! canvas-free functions give the same numbers as the core, errors come back as rejected
//! calls with their JSON paths, and a `Widget` mounts on a canvas, draws with WebGL2, drags,
//! reports and is destroyed without touching a second widget.
//!   CHROMEDRIVER=/usr/bin/chromedriver cargo test -p rbkin-web --target wasm32-unknown-unknown --features webgl
#![cfg(target_arch = "wasm32")]

use rbkin_web::{api, Widget};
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

async fn next_frame() {
    let p = js_sys::Promise::new(&mut |res, _| {
        let _ = web_sys::window().expect("window").request_animation_frame(&res);
    });
    let _ = wasm_bindgen_futures::JsFuture::from(p).await;
}

fn canvas() -> web_sys::HtmlCanvasElement {
    let doc = web_sys::window().and_then(|w| w.document()).expect("document");
    let div = doc.create_element("div").expect("div");
    let c: web_sys::HtmlCanvasElement = doc.create_element("canvas").expect("canvas").unchecked_into();
    c.set_attribute("style", "width: 400px; height: 300px; display: block").expect("style");
    div.append_child(&c).expect("append");
    doc.body().expect("body").append_child(&div).expect("append");
    c
}

#[wasm_bindgen_test]
async fn two_widgets_draw_drag_and_one_is_destroyed() {
    let (c1, c2) = (canvas(), canvas());
    let w1 = Widget::new(c1.clone(), EX8_3, JsValue::UNDEFINED).expect("mounts");
    let w2 = Widget::new(c2.clone(), "{ not json", JsValue::UNDEFINED).expect("mounts even with a bad scene");
    assert!(w2.message().unwrap_or_default().contains("does not load"));
    for _ in 0..600 {
        if w1.frames().unwrap_or(0) > 0 {
            break;
        }
        next_frame().await;
    }
    assert!(w1.frames().expect("alive") > 0, "the first widget drew a frame");
    assert_eq!(w1.backend().expect("alive").as_deref(), Some("Gl"));
    // Drag B to 60° on the crank circle: reachable, the crank's ω stays 3 rad/s.
    let th = std::f64::consts::FRAC_PI_3;
    let left = w1.drag_point("AB.B", -0.1 + 0.1 * th.cos(), 0.1 * th.sin()).expect("drags");
    assert!(left < 1e-9, "distance left {left}");
    let r = w1.report().expect("reports");
    assert!((num(&r, &["bodies", "AB", "angle"]) - th).abs() < 1e-9);
    assert!((num(&r, &["bodies", "AB", "omega"]) - 3.0).abs() < 1e-12);
    w2.destroy().expect("destroys");
    assert!(w2.frames().is_err(), "a destroyed widget refuses calls");
    let f = w1.frames().expect("alive");
    next_frame().await;
    w1.set_overlay("velocity", true).expect("overlay");
    next_frame().await;
    next_frame().await;
    assert!(w1.frames().expect("alive") > f, "the other widget keeps drawing");
    assert!(w1.set_overlay("nonsense", true).is_err());
}
