//! Recording-only events change nothing: for every kinetics scene the site ships
//! (`www/scenes/**`), a run with extra events that have no actions — at random instants,
//! and at the very instants of the run's own automatic events (a contact that opens,
//! closes, bounces, slides or rolls), where firing only one of two simultaneous crossings
//! would cancel a switch — gives the same automatic events at the same times and the same
//! final state.
//!
//! "The same" is to the integrator's accuracy, not to rounding: an event makes the
//! adaptive integrator stop at its instant and restart, which changes the step sequence,
//! so the two runs differ by the local error control (relative tolerance 1e-11 per step):
//! the bound below is 1e-6 of the state's scale, a million times that, and far below what
//! a cancelled or reordered switch does (a disk left sliding against its slip gains joules
//! within seconds).

use rbkin_core::simulate::{SimOptions, Simulator};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Scenes of our own with automatic switches (written out, not shipped): a disk thrown
/// onto a rough floor with backspin (it slides, then rolls), one dropped onto a floor
/// with restitution 1/2 (it bounces, then the contact closes), and the test scene of a
/// block whose events remove and add joints.
fn own_scenes() -> Vec<(String, Value)> {
    let slide = json!({ "format": "rbkin-scene", "version": 1, "duration": 1.5,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "disk", "position": [0, 0.1], "mass": 1, "inertia": 0.005, "velocity": [2, 0], "omega": 15, "points": { "G": [0, 0.1] } } ],
        "joints": [ { "type": "rolling", "name": "C", "wheel": { "center": "disk.G", "radius": 0.1 }, "line": "ground.floor",
                      "friction": { "static": 0.3, "kinetic": 0.25 } } ] });
    let bounce = json!({ "format": "rbkin-scene", "version": 1, "duration": 1.5,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "ball", "position": [0, 0.4], "mass": 1, "inertia": 0.005, "velocity": [0.5, 0], "points": { "G": [0, 0.4] } } ],
        "joints": [ { "type": "rolling", "name": "C", "wheel": { "center": "ball.G", "radius": 0.1 }, "line": "ground.floor", "unilateral": { "restitution": 0.5 } } ] });
    // A block that strikes a curb, pivots about a pin an event adds and lands back on the
    // floor another event puts back (events that change the system).
    let block = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/block-tips.json");
    let block: Value = serde_json::from_str(&std::fs::read_to_string(block).expect("scene")).expect("json");
    vec![("own: sliding disk".into(), slide), ("own: bouncing disk".into(), bounce), ("own: block striking a curb".into(), block)]
}

fn scenes() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../www/scenes");
    let mut out = Vec::new();
    for dir in ["concepts", "lecture"] {
        let mut v: Vec<PathBuf> = std::fs::read_dir(root.join(dir))
            .expect("scene folder")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect();
        v.sort();
        out.extend(v);
    }
    out
}

/// Final (q, q̇) and the automatic events (name, t) of a run to `until`, or None when the
/// scene does not simulate (no masses: a kinematic figure).
#[allow(clippy::type_complexity)]
fn run(scene: &Value, until: f64) -> Option<(Vec<f64>, Vec<f64>, Vec<(String, f64)>)> {
    let scene = rbkin_core::load(&scene.to_string()).ok()?;
    let mut sim = Simulator::new(&scene.model, SimOptions::default()).ok()?;
    sim.advance(until).ok()?;
    let user: Vec<&str> = scene.model.events.iter().map(|e| e.name.as_str()).collect();
    let auto = sim.events.iter().filter(|e| !user.contains(&e.name.as_str())).map(|e| (e.name.clone(), e.t)).collect();
    Some((sim.q.clone(), sim.qd.clone(), auto))
}

/// SplitMix64: a fixed stream of instants.
fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn recording_only_events_leave_every_kinetics_scene_unchanged() {
    let mut compared = 0;
    let mut with_switches = 0;
    let shipped = scenes().into_iter().map(|p| {
        let text = std::fs::read_to_string(&p).expect("scene");
        (p.display().to_string(), serde_json::from_str::<Value>(&text).expect("json"))
    });
    for (path, base) in shipped.chain(own_scenes()) {
        let until = base["simulation"]["until"].as_f64().or(base["duration"].as_f64()).unwrap_or(2.0).min(3.0);
        // Stop events end a run early; the runs compared end where the scene's own do.
        let Some((q0, qd0, auto0)) = run(&base, until) else { continue };
        compared += 1;
        if !auto0.is_empty() {
            with_switches += 1;
        }
        let mut next = stream(path.len() as u64);
        let mut extra: Vec<f64> = (0..3).map(|_| until * (0.05 + 0.9 * next())).collect();
        extra.extend(auto0.iter().map(|a| a.1));
        let mut sc = base.clone();
        let mut events = sc["events"].as_array().cloned().unwrap_or_default();
        for (k, t) in extra.iter().enumerate() {
            events.push(json!({ "name": format!("watch {k}"), "quantity": { "type": "time" }, "equals": t }));
        }
        sc["events"] = Value::Array(events);
        let (q1, qd1, auto1) = run(&sc, until).unwrap_or_else(|| panic!("{}: the run with recording-only events fails", path));
        let names0: Vec<&str> = auto0.iter().map(|a| a.0.as_str()).collect();
        let names1: Vec<&str> = auto1.iter().map(|a| a.0.as_str()).collect();
        assert_eq!(names0, names1, "{}: the automatic events changed", path);
        for (a, b) in auto0.iter().zip(&auto1) {
            assert!((a.1 - b.1).abs() <= 1e-6 * (1.0 + a.1), "{}: {} moved from {} to {} s", path, a.0, a.1, b.1);
        }
        let scale = 1.0 + q0.iter().chain(&qd0).fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in q0.iter().chain(&qd0).zip(q1.iter().chain(&qd1)) {
            assert!((x - y).abs() <= 1e-6 * scale, "{}: the final state changed by {} (scale {scale})", path, (x - y).abs());
        }
    }
    assert!(compared >= 15, "kinetics scenes compared: {compared}");
    assert!(with_switches >= 2, "scenes with automatic events: {with_switches}");
}
