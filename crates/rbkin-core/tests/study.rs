//! Inverse problems and parameter studies (`rbkin_core::study`) against closed forms worked
//! by hand from Newton–Euler and the slider-crank's geometry, on scenes written here.

use rbkin_core::study::{Instant, Study, StudyError};
use rbkin_fixtures::double_pulley;
use serde_json::{json, Value};
use std::f64::consts::PI;

const G: f64 = 9.81;

fn study(scene: &Value, vary: &str, at: Instant) -> Study {
    Study::new(&scene.to_string(), vary, at).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + b.abs())
}

/// Bisection on a closed form (the test's own root, independent of the study's Brent).
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    assert!(fa * f(b) < 0.0, "closed form not bracketed");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (f(m) < 0.0) == (fa < 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

// ---------------------------------------------------------------------------------------
// A bar pinned at one end, with a torsion spring at the pin.

/// Uniform bar, m = 2 kg, L = 1.2 m, pinned at its end O, drawn at β = −30° (below the
/// horizontal, to the right), at rest; a torsion spring to the ground of stiffness k and
/// free angle 0.5 rad pushes it counter-clockwise with k·0.5 at the drawn pose.
fn sprung_bar(k: f64) -> Value {
    let (m, l, beta) = (2.0, 1.2, -PI / 6.0);
    json!({
        "format": "rbkin-scene", "version": 1,
        "gravity": [0, -G],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{
            "name": "bar",
            "points": { "O": [0, 0], "E": [l * beta.cos(), l * beta.sin()] },
            "mass_properties": { "type": "rod", "mass": m, "length": l }
        }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }],
        "loads": [{ "type": "torsion_spring", "name": "spring", "a": "bar", "stiffness": k, "free_angle": 0.5 }]
    })
}

/// At release (ω = 0), about the fixed pin: I_O α = 0.5 k − m g (L/2) cos β, I_O = m L²/3.
/// The pin force on the bar is m a_G − m g⃗ with a_G = α k × r_G/O (no normal part at ω = 0),
/// so its x component is −m α (L/2) sin β.
fn sprung_bar_alpha(k: f64) -> f64 {
    let (m, l, beta) = (2.0, 1.2, -PI / 6.0);
    (0.5 * k - m * G * 0.5 * l * beta.cos()) / (m * l * l / 3.0)
}

#[test]
fn torsion_stiffness_for_a_given_angular_acceleration_at_release() {
    let s = study(&sprung_bar(10.0), "/loads/0/stiffness", Instant::Time(0.0));
    assert_eq!(s.base_value(), 10.0);
    // α = 2 rad/s² ⇔ k = 2 (α m L²/3 + m g (L/2) cos β) = 2 (1.92 + 10.194…) = 24.2290…
    let k_exact = 2.0 * (2.0 * 0.96 + 2.0 * G * 0.6 * (PI / 6.0).cos());
    assert!(close(sprung_bar_alpha(k_exact), 2.0, 1e-14));
    let sol = s.solve("bodies/bar/alpha", 2.0, [0.0, 100.0], &mut |_| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, k_exact, 1e-9), "k = {} (closed form {k_exact})", sol.value);
    assert!(close(sol.quantity, 2.0, 1e-9), "{}", sol.quantity);
    assert!(sol.evaluations <= 30, "{} evaluations", sol.evaluations);
    assert_eq!(sol.evaluations, sol.history.len());
    assert!(sol.warnings.is_empty(), "{:?}", sol.warnings);
}

#[test]
fn torsion_stiffness_for_a_given_pin_reaction_at_release() {
    // R_x = −m α (L/2) sin β = 0.6 α: R_x = 1.5 N ⇔ α = 2.5 rad/s²; k from the line above.
    let k_exact = 2.0 * (2.5 * 0.96 + 2.0 * G * 0.6 * (PI / 6.0).cos());
    let s = study(&sprung_bar(10.0), "/loads/0/stiffness", Instant::Time(0.0));
    let sol = s.solve("kinetics/reactions/O/force/x", 1.5, [0.0, 200.0], &mut |_| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, k_exact, 1e-9), "k = {} (closed form {k_exact})", sol.value);
    assert!(sol.evaluations <= 30, "{} evaluations", sol.evaluations);
}

// ---------------------------------------------------------------------------------------
// A bar released from rest at an angle (compound pendulum).

/// Uniform bar, m = 3 kg, L = 1 m, pinned at its end O at the origin, drawn horizontal;
/// angles in degrees, so `/bodies/0/points/E/angle` is the release angle β from the
/// horizontal (negative below it).
fn released_bar() -> Value {
    json!({
        "format": "rbkin-scene", "version": 1,
        "units": { "angle": "deg" },
        "gravity": [0, -G],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{
            "name": "bar",
            "points": { "O": [0, 0], "E": [1, 0] },
            "mass_properties": { "type": "rod", "mass": 3, "length": 1 }
        }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }]
    })
}

/// Released from rest along e = (cos β, sin β): I_O α = −m g (L/2) cos β with I_O = m L²/3
/// gives α = −3 g cos β / (2L); a_G = α (L/2) (−sin β, cos β); the pin force on the bar
/// R = m a_G + (0, m g), so R_x = (3/8) m g sin 2β and R_y = m g (1 − (3/4) cos² β).
fn released_bar_reaction(beta_deg: f64) -> [f64; 2] {
    let (m, b) = (3.0, beta_deg.to_radians());
    [3.0 / 8.0 * m * G * (2.0 * b).sin(), m * G * (1.0 - 0.75 * b.cos() * b.cos())]
}

#[test]
fn release_angle_for_a_given_horizontal_pin_reaction() {
    let s = study(&released_bar(), "/bodies/0/points/E/angle", Instant::Time(0.0));
    assert_eq!(s.base_value(), 0.0);
    // R_x = −(3/8) m g sin 50° at β = −25°, the only root on [−44°, −5°].
    let target = released_bar_reaction(-25.0)[0];
    let sol = s.solve("kinetics/reactions/O/force/x", target, [-44.0, -5.0], &mut |_| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, -25.0, 1e-9), "β = {}°", sol.value);
    assert!(sol.evaluations <= 30, "{} evaluations", sol.evaluations);
}

#[test]
fn release_angle_for_a_given_vertical_pin_reaction() {
    // R_y = 0.6 m g ⇔ cos² β = 0.4 / 0.75: β = −acos √(8/15) = −43.0887…°.
    let beta = -(8.0f64 / 15.0).sqrt().acos().to_degrees();
    assert!(close(released_bar_reaction(beta)[1], 0.6 * 3.0 * G, 1e-14));
    let s = study(&released_bar(), "/bodies/0/points/E/angle", Instant::Time(0.0));
    let sol = s.solve("kinetics/reactions/O/force/y", 0.6 * 3.0 * G, [-89.0, -1.0], &mut |_| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, beta, 1e-9), "β = {}° (closed form {beta}°)", sol.value);
    assert!(sol.evaluations <= 30, "{} evaluations", sol.evaluations);
}

#[test]
fn sweep_of_the_release_angle_matches_the_closed_form_in_every_row() {
    let s = study(&released_bar(), "/bodies/0/points/E/angle", Instant::Time(0.0));
    let paths = ["kinetics/reactions/O/force/x".to_string(), "kinetics/reactions/O/force/y".to_string(), "bodies/bar/alpha".to_string()];
    let sw = s.sweep(&paths, -90.0, 90.0, 12, 2, &|_, _| true).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sw.rows.len(), 13);
    assert!(!sw.interrupted);
    for (i, row) in sw.rows.iter().enumerate() {
        let beta = -90.0 + 15.0 * i as f64;
        assert!(close(row.value, beta, 1e-12), "{}", row.value);
        assert!(row.error.is_none(), "{beta}°: {:?}", row.error);
        let [rx, ry] = released_bar_reaction(beta);
        let alpha = -1.5 * G * beta.to_radians().cos();
        let q: Vec<f64> = row.quantities.iter().map(|q| q.unwrap_or(f64::NAN)).collect();
        assert!((q[0] - rx).abs() < 1e-9 && (q[1] - ry).abs() < 1e-9 && (q[2] - alpha).abs() < 1e-9, "{beta}°: {q:?} vs {rx}, {ry}, {alpha}");
    }
}

// ---------------------------------------------------------------------------------------
// A double pulley with two hanging blocks (simulated).

/// Moments about the axle, the blocks' inertia carried by the cords (a = α r):
/// (I + m r_A² + m r_B²) α = m g (r_B − r_A), clockwise, constant; ω(t) = −α t from rest.
fn double_pulley_omega(mass: f64, t: f64) -> f64 {
    let (m, ra, rb) = (2.4, 0.12, 0.18);
    let i = mass * 0.135 * 0.135;
    -m * G * (rb - ra) / (i + m * (ra * ra + rb * rb)) * t
}

#[test]
fn sweep_of_a_simulated_quantity_matches_the_closed_form_in_every_row() {
    let s = study(&double_pulley(), "/bodies/0/mass", Instant::Time(0.5));
    let sw = s.sweep(&["bodies/pulley/omega".to_string()], 3.0, 9.0, 3, 2, &|_, _| true).unwrap_or_else(|e| panic!("{e}"));
    for row in &sw.rows {
        let w = row.quantities[0].unwrap_or(f64::NAN);
        let want = double_pulley_omega(row.value, 0.5);
        assert!((w - want).abs() < 1e-8 * want.abs(), "pulley mass {}: ω {w} vs {want}", row.value);
    }
    // The pulley mass for which ω(0.5 s) = −3.5 rad/s: I = m g (r_B − r_A) t / 3.5 − m (r_A² + r_B²).
    let want = (2.4 * G * 0.06 * 0.5 / 3.5 - 2.4 * (0.0144 + 0.0324)) / (0.135 * 0.135);
    let sol = s.solve("bodies/pulley/omega", -3.5, [3.0, 9.0], &mut |_| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, want, 1e-7), "m = {} (closed form {want})", sol.value);
    assert!(sol.evaluations <= 30, "{} evaluations", sol.evaluations);
}

// ---------------------------------------------------------------------------------------
// Slider-crank (kinematics).

const ROD: f64 = 0.3;
const THETA: f64 = PI / 3.0;
const OMEGA: f64 = 4.0;

/// Crank OA (0.1 m as drawn) at θ = 60° from the bore, driven at 4 rad/s; rod AB 0.3 m;
/// piston pin B on the x axis through O. `/bodies/0/points/A/norm` is the crank length
/// (the crank's direction kept; the rod is re-attached by the loader's assembly).
fn slider_crank() -> Value {
    let r: f64 = 0.1;
    let a = [r * THETA.cos(), r * THETA.sin()];
    let b = [piston_x(r), 0.0];
    json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] }, "lines": { "bore": { "through": [0, 0], "direction": [1, 0] } } },
        "bodies": [
            { "name": "crank", "points": { "O": [0, 0], "A": a } },
            { "name": "rod", "points": { "A": a, "B": b } },
            { "name": "piston", "points": { "B": b } }
        ],
        "joints": [
            { "type": "pin", "name": "O", "a": "ground.O", "b": "crank.O" },
            { "type": "pin", "name": "A", "a": "crank.A", "b": "rod.A" },
            { "type": "pin", "name": "B", "a": "rod.B", "b": "piston.B" },
            { "type": "slider", "name": "bore", "point": "piston.B", "line": "ground.bore" }
        ],
        "drivers": [{ "name": "crank", "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": OMEGA } }],
        "events": [{ "name": "turned", "quantity": { "type": "angle", "body": "crank" }, "equals": PI / 6.0 }]
    })
}

/// x_B = r cos θ + √(l² − r² sin² θ).
fn piston_x(r: f64) -> f64 {
    r * THETA.cos() + (ROD * ROD - r * r * THETA.sin().powi(2)).sqrt()
}

/// ẋ_B = −r ω sin θ − r² ω sin θ cos θ / √(l² − r² sin² θ), the derivative of x_B at θ̇ = ω.
fn piston_v(r: f64) -> f64 {
    let s = THETA.sin();
    -r * OMEGA * s - r * r * OMEGA * s * THETA.cos() / (ROD * ROD - r * r * s * s).sqrt()
}

#[test]
fn crank_length_for_a_given_piston_speed() {
    let s = study(&slider_crank(), "/bodies/0/points/A/norm", Instant::Time(0.0));
    assert!(close(s.base_value(), 0.1, 1e-15));
    let r_exact = bisect(|r| piston_v(r) + 0.6, 0.05, 0.2);
    let sol = s.solve("points/piston.B/velocity/x", -0.6, [0.05, 0.2], &mut |_| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, r_exact, 1e-9), "r = {} (closed form {r_exact})", sol.value);
    assert!(sol.evaluations <= 30, "{} evaluations", sol.evaluations);
}

#[test]
fn a_range_reaching_where_the_rod_cannot_reach_still_finds_the_root_and_lists_the_failures() {
    // r sin θ > l past r = 0.3464 m: the upper end and the last scan points do not assemble.
    let s = study(&slider_crank(), "/bodies/0/points/A/norm", Instant::Time(0.0));
    let r_exact = bisect(|r| piston_v(r) + 0.6, 0.05, 0.2);
    let sol = s.solve("points/piston.B/velocity/x", -0.6, [0.05, 0.5], &mut |_| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, r_exact, 1e-9), "r = {} (closed form {r_exact})", sol.value);
    let failed: Vec<_> = sol.history.iter().filter(|e| e.quantity.is_none()).collect();
    assert!(!failed.is_empty() && failed.iter().all(|e| e.value > 0.34), "{failed:?}");
    assert!(failed[0].error.as_deref().is_some_and(|m| m.contains("assembled")), "{failed:?}");
    assert!(sol.warnings.iter().any(|w| w.contains("failed")), "{:?}", sol.warnings);
    assert!(sol.evaluations <= 30, "{} evaluations", sol.evaluations);
}

#[test]
fn sweep_of_the_crank_length_matches_the_closed_form_and_carries_the_rows_that_fail() {
    let s = study(&slider_crank(), "/bodies/0/points/A/norm", Instant::Time(0.0));
    let paths = ["points/piston.B/velocity/x".to_string(), "points/piston.B/position/x".to_string()];
    let sw = s.sweep(&paths, 0.05, 0.5, 9, 2, &|_, _| true).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sw.rows.len(), 10);
    for (i, row) in sw.rows.iter().enumerate() {
        let r = 0.05 + 0.05 * i as f64;
        assert!(close(row.value, r, 1e-12));
        if r * THETA.sin() < ROD {
            assert!(row.error.is_none(), "r = {r}: {:?}", row.error);
            let v = row.quantities[0].unwrap_or(f64::NAN);
            let x = row.quantities[1].unwrap_or(f64::NAN);
            assert!((v - piston_v(r)).abs() < 1e-9, "r = {r}: v {v} vs {}", piston_v(r));
            assert!((x - piston_x(r)).abs() < 1e-9, "r = {r}: x {x} vs {}", piston_x(r));
        } else {
            assert_eq!(row.quantities, vec![None, None], "r = {r}");
            let e = row.error.as_deref().unwrap_or("");
            assert!(e.contains("cannot be assembled"), "r = {r}: {e}");
        }
    }
    // The same table on one thread.
    let one = s.sweep(&paths, 0.05, 0.5, 9, 1, &|_, _| true).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(one.rows, sw.rows);
}

#[test]
fn crank_rate_for_a_given_event_time() {
    // The event: the crank has turned π/6 from the drawn pose, at t = (π/6)/ω.
    // t = 0.25 s ⇔ ω = 2π/3 rad/s.
    let s = study(&slider_crank(), "/drivers/0/law/rate", Instant::Event("turned".into()));
    let sol = s.solve("t", 0.25, [0.5, 10.0], &mut |_| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, 2.0 * PI / 3.0, 1e-9), "ω = {}", sol.value);
    // A rate too slow to turn π/6 within the 10 s duration: the event does not happen.
    let sw = s.sweep(&["t".to_string()], 0.01, 1.0, 1, 1, &|_, _| true).unwrap_or_else(|e| panic!("{e}"));
    assert!(sw.rows[0].error.as_deref().is_some_and(|e| e.contains("does not happen")), "{:?}", sw.rows[0]);
    assert!(close(sw.rows[1].quantities[0].unwrap_or(f64::NAN), PI / 6.0, 1e-9), "{:?}", sw.rows[1]);
}

// ---------------------------------------------------------------------------------------
// Errors, progress and cancellation.

#[test]
fn pointers_that_do_not_name_a_number_are_refused_with_what_is_there() {
    let text = released_bar().to_string();
    let msg = |vary: &str| match Study::new(&text, vary, Instant::Time(0.0)) {
        Err(e @ StudyError::Pointer { .. }) => {
            assert!(e.is_input());
            e.to_string()
        }
        Err(e) => panic!("{vary}: wrong error {e}"),
        Ok(_) => panic!("{vary} accepted"),
    };
    let m = msg("/bodies/0");
    assert!(m.contains("`/bodies/0` is an object"), "{m}");
    let m = msg("/bodies/0/name");
    assert!(m.contains("is a string"), "{m}");
    let m = msg("/bodies/9/mass");
    assert!(m.contains("`/bodies/9` does not exist: `/bodies` has 1 element"), "{m}");
    let m = msg("/bodies/0/mass");
    assert!(m.contains("`/bodies/0/mass` does not exist") && m.contains("`mass_properties`"), "{m}");
    let m = msg("/bodies/0/points/E");
    assert!(m.contains("pair") && m.contains("/norm"), "{m}");
    let m = msg("/gravity/2");
    assert!(m.contains("has 2 elements"), "{m}");
}

#[test]
fn a_target_outside_the_values_seen_names_the_ends_and_the_scan() {
    let s = study(&released_bar(), "/bodies/0/points/E/angle", Instant::Time(0.0));
    // |R_x| ≤ (3/8) m g = 11.04 N: 20 N is never reached.
    let e = s.solve("kinetics/reactions/O/force/x", 20.0, [-80.0, 80.0], &mut |_| true).expect_err("must fail");
    let StudyError::NotBracketed { scan, .. } = &e else { panic!("{e}") };
    assert_eq!(scan.len(), 10);
    let m = e.to_string();
    let end = released_bar_reaction(-80.0)[0];
    assert!(m.contains("does not cross 20") && m.contains("-80 →") && m.contains("80 →"), "{m}");
    assert!(m.contains(&format!("{:.4}", end)[..6]), "{m} (value at −80°: {end})");
    assert!(!e.is_input());
}

#[test]
fn bad_paths_ranges_times_and_events_are_input_errors() {
    let s = study(&released_bar(), "/bodies/0/points/E/angle", Instant::Time(0.0));
    let e = s.solve("kinetics/reactions/P/force/x", 0.0, [-10.0, 10.0], &mut |_| true).expect_err("must fail");
    assert!(matches!(e, StudyError::Path(_)) && e.is_input(), "{e}");
    assert!(e.to_string().contains("no element `P`") && e.to_string().contains("`O`"), "{e}");
    let e = s.sweep(&["bodies/bar/omega/x".to_string()], 0.0, 1.0, 4, 1, &|_, _| true).expect_err("must fail");
    assert!(matches!(e, StudyError::Path(_)), "{e}");
    let e = s.solve("bodies/bar/alpha", 0.0, [1.0, 1.0], &mut |_| true).expect_err("must fail");
    assert!(matches!(e, StudyError::Input(_)), "{e}");
    let e = s.sweep(&["bodies/bar/alpha".to_string()], 0.0, 1.0, 0, 1, &|_, _| true).expect_err("must fail");
    assert!(matches!(e, StudyError::Input(_)), "{e}");
    // The instantaneous centre of a body at rest is null at t = 0: a valid path all the same.
    s.check_paths(&["bodies/bar/ic/x".to_string()]).unwrap_or_else(|e| panic!("{e}"));
    let e = Study::new(&released_bar().to_string(), "/bodies/0/points/E/angle", Instant::Event("none".into())).expect_err("must fail");
    assert!(e.to_string().contains("unknown event `none`"), "{e}");
    let e = Study::new(&released_bar().to_string(), "/bodies/0/points/E/angle", Instant::Time(-1.0)).expect_err("must fail");
    assert!(e.is_input(), "{e}");
    let e = Study::new("{", "/bodies/0/mass", Instant::Time(0.0)).expect_err("must fail");
    assert!(matches!(e, StudyError::Scene(_)), "{e}");
}

#[test]
fn progress_is_reported_and_a_false_answer_stops_with_what_was_done() {
    let s = study(&released_bar(), "/bodies/0/points/E/angle", Instant::Time(0.0));
    let path = "kinetics/reactions/O/force/x";
    let mut seen = Vec::new();
    let e = s
        .solve(path, released_bar_reaction(-25.0)[0], [-44.0, -5.0], &mut |n| {
            seen.push(n);
            n < 3
        })
        .expect_err("must fail");
    let StudyError::Interrupted { history } = e else { panic!("{e}") };
    assert_eq!(history.len(), 3);
    assert_eq!(seen, vec![1, 2, 3]);

    let paths = [path.to_string()];
    for threads in [1, 2] {
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let sw = s
            .sweep(&paths, -90.0, 90.0, 40, threads, &|done, total| {
                assert_eq!(total, 41);
                calls.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                done < 5
            })
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(sw.interrupted);
        assert!(sw.rows.len() >= 5 && sw.rows.len() < 41, "{threads} threads: {} rows", sw.rows.len());
        for (i, row) in sw.rows.iter().enumerate() {
            assert!(close(row.value, -90.0 + 4.5 * i as f64, 1e-12), "rows are the first ones, in order");
        }
    }
}

#[test]
fn browser_requests_read_as_json() {
    let req: rbkin_core::study::SolveRequest = serde_json::from_value(json!({
        "vary": "/bodies/0/points/E/angle", "range": [-89, -1], "target": { "path": "kinetics/reactions/O/force/y", "value": 0.6 * 3.0 * G }
    }))
    .unwrap_or_else(|e| panic!("{e}"));
    let sol = req.run(&released_bar().to_string()).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(sol.value, -(8.0f64 / 15.0).sqrt().acos().to_degrees(), 1e-9));
    let req: rbkin_core::study::SweepRequest = serde_json::from_value(json!({
        "vary": "/bodies/0/points/E/angle", "from": 0, "to": -90, "steps": 2, "report": ["kinetics/reactions/O/force/y"]
    }))
    .unwrap_or_else(|e| panic!("{e}"));
    let sw = req.run(&released_bar().to_string()).unwrap_or_else(|e| panic!("{e}"));
    let y: Vec<f64> = sw.rows.iter().map(|r| r.quantities[0].unwrap_or(f64::NAN)).collect();
    let want = [0.0, -45.0, -90.0].map(|b| released_bar_reaction(b)[1]);
    assert!(y.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9), "{y:?} vs {want:?}");
    let bad: Result<rbkin_core::study::SweepRequest, _> =
        serde_json::from_value(json!({ "vary": "/x", "from": 0, "to": 1, "steps": 2, "report": [], "every": 3 }));
    assert!(bad.is_err());
}

/// Every field of the study's output types is declared in the pages' hand-written
/// `www/js/types/study.d.ts`, in the interface of the same name.
#[test]
fn typescript_declarations_name_every_field() {
    let dts = std::fs::read_to_string(format!("{}/../../www/js/types/study.d.ts", env!("CARGO_MANIFEST_DIR"))).expect("study.d.ts");
    let schema = |v: schemars::Schema| serde_json::to_value(v).expect("schema");
    let settings = || schemars::generate::SchemaSettings::default().for_serialize().into_generator();
    let solution = schema(settings().into_root_schema_for::<rbkin_core::study::Solution>());
    let sweep = schema(settings().into_root_schema_for::<rbkin_core::study::Sweep>());
    let types = [("Solution", &solution), ("Evaluation", &solution["$defs"]["Evaluation"]), ("Sweep", &sweep), ("Row", &sweep["$defs"]["Row"])];
    for (name, s) in types {
        let start = dts.find(&format!("export interface {name} {{")).unwrap_or_else(|| panic!("no interface {name}"));
        let body = &dts[start..start + dts[start..].find("\n}").expect("closing brace")];
        let props = s["properties"].as_object().unwrap_or_else(|| panic!("{name}: no properties in {s}"));
        assert!(!props.is_empty());
        for key in props.keys() {
            assert!(body.contains(&format!("  {key}:")) || body.contains(&format!("  {key}?:")), "{name}.{key} is not declared in study.d.ts");
        }
        let declared = body.lines().filter(|l| l.starts_with("  ") && !l.trim_start().starts_with("/*") && l.contains(':')).count();
        assert_eq!(declared, props.len(), "{name}: study.d.ts declares fields the type does not have");
    }
}

#[test]
fn a_simulation_asked_to_stop_keeps_the_samples_so_far() {
    let scene = rbkin_core::load(&released_bar().to_string()).unwrap_or_else(|e| panic!("{e}"));
    let mut times = Vec::new();
    let run = scene
        .simulation_with_progress(Some(10.0), Some(0.01), Default::default(), &mut |t| {
            times.push(t);
            times.len() < 5
        })
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(run.interrupted);
    // Asked before each step: samples at t = 0, 0.01, 0.02, 0.03, 0.04, then stopped.
    assert_eq!(run.samples.len(), 5);
    assert!(times.windows(2).all(|w| w[1] > w[0]) && times[0] == 0.0, "{times:?}");
    assert!((run.t - 0.04).abs() < 1e-12, "{}", run.t);
    let full = scene.simulation(Some(0.04), Some(0.01)).unwrap_or_else(|e| panic!("{e}"));
    assert!(!full.interrupted);
    assert_eq!(full.samples.len(), 5);
    assert_eq!(full.samples.last().map(|s| s.q.clone()), run.samples.last().map(|s| s.q.clone()));
}
