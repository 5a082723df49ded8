//! `rbkin exercise`, run as a user runs it: a variant for a seed, feedback on answers, and
//! the exit codes (0 success, 2 bad file or input, 3 no variant qualifies).

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rbkin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rbkin")).args(args).output().expect("rbkin runs")
}

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited, not killed")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn fourbar() -> String {
    repo().join("www/exercises/ex8-3-fourbar-velocities.json").display().to_string()
}

fn temp(name: &str, v: &Value) -> String {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rbkin-cli-exercise-tests");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(v).expect("JSON")).expect("write");
    p.display().to_string()
}

fn variant(seed: &str) -> Value {
    let o = rbkin(&["exercise", &fourbar(), "--seed", seed, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    serde_json::from_str(&stdout(&o)).expect("JSON")
}

#[test]
fn a_seed_prints_the_same_variant_every_time() {
    let (a, b) = (variant("7"), variant("7"));
    assert_eq!(a, b);
    assert_ne!(a["values"], variant("8")["values"]);
    let w = a["values"]["w"].as_f64().expect("w");
    let o = rbkin(&["exercise", &fourbar(), "--seed", "7"]);
    assert_eq!(code(&o), 0);
    let text = stdout(&o);
    assert!(text.contains(&format!("at a constant {w} rad/s")), "{text}");
    for name in ["omega_BD", "omega_DE", "v_D"] {
        assert!(text.contains(name), "{text}");
    }
    assert!(text.contains("rad/s (CW)"), "{text}");
}

#[test]
fn answers_get_feedback() {
    let v = variant("7");
    let w_bd = v["answers"][0]["value"].as_f64().expect("ω_BD");
    let v_d = v["answers"][2]["value"].as_f64().expect("v_D");
    let sense = if w_bd < 0.0 { "CW" } else { "CCW" };
    let wrong = if w_bd < 0.0 { "CCW" } else { "CW" };
    let right = format!("omega_BD={:.5} rad/s {sense}", w_bd.abs());
    let flipped = format!("omega_BD={:.5} rad/s {wrong}", w_bd.abs());
    let cm = format!("v_D={:.5} m/s", v_d * 100.0);
    let o = rbkin(&["exercise", &fourbar(), "--seed", "7", "--check", &right, "--check", &flipped, "--check", &cm, "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let f: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(f[0]["correct"], true);
    assert_eq!((f[1]["correct"].clone(), f[1]["slip"].clone()), (json!(false), json!("sense")));
    assert_eq!(f[2]["slip"], "unit_factor");
    assert!(f[1].get("expected").is_none(), "a wrong answer reveals nothing");
    // A wrong dimension is not an answer: said so, exit 2.
    let o = rbkin(&["exercise", &fourbar(), "--seed", "7", "--check", "omega_BD=2 cm"]);
    assert_eq!(code(&o), 2);
    assert!(stdout(&o).contains("omega_BD: not an answer: cm is a length; ω_BD is an angular velocity"), "{}", stdout(&o));
    // --reveal shows the value.
    let o = rbkin(&["exercise", &fourbar(), "--seed", "7", "--check", "v_D=1 m/s", "--reveal"]);
    assert_eq!(code(&o), 0);
    assert!(stdout(&o).contains(&format!("expected: {v_d}")), "{}", stdout(&o));
}

#[test]
fn bad_files_and_inputs_exit_2_with_json_paths() {
    let o = rbkin(&["exercise", &fourbar(), "--check", "omega_XY=1 rad/s"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("nothing is asked as `omega_XY`"), "{}", stderr(&o));
    let o = rbkin(&["exercise", &fourbar(), "--check", "1 rad/s"]);
    assert_eq!(code(&o), 2);
    let mut bad: Value = serde_json::from_str(&std::fs::read_to_string(fourbar()).expect("readable")).expect("JSON");
    bad["asked"][0]["path"] = json!("bodies/XY/omega");
    bad["scene_file"] = json!(repo().join("www/scenes/lecture/ex8-3.json").display().to_string());
    let o = rbkin(&["exercise", &temp("bad.json", &bad)]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("$.asked[0].path"), "{}", stderr(&o));
    let o = rbkin(&["exercise", "/nonexistent/exercise.json"]);
    assert_eq!(code(&o), 2);
}

#[test]
fn no_qualifying_variant_exits_3() {
    let mut f: Value = serde_json::from_str(&std::fs::read_to_string(fourbar()).expect("readable")).expect("JSON");
    f["scene_file"] = json!(repo().join("www/scenes/lecture/ex8-3.json").display().to_string());
    f["asked"] = json!([{ "name": "alpha_AB", "path": "bodies/AB/alpha", "unit": "rad/s^2" }]);
    let o = rbkin(&["exercise", &temp("zero.json", &f), "--seed", "3"]);
    assert_eq!(code(&o), 3, "{}", stderr(&o));
    assert!(stderr(&o).contains("no variant qualifies for seed 3") && stderr(&o).contains("zero or negligible"), "{}", stderr(&o));
}

#[test]
fn the_exercise_schema_is_printed() {
    let o = rbkin(&["schema", "--exercise"]);
    assert_eq!(code(&o), 0);
    let s: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(s["properties"]["format"]["const"], "rbkin-exercise");
}

/// The variant of `seed` of the shipped family `file`.
fn shipped(file: &str, seed: &str) -> (String, Value) {
    let path = repo().join("www/exercises").join(file).display().to_string();
    let o = rbkin(&["exercise", &path, "--seed", seed, "--json"]);
    assert_eq!(code(&o), 0, "{file}: {}", stderr(&o));
    (path, serde_json::from_str(&stdout(&o)).expect("JSON"))
}

/// The feedback on `checks` (NAME=ANSWER) for the variant of `seed`.
fn feedback(path: &str, seed: &str, checks: &[String]) -> Vec<Value> {
    let mut args = vec!["exercise", path, "--seed", seed, "--json"];
    for c in checks {
        args.extend(["--check", c.as_str()]);
    }
    let o = rbkin(&args);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    serde_json::from_str::<Value>(&stdout(&o)).expect("JSON").as_array().expect("a list").clone()
}

fn value(v: &Value, name: &str) -> f64 {
    v["answers"].as_array().expect("answers").iter().find(|a| a["name"] == name).and_then(|a| a["value"].as_f64()).expect("an answer")
}

/// For three of the families for worked examples (a kinematics one with a vector answer, a
/// kinetics one whose case can switch between rolling and sliding, and one asked at a
/// simulated event): the right answer, a sign or sense slip and a unit-factor slip are
/// each recognised, with the feedback the student would see.
#[test]
fn new_families_recognise_a_right_answer_a_sign_slip_and_a_unit_slip() {
    for seed in ["4", "11"] {
        // Ex. 8.6: a pulley rolling down a cord.
        let (p, v) = shipped("ex8-6-pulley-on-cord.json", seed);
        let w = value(&v, "omega");
        let d = v["answers"][2]["vector"].as_array().expect("a_D is a vector");
        let (dx, dy) = (d[0].as_f64().expect("x"), d[1].as_f64().expect("y"));
        let (sense, other) = if w < 0.0 { ("CW", "CCW") } else { ("CCW", "CW") };
        let f = feedback(
            &p,
            seed,
            &[
                format!("omega={:.6} rad/s {sense}", w.abs()),
                format!("omega={:.6} rad/s {other}", w.abs()),
                format!("a_D=({:.6}, {:.6}) cm/s^2", dx * 100.0, dy * 100.0),
                format!("a_D=({:.6}, {:.6}) m/s^2", -dx, -dy),
                format!("a_D=({:.6}, {:.6}) m/s^2", dx * 100.0, dy * 100.0),
            ],
        );
        assert_eq!(f[0]["correct"], true, "{f:?}");
        assert_eq!((f[1]["correct"].clone(), f[1]["slip"].clone()), (json!(false), json!("sense")));
        assert_eq!(f[2]["correct"], true, "{f:?}");
        assert_eq!(f[3]["slip"], "sign");
        assert_eq!(f[4]["slip"], "unit_factor");

        // Ex. 9.6: a disk pulled by a cord, rolling or sliding by the drawn numbers.
        let (p, v) = shipped("ex9-6-disk-drum-slides.json", seed);
        let a = value(&v, "a_G");
        let fr = value(&v, "F");
        let f = feedback(
            &p,
            seed,
            &[
                format!("a_G={:.6} mm/s2", a * 1000.0),
                format!("a_G={:.6} m/s^2", -a),
                format!("a_G={:.6} m/s^2", a * 1000.0),
                format!("F={:.9} kN", fr / 1000.0),
            ],
        );
        assert_eq!(f[0]["correct"], true, "{f:?}");
        assert_eq!(f[1]["slip"], "sign", "{f:?}");
        assert_eq!(f[2]["slip"], "unit_factor", "{f:?}");
        assert_eq!(f[3]["correct"], true, "{f:?}");

        // Ex. 10.1: the legs' angular velocity at the event θ = 45°.
        let (p, v) = shipped("ex10-1-platform-springs.json", seed);
        let w = value(&v, "omega");
        let s = value(&v, "v");
        let rpm = w.abs() * 60.0 / (2.0 * std::f64::consts::PI);
        let f = feedback(
            &p,
            seed,
            &[
                format!("omega={rpm:.6} rpm {}", if w < 0.0 { "CW" } else { "CCW" }),
                format!("omega={:.6} rad/s", -w),
                format!("omega={rpm:.6} rad/s {}", if w < 0.0 { "CW" } else { "CCW" }),
                format!("v={:.6} m/s", s * 100.0),
            ],
        );
        assert_eq!(f[0]["correct"], true, "{f:?}");
        // A signed number for a rotation asked with its sense: the sense is wrong.
        assert_eq!(f[1]["slip"], "sense", "{f:?}");
        assert_eq!(f[2]["slip"], "unit_factor", "{f:?}");
        assert!(f[2]["message"].as_str().is_some_and(|m| m.contains("rpm")), "{f:?}");
        assert_eq!(f[3]["slip"], "unit_factor", "{f:?}");
    }
}
