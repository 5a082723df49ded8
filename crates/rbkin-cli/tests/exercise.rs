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

/// A parsed element: its name, attributes and text, and its children.
#[derive(Debug, Default)]
struct El {
    name: String,
    attrs: Vec<(String, String)>,
    text: String,
    kids: Vec<El>,
}

impl El {
    fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a El> + 'a {
        self.kids.iter().filter(move |k| k.name == name)
    }
    fn one<'a>(&'a self, name: &'a str) -> &'a El {
        let v: Vec<&El> = self.all(name).collect();
        assert_eq!(v.len(), 1, "<{}> should have one <{name}>", self.name);
        v[0]
    }
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }
}

/// The document `xml` as a tree, with xml-rs (a parse error fails the test).
fn parse_xml(xml: &str) -> El {
    use xml::reader::{EventReader, XmlEvent};
    let mut stack = vec![El::default()];
    for e in EventReader::from_str(xml) {
        match e.unwrap_or_else(|e| panic!("not well-formed XML: {e}")) {
            XmlEvent::StartElement { name, attributes, .. } => {
                stack.push(El { name: name.local_name, attrs: attributes.into_iter().map(|a| (a.name.local_name, a.value)).collect(), ..El::default() })
            }
            XmlEvent::EndElement { .. } => {
                let done = stack.pop().expect("balanced");
                stack.last_mut().expect("a parent").kids.push(done);
            }
            XmlEvent::Characters(t) | XmlEvent::CData(t) => stack.last_mut().expect("open").text.push_str(&t),
            _ => {}
        }
    }
    let mut root = stack.pop().expect("the document");
    assert!(stack.is_empty() && root.kids.len() == 1, "one root element");
    root.kids.remove(0)
}

#[test]
fn moodle_export_is_a_quiz_of_numerical_questions_with_the_generated_answers() {
    let o = rbkin(&["exercise", &fourbar(), "--seed", "20", "--moodle", "3"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let quiz = parse_xml(&stdout(&o));
    assert_eq!(quiz.name, "quiz");
    let category = quiz.kids.first().expect("a first question");
    assert_eq!(category.attr("type"), Some("category"));
    assert!(category.one("category").one("text").text.starts_with("$course$/top/rbkin/Like Example 8.3"));
    let numerical: Vec<&El> = quiz.all("question").filter(|q| q.attr("type") == Some("numerical")).collect();
    // Three variants × (ω_BD, ω_DE, v_D).
    assert_eq!(numerical.len(), 9, "{} questions", numerical.len());
    assert_eq!(quiz.all("question").count(), 10, "nothing but the category and the numerical questions");
    let mut k = 0;
    for seed in 20..23u64 {
        let v = variant(&seed.to_string());
        for a in v["answers"].as_array().expect("answers") {
            let q = numerical[k];
            k += 1;
            let name = &q.one("name").one("text").text;
            assert!(name.contains(&format!("variant {seed}")) && name.ends_with(a["label"].as_str().expect("label")), "{name}");
            let text = &q.one("questiontext").one("text").text;
            assert_eq!(q.one("questiontext").attr("format"), Some("html"));
            assert!(text.contains(v["given"].as_str().expect("given")), "the question carries the variant's given text: {text}");
            let answers: Vec<&El> = q.all("answer").collect();
            assert_eq!(answers.len(), 1);
            assert_eq!(answers[0].attr("fraction"), Some("100"));
            let value: f64 = answers[0].one("text").text.parse().expect("a number");
            let expect = a["value"].as_f64().expect("value");
            assert_eq!(value, expect, "{name}: the exported answer is the generated one");
            let tol: f64 = answers[0].one("tolerance").text.parse().expect("a tolerance");
            assert!((tol - 1e-3 * expect.abs()).abs() <= 1e-15 * expect.abs(), "{name}: tolerance {tol}");
            // The first unit is the SI one (multiplier 1); cm/s is 100 × m/s, rpm 60/2π × rad/s.
            let units: Vec<(String, f64)> =
                q.one("units").all("unit").map(|u| (u.one("unit_name").text.clone(), u.one("multiplier").text.parse().expect("a multiplier"))).collect();
            assert_eq!(units[0], (a["unit"].as_str().expect("unit").to_string(), 1.0), "{units:?}");
            for (u, m) in &units {
                match u.as_str() {
                    "cm/s" => assert!((m - 100.0).abs() < 1e-9),
                    "rpm" => assert!((m - 60.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-9),
                    _ => {}
                }
            }
            if a["direction"] == "sign" {
                assert!(text.contains("counter-clockwise positive"), "{text}");
            }
        }
    }
    // Components become two questions, x and y, with the generated components.
    let slider = repo().join("www/exercises/c8-slider-crank.json").display().to_string();
    let o = rbkin(&["exercise", &slider, "--seed", "4", "--moodle", "1"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let quiz = parse_xml(&stdout(&o));
    let v: Value = serde_json::from_str(&stdout(&rbkin(&["exercise", &slider, "--seed", "4", "--json"]))).expect("JSON");
    let vb = v["answers"].as_array().expect("answers").iter().find(|a| a["name"] == "v_B").expect("v_B")["vector"].clone();
    let got: Vec<f64> = quiz
        .all("question")
        .filter(|q| q.attr("type") == Some("numerical") && q.one("name").one("text").text.contains("v_B ("))
        .map(|q| q.one("answer").one("text").text.parse().expect("a number"))
        .collect();
    assert_eq!(got, [vb[0].as_f64().expect("x"), vb[1].as_f64().expect("y")]);
    // N out of range is bad input.
    assert_eq!(code(&rbkin(&["exercise", &fourbar(), "--moodle", "0"])), 2);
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
