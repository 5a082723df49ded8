//! Bad scenes give the expected problems, each at its JSON path, all reported at once;
//! good scenes round-trip through their spec.
//!
//! Each case is data: a scene text and the list of `(path, part of the message)` the loader
//! must report. [`check`] demands exactly those problems: none missing, none extra.

use rbkin_core::{load, Problem};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// The problems of a scene that must not load.
fn problems(text: &str) -> Vec<Problem> {
    match load(text) {
        Ok(_) => panic!("the scene loaded, but it should not have:\n{text}"),
        Err(e) => {
            assert!(!e.problems.is_empty(), "an error without problems");
            // The error's text lists every problem.
            let shown = e.to_string();
            for p in &e.problems {
                assert!(shown.contains(&p.to_string()), "`{p}` is missing from the error text:\n{shown}");
            }
            e.problems
        }
    }
}

fn matches(p: &Problem, path: &str, part: &str) -> bool {
    p.path == path && p.message.contains(part)
}

/// `text` must fail to load with exactly the problems `expected` (path, part of message),
/// in any order.
#[track_caller]
fn check(text: &str, expected: &[(&str, &str)]) {
    let got = problems(text);
    let missing: Vec<String> = expected.iter().filter(|(p, m)| !got.iter().any(|g| matches(g, p, m))).map(|(p, m)| format!("{p}: …{m}…")).collect();
    let extra: Vec<String> = got.iter().filter(|g| !expected.iter().any(|(p, m)| matches(g, p, m))).map(|g| g.to_string()).collect();
    let all: Vec<String> = got.iter().map(|g| g.to_string()).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "problems differ\n  missing:\n    {}\n  unexpected:\n    {}\n  all reported:\n    {}",
        missing.join("\n    "),
        extra.join("\n    "),
        all.join("\n    ")
    );
}

/// The shared crank–rocker (crank AB = 1, coupler BC = √20, rocker CD = 3, ground AD = 4): it loads.
fn four_bar() -> Value {
    let mut v = rbkin_fixtures::crank_rocker();
    v.as_object_mut().expect("object").remove("duration");
    v
}

/// The four-bar, changed by `f`, as text.
fn with(f: impl FnOnce(&mut Value)) -> String {
    let mut v = four_bar();
    f(&mut v);
    serde_json::to_string_pretty(&v).expect("serializable")
}

#[test]
fn the_base_scene_loads() {
    let s = load(&with(|_| {})).expect("the base four-bar loads");
    assert_eq!(s.structure.dof, 0);
}

// ---------------------------------------------------------------- names and references

#[test]
fn unknown_body_in_a_joint() {
    check(&with(|v| v["joints"][1]["a"] = json!("crnk.B")), &[("$.joints[1].a", "unknown body `crnk`")]);
}

#[test]
fn unknown_point_in_a_joint() {
    check(&with(|v| v["joints"][1]["a"] = json!("crank.X")), &[("$.joints[1].a", "body `crank` has no point `X`")]);
    check(&with(|v| v["joints"][3]["b"] = json!("ground.Z")), &[("$.joints[3].b", "body `ground` has no point `Z`")]);
}

#[test]
fn unknown_point_lists_the_points_of_the_body() {
    check(&with(|v| v["joints"][1]["a"] = json!("crank.X")), &[("$.joints[1].a", "(its points: A, B)")]);
}

#[test]
fn reference_without_a_dot() {
    check(&with(|v| v["joints"][1]["a"] = json!("crank")), &[("$.joints[1].a", "not of the form \"body.point\"")]);
}

#[test]
fn unknown_references_everywhere_are_reported_together() {
    check(
        &with(|v| {
            v["joints"][0]["a"] = json!("ground.Z");
            v["joints"][1]["b"] = json!("coupl.B");
            v["drivers"][0]["target"]["body"] = json!("nobody");
            v["events"][0]["quantity"]["point"] = json!("rocker.Q");
        }),
        &[
            ("$.joints[0].a", "body `ground` has no point `Z`"),
            ("$.joints[1].b", "unknown body `coupl`"),
            ("$.drivers[0].target.body", "unknown moving body `nobody`"),
            ("$.events[0].quantity.point", "body `rocker` has no point `Q`"),
        ],
    );
}

#[test]
fn duplicate_body_names() {
    // The second `crank` hides `rocker`, so the references to `rocker` fail too.
    check(
        &with(|v| v["bodies"][2]["name"] = json!("crank")),
        &[
            ("$.bodies[2].name", "duplicate body name `crank`"),
            ("$.joints[2].b", "unknown body `rocker`"),
            ("$.joints[3].a", "unknown body `rocker`"),
            ("$.events[0].quantity.point", "unknown body `rocker`"),
        ],
    );
}

#[test]
fn a_body_may_not_be_called_ground() {
    check(
        &with(|v| v["bodies"][0]["name"] = json!("ground")),
        &[
            ("$.bodies[0].name", "`ground` is reserved"),
            ("$.joints[0].b", "unknown body `crank`"),
            ("$.joints[1].a", "unknown body `crank`"),
            ("$.drivers[0].target.body", "unknown moving body `crank`"),
        ],
    );
}

#[test]
fn a_dot_in_a_body_name() {
    check(
        &with(|v| v["bodies"][2]["name"] = json!("roc.ker")),
        &[
            ("$.bodies[2].name", "body name `roc.ker` contains a dot"),
            ("$.joints[2].b", "unknown body `rocker`"),
            ("$.joints[3].a", "unknown body `rocker`"),
            ("$.events[0].quantity.point", "unknown body `rocker`"),
        ],
    );
}

#[test]
fn a_dot_in_a_point_name_is_quoted_in_the_path() {
    check(&with(|v| v["bodies"][0]["points"]["B.1"] = json!([0, 2])), &[("$.bodies[0].points[\"B.1\"]", "point name `B.1` contains a dot")]);
}

#[test]
fn empty_and_overlong_names() {
    check(
        &with(|v| {
            v["ground"]["points"][""] = json!([1, 1]);
            v["bodies"][1]["points"]["P".repeat(65)] = json!([1, 1]);
            v["events"][0]["name"] = json!("");
        }),
        &[
            ("$.ground.points[\"\"]", "point name is empty"),
            (&format!("$.bodies[1].points.{}", "P".repeat(65)), "longer than 64 characters"),
            ("$.events[0].name", "event name is empty"),
        ],
    );
}

#[test]
fn duplicate_joint_and_event_names() {
    check(
        &with(|v| {
            v["joints"][1]["name"] = json!("A");
            let e = v["events"][0].clone();
            v["events"].as_array_mut().expect("events").push(e);
        }),
        &[("$.joints[1].name", "duplicate joint or driver name `A`"), ("$.events[1].name", "duplicate event name `rocker_at`")],
    );
}

#[test]
fn a_joint_needs_two_bodies() {
    check(&with(|v| v["joints"][1]["b"] = json!("crank.A")), &[("$.joints[1]", "both ends are on body `crank`")]);
}

#[test]
fn driver_targets_must_exist_and_fit() {
    check(
        &with(|v| v["drivers"][0]["target"] = json!({ "type": "slider_distance", "joint": "A" })),
        &[("$.drivers[0].target.joint", "joint `A` is not a slider or pin-in-slot")],
    );
    check(&with(|v| v["drivers"][0]["target"] = json!({ "type": "relative_angle", "joint": "Q" })), &[("$.drivers[0].target.joint", "unknown joint `Q`")]);
    check(
        &with(|v| v["drivers"][0]["target"] = json!({ "type": "point", "point": "ground.A", "axis": "x" })),
        &[("$.drivers[0].target.point", "a ground point cannot be driven")],
    );
    check(
        &with(|v| v["drivers"][0]["target"] = json!({ "type": "point", "point": "crank.B", "axis": "x", "direction": [1, 0] })),
        &[("$.drivers[0].target", "exactly one of `axis` and `direction`")],
    );
    check(
        &with(|v| v["drivers"][0]["target"] = json!({ "type": "point", "point": "crank.B", "direction": [0, 0] })),
        &[("$.drivers[0].target.direction", "direction must not be zero")],
    );
}

// ---------------------------------------------------------------- shape of the file

#[test]
fn missing_fields() {
    check(&with(|v| drop(v["joints"][1].as_object_mut().map(|o| o.remove("a")))), &[("$.joints[1]", "missing field `a`")]);
    check(&with(|v| drop(v.as_object_mut().map(|o| o.remove("bodies")))), &[("$.bodies", "missing field `bodies`")]);
    check(&with(|v| drop(v["bodies"][0].as_object_mut().map(|o| o.remove("name")))), &[("$.bodies[0]", "missing field `name`")]);
    check(&with(|v| drop(v["joints"][2].as_object_mut().map(|o| o.remove("type")))), &[("$.joints[2]", "missing field `type`")]);
    check(&with(|v| drop(v["drivers"][0]["law"].as_object_mut().map(|o| o.remove("rate")))), &[("$.drivers[0].law", "missing field `rate`")]);
}

#[test]
fn unknown_field_at_the_top_level() {
    check(&with(|v| v["colour"] = json!("red")), &[("$.colour", "unknown field `colour`")]);
    // A key that is not an identifier is quoted.
    check(&with(|v| v["my key"] = json!(1)), &[("$[\"my key\"]", "unknown field `my key`")]);
}

#[test]
fn unknown_field_in_a_body() {
    check(&with(|v| v["bodies"][1]["colour"] = json!("red")), &[("$.bodies[1].colour", "unknown field `colour`")]);
}

#[test]
fn unknown_field_in_the_ground_and_its_lines() {
    check(&with(|v| v["ground"]["pts"] = json!({})), &[("$.ground.pts", "unknown field `pts`")]);
    check(&with(|v| v["ground"]["lines"] = json!({ "g": { "through": [0, 0], "direction": [1, 0], "x": 1 } })), &[("$.ground.lines.g.x", "unknown field `x`")]);
}

/// Inside a tagged object (a joint, a driver's target or law, a shape, an event's
/// quantity) a problem is located at the field, not at the object. (serde's own tagged
/// enums buffer the object, so `serde_path_to_error` lost the inner path; the scene enums
/// are read through `rbkin_core::tagged` instead.)
#[test]
fn problems_inside_a_tagged_object_have_the_fields_path() {
    check(&with(|v| v["joints"][2]["speed"] = json!(1)), &[("$.joints[2].speed", "unknown field `speed`")]);
    check(&with(|v| v["drivers"][0]["law"]["speed"] = json!(1)), &[("$.drivers[0].law.speed", "unknown field `speed`")]);
    check(
        &with(|v| v["bodies"][0]["shapes"] = json!([{ "type": "disk", "center": "A", "radius": 1, "r": 2 }])),
        &[("$.bodies[0].shapes[0].r", "unknown field `r`")],
    );
    check(&with(|v| v["joints"][1]["a"] = json!(5)), &[("$.joints[1].a", "invalid type: integer `5`")]);
    check(&with(|v| v["drivers"][0]["law"]["rate"] = json!("fast")), &[("$.drivers[0].law.rate", "invalid type: string \"fast\"")]);
    check(&with(|v| v["events"][0]["quantity"]["axis"] = json!("z")), &[("$.events[0].quantity.axis", "unknown variant `z`")]);
}

/// Problems deeper inside tagged objects, and inside tagged objects nested in others,
/// have their full path too (the loader used to guess one field of the outer object and
/// reported these at the object).
#[test]
fn problems_deep_inside_tagged_objects_have_their_full_path() {
    let rolling = json!({ "type": "rolling", "wheel": { "center": "crank.B", "radius": "big" }, "line": "ground.g" });
    check(&with(|v| v["joints"][1] = rolling.clone()), &[("$.joints[1].wheel.radius", "invalid type: string \"big\"")]);
    check(
        &with(|v| v["bodies"][0]["shapes"] = json!([{ "type": "bar", "points": ["A", 5] }])),
        &[("$.bodies[0].shapes[0].points[1]", "invalid type: integer `5`, expected a point name or [x, y]")],
    );
    check(
        &with(|v| v["bodies"][0]["shapes"] = json!([{ "type": "disk", "center": [1, "x"], "radius": 1 }])),
        &[("$.bodies[0].shapes[0].center[1]", "invalid type: string \"x\"")],
    );
    let parts = |second: Value| json!({ "type": "composite", "parts": [{ "type": "rod", "mass": 1, "length": 1 }, second] });
    check(
        &with(|v| v["bodies"][0]["mass_properties"] = parts(json!({ "type": "disk", "mass": "heavy", "radius": 1 }))),
        &[("$.bodies[0].mass_properties.parts[1].mass", "invalid type: string \"heavy\"")],
    );
    check(
        &with(|v| v["bodies"][0]["mass_properties"] = parts(json!({ "type": "cube", "mass": 1 }))),
        &[("$.bodies[0].mass_properties.parts[1].type", "unknown variant `cube`")],
    );
    check(
        &with(|v| v["loads"] = json!([{ "type": "couple", "body": "crank", "moment": 1, "scale": { "type": "rate", "rate": "x" } }])),
        &[("$.loads[0].scale.rate", "invalid type: string \"x\"")],
    );
    check(&with(|v| v["joints"][1] = json!(5)), &[("$.joints[1]", "invalid type: integer `5`, expected an object with a \"type\"")]);
}

#[test]
fn unknown_variants() {
    check(&with(|v| v["joints"][1]["type"] = json!("hinge")), &[("$.joints[1].type", "unknown variant `hinge`")]);
    check(&with(|v| v["drivers"][0]["law"]["type"] = json!("linear")), &[("$.drivers[0].law.type", "unknown variant `linear`")]);
    check(&with(|v| v["units"] = json!({ "length": "inch" })), &[("$.units.length", "unknown variant `inch`")]);
}

#[test]
fn wrong_types() {
    check(&with(|v| v["bodies"][0]["points"]["B"] = json!(["0", 1])), &[("$.bodies[0].points.B[0]", "invalid type: string \"0\"")]);
    check(&with(|v| v["title"] = json!(5)), &[("$.title", "expected a string")]);
    check(&with(|v| v["bodies"] = json!({})), &[("$.bodies", "expected an array")]);
    check(&with(|v| v["joints"] = json!("none")), &[("$.joints", "expected an array")]);
}

#[test]
fn a_point_has_two_coordinates() {
    check(&with(|v| v["bodies"][0]["points"]["B"] = json!([0, 1, 2])), &[("$.bodies[0].points.B", "invalid length 3")]);
    check(&with(|v| v["bodies"][0]["points"]["B"] = json!([0])), &[("$.bodies[0].points.B", "invalid length 1")]);
}

#[test]
fn parse_problems_in_every_section_are_reported_together() {
    check(
        &with(|v| {
            v["colour"] = json!(1);
            v["title"] = json!(5);
            v["bodies"][0]["colour"] = json!(1);
            v["joints"][0].as_object_mut().map(|o| o.remove("a"));
            v["drivers"][0]["law"]["type"] = json!("linear");
            v["events"][0]["quantity"]["axis"] = json!("z");
        }),
        &[
            ("$.colour", "unknown field `colour`"),
            ("$.title", "expected a string"),
            ("$.bodies[0].colour", "unknown field `colour`"),
            ("$.joints[0]", "missing field `a`"),
            ("$.drivers[0].law.type", "unknown variant `linear`"),
            // (at the quantity, not at `axis`: see unknown_field_in_a_tagged_object_has_the_fields_path)
            ("$.events[0].quantity.axis", "unknown variant `z`"),
        ],
    );
}

#[test]
fn wrong_format_and_version() {
    check(
        &with(|v| {
            v["format"] = json!("rbkin");
            v["version"] = json!(2);
        }),
        &[("$.format", "expected \"rbkin-scene\", found \"rbkin\""), ("$.version", "version 2 is not supported")],
    );
    check(
        &with(|v| {
            let o = v.as_object_mut().expect("object");
            o.remove("format");
            o.remove("version");
        }),
        &[("$.format", "missing field `format`"), ("$.version", "missing or non-integer `version`")],
    );
    check(&with(|v| v["version"] = json!("1")), &[("$.version", "non-integer `version`")]);
    check(&with(|v| v["version"] = json!(1.5)), &[("$.version", "non-integer `version`")]);
    check(&with(|v| v["format"] = json!(7)), &[("$.format", "missing field `format`")]);
}

#[test]
fn the_top_level_is_an_object() {
    for text in ["[1, 2]", "\"scene\"", "42", "null", "true", "[]"] {
        check(text, &[("$", "a scene is a JSON object")]);
    }
}

#[test]
fn text_that_is_not_json() {
    check("", &[("$", "not valid JSON")]);
    check("{\"format\": \"rbkin-scene\",", &[("$", "not valid JSON: EOF while parsing")]);
    check("{'format': 1}", &[("$", "not valid JSON")]);
    check("{} {}", &[("$", "not valid JSON: trailing characters")]);
}

#[test]
fn duplicate_keys_in_objects() {
    let base = with(|_| {});
    let twice = |from: &str, to: &str| {
        assert!(base.contains(from), "{from}");
        base.replacen(from, to, 1)
    };
    check(&twice("\"title\": \"Four-bar\"", "\"title\": \"Four-bar\", \"title\": \"x\""), &[("$.title", "duplicate key `title`")]);
    // Two points named B: the second must not silently win.
    let pretty_b = "\"B\": [\n          0,\n          1\n        ]";
    check(&twice(pretty_b, &format!("{pretty_b}, \"B\": [0, 2]")), &[("$.bodies[0].points.B", "duplicate key `B`")]);
    check(&twice("\"name\": \"coupler\"", "\"name\": \"coupler\", \"name\": \"rocker\""), &[("$.bodies[1].name", "duplicate key `name`")]);
}

#[test]
fn duplicate_keys_and_other_problems_are_reported_together() {
    let text = with(|v| v["colour"] = json!(1)).replacen("\"title\": \"Four-bar\"", "\"title\": \"a\", \"title\": \"b\"", 1);
    check(&text, &[("$.title", "duplicate key `title`"), ("$.colour", "unknown field `colour`")]);
}

// ---------------------------------------------------------------- values

#[test]
fn non_finite_numbers_are_rejected() {
    // 1e999 overflows f64: JSON has no NaN or infinity, and the parser refuses the number.
    let base = with(|_| {});
    for bad in ["1e999", "-1e999"] {
        let text = base.replacen("\"rate\": 2", &format!("\"rate\": {bad}"), 1);
        check(&text, &[("$", "number out of range")]);
    }
    check(&base.replacen("\"rate\": 2", "\"rate\": NaN", 1), &[("$", "not valid JSON")]);
    check(&base.replacen("\"rate\": 2", "\"rate\": Infinity", 1), &[("$", "not valid JSON")]);
}

#[test]
fn negative_and_zero_radii() {
    check(
        &with(|v| v["bodies"][0]["shapes"] = json!([{ "type": "disk", "center": "A", "radius": -1 }])),
        &[("$.bodies[0].shapes[0].radius", "radius must be positive (found -1)")],
    );
    check(
        &with(|v| {
            v["joints"].as_array_mut().expect("joints").push(json!({
                "type": "rolling",
                "wheel": { "center": "crank.B", "radius": -1 },
                "circle": { "center": "ground.A", "radius": 0 }
            }))
        }),
        &[("$.joints[4].wheel.radius", "radius must be positive (found -1)"), ("$.joints[4].circle.radius", "radius must be positive (found 0)")],
    );
}

#[test]
fn zero_line_direction() {
    check(
        &with(|v| v["ground"]["lines"] = json!({ "g": { "through": [0, 0], "direction": [0, 0] } })),
        &[("$.ground.lines.g.direction", "direction must not be zero")],
    );
    check(
        &with(|v| v["bodies"][1]["lines"] = json!({ "slot": { "through": "B", "direction": [0, 1e-300] } })),
        &[("$.bodies[1].lines.slot.direction", "direction must not be zero")],
    );
}

#[test]
fn line_through_an_unknown_point() {
    check(
        &with(|v| v["bodies"][1]["lines"] = json!({ "slot": { "through": "Q", "direction": [1, 0] } })),
        &[("$.bodies[1].lines.slot.through", "body `coupler` has no point `Q`")],
    );
}

#[test]
fn impossible_values_are_reported_together() {
    check(
        &with(|v| {
            v["bodies"][1]["points"]["C"] = json!([1e7, 0]);
            v["duration"] = json!(-1);
            v["bodies"][0]["mass"] = json!(1);
            v["bodies"][2]["position"] = json!([4, 1.5]);
            v["bodies"][2]["mass"] = json!(-2);
            v["bodies"][2]["gyration"] = json!(0.1);
            v["bodies"][2]["inertia"] = json!(0.1);
        }),
        &[
            ("$.bodies[1].points.C", "coordinates beyond 1000000 m"),
            ("$.duration", "duration must be positive (found -1)"),
            ("$.bodies[0].position", "a body with a mass needs `position`"),
            ("$.bodies[2].mass", "mass must not be negative"),
            ("$.bodies[2].gyration", "not both"),
        ],
    );
}

#[test]
fn rolling_needs_exactly_one_track() {
    check(
        &with(|v| {
            v["joints"].as_array_mut().expect("joints").push(json!({
                "type": "rolling",
                "wheel": { "center": "crank.B", "radius": 1 }
            }))
        }),
        &[("$.joints[4]", "exactly one of `line` and `circle`")],
    );
}

#[test]
fn gear_circles_must_not_share_a_centre() {
    check(
        &with(|v| {
            v["joints"].as_array_mut().expect("joints").push(json!({
                "type": "gear", "a": { "center": "crank.A", "radius": 1 }, "b": { "center": "ground.A", "radius": 1 }
            }))
        }),
        &[("$.joints[4]", "centres coincide")],
    );
}

#[test]
fn polynomial_coefficient_counts() {
    check(
        &with(|v| v["drivers"][0]["law"] = json!({ "type": "polynomial", "coefficients": vec![1; 17] })),
        &[("$.drivers[0].law.coefficients", "more than 16 coefficients")],
    );
    check(
        &with(|v| v["drivers"][0]["law"] = json!({ "type": "polynomial", "coefficients": [] })),
        &[("$.drivers[0].law.coefficients", "at least one coefficient")],
    );
}

#[test]
fn a_scene_needs_a_moving_body() {
    check(&json!({ "format": "rbkin-scene", "version": 1, "bodies": [] }).to_string(), &[("$.bodies", "at least one moving body")]);
    check(
        &json!({ "format": "rbkin-scene", "version": 1, "bodies": [{ "name": "lonely" }] }).to_string(),
        &[("$.bodies[0]", "needs a `position` or at least one point")],
    );
}

// ---------------------------------------------------------------- the mechanism

#[test]
fn a_pin_whose_points_cannot_meet() {
    // A rigid 3 m link pinned at both ends to ground points 4 m apart.
    let text = json!({
        "format": "rbkin-scene", "version": 1,
        "ground": { "points": { "P": [0, 0], "Q": [4, 0] } },
        "bodies": [{ "name": "link", "points": { "P": [0, 0], "Q": [3, 0] } }],
        "joints": [
            { "type": "pin", "name": "P", "a": "link.P", "b": "ground.P" },
            { "type": "pin", "name": "Q", "a": "link.Q", "b": "ground.Q" }
        ]
    })
    .to_string();
    check(&text, &[("$.joints", "cannot be assembled as drawn")]);
}

#[test]
fn a_four_bar_that_cannot_close() {
    // Ground 40 m long: crank 1 + coupler 4.5 + rocker 3 cannot span it.
    check(&with(|v| v["ground"]["points"]["D"] = json!([40, 0])), &[("$.joints", "cannot be assembled as drawn")]);
}

#[test]
fn a_pin_drawn_one_metre_apart_is_closed_when_the_links_can_reach() {
    // Not an error: the loader assembles the drawn pose (the rocker swings to meet C).
    let s = load(&with(|v| v["bodies"][2]["points"]["C"] = json!([5, 3]))).expect("assembles");
    assert_eq!(s.structure.dof, 0);
}

#[test]
fn two_drivers_on_the_same_crank() {
    check(
        &with(|v| {
            v["drivers"].as_array_mut().expect("drivers").push(json!({
                "name": "motor2", "target": { "type": "angle", "body": "crank" }, "law": { "type": "rate", "rate": 3 }
            }))
        }),
        &[("$.drivers", "1 driver equation(s) contradict")],
    );
}

#[test]
fn a_driver_on_a_fixed_coordinate() {
    // The crank pin A is fixed: driving its x fights the joint.
    check(
        &with(|v| {
            v["drivers"].as_array_mut().expect("drivers").push(json!({
                "name": "hold", "target": { "type": "point", "point": "crank.A", "axis": "x" }, "law": { "type": "constant" }
            }))
        }),
        &[("$.drivers", "contradict")],
    );
}

// ---------------------------------------------------------------- limits

#[test]
fn a_file_over_4_mib() {
    let limit = 4 << 20;
    let text = with(|v| v["description"] = json!("x".repeat(limit)));
    assert!(text.len() > limit);
    check(&text, &[("$", &format!("the limit is {limit} bytes"))]);
    // Just under the limit it loads.
    let fits = with(|v| v["description"] = json!("x".repeat(limit - 2000)));
    assert!(fits.len() <= limit, "{}", fits.len());
    load(&fits).expect("a file just under the limit loads");
}

#[test]
fn too_many_bodies() {
    let bodies: Vec<Value> = (0..501).map(|i| json!({ "name": format!("b{i}"), "position": [0, 0] })).collect();
    check(&with(|v| v["bodies"] = Value::Array(bodies)), &[("$.bodies", "501 entries; the limit is 500")]);
}

#[test]
fn too_many_points_events_and_joints() {
    check(
        &with(|v| {
            for i in 0..255 {
                v["bodies"][1]["points"][format!("P{i}")] = json!([0, i]);
            }
        }),
        &[("$.bodies[1]", "more than 256 points")],
    );
    let shapes: Vec<Value> = (0..257).map(|_| json!({ "type": "disk", "center": "B", "radius": 1 })).collect();
    check(&with(|v| v["bodies"][1]["shapes"] = Value::Array(shapes)), &[("$.bodies[1]", "more than 256 points or shapes")]);
    let events: Vec<Value> = (0..65).map(|i| json!({ "name": format!("e{i}"), "quantity": { "type": "time" } })).collect();
    check(&with(|v| v["events"] = Value::Array(events)), &[("$.events", "65 entries; the limit is 64")]);
    let joints: Vec<Value> = (0..2001).map(|_| json!({ "type": "pin", "a": "crank.A", "b": "ground.A" })).collect();
    check(&with(|v| v["joints"] = Value::Array(joints)), &[("$.joints", "2001 entries; the limit is 2000")]);
}

// ---------------------------------------------------------------- messages

/// BUG (message): the list of bodies in "unknown body" names the ground twice
/// (`bodies: ground, ground, crank, …`). Fails until fixed.
#[test]
fn unknown_body_message_lists_each_body_once() {
    let ps = problems(&with(|v| v["joints"][1]["a"] = json!("crnk.B")));
    assert_eq!(ps.len(), 1, "{ps:?}");
    assert!(ps[0].message.contains("(bodies: ground, crank, coupler, rocker)"), "{}", ps[0]);
}

/// A number out of range is named readably: 1e300 is not written out in 301 digits.
#[test]
fn out_of_range_numbers_are_reported_readably() {
    let text = with(|v| {
        v["bodies"][1]["points"]["C"] = json!([1e300, 3]);
        v["drivers"][0]["law"]["rate"] = json!(1.7976931348623157e308);
        v["ground"]["lines"] = json!({ "g": { "through": [0, 0], "direction": [1e300, 0] } });
    });
    let ps = problems(&text);
    for p in &ps {
        assert!(p.message.len() < 200, "an unreadable message ({} characters): {p}", p.message.len());
    }
    for at in ["$.bodies[1].points.C", "$.drivers[0].law.rate", "$.ground.lines.g.direction"] {
        assert!(ps.iter().any(|p| p.path.starts_with(at)), "nothing at {at}: {ps:?}");
    }
}

// ---------------------------------------------------------------- round trip

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every scene file we have: the lecture's and this crate's test scenes.
fn scene_files() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in [repo().join("www/scenes/lecture"), Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes")] {
        let Ok(rd) = std::fs::read_dir(&dir) else { continue };
        for e in rd.flatten() {
            if e.path().extension().is_some_and(|x| x == "json") {
                out.push(e.path());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn valid_scenes_round_trip_through_their_spec() {
    let files = scene_files();
    assert!(files.len() >= 4, "{files:?}");
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable");
        let a = load(&text).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for again in [serde_json::to_string(&a.spec), serde_json::to_string_pretty(&a.spec)] {
            let again = again.expect("the spec serializes");
            let b = load(&again).unwrap_or_else(|e| panic!("{} does not load again: {e}\n{again}", f.display()));
            let name = f.display();
            assert_eq!(a.spec, b.spec, "{name}: spec");
            assert_eq!(a.model.title, b.model.title, "{name}: title");
            assert_eq!(a.model.bodies, b.model.bodies, "{name}: bodies");
            assert_eq!(a.model.constraints, b.model.constraints, "{name}: constraints");
            assert_eq!(a.model.q0, b.model.q0, "{name}: q0");
            assert_eq!(a.model.qd0, b.model.qd0, "{name}: qd0");
            assert_eq!(a.model.gravity, b.model.gravity, "{name}: gravity");
            assert_eq!(a.model.duration, b.model.duration, "{name}: duration");
            assert_eq!(a.model.events, b.model.events, "{name}: events");
            assert_eq!(a.structure, b.structure, "{name}: structure");
            // And the serialized spec is a fixed point.
            assert_eq!(serde_json::to_string(&b.spec).ok(), serde_json::to_string(&a.spec).ok(), "{name}: spec text");
        }
    }
}
