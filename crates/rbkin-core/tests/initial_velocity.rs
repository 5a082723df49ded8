//! Stated initial velocities that the joints do not allow (issue 19, item 5) are changed as
//! an ideal impulse of the joints would change them: the projection in the metric of the
//! masses, which keeps every momentum the joints do not resist. Against the
//! impulse–momentum answer of a bar pinned at one end and given a translation: its angular
//! momentum about the pin is kept, m v (L/2) = I_O ω⁺, so ω⁺ = 3v/(2L) in any units (a
//! Euclidean correction, which adds m/s to rad/s, gives v (L/2)/(1 + L²/4) instead).

use serde_json::{json, Value};

const M: f64 = 2.0;
const L: f64 = 1.2;
const V: f64 = 2.0;

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{what}: {a} != {b} (difference {:e})", a - b);
}

/// A uniform bar (M, L) pinned at O = (0, 0), lying along x, its centre given the velocity
/// (0, `v`) and ω = `w`; in metres and radians, or in cm and degrees (`cm`).
fn pinned_bar(v: f64, w: f64, cm: bool) -> Value {
    let k = if cm { 100.0 } else { 1.0 };
    let a = if cm { 180.0 / std::f64::consts::PI } else { 1.0 };
    json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "units": { "length": if cm { "cm" } else { "m" }, "angle": if cm { "deg" } else { "rad" } },
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "position": [k * L / 2.0, 0], "points": { "O": [0, 0], "P": [k * L, 0] },
                     "mass": M, "inertia": M * (k * L) * (k * L) / 12.0, "velocity": [0, k * v], "omega": a * w }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }]
    })
}

fn load(v: &Value) -> rbkin_core::Scene {
    rbkin_core::load(&v.to_string()).unwrap_or_else(|e| panic!("the scene loads: {e}"))
}

#[test]
fn a_pinned_bar_given_a_translation_keeps_its_angular_momentum_about_the_pin() {
    let w = 3.0 * V / (2.0 * L);
    for cm in [false, true] {
        let s = load(&pinned_bar(V, 0.0, cm));
        let st = s.initial_state().expect("the initial state");
        close(st.qd[2], w, 1e-12, &format!("ω⁺ (cm: {cm})"));
        close(st.qd[0], 0.0, 1e-12, "v_x⁺");
        close(st.qd[1], w * L / 2.0, 1e-12, "v_y⁺ = 3v/4");
        // Angular momentum about the pin, before and after.
        let io = M * L * L / 3.0;
        close(io * st.qd[2], M * V * L / 2.0, 1e-12, "H_O");
        // The warning gives the body's values before and after, in SI.
        let warn = s.warnings.join("\n");
        assert!(warn.contains("`bar`") && warn.contains("ideal impulse"), "{warn}");
        assert!(warn.contains("v (0, 2) → (0, 1.5) m/s") && warn.contains("ω 0 → 2.5 rad/s"), "{warn}");
        let r = s.analyze(0.0).expect("the report");
        assert!(r.warnings.iter().any(|x| x.contains("ω 0 → 2.5 rad/s")), "{:?}", r.warnings);
        close(r.bodies["bar"].omega, w, 1e-12, "the report's ω");
        // The run starts there.
        let run = s.simulation(Some(0.1), Some(0.05)).expect("runs");
        close(run.samples[0].qd[2], w, 1e-12, "the run's ω(0)");
        assert!(run.last.warnings.iter().any(|x| x.contains("ω 0 → 2.5 rad/s")), "{:?}", run.last.warnings);
    }
}

#[test]
fn consistent_initial_velocities_are_kept_without_a_warning() {
    let w = 1.7;
    let s = load(&pinned_bar(w * L / 2.0, w, false));
    let st = s.initial_state().expect("the initial state");
    close(st.qd[2], w, 1e-14, "ω");
    close(st.qd[1], w * L / 2.0, 1e-14, "v_y");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn strict_initial_velocities_refuse_at_the_json_path() {
    let mut v = pinned_bar(V, 0.0, false);
    v["initial_velocity"] = json!("strict");
    let e = rbkin_core::load(&v.to_string()).expect_err("strict refuses");
    assert_eq!(e.problems.len(), 1, "{e}");
    assert_eq!(e.problems[0].path, "$.bodies[0].velocity");
    assert!(e.problems[0].message.contains("`initial_velocity` is strict") && e.problems[0].message.contains("ω 0 → 2.5 rad/s"), "{e}");
    // Consistent ones pass under strict.
    let mut ok = pinned_bar(1.7 * L / 2.0, 1.7, false);
    ok["initial_velocity"] = json!("strict");
    load(&ok);
    // And an unknown value is refused at its path.
    v["initial_velocity"] = json!("loose");
    let e = rbkin_core::load(&v.to_string()).expect_err("unknown value");
    assert_eq!(e.problems[0].path, "$.initial_velocity", "{e}");
}

/// The bar drives a massless link PQ whose end Q runs in a horizontal slot: the link has no
/// mass, so the impulse that fixes the bar's velocities is the pin's alone and ω⁺ is still
/// 3v/(2L); the link takes what the joints need, ω_link = −ω L / (Q − P)_x from the slot
/// (v_Q vertical = 0).
#[test]
fn a_massless_link_takes_what_the_joints_need_and_leaves_the_bars_momentum_alone() {
    let (dx, dy) = (0.3, -0.4);
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "ground": { "points": { "O": [0, 0], "S": [0, dy] }, "lines": { "slot": { "through": "S", "direction": [1, 0] } } },
        "bodies": [
            { "name": "bar", "position": [L / 2.0, 0], "points": { "O": [0, 0], "P": [L, 0] },
              "mass": M, "inertia": M * L * L / 12.0, "velocity": [0, V] },
            { "name": "link", "points": { "P": [L, 0], "Q": [L + dx, dy] } }
        ],
        "joints": [
            { "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" },
            { "type": "pin", "name": "P", "a": "link.P", "b": "bar.P" },
            { "type": "pin_in_slot", "name": "Q", "point": "link.Q", "line": "ground.slot" }
        ]
    });
    let s = load(&v);
    assert!(s.is_dynamic());
    let st = s.initial_state().expect("the initial state");
    let w = 3.0 * V / (2.0 * L);
    close(st.qd[2], w, 1e-12, "bar ω⁺");
    close(st.qd[5], -w * L / dx, 1e-10, "link ω⁺");
}
