//! Exercises as data: a family of problems on one scene, a seeded generator of its variants,
//! and the checking of a student's answer, with its unit, against the report.
//!
//! An exercise file (`"format": "rbkin-exercise"`, [`ExerciseSpec`]) names a scene (inline,
//! or a `scene_file` the caller reads), the numbers of that scene that vary (each a JSON
//! Pointer into the scene, as in [`crate::study`], over a range or a list), the instant the
//! questions are about, the given text with `{name}` placeholders, and the asked quantities
//! as report paths ([`crate::path`]) with their SI units and tolerances.
//!
//! [`Exercise::variant`] draws the parameter values from a [`SplitMix64`] stream seeded by the
//! caller, so a seed gives the same numbers on every platform: the draws are integer
//! operations, and the rounding to a step or to three significant figures uses only
//! IEEE-754 basic operations (no `log10`, no formatting). A draw is offered only when the
//! scene loads and assembles as drawn, the instant solves, the answers are finite and not
//! negligible against the report's other numbers of their kind, and (for a driven scene)
//! the answers change smoothly over t ± 10⁻⁴ s, which keeps variants away from limit
//! positions. Up to [`MAX_TRIES`] draws are made.
//!
//! [`check_answer`] reads the student's text (a number, or two components, a unit and, for a
//! rotation, a sense) and says whether it is right; when it is not, it names the slips it can
//! see without guessing: a wrong sign or sense, a unit factor (100, 1000, 2π, 180/π, 60…),
//! the value of another body or point of the same report, a wrong component. A unit of the
//! wrong dimension is not a wrong answer: the feedback is `valid: false`.
//!
//! A family may also ask predictions (`predict`): where a body's instantaneous centre is,
//! before a figure shows it. A variant carries the centre, the mechanism's size (the
//! diagonal of the box of its points) and the square it is asked in; a draw whose centre is
//! at infinity or outside that square is not offered. [`score_prediction`] judges a point
//! by its distance to the centre over the size.

use crate::error::{Problem, SceneError};
use crate::path;
use crate::study::{self, Instant};
use crate::Scene;
use indexmap::IndexMap;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::f64::consts::PI;

/// The value of `format` every exercise file carries.
pub const FORMAT: &str = "rbkin-exercise";
/// The current exercise format version.
pub const VERSION: u32 = 1;
/// Draws the generator makes before it reports that no variant qualifies.
pub const MAX_TRIES: usize = 200;
/// Default relative tolerance of an answer.
pub const DEFAULT_RELATIVE: f64 = 1e-3;
/// Default tolerance of a predicted point, as a fraction of the mechanism's size.
pub const PREDICT_TOLERANCE: f64 = 0.05;
/// Half the side of the square a point is predicted in, × the mechanism's size, about the
/// centre of the box of its points (a centre outside it disqualifies a variant).
pub const PREDICT_FRAME: f64 = 1.25;

// ------------------------------------------------------------------ the file

/// An exercise file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ExerciseSpec {
    /// Always `"rbkin-exercise"`.
    #[schemars(extend("const" = "rbkin-exercise"))]
    pub format: String,
    /// Format version; this build reads version 1.
    #[schemars(extend("const" = 1))]
    pub version: u32,
    /// Title of the family.
    #[serde(default)]
    pub title: String,
    /// The scene, inline (give this or `scene_file`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(with = "Option<crate::spec::SceneSpec>")]
    pub scene: Option<Value>,
    /// A scene file's name, read by the caller (the command line: relative to the exercise
    /// file, then to `../scenes/` beside it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene_file: Option<String>,
    /// The numbers of the scene that vary.
    #[serde(default)]
    pub parameters: Vec<ParameterSpec>,
    /// Relations the parameters must satisfy (a draw that breaks one is discarded).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraints: Vec<Relation>,
    /// The instant the questions are about.
    pub at: AtSpec,
    /// The problem statement; `{name}` is replaced by the parameter's value and unit (KaTeX
    /// may be used around it).
    pub given: String,
    /// What is asked.
    pub asked: Vec<AskedSpec>,
    /// Hints, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hints: Vec<String>,
    /// Predictions asked before an overlay gives them away ("predict, then reveal").
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub predict: Vec<PredictSpec>,
}

/// What a student predicts before the overlay shows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PredictKind {
    /// Where a body's instantaneous centre is (a point of the figure).
    Ic,
}

/// A prediction: `{ "name": "ic_BD", "kind": "ic", "body": "BD" }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PredictSpec {
    /// Name of the prediction.
    pub name: String,
    /// What is predicted.
    pub kind: PredictKind,
    /// The body whose instantaneous centre is predicted.
    pub body: String,
    /// How messages name it; default: "the instantaneous centre of BODY".
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub label: String,
    /// A point within this fraction of the mechanism's size of the centre is right (default
    /// [`PREDICT_TOLERANCE`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
}

/// One or several JSON Pointers that a parameter sets to the same value (a pivot drawn both
/// on the ground and on the body pinned there), or to a multiple of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Pointers {
    /// One pointer.
    One(String),
    /// Several pointers, each set to the parameter's value or to a multiple of it.
    Many(Vec<PointerItem>),
}

/// A pointer in a list.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum PointerItem {
    /// Set to the parameter's value.
    Plain(String),
    /// Set to `times` the parameter's value: a dimension drawn in several numbers (a radius
    /// r at a centre's height r and a rim point's 2r; a bar's end at −L sin θ).
    Scaled(ScaledPointer),
}

/// `{ "pointer": P, "times": k }`: the number at P is k times the parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ScaledPointer {
    /// The JSON Pointer.
    pub pointer: String,
    /// The factor (finite, not zero).
    pub times: f64,
}

impl Pointers {
    fn list(&self) -> Vec<(&str, f64)> {
        match self {
            Pointers::One(p) => vec![(p.as_str(), 1.0)],
            Pointers::Many(v) => v
                .iter()
                .map(|i| match i {
                    PointerItem::Plain(p) => (p.as_str(), 1.0),
                    PointerItem::Scaled(s) => (s.pointer.as_str(), s.times),
                })
                .collect(),
        }
    }
}

/// A number of the scene that varies.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// Name, used by `{name}` in the given text and by `constraints`.
    pub name: String,
    /// Where it goes in the scene (scene units): a JSON Pointer, with `x`, `y`, `norm` and
    /// `angle` of pairs as in `rbkin solve --vary`, or a list of them, each a pointer or `{ "pointer": P, "times": k }` (set to k times the value).
    pub pointer: Pointers,
    /// The range [a, b] values are drawn from (give this or `values`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// Values are a + k·step within the range; without it, three significant figures.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
    /// The values to choose from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// The unit shown after the value in the given text (the scene's unit of this number).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub unit: String,
}

/// A relation between two parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Relation {
    /// The first is less than the second.
    Less([String; 2]),
    /// The first is greater than the second.
    Greater([String; 2]),
}

/// The instant: `{ "t": T }` or `{ "event": NAME }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AtSpec {
    /// Time, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub t: Option<f64>,
    /// A scene event (or a simulation's automatic event).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub event: Option<String>,
}

/// A quantity asked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AskedSpec {
    /// Name of the answer (`--check NAME=…`).
    pub name: String,
    /// How messages name the quantity (e.g. `ω_BD`); default: the name.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub label: String,
    /// The report path; with `"direction": "components"`, the path of a vector.
    pub path: String,
    /// The SI unit of the path: m, rad, s, kg, m/s, rad/s, m/s^2, rad/s^2, N, N*m, J, W,
    /// kg*m^2, N*s.
    pub unit: String,
    /// How close an answer must be (default: relative 1e-3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<Tolerance>,
    /// `sign`: a rotation answered as a magnitude and a sense (CW/CCW); `components`: a
    /// vector answered as (x, y).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Direction>,
}

/// An answer's tolerance: it is right when |answer − value| ≤ max(relative·|value|, absolute).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Relative to the value (default 1e-3 when `absolute` is not given either).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relative: Option<f64>,
    /// In the SI unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub absolute: Option<f64>,
}

impl Tolerance {
    fn bounds(&self) -> (f64, f64) {
        match (self.relative, self.absolute) {
            (None, None) => (DEFAULT_RELATIVE, 0.0),
            (r, a) => (r.unwrap_or(0.0), a.unwrap_or(0.0)),
        }
    }
}

/// How the direction of an answer is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// A magnitude and a sense, CW or CCW.
    Sign,
    /// The x and y components.
    Components,
}

// ------------------------------------------------------------------ units

/// What kind of quantity a number is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Dimension {
    /// m.
    Length,
    /// rad.
    Angle,
    /// s.
    Time,
    /// kg.
    Mass,
    /// m/s.
    Velocity,
    /// rad/s.
    AngularVelocity,
    /// m/s².
    Acceleration,
    /// rad/s².
    AngularAcceleration,
    /// N.
    Force,
    /// N·m.
    Moment,
    /// J.
    Energy,
    /// W.
    Power,
    /// kg·m².
    Inertia,
    /// N·s.
    Impulse,
}

impl Dimension {
    /// The quantity in words, with its article ("an angular velocity").
    pub fn words(self) -> &'static str {
        use Dimension::*;
        match self {
            Length => "a length",
            Angle => "an angle",
            Time => "a time",
            Mass => "a mass",
            Velocity => "a velocity",
            AngularVelocity => "an angular velocity",
            Acceleration => "an acceleration",
            AngularAcceleration => "an angular acceleration",
            Force => "a force",
            Moment => "a moment",
            Energy => "an energy",
            Power => "a power",
            Inertia => "a moment of inertia",
            Impulse => "an impulse (or momentum)",
        }
    }

    /// The units a student may answer in, for messages.
    pub fn units(self) -> &'static str {
        use Dimension::*;
        match self {
            Length => "m, cm or mm",
            Angle => "rad or deg",
            Time => "s or ms",
            Mass => "kg or g",
            Velocity => "m/s, cm/s, mm/s or km/h",
            AngularVelocity => "rad/s, rpm or deg/s",
            Acceleration => "m/s², cm/s² or mm/s²",
            AngularAcceleration => "rad/s² or deg/s²",
            Force => "N or kN",
            Moment => "N·m or kN·m",
            Energy => "J or kJ",
            Power => "W or kW",
            Inertia => "kg·m²",
            Impulse => "N·s or kg·m/s",
        }
    }

    /// The units a student may answer in, the SI unit first (each one [`unit`] reads).
    pub fn unit_list(self) -> &'static [&'static str] {
        use Dimension::*;
        match self {
            Length => &["m", "cm", "mm"],
            Angle => &["rad", "deg"],
            Time => &["s", "ms"],
            Mass => &["kg", "g"],
            Velocity => &["m/s", "cm/s", "mm/s", "km/h"],
            AngularVelocity => &["rad/s", "rpm", "deg/s"],
            Acceleration => &["m/s²", "cm/s²", "mm/s²"],
            AngularAcceleration => &["rad/s²", "deg/s²"],
            Force => &["N", "kN"],
            Moment => &["N·m", "kN·m"],
            Energy => &["J", "kJ"],
            Power => &["W", "kW"],
            Inertia => &["kg·m²"],
            Impulse => &["N·s", "kg·m/s"],
        }
    }

    /// A rotation: a sense (CW/CCW) may be given.
    pub fn is_angular(self) -> bool {
        matches!(self, Dimension::Angle | Dimension::AngularVelocity | Dimension::AngularAcceleration | Dimension::Moment)
    }
}

/// Unit text in one spelling: spaces dropped, `·`, `⋅`, `×` and `.` as `*`, `²` as `^2`,
/// `°` as `deg`, a trailing `s2` as `s^2`.
fn normalize_unit(u: &str) -> String {
    let mut s: String = u.chars().filter(|c| !c.is_whitespace()).collect();
    for (a, b) in [("·", "*"), ("⋅", "*"), ("•", "*"), ("×", "*"), (".", "*"), ("²", "^2"), ("°", "deg"), ("degrees", "deg"), ("degree", "deg")] {
        s = s.replace(a, b);
    }
    if s.ends_with("s2") {
        s.truncate(s.len() - 1);
        s.push_str("^2");
    }
    s
}

/// A unit's dimension and its factor to SI (`None`: not a unit this module knows).
pub fn unit(u: &str) -> Option<(Dimension, f64)> {
    use Dimension::*;
    let rpm = 2.0 * PI / 60.0;
    let deg = PI / 180.0;
    Some(match normalize_unit(u).as_str() {
        "m" => (Length, 1.0),
        "cm" => (Length, 0.01),
        "mm" => (Length, 0.001),
        "km" => (Length, 1000.0),
        "rad" => (Angle, 1.0),
        "deg" => (Angle, deg),
        "rev" => (Angle, 2.0 * PI),
        "s" => (Time, 1.0),
        "ms" => (Time, 0.001),
        "kg" => (Mass, 1.0),
        "g" => (Mass, 0.001),
        "m/s" => (Velocity, 1.0),
        "cm/s" => (Velocity, 0.01),
        "mm/s" => (Velocity, 0.001),
        "km/h" => (Velocity, 1.0 / 3.6),
        "rad/s" => (AngularVelocity, 1.0),
        "rpm" | "rev/min" | "r/min" => (AngularVelocity, rpm),
        "rev/s" => (AngularVelocity, 2.0 * PI),
        "deg/s" => (AngularVelocity, deg),
        "m/s^2" => (Acceleration, 1.0),
        "cm/s^2" => (Acceleration, 0.01),
        "mm/s^2" => (Acceleration, 0.001),
        "rad/s^2" => (AngularAcceleration, 1.0),
        "deg/s^2" => (AngularAcceleration, deg),
        "rev/s^2" => (AngularAcceleration, 2.0 * PI),
        "N" => (Force, 1.0),
        "kN" => (Force, 1000.0),
        "N*m" | "Nm" | "m*N" => (Moment, 1.0),
        "kN*m" | "kNm" => (Moment, 1000.0),
        "J" => (Energy, 1.0),
        "kJ" => (Energy, 1000.0),
        "W" => (Power, 1.0),
        "kW" => (Power, 1000.0),
        "kg*m^2" | "kgm^2" => (Inertia, 1.0),
        "N*s" | "Ns" | "kg*m/s" => (Impulse, 1.0),
        _ => return None,
    })
}

/// The dimension of the number a report path names, where its last words tell: `omega` an
/// angular velocity, `alpha` an angular acceleration, `…velocity…`/`speed` a velocity,
/// `…acceleration…` an acceleration, `position`/`ic`/`travel`/`s` a length, `angle` an
/// angle, `force`/`normal`/`tangential`/`friction` a force, `couple` a moment, `effort` a
/// moment or a force (an angle or a length driven), `energy/…` an energy. `None`: unknown.
pub fn path_dimensions(path: &str) -> Option<Vec<Dimension>> {
    use Dimension::*;
    let segs: Vec<&str> = path.trim_start_matches('/').split('/').collect();
    let last = *segs.last()?;
    if last == "angle" {
        return Some(vec![Angle]);
    }
    let key = if matches!(last, "x" | "y" | "norm" | "0" | "1") && segs.len() > 1 { segs[segs.len() - 2] } else { last };
    let d = match key {
        "acceleration_pole" | "centre" | "diameter" => Length,
        "omega" | "angle_rate" => AngularVelocity,
        "alpha" | "angle_acceleration" => AngularAcceleration,
        k if k.contains("velocity") || k == "speed" || k == "travel_rate" => Velocity,
        k if k.contains("acceleration") => Acceleration,
        "position" | "ic" | "travel" | "s" => Length,
        "force" | "normal" | "tangential" | "friction" | "friction_needed" => Force,
        "couple" | "moment" => Moment,
        "effort" => return Some(vec![Moment, Force]),
        "power" => Power,
        "inertia" => Inertia,
        "mass" => Mass,
        "t" => Time,
        "linear_momentum" => Impulse,
        _ if segs.contains(&"energy") => Energy,
        _ => return None,
    };
    Some(vec![d])
}

// ------------------------------------------------------------------ the generator

/// SplitMix64 (Steele, Lea and Flood 2014; the seeding generator of xoshiro): a 64-bit
/// state advanced by the golden-ratio increment 0x9E3779B97F4A7C15 and mixed by two
/// xor-shift-multiply rounds. Integer arithmetic only, so a seed gives the same stream on
/// every platform.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits over 2⁵³ (exact).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in 0..n (n > 0), by Lemire's multiply-shift (bias below 2⁻⁶⁴·n).
    pub fn below(&mut self, n: u64) -> u64 {
        ((self.next_u64() as u128 * n as u128) >> 64) as u64
    }
}

/// 10^k by repeated multiplication (exact for |k| ≤ 22).
fn pow10(k: u32) -> f64 {
    (0..k).fold(1.0, |p, _| p * 10.0)
}

/// `x` rounded to `digits` significant figures with basic IEEE operations only.
pub fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let a = x.abs();
    let mut e: i32 = 0;
    if a >= 1.0 {
        while e < 300 && a >= pow10(e as u32 + 1) {
            e += 1;
        }
    } else {
        while e > -300 && a * pow10((-e) as u32) < 1.0 {
            e -= 1;
        }
    }
    let k = digits - 1 - e;
    if k >= 0 {
        let s = pow10(k as u32);
        (x * s).round() / s
    } else {
        let s = pow10((-k) as u32);
        (x / s).round() * s
    }
}

// ------------------------------------------------------------------ a validated exercise

/// A parameter, resolved.
#[derive(Clone, Debug)]
struct Param {
    spec: ParameterSpec,
    /// Each slot with its factor.
    slots: Vec<(study::Param, f64)>,
}

/// A validated exercise file.
#[derive(Clone, Debug)]
pub struct Exercise {
    /// The file, parsed.
    pub spec: ExerciseSpec,
    /// The scene's JSON (inline or read from `scene_file`).
    pub scene: Value,
    params: Vec<Param>,
    at: Instant,
    dims: Vec<Dimension>,
}

fn problem(path: impl Into<String>, message: impl Into<String>) -> Problem {
    Problem { path: path.into(), message: message.into() }
}

/// The report of `scene` at `at`.
fn analyze_at(scene: &Scene, at: &Instant) -> Result<crate::Report, String> {
    match at {
        Instant::Time(t) => scene.analyze(*t).map_err(|e| e.to_string()),
        Instant::Event(name) => match scene.analyze_event(name) {
            Ok(Some(r)) => Ok(r),
            Ok(None) => Err(format!("event `{name}` does not happen within the scene's duration")),
            Err(e) => Err(e.to_string()),
        },
    }
}

impl Exercise {
    /// Reads exercise text. `read_scene(name)` returns the text of a `scene_file` (the
    /// caller decides where names are resolved). Every problem is reported with its JSON
    /// path; the scene's own problems under `$.scene` (or the file's name).
    pub fn load(text: &str, read_scene: &dyn Fn(&str) -> Result<String, String>) -> Result<Exercise, SceneError> {
        let (value, mut problems) = crate::json::parse(text);
        let value = match value {
            Ok(v) => v,
            Err(e) => {
                problems.push(problem("$", format!("not valid JSON: {e}")));
                return Err(SceneError { problems });
            }
        };
        match value.get("format").and_then(Value::as_str) {
            Some(FORMAT) => {}
            Some(other) => problems.push(problem("$.format", format!("expected \"{FORMAT}\", found \"{other}\""))),
            None => problems.push(problem("$.format", format!("missing field `format` (must be \"{FORMAT}\")"))),
        }
        if value.get("version").is_some_and(|v| v.as_u64() != Some(VERSION as u64)) {
            problems.push(problem("$.version", format!("this build reads version {VERSION}")));
        }
        let spec: ExerciseSpec = match serde_path_to_error::deserialize(&value) {
            Ok(s) => s,
            Err(e) => {
                let p = e.path().to_string();
                let at = if p == "." { "$".to_string() } else { format!("$.{p}") };
                problems.push(problem(at, e.into_inner().to_string()));
                return Err(SceneError { problems });
            }
        };
        if !problems.is_empty() {
            return Err(SceneError { problems });
        }
        Exercise::from_spec(spec, read_scene)
    }

    /// Validates a parsed file.
    pub fn from_spec(spec: ExerciseSpec, read_scene: &dyn Fn(&str) -> Result<String, String>) -> Result<Exercise, SceneError> {
        let mut problems = Vec::new();
        let fail = |problems: Vec<Problem>| Err(SceneError { problems });
        // The scene.
        let (scene, where_) = match (&spec.scene, &spec.scene_file) {
            (Some(s), None) => (s.clone(), "$.scene".to_string()),
            (None, Some(f)) => match read_scene(f) {
                Ok(text) => match crate::json::parse(&text).0 {
                    Ok(v) => (v, f.clone()),
                    Err(e) => return fail(vec![problem("$.scene_file", format!("{f}: not valid JSON: {e}"))]),
                },
                Err(e) => return fail(vec![problem("$.scene_file", format!("cannot read {f}: {e}"))]),
            },
            (Some(_), Some(_)) => return fail(vec![problem("$", "give `scene` or `scene_file`, not both")]),
            (None, None) => return fail(vec![problem("$", "missing the scene: give `scene` (inline) or `scene_file`")]),
        };
        let base = match crate::scene::load_value(&scene) {
            Ok(s) => s,
            Err(e) => {
                let problems = e
                    .problems
                    .into_iter()
                    .map(|p| {
                        let rest = p.path.strip_prefix('$').unwrap_or(&p.path);
                        if where_.starts_with('$') {
                            problem(format!("{where_}{rest}"), p.message)
                        } else {
                            problem("$.scene_file", format!("{where_}: ${rest}: {}", p.message))
                        }
                    })
                    .collect();
                return fail(problems);
            }
        };
        // Parameters.
        let mut params = Vec::new();
        for (i, p) in spec.parameters.iter().enumerate() {
            let here = format!("$.parameters[{i}]");
            if p.name.is_empty() || !p.name.chars().all(|c| c.is_alphanumeric() || c == '_') {
                problems.push(problem(format!("{here}.name"), format!("`{}` is not a name (letters, digits and _)", p.name)));
            }
            if spec.parameters[..i].iter().any(|q| q.name == p.name) {
                problems.push(problem(format!("{here}.name"), format!("a second parameter named `{}`", p.name)));
            }
            let mut slots = Vec::new();
            let mut first: Option<f64> = None;
            let many = matches!(p.pointer, Pointers::Many(_));
            let list = p.pointer.list();
            if list.is_empty() {
                problems.push(problem(format!("{here}.pointer"), "no pointer given"));
            }
            for (j, &(ptr, k)) in list.iter().enumerate() {
                let at = if many { format!("{here}.pointer[{j}]") } else { format!("{here}.pointer") };
                if !(k.is_finite() && k != 0.0) {
                    problems.push(problem(format!("{at}.times"), format!("{k} is not a factor (a finite number, not zero)")));
                    continue;
                }
                match study::resolve(&scene, ptr) {
                    Ok(slot) => {
                        let v = slot.get(&scene).map(|v| v / k);
                        match (first, v) {
                            (None, Some(v)) => first = Some(v),
                            (Some(a), Some(b)) if (a - b).abs() > 1e-9 * a.abs().max(b.abs()).max(1.0) => {
                                let m = if k == 1.0 {
                                    format!("`{ptr}` is {b} but the first pointer is {a}: a parameter sets every pointer to one value")
                                } else {
                                    format!("`{ptr}` is {} = {k} × {b}, but the first pointer gives {a}: a parameter sets every pointer to its factor times one value", b * k)
                                };
                                problems.push(problem(at.clone(), m));
                            }
                            _ => {}
                        }
                        slots.push((slot, k));
                    }
                    Err(m) => problems.push(problem(at, format!("scene parameter `{ptr}`: {m}"))),
                }
            }
            match (&p.range, &p.values) {
                (Some(_), Some(_)) => problems.push(problem(here.clone(), "give `range` or `values`, not both")),
                (None, None) => problems.push(problem(here.clone(), "give a `range` [a, b] or a list of `values`")),
                (Some([a, b]), None) => {
                    if !(a.is_finite() && b.is_finite() && a < b) {
                        problems.push(problem(format!("{here}.range"), format!("[{a}, {b}] is not a range: two finite numbers, the first below the second")));
                    } else if let Some(s) = p.step {
                        if !(s.is_finite() && s > 0.0 && s <= b - a) {
                            problems.push(problem(format!("{here}.step"), format!("{s} is not a step of [{a}, {b}]: a positive number at most {}", b - a)));
                        } else if (b - a) / s > 1e9 {
                            problems.push(problem(format!("{here}.step"), "more than 10⁹ steps in the range"));
                        }
                    }
                }
                (None, Some(vals)) => {
                    if vals.is_empty() {
                        problems.push(problem(format!("{here}.values"), "the list is empty"));
                    }
                    if let Some(k) = vals.iter().position(|v| !v.is_finite()) {
                        problems.push(problem(format!("{here}.values[{k}]"), "not a finite number"));
                    }
                    if p.step.is_some() {
                        problems.push(problem(format!("{here}.step"), "a step goes with a `range`, not with `values`"));
                    }
                }
            }
            params.push(Param { spec: p.clone(), slots });
        }
        for (i, r) in spec.constraints.iter().enumerate() {
            let (Relation::Less(pair) | Relation::Greater(pair)) = r;
            for (j, n) in pair.iter().enumerate() {
                if !spec.parameters.iter().any(|p| &p.name == n) {
                    let kind = if matches!(r, Relation::Less(_)) { "less" } else { "greater" };
                    problems.push(problem(format!("$.constraints[{i}].{kind}[{j}]"), format!("no parameter named `{n}`")));
                }
            }
        }
        // The instant.
        let at = match (&spec.at.t, &spec.at.event) {
            (Some(t), None) if t.is_finite() => Some(Instant::Time(*t)),
            (Some(t), None) => {
                problems.push(problem("$.at.t", format!("{t} is not a finite time")));
                None
            }
            (None, Some(e)) => Some(Instant::Event(e.clone())),
            _ => {
                problems.push(problem("$.at", "give `t` (seconds) or `event` (a name), one of the two"));
                None
            }
        };
        // The base report, for the paths.
        let report = match &at {
            Some(at) => match analyze_at(&base, at) {
                Ok(r) => crate::path::report_json(&r).ok(),
                Err(e) => {
                    problems.push(problem("$.at", format!("the scene as written cannot be analyzed at {at}: {e}")));
                    None
                }
            },
            None => None,
        };
        // The asked quantities.
        if spec.asked.is_empty() {
            problems.push(problem("$.asked", "ask for at least one quantity"));
        }
        let mut dims = Vec::new();
        for (i, a) in spec.asked.iter().enumerate() {
            let here = format!("$.asked[{i}]");
            if a.name.is_empty() || spec.asked[..i].iter().any(|b| b.name == a.name) {
                problems.push(problem(format!("{here}.name"), format!("`{}`: each asked quantity needs a name of its own", a.name)));
            }
            let dim = match unit(&a.unit) {
                None => {
                    problems.push(problem(format!("{here}.unit"), format!("unknown unit `{}`", a.unit)));
                    Dimension::Length
                }
                Some((d, f)) => {
                    if f != 1.0 {
                        problems.push(problem(
                            format!("{here}.unit"),
                            format!("`{}` is not the SI unit of {}: write its SI unit; students may answer in {}", a.unit, d.words(), d.units()),
                        ));
                    }
                    if let Some(ds) = path_dimensions(&a.path) {
                        if !ds.contains(&d) {
                            let names: Vec<&str> = ds.iter().map(|d| d.words()).collect();
                            problems
                                .push(problem(format!("{here}.unit"), format!("`{}` is {}, but `{}` is {}", a.unit, d.words(), a.path, names.join(" or "))));
                        }
                    }
                    d
                }
            };
            if let Some(r) = &report {
                let read = match a.direction {
                    Some(Direction::Components) => path::value(r, &format!("{}/x", a.path)).and_then(|_| path::value(r, &format!("{}/y", a.path))),
                    _ => path::value(r, &a.path),
                };
                if let Err(e) = read {
                    let hint = if a.direction == Some(Direction::Components) { " (with `components`, the path names a vector)" } else { "" };
                    problems.push(problem(format!("{here}.path"), format!("{e}{hint}")));
                }
            }
            if a.direction == Some(Direction::Sign) && !dim.is_angular() {
                problems.push(problem(format!("{here}.direction"), format!("a sense (CW/CCW) is for rotations; `{}` is {}", a.path, dim.words())));
            }
            if let Some(t) = &a.tolerance {
                for (k, v) in [("relative", t.relative), ("absolute", t.absolute)] {
                    if let Some(v) = v {
                        if !(v.is_finite() && v >= 0.0) {
                            problems.push(problem(format!("{here}.tolerance.{k}"), format!("{v} is not a tolerance (a number ≥ 0)")));
                        }
                    }
                }
                let (r, ab) = t.bounds();
                if r == 0.0 && ab == 0.0 {
                    problems.push(problem(format!("{here}.tolerance"), "a zero tolerance accepts no answer"));
                }
            }
            dims.push(dim);
        }
        for (i, p) in spec.predict.iter().enumerate() {
            let here = format!("$.predict[{i}]");
            if p.name.is_empty() || spec.predict[..i].iter().any(|q| q.name == p.name) {
                problems.push(problem(format!("{here}.name"), format!("`{}`: each prediction needs a name of its own", p.name)));
            }
            let moving = || base.model.bodies.iter().filter(|b| b.name != "ground");
            if !moving().any(|b| b.name == p.body) {
                let names: Vec<String> = moving().map(|b| format!("`{}`", b.name)).collect();
                problems.push(problem(format!("{here}.body"), format!("no body named `{}`; the scene has {}", p.body, names.join(", "))));
            }
            if let Some(t) = p.tolerance {
                if !(t.is_finite() && t > 0.0 && t < 1.0) {
                    problems
                        .push(problem(format!("{here}.tolerance"), format!("{t} is not a tolerance: a fraction of the mechanism's size, above 0 and below 1")));
                }
            }
        }
        if !problems.is_empty() {
            return fail(problems);
        }
        let at = at.unwrap_or_default();
        Ok(Exercise { spec, scene, params, at, dims })
    }

    /// Where the questions are asked.
    pub fn at(&self) -> &Instant {
        &self.at
    }

    /// One draw of the parameter values from `rng`.
    fn draw(&self, rng: &mut SplitMix64) -> IndexMap<String, f64> {
        let mut out = IndexMap::new();
        for p in &self.params {
            let s = &p.spec;
            let x = match (&s.values, &s.range) {
                (Some(v), _) => v[rng.below(v.len() as u64) as usize],
                (None, Some([a, b])) => match s.step {
                    Some(step) => {
                        let n = ((b - a) / step + 1e-9).floor() as u64;
                        round_sig(a + rng.below(n + 1) as f64 * step, 12)
                    }
                    None => round_sig(a + rng.next_f64() * (b - a), 3).clamp(*a, *b),
                },
                (None, None) => 0.0,
            };
            out.insert(s.name.clone(), x);
        }
        out
    }

    /// The variant of `seed`: the first draw of its stream that qualifies.
    pub fn variant(&self, seed: u64) -> Result<Variant, NoVariant> {
        let mut rng = SplitMix64::new(seed);
        // A few reasons at most: a list, not a map (which would cost the browser bundle a
        // hash table of its own).
        let mut reasons: Vec<Rejection> = Vec::new();
        for attempt in 0..MAX_TRIES {
            let values = self.draw(&mut rng);
            match self.try_values(&values) {
                Ok(mut v) => {
                    v.seed = seed;
                    v.attempt = attempt;
                    return Ok(v);
                }
                Err((why, example)) => match reasons.iter_mut().find(|r| r.why == why) {
                    Some(r) => r.count += 1,
                    None => reasons.push(Rejection { why, count: 1, example }),
                },
            }
        }
        Err(NoVariant { seed, tries: MAX_TRIES, reasons })
    }

    /// The variants of the seeds `first`, `first + 1`, … (`n` of them): a numbered set.
    pub fn variants(&self, first: u64, n: usize) -> Result<Vec<Variant>, NoVariant> {
        (0..n as u64).map(|k| self.variant(first.saturating_add(k))).collect()
    }

    /// The variant at given parameter values (any values, drawn or not), or why it does not
    /// qualify: (the reason, a detail).
    pub fn try_values(&self, values: &IndexMap<String, f64>) -> Result<Variant, (String, String)> {
        let get = |n: &str| values.get(n).copied().unwrap_or(f64::NAN);
        for r in &self.spec.constraints {
            let (ok, [a, b], word) = match r {
                Relation::Less(p) => (get(&p[0]) < get(&p[1]), p, "<"),
                Relation::Greater(p) => (get(&p[0]) > get(&p[1]), p, ">"),
            };
            if !ok {
                return Err((format!("the constraint {a} {word} {b} fails"), format!("{a} = {}, {b} = {}", get(a), get(b))));
            }
        }
        let mut root = self.scene.clone();
        for p in &self.params {
            let x = get(&p.spec.name);
            for (slot, k) in &p.slots {
                slot.set(&mut root, x * k).map_err(|e| ("a parameter cannot be set".to_string(), e))?;
            }
        }
        let scene = crate::scene::load_value(&root).map_err(|e| ("the scene does not load or assemble".to_string(), e.to_string()))?;
        if let Some(w) = scene.warnings.first() {
            return Err(("the drawn pose does not hold its joints".into(), w.clone()));
        }
        let report = analyze_at(&scene, &self.at).map_err(|e| ("the instant cannot be solved".to_string(), e))?;
        let rv = crate::path::report_json(&report).map_err(|e| ("the report does not serialize".to_string(), e.to_string()))?;
        let all = numbers_with_norms(&rv);
        let mut answers = Vec::new();
        for (a, &dim) in self.spec.asked.iter().zip(&self.dims) {
            let read = |p: &str| path::value(&rv, p).map_err(|e| ("an answer is not defined here".to_string(), e.to_string()));
            let (value, vector) = if a.direction == Some(Direction::Components) {
                let v = [read(&format!("{}/x", a.path))?, read(&format!("{}/y", a.path))?];
                (v[0].hypot(v[1]), Some(v))
            } else {
                (read(&a.path)?, None)
            };
            if !value.is_finite() {
                return Err(("an answer is not finite".into(), format!("{} = {value}", a.path)));
            }
            let same: Vec<&(String, f64)> = all.iter().filter(|(p, _)| path_dimensions(p).is_some_and(|d| d.contains(&dim))).collect();
            let scale = same.iter().map(|(_, v)| v.abs()).fold(value.abs(), f64::max);
            if value.abs() <= 1e-6 * scale || value.abs() < 1e-12 {
                return Err(("an answer is zero or negligible".into(), format!("{} = {value:e} (largest of its kind {scale:e})", a.path)));
            }
            let (relative, absolute) = a.tolerance.unwrap_or(Tolerance { relative: None, absolute: None }).bounds();
            let others = if vector.is_none() { others(&a.path, value, &same, relative, absolute) } else { Vec::new() };
            answers.push(Answer {
                name: a.name.clone(),
                label: if a.label.is_empty() { a.name.clone() } else { a.label.clone() },
                path: a.path.clone(),
                value,
                vector,
                unit: a.unit.clone(),
                dimension: dim,
                direction: a.direction,
                relative,
                absolute,
                scale,
                others,
                units: dim.unit_list().iter().map(|u| u.to_string()).collect(),
                convention: convention(&a.path, dim, a.direction),
                text: answer_text(value, vector, &a.unit, a.direction),
            });
        }
        if !scene.is_dynamic() {
            let h = 1e-4;
            for t in [report.t - h, report.t + h] {
                let r = scene.analyze(t).map_err(|e| ("it is near a limit position (the neighbouring instants do not solve)".to_string(), e.to_string()))?;
                let r = crate::path::report_json(&r).map_err(|e| ("the report does not serialize".to_string(), e.to_string()))?;
                for a in &answers {
                    let v = match a.vector {
                        Some(_) => path::value(&r, &format!("{}/x", a.path)).and_then(|x| path::value(&r, &format!("{}/y", a.path)).map(|y| x.hypot(y))),
                        None => path::value(&r, &a.path),
                    };
                    let v = v.map_err(|e| ("an answer is not defined near the instant".to_string(), e.to_string()))?;
                    if !v.is_finite() || (v - a.value).abs() > 0.01 * (a.value.abs() + 1e-3 * a.scale) {
                        return Err((
                            "it is near a limit position (an answer changes by over 1 % in 10⁻⁴ s)".into(),
                            format!("{} = {} at t = {}, {} at t = {t}", a.path, a.value, report.t, v),
                        ));
                    }
                }
            }
        }
        let mut predict = Vec::new();
        for p in &self.spec.predict {
            predict.push(prediction(p, &report)?);
        }
        let mut given = self.spec.given.clone();
        for p in &self.params {
            let x = get(&p.spec.name);
            let shown = if p.spec.unit.is_empty() { format!("{x}") } else { format!("{x} {}", p.spec.unit) };
            given = given.replace(&format!("{{{}}}", p.spec.name), &shown);
        }
        Ok(Variant {
            seed: 0,
            attempt: 0,
            title: self.spec.title.clone(),
            values: values.clone(),
            scene: root,
            at: self.at.clone(),
            t: report.t,
            given,
            answers,
            hints: self.spec.hints.clone(),
            predict,
        })
    }
}

/// The size of the mechanism in `report`: the diagonal of the box of its named points, and
/// that box's centre.
pub fn mechanism_size(report: &crate::Report) -> (f64, [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in report.points.values() {
        for k in 0..2 {
            lo[k] = lo[k].min(p.position[k]);
            hi[k] = hi[k].max(p.position[k]);
        }
    }
    if !lo[0].is_finite() {
        return (0.0, [0.0, 0.0]);
    }
    ((hi[0] - lo[0]).hypot(hi[1] - lo[1]), [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0])
}

/// The prediction `p` at the variant's `report`, or why the variant does not qualify for it.
fn prediction(p: &PredictSpec, report: &crate::Report) -> Result<Prediction, (String, String)> {
    let label = if p.label.is_empty() { format!("the instantaneous centre of {}", p.body) } else { p.label.clone() };
    let (size, c) = mechanism_size(report);
    let body = report.bodies.get(&p.body).ok_or_else(|| ("a predicted body is not in the report".to_string(), p.body.clone()))?;
    let Some(ic) = body.ic.filter(|q| q[0].is_finite() && q[1].is_finite()) else {
        return Err((format!("{label} is at infinity or undefined (the body translates or is at rest)"), format!("ω_{} = {}", p.body, body.omega)));
    };
    let half = PREDICT_FRAME * size;
    let frame = [[c[0] - half, c[1] - half], [c[0] + half, c[1] + half]];
    if size.is_nan() || size <= 0.0 || (0..2).any(|k| ic[k] < frame[0][k] || ic[k] > frame[1][k]) {
        return Err((
            format!("{label} lies outside the figure"),
            format!("({}, {}) m; the figure spans ({}, {}) to ({}, {}) m", ic[0], ic[1], frame[0][0], frame[0][1], frame[1][0], frame[1][1]),
        ));
    }
    Ok(Prediction { name: p.name.clone(), label, kind: p.kind, body: p.body.clone(), ic, size, frame, tolerance: p.tolerance.unwrap_or(PREDICT_TOLERANCE) })
}

/// Every number of a report by path, with `…/norm` added for each vector.
fn numbers_with_norms(r: &Value) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for p in path::numbers(r) {
        if let Ok(v) = path::value(r, &p) {
            out.push((p.clone(), v));
        }
        if let Some(base) = p.strip_suffix("/x") {
            let n = format!("{base}/norm");
            if let Ok(v) = path::value(r, &n) {
                out.push((n, v));
            }
        }
    }
    out
}

/// The numbers of the same kind as `path` for another body or point: the same path with one
/// segment (a name) changed, of the same dimension, and not equal to `value` (a point shared
/// by two bodies is the same point).
fn others(path: &str, value: f64, same: &[&(String, f64)], relative: f64, absolute: f64) -> Vec<Other> {
    let segs: Vec<&str> = path.trim_start_matches('/').split('/').collect();
    same.iter()
        .filter(|(p, v)| {
            let s: Vec<&str> = p.split('/').collect();
            s.len() == segs.len()
                && s.last() == segs.last()
                && s.iter().zip(&segs).filter(|(a, b)| a != b).count() == 1
                && !within(*v, value, relative, absolute)
                && v.is_finite()
        })
        .map(|(p, v)| Other { path: p.clone(), value: *v })
        .collect()
}

fn within(x: f64, v: f64, relative: f64, absolute: f64) -> bool {
    (x - v).abs() <= (relative * v.abs()).max(absolute) + 1e-12 * v.abs()
}

/// No draw of a seed's stream qualified.
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize)]
#[error("{}", no_variant(.seed, *.tries, .reasons))]
pub struct NoVariant {
    /// The seed.
    pub seed: u64,
    /// Draws made.
    pub tries: usize,
    /// Why draws were rejected, with counts.
    pub reasons: Vec<Rejection>,
}

/// A reason draws were rejected.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Rejection {
    /// The reason.
    pub why: String,
    /// How many draws it rejected.
    pub count: usize,
    /// The first such draw's detail.
    pub example: String,
}

fn no_variant(seed: &u64, tries: usize, reasons: &[Rejection]) -> String {
    let mut s = format!("no variant qualifies for seed {seed}: all {tries} draws were rejected:");
    for r in reasons {
        s.push_str(&format!("\n  {} × {} (e.g. {})", r.count, r.why, r.example));
    }
    s
}

// ------------------------------------------------------------------ a variant

/// One variant of an exercise: `rbkin exercise --json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Variant {
    /// The seed.
    pub seed: u64,
    /// Which draw of the seed's stream (0 = the first) qualified.
    pub attempt: usize,
    /// The family's title.
    pub title: String,
    /// The parameter values, scene units.
    pub values: IndexMap<String, f64>,
    /// The scene with the values set.
    pub scene: Value,
    /// Where the questions are asked.
    pub at: Instant,
    /// The time of that instant, s (an event's, where they are asked at one).
    pub t: f64,
    /// The given text with the values filled in.
    pub given: String,
    /// The answers, SI.
    pub answers: Vec<Answer>,
    /// Hints.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hints: Vec<String>,
    /// The predictions, with what they are scored against.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub predict: Vec<Prediction>,
}

/// A prediction of a variant: where the point is and the scale it is judged on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Prediction {
    /// Name.
    pub name: String,
    /// How messages name it.
    pub label: String,
    /// What is predicted.
    pub kind: PredictKind,
    /// The body.
    pub body: String,
    /// The instantaneous centre, world m.
    pub ic: [f64; 2],
    /// The mechanism's size (the diagonal of the box of its points), m.
    pub size: f64,
    /// The square the prediction is asked in, m: its lower-left and upper-right corners (the
    /// box of the mechanism's points, centred, widened to [`PREDICT_FRAME`] sizes each way);
    /// a page shows at least this much.
    pub frame: [[f64; 2]; 2],
    /// A point within `tolerance · size` of the centre is right.
    pub tolerance: f64,
}

/// The expected answer to one asked quantity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Answer {
    /// Name.
    pub name: String,
    /// How messages name it.
    pub label: String,
    /// Report path.
    pub path: String,
    /// The value, SI (the vector's length for `components`).
    pub value: f64,
    /// The components, for `components`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vector: Option<[f64; 2]>,
    /// SI unit.
    pub unit: String,
    /// Its dimension.
    pub dimension: Dimension,
    /// How its direction is given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Direction>,
    /// Relative tolerance.
    pub relative: f64,
    /// Absolute tolerance, SI.
    pub absolute: f64,
    /// The largest number of its kind in the report (what "negligible" is measured against).
    pub scale: f64,
    /// The same quantity of the other bodies and points, for naming a mix-up.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub others: Vec<Other>,
    /// The units it may be answered in, its SI unit first.
    pub units: Vec<String>,
    /// How its sign or direction is given, in words.
    pub convention: String,
    /// The expected answer as a student would write it (four significant figures, SI, with
    /// its sense or components).
    pub text: String,
}

/// How the answer at `path` of `dim` with `direction` gives its sign, in words.
fn convention(path: &str, dim: Dimension, direction: Option<Direction>) -> String {
    let last = path.rsplit('/').next().unwrap_or("");
    match direction {
        Some(Direction::Sign) => "a magnitude and a sense: CW (clockwise) or CCW (counter-clockwise)".into(),
        Some(Direction::Components) => "the components (x, y): x to the right, y up".into(),
        None if last == "norm" || last == "speed" => "a magnitude (not negative)".into(),
        None if last == "x" => "the x component: positive to the right".into(),
        None if last == "y" => "the y component: positive upwards".into(),
        None if dim.is_angular() => "a signed number: counter-clockwise positive".into(),
        None => "a signed number".into(),
    }
}

/// The expected answer of `value` (or `vector`) as a student would write it.
fn answer_text(value: f64, vector: Option<[f64; 2]>, unit: &str, direction: Option<Direction>) -> String {
    let unit = Dimension::unit_list(match self::unit(unit) {
        Some((d, _)) => d,
        None => return format!("{} {unit}", show(value)),
    })[0];
    match (vector, direction) {
        (Some([x, y]), _) => format!("({}, {}) {unit}", show(x), show(y)),
        (None, Some(Direction::Sign)) => format!("{} {unit} {}", show(value.abs()), if value < 0.0 { "CW" } else { "CCW" }),
        _ => format!("{} {unit}", show(value)),
    }
}

/// A number of the same kind elsewhere in the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Other {
    /// Report path.
    pub path: String,
    /// Value, SI.
    pub value: f64,
}

impl Variant {
    /// The answer named `name`.
    pub fn answer(&self, name: &str) -> Option<&Answer> {
        self.answers.iter().find(|a| a.name == name)
    }
}

// ------------------------------------------------------------------ checking

/// A slip the checker names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Slip {
    /// The magnitude is right; the sign is not.
    Sign,
    /// The magnitude is right; the sense (CW/CCW) is not.
    Sense,
    /// Off by a unit factor (100, 1000, 2π, 180/π, 60, …).
    UnitFactor,
    /// The value of another body or point of the report.
    OtherQuantity,
    /// The magnitude (or one component) is right, a component is not.
    Component,
    /// A unit of another dimension (not counted as an answer).
    Dimension,
    /// The text is not an answer (not counted).
    Unreadable,
}

/// What the checker says of an answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Feedback {
    /// The asked quantity's name.
    pub asked: String,
    /// Within tolerance.
    pub correct: bool,
    /// The text was read as an answer of the right kind; `false` for a wrong dimension or an
    /// unreadable text, which is not a wrong answer.
    pub valid: bool,
    /// In words.
    pub message: String,
    /// The slip, when one is seen.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slip: Option<Slip>,
    /// The answer as read, SI (signed; the length for components).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub read: Option<f64>,
    /// What was assumed in reading it (a missing unit or sense).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// The expected value, SI: given with a correct answer or when revealed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expected: Option<f64>,
}

/// What a student typed, taken apart.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    /// The number or numbers.
    pub numbers: Vec<f64>,
    /// The unit as typed.
    pub unit: Option<String>,
    /// +1 for CCW, −1 for CW.
    pub sense: Option<f64>,
}

/// The longest prefix of `s` that is a number, and the rest.
fn number_prefix(s: &str) -> Option<(f64, &str)> {
    let b = s.as_bytes();
    let mut end = 0;
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
        end = i;
    }
    if end > 0 && i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let start = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > start {
            end = j;
        }
    }
    // Read as JSON reads a number (the parser the loader already has: the browser bundle
    // carries no second one), once the forms JSON does not allow are written its way:
    // `+1`, `.5`, `5.`, `05`.
    let t = &s[..end];
    let (sign, digits) = match t.as_bytes().first() {
        Some(b'-') => ("-", &t[1..]),
        Some(b'+') => ("", &t[1..]),
        _ => ("", t),
    };
    let (mantissa, exponent) = digits.split_at(digits.find(['e', 'E']).unwrap_or(digits.len()));
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let int = int.trim_start_matches('0');
    if frac.contains('.') || (int.is_empty() && frac.is_empty() && !mantissa.contains('0')) {
        return None;
    }
    let json = format!("{sign}{}{}{frac}{exponent}", if int.is_empty() { "0" } else { int }, if frac.is_empty() { "" } else { "." });
    let x: f64 = serde_json::from_str(&json).ok()?;
    x.is_finite().then_some((x, &s[end..]))
}

/// Reads an answer: `1.5 rad/s CW`, `-37.5 cm/s`, `(−0.225, 0.3) m/s`, `0.2 m/s, 0.3 m/s`.
pub fn read_answer(input: &str) -> Result<Reading, String> {
    let text = input.trim().replace('−', "-");
    let mut sense = None;
    let mut kept = Vec::new();
    for word in text.split_whitespace() {
        let w = word.trim_matches(|c: char| c == ',' || c == ';' || c == '(' || c == ')').to_ascii_lowercase();
        let s = match w.as_str() {
            "cw" | "clockwise" => Some(-1.0),
            "ccw" | "counterclockwise" | "counter-clockwise" | "anticlockwise" | "anti-clockwise" | "acw" => Some(1.0),
            _ => None,
        };
        match s {
            Some(s) if sense.is_some_and(|t| t != s) => return Err("both senses given (CW and CCW)".into()),
            Some(s) => sense = Some(s),
            None => kept.push(word),
        }
    }
    let text = kept.join(" ");
    if text.is_empty() {
        return Err("no number given".into());
    }
    let (inner, tail) = match text.strip_prefix('(').or_else(|| text.strip_prefix('[')) {
        Some(rest) => match rest.find([')', ']']) {
            Some(k) => (rest[..k].to_string(), rest[k + 1..].trim().to_string()),
            None => return Err("an opening bracket without its closing one".into()),
        },
        None => (text.clone(), String::new()),
    };
    let mut numbers = Vec::new();
    let mut unit: Option<String> = None;
    for part in inner.split([',', ';']) {
        let part = part.trim();
        let (x, rest) = number_prefix(part).ok_or_else(|| format!("`{part}` does not start with a number"))?;
        numbers.push(x);
        let rest = rest.trim();
        if !rest.is_empty() {
            if unit.as_deref().is_some_and(|u| normalize_unit(u) != normalize_unit(rest)) {
                return Err(format!("two units given ({} and {rest}); give one", unit.unwrap_or_default()));
            }
            unit = Some(rest.to_string());
        }
    }
    if !tail.is_empty() {
        if unit.is_some() {
            return Err("a unit inside the brackets and another after them".into());
        }
        unit = Some(tail);
    }
    Ok(Reading { numbers, unit, sense })
}

fn invalid(asked: &str, slip: Slip, message: String) -> Feedback {
    Feedback { asked: asked.into(), correct: false, valid: false, message, slip: Some(slip), read: None, notes: Vec::new(), expected: None }
}

/// A number for messages: four significant figures.
fn show(x: f64) -> String {
    let r = round_sig(x, 4);
    format!("{r}")
}

/// Unit factors a slip may be off by, with what they suggest.
fn factors() -> [(f64, &'static str); 7] {
    [
        (100.0, "100 (centimetres and metres?)"),
        (1000.0, "1000 (millimetres and metres, or a kilo-?)"),
        (2.0 * PI, "2π (revolutions and radians?)"),
        (180.0 / PI, "180/π (degrees and radians?)"),
        (60.0, "60 (per minute and per second?)"),
        (60.0 / (2.0 * PI), "60/(2π) (rpm and rad/s?)"),
        (3.6, "3.6 (km/h and m/s?)"),
    ]
}

/// Checks the student's `input` for the asked quantity `asked` of `variant`.
pub fn check_answer(variant: &Variant, asked: &str, input: &str) -> Feedback {
    let Some(a) = variant.answer(asked) else {
        let names: Vec<String> = variant.answers.iter().map(|a| format!("`{}`", a.name)).collect();
        return invalid(asked, Slip::Unreadable, format!("nothing is asked as `{asked}`; the exercise asks {}", names.join(", ")));
    };
    let label = &a.label;
    let r = match read_answer(input) {
        Ok(r) => r,
        Err(e) => return invalid(asked, Slip::Unreadable, format!("`{input}` is not an answer: {e}")),
    };
    let mut notes = Vec::new();
    let factor = match &r.unit {
        Some(u) => match unit(u) {
            None => {
                return invalid(
                    asked,
                    Slip::Unreadable,
                    format!("`{u}` is not a unit I know; {label} is {}: give {}", a.dimension.words(), a.dimension.units()),
                )
            }
            Some((d, _)) if d != a.dimension => {
                return invalid(asked, Slip::Dimension, format!("{u} is {}; {label} is {}: give {}", d.words(), a.dimension.words(), a.dimension.units()))
            }
            Some((_, f)) => f,
        },
        None => {
            notes.push(format!("no unit given: read as {}", a.unit));
            1.0
        }
    };
    let components = a.direction == Some(Direction::Components);
    let want = if components { 2 } else { 1 };
    if r.numbers.len() != want {
        let m = if components { format!("give both components of {label}, as (x, y) with a unit") } else { format!("give one number for {label}") };
        return invalid(asked, Slip::Unreadable, m);
    }
    if r.sense.is_some() {
        if components || !a.dimension.is_angular() {
            return invalid(asked, Slip::Unreadable, format!("a sense (CW/CCW) is for rotations; {label} is {}", a.dimension.words()));
        }
        if r.numbers[0] < 0.0 {
            return invalid(asked, Slip::Unreadable, "give a magnitude with its sense (e.g. 1.5 rad/s CW), not a negative number and a sense".into());
        }
    } else if a.direction == Some(Direction::Sign) && r.numbers[0] != 0.0 {
        notes.push("no sense given (CW or CCW): the sign was read as counter-clockwise positive".into());
    }
    let sensed = r.sense.is_some() || a.direction == Some(Direction::Sign);
    let within_a = |x: f64| within(x, a.value, a.relative, a.absolute);
    let done = |correct: bool, message: String, slip: Option<Slip>, read: f64, notes: Vec<String>| Feedback {
        asked: asked.into(),
        correct,
        valid: true,
        message,
        slip,
        read: Some(read),
        notes,
        expected: correct.then_some(a.value),
    };
    if let Some(v) = a.vector {
        let g = [r.numbers[0] * factor, r.numbers[1] * factor];
        let tol = (a.relative * a.value).max(a.absolute) + 1e-12 * a.value;
        let ok = |x: f64, y: f64| (x - y).abs() <= tol;
        let len = g[0].hypot(g[1]);
        if ok(g[0], v[0]) && ok(g[1], v[1]) {
            return done(true, format!("correct: {label} = ({}, {}) {}", show(g[0]), show(g[1]), a.unit), None, len, notes);
        }
        if ok(-g[0], v[0]) && ok(-g[1], v[1]) {
            return done(false, format!("both components of {label} have the wrong sign: the vector points the other way"), Some(Slip::Sign), len, notes);
        }
        for (f, why) in factors() {
            if (ok(g[0] / f, v[0]) && ok(g[1] / f, v[1])) || (ok(g[0] * f, v[0]) && ok(g[1] * f, v[1])) {
                return done(false, format!("{label} is off by a factor of {why}"), Some(Slip::UnitFactor), len, notes);
            }
        }
        let m = match (ok(g[0], v[0]), ok(g[1], v[1])) {
            (true, false) if ok(-g[1], v[1]) => Some("x is right; y has the wrong sign"),
            (false, true) if ok(-g[0], v[0]) => Some("y is right; x has the wrong sign"),
            (true, false) => Some("x is right; y is not"),
            (false, true) => Some("y is right; x is not"),
            _ if ok(g[0], v[1]) && ok(g[1], v[0]) => Some("the components are swapped"),
            _ if within(len, a.value, a.relative, a.absolute) => Some("the magnitude is right but the direction is not"),
            _ => None,
        };
        return match m {
            Some(m) => done(false, format!("{label}: {m}"), Some(Slip::Component), len, notes),
            None => done(false, format!("{label} is not ({}, {}) {}", show(g[0]), show(g[1]), a.unit), None, len, notes),
        };
    }
    let typed = r.numbers[0] * r.sense.unwrap_or(1.0);
    let x = typed * factor;
    let shown = match r.sense {
        Some(_) => format!("{} {} {}", show(x.abs()), a.unit, if x < 0.0 { "CW" } else { "CCW" }),
        None => format!("{} {}", show(x), a.unit),
    };
    if within_a(x) {
        return done(true, format!("correct: {label} = {shown}"), None, x, notes);
    }
    if x != 0.0 && within_a(-x) {
        let (slip, m) = if sensed {
            (Slip::Sense, format!("the magnitude of {label} is right but the sense is not"))
        } else {
            (Slip::Sign, format!("the magnitude of {label} is right but the sign is not (x right, y up, counter-clockwise positive)"))
        };
        return done(false, m, Some(slip), x, notes);
    }
    for (f, why) in factors() {
        if within_a(x / f) || within_a(x * f) {
            return done(false, format!("{label} is off by a factor of {why}"), Some(Slip::UnitFactor), x, notes);
        }
    }
    for o in &a.others {
        let same = within(x, o.value, a.relative, a.absolute);
        if same || (sensed && within(x.abs(), o.value.abs(), a.relative, a.absolute)) {
            let m = format!("{shown} is the value of `{}`, not of {label} (`{}`)", o.path, a.path);
            return done(false, m, Some(Slip::OtherQuantity), x, notes);
        }
    }
    done(false, format!("{label} is not {shown}"), None, x, notes)
}

/// The expected answer, revealed: [`check_answer`]'s feedback with `expected` set.
pub fn reveal(variant: &Variant, asked: &str, input: &str) -> Feedback {
    let mut f = check_answer(variant, asked, input);
    f.expected = variant.answer(asked).map(|a| a.value);
    f
}

// ------------------------------------------------------------------ predictions

/// How close a predicted point is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Closeness {
    /// Within the tolerance.
    Right,
    /// Within three tolerances.
    Close,
    /// Further.
    Far,
}

/// The score of a predicted point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PredictionScore {
    /// The prediction's name.
    pub name: String,
    /// Within the tolerance.
    pub correct: bool,
    /// Right, close (within three tolerances) or far.
    pub closeness: Closeness,
    /// The point predicted, world m.
    pub guess: [f64; 2],
    /// Where it is, world m.
    pub ic: [f64; 2],
    /// |guess − ic|, m.
    pub distance: f64,
    /// The distance over the mechanism's size.
    pub relative: f64,
    /// In words.
    pub message: String,
}

/// Scores a point `guess` predicted for `target` on a mechanism of `size`: the distance
/// over the size, right within `tolerance`, close within three tolerances.
pub fn score_point(guess: [f64; 2], target: [f64; 2], size: f64, tolerance: f64) -> (Closeness, f64, f64) {
    let distance = (guess[0] - target[0]).hypot(guess[1] - target[1]);
    let relative = if size > 0.0 { distance / size } else { f64::INFINITY };
    let c = if relative <= tolerance {
        Closeness::Right
    } else if relative <= 3.0 * tolerance {
        Closeness::Close
    } else {
        Closeness::Far
    };
    (c, distance, relative)
}

/// Scores the point `guess` (world m) predicted for the prediction `name` of `variant`.
pub fn score_prediction(variant: &Variant, name: &str, guess: [f64; 2]) -> Result<PredictionScore, String> {
    let Some(p) = variant.predict.iter().find(|p| p.name == name) else {
        let names: Vec<String> = variant.predict.iter().map(|p| format!("`{}`", p.name)).collect();
        let asks = if names.is_empty() { "nothing".to_string() } else { names.join(", ") };
        return Err(format!("no prediction is named `{name}`; the exercise asks {asks}"));
    };
    if !(guess[0].is_finite() && guess[1].is_finite()) {
        return Err("the predicted point is not two finite numbers".into());
    }
    let (closeness, distance, relative) = score_point(guess, p.ic, p.size, p.tolerance);
    let pct = |x: f64| format!("{} %", round_sig(100.0 * x, 2));
    let away = format!("{} m from your point, {} of the mechanism's size", show(distance), pct(relative));
    let message = match closeness {
        Closeness::Right => format!("right: {} is {away} (within {})", p.label, pct(p.tolerance)),
        Closeness::Close => format!("close: {} is {away}; within {} counts", p.label, pct(p.tolerance)),
        Closeness::Far => format!("not there: {} is {away}. It lies where the normals to the velocities of two of the body's points meet", p.label),
    };
    Ok(PredictionScore { name: name.into(), correct: closeness == Closeness::Right, closeness, guess, ic: p.ic, distance, relative, message })
}

/// The JSON Schema of exercise files, generated from [`ExerciseSpec`].
pub fn schema() -> Value {
    serde_json::to_value(schemars::schema_for!(ExerciseSpec)).unwrap_or(Value::Null)
}
