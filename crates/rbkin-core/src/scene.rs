//! Loading a scene: JSON text → [`SceneSpec`] → validated [`Model`], assembled at t = 0.
//!
//! Every problem is collected with its JSON path before anything is returned: syntax and
//! type errors (one per top-level item, via `serde_path_to_error`), duplicate keys,
//! unknown names, impossible values (NaN, negative radii), size limits, and finally a
//! mechanism that cannot be assembled. No input makes the loader panic.

use crate::constraint::{
    gear::{no_slip_value, Mesh},
    rolling::Friction,
    Constraint, ConstraintKind, Cord, Driver, DriverTarget, Gear, MotionLaw, Pin, PinInSlot, RollingCircle, RollingLine, Slider, Weld,
};
use crate::error::{Problem, SceneError};
use crate::event::{Action, Event, Quantity};
use crate::kinematics::{structure, Kinematics, SolveOptions, Structure};
use crate::load::{Application, Load, LoadKind};
use crate::math::{rot, Vec2};
use crate::model::{Body, BodyId, CircleRef, Frame, LineRef, MassProps, Model, NamedLine, NamedPoint, PointRef};
use crate::shape::Shape;
use crate::spec::*;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// Size limits of a scene.
pub mod limits {
    /// Largest scene file, bytes.
    pub const FILE_BYTES: usize = 4 << 20;
    /// Most moving bodies: a chain of this many loads, assembles and solves in about 0.3 s
    /// (one core, release build); the dense solves grow with the cube of the size, so the
    /// limit bounds the work of every load.
    pub const BODIES: usize = 500;
    /// Most joints (and most loads).
    pub const JOINTS: usize = 2000;
    /// Most drivers.
    pub const DRIVERS: usize = 500;
    /// Most named points (or lines, or shapes) per body.
    pub const PER_BODY: usize = 256;
    /// Most events.
    pub const EVENTS: usize = 64;
    /// Most polynomial coefficients.
    pub const COEFFICIENTS: usize = 16;
    /// Largest coordinate magnitude, in metres.
    pub const COORDINATE: f64 = 1e6;
    /// Largest magnitude of any number once in SI units (forces, stiffnesses, rates, …).
    pub const MAGNITUDE: f64 = 1e12;
}

/// A loaded scene: the file as written and the model it describes.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The file, parsed.
    pub spec: SceneSpec,
    /// The validated model, assembled at t = 0.
    pub model: Model,
    /// Mobility and redundancy at the drawn pose.
    pub structure: Structure,
    /// What the loader had to say that is not an error: points the assembly moved, joints
    /// that did not hold as drawn.
    pub warnings: Vec<String>,
}

/// A number for messages: as written where that is short, in scientific notation otherwise.
fn show(v: f64) -> String {
    if v == 0.0 || (1e-6..1e9).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The JSON path of a member of the object at `path`.
pub fn child(path: &str, key: &str) -> String {
    if !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') && !key.starts_with(|c: char| c.is_ascii_digit()) {
        format!("{path}.{key}")
    } else {
        format!("{path}[{}]", serde_json::to_string(key).unwrap_or_default())
    }
}

/// Loads and validates scene text.
pub fn load(text: &str) -> Result<Scene, SceneError> {
    if text.len() > limits::FILE_BYTES {
        return Err(SceneError::one("$", format!("the file is {} bytes; the limit is {} bytes", text.len(), limits::FILE_BYTES)));
    }
    let (value, mut problems) = crate::json::parse(text);
    let value: Value = match value {
        Ok(v) => v,
        Err(e) => {
            problems.push(Problem { path: "$".into(), message: format!("not valid JSON: {e}") });
            return Err(SceneError { problems });
        }
    };
    let spec = parse_spec(&value, &mut problems);
    let Some(spec) = spec else { return Err(SceneError { problems }) };
    if !problems.is_empty() {
        return Err(SceneError { problems });
    }
    from_spec(spec)
}

/// Loads and validates a scene already read as JSON ([`crate::study`] changes one number of
/// a parsed file per evaluation). Duplicate keys cannot be seen in a `Value`: read text with
/// [`load`].
pub fn load_value(value: &Value) -> Result<Scene, SceneError> {
    let mut problems = Vec::new();
    let spec = parse_spec(value, &mut problems);
    let Some(spec) = spec else { return Err(SceneError { problems }) };
    if !problems.is_empty() {
        return Err(SceneError { problems });
    }
    from_spec(spec)
}

/// Validates an already parsed spec.
pub fn from_spec(spec: SceneSpec) -> Result<Scene, SceneError> {
    let mut b = Builder::new(&spec);
    b.build(&spec);
    if !b.problems.is_empty() {
        return Err(SceneError { problems: b.problems });
    }
    let mut model = b.finish(&spec);
    // Assemble at t = 0 from the drawn pose.
    let mut q = model.q0.clone();
    let mut kin = Kinematics::new(&model, SolveOptions::default());
    let drawn_rows: Vec<f64> = kin.eval(&q, &[], 0.0).map(|rows| rows.iter().map(|r| r.phi).collect()).unwrap_or_default();
    if let Err(e) = kin.assemble(&mut q, 0.0) {
        return Err(SceneError::one("$.joints", format!("the mechanism cannot be assembled as drawn: {e}")));
    }
    let mut warnings = assembly_changes(&model, &drawn_rows, &q);
    if spec.assembly == crate::spec::Assembly::Strict && !warnings.is_empty() {
        return Err(SceneError {
            problems: warnings.iter().map(|w| Problem { path: "$.joints".into(), message: format!("`assembly` is strict: {w}") }).collect(),
        });
    }
    model.q0 = q;
    let structure = match structure(&model, &model.q0) {
        Ok(s) => s,
        Err(e) => return Err(SceneError::one("$.joints", e.to_string())),
    };
    if structure.redundant > 0 {
        model.redundant_rows = crate::kinematics::dependent_rows(&model, &model.q0).unwrap_or_default();
    }
    if let Some(sim) = model.simulated.as_deref_mut() {
        sim.q0.clone_from(&model.q0);
        sim.redundant_rows.clone_from(&model.redundant_rows);
    }
    if structure.overdriven > 0 {
        return Err(SceneError::one(
            "$.drivers",
            format!(
                "{} driver equation(s) contradict the joints or each other: the drivers prescribe a coordinate the joints already fix",
                structure.overdriven
            ),
        ));
    }
    if structure.dof > 0 && crate::report::has_masses(&model) {
        let changes = initial_velocity_changes(&spec, &model);
        if spec.initial_velocity == crate::spec::InitialVelocity::Strict && !changes.is_empty() {
            return Err(SceneError {
                problems: changes.into_iter().map(|(path, w)| Problem { path, message: format!("`initial_velocity` is strict: {w}") }).collect(),
            });
        }
        warnings.extend(changes.into_iter().map(|c| c.1));
    }
    Ok(Scene { spec, model, structure, warnings })
}

/// A velocity for messages: six decimals, trailing zeros trimmed; scientific when that
/// would show nothing.
fn short(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "0" | "-0" if v != 0.0 => format!("{v:.3e}"),
        "-0" => "0".into(),
        _ => s.to_string(),
    }
}

/// The bodies with stated initial velocities that a simulation changes to fit the joints
/// ([`crate::simulate::initial_velocities`]: the impulsive projection in the metric of the
/// masses): per body, the JSON path of what it states and the account, in words, with the
/// values before and after (SI). A body counts as changed when |Δv| + |Δω| ℓ exceeds 1e-9
/// of the largest speed of the motion (|v| or |ω| ℓ, ℓ the mechanism's size) and 1e-12 m/s.
/// Nothing where the velocities cannot be made consistent: the simulation reports that.
fn initial_velocity_changes(spec: &SceneSpec, model: &Model) -> Vec<(String, String)> {
    let mut kin = crate::dynamics::Kinetics::new(model);
    let Ok(qd) = crate::simulate::initial_velocities(&mut kin, &model.q0) else { return Vec::new() };
    let nb = model.bodies.len();
    let frames: Vec<Frame> = (0..nb).map(|k| Frame::of(BodyId(k), &model.q0, &[], &[])).collect();
    let (lo, hi) = model.extent(&frames);
    let size = (hi - lo).norm();
    let size = if size.is_finite() && size > 0.0 { size } else { 1.0 };
    let speed = |v: &[f64]| v.chunks(3).map(|c| c[0].hypot(c[1]).max(c[2].abs() * size)).fold(0.0, f64::max);
    let tol = 1e-9 * speed(&model.qd0).max(speed(&qd)) + 1e-12;
    let mut out = Vec::new();
    for (i, b) in spec.bodies.iter().enumerate() {
        if b.velocity.is_none() && b.omega.is_none() {
            continue;
        }
        let (before, after) = (&model.qd0[3 * i..3 * i + 3], &qd[3 * i..3 * i + 3]);
        let dv = (after[0] - before[0]).hypot(after[1] - before[1]);
        let dw = (after[2] - before[2]).abs();
        if !(dv + dw * size > tol) {
            continue;
        }
        let path = if b.velocity.is_some() && dv > tol {
            format!("$.bodies[{i}].velocity")
        } else if b.omega.is_some() && dw * size > tol {
            format!("$.bodies[{i}].omega")
        } else {
            format!("$.bodies[{i}]")
        };
        out.push((
            path,
            format!(
                "the stated initial velocities of `{}` do not fit the joints: projected as an ideal impulse of the joints would change them (the momenta the joints do not resist are kept), v ({}, {}) → ({}, {}) m/s, ω {} → {} rad/s",
                b.name,
                short(before[0]),
                short(before[1]),
                short(after[0]),
                short(after[1]),
                short(before[2]),
                short(after[2])
            ),
        ));
    }
    out
}

/// What assembling changed of the drawn pose, in words: each joint whose equations did not
/// hold as drawn (their largest residual, m or rad) and each named point that moved, beyond
/// 1e-6 of the mechanism's size (or 1e-9 rad).
fn assembly_changes(model: &Model, drawn_rows: &[f64], q: &[f64]) -> Vec<String> {
    let nb = model.bodies.len();
    let frames = |q: &[f64]| (0..nb).map(|k| Frame::of(BodyId(k), q, &[], &[])).collect::<Vec<_>>();
    let (before, after) = (frames(&model.q0), frames(q));
    let (lo, hi) = model.extent(&before);
    let size = (hi - lo).norm();
    let tol = if size.is_finite() && size > 0.0 { 1e-6 * size } else { 1e-9 };
    let mut out = Vec::new();
    let mut row = 0;
    for c in &model.constraints {
        let n = c.kind.rows();
        let worst = drawn_rows.get(row..row + n).map(|r| r.iter().fold(0.0f64, |m, x| m.max(x.abs()))).unwrap_or(0.0);
        row += n;
        if !c.kind.is_driver() && worst > tol {
            out.push(format!("joint `{}` ({}) does not hold as drawn: its equations are off by {} (m or rad)", c.name, c.kind.type_name(), show(worst)));
        }
    }
    for (id, b) in model.moving_bodies() {
        for p in &b.points {
            let (x0, x1) = (before[id.0].pos(p.local), after[id.0].pos(p.local));
            let d = (x1 - x0).norm();
            if d > tol {
                out.push(format!(
                    "assembling moved {}.{} by {} m, from ({}, {}) to ({}, {})",
                    b.name,
                    p.name,
                    show(d),
                    show(x0.x),
                    show(x0.y),
                    show(x1.x),
                    show(x1.y)
                ));
            }
        }
    }
    out
}

fn part<T: DeserializeOwned>(v: &Value, path: &str, problems: &mut Vec<Problem>) -> Option<T> {
    match serde_path_to_error::deserialize::<_, T>(v) {
        Ok(t) => Some(t),
        Err(e) => {
            let outer = e.path().to_string();
            let text = e.into_inner().to_string();
            // An error inside a tagged object (a joint, a law, …) carries its path within
            // the object at the head of its message (see `crate::tagged`).
            let (inner, message) = crate::tagged::split_marked(&text);
            let inner = crate::tagged::join(&outer, inner.unwrap_or(""));
            problems.push(Problem { path: crate::tagged::join(path, &inner), message: message.to_string() });
            None
        }
    }
}

fn parse_list<T: DeserializeOwned>(v: Option<&Value>, path: &str, limit: usize, problems: &mut Vec<Problem>) -> Vec<T> {
    let Some(v) = v else { return Vec::new() };
    let Some(arr) = v.as_array() else {
        problems.push(Problem { path: path.into(), message: "expected an array".into() });
        return Vec::new();
    };
    if arr.len() > limit {
        problems.push(Problem { path: path.into(), message: format!("{} entries; the limit is {limit}", arr.len()) });
        return Vec::new();
    }
    arr.iter().enumerate().filter_map(|(i, e)| part::<T>(e, &format!("{path}[{i}]"), problems)).collect()
}

fn parse_spec(v: &Value, problems: &mut Vec<Problem>) -> Option<SceneSpec> {
    let Some(obj) = v.as_object() else {
        problems.push(Problem { path: "$".into(), message: "a scene is a JSON object".into() });
        return None;
    };
    const KNOWN: [&str; 16] = [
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
        "loads",
        "events",
        "simulation",
        "duration",
        "assembly",
        "initial_velocity",
    ];
    for k in obj.keys() {
        if !KNOWN.contains(&k.as_str()) {
            problems.push(Problem { path: child("$", k), message: format!("unknown field `{k}`; expected one of {}", KNOWN.join(", ")) });
        }
    }
    match obj.get("format").and_then(Value::as_str) {
        Some(FORMAT) => {}
        Some(other) => problems.push(Problem { path: "$.format".into(), message: format!("expected \"{FORMAT}\", found \"{other}\"") }),
        None => problems.push(Problem { path: "$.format".into(), message: format!("missing field `format` (must be \"{FORMAT}\")") }),
    }
    match obj.get("version").and_then(Value::as_u64) {
        Some(v) if v == VERSION as u64 => {}
        Some(v) => problems.push(Problem { path: "$.version".into(), message: format!("version {v} is not supported; this build reads version {VERSION}") }),
        None => problems.push(Problem { path: "$.version".into(), message: format!("missing or non-integer `version` (must be {VERSION})") }),
    }
    // Points given by a dimension are placed first (crate::dimension): the rest reads coordinates.
    #[cfg(feature = "dimensions")]
    let placed = crate::dimension::resolve(obj, problems);
    #[cfg(feature = "dimensions")]
    let obj = placed.as_ref().and_then(Value::as_object).unwrap_or(obj);
    let get = |k: &str| obj.get(k);
    let title = get("title").map(|v| part::<String>(v, "$.title", problems)).unwrap_or(Some(String::new()));
    let description = get("description").map(|v| part::<String>(v, "$.description", problems)).unwrap_or(Some(String::new()));
    let units = get("units").map(|v| part::<Units>(v, "$.units", problems)).unwrap_or(Some(Units::default()));
    let gravity = get("gravity").map(|v| part::<[f64; 2]>(v, "$.gravity", problems));
    let ground = get("ground").map(|v| part::<GroundSpec>(v, "$.ground", problems)).unwrap_or(Some(GroundSpec::default()));
    let duration = get("duration").map(|v| part::<f64>(v, "$.duration", problems));
    if get("bodies").is_none() {
        problems.push(Problem { path: "$.bodies".into(), message: "missing field `bodies`".into() });
    }
    let bodies = parse_list::<BodySpec>(get("bodies"), "$.bodies", limits::BODIES, problems);
    let joints = parse_list::<JointSpec>(get("joints"), "$.joints", limits::JOINTS, problems);
    let drivers = parse_list::<DriverSpec>(get("drivers"), "$.drivers", limits::DRIVERS, problems);
    let loads = parse_list::<LoadSpec>(get("loads"), "$.loads", limits::JOINTS, problems);
    let events = parse_list::<EventSpec>(get("events"), "$.events", limits::EVENTS, problems);
    let simulation = get("simulation").map(|v| part::<SimulationSpec>(v, "$.simulation", problems));
    let assembly = get("assembly").map(|v| part::<crate::spec::Assembly>(v, "$.assembly", problems)).unwrap_or(Some(Default::default()));
    let initial_velocity =
        get("initial_velocity").map(|v| part::<crate::spec::InitialVelocity>(v, "$.initial_velocity", problems)).unwrap_or(Some(Default::default()));
    Some(SceneSpec {
        format: FORMAT.into(),
        version: VERSION,
        title: title?,
        description: description?,
        units: units?,
        gravity: gravity.flatten(),
        ground: ground?,
        bodies,
        joints,
        drivers,
        loads,
        events,
        simulation: simulation.flatten(),
        duration: duration.flatten(),
        assembly: assembly?,
        initial_velocity: initial_velocity?,
    })
}

/// Turns a spec into a model, collecting problems.
struct Builder {
    problems: Vec<Problem>,
    len: f64,
    ang: f64,
    bodies: Vec<Body>,
    /// Drawn frames, ground first.
    frames: Vec<Frame>,
    q0: Vec<f64>,
    qd0: Vec<f64>,
    constraints: Vec<Constraint>,
    events: Vec<Event>,
    loads: Vec<Load>,
    /// Joints declared by `add_joint` actions (the last of `constraints`).
    added: usize,
}

impl Builder {
    fn new(spec: &SceneSpec) -> Self {
        Builder {
            problems: Vec::new(),
            len: spec.units.length.to_si(),
            ang: spec.units.angle.to_si(),
            bodies: Vec::new(),
            frames: Vec::new(),
            q0: Vec::new(),
            qd0: Vec::new(),
            constraints: Vec::new(),
            events: Vec::new(),
            loads: Vec::new(),
            added: 0,
        }
    }

    fn err(&mut self, path: impl Into<String>, msg: impl Into<String>) {
        self.problems.push(Problem { path: path.into(), message: msg.into() });
    }

    /// A finite number, converted by `k`, within ±[`limits::MAGNITUDE`] once in SI.
    fn num(&mut self, path: &str, v: f64, k: f64) -> f64 {
        if !v.is_finite() {
            self.err(path, "must be a finite number");
            return 0.0;
        }
        let x = v * k;
        if !(x.abs() <= limits::MAGNITUDE) {
            self.err(path, format!("{} is beyond the supported range (±{:e} in SI units)", show(v), limits::MAGNITUDE));
            return 0.0;
        }
        x
    }

    /// A direction vector: finite components within the number range, not zero, returned
    /// as a unit vector.
    fn direction(&mut self, path: &str, d: [f64; 2]) -> Option<Vec2> {
        let before = self.problems.len();
        let x = self.num(&format!("{path}[0]"), d[0], 1.0);
        let y = self.num(&format!("{path}[1]"), d[1], 1.0);
        if self.problems.len() > before {
            return None;
        }
        let v = Vec2::new(x, y);
        if !(v.norm() > 1e-12) {
            self.err(path, "direction must not be zero");
            return None;
        }
        Some(v.normalize())
    }

    /// A positive number; below 1e-12 in SI (a radius of a picometre) counts as zero.
    fn pos_num(&mut self, path: &str, v: f64, k: f64, what: &str) -> f64 {
        let x = self.num(path, v, k);
        if !(x > 1e-12) && v.is_finite() && x.abs() <= limits::MAGNITUDE {
            self.err(path, format!("{what} must be positive (found {})", show(v)));
        }
        x
    }

    fn coord(&mut self, path: &str, p: [f64; 2]) -> Vec2 {
        let x = self.num(&format!("{path}[0]"), p[0], self.len);
        let y = self.num(&format!("{path}[1]"), p[1], self.len);
        if x.abs() > limits::COORDINATE || y.abs() > limits::COORDINATE {
            self.err(path, format!("coordinates beyond {} m", limits::COORDINATE));
        }
        Vec2::new(x, y)
    }

    fn name_ok(&mut self, path: &str, name: &str, what: &str) {
        if name.is_empty() {
            self.err(path, format!("{what} name is empty"));
        } else if name.contains('.') {
            self.err(path, format!("{what} name `{name}` contains a dot; dots separate body and point names"));
        } else if name.len() > 64 {
            self.err(path, format!("{what} name is longer than 64 characters"));
        }
    }

    fn body_id(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name).map(BodyId)
    }

    fn body_names(&self) -> String {
        let mut v: Vec<&str> = self.bodies.iter().skip(1).map(|b| b.name.as_str()).collect();
        v.truncate(12);
        v.join(", ")
    }

    /// Resolves `"body.point"`.
    fn point(&mut self, path: &str, s: &str) -> Option<PointRef> {
        let Some((b, p)) = s.split_once('.') else {
            self.err(path, format!("`{s}` is not of the form \"body.point\""));
            return None;
        };
        let Some(id) = self.body_id(b) else {
            let names = self.body_names();
            self.err(path, format!("unknown body `{b}` (bodies: ground, {names})"));
            return None;
        };
        match self.bodies[id.0].point(p) {
            Some(local) => Some(PointRef { body: id, local }),
            None => {
                let pts = &self.bodies[id.0].points;
                let mut names: Vec<String> = pts.iter().take(12).map(|p| p.name.clone()).collect();
                if pts.len() > 12 {
                    names.push(format!("… {} more", pts.len() - 12));
                }
                self.err(path, format!("body `{b}` has no point `{p}` (its points: {})", names.join(", ")));
                None
            }
        }
    }

    /// Resolves `"body.line"`.
    fn line(&mut self, path: &str, s: &str) -> Option<LineRef> {
        let Some((b, l)) = s.split_once('.') else {
            self.err(path, format!("`{s}` is not of the form \"body.line\""));
            return None;
        };
        let Some(id) = self.body_id(b) else {
            let names = self.body_names();
            self.err(path, format!("unknown body `{b}` (bodies: ground, {names})"));
            return None;
        };
        match self.bodies[id.0].lines.iter().find(|x| x.name == l) {
            Some(line) => Some(LineRef { body: id, local: line.local, dir: line.dir }),
            None => {
                let names: Vec<String> = self.bodies[id.0].lines.iter().take(12).map(|p| p.name.clone()).collect();
                self.err(path, format!("body `{b}` has no line `{l}` (its lines: {})", names.join(", ")));
                None
            }
        }
    }

    fn circle(&mut self, path: &str, c: &CircleSpec) -> Option<CircleRef> {
        let p = self.point(&format!("{path}.center"), &c.center);
        let r = self.pos_num(&format!("{path}.radius"), c.radius, self.len, "radius");
        p.map(|p| CircleRef { body: p.body, center: p.local, radius: r })
    }

    /// A point of a body given by name or world coordinates, as body coordinates.
    fn local_point(&mut self, path: &str, body: usize, p: &PointSpec) -> Vec2 {
        match p {
            PointSpec::At(xy) => {
                let w = self.coord(path, *xy);
                self.frames.get(body).map(|f| f.to_local(w)).unwrap_or(w)
            }
            PointSpec::Name(n) => match self.bodies[body].point(n) {
                Some(l) => l,
                None => {
                    let b = self.bodies[body].name.clone();
                    self.err(path, format!("body `{b}` has no point `{n}`"));
                    Vec2::zeros()
                }
            },
        }
    }

    fn lines(&mut self, path: &str, body: usize, lines: &std::collections::BTreeMap<String, LineSpec>) {
        if lines.len() > limits::PER_BODY {
            self.err(path, format!("more than {} lines", limits::PER_BODY));
            return;
        }
        for (name, l) in lines {
            let lp = child(path, name);
            self.name_ok(&lp, name, "line");
            let through = self.local_point(&format!("{lp}.through"), body, &l.through);
            let Some(d) = self.direction(&format!("{lp}.direction"), l.direction) else { continue };
            let dir = rot(-self.frames[body].phi) * d;
            self.bodies[body].lines.push(NamedLine { name: name.clone(), local: through, dir });
        }
    }

    fn build(&mut self, spec: &SceneSpec) {
        // Ground.
        self.bodies.push(Body { name: "ground".into(), points: vec![], lines: vec![], shapes: vec![], mass: None });
        self.frames.push(Frame::GROUND);
        if spec.ground.points.len() > limits::PER_BODY {
            self.err("$.ground.points", format!("more than {} points", limits::PER_BODY));
        }
        for (name, p) in &spec.ground.points {
            let path = child("$.ground.points", name);
            self.name_ok(&path, name, "point");
            let w = self.coord(&path, *p);
            self.bodies[0].points.push(NamedPoint { name: name.clone(), local: w });
        }
        self.lines("$.ground.lines", 0, &spec.ground.lines);

        // Bodies: frames and points first, so joints can refer to any of them.
        if spec.bodies.is_empty() {
            self.err("$.bodies", "a scene needs at least one moving body");
        }
        for (i, b) in spec.bodies.iter().enumerate() {
            let path = format!("$.bodies[{i}]");
            self.name_ok(&format!("{path}.name"), &b.name, "body");
            if b.name == "ground" {
                self.err(format!("{path}.name"), "`ground` is reserved for the fixed frame");
            } else if self.body_id(&b.name).is_some() {
                self.err(format!("{path}.name"), format!("duplicate body name `{}`", b.name));
            }
            if b.points.len() > limits::PER_BODY || b.shapes.len() > limits::PER_BODY {
                self.err(&path, format!("more than {} points or shapes", limits::PER_BODY));
            }
            let mut pts = Vec::new();
            for (name, p) in &b.points {
                let pp = child(&format!("{path}.points"), name);
                self.name_ok(&pp, name, "point");
                pts.push((name.clone(), self.coord(&pp, *p)));
            }
            let mut origin = match b.position {
                Some(p) => self.coord(&format!("{path}.position"), p),
                None if !pts.is_empty() => pts.iter().map(|p| p.1).sum::<Vec2>() / pts.len() as f64,
                None if b.mass_properties.is_some() => Vec2::zeros(),
                None => {
                    self.err(&path, "a body needs a `position` or at least one point");
                    Vec2::zeros()
                }
            };
            let mut computed_mass = None;
            if let Some(ms) = &b.mass_properties {
                if b.mass.is_some() || b.inertia.is_some() || b.gyration.is_some() {
                    self.err(format!("{path}.mass_properties"), "give `mass_properties` or `mass` (with `inertia`/`gyration`), not both");
                }
                let opts = crate::massprops::EvalOptions { length_to_si: self.len, angle_to_si: self.ang, default_centre: origin };
                match crate::massprops::evaluate_with(ms, &opts) {
                    Ok(sum) => {
                        if b.position.is_none() {
                            origin = sum.centre;
                        } else if (sum.centre - origin).norm() > 1e-9 * (1.0 + origin.norm()) {
                            self.err(
                                format!("{path}.position"),
                                format!(
                                    "the mass centre from `mass_properties` is at ({:.6}, {:.6}) m, not at `position`; leave `position` out or move it there",
                                    sum.centre.x, sum.centre.y
                                ),
                            );
                        }
                        computed_mass = Some(sum.props());
                    }
                    Err(errs) => {
                        for (rel, msg) in errs {
                            let p = if rel.is_empty() {
                                format!("{path}.mass_properties")
                            } else if rel.starts_with('[') {
                                format!("{path}.mass_properties{rel}")
                            } else {
                                format!("{path}.mass_properties.{rel}")
                            };
                            self.err(p, msg);
                        }
                    }
                }
            }
            if b.mass.is_some() && b.position.is_none() {
                self.err(format!("{path}.position"), "a body with a mass needs `position`: its mass centre");
            }
            let phi = self.num(&format!("{path}.angle"), b.angle, self.ang);
            let frame = Frame { r: origin, phi, cs: (phi.cos(), phi.sin()), ..Frame::GROUND };
            let points = pts.into_iter().map(|(name, w)| NamedPoint { name, local: frame.to_local(w) }).collect();
            self.frames.push(frame);
            self.bodies.push(Body { name: b.name.clone(), points, lines: vec![], shapes: vec![], mass: None });
            let id = self.bodies.len() - 1;
            self.lines(&format!("{path}.lines"), id, &b.lines);
            self.q0.extend_from_slice(&[origin.x, origin.y, phi]);
            let v = match b.velocity {
                Some(v) => self.coord(&format!("{path}.velocity"), v),
                None => Vec2::zeros(),
            };
            let w = b.omega.map(|w| self.num(&format!("{path}.omega"), w, self.ang)).unwrap_or(0.0);
            self.qd0.extend_from_slice(&[v.x, v.y, w]);
            self.mass(&path, id, b);
            if let Some(mp) = computed_mass {
                self.bodies[id].mass = Some(mp);
            }
            self.shapes(&path, id, b);
        }
        for (i, j) in spec.joints.iter().enumerate() {
            self.joint(&format!("$.joints[{i}]"), i, j);
        }
        for (i, d) in spec.drivers.iter().enumerate() {
            self.driver(&format!("$.drivers[{i}]"), i, d);
        }
        let mut names = std::collections::HashSet::new();
        for (k, c) in self.constraints.clone().iter().enumerate() {
            if !names.insert(c.name.clone()) {
                let path = if k < spec.joints.len() { format!("$.joints[{k}].name") } else { format!("$.drivers[{}].name", k - spec.joints.len()) };
                self.err(path, format!("duplicate joint or driver name `{}`", c.name));
            }
        }
        for (i, l) in spec.loads.iter().enumerate() {
            self.load(&format!("$.loads[{i}]"), i, l);
        }
        let before = self.constraints.len();
        for (i, e) in spec.events.iter().enumerate() {
            self.event(&format!("$.events[{i}]"), e);
        }
        self.added = self.constraints.len() - before;
        if let Some(sim) = &spec.simulation {
            if let Some(u) = sim.until {
                self.pos_num("$.simulation.until", u, 1.0, "end time");
            }
            if let Some(dt) = sim.dt {
                self.pos_num("$.simulation.dt", dt, 1.0, "output step");
            }
            if let Some(b) = sim.max_substeps_per_second {
                self.pos_num("$.simulation.max_substeps_per_second", b, 1.0, "work budget");
            }
        }
        if let Some(g) = spec.gravity {
            self.coord("$.gravity", g);
        }
        if let Some(d) = spec.duration {
            self.pos_num("$.duration", d, 1.0, "duration");
        }
    }

    fn mass(&mut self, path: &str, id: usize, b: &BodySpec) {
        let Some(m) = b.mass else {
            if b.inertia.is_some() || b.gyration.is_some() {
                self.err(format!("{path}.mass"), "`inertia` or `gyration` given without `mass`");
            }
            return;
        };
        let m = self.num(&format!("{path}.mass"), m, 1.0);
        if m < 0.0 {
            self.err(format!("{path}.mass"), "mass must not be negative");
        }
        let inertia = match (b.inertia, b.gyration) {
            (Some(_), Some(_)) => {
                self.err(format!("{path}.gyration"), "give `inertia` or `gyration`, not both");
                0.0
            }
            (Some(i), None) => self.num(&format!("{path}.inertia"), i, self.len * self.len),
            (None, Some(k)) => {
                let k = self.num(&format!("{path}.gyration"), k, self.len);
                m * k * k
            }
            (None, None) => 0.0,
        };
        if inertia < 0.0 {
            self.err(format!("{path}.inertia"), "inertia must not be negative");
        }
        self.bodies[id].mass = Some(MassProps { mass: m, inertia });
    }

    fn shapes(&mut self, path: &str, id: usize, b: &BodySpec) {
        let mut shapes = Vec::new();
        for (k, s) in b.shapes.iter().enumerate() {
            let sp = format!("{path}.shapes[{k}]");
            let shape = match s {
                ShapeSpec::Bar { points } => {
                    if points.len() < 2 {
                        self.err(format!("{sp}.points"), "a bar needs at least two points");
                    }
                    let pts = points.iter().enumerate().map(|(j, p)| self.local_point(&format!("{sp}.points[{j}]"), id, p)).collect();
                    Shape::Bar { points: pts }
                }
                ShapeSpec::Disk { center, radius } => Shape::Disk {
                    center: self.local_point(&format!("{sp}.center"), id, center),
                    radius: self.pos_num(&format!("{sp}.radius"), *radius, self.len, "radius"),
                },
                ShapeSpec::Wheel { center, radius, spokes } => Shape::Wheel {
                    center: self.local_point(&format!("{sp}.center"), id, center),
                    radius: self.pos_num(&format!("{sp}.radius"), *radius, self.len, "radius"),
                    spokes: (*spokes).min(64),
                },
                ShapeSpec::Plate { vertices } => {
                    if vertices.len() < 3 {
                        self.err(format!("{sp}.vertices"), "a plate needs at least three vertices");
                    }
                    let v = vertices.iter().enumerate().map(|(j, p)| self.local_point(&format!("{sp}.vertices[{j}]"), id, p)).collect();
                    Shape::Plate { vertices: v }
                }
                ShapeSpec::Block { center, width, height, angle } => Shape::Block {
                    center: self.local_point(&format!("{sp}.center"), id, center),
                    width: self.pos_num(&format!("{sp}.width"), *width, self.len, "width"),
                    height: self.pos_num(&format!("{sp}.height"), *height, self.len, "height"),
                    angle: self.num(&format!("{sp}.angle"), *angle, self.ang) - self.frames[id].phi,
                },
            };
            shapes.push(shape);
        }
        if shapes.is_empty() && self.bodies[id].points.len() >= 2 {
            shapes.push(Shape::Bar { points: self.bodies[id].points.iter().map(|p| p.local).collect() });
        }
        self.bodies[id].shapes = shapes;
    }

    fn same_body(&mut self, path: &str, a: BodyId, b: BodyId) -> bool {
        if a == b {
            let n = self.bodies[a.0].name.clone();
            self.err(path, format!("both ends are on body `{n}`: a joint connects two different bodies"));
            return true;
        }
        false
    }

    fn joint(&mut self, path: &str, i: usize, j: &JointSpec) {
        let default_name = |s: &str| s.split_once('.').map(|x| x.1.to_string()).unwrap_or_else(|| format!("joint{i}"));
        let (name, kind) = match j {
            JointSpec::Pin { name, a, b } => {
                let (pa, pb) = (self.point(&format!("{path}.a"), a), self.point(&format!("{path}.b"), b));
                let (Some(pa), Some(pb)) = (pa, pb) else { return };
                if self.same_body(path, pa.body, pb.body) {
                    return;
                }
                (name.clone().unwrap_or_else(|| default_name(a)), ConstraintKind::Pin(Pin { a: pa, b: pb }))
            }
            JointSpec::Weld { name, a, b } => {
                let (pa, pb) = (self.point(&format!("{path}.a"), a), self.point(&format!("{path}.b"), b));
                let (Some(pa), Some(pb)) = (pa, pb) else { return };
                if self.same_body(path, pa.body, pb.body) {
                    return;
                }
                (name.clone().unwrap_or_else(|| default_name(a)), ConstraintKind::Weld(Weld::drawn(pa, pb, &self.frames)))
            }
            JointSpec::Slider { name, point, line } | JointSpec::PinInSlot { name, point, line, .. } => {
                let (p, l) = (self.point(&format!("{path}.point"), point), self.line(&format!("{path}.line"), line));
                let (Some(p), Some(l)) = (p, l) else { return };
                if self.same_body(path, p.body, l.body) {
                    return;
                }
                let n = name.clone().unwrap_or_else(|| default_name(point));
                if matches!(j, JointSpec::Slider { .. }) {
                    (n, ConstraintKind::Slider(Slider::drawn(p, l, &self.frames)))
                } else {
                    let unilateral = match j {
                        JointSpec::PinInSlot { unilateral: Some(c), .. } => {
                            let e = self.restitution(&format!("{path}.unilateral.restitution"), c.restitution);
                            let (side, gap) = PinInSlot::drawn_side(p, l, &self.frames);
                            if side == 0.0 {
                                self.err(
                                    format!("{path}.unilateral"),
                                    "the body's mass centre lies on the line: which side the contact pushes toward is not defined",
                                );
                            }
                            if gap < -1e-9 {
                                self.err(format!("{path}.point"), "the point is drawn on the wrong side of a one-sided contact");
                            }
                            Some((side.signum(), e, gap > 1e-9))
                        }
                        _ => None,
                    };
                    (n, ConstraintKind::PinInSlot(PinInSlot { point: p, line: l, unilateral }))
                }
            }
            JointSpec::Rolling { name, wheel, line, circle, inside, friction, unilateral } => {
                let friction = friction.as_ref().and_then(|fr| self.friction(&format!("{path}.friction"), fr));
                let w = self.circle(&format!("{path}.wheel"), wheel);
                let n = name.clone().unwrap_or_else(|| format!("rolling{i}"));
                match (line, circle) {
                    (Some(l), None) => {
                        if *inside {
                            self.err(format!("{path}.inside"), "`inside` applies to rolling on a circle");
                        }
                        let l = self.line(&format!("{path}.line"), l);
                        let (Some(w), Some(l)) = (w, l) else { return };
                        if self.same_body(path, w.body, l.body) {
                            return;
                        }
                        let e = unilateral.as_ref().map(|c| self.restitution(&format!("{path}.unilateral.restitution"), c.restitution));
                        let (rolling, gap) = RollingLine::drawn(w, l, friction, e, &self.frames);
                        if e.is_some() && gap < -1e-9 {
                            self.err(format!("{path}.wheel"), "the wheel is drawn overlapping the line of a one-sided contact");
                        }
                        (n, ConstraintKind::RollingLine(rolling))
                    }
                    (None, Some(c)) => {
                        let on = self.circle(&format!("{path}.circle"), c);
                        let (Some(w), Some(on)) = (w, on) else { return };
                        if self.same_body(path, w.body, on.body) {
                            return;
                        }
                        let mesh = if *inside { Mesh::Internal } else { Mesh::External };
                        if *inside && !(on.radius > w.radius) {
                            self.err(format!("{path}.circle.radius"), "to roll inside a circle the wheel must be smaller than it");
                            return;
                        }
                        let e = unilateral.as_ref().map(|c| self.restitution(&format!("{path}.unilateral.restitution"), c.restitution));
                        let gap = RollingCircle::drawn_gap(&w, &on, mesh, &self.frames);
                        if e.is_some() && gap < -1e-9 {
                            let rim = if *inside { "outside the rim of the circle it rolls inside" } else { "overlapping the circle it rolls on" };
                            self.err(format!("{path}.wheel"), format!("the wheel is drawn {rim}, for a one-sided contact"));
                        }
                        let Some(c0) = self.no_slip_c0(path, &w, &on, mesh) else { return };
                        let unilateral = e.map(|e| (e, gap > 1e-9));
                        (n, ConstraintKind::RollingCircle(RollingCircle { wheel: w, on, mesh, c0, friction, unilateral }))
                    }
                    _ => {
                        self.err(path, "a rolling joint needs exactly one of `line` and `circle`");
                        return;
                    }
                }
            }
            JointSpec::Cord { name, drum, end, direction } => {
                let (c, e) = (self.circle(&format!("{path}.drum"), drum), self.point(&format!("{path}.end"), end));
                let u = self.direction(&format!("{path}.direction"), *direction);
                let (Some(c), Some(e), Some(u)) = (c, e, u) else { return };
                if self.same_body(path, c.body, e.body) {
                    return;
                }
                let Some(cord) = Cord::drawn(c, e, u, &self.frames) else {
                    self.err(format!("{path}.end"), "the cord's end lies on the drum's axis line; it must leave the drum from one side");
                    return;
                };
                (name.clone().unwrap_or_else(|| format!("cord{i}")), ConstraintKind::Cord(cord))
            }
            JointSpec::Gear { name, a, b, internal } => {
                let (ca, cb) = (self.circle(&format!("{path}.a"), a), self.circle(&format!("{path}.b"), b));
                let (Some(ca), Some(cb)) = (ca, cb) else { return };
                if self.same_body(path, ca.body, cb.body) {
                    return;
                }
                let mesh = if *internal { Mesh::Internal } else { Mesh::External };
                if *internal && !(cb.radius > ca.radius) {
                    self.err(format!("{path}.b.radius"), "an internal gear `a` meshes inside `b`, so `b` must be the larger circle");
                    return;
                }
                let Some(c0) = self.no_slip_c0(path, &ca, &cb, mesh) else { return };
                (name.clone().unwrap_or_else(|| format!("gear{i}")), ConstraintKind::Gear(Gear { a: ca, b: cb, mesh, c0 }))
            }
        };
        let explicit = match j {
            JointSpec::Pin { name, .. }
            | JointSpec::Weld { name, .. }
            | JointSpec::Slider { name, .. }
            | JointSpec::PinInSlot { name, .. }
            | JointSpec::Rolling { name, .. }
            | JointSpec::Cord { name, .. }
            | JointSpec::Gear { name, .. } => name.is_some(),
        };
        let name = if explicit { name } else { self.unique_name(name) };
        self.constraints.push(Constraint { name, kind });
    }

    /// A default name made unique by a numeric suffix (explicit names are never changed).
    fn unique_name(&self, base: String) -> String {
        let taken = |n: &str| self.constraints.iter().any(|c| c.name == n);
        if !taken(&base) {
            return base;
        }
        (2..).map(|k| format!("{base}_{k}")).find(|n| !taken(n)).unwrap_or(base)
    }

    fn no_slip_c0(&mut self, path: &str, a: &CircleRef, b: &CircleRef, mesh: Mesh) -> Option<f64> {
        match no_slip_value(a, b, mesh, &self.frames) {
            Ok(t) => Some(t.value),
            Err(_) => {
                self.err(path, "the two circle centres coincide in the drawn pose");
                None
            }
        }
    }

    fn driver(&mut self, path: &str, i: usize, d: &DriverSpec) {
        let tp = format!("{path}.target");
        let target = match &d.target {
            TargetSpec::Angle { body } => match self.body_id(body) {
                Some(b) if !b.is_ground() => DriverTarget::BodyAngle(b),
                _ => {
                    self.err(format!("{tp}.body"), format!("unknown moving body `{body}`"));
                    return;
                }
            },
            TargetSpec::RelativeAngle { joint } | TargetSpec::SliderDistance { joint } => {
                let Some(c) = self.constraints.iter().find(|c| &c.name == joint).cloned() else {
                    self.err(format!("{tp}.joint"), format!("unknown joint `{joint}`"));
                    return;
                };
                match (&d.target, &c.kind) {
                    (TargetSpec::RelativeAngle { .. }, k) if !k.is_driver() => {
                        let (a, b) = k.bodies();
                        DriverTarget::RelativeAngle(a, b)
                    }
                    (TargetSpec::SliderDistance { .. }, ConstraintKind::Slider(s)) => DriverTarget::SliderDistance { point: s.point, line: s.line },
                    (TargetSpec::SliderDistance { .. }, ConstraintKind::PinInSlot(s)) => DriverTarget::SliderDistance { point: s.point, line: s.line },
                    _ => {
                        self.err(format!("{tp}.joint"), format!("joint `{joint}` is not a slider or pin-in-slot"));
                        return;
                    }
                }
            }
            TargetSpec::Point { point, axis, direction } => {
                let Some(p) = self.point(&format!("{tp}.point"), point) else { return };
                if p.body.is_ground() {
                    self.err(format!("{tp}.point"), "a ground point cannot be driven");
                    return;
                }
                let dir = match (axis, direction) {
                    (Some(Axis::X), None) => Vec2::x(),
                    (Some(Axis::Y), None) => Vec2::y(),
                    (None, Some(d)) => match self.direction(&format!("{tp}.direction"), *d) {
                        Some(v) => v,
                        None => return,
                    },
                    _ => {
                        self.err(&tp, "give exactly one of `axis` and `direction`");
                        return;
                    }
                };
                DriverTarget::PointCoordinate { point: p, dir }
            }
        };
        let k = if target.is_angle() { self.ang } else { self.len };
        let kr = match d.rate_unit.map(|u| u.to_si()) {
            None => k,
            Some((f, angular)) if angular == target.is_angle() => f,
            Some(_) => {
                let want = if target.is_angle() { "an angular rate (rad/s, deg/s, rev/s, rpm)" } else { "a speed (m/s, cm/s, mm/s)" };
                self.err(
                    format!("{path}.rate_unit"),
                    format!("this driver moves {}, so its rate_unit must be {want}", if target.is_angle() { "an angle" } else { "a length" }),
                );
                k
            }
        };
        let drawn = target.measure(&self.frames).value;
        let lp = format!("{path}.law");
        let law = self.law(&lp, &d.law, k, kr, drawn);
        let name = match &d.name {
            Some(n) => n.clone(),
            None => self.unique_name(format!("driver{i}")),
        };
        self.constraints.push(Constraint { name, kind: ConstraintKind::Driver(Driver { target, law }) });
    }

    /// Converts a law to SI and fills defaults from the drawn value.
    /// `k` converts the law's values to SI, `kr` its rates (and accelerations, per second).
    fn law(&mut self, path: &str, law: &MotionLaw, k: f64, kr: f64, drawn: f64) -> MotionLaw {
        let n = |me: &mut Self, field: &str, v: f64, k: f64| me.num(&format!("{path}.{field}"), v, k);
        match law {
            MotionLaw::Constant { value } => MotionLaw::Constant { value: Some(value.map(|v| n(self, "value", v, k)).unwrap_or(drawn)) },
            MotionLaw::Rate { initial, rate } => {
                MotionLaw::Rate { initial: Some(initial.map(|v| n(self, "initial", v, k)).unwrap_or(drawn)), rate: n(self, "rate", *rate, kr) }
            }
            MotionLaw::Acceleration { initial, rate, accel } => MotionLaw::Acceleration {
                initial: Some(initial.map(|v| n(self, "initial", v, k)).unwrap_or(drawn)),
                rate: n(self, "rate", *rate, kr),
                accel: n(self, "accel", *accel, kr),
            },
            MotionLaw::Polynomial { coefficients } => {
                if coefficients.len() > limits::COEFFICIENTS {
                    self.err(format!("{path}.coefficients"), format!("more than {} coefficients", limits::COEFFICIENTS));
                }
                if coefficients.is_empty() {
                    self.err(format!("{path}.coefficients"), "at least one coefficient is needed");
                }
                MotionLaw::Polynomial { coefficients: coefficients.iter().enumerate().map(|(j, c)| n(self, &format!("coefficients[{j}]"), *c, k)).collect() }
            }
            MotionLaw::Harmonic { offset, amplitude, omega, phase } => {
                let amplitude = n(self, "amplitude", *amplitude, k);
                let phase = n(self, "phase", *phase, self.ang);
                MotionLaw::Harmonic {
                    offset: Some(offset.map(|v| n(self, "offset", v, k)).unwrap_or(drawn - amplitude * phase.sin())),
                    amplitude,
                    omega: n(self, "omega", *omega, 1.0),
                    phase,
                }
            }
        }
    }

    fn event(&mut self, path: &str, e: &EventSpec) {
        // Any name: an event is named only as a whole (never as `body.point`).
        if e.name.is_empty() {
            self.err(format!("{path}.name"), "event name is empty");
        } else if e.name.len() > 64 {
            self.err(format!("{path}.name"), "event name is longer than 64 characters");
        }
        if self.events.iter().any(|x| x.name == e.name) {
            self.err(format!("{path}.name"), format!("duplicate event name `{}`", e.name));
        }
        let qp = format!("{path}.quantity");
        let axis = |a: &Axis| if *a == Axis::X { Vec2::x() } else { Vec2::y() };
        let body = |me: &mut Self, b: &str| match me.body_id(b) {
            Some(id) if !id.is_ground() => Some(id),
            _ => {
                me.err(format!("{qp}.body"), format!("unknown moving body `{b}`"));
                None
            }
        };
        let (quantity, k) = match &e.quantity {
            QuantitySpec::Time => (Some(Quantity::Time), 1.0),
            QuantitySpec::Angle { body: b } => (body(self, b).map(Quantity::Angle), self.ang),
            QuantitySpec::Omega { body: b } => (body(self, b).map(Quantity::Omega), self.ang),
            QuantitySpec::Alpha { body: b } => (body(self, b).map(Quantity::Alpha), self.ang),
            QuantitySpec::Acceleration { point, axis: a } => {
                (self.point(&format!("{qp}.point"), point).map(|p| Quantity::Acceleration { point: p, axis: axis(a) }), self.len)
            }
            QuantitySpec::Report { path: rp } => {
                if rp.trim_matches('/').is_empty() {
                    self.err(format!("{qp}.path"), "the report path is empty; name a number of the report, e.g. `bodies/AB/omega`");
                    (None, 1.0)
                } else {
                    (Some(Quantity::Report(rp.clone())), 1.0)
                }
            }
            QuantitySpec::Position { point, axis: a } => {
                (self.point(&format!("{qp}.point"), point).map(|p| Quantity::Position { point: p, axis: axis(a) }), self.len)
            }
            QuantitySpec::Velocity { point, axis: a, relative_to } => {
                let p = self.point(&format!("{qp}.point"), point);
                let r = relative_to.as_ref().map(|r| self.point(&format!("{qp}.relative_to"), r));
                let q = match (p, r) {
                    (Some(p), None) => Some(Quantity::Velocity { point: p, axis: axis(a), relative_to: None }),
                    (Some(p), Some(Some(r))) => Some(Quantity::Velocity { point: p, axis: axis(a), relative_to: Some(r) }),
                    _ => None,
                };
                (q, self.len)
            }
            QuantitySpec::VelocityAt { body: b, at, axis: a, minus } => {
                let id = body(self, b);
                let p = self.point(&format!("{qp}.at"), at);
                let m = minus.as_ref().map(|m| {
                    let mid = self.body_id(&m.body).filter(|x| !x.is_ground());
                    if mid.is_none() {
                        self.err(format!("{qp}.minus.body"), format!("unknown moving body `{}`", m.body));
                    }
                    let mp = self.point(&format!("{qp}.minus.at"), &m.at);
                    mid.zip(mp)
                });
                let q = match (id, p, m) {
                    (Some(id), Some(p), None) => Some(Quantity::VelocityAt { body: id, at: p, axis: axis(a), minus: None }),
                    (Some(id), Some(p), Some(Some(m))) => Some(Quantity::VelocityAt { body: id, at: p, axis: axis(a), minus: Some(m) }),
                    _ => None,
                };
                (q, self.len)
            }
            QuantitySpec::Distance { a, b } => {
                let (pa, pb) = (self.point(&format!("{qp}.a"), a), self.point(&format!("{qp}.b"), b));
                (pa.zip(pb).map(|(a, b)| Quantity::Distance { a, b }), self.len)
            }
        };
        let equals = self.num(&format!("{path}.equals"), e.equals, k);
        let mut actions = Vec::new();
        for (j, a) in e.actions.iter().enumerate() {
            let ap = format!("{path}.actions[{j}]");
            match a {
                ActionSpec::Stop => actions.push(Action::Stop),
                ActionSpec::SetMass { body: b, mass, inertia } => {
                    let Some(id) = self.body_id(b).filter(|x| !x.is_ground()) else {
                        self.err(format!("{ap}.body"), format!("unknown moving body `{b}`"));
                        continue;
                    };
                    let m = self.num(&format!("{ap}.mass"), *mass, 1.0);
                    if m < 0.0 {
                        self.err(format!("{ap}.mass"), "mass must not be negative");
                    }
                    let old = self.bodies[id.0].mass;
                    let i = match (inertia, old) {
                        (Some(i), _) => self.num(&format!("{ap}.inertia"), *i, self.len * self.len),
                        (None, Some(o)) if o.mass > 0.0 => o.inertia * m / o.mass,
                        _ => 0.0,
                    };
                    actions.push(Action::SetMass { body: id, mass: m, inertia: i });
                }
                ActionSpec::Impact { point, normal, restitution, surface, friction } => {
                    let friction = match friction {
                        None => Some(crate::impact::ImpactFriction::None),
                        Some(ImpactFrictionSpec::Rough(_)) => Some(crate::impact::ImpactFriction::Rough),
                        Some(ImpactFrictionSpec::Coulomb(f)) => self
                            .friction(&format!("{ap}.friction"), f)
                            .map(|f| crate::impact::ImpactFriction::Coulomb { mu_static: f.mu_static, mu_kinetic: f.mu_kinetic }),
                    };
                    let p = self.point(&format!("{ap}.point"), point);
                    let surface = self.any_body(&format!("{ap}.surface"), surface);
                    let n = self.direction(&format!("{ap}.normal"), *normal);
                    let e = self.restitution(&format!("{ap}.restitution"), *restitution);
                    let Some(n) = n else { continue };
                    if let (Some(p), Some(surface)) = (p, surface) {
                        if p.body == surface {
                            self.err(format!("{ap}.surface"), "a body cannot strike itself");
                            continue;
                        }
                        actions.push(Action::Impact {
                            point: p,
                            normal: n,
                            restitution: e,
                            surface,
                            friction: friction.unwrap_or(crate::impact::ImpactFriction::None),
                        });
                    }
                }
                ActionSpec::AddJoint { joint: JointRefSpec::Name(name) } => {
                    if let Some(k) = self.joint_named(&format!("{ap}.joint"), name) {
                        actions.push(Action::AddJoint { joint: k });
                    }
                }
                ActionSpec::AddJoint { joint: JointRefSpec::Joint(j) } => {
                    let jp = format!("{ap}.joint");
                    let k = self.constraints.len();
                    let problems = self.problems.len();
                    self.joint(&jp, k, j);
                    if self.constraints.len() > k {
                        let name = self.constraints[k].name.clone();
                        if self.constraints[..k].iter().any(|c| c.name == name) {
                            self.constraints.truncate(k);
                            self.err(
                                format!("{jp}.name"),
                                format!("a joint named `{name}` exists already; to switch it on again write its name: \"joint\": \"{name}\""),
                            );
                        } else if self.problems.len() == problems {
                            actions.push(Action::AddJoint { joint: k });
                        }
                    }
                }
                ActionSpec::RemoveJoint { joint: name } => {
                    if let Some(k) = self.joint_named(&format!("{ap}.joint"), name) {
                        actions.push(Action::RemoveJoint { joint: k });
                    }
                }
                ActionSpec::SetVelocity { body: b, velocity, omega } => {
                    let id = self.moving_body(&format!("{ap}.body"), b);
                    let v = velocity.map(|v| self.coord(&format!("{ap}.velocity"), v));
                    let w = omega.map(|w| self.num(&format!("{ap}.omega"), w, self.ang));
                    if velocity.is_none() && omega.is_none() {
                        self.err(&ap, "`set_velocity` needs `velocity`, `omega` or both");
                        continue;
                    }
                    if let Some(id) = id {
                        actions.push(Action::SetVelocity { body: id, velocity: v, omega: w });
                    }
                }
            }
        }
        let occurrence = e.occurrence.unwrap_or(1);
        if occurrence == 0 {
            self.err(format!("{path}.occurrence"), "occurrence counts from 1 (the first crossing)");
        }
        let after = e.after.map(|a| self.num(&format!("{path}.after"), a, 1.0)).unwrap_or(0.0);
        if after < 0.0 {
            self.err(format!("{path}.after"), "`after` is a time from the start, s (not negative)");
        }
        if let Some(quantity) = quantity {
            self.events.push(Event { name: e.name.clone(), quantity, equals, direction: e.direction, occurrence: occurrence.max(1), after, actions });
        }
    }

    /// The index of the joint (not a driver) named `name`: one of `joints`, or one an
    /// earlier `add_joint` declared.
    fn joint_named(&mut self, path: &str, name: &str) -> Option<usize> {
        let found = self.constraints.iter().position(|c| c.name == name && !c.kind.is_driver());
        if found.is_none() {
            let known: Vec<&str> = self.constraints.iter().filter(|c| !c.kind.is_driver()).map(|c| c.name.as_str()).collect();
            let known = if known.is_empty() { "the scene has none".to_string() } else { format!("joints: {}", known.join(", ")) };
            self.err(path, format!("unknown joint `{name}` ({known}; a joint an event adds is declared in full in an earlier `add_joint`)"));
        }
        found
    }

    fn restitution(&mut self, path: &str, e: f64) -> f64 {
        let e = self.num(path, e, 1.0);
        if !(0.0..=1.0).contains(&e) {
            self.err(path, "the coefficient of restitution must lie in [0, 1]");
        }
        e
    }

    fn friction(&mut self, path: &str, f: &FrictionSpec) -> Option<Friction> {
        let s = self.num(&format!("{path}.static"), f.mu_static, 1.0);
        let k = self.num(&format!("{path}.kinetic"), f.mu_kinetic, 1.0);
        if s < 0.0 || k < 0.0 {
            self.err(path, "friction coefficients must not be negative");
            return None;
        }
        if k > s {
            self.err(format!("{path}.kinetic"), format!("the kinetic coefficient ({k}) exceeds the static one ({s})"));
        }
        Some(Friction { mu_static: s, mu_kinetic: k })
    }

    fn moving_body(&mut self, path: &str, name: &str) -> Option<BodyId> {
        match self.body_id(name) {
            Some(id) if !id.is_ground() => Some(id),
            _ => {
                self.err(path, format!("unknown moving body `{name}`"));
                None
            }
        }
    }

    fn any_body(&mut self, path: &str, name: &Option<String>) -> Option<BodyId> {
        match name {
            None => Some(BodyId::GROUND),
            Some(n) => match self.body_id(n) {
                Some(id) => Some(id),
                None => {
                    self.err(path, format!("unknown body `{n}`"));
                    None
                }
            },
        }
    }

    fn load(&mut self, path: &str, i: usize, l: &LoadSpec) {
        let (name, kind) = match l {
            LoadSpec::Force { name, at, body, offset, vector, body_fixed, scale } => {
                let v = Vec2::new(self.num(&format!("{path}.vector[0]"), vector[0], 1.0), self.num(&format!("{path}.vector[1]"), vector[1], 1.0));
                let scale = scale.as_ref().map(|s| self.law(&format!("{path}.scale"), s, 1.0, 1.0, 1.0));
                let (b, app) = match (at, body, offset) {
                    (Some(at), None, None) => {
                        let Some(p) = self.point(&format!("{path}.at"), at) else { return };
                        (p.body, Application::Material(p.local))
                    }
                    (None, Some(b), Some(o)) => {
                        let Some(id) = self.moving_body(&format!("{path}.body"), b) else { return };
                        (id, Application::Offset(self.coord(&format!("{path}.offset"), *o)))
                    }
                    _ => {
                        self.err(path, "a force needs `at` (a body point), or `body` with `offset`");
                        return;
                    }
                };
                if b.is_ground() {
                    self.err(path, "a force on the ground does nothing");
                    return;
                }
                let vector = if *body_fixed { crate::math::rot(-self.frames[b.0].phi) * v } else { v };
                (name.clone(), LoadKind::Force { body: b, at: app, vector, body_fixed: *body_fixed, scale })
            }
            LoadSpec::Couple { name, body, moment, scale } => {
                let Some(id) = self.moving_body(&format!("{path}.body"), body) else { return };
                let m = self.num(&format!("{path}.moment"), *moment, 1.0);
                let scale = scale.as_ref().map(|s| self.law(&format!("{path}.scale"), s, 1.0, 1.0, 1.0));
                (name.clone(), LoadKind::Couple { body: id, moment: m, scale })
            }
            LoadSpec::Spring { name, a, b, stiffness, free_length } => {
                let (pa, pb) = (self.point(&format!("{path}.a"), a), self.point(&format!("{path}.b"), b));
                let k = self.num(&format!("{path}.stiffness"), *stiffness, 1.0 / self.len);
                if k < 0.0 {
                    self.err(format!("{path}.stiffness"), "stiffness must not be negative");
                }
                let (Some(pa), Some(pb)) = (pa, pb) else { return };
                let drawn = (self.frames[pa.body.0].pos(pa.local) - self.frames[pb.body.0].pos(pb.local)).norm();
                let l0 = match free_length {
                    Some(l) => self.num(&format!("{path}.free_length"), *l, self.len),
                    None => drawn,
                };
                if l0 < 0.0 {
                    self.err(format!("{path}.free_length"), "free length must not be negative");
                }
                (name.clone(), LoadKind::Spring { a: pa, b: pb, k, l0 })
            }
            LoadSpec::Damper { name, a, b, coefficient } => {
                let (pa, pb) = (self.point(&format!("{path}.a"), a), self.point(&format!("{path}.b"), b));
                let c = self.num(&format!("{path}.coefficient"), *coefficient, 1.0 / self.len);
                if c < 0.0 {
                    self.err(format!("{path}.coefficient"), "coefficient must not be negative");
                }
                let (Some(pa), Some(pb)) = (pa, pb) else { return };
                (name.clone(), LoadKind::Damper { a: pa, b: pb, c })
            }
            LoadSpec::TorsionSpring { name, a, b, stiffness, free_angle } => {
                let ia = self.moving_body(&format!("{path}.a"), a);
                let ib = self.any_body(&format!("{path}.b"), b);
                let k = self.num(&format!("{path}.stiffness"), *stiffness, 1.0 / self.ang);
                let (Some(ia), Some(ib)) = (ia, ib) else { return };
                let theta0 = match free_angle {
                    Some(t) => self.num(&format!("{path}.free_angle"), *t, self.ang),
                    None => self.frames[ia.0].phi - self.frames[ib.0].phi,
                };
                (name.clone(), LoadKind::TorsionSpring { a: ia, b: ib, k, theta0 })
            }
            LoadSpec::RotaryDamper { name, a, b, coefficient } => {
                let ia = self.moving_body(&format!("{path}.a"), a);
                let ib = self.any_body(&format!("{path}.b"), b);
                let c = self.num(&format!("{path}.coefficient"), *coefficient, 1.0 / self.ang);
                let (Some(ia), Some(ib)) = (ia, ib) else { return };
                (name.clone(), LoadKind::RotaryDamper { a: ia, b: ib, c })
            }
        };
        let name = name.unwrap_or_else(|| format!("load{i}"));
        if self.loads.iter().any(|x| x.name == name) {
            self.err(path, format!("duplicate load name `{name}`"));
        }
        self.loads.push(Load { name, kind });
    }

    /// The model of the scene; where events declare joints, they are left out of it and
    /// kept in its [`Model::simulated`].
    fn finish(mut self, spec: &SceneSpec) -> Model {
        let g = spec.gravity.map(|g| Vec2::new(g[0], g[1]) * self.len).unwrap_or(Vec2::new(0.0, -9.81));
        let all = self.constraints.clone();
        self.constraints.truncate(all.len() - self.added);
        let added = self.added;
        let mut model = Model {
            title: spec.title.clone(),
            bodies: self.bodies,
            constraints: self.constraints,
            q_drawn: self.q0.clone(),
            q0: self.q0,
            qd0: self.qd0,
            gravity: g,
            duration: spec.simulation.as_ref().and_then(|s| s.until).or(spec.duration).unwrap_or(10.0),
            events: self.events,
            loads: self.loads,
            sim_dt: spec.simulation.as_ref().and_then(|s| s.dt).unwrap_or(1.0 / 240.0),
            sim_budget: spec.simulation.as_ref().and_then(|s| s.max_substeps_per_second),
            redundant_rows: Vec::new(),
            added: 0,
            simulated: None,
        };
        if added > 0 {
            let mut sim = model.clone();
            sim.constraints = all;
            sim.added = added;
            model.simulated = Some(Box::new(sim));
        }
        model
    }
}
