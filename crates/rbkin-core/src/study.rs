//! Inverse problems and parameter studies: how a quantity of the report depends on one
//! number of the scene file.
//!
//! A *parameter* is a JSON Pointer (RFC 6901) into the scene file's JSON that names a
//! number, in the scene's own units: `/bodies/1/mass`, `/loads/0/stiffness`,
//! `/ground/points/A/0`, `/drivers/0/law/rate`. Two conveniences on top of a plain pointer,
//! the same words as [`crate::path`] uses for vectors: a pointer to an `[x, y]` pair may end
//! in `x` or `y` (its components), `norm` (its length, the direction kept) or `angle` (its
//! direction from the world x axis in the scene's angle unit, the length kept), so a drawn
//! point can be moved along or around its line from the origin with one number.
//!
//! A *quantity* is a report path ([`crate::path`]) read from [`Scene::analyze`] at a time
//! t or from [`Scene::analyze_event`] at an event ([`Instant`]).
//!
//! Each evaluation sets the number in a copy of the parsed file, loads it (validation and
//! assembly of the drawn pose, as `rbkin check` does) and analyzes it. An evaluation that
//! fails (the mechanism cannot be assembled, the event does not happen, the quantity is not
//! defined there) is a result with its message, not an error of the study.
//!
//! - [`Study::solve`]: the parameter value in [A, B] for which the quantity equals a target:
//!   the ends, then a scan of 8 interior points where they do not bracket a sign change,
//!   then Brent's method to 1e-10 relative in the parameter.
//! - [`Study::sweep`]: one or more quantities tabulated at N + 1 equally spaced values,
//!   a failed row carrying its message; rows are independent and may run on several
//!   threads.
//!
//! Nothing here prints or knows about terminals: progress and cancellation are callbacks.

use crate::error::SceneError;
use crate::path::{self, PathError};
use crate::{Report, Scene};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// Where the quantity is read.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Instant {
    /// At time t, s ([`Scene::analyze`]: a dynamic scene is simulated from t = 0).
    Time(f64),
    /// At the first occurrence of the named event ([`Scene::analyze_event`]).
    Event(String),
}

impl Default for Instant {
    fn default() -> Self {
        Instant::Time(0.0)
    }
}

impl std::fmt::Display for Instant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Instant::Time(t) => write!(f, "t = {} s", crate::error::secs(t)),
            Instant::Event(e) => write!(f, "event `{e}`"),
        }
    }
}

/// One evaluation: the parameter's value and what was measured there.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Evaluation {
    /// Value of the parameter, in the scene's units.
    pub value: f64,
    /// The quantity there (SI, as in the report), or `null` when the evaluation failed.
    pub quantity: Option<f64>,
    /// Why the evaluation failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

impl Evaluation {
    fn show(&self) -> String {
        match (self.quantity, &self.error) {
            (Some(q), _) => format!("{} → {}", num(self.value), num(q)),
            (None, Some(e)) => format!("{} → failed ({e})", num(self.value)),
            (None, None) => format!("{} → failed", num(self.value)),
        }
    }
}

/// The answer of [`Study::solve`]: `rbkin solve --json` and the browser's `solve()`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Solution {
    /// The parameter (a JSON Pointer into the scene file).
    pub vary: String,
    /// The quantity (a report path).
    pub path: String,
    /// Where the quantity is read.
    pub at: Instant,
    /// The value the quantity must take (SI, as in the report).
    pub target: f64,
    /// The parameter value found, in the scene's units.
    pub value: f64,
    /// The quantity at `value` (SI).
    pub quantity: f64,
    /// `quantity − target` at `value`.
    pub residual: f64,
    /// The final bracket, scene units: the quantity minus the target changes sign between
    /// its ends (or vanishes at `value`), and its width is within the tolerance.
    pub bracket: [f64; 2],
    /// Evaluations spent (the ends, the scan, the iteration; failed ones included).
    pub evaluations: usize,
    /// Every evaluation, in the order made.
    pub history: Vec<Evaluation>,
    /// Caveats: a sign change without a root (the quantity jumps), evaluations that failed.
    pub warnings: Vec<String>,
}

/// One row of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Row {
    /// Value of the parameter, in the scene's units.
    pub value: f64,
    /// Each quantity in the order asked (SI), `null` where it could not be evaluated.
    pub quantities: Vec<Option<f64>>,
    /// Why the row (or one of its quantities) failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The table of [`Study::sweep`]: `rbkin sweep --json` and the browser's `sweep()`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct Sweep {
    /// The parameter (a JSON Pointer into the scene file).
    pub vary: String,
    /// The quantities (report paths), one column each.
    pub report: Vec<String>,
    /// Where the quantities are read.
    pub at: Instant,
    /// First value of the parameter, scene units.
    pub from: f64,
    /// Last value of the parameter, scene units.
    pub to: f64,
    /// Number of intervals: a complete sweep has `steps + 1` rows.
    pub steps: usize,
    /// The rows, in parameter order (fewer than `steps + 1` when interrupted).
    pub rows: Vec<Row>,
    /// The caller stopped the sweep: `rows` are the first ones only.
    pub interrupted: bool,
}

/// A study that cannot be done as asked, or that found no answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// The scene itself does not load (the study changes one number of a valid scene).
    #[error("{0}")]
    Scene(SceneError),
    /// The parameter does not name a number of the scene file.
    #[error("scene parameter `{pointer}`: {message}")]
    Pointer {
        /// The pointer as given.
        pointer: String,
        /// What is there instead.
        message: String,
    },
    /// A report path that does not name a number of the report.
    #[error("{0}")]
    Path(PathError),
    /// A range, step count, time or event that cannot be used.
    #[error("{0}")]
    Input(String),
    /// The quantity minus the target changes sign nowhere among the points evaluated.
    #[error("{}", not_bracketed(.path, *.target, .scan))]
    NotBracketed {
        /// The quantity.
        path: String,
        /// Its target.
        target: f64,
        /// The ends and the scan, in parameter order.
        scan: Vec<Evaluation>,
    },
    /// The iteration did not close the bracket (or was stopped by failed evaluations).
    #[error("{message} (after {} evaluations; bracket [{}, {}])", .history.len(), num(.bracket[0]), num(.bracket[1]))]
    NoConvergence {
        /// What happened.
        message: String,
        /// The last bracket, scene units.
        bracket: [f64; 2],
        /// Every evaluation made.
        history: Vec<Evaluation>,
    },
    /// The caller stopped the study ([`Study::solve`]'s progress returned `false`).
    #[error("interrupted after {} evaluations", .history.len())]
    Interrupted {
        /// Every evaluation made.
        history: Vec<Evaluation>,
    },
}

impl StudyError {
    /// True when the request is at fault (scene, parameter, path, range, time, event), not
    /// the search.
    pub fn is_input(&self) -> bool {
        matches!(self, StudyError::Scene(_) | StudyError::Pointer { .. } | StudyError::Path(_) | StudyError::Input(_))
    }
}

fn not_bracketed(path: &str, target: f64, scan: &[Evaluation]) -> String {
    let (Some(first), Some(last)) = (scan.first(), scan.last()) else {
        return format!("`{path}` never reaches {}: nothing was evaluated", num(target));
    };
    let inner: Vec<String> = scan[1..scan.len() - 1].iter().map(Evaluation::show).collect();
    let ok: Vec<f64> = scan.iter().filter_map(|e| e.quantity).collect();
    let seen = match (ok.iter().copied().reduce(f64::min), ok.iter().copied().reduce(f64::max)) {
        (Some(lo), Some(hi)) => format!("; the values seen lie in [{}, {}]", num(lo), num(hi)),
        _ => "; no evaluation succeeded".into(),
    };
    format!(
        "`{path}` does not cross {} in [{}, {}]: at the ends {} and {}; scanned {}{seen}",
        num(target),
        num(first.value),
        num(last.value),
        first.show(),
        last.show(),
        if inner.is_empty() { "nothing".into() } else { inner.join(", ") }
    )
}

/// A number for messages: short where that reads well.
fn num(v: f64) -> String {
    if v == 0.0 || (1e-4..1e7).contains(&v.abs()) {
        let s = format!("{v:.10}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.6e}")
    }
}

/// What the parameter's pointer ends at.
#[derive(Clone, Debug, PartialEq)]
enum Slot {
    /// A number.
    Number,
    /// The length of an [x, y] pair.
    Norm,
    /// The direction of an [x, y] pair, in the scene's angle unit (`per_rad` units a radian).
    Angle { per_rad: f64 },
}

/// A resolved parameter: the RFC 6901 pointer of the number (or pair) it sets.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Param {
    target: String,
    slot: Slot,
}

fn unescape(token: &str) -> String {
    token.replace("~1", "/").replace("~0", "~")
}

fn escape(token: &str) -> String {
    token.replace('~', "~0").replace('/', "~1")
}

fn kind_of(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("{b} (a boolean)"),
        Value::Number(_) => "a number".into(),
        Value::String(s) => format!("a string ({})", Value::String(s.clone())),
        Value::Array(_) if pair(v).is_some() => "an [x, y] pair".into(),
        Value::Array(a) => format!("an array of {} elements", a.len()),
        Value::Object(_) => "an object".into(),
    }
}

fn pair(v: &Value) -> Option<[f64; 2]> {
    match v.as_array().map(Vec::as_slice) {
        Some([a, b]) => Some([a.as_f64()?, b.as_f64()?]),
        _ => None,
    }
}

fn shown(pointer: &str) -> String {
    if pointer.is_empty() {
        "the scene".into()
    } else {
        format!("`{pointer}`")
    }
}

/// Resolves `pointer` in the scene JSON `root`.
pub(crate) fn resolve(root: &Value, pointer: &str) -> Result<Param, String> {
    if pointer.is_empty() {
        return Err("the pointer names the whole scene; name a number, e.g. `/bodies/0/mass`".into());
    }
    let p = pointer.strip_prefix('/').unwrap_or(pointer);
    let tokens: Vec<String> = p.split('/').map(unescape).collect();
    let mut at = root;
    let mut walked = String::new();
    for (k, tok) in tokens.iter().enumerate() {
        let last = k + 1 == tokens.len();
        let here = format!("{walked}/{}", escape(tok));
        match at {
            Value::Object(m) => match m.get(tok.as_str()) {
                Some(v) => at = v,
                None => {
                    let keys: Vec<String> = m.keys().map(|k| format!("`{k}`")).collect();
                    return Err(format!(
                        "`{here}` does not exist: {} has {}; a value the scene leaves out cannot be varied (write it in the scene first)",
                        shown(&walked),
                        if keys.is_empty() { "no keys".into() } else { format!("the keys {}", keys.join(", ")) }
                    ));
                }
            },
            Value::Array(items) => {
                let index = match tok.as_str() {
                    "x" if pair(at).is_some() => Some(0),
                    "y" if pair(at).is_some() => Some(1),
                    "0" => Some(0),
                    t if !t.starts_with('0') && !t.starts_with('+') => t.parse::<usize>().ok(),
                    _ => None,
                };
                if last && pair(at).is_some() && (tok == "norm" || tok == "angle") {
                    let v = pair(at).unwrap_or([0.0, 0.0]);
                    if v == [0.0, 0.0] {
                        return Err(format!("`{walked}` is [0, 0]: a zero pair has no direction, so its {tok} cannot be set"));
                    }
                    let slot = if tok == "norm" {
                        Slot::Norm
                    } else {
                        let deg = root.pointer("/units/angle").and_then(Value::as_str) == Some("deg");
                        Slot::Angle { per_rad: if deg { 180.0 / std::f64::consts::PI } else { 1.0 } }
                    };
                    return Ok(Param { target: walked, slot });
                }
                match index {
                    Some(i) if i < items.len() => {
                        at = &items[i];
                        walked.push('/');
                        walked.push_str(&i.to_string());
                        continue;
                    }
                    Some(_) => {
                        return Err(format!(
                            "`{here}` does not exist: {} has {} element{}",
                            shown(&walked),
                            items.len(),
                            if items.len() == 1 { "" } else { "s" }
                        ))
                    }
                    None => {
                        let extra = if pair(at).is_some() { ", x, y, norm or angle" } else { "" };
                        return Err(format!(
                            "`{here}` does not exist: {} is {}; follow it with an index (0 to {}){extra}",
                            shown(&walked),
                            kind_of(at),
                            items.len().saturating_sub(1)
                        ));
                    }
                }
            }
            other => return Err(format!("{} is {}; nothing can follow it", shown(&walked), kind_of(other))),
        }
        walked = here;
    }
    match at {
        Value::Number(_) => Ok(Param { target: walked, slot: Slot::Number }),
        v if pair(v).is_some() => Err(format!("`{walked}` is an [x, y] pair: add /x, /y, /norm or /angle")),
        v => Err(format!("`{walked}` is {}, not a number", kind_of(v))),
    }
}

impl Param {
    pub(crate) fn get(&self, root: &Value) -> Option<f64> {
        let v = root.pointer(&self.target)?;
        match self.slot {
            Slot::Number => v.as_f64(),
            Slot::Norm => pair(v).map(|[x, y]| x.hypot(y)),
            Slot::Angle { per_rad } => pair(v).map(|[x, y]| y.atan2(x) * per_rad),
        }
    }

    pub(crate) fn set(&self, root: &mut Value, x: f64) -> Result<(), String> {
        let v = root.pointer_mut(&self.target).ok_or("the parameter's place is gone")?;
        let n = |a: f64| serde_json::Number::from_f64(a).map(Value::Number).ok_or_else(|| format!("{a} is not a finite number"));
        match self.slot {
            Slot::Number => *v = n(x)?,
            Slot::Norm | Slot::Angle { .. } => {
                let [a, b] = pair(v).ok_or("the parameter's pair is gone")?;
                let r = a.hypot(b);
                let (c, s) = match self.slot {
                    Slot::Angle { per_rad } => ((x / per_rad).cos() * r, (x / per_rad).sin() * r),
                    _ => (a / r * x, b / r * x),
                };
                *v = Value::Array(vec![n(c)?, n(s)?]);
            }
        }
        Ok(())
    }
}

/// The parsed scene, the parameter and the instant: what every evaluation shares.
#[derive(Clone, Debug)]
pub struct Study {
    root: Value,
    vary: String,
    param: Param,
    at: Instant,
    base: f64,
    /// The report of the scene as written at t = 0, for checking paths before any work.
    probe: Option<Value>,
}

/// The largest number of rows of a sweep.
pub const MAX_STEPS: usize = 100_000;

/// The most evaluations Brent's iteration may spend after the bracket is found.
const MAX_ITERATIONS: usize = 100;

/// Interior points scanned when the ends of the range do not bracket a sign change.
const SCAN: usize = 8;

/// Relative tolerance in the parameter.
const XTOL: f64 = 1e-10;

impl Study {
    /// Reads scene text (which must load as written) and resolves the parameter `vary`.
    pub fn new(scene_text: &str, vary: &str, at: Instant) -> Result<Study, StudyError> {
        let base_scene = crate::load(scene_text).map_err(StudyError::Scene)?;
        let (root, _) = crate::json::parse(scene_text);
        let root = root.map_err(|e| StudyError::Scene(SceneError::one("$", format!("not valid JSON: {e}"))))?;
        let param = resolve(&root, vary).map_err(|message| StudyError::Pointer { pointer: vary.to_string(), message })?;
        let base = param.get(&root).ok_or_else(|| StudyError::Pointer { pointer: vary.to_string(), message: "not a number".into() })?;
        match &at {
            Instant::Time(t) if !t.is_finite() => return Err(StudyError::Input(format!("the time {t} is not a finite number of seconds"))),
            Instant::Time(t) if *t < 0.0 && base_scene.is_dynamic() => {
                return Err(StudyError::Input(format!("the time {t} s is before the start: a dynamic scene runs forward from t = 0")))
            }
            Instant::Event(name) if !base_scene.model.events.iter().any(|e| &e.name == name) => {
                let names: Vec<String> = base_scene.model.events.iter().map(|e| format!("`{}`", e.name)).collect();
                return Err(StudyError::Input(format!(
                    "unknown event `{name}`; the scene's events are {}",
                    if names.is_empty() { "none".into() } else { names.join(", ") }
                )));
            }
            _ => {}
        }
        let probe = base_scene.analyze(0.0).ok().and_then(|r| crate::path::report_json(&r).ok());
        Ok(Study { root, vary: vary.to_string(), param, at, base, probe })
    }

    /// The parameter's value in the scene as written, scene units.
    pub fn base_value(&self) -> f64 {
        self.base
    }

    /// Where the quantities are read.
    pub fn at(&self) -> &Instant {
        &self.at
    }

    /// The scene with the parameter set to `x`: validated and assembled, or why not.
    pub fn scene(&self, x: f64) -> Result<Scene, String> {
        let mut v = self.root.clone();
        self.param.set(&mut v, x)?;
        crate::scene::load_value(&v).map_err(|e| {
            let all: Vec<String> = e.problems.iter().map(|p| p.to_string()).collect();
            format!("the scene does not load: {}", all.join("; "))
        })
    }

    /// The report with the parameter set to `x`, at the study's instant.
    pub fn report(&self, x: f64) -> Result<Report, String> {
        let scene = self.scene(x)?;
        match &self.at {
            Instant::Time(t) => scene.analyze(*t).map_err(|e| e.to_string()),
            Instant::Event(name) => match scene.analyze_event(name) {
                Ok(Some(r)) => Ok(r),
                Ok(None) => Err(format!("event `{name}` does not happen within the scene's duration ({} s)", crate::error::secs(&scene.model.duration))),
                Err(e) => Err(e.to_string()),
            },
        }
    }

    /// Each of `paths` with the parameter set to `x` (outer error: no report there).
    pub fn measure(&self, x: f64, paths: &[String]) -> Result<Vec<Result<f64, String>>, String> {
        let r = self.report(x)?;
        let v = crate::path::report_json(&r).map_err(|e| e.to_string())?;
        Ok(paths.iter().map(|p| path::value(&v, p).map_err(|e| e.message)).collect())
    }

    /// Checks that each path names a number of the report (of the scene as written, at
    /// t = 0: the same keys at every instant). A quantity that is only undefined there
    /// (`null`, such as the centre of a body at rest) passes.
    pub fn check_paths(&self, paths: &[String]) -> Result<(), StudyError> {
        if paths.is_empty() {
            return Err(StudyError::Input("name at least one report path".into()));
        }
        let Some(probe) = &self.probe else { return Ok(()) };
        for p in paths {
            if let Err(e) = path::value(probe, p) {
                if !undefined_here(&e) {
                    return Err(StudyError::Path(e));
                }
            }
        }
        Ok(())
    }

    fn evaluate(&self, x: f64, path: &str) -> Evaluation {
        match self.measure(x, std::slice::from_ref(&path.to_string())) {
            Ok(mut v) => match v.pop() {
                Some(Ok(q)) => Evaluation { value: x, quantity: Some(q), error: None },
                Some(Err(e)) => Evaluation { value: x, quantity: None, error: Some(e) },
                None => Evaluation { value: x, quantity: None, error: Some("no quantity".into()) },
            },
            Err(e) => Evaluation { value: x, quantity: None, error: Some(e) },
        }
    }

    /// The parameter value in `range` (scene units) at which `path` equals `target`.
    ///
    /// `progress(n)` is called after each evaluation with the number made so far; when it
    /// returns `false` the search ends with [`StudyError::Interrupted`].
    pub fn solve(&self, path: &str, target: f64, range: [f64; 2], progress: &mut dyn FnMut(usize) -> bool) -> Result<Solution, StudyError> {
        let [lo, hi] = range;
        if !(lo.is_finite() && hi.is_finite()) || lo == hi {
            return Err(StudyError::Input(format!("the range [{lo}, {hi}] must be two different finite numbers")));
        }
        if !target.is_finite() {
            return Err(StudyError::Input(format!("the target {target} is not a finite number")));
        }
        self.check_paths(&[path.to_string()])?;
        let (lo, hi) = (lo.min(hi), lo.max(hi));
        let mut history: Vec<Evaluation> = Vec::new();
        let mut eval = |x: f64, history: &mut Vec<Evaluation>| -> Result<Result<f64, String>, StudyError> {
            let e = self.evaluate(x, path);
            let g = match (e.quantity, &e.error) {
                (Some(q), _) => Ok(q - target),
                (None, m) => Err(m.clone().unwrap_or_default()),
            };
            history.push(e);
            if !progress(history.len()) {
                return Err(StudyError::Interrupted { history: history.clone() });
            }
            Ok(g)
        };
        let xs: Vec<f64> = (0..SCAN + 2).map(|i| if i == SCAN + 1 { hi } else { lo + (hi - lo) * i as f64 / (SCAN + 1) as f64 }).collect();
        // The ends first; the interior only where they do not bracket.
        let mut scan: Vec<(f64, Result<f64, String>)> = Vec::new();
        for x in [lo, hi] {
            let g = eval(x, &mut history)?;
            scan.push((x, g));
        }
        let found = |scan: &[(f64, Result<f64, String>)]| -> Option<((f64, f64), (f64, f64))> {
            let mut ok: Vec<(f64, f64)> = scan.iter().filter_map(|(x, g)| g.as_ref().ok().map(|g| (*x, *g))).collect();
            ok.sort_by(|a, b| a.0.total_cmp(&b.0));
            ok.windows(2).find(|w| w[0].1 == 0.0 || w[1].1 == 0.0 || (w[0].1 < 0.0) != (w[1].1 < 0.0)).map(|w| (w[0], w[1]))
        };
        let mut bracket = found(&scan);
        if bracket.is_none() {
            for &x in &xs[1..=SCAN] {
                let g = eval(x, &mut history)?;
                scan.push((x, g));
            }
            bracket = found(&scan);
        }
        let Some(((a, fa), (b, fb))) = bracket else {
            let mut seen: Vec<Evaluation> = history.clone();
            seen.sort_by(|p, q| p.value.total_cmp(&q.value));
            return Err(StudyError::NotBracketed { path: path.to_string(), target, scan: seen });
        };
        let scale = fa.abs().max(fb.abs());
        let (x, gx, bracket) = if fa == 0.0 {
            (a, 0.0, [a, a])
        } else if fb == 0.0 {
            (b, 0.0, [b, b])
        } else {
            match brent(&mut |x| eval(x, &mut history), (a, fa), (b, fb), hi - lo) {
                Ok(r) => r,
                Err(StudyError::NoConvergence { message, bracket, .. }) => return Err(StudyError::NoConvergence { message, bracket, history }),
                Err(e) => return Err(e),
            }
        };
        let mut warnings = Vec::new();
        if gx.abs() > 1e-6 * scale && gx.abs() > 1e-12 * (1.0 + target.abs()) {
            warnings.push(format!(
                "`{path}` changes sign across {} without taking the value {} (it jumps there: quantity − target = {:.3e}); this is a discontinuity, not a root",
                num(x),
                num(target),
                gx
            ));
        }
        let failed = history.iter().filter(|e| e.quantity.is_none()).count();
        if failed > 0 {
            warnings.push(format!("{failed} evaluation(s) failed on the way (see history)"));
        }
        Ok(Solution {
            vary: self.vary.clone(),
            path: path.to_string(),
            at: self.at.clone(),
            target,
            value: x,
            quantity: gx + target,
            residual: gx,
            bracket,
            evaluations: history.len(),
            history,
            warnings,
        })
    }

    /// `paths` at `steps + 1` equally spaced values from `from` to `to` (scene units), on up
    /// to `threads` threads (1: on the caller's; always 1 in WebAssembly).
    ///
    /// `progress(done, total)` is called after each row, from whichever thread computed
    /// it; when it returns `false` no new row is started, and the rows finished (the first
    /// ones, in order) are returned with [`Sweep::interrupted`] set.
    pub fn sweep(
        &self,
        paths: &[String],
        from: f64,
        to: f64,
        steps: usize,
        threads: usize,
        progress: &(dyn Fn(usize, usize) -> bool + Sync),
    ) -> Result<Sweep, StudyError> {
        if !(from.is_finite() && to.is_finite()) {
            return Err(StudyError::Input(format!("the range {from} to {to} must be finite numbers")));
        }
        if steps == 0 || steps > MAX_STEPS {
            return Err(StudyError::Input(format!("the number of steps must be 1 to {MAX_STEPS}, not {steps}")));
        }
        self.check_paths(paths)?;
        let n = steps + 1;
        let xs: Vec<f64> = (0..n).map(|i| if i == steps { to } else { from + (to - from) * i as f64 / steps as f64 }).collect();
        let next = std::sync::atomic::AtomicUsize::new(0);
        let done = std::sync::atomic::AtomicUsize::new(0);
        let stop = std::sync::atomic::AtomicBool::new(false);
        use std::sync::atomic::Ordering::SeqCst;
        let work = || {
            let mut out = Vec::new();
            while !stop.load(SeqCst) {
                let i = next.fetch_add(1, SeqCst);
                if i >= n {
                    break;
                }
                out.push((i, self.row(xs[i], paths)));
                if !progress(done.fetch_add(1, SeqCst) + 1, n) {
                    stop.store(true, SeqCst);
                }
            }
            out
        };
        let mut rows = parallel(threads.clamp(1, n), &work);
        rows.sort_by_key(|r| r.0);
        // Rows are taken in order and every taken row is finished: the ones done are 0..k.
        let rows: Vec<Row> = rows.into_iter().map(|r| r.1).collect();
        Ok(Sweep { vary: self.vary.clone(), report: paths.to_vec(), at: self.at.clone(), from, to, steps, interrupted: rows.len() < n, rows })
    }

    fn row(&self, x: f64, paths: &[String]) -> Row {
        match self.measure(x, paths) {
            Ok(values) => {
                let errors: Vec<String> = paths.iter().zip(&values).filter_map(|(p, v)| v.as_ref().err().map(|e| format!("`{p}`: {e}"))).collect();
                Row { value: x, quantities: values.into_iter().map(Result::ok).collect(), error: (!errors.is_empty()).then(|| errors.join("; ")) }
            }
            Err(e) => Row { value: x, quantities: vec![None; paths.len()], error: Some(e) },
        }
    }
}

/// `work` on `threads` scoped threads (on this one where there is one, or no threads at
/// all), its results concatenated.
fn parallel<T: Send>(threads: usize, work: &(dyn Fn() -> Vec<T> + Sync)) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    if threads > 1 {
        return std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads).map(|_| s.spawn(work)).collect();
            let mut all = Vec::new();
            for h in handles {
                match h.join() {
                    Ok(mut v) => all.append(&mut v),
                    Err(panic) => std::panic::resume_unwind(panic),
                }
            }
            all
        });
    }
    let _ = threads;
    work()
}

/// Whether a path error only says the value is undefined at the probed instant.
fn undefined_here(e: &PathError) -> bool {
    e.message.contains("is null at this instant")
}

/// Brent's method ([`crate::roots::Brent`]) on g with g(a) and g(b) of opposite signs, to
/// [`XTOL`] relative in x (or of a millionth of `width`, the range's width, near x = 0).
///
/// `g` may fail at a point: the step from the best point b is then halved, towards b, up
/// to eight times, and the iteration stops with [`StudyError::NoConvergence`] if every try
/// fails. Returns (x, g(x), the final bracket).
fn brent(
    g: &mut dyn FnMut(f64) -> Result<Result<f64, String>, StudyError>,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    width: f64,
) -> Result<(f64, f64, [f64; 2]), StudyError> {
    let mut br = crate::roots::Brent::new((a, fa), (b, fb));
    let tol = |b: f64| XTOL * b.abs().max(1e-6 * width);
    let mut failures: Vec<String> = Vec::new();
    for _ in 0..MAX_ITERATIONS {
        let Some(mut x) = br.next(tol) else {
            let (b, fb) = br.best();
            return Ok((b, fb, if fb == 0.0 { [b, b] } else { br.bracket() }));
        };
        let mut tries = 0;
        loop {
            match g(x)? {
                Ok(v) => {
                    br.accept(v);
                    break;
                }
                Err(msg) => {
                    tries += 1;
                    failures.push(format!("{}: {msg}", num(x)));
                    let b = br.best().0;
                    match br.retreat(2.0 * f64::EPSILON * b.abs() + 0.5 * tol(b)).filter(|_| tries < 8) {
                        Some(y) => x = y,
                        None => {
                            let msg = format!(
                                "the evaluations between {} and {} fail, so the root cannot be followed there: {}",
                                num(b),
                                num(x),
                                failures.last().cloned().unwrap_or_default()
                            );
                            return Err(StudyError::NoConvergence { message: msg, bracket: br.bracket(), history: Vec::new() });
                        }
                    }
                }
            }
        }
    }
    let [lo, hi] = br.bracket();
    Err(StudyError::NoConvergence {
        message: format!("Brent's iteration did not close the bracket in {MAX_ITERATIONS} steps"),
        bracket: [lo, hi],
        history: Vec::new(),
    })
}

/// The browser's `solve(sceneText, request)` (and any caller with JSON in hand).
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SolveRequest {
    /// The parameter: a JSON Pointer into the scene file.
    pub vary: String,
    /// The range [A, B] searched, scene units.
    pub range: [f64; 2],
    /// The quantity and its value.
    pub target: TargetRequest,
    /// Time, s (default 0).
    #[serde(default)]
    pub t: Option<f64>,
    /// Read at this event instead of at `t`.
    #[serde(default)]
    pub event: Option<String>,
}

/// A quantity and the value it must take.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TargetRequest {
    /// A report path.
    pub path: String,
    /// Its target value (SI).
    pub value: f64,
}

/// The browser's `sweep(sceneText, request)`.
#[derive(Clone, Debug, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepRequest {
    /// The parameter: a JSON Pointer into the scene file.
    pub vary: String,
    /// First value, scene units.
    pub from: f64,
    /// Last value, scene units.
    pub to: f64,
    /// Number of intervals (`steps + 1` rows).
    pub steps: usize,
    /// The quantities: report paths.
    pub report: Vec<String>,
    /// Time, s (default 0).
    #[serde(default)]
    pub t: Option<f64>,
    /// Read at this event instead of at `t`.
    #[serde(default)]
    pub event: Option<String>,
}

fn instant(t: Option<f64>, event: Option<String>) -> Result<Instant, StudyError> {
    match (t, event) {
        (Some(_), Some(_)) => Err(StudyError::Input("give `t` or `event`, not both".into())),
        (_, Some(e)) => Ok(Instant::Event(e)),
        (t, None) => Ok(Instant::Time(t.unwrap_or(0.0))),
    }
}

impl SolveRequest {
    /// Runs the request on `scene_text` (on this thread, without progress).
    pub fn run(self, scene_text: &str) -> Result<Solution, StudyError> {
        let study = Study::new(scene_text, &self.vary, instant(self.t, self.event)?)?;
        study.solve(&self.target.path, self.target.value, self.range, &mut |_| true)
    }
}

impl SweepRequest {
    /// Runs the request on `scene_text` (on this thread, without progress).
    pub fn run(self, scene_text: &str) -> Result<Sweep, StudyError> {
        let study = Study::new(scene_text, &self.vary, instant(self.t, self.event)?)?;
        study.sweep(&self.report, self.from, self.to, self.steps, 1, &|_, _| true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn pointers_name_numbers_or_say_what_is_there() {
        let v = json!({ "units": { "angle": "deg" }, "bodies": [ { "name": "a", "mass": 2, "points": { "A/B": [3, 4] } } ] });
        let p = resolve(&v, "/bodies/0/mass").expect("must succeed");
        assert_eq!(p.get(&v), Some(2.0));
        let p = resolve(&v, "/bodies/0/points/A~1B/y").expect("must succeed");
        assert_eq!(p.target, "/bodies/0/points/A~1B/1");
        assert_eq!(p.get(&v), Some(4.0));
        let norm = resolve(&v, "/bodies/0/points/A~1B/norm").expect("must succeed");
        assert_eq!(norm.get(&v), Some(5.0));
        let angle = resolve(&v, "/bodies/0/points/A~1B/angle").expect("must succeed");
        assert!((angle.get(&v).expect("must succeed") - 4f64.atan2(3.0).to_degrees()).abs() < 1e-12);
        let mut w = v.clone();
        norm.set(&mut w, 10.0).expect("must succeed");
        assert_eq!(w.pointer("/bodies/0/points/A~1B").expect("must succeed"), &json!([6.0, 8.0]));
        angle.set(&mut w, 90.0).expect("must succeed");
        let [x, y] = pair(w.pointer("/bodies/0/points/A~1B").expect("must succeed")).expect("must succeed");
        assert!(x.abs() < 1e-12 && (y - 10.0).abs() < 1e-12, "{x} {y}");

        let e = resolve(&v, "/bodies/0").expect_err("must fail");
        assert!(e.contains("`/bodies/0` is an object"), "{e}");
        let e = resolve(&v, "/bodies/9").expect_err("must fail");
        assert!(e.contains("`/bodies/9` does not exist: `/bodies` has 1 element"), "{e}");
        let e = resolve(&v, "/bodies/0/inertia").expect_err("must fail");
        assert!(e.contains("does not exist") && e.contains("`mass`"), "{e}");
        let e = resolve(&v, "/bodies/0/name").expect_err("must fail");
        assert!(e.contains("a string (\"a\")"), "{e}");
        let e = resolve(&v, "/bodies/0/mass/x").expect_err("must fail");
        assert!(e.contains("nothing can follow"), "{e}");
        let e = resolve(&v, "/bodies/0/points/A~1B").expect_err("must fail");
        assert!(e.contains("pair"), "{e}");
        let e = resolve(&v, "/bodies/01").expect_err("must fail");
        assert!(e.contains("index"), "{e}");
        assert!(resolve(&v, "").is_err());
    }

    /// g(x) = x³ − 2x − 5 (Wallis's equation): root 2.0945514815423265.
    #[test]
    fn brent_finds_wallis_root_and_steps_around_failures() {
        let root = 2.094_551_481_542_326_5;
        let mut calls = 0;
        let mut g = |x: f64| {
            calls += 1;
            Ok(Ok(x * x * x - 2.0 * x - 5.0))
        };
        let (x, _, br) = brent(&mut g, (2.0, -1.0), (3.0, 16.0), 1.0).expect("must succeed");
        assert!((x - root).abs() < 1e-9, "{x}");
        assert!(br[1] - br[0] < 1e-9);
        assert!(calls < 15, "{calls}");
        // Fails on (2.3, 2.8): the iteration must still find the root left of the gap.
        let mut g = |x: f64| Ok(if (2.3..2.8).contains(&x) { Err("no".to_string()) } else { Ok(x * x * x - 2.0 * x - 5.0) });
        let (x, _, _) = brent(&mut g, (2.0, -1.0), (3.0, 16.0), 1.0).expect("must succeed");
        assert!((x - root).abs() < 1e-9, "{x}");
        // Fails everywhere inside: a clear error, not NaN.
        let mut g = |x: f64| Ok(if x > 2.0 && x < 3.0 { Err("does not assemble".to_string()) } else { Ok(x - 2.5) });
        let e = brent(&mut g, (2.0, -0.5), (3.0, 0.5), 1.0).expect_err("must fail");
        assert!(e.to_string().contains("does not assemble"), "{e}");
    }
}
