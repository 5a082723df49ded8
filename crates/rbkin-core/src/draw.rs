//! The draw list: what a figure of the mechanism shows, in world coordinates (metres),
//! built from the model, a solved state and the overlay options. The core never names a
//! GPU or a screen: a renderer (rbkin-web) maps world to pixels, picks colours for each
//! [`Style`] from its theme, and strokes widths given in pixels.
//!
//! Drawn like a textbook figure: hatched ground under fixed lines and pivots, bars with pin
//! circles at joints, wheels with spokes, plates, slider blocks, and on request velocity
//! and acceleration arrows (with normal and tangential parts and the relative construction
//! v_B = v_A + v_B/A), instantaneous centres with lines to the body's points, Kennedy lines
//! and ω/α arcs.

use crate::constraint::Glyph;
use crate::ic;
use crate::math::{perp, Vec2};
use crate::model::State;
use crate::model::{BodyId, Frame, Model};
use crate::shape::Shape;
use serde::Serialize;

/// What a primitive represents; the renderer's theme maps it to colour and weight.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Style {
    /// Ground lines and pivots.
    Ground,
    /// The hatching under ground lines.
    Hatch,
    /// A body's outline and fill.
    Body,
    /// A joint (pin circle, slider block).
    Joint,
    /// A velocity arrow.
    Velocity,
    /// A relative-velocity arrow (v_B/A).
    RelativeVelocity,
    /// An acceleration arrow.
    Acceleration,
    /// Normal part of an (relative) acceleration.
    AccelerationNormal,
    /// Tangential part.
    AccelerationTangential,
    /// An instantaneous centre and its construction lines.
    Centre,
    /// A Kennedy line through three centres.
    Kennedy,
    /// An ω arc.
    Omega,
    /// An α arc.
    Alpha,
    /// The selection highlight.
    Selected,
    /// The path traced by a point.
    Trace,
    /// Springs and dampers.
    Load,
}

/// A drawing primitive, world coordinates; widths in pixels.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Prim {
    /// A polyline (closed: a polygon outline).
    Line {
        /// Points.
        points: Vec<[f64; 2]>,
        /// Closed outline.
        closed: bool,
        /// Stroke width, px.
        width: f32,
        /// Dash and gap lengths in px, if dashed.
        dash: Option<[f32; 2]>,
        /// Style.
        style: Style,
    },
    /// A filled polygon.
    Fill {
        /// Vertices.
        points: Vec<[f64; 2]>,
        /// Style.
        style: Style,
    },
    /// A circle; `fill` fills it, otherwise it is stroked.
    Circle {
        /// Centre.
        center: [f64; 2],
        /// Radius, m (or px when `screen_radius`).
        radius: f64,
        /// The radius is in pixels (pins, markers keep their size when zooming).
        screen_radius: bool,
        /// Filled.
        fill: bool,
        /// Stroke width, px.
        width: f32,
        /// Style.
        style: Style,
    },
    /// An arrow from `from` to `to` (world), head size in px.
    Arrow {
        /// Tail.
        from: [f64; 2],
        /// Tip.
        to: [f64; 2],
        /// Shaft width, px.
        width: f32,
        /// Head length, px.
        head: f32,
        /// Style.
        style: Style,
    },
    /// An arc (radius in px around a world centre) with an arrow head at its end.
    Arc {
        /// Centre.
        center: [f64; 2],
        /// Radius, px.
        radius: f32,
        /// Start angle, rad.
        start: f64,
        /// Sweep, rad (sign = sense).
        sweep: f64,
        /// Width, px.
        width: f32,
        /// Style.
        style: Style,
    },
    /// Ground hatching along a segment, on the side of `normal` away from the mechanism.
    Hatch {
        /// Start.
        from: [f64; 2],
        /// End.
        to: [f64; 2],
        /// Unit normal pointing into the ground.
        normal: [f64; 2],
        /// Style.
        style: Style,
    },
    /// A text label anchored at a world point (offset in px).
    Label {
        /// Anchor.
        at: [f64; 2],
        /// Offset, px (x right, y up).
        offset: [f32; 2],
        /// Text.
        text: String,
        /// Style.
        style: Style,
    },
}

/// Which overlays to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawOptions {
    /// Velocity arrows of named points.
    pub velocity: bool,
    /// Acceleration arrows.
    pub acceleration: bool,
    /// Normal and tangential parts of accelerations relative to the body's first point.
    pub components: bool,
    /// The relative construction v_B = v_A + v_B/A at each body's points.
    pub relative: bool,
    /// Each body's centre with dashed lines to its points.
    pub centres: bool,
    /// All relative centres with Kennedy lines.
    pub kennedy: bool,
    /// ω and α arcs.
    pub arcs: bool,
    /// Point names.
    pub labels: bool,
    /// Each turning body's acceleration pole, inflection circle and the acceleration of
    /// its material point at the instantaneous centre.
    pub poles: bool,
    /// Seconds per arrow length: an arrow is v · `velocity_scale` metres long.
    pub velocity_scale: f64,
    /// s²: an acceleration arrow is a · `acceleration_scale` metres long.
    pub acceleration_scale: f64,
    /// The selected body (highlighted).
    pub selected: Option<BodyId>,
    /// When not empty, only these vectors are drawn, each labelled with its value (the
    /// overlays above are ignored): `v:B`, `a:B`, `vrel:D/B`, `arel:D/B`, `an:D/B`,
    /// `at:D/B`, `ic:BD`, `omega:BD`, `alpha:BD`. Points are `P` or `BODY.P`. Entries that
    /// name nothing are skipped ([`unknown_highlights`] lists them).
    pub highlight: Vec<String>,
    /// Polylines of traced points (world), drawn under the mechanism.
    pub traces: Vec<Vec<[f64; 2]>>,
}

impl Default for DrawOptions {
    fn default() -> Self {
        DrawOptions {
            velocity: false,
            acceleration: false,
            components: false,
            relative: false,
            centres: false,
            kennedy: false,
            arcs: false,
            labels: true,
            poles: false,
            velocity_scale: 0.0,
            acceleration_scale: 0.0,
            selected: None,
            highlight: Vec::new(),
            traces: Vec::new(),
        }
    }
}

/// The primitives of one frame, and the world box they span.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct DrawList {
    /// Back to front.
    pub prims: Vec<Prim>,
    /// Lower-left corner of the mechanism's bounding box (bodies and ground), m.
    pub min: [f64; 2],
    /// Upper-right corner.
    pub max: [f64; 2],
}

fn a(v: Vec2) -> [f64; 2] {
    [v.x, v.y]
}

/// Builds the draw list of state `s`.
pub fn build(model: &Model, s: &State, opt: &DrawOptions) -> DrawList {
    let frames = s.frames(model.bodies.len());
    let (lo, hi) = model.extent(&frames);
    let size = (hi - lo).norm().max(1e-6);
    let mut out = Vec::new();
    for t in opt.traces.iter().filter(|t| t.len() > 1) {
        out.push(Prim::Line { points: t.clone(), closed: false, width: 1.5, dash: None, style: Style::Trace });
    }
    // What each joint shows, found once for the three passes that draw it.
    let glyphs: Vec<Glyph> = model.constraints.iter().map(|c| c.kind.glyph(&frames)).collect();
    ground(model, &glyphs, (lo + hi) * 0.5, size, &mut out);
    springs(model, &frames, size, &mut out);
    cords(&glyphs, &mut out);
    for (id, b) in model.moving_bodies() {
        let f = &frames[id.0];
        let style = if opt.selected == Some(id) { Style::Selected } else { Style::Body };
        for sh in &b.shapes {
            shape(f, sh, style, &mut out);
        }
    }
    joints(&glyphs, &mut out);
    // Automatic arrow scales: the largest arrow a quarter of the mechanism's size.
    let fr = &frames;
    let vmax = model.moving_bodies().flat_map(|(id, b)| b.points.iter().map(move |p| fr[id.0].vel(p.local).norm())).fold(0.0, f64::max);
    let amax = model.moving_bodies().flat_map(|(id, b)| b.points.iter().map(move |p| fr[id.0].acc(p.local).norm())).fold(0.0, f64::max);
    // Below these a mechanism is at rest (or not accelerating): rounding noise is not drawn
    // as full-size arrows.
    const REST: f64 = 1e-9;
    // A given scale, or one that draws the largest vector a quarter of the mechanism long.
    let scale = |given: f64, max: f64| {
        if given > 0.0 {
            given
        } else if max > REST {
            0.25 * size / max
        } else {
            0.0
        }
    };
    let (vs, asc) = (scale(opt.velocity_scale, vmax), scale(opt.acceleration_scale, amax));
    if !opt.highlight.is_empty() {
        highlights(model, &frames, opt, vs, asc, &mut out);
        if opt.labels {
            point_labels(model, &frames, &mut out);
        }
        return DrawList { prims: out, min: a(lo), max: a(hi) };
    }
    if opt.centres || opt.kennedy {
        centres(model, &frames, opt, size, &mut out);
    }
    if opt.poles {
        poles(model, &frames, size, asc, &mut out);
    }
    for (id, b) in model.moving_bodies() {
        let f = &frames[id.0];
        if opt.arcs {
            for (w, style, r) in [(f.omega, Style::Omega, 22.0f32), (f.alpha, Style::Alpha, 30.0)] {
                rate_arc(f, w, style, r, &mut out);
            }
        }
        let first = b.points.first().map(|p| p.local);
        for p in &b.points {
            let x = f.pos(p.local);
            if opt.velocity {
                arrow(x, f.vel(p.local) * vs, Style::Velocity, &mut out);
            }
            if opt.acceleration {
                arrow(x, f.acc(p.local) * asc, Style::Acceleration, &mut out);
            }
            if let Some(a0) = first.filter(|a0| *a0 != p.local) {
                let (_, v, an, at) = crate::report::relative(f, a0, p.local);
                if opt.relative {
                    // v_B = v_A + v_B/A as a chain at B: v_A then v_B/A from its tip.
                    let va = f.vel(a0) * vs;
                    arrow(x, va, Style::Velocity, &mut out);
                    arrow(x + va, v * vs, Style::RelativeVelocity, &mut out);
                }
                if opt.components {
                    // a_B = a_A + (a_B/A)_n + (a_B/A)_t as a chain at B.
                    let aa = f.acc(a0) * asc;
                    arrow(x, aa, Style::Acceleration, &mut out);
                    arrow(x + aa, an * asc, Style::AccelerationNormal, &mut out);
                    arrow(x + aa + an * asc, at * asc, Style::AccelerationTangential, &mut out);
                }
            }
            // One label per place: the pins' two points share a name and a position.
            let labelled =
                out.iter().any(|q| matches!(q, Prim::Label { at, text, .. } if *text == p.name && (at[0] - x.x).abs() < 1e-9 && (at[1] - x.y).abs() < 1e-9));
            if opt.labels && !labelled {
                out.push(Prim::Label { at: a(x), offset: [8.0, 8.0], text: p.name.clone(), style: Style::Body });
            }
        }
    }
    DrawList { prims: out, min: a(lo), max: a(hi) }
}

fn point_labels(model: &Model, frames: &[Frame], out: &mut Vec<Prim>) {
    for (id, b) in model.moving_bodies() {
        for p in &b.points {
            let x = frames[id.0].pos(p.local);
            let labelled =
                out.iter().any(|q| matches!(q, Prim::Label { at, text, .. } if *text == p.name && (at[0] - x.x).abs() < 1e-9 && (at[1] - x.y).abs() < 1e-9));
            if !labelled {
                out.push(Prim::Label { at: a(x), offset: [8.0, 8.0], text: p.name.clone(), style: Style::Body });
            }
        }
    }
}

/// A point named `P` (the first moving body that has it) or `BODY.P` (the ground's too).
fn find_point(model: &Model, name: &str) -> Option<(BodyId, Vec2)> {
    let r = model.point_ref(name).or_else(|| model.moving_point(name).map(|(r, _)| r))?;
    Some((r.body, r.local))
}

/// The body that carries both points `d` and `b` (`D/B`), with their body coordinates.
fn find_pair(model: &Model, pair: &str) -> Option<(BodyId, Vec2, Vec2)> {
    let (d, b) = pair.split_once('/')?;
    let strip = |n: &str| n.rsplit('.').next().unwrap_or(n).to_string();
    let body_of = |n: &str| n.split_once('.').map(|(bd, _)| bd.to_string());
    let want = body_of(d).or_else(|| body_of(b));
    let (d, b) = (strip(d), strip(b));
    model.moving_bodies().find_map(|(id, body)| {
        if want.as_ref().is_some_and(|w| *w != body.name) {
            return None;
        }
        Some((id, body.point(&d)?, body.point(&b)?))
    })
}

/// The entries of `highlight` that name no vector of the model.
pub fn unknown_highlights(model: &Model, highlight: &[String]) -> Vec<String> {
    highlight
        .iter()
        .filter(|h| {
            let Some((kind, what)) = h.split_once(':') else { return true };
            match kind {
                "v" | "a" => find_point(model, what).is_none(),
                "vrel" | "arel" | "an" | "at" => find_pair(model, what).is_none(),
                "ic" | "omega" | "alpha" => model.body_id(what).is_none_or(|id| id.is_ground()),
                _ => true,
            }
        })
        .cloned()
        .collect()
}

fn magnitude_label(at: Vec2, name: &str, value: f64, unit: &str, style: Style, out: &mut Vec<Prim>) {
    out.push(Prim::Label { at: a(at), offset: [6.0, -6.0], text: format!("{name} = {} {unit}", short(value)), style });
}

/// Four significant digits, no trailing zeros.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 9) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn highlights(model: &Model, frames: &[Frame], opt: &DrawOptions, vs: f64, asc: f64, out: &mut Vec<Prim>) {
    for h in &opt.highlight {
        let Some((kind, what)) = h.split_once(':') else { continue };
        match kind {
            "v" | "a" => {
                let Some((id, l)) = find_point(model, what) else { continue };
                let f = &frames[id.0];
                let x = f.pos(l);
                let short_name = what.rsplit('.').next().unwrap_or(what);
                if kind == "v" {
                    let v = f.vel(l);
                    arrow(x, v * vs, Style::Velocity, out);
                    magnitude_label(x + v * vs, &format!("v_{short_name}"), v.norm(), "m/s", Style::Velocity, out);
                } else {
                    let acc = f.acc(l);
                    arrow(x, acc * asc, Style::Acceleration, out);
                    magnitude_label(x + acc * asc, &format!("a_{short_name}"), acc.norm(), "m/s²", Style::Acceleration, out);
                }
            }
            "vrel" | "arel" | "an" | "at" => {
                let Some((id, ld, lb)) = find_pair(model, what) else { continue };
                let f = &frames[id.0];
                let x = f.pos(ld);
                let (_, v, an, at) = crate::report::relative(f, lb, ld);
                let (d, b) = what.split_once('/').unwrap_or((what, ""));
                let (d, b) = (d.rsplit('.').next().unwrap_or(d), b.rsplit('.').next().unwrap_or(b));
                match kind {
                    "vrel" => {
                        let vb = f.vel(lb) * vs;
                        arrow(x, vb, Style::Velocity, out);
                        arrow(x + vb, v * vs, Style::RelativeVelocity, out);
                        magnitude_label(x + vb + v * vs, &format!("v_{d}/{b}"), v.norm(), "m/s", Style::RelativeVelocity, out);
                    }
                    "arel" => {
                        let ab = f.acc(lb) * asc;
                        arrow(x, ab, Style::Acceleration, out);
                        arrow(x + ab, an * asc, Style::AccelerationNormal, out);
                        arrow(x + ab + an * asc, at * asc, Style::AccelerationTangential, out);
                        magnitude_label(x + ab + an * asc, &format!("(a_{d}/{b})n"), an.norm(), "m/s²", Style::AccelerationNormal, out);
                        magnitude_label(x + ab + (an + at) * asc, &format!("(a_{d}/{b})t"), at.norm(), "m/s²", Style::AccelerationTangential, out);
                    }
                    "an" => {
                        arrow(x, an * asc, Style::AccelerationNormal, out);
                        magnitude_label(x + an * asc, &format!("(a_{d}/{b})n"), an.norm(), "m/s²", Style::AccelerationNormal, out);
                    }
                    _ => {
                        arrow(x, at * asc, Style::AccelerationTangential, out);
                        magnitude_label(x + at * asc, &format!("(a_{d}/{b})t"), at.norm(), "m/s²", Style::AccelerationTangential, out);
                    }
                }
            }
            "ic" => {
                let Some(id) = model.body_id(what).filter(|id| !id.is_ground()) else { continue };
                let all = ic::all(model, frames);
                let Some(p) = all.iter().find(|c| c.a == BodyId::GROUND && c.b == id).and_then(|c| c.point.as_ref()).and_then(ic::finite) else { continue };
                body_centre(model, frames, id, p, out);
            }
            "omega" | "alpha" => {
                let Some(id) = model.body_id(what).filter(|id| !id.is_ground()) else { continue };
                let f = &frames[id.0];
                let (w, style, r, sym, unit) =
                    if kind == "omega" { (f.omega, Style::Omega, 22.0f32, "ω", "rad/s") } else { (f.alpha, Style::Alpha, 30.0, "α", "rad/s²") };
                rate_arc(f, w, style, r, out);
                let sense = if w > 0.0 {
                    " CCW"
                } else if w < 0.0 {
                    " CW"
                } else {
                    ""
                };
                out.push(Prim::Label { at: a(f.r), offset: [r + 6.0, r], text: format!("{sym}_{what} = {} {unit}{sense}", short(w.abs())), style });
            }
            _ => {}
        }
    }
}

/// The arc of an angular rate `w` (ω or α) around a body's origin, turning its way.
fn rate_arc(f: &Frame, w: f64, style: Style, r: f32, out: &mut Vec<Prim>) {
    if w.abs() > 1e-12 {
        out.push(Prim::Arc { center: a(f.r), radius: r, start: 0.3, sweep: 1.6 * w.signum() * std::f64::consts::PI / 2.0, width: 2.0, style });
    }
}

fn arrow(from: Vec2, d: Vec2, style: Style, out: &mut Vec<Prim>) {
    // Arrows shorter than a millionth of a metre-scaled unit are noise of a zero vector.
    if d.norm() > 1e-12 && d.norm().is_finite() {
        out.push(Prim::Arrow { from: a(from), to: a(from + d), width: 2.5, head: 10.0, style });
    }
}

fn ground(model: &Model, glyphs: &[Glyph], centre: Vec2, size: f64, out: &mut Vec<Prim>) {
    // Hatched segments under ground lines used by joints, and under ground pivots.
    for g in glyphs {
        if let Some((l, wheel_side)) = g.guide.filter(|(l, _)| l.body.is_ground()) {
            let p = l.local;
            let u = l.dir;
            let mut n = perp(u);
            if n.dot(&(wheel_side - p)) > 0.0 {
                n = -n;
            }
            // Span the line over the mechanism's extent along it.
            let t = u.dot(&(wheel_side - p));
            let half = 0.6 * size;
            let (x0, x1) = (p + u * (t - half), p + u * (t + half));
            out.push(Prim::Line { points: vec![a(x0), a(x1)], closed: false, width: 2.0, dash: None, style: Style::Ground });
            out.push(Prim::Hatch { from: a(x0), to: a(x1), normal: a(n), style: Style::Hatch });
        }
        for x in g.pivots.iter().flatten() {
            pivot(*x, size, out);
        }
    }
    // Ground lines no joint uses (a floor a body may land on, a wall): drawn over the
    // mechanism's extent, hatched on the side away from the mechanism's centre.
    let same =
        |r: &crate::model::LineRef, l: &crate::model::NamedLine| r.body.is_ground() && (r.local - l.local).norm() < 1e-12 && (r.dir - l.dir).norm() < 1e-12;
    let used = |l: &crate::model::NamedLine| glyphs.iter().any(|g| g.guide.is_some_and(|(r, _)| same(&r, l)));
    for l in model.bodies[0].lines.iter().filter(|l| !used(l)) {
        let mut n = perp(l.dir);
        if n.dot(&(centre - l.local)) > 0.0 {
            n = -n;
        }
        let t = l.dir.dot(&(centre - l.local));
        let half = 0.6 * size;
        let (x0, x1) = (l.local + l.dir * (t - half), l.local + l.dir * (t + half));
        out.push(Prim::Line { points: vec![a(x0), a(x1)], closed: false, width: 2.0, dash: None, style: Style::Ground });
        out.push(Prim::Hatch { from: a(x0), to: a(x1), normal: a(n), style: Style::Hatch });
    }
}

/// Springs as zigzags and dampers as dashpots between their two points; torsion springs as
/// a coil at the joint of the two bodies (drawn at the first body's origin).
fn springs(model: &Model, frames: &[Frame], size: f64, out: &mut Vec<Prim>) {
    use crate::load::LoadKind;
    for l in &model.loads {
        match &l.kind {
            LoadKind::Spring { a: pa, b: pb, .. } | LoadKind::Damper { a: pa, b: pb, .. } => {
                let (x0, x1) = (frames[pa.body.0].pos(pa.local), frames[pb.body.0].pos(pb.local));
                let d = x1 - x0;
                let len = d.norm();
                if !(len > 1e-9 * size) || !len.is_finite() {
                    continue;
                }
                let u = d / len;
                let n = perp(u);
                let w = (0.025 * size).min(0.25 * len);
                let lead = 0.15 * len;
                if matches!(l.kind, LoadKind::Spring { .. }) {
                    // Leads at both ends, a zigzag of 12 half-turns between.
                    let mut pts = vec![a(x0), a(x0 + u * lead)];
                    let turns = 12;
                    for k in 0..turns {
                        let t = lead + (len - 2.0 * lead) * (k as f64 + 0.5) / turns as f64;
                        let side = if k % 2 == 0 { 1.0 } else { -1.0 };
                        pts.push(a(x0 + u * t + n * (w * side)));
                    }
                    pts.push(a(x1 - u * lead));
                    pts.push(a(x1));
                    out.push(Prim::Line { points: pts, closed: false, width: 1.8, dash: None, style: Style::Load });
                } else {
                    // A rod into an open cylinder.
                    let mid = x0 + u * (0.5 * len);
                    out.push(Prim::Line { points: vec![a(x0), a(mid - u * (0.1 * len))], closed: false, width: 1.8, dash: None, style: Style::Load });
                    out.push(Prim::Line {
                        points: vec![a(mid - u * (0.1 * len) + n * w * 0.7), a(mid - u * (0.1 * len) - n * w * 0.7)],
                        closed: false,
                        width: 2.5,
                        dash: None,
                        style: Style::Load,
                    });
                    let cup = vec![
                        a(mid - u * (0.2 * len) + n * w),
                        a(mid + u * (0.1 * len) + n * w),
                        a(mid + u * (0.1 * len) - n * w),
                        a(mid - u * (0.2 * len) - n * w),
                    ];
                    out.push(Prim::Line { points: cup, closed: false, width: 1.8, dash: None, style: Style::Load });
                    out.push(Prim::Line { points: vec![a(mid + u * (0.1 * len)), a(x1)], closed: false, width: 1.8, dash: None, style: Style::Load });
                }
            }
            LoadKind::TorsionSpring { a: ba, .. } => {
                let c = frames[ba.0].r;
                let r = 0.03 * size;
                let pts: Vec<[f64; 2]> = (0..=48)
                    .map(|k| {
                        let th = std::f64::consts::TAU * 2.0 * k as f64 / 48.0;
                        let rr = r * (0.35 + 0.65 * k as f64 / 48.0);
                        a(c + Vec2::new(th.cos(), th.sin()) * rr)
                    })
                    .collect();
                out.push(Prim::Line { points: pts, closed: false, width: 1.5, dash: None, style: Style::Load });
            }
            _ => {}
        }
    }
}

/// A cord: the straight run from where it leaves its drum (the tangent point on the side
/// of the tied point) to the tied point.
fn cords(glyphs: &[Glyph], out: &mut Vec<Prim>) {
    for g in glyphs {
        if let Some((leave, end)) = g.strand {
            out.push(Prim::Line { points: vec![a(leave), a(end)], closed: false, width: 1.8, dash: None, style: Style::Ground });
        }
    }
}

/// A fixed pivot: a small triangle over a hatched base.
fn pivot(x: Vec2, size: f64, out: &mut Vec<Prim>) {
    let h = 0.04 * size;
    let base = x - Vec2::new(0.0, h);
    out.push(Prim::Fill { points: vec![a(x), a(base + Vec2::new(-0.6 * h, 0.0)), a(base + Vec2::new(0.6 * h, 0.0))], style: Style::Ground });
    out.push(Prim::Hatch { from: a(base - Vec2::new(0.9 * h, 0.0)), to: a(base + Vec2::new(0.9 * h, 0.0)), normal: [0.0, -1.0], style: Style::Hatch });
}

fn shape(f: &Frame, s: &Shape, style: Style, out: &mut Vec<Prim>) {
    match s {
        Shape::Bar { points } => out.push(Prim::Line { points: points.iter().map(|p| a(f.pos(*p))).collect(), closed: false, width: 7.0, dash: None, style }),
        Shape::Disk { center, radius } => {
            out.push(Prim::Circle { center: a(f.pos(*center)), radius: *radius, screen_radius: false, fill: true, width: 0.0, style });
            // A radius line shows the rotation.
            out.push(Prim::Line {
                points: vec![a(f.pos(*center)), a(f.pos(*center + Vec2::new(*radius, 0.0)))],
                closed: false,
                width: 1.5,
                dash: None,
                style: Style::Joint,
            });
        }
        Shape::Wheel { center, radius, spokes } => {
            let c = f.pos(*center);
            out.push(Prim::Circle { center: a(c), radius: *radius, screen_radius: false, fill: false, width: 4.0, style });
            for k in 0..*spokes {
                let th = std::f64::consts::TAU * k as f64 / *spokes as f64;
                let tip = f.pos(*center + Vec2::new(th.cos(), th.sin()) * *radius);
                out.push(Prim::Line { points: vec![a(c), a(tip)], closed: false, width: 1.5, dash: None, style });
            }
        }
        Shape::Plate { vertices } => {
            let pts: Vec<[f64; 2]> = vertices.iter().map(|p| a(f.pos(*p))).collect();
            out.push(Prim::Fill { points: pts.clone(), style });
            out.push(Prim::Line { points: pts, closed: true, width: 2.0, dash: None, style });
        }
        Shape::Block { center, width, height, angle } => {
            let (c, s) = (angle.cos(), angle.sin());
            let corner = |dx: f64, dy: f64| a(f.pos(*center + Vec2::new(c * dx - s * dy, s * dx + c * dy)));
            let (w, h) = (0.5 * width, 0.5 * height);
            let pts = vec![corner(-w, -h), corner(w, -h), corner(w, h), corner(-w, h)];
            out.push(Prim::Fill { points: pts.clone(), style: Style::Joint });
            out.push(Prim::Line { points: pts, closed: true, width: 2.0, dash: None, style });
        }
    }
}

fn joints(glyphs: &[Glyph], out: &mut Vec<Prim>) {
    for x in glyphs.iter().filter_map(|g| g.ring) {
        out.push(Prim::Circle { center: a(x), radius: 5.0, screen_radius: true, fill: true, width: 0.0, style: Style::Joint });
        out.push(Prim::Circle { center: a(x), radius: 5.0, screen_radius: true, fill: false, width: 2.0, style: Style::Body });
    }
}

/// A body's instantaneous centre `p`: a ring, its label, and dashed rays to the body's
/// points (v ⟂ r).
fn body_centre(model: &Model, frames: &[Frame], id: BodyId, p: Vec2, out: &mut Vec<Prim>) {
    out.push(Prim::Circle { center: a(p), radius: 6.0, screen_radius: true, fill: false, width: 2.5, style: Style::Centre });
    out.push(Prim::Label { at: a(p), offset: [8.0, -16.0], text: format!("IC {}", model.body(id).name), style: Style::Centre });
    let f = &frames[id.0];
    for q in &model.body(id).points {
        out.push(Prim::Line { points: vec![a(p), a(f.pos(q.local))], closed: false, width: 1.5, dash: Some([6.0, 4.0]), style: Style::Centre });
    }
}

/// Each turning body's acceleration pole (a ring with the body's name), its inflection
/// circle through the instantaneous centre, and the acceleration of the body's material
/// point at the centre ([`ic::acceleration_pole`], [`ic::inflection_circle`]); far-away
/// ones are left out of the picture.
fn poles(model: &Model, frames: &[Frame], size: f64, asc: f64, out: &mut Vec<Prim>) {
    let near = |p: Vec2| (p - frames[0].r).norm() <= 20.0 * size;
    let centres = ic::all(model, frames);
    for (id, b) in model.moving_bodies() {
        let f = &frames[id.0];
        if let Some(p) = ic::acceleration_pole(f).filter(|p| near(*p)) {
            out.push(Prim::Circle { center: a(p), radius: 5.0, screen_radius: true, fill: false, width: 2.0, style: Style::Acceleration });
            out.push(Prim::Label { at: a(p), offset: [8.0, -14.0], text: format!("a=0 ({})", b.name), style: Style::Acceleration });
        }
        let icp = centres.iter().find(|c| c.a == BodyId::GROUND && c.b == id).and_then(|c| c.point.as_ref()).and_then(ic::finite);
        if let Some(i) = icp.filter(|p| near(*p)) {
            if let Some((c, d)) = ic::inflection_circle(f, i).filter(|(_, d)| *d <= 20.0 * size) {
                out.push(Prim::Circle { center: a(c), radius: 0.5 * d, screen_radius: false, fill: false, width: 1.0, style: Style::AccelerationNormal });
            }
            arrow(i, f.acc(f.to_local(i)) * asc, Style::Acceleration, out);
        }
    }
}

fn centres(model: &Model, frames: &[Frame], opt: &DrawOptions, size: f64, out: &mut Vec<Prim>) {
    let all = ic::all(model, frames);
    for c in &all {
        let Some(p) = c.point.as_ref().and_then(ic::finite) else { continue };
        // Keep far-away centres out of the picture.
        if (p - frames[0].r).norm() > 20.0 * size {
            continue;
        }
        let own = c.a == BodyId::GROUND;
        if own && opt.centres {
            body_centre(model, frames, c.b, p, out);
        } else if opt.kennedy {
            out.push(Prim::Circle { center: a(p), radius: 4.0, screen_radius: true, fill: true, width: 0.0, style: Style::Kennedy });
            let label = format!("{}{}", c.a.0, c.b.0);
            // Up and to the left (about 7 px a character): a pole often sits on a pin, whose
            // name is up and to the right.
            let left = -(6.0 + 7.0 * label.len() as f32);
            out.push(Prim::Label { at: a(p), offset: [left, 6.0], text: label, style: Style::Kennedy });
        }
    }
    if opt.kennedy {
        // For each triple of bodies, the line through their three (collinear) centres.
        let nb = model.bodies.len();
        let get = |i: usize, k: usize| all.iter().find(|c| (c.a.0 == i.min(k)) && (c.b.0 == i.max(k))).and_then(|c| c.point.as_ref()).and_then(ic::finite);
        for i in 0..nb {
            for j in (i + 1)..nb {
                for k in (j + 1)..nb {
                    let pts: Vec<Vec2> = [get(i, j), get(j, k), get(i, k)].into_iter().flatten().collect();
                    if pts.len() == 3 {
                        let (mut lo, mut hi) = (pts[0], pts[0]);
                        let d = (pts[1] - pts[0]).try_normalize(1e-12).or_else(|| (pts[2] - pts[0]).try_normalize(1e-12));
                        if let Some(d) = d {
                            for p in &pts {
                                let t = d.dot(&(p - pts[0]));
                                if t < d.dot(&(lo - pts[0])) {
                                    lo = *p;
                                }
                                if t > d.dot(&(hi - pts[0])) {
                                    hi = *p;
                                }
                            }
                            out.push(Prim::Line { points: vec![a(lo), a(hi)], closed: false, width: 1.0, dash: Some([3.0, 3.0]), style: Style::Kennedy });
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ex8_3() -> crate::Scene {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../www/scenes/lecture/ex8-3.json");
        let text = std::fs::read_to_string(path).expect("lecture scene");
        crate::load(&text).expect("loads")
    }

    fn arrows(list: &DrawList, style: Style) -> Vec<([f64; 2], [f64; 2])> {
        list.prims
            .iter()
            .filter_map(|p| match p {
                Prim::Arrow { from, to, style: s, .. } if *s == style => Some((*from, *to)),
                _ => None,
            })
            .collect()
    }

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    #[test]
    fn velocity_arrows_are_the_point_velocities_scaled() {
        let sc = ex8_3();
        let s = sc.initial_state().expect("solves");
        let opt = DrawOptions { velocity: true, velocity_scale: 0.5, ..Default::default() };
        let list = build(&sc.model, &s, &opt);
        // v_D = (−0.225, 0.3) m/s at D = (0, −0.15) m (Ex. 8.3/8.5).
        let d = arrows(&list, Style::Velocity).into_iter().find(|(f, _)| close(*f, [0.0, -0.15])).expect("an arrow at D");
        assert!(close(d.1, [-0.225 * 0.5, -0.15 + 0.3 * 0.5]), "{d:?}");
    }

    #[test]
    fn acceleration_chain_closes_on_the_acceleration() {
        // a_B = a_A + (a_B/A)_n + (a_B/A)_t: the chain drawn at each point ends where the
        // point's own acceleration arrow ends.
        let sc = ex8_3();
        let s = sc.initial_state().expect("solves");
        let opt = DrawOptions { acceleration: true, components: true, acceleration_scale: 0.1, ..Default::default() };
        let list = build(&sc.model, &s, &opt);
        let tang = arrows(&list, Style::AccelerationTangential);
        assert!(!tang.is_empty());
        let frames = s.frames(sc.model.bodies.len());
        let tips: Vec<[f64; 2]> = sc
            .model
            .moving_bodies()
            .flat_map(|(id, b)| {
                let f = frames[id.0];
                b.points.iter().map(move |p| a(f.pos(p.local) + f.acc(p.local) * 0.1))
            })
            .collect();
        for (_, to) in &tang {
            assert!(tips.iter().any(|tip| close(*tip, *to)), "chain tip {to:?} is no point's x + a·scale");
        }
    }

    #[test]
    fn centre_of_bd_is_marked_with_lines_to_its_points() {
        let sc = ex8_3();
        let s = sc.initial_state().expect("solves");
        let list = build(&sc.model, &s, &DrawOptions { centres: true, kennedy: true, ..Default::default() });
        let marked = list.prims.iter().any(|p| matches!(p, Prim::Circle { center, style: Style::Centre, .. } if close(*center, [0.2, 0.0])));
        assert!(marked, "IC of BD at (0.2, 0) m (Ex. 8.5: 20 cm right of B)");
        let dashed = list.prims.iter().filter(|p| matches!(p, Prim::Line { dash: Some(_), style: Style::Centre, .. })).count();
        assert_eq!(dashed, 6, "one dashed line from each body's centre to each of its two points");
        let kennedy = list.prims.iter().filter(|p| matches!(p, Prim::Line { style: Style::Kennedy, .. })).count();
        assert_eq!(kennedy, 4, "four triples of four bodies");
    }

    #[test]
    fn each_point_is_labelled_once() {
        // Ex. 8.3: A, B, D, E; B and D are each two body points at one place.
        let sc = ex8_3();
        let s = sc.initial_state().expect("solves");
        let list = build(&sc.model, &s, &DrawOptions::default());
        let mut names: Vec<&str> = list.prims.iter().filter_map(|p| if let Prim::Label { text, .. } = p { Some(text.as_str()) } else { None }).collect();
        names.sort();
        assert_eq!(names, ["A", "B", "D", "E"]);
    }

    #[test]
    fn everything_is_finite_and_inside_a_sensible_box() {
        let sc = ex8_3();
        let s = sc.initial_state().expect("solves");
        let list = build(&sc.model, &s, &DrawOptions::every_overlay());
        let pts = |p: &Prim| -> Vec<[f64; 2]> {
            match p {
                Prim::Line { points, .. } | Prim::Fill { points, .. } => points.clone(),
                Prim::Circle { center, radius, .. } => vec![*center, [*radius, 0.0]],
                Prim::Arrow { from, to, .. } | Prim::Hatch { from, to, .. } => vec![*from, *to],
                Prim::Arc { center, start, sweep, .. } => vec![*center, [*start, *sweep]],
                Prim::Label { at, .. } => vec![*at],
            }
        };
        for p in &list.prims {
            assert!(pts(p).iter().all(|x| x[0].is_finite() && x[1].is_finite()), "non-finite numbers in {p:?}");
        }
        assert!(list.min[0] <= -0.1 && list.max[0] >= 0.08 && list.min[1] <= -0.15 && list.max[1] >= 0.0, "{:?} {:?}", list.min, list.max);
        assert!(list.prims.iter().any(|p| matches!(p, Prim::Hatch { .. })), "ground is hatched");
    }

    #[test]
    fn every_cord_of_ex9_2_is_drawn_from_its_drum_tangent_to_its_end() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../www/scenes/lecture/ex9-2.json");
        let sc = crate::load(&std::fs::read_to_string(path).expect("scene")).expect("loads");
        let s = sc.initial_state().expect("assembles");
        let frames = s.frames(sc.model.bodies.len());
        let list = build(&sc.model, &s, &DrawOptions::default());
        let mut cords = 0;
        for c in &sc.model.constraints {
            let crate::constraint::ConstraintKind::Cord(j) = &c.kind else { continue };
            cords += 1;
            let centre = frames[j.drum.body.0].pos(j.drum.center);
            let end = frames[j.end.body.0].pos(j.end.local);
            let drawn = list.prims.iter().any(|p| match p {
                Prim::Line { points, style: Style::Ground, .. } if points.len() == 2 => {
                    let (p0, p1) = (Vec2::new(points[0][0], points[0][1]), Vec2::new(points[1][0], points[1][1]));
                    // Leaves the drum on its rim, along the cord's direction, and ends at the tied point.
                    ((p0 - centre).norm() - j.drum.radius).abs() < 1e-12 && (p1 - end).norm() < 1e-12 && (p1 - p0).normalize().dot(&j.dir).abs() > 1.0 - 1e-9
                }
                _ => false,
            });
            assert!(drawn, "cord {} is drawn", c.name);
        }
        assert!(cords > 0, "Ex. 9.2 has cords");
    }
}
