//! Chapter 9: plane motion of rigid bodies, Newton's second law (Examples 9.1–9.6).
//!
//! Each example test reads every asked quantity off the report (or, for the lecture's
//! "assume it rolls" step of 9.6 and the before-removal check of 9.2, off one solve of the
//! kinetics with changed regimes or masses) and hands it to the `examples.json` entry of the
//! same name. Instantaneous answers are held to `EXACT`; 9.2's speed after 2.5 s needs a time
//! integration and is held to `INTEGRATED`. Invariant tests check Newton–Euler balances,
//! Newton's third law at the joints and what the example implies without printing it.

use rbkin_core::constraint::ConstraintKind;
use rbkin_core::dynamics::Kinetics;
use rbkin_core::spec::{LoadSpec, PointSpec};
use rbkin_lecture_tests::*;

/// The moment of couple load `name` (N·m).
fn couple(s: &rbkin_core::Scene, name: &str) -> f64 {
    s.spec
        .loads
        .iter()
        .find_map(|l| match l {
            LoadSpec::Couple { name: Some(n), moment, .. } if n == name => Some(*moment),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no couple {name}"))
}

// ---------------------------------------------------------------------------------------
// 9.1

// Lecture Ex. 9.1: the plate translates (α = 0); a_t = 1.504 m/s² along the path of B
// (60° above +x); Bt = M/AB = 300 N; the force at C is 276 N (link CD in tension).
#[test]
fn ex9_1_force_at_pin_c() {
    let r = report("ex9-1", 0.0);
    let plate = &r.bodies["plate"];
    let (a, b) = (r.points["AB.A"].position, r.points["AB.B"].position);
    // Direction in which B starts to move when AB turns counter-clockwise about A.
    let t = unit(perp(sub(b, a)));
    assert_small("path tangent is 60° above +x", deg(t[1].atan2(t[0])) - 60.0, 1e-12);
    let fb = reaction(&r, "B");
    assert_eq!(fb.bodies, ["plate".to_string(), "AB".to_string()], "pin B's force is read on the plate");
    let fc = reaction(&r, "C");
    assert_eq!(fc.bodies[0], "plate");
    checks("9.1")
        .check("plate angular acceleration", plate.alpha)
        .check("a_t of plate (along path tangent, 60 deg above +x)", dot(plate.acceleration, t))
        .check("B_t (tangential pin force on plate at B)", dot(fb.force, t))
        .check("B_n (pin force on plate at B along B->A)", dot(fb.force, unit(sub(a, b))))
        .check("|F_C| force at pin C", norm(fc.force))
        .all();
}

// Ex. 9.1: Newton's third law and the massless links. Each link has no mass, so the forces
// on it balance: the pin at A on AB cancels the plate's push at B (−F_B), and the moments
// about A close with the couple, M = AB × F_B(on plate). Link CD carries no couple, so it
// is a two-force member: F_C lies along CD and pulls the plate toward D (tension). The
// plate: F_B + F_C + m g = m a_G and Σ M_G = I α = 0.
#[test]
fn ex9_1_massless_links_and_plate_balance() {
    let s = scene("ex9-1");
    let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let (fa, fb, fc, fd) = (reaction(&r, "A"), reaction(&r, "B"), reaction(&r, "C"), reaction(&r, "D"));
    assert_eq!((fa.bodies[0].as_str(), fd.bodies[0].as_str()), ("AB", "CD"));
    let p = |n: &str| r.points[n].position;
    let tol = 1e-9 * norm(fb.force);
    // Link AB: F_A + (−F_B) = 0; M + (B − A) × (−F_B) = 0.
    assert_close("ΣF on link AB", sub(fa.force, fb.force), [0.0, 0.0], tol);
    assert_small("ΣM_A on link AB", couple(&s, "M") - cross(sub(p("AB.B"), p("AB.A")), fb.force), tol);
    // Link CD: F_D + (−F_C) = 0 and F_C ∥ CD, toward D.
    assert_close("ΣF on link CD", sub(fd.force, fc.force), [0.0, 0.0], tol);
    let cd = sub(p("CD.D"), p("CD.C"));
    assert_small("F_C along CD", cross(unit(cd), fc.force), tol);
    assert!(dot(fc.force, cd) > 0.0, "link CD is in tension: {:?}", fc.force);
    // Pins carry no couple.
    for x in [fa, fb, fc, fd] {
        assert_small(&format!("couple of pin {}", x.joint), x.couple, tol);
    }
    // The plate.
    let m = mass_of(&s, "plate").mass;
    let plate = &r.bodies["plate"];
    let sum = add(add(fb.force, fc.force), [0.0, -m * g(&s)]);
    assert_close("F_B + F_C + m g = m a_G", sum, scale(m, plate.acceleration), tol);
    let gp = plate.position;
    let mg = cross(sub(p("plate.B"), gp), fb.force) + cross(sub(p("plate.C"), gp), fc.force);
    assert_small("Σ M_G on the plate", mg, tol);
}

// Ex. 9.1: ABCD is a parallelogram, so the plate translates: α = 0 now, every plate point
// has G's acceleration, and over a simulated 0.2 s the plate neither turns nor spins while
// the links swing (the massless links leave M singular; the augmented system stays regular).
#[test]
fn ex9_1_plate_does_not_rotate() {
    let s = scene("ex9-1");
    let r0 = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    assert_small("α of the plate", r0.bodies["plate"].alpha, TIGHT);
    for pt in ["plate.B", "plate.C"] {
        assert_close(&format!("a of {pt} = a_G"), r0.points[pt].acceleration, r0.bodies["plate"].acceleration, TIGHT);
    }
    let mut sim = simulate(&s);
    assert!((sim.t - 0.2).abs() < 1e-12, "ran to {}", sim.t);
    let r = sim_report(&s, &mut sim);
    let plate = &r.bodies["plate"];
    assert_small("plate angle after 0.2 s", plate.angle, 1e-9);
    assert_small("plate ω after 0.2 s", plate.omega, 1e-9);
    assert!(r.bodies["AB"].angle > 0.01, "link AB has swung: {}", r.bodies["AB"].angle);
    assert_small("AB and CD stay parallel", r.bodies["AB"].angle - r.bodies["CD"].angle, 1e-9);
    assert!(sim.max_violation <= 1e-9, "joint violation {:e}", sim.max_violation);
    assert_small("energy ledger residual (J)", sim.energy().residual, 1e-9);
}

// ---------------------------------------------------------------------------------------
// 9.2

// Lecture Ex. 9.2: I = 6 × 0.135² = 0.10935 kg·m², α = 6.37 rad/s² (clockwise),
// aA = 0.12 α = 0.7648 m/s² ↑ (a rounding: exact 0.764726), vA = aA t = 1.912 m/s ↑ at
// 2.5 s. Not printed: the tension in cord A, and α = 0 with three collars on A.
#[test]
fn ex9_2_pulley_after_a_collar_is_removed() {
    let s = scene("ex9-2");
    let r0 = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let r = s.analyze(2.5).unwrap_or_else(|e| panic!("{e}"));
    assert!((r.t - 2.5).abs() < 1e-12);
    let cord_a = reaction(&r0, "cord A");
    assert_eq!(cord_a.bodies[0], "A", "cord A's force is read on the collars");
    // Before removal: three collars (3.6 kg) on A, at rest: the same pose with A's mass changed.
    let mut kin = Kinetics::new(&s.model);
    let a = col(&s, "A");
    kin.mass[a / 3] = [3.6, 3.6, 0.0];
    let s0 = s.initial_state().unwrap_or_else(|e| panic!("{e}"));
    let before = kin.solve_settled(&s0.q, &s0.qd, 0.0).unwrap_or_else(|e| panic!("{e}"));
    checks("9.2")
        .check("I pulley", mass_of(&s, "pulley").inertia)
        .check("alpha pulley", r0.bodies["pulley"].alpha)
        // Rounding: the lecture multiplies 0.12 m by its rounded α = 6.3727.
        .slip("aA", r0.bodies["A"].acceleration[1], "0.7648 from the rounded α; exact 0.764726")
        .check_within("vA at t = 2.5 s", r.bodies["A"].velocity[1], INTEGRATED)
        .check("cord A tension after release", cord_a.force[1])
        .check("alpha with 3 collars on A (before removal)", before.qdd[col(&s, "pulley") + 2])
        .all();
}

// Ex. 9.2: the cords are y_A + 0.12 φ = const and y_B − 0.18 φ = const, so aA = −0.12 α and
// aB = 0.18 α; each stack obeys T − m g = m a; the pulley I α = 0.12 T_A − 0.18 T_B and its
// axle carries its weight and both tensions. The motion has constant acceleration, so the
// integrated vA(2.5 s) is aA × 2.5 s; the energy ledger closes and the joints hold.
#[test]
fn ex9_2_cords_tensions_and_constant_acceleration() {
    let s = scene("ex9-2");
    let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let alpha = r.bodies["pulley"].alpha;
    let (aa, ab) = (r.bodies["A"].acceleration, r.bodies["B"].acceleration);
    assert_close("a_A = −0.12 α ↑", aa, [0.0, -0.12 * alpha], TIGHT);
    assert_close("a_B = 0.18 α ↑", ab, [0.0, 0.18 * alpha], TIGHT);
    let (ta, tb) = (reaction(&r, "cord A").force[1], reaction(&r, "cord B").force[1]);
    let (m, gv) = (2.4, g(&s));
    assert_small("T_A − m g = m a_A", ta - m * gv - m * aa[1], 1e-9 * ta);
    assert_small("T_B − m g = m a_B", tb - m * gv - m * ab[1], 1e-9 * tb);
    let ip = mass_of(&s, "pulley").inertia;
    assert_small("I α = 0.12 T_A − 0.18 T_B", ip * alpha - (0.12 * ta - 0.18 * tb), 1e-9 * ta);
    let axle = reaction(&r, "axle").force;
    assert_close("axle = weight + T_A + T_B", axle, [0.0, mass_of(&s, "pulley").mass * gv + ta + tb], 1e-9 * ta);
    for guide in ["guide A", "guide B"] {
        assert_close(&format!("{guide} carries nothing"), reaction(&r, guide).force, [0.0, 0.0], 1e-9 * ta);
    }
    let mut sim = simulate(&s);
    let r25 = sim_report(&s, &mut sim);
    let va = r25.bodies["A"].velocity[1];
    assert!((va - 2.5 * aa[1]).abs() <= 1e-9 * va, "vA(2.5 s) = {va}, aA × 2.5 s = {}", 2.5 * aa[1]);
    assert!(sim.max_violation <= 1e-9, "joint violation {:e}", sim.max_violation);
    assert_small("energy ledger residual (J)", sim.energy().residual, 1e-9);
}

// ---------------------------------------------------------------------------------------
// 9.3

/// Ex. 9.3's bar at angle `theta` (rad) from the vertical, L = 1 m: A on the floor at
/// (−L sin θ, 0), B on the wall at (0, L cos θ).
fn bar_at(theta: f64) -> rbkin_core::Scene {
    edited(&scene("ex9-3"), |spec| {
        let (a, b) = ([-theta.sin(), 0.0], [0.0, theta.cos()]);
        let gp = [0.5 * a[0], 0.5 * b[1]];
        let body = &mut spec.bodies[0];
        body.position = Some(gp);
        body.points.insert("A".into(), a);
        body.points.insert("B".into(), b);
        body.points.insert("G".into(), gp);
        body.shapes = vec![rbkin_core::spec::ShapeSpec::Bar { points: vec![PointSpec::Name("A".into()), PointSpec::Name("B".into())] }];
    })
}

// Lecture Ex. 9.3: α = (3g/2L) sin θ, clockwise: α L/(g sin θ) = 1.5; at L = 1 m, θ = 30°,
// α = −7.3575 rad/s². Not printed: the floor and wall reactions.
#[test]
fn ex9_3_bar_released_against_wall_and_floor() {
    let s = scene("ex9-3");
    let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let bar = &r.bodies["AB"];
    let ab = sub(r.points["AB.B"].position, r.points["AB.A"].position);
    let (l, sin_theta) = (norm(ab), ab[0] / norm(ab));
    assert_small("θ = 30°", deg(sin_theta.asin()) - 30.0, 1e-12);
    let mg = mass_of(&s, "AB").mass * g(&s);
    checks("9.3")
        // The bar turns clockwise: the lecture's magnitude is −α.
        .check("alpha * L / (g sin theta)", -bar.alpha * l / (g(&s) * sin_theta))
        .check("alpha (L=1 m, theta=30 deg)", bar.alpha)
        .check("floor reaction A_y / (m g)", reaction(&r, "A").force[1] / mg)
        .check("wall reaction B_x / (m g)", reaction(&r, "B").force[0] / mg)
        .all();
}

// Ex. 9.3: A stays on the floor and B on the wall (a_A vertical and a_B horizontal
// components vanish); both contacts push at release (floor up, wall to the left), so
// treating them as bilateral is right; the floor and wall carry no tangential force;
// ΣF = m a_G. The same formula holds at 10°, 50° and 70°, with A_y = mg(1 − ¾ sin²θ) and
// B_x = −¾ mg sin θ cos θ.
#[test]
fn ex9_3_contacts_push_and_the_formula_holds_at_other_angles() {
    for theta_deg in [30.0f64, 10.0, 50.0, 70.0] {
        let th = theta_deg.to_radians();
        let s = bar_at(th);
        let r = s.analyze(0.0).unwrap_or_else(|e| panic!("θ = {theta_deg}°: {e}"));
        let bar = &r.bodies["AB"];
        let (fa, fb) = (reaction(&r, "A").force, reaction(&r, "B").force);
        let mg = mass_of(&s, "AB").mass * g(&s);
        let what = |q: &str| format!("θ = {theta_deg}°: {q}");
        assert_small(&what("a_A ⟂ floor"), r.points["AB.A"].acceleration[1], TIGHT);
        assert_small(&what("a_B ⟂ wall"), r.points["AB.B"].acceleration[0], TIGHT);
        assert!(fa[1] > 0.0 && fb[0] < 0.0, "{}: {fa:?} {fb:?}", what("both contacts push"));
        assert_small(&what("smooth floor"), fa[0], TIGHT);
        assert_small(&what("smooth wall"), fb[1], TIGHT);
        assert_small(&what("α L/(g sin θ) − 3/2"), -bar.alpha / (g(&s) * th.sin()) - 1.5, 1e-12);
        assert_small(&what("A_y/(mg) − (1 − ¾ sin²θ)"), fa[1] / mg - (1.0 - 0.75 * th.sin().powi(2)), 1e-12);
        assert_small(&what("B_x/(mg) + ¾ sin θ cos θ"), fb[0] / mg + 0.75 * th.sin() * th.cos(), 1e-12);
        let m = mass_of(&s, "AB").mass;
        assert_close(&what("ΣF = m a_G"), add(add(fa, fb), [0.0, -mg]), scale(m, bar.acceleration), 1e-12);
    }
}

// ---------------------------------------------------------------------------------------
// 9.4

// Lecture Ex. 9.4: α = 3M/(mL²), Rt = 3M/(2L), Rn = mg + mω²L/2; sample m = 2 kg, L = 1.2 m,
// M = 10 N·m, ω = 3 rad/s: α = 10.4167 rad/s², Rn = 30.42 N.
#[test]
fn ex9_4_bearing_reaction_components() {
    let s = scene("ex9-4");
    let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let bar = &r.bodies["bar"];
    let (m, mm) = (mass_of(&s, "bar").mass, couple(&s, "M"));
    let l = norm(sub(r.points["bar.E"].position, r.points["bar.O"].position));
    let f = reaction(&r, "O").force;
    assert!(bar.acceleration[0] > 0.0, "a_t of G points along +x: {:?}", bar.acceleration);
    checks("9.4")
        .check("alpha * m L^2 / M", bar.alpha * m * l * l / mm)
        .check("alpha (sample)", bar.alpha)
        .check("R_t * L / M  (horizontal, +x = direction of a_t)", f[0] * l / mm)
        .check("R_n (sample, upward)", f[1])
        .all();
}

// Ex. 9.4: G moves on a circle about O: a_G = (α L/2) t + (ω² L/2) n with t = +x, n = +y
// toward O; R + m g = m a_G; about the fixed pin I_O α = M (gravity has no moment with G
// below O), I_O = m L²/3.
#[test]
fn ex9_4_rotation_about_a_fixed_pin() {
    let s = scene("ex9-4");
    let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let bar = &r.bodies["bar"];
    let (m, l, mm) = (mass_of(&s, "bar").mass, 1.2, couple(&s, "M"));
    assert_small("ω as given", bar.omega - 3.0, TIGHT);
    assert_close("v_O = 0", r.points["bar.O"].velocity, [0.0, 0.0], TIGHT);
    assert_close("a_G", bar.acceleration, [bar.alpha * l / 2.0, bar.omega.powi(2) * l / 2.0], TIGHT);
    let f = reaction(&r, "O").force;
    assert_close("R + m g = m a_G", add(f, [0.0, -m * g(&s)]), scale(m, bar.acceleration), 1e-12);
    assert_small("I_O α − M", m * l * l / 3.0 * bar.alpha - mm, 1e-12);
    assert_small("I_G from the rod", mass_of(&s, "bar").inertia - m * l * l / 12.0, 1e-15);
}

// ---------------------------------------------------------------------------------------
// 9.5

// Lecture Ex. 9.5: α = 14.02 rad/s² (clockwise), F = −9.47 N (positive up the slope: the
// friction acts down it), N = 253 N; the least μs for rolling, |F|/N, is not printed.
#[test]
fn ex9_5_unbalanced_wheel_on_incline() {
    let r = report("ex9-5", 0.0);
    let c = contact(&r, "C");
    assert_eq!(c.regime, "rolling");
    checks("9.5")
        .check("alpha", r.bodies["wheel"].alpha)
        // The contact's friction is along the line's direction, down the slope; the
        // lecture's F is positive up the slope.
        .check("F (lecture sign: + up-slope)", -c.friction)
        .check("N", c.normal)
        .check("minimum mu_s = |F|/N", c.min_mu_static.unwrap_or(f64::NAN))
        .all();
}

// Ex. 9.5: rolling of an eccentric wheel: O moves along the incline with a_O = −r α down
// the slope (a_O · n = 0) while a_G ≠ a_O; N n + F t + m g = m a_G and the moment of the
// contact force about G is I α. Only ω² enters, so the forces are the same rolling up the
// slope (ω = +2 rad/s).
#[test]
fn ex9_5_eccentric_rolling_balances() {
    let s = scene("ex9-5");
    let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let w = &r.bodies["wheel"];
    let (t, n) = ([15f64.to_radians().cos(), -15f64.to_radians().sin()], [15f64.to_radians().sin(), 15f64.to_radians().cos()]);
    let ao = r.points["wheel.O"].acceleration;
    assert_small("a_O · n", dot(ao, n), TIGHT);
    assert_small("a_O · t = −r α", dot(ao, t) + 0.225 * w.alpha, TIGHT);
    assert!(norm(sub(w.acceleration, ao)) > 0.1, "a_G differs from a_O");
    assert_close("v_C = 0 (rolling)", r.points["wheel.C"].velocity, [0.0, 0.0], TIGHT);
    let c = contact(&r, "C");
    let force = add(scale(c.normal, n), scale(c.friction, t));
    assert_close("contact force = reaction", force, reaction(&r, "C").force, 1e-9);
    let mp = mass_of(&s, "wheel");
    assert_close("N n + F t + m g = m a_G", add(force, [0.0, -mp.mass * g(&s)]), scale(mp.mass, w.acceleration), 1e-9);
    let cp = reaction(&r, "C").point;
    assert_close("contact point C", cp, [0.0, 0.0], TIGHT);
    assert_small("Σ M_G = I α", cross(sub(cp, w.position), force) - mp.inertia * w.alpha, 1e-9);
    // Rolling up the slope instead.
    let up = edited(&s, |spec| {
        let b = &mut spec.bodies[0];
        b.omega = b.omega.map(|x| -x);
        b.velocity = b.velocity.map(|v| [-v[0], -v[1]]);
    });
    let ru = up.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let cu = contact(&ru, "C");
    assert_small("ω = +2", ru.bodies["wheel"].omega - 2.0, TIGHT);
    assert_small("same α", ru.bodies["wheel"].alpha - w.alpha, 1e-9);
    assert_small("same F", cu.friction - c.friction, 1e-9);
    assert_small("same N", cu.normal - c.normal, 1e-9);
}

// ---------------------------------------------------------------------------------------
// 9.6

// Lecture Ex. 9.6: assuming it rolls, α = 7.20 rad/s² (clockwise), a = 1.152 m/s², and the
// friction needed is 12.24 N ← > μs N = 0.2 × 49.05 = 9.81 N, so it slides; then
// F = μk N = 7.36 N ←, α = 3.65 rad/s² (counter-clockwise; the lecture's −3.65 is clockwise
// positive), a = 2.13 m/s². Not printed: the contact point's slip acceleration.
#[test]
fn ex9_6_rolls_or_slides() {
    let s = scene("ex9-6");
    let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let c = contact(&r, "C");
    let disk = &r.bodies["disk"];
    // The lecture's first step: the kinetics with the contact held (no regime settling).
    let s0 = s.initial_state().unwrap_or_else(|e| panic!("{e}"));
    let stick = Kinetics::new(&s.model).solve(&s0.q, &s0.qd, 0.0).unwrap_or_else(|e| panic!("{e}"));
    let k = col(&s, "disk");
    let mu_s = s
        .model
        .constraints
        .iter()
        .find_map(|c| match &c.kind {
            ConstraintKind::RollingLine(j) => j.friction.map(|f| f.mu_static),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no friction on the contact"));
    checks("9.6")
        .check("no-slip alpha (assumed)", stick.qdd[k + 2])
        .check("no-slip a", stick.qdd[k])
        // Friction along +x on the disk; the lecture's 12.24 N and 7.36 N point left.
        .check("friction needed for no slip", -c.friction_needed)
        .check("N", c.normal)
        .check("mu_s N", mu_s * c.normal)
        .check("slides? (1 = yes)", if c.regime == "sliding" { 1.0 } else { 0.0 })
        .check("kinetic friction mu_k N", -c.friction)
        .check("alpha when sliding", disk.alpha)
        .check("a when sliding", disk.acceleration[0])
        .check("slip acceleration of contact point", r.points["disk.C"].acceleration[0])
        .all();
}

// Ex. 9.6: the friction opposes the slip: the contact point starts to slip forward (+x),
// the friction points back (−x) with |F| = μk N, and μs is below the least μs rolling would
// need. Newton–Euler while sliding: P + F = m a, I α = 0.16 F + 0.08 P. The assumed rolling
// solve has F = m a − P = −12.24 N. Simulated for 0.5 s the disk keeps sliding, its slip
// velocity grows as 2.7125 t with the friction against it, and the energy ledger (the
// friction's loss included) closes.
#[test]
fn ex9_6_friction_opposes_the_slip() {
    let s = scene("ex9-6");
    let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{e}"));
    let c = contact(&r, "C");
    let slip_acc = r.points["disk.C"].acceleration[0];
    assert!(slip_acc > 0.0 && c.friction < 0.0, "friction {} against slip acceleration {slip_acc}", c.friction);
    assert_small("|F| = μk N", c.friction.abs() - 0.15 * c.normal, 1e-12);
    assert!(c.min_mu_static.unwrap_or(0.0) > 0.2, "rolling needs μs > 0.2: {:?}", c.min_mu_static);
    assert_small("slip velocity at rest", c.slip_velocity, TIGHT);
    let mp = mass_of(&s, "disk");
    let d = &r.bodies["disk"];
    assert_small("P + F = m a", 18.0 + c.friction - mp.mass * d.acceleration[0], 1e-12);
    assert_small("I α = 0.16 F + 0.08 P", mp.inertia * d.alpha - (0.16 * c.friction + 0.08 * 18.0), 1e-12);
    assert_small("normal = m g", c.normal - mp.mass * g(&s), 1e-12);
    let s0 = s.initial_state().unwrap_or_else(|e| panic!("{e}"));
    let stick = Kinetics::new(&s.model).solve(&s0.q, &s0.qd, 0.0).unwrap_or_else(|e| panic!("{e}"));
    assert_small("rolling friction = m a − P", c.friction_needed - (mp.mass * stick.qdd[col(&s, "disk")] - 18.0), 1e-12);

    let mut sim = simulate(&s);
    assert!((sim.t - 0.5).abs() < 1e-12 && sim.events.is_empty(), "no regime change: {:?}", sim.events);
    let r5 = sim_report(&s, &mut sim);
    let c5 = contact(&r5, "C");
    assert_eq!(c5.regime, "sliding");
    assert!((c5.slip_velocity - 2.7125 * 0.5).abs() <= 1e-9, "slip velocity after 0.5 s: {}", c5.slip_velocity);
    assert!(c5.friction * c5.slip_velocity < 0.0, "friction {} against slip {}", c5.friction, c5.slip_velocity);
    let e = sim.energy();
    assert_small("energy ledger residual (J)", e.residual, 1e-9);
    assert!(e.work.iter().any(|(n, w)| n == "C" && *w < 0.0), "friction takes energy out: {:?}", e.work);
    assert!(sim.max_violation <= 1e-9, "joint violation {:e}", sim.max_violation);
}

// Chapter 9 as a whole: examples.json has exactly the six examples tested above; each scene
// is a dynamic one with one degree of freedom, nothing redundant and no driver.
#[test]
fn ch9_scenes_are_dynamic_with_one_dof() {
    let ids: Vec<&str> = examples().iter().map(|e| e.id.as_str()).filter(|id| id.starts_with("9.")).collect();
    assert_eq!(ids, ["9.1", "9.2", "9.3", "9.4", "9.5", "9.6"]);
    for id in ids {
        let scene_id = format!("ex{}", id.replace('.', "-"));
        let s = scene(&scene_id);
        let st = &s.structure;
        assert_eq!((st.dof, st.redundant, st.overdriven), (1, 0, 0), "{scene_id}: {st:?}");
        assert!(s.is_dynamic() && s.spec.drivers.is_empty(), "{scene_id}");
        let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{scene_id}: {e}"));
        assert!(r.kinetics.is_some() && r.warnings.is_empty(), "{scene_id}: {:?}", r.warnings);
    }
}
