//! The wasm-bindgen `Widget`: one mechanism on one canvas, and the page's side of it — the
//! canvas and its GPU surface, the camera (fit, zoom, pan), the DOM labels and message, and
//! pointer and keyboard input. The mechanism itself (scene, state, drags, simulation) is
//! [`crate::live::Live`], the options [`crate::options::WidgetOptions`]. Everything a widget
//! owns hangs off its `Rc<RefCell<Inner>>` (no global state but the panic router,
//! `panic.rs`); the frame loop and the pointer listeners hold only a `Weak` to it, so
//! `destroy()` (or dropping the JS object) ends them.

use crate::camera::{Camera, ZOOM};
use crate::gpu::Gpu;
use crate::live::{Live, Moved};
use crate::options::WidgetOptions;
use crate::panic::{show, Running};
use crate::tess::{tessellate, Theme, View};
use rbkin_core::draw::{build, DrawOptions, Prim, Style};
use rbkin_core::math::Vec2;
use rbkin_core::model::{BodyId, PointRef};
use rbkin_core::overlay::{Overlay, OVERLAYS};
use rbkin_core::State;
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::{Rc, Weak};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, HtmlElement, KeyboardEvent, PointerEvent, WheelEvent};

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
    /// The mechanism: scene, state, drags and the running simulation.
    live: Live,
    opts: DrawOptions,
    /// What the view fits (the mechanism over its motion), zoomed and panned.
    camera: Camera,
    /// The state the motion is sampled from once the first frame is drawn.
    fit_from: Option<State>,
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
    /// The part of each drawn frame spent in the browser's GPU calls (`Gpu::browser_ms`).
    frame_browser_ms: VecDeque<f64>,
    /// A time the simulation is still on its way to: a jump (the slider, a key, `setTime`)
    /// that needs more than one frame's work goes on over the next frames.
    pending: Option<f64>,
    /// The message area shows the progress of `pending` (cleared when it arrives).
    progress_shown: bool,
}

/// Most milliseconds of simulation one frame (or one call) does before it lets the page
/// draw and take input; the rest follows in the next frames.
const FRAME_WORK_MS: f64 = 40.0;

/// Milliseconds on the page's clock (`performance.now()`).
pub(crate) fn now_ms() -> f64 {
    web_sys::window().and_then(|w| w.performance()).map_or(0.0, |p| p.now())
}

impl Inner {
    fn dynamic(&self) -> bool {
        self.live.dynamic()
    }

    fn notify(&self) {
        let init = web_sys::CustomEventInit::new();
        let t = self.live.state.as_ref().map_or(0.0, |s| s.t);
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
        self.live.state = Some(s);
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
        self.end_progress();
        self.fit_from = None;
        self.playing = false;
        self.gesture = None;
        self.hover = None;
        self.selected = None;
        self.traced.clear();
        self.opts.traces.clear();
        self.camera.refit();
        show(&self.message, "", false);
        let (live, first) = Live::load(text);
        self.live = live;
        match first {
            Ok(s) => {
                // The first frame fits the drawn pose; the view is widened to the whole
                // motion right after it (sampling the motion costs 30–200 ms).
                if let Some(scene) = self.live.scene.as_ref() {
                    let (lo, hi) = scene.model.extent(&s.frames(scene.model.bodies.len()));
                    self.camera.world = ([lo.x, lo.y], [hi.x, hi.y]);
                }
                self.fit_from = Some(s.clone());
                self.solved(s);
            }
            Err(e) => show(&self.message, &e.to_string(), true),
        }
        self.dirty = true;
    }

    /// Shows where moving in time led, or why it stopped.
    fn moved(&mut self, r: Result<Option<Moved>, String>) {
        match r {
            Ok(Some(m)) => {
                if m.stopped {
                    self.playing = false;
                }
                self.solved(m.state);
            }
            Ok(None) => {}
            Err(e) => self.warn(&format!("stopped: {e}")),
        }
    }

    /// Moves to time `t`, within one frame's work: a simulation that needs more pauses on
    /// the way and goes on in the next frames (when paused), showing how far it has come;
    /// while playing, it just runs slower than real time.
    fn advance_to(&mut self, t: f64) {
        let t0 = now_ms();
        let mut keep_going = || now_ms() - t0 < FRAME_WORK_MS;
        let r = self.live.advance_within(t, &mut keep_going);
        let going_on = matches!(&r, Ok(Some(m)) if !m.reached) && !self.playing;
        self.pending = None;
        if !going_on {
            self.end_progress();
        }
        // A solved state clears the message area (a warning it showed is over): the
        // progress is written after it.
        self.moved(r);
        if going_on {
            self.pending = Some(t);
            let reached = self.live.state.as_ref().map_or(0.0, |s| s.t);
            show(&self.message, &format!("simulating to t = {t:.2} s … {reached:.2} s so far"), false);
            self.progress_shown = true;
            let _ = self.canvas.set_attribute("data-pending", &format!("{t}"));
        }
        self.solve_ms += now_ms() - t0;
    }

    /// Clears the progress of a jump that arrived or was given up (a drag, a new scene).
    fn end_progress(&mut self) {
        self.pending = None;
        if self.progress_shown {
            self.progress_shown = false;
            show(&self.message, "", false);
            let _ = self.canvas.remove_attribute("data-pending");
        }
    }

    fn drag_to(&mut self, p: PointRef, target: [f64; 2]) -> Result<f64, String> {
        self.end_progress();
        let t0 = now_ms();
        let r = self.live.drag(p, target, self.playing);
        self.solve_ms += now_ms() - t0;
        let d = r?;
        match d.solved {
            Some(s) => self.solved(s),
            None => self.dirty = true,
        }
        Ok(d.distance)
    }

    /// Ends a pull: the simulation goes on from the current state without the spring.
    fn release_dynamic(&mut self) {
        match self.live.release(self.playing) {
            Ok(true) => self.dirty = true,
            Ok(false) => {}
            Err(e) => self.warn(&format!("stopped: {e}")),
        }
    }

    /// The named point nearest to CSS point `c`, within `radius` px.
    fn pick(&self, c: [f64; 2], radius: f64) -> Option<(PointRef, String)> {
        let view = self.view?;
        self.live.pick(|w| view.to_css([w.x, w.y]), c, radius)
    }

    /// The moving body whose outline passes within `radius` px of `c`.
    fn pick_body(&self, c: [f64; 2], radius: f64) -> Option<BodyId> {
        let view = self.view?;
        self.live.pick_body(|w| view.to_css([w.x, w.y]), c, radius)
    }

    fn find_point(&self, name: &str) -> Option<(PointRef, String)> {
        self.live.find_point(name)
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
        self.camera.refit();
        self.dirty = true;
    }

    fn current_view(&self, css: [f64; 2], dpr: f64) -> View {
        self.camera.view(css, dpr)
    }

    /// Zooms by `factor` keeping the world point under CSS point `c` in place.
    fn zoom_at(&mut self, c: [f64; 2], factor: f64) {
        let Some(v) = self.view else { return };
        self.camera.zoom_at(&v, c, factor);
        self.dirty = true;
    }

    fn frame(&mut self, ts: f64) {
        match self.pending {
            Some(t) if !self.playing => self.advance_to(t),
            Some(_) => self.end_progress(),
            None => {}
        }
        if let Some(last) = self.last_ts {
            let dragging = matches!(self.gesture, Some(Gesture::Point { .. }));
            if self.playing && (!dragging || self.dynamic()) {
                let dt = ((ts - last) / 1000.0).clamp(0.0, 0.1) * self.speed;
                let t = self.live.state.as_ref().map_or(0.0, |s| s.t) + dt;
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
        // The joints drawn are those that hold now (an event may have added or removed some).
        let held = self.live.holding_model();
        let (Some(scene), Some(state)) = (self.live.scene.as_ref(), self.live.state.as_ref()) else { return };
        let Some(gpu) = self.gpu.as_mut() else { return };
        gpu.resize(w, h);
        let mut list = build(held.as_ref().unwrap_or(&scene.model), state, &self.opts);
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
        if let Some(world) = self.fit_from.take().and_then(|s0| self.live.motion_box(&s0)) {
            self.camera.world = world;
            self.dirty = true;
        }
        let ms = self.solve_ms + (now_ms() - t0);
        if self.frame_ms.len() >= 4096 {
            self.frame_ms.pop_front();
            self.frame_solve_ms.pop_front();
            self.frame_browser_ms.pop_front();
        }
        self.frame_ms.push_back(ms);
        self.frame_solve_ms.push_back(self.solve_ms);
        self.frame_browser_ms.push_back(self.gpu.as_ref().map_or(0.0, |g| g.browser_ms));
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
            for (k, v) in [
                ("position", "absolute"),
                ("transform", "translate(0,-100%)"),
                ("font", "13px/1.1 system-ui, sans-serif"),
                ("white-space", "nowrap"),
                ("user-select", "none"),
            ] {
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
        self.live = Live::default();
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
            self.gesture = Some(Gesture::Pinch { a: a.0, b: b.0, dist: (a.1[0] - b.1[0]).hypot(a.1[1] - b.1[1]).max(1.0), zoom: self.camera.zoom });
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
                    self.camera.pan_by(&v, center, dx, dy);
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
                    self.zoom_at(mid, target / self.camera.zoom);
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
        let focused = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.active_element())
            .is_some_and(|a| &a == self.canvas.unchecked_ref::<web_sys::Element>());
        if we.ctrl_key() || we.meta_key() || focused {
            we.prevent_default();
            let f = (-we.delta_y() * 0.0015).exp().clamp(0.5, 2.0);
            self.zoom_at([we.offset_x() as f64, we.offset_y() as f64], f);
        }
    }

    fn key(&mut self, e: &KeyboardEvent) {
        let key = e.key();
        let t = self.live.state.as_ref().map_or(0.0, |s| s.t);
        let mut handled = true;
        match key.as_str() {
            "ArrowRight" | "ArrowUp" | "ArrowLeft" | "ArrowDown" if e.shift_key() => {
                // Shift + arrows move the selected point (1 % of the view per press).
                let sel = match &self.selected {
                    Some(Selection::Point { at, .. }) => Some(*at),
                    _ => None,
                };
                if let (Some(p), Some(s), Some(v)) = (sel, self.live.state.as_ref(), self.view) {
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

fn set_overlay(i: &mut Inner, o: Overlay, on: bool) {
    match i.opts.overlay_mut(o) {
        Some(slot) => *slot = on,
        None => {
            i.traces_on = on;
            if !on {
                i.opts.traces.iter_mut().for_each(Vec::clear);
            }
        }
    }
}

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
        let options = if options.is_undefined() || options.is_null() {
            WidgetOptions::default()
        } else {
            let text = js_sys::JSON::stringify(&options).map(String::from).unwrap_or_default();
            WidgetOptions::from_json(&text).map_err(js_err)?
        };
        let overlay: HtmlElement = doc.create_element("div")?.unchecked_into();
        overlay.set_class_name("rbkin-overlay");
        for (k, v) in [("position", "absolute"), ("pointer-events", "none"), ("overflow", "hidden")] {
            overlay.style().set_property(k, v)?;
        }
        let message: HtmlElement = doc.create_element("div")?.unchecked_into();
        message.set_class_name("rbkin-message");
        message.set_attribute("role", "alert")?;
        for (k, v) in [
            ("position", "absolute"),
            ("left", "8px"),
            ("right", "8px"),
            ("bottom", "8px"),
            ("display", "none"),
            ("padding", "6px 8px"),
            ("font", "13px/1.3 system-ui, sans-serif"),
            ("color", "#5d1010"),
            ("border", "1px solid #d9a0a0"),
            ("border-radius", "4px"),
            ("white-space", "pre-wrap"),
            ("max-height", "60%"),
            ("overflow", "auto"),
            ("text-shadow", "none"),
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
            live: Live::default(),
            opts: DrawOptions::default(),
            camera: Camera::default(),
            fit_from: None,
            view: None,
            theme: if options.dark { Theme::dark() } else { Theme::light() },
            playing: false,
            speed: options.speed.unwrap_or(1.0),
            step: options.step.unwrap_or(1.0 / 30.0),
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
            frame_browser_ms: VecDeque::new(),
            pending: None,
            progress_shown: false,
        };
        for (o, on) in options.overlay_switches().map_err(js_err)? {
            set_overlay(&mut inner, o, on);
        }
        // The GPU comes asynchronously; frames start drawing once it is there. Its adapter is
        // requested now, so the browser sets it up while the scene loads. Size the canvas
        // before the surface is made from it.
        let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
        canvas.set_width((canvas.client_width().max(1) as f64 * dpr).round() as u32);
        canvas.set_height((canvas.client_height().max(1) as f64 * dpr).round() as u32);
        let gpu = Gpu::start(canvas.clone());
        inner.load(scene_json);
        if options.time != 0.0 {
            inner.advance_to(options.time);
        }
        inner.playing = options.autoplay && inner.live.state.is_some();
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
            match i.live.state {
                Some(_) => Ok(()),
                None => Err(js_err(i.message.text_content().unwrap_or_default())),
            }
        })?
    }

    /// Plays the scene: driven scenes follow their drivers' motion, dynamic scenes are
    /// simulated (their events act on the way).
    pub fn play(&self) -> Result<(), JsValue> {
        self.with(|i| i.playing = i.live.state.is_some())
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
            let t = i.live.state.as_ref().map_or(0.0, |s| s.t) + i.step;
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
        self.with(|i| i.live.state.as_ref().map_or(0.0, |s| s.t))
    }

    /// The scene's duration (the time slider's range), s.
    pub fn duration(&self) -> Result<f64, JsValue> {
        self.with(|i| i.live.scene.as_ref().map_or(0.0, |s| s.model.duration))
    }

    /// True for a scene whose motion comes from forces (simulated).
    pub fn dynamic(&self) -> Result<bool, JsValue> {
        self.with(|i| i.dynamic())
    }

    /// Back to the drawn pose at t = 0 (drags forgotten, view fitted again).
    pub fn reset(&self) -> Result<(), JsValue> {
        self.with(|i| {
            i.playing = false;
            i.refit();
            i.opts.traces.iter_mut().for_each(Vec::clear);
            i.end_progress();
            let r = i.live.reset();
            i.moved(r);
        })
    }

    /// The report of the current state as a JS object (the JSON of `rbkin analyze --json`),
    /// or `null` when there is none.
    pub fn report(&self) -> Result<JsValue, JsValue> {
        let text = self.with(|i| match i.live.report().map_err(js_err)? {
            Some(r) => serde_json::to_string(&r).map(Some).map_err(js_err),
            None => Ok(None),
        })??;
        match text {
            Some(t) => js_sys::JSON::parse(&t),
            None => Ok(JsValue::NULL),
        }
    }

    /// Switches an overlay (`velocity`, `acceleration`, `components`, `relative`, `centres`,
    /// `kennedy`, `arcs`, `labels`, `traces`) on or off.
    pub fn set_overlay(&self, name: &str, on: bool) -> Result<(), JsValue> {
        self.with(|i| match Overlay::parse(name) {
            Some(o) => {
                set_overlay(i, o, on);
                i.dirty = true;
                Ok(())
            }
            None => {
                let known: Vec<&str> = OVERLAYS.iter().map(|o| o.name).collect();
                Err(js_err(format!("unknown overlay `{name}` (one of {})", known.join(", "))))
            }
        })?
    }

    /// The overlays and whether each is on, as an object.
    pub fn overlays(&self) -> Result<JsValue, JsValue> {
        let on = self.with(|i| OVERLAYS.map(|o| (o.name, i.opts.overlay(o.overlay).unwrap_or(i.traces_on))))?;
        let obj = js_sys::Object::new();
        for (k, v) in on {
            js_sys::Reflect::set(&obj, &k.into(), &v.into())?;
        }
        Ok(obj.into())
    }

    /// Draws only these vectors, labelled with their values (`v:B`, `a:B`, `vrel:D/B`,
    /// `arel:D/B`, `an:D/B`, `at:D/B`, `ic:BD`, `omega:BD`, `alpha:BD`); an empty list goes
    /// back to the overlays. Returns the entries that name nothing in this scene.
    pub fn set_highlight(&self, names: Vec<String>) -> Result<Vec<String>, JsValue> {
        self.with(|i| {
            let unknown = i.live.scene.as_ref().map(|s| rbkin_core::draw::unknown_highlights(&s.model, &names)).unwrap_or_default();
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
            let body = i.live.scene.as_ref().and_then(|s| s.model.body_id(name)).filter(|b| !b.is_ground());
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
            let Some(scene) = i.live.scene.as_ref() else { return Ok(JsValue::NULL) };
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
                i.camera.set(zoom, [pan_x, pan_y]);
                i.dirty = true;
            }
        })
    }

    /// `[zoom, pan_x, pan_y]`.
    pub fn view(&self) -> Result<Vec<f64>, JsValue> {
        self.with(|i| vec![i.camera.zoom, i.camera.pan[0], i.camera.pan[1]])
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

    /// The part of each of `frame_times()` spent in the browser's GPU calls (acquiring the
    /// canvas texture, submit, present): what is left is the widget's own work (solve,
    /// draw list, tessellation, vertex upload and encoding).
    pub fn frame_browser_times(&self) -> Result<Vec<f64>, JsValue> {
        self.with(|i| i.frame_browser_ms.iter().copied().collect())
    }

    /// Forgets the frame times.
    pub fn clear_frame_times(&self) -> Result<(), JsValue> {
        self.with(|i| {
            i.frame_ms.clear();
            i.frame_solve_ms.clear();
            i.frame_browser_ms.clear();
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
