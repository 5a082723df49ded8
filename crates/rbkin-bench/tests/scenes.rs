//! Each workload scene loads as specified in WORKLOADS.md, and a short run by each method
//! keeps its pins closed (in position and velocity) and its energy. Expected values come from WORKLOADS.md, never from our own output.
//!
//! Short runs are 24 steps (0.1 s); in debug builds the chains of 8 links and more take 4
//! (a debug 1/240 s step of the 8-link chain costs about 0.1–0.3 s, and loading the
//! 128-link chain about 2 s), so the file stays well under 10 s.

use rbkin_bench::{four_bar_points, measure, measure_with, midpoint_options, Meter, Workload};
use rbkin_core::model::{BodyId, Frame};

fn short_run(w: &Workload, model: &rbkin_core::Model) {
    let steps = match w.kind {
        rbkin_bench::Kind::Chain(n) if n >= 8 && cfg!(debug_assertions) => 4,
        _ => 24,
    };
    let dp = measure(w, model, steps).expect("runs");
    let mid = measure_with(w, model, steps, midpoint_options()).expect("runs");
    for (method, m) in [("Dormand–Prince", dp), ("midpoint", mid)] {
        assert_eq!(m.steps, steps);
        assert!(m.max_joint_violation_m <= 1e-9, "{} ({method}): joints open by {} m", w.name, m.max_joint_violation_m);
        assert!(m.max_energy_drift.is_finite() && m.max_energy_drift < 1e-6, "{} ({method}): energy drift {}", w.name, m.max_energy_drift);
        assert!(m.max_joint_velocity_gap_mps <= 1e-9, "{} ({method}): joints slide apart at {} m/s", w.name, m.max_joint_velocity_gap_mps);
    }
}

#[test]
fn four_bar() {
    let (a, b) = four_bar_points();
    assert!((a.x - 0.05).abs() < 1e-15 && (a.y - 0.0866025404).abs() < 1e-10, "A = {a:?}");
    assert!((b.x - 0.301600765044).abs() < 1e-11 && (b.y - 0.249994875050).abs() < 1e-11, "B = {b:?}");
    let w = Workload::four_bar();
    let model = w.model().expect("four-bar loads");
    let meter = Meter::new(&w, &model).expect("four-bar bodies and pins");
    assert_eq!((model.n_coords(), model.n_rows()), (9, 8));
    // The loaded (assembled) pose: B on the coupler where WORKLOADS.md puts it.
    let coupler = &model.bodies[2];
    let bw = Frame::of(BodyId(2), &model.q0, &[], &[]).pos(coupler.point("B").expect("coupler.B"));
    assert!((bw.x - 0.301600765044).abs() < 1e-11 && (bw.y - 0.249994875050).abs() < 1e-11, "B = {bw:?}");
    for (r, m) in w.rods.iter().zip([0.1, 0.3, 0.25]) {
        assert!((r.mass() - m).abs() < 1e-12, "{} mass {}", r.name, r.mass());
        let mp = model.bodies.iter().find(|b| b.name == r.name).and_then(|b| b.mass).expect("mass");
        assert!((mp.mass - m).abs() < 1e-12 && (mp.inertia - m * r.length().powi(2) / 12.0).abs() < 1e-15);
    }
    let e0 = meter.energy(&model.q0, &model.qd0);
    assert!((e0 - 0.844338).abs() < 5e-7, "E(0) = {e0}");
    assert!(meter.joint_violation(&model.q0) < 1e-15);
    assert!((meter.crank_angle(&model.q0).expect("crank") - std::f64::consts::PI / 3.0).abs() < 1e-14);
    short_run(&w, &model);
}

fn chain(n: usize) {
    let w = Workload::chain(n);
    let model = w.model().expect("chain loads");
    let meter = Meter::new(&w, &model).expect("chain bodies and pins");
    assert_eq!((model.n_coords(), model.n_rows()), (3 * n, 2 * n));
    assert_eq!(meter.energy(&model.q0, &model.qd0), 0.0, "chain_{n}");
    assert!(meter.joint_violation(&model.q0) < 1e-15);
    let es = w.energy_scale(0.0);
    let expect = 0.1 * n as f64 * 9.81 * 0.1 * n as f64 / 2.0;
    assert!((es - expect).abs() < 1e-9 * expect, "E_s = {es}");
    short_run(&w, &model);
}

#[test]
fn chains_1_to_32() {
    for n in [1, 2, 8, 32] {
        chain(n);
    }
    assert!((Workload::chain(1).energy_scale(0.0) - 0.04905).abs() < 1e-12);
}

#[test]
fn chain_128() {
    chain(128);
    assert!((Workload::chain(128).energy_scale(0.0) - 803.6).abs() < 0.05);
}
