//! The JSON Schemas: `schema/scene.schema.json`, `schema/report.schema.json` and
//! `schema/simulation.schema.json` are what `rbkin_core::scene_schema()`,
//! `report_schema()` and `simulation_schema()` generate; the scene files we ship fit the
//! first, and their reports and runs fit the other two. `schema/cycle.schema.json` is
//! `rbkin_core::cycle::schema()`, and the cycles of shipped linkages fit it.
//!
//! The schema check is a small validator for the keywords schemars writes (`type`,
//! `properties`, `required`, `additionalProperties`, `items`, `minItems`, `maxItems`,
//! `const`, `enum`, `oneOf`, `anyOf`, `$ref`, `minimum`, `format: uint*`); the loader is the
//! full check (names, references, values, assembly), so every file must also load.

use rbkin_core::{report_schema, scene_schema, simulation_schema};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const REGENERATE: &str = "cargo run -p rbkin-cli -- schema > schema/scene.schema.json";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn generated() -> String {
    serde_json::to_string_pretty(&scene_schema()).expect("the schema serializes") + "\n"
}

fn up_to_date(file: &str, generated: &str, regenerate: &str) {
    let path = repo().join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}\nregenerate it with:\n    {regenerate}", path.display()));
    if text != generated {
        // Point at the first difference.
        let line = text.lines().zip(generated.lines()).position(|(a, b)| a != b).map(|i| i + 1);
        panic!(
            "{file} is out of date (first difference at line {}); regenerate it with:\n    {regenerate}",
            line.map(|l| l.to_string()).unwrap_or_else(|| "the end".into())
        );
    }
}

#[test]
fn the_schema_file_is_up_to_date() {
    up_to_date("schema/scene.schema.json", &generated(), REGENERATE);
}

#[test]
fn the_report_and_simulation_schema_files_are_up_to_date() {
    let pretty = |v: Value| serde_json::to_string_pretty(&v).expect("the schema serializes") + "\n";
    up_to_date("schema/report.schema.json", &pretty(report_schema()), "cargo run -p rbkin-cli -- schema --report > schema/report.schema.json");
    up_to_date("schema/simulation.schema.json", &pretty(simulation_schema()), "cargo run -p rbkin-cli -- schema --simulation > schema/simulation.schema.json");
}

#[test]
fn the_schema_describes_a_scene_object() {
    let s = scene_schema();
    assert_eq!(s["type"], "object");
    assert_eq!(s["additionalProperties"], false);
    let req: Vec<&str> = s["required"].as_array().expect("required").iter().filter_map(Value::as_str).collect();
    for k in ["format", "version", "bodies"] {
        assert!(req.contains(&k), "{k} is not required: {req:?}");
    }
    for k in ["ground", "joints", "drivers", "events", "units", "duration"] {
        assert!(s["properties"].get(k).is_some(), "no property {k}");
    }
}

// ------------------------------------------------------------------ a small validator

struct Validator<'s> {
    root: &'s Value,
}

impl Validator<'_> {
    fn resolve<'a>(&'a self, s: &'a Value) -> &'a Value {
        match s.get("$ref").and_then(Value::as_str) {
            Some(r) => {
                let ptr = r.strip_prefix('#').unwrap_or_else(|| panic!("external $ref {r}"));
                let target = self.root.pointer(ptr).unwrap_or_else(|| panic!("dangling $ref {r}"));
                self.resolve(target)
            }
            None => s,
        }
    }

    fn type_ok(t: &str, v: &Value) -> bool {
        match t {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "boolean" => v.is_boolean(),
            "null" => v.is_null(),
            "number" => v.is_number(),
            "integer" => v.is_i64() || v.is_u64(),
            other => panic!("unknown type {other}"),
        }
    }

    /// The problems of `v` against schema `s`, with JSON paths.
    fn check(&self, s: &Value, v: &Value, path: &str, out: &mut Vec<String>) {
        let s = self.resolve(s);
        if s == &Value::Bool(true) {
            return;
        }
        if s == &Value::Bool(false) {
            out.push(format!("{path}: not allowed"));
            return;
        }
        if let Some(t) = s.get("type") {
            let ok = match t {
                Value::String(t) => Self::type_ok(t, v),
                Value::Array(ts) => ts.iter().filter_map(Value::as_str).any(|t| Self::type_ok(t, v)),
                _ => panic!("bad type {t}"),
            };
            if !ok {
                out.push(format!("{path}: expected {t}, found {v}"));
                return;
            }
        }
        if let Some(c) = s.get("const") {
            if c != v {
                out.push(format!("{path}: expected {c}, found {v}"));
            }
        }
        if let Some(e) = s.get("enum").and_then(Value::as_array) {
            if !e.contains(v) {
                out.push(format!("{path}: {v} is not one of {e:?}"));
            }
        }
        if let (Some(f), Some(n)) = (s.get("format").and_then(Value::as_str), v.as_f64()) {
            if f.starts_with("uint") && !(v.is_u64()) {
                out.push(format!("{path}: {n} is not an unsigned integer"));
            }
        }
        if let (Some(m), Some(n)) = (s.get("minimum").and_then(Value::as_f64), v.as_f64()) {
            if n < m {
                out.push(format!("{path}: {n} < {m}"));
            }
        }
        if let Value::Object(o) = v {
            let props = s.get("properties").and_then(Value::as_object);
            for r in s.get("required").and_then(Value::as_array).into_iter().flatten().filter_map(Value::as_str) {
                if !o.contains_key(r) {
                    out.push(format!("{path}: missing {r}"));
                }
            }
            for (k, x) in o {
                let p = format!("{path}.{k}");
                match props.and_then(|p| p.get(k)) {
                    Some(ps) => self.check(ps, x, &p, out),
                    None => match s.get("additionalProperties") {
                        Some(Value::Bool(false)) => out.push(format!("{p}: unknown field")),
                        Some(a) => self.check(a, x, &p, out),
                        None => {}
                    },
                }
            }
        }
        if let Value::Array(a) = v {
            if let Some(n) = s.get("minItems").and_then(Value::as_u64) {
                if (a.len() as u64) < n {
                    out.push(format!("{path}: fewer than {n} items"));
                }
            }
            if let Some(n) = s.get("maxItems").and_then(Value::as_u64) {
                if (a.len() as u64) > n {
                    out.push(format!("{path}: more than {n} items"));
                }
            }
            if let Some(items) = s.get("items") {
                for (i, x) in a.iter().enumerate() {
                    self.check(items, x, &format!("{path}[{i}]"), out);
                }
            }
        }
        let fits = |alt: &Value| {
            let mut o = Vec::new();
            self.check(alt, v, path, &mut o);
            o
        };
        if let Some(alts) = s.get("oneOf").and_then(Value::as_array) {
            let results: Vec<Vec<String>> = alts.iter().map(fits).collect();
            let n = results.iter().filter(|r| r.is_empty()).count();
            if n != 1 {
                let best = results.iter().min_by_key(|r| r.len()).cloned().unwrap_or_default();
                out.push(format!("{path}: fits {n} of the {} alternatives (closest: {})", alts.len(), best.join("; ")));
            }
        }
        if let Some(alts) = s.get("anyOf").and_then(Value::as_array) {
            if !alts.iter().any(|a| fits(a).is_empty()) {
                out.push(format!("{path}: fits none of the {} alternatives", alts.len()));
            }
        }
    }
}

fn schema_problems(v: &Value) -> Vec<String> {
    problems_against(&scene_schema(), v)
}

fn problems_against(root: &Value, v: &Value) -> Vec<String> {
    let val = Validator { root };
    let mut out = Vec::new();
    val.check(root, v, "$", &mut out);
    out
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    v.sort();
    v
}

fn check_file(f: &Path) {
    let text = std::fs::read_to_string(f).expect("readable");
    let v: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: not JSON: {e}", f.display()));
    let p = schema_problems(&v);
    assert!(p.is_empty(), "{} does not fit the schema:\n  {}", f.display(), p.join("\n  "));
    if let Err(e) = rbkin_core::load(&text) {
        panic!("{} fits the schema but does not load: {e}", f.display());
    }
}

#[test]
fn every_lecture_scene_fits_the_schema_and_loads() {
    let files = files_in(&repo().join("www/scenes/lecture"));
    assert!(!files.is_empty(), "no lecture scenes");
    for f in files {
        check_file(&f);
    }
}

#[test]
fn the_test_scenes_fit_the_schema_and_load() {
    for f in files_in(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes")) {
        check_file(&f);
    }
}

/// The validator is not vacuous: it finds the structural mistakes the loader finds.
#[test]
fn the_schema_rejects_structural_mistakes() {
    let good = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "A": [0, 0] } },
        "bodies": [{ "name": "crank", "points": { "A": [0, 0], "B": [1, 0] } }],
        "joints": [{ "type": "pin", "a": "ground.A", "b": "crank.A" }],
        "drivers": [{ "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": 1 } }]
    });
    assert_eq!(schema_problems(&good), Vec::<String>::new());
    let bad = |f: &dyn Fn(&mut Value), expect: &str| {
        let mut v = good.clone();
        f(&mut v);
        let p = schema_problems(&v);
        assert!(p.iter().any(|m| m.starts_with(expect)), "expected a problem at {expect}, got {p:?}");
        assert!(rbkin_core::load(&v.to_string()).is_err(), "the loader accepts what the schema rejects: {v}");
    };
    bad(&|v| v["colour"] = json!(1), "$.colour");
    bad(&|v| v["version"] = json!(-1), "$.version");
    bad(&|v| v["bodies"][0]["colour"] = json!(1), "$.bodies[0].colour");
    bad(&|v| v["bodies"][0]["points"]["B"] = json!([1, 2, 3]), "$.bodies[0].points.B");
    bad(&|v| v["joints"][0]["type"] = json!("hinge"), "$.joints[0]");
    bad(&|v| v["joints"][0]["speed"] = json!(1), "$.joints[0]");
    bad(&|v| drop(v.as_object_mut().map(|o| o.remove("bodies"))), "$: missing bodies");
    bad(&|v| v["drivers"][0]["law"] = json!({ "type": "rate" }), "$.drivers[0].law");
    bad(&|v| v["units"] = json!({ "length": "inch" }), "$.units.length");
    // `format` and `version` are pinned: an editor that reads the schema flags a file of
    // another format or version, as the loader does.
    bad(&|v| v["format"] = json!("other"), "$.format");
    bad(&|v| v["version"] = json!(2), "$.version");
    let s = scene_schema();
    assert_eq!(s["properties"]["format"]["const"], rbkin_core::spec::FORMAT);
    assert_eq!(s["properties"]["version"]["const"], rbkin_core::spec::VERSION);
}

// ------------------------------------------------------------------ the output schemas

/// Every shipped scene's report (at t = 0 and, for scenes with events, at the first one)
/// fits the report schema; every dynamic scene's run (to its first events) fits the
/// simulation schema.
#[test]
fn reports_and_runs_fit_their_schemas() {
    let (rs, ss) = (report_schema(), simulation_schema());
    let mut files = files_in(&repo().join("www/scenes/lecture"));
    files.extend(files_in(&repo().join("www/scenes/concepts")));
    let mut runs = 0;
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable");
        let scene = rbkin_core::load(&text).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let mut reports = vec![serde_json::to_value(scene.analyze(0.0).expect("solves")).expect("serializes")];
        if let Some(e) = scene.model.events.first() {
            if let Ok(Some(r)) = scene.analyze_event(&e.name) {
                reports.push(serde_json::to_value(r).expect("serializes"));
            }
        }
        for r in &reports {
            let p = problems_against(&rs, r);
            assert!(p.is_empty(), "{}: the report does not fit schema/report.schema.json:\n  {}", f.display(), p.join("\n  "));
        }
        if scene.is_dynamic() {
            let run = serde_json::to_value(scene.simulation(Some(scene.model.duration.min(1.5)), Some(0.05)).expect("runs")).expect("serializes");
            let p = problems_against(&ss, &run);
            assert!(p.is_empty(), "{}: the run does not fit schema/simulation.schema.json:\n  {}", f.display(), p.join("\n  "));
            runs += 1;
        }
    }
    assert!(runs >= 10, "only {runs} runs checked");
}

/// The report schema is not vacuous: a report with a field of the wrong type or a
/// missing field does not fit it.
#[test]
fn the_report_schema_rejects_a_wrong_report() {
    let rs = report_schema();
    let text = std::fs::read_to_string(repo().join("www/scenes/lecture/ex9-2.json")).expect("readable");
    let good = serde_json::to_value(rbkin_core::load(&text).expect("loads").analyze(0.0).expect("solves")).expect("serializes");
    assert_eq!(problems_against(&rs, &good), Vec::<String>::new());
    let mut bad = good.clone();
    bad["kinetics"]["loads"][0]["force"] = json!([1, 2, 3]);
    // (`kinetics` may be null: a problem inside it shows as its fitting neither alternative)
    assert!(problems_against(&rs, &bad).iter().any(|p| p.starts_with("$.kinetics")));
    let mut bad = good.clone();
    bad["kinetics"]["reactions"][0]["kind"] = json!("hinge");
    assert!(problems_against(&rs, &bad).iter().any(|p| p.starts_with("$.kinetics")));
    let mut bad = good.clone();
    let b0 = good["bodies"].as_object().and_then(|b| b.keys().next().cloned()).expect("a body");
    assert!(bad["bodies"][&b0]["shapes"][0].is_object(), "{b0} has a shape");
    bad["bodies"][&b0]["shapes"][0]["type"] = json!("blob");
    assert!(problems_against(&rs, &bad).iter().any(|p| p.starts_with(&format!("$.bodies.{b0}.shapes[0]"))), "{:?}", problems_against(&rs, &bad));
    let mut bad = good;
    drop(bad["kinetics"]["bodies"].as_object_mut().and_then(|b| b.values_mut().next()).and_then(|m| m.as_object_mut()).map(|m| m.remove("inertia")));
    assert!(problems_against(&rs, &bad).iter().any(|p| p.starts_with("$.kinetics")));
}

// ------------------------------------------------------------------ the cycle's schema

#[test]
fn the_cycle_schema_file_is_up_to_date() {
    let pretty = serde_json::to_string_pretty(&rbkin_core::cycle::schema()).expect("the schema serializes") + "\n";
    up_to_date("schema/cycle.schema.json", &pretty, "cargo run -p rbkin-cli -- schema --cycle > schema/cycle.schema.json");
}

/// The cycles of the shipped linkages (a crank-rocker, a slider-crank, and a linkage whose
/// input stops at a toggle) fit `schema/cycle.schema.json`, and a cycle with a field of the
/// wrong type or a missing field does not.
#[test]
fn cycles_fit_their_schema() {
    let cs = rbkin_core::cycle::schema();
    let opts = rbkin_core::cycle::CycleOptions { samples: 37, ..Default::default() };
    let mut good = Vec::new();
    for f in ["concepts/c8-fourbar", "concepts/c8-slider-crank", "lecture/ex8-3"] {
        let text = std::fs::read_to_string(repo().join(format!("www/scenes/{f}.json"))).expect("readable");
        let c = rbkin_core::load(&text).expect("loads").cycle(&opts).unwrap_or_else(|e| panic!("{f}: {e}"));
        let v = serde_json::to_value(&c).expect("serializes");
        let p = problems_against(&cs, &v);
        assert!(p.is_empty(), "{f}: the cycle does not fit schema/cycle.schema.json:\n  {}", p.join("\n  "));
        good.push(v);
    }
    assert!(good[2]["toggle"].is_object() && good[0]["four_bar"].is_object() && good[1]["slider_crank"].is_object());
    let mut bad = good[0].clone();
    bad["outputs"][0]["range"]["min"]["at"] = json!("somewhere");
    assert!(problems_against(&cs, &bad).iter().any(|p| p.starts_with("$.outputs[0].range.min.at")), "{:?}", problems_against(&cs, &bad));
    let mut bad = good[0].clone();
    bad["four_bar"]["class"] = json!("crank-slider");
    assert!(problems_against(&cs, &bad).iter().any(|p| p.starts_with("$.four_bar")));
    let mut bad = good[1].clone();
    drop(bad["series"].as_object_mut().map(|s| s.remove("t")));
    assert!(problems_against(&cs, &bad).iter().any(|p| p == "$.series: missing t"));
}

/// The JSON of `rbkin equilibrium --json` and `rbkin modes --json` fits the schemas their
/// TypeScript declarations are generated from (and a wrong field does not).
#[test]
fn equilibria_and_modes_fit_their_schemas() {
    use rbkin_core::statics::{equilibria, equilibria_schema, modes, modes_schema};
    let (es, ms) = (equilibria_schema(), modes_schema());
    for name in ["concepts/c9-pendulum", "concepts/c10-spring-bar", "lecture/ex9-5"] {
        let text = std::fs::read_to_string(repo().join(format!("www/scenes/{name}.json"))).expect("readable");
        let scene = rbkin_core::load(&text).expect("loads");
        let e = serde_json::to_value(equilibria(&scene.model).expect("equilibria")).expect("serializes");
        let p = problems_against(&es, &e);
        assert!(p.is_empty(), "{name}: the equilibria do not fit their schema:\n  {}", p.join("\n  "));
        let m = serde_json::to_value(modes(&scene.model, None).expect("modes")).expect("serializes");
        let p = problems_against(&ms, &m);
        assert!(p.is_empty(), "{name}: the modes do not fit their schema:\n  {}", p.join("\n  "));
        let mut bad = m.clone();
        bad["modes"][0]["kind"] = json!("wobble");
        assert!(!problems_against(&ms, &bad).is_empty(), "the modes schema is not vacuous");
    }
}

// ------------------------------------------------------------------ exercise files

#[test]
fn the_exercise_schema_file_is_up_to_date_and_the_shipped_families_fit_it() {
    let schema = rbkin_core::exercise::schema();
    let pretty = serde_json::to_string_pretty(&schema).expect("the schema serializes") + "\n";
    up_to_date("schema/exercise.schema.json", &pretty, "cargo run -p rbkin-cli -- schema --exercise > schema/exercise.schema.json");
    let files = files_in(&repo().join("www/exercises"));
    assert!(!files.is_empty(), "no exercise families");
    for f in &files {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(f).expect("readable")).expect("JSON");
        let p = problems_against(&schema, &v);
        assert!(p.is_empty(), "{} does not fit schema/exercise.schema.json:\n  {}", f.display(), p.join("\n  "));
        let mut bad = v.clone();
        bad["asked"][0]["direction"] = json!("sideways");
        assert!(!problems_against(&schema, &bad).is_empty(), "the exercise schema is not vacuous");
    }
}
