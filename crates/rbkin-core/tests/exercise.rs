//! Exercise families (`rbkin_core::exercise`): validation with JSON paths, the seeded
//! generator, units, and the slips the checker names. The expected values of the shipped
//! families are read independently from `Scene::analyze` of each variant's scene.

use indexmap::IndexMap;
use rbkin_core::exercise::{
    self, check_answer, read_answer, round_sig, score_point, score_prediction, unit, Closeness, Dimension, Exercise, Slip, SplitMix64, Variant,
};
use serde_json::{json, Value};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenes(name: &str) -> Result<String, String> {
    std::fs::read_to_string(repo().join("www/scenes").join(name)).map_err(|e| e.to_string())
}

/// The four-bar of Example 8.3 inline (lengths in cm; crank AB at `/drivers/0/law/rate`).
fn fourbar() -> Value {
    serde_json::from_str(&scenes("lecture/ex8-3.json").expect("ex8-3 reads")).expect("JSON")
}

fn family() -> Value {
    json!({
        "format": "rbkin-exercise", "version": 1, "title": "four-bar",
        "scene": fourbar(),
        "parameters": [
            { "name": "w", "pointer": "/drivers/0/law/rate", "range": [1, 6], "unit": "rad/s" },
            { "name": "e", "pointer": ["/ground/points/E/0", "/bodies/2/points/E/0"], "range": [5, 12], "step": 0.5, "unit": "cm" }
        ],
        "at": { "t": 0 },
        "given": "AB turns at {w}; E is {e} right of B.",
        "asked": [
            { "name": "wBD", "label": "ω_BD", "path": "bodies/BD/omega", "unit": "rad/s", "direction": "sign" },
            { "name": "wDE", "path": "bodies/DE/omega", "unit": "rad/s" },
            { "name": "vD", "path": "points/BD.D/velocity/norm", "unit": "m/s" },
            { "name": "vDvec", "path": "points/BD.D/velocity", "unit": "m/s", "direction": "components" }
        ],
        "predict": [{ "name": "icBD", "kind": "ic", "body": "BD" }]
    })
}

fn load(v: &Value) -> Result<Exercise, rbkin_core::SceneError> {
    Exercise::load(&v.to_string(), &scenes)
}

/// The variant at the lecture's numbers: ω_AB = 3 rad/s, E 8 cm right of B. The lecture's
/// answers: ω_BD = 1.5 rad/s CW, ω_DE = 3.75 rad/s CW, v_D = 0.375 m/s, v_D = (−0.225, 0.3).
fn lecture_variant() -> Variant {
    let ex = load(&family()).expect("the family loads");
    let values: IndexMap<String, f64> = [("w".to_string(), 3.0), ("e".to_string(), 8.0)].into_iter().collect();
    ex.try_values(&values).expect("the lecture's variant qualifies")
}

fn problems(v: &Value) -> Vec<String> {
    match load(v) {
        Ok(_) => panic!("accepted: {v}"),
        Err(e) => e.problems.iter().map(|p| p.to_string()).collect(),
    }
}

fn expect_problem(edit: impl Fn(&mut Value), path: &str, words: &str) {
    let mut v = family();
    edit(&mut v);
    let p = problems(&v);
    assert!(p.iter().any(|m| m.starts_with(&format!("{path}: ")) && m.contains(words)), "expected `{path}: …{words}…`, got {p:#?}");
}

#[test]
fn a_valid_family_loads_and_its_lecture_variant_has_the_lectures_answers() {
    let v = lecture_variant();
    let get = |n: &str| v.answer(n).expect("asked").value;
    assert!((get("wBD") + 1.5).abs() < 1e-9, "{}", get("wBD"));
    assert!((get("wDE") + 3.75).abs() < 1e-9);
    assert!((get("vD") - 0.375).abs() < 1e-9);
    let vec = v.answer("vDvec").and_then(|a| a.vector).expect("a vector");
    assert!((vec[0] + 0.225).abs() < 1e-9 && (vec[1] - 0.3).abs() < 1e-9, "{vec:?}");
    assert_eq!(v.given, "AB turns at 3 rad/s; E is 8 cm right of B.");
    assert_eq!(v.scene.pointer("/bodies/2/points/E/0"), Some(&json!(8.0)));
}

#[test]
fn validation_errors_carry_json_paths() {
    expect_problem(|v| v["parameters"][0]["colour"] = json!(1), "$.parameters[0].colour", "unknown field");
    expect_problem(|v| v["format"] = json!("rbkin-scene"), "$.format", "rbkin-exercise");
    expect_problem(|v| v["parameters"][0]["pointer"] = json!("/drivers/0/law/speed"), "$.parameters[0].pointer", "does not exist");
    expect_problem(|v| v["parameters"][1]["pointer"][1] = json!("/bodies/2/points/E/1"), "$.parameters[1].pointer[1]", "one value");
    expect_problem(|v| v["parameters"][0]["range"] = json!([6, 1]), "$.parameters[0].range", "not a range");
    expect_problem(|v| v["parameters"][0]["step"] = json!(-1), "$.parameters[0].step", "not a step");
    expect_problem(|v| v["parameters"][0]["values"] = json!([1, 2]), "$.parameters[0]", "not both");
    expect_problem(|v| v["parameters"][1]["name"] = json!("w"), "$.parameters[1].name", "second parameter");
    expect_problem(|v| v["constraints"] = json!([{ "less": ["w", "q"] }]), "$.constraints[0].less[1]", "no parameter named `q`");
    expect_problem(|v| v["asked"][0]["path"] = json!("bodies/XY/omega"), "$.asked[0].path", "`XY`");
    expect_problem(|v| v["asked"][1]["unit"] = json!("m/s"), "$.asked[1].unit", "angular velocity");
    expect_problem(|v| v["asked"][2]["unit"] = json!("cm/s"), "$.asked[2].unit", "not the SI unit");
    expect_problem(|v| v["asked"][2]["unit"] = json!("furlong"), "$.asked[2].unit", "unknown unit");
    expect_problem(|v| v["asked"][2]["direction"] = json!("sign"), "$.asked[2].direction", "rotations");
    expect_problem(|v| v["asked"][3]["path"] = json!("bodies/BD/omega"), "$.asked[3].path", "vector");
    expect_problem(|v| v["asked"][0]["tolerance"] = json!({ "relative": -1 }), "$.asked[0].tolerance.relative", "not a tolerance");
    expect_problem(|v| v["at"] = json!({ "t": 0, "event": "x" }), "$.at", "one of the two");
    expect_problem(|v| v["predict"][0]["body"] = json!("XY"), "$.predict[0].body", "`BD`");
    expect_problem(|v| v["predict"][0]["body"] = json!("ground"), "$.predict[0].body", "no body named `ground`");
    expect_problem(|v| v["predict"][0]["kind"] = json!("arrow"), "$.predict[0].kind", "unknown variant");
    expect_problem(|v| v["predict"][0]["tolerance"] = json!(2), "$.predict[0].tolerance", "not a tolerance");
    expect_problem(
        |v| v["predict"].as_array_mut().expect("a list").push(json!({ "name": "icBD", "kind": "ic", "body": "DE" })),
        "$.predict[1].name",
        "a name of its own",
    );
    expect_problem(|v| v["at"] = json!({ "event": "nothing" }), "$.at", "nothing");
    expect_problem(|v| v["scene"]["bodies"][0]["points"]["B"] = json!("here"), "$.scene.bodies[0].points.B", "invalid type");
    expect_problem(|v| drop(v.as_object_mut().map(|o| o.remove("scene"))), "$", "missing the scene");
    expect_problem(|v| v["scene_file"] = json!("lecture/ex8-3.json"), "$", "not both");
    let mut v = family();
    drop(v.as_object_mut().map(|o| o.remove("scene")));
    v["scene_file"] = json!("lecture/no-such.json");
    assert!(problems(&v).iter().any(|p| p.starts_with("$.scene_file: cannot read lecture/no-such.json")));
    v["scene_file"] = json!("lecture/ex8-3.json");
    assert!(load(&v).is_ok());
}

#[test]
fn splitmix64_is_the_published_generator() {
    // The reference stream of SplitMix64 seeded with 0 (Vigna's splitmix64.c).
    let mut r = SplitMix64::new(0);
    assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
    assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    assert_eq!(r.next_u64(), 0x06C4_5D18_8009_454F);
    let mut r = SplitMix64::new(42);
    for _ in 0..1000 {
        let x = r.next_f64();
        assert!((0.0..1.0).contains(&x));
        assert!(r.below(7) < 7);
    }
}

#[test]
fn rounding_to_significant_figures() {
    assert_eq!(round_sig(4.56789, 3), 4.57);
    assert_eq!(round_sig(0.0123456, 3), 0.0123);
    assert_eq!(round_sig(-98765.4, 3), -98800.0);
    assert_eq!(round_sig(9.996, 3), 10.0);
    assert_eq!(round_sig(1.0, 3), 1.0);
    assert_eq!(round_sig(0.1 + 0.2, 12), 0.3);
}

#[test]
fn the_same_seed_gives_the_same_variant_and_seeds_differ() {
    let ex = load(&family()).expect("loads");
    let a = ex.variant(12345).expect("a variant");
    let b = ex.variant(12345).expect("a variant");
    assert_eq!(a, b);
    assert_eq!(serde_json::to_string(&a).expect("JSON"), serde_json::to_string(&b).expect("JSON"));
    let distinct: std::collections::HashSet<String> = (0..20).map(|s| format!("{:?}", ex.variant(s).expect("a variant").values)).collect();
    assert!(distinct.len() >= 15, "{distinct:?}");
    // Values sit on the step, or at three significant figures, inside their ranges.
    for s in 0..50 {
        let v = ex.variant(s).expect("a variant");
        let (w, e) = (v.values["w"], v.values["e"]);
        assert!((1.0..=6.0).contains(&w) && round_sig(w, 3) == w, "{w}");
        assert!((5.0..=12.0).contains(&e) && (e * 2.0).fract() == 0.0, "{e}");
    }
}

#[test]
fn constraints_between_parameters_hold_in_every_variant() {
    let mut f = family();
    f["parameters"][0]["range"] = json!([4, 10]);
    f["constraints"] = json!([{ "less": ["w", "e"] }]);
    let ex = load(&f).expect("loads");
    for s in 0..30 {
        let v = ex.variant(s).expect("a variant");
        assert!(v.values["w"] < v.values["e"], "{:?}", v.values);
    }
}

#[test]
fn no_variant_qualifies_when_an_answer_is_always_zero() {
    let mut f = family();
    f["asked"] = json!([{ "name": "aAB", "path": "bodies/AB/alpha", "unit": "rad/s^2" }]);
    let e = load(&f).expect("loads").variant(1).expect_err("the crank's α is zero in every variant");
    assert_eq!(e.tries, exercise::MAX_TRIES);
    assert!(e.to_string().contains("zero or negligible"), "{e}");
}

#[test]
fn variants_near_a_limit_position_are_rejected() {
    // E straight above D makes BD and DE collinear: a limit position; E just off it is
    // near one (the answers change fast with t).
    let ex = load(&family()).expect("loads");
    let at = |e: f64| {
        let values: IndexMap<String, f64> = [("w".to_string(), 3.0), ("e".to_string(), e)].into_iter().collect();
        ex.try_values(&values).expect_err("near collinear links")
    };
    for e in [0.0, 0.001, 0.01] {
        let (why, detail) = at(e);
        eprintln!("{e}: {why}: {detail}");
    }
    let (why, detail) = at(0.01);
    assert!(why.contains("limit position"), "{why}: {detail}");
}

#[test]
fn every_unit_has_its_si_factor() {
    use Dimension::*;
    let rpm = 2.0 * PI / 60.0;
    let table: &[(&str, Dimension, f64)] = &[
        ("m", Length, 1.0),
        ("cm", Length, 0.01),
        ("mm", Length, 0.001),
        ("rad", Angle, 1.0),
        ("deg", Angle, PI / 180.0),
        ("°", Angle, PI / 180.0),
        ("m/s", Velocity, 1.0),
        ("cm/s", Velocity, 0.01),
        ("mm/s", Velocity, 0.001),
        ("km/h", Velocity, 1.0 / 3.6),
        ("rad/s", AngularVelocity, 1.0),
        ("rpm", AngularVelocity, rpm),
        ("rev/min", AngularVelocity, rpm),
        ("rev/s", AngularVelocity, 2.0 * PI),
        ("deg/s", AngularVelocity, PI / 180.0),
        ("m/s²", Acceleration, 1.0),
        ("m/s^2", Acceleration, 1.0),
        ("m/s2", Acceleration, 1.0),
        ("cm/s²", Acceleration, 0.01),
        ("rad/s²", AngularAcceleration, 1.0),
        ("deg/s^2", AngularAcceleration, PI / 180.0),
        ("N", Force, 1.0),
        ("kN", Force, 1000.0),
        ("N·m", Moment, 1.0),
        ("N*m", Moment, 1.0),
        ("Nm", Moment, 1.0),
        ("N m", Moment, 1.0),
        ("J", Energy, 1.0),
        ("kJ", Energy, 1000.0),
        ("kg·m²", Inertia, 1.0),
        ("kg*m^2", Inertia, 1.0),
    ];
    for &(u, d, f) in table {
        let (dd, ff) = unit(u).unwrap_or_else(|| panic!("`{u}` is not known"));
        assert_eq!(dd, d, "{u}");
        assert!((ff - f).abs() <= 1e-15 * f, "{u}: {ff} ≠ {f}");
    }
    for u in ["furlong", "m/h/s", "", "rads"] {
        assert!(unit(u).is_none(), "`{u}` is accepted");
    }
}

#[test]
fn answers_are_read_with_their_units_and_senses() {
    let r = read_answer("1.5 rad/s CW").expect("reads");
    assert_eq!((r.numbers, r.unit.as_deref(), r.sense), (vec![1.5], Some("rad/s"), Some(-1.0)));
    let r = read_answer("counterclockwise 2e-1 rad/s²").expect("reads");
    assert_eq!((r.numbers, r.unit.as_deref(), r.sense), (vec![0.2], Some("rad/s²"), Some(1.0)));
    let r = read_answer("(−0.225, 0.3) m/s").expect("reads");
    assert_eq!((r.numbers, r.unit.as_deref()), (vec![-0.225, 0.3], Some("m/s")));
    let r = read_answer("-22.5 cm/s, 30 cm/s").expect("reads");
    assert_eq!((r.numbers, r.unit.as_deref()), (vec![-22.5, 30.0], Some("cm/s")));
    let r = read_answer("42").expect("reads");
    assert_eq!((r.numbers, r.unit), (vec![42.0], None));
    // Numbers as people write them, not only as JSON does.
    for (text, x) in [
        ("+1.5", 1.5),
        (".5", 0.5),
        ("-.25", -0.25),
        ("5.", 5.0),
        ("05", 5.0),
        ("0", 0.0),
        ("-0.0", 0.0),
        ("1.E3", 1000.0),
        ("2.5e-3", 0.0025),
        ("1e+2", 100.0),
    ] {
        assert_eq!(read_answer(text).map(|r| r.numbers), Ok(vec![x]), "{text}");
    }
    for text in [".", "-", "1.2.3", "e5", "+"] {
        assert!(read_answer(text).is_err(), "{text} is not a number");
    }
    assert_eq!(read_answer("2 Rad/S cw").map(|r| r.sense), Ok(Some(-1.0)), "senses in any case");
    assert!(read_answer("fast").is_err());
    assert!(read_answer("1 CW CCW").is_err());
    assert!(read_answer("1 m/s, 2 cm/s").is_err());
}

#[test]
fn a_right_answer_in_any_unit_of_its_dimension_is_correct() {
    let v = lecture_variant();
    for input in ["1.5 rad/s CW", "1.5 rad/s clockwise", "-1.5 rad/s", "14.32 rpm CW", "85.94 deg/s CW", "1.5005 rad/s cw"] {
        let f = check_answer(&v, "wBD", input);
        assert!(f.correct && f.valid, "{input}: {f:?}");
        assert_eq!(f.expected, Some(-1.5));
    }
    for input in ["0.375 m/s", "37.5 cm/s", "375 mm/s", "1.35 km/h"] {
        let f = check_answer(&v, "vD", input);
        assert!(f.correct, "{input}: {f:?}");
    }
    let f = check_answer(&v, "vD", "0.375");
    assert!(f.correct && f.notes.iter().any(|n| n.contains("no unit")), "{f:?}");
    let f = check_answer(&v, "vDvec", "(-22.5, 30) cm/s");
    assert!(f.correct, "{f:?}");
    // Outside the tolerance (0.1 %): wrong, and nothing revealed.
    let f = check_answer(&v, "wBD", "1.51 rad/s CW");
    assert!(!f.correct && f.valid && f.slip.is_none() && f.expected.is_none(), "{f:?}");
}

#[test]
fn a_unit_of_the_wrong_dimension_is_not_an_answer() {
    let v = lecture_variant();
    let f = check_answer(&v, "wBD", "1.5 cm CW");
    assert!(!f.correct && !f.valid && f.slip == Some(Slip::Dimension), "{f:?}");
    assert_eq!(f.message, "cm is a length; ω_BD is an angular velocity: give rad/s, rpm or deg/s");
    let f = check_answer(&v, "vD", "0.375 rad/s");
    assert!(!f.valid && f.slip == Some(Slip::Dimension) && f.message.contains("give m/s"), "{f:?}");
    // Never "correct" for a wrong dimension, even with the right figures.
    let f = check_answer(&v, "vD", "0.375 m/s^2");
    assert!(!f.correct && !f.valid, "{f:?}");
    let f = check_answer(&v, "vD", "0.375 m/s CW");
    assert!(!f.valid && f.message.contains("rotations"), "{f:?}");
    let f = check_answer(&v, "vD", "0.375 parsecs");
    assert!(!f.valid && f.slip == Some(Slip::Unreadable), "{f:?}");
    let f = check_answer(&v, "nothing", "1");
    assert!(!f.valid && f.message.contains("`wBD`"), "{f:?}");
}

#[test]
fn each_slip_is_named() {
    let v = lecture_variant();
    let slip = |name: &str, input: &str| {
        let f = check_answer(&v, name, input);
        assert!(!f.correct && f.valid, "{input}: {f:?}");
        (f.slip, f.message)
    };
    assert_eq!(slip("wBD", "1.5 rad/s CCW").0, Some(Slip::Sense));
    assert_eq!(slip("wDE", "3.75 rad/s").0, Some(Slip::Sign));
    // The right figures in cm/s typed as m/s.
    let (s, m) = slip("vD", "37.5 m/s");
    assert_eq!(s, Some(Slip::UnitFactor));
    assert!(m.contains("100"), "{m}");
    assert_eq!(slip("vD", "375 m/s").0, Some(Slip::UnitFactor));
    // Degrees per second typed as radians per second; rpm figures as rad/s.
    assert_eq!(slip("wBD", "85.94 rad/s CW").0, Some(Slip::UnitFactor));
    assert_eq!(slip("wBD", "14.32 rad/s CW").0, Some(Slip::UnitFactor));
    // Another body's value: ω of DE given for ω of BD.
    let (s, m) = slip("wBD", "3.75 rad/s CW");
    assert_eq!(s, Some(Slip::OtherQuantity));
    assert!(m.contains("bodies/DE/omega"), "{m}");
    // Another point's speed: B's (0.3 m/s) for D's.
    let (s, m) = slip("vD", "0.3 m/s");
    assert_eq!(s, Some(Slip::OtherQuantity));
    assert!(m.contains(".B/velocity/norm"), "{m}");
    // Components.
    assert_eq!(slip("vDvec", "(0.225, -0.3) m/s").0, Some(Slip::Sign));
    let (s, m) = slip("vDvec", "(-0.225, -0.3) m/s");
    assert_eq!(s, Some(Slip::Component));
    assert!(m.contains("x is right; y has the wrong sign"), "{m}");
    let (s, m) = slip("vDvec", "(0.3, -0.225) m/s");
    assert_eq!(s, Some(Slip::Component));
    assert!(m.contains("swapped"), "{m}");
    let (s, m) = slip("vDvec", "(0.3, 0.225) m/s");
    assert_eq!(s, Some(Slip::Component));
    assert!(m.contains("magnitude is right"), "{m}");
    // A plain wrong answer names no slip.
    assert_eq!(slip("vD", "0.5 m/s").0, None);
    // Revealing gives the value.
    assert_eq!(exercise::reveal(&v, "vD", "0.5 m/s").expected.map(|x| (x * 1e6).round()), Some(375000.0));
}

#[test]
fn a_predicted_point_is_scored_by_its_distance_over_the_mechanisms_size() {
    // A mechanism 0.2 m across, the tolerance 5 %: right within 1 cm, close within 3 cm.
    let (c, d, r) = score_point([0.108, 0.006], [0.1, 0.0], 0.2, 0.05);
    assert_eq!(c, Closeness::Right);
    assert!((d - 0.01).abs() < 1e-12 && (r - 0.05).abs() < 1e-12, "{d} {r}");
    assert_eq!(score_point([0.12, 0.0], [0.1, 0.0], 0.2, 0.05).0, Closeness::Close);
    assert_eq!(score_point([0.1, 0.0301], [0.1, 0.0], 0.2, 0.05).0, Closeness::Far);
    assert_eq!(score_point([0.0, 0.0], [0.0, 0.0], 0.0, 0.05).0, Closeness::Far, "no size: nothing is near");
}

#[test]
fn the_instantaneous_centre_of_a_variant_is_the_reports_and_is_scored() {
    // Ex. 8.3: v_B is vertical (AB horizontal), v_D is normal to DE, so the centre of BD is
    // where AB's line (y = 0) meets DE's, 20 cm right of B.
    let v = lecture_variant();
    let p = &v.predict[0];
    assert_eq!((p.name.as_str(), p.body.as_str(), p.label.as_str()), ("icBD", "BD", "the instantaneous centre of BD"));
    let scene = rbkin_core::load(&v.scene.to_string()).expect("loads");
    let ic = scene.analyze(0.0).expect("solves").bodies["BD"].ic.expect("a centre");
    assert_eq!(p.ic, ic);
    assert!((ic[0] - 0.2).abs() < 1e-9 && ic[1].abs() < 1e-9, "{ic:?}");
    // The points span x −10…8 cm and y −15…0 cm: 0.2343 m across.
    assert!((p.size - 0.18f64.hypot(0.15)).abs() < 1e-12, "{}", p.size);
    assert!(p.frame[0][0] < ic[0] && ic[0] < p.frame[1][0] && p.frame[0][1] < ic[1] && ic[1] < p.frame[1][1], "{:?}", p.frame);
    let s = score_prediction(&v, "icBD", [0.205, 0.004]).expect("scores");
    assert!(s.correct && s.closeness == Closeness::Right && s.message.starts_with("right: the instantaneous centre of BD"), "{s:?}");
    let s = score_prediction(&v, "icBD", [0.0, -0.15]).expect("scores");
    assert!(!s.correct && s.closeness == Closeness::Far && s.message.starts_with("not there"), "{s:?}");
    assert!((s.distance - 0.2f64.hypot(0.15)).abs() < 1e-9);
    assert!(score_prediction(&v, "icDE", [0.0, 0.0]).expect_err("not asked").contains("`icBD`"));
    assert!(score_prediction(&v, "icBD", [f64::NAN, 0.0]).is_err());
}

#[test]
fn a_variant_whose_centre_is_at_infinity_or_outside_the_figure_is_not_offered() {
    // E level with D: DE is horizontal like AB, so v_B and v_D are both vertical and BD
    // translates at the instant.
    let mut f = family();
    f["scene"]["ground"]["points"]["E"] = json!([10, -15]);
    f["scene"]["bodies"][2]["points"]["E"] = json!([10, -15]);
    f["parameters"] = json!([{ "name": "w", "pointer": "/drivers/0/law/rate", "range": [1, 6], "unit": "rad/s" }]);
    f["asked"] = json!([{ "name": "wDE", "path": "bodies/DE/omega", "unit": "rad/s" }]);
    let e = load(&f).expect("loads").variant(1).expect_err("no variant");
    assert!(e.to_string().contains("the instantaneous centre of BD is at infinity"), "{e}");
    // E 30 cm right of B and 1 cm above D: BD's centre, where DE's line meets y = 0, is
    // 4.5 m to the right.
    let mut f = family();
    f["parameters"] = json!([{ "name": "w", "pointer": "/drivers/0/law/rate", "range": [1, 6], "unit": "rad/s" }]);
    f["scene"]["ground"]["points"]["E"] = json!([30, -14]);
    f["scene"]["bodies"][2]["points"]["E"] = json!([30, -14]);
    let e = load(&f).expect("loads").variant(1).expect_err("no variant");
    assert!(e.to_string().contains("the instantaneous centre of BD lies outside the figure"), "{e}");
}

#[test]
fn answers_carry_their_units_conventions_and_text() {
    let v = lecture_variant();
    let a = v.answer("wBD").expect("asked");
    assert_eq!(a.units, ["rad/s", "rpm", "deg/s"]);
    assert!(a.convention.contains("CW") && a.convention.contains("CCW"), "{}", a.convention);
    assert_eq!(a.text, "1.5 rad/s CW");
    assert!(check_answer(&v, "wBD", &a.text).correct);
    let a = v.answer("vDvec").expect("asked");
    assert_eq!(a.text, "(-0.225, 0.3) m/s");
    assert!(check_answer(&v, "vDvec", &a.text).correct);
    assert_eq!(v.answer("vD").expect("asked").convention, "a magnitude (not negative)");
    for d in [
        Dimension::Velocity,
        Dimension::AngularVelocity,
        Dimension::Acceleration,
        Dimension::AngularAcceleration,
        Dimension::Moment,
        Dimension::Inertia,
        Dimension::Impulse,
    ] {
        for u in d.unit_list() {
            assert_eq!(unit(u).map(|x| x.0), Some(d), "{u}");
            assert!(d.units().contains(u.replace('·', "").as_str()) || d.units().contains(u), "{u} is not in `{}`", d.units());
        }
        assert_eq!(unit(d.unit_list()[0]).map(|x| x.1), Some(1.0), "{d:?}: SI first");
    }
}

/// Every field of the variant's and the checker's JSON is declared in
/// `www/js/types/exercise.d.ts`, in the interface of the same name.
#[test]
fn typescript_declarations_name_every_field() {
    let dts = std::fs::read_to_string(repo().join("www/js/types/exercise.d.ts")).expect("exercise.d.ts");
    let schema = |v: schemars::Schema| serde_json::to_value(v).expect("schema");
    let settings = || schemars::generate::SchemaSettings::default().for_serialize().into_generator();
    let variant = schema(settings().into_root_schema_for::<Variant>());
    let feedback = schema(settings().into_root_schema_for::<exercise::Feedback>());
    let score = schema(settings().into_root_schema_for::<exercise::PredictionScore>());
    let types = [
        ("Variant", &variant),
        ("Answer", &variant["$defs"]["Answer"]),
        ("Prediction", &variant["$defs"]["Prediction"]),
        ("Feedback", &feedback),
        ("PredictionScore", &score),
    ];
    for (name, s) in types {
        let start = dts.find(&format!("export interface {name} {{")).unwrap_or_else(|| panic!("no interface {name}"));
        let body = &dts[start..start + dts[start..].find("\n}").expect("closing brace")];
        let props = s["properties"].as_object().unwrap_or_else(|| panic!("{name}: no properties in {s}"));
        for key in props.keys() {
            assert!(body.contains(&format!("  {key}:")) || body.contains(&format!("  {key}?:")), "{name}.{key} is not declared in exercise.d.ts");
        }
        let declared = body.lines().filter(|l| l.starts_with("  ") && !l.trim_start().starts_with("/*") && l.contains(':')).count();
        assert_eq!(declared, props.len(), "{name}: exercise.d.ts declares fields the type does not have");
    }
}

fn families() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(repo().join("www/exercises"))
        .expect("www/exercises")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    v.sort();
    v
}

/// The exercises page lists every shipped family once, under its own title.
#[test]
fn the_exercises_page_lists_every_family_with_its_title() {
    let html = std::fs::read_to_string(repo().join("www/exercises.html")).expect("www/exercises.html");
    for f in families() {
        let name = f.file_stem().and_then(|s| s.to_str()).expect("a name");
        let spec: Value = serde_json::from_str(&std::fs::read_to_string(&f).expect("readable")).expect("JSON");
        let title = spec["title"].as_str().expect("a title").replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
        let item = format!("<li data-family=\"{name}\"><a href=\"#ex={name}\">{title}</a>");
        assert_eq!(html.matches(&item).count(), 1, "exercises.html should list {name} once as `{item}`");
    }
    assert_eq!(html.matches("<li data-family=").count(), families().len(), "exercises.html lists a family that is not in www/exercises");
}

/// Seeds per family in [`every_shipped_family_generates_variants_that_match_the_analysis`]:
/// `RBKIN_EXERCISE_SEEDS` when set (the release run of 1000 seeds:
/// `RBKIN_EXERCISE_SEEDS=1000 cargo test --release -p rbkin-core --test exercise every_shipped`);
/// otherwise 200; 40 for a family whose instant needs a simulation (an event of a dynamic
/// scene, or a time after its start), about 0.1 s a variant in a debug build; 8 for an
/// event of a driven scene, found by scanning the scene's whole duration (Ex. 8.2: 20 s,
/// about 2.5 s a variant in a debug build).
fn seeds(dynamic: bool, at: &Value) -> u64 {
    let event = at["event"].is_string();
    let later = at["t"].as_f64().is_some_and(|t| t > 0.0);
    match std::env::var("RBKIN_EXERCISE_SEEDS").ok().and_then(|s| s.parse().ok()) {
        Some(n) => n,
        None if event && !dynamic => 8,
        None if dynamic && (event || later) => 40,
        None => 200,
    }
}

/// The report of `scene` at a family's `at`: a time, or a named event (simulated for a
/// dynamic scene), read independently of the exercise module.
fn report_at(scene: &rbkin_core::Scene, at: &Value) -> Value {
    let r = match (at["t"].as_f64(), at["event"].as_str()) {
        (Some(t), None) => scene.analyze(t).expect("solves"),
        (None, Some(e)) => scene.analyze_event(e).expect("solves").expect("the event happens"),
        _ => panic!("`at` is a time or an event: {at}"),
    };
    serde_json::to_value(r).expect("JSON")
}

/// For every shipped family: 200 seeds (fewer where a variant needs a simulation or an
/// event scan in a debug build, 1000 in the release run: see [`seeds`]) give variants whose answers equal
/// `Scene::analyze` (or `Scene::analyze_event`) of the variant's own scene at the asked
/// instant, read here by path; a seed gives the same variant twice.
#[test]
fn every_shipped_family_generates_variants_that_match_the_analysis() {
    let files = families();
    assert!(files.len() >= 17, "{files:?}");
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable");
        let ex = Exercise::load(&text, &scenes).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let spec: Value = serde_json::from_str(&text).expect("JSON");
        let dynamic = rbkin_core::load(&ex.scene.to_string()).expect("the scene loads").is_dynamic();
        let n = seeds(dynamic, &spec["at"]);
        let start = std::time::Instant::now();
        for seed in 0..n {
            let v = ex.variant(seed).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            assert_eq!(v.seed, seed);
            let scene = rbkin_core::load(&v.scene.to_string()).unwrap_or_else(|e| panic!("{} seed {seed}: {e}", f.display()));
            assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
            let report = report_at(&scene, &spec["at"]);
            for (a, asked) in v.answers.iter().zip(spec["asked"].as_array().expect("asked")) {
                let path = asked["path"].as_str().expect("a path");
                let expect = if asked["direction"] == "components" {
                    let x = rbkin_core::path::value(&report, &format!("{path}/x")).expect("x");
                    let y = rbkin_core::path::value(&report, &format!("{path}/y")).expect("y");
                    let got = a.vector.expect("a vector");
                    assert!((got[0] - x).abs() <= 1e-9 * x.abs().max(1.0) && (got[1] - y).abs() <= 1e-9 * y.abs().max(1.0));
                    x.hypot(y)
                } else {
                    rbkin_core::path::value(&report, path).expect("the path reads")
                };
                assert!((a.value - expect).abs() <= 1e-9 * expect.abs().max(1.0), "{} seed {seed} {path}: {} ≠ {expect}", f.display(), a.value);
                assert!(a.value.is_finite() && a.value.abs() > 1e-6 * a.scale);
                // The right answer, typed in its SI unit with 6 figures, is accepted.
                let typed = format!("{} {}", round_sig(a.value, 6), a.unit);
                if a.vector.is_none() {
                    assert!(check_answer(&v, &a.name, &typed).correct, "{typed}");
                }
            }
            for p in &v.predict {
                assert_eq!(json!(p.ic), report["bodies"][&p.body]["ic"], "{} seed {seed}: the centre of {}", f.display(), p.body);
            }
            for (name, x) in &v.values {
                assert!(v.given.contains(&format!("{x}")), "{}: {name} = {x} is not in the given text", f.display());
            }
            if seed % 40 == 0 {
                assert_eq!(ex.variant(seed).expect("again"), v, "{} seed {seed} differs the second time", f.display());
            }
        }
        eprintln!("{}: {n} seeds in {:.2} s", f.display(), start.elapsed().as_secs_f64());
    }
}

/// The lecture's exact answers (`tests/lecture/examples.json`, copied from the course's
/// reference sheet) of example `id`, by the sheet's names.
fn lecture(id: &str, name: &str) -> f64 {
    let text = std::fs::read_to_string(repo().join("tests/lecture/examples.json")).expect("examples.json");
    let v: Value = serde_json::from_str(&text).expect("JSON");
    let ex = v["examples"].as_array().expect("examples").iter().find(|e| e["id"] == id).unwrap_or_else(|| panic!("no example {id}"));
    let a = ex["asked"].as_array().expect("asked").iter().find(|a| a["name"] == name).unwrap_or_else(|| panic!("{id}: no `{name}`"));
    a["value"].as_f64().expect("a value")
}

/// Each family for a worked example, at the example's own givens, gives the lecture's exact
/// answers (closed forms, or an independent integration), not numbers read back from our
/// own output. An answer is (asked name, the sheet's name or names for x and y, a factor
/// to SI: cm → m, a ratio to its sample scale such as m g or √(g/L), or a sense the sheet
/// gives in words).
#[test]
fn each_worked_example_family_at_the_lectures_givens_has_the_lectures_answers() {
    const G: f64 = 9.81;
    let sg = G.sqrt();
    type Row<'a> = (&'a str, &'a str, &'a [(&'a str, f64)], &'a [(&'a str, &'a [&'a str], f64)]);
    let table: &[Row] = &[
        ("ex8-1-rolling-wheel.json", "8.1", &[("v", 3.0)], &[("omega", &["omega (wheel)"], 1.0), ("v_A", &["vA_x", "vA_y"], 1.0), ("speed_A", &["|vA|"], 1.0)]),
        (
            "ex8-2-disks-matching-rims.json",
            "8.2",
            &[("aA", 3.0), ("aB", 0.872_664_625_997_164_8)],
            &[("t", &["t at contact"], 1.0), ("omega_A", &["|omega_A| at contact"], 1.0), ("omega_B", &["|omega_B| at contact"], -1.0)],
        ),
        (
            "ex8-3-fourbar-velocities.json",
            "8.3",
            &[("w", 3.0), ("e", 8.0)],
            &[("omega_BD", &["omega_BD"], 1.0), ("omega_DE", &["omega_DE"], 1.0), ("v_D", &["|vD|"], 0.01)],
        ),
        ("ex8-4-guided-rod.json", "8.4", &[("vD", -2.0)], &[("omega", &["omega_AD"], 1.0), ("v_A", &["vA_x"], 1.0), ("v_D", &["|vD|"], 1.0)]),
        (
            "ex8-5-fourbar-accelerations.json",
            "8.5",
            &[("w", 3.0), ("e", 8.0)],
            &[("omega_DE", &["omega_DE"], 1.0), ("alpha_BD", &["alpha_BD"], 1.0), ("alpha_DE", &["alpha_DE"], 1.0)],
        ),
        (
            "ex8-6-pulley-on-cord.json",
            "8.6",
            &[("vB", -0.6), ("aB", -2.4)],
            &[("omega", &["omega"], 1.0), ("alpha", &["alpha"], 1.0), ("a_D", &["aD_x", "aD_y"], 1.0)],
        ),
        (
            "ex9-2-double-pulley-collars.json",
            "9.2",
            &[("mA", 2.4), ("mB", 2.4)],
            &[("alpha", &["alpha pulley"], 1.0), ("T_A", &["cord A tension after release"], 1.0), ("v_A", &["vA at t = 2.5 s"], 1.0)],
        ),
        (
            "ex9-3-bar-wall-floor.json",
            "9.3",
            &[("m", 1.0), ("L", 1.0)],
            &[("alpha", &["alpha (L=1 m, theta=30 deg)"], 1.0), ("N_A", &["floor reaction A_y / (m g)"], G), ("N_B", &["wall reaction B_x / (m g)"], G)],
        ),
        (
            "ex9-4-bar-torsional-spring.json",
            "9.4",
            &[("M", 10.0), ("m", 2.0)],
            &[
                ("alpha", &["alpha (sample)"], 1.0),
                ("R_x", &["R_t * L / M  (horizontal, +x = direction of a_t)"], 10.0 / 1.2),
                ("R_y", &["R_n (sample, upward)"], 1.0),
            ],
        ),
        (
            // The sheet's friction is positive up the slope; the report's along the
            // incline's direction, down the slope.
            "ex9-5-unbalanced-wheel-incline.json",
            "9.5",
            &[("m", 30.0)],
            &[("alpha", &["alpha"], 1.0), ("F", &["F (lecture sign: + up-slope)"], -1.0), ("N", &["N"], 1.0)],
        ),
        (
            // Friction to the left, as the sheet says in words.
            "ex9-6-disk-drum-slides.json",
            "9.6",
            &[("P", 18.0), ("mus", 0.2), ("muk", 0.15)],
            &[("alpha", &["alpha when sliding"], 1.0), ("a_G", &["a when sliding"], 1.0), ("F", &["kinetic friction mu_k N"], -1.0)],
        ),
        (
            "ex10-1-platform-springs.json",
            "10.1",
            &[("M", 18.0), ("k", 700.0)],
            &[("omega", &["omega of legs at theta = 45 deg"], 1.0), ("v", &["platform speed at 45 deg"], 1.0)],
        ),
        (
            // C falls: its velocity is down; the pulley then turns clockwise at v/0.18 m.
            "ex10-2-pulley-collar-cylinder.json",
            "10.2",
            &[("mA", 5.0), ("kA", 0.15), ("mCB", 4.8), ("mC", 3.0)],
            &[("v_C", &["v of C as it strikes D"], 1.0), ("omega", &["v of C as it strikes D"], -1.0 / 0.18)],
        ),
        ("ex10-3-half-pipe-rolling.json", "10.3", &[("m", 1.0), ("r", 1.0)], &[("omega", &["omega / sqrt(g/r) after 90 deg"], -sg), ("N", &["N / (m g)"], G)]),
        (
            "ex10-4-carriage-on-disks.json",
            "10.4",
            &[("P", -10.0), ("mc", 6.0), ("md", 4.0)],
            &[("v", &["carriage velocity at t = 2.5 s"], 1.0), ("omega", &["disk angular velocity"], 1.0)],
        ),
        (
            // The sheet gives ω after the impact with its sign (clockwise); |v_K| = r |ω|.
            "ex10-6-bar-knob-wall.json",
            "10.6",
            &[("e", std::f64::consts::FRAC_1_SQRT_2), ("r", 0.8)],
            &[("omega", &["omega just after impact / sqrt(g/L)"], sg), ("v_K", &["omega just after impact / sqrt(g/L)"], -0.8 * sg)],
        ),
    ];
    for (file, id, values, answers) in table {
        let text = std::fs::read_to_string(repo().join("www/exercises").join(file)).expect("readable");
        let ex = Exercise::load(&text, &scenes).unwrap_or_else(|e| panic!("{file}: {e}"));
        let values: IndexMap<String, f64> = values.iter().map(|(n, x)| (n.to_string(), *x)).collect();
        let v = ex.try_values(&values).unwrap_or_else(|e| panic!("{file}: the lecture's givens do not qualify: {e:?}"));
        for (name, sheet, factor) in answers.iter() {
            let a = v.answer(name).unwrap_or_else(|| panic!("{file}: no `{name}`"));
            let want: Vec<f64> = sheet.iter().map(|s| lecture(id, s) * factor).collect();
            let got: Vec<f64> = match a.vector {
                Some(vec) => vec.to_vec(),
                None => vec![a.value],
            };
            assert_eq!(got.len(), want.len(), "{file} {name}");
            for (g, w) in got.iter().zip(&want) {
                // The sheet's values carry 10 significant figures.
                assert!((g - w).abs() <= 2e-8 * w.abs().max(1e-3), "{file} {name}: {g} ≠ the lecture's {w}");
            }
        }
    }
}

/// The families on scenes of our own have closed forms: the hoist drum (uniform angular
/// acceleration from t = 0) and the rod on a floor and a 60° incline (its instantaneous
/// centre on the vertical through A, 1/(2√3) m above it).
#[test]
fn the_families_on_our_own_scenes_match_their_closed_forms() {
    let load = |file: &str| {
        let text = std::fs::read_to_string(repo().join("www/exercises").join(file)).expect("readable");
        Exercise::load(&text, &scenes).unwrap_or_else(|e| panic!("{file}: {e}"))
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    let ex = load("c8-hoist-drum.json");
    for seed in 0..20 {
        let v = ex.variant(seed).expect("a variant");
        let (w0, al, t, r) = (v.values["w0"], v.values["a"], 2.0, 0.25);
        let w = w0 + al * t;
        let th = w0 * t + 0.5 * al * t * t;
        let (c, s) = (th.cos(), th.sin());
        let a_d = [-al * r * s - w * w * r * c, al * r * c - w * w * r * s];
        assert!(close(v.answer("omega").expect("ω").value, w));
        assert!(close(v.answer("v_L").expect("v_L").value, -r * w), "the load is lowered at the rim speed");
        let got = v.answer("a_D").and_then(|a| a.vector).expect("a vector");
        assert!(close(got[0], a_d[0]) && close(got[1], a_d[1]), "{got:?} ≠ {a_d:?}");
    }
    let ex = load("c8-rod-floor-incline.json");
    let h = 1.0 / (2.0 * 3f64.sqrt());
    for seed in 0..20 {
        let v = ex.variant(seed).expect("a variant");
        let va = v.values["vA"];
        let ic = v.answer("ic").and_then(|a| a.vector).expect("a vector");
        assert!(close(ic[0], 0.0) && close(ic[1], h), "{ic:?}");
        assert!(close(v.answer("omega").expect("ω").value, va / h));
        let vb = v.answer("v_B").and_then(|a| a.vector).expect("a vector");
        assert!(close(vb[0], -0.5 * va) && close(vb[1], 0.75f64.sqrt() * va), "{vb:?}");
    }
}

/// k × r for a rotation ω about z: ω k × (x, y) = ω (−y, x).
fn kx(w: f64, r: [f64; 2]) -> [f64; 2] {
    [-w * r[1], w * r[0]]
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn scale(k: f64, a: [f64; 2]) -> [f64; 2] {
    [k * a[0], k * a[1]]
}

/// Solves a·x + b·y = c for the scalars x, y (a, b, c vectors).
fn solve2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> (f64, f64) {
    let det = a[0] * b[1] - a[1] * b[0];
    ((c[0] * b[1] - c[1] * b[0]) / det, (a[0] * c[1] - a[1] * c[0]) / det)
}

/// The rigid-body closed forms (v = ω × r, a = α × r − ω² r, loop closure of a four-bar
/// and a slider-crank solved here by hand) of the Chapter 8 families on our own scenes,
/// over 20 seeds each.
#[test]
fn the_chapter_8_families_on_our_own_scenes_match_the_rigid_body_closed_forms() {
    let load = |file: &str| {
        let text = std::fs::read_to_string(repo().join("www/exercises").join(file)).expect("readable");
        Exercise::load(&text, &scenes).unwrap_or_else(|e| panic!("{file}: {e}"))
    };
    let close = |file: &str, name: &str, got: f64, want: f64| {
        assert!((got - want).abs() <= 1e-9 * want.abs().max(1.0), "{file} {name}: {got} ≠ {want}");
    };
    type Expected = Vec<(&'static str, Vec<f64>)>;
    let check = |file: &str, f: &dyn Fn(&IndexMap<String, f64>) -> Expected| {
        let ex = load(file);
        for seed in 0..20 {
            let v = ex.variant(seed).unwrap_or_else(|e| panic!("{file}: {e}"));
            for (name, want) in f(&v.values) {
                let a = v.answer(name).unwrap_or_else(|| panic!("{file}: no `{name}`"));
                let got = a.vector.map(|g| g.to_vec()).unwrap_or_else(|| vec![a.value]);
                assert_eq!(got.len(), want.len(), "{file} {name}");
                for (g, w) in got.iter().zip(&want) {
                    close(file, name, *g, *w);
                }
            }
        }
    };
    let (d60, d40, d30) = (60f64.to_radians(), 40f64.to_radians(), 30f64.to_radians());
    check("c8-parallel-cranks.json", &|p| {
        let (w, al) = (p["w"], p["al"]);
        let rb = [0.3 * d60.cos(), 0.3 * d60.sin()];
        vec![("v_E", kx(w, rb).to_vec()), ("a_E", sub(kx(al, rb), scale(w * w, rb)).to_vec())]
    });
    check("c8-crate-incline.json", &|p| {
        let (v0, a, t, d) = (p["v0"], p["a"], 2.0, [20f64.to_radians().cos(), 20f64.to_radians().sin()]);
        vec![("s", vec![v0 * t + 0.5 * a * t * t]), ("v_Q", scale(v0 + a * t, d).to_vec()), ("a_Q", scale(a, d).to_vec())]
    });
    check("c8-bell-crank.json", &|p| {
        let (w, al) = (p["w"], p["al"]);
        vec![("v_B", kx(w, [0.0, 0.15]).to_vec()), ("a_A", vec![-0.25 * w * w, 0.25 * al])]
    });
    // Trammel: A = (L cos φ, 0), B = (0, L sin φ) with φ = 40°; the rod's angle is π − φ.
    let trammel = |p: &IndexMap<String, f64>| {
        let (w, l) = (p["w"], 0.4);
        let v_a = l * d40.sin() * w;
        let v_b = -l * d40.cos() * w;
        let a_a = -l * d40.cos() * w * w;
        let a_b = -l * d40.sin() * w * w;
        (v_a, v_b, a_a, a_b)
    };
    check("c8-trammel-velocities.json", &|p| {
        let (v_a, v_b, _, _) = trammel(p);
        vec![("v_A", vec![v_a]), ("v_B", vec![v_b]), ("v_M", vec![v_a / 2.0, v_b / 2.0])]
    });
    check("c8-trammel-accelerations.json", &|p| {
        let (_, _, a_a, a_b) = trammel(p);
        vec![("a_A", vec![a_a]), ("a_M", vec![a_a / 2.0, a_b / 2.0])]
    });
    // Crank-rocker: C from the two circles, then the loop's velocity and acceleration
    // equations, and the coupler's centre where AB and DC meet.
    let four_bar = |w: f64| {
        let (a2, b3, c4) = (0.1, 0.3, 0.25);
        let (a, d) = ([0.0, 0.0], [0.28, 0.0]);
        let b = [a2 * d60.cos(), a2 * d60.sin()];
        let bd = sub(d, b);
        let dd = bd[0].hypot(bd[1]);
        let along = (b3 * b3 - c4 * c4 + dd * dd) / (2.0 * dd);
        let h = (b3 * b3 - along * along).sqrt();
        let c = add(b, add(scale(along / dd, bd), scale(h / dd, [-bd[1], bd[0]])));
        let (rcb, rcd) = (sub(c, b), sub(c, d));
        let vb = kx(w, sub(b, a));
        // vb + ω3 k×rcb = ω4 k×rcd  →  ω3 k×rcb − ω4 k×rcd = −vb
        let (w3, w4) = solve2(kx(1.0, rcb), scale(-1.0, kx(1.0, rcd)), scale(-1.0, vb));
        let ab = scale(-w * w, sub(b, a));
        // ab + α3 k×rcb − ω3² rcb = α4 k×rcd − ω4² rcd
        let rhs = sub(add(scale(w3 * w3, rcb), scale(-w4 * w4, rcd)), ab);
        let (al3, al4) = solve2(kx(1.0, rcb), scale(-1.0, kx(1.0, rcd)), rhs);
        let vc = kx(w4, rcd);
        let acc = sub(kx(al4, rcd), scale(w4 * w4, rcd));
        // The centre: a + s (b − a) = d + u (c − d).
        let (s, _) = solve2(sub(b, a), scale(-1.0, sub(c, d)), sub(d, a));
        let ic = add(a, scale(s, sub(b, a)));
        (w3, w4, vc, al3, al4, acc, ic)
    };
    check("c8-crank-rocker-velocities.json", &|p| {
        let (w3, w4, vc, ..) = four_bar(p["w"]);
        vec![("omega_BC", vec![w3]), ("omega_DC", vec![w4]), ("v_C", vc.to_vec())]
    });
    check("c8-crank-rocker-accelerations.json", &|p| {
        let (_, _, _, al3, al4, acc, _) = four_bar(p["w"]);
        vec![("alpha_BC", vec![al3]), ("alpha_DC", vec![al4]), ("a_C", acc.to_vec())]
    });
    check("c8-crank-rocker-centre.json", &|p| {
        let (w3, _, vc, _, _, _, ic) = four_bar(p["w"]);
        vec![("ic", ic.to_vec()), ("omega_BC", vec![w3]), ("v_C", vec![vc[0].hypot(vc[1])])]
    });
    // Offset slider-crank: l sin β = e − r sin θ, x = r cos θ + l cos β.
    let slider_crank = |w: f64| {
        let (r, l, e) = (0.08, 0.25, 0.03);
        let sb = (e - r * d30.sin()) / l;
        let cb = (1.0 - sb * sb).sqrt();
        let wb = -r * d30.cos() * w / (l * cb);
        let vp = -r * d30.sin() * w - l * sb * wb;
        let ab = (r * d30.sin() * w * w + l * sb * wb * wb) / (l * cb);
        let ap = -r * d30.cos() * w * w - l * cb * wb * wb - l * sb * ab;
        (wb, vp, ab, ap)
    };
    check("c8-offset-slider-crank-velocities.json", &|p| {
        let (wb, vp, ..) = slider_crank(p["w"]);
        vec![("omega_BP", vec![wb]), ("v_P", vec![vp])]
    });
    check("c8-offset-slider-crank-accelerations.json", &|p| {
        let (_, _, ab, ap) = slider_crank(p["w"]);
        vec![("alpha_BP", vec![ab]), ("a_P", vec![ap])]
    });
    check("c8-wheel-incline.json", &|p| {
        let (v, a, r) = (p["v"], p["a"], 0.35);
        let (c, s) = (10f64.to_radians().cos(), 10f64.to_radians().sin());
        let (d, n) = ([c, s], [-s, c]);
        let (w, al) = (-v / r, -a / r);
        let rt = scale(r, n);
        let a_t = add(scale(a, d), sub(kx(al, rt), scale(w * w, rt)));
        vec![("omega", vec![w]), ("alpha", vec![al]), ("a_T", a_t.to_vec()), ("a_C", scale(w * w * r, n).to_vec())]
    });
    check("c8-spool-rail.json", &|p| {
        let (v, a, rh, rf) = (p["v"], p["a"], 0.12, 0.3);
        let (w, al) = (-v / rh, -a / rh);
        vec![("omega", vec![w]), ("v_A", vec![v * (rh + rf) / rh]), ("v_B", vec![v * (rh - rf) / rh]), ("a_E", vec![a - w * w * rf, al * rf])]
    });
}

/// A parameter may set several numbers to multiples of its value (`{ "pointer": P,
/// "times": k }`): a bar's length drawn in its ends' coordinates, a half pipe's radius in
/// its centre's height and every point of its arc. The families that use it keep the
/// closed forms of their examples at every drawn size: Ex. 9.3, α = −(3g/2L) sin 30°,
/// A_y = m g (1 − ¾ sin² 30°), B_x = −¾ m g sin 30° cos 30°; Ex. 10.3, ω = −√(2g/(r(π − 2)))
/// and N = m g (1 + 4/(π(π − 2))) after 90°.
#[test]
fn a_parameter_scales_a_dimension_drawn_in_several_numbers() {
    const G: f64 = 9.81;
    let open = |file: &str| {
        let text = std::fs::read_to_string(repo().join("www/exercises").join(file)).expect("readable");
        Exercise::load(&text, &scenes).unwrap_or_else(|e| panic!("{file}: {e}"))
    };
    let close = |what: &str, got: f64, want: f64| assert!((got - want).abs() <= 1e-8 * want.abs(), "{what}: {got} ≠ {want}");
    let ex = open("ex9-3-bar-wall-floor.json");
    let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    let mut lengths = std::collections::HashSet::new();
    for seed in 0..20 {
        let v = ex.variant(seed).expect("a variant");
        let (m, l) = (v.values["m"], v.values["L"]);
        lengths.insert(format!("{l}"));
        assert_eq!(v.scene.pointer("/bodies/0/mass_properties/length").and_then(Value::as_f64), Some(l));
        close("α", v.answer("alpha").expect("α").value, -1.5 * G / l * s);
        close("A_y", v.answer("N_A").expect("A_y").value, m * G * (1.0 - 0.75 * s * s));
        close("B_x", v.answer("N_B").expect("B_x").value, -0.75 * m * G * s * c);
    }
    assert!(lengths.len() > 5, "{lengths:?}");
    let ex = open("ex10-3-half-pipe-rolling.json");
    for seed in 0..6 {
        let v = ex.variant(seed).expect("a variant");
        let (m, r) = (v.values["m"], v.values["r"]);
        close("ω", v.answer("omega").expect("ω").value, -(2.0 * G / (r * (PI - 2.0))).sqrt());
        close("N", v.answer("N").expect("N").value, m * G * (1.0 + 4.0 / (PI * (PI - 2.0))));
    }
    // Validation: a zero factor, and a number that is not its factor times the others'.
    let mut f = family();
    f["parameters"][1]["pointer"] = json!(["/ground/points/E/0", { "pointer": "/bodies/2/points/E/0", "times": 0 }]);
    let p = problems(&f);
    assert!(p.iter().any(|m| m.starts_with("$.parameters[1].pointer[1].times: ") && m.contains("not a factor")), "{p:#?}");
    f["parameters"][1]["pointer"] = json!(["/ground/points/E/0", { "pointer": "/bodies/2/points/E/0", "times": 2 }]);
    let p = problems(&f);
    assert!(p.iter().any(|m| m.starts_with("$.parameters[1].pointer[1]: ") && m.contains("factor times one value")), "{p:#?}");
    f["parameters"][1]["pointer"] = json!(["/ground/points/E/0", { "pointer": "/bodies/2/points/E/0", "times": 1 }]);
    assert!(load(&f).is_ok());
}
