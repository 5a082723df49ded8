//! The wasm-bindgen `Widget`: one mechanism on one canvas. Everything a widget owns hangs off
//! its `Rc<RefCell<Inner>>` (no global state but the panic router below); the frame loop and
//! the pointer listeners hold only a `Weak` to it, so `destroy()` (or dropping the JS object)
//! ends them.

use crate::gpu::Gpu;
use crate::tess::{tessellate, Theme, View};
use rbkin_core::draw::{build, DrawOptions};
use rbkin_core::model::PointRef;
use rbkin_core::{Kinematics, Scene, SolveOptions, State};
use std::cell::RefCell;
use std::rc::{Rc, Weak};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, HtmlElement, PointerEvent};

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
            let text = format!("rbkin: internal error: {info}");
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

struct Inner {
    canvas: HtmlCanvasElement,
    overlay: HtmlElement,
    message: HtmlElement,
    labels: Vec<HtmlElement>,
    scene: Option<Scene>,
    state: Option<State>,
    /// The pose and time the drivers were last rebased to (after a drag).
    rebase: Option<(Vec<f64>, f64)>,
    opts: DrawOptions,
    /// The world box the view fits (the drawn pose's).
    world: ([f64; 2], [f64; 2]),
    view: Option<View>,
    theme: Theme,
    playing: bool,
    speed: f64,
    step: f64,
    last_ts: Option<f64>,
    drag: Option<(i32, PointRef)>,
    gpu: Option<Gpu>,
    gpu_error: Option<String>,
    frames: u32,
    dirty: bool,
    destroyed: bool,
    raf: Option<i32>,
    listeners: Vec<Listener>,
}

impl Inner {
    fn kin<'a>(&self, scene: &'a Scene) -> Result<Kinematics<'a>, String> {
        let mut k = Kinematics::new(&scene.model, SolveOptions::default());
        if let Some((q, t)) = &self.rebase {
            k.rebase_drivers(q, *t).map_err(|e| e.to_string())?;
        }
        Ok(k)
    }

    fn notify(&self) {
        let init = web_sys::CustomEventInit::new();
        let t = self.state.as_ref().map_or(0.0, |s| s.t);
        init.set_detail(&JsValue::from_f64(t));
        if let Ok(ev) = web_sys::CustomEvent::new_with_event_init_dict("rbkin-change", &init) {
            let _ = self.canvas.dispatch_event(&ev);
        }
    }

    fn solved(&mut self, s: State) {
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

    fn advance_to(&mut self, t: f64) {
        let Some(scene) = self.scene.as_ref() else { return };
        let Some(s) = self.state.clone() else { return };
        if scene.is_dynamic() {
            self.warn("playing a simulated scene is not supported yet; drag to set its pose");
            return;
        }
        let r = self.kin(scene).and_then(|mut k| k.advance(&s, t).map_err(|e| e.to_string()));
        match r {
            Ok(ns) => self.solved(ns),
            Err(e) => self.warn(&format!("stopped: {e}")),
        }
    }

    fn drag_to(&mut self, p: PointRef, target: [f64; 2]) -> Result<f64, String> {
        let scene = self.scene.as_ref().ok_or("no scene")?;
        let s = self.state.clone().ok_or("no solved state")?;
        let mut k = self.kin(scene)?;
        let d = k.drag(&s.q, s.t, p, rbkin_core::math::Vec2::new(target[0], target[1])).map_err(|e| e.to_string())?;
        k.rebase_drivers(&d.q, s.t).map_err(|e| e.to_string())?;
        let ns = k.solve_at(d.q.clone(), &s.qd, s.t).map_err(|e| e.to_string())?;
        self.rebase = Some((d.q, s.t));
        self.solved(ns);
        Ok(d.distance)
    }

    /// The named point of a moving body nearest to the CSS pixel `c`, within `radius` px.
    fn pick(&self, c: [f64; 2], radius: f64) -> Option<PointRef> {
        let (scene, s, view) = (self.scene.as_ref()?, self.state.as_ref()?, self.view.as_ref()?);
        let mut best: Option<(f64, PointRef)> = None;
        for (id, b) in scene.model.moving_bodies() {
            let f = s.frame(id);
            for p in &b.points {
                let w = f.pos(p.local);
                let sc = view.to_css([w.x, w.y]);
                let d = (sc[0] - c[0]).hypot(sc[1] - c[1]);
                if d <= radius && best.as_ref().is_none_or(|(bd, _)| d < *bd) {
                    best = Some((d, PointRef { body: id, local: p.local }));
                }
            }
        }
        best.map(|b| b.1)
    }

    fn find_point(&self, name: &str) -> Option<PointRef> {
        let scene = self.scene.as_ref()?;
        let (body, point) = name.split_once('.').map_or((None, name), |(b, p)| (Some(b), p));
        scene.model.moving_bodies().find_map(|(id, b)| {
            if body.is_some_and(|n| n != b.name) {
                return None;
            }
            b.points.iter().find(|p| p.name == point).map(|p| PointRef { body: id, local: p.local })
        })
    }

    fn frame(&mut self, ts: f64) {
        if let Some(last) = self.last_ts {
            if self.playing && self.drag.is_none() {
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
        let css = [self.canvas.client_width().max(1) as f64, self.canvas.client_height().max(1) as f64];
        let view = View::fit(self.world.0, self.world.1, css, dpr, 0.12);
        if self.view != Some(view) {
            self.view = Some(view);
            self.dirty = true;
        }
        if !self.dirty {
            return;
        }
        let [w, h] = view.device();
        if self.canvas.width() != w || self.canvas.height() != h {
            self.canvas.set_width(w);
            self.canvas.set_height(h);
        }
        let (Some(scene), Some(state)) = (self.scene.as_ref(), self.state.as_ref()) else { return };
        let Some(gpu) = self.gpu.as_mut() else { return };
        gpu.resize(w, h);
        let list = build(&scene.model, state, &self.opts);
        let mesh = tessellate(&list, &view, &self.theme, gpu.linear());
        if let Err(e) = gpu.draw(&mesh, self.theme.background) {
            show(&self.message, &e, false);
            return;
        }
        self.place_labels(&mesh.labels);
        self.place_overlay();
        self.dirty = false;
        self.frames += 1;
        let _ = self.canvas.set_attribute("data-frames", &self.frames.to_string());
    }

    /// Keeps the overlay exactly over the canvas's content box.
    fn place_overlay(&self) {
        let st = self.overlay.style();
        let c: &HtmlElement = self.canvas.unchecked_ref();
        let _ = st.set_property("left", &format!("{}px", c.offset_left() + c.client_left()));
        let _ = st.set_property("top", &format!("{}px", c.offset_top() + c.client_top()));
        let _ = st.set_property("width", &format!("{}px", c.client_width()));
        let _ = st.set_property("height", &format!("{}px", c.client_height()));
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
            self.labels.push(el);
        }
        for (k, el) in self.labels.iter().enumerate() {
            let st = el.style();
            match labels.get(k) {
                Some(l) => {
                    if el.text_content().as_deref() != Some(l.text.as_str()) {
                        el.set_text_content(Some(&l.text));
                    }
                    let _ = st.set_property("display", "block");
                    let _ = st.set_property("left", &format!("{:.1}px", l.x));
                    let _ = st.set_property("top", &format!("{:.1}px", l.y));
                    let _ = st.set_property("color", &self.theme.label_css(l.style));
                }
                None => {
                    let _ = st.set_property("display", "none");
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
        self.scene = None;
        self.state = None;
    }
}

fn option_bool(opts: &JsValue, key: &str) -> Option<bool> {
    js_sys::Reflect::get(opts, &JsValue::from_str(key)).ok().and_then(|v| v.as_bool())
}

fn option_f64(opts: &JsValue, key: &str) -> Option<f64> {
    js_sys::Reflect::get(opts, &JsValue::from_str(key)).ok().and_then(|v| v.as_f64())
}

fn set_overlay(o: &mut DrawOptions, name: &str, on: bool) -> bool {
    let slot = match name {
        "velocity" => &mut o.velocity,
        "acceleration" => &mut o.acceleration,
        "components" => &mut o.components,
        "relative" => &mut o.relative,
        "centres" | "centers" => &mut o.centres,
        "kennedy" => &mut o.kennedy,
        "arcs" => &mut o.arcs,
        "labels" => &mut o.labels,
        _ => return false,
    };
    *slot = on;
    true
}

const OVERLAYS: [&str; 8] = ["velocity", "acceleration", "components", "relative", "centres", "kennedy", "arcs", "labels"];

/// One interactive mechanism figure on a canvas.
#[wasm_bindgen]
pub struct Widget {
    inner: Rc<RefCell<Inner>>,
    message: HtmlElement,
}

#[wasm_bindgen]
impl Widget {
    /// Mounts a widget on `canvas` with the scene file `scene_json` (text) and `options`
    /// (an object: `velocity`, `acceleration`, `components`, `relative`, `centres`,
    /// `kennedy`, `arcs`, `labels` booleans; `autoplay`; `speed` (scene seconds per second);
    /// `step` (s per `step()`)). A scene that does not load shows its problems in the widget;
    /// the constructor fails only when the page has no document.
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
        for (k, v) in [
            ("position", "absolute"), ("left", "8px"), ("right", "8px"), ("bottom", "8px"), ("display", "none"), ("padding", "6px 8px"),
            ("font", "13px/1.3 system-ui, sans-serif"), ("color", "#5d1010"), ("border", "1px solid #d9a0a0"), ("border-radius", "4px"),
            ("white-space", "pre-wrap"), ("max-height", "60%"), ("overflow", "auto"),
        ] {
            message.style().set_property(k, v)?;
        }
        overlay.append_child(&message)?;
        if let Some(parent) = canvas.parent_element() {
            let parent: HtmlElement = parent.unchecked_into();
            let pos = web_sys::window().and_then(|w| w.get_computed_style(&parent).ok().flatten()).and_then(|s| s.get_property_value("position").ok());
            if pos.as_deref() == Some("static") || pos.as_deref() == Some("") {
                parent.style().set_property("position", "relative")?;
            }
            parent.insert_before(&overlay, canvas.next_sibling().as_ref())?;
        }
        let _guard = Running::enter(&message);
        let mut opts = DrawOptions::default();
        if !options.is_undefined() && !options.is_null() {
            for name in OVERLAYS {
                if let Some(b) = option_bool(&options, name) {
                    set_overlay(&mut opts, name, b);
                }
            }
        }
        let mut inner = Inner {
            canvas: canvas.clone(),
            overlay,
            message: message.clone(),
            labels: Vec::new(),
            scene: None,
            state: None,
            rebase: None,
            opts,
            world: ([-1.0, -1.0], [1.0, 1.0]),
            view: None,
            theme: Theme::default(),
            playing: option_bool(&options, "autoplay").unwrap_or(false),
            speed: option_f64(&options, "speed").unwrap_or(1.0),
            step: option_f64(&options, "step").unwrap_or(1.0 / 30.0),
            last_ts: None,
            drag: None,
            gpu: None,
            gpu_error: None,
            frames: 0,
            dirty: true,
            destroyed: false,
            raf: None,
            listeners: Vec::new(),
        };
        match rbkin_core::load(scene_json) {
            Ok(scene) => match scene.initial_state() {
                Ok(s) => {
                    let list = build(&scene.model, &s, &DrawOptions { labels: false, ..Default::default() });
                    inner.world = (list.min, list.max);
                    inner.state = Some(s);
                    inner.scene = Some(scene);
                }
                Err(e) => {
                    show(&message, &format!("the scene does not assemble: {e}"), true);
                    inner.scene = Some(scene);
                }
            },
            Err(e) => show(&message, &format!("the scene does not load:\n{e}"), true),
        }
        let _ = canvas.set_attribute("data-frames", "0");
        let _ = canvas.set_attribute("tabindex", "0");
        let _ = canvas.style().set_property("touch-action", "none");
        let inner = Rc::new(RefCell::new(inner));
        let widget = Widget { inner: inner.clone(), message: message.clone() };
        widget.listen()?;
        // The GPU comes asynchronously; frames start drawing once it is there.
        let weak = Rc::downgrade(&inner);
        let msg = message.clone();
        // Size the canvas before the surface is made from it.
        let dpr = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
        canvas.set_width((canvas.client_width().max(1) as f64 * dpr).round() as u32);
        canvas.set_height((canvas.client_height().max(1) as f64 * dpr).round() as u32);
        wasm_bindgen_futures::spawn_local(async move {
            let r = Gpu::new(canvas).await;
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
                    i.gpu_error = Some(e);
                }
            }
        });
        start_loop(&inner);
        Ok(widget)
    }

    fn listen(&self) -> Result<(), JsValue> {
        let canvas: HtmlElement = self.inner.borrow().canvas.clone().unchecked_into();
        let add = |name: &'static str, f: fn(&mut Inner, &PointerEvent)| -> Result<(), JsValue> {
            let weak = Rc::downgrade(&self.inner);
            let msg = self.message.clone();
            let cb = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
                let _guard = Running::enter(&msg);
                let (Some(inner), Some(pe)) = (weak.upgrade(), e.dyn_ref::<PointerEvent>()) else { return };
                let Ok(mut i) = inner.try_borrow_mut() else { return };
                f(&mut i, pe);
            });
            canvas.add_event_listener_with_callback(name, cb.as_ref().unchecked_ref())?;
            self.inner.borrow_mut().listeners.push((canvas.clone(), name, cb));
            Ok(())
        };
        add("pointerdown", |i, e| {
            let c = [e.offset_x() as f64, e.offset_y() as f64];
            if let Some(p) = i.pick(c, 24.0) {
                i.drag = Some((e.pointer_id(), p));
                let _ = i.canvas.set_pointer_capture(e.pointer_id());
                let _ = i.canvas.set_attribute("data-dragging", "1");
                e.prevent_default();
            }
        })?;
        add("pointermove", |i, e| {
            let Some((id, p)) = i.drag else { return };
            if id != e.pointer_id() {
                return;
            }
            let Some(view) = i.view else { return };
            let target = view.to_world([e.offset_x() as f64, e.offset_y() as f64]);
            if let Err(err) = i.drag_to(p, target) {
                show(&i.message, &format!("drag: {err}"), false);
            }
        })?;
        let end: fn(&mut Inner, &PointerEvent) = |i, e| {
            if i.drag.is_some_and(|(id, _)| id == e.pointer_id()) {
                i.drag = None;
                let _ = i.canvas.release_pointer_capture(e.pointer_id());
                let _ = i.canvas.remove_attribute("data-dragging");
            }
        };
        add("pointerup", end)?;
        add("pointercancel", end)?;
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

    /// Plays the scene (driven scenes: their drivers' motion in time).
    pub fn play(&self) -> Result<(), JsValue> {
        self.with(|i| i.playing = true)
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

    /// Moves to time `t` (s) along the current assembly branch.
    pub fn set_time(&self, t: f64) -> Result<(), JsValue> {
        self.with(|i| i.advance_to(t))
    }

    /// The current time, s.
    pub fn time(&self) -> Result<f64, JsValue> {
        self.with(|i| i.state.as_ref().map_or(0.0, |s| s.t))
    }

    /// Back to the drawn pose at t = 0 (drags forgotten).
    pub fn reset(&self) -> Result<(), JsValue> {
        self.with(|i| {
            i.playing = false;
            i.rebase = None;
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
            let r = sc.report(s).map_err(js_err)?;
            serde_json::to_string(&r).map(Some).map_err(js_err)
        })??;
        match text {
            Some(t) => js_sys::JSON::parse(&t),
            None => Ok(JsValue::NULL),
        }
    }

    /// Switches an overlay (`velocity`, `acceleration`, `components`, `relative`, `centres`,
    /// `kennedy`, `arcs`, `labels`) on or off.
    pub fn set_overlay(&self, name: &str, on: bool) -> Result<(), JsValue> {
        self.with(|i| {
            if set_overlay(&mut i.opts, name, on) {
                i.dirty = true;
                Ok(())
            } else {
                Err(js_err(format!("unknown overlay `{name}` (one of {})", OVERLAYS.join(", "))))
            }
        })?
    }

    /// The overlays and whether each is on, as an object.
    pub fn overlays(&self) -> Result<JsValue, JsValue> {
        let o = self.with(|i| i.opts.clone())?;
        let obj = js_sys::Object::new();
        for (k, v) in [
            ("velocity", o.velocity), ("acceleration", o.acceleration), ("components", o.components), ("relative", o.relative),
            ("centres", o.centres), ("kennedy", o.kennedy), ("arcs", o.arcs), ("labels", o.labels),
        ] {
            js_sys::Reflect::set(&obj, &k.into(), &v.into())?;
        }
        Ok(obj.into())
    }

    /// Drags the point `name` (`POINT` or `BODY.POINT`) toward the world point (x, y) in
    /// metres, as a pointer drag does; returns the distance left (0 when reachable).
    pub fn drag_point(&self, name: &str, x: f64, y: f64) -> Result<f64, JsValue> {
        self.with(|i| {
            let p = i.find_point(name).ok_or_else(|| js_err(format!("no point `{name}` on a moving body")))?;
            i.drag_to(p, [x, y]).map_err(js_err)
        })?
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

    /// The message shown in the widget, if any (a load error, a solver stop).
    pub fn message(&self) -> Option<String> {
        let t = self.message.text_content().unwrap_or_default();
        (!t.is_empty()).then_some(t)
    }

    /// The wgpu backend drawing this widget (`Gl` for WebGL2), once the GPU is ready.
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
