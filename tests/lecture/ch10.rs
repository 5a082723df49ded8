//! Chapter 10: plane motion of rigid bodies, energy and momentum (Examples 10.1–10.4 and
//! 10.6; the lecture has no Example 10.5).
//!
//! Every example is simulated from its scene with the scene's own events (a stop at a
//! configuration, a mass change, an impact). Answers that come out of the integration are
//! held to `INTEGRATED`, those fixed by the geometry or the mass properties to `EXACT`.
//! Invariant tests check the energy ledger (T + V − ΣU − E₀, every non-conservative work
//! and every event's energy change included), the joints' violation, impulse–momentum and
//! the impact's restitution law.

use rbkin_core::load::LoadKind;
use rbkin_core::spec::ActionSpec;
use rbkin_lecture_tests::*;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, SQRT_2};

/// Tolerance of the energy ledger's residual, J (energies of these examples: 1–100 J).
const LEDGER: f64 = 1e-9;
/// Largest joint violation allowed over a run, m or rad.
const JOINTS: f64 = 1e-9;

fn assert_ledger_and_joints(what: &str, sim: &rbkin_core::simulate::Simulator<'_>) {
    let e = sim.energy();
    assert!(e.residual.abs() <= LEDGER, "{what}: energy ledger residual {:e} J (T {}, Vg {}, work {:?})", e.residual, e.kinetic, e.gravity, e.work);
    assert!(sim.max_violation <= JOINTS, "{what}: joint violation {:e}", sim.max_violation);
}

// ---------------------------------------------------------------------------------------
// 10.1

// Lecture Ex. 10.1: the springs stretch from 0.45√2 to 0.831 m (x2 = 0.195 m); the energy
// balance M θ = ΔT + ΔVg + ½ (2k) x2² gives ω = 2.77 rad/s at 45°. That is a slip: with the
// exact length 0.45·√(2 + √2) = 0.831492 m, ω = 2.75922 rad/s (see below).
#[test]
fn ex10_1_platform_legs_at_45_degrees() {
    let s = scene("ex10-1");
    let mut sim = simulate(&s);
    assert!(sim.stopped, "the legs reach 45° within {} s", s.model.duration);
    let r = sim_report(&s, &mut sim);
    let spring_l0 = s
        .model
        .loads
        .iter()
        .find_map(|l| match &l.kind {
            LoadKind::Spring { l0, .. } => Some(*l0),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no spring"));
    let length = norm(sub(r.points["leg1.B1"].position, r.points["leg2.A2"].position));
    checks("10.1")
        .check("spring length at 45 deg", length)
        .check("spring stretch x2", length - spring_l0)
        // Slip: the lecture truncates the length to 0.831 m (stretch 0.1946 m) and gets 2.77.
        .slip_within("omega of legs at theta = 45 deg", r.bodies["leg1"].omega, "spring length truncated to 0.831 m; exact 2.75922 rad/s", INTEGRATED)
        .check_within("platform speed at 45 deg", norm(r.bodies["platform"].velocity), INTEGRATED)
        .all();
}

// Ex. 10.1: the run stops exactly at θ = 45° (the event), the platform translates (φ = 0,
// ω = 0), both legs turn alike and the couple's work is M θ = 18 × π/4 J; the energy
// ledger closes and the joints hold. The lecture's 2.77 is what its own energy balance gives
// with the truncated 0.831 m: that number, not the physics, is off.
#[test]
fn ex10_1_energy_ledger_and_the_lectures_rounding() {
    let s = scene("ex10-1");
    let mut sim = simulate(&s);
    let r = sim_report(&s, &mut sim);
    assert_small("θ at the event − 45°", r.bodies["leg1"].angle - FRAC_PI_4, 1e-12);
    assert_small("platform angle", r.bodies["platform"].angle, 1e-9);
    assert_small("platform ω", r.bodies["platform"].omega, 1e-9);
    assert_small("ω leg 1 − ω leg 2", r.bodies["leg1"].omega - r.bodies["leg2"].omega, 1e-9);
    assert_small("platform speed = 0.45 ω", norm(r.bodies["platform"].velocity) - 0.45 * r.bodies["leg1"].omega, 1e-12);
    let e = sim.energy();
    let w = e.work.iter().find(|(n, _)| n == "M").map(|x| x.1).unwrap_or(f64::NAN);
    assert_small("work of M = M θ", w - 18.0 * FRAC_PI_4, 1e-9);
    assert_ledger_and_joints("Ex. 10.1", &sim);
    // The lecture's balance: M θ − ΔVg − ½ (2 × 700) x2² = ½ I ω², with its stretch.
    let omega = |x2: f64| {
        let (l, ml, mp, gv) = (0.45, 6.0, 15.0, 9.81);
        let drop = 1.0 - FRAC_PI_4.cos();
        let dvg = -(2.0 * ml * l / 2.0 + mp * l) * gv * drop;
        let i = 2.0 * ml * l * l / 3.0 + mp * l * l;
        ((18.0 * FRAC_PI_4 - dvg - 0.5 * 1400.0 * x2 * x2) / (0.5 * i)).sqrt()
    };
    let exact = omega(0.45 * (2.0 + SQRT_2).sqrt() - 0.45 * SQRT_2);
    assert!((exact - r.bodies["leg1"].omega).abs() <= 1e-9, "closed form {exact} vs simulated {}", r.bodies["leg1"].omega);
    let lectures = omega(0.831 - 0.45 * SQRT_2);
    assert!((lectures - 2.77).abs() < 0.005, "with 0.831 m the balance gives {lectures}, which the lecture prints as 2.77");
}

// ---------------------------------------------------------------------------------------
// 10.2

// Lecture Ex. 10.2: I = 5 × 0.15² = 0.1125 kg·m²; after the 0.3 m drop v = 1.848 m/s; with
// the collar removed C falls 0.15 m more and strikes D at 2.19 m/s.
#[test]
fn ex10_2_speed_of_c_at_d() {
    let s = scene("ex10-2");
    // Just before B is removed: the event located with its action left out.
    let before = event_report("ex10-2", "B removed");
    let mut sim = simulate(&s);
    assert!(sim.stopped, "C reaches D within {} s", s.model.duration);
    let r = sim_report(&s, &mut sim);
    checks("10.2")
        .check("I pulley", mass_of(&s, "A").inertia)
        .check_within("v just before B is removed", -before.bodies["C"].velocity[1], INTEGRATED)
        .check_within("v of C as it strikes D", -r.bodies["C"].velocity[1], INTEGRATED)
        .all();
}

// Ex. 10.2: the collar leaves without an impulse: ω (and so every velocity) is the same just
// before and after, and the mechanical energy drops by exactly the collar's own
// ½ m v² + m g y. The events happen at drops of 0.3 m and 0.45 m; the pulley's ω is v/0.18
// throughout; the ledger (that event's energy change included) closes and the joints hold.
// Between events the energy balance is the lecture's: ½ (m + I/r²) v² = m g h.
#[test]
fn ex10_2_mass_change_keeps_velocities() {
    let s = scene("ex10-2");
    let mut sim = simulate(&s);
    let removed = event_record(&sim, "B removed").clone();
    let struck = event_record(&sim, "C strikes D").clone();
    assert!(removed.t < struck.t);
    let w = omega_in(&removed.omega_before, "A");
    assert_eq!(w, omega_in(&removed.omega_after, "A"), "velocities are kept across the mass change");
    let v1 = -0.18 * w;
    let (y1, gv) = (-0.8, g(&s));
    let collar = 0.5 * 1.8 * v1 * v1 + 1.8 * gv * y1;
    assert_small("energy the collar takes away", (removed.energy_before - removed.energy_after) - collar, 1e-9);
    let ip = mass_of(&s, "A").inertia;
    let v1_closed = (4.8 * gv * 0.3 / (0.5 * (4.8 + ip / 0.0324))).sqrt();
    assert_small("½ (4.8 + I/r²) v² = 4.8 g × 0.3", v1 - v1_closed, 1e-9);
    let r = sim_report(&s, &mut sim);
    assert_small("C at D (y)", r.points["C.P"].position[1] + 0.95, 1e-9);
    assert_small("ω = −v/0.18", r.bodies["A"].omega * 0.18 - r.bodies["C"].velocity[1], 1e-12);
    let v2 = -r.bodies["C"].velocity[1];
    let v2_closed = (v1 * v1 + 3.0 * gv * 0.15 / (0.5 * (3.0 + ip / 0.0324))).sqrt();
    assert_small("½ (3 + I/r²)(v2² − v1²) = 3 g × 0.15", v2 - v2_closed, 1e-9);
    assert_ledger_and_joints("Ex. 10.2", &sim);
}

// ---------------------------------------------------------------------------------------
// 10.3

// Lecture Ex. 10.3: I_G = m r² (1 − 4/π²) = 0.5947 m r²; after 90° ω = 1.324 √(g/r)
// (clockwise), α = 0, F = 0 and N = 2.12 m g.
#[test]
fn ex10_3_half_pipe_after_90_degrees() {
    let s = scene("ex10-3");
    let mut sim = simulate(&s);
    assert!(sim.stopped, "the pipe turns 90° within {} s", s.model.duration);
    let r = sim_report(&s, &mut sim);
    let mp = mass_of(&s, "pipe");
    let r0 = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let radius = r0.points["pipe.O"].position[1];
    let pipe = &r.bodies["pipe"];
    let c = contact(&r, "contact");
    checks("10.3")
        .check("I_G / (m r^2)", mp.inertia / (mp.mass * radius * radius))
        // Clockwise: the lecture's magnitude is −ω.
        .check_within("omega / sqrt(g/r) after 90 deg", -pipe.omega / (g(&s) / radius).sqrt(), INTEGRATED)
        .check_within("alpha at that instant", pipe.alpha, INTEGRATED)
        .check_within("friction F at that instant", c.friction, INTEGRATED)
        .check_within("N / (m g)", c.normal / (mp.mass * g(&s)), INTEGRATED)
        .all();
}

// Ex. 10.3: G sits 2r/π from O, level with it at release and directly below it after 90°,
// when the contact is the middle of the arc; the pipe rolls (v_contact = 0, v_O = −ω r),
// the contact pushes (N > 0) with no friction needed; T + V is conserved (ledger residual)
// and the energy balance m g (2r/π) = ½ (I_G + m (r − 2r/π)²) ω² holds; the joints hold.
#[test]
fn ex10_3_rolling_half_pipe_energy() {
    let s = scene("ex10-3");
    let r0 = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let d = 2.0 / PI;
    assert_close("G at release", sub(r0.bodies["pipe"].position, r0.points["pipe.O"].position), [d, 0.0], 1e-12);
    let mut sim = simulate(&s);
    let r = sim_report(&s, &mut sim);
    let pipe = &r.bodies["pipe"];
    let o = r.points["pipe.O"].position;
    assert_close("G below O after 90°", sub(pipe.position, o), [0.0, -d], 1e-9);
    assert_small("angle at the event + 90°", pipe.angle + FRAC_PI_2, 1e-12);
    let cp = reaction(&r, "contact").point;
    assert_small("contact below O", cp[0] - o[0], 1e-9);
    assert_small("O rolled πr/2 to the right", o[0] - FRAC_PI_2, 1e-9);
    assert_small("v_O = −ω r", r.points["pipe.O"].velocity[0] + pipe.omega, 1e-12);
    let c = contact(&r, "contact");
    assert!(c.normal > 0.0 && c.regime == "rolling", "{c:?}");
    let mp = mass_of(&s, "pipe");
    let gv = g(&s);
    let w2 = 2.0 * mp.mass * gv * d / (mp.inertia + mp.mass * (1.0 - d).powi(2));
    assert_small("energy balance ω²", pipe.omega.powi(2) - w2, 1e-9);
    assert_small("ω/√(g/r) = √(2/(π − 2))", -pipe.omega / gv.sqrt() - (2.0 / (PI - 2.0)).sqrt(), 1e-9);
    assert_ledger_and_joints("Ex. 10.3", &sim);
}

// ---------------------------------------------------------------------------------------
// 10.4

// Lecture Ex. 10.4: impulse–momentum with the disks' rotation: 10 N × 2.5 s =
// (6 + 2 × 4 + 2 × ½ × 4) v, v = 1.389 m/s to the left; the disks turn at v/r = 18.52 rad/s
// (counter-clockwise, rolling left; not printed).
#[test]
fn ex10_4_carriage_after_2_5_s() {
    let s = scene("ex10-4");
    let mut sim = simulate(&s);
    assert!((sim.t - 2.5).abs() < 1e-12, "ran to {}", sim.t);
    let r = sim_report(&s, &mut sim);
    assert_small("disks turn alike", r.bodies["disk1"].omega - r.bodies["disk2"].omega, 1e-12);
    checks("10.4")
        .check_within("carriage velocity at t = 2.5 s", r.bodies["carriage"].velocity[0], INTEGRATED)
        .check_within("disk angular velocity", r.bodies["disk1"].omega, INTEGRATED)
        .all();
}

// Ex. 10.4: impulse–momentum with the effective mass m_c + Σ (m_d + I_d/r²) = 18 kg: P t =
// 18 v; the system's linear momentum is the impulse of P and of the floor's friction,
// (P + ΣF) t (both constant); the disks roll (ω r = −v), the carriage translates, the
// energy ledger closes (the work of P is the kinetic energy gained) and the joints hold.
#[test]
fn ex10_4_impulse_momentum() {
    let s = scene("ex10-4");
    let mut sim = simulate(&s);
    let r = sim_report(&s, &mut sim);
    let (mc, md) = (mass_of(&s, "carriage"), mass_of(&s, "disk1"));
    let radius = 0.075;
    let m_eff = mc.mass + 2.0 * (md.mass + md.inertia / (radius * radius));
    assert_small("effective mass 18 kg", m_eff - 18.0, 1e-12);
    let (t, p) = (r.t, -10.0);
    let v = r.bodies["carriage"].velocity[0];
    assert_small("P t = m_eff v", m_eff * v - p * t, 1e-9);
    let k = kinetics(&r);
    let friction: f64 = k.contacts.iter().map(|c| c.friction).sum();
    // The floor's friction on each disk points right, against P: it is what spins the disks
    // (I α = r F).
    assert!(k.contacts.iter().all(|c| c.regime == "rolling" && c.friction > 0.0), "friction against P: {:?}", k.contacts);
    for d in ["disk1", "disk2"] {
        let f = k.contacts.iter().find(|c| c.joint == format!("contact{}", &d[4..])).map(|c| c.friction).unwrap_or(f64::NAN);
        assert_small(&format!("{d}: I α = r F"), md.inertia * r.bodies[d].alpha - radius * f, 1e-12);
    }
    assert_small("Σ m v = (P + ΣF) t", k.linear_momentum[0] - (p + friction) * t, 1e-9);
    for d in ["disk1", "disk2"] {
        assert_small(&format!("{d}: ω r = −v"), r.bodies[d].omega * radius + v, 1e-12);
    }
    assert_small("carriage angle", r.bodies["carriage"].angle, 1e-12);
    // Newton's third law at the axles: the carriage feels F_axle, each disk −F_axle.
    let gv = g(&s);
    let (a1, a2) = (reaction(&r, "axle1"), reaction(&r, "axle2"));
    assert_eq!((a1.bodies[0].as_str(), a2.bodies[0].as_str()), ("carriage", "carriage"));
    let on_carriage = add(add(a1.force, a2.force), [p, -mc.mass * gv]);
    assert_close("carriage: F_axle1 + F_axle2 + P + m g = m a", on_carriage, scale(mc.mass, r.bodies["carriage"].acceleration), 1e-9);
    for (d, axle, floor) in [("disk1", a1, "contact1"), ("disk2", a2, "contact2")] {
        let f = reaction(&r, floor);
        assert_eq!(f.bodies[0], d);
        let on_disk = add(add(scale(-1.0, axle.force), f.force), [0.0, -md.mass * gv]);
        assert_close(&format!("{d}: −F_axle + floor + m g = m a"), on_disk, scale(md.mass, r.bodies[d].acceleration), 1e-9);
    }
    let e = sim.energy();
    let wp = e.work.iter().find(|(n, _)| n == "P").map(|x| x.1).unwrap_or(f64::NAN);
    assert_small("work of P = T", wp - e.kinetic, 1e-9);
    assert_small("T = ½ m_eff v²", e.kinetic - 0.5 * m_eff * v * v, 1e-9);
    assert_ledger_and_joints("Ex. 10.4", &sim);
}

// ---------------------------------------------------------------------------------------
// 10.6

/// Ex. 10.6 with restitution `e`; with `stop_at_impact` the run ends right after the impact.
fn knob_bar(e: f64, stop_at_impact: bool) -> rbkin_core::Scene {
    edited(&scene("ex10-6"), |spec| {
        let actions = &mut spec.events[0].actions;
        for a in actions.iter_mut() {
            if let ActionSpec::Impact { restitution, .. } = a {
                *restitution = e;
            }
        }
        if stop_at_impact {
            actions.push(ActionSpec::Stop);
        }
    })
}

/// The restitution of the scene's impact action.
fn restitution(s: &rbkin_core::Scene) -> f64 {
    s.spec
        .events
        .iter()
        .flat_map(|e| &e.actions)
        .find_map(|a| match a {
            ActionSpec::Impact { restitution, .. } => Some(*restitution),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no impact action"))
}

/// World direction of A → G in degrees, in [0, 360).
fn bar_direction(r: &rbkin_core::Report) -> f64 {
    let ag = sub(r.points["bar.G"].position, r.points["bar.A"].position);
    deg(ag[1].atan2(ag[0])).rem_euclid(360.0)
}

/// Where the bar comes to rest after the rebound with restitution `e` (degrees, A → G).
fn rest_direction(e: f64) -> f64 {
    let s = knob_bar(e, false);
    let mut sim = simulate(&s);
    assert!(sim.stopped, "e = {e}: the bar comes to rest after the rebound");
    bar_direction(&sim_report(&s, &mut sim))
}

// Lecture Ex. 10.6: falling 180° from upright, ω = √(6g/L) just before the impact; the
// rebound to the horizontal needs ω' = √(3g/L) (clockwise) after it, so e = ω'/ω = 1/√2 =
// 0.707. Here e is found as the lecture finds it, from the rebound: by shooting on e until
// the simulated bar comes to rest horizontal (A → G pointing at 180°); the scene's own
// e = 1/√2 is then checked to bring it to rest at 180°.
#[test]
fn ex10_6_coefficient_of_restitution_from_the_rebound() {
    let s = scene("ex10-6");
    let mut sim = simulate(&s);
    assert!(sim.stopped, "the bar comes to rest after the rebound");
    let hit = event_record(&sim, "K strikes the wall").clone();
    let r = sim_report(&s, &mut sim);
    let l = norm(sub(r.points["bar.E"].position, r.points["bar.A"].position));
    let unit_w = (g(&s) / l).sqrt();
    // Secant iteration on e: rest direction(e) = 180°.
    let (mut e0, mut e1) = (0.6, 0.8);
    let (mut f0, mut f1) = (rest_direction(e0) - 180.0, rest_direction(e1) - 180.0);
    for _ in 0..20 {
        if f1.abs() < 1e-10 {
            break;
        }
        let e2 = e1 - f1 * (e1 - e0) / (f1 - f0);
        (e0, f0) = (e1, f1);
        e1 = e2;
        f1 = rest_direction(e1) - 180.0;
    }
    checks("10.6")
        .check_within("omega just before impact / sqrt(g/L)", omega_in(&hit.omega_before, "bar") / unit_w, INTEGRATED)
        .check_within("omega just after impact / sqrt(g/L)", omega_in(&hit.omega_after, "bar") / unit_w, INTEGRATED)
        .check_within("coefficient of restitution e", e1, INTEGRATED)
        .check_within("rebound: bar angle at rest after impact", bar_direction(&r), INTEGRATED)
        .all();
}

// Ex. 10.6: the impact law and the impulses. The knob's normal velocity reverses with
// factor e (for a pinned bar, ω⁺ = −e ω⁻); the pin's and the wall's impulses change the
// momentum, m (v_G⁺ − v_G⁻) = P_A + P_K, and the moment of the wall's impulse about A
// changes the angular momentum, I_A (ω⁺ − ω⁻) = r_AK × P_K; the energy lost is (1 − e²) T⁻.
// With e = 1 the impact conserves T + V; with e = 0 the knob leaves the wall with no
// normal separation speed. The ledger (the impact's loss included) closes and the pin holds.
#[test]
fn ex10_6_impact_law_impulses_and_energy() {
    let s = scene("ex10-6");
    let mut sim = simulate(&s);
    let hit = event_record(&sim, "K strikes the wall").clone();
    let e = restitution(&s);
    assert_small("the scene's e = 1/√2", e - std::f64::consts::FRAC_1_SQRT_2, 1e-16);
    let (w0, w1) = (omega_in(&hit.omega_before, "bar"), omega_in(&hit.omega_after, "bar"));
    assert_small("ω⁺ = −e ω⁻", w1 + e * w0, 1e-12);
    let imp = |n: &str| hit.impulses.get(n).copied().unwrap_or([f64::NAN; 2]);
    let (pa, pk) = (imp("A"), imp("impact"));
    let mp = mass_of(&s, "bar");
    // At the impact the bar points down: G = (0, −L/2), K = (0, −0.8).
    let (rg, rk) = ([0.0, -0.5], [0.0, -0.8]);
    let dv = scale(w1 - w0, perp(rg));
    assert_close("m Δv_G = P_A + P_K", scale(mp.mass, dv), add(pa, pk), 1e-9);
    let ia = mp.inertia + mp.mass * 0.25;
    assert_small("I_A Δω = r_AK × P_K", ia * (w1 - w0) - cross(rk, pk), 1e-9);
    assert!(pk[0] < 0.0 && pk[1].abs() < 1e-12, "the wall pushes the knob along −x: {pk:?}");
    let t_before = 0.5 * ia * w0 * w0;
    assert_small("energy lost = (1 − e²) T⁻", (hit.energy_before - hit.energy_after) - (1.0 - e * e) * t_before, 1e-9);
    let _ = sim_report(&s, &mut sim);
    assert_ledger_and_joints("Ex. 10.6", &sim);

    // e = 1: no energy lost.
    let elastic = knob_bar(1.0, true);
    let mut sim1 = simulate(&elastic);
    let h1 = event_record(&sim1, "K strikes the wall").clone();
    assert!(sim1.stopped && sim1.events.len() == 1, "{:?}", sim1.events.iter().map(|e| &e.name).collect::<Vec<_>>());
    assert!((h1.energy_after - h1.energy_before).abs() <= 1e-12 * h1.energy_before.abs().max(1.0), "e = 1: T + V {} -> {}", h1.energy_before, h1.energy_after);
    assert_ledger_and_joints("Ex. 10.6, e = 1", &sim1);
    let r1 = sim_report(&elastic, &mut sim1);
    assert_small("e = 1: ω⁺ = −ω⁻", r1.bodies["bar"].omega + omega_in(&h1.omega_before, "bar"), 1e-12);

    // e = 0: the knob stays on the wall (no normal separation speed).
    let plastic = knob_bar(0.0, true);
    let mut sim0 = simulate(&plastic);
    assert!(sim0.stopped);
    let r0 = sim_report(&plastic, &mut sim0);
    let vk = r0.points["bar.K"].velocity;
    assert_small("e = 0: normal velocity of K", dot(vk, [-1.0, 0.0]), 1e-12);
    assert_small("e = 0: the bar stops", r0.bodies["bar"].omega, 1e-12);
    assert_close("e = 0: K at the wall", r0.points["bar.K"].position, [0.0, -0.8], 1e-9);
    assert_ledger_and_joints("Ex. 10.6, e = 0", &sim0);
}

// Chapter 10 as a whole: examples.json has exactly the five examples tested above, plus an
// empty placeholder for the missing 10.5 (nothing asked, no scene); each scene is a dynamic
// one with one degree of freedom and nothing redundant.
#[test]
fn ch10_scenes_are_dynamic_with_one_dof() {
    assert!(example("10.5").asked.is_empty(), "Example 10.5 is not in the lecture: nothing to check");
    let ids: Vec<&str> = examples().iter().map(|e| e.id.as_str()).filter(|id| id.starts_with("10.") && *id != "10.5").collect();
    assert_eq!(ids, ["10.1", "10.2", "10.3", "10.4", "10.6"]);
    for id in ids {
        let scene_id = format!("ex{}", id.replace('.', "-"));
        let s = scene(&scene_id);
        let st = &s.structure;
        assert_eq!((st.dof, st.redundant, st.overdriven), (1, 0, 0), "{scene_id}: {st:?}");
        assert!(s.is_dynamic() && s.spec.drivers.is_empty(), "{scene_id}");
    }
    assert!(!scene_path("ex10-5").exists(), "there is no Example 10.5");
}

// ---------------------------------------------------------------------------------------
// Through the scene's front door (`Scene::analyze`, `Scene::find_event`, as `rbkin analyze`
// and the widget read a scene): the same answers as the simulation with the scene's events.

// Ex. 10.2 at t = 0.35 s, after B is removed: the motion is that of 3 kg (the state is
// simulated with the mass change), so the report's kinetics must be too: the cord holds C
// with T = m (g + a_y), m = 3 kg, and the momentum is 3 kg × v. (Core problem, reported:
// `Scene::report` builds its kinetics from the scene's initial masses, 4.8 kg.)
#[test]
fn ex10_2_report_after_the_removal_has_the_new_mass() {
    let s = scene("ex10-2");
    let r = s.analyze(0.35).unwrap_or_else(|e| panic!("{e}"));
    let c = &r.bodies["C"];
    assert!(r.t == 0.35 && c.velocity[1] < -1.848, "after the removal: {:?}", c.velocity);
    let tension = reaction(&r, "cord").force[1];
    assert_small("cord tension − 3 kg (g + a_y)", tension - 3.0 * (g(&s) + c.acceleration[1]), 1e-9);
    assert_small("momentum − 3 kg v", kinetics(&r).linear_momentum[1] - 3.0 * c.velocity[1], 1e-9);
}

// Ex. 10.2 and 10.6 located by `find_event`: the events before the one asked for must act
// as in the scene (B's removal, the impact), or the motion searched is another one. (Core
// problem, reported: `Scene::find_event` drops the actions of every other event.)
#[test]
fn ex10_2_and_10_6_events_located_after_earlier_actions() {
    let r = event_report("ex10-2", "C strikes D");
    check_within("10.2", "v of C as it strikes D", -r.bodies["C"].velocity[1], INTEGRATED);
    let r = event_report("ex10-6", "rest after rebound");
    check_within("10.6", "rebound: bar angle at rest after impact", bar_direction(&r), INTEGRATED);
}
