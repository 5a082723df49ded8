//! The draw list as triangles: every primitive of [`rbkin_core::draw::DrawList`] mapped
//! from world metres to device pixels by a [`View`] and tessellated with lyon (strokes,
//! arrows, arcs, dashes, hatching), coloured by a [`Theme`]. Pure Rust, so it is tested
//! natively; the web module only uploads the result.

use lyon_tessellation::math::{point, Point};
use lyon_tessellation::path::Path;
use lyon_tessellation::{
    BuffersBuilder, FillOptions, FillTessellator, FillVertex, LineCap, LineJoin, StrokeOptions, StrokeTessellator, StrokeVertex, VertexBuffers,
};
use rbkin_core::draw::{DrawList, Prim, Style};

/// One vertex: position in normalized device coordinates and a (straight-alpha) colour.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Vertex {
    /// x, y in clip space.
    pub pos: [f32; 2],
    /// r, g, b, a in 0..1 (already converted for the target format).
    pub color: [f32; 4],
}

/// World metres → CSS pixels (y down) → device pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Canvas size in CSS px.
    pub css: [f64; 2],
    /// Device pixels per CSS pixel.
    pub dpr: f64,
    /// World point at the canvas centre.
    pub center: [f64; 2],
    /// CSS px per metre.
    pub scale: f64,
}

impl View {
    /// A view that fits the world box `min`–`max` into a canvas of `css` pixels with a margin
    /// of `margin` (a fraction of the box's larger side) on every side.
    pub fn fit(min: [f64; 2], max: [f64; 2], css: [f64; 2], dpr: f64, margin: f64) -> View {
        let w = (max[0] - min[0]).max(1e-9);
        let h = (max[1] - min[1]).max(1e-9);
        let pad = margin * w.max(h);
        let (w, h) = (w + 2.0 * pad, h + 2.0 * pad);
        let scale = (css[0].max(1.0) / w).min(css[1].max(1.0) / h);
        View { css, dpr, center: [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])], scale }
    }

    /// World → CSS pixels.
    pub fn to_css(&self, p: [f64; 2]) -> [f64; 2] {
        [0.5 * self.css[0] + (p[0] - self.center[0]) * self.scale, 0.5 * self.css[1] - (p[1] - self.center[1]) * self.scale]
    }

    /// CSS pixels → world.
    pub fn to_world(&self, c: [f64; 2]) -> [f64; 2] {
        [self.center[0] + (c[0] - 0.5 * self.css[0]) / self.scale, self.center[1] - (c[1] - 0.5 * self.css[1]) / self.scale]
    }

    /// World → device pixels.
    pub fn to_px(&self, p: [f64; 2]) -> Point {
        let c = self.to_css(p);
        point((c[0] * self.dpr) as f32, (c[1] * self.dpr) as f32)
    }

    /// Device pixel size.
    pub fn device(&self) -> [u32; 2] {
        [(self.css[0] * self.dpr).round().max(1.0) as u32, (self.css[1] * self.dpr).round().max(1.0) as u32]
    }
}

/// Colours of the styles, sRGB 0..1 with alpha: a light (paper) and a dark theme.
#[derive(Clone, Debug, PartialEq)]
pub struct Theme {
    /// The canvas background.
    pub background: [f32; 4],
    /// Dark theme (light strokes on a dark background).
    pub dark: bool,
}

impl Default for Theme {
    fn default() -> Self {
        Theme::light()
    }
}

fn rgb(hex: u32, a: f32) -> [f32; 4] {
    [((hex >> 16) & 255) as f32 / 255.0, ((hex >> 8) & 255) as f32 / 255.0, (hex & 255) as f32 / 255.0, a]
}

impl Theme {
    /// Dark ink on paper.
    pub fn light() -> Theme {
        Theme { background: rgb(0xfbfaf6, 1.0), dark: false }
    }

    /// Light ink on a dark slate (contrast ≥ 4.5:1 for every stroke colour).
    pub fn dark() -> Theme {
        Theme { background: rgb(0x1b1f24, 1.0), dark: true }
    }

    /// Colour of strokes (lines, outlines, arrows) of a style.
    pub fn stroke(&self, s: Style) -> [f32; 4] {
        let hex = if self.dark {
            match s {
                Style::Ground => 0xd6d6d6,
                Style::Hatch => 0x9a9a9a,
                Style::Body | Style::Joint => 0x8cc4ff,
                Style::Velocity | Style::Omega => 0x5fd38a,
                Style::RelativeVelocity => 0xc5e478,
                Style::Acceleration | Style::Alpha => 0xff7b7b,
                Style::AccelerationNormal => 0xffb259,
                Style::AccelerationTangential => 0xd99bff,
                Style::Centre => 0x6fc8ff,
                Style::Kennedy => 0xb0b0b0,
                Style::Selected => 0xff6fae,
                Style::Trace => 0xe0c060,
                Style::Load => 0xc8a2ff,
            }
        } else {
            match s {
                Style::Ground => 0x2b2b2b,
                Style::Hatch => 0x6b6b6b,
                Style::Body | Style::Joint => 0x1f4e79,
                Style::Velocity | Style::Omega => 0x1b7f3b,
                Style::RelativeVelocity => 0x5b8f22,
                Style::Acceleration | Style::Alpha => 0xc62828,
                Style::AccelerationNormal => 0xd35f00,
                Style::AccelerationTangential => 0x8e24aa,
                Style::Centre => 0x0277bd,
                Style::Kennedy => 0x767676,
                Style::Selected => 0xc2185b,
                Style::Trace => 0x9c6d00,
                Style::Load => 0x6a3d9a,
            }
        };
        rgb(hex, 1.0)
    }

    /// Colour of fills (plates, disks, pins, blocks, pivots) of a style.
    pub fn fill(&self, s: Style) -> [f32; 4] {
        match (s, self.dark) {
            (Style::Body, false) => rgb(0x1f4e79, 0.22),
            (Style::Body, true) => rgb(0x8cc4ff, 0.25),
            (Style::Selected, _) => {
                let mut c = self.stroke(Style::Selected);
                c[3] = 0.25;
                c
            }
            (Style::Joint, false) => rgb(0xffffff, 1.0),
            (Style::Joint, true) => rgb(0x1b1f24, 1.0),
            (Style::Ground, false) => rgb(0x4a4a4a, 1.0),
            (Style::Ground, true) => rgb(0xbdbdbd, 1.0),
            (other, _) => self.stroke(other),
        }
    }

    /// CSS colour of a label.
    pub fn label_css(&self, s: Style) -> String {
        let c = self.stroke(s);
        format!("rgb({},{},{})", (c[0] * 255.0) as u8, (c[1] * 255.0) as u8, (c[2] * 255.0) as u8)
    }
}

/// A label placed in CSS pixels (the DOM overlay draws it).
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedLabel {
    /// Left, CSS px.
    pub x: f64,
    /// Baseline-ish anchor (bottom of the text box), CSS px.
    pub y: f64,
    /// Text.
    pub text: String,
    /// Style.
    pub style: Style,
}

/// Rough width of a label's character at the overlay's 13 px font, CSS px (the DOM lays the
/// text out; this only keeps a pinned label inside the canvas).
const CHAR_PX: f64 = 7.0;
/// Height of a label line, CSS px.
const LINE_PX: f64 = 15.0;

/// True when CSS point `p` lies on a canvas of `css` pixels.
fn in_view(p: [f64; 2], css: [f64; 2]) -> bool {
    (0.0..=css[0]).contains(&p[0]) && (0.0..=css[1]).contains(&p[1])
}

/// The label of an instantaneous centre whose point `at` lies outside the canvas (a centre
/// far from the mechanism, common at phone width), pinned inside the nearest edge with an
/// arrow towards where the centre is, so it is not lost. `(x, y)` is the label's usual place
/// (left, bottom), CSS px. Gives the new place and text.
fn pin_to_edge(at: [f64; 2], x: f64, y: f64, text: &str, css: [f64; 2]) -> (f64, f64, String) {
    let [w, h] = css;
    // Direction from the canvas centre, y down: one of eight arrows.
    let ang = (-(at[1] - h / 2.0)).atan2(at[0] - w / 2.0);
    let k = ((ang / std::f64::consts::FRAC_PI_4).round() as i64).rem_euclid(8) as usize;
    let arrow = ["→", "↗", "↑", "↖", "←", "↙", "↓", "↘"][k];
    let text = format!("{arrow} {text}");
    let (x, y) = keep_inside(x, y, &text, css);
    (x, y, text)
}

/// Moves a label's place (left, bottom; CSS px) the least that keeps its text inside a canvas
/// of `css` pixels, 4 px from each edge.
fn keep_inside(x: f64, y: f64, text: &str, css: [f64; 2]) -> (f64, f64) {
    let [w, h] = css;
    let width = text.chars().count() as f64 * CHAR_PX;
    let m = 4.0;
    (x.clamp(m, (w - width - m).max(m)), y.clamp(LINE_PX + m, (h - m).max(LINE_PX + m)))
}

/// The triangles and labels of one frame.
#[derive(Default, Debug)]
pub struct Mesh {
    /// Vertices (clip space).
    pub vertices: Vec<Vertex>,
    /// Triangle indices.
    pub indices: Vec<u32>,
    /// Labels for the overlay.
    pub labels: Vec<PlacedLabel>,
}

/// sRGB component → linear (for sRGB render targets, where the GPU encodes on write).
fn to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

struct Builder<'a> {
    view: &'a View,
    linear: bool,
    geo: VertexBuffers<[f32; 2], u32>,
    colors: Vec<[f32; 4]>,
    fill: FillTessellator,
    stroke: StrokeTessellator,
}

impl Builder<'_> {
    fn color(&self, c: [f32; 4]) -> [f32; 4] {
        if self.linear {
            [to_linear(c[0]), to_linear(c[1]), to_linear(c[2]), c[3]]
        } else {
            c
        }
    }

    fn paint(&mut self, from: usize, color: [f32; 4]) {
        let c = self.color(color);
        let n = self.geo.vertices.len();
        self.colors.resize(n, c);
        for k in from..n {
            self.colors[k] = c;
        }
    }

    fn stroke_path(&mut self, path: &Path, width_px: f32, cap: LineCap, color: [f32; 4]) {
        let from = self.geo.vertices.len();
        let w = (width_px * self.view.dpr as f32).max(0.5);
        let opts = StrokeOptions::default().with_line_width(w).with_line_cap(cap).with_line_join(LineJoin::Round).with_tolerance(0.2);
        let _ = self.stroke.tessellate_path(path, &opts, &mut BuffersBuilder::new(&mut self.geo, |v: StrokeVertex| v.position().to_array()));
        self.paint(from, color);
    }

    fn fill_path(&mut self, path: &Path, color: [f32; 4]) {
        let from = self.geo.vertices.len();
        let opts = FillOptions::default().with_tolerance(0.2);
        let _ = self.fill.tessellate_path(path, &opts, &mut BuffersBuilder::new(&mut self.geo, |v: FillVertex| v.position().to_array()));
        self.paint(from, color);
    }

    fn polyline(pts: &[Point], closed: bool) -> Option<Path> {
        if pts.len() < 2 || pts.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) {
            return None;
        }
        let mut b = Path::builder();
        b.begin(pts[0]);
        for p in &pts[1..] {
            b.line_to(*p);
        }
        b.end(closed);
        Some(b.build())
    }

    /// Strokes a polyline, dashed when `dash` (lengths in CSS px) is given.
    fn line(&mut self, pts: &[Point], closed: bool, width: f32, dash: Option<[f32; 2]>, cap: LineCap, color: [f32; 4]) {
        let Some([on, off]) = dash.filter(|d| d[0] > 0.0 && d[1] >= 0.0) else {
            if let Some(p) = Self::polyline(pts, closed) {
                self.stroke_path(&p, width, cap, color);
            }
            return;
        };
        let dpr = self.view.dpr as f32;
        let (on, off) = (on * dpr, off * dpr);
        let mut seq: Vec<Point> = pts.to_vec();
        if closed && pts.len() > 2 {
            seq.push(pts[0]);
        }
        // Walk the polyline, emitting "on" pieces.
        let mut drawing = true;
        let mut left = on;
        let mut piece: Vec<Point> = vec![seq[0]];
        let mut count = 0usize;
        for w in seq.windows(2) {
            let (mut a, b) = (w[0], w[1]);
            let mut seg = (b - a).length();
            if !seg.is_finite() {
                return;
            }
            while seg > 0.0 {
                let d = seg.min(left);
                let p = a + (b - a).normalize() * d;
                if drawing {
                    piece.push(p);
                }
                a = p;
                seg -= d;
                left -= d;
                if left <= 1e-6 {
                    if drawing {
                        if let Some(path) = Self::polyline(&piece, false) {
                            self.stroke_path(&path, width, LineCap::Butt, color);
                        }
                        count += 1;
                        if count > 20_000 {
                            return;
                        }
                    }
                    drawing = !drawing;
                    left = if drawing { on } else { off.max(1e-3) };
                    piece = vec![a];
                }
            }
        }
        if drawing && piece.len() > 1 {
            if let Some(path) = Self::polyline(&piece, false) {
                self.stroke_path(&path, width, LineCap::Butt, color);
            }
        }
    }

    fn circle(&mut self, c: Point, r: f32, fill: bool, width: f32, color: [f32; 4]) {
        if !(r > 0.0) || !c.x.is_finite() || !c.y.is_finite() || r > 1e6 {
            return;
        }
        let mut b = Path::builder();
        b.add_circle(c, r, lyon_tessellation::path::Winding::Positive);
        let path = b.build();
        if fill {
            self.fill_path(&path, color);
        } else {
            self.stroke_path(&path, width, LineCap::Butt, color);
        }
    }

    /// An arrow head: a filled triangle with its tip at `tip`, pointing along `dir`.
    fn head(&mut self, tip: Point, dir: lyon_tessellation::math::Vector, len: f32, color: [f32; 4]) {
        let d = dir.normalize();
        let n = lyon_tessellation::math::vector(-d.y, d.x);
        let base = tip - d * len;
        let half = 0.38 * len;
        if let Some(p) = Self::polyline(&[tip, base + n * half, base - n * half], true) {
            self.fill_path(&p, color);
        }
    }

    fn arrow(&mut self, from: Point, to: Point, width: f32, head: f32, color: [f32; 4]) {
        let d = to - from;
        let len = d.length();
        if !(len > 0.5) || !len.is_finite() {
            return;
        }
        let head = (head * self.view.dpr as f32).min(0.6 * len);
        let shaft_end = to - d.normalize() * (0.8 * head);
        if let Some(p) = Self::polyline(&[from, shaft_end], false) {
            self.stroke_path(&p, width, LineCap::Butt, color);
        }
        self.head(to, d, head, color);
    }

    fn arc(&mut self, c: Point, r_px: f32, start: f64, sweep: f64, width: f32, color: [f32; 4]) {
        let r = r_px * self.view.dpr as f32;
        if !(r > 0.0) || !sweep.is_finite() || sweep == 0.0 {
            return;
        }
        let n = ((sweep.abs() * 16.0).ceil() as usize).clamp(4, 256);
        // World angles are counter-clockwise with y up; the screen has y down.
        let at = |th: f64| point(c.x + r * th.cos() as f32, c.y - r * th.sin() as f32);
        let head = (9.0 * self.view.dpr as f32).min(0.8 * r * sweep.abs() as f32);
        // Stop the stroke short of the tip so the head covers its end.
        let cut = (head / r) as f64 * sweep.signum();
        let pts: Vec<Point> = (0..=n).map(|k| at(start + (sweep - 0.8 * cut) * k as f64 / n as f64)).collect();
        if let Some(p) = Self::polyline(&pts, false) {
            self.stroke_path(&p, width, LineCap::Butt, color);
        }
        let end = start + sweep;
        let tip = at(end);
        // Tangent along the sweep (screen coordinates).
        let s = sweep.signum() as f32;
        let dir = lyon_tessellation::math::vector(-(end.sin() as f32) * s, -(end.cos() as f32) * s);
        self.head(tip, dir, head, color);
    }

    fn hatch(&mut self, from: Point, to: Point, normal: [f64; 2], color: [f32; 4]) {
        let d = to - from;
        let len = d.length();
        if !(len > 0.5) || !len.is_finite() || len > 1e6 {
            return;
        }
        let u = d / len;
        // The ground side in screen coordinates (y flips).
        let n = lyon_tessellation::math::vector(normal[0] as f32, -(normal[1] as f32));
        let n = if n.length() > 0.0 { n.normalize() } else { lyon_tessellation::math::vector(-u.y, u.x) };
        let dpr = self.view.dpr as f32;
        let (gap, tick) = (7.0 * dpr, 8.0 * dpr);
        let slant = (n - u).normalize() * tick;
        let count = ((len / gap) as usize).min(4000);
        let mut b = Path::builder();
        for k in 0..=count {
            let p = from + u * (k as f32 * gap + 0.5 * (len - count as f32 * gap));
            b.begin(p);
            b.line_to(p + slant);
            b.end(false);
        }
        self.stroke_path(&b.build(), 1.2, LineCap::Butt, color);
    }
}

/// Tessellates a draw list for `view`. `linear` converts colours for an sRGB target.
pub fn tessellate(list: &DrawList, view: &View, theme: &Theme, linear: bool) -> Mesh {
    let mut b = Builder { view, linear, geo: VertexBuffers::new(), colors: Vec::new(), fill: FillTessellator::new(), stroke: StrokeTessellator::new() };
    let mut labels = Vec::new();
    for p in &list.prims {
        match p {
            Prim::Line { points, closed, width, dash, style } => {
                let pts: Vec<Point> = points.iter().map(|q| view.to_px(*q)).collect();
                // Bars get round ends, like the textbook's links.
                let cap = if *width >= 5.0 { LineCap::Round } else { LineCap::Butt };
                b.line(&pts, *closed, *width, *dash, cap, theme.stroke(*style));
            }
            Prim::Fill { points, style } => {
                let pts: Vec<Point> = points.iter().map(|q| view.to_px(*q)).collect();
                if let Some(path) = Builder::polyline(&pts, true) {
                    b.fill_path(&path, theme.fill(*style));
                }
            }
            Prim::Circle { center, radius, screen_radius, fill, width, style } => {
                let r = if *screen_radius { *radius * view.dpr } else { *radius * view.scale * view.dpr };
                let color = if *fill { theme.fill(*style) } else { theme.stroke(*style) };
                b.circle(view.to_px(*center), r as f32, *fill, *width, color);
            }
            Prim::Arrow { from, to, width, head, style } => {
                b.arrow(view.to_px(*from), view.to_px(*to), *width, *head, theme.stroke(*style));
            }
            Prim::Arc { center, radius, start, sweep, width, style } => {
                b.arc(view.to_px(*center), *radius, *start, *sweep, *width, theme.stroke(*style));
            }
            Prim::Hatch { from, to, normal, style } => {
                b.hatch(view.to_px(*from), view.to_px(*to), *normal, theme.stroke(*style));
            }
            Prim::Label { at, offset, text, style } => {
                let c = view.to_css(*at);
                if c[0].is_finite() && c[1].is_finite() {
                    let (x, y) = (c[0] + offset[0] as f64, c[1] - offset[1] as f64);
                    let (x, y, text) = if in_view(c, view.css) {
                        // A point in view keeps its whole label in view.
                        let (x, y) = keep_inside(x, y, text, view.css);
                        (x, y, text.clone())
                    } else if matches!(style, Style::Centre | Style::Kennedy) {
                        pin_to_edge(c, x, y, text, view.css)
                    } else {
                        (x, y, text.clone())
                    };
                    labels.push(PlacedLabel { x, y, text, style: *style });
                }
            }
        }
    }
    let [w, h] = view.device();
    let (sx, sy) = (2.0 / w as f32, 2.0 / h as f32);
    let vertices = b.geo.vertices.iter().zip(&b.colors).map(|(p, c)| Vertex { pos: [p[0] * sx - 1.0, 1.0 - p[1] * sy], color: *c }).collect();
    Mesh { vertices, indices: b.geo.indices, labels }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rbkin_core::draw::{build, DrawOptions};

    #[test]
    fn a_centre_out_of_view_is_labelled_at_the_edge_towards_it() {
        let css = [360.0, 300.0];
        // In view: left alone (only a point outside the canvas is pinned).
        assert!(in_view([100.0, 100.0], css) && !in_view([-900.0, 150.0], css) && !in_view([180.0, -5000.0], css));
        // Far to the left: pinned inside the left edge, at its own height, pointing left.
        let (x, y, text) = pin_to_edge([-900.0, 150.0], -892.0, 166.0, "IC BD", css);
        assert_eq!(text, "← IC BD");
        assert!(x >= 4.0 && x + text.chars().count() as f64 * CHAR_PX <= 360.0, "{x}");
        assert_eq!(y, 166.0);
        // Below and to the right: pinned in the corner, pointing down-right, inside the canvas.
        let (x, y, text) = pin_to_edge([2000.0, 2000.0], 2008.0, 2016.0, "IC AB", css);
        assert_eq!(text, "↘ IC AB");
        assert!(x + text.chars().count() as f64 * CHAR_PX <= 356.0 + 1e-9 && y <= 296.0, "{x} {y}");
        // A label of a point in view near the left edge is moved in, not cut off.
        assert_eq!(keep_inside(-12.0, 100.0, "23", css), (4.0, 100.0));
        assert_eq!(keep_inside(350.0, 5.0, "B", css), (349.0, 19.0));
        // Straight up.
        assert!(pin_to_edge([180.0, -5000.0], 188.0, -4984.0, "IC", css).2.starts_with('↑'));
    }

    fn scene(name: &str) -> rbkin_core::Scene {
        let path = format!("{}/../../www/scenes/lecture/{name}.json", env!("CARGO_MANIFEST_DIR"));
        rbkin_core::load(&std::fs::read_to_string(path).expect("scene file")).expect("loads")
    }

    /// Is the device pixel `p` inside some triangle of the mesh (with a colour close to `c`)?
    fn covered(m: &Mesh, view: &View, p: [f64; 2], c: [f32; 4]) -> bool {
        let [w, h] = view.device();
        let px = view.to_px(p);
        let q = [px.x * 2.0 / w as f32 - 1.0, 1.0 - px.y * 2.0 / h as f32];
        m.indices.chunks(3).any(|t| {
            let [a, b, d] = [m.vertices[t[0] as usize], m.vertices[t[1] as usize], m.vertices[t[2] as usize]];
            let s = |u: [f32; 2], v: [f32; 2]| (v[0] - u[0]) * (q[1] - u[1]) - (v[1] - u[1]) * (q[0] - u[0]);
            let (s1, s2, s3) = (s(a.pos, b.pos), s(b.pos, d.pos), s(d.pos, a.pos));
            let inside = (s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0) || (s1 <= 0.0 && s2 <= 0.0 && s3 <= 0.0);
            inside && a.color.iter().zip(c).all(|(x, y)| (x - y).abs() < 1e-3)
        })
    }

    #[test]
    fn view_round_trips_and_fits() {
        let v = View::fit([-0.1, -0.15], [0.08, 0.0], [640.0, 360.0], 2.0, 0.1);
        let p = [0.03, -0.07];
        let back = v.to_world(v.to_css(p));
        assert!((back[0] - p[0]).abs() < 1e-12 && (back[1] - p[1]).abs() < 1e-12);
        for c in [[-0.1, -0.15], [0.08, 0.0]] {
            let s = v.to_css(c);
            assert!(s[0] > 0.0 && s[0] < 640.0 && s[1] > 0.0 && s[1] < 360.0, "{s:?}");
        }
        assert_eq!(v.device(), [1280, 720]);
    }

    #[test]
    fn bars_of_ex8_3_cover_their_midpoints_in_the_body_colour() {
        let sc = scene("ex8-3");
        let s = sc.initial_state().expect("solves");
        let list = build(&sc.model, &s, &DrawOptions::default());
        let view = View::fit(list.min, list.max, [600.0, 400.0], 1.5, 0.15);
        let theme = Theme::default();
        let m = tessellate(&list, &view, &theme, false);
        assert!(m.indices.len() > 100 && m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
        assert!(m.vertices.iter().all(|v| v.pos.iter().chain(&v.color).all(|x| x.is_finite())));
        let body = theme.stroke(Style::Body);
        // Midpoints of AB, BD and DE (cm → m), and a point well away from every bar.
        for p in [[-0.05, 0.0], [0.0, -0.075], [0.04, -0.12]] {
            assert!(covered(&m, &view, p, body), "no bar at {p:?}");
        }
        assert!(!covered(&m, &view, [0.05, -0.02], body));
        let names: Vec<&str> = m.labels.iter().map(|l| l.text.as_str()).collect();
        for n in ["A", "B", "D", "E"] {
            assert!(names.contains(&n), "label {n} in {names:?}");
        }
    }

    #[test]
    fn every_overlay_of_every_lecture_scene_tessellates_to_finite_triangles() {
        let dir = format!("{}/../../www/scenes/lecture", env!("CARGO_MANIFEST_DIR"));
        let mut n = 0;
        for e in std::fs::read_dir(dir).expect("scenes") {
            let path = e.expect("entry").path();
            let Ok(sc) = rbkin_core::load(&std::fs::read_to_string(&path).expect("read")) else { continue };
            let Ok(s) = sc.initial_state() else { continue };
            let list = build(&sc.model, &s, &DrawOptions::every_overlay());
            let view = View::fit(list.min, list.max, [500.0, 300.0], 2.0, 0.15);
            let m = tessellate(&list, &view, &Theme::default(), true);
            assert!(!m.indices.is_empty(), "{path:?}");
            assert!(m.vertices.iter().all(|v| v.pos.iter().chain(&v.color).all(|x| x.is_finite())), "{path:?}");
            n += 1;
        }
        assert!(n >= 10, "{n} scenes");
    }

    #[test]
    fn dashes_split_a_line() {
        let view = View { css: [100.0, 100.0], dpr: 1.0, center: [0.0, 0.0], scale: 1.0 };
        let list = DrawList {
            prims: vec![Prim::Line { points: vec![[-40.0, 0.0], [40.0, 0.0]], closed: false, width: 2.0, dash: Some([6.0, 4.0]), style: Style::Centre }],
            min: [-40.0, -1.0],
            max: [40.0, 1.0],
        };
        let m = tessellate(&list, &view, &Theme::default(), false);
        let c = Theme::default().stroke(Style::Centre);
        assert!(covered(&m, &view, [-37.0, 0.0], c), "first dash");
        assert!(!covered(&m, &view, [-32.0, 0.0], c), "first gap");
        assert!(covered(&m, &view, [-27.0, 0.0], c), "second dash");
    }
}
