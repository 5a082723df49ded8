//! Regressions found by fuzzing (`tests/fuzz.rs`): one test per bug, named after what it
//! guards, each with the smallest input that showed it.
//!
//! The contract they hold the core to: a scene either fails to load with problems, or it
//! loads, and then every solve either fails with a `SolveError` or returns finite numbers
//! (a report is JSON, where a NaN or an infinity silently becomes `null`), in bounded time.

mod common;

use rbkin_core::{load, Scene, State};
use serde_json::{json, Value};
use std::time::{Duration, Instant};

fn scene(v: Value) -> Scene {
    load(&v.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

/// Loads `v`, or `None` where the loader refuses it at `at` (refusing a value that cannot
/// be computed with is a fix too); refused for another reason, the test fails.
fn scene_unless_refused_at(v: Value, at: &str) -> Option<Scene> {
    match load(&v.to_string()) {
        Ok(s) => Some(s),
        Err(e) => {
            assert!(e.problems.iter().any(|p| p.path.starts_with(at)), "refused, but not at {at}: {e}");
            None
        }
    }
}

fn assert_finite(s: &State) {
    let bad = common::non_finite_state(s);
    assert!(bad.is_empty(), "Ok state at t = {} with non-finite numbers: {bad:?}", s.t);
}

/// Every number of the report is finite (see `common::non_finite`: in the JSON a NaN or
/// an infinity would be a silent `null`).
fn assert_finite_report(scene: &Scene, t: f64) {
    let Ok(r) = scene.analyze(t) else { return };
    let bad = common::non_finite(&r);
    assert!(bad.is_empty(), "the report at t = {t} has non-finite numbers: {bad:?}");
}

/// A 3 m bar pinned at one end, its angle driven by `law`.
fn pinned_bar(law: Value) -> Value {
    json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "points": { "O": [0, 0], "P": [3, 0] } }],
        "joints": [{ "type": "pin", "a": "bar.O", "b": "ground.O" }],
        "drivers": [{ "target": { "type": "angle", "body": "bar" }, "law": law }]
    })
}

/// Found as: ex8-6 with the pulley's drop acceleration 1.7976931348623157e308.
/// α = f64::MAX turns the acceleration of the frame origin (1.5 m from the pin) into
/// inf and NaN; `solve_at`'s residual checks fold with `f64::max`, which skips NaN, so
/// the state came back Ok with q̈ = [NaN, inf, 1.8e308] and the report with `null`s.
#[test]
fn overflowing_accelerations_are_an_error_not_nan() {
    let law = json!({ "type": "acceleration", "accel": 1.7976931348623157e308 });
    let Some(s) = scene_unless_refused_at(pinned_bar(law), "$.drivers[0].law.accel") else { return };
    if let Ok(st) = s.initial_state() {
        assert_finite(&st);
    }
    if let Ok(st) = s.solve(0.0) {
        assert_finite(&st);
    }
    assert_finite_report(&s, 0.0);
}

/// Found as: the four-bar and ex8-4 with the driver's rate 1.7976931348623157e308.
/// q̇ overflows (NaN, inf) and the velocity check lets it through, as above.
#[test]
fn overflowing_velocities_are_an_error_not_nan() {
    let law = json!({ "type": "rate", "rate": 1.7976931348623157e308 });
    let Some(s) = scene_unless_refused_at(pinned_bar(law), "$.drivers[0].law.rate") else { return };
    if let Ok(st) = s.initial_state() {
        assert_finite(&st);
    }
    assert_finite_report(&s, 0.0);
}

/// Found as: ex8-3 and rolling-gears with a rate of 1e300. q̇ is finite (v_P = 3e300),
/// but q̈ = −ω² r is not, and the report's `speed` = |v| overflows to ∞ (`null`).
#[test]
fn huge_but_finite_velocities_give_a_finite_report_or_an_error() {
    let Some(s) = scene_unless_refused_at(pinned_bar(json!({ "type": "rate", "rate": 1e300 })), "$.drivers[0].law.rate") else { return };
    if let Ok(st) = s.initial_state() {
        assert_finite(&st);
    }
    assert_finite_report(&s, 0.0);
}

/// Found as: the slider-crank with its guide's direction [1e300, 0]. `LineSpec.direction`
/// is normalized by d / |d|, and |d| overflows to ∞ for a component above ~1.3e154, so the
/// line is stored with direction (0, 0): the slider then has no direction, the loader
/// blamed the drivers ("1 driver equation(s) contradict the joints"), and where it
/// loaded the reports carried `check: ∞`. Either the direction is normalized without
/// overflow, or the loader rejects it at its path.
#[test]
fn huge_line_directions_are_normalized_or_rejected() {
    for d in [json!([1e300, 0]), json!([1e200, -1e200]), json!([0, 1.7976931348623157e308])] {
        let text = json!({
            "format": "rbkin-scene", "version": 1,
            "ground": { "lines": { "guide": { "through": [0, -1], "direction": d } } },
            "bodies": [{ "name": "block", "points": { "P": [0, -1] } }],
            "joints": [{ "type": "slider", "name": "S", "point": "block.P", "line": "ground.guide" }],
            "drivers": [{ "target": { "type": "slider_distance", "joint": "S" }, "law": { "type": "rate", "rate": 1 } }]
        })
        .to_string();
        match load(&text) {
            Ok(s) => {
                let dir = s.model.bodies[0].lines[0].dir;
                assert!((dir.norm() - 1.0).abs() < 1e-12, "direction {d}: stored as {dir:?}");
                assert_eq!(s.structure.dof, 0, "direction {d}");
                assert_finite_report(&s, 0.5);
            }
            Err(e) => {
                assert!(e.problems.iter().any(|p| p.path.starts_with("$.ground.lines.guide.direction")), "direction {d}: no problem at the direction: {e}");
                for p in &e.problems {
                    assert!(!p.message.contains("must not be zero"), "direction {d}: it is not zero: {p}");
                }
            }
        }
    }
}

/// The same normalization of a point driver's `direction` (`v.normalize()`).
#[test]
fn huge_driver_directions_are_normalized_or_rejected() {
    let text = json!({
        "format": "rbkin-scene", "version": 1,
        "bodies": [{ "name": "block", "points": { "P": [0, 0] } }],
        "drivers": [
            { "target": { "type": "point", "point": "block.P", "direction": [1e300, 1e300] }, "law": { "type": "rate", "rate": 1 } },
            { "target": { "type": "point", "point": "block.P", "direction": [-1e300, 1e300] }, "law": { "type": "constant" } },
            { "target": { "type": "angle", "body": "block" }, "law": { "type": "constant" } }
        ]
    })
    .to_string();
    match load(&text) {
        Ok(s) => {
            assert_eq!(s.structure.dof, 0);
            let st = s.solve(1.0).expect("a block moved along a diagonal solves");
            assert_finite(&st);
            // It moves 1 m along (1, 1)/√2.
            let r = s.analyze(1.0).expect("solves");
            let p = r.points["block.P"].position;
            assert!((p[0] - 0.5f64.sqrt()).abs() < 1e-9 && (p[1] - 0.5f64.sqrt()).abs() < 1e-9, "{p:?}");
        }
        Err(e) => {
            for p in &e.problems {
                assert!(p.path.starts_with("$.drivers[0].target.direction") || p.path.starts_with("$.drivers[1].target.direction"), "{e}");
                assert!(!p.message.contains("must not be zero"), "the direction is not zero: {p}");
            }
        }
    }
}

/// Found as: a harness run that spent 283 s (release) on one scene — rolling-gears with its
/// floor's direction [1, 100000], which gears the wheel up to ~3e5 rad/s. The continuation
/// takes one Newton solve per 0.05 rad of turn, up to a cap of a million steps per call:
/// `solve(1.0)` on a four-bar cranked at 1e5 rad/s runs ~4.5 s in release and ~220 s in
/// a debug build, then fails with "the constraint residual stays at NaN after 1000001
/// iterations (worst: continuation)", and `find_event` makes such calls over and over.
/// The guard: it answers (either way) within 2 s, and its error says what happened.
#[test]
fn a_huge_driver_rate_fails_fast() {
    let mut v = rbkin_fixtures::crank_rocker();
    v["drivers"][0]["law"]["rate"] = json!(1e5);
    let s = scene(v);
    let (tx, rx) = std::sync::mpsc::channel();
    let started = Instant::now();
    // On a thread, so that a slow answer fails the test instead of stalling the suite.
    std::thread::spawn(move || {
        let _ = tx.send(s.solve(1.0).map(|st| st.t).map_err(|e| e.to_string()));
    });
    match rx.recv_timeout(Duration::from_secs(2)) {
        Ok(Ok(_)) => {}
        Ok(Err(msg)) => assert!(!msg.contains("NaN") && !msg.contains("continuation"), "unclear error: {msg}"),
        Err(_) => panic!("solve(1.0) with a crank at 1e5 rad/s has not answered after {:?}", started.elapsed()),
    }
}

/// Found with the same scenes: a solve error prints its time with `{}`, so a tiny time
/// reads "at t = 0.000…0005 s" with some 300 zeros. Without huge numbers: a 1 m bar whose
/// end P, drawn 1e-10 m short of its reach, is pulled on at 1 m/s says "the mechanism
/// cannot be assembled at t = 0.0000000005255602921736374 s: the constraint residual stays
/// at 2.128e-10 after 50 iterations (worst: O)" — a time that is hard to read, and an
/// account ("cannot be assembled") of what is a limit position.
#[test]
fn solve_errors_print_times_readably() {
    let x0: f64 = 1.0 - 1e-10;
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "points": { "O": [0, 0], "P": [x0, (1.0 - x0 * x0).sqrt()] } }],
        "joints": [{ "type": "pin", "a": "bar.O", "b": "ground.O" }],
        "drivers": [{ "target": { "type": "point", "point": "bar.P", "axis": "x" }, "law": { "type": "rate", "rate": 1 } }]
    }));
    let msg = s.solve(1.0).expect_err("P cannot pass x = 1 m").to_string();
    assert!(!msg.contains("0.00000000"), "{msg}");
}

/// Found as: ex10-6 (the bar released upright) with its stated `omega` 1e300, or
/// 2.6e195. The dynamic scene is simulated; q̇ ~ 1e300 makes q̈ NaN, and the projection
/// step of the integrator factors a NaN Jacobian: nalgebra's SVD panics
/// ("Singular value was NaN", svd.rs:746) out of `Scene::solve` → `Simulator::advance` →
/// `project` → `Kinematics::assemble` → `Factored::new` → `linalg::pinv`.
#[test]
fn a_huge_initial_velocity_in_a_simulation_does_not_panic() {
    for omega in [1e300, 2.6e195, 1e160] {
        let v = json!({
            "format": "rbkin-scene", "version": 1,
            "ground": { "points": { "A": [0, 0] } },
            "bodies": [{ "name": "bar", "position": [0, 0.5], "mass": 1, "inertia": 0.1, "omega": omega,
                         "points": { "A": [0, 0], "E": [0, 1] } }],
            "joints": [{ "type": "pin", "a": "bar.A", "b": "ground.A" }]
        });
        let Some(s) = scene_unless_refused_at(v, "$.bodies[0].omega") else { continue };
        assert!(s.is_dynamic());
        if let Ok(st) = s.solve(0.05) {
            assert_finite(&st);
        }
    }
}

/// Found as: ex10-1 with one spring's stiffness 1.25e182 N/m: `solve(0.05)` ran for over
/// five minutes in release. The integrator caps itself at a million substeps, each a
/// Dormand–Prince step; a stiff spring keeps the step at its floor. This one-body pendulum
/// with a 1e12 N/m spring takes ~5 s in release (minutes in debug), and then says "the
/// mechanism cannot be assembled at t = 0.00528 s: the constraint residual stays at NaN
/// after 1000001 iterations (worst: integration (too many substeps))" — neither part of
/// which describes the problem. The guard: an answer within 3 s that does not blame the
/// assembly.
#[test]
fn a_stiff_spring_fails_fast() {
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1,
        "gravity": [1, -9.81],
        "ground": { "points": { "A": [0, 0], "S": [1, 0] } },
        "bodies": [{ "name": "bar", "position": [0, -0.5], "mass": 1, "inertia": 0.1, "points": { "A": [0, 0], "E": [0, -1] } }],
        "joints": [{ "type": "pin", "a": "bar.A", "b": "ground.A" }],
        "loads": [{ "type": "spring", "a": "ground.S", "b": "bar.E", "stiffness": 1e12 }]
    }));
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(s.solve(0.05).map(|st| st.t).map_err(|e| e.to_string()));
    });
    match rx.recv_timeout(Duration::from_secs(3)) {
        Ok(Ok(_)) => {}
        Ok(Err(msg)) => assert!(!msg.contains("NaN") && !msg.contains("cannot be assembled"), "unclear error: {msg}"),
        Err(_) => panic!("solve(0.05) of a pendulum on a 1e12 N/m spring has not answered after 3 s"),
    }
}

/// Found while sizing the limits: a scene at the body limit (then a chain of 2000 pinned
/// links, each driven; a 250 kB file) took about seven minutes to load in release. The
/// loader's `structure` step ranked Φq with a dense SVD of a 6000 × 6000 matrix, which is
/// cubic. The guard is a hang guard, not a timing: a chain at today's limit
/// ([`rbkin_core::scene::limits::BODIES`]) loads in well under a second in release and in
/// seconds in a debug build on a busy machine; a cubic loader would take minutes. 120 s
/// separates the two without depending on the machine's load.
#[test]
fn a_scene_at_the_body_limit_loads_in_seconds() {
    let n = rbkin_core::scene::limits::BODIES;
    let bodies: Vec<Value> = (0..n).map(|i| json!({ "name": format!("b{i}"), "points": { "P": [i, 0], "Q": [i + 1, 0] } })).collect();
    let joints: Vec<Value> =
        (0..n).map(|i| json!({ "type": "pin", "a": if i == 0 { "ground.O".to_string() } else { format!("b{}.Q", i - 1) }, "b": format!("b{i}.P") })).collect();
    let drivers: Vec<Value> =
        (0..n).map(|i| json!({ "target": { "type": "angle", "body": format!("b{i}") }, "law": { "type": "rate", "rate": 0.1 } })).collect();
    let text = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": bodies, "joints": joints, "drivers": drivers
    })
    .to_string();
    assert!(text.len() < rbkin_core::scene::limits::FILE_BYTES);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(load(&text).map(|s| s.structure.dof).map_err(|e| e.to_string()));
    });
    match rx.recv_timeout(Duration::from_secs(120)) {
        Ok(r) => assert_eq!(r, Ok(0)),
        Err(_) => panic!("a {n}-link chain has not loaded after 120 s (a superlinear loader?)"),
    }
}

/// Found as: ex9-6 with its pull set to 0 (and ex10-2 with its collar removed): a disk at
/// rest on a floor, simulated to t = 1e-7 s. Its velocities are round-off (~1e-38 m/s,
/// ω = 0); `ic::all` calls that motion (its "no relative motion" tolerance is relative
/// to the fastest speed, which is itself round-off), puts the velocity centre at infinity
/// and reports the distance to the contact point as `check: inf` — `null` in the JSON.
/// (At t = 0.1 s the same noise gives `check: 21.55` m, a meaningless number.) Found
/// again, in a driven scene, by the long run: see the second half.
#[test]
fn a_body_at_rest_has_a_finite_ic_check() {
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [{ "name": "disk", "position": [0, 0.16], "mass": 5, "gyration": 0.12, "points": { "G": [0, 0.16] } }],
        "joints": [{ "type": "rolling", "name": "C", "wheel": { "center": "disk.G", "radius": 0.16 }, "line": "ground.floor" }]
    }));
    assert!(s.is_dynamic());
    for t in [0.0, 1e-7, 0.1] {
        assert_finite_report(&s, t);
    }
    // The same in a driven scene, at the instant a body stops: ex8-6 (a pulley rolling down
    // a fixed cord, its centre driven with rate −0.6 m/s and acceleration −2.4 m/s², so at
    // rest at t = −0.25 s) with the cord tilted to (−0.28, −1) gives `check: inf` there
    // (and the lecture's own ex8-6 gives `check: 0.08` m at that instant: noise).
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "A": [-0.08, 0.5] }, "lines": { "cord": { "through": "A", "direction": [-0.2811579306610264, -1] } } },
        "bodies": [{ "name": "pulley", "position": [0, 0], "points": { "B": [0, 0], "C": [-0.08, 0], "D": [0.2, 0] } }],
        "joints": [{ "type": "rolling", "name": "cord", "wheel": { "center": "pulley.B", "radius": 0.08 }, "line": "ground.cord" }],
        "drivers": [{ "name": "drop", "target": { "type": "point", "point": "pulley.B", "axis": "y" },
                      "law": { "type": "acceleration", "rate": -0.6, "accel": -2.4 } }]
    }));
    assert_finite_report(&s, -0.25);
}
