//! Events that mean what they say (direction, occurrence, after, report paths, automatic
//! events, the crossing list) and joint coordinates (travel, relative turn, the
//! coincident-point decomposition, contacts), each against a closed form.

use rbkin_core::{load, Scene};
use serde_json::{json, Value};
use std::f64::consts::PI;

fn scene(v: Value) -> Scene {
    load(&v.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

const R: f64 = 0.1;
const L: f64 = 0.3;
const W: f64 = 4.0;
const TH0: f64 = PI / 4.0;

/// An in-line slider-crank (crank R, rod L, pivot O at the origin, bore along x) drawn at
/// crank angle θ₀ = 45° and driven at ω = 4 rad/s counter-clockwise, with `events`.
fn slider_crank(events: Value) -> Scene {
    let (ax, ay) = (R * TH0.cos(), R * TH0.sin());
    let bx = xb(TH0);
    scene(json!({
        "format": "rbkin-scene", "version": 1, "title": "in-line slider-crank",
        "ground": { "points": { "O": [0, 0] }, "lines": { "bore": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [
            { "name": "crank", "points": { "O": [0, 0], "A": [ax, ay] } },
            { "name": "rod", "points": { "A": [ax, ay], "B": [bx, 0] } },
            { "name": "piston", "points": { "B": [bx, 0] } }
        ],
        "joints": [
            { "type": "pin", "name": "O", "a": "ground.O", "b": "crank.O" },
            { "type": "pin", "name": "A", "a": "crank.A", "b": "rod.A" },
            { "type": "pin", "name": "B", "a": "rod.B", "b": "piston.B" },
            { "type": "slider", "name": "bore", "point": "piston.B", "line": "ground.bore" }
        ],
        "drivers": [ { "name": "crank", "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": W } } ],
        "events": events,
        "duration": 2.0
    }))
}

/// Piston position at crank angle θ: x = R cos θ + √(L² − R² sin² θ).
fn xb(th: f64) -> f64 {
    R * th.cos() + (L * L - R * R * th.sin().powi(2)).sqrt()
}

/// The time at which the crank reaches angle θ (> θ₀).
fn time_at(th: f64) -> f64 {
    (th - TH0) / W
}

fn event(name: &str, quantity: Value, direction: &str) -> Value {
    json!({ "name": name, "quantity": quantity, "equals": 0, "direction": direction })
}

fn vx() -> Value {
    json!({ "type": "velocity", "point": "piston.B", "axis": "x" })
}

#[test]
fn a_max_and_a_min_event_on_one_quantity_are_different_instants() {
    // x_B is greatest at θ = 2π (v_x falls through 0) and least at θ = π (v_x rises).
    let s = slider_crank(json!([event("max x", vx(), "falling"), event("min x", vx(), "rising"), event("either", vx(), "any")]));
    let t_max = s.find_event("max x").expect("a value").expect("max happens").t;
    let t_min = s.find_event("min x").expect("a value").expect("min happens").t;
    let t_any = s.find_event("either").expect("a value").expect("either happens").t;
    assert!((t_max - time_at(2.0 * PI)).abs() < 1e-9, "max at {t_max}, want {}", time_at(2.0 * PI));
    assert!((t_min - time_at(PI)).abs() < 1e-9, "min at {t_min}, want {}", time_at(PI));
    assert!((t_any - t_min).abs() < 1e-12);
    // The stroke, from the two reports: 2R.
    let stroke = s.analyze_event("max x").expect("a value").expect("a value").points["piston.B"].position[0]
        - s.analyze_event("min x").expect("a value").expect("a value").points["piston.B"].position[0];
    assert!((stroke - 2.0 * R).abs() < 1e-9, "stroke {stroke}");
}

#[test]
fn occurrence_and_after_pick_later_crossings() {
    let mut second = event("second", vx(), "any");
    second["occurrence"] = json!(2);
    let mut late = event("late", vx(), "any");
    late["after"] = json!(0.7);
    let mut third = event("third", vx(), "any");
    third["occurrence"] = json!(3);
    let s = slider_crank(json!([second, late, third]));
    for name in ["second", "late"] {
        let t = s.find_event(name).expect("a value").expect("happens").t;
        assert!((t - time_at(2.0 * PI)).abs() < 1e-9, "{name} at {t}");
    }
    // The third crossing (θ = 3π) is at 2.16 s, past the 2-s duration: it does not happen,
    // and the explanation says how many crossings there were.
    assert!(s.find_event("third").expect("a value").is_none());
    let why = s.event_miss("third").expect("a value");
    assert!(why.contains("2 crossing(s)") && why.contains("occurrence 3"), "{why}");
}

#[test]
fn a_quantity_that_starts_at_its_value_has_not_crossed() {
    // The crank angle starts at 0 (it is measured from the drawn pose): equals 0 is met at
    // t = 0, which is not a crossing; the angle only grows, so the event never happens.
    let s = slider_crank(json!([event("start", json!({ "type": "angle", "body": "crank" }), "any")]));
    assert!(s.find_event("start").expect("a value").is_none());
    let why = s.event_miss("start").expect("a value");
    assert!(why.contains("0 crossing(s)"), "{why}");
}

#[test]
fn events_on_report_paths_and_accelerations() {
    // The slider's travel rate falls through 0 where x_B is greatest; the piston's
    // acceleration a_x = d²x/dt² vanishes between the dead centres, where the closed form
    // x''(θ) = 0 (θ found here by bisection on the closed form).
    let acc = json!({ "type": "acceleration", "point": "piston.B", "axis": "x" });
    let path = json!({ "type": "report", "path": "joints/bore/travel/rate" });
    let s = slider_crank(json!([event("travel max", path, "falling"), event("a zero", acc, "rising")]));
    let t = s.find_event("travel max").expect("a value").expect("happens").t;
    assert!((t - time_at(2.0 * PI)).abs() < 1e-9, "{t}");
    // x''(θ) by central differences of the closed form, and its zero between π/2 and π
    // where it goes from negative (near the outer end it is −R ω² (1 + R/L)) … to positive.
    let d2 = |th: f64| {
        let h = 1e-4;
        (xb(th + h) - 2.0 * xb(th) + xb(th - h)) / (h * h)
    };
    let (mut lo, mut hi) = (TH0, PI);
    assert!(d2(lo) < 0.0 && d2(hi) > 0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if d2(mid) < 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let ta = s.find_event("a zero").expect("a value").expect("happens").t;
    assert!((ta - time_at(lo)).abs() < 1e-6, "a_x = 0 at {ta}, closed form {}", time_at(lo));
}

#[test]
fn the_event_list_gives_every_crossing_with_its_direction() {
    let s = slider_crank(json!([event("max x", vx(), "falling")]));
    let list = s.event_list().expect("a value");
    let got: Vec<(f64, &str, bool)> = list.iter().map(|e| (e.t, e.direction.expect("a value"), e.counts)).collect();
    assert_eq!(got.len(), 2, "{got:?}");
    assert!((got[0].0 - time_at(PI)).abs() < 1e-9 && got[0].1 == "rising" && !got[0].2, "{got:?}");
    assert!((got[1].0 - time_at(2.0 * PI)).abs() < 1e-9 && got[1].1 == "falling" && got[1].2, "{got:?}");
}

#[test]
fn any_event_name_is_allowed_and_unknown_names_are_listed() {
    let s = slider_crank(json!([event("B.max (x)", vx(), "falling")]));
    assert!(s.find_event("B.max (x)").expect("a value").is_some());
    let e = s.find_event("nope").expect_err("an error").to_string();
    assert!(e.contains("unknown event `nope`") && e.contains("`B.max (x)`"), "{e}");
}

#[test]
fn slider_travel_and_pin_angle_follow_the_closed_form() {
    let s = slider_crank(json!([]));
    for t in [0.1, 0.37, 0.9] {
        let r = s.analyze(t).expect("a value");
        let th = TH0 + W * t;
        let bore = r.joints.iter().find(|j| j.joint == "bore").expect("a value");
        let tr = bore.travel.as_ref().expect("a value");
        let h = 1e-5;
        let rate = (xb(th + W * h) - xb(th - W * h)) / (2.0 * h);
        let acc = (xb(th + W * h) - 2.0 * xb(th) + xb(th - W * h)) / (h * h);
        assert!((tr.s - (xb(th) - xb(TH0))).abs() < 1e-10, "s at {t}");
        assert!((tr.rate - rate).abs() < 1e-7, "ṡ at {t}: {} vs {rate}", tr.rate);
        assert!((tr.acceleration - acc).abs() < 1e-3, "s̈ at {t}: {} vs {acc}", tr.acceleration);
        // A fixed guide: nothing carried, no Coriolis term.
        assert!(tr.acceleration_carried.iter().chain(&tr.acceleration_coriolis).all(|x| x.abs() < 1e-12));
        // The rod's line from A to B points at atan2(−R sin θ, x_B − R cos θ), below +x.
        let rod = r.relative.iter().find(|x| x.body == "rod" && x.from == "A" && x.to == "B").expect("rod A→B");
        let want = (-R * th.sin()).atan2(xb(th) - R * th.cos());
        assert!((rod.direction - want).abs() < 1e-10, "rod direction {} vs {want}", rod.direction);
        // Pin O joins the ground (a) and the crank (b): the ground's angle relative to the
        // crank is −ω t.
        let o = r.joints.iter().find(|j| j.joint == "O").expect("a value");
        assert!((o.angle.expect("a value") + W * t).abs() < 1e-10 && (o.angle_rate.expect("a value") + W).abs() < 1e-10);
        assert!(o.angle_acceleration.expect("a value").abs() < 1e-9);
    }
}

#[test]
fn a_collar_on_a_turning_rod_shows_the_coriolis_term() {
    // A rod turns about O at ω = 2 rad/s; a collar is driven out along it at ṡ = c = 0.5 m/s
    // from s₀ = 0.4 m. In polar terms: a = (s̈ − s ω²) e_r + (s α + 2 ṡ ω) e_θ, so the guide's
    // point under the collar has a_P′ = −s ω² e_r, a_rel = 0, Coriolis 2 ω c e_θ.
    let (w, c, s0) = (2.0, 0.5, 0.4);
    let sc = scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [
            { "name": "rod", "points": { "O": [0, 0], "E": [1, 0] }, "lines": { "axis": { "through": [0, 0], "direction": [1, 0] } } },
            { "name": "collar", "points": { "P": [s0, 0] } }
        ],
        "joints": [
            { "type": "pin", "name": "O", "a": "rod.O", "b": "ground.O" },
            { "type": "slider", "name": "sleeve", "point": "collar.P", "line": "rod.axis" }
        ],
        "drivers": [
            { "name": "turn", "target": { "type": "angle", "body": "rod" }, "law": { "type": "rate", "rate": w } },
            { "name": "out", "target": { "type": "slider_distance", "joint": "sleeve" }, "law": { "type": "rate", "rate": c } }
        ],
        "duration": 1.0
    }));
    let t = 0.3;
    let r = sc.analyze(t).expect("a value");
    let tr = r.joints.iter().find(|j| j.joint == "sleeve").expect("a value").travel.clone().expect("a value");
    let (th, s) = (w * t, s0 + c * t);
    let (er, et) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
    let near = |a: [f64; 2], b: [f64; 2], what: &str| assert!((a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9, "{what}: {a:?} vs {b:?}");
    assert!((tr.s - c * t).abs() < 1e-10 && (tr.rate - c).abs() < 1e-10 && tr.acceleration.abs() < 1e-9, "{tr:?}");
    near(tr.relative_velocity, [c * er[0], c * er[1]], "v_rel");
    near(tr.acceleration_carried, [-s * w * w * er[0], -s * w * w * er[1]], "a_P′");
    near(tr.acceleration_coriolis, [2.0 * w * c * et[0], 2.0 * w * c * et[1]], "Coriolis");
    near(tr.acceleration_relative, [0.0, 0.0], "a_rel");
    let a = r.points["collar.P"].acceleration;
    near(tr.acceleration_point, a, "a_P");
    near(a, [-s * w * w * er[0] + 2.0 * w * c * et[0], -s * w * w * er[1] + 2.0 * w * c * et[1]], "a_P, polar closed form");
}

#[test]
fn gears_report_the_pitch_point_and_the_pitch_line_velocity() {
    // Gear a (R = 0.15) turns at 3 rad/s about (0, 0) and drives gear b (R = 0.05) about
    // (0.2, 0): the pitch point is (0.15, 0), the pitch-line speed 0.45 m/s, and b turns at
    // −9 rad/s; no slip.
    let sc = scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "A": [0, 0], "B": [0.2, 0] } },
        "bodies": [ { "name": "a", "points": { "A": [0, 0] } }, { "name": "b", "points": { "B": [0.2, 0] } } ],
        "joints": [
            { "type": "pin", "name": "axle a", "a": "a.A", "b": "ground.A" },
            { "type": "pin", "name": "axle b", "a": "b.B", "b": "ground.B" },
            { "type": "gear", "name": "mesh", "a": { "center": "a.A", "radius": 0.15 }, "b": { "center": "b.B", "radius": 0.05 } }
        ],
        "drivers": [ { "name": "turn", "target": { "type": "angle", "body": "a" }, "law": { "type": "rate", "rate": 3 } } ],
        "duration": 1.0
    }));
    let r = sc.analyze(0.2).expect("a value");
    assert!((r.bodies["b"].omega + 9.0).abs() < 1e-9);
    let c = r.joints.iter().find(|j| j.joint == "mesh").expect("a value").contact.clone().expect("a value");
    assert!((c.point[0] - 0.15).abs() < 1e-12 && c.point[1].abs() < 1e-12, "{c:?}");
    assert!(c.velocity[0].abs() < 1e-12 && (c.velocity[1] - 0.45).abs() < 1e-12, "{c:?}");
    assert!(c.slip_velocity.abs() < 1e-12);
}

/// A uniform bar (m, length `len`) pinned at its left end O and released from rest lying
/// horizontal, with `events`.
fn pendulum(len: f64, events: Value) -> Scene {
    scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "bar", "position": [len / 2.0, 0], "points": { "O": [0, 0], "E": [len, 0] },
            "mass_properties": { "type": "rod", "mass": 2, "length": len } } ],
        "joints": [ { "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" } ],
        "events": events,
        "duration": 4.0
    }))
}

/// The complete elliptic integral of the first kind K(k), by the arithmetic–geometric mean.
fn ellip_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    PI / (2.0 * a)
}

#[test]
fn a_simulated_swing_honours_the_direction_of_its_events() {
    // Released from the horizontal (θ₀ = 90° from hanging) the bar swings clockwise to the
    // other horizontal and back: ω, starting at 0 (its departure does not count), rises back
    // to 0 at T/2 and falls to 0 at T, with T = 4 √(I_O/(m g d)) K(sin 45°) = 4 √(2L/(3g)) K.
    let len = 1.0;
    let omega = json!({ "type": "omega", "body": "bar" });
    let s = pendulum(len, json!([event("far side", omega.clone(), "rising"), event("back", omega, "falling")]));
    let period = 4.0 * (2.0 * len / (3.0 * 9.81)).sqrt() * ellip_k((0.5f64).sqrt());
    let t_far = s.find_event("far side").expect("a value").expect("happens").t;
    let t_back = s.find_event("back").expect("a value").expect("happens").t;
    assert!((t_far - period / 2.0).abs() < 1e-6 * period, "{t_far} vs {}", period / 2.0);
    assert!((t_back - period).abs() < 1e-6 * period, "{t_back} vs {period}");
    let list = s.event_list().expect("a value");
    let dirs: Vec<(&str, Option<&str>)> = list.iter().take(2).map(|e| (e.name.as_str(), e.direction)).collect();
    assert_eq!(dirs, [("far side", Some("rising")), ("back", Some("falling"))], "{list:?}");
}

#[test]
fn a_simulated_event_on_a_reaction_and_on_its_second_occurrence() {
    // At θ below the horizontal after release from rest: ω² = 3 g sin θ / L (energy),
    // α = 3 g cos θ / (2L); on the bar the pin pushes N = 5/2 m g sin θ toward O along the
    // bar and m g cos θ / 4 against the swing, so its vertical component is
    // F_y = m g (5/2 sin² θ + 1/4 cos² θ). F_y rises through 3/2 m g where sin² θ = 5/9.
    let (len, m, g) = (1.0, 2.0, 9.81);
    let mut second = event("second pass", json!({ "type": "omega", "body": "bar" }), "any");
    second["occurrence"] = json!(2);
    let pull =
        json!({ "name": "pull", "quantity": { "type": "report", "path": "kinetics/reactions/O/force/y" }, "equals": 1.5 * m * g, "direction": "rising" });
    let s = pendulum(len, json!([second, pull]));
    let r = s.analyze_event("pull").expect("a value").expect("the pin pulls with 3/2 m g");
    let th = (5.0f64 / 9.0).sqrt().asin();
    assert!((r.bodies["bar"].angle + th).abs() < 1e-6, "angle {} vs {}", r.bodies["bar"].angle, -th);
    let fy = r.kinetics.as_ref().expect("a value").reactions.iter().find(|x| x.joint == "O").expect("a value").force[1];
    assert!((fy - 1.5 * m * g).abs() < 1e-6 * m * g, "F_y {fy}");
    // The second crossing of ω = 0 (either way; the start at rest does not count) is the
    // return at T.
    let period = 4.0 * (2.0 * len / (3.0 * g)).sqrt() * ellip_k((0.5f64).sqrt());
    let t2 = s.find_event("second pass").expect("a value").expect("happens").t;
    assert!((t2 - period).abs() < 1e-6 * period, "{t2} vs {period}");
}

#[test]
fn an_automatic_event_can_be_named() {
    // A uniform disk (r = 0.1 m) launched sliding at v₀ = 3 m/s without spin on a floor with
    // μk = 0.2: v = v₀ − μ g t, r ω = −2 μ g t (clockwise), so it rolls from t = v₀/(3 μ g).
    let (v0, mu, g, rad) = (3.0, 0.2, 9.81, 0.1);
    let s = scene(json!({
        "format": "rbkin-scene", "version": 1, "units": { "angle": "rad" },
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "disk", "position": [0, rad], "points": { "G": [0, rad] }, "velocity": [v0, 0], "omega": 0,
            "mass_properties": { "type": "disk", "mass": 1, "radius": rad } } ],
        "joints": [ { "type": "rolling", "name": "C", "wheel": { "center": "disk.G", "radius": rad }, "line": "ground.floor",
            "friction": { "static": 0.3, "kinetic": mu } } ],
        "duration": 2.0
    }));
    let r = s.analyze_event("C rolls").expect("a value").expect("it starts rolling");
    let t = v0 / (3.0 * mu * g);
    assert!((r.t - t).abs() < 1e-6, "rolls at {} vs {t}", r.t);
    assert!((r.bodies["disk"].velocity[0] - 2.0 * v0 / 3.0).abs() < 1e-5);
    let e = s.analyze_event("C flies").expect_err("an error").to_string();
    assert!(e.contains("`C rolls`") && e.contains("`C slides`"), "{e}");
}

#[test]
fn the_instantaneous_centre_moves_with_the_velocity_the_report_gives() {
    // The rod's centre P(t), differenced in time, against the report's ic_velocity.
    let s = slider_crank(json!([]));
    let (t, h) = (0.3, 1e-5);
    let ic = |t: f64| s.analyze(t).expect("report").bodies["rod"].ic.expect("finite centre");
    let (a, b) = (ic(t - h), ic(t + h));
    let fd = [(b[0] - a[0]) / (2.0 * h), (b[1] - a[1]) / (2.0 * h)];
    let v = s.analyze(t).expect("report").bodies["rod"].ic_velocity.expect("moving centre");
    assert!((v[0] - fd[0]).abs() < 1e-5 * (1.0 + fd[0].abs()) && (v[1] - fd[1]).abs() < 1e-5 * (1.0 + fd[1].abs()), "{v:?} vs {fd:?}");
    // The crank turns about its fixed pivot: its centre does not move.
    let c = s.analyze(t).expect("report").bodies["crank"].ic_velocity.expect("ω ≠ 0");
    assert!(c[0].hypot(c[1]) < 1e-12, "{c:?}");
}

/// The disk of `an_automatic_event_can_be_named`, with `events`.
fn sliding_disk(events: Value) -> Scene {
    let (v0, mu, rad) = (3.0, 0.2, 0.1);
    scene(json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "disk", "position": [0, rad], "points": { "G": [0, rad] }, "velocity": [v0, 0], "omega": 0,
            "mass_properties": { "type": "disk", "mass": 1, "radius": rad } } ],
        "joints": [ { "type": "rolling", "name": "C", "wheel": { "center": "disk.G", "radius": rad }, "line": "ground.floor",
            "friction": { "static": 0.3, "kinetic": mu } } ],
        "events": events,
        "duration": 1.5
    }))
}

#[test]
fn a_user_event_at_the_instant_of_a_regime_switch_does_not_cancel_it() {
    // Once rolling (from t* = v₀/(3 μ g)) the disk keeps v = 2 v₀/3 and T = ½ m v² + ½ I ω²
    // = ¾ m v² = 3 J/… whether or not a recording-only event fires at t* too.
    let (v0, mu, g) = (3.0, 0.2, 9.81);
    let t_star = v0 / (3.0 * mu * g);
    let v = 2.0 * v0 / 3.0;
    let rolling_t = 0.75 * v * v;
    let slip = json!({ "name": "no slip", "quantity": { "type": "report", "path": "kinetics/contacts/C/slip_velocity" }, "equals": 0 });
    let omega = json!({ "name": "rim speed", "quantity": { "type": "velocity_at", "body": "disk", "at": "disk.G", "axis": "x" }, "equals": 0 });
    let mark = json!({ "name": "mark", "quantity": { "type": "time" }, "equals": t_star });
    for events in [json!([]), json!([mark]), json!([slip]), json!([omega])] {
        let s = sliding_disk(events.clone());
        let run = s.simulation(None, None).unwrap_or_else(|e| panic!("{events}: {e}"));
        let names: Vec<&str> = run.events.iter().map(|e| e.name.as_str()).collect();
        assert!(names.contains(&"C rolls"), "{events}: {names:?}");
        let t_end = run.last.kinetics.as_ref().expect("kinetics").energy.kinetic;
        assert!((t_end - rolling_t).abs() < 1e-6, "{events}: T at the end {t_end}, rolling {rolling_t} ({names:?})");
        assert!((run.last.bodies["disk"].velocity[0] - v).abs() < 1e-6, "{events}");
    }
}
