//! The wasm-bindgen `Widget`: one mechanism on one canvas. Everything a widget owns hangs off
//! its `Rc<RefCell<Inner>>` (no global state but the panic router below); the frame loop and
//! the pointer listeners hold only a `Weak` to it, so `destroy()` (or dropping the JS object)
//! ends them.

use crate::gpu::Gpu;
use crate::tess::{tessellate, Theme, View};
use rbkin_core::draw::{build, DrawOptions, Prim, Style};
use rbkin_core::load::{Load, LoadKind};
use rbkin_core::math::Vec2;
use rbkin_core::model::{BodyId, Model, PointRef};
use rbkin_core::simulate::{SimOptions, Simulator};
use rbkin_core::{Kinematics, Scene, SolveOptions, State};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::{Rc, Weak};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, HtmlElement, KeyboardEvent, PointerEvent, WheelEvent};

thread_local! {
    /// The message boxes of the widgets whose code is running now (innermost last): where the
    /// panic hook writes. The only state shared between widgets.
    static RUNNING: RefCell<Vec<HtmlElement>> = const { RefCell::new(Vec::new()) };
}

/// Marks a widget's code as running for the panic hook while it lives.
struct Running;

impl Running {
    fn enter(msg: &HtmlElement) -> Running {
        install_panic_hook();
        RUNNING.with(|r| r.borrow_mut().push(msg.clone()));
        Running
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        RUNNING.with(|r| {
            r.borrow_mut().pop();
        });
    }
}

fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            // The message, then where, if the build kept panic locations (the release
            // bundles do not: www/.cargo/config.toml).
            let p = info.payload();
            let what = p.downcast_ref::<&str>().copied().or_else(|| p.downcast_ref::<String>().map(String::as_str)).unwrap_or("a panic");
            let text = match info.location() {
                Some(l) if l.line() > 0 => format!("rbkin: internal error: {what} (at {}:{})", l.file(), l.line()),
                _ => format!("rbkin: internal error: {what}"),
            };
            web_sys::console::error_1(&text.clone().into());
            RUNNING.with(|r| {
                if let Ok(r) = r.try_borrow() {
                    if let Some(el) = r.last() {
                        show(el, &text, true);
                    }
                }
            });
        }));
    });
}

fn show(el: &HtmlElement, text: &str, fatal: bool) {
    el.set_text_content(Some(text));
    let st = el.style();
    let _ = st.set_property("display", if text.is_empty() { "none" } else { "block" });
    let _ = st.set_property("background", if fatal { "rgba(255,235,235,0.95)" } else { "rgba(255,248,225,0.95)" });
    let _ = el.set_attribute("data-fatal", if fatal { "1" } else { "0" });
}

fn js_err(e: impl std::fmt::Display) -> JsValue {
    JsValue::from_str(&e.to_string())
}

type Listener = (HtmlElement, &'static str, Closure<dyn FnMut(web_sys::Event)>);

/// What a canvas listener does with its event.
type Handler = Box<dyn Fn(&mut Inner, &web_sys::Event)>;

/// A handler for events of type `E`; an event of another type (a synthetic one) is ignored.
fn typed<E: JsCast + 'static>(f: fn(&mut Inner, &E)) -> Handler {
    Box::new(move |i, e| {
        if let Some(x) = e.dyn_ref::<E>() {
            f(i, x)
        }
    })
}

type SimOf<'m> = Simulator<'m>;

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

/// What the readout shows.
#[derive(Clone, Debug, PartialEq)]
enum Selection {
    Point { at: PointRef, name: String },
    Body(BodyId),
}

/// A pointer gesture in progress.
#[derive(Clone, Copy, Debug)]
enum Gesture {
    /// Dragging a body point.
    Point { id: i32, at: PointRef },
    /// Panning: the pointer's CSS position and the view centre when it went down.
    Pan { id: i32, start: [f64; 2], center: [f64; 2], moved: bool },
    /// Two pointers: pinch zoom; the distance and zoom when the second went down.
    Pinch { a: i32, b: i32, dist: f64, zoom: f64 },
}

/// The user zoom's range (× the fitted scale).
const ZOOM: (f64, f64) = (0.05, 200.0);
/// Seconds of scene time the arrow keys move the driver.
const KEY_STEP: f64 = 1.0 / 30.0;
/// The most points kept per trace.
const TRACE_LEN: usize = 2000;

/// What a label element last showed: its text, left, top and colour.
type Written = [String; 4];

struct Inner {
    canvas: HtmlCanvasElement,
    overlay: HtmlElement,
    message: HtmlElement,
    /// The label elements, with what was last written to each, so a frame writes only what
    /// changed.
    labels: Vec<(HtmlElement, Option<Written>)>,
    /// The overlay's last box (left, top, width, height, CSS px) and label halo.
    overlay_box: Option<[i32; 4]>,
    halo: &'static str,
    scene: Option<Scene>,
    state: Option<State>,
    /// The pose and time the drivers were last rebased to (after a drag).
    rebase: Option<(Vec<f64>, f64)>,
    /// The simulation of a dynamic scene (None for driven scenes).
    sim: Option<LiveSim>,
    /// Scene time at which `sim` started (a drag restarts it from the current state).
    sim_t0: f64,
    /// The model a dynamic scene starts from (the scene's, or one posed by a drag).
    sim_model: Option<Model>,
    opts: DrawOptions,
    /// The world box the view fits: the mechanism over its motion.
    world: ([f64; 2], [f64; 2]),
    /// The state the motion is sampled from once the first frame is drawn.
    fit_from: Option<State>,
    /// User zoom (× the fitted scale) and pan (world offset of the centre).
    zoom: f64,
    pan: [f64; 2],
    view: Option<View>,
    theme: Theme,
    playing: bool,
    speed: f64,
    step: f64,
    last_ts: Option<f64>,
    gesture: Option<Gesture>,
    pointers: Vec<(i32, [f64; 2])>,
    hover: Option<PointRef>,
    selected: Option<Selection>,
    traces_on: bool,
    /// The traced points; their paths are `opts.traces` (same order), which the draw list
    /// reads directly.
    traced: Vec<PointRef>,
    gpu: Option<Gpu>,
    gpu_error: Option<String>,
    frames: u32,
    dirty: bool,
    destroyed: bool,
    raf: Option<i32>,
    listeners: Vec<Listener>,
    /// Milliseconds of solving since the last drawn frame, and per drawn frame solve + draw.
    solve_ms: f64,
    frame_ms: VecDeque<f64>,
    frame_solve_ms: VecDeque<f64>,
}

/// Milliseconds on the page's clock (`performance.now()`).
pub(crate) fn now_ms() -> f64 {
    web_sys::window().and_then(|w| w.performance()).map_or(0.0, |p| p.now())
}

impl Inner {
    fn kin<'a>(&self, scene: &'a Scene) -> Result<Kinematics<'a>, String> {
        let mut k = Kinematics::new(&scene.model, SolveOptions::default());
        if let Some((q, t)) = &self.rebase {
            k.rebase_drivers(q, *t).map_err(|e| e.to_string())?;
        }
        Ok(k)
    }

    fn dynamic(&self) -> bool {
        self.scene.as_ref().is_some_and(|s| s.is_dynamic())
    }

    fn notify(&self) {
        let init = web_sys::CustomEventInit::new();
        let t = self.state.as_ref().map_or(0.0, |s| s.t);
        let detail = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&detail, &"t".into(), &t.into());
        init.set_detail(&detail);
        if let Ok(ev) = web_sys::CustomEvent::new_with_event_init_dict("rbkin-change", &init) {
            let _ = self.canvas.dispatch_event(&ev);
        }
    }

    fn solved(&mut self, s: State) {
        if self.traces_on {
            let nb = s.q.len() / 3 + 1;
            let frames = s.frames(nb);
            for (p, pts) in self.traced.iter().zip(&mut self.opts.traces) {
                let x = frames[p.body.0].pos(p.local);
                pts.push([x.x, x.y]);
                if pts.len() > TRACE_LEN {
                    pts.drain(..pts.len() - TRACE_LEN);
                }
            }
        }
        self.state = Some(s);
        self.dirty = true;
        if self.message.get_attribute("data-fatal").as_deref() != Some("1") {
            show(&self.message, "", false);
        }
        self.notify();
    }

    fn warn(&mut self, text: &str) {
        self.playing = false;
        show(&self.message, text, false);
        self.dirty = true;
    }

    /// Loads a scene (or shows why it cannot be loaded, keeping nothing half-built).
    fn load(&mut self, text: &str) {
        self.fit_from = None;
        self.playing = false;
        self.rebase = None;
        self.sim = None;
        self.sim_model = None;
        self.sim_t0 = 0.0;
        self.gesture = None;
        self.hover = None;
        self.selected = None;
        self.traced.clear();
        self.opts.traces.clear();
        self.zoom = 1.0;
        self.pan = [0.0, 0.0];
        show(&self.message, "", false);
        self.scene = None;
        self.state = None;
        match rbkin_core::load(text) {
            Ok(scene) => {
                let r = if scene.is_dynamic() {
                    LiveSim::start(scene.model.clone()).and_then(|mut sim| {
                        let s = sim.state(scene.structure.dof)?;
                        self.sim = Some(sim);
                        self.sim_model = Some(scene.model.clone());
                        Ok(s)
                    })
                } else {
                    scene.initial_state().map_err(|e| e.to_string())
                };
                match r {
                    Ok(s) => {
                        // The first frame fits the drawn pose; the view is widened to the
                        // whole motion right after it (sampling the motion costs 30–200 ms).
                        let (lo, hi) = rbkin_core::draw::extent(&scene.model, &s.frames(scene.model.bodies.len()));
                        self.world = ([lo.x, lo.y], [hi.x, hi.y]);
                        self.fit_from = Some(s.clone());
                        self.scene = Some(scene);
                        self.solved(s);
                    }
                    Err(e) => {
                        show(&self.message, &format!("the scene does not assemble: {e}"), true);
                        self.scene = Some(scene);
                    }
                }
            }
            Err(e) => show(&self.message, &format!("the scene does not load:\n{e}"), true),
        }
        self.dirty = true;
    }

    fn advance_to(&mut self, t: f64) {
        let t0 = now_ms();
        let Some(s) = self.state.clone() else { return };
        if self.dynamic() {
            self.sim_to(t);
        } else if let Some(scene) = self.scene.as_ref() {
            let r = self.kin(scene).and_then(|mut k| k.advance(&s, t).map_err(|e| e.to_string()));
            match r {
                Ok(ns) => self.solved(ns),
                Err(e) => self.warn(&format!("stopped: {e}")),
            }
        }
        self.solve_ms += now_ms() - t0;
    }

    /// Simulates to scene time `t`: forward from the running simulation, or again from the
    /// start pose for an earlier time (scrubbing back).
    fn sim_to(&mut self, t: f64) {
        let dof = self.scene.as_ref().map_or(0, |s| s.structure.dof);
        let t = t.max(0.0);
        let restart = self.sim.as_ref().is_none_or(|s| t + 1e-12 < self.sim_t0 + s.borrow_dependent().t);
        if restart {
            let Some(m) = self.sim_model.clone() else { return };
            match LiveSim::start(m) {
                Ok(sim) => {
                    self.sim = Some(sim);
                    self.sim_t0 = 0.0;
                }
                Err(e) => return self.warn(&format!("stopped: {e}")),
            }
        }
        let t0 = self.sim_t0;
        let Some(sim) = self.sim.as_mut() else { return };
        let r = sim.with_dependent_mut(|_, s| {
            if s.stopped {
                return Ok(true);
            }
            s.advance(t - t0).map(|_| s.stopped)
        });
        match r.map_err(|e| e.to_string()).and_then(|stopped| sim.state(dof).map(|st| (stopped, st))) {
            Ok((stopped, mut st)) => {
                st.t += t0;
                if stopped {
                    self.playing = false;
                }
                self.solved(st);
            }
            Err(e) => self.warn(&format!("stopped: {e}")),
        }
    }

    fn drag_to(&mut self, p: PointRef, target: [f64; 2]) -> Result<f64, String> {
        let t0 = now_ms();
        let r = if self.dynamic() { self.drag_dynamic(p, target) } else { self.drag_driven(p, target) };
        self.solve_ms += now_ms() - t0;
        r
    }

    fn drag_driven(&mut self, p: PointRef, target: [f64; 2]) -> Result<f64, String> {
        let scene = self.scene.as_ref().ok_or("no scene")?;
        let s = self.state.clone().ok_or("no solved state")?;
        let mut k = self.kin(scene)?;
        let d = k.drag(&s.q, s.t, p, Vec2::new(target[0], target[1])).map_err(|e| e.to_string())?;
        k.rebase_drivers(&d.q, s.t).map_err(|e| e.to_string())?;
        let ns = k.solve_at(d.q.clone(), &s.qd, s.t).map_err(|e| e.to_string())?;
        self.rebase = Some((d.q, s.t));
        self.solved(ns);
        Ok(d.distance)
    }

    /// A dynamic scene: paused, the drag poses the mechanism (at rest) and that pose becomes
    /// the start of the simulation; running, the point is pulled toward the target by a
    /// stiff, well-damped spring while the simulation goes on.
    fn drag_dynamic(&mut self, p: PointRef, target: [f64; 2]) -> Result<f64, String> {
        let scene = self.scene.as_ref().ok_or("no scene")?;
        let s = self.state.clone().ok_or("no solved state")?;
        let dof = scene.structure.dof;
        let mut m = self.sim_model.clone().unwrap_or_else(|| scene.model.clone());
        if !self.playing {
            let mut k = Kinematics::new(&scene.model, SolveOptions::default());
            let d = k.drag(&s.q, s.t, p, Vec2::new(target[0], target[1])).map_err(|e| e.to_string())?;
            m.q0 = d.q;
            m.qd0 = vec![0.0; m.qd0.len()];
            let mut sim = LiveSim::start(m.clone())?;
            let st = sim.state(dof)?;
            self.sim = Some(sim);
            self.sim_model = Some(m);
            self.sim_t0 = 0.0;
            self.solved(st);
            let x = self.state.as_ref().map(|s| s.frame(p.body).pos(p.local)).unwrap_or_default();
            return Ok((x - Vec2::new(target[0], target[1])).norm());
        }
        // Running: restart from the current state with the pulling spring added.
        let mass: f64 = m.bodies.iter().filter_map(|b| b.mass.map(|mp| mp.mass)).sum::<f64>().max(1e-6);
        let k = mass * (2.0 * std::f64::consts::PI * 2.0f64).powi(2);
        let c = 2.0 * 0.7 * (k * mass).sqrt();
        let anchor = PointRef { body: BodyId::GROUND, local: Vec2::new(target[0], target[1]) };
        m.loads.push(Load { name: "drag spring".into(), kind: LoadKind::Spring { a: anchor, b: p, k, l0: 0.0 } });
        m.loads.push(Load { name: "drag damper".into(), kind: LoadKind::Damper { a: anchor, b: p, c } });
        self.continue_with(m, &s)?;
        let x = s.frame(p.body).pos(p.local);
        Ok((x - Vec2::new(target[0], target[1])).norm())
    }

    /// Goes on simulating from state `s` with model `m` (its events dropped: they belong to
    /// the run from t = 0), scene time continuing from `s.t`.
    fn continue_with(&mut self, mut m: Model, s: &State) -> Result<(), String> {
        let dof = self.scene.as_ref().map_or(0, |s| s.structure.dof);
        m.q0 = s.q.clone();
        m.qd0 = s.qd.clone();
        m.events.clear();
        let mut sim = LiveSim::start(m)?;
        let mut st = sim.state(dof)?;
        st.t = s.t;
        self.sim_t0 = s.t;
        self.sim = Some(sim);
        self.state = Some(st);
        self.dirty = true;
        Ok(())
    }

    /// Ends a pull: the simulation goes on from the current state without the spring.
    fn release_dynamic(&mut self) {
        if !self.dynamic() || !self.playing {
            return;
        }
        let (Some(s), Some(m)) = (self.state.clone(), self.sim_model.clone()) else { return };
        if let Err(e) = self.continue_with(m, &s) {
            self.warn(&format!("stopped: {e}"));
        }
    }

    /// Distance from CSS point `c` to each named point of the moving bodies; the nearest
    /// within `radius` px.
    fn pick(&self, c: [f64; 2], radius: f64) -> Option<(PointRef, String)> {
        let (scene, s, view) = (self.scene.as_ref()?, self.state.as_ref()?, self.view.as_ref()?);
        let mut best: Option<(f64, BodyId, &rbkin_core::model::NamedPoint)> = None;
        for (id, b) in scene.model.moving_bodies() {
            let f = s.frame(id);
            for p in &b.points {
                let w = f.pos(p.local);
                let sc = view.to_css([w.x, w.y]);
                let d = (sc[0] - c[0]).hypot(sc[1] - c[1]);
                if d <= radius && best.is_none_or(|(bd, _, _)| d < bd) {
                    best = Some((d, id, p));
                }
            }
        }
        best.map(|(_, id, p)| (PointRef { body: id, local: p.local }, format!("{}.{}", scene.model.body(id).name, p.name)))
    }

    /// The moving body whose outline (segments between its points, or its centre) passes
    /// within `radius` px of `c`.
    fn pick_body(&self, c: [f64; 2], radius: f64) -> Option<BodyId> {
        let (scene, s, view) = (self.scene.as_ref()?, self.state.as_ref()?, self.view.as_ref()?);
        let mut best: Option<(f64, BodyId)> = None;
        for (id, b) in scene.model.moving_bodies() {
            let f = s.frame(id);
            let mut pts: Vec<[f64; 2]> = b.points.iter().map(|p| f.pos(p.local)).map(|w| view.to_css([w.x, w.y])).collect();
            pts.push(view.to_css([f.r.x, f.r.y]));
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

    fn find_point(&self, name: &str) -> Option<(PointRef, String)> {
        self.scene.as_ref()?.model.moving_point(name)
    }

    fn select(&mut self, sel: Option<Selection>) {
        if self.selected != sel {
            self.selected = sel;
            self.opts.selected = match &self.selected {
                Some(Selection::Body(b)) => Some(*b),
                Some(Selection::Point { at, .. }) => Some(at.body),
                None => None,
            };
            if let Some(Selection::Point { at, .. }) = &self.selected {
                if !self.traced.contains(at) {
                    self.traced.push(*at);
                    self.opts.traces.push(Vec::new());
                }
            }
            self.dirty = true;
            self.notify();
        }
    }

    /// Back to the fitted view (no user zoom or pan).
    fn refit(&mut self) {
        self.zoom = 1.0;
        self.pan = [0.0, 0.0];
        self.dirty = true;
    }

    fn current_view(&self, css: [f64; 2], dpr: f64) -> View {
        let mut v = View::fit(self.world.0, self.world.1, css, dpr, 0.12);
        v.scale *= self.zoom;
        v.center = [v.center[0] + self.pan[0], v.center[1] + self.pan[1]];
        v
    }

    /// Zooms by `factor` keeping the world point under CSS point `c` in place.
    fn zoom_at(&mut self, c: [f64; 2], factor: f64) {
        let Some(v) = self.view else { return };
        let before = v.to_world(c);
        let zoom = (self.zoom * factor).clamp(ZOOM.0, ZOOM.1);
        let mut nv = v;
        nv.scale = v.scale / self.zoom * zoom;
        let after = nv.to_world(c);
        self.zoom = zoom;
        self.pan = [self.pan[0] + before[0] - after[0], self.pan[1] + before[1] - after[1]];
        self.dirty = true;
    }

    fn frame(&mut self, ts: f64) {
        if let Some(last) = self.last_ts {
            let dragging = matches!(self.gesture, Some(Gesture::Point { .. }));
            if self.playing && (!dragging || self.dynamic()) {
                let dt = ((ts - last) / 1000.0).clamp(0.0, 0.1) * self.speed;
                let t = self.state.as_ref().map_or(0.0, |s| s.t) + dt;
                if dt > 0.0 {
                    self.advance_to(t);
                }
            }
        }
        self.last_ts = Some(ts);
        // Size: CSS box × devicePixelRatio, checked every frame (resize, zoom, moving screens).
        let Some(window) = web_sys::window() else { return };
        let dpr = window.device_pixel_ratio().max(0.5);
        // Every layout read of the frame comes before its first DOM write (the labels), so
        // the browser never has to lay the page out again inside the frame.
        let c: &HtmlElement = self.canvas.unchecked_ref();
        let (cw, ch) = (c.client_width(), c.client_height());
        let boxed = [c.offset_left() + c.client_left(), c.offset_top() + c.client_top(), cw, ch];
        let css = [cw.max(1) as f64, ch.max(1) as f64];
        let view = self.current_view(css, dpr);
        if self.view != Some(view) {
            self.view = Some(view);
            self.dirty = true;
        }
        if !self.dirty {
            return;
        }
        let t0 = now_ms();
        let [w, h] = view.device();
        if self.canvas.width() != w || self.canvas.height() != h {
            self.canvas.set_width(w);
            self.canvas.set_height(h);
        }
        let (Some(scene), Some(state)) = (self.scene.as_ref(), self.state.as_ref()) else { return };
        let Some(gpu) = self.gpu.as_mut() else { return };
        gpu.resize(w, h);
        let mut list = build(&scene.model, state, &self.opts);
        let ring = |x: Vec2, r: f64| Prim::Circle { center: [x.x, x.y], radius: r, screen_radius: true, fill: false, width: 2.0, style: Style::Selected };
        if let Some(Selection::Point { at, .. }) = &self.selected {
            list.prims.push(ring(state.frame(at.body).pos(at.local), 8.0));
        }
        if let Some(p) = self.hover.filter(|_| self.gesture.is_none()) {
            list.prims.push(ring(state.frame(p.body).pos(p.local), 11.0));
        }
        let mesh = tessellate(&list, &view, &self.theme, gpu.linear());
        if let Err(e) = gpu.draw(&mesh, self.theme.background) {
            show(&self.message, &e, false);
            return;
        }
        self.place_labels(&mesh.labels);
        self.place_overlay(boxed);
        self.dirty = false;
        self.frames += 1;
        if let (Some(s0), Some(scene)) = (self.fit_from.take(), self.scene.as_ref()) {
            self.world = motion_box(scene, &s0);
            self.dirty = true;
        }
        let ms = self.solve_ms + (now_ms() - t0);
        if self.frame_ms.len() >= 4096 {
            self.frame_ms.pop_front();
            self.frame_solve_ms.pop_front();
        }
        self.frame_ms.push_back(ms);
        self.frame_solve_ms.push_back(self.solve_ms);
        self.solve_ms = 0.0;
        let _ = self.canvas.set_attribute("data-frames", &self.frames.to_string());
    }

    /// Keeps the overlay exactly over the canvas's content box (`boxed`: left, top, width,
    /// height in CSS px, read at the start of the frame).
    fn place_overlay(&mut self, boxed: [i32; 4]) {
        if self.overlay_box == Some(boxed) {
            return;
        }
        self.overlay_box = Some(boxed);
        let st = self.overlay.style();
        for (k, v) in ["left", "top", "width", "height"].into_iter().zip(boxed) {
            let _ = st.set_property(k, &format!("{v}px"));
        }
    }

    fn place_labels(&mut self, labels: &[crate::tess::PlacedLabel]) {
        let Some(doc) = web_sys::window().and_then(|w| w.document()) else { return };
        while self.labels.len() < labels.len() {
            let Ok(el) = doc.create_element("span") else { return };
            let el: HtmlElement = el.unchecked_into();
            el.set_class_name("rbkin-label");
            let st = el.style();
            for (k, v) in [("position", "absolute"), ("transform", "translate(0,-100%)"), ("font", "13px/1.1 system-ui, sans-serif"), ("white-space", "nowrap"), ("user-select", "none")] {
                let _ = st.set_property(k, v);
            }
            let _ = self.overlay.append_child(&el);
            self.labels.push((el, None));
        }
        // The halo that keeps labels readable over lines, from the theme's background.
        let halo = if self.theme.dark { "0 0 3px #1b1f24, 0 0 2px #1b1f24" } else { "0 0 3px #fbfaf6, 0 0 2px #fbfaf6" };
        if self.halo != halo {
            self.halo = halo;
            let _ = self.overlay.style().set_property("text-shadow", halo);
        }
        for (k, (el, last)) in self.labels.iter_mut().enumerate() {
            let st = el.style();
            let Some(l) = labels.get(k) else {
                if last.take().is_some() {
                    let _ = st.set_property("display", "none");
                }
                continue;
            };
            let now: Written = [l.text.clone(), format!("{:.1}px", l.x), format!("{:.1}px", l.y), self.theme.label_css(l.style)];
            let old = last.replace(now.clone());
            if old.is_none() {
                let _ = st.set_property("display", "block");
            }
            for (i, v) in now.iter().enumerate() {
                if old.as_ref().map(|o| &o[i]) == Some(v) {
                    continue;
                }
                match i {
                    0 => el.set_text_content(Some(v)),
                    1 => drop(st.set_property("left", v)),
                    2 => drop(st.set_property("top", v)),
                    _ => drop(st.set_property("color", v)),
                }
            }
        }
    }

    fn teardown(&mut self) {
        self.destroyed = true;
        if let (Some(id), Some(w)) = (self.raf.take(), web_sys::window()) {
            let _ = w.cancel_animation_frame(id);
        }
        for (el, name, cb) in self.listeners.drain(..) {
            let _ = el.remove_event_listener_with_callback(name, cb.as_ref().unchecked_ref());
        }
        self.overlay.remove();
        self.gpu = None;
        self.sim = None;
        self.scene = None;
        self.state = None;
    }

    // ---- input ------------------------------------------------------------------------

    fn pointer_down(&mut self, e: &PointerEvent) {
        let c = [e.offset_x() as f64, e.offset_y() as f64];
        let _ = self.canvas.focus();
        self.pointers.retain(|p| p.0 != e.pointer_id());
        self.pointers.push((e.pointer_id(), c));
        let _ = self.canvas.set_pointer_capture(e.pointer_id());
        e.prevent_default();
        if self.pointers.len() == 2 {
            let (a, b) = (self.pointers[0], self.pointers[1]);
            self.gesture = Some(Gesture::Pinch { a: a.0, b: b.0, dist: (a.1[0] - b.1[0]).hypot(a.1[1] - b.1[1]).max(1.0), zoom: self.zoom });
            return;
        }
        let radius = if e.pointer_type() == "touch" { 28.0 } else { 16.0 };
        if let Some((p, name)) = self.pick(c, radius) {
            self.gesture = Some(Gesture::Point { id: e.pointer_id(), at: p });
            self.select(Some(Selection::Point { at: p, name }));
            let _ = self.canvas.set_attribute("data-dragging", "1");
        } else if let Some(v) = self.view {
            self.gesture = Some(Gesture::Pan { id: e.pointer_id(), start: c, center: v.center, moved: false });
        }
    }

    fn pointer_move(&mut self, e: &PointerEvent) {
        let c = [e.offset_x() as f64, e.offset_y() as f64];
        if let Some(p) = self.pointers.iter_mut().find(|p| p.0 == e.pointer_id()) {
            p.1 = c;
        }
        match self.gesture {
            Some(Gesture::Point { id, at }) if id == e.pointer_id() => {
                let Some(view) = self.view else { return };
                if let Err(err) = self.drag_to(at, view.to_world(c)) {
                    show(&self.message, &format!("drag: {err} (the last valid pose is kept)"), false);
                }
            }
            Some(Gesture::Pan { id, start, center, .. }) if id == e.pointer_id() => {
                let Some(v) = self.view else { return };
                let (dx, dy) = (c[0] - start[0], c[1] - start[1]);
                if dx.hypot(dy) > 3.0 {
                    let fit = self.current_view(v.css, v.dpr);
                    let base = [fit.center[0] - self.pan[0], fit.center[1] - self.pan[1]];
                    let want = [center[0] - dx / v.scale, center[1] + dy / v.scale];
                    self.pan = [want[0] - base[0], want[1] - base[1]];
                    self.gesture = Some(Gesture::Pan { id, start, center, moved: true });
                    self.dirty = true;
                }
            }
            Some(Gesture::Pinch { a, b, dist, zoom }) => {
                let pa = self.pointers.iter().find(|p| p.0 == a).map(|p| p.1);
                let pb = self.pointers.iter().find(|p| p.0 == b).map(|p| p.1);
                if let (Some(pa), Some(pb)) = (pa, pb) {
                    let d = (pa[0] - pb[0]).hypot(pa[1] - pb[1]).max(1.0);
                    let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
                    let target = (zoom * d / dist).clamp(ZOOM.0, ZOOM.1);
                    self.zoom_at(mid, target / self.zoom);
                }
            }
            None => {
                let h = self.pick(c, 16.0).map(|p| p.0);
                if h != self.hover {
                    self.hover = h;
                    self.dirty = true;
                    let _ = self.canvas.style().set_property("cursor", if h.is_some() { "grab" } else { "default" });
                }
            }
            _ => {}
        }
    }

    fn pointer_up(&mut self, e: &PointerEvent) {
        let c = [e.offset_x() as f64, e.offset_y() as f64];
        self.pointers.retain(|p| p.0 != e.pointer_id());
        let _ = self.canvas.release_pointer_capture(e.pointer_id());
        match self.gesture {
            Some(Gesture::Point { id, .. }) if id == e.pointer_id() => {
                self.gesture = None;
                let _ = self.canvas.remove_attribute("data-dragging");
                self.release_dynamic();
            }
            Some(Gesture::Pan { id, moved, .. }) if id == e.pointer_id() => {
                self.gesture = None;
                if !moved {
                    // A tap on a body selects it; on empty space clears the selection.
                    let b = self.pick_body(c, if e.pointer_type() == "touch" { 20.0 } else { 10.0 });
                    self.select(b.map(Selection::Body));
                }
            }
            Some(Gesture::Pinch { a, b, .. }) if a == e.pointer_id() || b == e.pointer_id() => self.gesture = None,
            _ => {}
        }
    }

    fn pointer_leave(&mut self) {
        if self.hover.take().is_some() {
            self.dirty = true;
        }
    }

    fn wheel(&mut self, we: &WheelEvent) {
        // Zoom only with a modifier or inside a focused figure, so the page still scrolls.
        let focused = web_sys::window().and_then(|w| w.document()).and_then(|d| d.active_element()).is_some_and(|a| &a == self.canvas.unchecked_ref::<web_sys::Element>());
        if we.ctrl_key() || we.meta_key() || focused {
            we.prevent_default();
            let f = (-we.delta_y() * 0.0015).exp().clamp(0.5, 2.0);
            self.zoom_at([we.offset_x() as f64, we.offset_y() as f64], f);
        }
    }

    fn key(&mut self, e: &KeyboardEvent) {
        let key = e.key();
        let t = self.state.as_ref().map_or(0.0, |s| s.t);
        let mut handled = true;
        match key.as_str() {
            "ArrowRight" | "ArrowUp" | "ArrowLeft" | "ArrowDown" if e.shift_key() => {
                // Shift + arrows move the selected point (1 % of the view per press).
                let sel = match &self.selected {
                    Some(Selection::Point { at, .. }) => Some(*at),
                    _ => None,
                };
                if let (Some(p), Some(s), Some(v)) = (sel, self.state.as_ref(), self.view) {
                    let x = s.frame(p.body).pos(p.local);
                    let d = 0.01 * v.css[0].max(v.css[1]) / v.scale;
                    let (dx, dy) = match key.as_str() {
                        "ArrowRight" => (d, 0.0),
                        "ArrowLeft" => (-d, 0.0),
                        "ArrowUp" => (0.0, d),
                        _ => (0.0, -d),
                    };
                    if let Err(err) = self.drag_to(p, [x.x + dx, x.y + dy]) {
                        show(&self.message, &format!("drag: {err} (the last valid pose is kept)"), false);
                    }
                }
            }
            // The arrows move the driver (its motion in time) one step forward or back.
            "ArrowRight" | "ArrowUp" => {
                self.playing = false;
                self.advance_to(t + KEY_STEP);
            }
            "ArrowLeft" | "ArrowDown" => {
                self.playing = false;
                self.advance_to((t - KEY_STEP).max(if self.dynamic() { 0.0 } else { f64::NEG_INFINITY }));
            }
            " " | "k" => self.playing = !self.playing,
            "+" | "=" => {
                let c = self.view.map_or([0.0, 0.0], |v| [0.5 * v.css[0], 0.5 * v.css[1]]);
                self.zoom_at(c, 1.25);
            }
            "-" | "_" => {
                let c = self.view.map_or([0.0, 0.0], |v| [0.5 * v.css[0], 0.5 * v.css[1]]);
                self.zoom_at(c, 0.8);
            }
            "0" => self.refit(),
            "Escape" => self.select(None),
            _ => handled = false,
        }
        if handled {
            e.prevent_default();
        }
    }
}

fn segment_distance(c: [f64; 2], p: [f64; 2], q: [f64; 2]) -> f64 {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((c[0] - p[0]) * dx + (c[1] - p[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (c[0] - p[0] - t * dx).hypot(c[1] - p[1] - t * dy)
}

/// The world box of the mechanism over its motion: sampled along the driven motion (or the
/// simulation) over the scene's duration, so the view does not jump while it plays.
fn motion_box(scene: &Scene, s0: &State) -> ([f64; 2], [f64; 2]) {
    let m = &scene.model;
    let nb = m.bodies.len();
    let (mut lo, mut hi) = rbkin_core::draw::extent(m, &s0.frames(nb));
    let (lo0, hi0) = (lo, hi);
    let mut grow = |s: &State| {
        let (a, b) = rbkin_core::draw::extent(m, &s.frames(nb));
        lo = lo.inf(&a);
        hi = hi.sup(&b);
    };
    let samples = 48;
    let until = m.duration.clamp(0.0, 60.0);
    if scene.is_dynamic() {
        if let Ok((runs, _)) = rbkin_core::simulate::run(m, until, until / samples as f64, SimOptions { rtol: 1e-6, atol: 1e-9, ..Default::default() }) {
            for r in runs {
                grow(&State { t: r.t, q: r.q, qd: r.qd, qdd: vec![0.0; s0.q.len()], dof: 0 });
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
    ([lo.x, lo.y], [hi.x, hi.y])
}

fn option_bool(opts: &JsValue, key: &str) -> Option<bool> {
    js_sys::Reflect::get(opts, &JsValue::from_str(key)).ok().and_then(|v| v.as_bool())
}

fn option_f64(opts: &JsValue, key: &str) -> Option<f64> {
    js_sys::Reflect::get(opts, &JsValue::from_str(key)).ok().and_then(|v| v.as_f64()).filter(|x| x.is_finite())
}

fn set_overlay(i: &mut Inner, name: &str, on: bool) -> bool {
    let o = &mut i.opts;
    let slot = match name {
        "velocity" => &mut o.velocity,
        "acceleration" => &mut o.acceleration,
        "components" => &mut o.components,
        "relative" => &mut o.relative,
        "centres" | "centers" | "ic" => &mut o.centres,
        "kennedy" => &mut o.kennedy,
        "arcs" => &mut o.arcs,
        "labels" => &mut o.labels,
        "traces" => &mut i.traces_on,
        _ => return false,
    };
    *slot = on;
    if name == "traces" && !on {
        i.opts.traces.iter_mut().for_each(Vec::clear);
    }
    true
}

const OVERLAYS: [&str; 9] = ["velocity", "acceleration", "components", "relative", "centres", "kennedy", "arcs", "labels", "traces"];

/// One interactive mechanism figure on a canvas.
#[wasm_bindgen]
pub struct Widget {
    inner: Rc<RefCell<Inner>>,
    message: HtmlElement,
}

#[wasm_bindgen]
impl Widget {
    /// Mounts a widget on `canvas` with the scene file `scene_json` (text) and `options`
    /// (an object: the overlay names as booleans — `velocity`, `acceleration`, `components`,
    /// `relative`, `centres`, `kennedy`, `arcs`, `labels`, `traces`; `autoplay`; `speed`
    /// (scene seconds per second); `step` (s per `step()`); `time` (start time); `dark`).
    /// A scene that does not load shows its problems in the widget; the constructor fails
    /// only when the page has no document.
    #[wasm_bindgen(constructor)]
    pub fn new(canvas: HtmlCanvasElement, scene_json: &str, options: JsValue) -> Result<Widget, JsValue> {
        let doc = web_sys::window().and_then(|w| w.document()).ok_or_else(|| js_err("no document"))?;
        let overlay: HtmlElement = doc.create_element("div")?.unchecked_into();
        overlay.set_class_name("rbkin-overlay");
        for (k, v) in [("position", "absolute"), ("pointer-events", "none"), ("overflow", "hidden")] {
            overlay.style().set_property(k, v)?;
        }
        let message: HtmlElement = doc.create_element("div")?.unchecked_into();
        message.set_class_name("rbkin-message");
        message.set_attribute("role", "alert")?;
        for (k, v) in [
            ("position", "absolute"), ("left", "8px"), ("right", "8px"), ("bottom", "8px"), ("display", "none"), ("padding", "6px 8px"),
            ("font", "13px/1.3 system-ui, sans-serif"), ("color", "#5d1010"), ("border", "1px solid #d9a0a0"), ("border-radius", "4px"),
            ("white-space", "pre-wrap"), ("max-height", "60%"), ("overflow", "auto"), ("text-shadow", "none"),
        ] {
            message.style().set_property(k, v)?;
        }
        overlay.append_child(&message)?;
        if let Some(parent) = canvas.parent_node() {
            if let Some(el) = parent.dyn_ref::<HtmlElement>() {
                let pos = web_sys::window().and_then(|w| w.get_computed_style(el).ok().flatten()).and_then(|s| s.get_property_value("position").ok());
                if pos.as_deref() == Some("static") || pos.as_deref() == Some("") {
                    el.style().set_property("position", "relative")?;
                }
            }
            parent.insert_before(&overlay, canvas.next_sibling().as_ref())?;
        }
        let _guard = Running::enter(&message);
        let mut inner = Inner {
            canvas: canvas.clone(),
            overlay,
            message: message.clone(),
            labels: Vec::new(),
            overlay_box: None,
            halo: "",
            scene: None,
            state: None,
            rebase: None,
            sim: None,
            sim_t0: 0.0,
            sim_model: None,
            opts: DrawOptions::default(),
            world: ([-1.0, -1.0], [1.0, 1.0]),
            fit_from: None,
            zoom: 1.0,
            pan: [0.0, 0.0],
            view: None,
            theme: if option_bool(&options, "dark").unwrap_or(false) { Theme::dark() } else { Theme::light() },
            playing: false,
            speed: option_f64(&options, "speed").unwrap_or(1.0),
            step: option_f64(&options, "step").unwrap_or(1.0 / 30.0),
            last_ts: None,
            gesture: None,
            pointers: Vec::new(),
            hover: None,
            selected: None,
            traces_on: false,
            traced: Vec::new(),
            gpu: None,
            gpu_error: None,
            frames: 0,
            dirty: true,
            destroyed: false,
            raf: None,
            listeners: Vec::new(),
            solve_ms: 0.0,
            frame_ms: VecDeque::new(),
            frame_solve_ms: VecDeque::new(),
        };
        if options.is_object() {
            for name in OVERLAYS {
                if let Some(b) = option_bool(&options, name) {
                    set_overlay(&mut inner, name, b);
                }
            }
        }
        // The GPU comes asynchronously; frames start drawing once it is there. Its adapter is
        // requested now, so the browser sets it up while the scene loads. Size the canvas
        // before the surface is made from it.
        let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
        canvas.set_width((canvas.client_width().max(1) as f64 * dpr).round() as u32);
        canvas.set_height((canvas.client_height().max(1) as f64 * dpr).round() as u32);
        let gpu = Gpu::start(canvas.clone());
        inner.load(scene_json);
        if let Some(t) = option_f64(&options, "time").filter(|t| *t != 0.0) {
            inner.advance_to(t);
        }
        inner.playing = option_bool(&options, "autoplay").unwrap_or(false) && inner.state.is_some();
        let _ = canvas.set_attribute("data-frames", "0");
        let _ = canvas.set_attribute("tabindex", "0");
        let _ = canvas.style().set_property("touch-action", "none");
        let inner = Rc::new(RefCell::new(inner));
        let widget = Widget { inner: inner.clone(), message: message.clone() };
        widget.listen()?;
        let weak = Rc::downgrade(&inner);
        let msg = message.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let r = gpu.await;
            let _guard = Running::enter(&msg);
            let Some(inner) = weak.upgrade() else { return };
            let Ok(mut i) = inner.try_borrow_mut() else { return };
            if i.destroyed {
                return;
            }
            match r {
                Ok(g) => {
                    let _ = i.canvas.set_attribute("data-backend", &g.backend);
                    let _ = i.canvas.set_attribute("data-samples", &g.samples().to_string());
                    i.gpu = Some(g);
                    i.dirty = true;
                }
                Err(e) => {
                    show(&i.message, &e, true);
                    let _ = i.canvas.set_attribute("data-gpu-error", &e);
                    i.gpu_error = Some(e);
                }
            }
        });
        start_loop(&inner);
        Ok(widget)
    }

    fn listen(&self) -> Result<(), JsValue> {
        let canvas: HtmlElement = self.inner.borrow().canvas.clone().unchecked_into();
        let add = |name: &'static str, f: Handler| -> Result<(), JsValue> {
            let weak = Rc::downgrade(&self.inner);
            let msg = self.message.clone();
            let cb = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
                let _guard = Running::enter(&msg);
                let Some(inner) = weak.upgrade() else { return };
                let Ok(mut i) = inner.try_borrow_mut() else { return };
                if !i.destroyed {
                    f(&mut i, &e);
                }
            });
            canvas.add_event_listener_with_callback(name, cb.as_ref().unchecked_ref())?;
            self.inner.borrow_mut().listeners.push((canvas.clone(), name, cb));
            Ok(())
        };
        add("pointerdown", typed(Inner::pointer_down))?;
        add("pointermove", typed(Inner::pointer_move))?;
        add("pointerup", typed(Inner::pointer_up))?;
        add("pointercancel", typed(Inner::pointer_up))?;
        add("pointerleave", Box::new(|i, _| i.pointer_leave()))?;
        add("keydown", typed(Inner::key))?;
        add("wheel", typed(Inner::wheel))?;
        add("dblclick", Box::new(|i, _| i.refit()))?;
        Ok(())
    }

    fn with<R>(&self, f: impl FnOnce(&mut Inner) -> R) -> Result<R, JsValue> {
        let _guard = Running::enter(&self.message);
        let mut i = self.inner.try_borrow_mut().map_err(|_| js_err("the widget is busy or broken"))?;
        if i.destroyed {
            return Err(js_err("the widget was destroyed"));
        }
        Ok(f(&mut i))
    }

    /// Replaces the scene (JSON text), keeping the overlays and the theme. A scene that does
    /// not load shows its problems in the widget and returns them as the error.
    pub fn set_scene(&self, scene_json: &str) -> Result<(), JsValue> {
        self.with(|i| {
            let _ = i.message.remove_attribute("data-fatal");
            i.load(scene_json);
            match i.state {
                Some(_) => Ok(()),
                None => Err(js_err(i.message.text_content().unwrap_or_default())),
            }
        })?
    }

    /// Plays the scene: driven scenes follow their drivers' motion, dynamic scenes are
    /// simulated (their events act on the way).
    pub fn play(&self) -> Result<(), JsValue> {
        self.with(|i| i.playing = i.state.is_some())
    }

    /// Pauses.
    pub fn pause(&self) -> Result<(), JsValue> {
        self.with(|i| i.playing = false)
    }

    /// True while playing.
    pub fn playing(&self) -> Result<bool, JsValue> {
        self.with(|i| i.playing)
    }

    /// Advances by one step (the `step` option, default 1/30 s) and pauses.
    pub fn step(&self) -> Result<(), JsValue> {
        self.with(|i| {
            i.playing = false;
            let t = i.state.as_ref().map_or(0.0, |s| s.t) + i.step;
            i.advance_to(t);
        })
    }

    /// Moves to time `t` (s): along the current assembly branch for a driven scene, by
    /// simulating (again from the start for an earlier time) for a dynamic one.
    pub fn set_time(&self, t: f64) -> Result<(), JsValue> {
        if !t.is_finite() {
            return Err(js_err("the time must be a finite number"));
        }
        self.with(|i| i.advance_to(t))
    }

    /// The current time, s.
    pub fn time(&self) -> Result<f64, JsValue> {
        self.with(|i| i.state.as_ref().map_or(0.0, |s| s.t))
    }

    /// The scene's duration (the time slider's range), s.
    pub fn duration(&self) -> Result<f64, JsValue> {
        self.with(|i| i.scene.as_ref().map_or(0.0, |s| s.model.duration))
    }

    /// True for a scene whose motion comes from forces (simulated).
    pub fn dynamic(&self) -> Result<bool, JsValue> {
        self.with(|i| i.dynamic())
    }

    /// Back to the drawn pose at t = 0 (drags forgotten, view fitted again).
    pub fn reset(&self) -> Result<(), JsValue> {
        self.with(|i| {
            i.playing = false;
            i.rebase = None;
            i.refit();
            i.opts.traces.iter_mut().for_each(Vec::clear);
            if let Some(sc) = i.scene.as_ref() {
                i.sim_model = Some(sc.model.clone());
                i.sim = None;
                i.sim_t0 = 0.0;
            }
            if i.dynamic() {
                i.sim_to(0.0);
                return;
            }
            let s = i.scene.as_ref().map(|sc| sc.initial_state());
            match s {
                Some(Ok(s)) => i.solved(s),
                Some(Err(e)) => i.warn(&e.to_string()),
                None => {}
            }
        })
    }

    /// The report of the current state as a JS object (the JSON of `rbkin analyze --json`),
    /// or `null` when there is none.
    pub fn report(&self) -> Result<JsValue, JsValue> {
        let text = self.with(|i| {
            let (Some(sc), Some(s)) = (i.scene.as_ref(), i.state.as_ref()) else { return Ok(None) };
            let r = match i.sim.as_mut() {
                // A running simulation knows its contact regimes and changed masses.
                Some(sim) => sim.with_dependent_mut(|m, k| {
                    let mut r = rbkin_core::report::build(m, &sc.structure, s);
                    r.warnings.clear();
                    if let Ok(kin) = rbkin_core::report::kinetics(m, s, k.kinetics()) {
                        r.kinetics = Some(kin);
                    }
                    r
                }),
                None => sc.report(s).map_err(js_err)?,
            };
            serde_json::to_string(&r).map(Some).map_err(js_err)
        })??;
        match text {
            Some(t) => js_sys::JSON::parse(&t),
            None => Ok(JsValue::NULL),
        }
    }

    /// Switches an overlay (`velocity`, `acceleration`, `components`, `relative`, `centres`,
    /// `kennedy`, `arcs`, `labels`, `traces`) on or off.
    pub fn set_overlay(&self, name: &str, on: bool) -> Result<(), JsValue> {
        self.with(|i| {
            if set_overlay(i, name, on) {
                i.dirty = true;
                Ok(())
            } else {
                Err(js_err(format!("unknown overlay `{name}` (one of {})", OVERLAYS.join(", "))))
            }
        })?
    }

    /// The overlays and whether each is on, as an object.
    pub fn overlays(&self) -> Result<JsValue, JsValue> {
        let on = self.with(|i| {
            let o = &i.opts;
            [o.velocity, o.acceleration, o.components, o.relative, o.centres, o.kennedy, o.arcs, o.labels, i.traces_on]
        })?;
        let obj = js_sys::Object::new();
        for (k, v) in OVERLAYS.into_iter().zip(on) {
            js_sys::Reflect::set(&obj, &k.into(), &v.into())?;
        }
        Ok(obj.into())
    }

    /// Draws only these vectors, labelled with their values (`v:B`, `a:B`, `vrel:D/B`,
    /// `arel:D/B`, `an:D/B`, `at:D/B`, `ic:BD`, `omega:BD`, `alpha:BD`); an empty list goes
    /// back to the overlays. Returns the entries that name nothing in this scene.
    pub fn set_highlight(&self, names: Vec<String>) -> Result<Vec<String>, JsValue> {
        self.with(|i| {
            let unknown = i.scene.as_ref().map(|s| rbkin_core::draw::unknown_highlights(&s.model, &names)).unwrap_or_default();
            i.opts.highlight = names;
            i.dirty = true;
            unknown
        })
    }

    /// Selects a point (`P` or `BODY.P`) or a body (`BODY`) for the readout; `""` clears.
    pub fn select(&self, name: &str) -> Result<(), JsValue> {
        self.with(|i| {
            if name.is_empty() {
                i.select(None);
                return Ok(());
            }
            let body = i.scene.as_ref().and_then(|s| s.model.body_id(name)).filter(|b| !b.is_ground());
            if let Some(b) = body {
                i.select(Some(Selection::Body(b)));
                return Ok(());
            }
            match i.find_point(name) {
                Some((at, name)) => {
                    i.select(Some(Selection::Point { at, name }));
                    Ok(())
                }
                None => Err(js_err(format!("no point or moving body `{name}`"))),
            }
        })?
    }

    /// The selection: `{ kind: "point", name: "BODY.P", body }`, `{ kind: "body", body }`,
    /// or `null`.
    pub fn selected(&self) -> Result<JsValue, JsValue> {
        self.with(|i| {
            let Some(sel) = i.selected.clone() else { return Ok(JsValue::NULL) };
            let Some(scene) = i.scene.as_ref() else { return Ok(JsValue::NULL) };
            let obj = js_sys::Object::new();
            match sel {
                Selection::Point { at, name } => {
                    js_sys::Reflect::set(&obj, &"kind".into(), &"point".into())?;
                    js_sys::Reflect::set(&obj, &"name".into(), &name.into())?;
                    js_sys::Reflect::set(&obj, &"body".into(), &scene.model.body(at.body).name.clone().into())?;
                }
                Selection::Body(b) => {
                    js_sys::Reflect::set(&obj, &"kind".into(), &"body".into())?;
                    js_sys::Reflect::set(&obj, &"body".into(), &scene.model.body(b).name.clone().into())?;
                }
            }
            Ok(obj.into())
        })?
    }

    /// Light or dark colours.
    pub fn set_dark(&self, dark: bool) -> Result<(), JsValue> {
        self.with(|i| {
            i.theme = if dark { Theme::dark() } else { Theme::light() };
            i.dirty = true;
        })
    }

    /// Drags the point `name` (`POINT` or `BODY.POINT`) toward the world point (x, y) in
    /// metres, as a pointer drag does; returns the distance left (0 when reachable).
    pub fn drag_point(&self, name: &str, x: f64, y: f64) -> Result<f64, JsValue> {
        if !x.is_finite() || !y.is_finite() {
            return Err(js_err("the drag target must be finite"));
        }
        self.with(|i| {
            let (p, _) = i.find_point(name).ok_or_else(|| js_err(format!("no point `{name}` on a moving body")))?;
            i.drag_to(p, [x, y]).map_err(js_err)
        })?
    }

    /// Ends a drag made with `drag_point` (a pointer drag ends by itself): a running
    /// simulation lets go of the point (its pulling spring is removed).
    pub fn end_drag(&self) -> Result<(), JsValue> {
        self.with(|i| i.release_dynamic())
    }

    /// Zoom factor of the view over the fitted one, and the pan (world m); `zoom(1, 0, 0)`
    /// fits the motion again.
    pub fn set_view(&self, zoom: f64, pan_x: f64, pan_y: f64) -> Result<(), JsValue> {
        self.with(|i| {
            if zoom.is_finite() && zoom > 0.0 && pan_x.is_finite() && pan_y.is_finite() {
                i.zoom = zoom.clamp(ZOOM.0, ZOOM.1);
                i.pan = [pan_x, pan_y];
                i.dirty = true;
            }
        })
    }

    /// `[zoom, pan_x, pan_y]`.
    pub fn view(&self) -> Result<Vec<f64>, JsValue> {
        self.with(|i| vec![i.zoom, i.pan[0], i.pan[1]])
    }

    /// World metres → CSS pixels relative to the canvas's content box.
    pub fn to_screen(&self, x: f64, y: f64) -> Result<Vec<f64>, JsValue> {
        self.with(|i| i.view.map(|v| v.to_css([x, y]).to_vec()).unwrap_or_default())
    }

    /// CSS pixels (canvas content box) → world metres.
    pub fn to_world(&self, x: f64, y: f64) -> Result<Vec<f64>, JsValue> {
        self.with(|i| i.view.map(|v| v.to_world([x, y]).to_vec()).unwrap_or_default())
    }

    /// Frames drawn so far.
    pub fn frames(&self) -> Result<u32, JsValue> {
        self.with(|i| i.frames)
    }

    /// Milliseconds of solve + draw of each drawn frame (the last 4096), oldest first.
    pub fn frame_times(&self) -> Result<Vec<f64>, JsValue> {
        self.with(|i| i.frame_ms.iter().copied().collect())
    }

    /// Milliseconds from the start of the GPU set-up (in `new`) to the adapter, the device and
    /// the pipeline; empty until the GPU is there.
    pub fn gpu_setup_times(&self) -> Result<Vec<f64>, JsValue> {
        self.with(|i| i.gpu.as_ref().map_or(Vec::new(), |g| g.setup_ms.to_vec()))
    }

    /// The solving part of each of `frame_times()` (the rest is tessellation and drawing).
    pub fn frame_solve_times(&self) -> Result<Vec<f64>, JsValue> {
        self.with(|i| i.frame_solve_ms.iter().copied().collect())
    }

    /// Forgets the frame times.
    pub fn clear_frame_times(&self) -> Result<(), JsValue> {
        self.with(|i| {
            i.frame_ms.clear();
            i.frame_solve_ms.clear();
        })
    }

    /// For the browser tests only: panics inside this widget's code, as a bug would, so that
    /// they can check that the panic shows in this widget and the page's other widgets go on.
    /// The widget is broken afterwards.
    #[wasm_bindgen(js_name = "__panicForTest")]
    pub fn panic_for_test(&self) -> Result<(), JsValue> {
        self.with(|_| panic!("a panic requested by the test hook"))
    }

    /// The message shown in the widget, if any (a load error, a solver stop).
    pub fn message(&self) -> Option<String> {
        let t = self.message.text_content().unwrap_or_default();
        (!t.is_empty()).then_some(t)
    }

    /// The wgpu backend drawing this widget (`BrowserWebGpu` or `Gl`), once the GPU is ready.
    pub fn backend(&self) -> Result<Option<String>, JsValue> {
        self.with(|i| i.gpu.as_ref().map(|g| g.backend.clone()))
    }

    /// Removes the widget: stops its frame loop and listeners, removes its overlay and
    /// releases its GPU resources. The canvas stays.
    pub fn destroy(&self) -> Result<(), JsValue> {
        self.with(|i| i.teardown())
    }
}

impl Drop for Widget {
    fn drop(&mut self) {
        if let Ok(mut i) = self.inner.try_borrow_mut() {
            if !i.destroyed {
                i.teardown();
            }
        }
    }
}

type Frame = Rc<RefCell<Option<Closure<dyn FnMut(f64)>>>>;

fn start_loop(inner: &Rc<RefCell<Inner>>) {
    let cb: Frame = Rc::new(RefCell::new(None));
    let cb2 = cb.clone();
    let weak: Weak<RefCell<Inner>> = Rc::downgrade(inner);
    let msg = inner.borrow().message.clone();
    *cb.borrow_mut() = Some(Closure::new(move |ts: f64| {
        let _guard = Running::enter(&msg);
        let Some(inner) = weak.upgrade() else {
            cb2.borrow_mut().take();
            return;
        };
        let Ok(mut i) = inner.try_borrow_mut() else { return };
        if i.destroyed {
            drop(i);
            cb2.borrow_mut().take();
            return;
        }
        i.frame(ts);
        if let (Some(w), Some(f)) = (web_sys::window(), cb2.borrow().as_ref()) {
            i.raf = w.request_animation_frame(f.as_ref().unchecked_ref()).ok();
        }
    }));
    let id = match (web_sys::window(), cb.borrow().as_ref()) {
        (Some(w), Some(f)) => w.request_animation_frame(f.as_ref().unchecked_ref()).ok(),
        _ => None,
    };
    inner.borrow_mut().raf = id;
}
