//! Impacts as a complementarity problem ([`rbkin_core::impact`]): one-sided contacts only
//! push and open where they would pull, Coulomb friction (sticking, sliding, perfectly
//! rough) acts during the impulse, several contacts strike at once, Poisson's restitution,
//! and the kinetic energy never rises for e ≤ 1. Every expected value is a closed form
//! derived here from impulse–momentum.

mod mechanisms;

use mechanisms::{chain, load};
use proptest::prelude::*;
use rbkin_core::simulate::{EventRecord, SimOptions, Simulator};
use serde_json::{json, Value};

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{what}: {a}, expected {b}");
}

/// Runs a scene whose first event is the impact, stopping there; returns the simulator's
/// velocities after and the event record.
fn impact_of(scene: Value) -> (Vec<f64>, EventRecord) {
    let (_, qd, rec) = impact_of_with_q(scene);
    (qd, rec)
}

/// [`impact_of`] with the pose.
fn impact_of_with_q(scene: Value) -> (Vec<f64>, Vec<f64>, EventRecord) {
    let scene = load(scene);
    let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
    sim.advance(1.0).expect("advances");
    let rec = sim.events.iter().find(|e| e.impact.is_some()).expect("an impact happened").clone();
    (sim.q.clone(), sim.qd.clone(), rec)
}

/// A solid cylinder (m, r) rolling without slip at v₀ on a floor drawn as a one-sided
/// rolling contact strikes the edge of a step of height h (rough, plastic). About the edge
/// no impulse has a moment, so I_E ω₂ = I_G ω₁ + m v₀ (r − h): ω₂ = ω₁ (1 − 2h/(3r)), and
/// the cylinder turns about the edge, which lifts it off the floor: the floor must take no
/// impulse and open (held as a two-sided joint it pulled, and stopped the cylinder dead).
#[test]
fn a_cylinder_rolling_into_a_step_leaves_the_floor_and_pivots_on_the_edge() {
    let (m, r, h, v0, t1) = (2.0f64, 0.3f64, 0.1f64, 1.5f64, 0.01f64);
    let w1 = -v0 / r;
    let theta = w1 * t1;
    let c1 = [v0 * t1, r];
    let d = (r * r - (r - h) * (r - h)).sqrt();
    let e = [c1[0] + d, c1[1] - (r - h)];
    // The material point that is at the edge at t₁, in the drawn pose (C₀ = (0, r)).
    let (dx, dy) = (e[0] - c1[0], e[1] - c1[1]);
    let (c, s) = (theta.cos(), theta.sin());
    let k = [c * dx + s * dy, r - s * dx + c * dy];
    let n = [(c1[0] - e[0]) / r, (c1[1] - e[1]) / r];
    let scene = json!({ "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "cyl", "position": [0, r], "mass": m, "inertia": 0.5 * m * r * r, "velocity": [v0, 0], "omega": w1,
                      "points": { "G": [0, r], "K": k } } ],
        "joints": [ { "type": "rolling", "name": "floor", "wheel": { "center": "cyl.G", "radius": r }, "line": "ground.floor", "unilateral": {} } ],
        "events": [ { "name": "step", "quantity": { "type": "time" }, "equals": t1,
            "actions": [ { "type": "impact", "point": "cyl.K", "normal": n, "restitution": 0, "friction": "rough" }, { "type": "stop" } ] } ] });
    let (q_after, qd, rec) = impact_of_with_q(scene.clone());
    let w2 = w1 * (1.0 - 2.0 * h / (3.0 * r));
    close(qd[2], w2, 1e-9, "ω after");
    // The centre turns about the edge: v_G = ω₂ k × (G − E).
    close(qd[0], -w2 * (c1[1] - e[1]), 1e-9, "v_Gx after");
    close(qd[1], w2 * (c1[0] - e[0]), 1e-9, "v_Gy after");
    let acc = rec.impact.as_ref().expect("account");
    let floor = acc.contacts.iter().find(|c| c.contact == "floor").expect("the floor took part");
    assert_eq!(floor.state, "open");
    assert!(floor.normal_impulse.abs() <= 1e-12, "the floor's impulse {}", floor.normal_impulse);
    assert!(floor.normal_velocity_after > 0.0, "the floor separates: {}", floor.normal_velocity_after);
    let edge = &acc.contacts[0];
    assert_eq!((edge.contact.as_str(), edge.state), ("impact", "stick"));
    assert!(edge.normal_impulse > 0.0);
    assert!(edge.slip_after.abs() <= 1e-12 && edge.normal_velocity_after.abs() <= 1e-12);
    // The cylinder's instantaneous centre is now the edge, not the floor contact (which
    // has opened): the velocities decide where the joint no longer holds.
    let sc = load(scene.clone());
    let frames: Vec<_> = (0..2).map(|b| rbkin_core::model::Frame::of(rbkin_core::BodyId(b), &q_after, &qd, &[])).collect();
    let c = rbkin_core::ic::all(&sc.model, &frames).into_iter().find(|c| c.b == rbkin_core::BodyId(1)).expect("the cylinder's centre");
    let p = c.point.as_ref().and_then(rbkin_core::ic::finite).expect("finite");
    assert!((p - rbkin_core::math::Vec2::new(e[0], e[1])).norm() < 1e-9, "IC {p:?}, edge {e:?}");
    // Energy: ½ I_E ω₂² after, ½ (I_G + m r²) ω₁² before (rolling).
    close(acc.kinetic_energy_after, 0.5 * 1.5 * m * r * r * w2 * w2, 1e-9, "T after");
    close(acc.kinetic_energy_before, 0.5 * 1.5 * m * r * r * w1 * w1, 1e-9, "T before");
}

/// A uniform rod (m, L) falling flat at speed v strikes a smooth edge with one end: with
/// I = m L²/12 and the end at L/2 from G, P = (1 + e) m v / 4, v_G' = −v + P/m,
/// ω' = −(3/2)(1 + e) v / L, and the end's normal velocity becomes e v.
#[test]
fn an_eccentric_impact_on_a_free_rod() {
    let (m, l, v, e) = (3.0f64, 0.8f64, 2.0f64, 0.6f64);
    let (qd, rec) = impact_of(json!({ "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "bodies": [ { "name": "rod", "position": [0, 1], "mass": m, "inertia": m * l * l / 12.0, "velocity": [0, -v],
                      "points": { "A": [-l / 2.0, 1], "B": [l / 2.0, 1] } } ],
        "events": [ { "name": "hit", "quantity": { "type": "time" }, "equals": 0.05,
            "actions": [ { "type": "impact", "point": "rod.A", "normal": [0, 1], "restitution": e }, { "type": "stop" } ] } ] }));
    let p = (1.0 + e) * m * v / 4.0;
    close(qd[0], 0.0, 1e-12, "v_Gx");
    close(qd[1], -v + p / m, 1e-12, "v_Gy");
    close(qd[2], -1.5 * (1.0 + e) * v / l, 1e-12, "ω");
    let acc = rec.impact.as_ref().expect("account");
    close(acc.normal_velocity_after, e * v, 1e-12, "the end's normal velocity after");
    close(acc.contacts[0].normal_impulse, p, 1e-12, "P");
    let lost = acc.kinetic_energy_before - acc.kinetic_energy_after;
    // T lost = (1 − e²) ½ P₀² W with W = 4/m the end's inverse effective mass, P₀ = m v/4.
    close(lost, (1.0 - e * e) * 0.5 * (m * v / 4.0).powi(2) * 4.0 / m, 1e-12, "energy lost");
}

/// A bar pinned at one end O (m, L, I_O = m L²/3), turning at ω, strikes a smooth stop at
/// distance b from O with restitution e: ω' = −e ω, and the pin's impulse is
/// m (L/2) Δω − I_O Δω / b along the bar's normal: zero at the centre of percussion
/// b = 2L/3, (1 + e) m L ω / 6 at b = L.
#[test]
fn a_pinned_bar_struck_at_its_centre_of_percussion_loads_no_pin() {
    let (m, l, w, e) = (1.5f64, 0.9f64, 4.0f64, 0.4f64);
    for (b, pin_expected) in [(2.0 * l / 3.0, 0.0), (l, (1.0 + e) * m * l * w / 6.0)] {
        // The bar along +x from O at the origin, turning CCW; the stop's normal is −y
        // (the bar's point moves up into it).
        let (qd, rec) = impact_of(json!({ "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
            "bodies": [ { "name": "bar", "position": [l / 2.0, 0], "mass": m, "inertia": m * l * l / 12.0, "omega": w, "velocity": [0, w * l / 2.0],
                          "points": { "O": [0, 0], "S": [b, 0] } } ],
            "joints": [ { "type": "pin", "name": "O", "a": "ground.O", "b": "bar.O" } ],
            "ground": { "points": { "O": [0, 0] } },
            "events": [ { "name": "hit", "quantity": { "type": "time" }, "equals": 1e-9,
                "actions": [ { "type": "impact", "point": "bar.S", "normal": [0, -1], "restitution": e }, { "type": "stop" } ] } ] }));
        close(qd[2], -e * w, 1e-6, "ω after");
        let pin = *rec.impulses.get("O").expect("the pin's impulse");
        assert!(pin[0].abs() <= 1e-6 * (1.0 + pin_expected), "pin impulse along the bar {pin:?}");
        // Across the bar, m Δv_G = pin + stop: |pin| = |m (L/2) Δω − I_O Δω / b|.
        close(pin[1].abs(), pin_expected, 1e-6, "pin impulse across the bar");
    }
}

/// A disk (m, r, I = m r²/2) landing on a floor drawn as a one-sided rolling contact
/// with Coulomb friction, at velocity (vₓ, −v_y) and spin ω (no gravity). Sticking (μ
/// large): the impulse acts at the contact point, so the angular momentum about it is
/// kept, I ω − m r vₓ = (I + m r²) ω', vₓ' = −ω' r, and v_y' = e v_y (Poisson). Sliding
/// throughout (μ small, the slip keeps its sense): F = −σ μ (1 + e) m v_y, vₓ' = vₓ + F/m,
/// ω' = ω + r F / I (F acts at the bottom, r below G), v_y' = e v_y. In both cases a
/// bounce (e > 0) leaves the contact open.
#[test]
fn a_disk_landing_on_a_rough_floor_sticks_or_slides_as_coulomb_says() {
    let (m, r, vx, vy, w, e) = (2.0f64, 0.25f64, 1.2f64, 3.0f64, 6.0f64, 0.5f64);
    let i = 0.5 * m * r * r;
    let run = |mu: f64, e: f64| {
        impact_of(json!({ "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
            "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
            "bodies": [ { "name": "disk", "position": [0, r + 0.03], "mass": m, "inertia": i, "velocity": [vx, -vy], "omega": w,
                          "points": { "G": [0, r + 0.03] } } ],
            "joints": [ { "type": "rolling", "name": "C", "wheel": { "center": "disk.G", "radius": r }, "line": "ground.floor",
                          "unilateral": { "restitution": e }, "friction": { "static": mu, "kinetic": mu } } ] }))
    };
    // Sticking.
    for e in [0.0, e] {
        let (_, rec) = run(5.0, e);
        let acc = rec.impact.as_ref().expect("account");
        let after = &rec.omega_after;
        let w2 = (i * w - m * r * vx) / (i + m * r * r);
        close(after[0].1, w2, 1e-9, "ω' (sticking)");
        let c = &acc.contacts[0];
        // It bounces off (open) when e > 0, with no slip in either case.
        assert_eq!(c.state, if e > 0.0 { "open" } else { "stick" }, "e = {e}");
        assert!(c.slip_after.abs() <= 1e-9, "slip after {}", c.slip_after);
        close(c.normal_velocity_after, e * vy, 1e-9, "v_y'");
        close(c.normal_impulse, (1.0 + e) * m * vy, 1e-9, "P");
        close(c.tangential_impulse, m * (-w2 * r - vx), 1e-9, "F");
    }
    // Sliding: slip before vₓ + ω r > 0, so friction points −x: F = −μ (1 + e) m v_y;
    // its moment about G is (−r ŷ) × (F x̂) = r F ẑ.
    let mu = 0.05;
    let (_, rec) = run(mu, e);
    let acc = rec.impact.as_ref().expect("account");
    let c = &acc.contacts[0];
    let f = -mu * (1.0 + e) * m * vy;
    assert_eq!(c.state, "open", "it bounces off (e = {e})");
    close(c.tangential_impulse, f, 1e-9, "F (sliding)");
    close(rec.omega_after[0].1, w + r * f / i, 1e-9, "ω' (sliding)");
    close(c.slip_after, vx + f / m + (w + r * f / i) * r, 1e-9, "slip after");
    assert!(acc.kinetic_energy_after < acc.kinetic_energy_before);
}

/// A rod falling flat onto two one-sided supports under its ends, which it reaches at the
/// same instant: one impact at both (Poisson, e): each takes (1 + e) m v / 2, and the rod
/// leaves at e v without turning. Struck one after the other it would turn.
#[test]
fn simultaneous_impacts_at_two_supports_are_one_impact() {
    let (m, l, v, e, gap) = (2.0f64, 1.0f64, 1.5f64, 0.5f64, 0.02f64);
    let scene = load(json!({ "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [ { "name": "rod", "position": [0, gap], "mass": m, "inertia": m * l * l / 12.0, "velocity": [0, -v],
                      "points": { "A": [-l / 2.0, gap], "B": [l / 2.0, gap] } } ],
        "joints": [
            { "type": "pin_in_slot", "name": "left", "point": "rod.A", "line": "ground.floor", "unilateral": { "restitution": e } },
            { "type": "pin_in_slot", "name": "right", "point": "rod.B", "line": "ground.floor", "unilateral": { "restitution": e } } ] }));
    let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
    sim.advance(gap / v + 0.01).expect("advances");
    close(sim.qd[1], e * v, 1e-9, "v_y after");
    close(sim.qd[2], 0.0, 1e-9, "ω after");
    let rec = sim.events.iter().find(|x| x.impact.is_some()).expect("the impact");
    let acc = rec.impact.as_ref().expect("account");
    assert_eq!(acc.contacts.len(), 2, "{:?}", acc.contacts);
    for c in &acc.contacts {
        close(c.normal_impulse, (1.0 + e) * m * v / 2.0, 1e-9, &format!("{}'s impulse", c.contact));
    }
}

/// The three properties every impact keeps: the kinetic energy does not rise, no contact
/// pulls, and none approaches after the impact (tolerances relative to `scale`).
fn no_energy_gained_no_pull_no_approach(acc: &rbkin_core::simulate::ImpactRecord, scale: f64) -> Result<(), TestCaseError> {
    prop_assert!(
        acc.kinetic_energy_after <= acc.kinetic_energy_before + 1e-12 * scale,
        "{} -> {} ({})",
        acc.kinetic_energy_before,
        acc.kinetic_energy_after,
        acc.restitution_law
    );
    for c in &acc.contacts {
        prop_assert!(c.normal_impulse >= -1e-9 * scale, "{} pulls: {}", c.contact, c.normal_impulse);
        prop_assert!(c.normal_velocity_after >= -1e-9 * scale, "{} approaches after: {}", c.contact, c.normal_velocity_after);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    // Random pinned chains (1–3 links) turning at random rates strike with their tip on a
    // surface of random normal, e and friction (none, Coulomb, rough): the kinetic energy
    // never rises, every contact only pushes, and no contact approaches after the impact.
    #[test]
    fn impacts_never_create_energy(
        lens in prop::collection::vec(0.2f64..0.6, 1..4),
        omegas in prop::collection::vec(-6.0f64..6.0, 3),
        angle in 0.0f64..std::f64::consts::TAU,
        e in 0.0f64..1.0,
        friction in 0usize..3,
        mu in 0.05f64..1.5,
    ) {
        let angles = vec![-1.0; lens.len()];
        let mut sc = chain(&lens, &angles, None, false);
        let last = lens.len() - 1;
        for (b, w) in sc["bodies"].as_array_mut().expect("bodies").iter_mut().zip(&omegas) {
            b["omega"] = json!(w);
        }
        let friction: Value = match friction { 0 => Value::Null, 1 => json!({ "static": mu, "kinetic": mu }), _ => json!("rough") };
        let mut action = json!({ "type": "impact", "point": format!("L{last}.Q"), "normal": [angle.cos(), angle.sin()], "restitution": e });
        if !friction.is_null() {
            action["friction"] = friction;
        }
        sc["events"] = json!([{ "name": "hit", "quantity": { "type": "time" }, "equals": 0.01, "actions": [ action, { "type": "stop" } ] }]);
        let scene = load(sc);
        let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        if let Err(err) = sim.advance(1.0) { panic!("{err}"); }
        let rec = &sim.events[0];
        let acc = rec.impact.as_ref().expect("account");
        let scale = 1.0 + acc.kinetic_energy_before;
        no_energy_gained_no_pull_no_approach(acc, scale)?;
    }

    // A disk rolling (or, with a friction law, sliding) on a one-sided floor is struck at a
    // random point of its upper rim by a surface of random tilt, e and friction; the floor
    // (ideal rolling, or Coulomb) takes part: the same three properties hold for both
    // contacts.
    #[test]
    fn a_disk_on_a_floor_struck_anywhere_never_gains_energy(
        phi in 0.3f64..2.8,
        tilt in -0.6f64..0.6,
        v in -2.0f64..2.0,
        spin in -5.0f64..5.0,
        e in 0.0f64..1.0,
        strike_friction in 0usize..3,
        floor_friction in prop::option::of(0.05f64..1.2),
        mu in 0.05f64..1.5,
    ) {
        let r = 0.2;
        let friction: Value = match strike_friction { 0 => Value::Null, 1 => json!({ "static": mu, "kinetic": mu }), _ => json!("rough") };
        let mut action = json!({ "type": "impact", "point": "disk.K", "normal": [-(phi + tilt).cos(), -(phi + tilt).sin()], "restitution": e });
        if !friction.is_null() {
            action["friction"] = friction;
        }
        let mut floor = json!({ "type": "rolling", "name": "floor", "wheel": { "center": "disk.G", "radius": r }, "line": "ground.floor", "unilateral": { "restitution": e } });
        let omega = match floor_friction {
            Some(m) => {
                floor["friction"] = json!({ "static": m, "kinetic": m });
                spin
            }
            None => -v / r,
        };
        let scene = load(json!({ "format": "rbkin-scene", "version": 1, "gravity": [0, -9.81],
            "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
            "bodies": [ { "name": "disk", "position": [0, r], "mass": 1.3, "inertia": 0.5 * 1.3 * r * r, "velocity": [v, 0], "omega": omega,
                          "points": { "G": [0, r], "K": [r * phi.cos(), r + r * phi.sin()] } } ],
            "joints": [ floor ],
            "events": [ { "name": "hit", "quantity": { "type": "time" }, "equals": 0.002, "actions": [ action, { "type": "stop" } ] } ] }));
        let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        if let Err(err) = sim.advance(1.0) { panic!("{err}"); }
        let rec = sim.events.iter().find(|x| x.impact.is_some()).expect("the impact");
        let acc = rec.impact.as_ref().expect("account");
        let scale = 1.0 + acc.kinetic_energy_before;
        prop_assert!(acc.contacts.len() == 2 || acc.contacts.iter().all(|c| c.contact == "impact"), "{:?}", acc.contacts);
        no_energy_gained_no_pull_no_approach(acc, scale)?;
    }

    // The same disk resting on top of a fixed cylinder, or at the bottom of a circular bowl
    // (a one-sided contact on a circle, ideal rolling or Coulomb), struck at a random point
    // of its rim: the kinetic energy never rises, no contact pulls, none approaches after.
    #[test]
    fn a_disk_on_a_circle_struck_anywhere_never_gains_energy(
        phi in 0.3f64..2.8,
        tilt in -0.6f64..0.6,
        v in -1.0f64..1.0,
        spin in -5.0f64..5.0,
        e in 0.0f64..1.0,
        big in 0.5f64..2.0,
        inside in any::<bool>(),
        strike_friction in 0usize..3,
        circle_friction in prop::option::of(0.05f64..1.2),
        mu in 0.05f64..1.5,
    ) {
        let r = 0.2;
        let friction: Value = match strike_friction { 0 => Value::Null, 1 => json!({ "static": mu, "kinetic": mu }), _ => json!("rough") };
        let mut action = json!({ "type": "impact", "point": "disk.K", "normal": [-(phi + tilt).cos(), -(phi + tilt).sin()], "restitution": e });
        if !friction.is_null() {
            action["friction"] = friction;
        }
        // The contact point is the origin: the cylinder's centre below it, the bowl's above.
        let centre = if inside { [0.0, big] } else { [0.0, -big] };
        let mut contact = json!({ "type": "rolling", "name": "support", "wheel": { "center": "disk.G", "radius": r },
                                  "circle": { "center": "ground.C", "radius": big }, "inside": inside, "unilateral": { "restitution": e } });
        let omega = match circle_friction {
            Some(m) => {
                contact["friction"] = json!({ "static": m, "kinetic": m });
                spin
            }
            None => -v / r,
        };
        let scene = load(json!({ "format": "rbkin-scene", "version": 1, "gravity": [0, -9.81],
            "ground": { "points": { "C": centre } },
            "bodies": [ { "name": "disk", "position": [0, r], "mass": 1.3, "inertia": 0.5 * 1.3 * r * r, "velocity": [v, 0], "omega": omega,
                          "points": { "G": [0, r], "K": [r * phi.cos(), r + r * phi.sin()] } } ],
            "joints": [ contact ],
            "events": [ { "name": "hit", "quantity": { "type": "time" }, "equals": 0.002, "actions": [ action, { "type": "stop" } ] } ] }));
        let mut sim = Simulator::new(&scene.model, SimOptions::default()).expect("starts");
        if let Err(err) = sim.advance(1.0) { panic!("{err}"); }
        let rec = sim.events.iter().find(|x| x.impact.is_some()).expect("the impact");
        let acc = rec.impact.as_ref().expect("account");
        let scale = 1.0 + acc.kinetic_energy_before;
        // The support on the circle takes part (it is closed: gravity presses the disk on).
        prop_assert!(acc.contacts.iter().any(|c| c.contact == "support"), "{:?}", acc.contacts);
        no_energy_gained_no_pull_no_approach(acc, scale)?;
    }
}
