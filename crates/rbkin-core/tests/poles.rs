//! Acceleration poles and inflection circles ([`rbkin_core::ic::acceleration_pole`],
//! [`rbkin_core::ic::inflection_circle`]), checked against closed forms and against the
//! properties that define them, evaluated independently from the solved motion.

mod mechanisms;

use mechanisms::load;
use rbkin_core::math::Vec2;
use serde_json::{json, Value};

fn wheel(rate: f64, accel: f64) -> Value {
    json!({ "format": "rbkin-scene", "version": 1,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "wheel", "points": { "O": [0, 0.25], "P": [0, 0.5] } } ],
        "joints": [ { "type": "rolling", "name": "C", "wheel": { "center": "wheel.O", "radius": 0.25 }, "line": "ground.floor" } ],
        "drivers": [ { "target": { "type": "point", "point": "wheel.O", "axis": "x" }, "law": { "type": "acceleration", "rate": rate, "accel": accel } } ] })
}

fn v2(v: &Value) -> Vec2 {
    Vec2::new(v[0].as_f64().expect("x"), v[1].as_f64().expect("y"))
}

/// A wheel (r) rolling at a steady speed: its centre has no acceleration, so it is the
/// pole; the centre moves on a straight line (an inflection everywhere) and the contact
/// point has a cusp, so the inflection circle is the circle on the radius from the
/// contact point to the centre, diameter r, and a_C = r ω² (toward O) = ω² × diameter.
#[test]
fn a_wheel_rolling_steadily_has_its_pole_at_the_centre_and_the_inflection_circle_on_its_radius() {
    let r = 0.25;
    let scene = load(wheel(0.8, 0.0));
    let rep = serde_json::to_value(scene.analyze(0.5).expect("analyses")).expect("json");
    let b = &rep["bodies"]["wheel"];
    let o = Vec2::new(0.8 * 0.5, r);
    assert!((v2(&b["acceleration_pole"]) - o).norm() < 1e-12, "pole {}", b["acceleration_pole"]);
    let ic = &b["inflection_circle"];
    assert!((v2(&ic["centre"]) - Vec2::new(o.x, r / 2.0)).norm() < 1e-12, "inflection centre {}", ic["centre"]);
    assert!((ic["diameter"].as_f64().expect("d") - r).abs() < 1e-12);
    let w: f64 = 0.8 / r;
    assert!((v2(&b["ic_acceleration"]) - Vec2::new(0.0, r * w * w)).norm() < 1e-12);
}

/// The defining properties, on bodies in general plane motion of other mechanisms: the
/// material point at the pole has zero acceleration, and every point of the inflection
/// circle has acceleration along its velocity (no normal part), read from the solved
/// state with the rigid-body formula at each point, not from the pole's formula. Checked
/// on a wheel speeding up (a = r α ≠ 0) and the coupler of a four-bar.
#[test]
fn the_pole_has_no_acceleration_and_the_inflection_circle_no_normal_acceleration() {
    let fourbar = json!({ "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "A": [0, 0], "D": [0.6, 0] } },
        "bodies": [
            { "name": "crank", "points": { "A": [0, 0], "B": [0.1, 0.2] } },
            { "name": "coupler", "points": { "B": [0.1, 0.2], "C": [0.55, 0.35] } },
            { "name": "rocker", "points": { "C": [0.55, 0.35], "D": [0.6, 0] } } ],
        "joints": [ { "type": "pin", "a": "ground.A", "b": "crank.A" }, { "type": "pin", "a": "crank.B", "b": "coupler.B" },
                    { "type": "pin", "a": "coupler.C", "b": "rocker.C" }, { "type": "pin", "a": "rocker.D", "b": "ground.D" } ],
        "drivers": [ { "target": { "type": "angle", "body": "crank" }, "law": { "type": "acceleration", "rate": 3.0, "accel": 5.0 } } ] });
    let mut checked = 0;
    for (scene, t, bodies) in [(wheel(0.6, 1.5), 0.3, vec!["wheel"]), (fourbar, 0.2, vec!["coupler"])] {
        let scene = load(scene);
        let rep = serde_json::to_value(scene.analyze(t).expect("analyses")).expect("json");
        for name in bodies {
            let b = &rep["bodies"][name];
            let (r, v, acc) = (v2(&b["position"]), v2(&b["velocity"]), v2(&b["acceleration"]));
            let (w, al) = (b["omega"].as_f64().expect("ω"), b["alpha"].as_f64().expect("α"));
            let k = |d: Vec2| Vec2::new(-d.y, d.x);
            let vel_at = |p: Vec2| v + k(p - r) * w;
            let acc_at = |p: Vec2| acc + k(p - r) * al - (p - r) * (w * w);
            let scale = 1.0 + acc.norm();
            let pole = v2(&b["acceleration_pole"]);
            assert!(acc_at(pole).norm() < 1e-9 * scale, "{name}: acceleration at the pole {:?}", acc_at(pole));
            let ic = v2(&b["ic"]);
            assert!(vel_at(ic).norm() < 1e-9 * (1.0 + v.norm()));
            let circle = &b["inflection_circle"];
            let (c, d) = (v2(&circle["centre"]), circle["diameter"].as_f64().expect("d"));
            assert!(((c - ic).norm() - d / 2.0).abs() < 1e-9 * (1.0 + d), "{name}: the circle passes through the centre");
            for j in 0..12 {
                let th = j as f64 * std::f64::consts::TAU / 12.0 + 0.1;
                let p = c + Vec2::new(th.cos(), th.sin()) * (d / 2.0);
                let vp = vel_at(p);
                if vp.norm() < 1e-6 {
                    continue;
                }
                let normal = Vec2::new(-vp.y, vp.x) / vp.norm();
                assert!(acc_at(p).dot(&normal).abs() < 1e-8 * scale, "{name}: normal acceleration {} at {p:?}", acc_at(p).dot(&normal));
                checked += 1;
            }
            // The centre's material acceleration is ω² times the diameter, along it.
            let a_ic = v2(&b["ic_acceleration"]);
            assert!((a_ic - (c - ic) * (2.0 * w * w)).norm() < 1e-9 * scale);
        }
    }
    assert!(checked >= 22, "points checked: {checked}");
}

/// A body turning about a fixed pivot: its pole is the pivot and its inflection circle
/// shrinks to the pivot (every point moves on a circle), so none is reported.
#[test]
fn a_crank_has_its_pole_at_the_pivot_and_no_inflection_circle() {
    let scene = load(json!({ "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0.1, 0.2] } },
        "bodies": [ { "name": "crank", "points": { "O": [0.1, 0.2], "A": [0.4, 0.3] } } ],
        "joints": [ { "type": "pin", "a": "ground.O", "b": "crank.O" } ],
        "drivers": [ { "target": { "type": "angle", "body": "crank" }, "law": { "type": "acceleration", "rate": 2.0, "accel": -3.0 } } ] }));
    let rep = serde_json::to_value(scene.analyze(0.4).expect("analyses")).expect("json");
    let b = &rep["bodies"]["crank"];
    assert!((v2(&b["acceleration_pole"]) - Vec2::new(0.1, 0.2)).norm() < 1e-12, "{}", b["acceleration_pole"]);
    assert!(b["inflection_circle"].is_null(), "{}", b["inflection_circle"]);
}
