//! The live mechanism of one widget, without the browser: the scene, the solved state, the
//! drivers as a drag left them, and the running simulation of a dynamic scene. The widget
//! (`web.rs`) owns one, calls it from its frame loop and input handlers, and does the page's
//! side of each outcome (redraw, events, messages); everything here builds and is tested
//! natively.
//!
//! - A driven scene moves along its drivers' laws by continuation from the current state; a
//!   drag solves the pose nearest the pointer (`Kinematics::drag`) and rebases the drivers to
//!   it, so time goes on from the dragged pose. An unreachable target leaves the nearest valid
//!   pose; a failed solve leaves the state as it was.
//! - A dynamic scene is simulated from t = 0 (again from the start for an earlier time). A
//!   drag while paused poses the mechanism at rest and makes that pose the simulation's
//!   start; a drag while running pulls the point with the core's pull spring
//!   ([`Model::with_pull`]) and the simulation goes on from the current state.

use rbkin_core::math::Vec2;
use rbkin_core::model::{BodyId, Model, NamedPoint, PointRef};
use rbkin_core::report::Report;
use rbkin_core::simulate::{SimOptions, Simulator};
use rbkin_core::{Kinematics, Scene, SolveOptions, State};

type SimOf<'m> = Simulator<'m>;

/// Work the view's framing may spend on a dynamic scene's motion, in chunks of
/// [`rbkin_core::simulate::CHUNK_SUBSTEPS`] substeps (about 3000 substeps: a few ms).
const MOTION_BOX_CHUNKS: u32 = 200;

self_cell::self_cell!(
    /// A running simulation together with the model it borrows (the scene's model, or a copy
    /// with a new initial pose or with the pulling spring of a drag).
    struct LiveSim {
        owner: Model,
        #[covariant]
        dependent: SimOf,
    }
);

impl LiveSim {
    fn start(model: Model) -> Result<LiveSim, String> {
        LiveSim::try_new(model, |m| Simulator::new(m, SimOptions::default())).map_err(|e| e.to_string())
    }

    fn state(&mut self, dof: usize) -> Result<State, String> {
        let mut s = self.with_dependent_mut(|_, sim| sim.state()).map_err(|e| e.to_string())?;
        s.dof = dof;
        Ok(s)
    }
}

/// Why a widget has nothing to show.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadError {
    /// The scene text is not a valid scene (every problem with its JSON path).
    Load(String),
    /// The scene is valid but its drawn pose does not assemble.
    Assemble(String),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Load(e) => write!(f, "the scene does not load:\n{e}"),
            LoadError::Assemble(e) => write!(f, "the scene does not assemble: {e}"),
        }
    }
}

/// A new instant reached by moving in time.
#[derive(Clone, Debug, PartialEq)]
pub struct Moved {
    /// The state there.
    pub state: State,
    /// The simulation stopped there (a stop event, or its end).
    pub stopped: bool,
    /// The time asked for was reached; `false` where a simulation paused on the way
    /// because its caller's `keep_going` said so ([`Live::advance_within`]).
    pub reached: bool,
}

/// What a drag did.
#[derive(Clone, Debug, PartialEq)]
pub struct Dragged {
    /// The new state to show (and announce); `None` where the drag only changed the running
    /// simulation's forces, whose next step shows their effect.
    pub solved: Option<State>,
    /// Distance left between the point and the target, m (0 when reached).
    pub distance: f64,
}

/// The live mechanism.
#[derive(Default)]
pub struct Live {
    /// The loaded scene (kept when its pose does not assemble, for its title and duration).
    pub scene: Option<Scene>,
    /// The state shown.
    pub state: Option<State>,
    /// The pose and time the drivers were last rebased to (after a drag).
    rebase: Option<(Vec<f64>, f64)>,
    /// The simulation of a dynamic scene (None for driven scenes).
    sim: Option<LiveSim>,
    /// Scene time at which `sim` started (a drag restarts it from the current state).
    sim_t0: f64,
    /// The model a dynamic scene starts from (the scene's, or one posed by a drag).
    sim_model: Option<Model>,
}

impl Live {
    /// Loads scene text: the live mechanism (empty where the text is not a scene) and its
    /// first state or why there is none.
    pub fn load(text: &str) -> (Live, Result<State, LoadError>) {
        let scene = match rbkin_core::load(text) {
            Ok(s) => s,
            Err(e) => return (Live::default(), Err(LoadError::Load(e.to_string()))),
        };
        let mut live = Live::default();
        let first = if scene.is_dynamic() {
            LiveSim::start(scene.model.clone()).and_then(|mut sim| {
                let s = sim.state(scene.structure.dof)?;
                live.sim = Some(sim);
                live.sim_model = Some(scene.model.clone());
                Ok(s)
            })
        } else {
            scene.initial_state().map_err(|e| e.to_string())
        };
        live.scene = Some(scene);
        match first {
            Ok(s) => {
                live.state = Some(s.clone());
                (live, Ok(s))
            }
            Err(e) => (live, Err(LoadError::Assemble(e))),
        }
    }

    /// True for a scene whose motion comes from forces (simulated).
    pub fn dynamic(&self) -> bool {
        self.scene.as_ref().is_some_and(|s| s.is_dynamic())
    }

    fn dof(&self) -> usize {
        self.scene.as_ref().map_or(0, |s| s.structure.dof)
    }

    fn kin<'a>(&self, scene: &'a Scene) -> Result<Kinematics<'a>, String> {
        let mut k = Kinematics::new(&scene.model, SolveOptions::default());
        if let Some((q, t)) = &self.rebase {
            k.rebase_drivers(q, *t).map_err(|e| e.to_string())?;
        }
        Ok(k)
    }

    /// Moves to scene time `t`: along the drivers from the current state (driven scenes), or
    /// by simulating (dynamic ones). `Ok(None)` where there is no state to move from; an
    /// error leaves the state as it was.
    pub fn advance_to(&mut self, t: f64) -> Result<Option<Moved>, String> {
        self.advance_within(t, &mut || true)
    }

    /// [`Live::advance_to`], where a simulation asks `keep_going()` every few substeps and
    /// pauses on the way when it says no (`Moved::reached` is then false, and the state is
    /// the one reached; calling again goes on from it). A driven scene always arrives.
    pub fn advance_within(&mut self, t: f64, keep_going: &mut dyn FnMut() -> bool) -> Result<Option<Moved>, String> {
        let Some(s) = self.state.clone() else { return Ok(None) };
        if self.dynamic() {
            return self.sim_within(t, keep_going);
        }
        let Some(scene) = self.scene.as_ref() else { return Ok(None) };
        let ns = self.kin(scene)?.advance(&s, t).map_err(|e| e.to_string())?;
        self.state = Some(ns.clone());
        Ok(Some(Moved { state: ns, stopped: false, reached: true }))
    }

    /// Simulates to scene time `t`: forward from the running simulation, or again from the
    /// start pose for an earlier time (scrubbing back).
    fn sim_to(&mut self, t: f64) -> Result<Option<Moved>, String> {
        self.sim_within(t, &mut || true)
    }

    fn sim_within(&mut self, t: f64, keep_going: &mut dyn FnMut() -> bool) -> Result<Option<Moved>, String> {
        let dof = self.dof();
        let t = t.max(0.0);
        let restart = self.sim.as_ref().is_none_or(|s| t + 1e-12 < self.sim_t0 + s.borrow_dependent().t);
        if restart {
            let Some(m) = self.sim_model.clone() else { return Ok(None) };
            self.sim = Some(LiveSim::start(m)?);
            self.sim_t0 = 0.0;
        }
        let t0 = self.sim_t0;
        let Some(sim) = self.sim.as_mut() else { return Ok(None) };
        let (stopped, reached) = sim
            .with_dependent_mut(|_, s| {
                if s.stopped {
                    return Ok((true, true));
                }
                s.advance_while(t - t0, keep_going).map(|reached| (s.stopped, reached))
            })
            .map_err(|e| e.to_string())?;
        let mut st = sim.state(dof)?;
        st.t += t0;
        self.state = Some(st.clone());
        Ok(Some(Moved { state: st, stopped, reached }))
    }

    /// Drags body point `p` toward the world point `target`; `playing` says whether a dynamic
    /// scene is running (it is then pulled, not posed).
    pub fn drag(&mut self, p: PointRef, target: [f64; 2], playing: bool) -> Result<Dragged, String> {
        if self.dynamic() {
            self.drag_dynamic(p, target, playing)
        } else {
            self.drag_driven(p, target)
        }
    }

    fn drag_driven(&mut self, p: PointRef, target: [f64; 2]) -> Result<Dragged, String> {
        let scene = self.scene.as_ref().ok_or("no scene")?;
        let s = self.state.clone().ok_or("no solved state")?;
        let mut k = self.kin(scene)?;
        let d = k.drag(&s.q, s.t, p, Vec2::new(target[0], target[1])).map_err(|e| e.to_string())?;
        k.rebase_drivers(&d.q, s.t).map_err(|e| e.to_string())?;
        let ns = k.solve_at(d.q.clone(), &s.qd, s.t).map_err(|e| e.to_string())?;
        self.rebase = Some((d.q, s.t));
        self.state = Some(ns.clone());
        Ok(Dragged { solved: Some(ns), distance: d.distance })
    }

    fn drag_dynamic(&mut self, p: PointRef, target: [f64; 2], playing: bool) -> Result<Dragged, String> {
        let scene = self.scene.as_ref().ok_or("no scene")?;
        let s = self.state.clone().ok_or("no solved state")?;
        let dof = scene.structure.dof;
        let target = Vec2::new(target[0], target[1]);
        let mut m = self.sim_model.clone().unwrap_or_else(|| scene.model.clone());
        if !playing {
            let mut k = Kinematics::new(&scene.model, SolveOptions::default());
            let d = k.drag(&s.q, s.t, p, target).map_err(|e| e.to_string())?;
            m.q0 = d.q;
            m.qd0 = vec![0.0; m.qd0.len()];
            let mut sim = LiveSim::start(m.clone())?;
            let st = sim.state(dof)?;
            self.sim = Some(sim);
            self.sim_model = Some(m);
            self.sim_t0 = 0.0;
            self.state = Some(st.clone());
            let distance = (st.frame(p.body).pos(p.local) - target).norm();
            return Ok(Dragged { solved: Some(st), distance });
        }
        // Running: go on from the current state with the pulling spring added.
        self.continue_with(m.with_pull(p, target), &s)?;
        Ok(Dragged { solved: None, distance: (s.frame(p.body).pos(p.local) - target).norm() })
    }

    /// Goes on simulating from state `s` with model `m` (its events dropped: they belong to
    /// the run from t = 0), scene time continuing from `s.t`.
    fn continue_with(&mut self, mut m: Model, s: &State) -> Result<(), String> {
        let dof = self.dof();
        m.q0 = s.q.clone();
        m.qd0 = s.qd.clone();
        m.events.clear();
        let mut sim = LiveSim::start(m)?;
        let mut st = sim.state(dof)?;
        st.t = s.t;
        self.sim_t0 = s.t;
        self.sim = Some(sim);
        self.state = Some(st);
        Ok(())
    }

    /// Ends a pull of a running dynamic scene: the simulation goes on from the current state
    /// without the spring. Returns whether there was one to end.
    pub fn release(&mut self, playing: bool) -> Result<bool, String> {
        if !self.dynamic() || !playing {
            return Ok(false);
        }
        let (Some(s), Some(m)) = (self.state.clone(), self.sim_model.clone()) else { return Ok(false) };
        self.continue_with(m, &s)?;
        Ok(true)
    }

    /// Back to the drawn pose at t = 0, drags forgotten: the first state again.
    pub fn reset(&mut self) -> Result<Option<Moved>, String> {
        self.rebase = None;
        let Some(sc) = self.scene.as_ref() else { return Ok(None) };
        self.sim_model = Some(sc.model.clone());
        self.sim = None;
        self.sim_t0 = 0.0;
        if self.dynamic() {
            return self.sim_to(0.0);
        }
        let s = sc.initial_state().map_err(|e| e.to_string())?;
        self.state = Some(s.clone());
        Ok(Some(Moved { state: s, stopped: false, reached: true }))
    }

    /// The joints that hold now in a running simulation whose events have added or removed
    /// some (what the picture shows), or `None` where they are the scene's own.
    pub fn holding_model(&mut self) -> Option<Model> {
        self.sim.as_mut()?.with_dependent_mut(|_, k| k.holding_model())
    }

    /// The report of the state shown (`None` without one). A running simulation reports with
    /// its own model (a pull's spring, changed masses) and contact regimes.
    pub fn report(&mut self) -> Result<Option<Report>, String> {
        let (Some(sc), Some(s)) = (self.scene.as_ref(), self.state.as_ref()) else { return Ok(None) };
        Ok(Some(match self.sim.as_mut() {
            Some(sim) => sim.with_dependent_mut(|m, k| {
                // The joints that hold now, where events have added or removed some.
                let held = k.holding_model();
                let m = held.as_ref().unwrap_or(m);
                let mut r = rbkin_core::report::build(m, &sc.structure, s);
                r.warnings = sc.warnings.clone();
                if let Ok(kin) = rbkin_core::report::kinetics(m, s, k.kinetics()) {
                    r.kinetics = Some(kin);
                }
                r
            }),
            None => sc.report(s).map_err(|e| e.to_string())?,
        }))
    }

    /// The named point of a moving body nearest to screen point `c` within `radius`, with
    /// its full name; `to_screen` maps world points to the screen.
    pub fn pick(&self, to_screen: impl Fn(Vec2) -> [f64; 2], c: [f64; 2], radius: f64) -> Option<(PointRef, String)> {
        let (scene, s) = (self.scene.as_ref()?, self.state.as_ref()?);
        let mut best: Option<(f64, BodyId, &NamedPoint)> = None;
        for (id, b) in scene.model.moving_bodies() {
            let f = s.frame(id);
            for p in &b.points {
                let sc = to_screen(f.pos(p.local));
                let d = (sc[0] - c[0]).hypot(sc[1] - c[1]);
                if d <= radius && best.is_none_or(|(bd, _, _)| d < bd) {
                    best = Some((d, id, p));
                }
            }
        }
        best.map(|(_, id, p)| (PointRef { body: id, local: p.local }, format!("{}.{}", scene.model.body(id).name, p.name)))
    }

    /// The moving body whose outline (segments between its points, and its frame origin)
    /// passes nearest to screen point `c` within `radius`.
    pub fn pick_body(&self, to_screen: impl Fn(Vec2) -> [f64; 2], c: [f64; 2], radius: f64) -> Option<BodyId> {
        let (scene, s) = (self.scene.as_ref()?, self.state.as_ref()?);
        let mut best: Option<(f64, BodyId)> = None;
        for (id, b) in scene.model.moving_bodies() {
            let f = s.frame(id);
            let mut pts: Vec<[f64; 2]> = b.points.iter().map(|p| to_screen(f.pos(p.local))).collect();
            pts.push(to_screen(f.r));
            let mut d = f64::INFINITY;
            for (i, p) in pts.iter().enumerate() {
                d = d.min((p[0] - c[0]).hypot(p[1] - c[1]));
                for q in &pts[i + 1..] {
                    d = d.min(segment_distance(c, *p, *q));
                }
            }
            if d <= radius && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, id));
            }
        }
        best.map(|b| b.1)
    }

    /// The point `P` or `BODY.P` of a moving body, with its full name.
    pub fn find_point(&self, name: &str) -> Option<(PointRef, String)> {
        self.scene.as_ref()?.model.moving_point(name)
    }

    /// The world box of the mechanism over its motion from `s0`: sampled along the driven
    /// motion (or the simulation) over the scene's duration, so the view does not jump while
    /// it plays.
    pub fn motion_box(&self, s0: &State) -> Option<([f64; 2], [f64; 2])> {
        let scene = self.scene.as_ref()?;
        let m = &scene.model;
        let nb = m.bodies.len();
        let (mut lo, mut hi) = m.extent(&s0.frames(nb));
        let (lo0, hi0) = (lo, hi);
        let mut grow = |s: &State| {
            let (a, b) = m.extent(&s.frames(nb));
            lo = lo.inf(&a);
            hi = hi.sup(&b);
        };
        let samples = 48;
        let until = m.duration.clamp(0.0, 60.0);
        if scene.is_dynamic() {
            // A coarse run, within a fixed amount of work: a scene that needs more is framed
            // by the part of its motion it reached.
            if let Ok(mut sim) = Simulator::new(m, SimOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() }) {
                let mut chunks = MOTION_BOX_CHUNKS;
                let mut keep_going = || {
                    chunks = chunks.saturating_sub(1);
                    chunks > 0
                };
                for i in 1..=samples {
                    match sim.advance_while(until * i as f64 / samples as f64, &mut keep_going) {
                        Ok(reached) => {
                            if let Ok(r) = sim.sample() {
                                grow(&State { t: r.t, q: r.q, qd: r.qd, qdd: vec![0.0; s0.q.len()], dof: 0 });
                            }
                            if !reached || sim.stopped {
                                break;
                            }
                        }
                        Err(_) => break,
                    }
                }
            }
        } else if s0.dof == 0 {
            let mut k = Kinematics::new(m, SolveOptions::default());
            let mut last = s0.clone();
            for i in 1..=samples {
                match k.advance(&last, until * i as f64 / samples as f64) {
                    Ok(s) => {
                        grow(&s);
                        last = s;
                    }
                    Err(_) => break,
                }
            }
        }
        // A body that travels far (a fall, a long roll, a slider driven off) would shrink the
        // mechanism to a dot: keep the view within 1.5 (simulated scenes) or 4 (driven ones,
        // whose motion is mostly a bounded cycle) times the drawn pose's size around it.
        let c0 = (lo0 + hi0) * 0.5;
        let half = (hi0 - lo0).norm().max(1e-6) * if scene.is_dynamic() { 0.75 } else { 2.0 };
        let cap = Vec2::new(half, half);
        let (lo, hi) = (lo.sup(&(c0 - cap)), hi.inf(&(c0 + cap)));
        Some(([lo.x, lo.y], [hi.x, hi.y]))
    }
}

/// Distance from `c` to the segment `p`–`q`.
fn segment_distance(c: [f64; 2], p: [f64; 2], q: [f64; 2]) -> f64 {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((c[0] - p[0]) * dx + (c[1] - p[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (c[0] - p[0] - t * dx).hypot(c[1] - p[1] - t * dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crank–rocker (ground 0.4 m, crank 0.12 m, coupler 0.38 m, rocker 0.3 m) turned at
    /// 2 rad/s: the crank's angle follows θ₀ + 2 t, and the link lengths are kept.
    const FOUR_BAR: &str = r#"{ "format": "rbkin-scene", "version": 1, "title": "crank-rocker",
      "ground": { "points": { "A": [0, 0], "D": [0.4, 0] } },
      "bodies": [
        { "name": "AB", "points": { "A": [0, 0], "B": [0.06, 0.10392304845413264] } },
        { "name": "BC", "points": { "B": [0.06, 0.10392304845413264], "C": [0.38571037387069934, 0.2996594843903407] } },
        { "name": "CD", "points": { "C": [0.38571037387069934, 0.2996594843903407], "D": [0.4, 0] } } ],
      "joints": [ { "type": "pin", "name": "A", "a": "ground.A", "b": "AB.A" }, { "type": "pin", "name": "B", "a": "AB.B", "b": "BC.B" },
                  { "type": "pin", "name": "C", "a": "BC.C", "b": "CD.C" }, { "type": "pin", "name": "D", "a": "CD.D", "b": "ground.D" } ],
      "drivers": [ { "name": "crank", "target": { "type": "angle", "body": "AB" }, "law": { "type": "rate", "rate": 2 } } ],
      "duration": 3 }"#;

    /// A uniform 2 kg, 1 m bar pinned at its end and released from the horizontal.
    const PENDULUM: &str = r#"{ "format": "rbkin-scene", "version": 1, "title": "bar pendulum",
      "ground": { "points": { "O": [0, 0] } },
      "bodies": [ { "name": "bar", "position": [0.5, 0], "points": { "O": [0, 0], "G": [0.5, 0], "E": [1, 0] },
                    "mass_properties": { "type": "rod", "mass": 2, "length": 1 } } ],
      "joints": [ { "type": "pin", "name": "O", "a": "bar.O", "b": "ground.O" } ],
      "simulation": { "until": 4 } }"#;

    fn point(live: &Live, name: &str) -> PointRef {
        live.find_point(name).expect("point").0
    }

    fn world(live: &Live, p: PointRef) -> Vec2 {
        live.state.as_ref().expect("state").frame(p.body).pos(p.local)
    }

    /// Lengths AB, BC, CD of the four-bar in the state shown.
    fn links(live: &Live) -> [f64; 3] {
        let [a, b1, b2, c1, c2, d] = ["AB.A", "AB.B", "BC.B", "BC.C", "CD.C", "CD.D"].map(|n| world(live, point(live, n)));
        assert!((b1 - b2).norm() < 1e-9 && (c1 - c2).norm() < 1e-9, "the pins hold");
        assert!((a - Vec2::zeros()).norm() < 1e-9 && (d - Vec2::new(0.4, 0.0)).norm() < 1e-9, "the ground pivots hold");
        [(b1 - a).norm(), (c1 - b1).norm(), (d - c1).norm()]
    }

    /// T + V of the pendulum in the state shown, from the report.
    fn energy(live: &mut Live) -> f64 {
        let r = live.report().expect("report").expect("a state");
        let e = r.kinetics.expect("kinetics").energy;
        e.kinetic + e.gravity
    }

    #[test]
    fn a_bad_scene_or_pose_says_which_stage_failed() {
        let (live, r) = Live::load(r#"{ "format": "rbkin-scene", "version": 1, "bodies": [ { "name": 3 } ] }"#);
        assert!(matches!(&r, Err(LoadError::Load(e)) if e.contains("bodies[0].name")), "{r:?}");
        assert!(live.scene.is_none() && live.state.is_none());
        // Links that cannot close: a 0.01 m rocker cannot reach the coupler's end (B is
        // 0.356 m from D, the coupler 0.38 m long).
        let short =
            FOUR_BAR.replace(r#"{ "name": "CD", "points": { "C": [0.38571037387069934, 0.2996594843903407]"#, r#"{ "name": "CD", "points": { "C": [0.39, 0]"#);
        // The loader assembles the drawn pose, so this is a load error that says so.
        let (live, r) = Live::load(&short);
        assert!(matches!(&r, Err(LoadError::Load(e)) if e.contains("cannot be assembled")), "{r:?}");
        assert!(live.scene.is_none() && live.state.is_none());
        assert!(r.expect_err("no pose").to_string().starts_with("the scene does not load"));
    }

    /// A block that strikes a curb and pivots (the core's `block-tips` scene: an event removes
    /// its floor slider and adds a pin at the curb): before the strike the picture's joints
    /// are the scene's, after it the pin that holds is drawn and the slider is not.
    #[test]
    fn the_joints_drawn_are_those_that_hold_now() {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../rbkin-core/tests/scenes/block-tips.json")).expect("the scene");
        let (mut live, r) = Live::load(&text);
        r.expect("loads");
        let joints = |m: &Model| m.constraints.iter().map(|c| c.name.clone()).collect::<Vec<_>>();
        live.advance_to(0.01).expect("simulates");
        let scene_joints = joints(&live.scene.as_ref().expect("scene").model);
        if let Some(before) = live.holding_model() {
            assert_eq!(joints(&before), scene_joints, "before the strike the scene's own joints hold");
        }
        live.advance_to(0.2).expect("simulates");
        let held = live.holding_model().expect("the strike changed the joints");
        let names = joints(&held);
        assert!(names.iter().any(|n| n == "curb") && !names.iter().any(|n| n == "floor"), "{names:?}");
        let s = live.state.clone().expect("a state");
        let list = rbkin_core::draw::build(&held, &s, &rbkin_core::draw::DrawOptions::default());
        let scene_list = rbkin_core::draw::build(&live.scene.as_ref().expect("scene").model, &s, &rbkin_core::draw::DrawOptions::default());
        assert_ne!(list.prims.len(), 0);
        assert_ne!(format!("{:?}", list.prims), format!("{:?}", scene_list.prims), "the pin is drawn instead of the slider");
    }

    /// A jump that a frame's work cannot finish pauses on the way, goes on from where it
    /// paused, and arrives at the very state one uninterrupted jump gives.
    #[test]
    fn a_long_jump_in_parts_arrives_where_one_jump_does() {
        let (mut whole, r) = Live::load(PENDULUM);
        r.expect("loads");
        let one = whole.advance_to(3.0).expect("simulates").expect("moves");
        assert!(one.reached);
        let (mut parts, r) = Live::load(PENDULUM);
        r.expect("loads");
        let mut calls = 0;
        let mut last_t = 0.0;
        let end = loop {
            // Two chunks of substeps per call, as a deadline would allow on a slow page.
            let mut n = 0;
            let m = parts.advance_within(3.0, &mut || {
                n += 1;
                n < 2
            });
            let m = m.expect("simulates").expect("moves");
            calls += 1;
            assert!(m.state.t >= last_t, "time never goes back");
            last_t = m.state.t;
            if m.reached {
                break m;
            }
            assert!(m.state.t < 3.0 && calls < 10_000);
        };
        assert!(calls > 3, "the jump took {calls} calls");
        assert_eq!(end.state.t, one.state.t);
        assert_eq!(end.state.q, one.state.q);
        assert_eq!(end.state.qd, one.state.qd);
    }

    #[test]
    fn a_driven_scene_follows_its_driver_and_keeps_its_links() {
        let (mut live, r) = Live::load(FOUR_BAR);
        let s0 = r.expect("assembles");
        let l0 = links(&live);
        let (a, b) = (point(&live, "AB.A"), point(&live, "AB.B"));
        let angle = |live: &Live| {
            let d = world(live, b) - world(live, a);
            d.y.atan2(d.x)
        };
        let th0 = angle(&live);
        let m = live.advance_to(0.4).expect("solves").expect("moves");
        assert_eq!(m.state.t, 0.4);
        assert!(!m.stopped);
        assert!((angle(&live) - (th0 + 0.8)).abs() < 1e-9, "crank at θ₀ + ω t");
        for (l, l0) in links(&live).iter().zip(l0) {
            assert!((l - l0).abs() < 1e-9);
        }
        let back = live.reset().expect("resets").expect("a state");
        assert_eq!(back.state.q, s0.q);
    }

    #[test]
    fn an_unreachable_drag_keeps_a_valid_pose_and_time_goes_on_from_it() {
        let (mut live, r) = Live::load(FOUR_BAR);
        r.expect("assembles");
        let c = point(&live, "BC.C");
        let l0 = links(&live);
        // C lies on the rocker's circle of radius 0.3 about D: a target 2 m away is out of reach.
        let d = live.drag(c, [2.4, 0.0], false).expect("drags");
        let reached = world(&live, c);
        assert!(d.distance > 1.0, "the target is out of reach: {}", d.distance);
        assert!(((reached - Vec2::new(2.4, 0.0)).norm() - d.distance).abs() < 1e-9, "distance is the gap left");
        assert!((reached - Vec2::new(0.4, 0.0)).norm() < 0.3 + 1e-9);
        for (l, l0) in links(&live).iter().zip(l0) {
            assert!((l - l0).abs() < 1e-9, "the dragged pose keeps the links");
        }
        let dragged = live.state.clone().expect("state");
        let m = live.advance_to(dragged.t + 0.1).expect("solves").expect("moves");
        assert!((m.state.q[2] - (dragged.q[2] + 0.2)).abs() < 1e-9, "the crank turns on from the dragged pose");
    }

    #[test]
    fn a_dynamic_scene_conserves_energy_scrubs_back_and_is_posed_at_rest_by_a_drag() {
        let (mut live, r) = Live::load(PENDULUM);
        r.expect("assembles");
        assert!(live.dynamic());
        let e0 = energy(&mut live);
        live.advance_to(0.7).expect("simulates");
        let far = live.state.clone().expect("state");
        assert!((energy(&mut live) - e0).abs() < 1e-6 * 9.81, "T + V kept");
        assert!(far.qd.iter().any(|v| v.abs() > 0.1), "it swings");
        live.advance_to(0.3).expect("simulates back");
        assert!((live.state.as_ref().expect("state").t - 0.3).abs() < 1e-12);
        live.advance_to(0.7).expect("simulates");
        let again = live.state.clone().expect("state");
        for (a, b) in again.q.iter().zip(&far.q) {
            assert!((a - b).abs() < 1e-9, "the same motion again after scrubbing back");
        }
        // Paused, dragging the tip straight down poses the bar hanging, at rest.
        let e = point(&live, "bar.E");
        let d = live.drag(e, [0.0, -1.0], false).expect("drags");
        assert!(d.distance < 1e-6, "{}", d.distance);
        let s = d.solved.expect("a posed state");
        assert!(s.qd.iter().all(|v| *v == 0.0));
        assert!((world(&live, e) - Vec2::new(0.0, -1.0)).norm() < 1e-6);
    }

    #[test]
    fn a_pull_while_running_moves_the_point_toward_the_target_and_ends_on_release() {
        let (mut live, r) = Live::load(PENDULUM);
        r.expect("assembles");
        let e = point(&live, "bar.E");
        // Hold the tip up at the horizontal's far side while gravity pulls it down.
        let d = live.drag(e, [1.0, 0.0], true).expect("pulls");
        assert!(d.solved.is_none());
        live.advance_to(2.0).expect("simulates");
        let held = world(&live, e);
        assert!(held.y > -0.3, "the stiff spring holds the tip near the target: {held:?}");
        let loads = live.report().expect("report").expect("state");
        assert!(loads.kinetics.is_some());
        assert!(live.release(true).expect("releases"));
        live.advance_to(2.3).expect("simulates");
        assert!(world(&live, e).y < held.y - 0.1, "released, it falls: {held:?} → {:?}", world(&live, e));
        assert!(!live.release(false).expect("nothing to release while paused"));
    }

    #[test]
    fn picking_finds_the_nearest_point_and_body_within_the_radius() {
        let (live, r) = Live::load(FOUR_BAR);
        r.expect("assembles");
        // A screen of 1000 px per metre, y down.
        let to_screen = |w: Vec2| [1000.0 * w.x, -1000.0 * w.y];
        let (p, name) = live.pick(to_screen, [62.0, -101.0], 8.0).expect("near B");
        assert!(name == "AB.B" || name == "BC.B", "{name}");
        assert_eq!(p.body, live.find_point(&name).expect("named").0.body);
        assert!(live.pick(to_screen, [200.0, 200.0], 8.0).is_none());
        // Midway along the rocker, away from every point.
        let mid = [1000.0 * (0.3857 + 0.4) / 2.0, -1000.0 * 0.2997 / 2.0];
        let rocker = live.pick_body(to_screen, mid, 5.0).expect("on the rocker");
        assert_eq!(live.scene.as_ref().expect("scene").model.body(rocker).name, "CD");
    }
}
