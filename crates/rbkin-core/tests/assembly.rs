//! Scenes mean what they draw: when assembling moves the drawn pose, the loader says what
//! it moved and which joints did not hold as drawn; `"assembly": "strict"` refuses it.

use rbkin_core::load;
use serde_json::{json, Value};

/// A pendulum bar O–P pinned at O, whose pin point on the bar is drawn `gap` to the right
/// of the ground's O.
fn bar(gap: f64, assembly: Option<&str>) -> Value {
    let mut v = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "bar", "points": { "O": [gap, 0], "P": [gap, -1] } } ],
        "joints": [ { "type": "pin", "name": "hinge", "a": "bar.O", "b": "ground.O" } ],
        "drivers": [ { "name": "swing", "target": { "type": "angle", "body": "bar" }, "law": { "type": "rate", "rate": 1 } } ]
    });
    if let Some(a) = assembly {
        v["assembly"] = json!(a);
    }
    v
}

#[test]
fn a_point_drawn_off_its_joint_is_moved_and_said() {
    let s = load(&bar(0.02, None).to_string()).expect("it assembles");
    let w = s.warnings.join("\n");
    assert!(w.contains("joint `hinge` (pin) does not hold as drawn") && w.contains("0.02"), "{w}");
    // The whole bar moves 2 cm left: both its points are listed, from and to.
    assert!(w.contains("moved bar.O by 0.02") && w.contains("from (0.02, 0) to (0, 0)"), "{w}");
    assert!(w.contains("moved bar.P"), "{w}");
    // The report carries them.
    let r = s.analyze(0.5).expect("report");
    assert!(r.warnings.iter().any(|x| x.contains("hinge")), "{:?}", r.warnings);
}

#[test]
fn a_pose_drawn_right_has_no_warning() {
    let s = load(&bar(0.0, None).to_string()).expect("it assembles");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    // Rounding far below the tolerance (1e-6 of the size) is not worth a word.
    let s = load(&bar(1e-9, None).to_string()).expect("it assembles");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn strict_assembly_refuses_a_pose_that_needs_moving() {
    let e = load(&bar(0.02, Some("strict")).to_string()).expect_err("strict refuses it");
    let p = &e.problems;
    assert!(p.iter().all(|x| x.path == "$.joints") && p.iter().any(|x| x.message.contains("`assembly` is strict") && x.message.contains("hinge")), "{p:?}");
    assert!(load(&bar(0.0, Some("strict")).to_string()).is_ok());
    let e = load(&bar(0.0, Some("loose")).to_string()).expect_err("an unknown mode");
    assert!(e.problems.iter().any(|x| x.path == "$.assembly"), "{:?}", e.problems);
}

#[test]
fn a_driver_rate_may_carry_its_own_unit() {
    // 60 rpm is 2π rad/s, whatever the scene's angle unit; 90 deg/s in a scene whose angles
    // are degrees anyway is π/2 rad/s.
    let mut v = bar(0.0, None);
    v["drivers"][0]["law"]["rate"] = json!(60);
    v["drivers"][0]["rate_unit"] = json!("rpm");
    let r = load(&v.to_string()).expect("loads").analyze(0.1).expect("report");
    assert!((r.bodies["bar"].omega - 2.0 * std::f64::consts::PI).abs() < 1e-12, "{}", r.bodies["bar"].omega);
    v["units"] = json!({ "angle": "deg" });
    v["drivers"][0]["law"]["rate"] = json!(90);
    v["drivers"][0]["rate_unit"] = json!("deg/s");
    let r = load(&v.to_string()).expect("loads").analyze(0.1).expect("report");
    assert!((r.bodies["bar"].omega - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // A speed for an angle is an error at the field.
    v["drivers"][0]["rate_unit"] = json!("cm/s");
    let e = load(&v.to_string()).expect_err("wrong dimension");
    assert!(e.problems.iter().any(|p| p.path == "$.drivers[0].rate_unit" && p.message.contains("angular rate")), "{:?}", e.problems);
}
