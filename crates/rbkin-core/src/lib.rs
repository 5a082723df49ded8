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
pub mod draw;
pub mod dynamics;
pub mod error;
pub mod event;
pub mod ic;
mod json;
pub mod kinematics;
pub mod linalg;
pub mod load;
pub mod massprops;
pub mod math;
pub mod midpoint;
pub mod model;
pub mod overlay;
pub mod report;
pub mod scene;
pub mod shape;
pub mod simulate;
pub mod spec;
pub mod statics;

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

    /// Simulates a dynamic scene from t = 0 to `t` or to the first occurrence of event
    /// `stop_at` (after its own actions), every event acting on the way. Returns the state and
    /// its report (built with the masses and contact regimes of that moment), or `None` when
    /// `stop_at` does not happen.
    fn simulate_to(&self, t: f64, stop_at: Option<&str>) -> Result<(State, Option<Report>), SolveError> {
        if t < 0.0 {
            return Err(SolveError::Unknown { what: "time (a dynamic scene runs forward from t = 0)".into(), name: t.to_string() });
        }
        let mut m = self.model.clone();
        if let Some(name) = stop_at {
            for e in &mut m.events {
                if e.name == name {
                    e.actions.push(event::Action::Stop);
                }
            }
        }
        let mut sim = simulate::Simulator::new(&m, Default::default())?;
        sim.advance(t)?;
        let mut s = sim.state()?;
        s.dof = self.structure.dof;
        if stop_at.is_some() && !sim.events.iter().any(|e| Some(e.name.as_str()) == stop_at) {
            return Ok((s, None));
        }
        let mut r = report::build(&m, &self.structure, &s);
        r.warnings.clear();
        r.kinetics = Some(report::kinetics(&m, &s, sim.kinetics())?);
        if stop_at.is_none() && sim.stopped && s.t < t {
            let by = sim.events.last().map(|e| e.name.clone()).unwrap_or_default();
            r.warnings.push(format!("the simulation stops at event `{by}` at t = {} s, before the requested t = {t} s; this is the state there", s.t));
        }
        Ok((s, Some(r)))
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
        let s = self.solve(t)?;
        self.report(&s)
    }

    /// The report of a solved state of a driven scene, or of a dynamic scene at t = 0.
    pub fn report(&self, s: &State) -> Result<Report, SolveError> {
        let mut r = report::build(&self.model, &self.structure, s);
        if report::has_masses(&self.model) {
            let mut kin = dynamics::Kinetics::new(&self.model);
            r.kinetics = Some(report::kinetics(&self.model, s, &mut kin)?);
            if self.is_dynamic() {
                r.warnings.clear();
            }
        }
        Ok(r)
    }

    /// The report at the first occurrence of event `name` within the scene's duration
    /// (after the event's own actions for a dynamic scene), or `None`.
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

    fn check_event(&self, name: &str) -> Result<&event::Event, SolveError> {
        self.model.events.iter().find(|e| e.name == name).ok_or_else(|| SolveError::Unknown { what: "event".into(), name: name.into() })
    }

    /// The first time in (0, duration] at which event `name` happens, with the state there.
    /// Driven scenes are scanned kinematically; dynamic ones are simulated with every event
    /// acting, and the state is the one after the named event's own actions.
    pub fn find_event(&self, name: &str) -> Result<Option<State>, SolveError> {
        let ev = self.check_event(name)?;
        if self.is_dynamic() {
            let (s, r) = self.simulate_to(self.model.duration, Some(name))?;
            return Ok(r.map(|_| s));
        }
        let mut k = Kinematics::new(&self.model, SolveOptions::default());
        let s0 = k.solve_at(self.model.q0.clone(), &self.model.qd0, 0.0)?;
        let nb = self.model.bodies.len();
        let mut last = s0.clone();
        let found = event::find(
            |t| {
                let s = k.advance(&last, t)?;
                let g = ev.quantity.measure(&s.frames(nb), t) - ev.equals;
                last = s;
                Ok::<f64, SolveError>(g)
            },
            0.0,
            self.model.duration,
            400,
            1e-12,
        )?;
        match found {
            Some(t) => Ok(Some(self.solve(t)?)),
            None => Ok(None),
        }
    }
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
}

impl Scene {
    /// Simulates the scene from t = 0 to `until` (default: the scene's duration), sampling
    /// every `every` seconds (default: the scene's step), every event acting on the way.
    pub fn simulation(&self, until: Option<f64>, every: Option<f64>) -> Result<Simulation, SolveError> {
        self.simulation_with(until, every, Default::default())
    }

    /// [`Scene::simulation`] with given integrator settings.
    pub fn simulation_with(&self, until: Option<f64>, every: Option<f64>, opts: simulate::SimOptions) -> Result<Simulation, SolveError> {
        let model = &self.model;
        let until = until.unwrap_or(model.duration);
        let every = every.unwrap_or(model.sim_dt);
        let (samples, mut sim) = simulate::run(model, until, every, opts)?;
        let state = sim.state()?;
        let mut last = report::build(model, &self.structure, &state);
        last.dof = self.structure.dof;
        last.warnings.clear();
        match report::kinetics(model, &state, sim.kinetics()) {
            Ok(k) => last.kinetics = Some(k),
            Err(e) => last.warnings.push(format!("kinetics at the final state: {e}")),
        }
        Ok(Simulation {
            bodies: model.moving_bodies().map(|(_, b)| b.name.clone()).collect(),
            energy: sim.energy(),
            max_violation: sim.max_violation,
            t: sim.t,
            events: sim.events,
            samples,
            last,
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
