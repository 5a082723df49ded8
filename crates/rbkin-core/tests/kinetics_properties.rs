//! Physical invariants of the kinetics on random mechanisms (proptest):
//! - energy is conserved by conservative mechanisms (gravity, springs, ideal joints);
//! - linear and angular momentum are conserved when no external force acts;
//! - reactions obey Newton's third law (the multipliers give equal and opposite forces);
//! - an impact with e = 1 conserves energy, one with e = 0 leaves no normal separation speed.

mod mechanisms;

use mechanisms::{chain, chain_energy_scale, free_chain, load, momenta, worst_energy_drift};
use proptest::prelude::*;
use rbkin_core::simulate::{SimOptions, Simulator};
use serde_json::json;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    // Conservative mechanisms: T + V stays within 1e-7 of its start over 1 s (relative to
    // the energy scale m g L), and the ledger's residual agrees.
    #[test]
    fn conservative_mechanisms_conserve_energy(
        lens in prop::collection::vec(0.1f64..0.6, 1..4),
        angles in prop::collection::vec(-3.0f64..3.0, 4),
        k in prop::option::of(1.0f64..200.0),
    ) {
        let scene = load(chain(&lens, &angles[..lens.len()], k, true));
        let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        let scale = chain_energy_scale(&lens, k);
        let worst = worst_energy_drift(&mut sim, 0.025, 40);
        prop_assert!(worst <= 1e-7 * scale, "energy drift {worst} (scale {scale})");
        prop_assert!(sim.energy().residual.abs() <= 1e-7 * scale);
        prop_assert!(sim.max_violation <= 1e-9, "violation {}", sim.max_violation);
    }

    // A free chain (no ground joint, no gravity) spinning and drifting: Σ m v and the
    // angular momentum about the origin stay constant.
    #[test]
    fn free_mechanisms_conserve_momentum(
        lens in prop::collection::vec(0.1f64..0.6, 2..4),
        angles in prop::collection::vec(-3.0f64..3.0, 4),
        v in prop::collection::vec(-1.0f64..1.0, 8),
    ) {
        let scene = load(free_chain(&lens, &angles[..lens.len()], &v));
        let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        let (p0, h0) = momenta(&mut sim);
        sim.advance(1.0).expect("advances");
        let (p1, h1) = momenta(&mut sim);
        let scale = 1.0 + p0.norm() + h0.abs();
        prop_assert!((p1 - p0).norm() <= 1e-8 * scale, "linear momentum {p0:?} -> {p1:?}");
        prop_assert!((h1 - h0).abs() <= 1e-8 * scale, "angular momentum {h0} -> {h1}");
    }

    // Newton's third law: the forces a pin applies to its two bodies, read from the
    // multipliers through each body's own Jacobian block, are equal and opposite.
    #[test]
    fn reactions_are_equal_and_opposite(
        lens in prop::collection::vec(0.1f64..0.6, 2..4),
        angles in prop::collection::vec(-3.0f64..3.0, 4),
        w in prop::collection::vec(-3.0f64..3.0, 4),
    ) {
        let mut sc = chain(&lens, &angles[..lens.len()], Some(50.0), true);
        for (i, b) in sc["bodies"].as_array_mut().expect("bodies").iter_mut().enumerate() {
            b["omega"] = json!(w[i]);
        }
        let scene = load(sc);
        let sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        let mut kin = rbkin_core::dynamics::Kinetics::new(&scene.model);
        let sol = kin.solve(&sim.q, &sim.qd, 0.0).expect("solves");
        let offsets = rbkin_core::dynamics::row_offsets(&scene.model);
        for (ci, c) in scene.model.constraints.iter().enumerate() {
            let (a, b) = c.kind.bodies();
            if b.is_ground() { continue; }
            let (mut fa, mut fb) = ([0.0; 2], [0.0; 2]);
            for r in offsets[ci]..offsets[ci] + c.kind.rows() {
                for d in 0..2 {
                    fa[d] -= sol.rows[r].ja[d] * sol.lambda[r];
                    fb[d] -= sol.rows[r].jb[d] * sol.lambda[r];
                }
            }
            let _ = a;
            let s = 1.0 + fa[0].abs() + fa[1].abs();
            prop_assert!((fa[0] + fb[0]).abs() <= 1e-12 * s && (fa[1] + fb[1]).abs() <= 1e-12 * s, "{}: {fa:?} vs {fb:?}", c.name);
        }
    }

    // Impacts on a pinned bar (or a two-link chain) striking a wall: e = 1 keeps T, e = 0
    // leaves the striking point with no normal velocity.
    #[test]
    fn impacts_obey_restitution(
        lens in prop::collection::vec(0.2f64..0.6, 1..3),
        w0 in 1.0f64..6.0,
        e_is_one in any::<bool>(),
    ) {
        let e = if e_is_one { 1.0 } else { 0.0 };
        let angles = vec![-1.2; lens.len()];
        let mut sc = chain(&lens, &angles, None, false);
        let last = lens.len() - 1;
        for b in sc["bodies"].as_array_mut().expect("bodies").iter_mut() {
            b["omega"] = json!(w0);
        }
        sc["events"] = json!([{ "name": "hit", "quantity": { "type": "time" }, "equals": 0.01,
            "actions": [ { "type": "impact", "point": format!("L{last}.Q"), "normal": [-1, 0], "restitution": e }, { "type": "stop" } ] }]);
        let scene = load(sc);
        let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        sim.advance(1.0).expect("advances");
        prop_assert!(sim.stopped);
        let rec = &sim.events[0];
        let t_scale = 1.0 + rec.energy_before.abs();
        let f = rbkin_core::model::Frame::of(rbkin_core::BodyId(last + 1), &sim.q, &sim.qd, &[]);
        let local = scene.model.bodies[last + 1].point("Q").expect("Q");
        let vn = -f.vel(local).x;
        if e_is_one {
            prop_assert!((rec.energy_after - rec.energy_before).abs() <= 1e-10 * t_scale, "{} -> {}", rec.energy_before, rec.energy_after);
        } else {
            prop_assert!(vn.abs() <= 1e-10 * (1.0 + w0), "normal velocity after a plastic impact {vn}");
            prop_assert!(rec.energy_after <= rec.energy_before + 1e-12);
        }
    }
}

// A ladder on a smooth floor and a smooth wall, both one-sided, released at θ₀ = 30° from
// the vertical: it leaves the wall when cos θ = (2/3) cos θ₀ (energy and the wall reaction
// of the bar's centre moving on a circle), i.e. at θ = 54.7356°, and keeps the floor.
#[test]
fn ladder_leaves_the_wall_at_the_classical_angle() {
    let (l, th0) = (1.0f64, 30f64.to_radians());
    let a = [-l * th0.sin(), 0.0];
    let b = [0.0, l * th0.cos()];
    let scene = load(json!({ "format": "rbkin-scene", "version": 1,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] }, "wall": { "through": [0, 0], "direction": [0, 1] } } },
        "bodies": [ { "name": "bar", "position": [a[0] / 2.0, b[1] / 2.0], "mass": 1, "inertia": l * l / 12.0, "points": { "A": a, "B": b } } ],
        "joints": [
            { "type": "pin_in_slot", "name": "floor", "point": "bar.A", "line": "ground.floor", "unilateral": {} },
            { "type": "pin_in_slot", "name": "wall", "point": "bar.B", "line": "ground.wall", "unilateral": {} } ] }));
    let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
    sim.advance(0.5).expect("advances");
    let leave = sim.events.iter().find(|e| e.name == "wall opens").expect("the bar leaves the wall");
    assert!(sim.events.iter().all(|e| e.name != "floor opens"), "the floor keeps pushing: {:?}", sim.events);
    // Re-run to the event time and read the angle there.
    let mut again = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
    again.advance(leave.t).expect("advances");
    let theta = th0 - again.q[2];
    let expected = ((2.0 / 3.0) * th0.cos()).acos();
    assert!((theta - expected).abs() < 1e-7, "left the wall at {} deg, expected {} deg", theta.to_degrees(), expected.to_degrees());
    assert!(sim.energy().residual.abs() < 1e-9);
}

// A disk dropped with a sideways speed onto a floor with restitution 1/2: the bounces form a
// geometric series that ends at t₁ + 2 v₁ e/(g (1 − e)) (v₁ the first impact speed), after
// which it rolls at the speed that conserves its angular momentum about the contact point.
#[test]
fn bouncing_disk_settles_and_rolls() {
    let (r, h, e, vx, m, i) = (0.1f64, 0.5f64, 0.5f64, 0.5f64, 1.0f64, 0.005f64);
    let scene = load(json!({ "format": "rbkin-scene", "version": 1,
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "ball", "position": [0, r + h], "mass": m, "inertia": i, "velocity": [vx, 0], "points": { "G": [0, r + h] } } ],
        "joints": [ { "type": "rolling", "name": "C", "wheel": { "center": "ball.G", "radius": r }, "line": "ground.floor", "unilateral": { "restitution": e } } ] }));
    let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
    sim.advance(1.5).expect("advances");
    let g = 9.81;
    let (t1, v1) = ((2.0 * h / g).sqrt(), (2.0 * g * h).sqrt());
    let first = &sim.events[0];
    assert!((first.t - t1).abs() < 1e-9, "first impact at {} s, expected {t1}", first.t);
    let settle = sim.events.iter().find(|x| x.name == "C closes").expect("the bouncing ends");
    let t_end = t1 + 2.0 * v1 * e / (g * (1.0 - e));
    assert!((settle.t - t_end).abs() < 1e-4, "settles at {} s, expected {t_end}", settle.t);
    let v_roll = m * vx * r * r / (m * r * r + i);
    assert!((sim.qd[0] - v_roll).abs() < 1e-9, "rolls at {} m/s, expected {v_roll}", sim.qd[0]);
    assert!(sim.energy().residual.abs() < 1e-9, "ledger residual {}", sim.energy().residual);
}
