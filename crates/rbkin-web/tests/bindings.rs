//! The widget's bindings in a real browser (wasm-bindgen-test in headless Chromium): a
//! `Widget` mounts on a canvas, draws with WebGL2, drags, reports and is destroyed without
//! touching a second widget. (The canvas-free functions: crates/rbkin-web-analyses/tests.)
//!   CHROMEDRIVER=/usr/bin/chromedriver cargo test -p rbkin-web --target wasm32-unknown-unknown --features webgl
#![cfg(target_arch = "wasm32")]

use rbkin_web::Widget;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const EX8_3: &str = include_str!("../../../www/scenes/lecture/ex8-3.json");

fn get(v: &JsValue, path: &[&str]) -> JsValue {
    path.iter().fold(v.clone(), |o, k| js_sys::Reflect::get(&o, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED))
}

fn num(v: &JsValue, path: &[&str]) -> f64 {
    get(v, path).as_f64().unwrap_or(f64::NAN)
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
