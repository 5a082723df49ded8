//! Points given by dimensions (`{ "from", "length", "angle" }`) instead of coordinates: the
//! loader places them at from + length (cos angle, sin angle) in world axes, exactly for
//! whole multiples of 90°, follows chains across bodies and the ground, and reports an
//! unknown `from`, a cycle and bad numbers at the point's JSON path.

#![cfg(feature = "dimensions")]

use rbkin_core::load;
use serde_json::{json, Value};

/// Ex. 8.3 with every point after A and E given by its lecture dimension (cm, degrees).
fn ex83_by_dimensions() -> Value {
    json!({
        "format": "rbkin-scene", "version": 1, "units": { "length": "cm", "angle": "deg" },
        "ground": { "points": { "A": [-10, 0], "E": [8, -9] } },
        "bodies": [
            { "name": "AB", "points": { "A": { "from": "ground.A", "length": 0, "angle": 0 }, "B": { "from": "A", "length": 10, "angle": 0 } } },
            { "name": "BD", "points": { "B": { "from": "AB.B", "length": 0, "angle": 0 }, "D": { "from": "B", "length": 15, "angle": 270 } } },
            { "name": "DE", "points": { "D": { "from": "BD.D", "length": 0, "angle": 0 }, "E": { "from": "ground.E", "length": 0, "angle": 0 } } }
        ],
        "joints": [
            { "type": "pin", "name": "A", "a": "ground.A", "b": "AB.A" },
            { "type": "pin", "name": "B", "a": "AB.B", "b": "BD.B" },
            { "type": "pin", "name": "D", "a": "BD.D", "b": "DE.D" },
            { "type": "pin", "name": "E", "a": "DE.E", "b": "ground.E" }
        ],
        "drivers": [ { "name": "crank", "target": { "type": "angle", "body": "AB" }, "law": { "type": "rate", "rate": 171.88733853924697 } } ]
    })
}

#[test]
fn ex83_by_dimensions_is_the_lecture_linkage() {
    let s = load(&ex83_by_dimensions().to_string()).expect("loads");
    assert!(s.warnings.is_empty(), "the dimensions close the loop exactly: {:?}", s.warnings);
    let r = s.analyze(0.0).expect("analyses");
    // Points: B = A + 10 (1, 0) = (0, 0); D = B + 15 (0, −1) = (0, −15), exactly (270° is exact).
    assert_eq!(r.points["BD.D"].position, [0.0, -0.15]);
    assert_eq!(r.points["AB.B"].position, [0.0, 0.0]);
    // The rate is 3 rad/s written in deg/s (3 · 180/π); by hand ω_BD = −1.5, ω_DE = −3.75 rad/s.
    assert!((r.bodies["AB"].omega - 3.0).abs() < 1e-12);
    assert!((r.bodies["BD"].omega + 1.5).abs() < 1e-12, "{}", r.bodies["BD"].omega);
    assert!((r.bodies["DE"].omega + 3.75).abs() < 1e-12, "{}", r.bodies["DE"].omega);
}

#[test]
fn a_dimension_at_any_angle_is_from_plus_length_times_the_direction() {
    let scene = json!({
        "format": "rbkin-scene", "version": 1, "units": { "length": "mm", "angle": "rad" },
        "ground": { "points": { "O": [10, 20], "Q": { "from": "bar.P", "length": 5, "angle": -1.0 } } },
        "bodies": [ { "name": "bar", "points": { "O": [10, 20], "P": { "from": "O", "length": 100, "angle": 0.5 } } } ],
        "joints": [ { "type": "pin", "name": "O", "a": "ground.O", "b": "bar.O" } ]
    });
    let s = load(&scene.to_string()).expect("loads");
    let r = s.analyze(0.0).expect("analyses");
    let p = [0.010 + 0.100 * 0.5f64.cos(), 0.020 + 0.100 * 0.5f64.sin()];
    let got = r.points["bar.P"].position;
    assert!((got[0] - p[0]).abs() < 1e-15 && (got[1] - p[1]).abs() < 1e-15, "{got:?} vs {p:?}");
    // A ground point measured from a body point: Q = P + 5 mm (cos −1, sin −1).
    let q = s.model.body(rbkin_core::model::BodyId(0)).point("Q").expect("Q");
    assert!((q.x - (p[0] + 0.005 * (-1.0f64).cos())).abs() < 1e-15 && (q.y - (p[1] + 0.005 * (-1.0f64).sin())).abs() < 1e-15, "{q:?}");
}

#[test]
fn a_long_chain_of_dimensions_resolves_without_recursion() {
    // 250 points, each 1 cm right of the one before, written in reverse order.
    let mut pts = serde_json::Map::new();
    pts.insert("P0".into(), json!([0, 0]));
    for i in (1..250).rev() {
        pts.insert(format!("P{i}"), json!({ "from": format!("P{}", i - 1), "length": 1, "angle": 0 }));
    }
    let scene = json!({
        "format": "rbkin-scene", "version": 1, "units": { "length": "cm" },
        "ground": { "points": { "P0": [0, 0] } },
        "bodies": [ { "name": "rod", "points": Value::Object(pts) } ],
        "joints": [ { "type": "weld", "name": "W", "a": "ground.P0", "b": "rod.P0" } ]
    });
    let s = load(&scene.to_string()).expect("loads");
    let r = s.analyze(0.0).expect("analyses");
    assert!((r.points["rod.P249"].position[0] - 2.49).abs() < 1e-12);
}

#[test]
fn bad_dimensions_are_reported_at_their_paths() {
    let mut s = ex83_by_dimensions();
    s["bodies"][0]["points"]["B"]["from"] = json!("Q");
    s["bodies"][1]["points"]["D"] = json!({ "from": "B", "length": -15, "angle": 270 });
    s["bodies"][2]["points"]["D"] = json!({ "from": "DE.E", "length": 0, "angle": 0 });
    s["bodies"][2]["points"]["E"] = json!({ "from": "D", "length": 1, "angle": 0 });
    s["ground"]["points"]["E"] = json!({ "from": "nobody.X", "length": 1, "angle": 0 });
    let e = load(&s.to_string()).expect_err("does not load");
    let has = |path: &str, part: &str| e.problems.iter().any(|p| p.path == path && p.message.contains(part));
    assert!(has("$.bodies[0].points.B", "no point `Q` to measure from"), "{e}");
    assert!(has("$.bodies[1].points.D", "\"length\": number ≥ 0"), "{e}");
    assert!(has("$.bodies[2].points.E", "comes back to itself") && has("$.bodies[2].points.D", "comes back to itself"), "{e}");
    assert!(has("$.bodies[1].points.B", "cannot be placed"), "a point measured from one that fails: {e}");
    assert!(has("$.ground.points.E", "no point `nobody.X`"), "{e}");
    // An unknown field, a missing one, a wrong type: the point's path, with the form.
    for bad in [json!({ "from": "A", "length": 10, "angle": 0, "radius": 2 }), json!({ "from": 3, "length": "ten" }), json!({ "from": "A", "length": 10 })] {
        let mut t = ex83_by_dimensions();
        t["bodies"][0]["points"]["B"] = bad.clone();
        let e = load(&t.to_string()).expect_err("does not load");
        assert!(e.problems.iter().any(|p| p.path == "$.bodies[0].points.B" && p.message.contains("a dimension is { \"from\"")), "{bad}: {e}");
    }
    // Neither coordinates nor a dimension: the spec's reader names the point.
    let mut w = ex83_by_dimensions();
    w["bodies"][0]["points"]["B"] = json!("A");
    let e = load(&w.to_string()).expect_err("does not load");
    assert!(e.problems.iter().any(|p| p.path.starts_with("$.bodies[0].points")), "{e}");
}
