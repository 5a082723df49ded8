//! The `rbkin` binary, run as a user runs it: output, JSON contract and exit codes
//! (0 success, 2 bad input, 3 unsolvable).

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

mod common;
use common::{code, no_panic, path_str, rbkin, stderr, stdout};

/// Writes `v` as a scene file in this test's own directory.
fn scene_file(name: &str, v: &Value) -> PathBuf {
    common::scene_file_in("rbkin-cli-tests", name, v)
}

/// The shared crank–rocker (`rbkin_fixtures::crank_rocker`) with an event that never happens.
fn four_bar() -> Value {
    let mut v = rbkin_fixtures::crank_rocker();
    v["events"].as_array_mut().expect("events").push(json!({ "name": "never", "quantity": { "type": "time" }, "equals": 99 }));
    v
}

/// A 1 m bar pinned at O whose end P (drawn at (0, 1)) is pulled right at 1 m/s: P can
/// reach x = 1 m (at t = 1 s, where the bar lies flat) and no farther.
fn pulled_bar() -> Value {
    json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "points": { "O": [0, 0], "P": [0, 1] } }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }],
        "drivers": [{ "name": "pull", "target": { "type": "point", "point": "bar.P", "axis": "x" }, "law": { "type": "rate", "rate": 1 } }]
    })
}

fn pair(v: &Value) -> [f64; 2] {
    let a = v.as_array().unwrap_or_else(|| panic!("not a pair: {v}"));
    assert_eq!(a.len(), 2, "{v}");
    [a[0].as_f64().expect("number"), a[1].as_f64().expect("number")]
}

fn close(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
}

// ------------------------------------------------------------------ analyze

#[test]
fn analyze_json_follows_the_report_contract() {
    let f = scene_file("four-bar", &four_bar());
    let o = rbkin(&["analyze", path_str(&f), "--t", "0", "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let r: Value = serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("stdout is not JSON: {e}\n{}", stdout(&o)));
    assert_eq!(r["t"].as_f64(), Some(0.0));
    assert_eq!(r["dof"].as_u64(), Some(0));
    let bodies = r["bodies"].as_object().expect("bodies is an object");
    assert_eq!(bodies.len(), 3);
    // In scene order (serde_json's map sorts its keys, so look at the text).
    let text = stdout(&o);
    let at = |k: &str| text.find(&format!("\"{k}\": {{")).unwrap_or_else(|| panic!("no body {k}"));
    assert!(at("crank") < at("coupler") && at("coupler") < at("rocker"), "bodies are not in scene order");
    for (name, b) in bodies {
        pair(&b["position"]);
        for k in ["angle", "omega", "alpha"] {
            assert!(b[k].as_f64().is_some_and(f64::is_finite), "bodies.{name}.{k} = {}", b[k]);
        }
        assert!(b.get("ic").is_some(), "bodies.{name}.ic is missing");
        if !b["ic"].is_null() {
            pair(&b["ic"]);
        }
    }
    let points = r["points"].as_object().expect("points is an object");
    for p in ["crank.A", "crank.B", "coupler.B", "coupler.C", "rocker.C", "rocker.D"] {
        let q = &points.get(p).unwrap_or_else(|| panic!("no point {p}: {:?}", points.keys()));
        for k in ["position", "velocity", "acceleration"] {
            pair(&q[k]);
        }
    }
    let ics = r["ics"].as_array().expect("ics is an array");
    assert_eq!(ics.len(), 6, "every pair of the four bodies (ground included)");
    for c in ics {
        let b = c["bodies"].as_array().expect("ics[].bodies");
        assert_eq!(b.len(), 2);
        assert!(c.get("position").is_some() && c.get("direction").is_some(), "{c}");
        assert!(c["position"].is_null() != c["direction"].is_null(), "a centre is a point or a direction: {c}");
    }
    // The numbers: the crank turns at 2 rad/s about A = (0, 0), so v_B = ω k × (0, 1) = (−2, 0).
    assert_eq!(bodies["crank"]["omega"].as_f64(), Some(2.0));
    assert!(close(pair(&bodies["crank"]["ic"]), [0.0, 0.0]), "{}", bodies["crank"]["ic"]);
    assert!(close(pair(&points["crank.B"]["velocity"]), [-2.0, 0.0]), "{}", points["crank.B"]["velocity"]);
    assert!(close(pair(&points["coupler.B"]["velocity"]), [-2.0, 0.0]));
    // and the rocker's centre is its pivot D.
    assert!(close(pair(&bodies["rocker"]["ic"]), [4.0, 0.0]), "{}", bodies["rocker"]["ic"]);
    let gr = ics.iter().find(|c| c["bodies"] == json!(["ground", "rocker"])).expect("ground–rocker centre");
    assert!(close(pair(&gr["position"]), [4.0, 0.0]));
}

#[test]
fn analyze_prints_a_table_without_json() {
    let f = scene_file("four-bar-table", &four_bar());
    let o = rbkin(&["analyze", path_str(&f), "--t", "0.5"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    for s in ["Four-bar", "t = 0.5 s", "crank", "rocker.C", "instantaneous centres"] {
        assert!(out.contains(s), "`{s}` is missing from:\n{out}");
    }
}

#[test]
fn analyze_at_an_event() {
    let f = scene_file("four-bar-event", &four_bar());
    let o = rbkin(&["analyze", path_str(&f), "--event", "rocker_at", "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let r: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let t = r["t"].as_f64().expect("t");
    assert!(t > 0.0 && t < 5.0, "t = {t}");
    let x = pair(&r["points"]["rocker.C"]["position"])[0];
    assert!((x - 3.5).abs() < 1e-9, "rocker.C.x = {x} at the event");
}

#[test]
fn analyze_a_lecture_scene() {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../www/scenes/lecture/ex8-3.json");
    if !f.exists() {
        return;
    }
    let o = rbkin(&["analyze", path_str(&f), "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let r: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(r["bodies"]["AB"]["omega"].as_f64(), Some(3.0));
}

#[test]
fn an_event_that_never_happens_is_unsolvable() {
    let f = scene_file("four-bar-never", &four_bar());
    let o = rbkin(&["analyze", path_str(&f), "--event", "never"]);
    no_panic(&o);
    assert_eq!(code(&o), 3, "{}", stderr(&o));
    assert!(stderr(&o).contains("does not happen"), "{}", stderr(&o));
}

#[test]
fn an_unknown_event_is_bad_input() {
    let f = scene_file("four-bar-unknown-event", &four_bar());
    let o = rbkin(&["analyze", path_str(&f), "--event", "no_such_event"]);
    no_panic(&o);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("unknown event `no_such_event`"), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
}

#[test]
fn a_point_pulled_beyond_reach_is_unsolvable() {
    let f = scene_file("pulled-bar", &pulled_bar());
    // Within reach it solves: at t = 0.6 the bar's end is at (0.6, 0.8).
    let o = rbkin(&["analyze", path_str(&f), "--t", "0.6", "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let r: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert!(close(pair(&r["points"]["bar.P"]["position"]), [0.6, 0.8]), "{}", r["points"]["bar.P"]["position"]);
    // Beyond it (x = 2 m on a 1 m bar) it cannot.
    let o = rbkin(&["analyze", path_str(&f), "--t", "2"]);
    no_panic(&o);
    assert_eq!(code(&o), 3, "stdout:\n{}\nstderr:\n{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).is_empty(), "{}", stdout(&o));
    assert!(stderr(&o).starts_with("rbkin: "), "{}", stderr(&o));
}

#[test]
fn a_crank_driven_past_a_dead_point_is_unsolvable() {
    // Lecture Ex. 8.3 is not a Grashof crank: its crank reaches a limit position at about
    // t = 0.47 s and cannot turn on to t = 1 s.
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../www/scenes/lecture/ex8-3.json");
    if !f.exists() {
        return;
    }
    let o = rbkin(&["analyze", path_str(&f), "--t", "0.3"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = rbkin(&["analyze", path_str(&f), "--t", "1"]);
    no_panic(&o);
    assert_eq!(code(&o), 3, "{}", stderr(&o));
}

#[test]
fn a_time_that_is_not_a_finite_number_is_bad_input() {
    let f = scene_file("four-bar-nan", &four_bar());
    for t in ["NaN", "inf", "-inf"] {
        let o = rbkin(&["analyze", path_str(&f), "--t", t]);
        no_panic(&o);
        assert_eq!(code(&o), 2, "--t {t}: {}", stderr(&o));
    }
    let o = rbkin(&["analyze", path_str(&f), "--t", "soon"]);
    no_panic(&o);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
}

#[test]
fn a_negative_time_runs_backwards() {
    let f = scene_file("four-bar-back", &four_bar());
    let o = rbkin(&["analyze", path_str(&f), "--t", "-0.25", "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let r: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(r["t"].as_f64(), Some(-0.25));
    assert!((r["bodies"]["crank"]["angle"].as_f64().expect("angle") - (-0.5)).abs() < 1e-12);
}

// ------------------------------------------------------------------ check

#[test]
fn check_a_good_scene() {
    let f = scene_file("four-bar-check", &four_bar());
    let o = rbkin(&["check", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("ok") && out.contains("3 bodies") && out.contains("dof after drivers 0"), "{out}");
}

#[test]
fn check_a_bad_scene_lists_every_problem_with_its_path() {
    let mut v = four_bar();
    v["colour"] = json!("red");
    v["bodies"][1]["colour"] = json!("blue");
    v["joints"][1].as_object_mut().expect("joint").remove("a");
    let f = scene_file("four-bar-bad-parse", &v);
    let o = rbkin(&["check", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 2, "{}", stdout(&o));
    let err = stderr(&o);
    assert!(err.contains("3 problems"), "{err}");
    for p in ["$.colour: unknown field `colour`", "$.bodies[1].colour: unknown field `colour`", "$.joints[1]: missing field `a`"] {
        assert!(err.contains(p), "`{p}` is missing from:\n{err}");
    }
    assert!(stdout(&o).is_empty());

    let mut v = four_bar();
    v["joints"][0]["a"] = json!("ground.Z");
    v["joints"][2]["b"] = json!("rockr.C");
    v["bodies"][0]["shapes"] = json!([{ "type": "disk", "center": "A", "radius": -1 }]);
    let f = scene_file("four-bar-bad-values", &v);
    let o = rbkin(&["check", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 2);
    let err = stderr(&o);
    for p in ["$.joints[0].a: body `ground` has no point `Z`", "$.joints[2].b: unknown body `rockr`", "$.bodies[0].shapes[0].radius: radius must be positive"] {
        assert!(err.contains(p), "`{p}` is missing from:\n{err}");
    }
}

#[test]
fn check_a_scene_that_cannot_be_assembled() {
    let mut v = four_bar();
    v["ground"]["points"]["D"] = json!([40, 0]);
    let f = scene_file("four-bar-too-long", &v);
    let o = rbkin(&["check", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("$.joints: the mechanism cannot be assembled"), "{}", stderr(&o));
}

#[test]
fn check_text_that_is_not_json() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rbkin-cli-tests");
    std::fs::create_dir_all(&dir).expect("dir");
    let f = dir.join("not-json.json");
    std::fs::write(&f, "{ \"format\": ").expect("write");
    let o = rbkin(&["check", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("$: not valid JSON"), "{}", stderr(&o));
    // Not UTF-8 at all.
    std::fs::write(&f, [0xff, 0xfe, 0x00, 0x7b]).expect("write");
    let o = rbkin(&["check", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
}

#[test]
fn a_missing_file_is_bad_input() {
    for args in [&["check", "/nonexistent/scene.json"][..], &["analyze", "/nonexistent/scene.json", "--json"][..]] {
        let o = rbkin(args);
        no_panic(&o);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot read /nonexistent/scene.json"), "{}", stderr(&o));
        assert!(stdout(&o).is_empty());
    }
    // A directory is not a file either.
    let o = rbkin(&["check", env!("CARGO_MANIFEST_DIR")]);
    no_panic(&o);
    assert_eq!(code(&o), 2);
}

#[test]
fn bad_arguments_are_bad_input() {
    for args in [&[][..], &["analyze"][..], &["frobnicate"][..], &["check", "a.json", "b.json"][..], &["analyze", "x.json", "--speed", "2"][..]] {
        let o = rbkin(args);
        no_panic(&o);
        assert_eq!(code(&o), 2, "{args:?}");
    }
    let o = rbkin(&["--help"]);
    assert_eq!(code(&o), 0);
    assert!(stdout(&o).contains("analyze") && stdout(&o).contains("schema"));
    assert_eq!(code(&rbkin(&["--version"])), 0);
}

// ------------------------------------------------------------------ schema

#[test]
fn schema_prints_the_json_schema() {
    let o = rbkin(&["schema"]);
    no_panic(&o);
    assert_eq!(code(&o), 0);
    let s: Value = serde_json::from_str(&stdout(&o)).expect("the schema is JSON");
    assert_eq!(s, rbkin_core::scene_schema());
    assert_eq!(s["type"], "object");
    assert!(s["properties"]["bodies"].is_object());
    assert!(s.get("$defs").is_some_and(|d| d.get("JointSpec").is_some()));
    // It is what schema/scene.schema.json holds (regenerate with
    // `cargo run -p rbkin-cli -- schema > schema/scene.schema.json`).
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../schema/scene.schema.json");
    if let Ok(text) = std::fs::read_to_string(file) {
        assert_eq!(stdout(&o), text, "schema/scene.schema.json is out of date");
    }
}

#[test]
fn schema_flags_print_the_output_schemas_and_their_typescript() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (args, file, want) in [
        (&["schema", "--report"][..], "schema/report.schema.json", rbkin_core::report_schema()),
        (&["schema", "--simulation"][..], "schema/simulation.schema.json", rbkin_core::simulation_schema()),
        (&["schema", "--cycle"][..], "schema/cycle.schema.json", rbkin_core::cycle::schema()),
    ] {
        let o = rbkin(args);
        no_panic(&o);
        assert_eq!(code(&o), 0);
        let s: Value = serde_json::from_str(&stdout(&o)).expect("the schema is JSON");
        assert_eq!(s, want);
        let text = std::fs::read_to_string(root.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(stdout(&o), text, "{file} is out of date (regenerate it with `cargo run -p rbkin-cli -- {}`)", args.join(" "));
    }
    let o = rbkin(&["schema", "--typescript"]);
    no_panic(&o);
    assert_eq!(code(&o), 0);
    let ts = stdout(&o);
    for decl in [
        "export interface Report {",
        "export interface Simulation {",
        "export interface Cycle {",
        "export interface KineticsReport {",
        "export interface LoadReport {",
        "export type ShapeReport =",
    ] {
        assert!(ts.contains(decl), "{decl} not declared");
    }
    assert!(!ts.contains("unknown"), "a schema construct the generator does not read:\n{ts}");
    let file = "www/js/types/report.d.ts";
    let text = std::fs::read_to_string(root.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
    assert_eq!(ts, text, "{file} is out of date (regenerate it with `cargo run -p rbkin-cli -- schema --typescript > {file}`)");
    assert_eq!(code(&rbkin(&["schema", "--report", "--simulation"])), 2, "one schema at a time");
}

// ------------------------------------------------------------------ cycle

/// The fixture crank-rocker (a = 1, b = √20, c = 3, d = 4): its rocker swings between the
/// angles ADC of triangles with AC = b + a and b − a (crank and coupler in line), by the
/// law of cosines, rad.
fn crank_rocker_swing() -> f64 {
    let (a, b, c, d) = (1.0, 20f64.sqrt(), 3.0, 4.0);
    let adc = |ac: f64| ((c * c + d * d - ac * ac) / (2.0 * c * d)).acos();
    adc(b + a) - adc(b - a)
}

#[test]
fn cycle_prints_a_summary() {
    let f = scene_file("cycle-four-bar", &rbkin_fixtures::crank_rocker());
    let o = rbkin(&["cycle", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    let swing = crank_rocker_swing();
    for want in [
        "cycle of driver `motor` (rate law)".to_string(),
        format!("output rocker (rotation about D): swings, swing {swing:.6} rad ({:.4}°)", swing.to_degrees()),
        "limit positions".into(),
        "time ratio".into(),
        "transmission angle (four-bar".into(),
        "crank-rocker (shortest: input); the input can turn fully; open branch".into(),
        "coupler.C".into(),
    ] {
        assert!(text.contains(&want), "`{want}` not in\n{text}");
    }
}

#[test]
fn cycle_json_is_the_cycle_and_csv_its_series() {
    let f = scene_file("cycle-four-bar-json", &rbkin_fixtures::crank_rocker());
    let o = rbkin(&["cycle", path_str(&f), "--json", "--samples", "91"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let out = &v["outputs"][0];
    assert_eq!(out["body"], "rocker");
    let swing = out["range"]["range"].as_f64().expect("a swing");
    assert!((swing - crank_rocker_swing()).abs() < 1e-10, "swing {swing} vs {}", crank_rocker_swing());
    assert_eq!(v["four_bar"]["class"], "crank-rocker");
    assert!((v["period"].as_f64().expect("period") - std::f64::consts::PI).abs() < 1e-15, "2π / (2 rad/s)");
    assert_eq!(v["series"]["t"].as_array().expect("t").len(), 91);
    let o = rbkin(&["cycle", path_str(&f), "--csv", "--samples", "91"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 92, "a header and 91 rows");
    assert!(lines[0].starts_with("t,input,crank.angle,crank.omega,crank.alpha,"), "{}", lines[0]);
    assert!(lines[0].contains(",rocker.C.x,rocker.C.y,rocker.C.vx,rocker.C.vy"), "{}", lines[0]);
    let cols = lines[0].split(',').count();
    assert!(lines[1..].iter().all(|l| l.split(',').count() == cols && l.split(',').all(|x| x.parse::<f64>().is_ok_and(f64::is_finite))));
    let last: Vec<f64> = lines[91].split(',').map(|x| x.parse().expect("number")).collect();
    assert!((last[0] - std::f64::consts::PI).abs() < 1e-15 && (last[1] - 2.0 * std::f64::consts::PI).abs() < 1e-12, "{last:?}");
    assert_eq!(code(&rbkin(&["cycle", path_str(&f), "--csv", "--json"])), 2, "one format at a time");
}

#[test]
fn cycle_reports_a_toggle_instead_of_failing() {
    // Ex. 8.3's crank cannot turn fully: the cycle stops at its toggle and says so.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../www/scenes/lecture/ex8-3.json");
    let o = rbkin(&["cycle", path_str(&path)]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("toggle: the input cannot be driven past"), "{}", stdout(&o));
    assert!(stdout(&o).contains("triple-rocker"), "{}", stdout(&o));
}

#[test]
fn cycle_of_what_has_no_cycle_is_bad_input() {
    let mut undriven = rbkin_fixtures::crank_rocker();
    undriven["drivers"] = json!([]);
    let mut two = rbkin_fixtures::crank_rocker();
    // A second crank beside the four-bar, with a driver of its own.
    two["bodies"].as_array_mut().expect("bodies").push(json!({ "name": "wheel", "points": { "A": [0, 0], "R": [1, 0] } }));
    two["joints"].as_array_mut().expect("joints").push(json!({ "type": "pin", "name": "W", "a": "ground.A", "b": "wheel.A" }));
    two["drivers"]
        .as_array_mut()
        .expect("drivers")
        .push(json!({ "name": "other", "target": { "type": "angle", "body": "wheel" }, "law": { "type": "rate", "rate": 1 } }));
    let mut poly = rbkin_fixtures::crank_rocker();
    poly["drivers"][0]["law"] = json!({ "type": "polynomial", "coefficients": [0, 2, 0.1] });
    let pendulum = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bob", "mass": 1, "position": [1, 0], "inertia": 0.1, "points": { "O": [0, 0] } }],
        "joints": [{ "type": "pin", "a": "ground.O", "b": "bob.O" }]
    });
    for (name, v, extra, want) in [
        ("cycle-undriven", &undriven, &[][..], "no driver"),
        ("cycle-two", &two, &[][..], "--driver"),
        ("cycle-two-unknown", &two, &["--driver", "nope"][..], "unknown driver `nope`"),
        ("cycle-poly", &poly, &[][..], "not periodic"),
        ("cycle-dynamic", &pendulum, &[][..], "dynamic"),
        ("cycle-samples", &rbkin_fixtures::crank_rocker(), &["--samples", "1"][..], "samples"),
        ("cycle-period", &rbkin_fixtures::crank_rocker(), &["--period", "0"][..], "period"),
    ] {
        let f = scene_file(name, v);
        let mut args = vec!["cycle", path_str(&f)];
        args.extend_from_slice(extra);
        let o = rbkin(&args);
        no_panic(&o);
        assert_eq!(code(&o), 2, "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{name}: `{want}` not in {}", stderr(&o));
        assert!(stdout(&o).is_empty(), "{name}");
    }
    // A polynomial law with a period is analysed over that period.
    let f = scene_file("cycle-poly-period", &poly);
    let o = rbkin(&["cycle", path_str(&f), "--period", "1.5", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(v["period"], 1.5);
    assert_eq!(v["law"], "polynomial");
}

// ------------------------------------------------------------------ output to a closed pipe

/// BUG: `println!` panics when stdout is closed early (`rbkin analyze … --json | head -1`):
/// "failed printing to stdout: Broken pipe (os error 32)", exit code 101 with a backtrace.
/// A command line tool should end quietly (or with an error code) instead. Fails until
/// fixed.
#[test]
fn output_to_a_closed_pipe_does_not_panic() {
    let f = scene_file("four-bar-pipe", &four_bar());
    // The solve to t = 40 s takes a moment, so the pipe is closed before rbkin writes.
    let mut child = Command::new(env!("CARGO_BIN_EXE_rbkin"))
        .args(["analyze", path_str(&f), "--t", "40", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("rbkin starts");
    drop(child.stdout.take());
    let o = child.wait_with_output().expect("rbkin ends");
    no_panic(&o);
}

#[test]
fn events_lists_every_crossing_and_paths_lists_the_report_numbers() {
    // The crank turns at 2 rad/s for 5 s: the time event `half` (t = 2.5 s) crosses once,
    // rising; `never` (t = 99 s) not at all.
    let mut v = four_bar();
    v["events"].as_array_mut().expect("events").push(json!({ "name": "half", "quantity": { "type": "time" }, "equals": 2.5 }));
    let f = scene_file("four-bar-events", &v);
    let o = rbkin(&["analyze", path_str(&f), "--events", "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let list: Value = serde_json::from_str(&stdout(&o)).expect("JSON list");
    let half: Vec<&Value> = list.as_array().expect("array").iter().filter(|e| e["name"] == "half").collect();
    assert_eq!(half.len(), 1, "{list}");
    assert!((half[0]["t"].as_f64().expect("a value") - 2.5).abs() < 1e-9 && half[0]["direction"] == "rising" && half[0]["counts"] == true, "{list}");
    assert!(!list.as_array().expect("a value").iter().any(|e| e["name"] == "never"));
    let text = stdout(&rbkin(&["analyze", path_str(&f), "--events"]));
    assert!(text.contains("half") && text.contains("rising"), "{text}");
    let o = rbkin(&["analyze", path_str(&f), "--paths"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let paths = stdout(&o);
    for p in ["bodies/crank/omega", "points/rocker.C/velocity/x", "joints/C/angle_rate"] {
        assert!(paths.lines().any(|l| l == p), "{p} not in\n{paths}");
    }
}

#[test]
fn an_event_on_a_bad_report_path_is_bad_input_and_says_where() {
    let mut v = four_bar();
    v["events"].as_array_mut().expect("events").push(json!({ "name": "bad", "quantity": { "type": "report", "path": "bodies/nobody/omega" }, "equals": 0 }));
    let f = scene_file("four-bar-bad-path", &v);
    let o = rbkin(&["analyze", path_str(&f), "--event", "bad"]);
    no_panic(&o);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("`bodies` has no `nobody`"), "{}", stderr(&o));
}

#[test]
fn check_echoes_each_driver_in_si_and_the_assembly_warnings() {
    let mut v = four_bar();
    v["drivers"][0]["law"]["rate"] = json!(30);
    v["drivers"][0]["rate_unit"] = json!("rpm");
    let f = scene_file("four-bar-rpm", &v);
    let o = rbkin(&["check", path_str(&f)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    // 30 rpm = π rad/s.
    assert!(text.contains(&format!("driver `motor`: from 0 rad at {} rad/s", std::f64::consts::PI)), "{text}");
    assert!(!text.contains("warning"), "{text}");
    // Move the rocker's pivot point on the rocker 1 cm off the ground's.
    let d = v["bodies"][2]["points"]["D"].clone();
    v["bodies"][2]["points"]["D"] = json!([d[0].as_f64().expect("x") + 0.01, d[1]]);
    let f = scene_file("four-bar-off", &v);
    let text = stdout(&rbkin(&["check", path_str(&f)]));
    assert!(text.contains("warning: joint `D` (pin) does not hold as drawn"), "{text}");
}

#[test]
fn check_says_what_each_contact_law_does() {
    // A disk rolling inside a ring with friction, one-sided; a second one on the ring's
    // outside, drawn clear of it.
    let v = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [ { "name": "a", "position": [0, -0.8], "points": { "G": [0, -0.8] }, "mass": 1, "inertia": 0.02 },
                    { "name": "b", "position": [0, 1.5], "points": { "G": [0, 1.5] }, "mass": 1, "inertia": 0.02 } ],
        "joints": [
            { "type": "rolling", "name": "in", "wheel": { "center": "a.G", "radius": 0.2 }, "circle": { "center": "ground.O", "radius": 1.0 }, "inside": true,
              "friction": { "static": 0.3, "kinetic": 0.2 }, "unilateral": { "restitution": 0.5 } },
            { "type": "rolling", "name": "out", "wheel": { "center": "b.G", "radius": 0.2 }, "circle": { "center": "ground.O", "radius": 1.0 }, "unilateral": {} } ] });
    let f = scene_file("contacts-check", &v);
    let o = rbkin(&["check", path_str(&f)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("contact `in`: rolling inside a circle; friction μs 0.3, μk 0.2"), "{text}");
    assert!(text.contains("strikes again with restitution 0.5"), "{text}");
    assert!(text.contains("contact `out`: rolling on a circle; no friction law: never slips; one-sided") && text.contains("(drawn open)"), "{text}");
}

#[test]
fn a_point_given_where_it_is_now_is_that_material_point() {
    // At t = 0.4 s, the coupler's material point where its end C is now is C itself.
    let f = scene_file("four-bar-now", &four_bar());
    let o = rbkin(&["analyze", path_str(&f), "--t", "0.4", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let r: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let a = &r["points"]["coupler.C"];
    let arg = format!("X=coupler@{},{}", a["position"][0], a["position"][1]);
    let o = rbkin(&["analyze", path_str(&f), "--t", "0.4", "--json", "--point", &arg, "--now"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let r2: Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let x = &r2["points"]["coupler.X"];
    for k in ["velocity", "acceleration"] {
        for i in 0..2 {
            let (p, q) = (x[k][i].as_f64().expect("number"), a[k][i].as_f64().expect("number"));
            assert!((p - q).abs() < 1e-9 * (1.0 + q.abs()), "{k}[{i}]: {p} vs {q}");
        }
    }
}

// ------------------------------------------------------------------ equilibrium, modes

/// A uniform bar (2 kg, 1.2 m) pinned at its end O, drawn level.
fn pendulum() -> Value {
    json!({
        "format": "rbkin-scene", "version": 1, "title": "bar on a pin", "gravity": [0, -9.81],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "position": [0.6, 0], "points": { "O": [0, 0], "E": [1.2, 0] },
                     "mass_properties": { "type": "rod", "mass": 2, "length": 1.2 } }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }]
    })
}

fn json_out(o: &Output) -> Value {
    serde_json::from_str(&stdout(o)).unwrap_or_else(|e| panic!("stdout is not JSON: {e}\n{}", stdout(o)))
}

/// Hanging (stable, G 0.6 m below O) and inverted (unstable); the pin carries m g = 19.62 N.
#[test]
fn equilibrium_lists_the_hanging_and_the_inverted_bar() {
    let f = scene_file("statics-pendulum", &pendulum());
    let o = rbkin(&["equilibrium", path_str(&f), "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json_out(&o);
    let eqs = v["equilibria"].as_array().expect("a list");
    assert_eq!(eqs.len(), 2, "{v}");
    assert_eq!(eqs[0]["stability"], "stable");
    assert_eq!(eqs[1]["stability"], "unstable");
    let g = pair(&eqs[0]["bodies"]["bar"]["position"]);
    assert!(close(g, [0.0, -0.6]), "{g:?}");
    assert!((eqs[0]["bodies"]["bar"]["angle"].as_f64().expect("angle") + std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    assert!(close(pair(&eqs[0]["reactions"][0]["force"]), [0.0, 2.0 * 9.81]));
    assert!(!stdout(&o).contains("NaN"));
    let o = rbkin(&["equilibrium", path_str(&f)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("2 equilibria") && text.contains("#0 stable") && text.contains("#1 unstable"), "{text}");
}

/// ω = √(3g/(2L)) about the hanging pose; L_eq = 2L/3; the inverted pose grows at the same rate.
#[test]
fn modes_give_the_compound_pendulum_frequency() {
    let f = scene_file("statics-pendulum-modes", &pendulum());
    let w = (3.0 * 9.81 / (2.0 * 1.2f64)).sqrt();
    let o = rbkin(&["modes", path_str(&f), "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json_out(&o);
    assert_eq!(v["at"], 0);
    let m = &v["modes"][0];
    assert_eq!(m["kind"], "oscillation");
    assert!((m["omega"].as_f64().expect("omega") - w).abs() < 1e-9 * w, "{m}");
    assert!((m["equivalent_length"].as_f64().expect("L_eq") - 0.8).abs() < 1e-9, "{m}");
    let o = rbkin(&["modes", path_str(&f)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains(&format!("{w:.6}")), "{}", stdout(&o));
    let o = rbkin(&["modes", path_str(&f), "--at", "1", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json_out(&o);
    assert_eq!(v["modes"][0]["kind"], "unstable");
    assert!((v["modes"][0]["growth_rate"].as_f64().expect("rate") - w).abs() < 1e-9 * w);
    assert!(v["modes"][0]["omega"].is_null());
}

#[test]
fn equilibrium_and_modes_refuse_bad_input_and_report_no_convergence() {
    let mut massless = pendulum();
    massless["bodies"][0].as_object_mut().expect("body").remove("mass_properties");
    let mut driven = pendulum();
    driven["drivers"] = json!([{ "target": { "type": "angle", "body": "bar" }, "law": { "type": "rate", "rate": 1 } }]);
    let mut spun = pendulum();
    spun["loads"] = json!([{ "type": "couple", "name": "M", "body": "bar", "moment": 20 }]);
    let files = [scene_file("statics-massless", &massless), scene_file("statics-driven", &driven), scene_file("statics-spun", &spun)];
    for cmd in ["equilibrium", "modes"] {
        for (f, want, says) in [(&files[0], 2, "mass"), (&files[1], 2, "dof 0"), (&files[2], 3, "no equilibrium")] {
            let o = rbkin(&[cmd, path_str(f)]);
            no_panic(&o);
            assert_eq!(code(&o), want, "{cmd} {}: {}", f.display(), stderr(&o));
            assert!(stderr(&o).contains(says), "{cmd}: {}", stderr(&o));
            assert!(stdout(&o).is_empty());
        }
        let o = rbkin(&[cmd, "/no/such/scene.json"]);
        no_panic(&o);
        assert_eq!(code(&o), 2);
    }
    let f = scene_file("statics-pendulum-at", &pendulum());
    let o = rbkin(&["modes", path_str(&f), "--at", "2"]);
    no_panic(&o);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("no equilibrium 2"), "{}", stderr(&o));
    assert_eq!(code(&rbkin(&["modes", path_str(&f), "--at", "-1"])), 2);
}

// ------------------------------------------------------------------ redundant constraints

/// A disk (3 kg, r = 0.1 m) pinned to the end of an arm (2 kg, 0.4 m) and rolling inside a
/// fixed ring of radius 0.5 m: the contact's distance row repeats what the two pins fix.
/// `driven`: the arm turns at 1 rad/s; otherwise it swings under gravity.
fn disk_in_ring(driven: bool) -> Value {
    let (l, th) = (0.4f64, 0.5f64);
    let a = [l * th.cos(), l * th.sin()];
    let mut v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, -9.81],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [
            { "name": "arm", "position": [a[0] / 2.0, a[1] / 2.0], "points": { "O": [0, 0], "A": a }, "mass": 2, "inertia": 2.0 * l * l / 12.0 },
            { "name": "disk", "position": a, "points": { "A": a }, "mass": 3, "inertia": 0.015 }
        ],
        "joints": [
            { "type": "pin", "name": "O", "a": "arm.O", "b": "ground.O" },
            { "type": "pin", "name": "A", "a": "disk.A", "b": "arm.A" },
            { "type": "rolling", "name": "contact", "wheel": { "center": "disk.A", "radius": 0.1 }, "circle": { "center": "ground.O", "radius": 0.5 }, "inside": true }
        ]
    });
    if driven {
        v["drivers"] = json!([{ "name": "motor", "target": { "type": "angle", "body": "arm" }, "law": { "type": "rate", "rate": 1 } }]);
    }
    v
}

/// `check` says in advance what the redundancy means for the kinetics; `analyze` then
/// solves (exit 0) with minimum-norm reactions and the same warning; a run simulates.
#[test]
fn check_explains_a_redundancy_and_analyze_and_simulate_solve_it() {
    let f = scene_file("redundant-ring", &disk_in_ring(true));
    let o = rbkin(&["check", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("1 redundant (contact)"), "{text}");
    assert!(text.contains("minimum-norm reactions") && text.contains("the reactions of O, A, contact are statically indeterminate"), "{text}");
    for t in ["0", "0.7"] {
        let o = rbkin(&["analyze", path_str(&f), "--t", t, "--json"]);
        no_panic(&o);
        assert_eq!(code(&o), 0, "t = {t}: {}", stderr(&o));
        let v = json_out(&o);
        assert_eq!(v["kinetics"]["indeterminate"], json!(["O", "A", "contact"]));
        assert_eq!(v["structure"]["indeterminate"], json!(["O", "A", "contact"]));
        assert!(v["warnings"].as_array().expect("warnings").iter().any(|w| w.as_str().unwrap_or("").contains("statically indeterminate")), "{}", v["warnings"]);
    }
    let o = rbkin(&["analyze", path_str(&f), "--t", "0.7"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("note: the reactions of O, A, contact are statically indeterminate"), "{}", stdout(&o));
    let f = scene_file("redundant-ring-free", &disk_in_ring(false));
    let o = rbkin(&["simulate", path_str(&f), "--until", "0.2", "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json_out(&o);
    assert!(v["max_violation"].as_f64().expect("violation") < 1e-10, "{}", v["max_violation"]);
    assert!(v["energy"]["residual"].as_f64().expect("residual").abs() < 1e-9, "{}", v["energy"]);
    // The midpoint method cannot run it, and says why.
    let o = rbkin(&["simulate", path_str(&f), "--until", "0.2", "--method", "midpoint"]);
    no_panic(&o);
    assert_eq!(code(&o), 3);
    assert!(stderr(&o).contains("redundant constraint contact"), "{}", stderr(&o));
}

/// A massless bar left free beside a pendulum: the kinetics stage fails (the bar's motion is
/// not determined by any force), but the kinematic report is produced (exit 0) and the note
/// names the stage.
#[test]
fn a_kinetics_failure_is_a_note_of_the_report_not_an_error() {
    let v = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "O": [0, 0], "Q": [1, 0] } },
        "bodies": [
            { "name": "bar", "points": { "O": [0, 0], "P": [0.5, 0] } },
            { "name": "bob", "position": [1, -0.5], "points": { "Q": [1, 0] }, "mass": 1, "inertia": 0.02 }
        ],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }, { "type": "pin", "name": "Q", "a": "bob.Q", "b": "ground.Q" }]
    });
    let f = scene_file("kinetics-fails", &v);
    let o = rbkin(&["analyze", path_str(&f), "--json"]);
    no_panic(&o);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let r = json_out(&o);
    assert!(r["kinetics"].is_null(), "{}", r["kinetics"]);
    assert!(r["bodies"]["bob"]["position"].is_array());
    let notes = r["warnings"].to_string();
    assert!(notes.contains("the kinetics are not reported") && notes.contains("kinetics stage: singular configuration"), "{notes}");
    assert!(!notes.contains("velocities are not determined"), "{notes}");
}

/// A bar pinned at one end whose centre is given a translation of 2 m/s: `check` and
/// `simulate` warn with the values before and after (the angular momentum about the pin
/// is kept: ω = 3v/(2L) = 2.5 rad/s); under `"initial_velocity": "strict"` the scene is
/// refused at the velocity's path.
#[test]
fn inconsistent_initial_velocities_are_projected_with_a_warning_or_refused_when_strict() {
    let mut v = json!({
        "format": "rbkin-scene", "version": 1, "gravity": [0, 0],
        "ground": { "points": { "O": [0, 0] } },
        "bodies": [{ "name": "bar", "position": [0.6, 0], "points": { "O": [0, 0], "P": [1.2, 0] },
                     "mass": 2, "inertia": 0.24, "velocity": [0, 2] }],
        "joints": [{ "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" }]
    });
    let f = scene_file("initial-velocity", &v);
    let says = "the stated initial velocities of `bar` do not fit the joints";
    for args in [&["check"][..], &["simulate", "--until", "0.1"][..]] {
        let mut a = args.to_vec();
        a.insert(1, path_str(&f));
        let o = rbkin(&a);
        no_panic(&o);
        assert_eq!(code(&o), 0, "{args:?}: {}", stderr(&o));
        assert!(stdout(&o).contains(says) && stdout(&o).contains("ω 0 → 2.5 rad/s"), "{args:?}: {}", stdout(&o));
    }
    v["initial_velocity"] = json!("strict");
    let f = scene_file("initial-velocity-strict", &v);
    let o = rbkin(&["check", path_str(&f)]);
    no_panic(&o);
    assert_eq!(code(&o), 2, "{}", stdout(&o));
    assert!(stderr(&o).contains("$.bodies[0].velocity: `initial_velocity` is strict"), "{}", stderr(&o));
}

#[test]
fn check_echoes_loads_and_masses_in_si() {
    // A scene in centimetres: a 2 N/cm spring of free length 10 cm is 200 N/m and 0.1 m.
    let v = json!({
        "format": "rbkin-scene", "version": 1, "units": { "length": "cm" },
        "ground": { "points": { "O": [0, 0], "S": [0, 30] } },
        "bodies": [{ "name": "bob", "position": [0, 0], "points": { "O": [0, 0] }, "mass": 2, "inertia": 100 }],
        "joints": [],
        "loads": [{ "type": "spring", "name": "k", "a": "ground.S", "b": "bob.O", "stiffness": 2, "free_length": 10 }]
    });
    let f = scene_file("bob-cm", &v);
    let o = rbkin(&["check", path_str(&f)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("load `k`: spring 200 N/m, free length 0.1 m"), "{text}");
    // I_G = 100 kg·cm² = 0.01 kg·m².
    assert!(text.contains("body `bob`: mass 2 kg, I_G 0.01 kg·m²"), "{text}");
}

/// The block that strikes a curb and pivots about it (`crates/rbkin-core/tests/scenes/block-tips.json`):
/// `check` counts the structure without the pin an event adds and lists what each event
/// does to the joints; `simulate --json` records each action with its impulses keyed by
/// joint. About the curb the pin has no moment: m v a/2 = (2/3) m a² ω, ω = 3v/(4a) =
/// 2.25 rad/s for v = 3 m/s, a = 1 m, and the pin's impulse on the block is m Δv_G with
/// Δv_G = ω k × (−a/2, a/2) − (v, 0) = (−1.875, 1.125) m/s, m = 2 kg.
#[test]
fn check_and_simulate_a_scene_whose_events_add_and_remove_joints() {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rbkin-core/tests/scenes/block-tips.json");
    let o = rbkin(&["check", path_str(&f)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("mobility 1, dof after drivers 1"), "{out}");
    assert!(out.contains("event `strike`: removes `floor`; adds pin `curb`, declared here"), "{out}");
    assert!(out.contains("event `lands`: removes `curb`; adds slider `floor`"), "{out}");
    let o = rbkin(&["simulate", path_str(&f), "--json", "--until", "0.2"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let run: Value = serde_json::from_str(&stdout(&o)).expect("json");
    let strike = run["events"].as_array().and_then(|e| e.iter().find(|e| e["name"] == "strike")).expect("the strike").clone();
    assert_eq!(strike["actions"][0]["kind"], "remove_joint");
    assert_eq!(strike["actions"][1]["kind"], "add_joint");
    assert_eq!(strike["actions"][1]["joint"], "curb");
    assert!(close(pair(&strike["actions"][1]["impulses"]["curb"]), [2.0 * -1.875, 2.0 * 1.125]), "{strike}");
    assert!(close(pair(&strike["impulses"]["curb"]), [-3.75, 2.25]), "{strike}");
}
