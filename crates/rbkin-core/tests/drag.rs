//! Dragging: the drag target replaces the drivers and the mechanism follows as closely as
//! its joints allow, keeping its assembly branch; afterwards the drivers resume from there.

use rbkin_core::math::Vec2;
use rbkin_core::{Kinematics, SolveOptions};
use serde_json::json;

/// The four-bar of the benchmark workloads (a Grashof crank–rocker), massless, its crank
/// driven at 2 rad/s.
fn four_bar() -> rbkin_core::Scene {
    rbkin_core::load(&rbkin_fixtures::workload_four_bar(false, Some(2.0)).to_string()).expect("loads")
}

fn joint_residual(k: &mut Kinematics, q: &[f64], model: &rbkin_core::Model) -> f64 {
    let rows = k.eval(q, &[], 0.0).expect("evaluates");
    let mut worst: f64 = 0.0;
    let mut r = 0;
    for c in &model.constraints {
        for _ in 0..c.kind.rows() {
            if !c.kind.is_driver() {
                worst = worst.max(rows[r].phi.abs());
            }
            r += 1;
        }
    }
    worst
}

#[test]
fn crank_dragged_through_a_full_turn_keeps_its_branch() {
    let sc = four_bar();
    let m = &sc.model;
    let mut k = Kinematics::new(m, SolveOptions::default());
    let a = m.point_ref("crank.A").expect("A");
    let b = m.point_ref("rocker.B").expect("B");
    let mut q = m.q0.clone();
    let start = q.clone();
    let th0 = 60f64.to_radians();
    for step in 1..=72 {
        let th = th0 + std::f64::consts::TAU * step as f64 / 72.0;
        let target = Vec2::new(0.1 * th.cos(), 0.1 * th.sin());
        let d = k.drag(&q, 0.0, a, target).expect("drags");
        assert!(d.distance < 1e-9, "step {step}: A is {} m from a reachable target", d.distance);
        q = d.q;
        assert!(joint_residual(&mut k, &q, m) < 1e-12);
        let by = rbkin_core::model::Frame::of(b.body, &q, &[], &[]).pos(b.local).y;
        assert!(by > 0.0, "step {step}: B flipped to the lower branch (y = {by})");
    }
    // A full turn brings every body back to where it started (angles up to a whole turn).
    for (x, y) in q.iter().zip(&start) {
        let d = (x - y).abs();
        assert!(d < 1e-9 || (d - std::f64::consts::TAU).abs() < 1e-9, "{q:?} vs {start:?}");
    }
}

#[test]
fn unreachable_target_gives_the_nearest_valid_pose() {
    let sc = four_bar();
    let m = &sc.model;
    let mut k = Kinematics::new(m, SolveOptions::default());
    let a = m.point_ref("crank.A").expect("A");
    let target = Vec2::new(1.0, 1.0);
    let d = k.drag(&m.q0, 0.0, a, target).expect("drags");
    assert!(d.q.iter().all(|v| v.is_finite()));
    assert!(joint_residual(&mut k, &d.q, m) < 1e-12);
    // A can only be on the crank circle of radius 0.1 m about O2.
    let expected = target.norm() - 0.1;
    assert!((d.distance - expected).abs() < 1e-6, "distance {} m, nearest possible {expected} m", d.distance);
}

#[test]
fn drivers_resume_from_the_dragged_pose() {
    // Ex. 8.3: drag B, then the crank turns on at 3 rad/s from the new angle; the analysis
    // equals that of the same scene whose crank starts at the new angle.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../www/scenes/lecture/ex8-3.json");
    let text = std::fs::read_to_string(path).expect("scene");
    let sc = rbkin_core::load(&text).expect("loads");
    let m = &sc.model;
    let mut k = Kinematics::new(m, SolveOptions::default());
    let b = m.point_ref("AB.B").expect("B");
    let th = 0.3f64;
    let target = Vec2::new(-0.1 + 0.1 * th.cos(), 0.1 * th.sin());
    let d = k.drag(&m.q0, 0.0, b, target).expect("drags");
    assert!(d.distance < 1e-9);
    k.rebase_drivers(&d.q, 0.0).expect("rebases");
    let s = k.solve_at(d.q.clone(), &m.qd0, 0.0).expect("solves");
    // The same linkage with the crank drawn at θ: set the driver's initial value.
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
    v["drivers"][0]["law"]["initial"] = json!(th);
    let sc2 = rbkin_core::load(&v.to_string()).expect("loads");
    let s2 = sc2.solve(0.0).expect("solves");
    for (x, y) in s.q.iter().zip(&s2.q).chain(s.qd.iter().zip(&s2.qd)).chain(s.qdd.iter().zip(&s2.qdd)) {
        assert!((x - y).abs() < 1e-9, "{:?}\n{:?}", s, s2);
    }
}
