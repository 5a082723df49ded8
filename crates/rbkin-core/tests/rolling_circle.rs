//! Rolling on circles, outside and inside, with the contact laws of rolling on a line:
//! Coulomb friction (rolling ↔ sliding, least μ, slip velocity) and one-sided contact
//! (opening where the normal force would pull, striking again with restitution). Each
//! test against a closed form derived in its comment.
//!
//! Notation: a uniform disk (solid cylinder) of mass m, radius r, I = ½ m r², on a fixed
//! circle of radius R centred at the origin; θ is the bearing of the disk's centre from the
//! circle's centre (from the top outside, from the bottom inside), ρ = R + r outside and
//! ρ = R − r inside the distance of the centres. Rolling without slip, the centre moves at
//! v = ρ θ̇ and the disk turns at v / r, so T = ½ m v² + ½ (½ m r²)(v/r)² = ¾ m v².

use rbkin_core::simulate::{SimOptions, Simulator};
use rbkin_core::{load, Scene};
use serde_json::{json, Value};

const G: f64 = 9.81;
const M: f64 = 2.0;

fn scene(v: Value) -> Scene {
    load(&v.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

/// A disk of radius `r` on (or with `inside`, in) the fixed circle of radius `big` about
/// the origin, starting centred at `c` with velocity `v` and rate `omega`, with contact law
/// `extra` (`friction`, `unilateral`) and `gravity`.
fn disk_on_circle(big: f64, r: f64, inside: bool, (c, v, omega): ([f64; 2], [f64; 2], f64), extra: Value, gravity: [f64; 2]) -> Value {
    let mut joint = json!({ "type": "rolling", "name": "C", "wheel": { "center": "disk.G", "radius": r },
        "circle": { "center": "ground.O", "radius": big }, "inside": inside });
    if let Value::Object(m) = extra {
        for (k, x) in m {
            joint[k] = x;
        }
    }
    json!({
        "format": "rbkin-scene", "version": 1, "units": { "angle": "rad" }, "gravity": gravity,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "disk", "position": c, "points": { "G": c }, "velocity": v, "omega": omega,
            "mass_properties": { "type": "disk", "mass": M, "radius": r } } ],
        "joints": [ joint ],
        "duration": 5.0
    })
}

/// The bearing of the disk's centre from the top of the circle (clockwise positive).
fn from_top(sim: &Simulator) -> f64 {
    sim.q[0].atan2(sim.q[1])
}

// 1. A cylinder (r) released from rest at θ₀ near the top of a fixed rough cylinder (R),
// no slip. Energy: ¾ m v² = m g ρ (cos θ₀ − cos θ), so v² = (4/3) g ρ (cos θ₀ − cos θ).
// Along the radius: m g cos θ − N = m v² / ρ, so N = m g (7 cos θ − 4 cos θ₀) / 3, which
// is zero at cos θ = (4/7) cos θ₀ (4/7 from the very top). There the one-sided contact
// opens, and from then on the cylinder flies: its centre is a projectile.
#[test]
fn a_cylinder_leaves_the_top_of_a_cylinder_where_cos_theta_is_four_sevenths() {
    let (big, r, th0) = (1.0, 0.2, 0.02f64);
    let rho = big + r;
    let s = scene(disk_on_circle(big, r, false, ([rho * th0.sin(), rho * th0.cos()], [0.0, 0.0], 0.0), json!({ "unilateral": {} }), [0.0, -G]));
    let mut sim = Simulator::new(&s.model, SimOptions::default()).expect("starts");
    sim.stop_after = Some("C opens".into());
    sim.advance(5.0).expect("rolls and leaves");
    assert!(sim.stopped, "the contact never opened: {:?}", sim.events.iter().map(|e| &e.name).collect::<Vec<_>>());
    assert_eq!(sim.events.len(), 1, "{:?}", sim.events.iter().map(|e| &e.name).collect::<Vec<_>>());
    let th = from_top(&sim);
    let expected = (4.0 / 7.0 * th0.cos()).acos();
    assert!((th - expected).abs() < 1e-7, "opened at {th} rad, expected {expected}");
    // The speed there: v² = (4/3) g ρ (cos θ₀ − (4/7) cos θ₀) = (4/7) g ρ cos θ₀ = g ρ cos θ
    // (N = 0: gravity's radial part alone turns the centre).
    let v2 = 4.0 / 3.0 * G * rho * (th0.cos() - expected.cos());
    assert!((v2 - G * rho * expected.cos()).abs() < 1e-12);
    let v = sim.qd[0].hypot(sim.qd[1]);
    assert!((v * v - v2).abs() < 1e-7 * v2, "v² {} vs {v2}", v * v);
    // Free flight for 0.1 s: x = x₀ + vₓ τ, y = y₀ + v_y τ − ½ g τ², the spin constant, and
    // the centre farther than ρ from the axis (no contact).
    let (x0, y0, vx, vy, w0, t0) = (sim.q[0], sim.q[1], sim.qd[0], sim.qd[1], sim.qd[2], sim.t);
    sim.stopped = false;
    sim.stop_after = None;
    let tau = 0.1;
    sim.advance(t0 + tau).expect("flies");
    assert!(sim.events.len() == 1, "{:?}", sim.events.iter().map(|e| &e.name).collect::<Vec<_>>());
    assert!((sim.q[0] - (x0 + vx * tau)).abs() < 1e-9 && (sim.q[1] - (y0 + vy * tau - 0.5 * G * tau * tau)).abs() < 1e-9, "{:?}", &sim.q);
    assert!((sim.qd[2] - w0).abs() < 1e-9);
    assert!(sim.q[0].hypot(sim.q[1]) > rho + 1e-3);
    assert!(sim.energy().residual.abs() < 1e-9 * M * G * rho, "ledger residual {}", sim.energy().residual);
}

// 2. The same on a surface with finite μs. While it rolls, along the tangent
// m a = m g sin θ − F and about the centre F r = ½ m r² (a / r), so a = (2/3) g sin θ and
// F = (1/3) m g sin θ (up the slope), with N = m g (7 cos θ − 4 cos θ₀)/3 of test 1. It
// slips where F = μs N: sin θ = μs (7 cos θ − 4 cos θ₀), i.e. with A = 7 μs,
// A cos θ − sin θ = 4 μs cos θ₀: √(A² + 1) cos(θ + φ) = 4 μs cos θ₀, tan φ = 1/A. That is
// before it would leave (N > 0 there), and the report at that instant has F / N = μs.
#[test]
fn a_cylinder_on_a_cylinder_slips_where_the_friction_needed_reaches_mu_s_n() {
    let (big, r, th0, mu) = (1.0, 0.2, 0.02f64, 0.3);
    let rho = big + r;
    let v = disk_on_circle(
        big,
        r,
        false,
        ([rho * th0.sin(), rho * th0.cos()], [0.0, 0.0], 0.0),
        json!({ "unilateral": {}, "friction": { "static": mu, "kinetic": 0.2 } }),
        [0.0, -G],
    );
    let s = scene(v);
    let mut sim = Simulator::new(&s.model, SimOptions::default()).expect("starts");
    sim.stop_after = Some("C slides".into());
    sim.advance(5.0).expect("rolls and slips");
    assert!(sim.stopped, "{:?}", sim.events.iter().map(|e| &e.name).collect::<Vec<_>>());
    assert_eq!(sim.events.len(), 1, "it slides before anything else: {:?}", sim.events.iter().map(|e| &e.name).collect::<Vec<_>>());
    let a = 7.0 * mu;
    let expected = (4.0 * mu * th0.cos() / (a * a + 1.0).sqrt()).acos() - (1.0 / a).atan();
    let th = from_top(&sim);
    assert!((th - expected).abs() < 1e-7, "slides at {th} rad, expected {expected}");
    assert!(7.0 * expected.cos() - 4.0 * th0.cos() > 0.0, "it slips while still pressing");
    // The report at that instant: least μs = μs, N and F by the closed forms, no slip yet.
    let r = s.analyze_event("C slides").expect("solves").expect("happens");
    let c = &r.kinetics.as_ref().expect("kinetics").contacts[0];
    let n = M * G * (7.0 * expected.cos() - 4.0 * th0.cos()) / 3.0;
    let f = M * G * expected.sin() / 3.0;
    assert!((c.normal - n).abs() < 1e-6 * n, "N {} vs {n}", c.normal);
    assert!((c.friction_needed.abs() - f).abs() < 1e-6 * f, "F {} vs {f}", c.friction_needed);
    assert!((c.min_mu_static.expect("N > 0") - mu).abs() < 1e-6, "{:?}", c.min_mu_static);
    assert!(c.slip_velocity.abs() < 1e-6, "slip {}", c.slip_velocity);
    assert_eq!(c.mu_static, Some(mu));
    // Sliding on, it leaves the surface later (N falls to zero); kinetic friction only
    // takes energy, and the ledger T + V − U_friction closes.
    sim.stopped = false;
    sim.stop_after = Some("C opens".into());
    sim.advance(5.0).expect("slides and leaves");
    assert!(sim.stopped, "{:?}", sim.events.iter().map(|e| &e.name).collect::<Vec<_>>());
    let e = sim.energy();
    let work = e.work.iter().find(|w| w.0 == "C").expect("friction's work").1;
    assert!(work < 0.0, "friction's work {work}");
    assert!(e.residual.abs() < 1e-9 * M * G * rho, "ledger residual {}", e.residual);
}

// 3. A disk rolling inside a fixed circular track (a cylinder in a half-pipe). Energy:
// ¾ m ρ² θ̇² + m g ρ (1 − cos θ) is constant, so (3/2) ρ θ̈ = −g sin θ: a pendulum of length
// ℓ = 3ρ/2, whose period from amplitude θ₀ is T = 4 √(ℓ/g) K(sin(θ₀/2)) (K the complete
// elliptic integral of the first kind), → 2π √(3ρ/(2g)) for small θ₀.
// Forces at a pose θ with v² = (4/3) g ρ (cos θ − cos θ₀): along the tangent F = ½ m a,
// a = (2/3) g sin θ, so |F| = m g sin θ / 3, acting up the slope; toward the centre
// N − m g cos θ = m v² / ρ. So the least μs at release is tan θ₀ / 3, and at the bottom
// N = m g + m v² / ρ with v² = (4/3) g ρ (1 − cos θ₀).
#[test]
fn a_disk_rolling_inside_a_track_swings_as_a_pendulum_of_length_three_halves_rho() {
    let (big, r, th0) = (1.0, 0.25, 0.5f64);
    let rho = big - r;
    let c0 = [rho * th0.sin(), -rho * th0.cos()];
    let mut v = disk_on_circle(big, r, true, (c0, [0.0, 0.0], 0.0), json!({ "friction": { "static": 0.5, "kinetic": 0.4 } }), [0.0, -G]);
    v["events"] = json!([ { "name": "bottom", "quantity": { "type": "position", "point": "disk.G", "axis": "x" }, "equals": 0 },
        { "name": "turn", "quantity": { "type": "omega", "body": "disk" }, "equals": 0, "occurrence": 2 } ]);
    let s = scene(v);
    // The period: ω returns to zero at T/2 (the far end) and T (back at the start).
    let ell = 1.5 * rho;
    let k = (0.5 * th0).sin();
    let period = 4.0 * (ell / G).sqrt() * ellip_k(k);
    let turn = s.analyze_event("turn").expect("solves").expect("swings back");
    assert!((turn.t - period).abs() < 1e-7 * period, "period {} vs {period}", turn.t);
    assert!((turn.bodies["disk"].position[0] - c0[0]).abs() < 1e-7, "back at {:?}", turn.bodies["disk"].position);
    let small = 2.0 * std::f64::consts::PI * (3.0 * rho / (2.0 * G)).sqrt();
    assert!(period > small && period < small * 1.02, "{period} vs the small-amplitude {small}");
    // At release: N = m g cos θ₀, F = m g sin θ₀ / 3 up the slope, least μs tan θ₀ / 3.
    let r0 = s.analyze(0.0).expect("report");
    let c = &r0.kinetics.as_ref().expect("kinetics").contacts[0];
    assert_eq!(c.regime, "rolling");
    assert!((c.normal - M * G * th0.cos()).abs() < 1e-9, "N {}", c.normal);
    let up = [th0.cos(), th0.sin()];
    let reaction = r0.kinetics.as_ref().expect("kinetics").reactions.iter().find(|x| x.joint == "C").expect("C");
    let t = reaction.t.expect("a tangent");
    let f_up = c.friction * (t[0] * up[0] + t[1] * up[1]);
    assert!((f_up - M * G * th0.sin() / 3.0).abs() < 1e-9, "friction up the slope {f_up}");
    assert!((c.min_mu_static.expect("N > 0") - th0.tan() / 3.0).abs() < 1e-9, "{:?}", c.min_mu_static);
    assert!((c.min_mu_static.expect("N > 0") - c.friction.abs() / c.normal).abs() < 1e-12);
    // At the bottom: N = m g + m v²/ρ, no friction.
    let b = s.analyze_event("bottom").expect("solves").expect("reaches the bottom");
    let cb = &b.kinetics.as_ref().expect("kinetics").contacts[0];
    let v2 = 4.0 / 3.0 * G * rho * (1.0 - th0.cos());
    let speed = b.bodies["disk"].velocity[0].hypot(b.bodies["disk"].velocity[1]);
    assert!((speed * speed - v2).abs() < 1e-8, "v² {} vs {v2}", speed * speed);
    assert!((cb.normal - (M * G + M * v2 / rho)).abs() < 1e-7, "N at the bottom {} vs {}", cb.normal, M * G + M * v2 / rho);
    assert!(cb.friction.abs() < 1e-7, "F at the bottom {}", cb.friction);
    assert!(cb.slip_velocity.abs() < 1e-9);
}

/// K(k) = π / (2 AGM(1, √(1 − k²))).
fn ellip_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        a = an;
        b = bn;
    }
    std::f64::consts::PI / (2.0 * a)
}

// 4. Sliding inside a ring without gravity. The disk's centre moves at u = ρ θ̇ along k×e
// (e from the ring's centre to the disk's) and w = r ω; the contact point X = C + r e has
// velocity (u + w) k×e, so the slip along t = k×n = −k×e is s = −(u + w) and rolling is
// w = −u. Friction F along t on the disk: m u̇ = −F and ½ m r² ω̇ = (r e) × (F t) = −r F, so
// ẇ = −2F/m and (u + w)˙ = −3F/m. Kinetic friction opposes the slip: with u + w > 0,
// F = μk N and N = m u²/ρ (the only force toward the centre), so u̇ = −μk u²/ρ:
// u = u₀ / (1 + μk u₀ t / ρ), and u + w = (u₀ + w₀) + 3 (u − u₀). It rolls when u + w = 0:
// u* = (2 u₀ − w₀)/3 at t* = (ρ / μk)(1/u* − 1/u₀), and rolls on at u* (no force along the
// track needs friction). Friction's work: ¾ m u*² − (½ m u₀² + ¼ m w₀²).
#[test]
fn a_disk_spinning_the_wrong_way_inside_a_ring_slides_then_rolls() {
    let (big, r, mu_k) = (1.0, 0.2, 0.25);
    let rho = big - r;
    let (u0, w0) = (2.0, 2.0);
    let s = scene(disk_on_circle(big, r, true, ([0.0, -rho], [u0, 0.0], w0 / r), json!({ "friction": { "static": 0.3, "kinetic": mu_k } }), [0.0, 0.0]));
    let mut sim = Simulator::new(&s.model, SimOptions::default()).expect("starts");
    assert!(matches!(sim.kinetics().regimes[0], rbkin_core::dynamics::Regime::Sliding { .. }), "starts sliding");
    let u_star = (2.0 * u0 - w0) / 3.0;
    let t_star = rho / mu_k * (1.0 / u_star - 1.0 / u0);
    // Halfway, the slip has decayed as the closed form says.
    sim.advance(0.5 * t_star).expect("slides");
    assert!(sim.events.is_empty());
    let u = u0 / (1.0 + mu_k * u0 * 0.5 * t_star / rho);
    let speed = sim.qd[0].hypot(sim.qd[1]);
    assert!((speed - u).abs() < 1e-9, "u {speed} vs {u}");
    let slip = s.report(&sim.state().expect("state")).expect("report").kinetics.expect("kinetics").contacts[0].slip_velocity;
    let expected_slip = -((u0 + w0) + 3.0 * (u - u0));
    assert!((slip - expected_slip).abs() < 1e-8, "slip {slip} vs {expected_slip}");
    sim.advance(2.0 * t_star).expect("rolls");
    let names: Vec<&str> = sim.events.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["C rolls"]);
    assert!((sim.events[0].t - t_star).abs() < 1e-8, "rolls at {} vs {t_star}", sim.events[0].t);
    let speed = sim.qd[0].hypot(sim.qd[1]);
    assert!((speed - u_star).abs() < 1e-9, "rolls on at {speed} vs {u_star}");
    assert!((sim.qd[2] * r + u_star).abs() < 1e-9, "r ω = −u*: {}", sim.qd[2] * r);
    let e = sim.energy();
    let t0 = 0.5 * M * u0 * u0 + 0.25 * M * w0 * w0;
    let work = e.work.iter().find(|w| w.0 == "C").expect("friction's work").1;
    let expected_work = 0.75 * M * u_star * u_star - t0;
    assert!((work - expected_work).abs() < 1e-9 * t0, "friction's work {work} vs {expected_work}");
    assert!(e.residual.abs() < 1e-9 * t0, "ledger residual {}", e.residual);
}

// 5. A disk rolling (no slip) inside a vertical loop from the bottom at speed v₀. Energy:
// v² = v₀² − (4/3) g ρ (1 − cos θ) (θ from the bottom); toward the centre
// N + m g·n = m v²/ρ with g·n = −g cos θ, so N = m (v₀²/ρ − (4/3) g + (7/3) g cos θ): zero at
// cos θ = (4 − 3 v₀²/(g ρ)) / 7. With v₀² = 3 g ρ (too little for the loop, which needs
// (11/3) g ρ), cos θ = −5/7, above the horizontal, where v² = (5/7) g ρ.
#[test]
fn a_disk_in_a_loop_with_too_little_speed_leaves_the_track_where_n_is_zero() {
    let (big, r) = (1.0, 0.1);
    let rho = big - r;
    let v0 = (3.0 * G * rho).sqrt();
    let s = scene(disk_on_circle(big, r, true, ([0.0, -rho], [v0, 0.0], -v0 / r), json!({ "unilateral": { "restitution": 0.3 } }), [0.0, -G]));
    let mut sim = Simulator::new(&s.model, SimOptions::default()).expect("starts");
    sim.stop_after = Some("C opens".into());
    sim.advance(5.0).expect("leaves the track");
    assert!(sim.stopped, "{:?}", sim.events.iter().map(|e| &e.name).collect::<Vec<_>>());
    let cos_th = -sim.q[1] / rho;
    assert!((sim.q[0].hypot(sim.q[1]) - rho).abs() < 1e-9, "on the track when it leaves");
    assert!((cos_th + 5.0 / 7.0).abs() < 1e-8, "cos θ {cos_th} vs −5/7");
    assert!(sim.q[0] > 0.0, "on the way up the right side: {:?}", &sim.q);
    let v = sim.qd[0].hypot(sim.qd[1]);
    assert!((v * v - 5.0 / 7.0 * G * rho).abs() < 1e-7, "v² {} vs {}", v * v, 5.0 / 7.0 * G * rho);
    // It falls back onto the track and strikes it.
    sim.stopped = false;
    sim.stop_after = Some("C bounces".into());
    sim.advance(5.0).expect("strikes the track");
    let last = sim.events.last().expect("an event");
    assert_eq!(last.name, "C bounces");
    let im = last.impact.as_ref().expect("an impact");
    assert!(im.normal_velocity_before < 0.0);
    assert!((im.normal_velocity_after + 0.3 * im.normal_velocity_before).abs() < 1e-9, "{} vs −e·{}", im.normal_velocity_after, im.normal_velocity_before);
    assert!(sim.energy().residual.abs() < 1e-9 * M * G * rho, "ledger residual {}", sim.energy().residual);
}

// 6. A disk dropped from rest at height y₀ and horizontal offset b above a fixed cylinder
// (outside), or from (b, 0) inside a ring, without spin. It strikes when its centre is
// ρ from the axis: at y_c = ±√(ρ² − b²), after t = √(2 (y₀ − y_c)/g), at v = g t downward.
// The normal toward the disk is n = (b, y_c)/ρ outside and −(b, y_c)/ρ inside, so the
// normal velocity before is −v y_c/ρ outside and v y_c/ρ inside (both negative:
// approaching); after, −e times that. The normal through the disk's centre decouples it from
// the tangential impulse (the contact is rough: no friction law), which stops the slip.
#[test]
fn a_disk_striking_a_circle_rebounds_with_minus_e_times_its_normal_velocity() {
    let (big, r, b, e) = (1.0f64, 0.2f64, 0.3f64, 0.6);
    for inside in [false, true] {
        let (rho, y0) = if inside { (big - r, 0.0) } else { (big + r, 1.5) };
        let yc = if inside { -(rho * rho - b * b).sqrt() } else { (rho * rho - b * b).sqrt() };
        let s = scene(disk_on_circle(big, r, inside, ([b, y0], [0.0, 0.0], 0.0), json!({ "unilateral": { "restitution": e } }), [0.0, -G]));
        let mut sim = Simulator::new(&s.model, SimOptions::default()).expect("starts");
        sim.stop_after = Some("C bounces".into());
        sim.advance(3.0).expect("falls and strikes");
        assert!(sim.stopped, "inside {inside}: {:?} q {:?} t {}", sim.events.iter().map(|e| &e.name).collect::<Vec<_>>(), sim.q, sim.t);
        let ev = &sim.events[0];
        let t = (2.0 * (y0 - yc) / G).sqrt();
        assert!((ev.t - t).abs() < 1e-9, "inside {inside}: strikes at {} vs {t}", ev.t);
        let im = ev.impact.as_ref().expect("an impact");
        let v = G * t;
        let vn = if inside { v * yc / rho } else { -v * yc / rho };
        let n = if inside { [-b / rho, -yc / rho] } else { [b / rho, yc / rho] };
        assert!((im.normal[0] - n[0]).abs() < 1e-9 && (im.normal[1] - n[1]).abs() < 1e-9, "inside {inside}: n {:?} vs {n:?}", im.normal);
        assert!((im.normal_velocity_before - vn).abs() < 1e-8, "inside {inside}: {} vs {vn}", im.normal_velocity_before);
        assert!((im.normal_velocity_after + e * vn).abs() < 1e-8, "inside {inside}: after {} vs {}", im.normal_velocity_after, -e * vn);
        let c = &im.contacts[0];
        assert!(c.slip_after.abs() < 1e-9, "inside {inside}: rough, the slip stops: {}", c.slip_after);
        assert!(im.kinetic_energy_after < im.kinetic_energy_before);
    }
}

// 7. A wheel drawn overlapping the circle of a one-sided contact is refused, naming the
// wheel; a one-sided wheel drawn clear of the circle starts open (test 6 falls onto it).
#[test]
fn a_one_sided_wheel_drawn_overlapping_its_circle_is_refused() {
    for inside in [false, true] {
        let c = if inside { [0.0, -0.85] } else { [0.0, 1.15] };
        let v = disk_on_circle(1.0, 0.2, inside, (c, [0.0, 0.0], 0.0), json!({ "unilateral": {} }), [0.0, -G]);
        let e = load(&v.to_string()).expect_err("overlaps").to_string();
        assert!(e.contains("joints[0].wheel") && e.contains("one-sided"), "{e}");
    }
}
