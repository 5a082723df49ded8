//! Equilibria, stability and small oscillations (`rbkin_core::statics`) against closed
//! forms worked out here by hand, and the report's new mass properties (I about every
//! named point, centre of percussion of a pinned body). Scenes are written inline.

use rbkin_core::statics::{self, ModeKind, Stability, StaticsError};
use serde_json::{json, Value};
use std::f64::consts::{PI, SQRT_2};

const G: f64 = 9.81;

fn scene(v: &Value) -> rbkin_core::Scene {
    rbkin_core::load(&v.to_string()).unwrap_or_else(|e| panic!("the scene loads: {e}\n{v}"))
}

fn close(what: &str, got: f64, want: f64, rel: f64) {
    assert!(
        (got - want).abs() <= rel * want.abs().max(1e-12),
        "{what}: got {got}, want {want} (relative error {:.3e})",
        (got - want).abs() / want.abs().max(1e-300)
    );
}

/// A uniform bar of mass `m`, length `l`, pinned at its end O to the ground, drawn lying
/// along +x.
fn bar(m: f64, l: f64) -> Value {
    json!({
        "format": "rbkin-scene", "version": 1, "title": "compound pendulum", "gravity": [0, -G],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "position": [l / 2.0, 0],
                     "points": { "O": [0, 0], "G": [l / 2.0, 0], "E": [l, 0] },
                     "mass_properties": { "type": "rod", "mass": m, "length": l } }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }]
    })
}

/// Bisection for a root of `f` in [a, b] (f(a) and f(b) of opposite signs).
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    assert!(fa * f(b) < 0.0, "no sign change on [{a}, {b}]");
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if (f(c) > 0.0) == (fa > 0.0) {
            a = c;
        } else {
            b = c;
        }
    }
    0.5 * (a + b)
}

// ------------------------------------------------------------------ compound pendulum

/// A bar pinned at one end has two equilibria, G straight below O (stable) and straight
/// above (unstable); the pin carries the weight m g in both.
#[test]
fn a_pinned_bar_hangs_stable_and_balances_inverted() {
    let (m, l) = (2.0, 1.2);
    let e = statics::equilibria(&scene(&bar(m, l)).model).expect("equilibria");
    assert_eq!(e.dof, 1);
    assert_eq!(e.equilibria.len(), 2, "{:#?}", e.equilibria.iter().map(|x| &x.q).collect::<Vec<_>>());
    let (down, up) = (&e.equilibria[0], &e.equilibria[1]);
    // Drawn level, the two are equally far from the drawn pose: the stable one comes first.
    assert_eq!(down.stability, Stability::Stable);
    assert_eq!(up.stability, Stability::Unstable);
    assert_eq!((up.unstable_directions, down.unstable_directions), (1, 0));
    let b = &down.bodies["bar"];
    close("hanging angle", b.angle, -PI / 2.0, 1e-9);
    assert!(b.position[0].abs() < 1e-9, "G below O: {:?}", b.position);
    close("hanging G y", b.position[1], -l / 2.0, 1e-9);
    close("inverted angle", up.bodies["bar"].angle, PI / 2.0, 1e-9);
    close("inverted G y", up.bodies["bar"].position[1], l / 2.0, 1e-9);
    for eq in [down, up] {
        let r = &eq.reactions[0];
        assert_eq!(r.joint, "O");
        assert_eq!(r.bodies[0], "bar");
        assert!(r.force[0].abs() < 1e-8, "no horizontal reaction: {:?}", r.force);
        close("pin force carries the weight", r.force[1], m * G, 1e-9);
        assert!(eq.residual.force < 1e-9 && eq.residual.constraint < 1e-9, "{:?}", eq.residual);
        assert!(eq.residual.acceleration.expect("kinetics at rest") < 1e-8, "the kinetics at rest agrees: {:?}", eq.residual);
    }
    // V = m g y_G.
    close("potential hanging", down.potential.expect("conservative"), -m * G * l / 2.0, 1e-9);
    close("potential inverted", up.potential.expect("conservative"), m * G * l / 2.0, 1e-9);
}

/// About the hanging pose: I_O θ̈ = −m g d θ with I_O = m L²/3, d = L/2, so
/// ω = √(3g/(2L)) and the simple pendulum of the same period is 2L/3 long.
#[test]
fn a_compound_pendulum_swings_at_root_3g_over_2l() {
    let (m, l) = (3.0, 0.8);
    let md = statics::modes(&scene(&bar(m, l)).model, None).expect("modes");
    assert_eq!(md.at, 0);
    assert_eq!(md.modes.len(), 1);
    let w = (3.0 * G / (2.0 * l)).sqrt();
    let mode = &md.modes[0];
    assert_eq!(mode.kind, ModeKind::Oscillation);
    close("omega", mode.omega.expect("oscillates"), w, 1e-10);
    close("frequency", mode.frequency.expect("Hz"), w / (2.0 * PI), 1e-10);
    close("period", mode.period.expect("s"), 2.0 * PI / w, 1e-10);
    close("equivalent length", mode.equivalent_length.expect("gravity"), 2.0 * l / 3.0, 1e-10);
    // The shape turns the bar by 1 rad; G (the frame origin, L/2 below O) moves along x by
    // L/2 per radian the other way round: a turn +dφ about O moves G by dφ k × (0, −L/2).
    let s = &mode.shape["bar"];
    close("shape dphi", s.dphi, 1.0, 1e-12);
    close("shape dx", s.dx, l / 2.0, 1e-10);
    assert!(s.dy.abs() < 1e-8, "{s:?}");
    // Mass-normalised: I_O dφ² = 1 kg·m².
    let mn = &md.modes[0].mass_normalised["bar"];
    close("mass-normalised dphi", mn.dphi, 1.0 / (m * l * l / 3.0).sqrt(), 1e-10);
    assert!(md.reduced.damping.is_none());
}

/// About the inverted pose the same equation has the opposite sign: the disturbance grows
/// as e^(s t) with s = √(3g/(2L)).
#[test]
fn the_inverted_pendulum_grows_at_the_same_rate() {
    let (m, l) = (2.0, 1.2);
    let md = statics::modes(&scene(&bar(m, l)).model, Some(1)).expect("modes at the inverted pose");
    assert_eq!(md.equilibrium.stability, Stability::Unstable);
    let mode = &md.modes[0];
    assert_eq!(mode.kind, ModeKind::Unstable);
    assert!(mode.omega.is_none() && mode.period.is_none());
    close("growth rate", mode.growth_rate.expect("grows"), (3.0 * G / (2.0 * l)).sqrt(), 1e-10);
    close("omega squared", mode.omega_squared, -3.0 * G / (2.0 * l), 1e-10);
    assert!(md.notes.iter().any(|n| n.contains("unstable")), "{:?}", md.notes);
}

/// The report's mass properties: I_O = I_E = m L²/3 at the ends, m L²/12 at G, and the
/// centre of percussion q = I_O / (m d) = 2L/3 from the pin, on the bar.
#[test]
fn the_report_gives_inertia_about_each_point_and_the_centre_of_percussion() {
    let (m, l) = (2.0, 1.2);
    let r = scene(&bar(m, l)).analyze(0.0).expect("report");
    let k = r.kinetics.expect("kinetics");
    let b = &k.bodies["bar"];
    close("I_O", b.inertia_about["O"], m * l * l / 3.0, 1e-12);
    close("I_E", b.inertia_about["E"], m * l * l / 3.0, 1e-12);
    close("I_G", b.inertia_about["G"], m * l * l / 12.0, 1e-12);
    assert_eq!(b.pivots.len(), 1);
    let p = &b.pivots[0];
    assert_eq!(p.joint, "O");
    close("d", p.distance, l / 2.0, 1e-12);
    close("I about the pivot", p.inertia, m * l * l / 3.0, 1e-12);
    close("percussion distance", p.percussion_distance.expect("d > 0"), 2.0 * l / 3.0, 1e-12);
    let c = p.percussion_point.expect("a point");
    close("percussion point x", c[0], 2.0 * l / 3.0, 1e-12);
    assert!(c[1].abs() < 1e-12);
}

/// A disk pinned at its own centre: d = 0, no centre of percussion; a free body has no
/// pivot entry; a massless body has no moments.
#[test]
fn percussion_needs_an_offset_pivot() {
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "points": { "C": [0, 0] } },
        "bodies": [
            { "name": "disk", "position": [0, 0], "points": { "C": [0, 0], "R": [0.1, 0] },
              "mass_properties": { "type": "disk", "mass": 4, "radius": 0.1 } },
            { "name": "link", "points": { "A": [0.1, 0], "B": [0.3, 0] } },
            { "name": "ball", "position": [0.3, 0], "points": { "B": [0.3, 0] }, "mass": 1, "inertia": 0.001 }
        ],
        "joints": [ { "type": "pin", "name": "C", "a": "disk.C", "b": "ground.C" },
                    { "type": "pin", "name": "A", "a": "disk.R", "b": "link.A" },
                    { "type": "pin", "name": "B", "a": "link.B", "b": "ball.B" } ]
    });
    let r = scene(&v).analyze(0.0).expect("report");
    let k = r.kinetics.expect("kinetics");
    let d = &k.bodies["disk"];
    close("I about the rim point", d.inertia_about["R"], 4.0 * 0.01 / 2.0 + 4.0 * 0.01, 1e-12);
    assert_eq!(d.pivots.len(), 1);
    assert_eq!(d.pivots[0].distance, 0.0);
    assert!(d.pivots[0].percussion_distance.is_none() && d.pivots[0].percussion_point.is_none());
    assert!(k.bodies["link"].inertia_about.is_empty() && k.bodies["link"].pivots.is_empty());
    assert!(k.bodies["ball"].pivots.is_empty());
}

// ------------------------------------------------------------------ springs

/// A bar drawn level, pinned at O, held by a torsion spring k that is free as drawn:
/// V(φ) = m g (L/2) sin φ + ½ k φ², so the equilibrium solves m g (L/2) cos φ + k φ = 0
/// (solved here by bisection), the stiffness there is k − m g (L/2) sin φ and
/// ω² = that / (m L²/3).
#[test]
fn a_bar_on_a_torsion_spring_droops_to_the_transcendental_angle() {
    let (m, l) = (2.0, 1.0);
    let k = m * G * l; // stiff enough for one equilibrium
    let mut v = bar(m, l);
    v["loads"] = json!([{ "type": "torsion_spring", "name": "spring", "a": "bar", "stiffness": k }]);
    let sc = scene(&v);
    let a = m * G * l / 2.0;
    let phi = bisect(|p| a * p.cos() + k * p, -PI / 2.0, 0.0);
    let e = statics::equilibria(&sc.model).expect("equilibria");
    assert_eq!(e.equilibria.len(), 1, "one root: {:?}", e.equilibria.iter().map(|x| x.q[2]).collect::<Vec<_>>());
    let eq = &e.equilibria[0];
    assert_eq!(eq.stability, Stability::Stable);
    close("droop angle", eq.bodies["bar"].angle, phi, 1e-9);
    // The pin reaction is the weight; the spring holds the moment.
    close("pin force", eq.reactions[0].force[1], m * G, 1e-9);
    let md = statics::modes(&sc.model, None).expect("modes");
    let w2 = (k - a * phi.sin()) / (m * l * l / 3.0);
    close("omega", md.modes[0].omega.expect("oscillates"), w2.sqrt(), 1e-10);
}

/// A pendulum bob (a point mass m at the end P of a massless rod of length l, hanging
/// from O) held by a spring k from the wall point W = (−l, −l), at its free length l when
/// the rod hangs straight, and pushed right by a constant force F at P. With θ the rod's
/// angle from the vertical (counter-clockwise), P = (l sin θ, −l cos θ), s(θ) = |P − W| and
///
///   V(θ) = −m g l cos θ + ½ k (s − l)² − F l sin θ,
///
/// the equilibrium solves V′(θ) = m g l sin θ + k (s − l) s′ − F l cos θ = 0 (bisection on
/// (0, π/2)) and ω² = V″(θ) / (m l²) (V″ by a central difference of the closed-form V′).
#[test]
fn a_pendulum_with_a_spring_and_a_side_force_settles_where_the_moments_balance() {
    let (m, l, k, f) = (1.5, 0.6, 40.0, 6.0);
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "points": { "O": [0, 0], "W": [-l, -l] } },
        "bodies": [{ "name": "rod", "position": [0, -l], "points": { "O": [0, 0], "P": [0, -l] }, "mass": m }],
        "joints": [{ "type": "pin", "name": "O", "a": "rod.O", "b": "ground.O" }],
        "loads": [
            { "type": "spring", "name": "spring", "a": "rod.P", "b": "ground.W", "stiffness": k },
            { "type": "force", "name": "push", "at": "rod.P", "vector": [f, 0] }
        ]
    });
    let sc = scene(&v);
    // Bob at P(θ) = (l sin θ, −l cos θ); spring length s(θ) = |P − W|.
    let s = |t: f64| ((l * t.sin() + l).powi(2) + (-l * t.cos() + l).powi(2)).sqrt();
    let ds = |t: f64| ((l * t.sin() + l) * l * t.cos() + (-l * t.cos() + l) * l * t.sin()) / s(t);
    let dv = |t: f64| m * G * l * t.sin() + k * (s(t) - l) * ds(t) - f * l * t.cos();
    let theta = bisect(dv, 0.0, PI / 2.0);
    let e = statics::equilibria(&sc.model).expect("equilibria");
    let eq = e.equilibria.iter().find(|x| x.stability == Stability::Stable).expect("a stable pose");
    close("rod angle", eq.bodies["rod"].angle, theta, 1e-10);
    // Stiffness d²V/dθ² by a difference of the closed-form dV/dθ; I_O = m l².
    let h = 1e-5;
    let kk = (dv(theta + h) - dv(theta - h)) / (2.0 * h);
    let md = statics::modes(&sc.model, Some(eq.index)).expect("modes");
    close("omega", md.modes[0].omega.expect("oscillates"), (kk / (m * l * l)).sqrt(), 1e-8);
}

/// A block of mass m on a vertical guide, hung from a spring k drawn at its free length:
/// it settles mg/k lower and bobs at ω = √(k/m); g / ω² is the static deflection again.
#[test]
fn a_mass_on_a_vertical_spring_sags_mg_over_k_and_bobs_at_root_k_over_m() {
    let (m, k) = (0.5, 80.0);
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "points": { "S": [0, 0] }, "lines": { "guide": { "through": [0, 0], "direction": [0, 1] } } },
        "bodies": [{ "name": "block", "position": [0, -0.3], "points": { "B": [0, -0.3] }, "mass": m, "inertia": 0.001 }],
        "joints": [{ "type": "slider", "name": "guide", "point": "block.B", "line": "ground.guide" }],
        "loads": [{ "type": "spring", "name": "spring", "a": "ground.S", "b": "block.B", "stiffness": k }]
    });
    let sc = scene(&v);
    let e = statics::equilibria(&sc.model).expect("equilibria");
    let eq = &e.equilibria[0];
    assert_eq!(eq.stability, Stability::Stable);
    close("sag", eq.bodies["block"].position[1], -0.3 - m * G / k, 1e-9);
    assert!(eq.bodies["block"].angle.abs() < 1e-12);
    let md = statics::modes(&sc.model, None).expect("modes");
    let mode = &md.modes[0];
    close("omega", mode.omega.expect("oscillates"), (k / m).sqrt(), 1e-10);
    close("g / omega² is the sag", mode.equivalent_length.expect("gravity"), m * G / k, 1e-10);
    // A translation: the shape is 1 m along the guide.
    let s = &mode.shape["block"];
    close("shape dy", s.dy, 1.0, 1e-12);
    assert!(s.dx.abs() < 1e-12 && s.dphi.abs() < 1e-12, "{s:?}");
}

/// A damper beside the spring: ζ = c / (2 √(k m)), the frequencies undamped.
#[test]
fn a_damper_gives_the_damping_ratio() {
    let (m, k, c): (f64, f64, f64) = (0.5, 80.0, 1.2);
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "points": { "S": [0, 0] }, "lines": { "guide": { "through": [0, 0], "direction": [0, 1] } } },
        "bodies": [{ "name": "block", "position": [0, -0.3], "points": { "B": [0, -0.3] }, "mass": m, "inertia": 0.001 }],
        "joints": [{ "type": "slider", "name": "guide", "point": "block.B", "line": "ground.guide" }],
        "loads": [{ "type": "spring", "name": "spring", "a": "ground.S", "b": "block.B", "stiffness": k },
                  { "type": "damper", "name": "damper", "a": "ground.S", "b": "block.B", "coefficient": c }]
    });
    let md = statics::modes(&scene(&v).model, None).expect("modes");
    close("omega", md.modes[0].omega.expect("oscillates"), (k / m).sqrt(), 1e-10);
    close("zeta", md.modes[0].damping_ratio.expect("dampers"), c / (2.0 * (k * m).sqrt()), 1e-10);
    assert!(md.reduced.damping.is_some());
    assert!(md.notes.iter().any(|n| n.contains("damp")), "{:?}", md.notes);
}

// ------------------------------------------------------------------ two degrees of freedom

/// Two equal point masses m on massless rods of length l, hanging from O. With the rods'
/// angles from the vertical, M = m l² [[2, 1], [1, 1]], K = m g l diag(2, 1) (hanging), so
/// ω² = (g/l)(2 ∓ √2) with amplitude ratios θ₂/θ₁ = +√2 (slow) and −√2 (fast). V =
/// −m g l (2 cos θ₁ + cos θ₂): four equilibria, the hanging one stable, the one with both
/// rods up unstable in both directions, the other two in one.
#[test]
fn a_double_pendulum_has_four_equilibria_and_the_textbook_frequencies() {
    let (m, l) = (0.7, 0.5);
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [
            { "name": "upper", "position": [0, -l], "points": { "O": [0, 0], "A": [0, -l] }, "mass": m },
            { "name": "lower", "position": [0, -2.0 * l], "points": { "A": [0, -l], "B": [0, -2.0 * l] }, "mass": m }
        ],
        "joints": [ { "type": "pin", "name": "O", "a": "upper.O", "b": "ground.O" },
                    { "type": "pin", "name": "A", "a": "lower.A", "b": "upper.A" } ]
    });
    let sc = scene(&v);
    let e = statics::equilibria(&sc.model).expect("equilibria");
    assert_eq!(e.dof, 2);
    assert_eq!(e.equilibria.len(), 4, "{:?}", e.equilibria.iter().map(|x| (&x.q, x.stability)).collect::<Vec<_>>());
    let mut unstable: Vec<usize> = e.equilibria.iter().map(|x| x.unstable_directions).collect();
    unstable.sort();
    assert_eq!(unstable, vec![0, 1, 1, 2]);
    let down = &e.equilibria[0];
    assert_eq!(down.stability, Stability::Stable);
    assert!(down.distance < 1e-9, "drawn hanging");
    let up = e.equilibria.iter().find(|x| x.unstable_directions == 2).expect("both up");
    close("both up: upper angle", up.bodies["upper"].angle.abs(), PI, 1e-9);
    close("both up: lower y", up.bodies["lower"].position[1], 2.0 * l, 1e-9);
    let md = statics::modes(&sc.model, None).expect("modes");
    let (slow, fast) = (&md.modes[0], &md.modes[1]);
    close("slow omega²", slow.omega_squared, G / l * (2.0 - SQRT_2), 1e-10);
    close("fast omega²", fast.omega_squared, G / l * (2.0 + SQRT_2), 1e-10);
    close("slow ratio", slow.shape["lower"].dphi / slow.shape["upper"].dphi, SQRT_2, 1e-7);
    close("fast ratio", fast.shape["lower"].dphi / fast.shape["upper"].dphi, -SQRT_2, 1e-7);
    // The shape's largest rotation is +1.
    close("slow lower dphi", slow.shape["lower"].dphi, 1.0, 1e-12);
    // Modes are M-orthogonal (mass-normalised: δqᵀ M δq = 1, cross terms 0).
    let dot = |a: &statics::Mode, b: &statics::Mode| -> f64 {
        ["upper", "lower"].iter().map(|n| m * (a.mass_normalised[*n].dx * b.mass_normalised[*n].dx + a.mass_normalised[*n].dy * b.mass_normalised[*n].dy)).sum()
    };
    close("slow normalised", dot(slow, slow), 1.0, 1e-9);
    assert!(dot(slow, fast).abs() < 1e-9);
    assert_eq!(md.reduced.mass.len(), 2);
}

// ------------------------------------------------------------------ rolling

/// A uniform disk (radius r) rolling without slip inside a fixed cylinder (radius R):
/// with θ the angle of its centre from the bottom, (3/2) m (R − r)² θ̈ = −m g (R − r) θ,
/// ω² = 2g / (3(R − r)). At the bottom the contact carries the weight, no friction.
#[test]
fn a_disk_rolling_inside_a_cylinder_rocks_at_root_2g_over_3_r_minus_r() {
    let (m, rr, r) = (1.2, 0.5, 0.1);
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "points": { "C": [0, 0] } },
        "bodies": [{ "name": "disk", "position": [0.3 * (rr - r), -0.9539392014169456 * (rr - r)],
                     "points": { "G": [0.3 * (rr - r), -0.9539392014169456 * (rr - r)] },
                     "mass_properties": { "type": "disk", "mass": m, "radius": r } }],
        "joints": [{ "type": "rolling", "name": "contact", "wheel": { "center": "disk.G", "radius": r },
                     "circle": { "center": "ground.C", "radius": rr }, "inside": true }]
    });
    let sc = scene(&v);
    let e = statics::equilibria(&sc.model).expect("equilibria");
    let bottom = &e.equilibria[0];
    assert_eq!(bottom.stability, Stability::Stable);
    assert!(bottom.bodies["disk"].position[0].abs() < 1e-9, "{:?}", bottom.bodies["disk"]);
    close("bottom y", bottom.bodies["disk"].position[1], -(rr - r), 1e-9);
    assert!(e.equilibria.iter().any(|x| x.stability == Stability::Unstable && (x.bodies["disk"].position[1] - (rr - r)).abs() < 1e-8), "the top too");
    let md = statics::modes(&sc.model, None).expect("modes");
    close("omega²", md.modes[0].omega_squared, 2.0 * G / (3.0 * (rr - r)), 1e-10);
}

/// A wheel on a level floor balances anywhere: neutral, listed once.
#[test]
fn a_wheel_on_a_level_floor_is_neutral() {
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "lines": { "floor": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [{ "name": "wheel", "position": [0, 0.2], "points": { "C": [0, 0.2] },
                     "mass_properties": { "type": "disk", "mass": 2, "radius": 0.2 } }],
        "joints": [{ "type": "rolling", "name": "floor", "wheel": { "center": "wheel.C", "radius": 0.2 }, "line": "ground.floor" }]
    });
    let sc = scene(&v);
    let e = statics::equilibria(&sc.model).expect("equilibria");
    assert_eq!(e.equilibria.len(), 1, "{:?}", e.equilibria.iter().map(|x| &x.q).collect::<Vec<_>>());
    assert_eq!(e.equilibria[0].stability, Stability::Neutral);
    assert!(e.equilibria[0].distance < 1e-12);
    assert!(e.notes.iter().any(|n| n.contains("family")), "{:?}", e.notes);
    let md = statics::modes(&sc.model, None).expect("modes");
    assert_eq!(md.modes[0].kind, ModeKind::Neutral);
    assert!(md.modes[0].omega.is_none() && md.modes[0].growth_rate.is_none());
}

// ------------------------------------------------------------------ drivers

/// An arm held level by an angle driver (its rate law is held at its t = 0 value) with a
/// second bar hanging from its tip: the second bar hangs straight down, and the driver
/// holds m₁ g L₁/2 + m₂ g L₁ counter-clockwise.
#[test]
fn a_driver_is_held_and_reports_the_holding_torque() {
    let (m1, l1, m2, l2) = (1.0, 0.6, 0.5, 0.4);
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [
            { "name": "arm", "position": [l1 / 2.0, 0], "points": { "O": [0, 0], "A": [l1, 0] },
              "mass_properties": { "type": "rod", "mass": m1, "length": l1 } },
            { "name": "hanger", "position": [l1 + l2 / 2.0, 0], "points": { "A": [l1, 0], "B": [l1 + l2, 0] },
              "mass_properties": { "type": "rod", "mass": m2, "length": l2 } }
        ],
        "joints": [ { "type": "pin", "name": "O", "a": "arm.O", "b": "ground.O" },
                    { "type": "pin", "name": "A", "a": "hanger.A", "b": "arm.A" } ],
        "drivers": [ { "name": "motor", "target": { "type": "angle", "body": "arm" }, "law": { "type": "rate", "rate": 2 } } ]
    });
    let sc = scene(&v);
    let e = statics::equilibria(&sc.model).expect("equilibria");
    assert_eq!(e.dof, 1);
    let eq = &e.equilibria[0];
    assert_eq!(eq.stability, Stability::Stable);
    close("hanger straight down", eq.bodies["hanger"].angle, -PI / 2.0, 1e-9);
    assert!(eq.bodies["arm"].angle.abs() < 1e-12);
    close("holding torque", eq.drivers[0].effort, m1 * G * l1 / 2.0 + m2 * G * l1, 1e-9);
    assert!(e.notes.iter().any(|n| n.contains("t = 0")));
    // The hanger alone swings about A: ω² = 3g/(2 L₂).
    let md = statics::modes(&sc.model, None).expect("modes");
    close("hanger omega²", md.modes[0].omega_squared, 3.0 * G / (2.0 * l2), 1e-10);
}

// ------------------------------------------------------------------ errors

#[test]
fn a_scene_without_masses_is_bad_input() {
    let mut v = bar(1.0, 1.0);
    v["bodies"][0].as_object_mut().expect("body").remove("mass_properties");
    let err = statics::equilibria(&scene(&v).model).expect_err("no masses");
    assert!(matches!(&err, StaticsError::BadInput(m) if m.contains("mass")), "{err}");
}

#[test]
fn a_fully_driven_scene_is_bad_input() {
    let mut v = bar(1.0, 1.0);
    v["drivers"] = json!([{ "target": { "type": "angle", "body": "bar" }, "law": { "type": "rate", "rate": 1 } }]);
    let err = statics::modes(&scene(&v).model, None).expect_err("dof 0");
    assert!(matches!(&err, StaticsError::BadInput(m) if m.contains("dof 0")), "{err}");
}

#[test]
fn an_index_beyond_the_list_is_bad_input() {
    let err = statics::modes(&scene(&bar(1.0, 1.0)).model, Some(2)).expect_err("two equilibria only");
    assert!(matches!(&err, StaticsError::BadInput(m) if m.contains("no equilibrium 2")), "{err}");
}

/// A couple larger than the most gravity can resist (m g L/2) turns the bar for ever: no
/// start converges, and the error says how close the best came.
#[test]
fn a_couple_beyond_the_weight_has_no_equilibrium() {
    let (m, l) = (1.0, 1.0);
    let mut v = bar(m, l);
    v["loads"] = json!([{ "type": "couple", "name": "M", "body": "bar", "moment": 1.5 * m * G * l / 2.0 }]);
    let err = statics::equilibria(&scene(&v).model).expect_err("no equilibrium");
    match &err {
        StaticsError::NoConvergence { starts, residual, q, .. } => {
            assert!(*starts > 1);
            // The least unbalanced moment is 1.5 m g L/2 − m g L/2 (bar level).
            let least = 0.5 * m * G * l / 2.0;
            assert!(*residual >= 0.999 * least && *residual < 1.5 * least, "{residual} vs {least}");
            assert!(q.iter().all(|x| x.is_finite()));
        }
        other => panic!("expected no convergence, got {other}"),
    }
    assert!(err.to_string().contains("none of the"), "{err}");
}

/// A block on a frictionless incline slides for ever.
#[test]
fn a_block_on_a_frictionless_incline_has_no_equilibrium() {
    let v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -G],
        "ground": { "lines": { "slope": { "through": [0, 0], "direction": [2, -1] } } },
        "bodies": [{ "name": "block", "position": [0, 0], "points": { "P": [0, 0] }, "mass": 1, "inertia": 0.01 }],
        "joints": [{ "type": "slider", "name": "slope", "point": "block.P", "line": "ground.slope" }]
    });
    let err = statics::equilibria(&scene(&v).model).expect_err("it slides");
    assert!(matches!(err, StaticsError::NoConvergence { .. }), "{err}");
}

/// A massless flag pinned to the tip of a hanging bar turns freely and carries nothing:
/// every flag angle balances (a neutral family, listed once per bar pose), the kinetics at
/// rest is singular (no reactions, a note), and there are no modes: that free motion moves
/// no mass.
#[test]
fn a_massless_link_free_to_turn_is_neutral_and_has_no_modes() {
    let mut v = bar(2.0, 1.0);
    v["bodies"].as_array_mut().expect("bodies").push(json!({ "name": "flag", "points": { "E": [1, 0], "F": [1, 0.2] } }));
    v["joints"].as_array_mut().expect("joints").push(json!({ "type": "pin", "name": "E", "a": "flag.E", "b": "bar.E" }));
    let sc = scene(&v);
    let e = statics::equilibria(&sc.model).expect("equilibria");
    assert_eq!(e.dof, 2);
    assert_eq!(e.equilibria.len(), 2, "{:?}", e.equilibria.iter().map(|x| &x.q).collect::<Vec<_>>());
    let down = e.equilibria.iter().find(|x| x.stability == Stability::Neutral).expect("the hanging family");
    let up = e.equilibria.iter().find(|x| x.stability == Stability::Unstable).expect("the inverted family");
    assert_eq!(down.neutral_directions, 1);
    assert_eq!((up.stability, up.unstable_directions, up.neutral_directions), (Stability::Unstable, 1, 1));
    close("bar hangs", down.bodies["bar"].angle, -PI / 2.0, 1e-9);
    assert!(down.omega_squared.is_none() && down.residual.acceleration.is_none() && down.reactions.is_empty());
    assert!(e.notes.iter().any(|n| n.contains("no reactions")) && e.notes.iter().any(|n| n.contains("famil")), "{:?}", e.notes);
    let err = statics::modes(&sc.model, None).expect_err("no modes");
    assert!(matches!(&err, StaticsError::BadInput(m) if m.contains("moves no mass")), "{err}");
}
