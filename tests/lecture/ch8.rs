//! Chapter 8: plane kinematics of rigid bodies (Examples 8.1–8.6).
//!
//! Each example test reads every asked quantity off the report and hands it to the
//! `examples.json` entry of the same name (`checks(..).check(..)..all()` fails if one is
//! left out). Invariant tests check what the example implies without printing it.

use rbkin_lecture_tests::*;

// Lecture Ex. 8.1: ω = vO/r = 10 rad/s (clockwise), vA = 4 → + 1.732 ↑ = 4.36 m/s at 23.4°,
// vC = 0.
#[test]
fn ex8_1_wheel_point_velocities() {
    let r = report("ex8-1", 0.0);
    let va = r.points["wheel.A"].velocity;
    checks("8.1")
        .check("omega (wheel)", r.bodies["wheel"].omega)
        .check("vA_x", va[0])
        .check("vA_y", va[1])
        .check("|vA|", r.points["wheel.A"].speed)
        .check("angle of vA above +x", deg(va[1].atan2(va[0])))
        .check("|vC| (material point at contact)", r.points["wheel.C"].speed)
        .all();
}

// Lecture Ex. 8.1 and "rolling without sliding": the material contact point C is the
// instantaneous centre, has no velocity and no tangential acceleration (a_C = ω² r ↑).
#[test]
fn ex8_1_contact_point_is_the_centre() {
    let r = report("ex8-1", 0.0);
    let c = &r.points["wheel.C"];
    assert_close("v_C", c.velocity, [0.0, 0.0], TIGHT);
    assert_small("tangential a_C", c.acceleration[0], TIGHT);
    assert!(c.acceleration[1] > 0.0, "a_C points up, into the wheel: {:?}", c.acceleration);
    assert_close("IC of the wheel at C", r.bodies["wheel"].ic.unwrap_or([f64::NAN; 2]), c.position, TIGHT);
    // v_O = ω k × r_O/C: the centre moves as if the wheel turned about C.
    let w = r.bodies["wheel"].omega;
    let oc = sub(r.points["wheel.O"].position, c.position);
    assert_close("v_O = ω k×r_O/C", r.points["wheel.O"].velocity, [-w * oc[1], w * oc[0]], TIGHT);
}

// Lecture Ex. 8.2: ωB0 = 500 rpm = 52.36 rad/s, αB = −0.873 rad/s²; rA ωA = rB ωB at
// t = 9.75 s, where ωA = 29.25 and ωB = 43.85 rad/s. Both ω's are lecture roundings.
#[test]
fn ex8_2_disks_meet_without_slipping() {
    let r0 = report("ex8-2", 0.0);
    let r = event_report("ex8-2", "contact");
    checks("8.2")
        .check("omega_B0", r0.bodies["B"].omega.abs())
        .check("alpha_B (magnitude of deceleration)", r0.bodies["B"].alpha.abs())
        .check("t at contact", r.t)
        // Slip: the lecture multiplies 3 rad/s² by the ROUNDED t = 9.75 s; 3t = 29.2368.
        .slip("|omega_A| at contact", r.bodies["A"].omega.abs(), "ωA = 3 × 9.75 from the rounded time; exact 29.2368")
        // Slip: exact 43.8552 rounds to 43.86; the lecture prints 43.85 (rounded intermediates).
        .slip("|omega_B| at contact", r.bodies["B"].omega.abs(), "ωB printed 43.85, exact 43.8552 rounds to 43.86")
        .all();
}

// Lecture Ex. 8.2 condition (1): at contact the rim speeds are equal, rA ωA = rB ωB, with
// the disks turning in opposite senses; B alone would be at rest at t = 60 s. Solved at
// the exact contact time from examples.json, independently of the event search.
#[test]
fn ex8_2_rim_speeds_at_the_exact_contact_time() {
    let t = asked("8.2", "t at contact").value;
    let r = report("ex8-2", t);
    let (va, vb) = (r.points["A.P"].speed, r.points["B.P"].speed);
    assert!((va - vb).abs() <= EXACT * va, "rim speeds at t = {t}: A {va}, B {vb}");
    assert!(r.bodies["A"].omega > 0.0 && r.bodies["B"].omega < 0.0, "external contact: opposite senses");
    // Uniform run-down: ωB0 + 60 s · αB = 0 (read at t = 0; marching 3000 rad to t = 60 s
    // would only cost time).
    let b0 = &report("ex8-2", 0.0).bodies["B"];
    assert_small("ωB0 + 60 s · αB", b0.omega + 60.0 * b0.alpha, 1e-12);
}

// Lecture Ex. 8.3: vB = 30 cm/s ↑, ωBD = 1.5 and ωDE = 3.75 rad/s (both clockwise),
// vD = 37.5 cm/s.
#[test]
fn ex8_3_linkage_angular_velocities() {
    let r = report("ex8-3", 0.0);
    checks("8.3")
        .check("omega_BD", r.bodies["BD"].omega)
        .check("omega_DE", r.bodies["DE"].omega)
        .check("|vB|", cm(r.points["AB.B"].speed))
        .check("|vD|", cm(r.points["BD.D"].speed))
        .all();
}

// Lecture Ex. 8.3: vB = 30 ↑ and vD/B ← (BD vertical); the pins move as one point, and vD
// is perpendicular to DE (D turns about the fixed pivot E).
#[test]
fn ex8_3_velocity_directions() {
    let r = report("ex8-3", 0.0);
    let vb = r.points["AB.B"].velocity;
    assert_small("v_B horizontal component", vb[0], TIGHT);
    assert!(vb[1] > 0.0, "v_B upward: {vb:?}");
    assert_close("pin B", vb, r.points["BD.B"].velocity, TIGHT);
    assert_close("pin D", r.points["BD.D"].velocity, r.points["DE.D"].velocity, TIGHT);
    let vdb = sub(r.points["BD.D"].velocity, vb);
    assert_small("v_D/B vertical component", vdb[1], TIGHT);
    assert!(vdb[0] < 0.0, "v_D/B points left: {vdb:?}");
    let de = sub(r.points["DE.E"].position, r.points["DE.D"].position);
    assert_small("v_D · DE", dot(r.points["DE.D"].velocity, de), TIGHT);
}

// Lecture Ex. 8.4: C is the IC (vA →, vB ↓); vD = 2/cos 30° = 2.309 m/s at α = 30° to
// the vertical, ωAD = 13.33 rad/s (clockwise), vA = ωAD·CA = 2.31 m/s →.
#[test]
fn ex8_4_rod_driven_by_plunger() {
    let r = report("ex8-4", 0.0);
    let rod = &r.bodies["ABD"];
    let vd = r.points["ABD.D"].velocity;
    let c = rod.ic.unwrap_or([f64::NAN; 2]);
    checks("8.4")
        .check("omega_AD", rod.omega)
        .check("vA_x", r.points["ABD.A"].velocity[0])
        .check("|vD|", r.points["ABD.D"].speed)
        .check("angle alpha (vD to vertical)", deg(vd[0].abs().atan2(vd[1].abs())))
        .check("vB_y", r.points["ABD.B"].velocity[1])
        .check("IC distance CA", norm(sub(r.points["ABD.A"].position, c)))
        .all();
}

// Lecture Ex. 8.4: A moves only along its horizontal guide and B only along its vertical
// one, the plunger imposes vD_y = −2 m/s, and the IC (from the guides' normals) agrees
// with the velocity centre; vD ⟂ CD.
#[test]
fn ex8_4_guides_plunger_and_ic() {
    let r = report("ex8-4", 0.0);
    assert_small("vA_y (horizontal guide)", r.points["ABD.A"].velocity[1], TIGHT);
    assert_small("vB_x (vertical guide)", r.points["ABD.B"].velocity[0], TIGHT);
    assert_small("vD_y + 2 m/s (plunger)", r.points["ABD.D"].velocity[1] + 2.0, TIGHT);
    assert_small("IC cross-check ground–ABD", ic_check(&r, "ground", "ABD"), TIGHT);
    assert_ic_checks(&r, TIGHT);
    let c = r.bodies["ABD"].ic.unwrap_or([f64::NAN; 2]);
    assert_small("v_D · CD", dot(r.points["ABD.D"].velocity, sub(r.points["ABD.D"].position, c)), TIGHT);
}

// Lecture Ex. 8.5: BC = 20 cm, DC = 25 cm; ωBD = 30/20 = 1.5, ωDE = 37.5/10 = 3.75 rad/s;
// aB = 90 cm/s² ←; αBD = −16.03, αDE = −6.328 rad/s² (lecture's clockwise-positive α's,
// i.e. counter-clockwise).
#[test]
fn ex8_5_ic_and_angular_accelerations() {
    let r = report("ex8-5", 0.0);
    let c = r.bodies["BD"].ic.unwrap_or([f64::NAN; 2]);
    checks("8.5")
        .check("IC of BD: distance BC", cm(norm(sub(r.points["BD.B"].position, c))))
        .check("IC of BD: distance DC", cm(norm(sub(r.points["BD.D"].position, c))))
        .check("omega_BD", r.bodies["BD"].omega)
        .check("omega_DE", r.bodies["DE"].omega)
        .check("|vD|", cm(r.points["BD.D"].speed))
        .check("|aB|", cm(norm(r.points["AB.B"].acceleration)))
        .check("alpha_BD", r.bodies["BD"].alpha)
        .check("alpha_DE", r.bodies["DE"].alpha)
        .check("|aD|", cm(norm(r.points["BD.D"].acceleration)))
        .all();
}

// Lecture Ex. 8.5: the IC of BD lies on line AB (Kennedy: on AB through A and B, and on DE
// through E and D) and agrees with the velocity centre; αAB = 0; aB points toward A; the
// pins carry one acceleration.
#[test]
fn ex8_5_ic_cross_checks_and_accelerations() {
    let r = report("ex8-5", 0.0);
    assert_small("IC cross-check ground–BD", ic_check(&r, "ground", "BD"), TIGHT);
    assert_ic_checks(&r, TIGHT);
    let c = r.bodies["BD"].ic.unwrap_or([f64::NAN; 2]);
    assert_small("IC of BD on line AB (y)", c[1] - r.points["AB.A"].position[1], TIGHT);
    assert_small("α_AB (constant crank speed)", r.bodies["AB"].alpha, TIGHT);
    let ab = r.points["AB.B"].acceleration;
    assert_small("a_B vertical component", ab[1], TIGHT);
    assert!(ab[0] < 0.0, "a_B toward A: {ab:?}");
    assert_close("pin D acceleration", r.points["BD.D"].acceleration, r.points["DE.D"].acceleration, TIGHT);
}

// Lecture Ex. 8.6: ω = vB/BC = 0.6/0.08 = 7.5, α = 30 rad/s² (both clockwise);
// aC = 4.5 m/s² →; aD = 2.4 ↓ + 0.2α ↓ + 0.2ω² ← = 14.04 m/s² at 36.70° below the
// horizontal, pointing left. The angle is a lecture slip: atan(8.4/11.25) = 36.7475°.
#[test]
fn ex8_6_double_pulley_rim_acceleration() {
    let r = report("ex8-6", 0.0);
    let p = &r.bodies["pulley"];
    let ad = r.points["pulley.D"].acceleration;
    checks("8.6")
        .check("omega", p.omega)
        .check("alpha", p.alpha)
        .check("aC_x (hub point at cord)", r.points["pulley.C"].acceleration[0])
        .check("aD_x", ad[0])
        .check("aD_y", ad[1])
        .check("|aD|", norm(ad))
        // Slip: the lecture prints 36.70°; atan(8.4/11.25) = 36.7475°, i.e. 36.75°.
        .slip("angle of aD below the horizontal (pointing left)", deg((-ad[1]).atan2(-ad[0])), "lecture prints 36.70°, atan(8.4/11.25) = 36.7475°")
        .all();
}

// Lecture Ex. 8.6: the cord is inextensible and does not slip, so C is the IC, vC = 0 and
// (aC)_y = 0: the contact point's acceleration is purely horizontal; B moves on its
// vertical line with the driven vB = 0.6 ↓, aB = 2.4 ↓.
#[test]
fn ex8_6_cord_point_accelerates_horizontally() {
    let r = report("ex8-6", 0.0);
    let c = &r.points["pulley.C"];
    assert_close("v_C", c.velocity, [0.0, 0.0], TIGHT);
    assert_small("(a_C)_y", c.acceleration[1], TIGHT);
    assert!(c.acceleration[0] > 0.0, "a_C points right, toward B: {:?}", c.acceleration);
    assert_close("IC of the pulley at C", r.bodies["pulley"].ic.unwrap_or([f64::NAN; 2]), c.position, TIGHT);
    let b = &r.points["pulley.B"];
    assert_close("v_B", b.velocity, [0.0, -0.6], TIGHT);
    assert_close("a_B", b.acceleration, [0.0, -2.4], TIGHT);
}

// Chapter 8 as a whole: examples.json has exactly the six examples tested above, and each
// scene is fully driven (no free coordinate, nothing redundant or overdriven), so every
// reported velocity and acceleration is determined by the kinematics alone.
#[test]
fn ch8_scenes_are_fully_driven() {
    let ids: Vec<&str> = examples().iter().map(|e| e.id.as_str()).filter(|id| id.starts_with("8.")).collect();
    assert_eq!(ids, ["8.1", "8.2", "8.3", "8.4", "8.5", "8.6"]);
    for id in ids {
        let scene_id = format!("ex{}", id.replace('.', "-"));
        let s = scene(&scene_id);
        let st = &s.structure;
        assert_eq!((st.dof, st.redundant, st.overdriven), (0, 0, 0), "{scene_id}: {st:?}");
        let r = s.analyze(0.0).unwrap_or_else(|e| panic!("{scene_id}: {e}"));
        assert!(r.warnings.is_empty(), "{scene_id}: {:?}", r.warnings);
    }
}
