//! Events that change the system: `add_joint` (placed where the bodies are, closing
//! plastically), `remove_joint`, `set_velocity`, and chains of them in one run, each against
//! a closed form derived here from impulse–momentum and energy; the event record's keyed
//! shape; the loader's errors and `check` on joints that events add.

use rbkin_core::simulate::{run, EventRecord, Sample, SimOptions};
use rbkin_core::{load, Scene};
use serde_json::{json, Value};
use std::f64::consts::PI;

const G: f64 = 9.81;

fn scene(v: Value) -> Scene {
    load(&v.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{what}: {a}, expected {b}");
}

/// The whole run of a scene to `until`: its samples (every 1/240 s) and events.
fn simulate(s: &Scene, until: f64) -> (Vec<Sample>, Vec<EventRecord>) {
    let (samples, sim) = run(&s.model, until, 0.0, SimOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    (samples, sim.events)
}

fn event<'a>(events: &'a [EventRecord], name: &str) -> &'a EventRecord {
    events.iter().find(|e| e.name == name).unwrap_or_else(|| panic!("no event {name}: {:?}", events.iter().map(|e| &e.name).collect::<Vec<_>>()))
}

fn omega(list: &[(String, f64)], body: &str) -> f64 {
    list.iter().find(|(n, _)| n == body).map(|x| x.1).unwrap_or(f64::NAN)
}

const A: f64 = 1.0;
const M: f64 = 2.0;

/// A uniform square block (side a = 1 m, m = 2 kg, I_G = m a²/6) sliding at `v` on a smooth
/// floor (a slider on the floor line keeps its bottom on the floor and its angle) strikes a
/// small fixed obstruction O with its lower front corner F. The event `hit` removes the
/// floor and adds a pin at F, which then is a pivot; `lands` (the angle back at 0) removes
/// the pivot and puts the floor back; `over` records the instant G is above the pivot
/// (angle −45°); `flat` stops the run when the block lies on its side.
fn block(v: f64) -> Scene {
    let x0 = -0.1 - A / 2.0;
    scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] }, "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "block", "position": [x0, A / 2.0], "mass": M, "inertia": M * A * A / 6.0, "velocity": [v, 0],
                      "points": { "F": [x0 + A / 2.0, 0], "R": [x0 - A / 2.0, 0] },
                      "shapes": [ { "type": "block", "center": [x0, A / 2.0], "width": A, "height": A } ] } ],
        "joints": [ { "type": "slider", "name": "floor", "point": "block.F", "line": "ground.floor" } ],
        "events": [
            { "name": "hit", "quantity": { "type": "position", "point": "block.F", "axis": "x" }, "equals": 0, "direction": "rising",
              "actions": [ { "type": "remove_joint", "joint": "floor" },
                           { "type": "add_joint", "joint": { "type": "pin", "name": "pivot", "a": "block.F", "b": "ground.O" } } ] },
            { "name": "over", "quantity": { "type": "angle", "body": "block" }, "equals": -45, "direction": "falling" },
            { "name": "lands", "quantity": { "type": "angle", "body": "block" }, "equals": 0, "direction": "rising", "after": 0.05,
              "actions": [ { "type": "remove_joint", "joint": "pivot" }, { "type": "add_joint", "joint": "floor" } ] },
            { "name": "flat", "quantity": { "type": "angle", "body": "block" }, "equals": -90, "direction": "falling",
              "actions": [ { "type": "stop" } ] }
        ],
        "units": { "angle": "deg" }
    }))
}

/// The textbook impact-then-pivot, in one run. About the corner F the pin's impulse has no
/// moment and the floor's is gone, so the angular momentum about F is kept:
/// m v (a/2) = I_F ω with I_F = m a²/6 + m a²/2 = 2/3 m a², ω = −3v/(4a) (clockwise), and
/// the energy lost is ½ m v² − ½ I_F ω² = ½ m v² − 3/16 m v² = 5/16 m v². The block tips
/// over iff ½ I_F ω² exceeds the rise of G, m g a (√2 − 1)/2, i.e. v² > 8/3 g a (√2 − 1)
/// (v > 3.292 m/s here). If it tips, at G above the corner (−45°)
/// ω² = ω₀² − 3 g (√2 − 1)/(2a). If not, it falls back and lands flat at angle 0 with
/// ω = +3v/(4a) (no loss in the pivoting), G moving at ω k × (−a/2, a/2) = −3v/8 (1, 1);
/// the smooth floor put back takes the vertical velocity and the spin plastically and
/// leaves v_x = −3v/8: energy ½ m (3v/8)² = 9/128 m v², and the block slides back.
#[test]
fn a_block_striking_an_obstruction_pivots_about_it_and_tips_or_falls_back() {
    for (v, tips) in [(3.0, false), (3.6, true)] {
        assert_eq!(tips, v * v > 8.0 / 3.0 * G * A * (2f64.sqrt() - 1.0), "the tipping criterion");
        let s = block(v);
        // Before the event the pivot holds nothing: the block has one degree of freedom.
        assert_eq!(s.structure.dof, 1, "the pivot is not part of the scene before its event");
        let (samples, events) = simulate(&s, 1.2);
        let hit = event(&events, "hit");
        close(hit.t, 0.1 / v, 1e-9, "time of the strike");
        let w0 = -3.0 * v / (4.0 * A);
        close(omega(&hit.omega_after, "block"), w0, 1e-9, "ω just after the strike");
        let lost = 5.0 / 16.0 * M * v * v;
        close(hit.energy_before - hit.energy_after, lost, 1e-9, "energy lost in the strike");
        // Per action: the floor goes without an impulse, the pivot takes the whole loss.
        assert_eq!(hit.actions.len(), 2);
        let (removed, added) = (&hit.actions[0], &hit.actions[1]);
        assert_eq!((removed.kind, removed.joint.as_deref()), ("remove_joint", Some("floor")));
        assert!(removed.impulses.is_empty() && removed.energy_after == removed.energy_before, "{removed:?}");
        assert_eq!((added.kind, added.joint.as_deref()), ("add_joint", Some("pivot")));
        close(added.energy_before - added.energy_after, lost, 1e-9, "the pivot's energy change");
        // The pivot's impulse on the block: m Δv_G, Δv_G = ω₀ k × (−a/2, a/2) − (v, 0).
        let p = added.impulses["pivot"];
        let dv = [w0 * (-A / 2.0) - v, w0 * (-A / 2.0)];
        close(p[0], M * dv[0], 1e-9, "pivot impulse x");
        close(p[1], M * dv[1], 1e-9, "pivot impulse y");
        assert_eq!(hit.impulses["pivot"], p, "the event's sum over its actions");
        // The report of the instant after the strike: the block turns about the pivot
        // (its centre at O, the floor gone), and gravity's moment about it, m g a/2, gives
        // α = (m g a/2)/I_F = 3g/(4a).
        let r = s.analyze_event("hit").unwrap_or_else(|e| panic!("{e}")).expect("the strike happens");
        let b = &r.bodies["block"];
        let ic = b.ic.expect("a finite centre");
        assert!(ic[0].abs() < 1e-9 && ic[1].abs() < 1e-9, "the centre at the pivot: {ic:?}");
        close(b.alpha, 3.0 * G / (4.0 * A), 1e-9, "α just after the strike");
        let reactions = &r.kinetics.as_ref().expect("kinetics").reactions;
        assert_eq!(reactions.iter().map(|x| x.joint.as_str()).collect::<Vec<_>>(), ["pivot"], "the floor is gone, the pivot holds");
        let phi_min = samples.iter().map(|s| s.q[2]).fold(f64::INFINITY, f64::min);
        if tips {
            let over = event(&events, "over");
            let w2 = w0 * w0 - 3.0 * G * (2f64.sqrt() - 1.0) / (2.0 * A);
            close(omega(&over.omega_before, "block"), -w2.sqrt(), 1e-7, "ω with G above the corner");
            assert!(events.iter().all(|e| e.name != "lands"), "a block that tips does not land back");
            close(event(&events, "flat").t, samples.last().map(|s| s.t).unwrap_or(0.0), 1e-12, "stopped lying on its side");
        } else {
            assert!(events.iter().all(|e| e.name != "over"), "the block never gets G over the corner");
            // Highest rise: ½ I_F ω₀² = m g Δh, G at (a/√2) sin(3π/4 + φ) above the corner.
            let rise = 0.5 * (2.0 / 3.0) * A * A * w0 * w0 / G;
            close((A / 2.0 + rise) * 2f64.sqrt() / A, (3.0 * PI / 4.0 + phi_min).sin(), 1e-6, "highest angle");
            let lands = event(&events, "lands");
            close(omega(&lands.omega_before, "block"), -w0, 1e-7, "ω on landing");
            close(lands.energy_before, hit.energy_after, 1e-8, "no loss while pivoting");
            close(lands.energy_before - lands.energy_after, 3.0 / 16.0 * M * v * v - 9.0 / 128.0 * M * v * v, 1e-7, "energy lost on landing");
            assert_eq!(lands.actions.iter().map(|a| a.kind).collect::<Vec<_>>(), ["remove_joint", "add_joint"]);
            let end = samples.last().expect("samples");
            close(end.qd[0], -3.0 * v / 8.0, 1e-7, "v_x sliding back");
            assert!(end.qd[1].abs() < 1e-9 && end.qd[2].abs() < 1e-9, "flat on the floor: {:?}", end.qd);
            // G slides back from where it landed (the pivot at O: G at (−a/2, a/2)).
            close(end.q[0], -A / 2.0 - 3.0 * v / 8.0 * (end.t - lands.t), 1e-7, "x_G at the end");
            close(end.q[1], A / 2.0, 1e-9, "y_G at the end");
        }
    }
}

/// A rod (m = 1.5 kg, L = 0.8 m) falling flat from rest is caught at t₁ = 0.2 s by a pin
/// added at its end A, where A is then. Just before, v_G = (0, −g t₁) = (0, −v); about A
/// the pin has no moment: m v L/2 = I_A |ω|, I_A = m L²/3, so ω = −3v/(2L) (clockwise,
/// the free end swinging down), v_G after = ω k × (L/2, 0) = (0, −3v/4), the pin's impulse
/// on the rod m (v_G⁺ − v_G⁻) = (0, m v/4), and the energy lost ½ m v² − ½ I_A ω² = m v²/8.
/// A stays where the pin caught it.
#[test]
fn a_falling_rod_caught_by_a_pin_at_its_end_turns_about_it() {
    let (m, l, t1) = (1.5, 0.8, 0.2);
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "P": [5, 5] } },
        "bodies": [ { "name": "rod", "position": [0, 1], "mass": m, "inertia": m * l * l / 12.0,
                      "points": { "A": [-l / 2.0, 1], "B": [l / 2.0, 1] } } ],
        "events": [ { "name": "caught", "quantity": { "type": "time" }, "equals": t1,
                      "actions": [ { "type": "add_joint", "joint": { "type": "pin", "name": "hook", "a": "rod.A", "b": "ground.P" } } ] } ]
    }));
    assert_eq!(s.structure.dof, 3, "a free rod until the hook catches it");
    let (samples, events) = simulate(&s, 0.6);
    let caught = event(&events, "caught");
    let v = G * t1;
    close(omega(&caught.omega_after, "rod"), -3.0 * v / (2.0 * l), 1e-9, "ω after the catch");
    let p = caught.impulses["hook"];
    close(p[0], 0.0, 1e-9, "hook impulse x");
    close(p[1], m * v / 4.0, 1e-9, "hook impulse y");
    close(caught.energy_before - caught.energy_after, m * v * v / 8.0, 1e-9, "energy lost");
    let a_at = [-l / 2.0, 1.0 - 0.5 * G * t1 * t1];
    for smp in samples.iter().filter(|s| s.t > t1) {
        let (x, y, phi) = (smp.q[0], smp.q[1], smp.q[2]);
        let a = [x - l / 2.0 * phi.cos(), y - l / 2.0 * phi.sin()];
        assert!((a[0] - a_at[0]).abs() < 1e-9 && (a[1] - a_at[1]).abs() < 1e-9, "A held where it was caught at t = {}: {a:?}", smp.t);
    }
    // The report of an instant after the catch has the hook's reaction, and the rod's
    // forces balance: hook + m g = m a_G (the frame origin is G).
    let r = s.analyze(0.35).unwrap_or_else(|e| panic!("{e}"));
    let k = r.kinetics.as_ref().expect("kinetics");
    let hook = k.reactions.iter().find(|x| x.joint == "hook").expect("the hook's reaction once it holds");
    let a_g = r.bodies["rod"].acceleration;
    close(hook.force[0], m * a_g[0], 1e-7, "hook force x = m a_Gx");
    close(hook.force[1] - m * G, m * a_g[1], 1e-7, "hook force y − m g = m a_Gy");
    // The rod turns about the hook: its instantaneous centre is there.
    let ic = r.bodies["rod"].ic.expect("a finite centre");
    assert!((ic[0] - a_at[0]).abs() < 1e-9 && (ic[1] - a_at[1]).abs() < 1e-9, "IC {ic:?}, the hook at {a_at:?}");
    let before = s.analyze(0.1).unwrap_or_else(|e| panic!("{e}"));
    assert!(before.kinetics.as_ref().expect("kinetics").reactions.iter().all(|x| x.joint != "hook"), "no hook before the catch");
}

/// `set_velocity` on a free disk (gravity off) at t = 0.5 s: v_G = (1, −2) m/s, ω = 3 rad/s;
/// it then moves uniformly: at t = 1.5 s, G = (1, −2) m and φ = 3 rad, and the energy
/// change is ½ m |v|² + ½ I ω².
#[test]
fn set_velocity_on_a_free_body_sets_its_motion() {
    let (m, i) = (2.0, 0.3);
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "bodies": [ { "name": "disk", "position": [0, 0], "mass": m, "inertia": i, "points": { "G": [0, 0] } } ],
        "events": [ { "name": "kick", "quantity": { "type": "time" }, "equals": 0.5,
                      "actions": [ { "type": "set_velocity", "body": "disk", "velocity": [1, -2], "omega": 3 } ] } ]
    }));
    let (samples, events) = simulate(&s, 1.5);
    let end = samples.last().expect("samples");
    close(end.q[0], 1.0, 1e-9, "x");
    close(end.q[1], -2.0, 1e-9, "y");
    close(end.q[2], 3.0, 1e-9, "φ");
    let kick = &event(&events, "kick").actions[0];
    assert_eq!((kick.kind, kick.body.as_deref()), ("set_velocity", Some("disk")));
    close(kick.energy_after - kick.energy_before, 0.5 * m * 5.0 + 0.5 * i * 9.0, 1e-12, "energy given");
}

/// `set_velocity` that the joints do not allow: a rod (m = 3 kg, L = 1.2 m) hanging at rest
/// from a pin O at its top end (gravity off) is given v_G = (1, 0.5) m/s. The joints change
/// it as the pin's impulse would, and that impulse has no moment about O:
/// I_O ω = m (r_G − O) × v = m (L/2)(1), so ω = 3/(2L), v_G = ω k × (0, −L/2) = (3/4, 0) m/s;
/// the pin's impulse on the rod is m (v_G − v_set) = m (−1/4, −1/2).
#[test]
fn set_velocity_the_pin_does_not_allow_is_projected_as_its_impulse_would() {
    let (m, l) = (3.0, 1.2);
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "rod", "position": [0, -l / 2.0], "mass": m, "inertia": m * l * l / 12.0, "points": { "O": [0, 0] } } ],
        "joints": [ { "type": "pin", "name": "O", "a": "rod.O", "b": "ground.O" } ],
        "events": [ { "name": "push", "quantity": { "type": "time" }, "equals": 0.1,
                      "actions": [ { "type": "set_velocity", "body": "rod", "velocity": [1, 0.5] }, { "type": "stop" } ] } ]
    }));
    let (samples, events) = simulate(&s, 1.0);
    let end = samples.last().expect("samples");
    let w = 3.0 / (2.0 * l);
    close(end.qd[2], w, 1e-9, "ω");
    close(end.qd[0], 0.75, 1e-9, "v_Gx");
    close(end.qd[1], 0.0, 1e-9, "v_Gy");
    let push = &event(&events, "push").actions[0];
    let p = push.impulses["O"];
    close(p[0], -m / 4.0, 1e-9, "pin impulse x");
    close(p[1], -m / 2.0, 1e-9, "pin impulse y");
    assert!(push.description.contains("the joints make it"), "{}", push.description);
    let change = push.velocity.as_ref().expect("the velocity change");
    assert_eq!((change.before, change.set), ([0.0; 3], [1.0, 0.5, 0.0]));
    close(change.after[0], 0.75, 1e-9, "recorded v_Gx after");
    close(change.after[2], w, 1e-9, "recorded ω after");
    close(push.energy_after, 0.5 * m * 0.75 * 0.75 + 0.5 * m * l * l / 12.0 * w * w, 1e-9, "energy after");
}

/// `remove_joint`: a rod pendulum (m = 1 kg, L = 1 m, pinned at its end O) released from
/// rest horizontal, let go of its pin at the bottom. There ½ I_O ω² = m g L/2 gives
/// ω = −√(3g/L) (clockwise) and v_G = ω k × (0, −L/2) = (ω L/2, 0) (the tip at ω L); from
/// then on it is a free body: G = (ω L/2 τ, −L/2 − ½ g τ²) and φ = −π/2 + ω τ, τ the time
/// since the release; no impulse and no energy change at the release.
#[test]
fn a_pendulum_let_go_at_the_bottom_flies_as_a_free_body() {
    let l = 1.0;
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "rod", "position": [l / 2.0, 0], "mass": 1.0, "inertia": l * l / 12.0, "points": { "O": [0, 0] } } ],
        "joints": [ { "type": "pin", "name": "O", "a": "rod.O", "b": "ground.O" } ],
        "events": [ { "name": "bottom", "quantity": { "type": "angle", "body": "rod" }, "equals": -PI / 2.0, "direction": "falling",
                      "actions": [ { "type": "remove_joint", "joint": "O" } ] } ]
    }));
    let (samples, events) = simulate(&s, 1.0);
    let bottom = event(&events, "bottom");
    let w = -(3.0 * G / l).sqrt();
    close(omega(&bottom.omega_before, "rod"), w, 1e-8, "ω at the bottom");
    assert!(bottom.actions[0].impulses.is_empty(), "no impulse");
    close(bottom.energy_after, bottom.energy_before, 1e-12, "no energy change");
    let end = samples.last().expect("samples");
    let tau = end.t - bottom.t;
    close(end.q[0], w * l / 2.0 * tau, 1e-7, "x_G");
    close(end.q[1], -l / 2.0 - 0.5 * G * tau * tau, 1e-7, "y_G");
    close(end.q[2], -PI / 2.0 + w * tau, 1e-7, "φ");
    close(end.qd[0], w * l / 2.0, 1e-7, "v_Gx");
}

/// The record's JSON: `actions` a list of objects, each with its kind, joint or body, energy
/// before and after and its impulses as an object keyed by joint name; the event's
/// `impulses` keyed the same way.
#[test]
fn the_event_record_is_keyed_by_action_and_joint() {
    let (_, events) = simulate(&block(3.0), 0.2);
    let hit = serde_json::to_value(event(&events, "hit")).expect("serializes");
    let actions = hit["actions"].as_array().expect("a list of actions");
    assert_eq!(actions[0]["kind"], "remove_joint");
    assert_eq!(actions[0]["joint"], "floor");
    assert_eq!(actions[1]["kind"], "add_joint");
    assert!(actions[1]["impulses"]["pivot"].is_array(), "{hit}");
    assert!(actions[1]["energy_before"].as_f64().expect("number") > actions[1]["energy_after"].as_f64().expect("number"));
    assert!(hit["impulses"].is_object() && hit["impulses"]["pivot"].is_array(), "{hit}");
    let sum: f64 = actions.iter().map(|a| a["energy_after"].as_f64().unwrap_or(f64::NAN) - a["energy_before"].as_f64().unwrap_or(f64::NAN)).sum();
    close(sum, hit["energy_after"].as_f64().unwrap_or(f64::NAN) - hit["energy_before"].as_f64().unwrap_or(f64::NAN), 1e-12, "actions' changes add up");
}

/// Bad joints in actions are named by their JSON path.
#[test]
fn joint_actions_with_bad_joints_name_their_path() {
    let with = |actions: Value| {
        let text = json!({
            "format": "rbkin-scene", "version": 1,
            "ground": { "points": { "O": [0, 0] } },
            "bodies": [ { "name": "rod", "position": [0.5, 0], "mass": 1, "inertia": 0.1, "points": { "O": [0, 0] } } ],
            "joints": [ { "type": "pin", "name": "O", "a": "rod.O", "b": "ground.O" } ],
            "events": [ { "name": "e", "quantity": { "type": "time" }, "equals": 0.1, "actions": actions } ]
        });
        load(&text.to_string()).err().map(|e| e.to_string()).unwrap_or_default()
    };
    let e = with(json!([{ "type": "remove_joint", "joint": "Q" }]));
    assert!(e.contains("$.events[0].actions[0].joint") && e.contains("unknown joint `Q`"), "{e}");
    let e = with(json!([{ "type": "add_joint", "joint": { "type": "pin", "a": "rod.X", "b": "ground.O" } }]));
    assert!(e.contains("$.events[0].actions[0].joint.a"), "{e}");
    let e = with(json!([{ "type": "add_joint", "joint": { "type": "pin", "name": "O", "a": "rod.O", "b": "ground.O" } }]));
    assert!(e.contains("$.events[0].actions[0].joint.name") && e.contains("exists already"), "{e}");
    let e = with(json!([{ "type": "add_joint", "joint": { "type": "hinge", "a": "rod.O", "b": "ground.O" } }]));
    assert!(e.contains("$.events[0].actions[0].joint"), "{e}");
    let e = with(json!([{ "type": "set_velocity", "body": "rod" }]));
    assert!(e.contains("$.events[0].actions[0]") && e.contains("needs `velocity`"), "{e}");
}

/// A weld added between two free disks (gravity off; m = 1 kg, I_G = 0.1 kg·m² each) joins
/// them where they are: disk 1 from the origin at v = (0, 1) m/s, disk 2 at rest at (1, 0);
/// at t = 0.5 s disk 1 is at (0, 0.5). Momentum is kept: the pair's centre C = (0.5, 0.25)
/// moves at (0, 0.5) m/s; about C, H = Σ m (r − r_C) × (v − v_C) = −0.25 − 0.25 = −0.5
/// kg·m²/s and I_C = 2 (0.1) + 2 (1)(0.3125) = 0.825 kg·m², so both turn at
/// ω = −0.5/0.825 rad/s, and their centres stay √1.25 m apart (the distance of the
/// instant, not of the drawing).
#[test]
fn a_weld_added_between_two_moving_bodies_joins_them_where_they_are() {
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "bodies": [ { "name": "d1", "position": [0, 0], "mass": 1, "inertia": 0.1, "velocity": [0, 1], "points": { "G": [0, 0] } },
                    { "name": "d2", "position": [1, 0], "mass": 1, "inertia": 0.1, "points": { "G": [1, 0] } } ],
        "events": [ { "name": "join", "quantity": { "type": "time" }, "equals": 0.5,
                      "actions": [ { "type": "add_joint", "joint": { "type": "weld", "name": "W", "a": "d1.G", "b": "d2.G" } } ] } ]
    }));
    let (samples, events) = simulate(&s, 1.5);
    let join = event(&events, "join");
    let w = -0.5 / 0.825;
    close(omega(&join.omega_after, "d1"), w, 1e-9, "ω of disk 1");
    close(omega(&join.omega_after, "d2"), w, 1e-9, "ω of disk 2");
    let end = samples.last().expect("samples");
    let (q, qd) = (&end.q, &end.qd);
    close(((q[0] - q[3]).powi(2) + (q[1] - q[4]).powi(2)).sqrt(), 1.25f64.sqrt(), 1e-9, "distance of the centres");
    close(0.5 * (q[0] + q[3]), 0.5, 1e-9, "x_C");
    close(0.5 * (q[1] + q[4]), 0.25 + 0.5 * (end.t - 0.5), 1e-9, "y_C");
    close(qd[2], w, 1e-9, "ω at the end");
    // Energy lost: ½ Σ m v² before (½) minus after (½ 2 |v_C|² + ½ I_C ω²).
    close(join.energy_before - join.energy_after, 0.5 - (0.25 + 0.5 * 0.825 * w * w), 1e-9, "energy lost in the joining");
}
