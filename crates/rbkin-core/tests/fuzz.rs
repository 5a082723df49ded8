//! Fuzzing the loader and the solvers with proptest.
//!
//! - Arbitrary JSON values (and arbitrary text) fed to [`rbkin_core::load`] never panic.
//! - Mutations of valid scenes (the lecture's `www/scenes/lecture/*.json` and this crate's
//!   `tests/scenes/*.json`): numbers replaced by random f64s (huge, tiny, negative, zero,
//!   slightly perturbed), keys deleted or added, names swapped, array entries duplicated,
//!   values of another type. Whatever loads is solved at a few times, analysed, and every
//!   event is searched for: nothing may panic, and every `Ok` state and report holds only
//!   finite numbers.
//!
//! Cases per property: 256, or `RBKIN_FUZZ_CASES`; the seed is fixed unless
//! `RBKIN_FUZZ_SEED` says otherwise (a number, or `random`). A long run:
//! `RBKIN_FUZZ_CASES=20000 cargo test --release -p rbkin-core --test fuzz -- --nocapture`
//! (the counts of what ran are printed to stderr). A property stops at its first failure;
//! `RBKIN_FUZZ_KNOWN=tolerate` lets the bugs already kept in `regression.rs` pass, so a
//! long run goes on looking for new ones (see [`tolerate_known`]).
//!
//! The continuation solver's work grows with the rotation it has to follow (about one
//! Newton solve per 0.05 rad), so a driver at 1e300 rad/s or a duration of 1e300 s would
//! take up to its cap of a million steps per call (see `regression.rs`,
//! `a_huge_driver_rate_fails_fast`). To keep each case cheap the harness bounds the rotation
//! from the drivers' laws and the stated velocities, and where a time (or a scene's
//! duration) would need more than [`STEP_BUDGET`] steps it uses a shorter one instead;
//! dynamic scenes (simulated) are looked at over short spans. As a safety net each input
//! runs on a worker thread: one that takes longer than the time limit (10 s, 20 s in a
//! debug build, or `RBKIN_FUZZ_TIMEOUT` seconds) is printed and counted, and the run goes
//! on (`RBKIN_FUZZ_STRICT_TIME=1` makes it a failure instead).

mod common;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use rbkin_core::constraint::{ConstraintKind, MotionLaw};
use rbkin_core::{load, Scene, State};
use serde_json::{Map, Number, Value};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Most continuation steps the harness lets one call take (estimated); fewer in a debug
/// build, where a step costs some 50 times more.
const STEP_BUDGET: f64 = if cfg!(debug_assertions) { 150.0 } else { 3000.0 };

fn cases() -> u32 {
    std::env::var("RBKIN_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(256)
}

/// A fixed seed, so that a CI run is repeatable; `RBKIN_FUZZ_SEED=<u64>` picks another and
/// `RBKIN_FUZZ_SEED=random` a fresh one each run.
fn seed() -> RngSeed {
    match std::env::var("RBKIN_FUZZ_SEED") {
        Ok(s) if s == "random" => RngSeed::Random,
        Ok(s) => RngSeed::Fixed(s.parse().expect("RBKIN_FUZZ_SEED is a u64 or `random`")),
        Err(_) => RngSeed::Fixed(0x0072_626b_696e),
    }
}

fn config() -> Config {
    Config { cases: cases(), failure_persistence: None, max_shrink_iters: 4096, rng_seed: seed(), ..Config::default() }
}

// ------------------------------------------------------------------ bookkeeping

#[derive(Default)]
struct Counts {
    inputs: AtomicU64,
    loaded: AtomicU64,
    solves: AtomicU64,
    solves_ok: AtomicU64,
    shortened: AtomicU64,
    events: AtomicU64,
    events_found: AtomicU64,
    timeouts: AtomicU64,
    slowest_us: AtomicU64,
}

impl Counts {
    fn print(&self, what: &str, started: Instant) {
        let g = |a: &AtomicU64| a.load(Relaxed);
        eprintln!(
            "fuzz {what}: {} inputs, {} loaded; {} solves ({} ok, {} at a shortened time); {} event searches ({} found); {} over the time limit; slowest input {:.3} s; total {:.1} s",
            g(&self.inputs),
            g(&self.loaded),
            g(&self.solves),
            g(&self.solves_ok),
            g(&self.shortened),
            g(&self.events),
            g(&self.events_found),
            g(&self.timeouts),
            g(&self.slowest_us) as f64 * 1e-6,
            started.elapsed().as_secs_f64()
        );
    }
}

// ------------------------------------------------------------------ checks on results

/// With `RBKIN_FUZZ_KNOWN=tolerate` the harness lets the bugs already kept in
/// `regression.rs` pass, so that a long run looks for new ones:
/// - an Ok state whose velocities or accelerations overflowed (NaN, ∞, or beyond 1e150),
///   and the report built from it (`overflowing_*_are_an_error_not_nan`,
///   `huge_but_finite_velocities_give_a_finite_report_or_an_error`);
/// - `check: inf` for an instantaneous centre (`a_body_at_rest_has_a_finite_ic_check`,
///   `huge_line_directions_are_normalized_or_rejected`);
/// - the SVD panic "Singular value was NaN"
///   (`a_huge_initial_velocity_in_a_simulation_does_not_panic`).
fn tolerate_known() -> bool {
    static T: OnceLock<bool> = OnceLock::new();
    *T.get_or_init(|| std::env::var("RBKIN_FUZZ_KNOWN").is_ok_and(|v| v == "tolerate"))
}

fn overflowed(s: &State) -> bool {
    s.q.iter().all(|x| x.is_finite()) && s.qd.iter().chain(&s.qdd).any(|x| !(x.abs() <= 1e150))
}

fn finite_state(s: &State, what: &str) -> Result<(), String> {
    if tolerate_known() && overflowed(s) {
        return Ok(());
    }
    let bad = common::non_finite_state(s);
    if bad.is_empty() {
        Ok(())
    } else {
        Err(format!("{what}: the state at t = {} has non-finite numbers: {}", s.t, bad.join(", ")))
    }
}

fn finite_report(s: &State, r: &rbkin_core::Report, what: &str) -> Result<(), String> {
    if tolerate_known() && overflowed(s) {
        return Ok(());
    }
    let mut bad = common::non_finite(r);
    if tolerate_known() {
        bad.retain(|b| !(b.contains(".check = inf") || b.contains(".check = -inf")));
    }
    if bad.is_empty() {
        Ok(())
    } else {
        bad.truncate(8);
        Err(format!("{what}: the report at t = {} has non-finite numbers:\n  {}", r.t, bad.join("\n  ")))
    }
}

// ------------------------------------------------------------------ how much work a time needs

/// Upper bounds of |f'| and |f''| of a law over [−t, t].
fn law_bounds(law: &MotionLaw, t: f64) -> (f64, f64) {
    let t1 = t.abs().max(1.0);
    match law {
        MotionLaw::Constant { .. } => (0.0, 0.0),
        MotionLaw::Rate { rate, .. } => (rate.abs(), 0.0),
        MotionLaw::Acceleration { rate, accel, .. } => (rate.abs() + accel.abs() * t.abs(), accel.abs()),
        MotionLaw::Polynomial { coefficients } => {
            let (mut d1, mut d2) = (0.0, 0.0);
            for (k, c) in coefficients.iter().enumerate() {
                let k = k as f64;
                if k >= 1.0 {
                    d1 += k * c.abs() * t1.powf(k - 1.0);
                }
                if k >= 2.0 {
                    d2 += k * (k - 1.0) * c.abs() * t1.powf(k - 2.0);
                }
            }
            (d1, d2)
        }
        MotionLaw::Harmonic { amplitude, omega, .. } => (amplitude.abs() * omega.abs(), amplitude.abs() * omega * omega),
    }
}

/// The shortest length of the scene (between two named points of a body, or a radius):
/// a length driver at speed v turns a link of this length at up to about v / L.
fn shortest_length(scene: &Scene) -> f64 {
    let mut l = f64::INFINITY;
    for b in &scene.model.bodies {
        for (i, p) in b.points.iter().enumerate() {
            for q in &b.points[i + 1..] {
                let d = (p.local - q.local).norm();
                if d > 0.0 {
                    l = l.min(d);
                }
            }
        }
    }
    for c in &scene.model.constraints {
        let radii = match &c.kind {
            ConstraintKind::RollingLine(r) => [r.wheel.radius, f64::INFINITY],
            ConstraintKind::RollingCircle(r) => [r.wheel.radius, r.on.radius],
            ConstraintKind::Gear(g) => [g.a.radius, g.b.radius],
            _ => [f64::INFINITY; 2],
        };
        for r in radii {
            if r > 0.0 {
                l = l.min(r);
            }
        }
    }
    if l.is_finite() {
        l
    } else {
        1.0
    }
}

/// What the continuation's work depends on, read once per scene.
struct Work {
    /// Each driver's law, with the factor that turns its rate into a turning rate.
    laws: Vec<(MotionLaw, f64)>,
    /// Turning rate and angular acceleration (bounds) that do not come from the laws.
    w: f64,
    a: f64,
}

impl Work {
    fn of(scene: &Scene) -> Work {
        let len = shortest_length(scene);
        let mut laws = Vec::new();
        for c in &scene.model.constraints {
            if let ConstraintKind::Driver(d) = &c.kind {
                laws.push((d.law.clone(), if d.target.is_angle() { 1.0 } else { 1.0 / len }));
            }
        }
        let (mut w, mut a) = (0.0f64, 0.0f64);
        for v in scene.model.qd0.chunks(3) {
            w += v[2].abs() + (v[0].abs() + v[1].abs()) / len;
        }
        // The joints can gear a driver up (a wheel rolling on a steep line, a short crank):
        // the rates at t = 0 show by how much.
        if let Ok(s0) = scene.initial_state() {
            let (w0, a0) = s0.qd.chunks(3).zip(s0.qdd.chunks(3)).fold((0.0f64, 0.0f64), |(w, a), (v, acc)| {
                (w.max(v[2].abs() + (v[0].abs() + v[1].abs()) / len), a.max(acc[2].abs() + (acc[0].abs() + acc[1].abs()) / len))
            });
            w += w0;
            a += a0;
        }
        Work { laws, w, a }
    }

    /// Estimated continuation steps to follow the scene from 0 to t.
    fn steps(&self, t: f64) -> f64 {
        let (mut w, mut a) = (self.w, self.a);
        for (law, k) in &self.laws {
            let (d1, d2) = law_bounds(law, t);
            w += d1 * k;
            a += d2 * k;
        }
        let s = (w * t.abs() + a.sqrt() * t.abs()) / 0.05;
        if s.is_nan() {
            f64::INFINITY
        } else {
            s
        }
    }

    /// `t`, or a shorter time of the same sign that fits the step budget.
    fn affordable(&self, t: f64, counts: &Counts) -> f64 {
        if self.steps(t) <= STEP_BUDGET {
            return t;
        }
        counts.shortened.fetch_add(1, Relaxed);
        let mut t = t;
        for _ in 0..2200 {
            t *= 0.5;
            if t == 0.0 || self.steps(t) <= STEP_BUDGET {
                break;
            }
        }
        t
    }
}

/// Solves, analyses and searches every event of a loaded scene; nothing may panic, and
/// every Ok result must be finite.
fn exercise(scene: &Scene, counts: &Counts) -> Result<(), String> {
    counts.loaded.fetch_add(1, Relaxed);
    if let Ok(s) = scene.initial_state() {
        finite_state(&s, "initial state")?;
    }
    let work = Work::of(scene);
    // A dynamic scene is simulated from t = 0 (no negative times); keep its spans short.
    let dynamic = scene.is_dynamic();
    let times: &[f64] = match (dynamic, cfg!(debug_assertions)) {
        (true, _) => &[0.0, 1e-7, 0.05, 0.3, -0.25],
        (false, true) => &[0.0, 1e-7, 0.3, -0.25, scene.model.duration],
        (false, false) => &[0.0, 1e-7, 0.3, -0.25, 1.0, scene.model.duration],
    };
    // Once a time fails, a later one (same sign) would only follow the path to the same
    // failure: skip it.
    let (mut failed_fwd, mut failed_back) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, &t) in times.iter().enumerate() {
        let t = work.affordable(t, counts);
        if t >= failed_fwd || t <= failed_back {
            continue;
        }
        counts.solves.fetch_add(1, Relaxed);
        let solved = scene.solve(t);
        match &solved {
            Ok(s) => {
                counts.solves_ok.fetch_add(1, Relaxed);
                finite_state(s, &format!("solve({t})"))?;
                if let Ok(r) = scene.report(s) {
                    finite_report(s, &r, &format!("report at {t}"))?;
                }
            }
            Err(_) if t > 0.0 => failed_fwd = failed_fwd.min(t),
            Err(_) if t < 0.0 => failed_back = failed_back.max(t),
            Err(_) => {}
        }
        // analyze = solve + report; once through the front door is enough.
        if let (2, Ok(s)) = (k, &solved) {
            if let Ok(r) = scene.analyze(t) {
                finite_report(s, &r, &format!("analyze({t})"))?;
            }
        }
    }
    // Events over the scene's duration, or a shorter one that fits the budget.
    let mut sc = scene.clone();
    sc.model.duration = work.affordable(scene.model.duration, counts);
    if dynamic {
        sc.model.duration = sc.model.duration.min(DYNAMIC_SPAN);
    }
    for e in &scene.model.events {
        counts.events.fetch_add(1, Relaxed);
        if let Ok(Some(s)) = sc.find_event(&e.name) {
            counts.events_found.fetch_add(1, Relaxed);
            finite_state(&s, &format!("event {}", e.name))?;
            if let Ok(r) = sc.report(&s) {
                finite_report(&s, &r, &format!("report at event {}", e.name))?;
            }
        }
    }
    if !matches!(scene.find_event("no such event"), Err(rbkin_core::SolveError::UnknownEvent { .. })) {
        return Err("an unknown event name is not reported as unknown".into());
    }
    Ok(())
}

/// Longest span a dynamic scene is simulated over to look for its events, s.
const DYNAMIC_SPAN: f64 = if cfg!(debug_assertions) { 0.25 } else { 2.0 };

/// How long one input may take before the harness gives up waiting on it (it counts and
/// prints it, and goes on; `RBKIN_FUZZ_STRICT_TIME=1` makes it a failure).
fn time_limit() -> Duration {
    let s = std::env::var("RBKIN_FUZZ_TIMEOUT").ok().and_then(|s| s.parse().ok()).unwrap_or(if cfg!(debug_assertions) { 20.0 } else { 10.0 });
    Duration::from_secs_f64(s)
}

/// Loads `text`; if it loads, exercises it on a worker thread, so that an input the
/// solvers take minutes over is reported instead of stalling the run. A panic there is
/// a failure of the case like any other.
fn run_one(text: &str, counts: &'static Counts) -> Result<(), TestCaseError> {
    counts.inputs.fetch_add(1, Relaxed);
    let start = Instant::now();
    let r = match load(text) {
        Ok(scene) => {
            let (tx, rx) = std::sync::mpsc::channel();
            let worker = std::thread::spawn(move || {
                let _ = tx.send(exercise(&scene, counts));
            });
            match rx.recv_timeout(time_limit()) {
                Ok(r) => {
                    let _ = worker.join();
                    r
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => match worker.join() {
                    Err(p) => {
                        let msg = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
                        let msg = msg.unwrap_or_default();
                        if tolerate_known() && msg.contains("Singular value was NaN") {
                            Ok(())
                        } else {
                            Err(format!("panicked: {msg}"))
                        }
                    }
                    Ok(()) => Err("the worker ended without an answer".into()),
                },
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    // Left running; it ends by itself (the solvers cap their steps).
                    counts.timeouts.fetch_add(1, Relaxed);
                    eprintln!("fuzz: an input has been running for {:?}; going on without it:\n{text}", start.elapsed());
                    if std::env::var("RBKIN_FUZZ_STRICT_TIME").is_ok() {
                        Err(format!("slower than {:?}", time_limit()))
                    } else {
                        Ok(())
                    }
                }
            }
        }
        Err(e) => {
            if e.problems.is_empty() {
                Err("a scene error without problems".into())
            } else if let Some(p) = e.problems.iter().find(|p| !p.path.starts_with('$')) {
                Err(format!("a problem path that is not a JSON path: {p}"))
            } else {
                Ok(())
            }
        }
    };
    let us = start.elapsed().as_micros() as u64;
    counts.slowest_us.fetch_max(us, Relaxed);
    r.map_err(|m| TestCaseError::fail(format!("{m}\ninput:\n{text}")))
}

// ------------------------------------------------------------------ the valid scenes

fn scenes() -> &'static Vec<(String, Value)> {
    static SCENES: OnceLock<Vec<(String, Value)>> = OnceLock::new();
    SCENES.get_or_init(|| {
        let here = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut out = Vec::new();
        for dir in [here.join("../../www/scenes/lecture"), here.join("tests/scenes")] {
            let Ok(rd) = std::fs::read_dir(&dir) else { continue };
            let mut files: Vec<_> = rd.flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "json")).collect();
            files.sort();
            for f in files {
                let text = std::fs::read_to_string(&f).expect("readable scene");
                assert!(load(&text).is_ok(), "{} does not load", f.display());
                out.push((f.display().to_string(), serde_json::from_str(&text).expect("JSON")));
            }
        }
        assert!(out.len() >= 4, "the four-bar, slider-crank and friends are in tests/scenes");
        out
    })
}

// ------------------------------------------------------------------ strategies

/// Numbers a scene's author (or an attacker) might write.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![
            0.0, -0.0, 1.0, -1.0, 2.0, 0.5, 1e-12, -1e-12, 1e-300, 5e-324, 1e6, 1e6 + 1.0, -1e6, 1e12, 1e300, -1e300,
            f64::MAX, f64::MIN, f64::MIN_POSITIVE, f64::EPSILON, 360.0, std::f64::consts::PI, 1e-6, 1e3, 1e5,
        ]),
        3 => -10.0..10.0f64,
        2 => any::<f64>().prop_filter("finite", |x| x.is_finite()),
        1 => (-1000i64..1000).prop_map(|i| i as f64),
    ]
}

fn json_number(x: f64) -> Value {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        Value::Number(Number::from(x as i64))
    } else {
        Number::from_f64(x).map(Value::Number).unwrap_or(Value::Null)
    }
}

/// Words of the scene format: field names, tags, units and references.
const WORDS: &[&str] = &[
    "format",
    "version",
    "title",
    "description",
    "units",
    "gravity",
    "ground",
    "bodies",
    "joints",
    "drivers",
    "events",
    "duration",
    "points",
    "lines",
    "name",
    "position",
    "angle",
    "shapes",
    "mass",
    "inertia",
    "gyration",
    "velocity",
    "omega",
    "type",
    "a",
    "b",
    "point",
    "line",
    "wheel",
    "circle",
    "inside",
    "internal",
    "center",
    "radius",
    "through",
    "direction",
    "target",
    "law",
    "body",
    "joint",
    "axis",
    "rate",
    "initial",
    "accel",
    "value",
    "coefficients",
    "amplitude",
    "phase",
    "offset",
    "quantity",
    "equals",
    "relative_to",
    "spokes",
    "width",
    "height",
    "vertices",
    "length",
    "pin",
    "slider",
    "pin_in_slot",
    "rolling",
    "gear",
    "weld",
    "bar",
    "disk",
    "plate",
    "block",
    "constant",
    "harmonic",
    "polynomial",
    "acceleration",
    "slider_distance",
    "relative_angle",
    "time",
    "distance",
    "x",
    "y",
    "m",
    "cm",
    "mm",
    "rad",
    "deg",
    "rbkin-scene",
    "A",
    "B",
    "C",
    "crank",
    "crank.A",
    "crank.B",
    "ground.A",
    "ground.B",
    "ground.floor",
    "link.P",
    "",
    ".",
    "ground.",
    ".A",
    "a.b.c",
];

fn word() -> impl Strategy<Value = String> {
    prop_oneof![4 => prop::sample::select(WORDS).prop_map(String::from), 1 => "\\PC{0,10}"]
}

fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        number().prop_map(json_number),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        word().prop_map(Value::String),
    ]
}

/// Arbitrary JSON, with keys and strings mostly from the scene format's words.
fn json_value() -> impl Strategy<Value = Value> {
    leaf().prop_recursive(6, 96, 8, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..8).prop_map(Value::Array),
            prop::collection::vec((word(), inner), 0..8).prop_map(|kv| Value::Object(kv.into_iter().collect::<Map<_, _>>())),
        ]
    })
}

/// Objects with the scene's top-level keys, sometimes a valid header, values arbitrary.
fn scene_like() -> impl Strategy<Value = Value> {
    let top = prop::sample::select(&WORDS[..12]).prop_map(String::from);
    (any::<bool>(), prop::collection::vec((top, json_value()), 0..8)).prop_map(|(header, kv)| {
        let mut m: Map<String, Value> = kv.into_iter().collect();
        if header {
            m.insert("format".into(), Value::from("rbkin-scene"));
            m.insert("version".into(), Value::from(1));
        }
        Value::Object(m)
    })
}

// ------------------------------------------------------------------ mutations

#[derive(Clone, Debug)]
enum Mutation {
    /// Replace a number.
    Number(usize, f64),
    /// Multiply a number by (1 + e): near-miss geometry.
    Nudge(usize, f64),
    /// Delete a key.
    Delete(usize),
    /// Swap two strings (names, references, tags).
    Swap(usize, usize),
    /// Rename an object key to a string of the scene (or a word).
    Rename(usize, usize, String),
    /// Duplicate an array entry.
    Duplicate(usize),
    /// Remove an array entry.
    Remove(usize),
    /// Replace any value by one of another type (or an arbitrary one).
    Replace(usize, Value),
    /// Add a key to an object.
    Insert(usize, String, Value),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let i = || any::<prop::sample::Index>().prop_map(|x| x.index(1 << 20));
    prop_oneof![
        6 => (i(), number()).prop_map(|(a, x)| Mutation::Number(a, x)),
        2 => (i(), prop_oneof![-1e-6..1e-6f64, -0.2..0.2f64]).prop_map(|(a, e)| Mutation::Nudge(a, e)),
        2 => i().prop_map(Mutation::Delete),
        2 => (i(), i()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        1 => (i(), i(), word()).prop_map(|(a, b, w)| Mutation::Rename(a, b, w)),
        2 => i().prop_map(Mutation::Duplicate),
        1 => i().prop_map(Mutation::Remove),
        2 => (i(), leaf()).prop_map(|(a, v)| Mutation::Replace(a, v)),
        1 => (i(), word(), leaf()).prop_map(|(a, k, v)| Mutation::Insert(a, k, v)),
    ]
}

#[derive(Clone, Debug, PartialEq)]
enum Seg {
    Key(String),
    Idx(usize),
}

/// Every node of `v`, as paths, in document order.
fn nodes(v: &Value, path: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    out.push(path.clone());
    match v {
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(Seg::Idx(i));
                nodes(x, path, out);
                path.pop();
            }
        }
        Value::Object(o) => {
            for (k, x) in o {
                path.push(Seg::Key(k.clone()));
                nodes(x, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn at<'v>(v: &'v mut Value, path: &[Seg]) -> Option<&'v mut Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (Seg::Key(k), Value::Object(o)) => o.get_mut(k)?,
            (Seg::Idx(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

fn get<'v>(v: &'v Value, path: &[Seg]) -> Option<&'v Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (Seg::Key(k), Value::Object(o)) => o.get(k)?,
            (Seg::Idx(i), Value::Array(a)) => a.get(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

fn pick<'a>(all: &'a [Vec<Seg>], v: &Value, sel: usize, keep: impl Fn(&[Seg], &Value) -> bool) -> Option<&'a Vec<Seg>> {
    let c: Vec<&Vec<Seg>> = all.iter().filter(|p| get(v, p).is_some_and(|x| keep(p, x))).collect();
    if c.is_empty() {
        None
    } else {
        Some(c[sel % c.len()])
    }
}

fn apply(v: &mut Value, m: &Mutation) {
    let mut all = Vec::new();
    nodes(v, &mut Vec::new(), &mut all);
    let is_key = |p: &[Seg], _: &Value| matches!(p.last(), Some(Seg::Key(_)));
    let in_array = |p: &[Seg], _: &Value| matches!(p.last(), Some(Seg::Idx(_)));
    match m {
        Mutation::Number(sel, x) => {
            if let Some(p) = pick(&all, v, *sel, |_, x| x.is_number()).cloned() {
                if let Some(n) = at(v, &p) {
                    *n = json_number(*x);
                }
            }
        }
        Mutation::Nudge(sel, e) => {
            if let Some(p) = pick(&all, v, *sel, |_, x| x.is_number()).cloned() {
                if let Some(n) = at(v, &p) {
                    let x = n.as_f64().unwrap_or(0.0);
                    *n = Number::from_f64(x * (1.0 + e) + e).map(Value::Number).unwrap_or(Value::Null);
                }
            }
        }
        Mutation::Delete(sel) => {
            if let Some(p) = pick(&all, v, *sel, is_key).cloned() {
                let (last, parent) = p.split_last().expect("a key");
                if let (Seg::Key(k), Some(Value::Object(o))) = (last, at(v, parent)) {
                    o.remove(k);
                }
            }
        }
        Mutation::Swap(a, b) => {
            let strings: Vec<&Vec<Seg>> = all.iter().filter(|p| get(v, p).is_some_and(Value::is_string)).collect();
            if strings.len() >= 2 {
                let (pa, pb) = (strings[a % strings.len()].clone(), strings[b % strings.len()].clone());
                let (va, vb) = (get(v, &pa).cloned(), get(v, &pb).cloned());
                if let (Some(va), Some(vb)) = (va, vb) {
                    if let Some(x) = at(v, &pa) {
                        *x = vb;
                    }
                    if let Some(x) = at(v, &pb) {
                        *x = va;
                    }
                }
            }
        }
        Mutation::Rename(sel, other, w) => {
            // A new name: another string of the scene, its last part after a dot, or a word.
            let strings: Vec<String> = all.iter().filter_map(|p| get(v, p).and_then(Value::as_str).map(String::from)).collect();
            let new = match other % 3 {
                0 if !strings.is_empty() => strings[other / 3 % strings.len()].clone(),
                1 if !strings.is_empty() => {
                    let s = &strings[other / 3 % strings.len()];
                    s.rsplit('.').next().unwrap_or(s).to_string()
                }
                _ => w.clone(),
            };
            if let Some(p) = pick(&all, v, *sel, is_key).cloned() {
                let (last, parent) = p.split_last().expect("a key");
                if let (Seg::Key(k), Some(Value::Object(o))) = (last, at(v, parent)) {
                    if let Some(x) = o.remove(k) {
                        o.insert(new, x);
                    }
                }
            }
        }
        Mutation::Duplicate(sel) => {
            if let Some(p) = pick(&all, v, *sel, in_array).cloned() {
                let (last, parent) = p.split_last().expect("an entry");
                if let (Seg::Idx(i), Some(Value::Array(a))) = (last, at(v, parent)) {
                    let x = a[*i].clone();
                    a.insert(*i + 1, x);
                }
            }
        }
        Mutation::Remove(sel) => {
            if let Some(p) = pick(&all, v, *sel, in_array).cloned() {
                let (last, parent) = p.split_last().expect("an entry");
                if let (Seg::Idx(i), Some(Value::Array(a))) = (last, at(v, parent)) {
                    a.remove(*i);
                }
            }
        }
        Mutation::Replace(sel, new) => {
            let p = all[sel % all.len()].clone();
            if let Some(x) = at(v, &p) {
                // Prefer a value of another type: a number becomes a string, and so on.
                *x = match (&*x, new) {
                    (Value::Number(n), Value::Number(_)) => Value::String(n.to_string()),
                    (Value::String(_), Value::String(s)) => Value::Array(vec![Value::String(s.clone())]),
                    (Value::Object(_), _) | (Value::Array(_), _) if new.is_null() => Value::Object(Map::new()),
                    _ => new.clone(),
                };
            }
        }
        Mutation::Insert(sel, k, new) => {
            if let Some(p) = pick(&all, v, *sel, |_, x| x.is_object()).cloned() {
                if let Some(Value::Object(o)) = at(v, &p) {
                    o.insert(k.clone(), new.clone());
                }
            }
        }
    }
}

// ------------------------------------------------------------------ the properties

#[test]
fn arbitrary_json_never_panics() {
    let counts: &'static Counts = Box::leak(Box::default());
    let started = Instant::now();
    let mut runner = TestRunner::new(config());
    let strategy = prop_oneof![json_value(), scene_like()];
    let result = runner.run(&strategy, |v| run_one(&v.to_string(), counts));
    counts.print("arbitrary JSON", started);
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn arbitrary_text_never_panics() {
    let counts: &'static Counts = Box::leak(Box::default());
    let started = Instant::now();
    let mut runner = TestRunner::new(config());
    // Valid scene text cut short or with a few bytes changed, or any string.
    let strategy = (
        0..scenes().len(),
        any::<prop::sample::Index>(),
        prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..4),
        any::<bool>(),
        "\\PC{0,64}",
    );
    let result = runner.run(&strategy, |(k, cut, edits, truncate, junk)| {
        let mut bytes = serde_json::to_string_pretty(&scenes()[k].1).expect("text").into_bytes();
        for (at, b) in &edits {
            let i = at.index(bytes.len());
            bytes[i] = *b;
        }
        if truncate {
            bytes.truncate(cut.index(bytes.len() + 1));
        }
        let text = String::from_utf8_lossy(&bytes).into_owned();
        run_one(&text, counts)?;
        run_one(&junk, counts)
    });
    counts.print("arbitrary text", started);
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn mutated_scenes_never_panic_and_report_finite_numbers() {
    let counts: &'static Counts = Box::leak(Box::default());
    let started = Instant::now();
    let mut runner = TestRunner::new(config());
    let strategy = (0..scenes().len(), prop::collection::vec(mutation(), 1..5));
    let result = runner.run(&strategy, |(k, ms)| {
        let mut v = scenes()[k].1.clone();
        for m in &ms {
            apply(&mut v, m);
        }
        run_one(&v.to_string(), counts)
    });
    counts.print("mutated scenes", started);
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// The same, one mutation of numbers only: more of these load and reach the solvers.
#[test]
fn scenes_with_changed_numbers_never_panic_and_report_finite_numbers() {
    let counts: &'static Counts = Box::leak(Box::default());
    let started = Instant::now();
    let mut runner = TestRunner::new(config());
    let num = prop_oneof![
        3 => (any::<prop::sample::Index>(), number()).prop_map(|(a, x)| Mutation::Number(a.index(1 << 20), x)),
        2 => (any::<prop::sample::Index>(), -0.3..0.3f64).prop_map(|(a, e)| Mutation::Nudge(a.index(1 << 20), e)),
    ];
    let strategy = (0..scenes().len(), prop::collection::vec(num, 1..4));
    let result = runner.run(&strategy, |(k, ms)| {
        let mut v = scenes()[k].1.clone();
        for m in &ms {
            apply(&mut v, m);
        }
        run_one(&v.to_string(), counts)
    });
    counts.print("changed numbers", started);
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// The harness itself: every base scene solves and its report is finite.
#[test]
fn the_base_scenes_pass_the_harness() {
    let counts = Counts::default();
    for (name, v) in scenes() {
        let scene = load(&v.to_string()).unwrap_or_else(|e| panic!("{name}: {e}"));
        exercise(&scene, &counts).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    assert!(counts.solves_ok.load(Relaxed) > 0);
    assert!(counts.events_found.load(Relaxed) > 0);
}
