//! Full-cycle analysis (`rbkin_core::cycle`) against closed forms of the classical
//! linkages, derived here from their geometry: the stroke, limit positions, time ratio and
//! transmission angle of in-line and offset slider-cranks, the swing, time ratio and
//! transmission angle of a crank-rocker, Grashof's classes, the toggle of a double-rocker
//! driven as a crank, and the refusals. The scenes are written inline, each body's drawn
//! `angle` set to the direction of its link so that a body angle is the textbook angle.

use rbkin_core::cycle::{Cycle, CycleError, CycleOptions, Extreme};
use serde_json::{json, Value};
use std::f64::consts::{PI, TAU};

fn load(v: &Value) -> rbkin_core::Scene {
    rbkin_core::load(&v.to_string()).unwrap_or_else(|e| panic!("the test scene loads: {e}\n{v}"))
}

fn cycle(v: &Value) -> Cycle {
    load(v).cycle(&CycleOptions::default()).unwrap_or_else(|e| panic!("the cycle is analysed: {e}"))
}

fn pt(x: f64, y: f64) -> Value {
    json!([x, y])
}

/// `a` and `b` equal to `tol` (absolute).
fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!((got - want).abs() <= tol, "{what}: got {got:.15}, want {want:.15} (difference {:.3e}, tolerance {tol:.1e})", got - want);
}

/// Angles equal modulo 2π.
fn same_angle(what: &str, got: f64, want: f64, tol: f64) {
    let d = (got - want + PI).rem_euclid(TAU) - PI;
    assert!(d.abs() <= tol, "{what}: got {got:.15}, want {want:.15} modulo 2π (difference {d:.3e})");
}

/// A slider-crank: crank OA = r about O = (0, 0) drawn at θ0, rod AB = l, B on the line
/// y = e (direction +x) through a slider block; the crank at `rate` rad/s.
fn slider_crank(r: f64, l: f64, e: f64, theta0: f64, rate: f64) -> Value {
    let a = (r * theta0.cos(), r * theta0.sin());
    let b = (a.0 + (l * l - (e - a.1).powi(2)).sqrt(), e);
    json!({
        "format": "rbkin-scene", "version": 1, "title": "slider-crank",
        "ground": { "points": { "O": [0, 0] }, "lines": { "guide": { "through": [0, e], "direction": [1, 0] } } },
        "bodies": [
            { "name": "crank", "angle": theta0, "points": { "O": [0, 0], "A": pt(a.0, a.1) } },
            { "name": "rod", "points": { "A": pt(a.0, a.1), "B": pt(b.0, b.1) } },
            { "name": "block", "points": { "B": pt(b.0, b.1) } }
        ],
        "joints": [
            { "type": "pin", "name": "O", "a": "ground.O", "b": "crank.O" },
            { "type": "pin", "name": "A", "a": "crank.A", "b": "rod.A" },
            { "type": "pin", "name": "B", "a": "rod.B", "b": "block.B" },
            { "type": "slider", "name": "guide", "point": "block.B", "line": "ground.guide" }
        ],
        "drivers": [ { "name": "motor", "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": rate } } ]
    })
}

/// The point at distance `rb` from `b` and `rd` from `d` on the side where
/// (C − B) × (C − D) has the sign `side`.
fn circles(b: (f64, f64), rb: f64, d: (f64, f64), rd: f64, side: f64) -> (f64, f64) {
    let (ux, uy) = (d.0 - b.0, d.1 - b.1);
    let dist = ux.hypot(uy);
    let (ux, uy) = (ux / dist, uy / dist);
    let x = (rb * rb - rd * rd + dist * dist) / (2.0 * dist);
    let h = (rb * rb - x * x).sqrt();
    for s in [1.0, -1.0] {
        let c = (b.0 + x * ux - s * h * uy, b.1 + x * uy + s * h * ux);
        let cr = (c.0 - b.0) * (c.1 - d.1) - (c.1 - b.1) * (c.0 - d.0);
        if cr * side > 0.0 {
            return c;
        }
    }
    panic!("no assembly on that side")
}

fn dir(from: (f64, f64), to: (f64, f64)) -> f64 {
    (to.1 - from.1).atan2(to.0 - from.0)
}

/// A four-bar: input AB = a about A = (0, 0) drawn at θ0, coupler BC = b, output CD = c
/// about D = (d, 0), on the open branch ((C − B) × (C − D) > 0); the input at `rate`.
fn four_bar(a: f64, b: f64, c: f64, d: f64, theta0: f64, rate: f64) -> Value {
    let (pa, pd) = ((0.0, 0.0), (d, 0.0));
    let pb = (a * theta0.cos(), a * theta0.sin());
    let pc = circles(pb, b, pd, c, 1.0);
    json!({
        "format": "rbkin-scene", "version": 1, "title": "four-bar",
        "ground": { "points": { "A": [0, 0], "D": pt(d, 0.0) } },
        "bodies": [
            { "name": "crank", "angle": dir(pa, pb), "points": { "A": [0, 0], "B": pt(pb.0, pb.1) } },
            { "name": "coupler", "angle": dir(pb, pc), "points": { "B": pt(pb.0, pb.1), "C": pt(pc.0, pc.1) } },
            { "name": "rocker", "angle": dir(pd, pc), "points": { "C": pt(pc.0, pc.1), "D": pt(d, 0.0) } }
        ],
        "joints": [
            { "type": "pin", "name": "A", "a": "ground.A", "b": "crank.A" },
            { "type": "pin", "name": "B", "a": "crank.B", "b": "coupler.B" },
            { "type": "pin", "name": "C", "a": "coupler.C", "b": "rocker.C" },
            { "type": "pin", "name": "D", "a": "rocker.D", "b": "ground.D" }
        ],
        "drivers": [ { "name": "motor", "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": rate } } ]
    })
}

fn stationary(e: &Extreme) {
    assert_eq!(e.at, "stationary", "{e:?} is not a root of the rate");
}

// ------------------------------------------------------------------ slider-cranks

fn check_in_line(c: &Cycle, r: f64, l: f64, theta0: f64, rate: f64) {
    let period = TAU / rate;
    close("period", c.period, period, 1e-15);
    assert!(c.complete && c.periodic, "a slider-crank turns fully and repeats");
    assert_eq!(c.outputs.len(), 1, "{:?}", c.outputs);
    let o = &c.outputs[0];
    assert_eq!((o.body.as_str(), o.motion), ("block", "translation"));
    // The block's travel x_B: l + r with the crank at θ = 0, l − r at θ = π.
    close("stroke = 2r", o.range.range, 2.0 * r, 1e-12);
    close("outer dead centre", o.range.max.value, l + r, 1e-12);
    close("inner dead centre", o.range.min.value, l - r, 1e-12);
    stationary(&o.range.max);
    stationary(&o.range.min);
    assert_eq!(o.limit_positions.len(), 2, "{:?}", o.limit_positions);
    let outer = o.limit_positions.iter().find(|p| p.kind == "max").expect("a max");
    let inner = o.limit_positions.iter().find(|p| p.kind == "min").expect("a min");
    same_angle("crank angle at the outer dead centre", outer.input, 0.0, 1e-9);
    same_angle("crank angle at the inner dead centre", inner.input, PI, 1e-9);
    same_angle("the limit's time", rate * outer.t + theta0, 0.0, 1e-9);
    let tr = o.time_ratio.as_ref().expect("two limit positions give a time ratio");
    close("time ratio", tr.ratio, 1.0, 1e-9);
    close("time of the increasing stroke", tr.time_increasing, period / 2.0, 1e-9);
    close("the strokes fill the period", tr.time_increasing + tr.time_decreasing, period, 1e-12);
    // μ between the rod and the line's normal: cos μ = (r sin θ)/l.
    let t = c.transmission.as_ref().expect("a slider-crank has a transmission angle");
    assert_eq!(t.mechanism, "slider-crank");
    close("least μ", t.angle.min.value, (r / l).acos(), 1e-11);
    close("greatest μ", t.angle.max.value, PI - (r / l).acos(), 1e-11);
    same_angle("crank angle at the least μ", t.angle.min.input, PI / 2.0, 1e-8);
    same_angle("crank angle at the greatest μ", t.angle.max.input, 1.5 * PI, 1e-8);
    close("worst folded μ", t.folded.min.value, (r / l).acos(), 1e-11);
    close("best folded μ", t.folded.max.value, PI / 2.0, 0.0);
    assert_eq!(t.folded.max.at, "crossing");
    let sc = c.slider_crank.as_ref().expect("recognised as a slider-crank");
    close("crank length", sc.crank_length, r, 1e-15);
    close("rod length", sc.rod_length, l, 1e-12);
    close("offset", sc.offset, 0.0, 1e-15);
    assert!(c.four_bar.is_none());
}

#[test]
fn in_line_slider_crank_has_stroke_2r_dead_centres_at_0_and_pi_and_time_ratio_1() {
    let (r, l, theta0, rate) = (0.1, 0.35, 0.6, 3.0);
    let c = cycle(&slider_crank(r, l, 0.0, theta0, rate));
    check_in_line(&c, r, l, theta0, rate);
    // The crank pin runs on its circle: x from −r to r at θ = π and 0.
    let pin = &c.points["crank.A"];
    close("crank pin x max", pin.x.max.value, r, 1e-14);
    close("crank pin x min", pin.x.min.value, -r, 1e-14);
    same_angle("where the crank pin's x is least", pin.x.min.input, PI, 1e-9);
    // Input: the crank angle from θ0 to θ0 + 2π.
    close("input from", c.input.min.value, theta0, 1e-15);
    close("input to", c.input.max.value, theta0 + TAU, 1e-12);
    assert_eq!(c.series.t.len(), 361);
    close("series ends at the period", *c.series.t.last().expect("samples"), TAU / rate, 0.0);
}

#[test]
fn in_line_slider_crank_drawn_at_a_dead_centre_reports_it_once() {
    // Drawn at θ = 0, the outer dead centre is the first and the last instant.
    let (r, l, rate) = (0.05, 0.2, -2.0);
    let c = cycle(&slider_crank(r, l, 0.0, 0.0, rate));
    let o = &c.outputs[0];
    close("stroke", o.range.range, 2.0 * r, 1e-12);
    assert_eq!(o.limit_positions.len(), 2, "one limit at the start, seen from both ends: {:?}", o.limit_positions);
    let outer = o.limit_positions.iter().find(|p| p.kind == "max").expect("a max");
    same_angle("outer dead centre", outer.input, 0.0, 1e-9);
    let inner = o.limit_positions.iter().find(|p| p.kind == "min").expect("a min");
    same_angle("inner dead centre", inner.input, PI, 1e-9);
    close("its time (clockwise crank)", inner.t, PI / 2.0, 1e-9);
    close("time ratio", o.time_ratio.as_ref().expect("ratio").ratio, 1.0, 1e-9);
}

#[test]
fn offset_slider_crank_stroke_limit_positions_time_ratio_and_transmission() {
    let (r, l, e, theta0, rate) = (0.1, 0.35, 0.04, 1.0, 2.0);
    let c = cycle(&slider_crank(r, l, e, theta0, rate));
    let o = &c.outputs[0];
    // Extended (B at √((l+r)² − e²)) and folded (B at √((l−r)² − e²)) dead centres.
    let (far, near) = (((l + r).powi(2) - e * e).sqrt(), ((l - r).powi(2) - e * e).sqrt());
    close("stroke", o.range.range, far - near, 1e-12);
    close("outer dead centre", o.range.max.value, far, 1e-12);
    close("inner dead centre", o.range.min.value, near, 1e-12);
    let (th_out, th_in) = ((e / (l + r)).asin(), PI + (e / (l - r)).asin());
    same_angle("crank angle, outer dead centre", o.range.max.input, th_out, 1e-9);
    same_angle("crank angle, inner dead centre", o.range.min.input, th_in, 1e-9);
    let alpha = (e / (l - r)).asin() - (e / (l + r)).asin();
    let tr = o.time_ratio.as_ref().expect("a time ratio");
    close("time ratio (π + α)/(π − α)", tr.ratio, (PI + alpha) / (PI - alpha), 1e-9);
    close("time of the return toward the crank", tr.time_decreasing, (PI + alpha) / rate, 1e-9);
    close("time of the outward stroke", tr.time_increasing, (PI - alpha) / rate, 1e-9);
    assert_eq!(tr.working, "decreasing", "the slower stroke (toward the crank) is the working one");
    // cos μ = (r sin θ − e)/l: extremes at θ = π/2 and 3π/2.
    let t = c.transmission.as_ref().expect("transmission");
    close("least μ", t.angle.min.value, ((r - e) / l).acos(), 1e-11);
    same_angle("where", t.angle.min.input, PI / 2.0, 1e-8);
    close("greatest μ", t.angle.max.value, (-(r + e) / l).acos(), 1e-11);
    same_angle("where", t.angle.max.input, 1.5 * PI, 1e-8);
    close("worst folded μ", t.folded.min.value, ((r + e) / l).acos(), 1e-11);
    same_angle("where", t.folded.min.input, 1.5 * PI, 1e-8);
    close("offset along k × u", c.slider_crank.as_ref().expect("slider-crank").offset, -e, 1e-15);
}

// ------------------------------------------------------------------ four-bars

#[test]
fn crank_rocker_swing_time_ratio_and_transmission_angle() {
    let (a, b, c, d, theta0, rate) = (0.1, 0.3, 0.25, 0.35, 0.8, 1.5);
    let cy = cycle(&four_bar(a, b, c, d, theta0, rate));
    let fb = cy.four_bar.as_ref().expect("recognised as a four-bar");
    assert_eq!((fb.class, fb.shortest, fb.input_revolves, fb.branch), ("crank-rocker", "input", true, "open"));
    for (got, want) in [(fb.input.length, a), (fb.coupler.length, b), (fb.output.length, c), (fb.ground.length, d)] {
        close("link length", got, want, 1e-12);
    }
    assert_eq!((fb.input.body.as_str(), fb.output.body.as_str()), ("crank", "rocker"));
    close("s + l", fb.s_plus_l, a + d, 1e-12);
    close("p + q", fb.p_plus_q, b + c, 1e-12);
    // Limit positions: crank and coupler in line, A to C = b + a (extended) or b − a (folded).
    let dd = (d, 0.0);
    let c_ext = circles((0.0, 0.0), b + a, dd, c, 1.0);
    let c_fold = circles((0.0, 0.0), b - a, dd, c, 1.0);
    // On the open branch the coupler–rocker cross product keeps its sign: check the side
    // with B on the line AC.
    let side = |pc: (f64, f64), k: f64| {
        let u = (pc.0 / pc.0.hypot(pc.1), pc.1 / pc.0.hypot(pc.1));
        let pb = (k * a * u.0, k * a * u.1);
        (pc.0 - pb.0) * (pc.1 - dd.1) - (pc.1 - pb.1) * (pc.0 - dd.0)
    };
    assert!(side(c_ext, 1.0) > 0.0 && side(c_fold, -1.0) > 0.0, "the closed-form limits are on the open branch");
    let (psi_ext, psi_fold) = (dir(dd, c_ext), dir(dd, c_fold));
    let (th_ext, th_fold) = (dir((0.0, 0.0), c_ext), dir((0.0, 0.0), c_fold) + PI);
    let o = cy.outputs.iter().find(|o| o.body == "rocker").expect("the rocker is an output");
    assert_eq!((o.motion, o.revolves, o.limit_positions.len()), ("rotation", false, 2));
    close("swing", o.range.range, (psi_ext - psi_fold).abs(), 1e-11);
    let (hi, lo) = if psi_ext > psi_fold { ((psi_ext, th_ext), (psi_fold, th_fold)) } else { ((psi_fold, th_fold), (psi_ext, th_ext)) };
    same_angle("rocker's greatest angle", o.range.max.value, hi.0, 1e-11);
    same_angle("rocker's least angle", o.range.min.value, lo.0, 1e-11);
    same_angle("crank angle at the greatest", o.range.max.input, hi.1, 1e-9);
    same_angle("crank angle at the least", o.range.min.input, lo.1, 1e-9);
    // The rocker's angle is also the body's.
    close("rocker body swing", cy.bodies["rocker"].angle.range, o.range.range, 0.0);
    // Time ratio from the crank angles between the two limit positions.
    let sweep = (th_fold - th_ext).rem_euclid(TAU);
    let (slow, fast) = (sweep.max(TAU - sweep), sweep.min(TAU - sweep));
    let tr = o.time_ratio.as_ref().expect("a time ratio");
    close("time ratio", tr.ratio, slow / fast, 1e-9);
    close("slow stroke time", tr.time_increasing.max(tr.time_decreasing), slow / rate, 1e-9);
    // Transmission angle at C: cos μ = (b² + c² − (d ∓ a)²)/(2bc) at θ = 0 and π.
    let mu = |bd: f64| ((b * b + c * c - bd * bd) / (2.0 * b * c)).acos();
    let t = cy.transmission.as_ref().expect("transmission");
    assert_eq!(t.mechanism, "four-bar");
    close("least μ", t.angle.min.value, mu(d - a), 1e-11);
    same_angle("at θ = 0", t.angle.min.input, 0.0, 1e-8);
    close("greatest μ", t.angle.max.value, mu(d + a), 1e-11);
    same_angle("at θ = π", t.angle.max.input, PI, 1e-8);
    close("worst folded", t.folded.min.value, mu(d - a).min(PI - mu(d + a)), 1e-11);
    assert!(cy.toggle.is_none() && cy.complete && cy.periodic);
    close("the crank turns once", cy.bodies["crank"].net_rotation, TAU, 1e-9);
    close("the coupler comes back", cy.bodies["coupler"].net_rotation, 0.0, 1e-9);
}

#[test]
fn stationary_extremes_are_roots_of_their_rates() {
    // Each located extreme, solved again on its own, has a vanishing rate: ω for an angle,
    // α for ω, v for a coordinate, and (by central differences of α) the jerk for α.
    let v = four_bar(0.1, 0.3, 0.25, 0.35, 0.8, 1.5);
    let s = load(&v);
    let cy = s.cycle(&CycleOptions::default()).expect("cycle");
    let nb = s.model.bodies.len();
    let mut checked = 0;
    for (id, b) in s.model.moving_bodies() {
        let bc = &cy.bodies[&b.name];
        let wscale = bc.omega.max.value.abs().max(bc.omega.min.value.abs()).max(1.0);
        let ascale = bc.alpha.max.value.abs().max(bc.alpha.min.value.abs()).max(1.0);
        for e in [&bc.angle.min, &bc.angle.max] {
            if e.at == "stationary" {
                let st = s.solve(e.t).expect("solves");
                assert!(st.frame(id).omega.abs() <= 1e-9 * wscale, "{}: ω = {} at its angle's extreme", b.name, st.frame(id).omega);
                close("the extreme's value", st.frame(id).phi, e.value, 1e-12);
                checked += 1;
            }
        }
        for e in [&bc.omega.min, &bc.omega.max] {
            if e.at == "stationary" {
                let st = s.solve(e.t).expect("solves");
                assert!(st.frame(id).alpha.abs() <= 1e-9 * ascale, "{}: α = {} at its ω's extreme", b.name, st.frame(id).alpha);
                checked += 1;
            }
        }
        for e in [&bc.alpha.min, &bc.alpha.max] {
            if e.at == "stationary" {
                let h = 1e-4;
                let al = |t: f64| s.solve(t).expect("solves").frame(id).alpha;
                let jerk = (al(e.t + h) - al(e.t - h)) / (2.0 * h);
                let jscale = ascale * 1.5;
                assert!(jerk.abs() <= 1e-6 * jscale, "{}: jerk ≈ {jerk} at its α's extreme", b.name);
                close("α there", al(e.t), e.value, 1e-10 * ascale);
                checked += 1;
            }
        }
    }
    for (key, p) in &cy.points {
        let pr = s.model.point_ref(key).expect("a point");
        for (e, k) in [(&p.x.min, 0), (&p.x.max, 0), (&p.y.min, 1), (&p.y.max, 1)] {
            if e.at == "stationary" {
                let st = s.solve(e.t).expect("solves");
                let f = st.frames(nb)[pr.body.0];
                let vel = f.vel(pr.local)[k];
                assert!(vel.abs() <= 1e-9, "{key}: velocity component {k} = {vel} at its coordinate's extreme");
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "only {checked} extremes checked");
}

#[test]
fn grashof_classes_of_several_length_sets() {
    // (a input, b coupler, c output, d ground, drawn input angle): class, shortest, turns.
    let cases = [
        ((0.12, 0.38, 0.30, 0.40, 1.0), ("crank-rocker", "input", true)),
        ((0.30, 0.25, 0.10, 0.35, 0.8), ("crank-rocker", "output", false)),
        ((0.30, 0.35, 0.30, 0.10, 1.5), ("double-crank", "ground", true)),
        ((0.35, 0.20, 0.30, 0.40, 0.8), ("double-rocker", "coupler", false)),
        ((0.20, 0.40, 0.20, 0.40, 1.0), ("change-point", "input", false)),
        ((0.30, 0.30, 0.30, 0.50, 1.0), ("triple-rocker", "input", false)),
    ];
    for ((a, b, c, d, th), (class, shortest, revolves)) in cases {
        let v = four_bar(a, b, c, d, th, 1.0);
        let cy = load(&v).cycle(&CycleOptions { samples: 73, ..Default::default() }).unwrap_or_else(|e| panic!("{a} {b} {c} {d}: {e}"));
        let fb = cy.four_bar.as_ref().expect("a four-bar");
        assert_eq!((fb.class, fb.shortest, fb.input_revolves), (class, shortest, revolves), "lengths {a} {b} {c} {d}");
        let lengths = [a, b, c, d];
        let s = lengths.iter().cloned().fold(f64::INFINITY, f64::min);
        let l = lengths.iter().cloned().fold(0.0, f64::max);
        close("s + l", fb.s_plus_l, s + l, 1e-12);
        assert_eq!(fb.branch, "open");
        if revolves {
            // Grashof's prediction holds: the input turns the whole cycle.
            assert!(cy.complete && cy.toggle.is_none(), "{class}: {:?}", cy.toggle);
        } else if class != "change-point" {
            assert!(!cy.complete && cy.toggle.is_some(), "{class}: the input cannot turn fully");
        }
        if class == "double-crank" {
            let o = &cy.outputs[0];
            assert!(o.revolves && o.limit_positions.is_empty() && o.time_ratio.is_none(), "{o:?}");
            close("the follower turns once", cy.bodies["rocker"].net_rotation, TAU, 1e-9);
        }
    }
}

#[test]
fn double_rocker_driven_as_a_crank_stops_at_its_toggle() {
    // Coupler shortest: the input cannot turn; driven counter-clockwise from 45° it stops
    // where coupler and output fall in line, B to D = b + c: cos θ = (a² + d² − (b + c)²)/(2ad).
    let (a, b, c, d, theta0, rate) = (0.35, 0.2, 0.3, 0.4, PI / 4.0, 2.0);
    let cy = cycle(&four_bar(a, b, c, d, theta0, rate));
    assert_eq!(cy.four_bar.as_ref().expect("four-bar").class, "double-rocker");
    let th = ((a * a + d * d - (b + c).powi(2)) / (2.0 * a * d)).acos();
    let tg = cy.toggle.as_ref().expect("a toggle");
    close("input at the toggle", tg.input, th, 1e-8);
    close("its time", tg.t, (th - theta0) / rate, 1e-8);
    assert!(tg.reached_t <= tg.t && tg.t - tg.reached_t < 1e-6, "{tg:?}");
    assert!(!tg.cause.is_empty());
    assert!(!cy.complete && !cy.periodic);
    close("the span ends there", cy.t_end, tg.reached_t, 0.0);
    close("the series too", *cy.series.t.last().expect("samples"), tg.reached_t, 0.0);
    assert!(cy.series.t.len() < 361 && cy.series.t.windows(2).all(|w| w[1] > w[0]));
    // The transmission angle tends to 180° there (coupler and output extended in line).
    let t = cy.transmission.as_ref().expect("transmission");
    assert!(t.angle.max.value > PI - 1e-3, "{:?}", t.angle.max);
    assert_eq!(t.angle.max.at, "end");
    // Up to the toggle, the input's largest value is the end of the span.
    close("input range", cy.input.max.value, tg.reached_input, 0.0);
}

// ------------------------------------------------------------------ other inputs

#[test]
fn a_harmonic_input_has_its_own_period() {
    // A bar swung about its pivot: φ = A sin ωt; x of its tip (length r) is r at φ = 0 and
    // r cos A at φ = ±A.
    let (amp, w, r) = (0.5, 4.0, 0.2);
    let v = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "bar", "points": { "O": [0, 0], "P": [r, 0] } } ],
        "joints": [ { "type": "pin", "a": "ground.O", "b": "bar.O" } ],
        "drivers": [ { "name": "swing", "target": { "type": "angle", "body": "bar" }, "law": { "type": "harmonic", "amplitude": amp, "omega": w } } ]
    });
    let cy = cycle(&v);
    assert_eq!(cy.law, "harmonic");
    close("period", cy.period, TAU / w, 1e-15);
    assert!(cy.periodic);
    close("input max", cy.input.max.value, amp, 1e-14);
    close("at", cy.input.max.t, PI / 2.0 / w, 1e-10);
    close("input min", cy.input.min.value, -amp, 1e-14);
    close("at", cy.input.min.t, 1.5 * PI / w, 1e-10);
    let bar = &cy.bodies["bar"];
    close("swing", bar.angle.range, 2.0 * amp, 1e-12);
    close("ω max", bar.omega.max.value, amp * w, 1e-11);
    close("α max", bar.alpha.max.value, amp * w * w, 1e-9);
    let tip = &cy.points["bar.P"];
    close("tip x max", tip.x.max.value, r, 1e-14);
    close("tip x min", tip.x.min.value, r * amp.cos(), 1e-14);
    close("tip y max", tip.y.max.value, r * amp.sin(), 1e-14);
    assert!(cy.outputs.is_empty(), "the driven bar is the input, not an output");
}

#[test]
fn a_law_that_does_not_repeat_needs_a_period() {
    let mut v = slider_crank(0.1, 0.3, 0.0, 0.5, 1.0);
    v["drivers"][0]["law"] = json!({ "type": "polynomial", "coefficients": [0.5, 1.0, 0.0] });
    let s = load(&v);
    match s.cycle(&CycleOptions::default()) {
        Err(CycleError::Input(m)) => assert!(m.contains("motor") && m.contains("not periodic") && m.contains("--period"), "{m}"),
        other => panic!("expected an input error, got {other:?}"),
    }
    // With a period of one turn it is the constant-rate crank again.
    let cy = s.cycle(&CycleOptions { period: Some(TAU), ..Default::default() }).expect("with a period");
    close("stroke", cy.outputs[0].range.range, 0.2, 1e-12);
    assert!(cy.periodic);
}

#[test]
fn samples_are_counted_with_both_ends() {
    let s = load(&slider_crank(0.1, 0.3, 0.0, 0.5, 1.0));
    let cy = s.cycle(&CycleOptions { samples: 5, ..Default::default() }).expect("cycle");
    assert_eq!(cy.series.t, vec![0.0, PI / 2.0, PI, 1.5 * PI, TAU]);
    assert_eq!(cy.series.points["block.B"].x.len(), 5);
    // Even from five samples the dead centres are exact: the samples only bracket them.
    close("stroke", cy.outputs[0].range.range, 0.2, 1e-12);
    for bad in [0, 1, 100_001] {
        assert!(matches!(s.cycle(&CycleOptions { samples: bad, ..Default::default() }), Err(CycleError::Input(_))), "{bad} samples");
    }
}

// ------------------------------------------------------------------ refusals

fn input_error(v: &Value, opts: &CycleOptions) -> String {
    match load(v).cycle(opts) {
        Err(CycleError::Input(m)) => m,
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn a_dynamic_scene_is_refused() {
    let v = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "pendulum", "mass": 1, "inertia": 0.01, "position": [0.15, 0], "points": { "O": [0, 0], "G": [0.3, 0] } } ],
        "joints": [ { "type": "pin", "a": "ground.O", "b": "pendulum.O" } ]
    });
    let m = input_error(&v, &CycleOptions::default());
    assert!(m.contains("dynamic") && m.contains("simulate"), "{m}");
}

#[test]
fn an_undriven_scene_is_refused() {
    let mut v = four_bar(0.1, 0.3, 0.25, 0.35, 0.8, 1.0);
    v["drivers"] = json!([]);
    let m = input_error(&v, &CycleOptions::default());
    assert!(m.contains("no driver"), "{m}");
}

#[test]
fn several_drivers_need_a_choice_and_a_constant_driver_has_no_cycle() {
    // A slider-crank with its crank driven and a second (constant, redundant-free) driver
    // would be overdriven; use two cranks side by side instead.
    let mut v = slider_crank(0.1, 0.3, 0.0, 0.5, 1.0);
    v["bodies"].as_array_mut().expect("bodies").push(json!({ "name": "wheel", "points": { "O": [0, 0], "R": [0.1, 0] } }));
    v["joints"].as_array_mut().expect("joints").push(json!({ "type": "pin", "name": "W", "a": "ground.O", "b": "wheel.O" }));
    v["drivers"]
        .as_array_mut()
        .expect("drivers")
        .push(json!({ "name": "hold", "target": { "type": "angle", "body": "wheel" }, "law": { "type": "constant" } }));
    let m = input_error(&v, &CycleOptions::default());
    assert!(m.contains("2 drivers") && m.contains("`motor`") && m.contains("`hold`") && m.contains("--driver"), "{m}");
    let m = input_error(&v, &CycleOptions { driver: Some("hold".into()), ..Default::default() });
    assert!(m.contains("still"), "{m}");
    let m = input_error(&v, &CycleOptions { driver: Some("nope".into()), ..Default::default() });
    assert!(m.contains("unknown driver `nope`"), "{m}");
    let cy = load(&v).cycle(&CycleOptions { driver: Some("motor".into()), ..Default::default() }).expect("the crank's cycle");
    close("stroke", cy.outputs.iter().find(|o| o.body == "block").expect("block").range.range, 0.2, 1e-12);
    assert!(cy.warnings.is_empty(), "a held driver needs no warning: {:?}", cy.warnings);
}

#[test]
fn a_length_at_a_constant_rate_is_not_periodic() {
    let mut v = slider_crank(0.1, 0.3, 0.0, 0.5, 1.0);
    v["drivers"] = json!([{ "name": "push", "target": { "type": "slider_distance", "joint": "guide" }, "law": { "type": "rate", "rate": 0.01 } }]);
    let m = input_error(&v, &CycleOptions::default());
    assert!(m.contains("`push` is not periodic") && m.contains("--period"), "{m}");
}

#[test]
fn the_series_carries_each_output_and_the_transmission_angle_at_every_sample() {
    // Offset slider-crank (r, l, e): the block's travel along its guide is
    // x_B = r cos θ + √(l² − (e − r sin θ)²), and μ, the angle between the rod (B → A) and
    // the guide's normal n = (0, 1), has cos μ = (y_A − y_B)/l = (r sin θ − e)/l.
    let (r, l, e, theta0, rate) = (0.1, 0.35, 0.04, 0.6, 3.0);
    let c = cycle(&slider_crank(r, l, e, theta0, rate));
    let s = &c.series;
    assert_eq!(s.outputs.len(), c.outputs.len());
    let k = c.outputs.iter().position(|o| o.body == "block").expect("the block is an output");
    let mu = s.transmission.as_ref().expect("a slider-crank has a transmission angle");
    for (i, th) in s.input.iter().enumerate() {
        let xb = r * th.cos() + (l * l - (e - r * th.sin()).powi(2)).sqrt();
        close(&format!("travel at sample {i}"), s.outputs[k][i], xb, 1e-10);
        close(&format!("μ at sample {i}"), mu[i], ((r * th.sin() - e) / l).acos(), 1e-10);
    }
}

#[test]
fn a_ladders_centrodes_are_the_classic_circles() {
    // A bar AB (length L) with A on the floor and B on the wall, rocked by a harmonic law:
    // its centre is (x_A, y_B), so the fixed centrode is the circle of radius L about the
    // corner, and in the bar's frame (origin at the midpoint G) the moving centrode is the
    // circle of radius L/2 about G (the two roll on each other, the 2:1 of a Cardan pair).
    let (len, th0): (f64, f64) = (2.0, 0.9);
    let (a, b) = ((len * th0.cos(), 0.0), (0.0, len * th0.sin()));
    let v = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] }, "wall": { "through": [0, 0], "direction": [0, 1] } } },
        "bodies": [ { "name": "ladder", "points": { "A": pt(a.0, a.1), "B": pt(b.0, b.1) } } ],
        "joints": [
            { "type": "pin_in_slot", "name": "foot", "point": "ladder.A", "line": "ground.floor" },
            { "type": "pin_in_slot", "name": "top", "point": "ladder.B", "line": "ground.wall" }
        ],
        "drivers": [ { "name": "rock", "target": { "type": "angle", "body": "ladder" }, "law": { "type": "harmonic", "amplitude": 0.3, "omega": 2.0 } } ]
    });
    let c = load(&v).cycle(&CycleOptions { samples: 61, ..Default::default() }).expect("a cycle");
    let s = &c.series.bodies["ladder"];
    let (mut fixed, mut moving) = (0, 0);
    for (k, (p, q)) in s.centre.iter().zip(&s.centre_local).enumerate() {
        if let Some(p) = p {
            close(&format!("fixed centrode radius at sample {k}"), p[0].hypot(p[1]), len, 1e-9);
            fixed += 1;
        }
        if let Some(q) = q {
            close(&format!("moving centrode radius at sample {k}"), q[0].hypot(q[1]), len / 2.0, 1e-9);
            moving += 1;
        }
    }
    // ω vanishes only at the two turning points of the rocking.
    assert!(fixed >= 57 && moving == fixed, "{fixed} finite centres, {moving} in the body frame");
}
