//! # rbkin-core
//!
//! Exact planar rigid-body mechanics on absolute coordinates: every moving body has
//! q = [x, y, φ] (its frame origin and rotation), every joint and driver is a set of
//! equations Φ(q, t) = 0, and the solvers work from Φ, its Jacobian Φq, Φt and γ:
//!
//! - position: Newton–Raphson on Φ(q, t) = 0 ([`kinematics::Kinematics::assemble`]);
//! - velocity: Φq q̇ = −Φt;
//! - acceleration: Φq q̈ = γ.
//!
//! Data flows one way: scene text → [`spec::SceneSpec`] → validated [`Model`]
//! ([`scene::load`]) → solvers ([`kinematics`]) → [`report::Report`] (and, for the web
//! crate, a draw list). The crate knows nothing of browsers or GPUs.
//!
//! ## Conventions
//! SI units (scenes may be written in cm or mm, and degrees; the loader converts), radians,
//! x right, y up, angles and ω, α counter-clockwise positive. A body's frame origin is its
//! mass centre when it has a mass. Points in scene files are world coordinates of the
//! drawn pose.

#[macro_use]
mod tagged;

pub mod constraint;
pub mod cycle;
#[cfg(feature = "dimensions")]
mod dimension;
pub mod draw;
pub mod dynamics;
pub mod error;
pub mod event;
pub mod exercise;
pub mod ic;
pub mod impact;
mod json;
pub mod kinematics;
pub mod linalg;
pub mod load;
pub mod massprops;
pub mod math;
pub mod midpoint;
pub mod model;
pub mod moodle;
pub mod overlay;
pub mod path;
pub mod report;
pub mod roots;
pub mod scene;
pub mod shape;
pub mod simulate;
pub mod spec;
pub mod statics;
pub mod study;

pub use error::{Problem, SceneError, SolveError};
pub use kinematics::{Kinematics, SolveOptions, Structure};
pub use model::State;
pub use model::{BodyId, Model};
pub use report::Report;
pub use scene::{load, Scene};

impl Scene {
    /// True when the motion comes from forces: the scene has masses and free coordinates
    /// its drivers leave open.
    pub fn is_dynamic(&self) -> bool {
        self.structure.dof > 0 && report::has_masses(&self.model)
    }

    /// The state at t = 0 (the assembled drawn pose); accelerations from the forces for a
    /// dynamic scene.
    pub fn initial_state(&self) -> Result<State, SolveError> {
        if self.is_dynamic() {
            let mut s = simulate::Simulator::new(&self.model, Default::default())?.state()?;
            s.dof = self.structure.dof;
            return Ok(s);
        }
        Kinematics::new(&self.model, SolveOptions::default()).solve_at(self.model.q0.clone(), &self.model.qd0, 0.0)
    }

    /// Solves the scene at time `t`: following the drawn assembly branch from t = 0 for a
    /// driven scene, by simulating from t = 0 for a dynamic one (its events act on the way).
    pub fn solve(&self, t: f64) -> Result<State, SolveError> {
        if self.is_dynamic() && t != 0.0 {
            return self.simulate_to(t, None).map(|r| r.0);
        }
        let mut k = Kinematics::new(&self.model, SolveOptions::default());
        let s0 = self.initial_state()?;
        if t == 0.0 {
            Ok(s0)
        } else {
            k.advance(&s0, t)
        }
    }

    /// What the scene's events do to its joints, one line per event that adds or removes
    /// one (`rbkin check`): the structure of the scene is without the joints events add,
    /// which hold nothing until their event.
    pub fn joint_events(&self) -> Vec<String> {
        let sim = self.model.for_simulation();
        let mut out = Vec::new();
        for e in &sim.events {
            let parts: Vec<String> = e
                .actions
                .iter()
                .filter_map(|a| match a {
                    event::Action::AddJoint { joint } => {
                        let c = &sim.constraints[*joint];
                        let declared = if sim.starts_dormant(*joint) { ", declared here" } else { "" };
                        Some(format!("adds {} `{}`{declared} (placed where the bodies are then, closing plastically)", c.kind.type_name(), c.name))
                    }
                    event::Action::RemoveJoint { joint } => Some(format!("removes `{}`", sim.constraints[*joint].name)),
                    _ => None,
                })
                .collect();
            if !parts.is_empty() {
                out.push(format!("event `{}`: {}", e.name, parts.join("; ")));
            }
        }
        out
    }

    /// Simulates a dynamic scene from t = 0 to `t` or to the first occurrence of event
    /// `stop_at` (a scene event, or an automatic one such as `"C opens"`; after its own
    /// actions), every event acting on the way. Returns the state and its report (built with
    /// the masses and contact regimes of that moment), or `None` when `stop_at` does not
    /// happen.
    fn simulate_to(&self, t: f64, stop_at: Option<&str>) -> Result<(State, Option<Report>), SolveError> {
        if t < 0.0 {
            return Err(SolveError::Unknown { what: "time (a dynamic scene runs forward from t = 0)".into(), name: t.to_string() });
        }
        let m = &self.model;
        let mut sim = simulate::Simulator::new(m, Default::default())?;
        sim.stop_after = stop_at.map(str::to_string);
        sim.advance(t)?;
        let mut s = sim.state()?;
        s.dof = self.structure.dof;
        if stop_at.is_some() && !sim.events.iter().any(|e| Some(e.name.as_str()) == stop_at) {
            return Ok((s, None));
        }
        // The joints that hold now, where events have added or removed some.
        let held = sim.holding_model();
        let m = held.as_ref().unwrap_or(m);
        let mut r = report::build(m, &self.structure, &s);
        r.warnings.clear();
        report::attach_kinetics(&mut r, report::kinetics(m, &s, sim.kinetics()));
        if stop_at.is_none() && sim.stopped && s.t < t {
            let by = sim.events.last().map(|e| e.name.clone()).unwrap_or_default();
            r.warnings.push(format!("the simulation stops at event `{by}` at t = {} s, before the requested t = {t} s; this is the state there", s.t));
        }
        Ok((s, Some(self.noted(r))))
    }

    /// The report at time `t`, with the kinetics section for scenes with masses.
    pub fn analyze(&self, t: f64) -> Result<Report, SolveError> {
        if self.is_dynamic() && t != 0.0 {
            let (s, r) = self.simulate_to(t, None)?;
            return match r {
                Some(r) => Ok(r),
                None => self.report(&s),
            };
        }
        let s = match self.solve(t) {
            Ok(s) => s,
            // A dynamic scene whose kinetics fail at t = 0: its kinematics still solve (with
            // the smallest accelerations the joints allow), and the report says why the
            // forces are missing.
            Err(e) if self.is_dynamic() => {
                Kinematics::new(&self.model, SolveOptions::default()).solve_at(self.model.q0.clone(), &self.model.qd0, 0.0).map_err(|_| e)?
            }
            Err(e) => return Err(e),
        };
        self.report(&s)
    }

    /// The report of a solved state of a driven scene, or of a dynamic scene at t = 0. The
    /// kinematic part is always there; a kinetics stage that fails is a warning of the
    /// report, not an error.
    pub fn report(&self, s: &State) -> Result<Report, SolveError> {
        let mut r = report::build(&self.model, &self.structure, s);
        if report::has_masses(&self.model) {
            let mut kin = dynamics::Kinetics::new(&self.model);
            let k = report::kinetics(&self.model, s, &mut kin);
            if self.is_dynamic() && k.is_ok() {
                r.warnings.clear();
            }
            report::attach_kinetics(&mut r, k);
        }
        Ok(self.noted(r))
    }

    /// `r` with the loader's warnings (the assembly's changes to the drawn pose) first.
    fn noted(&self, mut r: Report) -> Report {
        if !self.warnings.is_empty() {
            r.warnings.splice(0..0, self.warnings.iter().cloned());
        }
        r
    }

    /// The report at event `name` within the scene's duration (its `occurrence`-th crossing
    /// after its `after`; after the event's own actions for a dynamic scene), or `None`.
    /// A dynamic scene's automatic events (`"C slides"`, `"C rolls"`, `"C opens"`,
    /// `"C closes"`, `"C bounces"` for a contact C) can be named too.
    pub fn analyze_event(&self, name: &str) -> Result<Option<Report>, SolveError> {
        if self.is_dynamic() {
            self.check_event(name)?;
            return Ok(self.simulate_to(self.model.duration, Some(name))?.1);
        }
        match self.find_event(name)? {
            Some(s) => self.report(&s).map(Some),
            None => Ok(None),
        }
    }

    /// The names of the automatic events a simulation of this scene can have: per contact
    /// with friction, `slides` and `rolls`; per one-sided contact, `opens`, `closes` and
    /// `bounces`.
    pub fn automatic_events(&self) -> Vec<String> {
        let mut out = Vec::new();
        for c in &self.model.constraints {
            let (friction, unilateral) = c.kind.contact_law().map(|l| (l.friction.is_some(), l.restitution.is_some())).unwrap_or((false, false));
            if friction {
                out.extend(["slides", "rolls"].map(|w| format!("{} {w}", c.name)));
            }
            if unilateral {
                out.extend(["opens", "closes", "bounces"].map(|w| format!("{} {w}", c.name)));
            }
        }
        out
    }

    fn check_event(&self, name: &str) -> Result<Option<&event::Event>, SolveError> {
        if let Some(e) = self.model.events.iter().find(|e| e.name == name) {
            return Ok(Some(e));
        }
        if self.is_dynamic() && self.automatic_events().iter().any(|a| a == name) {
            return Ok(None);
        }
        let mut known: Vec<String> = self.model.events.iter().map(|e| format!("`{}`", e.name)).collect();
        if self.is_dynamic() {
            known.extend(self.automatic_events().iter().map(|a| format!("`{a}`")));
        }
        let known = if known.is_empty() { "the scene has none".to_string() } else { format!("known: {}", known.join(", ")) };
        Err(SolveError::UnknownEvent { name: name.into(), known })
    }

    /// The step of an event scan of a driven scene from state `s`: at most 1/400 of the
    /// window, and short enough that no body turns by more than 0.05 rad and no body's frame
    /// moves by more than 1 % of the mechanism's size in one step, so that a crossing the
    /// motion makes is not stepped over for want of samples.
    fn scan_step(&self, s: &State, span: f64, size: f64) -> f64 {
        let mut h = span / 400.0;
        for (v, a) in s.qd.chunks(3).zip(s.qdd.chunks(3)) {
            let (w, al) = (v[2].abs(), a[2].abs());
            if w > 0.0 {
                h = h.min(0.05 / w);
            }
            if al > 0.0 {
                h = h.min((0.1 / al).sqrt());
            }
            let speed = v[0].hypot(v[1]);
            if speed > 0.0 && size > 0.0 {
                h = h.min(0.01 * size / speed);
            }
        }
        h
    }

    /// Scans a driven scene over (t0, t1] for the crossings of event `ev`, stopping when
    /// `stop(t, direction)` says so.
    fn scan_event(&self, ev: &event::Event, t0: f64, t1: f64, stop: impl FnMut(f64, spec::Crossing) -> bool) -> Result<event::Scan, SolveError> {
        let mut k = Kinematics::new(&self.model, SolveOptions::default());
        let s0 = self.initial_state()?;
        let s0 = if t0 == 0.0 { s0 } else { k.advance(&s0, t0)? };
        let nb = self.model.bodies.len();
        let (lo, hi) = self.model.extent(&s0.frames(nb));
        let size = (hi - lo).norm();
        let size = if size.is_finite() { size } else { 0.0 };
        let span = t1 - t0;
        let next = std::cell::Cell::new(self.scan_step(&s0, span, size));
        let mut last = s0;
        event::scan(
            |t| {
                let s = k.advance(&last, t)?;
                next.set(self.scan_step(&s, span, size));
                let g = ev.quantity.measure_with(&s.frames(nb), t, || -> Result<serde_json::Value, SolveError> {
                    path::report_json(&self.report(&s)?).map_err(|e| SolveError::NotFinite { t, what: e.to_string() })
                })? - ev.equals;
                last = s;
                Ok::<f64, SolveError>(g)
            },
            |_| next.get(),
            t0,
            t1,
            ev.direction,
            1e-12,
            stop,
        )
    }

    /// The time of event `name` within the scene's duration (its `occurrence`-th crossing in
    /// its direction after its `after`), with the state there. Driven scenes are scanned
    /// kinematically; dynamic ones are simulated with every event acting, and the state is
    /// the one after the named event's own actions.
    pub fn find_event(&self, name: &str) -> Result<Option<State>, SolveError> {
        let ev = self.check_event(name)?;
        if self.is_dynamic() {
            let (s, r) = self.simulate_to(self.model.duration, Some(name))?;
            return Ok(r.map(|_| s));
        }
        let Some(ev) = ev else { return Ok(None) };
        let t0 = ev.after.min(self.model.duration);
        let mut seen = 0;
        let scan = self.scan_event(ev, t0, self.model.duration, |_, _| {
            seen += 1;
            seen >= ev.occurrence
        })?;
        match scan.crossings.get(ev.occurrence as usize - 1) {
            Some(c) => Ok(Some(self.solve(c.0)?)),
            None => Ok(None),
        }
    }

    /// Why event `name` did not happen: its window, and for a driven scene the range its
    /// quantity took there and the crossings it made, in words.
    pub fn event_miss(&self, name: &str) -> Result<String, SolveError> {
        let ev = self.check_event(name)?;
        let d = self.model.duration;
        let Some(ev) = ev.filter(|_| !self.is_dynamic()) else {
            return Ok(format!("event `{name}` does not happen in the simulation up to the scene's duration ({d} s)"));
        };
        let t0 = ev.after.min(d);
        let all = event::Event { direction: spec::Crossing::Any, ..ev.clone() };
        let scan = self.scan_event(&all, t0, d, |_, _| false)?;
        let counted = scan.crossings.iter().filter(|c| ev.direction == spec::Crossing::Any || c.1 == ev.direction).count();
        let dir = match ev.direction {
            spec::Crossing::Any => "",
            spec::Crossing::Rising => " rising",
            spec::Crossing::Falling => " falling",
        };
        let nth = if ev.occurrence > 1 { format!(" (occurrence {} wanted)", ev.occurrence) } else { String::new() };
        Ok(format!(
            "event `{name}` does not happen in ({t0}, {d}] s{nth}: its quantity minus its value ranged over [{:.6e}, {:.6e}] there, with {counted}{dir} crossing(s) of {} in all",
            scan.min,
            scan.max,
            scan.crossings.len()
        ))
    }

    /// Every crossing of every event in the scene's duration, in time order: for a driven
    /// scene each scene event's crossings (in either direction, marked as counted or not by
    /// its direction, `after` and `occurrence`); for a dynamic scene the events that happened
    /// in a simulation to the duration, automatic ones included.
    pub fn event_list(&self) -> Result<Vec<EventCrossing>, SolveError> {
        let d = self.model.duration;
        let mut out = Vec::new();
        if self.is_dynamic() {
            let mut sim = simulate::Simulator::new(&self.model, Default::default())?;
            sim.advance(d)?;
            for r in &sim.events {
                let scene = self.model.events.iter().any(|e| e.name == r.name);
                out.push(EventCrossing { name: r.name.clone(), t: r.t, direction: r.direction, automatic: !scene, counts: true });
            }
            return Ok(out);
        }
        for ev in &self.model.events {
            let all = event::Event { direction: spec::Crossing::Any, ..ev.clone() };
            let scan = self.scan_event(&all, 0.0, d, |_, _| false)?;
            let mut n = 0;
            for (t, dir) in scan.crossings {
                let counts = t > ev.after && (ev.direction == spec::Crossing::Any || dir == ev.direction) && {
                    n += 1;
                    n >= ev.occurrence
                };
                out.push(EventCrossing {
                    name: ev.name.clone(),
                    t,
                    direction: Some(if dir == spec::Crossing::Rising { "rising" } else { "falling" }),
                    automatic: false,
                    counts,
                });
            }
        }
        out.sort_by(|a, b| a.t.total_cmp(&b.t));
        Ok(out)
    }
}

/// One crossing of an event (`rbkin analyze --events`).
#[derive(Clone, Debug, serde::Serialize, schemars::JsonSchema)]
pub struct EventCrossing {
    /// Event name.
    pub name: String,
    /// Time, s.
    pub t: f64,
    /// `rising` (from below the value to it or above) or `falling`; `null` where none was
    /// located.
    pub direction: Option<&'static str>,
    /// An automatic event of a simulation (a contact sliding, rolling, opening, closing).
    pub automatic: bool,
    /// The crossing is the event or a later one it acts at (its direction, `after` and
    /// `occurrence` allow it): a crossing of the wrong direction is listed, not counted.
    pub counts: bool,
}

/// A finished run: what `rbkin simulate` prints (as text, JSON or CSV) and what the
/// browser's `simulate()` returns. Serialized, it is the JSON of `rbkin simulate --json`.
#[derive(Clone, Debug, serde::Serialize, schemars::JsonSchema)]
pub struct Simulation {
    /// Moving bodies in q order (three coordinates each).
    pub bodies: Vec<String>,
    /// Events that happened.
    pub events: Vec<simulate::EventRecord>,
    /// t, q, q̇, the energy ledger and the largest violation so far, every `every` seconds.
    pub samples: Vec<simulate::Sample>,
    /// The report of the last state.
    #[serde(rename = "final")]
    pub last: Report,
    /// The energy ledger at the end.
    pub energy: simulate::Energy,
    /// Largest constraint violation of the run.
    pub max_violation: f64,
    /// Time reached, s.
    #[serde(skip)]
    #[schemars(skip)]
    pub t: f64,
    /// The caller stopped the run before its end ([`Scene::simulation_with_progress`]).
    #[serde(skip)]
    #[schemars(skip)]
    pub interrupted: bool,
}

impl Scene {
    /// Simulates the scene from t = 0 to `until` (default: the scene's duration), sampling
    /// every `every` seconds (default: the scene's step), every event acting on the way.
    pub fn simulation(&self, until: Option<f64>, every: Option<f64>) -> Result<Simulation, SolveError> {
        self.simulation_with(until, every, Default::default())
    }

    /// [`Scene::simulation`] with given integrator settings.
    pub fn simulation_with(&self, until: Option<f64>, every: Option<f64>, opts: simulate::SimOptions) -> Result<Simulation, SolveError> {
        self.simulation_with_progress(until, every, opts, &mut |_| true)
    }

    /// [`Scene::simulation_with`], calling `progress(t)` after every sample: when it returns
    /// `false` the run ends there and the result holds what was computed so far
    /// ([`Simulation::interrupted`]).
    pub fn simulation_with_progress(
        &self,
        until: Option<f64>,
        every: Option<f64>,
        opts: simulate::SimOptions,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<Simulation, SolveError> {
        let model = &self.model;
        let until = until.unwrap_or(model.duration);
        let every = every.unwrap_or(model.sim_dt);
        let (samples, mut sim, interrupted) = simulate::run_with(model, until, every, opts, progress)?;
        let state = sim.state()?;
        let held = sim.holding_model();
        let now = held.as_ref().unwrap_or(model);
        let mut last = report::build(now, &self.structure, &state);
        last.dof = self.structure.dof;
        last.warnings = self.warnings.clone();
        report::attach_kinetics(&mut last, report::kinetics(now, &state, sim.kinetics()));
        Ok(Simulation {
            bodies: model.moving_bodies().map(|(_, b)| b.name.clone()).collect(),
            energy: sim.energy(),
            max_violation: sim.max_violation,
            t: sim.t,
            events: sim.events,
            samples,
            last,
            interrupted,
        })
    }
}

/// The JSON Schema of scene files, generated from [`spec::SceneSpec`].
pub fn scene_schema() -> serde_json::Value {
    let schema = schemars::schema_for!(spec::SceneSpec);
    serde_json::to_value(&schema).unwrap_or(serde_json::Value::Null)
}

/// The JSON Schema of the report (`rbkin analyze --json`, the widget's `report()`, the
/// browser's `analyze()`), generated from [`report::Report`] as it is serialized.
pub fn report_schema() -> serde_json::Value {
    output_schema(schemars::generate::SchemaSettings::default().for_serialize().into_generator().into_root_schema_for::<Report>())
}

/// The JSON Schema of a run (`rbkin simulate --json`, the browser's `simulate()`),
/// generated from [`Simulation`] as it is serialized.
pub fn simulation_schema() -> serde_json::Value {
    output_schema(schemars::generate::SchemaSettings::default().for_serialize().into_generator().into_root_schema_for::<Simulation>())
}

fn output_schema(schema: schemars::Schema) -> serde_json::Value {
    serde_json::to_value(&schema).unwrap_or(serde_json::Value::Null)
}
